/* emu_map.c: start-up half of the emulator runtime: the mapping document (busmap.yaml)
 * bound to the DBC by the one binder of owt/busmap.h and turned into the runtime's TX/RX
 * tables (ranges, saturation counting, ticks), run parameters (bus.yaml) and fault
 * specifications. Allocation and string work happen here only; the loop (emu.c) reads the
 * finished tables. */
#include <errno.h>
#include <stdio.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "emu_impl.h"
#include "owt/cfg.h"

/* Model outputs: the list of owt/quantities.h (index q = row of owt_sim_outputs). */
#define N_OUT owt_sim_outputs_count

const char *emu_quantity_name(int q);
const char *emu_quantity_name(int q)
{
    struct owt_busmap_quantity bq = {OWT_BUSMAP_OUTPUT, q};
    if (q >= Q_ST0) {
        bq.kind = OWT_BUSMAP_STATUS;
        bq.index = q - Q_ST0;
    }
    return owt_busmap_quantity_name(&bq);
}

size_t emu_output_offset(int q);
size_t emu_output_offset(int q)
{
    return owt_sim_outputs[q].offset;
}

static int find_output(const char *name)
{
    const struct owt_quantity *o = owt_quantity_find(owt_sim_outputs, N_OUT, name);
    return o ? (int)(o - owt_sim_outputs) : -1;
}

/* The runtime's index of a bound quantity: outputs by their row, status quantities from
 * Q_ST0; commands by their row of owt_sim_commands, controls from C_PITCH_ALL. */
static int emu_index(const struct owt_busmap_quantity *q)
{
    switch (q->kind) {
    case OWT_BUSMAP_OUTPUT:
        return q->index;
    case OWT_BUSMAP_STATUS:
        return Q_ST0 + q->index;
    case OWT_BUSMAP_COMMAND:
        return q->index;
    case OWT_BUSMAP_CONTROL:
        return C_PITCH_ALL + q->index;
    case OWT_BUSMAP_NONE:
        break;
    }
    return -1; /* not a quantity (an index, not an error code) */
}

/* One bound message into the runtime's table: ranges, saturation counting, the tick. */
static int msg_from_bound(struct owt_emu *e, const struct owt_busmap_message *bm,
                          struct emu_msg *em, int is_tx, struct owt_diag *d)
{
    em->m = bm->m;
    if (bm->has_e2e) {
        em->has_e2e = 1;
        em->e2e = bm->e2e;
    }
    for (size_t i = 0; i < bm->nsig; i++) {
        const struct owt_busmap_signal *bs = &bm->sig[i];
        struct emu_sig *es = &em->sig[em->nsig];
        es->sig = bs->sig;
        es->q = emu_index(&bs->q);
        es->k = bs->k;
        es->lo = -INFINITY;
        es->hi = INFINITY;
        if (es->sig->min != 0 || es->sig->max != 0) {
            es->lo = es->sig->min / es->k;
            es->hi = es->sig->max / es->k;
        }
        if (is_tx && es->q < Q_ST_T_S) {
            /* status counters saturate by design (docs/bus.md 1.3); model outputs are counted */
            size_t ln = strlen(owt_sim_outputs[es->q].name);
            es->counts_sat = 1;
            if (ln >= 11 && !strcmp(owt_sim_outputs[es->q].name + ln - 11, "azimuth_rad")) {
                es->turn = 2.0 * M_PI * es->k; /* a full turn in the DBC's unit */
                es->counts_sat = 0;
            }
        }
        em->nsig++;
    }
    if (is_tx) {
        if (bm->period_ms <= 0)
            return owt_cfg_error(bm->node, d, "message '%s' has no GenMsgCycleTime: give period_ms",
                                 bm->m->name);
        double ticks = bm->period_ms * 1e-3 / e->p.period_s;
        em->period_ticks = (uint32_t)llround(ticks);
        if (em->period_ticks < 1 || fabs(ticks - (double)em->period_ticks) > 1e-6)
            return owt_cfg_error(bm->node, d,
                                 "message '%s': cycle %g ms is not a whole number of "
                                 "%g ms ticks",
                                 bm->m->name, bm->period_ms, e->p.period_s * 1e3);
        em->phase = (uint32_t)bm->phase_ticks % em->period_ticks;
    }
    return 0;
}

