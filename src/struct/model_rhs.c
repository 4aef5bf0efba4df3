/* model_rhs.c: the right-hand side of the structural model (model.c): rotor state, wave and
 * aerodynamic loads, assembly of M, C, K and f, the solve and its memo. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "model_impl.h"
#include "owt/cfg.h"
#include "owt/soil.h"
#include "owt/wave.h"

/* ---- evaluation -------------------------------------------------------------------------- */

void mdl_rotor_state(const struct owt_model *m, double t, const double *x, double *psi1, double *w)
{
    if (m->p.rotor && m->p.rotor_speed_dof) {
        *psi1 = x[2 * m->n];
        *w = x[2 * m->n + 1];
    } else {
        *w = m->p.rotor_speed_radps;
        *psi1 = m->p.azimuth0_rad + *w * t;
    }
}

static void expand(const struct owt_model *m, const double *x, double *q, double *qd)
{
    memset(q, 0, NF * sizeof *q);
    memset(qd, 0, NF * sizeof *qd);
    for (int k = 0; k < m->n; k++) {
        q[m->act[k]] = x[k];
        qd[m->act[k]] = x[m->n + k];
    }
}

/* Shapes of the wave integral: the x row of the column (phi1, 1, z above the tip: Q7, Q9,
 * Q11) and the levers above the two output sections. */
static void wave_shapes(double z_msl, void *ctx, double *psi)
{
    const struct owt_model *m = ctx;
    /* phi1 without its derivatives (tower_phi computes those too) */
    double h = (z_msl - m->p.z_flex_base_m) / m->L_flex_m;
    h = h < 0.0 ? 0.0 : (h > 1.0 ? 1.0 : h);
    psi[0] = owt_model_shape(m->p.tower_shape_coef, h, NULL, NULL);
    psi[1] = 1.0;
    psi[2] = z_msl - m->p.z_tip_m;
    psi[3] = z_msl > m->sec_z[0] ? z_msl - m->sec_z[0] : 0.0;
    psi[4] = z_msl > m->sec_z[1] ? z_msl - m->sec_z[1] : 0.0;
}

/* The wave loads depend on time only (undisturbed kinematics, the paper's absolute-velocity
 * Morison form): computed once per distinct stage time (RK4: t, t + h/2, t + h, and the
 * output) and kept in a 4-entry cache keyed by the exact time. */
int mdl_wave_loads(struct owt_model *m, double t, const struct wave_entry **out)
{
    for (int i = 0; i < 4; i++)
        if (m->wcache[i].valid && m->wcache[i].t_s == t) {
            *out = &m->wcache[i];
            return 0;
        }
    struct wave_entry *e = &m->wcache[m->wcache_next];
    m->wcache_next = (m->wcache_next + 1) & 3;
    e->valid = 0;
    m->cnt.wave_integrals++;
    const struct owt_wave *w = m->loads.wave;
    int rc;
    const int fixed = m->wnode_n && m->wnode_n == w->p.gauss_count &&
                      w->p.stretch == OWT_WAVE_MEAN && m->wnode_depth_m == w->p.depth_m;
    if (fixed && m->wnode_k_radpm > 0.0 && w->n == 1 && w->k_radpm[0] == m->wnode_k_radpm) {
        /* one component: the closed form over the nodes' sums (mdl_wave_nodes) */
        if ((rc = owt_wave_integrate_regular(w, t, m->loads.wave_diameter_m, m->wnode_P, 5, e->Q,
                                             &e->eta_m)))
            return rc;
    } else if (fixed) {
        /* the same sums with the shapes tabulated at the fixed nodes (mdl_wave_nodes) */
        if ((rc = owt_wave_integrate_fixed(w, t, m->loads.wave_diameter_m, m->wnode_psi, 5, e->Q,
                                           &e->eta_m)))
            return rc;
    } else {
        if ((rc = owt_wave_integrate(w, t, m->loads.wave_diameter_m, wave_shapes, m, 5, e->Q)))
            return rc;
        e->eta_m = owt_wave_elevation(w, t);
    }
    e->t_s = t;
    e->valid = 1;
    *out = e;
    return 0;
}

