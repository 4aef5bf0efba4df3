/* emu.c: the emulator loop (emu.h): RX validation and command latching, watchdog, plant
 * step, sensor and frame faults, periodic TX, run modes. After owt_emu_create() nothing here
 * allocates, prints or blocks (the lock-step poll() is the only wait, and it is the mode's
 * purpose: waiting for SYNC). */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "emu_impl.h"
#include "owt/cfg.h"

size_t emu_output_offset(int q);

/* ---- start-up ---- */

int owt_emu_create(const struct owt_emu_setup *s, struct owt_emu **out, struct owt_diag *d)
{
    *out = NULL;
    const struct owt_emu_params *p = &s->params;
    if (!s->dbc || !s->busmap || !s->bus || !s->plant || !s->plant->step)
        return owt_diag_set(d, OWT_E_CONFIG, "emu", 0, "missing DBC, mapping, bus or plant");
    if (fabs(p->period_s - s->plant->dt_s) > 1e-9 * s->plant->dt_s)
        return owt_diag_set(d, OWT_E_CONFIG, "emu", 0,
                            "period %g s differs from the plant's step %g s", p->period_s,
                            s->plant->dt_s);
    if (p->watchdog_timeout_s <= 0 || p->period_s <= 0 || !(p->rx_budget_fraction > 0) ||
        p->rx_budget_fraction > 1 || p->lockstep_retries < 1 || !(p->lockstep_timeout_s > 0))
        return owt_diag_set(d, OWT_E_CONFIG, "emu", 0, "bad run parameters");
    uint32_t ring = p->log_ring_len ? p->log_ring_len : 8192;
    if (ring & (ring - 1))
        return owt_diag_set(d, OWT_E_CONFIG, "emu", 0, "log ring length %u is not a power of two",
                            ring);
    struct owt_emu *e = calloc(1, sizeof *e);
    if (!e)
        return owt_diag_set(d, OWT_E_NOMEM, "emu", 0, "out of memory");
    e->ring = calloc(ring, sizeof *e->ring);
    if (!e->ring) {
        free(e);
        return owt_diag_set(d, OWT_E_NOMEM, "emu", 0, "out of memory");
    }
    e->ring_mask = ring - 1;
    e->p = *p;
    e->dbc = s->dbc;
    e->bus = s->bus;
    e->plant = s->plant;
    e->period_ns = llround(p->period_s * 1e9);
    e->watchdog_steps = (uint64_t)ceil(p->watchdog_timeout_s / p->period_s - 1e-9);
    if (e->watchdog_steps < 1)
        e->watchdog_steps = 1;
    e->rng = p->seed ? p->seed : 0x9E3779B97F4A7C15ull;
    e->pending_damper_mode = -1;
    e->torque_internal = 1;
    int rc = emu_build_tables(e, s->busmap, d);
    if (rc < 0) {
        owt_emu_free(&e);
        return rc;
    }
    for (size_t i = 0; i < e->ntx; i++) {
        e->tx[i].status_only = 1;
        for (size_t k = 0; k < e->tx[i].nsig; k++)
            e->tx[i].status_only &= e->tx[i].sig[k].q >= Q_ST_T_S;
    }
    struct timespec rt, mono;
    clock_gettime(CLOCK_REALTIME, &rt);
    clock_gettime(CLOCK_MONOTONIC, &mono);
    e->real_minus_mono_ns =
        ((int64_t)rt.tv_sec - mono.tv_sec) * 1000000000 + (rt.tv_nsec - mono.tv_nsec);
    /* touch everything the loop uses before it runs (page faults now, not in the loop) */
    memset(e->ring, 0, (size_t)ring * sizeof *e->ring);
    *out = e;
    return 0;
}

void owt_emu_free(struct owt_emu **pe)
{
    if (!pe || !*pe)
        return;
    free((*pe)->ring);
    free(*pe);
    *pe = NULL;
}

/* ---- helpers (RT-safe) ---- */

static uint64_t rng_next(struct owt_emu *e)
{
    /* xorshift64* (Vigna 2016): seeded, reproducible, no state outside the emulator */
    uint64_t x = e->rng;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    e->rng = x;
    return x * 0x2545F4914F6CDD1Dull;
}

