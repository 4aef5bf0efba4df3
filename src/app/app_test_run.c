/* app_test_run.c: one test procedure run in process against owt-ctl's law in lock-step
 * through the loop backend (owt/ctl_loop.h): the names of the expressions (plant outputs,
 * decoded bus signals of both directions, enumeration labels), the emulator faults of the
 * steps, the plant wrapper of the plant-side actions (sensor override, grid loss), the
 * triggers and the expectations' bookkeeping (docs/testing-firmware.md "Timing"). */
#include <ctype.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_loop.h"
#include "app_plant_act.h"
#include "app_struct.h"
#include "app_test.h"
#include "owt/cfg.h"
#include "owt/ctl.h"
#include "owt/ctl_loop.h"
#include "owt/dbc.h"
#include "owt/emu.h"
#include "owt/expr.h"
#include "owt/frame.h"
#include "owt/out.h"
#include "owt/paths.h"
#include "owt/quantities.h"
#include "owt/simulator.h"
#include "owt/wave.h"
#include "owt/wind.h"

/* ------------------------------------------------------------------- names ---- */

/* Slots: the plant outputs (owt_sim_outputs order), then "emu_flags", "watchdog", then every
 * DBC signal (message order), decoded from the frames of both directions. */
#define T_MAX_MSGS 512
struct t_names {
    const struct owt_dbc *dbc;
    size_t n_out, n_dbc, n_msg;
    size_t sig_base[T_MAX_MSGS]; /* first slot of message i */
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
    for (size_t i = 0; i < nm->n_msg; i++) {
        const struct owt_dbc_message *m = owt_dbc_message_at(nm->dbc, i);
        for (size_t j = 0; j < m->n_signals; j++)
            if (name_is(m->signals[j].name, name, len)) {
                *slot = SLOT_DBC0(nm) + nm->sig_base[i] + j;
                return 0;
            }
    }
    return OWT_E_NOTFOUND;
}

/* A label of a DBC signal's VAL_ table: matched case-insensitively in full, else as the
 * one label it begins ("safe" for SafeState); its value in the slot's (SI) units. */
static int label(void *ctx, size_t slot, const char *text, size_t len, double *value)
{
    const struct t_names *nm = ctx;
    if (slot < SLOT_DBC0(nm))
        return OWT_E_NOTFOUND;
    size_t k = slot - SLOT_DBC0(nm);
    for (size_t i = 0; i < nm->n_msg; i++) {
        const struct owt_dbc_message *m = owt_dbc_message_at(nm->dbc, i);
        if (k < nm->sig_base[i] || k >= nm->sig_base[i] + m->n_signals)
            continue;
        const struct owt_dbc_signal *s = &m->signals[k - nm->sig_base[i]];
        const struct owt_dbc_choice *hit = NULL;
        size_t n_prefix = 0;
        for (size_t c = 0; c < s->n_choices; c++) {
            const char *l = s->choices[c].label;
            if (strlen(l) == len && !strncasecmp(l, text, len)) {
                hit = &s->choices[c];
                n_prefix = 1;
                break;
            }
            if (strlen(l) > len && !strncasecmp(l, text, len)) {
                hit = &s->choices[c];
                n_prefix++;
            }
        }
        if (!hit || n_prefix != 1)
            return OWT_E_NOTFOUND;
        *value = ((double)hit->value * s->factor + s->offset) * nm->sig_k[k];
        return 0;
    }
    return OWT_E_NOTFOUND;
}