/* The shapes at the wave integral's fixed nodes, when it has them (owt_model_set_loads; a
 * wave of another depth, node count or stretching later falls back to the shape calls). */
void mdl_wave_nodes(struct owt_model *m)
{
    double z[OWT_WAVE_MAX_GAUSS];
    m->wnode_n = m->loads.wave ? owt_wave_fixed_nodes(m->loads.wave, z) : 0;
    m->wnode_depth_m = m->wnode_n ? m->loads.wave->p.depth_m : 0.0;
    for (size_t g = 0; g < m->wnode_n; g++)
        wave_shapes(z[g], m, &m->wnode_psi[g * 5]);
    const int reg = m->wnode_n && m->loads.wave->n == 1 &&
                    owt_wave_regular_moments(m->loads.wave, m->wnode_psi, 5, m->wnode_P) == 0;
    m->wnode_k_radpm = reg ? m->loads.wave->k_radpm[0] : 0.0;
}

/* Per-blade load sums of the last aero evaluation (see asum_n). */
static void aero_sums(struct owt_model *m)
{
    for (int j = 0; j < 3; j++) {
        double sn[4] = {0, 0, 0, 0}, st[4] = {0, 0, 0, 0};
        for (size_t e = 0; e < m->nel; e++) {
            const double we = m->w_el[e], bas[4] = {1.0, m->r_el[e], m->phif_el[e], m->phie_el[e]};
            const double fn = we * m->pn[j][e], ft = we * m->pt[j][e];
            for (int b = 0; b < 4; b++) {
                sn[b] += fn * bas[b];
                st[b] += ft * bas[b];
            }
        }
        memcpy(m->asum_n[j], sn, sizeof sn);
        memcpy(m->asum_t[j], st, sizeof st);
    }
}

/* Spread solve in use (see model_impl.h). */
static int aero_spread(const struct owt_model *m)
{
    return m->aero_per_step && !m->aero_exact && owt_aero_spread_steps(m->loads.aero) > 1;
}

enum { AERO_SOLVE, AERO_SPREAD };

/* Aero loads for the current state (fills m->pn/pt, m->aout): the whole rotor solved or
 * the spread solve (owt/aero.h). */
static int aero_eval(struct owt_model *m, double t, const double *q, const double *qd,
                     const double *psi, double w, int mode)
{
    struct owt_aero_in ai;
    memset(&ai, 0, sizeof ai);
    ai.t_s = t;
    for (int j = 0; j < 3; j++) {
        ai.azimuth_rad[j] = psi[j];
        ai.pitch_rad[j] = m->in.pitch_rad[j];
        for (size_t e = 0; e < m->nel; e++) {
            m->flapv[j][e] = m->phif_el[e] * qd[OWT_DOF_FLAP1 + j];
            m->edgev[j][e] = m->phie_el[e] * qd[OWT_DOF_EDGE1 + j];
            m->flapd[j][e] = m->phif_el[e] * q[OWT_DOF_FLAP1 + j];
            m->flaps[j][e] = m->phif_d1_el[e] * q[OWT_DOF_FLAP1 + j];
        }
        ai.flap_vel_mps[j] = m->flapv[j];
        ai.edge_vel_mps[j] = m->edgev[j];
        ai.flap_disp_m[j] = m->flapd[j]; /* used with aero.blade_deflection_geometry */
        ai.flap_slope_rad[j] = m->flaps[j];
    }
    ai.rotor_speed_radps = w;
    double hx = 0, hvx = 0, hvy = 0;
    for (int k = 0; k < NF; k++) {
        hx += m->ax_hub[k] * q[k];
        hvx += m->ax_hub[k] * qd[k];
        hvy += m->ay_hub[k] * qd[k];
    }
    ai.hub_disp_fa_m = hx;
    ai.hub_vel_fa_mps = hvx;
    ai.hub_vel_ss_mps = hvy;
    memset(&m->aout, 0, sizeof m->aout);
    for (int j = 0; j < 3; j++) {
        m->aout.pn_Npm[j] = m->pn[j];
        m->aout.pt_Npm[j] = m->pt[j];
    }
    int rc = mode == AERO_SPREAD
                 ? owt_aero_loads_spread(m->loads.aero, &ai, m->aero_phase++, &m->aout)
                 : owt_aero_loads(m->loads.aero, &ai, &m->aout);
    m->aero_valid = rc == 0;
    if (rc == 0)
        aero_sums(m);
    return rc;
}

