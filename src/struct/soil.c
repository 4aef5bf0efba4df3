/* soil.c: p-y springs on the rigid monopile (owt/soil.h).
 *
 * Owns the layered soil profile, its discretization into Gauss-point springs and the
 * evaluation of the backbone curves, generalized forces Q9..Q12, tangent and damping
 * matrices. Curves: docs/design.md 1.3; choices (initial-modulus cap, biaxial rule, damping, units of
 * eq 24) are in docs/model-soil-waves.md. */
#include "owt/soil.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "owt/cfg.h"

#define DEG2RAD (3.14159265358979323846 / 180.0)

/* 4-point Gauss-Legendre on [-1, 1] (Abramowitz & Stegun 25.4.30). */
static const double gl4_x[4] = {-0.861136311594052575224, -0.339981043584856264803,
                                0.339981043584856264803, 0.861136311594052575224};
static const double gl4_w[4] = {0.347854845137453857373, 0.652145154862546142627,
                                0.652145154862546142627, 0.347854845137453857373};

void owt_soil_params_default(struct owt_soil_params *p)
{
    memset(p, 0, sizeof *p);
    p->diameter_m = 10.0;
    p->embed_length_m = 45.0;
    p->damping_ratio = 0.0;
    p->elements_count = 12;
    p->n_layers = 0;
}

/* API RP 2GEO (2011) 8.5.6 / API RP 2A-WSD 6.8.6 closed forms of the sand coefficients
 * (Reese, Cox & Koop 1974 wedge and flow failure): alpha = phi/2, beta = 45 deg + phi/2. The
 * wedge terms use tan(beta - phi) > 0; written as tan(phi - beta) they would change sign. */
static void sand_coefs(double phi_rad, double *c1, double *c2, double *c3)
{
    const double k0 = 0.4;
    const double ka = (1.0 - sin(phi_rad)) / (1.0 + sin(phi_rad));
    const double alpha = 0.5 * phi_rad;
    const double beta = 0.25 * 3.14159265358979323846 + 0.5 * phi_rad;
    const double tb = tan(beta), tbp = tan(beta - phi_rad), tp = tan(phi_rad), ta = tan(alpha);
    *c1 = tb * tb * ta / tbp +
          k0 * (tp * sin(beta) / (cos(alpha) * tbp) + tb * (tp * sin(beta) - ta));
    *c2 = tb / tbp - ka;
    double tb4 = tb * tb * tb * tb;
    *c3 = ka * (tb4 * tb4 - 1.0) + k0 * tp * tb4;
}

int owt_soil_spring_at(const struct owt_soil_layer *L, double depth_m, double diameter_m,
                       double embed_length_m, struct owt_soil_spring *out)
{
    memset(out, 0, sizeof *out);
    if (!(depth_m >= 0.0) || !(diameter_m > 0.0) || !isfinite(depth_m))
        return OWT_E_RANGE;
    const double X = depth_m, D = diameter_m;
    out->kind = L->kind;
    out->depth_m = X;
    out->z_m = embed_length_m - X;
    switch (L->kind) {
    case OWT_SOIL_SOFT_CLAY:
    case OWT_SOIL_STIFF_CLAY: {
        if (!(L->cu_Pa > 0.0) || !(L->eps50_ratio > 0.0) || !(L->epy_cu_ratio > 0.0) ||
            !(L->gamma_eff_Npm3 >= 0.0) || !(L->J_ratio >= 0.0))
            return OWT_E_RANGE;
        /* Matlock (1970), API RP 2GEO 8.5.2 */
        const double cu = L->cu_Pa;
        double pu = (3.0 + L->gamma_eff_Npm3 * X / cu + L->J_ratio * X / D) * cu * D;
        if (pu > 9.0 * cu * D)
            pu = 9.0 * cu * D;
        const double n = L->kind == OWT_SOIL_SOFT_CLAY ? 1.0 / 3.0 : 0.25;
        out->pu_Npm = pu;
        out->yref_m = 2.5 * L->eps50_ratio * D;
        out->ymax_m = (L->kind == OWT_SOIL_SOFT_CLAY ? 8.0 : 16.0) * out->yref_m;
        out->kini_Npm2 = L->epy_cu_ratio * cu;
        /* Cap: p = kini*y meets p_u/2 (y/yref)^n at y/yref = (p_u / (2 kini yref))^(1/(1-n));
         * if that lies past the plateau start, the line meets the plateau at p_u/kini. */
        double ycap = out->yref_m * pow(pu / (2.0 * out->kini_Npm2 * out->yref_m), 1.0 / (1.0 - n));
        if (ycap > out->ymax_m)
            ycap = pu / out->kini_Npm2;
        out->ycap_m = ycap;
        out->exp_ratio = n;
        return 0;
    }
    case OWT_SOIL_SAND: {
        if (!(L->phi_rad > 0.0 && L->phi_rad < 0.5 * 3.14159265358979323846) ||
            !(L->k_Npm3 > 0.0) || !(L->gamma_eff_Npm3 > 0.0))
            return OWT_E_RANGE;
        double c1, c2, c3;
        sand_coefs(L->phi_rad, &c1, &c2, &c3);
        const double g = L->gamma_eff_Npm3;
        const double pus = (c1 * X + c2 * D) * g * X;
        const double pud = c3 * D * g * X;
        out->pu_Npm = pus < pud ? pus : pud;
        double A = 3.0 - 0.8 * X / D;
        if (L->cyclic || A < 0.9)
            A = 0.9;
        out->a_ratio = A;
        out->kini_Npm2 = L->k_Npm3 * X;
        return 0;
    }
    }
    return OWT_E_RANGE;
}

