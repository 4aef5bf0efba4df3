/* analysis.h: post-processing of time series: Fourier amplitude spectra (FFTW), dominant
 * frequency and peak displacement (the paper's DF and PD), summary statistics, rainflow
 * counting (ASTM E1049-85 section 5.4.4) and damage-equivalent loads.
 *
 * Offline only (not RT-safe): owt_fas_create() allocates and plans; the other calls either
 * allocate nothing or allocate scratch that they free before returning. Every result is a
 * deterministic function of the inputs: FFTW plans are made with FFTW_ESTIMATE (no timing
 * measurements) on buffers owned by the plan, so the same input gives bit-identical output.
 * Sample arrays are borrowed for the duration of a call only. */
#ifndef OWT_ANALYSIS_H
#define OWT_ANALYSIS_H

#include <stddef.h>

#include "owt/err.h"

/* ---- Summary statistics ------------------------------------------------------------------
 * mean, rms = sqrt(mean(x^2)) (with the mean), rms_ac = sqrt(mean((x-mean)^2)) (mean removed,
 * = population standard deviation), std = sample standard deviation (divisor n-1; 0 for n=1),
 * min, max, peak_abs = max|x| (the time-domain peak displacement), peak_to_peak = max-min.
 * Sums are taken in index order (two passes), so results are reproducible. */
struct owt_stats {
    size_t n;
    double mean;
    double rms;
    double rms_ac;
    double std;
    double min;
    double max;
    double peak_abs;
    double peak_to_peak;
    size_t i_min; /* first index of min */
    size_t i_max; /* first index of max */
};

/* OWT_E_RANGE when n == 0 or a sample is not finite (out untouched). */
int owt_stats_compute(const double *x, size_t n, struct owt_stats *out);

/* ---- Fourier amplitude spectrum (FAS) -----------------------------------------------------
 * Single-sided amplitude spectrum of n real samples at spacing dt_s, bins k = 0..n/2 at
 * freq_Hz[k] = k / (n dt_s). Scaling (so that A sin(2 pi f t) with f on a bin gives a peak of
 * exactly A, with or without the window):
 *     amp[0]   = |X_0| / S,       amp[n/2] = |X_{n/2}| / S  (n even),
 *     amp[k]   = 2 |X_k| / S      otherwise,
 * where X_k = sum_j w_j x_j e^{-2 pi i jk/n} and S = sum_j w_j (S = n without a window).
 * Window: periodic Hann w_j = 0.5 (1 - cos(2 pi j / n)) (exact on-bin amplitudes, sidelobes
 * -31 dB). Without a window and without mean removal, Parseval holds in the form
 *     mean(x^2) = amp[0]^2 + sum_{0<k<n/2} amp[k]^2 / 2 + amp[n/2]^2   (n even).
 * Mean removal subtracts the sample mean before windowing (amp[0] is then ~0). */
struct owt_fas;

struct owt_fas_opts {
    int remove_mean; /* nonzero: subtract the mean first */
    int hann;        /* nonzero: periodic Hann window, amplitude-corrected by sum(w) */
};

/* Plan for length n >= 2 (FFTW r2c, FFTW_ESTIMATE, created once and reused for every call
 * with this length). *out NULL on failure: OWT_E_RANGE (n < 2), OWT_E_NOMEM. */
int owt_fas_create(size_t n, struct owt_fas **out);
void owt_fas_free(struct owt_fas **p);        /* NULL-safe, clears *p */
size_t owt_fas_len(const struct owt_fas *p);  /* n */
size_t owt_fas_bins(const struct owt_fas *p); /* n/2 + 1 */

/* Spectrum of x[0..n-1] (n = owt_fas_len(p)) into amp[0..bins-1] and, when freq_Hz is not
 * NULL, the bin frequencies. opts NULL = no mean removal, no window. No allocation.
 * OWT_E_RANGE when dt_s <= 0 or not finite, or a sample is not finite. */
int owt_fas_compute(struct owt_fas *p, const double *x, double dt_s,
                    const struct owt_fas_opts *opts, double *amp, double *freq_Hz);

