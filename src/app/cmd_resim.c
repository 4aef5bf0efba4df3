/* cmd_resim.c: `owt-hil resim LOG`: re-simulates a logged lock-step closed-loop run from its
 * logged inputs and checks that the emulator's outputs match the logged ones bit for bit.
 *
 * The log (candump -l, as the emulator's logger writes it: every frame received and sent,
 * in the order the emulator handled them) is split by the mapping file: frames of the `rx`
 * command messages, `sync` and `heartbeat` (and any id the emulator does not send) are the
 * emulator's inputs; frames of the `tx` messages are its outputs. The emulator runs
 * in-process on the loopback backend, in lock-step, built from the same configuration
 * (--config / --set as for `owt-hil sim`, --dbc, --map, --bus-config): inputs are fed in
 * logged order, every SYNC runs one step, and each logged output is compared (id, flags,
 * length, payload) with the next frame the emulator produced. A frame of an output id while
 * no answer is pending is a received one (flood, other node) and is fed as an input; SYNCs
 * the emulator deferred are comment lines, skipped like every comment; a duplicate SYNC
 * makes the in-process emulator re-send its answer as the logged one did. The kernel's
 * receive figures (status.rx_kernel_dropped_count, rx_read_count, rx_repeats_count) cannot be
 * re-simulated: those signals (and their message's CRC) are left out of the comparison. The first difference is
 * printed as step, id, expected and got. Exit 0 match, 1 divergence, 2 bad input.
 *
 * The log's header (comment lines `# key: value` that `owt-hil run --log` writes first)
 * names the run's turbine configuration and --set overrides, bus configuration, DBC,
 * mapping, step, watchdog, range policy, fault seed and faults; resim takes each from there
 * unless its own option gives it (--config/--set, --bus-config, --dbc, --map, --dt), and
 * replays the faults (frame and sensor faults are seeded, so they recur bit for bit) and
 * the plant-side actions of an owt-hil test procedure (`# plant:` lines: a sensor override,
 * a grid loss, a wind or wave case change, each at its plant step; app_plant_act.h). A log
 * without a header (older runs) uses the defaults and the options as before. */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_bus_files.h"
#include "app_plant_act.h"
#include "app_struct.h"
#include "owt/bus.h"
#include "owt/canlog.h"
#include "owt/cfg.h"
#include "owt/dbc.h"
#include "owt/e2e.h"
#include "owt/paths.h"
#include "owt/emu.h"
#include "owt/frame.h"

const char cmd_resim_summary[] =
    "re-simulate a logged lock-step run and compare outputs bit for bit";

#define RS_QUEUE 8192

struct rs_args {
    struct app_struct_args s;
    const char *log, *dbc, *map, *bus_config;
    int dbc_given, map_given;
    char dbc_buf[4096], map_buf[4096]; /* defaults found by owt_data_find() */
    struct app_bus_files bus;          /* the DBC and mapping the bus configuration names */
};

/* The log's header (see top). */
#define RS_HDR_VAL 1100
struct rs_hdr {
    int have; /* a header was found */
    char config[RS_HDR_VAL], bus_config[RS_HDR_VAL], dbc[RS_HDR_VAL], busmap[RS_HDR_VAL];
    char sets[APP_STRUCT_MAX_SETS][RS_HDR_VAL];
    int n_sets;
    double period_s, watchdog_s;
    int reject, have_policy, have_seed;
    uint64_t seed;
    char faults[OWT_EMU_MAX_FAULTS][OWT_EMU_FAULT_TEXT_MAX];
    size_t n_faults;
    char plant[APP_PA_MAX][APP_PA_TEXT + 32]; /* owt-hil test's plant-side actions */
    size_t n_plant;
};
static struct rs_hdr rs_hdr;

/* Read the leading comment lines of path. Unknown keys are ignored. 0, or 2 after printing
 * why (unreadable file, too many sets or faults). */
