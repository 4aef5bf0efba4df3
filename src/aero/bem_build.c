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
    free(a->slope_pool);
    free(a->f_tab);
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

/* The blade's section properties for the torsion from the BeamDyn 6x6 (torsion_file) against
 * arc length, mapped onto the elements by span fraction (the arc runs along the prebent
 * axis, 138.2 m for 137.8 m of span): GJ about the shear centre and the shear centre; for
 * the beam model also the mass per length, its centre and M44 - M55 (docs/model-aero.md). */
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
        ys[MAX_STATIONS], xs[MAX_STATIONS];
    double m11[MAX_STATIONS], m16[MAX_STATIONS], m26[MAX_STATIONS], m44[MAX_STATIONS],
        m55[MAX_STATIONS];
    if ((rc = owt_csv_column(t, "arc_length_m", s, n, d)) ||
        (rc = owt_csv_column(t, "K66", gj, n, d)) || (rc = owt_csv_column(t, "K11", k11, n, d)) ||
        (rc = owt_csv_column(t, "K16", k16, n, d)) || (rc = owt_csv_column(t, "K22", k22, n, d)) ||
        (rc = owt_csv_column(t, "K26", k26, n, d)))
        goto out;
    if (a->tors_beam &&
        ((rc = owt_csv_column(t, "M11", m11, n, d)) || (rc = owt_csv_column(t, "M16", m16, n, d)) ||
         (rc = owt_csv_column(t, "M26", m26, n, d)) || (rc = owt_csv_column(t, "M44", m44, n, d)) ||
         (rc = owt_csv_column(t, "M55", m55, n, d))))
        goto out;
    for (size_t i = 0; i < n; i++) {
        if (!(gj[i] > 0.0) || !(k11[i] > 0.0) || !(k22[i] > 0.0) || (i > 0 && !(s[i] > s[i - 1]))) {
            rc = owt_diag_set(d, OWT_E_CONFIG, path, (int)i + 2,
                              "K11, K22, K66 must be positive, arc_length_m increasing");
            goto out;
        }
        ys[i] = -k16[i] / k11[i];
        xs[i] = k26[i] / k22[i];
        /* torsional rigidity about the shear centre: K66 is about the reference axis, and
         * moving the reference to the shear centre (x_s, y_s) = (K26/K22, -K16/K11) removes
         * K16^2/K11 + K26^2/K22 (2-7 % outboard here) */
        gj[i] -= k16[i] * k16[i] / k11[i] + k26[i] * k26[i] / k22[i];
        if (!(gj[i] > 0.0)) {
            rc = owt_diag_set(d, OWT_E_CONFIG, path, (int)i + 2,
                              "K66 - K16^2/K11 - K26^2/K22 must be positive");
            goto out;
        }
        if (a->tors_beam) {
            if (!(m11[i] > 0.0) || !(m44[i] >= 0.0) || !(m55[i] >= 0.0)) {
                rc = owt_diag_set(d, OWT_E_CONFIG, path, (int)i + 2,
                                  "M11 must be positive, M44 and M55 not negative");
                goto out;
            }
            /* BeamDyn's mass matrix about the reference axis: M16 = -m y_cm, M26 = m x_cm */
            m16[i] = -m16[i] / m11[i];
            m26[i] /= m11[i];
            m44[i] -= m55[i];
        }
    }
    for (size_t e = 0; e < a->n; e++) {
        double arc = (a->r_m[e] - a->r_hub_m) / span_m * s[n - 1];
        a->gj_Nm2[e] = aero_interp(s, gj, n, arc);
        /* shear centre at y_s = -K16/K11 from the reference (pitch) axis, BeamDyn y toward the
         * trailing edge (docs/model-aero.md) */
        a->ys_m[e] = aero_interp(s, ys, n, arc);
        a->xs_m[e] = aero_interp(s, xs, n, arc);
        const double pa = a->arm_frac[e], ys_frac = a->ys_m[e] / a->chord_m[e];
        if (a->tors_beam) {
            /* the arm from where lift and drag act to the reference axis: AeroDyn's AC line
             * (BlSwpAC, BlCrvAC: the quarter chord in the IEA-22 deck), or the axis itself;
             * the shear centre enters through the internal forces (bem.c) */
            a->arm_frac[e] = a->ac_on_axis ? 0.0 : pa - 0.25;
            a->mass_kgpm[e] = aero_interp(s, m11, n, arc);
            a->ycm_m[e] = aero_interp(s, m16, n, arc);
            a->xcm_m[e] = aero_interp(s, m26, n, arc);
            a->dinert_kgm[e] = aero_interp(s, m44, n, arc);
        } else {
            /* the section model: the arm from where lift and drag act (the quarter chord,
             * or the reference axis) to the element's own shear centre */
            a->arm_frac[e] = a->ac_on_axis ? ys_frac : pa - 0.25 + ys_frac;
        }
    }