static int names_init(struct t_names *nm, const struct owt_dbc *dbc)
{
    memset(nm, 0, sizeof *nm);
    nm->dbc = dbc;
    nm->n_out = owt_sim_outputs_count;
    nm->n_msg = owt_dbc_n_messages(dbc);
    if (nm->n_msg > T_MAX_MSGS)
        return OWT_E_RANGE;
    for (size_t i = 0; i < nm->n_msg; i++) {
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
    for (size_t i = 0; i < nm->n_msg; i++) {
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
    for (size_t i = 0; i < nm->n_msg; i++) {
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

/* ------------------------------------------------------------------- faults ---- */

/* Every fault action becomes one emulator fault, planned at create: an at_s step's from its
 * trigger's step on (until its SPEC's until= or a clear_fault), a when step's inactive until
 * its trigger (owt_emu_fault_window). A clear_fault names an earlier fault by its SPEC. */
static int plan_faults(struct t_proc *p, double dt_s, struct owt_emu_params *ep, struct owt_diag *d)
{
    for (size_t i = 0; i < p->n_steps; i++) {
        struct t_step *s = &p->steps[i];
        for (size_t j = 0; j < s->n_act; j++) {
            struct t_action *a = &s->act[j];
            if (a->kind == A_CLEAR_FAULT) {
                a->fault = -1;
                for (size_t k = 0; k < i && a->fault < 0; k++)
                    for (size_t m = 0; m < p->steps[k].n_act; m++)
                        if (p->steps[k].act[m].kind == A_FAULT &&
                            !strcmp(p->steps[k].act[m].text, a->text))
                            a->fault = p->steps[k].act[m].fault;
                if (a->fault < 0)
                    return owt_diag_set(d, OWT_E_CONFIG, p->path, s->line,
                                        "clear_fault: no earlier step has this fault");
                continue;
            }
            if (a->kind != A_FAULT)
                continue;
            if (ep->n_faults == OWT_EMU_MAX_FAULTS)
                return owt_diag_set(d, OWT_E_CONFIG, p->path, s->line, "more than %d faults",
                                    OWT_EMU_MAX_FAULTS);
            if (strstr(a->text, "from="))
                return owt_diag_set(d, OWT_E_CONFIG, p->path, s->line,
                                    "a fault starts at its step's trigger (no from=)");
            if (s->at_s < 0 && strstr(a->text, "until="))
                return owt_diag_set(d, OWT_E_CONFIG, p->path, s->line,
                                    "a fault of a 'when' step ends with clear_fault (no until=)");
            char spec[T_TEXT + 64];
            unsigned long long from = s->at_s < 0 ? 0 : (unsigned long long)llround(s->at_s / dt_s);
            snprintf(spec, sizeof spec, "%s,from=%llu", a->text, from);
            struct owt_diag fd;
            memset(&fd, 0, sizeof fd);
            struct owt_emu_fault *f = &ep->faults[ep->n_faults];
            int rc = owt_emu_fault_parse(spec, f, &fd);
            if (rc)
                return owt_diag_set(d, rc, p->path, s->line, "fault: %s", fd.msg);
            if (s->at_s < 0) {
                f->from_step = UINT64_MAX; /* inactive until the trigger */
                f->until_step = 0;
            }
            a->fault = (int)ep->n_faults++;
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
    double start = x->kind == K_OVER || x->kind == K_END ? x->t1_s : 0;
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
    case K_END:
        if (rel + eps >= x->t2_s)
            decide(x, ok ? V_PASS : V_FAIL, t_s, lhs,
                   ok ? "true at the end of the window" : "false at the end of the window");
        break;
    default:
        if (!ok)
            decide(x, V_FAIL, t_s, lhs, "false");
        break;
    }
}

/* What the actions switch during a run. */
struct t_live {
    struct owt_ctl_loop *loop;
    struct owt_emu *emu;
    struct app_plant_act *plant;
    int cmd_on, hb_on, bad_cmd, bad_hb;
    uint64_t *from, *until; /* each fault's active steps as the run set them (the log) */
};

static void fire(struct t_step *s, double t_s, struct t_live *lv)
{
    s->fired = 1;
    s->t_fired_s = t_s;
    uint64_t next = owt_emu_step_index(lv->emu); /* the index of the next step */
    for (size_t j = 0; j < s->n_act; j++) {
        struct t_action *a = &s->act[j];
        switch (a->kind) {
        case A_FAULT:
            if (s->at_s < 0) {
                lv->from[a->fault] = next;
                lv->until[a->fault] = UINT64_MAX;
            }
            owt_emu_fault_window(lv->emu, (size_t)a->fault, lv->from[a->fault],
                                 lv->until[a->fault]);
            break;
        case A_CLEAR_FAULT: /* its last active step is the one just run */
            if (next - 1 < lv->until[a->fault])
                lv->until[a->fault] = next - 1;
            owt_emu_fault_window(lv->emu, (size_t)a->fault, lv->from[a->fault],
                                 lv->until[a->fault]);
            break;
        case A_STOP_CMD:
        case A_RESUME_CMD:
            lv->cmd_on = a->kind == A_RESUME_CMD;
            break;
        case A_STOP_HB:
        case A_RESUME_HB:
            lv->hb_on = a->kind == A_RESUME_HB;
            break;
        case A_CORRUPT_CMD:
            lv->bad_cmd = 1;
            break;
        case A_CORRUPT_HB:
            lv->bad_hb = 1;
            break;
        case A_UNCORRUPT:
            lv->bad_cmd = lv->bad_hb = 0;
            break;
        case A_OVERRIDE:
        case A_RELEASE:
        case A_GRID_LOSS:
        case A_GRID_BACK:
        case A_CASE: { /* on the plant from the next step on (and in the log's header) */
            struct app_pa_item it = {.step = next,
                                     .quantity = a->quantity,
                                     .value_si = a->value_si,
                                     .wave = a->wave,
                                     .wind = a->wind};
            it.kind = a->kind == A_OVERRIDE    ? APP_PA_OVERRIDE
                      : a->kind == A_RELEASE   ? APP_PA_RELEASE
                      : a->kind == A_GRID_LOSS ? APP_PA_GRID_LOSS
                      : a->kind == A_GRID_BACK ? APP_PA_GRID_BACK
                                               : APP_PA_CASE;
            for (size_t c = 0; a->text[c] && c + 1 < sizeof it.keys; c++)
                it.keys[c] = a->text[c] == '\n' ? ' ' : a->text[c];
            if (app_pa_add(lv->plant, &it) == 0)
                a->wave = NULL, a->wind = NULL; /* the schedule's now */
            break;
        }
        default:
            break;
        }
    }
    owt_ctl_loop_set_tx(lv->loop, lv->cmd_on, lv->hb_on);
    owt_ctl_loop_set_corrupt(lv->loop, lv->bad_cmd, lv->bad_hb);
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

/* The sea state and wind field of every case action, built before the run (an error in
 * them is an input error naming the step's line). */
static int prepare_cases(struct t_proc *p, struct owt_diag *d)
{
    char buf[T_PATH];
    const char *c = p->config[0] ? p->config : app_default_config(buf, sizeof buf);
    const char *sets[T_MAX_SETS];
    for (size_t k = 0; k < p->n_set; k++)
        sets[k] = p->set[k];
    for (size_t i = 0; i < p->n_steps; i++)
        for (size_t j = 0; j < p->steps[i].n_act; j++) {
            struct t_action *a = &p->steps[i].act[j];
            if (a->kind != A_CASE)
                continue;
            struct owt_diag cd;
            memset(&cd, 0, sizeof cd);
            int rc = app_pa_case_build(c, sets, p->n_set, a->text, &a->wave, &a->wind, &cd);
            if (rc)
                return owt_diag_set(d, rc, p->path, p->steps[i].line, "case: %s",
                                    cd.msg[0] ? cd.msg : owt_strerror(rc));
        }
    return 0;
}

static void free_cases(struct t_proc *p)
{
    for (size_t i = 0; i < p->n_steps; i++)
        for (size_t j = 0; j < p->steps[i].n_act; j++) {
            free(p->steps[i].act[j].wave);
            p->steps[i].act[j].wave = NULL;
            owt_wind_free(&p->steps[i].act[j].wind);
        }
}

/* Everything one run holds (freed by run_free). */
struct t_run {
    struct owt_cfg *cfg;
    struct owt_sim *sim;
    struct app_loop l; /* bus file, DBC, mapping, controller, loop (app_loop.h) */
    struct t_discon *discon;
    struct app_plant_act pa; /* the plant-side actions (app_plant_act.h) */
    struct owt_plant plant;  /* the wrapper the emulator steps (borrowed by it) */
    struct t_names nm;
    double dt_s;
    struct owt_emu_params params; /* as the emulator was created (the log's header) */
    uint64_t from[OWT_EMU_MAX_FAULTS], until[OWT_EMU_MAX_FAULTS];
    FILE *body; /* the log's frames, written after its header at the end */
};

static void run_free(struct t_run *r)
{
    if (r->body)
        fclose(r->body);
    names_free(&r->nm);
    app_loop_free(&r->l);
    app_test_discon_close(&r->discon);
    app_pa_free(&r->pa);
    owt_sim_free(&r->sim);
    owt_cfg_free(&r->cfg);
}

/* The bus configuration (DBC, mapping, emulator parameters with the procedure's faults),
 * the controller, the plant wrapper and the loop (app_loop.h, as sweep sets it up). */
static int setup_loop(struct t_proc *p, struct t_run *r, struct owt_diag *d)
{
    struct app_loop *l = &r->l;
    if (!p->bus[0]) /* a DISCON controller reads the DISCON mapping */
        owt_data_find(p->controller == T_CTL_DISCON ? "config/bus_discon.yaml" : "config/bus.yaml",
                      p->bus, sizeof p->bus);
    int rc = app_loop_read_bus(l, p->bus, d);
    if (!rc)
        rc = plan_faults(p, r->dt_s, &l->ls.params, d);
    if (!rc) { /* the inert-command status bits, as owt-hil run sets them for this turbine */
        int damper_off, torque_off;
        l->ls.params.status_bits = app_inert_bits(r->cfg, &damper_off, &torque_off);
    }
    if (!rc && p->controller == T_CTL_OWT) { /* owt-ctl's law with the procedure's ctl_set */
        if (!p->ctl[0])
            owt_data_find("config/ctl.yaml", p->ctl, sizeof p->ctl);
        rc = app_loop_load_ctl(l, p->ctl, d);
        for (size_t i = 0; !rc && i < p->n_ctl_set; i++)
            rc = owt_cfg_set(l->ctlc, p->ctl_set[i], d);
    } else if (!rc && p->controller == T_CTL_DISCON) {
        rc = app_test_discon_open(p->discon_lib, p->discon_infile, l->dbc, owt_cfg_root(l->map),
                                  r->dt_s, &l->ls.peer, &r->discon, d);
    } else if (!rc) {
        l->ls.external = 1;
    }
    if (!rc)
        rc = app_pa_init(&r->pa, r->sim, &r->plant);
    if (!rc) {
        l->ls.iface = p->iface;
        for (size_t i = 0; i < l->ls.params.n_faults; i++) {
            r->from[i] = l->ls.params.faults[i].from_step;
            r->until[i] = l->ls.params.faults[i].until_step;
        }
        rc = app_loop_create(l, r->dt_s, &r->plant, d);
        r->params = l->ls.params;
    }
    return rc;
}

/* Expressions, parsed once (column: where the text stands on its line). */
static int parse_exprs(struct t_proc *p, struct t_run *r, struct owt_diag *d)
{
    int rc = names_init(&r->nm, r->l.dbc);
    for (size_t i = 0; !rc && i < p->n_ex; i++)
        if ((rc = owt_expr_parse_labels(p->ex[i].cond, p->path, p->ex[i].line, 1, r->dt_s, resolve,
                                        label, &r->nm, &p->ex[i].e, d)))
            d->column = file_column(p->path, d->line, p->ex[i].cond, d->column);
    for (size_t i = 0; !rc && i < p->n_steps; i++)
        if (p->steps[i].at_s < 0 &&
            (rc = owt_expr_parse_labels(p->steps[i].when_text, p->path, p->steps[i].line, 1,
                                        r->dt_s, resolve, label, &r->nm, &p->steps[i].when, d)))
            d->column = file_column(p->path, d->line, p->steps[i].when_text, d->column);
    return rc;
}

/* One record as the emulator's logger writes it (candump -l; the lock-step log time). */
static void log_line(FILE *f, const struct owt_emu_rec *r)
{
    char text[FRAME_TEXT_MAX];
    frame_format(text, sizeof text, &r->f);
    int64_t t = r->t_ns < 0 ? 0 : r->t_ns;
    fprintf(f, "%s(%010" PRId64 ".%06" PRId64 ") test %s\n",
            r->kind == OWT_EMU_REC_RX_DEFERRED ? "# SYNC deferred (frames lost before it): " : "",
            t / 1000000000, (t % 1000000000) / 1000, text);
}

/* The ",until=N" of a fault's text, dropped (the header gives the run's window). */
static void fault_base(const char *text, char *out, size_t size)
{
    snprintf(out, size, "%s", text);
    for (char *u; (u = strstr(out, ",until=")) || (u = strstr(out, ",from="));) {
        char *end = strchr(u + 1, ',');
        memmove(u, end ? end : u + strlen(u), strlen(end ? end : u + strlen(u)) + 1);
    }
}

/* The run's log: the header owt-hil resim reads (as `owt-hil run --log` writes it), then the
 * frames. */
static int write_log(const struct t_proc *p, struct t_run *r)
{
    struct owt_out o;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_out_open(&o, p->log, p->log_flags, &d);
    if (rc)
        return rc;
    char rp[PATH_MAX], cfg[T_PATH];
    const char *c = p->config[0] ? p->config : app_default_config(cfg, sizeof cfg);
    fprintf(o.f, "# owt-hil run log: the run's configuration, read by owt-hil resim "
                 "(docs/bus.md 4.7)\n");
    fprintf(o.f, "# procedure: %s (owt-hil test, %s%s%s%s)\n", p->name,
            p->iface[0] ? "over " : "in process", p->iface,
            p->controller == T_CTL_OWT ? "" : ", controller ",
            p->controller == T_CTL_DISCON     ? "discon"
            : p->controller == T_CTL_EXTERNAL ? "external"
                                              : "");
    fprintf(o.f, "# config: %s\n", realpath(c, rp) ? rp : c);
    for (size_t i = 0; i < p->n_set; i++)
        fprintf(o.f, "# set: %s\n", p->set[i]);
    fprintf(o.f, "# bus_config: %s\n", realpath(p->bus, rp) ? rp : p->bus);
    fprintf(o.f, "# dbc: %s\n", realpath(r->l.files.dbc, rp) ? rp : r->l.files.dbc);
    fprintf(o.f, "# busmap: %s\n", realpath(r->l.files.busmap, rp) ? rp : r->l.files.busmap);
    int fd = 0;
    for (size_t i = 0; i < owt_dbc_n_messages(r->l.dbc); i++)
        fd |= owt_dbc_message_at(r->l.dbc, i)->is_fd;
    fprintf(o.f, "# fd: %d\n# mode: lockstep\n# period_s: %.17g\n# watchdog_timeout_s: %.17g\n", fd,
            r->params.period_s, r->params.watchdog_timeout_s);
    fprintf(o.f, "# out_of_range: %s\n# fault_seed: %" PRIu64 "\n",
            r->params.range_policy == OWT_EMU_REJECT ? "reject" : "clamp", r->params.seed);
    for (size_t i = 0; i < r->params.n_faults; i++) {
        if (r->from[i] > r->until[i])
            continue; /* never active */
        char base[OWT_EMU_FAULT_TEXT_MAX];
        fault_base(r->params.faults[i].text, base, sizeof base);
        fprintf(o.f, "# fault: %s,from=%" PRIu64, base, r->from[i]);
        if (r->until[i] != UINT64_MAX)
            fprintf(o.f, ",until=%" PRIu64, r->until[i]);
        fputc('\n', o.f);
    }
    app_pa_header(&r->pa, o.f);
    rewind(r->body);
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, r->body)) > 0)
        fwrite(buf, 1, n, o.f);
    return owt_out_commit(&o, &d);
}

/* After step k: decode its frames, take the plant outputs and the emulator's state. */
static void take_step(struct t_names *nm, struct owt_emu *emu, FILE *body)
{
    struct owt_emu_rec recs[64];
    size_t got;
    while ((got = owt_emu_log_drain(emu, recs, 64)) > 0)
        for (size_t i = 0; i < got; i++) {
            const struct owt_emu_rec *rc = &recs[i];
            if (rc->kind == OWT_EMU_REC_TX || rc->kind == OWT_EMU_REC_RX)
                names_frame(nm, &rc->f);
            if (body && rc->kind != OWT_EMU_REC_CMD)
                log_line(body, rc);
        }
    const struct owt_sim_out *o = owt_emu_output(emu);
    for (size_t c = 0; c < nm->n_out; c++)
        memcpy(&nm->slots[c], (const char *)o + owt_sim_outputs[c].offset, sizeof(double));
    uint32_t fl = owt_emu_flags(emu);
    nm->slots[SLOT_FLAGS(nm)] = fl;
    nm->slots[SLOT_WATCHDOG(nm)] = (fl & OWT_EMU_F_WATCHDOG) ? 1 : 0;
}

/* The closed loop, the expectations and the triggers, step by step; then what the run
 * left open. */
static int run_loop(struct t_proc *p, struct t_run *r)
{
    double dt_s = r->dt_s;
    unsigned long long n = (unsigned long long)llround(p->duration_s / dt_s);
    struct t_live lv = {.loop = r->l.loop,
                        .emu = owt_ctl_loop_emu(r->l.loop),
                        .plant = &r->pa,
                        .cmd_on = 1,
                        .hb_on = 1,
                        .from = r->from,
                        .until = r->until};
    int rc = 0;
    owt_emu_log_enable(lv.emu, 1);
    for (size_t i = 0; i < p->n_steps; i++) /* steps at 0 fire before the first step */
        if (p->steps[i].at_s >= 0 && p->steps[i].at_s < 0.5 * dt_s)
            fire(&p->steps[i], 0, &lv);
    for (unsigned long long k = 0; k < n; k++) {
        if ((rc = owt_ctl_loop_step(r->l.loop)) < 0) {
            snprintf(p->error, sizeof p->error, "the closed loop stopped at step %llu: %s",
                     (unsigned long long)owt_emu_step_index(lv.emu), owt_strerror(rc));
            break;
        }
        take_step(&r->nm, lv.emu, r->body);
        double t_s = owt_emu_output(lv.emu)->t_s;
        for (size_t i = 0; i < p->n_ex; i++)
            check_expect(p, &p->ex[i], t_s, r->nm.slots, dt_s);
        app_test_plot_record(p, k, t_s, dt_s);
        for (size_t i = 0; i < p->n_steps; i++) { /* triggers: actions from the next step on */
            struct t_step *s = &p->steps[i];
            if (s->at_s < 0) {
                double v;
                owt_expr_eval(s->when, r->nm.slots, &v);
                if (!s->fired && v != 0 && !isnan(v))
                    fire(s, t_s, &lv);
            } else if (!s->fired && t_s + 0.5 * dt_s >= s->at_s) {
                fire(s, t_s, &lv);
            }
        }
    }
    owt_ctl_loop_finish(r->l.loop);
    double t_end = owt_emu_output(lv.emu)->t_s;
    for (size_t i = 0; i < p->n_ex; i++) {
        struct t_expect *x = &p->ex[i];
        if (x->verdict != V_PENDING)
            continue;
        if (!p->steps[x->step].fired)
            decide(x, V_FAIL, t_end, NAN, "its step never triggered");
        else if (x->kind == K_ALWAYS && !rc)
            decide(x, V_PASS, t_end, x->started ? owt_expr_lhs(x->e) : NAN, "held to the end");
        else
            decide(x, V_FAIL, t_end, x->started ? owt_expr_lhs(x->e) : NAN,
                   "the run ended before the window closed");
    }
    return rc;
}

int app_test_run(struct t_proc *p)
{
    struct app_struct_args a;
    app_struct_args_init(&a);
    a.config = p->config[0] ? p->config : NULL;
    for (size_t i = 0; i < p->n_set; i++)
        a.sets[a.n_sets++] = p->set[i];
    a.duration_s = p->duration_s;
    struct t_run r;
    memset(&r, 0, sizeof r);
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    if (app_struct_open(&a, "test", &r.cfg, &r.sim)) {
        snprintf(p->error, sizeof p->error, "the plant configuration was rejected (see above)");
        p->input_error = 1;
        return OWT_E_CONFIG;
    }
    r.dt_s = owt_sim_dt_s(r.sim);
    int rc = setup_loop(p, &r, &d);
    if (!rc)
        rc = prepare_cases(p, &d);
    if (!rc)
        rc = parse_exprs(p, &r, &d);
    if (!rc)
        rc = app_test_plot_alloc(p, r.dt_s);
    if (!rc && p->log[0] && !(r.body = tmpfile()))
        rc = owt_diag_set(&d, OWT_E_CONFIG, p->log, 0, "cannot create a temporary file");
    if (rc) {
        diag_msg(p, &d, rc);
    } else {
        rc = run_loop(p, &r);
        int lrc = r.body ? write_log(p, &r) : 0;
        if (lrc && !p->error[0])
            snprintf(p->error, sizeof p->error, "%s: cannot write: %s", p->log, owt_strerror(lrc));
        if (!rc)
            rc = lrc;
        app_test_plot_write(p);
    }
    app_test_plot_free(p);
    free_cases(p);
    run_free(&r);
    return rc;
}
