/* emu.h: the emulator runtime: a struct owt_plant on a CAN bus (docs/design.md 2).
 *
 * At start-up (allocates; not RT-safe) owt_emu_create() takes a DBC (owt/dbc.h), the mapping
 * document (config/busmap.yaml: DBC signal <-> model quantity by name, docs/bus.md), a bus
 * (owt/bus.h) and a plant (owt/sim.h), and builds every table the loop needs:
 *  - the periodic TX table {message, period_ticks, phase} from GenMsgCycleTime (or the
 *    mapping's period_ms), evaluated every tick in table order (mapping file order), so
 *    what is sent at step k is a pure function of k;
 *  - the RX table: command messages, SYNC, heartbeat, with E2E (alive counter + CRC-8
 *    SAE J1850) where the mapping names those signals.
 * After start-up every function marked RT-safe allocates nothing and never blocks.
 *
 * One tick (owt_emu_step): (1) read frames until the queue is empty or rx_budget_fraction of
 * the tick has passed (a time budget, not a count a flood exceeds; frames the kernel's
 * queue drops meanwhile are counted through the bus, owt/bus.h); each is checked (known
 * id, length, CRC, alive counter, value range, finite) and either rejected and counted or
 * latched as pending command; (2) watchdog; (3) the pending command is applied at this step
 * boundary and recorded with its step index; (4) one plant step; (5) sensor faults (freeze,
 * noise, bias); (6) due TX frames are encoded, passed through frame faults (drop, delay,
 * repeat, corrupt) and sent without blocking (a full queue is counted). A model output the
 * TX table carries that is not finite is never sent: that step sends only the status
 * messages (OWT_EMU_F_MODEL) and the run stops (OWT_EMU_STOP_DIVERGED).
 *
 * Watchdog (safe state): when no valid command frame was accepted for watchdog_timeout_s of
 * simulated time (ceil(timeout / period) steps) -- or, once a controller heartbeat has been
 * seen, no valid heartbeat for that long -- the emulator enters the safe state:
 * pitch commands hold the last valid pitch command (or, when none ever arrived, no pitch
 * command is given, so the plant keeps its own schedule), damper force is 0 N on both axes,
 * generator torque keeps its last value. OWT_EMU_F_WATCHDOG is set in the status flags of
 * every status frame while it lasts (and status.mode_code reads 4, status.damper_mode_index
 * 3). The first valid command frame (with heartbeats being supervised: a command while
 * heartbeats are fresh) clears it: that command is applied at the next step boundary and the
 * flag drops in that step's status frame. Damper force stays 0 until a damper command comes. 
 *
 * Lock-step: owt_emu_lockstep_poll() reads frames in arrival order; commands before a SYNC
 * frame are latched; the SYNC runs one step and sends the step's due frames before any
 * later frame is read. Nothing depends on host timing. Loss (docs/bus.md 4.5): a frame
 * repeated byte for byte with the same alive counter is a duplicate, never applied twice;
 * a duplicate of the last step's SYNC re-sends that step's answer without stepping; a SYNC
 * after receive-queue drops is deferred until the master re-sends the step's frames.
 * owt_emu_run() stops after lockstep_retries re-requests of one step or lockstep_timeout_s
 * without a SYNC, in the safe state.
 *
 * The log ring: every frame sent and received and every applied command goes into a
 * single-producer/single-consumer ring (no locks, no allocation; full ring = counted drop)
 * that a non-RT thread drains (owt_emu_logger_*), writing a candump -l log. */
#ifndef OWT_EMU_H
#define OWT_EMU_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>

#include "owt/bus.h"
#include "owt/err.h"
#include "owt/frame.h"
#include "owt/rt.h"
#include "owt/sim.h"

struct owt_dbc;
struct owt_cfg_node;

enum owt_emu_mode { OWT_EMU_REALTIME = 0, OWT_EMU_LOCKSTEP = 1, OWT_EMU_AFAP = 2 };
enum owt_emu_range_policy { OWT_EMU_CLAMP = 0, OWT_EMU_REJECT = 1 };

/* Status flags (status.flags_bits quantity; the bits of EmuStatus_Faults in docs/bus.md).
 * WATCHDOG and FAULT_INJ are states; the others are events latched from one status frame
 * (a message carrying status.flags_bits) to the next. */
