/* bem_solve.c: one blade element of the BEM rotor (owt/aero.h; the loads of the rotor are
 * assembled in bem.c).
 *
 * Induction is solved with Ning's single-equation residual in the inflow angle phi
 * (S. A. Ning, "A simple solution method for the blade element momentum equations with
 * guaranteed convergence", Wind Energy 17, 2014; the CCBlade formulation; bem_residual.c):
 * for phi in (0, pi/2] (windmill), else [-pi/4, 0) (propeller brake), else (pi/2, pi), with
 * Prandtl tip and hub loss and Buhl's high-induction correction. Solved per element by
 * Newton with the residual's analytic slope (newton_solve), started from the element's last
 * root moved by its linear prediction, falling back to Ning's brackets with Brent's method
 * (bem_solve) whenever it leaves the windmill branch or stalls. Also the element's loads,
 * and their linear dependence on the inflow and section pitch (the spread solve's hold).
 * docs/model-aero.md gives every choice and the accuracy against the IEA-22 steady
 * states. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "aero_impl.h"
#include "bem_math.h"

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
        fb = aero_bem_residual(c, b);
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
        flo = aero_bem_residual(c, lo);
        fhi = aero_bem_residual(c, hi);
        if (flo * fhi <= 0.0)
            return brent(c, lo, hi, flo, fhi, phi_out);
    }
    lo = eps;
    hi = M_PI / 2;
    flo = aero_bem_residual(c, lo);
    fhi = aero_bem_residual(c, hi);
    if (flo * fhi > 0.0) {
        double f1 = aero_bem_residual(c, -M_PI / 4), f2 = aero_bem_residual(c, -eps);
        if (f1 < 0.0 && f2 > 0.0) {
            lo = -M_PI / 4;
            hi = -eps;
            flo = f1;
            fhi = f2;
        } else {
            lo = M_PI / 2;
            hi = M_PI - eps;
            flo = aero_bem_residual(c, lo);
            fhi = aero_bem_residual(c, hi);
            if (flo * fhi > 0.0)
                return -1;
        }
    }
    return brent(c, lo, hi, flo, fhi, phi_out);
}

/* Warm-started Newton with the analytic slope (aero_residual_slopes): from phi x in (0, pi/2)
 * each step is d = -R / R_phi. Converged when the step d is <= BEM_PHI_TOL_RAD, or <=
 * BEM_PHI_TOL_LIN_RAD with x + d inside the polar's and the loss table's segments of x (the
 * residual is smooth there, the root then within ~R''/R' d^2 / 2 of x + d): the context
 * holds the state at the last evaluated point x (no re-evaluation), *d_out = d (the root is
 * x + d to second order) and *sl the slopes at x (the caller moves the loads to x + d along
 * their own slope). Returns -1 (the caller falls back to the bracketed Brent) when a step
 * would leave the windmill interval (0, pi/2), is larger than BEM_NEWTON_STEP_MAX_RAD, the
 * residual or its slope is not finite, or BEM_NEWTON_EVALS evaluations do not converge. */
#define BEM_PHI_TOL_RAD 1e-5
#define BEM_PHI_TOL_LIN_RAD 1e-4
#define BEM_NEWTON_STEP_MAX_RAD 0.05
#define BEM_NEWTON_EVALS 6
#define BEM_PHI_EPS 1e-6

static int newton_solve(struct bem_ctx *c, double x, double *d_out, struct bem_slopes *sl)
{
    for (int it = 0; it < BEM_NEWTON_EVALS; it++) {
        const double f = aero_bem_residual(c, x);
        if (!isfinite(f) || aero_residual_slopes(c, sl) != 0)
            return -1;
        const double d = -f / sl->R_phi;
        if (fabs(d) <= BEM_PHI_TOL_RAD ||
            (fabs(d) <= BEM_PHI_TOL_LIN_RAD && d >= c->lin_lo_rad && d <= c->lin_hi_rad)) {
            *d_out = d;
            return 0;
        }
        if (fabs(d) > BEM_NEWTON_STEP_MAX_RAD)
            return -1;
        x += d;
        if (!(x > BEM_PHI_EPS && x < M_PI / 2))
            return -1;
    }
    return -1;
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
        double sa, ca;
        aero_sincos_signed(st->phi - theta, &sa, &ca);
        double cnc = cl * ca + cd * sa;
        L[2] = q * ch * ch * (st->cm + cnc * a->arm_frac[i]);
    }
}

/* state_loads with the loads' derivatives at the state of the last evaluation (c->st, its
 * slopes sl): dl with respect to phi at fixed inflow and theta, dlth with respect to theta
 * at fixed phi (through the polar and the inductions; q = rho/2 ((vx (1 - a))^2 + (vy (1 +
 * a'))^2)). */
