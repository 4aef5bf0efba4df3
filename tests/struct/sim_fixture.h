/* sim_fixture.h: the simulator of config/default.yaml with --set style overrides, for the
 * structural tests. A bad override or a failed create prints the reason and gives NULL. */
#ifndef OWT_TEST_SIM_FIXTURE_H
#define OWT_TEST_SIM_FIXTURE_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "owt/cfg.h"
#include "owt/err.h"
#include "owt/integ.h"
#include "owt/model.h"
#include "owt/simulator.h"

/* sets: NULL-terminated "key=value" list (or NULL); o: NULL for the defaults. */
static inline struct owt_sim *sim_fixture(const char *const *sets, const struct owt_sim_opts *o)
{
    char path[1024], msg[1200];
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    struct owt_cfg *c = NULL;
    check_source_path(path, sizeof path, "config/default.yaml");
    if (owt_cfg_load(path, &c, &d)) {
        fprintf(stderr, "%s\n", owt_diag_format(&d, msg, sizeof msg));
        return NULL;
    }
    for (int k = 0; sets && sets[k]; k++)
        if (owt_cfg_set(c, sets[k], &d)) {
            fprintf(stderr, "%s: %s\n", sets[k], owt_diag_format(&d, msg, sizeof msg));
            owt_cfg_free(&c);
            return NULL;
        }
    struct owt_sim *s = NULL;
    if (owt_sim_create(owt_cfg_root(c), o, &s, &d))
        fprintf(stderr, "sim: %s\n", owt_diag_format(&d, msg, sizeof msg));
    owt_cfg_free(&c);
    return s;
}

/* sim_fixture() with the default options on a fixed base (no soil springs). */
static inline struct owt_sim *sim_fixture_fixed(const char *const *sets)
{
    struct owt_sim_opts o;
    owt_sim_opts_default(&o);
    o.fixed_base = 1;
    return sim_fixture(sets, &o);
}

static inline int sim_fixture_rhs(double t, const double *x, double *xd, void *model)
{
    return owt_model_rhs(model, t, x, xd);
}

/* The energy check of a model without damping or loads: from the state x (overwritten) over
 * 100 s with adaptive Dormand-Prince (rtol 1e-11, atol 1e-13), E(0) into *e0_J and the
 * largest |E(t) - E(0)| at the whole seconds into *emax_J, the integrator's steps into
 * *steps (may be NULL). 0, or the integrator's error. */
static inline int sim_fixture_energy_drift(struct owt_model *m, double *x, double *e0_J,
                                           double *emax_J, long *steps)
{
    struct owt_integ_opts o;
    owt_integ_opts_default(&o);
    o.method = OWT_INTEG_ARKODE_DOPRI;
    o.rtol_ratio = 1e-11;
    o.atol = 1e-13;
    o.dt_s = 1e-3;
    o.max_steps = 1000000;
    struct owt_integ *in = NULL;
    int rc = owt_integ_create(&o, owt_model_n_state(m), sim_fixture_rhs, m, 0.0, x, &in);
    *e0_J = owt_model_energy_J(m, 0.0, x);
    *emax_J = 0;
    for (int k = 1; k <= 100 && !rc; k++) {
        rc = owt_integ_advance(in, (double)k, x);
        if (!rc)
            *emax_J = fmax(*emax_J, fabs(owt_model_energy_J(m, (double)k, x) - *e0_J));
    }
    if (steps && in) {
        struct owt_integ_stats st;
        owt_integ_stats(in, &st);
        *steps = st.steps;
    }
    owt_integ_free(&in);
    return rc;
}

/* The static moment of the overhanging RNA's weight about a section below the tower top
 * (docs/model.md 2a): g sum m x (fore-aft) and g sum m y (side-side, M_ss = -M_x) of the
 * points above the top and the coned blades at the apex; 0 without turbine.rna_rigid. */
