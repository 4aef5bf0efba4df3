/* cmd_run.c: `owt-hil run`: the turbine simulator on a CAN bus (docs/design.md 2): loads the
 * turbine configuration (as `owt-hil sim`), the bus settings (config/bus.yaml), the DBC and
 * the signal mapping it names, opens the SocketCAN interface and runs the emulator runtime
 * (owt/emu.h) in real-time, lock-step or as-fast-as-possible mode until the duration is
 * reached or SIGINT/SIGTERM arrives; then flushes the log and prints the summary (every
 * policy counter, and the lateness histogram in real time).
 * Exit status: 0 done, 1 runtime failure (bus down, model error), 2 bad usage or input,
 * 3 done but model outputs were sent clamped to their DBC range (saturated), 128 + signo
 * after a signal. */
#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app_bus_files.h"
#include "app_run_watch.h"
#include "app_struct.h"
#include "owt/bus.h"
#include "owt/cfg.h"
#include "owt/dbc.h"
#include "owt/emu.h"
#include "owt/out.h"
#include "owt/simulator.h"

const char cmd_run_summary[] =
    "run the emulator on a CAN bus (real time, lock-step, as fast as possible)";

int cmd_run(int argc, char **argv);

static volatile sig_atomic_t run_stop; /* the one stop flag: set by the signal handler */

static void on_signal(int signo)
{
    run_stop = signo;
}

static void usage(FILE *f)
{
    fprintf(
        f,
        "usage: owt-hil run --bus IFACE [--fd] [--lockstep | --realtime | --afap]\n"
        "                   [--config FILE] [--bus-config FILE] [--period-ms P] [--duration S]\n"
        "                   [--log FILE] [--fault SPEC]... [--watchdog-s S] [--fifo P] [--cpu N]\n"
        "                   [--set key=value]... [--integrator NAME] [--fixed-base] [--force]\n"
        "                   [--lockstep-retries N] [--lockstep-timeout-s S] [-q]\n"
        "       owt-hil run --check-map [--config FILE] [--bus-config FILE] [--period-ms P]\n"
        "  --config      turbine configuration (default config/default.yaml)\n"
        "  --bus-config  bus settings (default: bus.yaml beside the turbine configuration)\n"
        "  --log FILE    candump -l log of every frame sent and received; applied commands\n"
        "                with their step index go to FILE.cmd.csv (both refused if they exist)\n"
        "  --force       replace an existing --log FILE and FILE.cmd.csv (never through a\n"
        "                symbolic link)\n"
        "  --fault SPEC  KIND:TARGET[,key=value]..., KIND = drop delay repeat corrupt (TX\n"
        "                message by name or id) | freeze noise bias (model output quantity);\n"
        "                keys p= every= ticks= sigma= value= from= until= (docs/bus.md)\n"
        "  --duration S  simulated seconds, at least one step (default: until SIGINT/SIGTERM;\n"
        "                --afap: simulation.duration_s, which must then be > 0)\n"
        "  --lockstep-retries N    stop when one step is re-requested more than N times\n"
        "  --lockstep-timeout-s S  stop when no SYNC came for S seconds (after the first)\n"
        "  --check-map   check the bus configuration, DBC and mapping against the tick (no\n"
        "                bus, no model) and exit: 0 ok, 2 with file:line: reason\n"
        "  -q            no status line (on a terminal, stderr shows one, updated every second)\n"
        "Exit status: 0 done, 1 runtime failure, 2 bad usage or input, 3 done but a model\n"
        "output was sent clamped to its DBC range (warned at its first time, counted per\n"
        "signal in the summary), 128 + N after signal N.\n");
}

struct run_args {
    struct app_struct_args s;
    const char *bus, *bus_config, *log;
    int fd, mode, fifo; /* mode -1: from bus.yaml */
    int cpu;            /* --cpu N: N + 1 (0: not given) */
    int quiet, check_map;
    double period_ms, watchdog_s, ls_timeout_s, ls_retries;
    size_t n_faults;
    const char *faults[OWT_EMU_MAX_FAULTS];
    char turbine_path[PATH_MAX], bus_path[PATH_MAX + 16];
    int n_bus_sets; /* bus.yaml turbine_set, applied before --set */
    char bus_sets[APP_STRUCT_MAX_SETS][256];
};

static int need(int argc, char **argv, int i)
{
    if (i + 1 >= argc) {
        fprintf(stderr, "owt-hil run: %s needs a value\n", argv[i]);
        return -1;
    }
    return 0;
}

static int num(const char *opt, const char *s, double lo, double hi, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    if (errno || end == s || *end || !(*v >= lo && *v <= hi)) {
        fprintf(stderr, "owt-hil run: %s: '%s' is not a number in [%g, %g]\n", opt, s, lo, hi);
        return -1;
    }
    return 0;
}

