/* discon_link.c: the DISCON host's side of the CAN matrix (owt/discon.h, "the bus side"):
 * every plant output of owt/quantities.h that the mapping's tx messages carry is decoded by
 * name (so signals added to the matrix reach the controller without code here), the
 * demands are encoded into the mapping's rx messages, with E2E protection and checks and
 * the lock-step "answer complete" bookkeeping. Tables are built once; the per-frame
 * functions allocate nothing. The mapping is bound by the one binder of owt/busmap.h (as
 * the emulator's and the reference controller's). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "owt/busmap.h"
#include "owt/cfg.h"
#include "owt/dbc.h"
#include "owt/discon.h"
#include "owt/e2e.h"
#include "owt/frame.h"
#include "owt/quantities.h"
#include "owt/units.h"
#include "owt/wire.h"

#define DL_MAX_MSG OWT_BUSMAP_MAX_MSG
#define DL_MAX_SIG OWT_BUSMAP_MAX_SIG
#define DL_MAX_OUT 96
/* status quantities the host reads, at indices no plant output has */
#define DL_SLOT_FLAGS (DL_MAX_OUT - 1)     /* status.flags_bits */
#define DL_SLOT_EMU_STATE (DL_MAX_OUT - 2) /* status.emu_state_code (EmuHeartbeat) */
#define DL_SLOT_VERSION (DL_MAX_OUT - 3)   /* status.matrix_version_code */
#define DL_SLOT_FIRST_STATUS DL_SLOT_VERSION

/* Commands the host writes: the struct owt_sim_cmd ones it has, then the runtime's own */
enum {
    CMD_PITCH0,
    CMD_PITCH1,
    CMD_PITCH2,
    CMD_PITCH_ALL,
    CMD_PITCH_MODE,
    CMD_TORQUE,
    CMD_TORQUE_EN,
    CMD_YAW_RATE,
    CMD_N
};
static const char *const cmd_names[CMD_N] = {
    "pitch_cmd_rad[0]", "pitch_cmd_rad[1]", "pitch_cmd_rad[2]",        "pitch_cmd_collective_rad",
    "pitch_mode_index", "gen_torque_Nm",    "gen_torque_enable_index", "yaw_rate_cmd_radps",
};

struct dl_sig {
    const struct owt_dbc_signal *sig;
    int slot; /* index into owt_sim_outputs (rx) or CMD_* (tx) */
    double k; /* DBC unit per SI unit */
};

struct dl_msg {
    struct owt_busmap_tx msg; /* the message, its E2E layout (and, sent, its alive counter) */
    size_t nsig;
    struct dl_sig sig[DL_MAX_SIG];
    struct owt_e2e_rx rx;
    int required, seen;
    uint8_t last_len;
    uint8_t last_data[FRAME_MAX_LEN];
};

struct owt_discon_link {
    size_t nin, ncmd, n_required, n_seen;
    struct dl_msg in[DL_MAX_MSG];
    struct dl_msg cmd[DL_MAX_MSG];
    int has_sync, has_hb;
    struct owt_busmap_sync sync;
    struct owt_busmap_tx hb;
    const struct owt_dbc_signal *hb_state;
    double vals[DL_MAX_OUT];
    int have[DL_MAX_OUT];
    struct owt_discon_link_stats st;
    int version_want; /* the VAL_ entry of status.matrix_version_code's signal (0: none) */
};

static int is_cmd_name(const char *q)
{
    for (int k = 0; k < CMD_N; k++)
        if (!strcmp(q, cmd_names[k]))
            return k;
    /* the per-blade demands by their list names too (pitch1_cmd_rad, ...) */
    const struct owt_quantity *c = owt_quantity_find(owt_sim_commands, owt_sim_commands_count, q);
    if (c && !strcmp(c->field, "pitch_cmd_rad"))
        return CMD_PITCH0 + c->index;
    if (c && !strcmp(c->field, "gen_torque_Nm"))
        return CMD_TORQUE;
    if (c && !strcmp(c->field, "yaw_rate_cmd_radps"))
        return CMD_YAW_RATE;
    return -1;
}

/* The binder's slot of a quantity: a plant output by its row (or the emulator's flags), a
 * command by CMD_*; -1 for what the host does not use (other status quantities, damper
 * commands). */
