/* cmd_monitor.c: `owt-hil monitor [--dbc FILE] [--map FILE] IFACE`: the decoded bus live
 * (issue 19). Per message: frames, rate and mean period from the kernel's receive stamps
 * (since the start or the last reset), period jitter (standard deviation of the periods),
 * E2E CRC and alive-counter errors; per signal the last, lowest and highest physical value
 * with its unit and how often it stood at its DBC range's end (max, or a non-zero min: a
 * saturated value goes out clamped there). On a terminal an ncurses screen updated in place
 * (keys: p pause, / filter by name, r reset, q quit); otherwise (or with --plain) a plain
 * text block every --interval seconds. With --map the mapping's TX messages are listed from
 * the start, so a message that never comes shows 0 frames. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "owt/bus.h"
#include "owt/cfg.h"
#include "owt/dbc.h"
#include "owt/e2e.h"
#include "owt/err.h"
#include "owt/frame.h"
#include "owt/paths.h"

#include <curses.h>

const char cmd_monitor_summary[] = "watch the decoded bus live: rates, jitter, values, E2E errors";

int cmd_monitor(int argc, char **argv);

static volatile sig_atomic_t mon_stop;

static void on_signal(int signo)
{
    mon_stop = signo;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: owt-hil monitor [--dbc FILE] [--map FILE] [--fd] [--plain] [--interval S]\n"
            "                       [--duration S] IFACE\n"
            "  The decoded bus live. Per message: frames, rate (Hz) and mean period from the\n"
            "  receive time stamps, period jitter (standard deviation), E2E CRC and counter\n"
            "  errors; per signal last/min/max with its unit and `lim`, the frames at its DBC\n"
            "  range's end (a saturated value is sent clamped there).\n"
            "  --dbc FILE    the CAN matrix (default can/owt.dbc)\n"
            "  --map FILE    an emulator mapping (config/busmap.yaml): its TX messages are listed\n"
            "                from the start, so one that never comes shows 0 frames\n"
            "  --fd          receive CAN FD frames (can/owt_fd.dbc)\n"
            "  --plain       plain text every --interval seconds (default when stdout is not a\n"
            "                terminal); --interval S, default 1\n"
            "  --duration S  stop after S seconds (default: until q, SIGINT or SIGTERM)\n"
            "  keys (terminal): p pause/resume the display, / filter by name (Enter ends),\n"
            "  r reset rates and min/max, q quit\n");
}

#define MON_MAX_MSG 512

struct mon_sig {
    double last, lo, hi;
    uint64_t n, at_lim;
};

struct mon_msg {
    const struct owt_dbc_message *m;
    struct mon_sig *sig;
    uint64_t n, crc_err, ctr_err;
    int64_t first_ns, last_ns;
    double p_mean, p_m2; /* Welford over the periods (s) */
    uint64_t np;
    int has_e2e;
    struct owt_e2e_layout e2e;
    struct owt_e2e_rx rx;
};

struct mon {
    struct owt_dbc *db;
    struct mon_msg msg[MON_MAX_MSG];
    size_t nmsg;
    uint64_t unknown, total;
    uint64_t dropped; /* frames the socket's queue dropped (kernel count) */
    char filter[64];
    int64_t t0_ns;
};

static int64_t now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
}

static struct mon_msg *find_or_add(struct mon *mo, const struct owt_dbc_message *m)
{
    for (size_t i = 0; i < mo->nmsg; i++)
        if (mo->msg[i].m == m)
            return &mo->msg[i];
    if (mo->nmsg == MON_MAX_MSG)
        return NULL;
    struct mon_msg *mm = &mo->msg[mo->nmsg];
    memset(mm, 0, sizeof *mm);
    mm->sig = calloc(m->n_signals ? m->n_signals : 1, sizeof *mm->sig);
    if (!mm->sig)
        return NULL;
    mm->m = m;
    mm->has_e2e = owt_e2e_layout(m, &mm->e2e) == 0;
    owt_e2e_rx_init(&mm->rx, 3);
    mo->nmsg++;
    return mm;
}

static void reset(struct mon *mo)
{
    for (size_t i = 0; i < mo->nmsg; i++) {
        struct mon_msg *mm = &mo->msg[i];
        mm->n = mm->crc_err = mm->ctr_err = mm->np = 0;
        mm->first_ns = mm->last_ns = 0;
        mm->p_mean = mm->p_m2 = 0;
        memset(mm->sig, 0, (mm->m->n_signals ? mm->m->n_signals : 1) * sizeof *mm->sig);
    }
    mo->unknown = mo->total = 0;
    mo->t0_ns = now_ns();
}

