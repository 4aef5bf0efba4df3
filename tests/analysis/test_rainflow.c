/* test_rainflow.c: rainflow counting against ASTM E1049-85 (2017) section 5.4.4 and its
 * worked example (Fig. 6), turning points, histogram, and DEL against closed forms. */
#include <stdint.h>

#include "check.h"
#include "owt/analysis.h"
#include "owt/err.h"

/* ASTM E1049 example load history (Fig. 6 of the standard; the same series is the reference
 * case of the iamlikeme/rainflow Python package, whose test expects exactly the table below). */
static const double astm_x[] = {-2, 1, -3, 5, -1, 3, -4, 4, -2};

static void test_astm_example(void)
{
    struct owt_rf_cycle c[16];
    size_t nc = 0;
    CHECK_OK(owt_rainflow_count(astm_x, 9, c, 16, &nc));
    /* Hand trace of the three-point rule (S = starting point):
     *  A-B (3)  half  (contains S; S -> B)      B-C (4)  half  (S -> C)
     *  E-F (4)  full                            C-D (8)  half  (S -> D)
     *  residue D-G (9), G-H (8), H-I (6): half each.
     * Standard's table: range 3: 0.5, 4: 1.5, 6: 0.5, 8: 1.0, 9: 0.5 (5, 7, 10: 0). */
    static const double want_range[] = {3, 4, 4, 8, 9, 8, 6};
    static const double want_count[] = {0.5, 0.5, 1.0, 0.5, 0.5, 0.5, 0.5};
    static const double want_mean[] = {-0.5, -1.0, 1.0, 1.0, 0.5, 0.0, 1.0};
    CHECK_EQ_U64(nc, 7);
    for (size_t i = 0; i < nc && i < 7; i++) {
        /* integer data, exact arithmetic */
        CHECK_NEAR(c[i].range, want_range[i], 0.0);
        CHECK_NEAR(c[i].count, want_count[i], 0.0);
        CHECK_NEAR(c[i].mean, want_mean[i], 0.0);
    }
    /* the standard's summary table, by range */
    double tab[11] = {0};
    for (size_t i = 0; i < nc; i++)
        tab[(int)c[i].range] += c[i].count;
    static const double want_tab[11] = {0, 0, 0, 0.5, 1.5, 0, 0.5, 0, 1.0, 0.5, 0};
    for (int r = 0; r <= 10; r++)
        CHECK_NEAR(tab[r], want_tab[r], 0.0);
    /* indices of the full cycle E-F */
    CHECK_EQ_U64(c[2].i_from, 4);
    CHECK_EQ_U64(c[2].i_to, 5);

    /* histogram: bins of width 1 over [0, 10] give the same table */
    double h[10], over = -1;
    CHECK_OK(owt_rainflow_histogram(c, nc, 10.0, 10, h, &over));
    for (int r = 0; r < 10; r++)
        CHECK_NEAR(h[r], want_tab[r], 0.0);
    CHECK_NEAR(over, 0.0, 0.0);
    CHECK_OK(owt_rainflow_histogram(c, nc, 8.0, 4, h, &over));
    /* [0,2) 0, [2,4) 0.5, [4,6) 1.5, [6,8] 0.5+1.0 ; 9 overflows */
    CHECK_NEAR(h[0], 0.0, 0.0);
    CHECK_NEAR(h[1], 0.5, 0.0);
    CHECK_NEAR(h[2], 1.5, 0.0);
    CHECK_NEAR(h[3], 1.5, 0.0);
    CHECK_NEAR(over, 0.5, 0.0);

    /* too small an output array is reported, not overrun */
    CHECK(owt_rainflow_count(astm_x, 9, c, 3, &nc) == OWT_E_RANGE);
}

static void test_turning_points(void)
{
    /* the ASTM history sampled densely (linear ramps, with plateaus) reduces to its 9 points */
    double x[200];
    size_t n = 0;
    for (size_t k = 0; k + 1 < 9; k++) {
        for (int s = 0; s < 10; s++)
            x[n++] = astm_x[k] + (astm_x[k + 1] - astm_x[k]) * s / 10.0;
        x[n++] = astm_x[k + 1]; /* plateau of two equal samples at each reversal */
    }
    x[n++] = astm_x[8];
    size_t tp[200], ntp = 0;
    CHECK_OK(owt_rf_turning_points(x, n, tp, &ntp));
    CHECK_EQ_U64(ntp, 9);
    for (size_t i = 0; i < ntp && i < 9; i++)
        CHECK_NEAR(x[tp[i]], astm_x[i], 0.0);

    struct owt_rf_cycle c[200];
    size_t nc = 0;
    CHECK_OK(owt_rainflow_count(x, n, c, owt_rainflow_max_cycles(n), &nc));
    CHECK_EQ_U64(nc, 7);
    double tab[11] = {0};
    for (size_t i = 0; i < nc; i++)
        tab[(int)(c[i].range + 0.5)] += c[i].count;
    CHECK_NEAR(tab[4], 1.5, 0.0);
    CHECK_NEAR(tab[8], 1.0, 0.0);
    CHECK_NEAR(tab[9], 0.5, 0.0);

    /* constant signal: one turning point, no cycles */
    double flat[5] = {1, 1, 1, 1, 1};
    CHECK_OK(owt_rf_turning_points(flat, 5, tp, &ntp));
    CHECK_EQ_U64(ntp, 1);
    CHECK_OK(owt_rainflow_count(flat, 5, c, 4, &nc));
    CHECK_EQ_U64(nc, 0);
    double bad[3] = {0, NAN, 1};
    CHECK(owt_rainflow_count(bad, 3, c, 2, &nc) == OWT_E_RANGE);
}

