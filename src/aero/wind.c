/* wind.c: wind field objects, configuration and the RT-safe sampler (owt/wind.h).
 * Generation is in wind_gen.c, TurbSim files in bts.c. */
#include "owt/wind.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define WIND_AVX 1 /* an AVX sampler beside the SSE2 one, chosen when the field is built */
#endif

#include "owt/cfg.h"
#include "owt/interp.h"
#include "wind_impl.h"

static const double iref_by_class[3] = {0.16, 0.14, 0.12}; /* IEC 61400-1 ed.3 categories A, B, C */

double owt_wind_sigma1_mps(enum owt_wind_class c, double hub_speed_mps)
{
    return iref_by_class[c] * (0.75 * hub_speed_mps + 5.6);
}

double owt_wind_kaimal_psd(int k, double f_Hz, double sigma1_mps, double hub_speed_mps,
                           double lambda1_m)
{
    static const double sig_ratio[3] = {1.0, 0.8, 0.5};
    static const double len_ratio[3] = {8.1, 2.7, 0.66};
    double s = sig_ratio[k] * sigma1_mps, lv = len_ratio[k] * lambda1_m / hub_speed_mps;
    return 4.0 * s * s * lv / pow(1.0 + 6.0 * f_Hz * lv, 5.0 / 3.0);
}

double owt_wind_iec_coherence(double f_Hz, double dist_m, double hub_speed_mps, double lambda1_m)
{
    double lc = 8.1 * lambda1_m;
    double a = f_Hz * dist_m / hub_speed_mps, b = 0.12 * dist_m / lc;
    return exp(-12.0 * sqrt(a * a + b * b));
}

void owt_wind_turb_defaults(struct owt_wind_turb_params *p, double hub_speed_mps, double duration_s,
                            uint64_t seed)
{
    memset(p, 0, sizeof *p);
    p->hub_speed_mps = hub_speed_mps;
    p->hub_height_m = 170.0;
    p->turb_class = OWT_WIND_CLASS_A;
    p->shear_exp = 0.14;
    p->ny = p->nz = 15;
    p->width_m = p->height_m = 300.0;
    p->dt_s = 0.1;
    size_t nt = (size_t)ceil(duration_s / p->dt_s);
    p->nt = nt + (nt & 1u);
    p->seed = seed;
    p->lambda1_m = 0.0;
}

static struct owt_wind *wind_new(enum owt_wind_kind kind, double hub_speed_mps, double hub_height_m,
                                 double shear_exp)
{
    struct owt_wind *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->kind = kind;
    w->hub_speed_mps = hub_speed_mps;
    w->hub_height_m = hub_height_m;
    w->shear_exp = shear_exp;
    return w;
}

int wind_grid_alloc(size_t nt, size_t ny, size_t nz, struct owt_wind **out)
{
    *out = NULL;
    if (nt == 0 || ny == 0 || nz == 0 || nt > ((size_t)1 << 40) / (ny * nz * WIND_POINT_FLOATS))
        return OWT_E_RANGE;
    struct owt_wind *w = wind_new(OWT_WIND_GRID, 0.0, 0.0, 0.0);
    if (!w)
        return OWT_E_NOMEM;
    w->vel_mps = calloc(nt * ny * nz * WIND_POINT_FLOATS, sizeof(float));
    if (!w->vel_mps) {
        free(w);
        return OWT_E_NOMEM;
    }
    w->nt = nt;
    w->ny = ny;
    w->nz = nz;
    *out = w;
    return 0;
}

int owt_wind_steady(double hub_speed_mps, double hub_height_m, double shear_exp,
                    struct owt_wind **out)
{
    *out = NULL;
    if (!isfinite(hub_speed_mps) || !(hub_height_m > 0.0) || !isfinite(shear_exp))
        return OWT_E_RANGE;
    *out = wind_new(OWT_WIND_STEADY, hub_speed_mps, hub_height_m, shear_exp);
    return *out ? 0 : OWT_E_NOMEM;
}

