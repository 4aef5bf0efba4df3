/* test_damper_tuning.c: the tower damper tunings the experiment files carry
 * (config/experiments/damper_matrix.yaml, demo.yaml, free_decay.yaml, ctl_hmd.yaml) are
 * what the tuning rule gives on the plant they run on, and the tuned absorber adds the
 * damping docs/experiments.md claims. Plant: config/default.yaml, parked (rotor stopped, no
 * aero, no waves), fixed base and SPI with 0.8 % soil damping.
 *
 * 1. Rule (docs/experiments.md "A tuned mass must be tuned to the configuration's mode"):
 *    f1 = owt_modal_analyze()'s tower_fa_1 without the damper; the mass ratio mu from the
 *    two fore-aft modes f-, f+ of the absorber tuned exactly (k = m (2 pi f1)^2) and
 *    undamped, f-^2 + f+^2 = f1^2 (2 + mu); Den Hartog f_d = f1 / (1 + mu),
 *    zeta_d = sqrt(3 mu / (8 (1 + mu)^3)), k = m (2 pi f_d)^2, c = 2 m zeta_d 2 pi f_d. The
 *    files' k and c within 0.5 % of it (they are rounded to 1 N/m, 1 N s/m), owt-ctl's band
 *    centre and the SPI cases' soil_omega1_radps within 0.1 % of f1, the active law's
 *    displacement gain in the same ratio to k on both foundations (1 %), gain = -disp_gain,
 *    the ratio the one chosen on this plant (0.367, 1 %), the free decay's flipped case the
 *    law negated.
 * 2. Damping, modal: with the files' k and c both fore-aft modes get about half of zeta_d
 *    (Den Hartog's equal split: each > 0.4 zeta_d, within 20 % of each other); the bare
 *    tower has its structural (+ soil) damping only (< 0.5 %).
 * 3. Damping, free decay (as config/experiments/free_decay.yaml, in process: 100 kN hub
 *    force stepped on at 5 s, 120 s, 10 ms RK4 under 50 ms output steps): the equivalent
 *    damping ratio of the ring-down from its integral of x^2 (tests/ops/decay.py: single
 *    DOF released from x0, the integral of x^2 is x0^2 (1 + 4 zeta^2) / (4 zeta w1)).
 *    Claimed (docs/experiments.md): SPI passive 2.92 % (lock-step), fixed base 2.80 %;
 *    asserted within 5 %. The fixed base with the SPI tuning (the absorber tuned to the
 *    wrong plant) damps less than with its own. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "sim_fixture.h"
#include "owt/cfg.h"
#include "owt/modal.h"
#include "owt/model.h"
#include "owt/simulator.h"

#define MAXSETS 24

static struct owt_modal_result R;

/* the plant of one foundation (fixed: 1 fixed base, 0 SPI at 0.8 %) with extra sets */
static struct owt_sim *make(int fixed, const char *const *extra)
{
    static const char *const base[] = {"simulation.use_aero=false",
                                       "simulation.use_waves=false",
                                       "simulation.rotor_speed_rpm=0",
                                       "simulation.hub_force.kind=none",
                                       "soil.damping_ratio=0.008",
                                       "simulation.soil_omega1_radps=0.83427",
                                       NULL};
    const char *sets[MAXSETS];
    int n = 0;
    for (int k = 0; base[k] && n < MAXSETS - 1; k++)
        sets[n++] = base[k];
    for (int k = 0; extra && extra[k] && n < MAXSETS - 1; k++)
        sets[n++] = extra[k];
    sets[n] = NULL;
    struct owt_sim_opts o;
    owt_sim_opts_default(&o);
    o.fixed_base = fixed;
    return sim_fixture(sets, &o);
}

/* modes of the plant with the damper at k, c (k < 0: no damper) into R; 0 or error */
static int modes(int fixed, double k_Npm, double c_Nspm)
{
    char sk[64], sc[64];
    snprintf(sk, sizeof sk, "turbine.damper.stiffness_Npm=%.17g", k_Npm);
    snprintf(sc, sizeof sc, "turbine.damper.damping_Nspm=%.17g", c_Nspm);
    const char *on[] = {"turbine.damper.enabled=true", sk, sc, NULL};
    const char *off[] = {"turbine.damper.enabled=false", NULL};
    struct owt_sim *s = make(fixed, k_Npm < 0 ? off : on);
    CHECK(s != NULL);
    if (!s)
        return -1;
    int rc = owt_modal_analyze(owt_sim_model(s), 0.0, NULL, &R);
    CHECK_OK(rc);
    owt_sim_free(&s);
    return rc;
}

