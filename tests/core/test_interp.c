/* test_interp.c: the one table look-up (owt/interp.h): segment search at and between nodes,
 * clamping outside the table, linear values, one-point tables. */
#include "check.h"
#include "owt/interp.h"

int main(void)
{
    const double x[] = {0.0, 1.0, 2.0, 4.0, 8.0};
    const double y[] = {10.0, 20.0, 0.0, 4.0, -4.0};
    const size_t n = 5;
    CHECK_EQ_U64(owt_interp_segment(x, n, 0.0), 0);
    CHECK_EQ_U64(owt_interp_segment(x, n, 0.5), 0);
    CHECK_EQ_U64(owt_interp_segment(x, n, 1.0), 1); /* a node starts its segment */
    CHECK_EQ_U64(owt_interp_segment(x, n, 3.9), 2);
    CHECK_EQ_U64(owt_interp_segment(x, n, 7.9), 3);
    CHECK_EQ_U64(owt_interp_segment(x, n, -5.0), 0); /* clamped */
    CHECK_EQ_U64(owt_interp_segment(x, n, 50.0), 3);
    CHECK_NEAR(owt_interp_linear(x, y, n, -1.0), 10.0, 0);
    CHECK_NEAR(owt_interp_linear(x, y, n, 0.25), 12.5, 1e-15);
    CHECK_NEAR(owt_interp_linear(x, y, n, 1.5), 10.0, 1e-15);
    CHECK_NEAR(owt_interp_linear(x, y, n, 2.0), 0.0, 0);
    CHECK_NEAR(owt_interp_linear(x, y, n, 6.0), 0.0, 1e-15);
    CHECK_NEAR(owt_interp_linear(x, y, n, 8.0), -4.0, 0);
    CHECK_NEAR(owt_interp_linear(x, y, n, 9.0), -4.0, 0);
    CHECK_NEAR(owt_interp_linear(x, y, 1, 3.0), 10.0, 0);
    /* every node returns its own value exactly */
    for (size_t k = 0; k < n; k++)
        CHECK_NEAR(owt_interp_linear(x, y, n, x[k]), y[k], 0);
    return CHECK_DONE();
}
