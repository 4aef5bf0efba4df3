/* test_aero_pitch: the pitch actuator against the closed-form 2nd-order step response,
 * its rate and position limits, the ramp lag and the command hold. */
#include <math.h>

#include "check.h"
#include "owt/cfg.h"
#include "owt/pitch.h"

#define DEG (M_PI / 180.0)

/* blades with the same state and command are stepped once and copied: bit for bit the
 * result of stepping each (blade 0 of a pitch whose other blades differ) */
static void check_copied(const struct owt_pitch_params *pp)
{
    struct owt_pitch c, r, m;
    CHECK_OK(owt_pitch_init(&c, pp, 0.0));
    CHECK_OK(owt_pitch_init(&r, pp, 0.0));
    CHECK_OK(owt_pitch_init(&m, pp, 0.0));
    for (int i = 0; i < 300; i++) {
        const double th = (i < 150 ? 5.0 : -2.0) * DEG; /* rate-limited both ways */
        const double call[3] = {th, th, th}, cref[3] = {th, th + DEG, th - DEG},
                     cmix[3] = {th, th + DEG, th};
        CHECK_OK(owt_pitch_command(&c, call));
        CHECK_OK(owt_pitch_command(&r, cref));
        CHECK_OK(owt_pitch_command(&m, cmix));
        CHECK_OK(owt_pitch_step(&c, 0.01));
        CHECK_OK(owt_pitch_step(&r, 0.01));
        CHECK_OK(owt_pitch_step(&m, 0.01));
        for (int j = 0; j < 3; j++) {
            CHECK(check_same_bits(&c.pos_rad[j], &r.pos_rad[0], 1));
            CHECK(check_same_bits(&c.rate_radps[j], &r.rate_radps[0], 1));
        }
        CHECK(check_same_bits(&m.pos_rad[2], &r.pos_rad[0], 1));
        CHECK(check_same_bits(&m.pos_rad[1], &r.pos_rad[1], 1));
        CHECK(check_same_bits(&m.rate_radps[1], &r.rate_radps[1], 1));
    }
    CHECK(r.pos_rad[1] != r.pos_rad[0]);
}