/* The structural part of mdl_assemble: M (to the level with_M), C, K and the forces of rotation and
 * gravity into m->Mf, Cf, Kf, ff. It depends on the rotor state (psi1, w, wd) alone, so the
 * tabulated assembly keeps it from the last call at the same state (bits; RK4's stages 2 and
 * 3 share a time, and so do stage 4 and the outputs): Mf, Cf, Kf stay, ff is copied. */
static void assemble_struct(struct owt_model *m, const double psi[3], double w, double wd, int tab,
                            int with_M)
{
    const double key[3] = {psi[0], w, wd};
    /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bitwise on purpose (memo_hit) */
    if (tab && m->sasm_valid && m->sasm_M >= with_M && !memcmp(key, m->sasm_key, sizeof key)) {
        memcpy(m->ff, m->sasm_f, sizeof m->ff);
        return;
    }
    m->sasm_valid = 0;
    m->sasm_aero = 0;
    m->cnt.struct_assembles++;
    if (with_M == MDL_M_FULL)
        memcpy(m->Mf, m->Mc, sizeof m->Mf);
    else if (with_M == MDL_M_COUPLING) /* what schur_factor reads: tower rows, blade columns */
        for (int a = 6; a < m->n; a++)
            memcpy(&m->Mf[m->act[a] * NF], &m->Mc[m->act[a] * NF], 6 * sizeof *m->Mf);
    memcpy(m->Cf, m->C0, sizeof m->Cf);
    memcpy(m->Kf, m->K0, sizeof m->Kf);
    memset(m->ff, 0, sizeof m->ff);
    if (m->p.rna_rigid)
        for (int k = 0; k < NF; k++) /* the overhang's weight; the spin-up of the hub and
                                      * generator inertia reacting on the roll */
            m->ff[k] += m->f_grav0[k] + m->j_spin_extra_kgm2 * wd * m->sy[k];
    memcpy(m->asm_psi, psi, sizeof m->asm_psi);
    m->asm_w = w;
    m->asm_wd = wd;
    m->bcs_valid = !tab;
    if (m->p.rotor) {
        for (int j = 0; j < 3; j++) {
            if (tab) {
                mdl_tab_harmonics(psi[j], m->asm_T[j]);
                mdl_tab_blade(m, j, m->asm_T[j], w, wd, with_M == MDL_M_FULL ? m->Mf : NULL, m->Cf,
                              m->Kf, m->ff);
                if (with_M == MDL_M_COUPLING)
                    mdl_tab_blade_coupling(m, j, m->asm_T[j], m->Mf);
                continue;
            }
            mdl_blade_cols(m, j, psi[j], w, wd, &m->bcs[j]);
            mdl_blade_assemble(m, j, &m->bcs[j], w, m->Mf, m->Cf, m->Kf, m->ff);
        }
        mdl_rotor_assemble(m, w, wd, m->Cf, m->Kf, m->ff);
    }
    if (tab) {
        memcpy(m->sasm_key, key, sizeof key);
        memcpy(m->sasm_f, m->ff, sizeof m->ff);
        m->sasm_M = with_M;
        m->sasm_valid = 1;
    }
}

/* The tabulated blade entries in use (else the column pairs: reference mode, or no fit). */
static int tab_on(const struct owt_model *m)
{
    return m->tab.on && !m->reference;
}

/* Assemble full M, C, K, f (f: every force not proportional to q, qd: rotation, gravity,
 * external loads, soil). Also returns the rotor acceleration. */
