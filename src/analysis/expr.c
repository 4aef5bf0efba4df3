/* expr.c: the test-procedure expression language (owt/expr.h). A recursive-descent parser
 * into a node array; aggregates own a ring of their argument's values, allocated at parse. */
#include "owt/expr.h"

#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define EXPR_MAX_NODES 256
#define EXPR_MAX_DEPTH 64
#define EXPR_MAX_WINDOW 10000000u

enum op {
    OP_NUM,
    OP_SLOT,
    OP_NEG,
    OP_NOT,
    OP_ADD,
    OP_SUB,
    OP_MUL,
    OP_DIV,
    OP_LT,
    OP_LE,
    OP_GT,
    OP_GE,
    OP_EQ,
    OP_NE,
    OP_AND,
    OP_OR,
    OP_ABS,
    OP_MIN,
    OP_MAX,
    OP_MEAN,
    OP_STD,
    OP_RMS,
    OP_RATE,
};

struct node {
    int op;
    int a, b;    /* operand node indices, -1 none */
    double num;  /* OP_NUM */
    size_t slot; /* OP_SLOT */
    /* aggregates */
    size_t win;   /* 0: since reset; else ring length (steps) */
    double *ring; /* win (+1 for rate) values */
    size_t head, fill;
    uint64_t n;
    double mean, m2, lo, hi, sumsq, prev;
    double last; /* the value of the last evaluation */
};

struct owt_expr {
    struct node nodes[EXPR_MAX_NODES];
    int n, root;
    double dt_s;
};

struct parser {
    const char *s, *p;
    const char *file;
    int line, col0, depth;
    double dt_s;
    owt_expr_resolve_fn resolve;
    owt_expr_label_fn label;
    void *ctx;
    struct owt_expr *e;
    struct owt_diag *d;
    int rc;
};

static int fail(struct parser *ps, int code, const char *at, const char *what)
{
    if (ps->rc)
        return -1;
    ps->rc = code;
    int col = ps->col0 + (int)(at - ps->s);
    owt_diag_set(ps->d, code, ps->file, ps->line, "%s", what);
    if (ps->d)
        ps->d->column = col;
    return -1;
}

static void skip(struct parser *ps)
{
    while (*ps->p == ' ' || *ps->p == '\t')
        ps->p++;
}

static int add_node(struct parser *ps, int op, int a, int b)
{
    if (ps->e->n >= EXPR_MAX_NODES)
        return fail(ps, OWT_E_PARSE, ps->p, "expression too long");
    struct node *n = &ps->e->nodes[ps->e->n];
    memset(n, 0, sizeof *n);
    n->op = op;
    n->a = a;
    n->b = b;
    return ps->e->n++;
}

static const struct {
    const char *name;
    double k;
} units[] = {
    {"deg/s", M_PI / 180.0},
    {"rad/s", 1.0},
    {"m/s^2", 1.0},
    {"m/s2", 1.0},
    {"m/s", 1.0},
    {"kN*m", 1e3},
    {"MN*m", 1e6},
    {"N*m", 1.0},
    {"kNm", 1e3},
    {"MNm", 1e6},
    {"Nm", 1.0},
    {"deg", M_PI / 180.0},
    {"rad", 1.0},
    {"rpm", 2.0 * M_PI / 60.0},
    {"ms", 1e-3},
    {"s", 1.0},
    {"mm", 1e-3},
    {"m", 1.0},
    {"kN", 1e3},
    {"MN", 1e6},
    {"N", 1.0},
    {"kW", 1e3},
    {"MW", 1e6},
    {"W", 1.0},
    {"%", 0.01},
};

int owt_expr_unit(const char *unit, size_t len, double *k)
{
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
        if (strlen(units[i].name) == len && !memcmp(units[i].name, unit, len)) {
            *k = units[i].k;
            return 0;
        }
    return OWT_E_NOTFOUND;
}

static int is_name0(int c)
{
    return isalpha((unsigned char)c) || c == '_';
}
static int is_name(int c)
{
    return isalnum((unsigned char)c) || c == '_' || c == '.' || c == '[' || c == ']';
}

/* The longest unit of the table at p that is not followed by a name character. */
static size_t match_unit(const char *p, double *k)
{
    size_t best = 0;
    for (size_t i = 0; i < sizeof units / sizeof units[0]; i++) {
        size_t l = strlen(units[i].name);
        if (l > best && !strncmp(p, units[i].name, l) && !is_name(p[l])) {
            best = l;
            *k = units[i].k;
        }
    }
    return best;
}