/* 0 ok, 1 help shown, -1 usage error (printed) */
static int parse(struct run_args *a, int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        int used = app_struct_parse_common(&a->s, argc, argv, &i);
        if (used < 0)
            return -1;
        if (used)
            continue;
        const char *o = argv[i];
        double v;
        if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
            usage(stdout);
            return 1;
        } else if (!strcmp(o, "--fd")) {
            a->fd = 1;
        } else if (!strcmp(o, "-q") || !strcmp(o, "--quiet")) {
            a->quiet = 1;
        } else if (!strcmp(o, "--check-map")) {
            a->check_map = 1;
        } else if (!strcmp(o, "--lockstep")) {
            a->mode = OWT_EMU_LOCKSTEP;
        } else if (!strcmp(o, "--realtime")) {
            a->mode = OWT_EMU_REALTIME;
        } else if (!strcmp(o, "--afap")) {
            a->mode = OWT_EMU_AFAP;
        } else if (!strcmp(o, "--bus") || !strcmp(o, "--bus-config") || !strcmp(o, "--log") ||
                   !strcmp(o, "--fault")) {
            if (need(argc, argv, i) < 0)
                return -1;
            const char *val = argv[++i];
            if (!strcmp(o, "--bus"))
                a->bus = val;
            else if (!strcmp(o, "--bus-config"))
                a->bus_config = val;
            else if (!strcmp(o, "--log"))
                a->log = val;
            else if (a->n_faults == OWT_EMU_MAX_FAULTS) {
                fprintf(stderr, "owt-hil run: at most %d --fault\n", OWT_EMU_MAX_FAULTS);
                return -1;
            } else
                a->faults[a->n_faults++] = val;
        } else if (!strcmp(o, "--period-ms") || !strcmp(o, "--watchdog-s") ||
                   !strcmp(o, "--fifo") || !strcmp(o, "--cpu") ||
                   !strcmp(o, "--lockstep-retries") || !strcmp(o, "--lockstep-timeout-s")) {
            if (need(argc, argv, i) < 0)
                return -1;
            if (!strcmp(o, "--lockstep-retries")) {
                if (num(o, argv[++i], 1, 1e9, &a->ls_retries) < 0)
                    return -1;
            } else if (!strcmp(o, "--lockstep-timeout-s")) {
                if (num(o, argv[++i], 0.01, 1e6, &a->ls_timeout_s) < 0)
                    return -1;
            } else if (!strcmp(o, "--period-ms")) {
                if (num(o, argv[++i], 0.01, 10000, &a->period_ms) < 0)
                    return -1;
            } else if (!strcmp(o, "--watchdog-s")) {
                if (num(o, argv[++i], 1e-4, 1e6, &a->watchdog_s) < 0)
                    return -1;
            } else if (!strcmp(o, "--cpu")) {
                if (num(o, argv[++i], 0, 1023, &v) < 0)
                    return -1;
                if (v != floor(v)) {
                    fprintf(stderr, "owt-hil run: --cpu wants a CPU number 0..1023\n");
                    return -1;
                }
                a->cpu = (int)v + 1;
            } else {
                if (num(o, argv[++i], 1, 99, &v) < 0)
                    return -1;
                a->fifo = (int)v;
            }
        } else {
            fprintf(stderr, "owt-hil run: unknown argument '%s'\n", o);
            return -1;
        }
    }
    if (!a->bus && !a->check_map) {
        fprintf(stderr, "owt-hil run: --bus IFACE is required\n");
        return -1;
    }
    return 0;
}

static void resolve_paths(struct run_args *a)
{
    const char *t =
        a->s.config ? a->s.config : app_default_config(a->turbine_path, sizeof a->turbine_path);
    if (t != a->turbine_path)
        snprintf(a->turbine_path, sizeof a->turbine_path, "%s", t);
    a->s.config = a->turbine_path;
    if (a->bus_config) {
        snprintf(a->bus_path, sizeof a->bus_path, "%s", a->bus_config);
    } else {
        const char *slash = strrchr(a->turbine_path, '/');
        int dir = slash ? (int)(slash - a->turbine_path) : 1;
        snprintf(a->bus_path, sizeof a->bus_path, "%.*s/bus.yaml", dir,
                 slash ? a->turbine_path : ".");
    }
}

static int report(const char *what, const struct owt_diag *d, int rc)
{
    char msg[1200];
    if (d->msg[0])
        fprintf(stderr, "owt-hil run: %s: %s\n", what, owt_diag_format(d, msg, sizeof msg));
    else
        fprintf(stderr, "owt-hil run: %s: %s\n", what, owt_strerror(rc));
    return rc;
}

