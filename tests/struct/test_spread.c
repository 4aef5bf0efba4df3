/* test_spread.c: the accuracy of the spread BEM solve (aero.bem_spread_steps_count, owt/aero.h)
 * against the exact configuration (every element solved every step, k = 1) on a 120 s
 * turbulent case: the paper's 25 m/s case (IEC class A, Veers 15 x 15, seed 1; SPI, the
 * regular wave, the damper on, 100 Hz, RK4, BEM per step). The RMS difference of the
 * tower-base moment and the nacelle acceleration (fore-aft) in % of the signal's standard
 * deviation stays within the bound measured for each k (BENCHMARKS.md "Speed choices"; the
 * default k of config/aero.yaml only if <= 1 %). Also the 24 Gauss-weighted elements of
 * aero.gauss_panels_count = 6 (4 points each) with k = 5 against the same exact run (58
 * station midpoints, k = 1): BENCHMARKS.md "Structure and elements". */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "sim_fixture.h"
#include "owt/simulator.h"

#define NSTEP 12000 /* 120 s at 100 Hz */

static double mom_Nm[3][NSTEP], acc_mps2[3][NSTEP];

/* k_set: one "key=value", or two separated by a space (at most 2) */
static int run(const char *k_set, int slot)
{
    char s1[96] = "", s2[96] = "simulation.use_aero=true";
    const char *sp = strchr(k_set, ' ');
    snprintf(s1, sizeof s1, "%.*s", sp ? (int)(sp - k_set) : (int)strlen(k_set), k_set);
    if (sp)
        snprintf(s2, sizeof s2, "%s", sp + 1);
    const char *sets[] = {"simulation.use_aero=true",
                          "simulation.schedule_wind_mps=25",
                          "simulation.integrator_dt_s=0",
                          "simulation.soil_omega1_radps=0.86582",
                          "turbine.damper.enabled=true",
                          "wind.kind=turbulent",
                          "wind.hub_speed_mps=25",
                          "wind.duration_s=130",
                          "wind.turb_seed=1",
                          s1,
                          s2,
                          NULL};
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
        mom_Nm[slot][i] = o.tower_base_moment_fa_Nm;
        acc_mps2[slot][i] = o.nacelle_accel_fa_mps2;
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
    /* k and its bound in % (measured on this case: docs/model-aero.md, BENCHMARKS.md) */
    static const struct {
        const char *set;
        double moment_pct, accel_pct;
    } cases[] = {
        {"aero.bem_spread_steps_count=5", 0.2, 0.4},
        {"aero.bem_spread_steps_count=10", 0.5, 1.0},
        /* 24 Gauss elements (6 panels of 4) instead of the 58 station midpoints, k = 5 */
        {"aero.bem_spread_steps_count=5 aero.gauss_panels_count=6", 0.6, 0.9},
    };
    if (run("aero.bem_spread_steps_count=1", 0))
        return CHECK_DONE();
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        if (run(cases[c].set, 1))
            break;
        const double em = rms_pct(mom_Nm[0], mom_Nm[1]), ea = rms_pct(acc_mps2[0], acc_mps2[1]);
        printf("%s: tower-base moment %.3f %% of its std (bound %.2f), nacelle acceleration "
               "%.3f %% (bound %.2f)\n",
               cases[c].set, em, cases[c].moment_pct, ea, cases[c].accel_pct);
        CHECK(em <= cases[c].moment_pct);
        CHECK(ea <= cases[c].accel_pct);
        CHECK(em > 0.0); /* the choice is in effect */
    }
    return CHECK_DONE();
}
