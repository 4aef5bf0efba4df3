/* test_fast.c: the structure's fast evaluation against its reference (owt_model_set_reference,
 * docs/model.md 3 "Fast evaluation"): the blades' entries as harmonics of the azimuth fitted at
 * creation against the column pairs formed at every evaluation.
 *
 * 1. M, C, K, f (owt_model_matrices) and the RHS at random states, azimuths and rotor speeds:
 *    the rigid RNA with tilt and cone (SPI, damper; prescribed speed and the rotor-speed DOF,
 *    the BEM rotor's loads in f), the paper's point-mass RNA, a fixed base: every entry of M,
 *    C, K within 1e-12 of its matrix's largest, f and the accelerations within 1e-10.
 * 2. (below, 3.) The 120 s turbulent case of test_spread (25 m/s, IEC A, SPI, damper, 100 Hz): RMS
 *    difference of the tower-base fore-aft moment and the nacelle fore-aft acceleration in % of
 *    their std (BENCHMARKS.md "Structure, fourth session"): rounding only, asserted < 1e-6 %. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "sim_fixture.h"
#include "owt/simulator.h"

#define NF OWT_MODEL_NF

static double maxabs(const double *a, int n)
{
    double v = 0.0;
    for (int i = 0; i < n; i++)
        v = fmax(v, fabs(a[i]));
    return v;
}

/* largest |a - b| over the largest |a| */
static double reldiff(const double *a, const double *b, int n)
{
    double d = 0.0;
    for (int i = 0; i < n; i++)
        d = fmax(d, fabs(a[i] - b[i]));
    const double s = maxabs(a, n);
    return s > 0.0 ? d / s : d;
}

static unsigned long lcg = 12345;
static double urand(double lo, double hi)
{
    lcg = lcg * 6364136223846793005UL + 1442695040888963407UL;
    return lo + (hi - lo) * (double)(lcg >> 11) / 9007199254740992.0;
}

/* random state: coordinates of 0.1-1 m (rad / 100 for the pile rotations), rates alike */
static void random_state(const struct owt_model *m, double *x)
{
    const size_t n = owt_model_n_dof(m), nx = owt_model_n_state(m);
    const int *act = owt_model_dof_index(m);
    for (size_t k = 0; k < n; k++) {
        const double sc = (act[k] == OWT_DOF_PILE_RX || act[k] == OWT_DOF_PILE_RY) ? 0.01 : 1.0;
        x[k] = sc * urand(-1.0, 1.0);
        x[n + k] = sc * urand(-1.0, 1.0);
    }
    if (nx > 2 * n) { /* azimuth and rotor speed */
        x[2 * n] = urand(0.0, 20.0);
        x[2 * n + 1] = urand(0.2, 1.2);
    }
}

static void check_case(const char *name, const char *const *sets, int fixed_base)
{
    struct owt_sim *s = fixed_base ? sim_fixture_fixed(sets) : sim_fixture(sets, NULL);
    CHECK(s != NULL);
    if (!s)
        return;
    struct owt_model *m = owt_sim_model(s);
    const size_t nx = owt_model_n_state(m);
    static double Mr[NF * NF], Cr[NF * NF], Kr[NF * NF], fr[NF];
    static double Mt[NF * NF], Ct[NF * NF], Kt[NF * NF], ft[NF];
    double worst[5] = {0, 0, 0, 0, 0};
    struct owt_sim_out o;
    CHECK_OK(owt_sim_step(s, NULL, &o)); /* the rotor's loads held */
    for (int c = 0; c < 40; c++) {
        double x[OWT_MODEL_MAX_X], xr[OWT_MODEL_MAX_X], xt[OWT_MODEL_MAX_X];
        random_state(m, x);
        const double t = urand(0.0, 30.0);
        owt_model_set_reference(m, 1);
        CHECK_OK(owt_model_matrices(m, t, x, Mr, Cr, Kr, fr));
        CHECK_OK(owt_model_rhs(m, t, x, xr));
        owt_model_set_reference(m, 0);
        CHECK_OK(owt_model_matrices(m, t, x, Mt, Ct, Kt, ft));
        CHECK_OK(owt_model_rhs(m, t, x, xt));
        const double d[5] = {reldiff(Mr, Mt, NF * NF), reldiff(Cr, Ct, NF * NF),
                             reldiff(Kr, Kt, NF * NF), reldiff(fr, ft, NF),
                             reldiff(xr, xt, (int)nx)};
        for (int i = 0; i < 5; i++)
            worst[i] = fmax(worst[i], d[i]);
    }
    printf("%s: largest difference / largest entry: M %.2e C %.2e K %.2e f %.2e xdot %.2e\n", name,
           worst[0], worst[1], worst[2], worst[3], worst[4]);
    for (int i = 0; i < 3; i++)
        CHECK(worst[i] <= 1e-12);
    /* f: the blades' centrifugal forces on the tower cancel over the rotor, so the largest
     * entry of the sum is far below its terms (point-mass RNA: 4e-12 of it) */
    CHECK(worst[3] <= 1e-10);
    CHECK(worst[4] <= 1e-10);
    owt_sim_free(&s);
}

