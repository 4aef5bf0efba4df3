/* app_sweep.c: sweep files and cases and the effective-configuration writer of `owt-hil
 * sweep` (app_sweep.h, docs/sweeps.md); metrics and aggregation: app_sweep_agg.c. */
#include "app_sweep.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "owt/analysis.h"
#include "owt/cfg.h"
#include "owt/out.h"
#include "owt/paths.h"

const char *const sw_channels[SW_N_CHANNELS] = {
    "tower_base_moment_fa_Nm", "tower_base_moment_ss_Nm", "mudline_moment_fa_Nm",
    "mudline_moment_ss_Nm",    "nacelle_accel_fa_mps2",   "nacelle_accel_ss_mps2",
    "blade1_root_moop_Nm",     "blade2_root_moop_Nm",     "blade3_root_moop_Nm",
    "blade1_root_mip_Nm",      "blade2_root_mip_Nm",      "blade3_root_mip_Nm",
};
const double sw_del_m[SW_N_M] = {3.0, 4.0, 10.0};

/* ---------------------------------------------------------------- the sweep file ---- */

struct sw_level { /* one level of a factor: a name and its overrides */
    char name[SW_NAME];
    int controller;           /* -1: not given */
    char emu_config[SW_PATH]; /* "": the sweep's */
    size_t n_set, n_ctl_set;
    char set[SW_MAX_SETS][SW_SET];
    char ctl_set[SW_MAX_SETS][SW_SET];
};

struct sw_factor {
    char name[SW_NAME];
    int is_speed, is_seed;
    size_t n;
    struct sw_level lv[SW_MAX_LEVELS];
};

static int copy_s(const struct owt_cfg_node *n, char *dst, size_t size, const char *src,
                  struct owt_diag *d)
{
    if (strlen(src) >= size)
        return owt_cfg_error(n, d, "value is too long (max %zu)", size - 1);
    memcpy(dst, src, strlen(src) + 1);
    return 0;
}

static int ctl_parse(const char *s)
{
    if (!strcmp(s, "none"))
        return SW_CTL_NONE;
    if (!strcmp(s, "owt-ctl"))
        return SW_CTL_REF;
    if (!strcmp(s, "discon"))
        return SW_CTL_DISCON;
    return -1;
}

static int load_list(const struct owt_cfg_node *l, char (*dst)[SW_SET], size_t *n,
                     struct owt_diag *d)
{
    *n = 0;
    if (!l)
        return 0;
    if (owt_cfg_kind(l) != OWT_CFG_SEQ || owt_cfg_len(l) > SW_MAX_SETS)
        return owt_cfg_error(l, d, "want a list of at most %d 'dotted.key=value'", SW_MAX_SETS);
    for (size_t i = 0; i < owt_cfg_len(l); i++) {
        const struct owt_cfg_node *it = owt_cfg_item(l, i);
        const char *v = owt_cfg_scalar(it);
        if (!v || !strchr(v, '=') || v[0] == '=')
            return owt_cfg_error(it, d, "want 'dotted.key=value'");
        int rc = copy_s(it, dst[i], SW_SET, v, d);
        if (rc)
            return rc;
        *n = i + 1;
    }
    return 0;
}

int sw_name_ok(const char *s)
{
    if (!*s)
        return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
              *s == '.' || *s == '_' || *s == '+' || *s == '-'))
            return 0;
    return 1;
}

/* "wind.hub_speed_mps" + "12" -> "hub_speed_mps12"-like short level names: the key's last
 * component without its unit, then the value */
static void value_label(const char *fname, const char *value, char *out, size_t size)
{
    char v[SW_NAME];
    size_t k = 0;
    for (const char *p = value; *p && k + 1 < sizeof v; p++)
        v[k++] = sw_name_ok((char[]){*p, 0}) ? *p : '_';
    v[k] = 0;
    snprintf(out, size, "%s%s", fname, v);
}

