/* test_actuators.c: the actuators of the bus contract (docs/bus.md, issue 20) on the real
 * simulator of config/default.yaml:
 *  - the pitch actuator limits the rate to 2 deg/s whatever simulation.use_aero says (a
 *    100-deg command moves at the documented rate, then stops at pos_max 89.95 deg);
 *  - OWT_CMD_GEN_TORQUE_INTERNAL (GenTorqueCmd_Enable = 0) returns the generator torque to
 *    the simulator's own law within one step. */
#include "sim_fixture.h"

#define DEG (M_PI / 180.0)

static void pitch_rate(const char *const *sets)
{
    struct owt_sim *s = sim_fixture(sets, NULL);
    CHECK(s != NULL);
    if (!s)
        return;
    struct owt_sim_out o;
    CHECK_OK(owt_sim_output(s, &o));
    const double p0 = o.pitch_rad[0];
    struct owt_sim_cmd c;
    memset(&c, 0, sizeof c);
    c.flags = OWT_CMD_PITCH;
    c.pitch_cmd_rad[0] = c.pitch_cmd_rad[1] = c.pitch_cmd_rad[2] = 100 * DEG;
    double prev = p0, max_rate = 0;
    for (int k = 0; k < 500; k++) { /* 5 s */
        CHECK_OK(owt_sim_step(s, k == 0 ? &c : NULL, &o));
        double rate = (o.pitch_rad[0] - prev) / 0.01;
        if (rate > max_rate)
            max_rate = rate;
        prev = o.pitch_rad[0];
    }
    CHECK(max_rate <= 2.0 * DEG * (1 + 1e-9));
    CHECK(max_rate >= 2.0 * DEG * (1 - 1e-6)); /* it reaches the limit */
    /* after 5 s: at most 10 deg, at least 10 deg less the 2nd-order start-up (< 0.5 deg) */
    CHECK(o.pitch_rad[0] - p0 <= 10 * DEG + 1e-9);
    CHECK(o.pitch_rad[0] - p0 >= 9.5 * DEG);
    owt_sim_free(&s);
}

static void torque_internal(const char *const *sets, int aero)
{
    struct owt_sim *s = sim_fixture(sets, NULL), *ref = sim_fixture(sets, NULL);
    CHECK(s != NULL && ref != NULL);
    if (!s || !ref) {
        owt_sim_free(&s);
        owt_sim_free(&ref);
        return;
    }
    struct owt_sim_out o, r;
    struct owt_sim_cmd c;
    memset(&c, 0, sizeof c);
    c.flags = OWT_CMD_GEN_TORQUE;
    c.gen_torque_Nm = 40e6;
    CHECK_OK(owt_sim_step(s, &c, &o));
    CHECK_OK(owt_sim_step(ref, NULL, &r));
    CHECK_NEAR(o.gen_torque_Nm, 40e6, 0);
    c.flags = OWT_CMD_GEN_TORQUE_INTERNAL;
    CHECK_OK(owt_sim_step(s, &c, &o));
    CHECK_OK(owt_sim_step(ref, NULL, &r));
    CHECK(o.gen_torque_Nm != 40e6);
    CHECK_NEAR(o.gen_torque_Nm, r.gen_torque_Nm, 1e-6 * fabs(r.gen_torque_Nm) + 1e-9);
    if (aero)
        CHECK(r.gen_torque_Nm > 1e6); /* the law's torque at the rotor speed, not 0 */
    owt_sim_free(&s);
    owt_sim_free(&ref);
}

int main(void)
{
    static const char *const no_aero[] = {"simulation.use_aero=false", "simulation.duration_s=10",
                                          NULL};
    static const char *const aero[] = {"simulation.use_aero=true", "simulation.duration_s=10",
                                       NULL};
    pitch_rate(no_aero);
    torque_internal(no_aero, 0);
    torque_internal(aero, 1);
    return CHECK_DONE();
}