struct run_ctx {
    struct owt_cfg *turbine, *buscfg, *map;
    struct owt_sim *sim;
    struct owt_dbc *dbc;
    struct owt_bus *bus;
    struct owt_emu *emu;
    struct owt_emu_logger *log;
    struct owt_plant plant;
    struct owt_rt_setup_report rt; /* real time: what owt_rt_setup achieved */
};

static void ctx_free(struct run_ctx *c)
{
    owt_emu_logger_stop(&c->log);
    owt_emu_free(&c->emu);
    owt_bus_close(&c->bus);
    owt_sim_free(&c->sim);
    owt_dbc_free(&c->dbc);
    owt_cfg_free(&c->map);
    owt_cfg_free(&c->buscfg);
    owt_cfg_free(&c->turbine);
}

/* Steps to run: 0 = until SIGINT/SIGTERM, only when no duration applies (real time or
 * lock-step without --duration). A positive duration is at least one step, never 0 by
 * rounding. Returns 0, or 2 after printing why. */
static int steps_for(const struct run_args *a, const struct run_ctx *c,
                     const struct owt_emu_params *p, uint64_t *max_steps)
{
    *max_steps = 0;
    if (!(a->s.duration_s > 0) && p->mode != OWT_EMU_AFAP)
        return 0;
    double dur = a->s.duration_s > 0 ? a->s.duration_s : owt_sim_duration_s(c->sim);
    if (!(dur > 0)) {
        fprintf(stderr,
                "owt-hil run: --afap needs a duration > 0: give --duration S or "
                "simulation.duration_s (it is %g, and as fast as possible would never end)\n",
                dur);
        return 2;
    }
    double n = dur / p->period_s;
    if (!(n <= 1e15)) {
        fprintf(stderr, "owt-hil run: --duration %g s is %g steps of %g s: too many\n", dur, n,
                p->period_s);
        return 2;
    }
    *max_steps = n < 1 ? 1 : (uint64_t)llround(n);
    return 0;
}

/* The log's header (docs/bus.md 4.7): what `owt-hil resim LOG` needs to rebuild this run
 * -- the turbine configuration and its --set overrides, the bus configuration, DBC and
 * mapping (absolute paths), the CAN format, mode, step, watchdog, fault seed and every
 * fault. Comment lines, skipped by candump readers. Returns a malloc'ed string or NULL. */
static char *log_header(const struct run_args *a, const struct owt_emu_params *p,
                        const char *dbc_path, const char *map_path)
{
    static const char *const modes[] = {"realtime", "lockstep", "afap"};
    size_t cap = 4096 + (size_t)(a->s.n_sets + a->n_bus_sets) * 1100 +
                 p->n_faults * (OWT_EMU_FAULT_TEXT_MAX + 16);
    char *h = malloc(cap);
    if (!h)
        return NULL;
    char rp[PATH_MAX];
    size_t n = 0;
#define ADD(...) (n += (size_t)snprintf(h + n, n < cap ? cap - n : 0, __VA_ARGS__))
    ADD("# owt-hil run log: the run's configuration, read by owt-hil resim (docs/bus.md 4.7)\n");
    ADD("# config: %s\n", realpath(a->s.config, rp) ? rp : a->s.config);
    for (int i = 0; i < a->n_bus_sets; i++)
        ADD("# set: %.255s\n", a->bus_sets[i]);
    for (int i = 0; i < a->s.n_sets; i++)
        ADD("# set: %.1024s\n", a->s.sets[i]);
    ADD("# bus_config: %s\n", realpath(a->bus_path, rp) ? rp : a->bus_path);
    ADD("# dbc: %s\n", realpath(dbc_path, rp) ? rp : dbc_path);
    ADD("# busmap: %s\n", realpath(map_path, rp) ? rp : map_path);
    ADD("# fd: %d\n# mode: %s\n# period_s: %.17g\n# watchdog_timeout_s: %.17g\n", a->fd,
        modes[p->mode], p->period_s, p->watchdog_timeout_s);
    ADD("# out_of_range: %s\n# fault_seed: %" PRIu64 "\n",
        p->range_policy == OWT_EMU_REJECT ? "reject" : "clamp", p->seed);
    for (size_t i = 0; i < p->n_faults; i++)
        ADD("# fault: %s\n", p->faults[i].text);
#undef ADD
    if (n >= cap) {
        free(h);
        return NULL;
    }
    return h;
}

/* The bus configuration's turbine overrides (`turbine_set`), then the command line's --set
 * again (it wins); they go into the log header as set lines, in this order. */
