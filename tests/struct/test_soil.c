/* test_soil: p-y curves against hand evaluations of the formulas (docs/design.md 1.3), the initial
 * modulus cap, oddness, plateaus, generalized forces of eq (26) against closed-form
 * integrals, the tangent against finite differences, the damping dashpot, the config files. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "owt/cfg.h"
#include "owt/soil.h"

static const double D = 10.0, L = 45.0;

static struct owt_soil_layer soft_clay(void)
{
    struct owt_soil_layer l;
    memset(&l, 0, sizeof l);
    l.kind = OWT_SOIL_SOFT_CLAY;
    l.top_m = 0;
    l.bottom_m = 45;
    l.gamma_eff_Npm3 = 9600;
    l.cu_Pa = 70000;
    l.eps50_ratio = 0.007;
    l.J_ratio = 0.5;
    l.epy_cu_ratio = 500;
    return l;
}

/* Matlock p_u written out independently of soil.c. */
static double matlock_pu(double X, double g, double cu, double J)
{
    double a = (3.0 + g * X / cu + J * X / D) * cu * D, b = 9.0 * cu * D;
    return a < b ? a : b;
}

static void test_soft_clay(void)
{
    struct owt_soil_layer l = soft_clay();
    const double yc = 2.5 * 0.007 * D; /* 0.175 m */
    const double depths[] = {0.0, 5.0, 20.0, 40.0};
    const double ys[] = {0.1, 0.5, 1.0, 1.39};
    for (size_t i = 0; i < 4; i++) {
        struct owt_soil_spring sp;
        CHECK_OK(owt_soil_spring_at(&l, depths[i], D, L, &sp));
        double pu = matlock_pu(depths[i], 9600, 70000, 0.5);
        CHECK_REL(sp.pu_Npm, pu, 1e-14); /* same arithmetic, rounding only */
        CHECK_REL(sp.yref_m, yc, 1e-14);
        for (size_t j = 0; j < 4; j++) {
            double kt, p = owt_soil_curve_Npm(&sp, ys[j], &kt);
            double want = 0.5 * pu * cbrt(ys[j] / yc);
            /* pow(x, 1/3) in soil.c vs cbrt here: a few ulp */
            CHECK_REL(p, want, 1e-13);
            CHECK_REL(kt, want / (3.0 * ys[j]), 1e-13);
            CHECK_REL(owt_soil_curve_Npm(&sp, -ys[j], NULL), -p, 0.0); /* odd, exactly */
        }
        /* plateau: continuous at 8 y_c (1/2 * 8^(1/3) = 1) and flat beyond */
        CHECK_REL(owt_soil_curve_Npm(&sp, 8.0 * yc * (1 - 1e-12), NULL), pu, 1e-11);
        double kt;
        CHECK_REL(owt_soil_curve_Npm(&sp, 8.0 * yc * 1.0001, &kt), pu, 0.0);
        CHECK_NEAR(kt, 0.0, 0.0);
        CHECK_REL(owt_soil_curve_Npm(&sp, -5.0, NULL), -pu, 0.0);
    }
    /* Paper values at the mudline and at depth: p_u(0) = 3 c_u D = 2.1 MN/m, 9 c_u D = 6.3 MN/m
     * below X_r = 6 c_u / (gamma' + J c_u / D) = 420000/13100 = 32.06 m. */
    struct owt_soil_spring sp;
    owt_soil_spring_at(&l, 0.0, D, L, &sp);
    CHECK_REL(sp.pu_Npm, 2.1e6, 1e-15);
    owt_soil_spring_at(&l, 33.0, D, L, &sp);
    CHECK_REL(sp.pu_Npm, 6.3e6, 1e-15);
    owt_soil_spring_at(&l, 32.0, D, L, &sp);
    CHECK(sp.pu_Npm < 6.3e6);
}