int mdl_assemble(struct owt_model *m, double t, const double *x, int with_loads, double *wd_out)
{
    double *q = m->q_full, *qd = m->qd_full;
    expand(m, x, q, qd);
    double psi1, w;
    mdl_rotor_state(m, t, x, &psi1, &w);
    const int tab = m->tab.on && !m->reference, with_M = tab ? m->asm_M_level : MDL_M_FULL;
    double psi[3];
    for (int j = 0; j < 3; j++)
        psi[j] = psi1 + 2.0 * M_PI * j / 3.0;
    double wd = 0.0;
    int rc = 0;
    m->memo_valid = 0;
    m->aero_valid = 0;
    if (with_loads && m->loads.aero && m->p.rotor) {
        if (m->aero_per_step) {
            /* loads held from the last owt_model_update_aero() (first use: now) */
            if (!m->aero_held && (rc = owt_model_update_aero(m, t, x)))
                return rc;
            m->aero_valid = 1;
        } else if ((rc = aero_eval(m, t, q, qd, psi, w, AERO_SOLVE))) {
            return rc;
        }
    }
    if (m->p.rotor && m->p.rotor_speed_dof) {
        double ta = m->aero_valid ? m->aout.torque_Nm : 0.0;
        wd = (ta - m->in.gen_torque_Nm) / m->p.drivetrain_inertia_kgm2;
    }
    struct bcols *bcs = m->bcs;
    assemble_struct(m, psi, w, wd, tab, with_M);
    if (with_loads) {
        double *f = m->ff;
        if (m->in.hub_force_N[0] != 0.0 || m->in.hub_force_N[1] != 0.0) /* (none with the rotor) */
            for (int k = 0; k < NF; k++)
                f[k] += m->ax_hub[k] * m->in.hub_force_N[0] + m->ay_hub[k] * m->in.hub_force_N[1];
        if (m->p.damper) {
            /* the actuator force is added to the residual (owt_model_rhs), after the rest */
            for (int k = 0; k < 2; k++) {
                double s = q[OWT_DOF_DAMPER_X + k], ex = fabs(s) - m->p.damper_stroke_m;
                if (m->p.damper_stroke_m > 0 && ex > 0)
                    f[OWT_DOF_DAMPER_X + k] -= m->p.damper_stop_stiff_Npm * ex * (s > 0 ? 1 : -1);
            }
        }
        if (m->aero_valid) {
            /* Q_k = sum_e w_e (a_k f_k(r_e)) . (pn e_x + pt e_t) = (a_k . e_x) Sn[f_k] +
             * (a_k . e_t) St[f_k] with the per-blade sums of aero_sums() */
            if (tab && !m->sasm_aero) { /* the coefficients at this azimuth, kept with it */
                for (int j = 0; j < 3; j++)
                    mdl_tab_aero_coef(m, m->asm_T[j], m->sasm_cn[j], m->sasm_ct[j]);
                m->sasm_aero = 1;
            }
            for (int j = 0; j < 3; j++) {
                if (tab) {
                    mdl_tab_aero(m, j, m->sasm_cn[j], m->sasm_ct[j], f);
                    continue;
                }
                const struct bcols *bc = &bcs[j];
                const double *sn = m->asum_n[j], *st = m->asum_t[j];
                for (int k = 0; k < bc->n; k++) {
                    const int b = bc->bas[k];
                    f[bc->dof[k]] +=
                        mdl_dot3(bc->a[k], bc->nrm) * sn[b] + mdl_dot3(bc->a[k], bc->et) * st[b];
                }
            }
        }
        if (m->loads.wave) {
            const struct wave_entry *we;
            if ((rc = mdl_wave_loads(m, t, &we)))
                return rc;
            f[OWT_DOF_TWR_FA] += we->Q[0];
            f[OWT_DOF_PILE_X] += we->Q[1];
            f[OWT_DOF_PILE_RX] += we->Q[2];
        }
        if (m->loads.soil && !m->p.fixed_base) {
            double q4[4] = {q[8], q[9], q[10], q[11]}, v4[4] = {qd[8], qd[9], qd[10], qd[11]};
            owt_soil_genforce(m->loads.soil, q4, v4, m->loads.omega1_radps, m->last_soil);
            for (int k = 0; k < 4; k++)
                f[8 + k] += m->last_soil[k];
        }
    }
    if (wd_out)
        *wd_out = wd;
    return 0;
}

