/* app_experiment.c: experiment files (load, matrix expansion), per-case metrics from the
 * emulator's time-series CSV (owt/analysis.h), and the metrics CSV and markdown report.
 * See app_experiment.h and docs/experiments.md. */
#include "app_experiment.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "owt/analysis.h"
#include "owt/canlog.h"
#include "owt/dbc.h"
#include "owt/quantities.h"
#include "owt/units.h"
#include "owt/cfg.h"
#include "owt/ctl.h"
#include "owt/out.h"

/* Outputs inside the experiment's directory (checked empty, or --force): a temporary moved
 * onto path at the end, an existing file replaced but never through a symbolic link. */
static FILE *out_open(struct owt_out *o, const char *path)
{
    return owt_out_open(o, path, OWT_OUT_FORCE, NULL) == 0 ? o->f : NULL;
}

static int errno_or_eio(void)
{
    return errno ? errno : EIO;
}

static int copy_str(const struct owt_cfg_node *n, char *dst, size_t size, const char *src,
                    struct owt_diag *d)
{
    if (strlen(src) >= size)
        return owt_cfg_error(n, d, "'%s' is too long (max %zu)", src, size - 1);
    memcpy(dst, src, strlen(src) + 1);
    return 0;
}

static int load_list(const struct owt_cfg_node *set, char (*dst)[EXP_SET], size_t *n,
                     struct owt_diag *d)
{
    int rc = 0;
    if (owt_cfg_kind(set) != OWT_CFG_SEQ || owt_cfg_len(set) > EXP_MAX_SETS)
        return owt_cfg_error(set, d, "set: want a list of at most %d 'key=value'", EXP_MAX_SETS);
    for (size_t i = 0; !rc && i < owt_cfg_len(set); i++) {
        const struct owt_cfg_node *it = owt_cfg_item(set, i);
        const char *v = owt_cfg_scalar(it);
        if (!v || !strchr(v, '='))
            return owt_cfg_error(it, d, "set: want 'dotted.key=value'");
        rc = copy_str(it, dst[i], EXP_SET, v, d);
        *n = i + 1;
    }
    return rc;
}

static int load_sets(const struct owt_cfg_node *set, struct exp_option *x, struct owt_diag *d)
{
    return load_list(set, x->set, &x->n_set, d);
}

/* A file name of the experiment: "$NAME" from the environment, else relative to the file. */
static int get_path_env(const struct owt_cfg_node *o, const char *key, char *dst, size_t size,
                        struct owt_diag *d)
{
    const char *v = owt_cfg_scalar(owt_cfg_child(o, key));
    if (v && v[0] == '$') {
        const char *e = getenv(v + 1);
        owt_cfg_mark_used(owt_cfg_child(o, key));
        char qb[64];
        if (!e || !e[0])
            return owt_cfg_error(owt_cfg_child(o, key), d, "%s: environment variable %s is not set",
                                 key, owt_cfg_quote(v + 1, qb, sizeof qb));
        if (strlen(e) >= size)
            return owt_cfg_error(owt_cfg_child(o, key), d, "%s: path too long", key);
        memcpy(dst, e, strlen(e) + 1);
        return 0;
    }
    return owt_cfg_get_path(o, key, OWT_CFG_REQUIRED, dst, size, d);
}

static int load_discon(const struct owt_cfg_node *o, struct exp_option *x, struct owt_diag *d)
{
    x->discon[0] = x->discon_infile[0] = 0;
    int rc = 0;
    if (owt_cfg_child(o, "discon"))
        rc = get_path_env(o, "discon", x->discon, sizeof x->discon, d);
    if (!rc && owt_cfg_child(o, "discon_infile"))
        rc = get_path_env(o, "discon_infile", x->discon_infile, sizeof x->discon_infile, d);
    if (!rc && !x->discon[0] != !x->discon_infile[0])
        rc = owt_cfg_error(o, d, "discon and discon_infile go together");
    const struct owt_cfg_node *ds = owt_cfg_child(o, "discon_set");
    if (!rc && ds) {
        if (!x->discon[0])
            return owt_cfg_error(ds, d, "discon_set needs discon and discon_infile");
        if (owt_cfg_kind(ds) != OWT_CFG_MAP || owt_cfg_len(ds) > EXP_MAX_SETS)
            return owt_cfg_error(ds, d, "discon_set: want a mapping of at most %d KEY: value",
                                 EXP_MAX_SETS);
        for (size_t i = 0; i < owt_cfg_len(ds); i++) {
            const char *k = owt_cfg_key_at(ds, i), *v = owt_cfg_scalar(owt_cfg_item(ds, i));
            if (!k || !v || !k[0] || strpbrk(k, " \t=!") || strpbrk(v, "\n!"))
                return owt_cfg_error(owt_cfg_item(ds, i), d, "discon_set: want KEY: value");
            owt_cfg_mark_used(owt_cfg_item(ds, i));
            if (snprintf(x->discon_set[i], EXP_SET, "%s=%s", k, v) >= EXP_SET)
                return owt_cfg_error(owt_cfg_item(ds, i), d, "discon_set: too long");
            x->n_discon_set = i + 1;
        }
    }
    return rc;
}

