/* test_rna.c: the RNA as a rigid body on the tower top (turbine.rna_rigid, docs/model.md 2a).
 * 1. A uniform cantilever with the shape phi1 = h^2 (the exact deflection under a tip
 *    moment) and a tip mass overhanging by d: its weight's static moment m g d reaches the
 *    tower base (force summation) and bends the top to the closed-form slope M L / EI and
 *    deflection M L^2 / (2 EI) (1e-9).
 * 2. The IEA 22-MW RNA under gravity (fixed base, parked, start: static, no P-delta): the
 *    tower-base fore-aft moment is g sum m x of the nacelle (CM 5.85 m upwind), the hub and
 *    the blades (14 m upwind), and the side-side one g m_nac y_nac (1e-6); q7 equals that
 *    moment's generalized force over the model's K77 (1e-9).
 * 3. A generator-torque step of 20 MN m (rotor-speed DOF, rotor at 7.06 rpm, gravity off,
 *    tower side-side damping 30 % so it settles): the side-side tower-base moment goes from 0
 *    to -T (the reaction T e_x on the nacelle; M_ss = -M_x) within 1 %, and the nacelle's
 *    side-side displacement to the static closed form -T s8 a8 / K88 (s8 the tower-top slope
 *    per q8, a8 the hub row) within 2 %; it moves to -y (clockwise seen from upwind).
 * The frequencies (fixed base 0.1558 / 0.1553 Hz with tilt and precone against OpenFAST
 * 0.1555 / 0.1564 Hz, TP clamp 0.2054 against 0.2053 Hz) are asserted in test_modal; M symmetric positive definite
 * at 8 azimuths and energy conservation with the RNA terms on in test_model. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "sim_fixture.h"
#include "owt/integ.h"
#include "owt/model.h"
#include "owt/sim.h"
#include "owt/simulator.h"

#define NF OWT_MODEL_NF

static void test_cantilever_moment(void)
{
    const double len = 150.0, mpl = 10000.0, EI = 5e12, mt = 1e6, dx = -8.0, g = 9.80665;
    struct owt_model_params p;
    owt_model_params_default(&p);
    const double h2[5] = {1, 0, 0, 0, 0};
    memcpy(p.tower_shape_coef, h2, sizeof h2);
    p.rotor = 0;
    p.fixed_base = 1;
    p.p_delta = 0;
    p.rna_rigid = 1;
    p.z_tip_m = -20, p.z_mudline_m = -10, p.z_flex_base_m = 0;
    p.z_tower_top_m = len, p.z_hub_m = len, p.z_tower_base_m = 0;
    p.n_seg = 2;
    p.seg[0] = (struct owt_model_seg){-20, 0, mpl, mpl, EI, EI, EI, EI, 0, 0};
    p.seg[1] = (struct owt_model_seg){0, len, mpl, mpl, EI, EI, EI, EI, 0, 0};
    p.n_point = 1;
    p.point[0] =
        (struct owt_model_point){.mass_kg = mt, .z_m = len, .x_m = dx, .inertia_yy_kgm2 = 2e7};
    p.gauss_per_seg = 8;
    struct owt_model *m = NULL;
    struct owt_diag d;
    CHECK_OK(owt_model_create(&p, &m, &d));
    if (!m)
        return;
    double x[OWT_MODEL_MAX_X] = {0};
    CHECK_OK(owt_model_static_solve(m, 0.0, x));
    struct owt_sim_out y;
    memset(&y, 0, sizeof y);
    CHECK_OK(owt_model_output(m, 0.0, x, &y));
    const double M = mt * g * dx;
    const double slope = x[0] * 2.0 / len; /* phi1' = 2 h / L at the top */
    printf("cantilever: M_base %.9g (m g d %.9g), top slope %.9g (M L/EI %.9g), top %.9g m "
           "(M L^2/2EI %.9g)\n",
           y.tower_base_moment_fa_Nm, M, slope, M * len / EI, y.nacelle_disp_fa_m,
           M * len * len / (2 * EI));
    CHECK_REL(y.tower_base_moment_fa_Nm, M, 1e-9);
    CHECK_REL(slope, M * len / EI, 1e-9);
    CHECK_REL(x[0], M * len * len / (2 * EI), 1e-9);
    owt_model_free(&m);
}