/* The blade columns of the last assemble (the outputs' blade moments use them). */
void mdl_last_bcs(struct owt_model *m)
{
    if (m->bcs_valid || !m->p.rotor)
        return;
    /* (bcs_valid is 0 after a tabulated assembly only: cos psi, sin psi are its harmonics') */
    for (int j = 0; j < 3; j++)
        mdl_blade_cols_cs(m, j, m->asm_T[j][1], m->asm_T[j][2], m->asm_w, m->asm_wd, &m->bcs[j]);
    m->bcs_valid = 1;
}

void owt_model_get_counts(const struct owt_model *m, struct owt_model_counts *c)
{
    *c = m->cnt;
}

void owt_model_set_reference(struct owt_model *m, int reference)
{
    m->reference = reference != 0;
    m->memo_valid = 0;
    m->sasm_valid = 0;
    m->chol_valid = 0;
}

/* Cholesky factor of the active system in place: A (n x n) SPD -> L (lower part). */
static inline int chol_factor_n(double *A, int n)
{
    for (int j = 0; j < n; j++) {
        double s = A[j * n + j];
        for (int k = 0; k < j; k++)
            s -= A[j * n + k] * A[j * n + k];
        if (!(s > 0.0))
            return OWT_E_LINALG;
        double l = sqrt(s);
        A[j * n + j] = l;
        for (int i = j + 1; i < n; i++) {
            double t = A[i * n + j];
            for (int k = 0; k < j; k++)
                t -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = t / l;
        }
    }
    return 0;
}

/* b -> A^-1 b with the factor L of chol_factor. */
static inline void chol_solve_n(const double *A, double *b, int n)
{
    for (int i = 0; i < n; i++) {
        double t = b[i];
        for (int k = 0; k < i; k++)
            t -= A[i * n + k] * b[k];
        b[i] = t / A[i * n + i];
    }
    for (int i = n; i-- > 0;) {
        double t = b[i];
        for (int k = i + 1; k < n; k++)
            t -= A[k * n + i] * b[k];
        b[i] = t / A[i * n + i];
    }
}

/* The Schur complement is 8 x 8 for the SPI model with the damper, 6 without, 4 or 2 on a
 * fixed base: with the size a constant the compiler unrolls the loops (the same operations in
 * the same order). */
static int chol_factor(double *A, int n)
{
    switch (n) {
    case 8:
        return chol_factor_n(A, 8);
    case 6:
        return chol_factor_n(A, 6);
    case 4:
        return chol_factor_n(A, 4);
    default:
        return chol_factor_n(A, n);
    }
}

static void chol_solve(const double *A, double *b, int n)
{
    switch (n) {
    case 8:
        chol_solve_n(A, b, 8);
        break;
    case 6:
        chol_solve_n(A, b, 6);
        break;
    case 4:
        chol_solve_n(A, b, 4);
        break;
    default:
        chol_solve_n(A, b, n);
    }
}

/* The block solve (model_impl.h schur_on): the blades are the active coordinates 0..5, the
 * tower, pile and damper the n - 6 after them. With D the blades' constant diagonal block and
 * B = M_tb the coupling at this azimuth: S = M_tt - B D^-1 B^T factored (chol_L, n - 6 rows),
 * BD = B D^-1 kept for the solves at the same azimuth. */
/* S = M_tt - B D^-1 B^T from the assembled M and schur_BD, both triangles ([a * nt + b]). */
void mdl_schur_direct(const struct owt_model *m, const double *M, double *S)
{
    const int nt = m->n - 6;
    for (int a = 0; a < nt; a++) {
        const int i = m->act[6 + a];
        for (int b = 0; b <= a; b++) {
            const int k = m->act[6 + b];
            double s = M[i * NF + k];
            for (int d = 0; d < 6; d++)
                s -= m->schur_BD[a][d] * M[k * NF + d];
            S[a * nt + b] = s;
            S[b * nt + a] = s;
        }
    }
}

