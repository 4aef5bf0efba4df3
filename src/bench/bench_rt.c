/* bench_rt.c: lateness of the real-time loop (owt/emu.h in OWT_EMU_REALTIME mode, the loop of
 * `owt-hil run --realtime`) with the full simulator as its plant, over the in-process loop
 * backend or a SocketCAN interface.
 *
 *   owt-bench-rt -c CONFIG --dbc DBC --busmap MAP [--bus loop|socketcan] [--iface vcan0]
 *                [--period-us 1000] [-n STEPS] [--set PATH=VALUE]... [--fixed-base 0|1]
 *                [--fifo PRIO] [--cpu N] [--no-mlock] [--label NAME]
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
 * end of every step (one clock read per loop turn, as owt_emu_run() reads it; the plant is
 * timed in every 16th step only, so that the time stamps cost little in the UML guest, where
 * a clock read is a system call); the peer (owt-ctl --lockstep) sends SYNC and commands. Reported: steps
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
 *         mlock_errno=.. fifo_errno=.. cpu_errno=.. plant_median_us=.. plant_p99_us=..
 *         maxrss_kB=..
 *   bench lockstep label=.. bus=.. plant=.. steps=N elapsed_s=.. steps_per_s=..
 *         rtt_median_us=.. rtt_p99_us=.. rtt_max_us=.. plant_median_us=.. tx_per_step=..
 *         rx_per_step=.. maxrss_kB=..
 * Exit 0; 1 on a runtime error; 2 on bad arguments or input. */
#include <errno.h>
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
#define LOCKSTEP_PLANT_SAMPLE 16 /* lock-step: the plant timed in every 16th step */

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
    uint64_t every;    /* time every N-th step (1: all) */
    int64_t *plant_ns; /* per timed step, preallocated */
    size_t cap, n;
};

static int timed_step(void *ctx, const struct owt_sim_cmd *cmd, struct owt_sim_out *out)
{
    struct timed_plant *tp = ctx;
    int rc = 0;
    if (tp->inner && tp->step % tp->every == 0) {
        /* timed only here: in the UML guest clock_gettime is a system call (~25 us) */
        int64_t a = bench_now_ns();
        rc = tp->inner->step(tp->inner->ctx, cmd, out);
        if (tp->n < tp->cap)
            tp->plant_ns[tp->n++] = bench_now_ns() - a;
    } else if (tp->inner) {
        rc = tp->inner->step(tp->inner->ctx, cmd, out);
    } else {
        out->step = tp->step + 1;
        out->t_s = (double)(tp->step + 1) * tp->dt_s;
    }
    tp->step++;
    return rc;
}

/* The command line. */
struct rt_args {
    const char *cfg_path, *dbc_path, *map_path, *label;
    const char *backend, *iface, *mode, *plant_kind;
    const char *sets[MAX_SETS];
    size_t n_sets;
    long period_us, steps, fifo, cpu, slack_ns;
    int lock_memory, only_timer, lockstep, null_plant;
    struct owt_sim_opts so;
};

/* What a run holds (freed by run_free). */
struct rt_run {
    struct owt_cfg *cfg, *map;
    struct owt_dbc *dbc;
    struct owt_sim *sim;
    struct owt_bus *bus, *peer;
    struct owt_emu *emu;
    struct timed_plant tp;
    struct owt_plant inner, plant;
    int64_t *t_ns;
    char busname[96];
};

/* owt_emu_run()'s lock-step loop with a time stamp per step: one clock read per turn (after
 * the step); 300 empty waits of 100 ms in a row (30 s without a SYNC) end it. */
