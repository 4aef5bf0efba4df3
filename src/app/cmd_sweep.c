/* cmd_sweep.c: `owt-hil sweep`: design-load-case sweeps (docs/sweeps.md). The cases of a
 * sweep file (app_sweep.c) run in worker processes (fork/exec of this program with
 * --case-index), each writing only its own folder, so the results do not depend on --jobs
 * or on the order of completion; then the aggregation. A case runs in this process:
 * controller none as `owt-hil sim --config case.yaml`, the reference controller closed in
 * lock-step through the loop backend (owt/ctl_loop.h), or with --bus IFACE as the two
 * processes `owt-hil run --lockstep` + `owt-ctl --lockstep` on that bus. --slurm writes and
 * submits an sbatch job array of the same --case-index runs and a dependent aggregation.
 * Exit 0 done, 1 a case or the submission failed, 2 bad usage or input. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "app_experiment.h"
#include "app_loop.h"
#include "app_proc.h"
#include "app_struct.h"
#include "app_sweep.h"
#include "owt/cfg.h"
#include "owt/ctl.h"
#include "owt/ctl_loop.h"
#include "owt/dbc.h"
#include "owt/emu.h"
#include "owt/out.h"
#include "owt/rt.h"
#include "owt/simulator.h"

const char cmd_sweep_summary[] =
    "run a design-load-case sweep (in process, on --jobs workers, or on Slurm) and aggregate DELs";

int cmd_sweep(int argc, char **argv);
int cmd_sim(int argc, char **argv);

struct sw_args {
    const char *file, *out, *bus, *aggregate, *partition, *time_limit;
    long jobs, case_index, array_max;
    int force, slurm;
};

static void sw_usage(FILE *f)
{
    fprintf(
        f,
        "usage: owt-hil sweep FILE [--jobs N] [--out DIR] [--force] [--bus IFACE]\n"
        "       owt-hil sweep FILE --case-index I [--out DIR] [--force] [--bus IFACE]\n"
        "       owt-hil sweep FILE --slurm [--out DIR] [--partition P] [--time T] [--array-max K]\n"
        "       owt-hil sweep --aggregate DIR\n"
        "  FILE: a sweep (YAML, `sweep:` with factors or a case table) or a CSV case table\n"
        "  (docs/sweeps.md). Each case gets DIR/cases/NAME/ (case.yaml, command.txt, time\n"
        "  series, metrics.csv); then DIR/metrics.csv, lifetime.csv, report.md, plots/.\n"
        "  --jobs N       N worker processes (default 1); results do not depend on N\n"
        "  --out DIR      default out/sweep; created, or must be empty unless --force\n"
        "  --case-index I run case I only (what a Slurm array task runs)\n"
        "  --bus IFACE    cases with a controller run as owt-hil run + owt-ctl on IFACE\n"
        "                 (lock-step, two processes; one case at a time)\n"
        "  --slurm        write DIR/slurm/*.sbatch, submit the array (sbatch, or $OWT_SBATCH)\n"
        "                 and the aggregation with --dependency=afterok\n"
        "  --aggregate DIR  aggregate the cases of an earlier run\n");
}

static int diag_fail(const char *what, const struct owt_diag *d, int rc, int status)
{
    char msg[1200];
    fprintf(stderr, "owt-hil sweep: %s: %s\n", what,
            d && d->msg[0] ? owt_diag_format(d, msg, sizeof msg) : owt_strerror(rc));
    return status;
}

/* ------------------------------------------------------------------- one case ---- */

struct sw_case_files {
    char dir[SW_PATH + 64], yaml[SW_PATH + 96], ctl[SW_PATH + 96], bus[SW_PATH + 96],
        log[SW_PATH + 96], ts[SW_PATH + 96], bus_csv[SW_PATH + 96], metrics[SW_PATH + 96],
        cmd[SW_PATH + 96], ctl_csv[SW_PATH + 96];
};

