/* modal.c: numerical linearization of the model RHS and eigenanalysis (owt/modal.h). */
#include "owt/modal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#define NF OWT_MODEL_NF

static int cmp_freq(const void *a, const void *b)
{
    const struct owt_modal_mode *x = a, *y = b;
    return (x->freq_Hz > y->freq_Hz) - (x->freq_Hz < y->freq_Hz);
}

int owt_modal_find(const struct owt_modal_result *r, const char *name)
{
    for (size_t i = 0; i < r->n_modes; i++)
        if (!strcmp(r->mode[i].name, name))
            return (int)i;
    return -1;
}

static void name_modes(struct owt_modal_result *r)
{
    int cnt[8] = {0};
    for (size_t k = 0; k < r->n_modes; k++) {
        struct owt_modal_mode *md = &r->mode[k];
        const double *e = md->energy_frac;
        double fam[6] = {e[0] + e[1] + e[2], e[3] + e[4] + e[5], e[6] + e[8] + e[10],
                         e[7] + e[9] + e[11], e[12], e[13]};
        int best = 0;
        for (int i = 1; i < 6; i++)
            if (fam[i] > fam[best])
                best = i;
        switch (best) {
        case 0:
        case 1: {
            /* collective when the three blades move alike: stored in energy order only, so
             * use the spread of the blade shares (equal shares and in phase: see below) */
            const char *base = best == 0 ? "blade_edge" : "blade_flap";
            int slot = best == 0 ? 0 : 1;
            /* md->damped_freq_Hz sign trick not needed: coll flag carried in name[0] */
            if (md->name[0] == 'C')
                snprintf(md->name, sizeof md->name, "%s_coll", base);
            else
                snprintf(md->name, sizeof md->name, "%s_cyc_%d", base, ++cnt[slot]);
            break;
        }
        case 2:
            if (e[6] >= e[8] + e[10])
                snprintf(md->name, sizeof md->name, "tower_fa_%d", ++cnt[2]);
            else
                snprintf(md->name, sizeof md->name, "pile_fa_%d", ++cnt[4]);
            break;
        case 3:
            if (e[7] >= e[9] + e[11])
                snprintf(md->name, sizeof md->name, "tower_ss_%d", ++cnt[3]);
            else
                snprintf(md->name, sizeof md->name, "pile_ss_%d", ++cnt[5]);
            break;
        case 4:
            snprintf(md->name, sizeof md->name, "damper_fa");
            break;
        default:
            snprintf(md->name, sizeof md->name, "damper_ss");
            break;
        }
    }
}

int owt_modal_analyze(struct owt_model *m, double t_s, const double *x, struct owt_modal_result *r)
{
    memset(r, 0, sizeof *r);
    const size_t nx = owt_model_n_state(m), n = owt_model_n_dof(m), ns = 2 * n;
    const int *act = owt_model_dof_index(m);
    double x0[OWT_MODEL_MAX_X], xp[OWT_MODEL_MAX_X], fp[OWT_MODEL_MAX_X], fm[OWT_MODEL_MAX_X];
    if (x)
        memcpy(x0, x, nx * sizeof *x0);
    else
        owt_model_initial_state(m, x0);
    double *J = calloc(ns * ns, sizeof *J), *wr = calloc(ns, sizeof *wr), *wi = calloc(ns, sizeof *wi);
    double *vr = calloc(ns * ns, sizeof *vr);
    int rc = 0;
    /* the Jacobian must see the aerodynamic stiffness and damping: loads per stage */
    const int per_step = owt_model_aero_per_step(m);
    owt_model_set_aero_per_step(m, 0);
    /* and history-free rotor loads: the finite differences below take steps of 1e-6, and in
     * normal mode the BEM's warm starts and carried twist leave ~1e-7 relative of call
     * history in the loads, which such a difference turns into spurious stiffness (the
     * collective flap mode at -99.6 % damping at 11 m/s; docs/model-aero.md) */
    owt_model_set_aero_exact(m, 1);
    if (!J || !wr || !wi || !vr) {
        rc = OWT_E_NOMEM;
        goto done;
    }
    for (size_t j = 0; j < ns; j++) {
        double h = 1e-6 * (fabs(x0[j]) > 1.0 ? fabs(x0[j]) : 1.0);
        memcpy(xp, x0, nx * sizeof *xp);
        xp[j] = x0[j] + h;
        if ((rc = owt_model_rhs(m, t_s, xp, fp)))
            goto done;
        xp[j] = x0[j] - h;
        if ((rc = owt_model_rhs(m, t_s, xp, fm)))
            goto done;
        for (size_t i = 0; i < ns; i++)
            J[i * ns + j] = (fp[i] - fm[i]) / (2.0 * h);
    }
    double Mfull[NF * NF];
    if ((rc = owt_model_matrices(m, t_s, x0, Mfull, NULL, NULL, NULL)))
        goto done;
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', (lapack_int)ns, J, (lapack_int)ns,
                                    wr, wi, NULL, 1, vr, (lapack_int)ns);
    if (info != 0) {
        rc = OWT_E_LINALG;
        goto done;
    }
    for (size_t k = 0; k < ns && r->n_modes < NF; k++) {
        if (!(wi[k] > 1e-9))
            continue; /* one of each conjugate pair; real (overdamped) roots skipped */
        struct owt_modal_mode *md = &r->mode[r->n_modes++];
        double mag = hypot(wr[k], wi[k]);
        md->freq_Hz = mag / (2.0 * M_PI);
        md->damped_freq_Hz = wi[k] / (2.0 * M_PI);
        md->damping_ratio = -wr[k] / mag;
        /* eigenvector of column k (re) and k+1 (im) in row-major vr */
        double tot = 0;
        double vre[NF] = {0}, vim[NF] = {0};
        for (size_t a = 0; a < n; a++) {
            int i = act[a];
            vre[i] = vr[a * ns + k];
            vim[i] = vr[a * ns + k + 1];
            md->energy_frac[i] = (vre[i] * vre[i] + vim[i] * vim[i]) * Mfull[i * NF + i];
            tot += md->energy_frac[i];
        }
        for (int i = 0; i < NF; i++)
            md->energy_frac[i] = tot > 0 ? md->energy_frac[i] / tot : 0;
        /* collective blade pattern: |sum v_j|^2 / (3 sum |v_j|^2) near 1 */
        double e0 = md->energy_frac[0] + md->energy_frac[1] + md->energy_frac[2];
        double e1 = md->energy_frac[3] + md->energy_frac[4] + md->energy_frac[5];
        int b0 = e1 > e0 ? 3 : 0;
        double sr = 0, si = 0, s2 = 0;
        for (int j = 0; j < 3; j++) {
            sr += vre[b0 + j];
            si += vim[b0 + j];
            s2 += vre[b0 + j] * vre[b0 + j] + vim[b0 + j] * vim[b0 + j];
        }
        md->name[0] = (s2 > 0 && (sr * sr + si * si) / (3.0 * s2) > 0.8) ? 'C' : 'Y';
    }
    qsort(r->mode, r->n_modes, sizeof r->mode[0], cmp_freq);
    name_modes(r);
done:
    owt_model_set_aero_exact(m, 0);
    owt_model_set_aero_per_step(m, per_step);
    free(J);
    free(wr);
    free(wi);
    free(vr);
    return rc;
}
