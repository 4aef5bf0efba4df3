/* app_run_watch.h: the thread of `owt-hil run` that watches the emulator while it runs: a
 * warning on stderr at the first saturation of each signal, and (on a terminal, unless -q)
 * a status line rewritten once a second. Never the RT thread; reads only the emulator's
 * thread-safe accessors (owt_emu_snapshot, owt_emu_saturated). */
#ifndef APP_RUN_WATCH_H
#define APP_RUN_WATCH_H

#include "owt/emu.h"

struct app_watch_opts {
    double period_s; /* the emulator's tick */
    int mode;        /* enum owt_emu_mode */
    int status_line; /* rewrite a status line on stderr once a second */
};

struct app_watch;
/* Returns 0 or -errno (the thread could not start: the run goes on without it). */
int app_watch_start(struct owt_emu *e, const struct app_watch_opts *o, struct app_watch **out);
/* Stop the thread; print the warnings still due and end the status line. NULL-safe. */
void app_watch_stop(struct app_watch **w);
/* One warning line for saturation s (also used for those found after the loop). */
void app_watch_warn_saturation(const struct owt_emu_saturation *s, double period_s);

#endif
