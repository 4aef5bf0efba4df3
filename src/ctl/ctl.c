/* ctl.c: control laws of the reference controller (owt/ctl.h): the velocity estimator
 * (band-pass by Tustin), the active damper law with stroke protection and force limit, and
 * the collective pitch law (schedule or gain-scheduled PI). Bus-independent and RT-safe;
 * only owt_ctl_params_from_cfg() allocates (through the CSV reader). */
#include "owt/ctl.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "owt/cfg.h"
#include "owt/interp.h"

#define PI_ 3.14159265358979323846
#define DEG_ (PI_ / 180.0)

int owt_ctl_vel_filter_design(struct owt_ctl_biquad *f, double corner_Hz, double damping_ratio,
                              double dt_s)
{
    if (!(dt_s > 0) || !(corner_Hz > 0) || !(corner_Hz < 0.5 / dt_s) || !(damping_ratio > 0) ||
        !isfinite(dt_s) || !isfinite(damping_ratio))
        return OWT_E_RANGE;
    /* H(s) = s / (s^2 + 2 z wc s + wc^2) with s = K (1 - z^-1) / (1 + z^-1), K = 2/dt;
     * multiplying through by (1 + z^-1)^2:
     *   num = K (1 - z^-2)
     *   den = (K^2 + 2 z wc K + wc^2) + 2 (wc^2 - K^2) z^-1 + (K^2 - 2 z wc K + wc^2) z^-2 */
    double wc = 2.0 * PI_ * corner_Hz, k = 2.0 / dt_s;
    double a0 = k * k + 2.0 * damping_ratio * wc * k + wc * wc;
    memset(f, 0, sizeof *f);
    f->b0 = k / a0;
    f->b1 = 0.0;
    f->b2 = -k / a0;
    f->a1 = 2.0 * (wc * wc - k * k) / a0;
    f->a2 = (k * k - 2.0 * damping_ratio * wc * k + wc * wc) / a0;
    return 0;
}

int owt_ctl_band_filter_design(struct owt_ctl_biquad *f, double centre_Hz, double damping_ratio,
                               double dt_s)
{
    if (!(dt_s > 0) || !(centre_Hz > 0) || !(centre_Hz < 0.5 / dt_s) || !(damping_ratio > 0) ||
        !isfinite(dt_s) || !isfinite(damping_ratio))
        return OWT_E_RANGE;
    /* B(s) = 2 z wb s / (s^2 + 2 z wb s + wb^2): the velocity filter's denominator, numerator
     * 2 z wb K (1 - z^-2). Centre prewarped (wb = K tan(w dt / 2)) so that the discrete
     * filter has unit gain and zero phase exactly at centre_Hz. */
    double k = 2.0 / dt_s, wb = k * tan(PI_ * centre_Hz * dt_s);
    double a0 = k * k + 2.0 * damping_ratio * wb * k + wb * wb;
    memset(f, 0, sizeof *f);
    f->b0 = 2.0 * damping_ratio * wb * k / a0;
    f->b1 = 0.0;
    f->b2 = -f->b0;
    f->a1 = 2.0 * (wb * wb - k * k) / a0;
    f->a2 = (k * k - 2.0 * damping_ratio * wb * k + wb * wb) / a0;
    return 0;
}

double owt_ctl_biquad_step(struct owt_ctl_biquad *f, double x)
{
    double y = f->b0 * x + f->b1 * f->x1 + f->b2 * f->x2 - f->a1 * f->y1 - f->a2 * f->y2;
    f->x2 = f->x1;
    f->x1 = x;
    f->y2 = f->y1;
    f->y1 = y;
    return y;
}

void owt_ctl_biquad_reset(struct owt_ctl_biquad *f)
{
    f->x1 = f->x2 = f->y1 = f->y2 = 0.0;
}

