/* test_link_loss.c: lock-step over a lossy bus (docs/bus.md 4.5), in process on the loopback
 * backend: the master (owt_ctl_link + the retry rule of owt-ctl) and the emulator runtime
 * with frames dropped deterministically in both receive queues (commands, SYNCs, answers).
 * Every step completes, retries are counted on both sides, no command is applied twice, and
 * the plant's outputs and applied commands are bit-identical to a run without loss. Then the
 * emulator's give-up: a step re-requested more than lockstep_retries times stops the run in
 * the safe state. */
#include <errno.h>

#include "ctl_rig.h"

#define STEPS 600
#define RETRIES 8

struct dropper {
    uint64_t every, phase; /* drop frame i when i % every == phase (every 0: none) */
    uint64_t every2, phase2;
    uint64_t from, until; /* only frames with from <= i < until */
    uint64_t dropped;
};

static int drop_fn(void *ctx, const struct frame *f, uint64_t i)
{
    struct dropper *d = ctx;
    (void)f;
    if (i < d->from || i >= d->until)
        return 0;
    int hit = (d->every && i % d->every == d->phase) || (d->every2 && i % d->every2 == d->phase2);
    d->dropped += (uint64_t)hit;
    return hit;
}

struct result {
    struct owt_sim_out out[STEPS];
    struct owt_sim_cmd cmd[STEPS];
    uint64_t retries;
    int incomplete, bad;
};

/* Let the emulator handle everything queued (several SYNCs may be among it). */
static int emu_serve(struct rig *r, int *steps_run)
{
    int n, total = 0, rc;
    do {
        rc = owt_emu_lockstep_poll(r->e, &n);
        total += n;
    } while (rc == 0 && n);
    *steps_run = total;
    return rc;
}

static void run(struct dropper *emu_drop, struct dropper *ctl_drop, struct result *res,
                struct rig *r)
{
    struct owt_ctl c;
    struct owt_ctl_link *l = NULL;
    int rc = ctl_rig_open(r, OWT_CTL_DAMPER_ACTIVE, &c, &l);
    if (rc == -1) {
        res->bad++;
        return;
    }
    if (emu_drop) /* no frame has crossed yet: the drop counts start here */
        CHECK_OK(owt_bus_loop_set_drop(r->emu_bus, drop_fn, emu_drop));
    if (ctl_drop)
        CHECK_OK(owt_bus_loop_set_drop(r->peer, drop_fn, ctl_drop));
    if (!l) {
        res->bad++;
        return;
    }
    struct frame step_fr[8];
    size_t n_step = 0;
    for (int k = 0; k < STEPS; k++) {
        owt_ctl_link_begin_step(l);
        CHECK_OK(owt_ctl_link_sync_frame(l, (unsigned long long)k, 0, &step_fr[n_step]));
        n_step++;
        int complete = 0, steps_this = 0;
        for (int attempt = 0; attempt <= RETRIES && !complete; attempt++) {
            if (attempt)
                res->retries++; /* the master's timeout: the step's frames again, same bytes */
            for (size_t i = (attempt ? 0 : n_step - 1); i < n_step; i++)
                CHECK_OK(owt_bus_send(r->peer, &step_fr[i]));
            int s;
            CHECK_OK(emu_serve(r, &s));
            steps_this += s;
            struct frame f;
            while (owt_bus_recv(r->peer, &f) == 0)
                complete |= owt_ctl_link_rx(l, &f);
        }
        if (!complete || steps_this != 1)
            res->incomplete++;
        res->out[k] = *owt_emu_output(r->e);
        res->cmd[k] = *owt_emu_command(r->e);
        struct owt_ctl_out out;
        owt_ctl_step(&c, owt_ctl_link_input(l), &out);
        n_step = owt_ctl_link_command_frames(l, &out, step_fr, 4);
        if (k % 10 == 0 && owt_ctl_link_heartbeat_frame(l, 1, &step_fr[n_step]) == 0)
            n_step++;
        for (size_t i = 0; i < n_step; i++)
            CHECK_OK(owt_bus_send(r->peer, &step_fr[i]));
    }
    owt_ctl_link_free(&l);
}

