/* dbc.c: the DBC reader. A bounded lexer (line numbers, `//` comments outside strings,
 * multi-line strings with \" escapes, CRLF) feeds a statement parser with no recursion;
 * SG_/BO_/BU_ end at the end of their line, the others at `;`. Unknown statements are
 * skipped up to their `;` or to the next line that starts with a known keyword. After the
 * whole file is read, long names, cycle times, frame formats and multiplexer parents are
 * resolved and the id index is sorted (dbc_resolve.c). Lexer: dbc_lex.c; indexes and queries: dbc_db.c;
 * the signal codec: sigcodec.c. */
#include "owt/dbc.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dbc_impl.h"
#include "owt/file.h"
#include "owt/frame.h"

/* Parse "BO_ id name: size transmitter". */
static int parse_bo(struct owt_dbc *db, struct lex *lx, int line, struct msg_build **cur)
{
    struct tok t = owt_dbci_take(lx);
    uint64_t id;
    if (owt_dbci_u64(&t, &id) || id > UINT32_MAX)
        return owt_dbci_fail(lx, t.line, "BO_: bad message id '%.*s'", TOKA(t));
    struct tok name = owt_dbci_take(lx);
    if (name.kind != TK_WORD)
        return owt_dbci_fail(lx, name.line, "BO_: expected a message name, found '%.*s'",
                             TOKA(name));
    /* "Name:" and "Name :" both occur */
    if (owt_dbci_expect(lx, ':', "BO_"))
        return lx->err;
    t = owt_dbci_take(lx);
    uint64_t size;
    if (owt_dbci_u64(&t, &size) || size > 64)
        return owt_dbci_fail(lx, t.line, "BO_: bad message size '%.*s' (0..64 bytes)", TOKA(t));
    const char *tx = "";
    if (!owt_dbci_peek(lx)->nl_before && owt_dbci_peek(lx)->kind == TK_WORD) {
        struct tok w = owt_dbci_take(lx);
        if (!owt_dbci_is(&w, "Vector__XXX"))
            tx = owt_dbci_str(db, w.s, w.n);
    }
    owt_dbci_skip_line(lx);

    uint32_t fid;
    if (id & 0x80000000u) {
        if ((id & 0x7FFFFFFFu) > FRAME_EFF_MASK) {
            if (id == 0xC0000000u && name.n == 27 &&
                !memcmp(name.s, "VECTOR__INDEPENDENT_SIG_MSG", 27)) {
                *cur = &db->orphan; /* pseudo message of unattached signals: parsed, not kept */
                db->orphan.m.short_name = db->orphan.m.name = "VECTOR__INDEPENDENT_SIG_MSG";
                db->orphan.m.dbc_id = (uint32_t)id;
                return 0;
            }
            return owt_dbci_fail(lx, line,
                                 "extended frame id 0x%llx is more than 29 bits in message %.*s",
                                 (unsigned long long)(id & 0x7FFFFFFFu), TOKA(name));
        }
        fid = FRAME_EFF | (uint32_t)(id & FRAME_EFF_MASK);
    } else {
        if (id > FRAME_SFF_MASK) {
            return owt_dbci_fail(lx, line,
                                 "standard frame id 0x%llx is more than 11 bits in message %.*s",
                                 (unsigned long long)id, TOKA(name));
        }
        fid = (uint32_t)id;
    }
    struct msg_build *mb = owt_dbci_grow(&db->msgs, &db->n_msgs, &db->cap_msgs, sizeof *db->msgs);
    if (!mb)
        return lx->err = OWT_E_NOMEM;
    mb->m.id = fid;
    mb->m.dbc_id = (uint32_t)id;
    mb->m.short_name = mb->m.name = owt_dbci_str(db, name.s, name.n);
    mb->m.transmitter = tx ? tx : "";
    mb->m.comment = "";
    mb->m.size_B = (uint8_t)size;
    mb->m.line = line;
    if (!mb->m.short_name || !tx)
        return lx->err = OWT_E_NOMEM;
    *cur = mb;
    if (owt_dbci_index_msg(db, (uint32_t)id, db->n_msgs - 1))
        return lx->err = OWT_E_NOMEM;
    return 0;
}