/* Magnitude form, y >= 0. */
static double curve_pos(const struct owt_soil_spring *sp, double y, double *kt)
{
    if (sp->kind == OWT_SOIL_SAND) {
        const double apu = sp->a_ratio * sp->pu_Npm;
        if (!(apu > 0.0) || !(sp->kini_Npm2 > 0.0)) {
            *kt = 0.0;
            return 0.0;
        }
        const double th = tanh(sp->kini_Npm2 * y / apu);
        *kt = sp->kini_Npm2 * (1.0 - th * th);
        return apu * th;
    }
    if (y <= sp->ycap_m) {
        *kt = sp->kini_Npm2;
        return sp->kini_Npm2 * y;
    }
    if (y < sp->ymax_m) {
        const double n = sp->exp_ratio;
        double p = 0.5 * sp->pu_Npm * pow(y / sp->yref_m, n);
        *kt = n * p / y;
        return p;
    }
    *kt = 0.0;
    return sp->pu_Npm;
}

double owt_soil_curve_Npm(const struct owt_soil_spring *sp, double y_m, double *kt_Npm2)
{
    double kt;
    double p = curve_pos(sp, fabs(y_m), &kt);
    if (kt_Npm2)
        *kt_Npm2 = kt;
    return y_m < 0.0 ? -p : p;
}

static const char *const kind_names[] = {"soft_clay", "sand", "stiff_clay", NULL};

/* Depths inside (a, b) at which p_u (or A) of layer L has a kink, ascending, at most 3. */
static size_t kinks(const struct owt_soil_layer *L, double D, double a, double b, double *x)
{
    double c[3];
    size_t nc = 0, n = 0;
    if (L->kind == OWT_SOIL_SAND) {
        double c1, c2, c3;
        sand_coefs(L->phi_rad, &c1, &c2, &c3);
        if (c1 > 0.0)
            c[nc++] = (c3 - c2) * D / c1; /* wedge = flow */
        if (!L->cyclic)
            c[nc++] = 2.625 * D; /* A = 3 - 0.8 X/D reaches 0.9 */
    } else {
        double s = L->gamma_eff_Npm3 + L->J_ratio * L->cu_Pa / D;
        if (s > 0.0)
            c[nc++] = 6.0 * L->cu_Pa / s; /* Matlock X_r */
    }
    for (size_t i = 0; i < nc; i++)
        if (c[i] > a + 1e-9 && c[i] < b - 1e-9)
            x[n++] = c[i];
    for (size_t i = 1; i < n; i++) /* insertion sort of <= 2 items */
        for (size_t j = i; j > 0 && x[j] < x[j - 1]; j--) {
            double t = x[j];
            x[j] = x[j - 1];
            x[j - 1] = t;
        }
    return n;
}

double owt_soil_set_damping_ratio(struct owt_soil *s, double damping_ratio)
{
    const double old = s->p.damping_ratio;
    s->p.damping_ratio = damping_ratio;
    return old;
}

