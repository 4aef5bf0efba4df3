/* app_test_report.c: the verdicts of test procedures: one line per expectation on stdout,
 * JUnit XML (one <testsuite> per procedure, one <testcase> per expectation) and the
 * markdown report (docs/testing-firmware.md). */
#include <stdio.h>
#include <string.h>

#include "app_test.h"
#include "owt/out.h"

const char *app_test_verdict_name(int v)
{
    return v == V_PASS ? "pass" : v == V_FAIL ? "fail" : v == V_ERROR ? "error" : "pending";
}

void app_test_print(const struct t_proc *p)
{
    for (size_t i = 0; i < p->n_ex; i++) {
        const struct t_expect *x = &p->ex[i];
        if (p->input_error)
            break;
        printf("%s: %s: %s (%s at t=%.6g s, value %.9g)\n", p->name,
               app_test_verdict_name(x->verdict), x->text, x->why, x->t_s, x->value_si);
    }
    if (p->status == V_ERROR)
        printf("%s: error: %s\n", p->name, p->error);
    printf("procedure %s: %s\n", p->name, app_test_verdict_name(p->status));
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

static void xml_attr(FILE *f, const char *name, const char *value)
{
    fprintf(f, " %s=\"", name);
    xml_text(f, value);
    fputc('"', f);
}

static void junit_proc(FILE *f, const struct t_proc *p)
{
    size_t nf = 0;
    for (size_t i = 0; i < p->n_ex; i++)
        nf += p->ex[i].verdict != V_PASS;
    int err = p->status == V_ERROR;
    fprintf(f, "  <testsuite");
    xml_attr(f, "name", p->name);
    fprintf(f, " tests=\"%zu\" failures=\"%zu\" errors=\"%zu\">\n", p->n_ex, err ? 0 : nf,
            err ? p->n_ex : 0);
    for (size_t i = 0; i < p->n_ex; i++) {
        const struct t_expect *x = &p->ex[i];
        fprintf(f, "    <testcase");
        xml_attr(f, "classname", p->name);
        xml_attr(f, "name", x->text);
        fprintf(f, ">");
        if (err) {
            fprintf(f, "<error");
            xml_attr(f, "message", p->error);
            fprintf(f, "/>");
        } else if (x->verdict != V_PASS) {
            char msg[256];
            snprintf(msg, sizeof msg, "%s at t=%.6g s, value %.9g", x->why, x->t_s, x->value_si);
            fprintf(f, "<failure");
            xml_attr(f, "message", msg);
            fprintf(f, "/>");
        }
        fprintf(f, "</testcase>\n");
    }
    fprintf(f, "  </testsuite>\n");
}

int app_test_junit(const char *path, const struct t_suite *s, unsigned flags)
{
    struct owt_out o;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_out_open(&o, path, flags, &d);
    if (rc)
        return rc;
    size_t tests = 0, failures = 0, errors = 0;
    for (size_t k = 0; k < s->n; k++)
        for (size_t i = 0; i < s->procs[k]->n_ex; i++) {
            tests++;
            if (s->procs[k]->status == V_ERROR)
                errors++;
            else if (s->procs[k]->ex[i].verdict != V_PASS)
                failures++;
        }
    fprintf(o.f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites");
    xml_attr(o.f, "name", s->name);
    fprintf(o.f, " tests=\"%zu\" failures=\"%zu\" errors=\"%zu\">\n", tests, failures, errors);
    for (size_t k = 0; k < s->n; k++)
        junit_proc(o.f, s->procs[k]);
    fprintf(o.f, "</testsuites>\n");
    return owt_out_commit(&o, &d);
}

int app_test_report(const char *path, const struct t_suite *s, unsigned flags)
{
    struct owt_out o;
    struct owt_diag d;
    memset(&d, 0, sizeof d);
    int rc = owt_out_open(&o, path, flags, &d);
    if (rc)
        return rc;
    size_t n_pass = 0;
    for (size_t k = 0; k < s->n; k++)
        n_pass += s->procs[k]->status == V_PASS;
    fprintf(o.f, "# Test procedures `%s`: %zu of %zu passed\n\n", s->name, n_pass, s->n);
    fprintf(o.f, "| procedure | verdict | expectations passed |\n|---|---|---:|\n");
    for (size_t k = 0; k < s->n; k++) {
        const struct t_proc *p = s->procs[k];
        size_t ok = 0;
        for (size_t i = 0; i < p->n_ex; i++)
            ok += p->ex[i].verdict == V_PASS;
        fprintf(o.f, "| `%s` | %s | %zu / %zu |\n", p->name, app_test_verdict_name(p->status), ok,
                p->n_ex);
    }
    for (size_t k = 0; k < s->n; k++) {
        const struct t_proc *p = s->procs[k];
        fprintf(o.f, "\n## Test procedure `%s`: %s\n\n", p->name, app_test_verdict_name(p->status));
        if (p->status == V_ERROR)
            fprintf(o.f, "Error: %s\n\n", p->error);
        fprintf(o.f, "| # | expectation | verdict | t (s) | value (SI) | why |\n");
        fprintf(o.f, "|---|-------------|---------|------:|-----------:|-----|\n");
        for (size_t i = 0; i < p->n_ex; i++) {
            const struct t_expect *x = &p->ex[i];
            fprintf(o.f, "| %zu | `%s` | %s | %.6g | %.9g | %s |\n", i + 1, x->text,
                    app_test_verdict_name(x->verdict), x->t_s, x->value_si, x->why);
        }
        for (size_t i = 0; i < p->n_ex; i++) { /* the plots around the failures */
            const struct t_expect *x = &p->ex[i];
            if (!x->plot[0])
                continue;
            size_t l = strlen(x->plot);
            if (l > 4 && !strcmp(x->plot + l - 4, ".png"))
                fprintf(o.f, "\n%zu. `%s`, failed at t=%.6g s:\n\n![%s](%s)\n", i + 1, x->text,
                        x->t_s, x->why, x->plot);
            else
                fprintf(o.f,
                        "\n%zu. `%s`, failed at t=%.6g s: [data](%s) (no plot: "
                        "tools/plot-procedure needs gnuplot)\n",
                        i + 1, x->text, x->t_s, x->plot);
        }
    }
    return owt_out_commit(&o, &d);
}
