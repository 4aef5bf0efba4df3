/* test_ctl.c: the reference controller's laws (owt/ctl.h) against closed forms: the
 * velocity estimator's frequency response (discrete and analog), its rejection of a constant
 * acceleration bias, the force limit and stroke protection, the sign convention closed
 * through a single-DOF tower (added damping c / (2 m w)), the pitch schedule from the IEA-22
 * table, the PI law and the rate limit, and config/ctl.yaml. */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "check.h"
#include "owt/cfg.h"
#include "owt/ctl.h"

#define PI_ 3.14159265358979323846

/* Steady-state amplitude and phase of the filter driven by sin(w t): let 1000 s of transient
 * die out (it decays as e^{-zeta wc t}), then project the output on sin/cos over an integer
 * number of periods. */
static void measure(struct owt_ctl_biquad *f, double f_Hz, double dt, double *mag, double *ph)
{
    owt_ctl_biquad_reset(f);
    double w = 2 * PI_ * f_Hz;
    size_t n_per = (size_t)llround(1.0 / (f_Hz * dt)); /* f chosen so this is exact */
    size_t n_settle = 20000, n_meas = 20 * n_per;
    double ss = 0, sc = 0;
    for (size_t i = 0; i < n_settle + n_meas; i++) {
        double t = (double)i * dt;
        double y = owt_ctl_biquad_step(f, sin(w * t));
        if (i >= n_settle) {
            ss += y * sin(w * t);
            sc += y * cos(w * t);
        }
    }
    ss *= 2.0 / (double)n_meas;
    sc *= 2.0 / (double)n_meas;
    *mag = hypot(ss, sc);
    *ph = atan2(sc, ss);
}

static void test_filter_response(void)
{
    struct owt_ctl_biquad f;
    const double dt = 0.05, fc = 0.02, z = 0.70710678118654752;
    CHECK_OK(owt_ctl_vel_filter_design(&f, fc, z, dt));
    CHECK(owt_ctl_vel_filter_design(&f, 0.0, z, dt) == OWT_E_RANGE);
    CHECK(owt_ctl_vel_filter_design(&f, 10.0, z, dt) == OWT_E_RANGE); /* above Nyquist */
    CHECK_OK(owt_ctl_vel_filter_design(&f, fc, z, dt));
    const double freqs[] = {0.01, 0.02, 0.16, 0.5, 2.0}; /* 1/(f dt) integer for each */
    for (size_t k = 0; k < sizeof freqs / sizeof freqs[0]; k++) {
        double fr = freqs[k], w = 2 * PI_ * fr, wc = 2 * PI_ * fc;
        double mag, ph, mag_d, ph_d;
        measure(&f, fr, dt, &mag, &ph);
        owt_ctl_biquad_response(&f, fr, dt, &mag_d, &ph_d);
        /* The simulated steady state equals the closed-form H(e^{jwT}); what is left is the
         * transient after 1000 s, e^{-zeta wc 1000} ~ 1e-39, and rounding. */
        CHECK_REL(mag, mag_d, 1e-9);
        CHECK_NEAR(ph, ph_d, 1e-9);
        /* Tustin maps the analog response at the prewarped frequency wa = (2/T) tan(wT/2)
         * exactly onto w: equal to rounding. */
        double wa = 2.0 / dt * tan(w * dt / 2.0);
        double complex ha = I * wa / (-wa * wa + 2 * z * wc * I * wa + wc * wc);
        CHECK_REL(mag_d, cabs(ha), 1e-9);
        CHECK_NEAR(ph_d, carg(ha), 1e-9);
        /* Against the analog H(jw) itself: wa = w (1 + (wT)^2/12 + ...), so where H ~ 1/w the
         * relative error is (wT)^2/12 (2e-4 at 0.16 Hz, 2.1e-3 at 0.5 Hz); 10 % margin. */
        double complex hw = I * w / (-w * w + 2 * z * wc * I * w + wc * wc);
        CHECK_REL(mag_d, cabs(hw), 1.1 * (w * dt) * (w * dt) / 12.0 + 1e-9);
    }
    /* At the tower mode the estimate of velocity from acceleration: |jw H(jw)| =
     * 1/sqrt(1 + (wc/w)^4) for the Butterworth choice z = 1/sqrt(2) (r = 0.125: 0.99988),
     * and the phase lead atan(2 z r / (1 - r^2)) = 10.2 deg. */
    double mag_d, ph_d, w = 2 * PI_ * 0.16, r = fc / 0.16;
    owt_ctl_biquad_response(&f, 0.16, dt, &mag_d, &ph_d);
    CHECK_REL(mag_d * w, 1.0 / sqrt(1.0 + r * r * r * r), 2e-3); /* warping as above */
    /* velocity = accel / (jw): phase of H relative to -90 deg */
    CHECK_NEAR(ph_d + PI_ / 2, atan2(2 * z * r, 1 - r * r), 2e-3);
}

