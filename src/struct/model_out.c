/* model_out.c: outputs of the structural model (model.c): section and blade-root moments,
 * struct owt_sim_out, initial conditions and the static solve. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model_impl.h"
#include "owt/cfg.h"
#include "owt/soil.h"
#include "owt/wave.h"

/* Inertial + gravity + aero moment vectors of blade j about the two section points
 * (0, 0, zs), with the blade columns of the last RHS (m->bcs: same t, x). The span sums
 * S0 = int m a, S1 = int m a r do not depend on the section. */
static void blade_moment(struct owt_model *m, int j, double Mv[2][3])
{
    const struct bcols *bc = &m->bcs[j];
    const double *q = m->q_full, *qd = m->qd_full, *qdd = m->qdd_full;
    double S0[3] = {0}, S1[3] = {0};
    for (int k = 0; k < bc->n; k++) {
        const int dk = bc->dof[k], fk = bc->bas[k];
        for (int c = 0; c < 3; c++) {
            /* a column that does not turn adds only its a qdd (its other terms are zeros) */
            double v = k < bc->n_const
                           ? bc->a[k][c] * qdd[dk]
                           : bc->a[k][c] * qdd[dk] + (bc->ad[k][c] + bc->b[k][c]) * qd[dk] +
                                 bc->bd[k][c] * q[dk];
            S0[c] += v * m->I[fk][0];
            S1[c] += v * m->I[fk][1];
        }
    }
    for (int c = 0; c < 3; c++) {
        S0[c] += bc->cd[c] * m->I[1][0];
        S1[c] += bc->cd[c] * m->I[1][1];
    }
    /* gravity: -g e_z per mass */
    S0[2] += m->p.g_mps2 * m->I[0][0];
    S1[2] += m->p.g_mps2 * m->I[0][1];
    const double ez[3] = {0, 0, 1};
    double t1[3], t2[3], m1[3] = {0, 0, 0}, m2[3] = {0, 0, 0};
    mdl_cross3(ez, S0, t1);
    mdl_cross3(bc->er, S1, t2);
    if (m->aero_valid) {
        /* sum_e (r_e e_r + H e_z) x F_e with F_e = w_e (pn e_x + pt e_t):
         * e_r x (Sn[r] e_x + St[r] e_t) + H e_z x (Sn[1] e_x + St[1] e_t) */
        const double *sn = m->asum_n[j], *st = m->asum_t[j];
        double Fr[3], F1[3];
        for (int c = 0; c < 3; c++) {
            Fr[c] = st[1] * bc->et[c] + sn[1] * bc->nrm[c];
            F1[c] = st[0] * bc->et[c] + sn[0] * bc->nrm[c];
        }
        mdl_cross3(bc->er, Fr, m1);
        mdl_cross3(ez, F1, m2);
    }
    /* with the rigid RNA the rotor apex sits hub_dx_m along x: (dx e_x) x (F - S0) */
    double t3[3] = {0, 0, 0};
    if (m->p.rna_rigid && m->hub_dx_m != 0.0) {
        const double ex[3] = {1, 0, 0};
        double F1[3] = {0, 0, 0}, D[3];
        if (m->aero_valid) {
            const double *sn = m->asum_n[j], *st = m->asum_t[j];
            for (int c = 0; c < 3; c++)
                F1[c] = st[0] * bc->et[c] + sn[0] * bc->nrm[c];
        }
        for (int c = 0; c < 3; c++)
            D[c] = m->hub_dx_m * (F1[c] - S0[c]);
        mdl_cross3(ex, D, t3);
    }
    for (int s = 0; s < 2; s++) {
        const double H = m->p.z_hub_m - m->sec_z[s];
        for (int c = 0; c < 3; c++)
            Mv[s][c] += m1[c] + H * m2[c] - (H * t1[c] + t2[c]) + t3[c];
    }
}

