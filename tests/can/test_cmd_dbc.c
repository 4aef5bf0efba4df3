/* test_cmd_dbc.c: `owt-hil dbc show|decode` (src/app/cmd_dbc.c compiled in): the cantools
 * log_decode vectors of dbc/cantools/vectors.json decode to the expected values, unknown ids
 * and non-frame lines pass through, a bad DBC gives "file:line: reason" and exit 2. */
#include <unistd.h>

#include "can/json_min.h"
#include "check.h"

#include "owt/canlog.h"

int cmd_dbc(int argc, char **argv);

/* bytes of an over-long line that fill cmd_dbc's line buffer exactly (OWT_CANLOG_LINE_MAX + 1) */
#define OWT_TEST_LONG (OWT_CANLOG_LINE_MAX + 1)

/* Run cmd_dbc with stdin from in_text (may be NULL), stdout/stderr captured in out/err. */
static int run(char **argv, int argc, const char *in_text, char *out, size_t outsz, char *err,
               size_t errsz)
{
    char in_path[] = "/tmp/owt_dbc_in_XXXXXX", out_path[] = "/tmp/owt_dbc_out_XXXXXX",
         err_path[] = "/tmp/owt_dbc_err_XXXXXX";
    int fi = mkstemp(in_path), fo = mkstemp(out_path), fe = mkstemp(err_path);
    if (in_text && write(fi, in_text, strlen(in_text)) < 0)
        return -1;
    close(fi);
    close(fo);
    close(fe);
    fflush(stdout);
    fflush(stderr);
    int so = dup(1), se = dup(2), si = dup(0);
    if (!freopen(in_path, "r", stdin) || !freopen(out_path, "w", stdout) ||
        !freopen(err_path, "w", stderr))
        return -1;
    int rc = cmd_dbc(argc, argv);
    fflush(stdout);
    fflush(stderr);
    dup2(so, 1);
    dup2(se, 2);
    dup2(si, 0);
    close(so);
    close(se);
    close(si);
    clearerr(stdin);
    FILE *f = fopen(out_path, "r");
    size_t n = f ? fread(out, 1, outsz - 1, f) : 0;
    out[n] = 0;
    if (f)
        fclose(f);
    f = fopen(err_path, "r");
    n = f ? fread(err, 1, errsz - 1, f) : 0;
    err[n] = 0;
    if (f)
        fclose(f);
    remove(in_path);
    remove(out_path);
    remove(err_path);
    return rc;
}

static char out[1 << 20], err[1 << 16];

