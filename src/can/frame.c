/* frame.c: the CAN frame type's DLC tables, validity check and candump text form.
 *
 * The text parser follows can-utils parse_canframe() (HEAD 95aae6b) character for
 * character, including its quirks (3-digit ids are not range-checked, surplus bytes are
 * cut, 8-digit ids keep their flag bits), so a log that canplayer accepts we accept with
 * the same frames; see can-utils lib.c/lib.h (parse_canframe, snprintf_canframe) and candump.c. The writer produces the
 * canonical HEAD spelling. Both are bounded by the caller's sizes and never allocate. */
#include "owt/frame.h"

#include <string.h>

#include "owt/err.h"

static const uint8_t dlc2len[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};

/* len2dlc[len]: smallest DLC whose length holds len bytes. */
static const uint8_t len2dlc[65] = {
    0,  1,  2,  3,  4,  5,  6,  7,  8,                              /* 0..8 */
    9,  9,  9,  9,                                                  /* 9..12 */
    10, 10, 10, 10,                                                 /* 13..16 */
    11, 11, 11, 11,                                                 /* 17..20 */
    12, 12, 12, 12,                                                 /* 21..24 */
    13, 13, 13, 13, 13, 13, 13, 13,                                 /* 25..32 */
    14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, /* 33..48 */
    15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, /* 49..64 */
};

uint8_t frame_dlc2len(uint8_t dlc)
{
    return dlc2len[dlc & 0x0F];
}

uint8_t frame_len2dlc(uint8_t len)
{
    return len > FRAME_MAX_LEN ? 15 : len2dlc[len];
}

uint8_t frame_fd_len(uint8_t len)
{
    return frame_dlc2len(frame_len2dlc(len));
}

int frame_check(const struct frame *f)
{
    if (f->id & FRAME_ERR) {
        /* error frames are classic, never remote or extended (the class bits live in the
         * 29-bit field), and carry the 8-byte error payload */
        if ((f->id & (FRAME_RTR | FRAME_EFF)) || (f->flags & FRAME_FD) || f->len > 8)
            return OWT_E_BADFRAME;
        return 0;
    }
    if (f->id & FRAME_EFF) {
        if ((f->id & ~(FRAME_EFF | FRAME_RTR)) > FRAME_EFF_MASK)
            return OWT_E_BADFRAME;
    } else if ((f->id & ~FRAME_RTR) > FRAME_SFF_MASK) {
        return OWT_E_BADFRAME;
    }
    if (f->flags & ~(FRAME_FD | FRAME_BRS | FRAME_ESI))
        return OWT_E_BADFRAME;
    if (f->fd_xflags & ~FRAME_FD_XFLAGS_MASK)
        return OWT_E_BADFRAME;
    if (f->flags & FRAME_FD) {
        if ((f->id & FRAME_RTR) || f->len > FRAME_MAX_LEN || frame_fd_len(f->len) != f->len)
            return OWT_E_BADFRAME;
        if (f->len8_dlc)
            return OWT_E_BADFRAME;
    } else {
        if ((f->flags & (FRAME_BRS | FRAME_ESI)) || f->fd_xflags || f->len > 8)
            return OWT_E_BADFRAME;
        if (f->len8_dlc && (f->len != 8 || f->len8_dlc < 9 || f->len8_dlc > 15))
            return OWT_E_BADFRAME;
    }
    return 0;
}

/* 0..15 for a hex digit, 16 for anything else (as can-utils asc2nibble). */
static unsigned nibble(char c)
{
    if (c >= '0' && c <= '9')
        return (unsigned)(c - '0');
    if (c >= 'A' && c <= 'F')
        return (unsigned)(c - 'A' + 10);
    if (c >= 'a' && c <= 'f')
        return (unsigned)(c - 'a' + 10);
    return 16;
}

