/* simulator.h: the whole-turbine simulator: structural model (owt/model.h) + integrator
 * (owt/integ.h) + loads (soil p-y, waves, BEM rotor or a hub-force history, pitch actuators)
 * behind the struct owt_plant of owt/sim.h.
 *
 * Configuration (config/default.yaml): mappings `turbine` (owt_model_params_from_cfg),
 * `soil` (owt/soil.h), `waves` (owt/wave.h), optional `aero` and `wind` (owt/aero.h), and
 * `simulation`:
 *   dt_s, duration_s, integrator (rk4 | arkode-erk | arkode-dopri | cvode-bdf),
 *   integrator_dt_s (fixed-step sub-step, default dt_s), rtol_ratio, atol_m,
 *   fixed_base, rotor_speed_rpm, azimuth0_deg, rotor_speed_dof, pitch_deg,
 *   schedule_wind_mps (> 0: pitch and speed from the aero schedule), use_aero,
 *   aero_coupling (per_step: the BEM once per integrator step, loads held, default;
 *   per_stage: the BEM in every RK stage; docs/model.md 4), use_waves,
 *   use_soil, soil_omega1_radps (0: from a modal analysis at start-up),
 *   hub_force: {kind: none | constant | step | sine, fa_N, ss_N, amplitude_N, freq_Hz,
 *               t_step_s, ramp_s}   (the wind stand-in when use_aero is false).
 *
 * create/free are not RT-safe; owt_sim_step() (the plant's step) is, with a fixed-step
 * integrator: no allocation, fixed work per step. */
#ifndef OWT_SIMULATOR_H
#define OWT_SIMULATOR_H

#include <stdint.h>

#include "owt/err.h"
#include "owt/sim.h"

struct owt_cfg_node;
struct owt_model;

/* Command-line overrides (negative / NULL = take the configuration's value). */
struct owt_sim_opts {
    const char *integrator;
    int fixed_base;            /* -1, 0, 1 */
    double soil_damping_ratio; /* < 0: config */
    double dt_s;               /* <= 0: config */
};

void owt_sim_opts_default(struct owt_sim_opts *o);

struct owt_sim;

/* root: the document root holding the mappings above. On failure *out is NULL and d names
 * file:line:reason (OWT_E_CONFIG / OWT_E_UNIT) or the failing stage. */
int owt_sim_create(const struct owt_cfg_node *root, const struct owt_sim_opts *o,
                   struct owt_sim **out, struct owt_diag *d);
void owt_sim_free(struct owt_sim **s);

/* One fixed step of dt: apply cmd (may be NULL), integrate, fill out (may be NULL). */
int owt_sim_step(struct owt_sim *s, const struct owt_sim_cmd *cmd, struct owt_sim_out *out);
int owt_sim_reset(struct owt_sim *s);
/* Outputs of the current state without stepping (e.g. at t = 0). */
int owt_sim_output(struct owt_sim *s, struct owt_sim_out *out);
/* A plant view for the bus runtime (ctx = s, borrowed). */
void owt_sim_plant(struct owt_sim *s, struct owt_plant *p);

double owt_sim_dt_s(const struct owt_sim *s);
/* Test procedures (owt-hil test's case change): the sea state from the next step on, copied
 * from w into the simulator's own waves (its elevation and kinematics are w's record at
 * the simulator's time, not blended); the wind field from the next step on (the rotor takes
 * ownership of w and restarts its BEM warm start, owt_aero_set_wind). OWT_E_RANGE when the
 * run has no waves (use_waves false, kind none) / no rotor (use_aero false). */
struct owt_wave;
struct owt_wind;
int owt_sim_set_waves(struct owt_sim *s, const struct owt_wave *w);
int owt_sim_set_wind(struct owt_sim *s, struct owt_wind *w);
double owt_sim_duration_s(const struct owt_sim *s);
double owt_sim_time_s(const struct owt_sim *s);
double owt_sim_omega1_radps(const struct owt_sim *s); /* used for the soil dashpots */
struct owt_model *owt_sim_model(struct owt_sim *s);   /* borrowed */
struct owt_aero;
const struct owt_aero *owt_sim_aero(const struct owt_sim *s); /* borrowed; NULL: no rotor */
const char *owt_sim_integrator_name(const struct owt_sim *s);

#endif
