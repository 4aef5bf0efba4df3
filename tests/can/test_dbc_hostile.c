/* test_dbc_hostile.c: the DBC reader on hostile text (issue 13, items 1 and 8), no test data
 * needed. Names with printf conversions (%s %n %x) come back literally in the error message
 * and never act as a format (the duplicate-id path used to build a format from the earlier
 * message's name and crashed); control bytes in an echoed token become '?'; a factor of 0,
 * NaN or Inf, a non-finite offset or limit, and a signal outside its message's length are
 * errors naming the signal and its line. */
#include "check.h"
#include "owt/dbc.h"
#include "owt/err.h"

/* Parse text; expect OWT_E_PARSE at line, with phrase in the message. */
static void expect_error(const char *text, int line, const char *phrase)
{
    struct owt_dbc *db = NULL;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_dbc_parse(text, strlen(text), "h.dbc", &db, &d);
    CHECK_(rc == OWT_E_PARSE, "%s: rc %d (%s), expected a parse error", phrase, rc,
           owt_strerror(rc));
    CHECK_(db == NULL, "%s: database returned on error", phrase);
    CHECK_(d.line == line, "%s: line %d, expected %d (%s)", phrase, d.line, line, d.msg);
    CHECK_(strstr(d.msg, phrase) != NULL, "message '%s' lacks '%s'", d.msg, phrase);
    owt_dbc_free(&db);
}

static void expect_ok(const char *text)
{
    struct owt_dbc *db = NULL;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_dbc_parse(text, strlen(text), "h.dbc", &db, &d);
    CHECK_(rc == 0 && db != NULL, "rejected: %d: %s", d.line, d.msg);
    owt_dbc_free(&db);
}

static void test_format_strings(void)
{
    /* the reproduction of issue 13 item 1 (tests/fuzz/corpus/dbc/fmt-dup-id.dbc) */
    expect_error("BO_ 100 A%s%s: 8 X\nBO_ 100 B: 8 X\n", 2,
                 "message B: frame id 100 already used by A%s%s (line 1)");
    expect_error("BO_ 100 A%n%n%n%n: 8 X\nBO_ 100 B%x%x%p: 8 X\n", 2,
                 "message B%x%x%p: frame id 100 already used by A%n%n%n%n (line 1)");
    expect_error("BO_ 100 B%99999999s: 8 X\nBO_ 100 A: 8 X\nBO_ 100 C%n: 8 X\n", 2,
                 "message A: frame id 100 already used by B%99999999s (line 1)");
    /* the id range errors used to splice the id into a format too */
    expect_error("BO_ 2048 M%n%s: 8 X\n", 1,
                 "standard frame id 0x800 is more than 11 bits in message M%n%s");
    expect_error("BO_ 4294967295 M%n%s: 8 X\n", 1,
                 "extended frame id 0x7fffffff is more than 29 bits in message M%n%s");
    /* every token echoed in a message goes in as an argument */
    expect_error("BO_ %s%n: 8 X\n", 1, "BO_: bad message id '%s%n'");
    expect_error("BO_ 1 A: 8 X\n SG_ s : %n|8@1+ (1,0) [0|0] \"\" X\n", 2,
                 "SG_ start bit: expected a number, found '%n'");
    expect_error("BO_ 1 A: 8 X\n SG_ s : 0|8@1+ (1,0) [0|0] %n%s\n", 2,
                 "SG_ s: expected the unit string");
    expect_error("BO_ 1 A: 8 X\n SG_ s%n : 0|8@1+ (1 %n 0) [0|0] \"\" X\n", 2,
                 "SG_: expected ',', found '%n'");
    expect_error("VAL_TABLE_ T 1 \"a\" %s%n \"b\";\n", 1,
                 "VAL_TABLE_: expected a value, found '%s%n'");
    expect_error("BO_ 1 A: 8 X\n SG_ s m1 : 0|8@1+ (1,0) [0|0] \"\" X\n SG_ %n%n M : 8|8@1+ (1,0) "
                 "[0|0] \"\" X\n"
                 "SG_MUL_VAL_ 1 s %n%n 1-%n;\n",
                 4, "SG_MUL_VAL_: bad range '1-%n'");
    /* a long token is cut at 63 bytes, and control bytes never reach the terminal */
    expect_error("BO_ 1 A\x1b\x07\x7f\x01x: 8 X\nBO_ 1 B: 8 X\n", 2,
                 "already used by A????x (line 1)");
    char longname[300];
    memset(longname, 'n', sizeof longname);
    memcpy(longname, "BO_ x", 5);
    longname[sizeof longname - 1] = 0;
    expect_error(longname, 1, "bad message id 'x");
}

