/* wave.h: sea state and hydrodynamic load on the monopile (paper eqs 18-22).
 *
 * Linear (Airy) waves travelling in +x, a regular wave (the paper: H 4 m, T 12 s) or an
 * irregular JONSWAP sea as a sum of N components with seeded, deterministic random phases.
 * Each component i: eta_i = a_i cos(theta_i), theta_i = k_i x - omega_i t + phase_i,
 *   u_i = a_i omega_i cosh(k_i (z + d)) / sinh(k_i d) cos(theta_i),
 *   a_i = du_i/dt = a_i omega_i^2 cosh(k_i (z + d)) / sinh(k_i d) sin(theta_i)
 * (acceleration leads velocity by 90 deg; the paper's eq 20 writes both with sin(.) in
 * phase, which is wrong: docs/model-soil-waves.md). Dispersion omega^2 = g k tanh(k d).
 * Morison per unit length (eq 18): f = rho C_M (pi D^2/4) a + rho/2 C_D D u|u|, with the
 * undisturbed water kinematics (the structure's own velocity is not subtracted, as in the
 * paper). Kinematics above MSL up to the instantaneous surface eta(t): Wheeler stretching
 * (default) or constant extrapolation of the z = 0 values; zero above eta. Or `mean`: the
 * linear kinematics up to the mean surface only (loads integrated over [-d, 0]).
 *
 * Vertical coordinate: z_msl_m, measured upward from mean sea level (the bed is at -depth).
 * The structural model's z from the pile tip is z_tip = z_msl + (pile tip depth below MSL).
 *
 * init / config: not RT-safe. Evaluation: RT-safe (no alloc, no I/O; a few kB of stack for
 * the per-call component phases), const on the struct. The struct is about 300 kB
 * (tabulated depth factors): allocate it, do not put it on a small stack. */
#ifndef OWT_WAVE_H
#define OWT_WAVE_H

#include <stddef.h>
#include <stdint.h>

#include "owt/err.h"

struct owt_cfg_node;

#define OWT_WAVE_MAX_COMPONENTS 512
#define OWT_WAVE_MAX_GAUSS 64
#define OWT_WAVE_MAX_SHAPES 8

enum owt_wave_kind { OWT_WAVE_NONE = 0, OWT_WAVE_REGULAR = 1, OWT_WAVE_JONSWAP = 2 };
/* Above MSL: Wheeler stretching to eta(t), constant extrapolation of the z = 0 values to
 * eta(t), or none: linear kinematics and loads integrated to the mean surface z = 0 only
 * (HydroDyn's WaveStMod 0, which the IEA 22-MW OpenFAST deck uses). */
enum owt_wave_stretch { OWT_WAVE_WHEELER = 0, OWT_WAVE_CONSTANT = 1, OWT_WAVE_MEAN = 2 };

struct owt_wave_params {
    enum owt_wave_kind kind;
    enum owt_wave_stretch stretch;
    double depth_m;   /* still-water depth d (IEA-22: 34) */
    double g_mps2;    /* 9.80665 */
    double rho_kgpm3; /* 1025 */
    double cm_coef;   /* inertia coefficient C_M (paper 1.0) */
    double cd_coef;   /* drag coefficient C_D (paper 0.6) */
    double x_m;       /* pile position along the wave direction (phase reference) */
    /* regular */
    double height_m; /* H (crest to trough), eta = H/2 cos(kx - omega t) */
    double period_s; /* T */
    /* JONSWAP */
    double hs_m;        /* significant wave height */
    double tp_s;        /* peak period */
    double gamma_ratio; /* peak enhancement factor (3.3) */
    double f_min_Hz;    /* discretization band */
    double f_max_Hz;
    size_t components_count; /* N <= OWT_WAVE_MAX_COMPONENTS */
    uint64_t seed;           /* phases and in-bin frequency offsets */
    /* Morison integration */
    size_t gauss_count; /* Gauss-Legendre points over [-d, eta] <= OWT_WAVE_MAX_GAUSS */
};

struct owt_wave {
    struct owt_wave_params p;
    size_t n;                              /* components in use (0 for NONE) */
    double amp_m[OWT_WAVE_MAX_COMPONENTS]; /* a_i */
    double omega_radps[OWT_WAVE_MAX_COMPONENTS];
    double k_radpm[OWT_WAVE_MAX_COMPONENTS];
    double phase_rad[OWT_WAVE_MAX_COMPONENTS]; /* includes k_i x */
    double e2kd[OWT_WAVE_MAX_COMPONENTS];      /* exp(-2 k_i d) */
    double inv_den[OWT_WAVE_MAX_COMPONENTS];   /* 1 / (1 - exp(-2 k_i d)) */
    double gauss_x[OWT_WAVE_MAX_GAUSS];        /* nodes on [-1, 1] */
    double gauss_w[OWT_WAVE_MAX_GAUSS];
    /* Wheeler: depth factor cosh(k_i s_g)/sinh(k_i d) at the stretched Gauss heights
     * s_g = d (1 + x_g)/2 (fixed for every eta), [g * n + i] */
    double wheeler_F[OWT_WAVE_MAX_GAUSS * OWT_WAVE_MAX_COMPONENTS];
};

/* Defaults: regular H 4 m, T 12 s, d 34 m, rho 1025, C_M 1.0, C_D 0.6, g 9.80665, Wheeler,
 * JONSWAP fields Hs 4, Tp 12, gamma 3.3, 0.02-0.5 Hz, N 200, seed 1; 24 Gauss points. */
void owt_wave_params_default(struct owt_wave_params *p);

