/* integ.c: integrators of owt/integ.h: in-house RK4, ARKODE ERKStep (fixed RK4 table or
 * adaptive Dormand-Prince 5(4)) and CVODE BDF. The only file that includes SUNDIALS. */
#include "owt/integ.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

struct owt_integ {
    struct owt_integ_opts o;
    size_t n;
    owt_integ_rhs_fn f;
    void *user;
    double t;
    double *x;                /* current state (rk4), or the N_Vector's data */
    double *k1, *k2, *k3, *k4, *tmp;
    struct owt_integ_stats st;
    int last_rhs_rc;          /* fatal code returned by the user RHS inside SUNDIALS */
    /* SUNDIALS */
    SUNContext ctx;
    N_Vector y;
    void *mem;
    ARKodeButcherTable table;
    SUNMatrix A;
    SUNLinearSolver LS;
};

static const char *const method_names[] = {"rk4", "arkode-erk", "arkode-dopri", "cvode-bdf", NULL};

void owt_integ_opts_default(struct owt_integ_opts *o)
{
    memset(o, 0, sizeof *o);
    o->method = OWT_INTEG_ARKODE_ERK;
    o->dt_s = 0.01;
    o->rtol_ratio = 1e-6;
    o->atol = 1e-9;
    o->max_steps = 100000;
}

int owt_integ_method_from_name(const char *name, enum owt_integ_method *m)
{
    for (int i = 0; name && method_names[i]; i++)
        if (!strcmp(name, method_names[i])) {
            *m = (enum owt_integ_method)i;
            return 0;
        }
    return OWT_E_NOTFOUND;
}

const char *owt_integ_method_name(enum owt_integ_method m)
{
    return (m >= 0 && m <= OWT_INTEG_CVODE_BDF) ? method_names[m] : "?";
}

static void silent_err(int error_code, const char *module, const char *function, char *msg,
                       void *user_data)
{
    (void)error_code, (void)module, (void)function, (void)msg, (void)user_data;
}

static int sun_rhs(realtype t, N_Vector y, N_Vector ydot, void *user)
{
    struct owt_integ *in = user;
    in->st.rhs_evals++;
    int rc = in->f(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), in->user);
    if (rc < 0) {
        in->last_rhs_rc = rc;
        return -1;
    }
    return rc > 0 ? 1 : 0;
}

static int map_flag(struct owt_integ *in, int flag)
{
    if (flag >= 0)
        return 0;
    if (in->last_rhs_rc < 0)
        return in->last_rhs_rc;
    if (in->o.method == OWT_INTEG_CVODE_BDF)
        return (flag == CV_CONV_FAILURE || flag == CV_ERR_FAILURE || flag == CV_TOO_MUCH_WORK)
                   ? OWT_E_SOLVER_CONV : OWT_E_SOLVER;
    return (flag == ARK_CONV_FAILURE || flag == ARK_ERR_FAILURE || flag == ARK_TOO_MUCH_WORK)
               ? OWT_E_SOLVER_CONV : OWT_E_SOLVER;
}

static void destroy_sun(struct owt_integ *in)
{
    if (in->mem) {
        if (in->o.method == OWT_INTEG_CVODE_BDF)
            CVodeFree(&in->mem);
        else
            ERKStepFree(&in->mem);
    }
    if (in->LS)
        SUNLinSolFree(in->LS);
    if (in->A)
        SUNMatDestroy(in->A);
    if (in->table)
        ARKodeButcherTable_Free(in->table);
    if (in->y)
        N_VDestroy(in->y);
    if (in->ctx)
        SUNContext_Free(&in->ctx);
    in->mem = NULL, in->LS = NULL, in->A = NULL, in->table = NULL, in->y = NULL, in->ctx = NULL;
}

