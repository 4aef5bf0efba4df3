/* busmap.c: the mapping document bound to a DBC (owt/busmap.h). Start-up only allocates and
 * compares strings; the per-step functions at the end read the finished tables. */
#include "owt/busmap.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "owt/cfg.h"
#include "owt/dbc.h"
#include "owt/frame.h"
#include "owt/quantities.h"
#include "owt/units.h"

static const char *const status_names[OWT_BUSMAP_ST_COUNT] = {
    [OWT_BUSMAP_ST_T_S] = "status.t_s",
    [OWT_BUSMAP_ST_STEP] = "status.step_count",
    [OWT_BUSMAP_ST_MODE] = "status.mode_code",
    [OWT_BUSMAP_ST_FLAGS] = "status.flags_bits",
    [OWT_BUSMAP_ST_OVERRUNS] = "status.overruns_count",
    [OWT_BUSMAP_ST_RX_REJECTED] = "status.rx_rejected_count",
    [OWT_BUSMAP_ST_RX_UNKNOWN] = "status.rx_unknown_count",
    [OWT_BUSMAP_ST_TX_FULL] = "status.tx_full_count",
    [OWT_BUSMAP_ST_WATCHDOG] = "status.watchdog_bit",
    [OWT_BUSMAP_ST_LATE_MAX_US] = "status.late_max_us",
    [OWT_BUSMAP_ST_CMD_APPLIED] = "status.cmd_applied_count",
    [OWT_BUSMAP_ST_DAMPER_MODE] = "status.damper_mode_index",
    [OWT_BUSMAP_ST_RX_BAD_CRC] = "status.rx_bad_crc_count",
    [OWT_BUSMAP_ST_RX_BAD_COUNTER] = "status.rx_bad_counter_count",
    [OWT_BUSMAP_ST_RX_BAD_LEN] = "status.rx_bad_len_count",
    [OWT_BUSMAP_ST_RX_CLAMPED] = "status.rx_clamped_count",
    [OWT_BUSMAP_ST_RX_KERNEL_DROPPED] = "status.rx_kernel_dropped_count",
    [OWT_BUSMAP_ST_RX_READ] = "status.rx_read_count",
    [OWT_BUSMAP_ST_RX_REPEATS] = "status.rx_repeats_count",
    [OWT_BUSMAP_ST_EMU_STATE] = "status.emu_state_code",
    [OWT_BUSMAP_ST_MATRIX_VERSION] = "status.matrix_version_code",
};

static const char *const control_names[OWT_BUSMAP_CTL_COUNT] = {
    [OWT_BUSMAP_CTL_PITCH_ALL] = "pitch_cmd_collective_rad",
    [OWT_BUSMAP_CTL_PITCH_MODE] = "pitch_mode_index",
    [OWT_BUSMAP_CTL_DAMPER_MODE] = "damper_mode_index",
    [OWT_BUSMAP_CTL_DAMPER_DAMP] = "damper_damp_Nspm",
    [OWT_BUSMAP_CTL_GEN_ENABLE] = "gen_torque_enable_index",
};

static int name_in(const char *const *names, int n, const char *name)
{
    for (int i = 0; i < n; i++)
        if (!strcmp(names[i], name))
            return i;
    return -1;
}

int owt_busmap_quantity(const char *name, enum owt_busmap_dir dir, struct owt_busmap_quantity *q)
{
    q->kind = OWT_BUSMAP_NONE;
    q->index = -1;
    if (!name)
        return OWT_E_NOTFOUND;
    const struct owt_quantity *l = dir == OWT_BUSMAP_TX ? owt_sim_outputs : owt_sim_commands;
    size_t n = dir == OWT_BUSMAP_TX ? owt_sim_outputs_count : owt_sim_commands_count;
    const struct owt_quantity *e = owt_quantity_find(l, n, name);
    int i;
    if (e) {
        q->kind = dir == OWT_BUSMAP_TX ? OWT_BUSMAP_OUTPUT : OWT_BUSMAP_COMMAND;
        q->index = (int)(e - l);
    } else if (dir == OWT_BUSMAP_TX &&
               (i = name_in(status_names, OWT_BUSMAP_ST_COUNT, name)) >= 0) {
        q->kind = OWT_BUSMAP_STATUS;
        q->index = i;
    } else if (dir == OWT_BUSMAP_RX &&
               (i = name_in(control_names, OWT_BUSMAP_CTL_COUNT, name)) >= 0) {
        q->kind = OWT_BUSMAP_CONTROL;
        q->index = i;
    } else {
        return OWT_E_NOTFOUND;
    }
    return 0;
}