static int rs_read_header(const char *path, struct rs_hdr *h)
{
    memset(h, 0, sizeof *h);
    FILE *f = fopen(path, "r");
    if (!f)
        return 0; /* owt_canlog_open reports it */
    char line[RS_HDR_VAL + 64];
    int rc = 0;
    while (rc == 0 && fgets(line, sizeof line, f) && line[0] == '#') {
        size_t n = strlen(line);
        while (n && (line[n - 1] == '\n' || line[n - 1] == '\r'))
            line[--n] = 0;
        char *colon = strstr(line, ": ");
        if (strncmp(line, "# ", 2) || !colon)
            continue;
        *colon = 0;
        const char *k = line + 2, *v = colon + 2;
        char *dst = !strcmp(k, "config")       ? h->config
                    : !strcmp(k, "bus_config") ? h->bus_config
                    : !strcmp(k, "dbc")        ? h->dbc
                    : !strcmp(k, "busmap")     ? h->busmap
                                               : NULL;
        if (dst) {
            snprintf(dst, RS_HDR_VAL, "%s", v);
            h->have = 1;
        } else if (!strcmp(k, "set")) {
            if (h->n_sets == APP_STRUCT_MAX_SETS)
                rc = 2;
            else
                snprintf(h->sets[h->n_sets++], RS_HDR_VAL, "%s", v);
        } else if (!strcmp(k, "fault")) {
            if (h->n_faults == OWT_EMU_MAX_FAULTS)
                rc = 2;
            else
                snprintf(h->faults[h->n_faults++], OWT_EMU_FAULT_TEXT_MAX, "%s", v);
        } else if (!strcmp(k, "plant")) {
            if (h->n_plant == APP_PA_MAX)
                rc = 2;
            else
                snprintf(h->plant[h->n_plant++], sizeof h->plant[0], "%s", v);
        } else if (!strcmp(k, "period_s")) {
            h->period_s = strtod(v, NULL);
        } else if (!strcmp(k, "watchdog_timeout_s")) {
            h->watchdog_s = strtod(v, NULL);
        } else if (!strcmp(k, "out_of_range")) {
            h->have_policy = 1;
            h->reject = !strcmp(v, "reject");
        } else if (!strcmp(k, "fault_seed")) {
            h->have_seed = 1;
            h->seed = strtoull(v, NULL, 10);
        }
    }
    fclose(f);
    if (rc)
        fprintf(stderr, "resim: %s: the header has too many set, fault or plant lines\n", path);
    return rc;
}

static void rs_usage(FILE *f)
{
    fprintf(f, "usage: owt-hil resim LOG [--config FILE] [--set key=value]... [--dbc FILE]\n"
               "                     [--map FILE] [--bus-config FILE]\n"
               "  Feeds the logged inputs (commands, SYNC, heartbeat) of a lock-step run to an\n"
               "  in-process emulator built from the same configuration and compares every logged\n"
               "  output frame bit for bit. Exit 0 match, 1 divergence (first one printed), 2 bad "
               "input.\n");
}

struct rs_queue {
    struct frame f[RS_QUEUE];
    size_t head, n;
};

static int rs_push(struct rs_queue *q, const struct frame *f)
{
    if (q->n == RS_QUEUE)
        return -1;
    q->f[(q->head + q->n++) % RS_QUEUE] = *f;
    return 0;
}

static int rs_pop(struct rs_queue *q, struct frame *f)
{
    if (!q->n)
        return -1;
    *f = q->f[q->head];
    q->head = (q->head + 1) % RS_QUEUE;
    q->n--;
    return 0;
}

static int same_frame(const struct frame *a, const struct frame *b)
{
    return a->id == b->id && a->len == b->len && (a->flags & FRAME_FD) == (b->flags & FRAME_FD) &&
           !memcmp(a->data, b->data, a->len);
}

static void fmt(const struct frame *f, char *buf, size_t size)
{
    if (frame_format(buf, size, f) >= (int)size)
        snprintf(buf, size, "?");
}

/* Ids the emulator sends (the mapping's tx list). */
static int tx_ids(const struct owt_dbc *db, const struct owt_cfg_node *map, uint32_t *ids,
                  size_t max, size_t *n, struct owt_diag *d)
{
    const struct owt_cfg_node *tx = owt_cfg_child(map, "tx");
    *n = 0;
    for (size_t i = 0; tx && i < owt_cfg_len(tx) && *n < max; i++) {
        const char *name = NULL;
        const struct owt_cfg_node *it = owt_cfg_item(tx, i);
        int rc = owt_cfg_get_string(it, "message", OWT_CFG_REQUIRED, NULL, &name, d);
        if (rc)
            return rc;
        const struct owt_dbc_message *m = owt_dbc_find_message(db, name);
        if (!m)
            return owt_cfg_error(it, d, "message '%s' is not in the DBC", name);
        ids[(*n)++] = m->id;
    }
    return 0;
}

