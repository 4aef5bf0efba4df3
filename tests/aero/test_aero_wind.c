/* test_aero_wind: steady and hub-series winds, the Veers turbulence generator against the
 * IEC 61400-1 model (hub standard deviation, Kaimal spectrum, exponential coherence),
 * determinism, Taylor sampling and the TurbSim .bts round trip. */
#include <complex.h>
#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "owt/cfg.h"
#include "owt/wind.h"

#define NT (1u << 15) /* 3276.8 s at 0.1 s: a long record, periodic */

static double grid_val(const struct owt_wind_grid *g, size_t it, size_t iz, size_t iy, int k)
{
    return g->vel_mps[((it * g->nz + iz) * g->ny + iy) * g->stride + (size_t)k];
}

/* Fourier coefficients of a point's component (forward FFT, unnormalised). */
static void point_fft(const struct owt_wind_grid *g, size_t iz, size_t iy, int k, double *buf,
                      fftw_complex *X, fftw_plan p)
{
    for (size_t it = 0; it < g->nt; it++)
        buf[it] = grid_val(g, it, iz, iy, k);
    fftw_execute_dft_r2c(p, buf, X);
}

static void test_steady_hub(void)
{
    struct owt_wind *w = NULL;
    double uvw[3];
    CHECK_OK(owt_wind_steady(10.0, 170.0, 0.14, &w));
    owt_wind_sample(w, 3.0, 0.0, 0.0, 170.0, uvw);
    CHECK_NEAR(uvw[0], 10.0, 1e-12);
    owt_wind_sample(w, 3.0, 0.0, 50.0, 340.0, uvw);
    CHECK_NEAR(uvw[0], 10.0 * pow(2.0, 0.14), 1e-12); /* power law */
    CHECK_NEAR(uvw[1], 0.0, 0.0);
    owt_wind_free(&w);
    CHECK(w == NULL);
    const double t[] = {0.0, 10.0, 20.0}, u[] = {8.0, 12.0, 12.0};
    CHECK_OK(owt_wind_hub_series(t, u, 3, 170.0, 0.0, &w));
    owt_wind_sample(w, 5.0, 0.0, 30.0, 100.0, uvw);
    CHECK_NEAR(uvw[0], 10.0, 1e-12); /* linear in time, uniform without shear */
    owt_wind_sample(w, 99.0, 0.0, 0.0, 170.0, uvw);
    CHECK_NEAR(uvw[0], 12.0, 1e-12); /* held after the end */
    owt_wind_free(&w);
    const double tb[] = {0.0, 0.0};
    CHECK(owt_wind_hub_series(tb, u, 2, 170.0, 0.0, &w) == OWT_E_RANGE);
}

static void test_config(void)
{
    static const char ok[] =
        "kind: turbulent\nhub_speed_mps: 12\nduration_s: 20\ngrid_points_count: 3\n"
        "grid_width_m: 200\ngrid_height_m: 200\nturb_class: C\nbts_file: x.bts\n";
    struct owt_cfg *c = NULL;
    struct owt_diag d = {0};
    struct owt_wind *w = NULL;
    CHECK_OK(owt_cfg_parse(ok, sizeof ok - 1, "wind.yaml", &c, &d));
    CHECK_OK(owt_wind_create(owt_cfg_root(c), &w, &d));
    CHECK_OK(owt_cfg_check_unused(c, &d)); /* keys of other kinds are accepted */
    struct owt_wind_grid g;
    CHECK_OK(owt_wind_grid(w, &g));
    CHECK_EQ_U64(g.ny, 3);
    CHECK_EQ_U64(g.nt, 200);
    CHECK_NEAR(g.dy_m, 100.0, 1e-12);
    CHECK_NEAR(owt_wind_hub_speed_mps(w), 12.0, 0.0);
    owt_wind_free(&w);
    owt_cfg_free(&c);
    static const char typo[] = "kind: steady\nhub_speed_mps: 12\nshear_exponent: 0.2\n";
    CHECK_OK(owt_cfg_parse(typo, sizeof typo - 1, "wind.yaml", &c, &d));
    CHECK(owt_wind_create(owt_cfg_root(c), &w, &d) == OWT_E_CONFIG);
    CHECK(w == NULL);
    CHECK_EQ_I64(d.line, 3);
    CHECK(strstr(d.msg, "shear_exponent") != NULL);
    owt_cfg_free(&c);
    static const char badkind[] = "kind: gusty\n";
    CHECK_OK(owt_cfg_parse(badkind, sizeof badkind - 1, "wind.yaml", &c, &d));
    CHECK(owt_wind_create(owt_cfg_root(c), &w, &d) == OWT_E_CONFIG);
    owt_cfg_free(&c);
}