const char *owt_busmap_quantity_name(const struct owt_busmap_quantity *q)
{
    int i = q->index;
    switch (q->kind) {
    case OWT_BUSMAP_OUTPUT:
        return i >= 0 && (size_t)i < owt_sim_outputs_count ? owt_sim_outputs[i].name : "?";
    case OWT_BUSMAP_COMMAND:
        return i >= 0 && (size_t)i < owt_sim_commands_count ? owt_sim_commands[i].name : "?";
    case OWT_BUSMAP_STATUS:
        return i >= 0 && i < OWT_BUSMAP_ST_COUNT ? status_names[i] : "?";
    case OWT_BUSMAP_CONTROL:
        return i >= 0 && i < OWT_BUSMAP_CTL_COUNT ? control_names[i] : "?";
    case OWT_BUSMAP_NONE:
        break;
    }
    return "?";
}

static int message_init(struct owt_busmap_message *bm, const struct owt_dbc *dbc, const char *name,
                        const struct owt_cfg_node *where, struct owt_diag *d)
{
    memset(bm, 0, sizeof *bm);
    bm->node = where;
    bm->m = owt_dbc_find_message(dbc, name);
    if (!bm->m)
        return owt_cfg_error(where, d, "message '%s' is not in the DBC", name);
    if (owt_e2e_layout(bm->m, &bm->e2e) == 0)
        bm->has_e2e = 1;
    return 0;
}

/* The fixed keys of the mapping: a signal's quantity ({quantity: Q, factor: K}; factor is
 * parsed in bind_signal), an entry's message, the roles. The keys of `signals` are the
 * DBC's signal names, looked up in the DBC. */
struct busmap_names {
    const char *name;
};
static const struct owt_cfg_field signal_fields[] = {
    OWT_CFG_STR_REQ(struct busmap_names, "quantity", name),
};
static const struct owt_cfg_field message_fields[] = {
    OWT_CFG_STR_REQ(struct busmap_names, "message", name),
};
struct busmap_roles {
    const char *sync, *heartbeat, *boot;
};
static const struct owt_cfg_field role_fields[] = {
    OWT_CFG_STR(struct busmap_roles, "sync", sync, NULL),
    OWT_CFG_STR(struct busmap_roles, "heartbeat", heartbeat, NULL),
    OWT_CFG_STR(struct busmap_roles, "boot", boot, NULL),
};