static void take(struct mon *mo, const struct frame *f)
{
    mo->total++;
    if (f->id & (FRAME_ERR | FRAME_RTR))
        return;
    const struct owt_dbc_message *m = owt_dbc_find_id(mo->db, f->id);
    struct mon_msg *mm = m ? find_or_add(mo, m) : NULL;
    if (!mm) {
        mo->unknown++;
        return;
    }
    if (mm->n && f->t_ns > mm->last_ns) {
        double p = (double)(f->t_ns - mm->last_ns) * 1e-9, d = p - mm->p_mean;
        mm->np++;
        mm->p_mean += d / (double)mm->np;
        mm->p_m2 += d * (p - mm->p_mean);
    }
    if (!mm->n)
        mm->first_ns = f->t_ns;
    mm->last_ns = f->t_ns;
    mm->n++;
    if (mm->has_e2e) {
        uint8_t ctr;
        if (owt_e2e_verify(&mm->e2e, f->data, f->len, &ctr) < 0) {
            mm->crc_err++;
            return; /* its values are not to be trusted */
        }
        enum owt_e2e_status st = owt_e2e_rx_check(&mm->rx, ctr, NULL);
        if (st == OWT_E2E_REPEATED || st == OWT_E2E_WRONG || st == OWT_E2E_LOST)
            mm->ctr_err++;
    }
    for (size_t i = 0; i < mm->m->n_signals; i++) {
        const struct owt_dbc_signal *s = &mm->m->signals[i];
        double v;
        if (owt_dbc_decode(mm->m, s, f->data, f->len, &v) < 0 || !isfinite(v))
            continue;
        struct mon_sig *ms = &mm->sig[i];
        if (!ms->n || v < ms->lo)
            ms->lo = v;
        if (!ms->n || v > ms->hi)
            ms->hi = v;
        ms->last = v;
        ms->n++;
        if ((s->min != 0 || s->max != 0) && (v == s->max || (v == s->min && s->min != 0)))
            ms->at_lim++;
    }
}

static double rate_Hz(const struct mon_msg *mm)
{
    return mm->n > 1 && mm->last_ns > mm->first_ns
               ? (double)(mm->n - 1) / ((double)(mm->last_ns - mm->first_ns) * 1e-9)
               : 0.0;
}

static double jitter_ms(const struct mon_msg *mm)
{
    return mm->np > 1 ? sqrt(mm->p_m2 / (double)(mm->np - 1)) * 1e3 : 0.0;
}

static int shown(const struct mon *mo, const struct mon_msg *mm)
{
    if (!mo->filter[0])
        return 1;
    if (strstr(mm->m->name, mo->filter))
        return 1;
    for (size_t i = 0; i < mm->m->n_signals; i++)
        if (strstr(mm->m->signals[i].name, mo->filter))
            return 1;
    return 0;
}

/* One line of text per message and signal, in the order the messages were first listed. */
static void lines(const struct mon *mo, void (*put)(void *ctx, const char *line), void *ctx)
{
    char buf[512];
    snprintf(buf, sizeof buf, "%-24s %8s %9s %10s %10s %9s %7s %7s", "message", "id", "frames",
             "rate_Hz", "period_ms", "jitter_ms", "crc_err", "ctr_err");
    put(ctx, buf);
    for (size_t i = 0; i < mo->nmsg; i++) {
        const struct mon_msg *mm = &mo->msg[i];
        if (!shown(mo, mm))
            continue;
        snprintf(buf, sizeof buf,
                 "%-24s %8" PRIX32 " %9" PRIu64 " %10.3f %10.3f %9.3f %7" PRIu64 " %7" PRIu64,
                 mm->m->name, mm->m->id & 0x1FFFFFFFu, mm->n, rate_Hz(mm), mm->p_mean * 1e3,
                 jitter_ms(mm), mm->crc_err, mm->ctr_err);
        put(ctx, buf);
        for (size_t k = 0; k < mm->m->n_signals; k++) {
            const struct owt_dbc_signal *s = &mm->m->signals[k];
            const struct mon_sig *ms = &mm->sig[k];
            if (mm->has_e2e && (s == mm->e2e.counter || s == mm->e2e.crc))
                continue;
            if (!ms->n)
                snprintf(buf, sizeof buf, "    %-28s %14s", s->name, "-");
            else
                snprintf(buf, sizeof buf,
                         "    %-28s last %12.6g  min %12.6g  max %12.6g %-8s lim %" PRIu64, s->name,
                         ms->last, ms->lo, ms->hi, s->unit[0] ? s->unit : "-", ms->at_lim);
            put(ctx, buf);
        }
    }
}

static void put_stdout(void *ctx, const char *line)
{
    (void)ctx;
    fputs(line, stdout);
    fputc('\n', stdout);
}