static int lockstep_loop(struct owt_emu *emu, struct owt_bus *bus, long steps, int64_t *t_ns)
{
    int has_fd = owt_bus_pollfd(bus) >= 0;
    long k = 0, idle = 0;
    while (k < steps && !g_stop) {
        int n = 0;
        int rc = owt_emu_lockstep_poll(emu, &n);
        if (rc < 0)
            return rc;
        if (n) {
            t_ns[k++] = bench_now_ns();
            idle = 0;
            continue;
        }
        int w = has_fd ? owt_bus_wait(bus, 100) : 1;
        if (w < 0 && w != -EINTR)
            return w;
        if (w == 0 && ++idle >= 300) {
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
        "                    [--fixed-base 0|1] [--fifo PRIO] [--cpu N] [--no-mlock]\n"
        "                    [--label NAME] [--mode realtime|lockstep] [--plant sim|null]\n"
        "                    [--timer-slack-ns NS]\n"
        "       owt-bench-rt --timer-only [--period-us US] [-n STEPS]\n");
}

static void print_diag(const char *what, int rc, const struct owt_diag *d)
{
    bench_print_diag("owt-bench-rt", what, rc, d);
}

/* owt_rt_setup (1 ns timer slack), then --timer-slack-ns when given: what another slack
 * gives (the kernel's default for SCHED_OTHER threads is 50 us: every absolute sleep may end
 * up to that much late). */
static void rt_setup(const struct rt_args *a, struct owt_rt_setup_report *rep)
{
    struct owt_rt_opts ro = {
        .lock_memory = a->lock_memory, .fifo_priority = (int)a->fifo, .pin_cpu = (int)a->cpu};
    owt_rt_setup(&ro, rep);
    if (a->slack_ns > 0 && prctl(PR_SET_TIMERSLACK, (unsigned long)a->slack_ns, 0, 0, 0) != 0)
        fprintf(stderr, "owt-bench-rt: PR_SET_TIMERSLACK failed\n");
}

static int timer_only(const struct rt_args *a)
{
    struct owt_rt_setup_report rep;
    rt_setup(a, &rep);
    static struct owt_rt_hist h;
    owt_rt_hist_reset(&h);
    struct owt_rt_clock c;
    int64_t *late = calloc((size_t)a->steps, sizeof *late);
    if (!late)
        return 1;
    int rc = owt_rt_clock_start(&c, (int64_t)a->period_us * 1000);
    long k = 0;
    while (k < a->steps && rc == 0 && !g_stop) {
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
    const char *label = strcmp(a->label, "rt") ? a->label : "timer-only";
    printf("bench rt label=%s bus=none period_us=%ld steps=%ld late_median_us=%.1f "
           "late_p99_us=%.1f late_max_us=%.1f overruns=%llu skipped=%llu hist_overflow=%llu "
           "mlock_errno=%d fifo_errno=%d cpu_errno=%d maxrss_kB=%ld\n",
           label, a->period_us, k, q.median_us, q.p99_us, q.max_us, (unsigned long long)c.overruns,
           (unsigned long long)c.skipped, (unsigned long long)h.overflow, rep.mlock_errno,
           rep.fifo_errno, rep.affinity_errno, bench_maxrss_kB());
    free(late);
    return 0;
}

/* One option with its value (a flag has none): 0, 1 help, 2 usage error. */
static int parse_opt(struct rt_args *a, const char *o, const char *v)
{
    long *count = NULL, lo = 1, hi = 1L << 40;
    const char *what = NULL;
    if (!strcmp(o, "-c"))
        a->cfg_path = v;
    else if (!strcmp(o, "--dbc"))
        a->dbc_path = v;
    else if (!strcmp(o, "--busmap"))
        a->map_path = v;
    else if (!strcmp(o, "--bus"))
        a->backend = v;
    else if (!strcmp(o, "--iface"))
        a->iface = v;
    else if (!strcmp(o, "--mode"))
        a->mode = v;
    else if (!strcmp(o, "--plant"))
        a->plant_kind = v;
    else if (!strcmp(o, "--label"))
        a->label = v;
    else if (!strcmp(o, "--fixed-base"))
        a->so.fixed_base = atoi(v) != 0;
    else if (!strcmp(o, "--set")) {
        if (a->n_sets == MAX_SETS) {
            fprintf(stderr, "owt-bench-rt: at most %d --set\n", MAX_SETS);
            return 2;
        }
        a->sets[a->n_sets++] = v;
    } else if (!strcmp(o, "--period-us"))
        count = &a->period_us, what = "period";
    else if (!strcmp(o, "-n"))
        count = &a->steps, what = "step count";
    else if (!strcmp(o, "--timer-slack-ns"))
        count = &a->slack_ns, what = "timer slack";
    else if (!strcmp(o, "--fifo"))
        count = &a->fifo, what = "priority", lo = 0, hi = 99;
    else if (!strcmp(o, "--cpu"))
        count = &a->cpu, what = "CPU", lo = 0, hi = 1023;
    else {
        usage();
        return 2;
    }
    if (count && (bench_parse_count(v, what, count) || *count < lo || *count > hi))
        return 2;
    return 0;
}

/* 0 ok, 1 help shown, 2 usage error */
static int parse_args(int argc, char **argv, struct rt_args *a)
{
    memset(a, 0, sizeof *a);
    a->label = "rt", a->backend = "loop", a->iface = "vcan0", a->mode = "realtime";
    a->plant_kind = "sim", a->period_us = 1000, a->steps = 10000, a->slack_ns = -1;
    a->cpu = -1, a->lock_memory = 1;
    owt_sim_opts_default(&a->so);
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
            usage();
            return 1;
        }
        if (!strcmp(o, "--timer-only")) {
            a->only_timer = 1;
            continue;
        }
        if (!strcmp(o, "--no-mlock")) {
            a->lock_memory = 0;
            continue;
        }
        if (i + 1 >= argc) {
            usage();
            return 2;
        }
        int rc = parse_opt(a, o, argv[++i]);
        if (rc)
            return rc;
    }
    a->cpu += 1; /* owt_rt_opts.pin_cpu: CPU + 1, 0 for none */
    a->lockstep = !strcmp(a->mode, "lockstep");
    a->null_plant = !strcmp(a->plant_kind, "null");
    if (!a->only_timer && ((!a->lockstep && strcmp(a->mode, "realtime")) ||
                           (!a->null_plant && strcmp(a->plant_kind, "sim")) ||
                           (!a->cfg_path && !a->null_plant) || !a->dbc_path || !a->map_path)) {
        usage();
        return 2;
    }
    a->so.dt_s = (double)a->period_us * 1e-6;
    return 0;
}

