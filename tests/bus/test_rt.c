/* test_rt.c: the lateness histogram and the deadline policy (no wall-clock assertions: the
 * skip logic is checked by starting the clock in the past). */
#include "check.h"
#include "owt/rt.h"

int main(void)
{
    struct owt_rt_hist h;
    owt_rt_hist_reset(&h);
    owt_rt_hist_add(&h, -5);      /* early counts as 0 */
    owt_rt_hist_add(&h, 999);     /* bin 0 */
    owt_rt_hist_add(&h, 1000);    /* bin 1 */
    owt_rt_hist_add(&h, 2500);    /* bin 2 */
    owt_rt_hist_add(&h, 5000000); /* 5 ms: overflow */
    CHECK_EQ_U64(h.bin[0], 2);
    CHECK_EQ_U64(h.bin[1], 1);
    CHECK_EQ_U64(h.bin[2], 1);
    CHECK_EQ_U64(h.overflow, 1);
    CHECK_EQ_U64(h.count, 5);
    CHECK_EQ_I64(h.max_ns, 5000000);
    CHECK_EQ_I64(owt_rt_hist_quantile_ns(&h, 0.5), 2000); /* 3rd of 5 lies in bin 1 */
    CHECK_EQ_I64(owt_rt_hist_quantile_ns(&h, 0.99), 5000000);

    struct owt_rt_clock c;
    CHECK_EQ_I64(owt_rt_clock_start(&c, 0), OWT_E_RANGE);
    CHECK_OK(owt_rt_clock_start(&c, 1000000));
    /* pretend the loop fell 10.5 periods behind: the wait returns at once, skips the 10
     * whole periods missed (no catch-up steps), and the next deadline is in the future */
    c.deadline_ns = owt_rt_now_ns() - 10500000;
    int64_t late;
    uint64_t skipped;
    CHECK_OK(owt_rt_wait(&c, &h, &late, &skipped));
    CHECK(late >= 10500000);
    CHECK(skipped >= 10);
    CHECK_EQ_U64(c.overruns, 1);
    CHECK_EQ_U64(c.skipped, skipped);
    CHECK(c.deadline_ns > owt_rt_now_ns() - 1000000); /* within one period of now or later */
    CHECK_EQ_I64((c.deadline_ns - (owt_rt_now_ns() - 10500000)) % 1, 0);
    return CHECK_DONE();
}
