/* test_modal.c: modal analysis (numerical Jacobian + LAPACK dgeev) of the structural model:
 * a one-mode cantilever against its Rayleigh quotient, the IEA-22 first tower modes fixed
 * at the mudline, at the transition piece, and on the paper's soil, soil stiffness and
 * damping trends. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "sim_fixture.h"
#include "owt/cfg.h"
#include "owt/err.h"
#include "owt/modal.h"
#include "owt/model.h"
#include "owt/simulator.h"
#include "owt/soil.h"

static struct owt_modal_result R;

static struct owt_sim *make_sim(const char *const *sets, int fixed, double xi)
{
    struct owt_sim_opts o;
    owt_sim_opts_default(&o);
    o.fixed_base = fixed;
    o.soil_damping_ratio = xi;
    return sim_fixture(sets, &o);
}

static double mode_f(struct owt_model *m, const char *name, double *zeta)
{
    if (zeta) /* NaN, so that a failed analysis fails the checks of zeta too */
        *zeta = NAN;
    if (owt_modal_analyze(m, 0.0, NULL, &R))
        return NAN;
    int k = owt_modal_find(&R, name);
    if (k < 0)
        return NAN;
    if (zeta)
        *zeta = R.mode[k].damping_ratio;
    return R.mode[k].freq_Hz;
}

/* A clamped tower without rotor has one fore-aft coordinate: the modal frequency must be
 * sqrt(K/M) of that coordinate (central differences of a linear RHS: 1e-7 relative). */
static void test_single_mode(void)
{
    struct owt_model_params p;
    owt_model_params_default(&p);
    p.rotor = 0;
    p.fixed_base = 1;
    p.p_delta = 0;
    p.tower_damping_fa_ratio = 0.01;
    p.tower_damping_ss_ratio = 0.02;
    p.z_tip_m = -20, p.z_mudline_m = -10, p.z_flex_base_m = 0;
    p.z_tower_top_m = 100, p.z_hub_m = 100, p.z_tower_base_m = 0;
    p.n_seg = 2;
    p.seg[0] = (struct owt_model_seg){-20, 0, 5e3, 5e3, 1e12, 1e12, 1e12, 1e12, 0, 0};
    p.seg[1] = (struct owt_model_seg){0, 100, 5e3, 5e3, 1e12, 1e12, 2e12, 2e12, 0, 0};
    p.n_point = 1;
    p.point[0] = (struct owt_model_point){.mass_kg = 3e5, .z_m = 100};
    struct owt_model *m = NULL;
    struct owt_diag d;
    CHECK_OK(owt_model_create(&p, &m, &d));
    if (!m)
        return;
    double gm, gk, z;
    owt_model_tower_gen(m, &gm, &gk);
    double f = mode_f(m, "tower_fa_1", &z);
    CHECK_REL(f, sqrt(gk / gm) / (2 * M_PI), 1e-7);
    CHECK_NEAR(z, 0.01, 1e-7);
    double fs = mode_f(m, "tower_ss_1", &z);
    CHECK_REL(fs, sqrt(2.0) * f, 1e-7); /* EI_ss = 2 EI_fa */
    CHECK_NEAR(z, 0.02, 1e-7);
    CHECK_EQ_U64(R.n_modes, 2);
    owt_model_free(&m);
}

/* IEA-22, parked rotor, the RNA a rigid body on the tower top (config/turbine.yaml
 * rna_rigid). Fixed at the mudline: OpenFAST free decays 0.1555 Hz FA / 0.1564 Hz SS
 * (issue 15), asserted within 2 %; published 0.16 Hz; FE beam with the rigid RNA and gravity
 * 0.1565 Hz FA, SS 0.1555 Hz with the rotor locked (the rotor's polar inertia rides the
 * roll here, as with a prescribed rotor speed). Before the RNA rotated with the tower-top
 * slope (point masses on the axis) the one-shape Rayleigh estimate gave 0.1642 / 0.1647 Hz,
 * above the FE value; the rotary inertia of the RNA brings it to 0.1558 / 0.1553 Hz (with
 * the 6 deg tilt and 4 deg cone; 0.1560 / 0.1553 untilted). The
 * paper's point-mass RNA (rna_rigid false, config/paper/turbine.yaml) keeps 0.1642. */