static int schur_factor(struct owt_model *m)
{
    const int nt = m->n - 6;
    const double *M = m->Mf;
    for (int a = 0; a < nt; a++) {
        const int i = m->act[6 + a];
        for (int d = 0; d < 6; d++)
            m->schur_BD[a][d] = M[i * NF + d] * m->Dinv[d];
    }
    if (m->schur_harm) {
        /* S at the first blade's azimuth from its harmonics (cos 3psi, sin 3psi from the
         * assembly's cos psi, sin psi, cos 2psi, sin 2psi); its lower triangle, all that
         * chol_factor reads */
        const double *T = m->asm_T[0];
        const double c3 = T[3] * T[1] - T[4] * T[2], s3 = T[4] * T[1] + T[3] * T[2];
        for (int a = 0; a < nt; a++)
            for (int b = 0; b <= a; b++) {
                const int e = a * nt + b;
                m->chol_L[a * nt + b] =
                    m->schur_S[0][e] + m->schur_S[1][e] * c3 + m->schur_S[2][e] * s3;
            }
        return chol_factor(m->chol_L, nt);
    }
    mdl_schur_direct(m, M, m->chol_L);
    return chol_factor(m->chol_L, nt);
}

/* b -> M^-1 b with the factor of schur_factor: y_t = b_t - BD b_b, S q_t = y_t,
 * q_b = D^-1 b_b - BD^T q_t */
static inline void schur_solve_n(const struct owt_model *m, double *b, int nt)
{
    double *bt = b + 6;
    for (int a = 0; a < nt; a++) {
        double y = bt[a];
        for (int d = 0; d < 6; d++)
            y -= m->schur_BD[a][d] * b[d];
        bt[a] = y;
    }
    chol_solve(m->chol_L, bt, nt);
    for (int d = 0; d < 6; d++) {
        double y = b[d] * m->Dinv[d];
        for (int a = 0; a < nt; a++)
            y -= m->schur_BD[a][d] * bt[a];
        b[d] = y;
    }
}

static void schur_solve(const struct owt_model *m, double *b)
{
    if (m->n - 6 == 8)
        schur_solve_n(m, b, 8); /* SPI and the damper: unrolled, as chol_solve */
    else
        schur_solve_n(m, b, m->n - 6);
}

/* The memos compare bit patterns on purpose (memcmp, not ==): equal bits give equal results,
 * whereas == would take -0.0 for 0.0. clang-tidy's bugprone-suspicious-memory-comparison is
 * silenced on those lines for that reason; struct owt_model_in holds doubles only, so it has
 * no padding bytes to compare: */
_Static_assert(sizeof(struct owt_model_in) == 8 * sizeof(double),
               "struct owt_model_in has padding: compare its fields, not its bytes");

enum { MEMO_MISS, MEMO_HIT, MEMO_FORCE };

/* The RHS is a pure function of (t, x, inputs, held loads): ERKStep's initial setup after
 * each ReInit and the step's first stage ask for the same (t_n, x_n), and so does the output
 * at the end of a step (then the next step's first stage, when the inputs do not change).
 * The generator torque enters only with the rotor-speed DOF. When only the damper's actuator
 * force changed (a controller's command between the output and the next step) the memo's
 * residual without that force and the factor at its azimuth give the new RHS bit for bit
 * (MEMO_FORCE). */
static int memo_hit(const struct owt_model *m, double t_s, const double *x)
{
    if (!m->memo_valid || m->memo_t != t_s || m->memo_gen != m->aero_gen)
        return MEMO_MISS;
    if (memcmp(m->memo_x, x, m->nx * sizeof *x))
        return MEMO_MISS;
    struct owt_model_in a = m->memo_in, b = m->in;
    if (!(m->p.rotor && m->p.rotor_speed_dof))
        a.gen_torque_Nm = b.gen_torque_Nm = 0.0;
    /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bitwise on purpose, see above */
    if (!memcmp(&a, &b, sizeof a))
        return MEMO_HIT;
    if (m->reference || !m->p.damper)
        return MEMO_MISS;
    memcpy(a.damper_force_N, b.damper_force_N, sizeof a.damper_force_N);
    /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bitwise on purpose, see above */
    return !memcmp(&a, &b, sizeof a) ? MEMO_FORCE : MEMO_MISS;
}