int owt_wind_hub_series(const double *t_s, const double *u_mps, size_t n, double hub_height_m,
                        double shear_exp, struct owt_wind **out)
{
    *out = NULL;
    if (n < 1 || !(hub_height_m > 0.0) || !isfinite(shear_exp))
        return OWT_E_RANGE;
    double mean = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(t_s[i]) || !isfinite(u_mps[i]) || (i > 0 && !(t_s[i] > t_s[i - 1])))
            return OWT_E_RANGE;
        mean += u_mps[i];
    }
    struct owt_wind *w = wind_new(OWT_WIND_HUB, mean / (double)n, hub_height_m, shear_exp);
    if (!w)
        return OWT_E_NOMEM;
    w->h_t_s = malloc(2 * n * sizeof(double));
    if (!w->h_t_s) {
        free(w);
        return OWT_E_NOMEM;
    }
    w->h_u_mps = w->h_t_s + n;
    memcpy(w->h_t_s, t_s, n * sizeof(double));
    memcpy(w->h_u_mps, u_mps, n * sizeof(double));
    w->nh = n;
    *out = w;
    return 0;
}

void owt_wind_free(struct owt_wind **pw)
{
    if (!pw || !*pw)
        return;
    free((*pw)->h_t_s);
    free((*pw)->vel_mps);
    free(*pw);
    *pw = NULL;
}

enum owt_wind_kind owt_wind_kind(const struct owt_wind *w)
{
    return w->kind;
}
double owt_wind_hub_speed_mps(const struct owt_wind *w)
{
    return w->hub_speed_mps;
}
double owt_wind_hub_height_m(const struct owt_wind *w)
{
    return w->hub_height_m;
}

int owt_wind_grid(const struct owt_wind *w, struct owt_wind_grid *g)
{
    memset(g, 0, sizeof *g);
    if (w->kind != OWT_WIND_GRID)
        return OWT_E_UNSUPPORTED;
    g->nt = w->nt;
    g->ny = w->ny;
    g->nz = w->nz;
    g->dt_s = w->dt_s;
    g->dy_m = w->dy_m;
    g->dz_m = w->dz_m;
    g->y0_m = w->y0_m;
    g->z0_m = w->z0_m;
    g->stride = WIND_POINT_FLOATS;
    g->vel_mps = w->vel_mps;
    return 0;
}

static double shear_factor(const struct owt_wind *w, double z_m)
{
    if (z_m <= 0.0)
        return 0.0;
    return w->shear_exp == 0.0 ? 1.0 : pow(z_m / w->hub_height_m, w->shear_exp);
}

/* One axis of the grid: points x0 + i dx, i < n. */
struct grid_axis {
    double x0, dx, n1; /* dx: +inf for a degenerate axis (one point, or no positive step) */
    size_t i_max;      /* the last cell, n - 2 */
    ptrdiff_t next;    /* floats from a point to the next along the axis (0 with one point) */
};

static struct grid_axis grid_axis(size_t n, double x0, double dx, size_t stride)
{
    /* a degenerate axis is its first point, weight 0: with dx = +inf every x (NaN and the
     * infinities too) gives s = (x - x0)/dx that is not > 0, as locate() does for one */
    const int flat = n < 2 || !(dx > 0.0);
    struct grid_axis g = {.x0 = x0, .dx = flat ? INFINITY : dx, .n1 = (double)(n - 1)};
    g.i_max = n >= 2 ? n - 2 : 0;
    g.next = n > 1 ? (ptrdiff_t)stride : 0;
    return g;
}

void wind_grid_finish(struct owt_wind *w)
{
    const size_t nt = w->nt, np = w->ny * w->nz;
    /* the next step's w, u, v after each point's u, v, w */
    for (size_t it = 0; it < nt; it++) {
        const size_t in = it + 1 < nt ? it + 1 : (w->periodic ? 0 : it);
        float *d = w->vel_mps + it * np * WIND_POINT_FLOATS;
        const float *s = w->vel_mps + in * np * WIND_POINT_FLOATS;
        for (size_t i = 0; i < np; i++, d += WIND_POINT_FLOATS, s += WIND_POINT_FLOATS) {
            d[3] = s[2];
            d[4] = s[0];
            d[5] = s[1];
        }
    }
    struct wind_sampler *m = &w->smp;
    const size_t row = w->ny * WIND_POINT_FLOATS;
    const struct grid_axis gy = grid_axis(w->ny, w->y0_m, w->dy_m, WIND_POINT_FLOATS);
    const struct grid_axis gz = grid_axis(w->nz, w->z0_m, w->dz_m, row);
    const struct grid_axis gt = grid_axis(nt, 0.0, w->dt_s, 0);
    m->yz0_m[0] = gy.x0;
    m->yz0_m[1] = gz.x0;
    m->dyz_m[0] = gy.dx;
    m->dyz_m[1] = gz.dx;
    m->n1yz[0] = gy.n1;
    m->n1yz[1] = gz.n1;
    m->imaxyz[0] = (double)gy.i_max;
    m->imaxyz[1] = (double)gz.i_max;
    m->oy = gy.next;
    m->oz = gz.next;
    m->t_dx_s = gt.dx;
    m->t_n1 = gt.n1;
    m->t_imax = gt.i_max;
    m->per = (double)nt;
    m->plane = (ptrdiff_t)(np * WIND_POINT_FLOATS);
    m->row = (ptrdiff_t)row;
    m->taylor = w->hub_speed_mps > 0.0;
    m->full = gy.next != 0 && gz.next != 0;
#ifdef WIND_AVX
    m->avx = __builtin_cpu_supports("avx");
#else
    m->avx = 0;
#endif
}

