/* test_contract.c: the speed-independent contract of the simulator step. The values below
 * were recorded from the code before the step was optimized (commit c395c37: every RHS
 * re-evaluated its loads, mode shapes by pow(), outputs by a fresh RHS, the general
 * Cholesky); the optimized step must reproduce them. `test_contract --print` prints the
 * table again (for a deliberate change of the physics, with the reason in the commit).
 *
 * Cases without the BEM rotor (the hub-force stand-in; the rotor module is optimized
 * separately and its own tests pin it), with the rotor turning, the regular wave, gravity,
 * P-delta, the soil springs and dashpots and the nacelle damper:
 *   0 fixed base, sine hub force near the tower frequency, 300 steps of 0.01 s
 *   1 SPI (silty clay), same forcing, 300 steps
 *   (both with arkode-erk, RK4, on which they were recorded; the simulator's default is now
 *   arkode-erk3, docs/model.md section 6)
 *   2 SPI with the damper, JONSWAP sea, in-house rk4, 200 steps (re-recorded in the second
 *     session: the soil dashpots' omega1 now comes from the model with the damper locked,
 *     a physical change; cases 0 and 1 are still the c395c37 recordings)
 * Every case runs the paper's sea (C_M 1.0, C_D 0.6, Wheeler stretching: config/paper/waves.yaml)
 * on which it was recorded; config/waves.yaml now carries the turbine's HydroDyn coefficients
 * (issue 15), a change of the physics, not of the step this test pins.
 * Tolerance: only the order of floating-point operations changed (Horner instead of pow,
 * a fixed-size Cholesky, cached time-only loads), so agreement to round-off amplified by
 * the integration: 1e-9 relative to each quantity's peak over the run (the observed
 * difference is reported; anything physical would show at >= 1e-6). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "sim_fixture.h"
#include "owt/cfg.h"
#include "owt/err.h"
#include "owt/simulator.h"

#define NQ 10 /* recorded quantities */
#define PAPER_SEA                                                                                  \
    "waves.cm_coef=1.0", "waves.cd_coef=0.6", "waves.stretching=wheeler", "turbine.rna_rigid=false"
#define NCASE 3
#define NSAMP 4

static const char *const qname[NQ] = {"nacelle_disp_fa_m",
                                      "nacelle_vel_fa_mps",
                                      "nacelle_accel_fa_mps2",
                                      "nacelle_disp_ss_m",
                                      "tower_base_moment_fa_Nm",
                                      "tower_base_moment_ss_Nm",
                                      "mudline_moment_fa_Nm",
                                      "soil_reaction_x_N",
                                      "q1_edge1",
                                      "q4_flap1"};

static void pick(const struct owt_sim_out *o, double *v)
{
    v[0] = o->nacelle_disp_fa_m;
    v[1] = o->nacelle_vel_fa_mps;
    v[2] = o->nacelle_accel_fa_mps2;
    v[3] = o->nacelle_disp_ss_m;
    v[4] = o->tower_base_moment_fa_Nm;
    v[5] = o->tower_base_moment_ss_Nm;
    v[6] = o->mudline_moment_fa_Nm;
    v[7] = o->soil_reaction_mudline_N[0];
    v[8] = o->q[0];
    v[9] = o->q[3];
}

static const char *const case_sets[NCASE][16] = {
    {"simulation.hub_force.kind=sine", "simulation.hub_force.fa_N=8e5",
     "simulation.hub_force.amplitude_N=3e5", "simulation.hub_force.freq_Hz=0.3",
     "simulation.hub_force.ss_N=2e5", "simulation.fixed_base=true",
     "simulation.integrator=arkode-erk", PAPER_SEA, NULL},
    {"simulation.hub_force.kind=sine", "simulation.hub_force.fa_N=8e5",
     "simulation.hub_force.amplitude_N=3e5", "simulation.hub_force.freq_Hz=0.3",
     "simulation.hub_force.ss_N=2e5", "simulation.integrator=arkode-erk", PAPER_SEA, NULL},
    {"simulation.hub_force.kind=sine", "simulation.hub_force.fa_N=8e5",
     "simulation.hub_force.amplitude_N=3e5", "simulation.hub_force.freq_Hz=0.3",
     "turbine.damper.enabled=true", "waves.kind=jonswap", "waves.components_count=50",
     "simulation.integrator=rk4", PAPER_SEA, NULL},
};
static const int case_steps[NCASE] = {300, 300, 200};

/* recorded at c395c37 (samples at steps n/4, n/2, 3n/4, n) */
static const double ref[NCASE][NSAMP][NQ] = {
#include "contract_ref.inc"
};

static struct owt_sim *make_sim(const char *const *sets)
{
    return sim_fixture(sets, NULL);
}

static int run_case(int c, double out[NSAMP][NQ], double peak[NQ])
{
    struct owt_sim *s = make_sim(case_sets[c]);
    if (!s)
        return -1;
    const int n = case_steps[c];
    struct owt_sim_out o;
    int rc = 0, k2 = 0;
    for (int q = 0; q < NQ; q++)
        peak[q] = 0;
    for (int k = 1; k <= n && !rc; k++) {
        rc = owt_sim_step(s, NULL, &o);
        double v[NQ];
        pick(&o, v);
        for (int q = 0; q < NQ; q++)
            peak[q] = fmax(peak[q], fabs(v[q]));
        if (k * NSAMP == (k2 + 1) * n)
            memcpy(out[k2++], v, sizeof v);
    }
    owt_sim_free(&s);
    return rc;
}

int main(int argc, char **argv)
{
    const int print = argc > 1 && !strcmp(argv[1], "--print");
    for (int c = 0; c < NCASE; c++) {
        double got[NSAMP][NQ], peak[NQ];
        int rc = run_case(c, got, peak);
        CHECK_OK(rc);
        if (rc)
            continue;
        if (print) {
            printf("{\n");
            for (int k = 0; k < NSAMP; k++) {
                printf("  {");
                for (int q = 0; q < NQ; q++)
                    printf("%.17g%s", got[k][q], q + 1 < NQ ? ", " : "");
                printf("},\n");
            }
            printf("},\n");
            continue;
        }
        double worst = 0;
        int wq = 0;
        for (int k = 0; k < NSAMP; k++)
            for (int q = 0; q < NQ; q++) {
                const double scale = peak[q] > 0 ? peak[q] : 1.0;
                const double e = fabs(got[k][q] - ref[c][k][q]) / scale;
                if (e > worst)
                    worst = e, wq = q;
                CHECK(e <= 1e-9);
            }
        printf("case %d: worst difference %.2e of the peak (%s)\n", c, worst, qname[wq]);
    }
    return CHECK_DONE();
}