static int write_cfg(const char *path, const struct owt_cfg *cfg, const char *comment)
{
    struct owt_out o;
    int rc = owt_out_open(&o, path, OWT_OUT_FORCE, NULL);
    if (rc)
        return rc;
    fprintf(o.f, "# %s\n", comment);
    sw_cfg_write(o.f, owt_cfg_root(cfg));
    return owt_out_commit(&o, NULL);
}

/* Load path, apply the overrides, write the effective document to out. */
static int effective(const char *path, char (*sets)[SW_SET], size_t n, const char *out,
                     const char *comment, struct owt_cfg **keep, struct owt_diag *d)
{
    struct owt_cfg *cfg = NULL;
    int rc = owt_cfg_load(path, &cfg, d);
    for (size_t i = 0; !rc && i < n; i++)
        rc = owt_cfg_set(cfg, sets[i], d);
    if (!rc && (rc = write_cfg(out, cfg, comment)))
        owt_diag_set(d, rc, out, 0, "cannot write");
    if (!rc && keep)
        *keep = cfg;
    else
        owt_cfg_free(&cfg);
    return rc;
}

static double cfg_num(const struct owt_cfg *cfg, const char *key)
{
    const char *s = owt_cfg_scalar(owt_cfg_child(owt_cfg_root(cfg), key));
    return s ? strtod(s, NULL) : NAN;
}

/* Plant outputs per step, in the columns of `owt-hil sim`'s timeseries.csv (t_s, the
 * outputs of owt/quantities.h) */
static void ts_header(FILE *f)
{
    fprintf(f, "%s", owt_sim_outputs[0].name);
    for (size_t c = 1; c < owt_sim_outputs_count; c++)
        fprintf(f, ",%s", owt_sim_outputs[c].name);
    fputc('\n', f);
}

static void ts_row(FILE *f, const struct owt_sim_out *o)
{
    fprintf(f, "%.6f", o->t_s);
    for (size_t c = 1; c < owt_sim_outputs_count; c++) {
        double v;
        memcpy(&v, (const char *)o + owt_sim_outputs[c].offset, sizeof v);
        fprintf(f, ",%.9g", v);
    }
    fputc('\n', f);
}

/* The reference controller closed through the loop backend (owt/ctl_loop.h). */
static int run_inproc(const struct sw_case_files *cf)
{
    struct app_struct_args a;
    app_struct_args_init(&a);
    a.config = cf->yaml;
    struct owt_cfg *cfg = NULL;
    struct owt_sim *sim = NULL;
    struct owt_emu_logger *lg = NULL;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int st = app_struct_open(&a, "sweep", &cfg, &sim);
    if (st)
        return st;
    struct owt_plant plant;
    owt_sim_plant(sim, &plant);
    struct app_loop l;
    int rc = app_loop_read_bus(&l, cf->bus, &d);
    if (!rc) { /* the inert-command status bits, as owt-hil run sets them for this turbine */
        int damper_off, torque_off;
        l.ls.params.status_bits = app_inert_bits(cfg, &damper_off, &torque_off);
    }
    if (!rc)
        rc = app_loop_load_ctl(&l, cf->ctl, &d);
    if (!rc) /* owt-ctl --dt, as the bus path passes it */
        rc = app_loop_create(&l, owt_sim_dt_s(sim), &plant, &d);
    struct owt_ctl_loop *loop = l.loop;
    if (!rc)
        rc = owt_emu_logger_open(owt_ctl_loop_emu(loop), cf->log, NULL, "loop", OWT_OUT_FORCE, &lg,
                                 &d);
    struct owt_out o;
    memset(&o, 0, sizeof o);
    if (!rc)
        rc = owt_out_open(&o, cf->ts, OWT_OUT_FORCE, &d);
    if (rc) {
        st = diag_fail(cf->dir, &d, rc, 2);
        goto out;
    }
    ts_header(o.f);
    unsigned long long n = (unsigned long long)llround(owt_sim_duration_s(sim) / owt_sim_dt_s(sim));
    for (unsigned long long k = 0; k < n && !rc; k++) {
        if ((rc = owt_ctl_loop_step(loop)) == 0)
            ts_row(o.f, owt_emu_output(owt_ctl_loop_emu(loop)));
    }
    owt_ctl_loop_finish(loop);
    int lrc = owt_emu_logger_stop(&lg);
    if (owt_emu_saturated_count(owt_ctl_loop_emu(loop)))
        fprintf(stderr,
                "owt-hil sweep: %s: warning: %zu model output signals were sent saturated "
                "(clamped to their DBC range), as owt-hil run reports with exit 3\n",
                cf->dir, owt_emu_saturated_count(owt_ctl_loop_emu(loop)));
    if (rc || lrc) {
        /* the rows up to the last finite state are kept, as `owt-hil sim` keeps them */
        owt_out_commit(&o, NULL);
        fprintf(stderr, "owt-hil sweep: %s: closed loop stopped at step %llu: %s\n", cf->dir,
                (unsigned long long)owt_emu_step_index(owt_ctl_loop_emu(loop)),
                owt_strerror(rc ? rc : lrc));
        st = 1;
        goto out;
    }
    if ((rc = owt_out_commit(&o, &d))) {
        st = diag_fail(cf->ts, &d, rc, 1);
        goto out;
    }
    st = 0;
out:
    owt_emu_logger_stop(&lg);
    owt_out_abort(&o);
    app_loop_free(&l);
    owt_sim_free(&sim);
    owt_cfg_free(&cfg);
    return st;
}