void owt_ctl_biquad_response(const struct owt_ctl_biquad *f, double freq_Hz, double dt_s,
                             double *mag, double *phase_rad)
{
    /* H(z) at z = e^{j w dt}: (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) */
    double w = 2.0 * PI_ * freq_Hz * dt_s;
    double c1 = cos(w), s1 = -sin(w), c2 = cos(2.0 * w), s2 = -sin(2.0 * w);
    double nr = f->b0 + f->b1 * c1 + f->b2 * c2, ni = f->b1 * s1 + f->b2 * s2;
    double dr = 1.0 + f->a1 * c1 + f->a2 * c2, di = f->a1 * s1 + f->a2 * s2;
    double den = dr * dr + di * di;
    double hr = (nr * dr + ni * di) / den, hi = (ni * dr - nr * di) / den;
    if (mag)
        *mag = hypot(hr, hi);
    if (phase_rad)
        *phase_rad = atan2(hi, hr);
}

double owt_ctl_damper_force(const struct owt_ctl_damper_params *p, double vel_est_mps,
                            double disp_est_m, double stroke_m, double stroke_vel_mps)
{
    double f_N;
    switch (p->mode) {
    case OWT_CTL_DAMPER_ACTIVE:
        f_N = p->gain_Nspm * vel_est_mps + p->disp_gain_Npm * disp_est_m +
              p->cancel_stiff_Npm * stroke_m + p->cancel_damp_Nspm * stroke_vel_mps;
        break;
    case OWT_CTL_DAMPER_PASSIVE:
        f_N = -p->passive_damp_Nspm * stroke_vel_mps;
        break;
    default:
        return 0.0;
    }
    double as = fabs(stroke_m), dir = stroke_m >= 0 ? 1.0 : -1.0;
    if (as > p->stroke_soft_m) {
        if (f_N * dir > 0) {
            double k = (p->stroke_max_m - as) / (p->stroke_max_m - p->stroke_soft_m);
            f_N *= k > 0 ? k : 0.0;
        }
        f_N -= p->center_stiff_Npm * (as - p->stroke_soft_m) * dir;
    }
    if (f_N > p->force_max_N)
        f_N = p->force_max_N;
    if (f_N < -p->force_max_N)
        f_N = -p->force_max_N;
    return f_N;
}

double owt_ctl_schedule_pitch(const struct owt_ctl_pitch_params *p, double wind_mps)
{
    size_t n = p->n_sched;
    if (n == 0)
        return p->hold_rad;
    return owt_interp_linear(p->sched_wind_mps, p->sched_pitch_rad, n, wind_mps);
}

void owt_ctl_params_default(struct owt_ctl_params *p)
{
    memset(p, 0, sizeof *p);
    p->dt_s = 0.05;
    struct owt_ctl_damper_params *d = &p->damper;
    d->mode = OWT_CTL_DAMPER_ACTIVE;
    d->gain_Nspm = 2.0e5;
    d->passive_damp_Nspm = 0.0;
    d->force_max_N = 5.0e5;
    d->corner_Hz = 0.02;
    d->filter_damping_ratio = 0.70710678118654752;
    d->stroke_soft_m = 1.5;
    d->stroke_max_m = 2.5;
    d->center_stiff_Npm = 2.0e5;
    d->band_Hz = 0.0;
    d->band_damping_ratio = 0.5;
    d->disp_gain_Npm = 0.0;
    d->cancel_stiff_Npm = 0.0;
    d->cancel_damp_Nspm = 0.0;
    d->gain_stroke_start_m = 0.0;
    d->gain_stroke_zero_m = 0.0;
    d->stroke_env_s = 30.0;
    struct owt_ctl_pitch_params *q = &p->pitch;
    q->law = OWT_CTL_PITCH_SCHEDULE;
    q->hold_rad = 0.0;
    q->wind_filter_s = 10.0;
    q->rated_speed_radps = 0.739;
    /* Jonkman's recipe (NREL/TP-500-38060 sec. 7): kp = 2 I w_r zeta wn / (-dP/dtheta),
     * ki = I w_r wn^2 / (-dP/dtheta), with wn = 0.6 rad/s, zeta = 0.7 and, for the IEA-22
     * rotor (I ~ 1.5e8 kg m^2 with the generator, -dP/dtheta ~ 8e7 W/rad just above rated)
     * gives kp ~ 1.2 s, ki ~ 0.5; the same order as ROSCO's IEA-22 tuning at rated. */
    q->kp_s = 1.2;
    q->ki = 0.5;
    q->theta_k_rad = 6.0 * DEG_;
    q->pitch_min_rad = -4.01 * DEG_;
    q->pitch_max_rad = 89.95 * DEG_;
    q->rate_max_radps = 2.0 * DEG_;
}

