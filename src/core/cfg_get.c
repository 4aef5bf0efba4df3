/* cfg_get.c: typed getters of configuration values (owt/cfg.h): the unit-suffix rule,
 * number and bound checks, and the field-table reader every module's configuration goes
 * through. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cfg_impl.h"

/* Unit suffixes accepted on numeric keys (STYLE 5.7), longest first where one ends another. */
static const char *const unit_suffixes[] = {
    "_m",    "_s",     "_ms",     "_us",     "_ns",    "_Hz",    "_kg",    "_N",     "_Nm",
    "_Pa",   "_kPa",   "_W",      "_J",      "_rad",   "_deg",   "_radps", "_degps", "_rpm",
    "_mps",  "_mps2",  "_radps2", "_kgpm",   "_kgpm3", "_kgm2",  "_Npm",   "_Npm2",  "_Npm3",
    "_Nspm", "_Nspm2", "_Nsm",    "_Nmprad", "_Nm2",   "_m2",    "_m3",    "_m4",    "_K",
    "_V",    "_A",     "_bit",    "_bits",   "_bytes", "_ratio", "_frac",  "_coef",  "_count",
    "_n",    "_seed",  "_index",  "_id",     "_exp",   "_pct",   "_dB",    "_ticks", "_per_s",
    "_gain", "_kbps",  "_prio",   NULL,
};

int owt_cfg_key_has_unit(const char *key)
{
    if (!key)
        return 0;
    size_t kl = strlen(key);
    for (const char *const *s = unit_suffixes; *s; s++) {
        size_t sl = strlen(*s);
        if (kl > sl && !strcmp(key + kl - sl, *s))
            return 1;
    }
    return 0;
}

/* Last path component of a dotted key. */
static const char *last_key(const char *key)
{
    const char *dot = strrchr(key, '.');
    return dot ? dot + 1 : key;
}

static int get_scalar(const struct owt_cfg_node *map, const char *key, int required, int numeric,
                      const struct owt_cfg_node **node, struct owt_diag *d)
{
    /* the error codes are returned as constants, not through owt_diag_set(), so that a
     * caller's analysis (clang-tidy, one file at a time) sees *node set whenever 0 is returned */
    *node = NULL;
    if (numeric && !owt_cfg_key_has_unit(last_key(key))) {
        owt_diag_set(d, OWT_E_UNIT, owt_cfg_file(map), owt_cfg_line(map),
                     "key '%s' has no unit suffix (e.g. _m, _s, _Hz, _ratio)", key);
        return OWT_E_UNIT;
    }
    const struct owt_cfg_node *n = owt_cfg_child(map, key);
    if (!n) {
        if (!required)
            return 1;
        owt_cfg_error(map, d, "missing key '%s'", key);
        return OWT_E_CONFIG;
    }
    if (n->kind != OWT_CFG_SCALAR) {
        owt_cfg_error(n, d, "'%s' must be a single value", key);
        return OWT_E_CONFIG;
    }
    *node = n;
    return 0;
}

/* The value of an optional key that is absent is its default: get_scalar, then either the
 * default (size bytes at def) copied to out and 0, or 1 with *node the scalar to parse
 * (< 0: the error). The preamble of every typed getter. */
static int get_or_default(const struct owt_cfg_node *map, const char *key, int required,
                          int numeric, const void *def, void *out, size_t size,
                          const struct owt_cfg_node **node, struct owt_diag *d)
{
    int rc = get_scalar(map, key, required, numeric, node, d);
    if (rc < 0)
        return rc;
    if (rc > 0) {
        memcpy(out, def, size);
        return 0;
    }
    return 1;
}
/* get_or_default for a default def of out's type (another type does not compile) */
#define GET_OR_DEFAULT(map, key, req, numeric, def, out, node, d)                                  \
    get_or_default(map, key, req, numeric, &(def), out,                                            \
                   sizeof *(out) + 0 * sizeof(&(def) == (out)), node, d)

