/* pitch.c: per-blade 2nd-order pitch actuators with rate and position limits (owt/pitch.h).
 * The linear part is the actuator model of ROSCO's IEA-22 tuning (wn = 1 Hz, zeta = 0.707);
 * the limits are applied after every RK4 sub-step: the rate is clipped to +-rate_max and a
 * position stop clamps the angle and zeroes a rate that points into the stop. */
#include "owt/pitch.h"

#include <math.h>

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

int owt_pitch_step(struct owt_pitch *s, double dt_s)
{
    if (!(dt_s > 0.0) || !isfinite(dt_s))
        return OWT_E_RANGE;
    const double wn = 2.0 * M_PI * s->p.natural_freq_Hz, z = s->p.damping_ratio;
    const double rmax = s->p.rate_max_radps;
    int nsub = (int)ceil(dt_s / s->p.substep_max_s - 1e-9);
    if (nsub < 1)
        nsub = 1;
    const double h = dt_s / nsub;
    for (int j = 0; j < 3; j++) {
        double th = s->pos_rad[j], om = s->rate_radps[j], c = s->cmd_rad[j];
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
            if (th1 <= s->p.pos_min_rad) {
                th1 = s->p.pos_min_rad;
                if (om1 < 0.0)
                    om1 = 0.0;
            } else if (th1 >= s->p.pos_max_rad) {
                th1 = s->p.pos_max_rad;
                if (om1 > 0.0)
                    om1 = 0.0;
            }
            th = th1;
            om = om1;
        }
        s->pos_rad[j] = th;
        s->rate_radps[j] = om;
    }
    return 0;
}
