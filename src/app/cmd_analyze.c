/* cmd_analyze.c: `owt-hil analyze FILE.csv`: per-column summary of a time-series CSV (first
 * column time in s): mean, RMS, standard deviation, extremes, peak, dominant frequency with
 * its FAS peak, and the damage-equivalent load; optionally the amplitude spectra as CSV
 * (for tools/plot-spectra), and with --plot DIR time-series, PSD and FAS PNGs (app_plot.c).
 * Library: owt/analysis.h; CSV: owt_csv_* (owt/cfg.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_plot.h"
#include "owt/analysis.h"
#include "owt/cfg.h"
#include "owt/err.h"
#include "owt/out.h"

const char cmd_analyze_summary[] =
    "statistics, spectra, dominant frequency and DEL of a CSV time series";

#define AN_MAX_COLS 64

struct an_args {
    const char *path;
    const char *cols[AN_MAX_COLS];
    size_t n_cols;
    int json;
    double t_start_s, t_end_s; /* NAN: not given */
    struct owt_summary_opts so;
    const char *fas_out;
    const char *plot_dir;
    double plot_f_max_Hz; /* 0: min(2 Hz, Nyquist) */
    int force;
    int f_lo_given;
};

static void an_usage(FILE *f)
{
    fprintf(
        f, "usage: owt-hil analyze FILE.csv [--column NAME]... [--json] [--t-start S] [--t-end S]\n"
           "                       [--m M] [--neq N] [--hann] [--interp none|parabolic|log]\n"
           "                       [--f-min HZ] [--f-max HZ] [--fas-out OUT.csv] [--plot DIR]\n"
           "                       [--force]\n"
           "  The first CSV column is time in s (uniform step). Without --column every other\n"
           "  column is analysed. Per column: mean, rms, rms_ac, std, min, max, peak (max|x|),\n"
           "  p2p (max-min), df_Hz (dominant frequency), fas_peak (FAS amplitude at df), del\n"
           "  (rainflow DEL, Woehler m = 4, N_eq = 1 Hz x duration unless --m/--neq).\n"
           "  df_Hz follows the rule of sim's summary.json unless --f-min/--f-max/--hann/--interp\n"
           "  change it: the largest FAS peak of the mean-removed record (no window) between\n"
           "  0.02 Hz and Nyquist, parabolic interpolation; the output states the rule used.\n"
           "  --t-start/--t-end cut the record (e.g. skip a transient).\n"
           "  --fas-out writes freq_Hz and the single-sided amplitude spectrum of each column;\n"
           "  an existing OUT.csv is replaced only with --force (never through a symbolic link).\n"
           "  --plot DIR writes per column COLUMN_time.png, COLUMN_psd.png (Welch) and\n"
           "  COLUMN_fas.png with gnuplot, their data, plot.gp and plots.json (the labels) into\n"
           "  DIR (created; an existing one must be empty unless --force); the spectra's\n"
           "  frequency axis ends at --plot-f-max (default 2 Hz, at most Nyquist).\n");
}

