/* emu_impl.h: private state of the emulator runtime (emu.h), shared by emu_map.c (tables
 * built at start-up), emu.c (the loop) and emu_log.c (the ring's consumer). */
#ifndef OWT_EMU_IMPL_H
#define OWT_EMU_IMPL_H

#include <stdatomic.h>

#include "owt/busmap.h"
#include "owt/dbc.h"
#include "owt/e2e.h"
#include "owt/emu.h"
#include "owt/wire.h"

#define EMU_MAX_MSG OWT_BUSMAP_MAX_MSG /* TX or RX messages in the mapping */
#define EMU_MAX_SIG OWT_BUSMAP_MAX_SIG /* mapped signals per message */
#define EMU_MAX_DELAYED 256
#define EMU_MAX_ANSWER 64 /* frames of one step's answer kept for a re-send */
#define EMU_TXQ 64        /* frames queued for one send system call (emu_tx_flush) */
#define EMU_MAX_SAT (EMU_MAX_MSG * EMU_MAX_SIG)

/* Quantity indices: [0, N_OUT) model outputs (doubles of struct owt_sim_out),
 * [Q_ST_T_S, ...) status quantities in the order of enum owt_busmap_status (owt/busmap.h);
 * commands have their own index space. */
#define Q_ST0 1000
enum {
    Q_ST_T_S = Q_ST0 + OWT_BUSMAP_ST_T_S,
    Q_ST_STEP = Q_ST0 + OWT_BUSMAP_ST_STEP,
    Q_ST_MODE = Q_ST0 + OWT_BUSMAP_ST_MODE,
    Q_ST_FLAGS = Q_ST0 + OWT_BUSMAP_ST_FLAGS,
    Q_ST_OVERRUNS = Q_ST0 + OWT_BUSMAP_ST_OVERRUNS,
    Q_ST_RX_REJECTED = Q_ST0 + OWT_BUSMAP_ST_RX_REJECTED,
    Q_ST_RX_UNKNOWN = Q_ST0 + OWT_BUSMAP_ST_RX_UNKNOWN,
    Q_ST_TX_FULL = Q_ST0 + OWT_BUSMAP_ST_TX_FULL,
    Q_ST_WATCHDOG = Q_ST0 + OWT_BUSMAP_ST_WATCHDOG,
    Q_ST_LATE_MAX_US = Q_ST0 + OWT_BUSMAP_ST_LATE_MAX_US,
    Q_ST_CMD_APPLIED = Q_ST0 + OWT_BUSMAP_ST_CMD_APPLIED,
    Q_ST_DAMPER_MODE = Q_ST0 + OWT_BUSMAP_ST_DAMPER_MODE,
    Q_ST_RX_BAD_CRC = Q_ST0 + OWT_BUSMAP_ST_RX_BAD_CRC,
    Q_ST_RX_BAD_COUNTER = Q_ST0 + OWT_BUSMAP_ST_RX_BAD_COUNTER,
    Q_ST_RX_BAD_LEN = Q_ST0 + OWT_BUSMAP_ST_RX_BAD_LEN,
    Q_ST_RX_CLAMPED = Q_ST0 + OWT_BUSMAP_ST_RX_CLAMPED,
    Q_ST_RX_KERNEL_DROPPED = Q_ST0 + OWT_BUSMAP_ST_RX_KERNEL_DROPPED,
    Q_ST_RX_READ = Q_ST0 + OWT_BUSMAP_ST_RX_READ,
    Q_ST_RX_REPEATS = Q_ST0 + OWT_BUSMAP_ST_RX_REPEATS,
    Q_ST_EMU_STATE = Q_ST0 + OWT_BUSMAP_ST_EMU_STATE,
    Q_ST_MATRIX_VERSION = Q_ST0 + OWT_BUSMAP_ST_MATRIX_VERSION,
};
/* Command indices: first the rows of owt_sim_commands (owt/quantities.h) in the list's order
 * (a command's index is its row), then the runtime's controls in the order of enum
 * owt_busmap_control (C_PITCH_ALL + control). */