static void test_iea22(void)
{
    const char *parked[] = {"simulation.rotor_speed_rpm=0", NULL};
    struct owt_sim *s = make_sim(parked, 1, -1);
    CHECK(s != NULL);
    if (!s)
        return;
    double zf, zs;
    double f_fix = mode_f(owt_sim_model(s), "tower_fa_1", &zf);
    double f_fix_ss = mode_f(owt_sim_model(s), "tower_ss_1", &zs);
    int kf = owt_modal_find(&R, "blade_flap_coll"), ke = owt_modal_find(&R, "blade_edge_coll");
    printf("fixed base (mudline): tower_fa_1 %.4f Hz (zeta %.4f), tower_ss_1 %.4f Hz; "
           "flap coll %.4f, edge coll %.4f Hz\n",
           f_fix, zf, f_fix_ss, kf >= 0 ? R.mode[kf].freq_Hz : NAN,
           ke >= 0 ? R.mode[ke].freq_Hz : NAN);
    CHECK_REL(f_fix, 0.1555, 0.02);
    CHECK_REL(f_fix_ss, 0.1564, 0.02);
    CHECK_REL(f_fix, 0.1565, 0.02);    /* FE, rigid RNA, gravity */
    CHECK_REL(f_fix_ss, 0.1555, 0.02); /* FE, rotor locked */
    CHECK_NEAR(zf, 0.001, 2e-4); /* the configured 0.1 % (blade coupling shifts it slightly) */
    owt_sim_free(&s);

    /* the paper's rigid pile up to the TP, tower clamped at +15 m: OpenFAST 0.2053 Hz (issue
     * 15, asserted within 3 %), FE 0.2126 Hz (0.2224 Hz with the point-mass RNA) */
    const char *tp[] = {"simulation.rotor_speed_rpm=0", "turbine.flex_base_m=15", NULL};
    s = make_sim(tp, 1, -1);
    CHECK(s != NULL);
    if (!s)
        return;
    double f_tp = mode_f(owt_sim_model(s), "tower_fa_1", NULL);
    printf("fixed base (TP, +15 m): tower_fa_1 %.4f Hz\n", f_tp);
    CHECK_REL(f_tp, 0.2053, 0.03);
    owt_sim_free(&s);

    /* SPI on the paper's silty clay: softer than the mudline clamp; soil damping raises the
     * first mode's damping ratio (c = 2 xi k_t / omega1 at the mode's own frequency gives
     * roughly xi times the share of the mode's strain energy in the soil). */
    double z0, z8;
    s = make_sim(parked, 0, 0.0);
    CHECK(s != NULL);
    if (!s)
        return;
    double f_spi = mode_f(owt_sim_model(s), "tower_fa_1", &z0);
    owt_sim_free(&s);
    s = make_sim(parked, 0, 0.08);
    CHECK(s != NULL);
    if (!s)
        return;
    double f_spi8 = mode_f(owt_sim_model(s), "tower_fa_1", &z8);
    printf("SPI (silty clay): tower_fa_1 %.4f Hz zeta %.4f (xi 0), %.4f Hz zeta %.4f (xi 0.08); "
           "omega1 %.4f rad/s\n",
           f_spi, z0, f_spi8, z8, owt_sim_omega1_radps(s));
    CHECK(f_spi < f_fix);
    CHECK(f_spi > 0.10);
    CHECK(z8 > z0 + 0.005);
    CHECK_REL(owt_sim_omega1_radps(s), 2 * M_PI * f_spi, 1e-6);
    owt_sim_free(&s);
}

/* With a very stiff soil (initial p-y modulus x 1e4) the SPI frequency tends to the
 * mudline-clamped one from below: within 1 %. */
