/* test_fas.c: Fourier amplitude spectrum scaling (sinusoid of amplitude A gives a peak of A),
 * Parseval, dominant frequency with parabolic interpolation and bands, determinism. */
#include <stdint.h>

#include "check.h"
#include "owt/analysis.h"
#include "owt/err.h"

static uint64_t rng_state = 0x2545F4914F6CDD1Dull;
static double rng_uniform(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (double)((rng_state * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}

static void test_on_bin(void)
{
    enum { N = 1024, NB = N / 2 + 1 };
    const double dt_s = 0.01, df_Hz = 1.0 / (N * dt_s);
    static double x[N], amp[NB], f[NB];
    const double a1 = 3.7, a2 = 0.6, dc = 1.5;
    for (size_t j = 0; j < N; j++) {
        double t = (double)j * dt_s;
        x[j] =
            dc + a1 * sin(2 * M_PI * 50 * df_Hz * t) + a2 * cos(2 * M_PI * 123 * df_Hz * t + 0.7);
    }
    struct owt_fas *p = NULL;
    CHECK_OK(owt_fas_create(N, &p));
    CHECK_EQ_U64(owt_fas_bins(p), NB);
    CHECK_OK(owt_fas_compute(p, x, dt_s, NULL, amp, f));
    /* on-bin tones, no window: exact up to FFT rounding (~1e-13 of the largest amplitude);
     * the brief's bound is 1 %, this is far inside it */
    CHECK_REL(amp[50], a1, 1e-12);
    CHECK_REL(amp[123], a2, 1e-12);
    CHECK_REL(amp[0], dc, 1e-12);
    CHECK_NEAR(f[50], 50 * df_Hz, 1e-15);
    CHECK_NEAR(f[NB - 1], 0.5 / dt_s, 1e-12);
    double leak = 0;
    for (size_t k = 1; k < NB; k++)
        if (k != 50 && k != 123 && amp[k] > leak)
            leak = amp[k];
    CHECK(leak < 1e-12);

    /* Hann: the on-bin amplitude is still exact (sum(w)/2 normalisation); mean removal
     * empties DC (and its Hann neighbour bin 1) */
    struct owt_fas_opts o = {.remove_mean = 1, .hann = 1};
    CHECK_OK(owt_fas_compute(p, x, dt_s, &o, amp, NULL));
    CHECK_REL(amp[50], a1, 1e-12);
    CHECK_REL(amp[123], a2, 1e-12);
    /* Hann spreads an on-bin tone onto k +- 1 at half its amplitude (2 * A/4 / (n/2) * n/2) */
    CHECK_REL(amp[49], a1 / 2, 1e-12);
    CHECK_NEAR(amp[0], 0.0, 1e-12);
    CHECK_NEAR(amp[1], 0.0, 1e-12);

    struct owt_peak pk;
    CHECK_OK(owt_fas_dominant(amp, NB, df_Hz, 0, 0, 1, &pk));
    CHECK_EQ_U64(pk.bin, 50);
    /* symmetric neighbours: the parabola's vertex is the bin itself */
    CHECK_NEAR(pk.freq_Hz, 50 * df_Hz, 1e-12);
    /* band that excludes the big tone finds the small one */
    CHECK_OK(owt_fas_dominant(amp, NB, df_Hz, 100 * df_Hz, 200 * df_Hz, 1, &pk));
    CHECK_EQ_U64(pk.bin, 123);
    CHECK_REL(pk.amp, a2, 1e-12);
    CHECK(owt_fas_dominant(amp, NB, df_Hz, 0.4 * df_Hz, 0.6 * df_Hz, 1, &pk) == OWT_E_RANGE);
    CHECK(owt_fas_compute(p, x, 0.0, NULL, amp, NULL) == OWT_E_RANGE);
    /* a constant signal has no dominant frequency */
    for (size_t j = 0; j < N; j++)
        x[j] = 2.0;
    CHECK_OK(owt_fas_compute(p, x, dt_s, &o, amp, NULL));
    CHECK_OK(owt_fas_dominant(amp, NB, df_Hz, 0, 0, OWT_FAS_INTERP_LOG, &pk));
    CHECK_NEAR(pk.freq_Hz, 0.0, 0.0);
    CHECK_NEAR(pk.amp, 0.0, 0.0);
    owt_fas_free(&p);
    CHECK(p == NULL);
}

static void test_off_bin(void)
{
    /* Tones swept between bins 16 and 17, Hann window. The largest bin is within half a bin.
     * Bounds, from the worst case of a 0.01-bin sweep (docs/analysis.md), each with a margin:
     *  - parabola on amplitudes: bias <= 0.053 bin, amplitude <= 6.6 % -> 0.06 bin, 7 %;
     *  - parabola on log amplitudes: bias <= 0.016 bin, amplitude <= 3.8 % -> 0.02 bin, 4 %;
     * against up to 0.5 bin and the 15 % Hann scalloping loss without interpolation. */
    enum { N = 2000, NB = N / 2 + 1 };
    const double dt_s = 0.05, df_Hz = 1.0 / (N * dt_s);
    static double x[N], amp[NB];
    struct owt_fas *p = NULL;
    CHECK_OK(owt_fas_create(N, &p));
    const struct owt_fas_opts o = {.remove_mean = 1, .hann = 1};
    double worst[3] = {0}, worst_amp[3] = {0};
    const double tol_f[3] = {0.5 + 1e-9, 0.06, 0.02}, tol_a[3] = {0.16, 0.07, 0.04};
    for (int i = 0; i <= 20; i++) {
        const double kf = 16.0 + 0.05 * i, a = 0.42;
        for (size_t j = 0; j < N; j++)
            x[j] = a * sin(2 * M_PI * kf * df_Hz * (double)j * dt_s + 0.3);
        CHECK_OK(owt_fas_compute(p, x, dt_s, &o, amp, NULL));
        for (int m = 0; m < 3; m++) {
            struct owt_peak pk;
            CHECK_OK(owt_fas_dominant(amp, NB, df_Hz, 0, 0, m, &pk));
            double e = fabs(pk.freq_Hz / df_Hz - kf), ea = fabs(pk.amp - a) / a;
            CHECK(e <= tol_f[m]);
            CHECK(ea <= tol_a[m]);
            if (e > worst[m])
                worst[m] = e;
            if (ea > worst_amp[m])
                worst_amp[m] = ea;
        }
    }
    /* interpolation must actually help at the worst point (mid-bin) */
    CHECK(worst[1] < 0.2 * worst[0] && worst[2] < worst[1]);
    CHECK(worst_amp[1] < 0.5 * worst_amp[0] && worst_amp[2] < worst_amp[1]);
    printf("off-bin worst DF error (bins) none/parabolic/log: %.4f %.4f %.4f; "
           "amplitude: %.4f %.4f %.4f\n",
           worst[0], worst[1], worst[2], worst_amp[0], worst_amp[1], worst_amp[2]);
    owt_fas_free(&p);
}

static void test_parseval(void)
{
    /* mean(x^2) = amp0^2 + sum amp_k^2/2 + ampNyq^2 (even n); odd n has no Nyquist bin.
     * Summation rounding over ~1e3 terms: 1e-12 relative. */
    const size_t ns[] = {1000, 999, 4096};
    for (size_t t = 0; t < 3; t++) {
        size_t n = ns[t], nb = n / 2 + 1;
        double *x = malloc(n * sizeof *x), *amp = malloc(nb * sizeof *amp);
        double ms = 0;
        for (size_t j = 0; j < n; j++) {
            x[j] = 0.5 + rng_uniform() - 0.5 * rng_uniform();
            ms += x[j] * x[j];
        }
        ms /= (double)n;
        struct owt_fas *p = NULL;
        CHECK_OK(owt_fas_create(n, &p));
        CHECK_OK(owt_fas_compute(p, x, 0.1, NULL, amp, NULL));
        double e = amp[0] * amp[0];
        for (size_t k = 1; k < nb; k++)
            e += (n % 2 == 0 && k == n / 2) ? amp[k] * amp[k] : 0.5 * amp[k] * amp[k];
        CHECK_REL(e, ms, 1e-12);
        owt_fas_free(&p);
        free(x);
        free(amp);
    }
}

static void test_damped_mode(void)
{
    /* A decaying first tower mode (0.16 Hz, 1 % damping) plus a 12 s wave response, 600 s at
     * 20 Hz, as in the paper's Fig. 5: the DF is the damped natural frequency
     * fd = f0 sqrt(1 - zeta^2) within the spectral resolution 1/600 Hz; a band around the
     * wave frequency finds 1/12 Hz. */
    enum { N = 12000, NB = N / 2 + 1 };
    const double dt_s = 0.05, f0 = 0.16, z = 0.01, fw = 1.0 / 12.0;
    static double x[N], amp[NB], f[NB];
    for (size_t j = 0; j < N; j++) {
        double t = (double)j * dt_s, w0 = 2 * M_PI * f0;
        x[j] =
            0.8 * exp(-z * w0 * t) * sin(w0 * sqrt(1 - z * z) * t) + 0.05 * sin(2 * M_PI * fw * t);
    }
    struct owt_peak pk;
    const struct owt_fas_opts o = {.remove_mean = 1, .hann = 0};
    CHECK_OK(owt_fas_dominant_of(x, N, dt_s, &o, 0, 0, &pk, amp, f));
    CHECK_NEAR(pk.freq_Hz, f0 * sqrt(1 - z * z), 1.0 / 600.0);
    CHECK_OK(owt_fas_dominant_of(x, N, dt_s, &o, 0.05, 0.12, &pk, NULL, NULL));
    CHECK_NEAR(pk.freq_Hz, fw, 0.5 / 600.0);
    /* 600 s = 50 wave periods: on-bin, amplitude exact to the leakage of the mode's peak
     * (its Lorentzian tail at 0.077 Hz from 0.16 Hz is ~1e-4 of 0.8) */
    CHECK_NEAR(pk.amp, 0.05, 5e-3);
}

static void test_determinism(void)
{
    enum { N = 3000, NB = N / 2 + 1 };
    static double x[N], a1[NB], a2[NB], a3[NB];
    for (size_t j = 0; j < N; j++)
        x[j] = rng_uniform();
    struct owt_fas *p = NULL, *q = NULL;
    const struct owt_fas_opts o = {.remove_mean = 1, .hann = 1};
    CHECK_OK(owt_fas_create(N, &p));
    CHECK_OK(owt_fas_create(N, &q));
    CHECK_OK(owt_fas_compute(p, x, 0.01, &o, a1, NULL));
    CHECK_OK(owt_fas_compute(p, x, 0.01, &o, a2, NULL));
    CHECK_OK(owt_fas_compute(q, x, 0.01, &o, a3, NULL));
    /* bit for bit (the same plan, a second plan) */
    /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bit for bit is the assertion */
    CHECK(memcmp(a1, a2, sizeof a1) == 0);
    /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bit for bit is the assertion */
    CHECK(memcmp(a1, a3, sizeof a1) == 0);
    owt_fas_free(&p);
    owt_fas_free(&q);
    owt_fas_free(&q); /* NULL-safe */
    CHECK(owt_fas_create(1, &p) == OWT_E_RANGE && p == NULL);
}

/* issue 19: one dominant-frequency rule; a slow drift below OWT_DF_RULE_F_LO_HZ does not win */
static void test_df_rule(void)
{
    enum { N = 12000 };
    static double x[N];
    const double dt = 0.05;
    for (size_t j = 0; j < N; j++) {
        double t = (double)j * dt;
        x[j] = 5.0 * sin(2.0 * M_PI * 0.0083 * t) + 0.5 * sin(2.0 * M_PI * 0.15 * t);
    }
    struct owt_peak pk, all;
    CHECK_OK(owt_df_rule(x, N, dt, &pk));
    CHECK_NEAR(pk.freq_Hz, 0.15, 2e-3);
    CHECK_OK(
        owt_fas_dominant_of(x, N, dt, &(struct owt_fas_opts){1, 0}, 0.0, 0.0, &all, NULL, NULL));
    CHECK_NEAR(all.freq_Hz, 0.0083, 2e-3);
    /* owt_summarize with the rule's options gives the very same peak */
    struct owt_summary_opts so = {.interp = OWT_FAS_INTERP_PARABOLIC,
                                  .f_lo_Hz = OWT_DF_RULE_F_LO_HZ};
    struct owt_summary sm;
    CHECK_OK(owt_summarize(x, N, dt, &so, &sm));
    CHECK(sm.dominant.freq_Hz == pk.freq_Hz && sm.dominant.amp == pk.amp);
}

/* Welch PSD: an on-bin sine's variance A^2/2 is the PSD's integral, its peak on its bin */
static void test_welch(void)
{
    enum { N = 4096 };
    static double x[N], p[N], f[N];
    const double dt = 0.1, A = 2.0;
    size_t seg = owt_psd_welch_seg(N), navg = 0;
    CHECK_EQ_I64(seg, 1024);
    CHECK_EQ_I64(owt_psd_welch_seg(10), 10);
    CHECK_EQ_I64(owt_psd_welch_seg(100), 16);
    const size_t k0 = 100; /* on a segment bin */
    for (size_t j = 0; j < N; j++)
        x[j] = 3.0 + A * sin(2.0 * M_PI * (double)k0 * (double)j / (double)seg);
    CHECK_OK(owt_psd_welch(x, N, dt, seg, p, f, &navg));
    CHECK_EQ_I64(navg, 7);
    double sum = 0.0;
    size_t kmax = 0;
    for (size_t k = 0; k <= seg / 2; k++) {
        sum += p[k] * f[1];
        if (p[k] > p[kmax])
            kmax = k;
    }
    CHECK_REL(sum, A * A / 2.0, 1e-9);
    CHECK_EQ_I64(kmax, k0);
    CHECK_NEAR(f[k0], (double)k0 / ((double)seg * dt), 1e-12);
    CHECK_EQ_I64(owt_psd_welch(x, N, dt, 2, p, f, NULL), OWT_E_RANGE);
    CHECK_EQ_I64(owt_psd_welch(x, N, dt, N + 1, p, f, NULL), OWT_E_RANGE);
    CHECK_EQ_I64(owt_psd_welch(x, N, 0.0, seg, p, f, NULL), OWT_E_RANGE);
}

int main(void)
{
    test_df_rule();
    test_welch();
    test_on_bin();
    test_off_bin();
    test_parseval();
    test_damped_mode();
    test_determinism();
    return CHECK_DONE();
}
