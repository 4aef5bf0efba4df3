/* ctl.h: the control laws of the reference controller (owt-ctl, docs/design.md 2.5): an active
 * tower damper and a collective pitch law, independent of the bus, so that they can be unit
 * tested and reused in process.
 *
 * Active damper (per axis, fore-aft and side-side). The nacelle velocity is estimated from
 * the nacelle acceleration by a second-order band-pass
 *     H(s) = s / (s^2 + 2 zeta wc s + wc^2),   wc = 2 pi corner_Hz,
 * which integrates (H ~ 1/s) well above the corner and differentiates below it, so an
 * accelerometer bias or drift cannot wind the estimate up (a "leaky", high-passed
 * integrator). With zeta = 1/sqrt(2) the high-pass part is Butterworth:
 * |s H(s)| = 1/sqrt(1 + (wc/w)^4). Discretised by the bilinear (Tustin) transform at dt_s.
 * Optionally (band_Hz > 0) the estimate is band-passed around the tower mode,
 *     B(s) = 2 zeta_b wb s / (s^2 + 2 zeta_b wb s + wb^2),   wb = 2 pi band_Hz,
 * (unit gain and zero phase at band_Hz, -20 dB/decade on both sides), so the quasi-static
 * response to turbulence and waves below the mode does not drive the stroke; and a band-
 * passed displacement x_bp is formed from v_bp by a second leaky integrator like H. The law
 * is velocity ("skyhook") plus displacement feedback:
 *     F = gain_Nspm * v_bp + disp_gain_Npm * x_bp
 *         + cancel_stiff_Npm * stroke + cancel_damp_Nspm * stroke_vel
 * (v_bp = v_nacelle_est without the band-pass). The last two terms cancel part of the
 * passive spring and dashpot of a tuned mass (k s + c s' act on the mass as -k s - c s'), so
 * the actuator re-tunes a passive tuned mass damper into an active mass on a soft spring
 * (k - cancel_stiff_Npm); with the actuator off the hardware stays a tuned mass damper.
 * Stroke-aware gain (owt_ctl_step): when the peak envelope of |stroke| (instant attack,
 * exponential decay with stroke_env_s) exceeds gain_stroke_start_m, v_bp and x_bp are scaled
 * down linearly, to 0 at gain_stroke_zero_m: where the passive absorber alone already uses
 * the stroke (the operating rotor's large sub-resonant motion) the active part backs off
 * before the stroke protection and the end-stops are reached. The displacement term is what an active
 * force on a *tuned* mass needs: the mass answers a force at its own resonance 90 degrees
 * late, so a force in phase with the nacelle displacement reaches the nacelle as damping
 * (docs/experiments.md, the hybrid mass damper).
 * Sign convention (as OpenFAST's structural control, docs/design.md 5): F is the actuator force
 * on the damper mass, its reaction -F acts on the nacelle, so a positive gain puts
 * -gain * v on the nacelle: damping. Then stroke protection and the force limit:
 *   - when |stroke| exceeds stroke_soft_m, the part of F that pushes the mass further out
 *     is scaled down linearly, to zero at stroke_max_m, and a centring force
 *     -center_stiff_Npm * (|stroke| - stroke_soft_m) * sign(stroke) is added;
 *   - finally |F| <= force_max_N.
 * Mode OFF commands 0 N; PASSIVE commands the force of a passive dashpot between nacelle
 * and mass, F = -passive_damp_Nspm * stroke_vel (zero when passive_damp_Nspm is 0: the
 * plant's own spring and dashpot then make a plain tuned mass damper); ACTIVE the law above.
 *
 * Pitch (collective): SCHEDULE interpolates the steady-state pitch against a low-passed hub
 * wind speed (first-order filter, time constant wind_filter_s); PI is a gain-scheduled PI on
 * rotor speed above rated (Jonkman's NREL 5-MW recipe): e = w - w_rated,
 *     Kp(theta) = kp_s * GK, Ki(theta) = ki * GK, GK = 1 / (1 + theta / theta_k_rad),
 * integrator clamped so that the command stays in [pitch_min_rad, pitch_max_rad] (no
 * windup), and the command rate limited to rate_max_radps. HOLD keeps the pitch measured at
 * the first step (bumpless take-over; hold_rad when no pitch is measured).
 *
 * Every function here is RT-safe (no allocation, no I/O) except owt_ctl_params_from_cfg(),
 * which reads the schedule table. */
#ifndef OWT_CTL_H
#define OWT_CTL_H