enum {
    C_PITCH0 = 0,
    C_PITCH1,
    C_PITCH2,
    C_DAMPER_FA,
    C_DAMPER_SS,
    C_GEN_TORQUE,
    C_YAW_RATE,
    C_PITCH_ALL,
    C_PITCH_MODE = C_PITCH_ALL + OWT_BUSMAP_CTL_PITCH_MODE,
    C_DAMPER_MODE = C_PITCH_ALL + OWT_BUSMAP_CTL_DAMPER_MODE,
    C_DAMPER_DAMP = C_PITCH_ALL + OWT_BUSMAP_CTL_DAMPER_DAMP,
    C_GEN_ENABLE = C_PITCH_ALL + OWT_BUSMAP_CTL_GEN_ENABLE,
    C_COUNT = C_PITCH_ALL + OWT_BUSMAP_CTL_COUNT
};
/* damper modes on the wire (owt/wire.h) */
enum {
    DAMPER_OFF = OWT_WIRE_DAMPER_OFF,
    DAMPER_FORCE = OWT_WIRE_DAMPER_FORCE,
    DAMPER_PASSIVE = OWT_WIRE_DAMPER_PASSIVE,
    DAMPER_SAFE = OWT_WIRE_DAMPER_SAFE
};

struct emu_sig {
    const struct owt_dbc_signal *sig;
    int q;         /* quantity or command index */
    double k;      /* DBC physical unit per SI unit */
    double lo, hi; /* accepted SI range (RX; -inf..inf when the DBC gives none) */
    /* TX saturation (docs/bus.md 4.7): a model output clamped to the signal's range */
    int counts_sat;     /* a model output that is not an angle of a full turn */
    double turn;        /* > 0: the quantity is an angle taken modulo this (DBC units) */
    uint64_t sat_count; /* frames in which the value was clamped */
    uint64_t sat_first_step;
    double sat_first_v;        /* SI value at the first saturation */
    double sat_lo_v, sat_hi_v; /* SI extremes of the clamped values */
};

enum { ROLE_CMD = 1, ROLE_SYNC, ROLE_HEARTBEAT };

struct emu_msg {
    const struct owt_dbc_message *m;
    int role;                     /* RX only */
    uint32_t period_ticks, phase; /* TX only */
    size_t nsig;
    struct emu_sig sig[EMU_MAX_SIG];
    int has_e2e;
    struct owt_e2e_layout e2e;
    uint8_t alive;        /* TX: next counter */
    struct owt_e2e_rx rx; /* RX: counter supervision */
    uint32_t fault_mask;  /* TX: frame faults that target this message */
    int status_only;      /* TX: every signal is a status quantity */
    int reads_tx;         /* TX: carries a figure the send results change (flags, TX full):
                           * the frames queued before it are sent first */
    uint32_t crc_run;     /* RX: frames with a bad CRC since the last accepted one */
    const struct owt_dbc_signal *state_sig; /* RX heartbeat: <Msg>_State (NULL: none) */
    uint8_t last_len;                       /* RX: last accepted frame (duplicate recognition) */
    uint8_t last_data[FRAME_MAX_LEN];
    uint64_t fault_seen[OWT_EMU_MAX_FAULTS]; /* TX: candidates seen per fault (every=K) */
};

struct emu_delayed {
    uint64_t due_step;
    struct frame f;
};

struct owt_emu {
    struct owt_emu_params p;
    const struct owt_dbc *dbc;
    struct owt_bus *bus;
    const struct owt_plant *plant;
    int64_t period_ns;
    uint64_t watchdog_steps;
    size_t ntx, nrx;
    struct emu_msg tx[EMU_MAX_MSG];
    struct emu_msg rx[EMU_MAX_MSG];
    int sync_idx, hb_idx;            /* rx indices or -1 */
    int boot_idx;                    /* tx index of the boot-up/heartbeat message or -1 */
    double matrix_version;           /* the VAL_ entry of the signal mapped to it (else 0) */
    int booted, stopped;             /* boot-up sent; the end announced */
    int fault_q[OWT_EMU_MAX_FAULTS]; /* sensor faults: quantity index */
    double frozen[OWT_EMU_MAX_FAULTS];
    int frozen_have[OWT_EMU_MAX_FAULTS];
    uint64_t rng; /* xorshift64* state */

