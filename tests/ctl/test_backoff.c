/* test_backoff.c: the lock-step master's first-SYNC re-sends (owt-ctl and owt-discon, both
 * through ecu_backoff_next, src/ctl/ecu_args.h; docs/bus.md 4.5) against an emulator that
 * stays silent, counted on a simulated clock that follows the rule of ecu_wait_answer()
 * (src/ctl/ecu_bus.c): a re-send when the wait since the last sending has passed, the run
 * given up once more than the --timeout has passed at a re-send time. No wall clock. */
#include <math.h>

#include "check.h"
#include "ecu_args.h"

/* Re-sends of step 0 within timeout_s of silence, the first wait retry_s; backoff 0: the old
 * fixed wait of retry_s. */
static unsigned long long silent_resends(double retry_s, double timeout_s, int backoff,
                                         double *max_wait_s)
{
    double t = 0, attempt = 0, wait_s = retry_s;
    unsigned long long n = 0;
    *max_wait_s = wait_s;
    for (;;) {
        t = attempt + wait_s;
        if (t > timeout_s)
            return n; /* "no answer to SYNC of step 0 within ..." */
        n++;
        if (backoff)
            wait_s = ecu_backoff_next(wait_s, retry_s);
        *max_wait_s = fmax(*max_wait_s, wait_s);
        attempt = t;
    }
}

int main(void)
{
    double w;
    /* the defaults (--retry-ms 100, --timeout 30; 30.05 s keeps the fixed waits' sum off
     * the boundary): 0.1, 0.3, 0.7, 1.5 s, then every 1 s to 29.5 s: 32 copies, not 300 */
    CHECK_EQ_U64(silent_resends(0.1, 30.05, 0, &w), 300);
    CHECK_EQ_U64(silent_resends(0.1, 30.05, 1, &w), 32);
    CHECK_NEAR(w, ECU_BACKOFF_MAX_S, 0);
    /* the experiment's 600 s start-up wait: 4 + 598 copies, not 6000 */
    CHECK_EQ_U64(silent_resends(0.1, 600.05, 1, &w), 602);
    /* bounded: at most log2(cap / retry) doublings, then one copy per cap */
    for (int j = 0; j < 8; j++) {
        double r = 0.001 * pow(3, j), cap = fmax(r, ECU_BACKOFF_MAX_S);
        unsigned long long n = silent_resends(r, 60, 1, &w);
        CHECK(w <= cap);
        CHECK(n <= (unsigned long long)(ceil(log2(cap / r)) + ceil(60 / cap) + 1));
    }
    /* a --retry-ms above the cap is never shortened */
    CHECK_NEAR(ecu_backoff_next(2.0, 2.0), 2.0, 0);
    CHECK_EQ_U64(silent_resends(2.0, 30, 1, &w), 15);
    /* the doubling itself */
    CHECK_NEAR(ecu_backoff_next(0.1, 0.1), 0.2, 1e-15);
    CHECK_NEAR(ecu_backoff_next(0.8, 0.1), 1.0, 0);
    return CHECK_DONE();
}
