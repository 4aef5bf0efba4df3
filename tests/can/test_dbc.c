/* test_dbc.c: the DBC reader and the signal codec against the shared material:
 * every DBC under tests/data/can/dbc loads (the three invalid-on-purpose files are
 * rejected naming their line), and every decode / decode_error / parse / parse_error vector
 * of dbc/cantools/vectors.json holds, with encode(expected) == data for round-trip vectors. */
#include <dirent.h>
#include <stdint.h>

#include "can/json_min.h"
#include "check.h"
#include "owt/dbc.h"
#include "owt/err.h"
#include "owt/frame.h"

static int unhex(const char *h, uint8_t *out, size_t max)
{
    size_t n = strlen(h) / 2;
    if (n > max)
        return -1;
    for (size_t i = 0; i < n; i++) {
        char b[3] = {h[2 * i], h[2 * i + 1], 0};
        out[i] = (uint8_t)strtoul(b, NULL, 16);
    }
    return (int)n;
}

static struct owt_dbc *load_data(const char *rel)
{
    char path[1024];
    struct owt_diag d;
    struct owt_dbc *db = NULL;
    int rc = owt_dbc_load(check_data_path(path, sizeof path, rel), &db, &d);
    if (rc) {
        char buf[1200];
        fprintf(stderr, "%s\n", owt_diag_format(&d, buf, sizeof buf));
    }
    CHECK_OK(rc);
    return db;
}

/* Is tests/data/can/dbc/<dir>/<name> one of the files rejected on purpose? vw_pq.dbc
 * (opendbc) has a signal outside its message (Lenkhilfe_1, 2 bytes, LH1_EPS_Diagmode at
 * bit 16 and on), which the reader refuses as cantools' strict mode does. */
static int invalid_on_purpose(const char *name)
{
    return !strcmp(name, "issue_199.dbc") || !strcmp(name, "issue_199_extended.dbc") ||
           !strcmp(name, "vw_pq.dbc");
}

static void test_load_all(void)
{
    static const char *const dirs[] = {"cantools", "opendbc", "savvycan"};
    int files = 0;
    size_t msgs = 0, sigs = 0;
    for (size_t k = 0; k < 3; k++) {
        char dpath[1024], rel[512];
        snprintf(rel, sizeof rel, "can/dbc/%s", dirs[k]);
        DIR *dir = opendir(check_data_path(dpath, sizeof dpath, rel));
        CHECK(dir != NULL);
        if (!dir)
            continue;
        struct dirent *e;
        while ((e = readdir(dir))) {
            size_t n = strlen(e->d_name);
            if (n < 4 || (strcmp(e->d_name + n - 4, ".dbc") && strcmp(e->d_name + n - 4, ".DBC")))
                continue;
            char fpath[1400];
            snprintf(fpath, sizeof fpath, "%s/%s", dpath, e->d_name);
            struct owt_dbc *db = NULL;
            struct owt_diag d;
            memset(&d, 0, sizeof d);
            int rc = owt_dbc_load(fpath, &db, &d);
            files++;
            if (invalid_on_purpose(e->d_name)) {
                CHECK_(rc == OWT_E_PARSE && d.line > 0 && db == NULL, "%s: rc %d line %d",
                       e->d_name, rc, d.line);
                continue;
            }
            char buf[1200];
            CHECK_(rc == 0, "%s", owt_diag_format(&d, buf, sizeof buf));
            if (rc)
                continue;
            msgs += owt_dbc_n_messages(db);
            for (size_t i = 0; i < owt_dbc_n_messages(db); i++) {
                const struct owt_dbc_message *m = owt_dbc_message_at(db, i);
                sigs += m->n_signals;
                CHECK(owt_dbc_find_id(db, m->id) == m);
                CHECK(owt_dbc_find_message(db, m->name) == m);
            }
            owt_dbc_free(&db);
            CHECK(db == NULL);
        }
        closedir(dir);
    }
    CHECK_EQ_I64(files, 58); /* README: 50 cantools + 6 opendbc + 2 savvycan */
    /* message and signal totals: the sum of the README's per-file "N msg/M sig" notes over
     * the 55 files that load (vehicle 217/462, gm 367/3210, tesla 44/572, ...; not vw_pq
     * 86/1331, see invalid_on_purpose()) */
    printf("loaded %zu messages, %zu signals\n", msgs, sigs);
    CHECK_EQ_I64(msgs, 893 - 86);
    CHECK_EQ_I64(sigs, 6160 - 1331);
}