static int rhs_solve(struct owt_model *m, double t_s, const double *x, double *xdot, double wd);

int owt_model_rhs(struct owt_model *m, double t_s, const double *x, double *xdot)
{
    m->cnt.rhs_calls++;
    const int memo = memo_hit(m, t_s, x);
    if (memo == MEMO_HIT) {
        memcpy(xdot, m->memo_xdot, m->nx * sizeof *xdot);
        return 0;
    }
    if (memo == MEMO_FORCE) {
        memcpy(m->ba, m->memo_r0, (size_t)m->n * sizeof *m->ba);
        m->memo_valid = 0;
        return rhs_solve(m, t_s, x, xdot, m->memo_wd);
    }
    double psi1, w;
    mdl_rotor_state(m, t_s, x, &psi1, &w);
    /* M is a function of the azimuth alone: its factor is reused at the same azimuth (bits),
     * and then the tables need not form M at all */
    uint64_t psi_bits, chol_bits;
    memcpy(&psi_bits, &psi1, sizeof psi_bits);
    memcpy(&chol_bits, &m->chol_psi1, sizeof chol_bits);
    const int refactor = !m->chol_valid || psi_bits != chol_bits;
    double wd;
    const int schur = m->schur_on && !m->reference;
    m->asm_M_level = !refactor ? MDL_M_NONE : schur && m->schur_harm ? MDL_M_COUPLING : MDL_M_FULL;
    int rc = mdl_assemble(m, t_s, x, 1, &wd);
    m->asm_M_level = MDL_M_FULL;
    if (rc)
        return rc;
    const int n = m->n;
    const double *q = m->q_full, *qd = m->qd_full;
    /* active rows and columns only (inactive q, qd are zero); with the tables only the
     * entries of C and K that can be non-zero (mdl_tab_pattern: the others add exact zeros) */
    const int sparse = m->rpat_on && (tab_on(m) || !m->p.rotor);
    for (int a = 0; a < n; a++) {
        const int i = m->act[a];
        const double *Ci = &m->Cf[i * NF], *Ki = &m->Kf[i * NF];
        double r = m->ff[i];
        if (sparse) {
            for (int p = m->rpat_start[a]; p < m->rpat_start[a + 1]; p++) {
                const int k = m->rpat_col[p];
                r -= Ci[k] * qd[k] + Ki[k] * q[k];
            }
        } else {
            for (int b = 0; b < n; b++) {
                const int k = m->act[b];
                r -= Ci[k] * qd[k] + Ki[k] * q[k];
            }
        }
        m->ba[a] = r;
        if (refactor && !schur)
            for (int b = 0; b < n; b++)
                m->chol_L[a * n + b] = m->Mf[i * NF + m->act[b]];
    }
    if (refactor) {
        m->cnt.factors++;
        m->chol_valid = 0;
        if ((rc = schur ? schur_factor(m) : chol_factor(m->chol_L, n)))
            return rc;
        m->chol_valid = 1;
        m->chol_psi1 = psi1;
    }
    memcpy(m->memo_r0, m->ba, (size_t)n * sizeof *m->ba);
    return rhs_solve(m, t_s, x, xdot, wd);
}

/* The actuator force into the residual m->ba (memo_r0 without it), the solve with the factor
 * at this azimuth, xdot, and the memo. */
