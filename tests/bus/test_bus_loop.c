/* test_bus_loop.c: the generic bus layer on the loopback backend: delivery order, frame
 * validation, FD gating, full-queue refusal (never blocks), software filters, stats. */
#include <errno.h>

#include "check.h"
#include "owt/bus.h"

static struct frame mk(uint32_t id, uint8_t len, uint8_t flags, uint8_t fill)
{
    struct frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.len = len;
    f.flags = flags;
    for (int i = 0; i < len; i++)
        f.data[i] = (uint8_t)(fill + i);
    return f;
}

static void test_order_and_fd(void)
{
    struct owt_bus_opts o = {.fd = 1, .queue_len = 4};
    struct owt_bus *a, *b;
    CHECK_OK(owt_bus_loop_pair(&o, &a, &b));
    struct frame f1 = mk(0x123, 8, 0, 1),
                 f2 = mk(0x1ABCDE | FRAME_EFF, 64, FRAME_FD | FRAME_BRS, 9);
    CHECK_OK(owt_bus_send(a, &f1));
    CHECK_OK(owt_bus_send(a, &f2));
    struct frame r;
    CHECK_OK(owt_bus_recv(b, &r));
    CHECK_EQ_U64(r.id, 0x123);
    CHECK_EQ_U64(r.len, 8);
    CHECK(memcmp(r.data, f1.data, 8) == 0);
    CHECK_OK(owt_bus_recv(b, &r));
    CHECK_EQ_U64(r.id, 0x1ABCDE | FRAME_EFF);
    CHECK_EQ_U64(r.len, 64);
    CHECK_EQ_U64(r.flags, FRAME_FD | FRAME_BRS);
    CHECK(memcmp(r.data, f2.data, 64) == 0);
    CHECK_EQ_I64(owt_bus_recv(b, &r), -EAGAIN);
    /* the sender does not hear itself without recv_own */
    CHECK_EQ_I64(owt_bus_recv(a, &r), -EAGAIN);
    /* 4-frame queue: the fifth is refused with -ENOBUFS and counted, nothing blocks */
    for (int i = 0; i < 4; i++)
        CHECK_OK(owt_bus_send(b, &f1));
    CHECK_EQ_I64(owt_bus_send(b, &f1), -ENOBUFS);
    CHECK_EQ_U64(owt_bus_stats(b)->tx_full, 1);
    CHECK_EQ_U64(owt_bus_stats(b)->tx_frames, 4);
    CHECK_EQ_U64(owt_bus_stats(a)->tx_frames, 2);
    CHECK_EQ_U64(owt_bus_stats(b)->rx_frames, 2);
    /* invalid frames never reach the medium: 11-bit id overflow, illegal FD length 9 */
    struct frame bad = mk(0x800, 8, 0, 0);
    CHECK_EQ_I64(owt_bus_send(a, &bad), OWT_E_BADFRAME);
    bad = mk(0x100, 9, FRAME_FD, 0);
    CHECK_EQ_I64(owt_bus_send(a, &bad), OWT_E_BADFRAME);
    CHECK_EQ_U64(owt_bus_stats(a)->tx_invalid, 2);
    owt_bus_close(&a);
    CHECK(a == NULL);
    /* the peer is gone: sending still works (nobody listens), nothing dangles */
    CHECK_OK(owt_bus_send(b, &f1));
    owt_bus_close(&b);
    owt_bus_close(&b); /* NULL-safe */
}

static void test_fd_gate_and_filter(void)
{
    struct owt_bus *a, *b;
    CHECK_OK(owt_bus_loop_pair(NULL, &a, &b));
    struct frame fd = mk(0x200, 12, FRAME_FD, 0);
    CHECK_EQ_I64(owt_bus_send(a, &fd), OWT_E_BADFRAME); /* FD not enabled */
    struct owt_bus_filter flt[2] = {
        {0x100, FRAME_EFF | FRAME_RTR | 0x7F0}, /* 0x100..0x10F standard data frames */
        {0x18FF0000u | FRAME_EFF, FRAME_EFF | 0x1FFF0000u},
    };
    CHECK_OK(owt_bus_set_filter(b, flt, 2));
    uint32_t ids[] = {
        0x100, 0x10F, 0x110, 0x100 | FRAME_RTR, 0x18FF1234u | FRAME_EFF, 0x100 | FRAME_EFF};
    int pass[] = {1, 1, 0, 0, 1, 0};
    for (size_t i = 0; i < 6; i++) {
        struct frame f = mk(ids[i], (ids[i] & FRAME_RTR) ? 0 : 2, 0, (uint8_t)i);
        CHECK_OK(owt_bus_send(a, &f));
    }
    struct frame r;
    for (size_t i = 0; i < 6; i++) {
        if (!pass[i])
            continue;
        CHECK_OK(owt_bus_recv(b, &r));
        CHECK_EQ_U64(r.id, ids[i]);
    }
    CHECK_EQ_I64(owt_bus_recv(b, &r), -EAGAIN);
    CHECK_EQ_U64(owt_bus_stats(b)->rx_filtered, 3);
    CHECK_EQ_I64(owt_bus_set_filter(b, flt, OWT_BUS_MAX_FILTERS + 1), OWT_E_RANGE);
    CHECK_EQ_I64(owt_bus_pollfd(b), -1);
    CHECK_STR(owt_bus_backend(b), "loop");
    owt_bus_close(&b);
    owt_bus_close(&a);
}

static void test_open_errors(void)
{
    struct owt_bus *b = (struct owt_bus *)&b;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    CHECK_EQ_I64(owt_bus_open("nosuch", "x", NULL, &b, &d), OWT_E_NOTFOUND);
    CHECK(b == NULL);
    CHECK(strstr(d.msg, "unknown bus backend") != NULL);
    struct owt_bus_opts own = {.recv_own = 1, .queue_len = 2};
    CHECK_OK(owt_bus_open("loop", "self", &own, &b, NULL));
    struct frame f = mk(0x7FF, 0, 0, 0), r;
    CHECK_OK(owt_bus_send(b, &f));
    CHECK_OK(owt_bus_recv(b, &r));
    CHECK_EQ_U64(r.id, 0x7FF);
    CHECK_EQ_U64(r.len, 0);
    owt_bus_close(&b);
}

int main(void)
{
    test_order_and_fd();
    test_fd_gate_and_filter();
    test_open_errors();
    return CHECK_DONE();
}