/* Cap: independent bisection for the intersection of E_py*y with the power law. */
static double bisect_cap(double k, double pu, double yref, double n)
{
    double lo = 1e-12, hi = 10.0;
    for (int i = 0; i < 200; i++) {
        double m = 0.5 * (lo + hi);
        if (k * m < 0.5 * pu * pow(m / yref, n))
            lo = m;
        else
            hi = m;
    }
    return 0.5 * (lo + hi);
}

static void test_cap(void)
{
    struct owt_soil_layer l = soft_clay();
    const double depths[] = {0.0, 10.0, 40.0};
    for (size_t i = 0; i < 3; i++) {
        struct owt_soil_spring sp;
        owt_soil_spring_at(&l, depths[i], D, L, &sp);
        const double k = 500.0 * 70000.0;
        CHECK_REL(sp.kini_Npm2, k, 1e-15);
        double yc = bisect_cap(k, sp.pu_Npm, sp.yref_m, 1.0 / 3.0);
        CHECK_REL(sp.ycap_m, yc, 1e-10); /* bisection to 2^-200: limited by rounding of pow */
        double kt;
        /* linear branch: p = k y, slope k */
        double p = owt_soil_curve_Npm(&sp, 0.5 * yc, &kt);
        CHECK_REL(p, k * 0.5 * yc, 1e-15);
        CHECK_REL(kt, k, 0.0);
        p = owt_soil_curve_Npm(&sp, 1e-9, &kt);
        CHECK_REL(p, k * 1e-9, 1e-15);
        /* continuity across y_cap: the jump is below 1e-9 relative (both sides evaluated 1e-12
         * relative apart, the curve's slope there is k/3) */
        double below = owt_soil_curve_Npm(&sp, yc * (1 - 1e-12), NULL);
        double above = owt_soil_curve_Npm(&sp, yc * (1 + 1e-12), NULL);
        CHECK_REL(above, below, 1e-9);
        /* slope above the cap is the power law's (1/3) p / y: one third of the cap modulus */
        owt_soil_curve_Npm(&sp, yc * (1 + 1e-9), &kt);
        CHECK_REL(kt, k / 3.0, 1e-6);
    }
    /* Cap start for the paper's soil: deep springs ycap = y_c (p_u/(2 k y_c))^1.5 = 64.6 mm,
     * mudline 12.4 mm (documented in docs/model-soil-waves.md). */
    struct owt_soil_spring sp;
    owt_soil_spring_at(&l, 40.0, D, L, &sp);
    CHECK_NEAR(sp.ycap_m, 0.0646, 5e-4);
    owt_soil_spring_at(&l, 0.0, D, L, &sp);
    CHECK_NEAR(sp.ycap_m, 0.0124, 5e-4);
    /* A very stiff cap that would meet the plateau: with a tiny modulus the line reaches p_u
     * after 8 y_c, so the cap ends at p_u / k. */
    l.epy_cu_ratio = 5.0;
    owt_soil_spring_at(&l, 40.0, D, L, &sp);
    CHECK_REL(sp.ycap_m, 6.3e6 / (5.0 * 70000.0), 1e-15);
    CHECK_REL(owt_soil_curve_Npm(&sp, sp.ycap_m * 0.5, NULL), 0.5 * 6.3e6, 1e-14);
    CHECK_REL(owt_soil_curve_Npm(&sp, sp.ycap_m * 1.5, NULL), 6.3e6, 0.0);
}

