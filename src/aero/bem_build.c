/* bem_build.c: construction of the BEM rotor (owt_aero_create): blade table, polars blended
 * per element, schedule, torsion stiffness, wind field. Not RT-safe (allocates, reads files). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aero_impl.h"
#include "owt/aero.h"
#include "owt/cfg.h"
#include "owt/wind.h"

#define NB AERO_NB

void owt_aero_free(struct owt_aero **pa)
{
    if (!pa || !*pa)
        return;
    struct owt_aero *a = *pa;
    free(a->r_m);
    free(a->pol);
    free(a->pol_pool);
    free(a->bucket_pool);
    free(a->s_wind_mps);
    owt_wind_free(&a->wind);
    free(a);
    *pa = NULL;
}

/* ---- construction ------------------------------------------------------------------- */

#define MAX_STATIONS 256

struct raw_polar {
    size_t n;
    double *alpha_rad, *cl, *cd, *cm;
};

static int load_polar(const char *dir, const char *name, struct raw_polar *p, struct owt_diag *d)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/%s.csv", dir, name);
    struct owt_csv *t = NULL;
    int rc = owt_csv_load(path, &t, d);
    if (rc)
        return rc;
    size_t n = owt_csv_rows(t);
    p->n = n;
    p->alpha_rad = malloc(4 * n * sizeof(double));
    if (!p->alpha_rad) {
        owt_csv_free(&t);
        return OWT_E_NOMEM;
    }
    p->cl = p->alpha_rad + n;
    p->cd = p->cl + n;
    p->cm = p->cd + n;
    if ((rc = owt_csv_column(t, "alpha_deg", p->alpha_rad, n, d)) ||
        (rc = owt_csv_column(t, "cl", p->cl, n, d)) ||
        (rc = owt_csv_column(t, "cd", p->cd, n, d)) || (rc = owt_csv_column(t, "cm", p->cm, n, d)))
        goto out;
    for (size_t i = 0; i < n; i++) {
        p->alpha_rad[i] *= M_PI / 180.0;
        if (i > 0 && !(p->alpha_rad[i] > p->alpha_rad[i - 1])) {
            rc = owt_diag_set(d, OWT_E_CONFIG, path, (int)i + 2, "alpha_deg not increasing");
            goto out;
        }
    }
    if (n < 2)
        rc = owt_diag_set(d, OWT_E_CONFIG, path, 0, "polar needs at least 2 rows");
out:
    owt_csv_free(&t);
    return rc;
}

static double raw_eval(const struct raw_polar *p, double a, double *cd, double *cm)
{
    struct aero_polar q = {
        .n = p->n, .alpha_rad = p->alpha_rad, .cl = p->cl, .cd = p->cd, .cm = p->cm};
    return aero_polar_eval(&q, a, cd, cm);
}

/* Blend two station polars with weight f (0 = p0) on the union of their angle grids, so
 * the blend is exact for the piecewise-linear tables. */
static size_t blend_count(const struct raw_polar *p0, const struct raw_polar *p1)
{
    size_t i = 0, j = 0, n = 0;
    while (i < p0->n || j < p1->n) {
        double a0 = i < p0->n ? p0->alpha_rad[i] : INFINITY;
        double a1 = j < p1->n ? p1->alpha_rad[j] : INFINITY;
        if (a0 <= a1) {
            if (a0 == a1)
                j++;
            i++;
        } else {
            j++;
        }
        n++;
    }
    return n;
}

static void blend_fill(const struct raw_polar *p0, const struct raw_polar *p1, double f, double *al,
                       double *cl, double *cd, double *cm)
{
    size_t i = 0, j = 0, n = 0;
    while (i < p0->n || j < p1->n) {
        double a0 = i < p0->n ? p0->alpha_rad[i] : INFINITY;
        double a1 = j < p1->n ? p1->alpha_rad[j] : INFINITY;
        double a;
        if (a0 <= a1) {
            a = a0;
            if (a0 == a1)
                j++;
            i++;
        } else {
            a = a1;
            j++;
        }
        double cd0, cd1, cm0, cm1;
        double cl0 = raw_eval(p0, a, &cd0, &cm0), cl1 = raw_eval(p1, a, &cd1, &cm1);
        al[n] = a;
        cl[n] = (1.0 - f) * cl0 + f * cl1;
        cd[n] = (1.0 - f) * cd0 + f * cd1;
        cm[n] = (1.0 - f) * cm0 + f * cm1;
        n++;
    }
}

