/* ecu_bus.h: the bus side the controller ECU programs (owt-ctl, owt-discon) share: a step's
 * frames sent in order with as few system calls as the bus allows (one sendmmsg on
 * SocketCAN), the wait for the next frame, and the lock-step master's wait for a step's
 * answer with its re-sends. */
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

/* The lock-step master's wait for one step's answer (docs/bus.md 4.5), the same in both
 * programs but for what they do with each frame received. */
struct ecu_answer {
    const char *prog; /* message prefix: "owt-ctl" */
    struct owt_bus *bus;
    const volatile sig_atomic_t *stop; /* a signal's number, or 0 */
    double retry_ms;                   /* --retry-ms */
    double timeout_s;                  /* --timeout: step 0's re-sends */
    unsigned long long max_retries;    /* --retries: re-sends of a later step */
    void *ctx;
    /* Send the step's frames again, the same bytes (the emulator recognises the copies and
     * never applies them twice): 0 or the bus error. */
    int (*resend)(void *ctx);
    /* A frame received (NULL: one the bus reported malformed, OWT_E_BADFRAME): *complete = 1
     * when it completed the step's answer; returns 0 to go on, or a positive code that
     * ecu_wait_answer returns as is (the emulator's handshake: 1 it stopped, 2 another CAN
     * matrix version). */
    int (*on_frame)(void *ctx, const struct frame *f, unsigned long long step, int *complete);
    unsigned long long n_retries;         /* counted: re-sends of steps > 0 */
    unsigned long long n_startup_resends; /* counted: re-sends of step 0 */
};

/* Receive until step's answer is complete, re-sending the step's frames after each
 * --retry-ms without it: step 0 for --timeout seconds with a back-off (ecu_backoff_next, the
 * emulator may still be starting), a later step up to --retries times. Waits before it reads
 * (the answer cannot be there yet: no failing read) and reads the clock once per wake-up.
 * Returns 0 answered, 1 stopped (*stop) or no answer to step 0 (said on stderr), 2 re-sends
 * exhausted (said), an on_frame code, or a negative bus error. */
int ecu_wait_answer(struct ecu_answer *w, unsigned long long step);

#endif