static int turbine_sets(struct run_args *a, struct run_ctx *c, const struct owt_cfg_node *root,
                        struct owt_diag *d)
{
    int rc = 0;
    const struct owt_cfg_node *ts = owt_cfg_child(root, "turbine_set");
    if (ts && owt_cfg_kind(ts) != OWT_CFG_SEQ)
        rc = owt_cfg_error(ts, d, "turbine_set: expected a list of key=value");
    for (size_t i = 0; rc == 0 && ts && i < owt_cfg_len(ts); i++) {
        const struct owt_cfg_node *it = owt_cfg_item(ts, i);
        const char *kv = owt_cfg_scalar(it);
        owt_cfg_mark_used(it);
        if (!kv)
            rc = owt_cfg_error(it, d, "turbine_set: expected key=value");
        else if (a->n_bus_sets == APP_STRUCT_MAX_SETS)
            rc = owt_cfg_error(it, d, "turbine_set: more than %d entries", APP_STRUCT_MAX_SETS);
        else if ((rc = owt_cfg_set(c->turbine, kv, d)) == 0)
            snprintf(a->bus_sets[a->n_bus_sets++], sizeof a->bus_sets[0], "%s", kv);
    }
    for (int i = 0; rc == 0 && i < a->s.n_sets; i++)
        rc = owt_cfg_set(c->turbine, a->s.sets[i], d);
    return rc;
}

/* Commands the configuration makes inert: said at start-up; the EmuStatus_Faults bits. */
static uint32_t inert_commands(const struct run_ctx *c)
{
    int damper_off, torque_off;
    uint32_t bits = app_inert_bits(c->turbine, &damper_off, &torque_off);
    if (damper_off)
        fprintf(stderr, "owt-hil run: note: turbine.damper.enabled is false: DamperCmd is "
                        "accepted and echoed but moves nothing (EmuStatus_Faults bit 9)\n");
    if (torque_off)
        fprintf(stderr, "owt-hil run: note: simulation.rotor_speed_dof is false: the rotor "
                        "speed is prescribed, GenTorqueCmd is applied and reported but "
                        "changes no motion (EmuStatus_Faults bit 10)\n");
    return bits;
}

enum { RUN_CHECKED = 10 }; /* --check-map: the checks passed, nothing was built */

/* Everything before the loop. Returns 0, 1 (runtime failure), 2 (bad input) or
 * RUN_CHECKED. */