static int load_schedule(struct owt_aero *a, const char *path, const char *ext_path,
                         struct owt_diag *d)
{
    struct owt_csv *t = NULL, *e = NULL;
    int rc = owt_csv_load(path, &t, d);
    if (rc)
        return rc;
    size_t n = owt_csv_rows(t), ne = 0;
    if (ext_path[0]) {
        if ((rc = owt_csv_load(ext_path, &e, d)))
            goto out;
        ne = owt_csv_rows(e);
    }
    a->s_wind_mps = malloc(3 * (n + ne) * sizeof(double));
    if (!a->s_wind_mps) {
        rc = OWT_E_NOMEM;
        goto out;
    }
    a->s_pitch_rad = a->s_wind_mps + n + ne;
    a->s_omega_radps = a->s_pitch_rad + n + ne;
    if ((rc = owt_csv_column(t, "wind_speed_mps", a->s_wind_mps, n, d)) ||
        (rc = owt_csv_column(t, "pitch_deg", a->s_pitch_rad, n, d)) ||
        (rc = owt_csv_column(t, "rotor_speed_rpm", a->s_omega_radps, n, d)))
        goto out;
    a->ns = n;
    if (e) {
        int cw = owt_csv_col(e, "wind_speed_mps"), cpi = owt_csv_col(e, "pitch_deg"),
            cr = owt_csv_col(e, "rotor_speed_rpm");
        if (cw < 0 || cpi < 0 || cr < 0) {
            rc = owt_diag_set(d, OWT_E_CONFIG, ext_path, 1,
                              "needs wind_speed_mps, pitch_deg, rotor_speed_rpm");
            goto out;
        }
        for (size_t i = 0; i < ne; i++) {
            double v = owt_csv_num(e, i, (size_t)cw);
            if (n == 0 || v > a->s_wind_mps[a->ns - 1]) {
                a->s_wind_mps[a->ns] = v;
                a->s_pitch_rad[a->ns] = owt_csv_num(e, i, (size_t)cpi);
                a->s_omega_radps[a->ns] = owt_csv_num(e, i, (size_t)cr);
                a->ns++;
            }
        }
    }
    for (size_t i = 0; i < a->ns; i++) {
        if (!isfinite(a->s_pitch_rad[i]) || !isfinite(a->s_omega_radps[i]) ||
            (i > 0 && !(a->s_wind_mps[i] > a->s_wind_mps[i - 1]))) {
            rc = owt_diag_set(d, OWT_E_CONFIG, path, (int)i + 2,
                              "schedule must be finite with increasing wind speed");
            goto out;
        }
        a->s_pitch_rad[i] *= M_PI / 180.0;
        a->s_omega_radps[i] *= M_PI / 30.0;
    }
    if (a->ns < 1)
        rc = owt_diag_set(d, OWT_E_CONFIG, path, 0, "empty schedule");
out:
    owt_csv_free(&t);
    owt_csv_free(&e);
    return rc;
}

/* Torsional stiffness GJ (BeamDyn K66) against arc length, mapped onto the elements by
 * span fraction (the arc runs along the prebent axis, 138.2 m for 137.8 m of span). */