int owt_model_output(struct owt_model *m, double t_s, const double *x, struct owt_sim_out *y)
{
    /* the quantities of the RHS at (t, x): from the memo when the last RHS was there */
    double xd[OWT_MODEL_MAX_X];
    int rc = owt_model_rhs(m, t_s, x, xd);
    if (rc)
        return rc;
    const double *q = m->q_full, *qd = m->qd_full, *qdd = m->qdd_full;
    double psi1, w;
    mdl_rotor_state(m, t_s, x, &psi1, &w);
    y->t_s = t_s;
    double ux = 0, uy = 0, vx = 0, vy = 0, axv = 0, ayv = 0;
    for (int k = 0; k < NF; k++) {
        ux += m->ax_hub[k] * q[k];
        uy += m->ay_hub[k] * q[k];
        vx += m->ax_hub[k] * qd[k];
        vy += m->ay_hub[k] * qd[k];
        axv += m->ax_hub[k] * qdd[k];
        ayv += m->ay_hub[k] * qdd[k];
    }
    y->nacelle_disp_fa_m = ux;
    y->nacelle_disp_ss_m = uy;
    y->nacelle_vel_fa_mps = vx;
    y->nacelle_vel_ss_mps = vy;
    y->nacelle_accel_fa_mps2 = axv;
    y->nacelle_accel_ss_mps2 = ayv;
    y->rotor_speed_radps = w;
    y->rotor_azimuth_rad = fmod(psi1, 2.0 * M_PI);
    if (y->rotor_azimuth_rad < 0)
        y->rotor_azimuth_rad += 2.0 * M_PI;
    /* force summation above each section */
    double wave_m[2] = {0, 0};
    y->wave_elev_m = 0;
    if (m->loads.wave) {
        const struct wave_entry *we;
        if ((rc = mdl_wave_loads(m, t_s, &we)))
            return rc;
        wave_m[0] = we->Q[3];
        wave_m[1] = we->Q[4];
        y->wave_elev_m = we->eta_m;
    }
    double mfa[2], mss[2], Mv[2][3] = {{0, 0, 0}, {0, 0, 0}};
    mdl_last_bcs(m);
    if (m->p.rotor)
        for (int j = 0; j < 3; j++)
            blade_moment(m, j, Mv);
    for (int s = 0; s < 2; s++) {
        const double zs = m->sec_z[s];
        double fa = 0, ss = 0;
        for (int k = 0; k < NF; k++) {
            fa -= m->SX[s][k] * qdd[k];
            ss -= m->SY[s][k] * qdd[k];
            if (m->p.p_delta) {
                fa += m->p.g_mps2 * m->PX[s][k] * q[k];
                ss += m->p.g_mps2 * m->PY[s][k] * q[k];
            }
        }
        fa += m->in.hub_force_N[0] * (m->p.z_hub_m - zs) + wave_m[s];
        ss += m->in.hub_force_N[1] * (m->p.z_hub_m - zs);
        fa += Mv[s][1];
        ss -= Mv[s][0];
        if (m->p.rna_rigid) {
            double wd = 0.0;
            if (m->p.rotor && m->p.rotor_speed_dof)
                wd = xd[2 * m->n + 1];
            fa += m->sec_M0[s][0];
            ss += m->sec_M0[s][1] + m->j_spin_extra_kgm2 * wd;
        }
        mfa[s] = fa;
        mss[s] = ss;
    }
    y->tower_base_moment_fa_Nm = mfa[0];
    y->tower_base_moment_ss_Nm = mss[0];
    y->mudline_moment_fa_Nm = mfa[1];
    y->mudline_moment_ss_Nm = mss[1];
    y->soil_reaction_mudline_N[0] = m->loads.soil && !m->p.fixed_base ? m->last_soil[0] : 0.0;
    y->soil_reaction_mudline_N[1] = m->loads.soil && !m->p.fixed_base ? m->last_soil[1] : 0.0;
    if (m->p.damper) {
        for (int k = 0; k < 2; k++) {
            y->damper_stroke_m[k] = q[OWT_DOF_DAMPER_X + k];
            y->damper_vel_mps[k] = qd[OWT_DOF_DAMPER_X + k];
            y->damper_force_N[k] = m->in.damper_force_N[k];
        }
    }
    if (m->aero_valid) {
        y->rotor_thrust_N = m->aout.thrust_N;
        y->rotor_torque_Nm = m->aout.torque_Nm;
        y->rotor_power_W = m->aout.power_W;
        y->hub_wind_mps = m->aout.hub_wind_mps;
        /* blade-root moments of the aerodynamic loads (the blade's weight and inertia not
         * included): out of plane from pn, in plane from pt, arm from the blade root */
        for (int j = 0; j < 3; j++) {
            double moop = 0, mip = 0;
            for (size_t e = 0; e < m->nel; e++) {
                const double arm = m->arm_el[e];
                moop += m->pn[j][e] * arm;
                mip += m->pt[j][e] * arm;
            }
            y->blade_root_moop_Nm[j] = moop;
            y->blade_root_mip_Nm[j] = mip;
        }
    }
    for (int i = 0; i < 12; i++) {
        y->q[i] = q[i];
        y->qd[i] = qd[i];
    }
    return 0;
}

