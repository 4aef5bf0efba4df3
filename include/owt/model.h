/* model.h: the structural model of the turbine (docs/design.md 1.1-1.2, paper section 2).
 *
 * 12 generalized coordinates of the paper (full index 0..11 = q1..q12), optionally the two
 * strokes of a nacelle mass damper (full index 12, 13) and the rotor azimuth/speed:
 *   0..2  edgewise tip deflection of blades 1..3 (shape phi2y, + in the rotation direction)
 *   3..5  flapwise tip deflection of blades 1..3 (shape phi2x, + downwind)
 *   6, 7  tower fore-aft (x) / side-side (y) modal amplitude (shape phi1 of eq 4)
 *   8, 9  rigid pile translation at the tip, x / y
 *   10,11 rigid pile rotation: u_x = q9 + z q11, u_y = q10 - z q12 (z above the pile tip)
 *   12,13 damper mass stroke relative to the nacelle, x / y
 * Active coordinates: fixed base drops 8..11, no damper drops 12..13, no rotor drops 0..5.
 * State x = [q_act (n), qd_act (n), (azimuth, rotor speed if the rotor-speed DOF is on)].
 *
 * Axes: x downwind, y side-side, z up (owt/aero.h). Blade j at azimuth psi_j sits at
 * y = -r sin psi, z = z_hub + r cos psi (0 = up); e_r = (0, -sin, cos), e_t = de_r/dpsi.
 *
 * Every material point's velocity is affine, u' = A qd + B q + c; M, C_gyro, K_rot and
 * f_rot are formed from A, dA/dt, B, dB/dt, c, dc/dt column by column with span and height
 * integrals precomputed in owt_model_init() (docs/model.md). The RHS allocates nothing.
 *
 * owt_model_init() is not RT-safe (reads nothing, but is O(quadrature)); owt_model_rhs()
 * and owt_model_output() are RT-safe. */
#ifndef OWT_MODEL_H
#define OWT_MODEL_H

#include <stddef.h>

#include "owt/err.h"

struct owt_soil;
struct owt_wave;
struct owt_aero;
struct owt_sim_out;
struct owt_cfg_node;

#define OWT_MODEL_NF 14                        /* full coordinate count */
#define OWT_MODEL_MAX_X (2 * OWT_MODEL_NF + 2) /* longest state */
#define OWT_MODEL_MAX_SEG 64
#define OWT_MODEL_MAX_BLADE 96
#define OWT_MODEL_MAX_POINTS 8
#define OWT_MODEL_MAX_COLQ 512 /* column quadrature points */
#define OWT_MODEL_MAX_AERO 128 /* aero elements per blade */

enum owt_dof {
    OWT_DOF_EDGE1 = 0,
    OWT_DOF_FLAP1 = 3,
    OWT_DOF_TWR_FA = 6,
    OWT_DOF_TWR_SS = 7,
    OWT_DOF_PILE_X = 8,
    OWT_DOF_PILE_Y = 9,
    OWT_DOF_PILE_RX = 10,
    OWT_DOF_PILE_RY = 11,
    OWT_DOF_DAMPER_X = 12,
    OWT_DOF_DAMPER_Y = 13
};

/* One segment of the vertical column (pile + monopile + tower), properties linear from
 * the bottom (0) to the top (1) value. Heights above MSL. */
struct owt_model_seg {
    double z0_m, z1_m;
    double m0_kgpm, m1_kgpm; /* steel (structural) mass per length */
    double ei_fa0_Nm2, ei_fa1_Nm2, ei_ss0_Nm2, ei_ss1_Nm2;
    double outer_diameter_m; /* for added mass and flooded water (0: none) */
    double wall_thickness_m;
};

