/* aero_impl.h: private pieces shared by the aero sources. */
#ifndef OWT_AERO_IMPL_H
#define OWT_AERO_IMPL_H

#include <stddef.h>
#include <stdint.h>

/* Upper bound on blade elements (warm-start storage lives inside struct owt_aero). */
#define AERO_MAX_ELEM 1024
#define AERO_GAUSS_MAX 16 /* Gauss points per panel (aero.gauss_points_count) */
#define AERO_TWR_MAX 512  /* tower radius table (0.5 m steps over 150 m: 300) */

/* Airfoil polar, piecewise linear in the angle of attack (radians, increasing). The look-up
 * index: bucket[b] is the segment holding alpha = bucket_a0_rad + b / bucket_inv_rad, on a
 * uniform grid no coarser than the table's finest spacing, so a look-up is one index and at
 * most a step or two (bucket NULL: binary search). Either way the segment is the same, so
 * the values are identical. slope (built with the index; NULL: none) holds the segments'
 * dcl, dcd, dcm per rad of alpha, three per segment lo in [0, n-2]: the residual evaluates
 * cl[lo] + (a - alpha[lo]) slope[3 lo], and its derivatives take the same slopes. */
struct aero_polar {
    size_t n;
    const double *alpha_rad, *cl, *cd, *cm;
    const double *slope;
    const uint16_t *bucket;
    size_t nbucket;
    double bucket_a0_rad, bucket_inv_rad;
};

#define AERO_NB 3 /* blades */
/* torsion passes per call in exact mode: each removes ~93 % of the twist's error, so 16
 * leave < 1e-18 of it, whatever the previous call left */
#define AERO_EXACT_PASSES 16

struct owt_wind;

/* The rotor (owt/aero.h): parameters set by owt_aero_create() (bem_build.c), the state
 * carried between calls and the scratch of owt_aero_loads() (bem.c). */