int owt_soil_init(const struct owt_soil_params *p, struct owt_soil *s, struct owt_diag *d)
{
    memset(s, 0, sizeof *s);
    if (!(p->diameter_m > 0.0) || !(p->embed_length_m > 0.0) || !(p->damping_ratio >= 0.0) ||
        p->elements_count == 0)
        return owt_diag_set(d, OWT_E_RANGE, "soil", 0,
                            "diameter, embedded length and element count must be positive");
    if (p->n_layers == 0 || p->n_layers > OWT_SOIL_MAX_LAYERS)
        return owt_diag_set(d, OWT_E_CONFIG, "soil", 0, "need 1..%d layers", OWT_SOIL_MAX_LAYERS);
    const double L = p->embed_length_m, D = p->diameter_m;
    const double h = L / (double)p->elements_count;
    double prev = 0.0;
    s->p = *p;
    for (size_t li = 0; li < p->n_layers; li++) {
        const struct owt_soil_layer *ly = &p->layers[li];
        if (fabs(ly->top_m - prev) > 1e-9 || !(ly->bottom_m > ly->top_m))
            return owt_diag_set(d, OWT_E_CONFIG, "soil", 0,
                                "layer %zu: top %.6g m must equal the previous bottom %.6g m "
                                "and be above its bottom %.6g m",
                                li, ly->top_m, prev, ly->bottom_m);
        if (ly->cyclic && ly->kind != OWT_SOIL_SAND)
            return owt_diag_set(d, OWT_E_UNSUPPORTED, "soil", 0,
                                "layer %zu: cyclic curves are implemented for sand only", li);
        struct owt_soil_spring probe;
        if (owt_soil_spring_at(ly, ly->top_m, D, L, &probe) < 0)
            return owt_diag_set(d, OWT_E_RANGE, "soil", 0, "layer %zu (%s): parameter out of range",
                                li, kind_names[ly->kind]);
        prev = ly->bottom_m;
        if (ly->top_m >= L)
            break;
        double a = ly->top_m, b = ly->bottom_m < L ? ly->bottom_m : L;
        double cut[5];
        size_t nk = kinks(ly, D, a, b, cut + 1);
        cut[0] = a;
        cut[nk + 1] = b;
        for (size_t si = 0; si <= nk; si++) {
            double x0 = cut[si], x1 = cut[si + 1];
            size_t ne = (size_t)ceil((x1 - x0) / h - 1e-9);
            if (ne == 0)
                ne = 1;
            double he = (x1 - x0) / (double)ne;
            for (size_t e = 0; e < ne; e++) {
                double xm = x0 + ((double)e + 0.5) * he;
                for (int g = 0; g < OWT_SOIL_GAUSS_PER_ELEMENT; g++) {
                    if (s->n_springs >= OWT_SOIL_MAX_SPRINGS)
                        return owt_diag_set(d, OWT_E_RANGE, "soil", 0,
                                            "more than %d springs: lower elements_count",
                                            OWT_SOIL_MAX_SPRINGS);
                    struct owt_soil_spring *sp = &s->spring[s->n_springs++];
                    owt_soil_spring_at(ly, xm + 0.5 * he * gl4_x[g], D, L, sp);
                    sp->weight_m = 0.5 * he * gl4_w[g];
                }
            }
        }
    }
    if (prev < L - 1e-9)
        return owt_diag_set(d, OWT_E_CONFIG, "soil", 0,
                            "layers end at %.6g m, above the pile tip at %.6g m", prev, L);
    /* all-clay fast path of owt_soil_genforce: while every spring is on its initial line the
     * pile reaction is -K_lin q - c K_lin qd with the 4x4 K_lin = sum w B^T kini B */
    s->all_clay = s->n_springs > 0;
    memset(s->klin, 0, sizeof s->klin);
    for (size_t i = 0; i < s->n_springs; i++) {
        const struct owt_soil_spring *sp = &s->spring[i];
        const double z = sp->z_m, k = sp->weight_m * sp->kini_Npm2;
        if (sp->kind == OWT_SOIL_SAND || !(sp->ycap_m > 0.0))
            s->all_clay = 0;
        s->ycap2_m2[i] = sp->ycap_m * sp->ycap_m;
        /* x: u = q9 + z q11, y: u = q10 - z q12 */
        s->klin[0 * 4 + 0] += k, s->klin[0 * 4 + 2] += k * z;
        s->klin[2 * 4 + 0] += k * z, s->klin[2 * 4 + 2] += k * z * z;
        s->klin[1 * 4 + 1] += k, s->klin[1 * 4 + 3] -= k * z;
        s->klin[3 * 4 + 1] -= k * z, s->klin[3 * 4 + 3] += k * z * z;
    }
    for (size_t i = 0; i < s->n_springs; i++) {
        const double z = s->spring[i].z_m;
        if (i == 0 || z < s->lin_z_m[0])
            s->lin_z_m[0] = z;
        if (i == 0 || z > s->lin_z_m[1])
            s->lin_z_m[1] = z;
        if (i == 0 || s->ycap2_m2[i] < s->lin_ycap2_min_m2)
            s->lin_ycap2_min_m2 = s->ycap2_m2[i];
    }
    return 0;
}

