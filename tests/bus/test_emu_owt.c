/* test_emu_owt.c: the emulator with the project's own CAN matrix (can/owt.dbc) and mapping
 * (config/busmap.yaml) on the loopback backend: every mapped message goes out at its cycle,
 * unit conversions of the real matrix, pitch modes (collective/individual), damper modes
 * (off/force/passive), generator-torque enable, status mode codes, heartbeat supervision. */
#include "emu_rig.h"

static struct owt_emu_params params(void)
{
    struct owt_emu_params p;
    owt_emu_params_default(&p);
    p.mode = OWT_EMU_AFAP;
    p.period_s = 0.01;
    p.watchdog_timeout_s = 0.5;
    return p;
}

static int open_owt(struct rig *r, const struct owt_emu_params *p)
{
    return rig_open_files(r, p, "can/owt.dbc", "config/busmap.yaml");
}

static double sig_of(struct rig *r, const struct frame *f, const char *sig)
{
    const struct owt_dbc_message *m = owt_dbc_find_id(r->db, f->id);
    double v = NAN;
    CHECK_OK(owt_dbc_decode(m, owt_dbc_find_signal(m, sig), f->data, f->len, &v));
    return v;
}

/* Drain the peer; keep the last frame of each id. Returns the frame count. */
static int drain_peer(struct rig *r, struct frame *last, size_t nlast)
{
    struct frame f;
    int n = 0;
    while (owt_bus_recv(r->peer, &f) == 0) {
        n++;
        if ((f.id & 0x7FF) < nlast)
            last[f.id & 0x7FF] = f;
    }
    return n;
}

static struct frame last[0x800];

/* the pitch command's signals, a collective 5 deg and an individual 1, 2, 3 deg */
static const char *const pc[] = {"PitchCmd_Mode", "PitchCmd_B1", "PitchCmd_B2", "PitchCmd_B3"};
static const double v1[] = {0, 5.0, 50.0, 60.0};
static const double v2[] = {1, 1.0, 2.0, 3.0};

static void test_cycles(struct rig *r)
{
    /* step 0: 11 sensor frames (10 ms) + 6 status frames (100 ms, EmuHeartbeat included);
     * step 1: the 11 only */
    CHECK_OK(owt_emu_step(r->e));
    CHECK_EQ_I64(drain_peer(r, last, 0x800), 17);
    CHECK_NEAR(sig_of(r, &last[0x304], "EmuRxStat3_KernelDropped"), 0, 0);
    CHECK_OK(owt_emu_step(r->e));
    CHECK_EQ_I64(drain_peer(r, last, 0x800), 11);
    CHECK_NEAR(sig_of(r, &last[0x300], "EmuStatus_Mode"), 3, 0); /* as fast as possible */
    /* rotor speed 0.739 rad/s in rad/s on the bus, LSB 0.1 mrad/s */
    CHECK_NEAR(sig_of(r, &last[0x205], "Rotor_Speed"), 0.739, 0.00005 + 1e-12);
}

static void test_pitch(struct rig *r)
{
    /* pitch, collective: B1 applies to all blades; the DBC's deg become rad */
    struct frame f = rig_frame4(r, "PitchCmd", 0, pc, v1);
    CHECK_OK(owt_bus_send(r->peer, &f));
    CHECK_OK(owt_emu_step(r->e));
    drain_peer(r, last, 0x800);
    const struct owt_sim_out *o = owt_emu_output(r->e);
    /* 5 deg is 7500 LSB of 0.002 deg above -10: exact in raw, so 1e-12 rad */
    for (int b = 0; b < 3; b++)
        CHECK_NEAR(o->pitch_rad[b], 5.0 * M_PI / 180, 1e-12);
    CHECK_NEAR(sig_of(r, &last[0x206], "PitchAct_B3"), 5.0, 0.001 + 1e-9);
    /* individual */
    f = rig_frame4(r, "PitchCmd", 0, pc, v2);
    CHECK_OK(owt_bus_send(r->peer, &f));
    CHECK_OK(owt_emu_step(r->e));
    for (int b = 0; b < 3; b++)
        CHECK_NEAR(o->pitch_rad[b], (b + 1.0) * M_PI / 180, 1e-12);
    /* a pitch mode outside its table (3) is rejected, never clamped */
    double v3[] = {3, 9.0, 9.0, 9.0};
    f = rig_frame4(r, "PitchCmd", 0, pc, v3);
    owt_dbc_put_raw(owt_dbc_find_signal(owt_dbc_find_id(r->db, 0x100), "PitchCmd_Mode"), f.data, 8,
                    3);
    {
        struct owt_e2e_layout lo;
        owt_e2e_layout(owt_dbc_find_id(r->db, 0x100), &lo);
        owt_e2e_protect(&lo, f.data, (uint8_t)((r->ctr[0] - 1) & 15));
    }
    CHECK_OK(owt_bus_send(r->peer, &f));
    CHECK_OK(owt_emu_step(r->e));
    CHECK_EQ_U64(owt_emu_counters(r->e)->rx_bad_mode, 1);
    CHECK_EQ_U64(owt_emu_counters(r->e)->rx_range_rejected, 0);
    CHECK_NEAR(o->pitch_rad[0], 1.0 * M_PI / 180, 1e-12);
}

