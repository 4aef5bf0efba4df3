/* test_matrix.c: the project's CAN matrix can/owt.dbc and its CAN FD variant can/owt_fd.dbc
 * load with our reader, and obey the bus contract of docs/bus.md: every frame has a valid
 * E2E layout (<Msg>_Counter 4 bits, <Msg>_CRC one byte), every cyclic frame a cycle time,
 * signals fit their frame without overlapping, each [min|max] lies inside the raw range
 * (so saturation never wraps), the required signals exist, SYNC has the lowest id. */
#include "check.h"
#include "owt/dbc.h"
#include "owt/e2e.h"
#include "owt/err.h"
#include "owt/frame.h"

static const char *const required[] = {
    "NacAccel_FA",
    "NacAccel_SS",
    "TwrBaseMom_FA",
    "TwrBaseMom_SS",
    "MudlineMom_FA",
    "MudlineMom_SS",
    "NacDisp_FA",
    "NacDisp_SS",
    "NacVel_FA",
    "NacVel_SS",
    "Rotor_Speed",
    "Rotor_Azimuth",
    "PitchAct_B1",
    "PitchAct_B2",
    "PitchAct_B3",
    "Env_HubWind",
    "Env_WaveElev",
    "DamperPos_Stroke_FA",
    "DamperPos_Stroke_SS",
    "DamperVel_FA",
    "DamperVel_SS",
    "DamperForce_FA",
    "DamperForce_SS",
    "DamperState_Mode",
    "EmuStatus_SimTime",
    "EmuStep_Count",
    "EmuStatus_Mode",
    "EmuStatus_Faults",
    "EmuStep_Overruns",
    "EmuRxStat_Unknown",
    "EmuRxStat_BadCrc",
    "EmuRxStat_BadCounter",
    "EmuRxStat2_BadLength",
    "PitchCmd_Mode",
    "PitchCmd_B1",
    "PitchCmd_B2",
    "PitchCmd_B3",
    "DamperCmd_Mode",
    "DamperCmd_Force_FA",
    "DamperCmd_Force_SS",
    "DamperCmd_Damping",
    "GenTorqueCmd_Torque",
    "GenTorqueCmd_Enable",
    "CtlHeartbeat_State",
    "SYNC_Seq",
    /* what a turbine controller (DISCON) reads and demands (docs/controllers.md) */
    "GenState_Speed",
    "GenState_PowerMech",
    "GenState_PowerElec",
    "BladeRootOOP_B1",
    "BladeRootOOP_B2",
    "BladeRootOOP_B3",
    "BladeRootIP_B1",
    "BladeRootIP_B2",
    "BladeRootIP_B3",
    "NacWind_Speed",
    "NacWind_Dir",
    "YawCmd_Rate",
    NULL,
};

static const struct owt_dbc_signal *find_any(const struct owt_dbc *db, const char *name)
{
    for (size_t i = 0; i < owt_dbc_n_messages(db); i++) {
        const struct owt_dbc_signal *s = owt_dbc_find_signal(owt_dbc_message_at(db, i), name);
        if (s)
            return s;
    }
    return NULL;
}

