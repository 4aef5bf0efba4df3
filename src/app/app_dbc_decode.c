/* app_dbc_decode.c: `owt-hil dbc decode DBC [LOG|-] [--csv|--wide] [--raw] [--lenient]`.
 *
 * Input, detected per line: candump log lines ("(t) iface id#data", -l/-L, with the _N raw
 * DLC suffix), candump console output (with or without -t; owt_candump_console_parse_line),
 * and Vector ASC (a `.asc` name, or a first line `date ...` / `base ...`). Output is
 * line-buffered, so `candump -L vcan0 | owt-hil dbc decode can/owt.dbc` shows each frame as
 * it arrives.
 *  - text (default): each input line echoed, a frame of the DBC followed by
 *    " :: Msg(sig: value unit, ...)"; lines that are not frames pass through unchanged;
 *  - --csv: "time_s,interface,id,message,signal,value,unit", one row per decoded signal;
 *  - --wide: one row per time stamp, a column "Msg.Sig" per signal of the DBC; a cell is
 *    empty when that signal was not received at that time (no value is held or invented).
 * A line that looks like a frame but is malformed stops the run with file:line and exit 2;
 * --lenient skips and counts it (the count on stderr at the end). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "owt/canlog.h"
#include "owt/dbc.h"
#include "owt/frame.h"

enum mode { MODE_TEXT, MODE_CSV, MODE_WIDE };

struct dec {
    const struct owt_dbc *db;
    enum mode mode;
    int raw, lenient;
    const char *name; /* input name for messages */
    size_t n_bad;
    /* --wide */
    size_t n_cols;
    const struct owt_dbc_signal **col_sig;
    double *col_val;
    unsigned char *col_set;
    int64_t row_t_ns;
    int row_open, row_has_time;
    char row_iface[OWT_CANLOG_IFNAMSIZ];
};

/* One signal value as text: the VAL_ label, an exact 64-bit integer, or a %g double. */
static void print_value(FILE *f, const struct owt_dbc_signal *s, uint64_t raw)
{
    const char *label = owt_dbc_choice(s, raw);
    if (label) {
        fprintf(f, "%s", label);
        return;
    }
    if (s->valtype == OWT_DBC_INTEGER && s->factor == 1.0 && s->offset == 0.0) {
        if (s->is_signed)
            fprintf(f, "%" PRId64, owt_dbc_raw_signed(s, raw));
        else
            fprintf(f, "%" PRIu64, raw);
    } else {
        /* a float signal can carry NaN/Inf bits, and raw * factor + offset can overflow:
         * name the raw bits instead of printing nan/inf */
        double phys = owt_dbc_raw_to_phys(s, raw);
        if (isfinite(phys))
            fprintf(f, "%.10g", phys);
        else
            fprintf(f, "not finite (raw 0x%" PRIX64 ")", raw);
    }
    if (s->unit[0])
        fprintf(f, " %s", s->unit);
}

static void csv_field(const char *s)
{
    if (strpbrk(s, ",\"\n\r")) {
        putchar('"');
        for (; *s; s++) {
            if (*s == '"')
                putchar('"');
            putchar(*s);
        }
        putchar('"');
    } else {
        fputs(s, stdout);
    }
}

static void print_time(const struct owt_canlog_rec *r, int has_time)
{
    if (!has_time)
        return;
    int64_t t = r->f.t_ns;
    const char *sign = t < 0 ? "-" : "";
    uint64_t a = t < 0 ? (uint64_t)(-(t + 1)) + 1 : (uint64_t)t;
    printf("%s%" PRIu64 ".%06" PRIu64, sign, a / 1000000000u, (a % 1000000000u) / 1000u);
}

static double value_of(const struct dec *c, const struct owt_dbc_signal *s, uint64_t raw)
{
    if (c->raw)
        return s->is_signed ? (double)owt_dbc_raw_signed(s, raw) : (double)raw;
    return owt_dbc_raw_to_phys(s, raw);
}