static const char *const damper_modes[] = {"off", "passive", "active", NULL};
static const char *const pitch_laws[] = {"hold", "schedule", "pi", NULL};

int owt_ctl_damper_mode_parse(const char *s)
{
    for (int i = 0; damper_modes[i]; i++)
        if (s && !strcmp(s, damper_modes[i]))
            return i;
    return OWT_E_NOTFOUND;
}

const char *owt_ctl_damper_mode_name(int mode)
{
    return mode >= 0 && mode <= 2 ? damper_modes[mode] : "?";
}

struct sched_file {
    char path[1024];
};
static const struct owt_cfg_field sched_fields[] = {
    OWT_CFG_PATH(struct sched_file, "schedule_file", path, OWT_CFG_REQUIRED),
};

static int read_schedule(const struct owt_cfg_node *pitch, struct owt_ctl_pitch_params *q,
                         struct owt_diag *d)
{
    struct sched_file sf;
    const struct owt_cfg_node *f = owt_cfg_child(pitch, "schedule_file");
    if (!f)
        return 0;
    int rc = owt_cfg_read_fields(pitch, OWT_CFG_TABLE(sched_fields), &sf, d);
    if (rc)
        return rc;
    const char *path = sf.path;
    struct owt_csv *t = NULL;
    rc = owt_csv_load(path, &t, d);
    if (rc)
        return rc;
    size_t n = owt_csv_rows(t);
    if (n < 1 || n > OWT_CTL_MAX_SCHED) {
        owt_csv_free(&t);
        return owt_cfg_error(f, d, "%s: %zu rows, want 1..%d", path, n, OWT_CTL_MAX_SCHED);
    }
    rc = owt_csv_column(t, "wind_speed_mps", q->sched_wind_mps, OWT_CTL_MAX_SCHED, d);
    if (!rc)
        rc = owt_csv_column(t, "pitch_deg", q->sched_pitch_rad, OWT_CTL_MAX_SCHED, d);
    owt_csv_free(&t);
    if (rc)
        return rc;
    for (size_t i = 0; i < n; i++) {
        q->sched_pitch_rad[i] *= DEG_;
        if (i > 0 && !(q->sched_wind_mps[i] > q->sched_wind_mps[i - 1]))
            return owt_cfg_error(f, d, "%s: wind_speed_mps not ascending at row %zu", path, i + 1);
    }
    q->n_sched = n;
    return 0;
}

/* The `damper` keys: defaults are owt_ctl_params_default()'s (the value in the struct). */
#define T_ struct owt_ctl_damper_params
#define BIG_ 1e12
static const struct owt_cfg_field damper_fields[] = {
    OWT_CFG_ENUM_KEEP(T_, "mode", mode, damper_modes),
    OWT_CFG_NUM_KEEP(T_, "gain_Nspm", gain_Nspm, -BIG_, BIG_),
    OWT_CFG_NUM_KEEP(T_, "passive_damp_Nspm", passive_damp_Nspm, 0, BIG_),
    OWT_CFG_NUM_KEEP(T_, "force_max_N", force_max_N, 0, BIG_),
    OWT_CFG_NUM_KEEP(T_, "corner_Hz", corner_Hz, 1e-6, 100),
    OWT_CFG_NUM_KEEP(T_, "filter_damping_ratio", filter_damping_ratio, 1e-3, 10),
    OWT_CFG_NUM_KEEP(T_, "stroke_soft_m", stroke_soft_m, 0, 100),
    OWT_CFG_NUM_KEEP(T_, "stroke_max_m", stroke_max_m, 0, 100),
    OWT_CFG_NUM_KEEP(T_, "center_stiff_Npm", center_stiff_Npm, 0, BIG_),
    OWT_CFG_NUM_KEEP(T_, "band_Hz", band_Hz, 0, 100),
    OWT_CFG_NUM_KEEP(T_, "band_damping_ratio", band_damping_ratio, 1e-3, 10),
    OWT_CFG_NUM_KEEP(T_, "disp_gain_Npm", disp_gain_Npm, -BIG_, BIG_),
    OWT_CFG_NUM_KEEP(T_, "cancel_stiff_Npm", cancel_stiff_Npm, -BIG_, BIG_),
    OWT_CFG_NUM_KEEP(T_, "cancel_damp_Nspm", cancel_damp_Nspm, -BIG_, BIG_),
    OWT_CFG_NUM_KEEP(T_, "gain_stroke_start_m", gain_stroke_start_m, 0, 100),
    OWT_CFG_NUM_KEEP(T_, "gain_stroke_zero_m", gain_stroke_zero_m, 0, 100),
    OWT_CFG_NUM_KEEP(T_, "stroke_env_s", stroke_env_s, 1e-3, 1e5),
};
#undef T_
#undef BIG_

