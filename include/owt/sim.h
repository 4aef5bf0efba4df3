/* sim.h: the whole-turbine simulator as the bus runtime sees it: one fixed step at a time,
 * commands in, outputs out. The runtime does not know the physics; it drives any
 * struct owt_plant (the real simulator, or a toy plant in bus unit tests).
 *
 * Units are SI and carried in every name (STYLE 5.7). Fore-aft (fa) is the downwind x axis,
 * side-side (ss) the horizontal y axis of docs/design.md 1.1. */
#ifndef OWT_SIM_H
#define OWT_SIM_H

#include <stdint.h>

#include "owt/quantities.h"

/* Which fields of struct owt_sim_cmd are valid this step (others keep their last value). */
#define OWT_CMD_PITCH (1u << 0)      /* pitch_cmd_rad[0..2] */
#define OWT_CMD_DAMPER (1u << 1)     /* damper_force_N[0..1] */
#define OWT_CMD_GEN_TORQUE (1u << 2) /* gen_torque_Nm */
#define OWT_CMD_YAW_RATE (1u << 3)   /* yaw_rate_cmd_radps (no yaw DOF: recorded, not applied) */
/* The plant's own generator torque law again (GenTorqueCmd_Enable = 0): a torque command
 * given before no longer holds; with both bits set this one wins. */
#define OWT_CMD_GEN_TORQUE_INTERNAL (1u << 4)

/* The fields of both structs are generated from the lists in owt/quantities.h. */
#define OWT_SIM_FIELD_S_(field, unit, desc) double field;
#define OWT_SIM_FIELD_V_(field, n, n0, n1, n2, unit, desc) double field[n];

/* Commands take effect at the start of the step they are passed to. */
struct owt_sim_cmd {
    uint32_t flags;
    OWT_SIM_CMD_LIST(OWT_SIM_FIELD_S_, OWT_SIM_FIELD_V_)
};

/* What one step produces (docs/design.md 1.4), sampled at the end of the step. */
struct owt_sim_out {
    uint64_t step;
    OWT_SIM_OUT_LIST(OWT_SIM_FIELD_S_, OWT_SIM_FIELD_V_)
    double q[12],
        qd[12]; /* generalized coordinates, docs/design.md 1.1 order (fixed base: 9..12 zero) */
};

#undef OWT_SIM_FIELD_S_
#undef OWT_SIM_FIELD_V_

/* A steppable plant. step() must be RT-safe: no allocation, no blocking, bounded work.
 * Returns 0, or a negative OWT_E_* / -errno (the runtime stops and reports it). */
struct owt_plant {
    void *ctx;   /* borrowed */
    double dt_s; /* fixed step */
    int (*step)(void *ctx, const struct owt_sim_cmd *cmd, struct owt_sim_out *out);
    /* Optional: reset to the initial state (for re-simulation); NULL when unsupported. */
    int (*reset)(void *ctx);
};

#endif
