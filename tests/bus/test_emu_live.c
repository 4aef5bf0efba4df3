/* test_emu_live.c: the default `owt-hil run` turbine is live (issue 20): config/default.yaml
 * with config/bus.yaml's turbine_set, the shipped matrix and mapping, in lock-step on the
 * loopback backend with a controller played here (E2E-protected frames, one SYNC a step):
 *  - a damper force command of 20 kN (F = +20 kN sign(nacelle FA velocity) on the damper
 *    mass, its reaction -F on the nacelle opposing the motion) changes the nacelle fore-aft
 *    acceleration RMS over 120 s against the same run without it;
 *  - a 100-deg pitch command moves PitchAct at the rate docs/icd.md states (section 6:
 *    "rate limit R °/s");
 *  - GenTorqueCmd Enable = 1 applies its torque (Rotor_GenTorque) at the next answer, and
 *    Enable = 0 returns to the internal law within one step: the answer to that SYNC carries
 *    the torque of the same run without any torque command. */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "owt/bus.h"
#include "owt/cfg.h"
#include "owt/dbc.h"
#include "owt/e2e.h"
#include "owt/emu.h"
#include "owt/simulator.h"

struct live {
    struct owt_cfg *turbine, *bus, *map;
    struct owt_dbc *db;
    struct owt_sim *sim;
    struct owt_plant pl;
    struct owt_bus *emu_bus, *peer;
    struct owt_emu *e;
    uint8_t ctr[4];
    double nac_vel_fa_mps, nac_acc_fa_mps2, pitch_deg, gen_torque_Nm;
};

static int live_open(struct live *L)
{
    memset(L, 0, sizeof *L);
    char path[1024], msg[1200];
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc =
        owt_cfg_load(check_source_path(path, sizeof path, "config/default.yaml"), &L->turbine, &d);
    if (!rc)
        rc = owt_cfg_load(check_source_path(path, sizeof path, "config/bus.yaml"), &L->bus, &d);
    const struct owt_cfg_node *ts = rc ? NULL : owt_cfg_child(owt_cfg_root(L->bus), "turbine_set");
    CHECK(ts != NULL && owt_cfg_len(ts) > 0);
    for (size_t i = 0; !rc && ts && i < owt_cfg_len(ts); i++)
        rc = owt_cfg_set(L->turbine, owt_cfg_scalar(owt_cfg_item(ts, i)), &d);
    if (!rc)
        rc = owt_sim_create(owt_cfg_root(L->turbine), NULL, &L->sim, &d);
    if (!rc)
        rc = owt_dbc_load(check_source_path(path, sizeof path, "can/owt.dbc"), &L->db, &d);
    if (!rc)
        rc = owt_cfg_load(check_source_path(path, sizeof path, "config/busmap.yaml"), &L->map, &d);
    struct owt_bus_opts o = {.fd = 1, .queue_len = 4096};
    if (!rc)
        rc = owt_bus_loop_pair(&o, &L->emu_bus, &L->peer);
    if (rc) {
        fprintf(stderr, "live_open: %s\n",
                d.msg[0] ? owt_diag_format(&d, msg, sizeof msg) : owt_strerror(rc));
        return rc;
    }
    owt_sim_plant(L->sim, &L->pl);
    struct owt_emu_setup s = {
        .dbc = L->db, .busmap = owt_cfg_root(L->map), .bus = L->emu_bus, .plant = &L->pl};
    owt_emu_params_default(&s.params);
    s.params.mode = OWT_EMU_LOCKSTEP;
    s.params.period_s = L->pl.dt_s;
    s.params.lock_memory = 0;
    rc = owt_emu_create(&s, &L->e, &d);
    if (rc)
        fprintf(stderr, "emu: %s\n", owt_diag_format(&d, msg, sizeof msg));
    return rc;
}

static void live_close(struct live *L)
{
    owt_emu_free(&L->e);
    owt_bus_close(&L->emu_bus);
    owt_bus_close(&L->peer);
    owt_sim_free(&L->sim);
    owt_cfg_free(&L->map);
    owt_dbc_free(&L->db);
    owt_cfg_free(&L->bus);
    owt_cfg_free(&L->turbine);
}