/* Dominant frequency (DF) of an amplitude spectrum: the largest bin with
 * f_lo_Hz <= freq <= f_hi_Hz (the DC bin is never a candidate; f_hi_Hz <= 0 means up to
 * Nyquist; ties go to the lower bin). Unless interp is OWT_FAS_INTERP_NONE or the peak is on
 * the band edge, a parabola through the peak bin and its two neighbours refines freq_Hz and
 * amp (its vertex): OWT_FAS_INTERP_PARABOLIC fits the amplitudes, OWT_FAS_INTERP_LOG fits
 * their logarithms (Gaussian interpolation; about 3x less bias with a Hann window: worst
 * 0.016 vs 0.053 bin, see docs/analysis.md). A band holding only zeros (a constant signal
 * with the mean removed) gives freq_Hz = 0 and amp = 0: no dominant frequency.
 * OWT_E_RANGE for nbins < 2, df_Hz <= 0, or an empty band. */
enum { OWT_FAS_INTERP_NONE = 0, OWT_FAS_INTERP_PARABOLIC = 1, OWT_FAS_INTERP_LOG = 2 };
struct owt_peak {
    double freq_Hz; /* dominant frequency (interpolated) */
    double amp;     /* spectral peak amplitude (the paper's PD read off a FAS curve) */
    size_t bin;     /* index of the largest bin */
};
int owt_fas_dominant(const double *amp, size_t nbins, double df_Hz, double f_lo_Hz, double f_hi_Hz,
                     int interp, struct owt_peak *out);

/* One call: spectrum + dominant frequency of x (plans, computes, frees; for tools), with
 * OWT_FAS_INTERP_PARABOLIC.
 * amp/freq_Hz may be NULL (then scratch is used and freed); otherwise they hold n/2+1 values. */
int owt_fas_dominant_of(const double *x, size_t n, double dt_s, const struct owt_fas_opts *opts,
                        double f_lo_Hz, double f_hi_Hz, struct owt_peak *out, double *amp,
                        double *freq_Hz);

/* ---- The dominant-frequency rule (one rule: `sim`'s summary.json and `owt-hil analyze`) ----
 * The largest bin of the single-sided FAS of the mean-removed record (rectangular window)
 * between OWT_DF_RULE_F_LO_HZ and Nyquist, refined by a parabola through the amplitudes
 * (OWT_FAS_INTERP_PARABOLIC). The lower limit keeps the record's first bins out: a 600 s
 * record's start-up transient and the turbulent wind's slow drift put their largest
 * amplitudes near 1/T..5/T (0.0017..0.0083 Hz), far below the structure's first mode
 * (>= 0.1 Hz in every case of config/), and a 60 s record's 1/T is 0.017 Hz. Both outputs
 * state the rule (OWT_DF_RULE_TEXT) beside the frequency. */
#define OWT_DF_RULE_F_LO_HZ 0.02
#define OWT_DF_RULE_TEXT                                                                           \
    "largest FAS peak of the mean-removed record (no window) between 0.02 Hz and Nyquist, "        \
    "parabolic interpolation"

/* DF and FAS peak of x by the rule (plans, computes, frees). Same errors as
 * owt_fas_dominant_of. */
int owt_df_rule(const double *x, size_t n, double dt_s, struct owt_peak *out);

/* ---- Power spectral density (Welch) -------------------------------------------------------
 * One-sided PSD in (signal unit)^2/Hz by Welch's method: segments of seg_n samples overlapping
 * by half (the last segment ending at or before n: a tail shorter than a half segment is not
 * used), each with its mean removed and a periodic Hann window, averaged periodograms
 *     P[k] = c |X_k|^2 / (fs sum_j w_j^2),   c = 1 for k = 0 and k = seg_n/2, else 2,
 * at freq_Hz[k] = k / (seg_n dt_s), k = 0..seg_n/2, so that sum_k P[k] df ~ the variance.
 * owt_psd_welch_seg(n): the default segment, the largest power of two <= n/4 (at least 7
 * averaged segments), but not below min(n, 16). psd and freq_Hz (may be NULL) hold
 * seg_n/2 + 1 values; *n_avg (may be NULL) the number of segments averaged. Allocates
 * scratch and frees it. OWT_E_RANGE for seg_n < 4, seg_n > n, dt_s <= 0 or a sample not
 * finite; OWT_E_NOMEM. */
size_t owt_psd_welch_seg(size_t n);
int owt_psd_welch(const double *x, size_t n, double dt_s, size_t seg_n, double *psd,
                  double *freq_Hz, size_t *n_avg);

/* ---- Rainflow counting (ASTM E1049-85 (2017) section 5.4.4) -------------------------------
 * The signal is first reduced to turning points (peaks and valleys; plateaus collapse to their
 * first sample, the first and last samples are kept as the ends of the history), then counted
 * with the standard's three-point rule: with X the most recent range and Y the previous one,
 * if X >= Y then Y is a full cycle, or a half cycle when it contains the starting point (which
 * then moves on); at the end every remaining range is a half cycle. Cycles are reported in the
 * order they are counted. */
