/* ctl_loop.c: the closed loop in one process (owt/ctl_loop.h): emulator and controller on
 * the two endpoints of a loop-backend pair, stepped in owt-ctl's lock-step order. */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>

#include "owt/bus.h"
#include "owt/ctl_loop.h"
#include "owt/dbc.h"
#include "owt/wire.h"

#define LOOP_MAX_CMD_FRAMES 8
#define LOOP_MAX_RETRIES 3

struct owt_ctl_loop {
    struct owt_bus *emu_bus, *ctl_bus;
    struct owt_emu *emu;
    struct owt_ctl_link *link;
    struct owt_ctl_law law;
    struct owt_ctl_out out;
    unsigned hb_every;
    unsigned long long step;
    int no_commands, no_heartbeat;           /* owt_ctl_loop_set_tx */
    int corrupt_commands, corrupt_heartbeat; /* owt_ctl_loop_set_corrupt */
    unsigned retries;                        /* SYNCs re-sent for incomplete answers */
    int announced;                           /* the emulator's boot-up frame was sent */
    int on_bus;                              /* two SocketCAN endpoints (setup iface) */
    int wait_ms;                             /* on_bus: the longest wait for frames */
};

/* Frames offered to an endpoint so far: read, bad, filtered or dropped by its queue. */
static uint64_t offered(const struct owt_bus *b)
{
    const struct owt_bus_stats *st = owt_bus_stats(b);
    return st->rx_frames + st->rx_bad + st->rx_filtered + st->rx_dropped;
}

/* On a bus: wait until b may have a frame pending. 0, or -ETIMEDOUT after wait_ms. */
static int wait_readable(const struct owt_ctl_loop *l, const struct owt_bus *b)
{
    struct pollfd pf = {.fd = owt_bus_pollfd(b), .events = POLLIN};
    int n;
    do
        n = poll(&pf, 1, l->wait_ms);
    while (n < 0 && errno == EINTR);
    if (n < 0)
        return -errno;
    return n == 0 ? -ETIMEDOUT : 0;
}

static int law_ref_step(void *ctx, const struct owt_ctl_in *in, struct owt_ctl_out *out)
{
    owt_ctl_step(ctx, in, out);
    return 0;
}

void owt_ctl_loop_law_ref(struct owt_ctl *c, struct owt_ctl_law *law)
{
    law->ctx = c;
    law->step = law_ref_step;
}

void owt_ctl_loop_free(struct owt_ctl_loop **lp)
{
    if (!lp || !*lp)
        return;
    struct owt_ctl_loop *l = *lp;
    owt_ctl_link_free(&l->link);
    owt_emu_free(&l->emu);
    owt_bus_close(&l->emu_bus);
    owt_bus_close(&l->ctl_bus);
    free(l);
    *lp = NULL;
}

int owt_ctl_loop_create(const struct owt_ctl_loop_setup *s, struct owt_ctl_loop **out,
                        struct owt_diag *d)
{
    *out = NULL;
    struct owt_ctl_loop *l = calloc(1, sizeof *l);
    if (!l)
        return owt_diag_set(d, OWT_E_NOMEM, "loop", 0, "out of memory");
    /* CAN FD when the matrix has FD messages, as owt-ctl and `run --fd` open the bus */
    struct owt_bus_opts bo = {0};
    for (size_t i = 0; i < owt_dbc_n_messages(s->dbc); i++)
        bo.fd |= owt_dbc_message_at(s->dbc, i)->is_fd;
    bo.queue_len = 1024;
    int rc;
    if (s->iface && s->iface[0]) {
        l->on_bus = 1;
        l->wait_ms = (int)llround(1e3 * (s->wait_s > 0 && s->wait_s < 3600 ? s->wait_s : 5.0));
        if ((rc = owt_bus_open("socketcan", s->iface, &bo, &l->emu_bus, d)) < 0 ||
            (rc = owt_bus_open("socketcan", s->iface, &bo, &l->ctl_bus, d)) < 0)
            goto fail;
    } else if ((rc = owt_bus_loop_pair(&bo, &l->emu_bus, &l->ctl_bus)) < 0) {
        free(l);
        return owt_diag_set(d, rc, "loop", 0, "loop bus: cannot open");
    }
    struct owt_emu_setup es = {.dbc = s->dbc,
                               .busmap = s->busmap,
                               .bus = l->emu_bus,
                               .plant = s->plant,
                               .params = s->params};
    es.params.mode = OWT_EMU_LOCKSTEP;
    if ((rc = owt_emu_create(&es, &l->emu, d)) < 0)
        goto fail;
    if ((rc = owt_ctl_link_create(s->dbc, s->busmap, s->constants, s->params.period_s, &l->link,
                                  d)) < 0)
        goto fail;
    if (s->law.step && owt_ctl_link_n_required(l->link) == 0) {
        rc = owt_diag_set(d, OWT_E_CONFIG, "mapping", 0,
                          "the mapping sends none of the controller's inputs every step");
        goto fail;
    }
    l->law = s->law;
    /* the heartbeat at its DBC cycle, as owt-ctl computes it */
    l->hb_every = 1;
    const struct owt_dbc_message *hb = owt_dbc_find_message(s->dbc, "CtlHeartbeat");
    if (hb && hb->cycle_time_ms > 0)
        l->hb_every =
            (unsigned)fmax(1.0, floor(hb->cycle_time_ms * 1e-3 / s->params.period_s + 1e-9));
    *out = l;
    return 0;
fail:
    owt_ctl_loop_free(&l);
    return rc;
}

