/* fuzz_dbc.c: owt_dbc_parse on arbitrary text; when it loads, every lookup and the codec are
 * exercised on every signal with a payload taken from the input: the codec never reads or
 * writes outside the payload, a raw value written is read back unchanged, and a failed load
 * always leaves a diagnostic with a line. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "owt/dbc.h"
#include "owt/e2e.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct owt_dbc *db = NULL;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    char *text = malloc(size ? size : 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    int rc = owt_dbc_parse(text, size, "fuzz.dbc", &db, &d);
    free(text);
    if (rc) {
        if (db || (rc == OWT_E_PARSE && !d.msg[0]))
            abort();
        return 0;
    }
    uint8_t pay[64];
    for (size_t i = 0; i < sizeof pay; i++)
        pay[i] = size ? data[(i * 7) % size] : 0;
    for (size_t i = 0; i < owt_dbc_n_messages(db); i++) {
        const struct owt_dbc_message *m = owt_dbc_message_at(db, i);
        if (owt_dbc_find_id(db, m->id) != m)
            abort();
        (void)owt_dbc_find_message(db, m->name);
        (void)owt_dbc_msg_attr(db, m, "GenMsgCycleTime");
        struct owt_e2e_layout lo;
        if (owt_e2e_layout(m, &lo) == 0) {
            uint8_t buf[64];
            memcpy(buf, pay, sizeof buf);
            owt_e2e_protect(&lo, buf, 5);
            if (owt_e2e_verify(&lo, buf, m->size_B, NULL) != 0)
                abort();
        }
        for (size_t k = 0; k < m->n_signals; k++) {
            const struct owt_dbc_signal *s = &m->signals[k];
            if (owt_dbc_find_signal(m, s->name) == NULL)
                abort();
            (void)owt_dbc_sig_attr(db, s, "SystemSignalLongSymbol");
            size_t len = m->size_B;
            uint8_t *p = malloc(len ? len : 1); /* exact size */
            if (!p)
                break;
            memcpy(p, pay, len);
            uint64_t raw, back;
            double phys;
            if (owt_dbc_get_raw(s, p, len, &raw) == 0) {
                (void)owt_dbc_choice(s, raw);
                (void)owt_dbc_decode(m, s, p, len, &phys);
                (void)owt_dbc_signal_active(m, s, p, len);
                if (owt_dbc_put_raw(s, p, len, raw) || owt_dbc_get_raw(s, p, len, &back) ||
                    back != raw)
                    abort();
                phys = owt_dbc_raw_to_phys(s, raw);
                int sat;
                (void)owt_dbc_encode(s, p, len, phys, &sat);
                (void)owt_dbc_encode(s, p, len, -phys * 1e30, &sat);
            }
            free(p);
        }
    }
    owt_dbc_free(&db);
    if (db)
        abort();
    return 0;
}