/* The two-process HIL path: owt-hil run --lockstep and owt-ctl --lockstep on iface. */
static int run_bus(const struct sw_case_files *cf, const char *iface, const char *dbc_path,
                   const char *map_path, double duration_s, double dt_s)
{
    char hil[PATH_MAX], ctl[PATH_MAX + 16], dur[64], steps[64], dt[64], eout[SW_PATH + 96],
        cout[SW_PATH + 96];
    app_self_exe(hil, sizeof hil);
    snprintf(ctl, sizeof ctl, "%s", hil);
    char *sl = strrchr(ctl, '/');
    snprintf(sl ? sl + 1 : ctl, sizeof ctl - (size_t)(sl ? sl + 1 - ctl : 0), "owt-ctl");
    unsigned long long n = (unsigned long long)llround(duration_s / dt_s);
    snprintf(dur, sizeof dur, "%.9g", duration_s);
    snprintf(steps, sizeof steps, "%llu", n);
    snprintf(dt, sizeof dt, "%.9g", dt_s);
    snprintf(eout, sizeof eout, "%s/emu.out", cf->dir);
    snprintf(cout, sizeof cout, "%s/ctl.out", cf->dir);
    char *ev[] = {hil,
                  "run",
                  "--bus",
                  (char *)iface,
                  "--lockstep",
                  "--config",
                  (char *)cf->yaml,
                  "--bus-config",
                  (char *)cf->bus,
                  "--duration",
                  dur,
                  "--log",
                  (char *)cf->log,
                  "--force",
                  NULL};
    char *cv[] = {ctl,           "--bus",
                  (char *)iface, "--lockstep",
                  "--steps",     steps,
                  "--dt",        dt,
                  "--config",    (char *)cf->ctl,
                  "--dbc",       (char *)dbc_path,
                  "--map",       (char *)map_path,
                  "--csv",       (char *)cf->ctl_csv,
                  "--force",     NULL};
    pid_t pe = app_spawn(ev, eout, NULL);
    if (pe < 0)
        return 1;
    pid_t pc = app_spawn(cv, cout, NULL);
    if (pc < 0) {
        kill(pe, SIGTERM);
        app_wait(pe);
        return 1;
    }
    int sc = app_wait(pc);
    if (sc)
        kill(pe, SIGTERM);
    int se = app_wait(pe);
    if (se == 3) { /* done; some outputs went out clamped to their DBC range (emu.out) */
        fprintf(stderr, "owt-hil sweep: %s: warning: model outputs were sent saturated (see %s)\n",
                cf->dir, eout);
        se = 0;
    }
    if (sc || se) {
        fprintf(stderr, "owt-hil sweep: %s: owt-ctl exit %d (%s), owt-hil run exit %d (%s)\n",
                cf->dir, sc, cout, se, eout);
        return 1;
    }
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    size_t rows;
    int rc = exp_log_to_csv(cf->log, dbc_path, map_path, dt_s, cf->ts, &rows, &d);
    return rc ? diag_fail(cf->log, &d, rc, 1) : 0;
}