static int setup(struct run_args *a, struct run_ctx *c, struct owt_emu_params *p,
                 uint64_t *max_steps)
{
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    struct app_bus_files bf;
    const char *dbc_path = bf.dbc, *map_path = bf.busmap;
    char cmd_path[PATH_MAX + 16];
    owt_emu_params_default(p);
    const unsigned oflags = OWT_OUT_DIRECT | (a->s.force ? OWT_OUT_FORCE : 0);
    int rc;
    /* inputs and outputs checked before anything is built or opened: the turbine
     * configuration first (an error names the path given), the outputs, the bus
     * configuration, DBC and mapping; then the model, the bus, the emulator */
    if ((rc = app_struct_load(&a->s, "run", &c->turbine)) != 0)
        return rc;
    if (a->log) {
        snprintf(cmd_path, sizeof cmd_path, "%s.cmd.csv", a->log);
        if ((rc = owt_out_check(a->log, oflags, &d)) < 0 ||
            (rc = owt_out_check(cmd_path, oflags, &d)) < 0)
            return report("--log", &d, rc), 2;
    }
    rc = owt_cfg_load(a->bus_path, &c->buscfg, &d);
    const struct owt_cfg_node *root = rc == 0 ? owt_cfg_root(c->buscfg) : NULL;
    if (rc == 0)
        rc = owt_emu_params_from_cfg(root, p, &d);
    if (rc == 0)
        rc = app_bus_files_read(root, OWT_CFG_REQUIRED, &bf, &d);
    if (rc == 0)
        rc = turbine_sets(a, c, root, &d);
    if (rc == 0)
        rc = owt_cfg_check_unused(c->buscfg, &d);
    if (rc < 0)
        return report("bus configuration", &d, rc), 2;
    for (size_t i = 0; i < a->n_faults; i++) {
        if (p->n_faults == OWT_EMU_MAX_FAULTS) {
            fprintf(stderr, "owt-hil run: more than %d faults\n", OWT_EMU_MAX_FAULTS);
            return 2;
        }
        if ((rc = owt_emu_fault_parse(a->faults[i], &p->faults[p->n_faults++], &d)) < 0)
            return report("--fault", &d, rc), 2;
    }
    if (a->mode >= 0)
        p->mode = a->mode;
    if (a->watchdog_s > 0)
        p->watchdog_timeout_s = a->watchdog_s;
    if (a->fifo > 0)
        p->fifo_priority = a->fifo;
    if (a->cpu > 0)
        p->pin_cpu = a->cpu;
    if (a->ls_retries > 0)
        p->lockstep_retries = (uint32_t)a->ls_retries;
    if (a->ls_timeout_s > 0)
        p->lockstep_timeout_s = a->ls_timeout_s;
    if ((rc = owt_dbc_load(dbc_path, &c->dbc, &d)) < 0)
        return report("DBC", &d, rc), 2;
    if ((rc = owt_cfg_load(map_path, &c->map, &d)) < 0)
        return report("mapping", &d, rc), 2;
    /* the simulator's step is the tick: --period-ms overrides both, else the config's dt_s */
    if (a->period_ms > 0)
        a->s.opts.dt_s = a->period_ms * 1e-3;
    /* the mapping against the DBC and the tick, before the model is built */
    {
        struct owt_emu_params cp = *p;
        cp.period_s = a->s.opts.dt_s;
        if (!(cp.period_s > 0) &&
            (rc = owt_cfg_get_double(owt_cfg_child(owt_cfg_root(c->turbine), "simulation"), "dt_s",
                                     OWT_CFG_OPTIONAL, 0.01, 1e-5, 10, &cp.period_s, &d)) < 0)
            return report("configuration", &d, rc), 2;
        if ((rc = owt_emu_check_map(c->dbc, owt_cfg_root(c->map), &cp, &d)) < 0)
            return report("mapping", &d, rc), rc == OWT_E_NOMEM ? 1 : 2;
        if (a->check_map) {
            const struct owt_cfg_node *mr = owt_cfg_root(c->map);
            printf("mapping ok: %s against %s at a %g ms tick: %zu TX and %zu RX messages\n",
                   map_path, dbc_path, cp.period_s * 1e3, owt_cfg_len(owt_cfg_child(mr, "tx")),
                   owt_cfg_len(owt_cfg_child(mr, "rx")));
            return RUN_CHECKED;
        }
    }
    p->status_bits |= inert_commands(c);
    if ((rc = app_struct_build(&a->s, "run", &c->turbine, &c->sim)) != 0)
        return rc;
    owt_sim_plant(c->sim, &c->plant);
    p->period_s = owt_sim_dt_s(c->sim);
    if ((rc = steps_for(a, c, p, max_steps)) != 0)
        return rc;
    struct owt_bus_opts bo = {.fd = a->fd, .err_frames = 1};
    if ((rc = owt_bus_open("socketcan", a->bus, &bo, &c->bus, &d)) < 0)
        return report("bus", &d, rc), rc == OWT_E_CONFIG ? 2 : 1;
    struct owt_emu_setup s = {.dbc = c->dbc,
                              .busmap = owt_cfg_root(c->map),
                              .bus = c->bus,
                              .plant = &c->plant,
                              .params = *p};
    if ((rc = owt_emu_create(&s, &c->emu, &d)) == 0)
        rc = owt_cfg_check_unused(c->map, &d);
    if (rc < 0)
        return report("mapping", &d, rc), rc == OWT_E_NOMEM ? 1 : 2;
    if (a->log) {
        char *hdr = log_header(a, p, dbc_path, map_path);
        if (!hdr)
            return fprintf(stderr, "owt-hil run: log header: out of memory\n"), 1;
        rc = owt_emu_logger_open_header(c->emu, a->log, cmd_path, a->bus, oflags & ~OWT_OUT_DIRECT,
                                        hdr, &c->log, &d);
        free(hdr);
        if (rc < 0)
            return report("log", &d, rc), rc == -EEXIST ? 2 : 1;
    }
    return 0;
}

/* The plant's own divergence errors, worded as `owt-hil sim` words them. */
static int model_diverged(int why, int rc)
{
    return why == OWT_EMU_STOP_MODEL &&
           (rc == OWT_E_RANGE || rc == OWT_E_SOLVER || rc == OWT_E_SOLVER_CONV);
}

/* Real time: the process set-up asked for and what of it was permitted (owt/rt.h). */
static void print_rt_setup(FILE *f, const struct owt_rt_setup_report *r,
                           const struct owt_emu_params *p)
{
    fprintf(f, "rt_memory_locked: %s%s\n",
            !p->lock_memory  ? "no (not asked)"
            : r->mlock_errno ? "no, not permitted: "
                             : "yes",
            p->lock_memory && r->mlock_errno ? strerror(r->mlock_errno) : "");
    if (p->fifo_priority <= 0)
        fprintf(f, "rt_scheduler: SCHED_OTHER (not asked)\n");
    else if (r->fifo_errno)
        fprintf(f, "rt_scheduler: SCHED_OTHER (SCHED_FIFO %d not permitted: %s)\n",
                p->fifo_priority, strerror(r->fifo_errno));
    else
        fprintf(f, "rt_scheduler: SCHED_FIFO %d\n", p->fifo_priority);
    if (p->pin_cpu <= 0)
        fprintf(f, "rt_cpu: any (not asked)\n");
    else if (r->affinity_errno)
        fprintf(f, "rt_cpu: any (CPU %d not permitted: %s)\n", p->pin_cpu - 1,
                strerror(r->affinity_errno));
    else
        fprintf(f, "rt_cpu: %d\n", p->pin_cpu - 1);
    fprintf(f, "rt_timer_slack_ns: %s%s\n", r->slack_errno ? "default, not set: " : "1",
            r->slack_errno ? strerror(r->slack_errno) : "");
}

