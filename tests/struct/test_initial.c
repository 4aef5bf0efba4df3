#define _POSIX_C_SOURCE 200809L /* setenv */
/* test_initial.c: initial conditions from the configuration (simulation.initial).
 * 1. A free decay started from an initial tower-top displacement (q7 or q8 = 0.5 m, from
 *    the static equilibrium so the blades' gravity sag does not ring too) oscillates at the
 *    frequency owt_modal_analyze() gives for the same model (within 1 %): fixed base
 *    fore-aft and side-side, SPI fore-aft.
 * 2. start: static under a constant hub force (parked rotor, SPI, soil springs nonlinear):
 *    the run starts settled (nacelle velocity < 1e-6 m/s over 10 s, against ~0.1 m/s from
 *    rest) and the tower-base moment is F x arm at once.
 * 3. start: static with the BEM rotor at 25 m/s (steady wind, fixed base, rotor turning):
 *    the fore-aft swing of the first 20 s is < 5 % of the one from rest.
 * 4. An unknown or inactive coordinate is a configuration error naming the key. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "sim_fixture.h"
#include "owt/modal.h"
#include "owt/model.h"
#include "owt/simulator.h"

#define MAXSETS 24

static struct owt_sim *make(const char *const *base, const char *const *extra, int fixed)
{
    const char *sets[MAXSETS];
    int n = 0;
    for (int k = 0; base && base[k] && n < MAXSETS - 1; k++)
        sets[n++] = base[k];
    for (int k = 0; extra && extra[k] && n < MAXSETS - 1; k++)
        sets[n++] = extra[k];
    sets[n] = NULL;
    struct owt_sim_opts o;
    owt_sim_opts_default(&o);
    o.fixed_base = fixed;
    return sim_fixture(sets, &o);
}

/* frequency from the upward zero crossings of y - mean over n samples of step dt */
static double crossing_freq(const double *y, int n, double dt)
{
    double mean = 0;
    for (int i = 0; i < n; i++)
        mean += y[i] / n;
    double t0 = -1, t1 = -1;
    int nc = 0;
    for (int i = 1; i < n; i++) {
        double a = y[i - 1] - mean, b = y[i] - mean;
        if (a < 0 && b >= 0) {
            double t = dt * (i - 1 + a / (a - b));
            if (t0 < 0)
                t0 = t;
            t1 = t;
            nc++;
        }
    }
    return nc > 1 ? (nc - 1) / (t1 - t0) : 0.0;
}

static const char *const parked[] = {
    "simulation.use_waves=false",      "simulation.rotor_speed_rpm=0",
    "simulation.hub_force.kind=none",  "simulation.dt_s=0.01",
    "simulation.initial.start=static", NULL};

#define NS 12000
static double ybuf[NS];

static void free_decay(int fixed, int ss)
{
    const char *extra[] = {
        ss ? "simulation.initial.q8_tower_ss_m=0.5" : "simulation.initial.q7_tower_fa_m=0.5", NULL};
    struct owt_sim *s = make(parked, extra, fixed);
    CHECK(s != NULL);
    if (!s)
        return;
    struct owt_modal_result *r = calloc(1, sizeof *r);
    CHECK_OK(owt_modal_analyze(owt_sim_model(s), 0.0, NULL, r));
    const char *name = ss ? "tower_ss_1" : "tower_fa_1";
    int k = owt_modal_find(r, name);
    CHECK(k >= 0);
    struct owt_sim_out o;
    int rc = owt_sim_output(s, &o);
    CHECK_OK(rc);
    const double y0 = ss ? o.nacelle_disp_ss_m : o.nacelle_disp_fa_m;
    for (int i = 0; i < NS && !rc; i++) {
        rc = owt_sim_step(s, NULL, &o);
        ybuf[i] = ss ? o.nacelle_disp_ss_m : o.nacelle_disp_fa_m;
    }
    CHECK_OK(rc);
    double f = crossing_freq(ybuf, NS, 0.01);
    if (k >= 0) {
        printf("%s %s: free decay %.5f Hz, modal %.5f Hz (%+.3f %%), start %.4f m\n",
               fixed ? "fixed base" : "SPI", name, f, r->mode[k].freq_Hz,
               100 * (f / r->mode[k].freq_Hz - 1), y0);
        CHECK_REL(f, r->mode[k].freq_Hz, 0.01);
    }
    double lo = 1e9, hi = -1e9;
    for (int i = 0; i < 700; i++)
        lo = fmin(lo, ybuf[i]), hi = fmax(hi, ybuf[i]);
    CHECK(hi - lo > 0.9); /* it rang with the 0.5 m offset from the equilibrium */
    (void)y0;
    free(r);
    owt_sim_free(&s);
}

static double overhang_fa;

