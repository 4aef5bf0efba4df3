/* bench_rt.c: lateness of the real-time loop (owt/emu.h in OWT_EMU_REALTIME mode, the loop of
 * `owt-hil run --realtime`) with the full simulator as its plant, over the in-process loop
 * backend or a SocketCAN interface.
 *
 *   owt-bench-rt -c CONFIG --dbc DBC --busmap MAP [--bus loop|socketcan] [--iface vcan0]
 *                [--period-us 1000] [-n STEPS] [--set PATH=VALUE]... [--fixed-base 0|1]
 *                [--fifo PRIO] [--no-mlock] [--label NAME]
 *                [--mode realtime|lockstep] [--plant sim|null] [--timer-slack-ns NS]
 *   owt-bench-rt --timer-only [--period-us 1000] [-n STEPS] [--timer-slack-ns NS]
 *
 * The simulator's step is forced to the loop period (--dt of owt_sim_opts). The emulator
 * runs STEPS ticks of its REALTIME loop (owt_rt_wait on absolute deadlines, then
 * owt_emu_step: the loop of owt_emu_run, spelled out to keep every tick's lateness exactly).
 * --timer-only runs the bare owt_rt_wait() loop with no work at all: the host's timer
 * floor, cyclictest-style. Overruns = wake-ups a whole period or more late (owt/rt.h).
 *
 * --mode lockstep: the emulator in OWT_EMU_LOCKSTEP mode, served by the same poll loop as
 * owt_emu_run() (owt_emu_lockstep_poll, then poll() on the bus), with a time stamp at the
 * end of every step; the peer (owt-ctl --lockstep) sends SYNC and commands. Reported: steps
 * per second from the first to the last step, and the step-to-step interval (one round trip
 * of the peer: SYNC, step, answer frames, the peer's decode and commands) as median, p99,
 * max, and the plant's own share of it. The run ends after STEPS steps, or with exit 1 when
 * no SYNC comes for 30 s.
 * --plant null: a plant that does no work (outputs stay 0), so that the runtime and the
 * bus alone are measured; sim (default): the full simulator of CONFIG.
 *
 * On the loop backend the peer endpoint is never read (no controller): its queue is sized
 * for the whole run so that sends never fail; on SocketCAN the frames go to the interface
 * (vcan delivers them to nobody).
 *
 * Prints one line:
 *   bench rt label=.. bus=.. period_us=.. steps=N late_median_us=.. late_p99_us=..
 *         late_max_us=.. overruns=.. skipped=.. hist_overflow=.. tx_frames=.. tx_full=..
 *         mlock_errno=.. fifo_errno=.. plant_median_us=.. plant_p99_us=.. maxrss_kB=..
 *   bench lockstep label=.. bus=.. plant=.. steps=N elapsed_s=.. steps_per_s=..
 *         rtt_median_us=.. rtt_p99_us=.. rtt_max_us=.. plant_median_us=.. tx_per_step=..
 *         rx_per_step=.. maxrss_kB=..
 * Exit 0; 1 on a runtime error; 2 on bad arguments or input. */
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench_sim.h"
#include "bench_util.h"
#include "owt/bus.h"
#include "owt/cfg.h"
#include "owt/dbc.h"
#include "owt/emu.h"
#include "owt/err.h"
#include "owt/rt.h"
#include "owt/sim.h"
#include "owt/simulator.h"

#define MAX_SETS 32

static volatile sig_atomic_t g_stop;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

/* The plant under test, wrapped so that lock-step can tell the plant's time from the rest. */
struct timed_plant {
    const struct owt_plant *inner; /* NULL: the null plant */
    double dt_s;
    uint64_t step;
    int64_t *plant_ns; /* per step, preallocated */
    size_t cap;
};

static int timed_step(void *ctx, const struct owt_sim_cmd *cmd, struct owt_sim_out *out)
{
    struct timed_plant *tp = ctx;
    int rc = 0;
    if (tp->inner) {
        /* timed only here: in the UML guest clock_gettime is a system call (~25 us) */
        int64_t a = bench_now_ns();
        rc = tp->inner->step(tp->inner->ctx, cmd, out);
        if (tp->step < tp->cap)
            tp->plant_ns[tp->step] = bench_now_ns() - a;
    } else {
        out->step = tp->step + 1;
        out->t_s = (double)(tp->step + 1) * tp->dt_s;
    }
    tp->step++;
    return rc;
}