static void test_stiff_clay(void)
{
    struct owt_soil_layer l = soft_clay();
    l.kind = OWT_SOIL_STIFF_CLAY;
    l.cu_Pa = 150000;
    l.eps50_ratio = 0.005;
    l.gamma_eff_Npm3 = 10000;
    const double y50 = 2.5 * 0.005 * D;
    const double depths[] = {2.0, 15.0, 44.0};
    const double ys[] = {0.2, 0.6, 1.9};
    for (size_t i = 0; i < 3; i++) {
        struct owt_soil_spring sp;
        owt_soil_spring_at(&l, depths[i], D, L, &sp);
        double pu = matlock_pu(depths[i], 10000, 150000, 0.5);
        CHECK_REL(sp.pu_Npm, pu, 1e-14);
        for (size_t j = 0; j < 3; j++) {
            CHECK(ys[j] > sp.ycap_m);
            double want = 0.5 * pu * sqrt(sqrt(ys[j] / y50));
            double kt, p = owt_soil_curve_Npm(&sp, ys[j], &kt);
            CHECK_REL(p, want, 1e-13);
            CHECK_REL(kt, 0.25 * want / ys[j], 1e-13);
            CHECK_REL(owt_soil_curve_Npm(&sp, -ys[j], NULL), -p, 0.0);
        }
        /* plateau at 16 y50 (1/2 * 16^(1/4) = 1) */
        CHECK_REL(owt_soil_curve_Npm(&sp, 16 * y50 * (1 - 1e-12), NULL), pu, 1e-11);
        CHECK_REL(owt_soil_curve_Npm(&sp, 16 * y50 * 1.01, NULL), pu, 0.0);
        double yc = bisect_cap(sp.kini_Npm2, pu, y50, 0.25);
        CHECK_REL(sp.ycap_m, yc, 1e-10);
        CHECK_REL(owt_soil_curve_Npm(&sp, yc * (1 + 1e-12), NULL),
                  owt_soil_curve_Npm(&sp, yc * (1 - 1e-12), NULL), 1e-9);
    }
}

static void test_sand(void)
{
    struct owt_soil_layer l;
    memset(&l, 0, sizeof l);
    l.kind = OWT_SOIL_SAND;
    l.top_m = 0;
    l.bottom_m = 45;
    l.gamma_eff_Npm3 = 10000;
    l.phi_rad = 35.0 * M_PI / 180.0;
    l.k_Npm3 = 16.3e6;
    /* API RP 2GEO coefficients, written out here from Reese et al. (1974) with
     * phi = 35 deg: alpha = 17.5 deg, beta = 62.5 deg. */
    double phi = l.phi_rad, al = phi / 2, be = M_PI / 4 + phi / 2, K0 = 0.4;
    double Ka = pow(tan(M_PI / 4 - phi / 2), 2); /* = (1 - sin)/(1 + sin) */
    double C1 = K0 * tan(phi) * sin(be) / (tan(be - phi) * cos(al)) +
                pow(tan(be), 2) * tan(al) / tan(be - phi) +
                K0 * tan(be) * (tan(phi) * sin(be) - tan(al));
    double C2 = tan(be) / tan(be - phi) - Ka;
    double C3 = Ka * (pow(tan(be), 8) - 1) + K0 * tan(phi) * pow(tan(be), 4);
    /* API RP 2GEO Fig. 8.5-1 reads C1 ~ 3.0, C2 ~ 3.4, C3 ~ 53 at 35 deg: a chart reading, 5 % */
    CHECK_REL(C1, 2.97, 0.05);
    CHECK_REL(C2, 3.42, 0.05);
    CHECK_REL(C3, 52.6, 0.05);
    const double depths[] = {2.0, 10.0, 30.0};
    const double ys[] = {0.005, 0.05, 0.3};
    for (size_t i = 0; i < 3; i++) {
        double X = depths[i];
        double pus = (C1 * X + C2 * D) * 10000 * X, pud = C3 * D * 10000 * X;
        double pu = pus < pud ? pus : pud;
        double A = fmax(3.0 - 0.8 * X / D, 0.9);
        struct owt_soil_spring sp;
        owt_soil_spring_at(&l, X, D, L, &sp);
        CHECK_REL(sp.pu_Npm, pu, 1e-13);
        CHECK_REL(sp.a_ratio, A, 1e-15);
        for (size_t j = 0; j < 3; j++) {
            double kt, p = owt_soil_curve_Npm(&sp, ys[j], &kt);
            double arg = 16.3e6 * X * ys[j] / (A * pu);
            CHECK_REL(p, A * pu * tanh(arg), 1e-13);
            CHECK_REL(kt, 16.3e6 * X / pow(cosh(arg), 2), 1e-12);
            CHECK_REL(owt_soil_curve_Npm(&sp, -ys[j], NULL), -p, 0.0);
        }
        /* plateau A p_u, initial slope k X (finite: no cap needed) */
        CHECK_REL(owt_soil_curve_Npm(&sp, 50.0, NULL), A * pu, 1e-15);
        double kt;
        owt_soil_curve_Npm(&sp, 0.0, &kt);
        CHECK_REL(kt, 16.3e6 * X, 1e-15);
    }
    l.cyclic = 1;
    struct owt_soil_spring sp;
    owt_soil_spring_at(&l, 2.0, D, L, &sp);
    CHECK_REL(sp.a_ratio, 0.9, 0.0);
}

