/* model.c: the 12-DOF (+damper, +rotor speed) structural model of owt/model.h: parameters
 * and creation (column, P-delta, sections, blade integrals); the kinematics are in
 * model_kin.c, the right-hand side in model_rhs.c, the outputs in model_out.c.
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

#include "model_impl.h"
#include "owt/cfg.h"
#include "owt/soil.h"
#include "owt/wave.h"

static const char *const dof_names[NF] = {
    "q1_edge1",       "q2_edge2",       "q3_edge3",    "q4_flap1",  "q5_flap2",
    "q6_flap3",       "q7_tower_fa",    "q8_tower_ss", "q9_pile_x", "q10_pile_y",
    "q11_pile_rot_x", "q12_pile_rot_y", "damper_x",    "damper_y"};

const char *owt_model_dof_name(int i)
{
    return (i >= 0 && i < NF) ? dof_names[i] : "?";
}

double owt_model_shape(const double c[5], double h, double *d1, double *d2)
{
    /* Horner form of sum_{k=2..6} c_{k-2} h^k (no pow() in the hot path) */
    const double v = h * h * (c[0] + h * (c[1] + h * (c[2] + h * (c[3] + h * c[4]))));
    if (d1)
        *d1 = h * (2.0 * c[0] +
                   h * (3.0 * c[1] + h * (4.0 * c[2] + h * (5.0 * c[3] + h * 6.0 * c[4]))));
    if (d2)
        *d2 =
            2.0 * c[0] + h * (6.0 * c[1] + h * (12.0 * c[2] + h * (20.0 * c[3] + h * 30.0 * c[4])));
    return v;
}

/* Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n), n <= 16. */
void mdl_gauss_legendre(int n, double *x, double *w)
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

/* ---- creation ---------------------------------------------------------------------------- */

static int build_column(struct owt_model *m, struct owt_diag *d)
{
    const struct owt_model_params *p = &m->p;
    double gx[16], gw[16];
    mdl_gauss_legendre(p->gauss_per_seg, gx, gw);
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
                mdl_seg_mass(m, s, u, z, &mt, &mg);
                cp->z_m = z;
                cp->wm_kg = wz * mt;
                cp->wsteel_kg = wz * mg;
                mdl_col_rows(m, z, cp->ax, cp->ay);
                double d1, d2;
                mdl_tower_phi(m, z, &d1, &d2);
                double eif = s->ei_fa0_Nm2 + u * (s->ei_fa1_Nm2 - s->ei_fa0_Nm2);
                double eis = s->ei_ss0_Nm2 + u * (s->ei_ss1_Nm2 - s->ei_ss0_Nm2);
                if (z > p->z_flex_base_m) {
                    m->K0[OWT_DOF_TWR_FA * NF + OWT_DOF_TWR_FA] += wz * eif * d2 * d2;
                    m->K0[OWT_DOF_TWR_SS * NF + OWT_DOF_TWR_SS] += wz * eis * d2 * d2;
                }
                mdl_add_outer(m->M0, cp->ax, cp->ax, cp->wm_kg);
                mdl_add_outer(m->M0, cp->ay, cp->ay, cp->wm_kg);
            }
        }
    }
    if (fabs(zprev - p->z_tower_top_m) > 1e-6)
        return owt_diag_set(d, OWT_E_CONFIG, "model", 0,
                            "column ends at %g m, not at the tower top %g m", zprev,
                            p->z_tower_top_m);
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
    mdl_gauss_legendre(ng, gx, gw);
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
            mdl_tower_phi(m, z, &d1, NULL);
            double sx[NF] = {0}, sy[NF] = {0};
            sx[OWT_DOF_TWR_FA] = d1;
            sx[OWT_DOF_PILE_RX] = 1.0;
            sy[OWT_DOF_TWR_SS] = d1;
            sy[OWT_DOF_PILE_RY] = -1.0;
            mdl_add_outer(m->K0, sx, sx, -wz * N);
            mdl_add_outer(m->K0, sy, sy, -wz * N);
        }
    }
}