static int parse_number(struct lex *lx, const char *ctx, double *v)
{
    struct tok t = owt_dbci_take(lx);
    if (lx->err)
        return lx->err;
    if (owt_dbci_double(&t, v)) {
        if (t.kind == TK_EOF)
            return owt_dbci_fail(lx, t.line, "%s: expected a number, found end of file", ctx);
        return owt_dbci_fail(lx, t.line, "%s: expected a number, found '%.*s'", ctx, TOKA(t));
    }
    return 0;
}

/* Parse "SG_ name [M|mN|mNM] : start|len@order sign (factor,offset) [min|max] "unit" rx". */
static int parse_sg(struct owt_dbc *db, struct lex *lx, int line, struct msg_build *mb)
{
    struct tok name = owt_dbci_take(lx);
    if (name.kind != TK_WORD)
        return owt_dbci_fail(lx, name.line, "SG_: expected a signal name, found '%.*s'",
                             TOKA(name));
    if (!mb)
        return owt_dbci_fail(lx, line, "SG_ %.*s outside a message (no BO_ before it)", TOKA(name));
    if (owt_dbci_in_msgs(db, mb) && !owt_dbci_find_sig(db, mb, &name)) {
        size_t mi = (size_t)(mb - db->msgs);
        if (owt_dbci_index_sig(db, mi, name.s, name.n, mb->m.n_signals))
            return lx->err = OWT_E_NOMEM;
    }
    struct owt_dbc_signal *s =
        owt_dbci_grow(&mb->m.signals, &mb->m.n_signals, &mb->cap_signals, sizeof *mb->m.signals);
    if (!s)
        return lx->err = OWT_E_NOMEM;
    s->name = s->short_name = owt_dbci_str(db, name.s, name.n);
    s->mux_parent = -1;
    s->line = line;
    s->unit = s->comment = s->receivers = "";
    struct tok t = owt_dbci_take(lx);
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
                return owt_dbci_fail(lx, t.line, "SG_: bad multiplexer indicator '%.*s'", TOKA(t));
            s->is_muxed = 1;
            s->is_mux_switch = i < t.n;
            struct owt_dbc_range *r = malloc(sizeof *r);
            if (!r)
                return lx->err = OWT_E_NOMEM;
            r->lo = r->hi = v;
            s->mux_ranges = r;
            s->n_mux_ranges = 1;
        } else {
            return owt_dbci_fail(lx, t.line, "SG_: bad multiplexer indicator '%.*s'", TOKA(t));
        }
        t = owt_dbci_take(lx);
    }
    if (!owt_dbci_punct(&t, ':'))
        return owt_dbci_fail(lx, t.line, "SG_: expected ':' after the signal name, found '%.*s'",
                             TOKA(t));
    double start, len, order;
    if (parse_number(lx, "SG_ start bit", &start) || owt_dbci_expect(lx, '|', "SG_") ||
        parse_number(lx, "SG_ length", &len) || owt_dbci_expect(lx, '@', "SG_"))
        return lx->err;
    /* "1+" / "0-" lex as one word; "1 +" as two */
    t = owt_dbci_take(lx);
    if (t.kind != TK_WORD || (t.s[0] != '0' && t.s[0] != '1'))
        return owt_dbci_fail(lx, t.line, "SG_: byte order must be @0 or @1, found '%.*s'", TOKA(t));
    order = t.s[0] - '0';
    char sign;
    if (t.n == 2) {
        sign = t.s[1];
    } else if (t.n == 1) {
        struct tok u = owt_dbci_take(lx);
        sign = u.kind == TK_WORD && u.n == 1 ? u.s[0] : '?';
    } else {
        sign = '?';
    }
    if (sign != '+' && sign != '-')
        return owt_dbci_fail(lx, t.line, "SG_ %.*s: value type must be + or -", TOKA(name));
    if (start < 0 || start > 511 || start != (double)(int)start)
        return owt_dbci_fail(lx, line, "SG_ %.*s: start bit out of range 0..511", TOKA(name));
    if (len < 1 || len > 64 || len != (double)(int)len)
        return owt_dbci_fail(lx, line, "SG_ %.*s: length out of range 1..64 bits", TOKA(name));
    s->start_bit = (uint16_t)start;
    s->length_bit = (uint8_t)len;
    s->order = (uint8_t)order;
    s->is_signed = sign == '-';
    if (owt_dbci_expect(lx, '(', "SG_") || parse_number(lx, "SG_ factor", &s->factor) ||
        owt_dbci_expect(lx, ',', "SG_") || parse_number(lx, "SG_ offset", &s->offset) ||
        owt_dbci_expect(lx, ')', "SG_") || owt_dbci_expect(lx, '[', "SG_") ||
        parse_number(lx, "SG_ minimum", &s->min) || owt_dbci_expect(lx, '|', "SG_") ||
        parse_number(lx, "SG_ maximum", &s->max) || owt_dbci_expect(lx, ']', "SG_"))
        return lx->err;
    /* a factor of 0 maps every raw value to the offset (nothing can be encoded), NaN or Inf
     * to no number at all: both are errors, as are non-finite offsets and limits */
    if (!isfinite(s->factor) || s->factor == 0.0)
        return owt_dbci_fail(lx, line, "SG_ %.*s: factor must be a finite number other than 0",
                             TOKA(name));
    if (!isfinite(s->offset))
        return owt_dbci_fail(lx, line, "SG_ %.*s: offset must be a finite number", TOKA(name));
    if (!isfinite(s->min) || !isfinite(s->max))
        return owt_dbci_fail(lx, line, "SG_ %.*s: [minimum|maximum] must be finite numbers",
                             TOKA(name));
    t = owt_dbci_take(lx);
    if (t.kind != TK_STR)
        return owt_dbci_fail(lx, t.line, "SG_ %.*s: expected the unit string", TOKA(name));
    s->unit = owt_dbci_strcopy(db, &t);
    /* receivers: the rest of the line */
    const char *rx0 = NULL, *rx1 = NULL;
    while (!owt_dbci_peek(lx)->nl_before && owt_dbci_peek(lx)->kind != TK_EOF) {
        struct tok r = owt_dbci_take(lx);
        if (!rx0)
            rx0 = r.s;
        rx1 = r.s + r.n;
    }
    s->receivers = rx0 ? owt_dbci_str(db, rx0, (size_t)(rx1 - rx0)) : "";
    if (!s->name || !s->unit || !s->receivers)
        return lx->err = OWT_E_NOMEM;
    return 0;
}