static int an_num(const char *s, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (errno || end == s || *end || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

/* 0 ok, 1 --help, 2 bad usage */
static int an_parse(int argc, char **argv, struct an_args *a)
{
    memset(a, 0, sizeof *a);
    a->t_start_s = a->t_end_s = NAN;
    a->so.interp = OWT_FAS_INTERP_PARABOLIC;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        double *num = NULL;
        if (!strcmp(o, "-h") || !strcmp(o, "--help"))
            return 1;
        if (!strcmp(o, "--json")) {
            a->json = 1;
            continue;
        }
        if (!strcmp(o, "--hann")) {
            a->so.hann = 1;
            continue;
        }
        if (!strcmp(o, "--force")) {
            a->force = 1;
            continue;
        }
        if (o[0] != '-') {
            if (a->path) {
                fprintf(stderr, "analyze: more than one input file ('%s')\n", o);
                return 2;
            }
            a->path = o;
            continue;
        }
        if (!v) {
            fprintf(stderr, "analyze: %s needs a value\n", o);
            return 2;
        }
        i++;
        if (!strcmp(o, "--column")) {
            if (a->n_cols == AN_MAX_COLS) {
                fprintf(stderr, "analyze: at most %d columns\n", AN_MAX_COLS);
                return 2;
            }
            a->cols[a->n_cols++] = v;
            continue;
        }
        if (!strcmp(o, "--fas-out")) {
            a->fas_out = v;
            continue;
        }
        if (!strcmp(o, "--plot")) {
            a->plot_dir = v;
            continue;
        }
        if (!strcmp(o, "--interp")) {
            if (!strcmp(v, "none"))
                a->so.interp = OWT_FAS_INTERP_NONE;
            else if (!strcmp(v, "parabolic"))
                a->so.interp = OWT_FAS_INTERP_PARABOLIC;
            else if (!strcmp(v, "log"))
                a->so.interp = OWT_FAS_INTERP_LOG;
            else {
                fprintf(stderr, "analyze: --interp none|parabolic|log, not '%s'\n", v);
                return 2;
            }
            continue;
        }
        if (!strcmp(o, "--t-start"))
            num = &a->t_start_s;
        else if (!strcmp(o, "--t-end"))
            num = &a->t_end_s;
        else if (!strcmp(o, "--m"))
            num = &a->so.del_m;
        else if (!strcmp(o, "--neq"))
            num = &a->so.del_neq;
        else if (!strcmp(o, "--f-min"))
            num = &a->so.f_lo_Hz;
        else if (!strcmp(o, "--f-max"))
            num = &a->so.f_hi_Hz;
        else if (!strcmp(o, "--plot-f-max"))
            num = &a->plot_f_max_Hz;
        if (!num) {
            fprintf(stderr, "analyze: unknown option '%s'\n", o);
            return 2;
        }
        a->f_lo_given |= num == &a->so.f_lo_Hz;
        /* a Woehler exponent past 30 overflows the damage sum; 0: the default */
        const double hi = num == &a->so.del_m ? 30.0 : 1e15;
        if (an_num(v, num) != 0 || (num != &a->t_start_s && num != &a->t_end_s && *num < 0.0) ||
            *num > hi || *num < -1e15) {
            fprintf(stderr, "analyze: bad value '%.40s' for %s (a finite number%s, at most %g)\n",
                    v, o, num == &a->t_start_s || num == &a->t_end_s ? "" : " >= 0", hi);
            return 2;
        }
    }
    if (!a->path) {
        fprintf(stderr, "analyze: no input file\n");
        return 2;
    }
    if (!a->f_lo_given)
        a->so.f_lo_Hz = OWT_DF_RULE_F_LO_HZ; /* the rule of summary.json */
    return 0;
}

/* The dominant-frequency rule this run uses, as text: the shared rule (owt/analysis.h) unless
 * an option changed it. */
static void an_df_rule(const struct an_args *a, char *buf, size_t size)
{
    if (!a->so.hann && a->so.interp == OWT_FAS_INTERP_PARABOLIC &&
        a->so.f_lo_Hz == OWT_DF_RULE_F_LO_HZ && a->so.f_hi_Hz <= 0.0) {
        snprintf(buf, size, "%s", OWT_DF_RULE_TEXT);
        return;
    }
    static const char *const interp[] = {"no", "parabolic", "log-parabolic"};
    char hi[40] = "Nyquist";
    if (a->so.f_hi_Hz > 0.0)
        snprintf(hi, sizeof hi, "%.6g Hz", a->so.f_hi_Hz);
    snprintf(buf, size,
             "largest FAS peak of the mean-removed record (%s window) between %.6g Hz and %s, "
             "%s interpolation (options differ from the summary.json rule)",
             a->so.hann ? "Hann" : "no", a->so.f_lo_Hz, hi, interp[a->so.interp % 3]);
}

/* The rows [*r0, *r1) inside the time window, and the uniform step. 0 ok, 2 bad input. */
static int an_window(const struct owt_csv *t, const struct an_args *a, size_t *r0, size_t *r1,
                     double *dt_s)
{
    size_t rows = owt_csv_rows(t);
    size_t i0 = 0, i1 = rows;
    for (size_t r = 0; r < rows; r++)
        if (!isfinite(owt_csv_num(t, r, 0))) {
            fprintf(stderr, "analyze: %s: row %zu: time is not a number\n", a->path, r + 1);
            return 2;
        }
    while (i0 < rows && isfinite(a->t_start_s) && owt_csv_num(t, i0, 0) < a->t_start_s)
        i0++;
    while (i1 > i0 && isfinite(a->t_end_s) && owt_csv_num(t, i1 - 1, 0) > a->t_end_s)
        i1--;
    if (i1 - i0 < 2) {
        fprintf(stderr, "analyze: %s: fewer than 2 samples in the time window\n", a->path);
        return 2;
    }
    double t0 = owt_csv_num(t, i0, 0), t1 = owt_csv_num(t, i1 - 1, 0);
    double dt = (t1 - t0) / (double)(i1 - i0 - 1);
    if (!(dt > 0.0)) {
        fprintf(stderr, "analyze: %s: time does not increase\n", a->path);
        return 2;
    }
    /* time columns written with %g-style rounding jitter; 1e-3 of a step is far below what
     * would bias a spectrum, a dropped or repeated sample is a whole step */
    for (size_t r = i0 + 1; r < i1; r++) {
        double step = owt_csv_num(t, r, 0) - owt_csv_num(t, r - 1, 0);
        if (fabs(step - dt) > 1e-3 * dt) {
            fprintf(stderr,
                    "analyze: %s: data row %zu: time step %.9g s, expected uniform %.9g s\n",
                    a->path, r + 1, step, dt);
            return 2;
        }
    }
    *r0 = i0;
    *r1 = i1;
    *dt_s = dt;
    return 0;
}

static void an_json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\')
            fprintf(f, "\\%c", ch);
        else if (ch < 0x20)
            fprintf(f, "\\u%04x", ch);
        else
            fputc(ch, f);
    }
    fputc('"', f);
}

