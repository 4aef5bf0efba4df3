/* test_wave: dispersion limits and the paper's case against an independent bisection,
 * kinematics phase, stretching rules, Morison integrals against closed forms of the cosh
 * integrals, JONSWAP variance and seeded reproducibility, the config file. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "owt/cfg.h"
#include "owt/wave.h"

static const double G = 9.80665, DEPTH = 34.0, DIAM = 10.0, RHO = 1025.0;

static struct owt_wave w1_, w2_; /* 20 kB each: not on the stack */

static void test_dispersion(void)
{
    /* deep water: kd >> 1, tanh(kd) == 1 in double */
    double om = 2 * M_PI / 5.0;
    CHECK_REL(owt_wave_number_radpm(om, 1000.0, G), om * om / G, 1e-14);
    /* T = 4 s in 34 m: kd = 8.6, tanh = 1 - 2e^{-2kd} ~ 1 - 7e-8 */
    om = 2 * M_PI / 4.0;
    CHECK_REL(owt_wave_number_radpm(om, DEPTH, G), om * om / G, 1e-6);
    /* shallow water: kd << 1, k = omega/sqrt(g d) (1 + (kd)^2/6 + ...) */
    om = 2 * M_PI / 2000.0;
    double ks = om / sqrt(G * DEPTH), k = owt_wave_number_radpm(om, DEPTH, G);
    CHECK_REL(k, ks, 1e-5);
    CHECK_REL(k / ks - 1.0, (ks * DEPTH) * (ks * DEPTH) / 6.0, 1e-3); /* next term O((kd)^2) */
    /* the paper's wave: T = 12 s, d = 34 m */
    om = 2 * M_PI / 12.0;
    k = owt_wave_number_radpm(om, DEPTH, G);
    CHECK(fabs(G * k * tanh(k * DEPTH) - om * om) / (om * om) < 1e-12);
    /* independent bisection: k is above both limits (tanh x <= 1 and tanh x <= x) */
    double lo = fmax(om * om / G, om / sqrt(G * DEPTH)), hi = 10 * lo;
    for (int i = 0; i < 200; i++) {
        double m = 0.5 * (lo + hi);
        if (G * m * tanh(m * DEPTH) < om * om)
            lo = m;
        else
            hi = m;
    }
    CHECK_REL(k, 0.5 * (lo + hi), 1e-14);
    /* k = 0.034071 rad/m, wavelength 184.41 m, kd = 1.158 (docs/model-soil-waves.md) */
    CHECK_NEAR(k, 0.0340711, 1e-7);
    CHECK_NEAR(2 * M_PI / k, 184.414, 1e-3);
    printf("T=12 s, d=34 m: k = %.10f rad/m, L = %.6f m, kd = %.6f\n", k, 2 * M_PI / k, k * DEPTH);
    CHECK_NEAR(owt_wave_number_radpm(0.0, DEPTH, G), 0.0, 0.0);
}

static void regular(struct owt_wave *w, enum owt_wave_stretch st)
{
    struct owt_wave_params p;
    owt_wave_params_default(&p);
    p.stretch = st;
    CHECK_OK(owt_wave_init(&p, w, NULL));
}

