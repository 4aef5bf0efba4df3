/* ctl_loop.c: the closed loop in one process (owt/ctl_loop.h): emulator and controller on
 * the two endpoints of a loop-backend pair, stepped in owt-ctl's lock-step order. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "owt/bus.h"
#include "owt/cfg.h"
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
    struct owt_ctl_peer peer;                /* peer.sync: this controller (setup peer) */
    /* setup external: the gateway between the emulator's loop endpoint and ext_bus */
    struct owt_bus *ext_bus;
    int first_wait_ms;
    int gw_cmd, gw_hb, gw_bad_cmd, gw_bad_hb; /* in force (set from the flags above at a step) */
    uint32_t sync_id, hb_id, cmd_id[LOOP_MAX_CMD_FRAMES];
    size_t n_cmd_id;
    /* the frames of the last step as they were delivered, re-sent before the SYNC of a
     * retry as owt-ctl re-sends a step's frames (so the emulator sees the same copies) */
    struct frame last[LOOP_MAX_CMD_FRAMES + 1];
    size_t n_last;
    /* external: the controller's frames of this step and of the last, as received, with
     * what the gateway did to them: a copy (its retry, read after the step) is treated as
     * its original was */
    struct frame gw_seen[2][LOOP_MAX_CMD_FRAMES + 1];
    int gw_did[2][LOOP_MAX_CMD_FRAMES + 1];
    size_t gw_n[2];
};

/* Frames offered to an endpoint so far: read, bad, filtered or dropped by its queue. */
static uint64_t offered(const struct owt_bus *b)
{
    const struct owt_bus_stats *st = owt_bus_stats(b);
    return st->rx_frames + st->rx_bad + st->rx_filtered + st->rx_dropped;
}

/* On a bus: wait until b may have a frame pending (frames it read ahead count: the kernel's
 * queue no longer has them). 0, or -ETIMEDOUT after ms. */
static int wait_ms(struct owt_bus *b, int ms)
{
    int n;
    do
        n = owt_bus_wait(b, ms);
    while (n == -EINTR);
    if (n < 0)
        return n;
    return n == 0 ? -ETIMEDOUT : 0;
}

static int wait_readable(const struct owt_ctl_loop *l, struct owt_bus *b)
{
    return wait_ms(b, l->wait_ms);
}

/* The id of the message the mapping names under key (a scalar), 0 when none. */
static uint32_t map_id(const struct owt_ctl_loop_setup *s, const char *key)
{
    const char *name = owt_cfg_scalar(owt_cfg_child(s->busmap, key));
    const struct owt_dbc_message *m = name ? owt_dbc_find_message(s->dbc, name) : NULL;
    return m ? m->id : 0;
}

