/* bem.c: blade-element momentum rotor (owt/aero.h).
 *
 * Induction is solved with Ning's single-equation residual in the inflow angle phi
 * (S. A. Ning, "A simple solution method for the blade element momentum equations with
 * guaranteed convergence", Wind Energy 17, 2014; the CCBlade formulation): for phi in
 * (0, pi/2] (windmill), else [-pi/4, 0) (propeller brake), else (pi/2, pi), with Prandtl
 * tip and hub loss and Buhl's high-induction correction, bracketed and solved with Brent's
 * method. Precone and the blade's prebend enter as a local cone angle (CCBlade): the
 * normal velocity is Vx cos(cone), loads are resolved back along the rotor axis.
 * docs/model-aero.md gives every choice and the accuracy against the IEA-22 steady states. */
#include "owt/aero.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aero_impl.h"
#include "owt/cfg.h"
#include "owt/wind.h"

#define NB 3 /* blades */

struct owt_aero {
    size_t n;            /* elements per blade */
    double *r_m;         /* along the coned pitch axis, from the rotor centre */
    double *w_m;         /* quadrature weights */
    double *chord_m, *twist_rad, *cone_rad, *rplane_m, *sigma_p;
    double *cos_cone, *sin_cone, *x_m; /* x_m: element offset along x (downwind) from the hub */
    double *pa_frac, *gj_Nm2;  /* pitch axis (fraction of chord from the LE), torsion stiffness */
    double *tors_rad[NB];       /* static elastic twist per element, nose-up positive */
    double *mom_Nmpm;           /* scratch (2n): pitching moment per length, section torque */
    double *vx_scr;             /* scratch (2n): inflow of one blade */
    int torsion_passes;         /* 0: rigid blade */
    struct aero_polar *pol; /* one blended polar per element */
    double *pol_pool;
    double phi_prev[NB][AERO_MAX_ELEM]; /* warm start */
    int have_prev;
    double rho_kgpm3, r_tip_m, r_hub_m, hub_height_m, overhang_x_m;
    int tip_loss, hub_loss;
    /* schedule */
    size_t ns;
    double *s_wind_mps, *s_pitch_rad, *s_omega_radps;
    /* generator law */
    double gen_rated_Nm, gen_k_Nms2;
    struct owt_wind *wind;
};

/* ---- polars ------------------------------------------------------------------------- */

static double polar_eval3(const struct aero_polar *p, double alpha_rad, double *cd, double *cm)
{
    /* wrap into [-pi, pi) as the tables span -180..180 deg */
    double a = alpha_rad;
    if (a < -M_PI || a >= M_PI)
        a -= 2.0 * M_PI * floor((a + M_PI) / (2.0 * M_PI));
    size_t lo = 0, hi = p->n - 1;
    if (a <= p->alpha_rad[0]) {
        *cd = p->cd[0];
        *cm = p->cm[0];
        return p->cl[0];
    }
    if (a >= p->alpha_rad[hi]) {
        *cd = p->cd[hi];
        *cm = p->cm[hi];
        return p->cl[hi];
    }
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (p->alpha_rad[mid] <= a)
            lo = mid;
        else
            hi = mid;
    }
    double f = (a - p->alpha_rad[lo]) / (p->alpha_rad[hi] - p->alpha_rad[lo]);
    *cd = p->cd[lo] + f * (p->cd[hi] - p->cd[lo]);
    *cm = p->cm[lo] + f * (p->cm[hi] - p->cm[lo]);
    return p->cl[lo] + f * (p->cl[hi] - p->cl[lo]);
}

static double polar_eval(const struct aero_polar *p, double alpha_rad, double *cd)
{
    double cm;
    return polar_eval3(p, alpha_rad, cd, &cm);
}

/* ---- Ning's residual ---------------------------------------------------------------- */