int main(void)
{
    struct owt_pitch_params pp;
    owt_pitch_defaults(&pp);
    struct owt_pitch s;
    CHECK_OK(owt_pitch_init(&s, &pp, 5.0 * DEG));
    CHECK_NEAR(s.pos_rad[1], 5.0 * DEG, 0.0);

    /* small step (0.1 deg, peak rate 0.29 deg/s < 2 deg/s): linear response
     * theta = A [1 - e^{-z wn t} (cos wd t + z / sqrt(1 - z^2) sin wd t)] */
    const double A = 0.1 * DEG, wn = 2.0 * M_PI, z = 0.707, wd = wn * sqrt(1 - z * z);
    CHECK_OK(owt_pitch_command_collective(&s, 5.0 * DEG + A));
    double maxerr = 0.0, peak = 0.0;
    for (int i = 1; i <= 300; i++) {
        CHECK_OK(owt_pitch_step(&s, 0.01));
        double t = 0.01 * i;
        double ref = A * (1 - exp(-z * wn * t) * (cos(wd * t) + z / sqrt(1 - z * z) * sin(wd * t)));
        maxerr = fmax(maxerr, fabs(s.pos_rad[0] - 5.0 * DEG - ref));
        peak = fmax(peak, s.pos_rad[0] - 5.0 * DEG);
    }
    /* RK4 with 1 ms sub-steps: local error ~ (wn h)^5 / 120 ~ 1e-13 of A per step */
    CHECK_NEAR(maxerr, 0.0, 1e-9 * A);
    /* overshoot of a 0.707-damped 2nd-order system: exp(-pi z / sqrt(1 - z^2)) = 4.33 % */
    CHECK_NEAR(peak / A - 1.0, exp(-M_PI * z / sqrt(1 - z * z)), 1e-4);
    CHECK_NEAR(s.pos_rad[2], s.pos_rad[0], 0.0);

    /* large step (10 deg): rate-limited at 2 deg/s after a 5 ms acceleration */
    CHECK_OK(owt_pitch_init(&s, &pp, 0.0));
    CHECK_OK(owt_pitch_command_collective(&s, 10.0 * DEG));
    double maxrate = 0.0, prev = 0.0;
    for (int i = 1; i <= 300; i++) {
        CHECK_OK(owt_pitch_step(&s, 0.01));
        maxrate = fmax(maxrate, (s.pos_rad[0] - prev) / 0.01);
        prev = s.pos_rad[0];
    }
    CHECK(maxrate <= 2.0 * DEG * (1 + 1e-12));
    /* 3 s at 2 deg/s = 6 deg, less the short acceleration phase (< 0.01 deg) */
    CHECK_NEAR(s.pos_rad[0], 6.0 * DEG, 0.01 * DEG);
    /* the command is held: with no new command it arrives, without overshooting 10 deg by
     * more than the linear overshoot of the last rate-limited approach */
    for (int i = 0; i < 1000; i++)
        CHECK_OK(owt_pitch_step(&s, 0.01));
    CHECK_NEAR(s.pos_rad[0], 10.0 * DEG, 1e-6 * DEG);

    /* position limits: a command beyond the stop is clamped */
    CHECK_OK(owt_pitch_init(&s, &pp, 88.0 * DEG));
    CHECK_OK(owt_pitch_command_collective(&s, 95.0 * DEG));
    for (int i = 0; i < 500; i++)
        CHECK_OK(owt_pitch_step(&s, 0.01));
    CHECK_NEAR(s.pos_rad[0], pp.pos_max_rad, 1e-9);
    CHECK(s.pos_rad[0] <= pp.pos_max_rad);

    /* ramp command at 0.5 deg/s: steady lag of the 2nd-order system 2 z / wn = 0.225 s */
    CHECK_OK(owt_pitch_init(&s, &pp, 0.0));
    for (int i = 1; i <= 2000; i++) {
        CHECK_OK(owt_pitch_command_collective(&s, 0.5 * DEG * 0.01 * i));
        CHECK_OK(owt_pitch_step(&s, 0.01));
    }
    /* the command r t_i, held over the step [t_i - 10 ms, t_i], leads the continuous ramp
     * by 5 ms on average */
    double lag_s = (0.5 * DEG * 20.0 - s.pos_rad[0]) / (0.5 * DEG);
    printf("ramp lag %.4f s (2 zeta / wn = %.4f s less half a step)\n", lag_s, 2 * z / wn);
    CHECK_NEAR(lag_s, 2 * z / wn - 0.005, 1e-4);

    /* step size independence: 100 x 10 ms and 20 x 50 ms take the same 1 ms sub-steps */
    struct owt_pitch a, b;
    CHECK_OK(owt_pitch_init(&a, &pp, 0.0));
    CHECK_OK(owt_pitch_init(&b, &pp, 0.0));
    const double cmd[3] = {1.0 * DEG, -1.0 * DEG, 0.3 * DEG};
    CHECK_OK(owt_pitch_command(&a, cmd));
    CHECK_OK(owt_pitch_command(&b, cmd));
    for (int i = 0; i < 100; i++)
        CHECK_OK(owt_pitch_step(&a, 0.01));
    for (int i = 0; i < 20; i++)
        CHECK_OK(owt_pitch_step(&b, 0.05));
    for (int j = 0; j < 3; j++)
        CHECK_NEAR(a.pos_rad[j], b.pos_rad[j], 1e-12);
    CHECK(a.pos_rad[1] < 0.0 && a.pos_rad[0] > 0.0); /* independent blades */

    check_copied(&pp);

    /* bad input: non-finite command rejected, previous command kept */
    const double bad[3] = {NAN, 0.0, 0.0};
    CHECK(owt_pitch_command(&a, bad) == OWT_E_RANGE);
    CHECK_NEAR(a.cmd_rad[0], 1.0 * DEG, 0.0);
    CHECK(owt_pitch_step(&a, 0.0) == OWT_E_RANGE);
    pp.rate_max_radps = 0.0;
    CHECK(owt_pitch_init(&a, &pp, 0.0) == OWT_E_RANGE);

    /* config/aero.yaml's pitch block: the ROSCO numbers, degrees converted once */
    char path[1024];
    struct owt_cfg *c = NULL;
    struct owt_diag d = {0};
    CHECK_OK(owt_cfg_load(check_source_path(path, sizeof path, "config/aero.yaml"), &c, &d));
    if (c) {
        struct owt_pitch_params q;
        CHECK_OK(owt_pitch_params_from_cfg(owt_cfg_child(owt_cfg_root(c), "pitch"), &q, &d));
        CHECK_NEAR(q.natural_freq_Hz, 1.0, 0.0);
        CHECK_NEAR(q.damping_ratio, 0.707, 0.0);
        CHECK_NEAR(q.rate_max_radps, 2.0 * DEG, 1e-15);
        CHECK_NEAR(q.pos_min_rad, -4.01 * DEG, 1e-15);
        CHECK_NEAR(q.pos_max_rad, 89.95 * DEG, 1e-15);
        owt_cfg_free(&c);
    }
    static const char bad_cfg[] = "pitch:\n  pos_min_deg: 10\n  pos_max_deg: 5\n";
    CHECK_OK(owt_cfg_parse(bad_cfg, sizeof bad_cfg - 1, "x.yaml", &c, &d));
    struct owt_pitch_params q2;
    CHECK(owt_pitch_params_from_cfg(owt_cfg_child(owt_cfg_root(c), "pitch"), &q2, &d) ==
          OWT_E_CONFIG);
    owt_cfg_free(&c);
    return CHECK_DONE();
}
