/* discon.h: the host of a Bladed-interface external controller (a "DISCON" shared library:
 * ROSCO, an OEM controller DLL), the one avrSWAP binding shared by `owt-hil sim --discon`
 * (in process) and `owt-discon` (the virtual controller ECU on the bus).
 *
 * The library exports
 *     void DISCON(float *avrSWAP, int *aviFAIL, char *accINFILE, char *avcOUTNAME,
 *                 char *avcMSG);
 * and is called once per controller step. The host fills the records of avrSWAP from a
 * struct owt_discon_in (plant quantities, SI), calls DISCON with status record 1 = 0 on the
 * first call, 1 after and -1 on the last (owt_discon_finish), and reads the demands back
 * into a struct owt_discon_out. The records, their units and the values of what the plant
 * does not supply are listed in docs/controllers.md; the record numbers are 1-based as in
 * the Bladed manual (avrSWAP(1) is swap[0]).
 *
 * Strings (Bladed convention, as ROSCO's own host does): accINFILE and avcOUTNAME are
 * NUL-terminated and records 50 and 51 hold their lengths WITHOUT the NUL (counting it puts
 * the NUL into the library's root name); record 49 is the size of the avcMSG buffer
 * (OWT_DISCON_MSG_LEN, NUL included), which is cleared before each call.
 *
 * aviFAIL after a call: 0 ok; > 0 the call succeeded and avcMSG is a warning (out->fail > 0,
 * the step returns 0); < 0 the controller stops the run: the step returns OWT_E_CONTROLLER
 * and out->msg holds the message (the demands of that call are not used).
 *
 * owt_discon_open/close load and unload (dlopen/dlsym/dlclose: not RT-safe); step and
 * finish allocate nothing, but what the library itself does in a call (ROSCO writes its
 * debug files) is outside the host's control. A library with global state (ROSCO) can be
 * open once per process. */
#ifndef OWT_DISCON_H
#define OWT_DISCON_H

#include <stddef.h>

#include "owt/err.h"

#define OWT_DISCON_MSG_LEN 1024  /* avcMSG buffer, NUL included (record 49) */
#define OWT_DISCON_SWAP_LEN 2048 /* avrSWAP records allocated (record 129 says so) */
#define OWT_DISCON_PATH_LEN 4096 /* accINFILE / avcOUTNAME buffers */

/* Fixed settings of a run (records written on every call). */
struct owt_discon_params {
    double dt_s;                 /* controller period, record 3 (> 0) */
    double pitch_min_rad;        /* records 5 (fine pitch) and 6 */
    double pitch_max_rad;        /* record 7 */
    double pitch_rate_min_radps; /* record 8 (negative) */
    double pitch_rate_max_radps; /* record 9 */
    int individual_pitch;        /* record 28: 1 per-blade demands 42..44 read, 0 the
                                   * collective demand 45 (all blades) */
    double gen_efficiency;       /* electrical / mechanical power (records 14, 15) */
};

/* What the controller measures (SI; angles in rad). */
struct owt_discon_in {
    double t_s;               /* record 2 */
    double pitch_rad[3];      /* records 4, 33, 34 */
    double gen_speed_radps;   /* record 20 (direct drive: the rotor speed) */
    double rotor_speed_radps; /* record 21 */
    double gen_torque_Nm;     /* record 23 (measured, applied) */
    double power_mech_W;      /* record 14 (shaft power) */
    double power_elec_W;      /* record 15 */
    double yaw_error_rad;     /* record 24 (nacelle vane) */
    double hub_wind_mps;      /* record 27 */
    double root_moop_Nm[3];   /* records 30..32, blade-root out-of-plane moments */
    double root_mip_Nm[3];    /* records 69..71, blade-root in-plane moments */
    double nacelle_yaw_rad;   /* record 37 (from north) */
    double accel_fa_mps2;     /* record 53, tower-top fore-aft acceleration */
    double accel_ss_mps2;     /* record 54, tower-top side-side acceleration */
    double azimuth_rad;       /* record 60 */
};

struct owt_discon_out {
    double pitch_cmd_rad[3];      /* records 42..44 (individual) or 45 (collective) */
    double gen_torque_Nm;         /* record 47 */
    double yaw_rate_radps;        /* record 48 */
    int fail;                     /* aviFAIL of the last call */
    char msg[OWT_DISCON_MSG_LEN]; /* avcMSG of the last call, NUL-terminated */
};

struct owt_discon;

/* Defaults: dt 0.01 s, pitch -4 deg .. 90 deg, rate +-2 deg/s, individual pitch, efficiency
 * 1 (the plant has no electrical losses). */
void owt_discon_params_default(struct owt_discon_params *p);

/* Load lib_path (a path without a '/' is taken relative to the working directory, never
 * searched for) and find DISCON. infile: the parameter file passed in accINFILE; outname:
 * the simulation root name in avcOUTNAME (the library derives its own output files from
 * it; NULL: "owt"). Errors (OWT_E_CONFIG for dlopen/dlsym, OWT_E_RANGE for a bad dt or a
 * path too long) name the library in d. */
