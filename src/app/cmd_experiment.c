/* cmd_experiment.c: `owt-hil experiment FILE`: a matrix of closed-loop cases, each run as
 * two processes on the bus, lock-step so that the results do not depend on timing: the
 * emulator (`owt-hil run --lockstep`, this program) and the reference controller (`owt-ctl
 * --lockstep`, found beside this program), started with fork/exec and waited for. Per case
 * the emulator's candump log is decoded into a time series (app_experiment.c), the metrics
 * are computed, and a progress line is printed; then metrics.csv, the plots (time history and
 * spectrum of each case against its baseline, tools/plot-spectra with gnuplot) and
 * report.md are written to --out. Exit 0 done, 1 a case failed, 2 bad usage or input. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <fcntl.h>
#include <unistd.h>

#include "app_experiment.h"
#include "app_proc.h"
#include "app_progress.h"
#include "owt/ctl.h"
#include "owt/out.h"

const char cmd_experiment_summary[] =
    "run a matrix of closed-loop damper cases (emulator + owt-ctl or a DISCON library, lock-step)";

#define EX_ARGV 192
/* seconds owt-ctl and owt-discon wait for the answer to their first SYNC: the emulator
 * builds the model and the turbulent wind field first (a 610 s field took over 30 s, the
 * default, with three experiments at once in the guest on a loaded host). Both back their
 * first-SYNC re-sends off from --retry-ms to 1 s meanwhile (ecu_backoff_next, docs/bus.md
 * 4.5), so a long wait queues a few dozen copies, not hundreds; and a case ends at once
 * when the emulator fails to start (run_case), not after this timeout. */
#define EX_START_TIMEOUT "600"

struct ex_args {
    const char *file, *bus, *out;
    int quick, force;
};

static void ex_usage(FILE *f)
{
    fprintf(f,
            "usage: owt-hil experiment FILE [--bus IFACE] [--out DIR] [--quick] [--force]\n"
            "                          [--progress]\n"
            "  Runs every case of the experiment FILE (docs/experiments.md) as `owt-hil run\n"
            "  --lockstep` + `owt-ctl --lockstep` on IFACE (default vcan0), then writes "
            "DIR/metrics.csv,\n"
            "  DIR/plots/*.png and DIR/report.md (default DIR: out/experiment). --quick runs the\n"
            "  options marked quick for quick_duration_s. DIR is created, or must be empty;\n"
            "  --force writes into a non-empty DIR, replacing the files of an earlier run (never\n"
            "  through a symbolic link). Progress and ETA go to stderr on a terminal, or with\n"
            "  --progress.\n");
}

static void self_dir(char *buf, size_t size)
{
    ssize_t n = readlink("/proc/self/exe", buf, size - 1);
    if (n <= 0) {
        snprintf(buf, size, ".");
        return;
    }
    buf[n] = 0;
    char *s = strrchr(buf, '/');
    if (s)
        *s = 0;
}

/* Wait for pid; after grace_s seconds send SIGTERM, then SIGKILL. Returns the exit status
 * (128 + signo when killed by a signal). */