static void send_msg(struct live *L, const char *name, int slot, const char *const *sig,
                     const double *val, int n)
{
    const struct owt_dbc_message *m = owt_dbc_find_message(L->db, name);
    struct frame f;
    memset(&f, 0, sizeof f);
    f.id = m->id;
    f.len = m->size_B;
    for (int i = 0; i < n; i++)
        CHECK(owt_dbc_encode(owt_dbc_find_signal(m, sig[i]), f.data, f.len, val[i], NULL) >= 0);
    struct owt_e2e_layout lo;
    CHECK_OK(owt_e2e_layout(m, &lo));
    owt_e2e_protect(&lo, f.data, L->ctr[slot]++ & 15);
    CHECK_OK(owt_bus_send(L->peer, &f));
}

static double get(struct live *L, const struct frame *f, const char *sig)
{
    const struct owt_dbc_message *m = owt_dbc_find_id(L->db, f->id);
    double v = NAN;
    owt_dbc_decode(m, owt_dbc_find_signal(m, sig), f->data, f->len, &v);
    return v;
}

/* One lock-step step: the commands, SYNC k, the answer read back. */
static void step(struct live *L, uint32_t k)
{
    static const char *const sy[] = {"SYNC_Seq"};
    double seq = (double)(k & 0xFFFF);
    send_msg(L, "SYNC", 0, sy, &seq, 1);
    int n = 0;
    CHECK_OK(owt_emu_lockstep_poll(L->e, &n));
    CHECK_EQ_I64(n, 1);
    struct frame f;
    while (owt_bus_recv(L->peer, &f) == 0) {
        if (f.id == 0x204)
            L->nac_vel_fa_mps = get(L, &f, "NacVel_FA");
        else if (f.id == 0x200)
            L->nac_acc_fa_mps2 = get(L, &f, "NacAccel_FA");
        else if (f.id == 0x206)
            L->pitch_deg = get(L, &f, "PitchAct_B1");
        else if (f.id == 0x205)
            L->gen_torque_Nm = get(L, &f, "Rotor_GenTorque");
    }
}

/* 120 s; force_N 0: no damper command at all. Returns the FA acceleration RMS of 20..120 s. */
static double damper_run(double force_N)
{
    struct live L;
    CHECK_OK(live_open(&L));
    if (!L.e) {
        live_close(&L);
        return NAN;
    }
    static const char *const dc[] = {"DamperCmd_Mode", "DamperCmd_Force_FA", "DamperCmd_Force_SS"};
    static const char *const hb[] = {"CtlHeartbeat_State"};
    double sum = 0, sum2 = 0;
    long n = 0;
    for (uint32_t k = 0; k < 12000; k++) {
        double v[3] = {1, force_N * (L.nac_vel_fa_mps >= 0 ? 1.0 : -1.0), 0};
        send_msg(&L, "DamperCmd", 1, dc, v, 3);
        if (k % 10 == 0) {
            double st = 1;
            send_msg(&L, "CtlHeartbeat", 2, hb, &st, 1);
        }
        step(&L, k);
        if (k >= 2000) {
            sum += L.nac_acc_fa_mps2;
            sum2 += L.nac_acc_fa_mps2 * L.nac_acc_fa_mps2;
            n++;
        }
    }
    CHECK_EQ_U64(owt_emu_counters(L.e)->watchdog_trips, 0);
    live_close(&L);
    double mean = sum / (double)n;
    return sqrt(sum2 / (double)n - mean * mean);
}

/* The number after `key` in docs/icd.md (the generated interface control document). */
static double icd_number(const char *key)
{
    char path[1024];
    FILE *f = fopen(check_source_path(path, sizeof path, "docs/icd.md"), "r");
    CHECK(f != NULL);
    if (!f)
        return NAN;
    static char text[1 << 16];
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = 0;
    const char *p = strstr(text, key);
    CHECK(p != NULL);
    return p ? strtod(p + strlen(key), NULL) : NAN;
}