static const char *x_discon_lib, *x_discon_in; /* the sweep's DISCON controller */
static double x_discon_dt;

static int write_command(const struct sw_case_files *cf, const struct sw_args *x, size_t i,
                         int controller, const char *dbc, const char *map, double dur, double dt)
{
    struct owt_out o;
    if (owt_out_open(&o, cf->cmd, OWT_OUT_FORCE, NULL))
        return 1;
    char exe[PATH_MAX], file[PATH_MAX], out[PATH_MAX];
    app_self_exe(exe, sizeof exe);
    if (!realpath(x->file, file))
        snprintf(file, sizeof file, "%s", x->file);
    if (!realpath(x->out, out))
        snprintf(out, sizeof out, "%s", x->out);
    fprintf(o.f, "# this case, as the sweep ran it:\n%s sweep %s --case-index %zu --out %s%s%s\n",
            exe, file, i, out, x->bus ? " --bus " : "", x->bus ? x->bus : "");
    if (controller == SW_CTL_NONE) {
        fprintf(o.f, "# the same from this folder alone:\n%s sim --config %s --out DIR\n", exe,
                cf->yaml);
    } else if (controller == SW_CTL_DISCON) {
        fprintf(o.f,
                "# the same from this folder alone:\n%s sim --config %s --out DIR --discon %s "
                "--discon-infile %s",
                exe, cf->yaml, x_discon_lib, x_discon_in);
        if (x_discon_dt > 0)
            fprintf(o.f, " --discon-dt %.17g", x_discon_dt);
        fputc('\n', o.f);
    } else {
        fprintf(o.f,
                "# the same as two processes on a bus (lock-step):\n"
                "%s run --lockstep --bus vcan0 --config %s --bus-config %s --duration %.9g "
                "--log emu.log &\n",
                exe, cf->yaml, cf->bus, dur);
        fprintf(o.f,
                "%.*sowt-ctl --lockstep --bus vcan0 --steps %llu --dt %.9g --config %s --dbc %s "
                "--map %s\n",
                (int)(strrchr(exe, '/') ? strrchr(exe, '/') - exe + 1 : 0), exe,
                (unsigned long long)llround(dur / dt), dt, cf->ctl, dbc, map);
    }
    return owt_out_commit(&o, NULL) ? 1 : 0;
}

/* The case's run as its controller asks: `owt-hil sim` (none, or a DISCON library in process),
 * the two processes on --bus, or the reference law in process. The exit status. */
