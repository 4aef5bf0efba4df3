/* app_plot.c: `owt-hil analyze --plot DIR` (see app_plot.h). gnuplot is run as a child
 * process (fork, chdir DIR, exec; no shell, so no quoting of paths) on the script plot.gp
 * that stays in DIR, so a user can edit and re-render it. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app_plot.h"
#include "owt/analysis.h"
#include "owt/err.h"
#include "owt/out.h"
#include "owt/units.h"

#define PL_NAME 96

/* A file-name stem of a column: [A-Za-z0-9_.-] kept, anything else '_' (at most 80 bytes). */
static void pl_stem(char *out, size_t size, const char *name)
{
    size_t o = 0;
    for (const char *s = name; *s && o + 1 < size && o < 80; s++) {
        char c = *s;
        int keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                   c == '_' || c == '.' || c == '-';
        if (!keep || (o == 0 && c == '.'))
            c = '_';
        out[o++] = c;
    }
    out[o] = '\0';
}

/* text into a gnuplot single-quoted string ('' for a quote, control bytes as '?') */
static void pl_gq(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '\'')
            fputs("''", f);
        else
            fputc(c < 0x20 || c == 0x7f ? '?' : c, f);
    }
    fputc('\'', f);
}

static void pl_js(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

static int pl_open(struct owt_out *o, const struct app_plot_in *in, const char *name)
{
    char path[OWT_OUT_PATH_MAX], msg[1200];
    struct owt_diag d;
    if (snprintf(path, sizeof path, "%s/%s", in->dir, name) >= (int)sizeof path) {
        fprintf(stderr, "analyze: --plot: directory name too long\n");
        return 1;
    }
    if (owt_out_open(o, path, in->out_flags, &d)) {
        fprintf(stderr, "analyze: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 1;
    }
    return 0;
}

static int pl_commit(struct owt_out *o)
{
    char msg[1200];
    struct owt_diag d;
    if (owt_out_commit(o, &d)) {
        fprintf(stderr, "analyze: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 1;
    }
    return 0;
}

/* freq_Hz and one column per signal, rows k = 0..nb-1 */
static int pl_write_spec(const struct app_plot_in *in, const char *name, const double *freq,
                         const double *v, size_t nb)
{
    struct owt_out o = {0};
    if (pl_open(&o, in, name))
        return 1;
    fprintf(o.f, "freq_Hz");
    for (size_t c = 0; c < in->nc; c++)
        fprintf(o.f, ",%s", in->names[c]);
    fputc('\n', o.f);
    for (size_t k = 0; k < nb; k++) {
        fprintf(o.f, "%.10g", freq[k]);
        for (size_t c = 0; c < in->nc; c++)
            fprintf(o.f, ",%.10g", v[c * nb + k]);
        fputc('\n', o.f);
    }
    return pl_commit(&o);
}

static int pl_data(const struct app_plot_in *in, size_t *psd_seg, size_t *psd_avg)
{
    const size_t n = in->n, nc = in->nc, nb = n / 2 + 1, seg = owt_psd_welch_seg(n);
    const size_t pb = seg / 2 + 1;
    struct owt_out o = {0};
    struct owt_fas *p = NULL;
    double *amp = malloc(sizeof(double) * nb * nc), *freq = malloc(sizeof(double) * nb);
    double *psd = malloc(sizeof(double) * pb * nc), *pf = malloc(sizeof(double) * pb);
    int ret = 1;
    if (!amp || !freq || !psd || !pf || owt_fas_create(n, &p) != 0) {
        fprintf(stderr, "analyze: --plot: out of memory\n");
        goto out;
    }
    const struct owt_fas_opts fo = {.remove_mean = 1, .hann = in->hann};
    for (size_t c = 0; c < nc; c++)
        if (owt_fas_compute(p, in->data + c * n, in->dt_s, &fo, amp + c * nb, freq) != 0 ||
            owt_psd_welch(in->data + c * n, n, in->dt_s, seg, psd + c * pb, pf, psd_avg) != 0) {
            fprintf(stderr, "analyze: --plot: cannot compute the spectra of '%s'\n", in->names[c]);
            goto out;
        }
    *psd_seg = seg;
    if (pl_open(&o, in, "time.csv"))
        goto out;
    fprintf(o.f, "t_s");
    for (size_t c = 0; c < nc; c++)
        fprintf(o.f, ",%s", in->names[c]);
    fputc('\n', o.f);
    for (size_t r = 0; r < n; r++) {
        fprintf(o.f, "%.10g", in->t_s[r]);
        for (size_t c = 0; c < nc; c++)
            fprintf(o.f, ",%.10g", in->data[c * n + r]);
        fputc('\n', o.f);
    }
    if (pl_commit(&o) || pl_write_spec(in, "fas.csv", freq, amp, nb) ||
        pl_write_spec(in, "psd.csv", pf, psd, pb))
        goto out;
    ret = 0;
out:
    owt_out_abort(&o);
    owt_fas_free(&p);
    free(amp);
    free(freq);
    free(psd);
    free(pf);
    return ret;
}

enum { PL_TIME, PL_PSD, PL_FAS, PL_KINDS };
static const char *const pl_kind[PL_KINDS] = {"time", "psd", "fas"};

/* The labels of one plot (plain text, also written to the sidecar). */
struct pl_labels {
    char file[PL_NAME + 16];
    char title[600], xlabel[64], ylabel[300], legend[300];
};

static void pl_make_labels(const struct app_plot_in *in, size_t c, int kind, size_t seg,
                           struct pl_labels *l)
{
    char stem[PL_NAME];
    pl_stem(stem, sizeof stem, in->names[c]);
    const char *name = in->names[c];
    const char *u = owt_unit_si_of(name);
    snprintf(l->file, sizeof l->file, "%s_%s.png", stem, pl_kind[kind]);
    if (kind == PL_TIME) {
        snprintf(l->title, sizeof l->title, "%s: time series (%s)", name, in->source);
        snprintf(l->xlabel, sizeof l->xlabel, "time (s)");
        snprintf(l->ylabel, sizeof l->ylabel, "%s%s%s%s", name, *u ? " (" : "", u, *u ? ")" : "");
        snprintf(l->legend, sizeof l->legend, "%s", name);
    } else if (kind == PL_PSD) {
        snprintf(l->title, sizeof l->title,
                 "%s: power spectral density, Welch, Hann, %zu-sample segments, half overlap", name,
                 seg);
        snprintf(l->xlabel, sizeof l->xlabel, "frequency (Hz)");
        snprintf(l->ylabel, sizeof l->ylabel, "PSD (%s^2/Hz)", *u ? u : "1");
        snprintf(l->legend, sizeof l->legend, "%s", name);
    } else {
        snprintf(l->title, sizeof l->title, "%s: Fourier amplitude spectrum (%s window)", name,
                 in->hann ? "Hann" : "no");
        snprintf(l->xlabel, sizeof l->xlabel, "frequency (Hz)");
        snprintf(l->ylabel, sizeof l->ylabel, "Fourier amplitude (%s)", *u ? u : "1");
        snprintf(l->legend, sizeof l->legend, "%s, dominant frequency %.5g Hz", name, in->df_Hz[c]);
    }
}

static int pl_script(const struct app_plot_in *in, size_t seg, size_t avg)
{
    struct owt_out gp = {0}, js = {0};
    struct pl_labels l;
    if (pl_open(&gp, in, "plot.gp") || pl_open(&js, in, "plots.json")) {
        owt_out_abort(&gp);
        return 1;
    }
    const double nyq = 0.5 / in->dt_s;
    const double fmax = in->f_max_Hz > 0.0 && in->f_max_Hz < nyq ? in->f_max_Hz : nyq;
    fprintf(gp.f, "# owt-hil analyze --plot: run in this directory with `gnuplot plot.gp`\n"
                  "set terminal pngcairo size 1000,600 font 'DejaVu Sans,10'\n"
                  "# labels are plain text: an underscore is not a subscript\n"
                  "set termoption noenhanced\n"
                  "set datafile separator ','\nset grid\nset key top right box opaque\n");
    fprintf(js.f, "{\n  \"source\": ");
    pl_js(js.f, in->source);
    fprintf(js.f,
            ",\n  \"text_mode\": \"plain (gnuplot noenhanced)\",\n  \"dominant_freq_rule\": ");
    pl_js(js.f, in->df_rule);
    fprintf(js.f,
            ",\n  \"psd\": {\"method\": \"Welch\", \"window\": \"Hann\", \"segment_samples\": "
            "%zu, \"overlap\": 0.5, \"segments\": %zu},\n  \"plots\": [",
            seg, avg);
    for (size_t c = 0; c < in->nc; c++)
        for (int k = 0; k < PL_KINDS; k++) {
            pl_make_labels(in, c, k, seg, &l);
            fprintf(gp.f, "set output ");
            pl_gq(gp.f, l.file);
            fprintf(gp.f, "\nset title ");
            pl_gq(gp.f, l.title);
            fprintf(gp.f, "\nset xlabel ");
            pl_gq(gp.f, l.xlabel);
            fprintf(gp.f, "\nset ylabel ");
            pl_gq(gp.f, l.ylabel);
            if (k == PL_TIME)
                fprintf(gp.f,
                        "\nunset logscale y\nset xrange [*:*]\nplot 'time.csv' every ::1 "
                        "using 1:%zu with lines lw 1.2 title ",
                        c + 2);
            else
                fprintf(gp.f,
                        "\n%s logscale y\nset xrange [0:%.9g]\nplot '%s.csv' every ::1 "
                        "using 1:%zu with lines lw 1.5 title ",
                        k == PL_PSD ? "set" : "unset", fmax, pl_kind[k], c + 2);
            pl_gq(gp.f, l.legend);
            fputc('\n', gp.f);
            fprintf(js.f, "%s\n    {\"file\": ", c || k ? "," : "");
            pl_js(js.f, l.file);
            fprintf(js.f, ", \"column\": ");
            pl_js(js.f, in->names[c]);
            fprintf(js.f, ", \"kind\": \"%s\", \"title\": ", pl_kind[k]);
            pl_js(js.f, l.title);
            fprintf(js.f, ", \"xlabel\": ");
            pl_js(js.f, l.xlabel);
            fprintf(js.f, ", \"ylabel\": ");
            pl_js(js.f, l.ylabel);
            fprintf(js.f, ", \"legend\": ");
            pl_js(js.f, l.legend);
            if (k == PL_FAS)
                fprintf(js.f, ", \"dominant_freq_Hz\": %.12g", in->df_Hz[c]);
            fputc('}', js.f);
        }
    fprintf(gp.f, "unset output\n");
    fprintf(js.f, "\n  ]\n}\n");
    if (pl_commit(&gp)) {
        owt_out_abort(&js);
        return 1;
    }
    return pl_commit(&js);
}

/* gnuplot plot.gp in DIR: 0 ok, 127 not installed, else its exit status */
static int pl_gnuplot(const char *dir)
{
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0)
        return 1;
    if (pid == 0) {
        if (chdir(dir) != 0)
            _exit(126);
        execlp("gnuplot", "gnuplot", "plot.gp", (char *)NULL);
        _exit(127);
    }
    int st = 0;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR)
            return 1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : 1;
}

int app_plot_analyze(const struct app_plot_in *in)
{
    size_t seg = 0, avg = 0;
    if (in->n < 16) {
        fprintf(stderr, "analyze: --plot needs at least 16 samples in the window\n");
        return 1;
    }
    if (pl_data(in, &seg, &avg) || pl_script(in, seg, avg))
        return 1;
    int rc = pl_gnuplot(in->dir);
    if (rc == 127) {
        fprintf(stderr,
                "analyze: --plot: gnuplot not installed (apt-get install gnuplot-nox); "
                "the data and plot.gp are in %s\n",
                in->dir);
        return 1;
    }
    if (rc) {
        fprintf(stderr, "analyze: --plot: gnuplot failed (exit %d) on %s/plot.gp\n", rc, in->dir);
        return 1;
    }
    fprintf(stderr, "analyze: %zu plots in %s (plots.json lists them)\n", in->nc * PL_KINDS,
            in->dir);
    return 0;
}
