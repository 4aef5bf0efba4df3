/* pitch.c: per-blade 2nd-order pitch actuators with rate and position limits (owt/pitch.h).
 * The linear part is the actuator model of ROSCO's IEA-22 tuning (wn = 1 Hz, zeta = 0.707);
 * the limits are applied after every RK4 sub-step: the rate is clipped to +-rate_max and a
 * position stop clamps the angle and zeroes a rate that points into the stop. */
#include "owt/pitch.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "owt/cfg.h"

#define DEG (M_PI / 180.0)

void owt_pitch_defaults(struct owt_pitch_params *p)
{
    p->natural_freq_Hz = 1.0;
    p->damping_ratio = 0.707;
    p->rate_max_radps = 2.0 * DEG;
    p->pos_min_rad = -4.010704566 * DEG; /* ROSCO PC_MinPit */
    p->pos_max_rad = 89.95437384 * DEG;  /* ROSCO PC_MaxPit */
    p->substep_max_s = 1e-3;
}

#define T_ struct owt_pitch_params
static const struct owt_cfg_field pitch_fields[] = {
    OWT_CFG_NUM_KEEP(T_, "natural_freq_Hz", natural_freq_Hz, 1e-3, 100),
    OWT_CFG_NUM_KEEP(T_, "damping_ratio", damping_ratio, 0, 10),
    OWT_CFG_SCALED(T_, "rate_max_degps", rate_max_radps, 1e-3, 100, 2.0, DEG),
    OWT_CFG_SCALED_KEEP(T_, "pos_min_deg", pos_min_rad, -90, 90, DEG),
    OWT_CFG_SCALED_KEEP(T_, "pos_max_deg", pos_max_rad, -90, 95, DEG),
    OWT_CFG_NUM_KEEP(T_, "substep_max_s", substep_max_s, 1e-6, 1),
};
#undef T_

int owt_pitch_params_from_cfg(const struct owt_cfg_node *n, struct owt_pitch_params *p,
                              struct owt_diag *d)
{
    owt_pitch_defaults(p);
    if (!n)
        return 0;
    int rc = owt_cfg_read_fields(n, OWT_CFG_TABLE(pitch_fields), p, d);
    if (!rc && !(p->pos_max_rad > p->pos_min_rad))
        return owt_cfg_error(n, d, "pos_max_deg must exceed pos_min_deg");
    return rc;
}

