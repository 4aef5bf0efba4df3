/* app_progress.c: see app_progress.h. */
#include "app_progress.h"

#include <stdio.h>
#include <unistd.h>

double app_progress_elapsed_s(const struct app_progress *p)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - p->t0.tv_sec) + 1e-9 * (double)(t.tv_nsec - p->t0.tv_nsec);
}

void app_progress_init(struct app_progress *p, const char *prog, const char *unit, double total,
                       int forced)
{
    p->mode = isatty(STDERR_FILENO) ? 1 : forced ? 2 : 0;
    p->prog = prog;
    p->unit = unit;
    p->total = total;
    p->last_s = -1e9;
    p->shown = 0;
    clock_gettime(CLOCK_MONOTONIC, &p->t0);
}

static void hms(char *buf, size_t n, double s)
{
    long v = s > 0 && s < 1e9 ? (long)(s + 0.5) : 0;
    if (v >= 3600)
        snprintf(buf, n, "%ldh%02ldm", v / 3600, v / 60 % 60);
    else if (v >= 60)
        snprintf(buf, n, "%ldm%02lds", v / 60, v % 60);
    else
        snprintf(buf, n, "%lds", v);
}

static void line(struct app_progress *p, double done, const char *what, double now)
{
    double frac = p->total > 0 ? done / p->total : 0;
    char el[32], eta[32];
    hms(el, sizeof el, now);
    if (frac > 0)
        hms(eta, sizeof eta, now * (1 - frac) / frac);
    else
        snprintf(eta, sizeof eta, "?");
    fprintf(stderr, "%s%s: %3.0f %% (%.6g of %.6g %s%s%s), elapsed %s, ETA %s%s",
            p->mode == 1 ? "\r\033[K" : "", p->prog, 100 * frac, done, p->total, p->unit,
            what ? ", " : "", what ? what : "", el, eta, p->mode == 1 ? "" : "\n");
    fflush(stderr);
    p->shown = p->mode == 1;
    p->last_s = now;
}

void app_progress_update(struct app_progress *p, double done, const char *what)
{
    if (!p->mode)
        return;
    double now = app_progress_elapsed_s(p);
    if (now - p->last_s < (p->mode == 1 ? 0.5 : 5.0))
        return;
    line(p, done, what, now);
}

void app_progress_clear(struct app_progress *p)
{
    if (p->shown) {
        fputs("\r\033[K", stderr);
        fflush(stderr);
        p->shown = 0;
    }
}

void app_progress_end(struct app_progress *p)
{
    if (p->mode == 2)
        line(p, p->total, NULL, app_progress_elapsed_s(p));
    if (p->shown) {
        fputs("\r\033[K", stderr);
        fflush(stderr);
    }
    p->mode = 0;
    p->shown = 0;
}