/* One signal of an entry's `signals`: 1 bound, 0 left out, negative an error. */
static int bind_signal(struct owt_busmap_message *bm, const struct owt_cfg_node *v,
                       const char *sname, enum owt_busmap_dir dir, const struct owt_busmap_opts *o,
                       struct owt_diag *d)
{
    const char *mname = bm->m->name;
    const char *qname = owt_cfg_scalar(v);
    double factor = 0; /* {quantity: Q, factor: K}: K DBC units per SI unit, given */
    if (!qname && owt_cfg_kind(v) == OWT_CFG_MAP) {
        struct busmap_names q = {NULL};
        int rc = owt_cfg_read_fields(v, OWT_CFG_TABLE(signal_fields), &q, d);
        if (rc < 0)
            return rc;
        qname = q.name;
        /* `factor` is the DBC's word (physical per raw), so it has no unit suffix: read here,
         * not through owt_cfg_get_double's suffix rule */
        const struct owt_cfg_node *fn = owt_cfg_child(v, "factor");
        if (fn) {
            const char *ft = owt_cfg_scalar(fn);
            char *end = NULL;
            errno = 0;
            factor = ft ? strtod(ft, &end) : 0;
            if (!ft || errno || end == ft || *end || !(factor != 0 && isfinite(factor)))
                return owt_cfg_error(fn, d,
                                     "signal '%s': factor must be a finite number other "
                                     "than 0 (DBC units per SI unit)",
                                     sname);
        }
    }
    if (o->strict)
        owt_cfg_mark_used(v);
    if (!qname) {
        if (o->strict)
            return owt_cfg_error(v, d,
                                 "signal '%s': expected a quantity name or {quantity: Q, "
                                 "factor: K}",
                                 sname);
        return 0;
    }
    struct owt_busmap_signal s = {.slot = -1};
    int known = owt_busmap_quantity(qname, dir, &s.q) == 0;
    if (o->strict) {
        /* the emulator's order: the signal, then its quantity */
        s.sig = owt_dbc_find_signal(bm->m, sname);
        if (!s.sig)
            return owt_cfg_error(v, d, "signal '%s' is not in message '%s'", sname, mname);
        if (s.sig->is_muxed || s.sig->is_mux_switch)
            return owt_cfg_error(v, d, "signal '%s' is multiplexed: not supported in the mapping",
                                 sname);
        if (!known)
            return owt_cfg_error(v, d, "'%s' is not a %s (see docs/bus.md)", qname,
                                 dir == OWT_BUSMAP_TX ? "model output or status quantity"
                                                      : "command input");
        if (o->take)
            s.slot = o->take(o->ctx, dir, &s.q, qname);
    } else {
        if (known && o->take)
            s.slot = o->take(o->ctx, dir, &s.q, qname);
        if (!known || s.slot < 0)
            return 0; /* a quantity this client does not use */
        s.sig = owt_dbc_find_signal(bm->m, sname);
        if (!s.sig)
            return owt_cfg_error(v, d, "signal '%s' is not in message '%s'", sname, mname);
    }
    if (factor != 0)
        s.k = factor;
    else if (owt_unit_factor(qname, s.sig->unit, &s.k) < 0)
        return owt_cfg_error(
            v, d, "signal '%s' is in '%s', which does not convert to the SI unit of '%s'", sname,
            s.sig->unit, qname);
    if (bm->nsig >= OWT_BUSMAP_MAX_SIG)
        return owt_cfg_error(v, d, "more than %d signals", OWT_BUSMAP_MAX_SIG);
    if (!o->strict)
        owt_cfg_mark_used(v);
    bm->sig[bm->nsig++] = s;
    return 1;
}

/* The keys of a TX message besides `message` and `signals`. */
#define T_ struct owt_busmap_message
static const struct owt_cfg_field tx_fields[] = {
    OWT_CFG_NUM_KEEP(T_, "period_ms", period_ms, 0, 1e7),
    OWT_CFG_NUM(T_, "phase_ticks", phase_ticks, 0, 1000000, 0),
};
#undef T_

static int bind_message(struct owt_busmap_message *bm, const struct owt_dbc *dbc,
                        const struct owt_cfg_node *item, enum owt_busmap_dir dir,
                        const struct owt_busmap_opts *o, struct owt_diag *d)
{
    struct busmap_names mn = {NULL};
    int rc = owt_cfg_read_fields(item, OWT_CFG_TABLE(message_fields), &mn, d);
    if (rc < 0)
        return rc;
    if ((rc = message_init(bm, dbc, mn.name, item, d)) < 0)
        return rc;
    const struct owt_cfg_node *sigs = owt_cfg_child(item, "signals");
    if (sigs && owt_cfg_kind(sigs) != OWT_CFG_MAP)
        return owt_cfg_error(sigs, d, "signals: expected a mapping SIGNAL: QUANTITY");
    size_t n = sigs ? owt_cfg_len(sigs) : 0;
    if (o->strict && n > OWT_BUSMAP_MAX_SIG)
        return owt_cfg_error(sigs, d, "more than %d signals", OWT_BUSMAP_MAX_SIG);
    for (size_t i = 0; i < n; i++)
        if ((rc = bind_signal(bm, owt_cfg_item(sigs, i), owt_cfg_key_at(sigs, i), dir, o, d)) < 0)
            return rc;
    if (dir == OWT_BUSMAP_TX) {
        bm->period_ms = bm->m->cycle_time_ms; /* the default: the DBC's cycle time */
        rc = owt_cfg_read_fields(item, OWT_CFG_TABLE(tx_fields), bm, d);
        if (rc < 0)
            return rc;
    }
    return 0;
}

