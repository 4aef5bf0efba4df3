/* cmd_test.c: `owt-hil test PROCEDURE.yaml`: a test procedure for controller firmware
 * (docs/testing-firmware.md) run in process against owt-ctl's law, in lock-step through the
 * loop backend (owt/ctl_loop.h): the plant configuration, steps triggered at a time or when
 * a condition becomes true, actions (faults of the emulator, command stream and heartbeat
 * withheld), expectations (within / over / always) with a verdict, the deciding time and
 * value; a JUnit XML file and a markdown report. Exit 0 all passed, 1 an expectation failed
 * or the run stopped (error), 2 bad usage or input. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_struct.h"
#include "owt/cfg.h"
#include "owt/ctl.h"
#include "owt/ctl_loop.h"
#include "owt/dbc.h"
#include "owt/emu.h"
#include "owt/expr.h"
#include "owt/out.h"
#include "owt/paths.h"
#include "owt/quantities.h"
#include "owt/simulator.h"

const char cmd_test_summary[] =
    "run a test procedure (stimuli, expectations, verdicts, JUnit) against owt-ctl in process";

int cmd_test(int argc, char **argv);

#define T_MAX_STEPS 32
#define T_MAX_ACTIONS 8
#define T_MAX_EXPECT 64
#define T_MAX_SETS 32
#define T_TEXT 256
#define T_PATH 1024

enum { K_WITHIN = 1, K_OVER, K_ALWAYS };
enum { V_PENDING = 0, V_PASS, V_FAIL };
enum { A_FAULT = 1, A_STOP_CMD, A_RESUME_CMD, A_STOP_HB, A_RESUME_HB };

struct t_expect {
    char text[T_TEXT]; /* as written */
    char cond[T_TEXT]; /* the condition alone */
    int kind;
    double t1_s, t2_s; /* within: deadline t2; over: window t1..t2 after the trigger */
    struct owt_expr *e;
    int step; /* owning step index */
    int verdict, started;
    double t_s, value_si; /* deciding time and value */
    char why[128];
    int line;
};

struct t_action {
    int kind;
    char fault[T_TEXT];
};

struct t_step {
    double at_s; /* < 0: when */
    struct owt_expr *when;
    char when_text[T_TEXT];
    struct t_action act[T_MAX_ACTIONS];
    size_t n_act;
    int fired;
    double t_fired_s;
    int line;
};

struct t_proc {
    char path[T_PATH], name[128], config[T_PATH], bus[T_PATH], ctl[T_PATH];
    double duration_s;
    char set[T_MAX_SETS][T_TEXT], ctl_set[T_MAX_SETS][T_TEXT];
    size_t n_set, n_ctl_set;
    struct t_step steps[T_MAX_STEPS];
    size_t n_steps;
    struct t_expect ex[T_MAX_EXPECT];
    size_t n_ex;
    int status;      /* V_PASS, V_FAIL, or 3 = error */
    int input_error; /* the procedure or the configuration was rejected before the run */
    char error[1200];
};

/* ------------------------------------------------------------------- names ---- */

/* Slots: the plant outputs (owt_sim_outputs order), then "emu_flags", "watchdog", then every
 * DBC signal (message order), decoded from the frames of both directions. */
struct t_names {
    const struct owt_dbc *dbc;
    size_t n_out, n_dbc;
    size_t sig_base[512]; /* first slot of message i */
    double *slots;
    double *sig_k; /* per DBC signal: DBC unit -> SI */
};

#define SLOT_FLAGS(nm) ((nm)->n_out)
#define SLOT_WATCHDOG(nm) ((nm)->n_out + 1)
#define SLOT_DBC0(nm) ((nm)->n_out + 2)

static int name_is(const char *a, const char *name, size_t len)
{
    return a && strlen(a) == len && !memcmp(a, name, len);
}

