/* app_test_discon.c: a DISCON controller library as the controller of a test procedure
 * (`owt-hil test --controller discon:LIB,INFILE`): the host of owt/discon.h with its own view
 * of the matrix (owt_discon_link) plugged into the lock-step loop (owt/ctl_loop.h) as its
 * peer, called every plant step in the order owt-discon --lockstep keeps on CAN and
 * app_discon.c in process: SYNC k, the answer decoded, DISCON called, its demands and the
 * heartbeat sent. After aviFAIL < 0 it sends the heartbeat Fault once and nothing more (the
 * emulator's watchdog then takes the plant to its safe state). */
#include <stdlib.h>
#include <string.h>

#include "app_test.h"
#include "owt/ctl_loop.h"
#include "owt/discon.h"
#include "owt/frame.h"
#include "owt/wire.h"

struct t_discon {
    struct owt_discon *host;
    struct owt_discon_link *link;
    struct owt_discon_params hp;
    unsigned long long calls;
    int failed, fault_sent;
};

static int td_sync(void *ctx, unsigned long long step, struct frame *f)
{
    struct t_discon *t = ctx;
    owt_discon_link_begin_step(t->link);
    return owt_discon_link_sync_frame(t->link, step, 0, f);
}

static int td_rx(void *ctx, const struct frame *f)
{
    struct t_discon *t = ctx;
    return owt_discon_link_rx(t->link, f);
}

static int td_step(void *ctx, struct frame *fr, size_t max, size_t *n_cmd)
{
    struct t_discon *t = ctx;
    *n_cmd = 0;
    if (max < 2)
        return OWT_E_RANGE;
    if (t->failed) {
        if (t->fault_sent)
            return 0;
        t->fault_sent = 1;
        return owt_discon_link_heartbeat_frame(t->link, OWT_WIRE_HB_FAULT, &fr[0]) == 0;
    }
    struct owt_discon_in in;
    struct owt_discon_out o;
    owt_discon_link_input(t->link, (double)t->calls * t->hp.dt_s, &in);
    int rc = owt_discon_step(t->host, &in, &o);
    t->calls++;
    if (rc == OWT_E_CONTROLLER) { /* aviFAIL < 0: no more demands */
        t->failed = t->fault_sent = 1;
        return owt_discon_link_heartbeat_frame(t->link, OWT_WIRE_HB_FAULT, &fr[0]) == 0;
    }
    if (rc)
        return rc;
    size_t n = owt_discon_link_command_frames(t->link, &o, t->hp.individual_pitch, fr, max - 1);
    *n_cmd = n;
    if (owt_discon_link_heartbeat_frame(t->link, OWT_WIRE_HB_RUNNING, &fr[n]) == 0)
        n++;
    return (int)n;
}

int app_test_discon_open(const char *lib, const char *infile, const struct owt_dbc *dbc,
                         const struct owt_cfg_node *map, double dt_s, struct owt_ctl_peer *peer,
                         struct t_discon **out, struct owt_diag *d)
{
    *out = NULL;
    struct t_discon *t = calloc(1, sizeof *t);
    if (!t)
        return OWT_E_NOMEM;
    owt_discon_params_default(&t->hp);
    t->hp.dt_s = dt_s;
    int rc = owt_discon_link_create(dbc, map, dt_s, &t->link, d);
    if (!rc && owt_discon_link_n_required(t->link) == 0)
        rc = owt_diag_set(d, OWT_E_CONFIG, "mapping", 0,
                          "the mapping sends none of the DISCON host's inputs every step");
    if (!rc)
        rc = owt_discon_open(lib, infile, "owt", &t->hp, &t->host, d);
    if (rc) {
        app_test_discon_close(&t);
        return rc;
    }
    peer->ctx = t;
    peer->sync = td_sync;
    peer->rx = td_rx;
    peer->step = td_step;
    *out = t;
    return 0;
}

void app_test_discon_close(struct t_discon **h)
{
    if (!h || !*h)
        return;
    struct t_discon *t = *h;
    if (t->host && !t->failed && t->calls) {
        struct owt_discon_in in;
        struct owt_discon_out o;
        owt_discon_link_input(t->link, (double)t->calls * t->hp.dt_s, &in);
        owt_discon_finish(t->host, &in, &o);
    }
    owt_discon_close(&t->host);
    owt_discon_link_free(&t->link);
    free(t);
    *h = NULL;
}
