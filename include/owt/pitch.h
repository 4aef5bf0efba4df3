/* pitch.h: blade pitch actuators, one per blade.
 *
 * Each blade follows its command through a second-order lag (ROSCO's IEA-22 tuning:
 * natural frequency 1 Hz, damping ratio 0.707),
 *     theta'' = wn^2 (theta_cmd - theta) - 2 zeta wn theta',
 * with the rate |theta'| limited to rate_max (2 deg/s) and the position kept in
 * [pos_min, pos_max] (the rate is zeroed at a stop). The command is held between updates
 * (zero-order hold). One owt_pitch_step() of dt integrates with classical RK4 on fixed
 * sub-steps of at most substep_max_s (1 ms by default), the limits applied after each
 * sub-step, so the cost per step is fixed. Small-signal lag of the linear part: the
 * 2nd-order phase lag, 2 zeta/wn = 0.225 s at low frequency. See docs/model-aero.md.
 *
 * The state is a plain struct owned by the caller; every function is RT-safe. */
#ifndef OWT_PITCH_H
#define OWT_PITCH_H

#include "owt/err.h"

struct owt_cfg_node;

struct owt_pitch_params {
    double natural_freq_Hz; /* 1.0 */
    double damping_ratio;   /* 0.707 */
    double rate_max_radps;  /* 2 deg/s */
    double pos_min_rad;     /* ROSCO PC_MinPit -4.01 deg */
    double pos_max_rad;     /* ROSCO PC_MaxPit 89.95 deg */
    double substep_max_s;   /* RK4 sub-step bound, 1e-3 */
};

struct owt_pitch {
    struct owt_pitch_params p;
    double pos_rad[3];
    double rate_radps[3];
    double cmd_rad[3]; /* held command */
};

void owt_pitch_defaults(struct owt_pitch_params *p);
/* From the `pitch` mapping of config/aero.yaml (keys natural_freq_Hz, damping_ratio,
 * rate_max_degps, pos_min_deg, pos_max_deg, substep_max_s; all optional, defaults above). */
int owt_pitch_params_from_cfg(const struct owt_cfg_node *n, struct owt_pitch_params *p,
                              struct owt_diag *d);
/* At rest at pitch0 (clamped to the limits), command = position. OWT_E_RANGE on bad params. */
int owt_pitch_init(struct owt_pitch *s, const struct owt_pitch_params *p, double pitch0_rad);
/* Hold a new command (clamped to the limits; non-finite values are rejected with
 * OWT_E_RANGE and the previous command kept). */
int owt_pitch_command(struct owt_pitch *s, const double cmd_rad[3]);
int owt_pitch_command_collective(struct owt_pitch *s, double cmd_rad);
/* Advance dt_s (> 0). */
int owt_pitch_step(struct owt_pitch *s, double dt_s);

#endif
