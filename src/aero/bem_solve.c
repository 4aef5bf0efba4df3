/* bem_solve.c: one blade element of the BEM rotor (owt/aero.h; the loads of the rotor are
 * assembled in bem.c).
 *
 * Induction is solved with Ning's single-equation residual in the inflow angle phi
 * (S. A. Ning, "A simple solution method for the blade element momentum equations with
 * guaranteed convergence", Wind Energy 17, 2014; the CCBlade formulation): for phi in
 * (0, pi/2] (windmill), else [-pi/4, 0) (propeller brake), else (pi/2, pi), with Prandtl
 * tip and hub loss and Buhl's high-induction correction. Solved per element by a secant
 * warm-started from the previous call (newton_solve), falling back to Ning's brackets with
 * Brent's method (bem_solve) whenever it leaves the windmill branch or stalls. Also the
 * element's loads, and their linear dependence on the inflow and section pitch (the spread
 * solve's hold). docs/model-aero.md gives every choice and the accuracy against the IEA-22
 * steady states. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "aero_impl.h"
#include "owt/interp.h"

/* ---- polars ------------------------------------------------------------------------- */

/* Segment lo (alpha[lo] <= a < alpha[lo + 1], lo in [0, n-2]) for alpha[0] < a < alpha[n-1]:
 * the bucket index and a step or two (exact whatever the rounding of the bucket number),
 * else a binary search. Both give the same segment, so the same values. */
static inline size_t polar_segment(const struct aero_polar *p, double a)
{
    size_t lo;
    if (p->bucket) {
        double u = (a - p->bucket_a0_rad) * p->bucket_inv_rad;
        size_t b = u > 0.0 ? (size_t)u : 0;
        if (b >= p->nbucket)
            b = p->nbucket - 1;
        lo = p->bucket[b];
        while (lo > 0 && p->alpha_rad[lo] > a)
            lo--;
        while (lo + 2 < p->n && p->alpha_rad[lo + 1] <= a)
            lo++;
        return lo;
    }
    return owt_interp_segment(p->alpha_rad, p->n, a);
}

double aero_polar_eval(const struct aero_polar *p, double alpha_rad, double *cd, double *cm)
{
    /* wrap into [-pi, pi) as the tables span -180..180 deg */
    double a = alpha_rad;
    if (a < -M_PI || a >= M_PI)
        a -= 2.0 * M_PI * floor((a + M_PI) / (2.0 * M_PI));
    size_t hi = p->n - 1;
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
    size_t lo = polar_segment(p, a);
    hi = lo + 1;
    double f = (a - p->alpha_rad[lo]) / (p->alpha_rad[hi] - p->alpha_rad[lo]);
    *cd = p->cd[lo] + f * (p->cd[hi] - p->cd[lo]);
    *cm = p->cm[lo] + f * (p->cm[hi] - p->cm[lo]);
    return p->cl[lo] + f * (p->cl[hi] - p->cl[lo]);
}

/* The residual's look-up: inside the table (no wrap, no end clamp) the bucket segment and
 * the same interpolation as aero_polar_eval, inlined; anything else goes to it. */
static inline double polar_lookup(const struct aero_polar *p, double a, double *cd, double *cm)
{
    const double *al = p->alpha_rad;
    if (p->bucket && a > al[0] && a < al[p->n - 1]) {
        long b = (long)((a - p->bucket_a0_rad) * p->bucket_inv_rad);
        if (b >= (long)p->nbucket)
            b = (long)p->nbucket - 1;
        size_t lo = p->bucket[b];
        while (lo > 0 && al[lo] > a)
            lo--;
        while (lo + 2 < p->n && al[lo + 1] <= a)
            lo++;
        size_t hi = lo + 1;
        double f = (a - al[lo]) / (al[hi] - al[lo]);
        *cd = p->cd[lo] + f * (p->cd[hi] - p->cd[lo]);
        *cm = p->cm[lo] + f * (p->cm[hi] - p->cm[lo]);
        return p->cl[lo] + f * (p->cl[hi] - p->cl[lo]);
    }
    return aero_polar_eval(p, a, cd, cm);
}

