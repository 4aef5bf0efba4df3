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
    return OWT_E_NOTFOUND;
}

static void name_modes(struct owt_modal_result *r)
{
    int cnt[8] = {0};
    for (size_t k = 0; k < r->n_modes; k++) {
        struct owt_modal_mode *md = &r->mode[k];
        const double *e = md->energy_frac;
        double fam[6] = {e[0] + e[1] + e[2],
                         e[3] + e[4] + e[5],
                         e[6] + e[8] + e[10],
                         e[7] + e[9] + e[11],
                         e[12],
                         e[13]};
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
            else if (md->name[0] == 'F') /* multi-blade: whirl with / against the rotor */
                snprintf(md->name, sizeof md->name, "%s_fw", base);
            else if (md->name[0] == 'B')
                snprintf(md->name, sizeof md->name, "%s_bw", base);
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

/* Central-difference Jacobian J (ns x ns, row-major) of the RHS in the 2n structural states at
 * (t_s, x0). The caller has set the rotor to per-stage, exact-mode loads. */
static int jacobian(struct owt_model *m, double t_s, const double *x0, double *J)
{
    const size_t nx = owt_model_n_state(m), ns = 2 * owt_model_n_dof(m);
    double xp[OWT_MODEL_MAX_X], fp[OWT_MODEL_MAX_X], fm[OWT_MODEL_MAX_X];
    int rc;
    /* one settling call at x0: a freshly created rotor's twist is zero, and exact mode
     * starts each call's 16 torsion passes from the previous twist */
    if ((rc = owt_model_rhs(m, t_s, x0, fp)))
        return rc;
    for (size_t j = 0; j < ns; j++) {
        double h = 1e-6 * (fabs(x0[j]) > 1.0 ? fabs(x0[j]) : 1.0);
        memcpy(xp, x0, nx * sizeof *xp);
        xp[j] = x0[j] + h;
        if ((rc = owt_model_rhs(m, t_s, xp, fp)))
            return rc;
        xp[j] = x0[j] - h;
        if ((rc = owt_model_rhs(m, t_s, xp, fm)))
            return rc;
        for (size_t i = 0; i < ns; i++)
            J[i * ns + j] = (fp[i] - fm[i]) / (2.0 * h);
    }
    return 0;
}

/* Eigen-decomposition of the state matrix A (destroyed) and the modes. mbc: the blade
 * coordinates of A are the multi-blade ones (collective, cos, sin per family), which changes
 * how a blade mode is told apart: collective / forward / backward whirl. */
static int modes_of(struct owt_model *m, double t_s, const double *x0, double *A, int mbc,
                    struct owt_modal_result *r)
{
    const size_t n = owt_model_n_dof(m), ns = 2 * n;
    const int *act = owt_model_dof_index(m);
    double *wr = calloc(ns, sizeof *wr), *wi = calloc(ns, sizeof *wi),
           *vr = calloc(ns * ns, sizeof *vr);
    double Mfull[NF * NF];
    int rc = 0;
    if (!wr || !wi || !vr) {
        rc = OWT_E_NOMEM;
        goto done;
    }
    if ((rc = owt_model_matrices(m, t_s, x0, Mfull, NULL, NULL, NULL)))
        goto done;
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', (lapack_int)ns, A, (lapack_int)ns,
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
            /* multi-blade coordinates: the three blades' sum of squares is 3 q0^2 +
             * 1.5 (qc^2 + qs^2) */
            double wgt = !mbc || i > 5 ? 1.0 : (i % 3 == 0 ? 3.0 : 1.5);
            md->energy_frac[i] = wgt * (vre[i] * vre[i] + vim[i] * vim[i]) * Mfull[i * NF + i];
            tot += md->energy_frac[i];
        }
        for (int i = 0; i < NF; i++)
            md->energy_frac[i] = tot > 0 ? md->energy_frac[i] / tot : 0;
        double e0 = md->energy_frac[0] + md->energy_frac[1] + md->energy_frac[2];
        double e1 = md->energy_frac[3] + md->energy_frac[4] + md->energy_frac[5];
        int b0 = e1 > e0 ? 3 : 0;
        if (mbc) {
            /* collective when q0 carries the blade energy; else the whirl: (qc, qs) =
             * (1, -i) turns the pattern with the rotor (forward), (1, +i) against it */
            double eb = md->energy_frac[b0] + md->energy_frac[b0 + 1] + md->energy_frac[b0 + 2];
            double cross =
                vim[b0 + 2] * vre[b0 + 1] - vre[b0 + 2] * vim[b0 + 1]; /* Im(vs conj vc) */
            md->name[0] = eb > 0 && md->energy_frac[b0] / eb > 0.8 ? 'C' : cross < 0 ? 'F' : 'B';
        } else {
            /* collective blade pattern: |sum v_j|^2 / (3 sum |v_j|^2) near 1 */
            double sr = 0, si = 0, s2 = 0;
            for (int j = 0; j < 3; j++) {
                sr += vre[b0 + j];
                si += vim[b0 + j];
                s2 += vre[b0 + j] * vre[b0 + j] + vim[b0 + j] * vim[b0 + j];
            }
            md->name[0] = (s2 > 0 && (sr * sr + si * si) / (3.0 * s2) > 0.8) ? 'C' : 'Y';
        }
    }
    qsort(r->mode, r->n_modes, sizeof r->mode[0], cmp_freq);
    name_modes(r);
done:
    free(wr);
    free(wi);
    free(vr);
    return rc;
}