static void test_damper(struct rig *r)
{
    struct frame f;
    const struct owt_sim_out *o = owt_emu_output(r->e);
    /* damper: force mode, then passive (F = -c v of the previous step), then off */
    static const char *const dc[] = {"DamperCmd_Mode", "DamperCmd_Force_FA", "DamperCmd_Force_SS",
                                     "DamperCmd_Damping"};
    double d1[] = {1, 120000.0, -30000.0, 0};
    f = rig_frame4(r, "DamperCmd", 1, dc, d1);
    CHECK_OK(owt_bus_send(r->peer, &f));
    CHECK_OK(owt_emu_step(r->e));
    CHECK_NEAR(o->damper_force_N[0], 120000.0, 1e-9);
    CHECK_NEAR(o->damper_force_N[1], -30000.0, 1e-9);
    double d2[] = {2, 0, 0, 2.0e6};
    f = rig_frame4(r, "DamperCmd", 1, dc, d2);
    CHECK_OK(owt_bus_send(r->peer, &f));
    double v_prev = o->damper_vel_mps[0];
    CHECK_OK(owt_emu_step(r->e));
    CHECK(fabs(v_prev) > 1e-6); /* the thrust keeps the toy tower moving */
    CHECK_NEAR(o->damper_force_N[0], -2.0e6 * v_prev, 1e-6 * fabs(2.0e6 * v_prev));
    v_prev = o->damper_vel_mps[0];
    CHECK_OK(owt_emu_step(r->e)); /* passive keeps acting without new frames */
    CHECK_NEAR(o->damper_force_N[0], -2.0e6 * v_prev, 1e-6 * fabs(2.0e6 * v_prev));
    drain_peer(r, last, 0x800);
    CHECK_NEAR(sig_of(r, &last[0x208], "DamperState_Mode"), 2, 0);
    double d3[] = {0, 50000.0, 50000.0, 0};
    f = rig_frame4(r, "DamperCmd", 1, dc, d3);
    CHECK_OK(owt_bus_send(r->peer, &f));
    CHECK_OK(owt_emu_step(r->e));
    CHECK_NEAR(o->damper_force_N[0], 0.0, 0); /* mode off ignores the force fields */
}

static void test_gen_torque(struct rig *r)
{
    struct frame f;
    /* generator torque: enable 0 ignores the value, enable 1 applies it */
    static const char *const gc[] = {"GenTorqueCmd_Enable", "GenTorqueCmd_Torque", NULL, NULL};
    double g1[] = {0, 20e6, 0, 0};
    f = rig_frame4(r, "GenTorqueCmd", 2, gc, g1);
    CHECK_OK(owt_bus_send(r->peer, &f));
    CHECK_OK(owt_emu_step(r->e));
    CHECK_EQ_U64(owt_emu_command(r->e)->flags & OWT_CMD_GEN_TORQUE, 0);
    double g2[] = {1, 20e6, 0, 0};
    f = rig_frame4(r, "GenTorqueCmd", 2, gc, g2);
    CHECK_OK(owt_bus_send(r->peer, &f));
    CHECK_OK(owt_emu_step(r->e));
    CHECK(owt_emu_command(r->e)->flags & OWT_CMD_GEN_TORQUE);
    CHECK_NEAR(owt_emu_command(r->e)->gen_torque_Nm, 20e6, 1e-6);
}