static int add_case(struct sw_spec *s, const struct owt_cfg_node *where, struct owt_diag *d)
{
    if (s->n_cases == SW_MAX_CASES)
        return owt_cfg_error(where, d, "more than %d cases", SW_MAX_CASES);
    struct sw_case *c = &s->cases[s->n_cases];
    memset(c, 0, sizeof *c);
    c->set = calloc(SW_MAX_SETS * (SW_MAX_FACTORS + 1), sizeof *c->set);
    c->ctl_set = calloc(SW_MAX_SETS * (SW_MAX_FACTORS + 1), sizeof *c->ctl_set);
    if (!c->set || !c->ctl_set) {
        free(c->set);
        free(c->ctl_set);
        return OWT_E_NOMEM;
    }
    c->controller = s->controller;
    memcpy(c->emu_config, s->emu_config, sizeof c->emu_config);
    s->n_cases++;
    return 0;
}

static void push_set(char (*dst)[SW_SET], size_t *n, size_t cap, const char *v)
{
    if (*n < cap)
        snprintf(dst[(*n)++], SW_SET, "%s", v);
}

#define CASE_SETS (SW_MAX_SETS * (SW_MAX_FACTORS + 1))

static int unique_labels(const struct sw_spec *s, const struct owt_cfg_node *where,
                         struct owt_diag *d)
{
    for (size_t i = 0; i < s->n_cases; i++)
        for (size_t j = 0; j < i; j++)
            if (!strcmp(s->cases[i].label, s->cases[j].label))
                return owt_diag_set(d, OWT_E_CONFIG, s->path, where ? owt_cfg_line(where) : 0,
                                    "cases %zu and %zu have the same name '%s'", j, i,
                                    s->cases[i].label);
    return 0;
}

/* The CSV case table: column `name` (the case folder), `controller` (none | owt-ctl),
 * `ctl.*` controller options, every other column an emulator key. */
static int load_table(struct sw_spec *s, const char *csv_path, const struct sw_level *common,
                      struct owt_diag *d)
{
    struct owt_csv *t = NULL;
    int rc = owt_csv_load(csv_path, &t, d);
    if (rc)
        return rc;
    size_t rows = owt_csv_rows(t), cols = owt_csv_cols(t);
    int cname = owt_csv_col(t, "name"), cctl = owt_csv_col(t, "controller");
    s->cases = calloc(rows ? rows : 1, sizeof *s->cases);
    if (!s->cases) {
        owt_csv_free(&t);
        return OWT_E_NOMEM;
    }
    for (size_t r = 0; r < rows && !rc; r++) {
        if ((rc = add_case(s, NULL, d)))
            break;
        struct sw_case *c = &s->cases[r];
        for (size_t j = 0; j < common->n_set; j++)
            push_set(c->set, &c->n_set, CASE_SETS, common->set[j]);
        for (size_t j = 0; j < common->n_ctl_set; j++)
            push_set(c->ctl_set, &c->n_ctl_set, CASE_SETS, common->ctl_set[j]);
        char group[SW_NAME] = "";
        for (size_t k = 0; k < cols; k++) {
            const char *col = owt_csv_col_name(t, k), *v = owt_csv_text(t, r, k);
            if (!v || !*v)
                continue; /* an empty cell: the configuration's value */
            if ((int)k == cname) {
                if (!sw_name_ok(v) || strlen(v) >= SW_NAME) {
                    rc = owt_diag_set(d, OWT_E_CONFIG, csv_path, owt_csv_line(t, r),
                                      "name: want letters, digits, '.', '_', '+', '-'");
                    break;
                }
                snprintf(c->label, sizeof c->label, "%s", v);
                continue;
            }
            if (!strcmp(col, "emulator_config")) { /* relative to the table's folder */
                const char *sl = strrchr(csv_path, '/');
                int w = v[0] == '/' || !sl ? snprintf(c->emu_config, sizeof c->emu_config, "%s", v)
                                           : snprintf(c->emu_config, sizeof c->emu_config,
                                                      "%.*s/%s", (int)(sl - csv_path), csv_path, v);
                if (w < 0 || (size_t)w >= sizeof c->emu_config) {
                    rc = owt_diag_set(d, OWT_E_CONFIG, csv_path, owt_csv_line(t, r),
                                      "path too long");
                    break;
                }
            } else if ((int)k == cctl) {
                if ((c->controller = ctl_parse(v)) < 0) {
                    rc = owt_diag_set(d, OWT_E_CONFIG, csv_path, owt_csv_line(t, r),
                                      "controller: want none, owt-ctl or discon");
                    break;
                }
            } else {
                char a[SW_SET];
                if (snprintf(a, sizeof a, "%s=%s", col, v) >= (int)sizeof a) {
                    rc = owt_diag_set(d, OWT_E_CONFIG, csv_path, owt_csv_line(t, r),
                                      "cell too long");
                    break;
                }
                if (!strncmp(col, "ctl.", 4))
                    push_set(c->ctl_set, &c->n_ctl_set, CASE_SETS, a);
                else
                    push_set(c->set, &c->n_set, CASE_SETS, a);
            }
            if (!strcmp(col, s->speed_key) || !strcmp(col, s->seed_key))
                continue;
            char lv[SW_NAME];
            value_label("", v, lv, sizeof lv);
            size_t gl = strlen(group);
            if (snprintf(group + gl, sizeof group - gl, "%s%s", gl ? "-" : "", lv) >=
                (int)(sizeof group - gl)) {
                rc = owt_diag_set(d, OWT_E_CONFIG, csv_path, owt_csv_line(t, r),
                                  "case group too long");
                break;
            }
        }
        if (!c->label[0])
            snprintf(c->label, sizeof c->label, "case%03zu", r);
        snprintf(c->group, sizeof c->group, "%s", group[0] ? group : "all");
    }
    owt_csv_free(&t);
    return rc ? rc : unique_labels(s, NULL, d);
}