static void point_rows(const struct owt_model *m, double z, double *ax, double *ay)
{
    mdl_col_rows(m, z >= m->p.z_tower_top_m ? m->p.z_tower_top_m : z, ax, ay);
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
        mdl_col_rows(m, zs, axs, ays);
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

/* with a rigid RNA: the top's rotation rows s_x, s_y and the hub (apex) point's rows */
static void build_rigid_top(struct owt_model *m)
{
    const struct owt_model_params *p = &m->p;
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

/* the point masses into M0 (and, on the rigid top, f_grav0 and the P-delta of K0) */
static void build_points(struct owt_model *m)
{
    const struct owt_model_params *p = &m->p;
    double ax[NF], ay[NF], az[NF];
    for (size_t i = 0; i < p->n_point; i++) {
        const struct owt_model_point *pt = &p->point[i];
        const int rb = rigid_rows(m, pt, ax, ay, az);
        mdl_add_outer(m->M0, ax, ax, pt->mass_kg);
        mdl_add_outer(m->M0, ay, ay, pt->mass_kg);
        if (!rb)
            continue;
        /* rigid body on the top: vertical motion of the offset CM, rotary inertia, the
         * overhang's weight (Q = m g (x s_x + y s_y)) and, with P-delta, the pendulum
         * -m g dz (s_x s_x' + s_y s_y') of a CM dz above the top */
        mdl_add_outer(m->M0, az, az, pt->mass_kg);
        mdl_add_outer(m->M0, m->sx, m->sx, pt->inertia_yy_kgm2);
        mdl_add_outer(m->M0, m->sy, m->sy, pt->inertia_xx_kgm2);
        for (int k = 0; k < NF; k++)
            m->f_grav0[k] += pt->mass_kg * p->g_mps2 * (pt->x_m * m->sx[k] + pt->y_m * m->sy[k]);
        if (p->p_delta) {
            const double w = pt->mass_kg * p->g_mps2 * (pt->z_m - p->z_tower_top_m);
            mdl_add_outer(m->K0, m->sx, m->sx, -w);
            mdl_add_outer(m->K0, m->sy, m->sy, -w);
        }
    }
}

/* the rotor's spin inertia and pendulum, the damper, the blades' own stiffness and damping,
 * and the tower damping from the fixed-base generalized mass including the rotor (docs) */
static void build_rotor_damper(struct owt_model *m)
{
    const struct owt_model_params *p = &m->p;
    if (p->rna_rigid && p->rotor) {
        /* the spin inertia besides the blades' own (hub, generator: the drivetrain total
         * minus 3 int m r^2) rides the roll like the blades; the blades' pendulum */
        m->j_spin_extra_kgm2 = fmax(0.0, p->drivetrain_inertia_kgm2 - 3.0 * m->I[1][1]);
        mdl_add_outer(m->M0, m->sy, m->sy, m->j_spin_extra_kgm2);
        if (p->p_delta) {
            const double w = 3.0 * m->I[0][0] * p->g_mps2 * m->hub_dz_m;
            mdl_add_outer(m->K0, m->sx, m->sx, -w);
            mdl_add_outer(m->K0, m->sy, m->sy, -w);
        }
    }
    if (p->damper) {
        double ax[NF], ay[NF];
        point_rows(m, p->damper_z_m, ax, ay);
        ax[OWT_DOF_DAMPER_X] = 1.0;
        ay[OWT_DOF_DAMPER_Y] = 1.0;
        mdl_add_outer(m->M0, ax, ax, p->damper_mass_kg);
        mdl_add_outer(m->M0, ay, ay, p->damper_mass_kg);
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
            m->C0[fd * NF + fd] +=
                2.0 * p->blade_flap_damping_ratio * sqrt(m->kel_flap * m->I[2][2]);
            m->C0[ed * NF + ed] +=
                2.0 * p->blade_edge_damping_ratio * sqrt(m->kel_edge * m->I[3][3]);
        }
    }
    double bl = p->rotor ? 3.0 * m->I[0][0] * m->phi_tip * m->phi_tip : 0.0;
    m->m77_tot = m->M0[OWT_DOF_TWR_FA * NF + OWT_DOF_TWR_FA] + bl;
    m->m88_tot = m->M0[OWT_DOF_TWR_SS * NF + OWT_DOF_TWR_SS] + bl;
    m->C0[OWT_DOF_TWR_FA * NF + OWT_DOF_TWR_FA] +=
        2.0 * p->tower_damping_fa_ratio * sqrt(m->k77_el * m->m77_tot);
    m->C0[OWT_DOF_TWR_SS * NF + OWT_DOF_TWR_SS] +=
        2.0 * p->tower_damping_ss_ratio * sqrt(m->k88_el * m->m88_tot);
}

/* the active coordinates (pos, act, n) and the state size nx */
static void build_active(struct owt_model *m)
{
    const struct owt_model_params *p = &m->p;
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
}

int owt_model_create(const struct owt_model_params *p, struct owt_model **out, struct owt_diag *d)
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
    m->cos_tilt = cos(p->shaft_tilt_rad);
    m->sin_tilt = sin(p->shaft_tilt_rad);
    m->cos_cone = cos(p->precone_rad);
    m->sin_cone = sin(p->precone_rad);
    m->L_flex_m = p->z_tower_top_m - p->z_flex_base_m;
    m->h_hub_m = p->z_hub_m - p->z_tip_m;
    m->phi_tip = owt_model_shape(p->tower_shape_coef, 1.0, NULL, NULL);
    point_rows(m, p->z_hub_m, m->ax_hub, m->ay_hub);
    if (p->rna_rigid)
        build_rigid_top(m);
    int rc;
    if ((p->rotor && (rc = mdl_blade_integrals(m, d))) || (rc = build_column(m, d))) {
        free(m);
        return rc;
    }
    m->k77_el = m->K0[OWT_DOF_TWR_FA * NF + OWT_DOF_TWR_FA];
    m->k88_el = m->K0[OWT_DOF_TWR_SS * NF + OWT_DOF_TWR_SS];
    build_points(m);
    build_rotor_damper(m);
    if (p->p_delta)
        build_pdelta(m);
    build_sections(m);
    memcpy(m->Mc, m->M0, sizeof m->Mc);
    if (p->rotor) {
        mdl_blade_const(m, m->Mc);
        mdl_rotor_const(m, m->Mc);
        if ((rc = mdl_tab_build(m))) {
            free(m);
            return rc;
        }
    }
    build_active(m);
    if (p->rotor) {
        mdl_tab_schur(m);
        mdl_tab_schur_harm(m);
    }
    mdl_tab_pattern(m);
    m->asm_M_level = MDL_M_FULL;
    *out = m;
    return 0;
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
    mdl_wave_nodes(m);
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
            m->arm_el[e] = (m->r_el[e] - m->p.hub_radius_m) * m->w_el[e];
        }
    }
    return 0;
}

void owt_model_set_input(struct owt_model *m, const struct owt_model_in *in)
{
    m->in = *in;
}

const struct owt_model_params *owt_model_params(const struct owt_model *m)
{
    return &m->p;
}
size_t owt_model_n_state(const struct owt_model *m)
{
    return m->nx;
}
size_t owt_model_n_dof(const struct owt_model *m)
{
    return (size_t)m->n;
}
const int *owt_model_dof_index(const struct owt_model *m)
{
    return m->act;
}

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
