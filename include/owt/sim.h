/* sim.h: the whole-turbine simulator as the bus runtime sees it: one fixed step at a time,
 * commands in, outputs out. The runtime does not know the physics; it drives any
 * struct owt_plant (the real simulator, or a toy plant in bus unit tests).
 *
 * Units are SI and carried in every name (STYLE 5.7). Fore-aft (fa) is the downwind x axis,
 * side-side (ss) the horizontal y axis of docs/design.md 1.1. */
#ifndef OWT_SIM_H
#define OWT_SIM_H

#include <stdint.h>

/* Which fields of struct owt_sim_cmd are valid this step (others keep their last value). */
#define OWT_CMD_PITCH      (1u << 0) /* pitch_cmd_rad[0..2] */
#define OWT_CMD_DAMPER     (1u << 1) /* damper_force_N[0..1] */
#define OWT_CMD_GEN_TORQUE (1u << 2) /* gen_torque_Nm */

/* Commands take effect at the start of the step they are passed to. */
struct owt_sim_cmd {
    uint32_t flags;
    double pitch_cmd_rad[3];   /* per blade, positive to feather */
    double damper_force_N[2];  /* fa, ss: actuator force on the damper mass (reaction -F on the nacelle) */
    double gen_torque_Nm;
};

/* What one step produces (docs/design.md 1.4), sampled at the end of the step. */
struct owt_sim_out {
    double t_s;
    uint64_t step;
    double nacelle_accel_fa_mps2, nacelle_accel_ss_mps2;
    double nacelle_disp_fa_m, nacelle_disp_ss_m;
    double nacelle_vel_fa_mps, nacelle_vel_ss_mps;
    double tower_base_moment_fa_Nm, tower_base_moment_ss_Nm; /* by force summation above the section */
    double mudline_moment_fa_Nm, mudline_moment_ss_Nm;
    double rotor_speed_radps, rotor_azimuth_rad;
    double pitch_rad[3];       /* actual (actuator output) */
    double hub_wind_mps;
    double wave_elev_m;
    double damper_stroke_m[2], damper_vel_mps[2], damper_force_N[2];
    double soil_reaction_mudline_N[2]; /* fa, ss: soil force per unit length x... see docs/model.md */
    double rotor_thrust_N, rotor_torque_Nm, rotor_power_W, gen_torque_Nm;
    double q[12], qd[12];      /* generalized coordinates, docs/design.md 1.1 order (fixed base: 9..12 zero) */
};

/* A steppable plant. step() must be RT-safe: no allocation, no blocking, bounded work.
 * Returns 0, or a negative OWT_E_* / -errno (the runtime stops and reports it). */
struct owt_plant {
    void *ctx;                 /* borrowed */
    double dt_s;               /* fixed step */
    int (*step)(void *ctx, const struct owt_sim_cmd *cmd, struct owt_sim_out *out);
    /* Optional: reset to the initial state (for re-simulation); NULL when unsupported. */
    int (*reset)(void *ctx);
};

#endif
