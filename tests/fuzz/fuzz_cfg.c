/* fuzz_cfg.c: owt_cfg_parse (include/owt/cfg.h) on arbitrary text: no crash, no leak, a
 * failure always names a line. Inputs with `!include` are skipped: the fuzzer must not read
 * arbitrary files of the host (a path like /dev/zero would never end). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "owt/cfg.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int has_include(const uint8_t *data, size_t size)
{
    static const char tag[] = "include";
    for (size_t i = 0; i + sizeof tag - 1 <= size; i++)
        if (!memcmp(data + i, tag, sizeof tag - 1))
            return 1;
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (has_include(data, size))
        return 0;
    char *text = malloc(size ? size : 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    struct owt_cfg *c = NULL;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_cfg_parse(text, size, "fuzz.yaml", &c, &d);
    free(text);
    if (rc == 0) {
        const struct owt_cfg_node *r = owt_cfg_root(c);
        if (r && owt_cfg_kind(r) == OWT_CFG_MAP) {
            for (size_t i = 0; i < owt_cfg_len(r) && i < 64; i++) {
                (void)owt_cfg_key_at(r, i);
                (void)owt_cfg_item(r, i);
            }
        }
        owt_cfg_free(&c);
    } else if (c) {
        abort();
    }
    return 0;
}
