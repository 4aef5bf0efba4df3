/* aero.h: blade-element momentum (BEM) rotor of the IEA 22-MW turbine with its wind field.
 *
 * The rotor owns its blade elements (chord, twist, blended airfoil polar per element), the
 * wind field (owt/wind.h) and the steady-state operating schedule. Each call of
 * owt_aero_loads() solves Ning's single-equation BEM residual in the inflow angle on every
 * element of every blade (Prandtl tip/hub loss, Buhl high-induction correction) by Newton
 * with the residual's analytic slope, started from the element's previous root moved by its
 * linear prediction (tolerance 1e-5 rad, loads corrected to second order), falling back to
 * Ning's bracketed Brent root find, which always converges. The relative velocity includes the
 * structure's own motion (hub fore-aft/side-side, blade flap and edge) so aerodynamic
 * damping appears. Model choices and measured accuracy: docs/model-aero.md.
 *
 * Frames (docs/design.md 1.1): x downwind (fore-aft), y side-side (to the left looking
 * downwind), z up. Blade j azimuth psi_j: 0 = pointing up, increasing with rotation; the
 * rotor turns clockwise seen from upwind, so a blade at psi sits at
 * y = -r sin(psi), z = z_hub + r cos(psi) (precone neglected in the position). With
 * aero.shaft_tilt_deg the rotor axis is n = (cos t, 0, -sin t) (nose up) and the blade's radial
 * direction (sin t cos psi, -sin psi, cos t cos psi); pn acts along n (thrust_N: along n).
 * aero.tower_shadow adds AeroDyn's potential-flow tower influence (TwrPotent = 1) to the
 * inflow of elements below the tower top (docs/model-aero.md).
 *
 * Create/free allocate and are not RT-safe; owt_aero_loads() and owt_aero_schedule() are
 * RT-safe (no allocation, no stdio, bounded work). */
#ifndef OWT_AERO_H
#define OWT_AERO_H

#include <stddef.h>

#include "owt/err.h"

struct owt_cfg_node;
struct owt_wind;

struct owt_aero; /* BEM rotor with its wind field */

/* Build the rotor from the `aero` mapping (config/aero.yaml) and the wind field from the
 * `wind` mapping (config/wind.yaml, see owt_wind_create()). wind may be NULL: the rotor then
 * starts in a steady uniform 10 m/s wind without shear (replace it with
 * owt_aero_set_wind()). On failure *out is NULL and d names file, line and reason. */
int owt_aero_create(const struct owt_cfg_node *aero, const struct owt_cfg_node *wind,
                    struct owt_aero **out, struct owt_diag *d);
void owt_aero_free(struct owt_aero **a); /* NULL-safe, clears *a */

/* Replace the wind field (takes ownership of w; the previous one is freed). For tests and
 * for programs that generate or read a field themselves. */
void owt_aero_set_wind(struct owt_aero *a, struct owt_wind *w);
const struct owt_wind *owt_aero_wind(const struct owt_aero *a); /* borrowed */

/* Blade elements (the same on all three blades), ordered root to tip. Arrays are owned by
 * the rotor and valid until owt_aero_free(). */
size_t owt_aero_n_elements(const struct owt_aero *a);
const double *
owt_aero_element_r_m(const struct owt_aero *a); /* radius from rotor centre along the blade */
const double *owt_aero_element_w_m(
    const struct owt_aero *a); /* quadrature weight: integral f dr ~ sum w_i f(r_i) */
double owt_aero_tip_radius_m(const struct owt_aero *a);
double owt_aero_hub_radius_m(const struct owt_aero *a);
double owt_aero_hub_height_m(const struct owt_aero *a);

struct owt_aero_in {
    double t_s;
    double azimuth_rad[3]; /* blade j azimuth, 0 = pointing up, increasing with rotation */
    double pitch_rad[3];   /* positive to feather */
    double rotor_speed_radps;
    double hub_disp_fa_m;          /* hub x displacement (+downwind): shifts the sampled field */
    double hub_vel_fa_mps;         /* structural velocity of the hub, +downwind */
    double hub_vel_ss_mps;         /* structural velocity of the hub, +y */
    const double *flap_vel_mps[3]; /* per element, out-of-plane (+downwind); NULL = rigid (0) */
    const double *edge_vel_mps[3]; /* per element, in-plane (+ in rotation direction); NULL = 0 */
    /* The blade's own deflection in the geometry (NULL = rigid): flap displacement per
     * element (+downwind: shifts the element along the rotor axis, for the tower distance)
     * and its slope d(flap)/dr (+ reduces the upwind cone of the element's normal). */
    const double *flap_disp_m[3];
    const double *flap_slope_rad[3];
};

