/* emu_rx.c: the emulator's receive side (emu.h): every frame read is classified (unknown
 * id, length and CAN format, E2E CRC and alive counter, lock-step duplicates), its command
 * decoded, range-checked and latched for the next step boundary; SYNC requests and the
 * re-sent answer of lock-step (docs/bus.md 4.5). Nothing here allocates, prints or blocks. */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "emu_impl.h"

/* ---- RX ---- */

static void set_cmd(struct owt_sim_cmd *c, uint32_t *flags, int which, double v)
{
    switch (which) {
    case C_PITCH0:
    case C_PITCH1:
    case C_PITCH2:
        c->pitch_cmd_rad[which - C_PITCH0] = v;
        *flags |= OWT_CMD_PITCH;
        break;
    case C_PITCH_ALL:
        c->pitch_cmd_rad[0] = c->pitch_cmd_rad[1] = c->pitch_cmd_rad[2] = v;
        *flags |= OWT_CMD_PITCH;
        break;
    case C_DAMPER_FA:
    case C_DAMPER_SS:
        c->damper_force_N[which - C_DAMPER_FA] = v;
        *flags |= OWT_CMD_DAMPER;
        break;
    case C_GEN_TORQUE:
        c->gen_torque_Nm = v;
        *flags |= OWT_CMD_GEN_TORQUE;
        break;
    case C_YAW_RATE:
        c->yaw_rate_cmd_radps = v;
        *flags |= OWT_CMD_YAW_RATE;
        break;
    }
}

/* ---- lock-step: SYNC requests, duplicates and the stored answer (docs/bus.md 4.5) ---- */

enum { RX_NONE = 0, RX_STEP = 1, RX_RESEND = 2, RX_DEFER = 3, RX_NOT_READY = 4 };

/* A SYNC that asks for a new step (or repeats one that was deferred): step, unless the
 * receive queue dropped frames since the previous SYNC -- one of them may have been a command
 * of this step, and stepping without it would make the run depend on the loss. Then the SYNC
 * is deferred: the master re-sends the step's frames and the SYNC after its timeout. */
static int sync_request(struct owt_emu *e)
{
    uint64_t mark = owt_bus_rx_drop_mark(e->bus);
    int lost = mark != e->sync_drop_mark;
    e->sync_drop_mark = mark;
    if (e->closing) {
        e->c.rx_sync_late++;
        return RX_NOT_READY;
    }
    e->last_sync_ns = e->turn_ns;
    if (e->p.mode == OWT_EMU_LOCKSTEP && lost) {
        e->c.rx_sync_deferred++;
        e->sync_stepped = 0;
        e->step_retries++;
        return RX_DEFER;
    }
    e->c.rx_sync++;
    e->sync_seen = e->sync_stepped = 1;
    e->step_retries = 0;
    return RX_STEP;
}

/* The same SYNC again (same counter, same bytes, so the same sequence number). */
static int sync_duplicate(struct owt_emu *e)
{
    if (!e->sync_stepped || e->closing)
        return sync_request(e);
    e->sync_drop_mark = owt_bus_rx_drop_mark(e->bus);
    e->last_sync_ns = e->turn_ns;
    e->c.rx_sync_dup++;
    e->step_retries++;
    return RX_RESEND;
}

/* The last step's answer again, byte for byte (same counters: a receiver that has a frame
 * already recognises the copy), without frame faults. The model does not advance. */
static int resend_answer(struct owt_emu *e)
{
    int rc = 0;
    for (size_t i = 0; rc == 0 && i < e->nanswer; i++) {
        rc = emu_send_frame(e, &e->answer[i]);
        e->c.tx_resent++;
    }
    int frc = emu_tx_flush(e);
    return rc < 0 ? rc : frc;
}

static int same_as_last(const struct emu_msg *em, const struct frame *f)
{
    return em->last_len == f->len && !memcmp(em->last_data, f->data, f->len);
}

static void keep_last(struct emu_msg *em, const struct frame *f)
{
    em->last_len = f->len;
    memcpy(em->last_data, f->data, f->len);
}

/* The rx message of frame f once its id, length, CAN format and E2E protection are good;
 * NULL (counted, *act set) otherwise. A lock-step re-send is recognised here: *act is then
 * the duplicate's action. */