#define T_ struct owt_ctl_params
static const struct owt_cfg_field ctl_fields[] = {
    OWT_CFG_NUM_KEEP(T_, "dt_s", dt_s, 1e-4, 10.0),
    OWT_CFG_NUM_KEEP(T_, "input_freeze_s", input_freeze_s, 0, 1e5),
};
#undef T_
#define T_ struct owt_ctl_pitch_params
static const struct owt_cfg_field pitch_fields[] = {
    OWT_CFG_ENUM_KEEP(T_, "law", law, pitch_laws),
    OWT_CFG_SCALED_KEEP(T_, "hold_deg", hold_rad, -90, 90, DEG_),
    OWT_CFG_NUM_KEEP(T_, "wind_filter_s", wind_filter_s, 0, 1e4),
    OWT_CFG_NUM_KEEP(T_, "kp_s", kp_s, 0, 1e3),
    OWT_CFG_NUM_KEEP(T_, "ki_gain", ki, 0, 1e3),
    OWT_CFG_SCALED_KEEP(T_, "theta_k_deg", theta_k_rad, 1e-3, 90, DEG_),
    OWT_CFG_SCALED_KEEP(T_, "pitch_min_deg", pitch_min_rad, -90, 90, DEG_),
    OWT_CFG_SCALED_KEEP(T_, "pitch_max_deg", pitch_max_rad, -90, 90, DEG_),
    OWT_CFG_SCALED_KEEP(T_, "rate_max_degps", rate_max_radps, 1e-3, 100, DEG_),
};
#undef T_
/* rpm converted as rpm * pi / 30 (not by a scale: the same rounding as before the tables) */
struct rpm_cfg {
    double rated_rpm;
};
static const struct owt_cfg_field rpm_fields[] = {
    OWT_CFG_NUM_KEEP(struct rpm_cfg, "rated_speed_rpm", rated_rpm, 0, 100),
};

static int read_damper(const struct owt_cfg_node *dm, struct owt_ctl_damper_params *x,
                       struct owt_diag *d)
{
    int rc = owt_cfg_read_fields(dm, OWT_CFG_TABLE(damper_fields), x, d);
    if (!rc && x->gain_stroke_zero_m > 0 && !(x->gain_stroke_zero_m > x->gain_stroke_start_m))
        rc = owt_cfg_error(
            owt_cfg_child(dm, "gain_stroke_zero_m") ? owt_cfg_child(dm, "gain_stroke_zero_m") : dm,
            d, "gain_stroke_zero_m must exceed gain_stroke_start_m");
    if (!rc && !(x->stroke_max_m > x->stroke_soft_m))
        rc = owt_cfg_error(owt_cfg_child(dm, "stroke_max_m") ? owt_cfg_child(dm, "stroke_max_m")
                                                             : dm,
                           d, "stroke_max_m must exceed stroke_soft_m");
    return rc;
}

