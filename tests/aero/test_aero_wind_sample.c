/* test_aero_wind_sample: owt_wind_sample_n(), the batch sampler of the rotor's inflow,
 * against the per-point sampler as it was before the batch (reference_sample below: Taylor's
 * frozen turbulence, the periodic wrap or the clamped record, bilinear in y and z on the
 * two time planes, then linear in time), bit for bit, and against owt_wind_sample() point
 * by point: a generated periodic field, the same read back from a .bts as not periodic,
 * a .bts with one point in y and one time step (degenerate axes), steady and hub-series
 * winds; random points inside and outside the grid and the record, and NaN and infinite
 * coordinates. The grid's layout: each point's next time step beside it (check_pairs). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "owt/wind.h"
#include "../../src/aero/wind_impl.h" /* wind_sampler_avx: both loops on an AVX CPU */

#define NP 4000

/* The sampler of owt-hil before owt_wind_sample_n (wind.c at 4fd6ea1), restated on the
 * public grid view: the specification the batch must reproduce bit for bit. */
static void ref_locate(size_t n, double x0, double dx, double x, size_t *i, double *f)
{
    if (n < 2 || !(dx > 0.0)) {
        *i = 0;
        *f = 0.0;
        return;
    }
    double s = (x - x0) / dx;
    if (!(s > 0.0)) {
        *i = 0;
        *f = 0.0;
    } else if (s >= (double)(n - 1)) {
        *i = n - 2;
        *f = 1.0;
    } else {
        *i = (size_t)(long)s;
        *f = s - (double)*i;
    }
}

static void reference_sample(const struct owt_wind_grid *g, double u_hub, int periodic, double t_s,
                             double x_m, double y_m, double z_m, double uvw[3])
{
    double te = t_s - (u_hub > 0.0 ? x_m / u_hub : 0.0);
    double s = te / g->dt_s;
    size_t i0, i1;
    double ft;
    if (periodic) {
        double per = (double)g->nt;
        if (s < 0.0 || s >= per)
            s -= per * floor(s / per);
        if (!(s >= 0.0 && s < per))
            s = 0.0;
        i0 = (size_t)(long)s;
        if (i0 >= g->nt)
            i0 = g->nt - 1;
        ft = s - (double)i0;
        i1 = i0 + 1 == g->nt ? 0 : i0 + 1;
    } else {
        ref_locate(g->nt, 0.0, g->dt_s, te, &i0, &ft);
        i1 = g->nt > 1 ? i0 + 1 : i0;
    }
    size_t iy, iz;
    double fy, fz;
    ref_locate(g->ny, g->y0_m, g->dy_m, y_m, &iy, &fy);
    ref_locate(g->nz, g->z0_m, g->dz_m, z_m, &iz, &fz);
    size_t iy1 = g->ny > 1 ? iy + 1 : iy, iz1 = g->nz > 1 ? iz + 1 : iz;
    const float *v = g->vel_mps;
    size_t ny = g->ny, nz = g->nz;
#define IDX(it, jz, jy) ((((it)*nz + (jz)) * ny + (jy)) * g->stride)
    for (int k = 0; k < 3; k++) {
        double c00 = (1 - fy) * v[IDX(i0, iz, iy) + k] + fy * v[IDX(i0, iz, iy1) + k];
        double c01 = (1 - fy) * v[IDX(i0, iz1, iy) + k] + fy * v[IDX(i0, iz1, iy1) + k];
        double c10 = (1 - fy) * v[IDX(i1, iz, iy) + k] + fy * v[IDX(i1, iz, iy1) + k];
        double c11 = (1 - fy) * v[IDX(i1, iz1, iy) + k] + fy * v[IDX(i1, iz1, iy1) + k];
        double a0 = (1 - fz) * c00 + fz * c01, a1 = (1 - fz) * c10 + fz * c11;
        uvw[k] = (1 - ft) * a0 + ft * a1;
    }
#undef IDX
}

