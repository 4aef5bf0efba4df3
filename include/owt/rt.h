/* rt.h: the real-time side of the bus runtime: process setup for a periodic loop (mlockall,
 * optional SCHED_FIFO), absolute-deadline waits on CLOCK_MONOTONIC (cyclictest style,
 * STYLE 4a) and an allocation-free lateness histogram with 1 us bins, overflow and max.
 *
 * Deadline policy: owt_rt_wait() sleeps until the current deadline (TIMER_ABSTIME), records
 * the wake-up lateness (now - deadline) and advances the deadline by one period. When the
 * wake-up is a whole period or more late, the missed deadlines are skipped (never run as
 * extra steps): the deadline jumps to the first one still in the future, *skipped returns
 * how many were skipped and the overrun counter grows by one.
 *
 * Only owt_rt_setup() makes system calls that change the process; it is start-up only.
 * owt_rt_wait(), owt_rt_now_ns() and the histogram functions are RT-safe. */
#ifndef OWT_RT_H
#define OWT_RT_H

#include <stdint.h>

#include "owt/err.h"

#define OWT_RT_HIST_BINS 1000 /* 1 us bins: 0..999 us; later wake-ups go to overflow */

struct owt_rt_hist {
    uint64_t bin[OWT_RT_HIST_BINS];
    uint64_t overflow;
    uint64_t count;
    int64_t max_ns;
    int64_t sum_ns;
};

struct owt_rt_clock {
    int64_t period_ns;
    int64_t deadline_ns; /* next absolute deadline, CLOCK_MONOTONIC */
    int64_t now_ns;      /* CLOCK_MONOTONIC when the last owt_rt_wait() woke (the loop turn's
                          * clock: a loop reads it here instead of asking again) */
    uint64_t overruns;   /* wake-ups that were >= one period late */
    uint64_t skipped;    /* deadlines skipped in total */
};

struct owt_rt_opts {
    int lock_memory;   /* 1: mlockall(MCL_CURRENT | MCL_FUTURE) */
    int fifo_priority; /* 0: keep SCHED_OTHER; 1..99: SCHED_FIFO at this priority */
    int pin_cpu;       /* 0: no affinity; n > 0: the calling thread on CPU n - 1 alone */
};

/* What owt_rt_setup() achieved; failures of the optional tunings are reported here (the
 * program prints them as warnings), not as errors. */
struct owt_rt_setup_report {
    int mlock_errno;    /* 0 when memory is locked (or not asked) */
    int fifo_errno;     /* 0 when SCHED_FIFO is set (or not asked) */
    int slack_errno;    /* 0 when the timer slack is 1 ns */
    int affinity_errno; /* 0 when pinned (or not asked) */
};

/* Apply opts to the calling thread/process, and always set the thread's timer slack to 1 ns
 * (prctl PR_SET_TIMERSLACK: a SCHED_OTHER thread's absolute sleeps otherwise end up to
 * 50 us late by default; SCHED_FIFO ignores the slack). Always returns 0; see report.
 * Start-up only. */
int owt_rt_setup(const struct owt_rt_opts *opts, struct owt_rt_setup_report *report);

int64_t owt_rt_now_ns(void); /* CLOCK_MONOTONIC */

/* Start the clock: first deadline = now + period_ns. OWT_E_RANGE when period_ns <= 0. */
int owt_rt_clock_start(struct owt_rt_clock *c, int64_t period_ns);
/* Sleep to the deadline and advance it (policy above). *lateness_ns (may be NULL) gets the
 * wake-up lateness, *skipped (may be NULL) the deadlines skipped now. Returns 0, or
 * -errno from clock_nanosleep (EINTR is retried). */
int owt_rt_wait(struct owt_rt_clock *c, struct owt_rt_hist *h, int64_t *lateness_ns,
                uint64_t *skipped);

void owt_rt_hist_reset(struct owt_rt_hist *h);
void owt_rt_hist_add(struct owt_rt_hist *h, int64_t lateness_ns); /* negative counts as 0 */
/* Lateness (ns, bin upper edge) below which fraction q of the samples lie; overflowed
 * samples count as max_ns. 0 when empty. */
int64_t owt_rt_hist_quantile_ns(const struct owt_rt_hist *h, double q);

#endif