/* ---- initial conditions ------------------------------------------------------------------ */

int owt_model_initial_from_cfg(const struct owt_model *m, const struct owt_cfg_node *node,
                               double *x, int *start_static, struct owt_diag *d)
{
    *start_static = 0;
    if (!node)
        return 0;
    if (owt_cfg_kind(node) != OWT_CFG_MAP)
        return owt_cfg_error(node, d, "simulation.initial must be a mapping");
    static const char *const starts[] = {"rest", "static", NULL};
    int st = 0, rc;
    if ((rc = owt_cfg_get_enum(node, "start", OWT_CFG_OPTIONAL, 0, starts, &st, d)) < 0)
        return rc;
    *start_static = st == 1;
    const size_t nk = owt_cfg_len(node);
    for (size_t i = 0; i < nk; i++) {
        const char *key = owt_cfg_key_at(node, i);
        if (!key || !strcmp(key, "start"))
            continue;
        int found = -1, rate = 0;
        for (int k = 0; k < NF && found < 0; k++) {
            const char *nm = owt_model_dof_name(k);
            const size_t ln = strlen(nm);
            if (strncmp(key, nm, ln) != 0)
                continue;
            const int rot = k == OWT_DOF_PILE_RX || k == OWT_DOF_PILE_RY;
            const char *suf = key + ln;
            if (!strcmp(suf, rot ? "_rad" : "_m"))
                found = k, rate = 0;
            else if (!strcmp(suf, rot ? "_radps" : "_mps"))
                found = k, rate = 1;
        }
        const struct owt_cfg_node *v = owt_cfg_item(node, i);
        if (found < 0)
            return owt_cfg_error(
                v, d,
                "initial: '%s' is not a coordinate with its unit "
                "(q1_edge1_m .. q12_pile_rot_y_rad, damper_x_m; rates _mps / _radps)",
                key);
        double val;
        if ((rc = owt_cfg_get_double(node, key, OWT_CFG_REQUIRED, 0, -1e3, 1e3, &val, d)) < 0)
            return rc;
        if (m->pos[found] < 0) {
            if (val == 0.0)
                continue; /* e.g. a pile coordinate of the file under --fixed-base */
            return owt_cfg_error(v, d, "initial: coordinate '%s' is not active in this model", key);
        }
        x[(rate ? m->n : 0) + m->pos[found]] += val;
    }
    return 0;
}

/* Solve A y = b in place (n x n, partial pivoting); OWT_E_LINALG when singular. */
static int lu_solve(double *A, double *b, int n)
{
    for (int c = 0; c < n; c++) {
        int pr = c;
        for (int r = c + 1; r < n; r++)
            if (fabs(A[r * n + c]) > fabs(A[pr * n + c]))
                pr = r;
        if (!(fabs(A[pr * n + c]) > 0.0))
            return OWT_E_LINALG;
        if (pr != c) {
            for (int k = 0; k < n; k++) {
                double t = A[c * n + k];
                A[c * n + k] = A[pr * n + k];
                A[pr * n + k] = t;
            }
            double t = b[c];
            b[c] = b[pr];
            b[pr] = t;
        }
        for (int r = c + 1; r < n; r++) {
            const double f = A[r * n + c] / A[c * n + c];
            for (int k = c; k < n; k++)
                A[r * n + k] -= f * A[c * n + k];
            b[r] -= f * b[c];
        }
    }
    for (int r = n; r-- > 0;) {
        double t = b[r];
        for (int k = r + 1; k < n; k++)
            t -= A[r * n + k] * b[k];
        b[r] = t / A[r * n + r];
    }
    return 0;
}