static int parse_or(struct parser *ps);

static int keyword(struct parser *ps, const char *kw)
{
    size_t l = strlen(kw);
    if (!strncmp(ps->p, kw, l) && !is_name(ps->p[l])) {
        ps->p += l;
        return 1;
    }
    return 0;
}

static int parse_call(struct parser *ps, const char *name, size_t len, const char *at)
{
    static const struct {
        const char *name;
        int op;
    } fn[] = {
        {"abs", OP_ABS}, {"min", OP_MIN}, {"max", OP_MAX},   {"mean", OP_MEAN},
        {"std", OP_STD}, {"rms", OP_RMS}, {"rate", OP_RATE},
    };
    int op = -1;
    for (size_t i = 0; i < sizeof fn / sizeof fn[0]; i++)
        if (strlen(fn[i].name) == len && !memcmp(fn[i].name, name, len))
            op = fn[i].op;
    if (op < 0)
        return fail(ps, OWT_E_PARSE, at, "unknown function");
    ps->p++; /* ( */
    int a = parse_or(ps);
    if (a < 0)
        return -1;
    skip(ps);
    double win_s = 0;
    if (*ps->p == ',') {
        if (op == OP_ABS)
            return fail(ps, OWT_E_PARSE, ps->p, "abs takes one argument");
        ps->p++;
        skip(ps);
        const char *wat = ps->p;
        char *end;
        win_s = strtod(ps->p, &end);
        if (end == ps->p || !(win_s > 0) || !isfinite(win_s))
            return fail(ps, OWT_E_PARSE, wat,
                        "want a window length in seconds (a positive number)");
        ps->p = end;
        skip(ps);
        double k = 1;
        size_t ul = match_unit(ps->p, &k);
        if (ul) {
            if (strncmp(ps->p, "s", ul) && strncmp(ps->p, "ms", ul))
                return fail(ps, OWT_E_PARSE, ps->p, "a window is a time (s or ms)");
            ps->p += ul;
        }
        win_s *= k;
        skip(ps);
    }
    if (*ps->p != ')')
        return fail(ps, OWT_E_PARSE, ps->p, "want ')'");
    ps->p++;
    int i = add_node(ps, op, a, -1);
    if (i < 0)
        return -1;
    struct node *n = &ps->e->nodes[i];
    if (win_s > 0) {
        double steps = ceil(win_s / ps->dt_s - 1e-9);
        if (steps < 1)
            steps = 1;
        if (steps > EXPR_MAX_WINDOW)
            return fail(ps, OWT_E_PARSE, at, "window too long");
        n->win = (size_t)steps;
    } else if (op == OP_RATE) {
        n->win = 1;
    }
    if (n->win) {
        n->ring = calloc(n->win + 1, sizeof *n->ring);
        if (!n->ring)
            return fail(ps, OWT_E_NOMEM, at, "out of memory");
    }
    return i;
}

static int parse_primary(struct parser *ps)
{
    skip(ps);
    const char *at = ps->p;
    if (*ps->p == '(') {
        ps->p++;
        int a = parse_or(ps);
        if (a < 0)
            return -1;
        skip(ps);
        if (*ps->p != ')')
            return fail(ps, OWT_E_PARSE, ps->p, "want ')'");
        ps->p++;
        return a;
    }
    if (isdigit((unsigned char)*ps->p) || *ps->p == '.') {
        char *end;
        double v = strtod(ps->p, &end);
        if (end == ps->p || !isfinite(v))
            return fail(ps, OWT_E_PARSE, at, "bad number");
        ps->p = end;
        skip(ps);
        double k = 1;
        size_t ul = match_unit(ps->p, &k);
        if (!ul && is_name0(*ps->p) && strncmp(ps->p, "and", 3) && strncmp(ps->p, "or", 2))
            return fail(ps, OWT_E_PARSE, ps->p, "unknown unit");
        ps->p += ul;
        int i = add_node(ps, OP_NUM, -1, -1);
        if (i >= 0)
            ps->e->nodes[i].num = v * k;
        return i;
    }
    if (is_name0(*ps->p)) {
        const char *name = ps->p;
        while (is_name(*ps->p))
            ps->p++;
        size_t len = (size_t)(ps->p - name);
        const char *q = ps->p;
        while (*q == ' ' || *q == '\t')
            q++;
        if (*q == '(') {
            ps->p = q;
            return parse_call(ps, name, len, at);
        }
        size_t slot = 0;
        int rc = ps->resolve ? ps->resolve(ps->ctx, name, len, &slot) : OWT_E_NOTFOUND;
        if (rc)
            return fail(ps, OWT_E_NOTFOUND, at, "unknown signal or quantity name");
        int i = add_node(ps, OP_SLOT, -1, -1);
        if (i >= 0)
            ps->e->nodes[i].slot = slot;
        return i;
    }
    if (!*ps->p)
        return fail(ps, OWT_E_PARSE, at, "unexpected end of expression");
    return fail(ps, OWT_E_PARSE, at, "want a number, a name or '('");
}

