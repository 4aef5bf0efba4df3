/* model_kin.c: kinematics of the structural model (model.c): the column's rows of A, the
 * blades' span integrals and A columns, and the blades' part of M, C, K. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model_impl.h"
#include "owt/cfg.h"
#include "owt/soil.h"
#include "owt/wave.h"

/* ---- column kinematics ------------------------------------------------------------------- */

double mdl_tower_phi(const struct owt_model *m, double z, double *dz1, double *dz2)
{
    const double L = m->L_flex_m;
    if (z <= m->p.z_flex_base_m) {
        if (dz1)
            *dz1 = 0;
        if (dz2)
            *dz2 = 0;
        return 0.0;
    }
    double h = (z - m->p.z_flex_base_m) / L, d1, d2;
    if (h > 1.0)
        h = 1.0;
    double v = owt_model_shape(m->p.tower_shape_coef, h, &d1, &d2);
    if (dz1)
        *dz1 = d1 / L;
    if (dz2)
        *dz2 = d2 / (L * L);
    return v;
}

/* x and y velocity rows of a column point at height z (pile + tower shape). */
void mdl_col_rows(const struct owt_model *m, double z, double *ax, double *ay)
{
    memset(ax, 0, NF * sizeof *ax);
    memset(ay, 0, NF * sizeof *ay);
    const double phi = mdl_tower_phi(m, z, NULL, NULL), zt = z - m->p.z_tip_m;
    ax[OWT_DOF_TWR_FA] = phi;
    ax[OWT_DOF_PILE_X] = 1.0;
    ax[OWT_DOF_PILE_RX] = zt;
    ay[OWT_DOF_TWR_SS] = phi;
    ay[OWT_DOF_PILE_Y] = 1.0;
    ay[OWT_DOF_PILE_RY] = -zt;
}

void mdl_add_outer(double *M, const double *a, const double *b, double s)
{
    for (int i = 0; i < NF; i++) {
        if (a[i] == 0.0)
            continue;
        for (int k = 0; k < NF; k++)
            M[i * NF + k] += s * a[i] * b[k];
    }
}

/* steel (gravity) and total (inertia) mass per length of segment at fraction u, height z */
void mdl_seg_mass(const struct owt_model *m, const struct owt_model_seg *s, double u, double z,
                  double *m_tot, double *m_grav)
{
    double ms = s->m0_kgpm + u * (s->m1_kgpm - s->m0_kgpm);
    double mw = 0, ma = 0;
    if (s->outer_diameter_m > 0 && z >= m->p.z_mudline_m) {
        double di = s->outer_diameter_m - 2.0 * s->wall_thickness_m;
        if (z <= m->p.flooded_to_m)
            mw = m->p.rho_water_kgpm3 * 0.25 * M_PI * di * di;
        if (z <= 0.0)
            ma = m->p.added_mass_coef * m->p.rho_water_kgpm3 * 0.25 * M_PI * s->outer_diameter_m *
                 s->outer_diameter_m;
    }
    *m_tot = ms + mw + ma;
    *m_grav = ms; /* interior water weight is carried by buoyancy: docs/model.md */
}

/* ---- blades ------------------------------------------------------------------------------ */

static double lin(const double *x, const double *y, size_t n, double xv, size_t i)
{
    (void)n;
    double t = (xv - x[i]) / (x[i + 1] - x[i]);
    return y[i] + t * (y[i + 1] - y[i]);
}