void wind_sampler_avx(struct owt_wind *w, int on)
{
#ifdef WIND_AVX
    w->smp.avx = on && __builtin_cpu_supports("avx");
#else
    (void)on;
    w->smp.avx = 0;
#endif
}

/* Cell index and fraction of coordinate x on the axis, clamped (NaN: the first cell). */
static inline void locate(double x0, double dx, double n1, size_t i_max, double x, size_t *i,
                          double *f)
{
    const double s = (x - x0) / dx;
    if (!(s > 0.0)) { /* also NaN */
        *i = 0;
        *f = 0.0;
    } else if (s >= n1) {
        *i = i_max;
        *f = 1.0;
    } else {
        *i = (size_t)(long)s; /* 0 <= s < n - 1: the signed conversion is one instruction */
        *f = s - (double)(long)*i;
    }
}

/* The time step i0 (the first of the two a sample interpolates between) and the fraction
 * ft of time te: periodic records wrap, others are clamped to their ends. */
static inline size_t time_locate(const struct owt_wind *w, int periodic, double te, double *ft)
{
    const struct wind_sampler *m = &w->smp;
    size_t i0;
    if (periodic) {
        const double per = m->per;
        double s = te / w->dt_s;
        if (!(s >= 0.0 && s < per)) { /* inside one period the wrap is the identity */
            s -= per * floor(s / per);
            if (!(s >= 0.0 && s < per)) /* NaN, or rounding onto per */
                s = 0.0;
        }
        i0 = (size_t)(long)s; /* s < nt: i0 <= nt - 1 */
        *ft = s - (double)(long)i0;
    } else {
        locate(0.0, m->t_dx_s, m->t_n1, m->t_imax, te, &i0, ft);
    }
    return i0;
}

#ifdef __SSE2__
/* the two floats at p as two doubles: cvtps2pd from memory, one instruction (GCC does not
 * fold the load into it by itself) */
struct float2 {
    float v[2];
};
static inline __m128d load_2(const float *p)
{
#if defined(__GNUC__) && defined(__x86_64__)
    __m128d r;
    __asm__("cvtps2pd %1, %0" : "=x"(r) : "m"(*(const struct float2 *)(const void *)p));
    return r;
#else
    return _mm_cvtps_pd(_mm_castsi128_ps(_mm_loadl_epi64((const __m128i *)(const void *)p)));
#endif
}
/* lane 0 or lane 1 of a in both: pshufd, one instruction that keeps a */
static inline __m128d lane0(__m128d a)
{
    return _mm_castsi128_pd(_mm_shuffle_epi32(_mm_castpd_si128(a), 0x44));
}
static inline __m128d lane1(__m128d a)
{
    return _mm_castsi128_pd(_mm_shuffle_epi32(_mm_castpd_si128(a), 0xee));
}
/* (1 - f) a + f b in each lane, for m = 1 - f and f */
static inline __m128d lerp2(__m128d m, __m128d f, __m128d a, __m128d b)
{
    return _mm_add_pd(_mm_mul_pd(m, a), _mm_mul_pd(f, b));
}
#endif

/* The full field at n points, periodic or not, with or without Taylor's frozen turbulence
 * (constants here, so each of the four loops is compiled without the tests). Every sample
 * does the same arithmetic in the same order (bilinear in y then z on each of the two
 * time planes, then linear in time, products and sums of doubles, the SSE2 lanes as the
 * scalar code), so any batch gives each point's values bit for bit. */