/* the rotor's loads as a linearization needs them; returns the previous coupling */
static int linearization_begin(struct owt_model *m)
{
    /* the Jacobian must see the aerodynamic stiffness and damping: loads per stage */
    const int per_step = owt_model_aero_per_step(m);
    owt_model_set_aero_per_step(m, 0);
    /* and history-free rotor loads: the finite differences take steps of 1e-6, and in
     * normal mode the BEM's warm starts and carried twist leave ~1e-7 relative of call
     * history in the loads, which such a difference turns into spurious stiffness (the
     * collective flap mode at -99.6 % damping at 11 m/s; docs/model.md 7) */
    owt_model_set_aero_exact(m, 1);
    return per_step;
}

static void linearization_end(struct owt_model *m, int per_step)
{
    owt_model_set_aero_exact(m, 0);
    owt_model_set_aero_per_step(m, per_step);
}

int owt_modal_analyze(struct owt_model *m, double t_s, const double *x, struct owt_modal_result *r)
{
    memset(r, 0, sizeof *r);
    const size_t nx = owt_model_n_state(m), ns = 2 * owt_model_n_dof(m);
    double x0[OWT_MODEL_MAX_X];
    if (x)
        memcpy(x0, x, nx * sizeof *x0);
    else
        owt_model_initial_state(m, x0);
    double *J = calloc(ns * ns, sizeof *J);
    if (!J)
        return OWT_E_NOMEM;
    const int per_step = linearization_begin(m);
    int rc = jacobian(m, t_s, x0, J);
    if (rc == 0)
        rc = modes_of(m, t_s, x0, J, 0, r);
    linearization_end(m, per_step);
    free(J);
    return rc;
}

/* Multi-blade coordinate transformation of blade group g (active indices ix[0..2] of the
 * three blades) at rotor azimuth psi (blade 1) and speed w, into the ns x ns matrices
 * T (x_blade = T x_mbc) and its time derivative Td (identity / zero elsewhere are set by
 * the caller). q_j = q0 + qc cos psi_j + qs sin psi_j, psi_j = psi + 2 pi j / 3;
 * qd_j = q0' + qc' cos psi_j + qs' sin psi_j + w (-qc sin psi_j + qs cos psi_j). */
static void mbc_group(double *T, double *Td, size_t ns, size_t n, const int ix[3], double psi,
                      double w)
{
    for (int j = 0; j < 3; j++) {
        double pj = psi + 2.0 * M_PI * j / 3.0, c = cos(pj), s = sin(pj);
        const double t1[3] = {1.0, c, s}, t2[3] = {0.0, -s, c}, t3[3] = {0.0, -c, -s};
        size_t rq = (size_t)ix[j], rv = n + (size_t)ix[j];
        for (int b = 0; b < 3; b++) {
            size_t cq = (size_t)ix[b], cv = n + (size_t)ix[b];
            T[rq * ns + cq] = t1[b];
            T[rv * ns + cv] = t1[b];
            T[rv * ns + cq] = w * t2[b];
            Td[rq * ns + cq] = w * t2[b];
            Td[rv * ns + cv] = w * t2[b];
            Td[rv * ns + cq] = w * w * t3[b];
        }
    }
}