static void test_kinematics(void)
{
    struct owt_wave *w = &w1_;
    regular(w, OWT_WAVE_CONSTANT);
    const double H = 4, T = 12, om = 2 * M_PI / T, k = w->k_radpm[0];
    const double z = -10.0;
    const double F = cosh(k * (z + DEPTH)) / sinh(k * DEPTH);
    const double U = M_PI * H / T * F, A = 2 * M_PI * M_PI * H / (T * T) * F;
    for (int i = 0; i < 12; i++) {
        double t = 0.37 + i * 1.3, u, a;
        CHECK_REL(owt_wave_elevation(w, t), H / 2 * cos(-om * t), 1e-14);
        CHECK(owt_wave_kinematics(w, t, z, &u, &a) == 0 || owt_wave_elevation(w, t) < z);
        /* linear theory: u = pi H / T F cos(kx - wt), a = du/dt = 2 pi^2 H / T^2 F sin(kx - wt) */
        CHECK_NEAR(u, U * cos(-om * t), 1e-14 * U);
        CHECK_NEAR(a, A * sin(-om * t), 1e-14 * A);
        /* phase: a(t) = omega u(t + T/4): the acceleration leads the velocity by 90 deg */
        double u4, a4;
        owt_wave_kinematics(w, t + T / 4, z, &u4, &a4);
        CHECK_NEAR(a, om * u4, 1e-12 * A);
        /* and a = du/dt by a central difference (h = 1e-3 s: truncation (om h)^2/6 ~ 5e-8) */
        double up, um, dummy;
        owt_wave_kinematics(w, t + 1e-3, z, &up, &dummy);
        owt_wave_kinematics(w, t - 1e-3, z, &um, &dummy);
        CHECK_NEAR((up - um) / 2e-3, a, 1e-7 * A);
    }
    /* constant extrapolation: at the crest (t = 0, eta = 2 m) u(z = 1) = u(z = 0) */
    double u0, a0, u1, a1;
    CHECK(owt_wave_kinematics(w, 0.0, 0.0, &u0, &a0) == 0);
    CHECK(owt_wave_kinematics(w, 0.0, 1.0, &u1, &a1) == 0);
    CHECK_REL(u1, u0, 0.0);
    CHECK_REL(u0, M_PI * H / T / tanh(k * DEPTH), 1e-14);
    /* above the surface and below the bed: nothing */
    CHECK(owt_wave_kinematics(w, 0.0, 2.5, &u1, &a1) == 1);
    CHECK_NEAR(u1, 0.0, 0.0);
    CHECK_NEAR(owt_wave_morison_Npm(w, 0.0, 2.5, DIAM), 0.0, 0.0);
    CHECK(owt_wave_kinematics(w, 0.0, -34.5, &u1, &a1) == 1);
    /* Morison per unit length at the crest, MSL: drag only (a = 0 there) */
    CHECK_REL(owt_wave_morison_Npm(w, 0.0, 0.0, DIAM), 0.5 * RHO * 0.6 * DIAM * u0 * u0, 1e-14);

    /* Wheeler: the surface gets the MSL kinematics, the bed is unchanged */
    regular(w, OWT_WAVE_WHEELER);
    for (int i = 0; i < 6; i++) {
        double t = 0.5 + 2.1 * i, eta = owt_wave_elevation(w, t), u, a;
        CHECK(owt_wave_kinematics(w, t, eta, &u, &a) == 0);
        CHECK_NEAR(u, M_PI * H / T / tanh(k * DEPTH) * cos(-om * t), 1e-13);
        CHECK_NEAR(a, 2 * M_PI * M_PI * H / (T * T) / tanh(k * DEPTH) * sin(-om * t), 1e-13);
        owt_wave_kinematics(w, t, -DEPTH, &u, &a);
        CHECK_NEAR(u, M_PI * H / T / sinh(k * DEPTH) * cos(-om * t), 1e-13);
        CHECK(owt_wave_kinematics(w, t, eta + 1e-9, &u, &a) == 1);
    }
}

/* psi = {1, z + 79}: total force and the moment about the pile tip (79 m below MSL) */
static void shape_q9_q11(double z, void *ctx, double *psi)
{
    (void)ctx;
    psi[0] = 1.0;
    psi[1] = z + 79.0;
}