int mdl_blade_integrals(struct owt_model *m, struct owt_diag *d)
{
    const struct owt_model_params *p = &m->p;
    const size_t nb = p->n_blade;
    if (nb < 2)
        return owt_diag_set(d, OWT_E_CONFIG, "model", 0, "blade table needs >= 2 rows");
    const double *s = p->blade_span_m;
    const double L = s[nb - 1];
    m->L_blade_m = L;
    double gx[16], gw[16];
    int ng = p->gauss_per_blade_seg;
    mdl_gauss_legendre(ng, gx, gw);
    /* cumulative N_g(s_i) = int_{s_i}^L m, N_c(s_i) = int_{s_i}^L m r, exact for linear m */
    double Ng[OWT_MODEL_MAX_BLADE], Nc[OWT_MODEL_MAX_BLADE];
    Ng[nb - 1] = Nc[nb - 1] = 0;
    for (size_t i = nb - 1; i-- > 0;) {
        double a = s[i], b = s[i + 1], ig = 0, ic = 0;
        for (int k = 0; k < ng; k++) {
            double sv = 0.5 * (a + b) + 0.5 * (b - a) * gx[k], wv = 0.5 * (b - a) * gw[k];
            double mv = lin(s, p->blade_m_kgpm, nb, sv, i);
            ig += wv * mv;
            ic += wv * mv * (p->hub_radius_m + sv);
        }
        Ng[i] = Ng[i + 1] + ig;
        Nc[i] = Nc[i + 1] + ic;
    }
    memset(m->I, 0, sizeof m->I);
    m->kel_flap = m->kel_edge = m->kcf_flap = m->kcf_edge = m->kg_flap = m->kg_edge = 0;
    for (size_t i = 0; i + 1 < nb; i++) {
        double a = s[i], b = s[i + 1];
        if (!(b > a))
            return owt_diag_set(d, OWT_E_CONFIG, "model", 0, "blade span not increasing at row %zu",
                                i + 2);
        for (int k = 0; k < ng; k++) {
            double sv = 0.5 * (a + b) + 0.5 * (b - a) * gx[k], wv = 0.5 * (b - a) * gw[k];
            double mv = lin(s, p->blade_m_kgpm, nb, sv, i);
            double eif = lin(s, p->blade_ei_flap_Nm2, nb, sv, i);
            double eie = lin(s, p->blade_ei_edge_Nm2, nb, sv, i);
            double h = sv / L, f1, f2, e1, e2;
            double pf = owt_model_shape(p->flap_shape_coef, h, &f1, &f2);
            double pe = owt_model_shape(p->edge_shape_coef, h, &e1, &e2);
            f1 /= L, e1 /= L, f2 /= L * L, e2 /= L * L;
            double r = p->hub_radius_m + sv;
            double bas[4] = {1.0, r, pf, pe};
            for (int u = 0; u < 4; u++)
                for (int v = 0; v < 4; v++)
                    m->I[u][v] += wv * mv * bas[u] * bas[v];
            m->kel_flap += wv * eif * f2 * f2;
            m->kel_edge += wv * eie * e2 * e2;
            /* tension from s to the tip: the node value at b plus the part [sv, b] */
            double ig = 0, ic = 0;
            for (int j = 0; j < ng; j++) {
                double s2 = 0.5 * (sv + b) + 0.5 * (b - sv) * gx[j], w2 = 0.5 * (b - sv) * gw[j];
                double m2 = lin(s, p->blade_m_kgpm, nb, s2, i);
                ig += w2 * m2;
                ic += w2 * m2 * (p->hub_radius_m + s2);
            }
            double ngv = Ng[i + 1] + ig, ncv = Nc[i + 1] + ic;
            m->kcf_flap += wv * ncv * f1 * f1;
            m->kcf_edge += wv * ncv * e1 * e1;
            m->kg_flap += wv * ngv * f1 * f1;
            m->kg_edge += wv * ngv * e1 * e1;
        }
    }
    return 0;
}

/* One column as A + B cos(psi) + C sin(psi) with constant vectors: a, and from psi' = w
 * a' = w da/dpsi (= B, the kinematic rate), B' = w' da/dpsi + w^2 d2a/dpsi2. */
static void col_abc(struct bcols *bc, int k, int dof, int bas, const double *A, const double *B,
                    const double *C, double cp, double sp, double w, double wd)
{
    bc->dof[k] = dof;
    bc->bas[k] = bas;
    for (int i = 0; i < 3; i++) {
        const double d1 = -B[i] * sp + C[i] * cp, d2 = -B[i] * cp - C[i] * sp;
        bc->a[k][i] = A[i] + B[i] * cp + C[i] * sp;
        bc->ad[k][i] = bc->b[k][i] = w * d1;
        bc->bd[k][i] = wd * d1 + w * w * d2;
    }
}

