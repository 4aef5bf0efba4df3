/* soil.h: lateral soil reaction on the rigid monopile (p-y springs), paper eqs (23)-(26).
 *
 * The embedded pile (length L, diameter D) is a rigid body with the paper's coordinates
 * z measured upward from the pile tip (0 <= z <= L) and depth below mudline X = L - z.
 * Its displacement is u_x(z) = q9 + z*q11, u_y(z) = q10 - z*q12 (docs/design.md 1.1).
 * The soil is a layered profile (soft clay / sand / stiff clay, docs/design.md 1.3), discretized at
 * start-up into springs at composite Gauss-Legendre points; each spring stores its depth,
 * quadrature weight and precomputed curve constants (p_u, y_c, cap), so evaluation in the
 * hot path is arithmetic only.
 *
 * Units: p is a force per unit pile length [N/m]; the paper's eqs (24) and (26) multiply it
 * by D once more, which we do not (docs/model-soil-waves.md). Stiffness per unit length
 * [N/m^2]. Generalized forces: Q9, Q10 [N], Q11, Q12 [N*m].
 *
 * Biaxial rule: the 1-D curve is applied to the magnitude r = |(u_x, u_y)| of the local
 * displacement and the reaction is directed against it: p_vec = -p(r) * u_vec / r.
 * Soil damping: a dashpot per unit length proportional to the local 2x2 tangent stiffness,
 * c = 2*xi_soil*K_t/omega1 (omega1 from the caller's modal analysis), i.e. a force
 * -c * v_vec per unit length; for uniaxial motion c = 2*xi*k_t/omega1 with k_t = dp/dy.
 *
 * Generalized-coordinate arrays of length 4 are ordered q[0] = q9, q[1] = q10, q[2] = q11,
 * q[3] = q12 (OWT_SOIL_Q9..OWT_SOIL_Q12).
 *
 * init / config: not RT-safe (config reads). All evaluation functions: RT-safe (no alloc,
 * no block, no I/O), they only read the struct owt_soil. */
#ifndef OWT_SOIL_H
#define OWT_SOIL_H

#include <stddef.h>

#include "owt/err.h"

struct owt_cfg_node;

enum owt_soil_kind {
    OWT_SOIL_SOFT_CLAY = 0, /* Matlock (1970) */
    OWT_SOIL_SAND = 1,      /* API RP 2GEO */
    OWT_SOIL_STIFF_CLAY = 2 /* quarter-power curve, Matlock p_u */
};

enum owt_soil_q { OWT_SOIL_Q9 = 0, OWT_SOIL_Q10 = 1, OWT_SOIL_Q11 = 2, OWT_SOIL_Q12 = 3 };

#define OWT_SOIL_MAX_LAYERS 16
#define OWT_SOIL_MAX_SPRINGS 256
#define OWT_SOIL_GAUSS_PER_ELEMENT 4

/* Default multiple of c_u for the clay initial p-y modulus E_py (docs/model-soil-waves.md:
 * E_s ~ 500 c_u, the lower bound for normally consolidated clay in Bowles, Foundation
 * Analysis and Design, 5th ed., Table 5-6, and E_py ~ E_s after Vesic 1961). */
#define OWT_SOIL_EPY_CU_RATIO_DEFAULT 500.0

struct owt_soil_layer {
    enum owt_soil_kind kind;
    double top_m;          /* depth below mudline of the layer top, >= 0 */
    double bottom_m;       /* depth below mudline of the layer bottom, > top_m */
    double gamma_eff_Npm3; /* effective (submerged) unit weight gamma' */
    double cu_Pa;          /* undrained shear strength c_u (clays) */
    double eps50_ratio;    /* strain at half the peak deviator stress (clays) */
    double J_ratio;        /* Matlock's empirical J (clays), 0.25..0.5 */
    double epy_cu_ratio;   /* clay initial modulus E_py = epy_cu_ratio * c_u [N/m^2] */
    double phi_rad;        /* friction angle phi' (sand) */
    double k_Npm3;         /* sand initial modulus of subgrade reaction k (E_py = k*X) */
    int cyclic;            /* 1: cyclic sand curve (A = 0.9); clays support static only */
};

struct owt_soil_params {
    double diameter_m;     /* pile outer diameter D */
    double embed_length_m; /* embedded length L (tip to mudline) */
    double damping_ratio;  /* xi_soil: the paper's 0, 0.008, 0.08 */
    size_t elements_count; /* target number of Gauss elements over L (each has 4 points) */
    size_t n_layers;
    struct owt_soil_layer layers[OWT_SOIL_MAX_LAYERS];
};

/* One spring: the 1-D backbone curve at one depth, with its constants precomputed. */
struct owt_soil_spring {
    enum owt_soil_kind kind;
    double z_m;       /* height above the pile tip */
    double depth_m;   /* X = L - z */
    double weight_m;  /* quadrature weight (length) */
    double pu_Npm;    /* ultimate resistance p_u (sand: p_u, the plateau is A*p_u) */
    double yref_m;    /* y_c (soft clay), y50 (stiff clay); unused for sand */
    double ymax_m;    /* start of the plateau: 8 y_c, 16 y50; unused for sand */
    double kini_Npm2; /* initial modulus: clay E_py (cap), sand k*X (tanh slope at 0) */
    double ycap_m;    /* clays: end of the linear cap branch p = kini*y (continuous) */
    double a_ratio;   /* sand A factor */
    double exp_ratio; /* clays: power-law exponent (1/3 soft, 1/4 stiff) */
};

