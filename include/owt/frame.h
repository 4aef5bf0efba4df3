/* frame.h: the one CAN frame type of the project, its DLC tables and its text form.
 *
 * struct frame is fixed size with no pointers, so it can live in rings and tables without
 * allocation. The text form is the candump log format `(sec.usec) iface id#data`
 * (`id##Fdata` for CAN FD, `id#R` for remote frames), so traces replay with canplayer.
 * See can-utils lib.c/lib.h (parse_canframe, snprintf_canframe) and candump.c. */
#ifndef OWT_FRAME_H
#define OWT_FRAME_H

#include <stddef.h>
#include <stdint.h>

#define FRAME_EFF 0x80000000u /* id flag: 29-bit extended identifier */
#define FRAME_RTR 0x40000000u /* id flag: remote transmission request */
#define FRAME_ERR 0x20000000u /* id flag: error frame */
#define FRAME_SFF_MASK 0x000007FFu
#define FRAME_EFF_MASK 0x1FFFFFFFu

#define FRAME_FD 0x01u  /* flags: CAN FD frame */
#define FRAME_BRS 0x02u /* flags: bit-rate switch (FD) */
#define FRAME_ESI 0x04u /* flags: error state indicator (FD) */
/* fd_xflags: the bits of SocketCAN's canfd_frame.flags that have no FRAME_* meaning
 * (CANFD_FDF 0x04, CANFD_BRS 0x01 and CANFD_ESI 0x02 are FRAME_FD, _BRS, _ESI). can-utils
 * keeps them bit for bit: `cansend vcan0 123##F11` sends flags 0x0F and candump prints `##F`. */
#define FRAME_FD_XFLAGS_MASK 0xF8u
#define FRAME_FD_XFLAGS_TEXT 0x08u /* the one such bit the candump text's nibble carries */

#define FRAME_MAX_LEN 64

struct frame {
    uint32_t id;       /* 11/29-bit identifier | FRAME_EFF | FRAME_RTR | FRAME_ERR */
    uint8_t len;       /* payload bytes 0..64; legal (0..8 classic, FD table) once frame_check()
                        * passed. frame_parse() mirrors can-utils and may yield e.g. FD len 9. */
    uint8_t flags;     /* FRAME_FD | FRAME_BRS | FRAME_ESI */
    uint8_t len8_dlc;  /* classic only: raw DLC 9..15 when len == 8 (candump `_X`), else 0 */
    uint8_t fd_xflags; /* CAN FD only: canfd_frame.flags & FRAME_FD_XFLAGS_MASK, else 0 */
    int64_t t_ns;      /* CLOCK_MONOTONIC rx/tx time, or log time */
    uint8_t data[FRAME_MAX_LEN];
};
_Static_assert(sizeof(struct frame) == 80, "frame layout changed: bump the UDP wire version");

/* DLC <-> length (ISO 11898-1 CAN FD table). frame_dlc2len(dlc & 15); frame_len2dlc(len<=64). */
uint8_t frame_dlc2len(uint8_t dlc);
uint8_t frame_len2dlc(uint8_t len);
/* Smallest legal FD length >= len (len <= 64). */
uint8_t frame_fd_len(uint8_t len);

/* 0 when f is a legal frame (id fits its format, len legal for classic/FD, no RTR on FD),
 * else OWT_E_BADFRAME. */
int frame_check(const struct frame *f);

/* Parse the frame part of a candump line ("123#DEADBEEF", "1F334455#R", "123##1AABB").
 * Returns FRAME_KIND_CLASSIC (1), FRAME_KIND_FD (2), or 0 when the text is not a frame (as
 * can-utils' parse_canframe: one call validates and classifies). f is zeroed first (t_ns too).
 * Same acceptance as can-utils (HEAD 95aae6b): 3 hex digits = 11-bit id (not range-checked),
 * 8 digits = 29-bit id OR-ed with its flag bits (bit 29 set: error frame, else FRAME_EFF
 * added), `.` separators, more than 8 (classic) / 64 (FD) bytes silently cut, `_X` raw DLC
 * after 8 bytes, `R[len[_dlc]]`; the FD flags nibble gives FRAME_BRS (bit 0) and FRAME_ESI
 * (bit 1), FDF (bit 2) is implied by `##`, bit 3 (undefined) is kept in fd_xflags. CAN XL
 * (`45123#...`) is not supported (returns 0).
 * The text ends at NUL, space, tab, CR or LF. Bounded: reads at most the text given. */
#define FRAME_KIND_CLASSIC 1
#define FRAME_KIND_FD 2
int frame_parse(const char *text, struct frame *f);
/* As frame_parse for the n bytes at text (not NUL-terminated). */
int frame_parse_n(const char *text, size_t n, struct frame *f);

/* Format f as candump frame text into buf, never writing past size (NUL-terminated).
 * Canonical can-utils HEAD form: 3 or 8 upper-case id digits, `R[len][_dlc]`, `##<nibble>`
 * with FDF (0x4) always set in the nibble (bit 3 from fd_xflags), data as upper-case hex,
 * `_X` raw DLC.
 * Returns the length written, or the length needed (>= size) when it did not fit (then buf
 * holds an empty string). */
int frame_format(char *buf, size_t size, const struct frame *f);

/* Worst case of frame_format: "12345678##F" + 128 hex + NUL. */
#define FRAME_TEXT_MAX (8 + 3 + 2 * FRAME_MAX_LEN + 1)

#endif
