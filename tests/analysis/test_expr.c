/* The test-procedure expression language (owt/expr.h): precedence, units, aggregates over
 * the whole run and over sliding windows, rate, and parse errors with their column. */
#include <math.h>
#include <string.h>
#include <strings.h>

#include "check.h"
#include "owt/expr.h"

static int resolve(void *ctx, const char *name, size_t len, size_t *slot)
{
    (void)ctx;
    static const char *names[] = {"x", "y", "t", "PitchAct_B1"};
    for (size_t i = 0; i < 4; i++)
        if (strlen(names[i]) == len && !memcmp(names[i], name, len)) {
            *slot = i;
            return 0;
        }
    return OWT_E_NOTFOUND;
}

static double once(const char *text, const double *v)
{
    struct owt_expr *e = NULL;
    struct owt_diag d = {0};
    int rc = owt_expr_parse(text, "t.yaml", 3, 10, 0.1, resolve, NULL, &e, &d);
    CHECK_(rc == 0, "parse '%s': %s", text, d.msg);
    if (rc)
        return NAN;
    double r;
    owt_expr_eval(e, v, &r);
    owt_expr_free(&e);
    return r;
}

/* x's value table: Off 0, SafeState 3 (a label is matched in full, case-insensitively) */
static int label(void *ctx, size_t slot, const char *text, size_t len, double *value)
{
    (void)ctx;
    if (slot != 0)
        return OWT_E_NOTFOUND;
    if (len == 3 && !strncasecmp(text, "off", 3))
        *value = 0;
    else if (len == 9 && !strncasecmp(text, "SafeState", 9))
        *value = 3;
    else
        return OWT_E_NOTFOUND;
    return 0;
}

static double labelled(const char *text, const double *v, int want_rc, int want_col)
{
    struct owt_expr *e = NULL;
    struct owt_diag d = {0};
    int rc = owt_expr_parse_labels(text, "t.yaml", 3, 10, 0.1, resolve, label, NULL, &e, &d);
    CHECK_(rc == want_rc, "parse '%s': rc %d want %d (%s)", text, rc, want_rc, d.msg);
    if (rc) {
        CHECK_(d.column == want_col, "'%s': column %d want %d", text, d.column, want_col);
        return NAN;
    }
    double r;
    owt_expr_eval(e, v, &r);
    owt_expr_free(&e);
    return r;
}

static void parse_error(const char *text, int code, int column)
{
    struct owt_expr *e = NULL;
    struct owt_diag d = {0};
    int rc = owt_expr_parse(text, "t.yaml", 3, 10, 0.1, resolve, NULL, &e, &d);
    CHECK_(rc == code, "'%s': rc %d want %d", text, rc, code);
    CHECK(e == NULL);
    CHECK_(d.line == 3 && d.column == column, "'%s': line %d column %d want 3 %d (%s)", text,
           d.line, d.column, column, d.msg);
    CHECK_STR(d.file, "t.yaml");
}

static void check_labels(void)
{
    /* enumeration labels on the right of a comparison with a signal */
    double w[4] = {3, 0, 0, 0};
    CHECK_NEAR(labelled("x == SafeState", w, 0, 0), 1, 0);
    {
        struct owt_expr *e = NULL;
        struct owt_diag d3 = {0};
        double r;
        CHECK_OK(owt_expr_parse("x * 2 < y + 1", "t.yaml", 3, 10, 0.1, resolve, NULL, &e, &d3));
        owt_expr_eval(e, w, &r);
        CHECK_NEAR(owt_expr_lhs(e), 6, 0);
        CHECK_NEAR(owt_expr_rhs(e), 1, 0); /* the threshold of a plot */
        owt_expr_free(&e);
        CHECK_OK(owt_expr_parse("x * 2", "t.yaml", 3, 10, 0.1, resolve, NULL, &e, &d3));
        owt_expr_eval(e, w, &r);
        CHECK(isnan(owt_expr_rhs(e)));
        owt_expr_free(&e);
    }
    CHECK_NEAR(labelled("x == safestate or x == off", w, 0, 0), 1, 0);
    CHECK_NEAR(labelled("x != Off", w, 0, 0), 1, 0);
    CHECK_NEAR(labelled("x == y", w, 0, 0), 0, 0);                 /* a name first, not a label */
    CHECK(isnan(labelled("x == Safe", w, OWT_E_NOTFOUND, 15)));    /* not a label of x */
    CHECK(isnan(labelled("y == Off", w, OWT_E_NOTFOUND, 15)));     /* y has no table */
    CHECK(isnan(labelled("x + 0 == Off", w, OWT_E_NOTFOUND, 19))); /* only after a bare name */
    {
        struct owt_expr *e = NULL;
        struct owt_diag d2 = {0};
        CHECK(owt_expr_parse("x == Off", "t.yaml", 3, 10, 0.1, resolve, NULL, &e, &d2) ==
              OWT_E_NOTFOUND); /* without labels: an unknown name */
    }
}