static void test_iea_overhang(void)
{
    const char *sets[] = {"simulation.use_waves=false",      "simulation.rotor_speed_rpm=0",
                          "simulation.hub_force.kind=none",  "turbine.p_delta=false",
                          "simulation.initial.start=static", NULL};
    struct owt_sim *s = sim_fixture_fixed(sets);
    CHECK(s != NULL);
    if (!s)
        return;
    struct owt_model *m = owt_sim_model(s);
    const struct owt_model_params *p = owt_model_params(m);
    CHECK(p->rna_rigid == 1);
    double mfa, mss;
    sim_fixture_overhang(p, &mfa, &mss);
    const double mx = mfa / p->g_mps2, my = mss / p->g_mps2;
    struct owt_sim_out y;
    CHECK_OK(owt_sim_output(s, &y));
    const double g = p->g_mps2;
    printf("IEA 22-MW overhang: M_fa tower base %.6g N m (g sum m x %.6g), M_ss %.6g (%.6g); "
           "nacelle fa %.4f m\n",
           y.tower_base_moment_fa_Nm, g * mx, y.tower_base_moment_ss_Nm, g * my,
           y.nacelle_disp_fa_m);
    CHECK_REL(y.tower_base_moment_fa_Nm, g * mx, 1e-6);
    CHECK_REL(y.tower_base_moment_ss_Nm, g * my, 1e-6);
    CHECK_REL(y.mudline_moment_fa_Nm, g * mx, 1e-6);
    /* q7 = Q7 / K77 with Q7 = g sum m x * s7 */
    double K[NF * NF], xs[OWT_MODEL_MAX_X] = {0}, d1;
    CHECK_OK(owt_model_matrices(m, 0.0, xs, NULL, NULL, K, NULL));
    owt_model_shape(p->tower_shape_coef, 1.0, &d1, NULL);
    const double s7 = d1 / (p->z_tower_top_m - p->z_flex_base_m);
    CHECK_REL(y.q[6], g * mx * s7 / K[6 * NF + 6], 1e-9);
    CHECK(y.nacelle_disp_fa_m < -0.05); /* the overhang tips the top upwind */
    owt_sim_free(&s);
}

static void test_gen_torque(void)
{
    const char *sets[] = {"simulation.use_waves=false",
                          "simulation.hub_force.kind=none",
                          "simulation.rotor_speed_dof=true",
                          "simulation.rotor_speed_rpm=7.061",
                          "turbine.gravity_mps2=0",
                          "turbine.tower_damping_ss_ratio=0.3",
                          "turbine.blade_edge_damping_ratio=0.3",
                          "turbine.shaft_tilt_deg=0",
                          "turbine.precone_deg=0",
                          NULL}; /* the roll is the spin axis untilted */
    struct owt_sim *s = sim_fixture_fixed(sets);
    CHECK(s != NULL);
    if (!s)
        return;
    struct owt_model *m = owt_sim_model(s);
    const struct owt_model_params *p = owt_model_params(m);
    const double T = 20e6;
    struct owt_sim_cmd cmd;
    memset(&cmd, 0, sizeof cmd);
    struct owt_sim_out y;
    double before = NAN;
    int rc = 0;
    for (int k = 0; k < 2500 && !rc; k++) {
        if (k == 100) {
            cmd.flags = OWT_CMD_GEN_TORQUE;
            cmd.gen_torque_Nm = T;
        }
        rc = owt_sim_step(s, k >= 100 ? &cmd : NULL, &y);
        if (k == 99)
            before = y.tower_base_moment_ss_Nm;
    }
    CHECK_OK(rc);
    double K[NF * NF], xs[OWT_MODEL_MAX_X] = {0}, d1;
    CHECK_OK(owt_model_matrices(m, 0.0, xs, NULL, NULL, K, NULL));
    const double L = p->z_tower_top_m - p->z_flex_base_m;
    const double ph = owt_model_shape(p->tower_shape_coef, 1.0, &d1, NULL), s8 = d1 / L;
    const double a8 = ph + (p->z_hub_m - p->z_tower_top_m) * s8;
    const double uss = -T * s8 * a8 / K[7 * NF + 7];
    printf("generator torque %.3g N m: M_ss tower base %.6g before, %.6g after 24 s (-T %.6g); "
           "nacelle ss %.5f m (closed form %.5f), rotor %.4f rad/s\n",
           T, before, y.tower_base_moment_ss_Nm, -T, y.nacelle_disp_ss_m, uss, y.rotor_speed_radps);
    CHECK(fabs(before) < 1e-3 * T);
    CHECK_REL(y.tower_base_moment_ss_Nm, -T, 0.01);
    CHECK_REL(y.mudline_moment_ss_Nm, -T, 0.01);
    CHECK_REL(y.nacelle_disp_ss_m, uss, 0.02);
    CHECK(y.nacelle_disp_ss_m < 0);
    owt_sim_free(&s);
}