static int load_torsion(struct owt_aero *a, const char *path, double span_m, struct owt_diag *d)
{
    struct owt_csv *t = NULL;
    int rc = owt_csv_load(path, &t, d);
    if (rc)
        return rc;
    size_t n = owt_csv_rows(t);
    double s[MAX_STATIONS], gj[MAX_STATIONS];
    if (n < 2 || n > MAX_STATIONS) {
        rc = owt_diag_set(d, OWT_E_CONFIG, path, 0, "need 2..%d rows", MAX_STATIONS);
        goto out;
    }
    double k11[MAX_STATIONS], k16[MAX_STATIONS], k22[MAX_STATIONS], k26[MAX_STATIONS],
        ys[MAX_STATIONS];
    if ((rc = owt_csv_column(t, "arc_length_m", s, n, d)) ||
        (rc = owt_csv_column(t, "K66", gj, n, d)) || (rc = owt_csv_column(t, "K11", k11, n, d)) ||
        (rc = owt_csv_column(t, "K16", k16, n, d)) || (rc = owt_csv_column(t, "K22", k22, n, d)) ||
        (rc = owt_csv_column(t, "K26", k26, n, d)))
        goto out;
    for (size_t i = 0; i < n; i++) {
        if (!(gj[i] > 0.0) || !(k11[i] > 0.0) || !(k22[i] > 0.0) || (i > 0 && !(s[i] > s[i - 1]))) {
            rc = owt_diag_set(d, OWT_E_CONFIG, path, (int)i + 2,
                              "K11, K22, K66 must be positive, arc_length_m increasing");
            goto out;
        }
        ys[i] = -k16[i] / k11[i];
        /* torsional rigidity about the shear centre: K66 is about the reference axis, and
         * moving the reference to the shear centre (x_s, y_s) = (K26/K22, -K16/K11) removes
         * K16^2/K11 + K26^2/K22 (2-7 % outboard here) */
        gj[i] -= k16[i] * k16[i] / k11[i] + k26[i] * k26[i] / k22[i];
        if (!(gj[i] > 0.0)) {
            rc = owt_diag_set(d, OWT_E_CONFIG, path, (int)i + 2,
                              "K66 - K16^2/K11 - K26^2/K22 must be positive");
            goto out;
        }
    }
    for (size_t e = 0; e < a->n; e++) {
        double arc = (a->r_m[e] - a->r_hub_m) / span_m * s[n - 1];
        a->gj_Nm2[e] = aero_interp(s, gj, n, arc);
        /* torsion axis = shear centre, at y_s = -K16/K11 from the reference (pitch) axis,
         * BeamDyn y toward the trailing edge (docs/model-aero.md). The arm is from the point
         * where lift and drag act to that axis: the quarter chord, or the reference axis
         * itself (AeroDyn's convention: its aerodynamic-centre line BlCrvAC/BlSwpAC, which
         * the IEA-22 deck puts on the pitch axis) */
        double ys_frac = aero_interp(s, ys, n, arc) / a->chord_m[e];
        a->arm_frac[e] = a->ac_on_axis ? ys_frac : a->arm_frac[e] - 0.25 + ys_frac;
    }
out:
    owt_csv_free(&t);
    return rc;
}

/* Look-up index of every element polar (struct aero_polar): a uniform grid with the spacing
 * of the table's finest interval, at most BUCKET_MAX entries (a coarser grid only means a
 * few more steps per look-up; the result is the same). */
#define BUCKET_MAX 8192
static int build_buckets(struct owt_aero *a)
{
    size_t total = 0;
    double h[AERO_MAX_ELEM];
    for (size_t e = 0; e < a->n; e++) {
        const struct aero_polar *p = &a->pol[e];
        if (p->n < 2 || !p->alpha_rad) /* never: each element has a blend of >= 2-row polars */
            return OWT_E_CONFIG;
        double span = p->alpha_rad[p->n - 1] - p->alpha_rad[0], dmin = span;
        for (size_t i = 0; i + 1 < p->n; i++)
            if (p->alpha_rad[i + 1] - p->alpha_rad[i] < dmin)
                dmin = p->alpha_rad[i + 1] - p->alpha_rad[i];
        if (dmin < span / (BUCKET_MAX - 1))
            dmin = span / (BUCKET_MAX - 1);
        h[e] = dmin;
        if (p->n <= UINT16_MAX)
            total += (size_t)(span / dmin) + 2;
    }
    a->bucket_pool = malloc((total ? total : 1) * sizeof *a->bucket_pool);
    if (!a->bucket_pool)
        return OWT_E_NOMEM;
    size_t off = 0;
    for (size_t e = 0; e < a->n; e++) {
        struct aero_polar *p = &a->pol[e];
        if (p->n > UINT16_MAX)
            continue; /* binary search */
        double span = p->alpha_rad[p->n - 1] - p->alpha_rad[0];
        size_t nb = (size_t)(span / h[e]) + 2;
        uint16_t *bk = a->bucket_pool + off;
        size_t lo = 0;
        for (size_t b = 0; b < nb; b++) {
            /* largest lo <= n-2 with alpha[lo] <= the bucket's lower edge */
            double edge = p->alpha_rad[0] + (double)b * h[e];
            while (lo + 2 < p->n && p->alpha_rad[lo + 1] <= edge)
                lo++;
            bk[b] = (uint16_t)lo;
        }
        p->bucket = bk;
        p->nbucket = nb;
        p->bucket_a0_rad = p->alpha_rad[0];
        p->bucket_inv_rad = 1.0 / h[e];
        off += nb;
    }
    return 0;
}