static int rs_parse(int argc, char **argv, struct rs_args *a)
{
    memset(a, 0, sizeof *a);
    app_struct_args_init(&a->s);
    owt_data_find("can/owt.dbc", a->dbc_buf, sizeof a->dbc_buf);
    owt_data_find("config/busmap.yaml", a->map_buf, sizeof a->map_buf);
    a->dbc = a->dbc_buf;
    a->map = a->map_buf;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        if (!strcmp(o, "-h") || !strcmp(o, "--help"))
            return 1;
        int c = app_struct_parse_common(&a->s, argc, argv, &i);
        if (c < 0)
            return 2;
        if (c > 0)
            continue;
        if (o[0] != '-') {
            if (a->log)
                return 2;
            a->log = o;
            continue;
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "resim: %s needs a value (or is unknown)\n", o);
            return 2;
        }
        const char *v = argv[++i];
        if (!strcmp(o, "--dbc"))
            a->dbc = v, a->dbc_given = 1;
        else if (!strcmp(o, "--map"))
            a->map = v, a->map_given = 1;
        else if (!strcmp(o, "--bus-config"))
            a->bus_config = v;
        else {
            fprintf(stderr, "resim: unknown option '%s'\n", o);
            return 2;
        }
    }
    if (!a->log) {
        fprintf(stderr, "resim: no LOG given\n");
        return 2;
    }
    return 0;
}

struct rs {
    struct owt_cfg *cfg, *map, *buscfg;
    struct owt_sim *sim;
    struct owt_dbc *db;
    struct owt_bus *emu_bus, *peer;
    struct owt_emu *e;
    struct owt_canlog_reader *log;
    struct owt_plant plant;
    struct app_plant_act pa; /* owt-hil test's plant-side actions, from the header */
    struct rs_queue got;
    uint32_t out_ids[64];
    size_t n_out;
    uint32_t boot_id; /* the emulator's boot-up/heartbeat message (mapping `boot`) */
    int have_boot, finished;
    /* signals a re-simulation cannot reproduce: the kernel's receive figures (drops, and
     * read and repeats, which count the SYNCs deferred after drops); compared as zero, with
     * the CRC byte of their message */
    size_t n_kf;
    struct {
        const struct owt_dbc_message *m;
        const struct owt_dbc_signal *sig;
    } kf[16];
};

static int is_kernel_figure(const char *q)
{
    return q && (!strcmp(q, "status.rx_kernel_dropped_count") ||
                 !strcmp(q, "status.rx_read_count") || !strcmp(q, "status.rx_repeats_count"));
}

static void kernel_figures(struct rs *r)
{
    const struct owt_cfg_node *tx = owt_cfg_child(owt_cfg_root(r->map), "tx");
    for (size_t i = 0; tx && i < owt_cfg_len(tx); i++) {
        const struct owt_cfg_node *it = owt_cfg_item(tx, i), *sigs = owt_cfg_child(it, "signals");
        const char *name = owt_cfg_scalar(owt_cfg_child(it, "message"));
        const struct owt_dbc_message *m = name ? owt_dbc_find_message(r->db, name) : NULL;
        for (size_t k = 0; m && sigs && k < owt_cfg_len(sigs); k++) {
            const struct owt_dbc_signal *sg = owt_dbc_find_signal(m, owt_cfg_key_at(sigs, k));
            if (sg && is_kernel_figure(owt_cfg_scalar(owt_cfg_item(sigs, k))) &&
                r->n_kf < sizeof r->kf / sizeof r->kf[0]) {
                r->kf[r->n_kf].m = m;
                r->kf[r->n_kf++].sig = sg;
            }
        }
    }
}