/* Reaction vector per unit length and local 2x2 tangent at displacement (ux, uy). */
static void local(const struct owt_soil_spring *sp, double ux, double uy, double *fx, double *fy,
                  double *kxx, double *kxy, double *kyy)
{
    const double r2 = ux * ux + uy * uy;
    if (sp->kind != OWT_SOIL_SAND && r2 <= sp->ycap_m * sp->ycap_m) {
        /* clay on its initial line p = kini y: force and tangent are linear and isotropic
         * (the general form below reduces to this; no square root, no division) */
        *fx = -sp->kini_Npm2 * ux;
        *fy = -sp->kini_Npm2 * uy;
        *kxx = *kyy = sp->kini_Npm2;
        *kxy = 0.0;
        return;
    }
    double r = sqrt(r2), kt, p = curve_pos(sp, r, &kt); /* |u| << 1e150: no overflow */
    if (r > 0.0) {
        double ex = ux / r, ey = uy / r, sec = p / r;
        *fx = -p * ex;
        *fy = -p * ey;
        /* d(p(r) e)/du = kt e e^T + (p/r)(I - e e^T) */
        *kxx = kt * ex * ex + sec * (1.0 - ex * ex);
        *kxy = (kt - sec) * ex * ey;
        *kyy = kt * ey * ey + sec * (1.0 - ey * ey);
    } else {
        *fx = *fy = 0.0;
        *kxx = *kyy = kt;
        *kxy = 0.0;
    }
}

/* Every clay spring on its initial line, decided from the pile's two ends: 1 when the
 * displacement there, with a bound on the rounding of every spring's |u|^2 (64 eps of the
 * largest term), stays below the smallest ycap^2 (the loop over the springs would find each
 * on its line); -1: undecided (the loop decides). */
static int all_linear(const struct owt_soil *s, const double *q)
{
    const double z0 = s->lin_z_m[0], z1 = s->lin_z_m[1];
    const double zm = fmax(fabs(z0), fabs(z1));
    const double x0 = q[0] + z0 * q[2], y0 = q[1] - z0 * q[3];
    const double x1 = q[0] + z1 * q[2], y1 = q[1] - z1 * q[3];
    const double bx = fabs(q[0]) + zm * fabs(q[2]), by = fabs(q[1]) + zm * fabs(q[3]);
    const double r2 = fmax(x0 * x0 + y0 * y0, x1 * x1 + y1 * y1);
    return r2 + 64.0 * DBL_EPSILON * (bx * bx + by * by) <= s->lin_ycap2_min_m2 ? 1 : -1;
}

void owt_soil_genforce(const struct owt_soil *s, const double *q, const double *qdot,
                       double omega1_radps, double *Q)
{
    const double cfac =
        (qdot && omega1_radps > 0.0) ? 2.0 * s->p.damping_ratio / omega1_radps : 0.0;
    const int damped = qdot && cfac > 0.0; /* cfac is 0 without qdot */
    if (s->all_clay) {
        int lin = all_linear(s, q);
        for (size_t i = 0; i < s->n_springs && lin < 0; i++) {
            const double z = s->spring[i].z_m, ux = q[0] + z * q[2], uy = q[1] - z * q[3];
            lin = ux * ux + uy * uy <= s->ycap2_m2[i] ? -1 : 0;
        }
        if (lin) {
            for (int r = 0; r < 4; r++) {
                const double *k = &s->klin[r * 4];
                double v = k[0] * q[0] + k[1] * q[1] + k[2] * q[2] + k[3] * q[3];
                if (damped)
                    v += cfac * (k[0] * qdot[0] + k[1] * qdot[1] + k[2] * qdot[2] + k[3] * qdot[3]);
                Q[r] = -v;
            }
            return;
        }
    }
    double q9 = 0, q10 = 0, q11 = 0, q12 = 0;
    for (size_t i = 0; i < s->n_springs; i++) {
        const struct owt_soil_spring *sp = &s->spring[i];
        const double z = sp->z_m;
        double fx, fy, kxx, kxy, kyy;
        local(sp, q[0] + z * q[2], q[1] - z * q[3], &fx, &fy, &kxx, &kxy, &kyy);
        if (damped) {
            double vx = qdot[0] + z * qdot[2], vy = qdot[1] - z * qdot[3];
            fx -= cfac * (kxx * vx + kxy * vy);
            fy -= cfac * (kxy * vx + kyy * vy);
        }
        const double w = sp->weight_m;
        q9 += w * fx;
        q11 += w * fx * z;
        q10 += w * fy;
        q12 -= w * fy * z;
    }
    Q[OWT_SOIL_Q9] = q9;
    Q[OWT_SOIL_Q10] = q10;
    Q[OWT_SOIL_Q11] = q11;
    Q[OWT_SOIL_Q12] = q12;
}

