/* integ_sun.h: what the SUNDIALS backends (integ_arkode.c, integ_cvode.c) share: the state
 * of one SUNDIALS integrator, the RHS trampoline, the silent error handler. The only place
 * besides those two files that includes SUNDIALS. */
#ifndef OWT_INTEG_SUN_H
#define OWT_INTEG_SUN_H

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "integ_impl.h"

struct sun {
    SUNContext ctx;
    N_Vector y;  /* the state */
    void *mem;   /* ERKStep or CVODE memory */
    void *table; /* ARKodeButcherTable (fixed-step ERK) */
    SUNMatrix A; /* CVODE dense Jacobian */
    SUNLinearSolver LS;
    int last_rhs_rc; /* fatal code returned by the user RHS inside SUNDIALS */
};

/* Allocate in->impl (struct sun) with its context and state vector set to x0. */
int owt_integ_sun_new(struct owt_integ *in, const double *x0);
/* Replace the serial vector v's hot operations (scale, const, linear sum and combination,
 * WRMS norm) by kernels built with the project that give the same bits; clones of v
 * inherit them. */
void owt_integ_sun_fast_ops(N_Vector v);
/* The RHS SUNDIALS calls (user data = the struct owt_integ): counts evaluations, maps the
 * user's codes (> 0 recoverable -> 1, < 0 fatal -> -1, the code kept in last_rhs_rc). */
int owt_integ_sun_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user);
/* SUNDIALS' own error printing replaced: library code prints nothing. */
void owt_integ_sun_silent(int error_code, const char *module, const char *function, char *msg,
                          void *user_data);
/* Free the vector, solver objects and context (mem and table are freed by the backend). */
void owt_integ_sun_free(struct owt_integ *in);
const double *owt_integ_sun_state(const struct owt_integ *in);

#endif
