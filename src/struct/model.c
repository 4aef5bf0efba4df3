/* model.c: the 12-DOF (+damper, +rotor speed) structural model of owt/model.h.
 *
 * Matrices are formed from the affine kinematics u' = A qd + B q + c of every material
 * point (docs/design.md 1.2). The vertical column (pile, monopile, tower) and the lumped masses have
 * constant A; each blade has 8 non-zero columns of A, each a 3-vector (function of the
 * azimuth) times one of four span functions {1, r, phi_flap(r), phi_edge(r)}, so every
 * blade integral is (vector dot vector) x I[f][g] with I[f][g] = int m f g dr precomputed.
 * Derivation and choices: docs/model.md. */
#include "owt/model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "owt/aero.h"
#include "owt/cfg.h"
#include "owt/sim.h"
#include "owt/soil.h"
#include "owt/wave.h"

#define NF OWT_MODEL_NF
#define NBC 8 /* non-zero A columns per blade (the paper's kinematics) */
#define NBC_RNA 12 /* with the RNA rotation: + r cos(psi) e_x (q7, q11), -/+ r e_t (q8, q12) */

struct colpt {          /* one quadrature point of the column */
    double z_m;         /* above MSL */
    double wm_kg;       /* weight x total mass per length (steel + water + added mass) */
    double wsteel_kg;   /* weight x steel (+interior water) mass per length, for gravity */
    double ax[NF];      /* x-velocity row of A */
    double ay[NF];
};

/* Column vectors of blade j's A (and dA/dt, B, dB/dt), the dofs and span bases. */
struct bcols {
    int n;                /* columns in use: NBC or NBC_RNA */
    int dof[NBC_RNA];
    int bas[NBC_RNA];
    double a[NBC_RNA][3], ad[NBC_RNA][3], b[NBC_RNA][3], bd[NBC_RNA][3];
    double c[3], cd[3];   /* basis r */
    double er[3], et[3];  /* blade axis (e_r, coned and tilted with the rigid RNA), in-plane e_t */
    double nrm[3];        /* the aerodynamic normal load's direction (flap direction) */
};

struct owt_model {
    struct owt_model_params p;
    struct owt_model_loads loads;
    struct owt_model_in in;
    int n;                      /* active coordinates */
    int act[NF];                /* full index of active k */
    int pos[NF];                /* active position of full index, -1 */
    size_t nx;
    double M0[NF * NF], C0[NF * NF], K0[NF * NF];
    double Mc[NF * NF];         /* M0 + the azimuth-independent blade part (blade_const) */
    /* blade span integrals: basis 0 = 1, 1 = r, 2 = phi_flap, 3 = phi_edge */
    double I[4][4];
    double kel_flap, kel_edge, kcf_flap, kcf_edge, kg_flap, kg_edge;
    double phi_tip;             /* phi1 at the top of the flexible member */
    double h_hub_m;             /* hub above the pile tip */
    double ax_hub[NF], ay_hub[NF];
    /* rigid RNA (p.rna_rigid): tower-top slope rows (dx/dz, dy/dz at the top), the rotor
     * apex offset from the tower top, the overhang's constant gravity force and section
     * moments, the spin inertia besides the blades (hub, generator) riding the roll */
    double sx[NF], sy[NF];
    double hub_dx_m, hub_dz_m;
    double f_grav0[NF];
    double sec_M0[2][2];
    double j_spin_extra_kgm2;
    double L_flex_m, L_blade_m;
    double k77_el, k88_el, m77_tot, m88_tot;
    /* column quadrature (for outputs) */
    size_t ncol;
    struct colpt col[OWT_MODEL_MAX_COLQ];
    /* output sections: 0 tower base, 1 mudline */
    double sec_z[2];
    double SX[2][NF], SY[2][NF];  /* sum m (z - zs) a_row over everything above (no blades) */
    double PX[2][NF], PY[2][NF];  /* sum m_grav (a_row(z) - a_row(zs)) for P-delta */
    /* aero elements */
    size_t nel;
    const double *r_el, *w_el;
    double phif_el[OWT_MODEL_MAX_AERO], phie_el[OWT_MODEL_MAX_AERO];
    double phif_d1_el[OWT_MODEL_MAX_AERO];  /* d phi_flap / dr */
    double flapd[3][OWT_MODEL_MAX_AERO], flaps[3][OWT_MODEL_MAX_AERO];
    double flapv[3][OWT_MODEL_MAX_AERO], edgev[3][OWT_MODEL_MAX_AERO];
    double pn[3][OWT_MODEL_MAX_AERO], pt[3][OWT_MODEL_MAX_AERO];
    struct owt_aero_out aout;
    int aero_valid;
    /* per blade: sum_e w_e pn_e f_b(r_e) and sum_e w_e pt_e f_b(r_e), f_b in {1, r, phi_flap,
     * phi_edge}: the generalized aero forces and moments need only these 8 numbers */
    double asum_n[3][4], asum_t[3][4];
    /* aero coupling (owt_model_set_aero_per_step): loads held from the last update */
    int aero_per_step, aero_held;
    double hold_t, hold_pitch[3], hold_x[OWT_MODEL_MAX_X];
    unsigned long aero_gen;     /* bumped whenever the held loads change */
    /* time-only wave loads (Q7, Q9, Q11, section moments) per distinct stage time */
    struct wave_entry {
        int valid;
        double t_s, Q[5], eta_m;
    } wcache[4];
    int wcache_next;
    /* memo of the last RHS: (t, x, inputs, held loads) -> xdot and the scratch below */
    int memo_valid;
    unsigned long memo_gen;
    double memo_t;
    struct owt_model_in memo_in;
    double memo_x[OWT_MODEL_MAX_X], memo_xdot[OWT_MODEL_MAX_X];
    /* scratch */
    double Mf[NF * NF], Cf[NF * NF], Kf[NF * NF], ff[NF], Qf[NF];
    double Ma[NF * NF], ba[NF];
    double qdd_full[NF], q_full[NF], qd_full[NF];
    struct bcols bcs[3];        /* blade columns of the last assemble (outputs reuse them) */
    double last_soil[4];
};

static const char *const dof_names[NF] = {
    "q1_edge1", "q2_edge2", "q3_edge3", "q4_flap1", "q5_flap2", "q6_flap3", "q7_tower_fa",
    "q8_tower_ss", "q9_pile_x", "q10_pile_y", "q11_pile_rot_x", "q12_pile_rot_y",
    "damper_x", "damper_y"};

