/* test_aero_bem: the BEM rotor with the blade-torsion model on a rigid structure in steady
 * uniform wind, against the aeroelastic IEA-22 steady states (OpenFAST 5-24 m/s, HAWC2
 * 25 m/s; the section torsion model: the beam model's centrifugal terms need the deflected
 * blade, so its check is the coupled plant's test_steady), plus aerodynamic damping and the
 * schedule. The rigid-blade rotor against the
 * rigid-rotor references (WISDEM table, ROSCO surfaces): test_aero_bem_rigid. */
#include <math.h>

#include "aero_fixture.h"
#include "check.h"
#include "owt/aero.h"
#include "owt/cfg.h"
#include "owt/wind.h"

struct point {
    double wind_mps, power_W, thrust_N;
};

static void run_point(struct owt_aero *a, double v, double pitch, double omega, double az0,
                      struct owt_aero_out *o, double *pn[3], double *pt[3])
{
    struct owt_wind *w = NULL;
    CHECK_OK(owt_wind_steady(v, owt_aero_hub_height_m(a), 0.0, &w));
    owt_aero_set_wind(a, w);
    struct owt_aero_in in = {.t_s = 0.0, .rotor_speed_radps = omega};
    for (int j = 0; j < 3; j++) {
        in.azimuth_rad[j] = az0 + 2.0 * M_PI * j / 3.0;
        in.pitch_rad[j] = pitch;
        o->pn_Npm[j] = pn[j];
        o->pt_Npm[j] = pt[j];
    }
    /* the static blade twist is a fixed point carried from call to call: repeat the call
     * so that a steady state is converged (2 passes each, ~0.05 of the error left per call) */
    for (int k = 0; k < 12; k++)
        CHECK_OK(owt_aero_loads(a, &in, o));
}

static void loads_conv(struct owt_aero *a, const struct owt_aero_in *in, struct owt_aero_out *o)
{
    for (int k = 0; k < 12; k++) /* ~0.05 of the twist's error is left per call */
        CHECK_OK(owt_aero_loads(a, in, o));
}