int owt_ctl_loop_step(struct owt_ctl_loop *l)
{
    struct frame f;
    if (!l->announced) {
        /* the emulator's first frame, as owt-hil run's: the boot-up (EmuHeartbeat Ready) of
         * a mapping with `boot:`, so that a logged loop re-simulates as a bus run does */
        l->announced = 1;
        int arc = owt_emu_announce(l->emu);
        if (arc < 0)
            return arc;
        while (owt_bus_recv(l->ctl_bus, &f) == 0)
            owt_ctl_link_rx(l->link, &f);
    }
    owt_ctl_link_begin_step(l->link);
    struct frame sync;
    int rc = owt_ctl_link_sync_frame(l->link, l->step, 0, &sync);
    int total = 0, complete = 0;
    /* an answer a frame fault left incomplete: the SYNC again, byte for byte (the emulator
     * re-sends the step's answer without frame faults, as for owt-ctl's --retry-ms) */
    for (int attempt = 0; rc == 0 && attempt <= LOOP_MAX_RETRIES; attempt++) {
        if (attempt)
            l->retries++;
        if ((rc = owt_bus_send(l->ctl_bus, &sync)) < 0)
            return rc;
        int steps = 0;
        do {
            if ((rc = owt_emu_lockstep_poll(l->emu, &steps)) < 0)
                return rc;
            total += steps;
            /* on a bus: until the emulator has read every frame we sent (the SYNC last) */
            if (!steps && l->on_bus && offered(l->emu_bus) < owt_bus_stats(l->ctl_bus)->tx_frames &&
                (rc = wait_readable(l, l->emu_bus)) < 0)
                return rc;
        } while (steps ||
                 (l->on_bus && offered(l->emu_bus) < owt_bus_stats(l->ctl_bus)->tx_frames));
        /* on a bus: read until every frame the emulator sent has reached us */
        uint64_t sent = owt_bus_stats(l->emu_bus)->tx_frames;
        for (;;) {
            while ((rc = owt_bus_recv(l->ctl_bus, &f)) == 0)
                complete |= owt_ctl_link_rx(l->link, &f);
            if (rc != -EAGAIN && rc != OWT_E_BADFRAME)
                return rc;
            if (!l->on_bus || offered(l->ctl_bus) >= sent)
                break;
            if ((rc = wait_readable(l, l->ctl_bus)) < 0)
                return rc;
        }
        rc = 0;
        if (complete || !l->law.step)
            break;
    }
    if (rc < 0)
        return rc;
    if (total != 1 || (l->law.step && !complete))
        return -EPROTO;
    if (l->law.step) {
        if ((rc = l->law.step(l->law.ctx, owt_ctl_link_input(l->link), &l->out)) < 0)
            return rc;
        struct frame fr[LOOP_MAX_CMD_FRAMES + 1];
        size_t n = l->no_commands
                       ? 0
                       : owt_ctl_link_command_frames(l->link, &l->out, fr, LOOP_MAX_CMD_FRAMES);
        size_t n_cmd = n;
        int hb = l->out.input_fault ? OWT_WIRE_HB_FAULT : OWT_WIRE_HB_RUNNING;
        if (!l->no_heartbeat && l->step % l->hb_every == 0 &&
            owt_ctl_link_heartbeat_frame(l->link, hb, &fr[n]) == 0)
            n++;
        for (size_t i = 0; i < n; i++) {
            /* a corrupted stream: the CRC byte (byte 0 of every frame of the matrix) wrong */
            if ((i < n_cmd ? l->corrupt_commands : l->corrupt_heartbeat) && fr[i].len)
                fr[i].data[0] ^= 0xFF;
            if ((rc = owt_bus_send(l->ctl_bus, &fr[i])) < 0)
                return rc;
        }
    }
    l->step++;
    return 0;
}

int owt_ctl_loop_finish(struct owt_ctl_loop *l)
{
    int rc = owt_emu_finish(l->emu);
    /* on a bus: until the last commands have reached the emulator, as in the loop's queue */
    uint64_t sent = owt_bus_stats(l->ctl_bus)->tx_frames;
    while (rc >= 0 && l->on_bus && offered(l->emu_bus) < sent)
        if ((rc = wait_readable(l, l->emu_bus)) == 0)
            rc = owt_emu_finish(l->emu);
    return rc;
}

void owt_ctl_loop_set_corrupt(struct owt_ctl_loop *l, int commands, int heartbeat)
{
    l->corrupt_commands = commands;
    l->corrupt_heartbeat = heartbeat;
}

void owt_ctl_loop_set_tx(struct owt_ctl_loop *l, int commands, int heartbeat)
{
    l->no_commands = !commands;
    l->no_heartbeat = !heartbeat;
}

struct owt_emu *owt_ctl_loop_emu(struct owt_ctl_loop *l)
{
    return l->emu;
}

const struct owt_ctl_link *owt_ctl_loop_link(const struct owt_ctl_loop *l)
{
    return l->link;
}

const struct owt_ctl_out *owt_ctl_loop_out(const struct owt_ctl_loop *l)
{
    return &l->out;
}