struct bem_ctx {
    double vx, vy;       /* normal and tangential inflow without induction, > 0 */
    double r_m, theta_rad, sigma_p, r_tip_m, r_hub_m;
    int tip_loss, hub_loss;
    const struct aero_polar *pol;
    /* results of the last evaluation */
    double a, ap, cn, ct;
};

static double bem_residual(struct bem_ctx *c, double phi)
{
    double s = sin(phi), co = cos(phi);
    double cd, cl = polar_eval(c->pol, phi - c->theta_rad, &cd);
    c->cn = cl * co + cd * s;
    c->ct = cl * s - cd * co;
    double as = fabs(s);
    double F = 1.0;
    if (c->tip_loss) {
        double f = 0.5 * NB * (c->r_tip_m - c->r_m) / (c->r_m * as);
        F *= 2.0 / M_PI * acos(exp(-f));
    }
    if (c->hub_loss) {
        double f = 0.5 * NB * (c->r_m - c->r_hub_m) / (c->r_hub_m * as);
        F *= 2.0 / M_PI * acos(exp(-f));
    }
    if (F < 1e-12)
        F = 1e-12;
    double k = c->sigma_p * c->cn / (4.0 * F * s * s);
    double kp = c->sigma_p * c->ct / (4.0 * F * s * co);
    double a;
    if (phi > 0.0) {
        if (k <= 2.0 / 3.0) {
            a = k / (1.0 + k);
        } else { /* Buhl (2005) high-induction correction, Ning's form */
            double g1 = 2.0 * F * k - (10.0 / 9.0 - F);
            double g2 = 2.0 * F * k - F * (4.0 / 3.0 - F);
            double g3 = 2.0 * F * k - (25.0 / 9.0 - 2.0 * F);
            if (g2 < 0.0)
                g2 = 0.0;
            if (fabs(g3) < 1e-6)
                a = 1.0 - 1.0 / (2.0 * sqrt(g2));
            else
                a = (g1 - sqrt(g2)) / g3;
        }
    } else {
        a = k > 1.0 ? k / (k - 1.0) : 0.0;
    }
    c->a = a;
    c->ap = kp / (1.0 - kp);
    double lambda_r = c->vy / c->vx;
    if (phi > 0.0)
        return s / (1.0 - a) - co / lambda_r * (1.0 - kp);
    return s * (1.0 - k) - co / lambda_r * (1.0 - kp);
}

/* Brent's method (R. P. Brent 1973, zeroin) on [xa, xb] with fa*fb <= 0. Returns 0 and
 * *root, or -1 after maxit iterations (never seen: the bracket halves at worst). */
