/* cmd_dbc.c: `owt-hil dbc show [FILE] [--json]` (the CAN matrix as a table or JSON: value
 * tables, comments, receivers, multiplexing), `owt-hil dbc encode` (physical values -> a
 * cansend-ready frame, E2E counter and CRC filled) and the dispatch to `dbc decode`
 * (dbc_decode.c). Bad DBC: "file:line: reason", exit 2. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "owt/canlog.h"
#include "owt/dbc.h"
#include "owt/e2e.h"
#include "owt/paths.h"
#include "owt/err.h"
#include "owt/frame.h"

const char cmd_dbc_summary[] = "show a DBC file as a table, or decode a candump log with it";

static void usage(FILE *f)
{
    fprintf(f,
            "usage: owt-hil dbc show [FILE] [--json]\n"
            "         the matrix as a table (value tables, comments, receivers, multiplexers)\n"
            "         or as JSON; FILE defaults to can/owt.dbc (installed or in the tree)\n"
            "       owt-hil dbc decode FILE [LOG|-] [--csv | --wide] [--raw] [--lenient]\n"
            "         decode a log (default stdin) read in any candump format (-l/-L log lines,\n"
            "         the console output with or without -t, the _N raw-DLC suffix) or Vector\n"
            "         ASC; line-buffered. Default: each line echoed with ' :: Msg(sig: value\n"
            "         unit, ...)'; --csv: time_s,interface,id,message,signal,value,unit, one row\n"
            "         per signal; --wide: one row per time stamp, a column per signal (empty\n"
            "         where the signal was not received at that time); --raw: raw integers.\n"
            "         A malformed frame line is an error (file:line, exit 2); --lenient skips\n"
            "         and counts it.\n"
            "       owt-hil dbc encode FILE MESSAGE SIGNAL=VALUE...\n"
            "         a cansend-ready frame (ID#DATA, CAN FD ID##FDATA); values physical or a\n"
            "         value-table label, others raw 0; the E2E counter (given or 0) and CRC\n"
            "         are filled when the message has <Msg>_Counter and <Msg>_CRC\n");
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

/* Receivers, comment, value table and multiplexer of one signal, indented under its row. */
static void show_signal_details(const struct owt_dbc_message *m, const struct owt_dbc_signal *s)
{
    if (s->receivers && s->receivers[0] && strcmp(s->receivers, "Vector__XXX"))
        printf("        receivers: %s\n", s->receivers);
    if (s->comment && s->comment[0])
        printf("        comment: \"%s\"\n", s->comment);
    if (s->n_choices) {
        printf("        values:");
        for (size_t c = 0; c < s->n_choices; c++)
            printf("%s %" PRId64 " \"%s\"", c ? "," : "", s->choices[c].value, s->choices[c].label);
        printf("\n");
    }
    if (s->mux_parent >= 0 && (size_t)s->mux_parent < m->n_signals) {
        printf("        multiplexed by: %s =", m->signals[s->mux_parent].name);
        for (size_t r = 0; r < s->n_mux_ranges; r++) {
            if (s->mux_ranges[r].lo == s->mux_ranges[r].hi)
                printf("%s %" PRIu64, r ? "," : "", s->mux_ranges[r].lo);
            else
                printf("%s %" PRIu64 "..%" PRIu64, r ? "," : "", s->mux_ranges[r].lo,
                       s->mux_ranges[r].hi);
        }
        printf("\n");
    }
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
        if (m->comment && m->comment[0])
            printf("    comment: \"%s\"\n", m->comment);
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
                         s->n_mux_ranges > 1 || s->mux_ranges[0].hi != s->mux_ranges[0].lo ? "+"
                                                                                           : "");
            const char *sign = s->valtype == OWT_DBC_FLOAT32   ? "f32"
                               : s->valtype == OWT_DBC_FLOAT64 ? "f64"
                               : s->is_signed                  ? "s"
                                                               : "u";
            printf("    %-28s %5u %3u %-8s %-4s %12.6g %12.6g %14.6g %14.6g%s%s%s\n", s->name,
                   s->start_bit, s->length_bit, s->order == OWT_DBC_INTEL ? "intel" : "motorola",
                   sign, s->factor, s->offset, s->min, s->max, s->unit[0] || mux[0] ? "  " : "",
                   s->unit, mux);
            show_signal_details(m, s);
        }
    }
    owt_dbc_free(&db);
    return 0;
}

/* A JSON string: quotes, backslashes and control bytes escaped; bytes >= 0x80 (latin-1 in
 * many DBC files) written as \u00XX so the output is always valid UTF-8. */
