/* fas.c: single-sided Fourier amplitude spectrum through FFTW (r2c) and the dominant frequency
 * of a spectrum. The plan and its aligned buffers belong to struct owt_fas; the plan is made
 * once per length with FFTW_ESTIMATE, which picks the algorithm from the size alone (no timing
 * runs), so repeated runs and separate plans of the same length give bit-identical spectra.
 * Scaling and window: see include/owt/analysis.h. */
#include <math.h>
#include <stdlib.h>

#include <fftw3.h>

#include "owt/analysis.h"

struct owt_fas {
    size_t n;
    double *in;        /* fftw_malloc'd, n */
    fftw_complex *out; /* fftw_malloc'd, n/2+1 */
    double *hann;      /* n window weights */
    double hann_sum;   /* sum of the weights (coherent gain x n) */
    fftw_plan plan;
};

int owt_fas_create(size_t n, struct owt_fas **out)
{
    if (!out)
        return OWT_E_RANGE;
    *out = NULL;
    /* FFTW sizes are int */
    if (n < 2 || n > (size_t)0x7fffffff)
        return OWT_E_RANGE;
    struct owt_fas *p = calloc(1, sizeof *p);
    if (!p)
        return OWT_E_NOMEM;
    p->n = n;
    p->in = fftw_malloc(sizeof(double) * n);
    p->out = fftw_malloc(sizeof(fftw_complex) * (n / 2 + 1));
    p->hann = malloc(sizeof(double) * n);
    if (!p->in || !p->out || !p->hann)
        goto free_fas;
    /* Periodic (DFT-even) Hann: on-bin sinusoids fall exactly on one bin and two neighbours of
     * -1/4 the weight, so amplitude / (sum w / 2) is exact on-bin. */
    p->hann_sum = 0.0;
    for (size_t j = 0; j < n; j++) {
        p->hann[j] = 0.5 * (1.0 - cos(2.0 * M_PI * (double)j / (double)n));
        p->hann_sum += p->hann[j];
    }
    p->plan = fftw_plan_dft_r2c_1d((int)n, p->in, p->out, FFTW_ESTIMATE);
    if (!p->plan)
        goto free_fas;
    *out = p;
    return 0;
free_fas:
    fftw_free(p->in);
    fftw_free(p->out);
    free(p->hann);
    free(p);
    return OWT_E_NOMEM;
}

void owt_fas_free(struct owt_fas **pp)
{
    if (!pp || !*pp)
        return;
    struct owt_fas *p = *pp;
    fftw_destroy_plan(p->plan);
    fftw_free(p->in);
    fftw_free(p->out);
    free(p->hann);
    free(p);
    *pp = NULL;
}

size_t owt_fas_len(const struct owt_fas *p)
{
    return p ? p->n : 0;
}
size_t owt_fas_bins(const struct owt_fas *p)
{
    return p ? p->n / 2 + 1 : 0;
}

int owt_fas_compute(struct owt_fas *p, const double *x, double dt_s,
                    const struct owt_fas_opts *opts, double *amp, double *freq_Hz)
{
    if (!p || !x || !amp || !(dt_s > 0.0) || !isfinite(dt_s))
        return OWT_E_RANGE;
    const size_t n = p->n, nb = n / 2 + 1;
    int remove_mean = opts && opts->remove_mean;
    int hann = opts && opts->hann;
    double mean = 0.0;
    for (size_t j = 0; j < n; j++) {
        if (!isfinite(x[j]))
            return OWT_E_RANGE;
        mean += x[j];
    }
    mean = remove_mean ? mean / (double)n : 0.0;
    for (size_t j = 0; j < n; j++)
        p->in[j] = (x[j] - mean) * (hann ? p->hann[j] : 1.0);
    fftw_execute(p->plan);
    const double s = hann ? p->hann_sum : (double)n;
    for (size_t k = 0; k < nb; k++) {
        double mag = hypot(p->out[k][0], p->out[k][1]);
        /* DC and (even n) Nyquist have no mirror image in the negative frequencies */
        int single = (k == 0) || (n % 2 == 0 && k == n / 2);
        amp[k] = (single ? 1.0 : 2.0) * mag / s;
    }
    if (freq_Hz) {
        const double df_Hz = 1.0 / ((double)n * dt_s);
        for (size_t k = 0; k < nb; k++)
            freq_Hz[k] = (double)k * df_Hz;
    }
    return 0;
}

