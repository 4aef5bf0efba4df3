/* test_canlog.c: every log under tests/data/can/logs: candump logs read with the right
 * frame counts and rewritten byte for byte by our writer; each python-can ASC file yields
 * the frames of its asc2log conversion (two documented differences); cantools log lines;
 * strict errors name file:line, lenient mode skips and counts. */
#include <stdint.h>

#include "can/json_min.h"
#include "check.h"
#include "owt/canlog.h"
#include "owt/err.h"
#include "owt/frame.h"

#define MAX_REC 8192

static int read_all(const char *path, enum owt_canlog_format fmt, int flags,
                    struct owt_canlog_rec *recs, size_t max, struct owt_diag *d, size_t *bad)
{
    struct owt_canlog_reader *r = NULL;
    int rc = owt_canlog_open(path, fmt, flags, &r, d);
    if (rc)
        return rc;
    size_t n = 0;
    while (n < max && (rc = owt_canlog_next(r, &recs[n], d)) == 1)
        n++;
    if (bad)
        *bad = owt_canlog_n_bad(r);
    owt_canlog_close(&r);
    return rc < 0 ? rc : (int)n;
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    *len = fread(b, 1, (size_t)n, f);
    b[*len] = 0;
    fclose(f);
    return b;
}

/* Rewrite recs with our writer and compare with the file's bytes. */
static void check_rewrite(const char *path, const struct owt_canlog_rec *recs, int n)
{
    char *buf = NULL;
    size_t blen = 0;
    FILE *mem = open_memstream(&buf, &blen);
    struct owt_canlog_writer w;
    owt_canlog_writer_init(&w, mem);
    for (int i = 0; i < n; i++)
        CHECK_OK(owt_canlog_write(&w, &recs[i].f, recs[i].iface, recs[i].dir));
    CHECK_OK(owt_canlog_flush(&w));
    fclose(mem);
    size_t flen = 0;
    char *orig = slurp(path, &flen);
    CHECK_(orig && flen == blen && !memcmp(orig, buf, blen),
           "%s: rewrite differs (%zu vs %zu bytes)", path, blen, flen);
    free(orig);
    free(buf);
}

static struct owt_canlog_rec recs[MAX_REC], recs2[MAX_REC];

static void test_candump_files(void)
{
    static const struct {
        const char *rel;
        int frames;
    } logs[] = {
        {"can/logs/icsim/sample-can.log", 6158},
        {"can/logs/asc2log/test_CanMessage.log", 2},
        {"can/logs/asc2log/test_CanFdMessage.log", 3},
        {"can/logs/asc2log/test_CanRemoteMessage.log", 1},
        {"can/logs/asc2log/test_CanErrorFrames.log", 3},
        {"can/logs/asc2log/issue_1299.log", 4},
    }; /* frame counts: README "Derived files" table and the ICSim row */
    for (size_t i = 0; i < sizeof logs / sizeof logs[0]; i++) {
        char path[1024];
        struct owt_diag d;
        check_data_path(path, sizeof path, logs[i].rel);
        int n = read_all(path, OWT_CANLOG_AUTO, 0, recs, MAX_REC, &d, NULL);
        CHECK_(n == logs[i].frames, "%s: %d frames, expected %d", logs[i].rel, n, logs[i].frames);
        if (n > 0)
            check_rewrite(path, recs, n);
    }
    char path[1024];
    struct owt_diag d;
    int n = read_all(check_data_path(path, sizeof path, "can/logs/icsim/sample-can.log"),
                     OWT_CANLOG_CANDUMP, 0, recs, MAX_REC, &d, NULL);
    if (n == 6158) {
        /* first line: (1398128223.803317) can0 166#D0320009 */
        CHECK_EQ_I64(recs[0].f.t_ns, 1398128223803317000LL);
        CHECK_STR(recs[0].iface, "can0");
        CHECK_EQ_I64(recs[0].f.id, 0x166);
        CHECK_EQ_I64(recs[0].f.len, 4);
        CHECK_EQ_I64(recs[0].f.data[0], 0xD0);
        CHECK_EQ_I64(recs[0].line, 1);
        int classic_std = 0;
        for (int i = 0; i < n; i++)
            classic_std += !(recs[i].f.id & ~FRAME_SFF_MASK) && !recs[i].f.flags &&
                           recs[i].f.len >= 1 && recs[i].f.len <= 8 && frame_check(&recs[i].f) == 0;
        CHECK_EQ_I64(classic_std, 6158); /* README: 6158 classic standard frames, 1-8 bytes */
    }
}

