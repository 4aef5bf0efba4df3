/* test_emu_contract.c: the places where the emulator once differed from its bus contract
 * (issue 20), with the project's matrix (can/owt.dbc, config/busmap.yaml) on the loopback
 * backend and the toy plant:
 *  - GenTorqueCmd_Enable = 0 returns the torque to the plant's own law within one step;
 *  - EmuStep_Count and EmuStatus_SimTime describe the same state (count = time / step);
 *  - CtlHeartbeat_State Init and Fault: safe state, commands not applied; Running clears;
 *  - after a run of bad CRCs the first good frame is accepted (counter resynchronisation);
 *  - a mode outside its table sets status bit 2 (frame rejected), not bit 3;
 *  - a CAN FD frame on a classic message is rejected and counted (rx_bad_len);
 *  - the boot-up handshake: EmuHeartbeat Ready before the first step, Running, Stopped at
 *    the end, a SYNC after the end answered by it (not silence), the matrix version. */
#include "emu_rig.h"
#include "owt/wire.h"

static struct frame last[0x800];

static void drain_peer(struct rig *r)
{
    struct frame f;
    while (owt_bus_recv(r->peer, &f) == 0)
        if ((f.id & 0x7FF) < 0x800)
            last[f.id & 0x7FF] = f;
}

static double sig_of(struct rig *r, unsigned id, const char *sig)
{
    const struct owt_dbc_message *m = owt_dbc_find_id(r->db, id);
    double v = NAN;
    CHECK_OK(owt_dbc_decode(m, owt_dbc_find_signal(m, sig), last[id].data, last[id].len, &v));
    return v;
}

static int open_owt(struct rig *r)
{
    struct owt_emu_params p;
    owt_emu_params_default(&p);
    p.mode = OWT_EMU_AFAP;
    p.period_s = 0.01;
    p.watchdog_timeout_s = 0.5;
    return rig_open_files(r, &p, "can/owt.dbc", "config/busmap.yaml");
}

static const char *const pc[] = {"PitchCmd_Mode", "PitchCmd_B1", NULL, NULL};
static const char *const gc[] = {"GenTorqueCmd_Enable", "GenTorqueCmd_Torque", NULL, NULL};
static const char *const hc[] = {"CtlHeartbeat_State", NULL, NULL, NULL};

static void send4(struct rig *r, const char *msg, int slot, const char *const *sig, double a,
                  double b)
{
    double v[4] = {a, b, 0, 0};
    struct frame f = rig_frame4(r, msg, slot, sig, v);
    CHECK_OK(owt_bus_send(r->peer, &f));
}

static void torque_enable(void)
{
    struct rig r;
    CHECK_OK(open_owt(&r));
    send4(&r, "GenTorqueCmd", 2, gc, 1, 40e6);
    CHECK_OK(owt_emu_step(r.e));
    CHECK(owt_emu_command(r.e)->flags & OWT_CMD_GEN_TORQUE);
    CHECK_NEAR(owt_emu_command(r.e)->gen_torque_Nm, 40e6, 1e-6);
    /* Enable = 0: the very next step hands the torque back to the plant's law */
    send4(&r, "GenTorqueCmd", 2, gc, 0, 40e6);
    CHECK_OK(owt_emu_step(r.e));
    CHECK(owt_emu_command(r.e)->flags & OWT_CMD_GEN_TORQUE_INTERNAL);
    CHECK_EQ_U64(owt_emu_command(r.e)->flags & OWT_CMD_GEN_TORQUE, 0);
    /* both in one tick: the later frame wins */
    send4(&r, "GenTorqueCmd", 2, gc, 1, 10e6);
    send4(&r, "GenTorqueCmd", 2, gc, 0, 0);
    CHECK_OK(owt_emu_step(r.e));
    CHECK_EQ_U64(owt_emu_command(r.e)->flags & (OWT_CMD_GEN_TORQUE | OWT_CMD_GEN_TORQUE_INTERNAL),
                 OWT_CMD_GEN_TORQUE_INTERNAL);
    rig_close(&r);
}

static void step_count(void)
{
    struct rig r;
    CHECK_OK(open_owt(&r));
    /* the status frames go at steps 0, 10, 20: each carries the state after that step */
    for (int k = 0; k < 21; k++) {
        CHECK_OK(owt_emu_step(r.e));
        if (k % 10)
            continue;
        drain_peer(&r);
        double n = sig_of(&r, 0x301, "EmuStep_Count"), t = sig_of(&r, 0x300, "EmuStatus_SimTime");
        CHECK_NEAR(n, k + 1, 0);
        CHECK_NEAR(t, (k + 1) * 0.01, 1e-9);
        CHECK_NEAR(t / 0.01, n, 1e-6);
    }
    rig_close(&r);
}