static void wide_flush(struct dec *c)
{
    if (!c->row_open)
        return;
    struct owt_canlog_rec r;
    r.f.t_ns = c->row_t_ns;
    print_time(&r, c->row_has_time);
    putchar(',');
    csv_field(c->row_iface);
    for (size_t k = 0; k < c->n_cols; k++) {
        putchar(',');
        if (c->col_set[k] && isfinite(c->col_val[k]))
            printf("%.10g", c->col_val[k]);
        c->col_set[k] = 0;
    }
    putchar('\n');
    c->row_open = 0;
}

static int wide_setup(struct dec *c)
{
    size_t n = 0;
    for (size_t i = 0; i < owt_dbc_n_messages(c->db); i++)
        n += owt_dbc_message_at(c->db, i)->n_signals;
    c->n_cols = n;
    c->col_sig = calloc(n ? n : 1, sizeof(const struct owt_dbc_signal *));
    c->col_val = calloc(n ? n : 1, sizeof *c->col_val);
    c->col_set = calloc(n ? n : 1, 1);
    if (!c->col_sig || !c->col_val || !c->col_set)
        return -ENOMEM;
    fputs("time_s,interface", stdout);
    size_t k = 0;
    for (size_t i = 0; i < owt_dbc_n_messages(c->db); i++) {
        const struct owt_dbc_message *m = owt_dbc_message_at(c->db, i);
        for (size_t j = 0; j < m->n_signals; j++) {
            c->col_sig[k++] = &m->signals[j];
            putchar(',');
            char name[600];
            snprintf(name, sizeof name, "%s.%s", m->name, m->signals[j].name);
            csv_field(name);
        }
    }
    putchar('\n');
    return 0;
}

static size_t col_index(const struct dec *c, const struct owt_dbc_signal *s)
{
    for (size_t k = 0; k < c->n_cols; k++)
        if (c->col_sig[k] == s)
            return k;
    return c->n_cols;
}

/* One frame of the input. echo: the line (text mode). */
static void decode_frame(struct dec *c, const struct owt_canlog_rec *r, int has_time,
                         const char *line, size_t n, int classic_overlong)
{
    const struct owt_dbc_message *m =
        (r->f.id & (FRAME_ERR | FRAME_RTR)) ? NULL : owt_dbc_find_id(c->db, r->f.id);
    if (c->mode == MODE_TEXT)
        fwrite(line, 1, n, stdout);
    if (!m) {
        if (c->mode == MODE_TEXT)
            putchar('\n');
        return;
    }
    const char *why = NULL;
    char whybuf[96];
    if (classic_overlong) {
        why = "classic CAN carries at most 8 bytes";
    } else if (r->f.len < m->size_B) {
        snprintf(whybuf, sizeof whybuf, "%u instead of %u bytes", r->f.len, m->size_B);
        why = whybuf;
    }
    if (why) {
        if (c->mode == MODE_TEXT)
            printf(" :: %s: wrong data size: %s\n", m->name, why);
        return;
    }
    if (c->mode == MODE_WIDE) {
        if (c->row_open && (r->f.t_ns != c->row_t_ns || strcmp(r->iface, c->row_iface) ||
                            !has_time || !c->row_has_time))
            wide_flush(c);
        c->row_open = 1;
        c->row_has_time = has_time;
        c->row_t_ns = r->f.t_ns;
        snprintf(c->row_iface, sizeof c->row_iface, "%s", r->iface);
    }
    if (c->mode == MODE_TEXT)
        printf(" :: %s(", m->name);
    int first = 1;
    for (size_t k = 0; k < m->n_signals; k++) {
        const struct owt_dbc_signal *s = &m->signals[k];
        uint64_t raw;
        if (owt_dbc_get_raw(s, r->f.data, r->f.len, &raw) ||
            !owt_dbc_signal_active(m, s, r->f.data, r->f.len))
            continue;
        if (c->mode == MODE_TEXT) {
            printf("%s%s: ", first ? "" : ", ", s->name);
            if (c->raw)
                printf("%" PRIu64, raw);
            else
                print_value(stdout, s, raw);
        } else if (c->mode == MODE_CSV) {
            double v = value_of(c, s, raw);
            print_time(r, has_time);
            putchar(',');
            csv_field(r->iface);
            if (r->f.id & FRAME_EFF)
                printf(",0x%08" PRIX32 ",", r->f.id & FRAME_EFF_MASK);
            else
                printf(",0x%03" PRIX32 ",", r->f.id & FRAME_SFF_MASK);
            csv_field(m->name);
            putchar(',');
            csv_field(s->name);
            putchar(',');
            if (isfinite(v))
                printf("%.10g", v);
            putchar(',');
            csv_field(c->raw ? "" : s->unit);
            putchar('\n');
        } else {
            size_t ci = col_index(c, s);
            if (ci < c->n_cols) {
                c->col_val[ci] = value_of(c, s, raw);
                c->col_set[ci] = 1;
            }
        }
        first = 0;
    }
    if (c->mode == MODE_TEXT)
        printf(")\n");
}

