/* app_experiment.h: the closed-loop experiment matrix of `owt-hil experiment` (its file
 * format is in docs/experiments.md): loading the YAML, expanding the matrix into cases,
 * metrics of one case from its time-series CSV, and the CSV / markdown writers. The process
 * side (starting owt-hil run and owt-ctl) is in cmd_experiment.c. */
#ifndef OWT_APP_EXPERIMENT_H
#define OWT_APP_EXPERIMENT_H

#include <stddef.h>

#include "owt/err.h"

#define EXP_MAX_DIMS 6
#define EXP_MAX_OPTS 8
#define EXP_MAX_SETS 16
#define EXP_MAX_CASES 128
#define EXP_NAME 64
#define EXP_SET 256
#define EXP_PATH 1024

struct exp_option {
    char name[EXP_NAME];
    int ctl_mode;              /* enum owt_ctl_damper_mode, -1 when not given */
    int quick;                 /* 1: part of a --quick run */
    char ctl_config[EXP_PATH]; /* owt-ctl --config for this option ("" = the experiment's) */
    size_t n_set;
    char set[EXP_MAX_SETS][EXP_SET]; /* emulator overrides "dotted.key=value" */
    size_t n_ctl_set;
    char ctl_set[EXP_MAX_SETS][EXP_SET]; /* owt-ctl --set overrides "ctl.dotted.key=value" */
    /* a Bladed-interface controller instead of owt-ctl (docs/controllers.md): `discon` the
     * library, `discon_infile` its parameter file (a value "$NAME" is taken from the
     * environment variable NAME), `discon_set: {KEY: value}` lines of the parameter file
     * replaced in the case folder's copy */
    char discon[EXP_PATH], discon_infile[EXP_PATH];
    size_t n_discon_set;
    char discon_set[EXP_MAX_SETS][EXP_SET]; /* "KEY=value" */
};

struct exp_dim {
    char name[EXP_NAME];
    size_t n_opt;
    struct exp_option opt[EXP_MAX_OPTS];
};

struct exp_spec {
    char path[EXP_PATH];
    char title[EXP_SET];
    char emu_config[EXP_PATH]; /* absolute or cwd-relative */
    char ctl_config[EXP_PATH];
    char bus_config[EXP_PATH];            /* owt-hil run --bus-config; names the DBC and mapping */
    char dbc[EXP_PATH], busmap[EXP_PATH]; /* from bus_config */
    double duration_s, quick_duration_s, settle_s, dt_s;
    int compare_dim, baseline_opt; /* the compared dimension and its baseline option */
    char col_fa[EXP_NAME], col_ss[EXP_NAME], col_moment[EXP_NAME];
    struct exp_option common; /* `set:` of the experiment: overrides for every case */
    size_t n_dim;
    struct exp_dim dim[EXP_MAX_DIMS];
};

struct exp_case {
    char label[EXP_SET]; /* option names joined by '-' */
    size_t opt[EXP_MAX_DIMS];
    const char *ctl_config;             /* borrowed from the spec: the last option that names one */
    const char *discon, *discon_infile; /* borrowed: the last option naming a library, or NULL */
    int ctl_mode;
    int baseline; /* index of the baseline case in the list, or -1 */
};

struct exp_metrics {
    size_t n; /* samples used (after settle_s) */
    double dt_s;
    double mean_fa_m, rms_fa_m, peak_fa_m; /* rms and peak about the mean */
    double df_Hz;                          /* dominant frequency of the fa displacement */
    double rms_ss_m, peak_ss_m;            /* NaN when the column is absent */
    double mb_min_Nm, mb_max_Nm, del_Nm;   /* tower-base fa moment extremes, DEL (m 4, 1 Hz) */
    double rms_mb_fa_Nm;                   /* tower-base fa moment RMS about its mean */
    double stroke_fa_max_m;                /* max |damper stroke fa| (NaN when not logged) */
};

/* Copy a DISCON parameter file (ROSCO's DISCON.IN layout: "value ! KEY - comment") from src
 * to dst with the value of each KEY of sets ("KEY=value") replaced; quoted relative file
 * names (PerfFileName, OL_Filename, DLL_FileName, DLL_InFile) are made absolute against src's
 * folder, so the copy reads the same tables. A KEY not in the file is an error. */
int exp_discon_infile_write(const char *src, const char *dst, const char (*sets)[EXP_SET], size_t n,
                            struct owt_diag *d);
/* Load and validate the `experiment` mapping of path; errors name file and line. */
int exp_load(const char *path, struct exp_spec *s, struct owt_diag *d);
/* Expand the matrix (first dimension varies slowest). quick: only options marked quick.
 * Returns the number of cases (at most max). */
size_t exp_expand(const struct exp_spec *s, int quick, struct exp_case *out, size_t max);
/* Decode the emulator's candump log (lock-step: log time = step * period) through the DBC
 * and the mapping's tx list into a time-series CSV: t_s, then one column per quantity of
 * the messages sent every step (named as in the mapping, e.g. nacelle_disp_fa_m), one row
 * per step. *rows = rows written. */
int exp_log_to_csv(const char *log, const char *dbc, const char *busmap, double dt_s,
                   const char *csv, size_t *rows, struct owt_diag *d);
/* Metrics of one case's time series (first column time in s, uniform step). */
int exp_metrics_from_csv(const char *path, const struct exp_spec *s, struct exp_metrics *m,
                         struct owt_diag *d);
/* The controller of case c, as the report names it: "owt-ctl MODE" (with the case's ctl_set
 * overrides in parentheses), or the DISCON library's file name with its discon_set
 * overrides ("libdiscon.so (TD_Mode=1, FA_KI=0.005)"). Truncated to size. */
void exp_case_controller(const struct exp_spec *s, const struct exp_case *c, char *buf,
                         size_t size);
/* 100 (1 - x / base): the reduction in percent (NaN when base is 0 or either is NaN). */
double exp_reduction_pct(double x, double base);
int exp_write_csv(const char *path, const struct exp_spec *s, const struct exp_case *c,
                  const struct exp_metrics *m, size_t n);
/* plots[i] (may be NULL or "") is the PNG of case i against its baseline, relative to the
 * report's folder. */
int exp_write_report(const char *path, const struct exp_spec *s, const struct exp_case *c,
                     const struct exp_metrics *m, size_t n, int quick, char (*plots)[EXP_PATH]);

#endif
