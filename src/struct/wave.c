/* wave.c: linear waves, JONSWAP seas and Morison loads on the monopile (owt/wave.h).
 *
 * Owns the dispersion solver, the component set of a sea state (regular or irregular, seeded),
 * water kinematics with the stretching rule above MSL, Morison's equation and its Gauss
 * integral against caller shape functions. Choices: docs/model-soil-waves.md. */
#include "owt/wave.h"

#include <math.h>
#include <string.h>

#include "owt/cfg.h"

#define PI 3.14159265358979323846

static void depth_consts(struct owt_wave *w);

void owt_wave_params_default(struct owt_wave_params *p)
{
    memset(p, 0, sizeof *p);
    p->kind = OWT_WAVE_REGULAR;
    p->stretch = OWT_WAVE_WHEELER;
    p->depth_m = 34.0;
    p->g_mps2 = 9.80665;
    p->rho_kgpm3 = 1025.0;
    p->cm_coef = 1.0;
    p->cd_coef = 0.6;
    p->x_m = 0.0;
    p->height_m = 4.0;
    p->period_s = 12.0;
    p->hs_m = 4.0;
    p->tp_s = 12.0;
    p->gamma_ratio = 3.3;
    p->f_min_Hz = 0.02;
    p->f_max_Hz = 0.5;
    p->components_count = 200;
    p->seed = 1;
    p->gauss_count = 24;
}