static int parse_double(const struct owt_cfg_node *n, const char *key, double *v,
                        struct owt_diag *d)
{
    char *end;
    errno = 0;
    *v = strtod(n->text, &end);
    while (*end == ' ' || *end == '\t')
        end++;
    char q[48];
    if (end == n->text || *end != '\0' || errno == ERANGE || !isfinite(*v))
        return owt_cfg_error(n, d, "'%s': '%s' is not a finite number", key,
                             owt_cfg_quote(n->text, q, sizeof q));
    return 0;
}

int owt_cfg_get_double(const struct owt_cfg_node *map, const char *key, int required, double def,
                       double lo, double hi, double *out, struct owt_diag *d)
{
    const struct owt_cfg_node *n;
    int rc = GET_OR_DEFAULT(map, key, required, 1, def, out, &n, d);
    if (rc <= 0)
        return rc;
    double v;
    if ((rc = parse_double(n, key, &v, d)))
        return rc;
    if (v < lo || v > hi)
        return owt_cfg_error(n, d, "'%s' = %g is outside [%g, %g]", key, v, lo, hi);
    *out = v;
    return 0;
}

int owt_cfg_get_int(const struct owt_cfg_node *map, const char *key, int required, int64_t def,
                    int64_t lo, int64_t hi, int64_t *out, struct owt_diag *d)
{
    const struct owt_cfg_node *n;
    int rc = GET_OR_DEFAULT(map, key, required, 1, def, out, &n, d);
    if (rc <= 0)
        return rc;
    char *end;
    errno = 0;
    long long v = strtoll(n->text, &end, 0);
    char q[48];
    if (end == n->text || *end != '\0' || errno == ERANGE)
        return owt_cfg_error(n, d, "'%s': '%s' is not an integer", key,
                             owt_cfg_quote(n->text, q, sizeof q));
    if (v < lo || v > hi)
        return owt_cfg_error(n, d, "'%s' = %lld is outside [%lld, %lld]", key, v, (long long)lo,
                             (long long)hi);
    *out = v;
    return 0;
}

int owt_cfg_get_bool(const struct owt_cfg_node *map, const char *key, int required, int def,
                     int *out, struct owt_diag *d)
{
    const struct owt_cfg_node *n;
    int rc = GET_OR_DEFAULT(map, key, required, 0, def, out, &n, d);
    if (rc <= 0)
        return rc;
    static const char *const yes[] = {"true", "yes", "on", "1", NULL};
    static const char *const no[] = {"false", "no", "off", "0", NULL};
    for (int i = 0; yes[i]; i++) {
        if (!strcmp(n->text, yes[i])) {
            *out = 1;
            return 0;
        }
        if (!strcmp(n->text, no[i])) {
            *out = 0;
            return 0;
        }
    }
    char q[48];
    return owt_cfg_error(n, d, "'%s': '%s' is not a boolean (true/false)", key,
                         owt_cfg_quote(n->text, q, sizeof q));
}

int owt_cfg_get_string(const struct owt_cfg_node *map, const char *key, int required,
                       const char *def, const char **out, struct owt_diag *d)
{
    const struct owt_cfg_node *n;
    int rc = GET_OR_DEFAULT(map, key, required, 0, def, out, &n, d);
    if (rc <= 0)
        return rc;
    *out = n->text;
    return 0;
}

int owt_cfg_get_enum(const struct owt_cfg_node *map, const char *key, int required, int def,
                     const char *const *choices, int *out, struct owt_diag *d)
{
    const struct owt_cfg_node *n;
    int rc = GET_OR_DEFAULT(map, key, required, 0, def, out, &n, d);
    if (rc <= 0)
        return rc;
    char list[256] = "";
    for (int i = 0; choices[i]; i++) {
        if (!strcmp(n->text, choices[i])) {
            *out = i;
            return 0;
        }
        size_t l = strlen(list);
        snprintf(list + l, sizeof list - l, "%s%s", i ? ", " : "", choices[i]);
    }
    char q[48];
    return owt_cfg_error(n, d, "'%s': '%s' is not one of: %s", key,
                         owt_cfg_quote(n->text, q, sizeof q), list);
}

