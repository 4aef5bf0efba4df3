/* bus.c: the generic layer of the CAN transport: backend lookup by name, allocation of the
 * backend object (obj_size), frame validation before send, statistics, and the software
 * receive filter used when a backend has no set_filter op. Backends hold only what differs. */
#include <errno.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>

#include "bus_impl.h"

static const struct owt_bus_ops *const backends[] = {
    &owt_bus_socketcan_ops,
    &owt_bus_loop_ops,
};

static const struct owt_bus_opts default_opts = {0};

int owt_bus_filter_match(const struct owt_bus_filter *flt, size_t n, const struct frame *f)
{
    if (n == 0)
        return 1;
    for (size_t i = 0; i < n; i++)
        if ((f->id & flt[i].mask) == (flt[i].id & flt[i].mask))
            return 1;
    return 0;
}

int owt_bus_open(const char *backend, const char *spec, const struct owt_bus_opts *opts,
                 struct owt_bus **out, struct owt_diag *d)
{
    *out = NULL;
    if (!opts)
        opts = &default_opts;
    const struct owt_bus_ops *ops = NULL;
    for (size_t i = 0; i < sizeof backends / sizeof backends[0]; i++)
        if (backend && !strcmp(backends[i]->name, backend))
            ops = backends[i];
    if (!ops)
        return owt_diag_set(d, OWT_E_NOTFOUND, backend ? backend : "(null)", 0,
                            "unknown bus backend (known: socketcan, loop)");
    struct owt_bus *b = calloc(1, ops->obj_size);
    if (!b)
        return owt_diag_set(d, OWT_E_NOMEM, spec ? spec : "", 0, "out of memory");
    b->ops = ops;
    b->fd_enabled = opts->fd ? 1 : 0;
    int rc = ops->open(b, spec ? spec : "", opts, d);
    if (rc < 0) {
        ops->close(b);
        free(b);
        return rc;
    }
    *out = b;
    return 0;
}

void owt_bus_close(struct owt_bus **pb)
{
    if (!pb || !*pb)
        return;
    (*pb)->ops->close(*pb);
    free(*pb);
    *pb = NULL;
}

int owt_bus_send(struct owt_bus *b, const struct frame *f)
{
    if (frame_check(f) < 0 || ((f->flags & FRAME_FD) && !b->fd_enabled)) {
        b->stats.tx_invalid++;
        return OWT_E_BADFRAME;
    }
    int rc = b->ops->send(b, f);
    if (rc == 0)
        b->stats.tx_frames++;
    return rc;
}

static int frame_ok(const struct owt_bus *b, const struct frame *f)
{
    return frame_check(f) == 0 && (!(f->flags & FRAME_FD) || b->fd_enabled);
}

size_t owt_bus_send_many(struct owt_bus *b, const struct frame *f, size_t n, int *err)
{
    int e = 0;
    size_t sent = 0;
    while (sent < n && e == 0) {
        size_t valid = 0; /* the valid frames from here: one backend call */
        while (sent + valid < n && frame_ok(b, &f[sent + valid]))
            valid++;
        if (valid == 0) {
            b->stats.tx_invalid++;
            e = OWT_E_BADFRAME;
            break;
        }
        size_t k = 0;
        if (b->ops->send_many) {
            k = b->ops->send_many(b, f + sent, valid, &e);
        } else {
            while (k < valid && (e = b->ops->send(b, &f[sent + k])) == 0)
                k++;
        }
        b->stats.tx_frames += k;
        sent += k;
    }
    if (err)
        *err = e;
    return sent;
}

size_t owt_bus_rx_pending(const struct owt_bus *b)
{
    return b->ops->rx_pending ? b->ops->rx_pending(b) : 0;
}

int owt_bus_rx_drained(const struct owt_bus *b)
{
    return b->rx_empty && owt_bus_rx_pending(b) == 0;
}

int owt_bus_wait(struct owt_bus *b, int timeout_ms)
{
    if (owt_bus_rx_pending(b))
        return 1;
    int fd = owt_bus_pollfd(b);
    if (fd < 0)
        return OWT_E_UNSUPPORTED;
    struct pollfd p = {.fd = fd, .events = POLLIN};
    int n = poll(&p, 1, timeout_ms);
    if (n < 0)
        return -errno;
    if (n > 0)
        b->rx_empty = 0; /* something came since the last read found the queue empty */
    return n > 0;
}

int owt_bus_recv(struct owt_bus *b, struct frame *f)
{
    for (;;) {
        int rc = b->ops->recv(b, f);
        if (rc < 0)
            return rc;
        if (!b->ops->set_filter && !owt_bus_filter_match(b->filter, b->nfilter, f)) {
            b->stats.rx_filtered++;
            continue; /* bounded: each pass consumes one queued frame */
        }
        b->stats.rx_frames++;
        if (f->id & FRAME_ERR)
            b->stats.rx_err_frames++;
        return 0;
    }
}

int owt_bus_set_filter(struct owt_bus *b, const struct owt_bus_filter *flt, size_t n)
{
    if (n > OWT_BUS_MAX_FILTERS)
        return OWT_E_RANGE;
    if (b->ops->set_filter)
        return b->ops->set_filter(b, flt, n);
    if (n)
        memcpy(b->filter, flt, n * sizeof *flt);
    b->nfilter = n;
    return 0;
}

int owt_bus_pollfd(const struct owt_bus *b)
{
    return b->ops->pollfd ? b->ops->pollfd(b) : -1;
}

const struct owt_bus_stats *owt_bus_stats(const struct owt_bus *b)
{
    return &b->stats;
}

uint64_t owt_bus_rx_drop_mark(const struct owt_bus *b)
{
    return b->rx_drop_mark;
}

int owt_bus_update_stats(struct owt_bus *b)
{
    return b->ops->update_stats ? b->ops->update_stats(b) : 0;
}

const char *owt_bus_backend(const struct owt_bus *b)
{
    return b->ops->name;
}