static int reap(pid_t pid, double grace_s)
{
    int status = 0;
    struct timespec ts = {0, 20000000};
    double waited = 0;
    int termed = 0;
    for (;;) {
        pid_t r = waitpid(pid, &status, grace_s > 0 ? WNOHANG : 0);
        if (r == pid)
            break;
        if (r < 0 && errno != EINTR)
            return 127;
        if (grace_s > 0) {
            nanosleep(&ts, NULL);
            waited += 0.02;
            if (waited > grace_s && termed < 2) {
                kill(pid, termed ? SIGKILL : SIGTERM);
                termed++;
                waited = grace_s - 5;
            }
        }
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/* Wait for a case's two processes. The controller normally ends first (after its last
 * step); the emulator then stops by itself, and a stuck one is terminated after 60 s (5 s when
 * the controller failed). An emulator that exits with an error first (a bad mapping, a bus
 * that cannot be opened) ends the case at once: the controller, which would wait for its
 * start-up answer for minutes, is terminated. */
static void reap_case(pid_t pe, pid_t pc, int *se, int *sc)
{
    int status = 0;
    struct timespec ts = {0, 20000000};
    for (;;) {
        pid_t r = waitpid(pc, &status, WNOHANG);
        if (r == pc) {
            *sc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            *se = reap(pe, *sc == 0 ? 60 : 5);
            return;
        }
        if (r < 0 && errno != EINTR) {
            *sc = 127;
            *se = reap(pe, 5);
            return;
        }
        r = waitpid(pe, &status, WNOHANG);
        if (r == pe) {
            *se = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
            /* a finished emulator leaves the controller its last answers; a failed one not */
            *sc = reap(pc, *se == 0 ? 60 : 0.1);
            return;
        }
        nanosleep(&ts, NULL);
    }
}

struct ex_ctx {
    struct ex_args a;
    struct exp_spec s;
    struct exp_case c[EXP_MAX_CASES];
    struct exp_metrics m[EXP_MAX_CASES];
    char plots[EXP_MAX_CASES][EXP_PATH];
    char csv[EXP_MAX_CASES][EXP_PATH];
    char dir[PATH_MAX];
};

/* the paths and argument vectors of one case: the emulator's (ev) and the controller's (cv) */
struct ex_run {
    char cdir[EXP_PATH], log[EXP_PATH + 16], eout[EXP_PATH + 16], cout[EXP_PATH + 16],
        ccsv[EXP_PATH + 16], hil[PATH_MAX + 16], ctl[PATH_MAX + 16], dur[64], steps[64], dt[64],
        per[64], dtset[96];
    char dexe[PATH_MAX + 16], dinf[EXP_PATH + 16], ainf[PATH_MAX], alib[PATH_MAX], adbc[PATH_MAX],
        amap[PATH_MAX];
    char *ev[EX_ARGV], *cv[EX_ARGV];
};

/* the case folder and the file names in it, the step count and the period as text */
static int case_paths(struct ex_ctx *x, size_t i, double duration_s, struct ex_run *r)
{
    const struct exp_spec *s = &x->s;
    snprintf(r->cdir, sizeof r->cdir, "%s/cases/%s", x->a.out, x->c[i].label);
    if (app_mkdirs(r->cdir)) {
        fprintf(stderr, "experiment: cannot create %s\n", r->cdir);
        return 1;
    }
    snprintf(r->log, sizeof r->log, "%s/emu.log", r->cdir);
    snprintf(r->eout, sizeof r->eout, "%s/emu.out", r->cdir);
    snprintf(r->cout, sizeof r->cout, "%s/ctl.out", r->cdir);
    snprintf(r->ccsv, sizeof r->ccsv, "%s/ctl.csv", r->cdir);
    if (snprintf(x->csv[i], sizeof x->csv[i], "%s/timeseries.csv", r->cdir) >=
        (int)sizeof x->csv[i]) {
        fprintf(stderr, "experiment: output path too long\n");
        return 1;
    }
    snprintf(r->hil, sizeof r->hil, "%s/owt-hil", x->dir);
    snprintf(r->ctl, sizeof r->ctl, "%s/owt-ctl", x->dir);
    unsigned long long n = (unsigned long long)llround(duration_s / s->dt_s);
    snprintf(r->dur, sizeof r->dur, "%.9g", (double)n * s->dt_s);
    snprintf(r->steps, sizeof r->steps, "%llu", n);
    snprintf(r->dt, sizeof r->dt, "%.9g", s->dt_s);
    snprintf(r->per, sizeof r->per, "%.9g", s->dt_s * 1e3);
    snprintf(r->dtset, sizeof r->dtset, "simulation.dt_s=%.9g", s->dt_s);
    return 0;
}

/* option d of case c: 0 the common one, else the case's choice in dimension d - 1 */
static const struct exp_option *case_option(const struct exp_spec *s, const struct exp_case *c,
                                            size_t d)
{
    return d == 0 ? &s->common : &s->dim[d - 1].opt[c->opt[d - 1]];
}

/* `owt-hil run --lockstep` with the case's --set overrides */
static int emu_argv(const struct ex_ctx *x, const struct exp_case *c, struct ex_run *r)
{
    const struct exp_spec *s = &x->s;
    char **ev = r->ev;
    size_t k = 0;
    const char *fixed[] = {r->hil,     "run",         "--bus",        x->a.bus,      "--lockstep",
                           "--config", s->emu_config, "--bus-config", s->bus_config, "--period-ms",
                           r->per,     "--duration",  r->dur,         "--log",       r->log,
                           "--force",  "--set",       r->dtset};
    for (size_t j = 0; j < sizeof fixed / sizeof fixed[0]; j++)
        ev[k++] = (char *)fixed[j];
    for (size_t d = 0; d <= s->n_dim; d++) {
        const struct exp_option *o = case_option(s, c, d);
        for (size_t j = 0; j < o->n_set && k + 3 < EX_ARGV; j++) {
            ev[k++] = "--set";
            ev[k++] = (char *)o->set[j];
        }
    }
    ev[k] = NULL;
    if (k + 3 >= EX_ARGV) {
        fprintf(stderr, "experiment: too many --set for case %s\n", c->label);
        return 1;
    }
    return 0;
}

/* `owt-ctl --lockstep` with the case's damper mode, configuration and --set overrides */
static void ctl_argv(const struct ex_ctx *x, const struct exp_case *c, struct ex_run *r)
{
    const struct exp_spec *s = &x->s;
    char **cv = r->cv;
    const char *cfixed[] = {
        r->ctl, "--bus", x->a.bus, "--lockstep", "--steps", r->steps, "--dt", r->dt,
        /* the first answer waits for the emulator's start-up (wind
                             * field, start: static), which a loaded machine slows */
        "--timeout", "600", "--mode", owt_ctl_damper_mode_name(c->ctl_mode), "--config",
        c->ctl_config, "--dbc", s->dbc, "--map", s->busmap, "--csv", r->ccsv,
        "--force"}; /* inside the checked output directory, as the log */
    size_t kc = 0;
    for (size_t j = 0; j < sizeof cfixed / sizeof cfixed[0]; j++)
        cv[kc++] = (char *)cfixed[j];
    for (size_t d = 0; d <= s->n_dim; d++) {
        const struct exp_option *o = case_option(s, c, d);
        for (size_t j = 0; j < o->n_ctl_set && kc + 3 < EX_ARGV; j++) {
            cv[kc++] = "--set";
            cv[kc++] = (char *)o->ctl_set[j];
        }
    }
    cv[kc] = NULL;
}

/* a DISCON library instead of owt-ctl: owt-discon in the case folder (the library's own
 * files go there), with the parameter file's discon_set copy when there is one */
static int discon_argv(const struct ex_ctx *x, const struct exp_case *c, struct ex_run *r)
{
    const struct exp_spec *s = &x->s;
    char(*all)[EXP_SET] = calloc(EXP_MAX_SETS * (EXP_MAX_DIMS + 1), EXP_SET);
    size_t ns = 0;
    for (size_t d = 0; all && d <= s->n_dim; d++) {
        const struct exp_option *o = case_option(s, c, d);
        for (size_t j = 0; j < o->n_discon_set; j++)
            memcpy(all[ns++], o->discon_set[j], EXP_SET);
    }
    snprintf(r->dinf, sizeof r->dinf, "%s", c->discon_infile);
    if (all && ns) {
        struct owt_diag dd = {0};
        char m2[1200];
        snprintf(r->dinf, sizeof r->dinf, "%s/DISCON.IN", r->cdir);
        if (exp_discon_infile_write(c->discon_infile, r->dinf, (const char(*)[EXP_SET])all, ns,
                                    &dd)) {
            fprintf(stderr, "experiment: case %s: %s\n", c->label,
                    owt_diag_format(&dd, m2, sizeof m2));
            free(all);
            return 1;
        }
    }
    free(all);
    /* owt-discon runs in the case folder: every path absolute */
    if (!realpath(r->dinf, r->ainf) || !realpath(c->discon, r->alib) ||
        !realpath(s->dbc, r->adbc) || !realpath(s->busmap, r->amap)) {
        fprintf(stderr, "experiment: case %s: %s: %s\n", c->label, c->discon, strerror(errno));
        return 1;
    }
    snprintf(r->dexe, sizeof r->dexe, "%s/owt-discon", x->dir);
    size_t kc = 0;
    const char *dfixed[] = {r->dexe,    "--bus",     x->a.bus,        "--lockstep", "--steps",
                            r->steps,   "--dt",      r->dt,           "--lib",      r->alib,
                            "--infile", r->ainf,     "--dbc",         r->adbc,      "--map",
                            r->amap,    "--timeout", EX_START_TIMEOUT};
    for (size_t j = 0; j < sizeof dfixed / sizeof dfixed[0]; j++)
        r->cv[kc++] = (char *)dfixed[j];
    r->cv[kc] = NULL;
    return 0;
}

/* both processes of a case, then its log decoded into timeseries.csv and its metrics */
static int run_case(struct ex_ctx *x, size_t i, double duration_s)
{
    const struct exp_spec *s = &x->s;
    const struct exp_case *c = &x->c[i];
    struct ex_run *r = calloc(1, sizeof *r);
    if (!r)
        return 1;
    int st = 1;
    if (case_paths(x, i, duration_s, r) || emu_argv(x, c, r))
        goto done;
    ctl_argv(x, c, r);
    if (c->discon && discon_argv(x, c, r))
        goto done;
    pid_t pe = app_spawn(r->ev, r->eout, NULL);
    if (pe < 0) {
        fprintf(stderr, "experiment: fork: %s\n", strerror(errno));
        goto done;
    }
    pid_t pc = app_spawn(r->cv, r->cout, c->discon ? r->cdir : NULL);
    if (pc < 0) {
        kill(pe, SIGTERM);
        reap(pe, 0);
        goto done;
    }
    int sc, se;
    reap_case(pe, pc, &se, &sc);
    if (sc || se) {
        fprintf(stderr, "experiment: case %s failed: %s exit %d (%s), owt-hil run exit %d (%s)\n",
                c->label, c->discon ? "owt-discon" : "owt-ctl", sc, r->cout, se, r->eout);
        goto done;
    }
    struct owt_diag d = {0};
    char msg[1200];
    size_t rows;
    int rc = exp_log_to_csv(r->log, s->dbc, s->busmap, s->dt_s, x->csv[i], &rows, &d);
    if (!rc)
        rc = exp_metrics_from_csv(x->csv[i], s, &x->m[i], &d);
    if (rc) {
        fprintf(stderr, "experiment: case %s: %s\n", c->label,
                owt_diag_format(&d, msg, sizeof msg));
        goto done;
    }
    st = 0;
done:
    free(r);
    return st;
}

static void plot_case(struct ex_ctx *x, size_t i)
{
    char tool[PATH_MAX + 64], out[EXP_PATH + 64], hil[PATH_MAX + 16], t0[64], a1[EXP_PATH + 80],
        a2[EXP_PATH + 80], title[EXP_SET + 64];
    const char *env = getenv("OWT_PLOT_SPECTRA");
    if (env && *env)
        snprintf(tool, sizeof tool, "%s", env);
    else
        snprintf(tool, sizeof tool, "%s/../tools/plot-spectra", x->dir);
    x->plots[i][0] = 0;
    int b = x->c[i].baseline;
    if (b < 0 || access(tool, X_OK))
        return;
    snprintf(hil, sizeof hil, "%s/owt-hil", x->dir);
    snprintf(out, sizeof out, "%s/plots/%s.png", x->a.out, x->c[i].label);
    snprintf(t0, sizeof t0, "%.9g", x->s.settle_s);
    snprintf(a1, sizeof a1, "%s=%s", x->csv[b], x->c[b].label);
    snprintf(a2, sizeof a2, "%s=%s", x->csv[i], x->c[i].label);
    snprintf(title, sizeof title, "nacelle fore-aft displacement: %s vs %s", x->c[i].label,
             x->c[b].label);
    char plog[EXP_PATH + 64];
    snprintf(plog, sizeof plog, "%s/plots/%s.out", x->a.out, x->c[i].label);
    char *argv[] = {
        "/bin/bash", tool, "-c",      x->s.col_fa, "-o",       out,
        "--t-start", t0,   "--title", title,       "--ylabel", "nacelle fa displacement (m)",
        "--owt-hil", hil,  a1,        a2,          NULL};
    pid_t p = app_spawn(argv, plog, NULL);
    if (p > 0 && reap(p, 0) == 0) {
        /* through a local: x->plots and x->c[i].label are both in *x (gcc -Wrestrict) */
        char rel[sizeof x->plots[i]];
        snprintf(rel, sizeof rel, "plots/%s.png", x->c[i].label);
        memcpy(x->plots[i], rel, sizeof rel);
    } else
        fprintf(stderr, "experiment: plot of %s failed (see %s)\n", x->c[i].label, plog);
}

/* the command line into x->a and *progress: -1 to go on, else the exit status (0 after
 * --help) */
static int ex_parse(struct ex_ctx *x, int argc, char **argv, int *progress)
{
    x->a.bus = "vcan0";
    x->a.out = "out/experiment";
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
            ex_usage(stdout);
            return 0;
        }
        if (!strcmp(o, "--quick"))
            x->a.quick = 1;
        else if (!strcmp(o, "--progress"))
            *progress = 1;
        else if (!strcmp(o, "--force"))
            x->a.force = 1;
        else if ((!strcmp(o, "--bus") || !strcmp(o, "--out")) &&
                 (i + 1 >= argc || !argv[i + 1][0] || !strncmp(argv[i + 1], "--", 2))) {
            fprintf(stderr, "experiment: %s needs a value\n", o);
            return 2;
        } else if (!strcmp(o, "--bus") || !strcmp(o, "--out"))
            *(!strcmp(o, "--bus") ? &x->a.bus : &x->a.out) = argv[++i];
        else if (o[0] != '-' && !x->a.file)
            x->a.file = o;
        else {
            fprintf(stderr, "experiment: bad argument '%s'\n", o);
            ex_usage(stderr);
            return 2;
        }
    }
    if (!x->a.file) {
        ex_usage(stderr);
        return 2;
    }
    return -1;
}

