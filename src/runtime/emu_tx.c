/* emu_tx.c: the emulator's send side (emu.h): the status quantities, the periodic messages
 * with their E2E protection, frame faults (drop, delay, repeat, corrupt) and sensor faults
 * (freeze, noise, bias) from a seeded generator, the boot-up/heartbeat announcement and the
 * status messages. Nothing here allocates, prints or blocks. */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "emu_impl.h"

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
uint64_t emu_rejected(const struct owt_emu *e)
{
    return e->c.rx_unknown + e->c.rx_bad_len + e->c.rx_bad_crc + e->c.rx_bad_counter +
           e->c.rx_range_rejected + e->c.rx_nonfinite + e->c.rx_bad_mode;
}

uint32_t emu_state_flags(const struct owt_emu *e)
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
        return (double)(emu_state_flags(e) | e->events);
    case Q_ST_OVERRUNS:
        return (double)e->c.overruns;
    case Q_ST_RX_REJECTED:
        return (double)emu_rejected(e);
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

/* ---- TX ---- */

int emu_send_frame(struct owt_emu *e, const struct frame *f)
{
    if (e->ntxq == EMU_TXQ) {
        int rc = emu_tx_flush(e);
        if (rc < 0)
            return rc;
    }
    e->txq[e->ntxq++] = *f;
    return 0;
}

int emu_tx_flush(struct owt_emu *e)
{
    size_t n = e->ntxq, i = 0;
    e->ntxq = 0;
    while (i < n) {
        int err = 0;
        size_t k = owt_bus_send_many(e->bus, &e->txq[i], n - i, &err);
        for (size_t j = i; j < i + k; j++) {
            e->c.tx_frames++;
            emu_log_push(e, OWT_EMU_REC_TX, &e->txq[j], NULL);
        }
        i += k;
        if (i == n)
            break;
        if (err == -ENOBUFS || err == -EAGAIN) { /* frame i refused: counted, the rest go on */
            e->c.tx_full++;
            e->events |= OWT_EMU_F_TXFULL;
        } else if (err == OWT_E_BUSDOWN) {
            return err;
        } else {
            e->c.tx_errors++;
        }
        i++;
    }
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

int emu_tx_message(struct owt_emu *e, struct emu_msg *em)
{
    if (em->reads_tx && e->ntxq) { /* its flags and counters include the frames before it */
        int frc = emu_tx_flush(e);
        if (frc < 0)
            return frc;
    }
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
    int rc = emu_send_frame(e, &f);
    if (rc == 0 && repeat) {
        e->c.fault_repeated++;
        rc = emu_send_frame(e, &f);
    }
    return rc;
}

int emu_tx_delayed(struct owt_emu *e)
{
    size_t keep = 0;
    int rc = 0;
    for (size_t i = 0; i < e->ndelayed; i++) {
        if (e->delayed[i].due_step <= e->step && rc == 0) {
            e->delayed[i].f.t_ns = e->log_t_ns;
            rc = emu_send_frame(e, &e->delayed[i].f);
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
    int rc = emu_tx_message(e, &e->tx[e->boot_idx]);
    int frc = emu_tx_flush(e);
    if (rc == 0)
        rc = frc;
    e->nanswer = keep;
    e->booted = 1;
    return rc;
}

void emu_sensor_faults(struct owt_emu *e)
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
int emu_outputs_finite(const struct owt_emu *e)
{
    for (size_t i = 0; i < e->ntx; i++)
        for (size_t k = 0; k < e->tx[i].nsig; k++)
            if (e->tx[i].sig[k].q < Q_ST_T_S && !isfinite(qval(e, e->tx[i].sig[k].q)))
                return 0;
    return 1;
}

/* The status messages now, due or not (a final word before the run stops). */
void emu_send_status(struct owt_emu *e)
{
    e->nanswer = 0;
    for (size_t i = 0; i < e->ntx; i++)
        if (e->tx[i].status_only && emu_tx_message(e, &e->tx[i]) < 0)
            break;
    (void)emu_tx_flush(e);
}