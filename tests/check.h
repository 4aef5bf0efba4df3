/* check.h: assertion macros for the tests. Each failing check prints the expression, both
 * values and the location, and counts a failure; CHECK_DONE() prints the plain closing line
 * "N passed, N failed" and returns the exit status. */
#ifndef OWT_TEST_CHECK_H
#define OWT_TEST_CHECK_H

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int check_pass_, check_fail_;

#ifdef __clang_analyzer__
/* What clang-tidy's static analyzer (tools/lint) sees: the condition evaluated, no branch. A
 * check only counts, so neither outcome changes what the test does next, but each branch
 * doubles the paths the analyzer follows: a test of a hundred checks spent the analyzer's
 * whole node budget on counter states (most of lint's time) and left later code unexplored.
 * A defect in the condition itself (a null or uninitialised read) is still seen
 * (tools/lint-selftest plants one). */
#define CHECK_(cond, ...) ((void)(cond), (void)check_pass_)
#else
#define CHECK_(cond, ...)                                                                          \
    do {                                                                                           \
        if (cond) {                                                                                \
            check_pass_++;                                                                         \
        } else {                                                                                   \
            check_fail_++;                                                                         \
            fprintf(stderr, "%s:%d: FAIL: ", __FILE__, __LINE__);                                  \
            fprintf(stderr, __VA_ARGS__);                                                          \
            fputc('\n', stderr);                                                                   \
        }                                                                                          \
    } while (0)
#endif

#define CHECK(cond) CHECK_((cond), "%s", #cond)
#define CHECK_OK(expr)                                                                             \
    do {                                                                                           \
        int rc_ = (expr);                                                                          \
        CHECK_(rc_ == 0, "%s returned %d (%s)", #expr, rc_, owt_strerror(rc_));                    \
    } while (0)
#define CHECK_EQ_I64(a, b)                                                                         \
    do {                                                                                           \
        int64_t a_ = (int64_t)(a), b_ = (int64_t)(b);                                              \
        CHECK_(a_ == b_, "%s == %s: %" PRId64 " != %" PRId64, #a, #b, a_, b_);                     \
    } while (0)
#define CHECK_EQ_U64(a, b)                                                                         \
    do {                                                                                           \
        uint64_t a_ = (uint64_t)(a), b_ = (uint64_t)(b);                                           \
        CHECK_(a_ == b_, "%s == %s: %" PRIu64 " != %" PRIu64, #a, #b, a_, b_);                     \
    } while (0)
#define CHECK_NEAR(a, b, tol)                                                                      \
    do {                                                                                           \
        double a_ = (double)(a), b_ = (double)(b), t_ = (double)(tol);                             \
        CHECK_(fabs(a_ - b_) <= t_, "%s ~ %s: %.12g vs %.12g (|diff| %.3g > tol %.3g)", #a, #b,    \
               a_, b_, fabs(a_ - b_), t_);                                                         \
    } while (0)
#define CHECK_REL(a, b, rel)                                                                       \
    do {                                                                                           \
        double a_ = (double)(a), b_ = (double)(b), r_ = (double)(rel);                             \
        CHECK_(fabs(a_ - b_) <= r_ * fabs(b_), "%s ~ %s: %.12g vs %.12g (rel %.3g > %.3g)", #a,    \
               #b, a_, b_, fabs(a_ - b_) / (fabs(b_) > 0 ? fabs(b_) : 1), r_);                     \
    } while (0)
#define CHECK_STR(a, b)                                                                            \
    do {                                                                                           \
        const char *a_ = (a), *b_ = (b);                                                           \
        CHECK_(a_ &&b_ &&strcmp(a_, b_) == 0, "%s == %s: \"%s\" != \"%s\"", #a, #b,                \
               a_ ? a_ : "(null)", b_ ? b_ : "(null)");                                            \
    } while (0)

#define CHECK_DONE()                                                                               \
    (printf("%d passed, %d failed\n", check_pass_, check_fail_), check_fail_ ? 1 : 0)

/* Path of a test-data file under tests/data (OWT_DATA_DIR set by ctest; the files and their
 * sources are listed in tests/data/MANIFEST.tsv). A missing file ends the test at once with
 * the reason (exit 1): a test never runs on, or crashes, without its input. */
static inline const char *check_data_path(char *buf, size_t size, const char *rel)
{
    const char *d = getenv("OWT_DATA_DIR");
    snprintf(buf, size, "%s/%s", d ? d : "tests/data", rel);
    if (access(buf, R_OK) != 0) {
        fprintf(stderr, "FAIL: test data %s: %s\n", buf, strerror(errno));
        printf("0 passed, 1 failed\n");
        exit(1);
    }
    return buf;
}
/* Skip the whole test (exit 77, ctest SKIP_RETURN_CODE) with the reason on stdout. */
#define CHECK_SKIP(...)                                                                            \
    do {                                                                                           \
        printf("SKIP: ");                                                                          \
        printf(__VA_ARGS__);                                                                       \
        putchar('\n');                                                                             \
        exit(77);                                                                                  \
    } while (0)
/* n doubles with the same bits (NaN payloads and the sign of zero too: not ==; through
 * integers, not memcmp, which clang-tidy rejects for doubles). */
static inline int check_same_bits(const double *a, const double *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint64_t ua, ub;
        memcpy(&ua, a + i, sizeof ua);
        memcpy(&ub, b + i, sizeof ub);
        if (ua != ub)
            return 0;
    }
    return 1;
}

/* Path of a file in the source tree (OWT_SOURCE_DIR set by ctest). */
static inline const char *check_source_path(char *buf, size_t size, const char *rel)
{
    const char *d = getenv("OWT_SOURCE_DIR");
    snprintf(buf, size, "%s/%s", d ? d : ".", rel);
    return buf;
}

#endif