/* a and b as compared: the kernel figures and then the CRC of their message zeroed */
static int same_output(const struct rs *r, const struct frame *a, const struct frame *b)
{
    struct frame x = *a, y = *b;
    const struct owt_dbc_message *m = NULL;
    for (size_t i = 0; i < r->n_kf; i++)
        if (r->kf[i].m->id == x.id && x.len >= r->kf[i].m->size_B && y.len >= r->kf[i].m->size_B) {
            owt_dbc_put_raw(r->kf[i].sig, x.data, x.len, 0);
            owt_dbc_put_raw(r->kf[i].sig, y.data, y.len, 0);
            m = r->kf[i].m;
        }
    struct owt_e2e_layout lo;
    if (m && owt_e2e_layout(m, &lo) == 0)
        x.data[lo.crc_byte] = y.data[lo.crc_byte] = 0;
    return same_frame(&x, &y);
}

/* The turbine: the run's own configuration and overrides from the header (they include the
 * bus configuration's turbine_set), unless --config is given; then, as owt-hil run does, the
 * bus configuration's turbine_set before the command line's --set. */
static void rs_turbine_sets(struct rs_args *a, const struct rs_hdr *h,
                            const struct owt_cfg_node *root)
{
    const char *cli_sets[APP_STRUCT_MAX_SETS];
    int n_cli = a->s.n_sets;
    memcpy(cli_sets, a->s.sets, sizeof cli_sets);
    a->s.n_sets = 0;
    if (!a->s.config && h->config[0]) {
        a->s.config = h->config;
        for (int i = 0; i < h->n_sets && a->s.n_sets < APP_STRUCT_MAX_SETS; i++)
            a->s.sets[a->s.n_sets++] = h->sets[i];
    } else {
        const struct owt_cfg_node *ts = root ? owt_cfg_child(root, "turbine_set") : NULL;
        for (size_t i = 0; ts && i < owt_cfg_len(ts) && a->s.n_sets < APP_STRUCT_MAX_SETS; i++)
            if (owt_cfg_scalar(owt_cfg_item(ts, i)))
                a->s.sets[a->s.n_sets++] = owt_cfg_scalar(owt_cfg_item(ts, i));
    }
    for (int i = 0; i < n_cli && a->s.n_sets < APP_STRUCT_MAX_SETS; i++)
        a->s.sets[a->s.n_sets++] = cli_sets[i];
}

/* The faults the run had (the header lists them all, bus.yaml's included), seeded as they
 * were, and its watchdog and range policy. */
static int rs_header_params(const struct rs_hdr *h, struct owt_emu_params *p, struct owt_diag *d)
{
    int rc = 0;
    p->n_faults = 0;
    for (size_t i = 0; !rc && i < h->n_faults; i++)
        rc = owt_emu_fault_parse(h->faults[i], &p->faults[p->n_faults++], d);
    if (h->have_seed)
        p->seed = h->seed;
    if (h->watchdog_s > 0)
        p->watchdog_timeout_s = h->watchdog_s;
    if (h->have_policy)
        p->range_policy = h->reject ? OWT_EMU_REJECT : OWT_EMU_CLAMP;
    return rc;
}

