/* cmd_dbc.c: `owt-hil dbc show FILE` (the CAN matrix as a table) and
 * `owt-hil dbc decode FILE [LOG]` (a candump log, or stdin, decoded to physical values, one
 * line per frame, like `cantools decode --single-line`; lines that are not frames or whose
 * id is not in the DBC are passed through unchanged). Bad DBC: "file:line: reason", exit 2. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "owt/canlog.h"
#include "owt/dbc.h"
#include "owt/paths.h"
#include "owt/err.h"
#include "owt/frame.h"

const char cmd_dbc_summary[] = "show a DBC file as a table, or decode a candump log with it";

static void usage(FILE *f)
{
    fprintf(f, "usage: owt-hil dbc show [FILE]          (default: can/owt.dbc, see owt/paths.h)\n"
               "       owt-hil dbc decode FILE [LOG]   (LOG: candump -l file; default stdin)\n");
}

static int load(const char *path, struct owt_dbc **db)
{
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_dbc_load(path, db, &d);
    if (rc) {
        char buf[1100];
        fprintf(stderr, "%s\n", owt_diag_format(&d, buf, sizeof buf));
        return 2;
    }
    return 0;
}

static void print_id(FILE *f, uint32_t id)
{
    if (id & FRAME_EFF)
        fprintf(f, "0x%08" PRIX32 "x", id & FRAME_EFF_MASK);
    else
        fprintf(f, "0x%03" PRIX32, id);
}

static int show(const char *path)
{
    struct owt_dbc *db = NULL;
    if (load(path, &db))
        return 2;
    printf("%s: %zu messages\n", path, owt_dbc_n_messages(db));
    for (size_t i = 0; i < owt_dbc_n_messages(db); i++) {
        const struct owt_dbc_message *m = owt_dbc_message_at(db, i);
        printf("\n");
        print_id(stdout, m->id);
        printf("  %-24s dlc %-2u %s%s  cycle ", m->name, m->size_B, m->is_fd ? "FD" : "classic",
               m->brs ? "+BRS" : "");
        if (m->cycle_time_ms)
            printf("%d ms", m->cycle_time_ms);
        else
            printf("-");
        printf("  tx %s\n", m->transmitter[0] ? m->transmitter : "-");
        if (!m->n_signals)
            continue;
        printf("    %-28s %5s %3s %-8s %-4s %12s %12s %14s %14s  %s\n", "signal", "start", "len",
               "order", "sign", "factor", "offset", "min", "max", "unit");
        for (size_t k = 0; k < m->n_signals; k++) {
            const struct owt_dbc_signal *s = &m->signals[k];
            char mux[32] = "";
            if (s->is_mux_switch && !s->is_muxed)
                snprintf(mux, sizeof mux, " [mux]");
            else if (s->is_muxed && s->n_mux_ranges)
                snprintf(mux, sizeof mux, " [m%" PRIu64 "%s]", s->mux_ranges[0].lo,
                         s->n_mux_ranges > 1 || s->mux_ranges[0].hi != s->mux_ranges[0].lo ? "+" : "");
            const char *sign = s->valtype == OWT_DBC_FLOAT32 ? "f32"
                             : s->valtype == OWT_DBC_FLOAT64 ? "f64"
                             : s->is_signed ? "s" : "u";
            printf("    %-28s %5u %3u %-8s %-4s %12.6g %12.6g %14.6g %14.6g%s%s%s\n", s->name,
                   s->start_bit, s->length_bit, s->order == OWT_DBC_INTEL ? "intel" : "motorola",
                   sign, s->factor, s->offset, s->min, s->max, s->unit[0] || mux[0] ? "  " : "",
                   s->unit, mux);
        }
    }
    owt_dbc_free(&db);
    return 0;
}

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

static void decode_line(const struct owt_dbc *db, const char *line, size_t n)
{
    struct owt_canlog_rec rec;
    char why[128];
    fwrite(line, 1, n, stdout);
    if (owt_candump_parse_line(line, n, &rec, why, sizeof why) != 1 || (rec.f.id & FRAME_ERR)) {
        fputc('\n', stdout);
        return;
    }
    const struct owt_dbc_message *m = owt_dbc_find_id(db, rec.f.id);
    if (!m || (rec.f.id & FRAME_RTR)) {
        fputc('\n', stdout);
        return;
    }
    /* can-utils silently cuts classic data after 8 bytes; say so instead of decoding it */
    const char *hash = memchr(line, '#', n);
    size_t digits = 0;
    for (const char *p = hash ? hash + 1 : line + n; p < line + n && *p != ' ' && *p != '\t'; p++)
        digits += (*p != '.' && *p != '#');
    if (!(rec.f.flags & FRAME_FD) && digits > 16 && !(rec.f.id & FRAME_RTR)) {
        printf(" :: %s: wrong data size: %zu bytes (classic CAN carries at most 8)\n", m->name,
               digits / 2);
        return;
    }
    if (rec.f.len < m->size_B) {
        printf(" :: %s: wrong data size: %u instead of %u bytes\n", m->name, rec.f.len, m->size_B);
        return;
    }
    printf(" :: %s(", m->name);
    int first = 1;
    for (size_t k = 0; k < m->n_signals; k++) {
        const struct owt_dbc_signal *s = &m->signals[k];
        uint64_t raw;
        if (owt_dbc_get_raw(s, rec.f.data, rec.f.len, &raw) || !owt_dbc_signal_active(m, s, rec.f.data, rec.f.len))
            continue;
        printf("%s%s: ", first ? "" : ", ", s->name);
        print_value(stdout, s, raw);
        first = 0;
    }
    printf(")\n");
}

