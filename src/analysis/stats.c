/* stats.c: summary statistics of a sampled signal (mean, RMS with and without the mean,
 * standard deviation, extremes, peak). Two passes in index order: the mean first, then the
 * central moments, which avoids the cancellation of the one-pass sum(x^2) - n mean^2. */
#include <math.h>

#include "owt/analysis.h"

int owt_stats_compute(const double *x, size_t n, struct owt_stats *out)
{
    if (!x || !out || n == 0)
        return OWT_E_RANGE;
    double sum = 0.0, mn = x[0], mx = x[0];
    size_t i_mn = 0, i_mx = 0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i]))
            return OWT_E_RANGE;
        sum += x[i];
        if (x[i] < mn) {
            mn = x[i];
            i_mn = i;
        }
        if (x[i] > mx) {
            mx = x[i];
            i_mx = i;
        }
    }
    double mean = sum / (double)n;
    double ss_c = 0.0, ss = 0.0;
    for (size_t i = 0; i < n; i++) {
        double d = x[i] - mean;
        ss_c += d * d;
        ss += x[i] * x[i];
    }
    out->n = n;
    out->mean = mean;
    out->rms = sqrt(ss / (double)n);
    out->rms_ac = sqrt(ss_c / (double)n);
    out->std = n > 1 ? sqrt(ss_c / (double)(n - 1)) : 0.0;
    out->min = mn;
    out->max = mx;
    out->i_min = i_mn;
    out->i_max = i_mx;
    out->peak_abs = fabs(mn) > fabs(mx) ? fabs(mn) : fabs(mx);
    out->peak_to_peak = mx - mn;
    return 0;
}
