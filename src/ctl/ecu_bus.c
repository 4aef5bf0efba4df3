/* ecu_bus.c: the controller ECU programs' send and wait (ecu_bus.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <time.h>

#include "ecu_args.h"
#include "ecu_bus.h"
#include "owt/err.h"
#include "owt/rt.h"

int ecu_send(struct owt_bus *b, const struct frame *f, size_t n, const volatile sig_atomic_t *stop,
             size_t *n_sent)
{
    size_t done = 0;
    int rc = 0, tries = 0;
    while (done < n) {
        size_t k = owt_bus_send_many(b, f + done, n - done, &rc);
        done += k;
        if (rc != -ENOBUFS && rc != -EAGAIN)
            break;
        tries = k ? 1 : tries + 1; /* up to 1000 tries a frame */
        if (tries > 1000 || *stop)
            break;
        struct timespec ts = {0, 200000}; /* the queue drains at the bus's bit rate */
        nanosleep(&ts, NULL);
        rc = 0;
    }
    if (n_sent)
        *n_sent = done;
    return done == n ? 0 : rc;
}

void ecu_wait(struct owt_bus *b, int timeout_ms)
{
    if (timeout_ms < 1)
        timeout_ms = 1;
    if (owt_bus_pollfd(b) >= 0) {
        (void)owt_bus_wait(b, timeout_ms > 50 ? 50 : timeout_ms);
    } else {
        struct timespec ts = {0, 1000000};
        nanosleep(&ts, NULL);
    }
}

static double now_s(void)
{
    return (double)owt_rt_now_ns() * 1e-9;
}

int ecu_wait_answer(struct ecu_answer *w, unsigned long long step)
{
    double t0 = now_s(), t = t0, attempt = t0, retry_s = w->retry_ms * 1e-3;
    unsigned long long step_retries = 0;
    for (;;) {
        if (t - attempt >= retry_s) {
            if (step == 0 && t - t0 > w->timeout_s) {
                fprintf(stderr,
                        "%s: no answer to SYNC of step 0 within %.3g s (is owt-hil run "
                        "--lockstep on this bus?)\n",
                        w->prog, w->timeout_s);
                return 1;
            }
            if (step > 0 && step_retries >= w->max_retries) {
                fprintf(stderr,
                        "%s: lock-step: no complete answer to step %llu after %llu "
                        "re-sends of %.6g ms: giving up\n",
                        w->prog, step, step_retries, w->retry_ms);
                return 2;
            }
            if (step == 0) {
                /* the emulator may still be starting: back off, not one copy per --retry-ms,
                 * so that copies queued before it reads do not count as retries of its first
                 * step (docs/bus.md 4.5) */
                w->n_startup_resends++;
                retry_s = ecu_backoff_next(retry_s, w->retry_ms * 1e-3);
            } else {
                step_retries++;
                w->n_retries++;
            }
            int rc = w->resend(w->ctx);
            if (rc)
                return rc;
            attempt = t;
        }
        ecu_wait(w->bus, (int)ceil((attempt + retry_s - t) * 1e3));
        struct frame f;
        int rc;
        while ((rc = owt_bus_recv(w->bus, &f)) == 0 || rc == OWT_E_BADFRAME) {
            int complete = 0;
            int hs = w->on_frame(w->ctx, rc == 0 ? &f : NULL, step, &complete);
            if (complete)
                return 0;
            if (hs)
                return hs;
        }
        if (rc != -EAGAIN)
            return rc;
        if (*w->stop)
            return 1;
        t = now_s();
    }
}