static int rs_setup(struct rs *r, struct rs_args *a)
{
    struct owt_diag d;
    char msg[1200];
    memset(&d, 0, sizeof d);
    const struct rs_hdr *h = &rs_hdr;
    int st = rs_read_header(a->log, &rs_hdr);
    if (st)
        return st;
    if (!(a->s.opts.dt_s > 0) && h->period_s > 0)
        a->s.opts.dt_s = h->period_s;
    if (!a->bus_config && h->bus_config[0])
        a->bus_config = h->bus_config;
    struct owt_emu_params p;
    owt_emu_params_default(&p);
    int rc = 0;
    const struct owt_cfg_node *root = NULL;
    unsigned inert = 0;
    if (a->bus_config) {
        rc = owt_cfg_load(a->bus_config, &r->buscfg, &d);
        root = rc ? NULL : owt_cfg_root(r->buscfg);
    }
    rs_turbine_sets(a, h, root);
    if (rc == 0 && (st = app_struct_open(&a->s, "resim", &r->cfg, &r->sim)) != 0)
        return st;
    if (rc == 0) { /* the plant, with the test procedure's plant-side actions at their steps */
        rc = app_pa_init(&r->pa, r->sim, &r->plant);
        for (size_t i = 0; !rc && i < h->n_plant; i++)
            rc = app_pa_parse(&r->pa, h->plant[i], a->s.config ? a->s.config : h->config, a->s.sets,
                              (size_t)a->s.n_sets, &d);
        int damper_off, torque_off;
        inert = app_inert_bits(r->cfg, &damper_off, &torque_off); /* as the run had */
    }
    if (root) {
        if (!rc) {
            const struct owt_cfg_node *b = owt_cfg_child(root, "bus");
            rc = owt_emu_params_from_cfg(b ? b : root, &p, &d);
        }
        /* the bus configuration names its DBC and mapping (an FD run's are FD ones) */
        if (!rc && app_bus_files_read(root, OWT_CFG_OPTIONAL, &a->bus, &d) == 0) {
            if (!a->dbc_given && a->bus.dbc[0])
                a->dbc = a->bus.dbc;
            if (!a->map_given && a->bus.busmap[0])
                a->map = a->bus.busmap;
        }
    }
    if (!a->dbc_given && h->dbc[0])
        a->dbc = h->dbc;
    if (!a->map_given && h->busmap[0])
        a->map = h->busmap;
    if (!rc && h->have)
        rc = rs_header_params(h, &p, &d);
    if (!rc)
        rc = owt_dbc_load(a->dbc, &r->db, &d);
    if (!rc)
        rc = owt_cfg_load(a->map, &r->map, &d);
    p.mode = OWT_EMU_LOCKSTEP;
    p.status_bits = inert;
    p.period_s = r->plant.dt_s;
    p.lock_memory = 0;
    p.fifo_priority = 0;
    struct owt_bus_opts o = {.fd = 1, .queue_len = RS_QUEUE};
    if (!rc)
        rc = owt_bus_loop_pair(&o, &r->emu_bus, &r->peer);
    struct owt_emu_setup s = {.dbc = r->db,
                              .busmap = r->map ? owt_cfg_root(r->map) : NULL,
                              .bus = r->emu_bus,
                              .plant = &r->plant,
                              .params = p};
    if (!rc)
        rc = owt_emu_create(&s, &r->e, &d);
    if (!rc)
        rc = tx_ids(r->db, owt_cfg_root(r->map), r->out_ids, 64, &r->n_out, &d);
    if (!rc)
        kernel_figures(r);
    if (!rc) {
        const char *bn = owt_cfg_scalar(owt_cfg_child(owt_cfg_root(r->map), "boot"));
        const struct owt_dbc_message *bm = bn ? owt_dbc_find_message(r->db, bn) : NULL;
        r->have_boot = bm != NULL;
        r->boot_id = bm ? bm->id : 0;
        /* the run's first frame: the boot-up (Ready), before any input */
        struct frame f;
        rc = owt_emu_announce(r->e);
        while (!rc && owt_bus_recv(r->peer, &f) == 0)
            if (rs_push(&r->got, &f))
                rc = OWT_E_OVERRUN;
    }
    if (!rc)
        rc = owt_canlog_open(a->log, OWT_CANLOG_AUTO, 0, &r->log, &d);
    if (rc) {
        fprintf(stderr, "resim: %s\n",
                d.msg[0] ? owt_diag_format(&d, msg, sizeof msg) : owt_strerror(rc));
        return rc == OWT_E_NOMEM ? 1 : 2;
    }
    return 0;
}

static int is_output(const struct rs *r, uint32_t id)
{
    for (size_t i = 0; i < r->n_out; i++)
        if (r->out_ids[i] == id)
            return 1;
    return 0;
}

/* Run every step the queued inputs allow and collect the emulator's frames. */
static int rs_pump(struct rs *r)
{
    int steps;
    do {
        int rc = owt_emu_lockstep_poll(r->e, &steps);
        if (rc)
            return rc;
        struct frame f;
        while (owt_bus_recv(r->peer, &f) == 0)
            if (rs_push(&r->got, &f))
                return OWT_E_OVERRUN;
    } while (steps);
    return 0;
}