/* owt_emu_run()'s lock-step loop with a time stamp per step. */
static int lockstep_loop(struct owt_emu *emu, struct owt_bus *bus, long steps, int64_t *t_ns)
{
    struct pollfd pfd = {.fd = owt_bus_pollfd(bus), .events = POLLIN};
    long k = 0;
    int64_t idle_since = bench_now_ns();
    while (k < steps && !g_stop) {
        int n = 0;
        int rc = owt_emu_lockstep_poll(emu, &n);
        if (rc < 0)
            return rc;
        if (n) {
            t_ns[k++] = bench_now_ns();
            idle_since = t_ns[k - 1];
            continue;
        }
        if (pfd.fd >= 0 && poll(&pfd, 1, 100) < 0 && errno != EINTR)
            return -errno;
        if (bench_now_ns() - idle_since > 30000000000LL) {
            fprintf(stderr, "owt-bench-rt: no SYNC for 30 s after %ld steps\n", k);
            return -ETIMEDOUT;
        }
    }
    return k == steps ? 0 : -EINTR;
}

static void usage(void)
{
    fprintf(
        stderr,
        "usage: owt-bench-rt -c CONFIG --dbc DBC --busmap MAP [--bus loop|socketcan]\n"
        "                    [--iface IFACE] [--period-us US] [-n STEPS] [--set PATH=VALUE]...\n"
        "                    [--fixed-base 0|1] [--fifo PRIO] [--no-mlock] [--label NAME]\n"
        "                    [--mode realtime|lockstep] [--plant sim|null] [--timer-slack-ns NS]\n"
        "       owt-bench-rt --timer-only [--period-us US] [-n STEPS]\n");
}

static void print_diag(const char *what, int rc, const struct owt_diag *d)
{
    bench_print_diag("owt-bench-rt", what, rc, d);
}

static int timer_only(const char *label, long period_us, long steps, int lock_memory, int fifo)
{
    struct owt_rt_opts ro = {.lock_memory = lock_memory, .fifo_priority = fifo};
    struct owt_rt_setup_report rep;
    owt_rt_setup(&ro, &rep);
    static struct owt_rt_hist h;
    owt_rt_hist_reset(&h);
    struct owt_rt_clock c;
    int64_t *late = calloc((size_t)steps, sizeof *late);
    if (!late)
        return 1;
    int rc = owt_rt_clock_start(&c, (int64_t)period_us * 1000);
    long k = 0;
    while (k < steps && rc == 0 && !g_stop) {
        int64_t l = 0;
        rc = owt_rt_wait(&c, &h, &l, NULL);
        late[k++] = l > 0 ? l : 0;
    }
    if (rc) {
        fprintf(stderr, "owt-bench-rt: wait: %s\n", owt_strerror(rc));
        free(late);
        return 1;
    }
    struct bench_quant q;
    bench_quantiles(late, (size_t)k, &q);
    printf("bench rt label=%s bus=none period_us=%ld steps=%ld late_median_us=%.1f "
           "late_p99_us=%.1f late_max_us=%.1f overruns=%llu skipped=%llu hist_overflow=%llu "
           "mlock_errno=%d fifo_errno=%d maxrss_kB=%ld\n",
           label, period_us, k, q.median_us, q.p99_us, q.max_us, (unsigned long long)c.overruns,
           (unsigned long long)c.skipped, (unsigned long long)h.overflow, rep.mlock_errno,
           rep.fifo_errno, bench_maxrss_kB());
    free(late);
    return 0;
}