static int bind_list(struct owt_busmap *bm, const struct owt_dbc *dbc,
                     const struct owt_cfg_node *map, enum owt_busmap_dir dir,
                     const struct owt_busmap_opts *o, struct owt_diag *d)
{
    const struct owt_cfg_node *l = owt_cfg_child(map, dir == OWT_BUSMAP_TX ? "tx" : "rx");
    struct owt_busmap_message *msgs = dir == OWT_BUSMAP_TX ? bm->tx : bm->rx;
    size_t *n = dir == OWT_BUSMAP_TX ? &bm->ntx : &bm->nrx;
    if (dir == OWT_BUSMAP_TX) {
        if (!l || owt_cfg_kind(l) != OWT_CFG_SEQ)
            return owt_cfg_error(l ? l : map, d, "tx: expected a list of messages");
        if (o->strict && owt_cfg_len(l) > OWT_BUSMAP_MAX_MSG)
            return owt_cfg_error(l, d, "more than %d TX messages", OWT_BUSMAP_MAX_MSG);
    } else if (!l) {
        return 0;
    } else if (owt_cfg_kind(l) != OWT_CFG_SEQ ||
               (o->strict && owt_cfg_len(l) > OWT_BUSMAP_MAX_MSG - 2)) {
        return owt_cfg_error(l, d, "rx: expected a list of at most %d messages",
                             OWT_BUSMAP_MAX_MSG - 2);
    }
    for (size_t i = 0; i < owt_cfg_len(l); i++) {
        if (*n >= OWT_BUSMAP_MAX_MSG)
            return owt_cfg_error(owt_cfg_item(l, i), d, "too many messages");
        int rc = bind_message(&msgs[*n], dbc, owt_cfg_item(l, i), dir, o, d);
        if (rc < 0)
            return rc;
        if (!o->strict && o->drop_empty && msgs[*n].nsig == 0)
            continue;
        (*n)++;
    }
    return 0;
}

/* The sync, heartbeat and boot messages, each optional. */
static int bind_roles(const struct owt_dbc *dbc, const struct owt_cfg_node *map,
                      struct owt_busmap *bm, struct owt_diag *d)
{
    struct busmap_roles r = {NULL, NULL, NULL};
    int rc = owt_cfg_read_fields(map, OWT_CFG_TABLE(role_fields), &r, d);
    const char *names[] = {r.sync, r.heartbeat, r.boot};
    const struct owt_dbc_message **outs[] = {&bm->sync, &bm->heartbeat, &bm->boot};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        *outs[i] = NULL;
        if (rc < 0 || !names[i])
            continue;
        *outs[i] = owt_dbc_find_message(dbc, names[i]);
        if (!*outs[i])
            rc = owt_cfg_error(owt_cfg_child(map, role_fields[i].key), d,
                               "message '%s' is not in the DBC", names[i]);
    }
    return rc;
}

int owt_busmap_bind(const struct owt_dbc *dbc, const struct owt_cfg_node *map,
                    const struct owt_busmap_opts *o, struct owt_busmap **out, struct owt_diag *d)
{
    static const struct owt_busmap_opts strict = {.strict = 1};
    *out = NULL;
    if (!o)
        o = &strict;
    if (!dbc || !map)
        return owt_diag_set(d, OWT_E_CONFIG, "busmap", 0, "missing DBC or mapping");
    struct owt_busmap *bm = calloc(1, sizeof *bm);
    if (!bm)
        return owt_diag_set(d, OWT_E_NOMEM, "busmap", 0, "out of memory");
    int rc = bind_list(bm, dbc, map, OWT_BUSMAP_TX, o, d);
    if (rc == 0)
        rc = bind_list(bm, dbc, map, OWT_BUSMAP_RX, o, d);
    if (rc == 0)
        rc = bind_roles(dbc, map, bm, d);
    if (rc < 0) {
        free(bm);
        return rc;
    }
    *out = bm;
    return 0;
}

