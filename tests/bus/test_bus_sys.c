/* test_bus_sys.c: the socketcan backend with its syscalls replaced (struct owt_bus_sys_ops),
 * so the error paths run on a host without CAN: interface missing or down, FD on a classic
 * interface, TX queue full (ENOBUFS, EAGAIN) counted without blocking, interface going down,
 * short writes, received byte counts other than CAN_MTU (16) / CANFD_MTU (72), timestamps.
 *
 * The kernel structures are written as bytes here (this file must not include
 * <linux/can.h>): can_id u32 (host order) | len u8 | flags u8 | 2 reserved | data. */
#include <errno.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <time.h>

#include "bus_impl.h"
#include "check.h"

#define FAKE_FD 77
#define MTU_CLASSIC 16
#define MTU_FD 72

static struct {
    int socket_errno, ifindex_errno, up, mtu;
    int write_errno;   /* 0: succeed */
    ssize_t write_ret; /* when write_errno == 0: bytes to report (0 = all) */
    unsigned char last[MTU_FD];
    size_t last_n;
    unsigned char rx[MTU_FD]; /* next received bytes */
    ssize_t rx_n;             /* -1: EAGAIN */
    int rx_errno;
    int64_t rx_stamp_real_ns; /* 0: no timestamp cmsg */
    uint32_t rx_drops;        /* SO_RXQ_OVFL value attached (0: none, as the kernel does) */
    uint32_t meminfo_drops;   /* SO_MEMINFO's SK_MEMINFO_DROPS */
    int closed, opts_set, ovfl_set;
} fk;

static int f_socket(int dom, int type, int proto)
{
    if (fk.socket_errno) {
        errno = fk.socket_errno;
        return -1;
    }
    return FAKE_FD;
}
static int f_setsockopt(int fd, int level, int name, const void *v, socklen_t l)
{
    fk.opts_set++;
    fk.ovfl_set += level == SOL_SOCKET && name == 40 /* SO_RXQ_OVFL */ && *(const int *)v == 1;
    return 0;
}
static int f_getsockopt(int fd, int level, int name, void *v, socklen_t *l)
{
    if (level != SOL_SOCKET || name != 55 /* SO_MEMINFO */ || *l < 9 * sizeof(uint32_t)) {
        errno = ENOPROTOOPT;
        return -1;
    }
    uint32_t mi[9] = {0};
    mi[8] = fk.meminfo_drops; /* SK_MEMINFO_DROPS */
    memcpy(v, mi, sizeof mi);
    *l = sizeof mi;
    return 0;
}
static int f_ioctl(int fd, unsigned long req, void *arg)
{
    struct ifreq *ifr = arg;
    if (req == SIOCGIFINDEX) {
        if (fk.ifindex_errno) {
            errno = fk.ifindex_errno;
            return -1;
        }
        ifr->ifr_ifindex = 3;
    } else if (req == SIOCGIFFLAGS) {
        ifr->ifr_flags = (short)(fk.up ? IFF_UP | IFF_RUNNING : 0);
    } else if (req == SIOCGIFMTU) {
        ifr->ifr_mtu = fk.mtu;
    }
    return 0;
}
static int f_bind(int fd, const struct sockaddr *a, socklen_t l)
{
    return 0;
}
static ssize_t f_write(int fd, const void *buf, size_t n)
{
    if (fk.write_errno) {
        errno = fk.write_errno;
        return -1;
    }
    memcpy(fk.last, buf, n < sizeof fk.last ? n : sizeof fk.last);
    fk.last_n = n;
    return fk.write_ret ? fk.write_ret : (ssize_t)n;
}
static ssize_t f_recvmsg(int fd, struct msghdr *m, int flags)
{
    if (fk.rx_errno) {
        errno = fk.rx_errno;
        return -1;
    }
    if (fk.rx_n < 0) {
        errno = EAGAIN;
        return -1;
    }
    memcpy(m->msg_iov[0].iov_base, fk.rx, (size_t)fk.rx_n);
    size_t used = 0;
    struct cmsghdr *c = CMSG_FIRSTHDR(m);
    if (fk.rx_stamp_real_ns) {
        c->cmsg_level = SOL_SOCKET;
        c->cmsg_type = SCM_TIMESTAMPNS;
        c->cmsg_len = CMSG_LEN(sizeof(struct timespec));
        struct timespec t = {fk.rx_stamp_real_ns / 1000000000, fk.rx_stamp_real_ns % 1000000000};
        memcpy(CMSG_DATA(c), &t, sizeof t);
        used += CMSG_SPACE(sizeof t);
        c = (struct cmsghdr *)((char *)m->msg_control + used);
    }
    if (fk.rx_drops) {
        c->cmsg_level = SOL_SOCKET;
        c->cmsg_type = 40; /* SO_RXQ_OVFL */
        c->cmsg_len = CMSG_LEN(sizeof(uint32_t));
        memcpy(CMSG_DATA(c), &fk.rx_drops, sizeof fk.rx_drops);
        used += CMSG_SPACE(sizeof(uint32_t));
    }
    m->msg_controllen = used;
    ssize_t n = fk.rx_n;
    fk.rx_n = -1; /* one frame per setup */
    return n;
}
static int f_close(int fd)
{
    fk.closed++;
    return 0;
}

