/* test_integ.c: the integrators on a damped oscillator with a closed-form solution, and
 * the error mapping at the SUNDIALS boundary. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "owt/err.h"
#include "owt/integ.h"

/* x'' + 2 z w x' + w^2 x = 0, x(0) = 1, x'(0) = 0 */
static const double W = 2.0 * M_PI * 0.5, Z = 0.02;

static int osc(double t, const double *x, double *xd, void *u)
{
    (void)t;
    (void)u;
    xd[0] = x[1];
    xd[1] = -2.0 * Z * W * x[1] - W * W * x[0];
    return 0;
}

static double exact(double t)
{
    double wd = W * sqrt(1 - Z * Z);
    return exp(-Z * W * t) * (cos(wd * t) + Z * W / wd * sin(wd * t));
}

static int bad_rhs(double t, const double *x, double *xd, void *u)
{
    (void)x;
    (void)u;
    xd[0] = xd[1] = 0;
    return t > 0.5 ? OWT_E_RANGE : 0;
}

static double run(enum owt_integ_method m, double dt, double rtol, double *traj, int nout)
{
    struct owt_integ_opts o;
    owt_integ_opts_default(&o);
    o.method = m;
    o.dt_s = dt;
    o.rtol_ratio = rtol;
    o.atol = rtol * 1e-2;
    double x[2] = {1, 0}, err = 0;
    struct owt_integ *in = NULL;
    CHECK_OK(owt_integ_create(&o, 2, osc, NULL, 0.0, x, &in));
    if (!in)
        return 1e9;
    for (int k = 1; k <= nout; k++) {
        int rc = owt_integ_advance(in, 0.1 * k, x);
        CHECK_OK(rc);
        if (rc)
            break;
        traj[k - 1] = x[0];
        err = fmax(err, fabs(x[0] - exact(0.1 * k)));
    }
    owt_integ_free(&in);
    return err;
}

int main(void)
{
    static double tr[4][200];
    /* RK4 global error ~ C (w dt)^4 w t: at w dt = 0.0314, over 20 s, ~1e-7 */
    double e_rk4 = run(OWT_INTEG_RK4, 0.01, 0, tr[0], 200);
    double e_erk = run(OWT_INTEG_ARKODE_ERK, 0.01, 0, tr[1], 200);
    double e_dp = run(OWT_INTEG_ARKODE_DOPRI, 0.01, 1e-10, tr[2], 200);
    double e_bdf = run(OWT_INTEG_CVODE_BDF, 0.01, 1e-10, tr[3], 200);
    double d = 0;
    for (int k = 0; k < 200; k++)
        d = fmax(d, fabs(tr[0][k] - tr[1][k]));
    printf("max error vs closed form: rk4 %.3g, arkode-erk %.3g, dopri %.3g, bdf %.3g; "
           "erk vs rk4 %.3g\n",
           e_rk4, e_erk, e_dp, e_bdf, d);
    CHECK(e_rk4 < 1e-6);
    CHECK(e_erk < 1e-6);
    CHECK(e_dp < 1e-7);  /* rtol 1e-10 per step, ~2000 steps */
    CHECK(e_bdf < 1e-6); /* BDF at rtol 1e-10: global error of order 1e-8..1e-7 */
    CHECK(d < 1e-12);    /* same classical tableau: round-off only */
    /* halving dt divides the RK4 error by ~16 (4th order) */
    double e_half = run(OWT_INTEG_RK4, 0.005, 0, tr[0], 200);
    printf("rk4 order: error ratio %.2f (16 expected)\n", e_rk4 / e_half);
    CHECK(e_rk4 / e_half > 12 && e_rk4 / e_half < 20);
    /* names */
    enum owt_integ_method m;
    CHECK_OK(owt_integ_method_from_name("cvode-bdf", &m));
    CHECK_EQ_I64(m, OWT_INTEG_CVODE_BDF);
    CHECK_EQ_I64(owt_integ_method_from_name("euler", &m), OWT_E_NOTFOUND);
    /* a fatal RHS code comes back as is, through SUNDIALS too */
    for (int mm = 0; mm <= 3; mm++) {
        struct owt_integ_opts o;
        owt_integ_opts_default(&o);
        o.method = (enum owt_integ_method)mm;
        double x[2] = {0, 0};
        struct owt_integ *in = NULL;
        CHECK_OK(owt_integ_create(&o, 2, bad_rhs, NULL, 0.0, x, &in));
        if (in)
            CHECK_EQ_I64(owt_integ_advance(in, 1.0, x), OWT_E_RANGE);
        owt_integ_free(&in);
    }
    /* a time that does not advance is a range error */
    {
        struct owt_integ_opts o;
        owt_integ_opts_default(&o);
        double x[2] = {1, 0};
        struct owt_integ *in = NULL;
        CHECK_OK(owt_integ_create(&o, 2, osc, NULL, 0.0, x, &in));
        if (in)
            CHECK_EQ_I64(owt_integ_advance(in, 0.0, x), OWT_E_RANGE);
        owt_integ_free(&in);
    }
    return CHECK_DONE();
}
