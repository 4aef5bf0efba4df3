/* emu.c: the emulator loop (emu.h): start-up, the watchdog and the plant step, the run
 * modes, snapshots. Received frames are validated and latched in emu_rx.c, frames, faults
 * and status sent in emu_tx.c. After owt_emu_create() nothing here allocates, prints or
 * blocks (the lock-step owt_bus_wait() is the only wait, and it is the mode's purpose:
 * waiting for SYNC). A step's frames go to the bus in one system call (emu_tx_flush); the
 * clock is read once per loop turn (the real-time wake-up, the lock-step wait's return). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "emu_impl.h"
#include "owt/cfg.h"

static void publish_snapshot(struct owt_emu *e);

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
        for (size_t k = 0; k < e->tx[i].nsig; k++) {
            int q = e->tx[i].sig[k].q;
            e->tx[i].status_only &= q >= Q_ST_T_S;
            e->tx[i].reads_tx |= q == Q_ST_FLAGS || q == Q_ST_TX_FULL;
        }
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

/* ---- the step ---- */

static int do_step(struct owt_emu *e)
{
    if (e->p.mode == OWT_EMU_REALTIME)
        e->log_t_ns = e->turn_ns + e->real_minus_mono_ns; /* the tick's wake-up */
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
        emu_send_status(e);
        return rc;
    }
    emu_sensor_faults(e);
    if (!emu_outputs_finite(e)) {
        /* the model diverged: nothing of this step goes on the bus but the status (with the
         * model flag); the last finite output stays the emulator's output */
        e->out = e->prev_out;
        e->answer_steps = e->step;
        e->events |= OWT_EMU_F_MODEL;
        e->stop_reason = OWT_EMU_STOP_DIVERGED;
        e->stop_step = e->step;
        emu_send_status(e);
        return OWT_E_DIVERGE;
    }
    e->nanswer = 0;
    e->answer_steps = e->step + 1; /* the answer carries the state after this step */
    rc = emu_tx_delayed(e);
    for (size_t i = 0; rc == 0 && i < e->ntx; i++) {
        struct emu_msg *em = &e->tx[i];
        if (e->step >= em->phase && (e->step - em->phase) % em->period_ticks == 0)
            rc = emu_tx_message(e, em);
    }
    int frc = emu_tx_flush(e); /* the step's frames: one system call */
    if (rc == 0)
        rc = frc;
    e->step++;
    e->c.steps++;
    publish_snapshot(e);
    return rc;
}

int owt_emu_step_at(struct owt_emu *e, int64_t now_ns)
{
    /* reads are bounded by time, not by a count a flood exceeds: up to the budget of the
     * tick, the rest waits in the queue (counted as dropped there if it overflows) */
    e->turn_ns = now_ns;
    int64_t budget_ns = (int64_t)((double)e->period_ns * e->p.rx_budget_fraction);
    int rc = emu_drain(e, e->p.rx_max_per_tick, now_ns + (budget_ns > 0 ? budget_ns : 1), 0);
    if (rc < 0)
        return rc;
    return do_step(e);
}

int owt_emu_step(struct owt_emu *e)
{
    return owt_emu_step_at(e, owt_rt_now_ns());
}

#define LOCKSTEP_READS_PER_POLL 256u /* then the caller looks at its stop flag and timeouts */

int owt_emu_lockstep_poll(struct owt_emu *e, int *steps)
{
    if (steps)
        *steps = 0;
    uint32_t max = e->p.rx_max_per_tick && e->p.rx_max_per_tick < LOCKSTEP_READS_PER_POLL
                       ? e->p.rx_max_per_tick
                       : LOCKSTEP_READS_PER_POLL;
    int rc = emu_drain(e, max, 0, 1);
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
    emu_send_status(e);
    return -ETIMEDOUT;
}

int owt_emu_finish(struct owt_emu *e)
{
    e->closing = 1;
    int rc = e->stopped ? 0 : owt_emu_announce(e); /* Stopped: no more steps */
    e->stopped = 1;
    /* the last read may have found the queue empty long ago: look again (owt/bus.h) */
    if (rc == 0 && owt_bus_pollfd(e->bus) >= 0) {
        int w = owt_bus_wait(e->bus, 0);
        rc = w < 0 && w != -EINTR ? w : 0;
    }
    if (rc == 0)
        rc = emu_drain(e, 1u << 24, 0, 0); /* bounded: nobody should still be sending */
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
                                .fifo_priority = e->p.fifo_priority,
                                .pin_cpu = e->p.pin_cpu};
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
            rc = owt_emu_step_at(e, e->clock.now_ns); /* the clock as the wake-up read it */
        }
    } else if (e->p.mode == OWT_EMU_LOCKSTEP) {
        int has_fd = owt_bus_pollfd(e->bus) >= 0;
        int64_t silent_ns = llround(e->p.lockstep_timeout_s * 1e9);
        e->turn_ns = owt_rt_now_ns(); /* one clock read per turn: after each wait */
        while (rc == 0 && !*stop && e->step < end) {
            int n;
            rc = owt_emu_lockstep_poll(e, &n);
            if (rc < 0 || n)
                continue;
            if (e->step_retries > e->p.lockstep_retries) {
                rc = lockstep_give_up(e, OWT_EMU_STOP_RETRIES);
                break;
            }
            if (e->sync_seen && e->turn_ns - e->last_sync_ns > silent_ns) {
                rc = lockstep_give_up(e, OWT_EMU_STOP_SILENT);
                break;
            }
            /* nothing pending: wait for the bus (100 ms, so that a stop request is seen) */
            int w = has_fd ? owt_bus_wait(e->bus, 100) : 0;
            if (w < 0 && w != -EINTR)
                rc = w;
            e->turn_ns = owt_rt_now_ns();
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
    uint64_t w[12] = {e->c.steps,          e->c.rx_frames,        emu_rejected(e),
                      e->c.rx_commands,    e->c.tx_frames,        e->c.tx_saturated,
                      e->c.watchdog_trips, e->c.overruns,         e->c.rx_sync,
                      emu_state_flags(e),  e->snap_late_p99_bits, e->snap_late_max_bits};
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
    return emu_state_flags(e);
}
uint64_t owt_emu_step_index(const struct owt_emu *e)
{
    return e->step;
}