int owt_discon_open(const char *lib_path, const char *infile, const char *outname,
                    const struct owt_discon_params *p, struct owt_discon **out, struct owt_diag *d);
void owt_discon_close(struct owt_discon **h); /* NULL-safe; clears *h */

/* One controller call: status 0 on the first call, 1 after. 0 (out->fail >= 0) or
 * OWT_E_CONTROLLER (aviFAIL < 0; out->msg says why; no further step is allowed) or
 * OWT_E_RANGE when a demand is not finite. */
int owt_discon_step(struct owt_discon *h, const struct owt_discon_in *in,
                    struct owt_discon_out *out);
/* The last call (status -1), once, when the run ends; demands are not read. Returns as
 * step; 0 when the library was never called. */
int owt_discon_finish(struct owt_discon *h, const struct owt_discon_in *in,
                      struct owt_discon_out *out);

/* Number of calls made (including the last). */
unsigned long long owt_discon_calls(const struct owt_discon *h);
/* Read access to the record table after a call, 1-based (0 outside 1..OWT_DISCON_SWAP_LEN):
 * for tests and logs. */
double owt_discon_record(const struct owt_discon *h, int record);

/* ---- the bus side: the host's view of the CAN matrix ----
 *
 * owt_discon_link reads the same two documents as the emulator (owt/emu.h): the DBC and
 * the mapping (config/busmap.yaml). Every plant output of owt/quantities.h that a `tx`
 * message carries is decoded (SI, by the DBC unit); the demands go into the `rx` messages
 * whose signals name pitch_cmd_rad[i], pitch_cmd_collective_rad, pitch_mode_index (0
 * collective / 1 individual, from params.individual_pitch), gen_torque_Nm,
 * gen_torque_enable_index (1) or yaw_rate_cmd_radps; rx messages with none of these
 * (DamperCmd) are not sent. E2E (<Msg>_Counter/<Msg>_CRC) on every frame that has it;
 * received frames failing CRC or length are counted and ignored; a frame repeating the
 * last one's counter and bytes is a duplicate (lock-step re-send), ignored.
 *
 * In process (`owt-hil sim --discon`) the same link talks to the emulator runtime over the
 * in-process loopback bus, so the controller sees the plant through the same DBC scales,
 * offsets and ranges as over CAN (docs/controllers.md): the two paths are bit-identical.
 * Create/free allocate; the rest is RT-safe. */
struct owt_dbc;
struct owt_cfg_node;
struct frame;
struct owt_discon_link;
struct owt_ctl_link_stats; /* owt/ctl.h: one receive path for both controllers' links */

int owt_discon_link_create(const struct owt_dbc *dbc, const struct owt_cfg_node *busmap,
                           double dt_s, struct owt_discon_link **out, struct owt_diag *d);
void owt_discon_link_free(struct owt_discon_link **l);
void owt_discon_link_begin_step(struct owt_discon_link *l);
/* 1 when the step's answer (every mapped message due every dt_s) is complete, else 0. */
int owt_discon_link_rx(struct owt_discon_link *l, const struct frame *f);
size_t owt_discon_link_n_required(const struct owt_discon_link *l);
/* Latest decoded value of a plant output by name; OWT_E_NOTFOUND when none arrived. */
int owt_discon_link_value(const struct owt_discon_link *l, const char *quantity, double *v);
/* 1 when the mapping carries that output (tx) / that demand (rx). */
int owt_discon_link_has(const struct owt_discon_link *l, const char *quantity);
int owt_discon_link_can_command(const struct owt_discon_link *l, const char *command);
/* The controller's inputs from the latest values (t_s the controller time; substitutes for
 * outputs the mapping does not carry: docs/controllers.md). */
void owt_discon_link_input(const struct owt_discon_link *l, double t_s, struct owt_discon_in *in);
int owt_discon_link_sync_frame(struct owt_discon_link *l, unsigned long long step, int resend,
                               struct frame *f);
size_t owt_discon_link_command_frames(struct owt_discon_link *l, const struct owt_discon_out *o,
                                      int individual, struct frame *fr, size_t max);
/* The emulator's status flags (status.flags_bits, owt/emu.h OWT_EMU_F_*) of the last status
 * frame; OWT_E_NOTFOUND when none arrived or the mapping has none. */
int owt_discon_link_emu_flags(const struct owt_discon_link *l, unsigned *flags);
/* The emulator's boot-up/heartbeat (owt_ctl_link_emu's twin, owt/ctl.h): 1 once an
 * EmuHeartbeat was received, with its state (OWT_WIRE_EMU_*), the matrix version it sent and
 * the version of this host's DBC (the VAL_ entry of that signal); 0 before. */
int owt_discon_link_emu(const struct owt_discon_link *l, int *state, int *version, int *want);
int owt_discon_link_heartbeat_frame(struct owt_discon_link *l, unsigned state, struct frame *f);
const struct owt_ctl_link_stats *owt_discon_link_stats(const struct owt_discon_link *l);

#endif
