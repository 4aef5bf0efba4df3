/* app_discon.c: a DISCON library closing the loop in process (app_discon.h). Per plant step
 * k: SYNC k from the host's side of the loopback bus, the emulator steps and answers, the
 * answer is decoded; on controller steps (k a multiple of the controller period in plant
 * steps) DISCON is called and its demands go out, to be applied at the next step boundary:
 * the order owt-discon --lockstep keeps on CAN. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_discon.h"
#include "app_struct.h"
#include "owt/bus.h"
#include "owt/cfg.h"
#include "owt/dbc.h"
#include "owt/discon.h"
#include "owt/emu.h"
#include "owt/model.h"
#include "owt/frame.h"
#include "owt/out.h"
#include "owt/paths.h"
#include "owt/simulator.h"
#include "owt/wire.h"

struct app_discon {
    struct app_discon_opts o;
    struct owt_dbc *dbc;
    struct owt_cfg *map;
    struct owt_bus *emu_bus, *peer;
    struct owt_plant plant;
    struct owt_emu *emu;
    struct owt_discon *host;
    struct owt_discon_link *link;
    struct owt_discon_params hp;
    unsigned long long k, every, ctl_calls, warnings;
    int failed;
    double fail_t_s;
    struct owt_out log_out;
    FILE *log;
    char dbc_buf[4096], map_buf[4096];
};

int app_discon_parse(struct app_discon_opts *o, int argc, char **argv, int *i)
{
    const char *a = argv[*i];
    if (!strcmp(a, "--discon-collective")) {
        o->individual_pitch = 0;
        return 1;
    }
    const char *const with_value[] = {"--discon", "--discon-infile", "--discon-dt",
                                      "--dbc",    "--map",           "--discon-log"};
    int which = -1;
    for (int k = 0; k < 6; k++)
        if (!strcmp(a, with_value[k]))
            which = k;
    if (which < 0)
        return 0;
    if (*i + 1 >= argc) {
        fprintf(stderr, "%s: %s needs a value\n", o->prog, a);
        return -1;
    }
    const char *v = argv[++*i];
    switch (which) {
    case 0:
        o->lib = v;
        break;
    case 1:
        o->infile = v;
        break;
    case 2:
        if (app_parse_num(o->prog, a, v, APP_MIN_DT_S, APP_MAX_DT_S, "s", &o->dt_s))
            return -1;
        break;
    case 3:
        o->dbc = v;
        break;
    case 4:
        o->map = v;
        break;
    case 5:
        o->log = v;
        break;
    }
    return 1;
}

static int diag_fail(const char *prog, const char *what, int rc, const struct owt_diag *d)
{
    char buf[1200];
    fprintf(stderr, "%s: %s: %s\n", prog, what,
            d->msg[0] ? owt_diag_format(d, buf, sizeof buf) : owt_strerror(rc));
    return 2;
}

int app_discon_open(const struct app_discon_opts *o, struct owt_sim *sim, struct app_discon **out)
{
    *out = NULL;
    if (!o->lib || !o->infile) {
        fprintf(stderr, "%s: --discon PATH and --discon-infile FILE go together\n", o->prog);
        return 2;
    }
    struct app_discon *a = calloc(1, sizeof *a);
    if (!a) {
        fprintf(stderr, "%s: out of memory\n", o->prog);
        return 1;
    }
    a->o = *o;
    const char *prog = o->prog;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    const double dt = owt_sim_dt_s(sim);
    const double cdt = o->dt_s > 0 ? o->dt_s : dt;
    const double ratio = cdt / dt;
    a->every = (unsigned long long)llround(ratio);
    if (a->every < 1 || fabs(ratio - (double)a->every) > 1e-9 * ratio) {
        fprintf(stderr, "%s: --discon-dt %.9g s is not a whole multiple of the plant step %.9g s\n",
                prog, cdt, dt);
        free(a);
        return 2;
    }
    if (!o->dbc)
        owt_data_find("can/owt.dbc", a->dbc_buf, sizeof a->dbc_buf);
    if (!o->map)
        owt_data_find("config/busmap_discon.yaml", a->map_buf, sizeof a->map_buf);
    const char *dbc = o->dbc ? o->dbc : a->dbc_buf, *map = o->map ? o->map : a->map_buf;
    int rc, st = 2;
    if ((rc = owt_dbc_load(dbc, &a->dbc, &d))) {
        diag_fail(prog, "DBC", rc, &d);
        goto fail;
    }
    if ((rc = owt_cfg_load(map, &a->map, &d))) {
        diag_fail(prog, "mapping", rc, &d);
        goto fail;
    }
    struct owt_emu_params ep;
    owt_emu_params_default(&ep);
    ep.mode = OWT_EMU_LOCKSTEP;
    { /* the inert-command status bits, as owt-hil run sets them for this turbine */
        const struct owt_model_params *mp = owt_model_params(owt_sim_model(sim));
        ep.status_bits = (mp->damper ? 0u : OWT_EMU_F_DAMPER_INERT) |
                         (mp->rotor_speed_dof ? 0u : OWT_EMU_F_TORQUE_INERT);
    }
    ep.period_s = dt;
    ep.lock_memory = 0;
    /* the safe state after a controller failure: two controller periods, at least 0.5 s */
    ep.watchdog_timeout_s = fmax(ep.watchdog_timeout_s, 2 * cdt);
    int fd = 0;
    for (size_t i = 0; i < owt_dbc_n_messages(a->dbc); i++)
        fd |= owt_dbc_message_at(a->dbc, i)->is_fd;
    struct owt_bus_opts bo = {.fd = fd, .queue_len = 4096};
    if ((rc = owt_bus_loop_pair(&bo, &a->emu_bus, &a->peer))) {
        fprintf(stderr, "%s: loopback bus: %s\n", prog, owt_strerror(rc));
        st = 1;
        goto fail;
    }
    owt_sim_plant(sim, &a->plant);
    struct owt_emu_setup es = {.dbc = a->dbc,
                               .busmap = owt_cfg_root(a->map),
                               .bus = a->emu_bus,
                               .plant = &a->plant,
                               .params = ep};
    if ((rc = owt_emu_create(&es, &a->emu, &d))) {
        diag_fail(prog, "mapping", rc, &d);
        goto fail;
    }
    /* the host's link answers once per plant step */
    if ((rc = owt_discon_link_create(a->dbc, owt_cfg_root(a->map), dt, &a->link, &d))) {
        diag_fail(prog, "mapping", rc, &d);
        goto fail;
    }
    if (owt_discon_link_n_required(a->link) == 0) {
        fprintf(stderr,
                "%s: the mapping sends none of the controller's inputs every step (%.6g s)\n", prog,
                dt);
        goto fail;
    }
    owt_discon_params_default(&a->hp);
    a->hp.dt_s = cdt;
    a->hp.individual_pitch = o->individual_pitch;
    if ((rc = owt_discon_open(o->lib, o->infile, "owt", &a->hp, &a->host, &d))) {
        diag_fail(prog, "--discon", rc, &d);
        goto fail;
    }
    if (o->log) {
        if ((rc = owt_out_open(&a->log_out, o->log, OWT_OUT_DIRECT | (o->force ? OWT_OUT_FORCE : 0),
                               &d))) {
            char buf[1200];
            fprintf(stderr, "%s: --discon-log: %s\n", prog, owt_diag_format(&d, buf, sizeof buf));
            goto fail;
        }
        a->log = a->log_out.f;
    }
    /* the boot-up frame (Ready), as owt-hil run's first frame: the E2E counters of the
     * emulator's heartbeat then run as on the bus */
    if ((rc = owt_emu_announce(a->emu)) < 0) {
        fprintf(stderr, "%s: emulator boot-up: %s\n", prog, owt_strerror(rc));
        st = 1;
        goto fail;
    }
    *out = a;
    return 0;
