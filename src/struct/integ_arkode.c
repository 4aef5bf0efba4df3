/* integ_arkode.c: the ARKODE ERKStep backends: "arkode-erk" (fixed step, classical RK4
 * Butcher table unless opts.table names another ARKODE explicit table; the real-time
 * integrator), "arkode-erk3" (fixed step, Kutta's third-order table) and "arkode-dopri"
 * (Dormand-Prince 5(4), adaptive: MATLAB's ode45). */
#include <string.h>

#include <arkode/arkode_erkstep.h>

#include "integ_sun.h"

static int erk_map(const struct sun *s, int flag)
{
    if (flag >= 0)
        return 0;
    if (s->last_rhs_rc < 0)
        return s->last_rhs_rc;
    return (flag == ARK_CONV_FAILURE || flag == ARK_ERR_FAILURE || flag == ARK_TOO_MUCH_WORK)
               ? OWT_E_SOLVER_CONV
               : OWT_E_SOLVER;
}

static int erk_common(struct owt_integ *in, const double *x0)
{
    int rc = owt_integ_sun_new(in, x0);
    if (rc)
        return rc;
    struct sun *s = in->impl;
    /* the vector kernels built with the project (integ_sun.c); ARKODE's vectors are clones
     * of y and inherit them */
    owt_integ_sun_fast_ops(s->y);
    s->mem = ERKStepCreate(owt_integ_sun_rhs, in->t, s->y, s->ctx);
    if (!s->mem)
        return OWT_E_SOLVER;
    int f = 0;
    f |= ERKStepSetUserData(s->mem, in);
    f |= ERKStepSetErrHandlerFn(s->mem, owt_integ_sun_silent, NULL);
    f |= ERKStepSetMaxNumSteps(s->mem, in->o.max_steps);
    return f ? OWT_E_SOLVER : 0;
}

/* Kutta's third-order method (c = 0, 1/2, 1): the three-stage explicit RK of order 3.
 * Every 3-stage third-order method has the same stability function 1 + z + z^2/2 + z^3/6
 * (imaginary-axis interval sqrt(3)); this one has its last node at 1, so SUNDIALS 6.4.1's
 * ARK_FULLRHS_END copies the last stage instead of evaluating f once more (ARKODE's own
 * 3-stage table, ARKODE_KNOTH_WOLKE_3_3, ends at c = 3/4 and would cost that extra
 * evaluation), and its stage times are RK4's (the wave loads cached per stage time). */
static ARKodeButcherTable kutta3_table(void)
{
    const sunrealtype c[3] = {0.0, 0.5, 1.0};
    const sunrealtype A[9] = {0, 0, 0, 0.5, 0, 0, -1.0, 2.0, 0};
    const sunrealtype b[3] = {1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0};
    return ARKodeButcherTable_Create(3, 3, 0, (sunrealtype *)c, (sunrealtype *)A, (sunrealtype *)b,
                                     NULL);
}