void owt_busmap_free(struct owt_busmap **bm)
{
    if (bm && *bm) {
        free(*bm);
        *bm = NULL;
    }
}

/* ---- per step ---- */

const struct owt_busmap_message *owt_busmap_find_tx(const struct owt_busmap *bm, uint32_t id)
{
    if (id & (FRAME_ERR | FRAME_RTR))
        return NULL;
    for (size_t i = 0; i < bm->ntx; i++)
        if (bm->tx[i].m->id == id)
            return &bm->tx[i];
    return NULL;
}

int owt_busmap_get(const struct owt_busmap_message *m, const struct owt_busmap_signal *s,
                   const uint8_t *data, size_t len, double *si)
{
    double phys;
    int rc = owt_dbc_decode(m->m, s->sig, data, len, &phys);
    if (rc < 0)
        return rc;
    if (!isfinite(phys))
        return OWT_E_RANGE;
    *si = phys / s->k;
    return 0;
}

int owt_busmap_put(const struct owt_busmap_signal *s, uint8_t *data, size_t len, double si,
                   int *clamped)
{
    return owt_dbc_encode(s->sig, data, len, si * s->k, clamped);
}

void owt_busmap_frame_init(const struct owt_dbc_message *m, struct frame *f)
{
    memset(f, 0, sizeof *f);
    f->id = m->id;
    f->len = m->size_B;
    if (m->is_fd) {
        f->flags = FRAME_FD | (m->brs ? FRAME_BRS : 0);
        f->len = frame_fd_len(f->len);
    }
}

/* ---- a controller's sending side ---- */

void owt_busmap_tx_init(struct owt_busmap_tx *t, const struct owt_busmap_message *bm)
{
    memset(t, 0, sizeof *t);
    t->m = bm->m;
    t->has_e2e = bm->has_e2e;
    t->e2e = bm->e2e;
}

void owt_busmap_tx_init_dbc(struct owt_busmap_tx *t, const struct owt_dbc_message *m)
{
    memset(t, 0, sizeof *t);
    t->m = m;
    if (owt_e2e_layout(m, &t->e2e) == 0)
        t->has_e2e = 1;
}

void owt_busmap_tx_start(const struct owt_busmap_tx *t, struct frame *f)
{
    owt_busmap_frame_init(t->m, f);
}

void owt_busmap_tx_finish(struct owt_busmap_tx *t, struct frame *f)
{
    if (t->has_e2e) {
        owt_e2e_protect(&t->e2e, f->data, t->alive);
        t->alive = (uint8_t)((t->alive + 1) & 15);
    }
}

const struct owt_dbc_signal *owt_busmap_tx_payload(const struct owt_busmap_tx *t)
{
    for (size_t i = 0; i < t->m->n_signals; i++) {
        const struct owt_dbc_signal *s = &t->m->signals[i];
        if (!(t->has_e2e && (s == t->e2e.counter || s == t->e2e.crc)))
            return s;
    }
    return NULL;
}

void owt_busmap_sync_init(struct owt_busmap_sync *s, const struct owt_dbc_message *m)
{
    memset(s, 0, sizeof *s);
    owt_busmap_tx_init_dbc(&s->tx, m);
    s->seq = owt_busmap_tx_payload(&s->tx);
}

void owt_busmap_sync_frame(struct owt_busmap_sync *s, unsigned long long step, int resend,
                           struct frame *f)
{
    if (resend && s->have_last) {
        *f = s->last;
        return;
    }
    owt_busmap_tx_start(&s->tx, f);
    if (s->seq) {
        uint64_t mask = s->seq->length_bit >= 64 ? ~0ull : (1ull << s->seq->length_bit) - 1;
        owt_dbc_put_raw(s->seq, f->data, f->len, (uint64_t)step & mask);
    }
    owt_busmap_tx_finish(&s->tx, f);
    s->last = *f;
    s->have_last = 1;
}