static const struct owt_bus_sys_ops fake = {
    .socket = f_socket,
    .setsockopt = f_setsockopt,
    .getsockopt = f_getsockopt,
    .ioctl = f_ioctl,
    .bind = f_bind,
    .write = f_write,
    .recvmsg = f_recvmsg,
    .close = f_close,
};

static void reset(void)
{
    memset(&fk, 0, sizeof fk);
    fk.up = 1;
    fk.mtu = MTU_FD;
    fk.rx_n = -1;
}

static void put_rx(uint32_t id, uint8_t len, uint8_t flags, size_t nbytes)
{
    memset(fk.rx, 0, sizeof fk.rx);
    memcpy(fk.rx, &id, 4);
    fk.rx[4] = len;
    fk.rx[5] = flags;
    for (int i = 0; i < len && 8 + i < MTU_FD; i++)
        fk.rx[8 + i] = (uint8_t)(0xA0 + i);
    fk.rx_n = (ssize_t)nbytes;
}

static void test_open_errors(void)
{
    struct owt_bus_opts o = {.sys = &fake};
    struct owt_bus *b;
    struct owt_diag d;

    reset();
    fk.socket_errno = EAFNOSUPPORT;
    CHECK_EQ_I64(owt_bus_open("socketcan", "vcan0", &o, &b, &d), OWT_E_BUSDOWN);
    CHECK(b == NULL);
    CHECK(strstr(d.msg, "no SocketCAN") != NULL);

    reset();
    fk.ifindex_errno = ENODEV;
    CHECK_EQ_I64(owt_bus_open("socketcan", "vcan9", &o, &b, &d), OWT_E_BUSDOWN);
    CHECK(strstr(d.msg, "no CAN interface 'vcan9'") != NULL);
    CHECK_EQ_I64(fk.closed, 1); /* the socket opened before the failure is closed */

    reset();
    fk.up = 0;
    CHECK_EQ_I64(owt_bus_open("socketcan", "vcan0", &o, &b, &d), OWT_E_BUSDOWN);
    CHECK(strstr(d.msg, "is down") != NULL);

    reset();
    fk.mtu = MTU_CLASSIC;
    o.fd = 1;
    CHECK_EQ_I64(owt_bus_open("socketcan", "vcan0", &o, &b, &d), OWT_E_UNSUPPORTED);
    CHECK(strstr(d.msg, "not CAN FD capable") != NULL);

    reset();
    CHECK_EQ_I64(owt_bus_open("socketcan", "an-interface-name-too-long", &o, &b, &d), OWT_E_CONFIG);
}