static int run_controller(const struct sw_spec *s, const struct sw_args *x, const struct sw_case *c,
                          const struct sw_case_files *cf, const char *dbc, const char *map,
                          double dur, double dt)
{
    int st;
    if (c->controller == SW_CTL_NONE) {
        char *av[] = {"sim",     "--config", (char *)cf->yaml, "--out", (char *)cf->dir,
                      "--force", NULL};
        fflush(stdout);
        st = cmd_sim(6, av);
    } else if (c->controller == SW_CTL_DISCON) {
        /* the DISCON host's own in-process loop (app_discon.c), as `owt-hil sim --discon` */
        char ddt[64];
        snprintf(ddt, sizeof ddt, "%.17g", s->discon_dt_s);
        char *av[] = {"sim",
                      "--config",
                      (char *)cf->yaml,
                      "--out",
                      (char *)cf->dir,
                      "--force",
                      "--discon",
                      (char *)s->discon_lib,
                      "--discon-infile",
                      (char *)s->discon_infile,
                      "--discon-dt",
                      ddt,
                      NULL};
        if (!(s->discon_dt_s > 0))
            av[10] = NULL; /* the plant step */
        fflush(stdout);
        st = cmd_sim(s->discon_dt_s > 0 ? 12 : 10, av);
    } else if (x->bus) {
        st = run_bus(cf, x->bus, dbc, map, dur, dt);
    } else {
        st = run_inproc(cf);
    }
    return st;
}

static int run_case(const struct sw_spec *s, const struct sw_args *x, size_t i)
{
    const struct sw_case *c = &s->cases[i];
    struct sw_case_files cf;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    char dir[SW_PATH + 16];
    snprintf(dir, sizeof dir, "%s/cases", x->out);
    if (app_mkdirs(dir))
        return fprintf(stderr, "owt-hil sweep: cannot create %s\n", dir), 1;
    if (snprintf(cf.dir, sizeof cf.dir, "%s/%s", dir, c->label) >= (int)sizeof cf.dir)
        return fprintf(stderr, "owt-hil sweep: case path too long\n"), 2;
    int rc = owt_out_dir(cf.dir, x->force ? OWT_OUT_FORCE : 0, &d);
    if (rc)
        return diag_fail("case folder", &d, rc, 2);
#define F(field, name) snprintf(cf.field, sizeof cf.field, "%s/" name, cf.dir)
    F(yaml, "case.yaml");
    F(ctl, "ctl.yaml");
    F(bus, "bus.yaml");
    F(log, "emu.log");
    F(ts, "timeseries.csv");
    F(bus_csv, "bus.csv");
    F(metrics, "metrics.csv");
    F(cmd, "command.txt");
    F(ctl_csv, "ctl.csv");
#undef F
    /* the sweep's step and duration first, then the case's overrides */
    char(*sets)[SW_SET] = calloc(c->n_set + 2, sizeof *sets);
    if (!sets)
        return 1;
    size_t ns = 0;
    if (s->dt_s > 0)
        snprintf(sets[ns++], SW_SET, "simulation.dt_s=%.17g", s->dt_s);
    if (s->duration_s > 0)
        snprintf(sets[ns++], SW_SET, "simulation.duration_s=%.17g", s->duration_s);
    memcpy(sets[ns], c->set, c->n_set * sizeof *sets);
    ns += c->n_set;
    struct owt_cfg *eff = NULL;
    char comment[SW_SET + 64];
    snprintf(comment, sizeof comment, "owt-hil sweep case %zu (%s): the effective configuration", i,
             c->label);
    rc = effective(c->emu_config, sets, ns, cf.yaml, comment, &eff, &d);
    free(sets);
    if (rc)
        return diag_fail(c->label, &d, rc, 2);
    struct sw_metrics m;
    memset(&m, 0, sizeof m);
    m.index = i;
    snprintf(m.label, sizeof m.label, "%s", c->label);
    snprintf(m.group, sizeof m.group, "%s", c->group);
    m.speed_mps = cfg_num(eff, s->speed_key);
    m.seed = cfg_num(eff, s->seed_key);
    double dur = cfg_num(eff, "simulation.duration_s"), dt = cfg_num(eff, "simulation.dt_s");
    owt_cfg_free(&eff);
    struct app_bus_files bf = {.dbc = "", .busmap = ""};
    const char *dbc = bf.dbc, *map = bf.busmap;
    x_discon_lib = s->discon_lib;
    x_discon_in = s->discon_infile;
    x_discon_dt = s->discon_dt_s;
    if (c->controller == SW_CTL_REF) {
        snprintf(comment, sizeof comment, "owt-hil sweep case %zu (%s): the controller", i,
                 c->label);
        if ((rc = effective(s->ctl_config, c->ctl_set, c->n_ctl_set, cf.ctl, comment, NULL, &d)))
            return diag_fail(c->label, &d, rc, 2);
        snprintf(comment, sizeof comment, "owt-hil sweep case %zu (%s): the bus settings", i,
                 c->label);
        struct owt_cfg *bc = NULL;
        if ((rc = effective(s->bus_config, NULL, 0, cf.bus, comment, &bc, &d)))
            return diag_fail(c->label, &d, rc, 2);
        rc = app_bus_files_read(owt_cfg_root(bc), OWT_CFG_REQUIRED, &bf, &d);
        owt_cfg_free(&bc);
        if (rc)
            return diag_fail(cf.bus, &d, rc, 2);
    }
    if (write_command(&cf, x, i, c->controller, dbc, map, dur, dt))
        return fprintf(stderr, "owt-hil sweep: %s: cannot write\n", cf.cmd), 1;
    int st = run_controller(s, x, c, &cf, dbc, map, dur, dt);
    if (st)
        return st;
    if (c->controller == SW_CTL_REF) { /* the emulator's frames decoded, in both paths */
        size_t rows;
        if ((rc = exp_log_to_csv(cf.log, dbc, map, dt, cf.bus_csv, &rows, &d)))
            return diag_fail(cf.log, &d, rc, 1);
    }
    if ((rc = sw_metrics_from_csv(cf.ts, s->settle_s, &m, &d)))
        return diag_fail(cf.ts, &d, rc, 1);
    if ((rc = sw_metrics_write(cf.metrics, &m)))
        return diag_fail(cf.metrics, NULL, rc, 1);
    return 0;
}

