/* app_test_load.c: reading test procedures (app_test.h, docs/testing-firmware.md): one
 * procedure, a list of procedures, or a suite naming procedure files; steps, actions and
 * expectations checked key by key (an unknown key is an error naming its line). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_test.h"
#include "owt/cfg.h"
#include "owt/expr.h"
#include "owt/quantities.h"

static int name_is(const char *a, const char *name, size_t len)
{
    return a && strlen(a) == len && !memcmp(a, name, len);
}

static int copy_text(const struct owt_cfg_node *n, char *dst, size_t size, struct owt_diag *d)
{
    const char *s = owt_cfg_scalar(n);
    if (!s)
        return owt_cfg_error(n, d, "want a text");
    if (strlen(s) >= size)
        return owt_cfg_error(n, d, "text too long (max %zu)", size - 1);
    memcpy(dst, s, strlen(s) + 1);
    return 0;
}

static int load_sets(const struct owt_cfg_node *l, char (*dst)[T_TEXT], size_t *n,
                     struct owt_diag *d)
{
    if (!l)
        return 0;
    if (owt_cfg_kind(l) != OWT_CFG_SEQ || owt_cfg_len(l) > T_MAX_SETS)
        return owt_cfg_error(l, d, "want a list of at most %d 'dotted.key=value'", T_MAX_SETS);
    for (size_t i = 0; i < owt_cfg_len(l); i++) {
        int rc = copy_text(owt_cfg_item(l, i), dst[i], T_TEXT, d);
        if (rc)
            return rc;
        if (!strchr(dst[i], '='))
            return owt_cfg_error(owt_cfg_item(l, i), d, "want 'dotted.key=value'");
    }
    *n = owt_cfg_len(l);
    return 0;
}

/* "0.5 s", "0.5", "500 ms" -> seconds */
static int parse_time(const char *s, double *t_s)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || !isfinite(v) || v < 0)
        return -1;
    while (*end == ' ')
        end++;
    double k = 1;
    if (*end) {
        size_t l = strlen(end);
        while (l && end[l - 1] == ' ')
            l--;
        if (!(name_is("s", end, l) || name_is("ms", end, l)) || owt_expr_unit(end, l, &k))
            return -1;
    }
    *t_s = v * k;
    return 0;
}

/* Split "COND within T" / "COND over T1..T2" / "COND always". */
static int split_expect(const struct owt_cfg_node *n, struct t_expect *x, struct owt_diag *d)
{
    char *s = x->text, *w;
    if ((w = strstr(s, " always")) && !w[7]) {
        x->kind = K_ALWAYS;
    } else if ((w = strstr(s, " within "))) {
        x->kind = K_WITHIN;
        if (parse_time(w + 8, &x->t2_s) || !(x->t2_s > 0))
            return owt_cfg_error(n, d, "within: want a positive time (e.g. 0.5 s)");
    } else if ((w = strstr(s, " over ")) || (w = strstr(s, " at end of "))) {
        int end = w[1] == 'a';
        x->kind = end ? K_END : K_OVER;
        char buf[T_TEXT];
        snprintf(buf, sizeof buf, "%s", w + (end ? 11 : 6));
        char *dots = strstr(buf, "..");
        if (!dots)
            return owt_cfg_error(n, d, "over / at end of: want T1..T2 (seconds after the trigger)");
        *dots = 0;
        if (parse_time(buf, &x->t1_s) || parse_time(dots + 2, &x->t2_s) || !(x->t2_s > x->t1_s))
            return owt_cfg_error(n, d, "over / at end of: want T1..T2 with T2 > T1 >= 0");
    } else {
        return owt_cfg_error(n, d,
                             "an expectation ends in 'within T', 'over T1..T2', "
                             "'at end of T1..T2' or 'always'");
    }
    size_t l = (size_t)(w - s);
    memcpy(x->cond, s, l);
    x->cond[l] = 0;
    return 0;
}

static const struct {
    const char *name;
    int kind;
} simple_actions[] = {
    {"stop_commands", A_STOP_CMD},       {"resume_commands", A_RESUME_CMD},
    {"stop_heartbeat", A_STOP_HB},       {"resume_heartbeat", A_RESUME_HB},
    {"corrupt_commands", A_CORRUPT_CMD}, {"corrupt_heartbeat", A_CORRUPT_HB},
    {"clear_corruption", A_UNCORRUPT},   {"grid_loss", A_GRID_LOSS},
    {"grid_restore", A_GRID_BACK},
};