out:
    owt_csv_free(&t);
    return rc;
}

/* Look-up index of every element polar (struct aero_polar): a uniform grid with the spacing
 * of the table's finest interval, at most BUCKET_MAX entries (a coarser grid only means a
 * few more steps per look-up; the result is the same); and the segments' slopes. */
#define BUCKET_MAX 8192
static int build_buckets(struct owt_aero *a)
{
    size_t total = 0, rows = 0;
    for (size_t e = 0; e < a->n; e++)
        rows += a->pol[e].n;
    a->slope_pool = calloc(rows ? 3 * rows : 1, sizeof *a->slope_pool);
    if (!a->slope_pool)
        return OWT_E_NOMEM;
    rows = 0;
    for (size_t e = 0; e < a->n; e++) {
        struct aero_polar *p = &a->pol[e];
        double *sl = a->slope_pool + 3 * rows;
        for (size_t i = 0; i + 1 < p->n; i++) {
            const double inv = 1.0 / (p->alpha_rad[i + 1] - p->alpha_rad[i]);
            sl[3 * i] = (p->cl[i + 1] - p->cl[i]) * inv;
            sl[3 * i + 1] = (p->cd[i + 1] - p->cd[i]) * inv;
            sl[3 * i + 2] = (p->cm[i + 1] - p->cm[i]) * inv;
        }
        p->slope = sl;
        rows += p->n;
    }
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
 * interval's length over sub; else panels spans from the first to the last station with
 * points Gauss-Legendre points each (aero.gauss_panels_count, gauss_points_count), each
 * panel's width ratio times the one before (aero.gauss_panel_width_ratio; 1: equal). */
static void place_elements(const double *sr, size_t ns, int sub, int panels, int points,
                           double ratio, size_t *es, double *ef, double *ew)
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
    const double span = sr[ns - 1] - sr[0];
    double wsum = 0.0, wp = 1.0;
    for (int p = 0; p < panels; p++, wp *= ratio)
        wsum += wp;
    size_t s = 0;
    double r0 = sr[0];
    wp = span / wsum;
    for (int p = 0; p < panels; p++, wp *= ratio) {
        /* equal panels: each midpoint from the first station (the layout before the ratio) */
        const double hp = ratio == 1.0 ? 0.5 * span / panels : 0.5 * wp;
        const double mid = ratio == 1.0 ? sr[0] + (2.0 * p + 1.0) * hp : r0 + hp;
        for (int g = 0; g < points; g++, e++) {
            const double r = mid + hp * gx[g];
            while (s + 2 < ns && sr[s + 1] <= r)
                s++;
            es[e] = s;
            ef[e] = (r - sr[s]) / (sr[s + 1] - sr[s]);
            ew[e] = hp * gw[g];
        }
        r0 += wp;
    }
}

/* ---- the aero: mapping (config/aero.yaml) --------------------------------------------- */

/* The keys of the aero: mapping, read by one table (aero_fields) and then built from. */
struct aero_cfg {
    char blade_path[1024], af_dir[1024], sched_path[1024], ext_path[1024], tors_path[1024];
    double hub_height_m, r_hub_m, r_tip_m, precone_deg, rho_kgpm3, ind_tsr_off, ind_tsr_full;
    double gen_rated_Nm, gen_eff, gen_k_Nms2, tilt_deg, hub_x_m, spread_hold_s, tangle_hold_s;
    double gratio;
    int prebend, tip_loss, hub_loss, ac_on_axis, tors_beam, bem_polar, twr_shadow, defl_geom;
    int sub, gpanels, gpoints, tpasses, ftab;
};

static const char *const ac_choices[] = {"quarter_chord", "reference_axis", NULL};
static const char *const bem_choices[] = {"legacy", "polar", NULL};
static const char *const tors_choices[] = {"section", "beam", NULL};