int owt_fas_dominant(const double *amp, size_t nbins, double df_Hz, double f_lo_Hz, double f_hi_Hz,
                     int interp, struct owt_peak *out)
{
    if (!amp || !out || nbins < 2 || !(df_Hz > 0.0) || !isfinite(df_Hz))
        return OWT_E_RANGE;
    /* candidate bins: [k_lo, k_hi], never DC */
    size_t k_lo = 1, k_hi = nbins - 1;
    if (f_lo_Hz > 0.0) {
        double c = ceil(f_lo_Hz / df_Hz - 1e-9);
        if (c > (double)k_hi)
            return OWT_E_RANGE;
        if (c > 1.0)
            k_lo = (size_t)c;
    }
    if (f_hi_Hz > 0.0) {
        double fl = floor(f_hi_Hz / df_Hz + 1e-9);
        if (fl < 1.0)
            return OWT_E_RANGE;
        if (fl < (double)k_hi)
            k_hi = (size_t)fl;
    }
    if (k_lo > k_hi)
        return OWT_E_RANGE;
    size_t kb = k_lo;
    for (size_t k = k_lo + 1; k <= k_hi; k++)
        if (amp[k] > amp[kb])
            kb = k;
    out->bin = kb;
    out->freq_Hz = (double)kb * df_Hz;
    out->amp = amp[kb];
    if (!(amp[kb] > 0.0)) {
        out->freq_Hz = 0.0; /* nothing in the band (a constant signal): no dominant frequency */
        return 0;
    }
    if (interp != OWT_FAS_INTERP_NONE && kb > k_lo && kb < k_hi) {
        /* vertex of the parabola through (kb-1, a), (kb, b), (kb+1, c):
         * delta = (a - c) / (2 (a - 2b + c)), |delta| <= 1/2 since b is the largest */
        double a = amp[kb - 1], b = amp[kb], c = amp[kb + 1];
        int lg = interp == OWT_FAS_INTERP_LOG && a > 0.0 && c > 0.0;
        if (lg) {
            a = log(a);
            b = log(b);
            c = log(c);
        }
        double den = a - 2.0 * b + c;
        if (den < 0.0) {
            double delta = 0.5 * (a - c) / den;
            double v = b - 0.25 * (a - c) * delta;
            out->freq_Hz = ((double)kb + delta) * df_Hz;
            out->amp = lg ? exp(v) : v;
        }
    }
    return 0;
}

int owt_fas_dominant_of(const double *x, size_t n, double dt_s, const struct owt_fas_opts *opts,
                        double f_lo_Hz, double f_hi_Hz, struct owt_peak *out, double *amp,
                        double *freq_Hz)
{
    struct owt_fas *p = NULL;
    int rc = owt_fas_create(n, &p);
    if (rc)
        return rc;
    double *scratch = NULL;
    if (!amp) {
        scratch = malloc(sizeof(double) * (n / 2 + 1));
        if (!scratch) {
            rc = OWT_E_NOMEM;
            goto free_plan;
        }
        amp = scratch;
    }
    rc = owt_fas_compute(p, x, dt_s, opts, amp, freq_Hz);
    if (rc == 0)
        rc = owt_fas_dominant(amp, n / 2 + 1, 1.0 / ((double)n * dt_s), f_lo_Hz, f_hi_Hz,
                              OWT_FAS_INTERP_PARABOLIC, out);
    free(scratch);
free_plan:
    owt_fas_free(&p);
    return rc;
}
