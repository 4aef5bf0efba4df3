/* bus_socketcan.c: the Linux SocketCAN backend (CAN_RAW, optional CAN FD). The only file of
 * the project that includes <linux/can.h>: struct frame <-> can_frame/canfd_frame
 * conversion lives here. Every system call goes through struct owt_bus_sys_ops so tests
 * can make it fail. The socket is non-blocking: a full TX queue (ENOBUFS from the qdisc,
 * EAGAIN from the socket buffer) is counted and returned, never waited for. Frames are read
 * in batches (recvmmsg into slots set up at open) and sent in batches (sendmmsg), owt/bus.h. */
#define _GNU_SOURCE /* sendmmsg, recvmmsg, struct mmsghdr */
#include <errno.h>
#include <net/if.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>

#include "bus_impl.h"

_Static_assert(FRAME_EFF == CAN_EFF_FLAG && FRAME_RTR == CAN_RTR_FLAG && FRAME_ERR == CAN_ERR_FLAG,
               "struct frame id flags must equal the kernel's can_id flags");
_Static_assert(FRAME_MAX_LEN == CANFD_MAX_DLEN, "FD payload size");
_Static_assert((FRAME_FD_XFLAGS_MASK & (CANFD_FDF | CANFD_BRS | CANFD_ESI)) == 0,
               "fd_xflags are the canfd_frame.flags bits without a FRAME_* meaning");

static int sys_ioctl(int fd, unsigned long req, void *arg)
{
    return ioctl(fd, req, arg);
}

#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40
#endif
#ifndef SO_MEMINFO
#define SO_MEMINFO 55
#endif
#define MEMINFO_VARS 9  /* SK_MEMINFO_VARS of linux/sock_diag.h (Linux 4.6 on) */
#define MEMINFO_DROPS 8 /* SK_MEMINFO_DROPS */

const struct owt_bus_sys_ops owt_bus_sys_real = {
    .socket = socket,
    .setsockopt = setsockopt,
    .getsockopt = getsockopt,
    .ioctl = sys_ioctl,
    .bind = bind,
    .write = write,
    .recvmsg = recvmsg,
    .close = close,
    .sendmmsg = sendmmsg,
    .recvmmsg = recvmmsg,
};

/* Control buffer for one SCM_TIMESTAMPNS and one SO_RXQ_OVFL message. */
#define CTRL_SIZE (CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(uint32_t)))
#define TX_BATCH 32 /* frames per sendmmsg */

union sc_cf {
    struct can_frame cc;
    struct canfd_frame fd;
};

/* One frame's receive buffers (a recvmmsg slot). */
struct sc_rxslot {
    union sc_cf buf;
    _Alignas(size_t) char ctrl[CTRL_SIZE]; /* cmsghdr alignment is that of size_t */
};

struct bus_socketcan {
    struct owt_bus base; /* first */
    const struct owt_bus_sys_ops *sys;
    int sock;
    char ifname[IFNAMSIZ];
    int64_t real_minus_mono_ns; /* kernel stamps are CLOCK_REALTIME; measured at open */
    uint32_t drops_raw;         /* the kernel's 32-bit drop count as last seen (wraps) */
    /* the receive batch: constant fields set once at open, out of the hot path (candump does
     * so); slots rx_next..rx_n-1 were read and are not returned yet */
    struct sc_rxslot rx[OWT_BUS_RX_BATCH];
    struct iovec riov[OWT_BUS_RX_BATCH];
    struct mmsghdr rmsg[OWT_BUS_RX_BATCH];
    unsigned rx_n, rx_next;
};

static int64_t ts_ns(const struct timespec *t)
{
    return (int64_t)t->tv_sec * 1000000000 + t->tv_nsec;
}

static int opt_on(struct bus_socketcan *s, int level, int name, int val, const char *what,
                  struct owt_diag *d)
{
    if (s->sys->setsockopt(s->sock, level, name, &val, sizeof val) < 0) {
        int e = errno;
        return owt_diag_set(d, -e, s->ifname, 0, "setsockopt(%s): %s", what, strerror(e));
    }
    return 0;
}