/* The rigid RNA's rotor (docs/model.md 2a): shaft tilt t (nose up) and precone b (upwind).
 * Rotor axis n = (cos t, 0, -sin t), e_r = Rc cos psi + Rs sin psi, e_t = de_r/dpsi with
 * Rc = (sin t, 0, cos t), Rs = (0, -1, 0); the blade axis e_b = cos b e_r - sin b n, its
 * flap direction f = cos b n + sin b e_r, edge e_t. A blade point apex + r e_b moves with the
 * tower top, the pile, the slope (s_x e_y x (ph + r e_b), -s_y e_x x (ph + r e_b)), flap and
 * edge; its spin velocity is w r de_b/dpsi. */
static void blade_cols_rna(const struct owt_model *m, int j, double cp, double sp, double w,
                           double wd, struct bcols *bc)
{
    const double ct = m->cos_tilt, st = m->sin_tilt, cb = m->cos_cone, sb = m->sin_cone;
    const double ph = m->phi_tip, h = m->h_hub_m;
    const double s7 = m->sx[OWT_DOF_TWR_FA], s8 = m->sy[OWT_DOF_TWR_SS];
    const double dx = m->hub_dx_m, dz = m->hub_dz_m;
    const double N[3] = {ct, 0, -st}, Rc[3] = {st, 0, ct}, Rs[3] = {0, -1, 0}, Z[3] = {0, 0, 0};
    double Ab[3], Bb[3], Cb[3], Af[3], Bf[3], Cf[3], Bt[3], Ct[3];
    for (int i = 0; i < 3; i++) {
        Ab[i] = -sb * N[i], Bb[i] = cb * Rc[i], Cb[i] = cb * Rs[i];
        Af[i] = cb * N[i], Bf[i] = sb * Rc[i], Cf[i] = sb * Rs[i];
        Bt[i] = Rs[i], Ct[i] = -Rc[i];
    }
    /* e_y x v = (v_z, 0, -v_x), e_x x v = (0, -v_z, v_y) */
#define EYX(v, o) ((o)[0] = (v)[2], (o)[1] = 0.0, (o)[2] = -(v)[0])
#define EXX(v, o) ((o)[0] = 0.0, (o)[1] = -(v)[2], (o)[2] = (v)[1])
    double yA[3], yB[3], yC[3], xA[3], xB[3], xC[3];
    EYX(Ab, yA), EYX(Bb, yB), EYX(Cb, yC), EXX(Ab, xA), EXX(Bb, xB), EXX(Cb, xC);
#undef EYX
#undef EXX
    const double c0[3] = {ph + s7 * dz, 0, -s7 * dx}, c1[3] = {1, 0, 0}, c2[3] = {h, 0, -dx};
    const double c3[3] = {0, ph + s8 * dz, 0}, c4[3] = {0, 1, 0}, c5[3] = {0, -h, 0};
    col_abc(bc, 0, OWT_DOF_TWR_FA, 0, c0, Z, Z, cp, sp, w, wd);
    col_abc(bc, 1, OWT_DOF_PILE_X, 0, c1, Z, Z, cp, sp, w, wd);
    col_abc(bc, 2, OWT_DOF_PILE_RX, 0, c2, Z, Z, cp, sp, w, wd);
    col_abc(bc, 3, OWT_DOF_TWR_SS, 0, c3, Z, Z, cp, sp, w, wd);
    col_abc(bc, 4, OWT_DOF_PILE_Y, 0, c4, Z, Z, cp, sp, w, wd);
    col_abc(bc, 5, OWT_DOF_PILE_RY, 0, c5, Z, Z, cp, sp, w, wd);
    col_abc(bc, 6, OWT_DOF_FLAP1 + j, 2, Af, Bf, Cf, cp, sp, w, wd);
    col_abc(bc, 7, OWT_DOF_EDGE1 + j, 3, Z, Bt, Ct, cp, sp, w, wd);
    double sA[3], sB[3], sC[3];
    for (int i = 0; i < 3; i++)
        sA[i] = s7 * yA[i], sB[i] = s7 * yB[i], sC[i] = s7 * yC[i];
    col_abc(bc, 8, OWT_DOF_TWR_FA, 1, sA, sB, sC, cp, sp, w, wd);
    col_abc(bc, 9, OWT_DOF_PILE_RX, 1, yA, yB, yC, cp, sp, w, wd);
    for (int i = 0; i < 3; i++)
        sA[i] = -s8 * xA[i], sB[i] = -s8 * xB[i], sC[i] = -s8 * xC[i];
    col_abc(bc, 10, OWT_DOF_TWR_SS, 1, sA, sB, sC, cp, sp, w, wd);
    col_abc(bc, 11, OWT_DOF_PILE_RY, 1, xA, xB, xC, cp, sp, w, wd); /* s_y = -q12 */
    bc->n = NBC_RNA;
    bc->n_const = 6; /* the tower and pile columns (B = C = 0) */
    for (int i = 0; i < 3; i++) {
        const double d1 = -Bb[i] * sp + Cb[i] * cp, d2 = -Bb[i] * cp - Cb[i] * sp;
        bc->er[i] = Ab[i] + Bb[i] * cp + Cb[i] * sp;
        bc->et[i] = Bt[i] * cp + Ct[i] * sp;
        bc->nrm[i] = bc->a[6][i];
        bc->c[i] = w * d1;
        bc->cd[i] = wd * d1 + w * w * d2;
    }
}

