/* integ.h: time integrators for x' = f(t, x), one interface over several methods.
 *
 *   "rk4"          in-house classical Runge-Kutta 4, fixed step (the reference for tests)
 *   "arkode-erk"   ARKODE ERKStep, fixed step, classical RK4 Butcher table by default
 *                  (opts.table selects another ARKODE explicit table by name); constant work
 *                  per step and bit-identical results: the real-time integrator
 *   "arkode-erk3"  ARKODE ERKStep, fixed step, Kutta's third-order 3-stage table: one RHS
 *                  evaluation per step fewer than RK4 (the speed choice of issue 18; its
 *                  accuracy and numerical damping: docs/model.md section 6)
 *   "arkode-dopri" ARKODE ERKStep, Dormand-Prince 5(4) with adaptive steps (MATLAB's ode45)
 *   "cvode-bdf"    CVODE variable-order BDF with a dense direct linear solver and a
 *                  difference-quotient Jacobian (stiff soil settings)
 * Each method is a backend behind an ops table (src/struct/integ_impl.h), one file each.
 * SUNDIALS is hidden behind this header (no SUNDIALS types here); its error flags become
 * OWT_E_SOLVER (or OWT_E_SOLVER_CONV for convergence failures) at this boundary, and
 * SUNDIALS' own error printing is replaced by a silent handler.
 *
 * RHS convention (STYLE 5.4): return 0, > 0 recoverable (the step is retried smaller by the
 * adaptive methods; a fixed-step method fails), < 0 fatal (returned as is).
 * create/free allocate (not RT-safe); owt_integ_advance() with a fixed-step method is
 * RT-safe (no allocation, bounded work: ceil(dt_interval / dt_s) steps). */
#ifndef OWT_INTEG_H
#define OWT_INTEG_H

#include <stddef.h>

#include "owt/err.h"

typedef int (*owt_integ_rhs_fn)(double t_s, const double *x, double *xdot, void *user);

enum owt_integ_method {
    OWT_INTEG_RK4 = 0,
    OWT_INTEG_ARKODE_ERK = 1,
    OWT_INTEG_ARKODE_DOPRI = 2,
    OWT_INTEG_CVODE_BDF = 3,
    OWT_INTEG_ARKODE_ERK3 = 4
};

struct owt_integ_opts {
    enum owt_integ_method method;
    double dt_s;       /* fixed step; initial step hint for adaptive methods (0: auto) */
    double rtol_ratio; /* adaptive: relative tolerance (default 1e-6) */
    double atol;       /* adaptive: absolute tolerance, state units (default 1e-9) */
    double max_step_s; /* adaptive: step limit (0: none) */
    long max_steps;    /* per advance call (default 100000) */
    const char
        *table; /* arkode-erk: ARKODE table name (e.g. "ARKODE_ZONNEVELD_5_3_4"); NULL = RK4 */
};

struct owt_integ_stats {
    long steps;
    long rhs_evals;
    long failed_steps;
    double last_step_s;
};

struct owt_integ;

/* Defaults: rk4-free fields as documented above, method arkode-erk, dt 0.01 s. */
void owt_integ_opts_default(struct owt_integ_opts *o);
/* Method by name ("rk4", "arkode-erk", "arkode-dopri", "cvode-bdf", "arkode-erk3");
 * OWT_E_NOTFOUND. */
int owt_integ_method_from_name(const char *name, enum owt_integ_method *m);
const char *owt_integ_method_name(enum owt_integ_method m);
/* 1 when the method takes fixed steps (constant work per step: real time, lock-step). */
int owt_integ_method_fixed_step(enum owt_integ_method m);

/* n states; f and user borrowed (must outlive the integrator). x0 copied. */
int owt_integ_create(const struct owt_integ_opts *o, size_t n, owt_integ_rhs_fn f, void *user,
                     double t0_s, const double *x0, struct owt_integ **out);
void owt_integ_free(struct owt_integ **in);

/* Integrate from the current time to t_end_s (> current time) and copy the state to x
 * (n values). Fixed-step methods take ceil((t_end - t)/dt - 1e-9) equal steps. */
int owt_integ_advance(struct owt_integ *in, double t_end_s, double *x);
/* Restart at (t_s, x) (after a discontinuity in the inputs or for re-simulation). */
int owt_integ_reset(struct owt_integ *in, double t_s, const double *x);
double owt_integ_time(const struct owt_integ *in);
void owt_integ_stats(const struct owt_integ *in, struct owt_integ_stats *s);

#endif