static void test_send_paths(void)
{
    struct owt_bus_opts o = {.sys = &fake, .fd = 1};
    struct owt_bus *b;
    reset();
    CHECK_OK(owt_bus_open("socketcan", "vcan0", &o, &b, NULL));
    CHECK_EQ_I64(owt_bus_pollfd(b), FAKE_FD);
    struct frame f;
    memset(&f, 0, sizeof f);
    f.id = 0x123;
    f.len = 3;
    f.data[0] = 1, f.data[1] = 2, f.data[2] = 3;
    CHECK_OK(owt_bus_send(b, &f));
    CHECK_EQ_U64(fk.last_n, MTU_CLASSIC);
    uint32_t id;
    memcpy(&id, fk.last, 4);
    CHECK_EQ_U64(id, 0x123);
    CHECK_EQ_U64(fk.last[4], 3);
    CHECK_EQ_U64(fk.last[10], 3);

    f.flags = FRAME_FD | FRAME_BRS;
    f.len = 48;
    CHECK_OK(owt_bus_send(b, &f));
    CHECK_EQ_U64(fk.last_n, MTU_FD);
    CHECK_EQ_U64(fk.last[5], 0x05); /* CANFD_BRS | CANFD_FDF */

    fk.write_errno = ENOBUFS;
    CHECK_EQ_I64(owt_bus_send(b, &f), -ENOBUFS);
    fk.write_errno = EAGAIN;
    CHECK_EQ_I64(owt_bus_send(b, &f), -EAGAIN);
    CHECK_EQ_U64(owt_bus_stats(b)->tx_full, 2);
    fk.write_errno = ENETDOWN;
    CHECK_EQ_I64(owt_bus_send(b, &f), OWT_E_BUSDOWN);
    fk.write_errno = 0;
    fk.write_ret = 40; /* short write */
    CHECK_EQ_I64(owt_bus_send(b, &f), -EIO);
    CHECK_EQ_U64(owt_bus_stats(b)->tx_errors, 2);
    CHECK_EQ_U64(owt_bus_stats(b)->tx_frames, 2);
    owt_bus_close(&b);
    CHECK_EQ_I64(fk.closed, 1);
}

static void test_recv_paths(void)
{
    struct owt_bus_opts o = {.sys = &fake, .fd = 1};
    struct owt_bus *b;
    reset();
    CHECK_OK(owt_bus_open("socketcan", "vcan0", &o, &b, NULL));
    struct frame f;
    CHECK_EQ_I64(owt_bus_recv(b, &f), -EAGAIN);

    struct timespec rt, mono;
    clock_gettime(CLOCK_REALTIME, &rt);
    clock_gettime(CLOCK_MONOTONIC, &mono);
    put_rx(0x321, 8, 0, MTU_CLASSIC);
    fk.rx_stamp_real_ns = (int64_t)rt.tv_sec * 1000000000 + rt.tv_nsec;
    CHECK_OK(owt_bus_recv(b, &f));
    CHECK_EQ_U64(f.id, 0x321);
    CHECK_EQ_U64(f.len, 8);
    CHECK_EQ_U64(f.flags, 0);
    CHECK_EQ_U64(f.data[7], 0xA7);
    /* the kernel's CLOCK_REALTIME stamp comes back on CLOCK_MONOTONIC; the offset was
     * sampled at open, a few microseconds from ours: 10 ms is far above that and far
     * below the ~1e9 s gap between the two clocks */
    CHECK_NEAR((double)f.t_ns, (double)mono.tv_sec * 1e9 + (double)mono.tv_nsec, 1e7);

    put_rx(0x1FFFFFFFu | 0x80000000u, 64, 0x03, MTU_FD); /* BRS | ESI */
    CHECK_OK(owt_bus_recv(b, &f));
    CHECK_EQ_U64(f.id, 0x1FFFFFFFu | FRAME_EFF);
    CHECK_EQ_U64(f.len, 64);
    CHECK_EQ_U64(f.flags, FRAME_FD | FRAME_BRS | FRAME_ESI);
    CHECK_EQ_U64(f.data[63], 0xA0 + 63);

    put_rx(0x100, 8, 0, 10); /* neither CAN_MTU nor CANFD_MTU */
    CHECK_EQ_I64(owt_bus_recv(b, &f), OWT_E_BADFRAME);
    put_rx(0x100, 9, 0, MTU_CLASSIC); /* classic frame claiming 9 bytes */
    CHECK_EQ_I64(owt_bus_recv(b, &f), OWT_E_BADFRAME);
    put_rx(0x100, 13, 0, MTU_FD); /* 13 is not a legal FD length */
    CHECK_EQ_I64(owt_bus_recv(b, &f), OWT_E_BADFRAME);
    CHECK_EQ_U64(owt_bus_stats(b)->rx_bad, 3);

    put_rx(0x20000004u, 8, 0, MTU_CLASSIC); /* error frame: returned and counted */
    CHECK_OK(owt_bus_recv(b, &f));
    CHECK_EQ_U64(owt_bus_stats(b)->rx_err_frames, 1);

    fk.rx_errno = ENETDOWN;
    CHECK_EQ_I64(owt_bus_recv(b, &f), OWT_E_BUSDOWN);
    CHECK_EQ_U64(owt_bus_stats(b)->rx_errors, 1);
    CHECK_EQ_U64(owt_bus_stats(b)->rx_frames, 3);
    owt_bus_close(&b);
}