static double mode_field(const char *name, int want_zeta)
{
    int k = owt_modal_find(&R, name);
    CHECK(k >= 0);
    if (k < 0)
        return NAN;
    return want_zeta ? R.mode[k].damping_ratio : R.mode[k].freq_Hz;
}

/* the two fore-aft modes of tower and absorber (named tower_fa_1, damper_fa or pile_fa_1 by
 * their energy: with the absorber tuned both can be damper_fa) nearest f1_Hz, lower first;
 * 0 or -1 */
static int fa_pair(double f1_Hz, int *lo, int *hi)
{
    int a = -1, b = -1;
    double da = INFINITY, db = INFINITY;
    for (size_t k = 0; k < R.n_modes; k++) {
        const char *n = R.mode[k].name;
        if (strcmp(n, "tower_fa_1") != 0 && strcmp(n, "damper_fa") != 0 &&
            strcmp(n, "pile_fa_1") != 0)
            continue;
        double dk = fabs(log(R.mode[k].freq_Hz / f1_Hz));
        if (dk < da) {
            b = a, db = da;
            a = (int)k, da = dk;
        } else if (dk < db) {
            b = (int)k, db = dk;
        }
    }
    CHECK(a >= 0 && b >= 0);
    if (a < 0 || b < 0)
        return -1;
    *lo = R.mode[a].freq_Hz < R.mode[b].freq_Hz ? a : b;
    *hi = *lo == a ? b : a;
    return 0;
}

/* ---- the experiment files ----------------------------------------------------------- */

/* value of "key=value" in the sequence of strings seq (NaN when absent) */
static double seq_value(const struct owt_cfg_node *seq, const char *key)
{
    size_t kl = strlen(key);
    for (size_t i = 0; seq && i < owt_cfg_len(seq); i++) {
        const char *s = owt_cfg_scalar(owt_cfg_item(seq, i));
        if (s && strncmp(s, key, kl) == 0 && s[kl] == '=')
            return strtod(s + kl + 1, NULL);
    }
    return NAN;
}

/* the option called opt of the matrix dimension called dim (NULL when absent) */
static const struct owt_cfg_node *option(const struct owt_cfg *c, const char *dim, const char *opt)
{
    const struct owt_cfg_node *mx = owt_cfg_child(owt_cfg_root(c), "experiment.matrix");
    for (size_t i = 0; mx && i < owt_cfg_len(mx); i++) {
        const struct owt_cfg_node *d = owt_cfg_item(mx, i);
        const char *name = owt_cfg_scalar(owt_cfg_child(d, "dimension"));
        if (!name || strcmp(name, dim) != 0)
            continue;
        const struct owt_cfg_node *os = owt_cfg_child(d, "options");
        for (size_t j = 0; os && j < owt_cfg_len(os); j++) {
            const char *on = owt_cfg_scalar(owt_cfg_child(owt_cfg_item(os, j), "name"));
            if (on && strcmp(on, opt) == 0)
                return owt_cfg_item(os, j);
        }
    }
    return NULL;
}

static struct owt_cfg *load(const char *rel)
{
    char path[1024], msg[1200];
    struct owt_diag d = {0};
    struct owt_cfg *c = NULL;
    if (owt_cfg_load(check_source_path(path, sizeof path, rel), &c, &d))
        fprintf(stderr, "%s\n", owt_diag_format(&d, msg, sizeof msg));
    CHECK(c != NULL);
    return c;
}

/* ---- free decay --------------------------------------------------------------------- */

#define DT_S 0.05
#define T_STEP_S 5.0
#define T_END_S 120.0
#define NSTEP 2400 /* T_END_S / DT_S */
static double y_m[NSTEP];

/* equivalent damping ratio of the ring-down after the hub-force step (tests/ops/decay.py);
 * k < 0: no damper; *x0_m: the step's own static deflection. */