static void check_same(const struct owt_canlog_rec *a, const struct owt_canlog_rec *b,
                       const char *what, int compare_time)
{
    CHECK_(a->f.id == b->f.id && a->f.len == b->f.len && a->f.flags == b->f.flags &&
               a->f.len8_dlc == b->f.len8_dlc && !memcmp(a->f.data, b->f.data, a->f.len),
           "%s line %d: frame differs from asc2log line %d", what, a->line, b->line);
    CHECK_STR(a->iface, b->iface);
    CHECK_EQ_I64(a->dir, b->dir);
    if (compare_time)
        CHECK_EQ_I64(a->f.t_ns, b->f.t_ns);
}

static void test_asc_vs_asc2log(void)
{
    static const char *const names[] = {"test_CanMessage", "test_CanFdMessage",
                                        "test_CanRemoteMessage", "test_CanErrorFrames",
                                        "issue_1299"};
    for (size_t i = 0; i < 5; i++) {
        char rel[256], pa[1024], pl[1024];
        struct owt_diag d;
        snprintf(rel, sizeof rel, "can/logs/python-can/%s.asc", names[i]);
        check_data_path(pa, sizeof pa, rel);
        snprintf(rel, sizeof rel, "can/logs/asc2log/%s.log", names[i]);
        check_data_path(pl, sizeof pl, rel);
        int na = read_all(pa, OWT_CANLOG_AUTO, 0, recs, MAX_REC, &d, NULL);
        int nl = read_all(pl, OWT_CANLOG_AUTO, 0, recs2, MAX_REC, &d, NULL);
        char buf[1200];
        CHECK_(na >= 0, "%s", owt_diag_format(&d, buf, sizeof buf));
        if (!strcmp(names[i], "test_CanRemoteMessage")) {
            /* asc2log drops the two remote frames written without a DLC ("2 100 Rx r"); we
             * return them with length 0, then the frame asc2log keeps */
            CHECK_EQ_I64(na, 3);
            CHECK_EQ_I64(nl, 1);
            if (na == 3 && nl == 1) {
                CHECK_EQ_I64(recs[0].f.id, FRAME_RTR | 0x100);
                CHECK_EQ_I64(recs[0].f.len, 0);
                CHECK_STR(recs[0].iface, "can1");
                CHECK_EQ_I64(recs[1].f.id, FRAME_RTR | 0x200);
                CHECK_EQ_I64(recs[1].dir, 'T');
                check_same(&recs[2], &recs2[0], names[i], 1);
            }
            continue;
        }
        CHECK_(na == nl, "%s: %d frames, asc2log %d", names[i], na, nl);
        for (int k = 0; k < na && k < nl; k++) {
            int same_time = 1;
            if (!strcmp(names[i], "test_CanMessage") && k == 0) {
                /* "2.5010": asc2log reads the fraction as 5010 us (the file's first stamp has
                 * 6 digits); it is 2.501 s, so we are 0.495990 s later than asc2log */
                CHECK_EQ_I64(recs[k].f.t_ns - recs2[k].f.t_ns, 495990000);
                same_time = 0;
            }
            check_same(&recs[k], &recs2[k], names[i], same_time);
        }
    }
    /* single_frame.asc has no asc2log conversion (its "d 40" is no classic DLC): one 64-byte
     * frame, bytes 00..3F, id 0x123 extended */
    char pa[1024];
    struct owt_diag d;
    int n = read_all(check_data_path(pa, sizeof pa, "can/logs/python-can/single_frame.asc"),
                     OWT_CANLOG_AUTO, 0, recs, MAX_REC, &d, NULL);
    CHECK_EQ_I64(n, 1);
    if (n == 1) {
        CHECK_EQ_I64(recs[0].f.id, FRAME_EFF | 0x123);
        CHECK_EQ_I64(recs[0].f.len, 64);
        CHECK(recs[0].f.flags & FRAME_FD);
        int ok = 1;
        for (int i = 0; i < 64; i++)
            ok &= recs[0].f.data[i] == i;
        CHECK(ok);
        /* date Sat Sep 30 15:06:13.191 2017 (UTC) + 0 s */
        CHECK_EQ_I64(recs[0].f.t_ns, 1506783973191000000LL);
    }
}