/* The field the statistical checks read: 5 x 5 points 25 m apart, IEC class A at 10 m/s,
 * one long periodic record (NT steps of 0.1 s), seed 42. */
static const double V = 10.0, L1 = 42.0;
static const size_t hz = 2, hy = 2; /* hub grid point */
#define DF (1.0 / (NT * 0.1))       /* the record's frequency step */

static void test_iec_closed_forms(void)
{
    /* IEC closed forms */
    CHECK_NEAR(owt_wind_sigma1_mps(OWT_WIND_CLASS_A, 10.0), 0.16 * 13.1, 1e-12);
    CHECK_NEAR(owt_wind_sigma1_mps(OWT_WIND_CLASS_C, 10.0), 0.12 * 13.1, 1e-12);
    CHECK_NEAR(owt_wind_iec_coherence(0.0, 340.2, 10.0, 42.0), exp(-12.0 * 0.12), 1e-12);
}

/* Hub-point mean and standard deviations against sigma1 and the discrete Kaimal variance. */
static void test_hub_stats(const struct owt_wind_grid *gp)
{
    const struct owt_wind_grid g = *gp;
    const double sigma1 = owt_wind_sigma1_mps(OWT_WIND_CLASS_A, V), df = DF;
    CHECK_NEAR(g.z0_m + 2 * g.dz_m, 170.0, 1e-9);
    double m[3] = {0}, s2[3] = {0};
    for (int k = 0; k < 3; k++) {
        for (size_t it = 0; it < g.nt; it++)
            m[k] += grid_val(&g, it, hz, hy, k);
        m[k] /= (double)g.nt;
        for (size_t it = 0; it < g.nt; it++) {
            double x = grid_val(&g, it, hz, hy, k) - m[k];
            s2[k] += x * x;
        }
        s2[k] = sqrt(s2[k] / (double)g.nt);
    }
    printf("hub: mean u %.4f, std u/v/w %.4f %.4f %.4f (sigma1 %.4f, targets x1, 0.8, 0.5)\n", m[0],
           s2[0], s2[1], s2[2], sigma1);
    CHECK_NEAR(m[0], V, 1e-4); /* zero-mean fluctuations (f = 0 term is zero) */
    /* 5 %: the record holds the Kaimal variance between 1/T and Nyquist, which is 97.5 %
     * of sigma1 for T = 3277 s (2.0 % below 1/T, 0.5 % above 5 Hz, in sigma) */
    CHECK_REL(s2[0], sigma1, 0.05);
    CHECK_REL(s2[1], 0.8 * sigma1, 0.05);
    CHECK_REL(s2[2], 0.5 * sigma1, 0.05);
    /* the discrete variance is exactly the sum of the discrete spectrum at the hub point */
    double var_d = 0.0;
    for (size_t mm = 1; mm < NT / 2; mm++)
        var_d += owt_wind_kaimal_psd(0, mm * df, sigma1, V, L1) * df;
    CHECK_REL(s2[0], sqrt(var_d), 1e-4); /* float storage of the field: 1e-7 */
}