/* The keys of a level (an option of a factor) besides its set lists; and of a factor. */
struct sw_keys {
    const char *name, *controller, *ctl_mode, *key;
};
#define T_ struct sw_keys
static const struct owt_cfg_field sw_level_fields[] = {
    OWT_CFG_STR_REQ(T_, "name", name),
    OWT_CFG_STR(T_, "controller", controller, NULL),
    OWT_CFG_STR(T_, "ctl_mode", ctl_mode, NULL),
};
static const struct owt_cfg_field sw_factor_fields[] = {
    OWT_CFG_STR_REQ(T_, "name", name),
    OWT_CFG_STR(T_, "key", key, NULL),
};
#undef T_
static const struct owt_cfg_field sw_level_path_fields[] = {
    OWT_CFG_PATH_KEEP(struct sw_level, "emulator_config", emu_config),
};

static int load_level(const struct owt_cfg_node *o, struct sw_level *x, struct owt_diag *d)
{
    struct sw_keys k = {NULL, NULL, NULL, NULL};
    int rc = owt_cfg_read_fields(o, OWT_CFG_TABLE(sw_level_fields), &k, d);
    if (!rc && (!sw_name_ok(k.name) || strlen(k.name) >= SW_NAME))
        rc = owt_cfg_error(o, d, "name: want letters, digits, '.', '_', '+', '-'");
    if (!rc)
        snprintf(x->name, sizeof x->name, "%s", k.name);
    x->controller = -1;
    if (!rc && k.controller && (x->controller = ctl_parse(k.controller)) < 0)
        rc = owt_cfg_error(owt_cfg_child(o, "controller"), d,
                           "controller: want none, owt-ctl or discon");
    if (!rc)
        rc = owt_cfg_read_fields(o, OWT_CFG_TABLE(sw_level_path_fields), x, d);
    if (!rc)
        rc = load_list(owt_cfg_child(o, "set"), x->set, &x->n_set, d);
    if (!rc)
        rc = load_list(owt_cfg_child(o, "ctl_set"), x->ctl_set, &x->n_ctl_set, d);
    const char *mode = k.ctl_mode;
    if (!rc && mode) {
        if (x->n_ctl_set == SW_MAX_SETS)
            return owt_cfg_error(o, d, "too many ctl_set");
        snprintf(x->ctl_set[x->n_ctl_set++], SW_SET, "ctl.damper.mode=%s", mode);
    }
    return rc;
}