struct owt_soil {
    struct owt_soil_params p;
    size_t n_springs;
    struct owt_soil_spring spring[OWT_SOIL_MAX_SPRINGS];
    /* set by owt_soil_init: every spring is clay with a linear initial branch, its
     * ycap^2, and the 4x4 (q9..q12) stiffness of the linear branches (genforce fast path) */
    int all_clay;
    double ycap2_m2[OWT_SOIL_MAX_SPRINGS];
    double klin[16];
    /* the springs' lowest and highest z and the smallest ycap^2: the pile's displacement
     * |u(z)|^2 is convex in z, so its values at the two ends bound every spring's */
    double lin_z_m[2], lin_ycap2_min_m2;
};

/* Reaction of the soil, for outputs ("soil reaction at the mudline", docs/design.md 1.4). */
struct owt_soil_out {
    double force_x_N;   /* total soil force on the pile, x (= Q9 incl. damping) */
    double force_y_N;   /* total soil force on the pile, y (= Q10 incl. damping) */
    double moment_x_Nm; /* soil moment on the pile about the mudline point, about x */
    double moment_y_Nm; /* soil moment on the pile about the mudline point, about y */
    double disp_x_m;    /* pile displacement at the mudline, x */
    double disp_y_m;    /* pile displacement at the mudline, y */
    double p_top_Npm;   /* |p| at the shallowest spring (magnitude, N/m) */
};

/* IEA-22 monopile (D 10 m, L 45 m), xi 0, 12 elements, no layers. */
void owt_soil_params_default(struct owt_soil_params *p);

/* Read a soil document node: keys damping_ratio, elements_count (optional), and layers: a
 * sequence of maps with kind (soft_clay | sand | stiff_clay), top_m, bottom_m,
 * gamma_eff_Npm3, and per kind cu_Pa, eps50_ratio, J_ratio, epy_cu_ratio (clays),
 * friction_angle_deg, k_Npm3 (sand), loading (static | cyclic). Geometry comes from the
 * caller (the structure config): diameter_m, embed_length_m. On error d names file:line and
 * OWT_E_CONFIG (or OWT_E_UNIT) is returned; *p is then unspecified. Not RT-safe. */
int owt_soil_params_from_cfg(const struct owt_cfg_node *node, double diameter_m,
                             double embed_length_m, struct owt_soil_params *p, struct owt_diag *d);

/* Validate p and discretize into springs (layers must cover [0, L] without gaps/overlap;
 * element boundaries are placed at layer boundaries and at Matlock's transition depth X_r
 * so the quadrature is exact for the piecewise-linear p_u). Returns 0, or OWT_E_CONFIG /
 * OWT_E_RANGE with d filled (d may be NULL). s is caller-allocated (about 20 kB). */
int owt_soil_init(const struct owt_soil_params *p, struct owt_soil *s, struct owt_diag *d);

/* Build the spring of layer L at depth X below mudline for pile diameter D (weight 0).
 * Used by owt_soil_init and by tests to evaluate a curve at any depth. */
int owt_soil_spring_at(const struct owt_soil_layer *L, double depth_m, double diameter_m,
                       double embed_length_m, struct owt_soil_spring *out);

/* Backbone curve, odd in y: returns p(y) [N/m] (same sign as y: the resistance magnitude;
 * the reaction on the pile is -p) and, if kt_Npm2 is not NULL, the tangent dp/dy >= 0. */
double owt_soil_curve_Npm(const struct owt_soil_spring *sp, double y_m, double *kt_Npm2);

/* Generalized soil forces Q9..Q12 (eq 26 without the extra D), including the damping
 * dashpots when damping_ratio > 0 and omega1_radps > 0 (qdot may be NULL: no damping).
 * q, qdot, Q: length 4 (OWT_SOIL_Q9..). RT-safe. */
void owt_soil_genforce(const struct owt_soil *s, const double *q, const double *qdot,
                       double omega1_radps, double *Q);

/* Set the soil damping ratio xi_soil of an initialized model (>= 0; a start-up analysis
 * runs without the dashpots and puts the ratio back) and return the previous one. */
double owt_soil_set_damping_ratio(struct owt_soil *s, double damping_ratio);

/* Tangent stiffness K = -dQ/dq (4x4, row-major, symmetric, >= 0) of the springs at q, and,
 * if C is not NULL, the damping matrix C = -dQ/dqdot = 2*xi/omega1 * K. RT-safe. */
void owt_soil_tangent(const struct owt_soil *s, const double *q, double omega1_radps, double *K,
                      double *C);

/* Soil reaction at the mudline for outputs (forces include damping if qdot given). RT-safe. */
void owt_soil_output(const struct owt_soil *s, const double *q, const double *qdot,
                     double omega1_radps, struct owt_soil_out *out);

#endif