#include <stddef.h>

#include "owt/err.h"

struct owt_cfg_node;

/* ---- biquad (direct form I) ---- */
struct owt_ctl_biquad {
    double b0, b1, b2, a1, a2; /* y = b0 x + b1 x1 + b2 x2 - a1 y1 - a2 y2 */
    double x1, x2, y1, y2;
};

/* Design the velocity estimator H(s) above by Tustin at dt_s. OWT_E_RANGE unless
 * 0 < corner_Hz < 0.5/dt_s, damping_ratio > 0 and dt_s > 0. State zeroed. */
int owt_ctl_vel_filter_design(struct owt_ctl_biquad *f, double corner_Hz, double damping_ratio,
                              double dt_s);
double owt_ctl_biquad_step(struct owt_ctl_biquad *f, double x);
void owt_ctl_biquad_reset(struct owt_ctl_biquad *f);
/* Discrete frequency response H(e^{j w dt}) at freq_Hz: magnitude and phase (rad). */
void owt_ctl_biquad_response(const struct owt_ctl_biquad *f, double freq_Hz, double dt_s,
                             double *mag, double *phase_rad);

/* ---- damper ---- */
enum owt_ctl_damper_mode {
    OWT_CTL_DAMPER_OFF = 0,
    OWT_CTL_DAMPER_PASSIVE = 1,
    OWT_CTL_DAMPER_ACTIVE = 2
};

struct owt_ctl_damper_params {
    int mode;                 /* enum owt_ctl_damper_mode */
    double gain_Nspm;         /* velocity feedback gain (> 0 damps) */
    double passive_damp_Nspm; /* PASSIVE mode dashpot */
    double force_max_N;       /* |F| limit (> 0) */
    double corner_Hz;         /* velocity estimator corner (well below 0.16 Hz) */
    double filter_damping_ratio;
    double stroke_soft_m;       /* start of stroke protection */
    double stroke_max_m;        /* no outward force beyond this (> stroke_soft_m) */
    double center_stiff_Npm;    /* centring stiffness beyond stroke_soft_m */
    double band_Hz;             /* band-pass centre (0: no band-pass) */
    double band_damping_ratio;  /* band-pass zeta_b (half-power bandwidth 2 zeta_b band_Hz) */
    double disp_gain_Npm;       /* displacement feedback gain on x_bp */
    double cancel_stiff_Npm;    /* part of the damper's passive spring the actuator cancels */
    double cancel_damp_Nspm;    /* part of its passive dashpot the actuator cancels */
    double gain_stroke_start_m; /* stroke-aware gain: the feedback terms are scaled by      */
    double gain_stroke_zero_m;  /* (zero - env) / (zero - start) clamped to [0, 1], env the  */
    double stroke_env_s;        /* |stroke| peak envelope decaying with this time constant;  */
                                /* gain_stroke_zero_m <= 0: off                             */
};

/* Design the band-pass B(s) above by Tustin at dt_s. OWT_E_RANGE unless
 * 0 < centre_Hz < 0.5/dt_s, damping_ratio > 0 and dt_s > 0. State zeroed. */
int owt_ctl_band_filter_design(struct owt_ctl_biquad *f, double centre_Hz, double damping_ratio,
                               double dt_s);

/* Force on the damper mass for one axis from the (band-passed) nacelle velocity and
 * displacement estimates, the stroke and the stroke velocity (pure function: mode, law,
 * protection, limit). */
double owt_ctl_damper_force(const struct owt_ctl_damper_params *p, double vel_est_mps,
                            double disp_est_m, double stroke_m, double stroke_vel_mps);

/* ---- pitch ---- */
enum owt_ctl_pitch_law { OWT_CTL_PITCH_HOLD = 0, OWT_CTL_PITCH_SCHEDULE = 1, OWT_CTL_PITCH_PI = 2 };

#define OWT_CTL_MAX_SCHED 64

struct owt_ctl_pitch_params {
    int law; /* enum owt_ctl_pitch_law */
    double hold_rad;
    size_t n_sched; /* schedule: wind (ascending) -> pitch */
    double sched_wind_mps[OWT_CTL_MAX_SCHED];
    double sched_pitch_rad[OWT_CTL_MAX_SCHED];
    double wind_filter_s;     /* time constant of the hub-wind low-pass (0: none) */
    double rated_speed_radps; /* PI set point */
    double kp_s;              /* rad per rad/s */
    double ki;                /* rad per rad */
    double theta_k_rad;       /* gain-scheduling corner (> 0) */
    double pitch_min_rad, pitch_max_rad;
    double rate_max_radps; /* command rate limit (> 0) */
};

