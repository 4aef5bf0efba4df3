/* test_discon.c: the avrSWAP binding (owt/discon.h) against the test library
 * (tests/ctl/discon_test_lib.c): load errors, the status sequence 0/1/-1, the string-length
 * records, the records filled, the demands read (collective and per blade), the warning
 * (aviFAIL > 0) and failure (aviFAIL < 0) modes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "owt/discon.h"

#ifndef DISCON_TEST_LIB
#error "DISCON_TEST_LIB must name the test library"
#endif

static char dir[64];

static const char *write_infile(const char *name, const char *text)
{
    static char path[256];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f)
        return NULL;
    fputs(text, f);
    fclose(f);
    return path;
}

static void plant_in(struct owt_discon_in *in, double t_s, double w_radps, double pitch_rad)
{
    memset(in, 0, sizeof *in);
    in->t_s = t_s;
    in->rotor_speed_radps = in->gen_speed_radps = w_radps;
    for (int j = 0; j < 3; j++) {
        in->pitch_rad[j] = pitch_rad;
        in->root_moop_Nm[j] = 1e7 * (j + 1);
        in->root_mip_Nm[j] = -2e6 * (j + 1);
    }
    in->hub_wind_mps = 15;
    in->accel_fa_mps2 = 0.25;
    in->accel_ss_mps2 = -0.125;
    in->gen_torque_Nm = 3e7;
    in->power_mech_W = in->power_elec_W = 3e7 * w_radps;
    in->azimuth_rad = 1.5;
}

static void test_load_errors(void)
{
    struct owt_discon_params p;
    owt_discon_params_default(&p);
    struct owt_discon *h = NULL;
    struct owt_diag d = {0};
    CHECK(owt_discon_open("/nonexistent/libnone.so", "x.in", NULL, &p, &h, &d) == OWT_E_CONFIG);
    CHECK(h == NULL);
    CHECK(strstr(d.msg, "cannot load") != NULL);
    /* a shared object without DISCON: the C library */
    memset(&d, 0, sizeof d);
    CHECK(owt_discon_open("libc.so.6", "x.in", NULL, &p, &h, &d) ==
          OWT_E_CONFIG); /* bare name: ./ */
    p.dt_s = 0;
    CHECK(owt_discon_open(DISCON_TEST_LIB, "x.in", NULL, &p, &h, &d) == OWT_E_RANGE);
}

static void test_normal(void)
{
    const char *inf = write_infile("normal.in", "# test\nmode normal\nspeed_ref_radps 0.7394\n"
                                                "kp_s 0.5\nki 0.1\nyaw_rate_radps 0.002\n");
    CHECK(inf != NULL);
    struct owt_discon_params p;
    owt_discon_params_default(&p);
    p.dt_s = 0.05;
    p.individual_pitch = 0;
    struct owt_discon *h = NULL;
    struct owt_diag d = {0};
    CHECK_OK(owt_discon_open(DISCON_TEST_LIB, inf, "run1", &p, &h, &d));
    if (!h)
        return;
    struct owt_discon_in in;
    struct owt_discon_out out;
    plant_in(&in, 0, 0.7394 * 1.1, 0.2);
    CHECK_OK(owt_discon_step(h, &in, &out));
    CHECK_NEAR(owt_discon_record(h, 1), 0, 0); /* first call: status 0 */
    CHECK_NEAR(owt_discon_record(h, 3), 0.05, 1e-8);
    CHECK_NEAR(owt_discon_record(h, 50), (double)strlen(inf), 0);
    CHECK_NEAR(owt_discon_record(h, 51), 4, 0); /* "run1", no NUL */
    CHECK_NEAR(owt_discon_record(h, 49), OWT_DISCON_MSG_LEN, 0);
    CHECK_NEAR(owt_discon_record(h, 28), 0, 0);
    CHECK_NEAR(owt_discon_record(h, 27), 15, 0);
    CHECK_NEAR(owt_discon_record(h, 30), 1e7, 1);
    CHECK_NEAR(owt_discon_record(h, 32), 3e7, 2);
    CHECK_NEAR(owt_discon_record(h, 70), -4e6, 1);
    CHECK_NEAR(owt_discon_record(h, 53), 0.25, 0);
    CHECK_NEAR(owt_discon_record(h, 54), -0.125, 0);
    CHECK_NEAR(owt_discon_record(h, 60), 1.5, 0);
    CHECK_NEAR(owt_discon_record(h, 61), 3, 0);
    CHECK_NEAR(owt_discon_record(h, 0), 0, 0);
    CHECK_EQ_I64(out.fail, 0);
    CHECK_STR(out.msg, "");
    /* speed 10 % above the set point: pitch = 0.2 + ki e dt + kp e, torque = rated */
    const double ew = (float)(0.7394 * 1.1) - 0.7394;
    CHECK_NEAR(out.pitch_cmd_rad[0], (float)0.2 + 0.1 * ew * (float)0.05 + 0.5 * ew, 1e-6);
    CHECK_NEAR(out.pitch_cmd_rad[1], out.pitch_cmd_rad[0], 0);
    CHECK_NEAR(out.gen_torque_Nm, 3.1187e7, 4);
    CHECK_NEAR(out.yaw_rate_radps, 0.002, 1e-9);
    /* later calls: status 1, the integrator winds down toward the set point */
    double last = out.pitch_cmd_rad[0];
    for (int k = 1; k < 20; k++) {
        plant_in(&in, 0.05 * k, 0.7394 * 0.8, 0.2);
        CHECK_OK(owt_discon_step(h, &in, &out));
    }
    CHECK_NEAR(owt_discon_record(h, 1), 1, 0);
    CHECK(out.pitch_cmd_rad[0] < last);
    CHECK(out.gen_torque_Nm < 3.1187e7); /* k w^2 below rated */
    CHECK_NEAR(out.gen_torque_Nm, 7.38978e7 * pow((float)(0.7394 * 0.8), 2), 10);
    CHECK_EQ_U64(owt_discon_calls(h), 20);
    CHECK_OK(owt_discon_finish(h, &in, &out));
    CHECK_NEAR(owt_discon_record(h, 1), -1, 0);
    CHECK_EQ_U64(owt_discon_calls(h), 21);
    CHECK(owt_discon_step(h, &in, &out) == OWT_E_CONTROLLER); /* nothing after the last call */
    CHECK_OK(owt_discon_finish(h, &in, &out));                /* once only: a no-op */
    CHECK_EQ_U64(owt_discon_calls(h), 21);
    owt_discon_close(&h);
    CHECK(h == NULL);
    owt_discon_close(&h);
}

