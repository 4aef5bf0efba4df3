/* app_plant_act.c: the plant-side actions of a test procedure, scheduled by plant step
 * (app_plant_act.h). */
#include "app_plant_act.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "owt/cfg.h"
#include "owt/quantities.h"
#include "owt/simulator.h"
#include "owt/wave.h"
#include "owt/wind.h"

static void apply(struct app_plant_act *t, struct app_pa_item *it)
{
    switch (it->kind) {
    case APP_PA_OVERRIDE:
        t->forced[it->quantity] = 1;
        t->forced_si[it->quantity] = it->value_si;
        break;
    case APP_PA_RELEASE:
        t->forced[it->quantity] = 0;
        break;
    case APP_PA_GRID_LOSS:
        t->grid_lost = 1;
        break;
    case APP_PA_GRID_BACK:
        t->grid_back = t->grid_lost;
        t->grid_lost = 0;
        break;
    case APP_PA_CASE: /* checked when built: the run has waves / a rotor */
        if (it->wave)
            owt_sim_set_waves(t->sim, it->wave);
        if (it->wind && owt_sim_set_wind(t->sim, it->wind) == 0)
            it->wind = NULL; /* the rotor's now */
        break;
    default:
        break;
    }
}

static int pa_step(void *ctx, const struct owt_sim_cmd *cmd, struct owt_sim_out *out)
{
    struct app_plant_act *t = ctx;
    while (t->next < t->n && t->it[t->next].step <= t->k)
        apply(t, &t->it[t->next++]);
    t->k++;
    struct owt_sim_cmd c = *cmd;
    uint32_t tf = c.flags & (OWT_CMD_GEN_TORQUE | OWT_CMD_GEN_TORQUE_INTERNAL);
    if (tf) {
        t->torque_flags = tf;
        t->torque_Nm = c.gen_torque_Nm;
    }
    if (t->grid_lost) {
        c.flags = (c.flags & ~(uint32_t)OWT_CMD_GEN_TORQUE_INTERNAL) | OWT_CMD_GEN_TORQUE;
        c.gen_torque_Nm = 0;
    } else if (t->grid_back) {
        t->grid_back = 0;
        if (!tf) {
            c.flags |= t->torque_flags;
            c.gen_torque_Nm = t->torque_Nm;
        }
    }
    int rc = t->inner.step(t->inner.ctx, &c, out);
    for (size_t q = 0; q < owt_sim_outputs_count; q++)
        if (t->forced[q])
            memcpy((char *)out + owt_sim_outputs[q].offset, &t->forced_si[q], sizeof(double));
    return rc;
}

int app_pa_init(struct app_plant_act *t, struct owt_sim *sim, struct owt_plant *out)
{
    memset(t, 0, sizeof *t);
    t->sim = sim;
    owt_sim_plant(sim, &t->inner);
    t->torque_flags = OWT_CMD_GEN_TORQUE_INTERNAL;
    t->forced = calloc(owt_sim_outputs_count, 1);
    t->forced_si = calloc(owt_sim_outputs_count, sizeof(double));
    if (!t->forced || !t->forced_si)
        return OWT_E_NOMEM;
    *out = t->inner;
    out->ctx = t;
    out->step = pa_step;
    out->reset = NULL;
    return 0;
}

void app_pa_free(struct app_plant_act *t)
{
    for (size_t i = 0; i < t->n; i++) {
        free(t->it[i].wave);
        owt_wind_free(&t->it[i].wind);
    }
    t->n = 0;
    free(t->forced);
    free(t->forced_si);
    t->forced = NULL;
    t->forced_si = NULL;
}

int app_pa_add(struct app_plant_act *t, const struct app_pa_item *item)
{
    if (t->n == APP_PA_MAX || (t->n && item->step < t->it[t->n - 1].step))
        return OWT_E_RANGE;
    t->it[t->n++] = *item;
    return 0;
}

void app_pa_header(const struct app_plant_act *t, FILE *f)
{
    for (size_t i = 0; i < t->n; i++) {
        const struct app_pa_item *it = &t->it[i];
        fprintf(f, "# plant: %" PRIu64 " ", it->step);
        switch (it->kind) {
        case APP_PA_OVERRIDE:
            fprintf(f, "override %s=%.17g\n", owt_sim_outputs[it->quantity].name, it->value_si);
            break;
        case APP_PA_RELEASE:
            fprintf(f, "release %s\n", owt_sim_outputs[it->quantity].name);
            break;
        case APP_PA_GRID_LOSS:
            fputs("grid_loss\n", f);
            break;
        case APP_PA_GRID_BACK:
            fputs("grid_restore\n", f);
            break;
        default:
            fprintf(f, "case %s\n", it->keys);
            break;
        }
    }
}

/* simulation.use_waves and use_aero, as the simulator reads them (src/struct/sim.c): a
 * case change needs the part it changes from the start */
struct pa_uses {
    int waves, aero;
};
static const struct owt_cfg_field pa_use_fields[] = {
    OWT_CFG_BOOL(struct pa_uses, "use_waves", waves, 1),
    OWT_CFG_BOOL(struct pa_uses, "use_aero", aero, 0),
};