static void test_factor(void)
{
    static const char *const bad[] = {"0",   "0.0",  "-0",    "nan",   "NAN",
                                      "inf", "-inf", "1e999", "-1e400"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char t[256];
        snprintf(t, sizeof t,
                 "BO_ 1 A: 8 X\n SG_ ok : 0|8@1+ (1,0) [0|0] \"\" X\n SG_ Fac : 8|8@1+ (%s,0) "
                 "[0|0] \"\" X\n",
                 bad[i]);
        expect_error(t, 3, "SG_ Fac: factor must be a finite number other than 0");
        snprintf(t, sizeof t, "BO_ 1 A: 8 X\n\n SG_ Off : 8|8@1+ (1,%s) [0|0] \"\" X\n", bad[i]);
        if (bad[i][strspn(bad[i], "-0.")]) /* 0 is a fine offset */
            expect_error(t, 3, "SG_ Off: offset must be a finite number");
        snprintf(t, sizeof t, "BO_ 1 A: 8 X\n SG_ Lim : 8|8@1+ (1,0) [0|%s] \"\" X\n", bad[i]);
        if (bad[i][strspn(bad[i], "-0.")])
            expect_error(t, 2, "SG_ Lim: [minimum|maximum] must be finite numbers");
    }
    expect_ok("BO_ 1 A: 8 X\n SG_ s : 8|8@1+ (-1e-300,1e300) [-1e300|1e300] \"\" X\n");
}

static void test_layout(void)
{
    /* Intel: bits 16.. of a 2-byte message (as opendbc's vw_pq.dbc Lenkhilfe_1) */
    expect_error("BO_ 1 A: 2 X\n SG_ in : 0|16@1+ (1,0) [0|0] \"\" X\n SG_ out : 16|1@1+ (1,0) "
                 "[0|0] \"\" X\n",
                 3, "signal out (start bit 16, 1 bits, @1) lies outside message A of 2 bytes");
    expect_ok("BO_ 1 A: 2 X\n SG_ in : 15|1@1+ (1,0) [0|0] \"\" X\n");
    /* Motorola: MSB at 7, 16 bits run into byte 1 */
    expect_error("BO_ 1 A: 1 X\n SG_ m : 7|16@0+ (1,0) [0|0] \"\" X\n", 2,
                 "signal m (start bit 7, 16 bits, @0) lies outside message A of 1 bytes");
    expect_ok("BO_ 1 A: 1 X\n SG_ m : 7|8@0+ (1,0) [0|0] \"\" X\n");
    expect_ok("BO_ 1 A: 2 X\n SG_ m : 7|16@0+ (1,0) [0|0] \"\" X\n");
    /* CAN FD: 12 bytes (DLC 9) hold bits 0..95 */
    expect_ok("BO_ 1 A: 12 X\n SG_ f : 88|8@1+ (1,0) [0|0] \"\" X\n");
    expect_error("BO_ 1 A: 12 X\n SG_ f : 89|8@1+ (1,0) [0|0] \"\" X\n", 2,
                 "signal f (start bit 89, 8 bits, @1) lies outside message A of 12 bytes");
    expect_error("BO_ 1 A: 64 X\n SG_ f : 504|8@1+ (1,0) [0|0] \"\" X\nBO_ 2 B: 48 X\n SG_ g : "
                 "384|8@1+ (1,0) [0|0] \"\" X\n",
                 4, "signal g (start bit 384, 8 bits, @1) lies outside message B of 48 bytes");
    /* a message of 0 bytes holds no signal; multiplexed signals are checked too */
    expect_error("BO_ 1 A: 0 X\n SG_ z : 0|1@1+ (1,0) [0|0] \"\" X\n", 2,
                 "lies outside message A of 0 bytes");
    expect_error("BO_ 1 A: 4 X\n SG_ M M : 0|8@1+ (1,0) [0|0] \"\" X\n SG_ x m1 : 24|16@1+ (1,0) "
                 "[0|0] \"\" X\n",
                 3, "signal x (start bit 24, 16 bits, @1) lies outside message A of 4 bytes");
}

/* owt_dbc_raw_signed of a 0-bit signed signal: 0, not a shift by 2^32 - 1 (clang-tidy's
 * analyzer found it; UBSan aborts on the old code) */
static void test_zero_length_signed(void)
{
    struct owt_dbc_signal s;
    memset(&s, 0, sizeof s);
    s.is_signed = 1;
    s.length_bit = 0;
    CHECK_EQ_I64(owt_dbc_raw_signed(&s, 0xFFu), 0);
    s.length_bit = 8;
    CHECK_EQ_I64(owt_dbc_raw_signed(&s, 0xFFu), -1);
    s.length_bit = 64;
    CHECK_EQ_I64(owt_dbc_raw_signed(&s, UINT64_MAX), -1);
}

int main(void)
{
    test_zero_length_signed();
    test_format_strings();
    test_factor();
    test_layout();
    return CHECK_DONE();
}