/* "CM_ [BU_ node | BO_ id | SG_ id sig | EV_ name] "text";" */
static int parse_cm(struct owt_dbc *db, struct lex *lx)
{
    struct tok t = owt_dbci_take(lx);
    struct msg_build *mb = NULL;
    struct owt_dbc_signal *s = NULL;
    int net = 0, is_sig = 0;
    if (owt_dbci_is(&t, "BO_") || owt_dbci_is(&t, "SG_")) {
        int sig = is_sig = owt_dbci_is(&t, "SG_");
        struct tok id = owt_dbci_take(lx);
        uint64_t v;
        if (owt_dbci_u64(&id, &v))
            return owt_dbci_fail(lx, id.line, "CM_: bad message id '%.*s'", TOKA(id));
        mb = owt_dbci_find_msg(db, v);
        if (sig) {
            struct tok sn = owt_dbci_take(lx);
            s = mb ? owt_dbci_find_sig(db, mb, &sn) : NULL;
        }
        t = owt_dbci_take(lx);
    } else if (owt_dbci_is(&t, "BU_") || owt_dbci_is(&t, "EV_")) {
        owt_dbci_take(lx);
        t = owt_dbci_take(lx);
    } else {
        net = 1;
    }
    if (t.kind != TK_STR)
        return owt_dbci_fail(lx, t.line, "CM_: expected a string, found '%.*s'", TOKA(t));
    const char *text = owt_dbci_strcopy(db, &t);
    if (!text)
        return lx->err = OWT_E_NOMEM;
    if (net) {
        /* repeated network comments are concatenated (as cantools does) */
        if (db->comment[0]) {
            size_t a = strlen(db->comment), b = strlen(text);
            char *p = owt_dbci_alloc(db, a + b + 1);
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
    return owt_dbci_expect(lx, ';', "CM_");
}

static const char *const obj_names[] = {"", "BU_", "BO_", "SG_", "EV_"};

/* "BA_DEF_ [BU_|BO_|SG_|EV_] "name" TYPE params;" */
static int parse_ba_def(struct owt_dbc *db, struct lex *lx)
{
    struct tok t = owt_dbci_take(lx);
    int obj = OBJ_NET;
    for (int k = 1; k <= 4; k++)
        if (owt_dbci_is(&t, obj_names[k])) {
            obj = k;
            t = owt_dbci_take(lx);
        }
    if (t.kind != TK_STR)
        return owt_dbci_fail(lx, t.line,
                             "BA_DEF_: expected the attribute name string, found '%.*s'", TOKA(t));
    const char *dname = owt_dbci_strcopy(db, &t);
    if (!dname)
        return lx->err = OWT_E_NOMEM;
    int first = owt_dbci_find_def(db, dname) == NULL;
    struct attr_def *def = owt_dbci_grow(&db->defs, &db->n_defs, &db->cap_defs, sizeof *db->defs);
    if (!def)
        return lx->err = OWT_E_NOMEM;
    def->name = dname;
    def->obj = obj;
    if (first && owt_dbci_index_def(db, dname, db->n_defs - 1))
        return lx->err = OWT_E_NOMEM;
    struct tok ty = owt_dbci_take(lx);
    if (owt_dbci_is(&ty, "ENUM")) {
        def->type = ATTR_ENUM;
        while (owt_dbci_peek(lx)->kind == TK_STR || owt_dbci_punct(owt_dbci_peek(lx), ',')) {
            struct tok e = owt_dbci_take(lx);
            if (e.kind != TK_STR)
                continue;
            const char **lab =
                owt_dbci_grow(&def->labels, &def->n_labels, &def->cap_labels, sizeof *def->labels);
            if (!lab)
                return lx->err = OWT_E_NOMEM;
            *lab = owt_dbci_strcopy(db, &e);
        }
    } else if (owt_dbci_is(&ty, "INT") || owt_dbci_is(&ty, "HEX")) {
        def->type = ATTR_INT;
    } else if (owt_dbci_is(&ty, "FLOAT")) {
        def->type = ATTR_FLOAT;
    } else if (owt_dbci_is(&ty, "STRING")) {
        def->type = ATTR_STRING;
    } else {
        return owt_dbci_fail(lx, ty.line, "BA_DEF_: unknown attribute type '%.*s'", TOKA(ty));
    }
    if (!def->name)
        return lx->err = OWT_E_NOMEM;
    owt_dbci_skip_statement(lx); /* INT/FLOAT bounds: not needed (and may exceed int64) */
    return lx->err;
}

/* "BA_DEF_DEF_ "name" value;" */
static int parse_ba_def_def(struct owt_dbc *db, struct lex *lx)
{
    struct tok t = owt_dbci_take(lx);
    if (t.kind != TK_STR)
        return owt_dbci_fail(
            lx, t.line, "BA_DEF_DEF_: expected the attribute name string, found '%.*s'", TOKA(t));
    struct tok v = owt_dbci_take(lx);
    if (v.kind != TK_STR && v.kind != TK_WORD)
        return owt_dbci_fail(lx, v.line, "BA_DEF_DEF_: expected a value, found '%.*s'", TOKA(v));
    char name[256];
    size_t n = t.n < sizeof name - 1 ? t.n : sizeof name - 1;
    memcpy(name, t.s, n);
    name[n] = 0;
    struct attr_def *def = owt_dbci_find_def(db, name);
    if (def) {
        def->def_value = owt_dbci_tokcopy(db, &v);
        if (!def->def_value)
            return lx->err = OWT_E_NOMEM;
    }
    return owt_dbci_expect(lx, ';', "BA_DEF_DEF_");
}

/* "BA_ "name" [BU_ node | BO_ id | SG_ id sig | EV_ name] value;" */
static int parse_ba(struct owt_dbc *db, struct lex *lx)
{
    struct tok t = owt_dbci_take(lx);
    if (t.kind != TK_STR)
        return owt_dbci_fail(lx, t.line, "BA_: expected the attribute name string, found '%.*s'",
                             TOKA(t));
    const char *name = owt_dbci_strcopy(db, &t);
    if (!name)
        return lx->err = OWT_E_NOMEM;
    struct tok o = owt_dbci_take(lx);
    struct msg_build *mb = NULL;
    struct owt_dbc_signal *s = NULL;
    int obj = OBJ_NET;
    struct tok v = o;
    if (owt_dbci_is(&o, "BO_") || owt_dbci_is(&o, "SG_")) {
        obj = owt_dbci_is(&o, "BO_") ? OBJ_BO : OBJ_SG;
        struct tok id = owt_dbci_take(lx);
        uint64_t n;
        if (owt_dbci_u64(&id, &n))
            return owt_dbci_fail(lx, id.line, "BA_: bad message id '%.*s'", TOKA(id));
        mb = owt_dbci_find_msg(db, n);
        if (obj == OBJ_SG) {
            struct tok sn = owt_dbci_take(lx);
            s = mb ? owt_dbci_find_sig(db, mb, &sn) : NULL;
        }
        v = owt_dbci_take(lx);
    } else if (owt_dbci_is(&o, "BU_") || owt_dbci_is(&o, "EV_")) {
        obj = OBJ_BU;
        struct tok node = owt_dbci_take(lx);
        v = owt_dbci_take(lx);
        if (owt_dbci_is(&o, "BU_") && node.kind == TK_WORD && v.kind == TK_STR &&
            !strcmp(name, "SystemNodeLongSymbol")) {
            /* a node's long name (Vector: BU_ names are at most 32 characters) */
            struct owt_dbc_attr *a =
                owt_dbci_grow(&db->node_long, &db->n_node_long, &db->cap_node_long, sizeof *a);
            if (!a || !(a->name = owt_dbci_tokcopy(db, &node)) ||
                !(a->value = owt_dbci_strcopy(db, &v)))
                return lx->err = OWT_E_NOMEM;
        }
    }
    if (v.kind != TK_STR && v.kind != TK_WORD)
        return owt_dbci_fail(lx, v.line, "BA_: expected a value, found '%.*s'", TOKA(v));
    const char *value = owt_dbci_tokcopy(db, &v);
    if (!value)
        return lx->err = OWT_E_NOMEM;
    int rc = 0;
    if (obj == OBJ_NET)
        rc = owt_dbci_add_attr(db, &db->net_attrs, &db->n_net_attrs, &db->cap_net_attrs, OBJ_NET, 0,
                               0, name, value);
    else if (obj == OBJ_BO && mb)
        rc = owt_dbci_add_attr(db, (struct owt_dbc_attr **)&mb->m.attrs, &mb->m.n_attrs,
                               &mb->cap_attrs, OBJ_BO, (size_t)(mb - db->msgs), 0, name, value);
    else if (obj == OBJ_SG && s) {
        struct sig_extra *x = &mb->extra[s - mb->m.signals];
        rc = owt_dbci_add_attr(db, (struct owt_dbc_attr **)&s->attrs, &s->n_attrs, &x->cap_attrs,
                               OBJ_SG, (size_t)(mb - db->msgs), (size_t)(s - mb->m.signals), name,
                               value);
    }
    if (rc)
        return lx->err = rc;
    return owt_dbci_expect(lx, ';', "BA_");
}

/* Read "value "label" ..." pairs up to ';' into a choice array. */
static int parse_pairs(struct owt_dbc *db, struct lex *lx, const char *ctx,
                       struct owt_dbc_choice **arr, size_t *n)
{
    size_t cap = 0;
    for (;;) {
        struct tok t = owt_dbci_take(lx);
        if (lx->err)
            return lx->err;
        if (owt_dbci_punct(&t, ';'))
            return 0;
        int64_t v;
        double dv;
        if (owt_dbci_i64(&t, &v)) {
            if (owt_dbci_double(&t, &dv) || !(dv > -9.2e18 && dv < 9.2e18)) {
                return owt_dbci_fail(lx, t.line, "%s: expected a value, found '%.*s'", ctx,
                                     TOKA(t));
            }
            v = (int64_t)dv;
        }
        struct tok l = owt_dbci_take(lx);
        if (l.kind != TK_STR)
            return owt_dbci_fail(lx, l.line, "value table: expected a label string, found '%.*s'",
                                 TOKA(l));
        struct owt_dbc_choice *c = owt_dbci_grow(arr, n, &cap, sizeof **arr);
        if (!c)
            return lx->err = OWT_E_NOMEM;
        c->value = v;
        c->label = owt_dbci_strcopy(db, &l);
        if (!c->label)
            return lx->err = OWT_E_NOMEM;
    }
}

/* "VAL_ id sig pairs;" (or VAL_ for an environment variable: skipped). */
static int parse_val(struct owt_dbc *db, struct lex *lx)
{
    struct tok id = owt_dbci_take(lx);
    uint64_t n;
    if (owt_dbci_u64(&id, &n)) {
        owt_dbci_skip_statement(lx);
        return lx->err;
    }
    struct tok sn = owt_dbci_take(lx);
    struct msg_build *mb = owt_dbci_find_msg(db, n);
    struct owt_dbc_signal *s = mb ? owt_dbci_find_sig(db, mb, &sn) : NULL;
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
    struct tok name = owt_dbci_take(lx);
    if (name.kind != TK_WORD)
        return owt_dbci_fail(lx, name.line, "VAL_TABLE_: expected a table name, found '%.*s'",
                             TOKA(name));
    struct val_table *vt =
        owt_dbci_grow(&db->tables, &db->n_tables, &db->cap_tables, sizeof *db->tables);
    if (!vt)
        return lx->err = OWT_E_NOMEM;
    vt->name = owt_dbci_str(db, name.s, name.n);
    if (!vt->name)
        return lx->err = OWT_E_NOMEM;
    return parse_pairs(db, lx, "VAL_TABLE_", &vt->choices, &vt->n_choices);
}

/* "SIG_VALTYPE_ id sig : 1|2;" */
static int parse_sig_valtype(struct owt_dbc *db, struct lex *lx)
{
    struct tok id = owt_dbci_take(lx);
    uint64_t n, vt;
    if (owt_dbci_u64(&id, &n))
        return owt_dbci_fail(lx, id.line, "SIG_VALTYPE_: bad message id '%.*s'", TOKA(id));
    struct tok sn = owt_dbci_take(lx);
    struct msg_build *mb = owt_dbci_find_msg(db, n);
    struct owt_dbc_signal *s = mb ? owt_dbci_find_sig(db, mb, &sn) : NULL;
    if (owt_dbci_punct(owt_dbci_peek(lx), ':'))
        owt_dbci_take(lx);
    struct tok v = owt_dbci_take(lx);
    if (owt_dbci_u64(&v, &vt) || vt > 2)
        return owt_dbci_fail(lx, v.line, "SIG_VALTYPE_: value type must be 0, 1 or 2, found '%.*s'",
                             TOKA(v));
    if (s) {
        s->valtype = (uint8_t)vt;
        if ((vt == 1 && s->length_bit != 32) || (vt == 2 && s->length_bit != 64))
            return owt_dbci_fail(
                lx, v.line, "SIG_VALTYPE_: signal %.*s: float needs 32 bits, double 64", TOKA(sn));
    }
    return owt_dbci_expect(lx, ';', "SIG_VALTYPE_");
}

/* "SG_MUL_VAL_ id sig muxsig lo-hi, lo-hi;" */
static int parse_sg_mul_val(struct owt_dbc *db, struct lex *lx)
{
    struct tok id = owt_dbci_take(lx);
    uint64_t n;
    if (owt_dbci_u64(&id, &n))
        return owt_dbci_fail(lx, id.line, "SG_MUL_VAL_: bad message id '%.*s'", TOKA(id));
    struct tok sn = owt_dbci_take(lx), mn = owt_dbci_take(lx);
    struct msg_build *mb = owt_dbci_find_msg(db, n);
    struct owt_dbc_signal *s = mb ? owt_dbci_find_sig(db, mb, &sn) : NULL;
    struct owt_dbc_signal *mux = mb ? owt_dbci_find_sig(db, mb, &mn) : NULL;
    if (mb && s && !mux)
        return owt_dbci_fail(lx, mn.line, "SG_MUL_VAL_: no multiplexer signal %.*s in the message",
                             TOKA(mn));
    struct sig_extra *x = s ? &mb->extra[s - mb->m.signals] : NULL;
    for (;;) {
        struct tok t = owt_dbci_take(lx);
        if (lx->err)
            return lx->err;
        if (owt_dbci_punct(&t, ';'))
            return 0;
        if (owt_dbci_punct(&t, ','))
            continue;
        if (t.kind != TK_WORD)
            return owt_dbci_fail(lx, t.line, "SG_MUL_VAL_: expected a range lo-hi, found '%.*s'",
                                 TOKA(t));
        /* "3-5" is one word; "3 - 5" / "3 -5" are not written by any tool we know */
        const char *dash = memchr(t.s, '-', t.n);
        if (!dash)
            return owt_dbci_fail(lx, t.line, "SG_MUL_VAL_: expected a range lo-hi, found '%.*s'",
                                 TOKA(t));
        struct tok a = t, b = t;
        a.n = (size_t)(dash - t.s);
        b.s = dash + 1;
        b.n = t.n - a.n - 1;
        uint64_t lo, hi;
        if (owt_dbci_u64(&a, &lo) || owt_dbci_u64(&b, &hi) || lo > hi)
            return owt_dbci_fail(lx, t.line, "SG_MUL_VAL_: bad range '%.*s'", TOKA(t));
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
        struct owt_dbc_range *r =
            owt_dbci_grow((struct owt_dbc_range **)&s->mux_ranges, &s->n_mux_ranges, &x->cap_ranges,
                          sizeof *s->mux_ranges);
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
        struct tok t = owt_dbci_take(lx);
        if (t.kind == TK_EOF)
            break;
        if (owt_dbci_punct(&t, ';'))
            continue;
        if (t.kind != TK_WORD)
            return owt_dbci_fail(lx, t.line, "unexpected '%.*s' at the start of a statement",
                                 t.kind == TK_STR ? 0 : owt_dbci_tokw(t.n), t.s);
        int rc = 0;
        if (owt_dbci_is(&t, "BO_")) {
            rc = parse_bo(db, lx, t.line, &cur);
        } else if (owt_dbci_is(&t, "SG_")) {
            rc = parse_sg(db, lx, t.line, cur);
            if (!rc && cur)
                rc = sync_extra(cur);
        } else if (owt_dbci_is(&t, "VERSION")) {
            if (owt_dbci_peek(lx)->kind == TK_STR)
                owt_dbci_take(lx);
        } else if (owt_dbci_is(&t, "NS_")) {
            if (owt_dbci_punct(owt_dbci_peek(lx), ':'))
                owt_dbci_take(lx);
            /* the NS_ keyword list: one word per line, until a statement starts */
            for (;;) {
                const struct tok *p = owt_dbci_peek(lx);
                if (p->kind != TK_WORD)
                    break;
                struct lex save = *lx;
                struct tok w = owt_dbci_take(lx);
                const struct tok *q = owt_dbci_peek(lx);
                if (q->kind == TK_EOF || q->nl_before) {
                    (void)w;
                    continue;
                }
                *lx = save;
                break;
            }
        } else if (owt_dbci_is(&t, "BS_") || owt_dbci_is(&t, "BU_")) {
            owt_dbci_skip_line(lx);
        } else if (owt_dbci_is(&t, "CM_")) {
            rc = parse_cm(db, lx);
        } else if (owt_dbci_is(&t, "BA_DEF_")) {
            rc = parse_ba_def(db, lx);
        } else if (owt_dbci_is(&t, "BA_DEF_DEF_")) {
            rc = parse_ba_def_def(db, lx);
        } else if (owt_dbci_is(&t, "BA_")) {
            rc = parse_ba(db, lx);
        } else if (owt_dbci_is(&t, "VAL_")) {
            rc = parse_val(db, lx);
        } else if (owt_dbci_is(&t, "VAL_TABLE_")) {
            rc = parse_val_table(db, lx);
        } else if (owt_dbci_is(&t, "SIG_VALTYPE_")) {
            rc = parse_sig_valtype(db, lx);
        } else if (owt_dbci_is(&t, "SG_MUL_VAL_")) {
            rc = parse_sg_mul_val(db, lx);
        } else {
            owt_dbci_skip_statement(
                lx); /* EV_, BO_TX_BU_, SIG_GROUP_, relation attributes, unknown */
        }
        if (rc && !lx->err)
            lx->err = rc;
    }
    return lx->err;
}

int owt_dbc_parse(const char *text, size_t len, const char *name, struct owt_dbc **out,
                  struct owt_diag *d)
{
    *out = NULL;
    if (len > OWT_DBC_MAX_FILE_B)
        return owt_diag_set(d, OWT_E_PARSE, name, 0, "file larger than %u bytes",
                            OWT_DBC_MAX_FILE_B);
    /* a NUL byte is not text: never silently the end of a token or of the file */
    const char *nul = memchr(text, '\0', len);
    if (nul) {
        int line = 1;
        for (const char *c = text; c < nul; c++)
            line += *c == '\n';
        return owt_diag_set(d, OWT_E_PARSE, name, line, "NUL byte at offset %zu: not a text file",
                            (size_t)(nul - text));
    }
    struct owt_dbc *db = calloc(1, sizeof *db);
    if (!db)
        return OWT_E_NOMEM;
    db->comment = "";
    struct lex lx = {.s = text, .len = len, .line = 1, .file = name, .d = d};
    int rc = parse_statements(db, &lx);
    if (!rc)
        rc = owt_dbci_resolve(db, &lx);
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
    char *buf;
    size_t n;
    int rc = owt_file_read(path, OWT_DBC_MAX_FILE_B, &buf, &n);
    switch (rc) {
    case 0:
        break;
    case -EISDIR: /* not "read error" (issue 13) */
        return owt_diag_set(d, rc, path, 0, "is a directory");
    case -EFBIG:
        return owt_diag_set(d, OWT_E_PARSE, path, 0, "file larger than %u bytes",
                            OWT_DBC_MAX_FILE_B);
    case -EIO:
        return owt_diag_set(d, rc, path, 0, "read error");
    case OWT_E_NOMEM:
        return owt_diag_set(d, rc, path, 0, "out of memory");
    default:
        owt_diag_set(d, rc, path, 0, "cannot open: %s", strerror(-rc));
        return rc;
    }
    rc = owt_dbc_parse(buf, n, path, out, d);
    free(buf);
    return rc;
}
