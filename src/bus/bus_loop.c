/* bus_loop.c: the in-process loopback backend, the reference for unit tests. Each endpoint
 * owns a bounded FIFO; send appends to the peer's FIFO (and to its own when recv_own), so
 * delivery order is exactly send order and nothing depends on time. A full FIFO refuses the
 * frame with -ENOBUFS, as a full CAN TX queue does. Single-threaded: both endpoints of a
 * pair must be used from one thread (the unit tests alternate emulator and peer). */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "bus_impl.h"

struct bus_loop {
    struct owt_bus base; /* first */
    struct bus_loop *peer;
    int recv_own;
    size_t cap, head, count;
    struct frame *q;
    uint64_t *mark; /* per slot: drops counted before that frame was queued */
    int (*drop)(void *ctx, const struct frame *f, uint64_t index);
    void *drop_ctx;
    uint64_t arrived; /* frames offered to this endpoint (drop hook index) */
};

static int loop_open(struct owt_bus *b, const char *spec, const struct owt_bus_opts *o,
                     struct owt_diag *d)
{
    struct bus_loop *l = (struct bus_loop *)b;
    l->cap = o->queue_len ? o->queue_len : 256;
    l->recv_own = o->recv_own ? 1 : 0;
    l->q = calloc(l->cap, sizeof *l->q);
    l->mark = calloc(l->cap, sizeof *l->mark);
    if (!l->q || !l->mark)
        return owt_diag_set(d, OWT_E_NOMEM, spec, 0, "loop queue: out of memory");
    return 0;
}

static int push(struct bus_loop *l, const struct frame *f)
{
    if (l->count == l->cap)
        return -ENOBUFS;
    if (l->drop && l->drop(l->drop_ctx, f, l->arrived++)) {
        l->base.stats.rx_dropped++; /* lost in the receive queue: the sender cannot tell */
        return 0;
    }
    size_t slot = (l->head + l->count) % l->cap;
    l->q[slot] = *f;
    l->mark[slot] = l->base.stats.rx_dropped;
    l->count++;
    return 0;
}

static int loop_send(struct owt_bus *b, const struct frame *f)
{
    struct bus_loop *l = (struct bus_loop *)b;
    /* CAN is a broadcast medium: a frame is on the bus once the peer's controller has it;
     * a full peer queue means the frame could not be sent. */
    if (l->peer) {
        if (l->peer->count == l->peer->cap || (l->recv_own && l->count == l->cap)) {
            b->stats.tx_full++;
            return -ENOBUFS;
        }
        push(l->peer, f);
    } else if (l->recv_own && l->count == l->cap) {
        b->stats.tx_full++;
        return -ENOBUFS;
    }
    if (l->recv_own)
        push(l, f);
    return 0;
}

static int loop_recv(struct owt_bus *b, struct frame *f)
{
    struct bus_loop *l = (struct bus_loop *)b;
    if (l->count == 0)
        return -EAGAIN;
    *f = l->q[l->head];
    b->rx_drop_mark = l->mark[l->head];
    l->head = (l->head + 1) % l->cap;
    l->count--;
    return 0;
}

static void loop_close(struct owt_bus *b)
{
    struct bus_loop *l = (struct bus_loop *)b;
    if (l->peer)
        l->peer->peer = NULL;
    l->peer = NULL;
    free(l->q);
    free(l->mark);
    l->q = NULL;
    l->mark = NULL;
}

int owt_bus_loop_set_drop(struct owt_bus *b,
                          int (*drop)(void *ctx, const struct frame *f, uint64_t index), void *ctx)
{
    if (b->ops != &owt_bus_loop_ops)
        return OWT_E_UNSUPPORTED;
    struct bus_loop *l = (struct bus_loop *)b;
    l->drop = drop;
    l->drop_ctx = ctx;
    return 0;
}

const struct owt_bus_ops owt_bus_loop_ops = {
    .version = 1,
    .name = "loop",
    .obj_size = sizeof(struct bus_loop),
    .open = loop_open,
    .send = loop_send,
    .recv = loop_recv,
    .pollfd = NULL,     /* no fd: the tests poll by calling recv */
    .set_filter = NULL, /* the generic software filter serves */
    .close = loop_close,
};

int owt_bus_loop_pair(const struct owt_bus_opts *opts, struct owt_bus **a, struct owt_bus **b)
{
    *b = NULL;
    int rc = owt_bus_open("loop", "loop-a", opts, a, NULL);
    if (rc < 0)
        return rc;
    rc = owt_bus_open("loop", "loop-b", opts, b, NULL);
    if (rc < 0) {
        owt_bus_close(a);
        return rc;
    }
    ((struct bus_loop *)*a)->peer = (struct bus_loop *)*b;
    ((struct bus_loop *)*b)->peer = (struct bus_loop *)*a;
    return 0;
}
