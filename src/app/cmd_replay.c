/* cmd_replay.c: `owt-hil replay LOG --bus IFACE`: plays a candump -l log (or a Vector ASC
 * log, by its .asc name) onto CAN interfaces with its original timing, as canplayer does.
 *
 * Timing: the whole log is read first (no file I/O while playing); frame i is due at the
 * absolute CLOCK_MONOTONIC time start + (t_i - t_0) / speed, waited for with
 * clock_nanosleep(TIMER_ABSTIME), so sleep errors never accumulate. With --loop N the log is
 * played N times back to back (the next pass starts where the previous one ended; 0 =
 * until interrupted). --speed 0 sends as fast as the bus takes the frames. A full TX queue
 * (ENOBUFS) is waited out briefly, as canplayer does, and a frame still refused after
 * 100 ms is counted as dropped. Error frames of the log are not sent (counted). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>

#include "owt/bus.h"
#include "owt/canlog.h"
#include "owt/err.h"
#include "owt/frame.h"
#include "owt/out.h"

const char cmd_replay_summary[] = "play a candump/ASC log onto CAN interfaces with its timing";

#define RP_MAX_MAP 8
#define RP_MAX_IDS 64

static volatile sig_atomic_t rp_stop;
static void rp_on_signal(int sig)
{
    rp_stop = sig;
}

struct rp_map {
    char from[OWT_CANLOG_IFNAMSIZ], to[OWT_CANLOG_IFNAMSIZ];
    struct owt_bus *bus;
};

struct rp_args {
    const char *log, *bus, *backend;
    double speed;
    long loops;
    size_t n_ids, n_map;
    uint32_t ids[RP_MAX_IDS];
    struct rp_map map[RP_MAX_MAP];
    int verbose;
    const char *out; /* --out FILE: convert (candump <-> ASC by FILE's name), send nothing */
    int force;
};

struct rp_frame {
    struct frame f;
    int target;                      /* index in the map, RP_MAX_MAP = the default bus */
    char iface[OWT_CANLOG_IFNAMSIZ]; /* as logged (for --out) */
    char dir;
};

static void rp_usage(FILE *f)
{
    fprintf(
        f, "usage: owt-hil replay LOG [--bus IFACE] [--speed X] [--loop N] [--ids ID,ID...]\n"
           "                      [--map LOGIFACE=IFACE]... [--backend socketcan|loop] [-v]\n"
           "       owt-hil replay LOG --out FILE [--ids ID,ID...] [--force]\n"
           "  Plays LOG (candump -l; Vector ASC when the name ends in .asc) with its original\n"
           "  timing on absolute CLOCK_MONOTONIC deadlines. --bus is the interface for every\n"
           "  logged interface not named by a --map; --speed 2 plays twice as fast, 0 as fast as\n"
           "  possible; --loop N plays N times (0: until interrupted); --ids keeps only these hex\n"
           "  ids (e.g. 123,18FEF100). Every frame already due goes out at once (no sleep per\n"
           "  frame when late); the lateness (max, mean, frames > 1 ms late) is reported at the\n"
           "  end; -v adds one line per pass. --out FILE converts instead of sending: Vector ASC\n"
           "  when FILE ends in .asc, else candump -l (an existing FILE only with --force).\n"
           "  Exit 0 ok, 1 bus failure, 2 bad usage or bad log.\n");
}

static int rp_parse_ids(const char *s, struct rp_args *a)
{
    while (*s) {
        char *end;
        errno = 0;
        unsigned long v = strtoul(s, &end, 16);
        if (errno || end == s || v > FRAME_EFF_MASK || a->n_ids >= RP_MAX_IDS)
            return -1;
        /* 8 hex digits or a value above 0x7FF is an extended id, as in candump text */
        a->ids[a->n_ids++] = (uint32_t)v | ((end - s) == 8 || v > FRAME_SFF_MASK ? FRAME_EFF : 0);
        if (*end == ',')
            end++;
        else if (*end)
            return -1;
        s = end;
    }
    return a->n_ids ? 0 : -1;
}