/* 3. A new damper force after the outputs (a controller's command) reuses the memo's residual
 *    and factor: the RHS equals the full evaluation bit for bit. The generator torque (no
 *    rotor-speed DOF) does not enter it. */
static void check_force_memo(void)
{
    const char *sets[] = {"simulation.use_aero=true", "turbine.damper.enabled=true",
                          "wind.kind=steady", NULL};
    struct owt_sim *s = sim_fixture(sets, NULL);
    CHECK(s != NULL);
    if (!s)
        return;
    struct owt_model *m = owt_sim_model(s);
    const size_t nx = owt_model_n_state(m);
    struct owt_sim_out o;
    CHECK_OK(owt_sim_step(s, NULL, &o));
    int same = 1;
    for (int c = 0; c < 20; c++) {
        double x[OWT_MODEL_MAX_X], xa[OWT_MODEL_MAX_X], xb[OWT_MODEL_MAX_X];
        random_state(m, x);
        const double t = urand(0.0, 30.0);
        struct owt_model_in in;
        memset(&in, 0, sizeof in);
        in.damper_force_N[0] = urand(-1e5, 1e5);
        owt_model_set_input(m, &in);
        CHECK_OK(owt_model_rhs(m, t, x, xa));
        in.damper_force_N[0] = urand(-1e5, 1e5);
        in.damper_force_N[1] = urand(-1e5, 1e5);
        in.gen_torque_Nm = urand(0.0, 2e7);
        owt_model_set_input(m, &in);
        CHECK_OK(owt_model_rhs(m, t, x, xa));                          /* from the memo */
        CHECK_OK(owt_model_matrices(m, t, x, NULL, NULL, NULL, NULL)); /* drops the memo */
        CHECK_OK(owt_model_rhs(m, t, x, xb));
        /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bit for bit on purpose */
        same &= !memcmp(xa, xb, nx * sizeof *xa);
    }
    printf("damper force after the output: the memo's RHS %s the full one\n",
           same ? "equals" : "DIFFERS FROM");
    CHECK(same);
    owt_sim_free(&s);
}

#define NSTEP 12000 /* 120 s at 100 Hz */
static double mom_Nm[2][NSTEP], acc_mps2[2][NSTEP];

static int run(int reference, int slot)
{
    const char *sets[] = {SIM_TURB25_CASE, NULL};
    struct owt_sim *s = sim_fixture(sets, NULL);
    CHECK(s != NULL);
    if (!s)
        return -1;
    owt_model_set_reference(owt_sim_model(s), reference);
    struct owt_sim_out o;
    for (int i = 0; i < NSTEP; i++) {
        if (owt_sim_step(s, NULL, &o)) {
            CHECK(0);
            owt_sim_free(&s);
            return -1;
        }
        mom_Nm[slot][i] = o.tower_base_moment_fa_Nm;
        acc_mps2[slot][i] = o.nacelle_accel_fa_mps2;
    }
    owt_sim_free(&s);
    return 0;
}

int main(void)
{
    const char *rigid[] = {"simulation.use_aero=true", "turbine.damper.enabled=true",
                           "wind.kind=steady", NULL};
    check_case("rigid RNA, SPI, damper", rigid, 0);
    check_case("rigid RNA, fixed base", rigid, 1);
    const char *rdof[] = {"simulation.use_aero=true", "simulation.rotor_speed_dof=true",
                          "wind.kind=steady", NULL};
    check_case("rigid RNA, rotor-speed DOF", rdof, 0);
    const char *paper[] = {"turbine.rna_rigid=false", "turbine.shaft_tilt_deg=0",
                           "turbine.precone_deg=0",   "simulation.use_aero=true",
                           "wind.kind=steady",        NULL};
    check_case("point-mass RNA", paper, 0);
    const char *nograv[] = {"turbine.blade_gravity=false", "turbine.p_delta=false", NULL};
    check_case("rigid RNA, no gravity, hub force", nograv, 0);
    check_force_memo();
    if (run(1, 0) || run(0, 1))
        return CHECK_DONE();
    const double em = sim_rms_pct(mom_Nm[0], mom_Nm[1], NSTEP),
                 ea = sim_rms_pct(acc_mps2[0], acc_mps2[1], NSTEP);
    printf("120 s turbulent case: tower-base FA moment %.3e %% of its std, nacelle FA "
           "acceleration %.3e %%\n",
           em, ea);
    CHECK(em <= 1e-6);
    CHECK(ea <= 1e-6);
    return CHECK_DONE();
}
