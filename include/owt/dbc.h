/* dbc.h: a CAN database (Vector DBC) loaded at run time, and the signal codec.
 *
 * owt_dbc_load() reads a DBC file into an immutable in-memory database: messages (BO_), their
 * signals (SG_), value tables (VAL_, VAL_TABLE_), comments (CM_), attributes (BA_DEF_,
 * BA_DEF_DEF_, BA_), float/double value types (SIG_VALTYPE_), simple and extended
 * multiplexing (M, mN, mNM, SG_MUL_VAL_). Everything else (NS_, BS_, EV_, SIG_GROUP_,
 * BO_TX_BU_, relation attributes, ...) is skipped statement by statement. Strings are bytes
 * (latin-1 and UTF-8 pass through unchanged). Errors name file, line and reason.
 *
 * Loading allocates (not RT-safe); the database is read-only afterwards, and every lookup
 * and codec function below is RT-safe: no allocation, no I/O, bounded work.
 *
 * Bit numbering as in the DBC: Intel (@1) start = LSB, bit k is bit k%8 of byte k/8;
 * Motorola (@0) start = MSB in "sawtooth" numbering (bit 7 of byte 0 is 7, bit 0 of byte 1
 * is 8), the signal runs towards less significant bits and on into the next byte. */
#ifndef OWT_DBC_H
#define OWT_DBC_H

#include <stddef.h>
#include <stdint.h>

#include "owt/err.h"

enum owt_dbc_order { OWT_DBC_MOTOROLA = 0, OWT_DBC_INTEL = 1 };
enum owt_dbc_valtype { OWT_DBC_INTEGER = 0, OWT_DBC_FLOAT32 = 1, OWT_DBC_FLOAT64 = 2 };

/* An inclusive range of multiplexer values (SG_MUL_VAL_ lo-hi, or lo = hi for `mN`). */
struct owt_dbc_range {
    uint64_t lo, hi;
};

/* One VAL_ entry: raw value (as signed; unsigned signals compare their raw bits) -> label. */
struct owt_dbc_choice {
    int64_t value;
    const char *label;
};

/* One BA_ assignment on an object: attribute name and value text as written (strings
 * unquoted; enum values as written, resolved to labels by owt_dbc_*_attr()). */
struct owt_dbc_attr {
    const char *name;
    const char *value;
};

struct owt_dbc_signal {
    const char *name;       /* SystemSignalLongSymbol when given, else the SG_ name */
    const char *short_name; /* the SG_ name as written (<= 32 chars in Vector files) */
    uint16_t start_bit;     /* as written in the DBC (see numbering above) */
    uint8_t length_bit;     /* 1..64 */
    uint8_t order;          /* enum owt_dbc_order */
    uint8_t is_signed;      /* `-` in the SG_ line */
    uint8_t valtype;        /* enum owt_dbc_valtype (SIG_VALTYPE_) */
    uint8_t is_mux_switch;  /* `M` or `mNM`: this signal selects others */
    uint8_t is_muxed;       /* `mN` / `mNM`, or named in SG_MUL_VAL_ */
    int mux_parent;         /* index (in the message) of the selecting signal, -1 if none */
    const struct owt_dbc_range *mux_ranges; /* parent values that enable this signal */
    size_t n_mux_ranges;
    double factor, offset;                /* phys = raw * factor + offset */
    double min, max;                      /* [min|max] as written; both 0 means "no range given" */
    const char *unit;                     /* "" when none */
    const char *comment;                  /* CM_ SG_, "" when none */
    const char *receivers;                /* comma-separated node names as written */
    const struct owt_dbc_choice *choices; /* VAL_ table (or none) */
    size_t n_choices;
    const struct owt_dbc_attr *attrs;
    size_t n_attrs;
    int line; /* line of the SG_ in the file */
    /* codec helpers, computed at load */
    uint16_t first_byte, last_byte; /* bytes the signal touches */
};

struct owt_dbc_message {
    uint32_t id;      /* frame id; | FRAME_EFF (0x80000000) when extended */
    uint32_t dbc_id;  /* number after BO_ as written (bit 31 = extended) */
    const char *name; /* SystemMessageLongSymbol when given, else the BO_ name */
    const char *short_name;
    const char *transmitter; /* "" when Vector__XXX or none */
    const char *comment;     /* CM_ BO_, "" when none */
    uint8_t size_B;          /* payload bytes from the BO_ line (0..64) */
    uint8_t is_fd;           /* VFrameFormat *_FD, or size_B > 8 */
    uint8_t brs;             /* CANFD_BRS = 1 */
    int cycle_time_ms;       /* GenMsgCycleTime (BA_ or default); 0 when not cyclic */
    struct owt_dbc_signal *signals;
    size_t n_signals;
    const struct owt_dbc_attr *attrs;
    size_t n_attrs;
    int line;
};

struct owt_dbc;

/* Maximum size of a DBC file accepted (bounds the memory a hostile input can claim). */
#define OWT_DBC_MAX_FILE_B (64u * 1024u * 1024u)

