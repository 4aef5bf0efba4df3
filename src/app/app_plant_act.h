/* app_plant_act.h: the plant-side actions of a test procedure (docs/testing-firmware.md):
 * a sensor override and its release, a grid loss and its restore, a wind or wave case
 * change, as a wrapper around the plant that applies each at the plant step it was
 * scheduled for, and as lines of a run log's header,
 *
 *   # plant: STEP override QUANTITY=VALUE | release QUANTITY | grid_loss | grid_restore
 *   # plant: STEP case KEY=VALUE [KEY=VALUE]...        (waves.* / wind.* keys)
 *
 * (STEP: the first plant step it acts on), so that owt-hil resim repeats them bit for bit
 * (`owt-hil test` schedules them as they fire, resim from the header). Init, add and
 * case_build allocate; the wrapper's step does not. */
#ifndef APP_PLANT_ACT_H
#define APP_PLANT_ACT_H

#include <stdint.h>
#include <stdio.h>

#include "owt/err.h"
#include "owt/sim.h"

struct owt_sim;
struct owt_wave;
struct owt_wind;

enum { APP_PA_OVERRIDE = 1, APP_PA_RELEASE, APP_PA_GRID_LOSS, APP_PA_GRID_BACK, APP_PA_CASE };
#define APP_PA_MAX 64
#define APP_PA_TEXT 256

struct app_pa_item {
    uint64_t step;
    int kind;
    size_t quantity; /* OVERRIDE, RELEASE: index in owt_sim_outputs */
    double value_si; /* OVERRIDE */
    struct owt_wave *wave;
    struct owt_wind *wind;  /* CASE (owned until applied) */
    char keys[APP_PA_TEXT]; /* CASE: the keys, separated by spaces */
};

struct app_plant_act {
    struct owt_plant inner;
    struct owt_sim *sim;
    uint64_t k; /* plant steps run */
    struct app_pa_item it[APP_PA_MAX];
    size_t n, next;
    int grid_lost, grid_back;
    uint32_t torque_flags; /* the last torque command the emulator gave (restored) */
    double torque_Nm;
    unsigned char *forced; /* per plant output */
    double *forced_si;
};

/* Wrap sim's plant: *out steps it through t (t outlives *out's use). */
int app_pa_init(struct app_plant_act *t, struct owt_sim *sim, struct owt_plant *out);
void app_pa_free(struct app_plant_act *t); /* also the waves and winds not applied */
/* Schedule an action from plant step `step` on (steps in non-decreasing order); takes
 * ownership of wave and wind. OWT_E_RANGE when full or out of order. */
int app_pa_add(struct app_plant_act *t, const struct app_pa_item *item);
/* The header lines of every scheduled action. */
void app_pa_header(const struct app_plant_act *t, FILE *f);
/* The sea state and/or wind field of a case change: the configuration file with sets and
 * then keys (KEY=VALUE separated by spaces or newlines; waves.* and wind.* only) applied.
 * *wave / *wind NULL when no key of theirs. Errors name the reason in d. */
int app_pa_case_build(const char *config, const char *const *sets, size_t n_sets, const char *keys,
                      struct owt_wave **wave, struct owt_wind **wind, struct owt_diag *d);
/* One header value ("STEP ACTION [ARG]...") scheduled (a case built through
 * app_pa_case_build with config and sets). */
int app_pa_parse(struct app_plant_act *t, const char *value, const char *config,
                 const char *const *sets, size_t n_sets, struct owt_diag *d);

#endif