#define T_ struct aero_cfg
static const struct owt_cfg_field aero_fields[] = {
    OWT_CFG_PATH(T_, "blade_file", blade_path, OWT_CFG_REQUIRED),
    OWT_CFG_PATH(T_, "airfoil_dir", af_dir, OWT_CFG_REQUIRED),
    OWT_CFG_PATH(T_, "schedule_file", sched_path, OWT_CFG_REQUIRED),
    OWT_CFG_PATH(T_, "schedule_extend_file", ext_path, OWT_CFG_OPTIONAL),
    OWT_CFG_NUM_REQ(T_, "hub_height_m", hub_height_m, 1, 1000),
    OWT_CFG_NUM_REQ(T_, "hub_radius_m", r_hub_m, 0.01, 100),
    OWT_CFG_NUM_REQ(T_, "tip_radius_m", r_tip_m, 1, 1000),
    OWT_CFG_NUM(T_, "precone_deg", precone_deg, -20, 20, 0),
    OWT_CFG_BOOL(T_, "prebend", prebend, 0),
    OWT_CFG_NUM(T_, "air_density_kgpm3", rho_kgpm3, 0.1, 2, 1.225),
    OWT_CFG_BOOL(T_, "tip_loss", tip_loss, 1),
    OWT_CFG_BOOL(T_, "hub_loss", hub_loss, 1),
    OWT_CFG_NUM(T_, "induction_off_tsr_ratio", ind_tsr_off, 0, 20, 1.0),
    OWT_CFG_NUM(T_, "induction_full_tsr_ratio", ind_tsr_full, 0, 20, 2.0),
    OWT_CFG_NUM(T_, "elements_per_interval_count", sub, 1, 8, 1),
    OWT_CFG_NUM(T_, "gauss_panels_count", gpanels, 0, 32, 0),
    OWT_CFG_NUM(T_, "gauss_points_count", gpoints, 1, AERO_GAUSS_MAX, 4),
    OWT_CFG_NUM(T_, "gauss_panel_width_ratio", gratio, 0.5, 2, 1),
    OWT_CFG_PATH(T_, "torsion_file", tors_path, OWT_CFG_OPTIONAL),
    OWT_CFG_NUM(T_, "torsion_passes_count", tpasses, 0, 20, 3),
    OWT_CFG_NUM(T_, "bem_spread_hold_s", spread_hold_s, 0, 1, 0),
    OWT_CFG_NUM(T_, "torsion_angle_hold_s", tangle_hold_s, 0, 1, 0),
    OWT_CFG_NUM(T_, "prandtl_table_count", ftab, 0, 65536, 0),
    OWT_CFG_ENUM(T_, "aero_centre", ac_on_axis, ac_choices, 1),
    OWT_CFG_ENUM(T_, "torsion_model", tors_beam, tors_choices, 0),
    OWT_CFG_ENUM(T_, "bem_model", bem_polar, bem_choices, 0),
    OWT_CFG_NUM(T_, "gen_torque_rated_Nm", gen_rated_Nm, 0, 1e9, 31.2197e6),
    OWT_CFG_NUM(T_, "gen_efficiency_ratio", gen_eff, 0.01, 1, 0.954),
    OWT_CFG_NUM(T_, "gen_rgn2_gain_coef", gen_k_Nms2, 0, 1e12, 0),
    OWT_CFG_NUM(T_, "shaft_tilt_deg", tilt_deg, -20, 20, 0),
    OWT_CFG_BOOL(T_, "tower_shadow", twr_shadow, 0),
    OWT_CFG_BOOL(T_, "blade_deflection_geometry", defl_geom, 0),
    OWT_CFG_NUM(T_, "hub_x_m", hub_x_m, -100, 100, 0),
};
#undef T_

/* Tower outer diameter against height (tower_diameter_z_m, tower_diameter_m: piecewise
 * linear), resampled at 0.5 m into a->twr_R_m. */