static struct emu_msg *rx_checked(struct owt_emu *e, const struct frame *f, int *act)
{
    *act = RX_NONE;
    struct emu_msg *em = NULL;
    if (!(f->id & FRAME_RTR))
        for (size_t i = 0; i < e->nrx; i++)
            if (e->rx[i].m->id == f->id) {
                em = &e->rx[i];
                break;
            }
    if (!em) {
        e->c.rx_unknown++;
        e->events |= OWT_EMU_F_REJECTED;
        return NULL;
    }
    /* the DBC's length and CAN format: a CAN FD frame on a classic message (or a classic
     * frame on an FD one) is rejected as a length error */
    if (f->len != em->m->size_B || !(f->flags & FRAME_FD) != !em->m->is_fd) {
        e->c.rx_bad_len++;
        e->events |= OWT_EMU_F_REJECTED;
        return NULL;
    }
    if (!em->has_e2e)
        return em;
    uint8_t ctr;
    if (owt_e2e_verify(&em->e2e, f->data, f->len, &ctr) < 0) {
        e->c.rx_bad_crc++;
        em->crc_run++;
        e->events |= OWT_EMU_F_REJECTED;
        return NULL;
    }
    /* frames lost to bad CRCs carried counters: the first good frame after them is accepted
     * (resynchronisation), not rejected for its jump */
    enum owt_e2e_status st = owt_e2e_rx_check_gap(&em->rx, ctr, em->crc_run, NULL);
    if (st != OWT_E2E_REPEATED)
        em->crc_run = 0;
    if (st == OWT_E2E_REPEATED && e->p.mode == OWT_EMU_LOCKSTEP && same_as_last(em, f)) {
        /* a re-sent frame (the master retried a step): recognised, never applied twice */
        if (em->role == ROLE_SYNC)
            *act = sync_duplicate(e);
        else
            e->c.rx_duplicates++;
        return NULL;
    }
    if (st == OWT_E2E_REPEATED || st == OWT_E2E_WRONG) {
        e->c.rx_bad_counter++;
        e->events |= OWT_EMU_F_REJECTED;
        return NULL;
    }
    return em;
}

/* The controller's heartbeat: its state, supervised from now on. */
static void heartbeat_rx(struct owt_emu *e, struct emu_msg *em, const struct frame *f)
{
    double hs = OWT_WIRE_HB_RUNNING;
    if (em->state_sig && owt_dbc_decode(em->m, em->state_sig, f->data, f->len, &hs) < 0)
        hs = -1;
    if (!(hs >= OWT_WIRE_HB_INIT && hs <= OWT_WIRE_HB_FAULT)) {
        e->c.rx_bad_mode++; /* a state outside the table: not a heartbeat */
        e->events |= OWT_EMU_F_REJECTED;
        return;
    }
    e->hb_state = (int)hs;
    keep_last(em, f);
    e->c.rx_heartbeat++;
    e->have_hb = 1;
    e->last_hb_step = e->step;
}

/* Decode every mapped signal of a command frame into val[] (SI), range-checked: 0, or -1
 * when the frame is rejected (counted). The frame is taken whole or not at all. */
static int decode_command(struct owt_emu *e, const struct emu_msg *em, const struct frame *f,
                          double *val, uint32_t *have)
{
    int clamped = 0;
    *have = 0;
    for (size_t i = 0; i < em->nsig; i++) {
        const struct emu_sig *es = &em->sig[i];
        double phys;
        if (owt_dbc_decode(em->m, es->sig, f->data, f->len, &phys) < 0 || !isfinite(phys)) {
            e->c.rx_nonfinite++;
            e->events |= OWT_EMU_F_NONFINITE;
            return -1;
        }
        double v = phys / es->k;
        int is_mode = es->q == C_PITCH_MODE || es->q == C_DAMPER_MODE || es->q == C_GEN_ENABLE;
        if (v < es->lo || v > es->hi) {
            /* a mode outside its table is never guessed at: always rejected, as a bad frame */
            if (is_mode) {
                e->c.rx_bad_mode++;
                e->events |= OWT_EMU_F_REJECTED;
                return -1;
            }
            if (e->p.range_policy == OWT_EMU_REJECT) {
                e->c.rx_range_rejected++;
                e->events |= OWT_EMU_F_CLAMPED;
                return -1;
            }
            v = v < es->lo ? es->lo : es->hi;
            clamped = 1;
        }
        val[es->q] = v;
        *have |= 1u << es->q;
    }
    if (clamped) {
        e->c.rx_range_clamped++;
        e->events |= OWT_EMU_F_CLAMPED;
    }
    return 0;
}