int main(void)
{
    char dbc[1024], path[1024];
    check_data_path(dbc, sizeof dbc, "can/dbc/cantools/socialledge.dbc");
    struct jdoc j;
    CHECK(jload(&j, check_data_path(path, sizeof path, "can/dbc/cantools/vectors.json")) == 0);
    int vs = jget(&j, 0, "vectors");
    int n = 0;
    for (int v = vs >= 0 ? j.v[vs].first : -1; v >= 0; v = j.v[v].next) {
        if (strcmp(jstr(&j, v, "kind"), "log_decode"))
            continue;
        const char *line = jstr(&j, v, "input_line");
        char in[512];
        snprintf(in, sizeof in, "%s\n", line);
        char *argv[] = {"dbc", "decode", dbc, NULL};
        CHECK_EQ_I64(run(argv, 3, in, out, sizeof out, err, sizeof err), 0);
        n++;
        /* the input line is echoed first */
        CHECK_(!strncmp(out, line, strlen(line)), "%s: echo", jstr(&j, v, "id"));
        const char *msg = jstr(&j, v, "expected_message");
        int exp = jget(&j, v, "expected");
        if (jstr(&j, v, "expected_error")) {
            CHECK_(!strstr(out, "(") || strstr(out, "wrong data size") || !strstr(out, "::"),
                   "%s: no decode expected: %s", jstr(&j, v, "id"), out);
            continue;
        }
        if (!msg) { /* passed through unchanged */
            CHECK_(!strcmp(out + strlen(line), "\n"), "%s: pass-through got '%s'",
                   jstr(&j, v, "id"), out);
            continue;
        }
        char want[128];
        snprintf(want, sizeof want, ":: %s(", msg);
        CHECK_(strstr(out, want) != NULL, "%s: %s", jstr(&j, v, "id"), out);
        for (int e = j.v[exp].first; e >= 0; e = j.v[e].next) {
            char item[256];
            const char *val = j.v[e].text;
            /* choices are pruned by cantools (--prune): ours carry the full label, which
             * ends in the pruned one; numbers print with %.10g ("0.0" -> "0") */
            double d = strtod(val, NULL);
            if (j.v[e].kind == J_STR)
                snprintf(item, sizeof item, "%s: ", j.v[e].key);
            else
                snprintf(item, sizeof item, "%s: %.10g", j.v[e].key, d);
            char *at = strstr(out, item);
            CHECK_(at != NULL, "%s: missing '%s' in %s", jstr(&j, v, "id"), item, out);
            if (at && j.v[e].kind == J_STR) {
                const char *lab = at + strlen(item);
                size_t ll = strcspn(lab, ",)");
                CHECK_(ll >= strlen(val) && !strncmp(lab + ll - strlen(val), val, strlen(val)),
                       "%s: label %.*s does not end in %s", jstr(&j, v, "id"), (int)ll, lab, val);
            }
        }
    }
    CHECK_EQ_I64(n, 8); /* README: 8 log_decode vectors */
    jfree(&j);

    char *argv_show[] = {"dbc", "show", NULL, NULL};
    char src[1024];
    check_source_path(src, sizeof src, "can/owt.dbc");
    argv_show[2] = src;
    CHECK_EQ_I64(run(argv_show, 3, NULL, out, sizeof out, err, sizeof err), 0);
    CHECK(strstr(out, "0x201  TwrBaseMom") != NULL);
    CHECK(strstr(out, "TwrBaseMom_FA") != NULL && strstr(out, "N.m") != NULL);
    CHECK(strstr(out, "cycle 10 ms") != NULL);

    char bad[1024];
    check_data_path(bad, sizeof bad, "can/dbc/cantools/issue_199.dbc");
    argv_show[2] = bad;
    CHECK_EQ_I64(run(argv_show, 3, NULL, out, sizeof out, err, sizeof err), 2);
    CHECK(strstr(err, "issue_199.dbc:45: standard frame id 0x10630000") != NULL);
    CHECK_EQ_I64(out[0], 0); /* no partial output presented as a result */
    char *argv_dec[] = {"dbc", "decode", bad, NULL};
    CHECK_EQ_I64(run(argv_dec, 3, "", out, sizeof out, err, sizeof err), 2);
    /* never nan/inf: a float32 signal holding NaN or Inf bits, and an integer signal whose
     * raw * factor overflows a double, print their raw bits (issue 13 item 8) */
    char tmp_dbc[] = "/tmp/owt_dbc_nan_XXXXXX";
    int fd = mkstemp(tmp_dbc);
    static const char nan_dbc[] = "BO_ 291 F: 8 X\n SG_ Fl : 0|32@1- (1,0) [0|0] \"m\" X\n"
                                  " SG_ Big : 32|32@1+ (1e300,0) [0|0] \"\" X\n"
                                  "SIG_VALTYPE_ 291 Fl : 1;\n";
    CHECK(fd >= 0 && write(fd, nan_dbc, sizeof nan_dbc - 1) == (ssize_t)(sizeof nan_dbc - 1));
    close(fd);
    char *argv_nan[] = {"dbc", "decode", tmp_dbc, NULL};
    CHECK_EQ_I64(
        run(argv_nan, 3,
            "(1.000000) vcan0 123#0000C07FFFFFFFFF\n(1.000000) vcan0 123#0000807F00000001\n"
            "(1.000000) vcan0 123#0000803F02000000\n",
            out, sizeof out, err, sizeof err),
        0);
    CHECK_(!strstr(out, "nan") && !strstr(out, "inf") && !strstr(out, "NAN") && !strstr(out, "INF"),
           "%s", out);
    CHECK_(strstr(out, "Fl: not finite (raw 0x7FC00000)") != NULL, "%s", out);
    CHECK_(strstr(out, "Fl: not finite (raw 0x7F800000)") != NULL, "%s", out);
    CHECK_(strstr(out, "Big: not finite (raw 0xFFFFFFFF)") != NULL, "%s", out); /* 4.3e9 * 1e300 */
    CHECK_(strstr(out, "Fl: 1 m, Big: 2e+300") != NULL, "%s", out);
    /* the tail of an over-long line is no frame line, even when it looks like one */
    static char longline[OWT_TEST_LONG + 64];
    memset(longline, 'x', OWT_TEST_LONG);
    strcpy(longline + OWT_TEST_LONG, "(1.000000) vcan0 123#0000803F02000000\n");
    CHECK_EQ_I64(run(argv_nan, 3, longline, out, sizeof out, err, sizeof err), 0);
    CHECK_(!strstr(out, ":: F("), "tail of a long line decoded: %s", out + OWT_TEST_LONG);
    CHECK(strlen(out) == strlen(longline));
    remove(tmp_dbc);

    char *argv_usage[] = {"dbc", "frobnicate", NULL};
    CHECK_EQ_I64(run(argv_usage, 2, NULL, out, sizeof out, err, sizeof err), 2);
    return CHECK_DONE();
}