static int rs_run(struct rs *r)
{
    struct owt_canlog_rec rec;
    struct owt_diag d;
    char msg[1200], e_txt[FRAME_TEXT_MAX], g_txt[FRAME_TEXT_MAX];
    memset(&d, 0, sizeof d);
    uint64_t compared = 0, inputs = 0;
    int rc;
    while ((rc = owt_canlog_next(r->log, &rec, &d)) == 1) {
        rec.f.t_ns = 0;
        /* a frame of an output id with no answer pending is a foreign frame the emulator
         * received (a flood, another node): the logger writes a step's answer right after the
         * SYNC that caused it, with no received frame in between */
        if (r->have_boot && rec.f.id == r->boot_id && r->got.n == 0 && !r->finished &&
            owt_emu_step_index(r->e) > 0) {
            /* the run's end (Stopped): the emulator's own owt_emu_finish() */
            r->finished = 1;
            struct frame f;
            if ((rc = owt_emu_finish(r->e)) == 0)
                while (owt_bus_recv(r->peer, &f) == 0)
                    if (rs_push(&r->got, &f))
                        rc = OWT_E_OVERRUN;
            if (rc) {
                fprintf(stderr, "resim: emulator failed at log line %d: %s\n", rec.line,
                        owt_strerror(rc));
                return 1;
            }
        }
        if (!is_output(r, rec.f.id) || r->got.n == 0) {
            inputs++;
            if ((rc = owt_bus_send(r->peer, &rec.f)) == 0)
                rc = rs_pump(r);
            if (rc) {
                fprintf(stderr, "resim: emulator failed at log line %d: %s\n", rec.line,
                        owt_strerror(rc));
                return 1;
            }
            continue;
        }
        struct frame g;
        uint64_t step = owt_emu_step_index(r->e);
        step = step ? step - 1 : 0;
        fmt(&rec.f, e_txt, sizeof e_txt);
        if (rs_pop(&r->got, &g)) {
            printf("resim: diverged at step %" PRIu64 " (log line %d): id %03X: expected %s, got "
                   "nothing\n",
                   step, rec.line, (unsigned)(rec.f.id & FRAME_EFF_MASK), e_txt);
            return 1;
        }
        if (!same_output(r, &rec.f, &g)) {
            fmt(&g, g_txt, sizeof g_txt);
            printf("resim: diverged at step %" PRIu64
                   " (log line %d): id %03X: expected %s, got %s\n",
                   step, rec.line, (unsigned)(rec.f.id & FRAME_EFF_MASK), e_txt, g_txt);
            return 1;
        }
        compared++;
    }
    if (rc < 0) {
        fprintf(stderr, "resim: %s\n",
                d.msg[0] ? owt_diag_format(&d, msg, sizeof msg) : owt_strerror(rc));
        return 2;
    }
    struct frame g;
    if (!rs_pop(&r->got, &g)) {
        fmt(&g, g_txt, sizeof g_txt);
        printf("resim: diverged after the log's end (step %" PRIu64 "): the emulator also sent %s "
               "(+%zu more)\n",
               owt_emu_step_index(r->e), g_txt, r->got.n);
        return 1;
    }
    if (!owt_emu_step_index(r->e) || !compared) {
        fprintf(stderr,
                "resim: the log holds no lock-step run (%" PRIu64 " steps, %" PRIu64 " outputs)\n",
                owt_emu_step_index(r->e), compared);
        return 2;
    }
    printf("resim: match: %" PRIu64 " steps, %" PRIu64 " output frames identical, %" PRIu64
           " inputs replayed\n",
           owt_emu_step_index(r->e), compared, inputs);
    return 0;
}

int cmd_resim(int argc, char **argv);
int cmd_resim(int argc, char **argv)
{
    struct rs_args a;
    int st = rs_parse(argc, argv, &a);
    if (st == 1) {
        rs_usage(stdout);
        return 0;
    }
    if (st) {
        rs_usage(stderr);
        return 2;
    }
    struct rs *r = calloc(1, sizeof *r);
    if (!r)
        return 1;
    st = rs_setup(r, &a);
    if (!st)
        st = rs_run(r);
    owt_canlog_close(&r->log);
    owt_emu_free(&r->e);
    owt_bus_close(&r->emu_bus);
    owt_bus_close(&r->peer);
    app_pa_free(&r->pa);
    owt_sim_free(&r->sim);
    owt_dbc_free(&r->db);
    owt_cfg_free(&r->map);
    owt_cfg_free(&r->buscfg);
    owt_cfg_free(&r->cfg);
    free(r);
    return st;
}
