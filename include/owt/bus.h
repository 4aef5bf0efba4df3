/* bus.h: the CAN transport interface: one ops table (STYLE 5.3), backends chosen by name.
 *
 * Backends: "socketcan" (Linux CAN_RAW, spec = interface name, e.g. "vcan0") and "loop"
 * (in-process, deterministic: a bounded queue per endpoint; owt_bus_loop_pair() links two
 * endpoints so that what one sends the other receives, as two nodes on one bus).
 *
 * The generic layer (bus.c) owns what backends share: lookup by name, frame validation
 * before send, statistics, and a software receive filter for backends without one.
 *
 * RT safety: owt_bus_open/owt_bus_close allocate and are start-up only. owt_bus_send,
 * owt_bus_send_many, owt_bus_recv and owt_bus_set_filter are RT-safe (no allocation, never
 * block: a full TX queue is counted and reported, never waited for); owt_bus_wait blocks up to
 * its timeout, by request.
 *
 * System calls (socketcan): frames are read in batches (recvmmsg, up to OWT_BUS_RX_BATCH a
 * call) and handed out one by one by owt_bus_recv; a batch that came back short means the
 * kernel's queue was empty then, so the next owt_bus_recv after its last frame returns -EAGAIN
 * without asking the kernel again (a burst costs one system call, not one plus a failing
 * one). owt_bus_send_many sends a tick's frames with one sendmmsg. */
#ifndef OWT_BUS_H
#define OWT_BUS_H

#include <stddef.h>
#include <stdint.h>

#include "owt/err.h"
#include "owt/frame.h"

/* Counters kept by the generic layer and the backends. Monotonic over the bus's life. */
struct owt_bus_stats {
    uint64_t tx_frames;     /* frames handed to the medium */
    uint64_t tx_full;       /* send refused because the TX queue was full (ENOBUFS/EAGAIN) */
    uint64_t tx_invalid;    /* send refused by frame validation (frame_check, FD not enabled) */
    uint64_t tx_errors;     /* other send failures (short write, interface down, ...) */
    uint64_t rx_frames;     /* frames returned to the caller (error frames included) */
    uint64_t rx_err_frames; /* of which error frames (FRAME_ERR) */
    uint64_t rx_filtered;   /* frames dropped by the software filter */
    uint64_t rx_bad;        /* received data that was not a valid frame (wrong nbytes, ...) */
    uint64_t rx_errors;     /* other receive failures */
    uint64_t rx_dropped;    /* frames the receive queue dropped before we could read them
                              * (socketcan: the kernel's SO_RXQ_OVFL count, brought up to date
                              * by every frame read and by owt_bus_update_stats(); loop: the
                              * test drop hook). Offered to this endpoint = rx_frames + rx_bad +
                              * rx_filtered + rx_dropped. */
};

/* Receive filter, as CAN_RAW's struct can_filter: a frame passes when
 * (frame.id & mask) == (id & mask). The FRAME_EFF/FRAME_RTR bits take part, so
 * {0x100, FRAME_EFF | FRAME_RTR | 0x7FF} matches only the standard data frame 0x100. */
struct owt_bus_filter {
    uint32_t id;
    uint32_t mask;
};
#define OWT_BUS_MAX_FILTERS 32

struct owt_bus;
struct owt_bus_sys_ops; /* syscall table of the socketcan backend (src/bus/bus_impl.h) */

struct owt_bus_opts {
    int fd;           /* 1: CAN FD frames allowed (send and receive) */
    int recv_own;     /* 1: also receive our own sent frames (socketcan loopback) */
    int err_frames;   /* 1: receive error frames (all error classes) */
    size_t queue_len; /* loop backend: frames per endpoint queue (0: 256) */
    const struct owt_bus_sys_ops
        *sys; /* socketcan: syscall table for tests; NULL = real; borrowed */
};

/* Backend ops (designated initializers, static const). Contract:
 * - open fills the backend struct bus.c allocated (obj_size bytes, zeroed, base set);
 *   on failure it leaves the object so that close() is still safe to call.
 * - send never blocks; returns 0, -ENOBUFS/-EAGAIN when the queue is full, OWT_E_BUSDOWN
 *   when the interface went down, or another negative code. Counting is the backend's job
 *   for tx_full/tx_errors (it knows why), the generic layer counts tx_frames/tx_invalid.
 * - recv returns 0 with *f filled, -EAGAIN when nothing is pending, OWT_E_BADFRAME when
 *   what arrived was not a frame (consumed and counted), other negative codes on failure.
 *   f->t_ns is the receive time on CLOCK_MONOTONIC. */
struct owt_bus_ops {
    int version; /* 1 */
    const char *name;
    size_t obj_size;
    int (*open)(struct owt_bus *b, const char *spec, const struct owt_bus_opts *o,
                struct owt_diag *d);                                                  /* required */
    int (*send)(struct owt_bus *b, const struct frame *f);                            /* required */
    int (*recv)(struct owt_bus *b, struct frame *f);                                  /* required */
    int (*pollfd)(const struct owt_bus *b);                                           /* optional */
    int (*set_filter)(struct owt_bus *b, const struct owt_bus_filter *flt, size_t n); /* optional */
    void (*close)(struct owt_bus *b);                                                 /* required */
    int (*update_stats)(struct owt_bus *b);                                           /* optional */
    /* optional: send f[0..n-1] (all valid) in order in as few system calls as possible, as
     * send() each, stopping at the first frame not sent: returns how many were sent, *err
     * that frame's error (counted as send() counts it). Without it the generic layer calls
     * send() per frame. */
    size_t (*send_many)(struct owt_bus *b, const struct frame *f, size_t n, int *err);
    size_t (*rx_pending)(const struct owt_bus *b); /* optional: frames read ahead, not returned */
};