/* override: "QUANTITY=VALUE" (SI) or release: QUANTITY, a plant output by name */
static int load_quantity(const struct owt_cfg_node *n, struct t_action *a, struct owt_diag *d)
{
    char q[T_TEXT];
    snprintf(q, sizeof q, "%s", a->text);
    char *eq = strchr(q, '=');
    if ((a->kind == A_OVERRIDE) != (eq != NULL))
        return owt_cfg_error(n, d,
                             a->kind == A_OVERRIDE ? "override: want 'QUANTITY=VALUE' (SI)"
                                                   : "release: want a plant output's name");
    if (eq) {
        char *end;
        *eq = 0;
        a->value_si = strtod(eq + 1, &end);
        if (end == eq + 1 || *end || !isfinite(a->value_si))
            return owt_cfg_error(n, d, "override: the value is not a finite number");
    }
    for (size_t c = 0; c < owt_sim_outputs_count; c++)
        if (!strcmp(owt_sim_outputs[c].name, q)) {
            a->quantity = c;
            return 0;
        }
    return owt_cfg_error(n, d, "not a plant output (include/owt/quantities.h)");
}

static int load_action(const struct owt_cfg_node *n, struct t_action *a, struct owt_diag *d)
{
    const char *s = owt_cfg_scalar(n);
    if (s) {
        for (size_t i = 0; i < sizeof simple_actions / sizeof simple_actions[0]; i++)
            if (!strcmp(s, simple_actions[i].name)) {
                a->kind = simple_actions[i].kind;
                return 0;
            }
        return owt_cfg_error(n, d,
                             "unknown action (stop_commands, resume_commands, stop_heartbeat, "
                             "resume_heartbeat, corrupt_commands, corrupt_heartbeat, "
                             "clear_corruption, grid_loss, grid_restore; or fault:, "
                             "clear_fault:, override:, release:, case:)");
    }
    static const struct {
        const char *key;
        int kind;
    } keyed[] = {
        {"fault", A_FAULT},
        {"clear_fault", A_CLEAR_FAULT},
        {"override", A_OVERRIDE},
        {"release", A_RELEASE},
    };
    const struct owt_cfg_node *cs = owt_cfg_len(n) == 1 ? owt_cfg_child(n, "case") : NULL;
    if (cs) { /* case: [waves.KEY=VALUE | wind.KEY=VALUE, ...] */
        a->kind = A_CASE;
        if (owt_cfg_kind(cs) != OWT_CFG_SEQ || owt_cfg_len(cs) == 0)
            return owt_cfg_error(cs, d,
                                 "case: want a list of 'waves.key=value' or 'wind.key=value'");
        size_t used = 0;
        for (size_t i = 0; i < owt_cfg_len(cs); i++) {
            const char *t = owt_cfg_scalar(owt_cfg_item(cs, i));
            if (!t || !strchr(t, '=') || (strncmp(t, "waves.", 6) && strncmp(t, "wind.", 5)))
                return owt_cfg_error(owt_cfg_item(cs, i), d,
                                     "case: want 'waves.key=value' or 'wind.key=value'");
            if (used + strlen(t) + 2 > sizeof a->text)
                return owt_cfg_error(cs, d, "case: too long (max %zu)", sizeof a->text - 1);
            used += (size_t)snprintf(a->text + used, sizeof a->text - used, "%s%s",
                                     used ? "\n" : "", t);
        }
        return 0;
    }
    for (size_t i = 0; owt_cfg_len(n) == 1 && i < sizeof keyed / sizeof keyed[0]; i++) {
        const struct owt_cfg_node *v = owt_cfg_child(n, keyed[i].key);
        if (!v)
            continue;
        a->kind = keyed[i].kind;
        int rc = copy_text(v, a->text, sizeof a->text, d);
        if (!rc && (a->kind == A_OVERRIDE || a->kind == A_RELEASE))
            rc = load_quantity(v, a, d);
        return rc;
    }
    return owt_cfg_error(n, d,
                         "an action is a name or one of 'fault: KIND:TARGET[,key=value]', "
                         "'clear_fault: SPEC', 'override: QUANTITY=VALUE', 'release: QUANTITY', "
                         "'case: [waves.key=value, wind.key=value]'");
}

static int load_expects(const struct owt_cfg_node *el, struct t_proc *p, int step,
                        struct owt_diag *d)
{
    if (owt_cfg_kind(el) != OWT_CFG_SEQ)
        return owt_cfg_error(el, d, "expect: want a list of expectations");
    for (size_t j = 0; j < owt_cfg_len(el); j++) {
        const struct owt_cfg_node *en = owt_cfg_item(el, j);
        if (p->n_ex == T_MAX_EXPECT)
            return owt_cfg_error(en, d, "more than %d expectations", T_MAX_EXPECT);
        struct t_expect *x = &p->ex[p->n_ex++];
        x->step = step;
        x->line = owt_cfg_line(en);
        int rc = copy_text(en, x->text, sizeof x->text, d);
        if (rc || (rc = split_expect(en, x, d)))
            return rc;
    }
    return 0;
}

