/* owt_discon_main.c: owt-discon, a Bladed-interface controller library (DISCON: ROSCO, an
 * OEM DLL) as a virtual controller ECU on the bus (docs/controllers.md). It decodes the
 * emulator's frames through the DBC and the mapping at run time (owt/discon.h, the bus
 * side), fills avrSWAP, calls DISCON once per controller step (status 0, 1, ..., -1 at the
 * end) and sends the demands (pitch per blade or collective, generator torque, yaw rate)
 * E2E-protected, with a heartbeat.
 *
 * Lock-step (--lockstep): the master, as owt-ctl --lockstep: per plant step SYNC, wait for
 * the complete answer (re-sending the step's frames after --retry-ms, giving up after
 * --retries), and on controller steps (every --dt / --plant-dt plant steps) call DISCON and
 * send the demands before the next SYNC. The frame order is that of `owt-hil sim --discon`,
 * so both give the same plant outputs bit for bit. Without --lockstep it runs periodically
 * on CLOCK_MONOTONIC deadlines with the newest frames.
 *
 * aviFAIL > 0: avcMSG as a warning. aviFAIL < 0: avcMSG, no more demands, heartbeat
 * "fault"; in lock-step the SYNCs go on until the emulator reports its watchdog safe state
 * (EmuStatus_Faults bit 0) or --safe-timeout simulated seconds passed; exit 1.
 * Exit: 0 done, 1 controller failure, bus failure or no answer, 2 bad usage/configuration. */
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
#include "owt/discon.h"
#include "owt/emu.h"
#include "owt/frame.h"
#include "owt/out.h"
#include "owt/paths.h"
#include "owt/rt.h"
#include "owt/wire.h"

static volatile sig_atomic_t stop_sig;
static void on_signal(int sig)
{
    stop_sig = sig;
}

struct args {
    const char *bus, *backend, *lib, *infile, *outname, *dbc, *map, *log;
    int lockstep, quiet, force, individual;
    unsigned long long steps, retries;
    double timeout_s, dt_s, plant_dt_s, retry_ms, safe_timeout_s;
    char dbc_buf[4096], map_buf[4096];
};

static void usage(FILE *f)
{
    fprintf(
        f,
        "usage: owt-discon --bus IFACE --lib PATH --infile FILE [--lockstep] [--dt S]\n"
        "                  [--plant-dt S] [--dbc FILE] [--map FILE] [--steps N] [--collective]\n"
        "                  [--outname NAME] [--log FILE [--force]] [--timeout S] [--retry-ms MS]\n"
        "                  [--retries N] [--safe-timeout S] [--backend socketcan|loop] [-q]\n"
        "  A Bladed-interface controller library (DISCON) as a controller ECU on CAN.\n"
        "  --lib      the shared library exporting DISCON (a bare name is in the working\n"
        "             directory); --infile its parameter file (accINFILE, e.g. ROSCO's\n"
        "             DISCON.IN); --outname the root name passed in avcOUTNAME (default owt)\n"
        "  --dt       controller period (default the plant step); --plant-dt the emulator's\n"
        "             step (default --dt); --dt must be a whole multiple of it\n"
        "  --dbc      CAN matrix (default can/owt.dbc); --map the emulator's mapping\n"
        "             (default config/busmap_discon.yaml)\n"
        "  --lockstep be the lock-step master (SYNC, answer, DISCON, demands, next SYNC)\n"
        "  --steps N  stop after N plant steps (0: until SIGINT/SIGTERM)\n"
        "  --collective  record 28 = 0: the collective demand (record 45) for all blades\n"
        "  --log FILE every frame received (R) and sent (T, re-sends and duplicates left\n"
        "             out), candump frame text (compare with `owt-hil sim --discon-log`)\n"
        "  --safe-timeout S  after a controller failure: SYNCs until the emulator reports\n"
        "             its safe state, at most S simulated seconds (default 5)\n");
}