static void test_log_lines(void)
{
    char path[1024];
    struct jdoc j;
    CHECK(jload(&j, check_data_path(path, sizeof path, "can/logs/candump-line-vectors.json")) == 0);
    int ll = jget(&j, 0, "log_lines");
    int count = 0;
    for (int v = ll >= 0 ? j.v[ll].first : -1; v >= 0; v = j.v[v].next) {
        const char *line = jstr(&j, v, "line");
        int e = jget(&j, v, "expected");
        struct owt_canlog_rec r;
        char why[128];
        CHECK_EQ_I64(owt_candump_parse_line(line, strlen(line), &r, why, sizeof why), 1);
        CHECK_STR(r.iface, jstr(&j, e, "interface"));
        CHECK_EQ_I64(r.f.id & FRAME_EFF_MASK, strtoul(jstr(&j, e, "can_id"), NULL, 16));
        if (jget(&j, e, "extended") >= 0)
            CHECK_EQ_I64(!!(r.f.id & FRAME_EFF), jbool(&j, e, "extended", 0));
        CHECK_EQ_I64(r.f.len, strtol(jstr(&j, e, "len"), NULL, 10));
        int64_t ns = strtoll(jstr(&j, e, "timestamp_sec"), NULL, 10) * 1000000000LL +
                     strtoll(jstr(&j, e, "timestamp_usec"), NULL, 10) * 1000LL;
        CHECK_EQ_I64(r.f.t_ns, ns);
        char hex[130];
        for (int i = 0; i < r.f.len; i++)
            snprintf(hex + 2 * i, 3, "%02X", r.f.data[i]);
        hex[2 * r.f.len] = 0;
        CHECK_STR(hex, jstr(&j, e, "data"));
        count++;
    }
    CHECK_EQ_I64(count, 3);
    jfree(&j);
}

static void test_errors(void)
{
    struct owt_canlog_rec r;
    char why[128];
    /* comments and the cantools ERROR line */
    CHECK_EQ_I64(owt_candump_parse_line("", 0, &r, why, sizeof why), 0);
    CHECK_EQ_I64(owt_candump_parse_line("DROPCOUNT: dropped 3", 20, &r, why, sizeof why), 0);
    /* canplayer takes an indented line for a comment; it is a frame here (issue 19: a log
     * of indented lines played "0 frames" without a word) */
    CHECK_EQ_I64(owt_candump_parse_line(" (1.000000) can0 123#11", 23, &r, why, sizeof why), 1);
    CHECK_EQ_I64(r.f.id, 0x123);
    /* a CAN FD frame of 65 data bytes is an error, not the first 64 (can-utils truncates) */
    {
        char l65[200] = "(1.000000) can0 123##0";
        for (int i = 0; i < 65; i++)
            strcat(l65, "AB");
        CHECK_EQ_I64(owt_candump_parse_line(l65, strlen(l65), &r, why, sizeof why), OWT_E_PARSE);
        CHECK(strstr(why, "65 data bytes") != NULL);
        l65[strlen(l65) - 2] = 0; /* 64: fine */
        CHECK_EQ_I64(owt_candump_parse_line(l65, strlen(l65), &r, why, sizeof why), 1);
        CHECK_EQ_I64(r.f.len, 64);
    }
    const char *err = "(1594172462.127684) vcan0 ERROR";
    CHECK_EQ_I64(owt_candump_parse_line(err, strlen(err), &r, why, sizeof why), OWT_E_PARSE);
    const char *dec = "(1.5) can0 123#11";
    CHECK_EQ_I64(owt_candump_parse_line(dec, strlen(dec), &r, why, sizeof why), OWT_E_PARSE);
    const char *ns9 = "(1436509052.249713123) can0 123#11 R extra";
    CHECK_EQ_I64(owt_candump_parse_line(ns9, strlen(ns9), &r, why, sizeof why), 1);
    CHECK_EQ_I64(r.f.t_ns, 1436509052249713123LL);
    CHECK_EQ_I64(r.dir, 'R');
    /* fuzz finding: a NUL byte as interface name would be lost on rewrite */
    static const char nulif[] = "(1.000000) \0x 123#11";
    CHECK_EQ_I64(owt_candump_parse_line(nulif, sizeof nulif - 1, &r, why, sizeof why), OWT_E_PARSE);
    const char *longif = "(1.000000) abcdefghijklmnop 123#11";
    CHECK_EQ_I64(owt_candump_parse_line(longif, strlen(longif), &r, why, sizeof why), OWT_E_PARSE);

    char tmp[] = "/tmp/owt_canlog_XXXXXX";
    int fd = mkstemp(tmp);
    FILE *f = fdopen(fd, "w");
    fputs("# comment\n(1.000000) can0 123#11\n(2.000000) can0 12#34\n(3.000000) can0 7FF#\n", f);
    for (int i = 0; i < OWT_CANLOG_LINE_MAX + 10; i++)
        fputc('(', f);
    fputs("\n(4.000000) can0 001#01\n", f);
    fclose(f);
    struct owt_diag d;
    size_t bad = 0;
    int n = read_all(tmp, OWT_CANLOG_CANDUMP, 0, recs, MAX_REC, &d, NULL);
    CHECK_EQ_I64(n, OWT_E_PARSE);
    CHECK_EQ_I64(d.line, 3);
    CHECK(strstr(d.file, "owt_canlog_") != NULL);
    n = read_all(tmp, OWT_CANLOG_CANDUMP, OWT_CANLOG_LENIENT, recs, MAX_REC, &d, &bad);
    CHECK_EQ_I64(n, 3);
    CHECK_EQ_I64(bad, 2); /* the bad id and the over-long line */
    CHECK_EQ_I64(recs[2].line, 6);
    CHECK_EQ_I64(recs[2].f.t_ns, 4000000000LL);
    remove(tmp);

    /* bounded formatting */
    struct frame fr;
    memset(&fr, 0, sizeof fr);
    fr.id = FRAME_EFF | 0x1FFFFFFF;
    fr.flags = FRAME_FD | FRAME_BRS;
    fr.len = 64;
    fr.t_ns = INT64_MAX;
    char line[OWT_CANLOG_TEXT_MAX];
    int len = owt_candump_format_line(line, sizeof line, &fr, "vcan0123456789a", 'T');
    CHECK(len > 0 && (size_t)len < sizeof line);
    CHECK_EQ_I64(owt_candump_format_line(line, 10, &fr, "can0", 0), len - 13);
    CHECK_EQ_I64(line[0], 0);
    fr.t_ns = 1699999999123456000LL;
    fr.flags = 0;
    fr.id = 0x123;
    fr.len = 4;
    memcpy(fr.data, "\xDE\xAD\xBE\xEF", 4);
    owt_candump_format_line(line, sizeof line, &fr, "vcan0", 0);
    CHECK_STR(line, "(1699999999.123456) vcan0 123#DEADBEEF");
}