/* A decoded command latched for the next step boundary (e->pending, e->pending_flags). */
static void latch_command(struct owt_emu *e, struct emu_msg *em, const struct frame *f,
                          const double *val, uint32_t have)
{
#define HAVE(c) (have & (1u << (c)))
    struct owt_sim_cmd *pc = &e->pending;
    uint32_t flags = 0;
    if (HAVE(C_PITCH_MODE) && val[C_PITCH_MODE] < 0.5) { /* collective: blade 1 for all */
        if (HAVE(C_PITCH0))
            set_cmd(pc, &flags, C_PITCH_ALL, val[C_PITCH0]);
    } else {
        for (int c = C_PITCH0; c <= C_PITCH2; c++)
            if (HAVE(c))
                set_cmd(pc, &flags, c, val[c]);
    }
    if (HAVE(C_PITCH_ALL))
        set_cmd(pc, &flags, C_PITCH_ALL, val[C_PITCH_ALL]);
    int dmode = HAVE(C_DAMPER_MODE) ? (int)lround(val[C_DAMPER_MODE]) : DAMPER_FORCE;
    if (dmode == DAMPER_FORCE) {
        if (HAVE(C_DAMPER_FA))
            set_cmd(pc, &flags, C_DAMPER_FA, val[C_DAMPER_FA]);
        if (HAVE(C_DAMPER_SS))
            set_cmd(pc, &flags, C_DAMPER_SS, val[C_DAMPER_SS]);
        if (HAVE(C_DAMPER_FA) || HAVE(C_DAMPER_SS))
            e->pending_damper_mode = DAMPER_FORCE;
    } else if (dmode == DAMPER_OFF || dmode == DAMPER_PASSIVE) {
        e->pending_damper_mode = dmode;
        e->pending_passive_Nspm = HAVE(C_DAMPER_DAMP) ? val[C_DAMPER_DAMP] : 0.0;
        set_cmd(pc, &flags, C_DAMPER_FA, 0.0); /* passive: recomputed every step */
        set_cmd(pc, &flags, C_DAMPER_SS, 0.0);
    }
    if (HAVE(C_GEN_ENABLE) && val[C_GEN_ENABLE] < 0.5)
        flags |= OWT_CMD_GEN_TORQUE_INTERNAL; /* Enable = 0: the plant's own torque law */
    else if (HAVE(C_GEN_TORQUE))
        set_cmd(pc, &flags, C_GEN_TORQUE, val[C_GEN_TORQUE]);
    if (HAVE(C_YAW_RATE))
        set_cmd(pc, &flags, C_YAW_RATE, val[C_YAW_RATE]);
#undef HAVE
    keep_last(em, f);
    if (flags & OWT_CMD_GEN_TORQUE) /* the later of two torque frames in one tick wins */
        e->pending_flags &= ~OWT_CMD_GEN_TORQUE_INTERNAL;
    if (flags & OWT_CMD_GEN_TORQUE_INTERNAL)
        e->pending_flags &= ~OWT_CMD_GEN_TORQUE;
    e->pending_flags |= flags;
    e->c.rx_commands++;
    e->have_valid = 1;
    e->last_valid_step = e->step;
}

/* Validate one received frame; latch its command. Returns RX_STEP for a SYNC that runs a
 * step, RX_RESEND for a duplicate SYNC (the caller re-sends the answer), RX_DEFER for a SYNC
 * not taken, else RX_NONE. */
static int classify_rx(struct owt_emu *e, const struct frame *f)
{
    e->c.rx_frames++;
    if (f->id & FRAME_ERR) {
        e->c.rx_err_frames++;
        return RX_NONE;
    }
    int act;
    struct emu_msg *em = rx_checked(e, f, &act);
    if (!em)
        return act;
    if (em->role == ROLE_SYNC) {
        keep_last(em, f);
        return sync_request(e);
    }
    if (em->role == ROLE_HEARTBEAT) {
        heartbeat_rx(e, em, f);
        return RX_NONE;
    }
    double val[C_COUNT];
    uint32_t have;
    if (decode_command(e, em, f, val, &have) == 0)
        latch_command(e, em, f, val, have);
    return RX_NONE;
}

/* One frame: classified, logged (in arrival order, before any frame it causes), acted on.
 * Returns 1 when it is a SYNC that runs a step now, 0 otherwise, or a fatal bus error. */
static int handle_rx(struct owt_emu *e, const struct frame *f)
{
    int act = classify_rx(e, f);
    emu_log_push(e, act == RX_DEFER ? OWT_EMU_REC_RX_DEFERRED : OWT_EMU_REC_RX, f, NULL);
    if (act == RX_RESEND)
        return resend_answer(e);
    if (act == RX_NOT_READY) /* a SYNC it will not step for: its state at once, not silence */
        return owt_emu_announce(e);
    return act == RX_STEP;
}

/* Read frames until the queue is empty, max frames were read, the clock passed end_ns
 * (0: no time bound) or -- with stop_at_sync -- a SYNC runs a step. Returns 1 for that SYNC,
 * 0 otherwise, or a fatal bus error. The clock is read only before a read that asks the
 * kernel again (the bus's read-ahead used up, its queue not known to be empty), never before
 * the first: the caller's turn began before end_ns. */
int emu_drain(struct owt_emu *e, uint32_t max, int64_t end_ns, int stop_at_sync)
{
    for (uint32_t i = 0; max == 0 || i < max; i++) {
        if (end_ns && i > 0 && owt_bus_rx_pending(e->bus) == 0 && !owt_bus_rx_drained(e->bus) &&
            owt_rt_now_ns() >= end_ns) {
            e->c.rx_budget_stops++; /* the rest waits for the next tick (or is dropped) */
            return 0;
        }
        struct frame f;
        int rc = owt_bus_recv(e->bus, &f);
        if (rc == -EAGAIN)
            return 0;
        if (rc == OWT_E_BUSDOWN)
            return rc;
        if (rc < 0) {
            e->c.rx_bus_errors++;
            if (rc == OWT_E_BADFRAME) { /* read, but not a frame: counted as read and rejected */
                e->c.rx_frames++;
                e->c.rx_bad_len++;
                e->events |= OWT_EMU_F_REJECTED;
                continue;
            }
            return 0;
        }
        rc = handle_rx(e, &f);
        if (rc < 0)
            return rc;
        if (rc && stop_at_sync)
            return 1;
    }
    return 0;
}