static void print_summary(FILE *f, const struct run_ctx *c, const struct owt_emu_params *p, int rc)
{
    static const char *const modes[] = {"realtime", "lockstep", "afap"};
    const struct owt_emu_counters *k = owt_emu_counters(c->emu);
    const struct owt_bus_stats *b = owt_bus_stats(c->bus);
    fprintf(f, "owt-hil run summary\n");
    fprintf(f, "mode: %s\nperiod_s: %g\nsteps: %" PRIu64 "\nsim_time_s: %.6f\n", modes[p->mode],
            p->period_s, k->steps, (double)k->steps * p->period_s);
    int why = owt_emu_stop_reason(c->emu, NULL);
    size_t nsat = owt_emu_saturated_count(c->emu);
    fprintf(f, "status: %s\n",
            rc == 0 && nsat ? "saturated (model outputs sent clamped to their DBC range)"
            : rc == 0       ? "ok"
            : why == OWT_EMU_STOP_DIVERGED || model_diverged(why, rc) ? "model diverged"
            : why == OWT_EMU_STOP_RETRIES ? "lock-step: step re-requested too often"
            : why == OWT_EMU_STOP_SILENT  ? "lock-step: no SYNC (master gone)"
                                          : owt_strerror(rc));
#define P(name) fprintf(f, #name ": %" PRIu64 "\n", k->name)
    P(tx_frames);
    P(tx_full);
    P(tx_errors);
    P(tx_resent);
    P(tx_withheld);
    P(tx_saturated);
    P(rx_frames);
    P(rx_commands);
    P(cmd_applied);
    P(rx_sync);
    P(rx_heartbeat);
    P(rx_duplicates);
    P(rx_sync_dup);
    P(rx_sync_deferred);
    P(rx_sync_late);
    P(rx_budget_stops);
    P(lockstep_stops);
    P(rx_unknown);
    P(rx_bad_len);
    P(rx_bad_crc);
    P(rx_bad_counter);
    P(rx_range_clamped);
    P(rx_range_rejected);
    P(rx_nonfinite);
    P(rx_bad_mode);
    P(rx_err_frames);
    P(rx_bus_errors);
    P(watchdog_trips);
    P(watchdog_clears);
    P(hb_trips);
    P(cmd_ignored);
    P(overruns);
    P(skipped_deadlines);
    P(fault_dropped);
    P(fault_delayed);
    P(fault_repeated);
    P(fault_corrupted);
    P(fault_delay_overflow);
    P(log_dropped);
#undef P
    /* one line per saturated signal, in the order of their first saturation */
    fprintf(f, "saturated_signals: %zu\n", nsat);
    for (size_t i = 0; i < nsat; i++) {
        struct owt_emu_saturation s;
        if (owt_emu_saturated(c->emu, i, &s) == 0)
            fprintf(f,
                    "saturated: %s.%s %s frames %" PRIu64
                    " first_t_s %.6f lowest %.9g highest %.9g "
                    "range [%.9g|%.9g] unit %s\n",
                    s.message, s.signal, s.quantity, s.count,
                    (double)(s.first_step + 1) * p->period_s, s.lowest_dbc, s.highest_dbc,
                    s.range_min_dbc, s.range_max_dbc, s.unit[0] ? s.unit : "-");
    }
    fprintf(f, "bus_tx_invalid: %" PRIu64 "\nbus_rx_bad: %" PRIu64 "\n", b->tx_invalid, b->rx_bad);
    /* the flood figure: every frame offered to the socket is read or dropped by the kernel,
     * and every frame read is accepted, a duplicate, deferred, rejected for one reason,
     * of an unknown id or an error frame (each counted once) */
    uint64_t accepted = k->rx_commands + k->rx_sync + k->rx_heartbeat;
    uint64_t lockstep = k->rx_duplicates + k->rx_sync_dup + k->rx_sync_deferred + k->rx_sync_late;
    uint64_t rejected = k->rx_bad_len + k->rx_bad_crc + k->rx_bad_counter + k->rx_range_rejected +
                        k->rx_nonfinite + k->rx_bad_mode;
    fprintf(f,
            "rx_kernel_dropped: %" PRIu64 "\nrx_offered: %" PRIu64 "\nrx_accepted: %" PRIu64
            "\nrx_rejected: %" PRIu64 "\n",
            b->rx_dropped, k->rx_frames + b->rx_dropped, accepted, rejected);
    fprintf(f,
            "flood: offered %" PRIu64 " = read %" PRIu64 " + dropped by the kernel %" PRIu64
            "; read = accepted %" PRIu64 " (commands %" PRIu64 ", sync %" PRIu64
            ", heartbeat %" PRIu64 ") + lock-step repeats %" PRIu64 " (duplicates %" PRIu64
            ", sync again %" PRIu64 ", sync deferred %" PRIu64 ", sync after the end %" PRIu64
            ") + rejected %" PRIu64 " (length %" PRIu64 ", crc %" PRIu64 ", counter %" PRIu64
            ", range %" PRIu64 ", non-finite %" PRIu64 ", mode %" PRIu64 ") + unknown id %" PRIu64
            " + error frames %" PRIu64 "%s\n",
            k->rx_frames + b->rx_dropped, k->rx_frames, b->rx_dropped, accepted, k->rx_commands,
            k->rx_sync, k->rx_heartbeat, lockstep, k->rx_duplicates, k->rx_sync_dup,
            k->rx_sync_deferred, k->rx_sync_late, rejected, k->rx_bad_len, k->rx_bad_crc,
            k->rx_bad_counter, k->rx_range_rejected, k->rx_nonfinite, k->rx_bad_mode, k->rx_unknown,
            k->rx_err_frames,
            accepted + lockstep + rejected + k->rx_unknown + k->rx_err_frames == k->rx_frames
                ? ""
                : " (MISMATCH)");
    fprintf(f, "safe_state: %s\n", (owt_emu_flags(c->emu) & OWT_EMU_F_WATCHDOG) ? "yes" : "no");
    if (p->mode != OWT_EMU_REALTIME)
        return;
    print_rt_setup(f, &c->rt, p);
    const struct owt_rt_hist *h = owt_emu_hist(c->emu);
    fprintf(f, "lateness_samples: %" PRIu64 "\nlateness_max_us: %.3f\nlateness_mean_us: %.3f\n",
            h->count, (double)h->max_ns * 1e-3,
            h->count ? (double)h->sum_ns / (double)h->count * 1e-3 : 0.0);
    fprintf(f, "lateness_p50_us: %.0f\nlateness_p99_us: %.0f\nlateness_p999_us: %.0f\n",
            (double)owt_rt_hist_quantile_ns(h, 0.5) * 1e-3,
            (double)owt_rt_hist_quantile_ns(h, 0.99) * 1e-3,
            (double)owt_rt_hist_quantile_ns(h, 0.999) * 1e-3);
    fprintf(f, "lateness_overflow_ge_%dus: %" PRIu64 "\n", OWT_RT_HIST_BINS, h->overflow);
    fprintf(f, "lateness_hist_us:"); /* bin:count of the non-empty 1-us bins */
    for (int i = 0; i < OWT_RT_HIST_BINS; i++)
        if (h->bin[i])
            fprintf(f, " %d:%" PRIu64, i, h->bin[i]);
    fprintf(f, "\n");
}

