/* owt_ctl_main.c: owt-ctl, the reference controller as a separate program (docs/design.md 2.5).
 * It stands in for controller firmware: decodes the emulator's frames through the DBC and
 * the mapping file at run time, runs the active tower damper and the pitch law
 * (owt/ctl.h) and writes E2E-protected command frames and a heartbeat.
 *
 * Lock-step (--lockstep) makes it the master: per step it sends SYNC, waits until the
 * emulator's answer for that step is complete, computes, sends the commands (taken by the
 * emulator at the next step boundary) and only then the next SYNC, so the closed loop is
 * the same whatever the timing. Loss (docs/bus.md 4.5): when a step's answer is not complete
 * within --retry-ms, the step's frames (commands, heartbeat, SYNC) are sent again byte for
 * byte; the emulator recognises the copies, re-sends its answer without stepping, and never
 * applies a command twice. After --retries re-sends of one step it gives up: the safe state
 * (damper off, pitch held, heartbeat "fault") is sent and it exits 1. Step 0 is re-sent for
 * --timeout seconds instead (the emulator may still be starting). Without --lockstep it runs
 * periodically on absolute CLOCK_MONOTONIC deadlines, using the newest frames.
 * Exit: 0 done, 1 bus failure or no answer, 2 bad usage or configuration. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <stddef.h>

#include "ecu_args.h"
#include "ecu_bus.h"
#include "owt/bus.h"
#include "owt/cfg.h"
#include "owt/ctl.h"
#include "owt/dbc.h"
#include "owt/out.h"
#include "owt/paths.h"
#include "owt/wire.h"
#include "owt/frame.h"
#include "owt/rt.h"

static volatile sig_atomic_t stop_sig;
static void on_signal(int sig)
{
    stop_sig = sig;
}

struct args {
    const char *bus, *backend, *config, *dbc, *map, *csv;
    int lockstep, mode, quiet, force;
    unsigned long long steps;
    double timeout_s, dt_s, retry_ms;
    unsigned long long retries;
    const char *sets[32];
    int n_sets;
    char config_buf[4096], dbc_buf[4096], map_buf[4096]; /* defaults, see owt/paths.h */
};

static void usage(FILE *f)
{
    fprintf(
        f,
        "usage: owt-ctl --bus IFACE [--config FILE] [--dbc FILE] [--map FILE] [--lockstep]\n"
        "               [--steps N] [--mode off|passive|active] [--dt S] [--timeout S]\n"
        "               [--csv FILE [--force]] [--set ctl.key=value]... [--retry-ms MS] [--retries "
        "N]\n"
        "               [--backend socketcan] [-q]\n"
        "  The reference controller: active tower damper + pitch law over CAN.\n"
        "  --config  controller settings (default config/ctl.yaml)\n"
        "  --dbc     CAN matrix (default can/owt.dbc; can/owt_fd.dbc with busmap_fd.yaml is the\n"
        "            CAN FD one, opened FD); --map the emulator's mapping file\n"
        "            (default config/busmap.yaml): signals are decoded through both at run time\n"
        "  --lockstep be the lock-step master (SYNC, wait for the answer, command, next SYNC)\n"
        "  --steps N stop after N steps (0: until SIGINT/SIGTERM)\n"
        "  --mode    damper mode, overrides the config; --dt S the step, overrides the config\n"
        "  --timeout seconds to wait for the first answer (the emulator starting; default 30)\n"
        "  --retry-ms lock-step: re-send a step's frames after MS ms without a complete answer\n"
        "            (default 100); --retries N: give up after N re-sends of one step (default "
        "20)\n"
        "  --csv     write the controller's inputs and outputs per step (never through a\n"
        "            symbolic link; an existing FILE is replaced only with --force)\n"
        "  --set     override a key of the config (e.g. ctl.damper.band_Hz=0.164)\n");
}

