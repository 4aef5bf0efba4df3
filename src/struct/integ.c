/* integ.c: the front of owt/integ.h: the table of backends (one file each: integ_rk4.c,
 * integ_erk3.c, integ_arkode.c, integ_cvode.c; SUNDIALS glue in integ_sun.c), option defaults and checks,
 * and calls through struct owt_integ_ops (integ_impl.h). */
#include "owt/integ.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "integ_impl.h"

/* Indexed by enum owt_integ_method. */
static const struct owt_integ_ops *const backends[] = {
    [OWT_INTEG_RK4] = &owt_integ_rk4_ops,
    [OWT_INTEG_ARKODE_ERK] = &owt_integ_arkode_erk_ops,
    [OWT_INTEG_ARKODE_DOPRI] = &owt_integ_arkode_dopri_ops,
    [OWT_INTEG_CVODE_BDF] = &owt_integ_cvode_bdf_ops,
    [OWT_INTEG_ARKODE_ERK3] = &owt_integ_erk3_ops, /* in-house, ERKStep's bits (integ_erk3.c) */
};
#define N_BACKENDS (sizeof backends / sizeof backends[0])

static const struct owt_integ_ops *backend(enum owt_integ_method m)
{
    return (int)m >= 0 && (size_t)m < N_BACKENDS ? backends[m] : NULL;
}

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
    for (size_t i = 0; name && i < N_BACKENDS; i++)
        if (!strcmp(name, backends[i]->name)) {
            *m = (enum owt_integ_method)i;
            return 0;
        }
    return OWT_E_NOTFOUND;
}

const char *owt_integ_method_name(enum owt_integ_method m)
{
    const struct owt_integ_ops *ops = backend(m);
    return ops ? ops->name : "?";
}

int owt_integ_method_fixed_step(enum owt_integ_method m)
{
    const struct owt_integ_ops *ops = backend(m);
    return ops ? ops->fixed_step : 0;
}

long owt_integ_fixed_count(double span_s, double dt_s)
{
    long ns = (long)ceil(span_s / dt_s - 1e-9);
    return ns < 1 ? 1 : ns;
}

int owt_integ_create(const struct owt_integ_opts *o, size_t n, owt_integ_rhs_fn f, void *user,
                     double t0_s, const double *x0, struct owt_integ **out)
{
    return owt_integ_create_ops(backend(o->method), o, n, f, user, t0_s, x0, out);
}

int owt_integ_create_ops(const struct owt_integ_ops *ops, const struct owt_integ_opts *o, size_t n,
                         owt_integ_rhs_fn f, void *user, double t0_s, const double *x0,
                         struct owt_integ **out)
{
    *out = NULL;
    if (!n || !f || !(o->dt_s >= 0) || (ops && ops->fixed_step && !(o->dt_s > 0)))
        return OWT_E_RANGE;
    if (!ops)
        return OWT_E_NOTFOUND;
    struct owt_integ *in = calloc(1, sizeof *in);
    if (!in)
        return OWT_E_NOMEM;
    in->ops = ops;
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
    int rc = ops->create(in, x0);
    if (rc) {
        ops->free(in);
        free(in);
        return rc;
    }
    *out = in;
    return 0;
}

void owt_integ_free(struct owt_integ **pin)
{
    if (!pin || !*pin)
        return;
    (*pin)->ops->free(*pin);
    free(*pin);
    *pin = NULL;
}

int owt_integ_advance(struct owt_integ *in, double t_end_s, double *x)
{
    if (!(t_end_s > in->t))
        return OWT_E_RANGE;
    int rc = in->ops->advance(in, t_end_s);
    if (rc)
        return rc;
    memcpy(x, in->ops->state(in), in->n * sizeof *x);
    return 0;
}

int owt_integ_reset(struct owt_integ *in, double t_s, const double *x)
{
    in->t = t_s;
    return in->ops->reset(in, t_s, x);
}

double owt_integ_time(const struct owt_integ *in)
{
    return in->t;
}

void owt_integ_stats(const struct owt_integ *in, struct owt_integ_stats *s)
{
    *s = in->st;
}