static void pitch_rate(void)
{
    const double rate_degps = icd_number("rate limit "); /* section 6, the pitch actuator */
    CHECK(rate_degps > 0);
    struct live L;
    CHECK_OK(live_open(&L));
    if (!L.e) {
        live_close(&L);
        return;
    }
    static const char *const pc[] = {"PitchCmd_Mode", "PitchCmd_B1"};
    step(&L, 0);
    double p0 = L.pitch_deg, prev = p0, max_rate = 0, p1 = NAN;
    for (uint32_t k = 1; k <= 500; k++) { /* 5 s */
        double v[2] = {0, 100.0};
        send_msg(&L, "PitchCmd", 1, pc, v, 2);
        step(&L, k);
        double r = (L.pitch_deg - prev) / 0.01;
        max_rate = r > max_rate ? r : max_rate;
        prev = L.pitch_deg;
        if (k == 100)
            p1 = L.pitch_deg;
    }
    double mean_rate = (L.pitch_deg - p1) / 4.0;
    printf("pitch: %.3f -> %.3f deg in 5 s, %.4f deg/s over 1..5 s, max %.4f deg/s (ICD: %g)\n", p0,
           L.pitch_deg, mean_rate, max_rate, rate_degps);
    CHECK(max_rate <= rate_degps + 0.2 + 1e-9); /* plus one LSB (0.002 deg) per 10 ms */
    CHECK_REL(mean_rate, rate_degps, 0.01);
    CHECK(L.pitch_deg - p0 <= 5 * rate_degps + 0.01);
    live_close(&L);
}

/* 20 steps; torque_from/until: Enable = 1 with 40 MN.m on those steps, Enable = 0 on the one
 * after (none: no torque command). The Rotor_GenTorque of every answer into out[]. */
static void torque_run(uint32_t torque_from, uint32_t torque_until, double *out)
{
    for (int k = 0; k < 20; k++) /* NaN when the emulator does not start */
        out[k] = NAN;
    struct live L;
    CHECK_OK(live_open(&L));
    if (!L.e) {
        live_close(&L);
        return;
    }
    static const char *const gc[] = {"GenTorqueCmd_Enable", "GenTorqueCmd_Torque"};
    for (uint32_t k = 0; k < 20; k++) {
        if (k >= torque_from && k <= torque_until + 1) {
            double v[2] = {k <= torque_until ? 1 : 0, 40e6};
            send_msg(&L, "GenTorqueCmd", 1, gc, v, 2);
        }
        step(&L, k);
        out[k] = L.gen_torque_Nm;
    }
    live_close(&L);
}

static void torque_internal(void)
{
    double law[20], cmd[20];
    torque_run(100, 0, law); /* no torque command: the internal law throughout */
    torque_run(5, 9, cmd);   /* 40 MN.m on steps 5..9, Enable = 0 at step 10 */
    printf("Rotor_GenTorque: internal law %.0f N.m at step 10; commanded run: %.0f at step 9, "
           "%.0f at step 10\n",
           law[10], cmd[9], cmd[10]);
    CHECK(fabs(law[9] - 40e6) > 1e6); /* the command is distinguishable from the law */
    for (int k = 5; k <= 9; k++)
        CHECK_NEAR(cmd[k], 40e6, 500); /* applied from the answer to its own SYNC */
    for (int k = 10; k < 20; k++)      /* Enable = 0: the law again at once */
        CHECK_NEAR(cmd[k], law[k], 1e-9);
    for (int k = 0; k < 5; k++)
        CHECK_NEAR(cmd[k], law[k], 1e-9);
}

int main(void)
{
    pitch_rate();
    torque_internal();
    double off = damper_run(0), on = damper_run(20e3);
    printf("nacelle FA acceleration RMS 20..120 s: without damper command %.6g m/s^2, with "
           "20 kN %.6g m/s^2 (%+.2f %%)\n",
           off, on, 100 * (on - off) / off);
    CHECK(isfinite(off) && isfinite(on) && off > 0);
    CHECK(fabs(on - off) > 0.01 * off);
    return CHECK_DONE();
}