void mdl_blade_cols(const struct owt_model *m, int j, double psi, double w, double wd,
                    struct bcols *bc)
{
    const double sp = sin(psi), cp = cos(psi);
    mdl_blade_cols_cs(m, j, cp, sp, w, wd, bc);
}

void mdl_blade_cols_cs(const struct owt_model *m, int j, double cp, double sp, double w, double wd,
                       struct bcols *bc)
{
    if (m->p.rna_rigid) { /* every field of bc is written */
        blade_cols_rna(m, j, cp, sp, w, wd, bc);
        return;
    }
    memset(bc, 0, sizeof *bc);
    const double h = m->h_hub_m, ph = m->phi_tip;
    double er[3] = {0, -sp, cp}, et[3] = {0, -cp, -sp};
    memcpy(bc->er, er, sizeof er);
    memcpy(bc->et, et, sizeof et);
    bc->nrm[0] = 1.0;
    const int dofs[NBC] = {OWT_DOF_TWR_FA, OWT_DOF_PILE_X,  OWT_DOF_PILE_RX,   OWT_DOF_TWR_SS,
                           OWT_DOF_PILE_Y, OWT_DOF_PILE_RY, OWT_DOF_FLAP1 + j, OWT_DOF_EDGE1 + j};
    memcpy(bc->dof, dofs, sizeof dofs);
    bc->n = NBC;
    bc->n_const = 7; /* all but the edge column (the memset's zeros) */
    bc->a[0][0] = ph;
    bc->a[1][0] = 1.0;
    bc->a[2][0] = h;
    bc->a[3][1] = ph;
    bc->a[4][1] = 1.0;
    bc->a[5][1] = -h;
    bc->a[6][0] = 1.0;
    bc->bas[6] = 2;
    bc->bas[7] = 3;
    for (int k = 0; k < 3; k++) {
        bc->a[7][k] = et[k];
        bc->ad[7][k] = -w * er[k];
        bc->b[7][k] = -w * er[k];
        bc->bd[7][k] = -wd * er[k] - w * w * et[k];
        bc->c[k] = w * et[k];
        bc->cd[k] = wd * et[k] - w * w * er[k];
    }
}

double mdl_dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

void mdl_cross3(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* Columns 0..6 of a blade's A are constant (tower, pile and flap: e_x or e_y times a
 * constant) and their dA/dt, B, dB/dt vanish; only the edge column 7 (e_t) turns with the
 * azimuth. So the (k, l < 7) block of M and the (7, 7) entry (e_t . e_t = 1) are constant
 * (added once into Mc), those blocks of C and K are zero, and per evaluation only the
 * pairs with k = 7 or l = 7 are formed. */