static int resolve(void *ctx, const char *name, size_t len, size_t *slot)
{
    const struct t_names *nm = ctx;
    for (size_t c = 0; c < nm->n_out; c++)
        if (name_is(owt_sim_outputs[c].name, name, len)) {
            *slot = c;
            return 0;
        }
    if (name_is("emu_flags", name, len)) {
        *slot = SLOT_FLAGS(nm);
        return 0;
    }
    if (name_is("watchdog", name, len)) {
        *slot = SLOT_WATCHDOG(nm);
        return 0;
    }
    size_t n_msg = owt_dbc_n_messages(nm->dbc);
    for (size_t i = 0; i < n_msg && i < 512; i++) {
        const struct owt_dbc_message *m = owt_dbc_message_at(nm->dbc, i);
        for (size_t j = 0; j < m->n_signals; j++)
            if (name_is(m->signals[j].name, name, len)) {
                *slot = SLOT_DBC0(nm) + nm->sig_base[i] + j;
                return 0;
            }
    }
    return OWT_E_NOTFOUND;
}

static int names_init(struct t_names *nm, const struct owt_dbc *dbc)
{
    memset(nm, 0, sizeof *nm);
    nm->dbc = dbc;
    nm->n_out = owt_sim_outputs_count;
    size_t n_msg = owt_dbc_n_messages(dbc);
    if (n_msg > 512)
        return OWT_E_RANGE;
    for (size_t i = 0; i < n_msg; i++) {
        nm->sig_base[i] = nm->n_dbc;
        nm->n_dbc += owt_dbc_message_at(dbc, i)->n_signals;
    }
    size_t n = SLOT_DBC0(nm) + nm->n_dbc;
    nm->slots = calloc(n, sizeof *nm->slots);
    nm->sig_k = calloc(nm->n_dbc + 1, sizeof *nm->sig_k);
    if (!nm->slots || !nm->sig_k)
        return OWT_E_NOMEM;
    for (size_t i = SLOT_DBC0(nm); i < n; i++)
        nm->slots[i] = NAN; /* not yet seen on the bus */
    for (size_t i = 0; i < n_msg; i++) {
        const struct owt_dbc_message *m = owt_dbc_message_at(dbc, i);
        for (size_t j = 0; j < m->n_signals; j++) {
            double k = 1;
            const char *u = m->signals[j].unit;
            if (u && u[0] && owt_expr_unit(u, strlen(u), &k))
                k = 1; /* a unit the expression language does not know: the DBC's value */
            nm->sig_k[nm->sig_base[i] + j] = k;
        }
    }
    return 0;
}

static void names_free(struct t_names *nm)
{
    free(nm->slots);
    free(nm->sig_k);
}

static void names_frame(struct t_names *nm, const struct frame *f)
{
    size_t n_msg = owt_dbc_n_messages(nm->dbc);
    for (size_t i = 0; i < n_msg; i++) {
        const struct owt_dbc_message *m = owt_dbc_message_at(nm->dbc, i);
        if (m->id != (f->id & ~(uint32_t)FRAME_RTR))
            continue;
        for (size_t j = 0; j < m->n_signals; j++) {
            double v;
            if (owt_dbc_decode(m, &m->signals[j], f->data, f->len, &v) == 0)
                nm->slots[SLOT_DBC0(nm) + nm->sig_base[i] + j] = v * nm->sig_k[nm->sig_base[i] + j];
        }
        return;
    }
}

/* ------------------------------------------------------------------- loading ---- */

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
    } else if ((w = strstr(s, " over "))) {
        x->kind = K_OVER;
        char buf[T_TEXT];
        snprintf(buf, sizeof buf, "%s", w + 6);
        char *dots = strstr(buf, "..");
        if (!dots)
            return owt_cfg_error(n, d, "over: want T1..T2 (seconds after the trigger)");
        *dots = 0;
        if (parse_time(buf, &x->t1_s) || parse_time(dots + 2, &x->t2_s) || !(x->t2_s > x->t1_s))
            return owt_cfg_error(n, d, "over: want T1..T2 with T2 > T1 >= 0");
    } else {
        return owt_cfg_error(n, d, "an expectation ends in 'within T', 'over T1..T2' or 'always'");
    }
    size_t l = (size_t)(w - s);
    memcpy(x->cond, s, l);
    x->cond[l] = 0;
    return 0;
}

