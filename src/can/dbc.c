/* dbc.c: the DBC reader. A bounded lexer (line numbers, `//` comments outside strings,
 * multi-line strings with \" escapes, CRLF) feeds a statement parser with no recursion;
 * SG_/BO_/BU_ end at the end of their line, the others at `;`. Unknown statements are
 * skipped up to their `;` or to the next line that starts with a known keyword. After the
 * whole file is read, long names, cycle times, frame formats and multiplexer parents are
 * resolved and the id index is sorted. The signal codec is in sigcodec.c. */
#include "owt/dbc.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dbc_impl.h"
#include "owt/frame.h"

/* ---- arena for strings ---- */

struct chunk {
    struct chunk *next;
    size_t used, cap;
    char data[];
};

static char *arena_alloc(struct owt_dbc *db, size_t n)
{
    struct chunk *c = db->arena;
    if (!c || c->cap - c->used < n) {
        size_t cap = n > 16384 ? n : 16384;
        c = malloc(sizeof *c + cap);
        if (!c)
            return NULL;
        c->next = db->arena;
        c->used = 0;
        c->cap = cap;
        db->arena = c;
    }
    char *p = c->data + c->used;
    c->used += n;
    return p;
}

static const char *arena_str(struct owt_dbc *db, const char *s, size_t n)
{
    char *p = arena_alloc(db, n + 1);
    if (!p)
        return NULL;
    memcpy(p, s, n);
    p[n] = 0;
    return p;
}

/* Grow *arr (of *n elements of size sz) by one zeroed element; NULL on failure. */
static void *grow(void *arr_p, size_t *n, size_t *cap, size_t sz)
{
    void **arr = arr_p;
    if (*n == *cap) {
        size_t nc = *cap ? 2 * *cap : 4;
        void *p = realloc(*arr, nc * sz);
        if (!p)
            return NULL;
        *arr = p;
        *cap = nc;
    }
    char *e = (char *)*arr + (*n)++ * sz;
    memset(e, 0, sz);
    return e;
}

/* ---- lexer ---- */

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
    struct tok cur;   /* the token at hand */
    int have;
    const char *file;
    struct owt_diag *d;
    int err;
};

static int is_punct(char c)
{
    return c == ':' || c == ';' || c == '|' || c == '@' || c == '(' || c == ')' || c == '[' ||
           c == ']' || c == ',';
}

static int is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

static void lex_next(struct lex *lx, struct tok *t)
{
    int nl = 0;
    for (;;) {
        while (lx->pos < lx->len && is_space(lx->s[lx->pos])) {
            if (lx->s[lx->pos] == '\n') {
                lx->line++;
                nl = 1;
            }
            lx->pos++;
        }
        if (lx->pos + 1 < lx->len && lx->s[lx->pos] == '/' && lx->s[lx->pos + 1] == '/') {
            while (lx->pos < lx->len && lx->s[lx->pos] != '\n')
                lx->pos++;
            continue;
        }
        break;
    }
    t->nl_before = nl;
    t->line = lx->line;
    if (lx->pos >= lx->len) {
        t->kind = TK_EOF;
        t->s = lx->s + lx->len;
        t->n = 0;
        return;
    }
    char c = lx->s[lx->pos];
    if (c == '"') {
        size_t st = ++lx->pos;
        while (lx->pos < lx->len && lx->s[lx->pos] != '"') {
            if (lx->s[lx->pos] == '\\' && lx->pos + 1 < lx->len)
                lx->pos++;
            if (lx->s[lx->pos] == '\n')
                lx->line++;
            lx->pos++;
        }
        if (lx->pos >= lx->len) {
            if (!lx->err)
                lx->err = owt_diag_set(lx->d, OWT_E_PARSE, lx->file, t->line,
                                       "unterminated string");
            t->kind = TK_EOF;
            t->s = lx->s + lx->len;
            t->n = 0;
            return;
        }
        t->kind = TK_STR;
        t->s = lx->s + st;
        t->n = lx->pos - st;
        lx->pos++;
        return;
    }
    if (is_punct(c)) {
        t->kind = TK_PUNCT;
        t->s = lx->s + lx->pos++;
        t->n = 1;
        return;
    }
    size_t st = lx->pos;
    while (lx->pos < lx->len) {
        char e = lx->s[lx->pos];
        if (is_space(e) || is_punct(e) || e == '"')
            break;
        if (e == '/' && lx->pos + 1 < lx->len && lx->s[lx->pos + 1] == '/')
            break;
        lx->pos++;
    }
    t->kind = TK_WORD;
    t->s = lx->s + st;
    t->n = lx->pos - st;
}

static const struct tok *peek(struct lex *lx)
{
    if (!lx->have) {
        lex_next(lx, &lx->cur);
        lx->have = 1;
    }
    return &lx->cur;
}

static struct tok take(struct lex *lx)
{
    struct tok t = *peek(lx);
    lx->have = 0;
    return t;
}

static int tok_is(const struct tok *t, const char *w)
{
    size_t n = strlen(w);
    return t->kind == TK_WORD && t->n == n && !memcmp(t->s, w, n);
}

static int tok_punct(const struct tok *t, char c)
{
    return t->kind == TK_PUNCT && t->s[0] == c;
}

static int fail(struct lex *lx, int line, const char *fmt, const char *what, size_t n)
{
    char buf[64];
    size_t k = n < sizeof buf - 1 ? n : sizeof buf - 1;
    memcpy(buf, what ? what : "", what ? k : 0);
    buf[what ? k : 0] = 0;
    if (!lx->err)
        lx->err = owt_diag_set(lx->d, OWT_E_PARSE, lx->file, line, fmt, buf);
    return lx->err;
}

static int expect_punct(struct lex *lx, char c, const char *ctx)
{
    struct tok t = take(lx);
    if (lx->err)
        return lx->err;
    if (!tok_punct(&t, c)) {
        char msg[96];
        snprintf(msg, sizeof msg, "%s: expected '%c', found '%%s'", ctx, c);
        return fail(lx, t.line, msg, t.kind == TK_EOF ? "end of file" : t.s,
                    t.kind == TK_EOF ? 11 : t.n);
    }
    return 0;
}