static int parse_unary(struct parser *ps)
{
    skip(ps);
    if (*ps->p == '-') {
        ps->p++;
        if (++ps->depth > EXPR_MAX_DEPTH)
            return fail(ps, OWT_E_PARSE, ps->p, "expression nested too deeply");
        int a = parse_unary(ps);
        ps->depth--;
        return a < 0 ? -1 : add_node(ps, OP_NEG, a, -1);
    }
    if (*ps->p == '+') {
        ps->p++;
        return parse_unary(ps);
    }
    return parse_primary(ps);
}

static int parse_prod(struct parser *ps)
{
    int a = parse_unary(ps);
    for (;;) {
        if (a < 0)
            return -1;
        skip(ps);
        int op = *ps->p == '*' ? OP_MUL : *ps->p == '/' ? OP_DIV : -1;
        if (op < 0)
            return a;
        ps->p++;
        int b = parse_unary(ps);
        if (b < 0)
            return -1;
        a = add_node(ps, op, a, b);
    }
}

static int parse_sum(struct parser *ps)
{
    int a = parse_prod(ps);
    for (;;) {
        if (a < 0)
            return -1;
        skip(ps);
        int op = *ps->p == '+' ? OP_ADD : *ps->p == '-' ? OP_SUB : -1;
        if (op < 0)
            return a;
        ps->p++;
        int b = parse_prod(ps);
        if (b < 0)
            return -1;
        a = add_node(ps, op, a, b);
    }
}

/* After "NAME OP": a label of NAME's value table when the next word is a bare name that is
 * no signal or quantity. The node, -1 on an error, -2 when it is no label (parse on). */
static int parse_label(struct parser *ps, size_t slot)
{
    skip(ps);
    const char *at = ps->p, *q = ps->p;
    if (!ps->label || !is_name0(*q))
        return -2;
    while (is_name(*q))
        q++;
    size_t len = (size_t)(q - at), s2;
    const char *r = q;
    while (*r == ' ' || *r == '\t')
        r++;
    if (*r == '(' || (ps->resolve && ps->resolve(ps->ctx, at, len, &s2) == 0))
        return -2;
    if ((len == 3 && !strncmp(at, "and", 3)) || (len == 2 && !strncmp(at, "or", 2)) ||
        (len == 3 && !strncmp(at, "not", 3)))
        return -2;
    double v;
    if (ps->label(ps->ctx, slot, at, len, &v))
        return fail(ps, OWT_E_NOTFOUND, at,
                    "unknown name (neither a signal, a quantity nor a label of the left side's "
                    "value table)");
    ps->p = q;
    int i = add_node(ps, OP_NUM, -1, -1);
    if (i >= 0)
        ps->e->nodes[i].num = v;
    return i;
}

static int parse_cmp(struct parser *ps)
{
    int a = parse_sum(ps);
    if (a < 0)
        return -1;
    skip(ps);
    int op = -1;
    const char *p = ps->p;
    if (p[0] == '<' && p[1] == '=')
        op = OP_LE, ps->p += 2;
    else if (p[0] == '>' && p[1] == '=')
        op = OP_GE, ps->p += 2;
    else if (p[0] == '=' && p[1] == '=')
        op = OP_EQ, ps->p += 2;
    else if (p[0] == '!' && p[1] == '=')
        op = OP_NE, ps->p += 2;
    else if (p[0] == '<')
        op = OP_LT, ps->p += 1;
    else if (p[0] == '>')
        op = OP_GT, ps->p += 1;
    if (op < 0)
        return a;
    int b = ps->e->nodes[a].op == OP_SLOT ? parse_label(ps, ps->e->nodes[a].slot) : -2;
    if (b == -2)
        b = parse_sum(ps);
    if (b < 0)
        return -1;
    skip(ps);
    if (strchr("<>=", *ps->p) && *ps->p)
        return fail(ps, OWT_E_PARSE, ps->p, "comparisons do not chain; use 'and'");
    return add_node(ps, op, a, b);
}