static void test_stiff_soil(void)
{
    const char *parked[] = {"simulation.rotor_speed_rpm=0", NULL};
    struct owt_sim *s = make_sim(parked, 1, -1);
    if (!s)
        return;
    double f_fix = mode_f(owt_sim_model(s), "tower_fa_1", NULL);
    struct owt_model_params p = *owt_model_params(owt_sim_model(s));
    owt_sim_free(&s);
    p.fixed_base = 0;
    struct owt_model *m = NULL;
    struct owt_diag d;
    CHECK_OK(owt_model_create(&p, &m, &d));
    static struct owt_soil soil;
    struct owt_soil_params sp;
    owt_soil_params_default(&sp);
    sp.n_layers = 1;
    sp.layers[0] = (struct owt_soil_layer){OWT_SOIL_SOFT_CLAY, 0, 45, 9600, 70000, 0.007, 0.5,
                                           500.0 * 1e4,        0, 0,  0};
    CHECK_OK(owt_soil_init(&sp, &soil, &d));
    struct owt_model_loads L = {&soil, 1.0, NULL, 0, NULL};
    CHECK_OK(owt_model_set_loads(m, &L));
    double f = mode_f(m, "tower_fa_1", NULL);
    printf("stiff soil: tower_fa_1 %.5f Hz, mudline clamp %.5f Hz\n", f, f_fix);
    CHECK(f <= f_fix * (1 + 1e-6));
    CHECK_REL(f, f_fix, 0.01);
    owt_model_free(&m);
}

/* Blade integrals against config/iea22/reference_results.md section 4: the Rayleigh quotient of the
 * non-rotating blade (blade_struct.csv) with the ElastoDyn mode-shape polynomials
 * (blade_modes.csv flap1, edge1) is 0.398 Hz flap and 0.542 Hz edge. A cyclic blade mode of
 * the parked rotor on a fixed base does not move the hub in its own direction, so it is
 * the isolated blade's: within 0.3 % (the reference is given to 3 digits). */
static void test_blade_rayleigh(void)
{
    const char *parked[] = {"simulation.rotor_speed_rpm=0", "turbine.blade_gravity=false", NULL};
    struct owt_sim *s = make_sim(parked, 1, -1);
    if (!s)
        return;
    struct owt_model_params p = *owt_model_params(owt_sim_model(s));
    owt_sim_free(&s);
    const double fl[5] = {-0.0207477693, 2.58013806, -5.24715376, 6.5884824, -2.90071893};
    const double ed[5] = {0.48056319, 1.92056694, -4.51219652, 5.43369989, -2.32263351};
    memcpy(p.flap_shape_coef, fl, sizeof fl);
    memcpy(p.edge_shape_coef, ed, sizeof ed);
    struct owt_model *m = NULL;
    struct owt_diag d;
    CHECK_OK(owt_model_create(&p, &m, &d));
    if (!m)
        return;
    double ff = mode_f(m, "blade_flap_cyc_1", NULL), fe = mode_f(m, "blade_edge_cyc_1", NULL);
    printf("blade (ElastoDyn shapes, parked): flap %.4f Hz (ref 0.398), edge %.4f Hz (ref 0.542)\n",
           ff, fe);
    CHECK_REL(ff, 0.398, 0.003);
    CHECK_REL(fe, 0.542, 0.003);
    owt_model_free(&m);
}

/* Issue 4: the aerodynamic damping of the first fore-aft mode at an operating point. 25 m/s
 * steady wind, the schedule's pitch and speed, SPI on the paper clay (soil damping 0.8 %):
 * measured zeta 10.1 % (docs/model.md 7: c/(2 M omega) with c = dT/dv ~ 0.27 MN s/m); the
 * parked rotor in the same wind (blades 90 deg, stopped) keeps 0.43 %, without aero 0.31 %. */