/* the experiment file read, this program's folder found, the output folders made: 0 or the
 * exit status */
static int ex_prepare(struct ex_ctx *x)
{
    struct owt_diag d = {0};
    char msg[1200];
    if (exp_load(x->a.file, &x->s, &d)) {
        fprintf(stderr, "experiment: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 2;
    }
    self_dir(x->dir, sizeof x->dir);
    char path[EXP_PATH + 32];
    /* the parents as needed; the output directory itself empty or --force, not a link */
    const char *slash = strrchr(x->a.out, '/');
    if (slash && slash != x->a.out) {
        snprintf(path, sizeof path, "%.*s", (int)(slash - x->a.out), x->a.out);
        if (app_mkdirs(path)) {
            fprintf(stderr, "experiment: cannot create %s\n", path);
            return 1;
        }
    }
    if (owt_out_dir(x->a.out, x->a.force ? OWT_OUT_FORCE : 0, &d)) {
        fprintf(stderr, "experiment: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 2;
    }
    snprintf(path, sizeof path, "%s/plots", x->a.out);
    if (app_mkdirs(path)) {
        fprintf(stderr, "experiment: cannot create %s\n", path);
        return 1;
    }
    return 0;
}

/* the n cases in matrix order, a line each on stdout: 0, or 1 at the first that fails */
static int ex_run_cases(struct ex_ctx *x, size_t n, double dur, int progress)
{
    struct app_progress pg; /* stderr: on a terminal or with --progress (ETA from cases done) */
    app_progress_init(&pg, "owt-hil experiment", "cases", (double)n, progress);
    for (size_t i = 0; i < n; i++) {
        time_t t0 = time(NULL);
        pg.last_s = -1e9; /* one line per case */
        app_progress_update(&pg, (double)i, x->c[i].label);
        int crc = run_case(x, i, dur);
        app_progress_clear(&pg); /* the case's line on stdout follows */
        if (crc || i + 1 == n)
            app_progress_end(&pg);
        if (crc)
            return 1;
        int b = x->c[i].baseline;
        char ctl[EXP_SET];
        exp_case_controller(&x->s, &x->c[i], ctl, sizeof ctl);
        printf("[%zu/%zu] %-32s ctl %s: rms fa %.4g m, peak fa %.4g m, DF %.4g Hz, RMS Mb fa "
               "%.4g MNm, DEL %.4g MNm",
               i + 1, n, x->c[i].label, ctl, x->m[i].rms_fa_m, x->m[i].peak_fa_m, x->m[i].df_Hz,
               x->m[i].rms_mb_fa_Nm / 1e6, x->m[i].del_Nm / 1e6);
        if (b >= 0 && (size_t)b < i)
            printf(" (rms %+.1f %% vs %s)", -exp_reduction_pct(x->m[i].rms_fa_m, x->m[b].rms_fa_m),
                   x->c[b].label);
        printf(" [%lds]\n", (long)(time(NULL) - t0));
        fflush(stdout);
    }
    return 0;
}

/* plots, metrics.csv and report.md, and the reductions against the baselines on stdout */
static int ex_results(struct ex_ctx *x, size_t n)
{
    char path[EXP_PATH + 32];
    /* a baseline may come after its cases in matrix order: plots once all are done */
    for (size_t i = 0; i < n; i++)
        plot_case(x, i);
    snprintf(path, sizeof path, "%s/metrics.csv", x->a.out);
    int rc = exp_write_csv(path, &x->s, x->c, x->m, n);
    snprintf(path, sizeof path, "%s/report.md", x->a.out);
    if (!rc)
        rc = exp_write_report(path, &x->s, x->c, x->m, n, x->a.quick, x->plots);
    if (rc) {
        fprintf(stderr, "experiment: writing results: %s\n", owt_strerror(rc));
        return 1;
    }
    for (size_t i = 0; i < n; i++) {
        int b = x->c[i].baseline;
        if (b < 0)
            continue;
        printf("%s vs %s: RMS fa reduction %.1f %%, peak fa reduction %.1f %%, DEL fa reduction "
               "%.1f %%, RMS ss reduction %.1f %%\n",
               x->c[i].label, x->c[b].label, exp_reduction_pct(x->m[i].rms_fa_m, x->m[b].rms_fa_m),
               exp_reduction_pct(x->m[i].peak_fa_m, x->m[b].peak_fa_m),
               exp_reduction_pct(x->m[i].del_Nm, x->m[b].del_Nm),
               exp_reduction_pct(x->m[i].rms_ss_m, x->m[b].rms_ss_m));
        if (x->plots[i][0])
            printf("  plot: %s/%s\n", x->a.out, x->plots[i]);
    }
    printf("metrics: %s/metrics.csv\nreport:  %s/report.md\n", x->a.out, x->a.out);
    return 0;
}

int cmd_experiment(int argc, char **argv);
int cmd_experiment(int argc, char **argv)
{
    struct ex_ctx *x = calloc(1, sizeof *x);
    if (!x)
        return 1;
    int progress = 0;
    int st = ex_parse(x, argc, argv, &progress); /* -1: go on */
    if (st < 0 && (st = ex_prepare(x)) == 0) {
        size_t n = exp_expand(&x->s, x->a.quick, x->c, EXP_MAX_CASES);
        double dur = x->a.quick ? x->s.quick_duration_s : x->s.duration_s;
        printf("experiment: %s: %zu cases, %.6g s each at dt %.6g s, lock-step on %s\n", x->s.title,
               n, dur, x->s.dt_s, x->a.bus);
        fflush(stdout);
        st = ex_run_cases(x, n, dur, progress);
        if (!st)
            st = ex_results(x, n);
    }
    free(x);
    return st;
}