/* Real time: memory lock, SCHED_FIFO, CPU and timer slack for the loop's thread (owt_emu_run
 * applies the same again), each failure a warning: the run goes on. */
static void rt_prepare(const struct owt_emu_params *p, struct owt_rt_setup_report *rep)
{
    struct owt_rt_opts ro = {
        .lock_memory = p->lock_memory, .fifo_priority = p->fifo_priority, .pin_cpu = p->pin_cpu};
    owt_rt_setup(&ro, rep);
    if (rep->mlock_errno)
        fprintf(stderr,
                "owt-hil run: warning: mlockall failed (%s): memory is not locked, page "
                "faults may delay ticks\n",
                strerror(rep->mlock_errno));
    if (rep->fifo_errno)
        fprintf(stderr,
                "owt-hil run: warning: SCHED_FIFO priority %d not permitted (%s): running "
                "as SCHED_OTHER (needs CAP_SYS_NICE or an rtprio limit)\n",
                p->fifo_priority, strerror(rep->fifo_errno));
    if (rep->affinity_errno)
        fprintf(stderr,
                "owt-hil run: warning: CPU %d not permitted (%s): the loop runs on any CPU\n",
                p->pin_cpu - 1, strerror(rep->affinity_errno));
    if (rep->slack_errno)
        fprintf(stderr,
                "owt-hil run: warning: timer slack of 1 ns not set (%s): wake-ups may be up "
                "to 50 us late\n",
                strerror(rep->slack_errno));
}