void mdl_blade_const(struct owt_model *m, double *M)
{
    struct bcols bc;
    for (int j = 0; j < 3; j++) {
        mdl_blade_cols(m, j, 0.0, 0.0, 0.0, &bc);
        for (int k = 0; k < NBC; k++)
            for (int l = 0; l < NBC; l++)
                if (m->p.rna_rigid ? (k < 6 && l < 6) : ((k < 7 && l < 7) || (k == 7 && l == 7)))
                    M[bc.dof[k] * NF + bc.dof[l]] +=
                        mdl_dot3(bc.a[k], bc.a[l]) * m->I[bc.bas[k]][bc.bas[l]];
    }
}

/* With the RNA rotation, columns 6 and 7 are the blade's own DOFs (flap, edge); every other
 * column (0..5 constant, 8..11 the roll of the blade with the tower-top slope and the pile
 * rotation, A + B cos psi + C sin psi) moves a tower or pile DOF. */
static int blade_col(int k)
{
    return k == 6 || k == 7;
}

/* The M, C, K entries of the column pair (k, l) and (l, k) (k <= l) of one blade. The dot
 * products of a pair serve both orders: a.b = b.a bit for bit (the same products summed in
 * the same order), so each unordered pair is computed once (10 dot products instead of 18). */
static void pair_mck(const struct owt_model *m, const struct bcols *bc, int k, int l,
                     double v_kl[3], double v_lk[3])
{
    const double *ak = bc->a[k], *al = bc->a[l], *adk = bc->ad[k], *adl = bc->ad[l];
    const double *bk = bc->b[k], *bl = bc->b[l];
    const double aa = mdl_dot3(ak, al), bb = mdl_dot3(bk, bl);
    const double adk_al = mdl_dot3(adk, al), ak_adl = mdl_dot3(ak, adl);
    const double ak_bl = mdl_dot3(ak, bl), bk_al = mdl_dot3(bk, al);
    const double Ikl = m->I[bc->bas[k]][bc->bas[l]], Ilk = m->I[bc->bas[l]][bc->bas[k]];
    v_kl[0] = aa * Ikl;
    v_kl[1] = (adk_al + ak_adl + ak_bl - bk_al) * Ikl;
    v_kl[2] = (mdl_dot3(adk, bl) + mdl_dot3(ak, bc->bd[l]) - bb) * Ikl;
    if (l != k) {
        v_lk[0] = aa * Ilk;
        v_lk[1] = (ak_adl + adk_al + bk_al - ak_bl) * Ilk;
        v_lk[2] = (mdl_dot3(adl, bk) + mdl_dot3(al, bc->bd[k]) - bb) * Ilk;
    }
}

/* The forcing of column k (rotation, and gravity when grav): subtracted from f. */
static double col_force(const struct owt_model *m, const struct bcols *bc, int k, int grav)
{
    const int fk = bc->bas[k];
    double v =
        (mdl_dot3(bc->ad[k], bc->c) + mdl_dot3(bc->a[k], bc->cd) - mdl_dot3(bc->b[k], bc->c)) *
        m->I[fk][1];
    if (grav)
        v += m->p.g_mps2 * bc->a[k][2] * m->I[fk][0];
    return v;
}

/* The pairs of tower and pile columns of one blade (rigid RNA; not both constant: those are
 * in Mc) added to M, C, K, and the forcing of those columns to f (gravity when grav). */
static void tower_pairs(const struct owt_model *m, const struct bcols *bc, int grav, double *M,
                        double *C, double *K, double *f)
{
    for (int k = 0; k < bc->n; k++) {
        if (blade_col(k))
            continue;
        for (int l = k; l < bc->n; l++) {
            if (blade_col(l) || (k < 6 && l < 6))
                continue;
            double v_kl[3], v_lk[3];
            pair_mck(m, bc, k, l, v_kl, v_lk);
            const int dk = bc->dof[k], dl = bc->dof[l];
            M[dk * NF + dl] += v_kl[0];
            C[dk * NF + dl] += v_kl[1];
            K[dk * NF + dl] += v_kl[2];
            if (l != k) {
                M[dl * NF + dk] += v_lk[0];
                C[dl * NF + dk] += v_lk[1];
                K[dl * NF + dk] += v_lk[2];
            }
        }
        f[bc->dof[k]] -= col_force(m, bc, k, grav);
    }
}