static void test_bias_rejection(void)
{
    /* A constant accelerometer bias of 0.1 m/s^2 integrated plainly would give 60 m/s after
     * 600 s; the band-pass has H(0) = 0, so the estimate decays as e^{-zeta wc t}
     * (zeta wc = 0.0889 /s: e^{-53} after 600 s). */
    struct owt_ctl_biquad f;
    const double dt = 0.05;
    CHECK_OK(owt_ctl_vel_filter_design(&f, 0.02, 0.70710678118654752, dt));
    double y = 0, peak = 0;
    for (int i = 0; i < 12000; i++) {
        y = owt_ctl_biquad_step(&f, 0.1);
        if (fabs(y) > peak)
            peak = fabs(y);
    }
    CHECK_NEAR(y, 0.0, 1e-12);
    double wc = 2 * PI_ * 0.02;
    /* Closed form: y = 0.1 / (s^2 + 2 z wc s + wc^2), i.e. y(t) = 0.1 e^{-sigma t}
     * sin(wd t) / wd with sigma = wd = wc/sqrt 2 at z = 1/sqrt 2; its peak at wd t = pi/4 is
     * 0.1 e^{-pi/4} / wc. */
    CHECK_REL(peak, 0.1 * exp(-PI_ / 4) / wc, 2e-3); /* Tustin + sampling of the peak */
}

static void test_force_law(void)
{
    struct owt_ctl_params p;
    owt_ctl_params_default(&p);
    struct owt_ctl_damper_params d = p.damper;
    d.gain_Nspm = 1e5;
    d.force_max_N = 3e5;
    d.stroke_soft_m = 1.0;
    d.stroke_max_m = 2.0;
    d.center_stiff_Npm = 1e4;
    /* sign: nacelle moving +x at 1 m/s -> +1e5 N on the damper mass, -1e5 N on the nacelle */
    CHECK_NEAR(owt_ctl_damper_force(&d, 1.0, 0.0, 0, 0), 1e5, 0);
    CHECK_NEAR(owt_ctl_damper_force(&d, -0.5, 0.0, 0, 0), -5e4, 0);
    /* force limit, both signs */
    CHECK_NEAR(owt_ctl_damper_force(&d, 10.0, 0.0, 0, 0), 3e5, 0);
    CHECK_NEAR(owt_ctl_damper_force(&d, -10.0, 0.0, 0, 0), -3e5, 0);
    /* stroke protection: at 1.5 m (half way) the outward part is halved, and the centring
     * force -1e4 * 0.5 = -5e3 N is added */
    CHECK_NEAR(owt_ctl_damper_force(&d, 1.0, 0.0, 1.5, 0), 0.5e5 - 5e3, 1e-9);
    /* an inward force is not derated */
    CHECK_NEAR(owt_ctl_damper_force(&d, -1.0, 0.0, 1.5, 0), -1e5 - 5e3, 1e-9);
    /* at and beyond the end: no outward force, only centring */
    CHECK_NEAR(owt_ctl_damper_force(&d, 1.0, 0.0, 2.0, 0), -1e4, 1e-9);
    CHECK_NEAR(owt_ctl_damper_force(&d, 1.0, 0.0, -2.5, 0), 1e5 + 1.5e4,
               1e-9); /* inward + centring */
    CHECK_NEAR(owt_ctl_damper_force(&d, -1.0, 0.0, -2.5, 0), 1.5e4, 1e-9);
    /* modes */
    d.mode = OWT_CTL_DAMPER_OFF;
    CHECK_NEAR(owt_ctl_damper_force(&d, 1.0, 0.0, 1.9, 1.0), 0, 0);
    d.mode = OWT_CTL_DAMPER_PASSIVE;
    d.passive_damp_Nspm = 2e4;
    CHECK_NEAR(owt_ctl_damper_force(&d, 5.0, 0.0, 0, 0.5), -1e4, 0);
    CHECK(owt_ctl_damper_mode_parse("active") == OWT_CTL_DAMPER_ACTIVE);
    CHECK(owt_ctl_damper_mode_parse("passive") == OWT_CTL_DAMPER_PASSIVE);
    CHECK(owt_ctl_damper_mode_parse("off") == OWT_CTL_DAMPER_OFF);
    CHECK(owt_ctl_damper_mode_parse("on") == OWT_E_NOTFOUND);
}

