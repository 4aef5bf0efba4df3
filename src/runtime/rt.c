/* rt.c: process setup for the periodic loop, absolute-deadline waits and the lateness
 * histogram (rt.h). The wait follows cyclictest: clock_nanosleep(TIMER_ABSTIME) on
 * CLOCK_MONOTONIC, whose return value is the error (errno is not set). */
#define _GNU_SOURCE /* CPU_SET, sched_setaffinity */
#include <errno.h>
#include <sched.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <time.h>

#include "owt/rt.h"

#define NS_PER_S 1000000000LL

int owt_rt_setup(const struct owt_rt_opts *o, struct owt_rt_setup_report *r)
{
    memset(r, 0, sizeof *r);
    if (o->lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) < 0)
        r->mlock_errno = errno;
    if (o->fifo_priority > 0) {
        struct sched_param sp = {.sched_priority = o->fifo_priority};
        if (sched_setscheduler(0, SCHED_FIFO, &sp) < 0)
            r->fifo_errno = errno;
    }
    if (prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL) != 0)
        r->slack_errno = errno;
    if (o->pin_cpu > CPU_SETSIZE) {
        r->affinity_errno = EINVAL; /* beyond any CPU set */
    } else if (o->pin_cpu > 0) {
        cpu_set_t set;
        CPU_ZERO(&set);
        CPU_SET(o->pin_cpu - 1, &set);
        if (sched_setaffinity(0, sizeof set, &set) < 0)
            r->affinity_errno = errno;
    }
    return 0;
}

int64_t owt_rt_now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (int64_t)t.tv_sec * NS_PER_S + t.tv_nsec;
}

int owt_rt_clock_start(struct owt_rt_clock *c, int64_t period_ns)
{
    if (period_ns <= 0)
        return OWT_E_RANGE;
    memset(c, 0, sizeof *c);
    c->period_ns = period_ns;
    c->deadline_ns = owt_rt_now_ns() + period_ns;
    return 0;
}

int owt_rt_wait(struct owt_rt_clock *c, struct owt_rt_hist *h, int64_t *lateness_ns,
                uint64_t *skipped)
{
    struct timespec ts = {.tv_sec = c->deadline_ns / NS_PER_S,
                          .tv_nsec = c->deadline_ns % NS_PER_S};
    int rc;
    do {
        rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL);
    } while (rc == EINTR);
    if (rc != 0)
        return -rc;
    int64_t now = owt_rt_now_ns();
    c->now_ns = now;
    int64_t late = now - c->deadline_ns;
    if (h)
        owt_rt_hist_add(h, late);
    uint64_t skip = 0;
    if (late >= c->period_ns) {
        skip = (uint64_t)(late / c->period_ns);
        c->overruns++;
        c->skipped += skip;
    }
    /* the step of this wake-up belongs to the latest passed deadline; the next one is the
     * first deadline strictly in the future */
    c->deadline_ns += (int64_t)(skip + 1) * c->period_ns;
    if (lateness_ns)
        *lateness_ns = late;
    if (skipped)
        *skipped = skip;
    return 0;
}

void owt_rt_hist_reset(struct owt_rt_hist *h)
{
    memset(h, 0, sizeof *h);
}

void owt_rt_hist_add(struct owt_rt_hist *h, int64_t late_ns)
{
    if (late_ns < 0)
        late_ns = 0;
    int64_t us = late_ns / 1000;
    if (us < OWT_RT_HIST_BINS)
        h->bin[us]++;
    else
        h->overflow++;
    h->count++;
    h->sum_ns += late_ns;
    if (late_ns > h->max_ns)
        h->max_ns = late_ns;
}

int64_t owt_rt_hist_quantile_ns(const struct owt_rt_hist *h, double q)
{
    if (h->count == 0)
        return 0;
    uint64_t want = (uint64_t)(q * (double)h->count);
    if (want >= h->count)
        want = h->count - 1;
    uint64_t acc = 0;
    for (int i = 0; i < OWT_RT_HIST_BINS; i++) {
        acc += h->bin[i];
        if (acc > want)
            return (int64_t)(i + 1) * 1000;
    }
    return h->max_ns;
}
