/* integ_sun.c: SUNDIALS glue shared by the ARKODE and CVODE backends (integ_sun.h). */
#include "integ_sun.h"

#include <stdlib.h>
#include <string.h>

int owt_integ_sun_new(struct owt_integ *in, const double *x0)
{
    struct sun *s = calloc(1, sizeof *s);
    if (!s)
        return OWT_E_NOMEM;
    in->impl = s;
    if (SUNContext_Create(NULL, &s->ctx)) {
        s->ctx = NULL;
        return OWT_E_SOLVER;
    }
    s->y = N_VNew_Serial((sunindextype)in->n, s->ctx);
    if (!s->y)
        return OWT_E_NOMEM;
    memcpy(N_VGetArrayPointer(s->y), x0, in->n * sizeof *x0);
    return 0;
}

int owt_integ_sun_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user)
{
    struct owt_integ *in = user;
    struct sun *s = in->impl;
    in->st.rhs_evals++;
    int rc = in->f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), in->user);
    if (rc < 0) {
        s->last_rhs_rc = rc;
        return -1;
    }
    return rc > 0 ? 1 : 0;
}

void owt_integ_sun_silent(int error_code, const char *module, const char *function, char *msg,
                          void *user_data)
{
    (void)error_code, (void)module, (void)function, (void)msg, (void)user_data;
}

void owt_integ_sun_free(struct owt_integ *in)
{
    struct sun *s = in->impl;
    if (!s)
        return;
    if (s->LS)
        SUNLinSolFree(s->LS);
    if (s->A)
        SUNMatDestroy(s->A);
    if (s->y)
        N_VDestroy(s->y);
    if (s->ctx)
        SUNContext_Free(&s->ctx);
    free(s);
    in->impl = NULL;
}

const double *owt_integ_sun_state(const struct owt_integ *in)
{
    return N_VGetArrayPointer(((const struct sun *)in->impl)->y);
}
