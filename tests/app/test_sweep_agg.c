/* test_sweep_agg.c: the aggregation of `owt-hil sweep` (src/app/app_sweep.c) against closed
 * forms: the rainflow DELs of a sampled sine (DEL = 2 A f^(1/m) at the 1 Hz equivalent) and
 * of the ASTM E1049 example history through the per-case metrics of a time-series CSV, the
 * IEC 61400-1 Rayleigh bin weights (sum 1, one bin by hand), and a lifetime DEL of 3 cases
 * computed by hand. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "../../src/app/app_sweep.h"

static void write_series(const char *path, const double *x, size_t n, double dt)
{
    FILE *f = fopen(path, "w");
    fprintf(f, "t_s,tower_base_moment_fa_Nm,nacelle_accel_fa_mps2\n");
    for (size_t i = 0; i < n; i++)
        fprintf(f, "%.17g,%.17g,%.17g\n", (double)i * dt, x[i], 0.5 * x[i]);
    fclose(f);
}

static double ray(double v, double vave)
{
    return 1.0 - exp(-M_PI * (v / (2 * vave)) * (v / (2 * vave)));
}

int main(void)
{
    char path[] = "/tmp/owt_sweep_aggXXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    close(fd);

    /* 1. a sine of amplitude A = 3e7 N m at f = 0.25 Hz, 20 whole periods, 16 samples a
     * period (every peak and valley sampled): 20 cycles of range 2A in 80 s, so
     * DEL_m = (20 (2A)^m / 80)^(1/m) = 2A f^(1/m). */
    {
        const double A = 3e7, f = 0.25, dt = 0.25;
        size_t n = 20 * 16 + 1;
        double *x = malloc(n * sizeof *x);
        for (size_t i = 0; i < n; i++)
            x[i] = A * cos(2 * M_PI * f * (double)i * dt);
        write_series(path, x, n, dt);
        free(x);
        struct sw_metrics m;
        memset(&m, 0, sizeof m);
        struct owt_diag d = {0};
        CHECK_OK(sw_metrics_from_csv(path, 0, &m, &d));
        CHECK_NEAR(m.duration_s, 80.0, 1e-12);
        CHECK(m.ch[0].present && !m.ch[2].present);
        for (int k = 0; k < SW_N_M; k++) {
            double want = 2 * A * pow(f, 1.0 / sw_del_m[k]);
            printf("sine: m = %g DEL %.9g (closed form %.9g)\n", sw_del_m[k], m.ch[0].del[k], want);
            CHECK_REL(m.ch[0].del[k], want, 1e-12);
            CHECK_REL(m.ch[4].del[k], 0.5 * want, 1e-12);
        }
        CHECK_NEAR(m.ch[0].max, A, 1e-6);
        CHECK_NEAR(m.ch[0].min, -A, 1e-6);
        /* settle_s drops the first 40 s: 10 cycles in 40 s, the same DEL */
        CHECK_OK(sw_metrics_from_csv(path, 40, &m, &d));
        CHECK_NEAR(m.duration_s, 40.0, 1e-12);
        CHECK_REL(m.ch[0].del[1], 2 * A * pow(f, 0.25), 1e-12);
    }

    /* 2. ASTM E1049-85 (2017) Fig. 6 / 5.4.4: -2 1 -3 5 -1 3 -4 4 -2 at 1 s: ranges 3 (0.5),
     * 4 (0.5), 4 (1), 8 (0.5), 9 (0.5), 8 (0.5), 6 (0.5); 8 s, N_eq = 8. */
    {
        const double h[9] = {-2, 1, -3, 5, -1, 3, -4, 4, -2};
        write_series(path, h, 9, 1.0);
        struct sw_metrics m;
        struct owt_diag d = {0};
        CHECK_OK(sw_metrics_from_csv(path, 0, &m, &d));
        for (int k = 0; k < SW_N_M; k++) {
            double e = sw_del_m[k];
            double s = 0.5 * pow(3, e) + 0.5 * pow(4, e) + pow(4, e) + 0.5 * pow(8, e) +
                       0.5 * pow(9, e) + 0.5 * pow(8, e) + 0.5 * pow(6, e);
            double want = pow(s / 8.0, 1.0 / e);
            printf("ASTM: m = %g DEL %.9g (by hand %.9g)\n", e, m.ch[0].del[k], want);
            CHECK_REL(m.ch[0].del[k], want, 1e-12);
        }
        CHECK_REL(m.ch[0].mean, 1.0 / 9.0, 1e-12);
        CHECK_EQ_I64((long long)m.ch[0].min, -4);
        CHECK_EQ_I64((long long)m.ch[0].max, 5);
    }
    unlink(path);

    /* 3. Rayleigh weights of 4, 6, ..., 24 m/s (bins 3-5, ..., 23-25) for V_ave = 10 m/s */
    {
        double v[11], w[11], sum = 0;
        for (int i = 0; i < 11; i++)
            v[i] = 4 + 2 * i;
        CHECK_OK(sw_rayleigh_weights(v, 11, 10.0, w));
        for (int i = 0; i < 11; i++)
            sum += w[i];
        printf("Rayleigh: sum of 11 weights - 1 = %.3g, w(10 m/s) = %.9g\n", sum - 1, w[3]);
        CHECK_NEAR(sum, 1.0, 1e-15);
        CHECK_REL(w[3], (ray(11, 10) - ray(9, 10)) / (ray(25, 10) - ray(3, 10)), 1e-13);
        CHECK_REL(sw_rayleigh_cdf(10, 10), 1 - exp(-M_PI / 4), 1e-15);
        double one = 7;
        CHECK_OK(sw_rayleigh_weights(&one, 1, 10.0, w));
        CHECK_NEAR(w[0], 1.0, 0);
        double bad[2] = {8, 8};
        CHECK(sw_rayleigh_weights(bad, 2, 10.0, w) < 0);
    }

    /* 4. lifetime DEL of 3 cases: 8 m/s (DEL a), 12 m/s two seeds (b, c), m = 4, V_ave 10:
     * bins [6, 10] and [10, 14]; P8 = F(10) - F(6), P12 = F(14) - F(10), normalised;
     * DEL = (w8 a^4 + w12 (b^4 + c^4) / 2)^(1/4). */
    {
        const double sp[3] = {12, 8, 12}, del[3] = {2.0e7, 1.0e7, 3.0e7};
        double p8 = ray(10, 10) - ray(6, 10), p12 = ray(14, 10) - ray(10, 10);
        double w8 = p8 / (p8 + p12), w12 = p12 / (p8 + p12);
        double want = pow(w8 * pow(1e7, 4) + w12 * (pow(2e7, 4) + pow(3e7, 4)) / 2, 0.25), got;
        CHECK_OK(sw_lifetime_del(sp, del, 3, 4.0, 10.0, &got));
        printf("lifetime DEL of 3 cases: %.9g (by hand %.9g; w8 %.6f, w12 %.6f)\n", got, want, w8,
               w12);
        CHECK_REL(got, want, 1e-13);
        /* one speed: the mean damage of the seeds */
        const double s1[2] = {11, 11}, d1[2] = {1, 2};
        CHECK_OK(sw_lifetime_del(s1, d1, 2, 3.0, 10.0, &got));
        CHECK_REL(got, pow(4.5, 1.0 / 3), 1e-14);
    }
    return CHECK_DONE();
}
