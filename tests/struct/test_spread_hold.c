/* test_spread_hold: the spread solve's k from aero.bem_spread_hold_s and the interval of the
 * rotor's calls (docs/model-aero.md "Spread solve"): the simulator's integrator step with a
 * fixed-step method, its plant step with an adaptive one, k = 1 + round(hold / step): the
 * default 0.04 s is k = 5 at 100 Hz and 41 at 1 kHz (every solve held at most 40 ms at both
 * rates, which gives the spread the same accuracy), and the rotor alone, k = 1 until the
 * step is set. */
#include <math.h>
#include <stdio.h>

#include "check.h"
#include "sim_fixture.h"
#include "owt/aero.h"
#include "owt/cfg.h"
#include "owt/simulator.h"

/* k of the simulator of config/default.yaml with the rotor (steady wind), an integrator step
 * of the plant step and these overrides (NULL-terminated), or -1 */
static int k_of(const char *const *extra)
{
    const char *sets[12] = {"simulation.use_aero=true", "simulation.schedule_wind_mps=11",
                            "simulation.integrator_dt_s=0"}; /* one integrator step a step */
    size_t n = 3;
    for (size_t i = 0; extra[i] && n + 1 < sizeof sets / sizeof sets[0]; i++)
        sets[n++] = extra[i];
    sets[n] = NULL;
    struct owt_sim *s = sim_fixture(sets, NULL);
    CHECK(s != NULL);
    if (!s)
        return -1;
    const struct owt_aero *a = owt_sim_aero(s);
    CHECK(a != NULL);
    const int k = a ? owt_aero_spread_steps(a) : -1;
    owt_sim_free(&s);
    return k;
}

int main(void)
{
    static const struct {
        const char *what;
        const char *set[4];
        int k;
    } cases[] = {
        {"100 Hz, RK4 (the default 0.04 s)", {"simulation.dt_s=0.01", NULL}, 5},
        {"1 kHz, RK4", {"simulation.dt_s=0.001", NULL}, 41},
        {"100 Hz plant, 1 kHz RK4 sub-steps",
         {"simulation.dt_s=0.01", "simulation.integrator_dt_s=0.001", NULL},
         41},
        {"100 Hz, adaptive Dormand-Prince (one call a step)",
         {"simulation.dt_s=0.01", "simulation.integrator=arkode-dopri", NULL},
         5},
        {"50 Hz plant, 100 Hz RK4 sub-steps",
         {"simulation.dt_s=0.02", "simulation.integrator_dt_s=0.01", NULL},
         5},
        {"50 Hz", {"simulation.dt_s=0.02", NULL}, 3},
        {"100 Hz, 26 ms: 2.6 steps round to 3",
         {"simulation.dt_s=0.01", "aero.bem_spread_hold_s=0.026", NULL},
         4},
        {"hold 0: every element every step",
         {"simulation.dt_s=0.001", "aero.bem_spread_hold_s=0", NULL},
         1},
        {"hold below half a step",
         {"simulation.dt_s=0.01", "aero.bem_spread_hold_s=0.004", NULL},
         1},
        {"1 kHz, 9 ms", {"simulation.dt_s=0.001", "aero.bem_spread_hold_s=0.009", NULL}, 10},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const int k = k_of(cases[c].set);
        printf("%-52s k = %d (expected %d)\n", cases[c].what, k, cases[c].k);
        CHECK(k == cases[c].k);
    }

    /* the rotor alone: k is 1 until the call step is set; a bad step leaves it */
    char path[1024];
    struct owt_diag d = {0};
    struct owt_cfg *cfg = NULL;
    struct owt_aero *a = NULL;
    check_source_path(path, sizeof path, "config/aero.yaml");
    CHECK_OK(owt_cfg_load(path, &cfg, &d));
    if (cfg)
        CHECK_OK(owt_aero_create(owt_cfg_root(cfg), NULL, &a, &d));
    if (a) {
        CHECK(owt_aero_spread_steps(a) == 1);
        CHECK(owt_aero_set_call_step(a, 0.01) == 5);
        CHECK(owt_aero_set_call_step(a, 0.0) == OWT_E_RANGE);
        CHECK(owt_aero_set_call_step(a, -0.01) == OWT_E_RANGE);
        CHECK(owt_aero_set_call_step(a, NAN) == OWT_E_RANGE);
        CHECK(owt_aero_set_call_step(a, INFINITY) == OWT_E_RANGE);
        CHECK(owt_aero_spread_steps(a) == 5);
        CHECK(owt_aero_set_call_step(a, 0.0025) == 17);
        CHECK(owt_aero_set_call_step(a, 1e-9) == 1000000); /* capped */
        CHECK(owt_aero_set_call_step(a, 1.0) == 1);
    }
    owt_aero_free(&a);
    owt_cfg_free(&cfg);
    return CHECK_DONE();
}