static void test_spectra_coherence(const struct owt_wind_grid *gp)
{
    const struct owt_wind_grid g = *gp;
    const double sigma1 = owt_wind_sigma1_mps(OWT_WIND_CLASS_A, V), df = DF;
    /* spectra and coherence, band-averaged over log-spaced bands */
    double *buf = fftw_malloc(NT * sizeof(double));
    fftw_complex *Xa = fftw_malloc((NT / 2 + 1) * sizeof(fftw_complex));
    fftw_complex *Xb = fftw_malloc((NT / 2 + 1) * sizeof(fftw_complex));
    fftw_plan plan = fftw_plan_dft_r2c_1d((int)NT, buf, Xa, FFTW_ESTIMATE);
    const double edges[] = {0.003, 0.01, 0.02, 0.04, 0.08, 0.16, 0.32, 0.64, 1.28, 2.56, 4.9};
    const size_t nb = sizeof edges / sizeof edges[0] - 1;
    /* hub point u, a corner point u, and the hub point's w */
    struct {
        size_t iz, iy;
        int k;
        double tol_scale;
    } pts[] = {{hz, hy, 0, 0}, {0, 4, 0, 1}, {hz, hy, 2, 0}};
    for (size_t q = 0; q < 3; q++) {
        point_fft(&g, pts[q].iz, pts[q].iy, pts[q].k, buf, Xa, plan);
        for (size_t b = 0; b < nb; b++) {
            size_t m0 = (size_t)ceil(edges[b] / df), m1 = (size_t)floor(edges[b + 1] / df);
            double est = 0.0, ref = 0.0;
            for (size_t mm = m0; mm <= m1; mm++) {
                double a2 = creal(Xa[mm]) * creal(Xa[mm]) + cimag(Xa[mm]) * cimag(Xa[mm]);
                est += 2.0 * a2 / ((double)NT * NT * df);
                ref += owt_wind_kaimal_psd(pts[q].k, mm * df, sigma1, V, L1);
            }
            double K = (double)(m1 - m0 + 1);
            /* The hub point leads the Cholesky order: its amplitudes are exact (float
             * rounding only). Elsewhere the random-phase mixing of K bins gives a relative
             * scatter of about 1/sqrt(K): 4 standard deviations plus 1 %. */
            double tol = pts[q].tol_scale > 0 ? 4.0 / sqrt(K) + 0.01 : 1e-4;
            CHECK_REL(est, ref, tol);
        }
    }
    /* coherence of u between points 25, 50 and 100 m apart, and none for v */
    struct {
        size_t za, ya, zb, yb;
        int k;
    } pairs[] = {{hz, hy, hz, 3, 0}, {hz, hy, hz, 4, 0}, {hz, 0, hz, 4, 0},
                 {hz, hy, 3, hy, 0}, {1, 1, 1, 3, 0},    {hz, hy, hz, 3, 1}};
    for (size_t q = 0; q < sizeof pairs / sizeof pairs[0]; q++) {
        double r = hypot(((double)pairs[q].ya - (double)pairs[q].yb) * g.dy_m,
                         ((double)pairs[q].za - (double)pairs[q].zb) * g.dz_m);
        point_fft(&g, pairs[q].za, pairs[q].ya, pairs[q].k, buf, Xa, plan);
        point_fft(&g, pairs[q].zb, pairs[q].yb, pairs[q].k, buf, Xb, plan);
        for (size_t b = 0; b + 4 < nb; b++) {
            size_t m0 = (size_t)ceil(edges[b] / df), m1 = (size_t)floor(edges[b + 1] / df);
            double cr = 0.0, pa = 0.0, pb = 0.0, num = 0.0, den = 0.0;
            for (size_t mm = m0; mm <= m1; mm++) {
                cr += creal(Xa[mm] * conj(Xb[mm]));
                pa += creal(Xa[mm] * conj(Xa[mm]));
                pb += creal(Xb[mm] * conj(Xb[mm]));
                double s = owt_wind_kaimal_psd(0, mm * df, sigma1, V, L1);
                num += s * owt_wind_iec_coherence(mm * df, r, V, L1);
                den += s;
            }
            double coh = cr / sqrt(pa * pb), model = pairs[q].k == 0 ? num / den : 0.0;
            double K = (double)(m1 - m0 + 1);
            printf("coh k=%d r=%5.1f m band %.3f-%.3f Hz: %.3f (IEC %.3f, %zu bins)\n", pairs[q].k,
                   r, edges[b], edges[b + 1], coh, model, m1 - m0 + 1);
            /* co-coherence estimate of K bins: scatter about (1 - coh^2)/sqrt(K); 4 of them */
            CHECK_NEAR(coh, model, 4.0 * (1.0 - model * model) / sqrt(K) + 0.02);
        }
    }
    fftw_destroy_plan(plan);
    fftw_free(Xb);
    fftw_free(Xa);
    fftw_free(buf);
}