struct owt_model_point { /* lumped mass (a rigid body above the tower top) */
    double mass_kg;
    double z_m; /* above MSL */
    /* With rna_rigid, a point above the tower top is a rigid body on it: its CM offset from
     * the yaw axis (x downwind, y; z is z_m) and its inertia about its CM (tower-top axes:
     * xx roll, yy pitch). Ignored (on the axis, no inertia) otherwise. */
    double x_m, y_m;
    double inertia_xx_kgm2, inertia_yy_kgm2;
};

struct owt_model_params {
    /* geometry, heights above MSL */
    double z_tip_m;        /* pile tip, -79 */
    double z_mudline_m;    /* -34 */
    double z_flex_base_m;  /* bottom of the flexible member: -34 (mudline) or 15 (paper) */
    double z_tower_top_m;  /* top of the flexible member, 164.386 */
    double z_hub_m;        /* 170 */
    double z_tower_base_m; /* output section of the tower-base moment, 15 */
    size_t n_seg;
    struct owt_model_seg seg[OWT_MODEL_MAX_SEG]; /* from the tip up, contiguous */
    double tower_shape_coef[5];                  /* phi1 = sum c_k h^k, k = 2..6 */
    /* water */
    double rho_water_kgpm3;
    double added_mass_coef; /* Ca on the submerged column (mudline to MSL) */
    double flooded_to_m;    /* interior water from the mudline up to this height (0 = MSL) */
    /* rotor */
    int rotor; /* 0: no blades (tests) */
    double hub_radius_m;
    size_t n_blade;                           /* blade table rows */
    double blade_span_m[OWT_MODEL_MAX_BLADE]; /* from the root */
    double blade_m_kgpm[OWT_MODEL_MAX_BLADE];
    double blade_ei_flap_Nm2[OWT_MODEL_MAX_BLADE];
    double blade_ei_edge_Nm2[OWT_MODEL_MAX_BLADE];
    double flap_shape_coef[5]; /* phi2x */
    double edge_shape_coef[5]; /* phi2y */
    double rotor_speed_radps;  /* prescribed (or initial) speed */
    double azimuth0_rad;
    int rotor_speed_dof;
    double drivetrain_inertia_kgm2; /* rotor + generator about the shaft */
    /* The RNA as a rigid body on the tower top (docs/model.md 2a): the points above the
     * top and the rotor translate and rotate with the tower-top slope (CM offsets, the
     * overhang, their inertias, the overhang's gravity moment), the rotor's transverse and
     * polar inertia ride the slope, and the aero torque reaches the side-side coordinates.
     * 0: the paper's point masses on the tower axis. */
    int rna_rigid;
    double hub_x_m;        /* rotor apex from the yaw axis, + downwind (upwind overhang < 0) */
    double shaft_tilt_rad; /* rotor axis nose up (IEA-22: 6 deg); with rna_rigid only */
    double precone_rad;    /* blades coned upwind (IEA-22: 4 deg); with rna_rigid only */
    /* lumped masses (nacelle, hub, yaw bearing, transition piece) */
    size_t n_point;
    struct owt_model_point point[OWT_MODEL_MAX_POINTS];
    /* damping ratios of the structural modes (stiffness-like per DOF, docs/model.md) */
    double tower_damping_fa_ratio, tower_damping_ss_ratio;
    double blade_flap_damping_ratio, blade_edge_damping_ratio;
    /* gravity */
    double g_mps2;
    int blade_gravity; /* k_b3 cos(psi) geometric stiffness and edge gravity forcing */
    int p_delta;       /* column geometric (gravity) softening */
    /* foundation */
    int fixed_base;
    /* nacelle mass damper */
    int damper;
    double damper_mass_kg, damper_stiff_Npm, damper_damp_Nspm;
    double damper_stroke_m, damper_stop_stiff_Npm, damper_z_m;
    /* quadrature */
    int gauss_per_seg;       /* Gauss points per column segment */
    int gauss_per_blade_seg; /* per blade table interval */
};