static int read_tower(const struct owt_cfg_node *cfg, struct owt_aero *a, struct owt_diag *d)
{
    double twr_z[AERO_TWR_MAX], twr_d[AERO_TWR_MAX];
    size_t twr_nz = 0, twr_nd = 0;
    int rc;
    if ((rc = owt_cfg_get_doubles(cfg, "tower_diameter_z_m", OWT_CFG_REQUIRED, twr_z, AERO_TWR_MAX,
                                  &twr_nz, d)) ||
        (rc = owt_cfg_get_doubles(cfg, "tower_diameter_m", OWT_CFG_REQUIRED, twr_d, AERO_TWR_MAX,
                                  &twr_nd, d)))
        return rc;
    int ok = twr_nz >= 2 && twr_nz == twr_nd;
    for (size_t k = 1; ok && k < twr_nz; k++)
        ok = twr_z[k] > twr_z[k - 1] && twr_d[k] > 0 && twr_d[0] > 0;
    if (!ok)
        return owt_cfg_error(owt_cfg_child(cfg, "tower_diameter_m"), d,
                             "tower_diameter_z_m / tower_diameter_m: equal lengths >= 2, heights "
                             "increasing, diameters > 0");
    a->twr_z0_m = twr_z[0];
    a->twr_dz_m = 0.5;
    size_t nt = (size_t)floor((twr_z[twr_nz - 1] - twr_z[0]) / a->twr_dz_m) + 1;
    if (nt > AERO_TWR_MAX)
        nt = AERO_TWR_MAX, a->twr_dz_m = (twr_z[twr_nz - 1] - twr_z[0]) / (double)(nt - 1);
    a->twr_n = nt;
    for (size_t k = 0; k < nt; k++)
        a->twr_R_m[k] =
            0.5 * aero_interp(twr_z, twr_d, twr_nz, a->twr_z0_m + (double)k * a->twr_dz_m);
    return 0;
}

/* The aero: mapping into p and the rotor's scalar parameters in a. */
static int read_cfg(const struct owt_cfg_node *cfg, struct aero_cfg *p, struct owt_aero *a,
                    struct owt_diag *d)
{
    int rc = owt_cfg_read_fields(cfg, OWT_CFG_TABLE(aero_fields), p, d);
    if (rc)
        return rc;
    a->hub_height_m = p->hub_height_m;
    a->r_hub_m = p->r_hub_m;
    a->r_tip_m = p->r_tip_m;
    a->rho_kgpm3 = p->rho_kgpm3;
    a->tip_loss = p->tip_loss;
    a->hub_loss = p->hub_loss;
    a->ind_tsr_off = p->ind_tsr_off;
    a->ind_tsr_full = p->ind_tsr_full;
    a->ac_on_axis = p->ac_on_axis;
    a->tors_beam = p->tors_beam;
    a->bem_polar = p->bem_polar;
    a->gen_rated_Nm = p->gen_rated_Nm;
    a->gen_eff = p->gen_eff;
    a->gen_k_Nms2 = p->gen_k_Nms2;
    a->twr_shadow = p->twr_shadow;
    a->defl_geom = p->defl_geom;
    a->hub_x_m = p->hub_x_m;
    a->cos_tilt = cos(p->tilt_deg * M_PI / 180.0);
    a->sin_tilt = sin(p->tilt_deg * M_PI / 180.0);
    if (a->twr_shadow) {
        if ((rc = read_tower(cfg, a, d)))
            return rc;
    } else {
        if (owt_cfg_child(cfg, "tower_diameter_z_m"))
            owt_cfg_mark_used(owt_cfg_child(cfg, "tower_diameter_z_m"));
        if (owt_cfg_child(cfg, "tower_diameter_m"))
            owt_cfg_mark_used(owt_cfg_child(cfg, "tower_diameter_m"));
    }
    if (owt_cfg_child(cfg, "pitch"))
        owt_cfg_mark_used(owt_cfg_child(cfg, "pitch")); /* read by owt_pitch_params_from_cfg */
    if (!(a->ind_tsr_full > a->ind_tsr_off))
        return owt_cfg_error(cfg, d,
                             "induction_full_tsr_ratio must exceed induction_off_tsr_ratio");
    if (a->r_tip_m <= a->r_hub_m)
        return owt_cfg_error(cfg, d, "tip_radius_m must exceed hub_radius_m");
    return 0;
}

/* ---- the blade table and the elements ------------------------------------------------- */

/* The stations of the blade table and their polars. */
struct blade_tab {
    size_t ns;
    double sr[MAX_STATIONS], sc[MAX_STATIONS], stw[MAX_STATIONS], spb[MAX_STATIONS],
        spa[MAX_STATIONS];
    struct raw_polar *rp; /* ns of them, each alpha_rad allocated */
};

static void blade_free(struct blade_tab *b)
{
    if (b->rp)
        for (size_t s = 0; s < b->ns; s++)
            free(b->rp[s].alpha_rad);
    free(b->rp);
    b->rp = NULL;
}