fail:
    app_discon_close(&a, 1);
    return st;
}

static void log_frame(struct app_discon *a, char dir, const struct frame *f)
{
    if (!a->log)
        return;
    char t[FRAME_TEXT_MAX];
    frame_format(t, sizeof t, f);
    fprintf(a->log, "%c %s\n", dir, t);
}

static int send_logged(struct app_discon *a, const struct frame *f)
{
    int rc = owt_bus_send(a->peer, f);
    if (rc == 0)
        log_frame(a, 'T', f);
    return rc;
}

int app_discon_step(struct app_discon *a, struct owt_sim_out *out)
{
    const char *prog = a->o.prog;
    struct frame f;
    owt_discon_link_begin_step(a->link);
    int rc = owt_discon_link_sync_frame(a->link, a->k, 0, &f);
    if (!rc)
        rc = send_logged(a, &f);
    int steps = 0, total = 0;
    do {
        if (!rc)
            rc = owt_emu_lockstep_poll(a->emu, &steps);
        total += steps;
    } while (!rc && steps);
    if (rc) {
        fprintf(stderr, "%s: emulator step %llu: %s\n", prog, a->k, owt_strerror(rc));
        return rc;
    }
    if (total != 1) {
        fprintf(stderr, "%s: emulator did not step on SYNC %llu\n", prog, a->k);
        return OWT_E_CONFIG;
    }
    int complete = 0;
    while (owt_bus_recv(a->peer, &f) == 0) {
        complete |= owt_discon_link_rx(a->link, &f);
        log_frame(a, 'R', &f);
    }
    *out = *owt_emu_output(a->emu);
    if (!complete) {
        fprintf(stderr, "%s: the emulator's answer to step %llu is incomplete\n", prog, a->k);
        return OWT_E_CONFIG;
    }
    const unsigned long long k = a->k++;
    if (a->failed)
        return (owt_emu_flags(a->emu) & OWT_EMU_F_WATCHDOG) ? 1 : 0;
    if (k % a->every)
        return 0;
    struct owt_discon_in in;
    struct owt_discon_out o;
    owt_discon_link_input(a->link, (double)a->ctl_calls * a->hp.dt_s, &in);
    rc = owt_discon_step(a->host, &in, &o);
    a->ctl_calls++;
    if (rc == OWT_E_CONTROLLER) {
        /* aviFAIL < 0: no more demands; the emulator's watchdog takes the plant to its safe
         * state (owt/emu.h), the heartbeat says fault */
        fprintf(stderr, "%s: controller failed at t = %.6g s: %s\n", prog, in.t_s,
                o.msg[0] ? o.msg : "(no message)");
        a->failed = 1;
        a->fail_t_s = in.t_s;
        if (owt_discon_link_heartbeat_frame(a->link, OWT_WIRE_HB_FAULT, &f) == 0)
            send_logged(a, &f);
        return 0;
    }
    if (rc) {
        fprintf(stderr, "%s: controller at t = %.6g s: %s\n", prog, in.t_s, owt_strerror(rc));
        return rc;
    }
    if (o.fail > 0) {
        a->warnings++;
        fprintf(stderr, "%s: controller warning at t = %.6g s: %s\n", prog, in.t_s,
                o.msg[0] ? o.msg : "(no message)");
    }
    struct frame fr[16];
    size_t n = owt_discon_link_command_frames(a->link, &o, a->hp.individual_pitch, fr, 15);
    if (owt_discon_link_heartbeat_frame(a->link, OWT_WIRE_HB_RUNNING, &fr[n]) == 0)
        n++;
    for (size_t i = 0; i < n; i++)
        if ((rc = send_logged(a, &fr[i]))) {
            fprintf(stderr, "%s: loopback bus: %s\n", prog, owt_strerror(rc));
            return rc;
        }
    return 0;
}

