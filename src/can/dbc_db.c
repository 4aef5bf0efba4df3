/* dbc_db.c: the DBC database's indexes and queries: the parse-time hash of ids, names and
 * attributes (so loading is linear in the number of statements), attribute resolution
 * with BA_DEF_DEF_ defaults and ENUM labels, the public lookups, and freeing. */
#include <stdlib.h>
#include <string.h>

#include "dbc_impl.h"
#include "owt/frame.h"

/* Name and id lookups during the parse go through one open-addressing hash table, so a
 * large or hostile file costs O(n), not O(n^2), in its statements. */
struct hslot {
    uint64_t h;
    uint32_t kind, a, b, c, v; /* kind 0 = empty; v = index of the item found */
};
enum { H_MSG = 1, H_SIG, H_DEF, H_ATTR };

static uint64_t mix(uint64_t x)
{
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdULL;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ULL;
    x ^= x >> 33;
    return x;
}

static uint64_t fnv(const char *s, size_t n)
{
    uint64_t h = 1469598103934665603ULL;
    for (size_t i = 0; i < n; i++) {
        h ^= (uint8_t)s[i];
        h *= 1099511628211ULL;
    }
    return h;
}

static int ht_put(struct owt_dbc *db, uint64_t h, uint32_t kind, uint32_t a, uint32_t b, uint32_t c,
                  uint32_t v)
{
    if ((db->ht_n + 1) * 2 > db->ht_cap) {
        size_t nc = db->ht_cap ? db->ht_cap * 2 : 1024;
        struct hslot *t = calloc(nc, sizeof *t);
        if (!t)
            return OWT_E_NOMEM;
        for (size_t i = 0; i < db->ht_cap; i++) {
            if (!db->ht[i].kind)
                continue;
            size_t j = (size_t)db->ht[i].h & (nc - 1);
            while (t[j].kind)
                j = (j + 1) & (nc - 1);
            t[j] = db->ht[i];
        }
        free(db->ht);
        db->ht = t;
        db->ht_cap = nc;
    }
    size_t j = (size_t)h & (db->ht_cap - 1);
    while (db->ht[j].kind)
        j = (j + 1) & (db->ht_cap - 1);
    db->ht[j] = (struct hslot){h, kind, a, b, c, v};
    db->ht_n++;
    return 0;
}

/* First slot index matching (h, kind, a, b, c) for which eq(v) holds, or -1. */
#define HT_FIND(db, hh, kk, aa, bb, cc, eq_expr, out)                                              \
    do {                                                                                           \
        (out) = -1;                                                                                \
        if ((db)->ht_cap) {                                                                        \
            size_t j_ = (size_t)(hh) & ((db)->ht_cap - 1);                                         \
            while ((db)->ht[j_].kind) {                                                            \
                const struct hslot *e_ = &(db)->ht[j_];                                            \
                if (e_->h == (hh) && e_->kind == (kk) && e_->a == (aa) && e_->b == (bb) &&         \
                    e_->c == (cc)) {                                                               \
                    uint32_t v = e_->v;                                                            \
                    if (eq_expr) {                                                                 \
                        (out) = (long)v;                                                           \
                        break;                                                                     \
                    }                                                                              \
                }                                                                                  \
                j_ = (j_ + 1) & ((db)->ht_cap - 1);                                                \
            }                                                                                      \
        }                                                                                          \
    } while (0)

static uint64_t h_msg(uint64_t dbc_id)
{
    return mix(dbc_id ^ ((uint64_t)H_MSG << 40));
}

struct msg_build *owt_dbci_find_msg(struct owt_dbc *db, uint64_t dbc_id)
{
    long k;
    if (dbc_id > UINT32_MAX)
        return NULL;
    HT_FIND(db, h_msg(dbc_id), H_MSG, (uint32_t)dbc_id, 0, 0, 1, k);
    return k < 0 ? NULL : &db->msgs[k];
}