/* can-utils cuts classic data after 8 bytes without a word; count the digits of the data
 * field of a log line (up to a space or the _N raw-DLC suffix) to say so instead. */
static int classic_overlong(const struct owt_canlog_rec *r, const char *line, size_t n)
{
    if (r->f.flags & FRAME_FD || r->f.id & FRAME_RTR)
        return 0;
    const char *hash = memchr(line, '#', n);
    if (!hash)
        return 0;
    size_t digits = 0;
    for (const char *p = hash + 1; p < line + n && *p != ' ' && *p != '\t' && *p != '_'; p++)
        digits += (*p != '.');
    return digits > 16;
}

static int bad_line(struct dec *c, int lineno, const char *why, const char *line, size_t n)
{
    if (c->lenient) {
        c->n_bad++;
        if (c->mode == MODE_TEXT) {
            fwrite(line, 1, n, stdout);
            putchar('\n');
        }
        return 0;
    }
    fflush(stdout);
    fprintf(stderr, "%s:%d: %s\n", c->name, lineno, why);
    return 2;
}

/* text mode passes a line that is no frame through */
static void echo_line(const struct dec *c, const char *line, size_t n)
{
    if (c->mode == MODE_TEXT) {
        fwrite(line, 1, n, stdout);
        putchar('\n');
    }
}

/* One line of an ASC (asc) or candump log into r: 1 a frame (has_time: it carries a
 * timestamp), 0 not a frame, negative malformed (why). */
static int parse_log_line(struct owt_asc_state *st, int asc, const char *buf, size_t n,
                          struct owt_canlog_rec *r, int *has_time, char *why, size_t why_size)
{
    int k;
    *has_time = 1;
    if (asc) {
        k = owt_asc_parse_line(st, buf, n, r, why, why_size);
        return k == 2 ? 0 : k;
    }
    k = owt_candump_parse_line(buf, n, r, why, why_size);
    if (k < 0 && !memchr(buf, '#', n))
        k = 0; /* "(t) vcan0 ERROR": no frame text at all; passed through (as cantools) */
    if (k == 0) {
        char why2[160];
        k = owt_candump_console_parse_line(buf, n, r, why2, sizeof why2);
        if (k < 0)
            snprintf(why, why_size, "%s", why2);
        *has_time = k == 1 && strchr(buf, '(') != NULL && strchr(buf, '(') < strchr(buf, ')');
    }
    return k;
}

/* every line of f decoded (asc: an ASC log, else candump until the first non-empty line
 * says otherwise, asc_known 0): 0, 1 a read error, or bad_line's status */
