/* test_busmap.c: the one binder of the mapping document (owt/busmap.h) on the bus tests'
 * matrix (tests/bus/emu_test.dbc, emu_test_busmap.yaml): strict and selective binding, the
 * quantity names, unit factors, SI decode/encode, and the errors with their lines. */
#include <math.h>
#include <string.h>

#include "check.h"
#include "owt/busmap.h"
#include "owt/cfg.h"
#include "owt/dbc.h"
#include "owt/frame.h"
#include "owt/quantities.h"

#define DEG (M_PI / 180.0)

static int take_pitch_only(void *ctx, enum owt_busmap_dir dir, const struct owt_busmap_quantity *q,
                           const char *name)
{
    (void)dir;
    (void)q;
    int *calls = ctx;
    (*calls)++;
    return !strcmp(name, "pitch_rad[0]") || !strcmp(name, "pitch_cmd_collective_rad") ? 7 : -1;
}

static int bind_text(const struct owt_dbc *db, const char *yaml, const struct owt_busmap_opts *o,
                     struct owt_diag *d)
{
    struct owt_cfg *c = NULL;
    struct owt_busmap *bm = NULL;
    int rc = owt_cfg_parse(yaml, strlen(yaml), "map.yaml", &c, d);
    if (rc == 0)
        rc = owt_busmap_bind(db, owt_cfg_root(c), o, &bm, d);
    owt_busmap_free(&bm);
    owt_cfg_free(&c);
    return rc;
}

/* errors: strict refuses what selective leaves out; each names its line */
static void check_errors(const struct owt_dbc *db, const struct owt_busmap_opts *sel, int *calls)
{
    struct owt_diag d;
    struct owt_busmap *bm = NULL;
    const char *unknown = "tx:\n  - message: OWT_NacAcc\n    signals: {NacAccFA: no_such_q}\n";
    CHECK(bind_text(db, unknown, NULL, &d) == OWT_E_CONFIG);
    CHECK(d.line == 3 && strstr(d.msg, "'no_such_q' is not a model output or status quantity"));
    *calls = 0;
    CHECK_OK(bind_text(db, unknown, sel, &d));
    const char *nosig = "tx:\n  - message: OWT_State\n    signals: {Nope: \"pitch_rad[0]\"}\n";
    CHECK(bind_text(db, nosig, sel, &d) == OWT_E_CONFIG);
    CHECK(d.line == 3 && strstr(d.msg, "signal 'Nope' is not in message 'OWT_State'"));
    const char *unit = "tx:\n  - message: OWT_State\n    signals: {PitchAct1: rotor_speed_radps}\n";
    CHECK(bind_text(db, unit, NULL, &d) == OWT_E_CONFIG);
    CHECK(strstr(d.msg, "does not convert to the SI unit of 'rotor_speed_radps'") != NULL);
    const char *nomsg = "tx:\n  - message: OWT_NacAcc\nsync: NoSuch\n";
    CHECK(bind_text(db, nomsg, NULL, &d) == OWT_E_CONFIG);
    CHECK(d.line == 3 && strstr(d.msg, "message 'NoSuch' is not in the DBC"));
    CHECK(bind_text(db, "rx: []\n", NULL, &d) == OWT_E_CONFIG);
    CHECK(strstr(d.msg, "tx: expected a list of messages") != NULL);
    const char *dir = "tx: []\nrx:\n  - message: CTL_Pitch\n    signals: {PitchCmd: status.t_s}\n";
    CHECK(bind_text(db, dir, NULL, &d) == OWT_E_CONFIG);
    CHECK(strstr(d.msg, "'status.t_s' is not a command input") != NULL);

    /* a unit the table does not know: the factor given, for every client */
    const char *fac = "tx:\n  - message: OWT_State\n    signals:\n"
                      "      PitchAct1: {quantity: \"pitch_rad[0]\", factor: 2.5}\n";
    struct owt_cfg *fc = NULL;
    CHECK_OK(owt_cfg_parse(fac, strlen(fac), "fac.yaml", &fc, &d));
    for (int strict = 1; fc && strict >= 0; strict--) {
        *calls = 0;
        CHECK_OK(owt_busmap_bind(db, owt_cfg_root(fc), strict ? NULL : sel, &bm, &d));
        if (bm) {
            CHECK(bm->ntx == 1 && bm->tx[0].nsig == 1);
            CHECK_NEAR(bm->tx[0].sig[0].k, 2.5, 0);
        }
        owt_busmap_free(&bm);
    }
    owt_cfg_free(&fc);
    const char *badf = "tx:\n  - message: OWT_State\n    signals:\n"
                       "      PitchAct1: {quantity: \"pitch_rad[0]\", factor: 0}\n";
    CHECK(bind_text(db, badf, NULL, &d) == OWT_E_CONFIG);
    CHECK(d.line == 4 && strstr(d.msg, "factor must be a finite number") != NULL);
}

