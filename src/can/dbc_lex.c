/* dbc_lex.c: the DBC lexer and the parse-time allocation helpers (private to the DBC
 * reader; declared in dbc_impl.h). Tokens carry their line and whether a line break
 * precedes them, which is how BU_/BO_/SG_ statements end; strings may span lines and keep
 * their \\" escapes until copied; `//` starts a comment outside strings. No recursion, no
 * allocation per token. */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dbc_impl.h"

/* ---- arena for strings ---- */

char *owt_dbci_alloc(struct owt_dbc *db, size_t n)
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

const char *owt_dbci_str(struct owt_dbc *db, const char *s, size_t n)
{
    char *p = owt_dbci_alloc(db, n + 1);
    if (!p)
        return NULL;
    memcpy(p, s, n);
    p[n] = 0;
    return p;
}

/* Grow *arr (of *n elements of size sz) by one zeroed element; NULL on failure. */
void *owt_dbci_grow(void *arr_p, size_t *n, size_t *cap, size_t sz)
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
                lx->err =
                    owt_diag_set(lx->d, OWT_E_PARSE, lx->file, t->line, "unterminated string");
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

const struct tok *owt_dbci_peek(struct lex *lx)
{
    if (!lx->have) {
        lex_next(lx, &lx->cur);
        lx->have = 1;
    }
    return &lx->cur;
}

struct tok owt_dbci_take(struct lex *lx)
{
    struct tok t = *owt_dbci_peek(lx);
    lx->have = 0;
    return t;
}

int owt_dbci_is(const struct tok *t, const char *w)
{
    size_t n = strlen(w);
    return t->kind == TK_WORD && t->n == n && !memcmp(t->s, w, n);
}

int owt_dbci_punct(const struct tok *t, char c)
{
    return t->kind == TK_PUNCT && t->s[0] == c;
}

int owt_dbci_fail(struct lex *lx, int line, const char *fmt, ...)
{
    if (lx->err)
        return lx->err;
    char msg[sizeof lx->d->msg];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    for (char *p = msg; *p; p++)
        if ((unsigned char)*p < 0x20 || *p == 0x7f)
            *p = '?';
    lx->err = owt_diag_set(lx->d, OWT_E_PARSE, lx->file, line, "%s", msg);
    return lx->err;
}

int owt_dbci_expect(struct lex *lx, char c, const char *ctx)
{
    struct tok t = owt_dbci_take(lx);
    if (lx->err)
        return lx->err;
    if (!owt_dbci_punct(&t, c)) {
        if (t.kind == TK_EOF)
            return owt_dbci_fail(lx, t.line, "%s: expected '%c', found end of file", ctx, c);
        return owt_dbci_fail(lx, t.line, "%s: expected '%c', found '%.*s'", ctx, c, TOKA(t));
    }
    return 0;
}

/* A number token: decimal integer or floating point, leading '+' allowed. */
int owt_dbci_double(const struct tok *t, double *v)
{
    char buf[80];
    if (t->kind != TK_WORD || t->n == 0 || t->n >= sizeof buf)
        return OWT_E_PARSE;
    memcpy(buf, t->s, t->n);
    buf[t->n] = 0;
    char *end;
    errno = 0;
    *v = strtod(buf, &end);
    if (end != buf + t->n || end == buf)
        return OWT_E_PARSE;
    return 0;
}

int owt_dbci_u64(const struct tok *t, uint64_t *v)
{
    char buf[32];
    if (t->kind != TK_WORD || t->n == 0 || t->n >= sizeof buf)
        return OWT_E_PARSE;
    size_t i = 0;
    if (t->s[0] == '+')
        i = 1;
    if (i >= t->n)
        return OWT_E_PARSE;
    uint64_t r = 0;
    for (; i < t->n; i++) {
        char c = t->s[i];
        if (c < '0' || c > '9')
            return OWT_E_PARSE;
        if (r > (UINT64_MAX - (uint64_t)(c - '0')) / 10)
            return OWT_E_RANGE;
        r = r * 10 + (uint64_t)(c - '0');
    }
    *v = r;
    return 0;
}

int owt_dbci_i64(const struct tok *t, int64_t *v)
{
    struct tok u = *t;
    int neg = 0;
    if (u.n && u.kind == TK_WORD && u.s[0] == '-') {
        neg = 1;
        u.s++;
        u.n--;
    }
    uint64_t m;
    if (owt_dbci_u64(&u, &m))
        return OWT_E_PARSE;
    if (neg) {
        if (m > (uint64_t)INT64_MAX + 1)
            return OWT_E_RANGE;
        *v = m == (uint64_t)INT64_MAX + 1 ? INT64_MIN : -(int64_t)m;
    } else {
        if (m > (uint64_t)INT64_MAX)
            return OWT_E_RANGE;
        *v = (int64_t)m;
    }
    return 0;
}

/* Copy a string token into the arena, turning \" and \\ into " and \. */
const char *owt_dbci_strcopy(struct owt_dbc *db, const struct tok *t)
{
    char *p = owt_dbci_alloc(db, t->n + 1);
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

const char *owt_dbci_tokcopy(struct owt_dbc *db, const struct tok *t)
{
    return t->kind == TK_STR ? owt_dbci_strcopy(db, t) : owt_dbci_str(db, t->s, t->n);
}

static const char *const keywords[] = {
    "VERSION",
    "NS_",
    "BS_",
    "BU_",
    "BO_",
    "SG_",
    "CM_",
    "BA_DEF_",
    "BA_DEF_DEF_",
    "BA_",
    "VAL_",
    "VAL_TABLE_",
    "SIG_VALTYPE_",
    "SG_MUL_VAL_",
    "EV_",
    "BO_TX_BU_",
    "SIG_GROUP_",
    "BA_DEF_REL_",
    "BA_DEF_DEF_REL_",
    "BA_REL_",
    "ENVVAR_DATA_",
    "SGTYPE_",
    "SIG_TYPE_REF_",
    "BA_DEF_SGTYPE_",
    "BA_SGTYPE_",
    "SGTYPE_VAL_",
    "CAT_DEF_",
    "CAT_",
    "FILTER",
    "EV_DATA_",
    "BU_SG_REL_",
    "BU_EV_REL_",
    "BU_BO_REL_",
    "SIGTYPE_VALTYPE_",
    "NS_DESC_",
    NULL,
};

static int is_keyword(const struct tok *t)
{
    for (const char *const *k = keywords; *k; k++)
        if (owt_dbci_is(t, *k))
            return 1;
    return 0;
}

/* Skip to the end of an unknown or ignored statement: its `;`, or the next keyword at the
 * start of a line (a statement missing its `;` must not swallow the rest of the file). */
void owt_dbci_skip_statement(struct lex *lx)
{
    for (;;) {
        const struct tok *t = owt_dbci_peek(lx);
        if (t->kind == TK_EOF || lx->err)
            return;
        if (t->nl_before && is_keyword(t))
            return;
        struct tok u = owt_dbci_take(lx);
        if (owt_dbci_punct(&u, ';'))
            return;
    }
}

/* Skip the rest of the current line. */
void owt_dbci_skip_line(struct lex *lx)
{
    while (owt_dbci_peek(lx)->kind != TK_EOF && !owt_dbci_peek(lx)->nl_before && !lx->err)
        owt_dbci_take(lx);
}

void owt_dbci_arena_free(struct owt_dbc *db)
{
    while (db->arena) {
        struct chunk *c = db->arena;
        db->arena = c->next;
        free(c);
    }
}
