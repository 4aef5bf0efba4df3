/* rainflow.c: rainflow cycle counting after ASTM E1049-85 (reapproved 2017), section 5.4.4,
 * and damage-equivalent loads from the counted cycles.
 *
 * The standard's steps, as implemented in owt_rainflow_count():
 *  1. read the next peak or valley (turning point); out of data: go to 6;
 *  2. fewer than three points on the stack: go to 1; else X = range of the two most recent
 *     points, Y = range of the two before it (points not yet discarded);
 *  3. X < Y: go to 1;
 *  4. Y contains the starting point S: go to 5; else count Y as one cycle, discard both of
 *     its points, go to 2;
 *  5. count Y as half a cycle, discard its first point, S moves to its second point; go to 2;
 *  6. count every range left on the stack as half a cycle.
 * Since S is always the bottom of the stack, "Y contains S" means the stack holds exactly
 * three points. */
#include <math.h>
#include <stdlib.h>

#include "owt/analysis.h"

int owt_rf_turning_points(const double *x, size_t n, size_t *tp_idx, size_t *n_tp)
{
    if (!x || !tp_idx || !n_tp)
        return OWT_E_RANGE;
    *n_tp = 0;
    if (n == 0)
        return 0;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return OWT_E_RANGE;
    size_t m = 0;
    tp_idx[m++] = 0;
    /* dir: sign of the slope into the last kept point (0 until the signal first moves) */
    int dir = 0;
    for (size_t i = 1; i < n; i++) {
        double d = x[i] - x[tp_idx[m - 1]];
        if (d == 0.0)
            continue; /* plateau: keep its first sample */
        int s = d > 0.0 ? 1 : -1;
        if (dir == 0 || s != dir) {
            /* reversal (or first move): the previous kept point is a turning point and the
             * current sample starts a new candidate */
            tp_idx[m++] = i;
            dir = s;
        } else {
            tp_idx[m - 1] = i; /* still climbing/falling: the candidate moves on */
        }
    }
    *n_tp = m;
    return 0;
}

size_t owt_rainflow_max_cycles(size_t n)
{
    return n > 1 ? n - 1 : 0;
}

static void rf_emit(const double *x, size_t ia, size_t ib, double count, struct owt_rf_cycle *c)
{
    c->range = fabs(x[ib] - x[ia]);
    c->mean = 0.5 * (x[ia] + x[ib]);
    c->count = count;
    c->i_from = ia;
    c->i_to = ib;
}

int owt_rainflow_count(const double *x, size_t n, struct owt_rf_cycle *cycles, size_t max_cycles,
                       size_t *n_cycles)
{
    if (!x || !n_cycles || (!cycles && max_cycles))
        return OWT_E_RANGE;
    *n_cycles = 0;
    if (n < 2) {
        for (size_t i = 0; i < n; i++)
            if (!isfinite(x[i]))
                return OWT_E_RANGE;
        return 0;
    }
    /* one buffer: turning points [0, n), then the stack reuses the front of it: the stack
     * never holds more points than have been read, so it cannot overtake the read index. */
    size_t *tp = malloc(sizeof(size_t) * n);
    if (!tp)
        return OWT_E_NOMEM;
    size_t n_tp = 0;
    int rc = owt_rf_turning_points(x, n, tp, &n_tp);
    if (rc)
        goto free_tp;
    size_t *st = tp, top = 0, nc = 0;
    for (size_t r = 0; r < n_tp; r++) {
        st[top++] = tp[r]; /* top <= r + 1: writes at most the slot just read */
        while (top >= 3) {
            double X = fabs(x[st[top - 1]] - x[st[top - 2]]);
            double Y = fabs(x[st[top - 2]] - x[st[top - 3]]);
            if (X < Y)
                break;
            if (nc >= max_cycles) {
                rc = OWT_E_RANGE;
                goto free_tp;
            }
            if (top == 3) {
                /* Y contains the starting point: half cycle, S moves to Y's second point */
                rf_emit(x, st[0], st[1], 0.5, &cycles[nc++]);
                st[0] = st[1];
                st[1] = st[2];
                top = 2;
            } else {
                rf_emit(x, st[top - 3], st[top - 2], 1.0, &cycles[nc++]);
                st[top - 3] = st[top - 1];
                top -= 2;
            }
        }
    }
    for (size_t i = 0; i + 1 < top; i++) {
        if (nc >= max_cycles) {
            rc = OWT_E_RANGE;
            goto free_tp;
        }
        rf_emit(x, st[i], st[i + 1], 0.5, &cycles[nc++]);
    }
    *n_cycles = nc;
free_tp:
    free(tp);
    return rc;
}

int owt_rainflow_histogram(const struct owt_rf_cycle *cycles, size_t n_cycles, double range_max,
                           size_t nbins, double *counts, double *overflow)
{
    if ((!cycles && n_cycles) || !counts || nbins == 0 || !(range_max > 0.0) ||
        !isfinite(range_max))
        return OWT_E_RANGE;
    for (size_t b = 0; b < nbins; b++)
        counts[b] = 0.0;
    double over = 0.0;
    const double w = range_max / (double)nbins;
    for (size_t i = 0; i < n_cycles; i++) {
        double r = cycles[i].range;
        if (r > range_max) {
            over += cycles[i].count;
            continue;
        }
        size_t b = (size_t)(r / w);
        if (b >= nbins)
            b = nbins - 1;
        counts[b] += cycles[i].count;
    }
    if (overflow)
        *overflow = over;
    return 0;
}

double owt_del_neq_1hz(double duration_s)
{
    return duration_s;
}

int owt_del_cycles(const struct owt_rf_cycle *cycles, size_t n_cycles, double m, double n_eq,
                   double *del)
{
    if ((!cycles && n_cycles) || !del || !(m > 0.0) || !isfinite(m) || !(n_eq > 0.0) ||
        !isfinite(n_eq))
        return OWT_E_RANGE;
    double sum = 0.0;
    for (size_t i = 0; i < n_cycles; i++)
        sum += cycles[i].count * pow(cycles[i].range, m);
    *del = pow(sum / n_eq, 1.0 / m);
    return 0;
}

int owt_del_signal(const double *x, size_t n, double m, double n_eq, double *del)
{
    if (!del)
        return OWT_E_RANGE;
    size_t cap = owt_rainflow_max_cycles(n), nc = 0;
    struct owt_rf_cycle *c = malloc(sizeof *c * (cap ? cap : 1));
    if (!c)
        return OWT_E_NOMEM;
    int rc = owt_rainflow_count(x, n, c, cap, &nc);
    if (rc == 0)
        rc = owt_del_cycles(c, nc, m, n_eq, del);
    free(c);
    return rc;
}