/* Linear interpolation in the schedule, held constant beyond its ends. */
double owt_ctl_schedule_pitch(const struct owt_ctl_pitch_params *p, double wind_mps);

/* ---- the whole controller ---- */
struct owt_ctl_params {
    double dt_s;
    /* Input supervision (ctl.input_freeze_s; 0: off): a nacelle acceleration that reads
     * exactly the same non-zero value for this long is a frozen sensor: the controller
     * commands 0 N with the damper off and says Fault in its heartbeat (out.input_fault)
     * until the value changes again. */
    double input_freeze_s;
    struct owt_ctl_damper_params damper;
    struct owt_ctl_pitch_params pitch;
};

/* What the controller reads each step (decoded from the emulator's frames). */
struct owt_ctl_in {
    double nacelle_accel_mps2[2]; /* fa, ss */
    double damper_stroke_m[2];
    double damper_vel_mps[2];
    double hub_wind_mps;
    double rotor_speed_radps;
    double pitch_rad; /* actual (mean of the blades) */
};

struct owt_ctl_out {
    double damper_force_N[2]; /* on the damper mass (reaction -F on the nacelle) */
    double pitch_cmd_rad;     /* collective */
    double vel_est_mps[2];    /* the estimator's output (band-passed), for logs */
    double disp_est_m[2];     /* band-passed displacement estimate, for logs */
    double gain_scale[2];     /* stroke-aware gain factor applied this step (0..1) */
    int damper_mode;          /* enum owt_ctl_damper_mode, as the bus's damper mode field */
    double damper_damp_Nspm;  /* PASSIVE: the dashpot the emulator applies itself */
    int input_fault;          /* input supervision tripped: the heartbeat says Fault */
};

struct owt_ctl {
    struct owt_ctl_params p;
    struct owt_ctl_biquad vel[2];
    struct owt_ctl_biquad band[2]; /* identity when band_Hz is 0 */
    struct owt_ctl_biquad disp[2]; /* leaky integrator v_bp -> x_bp */
    double stroke_env_m[2];        /* stroke-aware gain: |stroke| peak envelope */
    double wind_f_mps;
    double integ_rad;       /* PI integrator state (rad) */
    double hold_target_rad; /* HOLD law target */
    double pitch_cmd_rad;
    int started;
    unsigned long long steps;
    double frozen_mps2[2];          /* input supervision: the last value per axis ... */
    unsigned long long frozen_n[2]; /* ... and for how many steps it has not changed */
};

/* Defaults (IEA-22 scale; docs/experiments.md): dt 0.05 s, active damper gain 2e5 N s/m,
 * limit 5e5 N, corner 0.02 Hz, zeta 0.707, no band-pass, no displacement feedback, stroke
 * soft 1.5 m / max 2.5 m, schedule law with
 * an empty table (hold 0 rad until a table is loaded), PI tuning of docs/experiments.md. */
void owt_ctl_params_default(struct owt_ctl_params *p);
/* The `ctl` mapping of config/ctl.yaml (see that file for the keys; all optional). The
 * schedule table (`pitch.schedule_file`, columns wind_speed_mps and pitch_deg) is read here.
 * Errors name file and line. */
int owt_ctl_params_from_cfg(const struct owt_cfg_node *ctl, struct owt_ctl_params *p,
                            struct owt_diag *d);
/* Validate p and start at rest (filters zeroed, pitch command = pitch0_rad; the first
 * owt_ctl_step() takes over from the measured pitch instead when that is finite).
 * OWT_E_RANGE on bad parameters. */
int owt_ctl_init(struct owt_ctl *c, const struct owt_ctl_params *p, double pitch0_rad);
/* One control step. Non-finite inputs are treated as 0 (the filter state stays finite).
 * RT-safe. */
void owt_ctl_step(struct owt_ctl *c, const struct owt_ctl_in *in, struct owt_ctl_out *out);

/* Name <-> value of the enums, for configuration and command lines; OWT_E_NOTFOUND when
 * unknown. */
int owt_ctl_damper_mode_parse(const char *s);
const char *owt_ctl_damper_mode_name(int mode);