static void test_invalid_messages(void)
{
    char path[1024];
    struct owt_dbc *db = NULL;
    struct owt_diag d;
    int rc =
        owt_dbc_load(check_data_path(path, sizeof path, "can/dbc/cantools/issue_199.dbc"), &db, &d);
    CHECK_EQ_I64(rc, OWT_E_PARSE);
    CHECK(strstr(d.msg,
                 "standard frame id 0x10630000 is more than 11 bits in message DriverDoorStatus") !=
          NULL);
    rc = owt_dbc_load(check_data_path(path, sizeof path, "can/dbc/cantools/issue_199_extended.dbc"),
                      &db, &d);
    CHECK_EQ_I64(rc, OWT_E_PARSE);
    CHECK(strstr(d.msg,
                 "extended frame id 0x7fffffff is more than 29 bits in message DriverDoorStatus") !=
          NULL);
    rc = owt_dbc_load(check_data_path(path, sizeof path, "can/dbc/opendbc/vw_pq.dbc"), &db, &d);
    CHECK_EQ_I64(rc, OWT_E_PARSE);
    CHECK_EQ_I64(d.line, 553);
    CHECK(strstr(d.msg, "signal LH1_EPS_Diagmode (start bit 16, 1 bits, @1) lies outside message "
                        "Lenkhilfe_1 of 2 bytes") != NULL);
    char buf[1200];
    printf("%s\n", owt_diag_format(&d, buf, sizeof buf));
}

/* Compare one expected JSON value with the decoded signal. */
static void check_value(const struct jdoc *j, int e, const struct owt_dbc_signal *s, uint64_t raw,
                        int scaling, int choices, const char *vid)
{
    const struct jnode *n = &j->v[e];
    if (n->kind == J_STR) {
        const char *label = owt_dbc_choice(s, raw);
        CHECK_(label && !strcmp(label, n->text), "%s %s: label %s, expected %s", vid, s->name,
               label ? label : "(none)", n->text);
        return;
    }
    if (choices && owt_dbc_choice(s, raw))
        CHECK_(0, "%s %s: decoded to a label, expected a number", vid, s->name);
    int is_int = !strpbrk(n->text, ".eE");
    if (!scaling) {
        CHECK_(owt_dbc_raw_signed(s, raw) == strtoll(n->text, NULL, 10), "%s %s raw", vid, s->name);
    } else if (is_int && s->factor == 1.0 && s->offset == 0.0 && s->valtype == OWT_DBC_INTEGER) {
        /* integers read exactly, also above 2^53 (Fas = 0xDEADBEEFDEADBEEF) */
        if (s->is_signed)
            CHECK_(owt_dbc_raw_signed(s, raw) == strtoll(n->text, NULL, 10), "%s %s", vid, s->name);
        else
            CHECK_(raw == strtoull(n->text, NULL, 10), "%s %s: %llu vs %s", vid, s->name,
                   (unsigned long long)raw, n->text);
    } else {
        /* the test values are Python float literals of the decoded double: 1e-12 relative
         * covers the last-digit rounding of the literal, nothing more */
        double want = strtod(n->text, NULL);
        CHECK_NEAR(owt_dbc_raw_to_phys(s, raw), want, 1e-12 * (fabs(want) > 1 ? fabs(want) : 1));
    }
}