static void an_print(FILE *f, const struct an_args *a, const char *name,
                     const struct owt_summary *s, int first)
{
    const struct owt_stats *st = &s->stats;
    if (a->json) {
        fprintf(f, "%s\n    ", first ? "" : ",");
        an_json_str(f, name);
        fprintf(f,
                ": {\"mean\": %.12g, \"rms\": %.12g, \"rms_ac\": %.12g, \"std\": %.12g, "
                "\"min\": %.12g, \"max\": %.12g, \"peak\": %.12g, \"p2p\": %.12g, "
                "\"df_Hz\": %.12g, \"fas_peak\": %.12g, \"del\": %.12g}",
                st->mean, st->rms, st->rms_ac, st->std, st->min, st->max, st->peak_abs,
                st->peak_to_peak, s->dominant.freq_Hz, s->dominant.amp, s->del);
        return;
    }
    if (first)
        fprintf(f, "%-24s %13s %13s %13s %13s %13s %13s %13s %10s %13s %13s\n", "column", "mean",
                "rms", "std", "min", "max", "peak", "p2p", "df_Hz", "fas_peak", "del");
    fprintf(f, "%-24s %13.6g %13.6g %13.6g %13.6g %13.6g %13.6g %13.6g %10.5g %13.6g %13.6g\n",
            name, st->mean, st->rms, st->std, st->min, st->max, st->peak_abs, st->peak_to_peak,
            s->dominant.freq_Hz, s->dominant.amp, s->del);
}