static void test_morison_integral(void)
{
    struct owt_wave *w = &w1_;
    const double H = 4, T = 12, om = 2 * M_PI / T;
    const double ci = RHO * 1.0 * M_PI * DIAM * DIAM / 4, cd = 0.5 * RHO * 0.6 * DIAM;
    for (int st = 0; st < 2; st++) {
        regular(w, st ? OWT_WAVE_CONSTANT : OWT_WAVE_WHEELER);
        const double k = w->k_radpm[0], sh = sinh(k * DEPTH);
        double out[2];
        /* t = T/4: eta = 0 (no stretching either way), u = 0 (no drag), sin(theta) = -1.
         * int_{-d}^0 cosh(k(z+d)) dz = sinh(kd)/k;
         * int_0^d (s + 45) cosh(ks) ds = d sinh(kd)/k - (cosh(kd) - 1)/k^2 + 45 sinh(kd)/k */
        double t = T / 4, th = -om * t;
        CHECK_OK(owt_wave_integrate(w, t, DIAM, shape_q9_q11, NULL, 2, out));
        double amp = H / 2 * om * om / sh;
        double q9 = ci * amp * sin(th) * sh / k;
        double q11 =
            ci * amp * sin(th) * (DEPTH * sh / k - (cosh(k * DEPTH) - 1) / (k * k) + 45 * sh / k);
        /* drag term from cos(th) ~ 6e-17 is ~1e-30 relative; Gauss 24 points on an entire
         * function of exponent kd = 1.2: exact to rounding */
        CHECK_REL(out[0], q9, 1e-12);
        CHECK_REL(out[1], q11, 1e-12);
        printf("stretch %d: Q9 = %.6g N, Q11 = %.6g Nm at t = T/4\n", st, out[0], out[1]);
        /* t = T/2: trough, eta = -H/2, u = -U F: drag  -cd (a om)^2 int F^2, inertia ~ sin(-pi).
         * constant: int_{-d}^{eta} F^2 = [s/2 + sinh(2ks)/(4k)]_0^{d+eta} / sinh^2(kd);
         * Wheeler: z' = (z - eta) d/(d + eta), so int = (d + eta)/d int_{-d}^0 F^2 dz'. */
        for (int c = 0; c < 2; c++) {
            t = c ? 0.0 : T / 2; /* trough, then crest */
            th = -om * t;
            double eta = H / 2 * cos(th), a = H / 2;
            double F2, F1;
            if (st) { /* constant: the trough needs no extrapolation; the crest does */
                double s1 = DEPTH + (eta < 0 ? eta : 0);
                F2 = (s1 / 2 + sinh(2 * k * s1) / (4 * k)) / (sh * sh);
                F1 = sinh(k * s1) / k / sh;
                if (eta > 0) { /* MSL values held up to eta */
                    F2 += eta * pow(cosh(k * DEPTH) / sh, 2);
                    F1 += eta * cosh(k * DEPTH) / sh;
                }
            } else {
                F2 =
                    (DEPTH + eta) / DEPTH * (DEPTH / 2 + sinh(2 * k * DEPTH) / (4 * k)) / (sh * sh);
                F1 = (DEPTH + eta) / DEPTH * sh / k / sh;
            }
            double uc = a * om * cos(th);
            double want = cd * uc * fabs(uc) * F2 + ci * a * om * om * sin(th) * F1;
            CHECK_OK(owt_wave_integrate(w, t, DIAM, NULL, NULL, 1, out));
            CHECK_REL(out[0], want, 1e-12);
        }
    }
    double out[OWT_WAVE_MAX_SHAPES + 1];
    CHECK(owt_wave_integrate(w, 0, DIAM, shape_q9_q11, NULL, OWT_WAVE_MAX_SHAPES + 1, out) ==
          OWT_E_RANGE);
}

/* stretching: mean (HydroDyn WaveStMod 0): linear kinematics, loads over [-d, 0] only, so at
 * the crest and at the trough the integral is the closed form over the still-water column,
 * and the total force has no second harmonic of the wave (the Wheeler integral to eta(t)
 * has one). */
static void test_mean_surface(void)
{
    struct owt_wave *w = &w1_;
    regular(w, OWT_WAVE_MEAN);
    const double H = 4, T = 12, om = 2 * M_PI / T, k = w->k_radpm[0], sh = sinh(k * DEPTH);
    const double ci = RHO * 1.0 * M_PI * DIAM * DIAM / 4, cd = 0.5 * RHO * 0.6 * DIAM;
    double u, a, out[1];
    /* above MSL nothing even under the crest; at MSL the linear values */
    CHECK(owt_wave_kinematics(w, 0.0, 1.0, &u, &a) == 1);
    CHECK(owt_wave_kinematics(w, 0.0, 0.0, &u, &a) == 0);
    CHECK_REL(u, M_PI * H / T / tanh(k * DEPTH), 1e-14);
    for (int c = 0; c < 3; c++) {
        double t = c * T / 3, th = -om * t, A = H / 2;
        double F2 = (DEPTH / 2 + sinh(2 * k * DEPTH) / (4 * k)) / (sh * sh), F1 = 1.0 / k;
        double uc = A * om * cos(th);
        double want = cd * uc * fabs(uc) * F2 + ci * A * om * om * sin(th) * F1;
        CHECK_OK(owt_wave_integrate(w, t, DIAM, NULL, NULL, 1, out));
        CHECK_REL(out[0], want, 1e-12);
    }
    /* inertia only (C_D = 0): the force is a pure sine; its 2nd harmonic vanishes for mean,
     * not for Wheeler (the wetted length d + eta(t) modulates it) */
    for (int st = 0; st < 2; st++) {
        struct owt_wave_params p;
        owt_wave_params_default(&p);
        p.stretch = st ? OWT_WAVE_MEAN : OWT_WAVE_WHEELER;
        p.cd_coef = 0.0;
        CHECK_OK(owt_wave_init(&p, w, NULL));
        double c2 = 0, s2 = 0, c1 = 0, s1 = 0;
        const int n = 240;
        for (int i = 0; i < n; i++) {
            double t = T * i / n;
            CHECK_OK(owt_wave_integrate(w, t, DIAM, NULL, NULL, 1, out));
            c1 += out[0] * cos(om * t), s1 += out[0] * sin(om * t);
            c2 += out[0] * cos(2 * om * t), s2 += out[0] * sin(2 * om * t);
        }
        double r = hypot(c2, s2) / hypot(c1, s1);
        printf("inertia force 2nd/1st harmonic, %s: %.3g\n", st ? "mean" : "wheeler", r);
        if (st)
            CHECK(r < 1e-12);
        else
            CHECK(r > 1e-3);
    }
}