static int rp_parse(int argc, char **argv, struct rp_args *a)
{
    memset(a, 0, sizeof *a);
    a->speed = 1.0;
    a->loops = 1;
    a->backend = "socketcan";
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(o, "-h") || !strcmp(o, "--help"))
            return 1;
        if (!strcmp(o, "-v")) {
            a->verbose = 1;
            continue;
        }
        if (!strcmp(o, "--force")) {
            a->force = 1;
            continue;
        }
        if (o[0] != '-') {
            if (a->log)
                return 2;
            a->log = o;
            continue;
        }
        if (!v) {
            fprintf(stderr, "replay: %s needs a value\n", o);
            return 2;
        }
        i++;
        char *end;
        if (!strcmp(o, "--out")) {
            a->out = v;
        } else if (!strcmp(o, "--bus")) {
            a->bus = v;
        } else if (!strcmp(o, "--backend")) {
            a->backend = v;
        } else if (!strcmp(o, "--speed")) {
            errno = 0;
            a->speed = strtod(v, &end);
            if (errno || *end || end == v || !isfinite(a->speed) || a->speed < 0) {
                fprintf(stderr, "replay: --speed wants a number >= 0, not '%s'\n", v);
                return 2;
            }
        } else if (!strcmp(o, "--loop")) {
            errno = 0;
            a->loops = strtol(v, &end, 10);
            if (errno || *end || end == v || a->loops < 0) {
                fprintf(stderr, "replay: --loop wants a count >= 0, not '%s'\n", v);
                return 2;
            }
        } else if (!strcmp(o, "--ids")) {
            if (rp_parse_ids(v, a)) {
                fprintf(stderr,
                        "replay: --ids wants hex ids separated by ',' (at most %d), not '%s'\n",
                        RP_MAX_IDS, v);
                return 2;
            }
        } else if (!strcmp(o, "--map")) {
            const char *eq = strchr(v, '=');
            struct rp_map *m = &a->map[a->n_map];
            if (!eq || eq == v || !eq[1] || a->n_map >= RP_MAX_MAP ||
                (size_t)(eq - v) >= sizeof m->from || strlen(eq + 1) >= sizeof m->to) {
                fprintf(stderr,
                        "replay: --map wants LOGIFACE=IFACE (names < 16 chars, at most %d), "
                        "not '%s'\n",
                        RP_MAX_MAP, v);
                return 2;
            }
            memcpy(m->from, v, (size_t)(eq - v));
            m->from[eq - v] = 0;
            snprintf(m->to, sizeof m->to, "%s", eq + 1);
            a->n_map++;
        } else {
            fprintf(stderr, "replay: unknown option '%s'\n", o);
            return 2;
        }
    }
    if (!a->log || (!a->bus && !a->n_map && !a->out)) {
        fprintf(stderr, "replay: need LOG and --bus (or --map)\n");
        return 2;
    }
    return 0;
}

static int rp_wanted(const struct rp_args *a, uint32_t id)
{
    if (!a->n_ids)
        return 1;
    for (size_t i = 0; i < a->n_ids; i++)
        if ((a->ids[i] & (FRAME_EFF | FRAME_EFF_MASK)) == (id & (FRAME_EFF | FRAME_EFF_MASK)))
            return 1;
    return 0;
}

/* Read the log into *out (allocated). Returns 0 or an exit status (2 bad input). */
static int rp_load(const struct rp_args *a, struct rp_frame **out, size_t *n, size_t *n_err,
                   int *need_fd)
{
    struct owt_canlog_reader *r = NULL;
    struct owt_diag d = {0};
    char msg[1200];
    int rc = owt_canlog_open(a->log, OWT_CANLOG_AUTO, 0, &r, &d);
    size_t cap = 0;
    *out = NULL;
    *n = *n_err = 0;
    *need_fd = 0;
    if (rc) {
        fprintf(stderr, "replay: %s\n",
                d.msg[0] ? owt_diag_format(&d, msg, sizeof msg) : owt_strerror(rc));
        return 2;
    }
    struct owt_canlog_rec rec;
    while ((rc = owt_canlog_next(r, &rec, &d)) == 1) {
        if (!rp_wanted(a, rec.f.id))
            continue;
        if (rec.f.id & FRAME_ERR) {
            (*n_err)++;
            continue;
        }
        int target = RP_MAX_MAP;
        for (size_t i = 0; i < a->n_map; i++)
            if (!strcmp(rec.iface, a->map[i].from))
                target = (int)i;
        if (target == RP_MAX_MAP && !a->bus && !a->out)
            continue; /* an interface nobody asked for */
        if (*n == cap) {
            cap = cap ? 2 * cap : 4096;
            struct rp_frame *p = realloc(*out, cap * sizeof *p);
            if (!p) {
                owt_canlog_close(&r);
                fprintf(stderr, "replay: out of memory\n");
                return 1;
            }
            *out = p;
        }
        (*out)[*n].f = rec.f;
        (*out)[*n].target = target;
        memcpy((*out)[*n].iface, rec.iface, sizeof rec.iface);
        (*out)[*n].dir = rec.dir;
        if (rec.f.flags & FRAME_FD)
            *need_fd = 1;
        (*n)++;
    }
    owt_canlog_close(&r);
    if (rc < 0) {
        fprintf(stderr, "replay: %s\n",
                d.msg[0] ? owt_diag_format(&d, msg, sizeof msg) : owt_strerror(rc));
        return 2;
    }
    return 0;
}