static void uniform_clay(struct owt_soil *s, double xi)
{
    struct owt_soil_params p;
    owt_soil_params_default(&p);
    p.n_layers = 1;
    p.layers[0] = soft_clay();
    p.damping_ratio = xi;
    struct owt_diag d;
    CHECK_OK(owt_soil_init(&p, s, &d));
}

static struct owt_soil soil_; /* 20 kB: not on the stack */

static void test_genforce_translation(void)
{
    struct owt_soil *s = &soil_;
    uniform_clay(s, 0.0);
    CHECK(s->n_springs >= 48);
    /* Pure translation y0 = 0.1 m in x: above every cap (max 64.6 mm), below 8 y_c = 1.4 m, so
     * p(X) = p_u(X)/2 (y0/y_c)^(1/3) everywhere; p_u is linear a + bX above X_r, 9 c_u D below. */
    const double y0 = 0.1, yc = 0.175, cu = 70000, g = 9600, J = 0.5;
    const double a = 3 * cu * D, b = g * D + J * cu, Xr = 6 * cu / (g + J * cu / D);
    const double pmax = 9 * cu * D;
    double I0 = a * Xr + b * Xr * Xr / 2 + pmax * (L - Xr); /* int p_u dX */
    /* int p_u z dX with z = L - X */
    double I1 = a * L * Xr - a * Xr * Xr / 2 + b * L * Xr * Xr / 2 - b * Xr * Xr * Xr / 3 +
                pmax * (L - Xr) * (L - Xr) / 2;
    double f = 0.5 * cbrt(y0 / yc);
    double q[4] = {y0, 0, 0, 0}, Q[4];
    owt_soil_genforce(s, q, NULL, 1.0, Q);
    /* 4-point Gauss per element, element boundary at X_r: exact for the piecewise linear
     * integrand up to rounding over ~50 terms */
    CHECK_REL(Q[OWT_SOIL_Q9], -f * I0, 1e-12);
    CHECK_REL(Q[OWT_SOIL_Q11], -f * I1, 1e-12);
    CHECK_NEAR(Q[OWT_SOIL_Q10], 0.0, 0.0);
    CHECK_NEAR(Q[OWT_SOIL_Q12], 0.0, 0.0);
    /* Same in y: Q10 = int p_y dz, Q12 = -int p_y z dz (p_y = -p opposing u_y = q10) */
    double qy[4] = {0, y0, 0, 0};
    owt_soil_genforce(s, qy, NULL, 1.0, Q);
    CHECK_REL(Q[OWT_SOIL_Q10], -f * I0, 1e-12);
    CHECK_REL(Q[OWT_SOIL_Q12], f * I1, 1e-12);
    CHECK_NEAR(Q[OWT_SOIL_Q9], 0.0, 0.0);
    /* Biaxial rule: translation of magnitude y0 at 30 deg gives the uniaxial force directed
     * against the displacement. */
    double c = cos(M_PI / 6), sn = sin(M_PI / 6);
    double qd[4] = {y0 * c, y0 * sn, 0, 0};
    owt_soil_genforce(s, qd, NULL, 1.0, Q);
    CHECK_REL(Q[OWT_SOIL_Q9], -f * I0 * c, 1e-12);
    CHECK_REL(Q[OWT_SOIL_Q10], -f * I0 * sn, 1e-12);
    /* All on the plateau (y = 3 m > 8 y_c): Q9 = -int p_u */
    double qp[4] = {3.0, 0, 0, 0};
    owt_soil_genforce(s, qp, NULL, 1.0, Q);
    CHECK_REL(Q[OWT_SOIL_Q9], -I0, 1e-12);
    /* Mudline output: total force and the moment of the reaction about the mudline point */
    struct owt_soil_out out;
    owt_soil_output(s, q, NULL, 1.0, &out);
    CHECK_REL(out.force_x_N, -f * I0, 1e-12);
    CHECK_REL(out.moment_y_Nm, -f * (I1 - L * I0), 1e-12);
    CHECK_REL(out.disp_x_m, y0, 0.0);
    CHECK(out.p_top_Npm > 0.5 * 2.1e6 * cbrt(y0 / yc) * 0.99 &&
          out.p_top_Npm < 0.5 * matlock_pu(2.0, g, cu, J) * cbrt(y0 / yc));
    /* Small translation inside every cap (1 mm < 12.4 mm): linear, Q9 = -E_py L y */
    double qs[4] = {1e-3, 0, 0, 0};
    owt_soil_genforce(s, qs, NULL, 1.0, Q);
    CHECK_REL(Q[OWT_SOIL_Q9], -500 * cu * L * 1e-3, 1e-13);
    CHECK_REL(Q[OWT_SOIL_Q11], -500 * cu * L * L / 2 * 1e-3, 1e-13);
}