static uint64_t h_sig(size_t msg, const char *s, size_t n)
{
    return mix(fnv(s, n) ^ mix(msg + ((uint64_t)H_SIG << 40)));
}

int owt_dbci_in_msgs(const struct owt_dbc *db, const struct msg_build *mb)
{
    return mb >= db->msgs && mb < db->msgs + db->n_msgs;
}

struct owt_dbc_signal *owt_dbci_find_sig(struct owt_dbc *db, struct msg_build *mb,
                                         const struct tok *t)
{
    if (!owt_dbci_in_msgs(db, mb))
        return NULL; /* the dropped orphan message is never referred to */
    size_t mi = (size_t)(mb - db->msgs);
    long k;
    HT_FIND(db, h_sig(mi, t->s, t->n), H_SIG, (uint32_t)mi, 0, 0,
            strlen(mb->m.signals[v].short_name) == t->n &&
                !memcmp(mb->m.signals[v].short_name, t->s, t->n),
            k);
    return k < 0 ? NULL : &mb->m.signals[k];
}

static uint64_t h_def(const char *name)
{
    return mix(fnv(name, strlen(name)) ^ ((uint64_t)H_DEF << 40));
}

struct attr_def *owt_dbci_find_def(const struct owt_dbc *db, const char *name)
{
    long k;
    HT_FIND(db, h_def(name), H_DEF, 0, 0, 0, !strcmp(db->defs[v].name, name), k);
    return k < 0 ? NULL : &db->defs[k];
}

int owt_dbci_index_msg(struct owt_dbc *db, uint32_t dbc_id, size_t idx)
{
    if (owt_dbci_find_msg(db, dbc_id))
        return 0; /* the first message with an id is the one found; duplicates fail later */
    return ht_put(db, h_msg(dbc_id), H_MSG, dbc_id, 0, 0, (uint32_t)idx);
}

int owt_dbci_index_sig(struct owt_dbc *db, size_t msg, const char *name, size_t n, size_t idx)
{
    return ht_put(db, h_sig(msg, name, n), H_SIG, (uint32_t)msg, 0, 0, (uint32_t)idx);
}

int owt_dbci_index_def(struct owt_dbc *db, const char *name, size_t idx)
{
    return ht_put(db, h_def(name), H_DEF, 0, 0, 0, (uint32_t)idx);
}

/* Set attribute name = value on object (obj, a, b) whose list is *arr; the last assignment
 * wins. */
int owt_dbci_add_attr(struct owt_dbc *db, struct owt_dbc_attr **arr, size_t *n, size_t *cap,
                      int obj, size_t a, size_t b, const char *name, const char *value)
{
    uint64_t h =
        mix(fnv(name, strlen(name)) ^ mix(((uint64_t)obj << 56) ^ ((uint64_t)a << 24) ^ b));
    long k;
    HT_FIND(db, h, H_ATTR, (uint32_t)obj, (uint32_t)a, (uint32_t)b, !strcmp((*arr)[v].name, name),
            k);
    if (k >= 0) {
        (*arr)[k].value = value;
        return 0;
    }
    struct owt_dbc_attr *e = owt_dbci_grow(arr, n, cap, sizeof **arr);
    if (!e)
        return OWT_E_NOMEM;
    e->name = name;
    e->value = value;
    return ht_put(db, h, H_ATTR, (uint32_t)obj, (uint32_t)a, (uint32_t)b, (uint32_t)(*n - 1));
}

const char *owt_dbci_attr_lookup(const struct owt_dbc *db, const struct owt_dbc_attr *a, size_t n,
                                 const char *name)
{
    const struct attr_def *def = owt_dbci_find_def(db, name);
    const char *v = NULL;
    for (size_t i = 0; i < n; i++)
        if (!strcmp(a[i].name, name))
            v = a[i].value;
    if (!v)
        v = def ? def->def_value : NULL;
    if (v && def && def->type == ATTR_ENUM) {
        char *end;
        long k = strtol(v, &end, 10);
        if (*v && !*end && k >= 0 && (size_t)k < def->n_labels)
            return def->labels[k];
    }
    return v;
}