/* The rigid RNA's rotor on the tower and pile DOFs, summed over the three blades: each
 * entry is a trigonometric polynomial of degree <= 2 in a blade's azimuth (products of
 * columns A + B cos psi + C sin psi), and over three blades 120 deg apart the first and
 * second harmonics cancel, so the sum does not depend on the azimuth. It is linear in the
 * rotor's speed w (C), its square and its acceleration wd (K, f): M into Mc, and
 * C = w C_w, K = w^2 K_w2 + wd K_wd, f = w^2 f_w2 + wd f_wd + f_0 (the forcing as added
 * to f), formed once here from
 * the blades at azimuths 0, 120, 240 deg with (w, wd) = (0, 0), (1, 0), (0, 1). */
void mdl_rotor_const(struct owt_model *m, double *Mc)
{
    struct owt_rotor_tower *rt = &m->rot;
    memset(rt, 0, sizeof *rt);
    if (!m->p.rotor || !m->p.rna_rigid)
        return;
    double *Ms = m->Mf, *Cs = m->Cf, *Ks = m->Kf, *fs = m->ff; /* scratch */
    struct bcols bc;
    for (int c = 0; c < 3; c++) {
        const double w = c == 1 ? 1.0 : 0.0, wd = c == 2 ? 1.0 : 0.0;
        memset(m->Mf, 0, sizeof m->Mf);
        memset(m->Cf, 0, sizeof m->Cf);
        memset(m->Kf, 0, sizeof m->Kf);
        memset(m->ff, 0, sizeof m->ff);
        for (int j = 0; j < 3; j++) {
            mdl_blade_cols(m, j, 2.0 * M_PI * j / 3.0, w, wd, &bc);
            tower_pairs(m, &bc, c == 0 && m->p.blade_gravity, Ms, Cs, Ks, fs);
        }
        for (int i = 0; i < NF * NF; i++) {
            if (c == 0)
                Mc[i] += Ms[i];
            else if (c == 1)
                rt->C_w[i] = Cs[i], rt->K_w2[i] = Ks[i];
            else
                rt->K_wd[i] = Ks[i];
        }
        for (int i = 0; i < NF; i++)
            (c == 0 ? rt->f_0 : c == 1 ? rt->f_w2 : rt->f_wd)[i] = fs[i];
    }
    rt->on = 1;
}

/* Add the rotor's tower and pile part (mdl_rotor_const) at rotor speed w and acceleration
 * wd to C, K and f: the 6 x 6 block of DOFs 6..11. */
void mdl_rotor_assemble(const struct owt_model *m, double w, double wd, double *C, double *K,
                        double *f)
{
    const struct owt_rotor_tower *rt = &m->rot;
    if (!rt->on)
        return;
    const double w2 = w * w;
    for (int i = OWT_DOF_TWR_FA; i <= OWT_DOF_PILE_RY; i++) {
        for (int k = OWT_DOF_TWR_FA; k <= OWT_DOF_PILE_RY; k++) {
            const int e = i * NF + k;
            C[e] += w * rt->C_w[e];
            K[e] += w2 * rt->K_w2[e] + wd * rt->K_wd[e];
        }
        f[i] += w2 * rt->f_w2[i] + wd * rt->f_wd[i] + rt->f_0[i];
    }
}

/* Add blade j's azimuth-dependent contributions to the full M, C, K and forcing f. */
/* With the RNA rotation: the pairs with a blade column (6, 7), in full; the tower and pile
 * pairs are the rotor's (mdl_rotor_assemble). Entries are added in the loop order of the
 * plain double loop. */