static int brent(struct bem_ctx *c, double xa, double xb, double fa, double fb, double *root)
{
    const double xtol = 1e-10;
    double a = xa, b = xb, fc, cc, d, e;
    cc = a;
    fc = fa;
    d = e = b - a;
    for (int it = 0; it < 200; it++) {
        if ((fb > 0 && fc > 0) || (fb < 0 && fc < 0)) {
            cc = a;
            fc = fa;
            d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) {
            a = b;
            b = cc;
            cc = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        double tol = 2.0 * 2.2e-16 * fabs(b) + 0.5 * xtol;
        double m = 0.5 * (cc - b);
        if (fabs(m) <= tol || fb == 0.0) {
            *root = b;
            return 0;
        }
        if (fabs(e) >= tol && fabs(fa) > fabs(fb)) {
            double p, q, r, s = fb / fa;
            if (a == cc) {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                q = fa / fc;
                r = fb / fc;
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0));
                q = (q - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0)
                q = -q;
            else
                p = -p;
            if (2.0 * p < fmin(3.0 * m * q - fabs(tol * q), fabs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += fabs(d) > tol ? d : (m > 0 ? tol : -tol);
        fb = bem_residual(c, b);
    }
    *root = b;
    return -1;
}

/* Solve one element; returns 0 or -1 (no bracket / no convergence). */
static int bem_solve(struct bem_ctx *c, double phi_guess, double *phi_out)
{
    const double eps = 1e-6;
    double lo, hi, flo, fhi;
    /* Warm start: a small bracket around the previous solution, if it holds a sign change
     * on the same side of zero (the residual's branches differ across phi = 0). */
    if (phi_guess > 2.0 * eps && phi_guess < M_PI / 2) {
        double d = 0.003; /* typical change between passes and between steps */
        lo = fmax(phi_guess - d, eps);
        hi = fmin(phi_guess + d, M_PI / 2);
        flo = bem_residual(c, lo);
        fhi = bem_residual(c, hi);
        if (flo * fhi <= 0.0)
            return brent(c, lo, hi, flo, fhi, phi_out);
    }
    lo = eps;
    hi = M_PI / 2;
    flo = bem_residual(c, lo);
    fhi = bem_residual(c, hi);
    if (flo * fhi > 0.0) {
        double f1 = bem_residual(c, -M_PI / 4), f2 = bem_residual(c, -eps);
        if (f1 < 0.0 && f2 > 0.0) {
            lo = -M_PI / 4;
            hi = -eps;
            flo = f1;
            fhi = f2;
        } else {
            lo = M_PI / 2;
            hi = M_PI - eps;
            flo = bem_residual(c, lo);
            fhi = bem_residual(c, hi);
            if (flo * fhi > 0.0)
                return -1;
        }
    }
    return brent(c, lo, hi, flo, fhi, phi_out);
}

/* ---- loads -------------------------------------------------------------------------- */

/* One element: loads per length and the pitching moment per length about the pitch axis
 * (nose-up positive: cm about the quarter chord plus the chord-normal force acting
 * (pa - 0.25) c ahead of the axis). Returns 1 when the root find failed. */
static int solve_element(struct owt_aero *a, struct bem_ctx *c, int j, size_t i, double vx,
                         double vy, double theta, double *pn, double *pt, double *mom)
{
    int bad = 0;
    double phi, wx, wy;
    c->r_m = a->r_m[i];
    c->theta_rad = theta;
    c->sigma_p = a->sigma_p[i];
    c->pol = &a->pol[i];
    if (vx > 1e-3 && vy > 1e-3) {
        c->vx = vx;
        c->vy = vy;
        double guess = a->have_prev ? a->phi_prev[j][i] : -1.0;
        if (bem_solve(c, guess, &phi) == 0) {
            (void)bem_residual(c, phi); /* a, ap, cn, ct at the root */
        } else {
            bad = 1; /* counted and reported; loads without induction */
            phi = atan2(vx, vy);
            (void)bem_residual(c, phi);
            c->a = c->ap = 0.0;
        }
        a->phi_prev[j][i] = phi;
        wx = vx * (1.0 - c->a);
        wy = vy * (1.0 + c->ap);
    } else {
        /* no meaningful momentum balance (inflow reversed or rotor stopped): the bare
         * airfoil in the geometric inflow, no induction */
        phi = atan2(vx, vy);
        wx = vx;
        wy = vy;
        a->phi_prev[j][i] = -1.0;
    }
    double cd, cm, alpha = phi - theta;
    double cl = polar_eval3(c->pol, alpha, &cd, &cm);
    double q = 0.5 * a->rho_kgpm3 * (wx * wx + wy * wy);
    double ch = a->chord_m[i];
    *pn = (cl * cos(phi) + cd * sin(phi)) * q * ch;
    *pt = (cl * sin(phi) - cd * cos(phi)) * q * ch;
    double cnc = cl * cos(alpha) + cd * sin(alpha);
    *mom = q * ch * ch * (cm + cnc * (a->pa_frac[i] - 0.25));
    return bad;
}

/* Static torsion of one blade from the pitching moments: torque carried at element i,
 * T_i = sum of m w outboard (half of its own), twist = integral of T / GJ from the root. */
static void update_torsion(struct owt_aero *a, int j)
{
    double outboard = 0.0, tw = 0.0;
    double *tq = a->mom_Nmpm + a->n; /* scratch: section torque */
    size_t n = a->n;
    for (size_t k = n; k-- > 0;) {
        double mw = a->mom_Nmpm[k] * a->w_m[k];
        tq[k] = outboard + 0.5 * mw;
        outboard += mw;
    }
    /* A stalled or reversed blade far from any operating point can drive the fixed point
     * somewhere unphysical: the twist is bounded to +-0.3 rad (17 deg). */
    for (size_t k = 0; k < a->n; k++) {
        double inc = a->w_m[k] * tq[k] / a->gj_Nm2[k];
        double t = tw + 0.5 * inc;
        a->tors_rad[j][k] = t > 0.3 ? 0.3 : t < -0.3 ? -0.3 : t;
        tw += inc;
    }
}

int owt_aero_loads(struct owt_aero *a, const struct owt_aero_in *in, struct owt_aero_out *out)
{
    if (!isfinite(in->t_s) || !isfinite(in->rotor_speed_radps) || !isfinite(in->hub_disp_fa_m) ||
        !isfinite(in->hub_vel_fa_mps) || !isfinite(in->hub_vel_ss_mps))
        return OWT_E_RANGE;
    for (int j = 0; j < NB; j++)
        if (!isfinite(in->azimuth_rad[j]) || !isfinite(in->pitch_rad[j]))
            return OWT_E_RANGE;
    double omega = in->rotor_speed_radps;
    double thrust = 0.0, torque = 0.0;
    unsigned bad = 0;
    struct bem_ctx c = {.r_tip_m = a->r_tip_m, .r_hub_m = a->r_hub_m, .tip_loss = a->tip_loss,
                        .hub_loss = a->hub_loss};
    double uvw[3];
    owt_wind_sample(a->wind, in->t_s, in->hub_disp_fa_m, 0.0, a->hub_height_m, uvw);
    out->hub_wind_mps = uvw[0];
    double *vxs = a->vx_scr, *vys = a->vx_scr + a->n;
    for (int j = 0; j < NB; j++) {
        double sp = sin(in->azimuth_rad[j]), cp = cos(in->azimuth_rad[j]);
        /* unit vectors in the rotor plane (y, z): radial er, tangential et (rotation) */
        double ery = -sp, erz = cp, ety = -cp, etz = -sp;
        const double *fv = in->flap_vel_mps[j], *ev = in->edge_vel_mps[j];
        for (size_t i = 0; i < a->n; i++) {
            double rp = a->rplane_m[i];
            owt_wind_sample(a->wind, in->t_s, in->hub_disp_fa_m + a->x_m[i], rp * ery,
                            a->hub_height_m + rp * erz, uvw);
            /* air velocity relative to the moving blade: axial, radial, tangential */
            double vax = uvw[0] - in->hub_vel_fa_mps - (fv ? fv[i] : 0.0);
            double vrad = uvw[1] * ery + uvw[2] * erz - in->hub_vel_ss_mps * ery;
            double vtan = omega * rp + (ev ? ev[i] : 0.0) + in->hub_vel_ss_mps * ety -
                          (uvw[1] * ety + uvw[2] * etz);
            /* normal to the coned blade (downwind-ish) and tangential inflow */
            vxs[i] = vax * a->cos_cone[i] + vrad * a->sin_cone[i];
            vys[i] = vtan;
        }
        /* Torsion passes: each solves the blade with the twist of the previous pass (the
         * first with the previous call's), then updates the twist from the moments. */
        int passes = a->torsion_passes > 0 ? a->torsion_passes : 1;
        for (int ps = 0; ps < passes; ps++) {
            int last = ps + 1 == passes;
            for (size_t i = 0; i < a->n; i++) {
                double pn, pt, mom;
                double theta = a->twist_rad[i] + in->pitch_rad[j] - a->tors_rad[j][i];
                int b = solve_element(a, &c, j, i, vxs[i], vys[i], theta, &pn, &pt, &mom);
                a->mom_Nmpm[i] = mom;
                if (!last)
                    continue;
                bad += (unsigned)b;
                if (out->pn_Npm[j])
                    out->pn_Npm[j][i] = pn;
                if (out->pt_Npm[j])
                    out->pt_Npm[j][i] = pt;
                thrust += a->w_m[i] * pn * a->cos_cone[i];
                torque += a->w_m[i] * pt * a->rplane_m[i];
            }
            if (a->torsion_passes > 0)
                update_torsion(a, j);
        }
    }
    a->have_prev = 1;
    out->thrust_N = thrust;
    out->torque_Nm = torque;
    out->power_W = torque * omega;
    out->unconverged = bad;
    return 0;
}

const double *owt_aero_torsion_rad(const struct owt_aero *a, int blade)
{
    return (blade >= 0 && blade < NB) ? a->tors_rad[blade] : NULL;
}

/* ---- schedule, generator ------------------------------------------------------------ */

static double interp(const double *x, const double *y, size_t n, double v)
{
    if (v <= x[0])
        return y[0];
    if (v >= x[n - 1])
        return y[n - 1];
    size_t i = 0;
    while (i + 2 < n && x[i + 1] < v)
        i++;
    double f = (v - x[i]) / (x[i + 1] - x[i]);
    return y[i] + f * (y[i + 1] - y[i]);
}

int owt_aero_schedule(const struct owt_aero *a, double wind_mps, double *pitch_rad,
                      double *rotor_speed_radps)
{
    if (!isfinite(wind_mps))
        return OWT_E_RANGE;
    if (pitch_rad)
        *pitch_rad = interp(a->s_wind_mps, a->s_pitch_rad, a->ns, wind_mps);
    if (rotor_speed_radps)
        *rotor_speed_radps = interp(a->s_wind_mps, a->s_omega_radps, a->ns, wind_mps);
    return 0;
}

double owt_aero_gen_torque_Nm(const struct owt_aero *a, double rotor_speed_radps)
{
    double w = rotor_speed_radps > 0.0 ? rotor_speed_radps : 0.0;
    double t = a->gen_k_Nms2 * w * w;
    return t < a->gen_rated_Nm ? t : a->gen_rated_Nm;
}

/* ---- accessors ---------------------------------------------------------------------- */

size_t owt_aero_n_elements(const struct owt_aero *a) { return a->n; }
const double *owt_aero_element_r_m(const struct owt_aero *a) { return a->r_m; }
const double *owt_aero_element_w_m(const struct owt_aero *a) { return a->w_m; }
double owt_aero_tip_radius_m(const struct owt_aero *a) { return a->r_tip_m; }
double owt_aero_hub_radius_m(const struct owt_aero *a) { return a->r_hub_m; }
double owt_aero_hub_height_m(const struct owt_aero *a) { return a->hub_height_m; }
const struct owt_wind *owt_aero_wind(const struct owt_aero *a) { return a->wind; }

void owt_aero_reset(struct owt_aero *a)
{
    a->have_prev = 0;
    for (int j = 0; j < NB; j++)
        for (size_t i = 0; i < a->n; i++)
            a->tors_rad[j][i] = 0.0;
}

void owt_aero_set_wind(struct owt_aero *a, struct owt_wind *w)
{
    owt_wind_free(&a->wind);
    a->wind = w;
    owt_aero_reset(a);
}

void owt_aero_free(struct owt_aero **pa)
{
    if (!pa || !*pa)
        return;
    struct owt_aero *a = *pa;
    free(a->r_m);
    free(a->pol);
    free(a->pol_pool);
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
        (rc = owt_csv_column(t, "cl", p->cl, n, d)) || (rc = owt_csv_column(t, "cd", p->cd, n, d)) ||
        (rc = owt_csv_column(t, "cm", p->cm, n, d)))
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
    struct aero_polar q = {.n = p->n, .alpha_rad = p->alpha_rad, .cl = p->cl, .cd = p->cd,
                           .cm = p->cm};
    return polar_eval3(&q, a, cd, cm);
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

static void blend_fill(const struct raw_polar *p0, const struct raw_polar *p1, double f,
                       double *al, double *cl, double *cd, double *cm)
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
    double k11[MAX_STATIONS], k16[MAX_STATIONS], ys[MAX_STATIONS];
    if ((rc = owt_csv_column(t, "arc_length_m", s, n, d)) || (rc = owt_csv_column(t, "K66", gj, n, d)) ||
        (rc = owt_csv_column(t, "K11", k11, n, d)) ||  (rc = owt_csv_column(t, "K16", k16, n, d)))
        goto out;
    for (size_t i = 0; i < n; i++)
        ys[i] = k11[i] > 0.0 ? -k16[i] / k11[i] : 0.0;
    for (size_t i = 0; i < n; i++)
        if (!(gj[i] > 0.0) || (i > 0 && !(s[i] > s[i - 1]))) {
            rc = owt_diag_set(d, OWT_E_CONFIG, path, (int)i + 2,
                              "K66 must be positive, arc_length_m increasing");
            goto out;
        }
    for (size_t e = 0; e < a->n; e++) {
        double arc = (a->r_m[e] - a->r_hub_m) / span_m * s[n - 1];
        a->gj_Nm2[e] = interp(s, gj, n, arc);
        /* torsion axis = shear centre, at y_s = -K16/K11 from the reference (pitch) axis,
         * BeamDyn y toward the trailing edge (docs/model-aero.md) */
        a->pa_frac[e] += interp(s, ys, n, arc) / a->chord_m[e];
    }
out:
    owt_csv_free(&t);
    return rc;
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
    size_t ns = 0;
    int rc;
    char blade_path[1024], af_dir[1024], sched_path[1024], ext_path[1024], tors_path[1024];
    int64_t tpasses;
    double precone_deg, sub_d;
    int64_t sub;
    int prebend;
    if ((rc = owt_cfg_get_path(cfg, "blade_file", OWT_CFG_REQUIRED, blade_path, sizeof blade_path, d)) ||
        (rc = owt_cfg_get_path(cfg, "airfoil_dir", OWT_CFG_REQUIRED, af_dir, sizeof af_dir, d)) ||
        (rc = owt_cfg_get_path(cfg, "schedule_file", OWT_CFG_REQUIRED, sched_path, sizeof sched_path, d)) ||
        (rc = owt_cfg_get_path(cfg, "schedule_extend_file", OWT_CFG_OPTIONAL, ext_path, sizeof ext_path, d)) ||
        (rc = owt_cfg_get_double(cfg, "hub_height_m", OWT_CFG_REQUIRED, 0, 1, 1000, &a->hub_height_m, d)) ||
        (rc = owt_cfg_get_double(cfg, "hub_radius_m", OWT_CFG_REQUIRED, 0, 0.01, 100, &a->r_hub_m, d)) ||
        (rc = owt_cfg_get_double(cfg, "tip_radius_m", OWT_CFG_REQUIRED, 0, 1, 1000, &a->r_tip_m, d)) ||
        (rc = owt_cfg_get_double(cfg, "precone_deg", OWT_CFG_OPTIONAL, 0, -20, 20, &precone_deg, d)) ||
        (rc = owt_cfg_get_bool(cfg, "prebend", OWT_CFG_OPTIONAL, 0, &prebend, d)) ||
        (rc = owt_cfg_get_double(cfg, "air_density_kgpm3", OWT_CFG_OPTIONAL, 1.225, 0.1, 2, &a->rho_kgpm3, d)) ||
        (rc = owt_cfg_get_bool(cfg, "tip_loss", OWT_CFG_OPTIONAL, 1, &a->tip_loss, d)) ||
        (rc = owt_cfg_get_bool(cfg, "hub_loss", OWT_CFG_OPTIONAL, 1, &a->hub_loss, d)) ||
        (rc = owt_cfg_get_int(cfg, "elements_per_interval_count", OWT_CFG_OPTIONAL, 1, 1, 8, &sub, d)) ||
        (rc = owt_cfg_get_path(cfg, "torsion_file", OWT_CFG_OPTIONAL, tors_path, sizeof tors_path, d)) ||
        (rc = owt_cfg_get_int(cfg, "torsion_passes_count", OWT_CFG_OPTIONAL, 3, 0, 20, &tpasses, d)) ||
        (rc = owt_cfg_get_double(cfg, "gen_torque_rated_Nm", OWT_CFG_OPTIONAL, 31.2197e6, 0, 1e9, &a->gen_rated_Nm, d)) ||
        (rc = owt_cfg_get_double(cfg, "gen_rgn2_gain_coef", OWT_CFG_OPTIONAL, 0, 0, 1e12, &a->gen_k_Nms2, d)))
        goto fail;
    sub_d = (double)sub;
    if (owt_cfg_child(cfg, "pitch"))
        owt_cfg_mark_used(owt_cfg_child(cfg, "pitch")); /* read by owt_pitch_params_from_cfg */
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
    if (ns < 2 || ns > MAX_STATIONS || (ns - 1) * (size_t)sub > AERO_MAX_ELEM) {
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

    size_t n = (ns - 1) * (size_t)sub;
    a->n = n;
    a->r_m = calloc((12 + NB + 4) * n, sizeof(double));
    a->pol = calloc(n, sizeof *a->pol);
    if (!a->r_m || !a->pol) {
        rc = OWT_E_NOMEM;
        goto fail;
    }
    a->w_m = a->r_m + n;
    a->chord_m = a->w_m + n;
    a->twist_rad = a->chord_m + n;
    a->cone_rad = a->twist_rad + n;
    a->rplane_m = a->cone_rad + n;
    a->sigma_p = a->rplane_m + n;
    a->pa_frac = a->sigma_p + n;
    a->gj_Nm2 = a->pa_frac + n;
    for (int j = 0; j < NB; j++)
        a->tors_rad[j] = a->gj_Nm2 + n + (size_t)j * n;
    a->mom_Nmpm = a->tors_rad[NB - 1] + n;
    a->vx_scr = a->mom_Nmpm + 2 * n;
    a->cos_cone = a->vx_scr + 2 * n;
    a->sin_cone = a->cos_cone + n;
    a->x_m = a->sin_cone + n;
    size_t pool = 0;
    for (size_t s = 0; s + 1 < ns; s++)
        pool += (size_t)sub * blend_count(&rp[s], &rp[s + 1]);
    a->pol_pool = malloc(4 * pool * sizeof(double));
    if (!a->pol_pool) {
        rc = OWT_E_NOMEM;
        goto fail;
    }
    double pc = precone_deg * M_PI / 180.0;
    size_t off = 0, e = 0;
    for (size_t s = 0; s + 1 < ns; s++) {
        size_t m = blend_count(&rp[s], &rp[s + 1]);
        for (int64_t k = 0; k < sub; k++, e++) {
            double f = ((double)k + 0.5) / sub_d;
            double r = sr[s] + f * (sr[s + 1] - sr[s]);
            a->r_m[e] = r;
            a->w_m[e] = (sr[s + 1] - sr[s]) / sub_d;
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
            a->pa_frac[e] = spa[s] + f * (spa[s + 1] - spa[s]);
        }
    }

    a->torsion_passes = tors_path[0] ? (int)tpasses : 0;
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
    owt_csv_free(&bt);
    *out = a;
    return 0;
fail:
    if (rp)
        for (size_t s = 0; s < ns; s++)
            free(rp[s].alpha_rad);
    free(rp);
    owt_csv_free(&bt);
    owt_aero_free(&a);
    return rc;
}