static void test_heartbeat(struct rig *r)
{
    /* heartbeat supervision: once heartbeats were seen, their absence trips the watchdog
     * even while commands keep coming (timeout 0.5 s = 50 steps) */
    struct frame f;
    static const char *const hc[] = {"CtlHeartbeat_State", NULL, NULL, NULL};
    double h1[] = {1, 0, 0, 0};
    f = rig_frame4(r, "CtlHeartbeat", 3, hc, h1);
    CHECK_OK(owt_bus_send(r->peer, &f));
    uint64_t hb_step = owt_emu_step_index(r->e);
    int tripped_at = -1;
    for (int k = 0; k < 60; k++) {
        f = rig_frame4(r, "PitchCmd", 0, pc, v2);
        owt_bus_send(r->peer, &f);
        CHECK_OK(owt_emu_step(r->e));
        if (tripped_at < 0 && (owt_emu_flags(r->e) & OWT_EMU_F_WATCHDOG))
            tripped_at = (int)(owt_emu_step_index(r->e) - 1 - hb_step);
    }
    CHECK_EQ_I64(tripped_at, 50);
    drain_peer(r, last, 0x800);
    /* the last status frame went out at a step that is a multiple of 10, after the trip */
    CHECK_NEAR(sig_of(r, &last[0x300], "EmuStatus_Mode"), 4, 0);
    CHECK_NEAR(sig_of(r, &last[0x208], "DamperState_Mode"), 3, 0);
    CHECK_EQ_U64((uint64_t)sig_of(r, &last[0x300], "EmuStatus_Faults") & OWT_EMU_F_WATCHDOG,
                 OWT_EMU_F_WATCHDOG);
    /* heartbeat back + a command: cleared */
    f = rig_frame4(r, "CtlHeartbeat", 3, hc, h1);
    CHECK_OK(owt_bus_send(r->peer, &f));
    f = rig_frame4(r, "PitchCmd", 0, pc, v1);
    CHECK_OK(owt_bus_send(r->peer, &f));
    CHECK_OK(owt_emu_step(r->e));
    CHECK_EQ_U64(owt_emu_flags(r->e) & OWT_EMU_F_WATCHDOG, 0);
    CHECK_EQ_U64(owt_emu_counters(r->e)->watchdog_clears, 1);
}

static void test_fd(const struct owt_emu_params *p)
{
    struct rig rr, *r = &rr;
    struct frame f;
    /* the CAN FD matrix with its mapping: 48- and 20-byte FD frames with BRS; one command
     * frame carries pitch and damper together */
    CHECK_OK(rig_open_files(r, p, "can/owt_fd.dbc", "config/busmap_fd.yaml"));
    CHECK_OK(owt_emu_step(r->e));
    CHECK_EQ_I64(drain_peer(r, last, 0x800), 4); /* phase 5 mod a 1-tick period is 0 */
    CHECK_EQ_U64(last[0x200].len, 48);
    CHECK_EQ_U64(last[0x200].flags, FRAME_FD | FRAME_BRS);
    static const char *const cc[] = {"PitchCmd_Mode", "PitchCmd_B1", "DamperCmd_Mode",
                                     "DamperCmd_Force_FA"};
    double c1[] = {0, 7.0, 1, 40000.0};
    f = rig_frame4(r, "CtlCmd", 4, cc, c1);
    CHECK(f.len == 20 && owt_dbc_find_id(r->db, f.id)->is_fd);
    f.flags = FRAME_FD | FRAME_BRS;
    CHECK_OK(owt_bus_send(r->peer, &f));
    for (int k = 0; k < 5; k++)
        CHECK_OK(owt_emu_step(r->e));
    drain_peer(r, last, 0x800);
    const struct owt_sim_out *o = owt_emu_output(r->e);
    CHECK_NEAR(o->pitch_rad[2], 7.0 * M_PI / 180, 1e-12);
    CHECK_NEAR(o->damper_force_N[0], 40000.0, 1e-9);
    CHECK_EQ_U64(last[0x201].len, 20);
    CHECK_NEAR(sig_of(r, &last[0x201], "PitchAct_B2"), 7.0, 0.001 + 1e-9);
    CHECK_NEAR(sig_of(r, &last[0x200], "DamperForce_FA"), 40000.0, 50 + 1e-9);
    rig_close(r);
}

int main(void)
{
    struct rig r;
    struct owt_emu_params p = params();
    CHECK_OK(open_owt(&r, &p));
    test_cycles(&r);
    test_pitch(&r);
    test_damper(&r);
    test_gen_torque(&r);
    test_heartbeat(&r);
    rig_close(&r);
    test_fd(&p);
    return CHECK_DONE();
}
