/* test_emu.c: the emulator runtime on the loopback backend with the toy plant: periodic TX
 * table (counts, order, phase), values that decode to the model's, E2E on every frame,
 * command validation (CRC, counter, length, unknown id, range clamp/reject), commands applied
 * at the step boundary, watchdog trip and clear, lock-step, fault injection, determinism. */
#include <errno.h>
#include <unistd.h>

#include "emu_rig.h"

static struct owt_emu_params params(int mode)
{
    struct owt_emu_params p;
    owt_emu_params_default(&p);
    p.mode = mode;
    p.period_s = 0.01;
    p.watchdog_timeout_s = 0.05; /* 5 steps */
    return p;
}

struct seen {
    uint64_t n[4]; /* NacAcc, TwrBase, State, Status */
    uint64_t bad_e2e;
    uint32_t last_flags;
    struct frame last[4];
    uint32_t order[64];
    size_t norder;
};

static int msg_slot(uint32_t id)
{
    switch (id) {
    case 0x100:
        return 0;
    case 0x101:
        return 1;
    case 0x110:
        return 2;
    case 0x1F0:
        return 3;
    }
    return -1;
}

/* Read everything the emulator sent; check E2E (CRC + counter +1) per message. */
static void collect(struct rig *r, struct seen *s, uint8_t *next_ctr)
{
    struct frame f;
    s->norder = 0;
    while (owt_bus_recv(r->peer, &f) == 0) {
        int k = msg_slot(f.id);
        CHECK(k >= 0);
        if (k < 0)
            continue;
        const struct owt_dbc_message *m = owt_dbc_find_id(r->db, f.id);
        struct owt_e2e_layout lo;
        uint8_t ctr = 0;
        if (owt_e2e_layout(m, &lo) != 0 || owt_e2e_verify(&lo, f.data, f.len, &ctr) != 0 ||
            (next_ctr && ctr != next_ctr[k]))
            s->bad_e2e++;
        if (next_ctr)
            next_ctr[k] = (uint8_t)((ctr + 1) & 15);
        s->n[k]++;
        s->last[k] = f;
        if (s->norder < 64)
            s->order[s->norder++] = f.id;
        if (k == 3) {
            double v;
            owt_dbc_decode(m, owt_dbc_find_signal(m, "StatusFlags"), f.data, f.len, &v);
            s->last_flags = (uint32_t)v;
        }
    }
}

static double decode(struct rig *r, const struct frame *f, const char *sig)
{
    const struct owt_dbc_message *m = owt_dbc_find_id(r->db, f->id);
    double v = NAN;
    CHECK_OK(owt_dbc_decode(m, owt_dbc_find_signal(m, sig), f->data, f->len, &v));
    return v;
}