/* A number token: decimal integer or floating point, leading '+' allowed. */
static int tok_double(const struct tok *t, double *v)
{
    char buf[80];
    if (t->kind != TK_WORD || t->n == 0 || t->n >= sizeof buf)
        return -1;
    memcpy(buf, t->s, t->n);
    buf[t->n] = 0;
    char *end;
    errno = 0;
    *v = strtod(buf, &end);
    if (end != buf + t->n || end == buf)
        return -1;
    return 0;
}

static int tok_u64(const struct tok *t, uint64_t *v)
{
    char buf[32];
    if (t->kind != TK_WORD || t->n == 0 || t->n >= sizeof buf)
        return -1;
    size_t i = 0;
    if (t->s[0] == '+')
        i = 1;
    if (i >= t->n)
        return -1;
    uint64_t r = 0;
    for (; i < t->n; i++) {
        char c = t->s[i];
        if (c < '0' || c > '9')
            return -1;
        if (r > (UINT64_MAX - (uint64_t)(c - '0')) / 10)
            return -1;
        r = r * 10 + (uint64_t)(c - '0');
    }
    *v = r;
    return 0;
}

static int tok_i64(const struct tok *t, int64_t *v)
{
    struct tok u = *t;
    int neg = 0;
    if (u.n && u.kind == TK_WORD && u.s[0] == '-') {
        neg = 1;
        u.s++;
        u.n--;
    }
    uint64_t m;
    if (tok_u64(&u, &m))
        return -1;
    if (neg) {
        if (m > (uint64_t)INT64_MAX + 1)
            return -1;
        *v = m == (uint64_t)INT64_MAX + 1 ? INT64_MIN : -(int64_t)m;
    } else {
        if (m > (uint64_t)INT64_MAX)
            return -1;
        *v = (int64_t)m;
    }
    return 0;
}

/* Copy a string token into the arena, turning \" and \\ into " and \. */
static const char *str_copy(struct owt_dbc *db, const struct tok *t)
{
    char *p = arena_alloc(db, t->n + 1);
    if (!p)
        return NULL;
    size_t o = 0;
    for (size_t i = 0; i < t->n; i++) {
        if (t->s[i] == '\\' && i + 1 < t->n && (t->s[i + 1] == '"' || t->s[i + 1] == '\\'))
            i++;
        p[o++] = t->s[i];
    }
    p[o] = 0;
    return p;
}

static const char *tok_copy(struct owt_dbc *db, const struct tok *t)
{
    return t->kind == TK_STR ? str_copy(db, t) : arena_str(db, t->s, t->n);
}

static const char *const keywords[] = {
    "VERSION", "NS_", "BS_", "BU_", "BO_", "SG_", "CM_", "BA_DEF_", "BA_DEF_DEF_", "BA_",
    "VAL_", "VAL_TABLE_", "SIG_VALTYPE_", "SG_MUL_VAL_", "EV_", "BO_TX_BU_", "SIG_GROUP_",
    "BA_DEF_REL_", "BA_DEF_DEF_REL_", "BA_REL_", "ENVVAR_DATA_", "SGTYPE_", "SIG_TYPE_REF_",
    "BA_DEF_SGTYPE_", "BA_SGTYPE_", "SGTYPE_VAL_", "CAT_DEF_", "CAT_", "FILTER",
    "EV_DATA_", "BU_SG_REL_", "BU_EV_REL_", "BU_BO_REL_", "SIGTYPE_VALTYPE_", "NS_DESC_",
    NULL,
};

static int is_keyword(const struct tok *t)
{
    for (const char *const *k = keywords; *k; k++)
        if (tok_is(t, *k))
            return 1;
    return 0;
}

/* Skip to the end of an unknown or ignored statement: its `;`, or the next keyword at the
 * start of a line (a statement missing its `;` must not swallow the rest of the file). */
static void skip_statement(struct lex *lx)
{
    for (;;) {
        const struct tok *t = peek(lx);
        if (t->kind == TK_EOF || lx->err)
            return;
        if (t->nl_before && is_keyword(t))
            return;
        struct tok u = take(lx);
        if (tok_punct(&u, ';'))
            return;
    }
}

/* Skip the rest of the current line. */
static void skip_line(struct lex *lx)
{
    while (peek(lx)->kind != TK_EOF && !peek(lx)->nl_before && !lx->err)
        take(lx);
}

/* ---- the database ---- */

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

static int ht_put(struct owt_dbc *db, uint64_t h, uint32_t kind, uint32_t a, uint32_t b,
                  uint32_t c, uint32_t v)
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
#define HT_FIND(db, hh, kk, aa, bb, cc, eq_expr, out)                                       \
    do {                                                                                   \
        (out) = -1;                                                                        \
        if ((db)->ht_cap) {                                                                \
            size_t j_ = (size_t)(hh) & ((db)->ht_cap - 1);                                 \
            while ((db)->ht[j_].kind) {                                                    \
                const struct hslot *e_ = &(db)->ht[j_];                                    \
                if (e_->h == (hh) && e_->kind == (kk) && e_->a == (aa) && e_->b == (bb) &&  \
                    e_->c == (cc)) {                                                       \
                    uint32_t v = e_->v;                                                    \
                    if (eq_expr) {                                                         \
                        (out) = (long)v;                                                   \
                        break;                                                             \
                    }                                                                      \
                }                                                                          \
                j_ = (j_ + 1) & ((db)->ht_cap - 1);                                        \
            }                                                                              \
        }                                                                                  \
    } while (0)

static uint64_t h_msg(uint64_t dbc_id)
{
    return mix(dbc_id ^ ((uint64_t)H_MSG << 40));
}

static struct msg_build *find_msg_dbc_id(struct owt_dbc *db, uint64_t dbc_id)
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

static int in_msgs(const struct owt_dbc *db, const struct msg_build *mb)
{
    return mb >= db->msgs && mb < db->msgs + db->n_msgs;
}

static struct owt_dbc_signal *find_sig_short(struct owt_dbc *db, struct msg_build *mb,
                                             const struct tok *t)
{
    if (!in_msgs(db, mb))
        return NULL; /* the dropped orphan message is never referred to */
    size_t mi = (size_t)(mb - db->msgs);
    long k;
    HT_FIND(db, h_sig(mi, t->s, t->n), H_SIG, (uint32_t)mi, 0, 0,
            strlen(mb->m.signals[v].short_name) == t->n && !memcmp(mb->m.signals[v].short_name, t->s, t->n), k);
    return k < 0 ? NULL : &mb->m.signals[k];
}