static void test_references(size_t n, double *pn[3], double *pt[3])
{
    /* Reference: the aeroelastic IEA-22 steady states, mechanical power and thrust, at each
     * row's pitch and rotor speed: OpenFAST (steady_state.csv, 3-24 m/s, BeamDyn blades) and
     * HAWC2 (steady_state_hawc2.csv, 3-25 m/s). The points -- 5, 8, rated (11 m/s,
     * the last row below 22 MW), 15, 20 and 25 m/s (OpenFAST: its last row, 24) -- within
     * 5 % of both tables; every other row within 6 % (measured: OpenFAST -5.52 % power at
     * 13 m/s, -5.38 % thrust at 12; docs/model-aero.md has the table). */
    /* the section model (torsion_model: section, aero_centre: reference_axis): each element's
     * moment about its own shear centre. The beam model (config/aero.yaml) on this rigid
     * structure keeps the undeflected cone, whose centrifugal part overstates the twist
     * above rated (OpenFAST -7.4 % power at 13 m/s); with the deflected blades of the coupled
     * plant it is within 3 % (test_steady). */
    struct owt_cfg *cfg = NULL;
    struct owt_aero *a = aero_fixture(&cfg, "torsion_model=section;aero_centre=reference_axis");
    char path[1024];
    struct owt_csv *ss = NULL, *h2 = NULL;
    struct owt_diag d = {0};
    if (!a || owt_aero_n_elements(a) != n) {
        CHECK(a != NULL && owt_aero_n_elements(a) == n);
        owt_aero_free(&a);
        owt_cfg_free(&cfg);
        return;
    }
    CHECK_OK(owt_csv_load(check_source_path(path, sizeof path, "config/iea22/steady_state.csv"),
                          &ss, &d));
    CHECK_OK(owt_csv_load(
        check_source_path(path, sizeof path, "config/iea22/steady_state_hawc2.csv"), &h2, &d));
    if (!ss || !h2) {
        owt_aero_free(&a);
        owt_cfg_free(&cfg);
        return;
    }
    const struct owt_csv *tabs[2] = {ss, h2};
    const char *names[2] = {"OpenFAST", "HAWC2"};
    const double marks[] = {5, 8, 11, 15, 20, 24, 25};
    double worst_mark = 0.0, worst_all = 0.0;
    for (int tb = 0; tb < 2; tb++) {
        const struct owt_csv *t = tabs[tb];
        for (size_t row = 0; row < owt_csv_rows(t); row++) {
            double v = owt_csv_num(t, row, (size_t)owt_csv_col(t, "wind_speed_mps"));
            double p_ref = owt_csv_num(t, row, (size_t)owt_csv_col(t, "mech_power_W"));
            double t_ref = owt_csv_num(t, row, (size_t)owt_csv_col(t, "thrust_N"));
            double pitch = owt_csv_num(t, row, (size_t)owt_csv_col(t, "pitch_deg")) * M_PI / 180.0;
            double omega =
                owt_csv_num(t, row, (size_t)owt_csv_col(t, "rotor_speed_rpm")) * M_PI / 30.0;
            int mark = 0;
            for (size_t m = 0; m < sizeof marks / sizeof marks[0]; m++)
                mark |= fabs(v - marks[m]) < 1e-6 && (marks[m] != 24 || tb == 0) &&
                        (marks[m] != 25 || tb == 1);
            if (tb == 0 || v > 24.5) {
                /* the schedule (OpenFAST, then the HAWC2 25 m/s row) reproduces its nodes */
                double sp, so;
                CHECK_OK(owt_aero_schedule(a, v, &sp, &so));
                CHECK_NEAR(sp, pitch, 1e-12);
                CHECK_NEAR(so, omega, 1e-12);
            }
            struct owt_aero_out o;
            run_point(a, v, pitch, omega, 0.0, &o, pn, pt);
            double ep = o.power_W / p_ref - 1, et = o.thrust_N / t_ref - 1;
            printf("%-8s V=%4.1f  P=%8.3f MW (ref %8.3f, %+5.2f %%)  T=%8.1f kN (ref %8.1f, %+5.2f "
                   "%%)%s\n",
                   names[tb], v, o.power_W / 1e6, p_ref / 1e6, 100 * ep, o.thrust_N / 1e3,
                   t_ref / 1e3, 100 * et, mark ? "  *" : "");
            double tol = mark ? 0.05 : 0.06;
            CHECK_REL(o.power_W, p_ref, tol);
            CHECK_REL(o.thrust_N, t_ref, tol);
            double e = fmax(fabs(ep), fabs(et));
            if (mark)
                worst_mark = fmax(worst_mark, e);
            worst_all = fmax(worst_all, e);
            CHECK_EQ_U64(o.unconverged, 0);
            /* power is torque times speed, and the totals are the quadrature of the loads */
            CHECK_REL(o.power_W, o.torque_Nm * omega, 1e-12);
            double tq = 0.0;
            for (int j = 0; j < 3; j++)
                for (size_t i = 0; i < n; i++)
                    tq += owt_aero_element_w_m(a)[i] * pt[j][i] * owt_aero_element_r_m(a)[i];
            /* rplane = r cos(precone) + prebend sin(precone) differs from r by < 0.3 % */
            CHECK_REL(tq, o.torque_Nm, 0.01);
            /* uniform wind, rigid rotor: all blades see the same loads */
            CHECK_NEAR(pn[1][n / 2], pn[0][n / 2], 1e-9 * fabs(pn[0][n / 2]));
        }
    }
    printf("largest |dP|, |dT|: %.2f %% at the issue's points (*), %.2f %% over all rows\n",
           100 * worst_mark, 100 * worst_all);
    owt_csv_free(&ss);
    owt_csv_free(&h2);
    owt_aero_free(&a);
    owt_cfg_free(&cfg);
}

/* docs/design.md facts at 25 m/s, 21.92 deg, 7.061 rpm: OpenFAST with flexible (BeamDyn)
 * blades about 21.2 MW / 1067 kN; with ElastoDyn's modal blades, which cannot twist,
 * about 39 MW. A rigid rotor (torsion off) must reproduce the latter: it is the same
 * BEM without blade torsion. The former is reported (the HAWC2 row at 21.86 deg gives
 * 23.15 MW, so the flexible references themselves spread by 9 %). */
