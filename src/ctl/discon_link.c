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
#include "owt/ctl.h"
#include "owt/dbc.h"
#include "owt/discon.h"
#include "owt/e2e.h"
#include "owt/frame.h"
#include "owt/quantities.h"
#include "owt/units.h"
#include "owt/wire.h"
#include "link_rx.h"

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

struct owt_discon_link {
    struct link k; /* the messages, SYNC, heartbeat, the receive path (link_rx.h) */
    double vals[DL_MAX_OUT];
    int have[DL_MAX_OUT];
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

int owt_discon_link_create(const struct owt_dbc *dbc, const struct owt_cfg_node *busmap,
                           double dt_s, struct owt_discon_link **out, struct owt_diag *d)
{
    *out = NULL;
    if (owt_sim_outputs_count >= DL_SLOT_FIRST_STATUS)
        return owt_diag_set(d, OWT_E_RANGE, "discon_link", 0, "too many plant outputs");
    void *obj; /* the link, zeroed */
    struct owt_busmap *bm;
    int rc = link_map(dbc, busmap, take_quantity, sizeof(struct owt_discon_link), &obj, &bm, d);
    if (rc < 0)
        return rc;
    struct owt_discon_link *l = obj;
    link_bind(&l->k, bm, dt_s, l->vals, l->have);
    l->version_want = link_rx_choice(&l->k.rx, DL_SLOT_VERSION);
    owt_busmap_free(&bm);
    *out = l;
    return 0;
}

size_t owt_discon_link_n_required(const struct owt_discon_link *l)
{
    return l->k.rx.n_required;
}

void owt_discon_link_begin_step(struct owt_discon_link *l)
{
    link_rx_begin_step(&l->k.rx);
}

void owt_discon_link_free(struct owt_discon_link **l)
{
    if (l && *l) {
        free(*l);
        *l = NULL;
    }
}

int owt_discon_link_rx(struct owt_discon_link *l, const struct frame *f)
{
    return link_rx_frame(&l->k.rx, f) > 0;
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
    for (size_t i = 0; i < l->k.rx.nin; i++)
        for (size_t k = 0; k < l->k.in[i].nsig; k++)
            if (l->k.in[i].sig[k].slot < (int)owt_sim_outputs_count &&
                owt_quantity_find(owt_sim_outputs, owt_sim_outputs_count, quantity) ==
                    &owt_sim_outputs[l->k.in[i].sig[k].slot])
                return 1;
    return 0;
}

int owt_discon_link_can_command(const struct owt_discon_link *l, const char *command)
{
    int c = is_cmd_name(command);
    for (size_t i = 0; c >= 0 && i < l->k.ncmd; i++)
        for (size_t k = 0; k < l->k.cmd[i].nsig; k++)
            if (l->k.cmd[i].sig[k].slot == c)
                return 1;
    return 0;
}

int owt_discon_link_sync_frame(struct owt_discon_link *l, unsigned long long step, int resend,
                               struct frame *f)
{
    return link_sync_frame(&l->k, step, resend, f);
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
    return link_command_frames(&l->k, v, fr, max);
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
    return link_heartbeat_frame(&l->k, state, f);
}

const struct owt_ctl_link_stats *owt_discon_link_stats(const struct owt_discon_link *l)
{
    return &l->k.st;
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