/* Inputs held between steps (sample-and-hold). */
struct owt_model_in {
    double hub_force_N[2];    /* external force at the hub, x / y (stand-in for aero) */
    double damper_force_N[2]; /* actuator force on the damper mass */
    double gen_torque_Nm;     /* rotor-speed DOF */
    double pitch_rad[3];      /* passed to aero */
};

/* Loads the model evaluates; all borrowed (NULL = absent) and must outlive the model. */
struct owt_model_loads {
    const struct owt_soil *soil;
    double omega1_radps; /* for soil damping c = 2 xi k_t / omega1 */
    const struct owt_wave *wave;
    double wave_diameter_m;
    struct owt_aero *aero;
};

struct owt_model; /* opaque; large (tens of kB), allocate with owt_model_create */

/* IEA-22-like defaults without tables (n_seg = n_blade = 0): geometry, shapes of the paper,
 * gravity, damping ratios. Tables come from owt_model_params_from_cfg() or the caller. */
void owt_model_params_default(struct owt_model_params *p);

/* Read the `turbine` mapping (config/turbine.yaml): CSV tables, masses, options. */
int owt_model_params_from_cfg(const struct owt_cfg_node *turbine, struct owt_model_params *p,
                              struct owt_diag *d);

int owt_model_create(const struct owt_model_params *p, struct owt_model **out, struct owt_diag *d);
void owt_model_free(struct owt_model **m);

/* Loads are attached after creation (aero element shapes are precomputed here). */
int owt_model_set_loads(struct owt_model *m, const struct owt_model_loads *l);
void owt_model_set_input(struct owt_model *m, const struct owt_model_in *in);

const struct owt_model_params *owt_model_params(const struct owt_model *m);
size_t owt_model_n_state(const struct owt_model *m);
size_t owt_model_n_dof(const struct owt_model *m);         /* active coordinates n */
const int *owt_model_dof_index(const struct owt_model *m); /* full index of active k */
/* Initial state: rest, q = 0, azimuth0 and the rotor speed. x: n_state. */
void owt_model_initial_state(const struct owt_model *m, double *x);

/* Initial conditions from a `simulation.initial` mapping (NULL: none, x unchanged); the
 * values are added to x (the simulator passes zeros and adds them to the rest state, or to
 * the static equilibrium with start: static, so a free decay starts from the equilibrium):
 *   start: rest | static          (static: *start_static = 1, the caller then solves)
 *   <coordinate>_m / _rad: value  (any active coordinate by owt_model_dof_name(), e.g.
 *                                  q7_tower_fa_m, q11_pile_rot_x_rad, damper_x_m)
 *   <coordinate>_mps / _radps     (its rate)
 * q11 and q12 are rotations (_rad, _radps), every other coordinate a length (_m, _mps).
 * The rotor azimuth is simulation.azimuth0_deg (owt_model_params.azimuth0_rad).
 * OWT_E_CONFIG naming the line for an unknown or inactive coordinate. Not RT-safe. */
int owt_model_initial_from_cfg(const struct owt_model *m, const struct owt_cfg_node *node,
                               double *x, int *start_static, struct owt_diag *d);

/* Static equilibrium at time t with the current inputs: the coordinates q of x (active, n)
 * such that qdd = 0 with qd = 0 (Newton on the RHS, central-difference Jacobian; the
 * rotor in exact mode meanwhile, the held loads dropped after). Rates, azimuth and rotor
 * speed of x are kept (the rates are set to 0). Gravity, the held hub force, the rotor's
 * loads at t, the wave load at t and the soil springs all enter. Returns 0,
 * OWT_E_SOLVER_CONV (no convergence in 40 iterations) or an RHS error. Not RT-safe. */
int owt_model_static_solve(struct owt_model *m, double t_s, double *x);

/* x' = f(t, x). A pure function of t, x, the inputs and the held loads: the result of the
 * last call is reused when all of these are bit-identical (owt_model_set_loads() drops it;
 * call it again after changing a borrowed load object's parameters). Returns 0, or OWT_E_LINALG (mass matrix not positive definite),
 * OWT_E_RANGE (non-finite load). RT-safe. */
