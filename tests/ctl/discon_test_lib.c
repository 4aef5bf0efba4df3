/* discon_test_lib.c: a small Bladed-interface controller library for the tests of the DISCON
 * host (owt/discon.h): a PI law of collective pitch on generator speed and a k w^2
 * generator torque limited to the rated torque, with deliberate failure and warning modes.
 * Built by CMake as a shared library (libdiscon_test.so) and loaded with dlopen like ROSCO.
 *
 * The parameter file (accINFILE) has lines "key value" ('#' starts a comment):
 *   mode normal | warn | fail  warn: aviFAIL = 1 with a message on the first call;
 *                              fail: aviFAIL = -1 with a message from fail_at_s on
 *   fail_at_s T, speed_ref_radps W, kp_s KP, ki KI, torque_k_Nms2 K, torque_max_Nm T,
 *   pitch_min_rad, pitch_max_rad, yaw_rate_radps (constant demand, record 48),
 *   individual 0|1 (1: per-blade demands 42..44 differ by blade_offset_rad, for the
 *   per-blade path of the host), blade_offset_rad.
 * It checks the host's side of the convention: records 50 and 51 equal the string lengths
 * without the NUL, record 49 is the message size, record 61 is 3; else aviFAIL = -1.
 * State is global (as in ROSCO): one instance per process. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(__GNUC__)
#define EXPORT __attribute__((visibility("default")))
#else
#define EXPORT
#endif

EXPORT void DISCON(float *avrSWAP, int *aviFAIL, char *accINFILE, char *avcOUTNAME, char *avcMSG);

static struct {
    int mode; /* 0 normal, 1 warn, 2 fail */
    double fail_at_s, speed_ref_radps, kp_s, ki, torque_k, torque_max_Nm;
    double pitch_min_rad, pitch_max_rad, yaw_rate_radps, blade_offset_rad;
    int individual;
    double integ_rad;
    int loaded;
} S;

static void set_msg(char *msg, size_t cap, const char *text)
{
    if (cap == 0)
        return;
    size_t n = strlen(text);
    if (n >= cap)
        n = cap - 1;
    memcpy(msg, text, n);
    msg[n] = 0;
}

static int read_infile(const char *path)
{
    S.mode = 0;
    S.fail_at_s = 0;
    S.speed_ref_radps = 0.7394;
    S.kp_s = 0.6;
    S.ki = 0.08;
    S.torque_k = 7.38978e7;
    S.torque_max_Nm = 3.1187e7;
    S.pitch_min_rad = -0.07;
    S.pitch_max_rad = 1.57;
    S.yaw_rate_radps = 0;
    S.individual = 0;
    S.blade_offset_rad = 0;
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    char line[256], key[64], val[64];
    while (fgets(line, sizeof line, f)) {
        char *h = strchr(line, '#');
        if (h)
            *h = 0;
        if (sscanf(line, "%63s %63s", key, val) != 2)
            continue;
        double x = atof(val);
        if (!strcmp(key, "mode"))
            S.mode = !strcmp(val, "warn") ? 1 : !strcmp(val, "fail") ? 2 : 0;
        else if (!strcmp(key, "fail_at_s"))
            S.fail_at_s = x;
        else if (!strcmp(key, "speed_ref_radps"))
            S.speed_ref_radps = x;
        else if (!strcmp(key, "kp_s"))
            S.kp_s = x;
        else if (!strcmp(key, "ki"))
            S.ki = x;
        else if (!strcmp(key, "torque_k_Nms2"))
            S.torque_k = x;
        else if (!strcmp(key, "torque_max_Nm"))
            S.torque_max_Nm = x;
        else if (!strcmp(key, "pitch_min_rad"))
            S.pitch_min_rad = x;
        else if (!strcmp(key, "pitch_max_rad"))
            S.pitch_max_rad = x;
        else if (!strcmp(key, "yaw_rate_radps"))
            S.yaw_rate_radps = x;
        else if (!strcmp(key, "individual"))
            S.individual = atoi(val);
        else if (!strcmp(key, "blade_offset_rad"))
            S.blade_offset_rad = x;
        else {
            fclose(f);
            return -2;
        }
    }
    fclose(f);
    return 0;
}

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

EXPORT void DISCON(float *avrSWAP, int *aviFAIL, char *accINFILE, char *avcOUTNAME, char *avcMSG)
{
    const int status = (int)lrintf(avrSWAP[0]);
    const double t = avrSWAP[1], dt = avrSWAP[2];
    const size_t msg_cap = (size_t)lrintf(avrSWAP[48]);
    *aviFAIL = 0;
    if ((size_t)lrintf(avrSWAP[49]) != strlen(accINFILE) ||
        (size_t)lrintf(avrSWAP[50]) != strlen(avcOUTNAME) || msg_cap < 64 ||
        lrintf(avrSWAP[60]) != 3) {
        *aviFAIL = -1;
        set_msg(avcMSG, msg_cap, "discon_test: records 49/50/51/61 do not follow the convention");
        return;
    }
    if (status == 0) {
        if (S.loaded) {
            *aviFAIL = -1;
            set_msg(avcMSG, msg_cap, "discon_test: already initialised in this process");
            return;
        }
        int rc = read_infile(accINFILE);
        if (rc) {
            *aviFAIL = -1;
            set_msg(avcMSG, msg_cap,
                    rc == -1 ? "discon_test: cannot open the parameter file"
                             : "discon_test: unknown key in the parameter file");
            return;
        }
        S.loaded = 1;
        /* bumpless: the integrator starts at the measured collective pitch */
        S.integ_rad = clampd((avrSWAP[3] + avrSWAP[32] + avrSWAP[33]) / 3.0, S.pitch_min_rad,
                             S.pitch_max_rad);
        if (S.mode == 1) {
            *aviFAIL = 1;
            set_msg(avcMSG, msg_cap, "discon_test: warning mode selected");
        }
    }
    if (status < 0) {
        S.loaded = 0;
        return; /* the last call: nothing to compute */
    }
    if (S.mode == 2 && t >= S.fail_at_s - 1e-9) {
        char m[128];
        snprintf(m, sizeof m, "discon_test: deliberate failure at t = %.3f s", t);
        *aviFAIL = -1;
        set_msg(avcMSG, msg_cap, m);
        S.loaded = 0; /* the host stops here: no last call */
        return;
    }
    const double w_gen = avrSWAP[19];
    const double e = w_gen - S.speed_ref_radps;
    S.integ_rad = clampd(S.integ_rad + S.ki * e * dt, S.pitch_min_rad, S.pitch_max_rad);
    const double pitch = clampd(S.integ_rad + S.kp_s * e, S.pitch_min_rad, S.pitch_max_rad);
    const double tq = clampd(S.torque_k * w_gen * w_gen, 0, S.torque_max_Nm);
    for (int j = 0; j < 3; j++)
        avrSWAP[41 + j] = (float)(pitch + (S.individual ? (j - 1) * S.blade_offset_rad : 0));
    avrSWAP[44] = (float)pitch;
    avrSWAP[46] = (float)tq;
    avrSWAP[47] = (float)S.yaw_rate_radps;
}