static void test_individual(void)
{
    const char *inf = write_infile("ipc.in", "individual 1\nblade_offset_rad 0.01\n");
    struct owt_discon_params p;
    owt_discon_params_default(&p);
    struct owt_discon *h = NULL;
    struct owt_diag d = {0};
    CHECK_OK(owt_discon_open(DISCON_TEST_LIB, inf, NULL, &p, &h, &d));
    if (!h)
        return;
    struct owt_discon_in in;
    struct owt_discon_out out;
    plant_in(&in, 0, 0.7394, 0.3);
    CHECK_OK(owt_discon_step(h, &in, &out));
    CHECK_NEAR(owt_discon_record(h, 28), 1, 0);
    CHECK_NEAR(owt_discon_record(h, 51), 3, 0); /* "owt" */
    CHECK_NEAR(out.pitch_cmd_rad[1] - out.pitch_cmd_rad[0], 0.01, 1e-6);
    CHECK_NEAR(out.pitch_cmd_rad[2] - out.pitch_cmd_rad[1], 0.01, 1e-6);
    CHECK_OK(owt_discon_finish(h, &in, &out));
    owt_discon_close(&h);
}

static void test_warn_and_fail(void)
{
    struct owt_discon_params p;
    owt_discon_params_default(&p);
    struct owt_discon *h = NULL;
    struct owt_diag d = {0};
    struct owt_discon_in in;
    struct owt_discon_out out;
    const char *inf = write_infile("warn.in", "mode warn\n");
    CHECK_OK(owt_discon_open(DISCON_TEST_LIB, inf, NULL, &p, &h, &d));
    if (h) {
        plant_in(&in, 0, 0.7, 0.1);
        CHECK_OK(owt_discon_step(h, &in, &out));
        CHECK_EQ_I64(out.fail, 1);
        CHECK_STR(out.msg, "discon_test: warning mode selected");
        CHECK(isfinite(out.pitch_cmd_rad[0]));
        CHECK_OK(owt_discon_step(h, &in, &out));
        CHECK_EQ_I64(out.fail, 0);
        CHECK_STR(out.msg, "");
        CHECK_OK(owt_discon_finish(h, &in, &out));
        owt_discon_close(&h);
    }
    inf = write_infile("fail.in", "mode fail\nfail_at_s 0.05\n");
    CHECK_OK(owt_discon_open(DISCON_TEST_LIB, inf, NULL, &p, &h, &d));
    if (h) {
        int rc = 0, k = 0;
        for (; k < 100 && rc == 0; k++) {
            plant_in(&in, 0.01 * k, 0.7, 0.1);
            rc = owt_discon_step(h, &in, &out);
        }
        CHECK(rc == OWT_E_CONTROLLER);
        CHECK_EQ_I64(k, 6); /* t = 0.05 s is the sixth call */
        CHECK(out.fail < 0);
        CHECK_STR(out.msg, "discon_test: deliberate failure at t = 0.050 s");
        CHECK(owt_discon_step(h, &in, &out) == OWT_E_CONTROLLER);
        CHECK_EQ_U64(owt_discon_calls(h), 6); /* no call after a failure */
        owt_discon_close(&h);
    }
    /* a missing parameter file: the library's own failure at status 0 */
    CHECK_OK(owt_discon_open(DISCON_TEST_LIB, "/nonexistent/x.in", NULL, &p, &h, &d));
    if (h) {
        plant_in(&in, 0, 0.7, 0.1);
        CHECK(owt_discon_step(h, &in, &out) == OWT_E_CONTROLLER);
        CHECK_STR(out.msg, "discon_test: cannot open the parameter file");
        owt_discon_close(&h);
    }
}

int main(void)
{
    snprintf(dir, sizeof dir, "/tmp/owt_discon_XXXXXX");
    if (!mkdtemp(dir)) {
        printf("cannot create a temporary directory\n");
        return 1;
    }
    test_load_errors();
    test_normal();
    test_individual();
    test_warn_and_fail();
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        printf("note: could not remove %s\n", dir);
    return CHECK_DONE();
}