static inline void grid_loop(const struct owt_wind *w, const int periodic, const int taylor,
                             const int full, double t_s, size_t n, const double *x_m,
                             const double *y_m, const double *z_m, double *uvw_mps)
{
    const struct wind_sampler *m = &w->smp;
    const double u_hub = w->hub_speed_mps;
    const ptrdiff_t plane = m->plane, row = m->row;
    /* a grid of two points or more each way: the next point in y is a constant offset */
    const ptrdiff_t oy = full ? WIND_POINT_FLOATS : m->oy, oz = full ? row : m->oz;
    const float *v = w->vel_mps;
#ifdef __SSE2__
    /* y in the low lane, z in the high one */
    const __m128d yz0 = _mm_loadu_pd(m->yz0_m), dyz = _mm_loadu_pd(m->dyz_m);
    const __m128d n1yz = _mm_loadu_pd(m->n1yz), imaxyz = _mm_loadu_pd(m->imaxyz);
    const __m128d one = _mm_set1_pd(1.0);
#endif
    for (size_t p = 0; p < n; p++) {
        /* Taylor's frozen turbulence: a point x downwind sees the plane at t - x/U */
        const double te = taylor ? t_s - x_m[p] / u_hub : t_s;
        double ft;
        const size_t i0 = time_locate(w, periodic, te, &ft);
        double *out = uvw_mps + 3 * p;
#ifdef __SSE2__
        /* y and z located together, locate()'s cell and fraction bit for bit: s below 0
         * and NaN to 0 (maxpd gives its second operand for a NaN), s from n - 1 on to n - 1
         * with the cell n - 2 and the fraction exactly 1 */
        const __m128d s = _mm_div_pd(_mm_sub_pd(_mm_set_pd(z_m[p], y_m[p]), yz0), dyz);
        const __m128d sc = _mm_min_pd(_mm_max_pd(s, _mm_setzero_pd()), n1yz);
        const __m128d id = _mm_min_pd(_mm_cvtepi32_pd(_mm_cvttpd_epi32(sc)), imaxyz);
        const __m128d f = _mm_sub_pd(sc, id), e = _mm_sub_pd(one, f);
        const ptrdiff_t iy = (ptrdiff_t)_mm_cvttsd_si64(id);
        const ptrdiff_t iz = (ptrdiff_t)_mm_cvttsd_si64(_mm_unpackhi_pd(id, id));
        /* the cell's four points (y, z), (y + 1, z), (y, z + 1), (y + 1, z + 1) */
        const float *c0 = v + (ptrdiff_t)i0 * plane + iz * row + iy * WIND_POINT_FLOATS;
        const float *c1 = c0 + oy, *c2 = c0 + oz, *c3 = c2 + oy;
        const __m128d my = lane0(e), py = lane0(f), mz = lane1(e), pz = lane1(f);
        const __m128d ftv = _mm_set1_pd(ft), etv = _mm_sub_pd(one, ftv);
        /* u and v in one register: each of the cell's two rows on both time planes (the
         * second at +4) */
        const __m128d q00 = lerp2(my, py, load_2(c0), load_2(c1));
        const __m128d q01 = lerp2(my, py, load_2(c2), load_2(c3));
        const __m128d q10 = lerp2(my, py, load_2(c0 + 4), load_2(c1 + 4));
        const __m128d q11 = lerp2(my, py, load_2(c2 + 4), load_2(c3 + 4));
        _mm_storeu_pd(out, lerp2(etv, ftv, lerp2(mz, pz, q00, q01), lerp2(mz, pz, q10, q11)));
        /* w of the two time planes in one register (at +2, +3) */
        const __m128d w0 = lerp2(my, py, load_2(c0 + 2), load_2(c1 + 2));
        const __m128d w1 = lerp2(my, py, load_2(c2 + 2), load_2(c3 + 2));
        const __m128d wt = _mm_mul_pd(lerp2(mz, pz, w0, w1), _mm_move_sd(ftv, etv));
        out[2] = _mm_cvtsd_f64(_mm_add_sd(wt, _mm_unpackhi_pd(wt, wt)));
#else
        static const int next[3] = {4, 4, 1}; /* from u, v, w at i0 to the same at i0 + 1 */
        size_t iy, iz;
        double fy, fz;
        locate(w->y0_m, m->dyz_m[0], m->n1yz[0], (size_t)m->imaxyz[0], y_m[p], &iy, &fy);
        locate(w->z0_m, m->dyz_m[1], m->n1yz[1], (size_t)m->imaxyz[1], z_m[p], &iz, &fz);
        const float *c =
            v + (ptrdiff_t)i0 * plane + (ptrdiff_t)iz * row + (ptrdiff_t)iy * WIND_POINT_FLOATS;
        const double ey = 1 - fy, ez = 1 - fz, et = 1 - ft;
        for (int k = 0; k < 3; k++) {
            const float *d = c + next[k];
            const double c00 = ey * c[k] + fy * c[oy + k];
            const double c01 = ey * c[oz + k] + fy * c[oz + oy + k];
            const double c10 = ey * d[k] + fy * d[oy + k];
            const double c11 = ey * d[oz + k] + fy * d[oz + oy + k];
            const double a0 = ez * c00 + fz * c01, a1 = ez * c10 + fz * c11;
            out[k] = et * a0 + ft * a1;
        }
#endif
    }
}