static void state_load_slopes(const struct owt_aero *a, size_t i, double vx, double vy,
                              double theta, const struct bem_ctx *c, const struct bem_slopes *sl,
                              double L[3], double dl[3], double dlth[3])
{
    const struct bem_state *st = &c->st;
    const double wx = vx * (1.0 - st->a), wy = vy * (1.0 + st->ap);
    const double q = 0.5 * a->rho_kgpm3 * (wx * wx + wy * wy);
    const double q_p = a->rho_kgpm3 * (wy * vy * sl->ap_phi - wx * vx * sl->a_phi),
                 q_t = a->rho_kgpm3 * (wy * vy * sl->ap_th - wx * vx * sl->a_th);
    const double ch = a->chord_m[i], cl = st->cl, cd = st->cd, s = st->sin_phi, co = st->cos_phi;
    const double cn = cl * co + cd * s, ct = cl * s - cd * co;
    const double un = c->dcl * co + c->dcd * s, ut = c->dcl * s - c->dcd * co;
    L[0] = cn * q * ch;
    L[1] = ct * q * ch;
    dl[0] = ch * ((un - ct) * q + cn * q_p);
    dl[1] = ch * ((ut + cn) * q + ct * q_p);
    dlth[0] = ch * (cn * q_t - un * q);
    dlth[1] = ch * (ct * q_t - ut * q);
    L[2] = dl[2] = dlth[2] = 0.0;
    if (a->torsion_passes > 0) {
        double sa, ca;
        aero_sincos_signed(st->phi - theta, &sa, &ca);
        const double cnc = cl * ca + cd * sa, cnc_a = c->dcl * ca - cl * sa + c->dcd * sa + cd * ca;
        const double m = st->cm + cnc * a->arm_frac[i], m_a = c->dcm + cnc_a * a->arm_frac[i];
        const double ch2 = ch * ch;
        L[2] = q * ch2 * m;
        dl[2] = ch2 * (q_p * m + q * m_a);
        dlth[2] = ch2 * (q_t * m - q * m_a);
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
    double sum = 0.0;
    for (int k = 0; k < 9; k++)
        sum += jac[k];
    if (!isfinite(sum)) /* rare: one test for the nine in the common case */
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
    const double f1 = aero_bem_residual(c, phi);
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

/* The warm start of the next solve of the element: the root phi, and its linear dependence
 * on lambda = vx / vy and theta by the implicit function theorem (R_lambda = -cos(phi) (1 -
 * k') = -cos(phi) / (1 + a')), from the slopes at the state c->st. */
static void warm_store(struct aero_warm *w, const struct bem_ctx *c, const struct bem_slopes *sl,
                       double phi, double theta)
{
    w->phi_rad = phi;
    w->lam = c->vx_vy;
    w->th_rad = theta;
    w->dphi_dlam = c->st.cos_phi / ((1.0 + c->st.ap) * sl->R_phi);
    w->dphi_dth = -sl->R_th / sl->R_phi;
}

/* The fallback of solve_element_bem: Brent on Ning's brackets (from guess, or the full
 * bracket). Returns 0 with the state at a root in the windmill branch and its slopes *sl
 * (the caller's common path); else 1 with L (and jac) set: a root outside the windmill
 * branch (the slopes by central differences, no warm start), or no root (*bad = 1: loads
 * without induction). */
static int solve_bracketed(struct owt_aero *a, struct bem_ctx *c, struct aero_warm *w, size_t i,
                           double vx, double vy, double theta, double guess, struct bem_slopes *sl,
                           double L[3], double *jac, int *bad)
{
    double phi;
    *bad = 0;
    if (bem_solve(c, guess, &phi) == 0) {
        (void)aero_bem_residual(c, phi); /* the state at the root */
        if (aero_residual_slopes(c, sl) == 0)
            return 0;
        /* outside the windmill branch: the slopes at the root by a step of 1e-7 rad */
        if (jac) {
            const double h = 1e-7;
            double f1 = aero_bem_residual(c, phi + h), l1[3], l0[3], dl0[3], dlth[3];
            struct bem_state s1 = c->st;
            double f0 = aero_bem_residual(c, phi);
            state_loads(a, i, vx, vy, theta, &s1, l1);
            state_loads(a, i, vx, vy, theta, &c->st, l0);
            for (int k = 0; k < 3; k++)
                dl0[k] = (l1[k] - l0[k]) / h;
            double dRth;
            theta_slopes(a, c, i, vx, vy, theta, phi, f0, &dRth, dlth);
            bem_jac(&c->st, vx, vy, (f1 - f0) / h, dl0, l0, dRth, dlth, jac);
        }
    } else {
        *bad = 1; /* counted and reported; loads without induction */
        phi = atan2(vx, vy);
        (void)aero_bem_residual(c, phi);
        c->st.a = c->st.ap = 0.0;
    }
    w->phi_rad = phi; /* a warm start only from the windmill branch */
    w->dphi_dlam = w->dphi_dth = 0.0;
    state_loads(a, i, vx, vy, theta, &c->st, L);
    if (jac && *bad)
        bare_jac(a, c, i, vx, vy, theta, jac);
    return 1;
}

/* The residual's context for element i at section pitch theta. */
static void ctx_element(const struct owt_aero *a, struct bem_ctx *c, size_t i, double theta)
{
    c->theta_rad = theta;
    c->sigma_p = a->sigma_p[i];
    c->k_fac = c->kp_fac = 1.0;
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
    c->f_tab_step_rad = a->f_tab_step_rad;
    c->pol = &a->pol[i];
}

int aero_element_slopes(struct owt_aero *a, size_t i, double vx, double vy, double theta,
                        double phi, struct aero_slope_probe *o)
{
    struct bem_ctx c = {.tip_loss = a->tip_loss, .hub_loss = a->hub_loss, .polar = a->bem_polar};
    struct bem_slopes sl;
    ctx_element(a, &c, i, theta);
    c.vx = vx;
    c.vy = vy;
    c.vx_vy = vx / vy;
    o->R = aero_bem_residual(&c, phi);
    o->a = c.st.a;
    o->ap = c.st.ap;
    o->k = c.k;
    if (aero_residual_slopes(&c, &sl))
        return -1;
    o->d[0] = sl.R_phi;
    o->d[1] = sl.R_th;
    o->d[2] = sl.a_phi;
    o->d[3] = sl.a_th;
    o->d[4] = sl.ap_phi;
    o->d[5] = sl.ap_th;
    state_load_slopes(a, i, vx, vy, theta, &c, &sl, o->L, o->dl, o->dlth);
    return 0;
}

/* One element: loads L = {pn, pt, moment} per length. Returns 1 when the root find failed.
 * Newton starts from the element's last root moved by its linear prediction to this call's
 * lambda and theta (struct aero_warm); at convergence the loads at the last point x are
 * moved to the root estimate x + d along their analytic slope: second order in the angle
 * tolerance. Exact mode: Brent on the full bracket, no warm start. */
static int solve_element_bem(struct owt_aero *a, struct bem_ctx *c, int j, size_t i, double vx,
                             double vy, double theta, double L[3], double *jac)
{
    ctx_element(a, c, i, theta);
    struct aero_warm *w = &a->warm[j][i];
    if (!(vx > 1e-3 && vy > 1e-3)) {
        /* no meaningful momentum balance (inflow reversed): the bare airfoil in the
         * geometric inflow, no induction */
        w->phi_rad = -1.0;
        bare_loads(a, c, i, vx, vy, theta, L);
        if (jac)
            bare_jac(a, c, i, vx, vy, theta, jac);
        return 0;
    }
    c->vx = vx;
    c->vy = vy;
    c->vx_vy = vx / vy;
    /* exact (owt_aero_set_exact): no warm start, the full bracket, Brent to rounding, so the
     * loads are a function of this call's inputs alone */
    double guess = -1.0, d = 0.0;
    if (!a->exact && w->phi_rad > BEM_PHI_EPS && w->phi_rad < M_PI / 2) {
        guess = w->phi_rad + w->dphi_dlam * (c->vx_vy - w->lam) + w->dphi_dth * (theta - w->th_rad);
        if (!(guess > BEM_PHI_EPS && guess < M_PI / 2))
            guess = w->phi_rad;
    }
    struct bem_slopes sl;
    if (!(guess > 0.0 && newton_solve(c, guess, &d, &sl) == 0)) {
        int bad;
        d = 0.0; /* Brent: the state is at the root */
        if (solve_bracketed(a, c, w, i, vx, vy, theta, guess, &sl, L, jac, &bad))
            return bad;
    }
    double dl[3], dlth[3];
    state_load_slopes(a, i, vx, vy, theta, c, &sl, L, dl, dlth);
    for (int k = 0; k < 3; k++)
        L[k] += d * dl[k];
    /* the next call starts from the root estimate, so repeated calls with the same input keep
     * converging */
    warm_store(w, c, &sl, c->st.phi + d, theta);
    if (jac) /* at the last point x */
        bem_jac(&c->st, vx, vy, sl.R_phi, dl, L, sl.R_th, dlth, jac);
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
        a->warm[j][i].phi_rad = -1.0;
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
