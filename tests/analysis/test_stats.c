/* test_stats.c: summary statistics against closed forms. */
#include "check.h"
#include "owt/analysis.h"
#include "owt/err.h"

int main(void)
{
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