static uint64_t h_def(const char *name)
{
    return mix(fnv(name, strlen(name)) ^ ((uint64_t)H_DEF << 40));
}

static struct attr_def *find_def(const struct owt_dbc *db, const char *name)
{
    long k;
    HT_FIND(db, h_def(name), H_DEF, 0, 0, 0, !strcmp(db->defs[v].name, name), k);
    return k < 0 ? NULL : &db->defs[k];
}

/* Set attribute name = value on object (obj, a, b) whose list is *arr; the last assignment
 * wins. */
static int add_attr(struct owt_dbc *db, struct owt_dbc_attr **arr, size_t *n, size_t *cap,
                    int obj, size_t a, size_t b, const char *name, const char *value)
{
    uint64_t h = mix(fnv(name, strlen(name)) ^ mix(((uint64_t)obj << 56) ^ ((uint64_t)a << 24) ^ b));
    long k;
    HT_FIND(db, h, H_ATTR, (uint32_t)obj, (uint32_t)a, (uint32_t)b, !strcmp((*arr)[v].name, name), k);
    if (k >= 0) {
        (*arr)[k].value = value;
        return 0;
    }
    struct owt_dbc_attr *e = grow(arr, n, cap, sizeof **arr);
    if (!e)
        return OWT_E_NOMEM;
    e->name = name;
    e->value = value;
    return ht_put(db, h, H_ATTR, (uint32_t)obj, (uint32_t)a, (uint32_t)b, (uint32_t)(*n - 1));
}

/* Parse "BO_ id name: size transmitter". */
static int parse_bo(struct owt_dbc *db, struct lex *lx, int line, struct msg_build **cur)
{
    struct tok t = take(lx);
    uint64_t id;
    if (tok_u64(&t, &id) || id > UINT32_MAX)
        return fail(lx, t.line, "BO_: bad message id '%s'", t.s, t.n);
    struct tok name = take(lx);
    if (name.kind != TK_WORD)
        return fail(lx, name.line, "BO_: expected a message name, found '%s'", name.s, name.n);
    /* "Name:" and "Name :" both occur */
    if (expect_punct(lx, ':', "BO_"))
        return lx->err;
    t = take(lx);
    uint64_t size;
    if (tok_u64(&t, &size) || size > 64)
        return fail(lx, t.line, "BO_: bad message size '%s' (0..64 bytes)", t.s, t.n);
    const char *tx = "";
    if (!peek(lx)->nl_before && peek(lx)->kind == TK_WORD) {
        struct tok w = take(lx);
        if (!tok_is(&w, "Vector__XXX"))
            tx = arena_str(db, w.s, w.n);
    }
    skip_line(lx);

    uint32_t fid;
    char idtxt[64];
    if (id & 0x80000000u) {
        if ((id & 0x7FFFFFFFu) > FRAME_EFF_MASK) {
            if (id == 0xC0000000u && name.n == 27 && !memcmp(name.s, "VECTOR__INDEPENDENT_SIG_MSG", 27)) {
                *cur = &db->orphan; /* pseudo message of unattached signals: parsed, not kept */
                db->orphan.m.short_name = db->orphan.m.name = "VECTOR__INDEPENDENT_SIG_MSG";
                db->orphan.m.dbc_id = (uint32_t)id;
                return 0;
            }
            snprintf(idtxt, sizeof idtxt, "0x%llx", (unsigned long long)(id & 0x7FFFFFFFu));
            char msg[160];
            snprintf(msg, sizeof msg, "extended frame id %s is more than 29 bits in message %%s", idtxt);
            return fail(lx, line, msg, name.s, name.n);
        }
        fid = FRAME_EFF | (uint32_t)(id & FRAME_EFF_MASK);
    } else {
        if (id > FRAME_SFF_MASK) {
            snprintf(idtxt, sizeof idtxt, "0x%llx", (unsigned long long)id);
            char msg[160];
            snprintf(msg, sizeof msg, "standard frame id %s is more than 11 bits in message %%s", idtxt);
            return fail(lx, line, msg, name.s, name.n);
        }
        fid = (uint32_t)id;
    }
    struct msg_build *mb = grow(&db->msgs, &db->n_msgs, &db->cap_msgs, sizeof *db->msgs);
    if (!mb)
        return lx->err = OWT_E_NOMEM;
    mb->m.id = fid;
    mb->m.dbc_id = (uint32_t)id;
    mb->m.short_name = mb->m.name = arena_str(db, name.s, name.n);
    mb->m.transmitter = tx ? tx : "";
    mb->m.comment = "";
    mb->m.size_B = (uint8_t)size;
    mb->m.line = line;
    if (!mb->m.short_name || !tx)
        return lx->err = OWT_E_NOMEM;
    *cur = mb;
    /* the first message with an id is the one found; duplicates are diagnosed at the end */
    if (!find_msg_dbc_id(db, id) &&
        ht_put(db, h_msg(id), H_MSG, (uint32_t)id, 0, 0, (uint32_t)(db->n_msgs - 1)))
        return lx->err = OWT_E_NOMEM;
    return 0;
}

static int parse_number(struct lex *lx, const char *ctx, double *v)
{
    struct tok t = take(lx);
    if (lx->err)
        return lx->err;
    if (tok_double(&t, v)) {
        char msg[96];
        snprintf(msg, sizeof msg, "%s: expected a number, found '%%s'", ctx);
        return fail(lx, t.line, msg, t.kind == TK_EOF ? "end of file" : t.s,
                    t.kind == TK_EOF ? 11 : t.n);
    }
    return 0;
}