static void plain_block(const struct mon *mo, const char *iface)
{
    printf("monitor %s t %.1f s frames %" PRIu64 " unknown %" PRIu64 " dropped %" PRIu64 "\n",
           iface, (double)(now_ns() - mo->t0_ns) * 1e-9, mo->total, mo->unknown, mo->dropped);
    lines(mo, put_stdout, NULL);
    printf("\n");
    fflush(stdout);
}

struct scr {
    int row, rows;
};

static void put_curses(void *ctx, const char *line)
{
    struct scr *s = ctx;
    if (s->row < s->rows)
        mvaddnstr(s->row++, 0, line, COLS > 0 ? COLS : 80);
}

static void draw(const struct mon *mo, const char *iface, int paused, int editing)
{
    erase();
    mvprintw(0, 0,
             "owt-hil monitor %s  t %.1f s  frames %" PRIu64 "  unknown %" PRIu64
             "  dropped %" PRIu64 "%s",
             iface, (double)(now_ns() - mo->t0_ns) * 1e-9, mo->total, mo->unknown, mo->dropped,
             paused ? "  [PAUSED]" : "");
    mvprintw(1, 0, "keys: p pause  / filter%s%s  r reset  q quit",
             mo->filter[0] || editing ? ": " : "", mo->filter);
    struct scr s = {2, LINES};
    lines(mo, put_curses, &s);
    refresh();
}

static int load_map(struct mon *mo, const char *path)
{
    struct owt_cfg *c = NULL;
    struct owt_diag d = {0};
    char msg[1200];
    if (owt_cfg_load(path, &c, &d) < 0) {
        fprintf(stderr, "owt-hil monitor: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 2;
    }
    const struct owt_cfg_node *tx = owt_cfg_child(owt_cfg_root(c), "tx");
    for (size_t i = 0; tx && i < owt_cfg_len(tx); i++) {
        const char *name = NULL;
        if (owt_cfg_get_string(owt_cfg_item(tx, i), "message", OWT_CFG_OPTIONAL, NULL, &name, &d) <
                0 ||
            !name)
            continue;
        const struct owt_dbc_message *m = owt_dbc_find_message(mo->db, name);
        if (!m) {
            fprintf(stderr, "owt-hil monitor: %s: message '%s' is not in the DBC\n", path, name);
            owt_cfg_free(&c);
            return 2;
        }
        if (!find_or_add(mo, m)) {
            owt_cfg_free(&c);
            return 1;
        }
    }
    owt_cfg_free(&c);
    return 0;
}

static int num_arg(const char *opt, const char *s, double lo, double hi, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    if (errno || end == s || *end || !(*v >= lo && *v <= hi)) {
        fprintf(stderr, "owt-hil monitor: %s: '%s' is not a number in [%g, %g]\n", opt, s, lo, hi);
        return -1;
    }
    return 0;
}

struct mon_args {
    const char *dbc, *map, *iface;
    int fd, plain;
    double interval_s, duration_s;
};

/* The command line into a: -1 to go on, else the exit status. */
static int parse_args(int argc, char **argv, struct mon_args *a)
{
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(o, "--fd")) {
            a->fd = 1;
        } else if (!strcmp(o, "--plain")) {
            a->plain = 1;
        } else if (!strcmp(o, "--dbc") || !strcmp(o, "--map") || !strcmp(o, "--interval") ||
                   !strcmp(o, "--duration")) {
            if (i + 1 >= argc) {
                fprintf(stderr, "owt-hil monitor: %s needs a value\n", o);
                return 2;
            }
            const char *v = argv[++i];
            if (!strcmp(o, "--dbc"))
                a->dbc = v;
            else if (!strcmp(o, "--map"))
                a->map = v;
            else if (num_arg(o, v, !strcmp(o, "--interval") ? 0.05 : 0.001, 1e7,
                             !strcmp(o, "--interval") ? &a->interval_s : &a->duration_s) < 0)
                return 2;
        } else if (o[0] == '-' || a->iface) {
            fprintf(stderr, "owt-hil monitor: bad argument '%s'\n", o);
            usage(stderr);
            return 2;
        } else {
            a->iface = o;
        }
    }
    if (!a->iface) {
        fprintf(stderr, "owt-hil monitor: no interface given\n");
        usage(stderr);
        return 2;
    }
    return -1;
}