/* An integer bound given as a double, inside [lo, hi] (2^63 and above: INT64_MAX). */
static int64_t int_bound(double v, int64_t lo, int64_t hi)
{
    if (!(v > (double)lo))
        return lo;
    if (v >= 9223372036854775807.0)
        return hi;
    return (int64_t)v < hi ? (int64_t)v : hi;
}

static int read_int(const struct owt_cfg_node *map, const struct owt_cfg_field *f, void *v,
                    struct owt_diag *d)
{
    int64_t cur = 0, lo = int_bound(f->lo, INT64_MIN, INT64_MAX);
    int64_t hi = int_bound(f->hi, INT64_MIN, INT64_MAX);
    if (f->kind == OWT_CFG_F_INT32) {
        cur = *(int *)v;
        lo = lo < INT_MIN ? INT_MIN : lo;
        hi = hi > INT_MAX ? INT_MAX : hi;
    } else if (f->kind == OWT_CFG_F_UINT32) {
        cur = *(uint32_t *)v;
        lo = lo < 0 ? 0 : lo;
        hi = hi > UINT32_MAX ? UINT32_MAX : hi;
    } else if (f->kind == OWT_CFG_F_UINT64) {
        cur = *(uint64_t *)v > INT64_MAX ? INT64_MAX : (int64_t) * (uint64_t *)v;
        lo = lo < 0 ? 0 : lo;
    } else {
        cur = *(int64_t *)v;
    }
    int64_t x = 0;
    int rc = owt_cfg_get_int(map, f->key, f->required, f->keep ? cur : int_bound(f->def, lo, hi),
                             lo, hi, &x, d);
    if (rc)
        return rc;
    if (f->kind == OWT_CFG_F_INT32)
        *(int *)v = (int)x;
    else if (f->kind == OWT_CFG_F_UINT32)
        *(uint32_t *)v = (uint32_t)x;
    else if (f->kind == OWT_CFG_F_UINT64)
        *(uint64_t *)v = (uint64_t)x;
    else
        *(int64_t *)v = x;
    return 0;
}

static int read_double(const struct owt_cfg_node *map, const struct owt_cfg_field *f, double *v,
                       struct owt_diag *d)
{
    double def = f->keep ? (f->scale != 0 ? *v / f->scale : *v) : f->def, x = def;
    int rc = owt_cfg_get_double(map, f->key, f->required, def, f->lo, f->hi, &x, d);
    if (rc)
        return rc;
    *v = f->scale != 0 ? x * f->scale : x;
    return 0;
}

/* TEXT: the string copied into the member's array. */
static int read_text(const struct owt_cfg_node *map, const struct owt_cfg_field *f, char *v,
                     struct owt_diag *d)
{
    const char *s;
    int rc = owt_cfg_get_string(map, f->key, f->required, f->keep ? v : f->def_s, &s, d);
    if (rc || s == v)
        return rc;
    if (!s)
        s = "";
    size_t len = strlen(s);
    if (len >= f->size) {
        char q[48];
        return owt_cfg_error(owt_cfg_child(map, f->key), d, "'%s': '%s' is too long (max %zu)",
                             f->key, owt_cfg_quote(s, q, sizeof q), f->size - 1);
    }
    memcpy(v, s, len + 1);
    return 0;
}

static int read_field(const struct owt_cfg_node *map, const struct owt_cfg_field *f, void *v,
                      struct owt_diag *d)
{
    switch (f->kind) {
    case OWT_CFG_F_DOUBLE:
        return read_double(map, f, v, d);
    case OWT_CFG_F_INT:
    case OWT_CFG_F_INT32:
    case OWT_CFG_F_UINT64:
    case OWT_CFG_F_UINT32:
        return read_int(map, f, v, d);
    case OWT_CFG_F_BOOL:
        return owt_cfg_get_bool(map, f->key, f->required, f->keep ? *(int *)v : (int)f->def, v, d);
    case OWT_CFG_F_STRING:
        return owt_cfg_get_string(map, f->key, f->required, f->keep ? *(const char **)v : f->def_s,
                                  v, d);
    case OWT_CFG_F_ENUM:
        return owt_cfg_get_enum(map, f->key, f->required, f->keep ? *(int *)v : (int)f->def,
                                f->choices, v, d);
    case OWT_CFG_F_PATH:
        if (f->keep && !f->required && !owt_cfg_child(map, f->key))
            return 0;
        return owt_cfg_get_path(map, f->key, f->required, v, f->size, d);
    case OWT_CFG_F_TEXT:
        return read_text(map, f, v, d);
    default:
        return owt_diag_set(d, OWT_E_CONFIG, owt_cfg_file(map), owt_cfg_line(map),
                            "'%s': unknown field kind", f->key);
    }
}