/* Two layers (soft clay 0-10 m over sand 10-45 m), translation far past every plateau:
 * Q9 = -(int_0^10 p_u,clay dX + int_10^45 A p_u,sand dX), Q11 likewise with z = L - X. The
 * reference is a fine midpoint rule written here (independent of the element placement);
 * sand p_u uses the depth below the mudline, not below the layer top (API). */
static void test_layers(void)
{
    struct owt_soil_params p;
    owt_soil_params_default(&p);
    p.n_layers = 2;
    p.layers[0] = soft_clay();
    p.layers[0].bottom_m = 10;
    memset(&p.layers[1], 0, sizeof p.layers[1]);
    p.layers[1].kind = OWT_SOIL_SAND;
    p.layers[1].top_m = 10;
    p.layers[1].bottom_m = 50; /* past the tip: cut at L */
    p.layers[1].gamma_eff_Npm3 = 10000;
    p.layers[1].phi_rad = 35.0 * M_PI / 180.0;
    p.layers[1].k_Npm3 = 16.3e6;
    struct owt_diag d;
    CHECK_OK(owt_soil_init(&p, &soil_, &d));
    double C1 = 2.970453, C2 = 3.419176, C3 = 53.79346; /* 35 deg, from the closed forms */
    double i0 = 0, i1 = 0;
    const int n = 450000;
    const double h = L / n;
    for (int i = 0; i < n; i++) {
        double X = (i + 0.5) * h, pl;
        if (X < 10) {
            pl = matlock_pu(X, 9600, 70000, 0.5);
        } else {
            double pus = (C1 * X + C2 * D) * 1e4 * X, pud = C3 * D * 1e4 * X;
            pl = fmax(3 - 0.8 * X / D, 0.9) * (pus < pud ? pus : pud);
        }
        i0 += pl * h;
        i1 += pl * (L - X) * h;
    }
    double q[4] = {20.0, 0, 0, 0}, Q[4];
    owt_soil_genforce(&soil_, q, NULL, 1.0, Q);
    /* midpoint rule with h = 1e-4 m across kinks: O(h^2) ~ 1e-9; C's to 7 digits: 1e-6 */
    CHECK_REL(Q[OWT_SOIL_Q9], -i0, 2e-6);
    CHECK_REL(Q[OWT_SOIL_Q11], -i1, 2e-6);
    /* restoring: Q . q < 0 for any nonzero displacement */
    double qs[][4] = {
        {0.01, 0, 0, 0}, {0, 0, 1e-3, 0}, {0.02, -0.01, -5e-4, 3e-4}, {-0.5, 0.3, 0.01, 0.02}};
    for (size_t k = 0; k < 4; k++) {
        owt_soil_genforce(&soil_, qs[k], NULL, 1.0, Q);
        CHECK(Q[0] * qs[k][0] + Q[1] * qs[k][1] + Q[2] * qs[k][2] + Q[3] * qs[k][3] < 0);
    }
    /* a gap in the profile is refused */
    p.layers[1].top_m = 11;
    CHECK(owt_soil_init(&p, &soil_, &d) == OWT_E_CONFIG);
}

