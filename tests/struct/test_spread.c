/* test_spread.c: the speed choices of the default rotor (config/aero.yaml) and integrator
 * against the exact configuration on a 120 s turbulent case: the paper's 25 m/s case (IEC
 * class A, Veers 15 x 15, seed 1; SPI, the regular wave, the damper on, 100 Hz, BEM per
 * step). Exact: the 58 station midpoints (aero.gauss_panels_count = 0), every element solved
 * every step (aero.bem_spread_hold_s = 0), Prandtl's factors evaluated in every residual
 * (aero.prandtl_table_count = 0), RK4 (arkode-erk). The RMS difference of six outputs (tower-base moment and
 * nacelle acceleration fore-aft and side-side, rotor thrust and torque) in % of the signal's
 * standard deviation stays within the bound measured for each choice; the default (30 Gauss
 * elements, 6 panels of 5, spread over k = 5 steps, the factors tabulated, integrated with
 * arkode-erk3) within default_pct, bounds that keep the 600 s figures of tools/bench within
 * the 1 % (docs/model-aero.md "Blade discretisation"), the tabulated factors alone (the default rotor against the
 * same with the factors evaluated, both RK4) within TABLE_PCT, and the integrator alone
 * (arkode-erk3, Kutta's third-order table, one RHS evaluation per step fewer: docs/model.md
 * section 6, against RK4, both the default rotor) within INTEG_PCT. (The
 * spread solve alone, 58 midpoints with k = 5, measured 0.040 0.114 0.159
 * 0.229 0.045 0.137 %: BENCHMARKS.md; not re-run here, to keep the test to four runs.) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "sim_fixture.h"
#include "owt/simulator.h"

#define NSTEP 12000 /* 120 s at 100 Hz */
#define NFIG SIM_NFIG
/* The default's bounds on this 120 s case, in the order of sim_fig_name(). The rule is on
 * the 600 s case of tools/bench (section 5), where the side-side figures grow: the default of
 * 6 x 4 = 24 elements measured here 0.495 0.711 0.715 0.921 0.556 0.278 % (within the old
 * bounds 0.6 0.9 0.9 1.0 0.7 0.4) but 1.049 % in nacelle side-side acceleration over 600 s
 * (0.456 0.714 0.803 1.049; its layout alone 1.001), 1.14 times its 120 s figure. The
 * default's 120 s figures times 1.15 stay within 1 % with these bounds, and the 6 x 4 layout
 * fails every one of them (`test_spread aero.gauss_panels_count=6 aero.gauss_points_count=4`).
 * 6 x 5 measured 0.124 0.474 0.480 0.643 0.186 0.180 % here, 0.118 0.432 0.537 0.695 over
 * 600 s (layout alone 0.123 0.413 0.534 0.677). */
static const double default_pct[] = {0.30, 0.62, 0.62, 0.80, 0.35, 0.25};
#define TABLE_PCT 0.01 /* the tabulated Prandtl factors against evaluated ones */
#define INTEG_PCT 0.02 /* arkode-erk3 against RK4 (measured 0.0005 0.0040 0.0018 0.0062 */
                       /* 0.0001 0.0001 %; with the exact rotor 0.0065 % at most) */

static double sig[3][NFIG][NSTEP]; /* the exact run, this case, the case before */

/* The case with extra "key=value" overrides after its own (NULL-terminated), then the
 * command line's, nstep steps: the six signals into dst[f * nstep + i]. */
static const char *const *arg_sets; /* the command line's overrides (main) */

static int run_to(const char *const *extra, int nstep, double *dst)
{
    const char *sets[24];
    size_t n = 0;
    for (size_t k = 0; extra && extra[k] && n + 1 < sizeof sets / sizeof sets[0]; k++)
        sets[n++] = extra[k];
    for (size_t k = 0; arg_sets && arg_sets[k] && n + 1 < sizeof sets / sizeof sets[0]; k++)
        sets[n++] = arg_sets[k];
    sets[n] = NULL;
    return sim_fixture_figures(sets, nstep, dst);
}

static int run(const char *const *extra, int slot)
{
    return run_to(extra, NSTEP, &sig[slot][0][0]);
}

/* The spread at 1 kHz against 100 Hz (aero.bem_spread_hold_s): the default rotor against
 * the same with every element solved every step, 20 s of the case at each rate; with the
 * same largest age of a held solve (40 ms: k = 5 and 41) the 1 kHz figures are within 10 %
 * of the 100 Hz ones (measured 0.053 0.090 0.061 0.109 0.090 0.186 % against 0.062 0.093
 * 0.061 0.113 0.093 0.198 %; k = 50, the same 50 ms between solves, gave 1.2-1.3 times
 * the 100 Hz figures before the Newton element solve, f0b90d2). */