/* Parse "SG_ name [M|mN|mNM] : start|len@order sign (factor,offset) [min|max] "unit" rx". */
static int parse_sg(struct owt_dbc *db, struct lex *lx, int line, struct msg_build *mb)
{
    struct tok name = take(lx);
    if (name.kind != TK_WORD)
        return fail(lx, name.line, "SG_: expected a signal name, found '%s'", name.s, name.n);
    if (!mb)
        return fail(lx, line, "SG_ %s outside a message (no BO_ before it)", name.s, name.n);
    if (in_msgs(db, mb) && !find_sig_short(db, mb, &name)) {
        size_t mi = (size_t)(mb - db->msgs);
        if (ht_put(db, h_sig(mi, name.s, name.n), H_SIG, (uint32_t)mi, 0, 0, (uint32_t)mb->m.n_signals))
            return lx->err = OWT_E_NOMEM;
    }
    struct owt_dbc_signal *s = grow(&mb->m.signals, &mb->m.n_signals, &mb->cap_signals,
                                    sizeof *mb->m.signals);
    if (!s)
        return lx->err = OWT_E_NOMEM;
    s->name = s->short_name = arena_str(db, name.s, name.n);
    s->mux_parent = -1;
    s->line = line;
    s->unit = s->comment = s->receivers = "";
    struct tok t = take(lx);
    if (t.kind == TK_WORD) { /* multiplexer indicator */
        /* a lone lower-case "m" (vw_pq.dbc) is read as the multiplexer "M" */
        if (t.n == 1 && (t.s[0] == 'M' || t.s[0] == 'm')) {
            s->is_mux_switch = 1;
        } else if (t.n >= 2 && t.s[0] == 'm') {
            size_t i = 1;
            uint64_t v = 0;
            while (i < t.n && t.s[i] >= '0' && t.s[i] <= '9' && v < (1ull << 59))
                v = v * 10 + (uint64_t)(t.s[i++] - '0');
            if (i == 1 || (i < t.n && !(i + 1 == t.n && t.s[i] == 'M')))
                return fail(lx, t.line, "SG_: bad multiplexer indicator '%s'", t.s, t.n);
            s->is_muxed = 1;
            s->is_mux_switch = i < t.n;
            struct owt_dbc_range *r = malloc(sizeof *r);
            if (!r)
                return lx->err = OWT_E_NOMEM;
            r->lo = r->hi = v;
            s->mux_ranges = r;
            s->n_mux_ranges = 1;
        } else {
            return fail(lx, t.line, "SG_: bad multiplexer indicator '%s'", t.s, t.n);
        }
        t = take(lx);
    }
    if (!tok_punct(&t, ':'))
        return fail(lx, t.line, "SG_: expected ':' after the signal name, found '%s'", t.s, t.n);
    double start, len, order;
    if (parse_number(lx, "SG_ start bit", &start) || expect_punct(lx, '|', "SG_") ||
        parse_number(lx, "SG_ length", &len) || expect_punct(lx, '@', "SG_"))
        return lx->err;
    /* "1+" / "0-" lex as one word; "1 +" as two */
    t = take(lx);
    if (t.kind != TK_WORD || (t.s[0] != '0' && t.s[0] != '1'))
        return fail(lx, t.line, "SG_: byte order must be @0 or @1, found '%s'", t.s, t.n);
    order = t.s[0] - '0';
    char sign;
    if (t.n == 2) {
        sign = t.s[1];
    } else if (t.n == 1) {
        struct tok u = take(lx);
        sign = u.kind == TK_WORD && u.n == 1 ? u.s[0] : '?';
    } else {
        sign = '?';
    }
    if (sign != '+' && sign != '-')
        return fail(lx, t.line, "SG_ %s: value type must be + or -", name.s, name.n);
    if (start < 0 || start > 511 || start != (double)(int)start)
        return fail(lx, line, "SG_ %s: start bit out of range 0..511", name.s, name.n);
    if (len < 1 || len > 64 || len != (double)(int)len)
        return fail(lx, line, "SG_ %s: length out of range 1..64 bits", name.s, name.n);
    s->start_bit = (uint16_t)start;
    s->length_bit = (uint8_t)len;
    s->order = (uint8_t)order;
    s->is_signed = sign == '-';
    if (expect_punct(lx, '(', "SG_") || parse_number(lx, "SG_ factor", &s->factor) ||
        expect_punct(lx, ',', "SG_") || parse_number(lx, "SG_ offset", &s->offset) ||
        expect_punct(lx, ')', "SG_") || expect_punct(lx, '[', "SG_") ||
        parse_number(lx, "SG_ minimum", &s->min) || expect_punct(lx, '|', "SG_") ||
        parse_number(lx, "SG_ maximum", &s->max) || expect_punct(lx, ']', "SG_"))
        return lx->err;
    t = take(lx);
    if (t.kind != TK_STR)
        return fail(lx, t.line, "SG_ %s: expected the unit string", name.s, name.n);
    s->unit = str_copy(db, &t);
    /* receivers: the rest of the line */
    const char *rx0 = NULL, *rx1 = NULL;
    while (!peek(lx)->nl_before && peek(lx)->kind != TK_EOF) {
        struct tok r = take(lx);
        if (!rx0)
            rx0 = r.s;
        rx1 = r.s + r.n;
    }
    s->receivers = rx0 ? arena_str(db, rx0, (size_t)(rx1 - rx0)) : "";
    if (!s->name || !s->unit || !s->receivers)
        return lx->err = OWT_E_NOMEM;
    return 0;
}

/* "CM_ [BU_ node | BO_ id | SG_ id sig | EV_ name] "text";" */
static int parse_cm(struct owt_dbc *db, struct lex *lx)
{
    struct tok t = take(lx);
    struct msg_build *mb = NULL;
    struct owt_dbc_signal *s = NULL;
    int net = 0, is_sig = 0;
    if (tok_is(&t, "BO_") || tok_is(&t, "SG_")) {
        int sig = is_sig = tok_is(&t, "SG_");
        struct tok id = take(lx);
        uint64_t v;
        if (tok_u64(&id, &v))
            return fail(lx, id.line, "CM_: bad message id '%s'", id.s, id.n);
        mb = find_msg_dbc_id(db, v);
        if (sig) {
            struct tok sn = take(lx);
            s = mb ? find_sig_short(db, mb, &sn) : NULL;
        }
        t = take(lx);
    } else if (tok_is(&t, "BU_") || tok_is(&t, "EV_")) {
        take(lx);
        t = take(lx);
    } else {
        net = 1;
    }
    if (t.kind != TK_STR)
        return fail(lx, t.line, "CM_: expected a string, found '%s'", t.s, t.n);
    const char *text = str_copy(db, &t);
    if (!text)
        return lx->err = OWT_E_NOMEM;
    if (net) {
        /* repeated network comments are concatenated (as cantools does) */
        if (db->comment[0]) {
            size_t a = strlen(db->comment), b = strlen(text);
            char *p = arena_alloc(db, a + b + 1);
            if (!p)
                return lx->err = OWT_E_NOMEM;
            memcpy(p, db->comment, a);
            memcpy(p + a, text, b + 1);
            text = p;
        }
        db->comment = text;
    } else if (s) {
        s->comment = text;
    } else if (mb && !is_sig) {
        mb->m.comment = text;
    }
    return expect_punct(lx, ';', "CM_");
}