#ifdef WIND_AVX
/* load_2() VEX-encoded (no switch between SSE and AVX code inside the loop) */
__attribute__((target("avx"))) static inline __m128d load_2v(const float *p)
{
    __m128d r;
    __asm__("vcvtps2pd %1, %0" : "=x"(r) : "m"(*(const struct float2 *)(const void *)p));
    return r;
}
/* The field's constants of the AVX loop */
struct avx_consts {
    const float *v;
    ptrdiff_t plane, row;
    __m128d yz0, dyz, n1yz, imaxyz, one;
};

/* One sample of the rotor's case (periodic, Taylor, two points or more each way) in AVX,
 * its time step i0 and fraction (both lanes of ftv) found: the same products and sums as
 * grid_loop() in the same order, four lanes u, v of the first time plane and w of both
 * (the u, v, w, w at a point's +0), two lanes u, v of the second (at +4); VEX-encoded, so
 * no register copies. */
__attribute__((target("avx"), always_inline)) static inline void
avx_point(const struct avx_consts *k, size_t i0, __m128d ftv, double y_m, double z_m, double *out)
{
    const __m128d s = _mm_div_pd(_mm_sub_pd(_mm_set_pd(z_m, y_m), k->yz0), k->dyz);
    const __m128d sc = _mm_min_pd(_mm_max_pd(s, _mm_setzero_pd()), k->n1yz);
    const __m128d id = _mm_min_pd(_mm_round_pd(sc, _MM_FROUND_TO_ZERO), k->imaxyz);
    const __m128d f = _mm_sub_pd(sc, id), e = _mm_sub_pd(k->one, f);
    const ptrdiff_t iy = (ptrdiff_t)_mm_cvttsd_si64(id);
    const ptrdiff_t iz = (ptrdiff_t)_mm_cvttsd_si64(_mm_unpackhi_pd(id, id));
    const float *c0 = k->v + (ptrdiff_t)i0 * k->plane + iz * k->row + iy * WIND_POINT_FLOATS;
    const float *c1 = c0 + WIND_POINT_FLOATS, *c2 = c0 + k->row, *c3 = c2 + WIND_POINT_FLOATS;
    /* (ey, ez, ey, ez) and (fy, fz, fy, fz), then each weight in all four lanes */
    const __m256d e4 = _mm256_insertf128_pd(_mm256_castpd128_pd256(e), e, 1);
    const __m256d f4 = _mm256_insertf128_pd(_mm256_castpd128_pd256(f), f, 1);
    const __m256d my = _mm256_permute_pd(e4, 0x0), mz = _mm256_permute_pd(e4, 0xf);
    const __m256d py = _mm256_permute_pd(f4, 0x0), pz = _mm256_permute_pd(f4, 0xf);
    /* u, v of the first plane and w of both: rows z and z + 1, then in z */
    const __m256d a0 = _mm256_add_pd(_mm256_mul_pd(my, _mm256_cvtps_pd(_mm_loadu_ps(c0))),
                                     _mm256_mul_pd(py, _mm256_cvtps_pd(_mm_loadu_ps(c1))));
    const __m256d a1 = _mm256_add_pd(_mm256_mul_pd(my, _mm256_cvtps_pd(_mm_loadu_ps(c2))),
                                     _mm256_mul_pd(py, _mm256_cvtps_pd(_mm_loadu_ps(c3))));
    const __m256d az = _mm256_add_pd(_mm256_mul_pd(mz, a0), _mm256_mul_pd(pz, a1));
    /* u, v of the second plane */
    const __m128d my2 = _mm256_castpd256_pd128(my), py2 = _mm256_castpd256_pd128(py);
    const __m128d mz2 = _mm256_castpd256_pd128(mz), pz2 = _mm256_castpd256_pd128(pz);
    const __m128d b0 = lerp2(my2, py2, load_2v(c0 + 4), load_2v(c1 + 4));
    const __m128d b1 = lerp2(my2, py2, load_2v(c2 + 4), load_2v(c3 + 4));
    const __m128d etv = _mm_sub_pd(k->one, ftv);
    _mm_storeu_pd(out, lerp2(etv, ftv, _mm256_castpd256_pd128(az), lerp2(mz2, pz2, b0, b1)));
    const __m128d wt = _mm_mul_pd(_mm256_extractf128_pd(az, 1), _mm_move_sd(ftv, etv));
    out[2] = _mm_cvtsd_f64(_mm_add_sd(wt, _mm_unpackhi_pd(wt, wt)));
}