static void test_sampling(const struct owt_wind *w, const struct owt_wind_grid *gp)
{
    const struct owt_wind_grid g = *gp;
    /* sampling: grid nodes exactly, Taylor's frozen turbulence, periodic wrap */
    double uvw[3], uvw2[3];
    double y = g.y0_m + 3 * g.dy_m, z = g.z0_m + 1 * g.dz_m;
    owt_wind_sample(w, 7 * g.dt_s, 0.0, y, z, uvw);
    for (int k = 0; k < 3; k++)
        CHECK_NEAR(uvw[k], grid_val(&g, 7, 1, 3, k), 1e-6);
    owt_wind_sample(w, 7 * g.dt_s + 0.25, V * 0.25, y, z, uvw2); /* 2.5 m downwind */
    for (int k = 0; k < 3; k++)
        CHECK_NEAR(uvw2[k], uvw[k], 1e-5);
    owt_wind_sample(w, 7 * g.dt_s + NT * g.dt_s, 0.0, y, z, uvw2);
    for (int k = 0; k < 3; k++)
        CHECK_NEAR(uvw2[k], uvw[k], 1e-5);
    /* bilinear midway between two nodes in y at a node time */
    owt_wind_sample(w, 7 * g.dt_s, 0.0, y + 0.5 * g.dy_m, z, uvw2);
    CHECK_NEAR(uvw2[0], 0.5 * (grid_val(&g, 7, 1, 3, 0) + grid_val(&g, 7, 1, 4, 0)), 1e-5);
}