/* --set and --mode, beside the table */
static int parse_hook(void *args, const char *o, const char *v)
{
    struct args *a = args;
    if (!strcmp(o, "--set")) {
        if (a->n_sets >= (int)(sizeof a->sets / sizeof a->sets[0])) {
            fprintf(stderr, "owt-ctl: too many --set\n");
            return 2;
        }
        a->sets[a->n_sets++] = v;
        return 0;
    }
    if (!strcmp(o, "--mode")) {
        a->mode = owt_ctl_damper_mode_parse(v);
        if (a->mode < 0) {
            fprintf(stderr, "owt-ctl: --mode wants off, passive or active, not '%s'\n", v);
            return 2;
        }
        return 0;
    }
    return -1;
}

#define A_(field) offsetof(struct args, field)
static const struct ecu_opt ctl_opts[] = {
    {"--lockstep", A_(lockstep), 0, 0, NULL, ECU_FLAG, 1, 0, 0},
    {"--force", A_(force), 0, 0, NULL, ECU_FLAG, 1, 0, 0},
    {"-q", A_(quiet), 0, 0, NULL, ECU_FLAG, 1, 0, 0},
    {"--bus", A_(bus), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--backend", A_(backend), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--config", A_(config), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--dbc", A_(dbc), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--map", A_(map), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--csv", A_(csv), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--steps", A_(steps), 0, 0, NULL, ECU_COUNT, 0, 0, 0},
    {"--dt", A_(dt_s), 0, INFINITY, "seconds > 0", ECU_NUM, 0, 1, 1},
    {"--retry-ms", A_(retry_ms), 1, 1e6, "milliseconds in [1, 1e6]", ECU_NUM, 0, 0, 0},
    {"--retries", A_(retries), 0, 0, NULL, ECU_COUNT, 0, 0, 0},
    {"--timeout", A_(timeout_s), 0, INFINITY, "seconds > 0", ECU_NUM, 0, 1, 1},
};
#undef A_

static int parse(int argc, char **argv, struct args *a)
{
    memset(a, 0, sizeof *a);
    a->backend = "socketcan";
    owt_data_find("config/ctl.yaml", a->config_buf, sizeof a->config_buf);
    owt_data_find("can/owt.dbc", a->dbc_buf, sizeof a->dbc_buf);
    owt_data_find("config/busmap.yaml", a->map_buf, sizeof a->map_buf);
    a->config = a->config_buf;
    a->dbc = a->dbc_buf;
    a->map = a->map_buf;
    a->mode = -1;
    a->timeout_s = 30;
    a->retry_ms = 100;
    a->retries = 20;
    const struct ecu_parser p = {"owt-ctl", ctl_opts, sizeof ctl_opts / sizeof ctl_opts[0],
                                 parse_hook};
    int st = ecu_args_parse(&p, argc, argv, a);
    if (st)
        return st;
    if (!a->bus) {
        fprintf(stderr, "owt-ctl: --bus IFACE is required\n");
        return 2;
    }
    return 0;
}

struct run {
    struct args a;
    struct owt_cfg *cfg, *map;
    struct owt_dbc *dbc;
    struct owt_bus *bus;
    struct owt_ctl_link *link;
    struct owt_ctl ctl;
    FILE *csv;
    struct owt_out csv_out;
    unsigned hb_every;
    unsigned long long tx_retry_fail;
    /* lock-step: this step's frames in sending order (commands, heartbeat, SYNC), re-sent
     * as they are when the answer does not complete */
    size_t n_step;
    struct frame step_fr[16];
    unsigned long long tx_frames;
    struct ecu_answer ans; /* lock-step: the wait for an answer, its re-send counts */
};

static int report_diag(const char *what, int rc, const struct owt_diag *d)
{
    char buf[1200];
    fprintf(stderr, "owt-ctl: %s: %s\n", what,
            d->msg[0] ? owt_diag_format(d, buf, sizeof buf) : owt_strerror(rc));
    return rc;
}

