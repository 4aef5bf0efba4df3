/* app_sweep_agg.c: the per-case metrics of `owt-hil sweep` (statistics and rainflow DELs of
 * the sweep channels after settle_s) and the aggregation of a run's cases (IEC 61400-1
 * Rayleigh weights, lifetime DELs, metrics.csv, lifetime.csv, report.md, plots)
 * (app_sweep.h, docs/sweeps.md). The sweep file and its cases: app_sweep.c. */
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

/* ------------------------------------------------------------------- metrics ---- */

int sw_metrics_from_csv(const char *csv, double settle_s, struct sw_metrics *m, struct owt_diag *d)
{
    struct owt_csv *t = NULL;
    int rc = owt_csv_load(csv, &t, d);
    if (rc)
        return rc;
    size_t rows = owt_csv_rows(t), i0 = 0;
    double *x = rows ? malloc(rows * sizeof *x) : NULL;
    if (!x || rows < 3) {
        owt_csv_free(&t);
        free(x);
        return rows < 3 ? owt_diag_set(d, OWT_E_RANGE, csv, 0, "fewer than 3 rows") : OWT_E_NOMEM;
    }
    double t0 = owt_csv_num(t, 0, 0), dt = owt_csv_num(t, 1, 0) - t0;
    while (i0 < rows && owt_csv_num(t, i0, 0) < t0 + settle_s - 0.5 * dt)
        i0++;
    size_t n = rows - i0;
    if (n < 3) {
        owt_csv_free(&t);
        free(x);
        return owt_diag_set(d, OWT_E_RANGE, csv, 0, "fewer than 3 rows after settle_s");
    }
    m->duration_s = (double)(n - 1) * dt;
    for (size_t c = 0; c < SW_N_CHANNELS && !rc; c++) {
        struct sw_channel_metrics *cm = &m->ch[c];
        memset(cm, 0, sizeof *cm);
        int col = owt_csv_col(t, sw_channels[c]);
        if (col < 0)
            continue;
        for (size_t i = 0; i < n; i++)
            x[i] = owt_csv_num(t, i0 + i, (size_t)col);
        struct owt_stats st;
        if ((rc = owt_stats_compute(x, n, &st))) {
            rc = owt_diag_set(d, rc, csv, 0, "column %s: not finite", sw_channels[c]);
            break;
        }
        cm->present = 1;
        cm->mean = st.mean;
        cm->std = st.std;
        cm->min = st.min;
        cm->max = st.max;
        for (size_t k = 0; k < SW_N_M && !rc; k++)
            rc = owt_del_signal(x, n, sw_del_m[k], owt_del_neq_1hz(m->duration_s), &cm->del[k]);
    }
    owt_csv_free(&t);
    free(x);
    return rc;
}

static const char *const stat_names[4 + SW_N_M] = {"mean", "std",  "min",  "max",
                                                   "del3", "del4", "del10"};

void sw_metrics_header(FILE *f)
{
    fprintf(f, "index,case,group,speed_mps,seed,duration_s");
    for (size_t c = 0; c < SW_N_CHANNELS; c++)
        for (size_t k = 0; k < 4 + SW_N_M; k++)
            fprintf(f, ",%s_%s", sw_channels[c], stat_names[k]);
    fputc('\n', f);
}

void sw_metrics_row(FILE *f, const struct sw_metrics *m)
{
    fprintf(f, "%zu,%s,%s,%.9g,%.9g,%.9g", m->index, m->label, m->group, m->speed_mps, m->seed,
            m->duration_s);
    for (size_t c = 0; c < SW_N_CHANNELS; c++) {
        const struct sw_channel_metrics *cm = &m->ch[c];
        double v[4 + SW_N_M] = {cm->mean,   cm->std,    cm->min,   cm->max,
                                cm->del[0], cm->del[1], cm->del[2]};
        for (size_t k = 0; k < 4 + SW_N_M; k++)
            if (cm->present)
                fprintf(f, ",%.9g", v[k]);
            else
                fputs(",", f);
    }
    fputc('\n', f);
}

int sw_metrics_write(const char *path, const struct sw_metrics *m)
{
    struct owt_out o;
    int rc = owt_out_open(&o, path, OWT_OUT_FORCE, NULL);
    if (rc)
        return rc;
    sw_metrics_header(o.f);
    sw_metrics_row(o.f, m);
    return owt_out_commit(&o, NULL);
}

