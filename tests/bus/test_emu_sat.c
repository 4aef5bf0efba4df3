/* test_emu_sat.c: saturation is data (issue 19): a model output outside its TX signal's DBC
 * range is sent clamped, counted per signal and in all, reported once per signal in the order
 * of first saturation, and flagged in the next status frame (EmuStatus_Faults bit 8); nothing
 * else is. The toy plant on the loopback backend; a bias sensor fault pushes the fore-aft
 * acceleration past NacAccFA's [-32|32] m/s^2 for exactly steps 50..59. */
#include "emu_rig.h"

static void read_all(struct rig *r, uint64_t *nacc, uint64_t *nacc_at_max, uint32_t *flags_or,
                     uint32_t *flags_last)
{
    struct frame f;
    const struct owt_dbc_message *ma = owt_dbc_find_message(r->db, "OWT_NacAcc");
    const struct owt_dbc_message *ms = owt_dbc_find_message(r->db, "OWT_Status");
    while (owt_bus_recv(r->peer, &f) == 0) {
        double v;
        if (f.id == ma->id) {
            (*nacc)++;
            CHECK_OK(owt_dbc_decode(ma, owt_dbc_find_signal(ma, "NacAccFA"), f.data, f.len, &v));
            if (v == 32.0)
                (*nacc_at_max)++;
        } else if (f.id == ms->id) {
            CHECK_OK(owt_dbc_decode(ms, owt_dbc_find_signal(ms, "StatusFlags"), f.data, f.len, &v));
            *flags_or |= (uint32_t)v;
            *flags_last = (uint32_t)v;
        }
    }
}

int main(void)
{
    struct owt_emu_params p;
    owt_emu_params_default(&p);
    p.mode = OWT_EMU_AFAP;
    p.period_s = 0.01;
    p.watchdog_timeout_s = 100;
    struct owt_diag d = {0};
    CHECK_OK(owt_emu_fault_parse("bias:nacelle_accel_fa_mps2,value=40,from=50,until=59",
                                 &p.faults[0], &d));
    p.n_faults = 1;
    struct rig r;
    CHECK_OK(rig_open(&r, &p));
    if (!r.e)
        return CHECK_DONE();
    uint64_t n = 0, at_max = 0;
    uint32_t fl = 0, last = 0;
    for (int i = 0; i < 50; i++)
        CHECK_OK(owt_emu_step(r.e));
    read_all(&r, &n, &at_max, &fl, &last);
    /* before the bias: nothing saturated, no flag (the fault-injection state bit only) */
    CHECK_EQ_U64(owt_emu_saturated_count(r.e), 0);
    CHECK_EQ_U64(owt_emu_counters(r.e)->tx_saturated, 0);
    CHECK_EQ_U64(fl & OWT_EMU_F_SATURATED, 0);
    struct owt_emu_snapshot snap;
    owt_emu_snapshot(r.e, &snap);
    CHECK_EQ_U64(snap.steps, 50);
    CHECK_EQ_U64(snap.tx_saturated, 0);
    for (int i = 50; i < 200; i++)
        CHECK_OK(owt_emu_step(r.e));
    read_all(&r, &n, &at_max, &fl, &last);
    CHECK_EQ_U64(n, 200);
    CHECK_EQ_U64(at_max, 10); /* steps 50..59 went out at the range's end */
    CHECK_EQ_U64(owt_emu_counters(r.e)->tx_saturated, 10);
    CHECK_EQ_U64(owt_emu_saturated_count(r.e), 1); /* NacAccSS and the rest never */
    struct owt_emu_saturation s;
    CHECK_OK(owt_emu_saturated(r.e, 0, &s));
    CHECK(!strcmp(s.signal, "NacAccFA"));
    CHECK(!strcmp(s.message, "OWT_NacAcc"));
    CHECK(!strcmp(s.quantity, "nacelle_accel_fa_mps2"));
    CHECK_EQ_U64(s.count, 10);
    CHECK_EQ_U64(s.first_step, 50);
    CHECK(s.first_dbc > 32.0 && s.lowest_dbc > 32.0 && s.highest_dbc >= s.lowest_dbc);
    CHECK_NEAR(s.range_max_dbc, 32.0, 0);
    CHECK(owt_emu_saturated(r.e, 1, &s) == OWT_E_RANGE);
    /* the status frame after step 50 carried bit 8; the last one (step 190) no longer */
    CHECK(fl & OWT_EMU_F_SATURATED);
    CHECK_EQ_U64(last & OWT_EMU_F_SATURATED, 0);
    owt_emu_snapshot(r.e, &snap);
    CHECK_EQ_U64(snap.steps, 200);
    CHECK_EQ_U64(snap.tx_saturated, 10);
    CHECK_EQ_U64(snap.tx_frames, owt_emu_counters(r.e)->tx_frames);
    rig_close(&r);
    return CHECK_DONE();
}
