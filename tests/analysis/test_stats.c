/* test_stats.c: summary statistics against closed forms. */
#include "check.h"
#include "owt/analysis.h"
#include "owt/err.h"

static void test_summary(void)
{
    /* c + A cos(2 pi f t) over K whole periods of SPP samples (N = K SPP, so f is bin K):
     * DF = K / (N dt) and the FAS peak = A (on-bin, rectangular window; the mean is removed);
     * rainflow: turning points A, -A, ..., -A (2K points) and the last sample
     * A cos(2 pi (SPP-1)/SPP); every range 2A counts as a half cycle (each contains the moving
     * start point) and so does the final shorter range r_end = A (1 + cos(2 pi / SPP)):
     * sum n S^m = (2K - 1)/2 (2A)^m + 1/2 r_end^m. */
    enum { K = 30, SPP = 16, N = K * SPP };
    static double x[N];
    const double dt_s = 0.25, a = 3.0e6, c = 1.0e6;
    for (size_t j = 0; j < N; j++)
        x[j] = c + a * cos(2.0 * M_PI * (double)j / SPP);
    const struct owt_summary_opts o = {.interp = OWT_FAS_INTERP_PARABOLIC};
    struct owt_summary s;
    CHECK_OK(owt_summarize(x, N, dt_s, &o, &s));
    CHECK_REL(s.stats.mean, c, 1e-12);
    CHECK_REL(s.stats.rms_ac, a / sqrt(2.0), 1e-12);
    CHECK_REL(s.stats.max, c + a, 1e-15);
    CHECK_EQ_U64(s.dominant.bin, K);
    CHECK_REL(s.dominant.freq_Hz, K / (N * dt_s), 1e-12);
    CHECK_REL(s.dominant.amp, a, 1e-12);
    CHECK_NEAR(s.del_m, 4.0, 0.0);
    CHECK_NEAR(s.duration_s, (N - 1) * dt_s, 0.0);
    CHECK_NEAR(s.del_neq, (N - 1) * dt_s, 0.0);
    double r_end = a * (1.0 + cos(2.0 * M_PI / SPP));
    double sum = (2.0 * K - 1.0) / 2.0 * pow(2.0 * a, 4.0) + 0.5 * pow(r_end, 4.0);
    /* ulp-level errors of cos() at the sampled peaks, through pow: 1e-12 */
    CHECK_REL(s.del, pow(sum / s.del_neq, 0.25), 1e-12);
    /* explicit m and N_eq */
    const struct owt_summary_opts o2 = {.del_m = 3.0, .del_neq = 1e7};
    CHECK_OK(owt_summarize(x, N, dt_s, &o2, &s));
    sum = (2.0 * K - 1.0) / 2.0 * pow(2.0 * a, 3.0) + 0.5 * pow(r_end, 3.0);
    CHECK_REL(s.del, cbrt(sum / 1e7), 1e-12);
    CHECK(owt_summarize(x, 1, dt_s, NULL, &s) == OWT_E_RANGE);
}

int main(void)
{
    test_summary();

    /* small integer data: exact values */
    const double x[] = {2, -4, 4, 4, 5, 5, 7, 9};
    struct owt_stats s;
    CHECK_OK(owt_stats_compute(x, 8, &s));
    CHECK_NEAR(s.mean, 4.0, 0.0);
    /* sum x^2 = 4+16+16+16+25+25+49+81 = 232 */
    CHECK_NEAR(s.rms, sqrt(232.0 / 8.0), 1e-15);
    /* sum (x-4)^2 = 4+64+0+0+1+1+9+25 = 104 */
    CHECK_NEAR(s.rms_ac, sqrt(104.0 / 8.0), 1e-15);
    CHECK_NEAR(s.std, sqrt(104.0 / 7.0), 1e-15);
    CHECK_NEAR(s.min, -4.0, 0.0);
    CHECK_NEAR(s.max, 9.0, 0.0);
    CHECK_EQ_U64(s.i_min, 1);
    CHECK_EQ_U64(s.i_max, 7);
    CHECK_NEAR(s.peak_abs, 9.0, 0.0);
    CHECK_NEAR(s.peak_to_peak, 13.0, 0.0);

    /* peak_abs picks the negative extreme when it is larger */
    const double y[] = {1, -3, 2};
    CHECK_OK(owt_stats_compute(y, 3, &s));
    CHECK_NEAR(s.peak_abs, 3.0, 0.0);

    /* sine over whole periods plus offset: mean c, rms_ac A/sqrt 2, rms sqrt(c^2 + A^2/2)
     * (discrete sums of sin, sin^2 over whole periods are exact up to rounding: 1e-12) */
    enum { N = 1000 };
    static double z[N];
    const double a = 0.8, c = 3.0;
    for (size_t i = 0; i < N; i++)
        z[i] = c + a * sin(2.0 * M_PI * 7.0 * (double)i / N);
    CHECK_OK(owt_stats_compute(z, N, &s));
    CHECK_NEAR(s.mean, c, 1e-12);
    CHECK_NEAR(s.rms_ac, a / sqrt(2.0), 1e-12);
    CHECK_NEAR(s.rms, sqrt(c * c + a * a / 2.0), 1e-12);
    CHECK_NEAR(s.std, a / sqrt(2.0) * sqrt((double)N / (N - 1)), 1e-12);

    /* one sample; bad input */
    CHECK_OK(owt_stats_compute(x, 1, &s));
    CHECK_NEAR(s.std, 0.0, 0.0);
    CHECK_NEAR(s.rms, 2.0, 0.0);
    CHECK(owt_stats_compute(x, 0, &s) == OWT_E_RANGE);
    const double bad[] = {1, INFINITY};
    CHECK(owt_stats_compute(bad, 2, &s) == OWT_E_RANGE);
    return CHECK_DONE();
}