void app_discon_close(struct app_discon **ap, int quiet)
{
    if (!ap || !*ap)
        return;
    struct app_discon *a = *ap;
    if (a->host && !a->failed) {
        struct owt_discon_in in;
        struct owt_discon_out o;
        owt_discon_link_input(a->link, (double)a->ctl_calls * a->hp.dt_s, &in);
        if (owt_discon_finish(a->host, &in, &o) == OWT_E_CONTROLLER)
            fprintf(stderr, "%s: controller, last call: %s\n", a->o.prog, o.msg);
    }
    if (!quiet && a->emu) {
        const struct owt_emu_counters *c = owt_emu_counters(a->emu);
        fprintf(stderr,
                "%s: discon: %llu controller calls every %llu plant steps, %llu warnings%s; "
                "emulator %llu steps, %llu commands applied, %llu clamped\n",
                a->o.prog, (unsigned long long)owt_discon_calls(a->host), a->every, a->warnings,
                a->failed ? ", failed" : "", (unsigned long long)c->steps,
                (unsigned long long)c->cmd_applied, (unsigned long long)c->rx_range_clamped);
    }
    if (a->log && owt_out_commit(&a->log_out, NULL))
        fprintf(stderr, "%s: writing %s failed\n", a->o.prog, a->o.log);
    owt_out_abort(&a->log_out);
    owt_discon_close(&a->host);
    owt_discon_link_free(&a->link);
    owt_emu_free(&a->emu);
    owt_bus_close(&a->emu_bus);
    owt_bus_close(&a->peer);
    owt_cfg_free(&a->map);
    owt_dbc_free(&a->dbc);
    free(a);
    *ap = NULL;
}