/* ---- fast elementary functions for the windmill branch ----------------------------- */

/* sin and cos of phi in [0, pi/2]: y = phi, or pi/2 - phi (pi/2 to two doubles: the
 * 6.1e-17 is pi/2 - fl(pi/2), so cos(fl(pi/2)) is 6.1e-17 as in libm, not 0, which would
 * make k' infinite) with sin and cos swapped, then the minimax kernels of fdlibm on
 * |y| <= pi/4 (__kernel_sin/__kernel_cos, the same coefficients): within 1 ulp of libm
 * (checked on 1e6 points), same bits on every run, ~35 instructions against libm's 80-110. */
static inline void sincos_q1(double phi, double *s, double *c)
{
    int swap = phi > M_PI / 4;
    double y = swap ? (M_PI / 2 - phi) + 6.123233995736766e-17 : phi, z = y * y;
    double sy =
        y +
        y * z *
            (-1.66666666666666324348e-01 +
             z * (8.33333333332248946124e-03 +
                  z * (-1.98412698298579493134e-04 +
                       z * (2.75573137070700676789e-06 +
                            z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
    double r =
        z * (4.16666666666666019037e-02 +
             z * (-1.38888888888741095749e-03 +
                  z * (2.48015872894767294178e-05 +
                       z * (-2.75573143513906633035e-07 +
                            z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
    double hz = 0.5 * z, w = 1.0 - hz;
    double cy = w + (((1.0 - w) - hz) + z * r);
    *s = swap ? cy : sy;
    *c = swap ? sy : cy;
}

/* exp(x) for x in [-40, 0]: fdlibm's e_exp.c without its special cases: x = k ln2 + r
 * (Cody-Waite, k rounded by the 1.5 * 2^52 shift instead of a floor() call), the degree-5
 * minimax rational form for exp(r), scaled by 2^k through the exponent bits. Within 1 ulp
 * of libm (checked on 1e6 points). */
static inline double exp_neg(double x)
{
    double kd = (x * 1.4426950408889634 + 6755399441055744.0) - 6755399441055744.0;
    double hi = x - kd * 6.93147180369123816490e-01, lo = kd * 1.90821492927058770002e-10;
    double r = hi - lo, t = r * r;
    double c =
        r - t * (1.66666666666666019037e-01 +
                 t * (-2.77777777770155933842e-03 +
                      t * (6.61375632143793436117e-05 +
                           t * (-1.65339022054652515390e-06 + t * 4.13813679705723846039e-08))));
    double e = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
    uint64_t bits = (uint64_t)(int64_t)(kd + 1023.0) << 52;
    double scale;
    memcpy(&scale, &bits, sizeof scale);
    return e * scale;
}
/* Prandtl's factor 2/pi acos(exp(-f)) for f >= 0 (NaN passes through to libm). For f > 40
 * it is 1 - 2.7e-18, i.e. 1.0 in double; for exp(-f) < 0.1 the series of asin to x^15 (the
 * first omitted term is < 2e-19) replaces acos: most elements are there for one of the two
 * factors, so libm's acos is left for the few elements nearest the tip and the hub. */
static inline double prandtl(double f)
{
    if (f > 40.0)
        return 1.0;
    if (!(f >= 0.0))
        return 2.0 / M_PI * acos(exp(-f));
    double x = exp_neg(-f);
    if (x < 0.1) {
        double x2 = x * x;
        return 1.0 -
               (2.0 / M_PI) * x *
                   (1.0 +
                    x2 * (1.0 / 6.0 +
                          x2 * (3.0 / 40.0 +
                                x2 * (5.0 / 112.0 + x2 * (35.0 / 1152.0 +
                                                          x2 * (63.0 / 2816.0 +
                                                                x2 * (231.0 / 13312.0 +
                                                                      x2 * (143.0 / 10240.0))))))));
    }
    return 2.0 / M_PI * acos(x);
}

void aero_prandtl_fill(struct owt_aero *a)
{
    const size_t nt = a->f_tab_n;
    for (size_t i = 0; i < a->n; i++)
        for (size_t k = 0; k <= nt; k++) {
            /* phi = 0: the exponents are infinite, the factor 1 (the limit) */
            const double as = sin((double)k * (M_PI / 2) / (double)nt);
            double F = 1.0;
            if (as > 0.0) {
                const double ft = a->c_tip[i] / as, fh = a->c_hub[i] / as;
                if (a->tip_loss && !(ft > 40.0))
                    F = prandtl(ft);
                if (a->hub_loss && !(fh > 40.0))
                    F *= prandtl(fh);
            }
            a->f_tab[i * (nt + 1) + k] = F;
        }
}

/* AeroDyn's a0 = 0.5 cos 45 deg (no skew) and k0 = a0 / (1 - a0) */
#define BEM_A0 0.35355339059327373
#define BEM_K0 (BEM_A0 / (1.0 - BEM_A0))

static double bem_residual(struct bem_ctx *c, double phi)
{
    c->evals++;
    double s, co;
    if (phi >= 0.0 && phi <= M_PI / 2) {
        sincos_q1(phi, &s, &co);
    } else {
        s = sin(phi);
        co = cos(phi);
    }
    double cd, cm, cl = polar_lookup(c->pol, phi - c->theta_rad, &cd, &cm);
    c->st.phi = phi;
    c->st.sin_phi = s;
    c->st.cos_phi = co;
    c->st.cl = cl;
    c->st.cd = cd;
    c->st.cm = cm;
    c->cn = cl * co + cd * s;
    c->ct = cl * s - cd * co;
    double F = 1.0;
    if (c->f_tab && phi >= 0.0 && phi <= M_PI / 2) { /* tabulated (legacy BEM only) */
        const double u = phi * c->f_tab_inv_rad;
        size_t k = (size_t)u;
        if (k >= c->f_tab_n)
            k = c->f_tab_n - 1;
        const double *t = c->f_tab + k;
        F = t[0] + (u - (double)k) * (t[1] - t[0]);
    } else {
        double as = fabs(s);
        if (c->polar) /* Prandtl with the inflow angle to the rotor plane: tan phiN = tan phi / cos(cant) */
            as = fabs(s) / sqrt(s * s + co * co * c->cos_cant * c->cos_cant);
        const double ft = c->c_tip / as, fh = c->c_hub / as;
        if (c->tip_loss && !(ft > 40.0)) /* else the factor is 1.0 (prandtl()) */
            F = prandtl(ft);
        if (c->hub_loss && !(fh > 40.0))
            F *= prandtl(fh);
    }
    if (F < 1e-12)
        F = 1e-12;
    double k = c->sigma_p * c->cn / (4.0 * F * s * s);
    double kp = c->sigma_p * c->ct / (4.0 * F * s * co);
    double a;
    if (c->polar && phi > 0.0) {
        k *= c->k_fac;
        kp *= c->kp_fac;
        if (k <= BEM_K0) {
            a = k / (1.0 + k);
        } else { /* AeroDyn's empirical thrust for a > a0 (no skew), H scales k' */
            const double ct1 = fmax(1.0, 1.99995 * F), den = (1.0 - BEM_A0) * (1.0 - BEM_A0);
            const double c2 = (ct1 - 4.0 * F * den) / den;
            const double c1 =
                2.0 * (2.0 * F * BEM_A0 * BEM_A0 - ct1 * BEM_A0 - 4.0 * F * BEM_A0 + 2.0 * F) / den;
            const double c0 = ct1 * BEM_A0 * BEM_A0 / den;
            const double A = 4.0 * F * k, y1 = 2.0 * A + c1, y3 = 2.0 * (A - c2);
            double y2 = 4.0 * A * (c2 + c1 + c0) + c1 * c1 - 4.0 * c0 * c2;
            if (y2 < 0.0)
                y2 = 0.0;
            a = fabs(y3) < 1e-12 ? 1.0 - 1.0 / (2.0 * sqrt(y2)) : (y1 - sqrt(y2)) / y3;
            if (a > BEM_A0 && a <= 1.0)
                kp *= 4.0 * a * (1.0 - a) * F / (c0 + c1 * a + c2 * a * a);
        }
    } else if (phi > 0.0) {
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
    c->st.a = a;
    c->st.ap = kp / (1.0 - kp);
    if (phi > 0.0)
        return s / (1.0 - a) - co * c->vx_vy * (1.0 - kp);
    return s * (1.0 - k) - co * c->vx_vy * (1.0 - kp);
}

/* Brent's method (R. P. Brent 1973, zeroin) on [xa, xb] with fa*fb <= 0. Returns 0 and
 * *root, or -1 after maxit iterations (never seen: the bracket halves at worst). */
static int brent(struct bem_ctx *c, double xa, double xb, double fa, double fb, double *root)
{
    const double xtol = c->xtol;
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

/* Warm-started safeguarded secant (Newton with the slope carried from the previous call):
 * from phi0 in (0, pi/2) with the residual slope of the last call (0 = unknown: a probe
 * step of 1e-4 rad first), each step is -f/slope with the slope updated from the last two
 * evaluations. Converged when the next step d would be <= BEM_PHI_TOL_RAD: the context
 * holds the state at the last evaluated point x (no re-evaluation), *d_out = d (the root is
 * x + d to second order) and *prev the evaluation before it when there was one (*have_prev;
 * the caller corrects the loads to x + d with their secant slope). Returns -1 (the caller
 * falls back to the bracketed Brent) when a step would leave the windmill interval
 * (0, pi/2), is larger than BEM_NEWTON_STEP_MAX_RAD, the residual is not finite or
 * BEM_NEWTON_EVALS evaluations do not converge. */
#define BEM_PHI_TOL_RAD 1e-5
#define BEM_NEWTON_STEP_MAX_RAD 0.05
#define BEM_NEWTON_EVALS 6
#define BEM_PHI_EPS 1e-6

static int newton_solve(struct bem_ctx *c, double x0, double *slope, double *d_out,
                        struct bem_state *prev, int *have_prev)
{
    double f0 = bem_residual(c, x0), s = *slope;
    *have_prev = 0;
    for (int it = 1;; it++) {
        if (f0 == 0.0) {
            *d_out = 0.0;
            return 0;
        }
        if (!isfinite(f0) || it > BEM_NEWTON_EVALS)
            return -1;
        double d;
        if (s != 0.0 && isfinite(s)) {
            d = -f0 / s;
            if (fabs(d) <= BEM_PHI_TOL_RAD) {
                *d_out = d;
                *slope = s;
                return 0;
            }
            if (fabs(d) > BEM_NEWTON_STEP_MAX_RAD)
                return -1;
        } else {
            d = x0 < 0.75 ? 1e-4 : -1e-4;
        }
        double x1 = x0 + d;
        if (!(x1 > BEM_PHI_EPS && x1 < M_PI / 2))
            return -1;
        *prev = c->st;
        *have_prev = 1;
        double f1 = bem_residual(c, x1);
        s = (f1 - f0) / (x1 - x0);
        x0 = x1;
        f0 = f1;
    }
}

/* ---- loads -------------------------------------------------------------------------- */

/* Loads per length of element i for a state: normal, tangential and the pitching moment
 * per length about the torsion axis (nose-up positive: cm about the quarter chord plus the
 * chord-normal force acting arm_frac c ahead of the axis; 0 without torsion). */
static void state_loads(const struct owt_aero *a, size_t i, double vx, double vy, double theta,
                        const struct bem_state *st, double L[3])
{
    double wx = vx * (1.0 - st->a), wy = vy * (1.0 + st->ap);
    double q = 0.5 * a->rho_kgpm3 * (wx * wx + wy * wy);
    double ch = a->chord_m[i], cl = st->cl, cd = st->cd;
    L[0] = (cl * st->cos_phi + cd * st->sin_phi) * q * ch;
    L[1] = (cl * st->sin_phi - cd * st->cos_phi) * q * ch;
    L[2] = 0.0;
    if (a->torsion_passes > 0) {
        double alpha = st->phi - theta, sa, ca;
        if (fabs(alpha) <= M_PI / 2) {
            sincos_q1(fabs(alpha), &sa, &ca);
            sa = alpha < 0.0 ? -sa : sa;
        } else {
            sa = sin(alpha);
            ca = cos(alpha);
        }
        double cnc = cl * ca + cd * sa;
        L[2] = q * ch * ch * (st->cm + cnc * a->arm_frac[i]);
    }
}

/* The loads of the bare airfoil (no induction) in the geometric inflow. */
static void bare_loads(const struct owt_aero *a, const struct bem_ctx *c, size_t i, double vx,
                       double vy, double theta, double L[3])
{
    struct bem_state st = {.phi = atan2(vx, vy)};
    st.cl = aero_polar_eval(c->pol, st.phi - theta, &st.cd, &st.cm);
    st.sin_phi = sin(st.phi);
    st.cos_phi = cos(st.phi);
    state_loads(a, i, vx, vy, theta, &st, L);
}

/* d(pn, pt, moment)/d(vx, vy, theta) of the bare airfoil (no induction) by central
 * differences of 1e-4 m/s and 1e-6 rad (the spread solve's hold: parked and idling rotors,
 * reversed inflow). jac[3 k + m]: load k, variable m. */
static void bare_jac(const struct owt_aero *a, const struct bem_ctx *c, size_t i, double vx,
                     double vy, double theta, double jac[9])
{
    const double h[3] = {1e-4, 1e-4, 1e-6};
    for (int m = 0; m < 3; m++) {
        double lp[3], lm[3];
        bare_loads(a, c, i, vx + (m == 0 ? h[0] : 0.0), vy + (m == 1 ? h[1] : 0.0),
                   theta + (m == 2 ? h[2] : 0.0), lp);
        bare_loads(a, c, i, vx - (m == 0 ? h[0] : 0.0), vy - (m == 1 ? h[1] : 0.0),
                   theta - (m == 2 ? h[2] : 0.0), lm);
        for (int k = 0; k < 3; k++)
            jac[3 * k + m] = (lp[k] - lm[k]) / (2.0 * h[m]);
    }
}

/* d(pn, pt, moment)/d(vx, vy, theta) at a BEM root, by the implicit function theorem. The
 * residual depends on the inflow only through lambda = vx / vy (dR/dlambda = -cos(phi)
 * (1 - k') = -cos(phi) / (1 + a')) and on theta through the polar (dRth: dR/dtheta at fixed
 * phi), so d phi / d lambda = cos(phi) / ((1 + a') dR/dphi) and d phi / d theta = -dRth /
 * (dR/dphi); the loads depend on phi (dl: their slope at fixed inflow and theta), on theta
 * at fixed phi (dlth) and on (vx, vy) through q = rho/2 ((vx (1 - a))^2 + (vy (1 + a'))^2),
 * to which all three are proportional. slope = dR/dphi (0: unknown, then only the explicit
 * parts). */
static void bem_jac(const struct bem_state *st, double vx, double vy, double slope,
                    const double dl[3], const double L[3], double dRth, const double dlth[3],
                    double jac[9])
{
    const double wx = vx * (1.0 - st->a), wy = vy * (1.0 + st->ap), w2 = wx * wx + wy * wy;
    const double ex = w2 > 0.0 ? 2.0 * wx * (1.0 - st->a) / w2 : 0.0,
                 ey = w2 > 0.0 ? 2.0 * wy * (1.0 + st->ap) / w2 : 0.0;
    double dphi_dl = 0.0, dphi_dth = 0.0;
    if (slope != 0.0 && isfinite(slope)) {
        dphi_dl = st->cos_phi / ((1.0 + st->ap) * slope);
        dphi_dth = -dRth / slope;
    }
    const double gx = dphi_dl / vy, gy = -dphi_dl * vx / (vy * vy);
    for (int k = 0; k < 3; k++) {
        jac[3 * k] = dl[k] * gx + L[k] * ex;
        jac[3 * k + 1] = dl[k] * gy + L[k] * ey;
        jac[3 * k + 2] = dlth[k] + dl[k] * dphi_dth;
    }
    for (int k = 0; k < 9; k++)
        if (!isfinite(jac[k]))
            jac[k] = 0.0;
}

/* The theta parts of bem_jac at phi (its residual f0 and state st0 known): one residual
 * evaluation at theta + 1e-6 rad; c->st is left as it was. */
static void theta_slopes(const struct owt_aero *a, struct bem_ctx *c, size_t i, double vx,
                         double vy, double theta, double phi, double f0, double *dRth,
                         double dlth[3])
{
    const double h = 1e-6;
    const struct bem_state st0 = c->st;
    const double cn0 = c->cn, ct0 = c->ct;
    c->theta_rad = theta + h;
    const double f1 = bem_residual(c, phi);
    double l0[3], l1[3];
    state_loads(a, i, vx, vy, theta + h, &c->st, l1);
    state_loads(a, i, vx, vy, theta, &st0, l0);
    c->theta_rad = theta;
    c->st = st0;
    c->cn = cn0;
    c->ct = ct0;
    *dRth = (f1 - f0) / h;
    for (int k = 0; k < 3; k++)
        dlth[k] = (l1[k] - l0[k]) / h;
}

/* One element: loads L = {pn, pt, moment} per length. Returns 1 when the root find failed.
 * After the secant, the loads at the last point x are moved to the root estimate x + d
 * along their secant slope over the last two evaluations (or, when the first evaluation
 * already converged, the slope stored by this element's previous solve): the loads are
 * then second-order accurate in the angle tolerance, and carry no lag of one call. */
static int solve_element_bem(struct owt_aero *a, struct bem_ctx *c, int j, size_t i, double vx,
                             double vy, double theta, double L[3], double *jac)
{
    int bad = 0;
    c->theta_rad = theta;
    c->sigma_p = a->sigma_p[i];
    if (c->polar) {
        /* AeroDyn's polar BEM: solidity on the in-plane radius, k from the force along the
         * rotor axis (cn cos(cant)) times dr_plane/dr (cos(cant)), k' from the in-plane force */
        const double cc = a->cone_c_scr[i], rr = a->r_m[i] / a->rplane_m[i];
        c->cos_cant = cc;
        c->k_fac = cc * cc * rr;
        c->kp_fac = rr;
    }
    c->c_tip = a->c_tip[i];
    c->c_hub = a->c_hub[i];
    c->f_tab = a->f_tab && !c->polar ? a->f_tab + i * (a->f_tab_n + 1) : NULL;
    c->f_tab_n = a->f_tab_n;
    c->f_tab_inv_rad = a->f_tab_inv_rad;
    c->pol = &a->pol[i];
    double *dl = a->dload_prev[j][i];
    if (vx > 1e-3 && vy > 1e-3) {
        c->vx = vx;
        c->vy = vy;
        c->vx_vy = vx / vy;
        /* exact (owt_aero_set_exact): no warm start, the full bracket, Brent to rounding, so
         * the loads are a function of this call's inputs alone */
        double guess = a->have_prev && !a->exact ? a->phi_prev[j][i] : -1.0;
        double *slope = &a->slope_prev[j][i], d;
        struct bem_state prev;
        int have_prev;
        if (guess > BEM_PHI_EPS && guess < M_PI / 2 &&
            newton_solve(c, guess, slope, &d, &prev, &have_prev) == 0) {
            state_loads(a, i, vx, vy, theta, &c->st, L);
            if (have_prev && prev.phi != c->st.phi) {
                double lp[3], inv = 1.0 / (c->st.phi - prev.phi);
                state_loads(a, i, vx, vy, theta, &prev, lp);
                for (int k = 0; k < 3; k++)
                    dl[k] = (L[k] - lp[k]) * inv;
            }
            for (int k = 0; k < 3; k++)
                L[k] += d * dl[k];
            /* the next call starts from the root estimate, so repeated calls with the same
             * input keep converging */
            a->phi_prev[j][i] = c->st.phi + d;
            if (jac) { /* at the last point x, whose residual is -d * slope */
                double dRth, dlth[3];
                theta_slopes(a, c, i, vx, vy, theta, c->st.phi, -d * *slope, &dRth, dlth);
                bem_jac(&c->st, vx, vy, *slope, dl, L, dRth, dlth, jac);
            }
            return 0;
        }
        double phi;
        if (bem_solve(c, guess, &phi) == 0) {
            if (jac) { /* the slopes at the root by a step of 1e-7 rad (the spread's hold) */
                const double h = 1e-7;
                double f1 = bem_residual(c, phi + h), l1[3], l0[3], dl0[3];
                struct bem_state s1 = c->st;
                double f0 = bem_residual(c, phi);
                state_loads(a, i, vx, vy, theta, &s1, l1);
                state_loads(a, i, vx, vy, theta, &c->st, l0);
                for (int k = 0; k < 3; k++)
                    dl0[k] = (l1[k] - l0[k]) / h;
                double dRth, dlth[3];
                theta_slopes(a, c, i, vx, vy, theta, phi, f0, &dRth, dlth);
                bem_jac(&c->st, vx, vy, (f1 - f0) / h, dl0, l0, dRth, dlth, jac);
            } else {
                (void)bem_residual(c, phi); /* the state at the root */
            }
        } else {
            bad = 1; /* counted and reported; loads without induction */
            phi = atan2(vx, vy);
            (void)bem_residual(c, phi);
            c->st.a = c->st.ap = 0.0;
        }
        *slope = 0.0; /* unknown: the next call probes */
        dl[0] = dl[1] = dl[2] = 0.0;
        a->phi_prev[j][i] = phi;
        state_loads(a, i, vx, vy, theta, &c->st, L);
        if (jac && bad)
            bare_jac(a, c, i, vx, vy, theta, jac);
        return bad;
    }
    /* no meaningful momentum balance (inflow reversed): the bare airfoil in the geometric
     * inflow, no induction */
    a->phi_prev[j][i] = -1.0;
    bare_loads(a, c, i, vx, vy, theta, L);
    if (jac)
        bare_jac(a, c, i, vx, vy, theta, jac);
    return 0;
}

/* One element with the rotor's induction weight s_ind in [0, 1] (owt_aero_loads: 0 for a
 * parked or idling rotor, 1 in operation, a smooth blend of the two load sets between). */
int aero_solve_element(struct owt_aero *a, struct bem_ctx *c, int j, size_t i, double vx, double vy,
                       double theta, double s_ind, double L[3], double *jac)
{
    if (s_ind >= 1.0)
        return solve_element_bem(a, c, j, i, vx, vy, theta, L, jac);
    c->pol = &a->pol[i];
    double Lb[3], jb[9];
    bare_loads(a, c, i, vx, vy, theta, Lb);
    if (jac)
        bare_jac(a, c, i, vx, vy, theta, jb);
    if (s_ind <= 0.0) {
        a->phi_prev[j][i] = -1.0;
        L[0] = Lb[0];
        L[1] = Lb[1];
        L[2] = Lb[2];
        if (jac)
            memcpy(jac, jb, sizeof jb);
        return 0;
    }
    int bad = solve_element_bem(a, c, j, i, vx, vy, theta, L, jac);
    for (int k = 0; k < 3; k++)
        L[k] = s_ind * L[k] + (1.0 - s_ind) * Lb[k];
    if (jac)
        for (int k = 0; k < 9; k++)
            jac[k] = s_ind * jac[k] + (1.0 - s_ind) * jb[k];
    return bad;
}
