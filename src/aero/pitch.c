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

int owt_pitch_params_from_cfg(const struct owt_cfg_node *n, struct owt_pitch_params *p,
                              struct owt_diag *d)
{
    owt_pitch_defaults(p);
    if (!n)
        return 0;
    double rate_deg, lo_deg, hi_deg;
    int rc;
    if ((rc = owt_cfg_get_double(n, "natural_freq_Hz", OWT_CFG_OPTIONAL, p->natural_freq_Hz, 1e-3,
                                 100, &p->natural_freq_Hz, d)) ||
        (rc = owt_cfg_get_double(n, "damping_ratio", OWT_CFG_OPTIONAL, p->damping_ratio, 0, 10,
                                 &p->damping_ratio, d)) ||
        (rc = owt_cfg_get_double(n, "rate_max_degps", OWT_CFG_OPTIONAL, 2.0, 1e-3, 100, &rate_deg,
                                 d)) ||
        (rc = owt_cfg_get_double(n, "pos_min_deg", OWT_CFG_OPTIONAL, p->pos_min_rad / DEG, -90, 90,
                                 &lo_deg, d)) ||
        (rc = owt_cfg_get_double(n, "pos_max_deg", OWT_CFG_OPTIONAL, p->pos_max_rad / DEG, -90, 95,
                                 &hi_deg, d)) ||
        (rc = owt_cfg_get_double(n, "substep_max_s", OWT_CFG_OPTIONAL, p->substep_max_s, 1e-6, 1,
                                 &p->substep_max_s, d)))
        return rc;
    if (!(hi_deg > lo_deg))
        return owt_cfg_error(n, d, "pos_max_deg must exceed pos_min_deg");
    p->rate_max_radps = rate_deg * DEG;
    p->pos_min_rad = lo_deg * DEG;
    p->pos_max_rad = hi_deg * DEG;
    return 0;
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