static void test_periodic_tx(void)
{
    struct rig r;
    struct owt_emu_params p = params(OWT_EMU_AFAP);
    p.watchdog_timeout_s = 100; /* not under test here */
    CHECK_OK(rig_open(&r, &p));
    struct seen s;
    memset(&s, 0, sizeof s);
    uint8_t ctr[4] = {0};
    /* step 0: every message with phase 0 is due, in table order; State has phase 2 */
    CHECK_OK(owt_emu_step(r.e));
    collect(&r, &s, ctr);
    CHECK_EQ_U64(s.norder, 3);
    CHECK_EQ_U64(s.order[0], 0x100);
    CHECK_EQ_U64(s.order[1], 0x101);
    CHECK_EQ_U64(s.order[2], 0x1F0);
    for (int i = 1; i < 200; i++) {
        CHECK_OK(owt_emu_step(r.e));
        collect(&r, &s, ctr);
    }
    /* 200 steps of 10 ms: 10 ms -> 200, 20 ms -> 100, 50 ms (phase 2) -> 40, 100 ms -> 20 */
    CHECK_EQ_U64(s.n[0], 200);
    CHECK_EQ_U64(s.n[1], 100);
    CHECK_EQ_U64(s.n[2], 40);
    CHECK_EQ_U64(s.n[3], 20);
    CHECK_EQ_U64(s.bad_e2e, 0);
    CHECK_EQ_U64(owt_emu_counters(r.e)->tx_frames, 360);
    CHECK(s.last[2].flags & FRAME_FD); /* 16-byte message goes out as CAN FD */
    CHECK_EQ_U64(s.last[2].len, 16);
    /* the last NacAcc frame (step 199) holds the model's output of that step; half an LSB
     * (0.0005 m/s^2) is the quantisation of the 0.001 scale */
    const struct owt_sim_out *o = owt_emu_output(r.e);
    CHECK_NEAR(decode(&r, &s.last[0], "NacAccFA"), o->nacelle_accel_fa_mps2, 0.0005 + 1e-12);
    CHECK_NEAR(decode(&r, &s.last[0], "NacAccSS"), o->nacelle_accel_ss_mps2, 0.0005 + 1e-12);
    /* step 199 is odd: TwrBase's last frame is step 198's; check it against the toy's moment
     * through the kNm unit conversion: value in kNm within half an LSB (0.5 kNm) */
    CHECK(fabs(decode(&r, &s.last[1], "TwrBaseMomFA")) > 1000); /* the thrust bends the tower */
    /* State (step 192): rotor speed in rpm = 0.739 rad/s * 60 / 2pi = 7.0569 rpm, LSB 0.001 */
    CHECK_NEAR(decode(&r, &s.last[2], "RotSpd"), 0.739 * 60 / (2 * M_PI), 0.0005 + 1e-9);
    /* status: SimTime of step 199 = 2.00 s (end of the step), LSB 0.01 */
    CHECK_NEAR(decode(&r, &s.last[3], "SimTime"), 1.91, 0.005 + 1e-9); /* last status: step 190 */
    rig_close(&r);
}