static void free_msg(struct msg_build *mb)
{
    for (size_t k = 0; k < mb->m.n_signals; k++) {
        free((void *)mb->m.signals[k].mux_ranges);
        free((void *)mb->m.signals[k].choices);
        free((void *)mb->m.signals[k].attrs);
    }
    free(mb->m.signals);
    free((void *)mb->m.attrs);
    free(mb->extra);
}

void owt_dbc_free(struct owt_dbc **pdb)
{
    if (!pdb || !*pdb)
        return;
    struct owt_dbc *db = *pdb;
    for (size_t i = 0; i < db->n_msgs; i++)
        free_msg(&db->msgs[i]);
    free_msg(&db->orphan);
    free(db->msgs);
    for (size_t i = 0; i < db->n_defs; i++)
        free(db->defs[i].labels);
    free(db->defs);
    for (size_t i = 0; i < db->n_tables; i++)
        free(db->tables[i].choices);
    free(db->tables);
    free(db->net_attrs);
    free(db->node_long);
    free(db->by_id);
    free(db->ht);
    owt_dbci_arena_free(db);
    free(db);
    *pdb = NULL;
}

/* ---- lookups ---- */

size_t owt_dbc_n_messages(const struct owt_dbc *db)
{
    return db->n_msgs;
}

const struct owt_dbc_message *owt_dbc_message_at(const struct owt_dbc *db, size_t i)
{
    return i < db->n_msgs ? &db->msgs[i].m : NULL;
}

const char *owt_dbc_comment(const struct owt_dbc *db)
{
    return db->comment;
}

const struct owt_dbc_message *owt_dbc_find_id(const struct owt_dbc *db, uint32_t id)
{
    id &= FRAME_EFF | FRAME_EFF_MASK;
    size_t lo = 0, hi = db->n_msgs;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        uint32_t v = db->msgs[db->by_id[mid]].m.id;
        if (v == id)
            return &db->msgs[db->by_id[mid]].m;
        if (v < id)
            lo = mid + 1;
        else
            hi = mid;
    }
    return NULL;
}

const struct owt_dbc_message *owt_dbc_find_message(const struct owt_dbc *db, const char *name)
{
    for (size_t i = 0; i < db->n_msgs; i++)
        if (!strcmp(db->msgs[i].m.name, name) || !strcmp(db->msgs[i].m.short_name, name))
            return &db->msgs[i].m;
    return NULL;
}

const struct owt_dbc_signal *owt_dbc_find_signal(const struct owt_dbc_message *m, const char *name)
{
    for (size_t i = 0; i < m->n_signals; i++)
        if (!strcmp(m->signals[i].name, name) || !strcmp(m->signals[i].short_name, name))
            return &m->signals[i];
    return NULL;
}

size_t owt_dbc_signal_index(const struct owt_dbc_message *m, const struct owt_dbc_signal *s)
{
    return (size_t)(s - m->signals);
}

const char *owt_dbc_net_attr(const struct owt_dbc *db, const char *name)
{
    return owt_dbci_attr_lookup(db, db->net_attrs, db->n_net_attrs, name);
}

const char *owt_dbc_msg_attr(const struct owt_dbc *db, const struct owt_dbc_message *m,
                             const char *name)
{
    return owt_dbci_attr_lookup(db, m->attrs, m->n_attrs, name);
}

const char *owt_dbc_sig_attr(const struct owt_dbc *db, const struct owt_dbc_signal *s,
                             const char *name)
{
    return owt_dbci_attr_lookup(db, s->attrs, s->n_attrs, name);
}

const char *owt_dbc_choice(const struct owt_dbc_signal *s, uint64_t raw)
{
    int64_t v = owt_dbc_raw_signed(s, raw);
    for (size_t i = 0; i < s->n_choices; i++)
        if (s->choices[i].value == v)
            return s->choices[i].label;
    return NULL;
}