/* Receive-queue drops: the SO_RXQ_OVFL count on each frame (a wrapping u32, cumulative) and
 * SO_MEMINFO at the end; the drop mark is the count when the frame read was queued. */
static void test_drops(void)
{
    reset();
    struct owt_bus_opts o = {.sys = &fake};
    struct owt_bus *b = NULL;
    CHECK_OK(owt_bus_open("socketcan", "vcan0", &o, &b, NULL));
    CHECK_EQ_I64(fk.ovfl_set, 1);
    struct frame f;
    put_rx(0x123, 2, 0, MTU_CLASSIC); /* no drops yet: no cmsg */
    CHECK_OK(owt_bus_recv(b, &f));
    CHECK_EQ_U64(owt_bus_stats(b)->rx_dropped, 0);
    CHECK_EQ_U64(owt_bus_rx_drop_mark(b), 0);
    fk.rx_drops = 5;
    put_rx(0x124, 2, 0, MTU_CLASSIC);
    CHECK_OK(owt_bus_recv(b, &f));
    CHECK_EQ_U64(owt_bus_stats(b)->rx_dropped, 5);
    CHECK_EQ_U64(owt_bus_rx_drop_mark(b), 5);
    fk.rx_drops = 9; /* also taken from a frame that turns out malformed */
    put_rx(0x125, 2, 0, 10);
    CHECK_EQ_I64(owt_bus_recv(b, &f), OWT_E_BADFRAME);
    CHECK_EQ_U64(owt_bus_stats(b)->rx_dropped, 9);
    fk.meminfo_drops = 12; /* dropped after the last frame read */
    CHECK_OK(owt_bus_update_stats(b));
    CHECK_EQ_U64(owt_bus_stats(b)->rx_dropped, 12);
    CHECK_EQ_U64(owt_bus_rx_drop_mark(b), 9);
    fk.meminfo_drops = 11; /* an older figure never goes back */
    CHECK_OK(owt_bus_update_stats(b));
    CHECK_EQ_U64(owt_bus_stats(b)->rx_dropped, 12);
    owt_bus_close(&b);

    /* the kernel's u32 wraps: counted on across it */
    reset();
    CHECK_OK(owt_bus_open("socketcan", "vcan0", &o, &b, NULL));
    fk.rx_drops = 0x7FFFFFF0u;
    put_rx(0x123, 2, 0, MTU_CLASSIC);
    CHECK_OK(owt_bus_recv(b, &f));
    fk.rx_drops = 0xEFFFFFF0u;
    put_rx(0x123, 2, 0, MTU_CLASSIC);
    CHECK_OK(owt_bus_recv(b, &f));
    fk.rx_drops = 0x10;
    put_rx(0x123, 2, 0, MTU_CLASSIC);
    CHECK_OK(owt_bus_recv(b, &f));
    CHECK_EQ_U64(owt_bus_stats(b)->rx_dropped, 0x100000010ull);
    owt_bus_close(&b);
}

int main(void)
{
    test_drops();
    test_open_errors();
    test_send_paths();
    test_recv_paths();
    return CHECK_DONE();
}
