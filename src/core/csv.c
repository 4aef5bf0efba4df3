/* csv.c: numeric CSV tables (one header row, comma-separated) for turbine data. Cells that
 * are not numbers are kept as text with a NaN value, so source/note columns can coexist
 * with numeric ones; owt_csv_column() insists on numbers. */
#include "owt/cfg.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define CSV_MAX_COLS 256
#define CSV_MAX_LINE 65536

struct owt_csv {
    char *path;
    size_t rows, cols, cap;
    char **names;
    double *num; /* rows x cols */
    char **text; /* rows x cols */
    int *line;   /* source line of each row */
};

void owt_csv_free(struct owt_csv **pt)
{
    if (!pt || !*pt)
        return;
    struct owt_csv *t = *pt;
    for (size_t c = 0; c < t->cols; c++)
        free(t->names[c]);
    for (size_t i = 0; i < t->rows * t->cols; i++)
        free(t->text[i]);
    free(t->names);
    free(t->num);
    free(t->text);
    free(t->line);
    free(t->path);
    free(t);
    *pt = NULL;
}

/* Split line in place at commas (quotes "..." honoured, no embedded newlines). */
static size_t split(char *line, char **cells, size_t max)
{
    size_t n = 0;
    char *p = line;
    for (;;) {
        if (n == max)
            return max + 1;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '"') {
            char *w = ++p;
            cells[n++] = w;
            while (*p && !(*p == '"' && p[1] != '"')) {
                if (*p == '"')
                    p++;
                *w++ = *p++;
            }
            if (*p == '"')
                p++;
            *w = '\0';
            while (*p && *p != ',')
                p++;
        } else {
            cells[n++] = p;
            while (*p && *p != ',')
                p++;
        }
        char *end = p;
        int more = *p == ',';
        *end = '\0';
        /* trim trailing blanks of unquoted cells */
        char *c = cells[n - 1];
        size_t l = strlen(c);
        while (l && (c[l - 1] == ' ' || c[l - 1] == '\t' || c[l - 1] == '\r'))
            c[--l] = '\0';
        if (!more)
            return n;
        p = end + 1;
    }
}

static char *dup_s(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = malloc(n);
    if (p)
        memcpy(p, s, n);
    return p;
}