/* The keys of a procedure besides its lists (set, ctl_set, steps), of a step besides when,
 * actions and expect, and of a suite besides procedures. */
struct t_names {
    const char *name;
};
static const struct owt_cfg_field t_proc_names[] = {
    OWT_CFG_STR_REQ(struct t_names, "name", name),
};
#define T_ struct t_proc
static const struct owt_cfg_field t_proc_fields[] = {
    OWT_CFG_NUM_REQ(T_, "duration_s", duration_s, 1e-3, 1e6),
    OWT_CFG_PATH_KEEP(T_, "emulator_config", config),
    OWT_CFG_PATH_KEEP(T_, "bus_config", bus),
    OWT_CFG_PATH_KEEP(T_, "controller_config", ctl),
};
#undef T_
static const struct owt_cfg_field t_step_fields[] = {
    OWT_CFG_NUM(struct t_step, "at_s", at_s, 0, 1e6, 0),
};
static const struct owt_cfg_field t_suite_fields[] = {
    OWT_CFG_STR(struct t_names, "name", name, NULL),
};

static int load_step(const struct owt_cfg_node *sn, struct t_proc *p, struct owt_diag *d)
{
    int i = (int)p->n_steps;
    struct t_step *s = &p->steps[p->n_steps++];
    s->line = owt_cfg_line(sn);
    s->at_s = 0;
    int rc = 0;
    if (owt_cfg_kind(sn) != OWT_CFG_MAP)
        return owt_cfg_error(sn, d, "a step is a mapping (at_s or when, actions, expect)");
    const struct owt_cfg_node *when = owt_cfg_child(sn, "when");
    if (when && owt_cfg_child(sn, "at_s"))
        return owt_cfg_error(sn, d, "a step has at_s or when, not both");
    if (when) {
        s->line = owt_cfg_line(when);
        if ((rc = copy_text(when, s->when_text, sizeof s->when_text, d)))
            return rc;
        s->at_s = -1;
    } else if ((rc = owt_cfg_read_fields(sn, OWT_CFG_TABLE(t_step_fields), s, d))) {
        return rc;
    }
    const struct owt_cfg_node *al = owt_cfg_child(sn, "actions");
    if (al) {
        if (owt_cfg_kind(al) != OWT_CFG_SEQ || owt_cfg_len(al) > T_MAX_ACTIONS)
            return owt_cfg_error(al, d, "actions: want a list of at most %d", T_MAX_ACTIONS);
        for (size_t j = 0; j < owt_cfg_len(al); j++)
            if ((rc = load_action(owt_cfg_item(al, j), &s->act[s->n_act++], d)))
                return rc;
    }
    const struct owt_cfg_node *el = owt_cfg_child(sn, "expect");
    if (el && (rc = load_expects(el, p, i, d)))
        return rc;
    for (size_t j = 0; j < owt_cfg_len(sn); j++) {
        const char *k = owt_cfg_key_at(sn, j);
        char q[48];
        if (k && strcmp(k, "at_s") && strcmp(k, "when") && strcmp(k, "actions") &&
            strcmp(k, "expect"))
            return owt_cfg_error(owt_cfg_item(sn, j), d,
                                 "unknown key '%s' in a step (at_s or when, actions, expect)",
                                 owt_cfg_quote(k, q, sizeof q));
    }
    return 0;
}

/* One procedure mapping (name, duration_s, configs, set, ctl_set, steps). */
static int load_proc(const struct owt_cfg_node *pr, const char *path, struct t_proc *p,
                     struct owt_diag *d)
{
    snprintf(p->path, sizeof p->path, "%s", path);
    if (owt_cfg_kind(pr) != OWT_CFG_MAP)
        return owt_cfg_error(pr, d, "a procedure is a mapping (name, duration_s, steps, ...)");
    struct t_names k = {NULL};
    int rc = owt_cfg_read_fields(pr, OWT_CFG_TABLE(t_proc_names), &k, d);
    if (!rc)
        snprintf(p->name, sizeof p->name, "%s", k.name);
    if (!rc)
        rc = owt_cfg_read_fields(pr, OWT_CFG_TABLE(t_proc_fields), p, d);
    if (!rc)
        rc = load_sets(owt_cfg_child(pr, "set"), p->set, &p->n_set, d);
    if (!rc)
        rc = load_sets(owt_cfg_child(pr, "ctl_set"), p->ctl_set, &p->n_ctl_set, d);
    if (rc)
        return rc;
    const struct owt_cfg_node *st = owt_cfg_child(pr, "steps");
    if (!st || owt_cfg_kind(st) != OWT_CFG_SEQ || owt_cfg_len(st) == 0 ||
        owt_cfg_len(st) > T_MAX_STEPS)
        return owt_cfg_error(st ? st : pr, d, "steps: want a list of 1 to %d steps", T_MAX_STEPS);
    for (size_t i = 0; i < owt_cfg_len(st); i++)
        if ((rc = load_step(owt_cfg_item(st, i), p, d)))
            return rc;
    return 0;
}