static void test_aero_damping(void)
{
    const char *op[] = {"simulation.use_aero=true", "wind.kind=steady", "wind.hub_speed_mps=25",
                        "simulation.schedule_wind_mps=25", NULL};
    const char *pk[] = {"simulation.use_aero=true", "wind.kind=steady",
                        "wind.hub_speed_mps=25",    "simulation.rotor_speed_rpm=0",
                        "simulation.pitch_deg=90",  NULL};
    double zo = NAN, zp = NAN, fo, fp;
    struct owt_sim *s = make_sim(op, 0, 0.008);
    CHECK(s != NULL);
    if (!s)
        return;
    fo = mode_f(owt_sim_model(s), "tower_fa_1", &zo);
    for (size_t i = 0; i < R.n_modes; i++) /* every mode of the operating rotor is damped */
        CHECK(R.mode[i].damping_ratio > 0.0);
    owt_sim_free(&s);
    s = make_sim(pk, 0, 0.008);
    CHECK(s != NULL);
    if (!s)
        return;
    fp = mode_f(owt_sim_model(s), "tower_fa_1", &zp);
    owt_sim_free(&s);
    printf(
        "tower_fa_1 at 25 m/s, SPI 0.8 %%: operating %.4f Hz zeta %.4f, parked %.4f Hz zeta %.4f\n",
        fo, zo, fp, zp);
    CHECK(zo > 0.05 && zo < 0.20);
    CHECK(zp > 0.0 && zp < 0.01);
    CHECK(fo > 0.12 && fo < 0.16 && fp > 0.12 && fp < 0.16);
}

/* With a tuned nacelle absorber the start-up modal analysis for the soil dashpots' omega1
 * runs with the damper locked (the tuned mass splits the tower mode in two otherwise, and
 * the simulator refused to start): the 20 t on the nacelle lower omega1 a little (measured
 * 0.8602 vs 0.8658 rad/s without the damper, i.e. -0.65 %, about the mass ratio / 2). */
static void test_omega1_damper(void)
{
    const char *plain[] = {"simulation.rotor_speed_rpm=0", NULL};
    const char *tmd[] = {"simulation.rotor_speed_rpm=0", "turbine.damper.enabled=true",
                         "turbine.damper.stiffness_Npm=14664", "turbine.damper.damping_Nspm=2178",
                         NULL};
    struct owt_sim *s = make_sim(plain, 0, 0.008);
    CHECK(s != NULL);
    if (!s)
        return;
    double w0 = owt_sim_omega1_radps(s);
    owt_sim_free(&s);
    s = make_sim(tmd, 0, 0.008);
    CHECK(s != NULL); /* failed before: "no first fore-aft mode found" */
    if (!s)
        return;
    double w1 = owt_sim_omega1_radps(s);
    owt_sim_free(&s);
    printf("soil omega1: %.5f rad/s, with the absorber locked %.5f rad/s\n", w0, w1);
    CHECK(w1 < w0 && w1 > 0.98 * w0);
}

/* Multi-blade coordinates (owt_modal_analyze_mbc). (1) A stopped rotor: the same modes as the
 * plain analysis (a similarity transform). (2) Turning at 7.06 rpm without aerodynamics: the
 * cyclic blade modes appear in the fixed frame as backward and forward whirl at f -+ Omega/2pi
 * (measured flap 0.3439 / 0.5794 Hz about the frozen 0.4614, edge 0.4720 / 0.7098). (3) With
 * the rotor at 3 m/s (fixed base): the first flap family's damping against the OpenFAST
 * rotor-only Campbell data (bw / coll / fw 26.4 / 25.1 / 23.0 %, edge 1.7 / 1.6 %): measured
 * 31.6 / 27.4 / 28.0 %, edge 1.76 / 1.57 %; the tower fore-aft mode as in the frozen analysis. */