/* 4. Gyroscopic moment: the rotor spinning at 0.74 rad/s under a prescribed tower-top pitch
 *    rate theta' = 0.01 rad/s (q7' = theta' / s7, nothing else moving): the blades' inertial
 *    forces put I_x Omega theta' about z on the tower top (I_x = 3 int m r^2; 1e-9), nothing
 *    about x, and the moment flips with the rate; without the rate it is zero. */
static void test_gyro(void)
{
    const char *sets[] = {"simulation.use_waves=false",
                          "simulation.hub_force.kind=none",
                          "simulation.rotor_speed_rpm=7.061",
                          "turbine.gravity_mps2=0",
                          "turbine.shaft_tilt_deg=0",
                          "turbine.precone_deg=0",
                          NULL}; /* I_x Omega theta' is the untilted form */
    struct owt_sim *s = sim_fixture_fixed(sets);
    CHECK(s != NULL);
    if (!s)
        return;
    struct owt_model *m = owt_sim_model(s);
    const struct owt_model_params *p = owt_model_params(m);
    const size_t n = owt_model_n_dof(m);
    double d1;
    owt_model_shape(p->tower_shape_coef, 1.0, &d1, NULL);
    const double s7 = d1 / (p->z_tower_top_m - p->z_flex_base_m), th = 0.01;
    double x[OWT_MODEL_MAX_X] = {0}, M0[3], M1[3], M2[3];
    CHECK_OK(owt_model_rotor_inertial_moment(m, 0.3, x, M0));
    x[n + 6] = th / s7; /* active index 6 = q7 (fixed base, rotor on) */
    CHECK_OK(owt_model_rotor_inertial_moment(m, 0.3, x, M1));
    x[n + 6] = -th / s7;
    CHECK_OK(owt_model_rotor_inertial_moment(m, 0.3, x, M2));
    /* I_x from the blade table, piecewise-linear m, r = hub radius + span */
    double ix = 0;
    for (size_t i = 0; i + 1 < p->n_blade; i++) {
        const double a = p->blade_span_m[i], b = p->blade_span_m[i + 1];
        for (int g = 0; g < 3; g++) { /* 3-point Gauss: exact for the cubic m r^2 */
            const double xg[3] = {-sqrt(0.6), 0, sqrt(0.6)}, wg[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
            const double sv = 0.5 * (a + b) + 0.5 * (b - a) * xg[g], r = p->hub_radius_m + sv;
            const double mv = p->blade_m_kgpm[i] +
                              (sv - a) / (b - a) * (p->blade_m_kgpm[i + 1] - p->blade_m_kgpm[i]);
            ix += 3.0 * 0.5 * (b - a) * wg[g] * mv * r * r;
        }
    }
    const double w = p->rotor_speed_radps, want = ix * w * th;
    printf("gyroscopic: I_x %.6g kg m^2, Omega %.4f rad/s, theta' %.3g rad/s: M_z %.6g N m "
           "(I_x Omega theta' %.6g), M_x %.3g, at rest %.3g\n",
           ix, w, th, M1[2], want, M1[0], M0[2]);
    CHECK_REL(M1[2], want, 1e-9);
    CHECK_REL(M2[2], -want, 1e-9);
    CHECK(fabs(M1[0]) < 1e-9 * want);
    CHECK(fabs(M0[2]) < 1e-9 * want);
    owt_sim_free(&s);
}

/* 5. Shaft tilt 6 deg and precone 4 deg in the structure (turbine.shaft_tilt_deg,
 *    precone_deg): the coned blades' CM sits sin(b) cos(t) int m r / int m upwind of the apex,
 *    so the static tower-base moment is g (sum m x + 3 (m_b x_apex - sin b cos t int m r))
 *    (1e-6); M symmetric positive definite at 8 azimuths with the rotor turning; without
 *    rotation, damping and loads the energy is conserved over 100 s (Dormand-Prince, 1e-9). */
static void test_tilt_cone(void)
{
    const char *sets[] = {"simulation.use_waves=false",      "simulation.rotor_speed_rpm=0",
                          "simulation.hub_force.kind=none",  "turbine.p_delta=false",
                          "turbine.shaft_tilt_deg=6",        "turbine.precone_deg=4",
                          "simulation.initial.start=static", NULL};
    struct owt_sim *s = sim_fixture_fixed(sets);
    CHECK(s != NULL);
    if (!s)
        return;
    struct owt_model *m = owt_sim_model(s);
    const struct owt_model_params *p = owt_model_params(m);
    double mfa, mss, mb = 0, mr = 0;
    sim_fixture_overhang(p, &mfa, &mss);
    for (size_t i = 0; i + 1 < p->n_blade; i++) { /* int m, int m r (m linear: exact) */
        const double a = p->blade_span_m[i], b = p->blade_span_m[i + 1], L = b - a;
        const double m0 = p->blade_m_kgpm[i], m1 = p->blade_m_kgpm[i + 1];
        const double r0 = p->hub_radius_m + a;
        mb += 0.5 * (m0 + m1) * L;
        mr += r0 * 0.5 * (m0 + m1) * L + L * L * (m0 / 6.0 + m1 / 3.0);
    }
    const double want = mfa; /* the helper includes the coned blades' CM */
    struct owt_sim_out y;
    CHECK_OK(owt_sim_output(s, &y));
    printf("tilt 6, cone 4: M_fa tower base %.6g N m (closed form %.6g), blade CM %.3f m "
           "upwind of the apex\n",
           y.tower_base_moment_fa_Nm, want, sin(p->precone_rad) * cos(p->shaft_tilt_rad) * mr / mb);
    CHECK_REL(y.tower_base_moment_fa_Nm, want, 1e-6);
    owt_sim_free(&s);

    /* M SPD at 8 azimuths, rotor turning, SPI with the damper */
    const char *sets2[] = {"turbine.shaft_tilt_deg=6", "turbine.precone_deg=4",
                           "turbine.damper.enabled=true", "simulation.use_waves=false", NULL};
    s = sim_fixture(sets2, NULL);
    CHECK(s != NULL);
    if (!s)
        return;
    m = owt_sim_model(s);
    const size_t n = owt_model_n_dof(m);
    const int *act = owt_model_dof_index(m);
    static double M[NF * NF], A[NF * NF];
    double x[OWT_MODEL_MAX_X] = {0};
    CHECK_EQ_U64(n, 14);
    for (int k = 0; k < 8; k++) {
        CHECK_OK(owt_model_matrices(m, 0.1 + k * 1.06, x, M, NULL, NULL, NULL));
        double asym = 0, mx = 0;
        for (size_t i = 0; i < n; i++)
            for (size_t jj = 0; jj < n; jj++) {
                A[i * n + jj] = M[act[i] * NF + act[jj]];
                asym = fmax(asym, fabs(M[act[i] * NF + act[jj]] - M[act[jj] * NF + act[i]]));
                mx = fmax(mx, fabs(A[i * n + jj]));
            }
        CHECK(asym <= 1e-12 * mx);
        CHECK_EQ_I64(LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', (lapack_int)n, A, (lapack_int)n), 0);
    }
    owt_sim_free(&s);

    /* energy: fixed base, parked, no damping, gravity and P-delta on */
    const char *sets3[] = {
        "turbine.shaft_tilt_deg=6",           "turbine.precone_deg=4",
        "simulation.use_waves=false",         "simulation.rotor_speed_rpm=0",
        "simulation.hub_force.kind=none",     "turbine.tower_damping_fa_ratio=0",
        "turbine.tower_damping_ss_ratio=0",   "turbine.blade_flap_damping_ratio=0",
        "turbine.blade_edge_damping_ratio=0", NULL};
    s = sim_fixture_fixed(sets3);
    CHECK(s != NULL);
    if (!s)
        return;
    m = owt_sim_model(s);
    const size_t n3 = owt_model_n_dof(m);
    double x3[OWT_MODEL_MAX_X] = {0};
    x3[6] = 0.5, x3[3] = 1.0, x3[0] = 0.3, x3[n3 + 7] = 0.05;
    double e0, emax;
    CHECK_OK(sim_fixture_energy_drift(m, x3, &e0, &emax, NULL));
    printf("tilt 6, cone 4: energy %.6g J, max drift %.3g (rel %.3g) over 100 s\n", e0, emax,
           emax / fabs(e0));
    CHECK(emax <= 1e-9 * fabs(e0));
    owt_sim_free(&s);
}

/* 6. The rotor's part of M, C, K on the tower and pile DOFs (q7..q12) is the same at every
 *    azimuth (three blades 120 deg apart: the first and second harmonics of each blade's
 *    terms cancel in the sum, so the model forms that block once, model_kin.c
 *    mdl_rotor_const): bit for bit at 8 azimuths, rotor turning at 7.06 rpm, tilt and
 *    precone on; the blade rows (q1..q6) do change with the azimuth. */
static void test_rotor_isotropic(void)
{
    const char *sets[] = {"turbine.damper.enabled=true", "simulation.use_waves=false",
                          "simulation.rotor_speed_rpm=7.061", NULL};
    struct owt_sim *s = sim_fixture(sets, NULL);
    CHECK(s != NULL);
    if (!s)
        return;
    struct owt_model *m = owt_sim_model(s);
    static double M[3][NF * NF], C[3][NF * NF], K[3][NF * NF];
    double x[OWT_MODEL_MAX_X] = {0};
    x[6] = 0.3, x[7] = -0.1; /* some tower deflection (the slope terms) */
    int same = 1, blade_moves = 0;
    for (int k = 0; k < 8; k++) {
        const int c = k == 0 ? 0 : 1;
        CHECK_OK(owt_model_matrices(m, 0.1 + k * 1.06, x, M[c], C[c], K[c], NULL));
        if (k == 0)
            continue;
        for (int i = 0; i < NF; i++)
            for (int jj = 0; jj < NF; jj++) {
                const int e = i * NF + jj, tw = i >= OWT_DOF_TWR_FA && jj >= OWT_DOF_TWR_FA;
                const int eq = M[0][e] == M[1][e] && C[0][e] == C[1][e] && K[0][e] == K[1][e];
                if (tw && !eq)
                    same = 0;
                if (!tw && !eq)
                    blade_moves = 1;
            }
    }
    printf("rotor on the tower and pile DOFs: %s at 8 azimuths; blade rows %s\n",
           same ? "the same" : "DIFFERENT", blade_moves ? "vary" : "DO NOT VARY");
    CHECK(same);
    CHECK(blade_moves);
    owt_sim_free(&s);
}

int main(void)
{
    test_rotor_isotropic();
    test_tilt_cone();
    test_gyro();
    test_cantilever_moment();
    test_iea_overhang();
    test_gen_torque();
    return CHECK_DONE();
}