/* Free decay of m x'' + c0 x' + k x = -F (the reaction on the nacelle), F from the controller
 * fed with the measured acceleration: the log decrement gives zeta0 + c / (2 m w) for ideal
 * velocity feedback. Returns the measured damping ratio. */
static double decay_ratio(double gain_Nspm, double *f_peak)
{
    const double m = 2.0e6, w = 2 * PI_ * 0.16, k = m * w * w, z0 = 0.01, c0 = 2 * z0 * m * w;
    struct owt_ctl_params p;
    owt_ctl_params_default(&p);
    p.dt_s = 0.01;
    p.damper.gain_Nspm = gain_Nspm;
    p.damper.force_max_N = 1e9;
    p.pitch.law = OWT_CTL_PITCH_HOLD;
    struct owt_ctl c;
    CHECK_OK(owt_ctl_init(&c, &p, 0));
    /* RK4 on the plant with F held over each step (zero-order hold, as on the bus) */
    double x = 0.5, v = 0, f = 0, a = -(c0 * v + k * x) / m;
    double peaks[64];
    int np = 0;
    double xprev = x, xprev2 = x;
    *f_peak = 0;
    for (int i = 0; i < 100000 && np < 64; i++) {
        struct owt_ctl_in in = {{a, 0}, {0, 0}, {0, 0}, 10, 0, 0};
        struct owt_ctl_out out;
        owt_ctl_step(&c, &in, &out);
        f = out.damper_force_N[0];
        if (fabs(f) > *f_peak)
            *f_peak = fabs(f);
        double h = p.dt_s;
#define ACC(X, V) (-(c0 * (V) + k * (X) + f) / m)
        double k1x = v, k1v = ACC(x, v);
        double k2x = v + h / 2 * k1v, k2v = ACC(x + h / 2 * k1x, v + h / 2 * k1v);
        double k3x = v + h / 2 * k2v, k3v = ACC(x + h / 2 * k2x, v + h / 2 * k2v);
        double k4x = v + h * k3v, k4v = ACC(x + h * k3x, v + h * k3v);
        x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        a = ACC(x, v);
#undef ACC
        if (i > 2 && xprev > xprev2 && xprev > x && xprev > 0)
            peaks[np++] = xprev;
        xprev2 = xprev;
        xprev = x;
    }
    /* skip the first cycles (estimator transient), then log decrement over 10 cycles */
    double delta = log(peaks[5] / peaks[15]) / 10.0;
    return delta / sqrt(4 * PI_ * PI_ + delta * delta);
}

static void test_closed_loop_sign(void)
{
    const double m = 2.0e6, w = 2 * PI_ * 0.16;
    double fpk;
    double z_off = decay_ratio(0.0, &fpk);
    CHECK_NEAR(fpk, 0.0, 0.0);
    CHECK_NEAR(z_off, 0.01, 2e-4); /* RK4 at 100 steps per period, peak sampling: < 2 % */
    double c = 2.0e5;              /* ideal added damping c/(2 m w) = 0.0497 */
    double z_on = decay_ratio(c, &fpk);
    double z_add = c / (2 * m * w);
    /* The estimator's 10 deg lead at the mode scales the damping part by
     * |jw H| cos(lead) = 0.985 and adds a little stiffness; the hold of F over a step adds
     * half a step of lag (0.3 deg). Together within 3 % of the ideal added damping. */
    CHECK_REL(z_on - 0.01, z_add * 0.985, 0.03);
    /* a wrong sign (gain < 0) would reduce the damping: the law is sign sensitive */
    printf("closed loop: zeta off %.5f, on %.5f (ideal add %.5f)\n", z_off, z_on, z_add);
    double z_neg = decay_ratio(-0.5e5, &fpk);
    CHECK(z_neg < z_off);
}