/* The keys typed since the last call (q quit, p pause, r reset, / filter); 1 to quit. */
static int keys(struct mon *mo, const char *iface, int *paused, int *editing)
{
    int ch;
    int quit = 0;
    while ((ch = getch()) != ERR) {
        size_t fl = strlen(mo->filter);
        if (*editing) {
            if (ch == '\n' || ch == '\r' || ch == KEY_ENTER || ch == 27)
                *editing = 0;
            else if ((ch == KEY_BACKSPACE || ch == 127 || ch == 8) && fl)
                mo->filter[fl - 1] = 0;
            else if (ch >= 32 && ch < 127 && fl + 1 < sizeof mo->filter) {
                mo->filter[fl] = (char)ch;
                mo->filter[fl + 1] = 0;
            }
        } else if (ch == 'q') {
            quit = 1;
        } else if (ch == 'p') {
            *paused = !*paused;
        } else if (ch == 'r') {
            reset(mo);
        } else if (ch == '/') {
            *editing = 1;
            mo->filter[0] = 0;
        }
        draw(mo, iface, *paused, *editing);
    }
    return quit;
}

/* Watch the bus until a signal, the duration, q, or a bus error: the exit status. */
static int watch(struct mon *mo, struct owt_bus *bus, const struct mon_args *a)
{
    const char *iface = a->iface;
    const int plain = a->plain;
    if (!plain) {
        initscr();
        cbreak();
        noecho();
        nodelay(stdscr, TRUE);
        keypad(stdscr, TRUE);
        curs_set(0);
    }
    int paused = 0, editing = 0;
    mo->t0_ns = now_ns();
    int64_t end_ns = a->duration_s > 0 ? mo->t0_ns + (int64_t)(a->duration_s * 1e9) : 0;
    int64_t next_ns = mo->t0_ns + (int64_t)((plain ? a->interval_s : 0.25) * 1e9);
    int rc, status = 0;
    struct pollfd pfd = {.fd = owt_bus_pollfd(bus), .events = POLLIN};
    while (!mon_stop) {
        struct frame f;
        int got = 0;
        while ((rc = owt_bus_recv(bus, &f)) == 0 || rc == OWT_E_BADFRAME) {
            if (rc == 0)
                take(mo, &f);
            if (++got >= 4096)
                break;
        }
        if (rc < 0 && rc != -EAGAIN && rc != OWT_E_BADFRAME) {
            status = 1;
            break;
        }
        int64_t t = now_ns();
        if (end_ns && t >= end_ns)
            break;
        if (t >= next_ns) {
            if (owt_bus_update_stats(bus) == 0)
                mo->dropped = owt_bus_stats(bus)->rx_dropped;
            if (!plain && !paused)
                draw(mo, iface, paused, editing);
            if (plain)
                plain_block(mo, iface);
            next_ns = t + (int64_t)((plain ? a->interval_s : 0.25) * 1e9);
        }
        if (!plain && keys(mo, iface, &paused, &editing))
            break;
        int wait_ms = (int)((next_ns - now_ns()) / 1000000);
        if (wait_ms < 1)
            wait_ms = 1;
        if (wait_ms > 100)
            wait_ms = 100;
        if (pfd.fd >= 0 && poll(&pfd, 1, wait_ms) < 0 && errno != EINTR) {
            status = 1;
            break;
        }
    }
    if (!plain)
        endwin();
    if (plain)
        plain_block(mo, iface); /* the final figures */
    return status;
}

int cmd_monitor(int argc, char **argv)
{
    struct mon_args a = {.plain = !isatty(STDOUT_FILENO), .interval_s = 1};
    int status = parse_args(argc, argv, &a);
    if (status >= 0)
        return status;
    char dbc_buf[4096];
    if (!a.dbc) {
        owt_data_find("can/owt.dbc", dbc_buf, sizeof dbc_buf);
        a.dbc = dbc_buf;
    }
    struct mon *mo = calloc(1, sizeof *mo);
    if (!mo)
        return 1;
    struct owt_diag d = {0};
    char msg[1200];
    int rc;
    status = 2;
    struct owt_bus *bus = NULL;
    if ((rc = owt_dbc_load(a.dbc, &mo->db, &d)) < 0) {
        fprintf(stderr, "owt-hil monitor: %s\n", owt_diag_format(&d, msg, sizeof msg));
        goto out;
    }
    if (a.map && (status = load_map(mo, a.map)) != 0)
        goto out;
    struct owt_bus_opts bo = {.fd = a.fd};
    if ((rc = owt_bus_open("socketcan", a.iface, &bo, &bus, &d)) < 0) {
        fprintf(stderr, "owt-hil monitor: %s\n", owt_diag_format(&d, msg, sizeof msg));
        status = rc == OWT_E_CONFIG ? 2 : 1;
        goto out;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    status = watch(mo, bus, &a);
out:
    owt_bus_close(&bus);
    for (size_t i = 0; i < mo->nmsg; i++)
        free(mo->msg[i].sig);
    owt_dbc_free(&mo->db);
    free(mo);
    return mon_stop ? 0 : status;
}