static void jonswap(struct owt_wave *w, uint64_t seed)
{
    struct owt_wave_params p;
    owt_wave_params_default(&p);
    p.kind = OWT_WAVE_JONSWAP;
    p.seed = seed;
    CHECK_OK(owt_wave_init(&p, w, NULL));
}

static void test_jonswap(void)
{
    const double hs = 4.0, tp = 12.0, gm = 3.3, fp = 1 / tp;
    /* peak value: S(fp) = A_gamma 5/16 Hs^2 / fp e^{-5/4} gamma */
    CHECK_REL(owt_wave_jonswap_m2pHz(fp, hs, tp, gm),
              (1 - 0.287 * log(gm)) * 5.0 / 16 * hs * hs / fp * exp(-1.25) * gm, 1e-14);
    /* gamma = 1 is Pierson-Moskowitz, whose m0 is exactly Hs^2/16 */
    double m0pm = 0, m0 = 0, df = 1e-5;
    for (int i = 0; i < 500000; i++) { /* midpoints f = (i + 1/2) df below 5 Hz */
        const double f = (i + 0.5) * df;
        m0pm += owt_wave_jonswap_m2pHz(f, hs, tp, 1.0) * df;
        m0 += owt_wave_jonswap_m2pHz(f, hs, tp, gm) * df;
    }
    CHECK_REL(m0pm, hs * hs / 16, 1e-4); /* midpoint rule to 5 Hz: tail ~ (fp/5)^4/4 = 3e-8 */
    CHECK_REL(m0, hs * hs / 16, 0.02);   /* A_gamma is a fit: ~1 % (DNV-RP-C205 3.5.5.2) */
    printf("JONSWAP m0 (continuous) / (Hs^2/16) = %.5f\n", m0 / (hs * hs / 16));

    struct owt_wave *a = &w1_, *b = &w2_;
    jonswap(a, 42);
    double m0c = 0;
    for (size_t i = 0; i < a->n; i++)
        m0c += 0.5 * a->amp_m[i] * a->amp_m[i];
    /* 200 components over 0.02-0.5 Hz: band truncation + A_gamma fit + in-bin jitter */
    CHECK_REL(m0c, hs * hs / 16, 0.03);
    printf("JONSWAP m0 (200 components) / (Hs^2/16) = %.5f\n", m0c / (hs * hs / 16));
    /* time-series variance over 3 h sampled at 1 s: cross terms average out to O(1/(T df)) */
    double s2 = 0, s1 = 0;
    int n = 0;
    for (; n < 10800; n++) {
        const double t = n; /* whole seconds */
        double e = owt_wave_elevation(a, t);
        s1 += e;
        s2 += e * e;
    }
    double var = s2 / n - (s1 / n) * (s1 / n);
    CHECK_REL(var, m0c, 0.05);
    printf("JONSWAP eta variance (3 h) / m0 = %.5f\n", var / m0c);
    /* same seed, bit-identical; another seed, another sea */
    jonswap(b, 42);
    /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bit for bit is the assertion */
    CHECK(memcmp(a->phase_rad, b->phase_rad, sizeof a->phase_rad) == 0);
    /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bit for bit is the assertion */
    CHECK(memcmp(a->omega_radps, b->omega_radps, sizeof a->omega_radps) == 0);
    int same = 1;
    for (int i = 0; i < 500; i++) {
        double ea = owt_wave_elevation(a, 0.1 * i), eb = owt_wave_elevation(b, 0.1 * i);
        double f1[2], f2[2];
        owt_wave_integrate(a, 0.1 * i, DIAM, shape_q9_q11, NULL, 2, f1);
        owt_wave_integrate(b, 0.1 * i, DIAM, shape_q9_q11, NULL, 2, f2);
        /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bit for bit is the assertion */
        same &= memcmp(&ea, &eb, sizeof ea) == 0 && memcmp(f1, f2, sizeof f1) == 0;
    }
    CHECK(same);
    jonswap(b, 43);
    CHECK(owt_wave_elevation(a, 10.0) != owt_wave_elevation(b, 10.0));
    /* splitmix64 reference output for state 0 (Vigna's splitmix64.c) */
    uint64_t st = 0;
    CHECK_EQ_U64(owt_wave_splitmix64(&st), 0xe220a8397b1dcdafULL);
}