/* ASC header variants: German month with umlaut, 12 pm, decimal base, relative stamps. */
static void test_asc_synthetic(void)
{
    struct owt_asc_state st;
    struct owt_canlog_rec r;
    char why[128];
    owt_asc_state_init(&st);
    static const char *const lines[] = {
        "date Mi M\xc3\xa4r 01 12:00:00.250 pm 2023", /* 2023-03-01 12:00:00.250 UTC */
        "base dec  timestamps relative",
        "   1.500000 1  291             Rx   d 2 255 16",
        "   0.250000 2  1000x           Tx   d 1 7",
        "   0.5 3 ErrorFrame",
    };
    for (int i = 0; i < 2; i++)
        CHECK_EQ_I64(owt_asc_parse_line(&st, lines[i], strlen(lines[i]), &r, why, sizeof why), 0);
    /* days_from_civil(2023-03-01) = 19417 */
    CHECK_EQ_I64(st.date_ns, (19417LL * 86400 + 12 * 3600) * 1000000000LL + 250000000LL);
    CHECK(st.base_dec && st.relative);
    CHECK_EQ_I64(owt_asc_parse_line(&st, lines[2], strlen(lines[2]), &r, why, sizeof why), 1);
    CHECK_EQ_I64(r.f.id, 291);
    CHECK_EQ_I64(r.f.len, 2);
    CHECK_EQ_I64(r.f.data[0], 255);
    CHECK_EQ_I64(r.f.data[1], 16);
    CHECK_EQ_I64(r.f.t_ns,
                 (19417LL * 86400 + 12 * 3600) * 1000000000LL + 250000000LL + 1500000000LL);
    CHECK_EQ_I64(owt_asc_parse_line(&st, lines[3], strlen(lines[3]), &r, why, sizeof why), 1);
    CHECK_EQ_I64(r.f.id, FRAME_EFF | 1000);
    CHECK_STR(r.iface, "can1");
    CHECK_EQ_I64(r.dir, 'T');
    CHECK_EQ_I64(r.f.t_ns,
                 (19417LL * 86400 + 12 * 3600) * 1000000000LL + 250000000LL + 1750000000LL);
    CHECK_EQ_I64(owt_asc_parse_line(&st, lines[4], strlen(lines[4]), &r, why, sizeof why), 1);
    CHECK_EQ_I64(r.f.id, FRAME_ERR | 0x80);
    CHECK_EQ_I64(r.f.t_ns,
                 (19417LL * 86400 + 12 * 3600) * 1000000000LL + 250000000LL + 2250000000LL);
    static const char bad[] = "   1.0 1 123 Rx d 4 01 02";
    CHECK_EQ_I64(owt_asc_parse_line(&st, bad, sizeof bad - 1, &r, why, sizeof why), OWT_E_PARSE);
    CHECK(strstr(why, "fewer data bytes") != NULL);
    static const char am12[] = "date Thu Jan 01 12:00:01.000 am 1970";
    owt_asc_state_init(&st);
    CHECK_EQ_I64(owt_asc_parse_line(&st, am12, sizeof am12 - 1, &r, why, sizeof why), 0);
    CHECK_EQ_I64(st.date_ns, 1000000000LL); /* 12 am = midnight */
}

int main(void)
{
    test_asc_synthetic();
    test_candump_files();
    test_asc_vs_asc2log();
    test_log_lines();
    test_errors();
    return CHECK_DONE();
}