#define OWT_EMU_F_WATCHDOG (1u << 0) /* safe state active */
#define OWT_EMU_F_OVERRUN (1u << 1)  /* a deadline was missed (real time) */
#define OWT_EMU_F_REJECTED                                                                         \
    (1u << 2)                         /* a frame was rejected (unknown id, length or CAN format,
                                       * CRC, counter, a mode or state outside its table) */
#define OWT_EMU_F_CLAMPED (1u << 3)   /* a command value was clamped or rejected as out of range */
#define OWT_EMU_F_NONFINITE (1u << 4) /* a command value was not finite (rejected) */
#define OWT_EMU_F_TXFULL (1u << 5)    /* a TX frame was refused by a full queue */
#define OWT_EMU_F_FAULT_INJ (1u << 6) /* fault injection configured */
#define OWT_EMU_F_MODEL (1u << 7)     /* the plant reported an error (the run stops) */
#define OWT_EMU_F_SATURATED (1u << 8) /* a model output sent was clamped to its signal's range */
/* States of the configuration (owt_emu_params.status_bits): a command that acts on nothing */
#define OWT_EMU_F_DAMPER_INERT (1u << 9) /* no damper in the model: DamperCmd changes nothing */
#define OWT_EMU_F_TORQUE_INERT                                                                     \
    (1u << 10) /* prescribed rotor speed: GenTorqueCmd is reported only */

enum owt_emu_fault_kind {
    OWT_EMU_FAULT_DROP = 1,
    OWT_EMU_FAULT_DELAY,
    OWT_EMU_FAULT_REPEAT,
    OWT_EMU_FAULT_CORRUPT,
    OWT_EMU_FAULT_FREEZE,
    OWT_EMU_FAULT_NOISE,
    OWT_EMU_FAULT_BIAS,
};

/* One fault, from text "KIND:TARGET[,key=value]...":
 *   drop|delay|repeat|corrupt : TARGET is a TX message (DBC name or id, e.g. 0x101)
 *   freeze|noise|bias         : TARGET is a model output quantity (nacelle_accel_fa_mps2)
 * keys: p=PROB (seeded PRNG) or every=K (every K-th candidate, 1 = all; default all),
 * ticks=N (delay), sigma=S (noise, SI units of the quantity), value=V (bias, SI),
 * from=STEP, until=STEP (active steps, inclusive; default always). */
#define OWT_EMU_MAX_FAULTS 16
#define OWT_EMU_NAME_MAX 64
#define OWT_EMU_FAULT_TEXT_MAX 256
struct owt_emu_fault {
    char text[OWT_EMU_FAULT_TEXT_MAX]; /* the specification as parsed (for the log header) */
    int kind;
    char target[OWT_EMU_NAME_MAX];
    double prob;    /* 0: use every */
    uint32_t every; /* >= 1 */
    uint32_t delay_ticks;
    double sigma, value;
    uint64_t from_step, until_step;
};
int owt_emu_fault_parse(const char *text, struct owt_emu_fault *f, struct owt_diag *d);
/* Change fault i's active steps (from_step..until_step inclusive; from > until: inactive)
 * while the loop runs, from the loop's thread between steps (test procedures start and end
 * faults on conditions). RT-safe. OWT_E_RANGE when i is not a configured fault. */
struct owt_emu;
int owt_emu_fault_window(struct owt_emu *e, size_t i, uint64_t from_step, uint64_t until_step);

struct owt_emu_params {
    int mode;                  /* enum owt_emu_mode */
    double period_s;           /* tick = one plant step; must equal plant->dt_s */
    double watchdog_timeout_s; /* > 0 */
    uint32_t rx_max_per_tick;  /* hard cap on frames read per tick; 0 = none (the budget rules) */
    double rx_budget_fraction; /* real time / afap: reads of a tick stop when the queue is empty
                                * or this fraction of the tick has passed (0 < f <= 1) */
    uint32_t lockstep_retries; /* lock-step: a step re-requested more often stops the run */
    double lockstep_timeout_s; /* lock-step: no SYNC this long (after the first) stops the run */
    int range_policy;          /* enum owt_emu_range_policy */
    uint64_t seed;             /* fault PRNG */
    int fifo_priority;         /* real time: 0 = SCHED_OTHER */
    int lock_memory;           /* real time: mlockall */
    int pin_cpu;               /* real time: 0 = any CPU; n > 0: the loop's thread on CPU n - 1 */
    size_t n_faults;
    struct owt_emu_fault faults[OWT_EMU_MAX_FAULTS];
    uint32_t log_ring_len; /* power of two; 0 = 8192 */
    uint32_t status_bits;  /* configuration states ORed into the status flags
                                * (OWT_EMU_F_DAMPER_INERT, OWT_EMU_F_TORQUE_INERT) */
};

