/* cmd_sim.c: `owt-hil sim`: run the simulator offline and write DIR/timeseries.csv (every
 * output with its unit) and DIR/summary.json (peak/RMS nacelle displacement, dominant
 * frequency of the fore-aft nacelle displacement, tower-base moment extremes). */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_discon.h"
#include "app_progress.h"
#include "app_struct.h"
#include "owt/analysis.h"
#include "owt/cfg.h"
#include "owt/model.h"
#include "owt/out.h"
#include "owt/simulator.h"

const char cmd_sim_summary[] = "run the turbine model offline, write time series and summary";

int cmd_sim(int argc, char **argv);

/* SIGINT/SIGTERM during the steps: the loop stops at the next step, the rows so far are
 * committed as timeseries.csv (no summary.json), exit 128 + signo; never a .part left. */
static volatile sig_atomic_t sim_stop;

static void sim_on_signal(int signo)
{
    sim_stop = signo;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: owt-hil sim [--config FILE] [--duration S] [--fixed-base]\n"
            "                   [--soil-damping RATIO] [--integrator NAME] [--dt S]\n"
            "                   [--set key=value]... [--force] [--progress] --out DIR\n"
            "                   [--discon LIB --discon-infile FILE [--discon-dt S]\n"
            "                    [--discon-collective] [--dbc FILE] [--map FILE]\n"
            "                    [--discon-log FILE]]\n"
            "integrators: rk4, arkode-erk (RK4), arkode-erk3 (3rd order), arkode-dopri, cvode-bdf\n"
            "  --duration S  simulated seconds, (0, 1e7] (default: simulation.duration_s)\n"
            "  --dt S        output and coupling step, [1e-5, 10] s (default: simulation.dt_s)\n"
            "  --out DIR     writes DIR/timeseries.csv and DIR/summary.json; DIR is created, or\n"
            "                must be empty\n"
            "  --force       write into a non-empty DIR, replacing its timeseries.csv and\n"
            "                summary.json (never through a symbolic link)\n"
            "  --progress    show progress and ETA on stderr even when it is not a terminal\n"
            "                (on a terminal it is shown anyway)\n"
            "  --discon LIB  close the loop with a Bladed-interface controller library (DISCON),\n"
            "                called every --discon-dt seconds (a whole multiple of the plant\n"
            "                step; default the plant step) with the parameter file\n"
            "                --discon-infile, through the DBC and mapping of the bus (default\n"
            "                can/owt.dbc, config/busmap_discon.yaml) as owt-discon\n"
            "                (docs/controllers.md). A controller failure (aviFAIL < 0) stops\n"
            "                the run in the emulator's safe state, exit status 1.\n"
            "  --discon-log FILE  the frames the controller received (R) and sent (T), as\n"
            "                owt-discon --log writes them\n"
            "SIGINT/SIGTERM stop at the next step: the rows so far are kept in timeseries.csv,\n"
            "no summary.json is written and the exit status is 128 + the signal.\n"
            "If the model diverges, the rows up to the last finite state are kept in\n"
            "timeseries.csv, no summary.json is written and the exit status is 1.\n");
}

/* CSV columns: every output of owt/quantities.h after t_s (written first, %.6f), then q, qd. */
static const char *const q_units[12] = {"m", "m", "m", "m", "m",   "m",
                                        "m", "m", "m", "m", "rad", "rad"};

static double field(const struct owt_sim_out *o, size_t off)
{
    double v;
    memcpy(&v, (const char *)o + off, sizeof v);
    return v;
}

static void write_row(FILE *f, const struct owt_sim_out *o)
{
    fprintf(f, "%.6f", o->t_s);
    for (size_t c = 1; c < owt_sim_outputs_count; c++)
        fprintf(f, ",%.9g", field(o, owt_sim_outputs[c].offset));
    for (int i = 0; i < 12; i++)
        fprintf(f, ",%.9g", o->q[i]);
    for (int i = 0; i < 12; i++)
        fprintf(f, ",%.9g", o->qd[i]);
    fputc('\n', f);
}

