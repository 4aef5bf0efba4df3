/* test_wire.c: the coded values of owt/wire.h are the VAL_ tables of both CAN matrices
 * (can/owt.dbc, can/owt_fd.dbc): every code with its label, nothing more (DamperCmd_Mode
 * has every damper mode but SafeState, which is only reported). */
#include "check.h"
#include "owt/dbc.h"
#include "owt/wire.h"

struct code {
    long value;
    const char *label;
};
#define ROW_(name, value, label) {value, label},
static const struct code damper[] = {OWT_WIRE_DAMPER_MODE_LIST(ROW_)};
static const struct code pitch[] = {OWT_WIRE_PITCH_MODE_LIST(ROW_)};
static const struct code emu[] = {OWT_WIRE_EMU_MODE_LIST(ROW_)};
static const struct code hb[] = {OWT_WIRE_HEARTBEAT_LIST(ROW_)};
static const struct code est[] = {OWT_WIRE_EMU_STATE_LIST(ROW_)};
static const struct code ver[] = {OWT_WIRE_MATRIX_VERSION_LIST(ROW_)};
#undef ROW_

/* the signal by name in whichever message carries it (the FD matrix groups them differently) */
static void check_table(const struct owt_dbc *db, const char *sig, const struct code *c, size_t n,
                        long skip_value)
{
    const struct owt_dbc_signal *s = NULL;
    for (size_t i = 0; i < owt_dbc_n_messages(db) && !s; i++)
        s = owt_dbc_find_signal(owt_dbc_message_at(db, i), sig);
    CHECK_(s != NULL, "%s missing", sig);
    if (!s)
        return;
    size_t want = 0;
    for (size_t i = 0; i < n; i++) {
        if (c[i].value == skip_value)
            continue;
        want++;
        const char *l = owt_dbc_choice(s, (uint64_t)c[i].value);
        CHECK_(l && !strcmp(l, c[i].label), "%s: %ld is '%s' in the DBC, '%s' in owt/wire.h", sig,
               c[i].value, l ? l : "(none)", c[i].label);
    }
    CHECK_(s->n_choices == want, "%s: %zu values in the DBC, %zu in owt/wire.h", sig, s->n_choices,
           want);
}

int main(void)
{
    const char *files[] = {"can/owt.dbc", "can/owt_fd.dbc"};
    for (int f = 0; f < 2; f++) {
        char path[1024];
        struct owt_dbc *db = NULL;
        struct owt_diag d;
        CHECK_OK(owt_dbc_load(check_source_path(path, sizeof path, files[f]), &db, &d));
        if (!db)
            continue;
        check_table(db, "DamperCmd_Mode", damper, 4, OWT_WIRE_DAMPER_SAFE);
        check_table(db, "DamperState_Mode", damper, 4, -1);
        check_table(db, "PitchCmd_Mode", pitch, 2, -1);
        check_table(db, "EmuStatus_Mode", emu, 5, -1);
        check_table(db, "CtlHeartbeat_State", hb, 4, -1);
        check_table(db, "EmuHeartbeat_State", est, 5, -1);
        check_table(db, "EmuHeartbeat_Version", ver, 1, -1);
        owt_dbc_free(&db);
    }
    return CHECK_DONE();
}