static void test_band_filter(void)
{
    struct owt_ctl_biquad b;
    const double dt = 0.05, fb = 0.1378, zb = 0.5;
    CHECK(owt_ctl_band_filter_design(&b, 0.0, zb, dt) == OWT_E_RANGE);
    CHECK(owt_ctl_band_filter_design(&b, 10.0, zb, dt) == OWT_E_RANGE); /* above Nyquist */
    CHECK(owt_ctl_band_filter_design(&b, fb, 0.0, dt) == OWT_E_RANGE);
    CHECK_OK(owt_ctl_band_filter_design(&b, fb, zb, dt));
    double mag, ph;
    /* the centre is prewarped: unit gain and zero phase there, to rounding */
    owt_ctl_biquad_response(&b, fb, dt, &mag, &ph);
    CHECK_NEAR(mag, 1.0, 1e-12);
    CHECK_NEAR(ph, 0.0, 1e-12);
    /* elsewhere the discrete response is the analog B(j wa) at the prewarped frequency
     * wa = (2/T) tan(w T / 2), with wb prewarped the same way (Tustin: exact to rounding) */
    const double freqs[] = {0.01, 0.05, 0.095, 0.2, 1.0};
    for (size_t k = 0; k < sizeof freqs / sizeof freqs[0]; k++) {
        double w = 2 * PI_ * freqs[k], wa = 2.0 / dt * tan(w * dt / 2.0);
        double wb = 2.0 / dt * tan(PI_ * fb * dt);
        double complex ba = 2 * zb * wb * I * wa / (-wa * wa + 2 * zb * wb * I * wa + wb * wb);
        owt_ctl_biquad_response(&b, freqs[k], dt, &mag, &ph);
        CHECK_REL(mag, cabs(ba), 1e-9);
        CHECK_NEAR(ph, carg(ba), 1e-9);
    }
    /* the quasi-static response to turbulence (0.095 Hz at 11 m/s) passes at 0.64 of its
     * amplitude, the wave frequency 0.0833 Hz at 0.52, 0.01 Hz at 0.07: a real band-pass */
    owt_ctl_biquad_response(&b, 0.01, dt, &mag, &ph);
    CHECK(mag < 0.08);
    /* a constant input gives no output in steady state (B(0) = 0) */
    owt_ctl_biquad_reset(&b);
    double y = 0;
    for (int i = 0; i < 20000; i++)
        y = owt_ctl_biquad_step(&b, 1.0);
    CHECK_NEAR(y, 0.0, 1e-9);
}

/* Tower (modal mass M, stiffness K, damping C) with a tuned mass m on k, c at the top,
 * stroke s relative to the nacelle, actuator force F on the mass and -F on the nacelle:
 *   M x'' = -K x - C x' + k s + c s' - F,   m (x'' + s'') = -k s - c s' + F.
 * State z = (x, s, x', s'). */
struct hmd_plant {
    double M, K, C, m, k, c;
};

static void hmd_rhs(const struct hmd_plant *p, const double z[4], double f, double dz[4])
{
    double xa = (-p->K * z[0] - p->C * z[2] + p->k * z[1] + p->c * z[3] - f) / p->M;
    dz[0] = z[2];
    dz[1] = z[3];
    dz[2] = xa;
    dz[3] = (-p->k * z[1] - p->c * z[3] + f) / p->m - xa;
}

/* integral of x^2 over the free decay from x = x0 (RK4 at dt, F from the law held over a
 * step as on the bus); with_ctl 0: F = 0. Also the largest |stroke|. */
