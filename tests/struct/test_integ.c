/* test_integ.c: the integrators on a damped oscillator with a closed-form solution, inputs
 * that jump at the step boundaries, a restart, the error mapping at the SUNDIALS boundary,
 * and the vector kernels of the SUNDIALS backends against the serial vector's own. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../../src/struct/integ_impl.h"
#include "../../src/struct/integ_sun.h"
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

/* the oscillator driven by a force held over each advance call (a plant input) */
static double g_force;

static int osc_forced(double t, const double *x, double *xd, void *u)
{
    osc(t, x, xd, u);
    xd[1] += g_force;
    return 0;
}

/* advance to 0.05 k with the force changed at each call; into traj (n values) */
static void run_forced(enum owt_integ_method m, double dt, double *traj, int n)
{
    struct owt_integ_opts o;
    owt_integ_opts_default(&o);
    o.method = m;
    o.dt_s = dt;
    double x[2] = {0.3, -0.2};
    struct owt_integ *in = NULL;
    CHECK_OK(owt_integ_create(&o, 2, osc_forced, NULL, 0.0, x, &in));
    for (int k = 1; in && k <= n; k++) {
        g_force = 5.0 * sin(0.7 * k) + (k % 3 == 0 ? 4.0 : -1.0);
        CHECK_OK(owt_integ_advance(in, 0.05 * k, x));
        traj[k - 1] = x[0];
    }
    owt_integ_free(&in);
}

/* Inputs that jump at every step (the simulator's held loads and commands): each step of
 * arkode-erk starts from f(t_n, y_n) with the new input, so it is the in-house RK4 to
 * round-off, with one step per call (dt 0.05) and with five (dt 0.01). A first stage
 * reused from the step before (SUNDIALS 6.4.1's ARK_FULLRHS_END, integ_arkode.c) differs by
 * the input jump times dt. */
static void test_input_jumps(void)
{
    enum { N = 120 };
    static double a[N], b[N];
    for (int pass = 0; pass < 2; pass++) {
        const double dt = pass ? 0.01 : 0.05;
        run_forced(OWT_INTEG_RK4, dt, a, N);
        run_forced(OWT_INTEG_ARKODE_ERK, dt, b, N);
        double d = 0, amax = 0;
        for (int k = 0; k < N; k++) {
            d = fmax(d, fabs(a[k] - b[k]));
            amax = fmax(amax, fabs(a[k]));
        }
        printf("forced, dt %g: |erk - rk4| %.3g (|x| up to %.3g)\n", dt, d, amax);
        CHECK(amax > 0.05);
        CHECK(d < 1e-13);
    }
}

/* A restart (owt_integ_reset) mid-run gives the bits of a fresh integrator from that state. */
static void test_reset(void)
{
    for (int mm = 0; mm <= 4; mm++) {
        struct owt_integ_opts o;
        owt_integ_opts_default(&o);
        o.method = (enum owt_integ_method)mm;
        double x[2] = {1, 0}, y[2] = {0.25, 0.5}, xa[2], xb[2];
        struct owt_integ *in = NULL, *fresh = NULL;
        CHECK_OK(owt_integ_create(&o, 2, osc, NULL, 0.0, x, &in));
        CHECK_OK(owt_integ_create(&o, 2, osc, NULL, 0.7, y, &fresh));
        if (in && fresh) {
            CHECK_OK(owt_integ_advance(in, 0.5, xa));
            CHECK_OK(owt_integ_reset(in, 0.7, y));
            CHECK_OK(owt_integ_advance(in, 1.2, xa));
            CHECK_OK(owt_integ_advance(fresh, 1.2, xb));
            /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): the bits, on purpose */
            CHECK(!memcmp(xa, xb, sizeof xa));
            CHECK_NEAR(owt_integ_time(in), 1.2, 0.0);
        }
        owt_integ_free(&in);
        owt_integ_free(&fresh);
    }
}

/* the bits of n values */
static int same_bits(N_Vector a, N_Vector b)
{
    return !memcmp(N_VGetArrayPointer(a), N_VGetArrayPointer(b),
                   (size_t)N_VGetLength(a) * sizeof(sunrealtype));
}

static void fill(N_Vector v, int seed)
{
    sunrealtype *d = N_VGetArrayPointer(v);
    for (sunindextype i = 0; i < N_VGetLength(v); i++) {
        const int k = (int)i * 7 + seed * 13;
        d[i] = k % 5 == 0 ? (k % 2 ? -0.0 : 0.0) : sin(0.37 * k + seed) * pow(10.0, k % 7 - 3);
    }
}

/* The kernels of owt_integ_sun_fast_ops (integ_sun.c) give the serial vector's bits for
 * every case of its operations: the special coefficients of N_VLinearSum (+-1, 0, a == b,
 * a == -b), results written over an operand, 1 to 6 terms of N_VLinearCombination with z
 * apart from or equal to a term, odd and even lengths. */