int frame_parse_n(const char *cs, size_t len, struct frame *f)
{
    size_t idx, i;
    unsigned tmp;
    size_t maxdlen = 8;
    int kind = FRAME_KIND_CLASSIC;

    memset(f, 0, sizeof *f);
    /* c(k): the character at k, NUL past the end, so every look-ahead is bounded */
#define C(k) ((size_t)(k) < len ? cs[(k)] : '\0')
    if (len < 4)
        return 0;
    if (cs[3] == '#') {
        idx = 4;
        for (i = 0; i < 3; i++) {
            if ((tmp = nibble(cs[i])) > 0x0F)
                return 0;
            f->id |= (uint32_t)tmp << ((2 - i) * 4);
        }
    } else if (C(8) == '#' && C(5) != '#') { /* '#' at 5: CAN XL, not supported */
        idx = 9;
        for (i = 0; i < 8; i++) {
            if ((tmp = nibble(cs[i])) > 0x0F)
                return 0;
            f->id |= (uint32_t)tmp << ((7 - i) * 4);
        }
        if (!(f->id & FRAME_ERR))
            f->id |= FRAME_EFF; /* 8 digits and no error flag: an extended frame */
    } else {
        return 0;
    }

    if (C(idx) == 'R' || C(idx) == 'r') {
        f->id |= FRAME_RTR;
        idx++;
        if (C(idx) && (tmp = nibble(C(idx))) <= 8) {
            idx++;
            f->len = (uint8_t)tmp;
            if (tmp == 8 && C(idx) == '_') {
                idx++;
                tmp = nibble(C(idx));
                if (tmp > 8 && tmp <= 15)
                    f->len8_dlc = (uint8_t)tmp;
            }
        }
        return FRAME_KIND_CLASSIC;
    }

    if (C(idx) == '#') {
        maxdlen = FRAME_MAX_LEN;
        kind = FRAME_KIND_FD;
        if ((tmp = nibble(C(idx + 1))) > 0x0F)
            return 0;
        f->flags = FRAME_FD;
        if (tmp & 0x1)
            f->flags |= FRAME_BRS;
        if (tmp & 0x2)
            f->flags |= FRAME_ESI;
        f->fd_xflags = (uint8_t)(tmp & FRAME_FD_XFLAGS_TEXT);
        idx += 2;
    }

    size_t dlen = 0;
    for (i = 0; i < maxdlen; i++) {
        if (C(idx) == '.')
            idx++;
        if (idx >= len)
            break;
        if ((tmp = nibble(cs[idx++])) > 0x0F)
            return 0;
        f->data[i] = (uint8_t)(tmp << 4);
        if ((tmp = nibble(C(idx))) > 0x0F)
            return 0;
        idx++;
        f->data[i] |= (uint8_t)tmp;
        dlen++;
    }
    f->len = (uint8_t)dlen;

    if (maxdlen == 8 && dlen == 8 && C(idx) == '_') {
        tmp = nibble(C(idx + 1));
        if (tmp > 8 && tmp <= 15)
            f->len8_dlc = (uint8_t)tmp;
    }
#undef C
    return kind;
}

int frame_parse(const char *text, struct frame *f)
{
    size_t n = 0;
    while (text[n] && text[n] != ' ' && text[n] != '\t' && text[n] != '\r' && text[n] != '\n')
        n++;
    return frame_parse_n(text, n, f);
}

static const char hexu[] = "0123456789ABCDEF";

int frame_format(char *buf, size_t size, const struct frame *f)
{
    char tmp[FRAME_TEXT_MAX + 4];
    size_t o = 0;
    uint32_t id;
    int i;

    if (f->id & FRAME_ERR) {
        id = f->id & (FRAME_EFF_MASK | FRAME_ERR);
        for (i = 7; i >= 0; i--)
            tmp[o++] = hexu[(id >> (4 * i)) & 0xF];
    } else if (f->id & FRAME_EFF) {
        id = f->id & FRAME_EFF_MASK;
        for (i = 7; i >= 0; i--)
            tmp[o++] = hexu[(id >> (4 * i)) & 0xF];
    } else {
        id = f->id & FRAME_SFF_MASK;
        for (i = 2; i >= 0; i--)
            tmp[o++] = hexu[(id >> (4 * i)) & 0xF];
    }
    tmp[o++] = '#';

    int fd = (f->flags & FRAME_FD) != 0;
    size_t maxlen = fd ? FRAME_MAX_LEN : 8;
    size_t len = f->len > maxlen ? maxlen : f->len;

    if (!fd && (f->id & FRAME_RTR)) {
        tmp[o++] = 'R';
        if (len) {
            tmp[o++] = hexu[len & 0xF];
            if (len == 8 && f->len8_dlc > 8 && f->len8_dlc <= 15) {
                tmp[o++] = '_';
                tmp[o++] = hexu[f->len8_dlc];
            }
        }
    } else {
        if (fd) {
            unsigned nib = 0x4; /* CANFD_FDF, as can-utils HEAD writes it */
            if (f->flags & FRAME_BRS)
                nib |= 0x1;
            if (f->flags & FRAME_ESI)
                nib |= 0x2;
            nib |= f->fd_xflags & FRAME_FD_XFLAGS_TEXT;
            tmp[o++] = '#';
            tmp[o++] = hexu[nib];
        }
        for (size_t k = 0; k < len; k++) {
            tmp[o++] = hexu[f->data[k] >> 4];
            tmp[o++] = hexu[f->data[k] & 0xF];
        }
        if (!fd && len == 8 && f->len8_dlc > 8 && f->len8_dlc <= 15) {
            tmp[o++] = '_';
            tmp[o++] = hexu[f->len8_dlc];
        }
    }
    tmp[o] = '\0';
    if (o >= size) {
        if (size)
            buf[0] = '\0';
        return (int)o;
    }
    memcpy(buf, tmp, o + 1);
    return (int)o;
}