static void test_vectors(void)
{
    char path[1024];
    struct jdoc j;
    if (jload(&j, check_data_path(path, sizeof path, "can/dbc/cantools/vectors.json"))) {
        CHECK_(0, "vectors.json does not load");
        return;
    }
    int vs = jget(&j, 0, "vectors");
    int n_decode = 0, n_err = 0, n_round = 0;
    for (int v = vs >= 0 ? j.v[vs].first : -1; v >= 0; v = j.v[v].next) {
        const char *kind = jstr(&j, v, "kind"), *vid = jstr(&j, v, "id");
        if (strcmp(kind, "decode") && strcmp(kind, "decode_error"))
            continue;
        char rel[512];
        snprintf(rel, sizeof rel, "can/dbc/cantools/%s", jstr(&j, v, "dbc"));
        struct owt_dbc *db = load_data(rel);
        if (!db)
            continue;
        uint32_t id = (uint32_t)strtoul(jstr(&j, v, "frame_id"), NULL, 16);
        if (jbool(&j, v, "extended", 0))
            id |= FRAME_EFF;
        const struct owt_dbc_message *m = owt_dbc_find_id(db, id);
        CHECK_(m && !strcmp(m->name, jstr(&j, v, "message")), "%s: message by id", vid);
        if (!m) {
            owt_dbc_free(&db);
            continue;
        }
        CHECK(owt_dbc_find_message(db, jstr(&j, v, "message")) == m);
        CHECK_EQ_U64(m->dbc_id, strtoull(jstr(&j, v, "dbc_message_id"), NULL, 10));
        CHECK_EQ_I64(m->size_B, strtol(jstr(&j, v, "dbc_dlc"), NULL, 10));
        uint8_t data[64];
        int len = unhex(jstr(&j, v, "data"), data, sizeof data);
        int opt = jget(&j, v, "options");
        int trunc = jbool(&j, opt, "allow_truncated", 0);
        int scaling = jbool(&j, opt, "scaling", 1);
        int choices = jbool(&j, opt, "decode_choices", 1);
        if (!strcmp(kind, "decode_error")) {
            /* the payload is shorter than the message: a strict decoder refuses it */
            CHECK(len < m->size_B);
            n_err++;
            owt_dbc_free(&db);
            continue;
        }
        n_decode++;
        CHECK(trunc || len >= m->size_B);
        int exp = jget(&j, v, "expected");
        int produced = 0;
        for (size_t i = 0; i < m->n_signals; i++) {
            const struct owt_dbc_signal *s = &m->signals[i];
            uint64_t raw;
            int present = owt_dbc_get_raw(s, data, (size_t)len, &raw) == 0 &&
                          owt_dbc_signal_active(m, s, data, (size_t)len);
            int e = jget(&j, exp, s->name);
            CHECK_(present == (e >= 0), "%s: signal %s present %d expected %d", vid, s->name,
                   present, e >= 0);
            if (!present || e < 0)
                continue;
            produced++;
            check_value(&j, e, s, raw, scaling, choices, vid);
        }
        CHECK_EQ_I64(produced, j.v[exp].n);
        if (jbool(&j, v, "roundtrip", 0) && !trunc) {
            /* encode the expected values back (unused bits zero, as cantools pads) */
            uint8_t out[64];
            memset(out, 0, sizeof out);
            for (size_t i = 0; i < m->n_signals; i++) {
                const struct owt_dbc_signal *s = &m->signals[i];
                int e = jget(&j, exp, s->name);
                if (e < 0)
                    continue;
                const struct jnode *n = &j.v[e];
                uint64_t raw = 0;
                if (n->kind == J_STR) {
                    for (size_t c = 0; c < s->n_choices; c++)
                        if (!strcmp(s->choices[c].label, n->text))
                            raw = (uint64_t)s->choices[c].value;
                } else if (!scaling || (!strpbrk(n->text, ".eE") && s->factor == 1.0 &&
                                        s->offset == 0.0 && s->valtype == OWT_DBC_INTEGER)) {
                    raw = n->text[0] == '-' ? (uint64_t)strtoll(n->text, NULL, 10)
                                            : strtoull(n->text, NULL, 10);
                } else {
                    int sat = -1;
                    CHECK_OK(owt_dbc_phys_to_raw(s, strtod(n->text, NULL), &raw, &sat));
                    CHECK_EQ_I64(sat, 0);
                }
                CHECK_OK(owt_dbc_put_raw(s, out, (size_t)len, raw));
            }
            CHECK_(!memcmp(out, data, (size_t)len), "%s: encode(expected) != data", vid);
            n_round++;
        }
        owt_dbc_free(&db);
    }
    CHECK_EQ_I64(n_decode, 25); /* README: 25 decode, 2 decode_error vectors */
    CHECK_EQ_I64(n_err, 2);
    printf("decode vectors %d, round trips %d\n", n_decode, n_round);
    jfree(&j);
}