static int load_factor(const struct owt_cfg_node *f, const struct sw_spec *s, struct sw_factor *x,
                       struct owt_diag *d)
{
    struct sw_keys k = {NULL, NULL, NULL, NULL};
    int rc = owt_cfg_read_fields(f, OWT_CFG_TABLE(sw_factor_fields), &k, d);
    if (!rc && (!sw_name_ok(k.name) || strlen(k.name) >= SW_NAME / 4))
        rc = owt_cfg_error(f, d, "name: want a short name of letters, digits, '.', '_', '-'");
    if (rc)
        return rc;
    const char *name = k.name, *key = k.key;
    snprintf(x->name, sizeof x->name, "%s", name);
    const struct owt_cfg_node *vals = owt_cfg_child(f, "values"),
                              *opts = owt_cfg_child(f, "options");
    if (!!key != !!vals || !!vals == !!opts)
        return owt_cfg_error(f, d, "a factor has either key and values, or options");
    if (key && strlen(key) >= SW_NAME)
        return owt_cfg_error(f, d, "key too long");
    const struct owt_cfg_node *l = vals ? vals : opts;
    if (owt_cfg_kind(l) != OWT_CFG_SEQ || owt_cfg_len(l) == 0 || owt_cfg_len(l) > SW_MAX_LEVELS)
        return owt_cfg_error(l, d, "want a list of 1 to %d levels", SW_MAX_LEVELS);
    x->n = owt_cfg_len(l);
    x->is_speed = key && !strcmp(key, s->speed_key);
    x->is_seed = key && !strcmp(key, s->seed_key);
    size_t ks = strlen(s->speed_key), kd = strlen(s->seed_key);
    for (size_t i = 0; i < x->n; i++) {
        const struct owt_cfg_node *it = owt_cfg_item(l, i);
        struct sw_level *lv = &x->lv[i];
        memset(lv, 0, sizeof *lv);
        lv->controller = -1;
        if (vals) {
            const char *v = owt_cfg_scalar(it);
            if (!v || !*v || strlen(v) > 40)
                return owt_cfg_error(it, d, "values: want a list of scalars");
            snprintf(lv->set[0], SW_SET, "%s=%s", key, v);
            if (!strncmp(key, "ctl.", 4)) {
                memcpy(lv->ctl_set[0], lv->set[0], SW_SET);
                lv->n_ctl_set = 1;
            } else {
                lv->n_set = 1;
            }
            value_label(name, v, lv->name, sizeof lv->name);
        } else if ((rc = load_level(it, lv, d))) {
            return rc;
        }
        /* a factor whose levels set the speed (or seed) key is the speed (seed) factor */
        for (size_t j = 0; j < lv->n_set; j++) {
            x->is_speed |= !strncmp(lv->set[j], s->speed_key, ks) && lv->set[j][ks] == '=';
            x->is_seed |= !strncmp(lv->set[j], s->seed_key, kd) && lv->set[j][kd] == '=';
        }
    }
    return 0;
}

/* The product of the factors, the first varying slowest. */
static int expand(struct sw_spec *s, const struct sw_factor *f, size_t nf,
                  const struct sw_level *common, const struct owt_cfg_node *where,
                  struct owt_diag *d)
{
    size_t total = 1;
    for (size_t i = 0; i < nf; i++) {
        total *= f[i].n;
        if (total > SW_MAX_CASES)
            return owt_cfg_error(where, d, "more than %d cases", SW_MAX_CASES);
    }
    s->cases = calloc(total, sizeof *s->cases);
    if (!s->cases)
        return OWT_E_NOMEM;
    for (size_t k = 0; k < total; k++) {
        int rc = add_case(s, where, d);
        if (rc)
            return rc;
        struct sw_case *c = &s->cases[k];
        for (size_t j = 0; j < common->n_set; j++)
            push_set(c->set, &c->n_set, CASE_SETS, common->set[j]);
        for (size_t j = 0; j < common->n_ctl_set; j++)
            push_set(c->ctl_set, &c->n_ctl_set, CASE_SETS, common->ctl_set[j]);
        size_t rest = k, stride = total;
        char label[SW_NAME * 2] = "", group[SW_NAME * 2] = "";
        for (size_t i = 0; i < nf; i++) {
            stride /= f[i].n;
            const struct sw_level *lv = &f[i].lv[rest / stride];
            rest %= stride;
            for (size_t j = 0; j < lv->n_set; j++)
                push_set(c->set, &c->n_set, CASE_SETS, lv->set[j]);
            for (size_t j = 0; j < lv->n_ctl_set; j++)
                push_set(c->ctl_set, &c->n_ctl_set, CASE_SETS, lv->ctl_set[j]);
            if (lv->controller >= 0)
                c->controller = lv->controller;
            if (lv->emu_config[0])
                memcpy(c->emu_config, lv->emu_config, sizeof c->emu_config);
            size_t ll = strlen(label);
            snprintf(label + ll, sizeof label - ll, "%s%s", ll ? "-" : "", lv->name);
            if (!f[i].is_speed && !f[i].is_seed) {
                size_t gl = strlen(group);
                snprintf(group + gl, sizeof group - gl, "%s%s", gl ? "-" : "", lv->name);
            }
        }
        if (strlen(label) >= SW_NAME || strlen(group) >= SW_NAME)
            return owt_cfg_error(where, d, "case name '%s' too long", label);
        memcpy(c->label, nf ? label : "case", strlen(nf ? label : "case") + 1);
        memcpy(c->group, group[0] ? group : "all", strlen(group[0] ? group : "all") + 1);
    }
    return unique_labels(s, where, d);
}