static int sc_open(struct owt_bus *b, const char *spec, const struct owt_bus_opts *o,
                   struct owt_diag *d)
{
    struct bus_socketcan *s = (struct bus_socketcan *)b;
    s->sock = -1;
    s->sys = o->sys ? o->sys : &owt_bus_sys_real;
    if (!spec[0] || strlen(spec) >= IFNAMSIZ)
        return owt_diag_set(d, OWT_E_CONFIG, spec, 0, "bad CAN interface name '%s'", spec);
    snprintf(s->ifname, sizeof s->ifname, "%s", spec);

    s->sock = s->sys->socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (s->sock < 0) {
        int e = errno;
        if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT)
            return owt_diag_set(d, OWT_E_BUSDOWN, spec, 0,
                                "this kernel has no SocketCAN (modprobe can-raw vcan, or run "
                                "under tools/vcan-run): %s",
                                strerror(e));
        return owt_diag_set(d, -e, spec, 0, "socket(PF_CAN): %s", strerror(e));
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", spec);
    if (s->sys->ioctl(s->sock, SIOCGIFINDEX, &ifr) < 0) {
        int e = errno;
        if (e == ENODEV)
            return owt_diag_set(d, OWT_E_BUSDOWN, spec, 0,
                                "no CAN interface '%s' (for a virtual one: ip link add dev %s "
                                "type vcan && ip link set up %s)",
                                spec, spec, spec);
        return owt_diag_set(d, -e, spec, 0, "ioctl(SIOCGIFINDEX): %s", strerror(e));
    }
    int ifindex = ifr.ifr_ifindex;
    if (s->sys->ioctl(s->sock, SIOCGIFFLAGS, &ifr) < 0) {
        int e = errno;
        return owt_diag_set(d, -e, spec, 0, "ioctl(SIOCGIFFLAGS): %s", strerror(e));
    }
    if (!(ifr.ifr_flags & IFF_UP))
        return owt_diag_set(d, OWT_E_BUSDOWN, spec, 0,
                            "CAN interface '%s' is down (ip link set up %s)", spec, spec);
    if (o->fd) {
        if (s->sys->ioctl(s->sock, SIOCGIFMTU, &ifr) < 0) {
            int e = errno;
            return owt_diag_set(d, -e, spec, 0, "ioctl(SIOCGIFMTU): %s", strerror(e));
        }
        if (ifr.ifr_mtu != (int)CANFD_MTU)
            return owt_diag_set(d, OWT_E_UNSUPPORTED, spec, 0,
                                "'%s' is not CAN FD capable (MTU %d; ip link set %s mtu 72)", spec,
                                ifr.ifr_mtu, spec);
        int rc = opt_on(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, 1, "CAN_RAW_FD_FRAMES", d);
        if (rc < 0)
            return rc;
    } else {
        /* a classic run still reads CAN FD frames (on an FD-capable interface), so that a
         * receiver sees and counts them instead of the kernel filtering them out unseen;
         * sending stays classic. A kernel without the option: as before. */
        int one = 1;
        (void)s->sys->setsockopt(s->sock, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one);
    }
    int rc = opt_on(s, SOL_SOCKET, SO_TIMESTAMPNS, 1, "SO_TIMESTAMPNS", d);
    /* every frame then carries the socket's receive-queue drop count (Linux 2.6.33 on) */
    if (rc == 0)
        rc = opt_on(s, SOL_SOCKET, SO_RXQ_OVFL, 1, "SO_RXQ_OVFL", d);
    if (rc == 0 && o->recv_own)
        rc = opt_on(s, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, 1, "CAN_RAW_RECV_OWN_MSGS", d);
    if (rc == 0 && o->err_frames)
        rc = opt_on(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, (int)CAN_ERR_MASK, "CAN_RAW_ERR_FILTER", d);
    if (rc < 0)
        return rc;

    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifindex;
    if (s->sys->bind(s->sock, (struct sockaddr *)&addr, sizeof addr) < 0) {
        int e = errno;
        return owt_diag_set(d, e == ENETDOWN ? OWT_E_BUSDOWN : -e, spec, 0, "bind(%s): %s", spec,
                            strerror(e));
    }
    struct timespec rt, mono;
    clock_gettime(CLOCK_REALTIME, &rt);
    clock_gettime(CLOCK_MONOTONIC, &mono);
    s->real_minus_mono_ns = ts_ns(&rt) - ts_ns(&mono);