static void test_design_point(struct owt_aero *a, size_t n, double *pn[3], double *pt[3])
{
    struct owt_aero_out o;
    run_point(a, 25.0, 21.92 * M_PI / 180.0, 7.061 * M_PI / 30.0, 0.3, &o, pn, pt);
    printf("V=25.0 DESIGN point, torsion: P=%8.3f MW (OpenFAST/BeamDyn 21.2)  T=%8.1f kN (1067)\n",
           o.power_W / 1e6, o.thrust_N / 1e3);
    CHECK_EQ_U64(o.unconverged, 0);
    /* the static twist toward feather at the tip is a couple of degrees */
    const double *tw = owt_aero_torsion_rad(a, 0);
    printf("tip elastic twist %.2f deg\n", tw[n - 1] * 180.0 / M_PI);
    CHECK(tw[n - 1] < -1.0 * M_PI / 180.0 && tw[n - 1] > -5.0 * M_PI / 180.0);
    struct owt_cfg *cfg2 = NULL;
    struct owt_aero *rigid = aero_fixture(&cfg2, "torsion_passes_count=0");
    if (rigid) {
        run_point(rigid, 25.0, 21.92 * M_PI / 180.0, 7.061 * M_PI / 30.0, 0.3, &o, pn, pt);
        printf("V=25.0 DESIGN point, rigid:   P=%8.3f MW (OpenFAST/ElastoDyn ~39)  T=%8.1f kN\n",
               o.power_W / 1e6, o.thrust_N / 1e3);
        /* 5 %: "about 39 MW" is quoted to two digits */
        CHECK_REL(o.power_W, 39e6, 0.05);
        CHECK_EQ_U64(o.unconverged, 0);
        CHECK_NEAR(owt_aero_torsion_rad(rigid, 0)[n - 1], 0.0, 0.0);
    }
    owt_aero_free(&rigid);
    owt_cfg_free(&cfg2);
}

/* Aerodynamic damping: a hub moving downwind at 0.5 m/s lowers thrust; the slope
 * dT/dv_hub (N per m/s) equals -dT/dV at fixed pitch and speed, since only the
 * relative axial velocity enters. Checked at 15 m/s by a central difference in V. */
static void test_aero_damping(struct owt_aero *a, size_t n, double *pn[3], double *pt[3])
{
    double v = 15.0, pitch, omega;
    CHECK_OK(owt_aero_schedule(a, v, &pitch, &omega));
    struct owt_aero_out o0, op, om;
    run_point(a, v + 0.5, pitch, omega, 0.0, &op, pn, pt);
    run_point(a, v - 0.5, pitch, omega, 0.0, &om, pn, pt);
    double dTdV = (op.thrust_N - om.thrust_N) / 1.0;
    struct owt_wind *w = NULL;
    CHECK_OK(owt_wind_steady(v, 170.0, 0.0, &w));
    owt_aero_set_wind(a, w);
    struct owt_aero_in in = {.rotor_speed_radps = omega, .hub_vel_fa_mps = 0.5};
    for (int j = 0; j < 3; j++) {
        in.azimuth_rad[j] = 2.0 * M_PI * j / 3.0;
        in.pitch_rad[j] = pitch;
        o0.pn_Npm[j] = o0.pt_Npm[j] = NULL;
    }
    loads_conv(a, &in, &o0);
    double t_plus = o0.thrust_N;
    in.hub_vel_fa_mps = -0.5;
    loads_conv(a, &in, &o0);
    double damp_Nspm = -(t_plus - o0.thrust_N) / 1.0;
    printf("aero damping at 15 m/s: %.1f kN s/m (dT/dV %.1f kN s/m)\n", damp_Nspm / 1e3,
           dTdV / 1e3);
    CHECK(damp_Nspm > 0.0);
    /* identical relative inflow, so equal to round-off of the root find (1e-10 rad) */
    CHECK_REL(damp_Nspm, dTdV, 1e-6);
    /* flap velocity on every element has the same effect as the hub velocity */
    static double fv[1024];
    for (size_t i = 0; i < n; i++)
        fv[i] = 0.5;
    in.hub_vel_fa_mps = 0.0;
    for (int j = 0; j < 3; j++)
        in.flap_vel_mps[j] = fv;
    loads_conv(a, &in, &o0);
    CHECK_REL(o0.thrust_N, t_plus, 1e-9);
}