static int take_quantity(void *ctx, enum owt_busmap_dir dir, const struct owt_busmap_quantity *q,
                         const char *name)
{
    (void)ctx;
    if (dir == OWT_BUSMAP_TX) {
        if (q->kind == OWT_BUSMAP_STATUS && q->index == OWT_BUSMAP_ST_FLAGS)
            return DL_SLOT_FLAGS; /* the emulator's state (watchdog) */
        if (q->kind == OWT_BUSMAP_STATUS && q->index == OWT_BUSMAP_ST_EMU_STATE)
            return DL_SLOT_EMU_STATE; /* boot-up/heartbeat: Ready ... Stopped */
        if (q->kind == OWT_BUSMAP_STATUS && q->index == OWT_BUSMAP_ST_MATRIX_VERSION)
            return DL_SLOT_VERSION;
        return q->kind == OWT_BUSMAP_OUTPUT && q->index < DL_SLOT_FIRST_STATUS ? q->index : -1;
    }
    return is_cmd_name(name);
}

static void msg_from_bound(struct dl_msg *lm, const struct owt_busmap_message *bm)
{
    memset(lm, 0, sizeof *lm);
    owt_busmap_tx_init(&lm->msg, bm);
    owt_e2e_rx_init(&lm->rx, 3);
    for (size_t i = 0; i < bm->nsig && lm->nsig < DL_MAX_SIG; i++)
        lm->sig[lm->nsig++] = (struct dl_sig){bm->sig[i].sig, bm->sig[i].slot, bm->sig[i].k};
}

int owt_discon_link_create(const struct owt_dbc *dbc, const struct owt_cfg_node *busmap,
                           double dt_s, struct owt_discon_link **out, struct owt_diag *d)
{
    *out = NULL;
    if (owt_sim_outputs_count >= DL_SLOT_FIRST_STATUS)
        return owt_diag_set(d, OWT_E_RANGE, "discon_link", 0, "too many plant outputs");
    const struct owt_busmap_opts opts = {.take = take_quantity, .drop_empty = 1};
    struct owt_busmap *bm;
    int rc = owt_busmap_bind(dbc, busmap, &opts, &bm, d);
    if (rc < 0)
        return rc;
    struct owt_discon_link *l = calloc(1, sizeof *l);
    if (!l) {
        owt_busmap_free(&bm);
        return OWT_E_NOMEM;
    }
    for (size_t i = 0; i < bm->ntx && l->nin < DL_MAX_MSG; i++) {
        struct dl_msg *m = &l->in[l->nin++];
        msg_from_bound(m, &bm->tx[i]);
        m->required = bm->tx[i].period_ms > 0 && bm->tx[i].period_ms <= dt_s * 1e3 * (1 + 1e-9);
        l->n_required += (size_t)m->required;
    }
    for (size_t i = 0; i < bm->nrx && l->ncmd < DL_MAX_MSG; i++)
        msg_from_bound(&l->cmd[l->ncmd++], &bm->rx[i]);
    for (size_t i = 0; i < l->nin; i++)
        for (size_t k = 0; k < l->in[i].nsig; k++)
            if (l->in[i].sig[k].slot == DL_SLOT_VERSION && l->in[i].sig[k].sig->n_choices)
                l->version_want = (int)l->in[i].sig[k].sig->choices[0].value;
    if (bm->sync) {
        l->has_sync = 1;
        owt_busmap_sync_init(&l->sync, bm->sync);
    }
    if (bm->heartbeat) {
        l->has_hb = 1;
        owt_busmap_tx_init_dbc(&l->hb, bm->heartbeat);
        l->hb_state = owt_busmap_tx_payload(&l->hb);
    }
    owt_busmap_free(&bm);
    *out = l;
    return 0;
}

void owt_discon_link_free(struct owt_discon_link **l)
{
    if (l && *l) {
        free(*l);
        *l = NULL;
    }
}

void owt_discon_link_begin_step(struct owt_discon_link *l)
{
    for (size_t i = 0; i < l->nin; i++)
        l->in[i].seen = 0;
    l->n_seen = 0;
}