static uint64_t rng = 0x9e3779b97f4a7c15u;
static double uniform(double lo, double hi) /* splitmix64: reproducible points */
{
    uint64_t z = (rng += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    z ^= z >> 31;
    return lo + (hi - lo) * (double)(z >> 11) * 0x1p-53;
}

static double px[NP], py[NP], pz[NP], out_n[3 * NP], out_1[3 * NP], out_r[3 * NP];

/* A batch at time t: random points over the grid's extent and half of it again on each
 * side, x up to 4 record lengths of convection either way; every 97th coordinate a special
 * value. Returns the count of points whose batch, single and reference values differ. */
static int batch(const struct owt_wind *w, int periodic, double t_s, double lo_y, double hi_y,
                 double lo_z, double hi_z, double span_x)
{
    static const double special[] = {NAN, INFINITY, -INFINITY, 0.0, -0.0, 1e300, -1e300};
    const size_t ns = sizeof special / sizeof special[0];
    const double wy = hi_y - lo_y, wz = hi_z - lo_z;
    for (size_t p = 0; p < NP; p++) {
        px[p] = uniform(-span_x, span_x);
        py[p] = uniform(lo_y - 0.5 * wy - 1.0, hi_y + 0.5 * wy + 1.0);
        pz[p] = uniform(lo_z - 0.5 * wz - 1.0, hi_z + 0.5 * wz + 1.0);
        if (p % 97 == 3)
            px[p] = special[(p / 97) % ns];
        if (p % 97 == 5)
            py[p] = special[(p / 97) % ns];
        if (p % 97 == 7)
            pz[p] = special[(p / 97) % ns];
    }
    owt_wind_sample_n(w, t_s, NP, px, py, pz, out_n);
    struct owt_wind_grid g;
    const int grid = owt_wind_grid(w, &g) == 0;
    int bad = 0;
    for (size_t p = 0; p < NP; p++) {
        owt_wind_sample(w, t_s, px[p], py[p], pz[p], out_1 + 3 * p);
        if (grid)
            reference_sample(&g, owt_wind_hub_speed_mps(w), periodic, t_s, px[p], py[p], pz[p],
                             out_r + 3 * p);
        else
            memcpy(out_r + 3 * p, out_1 + 3 * p, 3 * sizeof(double));
        bad += !check_same_bits(out_n + 3 * p, out_1 + 3 * p, 3) ||
               !check_same_bits(out_n + 3 * p, out_r + 3 * p, 3);
    }
    /* a batch of one and of a few is the same as the large one */
    double one[3 * 5];
    owt_wind_sample_n(w, t_s, 5, px + 11, py + 11, pz + 11, one);
    bad += !check_same_bits(one, out_n + 33, 15);
    return bad;
}

static int same_float(float a, float b)
{
    uint32_t ua, ub;
    memcpy(&ua, &a, sizeof ua);
    memcpy(&ub, &b, sizeof ub);
    return ua == ub;
}

/* The grid view's layout: six floats a point, u, v, w of the step, then w, u, v of the next
 * step (step 0 after the last of a periodic record, the last again otherwise), the same
 * floats bit for bit. Returns the count of points whose copy differs. */
static int check_pairs(const struct owt_wind_grid *g, int periodic)
{
    int bad = g->stride != 6;
    const size_t np = g->ny * g->nz;
    for (size_t it = 0; it < g->nt && !bad; it++) {
        const size_t in = it + 1 < g->nt ? it + 1 : (periodic ? 0 : it);
        for (size_t i = 0; i < np; i++) {
            const float *a = g->vel_mps + (it * np + i) * g->stride;
            const float *b = g->vel_mps + (in * np + i) * g->stride;
            bad += !same_float(a[3], b[2]) || !same_float(a[4], b[0]) || !same_float(a[5], b[1]);
        }
    }
    return bad;
}

/* the field through the grid view: t over four record lengths either way, and the times
 * at the record's ends */
static void check_field(const char *what, const struct owt_wind *w, int periodic)
{
    struct owt_wind_grid g;
    CHECK_OK(owt_wind_grid(w, &g));
    const double rec = (double)g.nt * g.dt_s, span_x = 4.0 * rec * owt_wind_hub_speed_mps(w);
    const double y1 = g.y0_m + (double)(g.ny - 1) * g.dy_m,
                 z1 = g.z0_m + (double)(g.nz - 1) * g.dz_m;
    int bad = 0, calls = 0;
    const double ts[] = {0.0, rec, -rec, 0.5 * g.dt_s, rec - 1e-12, NAN, INFINITY};
    for (size_t k = 0; k < sizeof ts / sizeof ts[0]; k++, calls++)
        bad += batch(w, periodic, ts[k], g.y0_m, y1, g.z0_m, z1, span_x);
    for (int k = 0; k < 20; k++, calls++)
        bad += batch(w, periodic, uniform(-4.0 * rec, 4.0 * rec), g.y0_m, y1, g.z0_m, z1, span_x);
    printf("%-40s nt %zu ny %zu nz %zu: %d points of %d batches of %d differ\n", what, g.nt, g.ny,
           g.nz, bad, calls, NP);
    CHECK(bad == 0);
    const int bad_pairs = check_pairs(&g, periodic);
    printf("%-40s %d points' next-step copies differ\n", what, bad_pairs);
    CHECK(bad_pairs == 0);
}

/* A .bts of one point in y, three in z, one time step (ID 7: not periodic). */
static int write_small_bts(const char *path)
{
    unsigned char h[70 + 3 * 6];
    memset(h, 0, sizeof h);
    const uint32_t ints[4] = {3, 1, 0, 1}; /* nz, ny, ntwr, nt */
    const float fl[6] = {10.0f, 0.0f, 0.1f, 9.0f, 100.0f, 90.0f},
                sc[6] = {1000, 0, 1000, 0, 1000, 0};
    h[0] = 7;
    for (int i = 0; i < 4; i++)
        for (int b = 0; b < 4; b++)
            h[2 + 4 * i + b] = (unsigned char)(ints[i] >> (8 * b));
    for (int i = 0; i < 12; i++) {
        uint32_t u;
        memcpy(&u, i < 6 ? &fl[i] : &sc[i - 6], 4);
        for (int b = 0; b < 4; b++)
            h[18 + 4 * i + b] = (unsigned char)(u >> (8 * b));
    }
    for (int i = 0; i < 9; i++) { /* u 9.0, 9.1, 9.2 m/s, v and w small */
        int16_t q = (int16_t)(i % 3 == 0 ? 9000 + 100 * (i / 3) : 10 * i - 40);
        h[70 + 2 * i] = (unsigned char)((uint16_t)q & 0xff);
        h[71 + 2 * i] = (unsigned char)((uint16_t)q >> 8);
    }
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    int ok = fwrite(h, 1, sizeof h, f) == sizeof h;
    return fclose(f) == 0 && ok ? 0 : -1;
}

int main(void)
{
    struct owt_wind_turb_params p;
    owt_wind_turb_defaults(&p, 11.0, 1.6, 5);
    p.ny = 4;
    p.nz = 5;
    p.width_m = 90.0;
    p.height_m = 120.0;
    struct owt_wind *w = NULL, *r = NULL, *s = NULL;
    CHECK_OK(owt_wind_generate(&p, &w));
    if (!w)
        return CHECK_DONE();
    check_field("generated, periodic", w, 1);
    /* the rotor's case has an AVX loop beside the SSE2 one: the other of the two as well */
    const int avx = w->smp.avx;
    printf("the CPU %s AVX: the %s loop above\n", avx ? "has" : "has no", avx ? "AVX" : "SSE2");
    wind_sampler_avx(w, !avx);
    if (w->smp.avx != avx)
        check_field(avx ? "generated, periodic, SSE2 loop" : "generated, periodic, AVX loop", w, 1);
    wind_sampler_avx(w, avx);

    /* the same through a .bts with ID 7 (not periodic: clamped at the record's ends) */
    char path[] = "/tmp/owt_test_wind_sample_XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    if (fd >= 0)
        close(fd);
    CHECK_OK(owt_wind_write_bts(w, path, "test"));
    FILE *f = fopen(path, "r+b");
    CHECK(f != NULL);
    if (f) {
        CHECK(fputc(7, f) == 7);
        fclose(f);
    }
    struct owt_diag d = {0};
    CHECK_OK(owt_wind_read_bts(path, 0.0, &r, &d));
    if (r)
        check_field("read from .bts, not periodic", r, 0);

    CHECK(write_small_bts(path) == 0);
    CHECK_OK(owt_wind_read_bts(path, 0.0, &s, &d));
    if (s)
        check_field("one point in y, one time step", s, 0);
    unlink(path);
    owt_wind_free(&w);
    owt_wind_free(&r);
    owt_wind_free(&s);

    /* steady and hub series: the batch is owt_wind_sample() point by point */
    const double ht[] = {0.0, 1.0, 2.0}, hu[] = {8.0, 9.5, 7.0};
    CHECK_OK(owt_wind_steady(12.0, 150.0, 0.14, &w));
    CHECK_OK(owt_wind_hub_series(ht, hu, 3, 150.0, 0.2, &r));
    if (w && r) {
        CHECK(batch(w, 0, 0.3, -100, 100, 40, 260, 50) == 0);
        CHECK(batch(r, 0, 1.3, -100, 100, 40, 260, 50) == 0);
        CHECK(batch(r, 0, -4.0, -100, 100, 40, 260, 50) == 0);
    }
    owt_wind_free(&w);
    owt_wind_free(&r);
    return CHECK_DONE();
}