static int read_pitch(const struct owt_cfg_node *pm, struct owt_ctl_pitch_params *q,
                      struct owt_diag *d)
{
    struct rpm_cfg r = {.rated_rpm = q->rated_speed_radps * 30.0 / PI_};
    int rc = owt_cfg_read_fields(pm, OWT_CFG_TABLE(pitch_fields), q, d);
    if (!rc)
        rc = owt_cfg_read_fields(pm, OWT_CFG_TABLE(rpm_fields), &r, d);
    if (!rc)
        rc = read_schedule(pm, q, d);
    if (rc)
        return rc;
    q->rated_speed_radps = r.rated_rpm * PI_ / 30.0;
    if (!(q->pitch_max_rad > q->pitch_min_rad))
        rc = owt_cfg_error(owt_cfg_child(pm, "pitch_max_deg") ? owt_cfg_child(pm, "pitch_max_deg")
                                                              : pm,
                           d, "pitch_max_deg must exceed pitch_min_deg");
    return rc;
}

int owt_ctl_params_from_cfg(const struct owt_cfg_node *ctl, struct owt_ctl_params *p,
                            struct owt_diag *d)
{
    owt_ctl_params_default(p);
    if (!ctl)
        return 0;
    int rc = owt_cfg_read_fields(ctl, OWT_CFG_TABLE(ctl_fields), p, d);
    const struct owt_cfg_node *dm = owt_cfg_child(ctl, "damper");
    if (!rc && dm)
        rc = read_damper(dm, &p->damper, d);
    const struct owt_cfg_node *pm = owt_cfg_child(ctl, "pitch");
    if (!rc && pm)
        rc = read_pitch(pm, &p->pitch, d);
    return rc;
}

int owt_ctl_init(struct owt_ctl *c, const struct owt_ctl_params *p, double pitch0_rad)
{
    memset(c, 0, sizeof *c);
    const struct owt_ctl_damper_params *d = &p->damper;
    const struct owt_ctl_pitch_params *q = &p->pitch;
    if (!(d->force_max_N >= 0) || !(d->stroke_max_m > d->stroke_soft_m) ||
        !(q->pitch_max_rad > q->pitch_min_rad) || !(q->rate_max_radps > 0) ||
        !(q->theta_k_rad > 0) || !(q->wind_filter_s >= 0) || q->n_sched > OWT_CTL_MAX_SCHED ||
        !(d->stroke_env_s > 0) ||
        (d->gain_stroke_zero_m > 0 && !(d->gain_stroke_zero_m > d->gain_stroke_start_m)))
        return OWT_E_RANGE;
    for (int i = 0; i < 2; i++) {
        int rc =
            owt_ctl_vel_filter_design(&c->vel[i], d->corner_Hz, d->filter_damping_ratio, p->dt_s);
        if (!rc)
            rc = owt_ctl_vel_filter_design(&c->disp[i], d->corner_Hz, d->filter_damping_ratio,
                                           p->dt_s);
        if (!rc && d->band_Hz > 0)
            rc =
                owt_ctl_band_filter_design(&c->band[i], d->band_Hz, d->band_damping_ratio, p->dt_s);
        else if (!rc) {
            memset(&c->band[i], 0, sizeof c->band[i]);
            c->band[i].b0 = 1.0; /* identity */
        }
        if (rc)
            return rc;
    }
    c->p = *p;
    if (!isfinite(pitch0_rad))
        pitch0_rad = 0.0;
    c->pitch_cmd_rad = pitch0_rad;
    c->integ_rad = pitch0_rad;
    c->hold_target_rad = isfinite(p->pitch.hold_rad) ? p->pitch.hold_rad : pitch0_rad;
    return 0;
}

static double finite_or_0(double x)
{
    return isfinite(x) ? x : 0.0;
}

