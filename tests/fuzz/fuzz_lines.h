/* fuzz_lines.h: hand a fuzz input to a line parser one line at a time, each line copied into
 * a buffer of exactly its length (no terminator), so that a read past the line is caught by
 * ASan. */
#ifndef OWT_FUZZ_LINES_H
#define OWT_FUZZ_LINES_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static inline void fuzz_each_line(const uint8_t *data, size_t size,
                                  void (*fn)(void *ctx, const char *line, size_t n), void *ctx)
{
    size_t i = 0;
    while (i < size) {
        size_t e = i;
        while (e < size && data[e] != '\n')
            e++;
        size_t n = e - i;
        char *line = malloc(n ? n : 1);
        if (!line)
            return;
        memcpy(line, data + i, n);
        fn(ctx, line, n);
        free(line);
        i = e + 1;
    }
}

#endif