/* Load the DBC at path. On failure *out is NULL and d (may be NULL) names file, line and
 * reason; returns OWT_E_PARSE (syntax, id out of range, bad signal layout), -errno (cannot
 * read) or OWT_E_NOMEM. Standard ids above 0x7FF and extended ids above 29 bits are errors. */
int owt_dbc_load(const char *path, struct owt_dbc **out, struct owt_diag *d);
/* Parse DBC text in memory (need not be NUL-terminated); name is used in diagnostics. */
int owt_dbc_parse(const char *text, size_t len, const char *name, struct owt_dbc **out,
                  struct owt_diag *d);
void owt_dbc_free(struct owt_dbc **db); /* NULL-safe, clears *db */

size_t owt_dbc_n_messages(const struct owt_dbc *db);
const struct owt_dbc_message *owt_dbc_message_at(const struct owt_dbc *db,
                                                 size_t i); /* file order */
const char *owt_dbc_comment(const struct owt_dbc *db);      /* network CM_, "" when none */

/* Lookup by frame id (with FRAME_EFF for extended ids, as in struct frame; RTR/ERR bits are
 * ignored): binary search, RT-safe. NULL when absent. */
const struct owt_dbc_message *owt_dbc_find_id(const struct owt_dbc *db, uint32_t id);
/* Lookup by name (long or short name). NULL when absent. */
const struct owt_dbc_message *owt_dbc_find_message(const struct owt_dbc *db, const char *name);
const struct owt_dbc_signal *owt_dbc_find_signal(const struct owt_dbc_message *m, const char *name);
/* Index of s in m->signals. */
size_t owt_dbc_signal_index(const struct owt_dbc_message *m, const struct owt_dbc_signal *s);

/* Attribute value text: the object's BA_, else the BA_DEF_DEF_ default, else NULL. ENUM
 * values given as an index are returned as their label. Borrowed from db. */
const char *owt_dbc_net_attr(const struct owt_dbc *db, const char *name);
const char *owt_dbc_msg_attr(const struct owt_dbc *db, const struct owt_dbc_message *m,
                             const char *name);
const char *owt_dbc_sig_attr(const struct owt_dbc *db, const struct owt_dbc_signal *s,
                             const char *name);
/* Label of a raw value in s's VAL_ table, or NULL. */
const char *owt_dbc_choice(const struct owt_dbc_signal *s, uint64_t raw);

/* ---- signal codec (RT-safe) ---- */

/* 1 when all of s's bits lie inside a payload of len bytes, else 0. */
int owt_dbc_signal_fits(const struct owt_dbc_signal *s, size_t len);

/* Extract s's raw bits from data[0..len) (zero-extended to 64 bits; for signed signals use
 * owt_dbc_raw_signed()). Never goes through a double. OWT_E_RANGE when s does not fit. */
int owt_dbc_get_raw(const struct owt_dbc_signal *s, const uint8_t *data, size_t len, uint64_t *raw);
/* Write the low length_bit bits of raw into data (other bits untouched). OWT_E_RANGE when s
 * does not fit in len bytes. */
int owt_dbc_put_raw(const struct owt_dbc_signal *s, uint8_t *data, size_t len, uint64_t raw);
/* Sign-extended raw value of a signed signal (raw unchanged for unsigned ones). */
int64_t owt_dbc_raw_signed(const struct owt_dbc_signal *s, uint64_t raw);
/* Physical value of raw: integer raw * factor + offset, or the float32/float64 that the raw
 * bits encode, then * factor + offset. */
double owt_dbc_raw_to_phys(const struct owt_dbc_signal *s, uint64_t raw);
/* Raw value for phys: (phys - offset) / factor rounded to nearest (ties away from zero),
 * saturated to the signal's [min|max] when one is given and always to the raw field's range.
 * Returns 0 and *raw; *saturated (may be NULL) = 1 when clamping happened. OWT_E_RANGE when
 * phys is not finite (*raw untouched). */
int owt_dbc_phys_to_raw(const struct owt_dbc_signal *s, double phys, uint64_t *raw, int *saturated);

/* 1 when s is present in this payload: not multiplexed, or its multiplexer chain (checked
 * iteratively up to the top) holds an enabling value; 0 otherwise (also when a multiplexer
 * does not fit in len). */
int owt_dbc_signal_active(const struct owt_dbc_message *m, const struct owt_dbc_signal *s,
                          const uint8_t *data, size_t len);

/* Decode s from a payload: OWT_E_RANGE when it does not fit, OWT_E_NOTFOUND when a
 * multiplexer deselects it; else 0 and *phys. */
int owt_dbc_decode(const struct owt_dbc_message *m, const struct owt_dbc_signal *s,
                   const uint8_t *data, size_t len, double *phys);
/* Encode phys into data (see owt_dbc_phys_to_raw for rounding and saturation; *saturated may
 * be NULL). OWT_E_RANGE when not finite or s does not fit (data untouched). The caller sets
 * multiplexer signals first; this does not check them. */
int owt_dbc_encode(const struct owt_dbc_signal *s, uint8_t *data, size_t len, double phys,
                   int *saturated);

#endif