int owt_model_rhs(struct owt_model *m, double t_s, const double *x, double *xdot);

/* Aerodynamic coupling. per_stage (default of the model): every RHS evaluation calls the
 * BEM rotor with the structural velocities of that stage. per_step: the RHS uses the loads
 * of the last owt_model_update_aero() (held over the step, as OpenFAST's glue code);
 * the simulator updates them at every integrator step start (docs/model.md 4). */
void owt_model_set_aero_per_step(struct owt_model *m, int per_step);
int owt_model_aero_per_step(const struct owt_model *m);
/* The rotor in exact mode (owt_aero_set_exact), for linearization; a no-op without one. */
void owt_model_set_aero_exact(struct owt_model *m, int exact);
/* The reference assembly of the blades' entries (1): every column pair formed at each
 * evaluation, as docs/model.md 3 writes it, instead of their harmonics in the azimuth
 * fitted at creation (0, the default; the same to rounding). For tests and accuracy runs. */
void owt_model_set_reference(struct owt_model *m, int reference);
/* Evaluate the rotor at (t, x) with the current inputs and hold the loads (a no-op when
 * t, x and the pitch equal those of the held loads, or without a rotor). RT-safe. */
int owt_model_update_aero(struct owt_model *m, double t_s, const double *x);

/* Full matrices (NF x NF, row-major) at time t and state x: M, C (gyro + structural,
 * soil excluded), K (elastic + rotational + geometric), f (f_rot + gravity forcing). */
int owt_model_matrices(struct owt_model *m, double t_s, const double *x, double *M, double *C,
                       double *K, double *f);

/* Energy of the conservative part (no rotation): kinetic 1/2 qd'M qd plus elastic and
 * geometric potential 1/2 q'K q. */
double owt_model_energy_J(struct owt_model *m, double t_s, const double *x);

/* Outputs (docs/design.md 1.4) at (t, x): nacelle motion, moments by force summation, soil, wave,
 * damper, q/qd. Fields this module does not own (pitch, wind, ...) are left alone. */
int owt_model_output(struct owt_model *m, double t_s, const double *x, struct owt_sim_out *y);

/* The moment vector (x, y, z; N m) about the tower top (yaw axis) of the blades' d'Alembert
 * forces -m a at (t, x) with qdd = 0: the velocity and displacement terms of the blade
 * kinematics only (gyroscopic, Coriolis, centripetal; no gravity, no aero). With the rigid
 * RNA a tower-top pitch rate theta' under the spin Omega gives the gyroscopic
 * moment I_x Omega theta' about z (I_x = 3 int m r^2), the reaction the tower carries in
 * yaw (docs/model.md 2a). Not for the hot path. */
int owt_model_rotor_inertial_moment(struct owt_model *m, double t_s, const double *x,
                                    double moment_Nm[3]);

/* Work done since creation, for tests and benchmarks: RHS calls (memo hits included), the
 * structural part's assemblies (M, C, K and the forces of rotation and gravity; kept while the
 * rotor state repeats), wave-load integrals (kept per stage time) and mass-matrix factors. */
struct owt_model_counts {
    unsigned long rhs_calls, struct_assembles, wave_integrals, factors;
};
void owt_model_get_counts(const struct owt_model *m, struct owt_model_counts *c);

/* Name of full coordinate i ("q7_tower_fa", ...). */
const char *owt_model_dof_name(int full_index);

/* Generalized mass of the fixed-base first tower mode and its stiffness (for tests). */
void owt_model_tower_gen(const struct owt_model *m, double *mass_kg, double *stiff_Npm);

/* Evaluate phi(h) = sum_{k=2..6} c[k-2] h^k and its derivatives. */
double owt_model_shape(const double c[5], double h, double *d1, double *d2);

#endif
