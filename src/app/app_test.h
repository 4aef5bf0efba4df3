/* app_test.h: test procedures for controller firmware (`owt-hil test`,
 * docs/testing-firmware.md): reading a procedure file (one procedure, a list of them, or a
 * suite naming procedure files) in app_test_load.c; running one procedure in lock-step
 * (owt/ctl_loop.h, set up through app_loop.h) against owt-ctl's law, a DISCON library
 * (app_test_discon.c) or an external controller on the bus, in app_test_run.c, its
 * plant-side actions in app_plant_act.c; the verdict lines, JUnit XML and the markdown
 * report in app_test_report.c. */
#ifndef OWT_APP_TEST_H
#define OWT_APP_TEST_H

#include <stddef.h>

#include "owt/err.h"

struct owt_expr;
struct owt_wave;
struct owt_wind;

#define T_MAX_PROCS 64
#define T_MAX_STEPS 32
#define T_MAX_ACTIONS 8
#define T_MAX_EXPECT 64
#define T_MAX_SETS 32
#define T_TEXT 256
#define T_PATH 1024

/* the controller (--controller): owt-ctl's law in this process, a DISCON library hosted in
 * this process, or another program on the bus (--bus IFACE) */
enum { T_CTL_OWT = 0, T_CTL_DISCON, T_CTL_EXTERNAL };
enum { K_WITHIN = 1, K_OVER, K_ALWAYS, K_END }; /* K_END: 'at end of T1..T2' */
/* verdicts of an expectation and a procedure */
enum { V_PENDING = 0, V_PASS, V_FAIL, V_ERROR };
enum {
    A_FAULT = 1,   /* an emulator fault from the trigger on (text: its spec) */
    A_CLEAR_FAULT, /* ends the fault of an earlier step (text: its spec as written) */
    A_STOP_CMD,
    A_RESUME_CMD,
    A_STOP_HB,
    A_RESUME_HB,
    A_CORRUPT_CMD, /* command frames sent with a wrong CRC */
    A_CORRUPT_HB,  /* heartbeat frames sent with a wrong CRC */
    A_UNCORRUPT,   /* both streams sent intact again */
    A_OVERRIDE,    /* a plant output forced to a value (text: QUANTITY=VALUE) */
    A_RELEASE,     /* a plant output no longer forced (text: QUANTITY) */
    A_GRID_LOSS,   /* generator torque lost (0 N*m) from the trigger on */
    A_GRID_BACK,   /* the generator torque law again */
    A_CASE,        /* the wind or wave case changed (text: its waves.* / wind.* sets, '\n') */
};

struct t_expect {
    char text[T_TEXT]; /* as written */
    char cond[T_TEXT]; /* the condition alone */
    int kind;
    double t1_s, t2_s; /* within: deadline t2; over: window t1..t2 after the trigger */
    struct owt_expr *e;
    int step; /* owning step index */
    int verdict, started;
    double t_s, value_si; /* deciding time and value */
    char why[128];
    int line;
    /* the plot around a failure (--out): the last steps' time, left and right operand */
    double *ring; /* ring_len x 3 */
    size_t ring_len, ring_head, ring_fill;
    unsigned long long plot_stop; /* recorded up to this step after a failure */
    char plot[T_PATH];            /* the PNG (or, without gnuplot, the CSV) beside the report */
};

struct t_action {
    int kind;
    char text[T_TEXT];
    int fault;             /* A_FAULT, A_CLEAR_FAULT: index among the emulator's faults */
    size_t quantity;       /* A_OVERRIDE, A_RELEASE: index in owt_sim_outputs */
    double value_si;       /* A_OVERRIDE */
    struct owt_wave *wave; /* A_CASE: the new sea state, built before the run */
    struct owt_wind *wind; /* A_CASE: the new wind field (the rotor owns it once fired) */
};

struct t_step {
    double at_s; /* < 0: when */
    struct owt_expr *when;
    char when_text[T_TEXT];
    struct t_action act[T_MAX_ACTIONS];
    size_t n_act;
    int fired;
    double t_fired_s;
    int line;
};