static void rx_role(struct owt_emu *e, const struct owt_dbc_message *m, int role, int *idx)
{
    *idx = -1;
    if (!m)
        return;
    struct emu_msg *em = &e->rx[e->nrx];
    em->m = m;
    em->role = role;
    if (role == ROLE_HEARTBEAT) {
        char sn[OWT_EMU_NAME_MAX + 8];
        snprintf(sn, sizeof sn, "%s_State", em->m->short_name ? em->m->short_name : em->m->name);
        em->state_sig = owt_dbc_find_signal(em->m, sn);
    }
    struct owt_e2e_layout lo;
    if (owt_e2e_layout(em->m, &lo) == 0) {
        em->has_e2e = 1;
        em->e2e = lo;
    }
    *idx = (int)e->nrx++;
}

static int resolve_faults(struct owt_emu *e, struct owt_diag *d)
{
    for (size_t i = 0; i < e->p.n_faults; i++) {
        const struct owt_emu_fault *f = &e->p.faults[i];
        e->fault_q[i] = -1;
        if (f->kind >= OWT_EMU_FAULT_FREEZE) {
            e->fault_q[i] = find_output(f->target);
            if (e->fault_q[i] < 0)
                return owt_diag_set(d, OWT_E_CONFIG, "fault", 0,
                                    "'%s' is not a model output quantity", f->target);
            continue;
        }
        const struct owt_dbc_message *m = owt_dbc_find_message(e->dbc, f->target);
        if (!m) {
            char *end;
            errno = 0;
            unsigned long id = strtoul(f->target, &end, 0);
            if (!*end && !errno && end != f->target)
                m = owt_dbc_find_id(e->dbc, (uint32_t)id);
        }
        size_t k;
        for (k = 0; k < e->ntx; k++)
            if (e->tx[k].m == m)
                break;
        if (!m || k == e->ntx)
            return owt_diag_set(d, OWT_E_CONFIG, "fault", 0,
                                "'%s' is not a message the emulator sends", f->target);
        e->tx[k].fault_mask |= 1u << i;
    }
    return 0;
}

int emu_build_tables(struct owt_emu *e, const struct owt_cfg_node *map, struct owt_diag *d)
{
    e->sync_idx = e->hb_idx = e->boot_idx = -1;
    if (owt_sim_commands_count != C_PITCH_ALL) /* the command rows come first (emu_impl.h) */
        return owt_diag_set(d, OWT_E_CONFIG, "emu", 0, "command list and runtime disagree");
    struct owt_busmap *bm;
    int rc = owt_busmap_bind(e->dbc, map, NULL, &bm, d); /* strict: every signal binds */
    if (rc < 0)
        return rc;
    for (size_t i = 0; rc == 0 && i < bm->ntx; i++)
        if ((rc = msg_from_bound(e, &bm->tx[i], &e->tx[e->ntx], 1, d)) == 0)
            e->ntx++;
    for (size_t i = 0; rc == 0 && i < bm->nrx; i++) {
        e->rx[e->nrx].role = ROLE_CMD;
        if ((rc = msg_from_bound(e, &bm->rx[i], &e->rx[e->nrx], 0, d)) == 0)
            e->nrx++;
    }
    if (rc == 0) {
        rx_role(e, bm->sync, ROLE_SYNC, &e->sync_idx);
        rx_role(e, bm->heartbeat, ROLE_HEARTBEAT, &e->hb_idx);
        /* the boot-up/heartbeat message: a tx message also sent at start and end */
        for (size_t i = 0; bm->boot && i < e->ntx; i++)
            if (e->tx[i].m == bm->boot)
                e->boot_idx = (int)i;
        if (bm->boot && e->boot_idx < 0)
            rc = owt_cfg_error(owt_cfg_child(map, "boot"), d, "boot: '%s' is not a tx message",
                               bm->boot->name);
        for (size_t i = 0; i < e->ntx; i++)
            for (size_t k = 0; k < e->tx[i].nsig; k++)
                if (e->tx[i].sig[k].q == Q_ST_MATRIX_VERSION && e->tx[i].sig[k].sig->n_choices)
                    e->matrix_version = (double)e->tx[i].sig[k].sig->choices[0].value;
    }
    owt_busmap_free(&bm);
    if (rc < 0)
        return rc;
    if (e->p.mode == OWT_EMU_LOCKSTEP && e->sync_idx < 0)
        return owt_cfg_error(map, d, "lock-step needs a 'sync' message in the mapping");
    for (size_t i = 0; i < e->nrx; i++)
        owt_e2e_rx_init(&e->rx[i].rx, 3);
    return resolve_faults(e, d);
}

