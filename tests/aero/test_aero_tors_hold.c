/* test_aero_tors_hold.c: the beam torsion's held section angle (aero.torsion_angle_hold_s,
 * docs/model-aero.md "Blade torsion") on test_spread's 120 s turbulent case (25 m/s, SPI,
 * the damper on, 100 Hz): the default (0.1 s: the angle's products in the torque refreshed
 * every 11 calls per blade) against the same plant refreshing them in every call (0), the
 * RMS difference of the six figures (tower-base moment and nacelle acceleration fore-aft and
 * side-side, rotor thrust and torque) in % of the signal's std within HOLD_PCT, and not
 * zero (the choice is in use). Measured 0.0009 0.0073 0.0018 0.0071 0.0032 0.0029 %; issue
 * 18's rule for a choice's own figure is 0.1 %. */
#include <stdio.h>

#include "../struct/sim_fixture.h"
#include "check.h"
#include "owt/simulator.h"

#define NSTEP 12000 /* 120 s at 100 Hz */
#define NFIG SIM_NFIG
#define HOLD_PCT 0.02

static double sig[2][NFIG][NSTEP];

static int run(const char *extra, int slot)
{
    const char *const sets[] = {extra, NULL};
    return sim_fixture_figures(sets, NSTEP, &sig[slot][0][0]);
}

int main(void)
{
    if (run("aero.torsion_angle_hold_s=0", 0) || run("aero.torsion_angle_hold_s=0.1", 1))
        return CHECK_DONE();
    printf("held section angle (0.1 s) against every call, %% of the std:");
    for (int f = 0; f < NFIG; f++) {
        const double pct = sim_rms_pct(sig[0][f], sig[1][f], NSTEP);
        printf("%s %s %.4f", f ? "," : "", sim_fig_name(f), pct);
        CHECK(pct <= HOLD_PCT);
        CHECK(pct > 0.0);
    }
    printf("\n");
    return CHECK_DONE();
}
