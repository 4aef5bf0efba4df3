/* cfg.h: configuration documents (YAML, through libyaml) and numeric tables (CSV).
 *
 * A document is parsed once into a tree of nodes that remember their file and line, so
 * every error can name both. A mapping value tagged `!include other.yaml` is replaced by the
 * root of that file (path relative to the including file). An included file must resolve
 * (symbolic links followed) below the top file's directory or below the configured root
 * ($OWT_CONFIG_ROOT, else the project's config/ as built); anything else, and an include
 * loop, is an error naming the including file and line. Error messages quote values only
 * through owt_cfg_quote() (short, printable), never a file's contents. Numeric keys must end in a unit
 * suffix (STYLE 5.7: `_m`, `_s`, `_Hz`, `_Nm`, `_kgpm`, `_ratio`, ...); the getters enforce it.
 * Every lookup marks the node used; owt_cfg_check_unused() then reports the first key that no
 * module read (a typo in a key must not pass silently).
 *
 * Not RT-safe: allocates. Load at start-up only. */
#ifndef OWT_CFG_H
#define OWT_CFG_H

#include <stddef.h>
#include <stdint.h>

#include "owt/err.h"

struct owt_cfg;
struct owt_cfg_node;

enum owt_cfg_kind { OWT_CFG_SCALAR = 1, OWT_CFG_MAP, OWT_CFG_SEQ };

/* Load path. On failure *out is NULL, d names file, line and reason; returns OWT_E_CONFIG
 * (syntax, bad include) or -errno (cannot open). */
int owt_cfg_load(const char *path, struct owt_cfg **out, struct owt_diag *d);
/* Parse text in memory; name is used in messages; includes resolve against the cwd. */
int owt_cfg_parse(const char *text, size_t len, const char *name, struct owt_cfg **out,
                  struct owt_diag *d);
void owt_cfg_free(struct owt_cfg **c); /* NULL-safe, clears *c */

const struct owt_cfg_node *owt_cfg_root(const struct owt_cfg *c);

/* Child of a mapping by key; key may be a dotted path ("soil.layers"). NULL when absent or
 * when map is not a mapping. Marks the node (and its key) used. */
const struct owt_cfg_node *owt_cfg_child(const struct owt_cfg_node *map, const char *key);
enum owt_cfg_kind owt_cfg_kind(const struct owt_cfg_node *n);
size_t owt_cfg_len(const struct owt_cfg_node *n); /* entries or items */
const struct owt_cfg_node *owt_cfg_item(const struct owt_cfg_node *n,
                                        size_t i);                    /* seq item, or map value i */
const char *owt_cfg_key_at(const struct owt_cfg_node *map, size_t i); /* NULL if not a map */
const char *owt_cfg_scalar(const struct owt_cfg_node *n);             /* NULL if not a scalar */
int owt_cfg_line(const struct owt_cfg_node *n);
const char *owt_cfg_file(const struct owt_cfg_node *n);
void owt_cfg_mark_used(const struct owt_cfg_node *n); /* whole subtree */