/* The blade table (p->blade_path) into b, with its element count *n checked. */
static int load_blade(const struct aero_cfg *p, struct blade_tab *b, size_t *n, struct owt_diag *d)
{
    struct owt_csv *bt = NULL;
    int rc = owt_csv_load(p->blade_path, &bt, d);
    if (rc)
        return rc;
    const size_t ns = owt_csv_rows(bt);
    b->ns = ns;
    *n = p->gpanels > 0 ? (size_t)p->gpanels * (size_t)p->gpoints : (ns - 1) * (size_t)p->sub;
    if (ns < 2 || ns > MAX_STATIONS || *n > AERO_MAX_ELEM) {
        rc = owt_diag_set(d, OWT_E_CONFIG, p->blade_path, 0, "%zu stations: need 2..%d", ns,
                          MAX_STATIONS);
        goto out;
    }
    if ((rc = owt_csv_column(bt, "r_from_rotor_centre_m", b->sr, ns, d)) ||
        (rc = owt_csv_column(bt, "chord_m", b->sc, ns, d)) ||
        (rc = owt_csv_column(bt, "twist_deg", b->stw, ns, d)) ||
        (rc = owt_csv_column(bt, "prebend_BlCrvAC_m", b->spb, ns, d)) ||
        (rc = owt_csv_column(bt, "pitch_axis_frac_chord", b->spa, ns, d)))
        goto out;
    int af_col = owt_csv_col(bt, "airfoil");
    if (af_col < 0) {
        rc = owt_diag_set(d, OWT_E_CONFIG, p->blade_path, 1, "no 'airfoil' column");
        goto out;
    }
    b->rp = calloc(ns, sizeof *b->rp);
    if (!b->rp) {
        rc = OWT_E_NOMEM;
        goto out;
    }
    for (size_t s = 0; s < ns; s++) {
        const char *nm = owt_csv_text(bt, s, (size_t)af_col);
        if (!nm || !nm[0] || strchr(nm, '/')) {
            rc = owt_diag_set(d, OWT_E_CONFIG, p->blade_path, (int)s + 2, "bad airfoil name");
            goto out;
        }
        if ((rc = load_polar(p->af_dir, nm, &b->rp[s], d)))
            goto out;
        if (s > 0 && !(b->sr[s] > b->sr[s - 1])) {
            rc = owt_diag_set(d, OWT_E_CONFIG, p->blade_path, (int)s + 2, "r not increasing");
            goto out;
        }
    }
out:
    owt_csv_free(&bt);
    return rc;
}

/* The per-element arrays of a (n elements), carved from one allocation. */
static int alloc_elements(struct owt_aero *a, size_t n)
{
    a->n = n;
    a->r_m = calloc((14 + NB + 5 + 13 + 7) * n, sizeof(double));
    a->pol = calloc(n, sizeof *a->pol);
    if (!a->r_m || !a->pol)
        return OWT_E_NOMEM;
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
    a->ys_m = a->cone_c_scr + n;
    a->xs_m = a->ys_m + n;
    a->mass_kgpm = a->xs_m + n;
    a->ycm_m = a->mass_kgpm + n;
    a->xcm_m = a->ycm_m + n;
    a->dinert_kgm = a->xcm_m + n;
    a->pn_scr = a->dinert_kgm + n;
    a->pt_scr = a->pn_scr + n;
    a->th_c_scr = a->pt_scr + n;
    a->th_s_scr = a->th_c_scr + n;
    a->cone_s_scr = a->th_s_scr + n;
    a->cos_tw = a->cone_s_scr + n;
    a->sin_tw = a->cos_tw + n;
    a->pos_scr = a->sin_tw + n;
    a->uvw_scr = a->pos_scr + 4 * n;
    return 0;
}

/* Element e at fraction f of station interval s, quadrature weight w_m: geometry, cone
 * (precone pc and, with prebend, the curve's slope) and its blended polar in al[4m]. */
static void fill_element(struct owt_aero *a, const struct blade_tab *b, int prebend, double pc,
                         size_t e, size_t s, double f, double w_m, double *al)
{
    const double *sr = b->sr, *sc = b->sc, *stw = b->stw, *spb = b->spb, *spa = b->spa;
    const size_t m = blend_count(&b->rp[s], &b->rp[s + 1]);
    double r = sr[s] + f * (sr[s + 1] - sr[s]);
    a->r_m[e] = r;
    a->w_m[e] = w_m;
    a->chord_m[e] = sc[s] + f * (sc[s + 1] - sc[s]);
    a->twist_rad[e] = (stw[s] + f * (stw[s + 1] - stw[s])) * M_PI / 180.0;
    a->cos_tw[e] = cos(a->twist_rad[e]);
    a->sin_tw[e] = sin(a->twist_rad[e]);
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
    double *cl = al + m, *cd = cl + m, *cm = cd + m;
    blend_fill(&b->rp[s], &b->rp[s + 1], f, al, cl, cd, cm);
    p->alpha_rad = al;
    p->cl = cl;
    p->cd = cd;
    p->cm = cm;
    a->arm_frac[e] = spa[s] + f * (spa[s + 1] - spa[s]); /* pitch axis; load_torsion */
}