uint64_t owt_wave_splitmix64(uint64_t *state)
{
    /* Steele, Lea & Flood (2014), splitmix64 as in Vigna's reference code */
    uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/* Uniform in [0, 1) with 53 random bits. */
static double uniform01(uint64_t *state)
{
    return (double)(owt_wave_splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);
}

double owt_wave_number_radpm(double omega_radps, double depth_m, double g_mps2)
{
    if (!(omega_radps > 0.0) || !(depth_m > 0.0) || !(g_mps2 > 0.0))
        return 0.0;
    const double k_deep = omega_radps * omega_radps / g_mps2;
    /* Eckart (1951): k ~ k_deep / sqrt(tanh(k_deep d)), within ~5 % everywhere */
    double k = k_deep / sqrt(tanh(k_deep * depth_m));
    for (int it = 0; it < 50; it++) {
        /* f(k) = k tanh(kd) - k_deep, f' = tanh(kd) + kd sech^2(kd) (monotone, convex) */
        const double t = tanh(k * depth_m);
        const double f = k * t - k_deep;
        const double fp = t + k * depth_m * (1.0 - t * t);
        const double dk = f / fp;
        k -= dk;
        if (fabs(dk) <= 1e-16 * k)
            break;
    }
    return k;
}

double owt_wave_jonswap_m2pHz(double f_Hz, double hs_m, double tp_s, double gamma_ratio)
{
    if (!(f_Hz > 0.0) || !(tp_s > 0.0))
        return 0.0;
    /* DNV-RP-C205 (2010) eq 3.5.5: Pierson-Moskowitz times gamma^r, A_gamma = 1-0.287 ln gamma;
     * written in f (S(f) = 2 pi S(omega)) */
    const double fp = 1.0 / tp_s;
    const double sigma = f_Hz <= fp ? 0.07 : 0.09;
    const double x = fp / f_Hz;
    const double x4 = x * x * x * x;
    const double spm = 5.0 / 16.0 * hs_m * hs_m * x4 / f_Hz * exp(-1.25 * x4);
    const double dr = (f_Hz - fp) / (sigma * fp);
    const double r = exp(-0.5 * dr * dr);
    return (1.0 - 0.287 * log(gamma_ratio)) * spm * pow(gamma_ratio, r);
}

/* Gauss-Legendre nodes and weights on [-1, 1], n >= 2, by Newton on P_n from the
 * cos(pi (i + 3/4)/(n + 1/2)) guess (as Numerical Recipes' gauleg). */
static void gauss_legendre(size_t n, double *x, double *w)
{
    for (size_t i = 0; i < (n + 1) / 2; i++) {
        double z = cos(PI * ((double)i + 0.75) / ((double)n + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; it++) {
            double p0 = 1.0, p1 = z;
            for (size_t j = 2; j <= n; j++) {
                double p2 = ((2.0 * (double)j - 1.0) * z * p1 - ((double)j - 1.0) * p0) / (double)j;
                p0 = p1;
                p1 = p2;
            }
            dp = (double)n * (z * p1 - p0) / (z * z - 1.0);
            double dz = p1 / dp;
            z -= dz;
            if (fabs(dz) < 1e-16)
                break;
        }
        x[i] = -z;
        x[n - 1 - i] = z;
        w[i] = w[n - 1 - i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    if (n % 2 == 1)
        x[n / 2] = 0.0;
}

int owt_wave_init(const struct owt_wave_params *p, struct owt_wave *w, struct owt_diag *d)
{
    memset(w, 0, sizeof *w);
    if (!(p->depth_m > 0.0) || !(p->g_mps2 > 0.0) || !(p->rho_kgpm3 > 0.0) ||
        !(p->cm_coef >= 0.0) || !(p->cd_coef >= 0.0))
        return owt_diag_set(d, OWT_E_RANGE, "waves", 0, "depth, g and rho must be positive");
    if (p->gauss_count < 2 || p->gauss_count > OWT_WAVE_MAX_GAUSS)
        return owt_diag_set(d, OWT_E_RANGE, "waves", 0, "gauss_count must be 2..%d",
                            OWT_WAVE_MAX_GAUSS);
    w->p = *p;
    gauss_legendre(p->gauss_count, w->gauss_x, w->gauss_w);
    switch (p->kind) {
    case OWT_WAVE_NONE:
        w->n = 0;
        return 0;
    case OWT_WAVE_REGULAR:
        if (!(p->period_s > 0.0) || !(p->height_m >= 0.0))
            return owt_diag_set(d, OWT_E_RANGE, "waves", 0,
                                "regular wave: period > 0, height >= 0");
        w->n = 1;
        w->amp_m[0] = 0.5 * p->height_m;
        w->omega_radps[0] = 2.0 * PI / p->period_s;
        w->k_radpm[0] = owt_wave_number_radpm(w->omega_radps[0], p->depth_m, p->g_mps2);
        w->phase_rad[0] = w->k_radpm[0] * p->x_m;
        depth_consts(w);
        return 0;
    case OWT_WAVE_JONSWAP: {
        if (!(p->hs_m >= 0.0) || !(p->tp_s > 0.0) || !(p->gamma_ratio >= 1.0) ||
            !(p->f_min_Hz > 0.0) || !(p->f_max_Hz > p->f_min_Hz) || p->components_count == 0 ||
            p->components_count > OWT_WAVE_MAX_COMPONENTS)
            return owt_diag_set(d, OWT_E_RANGE, "waves", 0,
                                "JONSWAP: need hs >= 0, tp > 0, gamma >= 1, 0 < f_min < f_max, "
                                "1..%d components",
                                OWT_WAVE_MAX_COMPONENTS);
        const size_t n = p->components_count;
        const double df = (p->f_max_Hz - p->f_min_Hz) / (double)n;
        uint64_t st = p->seed;
        for (size_t i = 0; i < n; i++) {
            /* one frequency drawn uniformly inside each bin (avoids the 1/df repeat period of
             * equal spacing), then a uniform phase; the draw order is fixed */
            const double f = p->f_min_Hz + ((double)i + uniform01(&st)) * df;
            const double ph = 2.0 * PI * uniform01(&st);
            w->omega_radps[i] = 2.0 * PI * f;
            w->amp_m[i] =
                sqrt(2.0 * owt_wave_jonswap_m2pHz(f, p->hs_m, p->tp_s, p->gamma_ratio) * df);
            w->k_radpm[i] = owt_wave_number_radpm(w->omega_radps[i], p->depth_m, p->g_mps2);
            w->phase_rad[i] = w->k_radpm[i] * p->x_m + ph;
        }
        w->n = n;
        depth_consts(w);
        return 0;
    }
    }
    return owt_diag_set(d, OWT_E_CONFIG, "waves", 0, "unknown wave kind %d", (int)p->kind);
}

/* cos/sin of theta_i = phase_i - omega_i t, and eta. */
static double phases(const struct owt_wave *w, double t_s, double *c, double *s)
{
    double eta = 0.0;
    for (size_t i = 0; i < w->n; i++) {
        const double th = w->phase_rad[i] - w->omega_radps[i] * t_s;
        c[i] = cos(th);
        s[i] = sin(th);
        eta += w->amp_m[i] * c[i];
    }
    return eta;
}

double owt_wave_elevation(const struct owt_wave *w, double t_s)
{
    double eta = 0.0;
    for (size_t i = 0; i < w->n; i++)
        eta += w->amp_m[i] * cos(w->phase_rad[i] - w->omega_radps[i] * t_s);
    return eta;
}

/* Kinematics at z (from MSL) given phases and eta; 1 (and zeros) outside the water column.
 * Ftab: the depth factors F_i at this point when tabulated (Wheeler Gauss nodes), or NULL. */
static int kin(const struct owt_wave *w, const double *c, const double *s, double eta, double z,
               const double *Ftab, double *u, double *a)
{
    const double d = w->p.depth_m;
    *u = *a = 0.0;
    if (w->p.stretch == OWT_WAVE_MEAN)
        eta = 0.0; /* linear kinematics up to the mean surface only */
    if (z > eta || z < -d || !(d + eta > 0.0))
        return 1;
    /* Wheeler (1970): map [-d, eta] onto [-d, 0]; constant: clamp to MSL above it */
    double zs = w->p.stretch == OWT_WAVE_CONSTANT ? (z > 0.0 ? 0.0 : z) : (z - eta) * d / (d + eta);
    const double sd = zs + d; /* height above the bed, in [0, d] */
    double uu = 0.0, aa = 0.0;
    if (Ftab) {
        for (size_t i = 0; i < w->n; i++) {
            const double om = w->omega_radps[i], v = w->amp_m[i] * om * Ftab[i];
            uu += v * c[i];
            aa += v * om * s[i];
        }
        *u = uu;
        *a = aa;
        return 0;
    }
    for (size_t i = 0; i < w->n; i++) {
        const double k = w->k_radpm[i], om = w->omega_radps[i];
        /* cosh(k s)/sinh(k d) without overflow: (E + e^{-2kd}/E) / (1 - e^{-2kd}) with
         * E = e^{k(s-d)} <= 1 (e^{-2kd}/E = e^{-k(s+d)} <= E, so E = 0 means F = 0) */
        const double E = exp(k * (sd - d));
        const double F = E > 0.0 ? (E + w->e2kd[i] / E) * w->inv_den[i] : 0.0;
        const double v = w->amp_m[i] * om * F;
        uu += v * c[i];
        aa += v * om * s[i];
    }
    *u = uu;
    *a = aa;
    return 0;
}

int owt_wave_kinematics(const struct owt_wave *w, double t_s, double z_msl_m, double *u_mps,
                        double *a_mps2)
{
    double c[OWT_WAVE_MAX_COMPONENTS], s[OWT_WAVE_MAX_COMPONENTS];
    double eta = phases(w, t_s, c, s);
    return kin(w, c, s, eta, z_msl_m, NULL, u_mps, a_mps2);
}

/* Per-component depth constants of the kinematics (after k is known). With Wheeler
 * stretching the Gauss nodes of [-d, eta] map to the fixed stretched heights
 * d (1 + x_g) / 2 above the bed whatever eta is, so the depth factors there are tabulated
 * (no exp() per node and component in the load integral). */
static void depth_consts(struct owt_wave *w)
{
    const double d = w->p.depth_m;
    for (size_t i = 0; i < w->n; i++) {
        const double x = 2.0 * w->k_radpm[i] * d;
        w->e2kd[i] = exp(-x);
        w->inv_den[i] = 1.0 / -expm1(-x);
    }
    for (size_t g = 0; g < w->p.gauss_count; g++) {
        const double sd = 0.5 * d * (1.0 + w->gauss_x[g]);
        for (size_t i = 0; i < w->n; i++) {
            const double E = exp(w->k_radpm[i] * (sd - d));
            w->wheeler_F[g * w->n + i] = E > 0.0 ? (E + w->e2kd[i] / E) * w->inv_den[i] : 0.0;
        }
    }
}

static double morison(const struct owt_wave *w, double u, double a, double D)
{
    /* eq (18): inertia rho C_M pi D^2/4 a + drag rho/2 C_D D u|u| */
    return w->p.rho_kgpm3 *
           (w->p.cm_coef * 0.25 * PI * D * D * a + 0.5 * w->p.cd_coef * D * u * fabs(u));
}

double owt_wave_morison_Npm(const struct owt_wave *w, double t_s, double z_msl_m, double diameter_m)
{
    double u, a;
    if (owt_wave_kinematics(w, t_s, z_msl_m, &u, &a))
        return 0.0;
    return morison(w, u, a, diameter_m);
}

/* Gauss sum over [z0, z1] added into out (tab: the span is [-d, eta] with Wheeler). */
static void integrate_span(const struct owt_wave *w, const double *c, const double *s, double eta,
                           double z0, double z1, double D, owt_wave_shape_fn psi, void *ctx,
                           size_t ns, int tab, double *out)
{
    const double half = 0.5 * (z1 - z0), mid = 0.5 * (z1 + z0);
    double ps[OWT_WAVE_MAX_SHAPES];
    for (size_t g = 0; g < w->p.gauss_count; g++) {
        const double z = mid + half * w->gauss_x[g];
        double u, a;
        kin(w, c, s, eta, z, tab ? &w->wheeler_F[g * w->n] : NULL, &u, &a);
        const double f = morison(w, u, a, D) * half * w->gauss_w[g];
        if (psi) {
            psi(z, ctx, ps);
            for (size_t j = 0; j < ns; j++)
                out[j] += f * ps[j];
        } else {
            out[0] += f;
        }
    }
}

int owt_wave_integrate(const struct owt_wave *w, double t_s, double diameter_m,
                       owt_wave_shape_fn psi, void *ctx, size_t n_shapes, double *out)
{
    if (n_shapes == 0 || n_shapes > OWT_WAVE_MAX_SHAPES || (!psi && n_shapes != 1))
        return OWT_E_RANGE;
    for (size_t j = 0; j < n_shapes; j++)
        out[j] = 0.0;
    if (w->n == 0)
        return 0;
    double c[OWT_WAVE_MAX_COMPONENTS], s[OWT_WAVE_MAX_COMPONENTS];
    const double eta = phases(w, t_s, c, s), d = w->p.depth_m;
    if (w->p.stretch == OWT_WAVE_MEAN) {
        /* [-d, 0]: the Gauss nodes sit at the tabulated heights d (1 + x_g)/2 above the bed */
        integrate_span(w, c, s, 0.0, -d, 0.0, diameter_m, psi, ctx, n_shapes, 1, out);
        return 0;
    }
    if (!(d + eta > 0.0))
        return 0;
    if (w->p.stretch == OWT_WAVE_CONSTANT && eta > 0.0) {
        /* the extrapolated kinematics have a kink at MSL: integrate the two sides apart */
        integrate_span(w, c, s, eta, -d, 0.0, diameter_m, psi, ctx, n_shapes, 0, out);
        integrate_span(w, c, s, eta, 0.0, eta, diameter_m, psi, ctx, n_shapes, 0, out);
    } else {
        integrate_span(w, c, s, eta, -d, eta, diameter_m, psi, ctx, n_shapes,
                       w->p.stretch == OWT_WAVE_WHEELER, out);
    }
    return 0;
}

size_t owt_wave_fixed_nodes(const struct owt_wave *w, double *z_msl_m)
{
    if (w->n == 0 || w->p.stretch != OWT_WAVE_MEAN)
        return 0;
    /* the nodes of integrate_span over [-d, 0], computed as it does */
    const double d = w->p.depth_m, z0 = -d, z1 = 0.0;
    const double half = 0.5 * (z1 - z0), mid = 0.5 * (z1 + z0);
    for (size_t g = 0; g < w->p.gauss_count; g++) {
        z_msl_m[g] = mid + half * w->gauss_x[g];
        if (!(z_msl_m[g] > -d && z_msl_m[g] < 0.0))
            return 0;
    }
    return w->p.gauss_count;
}

int owt_wave_integrate_fixed(const struct owt_wave *w, double t_s, double diameter_m,
                             const double *psi_nodes, size_t n_shapes, double *out, double *eta_m)
{
    if (n_shapes == 0 || n_shapes > OWT_WAVE_MAX_SHAPES || !psi_nodes ||
        w->p.stretch != OWT_WAVE_MEAN)
        return OWT_E_RANGE;
    for (size_t j = 0; j < n_shapes; j++)
        out[j] = 0.0;
    *eta_m = 0.0;
    if (w->n == 0)
        return 0;
    double c[OWT_WAVE_MAX_COMPONENTS], s[OWT_WAVE_MAX_COMPONENTS];
    *eta_m = phases(w, t_s, c, s);
    /* integrate_span over [-d, 0] with the tabulated depth factors, term for term (the
     * nodes are inside the water column: kin's Ftab branch) */
    const double d = w->p.depth_m, z0 = -d, z1 = 0.0, half = 0.5 * (z1 - z0);
    for (size_t g = 0; g < w->p.gauss_count; g++) {
        const double *Ftab = &w->wheeler_F[g * w->n];
        double uu = 0.0, aa = 0.0;
        for (size_t i = 0; i < w->n; i++) {
            const double om = w->omega_radps[i], v = w->amp_m[i] * om * Ftab[i];
            uu += v * c[i];
            aa += v * om * s[i];
        }
        const double f = morison(w, uu, aa, diameter_m) * half * w->gauss_w[g];
        const double *ps = &psi_nodes[g * n_shapes];
        for (size_t j = 0; j < n_shapes; j++)
            out[j] += f * ps[j];
    }
    return 0;
}

int owt_wave_regular_moments(const struct owt_wave *w, const double *psi_nodes, size_t n_shapes,
                             double *P)
{
    if (w->n != 1 || w->p.stretch != OWT_WAVE_MEAN || n_shapes == 0 ||
        n_shapes > OWT_WAVE_MAX_SHAPES)
        return OWT_E_RANGE;
    const double d = w->p.depth_m, half = 0.5 * d;
    for (size_t j = 0; j < 2 * n_shapes; j++)
        P[j] = 0.0;
    for (size_t g = 0; g < w->p.gauss_count; g++) {
        const double F = w->wheeler_F[g], hw = half * w->gauss_w[g];
        for (size_t j = 0; j < n_shapes; j++) {
            P[j] += hw * F * psi_nodes[g * n_shapes + j];
            P[n_shapes + j] += hw * F * F * psi_nodes[g * n_shapes + j];
        }
    }
    return 0;
}

int owt_wave_integrate_regular(const struct owt_wave *w, double t_s, double diameter_m,
                               const double *P, size_t n_shapes, double *out, double *eta_m)
{
    if (w->n != 1 || w->p.stretch != OWT_WAVE_MEAN || n_shapes == 0 ||
        n_shapes > OWT_WAVE_MAX_SHAPES)
        return OWT_E_RANGE;
    double c, s;
    *eta_m = phases(w, t_s, &c, &s);
    /* u = v F c, a = v omega F s at every node (v = a_1 omega): Morison's two terms factor */
    const double D = diameter_m, om = w->omega_radps[0], v = w->amp_m[0] * om;
    const double fi = w->p.rho_kgpm3 * w->p.cm_coef * 0.25 * PI * D * D * v * om * s;
    const double fd = w->p.rho_kgpm3 * 0.5 * w->p.cd_coef * D * v * v * c * fabs(c);
    for (size_t j = 0; j < n_shapes; j++)
        out[j] = fi * P[j] + fd * P[n_shapes + j];
    return 0;
}

/* ---- configuration ---- */

static const char *const wave_kinds[] = {"none", "regular", "jonswap", NULL};
static const char *const wave_stretches[] = {"wheeler", "constant", "mean", NULL};
#define T_ struct owt_wave_params
static const struct owt_cfg_field wave_fields[] = {
    OWT_CFG_ENUM_KEEP(T_, "kind", kind, wave_kinds),
    OWT_CFG_ENUM_KEEP(T_, "stretching", stretch, wave_stretches),
    OWT_CFG_NUM_KEEP(T_, "depth_m", depth_m, 0.1, 1e4),
    OWT_CFG_NUM_KEEP(T_, "g_mps2", g_mps2, 1, 20),
    OWT_CFG_NUM_KEEP(T_, "rho_kgpm3", rho_kgpm3, 1, 2000),
    OWT_CFG_NUM_KEEP(T_, "cm_coef", cm_coef, 0, 10),
    OWT_CFG_NUM_KEEP(T_, "cd_coef", cd_coef, 0, 10),
    OWT_CFG_NUM_KEEP(T_, "x_m", x_m, -1e6, 1e6),
    OWT_CFG_NUM_KEEP(T_, "height_m", height_m, 0, 100),
    OWT_CFG_NUM_KEEP(T_, "period_s", period_s, 0.1, 1000),
    OWT_CFG_NUM_KEEP(T_, "hs_m", hs_m, 0, 100),
    OWT_CFG_NUM_KEEP(T_, "tp_s", tp_s, 0.1, 1000),
    OWT_CFG_NUM_KEEP(T_, "gamma_ratio", gamma_ratio, 1, 10),
    OWT_CFG_NUM_KEEP(T_, "f_min_Hz", f_min_Hz, 1e-4, 10),
    OWT_CFG_NUM_KEEP(T_, "f_max_Hz", f_max_Hz, 1e-4, 10),
    OWT_CFG_NUM_KEEP(T_, "components_count", components_count, 1, OWT_WAVE_MAX_COMPONENTS),
    OWT_CFG_NUM_KEEP(T_, "phase_seed", seed, 0, INT64_MAX),
    OWT_CFG_NUM_KEEP(T_, "gauss_count", gauss_count, 2, OWT_WAVE_MAX_GAUSS),
};
#undef T_

int owt_wave_params_from_cfg(const struct owt_cfg_node *node, struct owt_wave_params *p,
                             struct owt_diag *d)
{
    owt_wave_params_default(p);
    if (!node || owt_cfg_kind(node) != OWT_CFG_MAP)
        return owt_diag_set(d, OWT_E_CONFIG, node ? owt_cfg_file(node) : "waves",
                            node ? owt_cfg_line(node) : 0, "waves section must be a mapping");
    int rc = owt_cfg_read_fields(node, OWT_CFG_TABLE(wave_fields), p, d);
    if (rc)
        return rc;
    if (p->kind == OWT_WAVE_JONSWAP && !(p->f_max_Hz > p->f_min_Hz))
        return owt_cfg_error(node, d, "f_max_Hz (%g) must exceed f_min_Hz (%g)", p->f_max_Hz,
                             p->f_min_Hz);
    return 0;
}