/* The base of every backend object (first member). Read stats through owt_bus_stats(). */
struct owt_bus {
    const struct owt_bus_ops *ops;
    struct owt_bus_stats stats;
    int fd_enabled;
    size_t nfilter; /* software filters (used when ops->set_filter is NULL) */
    struct owt_bus_filter filter[OWT_BUS_MAX_FILTERS];
    uint64_t rx_drop_mark; /* receive-queue drops counted before the last frame read was queued */
    int rx_empty;          /* backend: the last read found the queue empty (owt_bus_recv's -EAGAIN
                   * without a system call); cleared by owt_bus_wait when the fd is readable */
};

#define OWT_BUS_RX_BATCH 32 /* frames per receive system call (socketcan: recvmmsg) */

/* Open backend ("socketcan", "loop") on spec. opts may be NULL (classic CAN, no own
 * frames, no error frames). On failure *out is NULL, d (may be NULL) says why, and the
 * return is OWT_E_NOTFOUND (unknown backend), OWT_E_BUSDOWN (interface missing or down),
 * OWT_E_NOMEM or -errno. */
int owt_bus_open(const char *backend, const char *spec, const struct owt_bus_opts *opts,
                 struct owt_bus **out, struct owt_diag *d);
void owt_bus_close(struct owt_bus **b); /* NULL-safe, clears *b */

/* Two loop endpoints linked to each other: a frame sent on one is received on the other
 * (and on the sender too when opts->recv_own). Close each with owt_bus_close(), in any order. */
int owt_bus_loop_pair(const struct owt_bus_opts *opts, struct owt_bus **a, struct owt_bus **b);

/* Validate f (frame_check; FD only when enabled) and send it. RT-safe, never blocks. */
int owt_bus_send(struct owt_bus *b, const struct frame *f);
/* Send f[0..n-1] in this order, each as owt_bus_send() would (validated, counted), in as few
 * system calls as the backend allows (socketcan: one sendmmsg for up to 64 frames). Stops at
 * the first frame not sent: returns how many were sent (a prefix: n when all were) and *err
 * (may be NULL) that frame's error, 0 when all were sent. A caller that wants every frame
 * tried goes on after the failed one; one that keeps frames in order retries it. RT-safe. */
size_t owt_bus_send_many(struct owt_bus *b, const struct frame *f, size_t n, int *err);
/* Next frame passing the filters: 0, -EAGAIN when none is pending, or a negative code.
 * -EAGAIN may come without a system call, right after the last frame of a batch that emptied
 * the kernel's queue: a caller then waits (owt_bus_wait) before it reads again. */
int owt_bus_recv(struct owt_bus *b, struct frame *f);
/* Frames the backend has read ahead and owt_bus_recv has not returned yet (socketcan: the
 * rest of the last batch). A caller that polls the fd itself must not poll while this is
 * non-zero: the frames are no longer in the kernel's queue. RT-safe, no system call. */
size_t owt_bus_rx_pending(const struct owt_bus *b);
/* 1 when the next owt_bus_recv() returns -EAGAIN without a system call (every frame of a batch
 * that emptied the kernel's queue has been returned). RT-safe. */
int owt_bus_rx_drained(const struct owt_bus *b);
/* Wait until a frame may be pending: 1 at once when frames were read ahead, else poll() on
 * the fd up to timeout_ms (-1: no limit): 1 readable, 0 timed out, -EINTR on a signal, -errno,
 * OWT_E_UNSUPPORTED for a backend without a fd (loop). */
int owt_bus_wait(struct owt_bus *b, int timeout_ms);
/* Replace the receive filters (n = 0: receive everything). OWT_E_RANGE when n is above
 * OWT_BUS_MAX_FILTERS. */
int owt_bus_set_filter(struct owt_bus *b, const struct owt_bus_filter *flt, size_t n);
/* A file descriptor that becomes readable when a frame may be pending, or -1. */
int owt_bus_pollfd(const struct owt_bus *b);
const struct owt_bus_stats *owt_bus_stats(const struct owt_bus *b);
/* Receive-queue drops that had happened when the last frame returned by owt_bus_recv() was
 * queued (socketcan: SO_RXQ_OVFL of that frame; monotonic). A receiver that compares the
 * mark of two frames knows whether anything was lost between them. RT-safe. */
uint64_t owt_bus_rx_drop_mark(const struct owt_bus *b);
/* Bring kernel-side counters up to date (socketcan: the socket's total drop count through
 * SO_MEMINFO, which also covers drops after the last frame read). One non-blocking system
 * call; 0 or -errno (backends without kernel counters: 0). */
int owt_bus_update_stats(struct owt_bus *b);

/* Loop backend, tests only: drop(ctx, f, index) is asked for every frame arriving at
 * endpoint b (index counts them from 0); returning 1 drops it as a full receive queue would
 * (counted in rx_dropped, visible in the drop mark of the next frame). NULL removes the hook.
 * OWT_E_UNSUPPORTED on other backends. */
int owt_bus_loop_set_drop(struct owt_bus *b,
                          int (*drop)(void *ctx, const struct frame *f, uint64_t index), void *ctx);
const char *owt_bus_backend(const struct owt_bus *b);

#endif
