/* test_sim.c: the simulator: tower-base and mudline moments by force summation against a
 * static hub force (M = F x arm), fixed-step RK4 (ARKODE ERKStep and in-house) against the
 * adaptive Dormand-Prince 5(4) and CVODE BDF, bit-identical repeat runs, no allocation in
 * the step. */
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "sim_fixture.h"
#include "owt/cfg.h"
#include "owt/err.h"
#include "owt/simulator.h"

static struct owt_sim *make_sim(const char *const *sets, const char *integrator, int fixed)
{
    struct owt_sim_opts o;
    owt_sim_opts_default(&o);
    o.integrator = integrator;
    o.fixed_base = fixed;
    return sim_fixture(sets, &o);
}

/* Parked rotor, heavy structural damping so the response settles, no waves, no P-delta
 * (soil damping 0.08, the paper's largest; much more makes the explicit RK4 at 0.01 s
 * unstable on the stiff pile modes, the case for cvode-bdf):
 * at rest every inertial force vanishes and force summation must give M = F x arm for
 * the hub force alone (tolerance 1 %, the tracker's; the residual motion after 60 s of
 * 70 %-damped response is far smaller). Both the fixed-base and the SPI models. */
static void test_static_moment(int fixed)
{
    const char *sets[] = {"simulation.use_waves=false",
                          "simulation.rotor_speed_rpm=0",
                          "simulation.hub_force.fa_N=1.0e6",
                          "simulation.hub_force.ss_N=4.0e5",
                          "simulation.hub_force.ramp_s=20",
                          "turbine.p_delta=false",
                          "turbine.tower_damping_fa_ratio=0.7",
                          "turbine.tower_damping_ss_ratio=0.7",
                          "turbine.blade_flap_damping_ratio=0.7",
                          "turbine.blade_edge_damping_ratio=0.7",
                          "soil.damping_ratio=0.08",
                          NULL};
    struct owt_sim *s = make_sim(sets, "arkode-erk", fixed);
    CHECK(s != NULL);
    if (!s)
        return;
    struct owt_sim_out o;
    int rc = 0;
    for (int k = 0; k < 6000 && !rc; k++)
        rc = owt_sim_step(s, NULL, &o);
    CHECK_OK(rc);
    const double arm_tb = 170.0 - 15.0, arm_ml = 170.0 + 34.0;
    /* plus the overhanging RNA's weight (rigid RNA: g sum m x, g sum m y; docs/model.md 2a) */
    double ofa, oss;
    sim_fixture_overhang(owt_model_params(owt_sim_model(s)), &ofa, &oss);
    printf("%s: tower-base M_fa %.6g (F*arm %.6g), M_ss %.6g (%.6g); mudline M_fa %.6g (%.6g); "
           "nacelle %.4f m, accel %.2e m/s^2\n",
           fixed ? "fixed base" : "SPI", o.tower_base_moment_fa_Nm, 1e6 * arm_tb,
           o.tower_base_moment_ss_Nm, 4e5 * arm_tb, o.mudline_moment_fa_Nm, 1e6 * arm_ml,
           o.nacelle_disp_fa_m, o.nacelle_accel_fa_mps2);
    printf("  relative errors: %.2e %.2e %.2e %.2e\n",
           fabs(o.tower_base_moment_fa_Nm / (1e6 * arm_tb + ofa) - 1),
           fabs(o.tower_base_moment_ss_Nm / (4e5 * arm_tb + oss) - 1),
           fabs(o.mudline_moment_fa_Nm / (1e6 * arm_ml + ofa) - 1),
           fabs(o.mudline_moment_ss_Nm / (4e5 * arm_ml + oss) - 1));
    CHECK_REL(o.tower_base_moment_fa_Nm, 1e6 * arm_tb + ofa, 0.01);
    CHECK_REL(o.tower_base_moment_ss_Nm, 4e5 * arm_tb + oss, 0.01);
    CHECK_REL(o.mudline_moment_fa_Nm, 1e6 * arm_ml + ofa, 0.01);
    CHECK_REL(o.mudline_moment_ss_Nm, 4e5 * arm_ml + oss, 0.01);
    /* it did bend: the tower coordinate moved. Before the rigid RNA this read
     * nacelle_disp_fa > 0.1 m; now 1 MN at the hub (+0.64 m fixed base) and the overhanging
     * RNA's weight with the coned blades (-0.62 m, test_rna) nearly cancel at the nacelle,
     * while the moments above carry the check */
    CHECK(fabs(o.q[6]) > 1e-3 || fabs(o.q[8]) > 1e-3);
    if (!fixed) /* the soil carries the whole hub force at rest */
        CHECK_REL(-o.soil_reaction_mudline_N[0], 1e6, 0.01);
    owt_sim_free(&s);
}

