/* integ_sun.c: SUNDIALS glue shared by the ARKODE and CVODE backends (integ_sun.h). */
#include "integ_sun.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int owt_integ_sun_new(struct owt_integ *in, const double *x0)
{
    struct sun *s = calloc(1, sizeof *s);
    if (!s)
        return OWT_E_NOMEM;
    in->impl = s;
    if (SUNContext_Create(NULL, &s->ctx)) {
        s->ctx = NULL;
        return OWT_E_SOLVER;
    }
    s->y = N_VNew_Serial((sunindextype)in->n, s->ctx);
    if (!s->y)
        return OWT_E_NOMEM;
    memcpy(N_VGetArrayPointer(s->y), x0, in->n * sizeof *x0);
    return 0;
}

/* The serial vector's hot operations, compiled with the project. The distribution's
 * SUNDIALS 6.4.1 is built without optimisation (-O0: about 15 instructions per element and
 * operation), and ARKODE's explicit step is little besides these operations on the
 * 28-state vector. Each kernel computes what the serial vector's own computes, element by
 * element, with the same products and sums in the same order, so the results are the
 * same bits (tests/struct/test_integ.c runs the two side by side). */
static void fast_scale(sunrealtype c, N_Vector x, N_Vector z)
{
    const sunindextype n = NV_LENGTH_S(x);
    const sunrealtype *xd = NV_DATA_S(x);
    sunrealtype *zd = NV_DATA_S(z);
    if (c == 1.0) { /* a copy: 1 * x is x */
        if (zd != xd)
            memcpy(zd, xd, (size_t)n * sizeof *zd);
        return;
    }
    for (sunindextype i = 0; i < n; i++)
        zd[i] = c * xd[i];
}

static void fast_const(sunrealtype c, N_Vector z)
{
    const sunindextype n = NV_LENGTH_S(z);
    sunrealtype *zd = NV_DATA_S(z);
    for (sunindextype i = 0; i < n; i++)
        zd[i] = c;
}

/* z = a x + b y. The serial vector's special cases with a coefficient of +-1 (axpy, sum,
 * difference) give the same bits as the two products (a product by +-1 is exact, a - b is
 * a + (-b), and the sum commutes); the two that differ are kept: a == b and a == -b
 * (other than +-1) factor the coefficient out. */
static void fast_linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    const sunindextype n = NV_LENGTH_S(x);
    const sunrealtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
    sunrealtype *zd = NV_DATA_S(z);
    const int unit = a == 1.0 || a == -1.0;
    if (a == b && !unit)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * (xd[i] + yd[i]);
    else if (a == -b && !unit)
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * (xd[i] - yd[i]);
    else
        for (sunindextype i = 0; i < n; i++)
            zd[i] = a * xd[i] + b * yd[i];
}

/* z = sum c_k X_k for 3, 4 or 5 terms, z apart from every X_k: each element summed from
 * k = 0 up, as the serial vector does it term by term. */
static void lincomb_345(int nvec, sunindextype n, const sunrealtype *c, const sunrealtype *const *x,
                        sunrealtype *restrict z)
{
    const sunrealtype *restrict x0 = x[0], *restrict x1 = x[1], *restrict x2 = x[2];
    const sunrealtype *restrict x3 = x[nvec > 3 ? 3 : 0], *restrict x4 = x[nvec > 4 ? 4 : 0];
    const sunrealtype c0 = c[0], c1 = c[1], c2 = c[2];
    if (nvec == 3)
        for (sunindextype i = 0; i < n; i++)
            z[i] = c0 * x0[i] + c1 * x1[i] + c2 * x2[i];
    else if (nvec == 4)
        for (sunindextype i = 0; i < n; i++)
            z[i] = c0 * x0[i] + c1 * x1[i] + c2 * x2[i] + c[3] * x3[i];
    else
        for (sunindextype i = 0; i < n; i++)
            z[i] = c0 * x0[i] + c1 * x1[i] + c2 * x2[i] + c[3] * x3[i] + c[4] * x4[i];
}

/* z = sum c_k X_k: z = c_0 X_0, then z += c_k X_k for k = 1, 2, ... (the serial vector's
 * order, so also its result when z is one of the X_k). */
static int fast_linear_combination(int nvec, sunrealtype *c, N_Vector *X, N_Vector z)
{
    if (nvec < 1)
        return -1;
    if (nvec == 2) {
        fast_linear_sum(c[0], X[0], c[1], X[1], z);
        return 0;
    }
    const sunindextype n = NV_LENGTH_S(z);
    sunrealtype *zd = NV_DATA_S(z);
    if (nvec <= 5) {
        const sunrealtype *x[5];
        int apart = 1;
        for (int k = 0; k < nvec; k++)
            apart &= (x[k] = NV_DATA_S(X[k])) != zd;
        if (apart && nvec >= 3) {
            lincomb_345(nvec, n, c, x, zd);
            return 0;
        }
    }
    fast_scale(c[0], X[0], z);
    for (int k = 1; k < nvec; k++) {
        const sunrealtype ck = c[k], *xk = NV_DATA_S(X[k]);
        for (sunindextype i = 0; i < n; i++)
            zd[i] += ck * xk[i];
    }
    return 0;
}

static sunrealtype fast_wrms_norm(N_Vector x, N_Vector w)
{
    const sunindextype n = NV_LENGTH_S(x);
    const sunrealtype *xd = NV_DATA_S(x), *wd = NV_DATA_S(w);
    sunrealtype sum = 0.0;
    for (sunindextype i = 0; i < n; i++) {
        const sunrealtype p = xd[i] * wd[i];
        sum += p * p;
    }
    return sqrt(sum / (sunrealtype)n);
}

void owt_integ_sun_fast_ops(N_Vector v)
{
    v->ops->nvscale = fast_scale;
    v->ops->nvconst = fast_const;
    v->ops->nvlinearsum = fast_linear_sum;
    v->ops->nvlinearcombination = fast_linear_combination;
    v->ops->nvwrmsnorm = fast_wrms_norm;
}

int owt_integ_sun_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    struct owt_integ *in = user;
    struct sun *s = in->impl;
    in->st.rhs_evals++;
    int rc = in->f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), in->user);
    if (rc < 0) {
        s->last_rhs_rc = rc;
        return -1;
    }
    return rc > 0 ? 1 : 0;
}

void owt_integ_sun_silent(int error_code, const char *module, const char *function, char *msg,
                          void *user_data)
{
    (void)error_code, (void)module, (void)function, (void)msg, (void)user_data;
}

void owt_integ_sun_free(struct owt_integ *in)
{
    struct sun *s = in->impl;
    if (!s)
        return;
    if (s->LS)
        SUNLinSolFree(s->LS);
    if (s->A)
        SUNMatDestroy(s->A);
    if (s->y)
        N_VDestroy(s->y);
    if (s->ctx)
        SUNContext_Free(&s->ctx);
    free(s);
    in->impl = NULL;
}

const double *owt_integ_sun_state(const struct owt_integ *in)
{
    return N_VGetArrayPointer(((const struct sun *)in->impl)->y);
}