struct owt_aero {
    size_t n;    /* elements per blade */
    double *r_m; /* along the coned pitch axis, from the rotor centre */
    double *w_m; /* quadrature weights */
    double *chord_m, *twist_rad, *cone_rad, *rplane_m, *sigma_p;
    double *cos_cone, *sin_cone, *x_m; /* x_m: element offset along x (downwind) from the hub */
    /* arm_frac: chordwise arm (fraction of chord, + toward the TE) from where lift and drag
     * act to the torsion axis (section model: the shear centre; beam model: the reference
     * axis, the shear centre entering through the internal forces); gj_Nm2: torsional
     * rigidity about the shear centre */
    double *arm_frac, *gj_Nm2;
    int ac_on_axis; /* aero_centre: 1 reference_axis, 0 quarter_chord (AeroDyn's AC line) */
    int tors_beam;  /* torsion_model: 1 beam, 0 section (docs/model-aero.md) */
    /* beam: the shear centre from the reference axis (chordwise + toward the TE, flapwise +
     * toward the suction side), mass per length, the mass centre from the reference axis
     * (chordwise, flapwise) and M44 - M55 (the propeller moment's inertia) */
    double *ys_m, *xs_m, *mass_kgpm, *ycm_m, *xcm_m, *dinert_kgm;
    double *cos_tw, *sin_tw; /* beam: cos, sin of the twist */
    /* beam scratch (n each, one blade): pn, pt, cos and sin of the section pitch, sin of the
     * deflected cone */
    double *pn_scr, *pt_scr, *th_c_scr, *th_s_scr, *cone_s_scr;
    double omega2_rad2ps2;     /* rotor speed squared of the call */
    double *tors_rad[AERO_NB]; /* static elastic twist per element, nose-up positive */
    double *mom_Nmpm;          /* scratch (2n): pitching moment per length, section torque */
    double *vx_scr;            /* scratch (2n): inflow of one blade */
    double *cone_c_scr;        /* scratch (n): cos of the deflected local cone of one blade */
    int torsion_passes;        /* 0: rigid blade */
    int exact;                 /* owt_aero_set_exact: history-free solves */
    struct aero_polar *pol;    /* one blended polar per element */
    double *pol_pool;
    uint16_t *bucket_pool;
    double *slope_pool;
    double *c_tip,
        *c_hub; /* Prandtl exponents times |sin phi|: B/2 (R - r)/r, B/2 (r - R_hub)/R_hub */
    /* aero.prandtl_table_count = N > 0 (legacy BEM only): Prandtl's tip times hub factor of
     * element i at phi = k (pi/2) / N, k = 0..N, in f_tab[i (N + 1) + k], linear between
     * (aero_prandtl_fill); NULL: evaluated in every residual */
    double *f_tab;
    size_t f_tab_n;
    double f_tab_inv_rad, f_tab_step_rad; /* N / (pi/2), (pi/2) / N */
    /* warm start of element i of blade j (bem_solve.c): the root phi_rad of its last solve
     * (<= 0: none) and the linear prediction of the root from there, dphi/dlambda and
     * dphi/dtheta at lambda = vx / vy and section pitch theta of that solve */
    struct aero_warm {
        double phi_rad, lam, th_rad, dphi_dlam, dphi_dth;
    } warm[AERO_NB][AERO_MAX_ELEM];
    int have_prev;
    /* spread solve (aero.bem_spread_hold_s, bem.c): k > 1 solves 1/k of the elements
     * per call; every other element takes its last solve moved linearly by the change of
     * its inflow and section pitch since (the linearized induction: wind, structural
     * velocities, rotor speed, pitch and twist), at most spread_hold_s: k = 1 + the hold
     * over the interval between the calls (owt_aero_set_call_step), 1 until that is set */
    double spread_hold_s;
    int spread_k;
    struct aero_hold { /* element i of blade j at its last solve */
        double L[3];   /* loads per length: pn, pt, moment */
        double vx, vy; /* inflow */
        double th;     /* section pitch (twist + pitch - elastic twist) */
        double jac[9]; /* d(pn, pt, moment)/d(vx, vy, theta): jac[3 load + variable] */
        /* beam torsion with the section angle held (tors_angle_k > 1, bem.c beam_step_held):
         * ys c0 - xs s0, ys s0 + xs c0, xcm s0 - ycm c0, (M44 - M55) s0 c0 at the section
         * pitch's cos c0 and sin s0 of the last refresh */
        double tc[4];
    } hold[AERO_NB][AERO_MAX_ELEM];
    /* aero.torsion_angle_hold_s: with the spread and the beam torsion, the section angle's
     * products in the torque refreshed every tors_angle_k calls per blade (1: every call);
     * tors_call counts the calls since the reset, tc_ok[j]: blade j's tc are set */
    double tors_angle_hold_s;
    int tors_angle_k;
    unsigned tors_call;
    int tc_ok[AERO_NB];
    double rho_kgpm3, r_tip_m, r_hub_m, hub_height_m;
    /* shaft tilt (nose up > 0) and the tower influence (AeroDyn TwrPotent = 1: potential
     * flow round the tower, radius at the element's height, docs/model-aero.md) */
    double cos_tilt, sin_tilt;
    int twr_shadow;
    int defl_geom;             /* use owt_aero_in.flap_disp_m / flap_slope_rad */
    double hub_x_m;            /* apex from the tower axis, + downwind */
    double twr_z0_m, twr_dz_m; /* uniform radius table: z0 + k dz, k < twr_n */
    size_t twr_n;
    double twr_R_m[AERO_TWR_MAX];
    int tip_loss, hub_loss;
    int bem_polar; /* bem_model: 1 polar (AeroDyn BEM_Mod 2, the IEA-22 deck), 0 legacy (CCBlade) */
    double ind_tsr_off, ind_tsr_full; /* induction weight vs tip-speed ratio (owt_aero_loads) */
    /* schedule */
    size_t ns;
    double *s_wind_mps, *s_pitch_rad, *s_omega_radps;
    /* generator law */
    double gen_rated_Nm, gen_k_Nms2;
    double gen_eff; /* electrical / shaft power */
    struct owt_wind *wind;
    /* scratch of one blade's inflow (bem.c): pos_scr (4n) the elements' x where the wind is
     * sampled (with the hub's displacement), then x, y, z from the apex; uvw_scr (3n) the
     * wind there */
    double *pos_scr, *uvw_scr;
};

/* Polar look-up, linear in alpha (wrapped into [-pi, pi)); cl returned, cd and cm through
 * the pointers. */
double aero_polar_eval(const struct aero_polar *p, double alpha_rad, double *cd, double *cm);
/* Linear interpolation in a table with increasing x, clamped at the ends. */
double aero_interp(const double *x, const double *y, size_t n, double v);
/* Tower influence (AeroDyn TwrPotent = 1): the velocity change (du, dv) per unit free-stream
 * u at (x, y) from the axis of a cylinder of radius R (x downwind): u (-xb^2 + yb^2)/(xb^2 +
 * yb^2)^2, u (-2 xb yb)/(xb^2 + yb^2)^2 with xb = x/R, yb = y/R; 0 inside the cylinder. */
void aero_tower_potential(double x_m, double y_m, double r_m, double *du, double *dv);

/* ---- one element's solve (bem_solve.c) ---------------------------------------------- */

/* What the loads of an element need from one evaluation of Ning's residual at inflow angle
 * phi. */
struct bem_state {
    double phi, a, ap, cl, cd, cm, sin_phi, cos_phi;
};

/* The residual's context: set per element by aero_solve_element, except the rotor-wide
 * switches and counters the caller sets once per call. */