static double clamp(double x, double lo, double hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

/* The stroke-aware gain factor of axis i (owt/ctl.h); updates the envelope. */
static double stroke_gain_scale(struct owt_ctl *c, int i, double stroke_m)
{
    const struct owt_ctl_damper_params *d = &c->p.damper;
    double env = c->stroke_env_m[i] * exp(-c->p.dt_s / d->stroke_env_s);
    c->stroke_env_m[i] = env = fmax(env, fabs(stroke_m));
    if (!(d->gain_stroke_zero_m > 0) || env <= d->gain_stroke_start_m)
        return 1.0;
    return clamp((d->gain_stroke_zero_m - env) / (d->gain_stroke_zero_m - d->gain_stroke_start_m),
                 0.0, 1.0);
}

static double pitch_target(struct owt_ctl *c, const struct owt_ctl_in *in)
{
    const struct owt_ctl_pitch_params *q = &c->p.pitch;
    double dt = c->p.dt_s;
    double w = finite_or_0(in->hub_wind_mps);
    if (c->started && q->wind_filter_s > 0)
        c->wind_f_mps += dt / (q->wind_filter_s + dt) * (w - c->wind_f_mps);
    else
        c->wind_f_mps = w; /* the first step, or no filter */
    switch (q->law) {
    case OWT_CTL_PITCH_SCHEDULE:
        return owt_ctl_schedule_pitch(q, c->wind_f_mps);
    case OWT_CTL_PITCH_PI: {
        double e = finite_or_0(in->rotor_speed_radps) - q->rated_speed_radps;
        double th = c->pitch_cmd_rad > 0 ? c->pitch_cmd_rad : 0.0;
        double gk = 1.0 / (1.0 + th / q->theta_k_rad);
        c->integ_rad =
            clamp(c->integ_rad + q->ki * gk * e * dt, q->pitch_min_rad, q->pitch_max_rad);
        return c->integ_rad + q->kp_s * gk * e;
    }
    default:
        return c->hold_target_rad;
    }
}

/* Input supervision: an axis whose acceleration has read the same non-zero value for
 * input_freeze_s (rounded up to steps) is frozen. */
static int input_frozen(struct owt_ctl *c, const struct owt_ctl_in *in)
{
    if (!(c->p.input_freeze_s > 0))
        return 0;
    unsigned long long lim = (unsigned long long)ceil(c->p.input_freeze_s / c->p.dt_s - 1e-9);
    int frozen = 0;
    for (int i = 0; i < 2; i++) {
        double a = in->nacelle_accel_mps2[i];
        if (c->started && a == c->frozen_mps2[i] && a != 0)
            c->frozen_n[i]++;
        else
            c->frozen_n[i] = 0;
        c->frozen_mps2[i] = a;
        frozen |= c->frozen_n[i] >= lim;
    }
    return frozen;
}

void owt_ctl_step(struct owt_ctl *c, const struct owt_ctl_in *in, struct owt_ctl_out *out)
{
    const struct owt_ctl_pitch_params *q = &c->p.pitch;
    if (!c->started && isfinite(in->pitch_rad)) {
        /* Take over bumplessly from the pitch the turbine actually has. */
        c->pitch_cmd_rad = in->pitch_rad;
        c->integ_rad = in->pitch_rad;
        c->hold_target_rad = in->pitch_rad;
    }
    for (int i = 0; i < 2; i++) {
        double v = owt_ctl_biquad_step(&c->vel[i], finite_or_0(in->nacelle_accel_mps2[i]));
        v = owt_ctl_biquad_step(&c->band[i], v);
        double x = owt_ctl_biquad_step(&c->disp[i], v);
        out->vel_est_mps[i] = v;
        out->disp_est_m[i] = x;
        double sc = stroke_gain_scale(c, i, finite_or_0(in->damper_stroke_m[i]));
        out->gain_scale[i] = sc;
        out->damper_force_N[i] =
            owt_ctl_damper_force(&c->p.damper, sc * v, sc * x, finite_or_0(in->damper_stroke_m[i]),
                                 finite_or_0(in->damper_vel_mps[i]));
    }
    out->damper_mode = c->p.damper.mode;
    out->damper_damp_Nspm =
        c->p.damper.mode == OWT_CTL_DAMPER_PASSIVE ? c->p.damper.passive_damp_Nspm : 0.0;
    out->input_fault = input_frozen(c, in);
    if (out->input_fault) {
        out->damper_force_N[0] = out->damper_force_N[1] = 0;
        out->damper_mode = OWT_CTL_DAMPER_OFF;
        out->damper_damp_Nspm = 0;
    }
    double target = clamp(pitch_target(c, in), q->pitch_min_rad, q->pitch_max_rad);
    double step = q->rate_max_radps * c->p.dt_s;
    c->pitch_cmd_rad = clamp(target, c->pitch_cmd_rad - step, c->pitch_cmd_rad + step);
    out->pitch_cmd_rad = c->pitch_cmd_rad;
    c->started = 1;
    c->steps++;
}