/* Record an error about node n in d ("file:line: msg"); returns OWT_E_CONFIG. */
int owt_cfg_error(const struct owt_cfg_node *n, struct owt_diag *d, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Text s fit for an error message (at most 40 bytes, printable ASCII, "..." when cut) in
 * buf; returns buf. Values from a file are never echoed whole. */
const char *owt_cfg_quote(const char *s, char *buf, size_t size);

/* True when key ends in a recognised unit suffix (or a dimensionless one). */
int owt_cfg_key_has_unit(const char *key);

/* Typed getters. When the key is absent: OWT_CFG_REQUIRED gives OWT_E_CONFIG ("missing key"),
 * otherwise *out = def and 0 is returned. Numbers are parsed with strtod/strtoll and must be
 * finite and inside [lo, hi] (else OWT_E_CONFIG naming the line). */
#define OWT_CFG_REQUIRED 1
#define OWT_CFG_OPTIONAL 0
int owt_cfg_get_double(const struct owt_cfg_node *map, const char *key, int required, double def,
                       double lo, double hi, double *out, struct owt_diag *d);
int owt_cfg_get_int(const struct owt_cfg_node *map, const char *key, int required, int64_t def,
                    int64_t lo, int64_t hi, int64_t *out, struct owt_diag *d);
int owt_cfg_get_bool(const struct owt_cfg_node *map, const char *key, int required, int def,
                     int *out, struct owt_diag *d);
/* *out borrows from the document (valid until owt_cfg_free). */
int owt_cfg_get_string(const struct owt_cfg_node *map, const char *key, int required,
                       const char *def, const char **out, struct owt_diag *d);
/* One of the NULL-terminated choices; *out = its index. */
int owt_cfg_get_enum(const struct owt_cfg_node *map, const char *key, int required, int def,
                     const char *const *choices, int *out, struct owt_diag *d);
/* A flow or block sequence of numbers, at most max of them; *n = count. */
int owt_cfg_get_doubles(const struct owt_cfg_node *map, const char *key, int required, double *out,
                        size_t max, size_t *n, struct owt_diag *d);
/* A path relative to the file that holds the key, made absolute (or cwd-relative). */
int owt_cfg_get_path(const struct owt_cfg_node *map, const char *key, int required, char *buf,
                     size_t size, struct owt_diag *d);

/* Field tables: the one reader of a mapping's keys, used by every module. Each row names a
 * key, its kind, the offset of its value in the struct read into, the bounds (numbers), the
 * default (def, or def_s for STRING and TEXT; with keep, the value already in the struct)
 * and whether the key is required. Rows are read in order with the typed getters above, so
 * the messages are theirs (file, line, reason); the first error stops the reading. Rows are
 * written with the OWT_CFG_* row macros below, which check the member's type at compile
 * time. */
enum owt_cfg_field_kind {
    OWT_CFG_F_DOUBLE = 1, /* double; times scale when scale != 0 */
    OWT_CFG_F_INT,        /* int64_t */
    OWT_CFG_F_BOOL,       /* int: 0 or 1 */
    OWT_CFG_F_STRING,     /* const char *, borrowed from the document */
    OWT_CFG_F_ENUM,       /* int (or an enum of its size): the index of the choice */
    OWT_CFG_F_INT32,      /* int */
    OWT_CFG_F_UINT64,     /* uint64_t */
    OWT_CFG_F_UINT32,     /* uint32_t */
    OWT_CFG_F_PATH,       /* char[size]: owt_cfg_get_path(); "" when optional and absent */
    OWT_CFG_F_TEXT,       /* char[size]: the string copied (an error when it does not fit) */
};
struct owt_cfg_field {
    const char *key;
    enum owt_cfg_field_kind kind;
    size_t offset;
    double lo, hi; /* numbers: the accepted range, in the key's unit */
    double def;
    const char *def_s;
    const char *const *choices; /* ENUM: NULL-terminated */
    int required;               /* OWT_CFG_REQUIRED or OWT_CFG_OPTIONAL */
    int keep;                   /* 1: the default is the struct's current value */
    double scale; /* DOUBLE: the struct holds value * scale (a key in degrees read into radians);
                     with keep the default is the struct's value / scale. 0: as read */
    size_t size;  /* PATH, TEXT: the size of the char array */
};
/* The rows of a table t (an array) as the arguments (fields, n). */
#define OWT_CFG_TABLE(t) (t), (sizeof(t) / sizeof((t)[0]))
int owt_cfg_read_fields(const struct owt_cfg_node *map, const struct owt_cfg_field *fields,
                        size_t n, void *base, struct owt_diag *d);
/* The row of key in a table, NULL when it has none. */
const struct owt_cfg_field *owt_cfg_field_find(const struct owt_cfg_field *fields, size_t n,
                                               const char *key);
/* OWT_E_CONFIG naming the first key of map that is in none of the n_tables tables
 * (tables[i], lens[i]), "unknown key 'k' in what"; 0 when all are known. For a mapping
 * whose keys are read depending on one of them (wind: by kind). */
int owt_cfg_check_keys(const struct owt_cfg_node *map, const struct owt_cfg_field *const *tables,
                       const size_t *lens, size_t n_tables, const char *what, struct owt_diag *d);

/* Row macros. T is the struct type read into, m its member. A number's kind follows the
 * member's type (double, int64_t, uint64_t or size_t as wide, uint32_t, int); another type does not
 * compile. _KEEP: the default is the member's value; _REQ: the key is required. */
// clang-format off
#define OWT_CFG_NUM_KIND_(x)                                                                       \
    _Generic((x),                                                                                  \
        double: OWT_CFG_F_DOUBLE,                                                                  \
        int64_t: OWT_CFG_F_INT,                                                                    \
        uint64_t: OWT_CFG_F_UINT64,                                                                \
        uint32_t: OWT_CFG_F_UINT32,                                                                \
        int: OWT_CFG_F_INT32)
// clang-format on
/* offsetof(T, m), and a compile error when m is not of type C */
#define OWT_CFG_AT_(T, m, C) (offsetof(T, m) + 0 * sizeof(&((T *)0)->m == (C *)0))
#define OWT_CFG_ROW_(k, knd, off, lo_, hi_, def_, defs_, ch_, req_, keep_, sc_, sz_)               \
    {                                                                                              \
        .key = (k), .kind = (knd), .offset = (off), .lo = (lo_), .hi = (hi_), .def = (def_),       \
        .def_s = (defs_), .choices = (ch_), .required = (req_), .keep = (keep_), .scale = (sc_),   \
        .size = (sz_)                                                                              \
    }
#define OWT_CFG_NUM(T, k, m, lo, hi, def)                                                          \
    OWT_CFG_ROW_(k, OWT_CFG_NUM_KIND_(((T *)0)->m), offsetof(T, m), lo, hi, def, NULL, NULL,       \
                 OWT_CFG_OPTIONAL, 0, 0, 0)
#define OWT_CFG_NUM_KEEP(T, k, m, lo, hi)                                                          \
    OWT_CFG_ROW_(k, OWT_CFG_NUM_KIND_(((T *)0)->m), offsetof(T, m), lo, hi, 0, NULL, NULL,         \
                 OWT_CFG_OPTIONAL, 1, 0, 0)
#define OWT_CFG_NUM_REQ(T, k, m, lo, hi)                                                           \
    OWT_CFG_ROW_(k, OWT_CFG_NUM_KIND_(((T *)0)->m), offsetof(T, m), lo, hi, 0, NULL, NULL,         \
                 OWT_CFG_REQUIRED, 0, 0, 0)
/* a double read in the key's unit (bounds, default) and held as value * scale */
#define OWT_CFG_SCALED(T, k, m, lo, hi, def, sc)                                                   \
    OWT_CFG_ROW_(k, OWT_CFG_F_DOUBLE, OWT_CFG_AT_(T, m, double), lo, hi, def, NULL, NULL,          \
                 OWT_CFG_OPTIONAL, 0, sc, 0)
#define OWT_CFG_SCALED_KEEP(T, k, m, lo, hi, sc)                                                   \
    OWT_CFG_ROW_(k, OWT_CFG_F_DOUBLE, OWT_CFG_AT_(T, m, double), lo, hi, 0, NULL, NULL,            \
                 OWT_CFG_OPTIONAL, 1, sc, 0)
#define OWT_CFG_SCALED_REQ(T, k, m, lo, hi, sc)                                                    \
    OWT_CFG_ROW_(k, OWT_CFG_F_DOUBLE, OWT_CFG_AT_(T, m, double), lo, hi, 0, NULL, NULL,            \
                 OWT_CFG_REQUIRED, 0, sc, 0)
#define OWT_CFG_BOOL(T, k, m, def)                                                                 \
    OWT_CFG_ROW_(k, OWT_CFG_F_BOOL, OWT_CFG_AT_(T, m, int), 0, 0, def, NULL, NULL,                 \
                 OWT_CFG_OPTIONAL, 0, 0, 0)
#define OWT_CFG_BOOL_KEEP(T, k, m)                                                                 \
    OWT_CFG_ROW_(k, OWT_CFG_F_BOOL, OWT_CFG_AT_(T, m, int), 0, 0, 0, NULL, NULL, OWT_CFG_OPTIONAL, \
                 1, 0, 0)
#define OWT_CFG_STR(T, k, m, def)                                                                  \
    OWT_CFG_ROW_(k, OWT_CFG_F_STRING, OWT_CFG_AT_(T, m, const char *), 0, 0, 0, def, NULL,         \
                 OWT_CFG_OPTIONAL, 0, 0, 0)
#define OWT_CFG_STR_REQ(T, k, m)                                                                   \
    OWT_CFG_ROW_(k, OWT_CFG_F_STRING, OWT_CFG_AT_(T, m, const char *), 0, 0, 0, NULL, NULL,        \
                 OWT_CFG_REQUIRED, 0, 0, 0)
/* ENUM members: int or an enum type as wide (checked) */
#define OWT_CFG_ENUM_AT_(T, m)                                                                     \
    (offsetof(T, m) + 0 * sizeof(char[sizeof(((T *)0)->m) == sizeof(int) ? 1 : -1]))
#define OWT_CFG_ENUM(T, k, m, choices, def)                                                        \
    OWT_CFG_ROW_(k, OWT_CFG_F_ENUM, OWT_CFG_ENUM_AT_(T, m), 0, 0, def, NULL, choices,              \
                 OWT_CFG_OPTIONAL, 0, 0, 0)
#define OWT_CFG_ENUM_KEEP(T, k, m, choices)                                                        \
    OWT_CFG_ROW_(k, OWT_CFG_F_ENUM, OWT_CFG_ENUM_AT_(T, m), 0, 0, 0, NULL, choices,                \
                 OWT_CFG_OPTIONAL, 1, 0, 0)
#define OWT_CFG_ENUM_REQ(T, k, m, choices)                                                         \
    OWT_CFG_ROW_(k, OWT_CFG_F_ENUM, OWT_CFG_ENUM_AT_(T, m), 0, 0, 0, NULL, choices,                \
                 OWT_CFG_REQUIRED, 0, 0, 0)
/* PATH, TEXT: m is a char array (another element type does not compile) */
#define OWT_CFG_CHARS_AT_(T, m)                                                                    \
    (offsetof(T, m) + 0 * sizeof(char[_Generic(((T *)0)->m, char * : 1)]))
#define OWT_CFG_PATH(T, k, m, req)                                                                 \
    OWT_CFG_ROW_(k, OWT_CFG_F_PATH, OWT_CFG_CHARS_AT_(T, m), 0, 0, 0, NULL, NULL, req, 0, 0,       \
                 sizeof(((T *)0)->m))
/* the member's path when the key is absent */
#define OWT_CFG_PATH_KEEP(T, k, m)                                                                 \
    OWT_CFG_ROW_(k, OWT_CFG_F_PATH, OWT_CFG_CHARS_AT_(T, m), 0, 0, 0, NULL, NULL,                  \
                 OWT_CFG_OPTIONAL, 1, 0, sizeof(((T *)0)->m))
#define OWT_CFG_TEXT_KEEP(T, k, m)                                                                 \
    OWT_CFG_ROW_(k, OWT_CFG_F_TEXT, OWT_CFG_CHARS_AT_(T, m), 0, 0, 0, NULL, NULL,                  \
                 OWT_CFG_OPTIONAL, 1, 0, sizeof(((T *)0)->m))
#define OWT_CFG_TEXT(T, k, m, def)                                                                 \
    OWT_CFG_ROW_(k, OWT_CFG_F_TEXT, OWT_CFG_CHARS_AT_(T, m), 0, 0, 0, def, NULL, OWT_CFG_OPTIONAL, \
                 0, 0, sizeof(((T *)0)->m))
#define OWT_CFG_TEXT_REQ(T, k, m)                                                                  \
    OWT_CFG_ROW_(k, OWT_CFG_F_TEXT, OWT_CFG_CHARS_AT_(T, m), 0, 0, 0, NULL, NULL,                  \
                 OWT_CFG_REQUIRED, 0, 0, sizeof(((T *)0)->m))

/* Override a scalar by dotted path ("soil.damping_ratio=0.08"), as from --set. Creates no
 * new keys: an unknown path is OWT_E_NOTFOUND. Errors about the new value then name
 * "--set soil.damping_ratio=0.08" (owt_cfg_file(), line 0) instead of the file. */
int owt_cfg_set(struct owt_cfg *c, const char *assignment, struct owt_diag *d);

/* OWT_E_CONFIG naming the first mapping key never looked up, 0 when all were used. */
int owt_cfg_check_unused(const struct owt_cfg *c, struct owt_diag *d);

/* ---- CSV tables: one header row, comma-separated, numeric cells (text cells kept as text,
 * their numeric value NaN). Lines starting with '#' are comments. */
struct owt_csv;
int owt_csv_load(const char *path, struct owt_csv **out, struct owt_diag *d);
void owt_csv_free(struct owt_csv **t);
size_t owt_csv_rows(const struct owt_csv *t);
size_t owt_csv_cols(const struct owt_csv *t);
int owt_csv_line(const struct owt_csv *t, size_t row); /* source line, 0 if none */
const char *owt_csv_path(const struct owt_csv *t);
int owt_csv_col(const struct owt_csv *t, const char *name); /* index, or OWT_E_NOTFOUND */
const char *owt_csv_col_name(const struct owt_csv *t, size_t col);
double owt_csv_num(const struct owt_csv *t, size_t row, size_t col);
const char *owt_csv_text(const struct owt_csv *t, size_t row, size_t col);
/* Copy a named numeric column into out[0..rows-1] (at most max); OWT_E_CONFIG naming the file
 * when the column is missing or a cell is not a number. */
int owt_csv_column(const struct owt_csv *t, const char *name, double *out, size_t max,
                   struct owt_diag *d);

#endif