static double rng_uniform(struct owt_emu *e) /* (0, 1) */
{
    return ((double)(rng_next(e) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

static double rng_gauss(struct owt_emu *e) /* Box-Muller, one value per call */
{
    double u1 = rng_uniform(e), u2 = rng_uniform(e);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

void emu_log_push(struct owt_emu *e, int kind, const struct frame *f, const struct owt_sim_cmd *c)
{
    if (!atomic_load_explicit(&e->log_enabled, memory_order_relaxed))
        return;
    uint64_t head = atomic_load_explicit(&e->ring_head, memory_order_relaxed);
    uint64_t tail = atomic_load_explicit(&e->ring_tail, memory_order_acquire);
    if (head - tail > e->ring_mask) {
        e->c.log_dropped++;
        return;
    }
    struct owt_emu_rec *r = &e->ring[head & e->ring_mask];
    r->kind = (uint8_t)kind;
    r->step = e->step;
    r->t_ns = e->log_t_ns;
    if (f)
        r->f = *f;
    if (c)
        r->cmd = *c;
    atomic_store_explicit(&e->ring_head, head + 1, memory_order_release);
}

size_t owt_emu_log_drain(struct owt_emu *e, struct owt_emu_rec *out, size_t max)
{
    uint64_t tail = atomic_load_explicit(&e->ring_tail, memory_order_relaxed);
    uint64_t head = atomic_load_explicit(&e->ring_head, memory_order_acquire);
    size_t n = 0;
    while (tail != head && n < max)
        out[n++] = e->ring[tail++ & e->ring_mask];
    atomic_store_explicit(&e->ring_tail, tail, memory_order_release);
    return n;
}

static uint64_t rejected(const struct owt_emu *e)
{
    return e->c.rx_unknown + e->c.rx_bad_len + e->c.rx_bad_crc + e->c.rx_bad_counter +
           e->c.rx_range_rejected + e->c.rx_nonfinite + e->c.rx_bad_mode;
}

static uint32_t state_flags(const struct owt_emu *e)
{
    return (e->safe ? OWT_EMU_F_WATCHDOG : 0) | (e->p.n_faults ? OWT_EMU_F_FAULT_INJ : 0) |
           (e->p.status_bits & (OWT_EMU_F_DAMPER_INERT | OWT_EMU_F_TORQUE_INERT));
}

static double qval(const struct owt_emu *e, int q)
{
    if (q < Q_ST_T_S) {
        double v;
        memcpy(&v, (const char *)&e->out + emu_output_offset(q), sizeof v);
        return v;
    }
    switch (q) {
    /* the state the frames carry is the one after answer_steps steps, at that time */
    case Q_ST_T_S:
        return (double)e->answer_steps * e->p.period_s;
    case Q_ST_STEP:
        return (double)(e->answer_steps & 0xFFFFFFFFu); /* wraps at 2^32 */
    case Q_ST_MODE:                                     /* EmuStatus_Mode (owt/wire.h) */
        return e->safe                         ? (double)OWT_WIRE_EMU_SAFE
               : e->p.mode == OWT_EMU_REALTIME ? (double)OWT_WIRE_EMU_REALTIME
               : e->p.mode == OWT_EMU_LOCKSTEP ? (double)OWT_WIRE_EMU_LOCKSTEP
                                               : (double)OWT_WIRE_EMU_AFAP;
    case Q_ST_DAMPER_MODE:
        return e->safe ? (double)DAMPER_SAFE : (double)e->damper_mode;
    case Q_ST_RX_BAD_CRC:
        return (double)e->c.rx_bad_crc;
    case Q_ST_RX_BAD_COUNTER:
        return (double)e->c.rx_bad_counter;
    case Q_ST_RX_BAD_LEN:
        return (double)e->c.rx_bad_len;
    case Q_ST_RX_CLAMPED:
        return (double)(e->c.rx_range_clamped + e->c.rx_range_rejected + e->c.rx_nonfinite);
    case Q_ST_FLAGS:
        return (double)(state_flags(e) | e->events);
    case Q_ST_OVERRUNS:
        return (double)e->c.overruns;
    case Q_ST_RX_REJECTED:
        return (double)rejected(e);
    case Q_ST_RX_UNKNOWN:
        return (double)e->c.rx_unknown;
    case Q_ST_TX_FULL:
        return (double)e->c.tx_full;
    case Q_ST_WATCHDOG:
        return e->safe ? 1.0 : 0.0;
    case Q_ST_LATE_MAX_US:
        return (double)e->hist.max_ns * 1e-3;
    case Q_ST_CMD_APPLIED:
        return (double)e->c.cmd_applied;
    /* the receive figure (docs/bus.md 4.7): kernel drops as of the last frame read */
    case Q_ST_RX_KERNEL_DROPPED:
        return (double)owt_bus_stats(e->bus)->rx_dropped;
    case Q_ST_RX_READ:
        return (double)e->c.rx_frames;
    case Q_ST_RX_REPEATS:
        return (double)(e->c.rx_duplicates + e->c.rx_sync_dup + e->c.rx_sync_deferred);
    case Q_ST_EMU_STATE: /* EmuHeartbeat_State (owt/wire.h) */
        return e->stopped || e->closing ? (double)OWT_WIRE_EMU_STOPPED
               : e->safe                ? (double)OWT_WIRE_EMU_SAFESTATE
               : e->answer_steps == 0   ? (double)OWT_WIRE_EMU_READY
                                        : (double)OWT_WIRE_EMU_RUNNING;
    case Q_ST_MATRIX_VERSION:
        return e->matrix_version;
    }
    return 0;
}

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
    e->last_sync_ns = owt_rt_now_ns();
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
    e->last_sync_ns = owt_rt_now_ns();
    e->c.rx_sync_dup++;
    e->step_retries++;
    return RX_RESEND;
}

static int send_frame(struct owt_emu *e, const struct frame *f);
static void publish_snapshot(struct owt_emu *e);

/* The last step's answer again, byte for byte (same counters: a receiver that has a frame
 * already recognises the copy), without frame faults. The model does not advance. */
static int resend_answer(struct owt_emu *e)
{
    int rc = 0;
    for (size_t i = 0; rc == 0 && i < e->nanswer; i++) {
        rc = send_frame(e, &e->answer[i]);
        e->c.tx_resent++;
    }
    return rc;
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
        return RX_NONE;
    }
    /* the DBC's length and CAN format: a CAN FD frame on a classic message (or a classic
     * frame on an FD one) is rejected as a length error */
    if (f->len != em->m->size_B || !(f->flags & FRAME_FD) != !em->m->is_fd) {
        e->c.rx_bad_len++;
        e->events |= OWT_EMU_F_REJECTED;
        return RX_NONE;
    }
    if (em->has_e2e) {
        uint8_t ctr;
        if (owt_e2e_verify(&em->e2e, f->data, f->len, &ctr) < 0) {
            e->c.rx_bad_crc++;
            em->crc_run++;
            e->events |= OWT_EMU_F_REJECTED;
            return RX_NONE;
        }
        /* frames lost to bad CRCs carried counters: the first good frame after them is
         * accepted (resynchronisation), not rejected for its jump */
        enum owt_e2e_status st = owt_e2e_rx_check_gap(&em->rx, ctr, em->crc_run, NULL);
        if (st != OWT_E2E_REPEATED)
            em->crc_run = 0;
        if (st == OWT_E2E_REPEATED && e->p.mode == OWT_EMU_LOCKSTEP && same_as_last(em, f)) {
            /* a re-sent frame (the master retried a step): recognised, never applied twice */
            if (em->role == ROLE_SYNC)
                return sync_duplicate(e);
            e->c.rx_duplicates++;
            return RX_NONE;
        }
        if (st == OWT_E2E_REPEATED || st == OWT_E2E_WRONG) {
            e->c.rx_bad_counter++;
            e->events |= OWT_EMU_F_REJECTED;
            return RX_NONE;
        }
    }
    if (em->role == ROLE_SYNC) {
        keep_last(em, f);
        return sync_request(e);
    }
    if (em->role == ROLE_HEARTBEAT) {
        double hs = OWT_WIRE_HB_RUNNING;
        if (em->state_sig && owt_dbc_decode(em->m, em->state_sig, f->data, f->len, &hs) < 0)
            hs = -1;
        if (!(hs >= OWT_WIRE_HB_INIT && hs <= OWT_WIRE_HB_FAULT)) {
            e->c.rx_bad_mode++; /* a state outside the table: not a heartbeat */
            e->events |= OWT_EMU_F_REJECTED;
            return RX_NONE;
        }
        e->hb_state = (int)hs;
        keep_last(em, f);
        e->c.rx_heartbeat++;
        e->have_hb = 1;
        e->last_hb_step = e->step;
        return RX_NONE;
    }
    /* decode every mapped signal first; the frame is taken whole or not at all */
    double val[C_COUNT];
    uint32_t have = 0;
    int clamped = 0;
    for (size_t i = 0; i < em->nsig; i++) {
        const struct emu_sig *es = &em->sig[i];
        double phys;
        if (owt_dbc_decode(em->m, es->sig, f->data, f->len, &phys) < 0 || !isfinite(phys)) {
            e->c.rx_nonfinite++;
            e->events |= OWT_EMU_F_NONFINITE;
            return RX_NONE;
        }
        double v = phys / es->k;
        int is_mode = es->q == C_PITCH_MODE || es->q == C_DAMPER_MODE || es->q == C_GEN_ENABLE;
        if (v < es->lo || v > es->hi) {
            /* a mode outside its table is never guessed at: always rejected, as a bad frame */
            if (is_mode) {
                e->c.rx_bad_mode++;
                e->events |= OWT_EMU_F_REJECTED;
                return RX_NONE;
            }
            if (e->p.range_policy == OWT_EMU_REJECT) {
                e->c.rx_range_rejected++;
                e->events |= OWT_EMU_F_CLAMPED;
                return RX_NONE;
            }
            v = v < es->lo ? es->lo : es->hi;
            clamped = 1;
        }
        val[es->q] = v;
        have |= 1u << es->q;
    }
    if (clamped) {
        e->c.rx_range_clamped++;
        e->events |= OWT_EMU_F_CLAMPED;
    }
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
 * 0 otherwise, or a fatal bus error. */
static int drain(struct owt_emu *e, uint32_t max, int64_t end_ns, int stop_at_sync)
{
    for (uint32_t i = 0; max == 0 || i < max; i++) {
        if (end_ns && owt_rt_now_ns() >= end_ns) {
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

/* ---- TX ---- */

static int send_frame(struct owt_emu *e, const struct frame *f)
{
    int rc = owt_bus_send(e->bus, f);
    if (rc == 0) {
        e->c.tx_frames++;
        emu_log_push(e, OWT_EMU_REC_TX, f, NULL);
        return 0;
    }
    if (rc == -ENOBUFS || rc == -EAGAIN) {
        e->c.tx_full++;
        e->events |= OWT_EMU_F_TXFULL;
        return 0;
    }
    if (rc == OWT_E_BUSDOWN)
        return rc;
    e->c.tx_errors++;
    return 0;
}

static int fault_active(const struct owt_emu_fault *f, uint64_t step)
{
    return step >= f->from_step && step <= f->until_step;
}

int owt_emu_fault_window(struct owt_emu *e, size_t i, uint64_t from_step, uint64_t until_step)
{
    if (!e || i >= e->p.n_faults)
        return OWT_E_RANGE;
    e->p.faults[i].from_step = from_step;
    e->p.faults[i].until_step = until_step;
    e->frozen_have[i] = 0; /* a freeze started again holds the value of its new start */
    return 0;
}

static int fault_hits(struct owt_emu *e, struct emu_msg *em, size_t i)
{
    const struct owt_emu_fault *f = &e->p.faults[i];
    if (f->prob > 0)
        return rng_uniform(e) < f->prob;
    return ++em->fault_seen[i] % f->every == 0;
}

/* An angle of a full turn into [min, min + turn), then onto the nearer end of the signal's
 * range when it lies in the gap between max and a full turn (359.99..360 deg is 0). */
static double wrap_turn(const struct emu_sig *es, double v)
{
    double lo = es->sig->min, hi = es->sig->max;
    v = lo + fmod(v - lo, es->turn);
    if (v < lo)
        v += es->turn;
    if (v > hi)
        v = v - hi < lo + es->turn - v ? hi : lo;
    return v;
}

static void count_saturation(struct owt_emu *e, struct emu_msg *em, size_t i)
{
    struct emu_sig *es = &em->sig[i];
    double v = qval(e, es->q);
    e->c.tx_saturated++;
    e->events |= OWT_EMU_F_SATURATED;
    if (es->sat_count++ == 0) {
        es->sat_first_step = e->step;
        es->sat_first_v = es->sat_lo_v = es->sat_hi_v = v;
        uint32_t n = atomic_load_explicit(&e->nsat, memory_order_relaxed);
        if (n < EMU_MAX_SAT) {
            e->sat_order[n] = (uint16_t)(((size_t)(em - e->tx) << 8) | i);
            atomic_store_explicit(&e->nsat, n + 1, memory_order_release);
        }
        return;
    }
    if (v < es->sat_lo_v)
        es->sat_lo_v = v;
    if (v > es->sat_hi_v)
        es->sat_hi_v = v;
}

static int tx_message(struct owt_emu *e, struct emu_msg *em)
{
    struct frame f;
    memset(&f, 0, sizeof f);
    f.id = em->m->id;
    f.len = em->m->size_B;
    if (em->m->is_fd)
        f.flags = (uint8_t)(FRAME_FD | (em->m->brs ? FRAME_BRS : 0));
    f.t_ns = e->log_t_ns;
    int has_flags = 0;
    int sat[EMU_MAX_SIG] = {0}; /* each set below; zeroed so no read can be undefined */
    for (size_t i = 0; i < em->nsig; i++) {
        const struct emu_sig *es = &em->sig[i];
        double v = qval(e, es->q) * es->k;
        if (es->turn > 0 && isfinite(v))
            v = wrap_turn(es, v);
        sat[i] = 0;
        if (owt_dbc_encode(es->sig, f.data, f.len, v, &sat[i]) < 0) {
            /* not finite: never on the bus as some other number; the message is withheld */
            e->events |= OWT_EMU_F_MODEL;
            e->c.tx_withheld++;
            return 0;
        }
        has_flags |= es->q == Q_ST_FLAGS;
    }
    if (has_flags)
        e->events = 0; /* latched events were reported in this frame */
    /* counted once the frame is certain to be built (a withheld one carries no value); one
     * in this very frame is reported by the next status frame */
    for (size_t i = 0; i < em->nsig; i++)
        if (sat[i] && em->sig[i].counts_sat)
            count_saturation(e, em, i);
    if (em->has_e2e) {
        owt_e2e_protect(&em->e2e, f.data, em->alive);
        em->alive = (uint8_t)((em->alive + 1) & 0x0F);
    }
    if (e->nanswer < EMU_MAX_ANSWER)
        e->answer[e->nanswer++] = f; /* as encoded: a re-send carries no frame fault */
    int drop = 0, repeat = 0;
    uint32_t delay = 0;
    for (size_t i = 0; em->fault_mask && i < e->p.n_faults; i++) {
        if (!(em->fault_mask & (1u << i)) || !fault_active(&e->p.faults[i], e->step))
            continue;
        if (!fault_hits(e, em, i))
            continue;
        switch (e->p.faults[i].kind) {
        case OWT_EMU_FAULT_DROP:
            drop = 1;
            break;
        case OWT_EMU_FAULT_REPEAT:
            repeat = 1;
            break;
        case OWT_EMU_FAULT_DELAY:
            delay = e->p.faults[i].delay_ticks;
            break;
        case OWT_EMU_FAULT_CORRUPT: {
            uint64_t r = rng_next(e);
            if (f.len) {
                f.data[(r >> 8) % f.len] ^= (uint8_t)(1u << (r & 7));
                e->c.fault_corrupted++;
            }
            break;
        }
        }
    }
    if (drop) {
        e->c.fault_dropped++;
        return 0;
    }
    if (delay) {
        if (e->ndelayed == EMU_MAX_DELAYED) {
            e->c.fault_delay_overflow++;
            return 0;
        }
        e->delayed[e->ndelayed].due_step = e->step + delay;
        e->delayed[e->ndelayed].f = f;
        e->ndelayed++;
        e->c.fault_delayed++;
        return 0;
    }
    int rc = send_frame(e, &f);
    if (rc == 0 && repeat) {
        e->c.fault_repeated++;
        rc = send_frame(e, &f);
    }
    return rc;
}

static int tx_delayed(struct owt_emu *e)
{
    size_t keep = 0;
    int rc = 0;
    for (size_t i = 0; i < e->ndelayed; i++) {
        if (e->delayed[i].due_step <= e->step && rc == 0) {
            e->delayed[i].f.t_ns = e->log_t_ns;
            rc = send_frame(e, &e->delayed[i].f);
        } else {
            e->delayed[keep++] = e->delayed[i];
        }
    }
    e->ndelayed = keep;
    return rc;
}

int owt_emu_announce(struct owt_emu *e)
{
    if (e->boot_idx < 0)
        return 0;
    if (e->p.mode == OWT_EMU_REALTIME)
        e->log_t_ns = owt_rt_now_ns() + e->real_minus_mono_ns;
    else
        e->log_t_ns = (int64_t)e->step * e->period_ns;
    size_t keep = e->nanswer; /* not part of a step's answer */
    int rc = tx_message(e, &e->tx[e->boot_idx]);
    e->nanswer = keep;
    e->booted = 1;
    return rc;
}

/* ---- the step ---- */

static void sensor_faults(struct owt_emu *e)
{
    for (size_t i = 0; i < e->p.n_faults; i++) {
        const struct owt_emu_fault *f = &e->p.faults[i];
        if (e->fault_q[i] < 0 || !fault_active(f, e->step))
            continue;
        /* the output is a double member at that offset: read and written through memcpy,
         * as qval() reads it, without a char * to double * cast */
        char *at = (char *)&e->out + emu_output_offset(e->fault_q[i]);
        double v;
        memcpy(&v, at, sizeof v);
        if (f->kind == OWT_EMU_FAULT_FREEZE) {
            if (!e->frozen_have[i]) {
                e->frozen[i] = v;
                e->frozen_have[i] = 1;
            }
            v = e->frozen[i];
        } else if (f->kind == OWT_EMU_FAULT_NOISE) {
            v += f->sigma * rng_gauss(e);
        } else if (f->kind == OWT_EMU_FAULT_BIAS) {
            v += f->value;
        }
        memcpy(at, &v, sizeof v);
    }
}

/* Every model output the TX table carries is finite. */
static int outputs_finite(const struct owt_emu *e)
{
    for (size_t i = 0; i < e->ntx; i++)
        for (size_t k = 0; k < e->tx[i].nsig; k++)
            if (e->tx[i].sig[k].q < Q_ST_T_S && !isfinite(qval(e, e->tx[i].sig[k].q)))
                return 0;
    return 1;
}

/* The status messages now, due or not (a final word before the run stops). */
static void send_status(struct owt_emu *e)
{
    e->nanswer = 0;
    for (size_t i = 0; i < e->ntx; i++)
        if (e->tx[i].status_only && tx_message(e, &e->tx[i]) < 0)
            break;
}

static int do_step(struct owt_emu *e)
{
    if (e->p.mode == OWT_EMU_REALTIME)
        e->log_t_ns = owt_rt_now_ns() + e->real_minus_mono_ns;
    else
        e->log_t_ns = (int64_t)e->step * e->period_ns;

    struct owt_sim_cmd sc = e->cmd;
    sc.flags = 0;
    /* heartbeat supervision starts with the first heartbeat (a controller without one is
     * supervised through its commands only) */
    int hb_stale = e->have_hb && e->step - e->last_hb_step >= e->watchdog_steps;
    /* a controller whose heartbeat says Init or Fault is not in control: safe state, its
     * commands are read and checked but not applied until it says Running or Degraded */
    int hb_off =
        e->have_hb && (e->hb_state == OWT_WIRE_HB_INIT || e->hb_state == OWT_WIRE_HB_FAULT);
    if (hb_off && e->pending_flags) {
        e->c.cmd_ignored++;
        e->pending = e->cmd;
        e->pending_flags = 0;
        e->pending_damper_mode = -1;
    }
    if (e->pending_flags && !hb_stale) {
        /* a valid command arrived since the last boundary: it takes effect now */
        uint32_t pf = e->pending_flags;
        if (pf & OWT_CMD_PITCH) {
            memcpy(e->cmd.pitch_cmd_rad, e->pending.pitch_cmd_rad, sizeof e->cmd.pitch_cmd_rad);
            e->have_pitch_cmd = 1;
        }
        if (pf & OWT_CMD_DAMPER)
            memcpy(e->cmd.damper_force_N, e->pending.damper_force_N, sizeof e->cmd.damper_force_N);
        if (pf & OWT_CMD_GEN_TORQUE) {
            e->cmd.gen_torque_Nm = e->pending.gen_torque_Nm;
            e->torque_internal = 0;
        }
        if (pf & OWT_CMD_GEN_TORQUE_INTERNAL)
            e->torque_internal = 1;
        if (pf & OWT_CMD_YAW_RATE)
            e->cmd.yaw_rate_cmd_radps = e->pending.yaw_rate_cmd_radps;
        if (e->pending_damper_mode >= 0) {
            e->damper_mode = e->pending_damper_mode;
            e->passive_Nspm = e->pending_passive_Nspm;
            e->pending_damper_mode = -1;
        }
        if (e->safe) {
            e->safe = 0;
            e->c.watchdog_clears++;
        }
        sc = e->cmd;
        sc.flags = pf;
        e->pending_flags = 0;
        e->pending = e->cmd;
        e->c.cmd_applied++;
        emu_log_push(e, OWT_EMU_REC_CMD, NULL, &sc);
    } else if (!e->safe &&
               (e->step - e->last_valid_step >= e->watchdog_steps || hb_stale || hb_off)) {
        e->safe = 1;
        if (hb_off && !hb_stale && e->step - e->last_valid_step < e->watchdog_steps)
            e->c.hb_trips++;
        else
            e->c.watchdog_trips++;
        e->cmd.damper_force_N[0] = e->cmd.damper_force_N[1] = 0;
        e->damper_mode = DAMPER_OFF;
        e->pending = e->cmd;
        e->pending_flags = 0;
        e->pending_damper_mode = -1;
    }
    if (e->safe) {
        /* safe state: damper off, pitch held at the last valid command (if any) */
        sc = e->cmd;
        sc.flags = OWT_CMD_DAMPER | (e->have_pitch_cmd ? OWT_CMD_PITCH : 0);
    } else if (e->damper_mode == DAMPER_PASSIVE) {
        /* passive dashpot on the previous step's stroke velocity (ctl.h convention) */
        e->cmd.damper_force_N[0] = -e->passive_Nspm * e->out.damper_vel_mps[0];
        e->cmd.damper_force_N[1] = -e->passive_Nspm * e->out.damper_vel_mps[1];
        memcpy(sc.damper_force_N, e->cmd.damper_force_N, sizeof sc.damper_force_N);
        sc.flags |= OWT_CMD_DAMPER;
    }
    e->applied = sc;
    e->prev_out = e->out;
    int rc = e->plant->step(e->plant->ctx, &sc, &e->out);
    if (rc < 0) {
        /* the plant failed (diverged, solver): as a non-finite output below */
        e->out = e->prev_out;
        e->answer_steps = e->step; /* this step did not complete */
        e->events |= OWT_EMU_F_MODEL;
        e->stop_reason = OWT_EMU_STOP_MODEL;
        e->stop_step = e->step;
        send_status(e);
        return rc;
    }
    sensor_faults(e);
    if (!outputs_finite(e)) {
        /* the model diverged: nothing of this step goes on the bus but the status (with the
         * model flag); the last finite output stays the emulator's output */
        e->out = e->prev_out;
        e->answer_steps = e->step;
        e->events |= OWT_EMU_F_MODEL;
        e->stop_reason = OWT_EMU_STOP_DIVERGED;
        e->stop_step = e->step;
        send_status(e);
        return OWT_E_DIVERGE;
    }
    e->nanswer = 0;
    e->answer_steps = e->step + 1; /* the answer carries the state after this step */
    rc = tx_delayed(e);
    for (size_t i = 0; rc == 0 && i < e->ntx; i++) {
        struct emu_msg *em = &e->tx[i];
        if (e->step >= em->phase && (e->step - em->phase) % em->period_ticks == 0)
            rc = tx_message(e, em);
    }
    e->step++;
    e->c.steps++;
    publish_snapshot(e);
    return rc;
}

int owt_emu_step(struct owt_emu *e)
{
    /* reads are bounded by time, not by a count a flood exceeds: up to the budget of the
     * tick, the rest waits in the queue (counted as dropped there if it overflows) */
    int64_t budget_ns = (int64_t)((double)e->period_ns * e->p.rx_budget_fraction);
    int rc = drain(e, e->p.rx_max_per_tick, owt_rt_now_ns() + (budget_ns > 0 ? budget_ns : 1), 0);
    if (rc < 0)
        return rc;
    return do_step(e);
}

#define LOCKSTEP_READS_PER_POLL 256u /* then the caller looks at its stop flag and timeouts */

int owt_emu_lockstep_poll(struct owt_emu *e, int *steps)
{
    if (steps)
        *steps = 0;
    uint32_t max = e->p.rx_max_per_tick && e->p.rx_max_per_tick < LOCKSTEP_READS_PER_POLL
                       ? e->p.rx_max_per_tick
                       : LOCKSTEP_READS_PER_POLL;
    int rc = drain(e, max, 0, 1);
    if (rc <= 0)
        return rc;
    rc = do_step(e);
    if (steps && rc == 0)
        *steps = 1;
    return rc;
}

/* Lock-step lost its master: safe state (watchdog's), announced in the status frames. */
static int lockstep_give_up(struct owt_emu *e, int why)
{
    e->stop_reason = why;
    e->stop_step = e->step;
    e->c.lockstep_stops++;
    e->answer_steps = e->step;
    if (!e->safe) {
        e->safe = 1;
        e->cmd.damper_force_N[0] = e->cmd.damper_force_N[1] = 0;
        e->damper_mode = DAMPER_OFF;
    }
    send_status(e);
    return -ETIMEDOUT;
}

int owt_emu_finish(struct owt_emu *e)
{
    e->closing = 1;
    int rc = e->stopped ? 0 : owt_emu_announce(e); /* Stopped: no more steps */
    e->stopped = 1;
    if (rc == 0)
        rc = drain(e, 1u << 24, 0, 0); /* bounded: nobody should still be sending */
    int urc = owt_bus_update_stats(e->bus);
    return rc < 0 ? rc : urc;
}

int owt_emu_stop_reason(const struct owt_emu *e, uint64_t *step)
{
    if (step)
        *step = e->stop_step;
    return e->stop_reason;
}

int owt_emu_run(struct owt_emu *e, const volatile sig_atomic_t *stop, uint64_t max_steps,
                struct owt_rt_setup_report *rep)
{
    /* the boot-up: socket bound, model built, no step run yet (Ready) */
    int rc = e->booted ? 0 : owt_emu_announce(e);
    if (rc < 0)
        return rc;
    uint64_t end = max_steps ? e->step + max_steps : UINT64_MAX;
    if (e->p.mode == OWT_EMU_REALTIME) {
        struct owt_rt_opts o = {.lock_memory = e->p.lock_memory,
                                .fifo_priority = e->p.fifo_priority};
        struct owt_rt_setup_report r;
        owt_rt_setup(&o, &r);
        if (rep)
            *rep = r;
        owt_rt_hist_reset(&e->hist);
        rc = owt_rt_clock_start(&e->clock, e->period_ns);
        while (rc == 0 && !*stop && e->step < end) {
            uint64_t skipped;
            rc = owt_rt_wait(&e->clock, &e->hist, NULL, &skipped);
            if (rc < 0)
                break;
            if (skipped) {
                e->c.overruns++;
                e->c.skipped_deadlines += skipped;
                e->events |= OWT_EMU_F_OVERRUN;
            }
            rc = owt_emu_step(e);
        }
    } else if (e->p.mode == OWT_EMU_LOCKSTEP) {
        struct pollfd pfd = {.fd = owt_bus_pollfd(e->bus), .events = POLLIN};
        int64_t silent_ns = llround(e->p.lockstep_timeout_s * 1e9);
        while (rc == 0 && !*stop && e->step < end) {
            int n;
            rc = owt_emu_lockstep_poll(e, &n);
            if (rc < 0 || n)
                continue;
            if (e->step_retries > e->p.lockstep_retries) {
                rc = lockstep_give_up(e, OWT_EMU_STOP_RETRIES);
                break;
            }
            if (e->sync_seen && owt_rt_now_ns() - e->last_sync_ns > silent_ns) {
                rc = lockstep_give_up(e, OWT_EMU_STOP_SILENT);
                break;
            }
            /* nothing pending: wait for the bus (100 ms, so that a stop request is seen) */
            if (pfd.fd >= 0 && poll(&pfd, 1, 100) < 0 && errno != EINTR)
                rc = -errno;
        }
    } else {
        while (rc == 0 && !*stop && e->step < end)
            rc = owt_emu_step(e);
    }
    return rc;
}

size_t owt_emu_saturated_count(const struct owt_emu *e)
{
    return atomic_load_explicit(&((struct owt_emu *)e)->nsat, memory_order_acquire);
}

const char *emu_quantity_name(int q);

int owt_emu_saturated(const struct owt_emu *e, size_t i, struct owt_emu_saturation *out)
{
    if (i >= owt_emu_saturated_count(e))
        return OWT_E_RANGE;
    const struct emu_msg *em = &e->tx[e->sat_order[i] >> 8];
    const struct emu_sig *es = &em->sig[e->sat_order[i] & 0xFF];
    out->message = em->m->name;
    out->signal = es->sig->name;
    out->unit = es->sig->unit;
    out->quantity = emu_quantity_name(es->q);
    out->range_min_dbc = es->sig->min;
    out->range_max_dbc = es->sig->max;
    out->first_step = es->sat_first_step;
    out->first_dbc = es->sat_first_v * es->k;
    out->count = es->sat_count;
    out->lowest_dbc = es->sat_lo_v * es->k;
    out->highest_dbc = es->sat_hi_v * es->k;
    return 0;
}

static uint64_t dbits(double v)
{
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    return b;
}

static double bitsd(uint64_t b)
{
    double v;
    memcpy(&v, &b, sizeof v);
    return v;
}

/* After every step (RT-safe: a dozen relaxed stores; the lateness quantile, a scan of the
 * histogram's bins, about once a second of run time in real time). */
static void publish_snapshot(struct owt_emu *e)
{
    if (e->p.mode == OWT_EMU_REALTIME && e->hist.count &&
        (double)(e->step - e->snap_late_step) * e->p.period_s >= 1.0) {
        e->snap_late_step = e->step;
        e->snap_late_p99_bits = dbits((double)owt_rt_hist_quantile_ns(&e->hist, 0.99) * 1e-3);
        e->snap_late_max_bits = dbits((double)e->hist.max_ns * 1e-3);
    }
    uint64_t w[12] = {e->c.steps,          e->c.rx_frames,        rejected(e),
                      e->c.rx_commands,    e->c.tx_frames,        e->c.tx_saturated,
                      e->c.watchdog_trips, e->c.overruns,         e->c.rx_sync,
                      state_flags(e),      e->snap_late_p99_bits, e->snap_late_max_bits};
    uint32_t s = atomic_load_explicit(&e->snap_seq, memory_order_relaxed);
    atomic_store_explicit(&e->snap_seq, s + 1, memory_order_relaxed);
    atomic_thread_fence(memory_order_release);
    for (size_t i = 0; i < 12; i++)
        atomic_store_explicit(&e->snap_w[i], w[i], memory_order_relaxed);
    atomic_store_explicit(&e->snap_seq, s + 2, memory_order_release);
}

void owt_emu_snapshot(const struct owt_emu *ce, struct owt_emu_snapshot *out)
{
    struct owt_emu *e = (struct owt_emu *)ce; /* atomics are read, never written */
    uint64_t w[12];
    for (;;) {
        uint32_t s1 = atomic_load_explicit(&e->snap_seq, memory_order_acquire);
        if (s1 & 1u)
            continue;
        for (size_t i = 0; i < 12; i++)
            w[i] = atomic_load_explicit(&e->snap_w[i], memory_order_relaxed);
        atomic_thread_fence(memory_order_acquire);
        if (atomic_load_explicit(&e->snap_seq, memory_order_relaxed) == s1)
            break;
    }
    out->steps = w[0];
    out->rx_frames = w[1];
    out->rx_rejected = w[2];
    out->rx_commands = w[3];
    out->tx_frames = w[4];
    out->tx_saturated = w[5];
    out->watchdog_trips = w[6];
    out->overruns = w[7];
    out->rx_sync = w[8];
    out->flags = (uint32_t)w[9];
    out->late_p99_us = bitsd(w[10]);
    out->late_max_us = bitsd(w[11]);
}

const struct owt_emu_counters *owt_emu_counters(const struct owt_emu *e)
{
    return &e->c;
}
const struct owt_rt_hist *owt_emu_hist(const struct owt_emu *e)
{
    return &e->hist;
}
const struct owt_sim_out *owt_emu_output(const struct owt_emu *e)
{
    return &e->out;
}
const struct owt_sim_cmd *owt_emu_command(const struct owt_emu *e)
{
    return &e->applied;
}
uint32_t owt_emu_flags(const struct owt_emu *e)
{
    return state_flags(e);
}
uint64_t owt_emu_step_index(const struct owt_emu *e)
{
    return e->step;
}