static inline void sim_fixture_overhang(const struct owt_model_params *p, double *mfa_Nm,
                                        double *mss_Nm)
{
    double mx = 0, my = 0, mb = 0, mr = 0;
    if (p->rna_rigid) {
        for (size_t i = 0; i < p->n_point; i++)
            if (p->point[i].z_m > p->z_tower_top_m - 1e-9) {
                mx += p->point[i].mass_kg * p->point[i].x_m;
                my += p->point[i].mass_kg * p->point[i].y_m;
            }
        for (size_t i = 0; p->rotor && i + 1 < p->n_blade; i++) { /* piecewise linear m */
            const double a = p->blade_span_m[i], L = p->blade_span_m[i + 1] - a;
            const double m0 = p->blade_m_kgpm[i], m1 = p->blade_m_kgpm[i + 1];
            mb += 0.5 * (m0 + m1) * L;
            mr += (p->hub_radius_m + a) * 0.5 * (m0 + m1) * L + L * L * (m0 / 6.0 + m1 / 3.0);
        }
        /* the blades at the apex, their CM coned sin(b) cos(t) int m r / int m upwind */
        mx += 3.0 * (mb * p->hub_x_m - sin(p->precone_rad) * cos(p->shaft_tilt_rad) * mr);
    }
    *mfa_Nm = p->g_mps2 * mx;
    *mss_Nm = p->g_mps2 * my;
}

/* The 120 s turbulent case of the speed choices' accuracy figures (test_spread, test_fast;
 * BENCHMARKS.md): 25 m/s, SPI, damper on, 100 Hz, seed 1, as --set overrides. */
#define SIM_TURB25_CASE                                                                            \
    "simulation.use_aero=true", "simulation.schedule_wind_mps=25", "simulation.integrator_dt_s=0", \
        "simulation.soil_omega1_radps=0.86582", "turbine.damper.enabled=true",                     \
        "wind.kind=turbulent", "wind.hub_speed_mps=25", "wind.duration_s=130", "wind.turb_seed=1"

/* The six figures of the accuracy tests (test_spread, test_aero_tors_hold): tower-base moment
 * and nacelle acceleration fore-aft and side-side, rotor thrust and torque. */
#define SIM_NFIG 6
static inline const char *sim_fig_name(int f)
{
    static const char *const names[SIM_NFIG] = {"tower-base FA", "nacelle FA", "tower-base SS",
                                                "nacelle SS",    "thrust",     "torque"};
    return f >= 0 && f < SIM_NFIG ? names[f] : "?";
}

/* SIM_TURB25_CASE with the "key=value" overrides extra (NULL-terminated, may be NULL; at most
 * 31 in all) over nstep steps: the six figures into dst[f * nstep + i]. 0, or -1 after a
 * failed CHECK. */
static inline int sim_fixture_figures(const char *const *extra, int nstep, double *dst)
{
    const char *sets[32] = {SIM_TURB25_CASE};
    size_t n = 0;
    while (sets[n])
        n++;
    for (size_t k = 0; extra && extra[k] && n + 1 < sizeof sets / sizeof sets[0]; k++)
        sets[n++] = extra[k];
    sets[n] = NULL;
    struct owt_sim *s = sim_fixture(sets, NULL);
    CHECK(s != NULL);
    if (!s)
        return -1;
    struct owt_sim_out o;
    for (int i = 0; i < nstep; i++) {
        if (owt_sim_step(s, NULL, &o)) {
            CHECK(0);
            owt_sim_free(&s);
            return -1;
        }
        dst[0 * nstep + i] = o.tower_base_moment_fa_Nm;
        dst[1 * nstep + i] = o.nacelle_accel_fa_mps2;
        dst[2 * nstep + i] = o.tower_base_moment_ss_Nm;
        dst[3 * nstep + i] = o.nacelle_accel_ss_mps2;
        dst[4 * nstep + i] = o.rotor_thrust_N;
        dst[5 * nstep + i] = o.rotor_torque_Nm;
    }
    owt_sim_free(&s);
    return 0;
}
/* RMS of (b - a) over n samples in % of the standard deviation of a: the accuracy figure of
 * a speed choice against the exact configuration (BENCHMARKS.md, issue 18). */
static inline double sim_rms_pct(const double *a, const double *b, int n)
{
    double m = 0.0, v = 0.0, e = 0.0;
    for (int i = 0; i < n; i++)
        m += a[i];
    m /= n;
    for (int i = 0; i < n; i++) {
        v += (a[i] - m) * (a[i] - m);
        e += (b[i] - a[i]) * (b[i] - a[i]);
    }
    return 100.0 * sqrt(e / v);
}

#endif