static int setup(struct run *r)
{
    struct owt_diag d = {0};
    struct owt_ctl_params p;
    int rc = owt_cfg_load(r->a.config, &r->cfg, &d);
    if (rc)
        return report_diag("config", rc, &d), 2;
    for (int k = 0; k < r->a.n_sets; k++)
        if ((rc = owt_cfg_set(r->cfg, r->a.sets[k], &d)))
            return report_diag("--set", rc, &d), 2;
    const struct owt_cfg_node *c = owt_cfg_child(owt_cfg_root(r->cfg), "ctl");
    rc = owt_ctl_params_from_cfg(c, &p, &d);
    if (rc)
        return report_diag("config", rc, &d), 2;
    if (r->a.mode >= 0)
        p.damper.mode = r->a.mode;
    if (r->a.dt_s > 0)
        p.dt_s = r->a.dt_s;
    rc = owt_ctl_init(&r->ctl, &p, NAN);
    if (rc)
        return report_diag("config", rc, &d), 2;
    rc = owt_dbc_load(r->a.dbc, &r->dbc, &d);
    if (rc)
        return report_diag("DBC", rc, &d), 2;
    rc = owt_cfg_load(r->a.map, &r->map, &d);
    if (rc)
        return report_diag("mapping", rc, &d), 2;
    rc = owt_ctl_link_create(r->dbc, owt_cfg_root(r->map), c ? owt_cfg_child(c, "constants") : NULL,
                             p.dt_s, &r->link, &d);
    if (rc)
        return report_diag("mapping", rc, &d), 2;
    rc = owt_cfg_check_unused(r->cfg, &d);
    if (rc)
        return report_diag("config", rc, &d), 2;
    if (r->a.lockstep && owt_ctl_link_n_required(r->link) == 0) {
        fprintf(stderr,
                "owt-ctl: the mapping sends none of the controller's inputs every step "
                "(%.6g s): lock-step would never see a complete answer\n",
                p.dt_s);
        return 2;
    }
    r->hb_every = 1;
    const struct owt_dbc_message *hb = owt_dbc_find_message(r->dbc, "CtlHeartbeat");
    if (hb && hb->cycle_time_ms > 0)
        r->hb_every = (unsigned)fmax(1.0, floor(hb->cycle_time_ms * 1e-3 / p.dt_s + 1e-9));
    if (r->a.csv) {
        struct owt_diag od;
        memset(&od, 0, sizeof od);
        /* written as the run goes (survives a crash): the file itself, created O_EXCL|O_NOFOLLOW */
        r->csv = owt_out_open(&r->csv_out, r->a.csv,
                              OWT_OUT_DIRECT | (r->a.force ? OWT_OUT_FORCE : 0), &od)
                     ? NULL
                     : r->csv_out.f;
        if (!r->csv) {
            char ob[1200];
            fprintf(stderr, "owt-ctl: --csv: %s\n", owt_diag_format(&od, ob, sizeof ob));
            return 2;
        }
        fprintf(r->csv, "t_s,step,nacelle_accel_fa_mps2,nacelle_accel_ss_mps2,vel_est_fa_mps,"
                        "vel_est_ss_mps,damper_stroke_fa_m,damper_stroke_ss_m,damper_cmd_fa_N,"
                        "damper_cmd_ss_N,hub_wind_mps,rotor_speed_radps,pitch_rad,pitch_cmd_rad\n");
    }
    /* CAN FD when the matrix has FD messages (can/owt_fd.dbc): the interface must then be
     * FD-capable (MTU 72), which owt_bus_open checks and names */
    struct owt_bus_opts bo = {0};
    for (size_t i = 0; i < owt_dbc_n_messages(r->dbc); i++)
        bo.fd |= owt_dbc_message_at(r->dbc, i)->is_fd;
    rc = owt_bus_open(r->a.backend, r->a.bus, &bo, &r->bus, &d);
    if (rc)
        return report_diag("bus", rc, &d), rc == OWT_E_NOTFOUND ? 2 : 1;
    return 0;
}

static int send_frames(struct run *r, const struct frame *f, size_t n)
{
    size_t k = 0;
    int rc = ecu_send(r->bus, f, n, &stop_sig, &k);
    r->tx_frames += k;
    return rc;
}

/* The step's frames (commands, heartbeat, SYNC) in one system call. */
static int send_step(struct run *r)
{
    return send_frames(r, r->step_fr, r->n_step);
}