    for (size_t i = 0; i < OWT_BUS_RX_BATCH; i++) {
        s->riov[i].iov_base = &s->rx[i].buf;
        s->riov[i].iov_len = sizeof s->rx[i].buf;
        s->rmsg[i].msg_hdr.msg_iov = &s->riov[i];
        s->rmsg[i].msg_hdr.msg_iovlen = 1;
    }
    return 0;
}

/* The kernel's drop count is a wrapping u32: add what it grew by since last seen (a figure
 * older than the one we have, from SO_MEMINFO, is not a wrap: less than 2^31 apart). */
static void take_drops(struct bus_socketcan *s, uint32_t raw)
{
    uint32_t grew = raw - s->drops_raw;
    if (grew && grew < 0x80000000u) {
        s->base.stats.rx_dropped += grew;
        s->drops_raw = raw;
    }
}

static int is_down(int e)
{
    return e == ENETDOWN || e == ENODEV || e == ENXIO;
}

/* f as the kernel's can_frame / canfd_frame in cf; returns the bytes to write (the MTU). */
static size_t to_wire(const struct frame *f, union sc_cf *cf)
{
    memset(cf, 0, sizeof *cf);
    if (f->flags & FRAME_FD) {
        cf->fd.can_id = f->id;
        cf->fd.len = f->len;
        cf->fd.flags = (uint8_t)(CANFD_FDF | ((f->flags & FRAME_BRS) ? CANFD_BRS : 0) |
                                 ((f->flags & FRAME_ESI) ? CANFD_ESI : 0) |
                                 (f->fd_xflags & FRAME_FD_XFLAGS_MASK));
        memcpy(cf->fd.data, f->data, f->len);
        return CANFD_MTU;
    }
    cf->cc.can_id = f->id;
    cf->cc.len = f->len;
    if (f->len == CAN_MAX_DLEN && f->len8_dlc > CAN_MAX_DLEN && f->len8_dlc <= CAN_MAX_RAW_DLC)
        cf->cc.len8_dlc = f->len8_dlc;
    memcpy(cf->cc.data, f->data, f->len);
    return CAN_MTU;
}

/* A failed send's errno, counted: the send's return code. */
static int tx_error(struct owt_bus *b, int e)
{
    if (e == ENOBUFS || e == EAGAIN || e == EWOULDBLOCK) {
        b->stats.tx_full++;
        return -e;
    }
    b->stats.tx_errors++;
    return is_down(e) ? OWT_E_BUSDOWN : -e;
}

static int sc_send(struct owt_bus *b, const struct frame *f)
{
    struct bus_socketcan *s = (struct bus_socketcan *)b;
    union sc_cf cf;
    size_t mtu = to_wire(f, &cf);
    ssize_t n = s->sys->write(s->sock, &cf, mtu);
    if (n < 0)
        return tx_error(b, errno);
    if ((size_t)n != mtu) {
        b->stats.tx_errors++;
        return -EIO;
    }
    return 0;
}

/* Up to TX_BATCH frames a sendmmsg. The kernel stops at a frame it refuses and returns the
 * count before it (the error is then lost): the next call starts at that frame and reports
 * its error, so each frame is tried once and counted as sc_send counts it. */