static void test_tangent_and_damping(void)
{
    struct owt_soil *s = &soil_;
    const double xi = 0.08, w1 = 2 * M_PI * 0.16;
    uniform_clay(s, xi);
    /* a general state: translation + rotation in both planes, partly past the caps */
    double q[4] = {0.03, -0.02, 0.002, 0.0015};
    double K[16], C[16], Qp[4], Qm[4];
    owt_soil_tangent(s, q, w1, K, C);
    for (int j = 0; j < 4; j++) {
        double h = 1e-7, qq[4];
        memcpy(qq, q, sizeof qq);
        qq[j] += h;
        owt_soil_genforce(s, qq, NULL, w1, Qp);
        qq[j] -= 2 * h;
        owt_soil_genforce(s, qq, NULL, w1, Qm);
        for (int i = 0; i < 4; i++) {
            double fd = -(Qp[i] - Qm[i]) / (2 * h);
            /* central difference: O(h^2) truncation, plus springs crossing a cap within +-h
             * (kink in the slope), so a relative tolerance on the largest entry */
            CHECK_NEAR(K[i * 4 + j], fd, 1e-5 * fabs(K[15]) + 1e-5 * fabs(K[i * 4 + j]));
        }
    }
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            CHECK_REL(K[i * 4 + j], K[j * 4 + i], 1e-12); /* symmetric */
            CHECK_REL(C[i * 4 + j], 2 * xi / w1 * K[i * 4 + j], 1e-15);
        }
    /* Damping force is linear in velocity with coefficient C: Q(q, v) - Q(q, 0) = -C v */
    double v[4] = {0.01, 0.02, -0.001, 0.0005}, v2[4], Q0[4], Q1[4], Q2[4];
    for (int i = 0; i < 4; i++)
        v2[i] = 2 * v[i];
    owt_soil_genforce(s, q, NULL, w1, Q0);
    owt_soil_genforce(s, q, v, w1, Q1);
    owt_soil_genforce(s, q, v2, w1, Q2);
    for (int i = 0; i < 4; i++) {
        double cv = 0;
        for (int j = 0; j < 4; j++)
            cv += C[i * 4 + j] * v[j];
        CHECK_REL(Q1[i] - Q0[i], -cv, 1e-9); /* difference of large numbers: 1e-9 */
        CHECK_REL(Q2[i] - Q0[i], 2 * (Q1[i] - Q0[i]), 1e-9);
    }
    /* Closed form in the linear range: translation 1 mm, velocity v in x:
     * c(z) = 2 xi E_py / omega1, Q9_damp = -c L v */
    double qs[4] = {1e-3, 0, 0, 0}, vs[4] = {0.05, 0, 0, 0};
    owt_soil_genforce(s, qs, NULL, w1, Q0);
    owt_soil_genforce(s, qs, vs, w1, Q1);
    CHECK_REL(Q1[0] - Q0[0], -2 * xi * 500 * 70000 / w1 * L * 0.05, 1e-12);
    /* no damping without omega1 or velocity */
    owt_soil_genforce(s, qs, vs, 0.0, Q1);
    CHECK_REL(Q1[0], Q0[0], 0.0);
}