/* The emulator's boot-up/heartbeat (docs/bus.md 4.5): 2 when it announced a CAN matrix of
 * another version (said once, the run stops), 1 when it said Stopped (no more steps:
 * lock-step only), else 0. */
static int emu_handshake(struct run *r, unsigned long long step)
{
    int st, got, want;
    if (!owt_ctl_link_emu(r->link, &st, &got, &want))
        return 0;
    if (got != want) {
        fprintf(stderr,
                "owt-ctl: the emulator's CAN matrix is version %d (EmuHeartbeat_Version), "
                "this controller's DBC is version %d: stopping\n",
                got, want);
        return 2;
    }
    if (r->a.lockstep && st == OWT_WIRE_EMU_STOPPED) {
        fprintf(stderr,
                "owt-ctl: the emulator stopped (EmuHeartbeat_State Stopped) before answering "
                "step %llu\n",
                step);
        return 1;
    }
    return 0;
}

/* ecu_wait_answer's hooks: the step's frames again; a frame into the link, then the
 * emulator's handshake */
static int resend_step(void *ctx)
{
    return send_step(ctx);
}

static int answer_frame(void *ctx, const struct frame *f, unsigned long long step, int *complete)
{
    struct run *r = ctx;
    if (f && owt_ctl_link_rx(r->link, f)) {
        *complete = 1;
        return 0;
    }
    return emu_handshake(r, step);
}

/* The safe state, sent once when lock-step gives up: damper off (0 N), pitch held at the
 * last command, heartbeat state 3 (fault). */
static void send_safe_state(struct run *r)
{
    struct owt_ctl_out safe;
    memset(&safe, 0, sizeof safe);
    safe.damper_mode = OWT_CTL_DAMPER_OFF;
    safe.pitch_cmd_rad = r->ctl.pitch_cmd_rad;
    struct frame fr[8];
    size_t n = owt_ctl_link_command_frames(r->link, &safe, fr, 7);
    if (owt_ctl_link_heartbeat_frame(r->link, OWT_WIRE_HB_FAULT, &fr[n]) == 0)
        n++;
    (void)send_frames(r, fr, n);
}

/* Compute the commands (and the heartbeat when due) into step_fr and, periodic, send them.
 * Lock-step sends them with the next SYNC, in one system call (the first frames of the next
 * step, re-sent with its SYNC on a retry). */
static int control_step(struct run *r, unsigned long long step)
{
    struct owt_ctl_out out;
    const struct owt_ctl_in *in = owt_ctl_link_input(r->link);
    owt_ctl_step(&r->ctl, in, &out);
    struct frame *fr = r->step_fr;
    size_t n = owt_ctl_link_command_frames(r->link, &out, fr, 8);
    if (step % r->hb_every == 0 &&
        owt_ctl_link_heartbeat_frame(
            r->link, out.input_fault ? OWT_WIRE_HB_FAULT : OWT_WIRE_HB_RUNNING, &fr[n]) == 0)
        n++;
    r->n_step = n;
    int rc = r->a.lockstep ? 0 : send_step(r);
    if (rc)
        return rc;
    if (r->csv)
        fprintf(r->csv, "%.9g,%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n",
                (double)(step + 1) * r->ctl.p.dt_s, step, in->nacelle_accel_mps2[0],
                in->nacelle_accel_mps2[1], out.vel_est_mps[0], out.vel_est_mps[1],
                in->damper_stroke_m[0], in->damper_stroke_m[1], out.damper_force_N[0],
                out.damper_force_N[1], in->hub_wind_mps, in->rotor_speed_radps, in->pitch_rad,
                out.pitch_cmd_rad);
    return 0;
}