static const char *const obj_names[] = {"", "BU_", "BO_", "SG_", "EV_"};

/* "BA_DEF_ [BU_|BO_|SG_|EV_] "name" TYPE params;" */
static int parse_ba_def(struct owt_dbc *db, struct lex *lx)
{
    struct tok t = take(lx);
    int obj = OBJ_NET;
    for (int k = 1; k <= 4; k++)
        if (tok_is(&t, obj_names[k])) {
            obj = k;
            t = take(lx);
        }
    if (t.kind != TK_STR)
        return fail(lx, t.line, "BA_DEF_: expected the attribute name string, found '%s'", t.s, t.n);
    const char *dname = str_copy(db, &t);
    if (!dname)
        return lx->err = OWT_E_NOMEM;
    int first = find_def(db, dname) == NULL;
    struct attr_def *def = grow(&db->defs, &db->n_defs, &db->cap_defs, sizeof *db->defs);
    if (!def)
        return lx->err = OWT_E_NOMEM;
    def->name = dname;
    def->obj = obj;
    if (first && ht_put(db, h_def(dname), H_DEF, 0, 0, 0, (uint32_t)(db->n_defs - 1)))
        return lx->err = OWT_E_NOMEM;
    struct tok ty = take(lx);
    if (tok_is(&ty, "ENUM")) {
        def->type = ATTR_ENUM;
        while (peek(lx)->kind == TK_STR || tok_punct(peek(lx), ',')) {
            struct tok e = take(lx);
            if (e.kind != TK_STR)
                continue;
            const char **lab = grow(&def->labels, &def->n_labels, &def->cap_labels, sizeof *def->labels);
            if (!lab)
                return lx->err = OWT_E_NOMEM;
            *lab = str_copy(db, &e);
        }
    } else if (tok_is(&ty, "INT") || tok_is(&ty, "HEX")) {
        def->type = ATTR_INT;
    } else if (tok_is(&ty, "FLOAT")) {
        def->type = ATTR_FLOAT;
    } else if (tok_is(&ty, "STRING")) {
        def->type = ATTR_STRING;
    } else {
        return fail(lx, ty.line, "BA_DEF_: unknown attribute type '%s'", ty.s, ty.n);
    }
    if (!def->name)
        return lx->err = OWT_E_NOMEM;
    skip_statement(lx); /* INT/FLOAT bounds: not needed (and may exceed int64) */
    return lx->err;
}

/* "BA_DEF_DEF_ "name" value;" */
static int parse_ba_def_def(struct owt_dbc *db, struct lex *lx)
{
    struct tok t = take(lx);
    if (t.kind != TK_STR)
        return fail(lx, t.line, "BA_DEF_DEF_: expected the attribute name string, found '%s'", t.s, t.n);
    struct tok v = take(lx);
    if (v.kind != TK_STR && v.kind != TK_WORD)
        return fail(lx, v.line, "BA_DEF_DEF_: expected a value, found '%s'", v.s, v.n);
    char name[256];
    size_t n = t.n < sizeof name - 1 ? t.n : sizeof name - 1;
    memcpy(name, t.s, n);
    name[n] = 0;
    struct attr_def *def = find_def(db, name);
    if (def) {
        def->def_value = tok_copy(db, &v);
        if (!def->def_value)
            return lx->err = OWT_E_NOMEM;
    }
    return expect_punct(lx, ';', "BA_DEF_DEF_");
}

/* "BA_ "name" [BU_ node | BO_ id | SG_ id sig | EV_ name] value;" */
static int parse_ba(struct owt_dbc *db, struct lex *lx)
{
    struct tok t = take(lx);
    if (t.kind != TK_STR)
        return fail(lx, t.line, "BA_: expected the attribute name string, found '%s'", t.s, t.n);
    const char *name = str_copy(db, &t);
    if (!name)
        return lx->err = OWT_E_NOMEM;
    struct tok o = take(lx);
    struct msg_build *mb = NULL;
    struct owt_dbc_signal *s = NULL;
    int obj = OBJ_NET;
    struct tok v = o;
    if (tok_is(&o, "BO_") || tok_is(&o, "SG_")) {
        obj = tok_is(&o, "BO_") ? OBJ_BO : OBJ_SG;
        struct tok id = take(lx);
        uint64_t n;
        if (tok_u64(&id, &n))
            return fail(lx, id.line, "BA_: bad message id '%s'", id.s, id.n);
        mb = find_msg_dbc_id(db, n);
        if (obj == OBJ_SG) {
            struct tok sn = take(lx);
            s = mb ? find_sig_short(db, mb, &sn) : NULL;
        }
        v = take(lx);
    } else if (tok_is(&o, "BU_") || tok_is(&o, "EV_")) {
        obj = OBJ_BU;
        take(lx);
        v = take(lx);
    }
    if (v.kind != TK_STR && v.kind != TK_WORD)
        return fail(lx, v.line, "BA_: expected a value, found '%s'", v.s, v.n);
    const char *value = tok_copy(db, &v);
    if (!value)
        return lx->err = OWT_E_NOMEM;
    int rc = 0;
    if (obj == OBJ_NET)
        rc = add_attr(db, &db->net_attrs, &db->n_net_attrs, &db->cap_net_attrs, OBJ_NET, 0, 0, name, value);
    else if (obj == OBJ_BO && mb)
        rc = add_attr(db, (struct owt_dbc_attr **)&mb->m.attrs, &mb->m.n_attrs, &mb->cap_attrs, OBJ_BO,
                      (size_t)(mb - db->msgs), 0, name, value);
    else if (obj == OBJ_SG && s) {
        struct sig_extra *x = &mb->extra[s - mb->m.signals];
        rc = add_attr(db, (struct owt_dbc_attr **)&s->attrs, &s->n_attrs, &x->cap_attrs, OBJ_SG,
                      (size_t)(mb - db->msgs), (size_t)(s - mb->m.signals), name, value);
    }
    if (rc)
        return lx->err = rc;
    return expect_punct(lx, ';', "BA_");
}