static const struct owt_dbc_signal *sig(const struct owt_dbc_message *m, const char *name)
{
    const struct owt_dbc_signal *s = owt_dbc_find_signal(m, name);
    CHECK_(s != NULL, "signal %s", name);
    return s;
}

/* Does s become active for mux value v of its parent? */
static int enabled_by(const struct owt_dbc_signal *s, uint64_t v)
{
    for (size_t i = 0; i < s->n_mux_ranges; i++)
        if (v >= s->mux_ranges[i].lo && v <= s->mux_ranges[i].hi)
            return 1;
    return 0;
}

static void test_parse_vectors(void)
{
    struct owt_dbc *db = load_data("can/dbc/cantools/issue_207_sig_plus.dbc");
    if (db) {
        const struct owt_dbc_message *m = owt_dbc_message_at(db, 0);
        for (size_t i = 0; i < m->n_signals; i++) {
            CHECK_NEAR(m->signals[i].min, -128, 0);
            CHECK_NEAR(m->signals[i].max, 127, 0);
        }
        owt_dbc_free(&db);
    }
    db = load_data("can/dbc/cantools/issue_184_extended_mux_multiple_values.dbc");
    if (db) {
        const struct owt_dbc_message *m = owt_dbc_message_at(db, 0);
        const struct owt_dbc_signal *mux = sig(m, "MUX"), *a = sig(m, "muxed_0_3_4_5");
        const struct owt_dbc_signal *b = sig(m, "muxed_1"), *c = sig(m, "muxed_2");
        if (mux && a && b && c) {
            size_t im = owt_dbc_signal_index(m, mux);
            CHECK(mux->is_mux_switch && mux->mux_parent < 0);
            CHECK(a->mux_parent == (int)im && b->mux_parent == (int)im && c->mux_parent == (int)im);
            static const int want_a[6] = {1, 0, 0, 1, 1, 1};
            for (uint64_t v = 0; v < 6; v++) {
                CHECK_EQ_I64(enabled_by(a, v), want_a[v]);
                CHECK_EQ_I64(enabled_by(b, v), v == 1);
                CHECK_EQ_I64(enabled_by(c, v), v == 2);
            }
        }
        owt_dbc_free(&db);
    }
    db = load_data("can/dbc/cantools/issue_184_extended_mux_cascaded.dbc");
    if (db) {
        const struct owt_dbc_message *m = owt_dbc_message_at(db, 0);
        const struct owt_dbc_signal *ma = sig(m, "MUX_A"), *mb = sig(m, "muxed_A_2_MUX_B");
        const struct owt_dbc_signal *a1 = sig(m, "muxed_A_1"), *b0 = sig(m, "muxed_B_0"),
                                    *b1 = sig(m, "muxed_B_1");
        if (ma && mb && a1 && b0 && b1) {
            int ia = (int)owt_dbc_signal_index(m, ma), ib = (int)owt_dbc_signal_index(m, mb);
            CHECK(mb->is_mux_switch && mb->is_muxed && mb->mux_parent == ia && enabled_by(mb, 2) &&
                  !enabled_by(mb, 1));
            CHECK(a1->mux_parent == ia && enabled_by(a1, 1));
            CHECK(b0->mux_parent == ib && enabled_by(b0, 0) && !enabled_by(b0, 1));
            CHECK(b1->mux_parent == ib && enabled_by(b1, 1));
            /* the cascade as a whole: MUX_A = 2 and MUX_B = 1 selects muxed_B_1 only */
            uint8_t d[8] = {2, 1, 0, 0, 0, 0, 0, 0};
            CHECK(owt_dbc_signal_active(m, b1, d, 8));
            CHECK(!owt_dbc_signal_active(m, b0, d, 8));
            CHECK(!owt_dbc_signal_active(m, a1, d, 8));
            d[0] = 1; /* MUX_B itself deselected: its children are too, whatever byte 1 says */
            CHECK(!owt_dbc_signal_active(m, b1, d, 8));
            CHECK(owt_dbc_signal_active(m, a1, d, 8));
        }
        owt_dbc_free(&db);
    }
    db = load_data("can/dbc/cantools/multiplex.dbc");
    if (db) {
        const struct owt_dbc_message *m = owt_dbc_find_message(db, "Message1");
        CHECK(m != NULL);
        if (m) {
            static const char *const all3[] = {"BIT_J", "BIT_C", "BIT_G", "BIT_L"};
            static const char *const only24[] = {"BIT_A", "BIT_K", "BIT_E", "BIT_D",
                                                 "BIT_B", "BIT_H", "BIT_F"};
            for (int i = 0; i < 4; i++) {
                const struct owt_dbc_signal *s = sig(m, all3[i]);
                CHECK(s && enabled_by(s, 8) && enabled_by(s, 16) && enabled_by(s, 24) &&
                      !enabled_by(s, 0));
            }
            for (int i = 0; i < 7; i++) {
                const struct owt_dbc_signal *s = sig(m, only24[i]);
                CHECK(s && enabled_by(s, 24) && !enabled_by(s, 8) && !enabled_by(s, 16));
            }
        }
        owt_dbc_free(&db);
    }
}