static void test_bts(const struct owt_wind *w, const struct owt_wind_grid *gp)
{
    const struct owt_wind_grid g = *gp;
    /* .bts: write -> read exact to the int16 resolution (range / 65535 per component) */
    char path[] = "/tmp/owt_test_wind_XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    close(fd);
    CHECK_OK(owt_wind_write_bts(w, path, "owt-hil test field"));
    {
        /* header: ID 8 (periodic, as TurbSim writes for a periodic record), nz, ny */
        unsigned char h[10] = {0};
        FILE *f = fopen(path, "rb");
        CHECK(f && fread(h, 1, sizeof h, f) == sizeof h);
        if (f)
            fclose(f);
        CHECK_EQ_I64(h[0] | h[1] << 8, 8);
        CHECK_EQ_I64(h[2] | h[3] << 8, 5);
    }
    struct owt_wind *r = NULL;
    struct owt_diag d = {0};
    CHECK_OK(owt_wind_read_bts(path, 0.0, &r, &d));
    if (r) {
        struct owt_wind_grid gr;
        CHECK_OK(owt_wind_grid(r, &gr));
        CHECK_EQ_U64(gr.nt, g.nt);
        CHECK_EQ_U64(gr.ny, g.ny);
        CHECK_EQ_U64(gr.nz, g.nz);
        CHECK_NEAR(gr.dt_s, g.dt_s, 1e-7 * g.dt_s); /* float32 header */
        CHECK_NEAR(gr.y0_m, g.y0_m, 1e-5);
        CHECK_NEAR(gr.z0_m, g.z0_m, 1e-5);
        CHECK_NEAR(owt_wind_hub_speed_mps(r), V, 1e-6);
        CHECK_NEAR(owt_wind_hub_height_m(r), 170.0, 1e-5);
        for (int k = 0; k < 3; k++) {
            double lo = INFINITY, hi = -INFINITY, err = 0.0;
            size_t nv = g.nt * g.ny * g.nz;
            for (size_t i = 0; i < nv; i++) {
                lo = fmin(lo, g.vel_mps[i * g.stride + k]);
                hi = fmax(hi, g.vel_mps[i * g.stride + k]);
            }
            for (size_t i = 0; i < nv; i++)
                err = fmax(
                    err, fabs((double)gr.vel_mps[i * gr.stride + k] - g.vel_mps[i * g.stride + k]));
            double res = (hi - lo) / 65535.0;
            printf("bts component %d: max error %.3g m/s, resolution %.3g m/s\n", k, err, res);
            /* half a quantisation step, plus float32 slope/offset rounding */
            CHECK(err <= 0.5 * res * 1.001 + 1e-5);
            CHECK(err > 0.0); /* it really went through int16 */
        }
        /* a second write of the read field reproduces the file byte for byte */
        char path2[] = "/tmp/owt_test_wind_XXXXXX";
        fd = mkstemp(path2);
        close(fd);
        CHECK_OK(owt_wind_write_bts(r, path2, "owt-hil test field"));
        FILE *f1 = fopen(path, "rb"), *f2 = fopen(path2, "rb");
        int same = f1 && f2;
        for (int c1 = 0, c2 = 0; same && c1 != EOF;) {
            c1 = fgetc(f1);
            c2 = fgetc(f2);
            same = c1 == c2;
        }
        CHECK(same);
        if (f1)
            fclose(f1);
        if (f2)
            fclose(f2);
        unlink(path2);
    }
    owt_wind_free(&r);
    /* truncated file: a parse error naming the file, no field */
    CHECK(truncate(path, 200) == 0);
    CHECK(owt_wind_read_bts(path, 0.0, &r, &d) == OWT_E_PARSE);
    CHECK(r == NULL);
    CHECK(strstr(d.msg, "truncated") != NULL);
    unlink(path);
}

int main(void)
{
    test_steady_hub();
    test_config();
    test_iec_closed_forms();

    struct owt_wind_turb_params p;
    owt_wind_turb_defaults(&p, V, NT * 0.1, 42);
    CHECK_EQ_U64(p.nt, NT);
    p.ny = p.nz = 5;
    p.width_m = p.height_m = 100.0; /* 25 m spacing */
    struct owt_wind *w = NULL, *w2 = NULL;
    CHECK_OK(owt_wind_generate(&p, &w));
    CHECK_OK(owt_wind_generate(&p, &w2));
    if (!w || !w2)
        return CHECK_DONE();
    struct owt_wind_grid g, g2;
    CHECK_OK(owt_wind_grid(w, &g));
    CHECK_OK(owt_wind_grid(w2, &g2));
    /* same seed: bit-identical */
    CHECK(memcmp(g.vel_mps, g2.vel_mps, g.nt * g.ny * g.nz * g.stride * sizeof(float)) == 0);
    owt_wind_free(&w2);
    p.seed = 43;
    CHECK_OK(owt_wind_generate(&p, &w2));
    CHECK_OK(owt_wind_grid(w2, &g2));
    CHECK(memcmp(g.vel_mps, g2.vel_mps, g.nt * g.ny * g.nz * g.stride * sizeof(float)) != 0);
    owt_wind_free(&w2);
    test_hub_stats(&g);
    test_spectra_coherence(&g);
    test_sampling(w, &g);
    test_bts(w, &g);
    owt_wind_free(&w);
    return CHECK_DONE();
}
