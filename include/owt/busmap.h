/* busmap.h: the mapping document (config/busmap*.yaml) bound to a DBC. One binder for every
 * program on the bus: the emulator runtime (owt/emu.h), the reference controller's link
 * (owt/ctl.h) and the DISCON host (owt/discon.h).
 *
 * The mapping lists the messages the plant sends (`tx`: SIGNAL: plant output or status
 * quantity), the messages it takes (`rx`: SIGNAL: command), and optionally the lock-step
 * `sync`, the controller's `heartbeat` and the emulator's `boot` message (docs/bus.md). owt_busmap_bind() resolves
 * it once, at start-up: each message against the DBC (with its E2E layout when it has
 * <Msg>_Counter and <Msg>_CRC), each signal against the message, its quantity against the
 * lists of owt/quantities.h (or the status and control names below), and the factor from the
 * quantity's SI unit to the signal's DBC unit (owt/units.h). The bound tables are then read
 * per step: owt_busmap_get()/owt_busmap_put() decode and encode one signal in SI units and
 * allocate nothing.
 *
 * Two policies: strict (the emulator: every signal of the mapping must bind, in the right
 * direction, and be unmultiplexed) and selective (a controller: a signal whose quantity the
 * client does not take, or does not know, is left out; only the taken ones must bind). */
#ifndef OWT_BUSMAP_H
#define OWT_BUSMAP_H

#include <stddef.h>
#include <stdint.h>

#include "owt/e2e.h"
#include "owt/err.h"
#include "owt/frame.h"

struct owt_cfg_node;
struct owt_dbc;
struct owt_dbc_message;
struct owt_dbc_signal;

#define OWT_BUSMAP_MAX_MSG 32 /* tx or rx messages of a mapping */
#define OWT_BUSMAP_MAX_SIG 32 /* mapped signals per message */

enum owt_busmap_dir {
    OWT_BUSMAP_TX = 0, /* the `tx` list: plant to controller (outputs, status) */
    OWT_BUSMAP_RX = 1, /* the `rx` list: controller to plant (commands, controls) */
};

enum owt_busmap_kind {
    OWT_BUSMAP_NONE = 0,
    OWT_BUSMAP_OUTPUT,  /* index into owt_sim_outputs */
    OWT_BUSMAP_STATUS,  /* enum owt_busmap_status */
    OWT_BUSMAP_COMMAND, /* index into owt_sim_commands */
    OWT_BUSMAP_CONTROL, /* enum owt_busmap_control */
};

/* The emulator's status quantities (`status.<name>`, docs/bus.md 1.3), tx only. */
enum owt_busmap_status {
    OWT_BUSMAP_ST_T_S,
    OWT_BUSMAP_ST_STEP,
    OWT_BUSMAP_ST_MODE,
    OWT_BUSMAP_ST_FLAGS,
    OWT_BUSMAP_ST_OVERRUNS,
    OWT_BUSMAP_ST_RX_REJECTED,
    OWT_BUSMAP_ST_RX_UNKNOWN,
    OWT_BUSMAP_ST_TX_FULL,
    OWT_BUSMAP_ST_WATCHDOG,
    OWT_BUSMAP_ST_LATE_MAX_US,
    OWT_BUSMAP_ST_CMD_APPLIED,
    OWT_BUSMAP_ST_DAMPER_MODE,
    OWT_BUSMAP_ST_RX_BAD_CRC,
    OWT_BUSMAP_ST_RX_BAD_COUNTER,
    OWT_BUSMAP_ST_RX_BAD_LEN,
    OWT_BUSMAP_ST_RX_CLAMPED,
    OWT_BUSMAP_ST_RX_KERNEL_DROPPED,
    OWT_BUSMAP_ST_RX_READ,
    OWT_BUSMAP_ST_RX_REPEATS,
    OWT_BUSMAP_ST_EMU_STATE,      /* the emulator's state (owt/wire.h OWT_WIRE_EMU_*) */
    OWT_BUSMAP_ST_MATRIX_VERSION, /* the matrix version: the signal's VAL_ entry */
    OWT_BUSMAP_ST_COUNT
};

/* Runtime controls that are not fields of struct owt_sim_cmd, rx only. */
enum owt_busmap_control {
    OWT_BUSMAP_CTL_PITCH_ALL,   /* pitch_cmd_collective_rad */
    OWT_BUSMAP_CTL_PITCH_MODE,  /* pitch_mode_index: 0 collective (blade 1 for all), 1 individual */
    OWT_BUSMAP_CTL_DAMPER_MODE, /* damper_mode_index: OWT_WIRE_DAMPER_* (owt/wire.h) */
    OWT_BUSMAP_CTL_DAMPER_DAMP, /* damper_damp_Nspm: passive mode, F = -c * stroke velocity */
    OWT_BUSMAP_CTL_GEN_ENABLE,  /* gen_torque_enable_index: 0, the torque signal is ignored */
    OWT_BUSMAP_CTL_COUNT
};

struct owt_busmap_quantity {
    enum owt_busmap_kind kind;
    int index;
};

/* The quantity called name (a list name, its C form "field[i]", "status.<name>" or a control
 * name) in the direction dir. OWT_E_NOTFOUND (q->kind NONE) when there is none. */
