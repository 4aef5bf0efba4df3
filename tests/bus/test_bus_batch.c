/* test_bus_batch.c: the system calls of the socketcan backend's batched path, counted on a
 * fake kernel (struct owt_bus_sys_ops with sendmmsg/recvmmsg over an in-memory queue), so no
 * timing and no CAN are involved:
 *  - reads: one recvmmsg for a burst of up to OWT_BUS_RX_BATCH frames, and no failing read
 *    after a short batch (the next owt_bus_recv says -EAGAIN without a call); per-frame drop
 *    marks and receive stamps as with one recvmsg a frame; a malformed frame in a batch;
 *  - owt_bus_wait returns at once for frames read ahead;
 *  - sends: owt_bus_send_many in one sendmmsg, stopping at the first frame the kernel refuses
 *    (counted as owt_bus_send counts it) or the first invalid one;
 *  - the emulator's lock-step turn: one recvmmsg and one sendmmsg (a second on steps whose
 *    status frame follows other frames), and the frames it sends are those of the same run on
 *    the loopback backend, byte for byte.
 * Kernel structures are written as bytes (no <linux/can.h> here): can_id u32 | len u8 |
 * flags u8 | 2 reserved | data. */
#define _GNU_SOURCE /* struct mmsghdr */
#include <errno.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>

#include "bus_impl.h"
#include "emu_rig.h"

#define FAKE_FD 78
#define MTU_CLASSIC 16
#define MTU_FD 72
#define QCAP 256

struct raw {
    unsigned char b[MTU_FD];
    size_t n;
    uint32_t drops; /* SO_RXQ_OVFL attached when non-zero */
    int64_t stamp_real_ns;
};

static struct {
    struct raw rx[QCAP]; /* the kernel's receive queue */
    size_t rx_head, rx_n;
    struct raw tx[QCAP]; /* what was sent, in order */
    size_t tx_n;
    size_t tx_room; /* frames the TX queue still takes (then ENOBUFS) */
    unsigned recvmmsg_calls, sendmmsg_calls, other_calls;
} fk;

static int f_socket(int dom, int type, int proto)
{
    return FAKE_FD;
}
static int f_setsockopt(int fd, int level, int name, const void *v, socklen_t l)
{
    return 0;
}
static int f_ioctl(int fd, unsigned long req, void *arg)
{
    struct ifreq *ifr = arg;
    if (req == SIOCGIFINDEX)
        ifr->ifr_ifindex = 3;
    else if (req == SIOCGIFFLAGS)
        ifr->ifr_flags = (short)(IFF_UP | IFF_RUNNING);
    else if (req == SIOCGIFMTU)
        ifr->ifr_mtu = MTU_FD;
    return 0;
}
static int f_bind(int fd, const struct sockaddr *a, socklen_t l)
{
    return 0;
}
static ssize_t f_write(int fd, const void *buf, size_t n)
{
    fk.other_calls++;
    errno = EIO;
    return -1;
}
static ssize_t f_recvmsg(int fd, struct msghdr *m, int flags)
{
    fk.other_calls++;
    errno = EIO;
    return -1;
}
static int f_close(int fd)
{
    return 0;
}

static void fill_one(struct msghdr *m, const struct raw *r)
{
    memcpy(m->msg_iov[0].iov_base, r->b, r->n);
    size_t used = 0;
    struct cmsghdr *c = CMSG_FIRSTHDR(m);
    if (r->stamp_real_ns) {
        c->cmsg_level = SOL_SOCKET;
        c->cmsg_type = SCM_TIMESTAMPNS;
        c->cmsg_len = CMSG_LEN(sizeof(struct timespec));
        struct timespec t = {r->stamp_real_ns / 1000000000, r->stamp_real_ns % 1000000000};
        memcpy(CMSG_DATA(c), &t, sizeof t);
        used += CMSG_SPACE(sizeof t);
        c = (struct cmsghdr *)((char *)m->msg_control + used);
    }
    if (r->drops) {
        c->cmsg_level = SOL_SOCKET;
        c->cmsg_type = 40; /* SO_RXQ_OVFL */
        c->cmsg_len = CMSG_LEN(sizeof(uint32_t));
        memcpy(CMSG_DATA(c), &r->drops, sizeof r->drops);
        used += CMSG_SPACE(sizeof(uint32_t));
    }
    m->msg_controllen = used;
}

