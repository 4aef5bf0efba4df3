/* test_spread.c: the speed choices of the default rotor (config/aero.yaml) against the exact
 * configuration on a 120 s turbulent case: the paper's 25 m/s case (IEC class A, Veers 15 x
 * 15, seed 1; SPI, the regular wave, the damper on, 100 Hz, RK4, BEM per step). Exact: the
 * 58 station midpoints (aero.gauss_panels_count = 0), every element solved every step
 * (aero.bem_spread_steps_count = 1). The RMS difference of six outputs (tower-base moment and
 * nacelle acceleration fore-aft and side-side, rotor thrust and torque) in % of the signal's
 * standard deviation stays within the bound measured for each choice; the default (24 Gauss
 * elements, 6 panels of 4, spread over k = 5 steps) within the 1 % on each figure
 * (docs/model-aero.md "Blade discretisation", BENCHMARKS.md "Default switched"). The spread
 * solve alone (58 midpoints, k = 5) is checked too. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "sim_fixture.h"
#include "owt/simulator.h"

#define NSTEP 12000 /* 120 s at 100 Hz */
#define NFIG 6

static const char *const fig_names[NFIG] = {"tower-base FA", "nacelle FA", "tower-base SS",
                                            "nacelle SS",    "thrust",     "torque"};
static double sig[2][NFIG][NSTEP];

/* extra: up to 2 "key=value" overrides after the case's (NULL-terminated) */
static int run(const char *const *extra, int slot)
{
    const char *sets[16] = {"simulation.use_aero=true",
                            "simulation.schedule_wind_mps=25",
                            "simulation.integrator_dt_s=0",
                            "simulation.soil_omega1_radps=0.86582",
                            "turbine.damper.enabled=true",
                            "wind.kind=turbulent",
                            "wind.hub_speed_mps=25",
                            "wind.duration_s=130",
                            "wind.turb_seed=1"};
    size_t n = 9;
    for (size_t k = 0; extra && extra[k] && n + 1 < sizeof sets / sizeof sets[0]; k++)
        sets[n++] = extra[k];
    sets[n] = NULL;
    struct owt_sim *s = sim_fixture(sets, NULL);
    CHECK(s != NULL);
    if (!s)
        return -1;
    struct owt_sim_out o;
    for (int i = 0; i < NSTEP; i++) {
        if (owt_sim_step(s, NULL, &o)) {
            CHECK(0);
            owt_sim_free(&s);
            return -1;
        }
        sig[slot][0][i] = o.tower_base_moment_fa_Nm;
        sig[slot][1][i] = o.nacelle_accel_fa_mps2;
        sig[slot][2][i] = o.tower_base_moment_ss_Nm;
        sig[slot][3][i] = o.nacelle_accel_ss_mps2;
        sig[slot][4][i] = o.rotor_thrust_N;
        sig[slot][5][i] = o.rotor_torque_Nm;
    }
    owt_sim_free(&s);
    return 0;
}

/* RMS of (b - a) in % of the standard deviation of a */
static double rms_pct(const double *a, const double *b)
{
    double m = 0.0, v = 0.0, e = 0.0;
    for (int i = 0; i < NSTEP; i++)
        m += a[i];
    m /= NSTEP;
    for (int i = 0; i < NSTEP; i++) {
        v += (a[i] - m) * (a[i] - m);
        e += (b[i] - a[i]) * (b[i] - a[i]);
    }
    return 100.0 * sqrt(e / v);
}

int main(void)
{
    static const char *const exact[] = {"aero.gauss_panels_count=0",
                                        "aero.bem_spread_steps_count=1", NULL};
    /* each choice and its bounds in % (measured on this case: BENCHMARKS.md) */
    static const struct {
        const char *name;
        const char *set[3];
        double bound_pct[NFIG];
    } cases[] = {
        /* the spread solve alone: 58 midpoints, k = 5 */
        {"58 midpoints, k = 5",
         {"aero.gauss_panels_count=0", "aero.bem_spread_steps_count=5", NULL},
         {0.2, 0.4, 0.3, 0.4, 0.1, 0.3}}, /* measured 0.040 0.114 0.159 0.229 0.045 0.137 */
        /* the default of config/aero.yaml: 24 Gauss elements, k = 5 */
        {"default (24 Gauss elements, k = 5)",
         {NULL},
         {0.6, 0.9, 0.9, 1.0, 0.7, 0.4}}, /* measured 0.444 0.726 0.738 0.925 0.523 0.265 */
    };
    if (run(exact, 0))
        return CHECK_DONE();
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        if (run(cases[c].set, 1))
            break;
        printf("%s, RMS difference in %% of the std (bound):", cases[c].name);
        for (int f = 0; f < NFIG; f++) {
            const double e = rms_pct(sig[0][f], sig[1][f]);
            printf("%s %s %.3f (%.2f)", f ? "," : "", fig_names[f], e, cases[c].bound_pct[f]);
            CHECK(e <= cases[c].bound_pct[f]);
            CHECK(e <= 1.0); /* the rule */
            CHECK(e > 0.0);  /* the choice is in effect */
        }
        printf("\n");
    }
    return CHECK_DONE();
}