/* ------------------------------------------------------------- the whole sweep ---- */

/* dir/sweep.yaml: what --aggregate needs (deterministic: no time, no host). */
static int write_run(const struct sw_spec *s, const char *out, unsigned flags)
{
    char p[SW_PATH + 32];
    snprintf(p, sizeof p, "%s/sweep.yaml", out);
    struct owt_out o;
    int rc = owt_out_open(&o, p, flags, NULL);
    if (rc)
        return rc;
    fprintf(o.f,
            "# written by owt-hil sweep; read by owt-hil sweep --aggregate\nsweep_run:\n  title: ");
    char t[SW_SET];
    size_t k = 0;
    for (const char *c = s->title; *c && k + 1 < sizeof t; c++)
        t[k++] = (*c == '"' || *c == '\\' || (unsigned char)*c < 0x20) ? '_' : *c;
    t[k] = 0;
    fprintf(o.f, "\"%s\"\n  mean_speed_mps: %.17g\n  cases:\n", t, s->mean_speed_mps);
    for (size_t i = 0; i < s->n_cases; i++)
        fprintf(o.f, "    - %s\n", s->cases[i].label);
    return owt_out_commit(&o, NULL);
}

static double now_s(void)
{
    return (double)owt_rt_now_ns() * 1e-9;
}