static int add_proc(const struct owt_cfg_node *pr, const char *path, struct t_suite *s,
                    struct owt_diag *d)
{
    if (s->n == T_MAX_PROCS)
        return owt_cfg_error(pr, d, "more than %d procedures", T_MAX_PROCS);
    struct t_proc *p = calloc(1, sizeof *p);
    if (!p)
        return owt_diag_set(d, OWT_E_NOMEM, path, 0, "out of memory");
    s->procs[s->n++] = p;
    int rc = load_proc(pr, path, p, d);
    for (size_t i = 0; !rc && i + 1 < s->n; i++)
        if (!strcmp(s->procs[i]->name, p->name))
            rc = owt_cfg_error(owt_cfg_child(pr, "name"), d, "a second procedure named so");
    return rc;
}

static void file_stem(const char *path, char *out, size_t size)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    size_t l = strlen(b);
    const char *dot = strrchr(b, '.');
    if (dot && dot != b)
        l = (size_t)(dot - b);
    snprintf(out, size, "%.*s", (int)l, b);
}

static int load_file(const char *path, struct t_suite *s, int depth, struct owt_diag *d);

/* suite: {name, procedures: [FILE...]}: paths relative to the suite file */
static int load_suite(const struct owt_cfg_node *su, const char *path, struct t_suite *s, int depth,
                      struct owt_diag *d)
{
    if (depth > 0)
        return owt_cfg_error(su, d, "a suite names procedure files, not other suites");
    struct t_names k = {NULL};
    int rc = owt_cfg_read_fields(su, OWT_CFG_TABLE(t_suite_fields), &k, d);
    if (rc)
        return rc;
    if (k.name)
        snprintf(s->name, sizeof s->name, "%s", k.name);
    const struct owt_cfg_node *l = owt_cfg_child(su, "procedures");
    if (!l || owt_cfg_kind(l) != OWT_CFG_SEQ || owt_cfg_len(l) == 0)
        return owt_cfg_error(l ? l : su, d, "suite: want 'procedures: [FILE, ...]'");
    for (size_t i = 0; i < owt_cfg_len(l); i++) {
        const char *f = owt_cfg_scalar(owt_cfg_item(l, i));
        if (!f || !f[0])
            return owt_cfg_error(owt_cfg_item(l, i), d, "want a procedure file name");
        char full[T_PATH];
        const char *slash = strrchr(path, '/');
        if (f[0] == '/' || !slash)
            snprintf(full, sizeof full, "%s", f);
        else
            snprintf(full, sizeof full, "%.*s/%s", (int)(slash - path), path, f);
        if ((rc = load_file(full, s, depth + 1, d)))
            return rc;
    }
    return 0;
}

static int load_file(const char *path, struct t_suite *s, int depth, struct owt_diag *d)
{
    struct owt_cfg *cfg = NULL;
    int rc = owt_cfg_load(path, &cfg, d);
    if (rc)
        return rc;
    const struct owt_cfg_node *root = owt_cfg_root(cfg);
    const struct owt_cfg_node *one = owt_cfg_child(root, "procedure"),
                              *list = owt_cfg_child(root, "procedures"),
                              *su = owt_cfg_child(root, "suite");
    if (!!one + !!list + !!su != 1) {
        rc = owt_cfg_error(root, d, "want one of 'procedure:', 'procedures:' or 'suite:'");
    } else if (one) {
        rc = add_proc(one, path, s, d);
    } else if (list) {
        if (owt_cfg_kind(list) != OWT_CFG_SEQ || owt_cfg_len(list) == 0)
            rc = owt_cfg_error(list, d, "procedures: want a list of procedures");
        for (size_t i = 0; !rc && i < owt_cfg_len(list); i++)
            rc = add_proc(owt_cfg_item(list, i), path, s, d);
    } else {
        rc = load_suite(su, path, s, depth, d);
    }
    if (!rc)
        rc = owt_cfg_check_unused(cfg, d);
    owt_cfg_free(&cfg);
    return rc;
}

int app_test_load(const char *path, struct t_suite *s, struct owt_diag *d)
{
    if (!s->name[0])
        file_stem(path, s->name, sizeof s->name);
    return load_file(path, s, 0, d);
}

void app_test_free(struct t_suite *s)
{
    for (size_t k = 0; k < s->n; k++) {
        struct t_proc *p = s->procs[k];
        for (size_t i = 0; i < p->n_ex; i++)
            owt_expr_free(&p->ex[i].e);
        for (size_t i = 0; i < p->n_steps; i++)
            owt_expr_free(&p->steps[i].when);
        free(p);
        s->procs[k] = NULL;
    }
    s->n = 0;
}
