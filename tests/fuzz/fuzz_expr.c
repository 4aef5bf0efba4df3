/* fuzz_expr.c: the test-procedure expression parser (owt/expr.h). Invariants: the parser
 * never reads past the given bytes (a NUL-terminated exact-size copy), either returns an
 * expression or an error with its column inside the text (col0 1), and a parsed expression
 * evaluates over a few steps without a fault. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "owt/expr.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int resolve(void *ctx, const char *name, size_t len, size_t *slot)
{
    (void)ctx;
    static const char *names[] = {"x", "NacAccel_FA", "pitch_rad[0]"};
    for (size_t i = 0; i < 3; i++)
        if (strlen(names[i]) == len && !memcmp(names[i], name, len)) {
            *slot = i;
            return 0;
        }
    return OWT_E_NOTFOUND;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 4096)
        return 0;
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = 0;
    size_t len = strlen(text);
    struct owt_expr *e = NULL;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_expr_parse(text, "fuzz", 1, 1, 0.01, resolve, NULL, &e, &d);
    if (rc == 0) {
        if (!e)
            abort();
        double slots[3] = {0.5, -1.0, 1e300}, v;
        for (int k = 0; k < 8; k++) {
            slots[0] = k * 0.25;
            owt_expr_eval(e, slots, &v);
            (void)owt_expr_lhs(e);
        }
        owt_expr_reset(e);
        owt_expr_eval(e, slots, &v);
        owt_expr_free(&e);
        if (e)
            abort();
    } else {
        if (e || d.column < 1 || (size_t)d.column > len + 1)
            abort();
    }
    free(text);
    return 0;
}