/* The keys of an option besides its lists and its DISCON keys; a dimension's name. */
struct exp_option_keys {
    const char *name, *ctl_mode;
};
static const struct owt_cfg_field exp_option_names[] = {
    OWT_CFG_STR_REQ(struct exp_option_keys, "name", name),
    OWT_CFG_STR(struct exp_option_keys, "ctl_mode", ctl_mode, NULL),
};
static const struct owt_cfg_field exp_option_fields[] = {
    OWT_CFG_BOOL(struct exp_option, "quick", quick, 1),
    OWT_CFG_PATH(struct exp_option, "ctl_config", ctl_config, OWT_CFG_OPTIONAL),
};
static const struct owt_cfg_field exp_dimension_fields[] = {
    OWT_CFG_STR_REQ(struct exp_option_keys, "dimension", name),
};

static int load_option(const struct owt_cfg_node *o, struct exp_option *x, struct owt_diag *d)
{
    struct exp_option_keys k = {NULL, NULL};
    int rc = owt_cfg_read_fields(o, OWT_CFG_TABLE(exp_option_names), &k, d);
    const char *name = k.name, *mode = k.ctl_mode;
    if (!rc)
        rc = copy_str(o, x->name, sizeof x->name, name, d);
    if (!rc && strpbrk(x->name, " /,\t"))
        rc = owt_cfg_error(o, d, "option name '%s' must not hold spaces, '/' or ','", x->name);
    x->ctl_mode = -1;
    if (!rc && mode) {
        x->ctl_mode = owt_ctl_damper_mode_parse(mode);
        if (x->ctl_mode < 0)
            rc = owt_cfg_error(owt_cfg_child(o, "ctl_mode"), d,
                               "ctl_mode '%s': want off, passive or active", mode);
    }
    x->ctl_config[0] = 0;
    if (!rc)
        rc = owt_cfg_read_fields(o, OWT_CFG_TABLE(exp_option_fields), x, d);
    const struct owt_cfg_node *set = owt_cfg_child(o, "set");
    if (!rc && set)
        rc = load_sets(set, x, d);
    const struct owt_cfg_node *cset = owt_cfg_child(o, "ctl_set");
    if (!rc && cset)
        rc = load_list(cset, x->ctl_set, &x->n_ctl_set, d);
    if (!rc)
        rc = load_discon(o, x, d);
    return rc;
}