/* 20 s of the SPI model with the rotor turning, the regular wave and a sinusoidal hub
 * force near the tower frequency: nacelle displacement from each integrator against
 * ARKODE Dormand-Prince 5(4) at rtol 1e-10 (restarted at every step, as the inputs are
 * sample-and-hold). The RK4 truncation error at dt = 0.01 s, measured as the difference to
 * RK4 at 0.001 s, is 2e-5 m on a 3.7 m peak; assert 2e-5 of the peak (7e-5 m), three times
 * that. BDF (order <= 5, rtol 1e-9) gets the same bound. */
#define NSTEP 2000
static double traj[4][NSTEP];

static int run(const char *integ, double *out, const char *rtol)
{
    const char *sets[] = {"simulation.hub_force.kind=sine",
                          "simulation.hub_force.fa_N=8e5",
                          "simulation.hub_force.amplitude_N=3e5",
                          "simulation.hub_force.freq_Hz=0.14",
                          rtol,
                          NULL};
    struct owt_sim *s = make_sim(sets, integ, -1);
    if (!s)
        return -1;
    struct owt_sim_out o;
    int rc = 0;
    for (int k = 0; k < NSTEP && !rc; k++) {
        rc = owt_sim_step(s, NULL, &o);
        out[k] = o.nacelle_disp_fa_m;
    }
    owt_sim_free(&s);
    return rc;
}

static void test_integrators(void)
{
    CHECK_OK(run("arkode-dopri", traj[0], "simulation.rtol_ratio=1e-10"));
    CHECK_OK(run("arkode-erk", traj[1], "simulation.rtol_ratio=1e-6"));
    CHECK_OK(run("rk4", traj[2], "simulation.rtol_ratio=1e-6"));
    CHECK_OK(run("cvode-bdf", traj[3], "simulation.rtol_ratio=1e-9"));
    double peak = 0, e[4] = {0};
    for (int k = 0; k < NSTEP; k++) {
        peak = fmax(peak, fabs(traj[0][k]));
        for (int i = 1; i < 4; i++)
            e[i] = fmax(e[i], fabs(traj[i][k] - traj[0][k]));
    }
    double erk_rk4 = 0;
    for (int k = 0; k < NSTEP; k++)
        erk_rk4 = fmax(erk_rk4, fabs(traj[1][k] - traj[2][k]));
    printf("peak nacelle fa %.4f m; max |diff| vs dopri: arkode-erk %.3g, rk4 %.3g, cvode-bdf %.3g;"
           " arkode-erk vs rk4 %.3g\n",
           peak, e[1], e[2], e[3], erk_rk4);
    CHECK(peak > 0.5);
    CHECK(e[1] <= 2e-5 * peak);
    CHECK(e[2] <= 2e-5 * peak);
    CHECK(e[3] <= 2e-5 * peak);
    /* same RK4 tableau, different summation order: round-off only */
    CHECK(erk_rk4 <= 1e-9 * peak);
}

/* Two runs with identical inputs are bit-identical, and the step allocates nothing
 * (glibc mallinfo2 in-use bytes unchanged over 500 steps, after the first step). */