static void test_config(void)
{
    char path[1024];
    struct owt_cfg *c = NULL;
    struct owt_diag d;
    struct owt_soil_params p;
    CHECK_OK(
        owt_cfg_load(check_source_path(path, sizeof path, "config/soil_silty_clay.yaml"), &c, &d));
    if (c) {
        CHECK_OK(owt_soil_params_from_cfg(owt_cfg_root(c), D, L, &p, &d));
        CHECK_EQ_U64(p.n_layers, 1);
        CHECK_REL(p.layers[0].gamma_eff_Npm3, 9600, 0);
        CHECK_REL(p.layers[0].cu_Pa, 70000, 0);
        CHECK_REL(p.damping_ratio, 0.008, 0);
        CHECK_OK(owt_cfg_check_unused(c, &d));
        CHECK_OK(owt_soil_init(&p, &soil_, &d));
        owt_cfg_free(&c);
    }
    CHECK_OK(owt_cfg_load(check_source_path(path, sizeof path, "config/soil_silty_clay_weak.yaml"),
                          &c, &d));
    if (c) {
        CHECK_OK(owt_soil_params_from_cfg(owt_cfg_root(c), D, L, &p, &d));
        CHECK_REL(p.layers[0].gamma_eff_Npm3, 9300, 0);
        CHECK_REL(p.layers[0].cu_Pa, 60000, 0);
        CHECK_OK(owt_cfg_check_unused(c, &d));
        owt_cfg_free(&c);
    }
    CHECK_OK(owt_cfg_load(check_source_path(path, sizeof path, "config/soil_sand.yaml"), &c, &d));
    if (c) {
        CHECK_OK(owt_soil_params_from_cfg(owt_cfg_root(c), D, L, &p, &d));
        CHECK(p.layers[0].kind == OWT_SOIL_SAND);
        CHECK_REL(p.layers[0].phi_rad, 35 * M_PI / 180, 1e-15);
        CHECK_OK(owt_cfg_check_unused(c, &d));
        CHECK_OK(owt_soil_init(&p, &soil_, &d));
        owt_cfg_free(&c);
    }
    /* cyclic clay is refused, naming the line */
    static const char bad[] = "layers:\n  - kind: soft_clay\n    top_m: 0\n    bottom_m: 45\n"
                              "    gamma_eff_Npm3: 9600\n    cu_Pa: 70000\n    eps50_ratio: 0.007\n"
                              "    loading: cyclic\n";
    CHECK_OK(owt_cfg_parse(bad, sizeof bad - 1, "bad.yaml", &c, &d));
    if (c) {
        CHECK(owt_soil_params_from_cfg(owt_cfg_root(c), D, L, &p, &d) == OWT_E_CONFIG);
        CHECK(d.line >= 2);
        owt_cfg_free(&c);
    }
    /* a gap between layers: the profile must reach the tip */
    static const char gap[] =
        "layers:\n  - kind: soft_clay\n    top_m: 0\n    bottom_m: 30\n"
        "    gamma_eff_Npm3: 9600\n    cu_Pa: 70000\n    eps50_ratio: 0.007\n";
    CHECK_OK(owt_cfg_parse(gap, sizeof gap - 1, "gap.yaml", &c, &d));
    if (c) {
        CHECK(owt_soil_params_from_cfg(owt_cfg_root(c), D, L, &p, &d) == OWT_E_CONFIG);
        owt_cfg_free(&c);
    }
}

/* The all-clay fast path of owt_soil_genforce (every spring on its initial line: one 4x4
 * product with the precomputed K_lin) against the spring-by-spring sum it replaces (forced by
 * clearing all_clay): translation, rotation and velocities in both axes, inside every cap.
 * Only the summation order differs: 1e-12 relative. Beyond a cap the general path is taken
 * (bit-identical results with and without the flag). */