static double hmd_decay_x2(const struct hmd_plant *p, const struct owt_ctl_params *cp, int with_ctl,
                           double x0, double t_end_s, double *stroke_max)
{
    struct owt_ctl c;
    CHECK_OK(owt_ctl_init(&c, cp, 0));
    double z[4] = {x0, 0, 0, 0}, dz[4], h = cp->dt_s, sum = 0, f = 0;
    *stroke_max = 0;
    hmd_rhs(p, z, 0, dz);
    size_t n = (size_t)llround(t_end_s / h);
    for (size_t i = 0; i < n; i++) {
        struct owt_ctl_in in = {{dz[2], 0}, {z[1], 0}, {z[3], 0}, 0, 0, 0};
        struct owt_ctl_out out;
        owt_ctl_step(&c, &in, &out);
        f = with_ctl ? out.damper_force_N[0] : 0.0;
        double k1[4], k2[4], k3[4], k4[4], t[4];
        hmd_rhs(p, z, f, k1);
        for (int j = 0; j < 4; j++)
            t[j] = z[j] + h / 2 * k1[j];
        hmd_rhs(p, t, f, k2);
        for (int j = 0; j < 4; j++)
            t[j] = z[j] + h / 2 * k2[j];
        hmd_rhs(p, t, f, k3);
        for (int j = 0; j < 4; j++)
            t[j] = z[j] + h * k3[j];
        hmd_rhs(p, t, f, k4);
        double x_old = z[0];
        for (int j = 0; j < 4; j++)
            z[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
        /* trapezoid of x^2 over the step */
        sum += 0.5 * h * (x_old * x_old + z[0] * z[0]);
        *stroke_max = fmax(*stroke_max, fabs(z[1]));
        hmd_rhs(p, z, f, dz);
    }
    return sum;
}

/* The closed form of the passive case: integral of x^2 = z0' P z0 with A' P + P A = -e1 e1'
 * (Lyapunov), solved as the 16 x 16 Kronecker system by Gaussian elimination. */
static double hmd_lyap_x2(const struct hmd_plant *p, double x0)
{
    double A[4][4];
    for (int j = 0; j < 4; j++) {
        double e[4] = {0, 0, 0, 0}, d[4];
        e[j] = 1;
        hmd_rhs(p, e, 0, d);
        for (int i = 0; i < 4; i++)
            A[i][j] = d[i];
    }
    double G[16][17];
    memset(G, 0, sizeof G);
    /* (A' P + P A)_{ab} = sum_i A_{ia} P_{ib} + P_{ai} A_{ib}; unknown P_{ab} at 4a + b */
    for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++) {
            int r = 4 * a + b;
            for (int i = 0; i < 4; i++) {
                G[r][4 * i + b] += A[i][a];
                G[r][4 * a + i] += A[i][b];
            }
            G[r][16] = (a == 0 && b == 0) ? -1.0 : 0.0;
        }
    for (int col = 0; col < 16; col++) {
        int piv = col;
        for (int r = col + 1; r < 16; r++)
            if (fabs(G[r][col]) > fabs(G[piv][col]))
                piv = r;
        for (int k = 0; k < 17; k++) {
            double t = G[col][k];
            G[col][k] = G[piv][k];
            G[piv][k] = t;
        }
        for (int r = 0; r < 16; r++)
            if (r != col) {
                double q = G[r][col] / G[col][col];
                for (int k = col; k < 17; k++)
                    G[r][k] -= q * G[col][k];
            }
    }
    return x0 * x0 * G[0][16] / G[0][0];
}

/* Equivalent damping ratio of a free decay from its integral of x^2: for a single DOF from
 * x0 at rest, integral = x0^2 (1 + 4 zeta^2) / (4 zeta w); solved for zeta. */
static double zeta_from_x2(double x2, double x0, double w)
{
    double r = x0 * x0 / (4 * w * x2); /* zeta / (1 + 4 zeta^2) */
    return (1 - sqrt(1 - 16 * r * r)) / (8 * r);
}