static void check_matrix(const char *rel, int fd)
{
    char path[1024], buf[1200];
    struct owt_dbc *db = NULL;
    struct owt_diag d;
    int rc = owt_dbc_load(check_source_path(path, sizeof path, rel), &db, &d);
    CHECK_(rc == 0, "%s", owt_diag_format(&d, buf, sizeof buf));
    if (rc)
        return;
    uint32_t min_id = 0xFFFFFFFF;
    const struct owt_dbc_message *sync = owt_dbc_find_message(db, "SYNC");
    CHECK(sync != NULL);
    for (size_t i = 0; i < owt_dbc_n_messages(db); i++) {
        const struct owt_dbc_message *m = owt_dbc_message_at(db, i);
        if (m->id < min_id)
            min_id = m->id;
        CHECK_(!(m->id & FRAME_EFF), "%s: 11-bit ids only", m->name);
        CHECK_EQ_I64(frame_fd_len(m->size_B), m->size_B);
        CHECK_(fd ? m->size_B <= 64 : m->size_B <= 8, "%s size %u", m->name, m->size_B);
        CHECK_EQ_I64(m->is_fd, fd);
        CHECK_EQ_I64(m->brs, fd);
        struct owt_e2e_layout lo;
        CHECK_(owt_e2e_layout(m, &lo) == 0, "%s: no valid _Counter/_CRC", m->name);
        const char *send = owt_dbc_msg_attr(db, m, "GenMsgSendType");
        int cyclic = send && !strcmp(send, "Cyclic");
        CHECK_(cyclic == (m != sync), "%s: only SYNC is event-driven", m->name);
        if (cyclic)
            CHECK_(m->cycle_time_ms > 0, "%s: cyclic without GenMsgCycleTime", m->name);
        /* bit occupancy: no overlap, all inside size_B */
        uint8_t used[64 * 8];
        memset(used, 0, sizeof used);
        for (size_t k = 0; k < m->n_signals; k++) {
            const struct owt_dbc_signal *s = &m->signals[k];
            CHECK_(owt_dbc_signal_fits(s, m->size_B), "%s.%s outside the frame", m->name, s->name);
            CHECK_EQ_I64(s->order, OWT_DBC_INTEL);
            for (unsigned b = 0; b < s->length_bit; b++) {
                unsigned bit = s->start_bit + b;
                CHECK_(!used[bit], "%s.%s overlaps at bit %u", m->name, s->name, bit);
                used[bit] = 1;
            }
            /* [min|max] inside the raw range: saturating to it can never wrap */
            double lo_raw = s->is_signed ? -ldexp(1, s->length_bit - 1) : 0;
            double hi_raw =
                s->is_signed ? ldexp(1, s->length_bit - 1) - 1 : ldexp(1, s->length_bit) - 1;
            double a = lo_raw * s->factor + s->offset, b = hi_raw * s->factor + s->offset;
            CHECK_(s->min >= a - 1e-9 && s->max <= b + 1e-9 && s->max > s->min,
                   "%s.%s range [%g|%g] outside raw [%g|%g]", m->name, s->name, s->min, s->max, a,
                   b);
            CHECK_(s->comment[0] != 0, "%s.%s has no comment", m->name, s->name);
            /* round trip at both range ends and the middle: error within half a bit (the
             * rounding), plus 1e-12 relative for the double arithmetic of scale/offset */
            double vals[3] = {s->min, s->max, 0.5 * (s->min + s->max)};
            for (int v = 0; v < 3; v++) {
                uint8_t data[64] = {0};
                int sat = 1;
                double back;
                CHECK_OK(owt_dbc_encode(s, data, m->size_B, vals[v], &sat));
                CHECK_EQ_I64(sat, 0);
                CHECK_OK(owt_dbc_decode(m, s, data, m->size_B, &back));
                CHECK_NEAR(back, vals[v], 0.5 * fabs(s->factor) + 1e-12 * fabs(vals[v]));
            }
        }
    }
    CHECK_EQ_I64(min_id, sync ? sync->id : 0); /* SYNC wins arbitration against everything */
    CHECK_EQ_I64(min_id, 0x080);
    for (const char *const *r = required; *r; r++)
        CHECK_(find_any(db, *r) != NULL, "%s: no signal %s", rel, *r);
    /* tower-base moments: the 728 MN.m of the paper's cases fit (tests/bus/signal_ranges.py
     * checks every signal against every case) */
    const struct owt_dbc_signal *tb = find_any(db, "TwrBaseMom_FA");
    CHECK(tb && tb->max >= 7.3e8 && !strcmp(tb->unit, "N.m"));
    printf("%s: %zu messages\n", rel, owt_dbc_n_messages(db));
    owt_dbc_free(&db);
}

int main(void)
{
    check_matrix("can/owt.dbc", 0);
    check_matrix("can/owt_fd.dbc", 1);
    return CHECK_DONE();
}