static int run_all(const struct sw_spec *s, const struct sw_args *x)
{
    char exe[PATH_MAX], logs[SW_PATH + 16];
    app_self_exe(exe, sizeof exe);
    snprintf(logs, sizeof logs, "%s/logs", x->out);
    if (app_mkdirs(logs))
        return fprintf(stderr, "owt-hil sweep: cannot create %s\n", logs), 1;
    size_t n = s->n_cases, next = 0, done = 0, failed = 0, running = 0;
    long jobs = x->jobs < 1 ? 1 : x->jobs;
    if (x->bus)
        jobs = 1; /* one bus: one lock-step pair at a time */
    pid_t *pid = calloc(n ? n : 1, sizeof *pid);
    if (!pid)
        return 1;
    int tty = isatty(2);
    double t0 = now_s();
    fprintf(stderr, "owt-hil sweep: %s: %zu cases, %ld worker%s%s%s\n", s->title, n, jobs,
            jobs == 1 ? "" : "s", x->bus ? ", bus " : ", in process", x->bus ? x->bus : "");
    while (done < n) {
        while (next < n && (long)running < jobs) {
            char idx[32], lp[SW_PATH + 160];
            snprintf(idx, sizeof idx, "%zu", next);
            snprintf(lp, sizeof lp, "%s/%s.log", logs, s->cases[next].label);
            char *av[12] = {exe, "sweep", (char *)x->file, "--case-index",
                            idx, "--out", (char *)x->out};
            int ac = 7;
            if (x->force)
                av[ac++] = "--force";
            if (x->bus) {
                av[ac++] = "--bus";
                av[ac++] = (char *)x->bus;
            }
            av[ac] = NULL;
            fflush(stderr);
            if ((pid[next] = app_spawn(av, lp, NULL)) < 0) {
                fprintf(stderr, "owt-hil sweep: fork: %s\n", strerror(errno));
                pid[next] = 0;
                failed++;
                done++;
            } else {
                running++;
            }
            next++;
        }
        int st = 0;
        pid_t p = wait(&st);
        if (p < 0) {
            if (errno == EINTR)
                continue;
            break;
        }
        size_t i = 0;
        while (i < n && pid[i] != p)
            i++;
        if (i == n)
            continue;
        running--;
        done++;
        int code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        if (code) {
            failed++;
            fprintf(stderr, "%sowt-hil sweep: case %zu (%s) failed, exit %d: see %s/%s.log\n",
                    tty ? "\n" : "", i, s->cases[i].label, code, logs, s->cases[i].label);
        }
        double el = now_s() - t0, eta = el / (double)done * (double)(n - done);
        if (tty)
            fprintf(stderr, "\r[%zu/%zu] %zu running, %zu failed, %.0f s elapsed, ETA %.0f s   ",
                    done, n, running, failed, el, eta);
        else
            fprintf(stderr, "[%zu/%zu] %s %s (%.1f s elapsed, ETA %.0f s)\n", done, n,
                    s->cases[i].label, code ? "FAILED" : "done", el, eta);
    }
    if (tty)
        fputc('\n', stderr);
    free(pid);
    if (failed) {
        fprintf(stderr, "owt-hil sweep: %zu of %zu cases failed; not aggregated\n", failed, n);
        return 1;
    }
    return 0;
}

static int parse_long(const char *opt, const char *v, long lo, long hi, long *out)
{
    char *end;
    errno = 0;
    long n = strtol(v, &end, 10);
    if (errno || end == v || *end || n < lo || n > hi) {
        fprintf(stderr, "owt-hil sweep: %s wants an integer in [%ld, %ld]\n", opt, lo, hi);
        return -1;
    }
    *out = n;
    return 0;
}

