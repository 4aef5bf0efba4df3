/* app_progress.h: progress with an estimate of the time left, on stderr, for the long
 * commands (sim, experiment): on a terminal one line rewritten at most twice a second; with
 * --progress and stderr not a terminal, a plain line at most every 5 s; else nothing, so
 * files and test output never carry it. */
#ifndef APP_PROGRESS_H
#define APP_PROGRESS_H

#include <time.h>

struct app_progress {
    int mode;         /* 0 off, 1 terminal (rewritten line), 2 plain lines */
    const char *prog; /* "owt-hil sim" */
    const char *unit; /* of done/total: "s" (simulated seconds), "cases" */
    double total;
    struct timespec t0;
    double last_s; /* wall time of the last line */
    int shown;     /* a terminal line is on screen */
};

/* forced: --progress was given. */
void app_progress_init(struct app_progress *p, const char *prog, const char *unit, double total,
                       int forced);
/* done of total; what (may be NULL) names the current item. Cheap when nothing is due. */
void app_progress_update(struct app_progress *p, double done, const char *what);
/* Take the terminal line off the screen (before other output); the next update redraws it. */
void app_progress_clear(struct app_progress *p);
/* Clear the terminal line (plain mode: a last line at 100 %). */
void app_progress_end(struct app_progress *p);
/* Seconds since init. */
double app_progress_elapsed_s(const struct app_progress *p);

#endif