static int parse_not(struct parser *ps)
{
    skip(ps);
    if ((*ps->p == '!' && ps->p[1] != '=') || keyword(ps, "not")) {
        if (*ps->p == '!')
            ps->p++;
        if (++ps->depth > EXPR_MAX_DEPTH)
            return fail(ps, OWT_E_PARSE, ps->p, "expression nested too deeply");
        int a = parse_not(ps);
        ps->depth--;
        return a < 0 ? -1 : add_node(ps, OP_NOT, a, -1);
    }
    return parse_cmp(ps);
}

static int parse_and(struct parser *ps)
{
    int a = parse_not(ps);
    for (;;) {
        if (a < 0)
            return -1;
        skip(ps);
        if (ps->p[0] == '&' && ps->p[1] == '&')
            ps->p += 2;
        else if (!keyword(ps, "and"))
            return a;
        int b = parse_not(ps);
        if (b < 0)
            return -1;
        a = add_node(ps, OP_AND, a, b);
    }
}

static int parse_or(struct parser *ps)
{
    if (++ps->depth > EXPR_MAX_DEPTH)
        return fail(ps, OWT_E_PARSE, ps->p, "expression nested too deeply");
    int a = parse_and(ps);
    for (;;) {
        if (a < 0)
            break;
        skip(ps);
        if (ps->p[0] == '|' && ps->p[1] == '|')
            ps->p += 2;
        else if (!keyword(ps, "or"))
            break;
        int b = parse_and(ps);
        if (b < 0) {
            a = -1;
            break;
        }
        a = add_node(ps, OP_OR, a, b);
    }
    ps->depth--;
    return a;
}

void owt_expr_free(struct owt_expr **e)
{
    if (!e || !*e)
        return;
    for (int i = 0; i < (*e)->n; i++)
        free((*e)->nodes[i].ring);
    free(*e);
    *e = NULL;
}

int owt_expr_parse(const char *text, const char *file, int line, int col0, double dt_s,
                   owt_expr_resolve_fn resolve, void *ctx, struct owt_expr **out,
                   struct owt_diag *d)
{
    return owt_expr_parse_labels(text, file, line, col0, dt_s, resolve, NULL, ctx, out, d);
}

int owt_expr_parse_labels(const char *text, const char *file, int line, int col0, double dt_s,
                          owt_expr_resolve_fn resolve, owt_expr_label_fn label, void *ctx,
                          struct owt_expr **out, struct owt_diag *d)
{
    *out = NULL;
    if (!text || !(dt_s > 0) || !isfinite(dt_s))
        return owt_diag_set(d, OWT_E_PARSE, file ? file : "", line, "bad expression or step");
    struct owt_expr *e = calloc(1, sizeof *e);
    if (!e)
        return OWT_E_NOMEM;
    e->dt_s = dt_s;
    struct parser ps = {.s = text,
                        .p = text,
                        .file = file ? file : "",
                        .line = line,
                        .col0 = col0,
                        .dt_s = dt_s,
                        .resolve = resolve,
                        .label = label,
                        .ctx = ctx,
                        .e = e,
                        .d = d};
    int root = parse_or(&ps);
    if (root >= 0) {
        skip(&ps);
        if (*ps.p)
            fail(&ps, OWT_E_PARSE, ps.p, "unexpected text after the expression");
    }
    if (ps.rc) {
        owt_expr_free(&e);
        return ps.rc;
    }
    e->root = root;
    owt_expr_reset(e);
    *out = e;
    return 0;
}

void owt_expr_reset(struct owt_expr *e)
{
    for (int i = 0; i < e->n; i++) {
        struct node *n = &e->nodes[i];
        n->head = n->fill = 0;
        n->n = 0;
        n->mean = n->m2 = n->sumsq = n->prev = 0;
        n->lo = INFINITY;
        n->hi = -INFINITY;
    }
}