int cmd_run(int argc, char **argv)
{
    struct run_args a;
    memset(&a, 0, sizeof a);
    app_struct_args_init(&a.s);
    a.mode = -1;
    int prc = parse(&a, argc, argv);
    if (prc)
        return prc > 0 ? 0 : (usage(stderr), 2);
    resolve_paths(&a);
    /* the stop signals are caught from here on, start-up included: a signal before the loop
     * lets start-up finish (logs created with their headers), skips the loop and still
     * prints the summary. They are unblocked in case the parent left them blocked. */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal; /* no SA_RESTART: poll/nanosleep return, the loop checks */
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigset_t ss;
    sigemptyset(&ss);
    sigaddset(&ss, SIGINT);
    sigaddset(&ss, SIGTERM);
    sigprocmask(SIG_UNBLOCK, &ss, NULL);
    struct run_ctx c;
    memset(&c, 0, sizeof c);
    struct owt_emu_params p;
    uint64_t max_steps = 0;
    int status = setup(&a, &c, &p, &max_steps);
    if (status == RUN_CHECKED) {
        ctx_free(&c);
        return 0;
    }
    if (status) {
        ctx_free(&c);
        if (run_stop)
            fprintf(stderr, "owt-hil run: stopped by signal %d during start-up\n", (int)run_stop);
        return status;
    }
    /* the watcher thread first: it keeps SCHED_OTHER and every CPU (a thread inherits them) */
    struct app_watch *watch = NULL;
    struct app_watch_opts wo = {
        .period_s = p.period_s, .mode = p.mode, .status_line = !a.quiet && isatty(STDERR_FILENO)};
    int watching = app_watch_start(c.emu, &wo, &watch) == 0;
    if (p.mode == OWT_EMU_REALTIME) /* before the loop, so the warnings come first */
        rt_prepare(&p, &c.rt);
    fprintf(stderr, "owt-hil run: %s on %s, step %g s, %s\n",
            p.mode == OWT_EMU_REALTIME   ? "real time"
            : p.mode == OWT_EMU_LOCKSTEP ? "lock-step"
                                         : "as fast as possible",
            a.bus, p.period_s, max_steps ? "until the duration" : "until SIGINT/SIGTERM");
    int rc = run_stop ? 0 : owt_emu_run(c.emu, &run_stop, max_steps, NULL);
    app_watch_stop(&watch); /* prints the warnings still due */
    for (size_t i = 0; !watching && i < owt_emu_saturated_count(c.emu); i++) {
        struct owt_emu_saturation s; /* no thread: the warnings after the loop */
        if (owt_emu_saturated(c.emu, i, &s) == 0)
            app_watch_warn_saturation(&s, p.period_s);
    }
    int frc = owt_emu_finish(c.emu); /* what is still queued is read and counted */
    if (frc < 0 && frc != OWT_E_BUSDOWN)
        fprintf(stderr, "owt-hil run: warning: reading the bus's final counters: %s\n",
                owt_strerror(frc));
    int log_rc = owt_emu_logger_stop(&c.log);
    size_t nsat = owt_emu_saturated_count(c.emu);
    print_summary(stdout, &c, &p, rc);
    fflush(stdout);
    uint64_t at;
    int why = owt_emu_stop_reason(c.emu, &at);
    if (rc < 0 && why == OWT_EMU_STOP_DIVERGED)
        fprintf(stderr,
                "owt-hil run: model diverged at t = %.6f s (step %" PRIu64 "): a model "
                "output is not finite; nothing of that step was sent but the status, the "
                "logs end with the last finite state\n",
                (double)(at + 1) * p.period_s, at);
    else if (rc < 0 && why == OWT_EMU_STOP_MODEL)
        fprintf(stderr,
                "owt-hil run: model %s at t = %.6f s (step %" PRIu64 "): %s; nothing of "
                "that step was sent but the status, the logs end with the last finite "
                "state\n",
                model_diverged(why, rc) ? "diverged" : "failed", (double)(at + 1) * p.period_s, at,
                owt_strerror(rc));
    else if (rc < 0 && why == OWT_EMU_STOP_RETRIES)
        fprintf(stderr,
                "owt-hil run: lock-step: step %" PRIu64 " was re-requested more than %u "
                "times without completing: stopped in the safe state\n",
                at, p.lockstep_retries);
    else if (rc < 0 && why == OWT_EMU_STOP_SILENT)
        fprintf(stderr,
                "owt-hil run: lock-step: no SYNC for %g s while waiting for step %" PRIu64
                ": the master is gone; stopped in the safe state\n",
                p.lockstep_timeout_s, at);
    else if (rc < 0)
        fprintf(stderr, "owt-hil run: stopped: %s\n", owt_strerror(rc));
    else if (run_stop && owt_emu_counters(c.emu)->steps == 0)
        fprintf(stderr, "owt-hil run: stopped by signal %d before the first step\n", (int)run_stop);
    if (log_rc < 0)
        fprintf(stderr, "owt-hil run: writing the log failed: %s\n", owt_strerror(log_rc));
    ctx_free(&c);
    if (run_stop)
        return 128 + run_stop;
    return rc < 0 || log_rc < 0 ? 1 : nsat ? 3 : 0;
}