static void test_fast_ops(void)
{
    SUNContext ctx = NULL;
    CHECK_OK(SUNContext_Create(NULL, &ctx));
    if (!ctx)
        return;
    static const sunrealtype coef[] = {1.0, -1.0, 0.0, 0.5, -0.5, 0.3, -0.3, 2.0, 1e-3};
    const int nc = (int)(sizeof coef / sizeof coef[0]);
    long cases = 0;
    for (int len = 1; len <= 29; len += 7) {
        N_Vector ref = N_VNew_Serial(len, ctx), fast = N_VNew_Serial(len, ctx);
        CHECK(ref && fast);
        if (!ref || !fast)
            break;
        owt_integ_sun_fast_ops(fast);
        N_Vector X[6], F[6]; /* the operands, and their clones with the kernels */
        for (int k = 0; k < 6; k++) {
            X[k] = N_VClone(ref);
            F[k] = N_VClone(fast);
        }
        for (int ia = 0; ia < nc; ia++) {
            /* scale, const */
            fill(X[0], ia), fill(F[0], ia);
            N_VScale_Serial(coef[ia], X[0], ref);
            N_VScale(coef[ia], F[0], fast);
            CHECK(same_bits(ref, fast));
            N_VScale_Serial(coef[ia], X[0], X[0]);
            N_VScale(coef[ia], F[0], F[0]);
            CHECK(same_bits(X[0], F[0]));
            N_VConst_Serial(coef[ia], ref);
            N_VConst(coef[ia], fast);
            CHECK(same_bits(ref, fast));
            cases += 3;
            for (int ib = 0; ib < nc; ib++)
                for (int alias = 0; alias < 3; alias++) { /* z apart, z = x, z = y */
                    const sunrealtype a = coef[ia], b = ib == nc - 1 ? -a : coef[ib];
                    fill(X[0], 1), fill(X[1], 2), fill(ref, 3);
                    fill(F[0], 1), fill(F[1], 2), fill(fast, 3);
                    N_Vector zr = alias == 1 ? X[0] : alias == 2 ? X[1] : ref;
                    N_Vector zf = alias == 1 ? F[0] : alias == 2 ? F[1] : fast;
                    N_VLinearSum_Serial(a, X[0], b, X[1], zr);
                    N_VLinearSum(a, F[0], b, F[1], zf);
                    CHECK(same_bits(zr, zf));
                    cases++;
                }
        }
        for (int nvec = 1; nvec <= 6; nvec++)
            for (int alias = 0; alias < 3; alias++) { /* z apart, z = X[0], z = X[last] */
                for (int rot = 0; rot < nc; rot++) {
                    sunrealtype c[6];
                    for (int k = 0; k < nvec; k++) {
                        c[k] = coef[(rot + 2 * k) % nc];
                        fill(X[k], k + rot), fill(F[k], k + rot);
                    }
                    fill(ref, 9), fill(fast, 9);
                    N_Vector zr = alias == 1 ? X[0] : alias == 2 ? X[nvec - 1] : ref;
                    N_Vector zf = alias == 1 ? F[0] : alias == 2 ? F[nvec - 1] : fast;
                    CHECK_OK(N_VLinearCombination_Serial(nvec, c, X, zr));
                    CHECK_OK(N_VLinearCombination(nvec, c, F, zf));
                    CHECK(same_bits(zr, zf));
                    cases++;
                }
            }
        fill(X[0], 4), fill(X[1], 5), fill(F[0], 4), fill(F[1], 5);
        const sunrealtype nr = N_VWrmsNorm_Serial(X[0], X[1]), nf = N_VWrmsNorm(F[0], F[1]);
        /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): the bits, on purpose */
        CHECK(!memcmp(&nr, &nf, sizeof nr));
        for (int k = 0; k < 6; k++) {
            N_VDestroy(X[k]);
            N_VDestroy(F[k]);
        }
        N_VDestroy(ref);
        N_VDestroy(fast);
    }
    printf("vector kernels: %ld cases bit for bit\n", cases);
    SUNContext_Free(&ctx);
}

/* arkode-erk3 (Kutta's third-order table): order 3, three RHS evaluations per step counted
 * (the setup's f(t_n, y_n), in the simulator the memo of the previous output, and two
 * stages), and on the undamped oscillator the amplitude after N steps is |R(i w dt)|^N with
 * R(z) = 1 + z + z^2/2 + z^3/6, i.e. |R(iy)|^2 = 1 - y^4/12 + y^6/36: the numerical
 * damping docs/model.md section 6 quotes per mode. */
static double w_undamped;

static int osc_undamped(double t, const double *x, double *xd, void *u)
{
    (void)t, (void)u;
    xd[0] = x[1];
    xd[1] = -w_undamped * w_undamped * x[0];
    return 0;
}