static int rhs_solve(struct owt_model *m, double t_s, const double *x, double *xdot, double wd)
{
    const int n = m->n, schur = m->schur_on && !m->reference;
    if (m->p.damper) {
        m->ba[m->pos[OWT_DOF_DAMPER_X]] += m->in.damper_force_N[0];
        m->ba[m->pos[OWT_DOF_DAMPER_Y]] += m->in.damper_force_N[1];
    }
    if (schur)
        schur_solve(m, m->ba);
    else
        chol_solve(m->chol_L, m->ba, n);
    memset(m->qdd_full, 0, sizeof m->qdd_full);
    for (int a = 0; a < n; a++) {
        xdot[a] = x[n + a];
        xdot[n + a] = m->ba[a];
        m->qdd_full[m->act[a]] = m->ba[a];
        if (!isfinite(m->ba[a]))
            return OWT_E_RANGE;
    }
    if (m->p.rotor && m->p.rotor_speed_dof) {
        xdot[2 * n] = x[2 * n + 1];
        xdot[2 * n + 1] = wd;
    }
    m->memo_valid = 1;
    m->memo_wd = wd;
    m->memo_t = t_s;
    m->memo_gen = m->aero_gen;
    m->memo_in = m->in;
    memcpy(m->memo_x, x, m->nx * sizeof *x);
    memcpy(m->memo_xdot, xdot, m->nx * sizeof *xdot);
    return 0;
}

int owt_model_update_aero(struct owt_model *m, double t_s, const double *x)
{
    if (!m->loads.aero || !m->p.rotor)
        return 0;
    if (m->aero_held && m->hold_t == t_s && !memcmp(m->hold_x, x, m->nx * sizeof *x)) {
        /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bitwise on purpose, as above */
        if (!memcmp(m->hold_pitch, m->in.pitch_rad, sizeof m->hold_pitch))
            return 0;
    }
    double q[NF], qd[NF], psi1, w, psi[3];
    expand(m, x, q, qd);
    mdl_rotor_state(m, t_s, x, &psi1, &w);
    for (int j = 0; j < 3; j++)
        psi[j] = psi1 + 2.0 * M_PI * j / 3.0;
    m->aero_held = 0;
    m->aero_gen++;
    int rc = aero_eval(m, t_s, q, qd, psi, w, aero_spread(m) ? AERO_SPREAD : AERO_SOLVE);
    if (rc)
        return rc;
    m->aero_held = 1;
    m->hold_t = t_s;
    memcpy(m->hold_x, x, m->nx * sizeof *x);
    memcpy(m->hold_pitch, m->in.pitch_rad, sizeof m->hold_pitch);
    return 0;
}

void owt_model_set_aero_per_step(struct owt_model *m, int per_step)
{
    m->aero_per_step = per_step ? 1 : 0;
    m->aero_held = 0;
    m->aero_gen++;
    m->aero_phase = 0;
}

int owt_model_aero_per_step(const struct owt_model *m)
{
    return m->aero_per_step;
}

void owt_model_set_aero_exact(struct owt_model *m, int exact)
{
    if (m->loads.aero)
        owt_aero_set_exact(m->loads.aero, exact);
    m->aero_exact = exact != 0;
    m->aero_held = 0;
    m->aero_gen++; /* the memo and the held loads are of the other mode */
}

int owt_model_matrices(struct owt_model *m, double t_s, const double *x, double *M, double *C,
                       double *K, double *f)
{
    int rc = mdl_assemble(m, t_s, x, 0, NULL);
    if (rc)
        return rc;
    if (M)
        memcpy(M, m->Mf, sizeof m->Mf);
    if (C)
        memcpy(C, m->Cf, sizeof m->Cf);
    if (K)
        memcpy(K, m->Kf, sizeof m->Kf);
    if (f)
        memcpy(f, m->ff, sizeof m->ff);
    return 0;
}

double owt_model_energy_J(struct owt_model *m, double t_s, const double *x)
{
    if (mdl_assemble(m, t_s, x, 0, NULL))
        return NAN;
    const double *q = m->q_full, *qd = m->qd_full;
    double e = 0;
    for (int i = 0; i < NF; i++) {
        for (int k = 0; k < NF; k++)
            e += 0.5 * (qd[i] * m->Mf[i * NF + k] * qd[k] + q[i] * m->Kf[i * NF + k] * q[k]);
        e -= m->ff[i] * q[i];
    }
    return e;
}
