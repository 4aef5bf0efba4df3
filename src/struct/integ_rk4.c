/* integ_rk4.c: the in-house classical Runge-Kutta 4 backend ("rk4"), fixed step; the
 * reference the SUNDIALS backends are tested against. */
#include <stdlib.h>
#include <string.h>

#include "integ_impl.h"

struct rk4 {
    double *x, *k1, *k2, *k3, *k4, *tmp; /* one block of 6 n */
};

static int rk4_create(struct owt_integ *in, const double *x0)
{
    struct rk4 *r = calloc(1, sizeof *r);
    if (!r)
        return OWT_E_NOMEM;
    in->impl = r;
    const size_t n = in->n;
    r->x = calloc(6 * n, sizeof *r->x);
    if (!r->x)
        return OWT_E_NOMEM;
    r->k1 = r->x + n, r->k2 = r->k1 + n, r->k3 = r->k2 + n, r->k4 = r->k3 + n;
    r->tmp = r->k4 + n;
    memcpy(r->x, x0, n * sizeof *x0);
    return 0;
}

static int rk4_step(struct owt_integ *in, struct rk4 *r, double h)
{
    const size_t n = in->n;
    double *x = r->x, *t = r->tmp;
    int rc;
    if ((rc = in->f(in->t, x, r->k1, in->user)))
        return rc < 0 ? rc : OWT_E_SOLVER;
    for (size_t i = 0; i < n; i++)
        t[i] = x[i] + 0.5 * h * r->k1[i];
    if ((rc = in->f(in->t + 0.5 * h, t, r->k2, in->user)))
        return rc < 0 ? rc : OWT_E_SOLVER;
    for (size_t i = 0; i < n; i++)
        t[i] = x[i] + 0.5 * h * r->k2[i];
    if ((rc = in->f(in->t + 0.5 * h, t, r->k3, in->user)))
        return rc < 0 ? rc : OWT_E_SOLVER;
    for (size_t i = 0; i < n; i++)
        t[i] = x[i] + h * r->k3[i];
    if ((rc = in->f(in->t + h, t, r->k4, in->user)))
        return rc < 0 ? rc : OWT_E_SOLVER;
    for (size_t i = 0; i < n; i++)
        x[i] += h / 6.0 * (r->k1[i] + 2.0 * r->k2[i] + 2.0 * r->k3[i] + r->k4[i]);
    in->st.rhs_evals += 4;
    in->st.steps++;
    in->st.last_step_s = h;
    return 0;
}

static int rk4_advance(struct owt_integ *in, double t_end_s)
{
    struct rk4 *r = in->impl;
    const double t0 = in->t, span = t_end_s - t0;
    const long ns = owt_integ_fixed_count(span, in->o.dt_s);
    const double h = span / (double)ns;
    for (long k = 0; k < ns; k++) {
        int rc = rk4_step(in, r, h);
        if (rc)
            return rc;
        in->t = t0 + (double)(k + 1) * h;
    }
    in->t = t_end_s;
    return 0;
}

static int rk4_reset(struct owt_integ *in, double t_s, const double *x)
{
    (void)t_s;
    struct rk4 *r = in->impl;
    memcpy(r->x, x, in->n * sizeof *x);
    return 0;
}

static const double *rk4_state(const struct owt_integ *in)
{
    return ((const struct rk4 *)in->impl)->x;
}

static void rk4_free(struct owt_integ *in)
{
    struct rk4 *r = in->impl;
    if (r)
        free(r->x);
    free(r);
    in->impl = NULL;
}

const struct owt_integ_ops owt_integ_rk4_ops = {
    .name = "rk4",
    .fixed_step = 1,
    .create = rk4_create,
    .advance = rk4_advance,
    .reset = rk4_reset,
    .state = rk4_state,
    .free = rk4_free,
};