static void write_header(FILE *f)
{
    fprintf(f, "%s", owt_sim_outputs[0].name); /* t_s */
    for (size_t c = 1; c < owt_sim_outputs_count; c++)
        fprintf(f, ",%s", owt_sim_outputs[c].name);
    for (int i = 0; i < 12; i++)
        fprintf(f, ",q%d_%s", i + 1, q_units[i]);
    for (int i = 0; i < 12; i++)
        fprintf(f, ",qd%d_%sps", i + 1, q_units[i]);
    fputc('\n', f);
}

struct series {
    double *fa, *ss, *mfa, *mss, *mlfa;
    size_t n;
};

static void json_stats(FILE *f, const char *name, const double *x, size_t n, int last)
{
    struct owt_stats st;
    if (owt_stats_compute(x, n, &st)) {
        fprintf(f, "  \"%s\": null%s\n", name, last ? "" : ",");
        return;
    }
    fprintf(f,
            "  \"%s\": {\"mean\": %.9g, \"rms\": %.9g, \"rms_ac\": %.9g, \"min\": %.9g, "
            "\"max\": %.9g, \"peak_abs\": %.9g}%s\n",
            name, st.mean, st.rms, st.rms_ac, st.min, st.max, st.peak_abs, last ? "" : ",");
}

static int series_alloc(struct series *s, size_t n)
{
    s->fa = malloc(n * sizeof *s->fa);
    s->ss = malloc(n * sizeof *s->ss);
    s->mfa = malloc(n * sizeof *s->mfa);
    s->mss = malloc(n * sizeof *s->mss);
    s->mlfa = malloc(n * sizeof *s->mlfa);
    return s->fa && s->ss && s->mfa && s->mss && s->mlfa ? 0 : OWT_E_NOMEM;
}

static void series_free(struct series *s)
{
    free(s->fa);
    free(s->ss);
    free(s->mfa);
    free(s->mss);
    free(s->mlfa);
}

/* The command line into a, dopt and progress: -1 to go on, else the exit status. */
static int parse_args(int argc, char **argv, struct app_struct_args *a,
                      struct app_discon_opts *dopt, int *progress)
{
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--progress")) {
            *progress = 1;
            continue;
        }
        int used = app_discon_parse(dopt, argc, argv, &i);
        if (used < 0)
            return 2;
        if (used)
            continue;
        used = app_struct_parse_common(a, argc, argv, &i);
        if (used < 0)
            return 2;
        if (used)
            continue;
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        }
        fprintf(stderr, "owt-hil sim: unknown argument '%s'\n", argv[i]);
        usage(stderr);
        return 2;
    }
    if ((dopt->lib || dopt->infile || dopt->dt_s > 0 || dopt->dbc || dopt->map || dopt->log) &&
        !(dopt->lib && dopt->infile)) {
        fprintf(stderr, "owt-hil sim: --discon LIB and --discon-infile FILE go together (and "
                        "--discon-dt, --dbc, --map need them)\n");
        return 2;
    }
    if (!a->out_dir) {
        fprintf(stderr, "owt-hil sim: --out DIR is required\n");
        usage(stderr);
        return 2;
    }
    return -1;
}

/* One run's steps 0..nsteps (the controller ad, or none), each row into ts (open, header
 * written) and the summary's series into s. 0 when all ran (ts not committed yet); else the
 * exit status, with ts committed as far as its rows are whole and the reason on stderr. */