int main(void)
{
    double v[4] = {2, -3, 0, 0.01};
    CHECK_NEAR(once("1 + 2 * 3", v), 7, 0);
    CHECK_NEAR(once("(1 + 2) * 3", v), 9, 0);
    CHECK_NEAR(once("x - y - 1", v), 4, 0);
    CHECK_NEAR(once("-x * 2", v), -4, 0);
    CHECK_NEAR(once("abs(y) > x", v), 1, 0);
    CHECK_NEAR(once("x > 1 and y > 0", v), 0, 0);
    CHECK_NEAR(once("x > 1 or y > 0", v), 1, 0);
    CHECK_NEAR(once("x > 1 && !(y > 0)", v), 1, 0);
    CHECK_NEAR(once("not x == 2", v), 0, 0);
    CHECK_NEAR(once("x != 2", v), 0, 0);
    CHECK_NEAR(once("x >= 2 and x <= 2", v), 1, 0);
    /* units to SI */
    CHECK_NEAR(once("180 deg", v), M_PI, 1e-15);
    CHECK_NEAR(once("2 deg/s", v), 2 * M_PI / 180, 1e-15);
    CHECK_NEAR(once("400 MN*m", v), 400e6, 0);
    CHECK_NEAR(once("3 kN + 2 N", v), 3002, 0);
    CHECK_NEAR(once("500 ms", v), 0.5, 1e-15);
    CHECK_NEAR(once("1 m/s^2", v), 1, 0);
    CHECK_NEAR(once("10 rpm", v), 10 * 2 * M_PI / 60, 1e-15);
    CHECK_NEAR(once("PitchAct_B1 < 1 deg", v), 1, 0);
    CHECK_NEAR(once("2e6 N*m", v), 2e6, 0);
    CHECK_NEAR(once("x > 1 and 1 s < 2 s", v), 1, 0);

    /* aggregates since reset, and sliding windows (dt 0.1 s: 0.3 s = 3 steps) */
    struct owt_expr *mx = NULL, *mn = NULL, *me = NULL, *sd = NULL, *rm = NULL, *wmx = NULL,
                    *rt = NULL, *rt2 = NULL, *nest = NULL;
    struct owt_diag d = {0};
    CHECK_OK(owt_expr_parse("max(x)", "f", 1, 1, 0.1, resolve, NULL, &mx, &d));
    CHECK_OK(owt_expr_parse("min(x)", "f", 1, 1, 0.1, resolve, NULL, &mn, &d));
    CHECK_OK(owt_expr_parse("mean(x)", "f", 1, 1, 0.1, resolve, NULL, &me, &d));
    CHECK_OK(owt_expr_parse("std(x)", "f", 1, 1, 0.1, resolve, NULL, &sd, &d));
    CHECK_OK(owt_expr_parse("rms(x)", "f", 1, 1, 0.1, resolve, NULL, &rm, &d));
    CHECK_OK(owt_expr_parse("max(x, 0.3 s)", "f", 1, 1, 0.1, resolve, NULL, &wmx, &d));
    CHECK_OK(owt_expr_parse("rate(x)", "f", 1, 1, 0.1, resolve, NULL, &rt, &d));
    CHECK_OK(owt_expr_parse("rate(x, 0.2)", "f", 1, 1, 0.1, resolve, NULL, &rt2, &d));
    CHECK_OK(owt_expr_parse("max(abs(x)) < 4.5", "f", 1, 1, 0.1, resolve, NULL, &nest, &d));
    const double xs[6] = {1, 3, -5, 2, 0, 4};
    double r[9];
    for (int k = 0; k < 6; k++) {
        double s[4] = {xs[k], 0, 0.1 * k, 0};
        owt_expr_eval(mx, s, &r[0]);
        owt_expr_eval(mn, s, &r[1]);
        owt_expr_eval(me, s, &r[2]);
        owt_expr_eval(sd, s, &r[3]);
        owt_expr_eval(rm, s, &r[4]);
        owt_expr_eval(wmx, s, &r[5]);
        owt_expr_eval(rt, s, &r[6]);
        owt_expr_eval(rt2, s, &r[7]);
        owt_expr_eval(nest, s, &r[8]);
        if (k == 2) {
            CHECK_NEAR(r[6], (-5 - 3) / 0.1, 1e-9);
            CHECK_NEAR(r[7], (-5 - 1) / 0.2, 1e-9);
            CHECK_NEAR(r[8], 0, 0); /* |-5| > 4.5 */
        }
        if (k == 0) {
            CHECK_NEAR(r[6], 0, 0); /* no previous value yet */
            CHECK_NEAR(r[8], 1, 0);
        }
    }
    CHECK_NEAR(r[0], 4, 0);
    CHECK_NEAR(r[1], -5, 0);
    CHECK_NEAR(r[2], 5.0 / 6, 1e-12);
    double m = 5.0 / 6, ss = 0, sq = 0;
    for (int k = 0; k < 6; k++) {
        ss += (xs[k] - m) * (xs[k] - m);
        sq += xs[k] * xs[k];
    }
    CHECK_NEAR(r[3], sqrt(ss / 6), 1e-12);
    CHECK_NEAR(r[4], sqrt(sq / 6), 1e-12);
    CHECK_NEAR(r[5], 4, 0); /* last three: 2, 0, 4 */
    CHECK_NEAR(r[6], 40, 1e-9);
    CHECK_NEAR(r[7], (4 - 2) / 0.2, 1e-9);
    CHECK_NEAR(r[8], 0, 0);
    /* reset starts a new window */
    owt_expr_reset(mx);
    double s1[4] = {-7, 0, 0, 0};
    owt_expr_eval(mx, s1, &r[0]);
    CHECK_NEAR(r[0], -7, 0);
    owt_expr_free(&mx);
    owt_expr_free(&mn);
    owt_expr_free(&me);
    owt_expr_free(&sd);
    owt_expr_free(&rm);
    owt_expr_free(&wmx);
    owt_expr_free(&rt);
    owt_expr_free(&rt2);
    owt_expr_free(&nest);
    CHECK(mx == NULL);

    /* a window of equal values has a standard deviation of exactly 0 */
    struct owt_expr *wsd = NULL;
    CHECK_OK(owt_expr_parse("std(x, 0.3 s)", "f", 1, 1, 0.1, resolve, NULL, &wsd, &d));
    for (int k = 0; k < 5; k++) {
        double s[4] = {k < 2 ? 1.0 : 0.044, 0, 0, 0};
        owt_expr_eval(wsd, s, &r[0]);
    }
    CHECK_NEAR(r[0], 0, 0);
    owt_expr_free(&wsd);

    /* errors: file, line, column (col0 10 + offset) */
    parse_error("x > ", OWT_E_PARSE, 14);
    parse_error("x > 2 furlong", OWT_E_PARSE, 16);
    parse_error("nosuch > 1", OWT_E_NOTFOUND, 10);
    parse_error("foo(x)", OWT_E_PARSE, 10);
    parse_error("max(x, -1)", OWT_E_PARSE, 17);
    parse_error("max(x, 2 deg)", OWT_E_PARSE, 19);
    parse_error("(x > 1", OWT_E_PARSE, 16);
    parse_error("1 < x < 3", OWT_E_PARSE, 16);
    parse_error("x y", OWT_E_PARSE, 12);
    parse_error("", OWT_E_PARSE, 10);
    char deep[400];
    memset(deep, '(', 200);
    strcpy(deep + 200, "x");
    parse_error(deep, OWT_E_PARSE, 10 + 64);
    check_labels();
    return CHECK_DONE();
}