/* Parked rotor (stopped, blades feathered to 88 deg, 30 m/s): no induction (tip-speed
 * ratio 0 < induction_off_tsr_ratio), so the loads are those of the bare airfoils and
 * smooth in the blades' own edgewise velocity through zero, where the tangential inflow
 * changes sign (a per-element switch between the momentum solution and the bare
 * airfoil there pumped the edge mode until the run diverged). The edgewise force
 * opposes the edgewise velocity: positive aerodynamic damping on both sides of zero. */
static void test_parked(struct owt_aero *a, size_t n, double *pn[3], double *pt[3])
{
    struct owt_wind *w = NULL;
    CHECK_OK(owt_wind_steady(30.0, 170.0, 0.0, &w));
    owt_aero_set_wind(a, w);
    static double ev[1024];
    const double vel[] = {-1.0, -0.1, -1e-3, 0.0, 1e-3, 0.1, 1.0};
    double fe[7];
    for (int k = 0; k < 7; k++) {
        struct owt_aero_in in = {.rotor_speed_radps = 0.0};
        struct owt_aero_out o;
        for (size_t i = 0; i < n; i++)
            ev[i] = vel[k] * owt_aero_element_r_m(a)[i] / 142.0;
        for (int j = 0; j < 3; j++) {
            in.azimuth_rad[j] = 2.0 * M_PI * j / 3.0;
            in.pitch_rad[j] = 88.0 * M_PI / 180.0;
            in.edge_vel_mps[j] = ev;
            o.pn_Npm[j] = pn[j];
            o.pt_Npm[j] = pt[j];
        }
        loads_conv(a, &in, &o);
        CHECK_EQ_U64(o.unconverged, 0);
        fe[k] = 0.0; /* edgewise force of blade 1 */
        for (size_t i = 0; i < n; i++)
            fe[k] += owt_aero_element_w_m(a)[i] * pt[0][i];
    }
    printf("parked 88 deg, 30 m/s: blade edgewise force %.1f kN at rest, damping %.1f kN s/m\n",
           fe[3] / 1e3, -(fe[5] - fe[1]) / 0.2 / 1e3);
    for (int k = 0; k + 1 < 7; k++)
        CHECK(fe[k + 1] < fe[k]); /* decreasing: positive damping */
    /* no jump at zero: the +-1e-3 m/s difference is the slope's, within 20 % */
    double slope = (fe[5] - fe[1]) / 0.2, jump = (fe[4] - fe[2]) / 2e-3;
    CHECK_REL(jump, slope, 0.2);
}

/* the induction weight is continuous in the tip-speed ratio at both ends of its blend
 * (1 and 2 by default): 11 m/s, 5 deg */
static void test_induction_blend(struct owt_aero *a)
{
    struct owt_wind *w = NULL;
    CHECK_OK(owt_wind_steady(11.0, 170.0, 0.0, &w));
    owt_aero_set_wind(a, w);
    const double lam[] = {1.0, 2.0};
    for (int k = 0; k < 2; k++) {
        double th[2];
        for (int sgn = 0; sgn < 2; sgn++) {
            struct owt_aero_in in = {.rotor_speed_radps =
                                         (lam[k] + (sgn ? 1e-7 : -1e-7)) * 11.0 / 142.0};
            struct owt_aero_out o;
            for (int j = 0; j < 3; j++) {
                in.azimuth_rad[j] = 2.0 * M_PI * j / 3.0;
                in.pitch_rad[j] = 5.0 * M_PI / 180.0;
                o.pn_Npm[j] = o.pt_Npm[j] = NULL;
            }
            loads_conv(a, &in, &o);
            th[sgn] = o.thrust_N;
        }
        CHECK_REL(th[1], th[0], 1e-5);
    }
}

/* generator law: k w^2 with k = rated torque / rated speed^2 (schedule's last speed,
 * 7.061 rpm), capped at the rated 31.2197 MN m */
static void test_gen_law(struct owt_aero *a)
{
    double wr = 7.061099588 * M_PI / 30.0; /* HAWC2 row at 25 m/s, the schedule's last */
    CHECK_NEAR(owt_aero_gen_torque_Nm(a, wr), 31.2197e6, 1.0);
    CHECK_NEAR(owt_aero_gen_torque_Nm(a, 0.5 * wr), 0.25 * 31.2197e6, 1.0);
    CHECK_NEAR(owt_aero_gen_torque_Nm(a, 2.0 * wr), 31.2197e6, 1.0);
    CHECK_NEAR(owt_aero_gen_torque_Nm(a, -1.0), 0.0, 0.0);
}