/* xorshift64*: a fixed-seed generator so the random histories are the same on every run */
static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static double rng_uniform(void)
{
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return (double)((rng_state * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}

static void test_invariants(void)
{
    /* Every full cycle consumes two ranges of the turning-point sequence and every half cycle
     * one, so sum(2 count) = n_tp - 1 exactly; the largest range counted is max - min. */
    enum { N = 5000 };
    static double x[N];
    static struct owt_rf_cycle c[N];
    static size_t tp[N];
    for (size_t i = 0; i < N; i++)
        x[i] = rng_uniform() * 2.0 - 1.0 + 0.3 * sin(0.01 * (double)i);
    size_t nc = 0, ntp = 0;
    CHECK_OK(owt_rf_turning_points(x, N, tp, &ntp));
    CHECK_OK(owt_rainflow_count(x, N, c, N, &nc));
    double twice = 0.0, rmax = 0.0;
    for (size_t i = 0; i < nc; i++) {
        twice += 2.0 * c[i].count;
        if (c[i].range > rmax)
            rmax = c[i].range;
    }
    CHECK_NEAR(twice, (double)(ntp - 1), 0.0);
    struct owt_stats st;
    CHECK_OK(owt_stats_compute(x, N, &st));
    CHECK_NEAR(rmax, st.peak_to_peak, 0.0);

    /* determinism: a second count is bit-identical */
    static struct owt_rf_cycle c2[N];
    size_t nc2 = 0;
    CHECK_OK(owt_rainflow_count(x, N, c2, N, &nc2));
    CHECK_EQ_U64(nc2, nc);
    CHECK(memcmp(c, c2, sizeof c[0] * nc) == 0);
}

static void test_del(void)
{
    /* Constant-amplitude cosine, amplitude A, k whole periods, sampled so that every peak and
     * valley is a sample: 2k reversals, each counted as a half cycle of range 2A (each range
     * contains the moving starting point), i.e. k cycles; DEL = 2A (k / N_eq)^(1/m). */
    enum { K = 37, SPP = 20, N = K * SPP + 1 };
    static double x[N];
    const double a = 2.5e7; /* a tower-base moment amplitude, N m */
    for (size_t i = 0; i < N; i++)
        x[i] = a * cos(2.0 * M_PI * (double)i / SPP);
    static struct owt_rf_cycle c[N];
    size_t nc = 0;
    CHECK_OK(owt_rainflow_count(x, N, c, N, &nc));
    double n_cyc = 0.0;
    for (size_t i = 0; i < nc; i++) {
        n_cyc += c[i].count;
        /* cos(2 pi j) in double differs from 1 by a few ulp */
        CHECK_REL(c[i].range, 2.0 * a, 1e-14);
    }
    CHECK_NEAR(n_cyc, (double)K, 0.0);
    const double dt_s = 0.05, dur_s = (N - 1) * dt_s;
    double del = 0.0;
    const double neq = owt_del_neq_1hz(dur_s);
    CHECK_OK(owt_del_signal(x, N, OWT_DEL_M_STEEL, neq, &del));
    /* pow() and the range's ulp-level error: 1e-12 relative */
    CHECK_REL(del, 2.0 * a * pow(K / neq, 1.0 / 4.0), 1e-12);
    CHECK_OK(owt_del_signal(x, N, 3.0, OWT_DEL_NEQ_1E7, &del));
    CHECK_REL(del, 2.0 * a * pow(K / 1e7, 1.0 / 3.0), 1e-12);
    /* DEL with N_eq = number of cycles equals the range itself, for any m */
    CHECK_OK(owt_del_cycles(c, nc, 10.0, (double)K, &del));
    CHECK_REL(del, 2.0 * a, 1e-12);

    /* the ASTM example by hand, m = 2, N_eq = 1:
     * 0.5*9 + 1.5*16 + 0.5*36 + 1.0*64 + 0.5*81 = 4.5 + 24 + 18 + 64 + 40.5 = 151 */
    struct owt_rf_cycle ca[16];
    CHECK_OK(owt_rainflow_count(astm_x, 9, ca, 16, &nc));
    CHECK_OK(owt_del_cycles(ca, nc, 2.0, 1.0, &del));
    CHECK_REL(del, sqrt(151.0), 1e-15);
    CHECK(owt_del_cycles(ca, nc, 0.0, 1.0, &del) == OWT_E_RANGE);
    CHECK(owt_del_cycles(ca, nc, 4.0, 0.0, &del) == OWT_E_RANGE);
}

int main(void)
{
    test_astm_example();
    test_turning_points();
    test_invariants();
    test_del();
    return CHECK_DONE();
}