static double free_decay_zeta(int fixed, double k_Npm, double c_Nspm, double w1_radps, double *x0_m)
{
    *x0_m = NAN; /* read by the caller's checks also when no simulator is built */
    char sk[64], sc[64];
    snprintf(sk, sizeof sk, "turbine.damper.stiffness_Npm=%.17g", k_Npm);
    snprintf(sc, sizeof sc, "turbine.damper.damping_Nspm=%.17g", c_Nspm);
    const char *extra[] = {"simulation.initial.start=static",
                           "simulation.dt_s=0.05",
                           "simulation.integrator_dt_s=0.01",
                           "simulation.hub_force.kind=step",
                           "simulation.hub_force.fa_N=1.0e5",
                           "simulation.hub_force.t_step_s=5",
                           k_Npm < 0 ? "turbine.damper.enabled=false"
                                     : "turbine.damper.enabled=true",
                           sk,
                           sc,
                           NULL};
    struct owt_sim *s = make(fixed, extra);
    CHECK(s != NULL);
    if (!s)
        return NAN;
    struct owt_sim_out o;
    int rc = owt_sim_output(s, &o);
    CHECK_OK(rc);
    for (int i = 0; i < NSTEP && !rc; i++) {
        rc = owt_sim_step(s, NULL, &o);
        y_m[i] = o.nacelle_disp_fa_m;
    }
    CHECK_OK(rc);
    CHECK_NEAR(owt_sim_time_s(s), T_END_S, 1e-9);
    owt_sim_free(&s);
    /* as decay.py: samples from the step on; x0 = their mean less the mean before */
    double pre = 0.0, mean = 0.0;
    int np = 0, na = 0;
    for (int i = 0; i < NSTEP; i++) {
        double ti = (i + 1) * DT_S;
        if (ti < T_STEP_S - 1e-9)
            pre += y_m[i], np++;
        else
            mean += y_m[i], na++;
    }
    pre /= np;
    mean /= na;
    double x2 = 0.0;
    for (int i = np; i < NSTEP; i++)
        x2 += (y_m[i] - mean) * (y_m[i] - mean) * DT_S;
    const double x0 = mean - pre, r = x0 * x0 / (4.0 * w1_radps * x2);
    *x0_m = x0;
    return (1.0 - sqrt(fmax(0.0, 1.0 - 16.0 * r * r))) / (8.0 * r);
}

/* ---- the checks --------------------------------------------------------------------- */

struct tuning {
    double f1_Hz, mu, fd_Hz, zeta_d, k_Npm, c_Nspm;
};

static struct tuning rule(int fixed, double m_kg)
{
    struct tuning u = {NAN, NAN, NAN, NAN, NAN, NAN};
    if (modes(fixed, -1.0, 0.0))
        return u;
    u.f1_Hz = mode_field("tower_fa_1", 0);
    CHECK(mode_field("tower_fa_1", 1) < 0.005); /* bare tower: structure (+ soil) only */
    const double w1 = 2.0 * M_PI * u.f1_Hz;
    if (modes(fixed, m_kg * w1 * w1, 0.0))
        return u;
    /* the exactly tuned absorber splits the mode in two fore-aft modes */
    int lo, hi;
    if (fa_pair(u.f1_Hz, &lo, &hi))
        return u;
    const double fl = R.mode[lo].freq_Hz, fh = R.mode[hi].freq_Hz;
    CHECK(fl < u.f1_Hz && fh > u.f1_Hz);
    u.mu = (fl * fl + fh * fh) / (u.f1_Hz * u.f1_Hz) - 2.0;
    u.fd_Hz = u.f1_Hz / (1.0 + u.mu);
    u.zeta_d = sqrt(3.0 * u.mu / (8.0 * pow(1.0 + u.mu, 3)));
    const double wd = 2.0 * M_PI * u.fd_Hz;
    u.k_Npm = m_kg * wd * wd;
    u.c_Nspm = 2.0 * m_kg * u.zeta_d * wd;
    printf("%s: f1 %.6f Hz, split %.6f / %.6f Hz, mu %.5f -> f_d %.5f Hz, zeta_d %.4f, "
           "k %.1f N/m, c %.1f N s/m\n",
           fixed ? "fixed base" : "SPI 0.8 %", u.f1_Hz, fl, fh, u.mu, u.fd_Hz, u.zeta_d, u.k_Npm,
           u.c_Nspm);
    return u;
}

