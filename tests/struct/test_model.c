/* test_model.c: structural model checks (docs/design.md 1.2): mass matrix symmetric positive definite
 * at several azimuths, energy conservation without damping/loads/rotation, uniform cantilever
 * with tip mass against the Euler-Bernoulli closed form, static hub force. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "owt/cfg.h"
#include "owt/err.h"
#include "owt/integ.h"
#include "owt/model.h"
#include "owt/sim.h"
#include "sim_fixture.h"

#define NF OWT_MODEL_NF

static struct owt_model *load_iea(int fixed_base, double w_radps, int damping)
{
    char path[1024];
    struct owt_diag d = {0};
    struct owt_cfg *c = NULL;
    check_source_path(path, sizeof path, "config/turbine.yaml");
    if (owt_cfg_load(path, &c, &d)) {
        fprintf(stderr, "%s:%d: %s\n", d.file, d.line, d.msg);
        return NULL;
    }
    struct owt_model_params p;
    int rc = owt_model_params_from_cfg(owt_cfg_root(c), &p, &d);
    owt_cfg_free(&c);
    if (rc) {
        fprintf(stderr, "%s:%d: %s\n", d.file, d.line, d.msg);
        return NULL;
    }
    p.fixed_base = fixed_base;
    p.rotor_speed_radps = w_radps;
    if (!damping)
        p.tower_damping_fa_ratio = p.tower_damping_ss_ratio = p.blade_flap_damping_ratio =
            p.blade_edge_damping_ratio = 0.0;
    struct owt_model *m = NULL;
    if (owt_model_create(&p, &m, &d))
        fprintf(stderr, "model: %s\n", d.msg);
    return m;
}

/* Mass matrix: symmetric to round-off and positive definite (Cholesky) at 8 azimuths, with
 * the rotor turning (the blade edge columns rotate with psi). */