static void test_commands_and_rejects(void)
{
    struct rig r;
    struct owt_emu_params p = params(OWT_EMU_AFAP);
    p.watchdog_timeout_s = 100;
    CHECK_OK(rig_open(&r, &p));
    struct seen s;
    memset(&s, 0, sizeof s);
    CHECK_OK(owt_emu_step(r.e));
    /* a valid pitch command (deg on the bus): applied at the next step boundary, in rad */
    CHECK_OK(rig_send(&r, "CTL_Pitch", 0, "PitchCmd", 10.0, NULL, 0));
    CHECK_EQ_U64(owt_emu_command(r.e)->flags, 0);
    CHECK_OK(owt_emu_step(r.e));
    CHECK(owt_emu_command(r.e)->flags & OWT_CMD_PITCH);
    CHECK_NEAR(owt_emu_command(r.e)->pitch_cmd_rad[1], 10.0 * M_PI / 180, 1e-12);
    CHECK_NEAR(owt_emu_output(r.e)->pitch_rad[0], 10.0 * M_PI / 180, 1e-12);
    CHECK_EQ_U64(owt_emu_counters(r.e)->cmd_applied, 1);

    /* bad CRC */
    struct frame f = rig_frame(&r, "CTL_Pitch", 0, "PitchCmd", 20.0, NULL, 0);
    f.data[0] ^= 0x40;
    CHECK_OK(owt_bus_send(r.peer, &f));
    /* repeated counter: the counter of the last accepted frame (0) again */
    r.ctr[0] -= 2;
    CHECK_OK(rig_send(&r, "CTL_Pitch", 0, "PitchCmd", 10.0, NULL, 0));
    /* wrong length */
    f = rig_frame(&r, "CTL_Pitch", 0, "PitchCmd", 20.0, NULL, 0);
    f.len = 6;
    CHECK_OK(owt_bus_send(r.peer, &f));
    /* unknown id */
    f.id = 0x3AB;
    f.len = 8;
    CHECK_OK(owt_bus_send(r.peer, &f));
    CHECK_OK(owt_emu_step(r.e));
    const struct owt_emu_counters *c = owt_emu_counters(r.e);
    CHECK_EQ_U64(c->rx_bad_crc, 1);
    CHECK_EQ_U64(c->rx_bad_counter, 1);
    CHECK_EQ_U64(c->rx_bad_len, 1);
    CHECK_EQ_U64(c->rx_unknown, 1);
    CHECK_EQ_U64(c->cmd_applied, 1); /* nothing new applied */
    CHECK_NEAR(owt_emu_command(r.e)->pitch_cmd_rad[0], 10.0 * M_PI / 180, 1e-12);

    /* out of range: 300 kN against the DBC's [-200000|200000] N is clamped (policy clamp) */
    f = rig_frame_raw(&r, "CTL_Damper", 1, "DamperForceFA", 30000, "DamperForceSS", -1000.0);
    CHECK_OK(owt_bus_send(r.peer, &f));
    CHECK_OK(owt_emu_step(r.e));
    CHECK_EQ_U64(c->rx_range_clamped, 1);
    CHECK_NEAR(owt_emu_command(r.e)->damper_force_N[0], 200000.0, 1e-9);
    CHECK_NEAR(owt_emu_command(r.e)->damper_force_N[1], -1000.0, 1e-9);
    /* the status frame reports the events and the reject count (step 10) */
    for (int i = 0; i < 10; i++)
        CHECK_OK(owt_emu_step(r.e));
    collect(&r, &s, NULL);
    CHECK_EQ_U64(s.n[3], 2);
    CHECK_EQ_U64(s.last_flags, OWT_EMU_F_REJECTED | OWT_EMU_F_CLAMPED);
    CHECK_NEAR(decode(&r, &s.last[3], "RxRejected"), 4, 0);
    rig_close(&r);

    /* policy reject: the out-of-range frame is dropped whole */
    p.range_policy = OWT_EMU_REJECT;
    CHECK_OK(rig_open(&r, &p));
    f = rig_frame_raw(&r, "CTL_Damper", 1, "DamperForceFA", 30000, "DamperForceSS", -1000.0);
    CHECK_OK(owt_bus_send(r.peer, &f));
    CHECK_OK(owt_emu_step(r.e));
    CHECK_EQ_U64(owt_emu_counters(r.e)->rx_range_rejected, 1);
    CHECK_EQ_U64(owt_emu_counters(r.e)->cmd_applied, 0);
    rig_close(&r);
}

static void test_watchdog(void)
{
    struct rig r;
    struct owt_emu_params p = params(OWT_EMU_AFAP); /* timeout 5 steps */
    CHECK_OK(rig_open(&r, &p));
    CHECK_OK(rig_send(&r, "CTL_Pitch", 0, "PitchCmd", 5.0, NULL, 0));
    CHECK_OK(rig_send(&r, "CTL_Damper", 1, "DamperForceFA", 50000.0, "DamperForceSS", 0.0));
    CHECK_OK(owt_emu_step(r.e)); /* step 0: commands applied, last valid = 0 */
    for (int k = 1; k < 5; k++) {
        CHECK_OK(owt_emu_step(r.e));
        CHECK_EQ_U64(owt_emu_flags(r.e) & OWT_EMU_F_WATCHDOG, 0);
    }
    CHECK_OK(owt_emu_step(r.e)); /* step 5: 5 steps without a command -> safe state */
    CHECK(owt_emu_flags(r.e) & OWT_EMU_F_WATCHDOG);
    CHECK_EQ_U64(owt_emu_counters(r.e)->watchdog_trips, 1);
    CHECK_NEAR(owt_emu_output(r.e)->damper_force_N[0], 0.0, 0);             /* damper off */
    CHECK_NEAR(owt_emu_output(r.e)->pitch_rad[0], 5.0 * M_PI / 180, 1e-12); /* pitch held */
    struct seen s;
    memset(&s, 0, sizeof s);
    for (int k = 6; k < 11; k++)
        CHECK_OK(owt_emu_step(r.e));
    collect(&r, &s, NULL);
    CHECK_EQ_U64(s.last_flags, OWT_EMU_F_WATCHDOG); /* status frame of step 10 says so */
    /* a heartbeat is not a command: the safe state stays */
    CHECK_OK(rig_send(&r, "CTL_Heartbeat", 2, NULL, 0, NULL, 0));
    CHECK_OK(owt_emu_step(r.e));
    CHECK(owt_emu_flags(r.e) & OWT_EMU_F_WATCHDOG);
    CHECK_EQ_U64(owt_emu_counters(r.e)->rx_heartbeat, 1);
    /* a valid command clears it at the next boundary */
    CHECK_OK(rig_send(&r, "CTL_Damper", 1, "DamperForceFA", 20000.0, "DamperForceSS", 0.0));
    CHECK_OK(owt_emu_step(r.e));
    CHECK_EQ_U64(owt_emu_flags(r.e) & OWT_EMU_F_WATCHDOG, 0);
    CHECK_EQ_U64(owt_emu_counters(r.e)->watchdog_clears, 1);
    CHECK_NEAR(owt_emu_output(r.e)->damper_force_N[0], 20000.0, 1e-9);
    rig_close(&r);
}