struct t_proc {
    char path[T_PATH], name[128], config[T_PATH], bus[T_PATH], ctl[T_PATH];
    double duration_s;
    char set[T_MAX_SETS][T_TEXT], ctl_set[T_MAX_SETS][T_TEXT];
    size_t n_set, n_ctl_set;
    struct t_step steps[T_MAX_STEPS];
    size_t n_steps;
    struct t_expect ex[T_MAX_EXPECT];
    size_t n_ex;
    char iface[64]; /* --bus IFACE: over this SocketCAN interface; "": loop backend */
    int controller; /* --controller: T_CTL_* */
    char discon_lib[T_PATH], discon_infile[T_PATH]; /* T_CTL_DISCON */
    char out_dir[T_PATH]; /* --out: the log, the plots' data and plots go here */
    char log[T_PATH];     /* non-empty: write the run's candump log here (for owt-hil resim) */
    unsigned log_flags;   /* owt/out.h flags of the log */
    int status;           /* V_PASS, V_FAIL, V_ERROR */
    int input_error;      /* the configuration or an expression was rejected before the run */
    char error[1200];
};

struct t_suite {
    char name[128]; /* the suite's name (JUnit <testsuites name=...>); the file's stem */
    struct t_proc *procs[T_MAX_PROCS];
    size_t n;
};

/* Read path into s (appending): a file with `procedure:` (one), `procedures:` (a list) or
 * `suite:` {name, procedures: [FILE...]} (files relative to the suite file, each of the
 * first two kinds). Errors name file and line (OWT_E_CONFIG / OWT_E_PARSE). */
int app_test_load(const char *path, struct t_suite *s, struct owt_diag *d);
void app_test_free(struct t_suite *s);

/* The DISCON host as the loop's controller (app_test_discon.c): lib and infile loaded, the
 * link on dbc and map (borrowed) at step dt_s; peer filled. 0 or an error with d filled. */
struct t_discon;
struct owt_ctl_peer;
struct owt_dbc;
struct owt_cfg_node;
int app_test_discon_open(const char *lib, const char *infile, const struct owt_dbc *dbc,
                         const struct owt_cfg_node *map, double dt_s, struct owt_ctl_peer *peer,
                         struct t_discon **out, struct owt_diag *d);
/* The last call (status -1) unless the controller failed; unloads. NULL-safe. */
void app_test_discon_close(struct t_discon **h);

/* Run one procedure (its verdicts and status filled). 0, or an error: with p->input_error
 * the configuration or an expression was rejected (p->error the message), else the run
 * stopped (p->error says why). */
int app_test_run(struct t_proc *p);

/* Plots around failed expectations (app_test_plot.c): rings of PLOT_BEFORE_S before and
 * PLOT_AFTER_S after the deciding step, allocated for every expectation of p when p has an
 * out_dir; filled each step; written as DIR/NAME.failI.csv and drawn by tools/plot-procedure
 * (gnuplot; $OWT_PLOT_PROCEDURE overrides) into DIR/NAME.failI.png. */
#define PLOT_BEFORE_S 5.0
#define PLOT_AFTER_S 1.0
int app_test_plot_alloc(struct t_proc *p, double dt_s);
void app_test_plot_record(struct t_proc *p, unsigned long long k, double t_s, double dt_s);
void app_test_plot_write(struct t_proc *p);
void app_test_plot_free(struct t_proc *p);

const char *app_test_verdict_name(int v);
/* The verdict lines of one procedure on stdout. */
void app_test_print(const struct t_proc *p);
/* JUnit XML (one <testsuite> per procedure, one <testcase> per expectation) and the
 * markdown report, through owt/out.h with its flags. 0 or an error. */
int app_test_junit(const char *path, const struct t_suite *s, unsigned flags);
int app_test_report(const char *path, const struct t_suite *s, unsigned flags);

#endif