static int f_recvmmsg(int fd, struct mmsghdr *v, unsigned int n, int flags, struct timespec *t)
{
    fk.recvmmsg_calls++;
    if (fk.rx_n == 0) {
        errno = EAGAIN;
        return -1;
    }
    unsigned k = 0;
    for (; k < n && fk.rx_n; k++, fk.rx_n--) {
        const struct raw *r = &fk.rx[fk.rx_head++ % QCAP];
        fill_one(&v[k].msg_hdr, r);
        v[k].msg_len = (unsigned)r->n;
    }
    return (int)k;
}

static int f_sendmmsg(int fd, struct mmsghdr *v, unsigned int n, int flags)
{
    fk.sendmmsg_calls++;
    unsigned k = 0;
    for (; k < n && fk.tx_room && fk.tx_n < QCAP; k++) {
        const struct iovec *io = v[k].msg_hdr.msg_iov;
        memcpy(fk.tx[fk.tx_n].b, io->iov_base, io->iov_len);
        fk.tx[fk.tx_n++].n = io->iov_len;
        v[k].msg_len = (unsigned)io->iov_len;
        fk.tx_room--;
    }
    if (k == 0) {
        errno = ENOBUFS;
        return -1;
    }
    return (int)k; /* the kernel: the count before a refused frame, its error lost */
}

static const struct owt_bus_sys_ops fake = {
    .socket = f_socket,
    .setsockopt = f_setsockopt,
    .ioctl = f_ioctl,
    .bind = f_bind,
    .write = f_write,
    .recvmsg = f_recvmsg,
    .close = f_close,
    .sendmmsg = f_sendmmsg,
    .recvmmsg = f_recvmmsg,
};

static void reset(void)
{
    memset(&fk, 0, sizeof fk);
    fk.tx_room = (size_t)-1;
}

/* A received frame into the fake queue: a struct frame as the kernel would hand it over. */
static void queue_frame(const struct frame *f, uint32_t drops, int64_t stamp_real_ns)
{
    struct raw *r = &fk.rx[(fk.rx_head + fk.rx_n++) % QCAP];
    memset(r, 0, sizeof *r);
    memcpy(r->b, &f->id, 4);
    r->b[4] = f->len;
    r->b[5] = (f->flags & FRAME_FD) ? (uint8_t)(0x04 | ((f->flags & FRAME_BRS) ? 0x01 : 0)) : 0;
    memcpy(r->b + 8, f->data, f->len);
    r->n = (f->flags & FRAME_FD) ? MTU_FD : MTU_CLASSIC;
    r->drops = drops;
    r->stamp_real_ns = stamp_real_ns;
}

static struct frame classic(uint32_t id, uint8_t b0)
{
    struct frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.len = 8;
    f.data[0] = b0;
    return f;
}

/* What was sent, back as a struct frame (as the loop backend's peer would receive it). */
static struct frame sent_frame(size_t i)
{
    const struct raw *r = &fk.tx[i];
    struct frame f;
    memset(&f, 0, sizeof f);
    memcpy(&f.id, r->b, 4);
    f.len = r->b[4];
    if (r->n == MTU_FD)
        f.flags = (uint8_t)(FRAME_FD | ((r->b[5] & 0x01) ? FRAME_BRS : 0));
    memcpy(f.data, r->b + 8, f.len);
    return f;
}

static struct owt_bus *open_fake(void)
{
    struct owt_bus_opts o = {.sys = &fake, .fd = 1};
    struct owt_bus *b = NULL;
    CHECK_OK(owt_bus_open("socketcan", "vcan0", &o, &b, NULL));
    return b;
}

