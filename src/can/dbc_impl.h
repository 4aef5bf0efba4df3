/* dbc_impl.h: the DBC reader's private layout and helpers, shared by dbc.c (statements),
 * dbc_lex.c (lexer, arena), dbc_db.c (indexes, queries) and sigcodec.c (codec). */
#ifndef OWT_DBC_IMPL_H
#define OWT_DBC_IMPL_H

#include <stdint.h>

#include "owt/dbc.h"
#include "owt/err.h"

enum { OBJ_NET = 0, OBJ_BU = 1, OBJ_BO = 2, OBJ_SG = 3, OBJ_EV = 4 };
enum { ATTR_INT, ATTR_FLOAT, ATTR_STRING, ATTR_ENUM };

struct attr_def {
    const char *name;
    int obj;             /* OBJ_* the attribute applies to */
    int type;            /* ATTR_* */
    const char **labels; /* ENUM labels */
    size_t n_labels, cap_labels;
    const char *def_value; /* BA_DEF_DEF_, NULL when none */
};

struct val_table {
    const char *name;
    struct owt_dbc_choice *choices;
    size_t n_choices;
};

/* Parse-time capacities of a signal's arrays (the public struct holds pointer + count). */
struct sig_extra {
    size_t cap_attrs, cap_ranges;
    int mul_val_seen;
};

struct msg_build {
    struct owt_dbc_message m;
    size_t cap_signals, cap_attrs;
    struct sig_extra *extra; /* one per signal */
    size_t n_extra;
};

struct owt_dbc {
    struct msg_build *msgs;
    size_t n_msgs, cap_msgs;
    struct msg_build orphan; /* VECTOR__INDEPENDENT_SIG_MSG: parsed, then dropped */
    struct attr_def *defs;
    size_t n_defs, cap_defs;
    struct val_table *tables;
    size_t n_tables, cap_tables;
    struct owt_dbc_attr *net_attrs;
    size_t n_net_attrs, cap_net_attrs;
    struct owt_dbc_attr *node_long; /* BA_ "SystemNodeLongSymbol" BU_: name = BU_ name, value */
    size_t n_node_long, cap_node_long;
    const char *comment;
    size_t *by_id;    /* message indices sorted by frame id */
    struct hslot *ht; /* parse-time name/id hash (dbc.c) */
    size_t ht_cap, ht_n;
    struct chunk *arena;
};

/* ---- parse-time helpers (dbc_lex.c) ---- */

enum tok_kind { TK_EOF, TK_WORD, TK_STR, TK_PUNCT };

struct tok {
    enum tok_kind kind;
    const char *s; /* text (for TK_STR: between the quotes, escapes still in) */
    size_t n;
    int line;
    int nl_before; /* a line break separates it from the previous token */
};

struct lex {
    const char *s;
    size_t len, pos;
    int line;
    struct tok cur; /* the token at hand */
    int have;
    const char *file;
    struct owt_diag *d;
    int err;
};

struct chunk {
    struct chunk *next;
    size_t used, cap;
    char data[];
};

/* Arena strings live until owt_dbc_free(); grow() appends one zeroed element. */
char *owt_dbci_alloc(struct owt_dbc *db, size_t n);
const char *owt_dbci_str(struct owt_dbc *db, const char *s, size_t n);
void *owt_dbci_grow(void *arr_p, size_t *n, size_t *cap, size_t sz);
void owt_dbci_arena_free(struct owt_dbc *db);
const struct tok *owt_dbci_peek(struct lex *lx);
struct tok owt_dbci_take(struct lex *lx);
int owt_dbci_is(const struct tok *t, const char *w); /* the word w */
int owt_dbci_punct(const struct tok *t, char c);     /* the punctuation c */
/* Record the first error (printf-style; control bytes in the result become '?'); returns
 * lx->err. Token text, which is not NUL-terminated, goes in as "%.*s" with TOKA(tok): at
 * most OWT_DBCI_TOK_SHOWN bytes of it. Input text is only ever an argument, never the format. */
int owt_dbci_fail(struct lex *lx, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
#define OWT_DBCI_TOK_SHOWN 63
static inline int owt_dbci_tokw(size_t n)
{
    return n < OWT_DBCI_TOK_SHOWN ? (int)n : OWT_DBCI_TOK_SHOWN;
}
#define TOKA(t) owt_dbci_tokw((t).n), (t).s
int owt_dbci_expect(struct lex *lx, char c, const char *ctx);
int owt_dbci_double(const struct tok *t, double *v); /* 0 or -1 */
int owt_dbci_u64(const struct tok *t, uint64_t *v);
int owt_dbci_i64(const struct tok *t, int64_t *v);
const char *owt_dbci_strcopy(struct owt_dbc *db, const struct tok *t); /* unescapes \" \\ */
const char *owt_dbci_tokcopy(struct owt_dbc *db, const struct tok *t);
void owt_dbci_skip_statement(struct lex *lx);
void owt_dbci_skip_line(struct lex *lx);

/* ---- indexes and queries (dbc_db.c) ---- */

int owt_dbci_index_msg(struct owt_dbc *db, uint32_t dbc_id, size_t idx);
int owt_dbci_index_sig(struct owt_dbc *db, size_t msg, const char *name, size_t n, size_t idx);
int owt_dbci_index_def(struct owt_dbc *db, const char *name, size_t idx);
struct msg_build *owt_dbci_find_msg(struct owt_dbc *db, uint64_t dbc_id);
int owt_dbci_in_msgs(const struct owt_dbc *db, const struct msg_build *mb);
struct owt_dbc_signal *owt_dbci_find_sig(struct owt_dbc *db, struct msg_build *mb,
                                         const struct tok *t);
struct attr_def *owt_dbci_find_def(const struct owt_dbc *db, const char *name);
int owt_dbci_add_attr(struct owt_dbc *db, struct owt_dbc_attr **arr, size_t *n, size_t *cap,
                      int obj, size_t a, size_t b, const char *name, const char *value);
/* Value of attribute name among a[0..n), else its default; ENUM indices become labels. */
const char *owt_dbci_attr_lookup(const struct owt_dbc *db, const struct owt_dbc_attr *a, size_t n,
                                 const char *name);

/* ---- after the last statement (dbc_resolve.c) ---- */

/* Long names, cycle times, frame formats, multiplexer parents, signal spans and the sorted
 * id index (db->by_id); a problem is reported through lx (0 or a negative code). */
int owt_dbci_resolve(struct owt_dbc *db, struct lex *lx);

#endif