static void heartbeat_states(void)
{
    struct rig r;
    CHECK_OK(open_owt(&r));
    send4(&r, "CtlHeartbeat", 3, hc, OWT_WIRE_HB_RUNNING, 0);
    send4(&r, "PitchCmd", 0, pc, 0, 5.0);
    CHECK_OK(owt_emu_step(r.e));
    CHECK_EQ_U64(owt_emu_flags(r.e) & OWT_EMU_F_WATCHDOG, 0);
    CHECK_NEAR(owt_emu_output(r.e)->pitch_rad[0], 5.0 * M_PI / 180, 1e-12);
    /* Fault: safe state at the next boundary, the command of that tick not applied */
    send4(&r, "CtlHeartbeat", 3, hc, OWT_WIRE_HB_FAULT, 0);
    send4(&r, "PitchCmd", 0, pc, 0, 9.0);
    CHECK_OK(owt_emu_step(r.e));
    CHECK(owt_emu_flags(r.e) & OWT_EMU_F_WATCHDOG);
    CHECK_EQ_U64(owt_emu_counters(r.e)->hb_trips, 1);
    CHECK_EQ_U64(owt_emu_counters(r.e)->cmd_ignored, 1);
    CHECK_NEAR(owt_emu_output(r.e)->pitch_rad[0], 5.0 * M_PI / 180, 1e-12); /* held */
    CHECK_NEAR(owt_emu_command(r.e)->damper_force_N[0], 0, 0);
    /* Running again + a command: cleared, applied */
    send4(&r, "CtlHeartbeat", 3, hc, OWT_WIRE_HB_RUNNING, 0);
    send4(&r, "PitchCmd", 0, pc, 0, 9.0);
    CHECK_OK(owt_emu_step(r.e));
    CHECK_EQ_U64(owt_emu_flags(r.e) & OWT_EMU_F_WATCHDOG, 0);
    CHECK_NEAR(owt_emu_output(r.e)->pitch_rad[0], 9.0 * M_PI / 180, 1e-12);
    /* Init: the same as Fault (not in control yet) */
    send4(&r, "CtlHeartbeat", 3, hc, OWT_WIRE_HB_INIT, 0);
    send4(&r, "PitchCmd", 0, pc, 0, 3.0);
    CHECK_OK(owt_emu_step(r.e));
    CHECK(owt_emu_flags(r.e) & OWT_EMU_F_WATCHDOG);
    CHECK_NEAR(owt_emu_output(r.e)->pitch_rad[0], 9.0 * M_PI / 180, 1e-12);
    CHECK_EQ_U64(owt_emu_counters(r.e)->hb_trips, 2);
    /* Degraded: in control */
    send4(&r, "CtlHeartbeat", 3, hc, OWT_WIRE_HB_DEGRADED, 0);
    send4(&r, "PitchCmd", 0, pc, 0, 3.0);
    CHECK_OK(owt_emu_step(r.e));
    CHECK_EQ_U64(owt_emu_flags(r.e) & OWT_EMU_F_WATCHDOG, 0);
    CHECK_NEAR(owt_emu_output(r.e)->pitch_rad[0], 3.0 * M_PI / 180, 1e-12);
    /* a state outside the table (7) is not a heartbeat: rejected, bit 2 */
    send4(&r, "CtlHeartbeat", 3, hc, 7, 0);
    CHECK_OK(owt_emu_step(r.e));
    CHECK_EQ_U64(owt_emu_counters(r.e)->rx_bad_mode, 1);
    CHECK_EQ_U64(owt_emu_counters(r.e)->watchdog_trips, 0);
    rig_close(&r);
}