/* The plant, the matrix, the bus and the emulator: 0, or the exit status. */
static int run_setup(const struct rt_args *a, struct rt_run *r)
{
    struct owt_diag d = {0};
    int rc;
    if (!a->null_plant) {
        if (bench_sim_open("owt-bench-rt", a->cfg_path, a->sets, a->n_sets, &a->so, &r->cfg,
                           &r->sim, NULL))
            return 2;
        owt_sim_plant(r->sim, &r->inner);
        r->tp.inner = &r->inner;
    }
    r->tp.dt_s = a->so.dt_s;
    r->tp.every = a->lockstep ? LOCKSTEP_PLANT_SAMPLE : 1;
    r->tp.cap = (size_t)a->steps;
    r->tp.plant_ns = calloc((size_t)a->steps, sizeof *r->tp.plant_ns);
    r->t_ns = calloc((size_t)a->steps, sizeof *r->t_ns);
    if (!r->tp.plant_ns || !r->t_ns)
        return fprintf(stderr, "owt-bench-rt: out of memory\n"), 1;
    r->plant = (struct owt_plant){.ctx = &r->tp, .dt_s = a->so.dt_s, .step = timed_step};
    if ((rc = owt_dbc_load(a->dbc_path, &r->dbc, &d)))
        return print_diag("DBC", rc, &d), 2;
    if ((rc = owt_cfg_load(a->map_path, &r->map, &d)))
        return print_diag("bus mapping", rc, &d), 2;
    struct owt_bus_opts bo = {.fd = 1};
    if (!strcmp(a->backend, "loop")) {
        bo.queue_len = (size_t)a->steps * 16 + 256; /* never read: room for the whole run */
        rc = owt_bus_loop_pair(&bo, &r->bus, &r->peer);
    } else {
        rc = owt_bus_open(a->backend, a->iface, &bo, &r->bus, &d);
    }
    if (rc)
        return print_diag("bus", rc, &d), 1;
    struct owt_emu_setup es = {
        .dbc = r->dbc, .busmap = owt_cfg_root(r->map), .bus = r->bus, .plant = &r->plant};
    owt_emu_params_default(&es.params);
    es.params.mode = a->lockstep ? OWT_EMU_LOCKSTEP : OWT_EMU_REALTIME;
    es.params.watchdog_timeout_s = 3600.0; /* no safe-state transitions while measuring */
    es.params.period_s = a->so.dt_s;
    es.params.lock_memory = a->lock_memory;
    es.params.fifo_priority = (int)a->fifo;
    if ((rc = owt_emu_create(&es, &r->emu, &d)))
        return print_diag("emulator", rc, &d), 2;
    int loop = !strcmp(a->backend, "loop");
    snprintf(r->busname, sizeof r->busname, "%s%s%s", a->backend, loop ? "" : ":",
             loop ? "" : a->iface);
    return 0;
}