#define A_(field) offsetof(struct args, field)
static const struct ecu_opt discon_opts[] = {
    {"--lockstep", A_(lockstep), 0, 0, NULL, ECU_FLAG, 1, 0, 0},
    {"--force", A_(force), 0, 0, NULL, ECU_FLAG, 1, 0, 0},
    {"--collective", A_(individual), 0, 0, NULL, ECU_FLAG, 0, 0, 0},
    {"-q", A_(quiet), 0, 0, NULL, ECU_FLAG, 1, 0, 0},
    {"--bus", A_(bus), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--backend", A_(backend), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--lib", A_(lib), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--infile", A_(infile), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--outname", A_(outname), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--dbc", A_(dbc), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--map", A_(map), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--log", A_(log), 0, 0, NULL, ECU_STR, 0, 0, 0},
    {"--dt", A_(dt_s), 1e-5, 10, NULL, ECU_NUM, 0, 0, 0},
    {"--plant-dt", A_(plant_dt_s), 1e-5, 10, NULL, ECU_NUM, 0, 0, 0},
    {"--timeout", A_(timeout_s), 1e-3, 1e6, NULL, ECU_NUM, 0, 0, 0},
    {"--retry-ms", A_(retry_ms), 1, 1e6, NULL, ECU_NUM, 0, 0, 0},
    {"--safe-timeout", A_(safe_timeout_s), 0, 1e6, NULL, ECU_NUM, 0, 0, 0},
    {"--steps", A_(steps), 0, 0, NULL, ECU_COUNT, 0, 0, 0},
    {"--retries", A_(retries), 0, 0, NULL, ECU_COUNT, 0, 0, 0},
};
#undef A_

static int parse(int argc, char **argv, struct args *a)
{
    memset(a, 0, sizeof *a);
    a->backend = "socketcan";
    owt_data_find("can/owt.dbc", a->dbc_buf, sizeof a->dbc_buf);
    owt_data_find("config/busmap_discon.yaml", a->map_buf, sizeof a->map_buf);
    a->dbc = a->dbc_buf;
    a->map = a->map_buf;
    a->individual = 1;
    a->timeout_s = 30;
    a->retry_ms = 100;
    a->retries = 20;
    a->safe_timeout_s = 5;
    const struct ecu_parser p = {"owt-discon", discon_opts,
                                 sizeof discon_opts / sizeof discon_opts[0], NULL};
    int st = ecu_args_parse(&p, argc, argv, a);
    if (st)
        return st;
    if (!a->bus || !a->lib || !a->infile) {
        fprintf(stderr, "owt-discon: --bus IFACE, --lib PATH and --infile FILE are required\n");
        return 2;
    }
    return 0;
}

struct run {
    struct args a;
    struct owt_cfg *map;
    struct owt_dbc *dbc;
    struct owt_bus *bus;
    struct owt_discon_link *link;
    struct owt_discon *host;
    struct owt_discon_params hp;
    struct owt_out log_out;
    FILE *log;
    unsigned long long every, calls, warnings, step; /* step: the plant step being answered */
    int failed;
    size_t n_step;
    struct frame step_fr[20];
    unsigned long long tx_frames;
    struct ecu_answer ans; /* lock-step: the wait for an answer, its re-send counts */
};

static void log_frame(struct run *r, char dir, const struct frame *f)
{
    if (!r->log)
        return;
    char t[FRAME_TEXT_MAX];
    frame_format(t, sizeof t, f);
    fprintf(r->log, "%c %s\n", dir, t);
}

static int report_diag(const char *what, int rc, const struct owt_diag *d)
{
    char buf[1200];
    fprintf(stderr, "owt-discon: %s: %s\n", what,
            d->msg[0] ? owt_diag_format(d, buf, sizeof buf) : owt_strerror(rc));
    return rc;
}

static int setup(struct run *r)
{
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    const double cdt = r->a.dt_s > 0 ? r->a.dt_s : (r->a.plant_dt_s > 0 ? r->a.plant_dt_s : 0.01);
    const double pdt = r->a.plant_dt_s > 0 ? r->a.plant_dt_s : cdt;
    const double ratio = cdt / pdt;
    r->every = (unsigned long long)llround(ratio);
    if (r->every < 1 || fabs(ratio - (double)r->every) > 1e-9 * ratio) {
        fprintf(stderr,
                "owt-discon: --dt %.9g s is not a whole multiple of the plant step %.9g s\n", cdt,
                pdt);
        return 2;
    }
    int rc = owt_dbc_load(r->a.dbc, &r->dbc, &d);
    if (rc)
        return report_diag("DBC", rc, &d), 2;
    if ((rc = owt_cfg_load(r->a.map, &r->map, &d)))
        return report_diag("mapping", rc, &d), 2;
    if ((rc = owt_discon_link_create(r->dbc, owt_cfg_root(r->map), pdt, &r->link, &d)))
        return report_diag("mapping", rc, &d), 2;
    if (r->a.lockstep && owt_discon_link_n_required(r->link) == 0) {
        fprintf(stderr,
                "owt-discon: the mapping sends none of the controller's inputs every step "
                "(%.6g s): lock-step would never see a complete answer\n",
                pdt);
        return 2;
    }
    owt_discon_params_default(&r->hp);
    r->hp.dt_s = cdt;
    r->hp.individual_pitch = r->a.individual;
    if ((rc = owt_discon_open(r->a.lib, r->a.infile, r->a.outname, &r->hp, &r->host, &d)))
        return report_diag("--lib", rc, &d), 2;
    if (r->a.log) {
        struct owt_diag od;
        memset(&od, 0, sizeof od);
        if (owt_out_open(&r->log_out, r->a.log, OWT_OUT_DIRECT | (r->a.force ? OWT_OUT_FORCE : 0),
                         &od)) {
            char ob[1200];
            fprintf(stderr, "owt-discon: --log: %s\n", owt_diag_format(&od, ob, sizeof ob));
            return 2;
        }
        r->log = r->log_out.f;
    }
    struct owt_bus_opts bo = {0};
    for (size_t i = 0; i < owt_dbc_n_messages(r->dbc); i++)
        bo.fd |= owt_dbc_message_at(r->dbc, i)->is_fd;
    if ((rc = owt_bus_open(r->a.backend, r->a.bus, &bo, &r->bus, &d)))
        return report_diag("bus", rc, &d), rc == OWT_E_NOTFOUND ? 2 : 1;
    return 0;
}

/* The step's frames in one system call (logged the first time). */
static int send_step(struct run *r, int first)
{
    size_t k = 0;
    int rc = ecu_send(r->bus, r->step_fr, r->n_step, &stop_sig, &k);
    r->tx_frames += k;
    for (size_t i = 0; first && i < k; i++)
        log_frame(r, 'T', &r->step_fr[i]);
    return rc;
}

/* The emulator's boot-up/heartbeat (docs/bus.md 4.5, as owt-ctl): 2 when it announced a
 * CAN matrix of another version (said once, the run stops), 1 when it said Stopped (no more
 * steps: lock-step only), else 0. */
static int emu_handshake(struct run *r, unsigned long long step)
{
    int st, got, want;
    if (!owt_discon_link_emu(r->link, &st, &got, &want))
        return 0;
    if (got != want) {
        fprintf(stderr,
                "owt-discon: the emulator's CAN matrix is version %d (EmuHeartbeat_Version), "
                "this host's DBC is version %d: stopping\n",
                got, want);
        return 2;
    }
    if (r->a.lockstep && st == OWT_WIRE_EMU_STOPPED) {
        fprintf(stderr,
                "owt-discon: the emulator stopped (EmuHeartbeat_State Stopped) before "
                "answering step %llu\n",
                step);
        return 1;
    }
    return 0;
}

/* ecu_wait_answer's hooks: the step's frames again (not logged); a frame into the link,
 * logged unless it is a re-sent copy of one already received, then the emulator's handshake */
static int resend_step(void *ctx)
{
    return send_step(ctx, 0);
}

static int answer_frame(void *ctx, const struct frame *f, unsigned long long step, int *complete)
{
    struct run *r = ctx;
    if (!f)
        return 0;
    unsigned long long dup = owt_discon_link_stats(r->link)->rx_duplicates;
    int done = owt_discon_link_rx(r->link, f);
    if (owt_discon_link_stats(r->link)->rx_duplicates == dup)
        log_frame(r, 'R', f); /* a re-sent answer frame is not logged */
    if (done) {
        *complete = 1;
        return 0;
    }
    return emu_handshake(r, step);
}

/* A controller step when due: DISCON, the demands and the heartbeat into step_fr (sent by
 * the caller with the next SYNC). 0, or 1 when the controller failed now. */
static int control_step(struct run *r, unsigned long long k)
{
    r->n_step = 0;
    if (r->failed || k % r->every)
        return 0;
    struct owt_discon_in in;
    struct owt_discon_out o;
    owt_discon_link_input(r->link, (double)r->calls * r->hp.dt_s, &in);
    int rc = owt_discon_step(r->host, &in, &o);
    r->calls++;
    if (rc == OWT_E_CONTROLLER) {
        fprintf(stderr, "owt-discon: controller failed at t = %.6g s: %s\n", in.t_s,
                o.msg[0] ? o.msg : "(no message)");
        r->failed = 1;
        if (owt_discon_link_heartbeat_frame(r->link, OWT_WIRE_HB_FAULT, &r->step_fr[0]) == 0)
            r->n_step = 1;
        return 1;
    }
    if (rc) {
        /* a non-finite demand: treated as a failure (nothing sent) */
        fprintf(stderr, "owt-discon: controller at t = %.6g s: %s\n", in.t_s, owt_strerror(rc));
        r->failed = 1;
        return 1;
    }
    if (o.fail > 0) {
        r->warnings++;
        fprintf(stderr, "owt-discon: controller warning at t = %.6g s: %s\n", in.t_s,
                o.msg[0] ? o.msg : "(no message)");
    }
    size_t n = owt_discon_link_command_frames(r->link, &o, r->hp.individual_pitch, r->step_fr, 16);
    if (owt_discon_link_heartbeat_frame(r->link, OWT_WIRE_HB_RUNNING, &r->step_fr[n]) == 0)
        n++;
    r->n_step = n;
    return 0;
}

static int run_lockstep(struct run *r, unsigned long long *done)
{
    r->ans = (struct ecu_answer){.prog = "owt-discon",
                                 .bus = r->bus,
                                 .stop = &stop_sig,
                                 .retry_ms = r->a.retry_ms,
                                 .timeout_s = r->a.timeout_s,
                                 .max_retries = r->a.retries,
                                 .ctx = r,
                                 .resend = resend_step,
                                 .on_frame = answer_frame};
    r->n_step = 0;
    unsigned long long safe_steps = 0, safe_max = 0;
    for (unsigned long long k = 0; !stop_sig && (r->a.steps == 0 || k < r->a.steps); k++) {
        r->step = k;
        owt_discon_link_begin_step(r->link);
        /* the demands of the last controller step, then the SYNC of this one */
        struct frame *s = &r->step_fr[r->n_step];
        owt_discon_link_sync_frame(r->link, k, 0, s);
        r->n_step++;
        int rc = send_step(r, 1);
        if (!rc)
            rc = ecu_wait_answer(&r->ans, k);
        if (rc == 2) {
            fprintf(stderr, "owt-discon: lock-step stopped at step %llu\n", k);
            return 1;
        }
        if (rc)
            return rc;
        *done = k + 1;
        if (r->failed) {
            unsigned flags = 0;
            if (owt_discon_link_emu_flags(r->link, &flags) == 0 && (flags & OWT_EMU_F_WATCHDOG)) {
                fprintf(stderr,
                        "owt-discon: the emulator reports its safe state (watchdog) at "
                        "step %llu\n",
                        k);
                return 3;
            }
            if (++safe_steps > safe_max) {
                fprintf(stderr,
                        "owt-discon: no safe state reported within %.6g s after the failure\n",
                        r->a.safe_timeout_s);
                return 3;
            }
            r->n_step = 0;
            continue;
        }
        if (control_step(r, k) == 1)
            safe_max =
                (unsigned long long)ceil(r->a.safe_timeout_s / (r->hp.dt_s / (double)r->every));
    }
    /* the demands of the last controller step go out too (as in process): taken by nobody
     * when the emulator stopped, but the frame streams of both paths stay alike */
    if (!stop_sig && r->n_step)
        (void)send_step(r, 1);
    return 0;
}

static int run_periodic(struct run *r, unsigned long long *done)
{
    struct owt_rt_clock clk;
    const double pdt = r->hp.dt_s / (double)r->every;
    int rc = owt_rt_clock_start(&clk, (int64_t)llround(pdt * 1e9));
    for (unsigned long long k = 0; !rc && !stop_sig && (r->a.steps == 0 || k < r->a.steps); k++) {
        r->step = k;
        rc = owt_rt_wait(&clk, NULL, NULL, NULL);
        struct frame f;
        while (!rc && owt_bus_recv(r->bus, &f) == 0) {
            owt_discon_link_rx(r->link, &f);
            log_frame(r, 'R', &f);
        }
        if (!rc && emu_handshake(r, k) == 2)
            rc = OWT_E_CONFIG;
        if (rc)
            break;
        if (control_step(r, k) == 1) {
            send_step(r, 1);
            return 3;
        }
        if ((rc = send_step(r, 1)))
            break;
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
            fprintf(stderr, "owt-discon: bus: %s\n", owt_strerror(rc));
            st = 1;
        } else if (rc == 3) {
            st = 1; /* the controller failed */
        } else if (rc > 0) {
            st = stop_sig ? 128 + (int)stop_sig : 1;
        }
        if (!r.failed) {
            struct owt_discon_in in;
            struct owt_discon_out o;
            owt_discon_link_input(r.link, (double)r.calls * r.hp.dt_s, &in);
            if (owt_discon_finish(r.host, &in, &o) == OWT_E_CONTROLLER) {
                fprintf(stderr, "owt-discon: controller, last call: %s\n", o.msg);
                st = st ? st : 1;
            }
        }
        const struct owt_ctl_link_stats *ls = owt_discon_link_stats(r.link);
        if (!r.a.quiet)
            fprintf(stderr,
                    "owt-discon: %llu plant steps (%s), %llu controller calls every %llu "
                    "steps, %llu warnings%s; rx %llu frames (%llu used, %llu bad CRC, %llu "
                    "bad length, %llu counter errors, %llu duplicates ignored), tx %llu "
                    "frames, %llu retries, %llu start-up re-sends\n",
                    done, r.a.lockstep ? "lock-step" : "periodic",
                    (unsigned long long)owt_discon_calls(r.host), r.every, r.warnings,
                    r.failed ? ", failed" : "", ls->rx_frames, ls->rx_used, ls->rx_bad_crc,
                    ls->rx_bad_len, ls->rx_counter_errors, ls->rx_duplicates, r.tx_frames,
                    r.ans.n_retries, r.ans.n_startup_resends);
    }
    if (r.log && owt_out_commit(&r.log_out, NULL) && !st) {
        fprintf(stderr, "owt-discon: writing %s failed\n", r.a.log);
        st = 1;
    }
    owt_bus_close(&r.bus);
    owt_discon_close(&r.host);
    owt_discon_link_free(&r.link);
    owt_dbc_free(&r.dbc);
    owt_cfg_free(&r.map);
    return st;
}