const char *owt_model_dof_name(int i)
{
    return (i >= 0 && i < NF) ? dof_names[i] : "?";
}

double owt_model_shape(const double c[5], double h, double *d1, double *d2)
{
    /* Horner form of sum_{k=2..6} c_{k-2} h^k (no pow() in the hot path) */
    const double v = h * h * (c[0] + h * (c[1] + h * (c[2] + h * (c[3] + h * c[4]))));
    if (d1)
        *d1 = h * (2.0 * c[0] + h * (3.0 * c[1] + h * (4.0 * c[2] + h * (5.0 * c[3] + h * 6.0 * c[4]))));
    if (d2)
        *d2 = 2.0 * c[0] + h * (6.0 * c[1] + h * (12.0 * c[2] + h * (20.0 * c[3] + h * 30.0 * c[4])));
    return v;
}

/* Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n), n <= 16. */
static void gauss_legendre(int n, double *x, double *w)
{
    for (int i = 0; i < n; i++) {
        double z = cos(3.14159265358979323846 * (i + 0.75) / (n + 0.5)), pp = 1;
        for (int it = 0; it < 100; it++) {
            double p1 = 1, p2 = 0;
            for (int j = 1; j <= n; j++) {
                double p3 = p2;
                p2 = p1;
                p1 = ((2.0 * j - 1.0) * z * p2 - (j - 1.0) * p3) / j;
            }
            pp = n * (z * p1 - p2) / (z * z - 1.0);
            double dz = p1 / pp;
            z -= dz;
            if (fabs(dz) < 1e-16)
                break;
        }
        x[i] = -z;
        w[i] = 2.0 / ((1.0 - z * z) * pp * pp);
    }
}

void owt_model_params_default(struct owt_model_params *p)
{
    memset(p, 0, sizeof *p);
    p->z_tip_m = -79.0;
    p->z_mudline_m = -34.0;
    p->z_flex_base_m = -34.0;
    p->z_tower_top_m = 164.386;
    p->z_hub_m = 170.0;
    p->z_tower_base_m = 15.0;
    /* paper eq (4) */
    const double tw[5] = {0.8689, 0.2205, -0.0908, 0.1167, -0.1154};
    /* paper eq (8): phi2x flap, phi2y edge */
    const double fl[5] = {0.3627, 2.5337, -3.5772, 2.3760, -0.6952};
    const double ed[5] = {0.0622, 1.7254, -3.2452, 4.7131, -2.2555};
    memcpy(p->tower_shape_coef, tw, sizeof tw);
    memcpy(p->flap_shape_coef, fl, sizeof fl);
    memcpy(p->edge_shape_coef, ed, sizeof ed);
    p->rho_water_kgpm3 = 1025.0;
    p->added_mass_coef = 1.0;
    p->flooded_to_m = 0.0;
    p->rotor = 1;
    p->hub_radius_m = 4.2;
    p->rotor_speed_radps = 0.0;
    p->drivetrain_inertia_kgm2 = 707394892.2;
    p->tower_damping_fa_ratio = 0.001;
    p->tower_damping_ss_ratio = 0.001;
    p->blade_flap_damping_ratio = 0.005;
    p->blade_edge_damping_ratio = 0.005;
    p->g_mps2 = 9.80665;
    p->blade_gravity = 1;
    p->p_delta = 1;
    p->damper_stop_stiff_Npm = 1e8;
    p->gauss_per_seg = 4;
    p->gauss_per_blade_seg = 3;
}

/* ---- column kinematics ------------------------------------------------------------------- */

static double tower_phi(const struct owt_model *m, double z, double *dz1, double *dz2)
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
static void col_rows(const struct owt_model *m, double z, double *ax, double *ay)
{
    memset(ax, 0, NF * sizeof *ax);
    memset(ay, 0, NF * sizeof *ay);
    const double phi = tower_phi(m, z, NULL, NULL), zt = z - m->p.z_tip_m;
    ax[OWT_DOF_TWR_FA] = phi;
    ax[OWT_DOF_PILE_X] = 1.0;
    ax[OWT_DOF_PILE_RX] = zt;
    ay[OWT_DOF_TWR_SS] = phi;
    ay[OWT_DOF_PILE_Y] = 1.0;
    ay[OWT_DOF_PILE_RY] = -zt;
}

static void add_outer(double *M, const double *a, const double *b, double s)
{
    for (int i = 0; i < NF; i++) {
        if (a[i] == 0.0)
            continue;
        for (int k = 0; k < NF; k++)
            M[i * NF + k] += s * a[i] * b[k];
    }
}