static int is_path_key(const char *k)
{
    static const char *const keys[] = {"PerfFileName", "OL_Filename", "DLL_FileName", "DLL_InFile"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
        if (!strcmp(k, keys[i]))
            return 1;
    return 0;
}

int exp_discon_infile_write(const char *src, const char *dst, const char (*sets)[EXP_SET], size_t n,
                            struct owt_diag *d)
{
    FILE *in = fopen(src, "r");
    if (!in)
        return owt_diag_set(d, -errno, src, 0, "cannot open the controller's parameter file");
    char dir[EXP_PATH];
    snprintf(dir, sizeof dir, "%s", src);
    char *slash = strrchr(dir, '/');
    if (slash)
        slash[1] = 0;
    else
        snprintf(dir, sizeof dir, "./");
    struct owt_out out = {0};
    int rc = owt_out_open(&out, dst, OWT_OUT_FORCE, d);
    if (rc) {
        fclose(in);
        return rc;
    }
    int used[EXP_MAX_SETS] = {0};
    char line[4096];
    int lineno = 0;
    while (!rc && fgets(line, sizeof line, in)) {
        lineno++;
        /* "value(s)   ! KEY  - comment": the key is the first word after the '!' */
        char *bang = strchr(line, '!');
        char key[128] = "";
        if (bang)
            sscanf(bang + 1, " %127[A-Za-z0-9_]", key);
        int done = 0;
        for (size_t i = 0; key[0] && i < n; i++) {
            size_t kl = strcspn(sets[i], "=");
            if (kl == strlen(key) && !strncmp(sets[i], key, kl)) {
                fprintf(out.f, "%-19s ", sets[i] + kl + 1);
                fputs(bang, out.f);
                used[i] = done = 1;
            }
        }
        if (!done && key[0] && is_path_key(key) && line[0] == '"' && line[1] != '/') {
            char *q = strchr(line + 1, '"');
            if (q && q < bang) {
                fprintf(out.f, "\"%s%.*s\"", dir, (int)(q - line - 1), line + 1);
                fputs(q + 1, out.f);
                done = 1;
            }
        }
        if (!done)
            fputs(line, out.f);
    }
    fclose(in);
    for (size_t i = 0; !rc && i < n; i++)
        if (!used[i])
            rc = owt_diag_set(d, OWT_E_CONFIG, src, 0, "discon_set: no line with key '%.*s'",
                              (int)strcspn(sets[i], "="), sets[i]);
    if (rc) {
        owt_out_abort(&out);
        return rc;
    }
    return owt_out_commit(&out, d);
}

#define T_ struct exp_spec
static const struct owt_cfg_field exp_file_fields[] = {
    OWT_CFG_TEXT(T_, "title", title, "owt-hil experiment"),
    OWT_CFG_PATH(T_, "emulator_config", emu_config, OWT_CFG_REQUIRED),
    OWT_CFG_PATH(T_, "controller_config", ctl_config, OWT_CFG_REQUIRED),
    OWT_CFG_PATH(T_, "bus_config", bus_config, OWT_CFG_REQUIRED),
};
/* in the bus settings: the DBC and mapping the emulator will use */
static const struct owt_cfg_field exp_bus_fields[] = {
    OWT_CFG_PATH(T_, "dbc", dbc, OWT_CFG_REQUIRED),
    OWT_CFG_PATH(T_, "busmap", busmap, OWT_CFG_REQUIRED),
};
static const struct owt_cfg_field exp_duration_fields[] = {
    OWT_CFG_NUM_REQ(T_, "duration_s", duration_s, 1e-3, 1e6),
};
/* quick_duration_s defaults to duration_s */
static const struct owt_cfg_field exp_time_fields[] = {
    OWT_CFG_NUM_KEEP(T_, "quick_duration_s", quick_duration_s, 1e-3, 1e6),
    OWT_CFG_NUM(T_, "settle_s", settle_s, 0, 1e6, 0),
    OWT_CFG_NUM_REQ(T_, "dt_s", dt_s, 1e-4, 10),
};
static const struct owt_cfg_field exp_column_fields[] = {
    OWT_CFG_TEXT(T_, "column_fa", col_fa, "nacelle_disp_fa_m"),
    OWT_CFG_TEXT(T_, "column_ss", col_ss, "nacelle_disp_ss_m"),
    OWT_CFG_TEXT(T_, "column_moment", col_moment, "tower_base_moment_fa_Nm"),
};
#undef T_
struct exp_compare {
    const char *compare, *baseline;
};
static const struct owt_cfg_field exp_compare_fields[] = {
    OWT_CFG_STR_REQ(struct exp_compare, "compare", compare),
    OWT_CFG_STR_REQ(struct exp_compare, "baseline", baseline),
};

/* The experiment's top-level keys (not the matrix) into s. */
static int exp_read_keys(const struct owt_cfg_node *e, struct exp_spec *s, struct exp_compare *k,
                         struct owt_diag *d)
{
    int rc = owt_cfg_read_fields(e, OWT_CFG_TABLE(exp_file_fields), s, d);
    if (!rc) {
        struct owt_cfg *bc = NULL;
        rc = owt_cfg_load(s->bus_config, &bc, d);
        if (!rc)
            rc = owt_cfg_read_fields(owt_cfg_root(bc), OWT_CFG_TABLE(exp_bus_fields), s, d);
        owt_cfg_free(&bc);
    }
    if (!rc)
        rc = owt_cfg_read_fields(e, OWT_CFG_TABLE(exp_duration_fields), s, d);
    s->quick_duration_s = s->duration_s;
    if (!rc)
        rc = owt_cfg_read_fields(e, OWT_CFG_TABLE(exp_time_fields), s, d);
    if (!rc)
        rc = owt_cfg_read_fields(e, OWT_CFG_TABLE(exp_compare_fields), k, d);
    if (!rc)
        rc = owt_cfg_read_fields(e, OWT_CFG_TABLE(exp_column_fields), s, d);
    if (rc)
        return rc;
    if (s->settle_s >= s->quick_duration_s || s->settle_s >= s->duration_s)
        return owt_cfg_error(owt_cfg_child(e, "settle_s"), d,
                             "settle_s must be shorter than duration_s and quick_duration_s");
    if (owt_cfg_child(e, "ctl_set") &&
        (rc = load_list(owt_cfg_child(e, "ctl_set"), s->common.ctl_set, &s->common.n_ctl_set, d)))
        return rc;
    if (owt_cfg_child(e, "set") && (rc = load_sets(owt_cfg_child(e, "set"), &s->common, d)))
        return rc;
    return 0;
}

/* The matrix: its dimensions and their options; the compared dimension and baseline. */
static int exp_read_matrix(const struct owt_cfg_node *e, struct exp_spec *s,
                           const struct exp_compare *k, struct owt_diag *d)
{
    int rc = 0;
    const struct owt_cfg_node *mx = owt_cfg_child(e, "matrix");
    if (!mx || owt_cfg_kind(mx) != OWT_CFG_SEQ || owt_cfg_len(mx) < 1 ||
        owt_cfg_len(mx) > EXP_MAX_DIMS)
        return owt_cfg_error(mx ? mx : e, d, "matrix: want a list of 1..%d dimensions",
                             EXP_MAX_DIMS);
    s->compare_dim = s->baseline_opt = -1;
    for (size_t i = 0; !rc && i < owt_cfg_len(mx); i++) {
        const struct owt_cfg_node *dn = owt_cfg_item(mx, i), *opts;
        struct exp_dim *x = &s->dim[i];
        struct exp_option_keys dk = {NULL, NULL};
        rc = owt_cfg_read_fields(dn, OWT_CFG_TABLE(exp_dimension_fields), &dk, d);
        if (!rc)
            rc = copy_str(dn, x->name, sizeof x->name, dk.name, d);
        if (rc)
            break;
        opts = owt_cfg_child(dn, "options");
        if (!opts || owt_cfg_kind(opts) != OWT_CFG_SEQ || owt_cfg_len(opts) < 1 ||
            owt_cfg_len(opts) > EXP_MAX_OPTS) {
            rc = owt_cfg_error(opts ? opts : dn, d, "options: want a list of 1..%d options",
                               EXP_MAX_OPTS);
            break;
        }
        for (size_t j = 0; !rc && j < owt_cfg_len(opts); j++) {
            rc = load_option(owt_cfg_item(opts, j), &x->opt[j], d);
            x->n_opt = j + 1;
        }
        if (!rc && !strcmp(x->name, k->compare)) {
            s->compare_dim = (int)i;
            for (size_t j = 0; j < x->n_opt; j++)
                if (!strcmp(x->opt[j].name, k->baseline))
                    s->baseline_opt = (int)j;
        }
        s->n_dim = i + 1;
    }
    if (!rc && s->compare_dim < 0)
        rc =
            owt_cfg_error(owt_cfg_child(e, "compare"), d, "compare: no dimension '%s'", k->compare);
    if (!rc && s->baseline_opt < 0)
        rc = owt_cfg_error(owt_cfg_child(e, "baseline"), d,
                           "baseline: dimension '%s' has no option '%s'", k->compare, k->baseline);
    if (!rc && !s->dim[s->compare_dim].opt[s->baseline_opt].quick)
        rc = owt_cfg_error(owt_cfg_child(e, "baseline"), d,
                           "the baseline option must be part of --quick");
    return rc;
}

int exp_load(const char *path, struct exp_spec *s, struct owt_diag *d)
{
    struct owt_cfg *cfg = NULL;
    memset(s, 0, sizeof *s);
    int rc = owt_cfg_load(path, &cfg, d);
    if (rc)
        return rc;
    snprintf(s->path, sizeof s->path, "%s", path);
    const struct owt_cfg_node *root = owt_cfg_root(cfg);
    const struct owt_cfg_node *e = owt_cfg_child(root, "experiment");
    struct exp_compare k = {NULL, NULL};
    if (!e)
        rc = owt_cfg_error(root, d, "no 'experiment' mapping");
    if (!rc)
        rc = exp_read_keys(e, s, &k, d);
    if (!rc)
        rc = exp_read_matrix(e, s, &k, d);
    if (!rc)
        rc = owt_cfg_check_unused(cfg, d);
    owt_cfg_free(&cfg);
    return rc;
}

size_t exp_expand(const struct exp_spec *s, int quick, struct exp_case *out, size_t max)
{
    size_t idx[EXP_MAX_DIMS] = {0}, n = 0;
    for (;;) {
        int ok = 1;
        for (size_t k = 0; k < s->n_dim; k++)
            if (quick && !s->dim[k].opt[idx[k]].quick)
                ok = 0;
        if (ok && n < max) {
            struct exp_case *c = &out[n];
            memset(c, 0, sizeof *c);
            c->ctl_mode = OWT_CTL_DAMPER_ACTIVE;
            c->ctl_config = s->ctl_config;
            size_t len = 0;
            for (size_t k = 0; k < s->n_dim; k++) {
                const struct exp_option *o = &s->dim[k].opt[idx[k]];
                c->opt[k] = idx[k];
                if (o->ctl_mode >= 0)
                    c->ctl_mode = o->ctl_mode;
                if (o->ctl_config[0])
                    c->ctl_config = o->ctl_config;
                if (o->discon[0]) {
                    c->discon = o->discon;
                    c->discon_infile = o->discon_infile;
                }
                int w =
                    snprintf(c->label + len, sizeof c->label - len, "%s%s", k ? "-" : "", o->name);
                if (w > 0 && (size_t)w < sizeof c->label - len)
                    len += (size_t)w;
            }
            n++;
        }
        size_t k = s->n_dim;
        while (k > 0) {
            k--;
            if (++idx[k] < s->dim[k].n_opt)
                break;
            idx[k] = 0;
            if (k == 0)
                goto done;
        }
        if (s->n_dim == 0)
            break;
    }
done:
    for (size_t i = 0; i < n; i++) {
        out[i].baseline = -1;
        for (size_t j = 0; j < n; j++) {
            int same = 1;
            for (size_t k = 0; k < s->n_dim; k++) {
                size_t want = (int)k == s->compare_dim ? (size_t)s->baseline_opt : out[i].opt[k];
                if (out[j].opt[k] != want)
                    same = 0;
            }
            if (same && j != i)
                out[i].baseline = (int)j;
        }
    }
    return n;
}

/* append ", " (or " (" first) and item to buf of size, truncating */
static void add_item(char *buf, size_t size, size_t *len, int *first, const char *item)
{
    if (*len >= size)
        return;
    int w = snprintf(buf + *len, size - *len, "%s%s", *first ? " (" : ", ", item);
    *first = 0;
    *len = w < 0 ? size : *len + (size_t)w;
}

void exp_case_controller(const struct exp_spec *s, const struct exp_case *c, char *buf, size_t size)
{
    if (!size)
        return;
    size_t len;
    int first = 1;
    if (c->discon) {
        const char *b = strrchr(c->discon, '/');
        snprintf(buf, size, "%s", b ? b + 1 : c->discon);
    } else {
        snprintf(buf, size, "owt-ctl %s", owt_ctl_damper_mode_name(c->ctl_mode));
    }
    len = strlen(buf);
    for (size_t d = 0; d <= s->n_dim; d++) {
        const struct exp_option *o = d == 0 ? &s->common : &s->dim[d - 1].opt[c->opt[d - 1]];
        size_t k = c->discon ? o->n_discon_set : o->n_ctl_set;
        for (size_t j = 0; j < k; j++)
            add_item(buf, size, &len, &first, c->discon ? o->discon_set[j] : o->ctl_set[j]);
    }
    if (!first && len + 1 < size) {
        buf[len] = ')';
        buf[len + 1] = 0;
    }
}

double exp_reduction_pct(double x, double base)
{
    if (!isfinite(x) || !isfinite(base) || base == 0.0)
        return NAN;
    return 100.0 * (1.0 - x / base);
}

static int column(const struct owt_csv *t, const char *name, size_t r0, size_t n, double *out)
{
    int c = owt_csv_col(t, name);
    if (c < 0)
        return OWT_E_NOTFOUND;
    for (size_t i = 0; i < n; i++) {
        out[i] = owt_csv_num(t, r0 + i, (size_t)c);
        if (!isfinite(out[i]))
            return OWT_E_PARSE;
    }
    return 0;
}

/* rms and peak of x about its mean */
static void about_mean(double *x, size_t n, double *mean, double *rms, double *peak)
{
    struct owt_stats st;
    if (owt_stats_compute(x, n, &st)) {
        *mean = *rms = *peak = NAN;
        return;
    }
    *mean = st.mean;
    *rms = st.rms_ac;
    *peak = fmax(st.max - st.mean, st.mean - st.min);
}

int exp_metrics_from_csv(const char *path, const struct exp_spec *s, struct exp_metrics *m,
                         struct owt_diag *d)
{
    struct owt_csv *t = NULL;
    double *x = NULL;
    int rc = owt_csv_load(path, &t, d);
    if (rc)
        return rc;
    memset(m, 0, sizeof *m);
    size_t rows = owt_csv_rows(t), r0 = 0;
    while (r0 < rows && owt_csv_num(t, r0, 0) < s->settle_s)
        r0++;
    size_t n = rows - r0;
    if (n < 16) {
        rc = owt_diag_set(d, OWT_E_PARSE, path, 0, "only %zu samples after settle_s %.6g s", n,
                          s->settle_s);
        goto out;
    }
    m->n = n;
    m->dt_s = (owt_csv_num(t, rows - 1, 0) - owt_csv_num(t, r0, 0)) / (double)(n - 1);
    x = malloc(n * sizeof *x);
    if (!x) {
        rc = OWT_E_NOMEM;
        goto out;
    }
    rc = column(t, s->col_fa, r0, n, x);
    if (rc) {
        rc = owt_diag_set(d, OWT_E_PARSE, path, 0, "column '%s' missing or not numeric", s->col_fa);
        goto out;
    }
    about_mean(x, n, &m->mean_fa_m, &m->rms_fa_m, &m->peak_fa_m);
    struct owt_summary_opts so = {.interp = OWT_FAS_INTERP_PARABOLIC, .f_lo_Hz = 0.05};
    struct owt_summary sum;
    rc = owt_summarize(x, n, m->dt_s, &so, &sum);
    if (rc) {
        rc = owt_diag_set(d, rc, path, 0, "spectrum of '%s': %s", s->col_fa, owt_strerror(rc));
        goto out;
    }
    m->df_Hz = sum.dominant.freq_Hz;
    double mean_ss;
    if (column(t, s->col_ss, r0, n, x) == 0)
        about_mean(x, n, &mean_ss, &m->rms_ss_m, &m->peak_ss_m);
    else
        m->rms_ss_m = m->peak_ss_m = NAN;
    m->stroke_fa_max_m = NAN;
    if (column(t, "damper_stroke_fa_m", r0, n, x) == 0) {
        m->stroke_fa_max_m = 0.0;
        for (size_t i = 0; i < n; i++)
            m->stroke_fa_max_m = fmax(m->stroke_fa_max_m, fabs(x[i]));
    }
    rc = column(t, s->col_moment, r0, n, x);
    if (rc) {
        rc = owt_diag_set(d, OWT_E_PARSE, path, 0, "column '%s' missing or not numeric",
                          s->col_moment);
        goto out;
    }
    struct owt_stats st;
    rc = owt_stats_compute(x, n, &st);
    m->rms_mb_fa_Nm = rc ? NAN : st.rms_ac;
    if (!rc)
        rc = owt_del_signal(x, n, OWT_DEL_M_STEEL, owt_del_neq_1hz((double)(n - 1) * m->dt_s),
                            &m->del_Nm);
    m->mb_min_Nm = st.min;
    m->mb_max_Nm = st.max;
out:
    free(x);
    owt_csv_free(&t);
    return rc;
}

int exp_write_csv(const char *path, const struct exp_spec *s, const struct exp_case *c,
                  const struct exp_metrics *m, size_t n)
{
    if (n > 0 && (!m || !c)) /* never from the callers */
        return -EINVAL;
    struct owt_out o;
    FILE *f = out_open(&o, path);
    if (!f)
        return -errno_or_eio();
    fprintf(f, "case");
    for (size_t k = 0; k < s->n_dim; k++)
        fprintf(f, ",%s", s->dim[k].name);
    fprintf(f, ",ctl_mode,baseline,samples,mean_fa_m,rms_fa_m,peak_fa_m,df_Hz,rms_ss_m,peak_ss_m,"
               "mb_fa_min_Nm,mb_fa_max_Nm,del_fa_Nm,rms_fa_reduction_pct,peak_fa_reduction_pct,"
               "del_fa_reduction_pct,rms_ss_reduction_pct,stroke_fa_max_m,rms_mb_fa_Nm,"
               "rms_mb_fa_reduction_pct,ctl_name\n");
    for (size_t i = 0; i < n; i++) {
        const struct exp_metrics *x = &m[i];
        const struct exp_metrics *b = c[i].baseline >= 0 ? &m[c[i].baseline] : NULL;
        char ctl[EXP_SET];
        exp_case_controller(s, &c[i], ctl, sizeof ctl);
        for (char *p = ctl; *p; p++)
            if (*p == ',' || *p == '"')
                *p = ';'; /* one CSV field without quoting */
        fprintf(f, "%s", c[i].label);
        for (size_t k = 0; k < s->n_dim; k++)
            fprintf(f, ",%s", s->dim[k].opt[c[i].opt[k]].name);
        fprintf(
            f,
            ",%s,%s,%zu,%.9g,%.9g,%.9g,%.6g,%.9g,%.9g,%.9g,%.9g,%.9g,%.4f,%.4f,%.4f,%.4f,%.6g,%.9g,"
            "%.4f,%s\n",
            owt_ctl_damper_mode_name(c[i].ctl_mode), b ? c[c[i].baseline].label : "", x->n,
            x->mean_fa_m, x->rms_fa_m, x->peak_fa_m, x->df_Hz, x->rms_ss_m, x->peak_ss_m,
            x->mb_min_Nm, x->mb_max_Nm, x->del_Nm,
            b ? exp_reduction_pct(x->rms_fa_m, b->rms_fa_m) : NAN,
            b ? exp_reduction_pct(x->peak_fa_m, b->peak_fa_m) : NAN,
            b ? exp_reduction_pct(x->del_Nm, b->del_Nm) : NAN,
            b ? exp_reduction_pct(x->rms_ss_m, b->rms_ss_m) : NAN, x->stroke_fa_max_m,
            x->rms_mb_fa_Nm, b ? exp_reduction_pct(x->rms_mb_fa_Nm, b->rms_mb_fa_Nm) : NAN, ctl);
    }
    return owt_out_commit(&o, NULL);
}

int exp_write_report(const char *path, const struct exp_spec *s, const struct exp_case *c,
                     const struct exp_metrics *m, size_t n, int quick, char (*plots)[EXP_PATH])
{
    struct owt_out o;
    FILE *f = out_open(&o, path);
    if (!f)
        return -errno_or_eio();
    fprintf(f, "# %s\n\n", s->title);
    fprintf(f,
            "Experiment file `%s`%s: %zu cases, lock-step closed loop (emulator `owt-hil run "
            "--lockstep` and the case's controller, `owt-ctl` or `owt-discon`, over the bus), %.6g "
            "s simulated at dt %.6g s each; metrics "
            "from t = %.6g s on. RMS and peak are about the mean (the static thrust offset "
            "removed); DEL: rainflow, Woehler m = 4, 1 Hz equivalent. Reductions are against "
            "the case with `%s = %s` and the same other settings (wind and wave seeds are part "
            "of the emulator configuration, so they are the same).\n\n",
            s->path, quick ? " (--quick)" : "", n, quick ? s->quick_duration_s : s->duration_s,
            s->dt_s, s->settle_s, s->dim[s->compare_dim].name,
            s->dim[s->compare_dim].opt[s->baseline_opt].name);
    fprintf(f, "| case | controller | RMS fa (m) | peak fa (m) | DF (Hz) | RMS ss (m) | "
               "Mb fa min (MNm) | Mb fa max (MNm) | RMS Mb fa (MNm) | DEL fa (MNm) | "
               "max stroke fa (m) |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (size_t i = 0; i < n; i++) {
        char ctl[EXP_SET];
        exp_case_controller(s, &c[i], ctl, sizeof ctl);
        for (char *p = ctl; *p; p++)
            if (*p == '|')
                *p = '/'; /* no cell break inside the name */
        fprintf(f, "| %s | %s | %.4g | %.4g | %.4g | %.4g | %.4g | %.4g | %.4g | %.4g | %.3g |\n",
                c[i].label, ctl, m[i].rms_fa_m, m[i].peak_fa_m, m[i].df_Hz, m[i].rms_ss_m,
                m[i].mb_min_Nm / 1e6, m[i].mb_max_Nm / 1e6, m[i].rms_mb_fa_Nm / 1e6,
                m[i].del_Nm / 1e6, m[i].stroke_fa_max_m);
    }
    fprintf(f, "\n## Reduction against the baseline\n\n| case | baseline | RMS fa | peak fa | "
               "RMS Mb fa | DEL fa | RMS ss | plot |\n|---|---|---|---|---|---|---|---|\n");
    for (size_t i = 0; i < n; i++) {
        int b = c[i].baseline;
        if (b < 0)
            continue;
        fprintf(f, "| %s | %s | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %.1f %% | %s%s%s |\n",
                c[i].label, c[b].label, exp_reduction_pct(m[i].rms_fa_m, m[b].rms_fa_m),
                exp_reduction_pct(m[i].peak_fa_m, m[b].peak_fa_m),
                exp_reduction_pct(m[i].rms_mb_fa_Nm, m[b].rms_mb_fa_Nm),
                exp_reduction_pct(m[i].del_Nm, m[b].del_Nm),
                exp_reduction_pct(m[i].rms_ss_m, m[b].rms_ss_m), plots && plots[i][0] ? "![](" : "",
                plots && plots[i][0] ? plots[i] : "", plots && plots[i][0] ? ")" : "");
    }
    return owt_out_commit(&o, NULL);
}

/* ---- candump log -> time series ---- */

#define LG_MAX_COL 64
struct lg_col {
    const struct owt_dbc_message *m;
    const struct owt_dbc_signal *sig;
    double k;
    char name[EXP_NAME];
    double v;
};

int exp_log_to_csv(const char *log, const char *dbc, const char *busmap, double dt_s,
                   const char *csv, size_t *rows, struct owt_diag *d)
{
    struct owt_dbc *db = NULL;
    struct owt_cfg *map = NULL;
    struct owt_canlog_reader *r = NULL;
    FILE *f = NULL;
    struct owt_out fo = {0};
    static struct lg_col col[LG_MAX_COL];
    size_t nc = 0;
    *rows = 0;
    int rc = owt_dbc_load(dbc, &db, d);
    if (!rc)
        rc = owt_cfg_load(busmap, &map, d);
    if (rc)
        goto out;
    const struct owt_cfg_node *tx = owt_cfg_child(owt_cfg_root(map), "tx");
    for (size_t i = 0; tx && i < owt_cfg_len(tx); i++) {
        const struct owt_cfg_node *it = owt_cfg_item(tx, i), *sigs = owt_cfg_child(it, "signals");
        const char *mname = owt_cfg_scalar(owt_cfg_child(it, "message"));
        const struct owt_dbc_message *m = mname ? owt_dbc_find_message(db, mname) : NULL;
        const struct owt_cfg_node *pn = owt_cfg_child(it, "period_ms");
        double period_ms = pn && owt_cfg_scalar(pn) ? strtod(owt_cfg_scalar(pn), NULL)
                           : m                      ? m->cycle_time_ms
                                                    : 0;
        if (!m || !(period_ms > 0 && period_ms <= dt_s * 1e3 * (1 + 1e-9)))
            continue;
        for (size_t j = 0; sigs && j < owt_cfg_len(sigs) && nc < LG_MAX_COL; j++) {
            const char *q = owt_cfg_scalar(owt_cfg_item(sigs, j));
            const struct owt_dbc_signal *sg = owt_dbc_find_signal(m, owt_cfg_key_at(sigs, j));
            double k;
            if (!q || !sg || !strncmp(q, "status.", 7) || owt_unit_factor(q, sg->unit, &k))
                continue;
            struct lg_col *c = &col[nc++];
            c->m = m;
            c->sig = sg;
            c->k = k;
            c->v = NAN;
            /* the column is the quantity's name in owt/quantities.h ("pitch_rad[0]" in a
             * mapping is "pitch1_rad"), as in `owt-hil sim`'s time series */
            const struct owt_quantity *oq =
                owt_quantity_find(owt_sim_outputs, owt_sim_outputs_count, q);
            snprintf(c->name, sizeof c->name, "%s", oq ? oq->name : q);
        }
    }
    if (!nc) {
        rc =
            owt_diag_set(d, OWT_E_CONFIG, busmap, 0, "no quantity is sent every %.6g s step", dt_s);
        goto out;
    }
    rc = owt_canlog_open(log, OWT_CANLOG_CANDUMP, 0, &r, d);
    if (rc)
        goto out;
    f = out_open(&fo, csv);
    if (!f) {
        rc = -errno_or_eio();
        owt_diag_set(d, rc, csv, 0, "cannot write: %s", owt_strerror(rc));
        goto out;
    }
    fprintf(f, "t_s");
    for (size_t i = 0; i < nc; i++)
        fprintf(f, ",%s", col[i].name);
    fputc('\n', f);
    struct owt_canlog_rec rec;
    int64_t cur = INT64_MIN;
    int have = 0;
    for (;;) {
        rc = owt_canlog_next(r, &rec, d);
        if (rc < 0)
            goto out;
        if (rc == 0 || rec.f.t_ns != cur) {
            if (have) {
                int all = 1;
                for (size_t i = 0; i < nc; i++)
                    if (isnan(col[i].v))
                        all = 0;
                if (all) {
                    fprintf(f, "%.9f", (double)cur * 1e-9);
                    for (size_t i = 0; i < nc; i++)
                        fprintf(f, ",%.9g", col[i].v);
                    fputc('\n', f);
                    (*rows)++;
                }
            }
            if (rc == 0)
                break;
            cur = rec.f.t_ns;
            have = 0;
        }
        for (size_t i = 0; i < nc; i++) {
            double phys;
            if (col[i].m->id == rec.f.id &&
                owt_dbc_decode(col[i].m, col[i].sig, rec.f.data, rec.f.len, &phys) == 0) {
                col[i].v = phys / col[i].k;
                have = 1;
            }
        }
    }
    f = NULL;
    rc = owt_out_commit(&fo, d);
out:
    owt_out_abort(&fo); /* a failed conversion leaves no half-written CSV */
    owt_canlog_close(&r);
    owt_cfg_free(&map);
    owt_dbc_free(&db);
    return rc;
}