#define RATE_S 20
static double rate_sig[2][NFIG * RATE_S * 1000];
static void rate_check(void)
{
    static const char *const every[] = {"aero.bem_spread_hold_s=0", NULL};
    double fig[2][NFIG];
    for (int r = 0; r < 2; r++) {
        const int nstep = RATE_S * (r ? 1000 : 100);
        const char *const dt[] = {r ? "simulation.dt_s=0.001" : "simulation.dt_s=0.01", NULL};
        const char *const dt_every[] = {dt[0], every[0], NULL};
        if (run_to(dt_every, nstep, rate_sig[0]) || run_to(dt, nstep, rate_sig[1]))
            return;
        for (int f = 0; f < NFIG; f++)
            fig[r][f] = sim_rms_pct(rate_sig[0] + f * nstep, rate_sig[1] + f * nstep, nstep);
    }
    printf("the spread at 1 kHz (k = 41) and 100 Hz (k = 5), %d s, against every element every "
           "step:",
           RATE_S);
    for (int f = 0; f < NFIG; f++) {
        printf("%s %s %.4f (%.4f)", f ? "," : "", sim_fig_name(f), fig[1][f], fig[0][f]);
        CHECK(fig[1][f] <= 1.1 * fig[0][f]);
        CHECK(fig[1][f] > 0.0);
    }
    printf("\n");
}

int main(int argc, char **argv)
{
    static const char *const exact[] = {"aero.gauss_panels_count=0", "aero.bem_spread_hold_s=0",
                                        "aero.prandtl_table_count=0",
                                        "simulation.integrator=arkode-erk", NULL};
    /* each choice and its bounds in % (measured on this case: BENCHMARKS.md); prev_pct > 0:
     * also against the case before (the choice's own effect) */
    static const struct {
        const char *name;
        const char *set[4];
        const double *bound_pct; /* NFIG */
        double prev_pct;
    } cases[] = {
        /* 30 Gauss elements, k = 5, Prandtl's factors evaluated in every residual; RK4 */
        {"30 Gauss elements, k = 5, factors evaluated, RK4",
         {"aero.prandtl_table_count=0", "simulation.integrator=arkode-erk", NULL},
         default_pct, /* measured 0.124 0.474 0.480 0.643 0.186 0.180 */
         0.0},
        /* the default rotor of config/aero.yaml: the same with the factors tabulated */
        {"default rotor (30 Gauss elements, k = 5, factors tabulated), RK4",
         {"simulation.integrator=arkode-erk", NULL},
         default_pct,
         TABLE_PCT},
        /* the default: the same integrated with Kutta's third-order table */
        {"default (the default rotor, arkode-erk3)",
         {NULL},
         default_pct, /* measured 0.124 0.474 0.480 0.643 0.186 0.180 */
         INTEG_PCT},
    };
    if (run(exact, 0))
        return CHECK_DONE();
    /* "key=value" arguments: applied to every case after the exact one (after the case's own
     * overrides), the same bounds asserted: e.g. aero.gauss_panels_count=6
     * aero.gauss_points_count=4, the layout before, fails them */
    if (argc > 1)
        arg_sets = (const char *const *)(argv + 1);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        if (run(cases[c].set, 1))
            break;
        printf("%s, RMS difference in %% of the std (bound):", cases[c].name);
        for (int f = 0; f < NFIG; f++) {
            const double e = sim_rms_pct(sig[0][f], sig[1][f], NSTEP);
            printf("%s %s %.3f (%.2f)", f ? "," : "", sim_fig_name(f), e, cases[c].bound_pct[f]);
            CHECK(e <= cases[c].bound_pct[f]);
            CHECK(e <= 1.0); /* the rule */
            CHECK(e > 0.0);  /* the choice is in effect */
        }
        printf("\n");
        if (cases[c].prev_pct > 0.0) {
            printf("  against the case before (bound %.3g):", cases[c].prev_pct);
            for (int f = 0; f < NFIG; f++) {
                const double e = sim_rms_pct(sig[2][f], sig[1][f], NSTEP);
                printf("%s %s %.4f", f ? "," : "", sim_fig_name(f), e);
                CHECK(e <= cases[c].prev_pct);
                CHECK(e > 0.0);
            }
            printf("\n");
        }
        memcpy(sig[2], sig[1], sizeof sig[1]);
    }
    if (argc <= 1) /* the rates' check is of the default alone */
        rate_check();
    return CHECK_DONE();
}