static void test_config(void)
{
    char path[1024];
    struct owt_cfg *c = NULL;
    struct owt_diag d;
    struct owt_wave_params p;
    CHECK_OK(owt_cfg_load(check_source_path(path, sizeof path, "config/waves.yaml"), &c, &d));
    if (!c)
        return;
    CHECK_OK(owt_wave_params_from_cfg(owt_cfg_root(c), &p, &d));
    /* the turbine's HydroDyn deck: C_M = 1 + SimplCa = 2, C_D = SimplCd = 1, loads to the
     * mean surface (docs/model-soil-waves.md) */
    CHECK(p.kind == OWT_WAVE_REGULAR && p.stretch == OWT_WAVE_MEAN);
    CHECK_REL(p.height_m, 4.0, 0);
    CHECK_REL(p.period_s, 12.0, 0);
    CHECK_REL(p.depth_m, 34.0, 0);
    CHECK_REL(p.cm_coef, 2.0, 0);
    CHECK_REL(p.cd_coef, 1.0, 0);
    CHECK_EQ_U64(p.components_count, 200);
    CHECK_OK(owt_cfg_check_unused(c, &d));
    CHECK_OK(owt_wave_init(&p, &w1_, &d));
    CHECK_OK(owt_cfg_set(c, "kind=jonswap", &d));
    CHECK_OK(owt_wave_params_from_cfg(owt_cfg_root(c), &p, &d));
    CHECK(p.kind == OWT_WAVE_JONSWAP);
    owt_cfg_free(&c);
    /* the paper's sea keeps the paper's coefficients and Wheeler stretching */
    CHECK_OK(owt_cfg_load(check_source_path(path, sizeof path, "config/paper/waves.yaml"), &c, &d));
    if (c) {
        CHECK_OK(owt_wave_params_from_cfg(owt_cfg_root(c), &p, &d));
        CHECK(p.stretch == OWT_WAVE_WHEELER);
        CHECK_REL(p.cm_coef, 1.0, 0);
        CHECK_REL(p.cd_coef, 0.6, 0);
        owt_cfg_free(&c);
    }
    static const char bad[] = "kind: jonswap\nf_min_Hz: 0.5\nf_max_Hz: 0.1\n";
    CHECK_OK(owt_cfg_parse(bad, sizeof bad - 1, "bad.yaml", &c, &d));
    if (c) {
        CHECK(owt_wave_params_from_cfg(owt_cfg_root(c), &p, &d) == OWT_E_CONFIG);
        owt_cfg_free(&c);
    }
}

/* bit for bit (memcmp, not ==) */
static int bits_equal(const void *a, const void *b, size_t n)
{
    return !memcmp(a, b, n);
}

/* The load integral with the shapes tabulated at the fixed nodes of the mean-surface rule
 * (owt_wave_fixed_nodes, owt_wave_integrate_fixed; the model's wave loads, docs/model.md 9)
 * gives the shape-call integral's sums bit for bit, and the elevation's bits; the other
 * stretching rules have no fixed nodes. */