int main(void)
{
    struct owt_cfg *turb = load("config/turbine.yaml");
    double m_kg = NAN;
    if (turb)
        m_kg = strtod(owt_cfg_scalar(owt_cfg_child(owt_cfg_root(turb), "damper.mass_kg")), NULL);
    owt_cfg_free(&turb);
    CHECK_NEAR(m_kg, 20000.0, 1e-9);

    const struct tuning fx = rule(1, m_kg), sp = rule(0, m_kg);

    /* 1. the files */
    struct owt_cfg *mtx = load("config/experiments/damper_matrix.yaml"),
                   *demo = load("config/experiments/demo.yaml"),
                   *fdc = load("config/experiments/free_decay.yaml"),
                   *hmd = load("config/experiments/ctl_hmd.yaml");
    if (!mtx || !demo || !fdc || !hmd)
        return CHECK_DONE();
    const struct owt_cfg_node *ofx = option(mtx, "foundation", "fixed");
    CHECK(ofx != NULL);
    const struct owt_cfg_node *fx_set = owt_cfg_child(ofx, "set"),
                              *fx_ctl = owt_cfg_child(ofx, "ctl_set");
    const double fk = seq_value(fx_set, "turbine.damper.stiffness_Npm"),
                 fc = seq_value(fx_set, "turbine.damper.damping_Nspm");
    printf("fixed base files: k %.0f (rule %.1f), c %.0f (rule %.1f), band %.4f Hz\n", fk, fx.k_Npm,
           fc, fx.c_Nspm, seq_value(fx_ctl, "ctl.damper.band_Hz"));
    CHECK_REL(fk, fx.k_Npm, 0.005);
    CHECK_REL(fc, fx.c_Nspm, 0.005);
    CHECK_REL(seq_value(fx_ctl, "ctl.damper.band_Hz"), fx.f1_Hz, 1e-3);
    const double fx_gd = seq_value(fx_ctl, "ctl.damper.disp_gain_Npm"),
                 fx_gv = seq_value(fx_ctl, "ctl.damper.gain_Nspm");
    CHECK_REL(fx_gv, -fx_gd, 1e-9);

    /* SPI: the three soil-damping options of the matrix, the demo's and the free decay's
     * passive absorber, owt-ctl's own band and gains (ctl_hmd.yaml) */
    static const char *const spi_opts[] = {"spi0", "spi0.8", "spi8"};
    for (int i = 0; i < 3; i++) {
        const struct owt_cfg_node *o = option(mtx, "foundation", spi_opts[i]);
        CHECK(o != NULL);
        const struct owt_cfg_node *set = owt_cfg_child(o, "set");
        CHECK_REL(seq_value(set, "turbine.damper.stiffness_Npm"), sp.k_Npm, 0.005);
        CHECK_REL(seq_value(set, "turbine.damper.damping_Nspm"), sp.c_Nspm, 0.005);
        CHECK_REL(seq_value(set, "simulation.soil_omega1_radps"), 2.0 * M_PI * sp.f1_Hz, 1e-3);
    }
    struct owt_cfg *spi_files[2] = {demo, fdc};
    for (int i = 0; i < 2; i++) {
        const struct owt_cfg_node *set =
            owt_cfg_child(option(spi_files[i], "damper", "passive"), "set");
        CHECK(set != NULL);
        CHECK_REL(seq_value(set, "turbine.damper.stiffness_Npm"), sp.k_Npm, 0.005);
        CHECK_REL(seq_value(set, "turbine.damper.damping_Nspm"), sp.c_Nspm, 0.005);
        CHECK_REL(seq_value(owt_cfg_child(owt_cfg_root(spi_files[i]), "experiment.set"),
                            "simulation.soil_omega1_radps"),
                  2.0 * M_PI * sp.f1_Hz, 1e-3);
    }
    const struct owt_cfg_node *cd = owt_cfg_child(owt_cfg_root(hmd), "ctl.damper");
    double band = NAN, gd = NAN, gv = NAN;
    struct owt_diag dg = {0};
    CHECK_OK(owt_cfg_get_double(cd, "band_Hz", OWT_CFG_REQUIRED, 0.0, 0.0, 10.0, &band, &dg));
    CHECK_OK(owt_cfg_get_double(cd, "disp_gain_Npm", OWT_CFG_REQUIRED, 0.0, -1e9, 1e9, &gd, &dg));
    CHECK_OK(owt_cfg_get_double(cd, "gain_Nspm", OWT_CFG_REQUIRED, 0.0, -1e9, 1e9, &gv, &dg));
    printf("SPI files: k %.0f, c %.0f; band %.4f Hz; gains %.4g / %.4g (fixed %.4g / %.4g): "
           "disp_gain / k %.4f SPI, %.4f fixed\n",
           seq_value(owt_cfg_child(option(mtx, "foundation", "spi0.8"), "set"),
                     "turbine.damper.stiffness_Npm"),
           seq_value(owt_cfg_child(option(mtx, "foundation", "spi0.8"), "set"),
                     "turbine.damper.damping_Nspm"),
           band, gd, gv, fx_gd, fx_gv, gd / sp.k_Npm, fx_gd / fx.k_Npm);
    CHECK_REL(band, sp.f1_Hz, 1e-3);
    CHECK_REL(gv, -gd, 1e-9);
    CHECK_REL(fx_gd / fx.k_Npm, gd / sp.k_Npm, 0.01);
    /* the gains chosen on issue 15's plant (docs/experiments.md, the demo): disp_gain / k
     * 0.367 (0.5e4 N/m on the SPI absorber; 1e4 spent 1.38 m of stroke on the wave for
     * nothing), and the free decay's flipped case is exactly that law negated */
    CHECK_REL(gd / sp.k_Npm, 0.3667, 0.01);
    const struct owt_cfg_node *flip = owt_cfg_child(option(fdc, "damper", "flipped"), "ctl_set");
    CHECK(flip != NULL);
    CHECK_REL(seq_value(flip, "ctl.damper.disp_gain_Npm"), -gd, 1e-9);
    CHECK_REL(seq_value(flip, "ctl.damper.gain_Nspm"), -gv, 1e-9);

    /* 2. modal damping with the files' tunings */
    const double kk[2] = {fk, seq_value(owt_cfg_child(option(mtx, "foundation", "spi0.8"), "set"),
                                        "turbine.damper.stiffness_Npm")};
    const double cc[2] = {fc, seq_value(owt_cfg_child(option(mtx, "foundation", "spi0.8"), "set"),
                                        "turbine.damper.damping_Nspm")};
    const struct tuning *tu[2] = {&fx, &sp};
    for (int f = 0; f < 2; f++) {
        int lo, hi;
        if (modes(f == 0, kk[f], cc[f]) || fa_pair(tu[f]->f1_Hz, &lo, &hi))
            continue;
        const double zl = R.mode[lo].damping_ratio, zh = R.mode[hi].damping_ratio;
        printf("%s tuned: fore-aft modes %.5f / %.5f Hz, zeta %.4f / %.4f (zeta_d %.4f)\n",
               f == 0 ? "fixed base" : "SPI 0.8 %", R.mode[lo].freq_Hz, R.mode[hi].freq_Hz, zl, zh,
               tu[f]->zeta_d);
        CHECK(zl > 0.4 * tu[f]->zeta_d && zh > 0.4 * tu[f]->zeta_d);
        CHECK(fabs(zl - zh) < 0.2 * fmax(zl, zh));
    }

    /* 3. free decay */
    double x0;
    const double w_fx = 2.0 * M_PI * fx.f1_Hz, w_sp = 2.0 * M_PI * sp.f1_Hz;
    const double z_fx = free_decay_zeta(1, kk[0], cc[0], w_fx, &x0);
    CHECK(x0 > 0.02);
    const double z_sp = free_decay_zeta(0, kk[1], cc[1], w_sp, &x0);
    CHECK(x0 > 0.02);
    const double z_mis = free_decay_zeta(1, kk[1], cc[1], w_fx, &x0);
    printf("free decay zeta_eq: fixed base %.4f (claimed 0.0280), SPI %.4f (claimed 0.0292), "
           "fixed base with the SPI tuning %.4f\n",
           z_fx, z_sp, z_mis);
    CHECK_REL(z_fx, 0.0280, 0.05);
    CHECK_REL(z_sp, 0.0292, 0.05);
    CHECK(z_mis < 0.9 * z_fx);

    owt_cfg_free(&mtx);
    owt_cfg_free(&demo);
    owt_cfg_free(&fdc);
    owt_cfg_free(&hmd);
    return CHECK_DONE();
}