static int load_action(const struct owt_cfg_node *n, struct t_action *a, struct owt_diag *d)
{
    const char *s = owt_cfg_scalar(n);
    if (s) {
        static const struct {
            const char *name;
            int kind;
        } simple[] = {
            {"stop_commands", A_STOP_CMD},
            {"resume_commands", A_RESUME_CMD},
            {"stop_heartbeat", A_STOP_HB},
            {"resume_heartbeat", A_RESUME_HB},
        };
        for (size_t i = 0; i < sizeof simple / sizeof simple[0]; i++)
            if (!strcmp(s, simple[i].name)) {
                a->kind = simple[i].kind;
                return 0;
            }
        return owt_cfg_error(n, d,
                             "unknown action (stop_commands, resume_commands, "
                             "stop_heartbeat, resume_heartbeat, or fault: SPEC)");
    }
    const struct owt_cfg_node *f = owt_cfg_child(n, "fault");
    if (!f || owt_cfg_len(n) != 1)
        return owt_cfg_error(n, d, "an action is a name or 'fault: KIND:TARGET[,key=value]'");
    a->kind = A_FAULT;
    return copy_text(f, a->fault, sizeof a->fault, d);
}

static int load_proc(const char *path, struct t_proc *p, struct owt_cfg **keep, struct owt_diag *d)
{
    struct owt_cfg *cfg = NULL;
    int rc = owt_cfg_load(path, &cfg, d);
    if (rc)
        return rc;
    *keep = cfg;
    const struct owt_cfg_node *root = owt_cfg_root(cfg), *pr = owt_cfg_child(root, "procedure");
    if (!pr)
        return owt_cfg_error(root, d, "no 'procedure' mapping");
    const char *name = NULL;
    rc = owt_cfg_get_string(pr, "name", OWT_CFG_REQUIRED, NULL, &name, d);
    if (!rc)
        snprintf(p->name, sizeof p->name, "%s", name);
    if (!rc)
        rc =
            owt_cfg_get_double(pr, "duration_s", OWT_CFG_REQUIRED, 0, 1e-3, 1e6, &p->duration_s, d);
    if (!rc && owt_cfg_child(pr, "emulator_config"))
        rc = owt_cfg_get_path(pr, "emulator_config", OWT_CFG_REQUIRED, p->config, sizeof p->config,
                              d);
    if (!rc && owt_cfg_child(pr, "bus_config"))
        rc = owt_cfg_get_path(pr, "bus_config", OWT_CFG_REQUIRED, p->bus, sizeof p->bus, d);
    if (!rc && owt_cfg_child(pr, "controller_config"))
        rc = owt_cfg_get_path(pr, "controller_config", OWT_CFG_REQUIRED, p->ctl, sizeof p->ctl, d);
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
    for (size_t i = 0; i < owt_cfg_len(st); i++) {
        const struct owt_cfg_node *sn = owt_cfg_item(st, i);
        struct t_step *s = &p->steps[p->n_steps++];
        s->line = owt_cfg_line(sn);
        s->at_s = 0;
        const struct owt_cfg_node *when = owt_cfg_child(sn, "when");
        if (when && owt_cfg_child(sn, "at_s"))
            return owt_cfg_error(sn, d, "a step has at_s or when, not both");
        if (when) {
            s->line = owt_cfg_line(when);
            if ((rc = copy_text(when, s->when_text, sizeof s->when_text, d)))
                return rc;
            s->at_s = -1;
        } else if ((rc =
                        owt_cfg_get_double(sn, "at_s", OWT_CFG_OPTIONAL, 0, 0, 1e6, &s->at_s, d))) {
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
        if (el) {
            if (owt_cfg_kind(el) != OWT_CFG_SEQ)
                return owt_cfg_error(el, d, "expect: want a list of expectations");
            for (size_t j = 0; j < owt_cfg_len(el); j++) {
                const struct owt_cfg_node *en = owt_cfg_item(el, j);
                if (p->n_ex == T_MAX_EXPECT)
                    return owt_cfg_error(en, d, "more than %d expectations", T_MAX_EXPECT);
                struct t_expect *x = &p->ex[p->n_ex++];
                x->step = (int)i;
                x->line = owt_cfg_line(en);
                if ((rc = copy_text(en, x->text, sizeof x->text, d)) ||
                    (rc = split_expect(en, x, d)))
                    return rc;
            }
        }
        /* every key read? */
        for (size_t j = 0; j < owt_cfg_len(sn); j++) {
            const char *k = owt_cfg_key_at(sn, j);
            if (k && strcmp(k, "at_s") && strcmp(k, "when") && strcmp(k, "actions") &&
                strcmp(k, "expect"))
                return owt_cfg_error(owt_cfg_item(sn, j), d, "unknown key in a step");
        }
    }
    return owt_cfg_check_unused(cfg, d);
}

/* Faults of at_s steps become emulator faults active from the trigger's step on (until
 * the step of a later 'clear'... not yet: a fault stays for the rest of the run unless
 * its SPEC gives until=STEP). A fault on a when-step is not supported yet. */
static int plan_faults(struct t_proc *p, const struct owt_cfg *cfg, double dt_s,
                       struct owt_emu_params *ep, struct owt_diag *d)
{
    (void)cfg;
    for (size_t i = 0; i < p->n_steps; i++) {
        struct t_step *s = &p->steps[i];
        for (size_t j = 0; j < s->n_act; j++) {
            if (s->act[j].kind != A_FAULT)
                continue;
            if (s->at_s < 0)
                return owt_diag_set(d, OWT_E_UNSUPPORTED, p->path, s->line,
                                    "a fault on a 'when' step is not supported yet (use at_s)");
            if (ep->n_faults == OWT_EMU_MAX_FAULTS)
                return owt_diag_set(d, OWT_E_CONFIG, p->path, s->line, "more than %d faults",
                                    OWT_EMU_MAX_FAULTS);
            char spec[T_TEXT + 64];
            unsigned long long from = (unsigned long long)llround(s->at_s / dt_s);
            if (strstr(s->act[j].fault, "from="))
                return owt_diag_set(d, OWT_E_CONFIG, p->path, s->line,
                                    "a fault's start is its step's at_s (no from=)");
            snprintf(spec, sizeof spec, "%s,from=%llu", s->act[j].fault, from);
            struct owt_diag fd;
            memset(&fd, 0, sizeof fd);
            int rc = owt_emu_fault_parse(spec, &ep->faults[ep->n_faults], &fd);
            if (rc)
                return owt_diag_set(d, rc, p->path, s->line, "fault: %s", fd.msg);
            ep->n_faults++;
        }
    }
    return 0;
}

/* ------------------------------------------------------------------- run ---- */

static void decide(struct t_expect *x, int verdict, double t_s, double v, const char *why)
{
    x->verdict = verdict;
    x->t_s = t_s;
    x->value_si = v;
    snprintf(x->why, sizeof x->why, "%s", why);
}

/* One step's expectation bookkeeping; t_s the plant's time after the step. */
static void check_expect(struct t_proc *p, struct t_expect *x, double t_s, const double *slots,
                         double dt_s)
{
    const struct t_step *s = &p->steps[x->step];
    double v;
    if (!s->fired || x->verdict != V_PENDING) {
        owt_expr_eval(x->e, slots, &v); /* windows see every step */
        return;
    }
    double rel = t_s - s->t_fired_s, eps = 0.5 * dt_s;
    double start = x->kind == K_OVER ? x->t1_s : 0;
    if (!x->started && rel + eps >= start) {
        owt_expr_reset(x->e);
        x->started = 1;
    }
    owt_expr_eval(x->e, slots, &v);
    if (!x->started)
        return;
    double lhs = owt_expr_lhs(x->e);
    int ok = v != 0 && !isnan(v);
    switch (x->kind) {
    case K_WITHIN:
        if (ok)
            decide(x, V_PASS, t_s, lhs, "became true");
        else if (rel + eps >= x->t2_s)
            decide(x, V_FAIL, t_s, lhs, "not true by the deadline");
        break;
    case K_OVER:
        if (!ok)
            decide(x, V_FAIL, t_s, lhs, "false inside the window");
        else if (rel + eps >= x->t2_s)
            decide(x, V_PASS, t_s, lhs, "held over the window");
        break;
    default:
        if (!ok)
            decide(x, V_FAIL, t_s, lhs, "false");
        break;
    }
}

static void fire(struct t_step *s, double t_s, struct owt_ctl_loop *loop, int *cmd_on, int *hb_on)
{
    s->fired = 1;
    s->t_fired_s = t_s;
    for (size_t j = 0; j < s->n_act; j++) {
        switch (s->act[j].kind) {
        case A_STOP_CMD:
            *cmd_on = 0;
            break;
        case A_RESUME_CMD:
            *cmd_on = 1;
            break;
        case A_STOP_HB:
            *hb_on = 0;
            break;
        case A_RESUME_HB:
            *hb_on = 1;
            break;
        default:
            break; /* faults were planned at create */
        }
    }
    owt_ctl_loop_set_tx(loop, *cmd_on, *hb_on);
}

/* The column in the file of an expression's column: the text is found on its line (a YAML
 * scalar written plainly or in quotes); else the column within the expression. */
static int file_column(const char *path, int line, const char *text, int col)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return col;
    char buf[4096];
    int l = 0, out = col;
    while (fgets(buf, sizeof buf, f))
        if (++l == line) {
            const char *at = strstr(buf, text);
            if (at && text[0])
                out = (int)(at - buf) + col;
            break;
        }
    fclose(f);
    return out;
}

