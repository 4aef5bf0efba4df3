/* integ_erk3.c: "arkode-erk3", Kutta's third-order method at a fixed step (docs/model.md 6),
 * in-house with ERKStep's arithmetic.
 *
 * Through ARKODE a step of the 28-state plant cost ~3.9 k instructions of bookkeeping
 * besides its three RHS calls (the distribution's SUNDIALS is built -O0: the reset and its
 * setup, arkEvolve, erkStep_TakeStep, the error weights, the copies). This backend computes
 * what ERKStep computes for that table (integ_arkode.c kutta3_table), with the same products
 * and sums in the same order (SUNDIALS 6.4.1 erkStep_TakeStep and erkStep_ComputeSolutions
 * through the serial vector's fused operations, as integ_sun.c's kernels do them), so the
 * results are the same bits (tests/struct/test_integ.c runs the two side by side):
 *   stage times t_n + c_i h with c = 0, 1/2, 1;
 *   z2 = (h a21) k1 + 1 y_n (N_VLinearSum), z3 = (h a31) k1 + (h a32) k2 + 1 y_n and
 *   y_n+1 = (h b1) k1 + (h b2) k2 + (h b3) k3 + 1 y_n (N_VLinearCombination, summed from
 *   the first term). The first stage is f(t_n, y_n) at each step (ERKStepReset's setup). */
#include <stdlib.h>
#include <string.h>

#include "integ_impl.h"

struct erk3 {
    double *x, *k1, *k2, *k3, *z; /* one block of 5 n */
};

static int erk3_create(struct owt_integ *in, const double *x0)
{
    struct erk3 *r = calloc(1, sizeof *r);
    if (!r)
        return OWT_E_NOMEM;
    in->impl = r;
    const size_t n = in->n;
    r->x = calloc(5 * n, sizeof *r->x);
    if (!r->x)
        return OWT_E_NOMEM;
    r->k1 = r->x + n, r->k2 = r->k1 + n, r->k3 = r->k2 + n, r->z = r->k3 + n;
    memcpy(r->x, x0, n * sizeof *x0);
    return 0;
}

/* Kutta's table (integ_arkode.c kutta3_table): c, the lower triangle of A, b. */
static const double C2 = 0.5, C3 = 1.0, A21 = 0.5, A31 = -1.0, A32 = 2.0;
static const double B1 = 1.0 / 6.0, B2 = 2.0 / 3.0, B3 = 1.0 / 6.0;

static int erk3_step(struct owt_integ *in, struct erk3 *r, double t_s, double h)
{
    const size_t n = in->n;
    double *restrict x = r->x, *restrict z = r->z;
    const double *restrict k1 = r->k1, *restrict k2 = r->k2, *restrict k3 = r->k3;
    int rc;
    if ((rc = in->f(t_s, x, r->k1, in->user)))
        return rc < 0 ? rc : OWT_E_SOLVER;
    const double a21 = h * A21, a31 = h * A31, a32 = h * A32;
    for (size_t i = 0; i < n; i++)
        z[i] = a21 * k1[i] + 1.0 * x[i];
    if ((rc = in->f(t_s + C2 * h, z, r->k2, in->user)))
        return rc < 0 ? rc : OWT_E_SOLVER;
    for (size_t i = 0; i < n; i++)
        z[i] = a31 * k1[i] + a32 * k2[i] + 1.0 * x[i];
    if ((rc = in->f(t_s + C3 * h, z, r->k3, in->user)))
        return rc < 0 ? rc : OWT_E_SOLVER;
    const double b1 = h * B1, b2 = h * B2, b3 = h * B3;
    for (size_t i = 0; i < n; i++)
        x[i] = b1 * k1[i] + b2 * k2[i] + b3 * k3[i] + 1.0 * x[i];
    in->st.rhs_evals += 3;
    in->st.steps++;
    in->st.last_step_s = h;
    return 0;
}

/* The grid of integ_arkode.c erk_fixed_advance: step k from t0 + k h to t0 + (k + 1) h, the
 * last one ending at t_end_s exactly, each of length (end - start). */
static int erk3_advance(struct owt_integ *in, double t_end_s)
{
    struct erk3 *r = in->impl;
    const double t0 = in->t, span = t_end_s - t0;
    const long ns = owt_integ_fixed_count(span, in->o.dt_s);
    const double h = span / (double)ns;
    for (long k = 0; k < ns; k++) {
        const double ta = t0 + (double)k * h, tb = k + 1 == ns ? t_end_s : t0 + (double)(k + 1) * h;
        int rc = erk3_step(in, r, ta, tb - ta);
        if (rc)
            return rc;
    }
    in->t = t_end_s;
    in->st.failed_steps = 0;
    return 0;
}

static int erk3_reset(struct owt_integ *in, double t_s, const double *x)
{
    (void)t_s;
    struct erk3 *r = in->impl;
    memcpy(r->x, x, in->n * sizeof *x);
    return 0;
}

static const double *erk3_state(const struct owt_integ *in)
{
    return ((const struct erk3 *)in->impl)->x;
}

static void erk3_free(struct owt_integ *in)
{
    struct erk3 *r = in->impl;
    if (r)
        free(r->x);
    free(r);
    in->impl = NULL;
}

const struct owt_integ_ops owt_integ_erk3_ops = {
    .name = "arkode-erk3",
    .fixed_step = 1,
    .create = erk3_create,
    .advance = erk3_advance,
    .reset = erk3_reset,
    .state = erk3_state,
    .free = erk3_free,
};