/* Read bus.yaml's keys (mode, period_s, watchdog_timeout_s, rx_max_per_tick, out_of_range,
 * seed, fifo_priority, lock_memory, faults: [...]) into p (defaults for absent keys). */
int owt_emu_params_from_cfg(const struct owt_cfg_node *bus, struct owt_emu_params *p,
                            struct owt_diag *d);
void owt_emu_params_default(struct owt_emu_params *p);

struct owt_emu_counters {
    uint64_t steps;
    uint64_t rx_frames, rx_unknown, rx_bad_len, rx_bad_crc, rx_bad_counter;
    uint64_t rx_range_clamped, rx_range_rejected, rx_nonfinite;
    uint64_t rx_bad_mode;      /* a mode or state value outside its VAL_ table (rejected) */
    uint64_t hb_trips;         /* safe state entered because the heartbeat said Init or Fault */
    uint64_t cmd_ignored;      /* step boundaries whose commands were not applied (Init/Fault) */
    uint64_t rx_commands;      /* valid command frames accepted */
    uint64_t rx_duplicates;    /* lock-step: command/heartbeat frames seen twice (not applied) */
    uint64_t rx_sync_dup;      /* lock-step: SYNC of the last step again: its answer re-sent */
    uint64_t rx_sync_deferred; /* lock-step: SYNC not taken, frames were lost before it */
    uint64_t rx_sync_late;     /* valid SYNC read after the end of the run (no step) */
    uint64_t rx_budget_stops;  /* ticks whose RX budget ran out with frames still queued */
    uint64_t cmd_applied;      /* step boundaries at which a new command took effect */
    uint64_t rx_sync, rx_heartbeat, rx_bus_errors, rx_err_frames;
    uint64_t tx_frames, tx_full, tx_errors;
    uint64_t tx_resent;      /* lock-step: answer frames sent again for a duplicate SYNC */
    uint64_t tx_withheld;    /* messages not sent because a model output was not finite */
    uint64_t tx_saturated;   /* model output values clamped to their signal's DBC range (one
                                * per signal per frame; status counters are not counted: they
                                * saturate by design, docs/bus.md 1.3) */
    uint64_t lockstep_stops; /* lock-step gave up (retries or silence): the run stopped */
    uint64_t watchdog_trips, watchdog_clears;
    uint64_t overruns, skipped_deadlines;
    uint64_t fault_dropped, fault_delayed, fault_repeated, fault_corrupted, fault_delay_overflow;
    uint64_t log_dropped;
};

struct owt_emu_setup {
    const struct owt_dbc *dbc;         /* borrowed; must outlive the emulator */
    const struct owt_cfg_node *busmap; /* the mapping document's root; read at create only */
    struct owt_bus *bus;               /* borrowed */
    const struct owt_plant *plant;     /* borrowed */
    struct owt_emu_params params;
};

struct owt_emu;

/* Build the tables. Errors (unknown message/signal/quantity, unit mismatch, period not equal
 * to the plant's step, ...) name the mapping file and line: OWT_E_CONFIG; *out NULL. */
int owt_emu_create(const struct owt_emu_setup *s, struct owt_emu **out, struct owt_diag *d);
/* The checks owt_emu_create() makes of the mapping against the DBC and p (messages and
 * signals exist, units convert, every TX cycle a whole number of p->period_s ticks, the
 * lock-step SYNC, fault targets), without a bus or a plant: a program checks its bus
 * configuration before it builds the model. 0 or OWT_E_CONFIG naming the mapping's line. */
int owt_emu_check_map(const struct owt_dbc *dbc, const struct owt_cfg_node *map,
                      const struct owt_emu_params *p, struct owt_diag *d);
void owt_emu_free(struct owt_emu **e); /* NULL-safe, clears *e */