static size_t sc_send_many(struct owt_bus *b, const struct frame *f, size_t n, int *err)
{
    struct bus_socketcan *s = (struct bus_socketcan *)b;
    size_t done = 0;
    *err = 0;
    if (!s->sys->sendmmsg) {
        while (done < n && (*err = sc_send(b, &f[done])) == 0)
            done++;
        return done;
    }
    union sc_cf cf[TX_BATCH];
    struct iovec iov[TX_BATCH];
    struct mmsghdr mm[TX_BATCH];
    while (done < n) {
        unsigned m = n - done > TX_BATCH ? TX_BATCH : (unsigned)(n - done);
        memset(mm, 0, m * sizeof mm[0]);
        for (unsigned i = 0; i < m; i++) {
            iov[i].iov_base = &cf[i];
            iov[i].iov_len = to_wire(&f[done + i], &cf[i]);
            mm[i].msg_hdr.msg_iov = &iov[i];
            mm[i].msg_hdr.msg_iovlen = 1;
        }
        int r = s->sys->sendmmsg(s->sock, mm, m, MSG_DONTWAIT);
        if (r < 0) {
            *err = tx_error(b, errno);
            return done;
        }
        int ok = 0; /* the leading frames sent whole (a short write is an error) */
        while (ok < r && mm[ok].msg_len == iov[ok].iov_len)
            ok++;
        if (ok == 0 || ok < r) {
            b->stats.tx_errors++;
            *err = -EIO;
            return done + (size_t)ok;
        }
        done += (size_t)r;
    }
    return done;
}

/* The next batch from the kernel into the slots (one recvmsg into slot 0 without recvmmsg):
 * 0, -EAGAIN when nothing is queued, or the error. */
static int read_batch(struct bus_socketcan *s)
{
    unsigned want = s->sys->recvmmsg ? OWT_BUS_RX_BATCH : 1;
    for (unsigned i = 0; i < want; i++) { /* recvmsg changes these */
        struct msghdr *m = &s->rmsg[i].msg_hdr;
        m->msg_control = s->rx[i].ctrl;
        m->msg_controllen = sizeof s->rx[i].ctrl;
        m->msg_flags = 0;
    }
    int n;
    if (s->sys->recvmmsg) {
        n = s->sys->recvmmsg(s->sock, s->rmsg, want, MSG_DONTWAIT, NULL);
    } else {
        ssize_t r = s->sys->recvmsg(s->sock, &s->rmsg[0].msg_hdr, MSG_DONTWAIT);
        if (r >= 0)
            s->rmsg[0].msg_len = (unsigned)r;
        n = r < 0 ? -1 : 1;
    }
    if (n < 0) {
        int e = errno;
        if (e == EAGAIN || e == EWOULDBLOCK)
            return -EAGAIN;
        s->base.stats.rx_errors++;
        return is_down(e) ? OWT_E_BUSDOWN : -e;
    }
    if (n == 0)
        return -EAGAIN;
    s->rx_n = (unsigned)n;
    s->rx_next = 0;
    /* a short batch: the queue was empty when it was read */
    s->base.rx_empty = s->sys->recvmmsg && (unsigned)n < want;
    return 0;
}

/* One read frame (n bytes in slot's buffer, its control messages in msg) into f. */
static int take_frame(struct bus_socketcan *s, struct msghdr *msg, size_t n, const union sc_cf *buf,
                      struct frame *f)
{
    struct owt_bus *b = &s->base;
    /* the drop count first: it also covers a frame that turns out malformed below. The
     * kernel attaches it only when non-zero (sock_recv_drops). */
    uint32_t raw_drops = 0;
    struct timespec stamp = {0, 0};
    int stamped = 0, have_drops = 0;
    for (struct cmsghdr *c = CMSG_FIRSTHDR(msg); c; c = CMSG_NXTHDR(msg, c)) {
        if (c->cmsg_level != SOL_SOCKET)
            continue;
        if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof raw_drops)) {
            memcpy(&raw_drops, CMSG_DATA(c), sizeof raw_drops);
            have_drops = 1;
        } else if (c->cmsg_type == SCM_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof stamp)) {
            memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
            stamped = 1;
        }
    }
    if (have_drops)
        take_drops(s, raw_drops);
    b->rx_drop_mark = b->stats.rx_dropped;
    const struct canfd_frame *cf = &buf->fd;
    memset(f, 0, sizeof *f);
    if (n == CAN_MTU && !(msg->msg_flags & MSG_TRUNC) && cf->len <= CAN_MAX_DLEN) {
        f->len = cf->len;
        uint8_t raw_dlc = buf->cc.len8_dlc;
        if (f->len == CAN_MAX_DLEN && raw_dlc > CAN_MAX_DLEN && raw_dlc <= CAN_MAX_RAW_DLC)
            f->len8_dlc = raw_dlc;
    } else if (n == CANFD_MTU && cf->len <= CANFD_MAX_DLEN && frame_fd_len(cf->len) == cf->len) {
        f->len = cf->len;
        f->flags = (uint8_t)(FRAME_FD | ((cf->flags & CANFD_BRS) ? FRAME_BRS : 0) |
                             ((cf->flags & CANFD_ESI) ? FRAME_ESI : 0));
        f->fd_xflags = (uint8_t)(cf->flags & FRAME_FD_XFLAGS_MASK);
    } else {
        b->stats.rx_bad++;
        return OWT_E_BADFRAME;
    }
    f->id = cf->can_id;
    memcpy(f->data, cf->data, f->len);
    if (stamped) {
        f->t_ns = ts_ns(&stamp) - s->real_minus_mono_ns;
    } else {
        struct timespec t;
        clock_gettime(CLOCK_MONOTONIC, &t);
        f->t_ns = ts_ns(&t);
    }
    return 0;
}

