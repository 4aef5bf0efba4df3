/* integ_cvode.c: the CVODE backend ("cvode-bdf"): variable-order BDF with a dense direct
 * linear solver and a difference-quotient Jacobian, for stiff soil settings. */
#include <string.h>

#include <cvode/cvode.h>

#include "integ_sun.h"

static int cv_map(const struct sun *s, int flag)
{
    if (flag >= 0)
        return 0;
    if (s->last_rhs_rc < 0)
        return s->last_rhs_rc;
    return (flag == CV_CONV_FAILURE || flag == CV_ERR_FAILURE || flag == CV_TOO_MUCH_WORK)
               ? OWT_E_SOLVER_CONV
               : OWT_E_SOLVER;
}

static int cv_create(struct owt_integ *in, const double *x0)
{
    int rc = owt_integ_sun_new(in, x0);
    if (rc)
        return rc;
    struct sun *s = in->impl;
    s->mem = CVodeCreate(CV_BDF, s->ctx);
    if (!s->mem)
        return OWT_E_SOLVER;
    int f = 0;
    f |= CVodeSetErrHandlerFn(s->mem, owt_integ_sun_silent, NULL);
    f |= CVodeInit(s->mem, owt_integ_sun_rhs, in->t, s->y);
    f |= CVodeSetUserData(s->mem, in);
    f |= CVodeSStolerances(s->mem, in->o.rtol_ratio, in->o.atol);
    f |= CVodeSetMaxNumSteps(s->mem, in->o.max_steps);
    if (in->o.dt_s > 0)
        f |= CVodeSetInitStep(s->mem, in->o.dt_s);
    if (in->o.max_step_s > 0)
        f |= CVodeSetMaxStep(s->mem, in->o.max_step_s);
    s->A = SUNDenseMatrix((sunindextype)in->n, (sunindextype)in->n, s->ctx);
    s->LS = s->A ? SUNLinSol_Dense(s->y, s->A, s->ctx) : NULL;
    if (!s->LS)
        return OWT_E_NOMEM;
    f |= CVodeSetLinearSolver(s->mem, s->LS, s->A);
    return f ? OWT_E_SOLVER : 0;
}

static int cv_advance(struct owt_integ *in, double t_end_s)
{
    struct sun *s = in->impl;
    s->last_rhs_rc = 0;
    sunrealtype tret = in->t;
    int flag = CVodeSetStopTime(s->mem, t_end_s);
    if (flag >= 0)
        flag = CVode(s->mem, t_end_s, s->y, &tret, CV_NORMAL);
    int rc = cv_map(s, flag);
    if (rc)
        return rc;
    in->t = tret;
    long ns = 0, nf = 0;
    sunrealtype hl = 0;
    CVodeGetNumSteps(s->mem, &ns);
    CVodeGetNumErrTestFails(s->mem, &nf);
    CVodeGetLastStep(s->mem, &hl);
    in->st.steps = ns;
    in->st.failed_steps = nf;
    in->st.last_step_s = hl;
    return 0;
}

static int cv_reset(struct owt_integ *in, double t_s, const double *x)
{
    struct sun *s = in->impl;
    memcpy(N_VGetArrayPointer(s->y), x, in->n * sizeof *x);
    return CVodeReInit(s->mem, t_s, s->y) < 0 ? OWT_E_SOLVER : 0;
}

static void cv_free(struct owt_integ *in)
{
    struct sun *s = in->impl;
    if (s && s->mem)
        CVodeFree(&s->mem);
    owt_integ_sun_free(in);
}

const struct owt_integ_ops owt_integ_cvode_bdf_ops = {
    .name = "cvode-bdf",
    .fixed_step = 0,
    .create = cv_create,
    .advance = cv_advance,
    .reset = cv_reset,
    .state = owt_integ_sun_state,
    .free = cv_free,
};