static int run_steps(struct owt_sim *sim, struct app_discon *ad, size_t nsteps, int progress,
                     struct owt_out *ts, const char *path, struct series *s)
{
    const double dt = owt_sim_dt_s(sim);
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    char msg[1200];
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = sim_on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    struct owt_sim_out o;
    struct app_progress pg;
    app_progress_init(&pg, "owt-hil sim", "s", (double)nsteps * dt, progress);
    for (size_t k = 0; k <= nsteps; k++) {
        const double t0 = owt_sim_time_s(sim);
        if (k % 64 == 0)
            app_progress_update(&pg, (double)k * dt, NULL);
        if (k == nsteps)
            app_progress_end(&pg);
        int rc = k == 0 ? owt_sim_output(sim, &o)
                 : ad   ? app_discon_step(ad, &o)
                        : owt_sim_step(sim, NULL, &o);
        if (rc)
            app_progress_end(&pg); /* before any message */
        if (rc == 1 && ad) {
            /* the controller failed: the emulator is now in its safe state */
            write_row(ts->f, &o);
            fprintf(stderr,
                    "owt-hil sim: safe state (emulator watchdog: damper off, pitch held) "
                    "at t = %.6g s; the rows up to it are in %s\n",
                    o.t_s, path);
            if (owt_out_commit(ts, &d))
                fprintf(stderr, "owt-hil sim: %s\n", owt_diag_format(&d, msg, sizeof msg));
            return 1;
        }
        if (rc) {
            const int diverged = rc == OWT_E_RANGE || rc == OWT_E_SOLVER || rc == OWT_E_SOLVER_CONV;
            if (diverged)
                fprintf(stderr,
                        "owt-hil sim: model diverged at t = %.6g s (in step %zu of %zu, "
                        "from t = %.6g s: %s)",
                        t0 + dt, k, nsteps, t0, owt_strerror(rc));
            else
                fprintf(stderr, "owt-hil sim: step %zu (t = %.6g s): %s", k, t0, owt_strerror(rc));
            /* the rows up to the last finite state are a complete file */
            if (k > 0 && owt_out_commit(ts, &d) == 0)
                fprintf(stderr, "; the rows up to the last finite state (t = %.6g s) are in %s\n",
                        t0, path);
            else
                fputc('\n', stderr);
            return 1;
        }
        write_row(ts->f, &o);
        if (sim_stop) {
            app_progress_end(&pg);
            int cr = owt_out_commit(ts, &d);
            fflush(stderr);
            fprintf(stderr, "owt-hil sim: stopped by signal %d at t = %.6g s; ", (int)sim_stop,
                    o.t_s);
            if (cr == 0)
                fprintf(stderr, "the rows up to it are in %s (no summary.json)\n", path);
            else
                fprintf(stderr, "%s\n", owt_diag_format(&d, msg, sizeof msg));
            return 128 + (int)sim_stop;
        }
        s->fa[s->n] = o.nacelle_disp_fa_m;
        s->ss[s->n] = o.nacelle_disp_ss_m;
        s->mfa[s->n] = o.tower_base_moment_fa_Nm;
        s->mss[s->n] = o.tower_base_moment_ss_Nm;
        s->mlfa[s->n] = o.mudline_moment_fa_Nm;
        s->n++;
    }
    return 0;
}

/* DIR/summary.json of a run of nsteps; 0 or a code with d filled. */
static int write_summary(const char *spath, unsigned oflags, struct owt_sim *sim, size_t nsteps,
                         const struct series *s, struct owt_diag *d)
{
    const double dt = owt_sim_dt_s(sim);
    struct owt_peak pk = {0, 0, 0};
    int dfrc = owt_df_rule(s->fa, s->n, dt, &pk);
    struct owt_out sj = {0};
    int rc = owt_out_open(&sj, spath, oflags, d);
    if (rc)
        return rc;
    FILE *f = sj.f;
    const struct owt_model_params *mp = owt_model_params(owt_sim_model(sim));
    fprintf(f,
            "{\n  \"duration_s\": %.6g,\n  \"dt_s\": %.6g,\n  \"integrator\": \"%s\",\n"
            "  \"fixed_base\": %s,\n  \"flex_base_m\": %.6g,\n  \"soil_omega1_radps\": %.6g,\n",
            (double)nsteps * dt, dt, owt_sim_integrator_name(sim),
            mp->fixed_base ? "true" : "false", mp->z_flex_base_m, owt_sim_omega1_radps(sim));
    if (dfrc == 0)
        fprintf(f,
                "  \"nacelle_disp_fa_dominant_freq_Hz\": %.6g,\n"
                "  \"nacelle_disp_fa_fas_peak_m\": %.6g,\n",
                pk.freq_Hz, pk.amp);
    else
        fprintf(f, "  \"nacelle_disp_fa_dominant_freq_Hz\": null,\n");
    fprintf(f, "  \"dominant_freq_rule\": \"%s\",\n", OWT_DF_RULE_TEXT);
    json_stats(f, "nacelle_disp_fa_m", s->fa, s->n, 0);
    json_stats(f, "nacelle_disp_ss_m", s->ss, s->n, 0);
    json_stats(f, "tower_base_moment_fa_Nm", s->mfa, s->n, 0);
    json_stats(f, "tower_base_moment_ss_Nm", s->mss, s->n, 0);
    json_stats(f, "mudline_moment_fa_Nm", s->mlfa, s->n, 1);
    fprintf(f, "}\n");
    rc = owt_out_commit(&sj, d);
    owt_out_abort(&sj);
    return rc;
}