int app_pa_case_build(const char *config, const char *const *sets, size_t n_sets, const char *keys,
                      struct owt_wave **wave, struct owt_wind **wind, struct owt_diag *d)
{
    *wave = NULL;
    *wind = NULL;
    struct owt_cfg *cfg = NULL;
    int rc = owt_cfg_load(config, &cfg, d);
    for (size_t k = 0; !rc && k < n_sets; k++)
        rc = owt_cfg_set(cfg, sets[k], d);
    const struct owt_cfg_node *root = rc ? NULL : owt_cfg_root(cfg);
    const struct owt_cfg_node *sn = root ? owt_cfg_child(root, "simulation") : NULL;
    struct pa_uses u = {1, 0};
    int has_waves = 0, has_wind = 0;
    if (!rc)
        rc = owt_cfg_read_fields(sn, OWT_CFG_TABLE(pa_use_fields), &u, d);
    int use_waves = u.waves, use_aero = u.aero;
    struct owt_wave_params wp;
    if (!rc)
        rc = owt_wave_params_from_cfg(owt_cfg_child(root, "waves"), &wp, d);
    if (!rc && wp.kind == OWT_WAVE_NONE)
        use_waves = 0;
    char buf[APP_PA_TEXT];
    snprintf(buf, sizeof buf, "%s", keys);
    char *save = NULL;
    for (char *k = strtok_r(buf, " \n", &save); !rc && k; k = strtok_r(NULL, " \n", &save)) {
        has_waves |= !strncmp(k, "waves.", 6);
        has_wind |= !strncmp(k, "wind.", 5);
        if (strncmp(k, "waves.", 6) && strncmp(k, "wind.", 5))
            rc = owt_diag_set(d, OWT_E_CONFIG, "case", 0, "want waves.* or wind.* keys");
        else
            rc = owt_cfg_set(cfg, k, d);
    }
    if (!rc && has_waves && !use_waves)
        rc = owt_diag_set(d, OWT_E_CONFIG, "case", 0,
                          "a wave case change needs waves from the start (simulation.use_waves, "
                          "waves.kind regular or jonswap)");
    if (!rc && has_wind && !use_aero)
        rc = owt_diag_set(d, OWT_E_CONFIG, "case", 0,
                          "a wind case change needs the rotor (simulation.use_aero=true)");
    if (!rc && has_waves)
        rc = owt_wave_params_from_cfg(owt_cfg_child(root, "waves"), &wp, d);
    if (!rc && has_waves && !(*wave = malloc(sizeof **wave)))
        rc = OWT_E_NOMEM;
    if (!rc && has_waves)
        rc = owt_wave_init(&wp, *wave, d);
    if (!rc && has_wind)
        rc = owt_wind_create(owt_cfg_child(root, "wind"), wind, d);
    owt_cfg_free(&cfg);
    if (rc) {
        free(*wave);
        *wave = NULL;
        owt_wind_free(wind);
    }
    return rc;
}

static int quantity_of(const char *name, size_t len, size_t *q)
{
    for (size_t c = 0; c < owt_sim_outputs_count; c++)
        if (strlen(owt_sim_outputs[c].name) == len && !memcmp(owt_sim_outputs[c].name, name, len)) {
            *q = c;
            return 0;
        }
    return OWT_E_NOTFOUND;
}

int app_pa_parse(struct app_plant_act *t, const char *value, const char *config,
                 const char *const *sets, size_t n_sets, struct owt_diag *d)
{
    struct app_pa_item it;
    memset(&it, 0, sizeof it);
    char *end;
    it.step = strtoull(value, &end, 10);
    if (end == value || *end != ' ')
        return owt_diag_set(d, OWT_E_PARSE, "plant", 0, "want 'STEP ACTION'");
    const char *a = end + 1, *arg = strchr(a, ' ');
    size_t alen = arg ? (size_t)(arg - a) : strlen(a);
    arg = arg ? arg + 1 : "";
    int rc = 0;
    if (alen == 8 && !strncmp(a, "override", 8)) {
        const char *eq = strchr(arg, '=');
        it.kind = APP_PA_OVERRIDE;
        rc = eq ? quantity_of(arg, (size_t)(eq - arg), &it.quantity) : OWT_E_PARSE;
        if (!rc) {
            it.value_si = strtod(eq + 1, &end);
            rc = end == eq + 1 || *end || !isfinite(it.value_si) ? OWT_E_PARSE : 0;
        }
    } else if (alen == 7 && !strncmp(a, "release", 7)) {
        it.kind = APP_PA_RELEASE;
        rc = quantity_of(arg, strlen(arg), &it.quantity);
    } else if (alen == 9 && !strncmp(a, "grid_loss", 9)) {
        it.kind = APP_PA_GRID_LOSS;
    } else if (alen == 12 && !strncmp(a, "grid_restore", 12)) {
        it.kind = APP_PA_GRID_BACK;
    } else if (alen == 4 && !strncmp(a, "case", 4) && strlen(arg) < sizeof it.keys) {
        it.kind = APP_PA_CASE;
        snprintf(it.keys, sizeof it.keys, "%s", arg);
        rc = app_pa_case_build(config, sets, n_sets, it.keys, &it.wave, &it.wind, d);
        if (rc)
            return rc;
    } else {
        rc = OWT_E_PARSE;
    }
    if (!rc && (rc = app_pa_add(t, &it))) {
        free(it.wave);
        owt_wind_free(&it.wind);
    }
    if (rc && !d->msg[0])
        owt_diag_set(d, rc, "plant", 0, "not a plant action of owt-hil test");
    return rc;
}