/* One tick (see top). RT-safe. Returns 0, or the plant's / bus's fatal error
 * (OWT_E_BUSDOWN, ...). */
int owt_emu_step(struct owt_emu *e);
/* The same for a loop turn that began at now_ns (CLOCK_MONOTONIC, e.g. owt_rt_clock.now_ns
 * after owt_rt_wait): the receive budget counts from it and, in real time, the step's log
 * records carry it; owt_emu_step() reads the clock for it. RT-safe. */
int owt_emu_step_at(struct owt_emu *e, int64_t now_ns);
/* Lock-step service: read frames until a SYNC (then step and answer) or until none is
 * pending. *steps (may be NULL) = steps run (0 or 1). RT-safe. */
int owt_emu_lockstep_poll(struct owt_emu *e, int *steps);
/* Run in the configured mode until *stop becomes non-zero, max_steps steps were run
 * (0: no limit) or a fatal error. Real time: sets up the process (owt_rt_setup) and fills
 * *rt_report (may be NULL) first. */
int owt_emu_run(struct owt_emu *e, const volatile sig_atomic_t *stop, uint64_t max_steps,
                struct owt_rt_setup_report *rt_report);

/* The boot-up/heartbeat message of the mapping (`boot:`, EmuHeartbeat) now, out of its
 * cycle: owt_emu_run() sends it first (state Ready: socket bound, model built), a SYNC the
 * emulator will not step for gets it at once, owt_emu_finish() sends it last (Stopped).
 * A test driving owt_emu_step() itself may call it. 0 when the mapping has none. RT-safe. */
int owt_emu_announce(struct owt_emu *e);
/* After the loop (not RT): announce Stopped, then read and classify every frame still queued
 * (no step runs; a SYNC is counted as rx_sync_late and answered by the boot-up message in
 * state Stopped) and bring the bus's kernel counters up to date, so that the counters cover
 * every frame offered. Returns 0 or a bus error. */
int owt_emu_finish(struct owt_emu *e);

/* Why the run stopped, for the message (valid after owt_emu_run returned an error):
 * OWT_EMU_STOP_DIVERGED: a model output was not finite at step *step (its frames were not
 * sent; owt_emu_output() is the last finite output); OWT_EMU_STOP_RETRIES: lock-step step
 * *step was re-requested more than lockstep_retries times; OWT_EMU_STOP_SILENT: no SYNC for
 * lockstep_timeout_s while waiting for step *step; OWT_EMU_STOP_MODEL: the plant's step *step
 * failed (its error is owt_emu_run's return; nothing of that step was sent but the status).
 * 0: none of these. */
enum { OWT_EMU_STOP_DIVERGED = 1, OWT_EMU_STOP_RETRIES, OWT_EMU_STOP_SILENT, OWT_EMU_STOP_MODEL };
int owt_emu_stop_reason(const struct owt_emu *e, uint64_t *step);

/* Saturation (docs/bus.md 4.7): a model output whose value lies outside its TX signal's
 * [min|max] is sent clamped to the range, counted per signal (owt_emu_counters()->
 * tx_saturated in all) and flagged (OWT_EMU_F_SATURATED in the next status frame). An angle
 * of a full turn (rotor azimuth) is taken modulo the turn and never saturates.
 * owt_emu_saturated_count() is the number of signals saturated so far, each once, in the
 * order of their first saturation; it may be called from another thread while the loop runs,
 * and so may owt_emu_saturated() for i below that count, whose signal, message, unit, range,
 * first_step and first_value are then fixed; count and the extremes are final after the
 * loop. */
struct owt_emu_saturation {
    const char *message, *signal, *unit, *quantity; /* unit: the DBC's, of the values below */
    double range_min_dbc, range_max_dbc;            /* the signal's [min|max] */
    uint64_t first_step;                            /* step index of the first clamped frame */
    double first_dbc;                               /* the value then (before clamping) */
    uint64_t count;                                 /* frames clamped */
    double lowest_dbc, highest_dbc; /* extremes of the clamped values (before clamping) */
};
size_t owt_emu_saturated_count(const struct owt_emu *e);
int owt_emu_saturated(const struct owt_emu *e, size_t i, struct owt_emu_saturation *out);