int sw_metrics_read(const char *path, struct sw_metrics *m, struct owt_diag *d)
{
    struct owt_csv *t = NULL;
    memset(m, 0, sizeof *m);
    int rc = owt_csv_load(path, &t, d);
    if (rc)
        return rc;
    if (owt_csv_rows(t) != 1 || owt_csv_cols(t) != 6 + SW_N_CHANNELS * (4 + SW_N_M)) {
        owt_csv_free(&t);
        return owt_diag_set(d, OWT_E_PARSE, path, 0, "not a case metrics file");
    }
    m->index = (size_t)owt_csv_num(t, 0, 0);
    snprintf(m->label, sizeof m->label, "%s", owt_csv_text(t, 0, 1));
    snprintf(m->group, sizeof m->group, "%s", owt_csv_text(t, 0, 2));
    m->speed_mps = owt_csv_num(t, 0, 3);
    m->seed = owt_csv_num(t, 0, 4);
    m->duration_s = owt_csv_num(t, 0, 5);
    for (size_t c = 0; c < SW_N_CHANNELS; c++) {
        struct sw_channel_metrics *cm = &m->ch[c];
        size_t b = 6 + c * (4 + SW_N_M);
        const char *first = owt_csv_text(t, 0, b);
        cm->present = first && *first;
        if (!cm->present)
            continue;
        /* the values as written (%.9g) */
        cm->mean = owt_csv_num(t, 0, b);
        cm->std = owt_csv_num(t, 0, b + 1);
        cm->min = owt_csv_num(t, 0, b + 2);
        cm->max = owt_csv_num(t, 0, b + 3);
        for (size_t k = 0; k < SW_N_M; k++)
            cm->del[k] = owt_csv_num(t, 0, b + 4 + k);
    }
    owt_csv_free(&t);
    return 0;
}

/* --------------------------------------------------------------- aggregation ---- */

double sw_rayleigh_cdf(double v_mps, double mean_mps)
{
    if (!(v_mps > 0))
        return 0;
    double r = v_mps / (2.0 * mean_mps);
    return 1.0 - exp(-M_PI * r * r);
}

