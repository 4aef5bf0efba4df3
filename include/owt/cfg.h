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

/* Field tables: one reader for the keys of a mapping. Each row names a key, its kind, the
 * offset of its value in the struct read into (double; int64_t for INT; int for BOOL and
 * ENUM, the choice's index; const char * for STRING, borrowed from the document), the
 * bounds (DOUBLE, INT) and the default (def, or def_s for STRING; with keep, the value
 * already in the struct). Rows are read in order with the typed getters above, so the
 * messages are theirs; the first error stops the reading. */
enum owt_cfg_field_kind {
    OWT_CFG_F_DOUBLE = 1,
    OWT_CFG_F_INT,
    OWT_CFG_F_BOOL,
    OWT_CFG_F_STRING,
    OWT_CFG_F_ENUM
};
struct owt_cfg_field {
    const char *key;
    enum owt_cfg_field_kind kind;
    size_t offset;
    double lo, hi;
    double def;
    const char *def_s;
    const char *const *choices; /* ENUM: NULL-terminated */
    int required;               /* OWT_CFG_REQUIRED or OWT_CFG_OPTIONAL */
    int keep;                   /* 1: the default is the struct's current value */
};
int owt_cfg_read_fields(const struct owt_cfg_node *map, const struct owt_cfg_field *fields,
                        size_t n, void *base, struct owt_diag *d);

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
int owt_csv_col(const struct owt_csv *t, const char *name); /* index or -1 */
const char *owt_csv_col_name(const struct owt_csv *t, size_t col);
double owt_csv_num(const struct owt_csv *t, size_t row, size_t col);
const char *owt_csv_text(const struct owt_csv *t, size_t row, size_t col);
/* Copy a named numeric column into out[0..rows-1] (at most max); OWT_E_CONFIG naming the file
 * when the column is missing or a cell is not a number. */
int owt_csv_column(const struct owt_csv *t, const char *name, double *out, size_t max,
                   struct owt_diag *d);

#endif
