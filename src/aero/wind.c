/* wind.c: wind field objects, configuration and the RT-safe sampler (owt/wind.h).
 * Generation is in wind_gen.c, TurbSim files in bts.c. */
#include "owt/wind.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
    if (nt == 0 || ny == 0 || nz == 0 || nt > ((size_t)1 << 40) / (ny * nz * 3))
        return OWT_E_RANGE;
    struct owt_wind *w = wind_new(OWT_WIND_GRID, 0.0, 0.0, 0.0);
    if (!w)
        return OWT_E_NOMEM;
    w->vel_mps = calloc(nt * ny * nz * 3, sizeof(float));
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
    g->vel_mps = w->vel_mps;
    return 0;
}

static double shear_factor(const struct owt_wind *w, double z_m)
{
    if (z_m <= 0.0)
        return 0.0;
    return w->shear_exp == 0.0 ? 1.0 : pow(z_m / w->hub_height_m, w->shear_exp);
}

/* Cell index and fraction of coordinate x on a grid of n points from x0 step dx, clamped. */
static void locate(size_t n, double x0, double dx, double x, size_t *i, double *f)
{
    if (n < 2 || !(dx > 0.0)) {
        *i = 0;
        *f = 0.0;
        return;
    }
    double s = (x - x0) / dx;
    if (!(s > 0.0)) { /* also NaN */
        *i = 0;
        *f = 0.0;
    } else if (s >= (double)(n - 1)) {
        *i = n - 2;
        *f = 1.0;
    } else {
        *i = (size_t)(long)s; /* 0 <= s < n - 1: the signed conversion is one instruction */
        *f = s - (double)*i;
    }
}

void owt_wind_sample(const struct owt_wind *w, double t_s, double x_m, double y_m, double z_m,
                     double uvw_mps[3])
{
    uvw_mps[1] = uvw_mps[2] = 0.0;
    if (w->kind == OWT_WIND_STEADY) {
        uvw_mps[0] = w->hub_speed_mps * shear_factor(w, z_m);
        return;
    }
    if (w->kind == OWT_WIND_HUB) {
        const double *t = w->h_t_s, *u = w->h_u_mps;
        double uh = owt_interp_linear(t, u, w->nh, t_s);
        uvw_mps[0] = uh * shear_factor(w, z_m);
        return;
    }
    /* full field, Taylor's frozen turbulence: a point x downwind sees the plane at t - x/U */
    double te = t_s - (w->hub_speed_mps > 0.0 ? x_m / w->hub_speed_mps : 0.0);
    double s = te / w->dt_s;
    size_t i0, i1;
    double ft;
    if (w->periodic) {
        double per = (double)w->nt;
        if (s < 0.0 || s >= per) /* inside one period the wrap is the identity: no floor() */
            s -= per * floor(s / per);
        if (!(s >= 0.0 && s < per))
            s = 0.0;
        i0 = (size_t)(long)s;
        if (i0 >= w->nt)
            i0 = w->nt - 1;
        ft = s - (double)i0;
        i1 = i0 + 1 == w->nt ? 0 : i0 + 1;
    } else {
        locate(w->nt, 0.0, w->dt_s, te, &i0, &ft);
        i1 = w->nt > 1 ? i0 + 1 : i0;
    }
    size_t iy, iz;
    double fy, fz;
    locate(w->ny, w->y0_m, w->dy_m, y_m, &iy, &fy);
    locate(w->nz, w->z0_m, w->dz_m, z_m, &iz, &fz);
    size_t iy1 = w->ny > 1 ? iy + 1 : iy, iz1 = w->nz > 1 ? iz + 1 : iz;
    const float *v = w->vel_mps;
    size_t ny = w->ny, nz = w->nz;
#define IDX(it, jz, jy) ((((it)*nz + (jz)) * ny + (jy)) * 3)
    for (int k = 0; k < 3; k++) {
        double c00 = (1 - fy) * v[IDX(i0, iz, iy) + k] + fy * v[IDX(i0, iz, iy1) + k];
        double c01 = (1 - fy) * v[IDX(i0, iz1, iy) + k] + fy * v[IDX(i0, iz1, iy1) + k];
        double c10 = (1 - fy) * v[IDX(i1, iz, iy) + k] + fy * v[IDX(i1, iz, iy1) + k];
        double c11 = (1 - fy) * v[IDX(i1, iz1, iy) + k] + fy * v[IDX(i1, iz1, iy1) + k];
        double a0 = (1 - fz) * c00 + fz * c01, a1 = (1 - fz) * c10 + fz * c11;
        uvw_mps[k] = (1 - ft) * a0 + ft * a1;
    }
#undef IDX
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