int cmd_sweep(int argc, char **argv)
{
    struct sw_args x;
    memset(&x, 0, sizeof x);
    x.out = "out/sweep";
    x.jobs = 1;
    x.case_index = -1;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
            sw_usage(stdout);
            return 0;
        }
        if (!strcmp(o, "--force")) {
            x.force = 1;
            continue;
        }
        if (!strcmp(o, "--slurm")) {
            x.slurm = 1;
            continue;
        }
        int takes = !strcmp(o, "--jobs") || !strcmp(o, "--out") || !strcmp(o, "--case-index") ||
                    !strcmp(o, "--bus") || !strcmp(o, "--aggregate") || !strcmp(o, "--partition") ||
                    !strcmp(o, "--time") || !strcmp(o, "--array-max");
        if (takes && (i + 1 >= argc || !argv[i + 1][0])) {
            fprintf(stderr, "owt-hil sweep: %s needs a value\n", o);
            return 2;
        }
        const char *v = takes ? argv[++i] : ""; /* "" (never read) keeps the analyzer sure */
        if (!strcmp(o, "--jobs")) {
            if (parse_long(o, v, 1, 1024, &x.jobs))
                return 2;
        } else if (!strcmp(o, "--case-index")) {
            if (parse_long(o, v, 0, SW_MAX_CASES - 1, &x.case_index))
                return 2;
        } else if (!strcmp(o, "--array-max")) {
            if (parse_long(o, v, 1, 100000, &x.array_max))
                return 2;
        } else if (!strcmp(o, "--out")) {
            x.out = v;
        } else if (!strcmp(o, "--bus")) {
            x.bus = v;
        } else if (!strcmp(o, "--aggregate")) {
            x.aggregate = v;
        } else if (!strcmp(o, "--partition")) {
            x.partition = v;
        } else if (!strcmp(o, "--time")) {
            x.time_limit = v;
        } else if (o[0] != '-' && !x.file) {
            x.file = o;
        } else {
            fprintf(stderr, "owt-hil sweep: bad argument '%s'\n", o);
            sw_usage(stderr);
            return 2;
        }
    }
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    if (x.aggregate) {
        if (x.file)
            return fprintf(stderr, "owt-hil sweep: --aggregate DIR takes no FILE\n"), 2;
        int rc = sw_aggregate(x.aggregate, &d);
        if (rc)
            return diag_fail("aggregate", &d, rc, rc == OWT_E_NOMEM ? 1 : 2);
        printf("metrics: %s/metrics.csv\nlifetime: %s/lifetime.csv\nreport: %s/report.md\n",
               x.aggregate, x.aggregate, x.aggregate);
        return 0;
    }
    if (!x.file) {
        sw_usage(stderr);
        return 2;
    }
    if (strlen(x.out) > SW_PATH - 200)
        return fprintf(stderr, "owt-hil sweep: --out path too long\n"), 2;
    struct sw_spec s;
    int rc = sw_load(x.file, &s, &d);
    if (rc)
        return diag_fail("sweep file", &d, rc, 2);
    int st = 0;
    if (s.n_cases == 0) {
        fprintf(stderr, "owt-hil sweep: %s has no cases\n", x.file);
        st = 2;
    } else if (x.case_index >= 0) {
        if ((size_t)x.case_index >= s.n_cases) {
            fprintf(stderr, "owt-hil sweep: --case-index %ld: the sweep has %zu cases (0-%zu)\n",
                    x.case_index, s.n_cases, s.n_cases - 1);
            st = 2;
        } else if (app_mkdirs(x.out)) {
            fprintf(stderr, "owt-hil sweep: cannot create %s\n", x.out);
            st = 1;
        } else {
            write_run(&s, x.out, 0); /* absent: written once (the same bytes from any task) */
            st = run_case(&s, &x, (size_t)x.case_index);
        }
    } else {
        const char *sl = strrchr(x.out, '/');
        char parent[SW_PATH];
        if (sl && sl != x.out) {
            snprintf(parent, sizeof parent, "%.*s", (int)(sl - x.out), x.out);
            app_mkdirs(parent);
        }
        if ((rc = owt_out_dir(x.out, x.force ? OWT_OUT_FORCE : 0, &d))) {
            st = diag_fail("--out", &d, rc, 2);
        } else if ((rc = write_run(&s, x.out, OWT_OUT_FORCE))) {
            st = diag_fail("sweep.yaml", NULL, rc, 1);
        } else if (x.slurm) {
            st = sw_submit(&s, x.file, x.out, x.partition, x.time_limit, x.array_max);
        } else if ((st = run_all(&s, &x)) == 0) {
            if ((rc = sw_aggregate(x.out, &d)))
                st = diag_fail("aggregate", &d, rc, 1);
            else
                printf("metrics: %s/metrics.csv\nlifetime: %s/lifetime.csv\nreport: %s/report.md\n",
                       x.out, x.out, x.out);
        }
    }
    sw_spec_free(&s);
    return st;
}