static int setup_erk(struct owt_integ *in)
{
    int f = 0;
    in->mem = ERKStepCreate(sun_rhs, in->t, in->y, in->ctx);
    if (!in->mem)
        return OWT_E_SOLVER;
    f |= ERKStepSetUserData(in->mem, in);
    f |= ERKStepSetErrHandlerFn(in->mem, silent_err, NULL);
    f |= ERKStepSetMaxNumSteps(in->mem, in->o.max_steps);
    if (in->o.method == OWT_INTEG_ARKODE_ERK) {
        if (in->o.table) {
            in->table = ARKodeButcherTable_LoadERKByName(in->o.table);
            if (!in->table)
                return OWT_E_NOTFOUND;
        } else { /* classical RK4 */
            const realtype c[4] = {0.0, 0.5, 0.5, 1.0};
            const realtype A[16] = {0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 1.0, 0};
            const realtype b[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
            in->table = ARKodeButcherTable_Create(4, 4, 0, (realtype *)c, (realtype *)A,
                                                  (realtype *)b, NULL);
            if (!in->table)
                return OWT_E_NOMEM;
        }
        f |= ERKStepSetTable(in->mem, in->table);
        f |= ERKStepSetFixedStep(in->mem, in->o.dt_s);
        /* SUNDIALS 6.4.1 with the default Hermite interpolant reuses the last stage
         * f(t+h, y + h k3) of the classical RK4 table as the first stage of the next step
         * (observed: 3 RHS calls per step and a wrong second step; valid only for FSAL
         * tables), and neither ERKStepReset nor ERKStepReInit alone cured it. With the
         * Lagrange interpolant and an ERKStepReInit before every step, each step starts
         * from f(t_n, y_n) with the inputs of that step: the textbook method
         * (tests/struct/test_integ.c compares it with the in-house RK4 to round-off, and
         * tests/struct/test_sim.c checks that the step allocates nothing). */
        f |= ERKStepSetInterpolantType(in->mem, ARK_INTERP_LAGRANGE);
    } else {
        f |= ERKStepSetTableNum(in->mem, ARKODE_DORMAND_PRINCE_7_4_5);
        f |= ERKStepSStolerances(in->mem, in->o.rtol_ratio, in->o.atol);
        if (in->o.dt_s > 0)
            f |= ERKStepSetInitStep(in->mem, in->o.dt_s);
        if (in->o.max_step_s > 0)
            f |= ERKStepSetMaxStep(in->mem, in->o.max_step_s);
    }
    return f ? OWT_E_SOLVER : 0;
}

static int setup_cvode(struct owt_integ *in)
{
    int f = 0;
    in->mem = CVodeCreate(CV_BDF, in->ctx);
    if (!in->mem)
        return OWT_E_SOLVER;
    f |= CVodeSetErrHandlerFn(in->mem, silent_err, NULL);
    f |= CVodeInit(in->mem, sun_rhs, in->t, in->y);
    f |= CVodeSetUserData(in->mem, in);
    f |= CVodeSStolerances(in->mem, in->o.rtol_ratio, in->o.atol);
    f |= CVodeSetMaxNumSteps(in->mem, in->o.max_steps);
    if (in->o.dt_s > 0)
        f |= CVodeSetInitStep(in->mem, in->o.dt_s);
    if (in->o.max_step_s > 0)
        f |= CVodeSetMaxStep(in->mem, in->o.max_step_s);
    in->A = SUNDenseMatrix((sunindextype)in->n, (sunindextype)in->n, in->ctx);
    in->LS = in->A ? SUNLinSol_Dense(in->y, in->A, in->ctx) : NULL;
    if (!in->LS)
        return OWT_E_NOMEM;
    f |= CVodeSetLinearSolver(in->mem, in->LS, in->A);
    return f ? OWT_E_SOLVER : 0;
}

int owt_integ_create(const struct owt_integ_opts *o, size_t n, owt_integ_rhs_fn f, void *user,
                     double t0_s, const double *x0, struct owt_integ **out)
{
    *out = NULL;
    if (!n || !f || !(o->dt_s >= 0) || (o->method <= OWT_INTEG_ARKODE_ERK && !(o->dt_s > 0)))
        return OWT_E_RANGE;
    if (o->method < OWT_INTEG_RK4 || o->method > OWT_INTEG_CVODE_BDF)
        return OWT_E_NOTFOUND;
    struct owt_integ *in = calloc(1, sizeof *in);
    if (!in)
        return OWT_E_NOMEM;
    in->o = *o;
    if (!(in->o.rtol_ratio > 0))
        in->o.rtol_ratio = 1e-6;
    if (!(in->o.atol > 0))
        in->o.atol = 1e-9;
    if (in->o.max_steps <= 0)
        in->o.max_steps = 100000;
    in->n = n;
    in->f = f;
    in->user = user;
    in->t = t0_s;
    int rc = 0;
    if (o->method == OWT_INTEG_RK4) {
        in->x = calloc(6 * n, sizeof *in->x);
        if (!in->x) {
            free(in);
            return OWT_E_NOMEM;
        }
        in->k1 = in->x + n, in->k2 = in->k1 + n, in->k3 = in->k2 + n, in->k4 = in->k3 + n;
        in->tmp = in->k4 + n;
        memcpy(in->x, x0, n * sizeof *x0);
        *out = in;
        return 0;
    }
    if (SUNContext_Create(NULL, &in->ctx)) {
        free(in);
        return OWT_E_SOLVER;
    }
    in->y = N_VNew_Serial((sunindextype)n, in->ctx);
    if (!in->y) {
        rc = OWT_E_NOMEM;
        goto fail;
    }
    in->x = N_VGetArrayPointer(in->y);
    memcpy(in->x, x0, n * sizeof *x0);
    rc = o->method == OWT_INTEG_CVODE_BDF ? setup_cvode(in) : setup_erk(in);
    if (rc)
        goto fail;
    *out = in;
    return 0;
fail:
    destroy_sun(in);
    free(in);
    return rc;
}

void owt_integ_free(struct owt_integ **pin)
{
    if (!pin || !*pin)
        return;
    struct owt_integ *in = *pin;
    if (in->o.method == OWT_INTEG_RK4)
        free(in->x);
    else
        destroy_sun(in);
    free(in);
    *pin = NULL;
}

static int rk4_step(struct owt_integ *in, double h)
{
    const size_t n = in->n;
    double *x = in->x, *t = in->tmp;
    int rc;
    if ((rc = in->f(in->t, x, in->k1, in->user)))
        return rc < 0 ? rc : OWT_E_SOLVER;
    for (size_t i = 0; i < n; i++)
        t[i] = x[i] + 0.5 * h * in->k1[i];
    if ((rc = in->f(in->t + 0.5 * h, t, in->k2, in->user)))
        return rc < 0 ? rc : OWT_E_SOLVER;
    for (size_t i = 0; i < n; i++)
        t[i] = x[i] + 0.5 * h * in->k2[i];
    if ((rc = in->f(in->t + 0.5 * h, t, in->k3, in->user)))
        return rc < 0 ? rc : OWT_E_SOLVER;
    for (size_t i = 0; i < n; i++)
        t[i] = x[i] + h * in->k3[i];
    if ((rc = in->f(in->t + h, t, in->k4, in->user)))
        return rc < 0 ? rc : OWT_E_SOLVER;
    for (size_t i = 0; i < n; i++)
        x[i] += h / 6.0 * (in->k1[i] + 2.0 * in->k2[i] + 2.0 * in->k3[i] + in->k4[i]);
    in->st.rhs_evals += 4;
    in->st.steps++;
    in->st.last_step_s = h;
    return 0;
}

int owt_integ_advance(struct owt_integ *in, double t_end_s, double *x)
{
    if (!(t_end_s > in->t))
        return OWT_E_RANGE;
    int rc = 0;
    in->last_rhs_rc = 0;
    if (in->o.method == OWT_INTEG_RK4) {
        const double t0 = in->t, span = t_end_s - t0;
        long ns = (long)ceil(span / in->o.dt_s - 1e-9);
        if (ns < 1)
            ns = 1;
        const double h = span / (double)ns;
        for (long k = 0; k < ns; k++) {
            if ((rc = rk4_step(in, h)))
                return rc;
            in->t = t0 + (double)(k + 1) * h;
        }
        in->t = t_end_s;
    } else {
        realtype tret = in->t;
        int flag;
        if (in->o.method == OWT_INTEG_CVODE_BDF) {
            flag = CVodeSetStopTime(in->mem, t_end_s);
            if (flag >= 0)
                flag = CVode(in->mem, t_end_s, in->y, &tret, CV_NORMAL);
        } else if (in->o.method == OWT_INTEG_ARKODE_DOPRI) {
            flag = ERKStepSetStopTime(in->mem, t_end_s);
            if (flag >= 0)
                flag = ERKStepEvolve(in->mem, t_end_s, in->y, &tret, ARK_NORMAL);
        } else {
            /* fixed step: one ERKStepReInit + Evolve per step (see setup_erk) */
            const double t0 = in->t, span = t_end_s - t0;
            long ns = (long)ceil(span / in->o.dt_s - 1e-9);
            if (ns < 1)
                ns = 1;
            const double h = span / (double)ns;
            flag = 0;
            for (long k = 0; k < ns && flag >= 0; k++) {
                double ta = t0 + (double)k * h, tb = k + 1 == ns ? t_end_s : t0 + (double)(k + 1) * h;
                flag = ERKStepReInit(in->mem, sun_rhs, ta, in->y);
                if (flag >= 0)
                    flag = ERKStepSetFixedStep(in->mem, tb - ta);
                if (flag >= 0)
                    flag = ERKStepSetStopTime(in->mem, tb);
                if (flag >= 0)
                    flag = ERKStepEvolve(in->mem, tb, in->y, &tret, ARK_NORMAL);
                in->st.steps++;
            }
        }
        if ((rc = map_flag(in, flag)))
            return rc;
        /* fixed step: the stop time was reached; keep the grid time exactly (tret can differ
         * in the last bit), so the next step starts at the same t the outputs are sampled at */
        in->t = in->o.method == OWT_INTEG_ARKODE_ERK ? t_end_s : tret;
        long ns = 0, nf = 0;
        realtype hl = 0;
        if (in->o.method == OWT_INTEG_CVODE_BDF) {
            CVodeGetNumSteps(in->mem, &ns);
            CVodeGetNumErrTestFails(in->mem, &nf);
            CVodeGetLastStep(in->mem, &hl);
        } else if (in->o.method == OWT_INTEG_ARKODE_ERK) {
            ns = in->st.steps;
            ERKStepGetLastStep(in->mem, &hl);
        } else {
            ERKStepGetNumSteps(in->mem, &ns);
            ERKStepGetNumErrTestFails(in->mem, &nf);
            ERKStepGetLastStep(in->mem, &hl);
        }
        in->st.steps = ns;
        in->st.failed_steps = nf;
        in->st.last_step_s = hl;
    }
    memcpy(x, in->x, in->n * sizeof *x);
    return 0;
}

int owt_integ_reset(struct owt_integ *in, double t_s, const double *x)
{
    memcpy(in->x, x, in->n * sizeof *x);
    in->t = t_s;
    if (in->o.method == OWT_INTEG_RK4)
        return 0;
    /* ReInit rather than ERKStepReset: it also drops the stored f(t, y) (see setup_erk),
     * so a first-same-as-last table (Dormand-Prince) does not reuse a stage computed with
     * the previous inputs. Options and tables are kept; nothing is allocated. */
    int flag = in->o.method == OWT_INTEG_CVODE_BDF ? CVodeReInit(in->mem, t_s, in->y)
                                                   : ERKStepReInit(in->mem, sun_rhs, t_s, in->y);
    return flag < 0 ? OWT_E_SOLVER : 0;
}

double owt_integ_time(const struct owt_integ *in)
{
    return in->t;
}

void owt_integ_stats(const struct owt_integ *in, struct owt_integ_stats *s)
{
    *s = in->st;
}