/* time_locate()'s wrap into one period of both lanes of s (the identity inside it) */
static __m128d wrap2(__m128d s, double per)
{
    double a[2];
    _mm_storeu_pd(a, s);
    for (int k = 0; k < 2; k++)
        if (!(a[k] >= 0.0 && a[k] < per)) {
            a[k] -= per * floor(a[k] / per);
            if (!(a[k] >= 0.0 && a[k] < per))
                a[k] = 0.0;
        }
    return _mm_loadu_pd(a);
}

/* The rotor's case in AVX, two samples at a time: Taylor's shift, the time step and its
 * fraction of both in the two lanes of one register (time_locate()'s values bit for bit:
 * the integer part of s in [0, nt) by roundpd is exact), then avx_point() for each. */
__attribute__((target("avx"))) static void grid_loop_avx(const struct owt_wind *w, double t_s,
                                                         size_t n, const double *x_m,
                                                         const double *y_m, const double *z_m,
                                                         double *uvw_mps)
{
    const struct wind_sampler *m = &w->smp;
    const struct avx_consts k = {.v = w->vel_mps,
                                 .plane = m->plane,
                                 .row = m->row,
                                 .yz0 = _mm_loadu_pd(m->yz0_m),
                                 .dyz = _mm_loadu_pd(m->dyz_m),
                                 .n1yz = _mm_loadu_pd(m->n1yz),
                                 .imaxyz = _mm_loadu_pd(m->imaxyz),
                                 .one = _mm_set1_pd(1.0)};
    const double per = m->per;
    const __m128d tv = _mm_set1_pd(t_s), uv = _mm_set1_pd(w->hub_speed_mps);
    const __m128d dtv = _mm_set1_pd(w->dt_s), perv = _mm_set1_pd(per);
    size_t p = 0;
    for (; p + 2 <= n; p += 2) {
        __m128d s = _mm_div_pd(_mm_sub_pd(tv, _mm_div_pd(_mm_loadu_pd(x_m + p), uv)), dtv);
        const __m128d in = _mm_and_pd(_mm_cmpge_pd(s, _mm_setzero_pd()), _mm_cmplt_pd(s, perv));
        if (_mm_movemask_pd(in) != 3)
            s = wrap2(s, per);
        const __m128d ft = _mm_sub_pd(s, _mm_round_pd(s, _MM_FROUND_TO_ZERO));
        const size_t i0 = (size_t)_mm_cvttsd_si64(s);
        const size_t i1 = (size_t)_mm_cvttsd_si64(_mm_unpackhi_pd(s, s));
        avx_point(&k, i0, _mm_unpacklo_pd(ft, ft), y_m[p], z_m[p], uvw_mps + 3 * p);
        avx_point(&k, i1, _mm_unpackhi_pd(ft, ft), y_m[p + 1], z_m[p + 1], uvw_mps + 3 * p + 3);
    }
    if (p < n) {
        double ft;
        const size_t i0 = time_locate(w, 1, t_s - x_m[p] / w->hub_speed_mps, &ft);
        avx_point(&k, i0, _mm_set1_pd(ft), y_m[p], z_m[p], uvw_mps + 3 * p);
    }
}
#endif

