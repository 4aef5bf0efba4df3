/* ctl_link.c: the controller's side of the CAN matrix (owt/ctl.h, "the bus side"): the
 * mapping document bound to the DBC by the one binder (owt/busmap.h), keeping the signals
 * the controller reads and writes with their unit factors, E2E protection and checks, and the per-step
 * "answer complete" bookkeeping of lock-step. Tables are built once; the per-frame functions
 * allocate nothing. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "owt/busmap.h"
#include "owt/cfg.h"
#include "owt/ctl.h"
#include "owt/dbc.h"
#include "owt/units.h"
#include "owt/wire.h"
#include "owt/e2e.h"
#include "owt/frame.h"
#include "link_rx.h"

#define LK_MAX_SIG OWT_BUSMAP_MAX_SIG

/* What a received signal feeds (index into struct owt_ctl_in, as doubles) */
enum {
    IN_ACC_FA,
    IN_ACC_SS,
    IN_STROKE_FA,
    IN_STROKE_SS,
    IN_DVEL_FA,
    IN_DVEL_SS,
    IN_WIND,
    IN_SPEED,
    IN_PITCH0,
    IN_PITCH1,
    IN_PITCH2,
    IN_EMU_STATE,      /* the emulator's boot-up/heartbeat: its state */
    IN_MATRIX_VERSION, /* and the matrix version it was built with */
    IN_N
};
static const char *const in_names[IN_N] = {
    "nacelle_accel_fa_mps2",
    "nacelle_accel_ss_mps2",
    "damper_stroke_m[0]",
    "damper_stroke_m[1]",
    "damper_vel_mps[0]",
    "damper_vel_mps[1]",
    "hub_wind_mps",
    "rotor_speed_radps",
    "pitch_rad[0]",
    "pitch_rad[1]",
    "pitch_rad[2]",
    "status.emu_state_code",
    "status.matrix_version_code",
};
enum {
    CMD_PITCH_ALL,
    CMD_PITCH0,
    CMD_PITCH1,
    CMD_PITCH2,
    CMD_DAMP_FA,
    CMD_DAMP_SS,
    CMD_DAMP_MODE,
    CMD_DAMP_C,
    CMD_PITCH_MODE,
    CMD_N
};
static const char *const cmd_names[CMD_N] = {
    "pitch_cmd_collective_rad", "pitch_cmd_rad[0]",  "pitch_cmd_rad[1]",
    "pitch_cmd_rad[2]",         "damper_force_N[0]", "damper_force_N[1]",
    "damper_mode_index",        "damper_damp_Nspm",  "pitch_mode_index",
};

struct owt_ctl_link {
    struct link k; /* the messages, SYNC, heartbeat, the receive path (link_rx.h) */
    double vals[IN_N];
    int have[IN_N];
    struct owt_ctl_in input;
    /* the matrix version this controller expects: the VAL_ entry of the signal mapped to
     * status.matrix_version_code in its own DBC (0 when none) */
    int version_want;
};

/* The binder's slot of a quantity: the controller's input (IN_*) or command (CMD_*). */
static int take_quantity(void *ctx, enum owt_busmap_dir dir, const struct owt_busmap_quantity *q,
                         const char *name)
{
    (void)ctx;
    (void)q;
    const char *const *names = dir == OWT_BUSMAP_TX ? in_names : cmd_names;
    int nn = dir == OWT_BUSMAP_TX ? IN_N : CMD_N;
    for (int k = 0; k < nn; k++)
        if (!strcmp(name, names[k]))
            return k;
    return -1; /* a quantity the controller does not use */
}

void link_msg_from_bound(struct link_msg *lm, const struct owt_busmap_message *bm)
{
    memset(lm, 0, sizeof *lm);
    owt_busmap_tx_init(&lm->msg, bm);
    owt_e2e_rx_init(&lm->rx, 3);
    for (size_t i = 0; i < bm->nsig && lm->nsig < OWT_BUSMAP_MAX_SIG; i++)
        lm->sig[lm->nsig++] = (struct link_sig){bm->sig[i].sig, bm->sig[i].slot, bm->sig[i].k, 0};
}

