/* fuzz_asc.c: owt_asc_parse_line over the input's lines with the header state carried along:
 * no crash, no read past a line, every frame returned passes the length/flag invariants the
 * rest of the program relies on. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_lines.h"
#include "owt/canlog.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void one_line(void *ctx, const char *line, size_t n)
{
    struct owt_asc_state *st = ctx;
    struct owt_canlog_rec r;
    char why[64];
    int rc = owt_asc_parse_line(st, line, n, &r, why, sizeof why);
    if (rc == 1) {
        if (r.f.len > FRAME_MAX_LEN || !memchr(r.iface, 0, sizeof r.iface))
            abort();
        if (!(r.f.flags & FRAME_FD) && r.f.len > 8)
            abort();
        if ((r.f.flags & FRAME_FD) && frame_fd_len(r.f.len) != r.f.len)
            abort();
    } else if (rc != 0 && rc != 2 && rc != OWT_E_PARSE) {
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct owt_asc_state st;
    owt_asc_state_init(&st);
    fuzz_each_line(data, size, one_line, &st);
    return 0;
}