/* Read "value "label" ..." pairs up to ';' into a choice array. */
static int parse_pairs(struct owt_dbc *db, struct lex *lx, const char *ctx,
                       struct owt_dbc_choice **arr, size_t *n)
{
    size_t cap = 0;
    for (;;) {
        struct tok t = take(lx);
        if (lx->err)
            return lx->err;
        if (tok_punct(&t, ';'))
            return 0;
        int64_t v;
        double dv;
        if (tok_i64(&t, &v)) {
            if (tok_double(&t, &dv) || !(dv > -9.2e18 && dv < 9.2e18)) {
                char msg[96];
                snprintf(msg, sizeof msg, "%s: expected a value, found '%%s'", ctx);
                return fail(lx, t.line, msg, t.s, t.n);
            }
            v = (int64_t)dv;
        }
        struct tok l = take(lx);
        if (l.kind != TK_STR)
            return fail(lx, l.line, "value table: expected a label string, found '%s'", l.s, l.n);
        struct owt_dbc_choice *c = grow(arr, n, &cap, sizeof **arr);
        if (!c)
            return lx->err = OWT_E_NOMEM;
        c->value = v;
        c->label = str_copy(db, &l);
        if (!c->label)
            return lx->err = OWT_E_NOMEM;
    }
}

/* "VAL_ id sig pairs;" (or VAL_ for an environment variable: skipped). */
static int parse_val(struct owt_dbc *db, struct lex *lx)
{
    struct tok id = take(lx);
    uint64_t n;
    if (tok_u64(&id, &n)) {
        skip_statement(lx);
        return lx->err;
    }
    struct tok sn = take(lx);
    struct msg_build *mb = find_msg_dbc_id(db, n);
    struct owt_dbc_signal *s = mb ? find_sig_short(db, mb, &sn) : NULL;
    struct owt_dbc_choice *arr = NULL;
    size_t cnt = 0;
    int rc = parse_pairs(db, lx, "VAL_", &arr, &cnt);
    if (rc || !s) {
        free(arr);
        return rc;
    }
    free((void *)s->choices);
    s->choices = arr;
    s->n_choices = cnt;
    return 0;
}

static int parse_val_table(struct owt_dbc *db, struct lex *lx)
{
    struct tok name = take(lx);
    if (name.kind != TK_WORD)
        return fail(lx, name.line, "VAL_TABLE_: expected a table name, found '%s'", name.s, name.n);
    struct val_table *vt = grow(&db->tables, &db->n_tables, &db->cap_tables, sizeof *db->tables);
    if (!vt)
        return lx->err = OWT_E_NOMEM;
    vt->name = arena_str(db, name.s, name.n);
    if (!vt->name)
        return lx->err = OWT_E_NOMEM;
    return parse_pairs(db, lx, "VAL_TABLE_", &vt->choices, &vt->n_choices);
}

/* "SIG_VALTYPE_ id sig : 1|2;" */
static int parse_sig_valtype(struct owt_dbc *db, struct lex *lx)
{
    struct tok id = take(lx);
    uint64_t n, vt;
    if (tok_u64(&id, &n))
        return fail(lx, id.line, "SIG_VALTYPE_: bad message id '%s'", id.s, id.n);
    struct tok sn = take(lx);
    struct msg_build *mb = find_msg_dbc_id(db, n);
    struct owt_dbc_signal *s = mb ? find_sig_short(db, mb, &sn) : NULL;
    if (tok_punct(peek(lx), ':'))
        take(lx);
    struct tok v = take(lx);
    if (tok_u64(&v, &vt) || vt > 2)
        return fail(lx, v.line, "SIG_VALTYPE_: value type must be 0, 1 or 2, found '%s'", v.s, v.n);
    if (s) {
        s->valtype = (uint8_t)vt;
        if ((vt == 1 && s->length_bit != 32) || (vt == 2 && s->length_bit != 64))
            return fail(lx, v.line, "SIG_VALTYPE_: signal %s: float needs 32 bits, double 64",
                        sn.s, sn.n);
    }
    return expect_punct(lx, ';', "SIG_VALTYPE_");
}

/* "SG_MUL_VAL_ id sig muxsig lo-hi, lo-hi;" */
static int parse_sg_mul_val(struct owt_dbc *db, struct lex *lx)
{
    struct tok id = take(lx);
    uint64_t n;
    if (tok_u64(&id, &n))
        return fail(lx, id.line, "SG_MUL_VAL_: bad message id '%s'", id.s, id.n);
    struct tok sn = take(lx), mn = take(lx);
    struct msg_build *mb = find_msg_dbc_id(db, n);
    struct owt_dbc_signal *s = mb ? find_sig_short(db, mb, &sn) : NULL;
    struct owt_dbc_signal *mux = mb ? find_sig_short(db, mb, &mn) : NULL;
    if (mb && s && !mux)
        return fail(lx, mn.line, "SG_MUL_VAL_: no multiplexer signal %s in the message", mn.s, mn.n);
    struct sig_extra *x = s ? &mb->extra[s - mb->m.signals] : NULL;
    for (;;) {
        struct tok t = take(lx);
        if (lx->err)
            return lx->err;
        if (tok_punct(&t, ';'))
            return 0;
        if (tok_punct(&t, ','))
            continue;
        if (t.kind != TK_WORD)
            return fail(lx, t.line, "SG_MUL_VAL_: expected a range lo-hi, found '%s'", t.s, t.n);
        /* "3-5" is one word; "3 - 5" / "3 -5" are not written by any tool we know */
        const char *dash = memchr(t.s, '-', t.n);
        if (!dash)
            return fail(lx, t.line, "SG_MUL_VAL_: expected a range lo-hi, found '%s'", t.s, t.n);
        struct tok a = t, b = t;
        a.n = (size_t)(dash - t.s);
        b.s = dash + 1;
        b.n = t.n - a.n - 1;
        uint64_t lo, hi;
        if (tok_u64(&a, &lo) || tok_u64(&b, &hi) || lo > hi)
            return fail(lx, t.line, "SG_MUL_VAL_: bad range '%s'", t.s, t.n);
        if (!s)
            continue;
        if (!x->mul_val_seen) {
            /* SG_MUL_VAL_ replaces the mN value of the SG_ line */
            free((void *)s->mux_ranges);
            s->mux_ranges = NULL;
            s->n_mux_ranges = 0;
            x->cap_ranges = 0;
            x->mul_val_seen = 1;
        }
        s->is_muxed = 1;
        s->mux_parent = (int)(mux - mb->m.signals);
        struct owt_dbc_range *r = grow((struct owt_dbc_range **)&s->mux_ranges, &s->n_mux_ranges,
                                       &x->cap_ranges, sizeof *s->mux_ranges);
        if (!r)
            return lx->err = OWT_E_NOMEM;
        r->lo = lo;
        r->hi = hi;
    }
}