static void grid_sample_n(const struct owt_wind *w, double t_s, size_t n, const double *x_m,
                          const double *y_m, const double *z_m, double *uvw_mps)
{
    const int periodic = w->periodic, taylor = w->smp.taylor;
#ifdef WIND_AVX
    if (periodic && taylor && w->smp.full && w->smp.avx)
        grid_loop_avx(w, t_s, n, x_m, y_m, z_m, uvw_mps);
    else
#endif
        if (periodic && taylor &&
            w->smp.full) /* the rotor's inflow: generated, or a TurbSim file */
        grid_loop(w, 1, 1, 1, t_s, n, x_m, y_m, z_m, uvw_mps);
    else if (periodic && taylor)
        grid_loop(w, 1, 1, 0, t_s, n, x_m, y_m, z_m, uvw_mps);
    else if (periodic)
        grid_loop(w, 1, 0, 0, t_s, n, x_m, y_m, z_m, uvw_mps);
    else if (taylor)
        grid_loop(w, 0, 1, 0, t_s, n, x_m, y_m, z_m, uvw_mps);
    else
        grid_loop(w, 0, 0, 0, t_s, n, x_m, y_m, z_m, uvw_mps);
}

void owt_wind_sample_n(const struct owt_wind *w, double t_s, size_t n, const double *x_m,
                       const double *y_m, const double *z_m, double *uvw_mps)
{
    if (w->kind == OWT_WIND_GRID) {
        grid_sample_n(w, t_s, n, x_m, y_m, z_m, uvw_mps);
        return;
    }
    /* steady, hub series: u at the hub (the same for every point), times the shear */
    const double uh = w->kind == OWT_WIND_STEADY
                          ? w->hub_speed_mps
                          : owt_interp_linear(w->h_t_s, w->h_u_mps, w->nh, t_s);
    for (size_t p = 0; p < n; p++) {
        uvw_mps[3 * p] = uh * shear_factor(w, z_m[p]);
        uvw_mps[3 * p + 1] = uvw_mps[3 * p + 2] = 0.0;
    }
}

void owt_wind_sample(const struct owt_wind *w, double t_s, double x_m, double y_m, double z_m,
                     double uvw_mps[3])
{
    owt_wind_sample_n(w, t_s, 1, &x_m, &y_m, &z_m, uvw_mps);
}

/* ---- configuration ------------------------------------------------------------------ */

static int hub_from_csv(const char *path, double zh, double alpha, struct owt_wind **out,
                        struct owt_diag *d)
{
    struct owt_csv *t = NULL;
    int rc = owt_csv_load(path, &t, d);
    if (rc)
        return rc;
    size_t n = owt_csv_rows(t);
    double *buf = malloc(2 * (n ? n : 1) * sizeof(double));
    if (!buf) {
        owt_csv_free(&t);
        return OWT_E_NOMEM;
    }
    if (!(rc = owt_csv_column(t, "t_s", buf, n, d)) &&
        !(rc = owt_csv_column(t, "u_mps", buf + n, n, d))) {
        rc = owt_wind_hub_series(buf, buf + n, n, zh, alpha, out);
        if (rc)
            rc = owt_diag_set(d, OWT_E_CONFIG, path, 0,
                              "hub series needs rows with increasing t_s and finite u_mps");
    }
    free(buf);
    owt_csv_free(&t);
    return rc;
}

/* The `wind` keys as read; which are read depends on kind. */
struct wind_cfg {
    int kind, cls;
    double u, zh, alpha, dur, width, height, dt, lambda1;
    int64_t seed, npts;
    char path[1024];
};
static const char *const wind_kinds[] = {"steady", "hub", "turbulent", "bts", NULL};
static const char *const wind_classes[] = {"A", "B", "C", NULL};
#define T_ struct wind_cfg
static const struct owt_cfg_field wind_fields[] = {
    OWT_CFG_ENUM_REQ(T_, "kind", kind, wind_kinds),
    OWT_CFG_NUM(T_, "hub_height_m", zh, 1, 1000, 170.0),
    OWT_CFG_NUM(T_, "shear_exp", alpha, 0, 1, 0.14),
};
static const struct owt_cfg_field steady_fields[] = {
    OWT_CFG_NUM_REQ(T_, "hub_speed_mps", u, 0, 100),
};
static const struct owt_cfg_field hub_fields[] = {
    OWT_CFG_PATH(T_, "hub_file", path, OWT_CFG_REQUIRED),
};
static const struct owt_cfg_field bts_fields[] = {
    OWT_CFG_PATH(T_, "bts_file", path, OWT_CFG_REQUIRED),
};
static const struct owt_cfg_field turb_fields[] = {
    OWT_CFG_NUM_REQ(T_, "hub_speed_mps", u, 0.5, 100),
    OWT_CFG_NUM(T_, "duration_s", dur, 1, 1e5, 600),
    OWT_CFG_NUM(T_, "turb_seed", seed, 0, INT64_MAX, 1),
    OWT_CFG_ENUM(T_, "turb_class", cls, wind_classes, 0),
    OWT_CFG_NUM(T_, "grid_points_count", npts, 2, 64, 15),
    OWT_CFG_NUM(T_, "grid_width_m", width, 1, 2000, 300),
    OWT_CFG_NUM(T_, "grid_height_m", height, 1, 2000, 300),
    OWT_CFG_NUM(T_, "dt_s", dt, 1e-3, 10, 0.1),
    OWT_CFG_NUM(T_, "lambda1_m", lambda1, 0, 1000, 0),
};
#undef T_