static void test_erk3(void)
{
    double tr[200];
    const double e1 = run(OWT_INTEG_ARKODE_ERK3, 0.01, 0, tr, 200);
    const double e2 = run(OWT_INTEG_ARKODE_ERK3, 0.005, 0, tr, 200);
    printf("arkode-erk3: error vs closed form %.3g, order ratio %.2f (8 expected)\n", e1, e1 / e2);
    CHECK(e1 < 2e-4);
    CHECK(e1 / e2 > 7 && e1 / e2 < 9);
    /* the stability function on the imaginary axis, y = w dt = 0.29 (the 4.6 Hz pile modes
     * at 100 Hz) and 0.9 */
    static const double ys[] = {0.2896, 0.9};
    for (int k = 0; k < 2; k++) {
        const double dt = 0.01, y = ys[k];
        w_undamped = y / dt;
        struct owt_integ_opts o;
        owt_integ_opts_default(&o);
        o.method = OWT_INTEG_ARKODE_ERK3;
        o.dt_s = dt;
        double x[2] = {1, 0};
        struct owt_integ *in = NULL;
        CHECK_OK(owt_integ_create(&o, 2, osc_undamped, NULL, 0.0, x, &in));
        if (!in)
            return;
        const int nstep = 100;
        CHECK_OK(owt_integ_advance(in, nstep * dt, x));
        struct owt_integ_stats st;
        owt_integ_stats(in, &st);
        CHECK_EQ_I64(st.steps, nstep);
        CHECK_EQ_I64(st.rhs_evals, 3 * nstep);
        owt_integ_free(&in);
        /* the energy norm x^2 + (x'/w)^2 shrinks by |R|^2 per step */
        const double amp = sqrt(x[0] * x[0] + x[1] * x[1] / (w_undamped * w_undamped));
        const double y2 = y * y, r2 = 1.0 - y2 * y2 / 12.0 + y2 * y2 * y2 / 36.0;
        const double expect = pow(r2, 0.5 * nstep);
        printf("arkode-erk3: w dt %.4g, amplitude after %d steps %.12g (|R|^N %.12g), numerical "
               "damping ratio %.3e\n",
               y, nstep, amp, expect, -0.5 * log(r2) / y);
        CHECK_REL(amp, expect, 1e-12);
    }
}

/* arkode-erk3 runs in-house (integ_erk3.c) with ERKStep's arithmetic: against ERKStep with
 * the same table (integ_arkode.c, the backend it replaced) the same bits, step after step,
 * with an input jumping at every call, one step per call (dt 0.05), five (dt 0.01), and a
 * grid that does not divide the call interval (dt 0.013: four unequal last steps). */
static void test_erk3_bits(void)
{
    static const double dts[] = {0.05, 0.01, 0.013};
    for (int p = 0; p < 3; p++) {
        struct owt_integ_opts o;
        owt_integ_opts_default(&o);
        o.method = OWT_INTEG_ARKODE_ERK3;
        o.dt_s = dts[p];
        double xa[2] = {0.3, -0.2}, xb[2] = {0.3, -0.2};
        struct owt_integ *a = NULL, *b = NULL;
        CHECK_OK(owt_integ_create(&o, 2, osc_forced, NULL, 0.0, xa, &a));
        CHECK_OK(
            owt_integ_create_ops(&owt_integ_arkode_erk3_ops, &o, 2, osc_forced, NULL, 0.0, xb, &b));
        int same = a && b;
        for (int k = 1; same && k <= 200; k++) {
            g_force = 5.0 * sin(0.7 * k) + (k % 3 == 0 ? 4.0 : -1.0);
            CHECK_OK(owt_integ_advance(a, 0.05 * k, xa));
            CHECK_OK(owt_integ_advance(b, 0.05 * k, xb));
            /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): the bits, on purpose */
            same = !memcmp(xa, xb, sizeof xa) && owt_integ_time(a) == owt_integ_time(b);
        }
        struct owt_integ_stats sa, sb;
        if (a && b) {
            owt_integ_stats(a, &sa);
            owt_integ_stats(b, &sb);
            CHECK_EQ_I64(sa.steps, sb.steps);
            CHECK_EQ_I64(sa.rhs_evals, sb.rhs_evals);
        }
        printf("arkode-erk3 in-house vs ERKStep, dt %g: %s after 200 calls (x %.6g)\n", dts[p],
               same ? "the same bits" : "DIFFERENT", xa[0]);
        CHECK(same);
        owt_integ_free(&a);
        owt_integ_free(&b);
    }
}

int main(void)
{
    test_erk3();
    test_erk3_bits();
    test_input_jumps();
    test_reset();
    test_fast_ops();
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
    for (int mm = 0; mm <= 4; mm++) {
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