static int erk_fixed_setup(struct owt_integ *in, const double *x0, int kutta3)
{
    int rc = erk_common(in, x0);
    if (rc)
        return rc;
    struct sun *s = in->impl;
    ARKodeButcherTable tab;
    if (kutta3) {
        tab = kutta3_table();
        if (!tab)
            return OWT_E_NOMEM;
    } else if (in->o.table) {
        tab = ARKodeButcherTable_LoadERKByName(in->o.table);
        if (!tab)
            return OWT_E_NOTFOUND;
    } else { /* classical RK4 */
        const sunrealtype c[4] = {0.0, 0.5, 0.5, 1.0};
        const sunrealtype A[16] = {0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 1.0, 0};
        const sunrealtype b[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
        tab = ARKodeButcherTable_Create(4, 4, 0, (sunrealtype *)c, (sunrealtype *)A,
                                        (sunrealtype *)b, NULL);
        if (!tab)
            return OWT_E_NOMEM;
    }
    s->table = tab;
    int f = 0;
    f |= ERKStepSetTable(s->mem, tab);
    f |= ERKStepSetFixedStep(s->mem, in->o.dt_s);
    /* SUNDIALS 6.4.1 ends every ERK step with erkStep_FullRHS(ARK_FULLRHS_END), which
     * copies the last stage f(t+h, y + h k3) into F[0] as the next step's first stage
     * whenever the table's last c is 1 (it tests c, not the first-same-as-last property):
     * wrong for the classical RK4 table (observed: 3 RHS calls per step and a wrong second
     * step), and wrong for any table here, since the inputs jump at every step boundary
     * (held loads, pitch, commands) and a stage computed inside the step saw the old ones.
     * So every step starts with ERKStepReset (erk_fixed_advance): ARKODE's cheap restart
     * (no counters cleared, no table re-checked, no step-size estimate), whose setup
     * evaluates F[0] = f(t_n, y_n) with the step's inputs (ARK_FULLRHS_START; in the
     * simulator a memo hit of the previous step's output evaluation). The step is one
     * ERKStepEvolve in ARK_ONE_STEP mode, without a stop time, so ARKODE neither shortens
     * the step nor interpolates. The interpolant is not used; the cheapest one is kept
     * (Lagrange of degree 0: one stored state). The result equals the in-house RK4 to
     * round-off (tests/struct/test_integ.c) and allocates nothing (tests/struct/test_sim.c).
     * Before issue 18 every step was an ERKStepReInit with a stop time (19 k instructions
     * of bookkeeping per step; the same bits). */
    f |= ERKStepSetInterpolantType(s->mem, ARK_INTERP_LAGRANGE);
    f |= ERKStepSetInterpolantDegree(s->mem, 0);
    return f ? OWT_E_SOLVER : 0;
}

static int erk_fixed_create(struct owt_integ *in, const double *x0)
{
    return erk_fixed_setup(in, x0, 0);
}

static int erk3_create(struct owt_integ *in, const double *x0)
{
    return erk_fixed_setup(in, x0, 1);
}

static int dopri_create(struct owt_integ *in, const double *x0)
{
    int rc = erk_common(in, x0);
    if (rc)
        return rc;
    struct sun *s = in->impl;
    int f = 0;
    f |= ERKStepSetTableNum(s->mem, ARKODE_DORMAND_PRINCE_7_4_5);
    f |= ERKStepSStolerances(s->mem, in->o.rtol_ratio, in->o.atol);
    if (in->o.dt_s > 0)
        f |= ERKStepSetInitStep(s->mem, in->o.dt_s);
    if (in->o.max_step_s > 0)
        f |= ERKStepSetMaxStep(s->mem, in->o.max_step_s);
    return f ? OWT_E_SOLVER : 0;
}

/* Fixed step: per step an ERKStepReset at (t_n, y_n) and one ERKStepEvolve in
 * ARK_ONE_STEP mode (see erk_fixed_create). */
static int erk_fixed_advance(struct owt_integ *in, double t_end_s)
{
    struct sun *s = in->impl;
    s->last_rhs_rc = 0;
    const double t0 = in->t, span = t_end_s - t0;
    const long ns = owt_integ_fixed_count(span, in->o.dt_s);
    const double h = span / (double)ns;
    sunrealtype tret = in->t;
    int flag = 0;
    for (long k = 0; k < ns && flag >= 0; k++) {
        double ta = t0 + (double)k * h, tb = k + 1 == ns ? t_end_s : t0 + (double)(k + 1) * h;
        flag = ERKStepReset(s->mem, ta, s->y);
        if (flag >= 0)
            flag = ERKStepSetFixedStep(s->mem, tb - ta);
        if (flag >= 0)
            flag = ERKStepEvolve(s->mem, tb, s->y, &tret, ARK_ONE_STEP);
        in->st.steps++;
    }
    int rc = erk_map(s, flag);
    if (rc)
        return rc;
    /* keep the grid time exactly (tret = t_n + h can differ from t_end in the last bit), so
     * the next step starts at the same t the outputs are sampled at */
    in->t = t_end_s;
    sunrealtype hl = 0;
    ERKStepGetLastStep(s->mem, &hl);
    in->st.failed_steps = 0;
    in->st.last_step_s = hl;
    return 0;
}

static int dopri_advance(struct owt_integ *in, double t_end_s)
{
    struct sun *s = in->impl;
    s->last_rhs_rc = 0;
    sunrealtype tret = in->t;
    int flag = ERKStepSetStopTime(s->mem, t_end_s);
    if (flag >= 0)
        flag = ERKStepEvolve(s->mem, t_end_s, s->y, &tret, ARK_NORMAL);
    int rc = erk_map(s, flag);
    if (rc)
        return rc;
    in->t = tret;
    long ns = 0, nf = 0;
    sunrealtype hl = 0;
    ERKStepGetNumSteps(s->mem, &ns);
    ERKStepGetNumErrTestFails(s->mem, &nf);
    ERKStepGetLastStep(s->mem, &hl);
    in->st.steps = ns;
    in->st.failed_steps = nf;
    in->st.last_step_s = hl;
    return 0;
}

/* Adaptive: ReInit rather than ERKStepReset: it also drops the stored f(t, y) (see
 * erk_fixed_create) and the step size, so a first-same-as-last table (Dormand-Prince) does
 * not reuse a stage computed with the previous inputs and each restart begins with the
 * configured initial step. Options and tables are kept; nothing is allocated. */
static int erk_reset(struct owt_integ *in, double t_s, const double *x)
{
    struct sun *s = in->impl;
    memcpy(N_VGetArrayPointer(s->y), x, in->n * sizeof *x);
    return ERKStepReInit(s->mem, owt_integ_sun_rhs, t_s, s->y) < 0 ? OWT_E_SOLVER : 0;
}

/* Fixed step: every step restarts from (in->t, y) anyway (erk_fixed_advance). */
static int erk_fixed_reset(struct owt_integ *in, double t_s, const double *x)
{
    (void)t_s;
    struct sun *s = in->impl;
    memcpy(N_VGetArrayPointer(s->y), x, in->n * sizeof *x);
    return 0;
}

static void erk_free(struct owt_integ *in)
{
    struct sun *s = in->impl;
    if (s && s->mem)
        ERKStepFree(&s->mem);
    if (s && s->table)
        ARKodeButcherTable_Free((ARKodeButcherTable)s->table);
    owt_integ_sun_free(in);
}

const struct owt_integ_ops owt_integ_arkode_erk_ops = {
    .name = "arkode-erk",
    .fixed_step = 1,
    .create = erk_fixed_create,
    .advance = erk_fixed_advance,
    .reset = erk_fixed_reset,
    .state = owt_integ_sun_state,
    .free = erk_free,
};

const struct owt_integ_ops owt_integ_arkode_erk3_ops = {
    .name = "arkode-erk3",
    .fixed_step = 1,
    .create = erk3_create,
    .advance = erk_fixed_advance,
    .reset = erk_fixed_reset,
    .state = owt_integ_sun_state,
    .free = erk_free,
};

const struct owt_integ_ops owt_integ_arkode_dopri_ops = {
    .name = "arkode-dopri",
    .fixed_step = 0,
    .create = dopri_create,
    .advance = dopri_advance,
    .reset = erk_reset,
    .state = owt_integ_sun_state,
    .free = erk_free,
};