static int run_lockstep(const struct rt_args *a, struct rt_run *r)
{
    int rc = lockstep_loop(r->emu, r->bus, a->steps, r->t_ns);
    if (rc) {
        fprintf(stderr, "owt-bench-rt: lock-step stopped at step %llu: %s\n",
                (unsigned long long)owt_emu_step_index(r->emu), owt_strerror(rc));
        return 1;
    }
    /* intervals between consecutive steps: one round trip of the peer each */
    long steps = a->steps;
    size_t n_iv = (size_t)steps - 1;
    double el_s = (double)(r->t_ns[steps - 1] - r->t_ns[0]) * 1e-9;
    for (size_t k = 0; k < n_iv; k++)
        r->t_ns[k] = r->t_ns[k + 1] - r->t_ns[k];
    struct bench_quant qi, qp;
    bench_quantiles(r->t_ns, n_iv, &qi);
    bench_quantiles(r->tp.plant_ns, r->tp.n, &qp);
    const struct owt_emu_counters *lc = owt_emu_counters(r->emu);
    printf("bench lockstep label=%s bus=%s plant=%s steps=%ld elapsed_s=%.4f steps_per_s=%.1f "
           "rtt_median_us=%.2f rtt_p99_us=%.2f rtt_max_us=%.2f plant_median_us=%.2f "
           "tx_per_step=%.2f rx_per_step=%.2f maxrss_kB=%ld\n",
           a->label, r->busname, a->plant_kind, steps, el_s, el_s > 0 ? (double)n_iv / el_s : 0.0,
           qi.median_us, qi.p99_us, qi.max_us, qp.median_us, (double)lc->tx_frames / (double)steps,
           (double)lc->rx_frames / (double)steps, bench_maxrss_kB());
    return 0;
}

/* Real time: owt_emu_run()'s REALTIME loop (owt_rt_setup, owt_rt_clock_start, then
 * owt_rt_wait + owt_emu_step_at per tick), written out here so that every tick's lateness
 * is kept exactly (the runtime's histogram has 1 us bins up to 1 ms, and a step of the
 * full model at 1 kHz is late by more than that). The runtime's own histogram is filled
 * too and its overflow count reported. */
static int run_realtime(const struct rt_args *a, struct rt_run *r)
{
    struct owt_rt_setup_report rep;
    rt_setup(a, &rep);
    static struct owt_rt_hist hist;
    owt_rt_hist_reset(&hist);
    struct owt_rt_clock clk;
    int rc = owt_rt_clock_start(&clk, (int64_t)a->period_us * 1000);
    long ticks = 0;
    while (rc == 0 && ticks < a->steps && !g_stop) {
        int64_t late_ns = 0;
        uint64_t skipped = 0;
        rc = owt_rt_wait(&clk, &hist, &late_ns, &skipped);
        if (rc)
            break;
        r->t_ns[ticks++] = late_ns > 0 ? late_ns : 0;
        rc = owt_emu_step_at(r->emu, clk.now_ns);
    }
    if (rc) {
        fprintf(stderr, "owt-bench-rt: run stopped at step %llu: %s\n",
                (unsigned long long)owt_emu_step_index(r->emu), owt_strerror(rc));
        return 1;
    }
    const struct owt_emu_counters *c = owt_emu_counters(r->emu);
    struct bench_quant ql, qp;
    bench_quantiles(r->t_ns, (size_t)ticks, &ql);
    bench_quantiles(r->tp.plant_ns, r->tp.n, &qp);
    printf("bench rt label=%s bus=%s period_us=%ld steps=%ld late_median_us=%.1f late_p99_us=%.1f "
           "late_max_us=%.1f overruns=%llu skipped=%llu hist_overflow=%llu tx_frames=%llu "
           "tx_full=%llu mlock_errno=%d fifo_errno=%d cpu_errno=%d plant_median_us=%.2f "
           "plant_p99_us=%.2f maxrss_kB=%ld\n",
           a->label, r->busname, a->period_us, ticks, ql.median_us, ql.p99_us, ql.max_us,
           (unsigned long long)clk.overruns, (unsigned long long)clk.skipped,
           (unsigned long long)hist.overflow, (unsigned long long)c->tx_frames,
           (unsigned long long)c->tx_full, rep.mlock_errno, rep.fifo_errno, rep.affinity_errno,
           qp.median_us, qp.p99_us, bench_maxrss_kB());
    return 0;
}

static void run_free(struct rt_run *r)
{
    owt_emu_free(&r->emu);
    owt_bus_close(&r->bus);
    owt_bus_close(&r->peer);
    owt_dbc_free(&r->dbc);
    owt_cfg_free(&r->map);
    owt_sim_free(&r->sim);
    owt_cfg_free(&r->cfg);
    free(r->tp.plant_ns);
    free(r->t_ns);
}

int main(int argc, char **argv)
{
    static struct rt_args a;
    int st = parse_args(argc, argv, &a);
    if (st)
        return st == 1 ? 0 : 2;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    if (a.only_timer)
        return timer_only(&a);
    static struct rt_run r;
    int ret = run_setup(&a, &r);
    if (ret == 0)
        ret = a.lockstep ? run_lockstep(&a, &r) : run_realtime(&a, &r);
    run_free(&r);
    return ret;
}