int owt_csv_load(const char *path, struct owt_csv **out, struct owt_diag *d)
{
    *out = NULL;
    FILE *f = fopen(path, "r");
    if (!f)
        return owt_diag_set(d, -errno, path, 0, "cannot open: %s", strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(f);
        return owt_diag_set(d, -EISDIR, path, 0, "cannot read: %s", strerror(EISDIR));
    }
    struct owt_csv *t = calloc(1, sizeof *t);
    char *line = malloc(CSV_MAX_LINE);
    char **cells = malloc(sizeof *cells * (CSV_MAX_COLS + 1));
    int rc = 0, lineno = 0;
    if (!t || !line || !cells || !(t->path = dup_s(path))) {
        rc = OWT_E_NOMEM;
        goto done;
    }
    while (fgets(line, CSV_MAX_LINE, f)) {
        lineno++;
        size_t l = strlen(line);
        if (l == CSV_MAX_LINE - 1 && line[l - 1] != '\n') {
            rc = owt_diag_set(d, OWT_E_PARSE, path, lineno, "line longer than %d bytes",
                              CSV_MAX_LINE);
            goto done;
        }
        while (l && (line[l - 1] == '\n' || line[l - 1] == '\r'))
            line[--l] = '\0';
        if (l == 0 || line[0] == '#')
            continue;
        size_t n = split(line, cells, CSV_MAX_COLS);
        if (n > CSV_MAX_COLS) {
            rc = owt_diag_set(d, OWT_E_PARSE, path, lineno, "more than %d columns", CSV_MAX_COLS);
            goto done;
        }
        if (!t->names) {
            t->names = calloc(n, sizeof *t->names);
            if (!t->names) {
                rc = OWT_E_NOMEM;
                goto done;
            }
            t->cols = n; /* only with the names: owt_csv_free() frees cols of them */
            for (size_t c = 0; c < n; c++)
                if (!(t->names[c] = dup_s(cells[c]))) {
                    rc = OWT_E_NOMEM;
                    goto done;
                }
            continue;
        }
        if (n != t->cols) {
            rc =
                owt_diag_set(d, OWT_E_PARSE, path, lineno, "%zu cells, header has %zu", n, t->cols);
            goto done;
        }
        if (t->rows == t->cap) {
            size_t cap = t->cap ? 2 * t->cap : 64;
            double *nm = realloc(t->num, cap * t->cols * sizeof *nm);
            if (nm)
                t->num = nm;
            char **tx = realloc(t->text, cap * t->cols * sizeof *tx);
            if (tx)
                t->text = tx;
            int *ln = realloc(t->line, cap * sizeof *ln);
            if (ln)
                t->line = ln;
            if (!nm || !tx || !ln) {
                rc = OWT_E_NOMEM;
                goto done;
            }
            t->cap = cap;
        }
        for (size_t c = 0; c < n; c++) {
            size_t i = t->rows * t->cols + c;
            char *end;
            errno = 0;
            double v = strtod(cells[c], &end);
            t->num[i] = (end != cells[c] && *end == '\0' && errno != ERANGE) ? v : NAN;
            t->text[i] = dup_s(cells[c]);
            if (!t->text[i]) {
                for (size_t k = 0; k < c; k++)
                    free(t->text[t->rows * t->cols + k]);
                rc = OWT_E_NOMEM;
                goto done;
            }
        }
        t->line[t->rows] = lineno;
        t->rows++;
    }
    if (ferror(f))
        rc = owt_diag_set(d, -EIO, path, lineno, "read error");
    else if (!t->names)
        rc = owt_diag_set(d, OWT_E_PARSE, path, 0, "empty file: no header row");
done:
    fclose(f);
    free(line);
    free(cells);
    if (rc) {
        owt_csv_free(&t);
        return rc;
    }
    *out = t;
    return 0;
}

size_t owt_csv_rows(const struct owt_csv *t)
{
    return t ? t->rows : 0;
}
int owt_csv_line(const struct owt_csv *t, size_t row)
{
    return t && row < t->rows ? t->line[row] : 0;
}
const char *owt_csv_path(const struct owt_csv *t)
{
    return t ? t->path : "<none>";
}
size_t owt_csv_cols(const struct owt_csv *t)
{
    return t ? t->cols : 0;
}

int owt_csv_col(const struct owt_csv *t, const char *name)
{
    for (size_t c = 0; t && c < t->cols; c++)
        if (!strcmp(t->names[c], name))
            return (int)c;
    return OWT_E_NOTFOUND;
}

const char *owt_csv_col_name(const struct owt_csv *t, size_t col)
{
    return t && col < t->cols ? t->names[col] : NULL;
}

double owt_csv_num(const struct owt_csv *t, size_t row, size_t col)
{
    return t && row < t->rows && col < t->cols ? t->num[row * t->cols + col] : NAN;
}

const char *owt_csv_text(const struct owt_csv *t, size_t row, size_t col)
{
    return t && row < t->rows && col < t->cols ? t->text[row * t->cols + col] : NULL;
}

int owt_csv_column(const struct owt_csv *t, const char *name, double *out, size_t max,
                   struct owt_diag *d)
{
    int c = owt_csv_col(t, name);
    if (c < 0)
        return owt_diag_set(d, OWT_E_CONFIG, t->path, 1, "no column '%s'", name);
    if (t->rows > max)
        return owt_diag_set(d, OWT_E_CONFIG, t->path, 0, "%zu rows, at most %zu supported", t->rows,
                            max);
    for (size_t r = 0; r < t->rows; r++) {
        double v = t->num[r * t->cols + (size_t)c];
        char q[48];
        if (!isfinite(v))
            return owt_diag_set(d, OWT_E_CONFIG, t->path, t->line[r],
                                "column '%s': '%s' is not a number", name,
                                owt_cfg_quote(t->text[r * t->cols + (size_t)c], q, sizeof q));
        out[r] = v;
    }
    return 0;
}
