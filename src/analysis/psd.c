/* psd.c: the dominant-frequency rule shared by summary.json and `owt-hil analyze`, and the
 * Welch power spectral density (periodic Hann, half overlap) for `analyze --plot`. Both go
 * through FFTW plans made with FFTW_ESTIMATE (fas.c), so the same input gives bit-identical
 * output. Definitions: include/owt/analysis.h. */
#include <math.h>
#include <stdlib.h>

#include <fftw3.h>

#include "owt/analysis.h"

int owt_df_rule(const double *x, size_t n, double dt_s, struct owt_peak *out)
{
    /* the same spectrum and band as owt_summarize with owt-hil analyze's defaults:
     * mean removed, no window, [OWT_DF_RULE_F_LO_HZ, Nyquist], parabolic */
    const struct owt_fas_opts fo = {.remove_mean = 1, .hann = 0};
    return owt_fas_dominant_of(x, n, dt_s, &fo, OWT_DF_RULE_F_LO_HZ, 0.0, out, NULL, NULL);
}

size_t owt_psd_welch_seg(size_t n)
{
    size_t seg = 16;
    if (n <= 16)
        return n;
    while (seg * 2 <= n / 4)
        seg *= 2;
    return seg;
}

int owt_psd_welch(const double *x, size_t n, double dt_s, size_t seg_n, double *psd,
                  double *freq_Hz, size_t *n_avg)
{
    if (!x || !psd || seg_n < 4 || seg_n > n || seg_n > (size_t)0x7fffffff || !(dt_s > 0.0) ||
        !isfinite(dt_s))
        return OWT_E_RANGE;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return OWT_E_RANGE;
    const size_t nb = seg_n / 2 + 1, hop = seg_n / 2;
    double *in = fftw_malloc(sizeof(double) * seg_n);
    fftw_complex *out = fftw_malloc(sizeof(fftw_complex) * nb);
    double *w = malloc(sizeof(double) * seg_n);
    fftw_plan plan = NULL;
    int rc = OWT_E_NOMEM;
    if (!in || !out || !w)
        goto out;
    plan = fftw_plan_dft_r2c_1d((int)seg_n, in, out, FFTW_ESTIMATE);
    if (!plan)
        goto out;
    double w2 = 0.0;
    for (size_t j = 0; j < seg_n; j++) {
        w[j] = 0.5 * (1.0 - cos(2.0 * M_PI * (double)j / (double)seg_n));
        w2 += w[j] * w[j];
    }
    for (size_t k = 0; k < nb; k++)
        psd[k] = 0.0;
    size_t segs = 0;
    for (size_t s0 = 0; s0 + seg_n <= n; s0 += hop) {
        double mean = 0.0;
        for (size_t j = 0; j < seg_n; j++)
            mean += x[s0 + j];
        mean /= (double)seg_n;
        for (size_t j = 0; j < seg_n; j++)
            in[j] = (x[s0 + j] - mean) * w[j];
        fftw_execute(plan);
        for (size_t k = 0; k < nb; k++)
            psd[k] += out[k][0] * out[k][0] + out[k][1] * out[k][1];
        segs++;
    }
    const double fs = 1.0 / dt_s;
    for (size_t k = 0; k < nb; k++) {
        const double c = (k == 0 || (seg_n % 2 == 0 && k == seg_n / 2)) ? 1.0 : 2.0;
        psd[k] *= c / (fs * w2 * (double)segs);
        if (freq_Hz)
            freq_Hz[k] = (double)k / ((double)seg_n * dt_s);
    }
    if (n_avg)
        *n_avg = segs;
    rc = 0;
out:
    if (plan)
        fftw_destroy_plan(plan);
    fftw_free(in);
    fftw_free(out);
    free(w);
    return rc;
}
