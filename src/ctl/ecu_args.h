/* ecu_args.h: the command line of the controller ECU programs (owt-ctl, owt-discon): one
 * parser over a table of options, each program's table and defaults in its own main.
 *
 * Order, as both programs always read it: --version/-V prints "PROG VERSION" and exits 0;
 * -h/--help asks for the usage; a flag sets its int; any other option takes the next
 * argument ("needs a value (or is unknown)" when there is none); an option neither in the
 * table nor taken by the hook is unknown. Messages start with "PROG: ". */
#ifndef ECU_ARGS_H
#define ECU_ARGS_H

#include <stddef.h>

enum ecu_opt_kind {
    ECU_FLAG,  /* int at off := flag_value */
    ECU_STR,   /* const char * at off := the value */
    ECU_NUM,   /* double at off: finite (unless inf_ok), >= lo (> lo when lo_open), <= hi */
    ECU_COUNT, /* unsigned long long at off: decimal digits, no sign */
};

struct ecu_opt {
    const char *name;
    size_t off;
    double lo, hi;
    const char *wants; /* ECU_NUM message "wants WANTS, not 'V'"; NULL: "a number in [lo, hi]" */
    enum ecu_opt_kind kind;
    int flag_value;
    int lo_open, inf_ok;
};

struct ecu_parser {
    const char *prog;
    const struct ecu_opt *opts;
    size_t n_opts;
    /* Options the table does not hold (NULL: none): 0 taken, 2 bad (message printed),
     * -1 not an option of the program. */
    int (*hook)(void *args, const char *opt, const char *value);
};

/* Parse argv[1..argc) into args (its defaults already set): 0, 1 (usage asked for) or 2
 * (bad usage, message on stderr). */
int ecu_args_parse(const struct ecu_parser *p, int argc, char **argv, void *args);

/* The lock-step master's re-sends of step 0 while the emulator is silent (it may still be
 * starting; docs/bus.md 4.5): the wait after a sending, first the --retry-ms wait_s, doubles
 * after each re-send up to ECU_BACKOFF_MAX_S (or retry_s itself when that is longer), so a
 * silent emulator gets about one copy a second instead of one every --retry-ms. Returns the
 * wait after the next re-send. */
#define ECU_BACKOFF_MAX_S 1.0
double ecu_backoff_next(double wait_s, double retry_s);

#endif
