/* test_canlog_hostile.c: the candump and ASC readers on hostile input (issue 13), no test
 * data needed: control bytes of a bad line never come back in the reason; ASC dates after
 * 2261 and timestamps whose sum leaves int64 nanoseconds are errors, not wrapped (negative)
 * times; a `.Asc` name is read as ASC ("any case"); in strict mode an endless line ends the
 * read with an error instead of reading forever. */
#include <unistd.h>

#include "check.h"
#include "owt/canlog.h"
#include "owt/err.h"

static int has_control(const char *s)
{
    for (; *s; s++)
        if ((unsigned char)*s < 0x20 || *s == 0x7f)
            return 1;
    return 0;
}

static void test_reason_text(void)
{
    struct owt_canlog_rec r;
    char why[256];
    static const char l1[] = "(1.000000) can0 1\x1b[2J\x07#11";
    CHECK_EQ_I64(owt_candump_parse_line(l1, sizeof l1 - 1, &r, why, sizeof why), OWT_E_PARSE);
    CHECK_(!has_control(why) && strstr(why, "bad frame '1?[2J?#11'"), "%s", why);
    static const char l2[] = "(1.0\x1b]0;x\x07) can0 123#11";
    CHECK_EQ_I64(owt_candump_parse_line(l2, sizeof l2 - 1, &r, why, sizeof why), OWT_E_PARSE);
    CHECK_(!has_control(why) && strstr(why, "bad timestamp"), "%s", why);
    struct owt_asc_state st;
    owt_asc_state_init(&st);
    static const char l3[] = "1.000000 1 7\x1b[31m Rx d 1 00";
    CHECK_EQ_I64(owt_asc_parse_line(&st, l3, sizeof l3 - 1, &r, why, sizeof why), OWT_E_PARSE);
    CHECK_(!has_control(why) && strstr(why, "bad CAN id '7?[31m'"), "%s", why);
}

static int asc(struct owt_asc_state *st, const char *line, struct owt_canlog_rec *r, char *why)
{
    return owt_asc_parse_line(st, line, strlen(line), r, why, 256);
}

static void test_asc_time_range(void)
{
    struct owt_asc_state st;
    struct owt_canlog_rec r;
    char why[256];
    owt_asc_state_init(&st);
    /* year 9999 used to overflow int64 ns (signed overflow: a wrapped date) */
    CHECK_EQ_I64(asc(&st, "date Fri Dec 31 11:59:59.000 pm 9999", &r, why), OWT_E_PARSE);
    CHECK_EQ_I64(asc(&st, "date Sat Jan 1 00:00:00.000 am 2262", &r, why), OWT_E_PARSE);
    CHECK_EQ_I64(asc(&st, "date Fri Dec 31 11:59:59.000 pm 2261", &r, why), 0);
    CHECK(st.date_ns > 0);
    /* absolute: date + 9e9 s is past int64 */
    CHECK_EQ_I64(asc(&st, "9000000000.000000 1 123 Rx d 1 00", &r, why), OWT_E_PARSE);
    CHECK_(strstr(why, "2262") != NULL, "%s", why);
    CHECK_EQ_I64(asc(&st, "1.500000 1 123 Rx d 1 00", &r, why), 1);
    CHECK(r.f.t_ns == st.date_ns + 1500000000);
    /* relative: each line adds; the sum must not wrap */
    owt_asc_state_init(&st);
    CHECK_EQ_I64(asc(&st, "base hex timestamps relative", &r, why), 0);
    int64_t last = 0;
    int rc = 1, lines = 0;
    while (rc == 1 && lines < 10) {
        rc = asc(&st, "5000000000.000000 1 123 Rx d 1 00", &r, why);
        lines++;
        if (rc == 1) {
            CHECK(r.f.t_ns > last);
            last = r.f.t_ns;
        }
    }
    CHECK_EQ_I64(lines, 2);
    CHECK_EQ_I64(rc, OWT_E_PARSE);
    /* CANFD and error frames take the same path */
    CHECK_EQ_I64(asc(&st, "5000000000.000000 1 ErrorFrame", &r, why), OWT_E_PARSE);
    CHECK_EQ_I64(asc(&st,
                     "5000000000.000000 CANFD 1 Rx 123 1 0 8 8 00 00 00 00 00 00 00 00 0 0 3000",
                     &r, why),
                 OWT_E_PARSE);
}

