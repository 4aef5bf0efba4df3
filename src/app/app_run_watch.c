/* app_run_watch.c: see app_run_watch.h. */
#include "app_run_watch.h"

#include <errno.h>
#include <inttypes.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

struct app_watch {
    struct owt_emu *e;
    struct app_watch_opts o;
    pthread_t th;
    atomic_int stop;
    size_t warned;  /* saturations warned about so far */
    int line_shown; /* a status line is on the terminal (to be cleared) */
    struct timespec t0;
    uint64_t last_steps;
    double last_wall_s;
};

static double wall_s(const struct app_watch *w)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - w->t0.tv_sec) + 1e-9 * (double)(t.tv_nsec - w->t0.tv_nsec);
}

void app_watch_warn_saturation(const struct owt_emu_saturation *s, double period_s)
{
    fprintf(stderr,
            "owt-hil run: warning: %s.%s (%s) saturated at t = %.3f s: %g %s is outside "
            "its DBC range [%g|%g] and is sent clamped (every clamped frame is counted in "
            "the summary)\n",
            s->message, s->signal, s->quantity, (double)(s->first_step + 1) * period_s,
            s->first_dbc, s->unit, s->range_min_dbc, s->range_max_dbc);
}

static void clear_line(struct app_watch *w)
{
    if (w->line_shown) {
        fputs("\r\033[K", stderr);
        w->line_shown = 0;
    }
}

static void warn_new(struct app_watch *w)
{
    size_t n = owt_emu_saturated_count(w->e);
    for (; w->warned < n; w->warned++) {
        struct owt_emu_saturation s;
        if (owt_emu_saturated(w->e, w->warned, &s) == 0) {
            clear_line(w);
            app_watch_warn_saturation(&s, w->o.period_s);
        }
    }
}

static void status_line(struct app_watch *w)
{
    struct owt_emu_snapshot s;
    owt_emu_snapshot(w->e, &s);
    double now = wall_s(w);
    double dt = now - w->last_wall_s;
    double rate = dt > 0 ? (double)(s.steps - w->last_steps) / dt : 0; /* steps per wall second */
    w->last_steps = s.steps;
    w->last_wall_s = now;
    char speed[48];
    if (w->o.mode == OWT_EMU_LOCKSTEP)
        snprintf(speed, sizeof speed, "%.0f steps/s", rate);
    else
        snprintf(speed, sizeof speed, "x%.2f real time", rate * w->o.period_s);
    char late[48] = "";
    if (w->o.mode == OWT_EMU_REALTIME)
        snprintf(late, sizeof late, " | late p99 %.0f us max %.0f us", s.late_p99_us,
                 s.late_max_us);
    fprintf(stderr,
            "\r\033[Kt %.1f s | %s%s | rx %" PRIu64 " tx %" PRIu64 " rejected %" PRIu64
            " | saturated %" PRIu64 " | watchdog %s%s",
            (double)s.steps * w->o.period_s, speed, late, s.rx_frames, s.tx_frames, s.rx_rejected,
            s.tx_saturated, (s.flags & OWT_EMU_F_WATCHDOG) ? "SAFE STATE" : "ok",
            s.watchdog_trips ? " (tripped before)" : "");
    fflush(stderr);
    w->line_shown = 1;
}

static void *watch_main(void *arg)
{
    struct app_watch *w = arg;
    struct timespec tick = {0, 100 * 1000 * 1000};
    int n = 0;
    while (!atomic_load(&w->stop)) {
        nanosleep(&tick, NULL);
        warn_new(w);
        if (w->o.status_line && ++n % 10 == 0)
            status_line(w);
    }
    return NULL;
}

int app_watch_start(struct owt_emu *e, const struct app_watch_opts *o, struct app_watch **out)
{
    *out = NULL;
    struct app_watch *w = calloc(1, sizeof *w);
    if (!w)
        return -ENOMEM;
    w->e = e;
    w->o = *o;
    atomic_init(&w->stop, 0);
    clock_gettime(CLOCK_MONOTONIC, &w->t0);
    int rc = pthread_create(&w->th, NULL, watch_main, w);
    if (rc) {
        free(w);
        return -rc;
    }
    *out = w;
    return 0;
}

void app_watch_stop(struct app_watch **pw)
{
    if (!pw || !*pw)
        return;
    struct app_watch *w = *pw;
    atomic_store(&w->stop, 1);
    pthread_join(w->th, NULL);
    warn_new(w);
    clear_line(w);
    fflush(stderr);
    free(w);
    *pw = NULL;
}