void sw_spec_free(struct sw_spec *s)
{
    for (size_t i = 0; i < s->n_cases; i++) {
        free(s->cases[i].set);
        free(s->cases[i].ctl_set);
    }
    free(s->cases);
    s->cases = NULL;
    s->n_cases = 0;
}

static void defaults(struct sw_spec *s)
{
    s->controller = SW_CTL_NONE;
    s->mean_speed_mps = 10.0; /* IEC class I: V_ave = 0.2 V_ref = 10 m/s (the IEA 22-MW, 1B) */
    snprintf(s->speed_key, sizeof s->speed_key, "wind.hub_speed_mps");
    snprintf(s->seed_key, sizeof s->seed_key, "wind.turb_seed");
    owt_data_find("config/default.yaml", s->emu_config, sizeof s->emu_config);
    owt_data_find("config/ctl.yaml", s->ctl_config, sizeof s->ctl_config);
    owt_data_find("config/experiments/bus_lockstep50.yaml", s->bus_config, sizeof s->bus_config);
}

static int ends_with(const char *s, const char *tail)
{
    size_t a = strlen(s), b = strlen(tail);
    return a >= b && !strcmp(s + a - b, tail);
}

#define T_ struct sw_spec
static const struct owt_cfg_field sw_file_fields[] = {
    OWT_CFG_TEXT(T_, "title", title, "owt-hil sweep"),
    OWT_CFG_PATH_KEEP(T_, "emulator_config", emu_config),
    OWT_CFG_PATH_KEEP(T_, "controller_config", ctl_config),
    OWT_CFG_PATH_KEEP(T_, "bus_config", bus_config),
    OWT_CFG_PATH_KEEP(T_, "discon_library", discon_lib),
    OWT_CFG_PATH_KEEP(T_, "discon_infile", discon_infile),
    OWT_CFG_NUM(T_, "discon_dt_s", discon_dt_s, 0, 10, 0),
};
static const struct owt_cfg_field sw_time_fields[] = {
    OWT_CFG_NUM(T_, "duration_s", duration_s, 0, 1e7, 0),
    OWT_CFG_NUM(T_, "dt_s", dt_s, 0, 10, 0),
    OWT_CFG_NUM(T_, "settle_s", settle_s, 0, 1e7, 0),
};
/* mean_speed_mps defaults to iec_class's */
static const struct owt_cfg_field sw_wind_fields[] = {
    OWT_CFG_NUM_KEEP(T_, "mean_speed_mps", mean_speed_mps, 0.1, 100),
    OWT_CFG_TEXT_KEEP(T_, "speed_key", speed_key),
    OWT_CFG_TEXT_KEEP(T_, "seed_key", seed_key),
};
#undef T_
struct sw_names {
    const char *controller, *iec_class;
};
static const struct owt_cfg_field sw_ctl_fields[] = {
    OWT_CFG_STR(struct sw_names, "controller", controller, "none"),
};
static const struct owt_cfg_field sw_class_fields[] = {
    OWT_CFG_STR(struct sw_names, "iec_class", iec_class, NULL),
};

struct sw_cases_file {
    char path[SW_PATH];
};
static const struct owt_cfg_field sw_cases_fields[] = {
    OWT_CFG_PATH(struct sw_cases_file, "cases", path, OWT_CFG_REQUIRED),
};