int owt_busmap_quantity(const char *name, enum owt_busmap_dir dir, struct owt_busmap_quantity *q);
/* The mapping name of q ("?" when q is not a quantity). */
const char *owt_busmap_quantity_name(const struct owt_busmap_quantity *q);

struct owt_busmap_signal {
    const struct owt_dbc_signal *sig;
    struct owt_busmap_quantity q;
    double k; /* DBC physical unit per SI unit */
    int slot; /* what the client's take() returned (strict binding without take(): -1) */
};

struct owt_busmap_message {
    const struct owt_dbc_message *m;
    int has_e2e;
    struct owt_e2e_layout e2e;
    double period_ms;    /* tx: `period_ms`, else the DBC's GenMsgCycleTime (0: none) */
    int64_t phase_ticks; /* tx: `phase_ticks` (0 when absent) */
    /* the message's entry in the mapping: borrowed, valid while the mapping document is
     * (for a client's own checks at start-up, with its file and line) */
    const struct owt_cfg_node *node;
    size_t nsig;
    struct owt_busmap_signal sig[OWT_BUSMAP_MAX_SIG];
};

struct owt_busmap {
    size_t ntx, nrx;
    struct owt_busmap_message tx[OWT_BUSMAP_MAX_MSG];
    struct owt_busmap_message rx[OWT_BUSMAP_MAX_MSG];
    const struct owt_dbc_message *sync;      /* `sync`, NULL when the mapping has none */
    const struct owt_dbc_message *heartbeat; /* `heartbeat`, NULL when none */
    /* `boot`: the emulator's boot-up/heartbeat message (a tx message), NULL when none */
    const struct owt_dbc_message *boot;
};

struct owt_busmap_opts {
    /* 1: every signal binds or the mapping is refused (the emulator); 0: selective */
    int strict;
    /* The client's slot for quantity q (>= 0), or -1: the client does not take it (selective
     * binding leaves the signal out; strict binding ignores -1). NULL: every known quantity
     * is taken with slot -1. */
    int (*take)(void *ctx, enum owt_busmap_dir dir, const struct owt_busmap_quantity *q,
                const char *name);
    void *ctx;
    /* selective: leave out a message none of whose signals is taken (kept when 0) */
    int drop_empty;
};

/* Bind map (the mapping document's root, borrowed during the call) to dbc (borrowed for the
 * life of *out). *out is allocated here; owt_busmap_free() releases it. Errors name the
 * mapping's file and line through d. */
int owt_busmap_bind(const struct owt_dbc *dbc, const struct owt_cfg_node *map,
                    const struct owt_busmap_opts *o, struct owt_busmap **out, struct owt_diag *d);
void owt_busmap_free(struct owt_busmap **bm);

/* The tx message of frame id id, or NULL (per step, a linear search of at most 32). */
const struct owt_busmap_message *owt_busmap_find_tx(const struct owt_busmap *bm, uint32_t id);

/* Per step, no allocation: decode signal s of a frame's payload into SI units (0, or
 * negative when the payload is too short or the value is not finite), and encode an SI
 * value into a payload (the DBC's range applied by owt_dbc_encode; *clamped may be NULL). */
int owt_busmap_get(const struct owt_busmap_message *m, const struct owt_busmap_signal *s,
                   const uint8_t *data, size_t len, double *si);
int owt_busmap_put(const struct owt_busmap_signal *s, uint8_t *data, size_t len, double si,
                   int *clamped);
/* A frame of message m with its id, length and FD flags set and a zero payload. */
void owt_busmap_frame_init(const struct owt_dbc_message *m, struct frame *f);

/* ---- a controller's sending side (owt-ctl's link, the DISCON host's link) ----
 * One message it sends (commands, heartbeat, SYNC): a frame is started from the DBC and
 * finished with the E2E counter and CRC, the alive counter counting 0..15 over the frames
 * of the message. Per step, no allocation. */
struct owt_busmap_tx {
    const struct owt_dbc_message *m;
    int has_e2e;
    struct owt_e2e_layout e2e;
    uint8_t alive; /* the counter of the next frame */
};

/* A bound message (its E2E layout as bound), or a DBC message alone (the SYNC, the heartbeat:
 * E2E when it has <Msg>_Counter and <Msg>_CRC). */
void owt_busmap_tx_init(struct owt_busmap_tx *t, const struct owt_busmap_message *bm);
void owt_busmap_tx_init_dbc(struct owt_busmap_tx *t, const struct owt_dbc_message *m);
void owt_busmap_tx_start(const struct owt_busmap_tx *t, struct frame *f);
void owt_busmap_tx_finish(struct owt_busmap_tx *t, struct frame *f);
/* The message's first signal that is neither its E2E counter nor its CRC, or NULL. */
const struct owt_dbc_signal *owt_busmap_tx_payload(const struct owt_busmap_tx *t);

/* The lock-step SYNC a controller sends: the step number in the first payload signal
 * (modulo its width); a re-send repeats the last frame byte for byte (same counter). */
struct owt_busmap_sync {
    struct owt_busmap_tx tx;
    const struct owt_dbc_signal *seq; /* NULL: a SYNC without a sequence signal */
    struct frame last;                /* the last frame sent */
    int have_last;
};

void owt_busmap_sync_init(struct owt_busmap_sync *s, const struct owt_dbc_message *m);
void owt_busmap_sync_frame(struct owt_busmap_sync *s, unsigned long long step, int resend,
                           struct frame *f);

#endif