struct owt_rf_cycle {
    double range;  /* |from - to|, same unit as the signal */
    double mean;   /* (from + to) / 2 */
    double count;  /* 1.0 full cycle, 0.5 half cycle */
    size_t i_from; /* sample indices of the range's two ends */
    size_t i_to;
};

/* Turning points of x into tp_idx[0..*n_tp-1] (sample indices; capacity n). No allocation. */
int owt_rf_turning_points(const double *x, size_t n, size_t *tp_idx, size_t *n_tp);

/* Upper bound on the number of cycles a history of n samples can give: max(n-1, 0). */
size_t owt_rainflow_max_cycles(size_t n);

/* Count x[0..n-1] into cycles[0..*n_cycles-1] (capacity max_cycles; owt_rainflow_max_cycles(n)
 * always suffices). Allocates scratch for n indices and frees it. OWT_E_RANGE when a sample is
 * not finite or max_cycles is too small, OWT_E_NOMEM. n < 2 gives no cycles. */
int owt_rainflow_count(const double *x, size_t n, struct owt_rf_cycle *cycles, size_t max_cycles,
                       size_t *n_cycles);

/* Range histogram: nbins bins of width range_max/nbins over [0, range_max]; bin b holds the
 * summed counts of cycles with b*w <= range < (b+1)*w (range == range_max goes in the last
 * bin). Counts of cycles above range_max go to *overflow (may be NULL). */
int owt_rainflow_histogram(const struct owt_rf_cycle *cycles, size_t n_cycles, double range_max,
                           size_t nbins, double *counts, double *overflow);

/* ---- Damage-equivalent load ---------------------------------------------------------------
 * DEL = (sum_i n_i S_i^m / N_eq)^(1/m): the constant range that, applied N_eq times, does the
 * same Miner damage on an S-N curve of slope m as the counted cycles (n_i counts, S_i ranges;
 * the DEL is a *range*, same unit as the signal). m = 4 is the usual choice for a welded steel
 * tower/monopile (OWT_DEL_M_STEEL); N_eq is the caller's choice: the wind-industry 1 Hz
 * equivalent (N_eq = 1 Hz x duration, owt_del_neq_1hz) or a fixed 1e7 (OWT_DEL_NEQ_1E7). */
#define OWT_DEL_M_STEEL 4.0
#define OWT_DEL_NEQ_1E7 1.0e7

/* N_eq for a 1 Hz equivalent load over duration_s (= duration_s). */
double owt_del_neq_1hz(double duration_s);

/* DEL of counted cycles. OWT_E_RANGE when m <= 0 or n_eq <= 0 (not finite). No cycles: 0. */
int owt_del_cycles(const struct owt_rf_cycle *cycles, size_t n_cycles, double m, double n_eq,
                   double *del);

/* Rainflow-count x and return its DEL (allocates scratch and frees it). */
int owt_del_signal(const double *x, size_t n, double m, double n_eq, double *del);

/* ---- One signal's summary (what `owt-hil analyze` and summary.json report) ----------------
 * stats, dominant frequency and spectral peak (mean removed first, so DC leakage cannot win),
 * and the DEL. A zero-initialised (or NULL) options struct means: rectangular window, no
 * interpolation, band up to Nyquist, m = 4, N_eq = 1 Hz x duration. */
struct owt_summary_opts {
    int hann;       /* FAS window (0: rectangular, the paper's plain FAS) */
    int interp;     /* OWT_FAS_INTERP_*; 0 gives none, use OWT_FAS_INTERP_PARABOLIC */
    double f_lo_Hz; /* DF band; 0: from the first bin */
    double f_hi_Hz; /* 0: up to Nyquist */
    double del_m;   /* Woehler exponent; 0: OWT_DEL_M_STEEL */
    double del_neq; /* equivalent cycles; 0: 1 Hz x duration, duration = (n-1) dt_s */
};
struct owt_summary {
    struct owt_stats stats;
    struct owt_peak dominant; /* DF and the FAS peak amplitude (the paper's PD of a FAS) */
    double del;               /* damage-equivalent range, signal unit */
    double del_m;             /* the exponent and N_eq actually used */
    double del_neq;
    double duration_s; /* (n-1) dt_s */
};
/* n >= 2 samples at dt_s. Allocates scratch (plan, spectrum, cycles) and frees it. */
int owt_summarize(const double *x, size_t n, double dt_s, const struct owt_summary_opts *opts,
                  struct owt_summary *out);

#endif