static void test_fixed_nodes(void)
{
    static double psi[OWT_WAVE_MAX_GAUSS * 2];
    double z[OWT_WAVE_MAX_GAUSS], a_unused[2], eta_unused;
    int same = 1, tested = 0;
    for (int kind = 0; kind < 2; kind++) {
        struct owt_wave *w = &w1_;
        if (kind == 0) {
            regular(w, OWT_WAVE_MEAN);
        } else {
            struct owt_wave_params p;
            owt_wave_params_default(&p);
            p.kind = OWT_WAVE_JONSWAP;
            p.stretch = OWT_WAVE_MEAN;
            p.components_count = 50;
            CHECK_OK(owt_wave_init(&p, w, NULL));
        }
        const size_t ng = owt_wave_fixed_nodes(w, z);
        CHECK(ng == w->p.gauss_count);
        for (size_t g = 0; g < ng; g++)
            shape_q9_q11(z[g], NULL, &psi[2 * g]);
        for (int i = 0; i < 200; i++) {
            const double t = 0.137 * i;
            double a[2], b[2], eta;
            CHECK_OK(owt_wave_integrate(w, t, DIAM, shape_q9_q11, NULL, 2, a));
            CHECK_OK(owt_wave_integrate_fixed(w, t, DIAM, psi, 2, b, &eta));
            const double e0 = owt_wave_elevation(w, t);
            same &= bits_equal(a, b, sizeof a) && bits_equal(&eta, &e0, sizeof eta);
            tested++;
        }
    }
    printf("fixed nodes: %d integrals %s the shape calls' bit for bit\n", tested,
           same ? "equal" : "DIFFER FROM");
    CHECK(same);
    /* a regular wave in closed form over the nodes' sums: the same to rounding */
    struct owt_wave *w = &w1_;
    regular(w, OWT_WAVE_MEAN);
    const size_t ng = owt_wave_fixed_nodes(w, z);
    for (size_t g = 0; g < ng; g++)
        shape_q9_q11(z[g], NULL, &psi[2 * g]);
    double P[4], dmax[2] = {0, 0}, vmax[2] = {0, 0};
    CHECK_OK(owt_wave_regular_moments(w, psi, 2, P));
    int eta_same = 1;
    for (int i = 0; i < 400; i++) {
        const double t = 0.0731 * i;
        double a[2], b[2], eta;
        CHECK_OK(owt_wave_integrate(w, t, DIAM, shape_q9_q11, NULL, 2, a));
        CHECK_OK(owt_wave_integrate_regular(w, t, DIAM, P, 2, b, &eta));
        const double e0 = owt_wave_elevation(w, t);
        eta_same &= bits_equal(&eta, &e0, sizeof eta);
        for (int j = 0; j < 2; j++) {
            dmax[j] = fmax(dmax[j], fabs(a[j] - b[j]));
            vmax[j] = fmax(vmax[j], fabs(a[j]));
        }
    }
    printf("regular wave, closed form: largest difference %.1e / %.1e of the peak force / "
           "moment\n",
           dmax[0] / vmax[0], dmax[1] / vmax[1]);
    CHECK(dmax[0] <= 1e-13 * vmax[0] && dmax[1] <= 1e-13 * vmax[1]);
    CHECK(eta_same);
    struct owt_wave_params jp; /* more than one component: no closed form */
    owt_wave_params_default(&jp);
    jp.kind = OWT_WAVE_JONSWAP;
    jp.stretch = OWT_WAVE_MEAN;
    CHECK_OK(owt_wave_init(&jp, &w2_, NULL));
    CHECK(owt_wave_regular_moments(&w2_, psi, 2, P) == OWT_E_RANGE);
    CHECK(owt_wave_integrate_regular(&w2_, 0.0, DIAM, P, 2, a_unused, &eta_unused) == OWT_E_RANGE);
    double out[2], eta;
    regular(&w2_, OWT_WAVE_WHEELER);
    CHECK(owt_wave_fixed_nodes(&w2_, z) == 0);
    CHECK(owt_wave_integrate_fixed(&w2_, 0.0, DIAM, psi, 2, out, &eta) == OWT_E_RANGE);
    regular(&w2_, OWT_WAVE_CONSTANT);
    CHECK(owt_wave_fixed_nodes(&w2_, z) == 0);
}

int main(void)
{
    test_dispersion();
    test_kinematics();
    test_morison_integral();
    test_mean_surface();
    test_jonswap();
    test_config();
    test_fixed_nodes();
    return CHECK_DONE();
}