static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; p++) {
        if (*p == '"' || *p == '\\')
            fprintf(f, "\\%c", *p);
        else if (*p < 0x20 || *p >= 0x80)
            fprintf(f, "\\u%04x", *p);
        else
            fputc(*p, f);
    }
    fputc('"', f);
}

static void json_num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.17g", v);
    else
        fputs("null", f);
}

static int show_json(const char *path)
{
    struct owt_dbc *db = NULL;
    if (load(path, &db))
        return 2;
    FILE *f = stdout;
    fputs("{\"file\": ", f);
    json_str(f, path);
    fputs(", \"comment\": ", f);
    json_str(f, owt_dbc_comment(db));
    fputs(", \"messages\": [", f);
    for (size_t i = 0; i < owt_dbc_n_messages(db); i++) {
        const struct owt_dbc_message *m = owt_dbc_message_at(db, i);
        fprintf(f, "%s\n {\"name\": ", i ? "," : "");
        json_str(f, m->name);
        fprintf(f,
                ", \"id\": %" PRIu32 ", \"extended\": %s, \"size_B\": %u, \"fd\": %s, "
                "\"brs\": %s, \"cycle_time_ms\": %d, \"transmitter\": ",
                m->id & FRAME_EFF_MASK, (m->id & FRAME_EFF) ? "true" : "false", m->size_B,
                m->is_fd ? "true" : "false", m->brs ? "true" : "false", m->cycle_time_ms);
        json_str(f, m->transmitter);
        fputs(", \"comment\": ", f);
        json_str(f, m->comment);
        fputs(", \"signals\": [", f);
        for (size_t k = 0; k < m->n_signals; k++) {
            const struct owt_dbc_signal *s = &m->signals[k];
            fprintf(f, "%s\n  {\"name\": ", k ? "," : "");
            json_str(f, s->name);
            fprintf(f,
                    ", \"start_bit\": %u, \"length_bit\": %u, \"byte_order\": \"%s\", "
                    "\"signed\": %s, \"type\": \"%s\", \"factor\": ",
                    s->start_bit, s->length_bit,
                    s->order == OWT_DBC_INTEL ? "little_endian" : "big_endian",
                    s->is_signed ? "true" : "false",
                    s->valtype == OWT_DBC_FLOAT32   ? "float32"
                    : s->valtype == OWT_DBC_FLOAT64 ? "float64"
                                                    : "integer");
            json_num(f, s->factor);
            fputs(", \"offset\": ", f);
            json_num(f, s->offset);
            fputs(", \"minimum\": ", f);
            json_num(f, s->min);
            fputs(", \"maximum\": ", f);
            json_num(f, s->max);
            fputs(", \"unit\": ", f);
            json_str(f, s->unit);
            fputs(", \"comment\": ", f);
            json_str(f, s->comment);
            fputs(", \"receivers\": ", f);
            json_str(f, s->receivers);
            fprintf(f, ", \"is_multiplexer\": %s, \"multiplexer\": ",
                    s->is_mux_switch ? "true" : "false");
            if (s->mux_parent >= 0 && (size_t)s->mux_parent < m->n_signals)
                json_str(f, m->signals[s->mux_parent].name);
            else
                fputs("null", f);
            fputs(", \"multiplexer_values\": [", f);
            for (size_t r = 0; r < s->n_mux_ranges; r++)
                fprintf(f, "%s[%" PRIu64 ", %" PRIu64 "]", r ? ", " : "", s->mux_ranges[r].lo,
                        s->mux_ranges[r].hi);
            fputs("], \"choices\": {", f);
            for (size_t c = 0; c < s->n_choices; c++) {
                fprintf(f, "%s\"%" PRId64 "\": ", c ? ", " : "", s->choices[c].value);
                json_str(f, s->choices[c].label);
            }
            fputs("}}", f);
        }
        fputs("]}", f);
    }
    fputs("\n]}\n", f);
    owt_dbc_free(&db);
    return fflush(stdout) ? 1 : 0;
}

/* `dbc encode DBC MESSAGE SIGNAL=VALUE...`: a cansend-ready frame on stdout. Values are
 * physical (or a VAL_ label); signals not given are raw 0; multiplexers are set first. When
 * the message carries the project's E2E (<Msg>_Counter, <Msg>_CRC) the counter is the value
 * given for it (default 0) and the CRC is computed. Exit 2 on an unknown message or signal,
 * a value that is not a number or label, or a signal its multiplexer does not select. */