int main(int argc, char **argv)
{
    const char *cfg_path = NULL, *dbc_path = NULL, *map_path = NULL, *label = "rt";
    const char *backend = "loop", *iface = "vcan0", *mode = "realtime", *plant_kind = "sim";
    const char *sets[MAX_SETS];
    size_t n_sets = 0;
    long period_us = 1000, steps = 10000, fifo = 0;
    int lock_memory = 1, only_timer = 0;
    long slack_ns = -1;
    struct owt_sim_opts so;
    owt_sim_opts_default(&so);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage();
            return 0;
        }
        if (!strcmp(a, "--timer-only")) {
            only_timer = 1;
            continue;
        }
        if (!strcmp(a, "--no-mlock")) {
            lock_memory = 0;
            continue;
        }
        const char *v = i + 1 < argc ? argv[++i] : NULL;
        if (!v) {
            usage();
            return 2;
        }
        if (!strcmp(a, "-c"))
            cfg_path = v;
        else if (!strcmp(a, "--dbc"))
            dbc_path = v;
        else if (!strcmp(a, "--busmap"))
            map_path = v;
        else if (!strcmp(a, "--bus"))
            backend = v;
        else if (!strcmp(a, "--iface"))
            iface = v;
        else if (!strcmp(a, "--mode"))
            mode = v;
        else if (!strcmp(a, "--plant"))
            plant_kind = v;
        else if (!strcmp(a, "--label"))
            label = v;
        else if (!strcmp(a, "--fixed-base"))
            so.fixed_base = atoi(v) != 0;
        else if (!strcmp(a, "--set")) {
            if (n_sets == MAX_SETS) {
                fprintf(stderr, "owt-bench-rt: at most %d --set\n", MAX_SETS);
                return 2;
            }
            sets[n_sets++] = v;
        } else if (!strcmp(a, "--period-us")) {
            if (bench_parse_count(v, "period", &period_us) || period_us < 1)
                return 2;
        } else if (!strcmp(a, "-n")) {
            if (bench_parse_count(v, "step count", &steps) || steps < 1)
                return 2;
        } else if (!strcmp(a, "--timer-slack-ns")) {
            if (bench_parse_count(v, "timer slack", &slack_ns) || slack_ns < 1)
                return 2;
        } else if (!strcmp(a, "--fifo")) {
            if (bench_parse_count(v, "priority", &fifo) || fifo > 99)
                return 2;
        } else {
            usage();
            return 2;
        }
    }
    /* the kernel's default timer slack for SCHED_OTHER threads is 50 us: every absolute
     * sleep may end up to that much late; --timer-slack-ns shows what a smaller one gives */
    if (slack_ns > 0 && prctl(PR_SET_TIMERSLACK, (unsigned long)slack_ns, 0, 0, 0) != 0)
        fprintf(stderr, "owt-bench-rt: PR_SET_TIMERSLACK failed\n");
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    if (only_timer)
        return timer_only(strcmp(label, "rt") ? label : "timer-only", period_us, steps, lock_memory,
                          (int)fifo);
    int lockstep = !strcmp(mode, "lockstep"), null_plant = !strcmp(plant_kind, "null");
    if ((!lockstep && strcmp(mode, "realtime")) || (!null_plant && strcmp(plant_kind, "sim")) ||
        (!cfg_path && !null_plant) || !dbc_path || !map_path) {
        usage();
        return 2;
    }
    so.dt_s = (double)period_us * 1e-6;

    struct owt_diag d;
    memset(&d, 0, sizeof d);
    struct owt_cfg *cfg = NULL, *map = NULL;
    struct owt_dbc *dbc = NULL;
    struct owt_sim *sim = NULL;
    struct owt_bus *bus = NULL, *peer = NULL;
    struct owt_emu *emu = NULL;
    struct timed_plant tp;
    memset(&tp, 0, sizeof tp);
    struct owt_plant inner, plant;
    int64_t *t_ns = NULL;
    int ret = 2;
    int rc = 0;
    if (!null_plant) {
        if ((rc = bench_sim_open("owt-bench-rt", cfg_path, sets, n_sets, &so, &cfg, &sim, NULL)))
            goto out;
        owt_sim_plant(sim, &inner);
        tp.inner = &inner;
    }
    tp.dt_s = so.dt_s;
    tp.cap = (size_t)steps;
    tp.plant_ns = calloc((size_t)steps, sizeof *tp.plant_ns);
    t_ns = calloc((size_t)steps, sizeof *t_ns);
    if (!tp.plant_ns || !t_ns) {
        fprintf(stderr, "owt-bench-rt: out of memory\n");
        ret = 1;
        goto out;
    }
    plant.ctx = &tp;
    plant.dt_s = so.dt_s;
    plant.step = timed_step;
    plant.reset = NULL;
    rc = owt_dbc_load(dbc_path, &dbc, &d);
    if (rc) {
        print_diag("DBC", rc, &d);
        goto out;
    }
    rc = owt_cfg_load(map_path, &map, &d);
    if (rc) {
        print_diag("bus mapping", rc, &d);
        goto out;
    }
    struct owt_bus_opts bo;
    memset(&bo, 0, sizeof bo);
    bo.fd = 1;
    if (!strcmp(backend, "loop")) {
        bo.queue_len = (size_t)steps * 16 + 256; /* never read: room for the whole run */
        rc = owt_bus_loop_pair(&bo, &bus, &peer);
    } else {
        rc = owt_bus_open(backend, iface, &bo, &bus, &d);
    }
    if (rc) {
        print_diag("bus", rc, &d);
        ret = 1;
        goto out;
    }
    struct owt_emu_setup es;
    memset(&es, 0, sizeof es);
    es.dbc = dbc;
    es.busmap = owt_cfg_root(map);
    es.bus = bus;
    es.plant = &plant;
    owt_emu_params_default(&es.params);
    es.params.mode = lockstep ? OWT_EMU_LOCKSTEP : OWT_EMU_REALTIME;
    es.params.watchdog_timeout_s = 3600.0; /* no safe-state transitions while measuring */
    es.params.period_s = so.dt_s;
    es.params.lock_memory = lock_memory;
    es.params.fifo_priority = (int)fifo;
    rc = owt_emu_create(&es, &emu, &d);
    if (rc) {
        print_diag("emulator", rc, &d);
        goto out;
    }
    char busname[96];
    snprintf(busname, sizeof busname, "%s%s%s", backend, strcmp(backend, "loop") ? ":" : "",
             strcmp(backend, "loop") ? iface : "");
    if (lockstep) {
        rc = lockstep_loop(emu, bus, steps, t_ns);
        if (rc) {
            fprintf(stderr, "owt-bench-rt: lock-step stopped at step %llu: %s\n",
                    (unsigned long long)owt_emu_step_index(emu), owt_strerror(rc));
            ret = 1;
            goto out;
        }
        /* intervals between consecutive steps: one round trip of the peer each */
        size_t n_iv = (size_t)steps - 1;
        double el_s = (double)(t_ns[steps - 1] - t_ns[0]) * 1e-9;
        for (size_t k = 0; k < n_iv; k++)
            t_ns[k] = t_ns[k + 1] - t_ns[k];
        struct bench_quant qi, qp;
        bench_quantiles(t_ns, n_iv, &qi);
        bench_quantiles(tp.plant_ns, (size_t)steps, &qp);
        const struct owt_emu_counters *lc = owt_emu_counters(emu);
        printf("bench lockstep label=%s bus=%s plant=%s steps=%ld elapsed_s=%.4f steps_per_s=%.1f "
               "rtt_median_us=%.2f rtt_p99_us=%.2f rtt_max_us=%.2f plant_median_us=%.2f "
               "tx_per_step=%.2f rx_per_step=%.2f maxrss_kB=%ld\n",
               label, busname, plant_kind, steps, el_s, el_s > 0 ? (double)n_iv / el_s : 0.0,
               qi.median_us, qi.p99_us, qi.max_us, qp.median_us,
               (double)lc->tx_frames / (double)steps, (double)lc->rx_frames / (double)steps,
               bench_maxrss_kB());
        ret = 0;
        goto out;
    }
    /* Real time: owt_emu_run()'s REALTIME loop (owt_rt_setup, owt_rt_clock_start, then
     * owt_rt_wait + owt_emu_step per tick), written out here so that every tick's lateness
     * is kept exactly (the runtime's histogram has 1 us bins up to 1 ms, and a step of the
     * full model at 1 kHz is late by more than that). The runtime's own histogram is filled
     * too and its overflow count reported. */
    struct owt_rt_opts ro = {.lock_memory = lock_memory, .fifo_priority = (int)fifo};
    struct owt_rt_setup_report rep;
    owt_rt_setup(&ro, &rep);
    static struct owt_rt_hist hist;
    owt_rt_hist_reset(&hist);
    struct owt_rt_clock clk;
    rc = owt_rt_clock_start(&clk, (int64_t)period_us * 1000);
    long ticks = 0;
    while (rc == 0 && ticks < steps && !g_stop) {
        int64_t late_ns = 0;
        uint64_t skipped = 0;
        rc = owt_rt_wait(&clk, &hist, &late_ns, &skipped);
        if (rc)
            break;
        t_ns[ticks++] = late_ns > 0 ? late_ns : 0;
        rc = owt_emu_step(emu);
    }
    if (rc) {
        fprintf(stderr, "owt-bench-rt: run stopped at step %llu: %s\n",
                (unsigned long long)owt_emu_step_index(emu), owt_strerror(rc));
        ret = 1;
        goto out;
    }
    const struct owt_emu_counters *c = owt_emu_counters(emu);
    struct bench_quant ql, qp;
    bench_quantiles(t_ns, (size_t)ticks, &ql);
    bench_quantiles(tp.plant_ns, tp.step < tp.cap ? tp.step : tp.cap, &qp);
    printf("bench rt label=%s bus=%s period_us=%ld steps=%ld late_median_us=%.1f late_p99_us=%.1f "
           "late_max_us=%.1f overruns=%llu skipped=%llu hist_overflow=%llu tx_frames=%llu "
           "tx_full=%llu mlock_errno=%d fifo_errno=%d plant_median_us=%.2f plant_p99_us=%.2f "
           "maxrss_kB=%ld\n",
           label, busname, period_us, ticks, ql.median_us, ql.p99_us, ql.max_us,
           (unsigned long long)clk.overruns, (unsigned long long)clk.skipped,
           (unsigned long long)hist.overflow, (unsigned long long)c->tx_frames,
           (unsigned long long)c->tx_full, rep.mlock_errno, rep.fifo_errno, qp.median_us, qp.p99_us,
           bench_maxrss_kB());
    ret = 0;
out:
    owt_emu_free(&emu);
    owt_bus_close(&bus);
    owt_bus_close(&peer);
    owt_dbc_free(&dbc);
    owt_cfg_free(&map);
    owt_sim_free(&sim);
    owt_cfg_free(&cfg);
    free(tp.plant_ns);
    free(t_ns);
    return ret;
}