int link_map(const struct owt_dbc *dbc, const struct owt_cfg_node *busmap,
             int (*take)(void *, enum owt_busmap_dir, const struct owt_busmap_quantity *,
                         const char *),
             size_t size, void **obj, struct owt_busmap **bm, struct owt_diag *d)
{
    const struct owt_busmap_opts opts = {.take = take, .drop_empty = 1};
    int rc = owt_busmap_bind(dbc, busmap, &opts, bm, d);
    if (rc < 0)
        return rc;
    *obj = calloc(1, size);
    if (!*obj) {
        owt_busmap_free(bm);
        return OWT_E_NOMEM;
    }
    return 0;
}

void link_bind(struct link *k, const struct owt_busmap *bm, double dt_s, double *vals, int *have)
{
    k->rx = (struct link_rx){.in = k->in, .vals = vals, .have = have, .st = &k->st};
    for (size_t i = 0; i < bm->ntx && k->rx.nin < OWT_BUSMAP_MAX_MSG; i++) {
        struct link_msg *m = &k->in[k->rx.nin++];
        link_msg_from_bound(m, &bm->tx[i]);
        m->required = bm->tx[i].period_ms > 0 && bm->tx[i].period_ms <= dt_s * 1e3 * (1 + 1e-9);
        k->rx.n_required += (size_t)m->required;
    }
    for (size_t i = 0; i < bm->nrx && k->ncmd < OWT_BUSMAP_MAX_MSG; i++)
        link_msg_from_bound(&k->cmd[k->ncmd++], &bm->rx[i]);
    if (bm->sync) {
        k->has_sync = 1;
        owt_busmap_sync_init(&k->sync, bm->sync);
    }
    if (bm->heartbeat) {
        k->has_hb = 1;
        owt_busmap_tx_init_dbc(&k->hb, bm->heartbeat);
        k->hb_state = owt_busmap_tx_payload(&k->hb);
    }
}

int link_sync_frame(struct link *k, unsigned long long step, int resend, struct frame *f)
{
    if (!k->has_sync)
        return OWT_E_NOTFOUND;
    owt_busmap_sync_frame(&k->sync, step, resend, f);
    return 0;
}

void link_rx_begin_step(struct link_rx *r)
{
    for (size_t i = 0; i < r->nin; i++)
        r->in[i].seen = 0;
    r->n_seen = 0;
}

int link_rx_choice(const struct link_rx *r, int slot)
{
    for (size_t i = 0; i < r->nin; i++)
        for (size_t k = 0; k < r->in[i].nsig; k++)
            if (r->in[i].sig[k].slot == slot && r->in[i].sig[k].sig->n_choices)
                return (int)r->in[i].sig[k].sig->choices[0].value;
    return 0;
}

int link_rx_frame(struct link_rx *r, const struct frame *f)
{
    r->st->rx_frames++;
    struct link_msg *m = NULL;
    if (!(f->id & (FRAME_ERR | FRAME_RTR)))
        for (size_t i = 0; i < r->nin; i++)
            if (r->in[i].msg.m->id == f->id)
                m = &r->in[i];
    if (!m) {
        r->st->rx_unknown++;
        return -1;
    }
    if (f->len < m->msg.m->size_B) {
        r->st->rx_bad_len++;
        return -1;
    }
    if (m->msg.has_e2e) {
        uint8_t ctr;
        if (owt_e2e_verify(&m->msg.e2e, f->data, f->len, &ctr)) {
            r->st->rx_bad_crc++;
            return -1;
        }
        enum owt_e2e_status s = owt_e2e_rx_check(&m->rx, ctr, NULL);
        if (s == OWT_E2E_REPEATED && m->last_len == f->len &&
            !memcmp(m->last_data, f->data, f->len)) {
            r->st->rx_duplicates++;
            return -1;
        }
        if (s != OWT_E2E_OK && s != OWT_E2E_INITIAL)
            r->st->rx_counter_errors++; /* counted; the values are still the newest we have */
        m->last_len = f->len;
        memcpy(m->last_data, f->data, f->len);
    }
    for (size_t i = 0; i < m->nsig; i++) {
        double phys;
        if (owt_dbc_decode(m->msg.m, m->sig[i].sig, f->data, f->len, &phys) == 0 &&
            isfinite(phys)) {
            r->vals[m->sig[i].slot] = phys / m->sig[i].k;
            r->have[m->sig[i].slot] = 1;
        }
    }
    r->st->rx_used++;
    if (m->required && !m->seen) {
        m->seen = 1;
        r->n_seen++;
    }
    return r->n_required > 0 && r->n_seen == r->n_required;
}