void owt_soil_tangent(const struct owt_soil *s, const double *q, double omega1_radps, double *K,
                      double *C)
{
    double k[16] = {0};
    for (size_t i = 0; i < s->n_springs; i++) {
        const struct owt_soil_spring *sp = &s->spring[i];
        const double z = sp->z_m, w = sp->weight_m;
        double fx, fy, kxx, kxy, kyy;
        local(sp, q[0] + z * q[2], q[1] - z * q[3], &fx, &fy, &kxx, &kxy, &kyy);
        /* u = B q with B = [[1, 0, z, 0], [0, 1, 0, -z]]; K += w B^T k B */
        const double b[2][4] = {{1.0, 0.0, z, 0.0}, {0.0, 1.0, 0.0, -z}};
        const double kl[2][2] = {{kxx, kxy}, {kxy, kyy}};
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 4; c++) {
                double acc = 0.0;
                for (int a = 0; a < 2; a++)
                    for (int bb = 0; bb < 2; bb++)
                        acc += b[a][r] * kl[a][bb] * b[bb][c];
                k[r * 4 + c] += w * acc;
            }
    }
    const double cfac = omega1_radps > 0.0 ? 2.0 * s->p.damping_ratio / omega1_radps : 0.0;
    for (int i = 0; i < 16; i++) {
        K[i] = k[i];
        if (C)
            C[i] = cfac * k[i];
    }
}

void owt_soil_output(const struct owt_soil *s, const double *q, const double *qdot,
                     double omega1_radps, struct owt_soil_out *out)
{
    double Q[4];
    const double L = s->p.embed_length_m;
    owt_soil_genforce(s, q, qdot, omega1_radps, Q);
    out->force_x_N = Q[OWT_SOIL_Q9];
    out->force_y_N = Q[OWT_SOIL_Q10];
    /* M = sum (z - L) e_z x f: about x: (L - z) f_y, about y: (z - L) f_x */
    out->moment_x_Nm = L * Q[OWT_SOIL_Q10] + Q[OWT_SOIL_Q12];
    out->moment_y_Nm = Q[OWT_SOIL_Q11] - L * Q[OWT_SOIL_Q9];
    out->disp_x_m = q[0] + L * q[2];
    out->disp_y_m = q[1] - L * q[3];
    out->p_top_Npm = 0.0;
    size_t top = 0;
    for (size_t i = 1; i < s->n_springs; i++)
        if (s->spring[i].depth_m < s->spring[top].depth_m)
            top = i;
    if (s->n_springs) {
        const struct owt_soil_spring *sp = &s->spring[top];
        double kt;
        out->p_top_Npm = curve_pos(sp, hypot(q[0] + sp->z_m * q[2], q[1] - sp->z_m * q[3]), &kt);
    }
}

/* ---- configuration ---- */

static const char *const soil_loads[] = {"static", "cyclic", NULL};
#define T_ struct owt_soil_layer
static const struct owt_cfg_field layer_fields[] = {
    OWT_CFG_ENUM_REQ(T_, "kind", kind, kind_names),
    OWT_CFG_NUM_REQ(T_, "top_m", top_m, 0, 1e4),
    OWT_CFG_NUM_REQ(T_, "bottom_m", bottom_m, 0, 1e4),
    OWT_CFG_NUM_REQ(T_, "gamma_eff_Npm3", gamma_eff_Npm3, 0, 3e4),
    OWT_CFG_ENUM(T_, "loading", cyclic, soil_loads, 0), /* cyclic: index 1 */
};
static const struct owt_cfg_field sand_fields[] = {
    OWT_CFG_SCALED_REQ(T_, "friction_angle_deg", phi_rad, 1, 60, DEG2RAD),
    OWT_CFG_NUM_REQ(T_, "k_Npm3", k_Npm3, 1, 1e9),
};
static const struct owt_cfg_field clay_fields[] = {
    OWT_CFG_NUM_REQ(T_, "cu_Pa", cu_Pa, 1, 1e7),
    OWT_CFG_NUM_REQ(T_, "eps50_ratio", eps50_ratio, 1e-5, 0.5),
    OWT_CFG_NUM(T_, "J_ratio", J_ratio, 0, 10, 0.5),
    OWT_CFG_NUM(T_, "epy_cu_ratio", epy_cu_ratio, 1, 1e5, OWT_SOIL_EPY_CU_RATIO_DEFAULT),
};
#undef T_

