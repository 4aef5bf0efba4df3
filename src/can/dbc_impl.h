/* dbc_impl.h: the DBC database's private layout, shared by dbc.c and sigcodec.c. */
#ifndef OWT_DBC_IMPL_H
#define OWT_DBC_IMPL_H

#include "owt/dbc.h"

enum { OBJ_NET = 0, OBJ_BU = 1, OBJ_BO = 2, OBJ_SG = 3, OBJ_EV = 4 };
enum { ATTR_INT, ATTR_FLOAT, ATTR_STRING, ATTR_ENUM };

struct attr_def {
    const char *name;
    int obj;               /* OBJ_* the attribute applies to */
    int type;              /* ATTR_* */
    const char **labels;   /* ENUM labels */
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
    const char *comment;
    size_t *by_id;           /* message indices sorted by frame id */
    struct hslot *ht;        /* parse-time name/id hash (dbc.c) */
    size_t ht_cap, ht_n;
    struct chunk *arena;
};

#endif