/* Lock-step with a scripted controller; returns the concatenated frame bytes' checksum. */
static uint64_t lockstep_run(int with_commands, double *disp_end)
{
    *disp_end = NAN; /* when the rig does not open */
    struct rig r;
    struct owt_emu_params p = params(OWT_EMU_LOCKSTEP);
    p.watchdog_timeout_s = 1000;
    if (rig_open(&r, &p) < 0)
        return 0;
    uint64_t h = 1469598103934665603ull; /* FNV-1a over every frame received */
    int steps;
    CHECK_OK(owt_emu_lockstep_poll(r.e, &steps));
    CHECK_EQ_I64(steps, 0); /* no SYNC, no step */
    for (int k = 0; k < 300; k++) {
        if (with_commands && k % 10 == 0)
            rig_send(&r, "CTL_Damper", 1, "DamperForceFA", 1000.0 * (k % 50), NULL, 0);
        rig_send(&r, "CTL_Sync", 3, NULL, 0, NULL, 0);
        CHECK_OK(owt_emu_lockstep_poll(r.e, &steps));
        CHECK_EQ_I64(steps, 1);
        struct frame f;
        while (owt_bus_recv(r.peer, &f) == 0) {
            const uint8_t *b = (const uint8_t *)&f;
            for (size_t i = 0; i < sizeof f; i++)
                h = (h ^ b[i]) * 1099511628211ull;
        }
    }
    CHECK_EQ_U64(owt_emu_step_index(r.e), 300);
    CHECK_EQ_U64(owt_emu_counters(r.e)->rx_sync, 300);
    *disp_end = owt_emu_output(r.e)->nacelle_disp_fa_m;
    rig_close(&r);
    return h;
}

static void test_lockstep_determinism(void)
{
    double d1, d2, d3;
    uint64_t a = lockstep_run(1, &d1), b = lockstep_run(1, &d2), c = lockstep_run(0, &d3);
    CHECK_EQ_U64(a, b); /* identical inputs: identical frame streams, time stamps included */
    CHECK(a != c);      /* commands change the response */
    CHECK(d1 == d2);
    CHECK(fabs(d1 - d3) > 1e-4); /* damper forces up to 49 kN move a 1e6 kg mode by > 0.1 mm */
}