/* steel (gravity) and total (inertia) mass per length of segment at fraction u, height z */
static void seg_mass(const struct owt_model *m, const struct owt_model_seg *s, double u, double z,
                     double *m_tot, double *m_grav)
{
    double ms = s->m0_kgpm + u * (s->m1_kgpm - s->m0_kgpm);
    double mw = 0, ma = 0;
    if (s->outer_diameter_m > 0 && z >= m->p.z_mudline_m) {
        double di = s->outer_diameter_m - 2.0 * s->wall_thickness_m;
        if (z <= m->p.flooded_to_m)
            mw = m->p.rho_water_kgpm3 * 0.25 * M_PI * di * di;
        if (z <= 0.0)
            ma = m->p.added_mass_coef * m->p.rho_water_kgpm3 * 0.25 * M_PI *
                 s->outer_diameter_m * s->outer_diameter_m;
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

static int blade_integrals(struct owt_model *m, struct owt_diag *d)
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
    gauss_legendre(ng, gx, gw);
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
            return owt_diag_set(d, OWT_E_CONFIG, "model", 0, "blade span not increasing at row %zu", i + 2);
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
static void blade_cols_rna(const struct owt_model *m, double psi, double w, double wd,
                           struct bcols *bc)
{
    const double ct = cos(m->p.shaft_tilt_rad), st = sin(m->p.shaft_tilt_rad);
    const double cb = cos(m->p.precone_rad), sb = sin(m->p.precone_rad);
    const double cp = cos(psi), sp = sin(psi), ph = m->phi_tip, h = m->h_hub_m;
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
#define EYX(v, o) (o[0] = v[2], o[1] = 0.0, o[2] = -v[0])
#define EXX(v, o) (o[0] = 0.0, o[1] = -v[2], o[2] = v[1])
    double yA[3], yB[3], yC[3], xA[3], xB[3], xC[3];
    EYX(Ab, yA), EYX(Bb, yB), EYX(Cb, yC), EXX(Ab, xA), EXX(Bb, xB), EXX(Cb, xC);
#undef EYX
#undef EXX
    const int j = bc->dof[6] - OWT_DOF_FLAP1;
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
    for (int i = 0; i < 3; i++) {
        const double d1 = -Bb[i] * sp + Cb[i] * cp, d2 = -Bb[i] * cp - Cb[i] * sp;
        bc->er[i] = Ab[i] + Bb[i] * cp + Cb[i] * sp;
        bc->et[i] = Bt[i] * cp + Ct[i] * sp;
        bc->nrm[i] = bc->a[6][i];
        bc->c[i] = w * d1;
        bc->cd[i] = wd * d1 + w * w * d2;
    }
}

static void blade_cols(const struct owt_model *m, int j, double psi, double w, double wd,
                       struct bcols *bc)
{
    memset(bc, 0, sizeof *bc);
    const double sp = sin(psi), cp = cos(psi), h = m->h_hub_m, ph = m->phi_tip;
    double er[3] = {0, -sp, cp}, et[3] = {0, -cp, -sp};
    memcpy(bc->er, er, sizeof er);
    memcpy(bc->et, et, sizeof et);
    bc->nrm[0] = 1.0;
    const int dofs[NBC] = {OWT_DOF_TWR_FA, OWT_DOF_PILE_X, OWT_DOF_PILE_RX, OWT_DOF_TWR_SS,
                           OWT_DOF_PILE_Y, OWT_DOF_PILE_RY, OWT_DOF_FLAP1 + j, OWT_DOF_EDGE1 + j};
    memcpy(bc->dof, dofs, sizeof dofs);
    bc->n = NBC;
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
    if (!m->p.rna_rigid)
        return;
    blade_cols_rna(m, psi, w, wd, bc);
}

static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double *a, const double *b, double *o)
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
static void blade_const(struct owt_model *m, double *M)
{
    struct bcols bc;
    for (int j = 0; j < 3; j++) {
        blade_cols(m, j, 0.0, 0.0, 0.0, &bc);
        for (int k = 0; k < NBC; k++)
            for (int l = 0; l < NBC; l++)
                if (m->p.rna_rigid ? (k < 6 && l < 6) : ((k < 7 && l < 7) || (k == 7 && l == 7)))
                    M[bc.dof[k] * NF + bc.dof[l]] += dot3(bc.a[k], bc.a[l]) * m->I[bc.bas[k]][bc.bas[l]];
    }
}

/* Add blade j's azimuth-dependent contributions to the full M, C, K and forcing f. */
/* With the RNA rotation: every pair with a turning column (7..11), in full. */
static void blade_assemble_rna(struct owt_model *m, const struct bcols *bc, double *M, double *C,
                               double *K)
{
    for (int k = 0; k < bc->n; k++) {
        const int dk = bc->dof[k];
        for (int l = 0; l < bc->n; l++) {
            if (k < 6 && l < 6)
                continue; /* constant pair (translations): M in Mc, no C, K */
            const int dl = bc->dof[l];
            const double I = m->I[bc->bas[k]][bc->bas[l]];
            M[dk * NF + dl] += dot3(bc->a[k], bc->a[l]) * I;
            C[dk * NF + dl] += (dot3(bc->ad[k], bc->a[l]) + dot3(bc->a[k], bc->ad[l]) +
                                dot3(bc->a[k], bc->b[l]) - dot3(bc->b[k], bc->a[l])) * I;
            K[dk * NF + dl] += (dot3(bc->ad[k], bc->b[l]) + dot3(bc->a[k], bc->bd[l]) -
                                dot3(bc->b[k], bc->b[l])) * I;
        }
    }
}

static void blade_assemble(struct owt_model *m, int j, const struct bcols *bc, double w, double *M,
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
        const double I = m->I[bc->bas[k]][3], mk = dot3(bc->a[k], bc->a[7]) * I;
        M[dk * NF + d7] += mk;
        M[d7 * NF + dk] += mk;
        C[dk * NF + d7] += (dot3(bc->a[k], bc->ad[7]) + dot3(bc->a[k], bc->b[7])) * I;
        K[dk * NF + d7] += dot3(bc->a[k], bc->bd[7]) * I;
    }
    {
        const double I = m->I[3][3];
        C[d7 * NF + d7] += (2.0 * dot3(bc->ad[7], bc->a[7]) + dot3(bc->a[7], bc->b[7]) -
                            dot3(bc->b[7], bc->a[7])) * I;
        K[d7 * NF + d7] += (dot3(bc->ad[7], bc->b[7]) + dot3(bc->a[7], bc->bd[7]) -
                            dot3(bc->b[7], bc->b[7])) * I;
    }
forcing:
    for (int k = 0; k < bc->n; k++) {
        const int dk = bc->dof[k], fk = bc->bas[k];
        const double Ir = m->I[fk][1];
        f[dk] -= (dot3(bc->ad[k], bc->c) + dot3(bc->a[k], bc->cd) - dot3(bc->b[k], bc->c)) * Ir;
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

/* ---- creation ---------------------------------------------------------------------------- */

static int build_column(struct owt_model *m, struct owt_diag *d)
{
    const struct owt_model_params *p = &m->p;
    double gx[16], gw[16];
    gauss_legendre(p->gauss_per_seg, gx, gw);
    m->ncol = 0;
    double zprev = p->z_tip_m;
    for (size_t i = 0; i < p->n_seg; i++) {
        const struct owt_model_seg *s = &p->seg[i];
        if (fabs(s->z0_m - zprev) > 1e-6 || !(s->z1_m > s->z0_m))
            return owt_diag_set(d, OWT_E_CONFIG, "model", 0,
                                "column segment %zu [%g, %g] not contiguous from the pile tip", i,
                                s->z0_m, s->z1_m);
        zprev = s->z1_m;
        /* split at the flexible base, the mudline, MSL and the flooded height so that each
         * piece is smooth (shape, water) */
        double cuts[6] = {s->z0_m, p->z_flex_base_m, p->z_mudline_m, 0.0, p->flooded_to_m, s->z1_m};
        double pts[6];
        int np = 0;
        pts[np++] = s->z0_m;
        for (int c = 1; c < 5; c++)
            if (cuts[c] > s->z0_m + 1e-9 && cuts[c] < s->z1_m - 1e-9)
                pts[np++] = cuts[c];
        pts[np++] = s->z1_m;
        /* sort (few) */
        for (int a = 0; a < np; a++)
            for (int b = a + 1; b < np; b++)
                if (pts[b] < pts[a]) {
                    double t = pts[a];
                    pts[a] = pts[b];
                    pts[b] = t;
                }
        for (int c = 0; c + 1 < np; c++) {
            double a = pts[c], b = pts[c + 1];
            if (b - a < 1e-9)
                continue;
            for (int k = 0; k < p->gauss_per_seg; k++) {
                if (m->ncol >= OWT_MODEL_MAX_COLQ)
                    return owt_diag_set(d, OWT_E_CONFIG, "model", 0, "too many column points");
                struct colpt *cp = &m->col[m->ncol++];
                double z = 0.5 * (a + b) + 0.5 * (b - a) * gx[k], wz = 0.5 * (b - a) * gw[k];
                double u = (z - s->z0_m) / (s->z1_m - s->z0_m), mt, mg;
                seg_mass(m, s, u, z, &mt, &mg);
                cp->z_m = z;
                cp->wm_kg = wz * mt;
                cp->wsteel_kg = wz * mg;
                col_rows(m, z, cp->ax, cp->ay);
                double d1, d2;
                tower_phi(m, z, &d1, &d2);
                double eif = s->ei_fa0_Nm2 + u * (s->ei_fa1_Nm2 - s->ei_fa0_Nm2);
                double eis = s->ei_ss0_Nm2 + u * (s->ei_ss1_Nm2 - s->ei_ss0_Nm2);
                if (z > p->z_flex_base_m) {
                    m->K0[OWT_DOF_TWR_FA * NF + OWT_DOF_TWR_FA] += wz * eif * d2 * d2;
                    m->K0[OWT_DOF_TWR_SS * NF + OWT_DOF_TWR_SS] += wz * eis * d2 * d2;
                }
                add_outer(m->M0, cp->ax, cp->ax, cp->wm_kg);
                add_outer(m->M0, cp->ay, cp->ay, cp->wm_kg);
            }
        }
    }
    if (fabs(zprev - p->z_tower_top_m) > 1e-6)
        return owt_diag_set(d, OWT_E_CONFIG, "model", 0,
                            "column ends at %g m, not at the tower top %g m", zprev, p->z_tower_top_m);
    return 0;
}

/* mass above height z (for gravity), including lumped masses, blades and the damper */
static double mass_above(const struct owt_model *m, double z)
{
    double s = 0;
    for (size_t i = 0; i < m->ncol; i++)
        if (m->col[i].z_m > z)
            s += m->col[i].wsteel_kg;
    for (size_t i = 0; i < m->p.n_point; i++)
        if (m->p.point[i].z_m > z)
            s += m->p.point[i].mass_kg;
    if (m->p.rotor)
        s += 3.0 * m->I[0][0];
    if (m->p.damper)
        s += m->p.damper_mass_kg;
    return s;
}

static void build_pdelta(struct owt_model *m)
{
    /* K_geo = -int N(z) s s^T dz with s the slope row: phi1' (q7) and 1 (q11) in x */
    const struct owt_model_params *p = &m->p;
    double gx[16], gw[16];
    const int ng = 8;
    gauss_legendre(ng, gx, gw);
    /* integrate over [tip, top] in pieces split at the flexible base and at the points */
    double brk[OWT_MODEL_MAX_POINTS + 4];
    int nb = 0;
    brk[nb++] = p->z_tip_m;
    if (p->z_flex_base_m > p->z_tip_m && p->z_flex_base_m < p->z_tower_top_m)
        brk[nb++] = p->z_flex_base_m;
    for (size_t i = 0; i < p->n_point; i++)
        if (p->point[i].z_m > p->z_tip_m && p->point[i].z_m < p->z_tower_top_m)
            brk[nb++] = p->point[i].z_m;
    brk[nb++] = p->z_tower_top_m;
    for (int a = 0; a < nb; a++)
        for (int b = a + 1; b < nb; b++)
            if (brk[b] < brk[a]) {
                double t = brk[a];
                brk[a] = brk[b];
                brk[b] = t;
            }
    for (int c = 0; c + 1 < nb; c++) {
        double a = brk[c], b = brk[c + 1];
        if (b - a < 1e-9)
            continue;
        for (int k = 0; k < ng; k++) {
            double z = 0.5 * (a + b) + 0.5 * (b - a) * gx[k], wz = 0.5 * (b - a) * gw[k];
            double N = p->g_mps2 * mass_above(m, z), d1;
            tower_phi(m, z, &d1, NULL);
            double sx[NF] = {0}, sy[NF] = {0};
            sx[OWT_DOF_TWR_FA] = d1;
            sx[OWT_DOF_PILE_RX] = 1.0;
            sy[OWT_DOF_TWR_SS] = d1;
            sy[OWT_DOF_PILE_RY] = -1.0;
            add_outer(m->K0, sx, sx, -wz * N);
            add_outer(m->K0, sy, sy, -wz * N);
        }
    }
}

static void point_rows(const struct owt_model *m, double z, double *ax, double *ay)
{
    col_rows(m, z >= m->p.z_tower_top_m ? m->p.z_tower_top_m : z, ax, ay);
    /* above the top the point translates with the tower top; the pile rotation lever is
     * its own height */
    const double zt = z - m->p.z_tip_m;
    ax[OWT_DOF_PILE_RX] = zt;
    ay[OWT_DOF_PILE_RY] = -zt;
}

/* Rows of a lumped point: on the axis (point_rows), or with the rigid RNA a body on the
 * tower top when above it: offset (x, y, dz) from the top, so x and y rows gain dz times
 * the slope and the vertical row is -x s_x - y s_y. az may be NULL. Returns 1 for a rigid
 * body on the top. */
static int rigid_rows(const struct owt_model *m, const struct owt_model_point *pt, double *ax,
                      double *ay, double *az)
{
    point_rows(m, pt->z_m, ax, ay);
    if (az)
        memset(az, 0, NF * sizeof *az);
    if (!m->p.rna_rigid || pt->z_m < m->p.z_tower_top_m - 1e-9)
        return 0;
    const double dz = pt->z_m - m->p.z_tower_top_m;
    ax[OWT_DOF_TWR_FA] += dz * m->sx[OWT_DOF_TWR_FA];
    ay[OWT_DOF_TWR_SS] += dz * m->sy[OWT_DOF_TWR_SS];
    if (az)
        for (int k = 0; k < NF; k++)
            az[k] = -pt->x_m * m->sx[k] - pt->y_m * m->sy[k];
    return 1;
}

static void build_sections(struct owt_model *m)
{
    const struct owt_model_params *p = &m->p;
    m->sec_z[0] = p->z_tower_base_m;
    m->sec_z[1] = p->z_mudline_m;
    for (int s = 0; s < 2; s++) {
        const double zs = m->sec_z[s];
        double axs[NF], ays[NF];
        col_rows(m, zs, axs, ays);
        double *SX = m->SX[s], *SY = m->SY[s], *PX = m->PX[s], *PY = m->PY[s];
        memset(SX, 0, NF * sizeof *SX);
        memset(SY, 0, NF * sizeof *SY);
        memset(PX, 0, NF * sizeof *PX);
        memset(PY, 0, NF * sizeof *PY);
        for (size_t i = 0; i < m->ncol; i++) {
            const struct colpt *c = &m->col[i];
            if (c->z_m <= zs)
                continue;
            for (int k = 0; k < NF; k++) {
                SX[k] += c->wm_kg * (c->z_m - zs) * c->ax[k];
                SY[k] += c->wm_kg * (c->z_m - zs) * c->ay[k];
                PX[k] += c->wsteel_kg * (c->ax[k] - axs[k]);
                PY[k] += c->wsteel_kg * (c->ay[k] - ays[k]);
            }
        }
        double ax[NF], ay[NF], az[NF];
        m->sec_M0[s][0] = m->sec_M0[s][1] = 0.0;
        for (size_t i = 0; i < p->n_point; i++) {
            const struct owt_model_point *pt = &p->point[i];
            if (pt->z_m <= zs)
                continue;
            const int rb = rigid_rows(m, pt, ax, ay, az);
            const double x = rb ? pt->x_m : 0.0, y = rb ? pt->y_m : 0.0;
            const double jxx = rb ? pt->inertia_xx_kgm2 : 0.0, jyy = rb ? pt->inertia_yy_kgm2 : 0.0;
            /* M_fa = sum (z - zs) F_x - x F_z, M_ss = sum (z - zs) F_y - y F_z with the
             * inertial forces -m a, the weight -m g e_z and the body's -J (rotation)'' */
            for (int k = 0; k < NF; k++) {
                SX[k] += pt->mass_kg * ((pt->z_m - zs) * ax[k] - x * az[k]) + jyy * m->sx[k];
                SY[k] += pt->mass_kg * ((pt->z_m - zs) * ay[k] - y * az[k]) + jxx * m->sy[k];
                PX[k] += pt->mass_kg * (ax[k] - axs[k]);
                PY[k] += pt->mass_kg * (ay[k] - ays[k]);
            }
            m->sec_M0[s][0] += pt->mass_kg * p->g_mps2 * x;
            m->sec_M0[s][1] += pt->mass_kg * p->g_mps2 * y;
        }
        if (p->rna_rigid && p->rotor) /* the hub and generator spin inertia rides the roll */
            for (int k = 0; k < NF; k++)
                SY[k] += m->j_spin_extra_kgm2 * m->sy[k];
        if (p->damper && p->damper_z_m > zs) {
            point_rows(m, p->damper_z_m, ax, ay);
            ax[OWT_DOF_DAMPER_X] = 1.0;
            ay[OWT_DOF_DAMPER_Y] = 1.0;
            for (int k = 0; k < NF; k++) {
                SX[k] += p->damper_mass_kg * (p->damper_z_m - zs) * ax[k];
                SY[k] += p->damper_mass_kg * (p->damper_z_m - zs) * ay[k];
                PX[k] += p->damper_mass_kg * (ax[k] - axs[k]);
                PY[k] += p->damper_mass_kg * (ay[k] - ays[k]);
            }
        }
        if (p->rotor) { /* blade weight acts at the hub for P-delta (inertia: blade_moments) */
            for (int k = 0; k < NF; k++) {
                PX[k] += 3.0 * m->I[0][0] * (m->ax_hub[k] - axs[k]);
                PY[k] += 3.0 * m->I[0][0] * (m->ay_hub[k] - ays[k]);
            }
        }
    }
}

int owt_model_create(const struct owt_model_params *p, struct owt_model **out,
                     struct owt_diag *d)
{
    *out = NULL;
    if (!(p->z_tip_m < p->z_mudline_m) || !(p->z_flex_base_m >= p->z_tip_m) ||
        !(p->z_tower_top_m > p->z_flex_base_m) || !(p->z_hub_m >= p->z_tower_top_m))
        return owt_diag_set(d, OWT_E_CONFIG, "model", 0, "inconsistent column geometry");
    if (p->gauss_per_seg < 1 || p->gauss_per_seg > 16 || p->gauss_per_blade_seg < 1 ||
        p->gauss_per_blade_seg > 16)
        return owt_diag_set(d, OWT_E_CONFIG, "model", 0, "Gauss counts must be 1..16");
    if (p->n_seg > OWT_MODEL_MAX_SEG || p->n_blade > OWT_MODEL_MAX_BLADE ||
        p->n_point > OWT_MODEL_MAX_POINTS)
        return owt_diag_set(d, OWT_E_CONFIG, "model", 0, "table too long");
    struct owt_model *m = calloc(1, sizeof *m);
    if (!m)
        return OWT_E_NOMEM;
    m->p = *p;
    m->L_flex_m = p->z_tower_top_m - p->z_flex_base_m;
    m->h_hub_m = p->z_hub_m - p->z_tip_m;
    m->phi_tip = owt_model_shape(p->tower_shape_coef, 1.0, NULL, NULL);
    point_rows(m, p->z_hub_m, m->ax_hub, m->ay_hub);
    if (p->rna_rigid) {
        double d1;
        owt_model_shape(p->tower_shape_coef, 1.0, &d1, NULL);
        m->sx[OWT_DOF_TWR_FA] = d1 / m->L_flex_m;
        m->sx[OWT_DOF_PILE_RX] = 1.0;
        m->sy[OWT_DOF_TWR_SS] = d1 / m->L_flex_m;
        m->sy[OWT_DOF_PILE_RY] = -1.0;
        m->hub_dx_m = p->hub_x_m;
        m->hub_dz_m = p->z_hub_m - p->z_tower_top_m;
        /* the hub (apex) point: outputs, hub force, aero hub velocity */
        m->ax_hub[OWT_DOF_TWR_FA] += m->hub_dz_m * m->sx[OWT_DOF_TWR_FA];
        m->ay_hub[OWT_DOF_TWR_SS] += m->hub_dz_m * m->sy[OWT_DOF_TWR_SS];
    }
    int rc;
    if (p->rotor && (rc = blade_integrals(m, d)))
        goto fail;
    if ((rc = build_column(m, d)))
        goto fail;
    m->k77_el = m->K0[OWT_DOF_TWR_FA * NF + OWT_DOF_TWR_FA];
    m->k88_el = m->K0[OWT_DOF_TWR_SS * NF + OWT_DOF_TWR_SS];
    double ax[NF], ay[NF], az[NF];
    for (size_t i = 0; i < p->n_point; i++) {
        const struct owt_model_point *pt = &p->point[i];
        const int rb = rigid_rows(m, pt, ax, ay, az);
        add_outer(m->M0, ax, ax, pt->mass_kg);
        add_outer(m->M0, ay, ay, pt->mass_kg);
        if (!rb)
            continue;
        /* rigid body on the top: vertical motion of the offset CM, rotary inertia, the
         * overhang's weight (Q = m g (x s_x + y s_y)) and, with P-delta, the pendulum
         * -m g dz (s_x s_x' + s_y s_y') of a CM dz above the top */
        add_outer(m->M0, az, az, pt->mass_kg);
        add_outer(m->M0, m->sx, m->sx, pt->inertia_yy_kgm2);
        add_outer(m->M0, m->sy, m->sy, pt->inertia_xx_kgm2);
        for (int k = 0; k < NF; k++)
            m->f_grav0[k] += pt->mass_kg * p->g_mps2 * (pt->x_m * m->sx[k] + pt->y_m * m->sy[k]);
        if (p->p_delta) {
            const double w = pt->mass_kg * p->g_mps2 * (pt->z_m - p->z_tower_top_m);
            add_outer(m->K0, m->sx, m->sx, -w);
            add_outer(m->K0, m->sy, m->sy, -w);
        }
    }
    if (p->rna_rigid && p->rotor) {
        /* the spin inertia besides the blades' own (hub, generator: the drivetrain total
         * minus 3 int m r^2) rides the roll like the blades; the blades' pendulum */
        m->j_spin_extra_kgm2 = fmax(0.0, p->drivetrain_inertia_kgm2 - 3.0 * m->I[1][1]);
        add_outer(m->M0, m->sy, m->sy, m->j_spin_extra_kgm2);
        if (p->p_delta) {
            const double w = 3.0 * m->I[0][0] * p->g_mps2 * m->hub_dz_m;
            add_outer(m->K0, m->sx, m->sx, -w);
            add_outer(m->K0, m->sy, m->sy, -w);
        }
    }
    if (p->damper) {
        point_rows(m, p->damper_z_m, ax, ay);
        ax[OWT_DOF_DAMPER_X] = 1.0;
        ay[OWT_DOF_DAMPER_Y] = 1.0;
        add_outer(m->M0, ax, ax, p->damper_mass_kg);
        add_outer(m->M0, ay, ay, p->damper_mass_kg);
        m->K0[OWT_DOF_DAMPER_X * NF + OWT_DOF_DAMPER_X] += p->damper_stiff_Npm;
        m->K0[OWT_DOF_DAMPER_Y * NF + OWT_DOF_DAMPER_Y] += p->damper_stiff_Npm;
        m->C0[OWT_DOF_DAMPER_X * NF + OWT_DOF_DAMPER_X] += p->damper_damp_Nspm;
        m->C0[OWT_DOF_DAMPER_Y * NF + OWT_DOF_DAMPER_Y] += p->damper_damp_Nspm;
    }
    if (p->rotor) {
        for (int j = 0; j < 3; j++) {
            int fd = OWT_DOF_FLAP1 + j, ed = OWT_DOF_EDGE1 + j;
            m->K0[fd * NF + fd] += m->kel_flap;
            m->K0[ed * NF + ed] += m->kel_edge;
            m->C0[fd * NF + fd] += 2.0 * p->blade_flap_damping_ratio * sqrt(m->kel_flap * m->I[2][2]);
            m->C0[ed * NF + ed] += 2.0 * p->blade_edge_damping_ratio * sqrt(m->kel_edge * m->I[3][3]);
        }
    }
    /* tower damping from the fixed-base generalized mass including the rotor (docs) */
    double bl = p->rotor ? 3.0 * m->I[0][0] * m->phi_tip * m->phi_tip : 0.0;
    m->m77_tot = m->M0[OWT_DOF_TWR_FA * NF + OWT_DOF_TWR_FA] + bl;
    m->m88_tot = m->M0[OWT_DOF_TWR_SS * NF + OWT_DOF_TWR_SS] + bl;
    m->C0[OWT_DOF_TWR_FA * NF + OWT_DOF_TWR_FA] += 2.0 * p->tower_damping_fa_ratio * sqrt(m->k77_el * m->m77_tot);
    m->C0[OWT_DOF_TWR_SS * NF + OWT_DOF_TWR_SS] += 2.0 * p->tower_damping_ss_ratio * sqrt(m->k88_el * m->m88_tot);
    if (p->p_delta)
        build_pdelta(m);
    build_sections(m);
    memcpy(m->Mc, m->M0, sizeof m->Mc);
    if (p->rotor)
        blade_const(m, m->Mc);
    /* active coordinates */
    m->n = 0;
    for (int i = 0; i < NF; i++) {
        int on = 1;
        if (i <= 5 && !p->rotor)
            on = 0;
        if (i >= 8 && i <= 11 && p->fixed_base)
            on = 0;
        if (i >= 12 && !p->damper)
            on = 0;
        m->pos[i] = on ? m->n : -1;
        if (on)
            m->act[m->n++] = i;
    }
    m->nx = 2 * (size_t)m->n + ((p->rotor && p->rotor_speed_dof) ? 2 : 0);
    *out = m;
    return 0;
fail:
    free(m);
    return rc;
}

void owt_model_free(struct owt_model **m)
{
    if (m && *m) {
        free(*m);
        *m = NULL;
    }
}

int owt_model_set_loads(struct owt_model *m, const struct owt_model_loads *l)
{
    m->loads = *l;
    m->nel = 0;
    memset(m->wcache, 0, sizeof m->wcache);
    m->memo_valid = 0;
    m->aero_held = 0;
    m->aero_gen++;
    if (l->aero) {
        if (!m->p.rotor)
            return OWT_E_CONFIG;
        size_t n = owt_aero_n_elements(l->aero);
        if (n > OWT_MODEL_MAX_AERO)
            return OWT_E_RANGE;
        m->nel = n;
        m->r_el = owt_aero_element_r_m(l->aero);
        m->w_el = owt_aero_element_w_m(l->aero);
        for (size_t e = 0; e < n; e++) {
            double h = (m->r_el[e] - m->p.hub_radius_m) / m->L_blade_m;
            h = h < 0 ? 0 : (h > 1 ? 1 : h);
            double d1;
            m->phif_el[e] = owt_model_shape(m->p.flap_shape_coef, h, &d1, NULL);
            m->phif_d1_el[e] = d1 / m->L_blade_m;
            m->phie_el[e] = owt_model_shape(m->p.edge_shape_coef, h, NULL, NULL);
        }
    }
    return 0;
}

void owt_model_set_input(struct owt_model *m, const struct owt_model_in *in)
{
    m->in = *in;
}

const struct owt_model_params *owt_model_params(const struct owt_model *m) { return &m->p; }
size_t owt_model_n_state(const struct owt_model *m) { return m->nx; }
size_t owt_model_n_dof(const struct owt_model *m) { return (size_t)m->n; }
const int *owt_model_dof_index(const struct owt_model *m) { return m->act; }

void owt_model_tower_gen(const struct owt_model *m, double *mass_kg, double *stiff_Npm)
{
    *mass_kg = m->m77_tot;
    *stiff_Npm = m->K0[OWT_DOF_TWR_FA * NF + OWT_DOF_TWR_FA];
}

void owt_model_initial_state(const struct owt_model *m, double *x)
{
    memset(x, 0, m->nx * sizeof *x);
    if (m->p.rotor && m->p.rotor_speed_dof) {
        x[2 * m->n] = m->p.azimuth0_rad;
        x[2 * m->n + 1] = m->p.rotor_speed_radps;
    }
}

/* ---- evaluation -------------------------------------------------------------------------- */

static void rotor_state(const struct owt_model *m, double t, const double *x, double *psi1,
                        double *w)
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
static int wave_loads(struct owt_model *m, double t, const struct wave_entry **out)
{
    for (int i = 0; i < 4; i++)
        if (m->wcache[i].valid && m->wcache[i].t_s == t) {
            *out = &m->wcache[i];
            return 0;
        }
    struct wave_entry *e = &m->wcache[m->wcache_next];
    m->wcache_next = (m->wcache_next + 1) & 3;
    e->valid = 0;
    int rc = owt_wave_integrate(m->loads.wave, t, m->loads.wave_diameter_m, wave_shapes, m, 5, e->Q);
    if (rc)
        return rc;
    e->eta_m = owt_wave_elevation(m->loads.wave, t);
    e->t_s = t;
    e->valid = 1;
    *out = e;
    return 0;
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

/* Aero loads for the current state (fills m->pn/pt, m->aout). */
static int aero_eval(struct owt_model *m, double t, const double *q, const double *qd,
                     const double *psi, double w)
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
    int rc = owt_aero_loads(m->loads.aero, &ai, &m->aout);
    m->aero_valid = rc == 0;
    if (rc == 0)
        aero_sums(m);
    return rc;
}

/* Assemble full M, C, K, f (f: every force not proportional to q, qd: rotation, gravity,
 * external loads, soil). Also returns the rotor acceleration. */
static int assemble(struct owt_model *m, double t, const double *x, int with_loads, double *wd_out)
{
    double *q = m->q_full, *qd = m->qd_full;
    expand(m, x, q, qd);
    double psi1, w;
    rotor_state(m, t, x, &psi1, &w);
    memcpy(m->Mf, m->Mc, sizeof m->Mf);
    memcpy(m->Cf, m->C0, sizeof m->Cf);
    memcpy(m->Kf, m->K0, sizeof m->Kf);
    memset(m->ff, 0, sizeof m->ff);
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
        } else if ((rc = aero_eval(m, t, q, qd, psi, w))) {
            return rc;
        }
    }
    if (m->p.rotor && m->p.rotor_speed_dof) {
        double ta = m->aero_valid ? m->aout.torque_Nm : 0.0;
        wd = (ta - m->in.gen_torque_Nm) / m->p.drivetrain_inertia_kgm2;
    }
    if (m->p.rna_rigid)
        for (int k = 0; k < NF; k++) /* the overhang's weight; the spin-up of the hub and
                                       * generator inertia reacting on the roll */
            m->ff[k] += m->f_grav0[k] + m->j_spin_extra_kgm2 * wd * m->sy[k];
    struct bcols *bcs = m->bcs;
    if (m->p.rotor)
        for (int j = 0; j < 3; j++) {
            blade_cols(m, j, psi[j], w, wd, &bcs[j]);
            blade_assemble(m, j, &bcs[j], w, m->Mf, m->Cf, m->Kf, m->ff);
        }
    if (with_loads) {
        double *f = m->ff;
        for (int k = 0; k < NF; k++)
            f[k] += m->ax_hub[k] * m->in.hub_force_N[0] + m->ay_hub[k] * m->in.hub_force_N[1];
        if (m->p.damper) {
            f[OWT_DOF_DAMPER_X] += m->in.damper_force_N[0];
            f[OWT_DOF_DAMPER_Y] += m->in.damper_force_N[1];
            for (int k = 0; k < 2; k++) {
                double s = q[OWT_DOF_DAMPER_X + k], ex = fabs(s) - m->p.damper_stroke_m;
                if (m->p.damper_stroke_m > 0 && ex > 0)
                    f[OWT_DOF_DAMPER_X + k] -= m->p.damper_stop_stiff_Npm * ex * (s > 0 ? 1 : -1);
            }
        }
        if (m->aero_valid) {
            /* Q_k = sum_e w_e (a_k f_k(r_e)) . (pn e_x + pt e_t) = (a_k . e_x) Sn[f_k] +
             * (a_k . e_t) St[f_k] with the per-blade sums of aero_sums() */
            for (int j = 0; j < 3; j++) {
                const struct bcols *bc = &bcs[j];
                const double *sn = m->asum_n[j], *st = m->asum_t[j];
                for (int k = 0; k < bc->n; k++) {
                    const int b = bc->bas[k];
                    f[bc->dof[k]] += dot3(bc->a[k], bc->nrm) * sn[b] + dot3(bc->a[k], bc->et) * st[b];
                }
            }
        }
        if (m->loads.wave) {
            const struct wave_entry *we;
            if ((rc = wave_loads(m, t, &we)))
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

/* Solve the active system in place: Ma (n x n) SPD, ba rhs -> solution. */
static int chol_solve(double *A, double *b, int n)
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
    return 0;
}

/* The RHS is a pure function of (t, x, inputs, held loads): ERKStep's initial setup after
 * each ReInit and the step's first stage ask for the same (t_n, x_n), and so does the output
 * at the end of a step (then the next step's first stage, when the inputs do not change). */
static int memo_hit(const struct owt_model *m, double t_s, const double *x)
{
    return m->memo_valid && m->memo_t == t_s && m->memo_gen == m->aero_gen &&
           !memcmp(m->memo_x, x, m->nx * sizeof *x) && !memcmp(&m->memo_in, &m->in, sizeof m->in);
}

int owt_model_rhs(struct owt_model *m, double t_s, const double *x, double *xdot)
{
    if (memo_hit(m, t_s, x)) {
        memcpy(xdot, m->memo_xdot, m->nx * sizeof *xdot);
        return 0;
    }
    double wd;
    int rc = assemble(m, t_s, x, 1, &wd);
    if (rc)
        return rc;
    const int n = m->n;
    const double *q = m->q_full, *qd = m->qd_full;
    /* active rows and columns only (inactive q, qd are zero) */
    for (int a = 0; a < n; a++) {
        const int i = m->act[a];
        const double *Ci = &m->Cf[i * NF], *Ki = &m->Kf[i * NF], *Mi = &m->Mf[i * NF];
        double r = m->ff[i], *Ma = &m->Ma[a * n];
        for (int b = 0; b < n; b++) {
            const int k = m->act[b];
            r -= Ci[k] * qd[k] + Ki[k] * q[k];
            Ma[b] = Mi[k];
        }
        m->ba[a] = r;
    }
    if ((rc = chol_solve(m->Ma, m->ba, n)))
        return rc;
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
    if (m->aero_held && m->hold_t == t_s && !memcmp(m->hold_x, x, m->nx * sizeof *x) &&
        !memcmp(m->hold_pitch, m->in.pitch_rad, sizeof m->hold_pitch))
        return 0;
    double q[NF], qd[NF], psi1, w, psi[3];
    expand(m, x, q, qd);
    rotor_state(m, t_s, x, &psi1, &w);
    for (int j = 0; j < 3; j++)
        psi[j] = psi1 + 2.0 * M_PI * j / 3.0;
    m->aero_held = 0;
    m->aero_gen++;
    int rc = aero_eval(m, t_s, q, qd, psi, w);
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
}

int owt_model_aero_per_step(const struct owt_model *m)
{
    return m->aero_per_step;
}

void owt_model_set_aero_exact(struct owt_model *m, int exact)
{
    if (m->loads.aero)
        owt_aero_set_exact(m->loads.aero, exact);
    m->aero_held = 0;
    m->aero_gen++; /* the memo and the held loads are of the other mode */
}

int owt_model_matrices(struct owt_model *m, double t_s, const double *x, double *M, double *C,
                       double *K, double *f)
{
    int rc = assemble(m, t_s, x, 0, NULL);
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
    if (assemble(m, t_s, x, 0, NULL))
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
            double v = bc->a[k][c] * qdd[dk] + (bc->ad[k][c] + bc->b[k][c]) * qd[dk] + bc->bd[k][c] * q[dk];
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
    cross3(ez, S0, t1);
    cross3(bc->er, S1, t2);
    if (m->aero_valid) {
        /* sum_e (r_e e_r + H e_z) x F_e with F_e = w_e (pn e_x + pt e_t):
         * e_r x (Sn[r] e_x + St[r] e_t) + H e_z x (Sn[1] e_x + St[1] e_t) */
        const double *sn = m->asum_n[j], *st = m->asum_t[j];
        double Fr[3], F1[3];
        for (int c = 0; c < 3; c++) {
            Fr[c] = st[1] * bc->et[c] + sn[1] * bc->nrm[c];
            F1[c] = st[0] * bc->et[c] + sn[0] * bc->nrm[c];
        }
        cross3(bc->er, Fr, m1);
        cross3(ez, F1, m2);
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
        cross3(ex, D, t3);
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
    rotor_state(m, t_s, x, &psi1, &w);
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
        if ((rc = wave_loads(m, t_s, &we)))
            return rc;
        wave_m[0] = we->Q[3];
        wave_m[1] = we->Q[4];
        y->wave_elev_m = we->eta_m;
    }
    double mfa[2], mss[2], Mv[2][3] = {{0, 0, 0}, {0, 0, 0}};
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
                const double arm = (m->r_el[e] - m->p.hub_radius_m) * m->w_el[e];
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
            const char *nm = dof_names[k];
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
            return owt_cfg_error(v, d, "initial: '%s' is not a coordinate with its unit "
                                 "(q1_edge1_m .. q12_pile_rot_y_rad, damper_x_m; rates _mps / _radps)", key);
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
    int rc = assemble(m, t_s, x, 0, NULL);
    if (rc)
        return rc;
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
        cross3(ph, S0, t0);
        cross3(bc->er, S1, t1);
        for (int c = 0; c < 3; c++)
            moment_Nm[c] -= t0[c] + t1[c];
    }
    return 0;
}