/* Read a waves document node (keys: kind none|regular|jonswap, stretching wheeler|constant|mean,
 * depth_m, rho_kgpm3, cm_coef, cd_coef, x_m, height_m, period_s, hs_m, tp_s, gamma_ratio,
 * f_min_Hz, f_max_Hz, components_count, phase_seed, gauss_count; all optional over the defaults).
 * Errors: OWT_E_CONFIG / OWT_E_UNIT with d naming file:line. Not RT-safe. */
int owt_wave_params_from_cfg(const struct owt_cfg_node *node, struct owt_wave_params *p,
                             struct owt_diag *d);

/* Validate p, solve the dispersion relation per component, draw phases. Returns 0 or
 * OWT_E_RANGE / OWT_E_CONFIG (d may be NULL). w is caller-allocated (about 300 kB). */
int owt_wave_init(const struct owt_wave_params *p, struct owt_wave *w, struct owt_diag *d);

/* Wave number k [rad/m] with omega^2 = g k tanh(k d): Eckart's approximation refined by
 * Newton to 1e-14 relative. omega, g, d > 0 (else returns 0). RT-safe. */
double owt_wave_number_radpm(double omega_radps, double depth_m, double g_mps2);

/* JONSWAP one-sided spectral density S(f) [m^2/Hz] (DNV-RP-C205 3.5.5, with the
 * normalization A_gamma = 1 - 0.287 ln(gamma)). */
double owt_wave_jonswap_m2pHz(double f_Hz, double hs_m, double tp_s, double gamma_ratio);

/* Surface elevation eta(t) [m] at the pile. */
double owt_wave_elevation(const struct owt_wave *w, double t_s);

/* Horizontal water velocity and acceleration at height z (from MSL) at the pile, with the
 * stretching rule above MSL. Returns 0, or 1 when z is above the instantaneous surface or
 * below the bed (then *u = *a = 0). Outputs may not be NULL. */
int owt_wave_kinematics(const struct owt_wave *w, double t_s, double z_msl_m, double *u_mps,
                        double *a_mps2);

/* Morison force per unit length [N/m] on a cylinder of the given diameter; 0 above eta. */
double owt_wave_morison_Npm(const struct owt_wave *w, double t_s, double z_msl_m,
                            double diameter_m);

/* Shape functions for the generalized-force integral: fill psi[0..n_shapes-1] at z_msl_m. */
typedef void (*owt_wave_shape_fn)(double z_msl_m, void *ctx, double *psi);

/* out[j] = integral from the bed (-d) to eta(t) of f(z) psi_j(z) dz for j < n_shapes
 * (<= OWT_WAVE_MAX_SHAPES), with w->p.gauss_count Gauss-Legendre points. psi = NULL
 * means one shape psi = 1 (total force). With OWT_WAVE_MEAN the span is [-d, 0] whatever eta. Returns 0 or OWT_E_RANGE (n_shapes too large).
 * RT-safe. Example (docs/design.md 1.1): psi = {1, z_msl + 79} gives Q9 and Q11. */
int owt_wave_integrate(const struct owt_wave *w, double t_s, double diameter_m,
                       owt_wave_shape_fn psi, void *ctx, size_t n_shapes, double *out);

/* With OWT_WAVE_MEAN the Gauss nodes of owt_wave_integrate sit at fixed heights: fills
 * z_msl_m[0..gauss_count-1] with them and returns gauss_count; 0 (nothing filled that counts)
 * for the other stretching rules or no components. Lets a caller tabulate its shape
 * functions at the nodes once. RT-safe. */
size_t owt_wave_fixed_nodes(const struct owt_wave *w, double *z_msl_m);

/* owt_wave_integrate with OWT_WAVE_MEAN and the shapes tabulated at the nodes of
 * owt_wave_fixed_nodes, psi_nodes[g * n_shapes + j] = psi_j(z_g): the same sums bit for bit,
 * without the shape calls; *eta_m = owt_wave_elevation(w, t_s) (the same bits). Returns 0,
 * or OWT_E_RANGE (n_shapes, or another stretching rule). RT-safe. */
int owt_wave_integrate_fixed(const struct owt_wave *w, double t_s, double diameter_m,
                             const double *psi_nodes, size_t n_shapes, double *out, double *eta_m);

/* A single component on the mean surface in closed form: at every fixed node u = v F_g cos,
 * a = v omega F_g sin (v = a_1 omega), so the integral of owt_wave_integrate is
 * rho (C_M pi D^2/4 v omega sin P1_j + C_D D/2 v^2 cos |cos| P2_j) with the node sums
 * P1_j = sum_g (d/2) w_g F_g psi_j(z_g), P2_j = the same with F_g^2 (the depth factors are
 * positive). owt_wave_regular_moments fills P[0..n_shapes-1] = P1, P[n_shapes..] = P2 from
 * the shapes at the nodes of owt_wave_fixed_nodes (they depend on the nodes, the depth and
 * the wave number); owt_wave_integrate_regular gives the integral (the same to rounding) and
 * *eta_m. OWT_E_RANGE for another stretching rule or more than one component. RT-safe. */
int owt_wave_regular_moments(const struct owt_wave *w, const double *psi_nodes, size_t n_shapes,
                             double *P);
int owt_wave_integrate_regular(const struct owt_wave *w, double t_s, double diameter_m,
                               const double *P, size_t n_shapes, double *out, double *eta_m);

/* splitmix64 step (public so tests can reproduce draws): advances *state, returns 64 bits. */
uint64_t owt_wave_splitmix64(uint64_t *state);

#endif