int owt_cfg_read_fields(const struct owt_cfg_node *map, const struct owt_cfg_field *fields,
                        size_t n, void *base, struct owt_diag *d)
{
    int rc = 0;
    for (size_t i = 0; rc == 0 && i < n; i++)
        rc = read_field(map, &fields[i], (char *)base + fields[i].offset, d);
    return rc;
}

const struct owt_cfg_field *owt_cfg_field_find(const struct owt_cfg_field *fields, size_t n,
                                               const char *key)
{
    for (size_t i = 0; key && i < n; i++)
        if (!strcmp(fields[i].key, key))
            return &fields[i];
    return NULL;
}

int owt_cfg_check_keys(const struct owt_cfg_node *map, const struct owt_cfg_field *const *tables,
                       const size_t *lens, size_t n_tables, const char *what, struct owt_diag *d)
{
    for (size_t i = 0; i < owt_cfg_len(map); i++) {
        const char *key = owt_cfg_key_at(map, i);
        size_t t = 0;
        while (t < n_tables && !owt_cfg_field_find(tables[t], lens[t], key))
            t++;
        char q[48];
        if (t == n_tables)
            return owt_cfg_error(owt_cfg_item(map, i), d, "unknown key '%s' in %s",
                                 owt_cfg_quote(key, q, sizeof q), what);
    }
    return 0;
}

int owt_cfg_get_doubles(const struct owt_cfg_node *map, const char *key, int required, double *out,
                        size_t max, size_t *count, struct owt_diag *d)
{
    *count = 0;
    if (!owt_cfg_key_has_unit(last_key(key)))
        return owt_diag_set(d, OWT_E_UNIT, owt_cfg_file(map), owt_cfg_line(map),
                            "key '%s' has no unit suffix", key);
    const struct owt_cfg_node *n = owt_cfg_child(map, key);
    if (!n)
        return required ? owt_cfg_error(map, d, "missing key '%s'", key) : 0;
    if (n->kind != OWT_CFG_SEQ)
        return owt_cfg_error(n, d, "'%s' must be a list of numbers", key);
    if (n->n > max)
        return owt_cfg_error(n, d, "'%s' has %zu values, at most %zu allowed", key, n->n, max);
    for (size_t i = 0; i < n->n; i++) {
        const struct owt_cfg_node *it = n->kids[i];
        if (it->kind != OWT_CFG_SCALAR)
            return owt_cfg_error(it, d, "'%s'[%zu] must be a number", key, i);
        int rc = parse_double(it, key, &out[i], d);
        if (rc)
            return rc;
        ((struct owt_cfg_node *)it)->used = 1;
    }
    *count = n->n;
    return 0;
}

int owt_cfg_get_path(const struct owt_cfg_node *map, const char *key, int required, char *buf,
                     size_t size, struct owt_diag *d)
{
    const char *rel;
    int rc = owt_cfg_get_string(map, key, required, NULL, &rel, d);
    if (rc)
        return rc;
    if (!rel) {
        if (size)
            buf[0] = '\0';
        return 0;
    }
    const struct owt_cfg_node *n = owt_cfg_child(map, key);
    char dir[1024];
    cfg_dir_of(n->file, dir, sizeof dir); /* a --set value: relative to the file that had the key */
    int w = rel[0] == '/' ? snprintf(buf, size, "%s", rel) : snprintf(buf, size, "%s%s", dir, rel);
    if (w < 0 || (size_t)w >= size)
        return owt_cfg_error(n, d, "'%s': path too long", key);
    return 0;
}