/* Keep sig_extra in step with the signal array (capacity follows the signals). */
static int sync_extra(struct msg_build *mb)
{
    if (mb->n_extra == mb->m.n_signals)
        return 0;
    struct sig_extra *x = realloc(mb->extra, mb->cap_signals * sizeof *x);
    if (!x)
        return OWT_E_NOMEM;
    mb->extra = x;
    while (mb->n_extra < mb->m.n_signals) {
        memset(&x[mb->n_extra], 0, sizeof *x);
        x[mb->n_extra].cap_ranges = mb->m.signals[mb->n_extra].n_mux_ranges;
        mb->n_extra++;
    }
    return 0;
}

static int parse_statements(struct owt_dbc *db, struct lex *lx)
{
    struct msg_build *cur = NULL;
    while (!lx->err) {
        struct tok t = take(lx);
        if (t.kind == TK_EOF)
            break;
        if (tok_punct(&t, ';'))
            continue;
        if (t.kind != TK_WORD)
            return fail(lx, t.line, "unexpected '%s' at the start of a statement",
                        t.s, t.kind == TK_STR ? 0 : t.n);
        int rc = 0;
        if (tok_is(&t, "BO_")) {
            rc = parse_bo(db, lx, t.line, &cur);
        } else if (tok_is(&t, "SG_")) {
            rc = parse_sg(db, lx, t.line, cur);
            if (!rc && cur)
                rc = sync_extra(cur);
        } else if (tok_is(&t, "VERSION")) {
            if (peek(lx)->kind == TK_STR)
                take(lx);
        } else if (tok_is(&t, "NS_")) {
            if (tok_punct(peek(lx), ':'))
                take(lx);
            /* the NS_ keyword list: one word per line, until a statement starts */
            for (;;) {
                const struct tok *p = peek(lx);
                if (p->kind != TK_WORD)
                    break;
                struct lex save = *lx;
                struct tok w = take(lx);
                const struct tok *q = peek(lx);
                if (q->kind == TK_EOF || q->nl_before) {
                    (void)w;
                    continue;
                }
                *lx = save;
                break;
            }
        } else if (tok_is(&t, "BS_") || tok_is(&t, "BU_")) {
            skip_line(lx);
        } else if (tok_is(&t, "CM_")) {
            rc = parse_cm(db, lx);
        } else if (tok_is(&t, "BA_DEF_")) {
            rc = parse_ba_def(db, lx);
        } else if (tok_is(&t, "BA_DEF_DEF_")) {
            rc = parse_ba_def_def(db, lx);
        } else if (tok_is(&t, "BA_")) {
            rc = parse_ba(db, lx);
        } else if (tok_is(&t, "VAL_")) {
            rc = parse_val(db, lx);
        } else if (tok_is(&t, "VAL_TABLE_")) {
            rc = parse_val_table(db, lx);
        } else if (tok_is(&t, "SIG_VALTYPE_")) {
            rc = parse_sig_valtype(db, lx);
        } else if (tok_is(&t, "SG_MUL_VAL_")) {
            rc = parse_sg_mul_val(db, lx);
        } else {
            skip_statement(lx); /* EV_, BO_TX_BU_, SIG_GROUP_, relation attributes, unknown */
        }
        if (rc && !lx->err)
            lx->err = rc;
    }
    return lx->err;
}

/* ---- after the file: resolve names, attributes, multiplexers, index ---- */

