/* fuzz_frame.c: frame_parse_n / frame_format. Invariants: the parser never reads past the
 * given bytes; a parsed frame that passes frame_check() formats to text that parses back to
 * the same frame; frame_format never writes past size and agrees with itself at every size. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "owt/frame.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void same_or_die(const struct frame *a, const struct frame *b)
{
    if (a->id != b->id || a->len != b->len || a->flags != b->flags || a->len8_dlc != b->len8_dlc ||
        a->fd_xflags != b->fd_xflags)
        abort();
    if (!(a->id & FRAME_RTR) && memcmp(a->data, b->data, a->len))
        abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct frame f, g;
    char text[FRAME_TEXT_MAX];
    /* exact-size heap copy: ASan catches any read past the end */
    char *copy = malloc(size ? size : 1);
    if (!copy)
        return 0;
    memcpy(copy, data, size);
    int kind = frame_parse_n(copy, size, &f);
    free(copy);
    if (kind && frame_check(&f) == 0) {
        int n = frame_format(text, sizeof text, &f);
        if (n < 0 || (size_t)n >= sizeof text)
            abort();
        if (frame_parse(text, &g) != kind)
            abort();
        same_or_die(&f, &g);
    }
    /* any bytes as a frame: the writer stays inside every buffer size */
    if (size >= sizeof f) {
        memcpy(&f, data, sizeof f);
        int full = frame_format(text, sizeof text, &f);
        if (full < 0 || (size_t)full >= sizeof text)
            abort();
        char small[FRAME_TEXT_MAX];
        size_t sz = data[sizeof f - 1] % (sizeof small + 1);
        int n = frame_format(small, sz, &f);
        if (n != full || (sz > (size_t)full && strcmp(small, text)) ||
            (sz && sz <= (size_t)full && small[0]))
            abort();
    }
    return 0;
}
