/* bem_residual.c: Ning's residual of one blade element and its derivatives (the element
 * solve in bem_solve.c): the polar look-up, Prandtl's tip and hub loss (evaluated, or the
 * table of aero_prandtl_fill), the momentum balance with Buhl's or AeroDyn's high-induction
 * correction, and the analytic slopes of the residual, the inductions and the loads' inputs
 * with respect to the inflow angle and the section pitch. docs/model-aero.md "Induction". */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "aero_impl.h"
#include "bem_math.h"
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

/* The residual's look-up: the value and the segment's slopes (c->dcl, dcd, dcm per rad of
 * alpha, 0 beyond the table's ends where the values are held). Inside the table (no wrap,
 * no end clamp) the bucket segment and its slopes from the table built at load (one
 * multiply-add per coefficient, no division); anything else goes to aero_polar_eval for
 * the value. */
static inline double polar_lookup(struct bem_ctx *c, double a, double *cd, double *cm)
{
    const struct aero_polar *p = c->pol;
    const double *al = p->alpha_rad;
    if (p->bucket && p->slope && a > al[0] && a < al[p->n - 1]) {
        long b = (long)((a - p->bucket_a0_rad) * p->bucket_inv_rad);
        if (b >= (long)p->nbucket)
            b = (long)p->nbucket - 1;
        size_t lo = p->bucket[b];
        while (lo > 0 && al[lo] > a)
            lo--;
        while (lo + 2 < p->n && al[lo + 1] <= a)
            lo++;
        const double *sl = p->slope + 3 * lo, da = a - al[lo];
        c->dcl = sl[0];
        c->lin_lo_rad = al[lo] - a;
        c->lin_hi_rad = al[lo + 1] - a;
        c->dcd = sl[1];
        c->dcm = sl[2];
        *cd = p->cd[lo] + da * sl[1];
        *cm = p->cm[lo] + da * sl[2];
        return p->cl[lo] + da * sl[0];
    }
    double w = a;
    if (w < -M_PI || w >= M_PI)
        w -= 2.0 * M_PI * floor((w + M_PI) / (2.0 * M_PI));
    c->dcl = c->dcd = c->dcm = 0.0;
    c->lin_lo_rad = -INFINITY; /* the ends and the wrap: never in operation */
    c->lin_hi_rad = INFINITY;
    if (w > al[0] && w < al[p->n - 1]) {
        const size_t lo = owt_interp_segment(al, p->n, w);
        const double inv = 1.0 / (al[lo + 1] - al[lo]);
        c->dcl = (p->cl[lo + 1] - p->cl[lo]) * inv;
        c->dcd = (p->cd[lo + 1] - p->cd[lo]) * inv;
        c->dcm = (p->cm[lo + 1] - p->cm[lo]) * inv;
    }
    return aero_polar_eval(p, a, cd, cm);
}

/* ---- fast elementary functions for the windmill branch ----------------------------- */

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
/* Prandtl's factor 2/pi acos(exp(-f)) for f >= 0 (NaN passes through to libm), and *x_out =
 * exp(-f) (0 for f > 40: the factor's slope, which is proportional to it). For f > 40
 * it is 1 - 2.7e-18, i.e. 1.0 in double; for exp(-f) < 0.1 the series of asin to x^15 (the
 * first omitted term is < 2e-19) replaces acos: most elements are there for one of the two
 * factors, so libm's acos is left for the few elements nearest the tip and the hub. */
static inline double prandtl(double f, double *x_out)
{
    if (f > 40.0) {
        *x_out = 0.0;
        return 1.0;
    }
    if (!(f >= 0.0)) {
        *x_out = exp(-f);
        return 2.0 / M_PI * acos(*x_out);
    }
    double x = exp_neg(-f);
    *x_out = x;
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
            double F = 1.0, x;
            if (as > 0.0) {
                const double ft = a->c_tip[i] / as, fh = a->c_hub[i] / as;
                if (a->tip_loss && !(ft > 40.0))
                    F = prandtl(ft, &x);
                if (a->hub_loss && !(fh > 40.0))
                    F *= prandtl(fh, &x);
            }
            a->f_tab[i * (nt + 1) + k] = F;
        }
}

