/* candump_console.c: candump's console output (no -l/-L): the format a user pipes from a
 * live `candump IFACE`, with or without -t timestamps:
 *
 *     "  vcan0  123   [4]  11 22 33 44"
 *     " (1700000000.123456)  vcan0  12345678   [8]  00 01 02 03 04 05 06 07"
 *     " (2024-01-02 03:04:05.123456)  can0  123  [12]  00 ... (CAN FD: two-digit length)"
 *     "  vcan0  123   [2]  remote request"    "  can0  20000080   [8]  00 ...   ERRORFRAME"
 *
 * (can-utils candump.c and lib.c, fprint_long_canframe: an 8-digit id is extended, bit 29 of
 * it marks an error frame; -a appends a quoted ASCII column, which is ignored; -tz/-td give
 * relative seconds, taken as they are). Pure and RT-safe. */
#include <ctype.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "owt/canlog.h"

static int is_hex(int c)
{
    return isxdigit(c) != 0;
}

static int hexval(int c)
{
    return c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10;
}

/* "(...)" at p: time in ns into *t_ns; returns the position after ')' or NULL. */
static const char *parse_time(const char *p, const char *end, int64_t *t_ns)
{
    const char *close = memchr(p, ')', (size_t)(end - p));
    if (!close)
        return NULL;
    char buf[64];
    size_t n = (size_t)(close - p - 1);
    if (n == 0 || n >= sizeof buf)
        return NULL;
    memcpy(buf, p + 1, n);
    buf[n] = 0;
    long long sec = 0;
    long frac = 0;
    int nfrac = 0;
    const char *q = buf;
    if (strchr(buf, '-') && strchr(buf, ':')) { /* -tA: "YYYY-MM-DD HH:MM:SS.uuuuuu" (local) */
        struct tm tm;
        memset(&tm, 0, sizeof tm);
        int y, mo, d, h, mi, s;
        if (sscanf(buf, "%4d-%2d-%2d %2d:%2d:%2d", &y, &mo, &d, &h, &mi, &s) != 6)
            return NULL;
        tm.tm_year = y - 1900, tm.tm_mon = mo - 1, tm.tm_mday = d;
        tm.tm_hour = h, tm.tm_min = mi, tm.tm_sec = s, tm.tm_isdst = -1;
        time_t tt = mktime(&tm);
        if (tt == (time_t)-1)
            return NULL;
        sec = (long long)tt;
        q = strchr(buf, '.');
        if (!q)
            q = buf + n;
    } else {
        if (!isdigit((unsigned char)*q))
            return NULL;
        for (; isdigit((unsigned char)*q); q++) {
            if (sec > 1000000000000LL)
                return NULL;
            sec = sec * 10 + (*q - '0');
        }
    }
    if (*q == '.') {
        for (q++; isdigit((unsigned char)*q); q++)
            if (nfrac < 9) {
                frac = frac * 10 + (*q - '0');
                nfrac++;
            }
    }
    if (*q != '\0')
        return NULL;
    for (; nfrac < 9; nfrac++)
        frac *= 10;
    *t_ns = (int64_t)sec * 1000000000LL + frac;
    return close + 1;
}

static const char *skip_ws(const char *p, const char *end)
{
    while (p < end && (*p == ' ' || *p == '\t'))
        p++;
    return p;
}

static const char *token_end(const char *p, const char *end)
{
    while (p < end && *p != ' ' && *p != '\t')
        p++;
    return p;
}

static int fail(char *why, size_t whysz, const char *reason)
{
    if (why && whysz)
        snprintf(why, whysz, "%s", reason);
    return OWT_E_PARSE;
}

int owt_candump_console_parse_line(const char *line, size_t n, struct owt_canlog_rec *rec,
                                   char *why, size_t whysz)
{
    const char *p = line, *end = line + n;
    while (end > p && (end[-1] == '\r' || end[-1] == '\n'))
        end--;
    p = skip_ws(p, end);
    if (p == end)
        return 0;
    memset(&rec->f, 0, sizeof rec->f);
    rec->iface[0] = 0;
    rec->dir = 0;
    if (*p == '(') {
        p = parse_time(p, end, &rec->f.t_ns);
        if (!p)
            return 0; /* no console line; maybe another format */
        p = skip_ws(p, end);
    }
    /* interface */
    const char *ie = token_end(p, end);
    if (ie == p || (size_t)(ie - p) >= sizeof rec->iface)
        return 0;
    memcpy(rec->iface, p, (size_t)(ie - p));
    rec->iface[ie - p] = 0;
    p = skip_ws(ie, end);
    /* id: 3 (or fewer) hex digits standard, 8 extended */
    const char *de = token_end(p, end);
    size_t nd = (size_t)(de - p);
    if (nd == 0 || nd > 8)
        return 0;
    uint32_t id = 0;
    for (const char *q = p; q < de; q++) {
        if (!is_hex((unsigned char)*q))
            return 0;
        id = id << 4 | (uint32_t)hexval((unsigned char)*q);
    }
    p = skip_ws(de, end);
    /* [len] or [NN] */
    if (p == end || *p != '[')
        return 0;
    const char *cl = memchr(p, ']', (size_t)(end - p));
    if (!cl || cl - p < 2 || cl - p > 3)
        return 0;
    unsigned len = 0;
    for (const char *q = p + 1; q < cl; q++) {
        if (!isdigit((unsigned char)*q))
            return fail(why, whysz, "length in [] is not a number");
        len = len * 10 + (unsigned)(*q - '0');
    }
    int fd = cl - p == 3; /* candump prints FD lengths with two digits */
    p = skip_ws(cl + 1, end);
    if (nd == 8) {
        if (id & 0x20000000u)
            id = (id & FRAME_EFF_MASK) | FRAME_ERR;
        else if (id > FRAME_EFF_MASK)
            return fail(why, whysz, "extended id above 29 bits");
        else
            id |= FRAME_EFF;
    } else if (id > FRAME_SFF_MASK) {
        return fail(why, whysz, "standard id above 0x7FF");
    }
    if (len > (fd ? 64u : 8u))
        return fail(why, whysz, fd ? "CAN FD length above 64" : "classic length above 8");
    if (fd && frame_fd_len((uint8_t)len) != len)
        return fail(why, whysz, "not a CAN FD length");
    rec->f.id = id;
    rec->f.len = (uint8_t)len;
    rec->f.flags = fd ? FRAME_FD : 0;
    if ((size_t)(end - p) >= 14 && !strncmp(p, "remote request", 14)) {
        if (fd)
            return fail(why, whysz, "CAN FD has no remote frames");
        rec->f.id |= FRAME_RTR;
        return 1;
    }
    for (unsigned k = 0; k < len; k++) {
        if (end - p < 2 || !is_hex((unsigned char)p[0]) || !is_hex((unsigned char)p[1]))
            return fail(why, whysz, "fewer data bytes than the length says");
        rec->f.data[k] = (uint8_t)(hexval((unsigned char)p[0]) << 4 | hexval((unsigned char)p[1]));
        p = skip_ws(p + 2, end);
    }
    /* what may follow: the -a ASCII column ('...') or ERRORFRAME and its explanation */
    if (p < end && *p != '\'' && strncmp(p, "ERRORFRAME", 10))
        return fail(why, whysz, "more data bytes than the length says");
    return 1;
}