/* Amplitude spectra of all analysed columns, one row per bin. 0 ok, 1 failure. */
static int an_write_fas(const struct an_args *a, const double *data, size_t n, size_t nc,
                        const char *const *names, double dt_s)
{
    struct owt_fas *p = NULL;
    double *amp = NULL, *freq = NULL;
    FILE *f = NULL;
    int ret = 1;
    struct owt_out o = {0};
    struct owt_diag d;
    char msg[1200];
    if (owt_fas_create(n, &p) != 0)
        goto out;
    size_t nb = owt_fas_bins(p);
    if (nb == 0 || nc == 0) /* never with a spectrum made and a column chosen */
        goto out;
    amp = malloc(sizeof(double) * nb * nc);
    freq = malloc(sizeof(double) * nb);
    if (!amp || !freq)
        goto out;
    const struct owt_fas_opts fo = {.remove_mean = 1, .hann = a->so.hann};
    for (size_t c = 0; c < nc; c++)
        if (owt_fas_compute(p, data + c * n, dt_s, &fo, amp + c * nb, freq) != 0)
            goto out;
    if (owt_out_open(&o, a->fas_out, a->force ? OWT_OUT_FORCE : 0, &d)) {
        fprintf(stderr, "analyze: %s\n", owt_diag_format(&d, msg, sizeof msg));
        ret = 2;
        goto out;
    }
    f = o.f;
    fprintf(f, "freq_Hz");
    for (size_t c = 0; c < nc; c++)
        fprintf(f, ",%s", names[c]);
    fputc('\n', f);
    for (size_t k = 0; k < nb; k++) {
        fprintf(f, "%.10g", freq[k]);
        for (size_t c = 0; c < nc; c++)
            fprintf(f, ",%.10g", amp[c * nb + k]);
        fputc('\n', f);
    }
    if (owt_out_commit(&o, &d)) {
        fprintf(stderr, "analyze: %s\n", owt_diag_format(&d, msg, sizeof msg));
        goto out;
    }
    ret = 0;
out:
    owt_out_abort(&o); /* nothing left when committed */
    if (ret == 1 && !f)
        fprintf(stderr, "analyze: cannot compute the spectra for %s\n", a->fas_out);
    free(amp);
    free(freq);
    owt_fas_free(&p);
    return ret;
}

/* Select the columns (all but time when none given) and copy the window into data. */
static int an_columns(const struct owt_csv *t, struct an_args *a, size_t r0, size_t n,
                      double **data_out)
{
    if (a->n_cols == 0) {
        for (size_t c = 1; c < owt_csv_cols(t) && a->n_cols < AN_MAX_COLS; c++)
            a->cols[a->n_cols++] = owt_csv_col_name(t, c);
        if (a->n_cols == 0) {
            fprintf(stderr, "analyze: %s: no data columns besides time\n", a->path);
            return 2;
        }
    }
    double *data = malloc(sizeof(double) * n * a->n_cols);
    if (!data)
        return 1;
    for (size_t c = 0; c < a->n_cols; c++) {
        int col = owt_csv_col(t, a->cols[c]);
        if (col < 0) {
            fprintf(stderr, "analyze: %s: no column '%s'\n", a->path, a->cols[c]);
            free(data);
            return 2;
        }
        for (size_t r = 0; r < n; r++) {
            double v = owt_csv_num(t, r0 + r, (size_t)col);
            if (!isfinite(v)) {
                fprintf(stderr, "analyze: %s: column '%s', data row %zu: not a number\n", a->path,
                        a->cols[c], r0 + r + 1);
                free(data);
                return 2;
            }
            data[c * n + r] = v;
        }
    }
    *data_out = data;
    return 0;
}

