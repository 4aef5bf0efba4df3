/* integ_impl.h: the integrator's ops table (private to src/struct/integ*.c).
 *
 * owt/integ.h is the interface; each method is a backend file that fills one
 * struct owt_integ_ops, the way the bus keeps its transports behind struct owt_bus_ops and
 * SUNDIALS its steppers behind function pointers. integ.c holds the table of backends (looked
 * up by name), validates the options, owns the common state below and calls through the
 * table; no code outside a backend branches on the method. */
#ifndef OWT_INTEG_IMPL_H
#define OWT_INTEG_IMPL_H

#include "owt/integ.h"

struct owt_integ;

struct owt_integ_ops {
    const char *name; /* the configuration's name: integrator: <name> */
    int fixed_step;   /* 1: constant work per step (real time, lock-step), needs dt_s > 0 */
    /* allocate the backend state (in->impl) with x0 as the initial state; not RT-safe */
    int (*create)(struct owt_integ *in, const double *x0);
    /* integrate from in->t to t_end_s, set in->t and in->st; RT-safe for fixed_step ones */
    int (*advance)(struct owt_integ *in, double t_end_s);
    /* restart at (t_s, x): in->t is set by the caller, the backend drops any history */
    int (*reset)(struct owt_integ *in, double t_s, const double *x);
    /* the current state (n values), owned by the backend */
    const double *(*state)(const struct owt_integ *in);
    void (*free)(struct owt_integ *in);
};

/* Common state of every backend. */
struct owt_integ {
    const struct owt_integ_ops *ops;
    struct owt_integ_opts o;
    size_t n;
    owt_integ_rhs_fn f;
    void *user;
    double t;
    struct owt_integ_stats st;
    void *impl; /* backend state */
};

/* Fixed-step grid shared by the fixed-step backends: the number of equal steps that cover
 * (t0, t_end] with steps no longer than dt (ceil with a 1e-9 slack, at least one). */
long owt_integ_fixed_count(double span_s, double dt_s);

/* owt_integ_create with a given backend (tests: ARKODE's Kutta table against integ_erk3.c) */
int owt_integ_create_ops(const struct owt_integ_ops *ops, const struct owt_integ_opts *o, size_t n,
                         owt_integ_rhs_fn f, void *user, double t0_s, const double *x0,
                         struct owt_integ **out);

extern const struct owt_integ_ops owt_integ_rk4_ops;
extern const struct owt_integ_ops owt_integ_arkode_erk_ops;
extern const struct owt_integ_ops owt_integ_arkode_erk3_ops; /* ERKStep (the reference) */
extern const struct owt_integ_ops owt_integ_erk3_ops;        /* in-house: "arkode-erk3" */
extern const struct owt_integ_ops owt_integ_arkode_dopri_ops;
extern const struct owt_integ_ops owt_integ_cvode_bdf_ops;

#endif