/* A consistent copy of the figures a status display shows, published by the loop after
 * every step (a seqlock of atomic words: no lock, no allocation); owt_emu_snapshot() may be
 * called from another thread at any time. Lateness figures: real time only, updated about
 * once a second of run time (0 before). */
struct owt_emu_snapshot {
    uint64_t steps, rx_frames, rx_rejected, rx_commands, tx_frames, tx_saturated;
    uint64_t watchdog_trips, overruns, rx_sync;
    uint32_t flags; /* state flags (OWT_EMU_F_WATCHDOG, ...) */
    double late_p99_us, late_max_us;
};
void owt_emu_snapshot(const struct owt_emu *e, struct owt_emu_snapshot *out);

const struct owt_emu_counters *owt_emu_counters(const struct owt_emu *e);
const struct owt_rt_hist *owt_emu_hist(const struct owt_emu *e);
const struct owt_sim_out *owt_emu_output(const struct owt_emu *e);  /* after the last step */
const struct owt_sim_cmd *owt_emu_command(const struct owt_emu *e); /* last applied */
uint32_t owt_emu_flags(const struct owt_emu *e); /* current state flags (WATCHDOG, FAULT_INJ) */
uint64_t owt_emu_step_index(const struct owt_emu *e); /* steps run so far */

/* ---- log ring (consumer side: one non-RT thread) ---- */
/* RX_DEFERRED: a lock-step SYNC that was read but not taken (frames were lost before it);
 * the logger writes it as a comment line, so that a log reader (owt-hil resim) sees the
 * inputs the emulator acted on. */
enum owt_emu_rec_kind {
    OWT_EMU_REC_TX = 1,
    OWT_EMU_REC_RX = 2,
    OWT_EMU_REC_CMD = 3,
    OWT_EMU_REC_RX_DEFERRED = 4
};
struct owt_emu_rec {
    uint8_t kind;
    uint64_t step;          /* step index the frame/command belongs to */
    int64_t t_ns;           /* log time: real time mode CLOCK_REALTIME, else step * period */
    struct frame f;         /* TX/RX */
    struct owt_sim_cmd cmd; /* CMD: the command applied at the start of step `step` */
};
/* Move up to max records out of the ring (oldest first). Returns the count. Thread-safe
 * against the one producer (the loop). */
size_t owt_emu_log_drain(struct owt_emu *e, struct owt_emu_rec *out, size_t max);
/* Fill the ring without a logger thread, for a caller that drains it itself in the loop's
 * thread (owt-hil test decodes every frame). Not together with a logger. */
void owt_emu_log_enable(struct owt_emu *e, int on);

/* The writer thread: drains the ring every 10 ms and writes candump -l lines
 * "(sec.usec) IFACE id#data" to path, and applied commands as CSV to cmd_path (may be
 * NULL). Not RT-safe (start/stop); the thread is never the RT thread. */
struct owt_emu_logger;
int owt_emu_logger_start(struct owt_emu *e, const char *path, const char *cmd_path,
                         const char *iface, struct owt_emu_logger **out, struct owt_diag *d);
/* The same with the output flags of owt/out.h (OWT_OUT_FORCE: replace existing files).
 * Both files are created O_EXCL|O_NOFOLLOW; without OWT_OUT_FORCE an existing file or a
 * symbolic link is refused (-EEXIST), with it the file (or the link, never its target) is
 * replaced; a device such as /dev/null is written. owt_emu_logger_start() is
 * owt_emu_logger_open() with OWT_OUT_FORCE. */
int owt_emu_logger_open(struct owt_emu *e, const char *path, const char *cmd_path,
                        const char *iface, unsigned out_flags, struct owt_emu_logger **out,
                        struct owt_diag *d);
/* The same, the log starting with header (may be NULL): comment lines ("# key: value\n",
 * each beginning with '#', which candump readers and canplayer skip) written before any
 * frame, e.g. the run's configuration for owt-hil resim. */
int owt_emu_logger_open_header(struct owt_emu *e, const char *path, const char *cmd_path,
                               const char *iface, unsigned out_flags, const char *header,
                               struct owt_emu_logger **out, struct owt_diag *d);
/* Drain what is left, flush, close, join. Returns the first write error or 0. NULL-safe. */
int owt_emu_logger_stop(struct owt_emu_logger **lg);

#endif