/* The sweep's keys besides the cases, factors and set lists. */
static int sw_read_keys(const struct owt_cfg_node *w, struct sw_spec *s, struct owt_diag *d)
{
    struct sw_names k = {NULL, NULL};
    int rc = owt_cfg_read_fields(w, OWT_CFG_TABLE(sw_file_fields), s, d);
    if (!rc)
        rc = owt_cfg_read_fields(w, OWT_CFG_TABLE(sw_ctl_fields), &k, d);
    if (!rc && (s->controller = ctl_parse(k.controller)) < 0)
        rc = owt_cfg_error(owt_cfg_child(w, "controller"), d,
                           "controller: want none, owt-ctl or discon");
    if (!rc)
        rc = owt_cfg_read_fields(w, OWT_CFG_TABLE(sw_time_fields), s, d);
    if (!rc)
        rc = owt_cfg_read_fields(w, OWT_CFG_TABLE(sw_class_fields), &k, d);
    if (!rc &&
        k.iec_class) { /* IEC 61400-1 table 1: V_ave = 0.2 V_ref, V_ref 50 / 42.5 / 37.5 m/s */
        const char *cls = k.iec_class;
        s->mean_speed_mps = !strcmp(cls, "I")     ? 10.0
                            : !strcmp(cls, "II")  ? 8.5
                            : !strcmp(cls, "III") ? 7.5
                                                  : -1;
        if (s->mean_speed_mps < 0)
            rc = owt_cfg_error(owt_cfg_child(w, "iec_class"), d, "iec_class: want I, II or III");
    }
    if (!rc)
        rc = owt_cfg_read_fields(w, OWT_CFG_TABLE(sw_wind_fields), s, d);
    return rc;
}

int sw_load(const char *path, struct sw_spec *s, struct owt_diag *d)
{
    memset(s, 0, sizeof *s);
    if (strlen(path) >= sizeof s->path)
        return owt_diag_set(d, OWT_E_CONFIG, "sweep", 0, "path too long");
    snprintf(s->path, sizeof s->path, "%s", path);
    defaults(s);
    struct sw_level *common = calloc(1, sizeof *common);
    struct sw_factor *f = calloc(SW_MAX_FACTORS, sizeof *f);
    struct owt_cfg *cfg = NULL;
    int rc = 0;
    if (!common || !f) {
        rc = OWT_E_NOMEM;
        goto out;
    }
    if (ends_with(path, ".csv")) {
        snprintf(s->title, sizeof s->title, "owt-hil sweep %s", path);
        rc = load_table(s, path, common, d);
        goto out;
    }
    if ((rc = owt_cfg_load(path, &cfg, d)))
        goto out;
    const struct owt_cfg_node *root = owt_cfg_root(cfg), *w = owt_cfg_child(root, "sweep");
    if (!w) {
        rc = owt_cfg_error(root, d, "no 'sweep' mapping");
        goto out;
    }
    rc = sw_read_keys(w, s, d);
    if (!rc)
        rc = load_list(owt_cfg_child(w, "set"), common->set, &common->n_set, d);
    if (!rc)
        rc = load_list(owt_cfg_child(w, "ctl_set"), common->ctl_set, &common->n_ctl_set, d);
    if (rc)
        goto out;
    const struct owt_cfg_node *cases = owt_cfg_child(w, "cases"),
                              *fac = owt_cfg_child(w, "factors");
    if (!!cases == !!fac) {
        rc = owt_cfg_error(w, d, "want either 'cases: TABLE.csv' or 'factors:'");
        goto out;
    }
    if (cases) {
        struct sw_cases_file tp;
        if ((rc = owt_cfg_read_fields(w, OWT_CFG_TABLE(sw_cases_fields), &tp, d)))
            goto out;
        rc = load_table(s, tp.path, common, d);
        goto out;
    }
    if (owt_cfg_kind(fac) != OWT_CFG_SEQ || owt_cfg_len(fac) > SW_MAX_FACTORS) {
        rc = owt_cfg_error(fac, d, "factors: want a list of at most %d factors", SW_MAX_FACTORS);
        goto out;
    }
    size_t nf = owt_cfg_len(fac);
    for (size_t i = 0; i < nf && !rc; i++)
        rc = load_factor(owt_cfg_item(fac, i), s, &f[i], d);
    if (!rc)
        rc = expand(s, f, nf, common, fac, d);
    if (!rc)
        rc = owt_cfg_check_unused(cfg, d);
    for (size_t i = 0; !rc && i < s->n_cases; i++)
        if (s->cases[i].controller == SW_CTL_DISCON && (!s->discon_lib[0] || !s->discon_infile[0]))
            rc = owt_cfg_error(w, d,
                               "case %s: controller discon needs discon_library and "
                               "discon_infile",
                               s->cases[i].label);
out:
    owt_cfg_free(&cfg);
    free(common);
    free(f);
    if (rc)
        sw_spec_free(s);
    return rc;
}

