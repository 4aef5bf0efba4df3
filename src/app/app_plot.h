/* app_plot.h: `owt-hil analyze --plot DIR`: per chosen column a time-series, a Welch PSD and a
 * FAS PNG, drawn by gnuplot (tools/deps: gnuplot-nox) from data files and a script written
 * into DIR, with every label as plain text (gnuplot `noenhanced`: an underscore is an
 * underscore, never a subscript) and a JSON sidecar DIR/plots.json naming each PNG and its
 * labels. */
#ifndef APP_PLOT_H
#define APP_PLOT_H

#include <stddef.h>

struct app_plot_in {
    const char *dir;    /* output directory (owt_out_dir checked by the caller) */
    unsigned out_flags; /* OWT_OUT_FORCE with --force */
    const char *source; /* the analysed CSV, for titles and the sidecar */
    const double *t_s;  /* n sample times */
    const double *data; /* nc columns of n samples, column-major */
    size_t n, nc;
    const char *const *names; /* nc column names */
    const double *df_Hz;      /* nc dominant frequencies (by df_rule) */
    const char *df_rule;      /* the rule's statement */
    double dt_s;
    int hann;        /* FAS window, as the analysis */
    double f_max_Hz; /* upper limit of the spectra's frequency axis (at most Nyquist) */
};

/* Writes DIR/time.csv, fas.csv, psd.csv, plot.gp, plots.json and runs gnuplot in DIR.
 * Prints its own messages (prefix "analyze: "). 0 ok, 1 failure (gnuplot absent or failed, a
 * file not written). */
int app_plot_analyze(const struct app_plot_in *in);

#endif