static int diag_msg(struct t_proc *p, const struct owt_diag *d, int rc)
{
    char msg[1200];
    if (d->column > 0)
        snprintf(p->error, sizeof p->error, "%s:%d:%d: %s", d->file, d->line, d->column, d->msg);
    else
        snprintf(p->error, sizeof p->error, "%s",
                 d->msg[0] ? owt_diag_format(d, msg, sizeof msg) : owt_strerror(rc));
    p->input_error = 1;
    return rc;
}

static int run_proc(struct t_proc *p, struct owt_cfg *pcfg)
{
    (void)pcfg;
    struct app_struct_args a;
    app_struct_args_init(&a);
    a.config = p->config[0] ? p->config : NULL;
    for (size_t i = 0; i < p->n_set; i++)
        a.sets[a.n_sets++] = p->set[i];
    a.duration_s = p->duration_s;
    struct owt_cfg *cfg = NULL, *bus = NULL, *map = NULL, *ctlc = NULL;
    struct owt_sim *sim = NULL;
    struct owt_dbc *dbc = NULL;
    struct owt_ctl_loop *loop = NULL;
    struct t_names nm;
    memset(&nm, 0, sizeof nm);
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = 0;
    if (app_struct_open(&a, "test", &cfg, &sim)) {
        snprintf(p->error, sizeof p->error, "the plant configuration was rejected (see above)");
        p->input_error = 1;
        return OWT_E_CONFIG;
    }
    struct owt_plant plant;
    owt_sim_plant(sim, &plant);
    double dt_s = owt_sim_dt_s(sim);
    struct owt_ctl_loop_setup ls;
    memset(&ls, 0, sizeof ls);
    owt_emu_params_default(&ls.params);
    char dbc_path[T_PATH], map_path[T_PATH];
    if (!p->bus[0])
        owt_data_find("config/bus.yaml", p->bus, sizeof p->bus);
    if (!p->ctl[0])
        owt_data_find("config/ctl.yaml", p->ctl, sizeof p->ctl);
    rc = owt_cfg_load(p->bus, &bus, &d);
    if (!rc)
        rc = owt_emu_params_from_cfg(owt_cfg_root(bus), &ls.params, &d);
    if (!rc)
        rc = owt_cfg_get_path(owt_cfg_root(bus), "dbc", OWT_CFG_REQUIRED, dbc_path, sizeof dbc_path,
                              &d);
    if (!rc)
        rc = owt_cfg_get_path(owt_cfg_root(bus), "busmap", OWT_CFG_REQUIRED, map_path,
                              sizeof map_path, &d);
    if (!rc)
        rc = owt_cfg_check_unused(bus, &d);
    if (!rc)
        rc = owt_dbc_load(dbc_path, &dbc, &d);
    if (!rc)
        rc = owt_cfg_load(map_path, &map, &d);
    if (!rc)
        rc = plan_faults(p, pcfg, dt_s, &ls.params, &d);
    struct owt_ctl_params cp;
    struct owt_ctl ctl;
    const struct owt_cfg_node *cn = NULL;
    if (!rc)
        rc = owt_cfg_load(p->ctl, &ctlc, &d);
    for (size_t i = 0; !rc && i < p->n_ctl_set; i++)
        rc = owt_cfg_set(ctlc, p->ctl_set[i], &d);
    if (!rc) {
        cn = owt_cfg_child(owt_cfg_root(ctlc), "ctl");
        rc = owt_ctl_params_from_cfg(cn, &cp, &d);
    }
    if (!rc) {
        cp.dt_s = dt_s;
        rc = owt_ctl_init(&ctl, &cp, NAN);
    }
    if (!rc) {
        ls.dbc = dbc;
        ls.busmap = owt_cfg_root(map);
        ls.constants = cn ? owt_cfg_child(cn, "constants") : NULL;
        ls.plant = &plant;
        ls.params.period_s = dt_s;
        owt_ctl_loop_law_ref(&ctl, &ls.law);
        rc = owt_ctl_loop_create(&ls, &loop, &d);
    }
    if (!rc)
        rc = owt_cfg_check_unused(map, &d);
    if (!rc)
        rc = owt_cfg_check_unused(ctlc, &d);
    if (!rc)
        rc = names_init(&nm, dbc);
    /* expressions, parsed once (column: the text starts at the item's value) */
    for (size_t i = 0; !rc && i < p->n_ex; i++)
        if ((rc = owt_expr_parse(p->ex[i].cond, p->path, p->ex[i].line, 1, dt_s, resolve, &nm,
                                 &p->ex[i].e, &d)))
            d.column = file_column(p->path, d.line, p->ex[i].cond, d.column);
    for (size_t i = 0; !rc && i < p->n_steps; i++)
        if (p->steps[i].at_s < 0 &&
            (rc = owt_expr_parse(p->steps[i].when_text, p->path, p->steps[i].line, 1, dt_s, resolve,
                                 &nm, &p->steps[i].when, &d)))
            d.column = file_column(p->path, d.line, p->steps[i].when_text, d.column);
    if (rc) {
        diag_msg(p, &d, rc);
        goto out;
    }
    unsigned long long n = (unsigned long long)llround(p->duration_s / dt_s);
    int cmd_on = 1, hb_on = 1;
    struct owt_emu *emu = owt_ctl_loop_emu(loop);
    struct owt_emu_rec recs[64];
    owt_emu_log_enable(emu, 1);
    /* steps at 0 fire before the first step */
    for (size_t i = 0; i < p->n_steps; i++)
        if (p->steps[i].at_s >= 0 && p->steps[i].at_s < 0.5 * dt_s)
            fire(&p->steps[i], 0, loop, &cmd_on, &hb_on);
    for (unsigned long long k = 0; k < n; k++) {
        if ((rc = owt_ctl_loop_step(loop)) < 0) {
            uint64_t at = 0;
            owt_emu_stop_reason(emu, &at);
            snprintf(p->error, sizeof p->error, "the closed loop stopped at step %llu: %s",
                     (unsigned long long)owt_emu_step_index(emu), owt_strerror(rc));
            break;
        }
        size_t got;
        while ((got = owt_emu_log_drain(emu, recs, 64)) > 0)
            for (size_t r = 0; r < got; r++)
                if (recs[r].kind == OWT_EMU_REC_TX || recs[r].kind == OWT_EMU_REC_RX)
                    names_frame(&nm, &recs[r].f);
        const struct owt_sim_out *o = owt_emu_output(emu);
        for (size_t c = 0; c < nm.n_out; c++)
            memcpy(&nm.slots[c], (const char *)o + owt_sim_outputs[c].offset, sizeof(double));
        uint32_t fl = owt_emu_flags(emu);
        nm.slots[SLOT_FLAGS(&nm)] = fl;
        nm.slots[SLOT_WATCHDOG(&nm)] = (fl & OWT_EMU_F_WATCHDOG) ? 1 : 0;
        double t_s = o->t_s;
        for (size_t i = 0; i < p->n_ex; i++)
            check_expect(p, &p->ex[i], t_s, nm.slots, dt_s);
        /* triggers: actions from the next step on */
        for (size_t i = 0; i < p->n_steps; i++) {
            struct t_step *s = &p->steps[i];
            if (s->at_s < 0) {
                double v;
                owt_expr_eval(s->when, nm.slots, &v);
                if (!s->fired && v != 0 && !isnan(v))
                    fire(s, t_s, loop, &cmd_on, &hb_on);
            } else if (!s->fired && t_s + 0.5 * dt_s >= s->at_s) {
                fire(s, t_s, loop, &cmd_on, &hb_on);
            }
        }
    }
    owt_ctl_loop_finish(loop);
    /* what the run left open */
    double t_end = owt_emu_output(emu)->t_s;
    for (size_t i = 0; i < p->n_ex; i++) {
        struct t_expect *x = &p->ex[i];
        if (x->verdict != V_PENDING)
            continue;
        const struct t_step *s = &p->steps[x->step];
        if (!s->fired)
            decide(x, V_FAIL, t_end, NAN, "its step never triggered");
        else if (x->kind == K_ALWAYS && !rc)
            decide(x, V_PASS, t_end, x->started ? owt_expr_lhs(x->e) : NAN, "held to the end");
        else
            decide(x, V_FAIL, t_end, x->started ? owt_expr_lhs(x->e) : NAN,
                   "the run ended before the window closed");
    }
out:
    names_free(&nm);
    owt_ctl_loop_free(&loop);
    owt_sim_free(&sim);
    owt_dbc_free(&dbc);
    owt_cfg_free(&map);
    owt_cfg_free(&ctlc);
    owt_cfg_free(&bus);
    owt_cfg_free(&cfg);
    return rc;
}