static void test_attributes(void)
{
    struct owt_dbc *db = load_data("can/dbc/cantools/foobar.dbc");
    if (db) {
        const struct owt_dbc_message *foo = owt_dbc_find_message(db, "Foo");
        const struct owt_dbc_message *fum = owt_dbc_find_message(db, "Fum");
        const struct owt_dbc_message *fd = owt_dbc_find_message(db, "CanFd");
        CHECK(foo && fum && fd);
        if (foo && fum && fd) {
            CHECK_EQ_I64(foo->cycle_time_ms, 100); /* BA_DEF_DEF_ GenMsgCycleTime 100 */
            CHECK_EQ_I64(fum->cycle_time_ms, 1);   /* BA_ ... 2147558193 1 */
            CHECK_STR(owt_dbc_msg_attr(db, foo, "VFrameFormat"), "ExtendedCAN"); /* index 1 */
            CHECK_STR(owt_dbc_msg_attr(db, fd, "VFrameFormat"), "ExtendedCAN_FD");
            CHECK(!foo->is_fd && fd->is_fd);
            CHECK_STR(foo->comment, "Foo.");
            CHECK_STR(sig(foo, "Bar")->comment, "Bar.");
            CHECK_EQ_I64(sig(foo, "Bar")->valtype, OWT_DBC_FLOAT32);
            CHECK_STR(sig(foo, "Foo")->unit, "degK");
            CHECK_STR(owt_dbc_net_attr(db, "BusType"), "CAN FD");
            /* Motorola float32 (Bar: 24|32@0-, factor 0.1): 1.5 m -> float 15.0 = 0x41700000,
             * MSB at sawtooth bit 24 = linear bit 31, so the bits run from byte 3 bit 0 on */
            const struct owt_dbc_signal *bar = sig(foo, "Bar");
            uint8_t p[8] = {0};
            double back = 0;
            CHECK_OK(owt_dbc_encode(bar, p, 8, 1.5, NULL));
            uint64_t raw = 0;
            CHECK_OK(owt_dbc_get_raw(bar, p, 8, &raw));
            CHECK_EQ_U64(raw, 0x41700000u);
            CHECK_EQ_I64(p[3], 0x00); /* bit 0 of byte 3 = the float's sign bit (0) */
            CHECK_EQ_I64(p[4], 0x82); /* next 8 bits: 1000 0010 (exponent bits) */
            CHECK_EQ_I64(p[5], 0xE0);
            CHECK_OK(owt_dbc_decode(foo, bar, p, 8, &back));
            CHECK_NEAR(back, 1.5, 1e-15);
            CHECK_STR(owt_dbc_net_attr(db, "DBName"), "TheBusName");
            CHECK(owt_dbc_msg_attr(db, foo, "NoSuchAttr") == NULL);
        }
        owt_dbc_free(&db);
    }
    db = load_data("can/dbc/cantools/mod_name_len_src.dbc");
    if (db) {
        const struct owt_dbc_message *m = owt_dbc_message_at(db, 0);
        CHECK(strlen(m->name) > 32 && strlen(m->short_name) <= 32);
        CHECK(owt_dbc_find_message(db, m->short_name) == m);
        CHECK(m->n_signals == 1 && strlen(m->signals[0].name) > 32);
        printf("long names: %s / %s\n", m->name, m->signals[0].name);
        owt_dbc_free(&db);
    }
    db = load_data("can/dbc/cantools/open_actuator.dbc");
    if (db) {
        int multi = 0;
        for (size_t i = 0; i < owt_dbc_n_messages(db); i++) {
            const struct owt_dbc_message *m = owt_dbc_message_at(db, i);
            for (size_t k = 0; k < m->n_signals; k++)
                if (strchr(m->signals[k].comment, '\n') && strchr(m->signals[k].comment, ';'))
                    multi++;
        }
        CHECK(multi > 0); /* multi-line comments with ';' inside stay one string */
        owt_dbc_free(&db);
    }
    db = load_data("can/dbc/cantools/bus_comment_bare.dbc");
    if (db) {
        CHECK(strlen(owt_dbc_comment(db)) > 0);
        owt_dbc_free(&db);
    }
    db = load_data("can/dbc/cantools/fd_test.dbc");
    if (db) {
        int brs = 0, fd = 0;
        for (size_t i = 0; i < owt_dbc_n_messages(db); i++) {
            fd += owt_dbc_message_at(db, i)->is_fd;
            brs += owt_dbc_message_at(db, i)->brs;
        }
        printf("fd_test: %d FD messages, %d with BRS\n", fd, brs);
        CHECK(fd > 0 && brs > 0);
        owt_dbc_free(&db);
    }
}