static int sc_recv(struct owt_bus *b, struct frame *f)
{
    struct bus_socketcan *s = (struct bus_socketcan *)b;
    if (s->rx_next == s->rx_n) {
        if (b->rx_empty) { /* the last batch emptied the queue: no failing system call */
            b->rx_empty = 0;
            return -EAGAIN;
        }
        int rc = read_batch(s);
        if (rc < 0)
            return rc;
    }
    unsigned i = s->rx_next++;
    return take_frame(s, &s->rmsg[i].msg_hdr, s->rmsg[i].msg_len, &s->rx[i].buf, f);
}

static size_t sc_rx_pending(const struct owt_bus *b)
{
    const struct bus_socketcan *s = (const struct bus_socketcan *)b;
    return s->rx_n - s->rx_next;
}

static int sc_pollfd(const struct owt_bus *b)
{
    return ((const struct bus_socketcan *)b)->sock;
}

static int sc_set_filter(struct owt_bus *b, const struct owt_bus_filter *flt, size_t n)
{
    struct bus_socketcan *s = (struct bus_socketcan *)b;
    /* at most OWT_BUS_MAX_FILTERS (checked by the caller): on the stack, no allocation */
    struct can_filter cf[OWT_BUS_MAX_FILTERS];
    for (size_t i = 0; i < n; i++) {
        cf[i].can_id = flt[i].id;
        cf[i].can_mask = flt[i].mask;
    }
    if (n == 0) { /* receive everything again */
        cf[0].can_id = 0;
        cf[0].can_mask = 0;
        n = 1;
    }
    if (s->sys->setsockopt(s->sock, SOL_CAN_RAW, CAN_RAW_FILTER, cf,
                           (socklen_t)(n * sizeof cf[0])) < 0)
        return -errno;
    return 0;
}

static int sc_update_stats(struct owt_bus *b)
{
    struct bus_socketcan *s = (struct bus_socketcan *)b;
    if (s->sock < 0 || !s->sys->getsockopt)
        return 0;
    uint32_t mi[MEMINFO_VARS];
    memset(mi, 0, sizeof mi);
    socklen_t len = sizeof mi;
    if (s->sys->getsockopt(s->sock, SOL_SOCKET, SO_MEMINFO, mi, &len) < 0)
        return -errno;
    if (len > MEMINFO_DROPS * sizeof mi[0])
        take_drops(s, mi[MEMINFO_DROPS]);
    return 0;
}

static void sc_close(struct owt_bus *b)
{
    struct bus_socketcan *s = (struct bus_socketcan *)b;
    if (s->sys && s->sock >= 0)
        s->sys->close(s->sock);
    s->sock = -1;
}

const struct owt_bus_ops owt_bus_socketcan_ops = {
    .version = 1,
    .name = "socketcan",
    .obj_size = sizeof(struct bus_socketcan),
    .open = sc_open,
    .send = sc_send,
    .recv = sc_recv,
    .pollfd = sc_pollfd,
    .set_filter = sc_set_filter,
    .close = sc_close,
    .update_stats = sc_update_stats,
    .send_many = sc_send_many,
    .rx_pending = sc_rx_pending,
};