int owt_emu_check_map(const struct owt_dbc *dbc, const struct owt_cfg_node *map,
                      const struct owt_emu_params *p, struct owt_diag *d)
{
    if (!dbc || !map || !p || !(p->period_s > 0))
        return owt_diag_set(d, OWT_E_CONFIG, "emu", 0, "missing DBC, mapping or tick");
    struct owt_emu *e = calloc(1, sizeof *e); /* tables only: no bus, plant or ring */
    if (!e)
        return owt_diag_set(d, OWT_E_NOMEM, "emu", 0, "out of memory");
    e->p = *p;
    e->dbc = dbc;
    int rc = emu_build_tables(e, map, d);
    free(e);
    return rc;
}

/* ---- parameters and faults ---- */

void owt_emu_params_default(struct owt_emu_params *p)
{
    memset(p, 0, sizeof *p);
    p->mode = OWT_EMU_REALTIME;
    p->period_s = 0.01;
    p->watchdog_timeout_s = 0.5;
    p->rx_max_per_tick = 0;
    p->rx_budget_fraction = 0.5;
    p->lockstep_retries = 20;
    p->lockstep_timeout_s = 5;
    p->range_policy = OWT_EMU_CLAMP;
    p->seed = 1;
    p->lock_memory = 1;
}

static int parse_u64(const char *s, uint64_t *v)
{
    char *end;
    errno = 0;
    unsigned long long x = strtoull(s, &end, 0);
    if (errno || end == s || *end || s[0] == '-')
        return OWT_E_PARSE;
    *v = x;
    return 0;
}

static int parse_dbl(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return (errno || end == s || *end || !isfinite(*v)) ? OWT_E_PARSE : 0;
}

int owt_emu_fault_parse(const char *text, struct owt_emu_fault *f, struct owt_diag *d)
{
    static const char *const kinds[] = {NULL,      "drop",   "delay", "repeat",
                                        "corrupt", "freeze", "noise", "bias"};
    memset(f, 0, sizeof *f);
    f->every = 1;
    f->until_step = UINT64_MAX;
    char buf[256];
    if (strlen(text) >= sizeof buf)
        return owt_diag_set(d, OWT_E_CONFIG, "fault", 0, "fault spec too long");
    strcpy(buf, text);
    snprintf(f->text, sizeof f->text, "%s", text);
    char *colon = strchr(buf, ':');
    if (!colon)
        return owt_diag_set(d, OWT_E_CONFIG, "fault", 0, "'%s': expected KIND:TARGET[,key=value]",
                            text);
    *colon = 0;
    for (int k = 1; k <= OWT_EMU_FAULT_BIAS; k++)
        if (!strcmp(buf, kinds[k]))
            f->kind = k;
    if (!f->kind)
        return owt_diag_set(
            d, OWT_E_CONFIG, "fault", 0,
            "'%s': unknown fault kind (drop, delay, repeat, corrupt, freeze, noise, bias)", buf);
    char *save = NULL, *tok = strtok_r(colon + 1, ",", &save);
    if (!tok || strlen(tok) >= sizeof f->target)
        return owt_diag_set(d, OWT_E_CONFIG, "fault", 0, "'%s': missing or too long target", text);
    strcpy(f->target, tok);
    while ((tok = strtok_r(NULL, ",", &save))) {
        char *eq = strchr(tok, '=');
        if (!eq)
            return owt_diag_set(d, OWT_E_CONFIG, "fault", 0, "'%s': expected key=value", tok);
        *eq = 0;
        const char *val = eq + 1;
        uint64_t u = 0;
        double x = 0.0;
        int bad = 0;
        if (!strcmp(tok, "p")) {
            bad = parse_dbl(val, &x) < 0 || x <= 0 || x > 1;
            f->prob = x;
        } else if (!strcmp(tok, "every")) {
            bad = parse_u64(val, &u) < 0 || u < 1 || u > UINT32_MAX;
            f->every = (uint32_t)u;
        } else if (!strcmp(tok, "ticks")) {
            bad = parse_u64(val, &u) < 0 || u < 1 || u > 1000;
            f->delay_ticks = (uint32_t)u;
        } else if (!strcmp(tok, "sigma")) {
            bad = parse_dbl(val, &f->sigma) < 0 || f->sigma < 0;
        } else if (!strcmp(tok, "value")) {
            bad = parse_dbl(val, &f->value) < 0;
        } else if (!strcmp(tok, "from")) {
            bad = parse_u64(val, &f->from_step) < 0;
        } else if (!strcmp(tok, "until")) {
            bad = parse_u64(val, &f->until_step) < 0;
        } else {
            return owt_diag_set(d, OWT_E_CONFIG, "fault", 0,
                                "'%s': unknown key (p, every, ticks, "
                                "sigma, value, from, until)",
                                tok);
        }
        if (bad)
            return owt_diag_set(d, OWT_E_CONFIG, "fault", 0, "'%s=%s': bad value", tok, val);
    }
    if (f->kind == OWT_EMU_FAULT_DELAY && f->delay_ticks == 0)
        return owt_diag_set(d, OWT_E_CONFIG, "fault", 0, "'%s': delay needs ticks=N", text);
    if (f->kind == OWT_EMU_FAULT_NOISE && f->sigma <= 0)
        return owt_diag_set(d, OWT_E_CONFIG, "fault", 0, "'%s': noise needs sigma=S > 0", text);
    return 0;
}