static const char synthetic[] = "VERSION \"x\"\r\n"
                                "BO_ 100 Dbl: 8 ECU // trailing comment\r\n"
                                " SG_ D : 0|64@1- (2,1) [0|0] \"m\" ECU\r\n"
                                "BO_ 101 Sat: 2 ECU\n"
                                "\tSG_ U : 7|12@0+ (0.5,-10) [-10|100] \"N\" A,B\n"
                                "  SG_ S : 8|4@1- (1,0) [0|0] \"\" A\n"
                                "CM_ SG_ 101 U \"say \\\"hi\\\"\n second line; with semicolon\";\n"
                                "CM_ BO_ 101 \"// not a comment\"; // a comment \"with quote\n"
                                "SIG_VALTYPE_ 100 D : 2;\n"
                                "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 10000;\n"
                                "BA_ \"GenMsgCycleTime\" BO_ 101 20;\n"
                                "UNKNOWN_SECTION_ foo bar \"baz;\" ;\n"
                                "VAL_ 101 S -1 \"minus one\" 7 \"seven\" ;\n";

static void test_synthetic(void)
{
    struct owt_dbc *db = NULL;
    struct owt_diag d;
    CHECK_OK(owt_dbc_parse(synthetic, sizeof synthetic - 1, "mem.dbc", &db, &d));
    if (!db)
        return;
    const struct owt_dbc_message *m = owt_dbc_find_id(db, 100);
    const struct owt_dbc_signal *s = m ? sig(m, "D") : NULL;
    if (s) {
        /* double: bits reinterpreted, then * 2 + 1 */
        double x = -1234.5678;
        uint64_t bits;
        memcpy(&bits, &x, 8);
        uint8_t data[8];
        for (int i = 0; i < 8; i++)
            data[i] = (uint8_t)(bits >> (8 * i));
        double phys;
        CHECK_OK(owt_dbc_decode(m, s, data, 8, &phys));
        CHECK_EQ_U64(*(volatile double *)&phys == x * 2 + 1, 1);
        uint8_t out[8] = {0};
        CHECK_OK(owt_dbc_encode(s, out, 8, x * 2 + 1, NULL));
        CHECK(!memcmp(out, data, 8));
    }
    m = owt_dbc_find_id(db, 101);
    CHECK(m && m->cycle_time_ms == 20);
    const struct owt_dbc_signal *u = m ? sig(m, "U") : NULL, *sg = m ? sig(m, "S") : NULL;
    if (u && sg) {
        CHECK_STR(u->comment, "say \"hi\"\n second line; with semicolon");
        CHECK_STR(u->receivers, "A,B");
        CHECK_STR(m->comment, "// not a comment");
        CHECK_EQ_I64(u->last_byte, 1);
        uint8_t data[2] = {0, 0};
        int sat = 0;
        /* 45.3 N: (45.3 + 10) / 0.5 = 110.6 -> 111 (round to nearest) */
        CHECK_OK(owt_dbc_encode(u, data, 2, 45.3, &sat));
        CHECK_EQ_I64(sat, 0);
        uint64_t raw;
        CHECK_OK(owt_dbc_get_raw(u, data, 2, &raw));
        CHECK_EQ_U64(raw, 111);
        /* Motorola 12 bits from bit 7: byte 0 holds raw >> 4, high nibble of byte 1 the rest */
        CHECK_EQ_I64(data[0], 111 >> 4);
        CHECK_EQ_I64(data[1] >> 4, 111 & 15);
        CHECK_OK(owt_dbc_encode(u, data, 2, 1e9, &sat)); /* above [..|100]: saturated */
        CHECK_EQ_I64(sat, 1);
        double phys;
        CHECK_OK(owt_dbc_decode(m, u, data, 2, &phys));
        CHECK_NEAR(phys, 100, 0);
        CHECK_EQ_I64(owt_dbc_encode(u, data, 2, NAN, &sat), OWT_E_RANGE);
        CHECK_EQ_I64(owt_dbc_encode(u, data, 1, 0, &sat), OWT_E_RANGE); /* does not fit */
        /* signed 4 bits, no range: the raw field saturates at -8..7 */
        CHECK_OK(owt_dbc_encode(sg, data, 2, -100, &sat));
        CHECK_EQ_I64(sat, 1);
        CHECK_OK(owt_dbc_get_raw(sg, data, 2, &raw));
        CHECK_EQ_I64(owt_dbc_raw_signed(sg, raw), -8);
        CHECK_OK(owt_dbc_encode(sg, data, 2, -1, &sat));
        CHECK_OK(owt_dbc_get_raw(sg, data, 2, &raw));
        CHECK_STR(owt_dbc_choice(sg, raw), "minus one");
        /* U's bits were left alone by the writes to S (byte 1 high nibble) */
        CHECK_OK(owt_dbc_decode(m, u, data, 2, &phys));
        CHECK_NEAR(phys, 100, 0);
    }
    owt_dbc_free(&db);

    /* errors name the line */
    static const char bad1[] =
        "BO_ 1 A: 8 X\n SG_ a : 0|8@1+ (1,0) [0|0] \"\" X\n SG_ b : 0|8@2+ (1,0) [0|0] \"\" X\n";
    CHECK_EQ_I64(owt_dbc_parse(bad1, sizeof bad1 - 1, "bad1.dbc", &db, &d), OWT_E_PARSE);
    CHECK_EQ_I64(d.line, 3);
    static const char bad2[] = "\n\nBO_ 2048 A: 8 X\n";
    CHECK_EQ_I64(owt_dbc_parse(bad2, sizeof bad2 - 1, "bad2.dbc", &db, &d), OWT_E_PARSE);
    CHECK_EQ_I64(d.line, 3);
    static const char bad3[] = "CM_ \"open string\n\n";
    CHECK_EQ_I64(owt_dbc_parse(bad3, sizeof bad3 - 1, "bad3.dbc", &db, &d), OWT_E_PARSE);
    CHECK_EQ_I64(d.line, 1);
    static const char bad4[] = "BO_ 1 A: 8 X\n SG_ a : 60|4@1+ (1,0) [0|0] \"\" X\nBO_ 1 B: 8 X\n";
    CHECK_EQ_I64(owt_dbc_parse(bad4, sizeof bad4 - 1, "bad4.dbc", &db, &d), OWT_E_PARSE);
    CHECK_EQ_I64(d.line, 3); /* duplicate id */
    static const char bad5[] = "BO_ 1 A: 8 X\n SG_ a : 506|8@1+ (1,0) [0|0] \"\" X\n";
    CHECK_EQ_I64(owt_dbc_parse(bad5, sizeof bad5 - 1, "bad5.dbc", &db, &d), OWT_E_PARSE);
    CHECK_EQ_I64(d.line, 2); /* past byte 63 */
    static const char bad6[] = "BO_ 1 A: 8 X\n SG_ a m1 : 0|8@1+ (1,0) [0|0] \"\" X\n";
    CHECK_EQ_I64(owt_dbc_parse(bad6, sizeof bad6 - 1, "bad6.dbc", &db, &d), OWT_E_PARSE);
    CHECK_EQ_I64(d.line, 2); /* muxed without multiplexer */
    CHECK(db == NULL);
}