static void test_determinism(void)
{
    const char *sets[] = {"simulation.hub_force.kind=sine", "simulation.hub_force.amplitude_N=3e5",
                          "simulation.hub_force.freq_Hz=0.2", NULL};
    struct owt_sim *a = make_sim(sets, "arkode-erk", -1), *b = make_sim(sets, "arkode-erk", -1);
    CHECK(a && b);
    if (!a || !b)
        return;
    struct owt_sim_out oa, ob;
    CHECK_OK(owt_sim_step(a, NULL, &oa));
    CHECK_OK(owt_sim_step(b, NULL, &ob));
    struct mallinfo2 m0 = mallinfo2();
    int same = 1;
    for (int k = 0; k < 500; k++) {
        owt_sim_step(a, NULL, &oa);
        owt_sim_step(b, NULL, &ob);
        /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bit for bit is the assertion */
        same &= memcmp(&oa, &ob, sizeof oa) == 0;
    }
    struct mallinfo2 m1 = mallinfo2();
    CHECK(same);
    CHECK_EQ_U64(m1.uordblks, m0.uordblks);
    /* reset replays the same trajectory */
    struct owt_sim_out r;
    CHECK_OK(owt_sim_reset(a));
    for (int k = 0; k < 501; k++)
        owt_sim_step(a, NULL, &r);
    /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bit for bit is the assertion */
    CHECK(memcmp(&r.q, &oa.q, sizeof r.q) == 0);
    owt_sim_free(&a);
    owt_sim_free(&b);
}

/* Nacelle mass damper: a constant actuator force F on the damper mass (reaction -F on the
 * nacelle) is internal to everything above the tower base, so at rest it produces no
 * tower-base moment, the stroke is F/k inside the end-stops and k s + k_stop (s - stroke) = F
 * beyond them. Parked, no wind, no waves, fixed base, heavy damping. */
static void test_damper(void)
{
    const char *sets[] = {"simulation.use_waves=false",
                          "simulation.rotor_speed_rpm=0",
                          "simulation.hub_force.kind=none",
                          "turbine.p_delta=false",
                          "turbine.tower_damping_fa_ratio=0.7",
                          "turbine.tower_damping_ss_ratio=0.7",
                          "turbine.blade_flap_damping_ratio=0.7",
                          "turbine.blade_edge_damping_ratio=0.7",
                          "turbine.damper.enabled=true",
                          "turbine.damper.mass_kg=20000",
                          "turbine.damper.stiffness_Npm=20000",
                          "turbine.damper.damping_Nspm=40000",
                          "turbine.damper.stroke_m=2.0",
                          "turbine.damper.stop_stiffness_Npm=1e6",
                          "turbine.gravity_mps2=0",
                          NULL};
    const double F[2] = {10000.0, 100000.0};
    for (int c = 0; c < 2; c++) {
        struct owt_sim *s = make_sim(sets, "arkode-erk", 1);
        CHECK(s != NULL);
        if (!s)
            return;
        struct owt_sim_cmd cmd;
        memset(&cmd, 0, sizeof cmd);
        cmd.flags = OWT_CMD_DAMPER;
        cmd.damper_force_N[0] = F[c];
        cmd.damper_force_N[1] = -F[c];
        struct owt_sim_out o;
        int rc = 0;
        for (int k = 0; k < 4000 && !rc; k++)
            rc = owt_sim_step(s, &cmd, &o);
        CHECK_OK(rc);
        /* inside the stops: s = F/k; beyond: k s + k_stop (s - 2) = F */
        double want = F[c] / 2e4 <= 2.0 ? F[c] / 2e4 : (F[c] + 1e6 * 2.0) / (2e4 + 1e6);
        printf("damper F %.0f N: stroke %.5f / %.5f m (expected %.5f), tower-base M_fa %.3g Nm, "
               "nacelle %.2e m\n",
               F[c], o.damper_stroke_m[0], o.damper_stroke_m[1], want, o.tower_base_moment_fa_Nm,
               o.nacelle_disp_fa_m);
        CHECK_REL(o.damper_stroke_m[0], want, 1e-4);
        CHECK_REL(o.damper_stroke_m[1], -want, 1e-4);
        /* internal force: moment at rest ~0 (vs F x 150 m = 1.5e6..1.5e7 N m) */
        CHECK(fabs(o.tower_base_moment_fa_Nm) < 1e-3 * F[c] * 150.0);
        CHECK(fabs(o.nacelle_disp_fa_m) < 1e-6);
        owt_sim_free(&s);
    }
}

int main(void)
{
    test_damper();
    test_static_moment(1);
    test_static_moment(0);
    test_integrators();
    test_determinism();
    return CHECK_DONE();
}