static void test_recv_batch(void)
{
    reset();
    struct owt_bus *b = open_fake();
    struct frame f;
    /* five frames, drops growing 0, 0, 2, 2, 7 (the kernel's cumulative count) */
    static const uint32_t drops[5] = {0, 0, 2, 2, 7};
    for (int i = 0; i < 5; i++)
        queue_frame(&(struct frame){.id = 0x100u + (uint32_t)i, .len = 1}, drops[i],
                    1700000000000000000 + i);
    for (int i = 0; i < 5; i++) {
        CHECK_OK(owt_bus_recv(b, &f));
        CHECK_EQ_U64(f.id, 0x100u + (uint32_t)i);
        CHECK_EQ_U64(owt_bus_rx_drop_mark(b), drops[i]); /* each frame's own mark */
        CHECK_EQ_U64(owt_bus_rx_pending(b), 4 - i);
    }
    CHECK_EQ_U64(fk.recvmmsg_calls, 1); /* the burst: one system call */
    CHECK(owt_bus_rx_drained(b));
    CHECK_EQ_I64(owt_bus_recv(b, &f), -EAGAIN);
    CHECK_EQ_U64(fk.recvmmsg_calls, 1); /* the end of the burst: no failing read */
    CHECK(!owt_bus_rx_drained(b));
    CHECK_EQ_I64(owt_bus_recv(b, &f), -EAGAIN); /* now the kernel is asked again */
    CHECK_EQ_U64(fk.recvmmsg_calls, 2);
    CHECK_EQ_U64(owt_bus_stats(b)->rx_frames, 5);
    CHECK_EQ_U64(owt_bus_stats(b)->rx_dropped, 7);

    /* 40 frames, the 3rd malformed (10 bytes): 32 + 8 in two calls, the bad one in place */
    for (int i = 0; i < 40; i++)
        queue_frame(&(struct frame){.id = 0x200u + (uint32_t)i, .len = 2}, 7, 0);
    fk.rx[(fk.rx_head + 2) % QCAP].n = 10;
    int ok = 0, bad = 0;
    int rc;
    while ((rc = owt_bus_recv(b, &f)) != -EAGAIN) {
        if (rc == OWT_E_BADFRAME) {
            CHECK_EQ_I64(ok, 2);
            bad++;
            continue;
        }
        CHECK_OK(rc);
        CHECK_EQ_U64(f.id, 0x200u + (uint32_t)(ok + bad));
        ok++;
    }
    CHECK_EQ_I64(ok, 39);
    CHECK_EQ_I64(bad, 1);
    CHECK_EQ_U64(fk.recvmmsg_calls, 4);
    CHECK_EQ_U64(owt_bus_stats(b)->rx_bad, 1);
    CHECK_EQ_U64(fk.other_calls, 0);
    owt_bus_close(&b);
}

static void test_wait_pending(void)
{
    reset();
    struct owt_bus *b = open_fake();
    for (int i = 0; i < 3; i++)
        queue_frame(&(struct frame){.id = 0x300u + (uint32_t)i, .len = 1}, 0, 0);
    struct frame f;
    CHECK_OK(owt_bus_recv(b, &f));
    /* two frames read ahead: the wait returns at once (the fake fd is never polled) */
    CHECK_EQ_I64(owt_bus_wait(b, 1000), 1);
    owt_bus_close(&b);
}

static void test_send_many(void)
{
    reset();
    struct owt_bus *b = open_fake();
    struct frame fr[40];
    for (int i = 0; i < 40; i++)
        fr[i] = classic(0x400u + (uint32_t)i, (uint8_t)i);
    int err = 1;
    CHECK_EQ_U64(owt_bus_send_many(b, fr, 5, &err), 5);
    CHECK_EQ_I64(err, 0);
    CHECK_EQ_U64(fk.sendmmsg_calls, 1);
    for (size_t i = 0; i < 5; i++) {
        struct frame g = sent_frame(i);
        CHECK_EQ_U64(g.id, fr[i].id);
        CHECK_EQ_U64(g.data[0], fr[i].data[0]);
        CHECK_EQ_U64(fk.tx[i].n, MTU_CLASSIC);
    }
    CHECK_EQ_U64(owt_bus_stats(b)->tx_frames, 5);

    /* 40 frames: 32 + 8 */
    fk.sendmmsg_calls = 0;
    CHECK_EQ_U64(owt_bus_send_many(b, fr, 40, &err), 40);
    CHECK_EQ_U64(fk.sendmmsg_calls, 2);

    /* room for 3: the kernel sends 3 and refuses the 4th in the next call */
    fk.sendmmsg_calls = 0;
    fk.tx_room = 3;
    CHECK_EQ_U64(owt_bus_send_many(b, fr, 5, &err), 3);
    CHECK_EQ_I64(err, -ENOBUFS);
    CHECK_EQ_U64(fk.sendmmsg_calls, 2);
    CHECK_EQ_U64(owt_bus_stats(b)->tx_full, 1);
    fk.tx_room = (size_t)-1;

    /* an invalid frame (9 bytes classic) stops the batch before it, nothing of it sent */
    size_t before = fk.tx_n;
    fr[2].len = 9;
    CHECK_EQ_U64(owt_bus_send_many(b, fr, 5, &err), 2);
    CHECK_EQ_I64(err, OWT_E_BADFRAME);
    CHECK_EQ_U64(fk.tx_n - before, 2);
    CHECK_EQ_U64(owt_bus_stats(b)->tx_invalid, 1);
    CHECK_EQ_U64(fk.other_calls, 0);
    owt_bus_close(&b);
}

