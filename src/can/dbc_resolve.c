/* dbc_resolve.c: what the DBC reader does after the whole file is read (dbc.c parses the
 * statements): node and message long names, cycle times, frame formats (CAN FD, BRS),
 * multiplexer parents and chains, each signal's byte span checked against its message, and
 * the frame-id index sorted with duplicates reported against their first definition. */
#include <stdlib.h>
#include <string.h>

#include "dbc_impl.h"

/* Order by frame id, then by line: of messages sharing an id, the first in the file comes
 * first (so a duplicate is always reported against its first definition). */
static int id_before(const struct owt_dbc *db, size_t x, size_t y)
{
    const struct owt_dbc_message *a = &db->msgs[x].m, *b = &db->msgs[y].m;
    return a->id < b->id || (a->id == b->id && a->line < b->line);
}

/* Heap sort of the message indices by (frame id, line) (no recursion, no global context). */
static void sift(const struct owt_dbc *db, size_t *a, size_t root, size_t n)
{
    for (;;) {
        size_t c = 2 * root + 1;
        if (c >= n)
            return;
        if (c + 1 < n && id_before(db, a[c], a[c + 1]))
            c++;
        if (!id_before(db, a[root], a[c]))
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

/* The long name of node n (n bytes at s), or NULL. */
static const char *node_long(const struct owt_dbc *db, const char *s, size_t n)
{
    for (size_t i = 0; i < db->n_node_long; i++)
        if (strlen(db->node_long[i].name) == n && !strncmp(db->node_long[i].name, s, n) &&
            db->node_long[i].value[0])
            return db->node_long[i].value;
    return NULL;
}

/* A comma-separated receiver list with every node that has a long name renamed. */
static const char *receivers_long(struct owt_dbc *db, const char *r)
{
    size_t need = 1;
    for (const char *p = r; *p;) {
        size_t n = strcspn(p, ",");
        const char *l = node_long(db, p, n);
        need += (l ? strlen(l) : n) + 1;
        p += n + (p[n] == ',');
    }
    char *out = owt_dbci_alloc(db, need), *w = out;
    if (!out)
        return NULL;
    for (const char *p = r; *p;) {
        size_t n = strcspn(p, ",");
        const char *l = node_long(db, p, n);
        size_t ln = l ? strlen(l) : n;
        memcpy(w, l ? l : p, ln);
        w += ln;
        if (p[n] == ',')
            *w++ = ',';
        p += n + (p[n] == ',');
    }
    *w = 0;
    return out;
}

int owt_dbci_resolve(struct owt_dbc *db, struct lex *lx)
{
    for (size_t i = 0; db->n_node_long && i < db->n_msgs; i++) {
        struct owt_dbc_message *m = &db->msgs[i].m;
        const char *l = node_long(db, m->transmitter, strlen(m->transmitter));
        if (l)
            m->transmitter = l;
        for (size_t k = 0; k < m->n_signals; k++)
            if (!(m->signals[k].receivers = receivers_long(db, m->signals[k].receivers)))
                return lx->err = OWT_E_NOMEM;
    }
    for (size_t i = 0; i < db->n_msgs; i++) {
        struct msg_build *mb = &db->msgs[i];
        struct owt_dbc_message *m = &mb->m;
        const char *v = owt_dbci_attr_lookup(db, m->attrs, m->n_attrs, "SystemMessageLongSymbol");
        if (v && *v)
            m->name = v;
        v = owt_dbci_attr_lookup(db, m->attrs, m->n_attrs, "GenMsgCycleTime");
        if (v) {
            char *end;
            double c = strtod(v, &end);
            m->cycle_time_ms = (end != v && c > 0 && c < 1e9) ? (int)c : 0;
        }
        v = owt_dbci_attr_lookup(db, m->attrs, m->n_attrs, "VFrameFormat");
        if (v) {
            size_t n = strlen(v);
            if ((n >= 3 && !strcmp(v + n - 3, "_FD")) || !strcmp(v, "14") || !strcmp(v, "15"))
                m->is_fd = 1;
        }
        if (m->size_B > 8)
            m->is_fd = 1;
        v = owt_dbci_attr_lookup(db, m->attrs, m->n_attrs, "CANFD_BRS");
        if (v && m->is_fd && (!strcmp(v, "1") || !strcmp(v, "Yes")))
            m->brs = 1;
        int top = -1;
        for (size_t k = 0; k < m->n_signals; k++)
            if (m->signals[k].is_mux_switch && !m->signals[k].is_muxed && top < 0)
                top = (int)k;
        for (size_t k = 0; k < m->n_signals; k++) {
            struct owt_dbc_signal *s = &m->signals[k];
            v = owt_dbci_attr_lookup(db, s->attrs, s->n_attrs, "SystemSignalLongSymbol");
            if (v && *v)
                s->name = v;
            if (s->is_muxed && s->mux_parent < 0) {
                if (top < 0)
                    return owt_dbci_fail(
                        lx, s->line,
                        "signal %.63s is multiplexed but its message has no multiplexer (M)",
                        s->short_name);
                s->mux_parent = top;
            }
            if (s->mux_parent == (int)k)
                return owt_dbci_fail(lx, s->line, "signal %.63s is its own multiplexer",
                                     s->short_name);
            unsigned msb = s->order == OWT_DBC_MOTOROLA
                               ? (s->start_bit / 8u) * 8u + (7u - s->start_bit % 8u)
                               : 0;
            unsigned last = s->order == OWT_DBC_MOTOROLA ? msb + s->length_bit - 1u
                                                         : s->start_bit + s->length_bit - 1u;
            if (last > 511)
                return owt_dbci_fail(lx, s->line, "signal %.63s runs past byte 63", s->short_name);
            s->first_byte = (uint16_t)(s->start_bit / 8u);
            s->last_byte = (uint16_t)(last / 8u);
            /* every bit inside the message's length (the BO_ size: DLC, or CAN FD length) */
            if (s->last_byte >= m->size_B)
                return owt_dbci_fail(lx, s->line,
                                     "signal %.63s (start bit %u, %u bits, %s) lies outside "
                                     "message %.63s of %u bytes",
                                     s->short_name, s->start_bit, s->length_bit,
                                     s->order == OWT_DBC_MOTOROLA ? "@0" : "@1", m->short_name,
                                     m->size_B);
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
                return owt_dbci_fail(lx, m->signals[k].line, "signal %.63s: multiplexer cycle",
                                     m->signals[k].short_name);
        }
    }
    db->by_id = malloc((db->n_msgs ? db->n_msgs : 1) * sizeof *db->by_id);
    if (!db->by_id)
        return OWT_E_NOMEM;
    for (size_t i = 0; i < db->n_msgs; i++)
        db->by_id[i] = i;
    sort_ids(db, db->by_id, db->n_msgs);
    for (size_t i = 1; i < db->n_msgs; i++) {
        const struct owt_dbc_message *a = &db->msgs[db->by_id[i - 1]].m,
                                     *b = &db->msgs[db->by_id[i]].m;
        if (a->id == b->id) {
            const struct owt_dbc_message *early = a, *late = b;
            return owt_dbci_fail(
                lx, late->line, "message %.63s: frame id %lu already used by %.63s (line %d)",
                late->short_name, (unsigned long)late->dbc_id, early->short_name, early->line);
        }
    }
    return 0;
}
