/* fuzz_candump.c: owt_candump_parse_line on every line of the input; an accepted line whose
 * frame passes frame_check() formats back to a line that parses to the same record. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_lines.h"
#include "owt/canlog.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void one_line(void *ctx, const char *line, size_t n)
{
    (void)ctx;
    struct owt_canlog_rec r, r2;
    char why[64];
    int rc = owt_candump_parse_line(line, n, &r, why, sizeof why);
    if (rc < 0 && (rc != OWT_E_PARSE || !memchr(why, 0, sizeof why)))
        abort();
    if (rc == 1 && frame_check(&r.f) == 0) {
        char out[OWT_CANLOG_TEXT_MAX];
        int k = owt_candump_format_line(out, sizeof out, &r.f, r.iface, r.dir);
        if (k < 0 || (size_t)k >= sizeof out)
            abort();
        if (owt_candump_parse_line(out, (size_t)k, &r2, why, sizeof why) != 1)
            abort();
        /* the writer keeps microseconds: compare times at that resolution */
        if (r.f.id != r2.f.id || r.f.len != r2.f.len || r.f.flags != r2.f.flags ||
            r.f.t_ns / 1000 != r2.f.t_ns / 1000 || strcmp(r.iface, r2.iface) || r.dir != r2.dir)
            abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fuzz_each_line(data, size, one_line, NULL);
    return 0;
}
