/* app_test_plot.c: the plot around each failed expectation of a test procedure (app_test.h):
 * the deciding expression's left operand and its threshold (the right operand) over the
 * seconds before and after the deciding step, as a CSV beside the report and a PNG drawn by
 * tools/plot-procedure (gnuplot, as tools/plot-spectra draws the experiments' plots). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app_test.h"
#include "owt/expr.h"
#include "owt/out.h"
#include "owt/paths.h"

int app_test_plot_alloc(struct t_proc *p, double dt_s)
{
    if (!p->out_dir[0])
        return 0;
    size_t len = (size_t)ceil((PLOT_BEFORE_S + PLOT_AFTER_S) / dt_s) + 2;
    for (size_t i = 0; i < p->n_ex; i++) {
        struct t_expect *x = &p->ex[i];
        x->ring = calloc(len * 3, sizeof *x->ring);
        if (!x->ring)
            return OWT_E_NOMEM;
        x->ring_len = len;
    }
    return 0;
}

void app_test_plot_free(struct t_proc *p)
{
    for (size_t i = 0; i < p->n_ex; i++) {
        free(p->ex[i].ring);
        p->ex[i].ring = NULL;
    }
}

/* After step k's expectations: each still open, or failed less than PLOT_AFTER_S ago,
 * takes the step's time and operands. */
void app_test_plot_record(struct t_proc *p, unsigned long long k, double t_s, double dt_s)
{
    for (size_t i = 0; i < p->n_ex; i++) {
        struct t_expect *x = &p->ex[i];
        if (!x->ring)
            continue;
        if (x->verdict == V_FAIL && !x->plot_stop)
            x->plot_stop = k + (unsigned long long)ceil(PLOT_AFTER_S / dt_s);
        if (x->verdict == V_PASS || (x->verdict == V_FAIL && k > x->plot_stop))
            continue;
        double *r = &x->ring[3 * x->ring_head];
        r[0] = t_s;
        r[1] = owt_expr_lhs(x->e);
        r[2] = owt_expr_rhs(x->e);
        x->ring_head = (x->ring_head + 1) % x->ring_len;
        if (x->ring_fill < x->ring_len)
            x->ring_fill++;
    }
}

static int write_csv(const char *path, const struct t_expect *x)
{
    struct owt_out o;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_out_open(&o, path, OWT_OUT_FORCE, &d);
    if (rc)
        return rc;
    fprintf(o.f, "t_s,value_si,threshold_si,decided_t_s\n");
    size_t first = (x->ring_head + x->ring_len - x->ring_fill) % x->ring_len;
    for (size_t j = 0; j < x->ring_fill; j++) {
        const double *r = &x->ring[3 * ((first + j) % x->ring_len)];
        fprintf(o.f, "%.9g,%.17g,%.17g,%.9g\n", r[0], r[1], r[2], x->t_s);
    }
    return owt_out_commit(&o, &d);
}

/* tools/plot-procedure CSV PNG TITLE; 0 when it wrote the PNG. */
static int draw(const char *csv, const char *png, const char *title)
{
    char tool[T_PATH];
    const char *env = getenv("OWT_PLOT_PROCEDURE");
    if (env && *env)
        snprintf(tool, sizeof tool, "%s", env);
    else if (owt_data_find("tools/plot-procedure", tool, sizeof tool))
        return -1;
    if (access(tool, X_OK))
        return -1;
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        char *argv[] = {(char *)tool, (char *)csv, (char *)png, (char *)title, NULL};
        execv(tool, argv);
        _exit(127);
    }
    int st = 0;
    if (waitpid(pid, &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0)
        return -1;
    return access(png, R_OK) ? -1 : 0;
}

void app_test_plot_write(struct t_proc *p)
{
    for (size_t i = 0; i < p->n_ex; i++) {
        struct t_expect *x = &p->ex[i];
        if (!x->ring || x->verdict != V_FAIL || !x->ring_fill)
            continue;
        const char *base = strrchr(p->log, '/');
        base = base ? base + 1 : p->log;
        char stem[300], csv[T_PATH + 320], png[T_PATH + 320];
        int bl = (int)strlen(base) - 4; /* without ".log"; a name is at most 127 bytes */
        snprintf(stem, sizeof stem, "%.*s.fail%zu", bl < 200 ? bl : 200, base, i + 1);
        snprintf(csv, sizeof csv, "%s/%s.csv", p->out_dir, stem);
        snprintf(png, sizeof png, "%s/%s.png", p->out_dir, stem);
        if (write_csv(csv, x))
            continue;
        char title[T_TEXT + 160];
        snprintf(title, sizeof title, "%s: %s (fail at t=%.6g s, value %.6g)", p->name, x->text,
                 x->t_s, x->value_si);
        if (draw(csv, png, title) == 0)
            snprintf(x->plot, sizeof x->plot, "%s.png", stem);
        else
            snprintf(x->plot, sizeof x->plot, "%s.csv", stem);
    }
}