/* ------------------------------------------------------- effective configuration ---- */

static int plain_ok(const char *s)
{
    if (!*s || strlen(s) > 200 || s[0] == '-' || s[0] == '!' || s[0] == '&' || s[0] == '*')
        return 0;
    for (const char *p = s; *p; p++)
        if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') ||
              *p == '.' || *p == '_' || *p == '+' || *p == '-' || *p == '/'))
            return 0;
    return 1;
}

static void put_scalar(FILE *f, const char *s)
{
    if (plain_ok(s) || (s[0] == '-' && s[1] >= '0' && s[1] <= '9' && plain_ok(s + 1))) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            fprintf(f, "\\%c", *p);
        else if (*p < 0x20)
            fprintf(f, "\\x%02x", *p);
        else
            fputc(*p, f);
    }
    fputc('"', f);
}

/* A relative scalar naming an existing file or directory beside the file it came from. */
static int as_path(const struct owt_cfg_node *n, const char *v, char *out, size_t size)
{
    if (!v[0] || v[0] == '/' || strlen(v) > 900 || !owt_cfg_file(n) || strchr(v, '\n'))
        return 0;
    char dir[SW_PATH], p[SW_PATH * 2];
    snprintf(dir, sizeof dir, "%s", owt_cfg_file(n));
    char *sl = strrchr(dir, '/');
    if (sl)
        sl[1] = 0;
    else
        snprintf(dir, sizeof dir, "./");
    snprintf(p, sizeof p, "%s%s", dir, v);
    struct stat st;
    if (stat(p, &st) || !(S_ISREG(st.st_mode) || S_ISDIR(st.st_mode)))
        return 0;
    char real[PATH_MAX];
    if (!realpath(p, real) || strlen(real) >= size)
        return 0;
    snprintf(out, size, "%s", real);
    return 1;
}

static void write_node(FILE *f, const struct owt_cfg_node *n, int indent);

static void write_value(FILE *f, const struct owt_cfg_node *v, int indent)
{
    const char *s = owt_cfg_scalar(v);
    if (s) {
        char abs[SW_PATH];
        fputc(' ', f);
        put_scalar(f, as_path(v, s, abs, sizeof abs) ? abs : s);
        fputc('\n', f);
    } else if (owt_cfg_len(v) == 0) {
        fputs(owt_cfg_kind(v) == OWT_CFG_SEQ ? " []\n" : " {}\n", f);
    } else {
        fputc('\n', f);
        write_node(f, v, indent + 2);
    }
}

static void write_node(FILE *f, const struct owt_cfg_node *n, int indent)
{
    size_t len = owt_cfg_len(n);
    for (size_t i = 0; i < len; i++) {
        const struct owt_cfg_node *v = owt_cfg_item(n, i);
        fprintf(f, "%*s", indent, "");
        if (owt_cfg_kind(n) == OWT_CFG_MAP) {
            put_scalar(f, owt_cfg_key_at(n, i));
            fputc(':', f);
        } else {
            fputc('-', f);
        }
        write_value(f, v, indent);
    }
}

int sw_cfg_write(FILE *f, const struct owt_cfg_node *n)
{
    if (owt_cfg_kind(n) == OWT_CFG_SCALAR) {
        put_scalar(f, owt_cfg_scalar(n));
        fputc('\n', f);
    } else {
        write_node(f, n, 0);
    }
    return ferror(f) ? -EIO : 0;
}
