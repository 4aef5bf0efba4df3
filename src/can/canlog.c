/* canlog.c: candump log reader/writer and Vector ASC reader (contracts in canlog.h).
 *
 * Lines are split into at most MAX_TOK whitespace-separated tokens held as (pointer,
 * length) pairs, so parsing never copies or allocates; numbers are read digit by digit
 * with overflow checks (no sscanf, whose %s has no bound on the input side). */
#include "owt/canlog.h"

#include <errno.h>
#include <inttypes.h>
#include <limits.h>
#include <stdarg.h>
#include <strings.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <string.h>

#define MAX_TOK 96 /* an FD line: ~12 fields + 64 data bytes + trailing statistics */

struct span {
    const char *s;
    size_t n;
};

static size_t split(const char *line, size_t n, struct span *t, size_t max)
{
    size_t k = 0, i = 0;
    while (i < n && k < max) {
        while (i < n && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r' || line[i] == '\n'))
            i++;
        if (i >= n)
            break;
        size_t st = i;
        while (i < n && line[i] != ' ' && line[i] != '\t' && line[i] != '\r' && line[i] != '\n')
            i++;
        t[k].s = line + st;
        t[k].n = i - st;
        k++;
    }
    return k;
}

static int why_set(char *why, size_t whysz, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static int why_set(char *why, size_t whysz, const char *fmt, ...)
{
    if (why && whysz) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(why, whysz, fmt, ap);
        va_end(ap);
        /* echoed log text must not reach a terminal as control sequences */
        for (char *p = why; *p; p++)
            if ((unsigned char)*p < 0x20 || *p == 0x7f)
                *p = '?';
    }
    return OWT_E_PARSE;
}

static int span_is(struct span t, const char *w)
{
    size_t n = strlen(w);
    return t.n == n && !memcmp(t.s, w, n);
}

static int span_ieq(struct span t, const char *w)
{
    size_t n = strlen(w);
    if (t.n != n)
        return 0;
    for (size_t i = 0; i < n; i++) {
        char a = t.s[i], b = w[i];
        if (a >= 'A' && a <= 'Z')
            a = (char)(a - 'A' + 'a');
        if (b >= 'A' && b <= 'Z')
            b = (char)(b - 'A' + 'a');
        if (a != b)
            return 0;
    }
    return 1;
}

/* Unsigned decimal of the whole span, <= max. */
static int span_udec(struct span t, uint64_t max, uint64_t *v)
{
    uint64_t r = 0;
    if (!t.n)
        return OWT_E_PARSE;
    for (size_t i = 0; i < t.n; i++) {
        if (t.s[i] < '0' || t.s[i] > '9')
            return OWT_E_PARSE;
        unsigned d = (unsigned)(t.s[i] - '0');
        if (r > (max - d) / 10)
            return OWT_E_RANGE;
        r = r * 10 + d;
    }
    *v = r;
    return 0;
}

/* 1 when the span is one or more decimal digits (of any size) */
static int span_digits(struct span t)
{
    for (size_t i = 0; i < t.n; i++)
        if (t.s[i] < '0' || t.s[i] > '9')
            return 0;
    return t.n > 0;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

static int span_uhex(struct span t, uint64_t max, uint64_t *v)
{
    uint64_t r = 0;
    if (!t.n || t.n > 16)
        return OWT_E_PARSE;
    for (size_t i = 0; i < t.n; i++) {
        int h = hexval(t.s[i]);
        if (h < 0 || r > (max >> 4))
            return OWT_E_RANGE;
        r = (r << 4) | (unsigned)h;
    }
    if (r > max)
        return OWT_E_RANGE;
    *v = r;
    return 0;
}

/* "<sec>.<frac>" with 1..9 fraction digits (decimal fraction) -> ns. */
static int span_time_ns(struct span t, int64_t *ns, size_t *frac_digits)
{
    const char *dot = memchr(t.s, '.', t.n);
    if (!dot)
        return OWT_E_PARSE;
    struct span a = {t.s, (size_t)(dot - t.s)}, b = {dot + 1, t.n - a.n - 1};
    uint64_t sec, frac;
    if (b.n < 1 || b.n > 9 || span_udec(a, 9000000000ull, &sec) ||
        span_udec(b, 999999999ull, &frac))
        return OWT_E_PARSE;
    for (size_t i = b.n; i < 9; i++)
        frac *= 10;
    *ns = (int64_t)sec * 1000000000 + (int64_t)frac;
    if (frac_digits)
        *frac_digits = b.n;
    return 0;
}

/* ---- candump ---- */

/* Data bytes written in a frame token (after '#', or '##' and the flags nibble; '.'
 * separators and a classic frame's _N raw-DLC suffix not counted): frame_parse_n() takes
 * the first 64 of a CAN FD frame as can-utils does, a log reader refuses a longer one. */
static size_t data_bytes(struct span t)
{
    const char *h = memchr(t.s, '#', t.n);
    if (!h)
        return 0;
    size_t i = (size_t)(h - t.s) + 1, digits = 0;
    if (i < t.n && t.s[i] == '#')
        i += 2;
    for (; i < t.n && t.s[i] != '_'; i++)
        digits += t.s[i] != '.';
    return digits / 2;
}

int owt_candump_parse_line(const char *line, size_t n, struct owt_canlog_rec *rec, char *why,
                           size_t whysz)
{
    struct span t[5];
    /* canplayer: a line that does not start with '(' is a comment; one indented by blanks
     * is a frame line all the same (never skipped without a word) */
    size_t lead = 0;
    while (lead < n && (line[lead] == ' ' || line[lead] == '\t'))
        lead++;
    if (lead == n || line[lead] != '(')
        return 0;
    size_t k = split(line, n, t, 5);
    if (k < 3)
        return why_set(why, whysz, "expected '(time) interface frame'");
    if (t[0].n < 3 || t[0].s[t[0].n - 1] != ')')
        return why_set(why, whysz, "timestamp must be (seconds.fraction)");
    struct span ts = {t[0].s + 1, t[0].n - 2};
    int64_t ns;
    size_t digits;
    if (span_time_ns(ts, &ns, &digits))
        return why_set(why, whysz, "bad timestamp '%.*s'", (int)(t[0].n > 40 ? 40 : t[0].n),
                       t[0].s);
    if (digits != 6 && digits != 9)
        return why_set(why, whysz, "timestamp needs 6 or 9 decimal places (as canplayer)");
    if (t[1].n >= OWT_CANLOG_IFNAMSIZ)
        return why_set(why, whysz, "interface name longer than %d characters",
                       OWT_CANLOG_IFNAMSIZ - 1);
    for (size_t c = 0; c < t[1].n; c++)
        if ((unsigned char)t[1].s[c] < 0x21 || t[1].s[c] == 0x7F || t[1].s[c] == '/')
            return why_set(why, whysz, "interface name with a control character or '/'");
    memset(rec->iface, 0, sizeof rec->iface);
    memcpy(rec->iface, t[1].s, t[1].n);
    int kind = frame_parse_n(t[2].s, t[2].n, &rec->f);
    if (!kind)
        return why_set(why, whysz, "bad frame '%.*s'", (int)(t[2].n > 40 ? 40 : t[2].n), t[2].s);
    /* (a classic frame's extra bytes stay can-utils' truncation, which dbc decode reports
     * against the message's size, as cantools does) */
    size_t nb = kind == FRAME_KIND_FD ? data_bytes(t[2]) : 0;
    if (nb > FRAME_MAX_LEN)
        return why_set(why, whysz, "%zu data bytes: more than the %d of a CAN FD frame", nb,
                       FRAME_MAX_LEN);
    rec->f.t_ns = ns;
    rec->dir = 0;
    if (k >= 4 && t[3].n == 1 && (t[3].s[0] == 'T' || t[3].s[0] == 'R'))
        rec->dir = t[3].s[0];
    return 1;
}

int owt_candump_format_line(char *buf, size_t size, const struct frame *f, const char *iface,
                            char dir)
{
    char ft[FRAME_TEXT_MAX];
    frame_format(ft, sizeof ft, f);
    int64_t t = f->t_ns > 0 ? f->t_ns : 0;
    char d[3] = {0};
    if (dir == 'T' || dir == 'R') {
        d[0] = ' ';
        d[1] = dir;
    }
    int n = snprintf(buf, size, "(%010lld.%06lld) %s %s%s", (long long)(t / 1000000000),
                     (long long)(t % 1000000000 / 1000), iface, ft, d);
    if (n < 0)
        n = 0;
    if ((size_t)n >= size && size)
        buf[0] = 0;
    return n;
}

/* ---- ASC ---- */

void owt_asc_state_init(struct owt_asc_state *st)
{
    memset(st, 0, sizeof *st);
}

/* Days from 1970-01-01 to y-m-d (proleptic Gregorian; H. Hinnant's days_from_civil). */
static int64_t days_from_civil(int64_t y, unsigned m, unsigned d)
{
    y -= m <= 2;
    int64_t era = (y >= 0 ? y : y - 399) / 400;
    unsigned yoe = (unsigned)(y - era * 400);
    unsigned doy = (153 * (m + (m > 2 ? (unsigned)-3 : 9)) + 2) / 5 + d - 1;
    unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    return era * 146097 + (int64_t)doe - 719468;
}

static int month_of(struct span t)
{
    /* English and German names or abbreviations (asc2log reads de_DE when no am/pm) */
    static const char *const m3[12][3] = {
        {"jan", "jän", NULL}, {"feb", NULL, NULL},  {"mar", "mär", "mrz"}, {"apr", NULL, NULL},
        {"may", "mai", NULL}, {"jun", NULL, NULL},  {"jul", NULL, NULL},   {"aug", NULL, NULL},
        {"sep", NULL, NULL},  {"oct", "okt", NULL}, {"nov", NULL, NULL},   {"dec", "dez", NULL},
    };
    char low[8] = {0};
    size_t n = t.n < 4 ? t.n : 4; /* "mär" is 4 bytes in UTF-8 */
    for (size_t i = 0; i < n; i++)
        low[i] = (t.s[i] >= 'A' && t.s[i] <= 'Z') ? (char)(t.s[i] - 'A' + 'a') : t.s[i];
    for (int m = 0; m < 12; m++)
        for (int k = 0; k < 3 && m3[m][k]; k++) {
            size_t l = strlen(m3[m][k]);
            if (t.n >= l && !memcmp(low, m3[m][k], l))
                return m + 1;
        }
    return 0;
}

/* "date <weekday> <Mon> <dd> <hh:mm:ss[.mmm]> [am|pm] <yyyy>" -> ns since the epoch (UTC). */
static int asc_date(const struct span *t, size_t k, int64_t *ns)
{
    if (k < 6)
        return OWT_E_PARSE;
    int mon = month_of(t[2]);
    uint64_t day, year, hh, mm, ss, ms = 0;
    if (!mon || span_udec(t[3], 31, &day) || day < 1)
        return OWT_E_PARSE;
    struct span c = t[4];
    if (c.n < 8 || c.s[2] != ':' || c.s[5] != ':')
        return OWT_E_PARSE;
    struct span h = {c.s, 2}, mi = {c.s + 3, 2}, s = {c.s + 6, 2};
    if (span_udec(h, 23, &hh) || span_udec(mi, 59, &mm) || span_udec(s, 60, &ss))
        return OWT_E_PARSE;
    if (c.n > 8) {
        struct span f = {c.s + 9, c.n - 9};
        if (c.s[8] != '.' || f.n != 3 || span_udec(f, 999, &ms))
            return OWT_E_PARSE;
    }
    size_t yi = 5;
    if (span_ieq(t[5], "am") || span_ieq(t[5], "pm")) {
        if (hh < 1 || hh > 12)
            return OWT_E_PARSE;
        hh = hh % 12 + (span_ieq(t[5], "pm") ? 12 : 0);
        yi = 6;
    }
    /* int64 nanoseconds end in April 2262: later years would overflow */
    if (yi >= k || span_udec(t[yi], 2261, &year) || year < 1970)
        return OWT_E_RANGE;
    int64_t days = days_from_civil((int64_t)year, (unsigned)mon, (unsigned)day);
    *ns = ((days * 86400 + (int64_t)(hh * 3600 + mm * 60 + ss)) * 1000 + (int64_t)ms) * 1000000;
    return 0;
}

static void asc_iface(struct owt_canlog_rec *rec, uint64_t ch)
{
    memset(rec->iface, 0, sizeof rec->iface);
    if (ch >= 1 && ch <= 1000000)
        snprintf(rec->iface, sizeof rec->iface, "can%u", (unsigned)(ch - 1));
    else
        snprintf(rec->iface, sizeof rec->iface, "canX");
}

/* "123" / "1C4D80A7x" in the file's base. */
static int asc_id(struct span t, int dec, uint32_t *id)
{
    int ext = t.n > 1 && (t.s[t.n - 1] == 'x' || t.s[t.n - 1] == 'X');
    struct span v = {t.s, t.n - (size_t)ext};
    uint64_t x;
    if ((dec ? span_udec(v, FRAME_EFF_MASK, &x) : span_uhex(v, FRAME_EFF_MASK, &x)))
        return OWT_E_PARSE;
    if (!ext && x > FRAME_SFF_MASK)
        return OWT_E_RANGE;
    *id = (uint32_t)x | (ext ? FRAME_EFF : 0);
    return 0;
}

/* Frame time: date + offset (absolute) or previous + offset (relative); -1 when the sum
 * leaves int64 nanoseconds (year 2262), which a hostile file reaches in a few lines. */
static int asc_time(struct owt_asc_state *st, struct span t, int64_t *out)
{
    int64_t ns;
    if (span_time_ns(t, &ns, NULL))
        return OWT_E_PARSE;
    int64_t base = st->date_ns;
    if (st->relative && st->last_ns)
        base = st->last_ns;
    if (ns > INT64_MAX - base)
        return OWT_E_RANGE;
    if (st->relative)
        st->last_ns = base + ns;
    *out = base + ns;
    return 0;
}

static int is_timestamp(struct span t)
{
    int64_t ns;
    return span_time_ns(t, &ns, NULL) == 0;
}

static int asc_canfd(struct owt_asc_state *st, const struct span *t, size_t k,
                     struct owt_canlog_rec *rec, char *why, size_t whysz)
{
    /* t[0] time, t[1] CANFD, t[2] channel, t[3] dir, t[4] id, [t[5] name], brs esi dlc len */
    uint64_t ch, brs, esi, dlc, len, flags;
    if (k < 10)
        return why_set(why, whysz, "CANFD line too short");
    if (span_is(t[4], "ErrorFrame"))
        return 2; /* CAN FD error events are not converted (as asc2log) */
    if (span_udec(t[2], 1000000, &ch))
        return why_set(why, whysz, "bad channel");
    if (!(span_is(t[3], "Rx") || span_is(t[3], "Tx")))
        return why_set(why, whysz, "direction must be Rx or Tx");
    size_t i = 5;
    /* a symbolic name is present when the field after the id is not a 0/1 flag */
    if (!(t[5].n == 1 && (t[5].s[0] == '0' || t[5].s[0] == '1')))
        i = 6;
    if (i + 4 > k || span_uhex(t[i], 1, &brs) || span_uhex(t[i + 1], 1, &esi) ||
        span_uhex(t[i + 2], 15, &dlc) || span_udec(t[i + 3], 64, &len))
        return why_set(why, whysz, "CANFD: bad brs/esi/dlc/length fields");
    if (frame_fd_len((uint8_t)len) != len)
        return why_set(why, whysz, "CANFD: %u is not a CAN FD length", (unsigned)len);
    i += 4;
    if (i + len + 3 > k)
        return why_set(why, whysz, "CANFD: fewer data bytes than the length says");
    memset(&rec->f, 0, sizeof rec->f);
    if (asc_id(t[4], 0, &rec->f.id))
        return why_set(why, whysz, "bad CAN id '%.*s'", (int)(t[4].n > 20 ? 20 : t[4].n), t[4].s);
    for (size_t b = 0; b < len; b++) {
        uint64_t v;
        if (t[i + b].n != 2 || span_uhex(t[i + b], 255, &v))
            return why_set(why, whysz, "bad data byte");
        rec->f.data[b] = (uint8_t)v;
    }
    i += len;
    /* message duration, bit count, then the flags word */
    if (span_uhex(t[i + 2], 0xFFFFFFFFu, &flags))
        return why_set(why, whysz, "CANFD: bad flags word");
    if (flags & 0x1000u) {
        /* the DLC and the length are both written: a file where they disagree is not read
         * by picking one of them */
        if (frame_dlc2len((uint8_t)dlc) != len)
            return why_set(why, whysz, "CANFD: DLC %u does not give length %u", (unsigned)dlc,
                           (unsigned)len);
        rec->f.flags = FRAME_FD;
        if (flags & 0x2000u)
            rec->f.flags |= FRAME_BRS;
        if (flags & 0x4000u)
            rec->f.flags |= FRAME_ESI;
        rec->f.len = (uint8_t)len;
    } else {
        /* classic content in a CANFD record */
        if (len > 8)
            return why_set(why, whysz, "CANFD record without FDF has more than 8 bytes");
        rec->f.len = (uint8_t)len;
        if (flags & 0x10u) {
            rec->f.id |= FRAME_RTR;
            rec->f.len = (uint8_t)(dlc > 8 ? 8 : dlc);
            memset(rec->f.data, 0, sizeof rec->f.data);
        }
        if (rec->f.len == 8 && dlc > 8)
            rec->f.len8_dlc = (uint8_t)dlc;
    }
    (void)brs;
    (void)esi;
    if (asc_time(st, t[0], &rec->f.t_ns))
        return why_set(why, whysz, "bad timestamp (or later than the year 2262)");
    asc_iface(rec, ch);
    rec->dir = t[3].s[0] == 'R' ? 'R' : 'T';
    return 1;
}

int owt_asc_parse_line(struct owt_asc_state *st, const char *line, size_t n,
                       struct owt_canlog_rec *rec, char *why, size_t whysz)
{
    struct span t[MAX_TOK];
    size_t k = split(line, n, t, MAX_TOK);
    if (!k)
        return 0;
    if (span_is(t[0], "date")) {
        int64_t ns;
        if (asc_date(t, k, &ns))
            return why_set(why, whysz, "unreadable date header");
        if (!st->date_ns)
            st->date_ns = ns;
        return 0;
    }
    if (span_is(t[0], "base")) {
        if (k < 4 || !span_is(t[2], "timestamps"))
            return why_set(why, whysz, "expected 'base hex|dec timestamps absolute|relative'");
        st->base_dec = t[1].n && t[1].s[0] == 'd';
        if (!(span_is(t[1], "hex") || t[1].s[0] == 'd'))
            return why_set(why, whysz, "base must be hex or dec");
        if (!(span_is(t[3], "absolute") || span_is(t[3], "relative")))
            return why_set(why, whysz, "timestamps must be absolute or relative");
        st->relative = span_is(t[3], "relative");
        return 0;
    }
    if (!is_timestamp(t[0]))
        return 0; /* header, comment, Begin/End TriggerBlock, ... */
    if (k >= 2 && span_is(t[1], "CANFD"))
        return asc_canfd(st, t, k, rec, why, whysz);
    uint64_t ch;
    if (k >= 3 && span_digits(t[1]) && span_udec(t[1], 1000000, &ch))
        return why_set(why, whysz, "channel %.*s out of range 0..1000000",
                       (int)(t[1].n > 20 ? 20 : t[1].n), t[1].s);
    if (k < 3 || span_udec(t[1], 1000000, &ch))
        return 2; /* an event without a channel (Start of measurement, statistics, ...) */
    if (span_is(t[2], "ErrorFrame")) {
        memset(&rec->f, 0, sizeof rec->f);
        rec->f.id = FRAME_ERR | 0x80u; /* CAN_ERR_BUSERROR: all ASC tells is "error" */
        rec->f.len = 8;
        if (asc_time(st, t[0], &rec->f.t_ns))
            return why_set(why, whysz, "bad timestamp (or later than the year 2262)");
        asc_iface(rec, ch);
        rec->dir = 0;
        return 1;
    }
    if (k < 5 || !(span_is(t[3], "Rx") || span_is(t[3], "Tx")))
        return 2; /* other channel events (statistics, status) */
    memset(&rec->f, 0, sizeof rec->f);
    if (asc_id(t[2], st->base_dec, &rec->f.id))
        return why_set(why, whysz, "bad CAN id '%.*s'", (int)(t[2].n > 20 ? 20 : t[2].n), t[2].s);
    uint64_t dlc = 0;
    int have_dlc = k >= 6 && t[5].n <= 2 && span_uhex(t[5], 0x40, &dlc) == 0;
    if (span_is(t[4], "r")) {
        rec->f.id |= FRAME_RTR;
        if (have_dlc && dlc > 15)
            return why_set(why, whysz, "remote frame DLC above 15");
        rec->f.len = have_dlc ? (uint8_t)(dlc > 8 ? 8 : dlc) : 0;
        if (have_dlc && dlc > 8)
            rec->f.len8_dlc = (uint8_t)dlc;
    } else if (span_is(t[4], "d")) {
        if (!have_dlc)
            return why_set(why, whysz, "data frame without a DLC");
        /* a two-digit "DLC" is a byte count above 15 (python-can writes 64-byte frames
         * as "d 40"): only a legal CAN FD length, read as an FD frame without BRS */
        int fd = dlc > 15;
        if (fd && frame_fd_len((uint8_t)dlc) != dlc)
            return why_set(why, whysz, "length 0x%x is not a CAN FD length", (unsigned)dlc);
        size_t len = fd ? (size_t)dlc : dlc > 8 ? 8 : (size_t)dlc;
        if (6 + len > k)
            return why_set(why, whysz, "fewer data bytes than the DLC says");
        for (size_t b = 0; b < len; b++) {
            uint64_t v;
            struct span bt = t[6 + b];
            if (st->base_dec ? span_udec(bt, 255, &v) : (bt.n > 2 || span_uhex(bt, 255, &v)))
                return why_set(why, whysz, "bad data byte");
            rec->f.data[b] = (uint8_t)v;
        }
        rec->f.len = (uint8_t)len;
        if (fd)
            rec->f.flags = FRAME_FD;
        else if (dlc > 8)
            rec->f.len8_dlc = (uint8_t)dlc;
    } else {
        return why_set(why, whysz, "expected 'd' (data) or 'r' (remote)");
    }
    if (asc_time(st, t[0], &rec->f.t_ns))
        return why_set(why, whysz, "bad timestamp (or later than the year 2262)");
    asc_iface(rec, ch);
    rec->dir = t[3].s[0];
    return 1;
}

/* ---- reader ---- */

struct owt_canlog_reader {
    FILE *f;
    int own;
    enum owt_canlog_format fmt;
    int flags;
    int line;
    size_t n_bad, n_events;
    struct owt_asc_state asc;
    char name[512];
    char buf[OWT_CANLOG_LINE_MAX + 2];
};

int owt_canlog_open(const char *path, enum owt_canlog_format fmt, int flags,
                    struct owt_canlog_reader **out, struct owt_diag *d)
{
    *out = NULL;
    struct owt_canlog_reader *r = calloc(1, sizeof *r);
    if (!r)
        return owt_diag_set(d, OWT_E_NOMEM, path, 0, "out of memory");
    if (!strcmp(path, "-")) {
        r->f = stdin;
    } else {
        r->f = fopen(path, "rb");
        if (!r->f) {
            int e = -errno;
            free(r);
            return owt_diag_set(d, e, path, 0, "cannot open: %s", strerror(-e));
        }
        struct stat st;
        if (fstat(fileno(r->f), &st) == 0 && S_ISDIR(st.st_mode)) { /* not "read error" */
            fclose(r->f);
            free(r);
            return owt_diag_set(d, -EISDIR, path, 0, "is a directory");
        }
        r->own = 1;
    }
    if (fmt == OWT_CANLOG_AUTO) {
        size_t n = strlen(path);
        fmt = n >= 4 && !strcasecmp(path + n - 4, ".asc") ? OWT_CANLOG_ASC : OWT_CANLOG_CANDUMP;
    }
    r->fmt = fmt;
    r->flags = flags;
    owt_asc_state_init(&r->asc);
    snprintf(r->name, sizeof r->name, "%s", !strcmp(path, "-") ? "<stdin>" : path);
    *out = r;
    return 0;
}

enum { LINE_EOF = -1, LINE_TOO_LONG = -2 }; /* read_line's results besides a length */

/* Read one line into r->buf; returns its length, LINE_EOF, or LINE_TOO_LONG when longer
 * than the buffer. In lenient mode the rest of the line is consumed (reading goes on after it); in
 * strict mode reading stops there, so an endless line (/dev/zero, a pipe) ends too. */
static long read_line(struct owt_canlog_reader *r)
{
    size_t n = 0;
    int c;
    int too_long = 0;
    while ((c = getc(r->f)) != EOF) {
        if (c == '\n')
            break;
        if (n < OWT_CANLOG_LINE_MAX) {
            r->buf[n++] = (char)c;
        } else {
            too_long = 1;
            if (!(r->flags & OWT_CANLOG_LENIENT))
                break;
        }
    }
    if (c == EOF && n == 0 && !too_long)
        return LINE_EOF;
    r->buf[n] = 0;
    return too_long ? LINE_TOO_LONG : (long)n;
}

int owt_canlog_next(struct owt_canlog_reader *r, struct owt_canlog_rec *rec, struct owt_diag *d)
{
    char why[256];
    for (;;) {
        long n = read_line(r);
        if (n == LINE_EOF) {
            if (ferror(r->f))
                return owt_diag_set(d, -EIO, r->name, r->line, "read error");
            return 0;
        }
        if (r->line == INT_MAX)
            return owt_diag_set(d, OWT_E_PARSE, r->name, r->line, "more than %d lines",
                                INT_MAX - 1);
        r->line++;
        int rc;
        if (n == LINE_TOO_LONG) {
            snprintf(why, sizeof why, "line longer than %d bytes", OWT_CANLOG_LINE_MAX);
            rc = OWT_E_PARSE;
        } else if (memchr(r->buf, '\0', (size_t)n)) {
            snprintf(why, sizeof why, "NUL byte in line");
            rc = OWT_E_PARSE;
        } else if (r->fmt == OWT_CANLOG_ASC) {
            rc = owt_asc_parse_line(&r->asc, r->buf, (size_t)n, rec, why, sizeof why);
        } else {
            rc = owt_candump_parse_line(r->buf, (size_t)n, rec, why, sizeof why);
        }
        if (rc == 1) {
            rec->line = r->line;
            return 1;
        }
        if (rc == 2) {
            r->n_events++;
            continue;
        }
        if (rc == 0)
            continue;
        if (r->flags & OWT_CANLOG_LENIENT) {
            r->n_bad++;
            continue;
        }
        return owt_diag_set(d, rc, r->name, r->line, "%s", why);
    }
}

size_t owt_canlog_n_bad(const struct owt_canlog_reader *r)
{
    return r->n_bad;
}

size_t owt_canlog_n_skipped_events(const struct owt_canlog_reader *r)
{
    return r->n_events;
}

void owt_canlog_close(struct owt_canlog_reader **pr)
{
    if (!pr || !*pr)
        return;
    if ((*pr)->own)
        fclose((*pr)->f);
    free(*pr);
    *pr = NULL;
}

/* ---- writer ---- */

void owt_canlog_writer_init(struct owt_canlog_writer *w, FILE *f)
{
    w->f = f;
    w->n_frames = 0;
    w->err = 0;
}

int owt_canlog_write(struct owt_canlog_writer *w, const struct frame *fr, const char *iface,
                     char dir)
{
    char line[OWT_CANLOG_TEXT_MAX];
    int n = owt_candump_format_line(line, sizeof line - 1, fr, iface, dir);
    if (n < 0 || (size_t)n >= sizeof line - 1) {
        if (!w->err)
            w->err = -EINVAL;
        return -EINVAL;
    }
    line[n++] = '\n';
    if (fwrite(line, 1, (size_t)n, w->f) != (size_t)n) {
        int e = errno ? -errno : -EIO;
        if (!w->err)
            w->err = e;
        return e;
    }
    w->n_frames++;
    return 0;
}

void owt_asc_writer_init(struct owt_asc_writer *w, FILE *f)
{
    memset(w, 0, sizeof *w);
    w->f = f;
}

static int asc_put(struct owt_asc_writer *w, int n)
{
    if (n < 0 && !w->err)
        w->err = errno ? -errno : -EIO;
    return n < 0 ? w->err : 0;
}

static int asc_header(struct owt_asc_writer *w, int64_t t_ns)
{
    static const char *const wd[] = {"Thu", "Fri", "Sat", "Sun", "Mon", "Tue", "Wed"};
    static const char *const mo[] = {"Jan", "Feb", "Mar", "Apr", "May", "Jun",
                                     "Jul", "Aug", "Sep", "Oct", "Nov", "Dec"};
    int64_t s = t_ns >= 0 ? t_ns / 1000000000 : 0;
    w->date_ns = s * 1000000000;
    /* civil date from days since 1970-01-01 (Hinnant), no locale, no time zone */
    int64_t z = s / 86400 + 719468, era = z / 146097, doe = z - era * 146097;
    int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100), mp = (5 * doy + 2) / 153;
    int d = (int)(doy - (153 * mp + 2) / 5 + 1), m = (int)(mp < 10 ? mp + 3 : mp - 9);
    int64_t y = yoe + era * 400 + (m <= 2);
    int sod = (int)(s % 86400), h = sod / 3600, h12 = h % 12 ? h % 12 : 12;
    w->started = 1;
    return asc_put(w, fprintf(w->f,
                              "date %s %s %d %02d:%02d:%02d.000 %s %" PRId64 "\n"
                              "base hex  timestamps absolute\n"
                              "internal events logged\n"
                              "// version 9.0.0\n"
                              "Begin Triggerblock %s %s %d %02d:%02d:%02d.000 %s %" PRId64 "\n"
                              "   0.000000 Start of measurement\n",
                              wd[(s / 86400) % 7], mo[m - 1], d, h12, sod / 60 % 60, sod % 60,
                              h < 12 ? "am" : "pm", y, wd[(s / 86400) % 7], mo[m - 1], d, h12,
                              sod / 60 % 60, sod % 60, h < 12 ? "am" : "pm", y));
}

int owt_asc_write(struct owt_asc_writer *w, const struct frame *fr, unsigned channel, char dir)
{
    if (w->err)
        return w->err;
    if (!w->started && asc_header(w, fr->t_ns) < 0)
        return w->err;
    if (fr->id & FRAME_ERR) {
        w->n_skipped++;
        return 0;
    }
    int64_t off = fr->t_ns - w->date_ns;
    if (off < 0)
        off = 0;
    const int64_t off_us = off / 1000; /* whole microseconds, as ASC writes */
    const double off_s = (double)off_us * 1e-6;
    char id[16], data[3 * FRAME_MAX_LEN + 1];
    int ext = (fr->id & FRAME_EFF) != 0;
    snprintf(id, sizeof id, ext ? "%" PRIX32 "x" : "%" PRIX32,
             fr->id & (ext ? FRAME_EFF_MASK : 0x7FFu));
    size_t k = 0;
    for (unsigned i = 0; i < fr->len && i < FRAME_MAX_LEN; i++)
        k += (size_t)snprintf(data + k, sizeof data - k, " %02X", fr->data[i]);
    data[k] = 0;
    const char *d = dir == 'T' ? "Tx" : "Rx";
    int n;
    if (fr->flags & FRAME_FD) {
        unsigned flags = 0x1000u | ((fr->flags & FRAME_BRS) ? 0x2000u : 0) |
                         ((fr->flags & FRAME_ESI) ? 0x4000u : 0);
        n = fprintf(
            w->f, "%11.6f CANFD %3u %-4s %8s %d %d %x %2u%s %8d %4d %8X %8d %8d %8d %8d %8d\n",
            off_s, channel, d, id, (fr->flags & FRAME_BRS) ? 1 : 0, (fr->flags & FRAME_ESI) ? 1 : 0,
            frame_len2dlc(fr->len), fr->len, data, 0, 0, flags, 0, 0, 0, 0, 0);
    } else if (fr->id & FRAME_RTR) {
        n = fprintf(w->f, "%11.6f %u  %-15s %-4s r %x\n", off_s, channel, id, d,
                    fr->len8_dlc ? fr->len8_dlc : fr->len);
    } else {
        n = fprintf(w->f, "%11.6f %u  %-15s %-4s d %x%s\n", off_s, channel, id, d,
                    fr->len8_dlc ? fr->len8_dlc : fr->len, data);
    }
    if (asc_put(w, n) < 0)
        return w->err;
    w->n_frames++;
    return 0;
}

int owt_asc_finish(struct owt_asc_writer *w)
{
    if (!w->started && !w->err)
        asc_header(w, 0);
    if (!w->err)
        asc_put(w, fprintf(w->f, "End TriggerBlock\n"));
    if (fflush(w->f) != 0 && !w->err)
        w->err = errno ? -errno : -EIO;
    return w->err;
}

int owt_canlog_flush(struct owt_canlog_writer *w)
{
    if (fflush(w->f) != 0 && !w->err)
        w->err = errno ? -errno : -EIO;
    return w->err;
}
