/* canlog.h: CAN log files: the candump `-l` format (read and write) and Vector ASC (read).
 *
 * candump (see can-utils lib.c/lib.h (parse_canframe, snprintf_canframe) and candump.c): one frame per line,
 * `(<sec>.<usec>) <iface> <frame>[ <T|R>]`, the frame text as frame_parse() reads it. As
 * canplayer does, a line that does not start with `(` is a comment and is skipped; the
 * fraction must have 6 or 9 digits (9 are kept to the ns); tokens after the direction are
 * ignored. Timestamps become struct frame.t_ns (ns since the epoch of the log). Frames are
 * returned as parsed (e.g. `800#11` keeps id 0x800, as can-utils): call frame_check()
 * before sending one.
 *
 * Vector ASC: `date` header (English or German month names, am/pm, milliseconds; read as
 * UTC), `base hex|dec timestamps absolute|relative`, classic frames
 * `t ch id[x] Rx|Tx d dlc bytes...`, remote frames `... r [dlc]`, `t ch ErrorFrame` (an
 * error frame 0x20000080 with 8 zero bytes, as asc2log writes), and `t CANFD ch Rx|Tx id
 * [name] brs esi dlc len bytes... dur bitlen flags ...` whose flags word (FDF 0x1000, BRS
 * 0x2000, ESI 0x4000, RTR 0x10) decides FD-ness (an FD record's DLC and length must agree).
 * Times that pass int64 nanoseconds (a date after 2261, or offsets summing past April
 * 2262) are errors, never wrapped. Channel N is reported as interface
 * `can<N-1>`. Other event lines (Start of measurement, statistics, CAN FD error events)
 * are skipped and counted. Two documented differences from can-utils asc2log: a fraction
 * with fewer than 6 digits is read as a decimal fraction ("2.5010" = 2.501 s; asc2log
 * takes 5010 us when the file's first timestamp has 6 digits), and remote frames without a
 * DLC are returned (length 0) where asc2log drops them.
 *
 * Reading is line by line with a fixed line buffer (OWT_CANLOG_LINE_MAX): no allocation per
 * line, errors name file and line, control bytes of an echoed token shown as '?'. A line
 * longer than the buffer is an error (strict mode stops there, so an endless line ends the
 * read). Lenient mode skips bad lines and counts them. Not RT-safe
 * (stdio); the *_parse_line / *_format_line functions are pure and RT-safe. */
#ifndef OWT_CANLOG_H
#define OWT_CANLOG_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "owt/err.h"
#include "owt/frame.h"

#define OWT_CANLOG_IFNAMSIZ 16   /* as the kernel's IFNAMSIZ, NUL included */
#define OWT_CANLOG_LINE_MAX 8192 /* longest line accepted (a 64-byte ASC FD line ~ 450) */
/* Worst case of a candump log line: "(" 20 digits "." 9 digits ") " + iface 15 + " " +
 * FRAME_TEXT_MAX + " T" + "\n" + NUL. */
#define OWT_CANLOG_TEXT_MAX (1 + 20 + 1 + 9 + 2 + 15 + 1 + FRAME_TEXT_MAX + 2 + 2)

enum owt_canlog_format { OWT_CANLOG_AUTO = 0, OWT_CANLOG_CANDUMP, OWT_CANLOG_ASC };
#define OWT_CANLOG_LENIENT 0x1 /* skip and count malformed lines instead of failing */

struct owt_canlog_rec {
    struct frame f;                  /* f.t_ns = log time in ns */
    char iface[OWT_CANLOG_IFNAMSIZ]; /* interface name as logged ("can0", "vcan-0") */
    char dir;                        /* 'T', 'R', or 0 when the log does not say */
    int line;                        /* 1-based line number in the file */
};

/* candump: parse one line (n bytes, no newline needed). Returns 1 and fills rec (rec->line
 * untouched) for a frame line, 0 for a line canplayer ignores (empty, comment, no `(`),
 * OWT_E_PARSE with a reason in why (size whysz, may be 0) for a malformed frame line. */
int owt_candump_parse_line(const char *line, size_t n, struct owt_canlog_rec *rec, char *why,
                           size_t whysz);