static int run_lockstep(struct run *r, unsigned long long *done)
{
    r->ans = (struct ecu_answer){.prog = "owt-ctl",
                                 .bus = r->bus,
                                 .stop = &stop_sig,
                                 .retry_ms = r->a.retry_ms,
                                 .timeout_s = r->a.timeout_s,
                                 .max_retries = r->a.retries,
                                 .ctx = r,
                                 .resend = resend_step,
                                 .on_frame = answer_frame};
    r->n_step = 0;
    for (unsigned long long k = 0; !stop_sig && (r->a.steps == 0 || k < r->a.steps); k++) {
        owt_ctl_link_begin_step(r->link);
        /* the commands of control_step(), then the SYNC: the step's frames in one go */
        owt_ctl_link_sync_frame(r->link, k, 0, &r->step_fr[r->n_step]);
        r->n_step++;
        int rc = send_step(r);
        if (!rc)
            rc = ecu_wait_answer(&r->ans, k);
        if (rc == 2) {
            send_safe_state(r);
            fprintf(stderr,
                    "owt-ctl: lock-step stopped at step %llu: safe state sent (damper off, "
                    "pitch held, heartbeat fault)\n",
                    k);
            return 1;
        }
        if (!rc)
            rc = control_step(r, k);
        if (rc)
            return rc;
        *done = k + 1;
    }
    /* the last step's commands go out too, as they did when each step sent its own */
    return r->n_step ? send_step(r) : 0;
}

static int run_periodic(struct run *r, unsigned long long *done)
{
    struct owt_rt_clock clk;
    int rc = owt_rt_clock_start(&clk, (int64_t)llround(r->ctl.p.dt_s * 1e9));
    for (unsigned long long k = 0; !rc && !stop_sig && (r->a.steps == 0 || k < r->a.steps); k++) {
        rc = owt_rt_wait(&clk, NULL, NULL, NULL);
        struct frame f;
        int rx;
        while (!rc && (rx = owt_bus_recv(r->bus, &f)) == 0)
            owt_ctl_link_rx(r->link, &f);
        if (!rc && emu_handshake(r, k) == 2)
            rc = OWT_E_CONFIG;
        if (!rc)
            rc = control_step(r, k);
        if (!rc)
            *done = k + 1;
    }
    return rc;
}

int main(int argc, char **argv)
{
    struct run r;
    memset(&r, 0, sizeof r);
    int st = parse(argc, argv, &r.a);
    if (st == 1) {
        usage(stdout);
        return 0;
    }
    if (st) {
        usage(stderr);
        return 2;
    }
    st = setup(&r);
    if (!st) {
        struct sigaction sa = {.sa_handler = on_signal};
        sigaction(SIGINT, &sa, NULL);
        sigaction(SIGTERM, &sa, NULL);
        unsigned long long done = 0;
        int rc = r.a.lockstep ? run_lockstep(&r, &done) : run_periodic(&r, &done);
        if (rc < 0) {
            fprintf(stderr, "owt-ctl: bus: %s\n", owt_strerror(rc));
            st = 1;
        } else if (rc > 0) {
            st = stop_sig ? 128 + (int)stop_sig : 1;
        }
        const struct owt_ctl_link_stats *ls = owt_ctl_link_stats(r.link);
        if (!r.a.quiet)
            fprintf(stderr,
                    "owt-ctl: %llu steps (%s, damper %s), rx %llu frames (%llu used, %llu bad "
                    "CRC, %llu bad length, %llu counter errors, %llu duplicates ignored), "
                    "tx %llu frames, %llu retries, %llu start-up re-sends\n",
                    done, r.a.lockstep ? "lock-step" : "periodic",
                    owt_ctl_damper_mode_name(r.ctl.p.damper.mode), ls->rx_frames, ls->rx_used,
                    ls->rx_bad_crc, ls->rx_bad_len, ls->rx_counter_errors, ls->rx_duplicates,
                    r.tx_frames, r.ans.n_retries, r.ans.n_startup_resends);
    }
    if (r.csv && owt_out_commit(&r.csv_out, NULL) && !st) {
        fprintf(stderr, "owt-ctl: writing %s failed\n", r.a.csv);
        st = 1;
    }
    owt_bus_close(&r.bus);
    owt_ctl_link_free(&r.link);
    owt_dbc_free(&r.dbc);
    owt_cfg_free(&r.map);
    owt_cfg_free(&r.cfg);
    return st;
}