static void blade_assemble_rna(struct owt_model *m, const struct bcols *bc, double *M, double *C,
                               double *K)
{
    const int n = bc->n;
    double vm[NBC_RNA][NBC_RNA], vc[NBC_RNA][NBC_RNA], vk[NBC_RNA][NBC_RNA];
    for (int k = 0; k < n; k++)
        for (int l = k; l < n; l++) {
            if (!blade_col(k) && !blade_col(l))
                continue;
            double v_kl[3], v_lk[3];
            pair_mck(m, bc, k, l, v_kl, v_lk);
            vm[k][l] = v_kl[0], vc[k][l] = v_kl[1], vk[k][l] = v_kl[2];
            if (l != k)
                vm[l][k] = v_lk[0], vc[l][k] = v_lk[1], vk[l][k] = v_lk[2];
        }
    for (int k = 0; k < n; k++) {
        const int dk = bc->dof[k];
        for (int l = 0; l < n; l++) {
            if (!blade_col(k) && !blade_col(l))
                continue; /* the rotor's tower and pile part */
            const int dl = bc->dof[l];
            M[dk * NF + dl] += vm[k][l];
            C[dk * NF + dl] += vc[k][l];
            K[dk * NF + dl] += vk[k][l];
        }
    }
}

void mdl_blade_assemble(struct owt_model *m, int j, const struct bcols *bc, double w, double *M,
                        double *C, double *K, double *f)
{
    if (m->p.rna_rigid) {
        blade_assemble_rna(m, bc, M, C, K);
        goto forcing;
    }
    /* k < 7, l = 7 (ad_k = b_k = bd_k = 0): M a_k.a_7, C a_k.(ad_7 + b_7), K a_k.bd_7;
     * k = 7, l < 7: M only (ad_7 = b_7 cancel in C; b_l = bd_l = 0 in K); k = l = 7: C and K
     * in full (M constant). */
    const int d7 = bc->dof[7];
    for (int k = 0; k < 7; k++) {
        const int dk = bc->dof[k];
        const double I = m->I[bc->bas[k]][3], mk = mdl_dot3(bc->a[k], bc->a[7]) * I;
        M[dk * NF + d7] += mk;
        M[d7 * NF + dk] += mk;
        C[dk * NF + d7] += (mdl_dot3(bc->a[k], bc->ad[7]) + mdl_dot3(bc->a[k], bc->b[7])) * I;
        K[dk * NF + d7] += mdl_dot3(bc->a[k], bc->bd[7]) * I;
    }
    {
        const double I = m->I[3][3];
        C[d7 * NF + d7] += (2.0 * mdl_dot3(bc->ad[7], bc->a[7]) + mdl_dot3(bc->a[7], bc->b[7]) -
                            mdl_dot3(bc->b[7], bc->a[7])) *
                           I;
        K[d7 * NF + d7] += (mdl_dot3(bc->ad[7], bc->b[7]) + mdl_dot3(bc->a[7], bc->bd[7]) -
                            mdl_dot3(bc->b[7], bc->b[7])) *
                           I;
    }
forcing:
    for (int k = 0; k < bc->n; k++) {
        if (m->rot.on && !blade_col(k))
            continue; /* the rotor's tower and pile part */
        const int dk = bc->dof[k], fk = bc->bas[k];
        const double Ir = m->I[fk][1];
        f[dk] -=
            (mdl_dot3(bc->ad[k], bc->c) + mdl_dot3(bc->a[k], bc->cd) - mdl_dot3(bc->b[k], bc->c)) *
            Ir;
        if (m->p.blade_gravity)
            f[dk] -= m->p.g_mps2 * bc->a[k][2] * m->I[fk][0];
    }
    const int fd = OWT_DOF_FLAP1 + j, ed = OWT_DOF_EDGE1 + j;
    K[fd * NF + fd] += w * w * m->kcf_flap;
    K[ed * NF + ed] += w * w * m->kcf_edge;
    if (m->p.blade_gravity) {
        const double cp = bc->er[2]; /* vertical part of the blade axis: cos(psi) untilted */
        K[fd * NF + fd] -= m->p.g_mps2 * cp * m->kg_flap;
        K[ed * NF + ed] -= m->p.g_mps2 * cp * m->kg_edge;
    }
}