static void crc_recovery_and_mode_bit(void)
{
    struct rig r;
    CHECK_OK(open_owt(&r));
    send4(&r, "PitchCmd", 0, pc, 0, 5.0);
    CHECK_OK(owt_emu_step(r.e));
    /* 100 steps of corrupted CRCs (one frame a step, the counter running on) */
    for (int k = 0; k < 100; k++) {
        double v[4] = {0, 6.0, 0, 0};
        struct frame f = rig_frame4(&r, "PitchCmd", 0, pc, v);
        f.data[0] ^= 0x5A;
        CHECK_OK(owt_bus_send(r.peer, &f));
        CHECK_OK(owt_emu_step(r.e));
    }
    const struct owt_emu_counters *c = owt_emu_counters(r.e);
    CHECK_EQ_U64(c->rx_bad_crc, 100);
    uint64_t applied = c->cmd_applied;
    /* the first good frame (counter jumped by 101 mod 16 = 5) is taken at once */
    send4(&r, "PitchCmd", 0, pc, 0, 7.0);
    CHECK_OK(owt_emu_step(r.e));
    CHECK_EQ_U64(c->rx_bad_counter, 0);
    CHECK_EQ_U64(c->cmd_applied, applied + 1);
    CHECK_NEAR(owt_emu_output(r.e)->pitch_rad[0], 7.0 * M_PI / 180, 1e-12);
    /* after it, the counter is supervised as before: a jump of 5 is wrong */
    r.ctr[0] += 4;
    send4(&r, "PitchCmd", 0, pc, 0, 8.0);
    CHECK_OK(owt_emu_step(r.e));
    CHECK_EQ_U64(c->rx_bad_counter, 1);

    /* a damper mode outside its table (3 is SafeState, reported only): bit 2, not bit 3 */
    drain_peer(&r);
    for (int k = 0; k < 9; k++)
        CHECK_OK(owt_emu_step(r.e)); /* the next status frame latches fresh events */
    drain_peer(&r);
    struct frame bad =
        rig_frame_raw(&r, "DamperCmd", 1, "DamperCmd_Mode", 3, "DamperCmd_Force_FA", 1000.0);
    CHECK_OK(owt_bus_send(r.peer, &bad));
    for (int k = 0; k < 10; k++)
        CHECK_OK(owt_emu_step(r.e));
    drain_peer(&r);
    uint32_t faults = (uint32_t)sig_of(&r, 0x300, "EmuStatus_Faults");
    CHECK(faults & OWT_EMU_F_REJECTED);
    CHECK_EQ_U64(faults & OWT_EMU_F_CLAMPED, 0);
    CHECK_EQ_U64(c->rx_bad_mode, 1);
    CHECK_EQ_U64(c->rx_range_rejected, 0);
    rig_close(&r);
}

static void fd_on_classic(void)
{
    struct rig r;
    CHECK_OK(open_owt(&r));
    double v[4] = {0, 5.0, 0, 0};
    struct frame f = rig_frame4(&r, "PitchCmd", 0, pc, v);
    f.flags = FRAME_FD; /* 8 bytes, right CRC and counter, but a CAN FD frame */
    CHECK_OK(owt_bus_send(r.peer, &f));
    CHECK_OK(owt_emu_step(r.e));
    CHECK_EQ_U64(owt_emu_counters(r.e)->rx_bad_len, 1);
    CHECK_EQ_U64(owt_emu_counters(r.e)->rx_commands, 0);
    rig_close(&r);
}

static void boot_up(void)
{
    struct rig r;
    struct owt_emu_params p;
    owt_emu_params_default(&p);
    p.mode = OWT_EMU_LOCKSTEP;
    p.period_s = 0.01;
    CHECK_OK(rig_open_files(&r, &p, "can/owt.dbc", "config/busmap.yaml"));
    CHECK_OK(owt_emu_announce(r.e));
    memset(last, 0, sizeof last);
    drain_peer(&r);
    CHECK_EQ_U64(last[0x702].len, 4);
    CHECK_NEAR(sig_of(&r, 0x702, "EmuHeartbeat_State"), OWT_WIRE_EMU_READY, 0);
    CHECK_NEAR(sig_of(&r, 0x702, "EmuHeartbeat_Version"), OWT_WIRE_MATRIX_VERSION, 0);
    static const char *const sy[] = {"SYNC_Seq", NULL, NULL, NULL};
    int n = 0;
    send4(&r, "SYNC", 5, sy, 0, 0);
    CHECK_OK(owt_emu_lockstep_poll(r.e, &n));
    CHECK_EQ_I64(n, 1);
    drain_peer(&r);
    CHECK_NEAR(sig_of(&r, 0x702, "EmuHeartbeat_State"), OWT_WIRE_EMU_RUNNING, 0);
    CHECK_OK(owt_emu_finish(r.e));
    memset(last, 0, sizeof last);
    drain_peer(&r);
    CHECK_NEAR(sig_of(&r, 0x702, "EmuHeartbeat_State"), OWT_WIRE_EMU_STOPPED, 0);
    /* a SYNC after the end: no step, the state at once */
    memset(last, 0, sizeof last);
    send4(&r, "SYNC", 5, sy, 1, 0);
    CHECK_OK(owt_emu_finish(r.e));
    drain_peer(&r);
    CHECK_EQ_U64(owt_emu_counters(r.e)->rx_sync_late, 1);
    CHECK_EQ_U64(last[0x702].len, 4);
    CHECK_NEAR(sig_of(&r, 0x702, "EmuHeartbeat_State"), OWT_WIRE_EMU_STOPPED, 0);
    CHECK_EQ_U64(last[0x200].len, 0); /* no sensor frames: no step */
    CHECK_EQ_U64(owt_emu_counters(r.e)->steps, 1);
    rig_close(&r);
}

int main(void)
{
    boot_up();
    torque_enable();
    step_count();
    heartbeat_states();
    crc_recovery_and_mode_bit();
    fd_on_classic();
    return CHECK_DONE();
}