/* qdd of the active coordinates at (t, x) */
static int static_residual(struct owt_model *m, double t, const double *x, double *g)
{
    double xd[OWT_MODEL_MAX_X];
    int rc;
    if (m->aero_per_step && (rc = owt_model_update_aero(m, t, x)))
        return rc;
    if ((rc = owt_model_rhs(m, t, x, xd)))
        return rc;
    memcpy(g, xd + m->n, (size_t)m->n * sizeof *g);
    return 0;
}

int owt_model_static_solve(struct owt_model *m, double t_s, double *x)
{
    const int n = m->n;
    double g[NF], gp[NF], gm[NF], J[NF * NF], xp[OWT_MODEL_MAX_X];
    int rc = 0, conv = 0;
    for (int k = 0; k < n; k++)
        x[n + k] = 0.0;
    if (m->loads.aero)
        owt_model_set_aero_exact(m, 1);
    for (int it = 0; it < 40 && !rc && !conv; it++) {
        if ((rc = static_residual(m, t_s, x, g)))
            break;
        memcpy(xp, x, m->nx * sizeof *xp);
        for (int k = 0; k < n && !rc; k++) {
            /* rotations are ~1e-3 of the translations */
            const int full = m->act[k];
            const double sc = (full == OWT_DOF_PILE_RX || full == OWT_DOF_PILE_RY) ? 1e-3 : 1.0;
            const double h = 1e-6 * (sc + fabs(x[k]));
            xp[k] = x[k] + h;
            if ((rc = static_residual(m, t_s, xp, gp)))
                break;
            xp[k] = x[k] - h;
            if ((rc = static_residual(m, t_s, xp, gm)))
                break;
            xp[k] = x[k];
            for (int i = 0; i < n; i++)
                J[i * n + k] = (gp[i] - gm[i]) / (2.0 * h);
        }
        if (rc)
            break;
        for (int i = 0; i < n; i++)
            g[i] = -g[i];
        if ((rc = lu_solve(J, g, n)))
            break;
        double dmax = 0.0, qmax = 0.0;
        for (int k = 0; k < n; k++) {
            const int full = m->act[k];
            const double sc = (full == OWT_DOF_PILE_RX || full == OWT_DOF_PILE_RY) ? 1e3 : 1.0;
            x[k] += g[k];
            dmax = fmax(dmax, fabs(g[k]) * sc);
            qmax = fmax(qmax, fabs(x[k]) * sc);
        }
        conv = dmax <= 1e-12 * (1.0 + qmax);
    }
    if (m->loads.aero)
        owt_model_set_aero_exact(m, 0);
    m->memo_valid = 0;
    if (rc)
        return rc;
    return conv ? 0 : OWT_E_SOLVER_CONV;
}

int owt_model_rotor_inertial_moment(struct owt_model *m, double t_s, const double *x,
                                    double moment_Nm[3])
{
    moment_Nm[0] = moment_Nm[1] = moment_Nm[2] = 0.0;
    if (!m->p.rotor)
        return 0;
    int rc = mdl_assemble(m, t_s, x, 0, NULL);
    if (rc)
        return rc;
    mdl_last_bcs(m);
    const double *q = m->q_full, *qd = m->qd_full;
    const double dx = m->p.rna_rigid ? m->hub_dx_m : 0.0;
    const double ph[3] = {dx, 0.0, m->p.z_hub_m - m->p.z_tower_top_m};
    for (int j = 0; j < 3; j++) {
        const struct bcols *bc = &m->bcs[j];
        double S0[3] = {0, 0, 0}, S1[3] = {0, 0, 0}, t0[3], t1[3];
        for (int k = 0; k < bc->n; k++) {
            const int dk = bc->dof[k], fk = bc->bas[k];
            for (int c = 0; c < 3; c++) {
                const double v = (bc->ad[k][c] + bc->b[k][c]) * qd[dk] + bc->bd[k][c] * q[dk];
                S0[c] += v * m->I[fk][0];
                S1[c] += v * m->I[fk][1];
            }
        }
        for (int c = 0; c < 3; c++) {
            S0[c] += bc->cd[c] * m->I[1][0];
            S1[c] += bc->cd[c] * m->I[1][1];
        }
        mdl_cross3(ph, S0, t0);
        mdl_cross3(bc->er, S1, t1);
        for (int c = 0; c < 3; c++)
            moment_Nm[c] -= t0[c] + t1[c];
    }
    return 0;
}