/* The gateway's classes of the controller's frames: SYNC, heartbeat, commands (rx). */
static void gateway_ids(struct owt_ctl_loop *l, const struct owt_ctl_loop_setup *s)
{
    l->sync_id = map_id(s, "sync");
    l->hb_id = map_id(s, "heartbeat");
    const struct owt_cfg_node *rx = owt_cfg_child(s->busmap, "rx");
    for (size_t i = 0; rx && i < owt_cfg_len(rx) && l->n_cmd_id < LOOP_MAX_CMD_FRAMES; i++) {
        const char *name = owt_cfg_scalar(owt_cfg_child(owt_cfg_item(rx, i), "message"));
        const struct owt_dbc_message *m = name ? owt_dbc_find_message(s->dbc, name) : NULL;
        if (m)
            l->cmd_id[l->n_cmd_id++] = m->id;
    }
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
    owt_bus_close(&l->ext_bus);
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
    if (s->external) { /* the emulator behind a gateway to the controller's bus */
        if (!s->iface || !s->iface[0]) {
            free(l);
            return owt_diag_set(d, OWT_E_CONFIG, "loop", 0, "an external controller needs a bus");
        }
        l->wait_ms = (int)llround(1e3 * (s->wait_s > 0 && s->wait_s < 3600 ? s->wait_s : 5.0));
        l->first_wait_ms = (int)llround(
            1e3 * (s->first_wait_s > 0 && s->first_wait_s < 3600 ? s->first_wait_s : 60.0));
        if ((rc = owt_bus_open("socketcan", s->iface, &bo, &l->ext_bus, d)) < 0)
            goto fail;
        if ((rc = owt_bus_loop_pair(&bo, &l->emu_bus, &l->ctl_bus)) < 0) {
            rc = owt_diag_set(d, rc, "loop", 0, "loop bus: cannot open");
            goto fail;
        }
        gateway_ids(l, s);
    } else if (s->iface && s->iface[0]) {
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
    if (s->law.step && !s->peer.sync && !s->external && owt_ctl_link_n_required(l->link) == 0) {
        rc = owt_diag_set(d, OWT_E_CONFIG, "mapping", 0,
                          "the mapping sends none of the controller's inputs every step");
        goto fail;
    }
    l->law = s->law;
    l->peer = s->peer;
    if (s->external) { /* the controller is on the bus, not here */
        memset(&l->law, 0, sizeof l->law);
        memset(&l->peer, 0, sizeof l->peer);
    }
    if (l->peer.sync)
        l->law.step = NULL;
    l->gw_cmd = l->gw_hb = 1;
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

/* An answer frame to the controller's side: 1 when the step's answer is complete. */
static int ctl_rx(struct owt_ctl_loop *l, const struct frame *f)
{
    return l->peer.sync ? l->peer.rx(l->peer.ctx, f) > 0 : owt_ctl_link_rx(l->link, f);
}

/* The controller's frames of the step after its answer: the commands (*n_cmd), then the
 * heartbeat when due. The count or a negative code. */
static int ctl_frames(struct owt_ctl_loop *l, struct frame *fr, size_t max, size_t *n_cmd)
{
    if (l->peer.sync)
        return l->peer.step(l->peer.ctx, fr, max, n_cmd);
    int rc = l->law.step(l->law.ctx, owt_ctl_link_input(l->link), &l->out);
    if (rc < 0)
        return rc;
    size_t n = owt_ctl_link_command_frames(l->link, &l->out, fr, max - 1);
    *n_cmd = n;
    int hb = l->out.input_fault ? OWT_WIRE_HB_FAULT : OWT_WIRE_HB_RUNNING;
    if (l->step % l->hb_every == 0 && owt_ctl_link_heartbeat_frame(l->link, hb, &fr[n]) == 0)
        n++;
    return (int)n;
}

/* The gateway's treatment of a controller frame (in force flags): 0 drop it, else deliver
 * it (corrupted when its stream is: the CRC byte, byte 0 of every frame of the matrix). */
static int gateway_pass(const struct owt_ctl_loop *l, int is_cmd, struct frame *f)
{
    if (is_cmd ? !l->gw_cmd : !l->gw_hb)
        return 0;
    if ((is_cmd ? l->gw_bad_cmd : l->gw_bad_hb) && f->len)
        f->data[0] ^= 0xFF;
    return 1;
}

/* The flags set since the last step take force for the frames after this step's SYNC. */
static void gateway_latch(struct owt_ctl_loop *l)
{
    l->gw_cmd = !l->no_commands;
    l->gw_hb = !l->no_heartbeat;
    l->gw_bad_cmd = l->corrupt_commands;
    l->gw_bad_hb = l->corrupt_heartbeat;
}

/* Everything the emulator sent, onto the controller's bus. */
static int gateway_out(struct owt_ctl_loop *l)
{
    struct frame f;
    int rc;
    while ((rc = owt_bus_recv(l->ctl_bus, &f)) == 0)
        if ((rc = owt_bus_send(l->ext_bus, &f)) < 0)
            return rc;
    return rc == -EAGAIN ? 0 : rc;
}

static int same_bytes(const struct frame *a, const struct frame *b)
{
    return a->id == b->id && a->len == b->len && !memcmp(a->data, b->data, a->len);
}

/* One frame of the controller's bus through the gateway to the emulator. */
static void gateway_in(struct owt_ctl_loop *l, struct frame *f)
{
    uint32_t id = f->id & ~(uint32_t)FRAME_RTR;
    int is_cmd = 0;
    for (size_t i = 0; i < l->n_cmd_id; i++)
        is_cmd |= l->cmd_id[i] == id;
    if (is_cmd || (l->hb_id && id == l->hb_id)) {
        int did = -1; /* 0 dropped, 1 passed, 2 corrupted */
        for (int g = 0; g < 2 && did < 0; g++)
            for (size_t i = 0; i < l->gw_n[g] && did < 0; i++)
                if (same_bytes(&l->gw_seen[g][i], f))
                    did = l->gw_did[g][i];
        if (did < 0) {
            struct frame orig = *f;
            did = gateway_pass(l, is_cmd, f) ? (same_bytes(&orig, f) ? 1 : 2) : 0;
            if (l->gw_n[0] <= LOOP_MAX_CMD_FRAMES) {
                l->gw_seen[0][l->gw_n[0]] = orig;
                l->gw_did[0][l->gw_n[0]++] = did;
            }
        } else if (did == 2 && f->len) {
            f->data[0] ^= 0xFF;
        }
        if (!did)
            return;
    }
    owt_bus_send(l->ctl_bus, f);
}

/* External controller: forward its frames one by one until one of them (its SYNC) has run
 * exactly one emulator step, forwarding the emulator's frames back as they come. */
static int gateway_step(struct owt_ctl_loop *l)
{
    int rc;
    if (!l->announced) { /* what was sent before the emulator's boot-up was for no one */
        l->announced = 1;
        struct frame f;
        while ((rc = owt_bus_recv(l->ext_bus, &f)) == 0 || rc == OWT_E_BADFRAME)
            ;
        if ((rc = owt_emu_announce(l->emu)) < 0 || (rc = gateway_out(l)) < 0)
            return rc;
    }
    for (;;) {
        int steps = 0;
        if ((rc = owt_emu_lockstep_poll(l->emu, &steps)) < 0 || (rc = gateway_out(l)) < 0)
            return rc;
        if (steps)
            break;
        struct frame f;
        while ((rc = owt_bus_recv(l->ext_bus, &f)) == OWT_E_BADFRAME)
            ;
        if (rc == -EAGAIN) {
            if ((rc = wait_ms(l->ext_bus, l->step ? l->wait_ms : l->first_wait_ms)) < 0)
                return rc;
            continue;
        }
        if (rc < 0)
            return rc;
        gateway_in(l, &f);
    }
    gateway_latch(l);
    memcpy(l->gw_seen[1], l->gw_seen[0], sizeof l->gw_seen[0]);
    memcpy(l->gw_did[1], l->gw_did[0], sizeof l->gw_did[0]);
    l->gw_n[1] = l->gw_n[0];
    l->gw_n[0] = 0;
    l->step++;
    return 0;
}

int owt_ctl_loop_step(struct owt_ctl_loop *l)
{
    if (l->ext_bus)
        return gateway_step(l);
    struct frame f;
    int has_ctl = l->law.step || l->peer.sync;
    if (!l->announced) {
        /* the emulator's first frame, as owt-hil run's: the boot-up (EmuHeartbeat Ready) of
         * a mapping with `boot:`, so that a logged loop re-simulates as a bus run does */
        l->announced = 1;
        int arc = owt_emu_announce(l->emu);
        if (arc < 0)
            return arc;
        while (owt_bus_recv(l->ctl_bus, &f) == 0)
            ctl_rx(l, &f);
    }
    struct frame sync;
    int rc;
    if (l->peer.sync) {
        rc = l->peer.sync(l->peer.ctx, l->step, &sync);
    } else {
        owt_ctl_link_begin_step(l->link);
        rc = owt_ctl_link_sync_frame(l->link, l->step, 0, &sync);
    }
    int total = 0, complete = 0;
    /* an answer a frame fault left incomplete: the last step's frames and the SYNC again,
     * byte for byte, as owt-ctl re-sends them after --retry-ms (the emulator recognises the
     * copies and re-sends the step's answer without frame faults) */
    for (int attempt = 0; rc == 0 && attempt <= LOOP_MAX_RETRIES; attempt++) {
        if (attempt)
            l->retries++;
        for (size_t i = 0; attempt && i < l->n_last; i++)
            if ((rc = owt_bus_send(l->ctl_bus, &l->last[i])) < 0)
                return rc;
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
                complete |= ctl_rx(l, &f);
            if (rc != -EAGAIN && rc != OWT_E_BADFRAME)
                return rc;
            if (!l->on_bus || offered(l->ctl_bus) >= sent)
                break;
            if ((rc = wait_readable(l, l->ctl_bus)) < 0)
                return rc;
        }
        rc = 0;
        if (complete || !has_ctl)
            break;
    }
    if (rc < 0)
        return rc;
    if (total != 1 || (has_ctl && !complete))
        return -EPROTO;
    if (has_ctl) {
        /* the controller's frames of this step, built whatever the gateway then does with
         * them (a withheld stream's alive counters advance, as behind a real gateway) */
        gateway_latch(l);
        struct frame fr[LOOP_MAX_CMD_FRAMES + 1];
        size_t n_cmd = 0;
        int n = ctl_frames(l, fr, LOOP_MAX_CMD_FRAMES + 1, &n_cmd);
        if (n < 0)
            return n;
        l->n_last = 0;
        for (size_t i = 0; i < (size_t)n; i++) {
            if (!gateway_pass(l, i < n_cmd, &fr[i]))
                continue;
            if ((rc = owt_bus_send(l->ctl_bus, &fr[i])) < 0)
                return rc;
            l->last[l->n_last++] = fr[i];
        }
    }
    l->step++;
    return 0;
}

int owt_ctl_loop_finish(struct owt_ctl_loop *l)
{
    if (l->ext_bus) { /* what the controller sent after the last SYNC, then Stopped */
        struct frame f;
        int rc = owt_bus_wait(l->ext_bus, 0); /* the last read may have found it empty */
        if (rc < 0 && rc != -EINTR)
            return rc;
        while ((rc = owt_bus_recv(l->ext_bus, &f)) == 0 || rc == OWT_E_BADFRAME)
            if (rc == 0)
                gateway_in(l, &f);
        if ((rc = owt_emu_finish(l->emu)) < 0)
            return rc;
        return gateway_out(l);
    }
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