static int decode(const char *dbc, const char *log)
{
    struct owt_dbc *db = NULL;
    if (load(dbc, &db))
        return 2;
    FILE *f = stdin;
    if (log && strcmp(log, "-")) {
        f = fopen(log, "rb");
        if (!f) {
            fprintf(stderr, "%s: cannot open: %s\n", log, strerror(errno));
            owt_dbc_free(&db);
            return 2;
        }
    }
    static char buf[OWT_CANLOG_LINE_MAX + 2];
    int in_long = 0; /* inside an over-long line: its later pieces are no frame lines either */
    while (fgets(buf, sizeof buf, f)) {
        size_t n = strlen(buf);
        int nl = n && buf[n - 1] == '\n';
        if (nl)
            buf[--n] = 0;
        if (n && buf[n - 1] == '\r')
            buf[--n] = 0;
        if (!nl && n == sizeof buf - 1) {
            /* over-long line: echo it in pieces, it is no frame line */
            fwrite(buf, 1, n, stdout);
            in_long = 1;
            continue;
        }
        if (in_long) {
            fwrite(buf, 1, n, stdout);
            fputc('\n', stdout);
            in_long = 0;
            continue;
        }
        decode_line(db, buf, n);
    }
    int rc = ferror(f) ? 1 : 0;
    if (f != stdin)
        fclose(f);
    owt_dbc_free(&db);
    if (fflush(stdout) != 0)
        rc = 1;
    return rc;
}

int cmd_dbc(int argc, char **argv);
int cmd_dbc(int argc, char **argv)
{
    if (argc >= 2 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help"))) {
        usage(stdout);
        return 0;
    }
    if (argc == 2 && !strcmp(argv[1], "show")) { /* the default matrix (owt/paths.h) */
        static char def[4096];
        owt_data_find("can/owt.dbc", def, sizeof def);
        return show(def);
    }
    if (argc == 3 && !strcmp(argv[1], "show"))
        return show(argv[2]);
    if ((argc == 3 || argc == 4) && !strcmp(argv[1], "decode"))
        return decode(argv[2], argc == 4 ? argv[3] : NULL);
    usage(stderr);
    return 2;
}