static const char *attr_lookup(const struct owt_dbc *db, const struct owt_dbc_attr *a, size_t n,
                               const char *name)
{
    const struct attr_def *def = find_def(db, name);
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

/* Heap sort of the message indices by frame id (no recursion, no global context). */
static void sift(const struct owt_dbc *db, size_t *a, size_t root, size_t n)
{
    for (;;) {
        size_t c = 2 * root + 1;
        if (c >= n)
            return;
        if (c + 1 < n && db->msgs[a[c + 1]].m.id > db->msgs[a[c]].m.id)
            c++;
        if (db->msgs[a[c]].m.id <= db->msgs[a[root]].m.id)
            return;
        size_t t = a[c];
        a[c] = a[root];
        a[root] = t;
        root = c;
    }
}

static void sort_ids(const struct owt_dbc *db, size_t *a, size_t n)
{
    for (size_t i = n / 2; i-- > 0;)
        sift(db, a, i, n);
    for (size_t end = n; end > 1; end--) {
        size_t t = a[0];
        a[0] = a[end - 1];
        a[end - 1] = t;
        sift(db, a, 0, end - 1);
    }
}

static int finish(struct owt_dbc *db, struct lex *lx)
{
    for (size_t i = 0; i < db->n_msgs; i++) {
        struct msg_build *mb = &db->msgs[i];
        struct owt_dbc_message *m = &mb->m;
        const char *v = attr_lookup(db, m->attrs, m->n_attrs, "SystemMessageLongSymbol");
        if (v && *v)
            m->name = v;
        v = attr_lookup(db, m->attrs, m->n_attrs, "GenMsgCycleTime");
        if (v) {
            char *end;
            double c = strtod(v, &end);
            m->cycle_time_ms = (end != v && c > 0 && c < 1e9) ? (int)c : 0;
        }
        v = attr_lookup(db, m->attrs, m->n_attrs, "VFrameFormat");
        if (v) {
            size_t n = strlen(v);
            if ((n >= 3 && !strcmp(v + n - 3, "_FD")) || !strcmp(v, "14") || !strcmp(v, "15"))
                m->is_fd = 1;
        }
        if (m->size_B > 8)
            m->is_fd = 1;
        v = attr_lookup(db, m->attrs, m->n_attrs, "CANFD_BRS");
        if (v && m->is_fd && (!strcmp(v, "1") || !strcmp(v, "Yes")))
            m->brs = 1;
        int top = -1;
        for (size_t k = 0; k < m->n_signals; k++)
            if (m->signals[k].is_mux_switch && !m->signals[k].is_muxed && top < 0)
                top = (int)k;
        for (size_t k = 0; k < m->n_signals; k++) {
            struct owt_dbc_signal *s = &m->signals[k];
            v = attr_lookup(db, s->attrs, s->n_attrs, "SystemSignalLongSymbol");
            if (v && *v)
                s->name = v;
            if (s->is_muxed && s->mux_parent < 0) {
                if (top < 0)
                    return fail(lx, s->line, "signal %s is multiplexed but its message has no multiplexer (M)",
                                s->short_name, strlen(s->short_name));
                s->mux_parent = top;
            }
            if (s->mux_parent == (int)k)
                return fail(lx, s->line, "signal %s is its own multiplexer", s->short_name,
                            strlen(s->short_name));
            unsigned msb = s->order == OWT_DBC_MOTOROLA ? (s->start_bit / 8u) * 8u + (7u - s->start_bit % 8u) : 0;
            unsigned last = s->order == OWT_DBC_MOTOROLA ? msb + s->length_bit - 1u
                                                         : s->start_bit + s->length_bit - 1u;
            if (last > 511)
                return fail(lx, s->line, "signal %s runs past byte 63", s->short_name,
                            strlen(s->short_name));
            s->first_byte = (uint16_t)(s->start_bit / 8u);
            s->last_byte = (uint16_t)(last / 8u);
        }
        /* a multiplexer chain must end: walk at most n_signals steps */
        for (size_t k = 0; k < m->n_signals; k++) {
            int p = m->signals[k].mux_parent;
            size_t steps = 0;
            while (p >= 0 && steps <= m->n_signals) {
                p = m->signals[p].mux_parent;
                steps++;
            }
            if (p >= 0)
                return fail(lx, m->signals[k].line, "signal %s: multiplexer cycle",
                            m->signals[k].short_name, strlen(m->signals[k].short_name));
        }
    }
    db->by_id = malloc((db->n_msgs ? db->n_msgs : 1) * sizeof *db->by_id);
    if (!db->by_id)
        return OWT_E_NOMEM;
    for (size_t i = 0; i < db->n_msgs; i++)
        db->by_id[i] = i;
    sort_ids(db, db->by_id, db->n_msgs);
    for (size_t i = 1; i < db->n_msgs; i++) {
        const struct owt_dbc_message *a = &db->msgs[db->by_id[i - 1]].m, *b = &db->msgs[db->by_id[i]].m;
        if (a->id == b->id) {
            const struct owt_dbc_message *late = a->line > b->line ? a : b, *early = a->line > b->line ? b : a;
            char msg[160];
            snprintf(msg, sizeof msg, "message %%s: frame id %lu already used by %s (line %d)",
                     (unsigned long)late->dbc_id, early->short_name, early->line);
            return fail(lx, late->line, msg, late->short_name, strlen(late->short_name));
        }
    }
    return 0;
}

int owt_dbc_parse(const char *text, size_t len, const char *name, struct owt_dbc **out,
                  struct owt_diag *d)
{
    *out = NULL;
    if (len > OWT_DBC_MAX_FILE_B)
        return owt_diag_set(d, OWT_E_PARSE, name, 0, "file larger than %u bytes", OWT_DBC_MAX_FILE_B);
    struct owt_dbc *db = calloc(1, sizeof *db);
    if (!db)
        return OWT_E_NOMEM;
    db->comment = "";
    struct lex lx = {.s = text, .len = len, .line = 1, .file = name, .d = d};
    int rc = parse_statements(db, &lx);
    if (!rc)
        rc = finish(db, &lx);
    if (rc) {
        if (rc == OWT_E_NOMEM)
            owt_diag_set(d, rc, name, lx.line, "out of memory");
        owt_dbc_free(&db);
        return rc;
    }
    /* the orphan pseudo message is not part of the database */
    *out = db;
    return 0;
}

int owt_dbc_load(const char *path, struct owt_dbc **out, struct owt_diag *d)
{
    *out = NULL;
    FILE *f = fopen(path, "rb");
    if (!f) {
        int e = -errno;
        owt_diag_set(d, e, path, 0, "cannot open: %s", strerror(-e));
        return e;
    }
    size_t cap = 65536, n = 0;
    char *buf = malloc(cap);
    int rc = 0;
    while (buf) {
        if (n == cap) {
            if (cap >= OWT_DBC_MAX_FILE_B + 1u) {
                rc = owt_diag_set(d, OWT_E_PARSE, path, 0, "file larger than %u bytes", OWT_DBC_MAX_FILE_B);
                break;
            }
            char *p = realloc(buf, cap * 2);
            if (!p) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = p;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0) {
            if (ferror(f))
                rc = owt_diag_set(d, -EIO, path, 0, "read error");
            break;
        }
    }
    fclose(f);
    if (!buf)
        return owt_diag_set(d, OWT_E_NOMEM, path, 0, "out of memory");
    if (!rc)
        rc = owt_dbc_parse(buf, n, path, out, d);
    free(buf);
    return rc;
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
    free(db->by_id);
    free(db->ht);
    while (db->arena) {
        struct chunk *c = db->arena;
        db->arena = c->next;
        free(c);
    }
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
    return attr_lookup(db, db->net_attrs, db->n_net_attrs, name);
}

const char *owt_dbc_msg_attr(const struct owt_dbc *db, const struct owt_dbc_message *m,
                             const char *name)
{
    return attr_lookup(db, m->attrs, m->n_attrs, name);
}

const char *owt_dbc_sig_attr(const struct owt_dbc *db, const struct owt_dbc_signal *s,
                             const char *name)
{
    return attr_lookup(db, s->attrs, s->n_attrs, name);
}

const char *owt_dbc_choice(const struct owt_dbc_signal *s, uint64_t raw)
{
    int64_t v = owt_dbc_raw_signed(s, raw);
    for (size_t i = 0; i < s->n_choices; i++)
        if (s->choices[i].value == v)
            return s->choices[i].label;
    return NULL;
}
