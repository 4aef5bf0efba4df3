/* test_steady.c: the coupled plant's aeroelastic steady state against the IEA-22 OpenFAST
 * steady-state table (config/iea22/steady_state.csv, 3-24 m/s, BeamDyn blades, no tilt, no
 * gravity). Each row: the default turbine (config/default.yaml) with the BEM rotor, fixed
 * base, no waves, steady uniform wind (no shear), the row's pitch and rotor speed through the
 * schedule, shaft tilt 0 in the structure and the rotor, no tower shadow (as the reference),
 * start: static, so the blades' flap coordinates carry their static deflection under the
 * first step's loads and the rotor sees the deflected blades (aero.blade_deflection_geometry:
 * element moved along the axis, local cone reduced by atan of the flap slope). One step; the
 * rotor's mechanical power and thrust against the row's mech_power_W and thrust_N.
 *
 * Both BEM formulations (aero.bem_model): legacy (CCBlade, the default) and polar (AeroDyn's
 * BEM_Mod 2, as the IEA-22 deck).
 *
 * Measured (docs/model-aero.md "Aeroelastic steady state"), the beam torsion model of
 * config/aero.yaml (the 6x6's shear coupling with the internal forces, AeroDyn's aerodynamic
 * centre at the quarter chord, the centrifugal loads), on its 30 Gauss elements with the BEM
 * spread over 5 steps: largest |error| 2.98 % legacy (power at 24 m/s), 2.97 % polar (on
 * the 58 midpoints, k = 1: 2.95 / 2.93 %; on the 24 elements of 6 x 4 before: 2.85 / 2.84 %).
 * The section model this replaced: 3.58 % (thrust at 12 m/s). Asserted: every row within
 * the 3 %. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "owt/cfg.h"
#include "sim_fixture.h"
#include "owt/simulator.h"

int main(void)
{
    char path[1024];
    struct owt_csv *t = NULL;
    struct owt_diag d = {0};
    CHECK_OK(owt_csv_load(check_source_path(path, sizeof path, "config/iea22/steady_state.csv"), &t,
                          &d));
    if (!t)
        return CHECK_DONE();
    const size_t cv = (size_t)owt_csv_col(t, "wind_speed_mps"),
                 cp = (size_t)owt_csv_col(t, "mech_power_W"),
                 ct = (size_t)owt_csv_col(t, "thrust_N");
    static const char *const models[2] = {"aero.bem_model=legacy", "aero.bem_model=polar"};
    for (int mdl = 0; mdl < 2; mdl++) {
        double worst = 0.0, worst_v = 0.0;
        for (size_t row = 0; row < owt_csv_rows(t); row++) {
            const double v = owt_csv_num(t, row, cv), p_ref = owt_csv_num(t, row, cp),
                         t_ref = owt_csv_num(t, row, ct);
            char s_wind[64], s_sched[64];
            snprintf(s_wind, sizeof s_wind, "wind.hub_speed_mps=%.17g", v);
            snprintf(s_sched, sizeof s_sched, "simulation.schedule_wind_mps=%.17g", v);
            const char *sets[] = {"simulation.use_aero=true",
                                  "wind.kind=steady",
                                  s_wind,
                                  s_sched,
                                  "wind.shear_exp=0",
                                  "simulation.use_waves=false",
                                  "simulation.initial.start=static",
                                  "aero.tower_shadow=false",
                                  "aero.shaft_tilt_deg=0",
                                  "turbine.shaft_tilt_deg=0",
                                  "aero.blade_deflection_geometry=true",
                                  models[mdl],
                                  NULL};
            struct owt_sim *s = sim_fixture_fixed(sets);
            CHECK(s != NULL);
            if (!s)
                break;
            struct owt_sim_out y;
            CHECK_OK(owt_sim_step(s, NULL, &y));
            const double ep = y.rotor_power_W / p_ref - 1.0, et = y.rotor_thrust_N / t_ref - 1.0;
            printf("V=%4.1f  P=%8.3f MW (ref %8.3f, %+5.2f %%)  T=%7.1f kN (ref %7.1f, %+5.2f %%)  "
                   "flap tip %.2f m\n",
                   v, y.rotor_power_W / 1e6, p_ref / 1e6, 100.0 * ep, y.rotor_thrust_N / 1e3,
                   t_ref / 1e3, 100.0 * et, y.q[3]);
            CHECK_REL(y.rotor_power_W, p_ref, 0.03);
            CHECK_REL(y.rotor_thrust_N, t_ref, 0.03);
            /* the blades deflect downwind under the thrust */
            CHECK(y.q[3] > 0.5 && y.q[4] > 0.5 && y.q[5] > 0.5);
            if (fmax(fabs(ep), fabs(et)) > worst) {
                worst = fmax(fabs(ep), fabs(et));
                worst_v = v;
            }
            owt_sim_free(&s);
        }
        printf("%s: largest |dP|, |dT|: %.2f %% (at %.0f m/s)\n", models[mdl], 100.0 * worst,
               worst_v);
    }
    owt_csv_free(&t);
    return CHECK_DONE();
}