/* Many messages, attributes assigned twice (the last wins), comments by id and name: the
 * hashed lookups of the parser find the right objects. */
static void test_many(void)
{
    enum { N = 5000 };
    size_t cap = (size_t)N * 400 + 256, o = 0; /* ~280 bytes per message below */
    char *t = malloc(cap);
    o += (size_t)snprintf(t + o, cap - o,
                          "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 100000;\n"
                          "BA_DEF_ SG_ \"SigType\" STRING;\n");
    for (int i = 0; i < N; i++) {
        unsigned id = i < 2048 ? (unsigned)i : (unsigned)i | 0x80000000u;
        o += (size_t)snprintf(t + o, cap - o,
                              "BO_ %u M%d: 8 X\n SG_ A%d : 0|8@1+ (1,0) [0|0] \"\" X\n"
                              " SG_ B%d : 8|8@1+ (1,0) [0|0] \"\" X\n",
                              id, i, i, i);
    }
    for (int i = N - 1; i >= 0; i--) {
        unsigned id = i < 2048 ? (unsigned)i : (unsigned)i | 0x80000000u;
        o += (size_t)snprintf(
            t + o, cap - o,
            "BA_ \"GenMsgCycleTime\" BO_ %u 1;\nBA_ \"GenMsgCycleTime\" BO_ %u %d;\n"
            "CM_ SG_ %u B%d \"b%d\";\nBA_ \"SigType\" SG_ %u A%d \"a%d\";\n",
            id, id, i + 1, id, i, i, id, i, i);
    }
    struct owt_dbc *db = NULL;
    struct owt_diag d;
    CHECK_OK(owt_dbc_parse(t, o, "many.dbc", &db, &d));
    free(t);
    if (!db)
        return;
    CHECK_EQ_I64(owt_dbc_n_messages(db), N);
    int ok = 1;
    for (int i = 0; i < N; i++) {
        const struct owt_dbc_message *m = owt_dbc_message_at(db, (size_t)i);
        char b[32], a[32];
        snprintf(b, sizeof b, "b%d", i);
        snprintf(a, sizeof a, "a%d", i);
        ok &= m->cycle_time_ms == i + 1 && m->n_attrs == 1;
        ok &= m->n_signals == 2 && !strcmp(m->signals[1].comment, b) && !m->signals[0].comment[0];
        const char *st = owt_dbc_sig_attr(db, &m->signals[0], "SigType");
        ok &= st && !strcmp(st, a) && m->signals[1].n_attrs == 0;
        ok &= owt_dbc_find_id(db, i < 2048 ? (uint32_t)i : FRAME_EFF | (uint32_t)i) == m;
    }
    CHECK(ok);
    owt_dbc_free(&db);
}

int main(void)
{
    test_many();
    test_load_all();
    test_invalid_messages();
    test_vectors();
    test_parse_vectors();
    test_attributes();
    test_synthetic();
    return CHECK_DONE();
}