int sw_rayleigh_weights(const double *v, size_t n, double mean_mps, double *w)
{
    if (n == 0 || !(mean_mps > 0))
        return OWT_E_RANGE;
    for (size_t i = 1; i < n; i++)
        if (!(v[i] > v[i - 1]))
            return OWT_E_RANGE;
    if (n == 1) {
        w[0] = 1.0;
        return 0;
    }
    double sum = 0;
    for (size_t i = 0; i < n; i++) {
        double lo = i == 0 ? v[0] - 0.5 * (v[1] - v[0]) : 0.5 * (v[i - 1] + v[i]);
        double hi = i == n - 1 ? v[n - 1] + 0.5 * (v[n - 1] - v[n - 2]) : 0.5 * (v[i] + v[i + 1]);
        w[i] = sw_rayleigh_cdf(hi, mean_mps) - sw_rayleigh_cdf(lo < 0 ? 0 : lo, mean_mps);
        sum += w[i];
    }
    if (!(sum > 0))
        return OWT_E_RANGE;
    for (size_t i = 0; i < n; i++)
        w[i] /= sum;
    return 0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int sw_lifetime_del(const double *speed, const double *del, size_t n, double m, double mean_mps,
                    double *del_life)
{
    if (n == 0 || !(m > 0))
        return OWT_E_RANGE;
    double *v = malloc(2 * n * sizeof *v);
    if (!v)
        return OWT_E_NOMEM;
    double *w = v + n;
    memcpy(v, speed, n * sizeof *v);
    qsort(v, n, sizeof *v, cmp_double);
    size_t nb = 0;
    for (size_t i = 0; i < n; i++)
        if (nb == 0 || v[i] != v[nb - 1])
            v[nb++] = v[i];
    int rc = sw_rayleigh_weights(v, nb, mean_mps, w);
    double sum = 0;
    for (size_t b = 0; !rc && b < nb; b++) {
        double s = 0;
        size_t k = 0;
        for (size_t i = 0; i < n; i++)
            if (speed[i] == v[b]) {
                s += pow(del[i], m);
                k++;
            }
        sum += w[b] * s / (double)k;
    }
    if (!rc)
        *del_life = pow(sum, 1.0 / m);
    free(v);
    return rc;
}

/* The run file written by `owt-hil sweep` (dir/sweep.yaml): title, mean speed, case labels. */
struct sw_run {
    char title[SW_SET];
    double mean_speed_mps;
    size_t n;
    char (*label)[SW_NAME];
};

/* The keys of sweep_run: besides its cases (the file owt-hil sweep writes). */
struct sw_run_keys {
    const char *title;
    double mean_speed_mps;
};
static const struct owt_cfg_field sw_run_fields[] = {
    OWT_CFG_STR(struct sw_run_keys, "title", title, ""),
    OWT_CFG_NUM_REQ(struct sw_run_keys, "mean_speed_mps", mean_speed_mps, 0.1, 100),
};

static int read_run(const char *dir, struct sw_run *r, struct owt_diag *d)
{
    char p[SW_PATH + 32];
    snprintf(p, sizeof p, "%s/sweep.yaml", dir);
    struct owt_cfg *cfg = NULL;
    int rc = owt_cfg_load(p, &cfg, d);
    if (rc)
        return rc;
    const struct owt_cfg_node *w = owt_cfg_child(owt_cfg_root(cfg), "sweep_run"), *l;
    struct sw_run_keys k = {"", 0};
    if (!w || !(l = owt_cfg_child(w, "cases")) || owt_cfg_kind(l) != OWT_CFG_SEQ) {
        owt_cfg_free(&cfg);
        return owt_diag_set(d, OWT_E_CONFIG, p, 0, "not a sweep run file (sweep_run: cases:)");
    }
    rc = owt_cfg_read_fields(w, OWT_CFG_TABLE(sw_run_fields), &k, d);
    if (!rc) {
        snprintf(r->title, sizeof r->title, "%s", k.title);
        r->mean_speed_mps = k.mean_speed_mps;
    }
    r->n = owt_cfg_len(l);
    r->label = calloc(r->n ? r->n : 1, sizeof *r->label);
    if (!rc && !r->label)
        rc = OWT_E_NOMEM;
    for (size_t i = 0; !rc && i < r->n; i++) {
        const char *s = owt_cfg_scalar(owt_cfg_item(l, i));
        if (!s || !sw_name_ok(s) || strlen(s) >= SW_NAME)
            rc = owt_cfg_error(owt_cfg_item(l, i), d, "case name");
        else
            snprintf(r->label[i], SW_NAME, "%s", s);
    }
    owt_cfg_free(&cfg);
    return rc;
}

static void plot_channel(const char *dir, size_t c, const struct sw_metrics *m, size_t n,
                         char (*groups)[SW_NAME], size_t ng, FILE *report)
{
    char dat[SW_PATH + 64], png[SW_PATH + 64], gp[SW_PATH + 64];
    snprintf(dat, sizeof dat, "%s/plots/del4_%s.dat", dir, sw_channels[c]);
    snprintf(png, sizeof png, "%s/plots/del4_%s.png", dir, sw_channels[c]);
    snprintf(gp, sizeof gp, "%s/plots/del4_%s.gp", dir, sw_channels[c]);
    struct owt_out o;
    if (owt_out_open(&o, dat, OWT_OUT_FORCE, NULL))
        return;
    for (size_t g = 0; g < ng; g++) { /* one gnuplot data block per group, cases in order */
        fprintf(o.f, "# %s\n", groups[g]);
        for (size_t i = 0; i < n; i++)
            if (!strcmp(m[i].group, groups[g]))
                fprintf(o.f, "%.9g %.9g\n", m[i].speed_mps, m[i].ch[c].del[1]);
        fprintf(o.f, "\n\n");
    }
    if (owt_out_commit(&o, NULL))
        return;
    if (owt_out_open(&o, gp, OWT_OUT_FORCE, NULL))
        return;
    fprintf(o.f, "set terminal pngcairo size 800,500 noenhanced\nset output '%s'\n", png);
    fprintf(o.f, "set xlabel 'hub wind speed (m/s)'\nset ylabel 'DEL m=4, 1 Hz (%s)'\n",
            sw_channels[c]);
    fprintf(o.f, "set key outside right\nset grid\nplot ");
    for (size_t g = 0; g < ng; g++)
        fprintf(o.f, "%s'%s' index %zu with linespoints title '%s'", g ? ", " : "", dat, g,
                groups[g]);
    fprintf(o.f, "\n");
    if (owt_out_commit(&o, NULL))
        return;
    char cmd[3 * SW_PATH];
    snprintf(cmd, sizeof cmd, "gnuplot '%s' >/dev/null 2>&1", gp);
    if (strchr(gp, '\'') == NULL && system(cmd) == 0)
        fprintf(report, "![DEL m=4 of %s](plots/del4_%s.png)\n\n", sw_channels[c], sw_channels[c]);
}

int sw_aggregate(const char *dir, struct owt_diag *d)
{
    struct sw_run r;
    memset(&r, 0, sizeof r);
    int rc = read_run(dir, &r, d);
    struct sw_metrics *m = rc ? NULL : calloc(r.n ? r.n : 1, sizeof *m);
    char(*groups)[SW_NAME] = rc ? NULL : calloc(r.n ? r.n : 1, sizeof *groups);
    double *sp = rc ? NULL : calloc(2 * (r.n ? r.n : 1), sizeof *sp);
    size_t ng = 0;
    char p[SW_PATH + 64];
    if (!rc && (!m || !groups || !sp))
        rc = OWT_E_NOMEM;
    for (size_t i = 0; !rc && i < r.n; i++) {
        snprintf(p, sizeof p, "%s/cases/%s/metrics.csv", dir, r.label[i]);
        if ((rc = sw_metrics_read(p, &m[i], d)))
            break;
        size_t g = 0;
        while (g < ng && strcmp(groups[g], m[i].group))
            g++;
        if (g == ng)
            snprintf(groups[ng++], SW_NAME, "%s", m[i].group);
    }
    struct owt_out o, ol, orp;
    memset(&ol, 0, sizeof ol);
    memset(&orp, 0, sizeof orp);
    if (!rc) {
        snprintf(p, sizeof p, "%s/metrics.csv", dir);
        rc = owt_out_open(&o, p, OWT_OUT_FORCE, d);
    }
    if (!rc) {
        sw_metrics_header(o.f);
        for (size_t i = 0; i < r.n; i++)
            sw_metrics_row(o.f, &m[i]);
        rc = owt_out_commit(&o, d);
    }
    if (!rc) {
        snprintf(p, sizeof p, "%s/lifetime.csv", dir);
        rc = owt_out_open(&ol, p, OWT_OUT_FORCE, d);
    }
    if (!rc) {
        snprintf(p, sizeof p, "%s/report.md", dir);
        rc = owt_out_open(&orp, p, OWT_OUT_FORCE, d);
    }
    if (!rc) {
        FILE *rp = orp.f;
        fprintf(ol.f, "group,channel,m,cases,del_life_1Hz,del_20y_1e7\n");
        fprintf(rp,
                "# %s\n\n%zu cases, %zu groups; lifetime DELs weighted by the IEC 61400-1 "
                "Rayleigh distribution of V_ave = %.4g m/s (docs/sweeps.md).\n\n",
                r.title, r.n, ng, r.mean_speed_mps);
        fprintf(rp,
                "## Lifetime damage-equivalent loads (1 Hz equivalent; 20 years at N_eq = 1e7)\n\n"
                "| group | channel | m | DEL 1 Hz | DEL 20 y, 1e7 |\n|---|---|---|---|---|\n");
        for (size_t g = 0; g < ng && !rc; g++)
            for (size_t c = 0; c < SW_N_CHANNELS && !rc; c++)
                for (size_t k = 0; k < SW_N_M && !rc; k++) {
                    size_t n = 0;
                    for (size_t i = 0; i < r.n; i++)
                        if (!strcmp(m[i].group, groups[g]) && m[i].ch[c].present) {
                            sp[n] = m[i].speed_mps;
                            sp[r.n + n] = m[i].ch[c].del[k];
                            n++;
                        }
                    if (!n)
                        continue;
                    double life;
                    if ((rc = sw_lifetime_del(sp, sp + r.n, n, sw_del_m[k], r.mean_speed_mps,
                                              &life))) {
                        owt_diag_set(d, rc, p, 0,
                                     "group %s: wind speeds not usable for the "
                                     "Rayleigh bins",
                                     groups[g]);
                        break;
                    }
                    /* 20 years of 1 Hz cycles expressed as 1e7 cycles: (T 1 Hz / 1e7)^(1/m) */
                    double life_1e7 = life * pow(20.0 * 365.25 * 86400.0 / 1e7, 1.0 / sw_del_m[k]);
                    fprintf(ol.f, "%s,%s,%g,%zu,%.9g,%.9g\n", groups[g], sw_channels[c],
                            sw_del_m[k], n, life, life_1e7);
                    fprintf(rp, "| %s | %s | %g | %.4g | %.4g |\n", groups[g], sw_channels[c],
                            sw_del_m[k], life, life_1e7);
                }
        fprintf(rp, "\nBlade-root moments are not outputs of the plant (owt/quantities.h): not "
                    "reported.\n\n## Cases (m = 4 DELs, 1 Hz)\n\n| case | group | speed (m/s) | "
                    "seed | tower base fa | mudline fa | nacelle accel fa "
                    "|\n|---|---|---|---|---|---|---|\n");
        for (size_t i = 0; i < r.n; i++)
            fprintf(rp, "| %s | %s | %.4g | %.4g | %.4g | %.4g | %.4g |\n", m[i].label, m[i].group,
                    m[i].speed_mps, m[i].seed, m[i].ch[0].del[1], m[i].ch[2].del[1],
                    m[i].ch[4].del[1]);
        fprintf(rp, "\n## DEL vs wind speed\n\n");
        snprintf(p, sizeof p, "%s/plots", dir);
        if (!rc && (mkdir(p, 0777) == 0 || errno == EEXIST))
            for (size_t c = 0; c < SW_N_CHANNELS; c++)
                if (m[0].ch[c].present)
                    plot_channel(dir, c, m, r.n, groups, ng, rp);
    }
    if (!rc)
        rc = owt_out_commit(&ol, d);
    else
        owt_out_abort(&ol);
    if (!rc)
        rc = owt_out_commit(&orp, d);
    else
        owt_out_abort(&orp);
    free(m);
    free(groups);
    free(sp);
    free(r.label);
    return rc;
}