static void test_asc_fd_dlc(void)
{
    struct owt_asc_state st;
    struct owt_canlog_rec r;
    char why[256];
    owt_asc_state_init(&st);
    /* DLC 3 (3 bytes) with a length of 8: which one holds? neither is guessed */
    CHECK_EQ_I64(
        asc(&st, "1.000000 CANFD 1 Rx 123 1 0 3 8 00 01 02 03 04 05 06 07 0 0 3000", &r, why),
        OWT_E_PARSE);
    CHECK_(strstr(why, "DLC 3 does not give length 8") != NULL, "%s", why);
    CHECK_EQ_I64(
        asc(&st, "1.000000 CANFD 1 Rx 123 1 0 f 8 00 01 02 03 04 05 06 07 0 0 3000", &r, why),
        OWT_E_PARSE);
    CHECK_EQ_I64(
        asc(&st, "1.000000 CANFD 1 Rx 123 1 0 9 12 00 01 02 03 04 05 06 07 08 09 0a 0b 0 0 3000",
            &r, why),
        1);
    CHECK_EQ_I64(r.f.len, 12);
    /* without FDF (classic content) a DLC above 8 with 8 bytes is the raw DLC, as before */
    CHECK_EQ_I64(asc(&st, "1.000000 CANFD 1 Rx 123 0 0 f 8 00 01 02 03 04 05 06 07 0 0 0", &r, why),
                 1);
    CHECK_EQ_I64(r.f.len8_dlc, 15);
    /* a frame line on a channel out of range is an error, not a skipped "event" */
    CHECK_EQ_I64(asc(&st, "1.000000 99999999999999999999 123 Rx d 1 00", &r, why), OWT_E_PARSE);
    CHECK_(strstr(why, "channel 99999999999999999999 out of range") != NULL, "%s", why);
    CHECK_EQ_I64(asc(&st, "1.000000 1000001 123 Rx d 1 00", &r, why), OWT_E_PARSE);
    CHECK_EQ_I64(asc(&st, "1.000000 Start of measurement", &r, why), 2);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    CHECK(f != NULL);
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

static void test_auto_format(void)
{
    char path[] = "/tmp/owt_canlog_hXXXXXX.Asc";
    int fd = mkstemps(path, 4);
    CHECK(fd >= 0);
    close(fd);
    write_file(path, "date Mon Jan 1 12:00:00.000 am 2024\nbase hex timestamps absolute\n"
                     "   0.010000 1  123             Rx   d 2 11 22\n");
    struct owt_canlog_reader *rd = NULL;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    CHECK_OK(owt_canlog_open(path, OWT_CANLOG_AUTO, 0, &rd, &d));
    /* zero when the reader did not open */
    struct owt_canlog_rec r = {0};
    CHECK_EQ_I64(rd ? owt_canlog_next(rd, &r, &d) : -1, 1); /* read as candump: 0 frames */
    CHECK_EQ_U64(r.f.id, 0x123);
    owt_canlog_close(&rd);
    remove(path);
}

static void test_endless_line(void)
{
    /* /dev/zero is one line that never ends: strict mode stops at the line limit */
    struct owt_canlog_reader *rd = NULL;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    if (access("/dev/zero", R_OK)) {
        printf("no /dev/zero: endless-line check skipped\n");
        return;
    }
    CHECK_OK(owt_canlog_open("/dev/zero", OWT_CANLOG_CANDUMP, 0, &rd, &d));
    struct owt_canlog_rec r = {0}; /* zero when a reader did not open */
    CHECK_EQ_I64(rd ? owt_canlog_next(rd, &r, &d) : -1, OWT_E_PARSE);
    CHECK_(d.line == 1 && strstr(d.msg, "line longer than"), "%d: %s", d.line, d.msg);
    owt_canlog_close(&rd);
    /* a long line in a file: lenient mode skips it and reads on */
    char path[] = "/tmp/owt_canlog_hXXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    close(fd);
    static char text[3 * OWT_CANLOG_LINE_MAX];
    memset(text, 'x', 2 * OWT_CANLOG_LINE_MAX);
    strcpy(text + 2 * OWT_CANLOG_LINE_MAX, "\n(1.000000) can0 123#11\n");
    write_file(path, text);
    CHECK_OK(owt_canlog_open(path, OWT_CANLOG_CANDUMP, OWT_CANLOG_LENIENT, &rd, &d));
    CHECK_EQ_I64(rd ? owt_canlog_next(rd, &r, &d) : -1, 1);
    CHECK_EQ_I64(r.line, 2);
    CHECK_EQ_I64(owt_canlog_n_bad(rd), 1);
    owt_canlog_close(&rd);
    CHECK_OK(owt_canlog_open(path, OWT_CANLOG_CANDUMP, 0, &rd, &d));
    CHECK_EQ_I64(rd ? owt_canlog_next(rd, &r, &d) : -1, OWT_E_PARSE);
    CHECK_EQ_I64(d.line, 1);
    owt_canlog_close(&rd);
    remove(path);
}

int main(void)
{
    test_reason_text();
    test_asc_time_range();
    test_asc_fd_dlc();
    test_auto_format();
    test_endless_line();
    return CHECK_DONE();
}
