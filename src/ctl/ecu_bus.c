/* ecu_bus.c: the controller ECU programs' send and wait (ecu_bus.h). */
#include <errno.h>
#include <time.h>

#include "ecu_bus.h"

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