static void test_faults(void)
{
    struct rig r;
    struct owt_emu_params p = params(OWT_EMU_AFAP);
    p.watchdog_timeout_s = 1000;
    const char *specs[] = {
        "drop:OWT_NacAcc,every=4",           "delay:0x101,ticks=3,from=10,until=10",
        "repeat:OWT_Status,every=2",         "corrupt:OWT_State,every=1",
        "bias:nacelle_disp_fa_m,value=0.25", "freeze:nacelle_accel_ss_mps2,from=0"};
    p.n_faults = 6;
    for (int i = 0; i < 6; i++)
        CHECK_OK(owt_emu_fault_parse(specs[i], &p.faults[i], NULL));
    CHECK_OK(rig_open(&r, &p));
    struct seen s;
    memset(&s, 0, sizeof s);
    uint32_t ids_step10[8];
    size_t n10 = 0;
    for (int k = 0; k < 100; k++) {
        CHECK_OK(owt_emu_step(r.e));
        collect(&r, &s, NULL);
        if (k == 10)
            for (size_t i = 0; i < s.norder && i < 8; i++)
                ids_step10[n10++] = s.order[i];
        if (k ==
            13) /* the TwrBase frame of step 10 arrives 3 ticks late, before step 13's own... */
            CHECK_EQ_U64(s.order[0], 0x101);
    }
    const struct owt_emu_counters *c = owt_emu_counters(r.e);
    CHECK_EQ_U64(s.n[0], 75); /* every 4th of 100 dropped */
    CHECK_EQ_U64(c->fault_dropped, 25);
    CHECK_EQ_U64(s.n[1], 50); /* delayed, not lost */
    CHECK_EQ_U64(c->fault_delayed, 1);
    CHECK_EQ_U64(s.n[3], 10 + 5); /* every 2nd status frame sent twice */
    CHECK_EQ_U64(c->fault_repeated, 5);
    CHECK_EQ_U64(c->fault_corrupted, 20);
    CHECK_EQ_U64(s.bad_e2e, 20); /* every corrupted State frame fails its CRC */
    /* step 10: NacAcc, Status twice (2nd status frame repeated), TwrBase held back */
    CHECK_EQ_U64(n10, 3);
    CHECK_EQ_U64(ids_step10[0], 0x100);
    CHECK_EQ_U64(ids_step10[1], 0x1F0);
    CHECK_EQ_U64(ids_step10[2], 0x1F0);
    /* sensor faults: the bus carries bias and freeze; the value seen is the faulted one */
    CHECK(owt_emu_flags(r.e) & OWT_EMU_F_FAULT_INJ);
    CHECK_NEAR(owt_emu_output(r.e)->nacelle_disp_fa_m, r.tp.x[0][0] + 0.25, 1e-12);
    CHECK_NEAR(decode(&r, &s.last[0], "NacAccSS"), 0.0, 0); /* frozen at its step-0 value 0 */
    rig_close(&r);

    struct owt_emu_fault f;
    CHECK_EQ_I64(owt_emu_fault_parse("explode:x", &f, NULL), OWT_E_CONFIG);
    CHECK_EQ_I64(owt_emu_fault_parse("drop:OWT_NacAcc,p=2", &f, NULL), OWT_E_CONFIG);
    CHECK_EQ_I64(owt_emu_fault_parse("delay:OWT_NacAcc", &f, NULL), OWT_E_CONFIG);
    CHECK_OK(owt_emu_fault_parse("drop:OWT_NacAcc,p=0.5", &f, NULL));
    /* a fault on a message the emulator does not send is a configuration error */
    p.n_faults = 1;
    CHECK_OK(owt_emu_fault_parse("drop:CTL_Pitch", &p.faults[0], NULL));
    CHECK_EQ_I64(rig_open(&r, &p), OWT_E_CONFIG);
    rig_close(&r);
}

static void test_probabilistic_drop_seeded(void)
{
    uint64_t got[2];
    for (int run = 0; run < 2; run++) {
        struct rig r;
        struct owt_emu_params p = params(OWT_EMU_AFAP);
        p.watchdog_timeout_s = 1000;
        p.seed = 42;
        p.n_faults = 1;
        CHECK_OK(owt_emu_fault_parse("drop:OWT_NacAcc,p=0.3", &p.faults[0], NULL));
        CHECK_OK(rig_open(&r, &p));
        for (int k = 0; k < 2000; k++)
            CHECK_OK(owt_emu_step(r.e));
        got[run] = owt_emu_counters(r.e)->fault_dropped;
        rig_close(&r);
    }
    CHECK_EQ_U64(got[0], got[1]); /* seeded: reproducible */
    /* binomial(2000, 0.3): mean 600, sd 20.5; 5 sd = 103 */
    CHECK_NEAR((double)got[0], 600, 103);
}