static double max_vel(int start_static, double *moment, double *disp)
{
    *moment = *disp = NAN; /* when the simulator is not built */
    const char *extra[] = {
        "simulation.hub_force.kind=constant", "simulation.hub_force.fa_N=1.0e6",
        "simulation.hub_force.ramp_s=0",
        start_static ? "simulation.initial.start=static" : "simulation.initial.start=rest", NULL};
    const char *base[] = {"simulation.use_waves=false", "simulation.rotor_speed_rpm=0",
                          "turbine.p_delta=false", NULL}; /* M = F arm exactly */
    struct owt_sim *s = make(base, extra, 0);
    CHECK(s != NULL);
    if (!s)
        return NAN;
    struct owt_sim_out o;
    double v = 0;
    int rc = owt_sim_output(s, &o);
    *moment = o.tower_base_moment_fa_Nm;
    double oss;
    sim_fixture_overhang(owt_model_params(owt_sim_model(s)), &overhang_fa, &oss);
    *disp = o.nacelle_disp_fa_m;
    for (int i = 0; i < 1000 && !rc; i++) {
        rc = owt_sim_step(s, NULL, &o);
        v = fmax(v, fabs(o.nacelle_vel_fa_mps));
    }
    CHECK_OK(rc);
    owt_sim_free(&s);
    return v;
}

static void static_start(void)
{
    double m1, d1, m0, d0;
    double v1 = max_vel(1, &m1, &d1), v0 = max_vel(0, &m0, &d0);
    printf("start static: max |v_fa| %.3g m/s over 10 s (from rest %.3g), nacelle %.4f m, "
           "M_tb %.6g (F arm %.6g)\n",
           v1, v0, d1, m1, 1e6 * 155.0);
    CHECK(v1 < 1e-6);
    CHECK(v0 > 0.01);
    CHECK(d1 > -0.2); /* 1 MN downwind against the overhang's upwind tilt */
    CHECK_REL(m1, 1e6 * 155.0 + overhang_fa, 1e-6); /* + the RNA's weight moment */
}

static double swing(int start_static)
{
    const char *base[] = {"simulation.use_aero=true",
                          "wind.kind=steady",
                          "wind.hub_speed_mps=25",
                          "simulation.schedule_wind_mps=25",
                          "simulation.use_waves=false",
                          start_static ? "simulation.initial.start=static"
                                       : "simulation.initial.start=rest",
                          NULL};
    struct owt_sim *s = make(base, NULL, 1);
    CHECK(s != NULL);
    if (!s)
        return NAN;
    struct owt_sim_out o;
    double lo = 1e9, hi = -1e9;
    int rc = 0;
    for (int i = 0; i < 2000 && !rc; i++) {
        rc = owt_sim_step(s, NULL, &o);
        lo = fmin(lo, o.nacelle_disp_fa_m);
        hi = fmax(hi, o.nacelle_disp_fa_m);
    }
    CHECK_OK(rc);
    owt_sim_free(&s);
    return hi - lo;
}

static void static_start_aero(void)
{
    double s1 = swing(1), s0 = swing(0);
    printf("25 m/s, fixed base: fore-aft swing over 20 s %.4f m from static, %.4f m from rest\n",
           s1, s0);
    CHECK(s1 < 0.05 * s0);
}

static void bad_keys(void)
{
    static const char doc[] =
        "turbine: !include %s/config/turbine.yaml\n"
        "simulation:\n  fixed_base: true\n  use_waves: false\n  hub_force: {kind: none}\n"
        "  initial:\n    start: rest\n    %s: 0.1\n";
    /* wrong unit, inactive (fixed base) with a value, rotation with a length unit, good */
    const char *keys[] = {"q7_tower_fa_rad", "q9_pile_x_m", "q11_pile_rot_x_m", "q7_tower_fa_m"};
    char src[1024], text[2048], croot[1100];
    const char *root = check_source_path(src, sizeof src, ".");
    /* the in-memory document includes the project's turbine.yaml: allow that root (the
     * includes are confined to the top file's folder and the configuration root) */
    snprintf(croot, sizeof croot, "%s/config", root);
    setenv("OWT_CONFIG_ROOT", croot, 1);
    for (int k = 0; k < 4; k++) {
        snprintf(text, sizeof text, doc, root, keys[k]);
        struct owt_cfg *c = NULL;
        struct owt_diag d;
        memset(&d, 0, sizeof d);
        CHECK_OK(owt_cfg_parse(text, strlen(text), "ic.yaml", &c, &d));
        if (!c)
            continue;
        struct owt_sim *s = NULL;
        int rc = owt_sim_create(owt_cfg_root(c), NULL, &s, &d);
        if (k < 3) {
            CHECK(rc == OWT_E_CONFIG);
            CHECK(strstr(d.msg, keys[k]) != NULL);
        } else {
            CHECK_OK(rc);
            struct owt_sim_out o;
            if (s) {
                CHECK_OK(owt_sim_output(s, &o));
                CHECK_REL(o.q[6], 0.1, 0);
            }
        }
        owt_sim_free(&s);
        owt_cfg_free(&c);
    }
}

int main(void)
{
    free_decay(1, 0);
    free_decay(1, 1);
    free_decay(0, 0);
    static_start();
    static_start_aero();
    bad_keys();
    return CHECK_DONE();
}