static void test_loss_is_invisible(void)
{
    static struct result clean, lossy;
    struct rig rc, rl;
    run(NULL, NULL, &clean, &rc);
    const struct owt_emu_counters *kc = owt_emu_counters(rc.e);
    CHECK_EQ_I64(clean.bad, 0);
    CHECK_EQ_I64(clean.incomplete, 0);
    CHECK_EQ_U64(clean.retries, 0);
    CHECK_EQ_U64(kc->steps, STEPS);
    CHECK_EQ_U64(kc->rx_sync_dup + kc->rx_sync_deferred + kc->rx_duplicates, 0);

    /* emulator queue: every 29th frame from the 20th on, and a burst-like second pattern
     * (every 97th, shifted), so commands, heartbeats and SYNCs are all hit; controller
     * queue: every 13th answer frame. */
    struct dropper de = {
        .every = 29, .phase = 19, .every2 = 97, .phase2 = 50, .from = 20, .until = UINT64_MAX};
    struct dropper dc = {.every = 13, .phase = 5, .from = 0, .until = UINT64_MAX};
    run(&de, &dc, &lossy, &rl);
    const struct owt_emu_counters *kl = owt_emu_counters(rl.e);
    printf("lossy: %llu frames dropped at the emulator, %llu at the controller; %llu retries; "
           "emulator: %llu SYNC again (answer re-sent, %llu frames), %llu SYNC deferred, "
           "%llu duplicate commands\n",
           (unsigned long long)de.dropped, (unsigned long long)dc.dropped,
           (unsigned long long)lossy.retries, (unsigned long long)kl->rx_sync_dup,
           (unsigned long long)kl->tx_resent, (unsigned long long)kl->rx_sync_deferred,
           (unsigned long long)kl->rx_duplicates);
    CHECK_EQ_I64(lossy.bad, 0);
    CHECK_EQ_I64(lossy.incomplete, 0);
    CHECK(de.dropped > 20 && dc.dropped > 20);
    CHECK(lossy.retries > 0);
    CHECK(kl->rx_sync_dup > 0);      /* lost answers: re-sent without stepping */
    CHECK(kl->rx_sync_deferred > 0); /* lost commands or SYNCs: the step waited for the re-send */
    CHECK(kl->rx_duplicates > 0);    /* re-sent commands: recognised */
    CHECK_EQ_U64(kl->steps, STEPS);
    CHECK_EQ_U64(kl->rx_sync, STEPS);
    CHECK_EQ_U64(kl->cmd_applied, kc->cmd_applied);
    CHECK_EQ_U64(kl->rx_bad_counter + kl->rx_bad_crc + kl->rx_bad_len + kl->rx_unknown, 0);
    /* every retry was seen by the emulator as a duplicate or deferred SYNC, or its SYNC was lost */
    CHECK(kl->rx_sync_dup + kl->rx_sync_deferred <= lossy.retries);
    CHECK_EQ_U64(owt_bus_stats(rl.emu_bus)->rx_dropped, de.dropped);
    /* the bus carries the same run: bit-identical plant outputs and applied commands */
    int diff_out = 0, diff_cmd = 0;
    for (int k = 0; k < STEPS; k++) {
        /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bit for bit is the assertion */
        diff_out += memcmp(&clean.out[k], &lossy.out[k], sizeof clean.out[k]) != 0;
        /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bit for bit is the assertion */
        diff_cmd += memcmp(&clean.cmd[k], &lossy.cmd[k], sizeof clean.cmd[k]) != 0;
    }
    CHECK_EQ_I64(diff_out, 0);
    CHECK_EQ_I64(diff_cmd, 0);
    rig_close(&rc);

    CHECK(!(owt_emu_flags(rl.e) & OWT_EMU_F_WATCHDOG));
    rig_close(&rl);
}

static void test_give_up(void)
{
    struct owt_emu_params p;
    owt_emu_params_default(&p);
    p.mode = OWT_EMU_LOCKSTEP;
    p.period_s = 0.01;
    p.watchdog_timeout_s = 10;
    p.lockstep_retries = 3;
    struct rig r;
    CHECK_OK(rig_open(&r, &p));
    struct frame s = rig_frame(&r, "CTL_Sync", 0, NULL, 0, NULL, 0);
    CHECK_OK(owt_bus_send(r.peer, &s));
    int n = 0;
    CHECK_OK(owt_emu_lockstep_poll(r.e, &n));
    CHECK_EQ_I64(n, 1);
    for (int i = 0; i < 4; i++) /* the same SYNC four times: the answer is re-sent each time */
        CHECK_OK(owt_bus_send(r.peer, &s));
    volatile sig_atomic_t stop = 0;
    CHECK_EQ_I64(owt_emu_run(r.e, &stop, 0, NULL), -ETIMEDOUT);
    uint64_t at = 99;
    CHECK_EQ_I64(owt_emu_stop_reason(r.e, &at), OWT_EMU_STOP_RETRIES);
    CHECK_EQ_U64(at, 1);
    const struct owt_emu_counters *k = owt_emu_counters(r.e);
    CHECK_EQ_U64(k->steps, 1);
    CHECK_EQ_U64(k->rx_sync_dup, 4);
    CHECK_EQ_U64(k->lockstep_stops, 1);
    CHECK(owt_emu_flags(r.e) & OWT_EMU_F_WATCHDOG); /* the safe state */
    CHECK_NEAR(owt_emu_command(r.e)->damper_force_N[0], 0.0, 0.0);
    rig_close(&r);
}

int main(void)
{
    test_loss_is_invisible();
    test_give_up();
    return CHECK_DONE();
}