static void test_hybrid_mass_damper(void)
{
    /* The SPI tower of the experiments (issue 15's plant, parked): f1 0.132777 Hz, modal mass
     * 1.93e6 kg (mu of 20 t = 0.0103, from the modal split, docs/experiments.md), zeta 0.3 %;
     * 20 t at Den Hartog's optimum (f_d = f1/(1+mu), zeta_d = sqrt(3 mu / (8 (1+mu)^3))), the
     * law of ctl_hmd.yaml. */
    const double w1 = 2 * PI_ * 0.132777, M = 1.93e6, md = 2.0e4, mu = md / M;
    const double wd = w1 / (1 + mu), zd = sqrt(3 * mu / (8 * pow(1 + mu, 3)));
    struct hmd_plant none = {M, M * w1 * w1, 2 * 0.003 * M * w1, 1e-6, 0, 0};
    struct hmd_plant tmd = {M, M * w1 * w1, 2 * 0.003 * M * w1, md, md * wd * wd, 2 * zd * md * wd};
    CHECK_REL(tmd.k, 13636, 2e-3); /* the values written in damper_matrix.yaml */
    CHECK_REL(tmd.c, 2026, 2e-3);
    struct owt_ctl_params p;
    owt_ctl_params_default(&p);
    p.dt_s = 0.05;
    p.pitch.law = OWT_CTL_PITCH_HOLD;
    p.damper.band_Hz = 0.1328;
    p.damper.band_damping_ratio = 0.5;
    p.damper.disp_gain_Npm = 0.5e4;
    p.damper.gain_Nspm = -0.5e4;
    p.damper.force_max_N = 3.0e4;
    p.damper.stroke_soft_m = 1.4;
    p.damper.stroke_max_m = 1.8;
    const double x0 = 0.05, t_end = 4000;
    double smax;
    /* no absorber: the single-DOF closed form (RK4 at 145 steps per period: 1e-6; the
     * trapezoid 1e-4; what is left after 4000 s e^{-2 zeta w t} = 1e-9) */
    double x2_off = hmd_decay_x2(&none, &p, 0, x0, t_end, &smax);
    CHECK_REL(zeta_from_x2(x2_off, x0, w1), 0.003, 1e-3);
    /* passive: the Lyapunov closed form of the 2-DOF system (same error budget) */
    double x2_pas = hmd_decay_x2(&tmd, &p, 0, x0, t_end, &smax);
    CHECK_REL(x2_pas, hmd_lyap_x2(&tmd, x0), 1e-3);
    double z_pas = zeta_from_x2(x2_pas, x0, w1);
    /* active: the law adds damping on top of the tuned absorber ... */
    double x2_act = hmd_decay_x2(&tmd, &p, 1, x0, t_end, &smax);
    double z_act = zeta_from_x2(x2_act, x0, w1);
    /* ... and with both gains of the wrong sign it takes damping away */
    p.damper.disp_gain_Npm = -0.5e4;
    p.damper.gain_Nspm = 0.5e4;
    double s_neg, x2_neg = hmd_decay_x2(&tmd, &p, 1, x0, t_end, &s_neg);
    double z_neg = zeta_from_x2(x2_neg, x0, w1);
    printf("hybrid mass damper free decay: zeta_eq off %.5f, passive %.5f, active %.5f "
           "(stroke max %.3f m for x0 %.3g m), wrong sign %.5f\n",
           zeta_from_x2(x2_off, x0, w1), z_pas, z_act, smax, x0, z_neg);
    CHECK(z_pas > 5 * 0.003);
    CHECK(z_act > 1.05 * z_pas); /* measured 1.13: the law adds about 0.35 % of damping */
    CHECK(z_neg < z_pas);
    CHECK(smax < 1.4); /* within the soft stroke limit: the law stayed linear */
}

static void test_stroke_aware_gain(void)
{
    struct owt_ctl_params p;
    owt_ctl_params_default(&p);
    p.dt_s = 0.05;
    p.pitch.law = OWT_CTL_PITCH_HOLD;
    p.damper.gain_stroke_start_m = 1.2;
    p.damper.gain_stroke_zero_m = 1.6;
    p.damper.stroke_env_s = 30.0;
    p.damper.stroke_soft_m = 5.0; /* keep the stroke protection out of the way */
    p.damper.stroke_max_m = 6.0;
    struct owt_ctl c;
    CHECK_OK(owt_ctl_init(&c, &p, 0));
    struct owt_ctl_in in = {{0, 0}, {1.0, -1.4}, {0, 0}, 0, 0, 0};
    struct owt_ctl_out out;
    owt_ctl_step(&c, &in, &out);
    CHECK_NEAR(out.gain_scale[0], 1.0, 0);                   /* below the start */
    CHECK_NEAR(out.gain_scale[1], (1.6 - 1.4) / 0.4, 1e-12); /* linear: 0.5 */
    /* the envelope holds the peak and decays as e^{-t/tau}: after n more steps at stroke 0,
     * env = 1.4 e^{-n dt / tau} */
    in.damper_stroke_m[0] = in.damper_stroke_m[1] = 0;
    for (int n = 1; n <= 100; n++) {
        owt_ctl_step(&c, &in, &out);
        double env = 1.4 * exp(-n * 0.05 / 30.0);
        double want = env <= 1.2 ? 1.0 : (1.6 - env) / 0.4;
        CHECK_NEAR(out.gain_scale[1], want, 1e-12);
    }
    in.damper_stroke_m[1] = 1.7; /* beyond zero: no feedback at all */
    owt_ctl_step(&c, &in, &out);
    CHECK_NEAR(out.gain_scale[1], 0.0, 0);
    CHECK_NEAR(out.damper_force_N[1], 0.0, 0);
    /* off by default */
    owt_ctl_params_default(&p);
    CHECK_OK(owt_ctl_init(&c, &p, 0));
    in.damper_stroke_m[1] = 3.0;
    owt_ctl_step(&c, &in, &out);
    CHECK_NEAR(out.gain_scale[1], 1.0, 0);
    /* zero must exceed start */
    owt_ctl_params_default(&p);
    p.damper.gain_stroke_start_m = 1.6;
    p.damper.gain_stroke_zero_m = 1.2;
    CHECK(owt_ctl_init(&c, &p, 0) == OWT_E_RANGE);
}