/* ---- the bus side: the controller's view of the CAN matrix ----
 *
 * owt_ctl_link reads the same two documents as the emulator (owt/emu.h): the DBC and the
 * mapping file (config/busmap.yaml: `tx` messages the emulator sends with SIGNAL: quantity,
 * `rx` command messages, `sync`, `heartbeat`), so it decodes at run time whatever CAN matrix
 * the mapping describes. It reads the quantities it needs (nacelle_accel_fa/ss_mps2,
 * damper_stroke_m[i], damper_vel_mps[i], hub_wind_mps, rotor_speed_radps, pitch_rad[i]),
 * and writes the commands it has (pitch_cmd_collective_rad or pitch_cmd_rad[i] all set to
 * the collective command, damper_force_N[i], damper_mode_index = 0 off / 1 force / 2 passive
 * (the mode of owt_ctl_out), damper_damp_Nspm, pitch_mode_index = 0 collective). Signals of the command messages that the
 * mapping does not name keep raw 0 unless `constants` (a mapping SIGNAL: physical value,
 * e.g. DamperCmd_Mode: 1) sets them. Every frame is E2E protected when its message has
 * <Msg>_Counter/<Msg>_CRC (owt/e2e.h); received frames failing the CRC or length are
 * counted and ignored.
 *
 * A step's answer is complete when every mapped message that carries a needed quantity and
 * is due every step (period <= dt) has arrived since owt_ctl_link_begin_step().
 * Create/free allocate; the rest is RT-safe. */
struct owt_dbc;
struct frame;

struct owt_ctl_link_stats {
    unsigned long long rx_frames, rx_used, rx_bad_crc, rx_bad_len, rx_counter_errors, rx_unknown;
    unsigned long long rx_duplicates; /* same counter and bytes as the last one: a re-sent
                                       * answer frame, ignored (lock-step retries) */
};

struct owt_ctl_link;

/* busmap: the mapping document's root (borrowed during the call). constants may be NULL.
 * dt_s: the step. Errors name the mapping file and line (OWT_E_CONFIG). */
int owt_ctl_link_create(const struct owt_dbc *dbc, const struct owt_cfg_node *busmap,
                        const struct owt_cfg_node *constants, double dt_s,
                        struct owt_ctl_link **out, struct owt_diag *d);
void owt_ctl_link_free(struct owt_ctl_link **l);

/* Start waiting for a new step's answer (clears the "seen" marks). */
void owt_ctl_link_begin_step(struct owt_ctl_link *l);
/* Take one received frame. Returns 1 when the step's answer is now complete, else 0. A frame
 * with the same alive counter and bytes as the last one of its message is a duplicate (the
 * emulator re-sent a step's answer): counted, neither decoded nor counted for completeness. */
int owt_ctl_link_rx(struct owt_ctl_link *l, const struct frame *f);
/* Latest decoded inputs (values hold until a new frame updates them). */
const struct owt_ctl_in *owt_ctl_link_input(const struct owt_ctl_link *l);
/* Number of messages a step's answer needs (0: the mapping carries none of our inputs). */
size_t owt_ctl_link_n_required(const struct owt_ctl_link *l);

/* SYNC frame asking for step `step` (SYNC_Seq-like signals named in `constants` aside, the
 * first 16-bit non-E2E signal of the message gets step & 0xFFFF). resend = 1 repeats the
 * previous SYNC byte for byte (same alive counter: a receiver that already took it rejects
 * the copy as repeated, so a start-up retry can never step the emulator twice).
 * OWT_E_NOTFOUND when the mapping has no sync message. */
int owt_ctl_link_sync_frame(struct owt_ctl_link *l, unsigned long long step, int resend,
                            struct frame *f);
/* Command frames for out (one per mapped command message that carries one of our commands),
 * counters advanced. Returns the count (<= max). */
size_t owt_ctl_link_command_frames(struct owt_ctl_link *l, const struct owt_ctl_out *out,
                                   struct frame *fr, size_t max);
/* Heartbeat frame (first non-E2E signal = state). OWT_E_NOTFOUND when none is mapped. */
int owt_ctl_link_heartbeat_frame(struct owt_ctl_link *l, unsigned state, struct frame *f);
/* The emulator's boot-up/heartbeat (EmuHeartbeat: the mapping's status.emu_state_code and
 * status.matrix_version_code): 1 once one was received, with its state (owt/wire.h
 * OWT_WIRE_EMU_*), the matrix version it sent and the version of this controller's DBC
 * (the VAL_ entry of that signal); 0 before. */
int owt_ctl_link_emu(const struct owt_ctl_link *l, int *state, int *version, int *want);
const struct owt_ctl_link_stats *owt_ctl_link_stats(const struct owt_ctl_link *l);

#endif