/* The n elements of a placed on the blade b (p: their layout, precone and prebend). */
static int build_elements(struct owt_aero *a, const struct blade_tab *b, const struct aero_cfg *p,
                          size_t n)
{
    int rc = alloc_elements(a, n);
    /* zeroed: place_elements fills every entry, which the analyzer cannot follow */
    size_t *el_s = calloc(n, sizeof *el_s);
    double *el_f = calloc(2 * n, sizeof *el_f);
    if (rc || !el_s || !el_f) {
        rc = OWT_E_NOMEM;
        goto out;
    }
    double *el_w = el_f + n;
    place_elements(b->sr, b->ns, p->sub, p->gpanels, p->gpoints, p->gratio, el_s, el_f, el_w);
    size_t pool = 0;
    for (size_t e = 0; e < n; e++)
        pool += blend_count(&b->rp[el_s[e]], &b->rp[el_s[e] + 1]);
    a->pol_pool = calloc(pool ? 4 * pool : 1, sizeof(double)); /* every row is written below */
    if (!a->pol_pool) {
        rc = OWT_E_NOMEM;
        goto out;
    }
    double pc = p->precone_deg * M_PI / 180.0;
    size_t off = 0;
    for (size_t e = 0; e < n; e++) {
        fill_element(a, b, p->prebend, pc, e, el_s[e], el_f[e], el_w[e], a->pol_pool + off);
        off += 4 * a->pol[e].n;
    }
out:
    free(el_s);
    free(el_f);
    return rc;
}

int owt_aero_create(const struct owt_cfg_node *cfg, const struct owt_cfg_node *wind,
                    struct owt_aero **out, struct owt_diag *d)
{
    *out = NULL;
    struct owt_aero *a = calloc(1, sizeof *a);
    struct aero_cfg *p = calloc(1, sizeof *p);
    struct blade_tab *b = calloc(1, sizeof *b);
    size_t n = 0;
    int rc = OWT_E_NOMEM;
    if (!a || !p || !b)
        goto fail;
    if ((rc = read_cfg(cfg, p, a, d)))
        goto fail;
    /* The region-2 gain defaults to rated torque at rated speed over the schedule's rated
     * speed squared, computed after the schedule is read. */
    if ((rc = load_schedule(a, p->sched_path, p->ext_path, d)))
        goto fail;
    if (a->gen_k_Nms2 <= 0.0) {
        double wr = a->s_omega_radps[a->ns - 1];
        a->gen_k_Nms2 = a->gen_rated_Nm / (wr * wr);
    }
    if ((rc = load_blade(p, b, &n, d)) || (rc = build_elements(a, b, p, n)) ||
        (rc = build_buckets(a)))
        goto fail;
    a->torsion_passes = p->tors_path[0] ? p->tpasses : 0;
    a->spread_hold_s = p->spread_hold_s;
    a->spread_k = 1; /* until owt_aero_set_call_step() */
    a->tors_angle_hold_s = p->tangle_hold_s;
    a->tors_angle_k = 1;
    if (p->ftab > 0 && !a->bem_polar) { /* the polar BEM's factor depends on the cone */
        a->f_tab_n = (size_t)p->ftab;
        a->f_tab_inv_rad = (double)p->ftab / (M_PI / 2);
        a->f_tab_step_rad = (M_PI / 2) / (double)p->ftab;
        a->f_tab = malloc(n * (a->f_tab_n + 1) * sizeof(double));
        if (!a->f_tab) {
            rc = OWT_E_NOMEM;
            goto fail;
        }
        aero_prandtl_fill(a);
    }
    if (p->tors_path[0] && (rc = load_torsion(a, p->tors_path, b->sr[b->ns - 1] - b->sr[0], d)))
        goto fail;
    if (wind) {
        if ((rc = owt_wind_create(wind, &a->wind, d)))
            goto fail;
    } else if ((rc = owt_wind_steady(10.0, a->hub_height_m, 0.0, &a->wind))) {
        goto fail;
    }
    blade_free(b);
    free(b);
    free(p);
    *out = a;
    return 0;
fail:
    if (b)
        blade_free(b);
    free(b);
    free(p);
    owt_aero_free(&a);
    return rc;
}