/* candump: format "(sec.usec) iface frame[ dir]" (no newline) into buf, never past size.
 * Returns the length, or the length needed (>= size; buf then empty). Negative t_ns is
 * written as 0. */
int owt_candump_format_line(char *buf, size_t size, const struct frame *f, const char *iface,
                            char dir);

/* candump console output (candump without -l/-L, with or without -t): parse one line.
 * Returns 1 and fills rec (time 0 when the line has none), 0 for a line that is not in this
 * format, OWT_E_PARSE with why for a line that is but is malformed. */
int owt_candump_console_parse_line(const char *line, size_t n, struct owt_canlog_rec *rec,
                                   char *why, size_t whysz);

/* ASC parser state (header information carried from line to line). */
struct owt_asc_state {
    int base_dec;    /* `base dec` seen: ids and bytes in decimal */
    int relative;    /* `timestamps relative` */
    int64_t date_ns; /* from the `date` header, 0 if none */
    int64_t last_ns; /* previous frame's time (relative mode) */
};
void owt_asc_state_init(struct owt_asc_state *st);
/* ASC: parse one line: 1 = frame in rec, 0 = header/event/comment line (consumed, maybe
 * updating st), 2 = an event line that is not converted (counted as skipped by the reader),
 * OWT_E_PARSE with why for a malformed frame line. */
int owt_asc_parse_line(struct owt_asc_state *st, const char *line, size_t n,
                       struct owt_canlog_rec *rec, char *why, size_t whysz);

struct owt_canlog_reader;
/* Open path ("-" = stdin) for reading. fmt AUTO picks ASC for a `.asc` name (any case),
 * else candump. flags: OWT_CANLOG_LENIENT. -errno when it cannot be opened. */
int owt_canlog_open(const char *path, enum owt_canlog_format fmt, int flags,
                    struct owt_canlog_reader **out, struct owt_diag *d);
/* Read the next frame: 1 = rec filled, 0 = end of file, OWT_E_PARSE (d: file, line, reason)
 * or -errno. In lenient mode bad lines are counted and skipped instead. */
int owt_canlog_next(struct owt_canlog_reader *r, struct owt_canlog_rec *rec, struct owt_diag *d);
/* Lines skipped: malformed (lenient mode only) and, for ASC, unconverted events. */
size_t owt_canlog_n_bad(const struct owt_canlog_reader *r);
size_t owt_canlog_n_skipped_events(const struct owt_canlog_reader *r);
void owt_canlog_close(struct owt_canlog_reader **r); /* NULL-safe, clears *r */

/* candump log writer: borrows f (stdout, or a file opened by the caller); buffered stdio. */
struct owt_canlog_writer {
    FILE *f;
    uint64_t n_frames;
    int err; /* first -errno seen */
};
void owt_canlog_writer_init(struct owt_canlog_writer *w, FILE *f);
/* Append one line; returns 0 or -errno (also latched in w->err). */
int owt_canlog_write(struct owt_canlog_writer *w, const struct frame *fr, const char *iface,
                     char dir);
/* fflush; returns 0 or the first error. */
int owt_canlog_flush(struct owt_canlog_writer *w);

/* Vector ASC writer (the layout python-can's ASCWriter writes and its ASCReader and ours
 * read): a header (`date` of the first frame's whole second, UTC; `base hex  timestamps
 * absolute`; `Begin Triggerblock`) before the first frame, each frame's time as seconds after
 * that date; classic frames `T CH  ID Rx|Tx d|r DLC DATA`, CAN FD frames as `CANFD` records
 * with BRS/ESI and the FDF/BRS/ESI flags word; extended ids with an `x`; error frames are
 * not written (counted in n_skipped). owt_asc_finish() writes the header if no frame came,
 * and `End TriggerBlock`. Borrows f; returns 0 or -errno (latched in err). */
struct owt_asc_writer {
    FILE *f;
    int64_t date_ns;
    int started;
    uint64_t n_frames, n_skipped;
    int err;
};
void owt_asc_writer_init(struct owt_asc_writer *w, FILE *f);
int owt_asc_write(struct owt_asc_writer *w, const struct frame *fr, unsigned channel, char dir);
int owt_asc_finish(struct owt_asc_writer *w);

#endif