/* Robustness (Ning 2014: a bracket always exists): a turbulent field and random
 * states far from the schedule -- pitch -5..60 deg, rotor 0..0.9 rad/s, hub and blade
 * velocities +-4 m/s -- never leave an element unconverged, and every load is finite. */
static void test_robustness(struct owt_aero *a, size_t n, double *pn[3], double *pt[3])
{
    struct owt_wind_turb_params tp;
    owt_wind_turb_defaults(&tp, 18.0, 60.0, 5);
    tp.ny = tp.nz = 7;
    struct owt_wind *w = NULL;
    CHECK_OK(owt_wind_generate(&tp, &w));
    owt_aero_set_wind(a, w);
    uint64_t x = 88172645463325252u;
    static double fv[3][1024], ev[3][1024];
    unsigned bad = 0, nonfinite = 0;
    double first_thrust = 0.0;
    for (int pass = 0; pass < 2; pass++) {
        owt_aero_reset(a);
        x = 88172645463325252u;
        for (int k = 0; k < 300; k++) {
            double u[8];
            for (int q = 0; q < 8; q++) { /* xorshift64, uniform [0, 1) */
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                u[q] = (double)(x >> 11) * 0x1.0p-53;
            }
            struct owt_aero_in in = {.t_s = 0.2 * k,
                                     .rotor_speed_radps = 0.9 * u[0],
                                     .hub_vel_fa_mps = 8.0 * (u[1] - 0.5),
                                     .hub_vel_ss_mps = 8.0 * (u[2] - 0.5)};
            struct owt_aero_out o;
            for (int j = 0; j < 3; j++) {
                in.azimuth_rad[j] = 2.0 * M_PI * (u[3] + j / 3.0);
                in.pitch_rad[j] = (-5.0 + 65.0 * u[4 + j]) * M_PI / 180.0;
                for (size_t i = 0; i < n; i++) {
                    fv[j][i] = 8.0 * (u[7] - 0.5) * owt_aero_element_r_m(a)[i] / 142.0;
                    ev[j][i] = -fv[j][i];
                }
                in.flap_vel_mps[j] = fv[j];
                in.edge_vel_mps[j] = ev[j];
                o.pn_Npm[j] = pn[j];
                o.pt_Npm[j] = pt[j];
            }
            CHECK_OK(owt_aero_loads(a, &in, &o));
            bad += o.unconverged;
            for (int j = 0; j < 3; j++)
                for (size_t i = 0; i < n; i++)
                    nonfinite += !isfinite(pn[j][i]) || !isfinite(pt[j][i]);
            if (k == 299 && pass == 0)
                first_thrust = o.thrust_N;
            if (k == 299 && pass == 1) /* reset: the same history, the same bits */
                CHECK(o.thrust_N == first_thrust);
        }
    }
    CHECK_EQ_U64(bad, 0);
    CHECK_EQ_U64(nonfinite, 0);
}

int main(void)
{
    struct owt_cfg *cfg = NULL;
    struct owt_aero *a = aero_fixture(&cfg, NULL);
    if (!a)
        return CHECK_DONE();
    size_t n = owt_aero_n_elements(a);
    CHECK(n == 30); /* the default: 6 Gauss panels of 5 points (gauss_panels_count) */
    {
        struct owt_diag d0 = {0};
        CHECK_OK(owt_cfg_check_unused(cfg, &d0)); /* every key of config/aero.yaml is read */
    }
    static double pn_s[3][1024], pt_s[3][1024];
    double *pn[3] = {pn_s[0], pn_s[1], pn_s[2]}, *pt[3] = {pt_s[0], pt_s[1], pt_s[2]};

    /* quadrature weights integrate dr from the hub to the tip */
    double wsum = 0.0;
    for (size_t i = 0; i < n; i++)
        wsum += owt_aero_element_w_m(a)[i];
    CHECK_NEAR(wsum, 142.0 - 4.2, 1e-9);
    test_references(n, pn, pt);
    test_design_point(a, n, pn, pt);
    test_aero_damping(a, n, pn, pt);
    test_parked(a, n, pn, pt);
    test_induction_blend(a);
    test_gen_law(a);
    test_robustness(a, n, pn, pt);
    owt_aero_free(&a);
    CHECK(a == NULL);
    owt_cfg_free(&cfg);
    return CHECK_DONE();
}