    /* loop state */
    uint64_t step;
    struct owt_sim_out out;     /* plant output after the last step (faults applied) */
    struct owt_sim_cmd cmd;     /* last applied values */
    struct owt_sim_cmd pending; /* latched this tick */
    uint32_t pending_flags;
    struct owt_sim_cmd applied; /* what the plant got at the last step */
    int have_pitch_cmd, have_valid;
    int damper_mode, pending_damper_mode; /* DAMPER_*; pending -1: none */
    double passive_Nspm, pending_passive_Nspm;
    int have_hb;
    int hb_state;          /* the last heartbeat's CtlHeartbeat_State (owt/wire.h) */
    int torque_internal;   /* generator torque from the plant's own law (no Enable=1) */
    uint64_t answer_steps; /* steps completed as the frames being sent report them */
    uint64_t last_hb_step;
    int64_t log_t_ns; /* time stamp of this step's records and frames */
    int64_t turn_ns;  /* CLOCK_MONOTONIC of this loop turn, read once per turn */
    size_t ntxq;      /* frames queued for the bus (emu_tx_flush) */
    struct frame txq[EMU_TXQ];
    uint64_t last_valid_step; /* step index of the last valid command (or start) */
    int safe;
    uint32_t events; /* latched since the last status frame */
    struct owt_emu_counters c;
    struct owt_rt_hist hist;
    struct owt_rt_clock clock;
    int64_t real_minus_mono_ns;
    size_t ndelayed;
    struct emu_delayed delayed[EMU_MAX_DELAYED];

    /* lock-step retries (docs/bus.md 4.5) */
    int closing;                 /* owt_emu_finish(): no more steps */
    int sync_seen, sync_stepped; /* a SYNC was taken; the last one ran a step (else deferred) */
    uint64_t sync_drop_mark;     /* the bus's drop mark at the last SYNC */
    uint32_t step_retries;       /* duplicate/deferred SYNCs since the last step */
    int64_t last_sync_ns;        /* CLOCK_MONOTONIC of the last SYNC read */
    size_t nanswer;
    struct frame answer[EMU_MAX_ANSWER]; /* the last step's frames as encoded, before faults */
    int stop_reason;
    uint64_t stop_step;
    struct owt_sim_out prev_out; /* output before the current step (the last finite one) */

    /* saturated TX signals in the order of their first saturation (each once): tx index << 8
     * | signal index; nsat published with release order after the entry and its first_*
     * fields, so another thread may read entries below an acquired nsat (emu.h) */
    uint16_t sat_order[EMU_MAX_SAT];
    _Atomic uint32_t nsat;

    /* the status snapshot (owt_emu_snapshot): a seqlock over atomic words */
    _Atomic uint32_t snap_seq;
    _Atomic uint64_t snap_w[12];
    uint64_t snap_late_step; /* step of the last lateness update */
    uint64_t snap_late_p99_bits, snap_late_max_bits;

    /* SPSC log ring */
    _Atomic int log_enabled; /* set by the logger */
    uint32_t ring_mask;
    struct owt_emu_rec *ring;
    _Atomic uint64_t ring_head; /* written by the producer */
    _Atomic uint64_t ring_tail; /* written by the consumer */
};

/* emu_map.c */
int emu_build_tables(struct owt_emu *e, const struct owt_cfg_node *map, struct owt_diag *d);
size_t emu_output_offset(int q); /* byte offset of model output q in struct owt_sim_out */
/* emu.c */
void emu_log_push(struct owt_emu *e, int kind, const struct frame *f, const struct owt_sim_cmd *c);
/* emu_rx.c: read frames until the queue is empty, max frames were read, the clock passed
 * end_ns (0: no time bound) or -- with stop_at_sync -- a SYNC runs a step. Returns 1 for
 * that SYNC, 0 otherwise, or a fatal bus error. */
int emu_drain(struct owt_emu *e, uint32_t max, int64_t end_ns, int stop_at_sync);
/* emu_tx.c */
/* f queued for the bus; counted and logged when emu_tx_flush() sends it. 0 or OWT_E_BUSDOWN
 * (a full queue is flushed first). */
int emu_send_frame(struct owt_emu *e, const struct frame *f);
/* The queued frames onto the bus in one system call (owt_bus_send_many), in queue order,
 * each counted and logged as emu_send_frame() did before frames were queued: sent, refused by
 * a full queue (tx_full) or failed (tx_errors). 0, or OWT_E_BUSDOWN (the rest is not sent). */
int emu_tx_flush(struct owt_emu *e);
int emu_tx_message(struct owt_emu *e, struct emu_msg *em); /* one message, faults applied */
int emu_tx_delayed(struct owt_emu *e);                     /* delayed frames now due */
void emu_sensor_faults(struct owt_emu *e);                 /* freeze, noise, bias on out */
int emu_outputs_finite(const struct owt_emu *e);
void emu_send_status(struct owt_emu *e);           /* the status messages now, due or not */
uint64_t emu_rejected(const struct owt_emu *e);    /* frames rejected, all reasons */
uint32_t emu_state_flags(const struct owt_emu *e); /* the state bits of the status flags */

#endif