int cmd_analyze(int argc, char **argv);
int cmd_analyze(int argc, char **argv)
{
    struct an_args a;
    int rc = an_parse(argc, argv, &a);
    if (rc) {
        an_usage(rc == 1 ? stdout : stderr);
        return rc == 1 ? 0 : 2;
    }
    struct owt_diag d = {0};
    struct owt_csv *t = NULL;
    char msg[1200];
    /* an output that would be refused is refused before any work */
    if (a.fas_out && owt_out_check(a.fas_out, a.force ? OWT_OUT_FORCE : 0, &d)) {
        fprintf(stderr, "analyze: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 2;
    }
    if (a.plot_dir && owt_out_dir(a.plot_dir, a.force ? OWT_OUT_FORCE : 0, &d)) {
        fprintf(stderr, "analyze: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 2;
    }
    char rule[300];
    an_df_rule(&a, rule, sizeof rule);
    if ((rc = owt_csv_load(a.path, &t, &d)) != 0) {
        fprintf(stderr, "analyze: %s\n",
                d.msg[0] ? owt_diag_format(&d, msg, sizeof msg) : owt_strerror(rc));
        return 2;
    }
    size_t r0 = 0, r1 = 0;
    double dt_s = 0.0, *data = NULL;
    int ret = an_window(t, &a, &r0, &r1, &dt_s);
    if (ret == 0)
        ret = an_columns(t, &a, r0, r1 - r0, &data);
    const size_t n = r1 - r0;
    if (ret == 0 && a.json) {
        printf("{\"file\": ");
        an_json_str(stdout, a.path);
        printf(", \"t_start_s\": %.12g, \"t_end_s\": %.12g, \"n\": %zu, \"dt_s\": %.12g, "
               "\"duration_s\": %.12g, \"del_m\": %.12g, \"hann\": %s, \"df_rule\": ",
               owt_csv_num(t, r0, 0), owt_csv_num(t, r1 - 1, 0), n, dt_s, (double)(n - 1) * dt_s,
               a.so.del_m > 0 ? a.so.del_m : OWT_DEL_M_STEEL, a.so.hann ? "true" : "false");
        an_json_str(stdout, rule);
        printf(", \"columns\": {");
    }
    double *df = ret == 0 ? calloc(a.n_cols ? a.n_cols : 1, sizeof *df) : NULL;
    if (ret == 0 && !df)
        ret = 1;
    double neq = 0.0;
    for (size_t c = 0; ret == 0 && c < a.n_cols; c++) {
        struct owt_summary s;
        if ((rc = owt_summarize(data + c * n, n, dt_s, &a.so, &s)) != 0) {
            fprintf(stderr, "analyze: column '%s': %s\n", a.cols[c], owt_strerror(rc));
            ret = 2;
            break;
        }
        neq = s.del_neq;
        df[c] = s.dominant.freq_Hz;
        an_print(stdout, &a, a.cols[c], &s, c == 0);
    }
    if (ret == 0 && a.json)
        printf("\n  }, \"del_neq\": %.12g}\n", neq);
    else if (ret == 0)
        printf("# %zu samples, dt %.6g s, t %.6g..%.6g s; del: rainflow range DEL, m = %g, "
               "N_eq = %.6g%s\n",
               n, dt_s, owt_csv_num(t, r0, 0), owt_csv_num(t, r1 - 1, 0),
               a.so.del_m > 0 ? a.so.del_m : OWT_DEL_M_STEEL, neq,
               a.so.del_neq > 0 ? "" : " (1 Hz x duration)");
    if (ret == 0 && !a.json)
        printf("# df_Hz: %s\n", rule);
    if (ret == 0 && a.fas_out)
        ret = an_write_fas(&a, data, n, a.n_cols, a.cols, dt_s);
    if (ret == 0 && a.plot_dir) {
        double *tt = malloc(sizeof(double) * n);
        if (!tt) {
            ret = 1;
        } else {
            for (size_t r = 0; r < n; r++)
                tt[r] = owt_csv_num(t, r0 + r, 0);
            const struct app_plot_in pi = {.dir = a.plot_dir,
                                           .out_flags = a.force ? OWT_OUT_FORCE : 0,
                                           .source = a.path,
                                           .t_s = tt,
                                           .data = data,
                                           .n = n,
                                           .nc = a.n_cols,
                                           .names = a.cols,
                                           .df_Hz = df,
                                           .df_rule = rule,
                                           .dt_s = dt_s,
                                           .hann = a.so.hann,
                                           .f_max_Hz =
                                               a.plot_f_max_Hz > 0.0 ? a.plot_f_max_Hz : 2.0};
            ret = app_plot_analyze(&pi);
            free(tt);
        }
    }
    free(df);
    free(data);
    owt_csv_free(&t);
    return ret;
}