static void test_mass_spd(void)
{
    struct owt_model *m = load_iea(0, 0.7, 1);
    CHECK(m != NULL);
    if (!m)
        return;
    const size_t n = owt_model_n_dof(m);
    const int *act = owt_model_dof_index(m);
    double x[OWT_MODEL_MAX_X] = {0}, M[NF * NF], A[NF * NF];
    CHECK_EQ_U64(n, 12);
    for (int k = 0; k < 8; k++) {
        double t = k * (2.0 * M_PI / 0.7) / 8.0 / 3.0 + 0.123;
        CHECK_OK(owt_model_matrices(m, t, x, M, NULL, NULL, NULL));
        double asym = 0, mx = 0;
        for (size_t i = 0; i < n; i++)
            for (size_t j = 0; j < n; j++) {
                A[i * n + j] = M[act[i] * NF + act[j]];
                asym = fmax(asym, fabs(M[act[i] * NF + act[j]] - M[act[j] * NF + act[i]]));
                mx = fmax(mx, fabs(A[i * n + j]));
            }
        /* exact symmetry in exact arithmetic; allow round-off of the largest entry */
        CHECK(asym <= 1e-12 * mx);
        CHECK_EQ_I64(LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', (lapack_int)n, A, (lapack_int)n), 0);
    }
    /* the fixed-base generalized mass of q7 is the tower + RNA + 3 blades seen at the top */
    double gm, gk;
    owt_model_tower_gen(m, &gm, &gk);
    printf("tower generalized mass %.4g kg, stiffness %.4g N/m (Rayleigh f %.4f Hz)\n", gm, gk,
           sqrt(gk / gm) / (2 * M_PI));
    owt_model_free(&m);
}

/* No damping, no loads, no rotation: E = 1/2 qd'M qd + 1/2 q'K q - f'q is conserved. The
 * adaptive Dormand-Prince with rtol 1e-11 keeps the drift far below the 1e-6 asked.
 * Case 0: fixed base (8 DOF) with gravity (P-delta softening, blade gravity).
 * Case 1: 12 DOF without soil and without gravity: the pile is a free rigid body (with
 * gravity and no soil it would topple: P-delta makes q11 unstable). */
static void test_energy(int free_pile)
{
    struct owt_model *m = load_iea(free_pile ? 0 : 1, 0.0, 0);
    CHECK(m != NULL);
    if (!m)
        return;
    if (free_pile) { /* rebuild without gravity */
        struct owt_model_params p = *owt_model_params(m);
        owt_model_free(&m);
        p.g_mps2 = 0;
        p.p_delta = 0;
        struct owt_diag d;
        CHECK_OK(owt_model_create(&p, &m, &d));
        if (!m)
            return;
    }
    const size_t n = owt_model_n_dof(m);
    double x[OWT_MODEL_MAX_X] = {0};
    x[6] = 0.5;      /* q7 (active index 6 = full 6) */
    x[3] = 1.0;      /* flap blade 1 */
    x[0] = 0.3;      /* edge blade 1 */
    x[n + 7] = 0.05; /* q8 rate */
    if (free_pile)
        x[n + 10] = 1e-4; /* q11 rate */
    double e0, emax;
    long steps = 0;
    CHECK_OK(sim_fixture_energy_drift(m, x, &e0, &emax, &steps));
    printf("energy (%s) %.6g J, max drift %.3g (rel %.3g) over 100 s, %ld steps\n",
           free_pile ? "12 DOF free pile, g = 0" : "fixed base, gravity", e0, emax, emax / fabs(e0),
           steps);
    CHECK(e0 > 0);
    CHECK(emax <= 1e-6 * fabs(e0));
    owt_model_free(&m);
}

/* Euler-Bernoulli cantilever with tip mass: 1 + cos L cosh L + mu L (cos L sinh L -
 * sin L cosh L) = 0 for L = beta*len, mu = M_tip / (m len); omega = L^2 sqrt(EI / m len^4). */
static double eb_lambda(double mu)
{
    double a = 0.5, b = 1.875104069; /* first root lies below the bare cantilever's */
    for (int it = 0; it < 200; it++) {
        double c = 0.5 * (a + b);
        double fa = 1 + cos(a) * cosh(a) + mu * a * (cos(a) * sinh(a) - sin(a) * cosh(a));
        double fc = 1 + cos(c) * cosh(c) + mu * c * (cos(c) * sinh(c) - sin(c) * cosh(c));
        if ((fa > 0) == (fc > 0))
            a = c;
        else
            b = c;
    }
    return 0.5 * (a + b);
}

/* Rayleigh quotient of phi = sum c_k h^k (k = 2..6) for a uniform cantilever with a tip
 * mass, from exact polynomial integrals: K = EI/len^3 int phi''^2, M = m len int phi^2 +
 * M_tip phi(1)^2. */
static double rayleigh_Hz(const double c[5], double len, double mpl, double EI, double mtip)
{
    double kphi = 0, mphi = 0, tip = 0;
    for (int i = 2; i <= 6; i++) {
        tip += c[i - 2];
        for (int j = 2; j <= 6; j++) {
            mphi += c[i - 2] * c[j - 2] / (i + j + 1);
            kphi += c[i - 2] * c[j - 2] * i * (i - 1) * j * (j - 1) / (double)(i + j - 3);
        }
    }
    double K = EI / pow(len, 3) * kphi, M = mpl * len * mphi + mtip * tip * tip;
    return sqrt(K / M) / (2 * M_PI);
}

/* The model configured as a uniform cantilever (clamped, no rotor, no gravity) with a tip
 * mass. Two shapes:
 *  - the static tip-load deflection (3h^2 - h^3)/2, an admissible shape in the model's
 *    h^2..h^6 basis: its Rayleigh estimate is within 0.3 % of Euler-Bernoulli for tip
 *    masses of 0.5..2 times the beam mass (classical "M_tip + 33/140 m L" result), so the
 *    tracker's 2 % is met with margin; and the Rayleigh bound (f >= exact) must hold;
 *  - the paper's eq (4) polynomial: it is not a good cantilever shape (non-zero curvature
 *    at the free end), its Rayleigh estimate is 13-16 % high; the check here is that the
 *    model's quadrature reproduces the exact Rayleigh quotient of that polynomial
 *    (8 Gauss points per segment are exact for these degree-12 integrands: 1e-9). */
static void test_cantilever(void)
{
    const double len = 150.0, mpl = 10000.0, EI = 5e12;
    const double mus[3] = {0.5, 1.0, 2.0};
    const double tipload[5] = {1.5, -0.5, 0, 0, 0};
    for (int shape = 0; shape < 2; shape++)
        for (int c = 0; c < 3; c++) {
            struct owt_model_params p;
            owt_model_params_default(&p);
            if (shape == 0)
                memcpy(p.tower_shape_coef, tipload, sizeof tipload);
            p.rotor = 0;
            p.fixed_base = 1;
            p.p_delta = 0;
            p.g_mps2 = 0;
            p.tower_damping_fa_ratio = p.tower_damping_ss_ratio = 0;
            p.z_tip_m = -20, p.z_mudline_m = -10, p.z_flex_base_m = 0;
            p.z_tower_top_m = len, p.z_hub_m = len, p.z_tower_base_m = 0;
            p.n_seg = 2;
            p.seg[0] = (struct owt_model_seg){-20, 0, mpl, mpl, EI, EI, EI, EI, 0, 0};
            p.seg[1] = (struct owt_model_seg){0, len, mpl, mpl, EI, EI, EI, EI, 0, 0};
            p.n_point = 1;
            p.point[0] = (struct owt_model_point){.mass_kg = mus[c] * mpl * len, .z_m = len};
            p.gauss_per_seg = 8;
            struct owt_model *m = NULL;
            struct owt_diag d;
            CHECK_OK(owt_model_create(&p, &m, &d));
            if (!m)
                return;
            double gm, gk;
            owt_model_tower_gen(m, &gm, &gk);
            double f = sqrt(gk / gm) / (2 * M_PI);
            double L = eb_lambda(mus[c]);
            double fe = L * L * sqrt(EI / (mpl * pow(len, 4))) / (2 * M_PI);
            double fr = rayleigh_Hz(p.tower_shape_coef, len, mpl, EI, mus[c] * mpl * len);
            printf("cantilever mu %.1f, %s shape: model %.5f Hz, Rayleigh %.5f Hz, "
                   "Euler-Bernoulli %.5f Hz (%+.3f %%)\n",
                   mus[c], shape ? "paper eq (4)" : "tip-load", f, fr, fe, 100 * (f - fe) / fe);
            CHECK_REL(f, fr, 1e-9);
            CHECK(f >= fe * (1 - 1e-9)); /* Rayleigh upper bound */
            if (shape == 0)
                CHECK_REL(f, fe, 0.02);
            else
                CHECK(f > 1.10 * fe && f < 1.20 * fe); /* documented excess of the paper shape */
            owt_model_free(&m);
        }
}

int main(void)
{
    test_mass_spd();
    test_energy(0);
    test_energy(1);
    test_cantilever();
    return CHECK_DONE();
}