int cmd_sim(int argc, char **argv)
{
    struct app_struct_args a;
    app_struct_args_init(&a);
    struct app_discon_opts dopt = {.prog = "owt-hil sim", .individual_pitch = 1};
    struct app_discon *ad = NULL;
    int progress = 0;
    int st = parse_args(argc, argv, &a, &dopt, &progress);
    if (st >= 0)
        return st;
    const unsigned oflags = a.force ? OWT_OUT_FORCE : 0;
    char path[4096], spath[4096], msg[1200];
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    if (snprintf(path, sizeof path, "%s/timeseries.csv", a.out_dir) >= (int)sizeof path ||
        snprintf(spath, sizeof spath, "%s/summary.json", a.out_dir) >= (int)sizeof spath) {
        fprintf(stderr, "owt-hil sim: --out: path too long\n");
        return 2;
    }
    struct owt_cfg *cfg = NULL;
    struct owt_sim *sim = NULL;
    int rc = app_struct_open(&a, "sim", &cfg, &sim);
    if (rc)
        return rc;
    int status = 2;
    struct owt_out ts = {0};
    struct series s = {0};
    const double dt = owt_sim_dt_s(sim);
    const double dur = a.duration_s > 0 ? a.duration_s : owt_sim_duration_s(sim);
    const char *dur_from = a.duration_s > 0 ? "--duration" : "simulation.duration_s";
    const double steps = dur / dt;
    if (!(steps <= APP_MAX_STEPS)) {
        fprintf(stderr, "owt-hil sim: %s %.6g s at dt %.6g s is %.6g steps; at most %.0f\n",
                dur_from, dur, dt, steps, APP_MAX_STEPS);
        goto out;
    }
    const size_t nsteps = (size_t)llround(steps);
    if (nsteps < 2) {
        fprintf(stderr, "owt-hil sim: %s %.3g s is shorter than two steps of %.3g s\n", dur_from,
                dur, dt);
        goto out;
    }
    /* a controller that cannot be loaded is refused before any output exists */
    dopt.force = a.force;
    if (dopt.lib && (rc = app_discon_open(&dopt, sim, &ad))) {
        status = rc;
        goto out;
    }
    /* refuse before any work: the directory, then each output */
    if ((rc = owt_out_dir(a.out_dir, oflags, &d)) || (rc = owt_out_check(path, oflags, &d)) ||
        (rc = owt_out_check(spath, oflags, &d))) {
        fprintf(stderr, "owt-hil sim: %s\n", owt_diag_format(&d, msg, sizeof msg));
        goto out;
    }
    status = 1;
    if (series_alloc(&s, nsteps + 1)) {
        fprintf(stderr, "owt-hil sim: out of memory\n");
        goto out;
    }
    if ((rc = owt_out_open(&ts, path, oflags, &d))) {
        fprintf(stderr, "owt-hil sim: %s\n", owt_diag_format(&d, msg, sizeof msg));
        status = rc == -EEXIST || rc == -EISDIR ? 2 : 1;
        goto out;
    }
    write_header(ts.f);
    if ((status = run_steps(sim, ad, nsteps, progress, &ts, path, &s)))
        goto out;
    status = 1;
    if ((rc = owt_out_commit(&ts, &d)) ||
        (rc = write_summary(spath, oflags, sim, nsteps, &s, &d))) {
        fprintf(stderr, "owt-hil sim: %s\n", owt_diag_format(&d, msg, sizeof msg));
        goto out;
    }
    status = 0;
out:
    app_discon_close(&ad, 0);
    owt_out_abort(&ts);
    series_free(&s);
    owt_sim_free(&sim);
    owt_cfg_free(&cfg);
    return status;
}