static int decode_stream(struct dec *c, FILE *f, int asc, int asc_known)
{
    struct owt_asc_state st;
    owt_asc_state_init(&st);
    static char buf[OWT_CANLOG_LINE_MAX + 2];
    int in_long = 0, lineno = 0, rc;
    while (fgets(buf, sizeof buf, f)) {
        size_t n = strlen(buf);
        int nl = n && buf[n - 1] == '\n';
        if (nl)
            buf[--n] = 0;
        if (n && buf[n - 1] == '\r')
            buf[--n] = 0;
        if (!in_long)
            lineno++;
        if (!nl && n == sizeof buf - 1) { /* over-long line: no frame line; echoed in pieces */
            if (c->mode == MODE_TEXT)
                fwrite(buf, 1, n, stdout);
            in_long = 1;
            continue;
        }
        if (in_long) {
            echo_line(c, buf, n);
            in_long = 0;
            continue;
        }
        if (!asc_known) { /* the first non-empty line tells ASC from candump */
            const char *p = buf;
            while (*p == ' ' || *p == '\t')
                p++;
            if (*p) {
                asc = !strncmp(p, "date ", 5) || !strncmp(p, "base ", 5);
                asc_known = 1;
            }
        }
        struct owt_canlog_rec r;
        char why[160];
        int has_time;
        int k = parse_log_line(&st, asc, buf, n, &r, &has_time, why, sizeof why);
        if (k < 0) {
            if ((rc = bad_line(c, lineno, why, buf, n)))
                return rc;
            continue;
        }
        if (k == 0 || (r.f.id & FRAME_ERR)) { /* not a frame: text mode passes it through */
            echo_line(c, buf, n);
            continue;
        }
        decode_frame(c, &r, has_time, buf, n, !asc && classic_overlong(&r, buf, n));
    }
    if (c->mode == MODE_WIDE)
        wide_flush(c);
    return ferror(f) ? 1 : 0;
}

/* the options into c, *dbc and *log: 0, or the exit status 2 */
static int decode_args(int argc, char **argv, struct dec *c, const char **dbc, const char **log)
{
    for (int i = 2; i < argc; i++) {
        const char *o = argv[i];
        if (!strcmp(o, "--csv"))
            c->mode = MODE_CSV;
        else if (!strcmp(o, "--wide"))
            c->mode = MODE_WIDE;
        else if (!strcmp(o, "--raw"))
            c->raw = 1;
        else if (!strcmp(o, "--lenient"))
            c->lenient = 1;
        else if (o[0] == '-' && o[1]) {
            fprintf(stderr, "owt-hil dbc decode: unknown option %s\n", o);
            return 2;
        } else if (!*dbc)
            *dbc = o;
        else if (!*log)
            *log = o;
        else {
            fprintf(stderr, "owt-hil dbc decode: more than one LOG\n");
            return 2;
        }
    }
    if (!*dbc) {
        fprintf(stderr, "owt-hil dbc decode: usage: dbc decode DBC [LOG|-] [--csv|--wide] [--raw] "
                        "[--lenient]\n");
        return 2;
    }
    return 0;
}

int cmd_dbc_decode(int argc, char **argv);
int cmd_dbc_decode(int argc, char **argv)
{
    struct dec c;
    memset(&c, 0, sizeof c);
    const char *dbc = NULL, *log = NULL;
    if (decode_args(argc, argv, &c, &dbc, &log))
        return 2;
    struct owt_dbc *db = NULL;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    if (owt_dbc_load(dbc, &db, &d)) {
        char buf[1100];
        fprintf(stderr, "%s\n", owt_diag_format(&d, buf, sizeof buf));
        return 2;
    }
    c.db = db;
    c.name = log && strcmp(log, "-") ? log : "<stdin>";
    FILE *f = stdin;
    if (log && strcmp(log, "-")) {
        f = fopen(log, "rb");
        if (!f) {
            fprintf(stderr, "%s: cannot open: %s\n", log, strerror(errno));
            owt_dbc_free(&db);
            return 2;
        }
    }
    setvbuf(stdout, NULL, _IOLBF, 0); /* a live pipe shows each frame as it comes */
    int rc = 0;
    if (c.mode == MODE_CSV)
        fputs("time_s,interface,id,message,signal,value,unit\n", stdout);
    else if (c.mode == MODE_WIDE && (rc = wide_setup(&c)) < 0) {
        fprintf(stderr, "owt-hil dbc decode: out of memory\n");
        rc = 1;
    }
    if (!rc) {
        size_t ln = log ? strlen(log) : 0;
        int asc = ln > 4 && !strcasecmp(log + ln - 4, ".asc");
        rc = decode_stream(&c, f, asc, asc);
    }
    if (f != stdin)
        fclose(f);
    if (c.n_bad)
        fprintf(stderr, "owt-hil dbc decode: %zu malformed line(s) skipped (--lenient)\n", c.n_bad);
    free(c.col_sig);
    free(c.col_val);
    free(c.col_set);
    owt_dbc_free(&db);
    if (fflush(stdout) != 0 && !rc)
        rc = 1;
    return rc;
}