static void test_linear_fast_path(void)
{
    struct owt_soil *s = &soil_;
    uniform_clay(s, 0.08);
    CHECK(s->all_clay == 1);
    const double q[4] = {2e-3, -1e-3, -3e-5, 2e-5}, v[4] = {1e-2, 5e-3, -2e-4, 1e-4};
    double Qf[4], Qg[4];
    owt_soil_genforce(s, q, v, 0.8, Qf);
    s->all_clay = 0;
    owt_soil_genforce(s, q, v, 0.8, Qg);
    s->all_clay = 1;
    for (int k = 0; k < 4; k++)
        CHECK_REL(Qf[k], Qg[k], 1e-12);
    const double qb[4] = {0.05, 0.0, 0.0, 0.0}; /* 50 mm: past the shallow caps */
    owt_soil_genforce(s, qb, v, 0.8, Qf);
    s->all_clay = 0;
    owt_soil_genforce(s, qb, v, 0.8, Qg);
    s->all_clay = 1;
    for (int k = 0; k < 4; k++)
        CHECK(Qf[k] == Qg[k]);
}

/* bit for bit (memcmp, not ==) */
static int bits_equal(const void *a, const void *b, size_t n)
{
    return !memcmp(a, b, n);
}

/* The all-clay decision from the pile's two ends (all_linear in soil.c: |u(z)|^2 is convex in
 * z, so the ends bound every spring) against the spring-by-spring decision it short-cuts
 * (forced by a negative smallest ycap^2): bit-identical forces for displacements around the
 * smallest cap, translations against rotations of either sign. */
static void test_linear_decision(void)
{
    struct owt_soil *s = &soil_;
    uniform_clay(s, 0.08);
    const double cap = sqrt(s->lin_ycap2_min_m2), zl = s->lin_z_m[1];
    CHECK(cap > 0.0 && zl > s->lin_z_m[0]);
    unsigned long st = 99;
    int same = 1, lin_seen = 0, nonlin_seen = 0;
    for (int c = 0; c < 4000; c++) {
        double u[4];
        for (int k = 0; k < 4; k++) {
            st = st * 6364136223846793005UL + 1442695040888963407UL;
            u[k] = (double)(st >> 11) / 9007199254740992.0 * 2.0 - 1.0;
        }
        /* the top's displacement around the smallest cap, the pile turning about any point */
        const double sc = cap * (0.8 + 0.6 * fabs(u[3]));
        const double q[4] = {sc * u[0], sc * u[1], -sc * u[0] * (1.0 + u[2]) / zl,
                             sc * u[1] * (1.0 - u[2]) / zl};
        const double v[4] = {1e-2, -5e-3, 2e-4, 1e-4};
        double Qa[4], Qb[4];
        owt_soil_genforce(s, q, v, 0.8, Qa);
        const double keep = s->lin_ycap2_min_m2;
        s->lin_ycap2_min_m2 = -1.0;
        owt_soil_genforce(s, q, v, 0.8, Qb);
        s->lin_ycap2_min_m2 = keep;
        same &= bits_equal(Qa, Qb, sizeof Qa);
        int lin = 1;
        for (size_t i = 0; i < s->n_springs; i++) {
            const double z = s->spring[i].z_m, ux = q[0] + z * q[2], uy = q[1] - z * q[3];
            lin &= ux * ux + uy * uy <= s->ycap2_m2[i];
        }
        lin_seen += lin;
        nonlin_seen += !lin;
    }
    printf("ends decision: %d linear, %d past a cap, forces %s the spring loop's\n", lin_seen,
           nonlin_seen, same ? "equal" : "DIFFER FROM");
    CHECK(same);
    CHECK(lin_seen > 100 && nonlin_seen > 100);
}

int main(void)
{
    test_soft_clay();
    test_cap();
    test_stiff_clay();
    test_sand();
    test_genforce_translation();
    test_layers();
    test_tangent_and_damping();
    test_linear_fast_path();
    test_linear_decision();
    test_config();
    return CHECK_DONE();
}