/* AeroDyn's a0 = 0.5 cos 45 deg (no skew) and k0 = a0 / (1 - a0) */
#define BEM_A0 0.35355339059327373
#define BEM_K0 (BEM_A0 / (1.0 - BEM_A0))

double aero_bem_residual(struct bem_ctx *c, double phi)
{
    c->evals++;
    double s, co;
    const int q1 = phi >= 0.0 && phi <= M_PI / 2;
    if (q1) {
        aero_sincos_q1(phi, &s, &co);
    } else {
        s = sin(phi);
        co = cos(phi);
    }
    double cd, cm, cl = polar_lookup(c, phi - c->theta_rad, &cd, &cm);
    c->st.phi = phi;
    c->st.sin_phi = s;
    c->st.cos_phi = co;
    c->st.cl = cl;
    c->st.cd = cd;
    c->st.cm = cm;
    c->cn = cl * co + cd * s;
    c->ct = cl * s - cd * co;
    double F = 1.0;
    if (c->f_tab && q1) { /* tabulated (legacy BEM only) */
        const double u = phi * c->f_tab_inv_rad;
        size_t k = (size_t)u;
        if (k >= c->f_tab_n)
            k = c->f_tab_n - 1;
        const double *t = c->f_tab + k, dt = t[1] - t[0], fr = u - (double)k;
        F = t[0] + fr * dt;
        c->F_phi = dt * c->f_tab_inv_rad;
        c->f_mode = 1;
        const double lo = -fr * c->f_tab_step_rad, hi = (1.0 - fr) * c->f_tab_step_rad;
        c->lin_lo_rad = lo > c->lin_lo_rad ? lo : c->lin_lo_rad;
        c->lin_hi_rad = hi < c->lin_hi_rad ? hi : c->lin_hi_rad;
    } else {
        double as = fabs(s);
        c->r_as = co / s; /* d ln|sin phi| / dphi */
        if (c->polar) { /* Prandtl with the inflow angle to the rotor plane: tan phiN = tan phi / cos(cant) */
            const double cc2 = c->cos_cant * c->cos_cant, g = s * s + co * co * cc2;
            as = fabs(s) / sqrt(g);
            c->r_as = co * cc2 / (s * g);
        }
        c->ft = c->c_tip / as;
        c->fh = c->c_hub / as;
        c->Pt = c->Ph = 1.0;
        c->xt = c->xh = 0.0;
        if (c->tip_loss && !(c->ft > 40.0)) /* else the factor is 1.0 (prandtl()) */
            c->Pt = prandtl(c->ft, &c->xt);
        if (c->hub_loss && !(c->fh > 40.0))
            c->Ph = prandtl(c->fh, &c->xh);
        F = c->Pt * c->Ph;
        c->f_mode = 2;
    }
    if (F < 1e-12) {
        F = 1e-12;
        c->f_mode = 0;
    }
    c->F = F;
    /* k = sigma' cn / (4 F sin^2 phi), k' = sigma' ct / (4 F sin phi cos phi), times the
     * polar BEM's factors in the windmill branch */
    const double g = c->sigma_p / (4.0 * F * s * s * co), gs = g * co, gc = g * s;
    c->Ak = phi > 0.0 ? gs * c->k_fac : gs;
    c->Bk = phi > 0.0 ? gc * c->kp_fac : gc;
    double k = c->Ak * c->cn, kp = c->Bk * c->ct;
    c->k = k;
    c->kp0 = kp;
    double a, iom; /* iom = 1 / (1 - a), windmill branch */
    if (c->polar && phi > 0.0) {
        if (k <= BEM_K0) {
            a = k / (1.0 + k);
            iom = 1.0 + k;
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
            iom = 1.0 / (1.0 - a);
        }
    } else if (phi > 0.0) {
        if (k <= 2.0 / 3.0) {
            a = k / (1.0 + k);
            iom = 1.0 + k;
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
            iom = 1.0 / (1.0 - a);
        }
    } else {
        a = k > 1.0 ? k / (k - 1.0) : 0.0;
        iom = 0.0; /* unused */
    }
    c->st.a = a;
    c->st.ap = kp / (1.0 - kp);
    c->iom = iom;
    if (phi > 0.0)
        return s * iom - co * c->vx_vy * (1.0 - kp);
    return s * (1.0 - k) - co * c->vx_vy * (1.0 - kp);
}