/* Gauss-Legendre nodes x (ascending, in (-1, 1)) and weights w of order n (Newton on the
 * three-term recurrence of the Legendre polynomials from Chebyshev-like guesses). */
static void gauss_legendre(int n, double *x, double *w)
{
    for (int i = 0; i < n; i++) {
        double z = cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; it++) {
            double p1 = 1.0, p0 = 0.0;
            for (int k = 1; k <= n; k++) {
                const double pm = p0;
                p0 = p1;
                p1 = ((2.0 * k - 1.0) * z * p0 - (k - 1.0) * pm) / k;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
            const double dz = p1 / dp;
            z -= dz;
            if (fabs(dz) < 1e-16)
                break;
        }
        x[n - 1 - i] = z;
        w[n - 1 - i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
}

/* Where the elements sit: element e in station interval es[e] at fraction ef[e] with
 * quadrature weight ew[e] (m). panels = 0: sub midpoints per interval, each of the
 * interval's length over sub; else panels equal spans from the first to the last station
 * with points Gauss-Legendre points each (aero.gauss_panels_count, gauss_points_count). */
static void place_elements(const double *sr, size_t ns, int sub, int panels, int points, size_t *es,
                           double *ef, double *ew)
{
    size_t e = 0;
    if (panels <= 0) {
        for (size_t s = 0; s + 1 < ns; s++)
            for (int k = 0; k < sub; k++, e++) {
                es[e] = s;
                ef[e] = ((double)k + 0.5) / (double)sub;
                ew[e] = (sr[s + 1] - sr[s]) / (double)sub;
            }
        return;
    }
    double gx[AERO_GAUSS_MAX], gw[AERO_GAUSS_MAX];
    gauss_legendre(points, gx, gw);
    const double span = sr[ns - 1] - sr[0], hp = 0.5 * span / panels;
    size_t s = 0;
    for (int p = 0; p < panels; p++) {
        const double mid = sr[0] + (2.0 * p + 1.0) * hp;
        for (int g = 0; g < points; g++, e++) {
            const double r = mid + hp * gx[g];
            while (s + 2 < ns && sr[s + 1] <= r)
                s++;
            es[e] = s;
            ef[e] = (r - sr[s]) / (sr[s + 1] - sr[s]);
            ew[e] = hp * gw[g];
        }
    }
}

int owt_aero_create(const struct owt_cfg_node *cfg, const struct owt_cfg_node *wind,
                    struct owt_aero **out, struct owt_diag *d)
{
    *out = NULL;
    struct owt_aero *a = calloc(1, sizeof *a);
    if (!a)
        return OWT_E_NOMEM;
    struct raw_polar *rp = NULL;
    struct owt_csv *bt = NULL;
    size_t *el_s = NULL;
    double *el_f = NULL;
    size_t ns = 0;
    int rc;
    char blade_path[1024], af_dir[1024], sched_path[1024], ext_path[1024], tors_path[1024];
    int64_t tpasses, spread;
    double precone_deg, tilt_deg = 0.0;
    double twr_z[AERO_TWR_MAX], twr_d[AERO_TWR_MAX];
    size_t twr_nz = 0, twr_nd = 0;
    int64_t sub, gpanels, gpoints;
    int prebend;
    static const char *const ac_choices[] = {"quarter_chord", "reference_axis", NULL};
    static const char *const bem_choices[] = {"legacy", "polar", NULL};
    if ((rc = owt_cfg_get_path(cfg, "blade_file", OWT_CFG_REQUIRED, blade_path, sizeof blade_path,
                               d)) ||
        (rc = owt_cfg_get_path(cfg, "airfoil_dir", OWT_CFG_REQUIRED, af_dir, sizeof af_dir, d)) ||
        (rc = owt_cfg_get_path(cfg, "schedule_file", OWT_CFG_REQUIRED, sched_path,
                               sizeof sched_path, d)) ||
        (rc = owt_cfg_get_path(cfg, "schedule_extend_file", OWT_CFG_OPTIONAL, ext_path,
                               sizeof ext_path, d)) ||
        (rc = owt_cfg_get_double(cfg, "hub_height_m", OWT_CFG_REQUIRED, 0, 1, 1000,
                                 &a->hub_height_m, d)) ||
        (rc = owt_cfg_get_double(cfg, "hub_radius_m", OWT_CFG_REQUIRED, 0, 0.01, 100, &a->r_hub_m,
                                 d)) ||
        (rc = owt_cfg_get_double(cfg, "tip_radius_m", OWT_CFG_REQUIRED, 0, 1, 1000, &a->r_tip_m,
                                 d)) ||
        (rc = owt_cfg_get_double(cfg, "precone_deg", OWT_CFG_OPTIONAL, 0, -20, 20, &precone_deg,
                                 d)) ||
        (rc = owt_cfg_get_bool(cfg, "prebend", OWT_CFG_OPTIONAL, 0, &prebend, d)) ||
        (rc = owt_cfg_get_double(cfg, "air_density_kgpm3", OWT_CFG_OPTIONAL, 1.225, 0.1, 2,
                                 &a->rho_kgpm3, d)) ||
        (rc = owt_cfg_get_bool(cfg, "tip_loss", OWT_CFG_OPTIONAL, 1, &a->tip_loss, d)) ||
        (rc = owt_cfg_get_bool(cfg, "hub_loss", OWT_CFG_OPTIONAL, 1, &a->hub_loss, d)) ||
        (rc = owt_cfg_get_double(cfg, "induction_off_tsr_ratio", OWT_CFG_OPTIONAL, 1.0, 0, 20,
                                 &a->ind_tsr_off, d)) ||
        (rc = owt_cfg_get_double(cfg, "induction_full_tsr_ratio", OWT_CFG_OPTIONAL, 2.0, 0, 20,
                                 &a->ind_tsr_full, d)) ||
        (rc = owt_cfg_get_int(cfg, "elements_per_interval_count", OWT_CFG_OPTIONAL, 1, 1, 8, &sub,
                              d)) ||
        (rc =
             owt_cfg_get_int(cfg, "gauss_panels_count", OWT_CFG_OPTIONAL, 0, 0, 32, &gpanels, d)) ||
        (rc = owt_cfg_get_int(cfg, "gauss_points_count", OWT_CFG_OPTIONAL, 4, 1, AERO_GAUSS_MAX,
                              &gpoints, d)) ||
        (rc = owt_cfg_get_path(cfg, "torsion_file", OWT_CFG_OPTIONAL, tors_path, sizeof tors_path,
                               d)) ||
        (rc = owt_cfg_get_int(cfg, "torsion_passes_count", OWT_CFG_OPTIONAL, 3, 0, 20, &tpasses,
                              d)) ||
        (rc = owt_cfg_get_int(cfg, "bem_spread_steps_count", OWT_CFG_OPTIONAL, 1, 1, 64, &spread,
                              d)) ||
        (rc = owt_cfg_get_enum(cfg, "aero_centre", OWT_CFG_OPTIONAL, 1, ac_choices, &a->ac_on_axis,
                               d)) ||
        (rc = owt_cfg_get_enum(cfg, "bem_model", OWT_CFG_OPTIONAL, 0, bem_choices, &a->bem_polar,
                               d)) ||
        (rc = owt_cfg_get_double(cfg, "gen_torque_rated_Nm", OWT_CFG_OPTIONAL, 31.2197e6, 0, 1e9,
                                 &a->gen_rated_Nm, d)) ||
        (rc = owt_cfg_get_double(cfg, "gen_efficiency_ratio", OWT_CFG_OPTIONAL, 0.954, 0.01, 1,
                                 &a->gen_eff, d)) ||
        (rc = owt_cfg_get_double(cfg, "gen_rgn2_gain_coef", OWT_CFG_OPTIONAL, 0, 0, 1e12,
                                 &a->gen_k_Nms2, d)) ||
        (rc = owt_cfg_get_double(cfg, "shaft_tilt_deg", OWT_CFG_OPTIONAL, 0, -20, 20, &tilt_deg,
                                 d)) ||
        (rc = owt_cfg_get_bool(cfg, "tower_shadow", OWT_CFG_OPTIONAL, 0, &a->twr_shadow, d)) ||
        (rc = owt_cfg_get_bool(cfg, "blade_deflection_geometry", OWT_CFG_OPTIONAL, 0, &a->defl_geom,
                               d)) ||
        (rc = owt_cfg_get_double(cfg, "hub_x_m", OWT_CFG_OPTIONAL, 0, -100, 100, &a->hub_x_m, d)))
        goto fail;
    a->cos_tilt = cos(tilt_deg * M_PI / 180.0);
    a->sin_tilt = sin(tilt_deg * M_PI / 180.0);
    if (a->twr_shadow) {
        /* tower outer diameter against height (piecewise linear), resampled at 0.5 m */
        if ((rc = owt_cfg_get_doubles(cfg, "tower_diameter_z_m", OWT_CFG_REQUIRED, twr_z,
                                      AERO_TWR_MAX, &twr_nz, d)) ||
            (rc = owt_cfg_get_doubles(cfg, "tower_diameter_m", OWT_CFG_REQUIRED, twr_d,
                                      AERO_TWR_MAX, &twr_nd, d)))
            goto fail;
        int ok = twr_nz >= 2 && twr_nz == twr_nd;
        for (size_t k = 1; ok && k < twr_nz; k++)
            ok = twr_z[k] > twr_z[k - 1] && twr_d[k] > 0 && twr_d[0] > 0;
        if (!ok) {
            rc = owt_cfg_error(owt_cfg_child(cfg, "tower_diameter_m"), d,
                               "tower_diameter_z_m / tower_diameter_m: equal lengths >= 2, heights "
                               "increasing, diameters > 0");
            goto fail;
        }
        a->twr_z0_m = twr_z[0];
        a->twr_dz_m = 0.5;
        size_t nt = (size_t)floor((twr_z[twr_nz - 1] - twr_z[0]) / a->twr_dz_m) + 1;
        if (nt > AERO_TWR_MAX)
            nt = AERO_TWR_MAX, a->twr_dz_m = (twr_z[twr_nz - 1] - twr_z[0]) / (double)(nt - 1);
        a->twr_n = nt;
        for (size_t k = 0; k < nt; k++)
            a->twr_R_m[k] =
                0.5 * aero_interp(twr_z, twr_d, twr_nz, a->twr_z0_m + (double)k * a->twr_dz_m);
    } else {
        if (owt_cfg_child(cfg, "tower_diameter_z_m"))
            owt_cfg_mark_used(owt_cfg_child(cfg, "tower_diameter_z_m"));
        if (owt_cfg_child(cfg, "tower_diameter_m"))
            owt_cfg_mark_used(owt_cfg_child(cfg, "tower_diameter_m"));
    }
    if (owt_cfg_child(cfg, "pitch"))
        owt_cfg_mark_used(owt_cfg_child(cfg, "pitch")); /* read by owt_pitch_params_from_cfg */
    if (!(a->ind_tsr_full > a->ind_tsr_off)) {
        rc = owt_cfg_error(cfg, d, "induction_full_tsr_ratio must exceed induction_off_tsr_ratio");
        goto fail;
    }
    if (a->r_tip_m <= a->r_hub_m) {
        rc = owt_cfg_error(cfg, d, "tip_radius_m must exceed hub_radius_m");
        goto fail;
    }
    /* The region-2 gain defaults to rated torque at rated speed over the schedule's rated
     * speed squared, computed after the schedule is read. */
    if ((rc = load_schedule(a, sched_path, ext_path, d)))
        goto fail;
    if (a->gen_k_Nms2 <= 0.0) {
        double wr = a->s_omega_radps[a->ns - 1];
        a->gen_k_Nms2 = a->gen_rated_Nm / (wr * wr);
    }

    if ((rc = owt_csv_load(blade_path, &bt, d)))
        goto fail;
    ns = owt_csv_rows(bt);
    const size_t n = gpanels > 0 ? (size_t)(gpanels * gpoints) : (ns - 1) * (size_t)sub;
    if (ns < 2 || ns > MAX_STATIONS || n > AERO_MAX_ELEM) {
        rc = owt_diag_set(d, OWT_E_CONFIG, blade_path, 0, "%zu stations: need 2..%d", ns,
                          MAX_STATIONS);
        goto fail;
    }
    double sr[MAX_STATIONS], sc[MAX_STATIONS], stw[MAX_STATIONS], spb[MAX_STATIONS],
        spa[MAX_STATIONS];
    if ((rc = owt_csv_column(bt, "r_from_rotor_centre_m", sr, ns, d)) ||
        (rc = owt_csv_column(bt, "chord_m", sc, ns, d)) ||
        (rc = owt_csv_column(bt, "twist_deg", stw, ns, d)) ||
        (rc = owt_csv_column(bt, "prebend_BlCrvAC_m", spb, ns, d)) ||
        (rc = owt_csv_column(bt, "pitch_axis_frac_chord", spa, ns, d)))
        goto fail;
    int af_col = owt_csv_col(bt, "airfoil");
    if (af_col < 0) {
        rc = owt_diag_set(d, OWT_E_CONFIG, blade_path, 1, "no 'airfoil' column");
        goto fail;
    }
    rp = calloc(ns, sizeof *rp);
    if (!rp) {
        rc = OWT_E_NOMEM;
        goto fail;
    }
    for (size_t s = 0; s < ns; s++) {
        const char *nm = owt_csv_text(bt, s, (size_t)af_col);
        if (!nm || !nm[0] || strchr(nm, '/')) {
            rc = owt_diag_set(d, OWT_E_CONFIG, blade_path, (int)s + 2, "bad airfoil name");
            goto fail;
        }
        if ((rc = load_polar(af_dir, nm, &rp[s], d)))
            goto fail;
        if (s > 0 && !(sr[s] > sr[s - 1])) {
            rc = owt_diag_set(d, OWT_E_CONFIG, blade_path, (int)s + 2, "r not increasing");
            goto fail;
        }
    }

    a->n = n;
    a->r_m = calloc((14 + NB + 5) * n, sizeof(double));
    a->pol = calloc(n, sizeof *a->pol);
    /* zeroed: place_elements fills every entry, which the analyzer cannot follow */
    el_s = calloc(n, sizeof *el_s);
    el_f = calloc(2 * n, sizeof *el_f);
    if (!a->r_m || !a->pol || !el_s || !el_f) {
        rc = OWT_E_NOMEM;
        goto fail;
    }
    a->w_m = a->r_m + n;
    a->chord_m = a->w_m + n;
    a->twist_rad = a->chord_m + n;
    a->cone_rad = a->twist_rad + n;
    a->rplane_m = a->cone_rad + n;
    a->sigma_p = a->rplane_m + n;
    a->arm_frac = a->sigma_p + n;
    a->gj_Nm2 = a->arm_frac + n;
    for (int j = 0; j < NB; j++)
        a->tors_rad[j] = a->gj_Nm2 + n + (size_t)j * n;
    a->mom_Nmpm = a->tors_rad[NB - 1] + n;
    a->vx_scr = a->mom_Nmpm + 2 * n;
    a->cos_cone = a->vx_scr + 2 * n;
    a->sin_cone = a->cos_cone + n;
    a->x_m = a->sin_cone + n;
    a->c_tip = a->x_m + n;
    a->c_hub = a->c_tip + n;
    a->cone_c_scr = a->c_hub + n;
    double *el_w = el_f + n;
    place_elements(sr, ns, (int)sub, (int)gpanels, (int)gpoints, el_s, el_f, el_w);
    size_t pool = 0;
    for (size_t e = 0; e < n; e++)
        pool += blend_count(&rp[el_s[e]], &rp[el_s[e] + 1]);
    a->pol_pool = calloc(pool ? 4 * pool : 1, sizeof(double)); /* every row is written below */
    if (!a->pol_pool) {
        rc = OWT_E_NOMEM;
        goto fail;
    }
    double pc = precone_deg * M_PI / 180.0;
    size_t off = 0;
    for (size_t e = 0; e < n; e++) {
        const size_t s = el_s[e], m = blend_count(&rp[s], &rp[s + 1]);
        const double f = el_f[e];
        double r = sr[s] + f * (sr[s + 1] - sr[s]);
        a->r_m[e] = r;
        a->w_m[e] = el_w[e];
        a->chord_m[e] = sc[s] + f * (sc[s + 1] - sc[s]);
        a->twist_rad[e] = (stw[s] + f * (stw[s + 1] - stw[s])) * M_PI / 180.0;
        double pb = 0.0, crv = 0.0;
        if (prebend) {
            /* prebend: BlCrvAC < 0 toward upwind; its slope angle adds to the upwind cone */
            pb = spb[s] + f * (spb[s + 1] - spb[s]);
            crv = -atan((spb[s + 1] - spb[s]) / (sr[s + 1] - sr[s]));
        }
        a->cone_rad[e] = pc + crv;
        a->cos_cone[e] = cos(a->cone_rad[e]);
        a->sin_cone[e] = sin(a->cone_rad[e]);
        /* upwind (negative) offset of the element: precone and prebend (Taylor shift) */
        a->x_m[e] = -r * sin(pc) + pb * cos(pc);
        /* in-plane radius of the point r along the coned axis, offset pb normal to it */
        a->rplane_m[e] = r * cos(pc) + pb * sin(pc);
        a->sigma_p[e] = NB * a->chord_m[e] / (2.0 * M_PI * r);
        a->c_tip[e] = 0.5 * NB * (a->r_tip_m - r) / r;
        a->c_hub[e] = 0.5 * NB * (r - a->r_hub_m) / a->r_hub_m;
        struct aero_polar *p = &a->pol[e];
        p->n = m;
        double *al = a->pol_pool + off;
        double *cl = al + m, *cd = cl + m, *cm = cd + m;
        off += 4 * m;
        blend_fill(&rp[s], &rp[s + 1], f, al, cl, cd, cm);
        p->alpha_rad = al;
        p->cl = cl;
        p->cd = cd;
        p->cm = cm;
        a->arm_frac[e] = spa[s] + f * (spa[s + 1] - spa[s]); /* pitch axis; load_torsion */
    }

    if ((rc = build_buckets(a)))
        goto fail;

    a->torsion_passes = tors_path[0] ? (int)tpasses : 0;
    a->spread_k = (int)spread;
    if (tors_path[0] && (rc = load_torsion(a, tors_path, sr[ns - 1] - sr[0], d)))
        goto fail;

    if (wind) {
        if ((rc = owt_wind_create(wind, &a->wind, d)))
            goto fail;
    } else if ((rc = owt_wind_steady(10.0, a->hub_height_m, 0.0, &a->wind))) {
        goto fail;
    }
    for (size_t s = 0; s < ns; s++)
        free(rp[s].alpha_rad);
    free(rp);
    free(el_s);
    free(el_f);
    owt_csv_free(&bt);
    *out = a;
    return 0;
fail:
    if (rp)
        for (size_t s = 0; s < ns; s++)
            free(rp[s].alpha_rad);
    free(rp);
    free(el_s);
    free(el_f);
    owt_csv_free(&bt);
    owt_aero_free(&a);
    return rc;
}