static const char *const emu_modes[] = {"realtime", "lockstep", "afap", NULL};
static const char *const emu_policies[] = {"clamp", "reject", NULL};
#define T_ struct owt_emu_params
static const struct owt_cfg_field emu_fields[] = {
    OWT_CFG_ENUM_KEEP(T_, "mode", mode, emu_modes),
    OWT_CFG_NUM_KEEP(T_, "period_s", period_s, 1e-5, 10),
    OWT_CFG_NUM_KEEP(T_, "watchdog_timeout_s", watchdog_timeout_s, 1e-4, 1e6),
    OWT_CFG_NUM_KEEP(T_, "rx_frames_per_tick_count", rx_max_per_tick, 0, 1 << 24),
    OWT_CFG_NUM_KEEP(T_, "rx_budget_ratio", rx_budget_fraction, 0.01, 1),
    OWT_CFG_NUM_KEEP(T_, "lockstep_retries_count", lockstep_retries, 1, 1000000000),
    OWT_CFG_NUM_KEEP(T_, "lockstep_timeout_s", lockstep_timeout_s, 0.01, 1e6),
    OWT_CFG_ENUM_KEEP(T_, "out_of_range", range_policy, emu_policies),
    OWT_CFG_NUM_KEEP(T_, "fault_seed", seed, 0, INT64_MAX),
    OWT_CFG_NUM_KEEP(T_, "fifo_prio", fifo_priority, 0, 99),
    OWT_CFG_BOOL_KEEP(T_, "lock_memory", lock_memory),
    OWT_CFG_NUM_KEEP(T_, "log_ring_count", log_ring_len, 0, 1 << 24),
};
#undef T_

int owt_emu_params_from_cfg(const struct owt_cfg_node *n, struct owt_emu_params *p,
                            struct owt_diag *d)
{
    int rc = owt_cfg_read_fields(n, OWT_CFG_TABLE(emu_fields), p, d);
    if (rc < 0)
        return rc;
    if (p->log_ring_len & (p->log_ring_len - 1)) /* checked here, with its line, before the bus
                                                    opens */
        return owt_cfg_error(owt_cfg_child(n, "log_ring_count"), d,
                             "log_ring_count %lld is not a power of two (or 0: 8192)",
                             (long long)p->log_ring_len);
    const struct owt_cfg_node *fl = owt_cfg_child(n, "faults");
    if (fl) {
        if (owt_cfg_kind(fl) != OWT_CFG_SEQ)
            return owt_cfg_error(fl, d, "faults: expected a list of \"KIND:TARGET[,key=value]\"");
        for (size_t i = 0; i < owt_cfg_len(fl); i++) {
            const struct owt_cfg_node *it = owt_cfg_item(fl, i);
            const char *s = owt_cfg_scalar(it);
            if (!s || p->n_faults == OWT_EMU_MAX_FAULTS)
                return owt_cfg_error(it, d, "faults: a string each, at most %d",
                                     OWT_EMU_MAX_FAULTS);
            struct owt_diag fd;
            if (owt_emu_fault_parse(s, &p->faults[p->n_faults], &fd) < 0)
                return owt_cfg_error(it, d, "%s", fd.msg);
            p->n_faults++;
        }
    }
    return 0;
}