/* The derivatives of the last evaluation (c->st) in the windmill branch phi in (0, pi/2):
 * of the residual R and the inductions a, a' with respect to phi at fixed inflow and section
 * pitch (R_phi: the Newton slope) and with respect to theta at fixed phi (theta enters only
 * through alpha = phi - theta in the polar). Forward differentiation of bem_residual, branch
 * for branch: the polar's segment slopes, the loss factor's slope (the table's segment, or
 * the evaluated factors' own), k = Ak cn and k' = Bk ct, the induction of each branch (the
 * momentum a = k / (1 + k), Buhl's, AeroDyn's empirical thrust with its k' scaling H).
 * Returns -1 outside the branch or on a non-finite slope (tests/aero/test_aero_slopes.c
 * checks them against central differences of the residual). */
int aero_residual_slopes(const struct bem_ctx *c, struct bem_slopes *o)
{
    const double phi = c->st.phi, s = c->st.sin_phi, co = c->st.cos_phi;
    if (!(phi > 0.0 && phi < M_PI / 2))
        return -1;
    /* cn = cl cos + cd sin, ct = cl sin - cd cos; d/dtheta = -(un, ut) */
    const double un = c->dcl * co + c->dcd * s, ut = c->dcl * s - c->dcd * co;
    const double cn_p = un - c->ct, ct_p = ut + c->cn;
    double F_p = 0.0;
    if (c->f_mode == 1) {
        F_p = c->F_phi;
    } else if (c->f_mode == 2) { /* dP/dphi = 2/pi x / sqrt(1 - x^2) df/dphi, df = -f r_as */
        const double dt =
            c->xt > 0.0 ? -(2.0 / M_PI) * c->xt / sqrt(1.0 - c->xt * c->xt) * c->ft * c->r_as : 0.0;
        const double dh =
            c->xh > 0.0 ? -(2.0 / M_PI) * c->xh / sqrt(1.0 - c->xh * c->xh) * c->fh * c->r_as : 0.0;
        F_p = dt * c->Ph + c->Pt * dh;
    }
    const double F = c->F, gF = F_p / F, k = c->k, kp0 = c->kp0, a = c->st.a;
    const double cot = co / s, tn = s / co;
    const double k_p = c->Ak * cn_p - k * (gF + 2.0 * cot), k_t = -c->Ak * un;
    const double kp0_p = c->Bk * ct_p - kp0 * (gF + cot - tn), kp0_t = -c->Bk * ut;
    double a_k, a_F = 0.0, H = 1.0, H_a = 0.0, H_F = 0.0;
    if (k <= (c->polar ? BEM_K0 : 2.0 / 3.0)) {
        a_k = 1.0 / ((1.0 + k) * (1.0 + k));
    } else if (c->polar) { /* AeroDyn's empirical thrust: the c's depend on F alone */
        const double den = (1.0 - BEM_A0) * (1.0 - BEM_A0), A02 = BEM_A0 * BEM_A0;
        const double ct1 = fmax(1.0, 1.99995 * F), ct1_F = 1.99995 * F > 1.0 ? 1.99995 : 0.0;
        const double c2 = (ct1 - 4.0 * F * den) / den, c2_F = (ct1_F - 4.0 * den) / den;
        const double c1 = 2.0 * (2.0 * F * A02 - ct1 * BEM_A0 - 4.0 * F * BEM_A0 + 2.0 * F) / den;
        const double c1_F = 2.0 * (2.0 * A02 - ct1_F * BEM_A0 - 4.0 * BEM_A0 + 2.0) / den;
        const double c0 = ct1 * A02 / den, c0_F = ct1_F * A02 / den;
        const double A = 4.0 * F * k, A_k = 4.0 * F, A_F = 4.0 * k;
        const double y3 = 2.0 * (A - c2), cs = c2 + c1 + c0, cs_F = c2_F + c1_F + c0_F;
        double y2 = 4.0 * A * cs + c1 * c1 - 4.0 * c0 * c2, y2_k = 4.0 * A_k * cs,
               y2_F = 4.0 * A_F * cs + 4.0 * A * cs_F + 2.0 * c1 * c1_F -
                      4.0 * (c0_F * c2 + c0 * c2_F);
        if (y2 < 0.0)
            y2 = y2_k = y2_F = 0.0;
        if (fabs(y3) < 1e-12) {
            const double w = 1.0 / (4.0 * y2 * sqrt(y2));
            a_k = y2_k * w;
            a_F = y2_F * w;
        } else {
            const double h2 = y2 > 0.0 ? 1.0 / (2.0 * sqrt(y2)) : 0.0;
            a_k = (2.0 * A_k - y2_k * h2 - a * 2.0 * A_k) / y3;
            a_F = (2.0 * A_F + c1_F - y2_F * h2 - a * 2.0 * (A_F - c2_F)) / y3;
        }
        if (a > BEM_A0 && a <= 1.0) {
            const double D = c0 + c1 * a + c2 * a * a;
            H = 4.0 * a * (1.0 - a) * F / D;
            H_a = (4.0 * (1.0 - 2.0 * a) * F - H * (c1 + 2.0 * c2 * a)) / D;
            H_F = (4.0 * a * (1.0 - a) - H * (c0_F + c1_F * a + c2_F * a * a)) / D;
        }
    } else { /* Buhl: d g1, g2, g3 / dk = 2F each */
        const double g3 = 2.0 * F * k - (25.0 / 9.0 - 2.0 * F);
        double g2 = 2.0 * F * k - F * (4.0 / 3.0 - F), g2_k = 2.0 * F,
               g2_F = 2.0 * k - 4.0 / 3.0 + 2.0 * F;
        if (g2 < 0.0)
            g2 = g2_k = g2_F = 0.0;
        if (fabs(g3) < 1e-6) {
            const double w = 1.0 / (4.0 * g2 * sqrt(g2));
            a_k = g2_k * w;
            a_F = g2_F * w;
        } else {
            const double h2 = g2 > 0.0 ? 1.0 / (2.0 * sqrt(g2)) : 0.0;
            a_k = (2.0 * F - g2_k * h2 - a * 2.0 * F) / g3;
            a_F = (2.0 * k + 1.0 - g2_F * h2 - a * (2.0 * k + 2.0)) / g3;
        }
    }
    const double a_p = a_k * k_p + a_F * F_p, a_t = a_k * k_t;
    const double kp = kp0 * H, kp_p = kp0_p * H + kp0 * (H_a * a_p + H_F * F_p),
                 kp_t = kp0_t * H + kp0 * H_a * a_t;
    const double iom = c->iom, okp = 1.0 - kp, iokp2 = 1.0 / (okp * okp), lam = c->vx_vy,
                 s_om2 = s * iom * iom, co_lam = co * lam;
    o->R_phi = co * iom + s_om2 * a_p + s * lam * okp + co_lam * kp_p;
    o->R_th = s_om2 * a_t + co_lam * kp_t;
    o->a_phi = a_p;
    o->a_th = a_t;
    o->ap_phi = kp_p * iokp2;
    o->ap_th = kp_t * iokp2;
    /* one test for all six: a sum of finite values is finite (they are far from overflow) */
    return isfinite(o->R_phi + o->R_th + a_p + a_t + o->ap_phi + o->ap_th) && o->R_phi != 0.0 ? 0
                                                                                              : -1;
}