int main(void)
{
    char path[4096];
    struct owt_diag d;
    struct owt_dbc *db = NULL;
    struct owt_cfg *map = NULL;
    CHECK_OK(owt_dbc_load(check_source_path(path, sizeof path, "tests/bus/emu_test.dbc"), &db, &d));
    CHECK_OK(owt_cfg_load(check_source_path(path, sizeof path, "tests/bus/emu_test_busmap.yaml"),
                          &map, &d));
    if (!db || !map)
        return CHECK_DONE();

    /* names: every direction and kind, and back */
    struct owt_busmap_quantity q;
    CHECK_OK(owt_busmap_quantity("pitch_rad[1]", OWT_BUSMAP_TX, &q));
    CHECK(q.kind == OWT_BUSMAP_OUTPUT && !strcmp(owt_sim_outputs[q.index].field, "pitch_rad"));
    CHECK(!strcmp(owt_busmap_quantity_name(&q), owt_sim_outputs[q.index].name));
    CHECK_OK(owt_busmap_quantity("status.rx_repeats_count", OWT_BUSMAP_TX, &q));
    CHECK(q.kind == OWT_BUSMAP_STATUS && q.index == OWT_BUSMAP_ST_RX_REPEATS);
    CHECK(!strcmp(owt_busmap_quantity_name(&q), "status.rx_repeats_count"));
    CHECK_OK(owt_busmap_quantity("damper_force_ss_N", OWT_BUSMAP_RX, &q));
    CHECK(q.kind == OWT_BUSMAP_COMMAND && owt_sim_commands[q.index].index == 1);
    CHECK_OK(owt_busmap_quantity("damper_mode_index", OWT_BUSMAP_RX, &q));
    CHECK(q.kind == OWT_BUSMAP_CONTROL && q.index == OWT_BUSMAP_CTL_DAMPER_MODE);
    CHECK(owt_busmap_quantity("damper_mode_index", OWT_BUSMAP_TX, &q) == OWT_E_NOTFOUND);
    CHECK(owt_busmap_quantity("status.t_s", OWT_BUSMAP_RX, &q) == OWT_E_NOTFOUND);
    CHECK(q.kind == OWT_BUSMAP_NONE && !strcmp(owt_busmap_quantity_name(&q), "?"));

    /* strict: everything of the mapping, in its order */
    struct owt_busmap *bm = NULL;
    CHECK_OK(owt_busmap_bind(db, owt_cfg_root(map), NULL, &bm, &d));
    if (bm) {
        CHECK_EQ_I64(bm->ntx, 4);
        CHECK_EQ_I64(bm->nrx, 2);
        CHECK(bm->sync && !strcmp(bm->sync->name, "CTL_Sync"));
        CHECK(bm->heartbeat && !strcmp(bm->heartbeat->name, "CTL_Heartbeat"));
        const struct owt_busmap_message *st = &bm->tx[2];
        CHECK(!strcmp(st->m->name, "OWT_State") && st->has_e2e && st->nsig == 3);
        CHECK_EQ_I64(st->phase_ticks, 2);
        CHECK_NEAR(st->period_ms, st->m->cycle_time_ms, 0);
        CHECK_NEAR(st->sig[1].k, 1 / DEG, 1e-12);         /* PitchAct1 in deg */
        CHECK_NEAR(st->sig[2].k, 60 / (2 * M_PI), 1e-12); /* RotSpd in rpm */
        CHECK_NEAR(bm->tx[1].sig[0].k, 1e-3, 1e-15);      /* kNm */
        CHECK(bm->tx[3].sig[1].q.kind == OWT_BUSMAP_STATUS);
        CHECK(bm->rx[0].sig[0].q.kind == OWT_BUSMAP_CONTROL && bm->rx[0].sig[0].slot == -1);
        CHECK(owt_busmap_find_tx(bm, st->m->id) == st);
        CHECK(owt_busmap_find_tx(bm, 0x7ff) == NULL);
        CHECK(owt_busmap_find_tx(bm, st->m->id | FRAME_ERR) == NULL);
        /* SI in, SI out: 12.5 deg of pitch and 7.1 rpm through the DBC's scaling */
        struct frame f;
        owt_busmap_frame_init(st->m, &f);
        CHECK_EQ_I64(f.len, 16);
        CHECK_OK(owt_busmap_put(&st->sig[1], f.data, f.len, 12.5 * DEG, NULL));
        CHECK_OK(owt_busmap_put(&st->sig[2], f.data, f.len, 7.1 * 2 * M_PI / 60, NULL));
        double v = 0;
        CHECK_OK(owt_busmap_get(st, &st->sig[1], f.data, f.len, &v));
        CHECK_NEAR(v, 12.5 * DEG, 1e-4 * DEG);
        CHECK_OK(owt_busmap_get(st, &st->sig[2], f.data, f.len, &v));
        CHECK_NEAR(v, 7.1 * 2 * M_PI / 60, 1e-3 * 2 * M_PI / 60);
        CHECK(owt_busmap_get(st, &st->sig[2], f.data, 4, &v) < 0); /* payload too short */
    }
    owt_busmap_free(&bm);
    CHECK(bm == NULL);

    /* selective: only what the client takes; empty messages left out */
    int calls = 0;
    struct owt_busmap_opts sel = {.take = take_pitch_only, .ctx = &calls, .drop_empty = 1};
    CHECK_OK(owt_busmap_bind(db, owt_cfg_root(map), &sel, &bm, &d));
    if (bm) {
        CHECK_EQ_I64(bm->ntx, 1);
        CHECK_EQ_I64(bm->nrx, 1);
        CHECK(!strcmp(bm->tx[0].m->name, "OWT_State") && bm->tx[0].nsig == 1);
        CHECK_EQ_I64(bm->tx[0].sig[0].slot, 7);
        CHECK_EQ_I64(calls, 13); /* every known quantity of the mapping was offered */
    }
    owt_busmap_free(&bm);

    check_errors(db, &sel, &calls);

    owt_cfg_free(&map);
    owt_dbc_free(&db);
    return CHECK_DONE();
}