int owt_wind_create(const struct owt_cfg_node *cfg, struct owt_wind **out, struct owt_diag *d)
{
    static const struct owt_cfg_field *const tables[] = {wind_fields, steady_fields, hub_fields,
                                                         bts_fields, turb_fields};
    static const size_t lens[] = {
        sizeof wind_fields / sizeof wind_fields[0], sizeof steady_fields / sizeof steady_fields[0],
        sizeof hub_fields / sizeof hub_fields[0], sizeof bts_fields / sizeof bts_fields[0],
        sizeof turb_fields / sizeof turb_fields[0]};
    *out = NULL;
    struct wind_cfg c;
    memset(&c, 0, sizeof c);
    /* Keys of the kinds not chosen stay in the file (one file serves every kind): check
     * them against all the tables, then mark the whole mapping used. */
    if (owt_cfg_kind(cfg) != OWT_CFG_MAP)
        return owt_cfg_error(cfg, d, "wind must be a mapping");
    int rc = owt_cfg_check_keys(cfg, tables, lens, sizeof lens / sizeof lens[0], "wind", d);
    if (rc)
        return rc;
    owt_cfg_mark_used(cfg);
    if ((rc = owt_cfg_read_fields(cfg, OWT_CFG_TABLE(wind_fields), &c, d)))
        return rc;
    if (c.kind == 0) {
        if ((rc = owt_cfg_read_fields(cfg, OWT_CFG_TABLE(steady_fields), &c, d)))
            return rc;
        return owt_wind_steady(c.u, c.zh, c.alpha, out);
    }
    if (c.kind == 1) {
        if ((rc = owt_cfg_read_fields(cfg, OWT_CFG_TABLE(hub_fields), &c, d)))
            return rc;
        return hub_from_csv(c.path, c.zh, c.alpha, out, d);
    }
    if (c.kind == 3) {
        if ((rc = owt_cfg_read_fields(cfg, OWT_CFG_TABLE(bts_fields), &c, d)))
            return rc;
        return owt_wind_read_bts(c.path, 0.0, out, d);
    }
    struct owt_wind_turb_params p;
    if ((rc = owt_cfg_read_fields(cfg, OWT_CFG_TABLE(turb_fields), &c, d)))
        return rc;
    owt_wind_turb_defaults(&p, c.u, c.dur, (uint64_t)c.seed);
    const double zh = c.zh, alpha = c.alpha, width = c.width, height = c.height, dt = c.dt;
    const double dur = c.dur, lambda1 = c.lambda1;
    const int cls = c.cls;
    const int64_t npts = c.npts;
    p.hub_height_m = zh;
    p.shear_exp = alpha;
    p.turb_class = (enum owt_wind_class)cls;
    p.ny = p.nz = (size_t)npts;
    p.width_m = width;
    p.height_m = height;
    p.dt_s = dt;
    size_t nt = (size_t)ceil(dur / dt);
    p.nt = nt + (nt & 1u);
    p.lambda1_m = lambda1;
    if (zh - 0.5 * height <= 0.0)
        return owt_cfg_error(cfg, d, "grid_height_m reaches below the sea surface");
    rc = owt_wind_generate(&p, out);
    if (rc)
        return owt_cfg_error(cfg, d, "turbulence generation failed: %s", owt_strerror(rc));
    return 0;
}
