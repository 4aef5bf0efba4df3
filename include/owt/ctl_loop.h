/* ctl_loop.h: the closed loop in one process: the emulator runtime (owt/emu.h) with its plant
 * on one endpoint of the loop backend (owt/bus.h), a controller on the other, stepped in
 * lock-step exactly as `owt-ctl --lockstep` steps `owt-hil run --lockstep` over SocketCAN.
 *
 * Per step k the controller side does what owt-ctl's lock-step loop does, frame for frame
 * and in the same order: begin the step, send SYNC(k) (after the commands of step k-1,
 * already sent), let the emulator take its frames (commands latched, the SYNC runs one plant
 * step and sends the step's due frames), read the answer through owt_ctl_link until it is
 * complete, run the law on the decoded inputs, send the command frames and, every hb_every
 * steps (the DBC cycle of CtlHeartbeat over dt), the heartbeat. Every value crosses the
 * loop as an encoded CAN frame (DBC scaling, E2E counter and CRC), so the plant sees the
 * same quantised commands, and the controller the same quantised measurements, as over a
 * bus: a run equals a vcan lock-step run bit for bit. Nothing depends on time.
 *
 * The law is a hook (struct owt_ctl_law): the reference law of owt/ctl.h
 * (owt_ctl_loop_law_ref), or any other controller with the same inputs and outputs (a
 * DISCON library host, issue 16). Create/free allocate; owt_ctl_loop_step() is RT-safe
 * when the law's step is. */
#ifndef OWT_CTL_LOOP_H
#define OWT_CTL_LOOP_H

#include <stddef.h>
#include <stdint.h>

#include "owt/ctl.h"
#include "owt/emu.h"
#include "owt/err.h"

struct owt_dbc;
struct owt_cfg_node;
struct frame;

/* A controller: one step from the decoded inputs to the commands. Returns 0, or a negative
 * code that stops the loop (returned by owt_ctl_loop_step). */
struct owt_ctl_law {
    void *ctx;
    int (*step)(void *ctx, const struct owt_ctl_in *in, struct owt_ctl_out *out);
};

/* The reference law (owt_ctl_step) on an initialised struct owt_ctl (borrowed). */
void owt_ctl_loop_law_ref(struct owt_ctl *c, struct owt_ctl_law *law);

/* A controller with its own view of the matrix (a DISCON host, owt/discon.h) in place of
 * owt_ctl_link and a law: per step the loop sends the SYNC sync() gives, hands every answer
 * frame to rx() (1: the answer is complete), then sends the frames step() gives: the
 * commands first (*n_cmd of them), then the heartbeat. step() returns their count (<= max)
 * or a negative code that stops the loop. */
struct owt_ctl_peer {
    void *ctx;
    int (*sync)(void *ctx, unsigned long long step, struct frame *f);
    int (*rx)(void *ctx, const struct frame *f);
    int (*step)(void *ctx, struct frame *fr, size_t max, size_t *n_cmd);
};

struct owt_ctl_loop_setup {
    const struct owt_dbc *dbc;            /* borrowed; outlives the loop */
    const struct owt_cfg_node *busmap;    /* the mapping document's root; read at create */
    const struct owt_cfg_node *constants; /* ctl.constants (may be NULL) */
    const struct owt_plant *plant;        /* borrowed */
    struct owt_emu_params params;         /* mode is forced to OWT_EMU_LOCKSTEP */
    struct owt_ctl_law law;               /* law.step NULL: no controller (no frames sent) */
    /* NULL or "": the loop backend's pair. Else a SocketCAN interface (e.g. "vcan0"): the
     * emulator and the controller on two CAN_RAW endpoints of it, in the same order and
     * with the same frames (owt-hil test --bus). Each step then waits (poll, at most
     * wait_s, 0: 5 s) until every frame one side sent has reached the other: the frames
     * are counted, so the result does not depend on timing; nothing else may send on the
     * interface. A wait that runs out returns -ETIMEDOUT. */
    const char *iface;
    double wait_s;
    /* peer.sync non-NULL: this controller instead of law (the loop's own link decodes
     * nothing for it) */
    struct owt_ctl_peer peer;
    /* 1 (with iface): the controller is another program on iface, the lock-step master
     * (owt-ctl --lockstep, a firmware): the emulator sits on the loop backend behind a
     * gateway to iface that forwards both directions, frame by frame in arrival order, and
     * applies owt_ctl_loop_set_tx/_set_corrupt to the controller's command and heartbeat
     * frames. A step waits (poll) for the controller's SYNC: first_wait_s (0: 60 s) for the
     * first, wait_s after; -ETIMEDOUT when it does not come. law and peer are unused. */
    int external;
    double first_wait_s;
};

struct owt_ctl_loop;

/* Build the loop-backend pair, the emulator and the controller's link. Errors of the
 * mapping name its file and line (OWT_E_CONFIG). */
int owt_ctl_loop_create(const struct owt_ctl_loop_setup *s, struct owt_ctl_loop **out,
                        struct owt_diag *d);
void owt_ctl_loop_free(struct owt_ctl_loop **l); /* NULL-safe, clears *l */

/* One lock-step step (see top). 0, OWT_E_PROTO when the emulator did not run exactly one
 * step or its answer was incomplete, the emulator's error (the plant failed or diverged:
 * owt_emu_stop_reason), or the law's error. */
int owt_ctl_loop_step(struct owt_ctl_loop *l);
/* After the last step: the emulator reads what is still queued (owt_emu_finish). */
int owt_ctl_loop_finish(struct owt_ctl_loop *l);

/* Test procedures (owt-hil test): from the next step on, deliver (1) or withhold (0) the
 * command frames and the heartbeat (the SYNC is always delivered). Both are delivered after
 * create. They are withheld between the controller and the emulator, as a gateway would:
 * the controller builds them (its E2E alive counters advance) and they never arrive, so an
 * in-process controller and an external one (setup external) behave the same. */
void owt_ctl_loop_set_tx(struct owt_ctl_loop *l, int commands, int heartbeat);
/* Test procedures: from the next step on, send the command frames / the heartbeat with a
 * wrong CRC (1: the emulator rejects them) or intact (0). */
void owt_ctl_loop_set_corrupt(struct owt_ctl_loop *l, int commands, int heartbeat);

struct owt_emu *owt_ctl_loop_emu(struct owt_ctl_loop *l);
const struct owt_ctl_link *owt_ctl_loop_link(const struct owt_ctl_loop *l);
/* The last step's law output (zeroed before the first step). */
const struct owt_ctl_out *owt_ctl_loop_out(const struct owt_ctl_loop *l);

#endif