int owt_modal_analyze_mbc(struct owt_model *m, int n_azimuth, struct owt_modal_result *r)
{
    memset(r, 0, sizeof *r);
    const struct owt_model_params *p = owt_model_params(m);
    if (!p->rotor || p->rotor_speed_dof || n_azimuth < 3 || n_azimuth > 360)
        return OWT_E_RANGE;
    const size_t n = owt_model_n_dof(m), ns = 2 * n;
    const int *act = owt_model_dof_index(m);
    int ie[3] = {-1, -1, -1}, iflap[3] = {-1, -1, -1};
    for (size_t a = 0; a < n; a++) {
        if (act[a] < 3)
            ie[act[a]] = (int)a;
        else if (act[a] < 6)
            iflap[act[a] - 3] = (int)a;
    }
    for (int j = 0; j < 3; j++)
        if (ie[j] < 0 || iflap[j] < 0)
            return OWT_E_RANGE;
    const double w = p->rotor_speed_radps;
    double x0[OWT_MODEL_MAX_X];
    owt_model_initial_state(m, x0);
    double *J = calloc(ns * ns, sizeof *J), *T = calloc(ns * ns, sizeof *T),
           *Td = calloc(ns * ns, sizeof *Td), *B = calloc(ns * ns, sizeof *B),
           *Abar = calloc(ns * ns, sizeof *Abar);
    lapack_int *piv = calloc(ns, sizeof *piv);
    int rc = 0;
    if (!J || !T || !Td || !B || !Abar || !piv) {
        free(J), free(T), free(Td), free(B), free(Abar), free(piv);
        return OWT_E_NOMEM;
    }
    const int per_step = linearization_begin(m);
    /* a stopped rotor is time-invariant: one transformation at its real azimuth (averaging
     * transforms taken at other azimuths would mix coordinates the blades do not have) */
    if (w == 0.0)
        n_azimuth = 1;
    for (int k = 0; k < n_azimuth && rc == 0; k++) {
        /* a full revolution (gravity acts once per revolution on each blade) */
        double dpsi = 2.0 * M_PI * k / n_azimuth;
        double t = w != 0.0 ? dpsi / w : 0.0;
        double psi = p->azimuth0_rad + dpsi;
        if ((rc = jacobian(m, t, x0, J)))
            break;
        memset(T, 0, ns * ns * sizeof *T);
        memset(Td, 0, ns * ns * sizeof *Td);
        for (size_t i = 0; i < ns; i++)
            T[i * ns + i] = 1.0;
        /* the group blocks overwrite the blade rows' entries, their diagonal included */
        mbc_group(T, Td, ns, n, ie, psi, w);
        mbc_group(T, Td, ns, n, iflap, psi, w);
        /* A_mbc = T^-1 (J T - Td): B = J T - Td, then solve T A_mbc = B */
        for (size_t i = 0; i < ns; i++)
            for (size_t j = 0; j < ns; j++) {
                double acc = -Td[i * ns + j];
                for (size_t l = 0; l < ns; l++)
                    acc += J[i * ns + l] * T[l * ns + j];
                B[i * ns + j] = acc;
            }
        lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)ns, (lapack_int)ns, T,
                                        (lapack_int)ns, piv, B, (lapack_int)ns);
        if (info != 0) {
            rc = OWT_E_LINALG;
            break;
        }
        for (size_t i = 0; i < ns * ns; i++)
            Abar[i] += B[i] / n_azimuth;
    }
    if (rc == 0)
        rc = modes_of(m, 0.0, x0, Abar, 1, r);
    linearization_end(m, per_step);
    free(J), free(T), free(Td), free(B), free(Abar), free(piv);
    return rc;
}