struct bem_ctx {
    double vx, vy; /* normal and tangential inflow without induction, > 0 */
    double vx_vy;  /* vx / vy = 1 / lambda_r */
    double theta_rad, sigma_p, c_tip, c_hub;
    int tip_loss, hub_loss;
    const double *f_tab; /* the element's Prandtl table (owt_aero f_tab) or NULL */
    size_t f_tab_n;
    double f_tab_inv_rad, f_tab_step_rad;
    int polar;            /* AeroDyn's polar BEM (BEM_Mod 2): see bem_residual */
    double cos_cant;      /* polar: cos of the element's local cone (deflected) */
    double k_fac, kp_fac; /* k and k' of the legacy form times these (legacy: 1) */
    const struct aero_polar *pol;
    struct bem_state st; /* at the last evaluation */
    double cn, ct;       /* of the last evaluation */
    /* the last evaluation's intermediates, for its derivatives (bem_solve.c residual_slopes):
     * the polar's slopes per rad of alpha; the loss factor F; k = Ak cn, k' = Bk ct before
     * the high-induction scaling; the loss factor's slope dF/dphi (f_mode 1: F_phi; 2: from
     * the evaluated factors P = 2/pi acos(x), x = exp(-f), f = c / |sin phi_N| and
     * r_as = d ln|sin phi_N| / dphi; 0: F constant) */
    double dcl, dcd, dcm;
    double lin_lo_rad, lin_hi_rad; /* steps of phi within the polar's and the table's segments */
    double F, k, kp0, Ak, Bk, iom; /* iom = 1 / (1 - a) */
    int f_mode;
    double F_phi, Pt, Ph, xt, xh, ft, fh, r_as;
    unsigned evals; /* residual evaluations (the cost counter of owt_aero_out) */
    double xtol;    /* Brent's angle tolerance: 1e-10 rad, 0 (to rounding) when exact */
};

/* Ning's residual of the context's element at inflow angle phi (bem_residual.c): its value,
 * the state and the intermediates in c; each call counts in c->evals. */
double aero_bem_residual(struct bem_ctx *c, double phi);

/* The derivatives of the last evaluation (c->st) in the windmill branch phi in (0, pi/2), by
 * forward differentiation of aero_bem_residual: of the residual R and the inductions a, a'
 * with respect to phi at fixed inflow and section pitch (R_phi: the Newton slope), and with
 * respect to theta at fixed phi. Returns -1 outside the branch, on a non-finite slope or
 * R_phi = 0. */
struct bem_slopes {
    double R_phi, R_th, a_phi, a_th, ap_phi, ap_th;
};
int aero_residual_slopes(const struct bem_ctx *c, struct bem_slopes *o);

/* Element i of blade j at inflow (vx, vy) (normal, tangential; a->cone_c_scr[i] holds the
 * element's deflected cone cosine) and section pitch theta, with the rotor's induction
 * weight s_ind in [0, 1] (0 for a parked or idling rotor, 1 in operation, a smooth blend of
 * the two load sets between): the loads per length L = {pn, pt, moment}; jac (may be NULL)
 * d(L)/d(vx, vy, theta), jac[3 load + variable]. Updates the element's warm start. Returns
 * 1 when the root find failed (loads without induction), else 0. */
int aero_solve_element(struct owt_aero *a, struct bem_ctx *c, int j, size_t i, double vx, double vy,
                       double theta, double s_ind, double L[3], double *jac);

/* For tests/aero/test_aero_slopes.c: Ning's residual R of element i (a->cone_c_scr[i] its
 * cone cosine) at inflow (vx, vy) > 0, section pitch theta and inflow angle phi, with its
 * k, a, a' and loads L per length, and the analytic derivatives the solver uses: d = dR/dphi,
 * dR/dtheta, da/dphi, da/dtheta, da'/dphi, da'/dtheta; dl = dL/dphi, dlth = dL/dtheta (phi at
 * fixed inflow and theta, theta at fixed phi). Returns -1 (derivatives not set) outside the
 * windmill branch phi in (0, pi/2) or where they are not finite. */
struct aero_slope_probe {
    double R, k, a, ap, d[6], L[3], dl[3], dlth[3];
};
int aero_element_slopes(struct owt_aero *a, size_t i, double vx, double vy, double theta,
                        double phi, struct aero_slope_probe *o);

/* Fills a->f_tab (a->f_tab_n intervals, allocated) from a->c_tip, c_hub and the tip_loss,
 * hub_loss switches, each entry as bem_residual evaluates the factor. */
void aero_prandtl_fill(struct owt_aero *a);

/* xoshiro256** (Blackman & Vigna 2018), seeded through splitmix64. */
struct aero_rng {
    uint64_t s[4];
};
void aero_rng_seed(struct aero_rng *r, uint64_t seed);
uint64_t aero_rng_next(struct aero_rng *r);
double aero_rng_uniform(struct aero_rng *r); /* [0, 1), 53 bits */

#endif