static struct owt_emu_params ls_params(void)
{
    struct owt_emu_params p;
    owt_emu_params_default(&p);
    p.mode = OWT_EMU_LOCKSTEP;
    p.period_s = 0.01;
    p.watchdog_timeout_s = 1000;
    return p;
}

#define TURNS 40

/* The same lock-step inputs to an emulator on the loop backend (reference) and on the fake
 * kernel: the frames sent are equal, and each turn costs one read and one send (two sends
 * when the status frame, which reports the send results, follows other frames). */
static void test_emu_turn(void)
{
    struct owt_emu_params p = ls_params();
    struct rig ref, r;
    if (rig_open(&ref, &p) < 0 || rig_open(&r, &p) < 0)
        return;
    /* the second rig's emulator again, on the fake socketcan bus */
    reset();
    owt_emu_free(&r.e);
    struct owt_bus *sb = open_fake();
    struct owt_emu_setup s = {
        .dbc = r.db, .busmap = owt_cfg_root(r.map), .bus = sb, .plant = &r.pl, .params = p};
    CHECK_OK(owt_emu_create(&s, &r.e, NULL));
    size_t nref = 0;
    unsigned sends_extra = 0;
    for (int k = 0; k < TURNS; k++) {
        struct frame in[2];
        in[0] = rig_frame(&ref, "CTL_Damper", 1, "DamperForceFA", 100.0 * k, NULL, 0);
        in[1] = rig_frame(&ref, "CTL_Sync", 3, NULL, 0, NULL, 0);
        for (int i = 0; i < 2; i++) {
            CHECK_OK(owt_bus_send(ref.peer, &in[i]));
            queue_frame(&in[i], 0, 1700000000000000000 + k);
        }
        unsigned rcalls = fk.recvmmsg_calls, scalls = fk.sendmmsg_calls;
        int n = 0;
        CHECK_OK(owt_emu_lockstep_poll(ref.e, &n));
        CHECK_EQ_I64(n, 1);
        CHECK_OK(owt_emu_lockstep_poll(r.e, &n));
        CHECK_EQ_I64(n, 1);
        CHECK_EQ_U64(fk.recvmmsg_calls - rcalls, 1);
        unsigned sc = fk.sendmmsg_calls - scalls;
        CHECK(sc == 1 || sc == 2);
        sends_extra += sc - 1;
        /* the next turn finds the queue empty without a system call */
        CHECK_OK(owt_emu_lockstep_poll(r.e, &n));
        CHECK_EQ_I64(n, 0);
        CHECK_EQ_U64(fk.recvmmsg_calls - rcalls, 1);
        struct frame g;
        while (owt_bus_recv(ref.peer, &g) == 0) {
            CHECK(nref < fk.tx_n);
            if (nref >= fk.tx_n)
                break;
            struct frame h = sent_frame(nref++);
            CHECK_EQ_U64(h.id, g.id);
            CHECK_EQ_U64(h.len, g.len);
            CHECK_EQ_U64(h.flags & (FRAME_FD | FRAME_BRS), g.flags & (FRAME_FD | FRAME_BRS));
            CHECK(!memcmp(h.data, g.data, g.len));
        }
    }
    CHECK_EQ_U64(nref, fk.tx_n);
    CHECK(fk.tx_n > (size_t)TURNS);
    /* OWT_Status (100 ms: every 10th step) comes after the step's other frames */
    CHECK_EQ_U64(sends_extra, TURNS / 10);
    CHECK_EQ_U64(owt_emu_counters(r.e)->tx_frames, fk.tx_n);
    CHECK_EQ_U64(fk.other_calls, 0);
    owt_emu_free(&r.e);
    owt_bus_close(&sb);
    rig_close(&r);
    rig_close(&ref);
}

int main(void)
{
    test_recv_batch();
    test_wait_pending();
    test_send_many();
    test_emu_turn();
    return CHECK_DONE();
}
