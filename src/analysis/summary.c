/* summary.c: the per-signal summary shared by `owt-hil analyze` and the experiment tools:
 * statistics, dominant frequency with the FAS peak, and the damage-equivalent load. */
#include <math.h>
#include <stdlib.h>

#include "owt/analysis.h"

int owt_summarize(const double *x, size_t n, double dt_s, const struct owt_summary_opts *opts,
                  struct owt_summary *out)
{
    static const struct owt_summary_opts defaults;
    if (!x || !out || n < 2 || !(dt_s > 0.0) || !isfinite(dt_s))
        return OWT_E_RANGE;
    const struct owt_summary_opts *o = opts ? opts : &defaults;
    struct owt_summary s = {0};
    s.duration_s = (double)(n - 1) * dt_s;
    s.del_m = o->del_m > 0.0 ? o->del_m : OWT_DEL_M_STEEL;
    s.del_neq = o->del_neq > 0.0 ? o->del_neq : owt_del_neq_1hz(s.duration_s);
    int rc = owt_stats_compute(x, n, &s.stats);
    if (rc)
        return rc;

    struct owt_fas *p = NULL;
    rc = owt_fas_create(n, &p);
    if (rc)
        return rc;
    double *amp = malloc(sizeof(double) * owt_fas_bins(p));
    if (!amp) {
        rc = OWT_E_NOMEM;
        goto free_plan;
    }
    const struct owt_fas_opts fo = {.remove_mean = 1, .hann = o->hann};
    rc = owt_fas_compute(p, x, dt_s, &fo, amp, NULL);
    if (rc == 0)
        rc = owt_fas_dominant(amp, owt_fas_bins(p), 1.0 / ((double)n * dt_s), o->f_lo_Hz,
                              o->f_hi_Hz, o->interp, &s.dominant);
    if (rc == 0)
        rc = owt_del_signal(x, n, s.del_m, s.del_neq, &s.del);
    if (rc == 0)
        *out = s;
    free(amp);
free_plan:
    owt_fas_free(&p);
    return rc;
}