size_t owt_discon_link_n_required(const struct owt_discon_link *l)
{
    return l->n_required;
}

int owt_discon_link_rx(struct owt_discon_link *l, const struct frame *f)
{
    l->st.rx_frames++;
    struct dl_msg *m = NULL;
    if (!(f->id & (FRAME_ERR | FRAME_RTR)))
        for (size_t i = 0; i < l->nin; i++)
            if (l->in[i].msg.m->id == f->id)
                m = &l->in[i];
    if (!m) {
        l->st.rx_unknown++;
        return 0;
    }
    if (f->len < m->msg.m->size_B) {
        l->st.rx_bad_len++;
        return 0;
    }
    if (m->msg.has_e2e) {
        uint8_t ctr;
        if (owt_e2e_verify(&m->msg.e2e, f->data, f->len, &ctr)) {
            l->st.rx_bad_crc++;
            return 0;
        }
        enum owt_e2e_status s = owt_e2e_rx_check(&m->rx, ctr, NULL);
        if (s == OWT_E2E_REPEATED && m->last_len == f->len &&
            !memcmp(m->last_data, f->data, f->len)) {
            l->st.rx_duplicates++;
            return 0;
        }
        if (s != OWT_E2E_OK && s != OWT_E2E_INITIAL)
            l->st.rx_counter_errors++;
        m->last_len = f->len;
        memcpy(m->last_data, f->data, f->len);
    }
    for (size_t i = 0; i < m->nsig; i++) {
        double phys;
        if (owt_dbc_decode(m->msg.m, m->sig[i].sig, f->data, f->len, &phys) == 0 &&
            isfinite(phys)) {
            l->vals[m->sig[i].slot] = phys / m->sig[i].k;
            l->have[m->sig[i].slot] = 1;
        }
    }
    l->st.rx_used++;
    if (m->required && !m->seen) {
        m->seen = 1;
        l->n_seen++;
    }
    return l->n_required > 0 && l->n_seen == l->n_required;
}

int owt_discon_link_value(const struct owt_discon_link *l, const char *quantity, double *v)
{
    const struct owt_quantity *q =
        owt_quantity_find(owt_sim_outputs, owt_sim_outputs_count, quantity);
    size_t i = q ? (size_t)(q - owt_sim_outputs) : DL_MAX_OUT;
    if (i >= DL_MAX_OUT || !l->have[i])
        return OWT_E_NOTFOUND;
    *v = l->vals[i];
    return 0;
}

int owt_discon_link_has(const struct owt_discon_link *l, const char *quantity)
{
    for (size_t i = 0; i < l->nin; i++)
        for (size_t k = 0; k < l->in[i].nsig; k++)
            if (l->in[i].sig[k].slot < (int)owt_sim_outputs_count &&
                owt_quantity_find(owt_sim_outputs, owt_sim_outputs_count, quantity) ==
                    &owt_sim_outputs[l->in[i].sig[k].slot])
                return 1;
    return 0;
}

int owt_discon_link_can_command(const struct owt_discon_link *l, const char *command)
{
    int c = is_cmd_name(command);
    for (size_t i = 0; c >= 0 && i < l->ncmd; i++)
        for (size_t k = 0; k < l->cmd[i].nsig; k++)
            if (l->cmd[i].sig[k].slot == c)
                return 1;
    return 0;
}

int owt_discon_link_sync_frame(struct owt_discon_link *l, unsigned long long step, int resend,
                               struct frame *f)
{
    if (!l->has_sync)
        return OWT_E_NOTFOUND;
    owt_busmap_sync_frame(&l->sync, step, resend, f);
    return 0;
}