static int encode(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "owt-hil dbc encode: usage: dbc encode DBC MESSAGE SIGNAL=VALUE...\n");
        return 2;
    }
    struct owt_dbc *db = NULL;
    if (load(argv[2], &db))
        return 2;
    int rc = 2;
    const struct owt_dbc_message *m = owt_dbc_find_message(db, argv[3]);
    if (!m) {
        fprintf(stderr, "owt-hil dbc encode: no message '%s' in %s\n", argv[3], argv[2]);
        goto out;
    }
    struct frame fr;
    memset(&fr, 0, sizeof fr);
    fr.id = m->id;
    fr.len = m->size_B;
    fr.flags = m->is_fd ? (uint8_t)(FRAME_FD | (m->brs ? FRAME_BRS : 0)) : 0;
    struct owt_e2e_layout lo;
    int e2e = owt_e2e_layout(m, &lo) == 0;
    uint8_t counter = 0;
    /* two passes: multiplexer switches first, then the rest */
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 4; i < argc; i++) {
            const char *eq = strchr(argv[i], '=');
            char name[256];
            size_t nl = eq ? (size_t)(eq - argv[i]) : 0;
            if (!eq || nl == 0 || nl >= sizeof name) {
                fprintf(stderr, "owt-hil dbc encode: '%s' is not SIGNAL=VALUE\n", argv[i]);
                goto out;
            }
            memcpy(name, argv[i], nl);
            name[nl] = 0;
            const struct owt_dbc_signal *s = owt_dbc_find_signal(m, name);
            if (!s) {
                fprintf(stderr, "owt-hil dbc encode: message %s has no signal '%s'\n", m->name,
                        name);
                goto out;
            }
            if ((pass == 0) != (s->is_mux_switch != 0))
                continue;
            const char *val = eq + 1;
            char *end = NULL;
            double phys = strtod(val, &end);
            int is_label = 0;
            if (!*val || *end) { /* a VAL_ label? */
                for (size_t c = 0; c < s->n_choices && !is_label; c++)
                    if (!strcmp(s->choices[c].label, val)) {
                        uint64_t raw = (uint64_t)s->choices[c].value;
                        if (owt_dbc_put_raw(s, fr.data, fr.len, raw) == 0)
                            is_label = 1;
                    }
                if (!is_label) {
                    fprintf(stderr,
                            "owt-hil dbc encode: %s=%s: not a number nor a value of its table\n",
                            name, val);
                    goto out;
                }
            }
            if (pass == 1 && !owt_dbc_signal_active(m, s, fr.data, fr.len)) {
                fprintf(stderr,
                        "owt-hil dbc encode: %s is not selected by its multiplexer's value\n",
                        name);
                goto out;
            }
            if (e2e && s == lo.counter) {
                counter = (uint8_t)phys;
                continue;
            }
            if (e2e && s == lo.crc) {
                fprintf(stderr,
                        "owt-hil dbc encode: warning: %s is computed, the value given is ignored\n",
                        name);
                continue;
            }
            if (is_label)
                continue;
            int sat = 0;
            if (!isfinite(phys) || owt_dbc_encode(s, fr.data, fr.len, phys, &sat)) {
                fprintf(stderr,
                        "owt-hil dbc encode: %s=%s does not encode (not finite, or outside the "
                        "message)\n",
                        name, val);
                goto out;
            }
            if (sat)
                fprintf(stderr,
                        "owt-hil dbc encode: warning: %s=%s saturated to its range [%g|%g]\n", name,
                        val, s->min, s->max);
        }
    }
    if (e2e)
        owt_e2e_protect(&lo, fr.data, counter);
    char text[FRAME_TEXT_MAX];
    if (frame_format(text, sizeof text, &fr) < 0) {
        fprintf(stderr, "owt-hil dbc encode: frame could not be formatted\n");
        rc = 1;
        goto out;
    }
    printf("%s\n", text);
    rc = fflush(stdout) ? 1 : 0;
out:
    owt_dbc_free(&db);
    return rc;
}

int cmd_dbc_decode(int argc, char **argv); /* dbc_decode.c */

int cmd_dbc(int argc, char **argv);
int cmd_dbc(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    for (int i = 2; i < argc; i++)
        if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        }
    if (!strcmp(argv[1], "show")) {
        int json = 0;
        const char *file = NULL;
        for (int i = 2; i < argc; i++) {
            if (!strcmp(argv[i], "--json"))
                json = 1;
            else if (argv[i][0] == '-' || file) {
                fprintf(stderr, "owt-hil dbc show: unexpected argument '%s'\n", argv[i]);
                return 2;
            } else
                file = argv[i];
        }
        static char def[4096];
        if (!file) { /* the default matrix (owt/paths.h) */
            owt_data_find("can/owt.dbc", def, sizeof def);
            file = def;
        }
        return json ? show_json(file) : show(file);
    }
    if (!strcmp(argv[1], "decode"))
        return cmd_dbc_decode(argc, argv);
    if (!strcmp(argv[1], "encode"))
        return encode(argc, argv);
    usage(stderr);
    return 2;
}