/* Input supervision (ctl.input_freeze_s): an acceleration that reads the same non-zero value
 * for input_freeze_s is frozen: damper off, 0 N, input_fault set, until it changes. */
static void test_input_freeze(void)
{
    struct owt_ctl_params p;
    owt_ctl_params_default(&p);
    p.dt_s = 0.05;
    p.pitch.law = OWT_CTL_PITCH_HOLD;
    p.damper.mode = OWT_CTL_DAMPER_ACTIVE;
    p.input_freeze_s = 0.2; /* 4 steps unchanged */
    struct owt_ctl c;
    CHECK_OK(owt_ctl_init(&c, &p, 0));
    struct owt_ctl_in in = {{0.1, 0}, {0, 0}, {0, 0}, 0, 0, 0};
    struct owt_ctl_out out;
    int tripped_at = -1;
    for (int k = 0; k < 10; k++) {
        owt_ctl_step(&c, &in, &out);
        if (out.input_fault && tripped_at < 0)
            tripped_at = k;
    }
    CHECK_(tripped_at == 4, "tripped at step %d, want 4", tripped_at);
    CHECK(out.input_fault && out.damper_mode == OWT_CTL_DAMPER_OFF);
    CHECK_NEAR(out.damper_force_N[0], 0, 0);
    in.nacelle_accel_mps2[0] = 0.11; /* it moves again: at once */
    owt_ctl_step(&c, &in, &out);
    CHECK(!out.input_fault && out.damper_mode == OWT_CTL_DAMPER_ACTIVE);
    /* exactly 0 is not a freeze (a quiet axis), nor is anything with supervision off */
    in.nacelle_accel_mps2[0] = 0;
    for (int k = 0; k < 10; k++)
        owt_ctl_step(&c, &in, &out);
    CHECK(!out.input_fault);
    p.input_freeze_s = 0;
    CHECK_OK(owt_ctl_init(&c, &p, 0));
    in.nacelle_accel_mps2[0] = 0.1;
    for (int k = 0; k < 10; k++)
        owt_ctl_step(&c, &in, &out);
    CHECK(!out.input_fault);
}