size_t owt_discon_link_command_frames(struct owt_discon_link *l, const struct owt_discon_out *o,
                                      int individual, struct frame *fr, size_t max)
{
    double v[CMD_N];
    for (int j = 0; j < 3; j++)
        v[CMD_PITCH0 + j] = o->pitch_cmd_rad[j];
    v[CMD_PITCH_ALL] = o->pitch_cmd_rad[0];
    v[CMD_PITCH_MODE] = individual ? OWT_WIRE_PITCH_INDIVIDUAL : OWT_WIRE_PITCH_COLLECTIVE;
    v[CMD_TORQUE] = o->gen_torque_Nm;
    v[CMD_TORQUE_EN] = 1;
    v[CMD_YAW_RATE] = o->yaw_rate_radps;
    size_t n = 0;
    for (size_t i = 0; i < l->ncmd && n < max; i++) {
        struct dl_msg *m = &l->cmd[i];
        struct frame *f = &fr[n++];
        owt_busmap_tx_start(&m->msg, f);
        for (size_t k = 0; k < m->nsig; k++) {
            const struct dl_sig *s = &m->sig[k];
            owt_dbc_encode(s->sig, f->data, f->len, v[s->slot] * s->k, NULL);
        }
        owt_busmap_tx_finish(&m->msg, f);
    }
    return n;
}

int owt_discon_link_emu(const struct owt_discon_link *l, int *state, int *version, int *want)
{
    *state = (int)l->vals[DL_SLOT_EMU_STATE];
    *version = (int)l->vals[DL_SLOT_VERSION];
    *want = l->version_want;
    return l->have[DL_SLOT_EMU_STATE] || l->have[DL_SLOT_VERSION];
}

int owt_discon_link_heartbeat_frame(struct owt_discon_link *l, unsigned state, struct frame *f)
{
    if (!l->has_hb)
        return OWT_E_NOTFOUND;
    owt_busmap_tx_start(&l->hb, f);
    if (l->hb_state)
        owt_dbc_put_raw(l->hb_state, f->data, f->len, state);
    owt_busmap_tx_finish(&l->hb, f);
    return 0;
}

const struct owt_discon_link_stats *owt_discon_link_stats(const struct owt_discon_link *l)
{
    return &l->st;
}

static double val_or(const struct owt_discon_link *l, const char *q, double dflt)
{
    double v;
    return owt_discon_link_value(l, q, &v) == 0 ? v : dflt;
}

void owt_discon_link_input(const struct owt_discon_link *l, double t_s, struct owt_discon_in *in)
{
    static const char *const moop[3] = {"blade_root_moop_Nm[0]", "blade_root_moop_Nm[1]",
                                        "blade_root_moop_Nm[2]"};
    static const char *const mip[3] = {"blade_root_mip_Nm[0]", "blade_root_mip_Nm[1]",
                                       "blade_root_mip_Nm[2]"};
    static const char *const pitch[3] = {"pitch_rad[0]", "pitch_rad[1]", "pitch_rad[2]"};
    memset(in, 0, sizeof *in);
    in->t_s = t_s;
    const double p0 = val_or(l, pitch[0], 0);
    for (int j = 0; j < 3; j++) {
        in->pitch_rad[j] = val_or(l, pitch[j], p0);
        in->root_moop_Nm[j] = val_or(l, moop[j], 0);
        in->root_mip_Nm[j] = val_or(l, mip[j], 0);
    }
    in->rotor_speed_radps = val_or(l, "rotor_speed_radps", 0);
    /* direct drive: the generator turns with the rotor */
    in->gen_speed_radps = val_or(l, "gen_speed_radps", in->rotor_speed_radps);
    in->gen_torque_Nm = val_or(l, "gen_torque_Nm", 0);
    in->power_mech_W = val_or(l, "gen_power_mech_W", in->gen_torque_Nm * in->gen_speed_radps);
    in->power_elec_W = val_or(l, "gen_power_elec_W", in->power_mech_W);
    in->hub_wind_mps = val_or(l, "nacelle_wind_mps", val_or(l, "hub_wind_mps", 0));
    in->yaw_error_rad = val_or(l, "nacelle_wind_dir_rad", 0);
    in->accel_fa_mps2 = val_or(l, "nacelle_accel_fa_mps2", 0);
    in->accel_ss_mps2 = val_or(l, "nacelle_accel_ss_mps2", 0);
    in->azimuth_rad = val_or(l, "rotor_azimuth_rad", 0);
    in->nacelle_yaw_rad = 0;
}

int owt_discon_link_emu_flags(const struct owt_discon_link *l, unsigned *flags)
{
    if (!l->have[DL_SLOT_FLAGS])
        return OWT_E_NOTFOUND;
    *flags = (unsigned)l->vals[DL_SLOT_FLAGS];
    return 0;
}