static double agg_ring(const struct node *n)
{
    double lo = INFINITY, hi = -INFINITY, sum = 0, sq = 0;
    for (size_t i = 0; i < n->fill; i++) {
        double v = n->ring[i];
        lo = v < lo ? v : lo;
        hi = v > hi ? v : hi;
        sum += v;
        sq += v * v;
    }
    double m = sum / (double)n->fill;
    switch (n->op) {
    case OP_MIN:
        return lo;
    case OP_MAX:
        return hi;
    case OP_MEAN:
        return m;
    case OP_RMS:
        return sqrt(sq / (double)n->fill);
    default: {
        /* about the first value, so that equal values give exactly 0 */
        double x0 = n->ring[0], sd = 0, ss = 0;
        for (size_t i = 0; i < n->fill; i++)
            sd += n->ring[i] - x0;
        double md = sd / (double)n->fill;
        for (size_t i = 0; i < n->fill; i++)
            ss += (n->ring[i] - x0 - md) * (n->ring[i] - x0 - md);
        (void)m;
        return sqrt(ss / (double)n->fill);
    }
    }
}

static double ev1(struct owt_expr *e, int i, const double *slots);

static double ev(struct owt_expr *e, int i, const double *slots)
{
    double r = ev1(e, i, slots);
    e->nodes[i].last = r;
    return r;
}

static double ev1(struct owt_expr *e, int i, const double *slots)
{
    struct node *n = &e->nodes[i];
    double a = n->a >= 0 ? ev(e, n->a, slots) : 0;
    double b = n->b >= 0 ? ev(e, n->b, slots) : 0; /* both sides: aggregates see every step */
    switch (n->op) {
    case OP_NUM:
        return n->num;
    case OP_SLOT:
        return slots[n->slot];
    case OP_NEG:
        return -a;
    case OP_NOT:
        return a == 0 ? 1 : 0;
    case OP_ADD:
        return a + b;
    case OP_SUB:
        return a - b;
    case OP_MUL:
        return a * b;
    case OP_DIV:
        return a / b;
    case OP_LT:
        return a < b;
    case OP_LE:
        return a <= b;
    case OP_GT:
        return a > b;
    case OP_GE:
        return a >= b;
    case OP_EQ:
        return a == b;
    case OP_NE:
        return !(a == b) && !isnan(a) && !isnan(b);
    case OP_AND:
        return a != 0 && b != 0 && !isnan(a) && !isnan(b);
    case OP_OR:
        return (a != 0 && !isnan(a)) || (b != 0 && !isnan(b));
    case OP_ABS:
        return fabs(a);
    case OP_RATE: {
        /* ring holds the last win+1 values */
        size_t len = n->win + 1;
        n->ring[n->head] = a;
        n->head = (n->head + 1) % len;
        if (n->fill < len)
            n->fill++;
        if (n->fill < len)
            return 0;                  /* not yet a full window: no rate */
        double old = n->ring[n->head]; /* the oldest, win steps before */
        return (a - old) / ((double)n->win * e->dt_s);
    }
    default:
        break;
    }
    /* min, max, mean, std, rms */
    if (n->win) {
        n->ring[n->head] = a;
        n->head = (n->head + 1) % n->win;
        if (n->fill < n->win)
            n->fill++;
        return agg_ring(n);
    }
    n->n++;
    double dm = a - n->mean;
    n->mean += dm / (double)n->n;
    n->m2 += dm * (a - n->mean);
    n->sumsq += a * a;
    n->lo = a < n->lo ? a : n->lo;
    n->hi = a > n->hi ? a : n->hi;
    switch (n->op) {
    case OP_MIN:
        return n->lo;
    case OP_MAX:
        return n->hi;
    case OP_MEAN:
        return n->mean;
    case OP_RMS:
        return sqrt(n->sumsq / (double)n->n);
    default:
        return sqrt((n->m2 > 0 ? n->m2 : 0) / (double)n->n);
    }
}

void owt_expr_eval(struct owt_expr *e, const double *slots, double *value)
{
    *value = ev(e, e->root, slots);
}

double owt_expr_lhs(const struct owt_expr *e)
{
    const struct node *r = &e->nodes[e->root];
    if (r->op >= OP_LT && r->op <= OP_NE)
        return e->nodes[r->a].last;
    return r->last;
}

double owt_expr_rhs(const struct owt_expr *e)
{
    const struct node *r = &e->nodes[e->root];
    if (r->op >= OP_LT && r->op <= OP_NE)
        return e->nodes[r->b].last;
    return NAN;
}