/* ------------------------------------------------------------------- output ---- */

static const char *vname(int v)
{
    return v == V_PASS ? "pass" : v == V_FAIL ? "fail" : "error";
}

static void xml_text(FILE *f, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '<':
            fputs("&lt;", f);
            break;
        case '>':
            fputs("&gt;", f);
            break;
        case '&':
            fputs("&amp;", f);
            break;
        case '"':
            fputs("&quot;", f);
            break;
        default:
            if ((unsigned char)*s >= 0x20 || *s == '\t')
                fputc(*s, f);
        }
    }
}

static int write_junit(const char *path, const struct t_proc *p, unsigned flags)
{
    struct owt_out o;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_out_open(&o, path, flags, &d);
    if (rc)
        return rc;
    size_t nf = 0;
    for (size_t i = 0; i < p->n_ex; i++)
        nf += p->ex[i].verdict != V_PASS;
    int err = p->status == 3;
    fprintf(o.f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n");
    fprintf(o.f, "  <testsuite name=\"");
    xml_text(o.f, p->name);
    fprintf(o.f, "\" tests=\"%zu\" failures=\"%zu\" errors=\"%d\">\n", p->n_ex, err ? 0 : nf,
            err ? (int)p->n_ex : 0);
    for (size_t i = 0; i < p->n_ex; i++) {
        const struct t_expect *x = &p->ex[i];
        fprintf(o.f, "    <testcase classname=\"");
        xml_text(o.f, p->name);
        fprintf(o.f, "\" name=\"");
        xml_text(o.f, x->text);
        fprintf(o.f, "\">");
        if (err) {
            fprintf(o.f, "<error message=\"");
            xml_text(o.f, p->error);
            fprintf(o.f, "\"/>");
        } else if (x->verdict != V_PASS) {
            char msg[256];
            snprintf(msg, sizeof msg, "%s at t=%.6g s, value %.9g", x->why, x->t_s, x->value_si);
            fprintf(o.f, "<failure message=\"");
            xml_text(o.f, msg);
            fprintf(o.f, "\"/>");
        }
        fprintf(o.f, "</testcase>\n");
    }
    fprintf(o.f, "  </testsuite>\n</testsuites>\n");
    return owt_out_commit(&o, &d);
}

static int write_report(const char *path, const struct t_proc *p, unsigned flags)
{
    struct owt_out o;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_out_open(&o, path, flags, &d);
    if (rc)
        return rc;
    fprintf(o.f, "# Test procedure `%s`: %s\n\n", p->name, vname(p->status));
    if (p->status == 3)
        fprintf(o.f, "Error: %s\n\n", p->error);
    fprintf(o.f, "| # | expectation | verdict | t (s) | value (SI) | why |\n");
    fprintf(o.f, "|---|-------------|---------|------:|-----------:|-----|\n");
    for (size_t i = 0; i < p->n_ex; i++) {
        const struct t_expect *x = &p->ex[i];
        fprintf(o.f, "| %zu | `%s` | %s | %.6g | %.9g | %s |\n", i + 1, x->text, vname(x->verdict),
                x->t_s, x->value_si, x->why);
    }
    return owt_out_commit(&o, &d);
}

static void usage(FILE *f)
{
    fprintf(f, "usage: owt-hil test PROCEDURE.yaml [--in-process] [--junit FILE] [--out DIR] "
               "[--force]\n"
               "  runs the procedure against owt-ctl's law in process (lock-step, loop backend)\n"
               "  and prints one verdict line per expectation (docs/testing-firmware.md).\n"
               "  --junit FILE  JUnit XML, one testcase per expectation\n"
               "  --out DIR     DIR/report.md (created; must be empty unless --force)\n"
               "  exit 0: every expectation passed; 1: a failure or an error; 2: bad input\n");
}

int cmd_test(int argc, char **argv)
{
    const char *file = NULL, *junit = NULL, *out = NULL;
    int force = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--in-process"))
            continue;
        if (!strcmp(argv[i], "--force")) {
            force = 1;
        } else if (!strcmp(argv[i], "--junit") && i + 1 < argc) {
            junit = argv[++i];
        } else if (!strcmp(argv[i], "--out") && i + 1 < argc) {
            out = argv[++i];
        } else if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] == '-' || file) {
            fprintf(stderr, "owt-hil test: unexpected argument\n");
            usage(stderr);
            return 2;
        } else {
            file = argv[i];
        }
    }
    if (!file) {
        usage(stderr);
        return 2;
    }
    unsigned flags = force ? OWT_OUT_FORCE : 0;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    char msg[1200];
    if (out && owt_out_dir(out, flags, &d)) {
        fprintf(stderr, "owt-hil test: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 2;
    }
    if (junit && owt_out_check(junit, flags, &d)) {
        fprintf(stderr, "owt-hil test: %s\n", owt_diag_format(&d, msg, sizeof msg));
        return 2;
    }
    struct t_proc *p = calloc(1, sizeof *p);
    if (!p)
        return 1;
    snprintf(p->path, sizeof p->path, "%s", file);
    struct owt_cfg *pcfg = NULL;
    int st = 0;
    int rc = load_proc(file, p, &pcfg, &d);
    if (rc) {
        fprintf(stderr, "owt-hil test: %s\n", owt_diag_format(&d, msg, sizeof msg));
        st = 2;
        goto done;
    }
    rc = run_proc(p, pcfg);
    if (rc && p->input_error) {
        fprintf(stderr, "owt-hil test: %s\n", p->error);
        st = 2;
        goto done;
    }
    p->status = V_PASS;
    if (p->error[0])
        p->status = 3;
    for (size_t i = 0; i < p->n_ex; i++)
        if (p->ex[i].verdict != V_PASS && p->status == V_PASS)
            p->status = V_FAIL;
    for (size_t i = 0; i < p->n_ex; i++) {
        const struct t_expect *x = &p->ex[i];
        printf("%s: %s: %s (%s at t=%.6g s, value %.9g)\n", p->name, vname(x->verdict), x->text,
               x->why, x->t_s, x->value_si);
    }
    if (p->status == 3)
        printf("%s: error: %s\n", p->name, p->error);
    printf("procedure %s: %s\n", p->name, vname(p->status));
    st = p->status == V_PASS ? 0 : 1;
    if (junit && (rc = write_junit(junit, p, flags))) {
        fprintf(stderr, "owt-hil test: %s: cannot write: %s\n", junit, owt_strerror(rc));
        st = 1;
    }
    if (out) {
        char rp[T_PATH + 16];
        snprintf(rp, sizeof rp, "%s/report.md", out);
        if ((rc = write_report(rp, p, flags))) {
            fprintf(stderr, "owt-hil test: %s: cannot write: %s\n", rp, owt_strerror(rc));
            st = 1;
        }
    }
done:
    for (size_t i = 0; i < p->n_ex; i++)
        owt_expr_free(&p->ex[i].e);
    for (size_t i = 0; i < p->n_steps; i++)
        owt_expr_free(&p->steps[i].when);
    owt_cfg_free(&pcfg);
    free(p);
    return st;
}
