/* ecu_bus.h: the bus side the controller ECU programs (owt-ctl, owt-discon) share: a step's
 * frames sent in order with as few system calls as the bus allows (one sendmmsg on
 * SocketCAN), and the wait for the next frame. */
#ifndef ECU_BUS_H
#define ECU_BUS_H

#include <signal.h>
#include <stddef.h>

#include "owt/bus.h"

/* Send f[0..n-1] in this order (owt_bus_send_many). A frame refused by a full queue
 * (-ENOBUFS, -EAGAIN) is retried after 200 us, up to 1000 times while *stop is 0, before any
 * later frame goes, so the frames keep their order (commands before their SYNC). Returns 0,
 * or the error of the frame that could not be sent (the later ones are not sent); *n_sent
 * (may be NULL) = frames sent. */
int ecu_send(struct owt_bus *b, const struct frame *f, size_t n, const volatile sig_atomic_t *stop,
             size_t *n_sent);

/* Wait up to timeout_ms (at most 50, so that a stop request is seen) for a frame: owt_bus_wait,
 * or 1 ms of sleep on a bus without a fd. */
void ecu_wait(struct owt_bus *b, int timeout_ms);

#endif
