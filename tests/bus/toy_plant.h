/* toy_plant.h: a test-only struct owt_plant: two uncoupled damped oscillators (nacelle
 * fore-aft and side-side) of modal mass M driven by a pitch-dependent thrust and the damper
 * reaction, integrated with the exact zero-order-hold discretisation (matrix exponential of
 * the 2x2 system, computed once), so a test can predict every step in closed form:
 *     M x'' + 2 zeta w M x' + w^2 M x = F_thrust(pitch) - F_damper
 *     F_thrust = thrust0_N * (1 - pitch_rad / pitch_zero_rad) (fore-aft only)
 * The pitch actuator is ideal (actual = command); rotor speed is a constant. Not part of any
 * program: the emulator's unit and vcan tests drive it. */
#ifndef OWT_TEST_TOY_PLANT_H
#define OWT_TEST_TOY_PLANT_H

#include <math.h>
#include <string.h>

#include "owt/sim.h"

struct toy_plant {
    double mass_kg, omega_radps, damping_ratio, thrust0_N, pitch_zero_rad, rotor_speed_radps;
    double ad[2][2], bd[2]; /* x_{k+1} = ad x_k + bd * (F / M) */
    double x[2][2];         /* [axis][pos, vel] */
    double pitch_rad[3], damper_N[2];
    uint64_t step;
    double dt_s;
};

/* Exact ZOH discretisation of x' = A x + B u, A = [0 1; -w^2 -2 z w], B = [0; 1]
 * (underdamped closed form). */
static inline void toy_plant_init(struct toy_plant *p, double dt_s)
{
    memset(p, 0, sizeof *p);
    p->mass_kg = 1.0e6;
    p->omega_radps = 2 * M_PI * 0.5;
    p->damping_ratio = 0.01;
    p->thrust0_N = 2.0e6;
    p->pitch_zero_rad = 0.5;
    p->rotor_speed_radps = 0.739;
    p->dt_s = dt_s;
    double w = p->omega_radps, z = p->damping_ratio, wd = w * sqrt(1 - z * z);
    double e = exp(-z * w * dt_s), c = cos(wd * dt_s), s = sin(wd * dt_s);
    p->ad[0][0] = e * (c + z * w / wd * s);
    p->ad[0][1] = e * s / wd;
    p->ad[1][0] = -e * w * w / wd * s;
    p->ad[1][1] = e * (c - z * w / wd * s);
    p->bd[0] = (1 - p->ad[0][0]) / (w * w);
    p->bd[1] = -p->ad[1][0] / (w * w);
}

static inline int toy_plant_step(void *ctx, const struct owt_sim_cmd *cmd, struct owt_sim_out *o)
{
    struct toy_plant *p = ctx;
    if (cmd->flags & OWT_CMD_PITCH)
        memcpy(p->pitch_rad, cmd->pitch_cmd_rad, sizeof p->pitch_rad);
    if (cmd->flags & OWT_CMD_DAMPER)
        memcpy(p->damper_N, cmd->damper_force_N, sizeof p->damper_N);
    double pitch = (p->pitch_rad[0] + p->pitch_rad[1] + p->pitch_rad[2]) / 3;
    double f[2] = {p->thrust0_N * (1 - pitch / p->pitch_zero_rad) - p->damper_N[0],
                   -p->damper_N[1]};
    memset(o, 0, sizeof *o);
    for (int a = 0; a < 2; a++) {
        double u = f[a] / p->mass_kg, x0 = p->x[a][0], v0 = p->x[a][1];
        p->x[a][0] = p->ad[0][0] * x0 + p->ad[0][1] * v0 + p->bd[0] * u;
        p->x[a][1] = p->ad[1][0] * x0 + p->ad[1][1] * v0 + p->bd[1] * u;
    }
    double w = p->omega_radps, z = p->damping_ratio;
    p->step++;
    o->step = p->step;
    o->t_s = (double)p->step * p->dt_s;
    o->nacelle_disp_fa_m = p->x[0][0];
    o->nacelle_disp_ss_m = p->x[1][0];
    o->nacelle_vel_fa_mps = p->x[0][1];
    o->nacelle_vel_ss_mps = p->x[1][1];
    o->nacelle_accel_fa_mps2 = f[0] / p->mass_kg - w * w * p->x[0][0] - 2 * z * w * p->x[0][1];
    o->nacelle_accel_ss_mps2 = f[1] / p->mass_kg - w * w * p->x[1][0] - 2 * z * w * p->x[1][1];
    /* base moment of the modal spring force over a 150 m arm: a stand-in value */
    o->tower_base_moment_fa_Nm = w * w * p->mass_kg * p->x[0][0] * 150.0;
    o->tower_base_moment_ss_Nm = w * w * p->mass_kg * p->x[1][0] * 150.0;
    o->rotor_speed_radps = p->rotor_speed_radps;
    memcpy(o->pitch_rad, p->pitch_rad, sizeof o->pitch_rad);
    memcpy(o->damper_force_N, p->damper_N, sizeof o->damper_force_N);
    /* stand-in damper kinematics: the stroke follows the nacelle (a damper mass held still) */
    o->damper_stroke_m[0] = -p->x[0][0];
    o->damper_vel_mps[0] = -p->x[0][1];
    return 0;
}

static inline struct owt_plant toy_plant_iface(struct toy_plant *p)
{
    struct owt_plant pl = {.ctx = p, .dt_s = p->dt_s, .step = toy_plant_step, .reset = NULL};
    return pl;
}

#endif