static void rp_sleep_until(int64_t t_ns)
{
    struct timespec ts = {.tv_sec = (time_t)(t_ns / 1000000000),
                          .tv_nsec = (long)(t_ns % 1000000000)};
    while (!rp_stop && clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR)
        ;
}

static int64_t rp_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

/* Send with a bounded wait for a full queue (replay must not lose frames to a short burst). */
static int rp_send(struct owt_bus *b, const struct frame *f)
{
    int rc = owt_bus_send(b, f);
    for (int tries = 0; (rc == -ENOBUFS || rc == -EAGAIN) && tries < 100 && !rp_stop; tries++) {
        struct timespec ts = {0, 1000000};
        nanosleep(&ts, NULL);
        rc = owt_bus_send(b, f);
    }
    return rc;
}

/* --out: the frames read (error frames counted, not written) in the format FILE's name
 * says: ASC for *.asc (interfaces numbered 1, 2, ... in order of appearance), else candump
 * -l (interface names as logged; an ASC channel N reads as canN-1... as our reader names it). */
static int rp_convert(const struct rp_args *a, const struct rp_frame *fr, size_t n, size_t n_err)
{
    struct owt_out o = {0};
    struct owt_diag d = {0};
    char msg[1200];
    if (owt_out_open(&o, a->out, a->force ? OWT_OUT_FORCE : 0, &d) < 0) {
        fprintf(stderr, "replay: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 2;
    }
    size_t len = strlen(a->out);
    int asc = len >= 4 && !strcasecmp(a->out + len - 4, ".asc");
    char names[16][OWT_CANLOG_IFNAMSIZ];
    size_t nn = 0;
    int rc = 0;
    struct owt_asc_writer aw;
    struct owt_canlog_writer cw;
    owt_asc_writer_init(&aw, o.f);
    owt_canlog_writer_init(&cw, o.f);
    for (size_t i = 0; i < n && rc == 0; i++) {
        if (!asc) {
            rc = owt_canlog_write(&cw, &fr[i].f, fr[i].iface, fr[i].dir);
            continue;
        }
        size_t ch;
        for (ch = 0; ch < nn && strcmp(names[ch], fr[i].iface); ch++)
            ;
        if (ch == nn && nn < 16)
            memcpy(names[nn++], fr[i].iface, OWT_CANLOG_IFNAMSIZ);
        rc = owt_asc_write(&aw, &fr[i].f, (unsigned)(ch < 16 ? ch + 1 : 16), fr[i].dir);
    }
    if (rc == 0)
        rc = asc ? owt_asc_finish(&aw) : owt_canlog_flush(&cw);
    if (rc < 0) {
        owt_out_abort(&o);
        fprintf(stderr, "replay: writing %s: %s\n", a->out, owt_strerror(rc));
        return 1;
    }
    if (owt_out_commit(&o, &d) < 0) {
        fprintf(stderr, "replay: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 1;
    }
    fprintf(stderr, "replay: %zu frames written to %s (%s), %zu error frames not written\n", n,
            a->out, asc ? "Vector ASC" : "candump -l", n_err);
    return 0;
}

int cmd_replay(int argc, char **argv);
int cmd_replay(int argc, char **argv)
{
    struct rp_args a;
    int st = rp_parse(argc, argv, &a);
    if (st == 1) {
        rp_usage(stdout);
        return 0;
    }
    if (st) {
        rp_usage(stderr);
        return 2;
    }
    struct rp_frame *fr = NULL;
    size_t n = 0, n_err = 0;
    int need_fd = 0;
    st = rp_load(&a, &fr, &n, &n_err, &need_fd);
    if (st) {
        free(fr); /* what was read before the bad line */
        return st;
    }
    if (a.out) {
        st = rp_convert(&a, fr, n, n_err);
        free(fr);
        return st;
    }
    struct owt_bus *def = NULL;
    struct owt_bus_opts opts = {.fd = need_fd};
    struct owt_diag d = {0};
    char msg[1200];
    int rc = 0;
    if (a.bus)
        rc = owt_bus_open(a.backend, a.bus, &opts, &def, &d);
    for (size_t i = 0; !rc && i < a.n_map; i++)
        rc = owt_bus_open(a.backend, a.map[i].to, &opts, &a.map[i].bus, &d);
    if (rc) {
        fprintf(stderr, "replay: %s\n",
                d.msg[0] ? owt_diag_format(&d, msg, sizeof msg) : owt_strerror(rc));
        st = rc == OWT_E_NOTFOUND ? 2 : 1;
        goto close;
    }
    struct sigaction sa = {.sa_handler = rp_on_signal};
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);

    uint64_t sent = 0, dropped = 0, invalid = 0;
    int64_t span_ns = n ? fr[n - 1].f.t_ns - fr[0].f.t_ns : 0;
    int64_t start_ns = rp_now_ns() + 1000000; /* 1 ms lead: the first frame is not late */
    /* every frame that is due goes out in one loop: the clock is read again only when the
     * next frame is not due as of the last reading (no sleep, no clock call per frame when
     * late); lateness = that reading - the frame's due time, a lower bound */
    int64_t late_max_ns = 0, late_sum_ns = 0, now_ns = rp_now_ns();
    uint64_t late_n = 0, timed = 0;
    for (long pass = 0; !rp_stop && (a.loops == 0 || pass < a.loops) && n; pass++) {
        int64_t pass_late_max_ns = 0;
        for (size_t i = 0; i < n && !rp_stop; i++) {
            if (a.speed > 0) {
                double off_ns = (double)(fr[i].f.t_ns - fr[0].f.t_ns) / a.speed;
                int64_t due_ns = start_ns + (int64_t)llround(off_ns);
                if (due_ns > now_ns)
                    now_ns = rp_now_ns();
                if (due_ns > now_ns) {
                    rp_sleep_until(due_ns);
                    now_ns = rp_now_ns();
                }
                if (rp_stop)
                    break;
                int64_t late = now_ns - due_ns;
                timed++;
                late_sum_ns += late > 0 ? late : 0;
                if (late > late_max_ns)
                    late_max_ns = late;
                if (late > pass_late_max_ns)
                    pass_late_max_ns = late;
                late_n += late > 1000000;
            }
            struct owt_bus *b = fr[i].target == RP_MAX_MAP ? def : a.map[fr[i].target].bus;
            rc = rp_send(b, &fr[i].f);
            if (rc == 0) {
                sent++;
            } else if (rc == -ENOBUFS || rc == -EAGAIN) {
                dropped++;
            } else if (rc == OWT_E_BADFRAME || rc == -EINVAL) {
                invalid++;
            } else {
                fprintf(stderr, "replay: send failed at frame %zu: %s\n", i + 1, owt_strerror(rc));
                st = 1;
                goto report;
            }
        }
        if (a.verbose)
            fprintf(stderr, "replay: pass %ld: %zu frames, lateness max %.3f ms\n", pass + 1, n,
                    (double)pass_late_max_ns * 1e-6);
        /* the next pass starts one mean frame gap after this one's last frame */
        int64_t gap_ns = n > 1 ? span_ns / (int64_t)(n - 1) : 0;
        start_ns += a.speed > 0 ? (int64_t)llround((double)(span_ns + gap_ns) / a.speed) : 0;
    }
report:
    fprintf(stderr,
            "replay: %" PRIu64 " frames sent, %" PRIu64 " dropped (TX queue full), %" PRIu64
            " invalid, %zu error frames not sent%s\n",
            sent, dropped, invalid, n_err, rp_stop ? " (interrupted)" : "");
    if (timed)
        fprintf(stderr,
                "replay: lateness max %.3f ms, mean %.3f ms, %" PRIu64 " frames more than "
                "1 ms late\n",
                (double)late_max_ns * 1e-6, (double)late_sum_ns / (double)timed * 1e-6, late_n);
    if (rp_stop && !st)
        st = 128 + (int)rp_stop;
close:
    owt_bus_close(&def);
    for (size_t i = 0; i < a.n_map; i++)
        owt_bus_close(&a.map[i].bus);
    free(fr);
    return st;
}