size_t link_command_frames(struct link *k, const double *v, struct frame *fr, size_t max)
{
    size_t n = 0;
    for (size_t i = 0; i < k->ncmd && n < max; i++) {
        struct link_msg *m = &k->cmd[i];
        struct frame *f = &fr[n++];
        owt_busmap_tx_start(&m->msg, f);
        for (size_t j = 0; j < m->nsig; j++) {
            const struct link_sig *s = &m->sig[j];
            double phys = s->slot < 0 ? s->value : v[s->slot] * s->k;
            owt_dbc_encode(s->sig, f->data, f->len, phys, NULL);
        }
        owt_busmap_tx_finish(&m->msg, f);
    }
    return n;
}

int link_heartbeat_frame(struct link *k, unsigned state, struct frame *f)
{
    if (!k->has_hb)
        return OWT_E_NOTFOUND;
    owt_busmap_tx_start(&k->hb, f);
    if (k->hb_state)
        owt_dbc_put_raw(k->hb_state, f->data, f->len, state);
    owt_busmap_tx_finish(&k->hb, f);
    return 0;
}

static int add_constants(struct link_msg *lm, const struct owt_cfg_node *constants,
                         struct owt_diag *d)
{
    for (size_t i = 0; constants && i < owt_cfg_len(constants); i++) {
        const char *sname = owt_cfg_key_at(constants, i);
        const struct owt_dbc_signal *s = sname ? owt_dbc_find_signal(lm->msg.m, sname) : NULL;
        if (!s || lm->nsig >= LK_MAX_SIG)
            continue;
        const char *v = owt_cfg_scalar(owt_cfg_item(constants, i));
        char *end;
        double x = v ? strtod(v, &end) : NAN;
        if (!v || *end || !isfinite(x))
            return owt_cfg_error(owt_cfg_item(constants, i), d, "constant '%s': want a number",
                                 sname);
        owt_cfg_mark_used(owt_cfg_item(constants, i));
        lm->sig[lm->nsig++] = (struct link_sig){s, -1, 1, x};
    }
    return 0;
}

int owt_ctl_link_create(const struct owt_dbc *dbc, const struct owt_cfg_node *busmap,
                        const struct owt_cfg_node *constants, double dt_s,
                        struct owt_ctl_link **out, struct owt_diag *d)
{
    *out = NULL;
    struct owt_busmap *bm;
    void *obj;
    int rc = link_map(dbc, busmap, take_quantity, sizeof(struct owt_ctl_link), &obj, &bm, d);
    if (rc < 0)
        return rc;
    struct owt_ctl_link *l = obj;
    link_bind(&l->k, bm, dt_s, l->vals, l->have);
    for (size_t i = 0; rc == 0 && i < l->k.ncmd; i++)
        rc = add_constants(&l->k.cmd[i], constants, d);
    l->version_want = link_rx_choice(&l->k.rx, IN_MATRIX_VERSION);
    owt_busmap_free(&bm);
    if (rc) {
        free(l);
        return rc;
    }
    *out = l;
    return 0;
}