static void test_mbc(void)
{
    static struct owt_modal_result a, b;
    const char *parked[] = {"simulation.rotor_speed_rpm=0", NULL};
    struct owt_sim *s = make_sim(parked, 0, 0.008);
    CHECK(s != NULL);
    if (!s)
        return;
    CHECK_OK(owt_modal_analyze(owt_sim_model(s), 0.0, NULL, &a));
    CHECK_OK(owt_modal_analyze_mbc(owt_sim_model(s), 12, &b));
    CHECK_EQ_U64(a.n_modes, b.n_modes);
    for (size_t k = 0; k < a.n_modes && k < b.n_modes; k++) {
        CHECK_REL(b.mode[k].freq_Hz, a.mode[k].freq_Hz, 1e-9);
        CHECK_NEAR(b.mode[k].damping_ratio, a.mode[k].damping_ratio, 1e-9);
    }
    owt_sim_free(&s);

    const char *turning[] = {"simulation.schedule_wind_mps=15", NULL};
    s = make_sim(turning, 1, -1);
    CHECK(s != NULL);
    if (!s)
        return;
    const double fr = owt_model_params(owt_sim_model(s))->rotor_speed_radps / (2 * M_PI);
    CHECK_OK(owt_modal_analyze(owt_sim_model(s), 0.0, NULL, &a));
    CHECK_OK(owt_modal_analyze_mbc(owt_sim_model(s), 12, &b));
    owt_sim_free(&s);
    const char *fam[2] = {"blade_flap", "blade_edge"};
    for (int f = 0; f < 2; f++) {
        char nb[32], nf[32], nc[32];
        snprintf(nb, sizeof nb, "%s_bw", fam[f]);
        snprintf(nf, sizeof nf, "%s_fw", fam[f]);
        snprintf(nc, sizeof nc, "%s_cyc_1", fam[f]);
        int ib = owt_modal_find(&b, nb), iw = owt_modal_find(&b, nf), ic = owt_modal_find(&a, nc);
        CHECK(ib >= 0 && iw >= 0 && ic >= 0);
        if (ib < 0 || iw < 0 || ic < 0)
            continue;
        double fb = b.mode[ib].freq_Hz, fw = b.mode[iw].freq_Hz, fc = a.mode[ic].freq_Hz;
        printf("%s at %.4f Hz rotor: bw %.4f, fw %.4f Hz (frozen cyclic %.4f)\n", fam[f], fr, fb,
               fw, fc);
        CHECK_REL(fw - fb, 2.0 * fr, 0.02);
        CHECK_REL(0.5 * (fw + fb), fc, 0.01);
    }

    const char *op3[] = {"simulation.use_aero=true", "wind.kind=steady", "wind.hub_speed_mps=3",
                         "simulation.schedule_wind_mps=3", NULL};
    s = make_sim(op3, 1, -1);
    CHECK(s != NULL);
    if (!s)
        return;
    CHECK_OK(owt_modal_analyze(owt_sim_model(s), 0.0, NULL, &a));
    CHECK_OK(owt_modal_analyze_mbc(owt_sim_model(s), 12, &b));
    owt_sim_free(&s);
    const char *nm[5] = {"blade_flap_bw", "blade_flap_coll", "blade_flap_fw", "blade_edge_bw",
                         "blade_edge_fw"};
    const double of_zeta[5] = {0.264, 0.251, 0.230, 0.017, 0.016};
    for (int k = 0; k < 5; k++) {
        int i = owt_modal_find(&b, nm[k]);
        CHECK(i >= 0);
        if (i < 0)
            continue;
        printf("3 m/s %-16s %.4f Hz zeta %.4f (OpenFAST rotor-only %.3f)\n", nm[k],
               b.mode[i].freq_Hz, b.mode[i].damping_ratio, of_zeta[k]);
        /* within a third of the reference (a different structural model: one assumed shape
         * per blade direction, a flexible tower; OpenFAST with unsteady aerodynamics) */
        CHECK_REL(b.mode[i].damping_ratio, of_zeta[k], 0.33);
    }
    int t0 = owt_modal_find(&a, "tower_fa_1"), t1 = owt_modal_find(&b, "tower_fa_1");
    CHECK(t0 >= 0 && t1 >= 0);
    if (t0 >= 0 && t1 >= 0) {
        CHECK_REL(b.mode[t1].freq_Hz, a.mode[t0].freq_Hz, 0.01);
        CHECK_REL(b.mode[t1].damping_ratio, a.mode[t0].damping_ratio, 0.05);
    }
}

int main(void)
{
    test_mbc();
    test_omega1_damper();
    test_aero_damping();
    test_blade_rayleigh();
    test_single_mode();
    test_iea22();
    test_stiff_soil();
    return CHECK_DONE();
}