static int layer_from_cfg(const struct owt_cfg_node *n, struct owt_soil_layer *ly,
                          struct owt_diag *d)
{
    memset(ly, 0, sizeof *ly);
    if (owt_cfg_kind(n) != OWT_CFG_MAP)
        return owt_cfg_error(n, d, "soil layer must be a mapping");
    int rc = owt_cfg_read_fields(n, OWT_CFG_TABLE(layer_fields), ly, d);
    if (rc)
        return rc;
    if (ly->kind == OWT_SOIL_SAND) {
        if ((rc = owt_cfg_read_fields(n, OWT_CFG_TABLE(sand_fields), ly, d)))
            return rc;
    } else {
        if ((rc = owt_cfg_read_fields(n, OWT_CFG_TABLE(clay_fields), ly, d)))
            return rc;
        if (ly->cyclic)
            return owt_cfg_error(n, d, "cyclic loading is implemented for sand layers only");
    }
    if (!(ly->bottom_m > ly->top_m))
        return owt_cfg_error(n, d, "bottom_m (%g) must be below top_m (%g)", ly->bottom_m,
                             ly->top_m);
    return 0;
}

#define T_ struct owt_soil_params
/* at most OWT_SOIL_MAX_SPRINGS springs, OWT_SOIL_GAUSS_PER_ELEMENT each */
#define MAX_ELEMENTS_ 64
_Static_assert(MAX_ELEMENTS_ *OWT_SOIL_GAUSS_PER_ELEMENT == OWT_SOIL_MAX_SPRINGS, "soil elements");
static const struct owt_cfg_field soil_fields[] = {
    OWT_CFG_NUM(T_, "damping_ratio", damping_ratio, 0.0, 1.0, 0.0),
    OWT_CFG_NUM(T_, "elements_count", elements_count, 1, MAX_ELEMENTS_, 12),
};
#undef MAX_ELEMENTS_
#undef T_

int owt_soil_params_from_cfg(const struct owt_cfg_node *node, double diameter_m,
                             double embed_length_m, struct owt_soil_params *p, struct owt_diag *d)
{
    int rc;
    owt_soil_params_default(p);
    p->diameter_m = diameter_m;
    p->embed_length_m = embed_length_m;
    if (!node || owt_cfg_kind(node) != OWT_CFG_MAP)
        return owt_diag_set(d, OWT_E_CONFIG, node ? owt_cfg_file(node) : "soil",
                            node ? owt_cfg_line(node) : 0, "soil section must be a mapping");
    if ((rc = owt_cfg_read_fields(node, OWT_CFG_TABLE(soil_fields), p, d)) < 0)
        return rc;
    const struct owt_cfg_node *layers = owt_cfg_child(node, "layers");
    if (!layers || owt_cfg_kind(layers) != OWT_CFG_SEQ || owt_cfg_len(layers) == 0)
        return owt_cfg_error(layers ? layers : node, d, "'layers' must be a non-empty sequence");
    if (owt_cfg_len(layers) > OWT_SOIL_MAX_LAYERS)
        return owt_cfg_error(layers, d, "at most %d layers", OWT_SOIL_MAX_LAYERS);
    p->n_layers = owt_cfg_len(layers);
    double prev = 0.0;
    for (size_t i = 0; i < p->n_layers; i++) {
        const struct owt_cfg_node *ln = owt_cfg_item(layers, i);
        if ((rc = layer_from_cfg(ln, &p->layers[i], d)) < 0)
            return rc;
        if (fabs(p->layers[i].top_m - prev) > 1e-9)
            return owt_cfg_error(ln, d, "layer top_m %g must equal the previous bottom %g",
                                 p->layers[i].top_m, prev);
        prev = p->layers[i].bottom_m;
    }
    if (prev < embed_length_m - 1e-9)
        return owt_cfg_error(layers, d,
                             "layers end at %g m, above the pile tip (%g m below mudline)", prev,
                             embed_length_m);
    return 0;
}