struct owt_aero_out {
    double *pn_Npm[3]; /* caller-provided, n elements each: normal load per length (+downwind) */
    double *pt_Npm
        [3]; /* caller-provided: tangential load per length (+ in rotation direction, driving) */
    double thrust_N;      /* sum over blades of integral pn (along the rotor axis) */
    double torque_Nm;     /* aerodynamic torque about the shaft, + driving */
    double power_W;       /* torque * rotor speed */
    double hub_wind_mps;  /* undisturbed u at the hub point */
    unsigned unconverged; /* elements whose root find failed: 0 by construction */
    unsigned iterations;  /* cost: BEM residual evaluations in this call, all blades, elements
                           * and torsion passes (per element: iterations / (3 n passes);
                           * about 2 in a turbulent run, docs/model-aero.md) */
};

/* Loads on every element for the given state. pn/pt may be NULL (then only the totals are
 * produced). Returns 0, or OWT_E_RANGE for a non-finite input. RT-safe: no alloc.
 * State carried between calls (so the result depends on the call history, deterministically):
 * the inflow angles and residual slopes warm-start the root finds (loads within ~1e-7
 * relative of the 1e-10 rad root wherever the residual has a single root nearby), and the
 * blade's static elastic twist (torsion model) is refined by aero.torsion_passes_count
 * fixed-point passes per call starting from the previous call's twist; each pass removes
 * about 75 % of the remaining error, so a steady state converges over a few calls. The first
 * call after create or owt_aero_reset() runs 16 passes (the twist starts from zero).
 * owt_aero_reset() returns to the initial state, for bit-identical re-simulation. */
int owt_aero_loads(struct owt_aero *a, const struct owt_aero_in *in, struct owt_aero_out *out);

/* Spread solve (docs/model-aero.md "Spread solve"): the rotor's elements solved over k =
 * 1 + round(aero.bem_spread_hold_s / step) calls of the rotor step_s apart, each solve held
 * at most bem_spread_hold_s (owt_aero_set_call_step(): the simulator sets the interval of
 * its calls; k is 1 until it is set). With k > 1 owt_aero_loads_spread() solves only the elements i of blade j with (i + j) mod k =
 * phase mod k (blade j shifted by j slots, j k/3 for k >= 6), keeping for each its loads, its inflow (vx, vy), its section pitch and
 * d(pn, pt, moment)/d(vx, vy, pitch) of the solution (implicit function theorem on Ning's
 * residual); every other element is its last solve moved linearly to this call's inflow
 * (wind, tower, hub and blade velocities, rotor speed) and section pitch (pitch, elastic
 * twist), so the aerodynamic damping and the turbulence stay in every call and the work is
 * ~1/k of owt_aero_loads(), the same in every call. After the first torsion pass every
 * element is linear: the last pass gives the loads at the twist of the one before, without
 * a twist update of its own. The first call after a reset, and exact
 * mode, solve every element. With k = 1 it is owt_aero_loads(). RT-safe.
 * owt_aero_set_call_step() returns the new k, or OWT_E_RANGE (k unchanged) for a step_s
 * that is not finite and positive; owt_aero_spread_steps() returns k. */
int owt_aero_set_call_step(struct owt_aero *a, double step_s);
int owt_aero_spread_steps(const struct owt_aero *a);
int owt_aero_loads_spread(struct owt_aero *a, const struct owt_aero_in *in, unsigned phase,
                          struct owt_aero_out *out);

/* Forget the warm start and the carried twist (as after create). RT-safe. */
void owt_aero_reset(struct owt_aero *a);

/* Exact mode 1 (for linearization, e.g. the modal analysis's finite differences): every
 * element is solved by Brent on the full bracket to rounding, without the warm start, and
 * the twist by 16 fixed-point passes, so the loads are a function of the call's inputs
 * alone (to ~1e-15), not of the call history (~1e-7 in normal mode, which a finite
 * difference with a 1e-6 step turns into spurious stiffness). About 10x the cost.
 * Mode 2: the same solves with the configured torsion passes (the twist keeps its history:
 * the reference the fast solver is tested against). 0: normal. */
void owt_aero_set_exact(struct owt_aero *a, int exact);

/* Static elastic twist of blade j (nose-up positive, rad, per element) from the last call,
 * when aero.torsion_file is set (zeros otherwise); borrowed. See docs/model-aero.md. */
const double *owt_aero_torsion_rad(const struct owt_aero *a, int blade);

/* IEA-22 steady-state schedule (config table, OpenFAST steady states): pitch and rotor
 * speed for a hub wind speed, linearly interpolated and clamped to the table's ends.
 * Either out pointer may be NULL. RT-safe. */
int owt_aero_schedule(const struct owt_aero *a, double wind_mps, double *pitch_rad,
                      double *rotor_speed_radps);

/* Generator torque from the configured law (for the optional rotor-speed DOF): region 2
 * k*w^2 below rated, rated torque (aero.gen_torque_rated_Nm, 31.2 MN m) above, limited to
 * [0, rated]. RT-safe. */
double owt_aero_gen_torque_Nm(const struct owt_aero *a, double rotor_speed_radps);
/* Generator efficiency, electrical over shaft power (aero.gen_efficiency_ratio, default
 * 0.954: VS_GenEff 95.4 % of the IEA-22 DISCON.IN). */
double owt_aero_gen_efficiency_ratio(const struct owt_aero *a);

#endif
