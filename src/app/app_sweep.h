/* app_sweep.h: design-load-case sweeps (`owt-hil sweep`, docs/sweeps.md): the sweep file
 * (YAML with named factors, or a CSV case table), its expansion into cases, the effective
 * configuration of a case written as one YAML file, per-case metrics (statistics and
 * rainflow DELs) and the aggregation (IEC 61400-1 Rayleigh weighting, lifetime DEL). The
 * process side (workers, Slurm, the closed loop of one case) is in cmd_sweep.c. */
#ifndef OWT_APP_SWEEP_H
#define OWT_APP_SWEEP_H

#include <stdio.h>
#include <stddef.h>

#include "owt/err.h"

struct owt_cfg_node;

#define SW_MAX_CASES 4096
#define SW_MAX_SETS 48
#define SW_SET 256
#define SW_NAME 128
#define SW_PATH 1024
#define SW_MAX_FACTORS 8
#define SW_MAX_LEVELS 32

enum sw_controller { SW_CTL_NONE = 0, SW_CTL_REF = 1, SW_CTL_DISCON = 2 };

struct sw_case {
    char label[SW_NAME];      /* folder name under cases/ */
    char group[SW_NAME];      /* the factors other than speed and seed ("all") */
    int controller;           /* enum sw_controller */
    char emu_config[SW_PATH]; /* the turbine configuration (a level may choose it) */
    size_t n_set, n_ctl_set;
    char (*set)[SW_SET];     /* emulator overrides, in order (common first) */
    char (*ctl_set)[SW_SET]; /* controller overrides */
};

struct sw_spec {
    char path[SW_PATH]; /* the sweep file as given */
    char title[SW_SET];
    char emu_config[SW_PATH], ctl_config[SW_PATH], bus_config[SW_PATH];
    char discon_lib[SW_PATH], discon_infile[SW_PATH]; /* controller discon (owt/discon.h) */
    double discon_dt_s;                               /* <= 0: the plant step */
    int controller;                                   /* default of the cases */
    double duration_s, dt_s, settle_s;                /* duration/dt <= 0: the configuration's */
    double mean_speed_mps;                            /* IEC class annual mean wind speed V_ave */
    char speed_key[SW_NAME], seed_key[SW_NAME];
    size_t n_cases;
    struct sw_case *cases;
};

/* Load FILE (.csv: a case table with the defaults below; else the `sweep` mapping of a
 * YAML file) and expand its cases. Errors name file and line. Free with sw_spec_free(). */
int sw_load(const char *path, struct sw_spec *s, struct owt_diag *d);
void sw_spec_free(struct sw_spec *s);
/* 1 when s is a usable case or level name (non-empty; letters, digits, . _ + -). */
int sw_name_ok(const char *s);

/* Write the tree under n as YAML (block style) to f. Scalars that name an existing file
 * or directory relative to the file they were read from are written as absolute paths, so
 * the document reads the same from any folder. Returns 0 or -errno. */
int sw_cfg_write(FILE *f, const struct owt_cfg_node *n);

/* ---- metrics (app_sweep_agg.c) ---- */
#define SW_N_CHANNELS 12
#define SW_N_M 3
extern const char *const sw_channels[SW_N_CHANNELS]; /* time-series column names */
extern const double sw_del_m[SW_N_M];                /* Woehler exponents 3, 4, 10 */

struct sw_channel_metrics {
    int present;
    double mean, std, min, max;
    double del[SW_N_M]; /* 1 Hz equivalent ranges, N_eq = (n - 1) dt */
};

struct sw_metrics {
    size_t index;
    char label[SW_NAME], group[SW_NAME];
    double speed_mps, seed, duration_s;
    struct sw_channel_metrics ch[SW_N_CHANNELS];
};

/* Metrics of a time series (first column t_s, uniform step) from settle_s on. */
int sw_metrics_from_csv(const char *csv, double settle_s, struct sw_metrics *m, struct owt_diag *d);
/* One case's metrics file: a header and one row (write), and back (read). */
int sw_metrics_write(const char *path, const struct sw_metrics *m);
int sw_metrics_read(const char *path, struct sw_metrics *m, struct owt_diag *d);
void sw_metrics_header(FILE *f);
void sw_metrics_row(FILE *f, const struct sw_metrics *m);

/* ---- aggregation ---- */
/* IEC 61400-1 (normal wind conditions) Rayleigh CDF of the hub-height 10-min mean speed:
 * P(V < v) = 1 - exp(-pi (v / (2 V_ave))^2). */
double sw_rayleigh_cdf(double v_mps, double mean_mps);
/* Weights of n sorted distinct speeds: bin i spans the midpoints to its neighbours (the
 * outer bins as wide as their inner half, the lowest not below 0), P_i = F(hi) - F(lo),
 * normalised to sum 1 over the bins. n == 1: weight 1. */
int sw_rayleigh_weights(const double *speed_mps, size_t n, double mean_mps, double *w);
/* Lifetime (1 Hz equivalent) DEL of one group and channel:
 *     DEL_life = ( sum_b w_b (1/n_b) sum_{s in b} DEL_{b,s}^m )^(1/m)
 * speeds[i], dels[i] of n cases; the bins are the distinct speeds. */
int sw_lifetime_del(const double *speed_mps, const double *del, size_t n, double m, double mean_mps,
                    double *del_life);

/* Read every case's metrics under dir (cases/<label>/metrics.csv, in spec order) and write
 * dir/metrics.csv, dir/lifetime.csv, dir/report.md and (with gnuplot) dir/plots/. */
int sw_aggregate(const char *dir, struct owt_diag *d);

/* ---- Slurm (app_sweep_slurm.c) ---- */
/* Write out_dir/slurm/cases.sbatch (an array over the cases of sweep_file, at most array_max
 * at once when > 0) and aggregate.sbatch, and submit both (sbatch --parsable, or
 * $OWT_SBATCH), the aggregation afterok the array. partition and time_limit may be NULL.
 * Prints the job ids; returns the exit status of `owt-hil sweep` (0, 1 failed, 2 bad path). */
int sw_submit(const struct sw_spec *s, const char *sweep_file, const char *out_dir,
              const char *partition, const char *time_limit, long array_max);

#endif