void owt_ctl_link_free(struct owt_ctl_link **l)
{
    if (l && *l) {
        free(*l);
        *l = NULL;
    }
}

void owt_ctl_link_begin_step(struct owt_ctl_link *l)
{
    link_rx_begin_step(&l->k.rx);
}

size_t owt_ctl_link_n_required(const struct owt_ctl_link *l)
{
    return l->k.rx.n_required;
}

static void update_input(struct owt_ctl_link *l)
{
    struct owt_ctl_in *in = &l->input;
    in->nacelle_accel_mps2[0] = l->vals[IN_ACC_FA];
    in->nacelle_accel_mps2[1] = l->vals[IN_ACC_SS];
    in->damper_stroke_m[0] = l->vals[IN_STROKE_FA];
    in->damper_stroke_m[1] = l->vals[IN_STROKE_SS];
    in->damper_vel_mps[0] = l->vals[IN_DVEL_FA];
    in->damper_vel_mps[1] = l->vals[IN_DVEL_SS];
    in->hub_wind_mps = l->vals[IN_WIND];
    in->rotor_speed_radps = l->vals[IN_SPEED];
    double sum = 0;
    int n = 0;
    for (int k = IN_PITCH0; k <= IN_PITCH2; k++)
        if (l->have[k]) {
            sum += l->vals[k];
            n++;
        }
    in->pitch_rad = n ? sum / n : NAN;
}

int owt_ctl_link_emu(const struct owt_ctl_link *l, int *state, int *version, int *want)
{
    *state = (int)l->vals[IN_EMU_STATE];
    *version = (int)l->vals[IN_MATRIX_VERSION];
    *want = l->version_want;
    return l->have[IN_EMU_STATE] || l->have[IN_MATRIX_VERSION];
}

int owt_ctl_link_rx(struct owt_ctl_link *l, const struct frame *f)
{
    int rc = link_rx_frame(&l->k.rx, f);
    if (rc >= 0)
        update_input(l);
    return rc > 0;
}

const struct owt_ctl_in *owt_ctl_link_input(const struct owt_ctl_link *l)
{
    return &l->input;
}

int owt_ctl_link_sync_frame(struct owt_ctl_link *l, unsigned long long step, int resend,
                            struct frame *f)
{
    return link_sync_frame(&l->k, step, resend, f);
}

size_t owt_ctl_link_command_frames(struct owt_ctl_link *l, const struct owt_ctl_out *out,
                                   struct frame *fr, size_t max)
{
    double v[CMD_N];
    v[CMD_PITCH_ALL] = v[CMD_PITCH0] = v[CMD_PITCH1] = v[CMD_PITCH2] = out->pitch_cmd_rad;
    v[CMD_DAMP_FA] = out->damper_force_N[0];
    v[CMD_DAMP_SS] = out->damper_force_N[1];
    /* the controller's damper modes on the wire (owt/wire.h) */
    v[CMD_DAMP_MODE] = out->damper_mode == OWT_CTL_DAMPER_ACTIVE    ? OWT_WIRE_DAMPER_FORCE
                       : out->damper_mode == OWT_CTL_DAMPER_PASSIVE ? OWT_WIRE_DAMPER_PASSIVE
                                                                    : OWT_WIRE_DAMPER_OFF;
    v[CMD_DAMP_C] = out->damper_damp_Nspm;
    v[CMD_PITCH_MODE] = OWT_WIRE_PITCH_COLLECTIVE;
    return link_command_frames(&l->k, v, fr, max);
}

int owt_ctl_link_heartbeat_frame(struct owt_ctl_link *l, unsigned state, struct frame *f)
{
    return link_heartbeat_frame(&l->k, state, f);
}

const struct owt_ctl_link_stats *owt_ctl_link_stats(const struct owt_ctl_link *l)
{
    return &l->k.st;
}