static void test_pitch(void)
{
    struct owt_ctl_params p;
    owt_ctl_params_default(&p);
    struct owt_ctl_pitch_params *q = &p.pitch;
    q->n_sched = 3;
    q->sched_wind_mps[0] = 10;
    q->sched_wind_mps[1] = 12;
    q->sched_wind_mps[2] = 20;
    q->sched_pitch_rad[0] = 0;
    q->sched_pitch_rad[1] = 0.1;
    q->sched_pitch_rad[2] = 0.3;
    CHECK_NEAR(owt_ctl_schedule_pitch(q, 5), 0, 0);
    CHECK_NEAR(owt_ctl_schedule_pitch(q, 11), 0.05, 1e-15);
    CHECK_NEAR(owt_ctl_schedule_pitch(q, 16), 0.2, 1e-15);
    CHECK_NEAR(owt_ctl_schedule_pitch(q, 30), 0.3, 0);
    /* rate limit: from 0 rad towards 0.3 rad at 2 deg/s, dt 0.05: 0.1 deg per step */
    q->wind_filter_s = 0;
    struct owt_ctl c;
    CHECK_OK(owt_ctl_init(&c, &p, 0));
    struct owt_ctl_in in = {{0, 0}, {0, 0}, {0, 0}, 25, 0, 0};
    struct owt_ctl_out out;
    for (int i = 0; i < 10; i++)
        owt_ctl_step(&c, &in, &out);
    CHECK_NEAR(out.pitch_cmd_rad, 10 * 0.05 * 2 * PI_ / 180, 1e-12);
    /* PI with theta_k large (GK ~ 1) and a constant speed error 0.01 rad/s from 5 deg:
     * theta(t_n) = theta0 + ki e n dt + kp e, while below the rate limit */
    q->law = OWT_CTL_PITCH_PI;
    q->theta_k_rad = 1e6;
    q->kp_s = 0.5;
    q->ki = 0.2;
    q->rate_max_radps = 1.0;
    CHECK_OK(owt_ctl_init(&c, &p, 0));
    double th0 = 5 * PI_ / 180, e = 0.01;
    in.pitch_rad = th0;
    in.rotor_speed_radps = q->rated_speed_radps + e;
    for (int i = 0; i < 100; i++)
        owt_ctl_step(&c, &in, &out);
    /* GK = 1/(1 + theta/1e6) differs from 1 by < 1e-7 relative */
    CHECK_NEAR(out.pitch_cmd_rad, th0 + 0.2 * e * 100 * 0.05 + 0.5 * e, 1e-8);
    /* gain scheduling halves the gains at theta = theta_k */
    q->theta_k_rad = th0;
    CHECK_OK(owt_ctl_init(&c, &p, 0));
    owt_ctl_step(&c, &in, &out);
    double gk = 1.0 / (1.0 + th0 / th0);
    CHECK_NEAR(out.pitch_cmd_rad, th0 + gk * (0.2 * e * 0.05 + 0.5 * e), 1e-15);
    /* anti-windup: far below rated the integrator stops at pitch_min */
    in.rotor_speed_radps = 0;
    for (int i = 0; i < 5000; i++)
        owt_ctl_step(&c, &in, &out);
    CHECK_NEAR(c.integ_rad, q->pitch_min_rad, 0);
    CHECK_NEAR(out.pitch_cmd_rad, q->pitch_min_rad, 0);
}

static void test_config(void)
{
    char path[1024];
    struct owt_cfg *cfg = NULL;
    struct owt_diag d = {0};
    CHECK_OK(owt_cfg_load(check_source_path(path, sizeof path, "config/ctl.yaml"), &cfg, &d));
    if (!cfg) {
        fprintf(stderr, "%s:%d: %s\n", d.file, d.line, d.msg);
        return;
    }
    struct owt_ctl_params p;
    CHECK_OK(owt_ctl_params_from_cfg(owt_cfg_child(owt_cfg_root(cfg), "ctl"), &p, &d));
    CHECK_OK(owt_cfg_check_unused(cfg, &d));
    CHECK_NEAR(p.dt_s, 0.05, 0);
    CHECK(p.damper.mode == OWT_CTL_DAMPER_ACTIVE);
    CHECK_NEAR(p.pitch.rate_max_radps, 2.0 * PI_ / 180, 1e-15);
    /* the IEA-22 schedule: 3..25 m/s; first row 3 m/s at 0.5700208027 deg */
    CHECK(p.pitch.n_sched >= 20);
    CHECK_NEAR(p.pitch.sched_wind_mps[0], 3.0, 0);
    CHECK_NEAR(p.pitch.sched_pitch_rad[0], 0.5700208027 * PI_ / 180, 1e-15);
    struct owt_ctl c;
    CHECK_OK(owt_ctl_init(&c, &p, 0));
    owt_cfg_free(&cfg);
    /* bad input names the line */
    const char bad[] = "ctl:\n  damper:\n    stroke_soft_m: 3\n    stroke_max_m: 2\n";
    CHECK_OK(owt_cfg_parse(bad, sizeof bad - 1, "bad.yaml", &cfg, &d));
    CHECK(owt_ctl_params_from_cfg(owt_cfg_child(owt_cfg_root(cfg), "ctl"), &p, &d) == OWT_E_CONFIG);
    CHECK(d.line == 4); /* the stroke_max_m line */
    owt_cfg_free(&cfg);
}

int main(void)
{
    test_filter_response();
    test_bias_rejection();
    test_force_law();
    test_closed_loop_sign();
    test_band_filter();
    test_hybrid_mass_damper();
    test_stroke_aware_gain();
    test_pitch();
    test_input_freeze();
    test_config();
    return CHECK_DONE();
}