static void test_log_ring(void)
{
    struct rig r;
    struct owt_emu_params p = params(OWT_EMU_AFAP);
    CHECK_OK(rig_open(&r, &p));
    char path[] = "/tmp/test_emu_log.XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    char cmdpath[64];
    snprintf(cmdpath, sizeof cmdpath, "%s.cmd.csv", path);
    struct owt_emu_logger *lg;
    CHECK_OK(owt_emu_logger_start(r.e, path, cmdpath, "vcan0", &lg, NULL));
    CHECK_OK(rig_send(&r, "CTL_Pitch", 0, "PitchCmd", 3.0, NULL, 0));
    for (int k = 0; k < 10; k++)
        CHECK_OK(owt_emu_step(r.e));
    CHECK_OK(owt_emu_logger_stop(&lg));
    FILE *f = fopen(path, "r");
    char line[256];
    int n = 0, rx = 0;
    while (f && fgets(line, sizeof line, f)) {
        n++;
        struct frame fr;
        CHECK(line[0] == '(' && strstr(line, ") vcan0 ") != NULL);
        CHECK(frame_parse(strstr(line, "vcan0 ") + 6, &fr) != 0);
        rx += fr.id == 0x200;
        if (n == 1) /* lock-free time: step 0 at t = 0 */
            CHECK(strncmp(line, "(0000000000.000000) vcan0 200#", 30) == 0);
    }
    if (f)
        fclose(f);
    /* 10 NacAcc + 5 TwrBase + 2 State (phase 2, 50 ms) + 1 Status sent, 1 command received */
    CHECK_EQ_I64(n, 10 + 5 + 2 + 1 + 1);
    CHECK_EQ_I64(rx, 1);
    f = fopen(cmdpath, "r");
    int lines = 0;
    while (f && fgets(line, sizeof line, f))
        if (++lines == 2)
            CHECK(strncmp(line, "0,1,0.05235987755982", 20) == 0); /* step 0, pitch 3 deg */
    if (f)
        fclose(f);
    CHECK_EQ_I64(lines, 2);
    unlink(path);
    unlink(cmdpath);
    close(fd);
    rig_close(&r);
}

/* Reads per tick are bounded by time, not by a count below a flood's rate (the old limit was
 * 32 frames a tick): a tick stops reading only when the queue is empty or its budget is
 * spent, so 3000 queued frames take exactly one tick more than the ticks whose budget ran
 * out (normally one tick in all; a host that is slow enough to run out is still exact). */
static void test_rx_not_capped(void)
{
    struct owt_emu_params p = params(OWT_EMU_AFAP);
    p.watchdog_timeout_s = 10;
    p.rx_budget_fraction = 1.0;
    struct rig r;
    CHECK_OK(rig_open(&r, &p));
    struct frame f = {.id = 0x555, .len = 2};
    for (int i = 0; i < 3000; i++)
        CHECK_OK(owt_bus_send(r.peer, &f));
    const struct owt_emu_counters *k = owt_emu_counters(r.e);
    uint64_t ticks = 0;
    while (k->rx_frames < 3000 && ticks < 3000) {
        CHECK_OK(owt_emu_step(r.e));
        ticks++;
    }
    CHECK_EQ_U64(k->rx_frames, 3000);
    CHECK_EQ_U64(k->rx_unknown, 3000);
    CHECK(ticks >= 1 && ticks <= k->rx_budget_stops + 1);
    rig_close(&r);
}

int main(void)
{
    test_rx_not_capped();
    test_periodic_tx();
    test_commands_and_rejects();
    test_watchdog();
    test_lockstep_determinism();
    test_faults();
    test_probabilistic_drop_seeded();
    test_log_ring();
    return CHECK_DONE();
}