static double clamp(double x, double lo, double hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

int owt_pitch_init(struct owt_pitch *s, const struct owt_pitch_params *p, double pitch0_rad)
{
    if (!(p->natural_freq_Hz > 0.0) || !(p->damping_ratio >= 0.0) || !(p->rate_max_radps > 0.0) ||
        !(p->pos_max_rad > p->pos_min_rad) || !(p->substep_max_s > 0.0) || !isfinite(pitch0_rad))
        return OWT_E_RANGE;
    s->p = *p;
    double th = clamp(pitch0_rad, p->pos_min_rad, p->pos_max_rad);
    for (int j = 0; j < 3; j++) {
        s->pos_rad[j] = th;
        s->rate_radps[j] = 0.0;
        s->cmd_rad[j] = th;
    }
    return 0;
}

int owt_pitch_command(struct owt_pitch *s, const double cmd_rad[3])
{
    for (int j = 0; j < 3; j++)
        if (!isfinite(cmd_rad[j]))
            return OWT_E_RANGE;
    for (int j = 0; j < 3; j++)
        s->cmd_rad[j] = clamp(cmd_rad[j], s->p.pos_min_rad, s->p.pos_max_rad);
    return 0;
}

int owt_pitch_command_collective(struct owt_pitch *s, double cmd_rad)
{
    double c[3] = {cmd_rad, cmd_rad, cmd_rad};
    return owt_pitch_command(s, c);
}

static void deriv(double wn, double zeta, double cmd, double th, double om, double *dth,
                  double *dom)
{
    *dth = om;
    *dom = wn * wn * (cmd - th) - 2.0 * zeta * wn * om;
}

/* One actuator over dt = nsub sub-steps of h: RK4 on the linear part, then the limits. */
static void actuator_step(const struct owt_pitch_params *p, double wn, double z, int nsub, double h,
                          double c, double *pos_rad, double *rate_radps)
{
    const double rmax = p->rate_max_radps;
    double th = *pos_rad, om = *rate_radps;
    for (int i = 0; i < nsub; i++) {
        double k1t, k1o, k2t, k2o, k3t, k3o, k4t, k4o;
        deriv(wn, z, c, th, om, &k1t, &k1o);
        deriv(wn, z, c, th + 0.5 * h * k1t, om + 0.5 * h * k1o, &k2t, &k2o);
        deriv(wn, z, c, th + 0.5 * h * k2t, om + 0.5 * h * k2o, &k3t, &k3o);
        deriv(wn, z, c, th + h * k3t, om + h * k3o, &k4t, &k4o);
        double th1 = th + h / 6.0 * (k1t + 2 * k2t + 2 * k3t + k4t);
        double om1 = om + h / 6.0 * (k1o + 2 * k2o + 2 * k3o + k4o);
        /* rate limit: never move further than rmax*h in one sub-step */
        if (om1 > rmax)
            om1 = rmax;
        else if (om1 < -rmax)
            om1 = -rmax;
        if (th1 - th > rmax * h)
            th1 = th + rmax * h;
        else if (th - th1 > rmax * h)
            th1 = th - rmax * h;
        if (th1 <= p->pos_min_rad) {
            th1 = p->pos_min_rad;
            if (om1 < 0.0)
                om1 = 0.0;
        } else if (th1 >= p->pos_max_rad) {
            th1 = p->pos_max_rad;
            if (om1 > 0.0)
                om1 = 0.0;
        }
        th = th1;
        om = om1;
    }
    *pos_rad = th;
    *rate_radps = om;
}

/* The same state and command as blade j's, before the step: the same step, so its result is
 * copied (a collective command keeps the three actuators identical; bit for bit, the
 * arithmetic being that of one blade). Bitwise equality of the doubles, not ==, so that -0.0
 * and 0.0 never alias. */
static int same_bits(const double *a, const double *b)
{
    uint64_t ua, ub;
    memcpy(&ua, a, sizeof ua);
    memcpy(&ub, b, sizeof ub);
    return ua == ub;
}

int owt_pitch_step(struct owt_pitch *s, double dt_s)
{
    if (!(dt_s > 0.0) || !isfinite(dt_s))
        return OWT_E_RANGE;
    const double wn = 2.0 * M_PI * s->p.natural_freq_Hz, z = s->p.damping_ratio;
    int nsub = (int)ceil(dt_s / s->p.substep_max_s - 1e-9);
    if (nsub < 1)
        nsub = 1;
    const double h = dt_s / nsub;
    const double pos0[3] = {s->pos_rad[0], s->pos_rad[1], s->pos_rad[2]};
    const double rate0[3] = {s->rate_radps[0], s->rate_radps[1], s->rate_radps[2]};
    for (int j = 0; j < 3; j++) {
        int same = -1;
        for (int i = 0; i < j && same < 0; i++)
            if (same_bits(&pos0[i], &pos0[j]) && same_bits(&rate0[i], &rate0[j]) &&
                same_bits(&s->cmd_rad[i], &s->cmd_rad[j]))
                same = i;
        if (same >= 0) { /* blade `same` started from this state: its result is blade j's */
            s->pos_rad[j] = s->pos_rad[same];
            s->rate_radps[j] = s->rate_radps[same];
            continue;
        }
        actuator_step(&s->p, wn, z, nsub, h, s->cmd_rad[j], &s->pos_rad[j], &s->rate_radps[j]);
    }
    return 0;
}
