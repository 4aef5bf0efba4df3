/* interp.h: the one table look-up of the project: piecewise-linear interpolation in a table
 * x[0] < x[1] < ... < x[n-1] (pitch schedules, wind time series, airfoil polars). Inline,
 * RT-safe (no allocation, O(log n)). */
#ifndef OWT_INTERP_H
#define OWT_INTERP_H

#include <stddef.h>

/* Index lo of the segment [x[lo], x[lo+1]] holding v, for x[0] <= v < x[n-1] and n >= 2
 * (binary search; v == x[k] gives lo = k). Outside that range the result is clamped to the
 * first or last segment. */
static inline size_t owt_interp_segment(const double *x, size_t n, double v)
{
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (x[mid] <= v)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

/* y(v) linear between the table points, held at y[0] / y[n-1] outside [x[0], x[n-1]];
 * n == 1 gives y[0]. n must be >= 1. */
static inline double owt_interp_linear(const double *x, const double *y, size_t n, double v)
{
    if (n == 1 || v <= x[0])
        return y[0];
    if (v >= x[n - 1])
        return y[n - 1];
    size_t lo = owt_interp_segment(x, n, v), hi = lo + 1;
    double f = (v - x[lo]) / (x[hi] - x[lo]);
    return y[lo] + f * (y[hi] - y[lo]);
}

#endif
