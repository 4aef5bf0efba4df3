/* model_impl.h: private to the structural model (model.c, model_kin.c, model_rhs.c,
 * model_out.c): the model's state and the functions the four files share. */
#ifndef OWT_MODEL_IMPL_H
#define OWT_MODEL_IMPL_H

#include "owt/aero.h"
#include "owt/model.h"
#include "owt/sim.h"
#include "owt/wave.h"

#define NF OWT_MODEL_NF
#define NBC 8      /* non-zero A columns per blade (the paper's kinematics) */
#define NBC_RNA 12 /* with the RNA rotation: + r cos(psi) e_x (q7, q11), -/+ r e_t (q8, q12) */
/* how much of M an assembly forms (asm_M_level, sasm_M): nothing, the blade-tower coupling
 * (tower rows, blade columns: what the Schur solve reads), all of it */
enum { MDL_M_NONE, MDL_M_COUPLING, MDL_M_FULL };

struct colpt {        /* one quadrature point of the column */
    double z_m;       /* above MSL */
    double wm_kg;     /* weight x total mass per length (steel + water + added mass) */
    double wsteel_kg; /* weight x steel (+interior water) mass per length, for gravity */
    double ax[NF];    /* x-velocity row of A */
    double ay[NF];
};

/* Column vectors of blade j's A (and dA/dt, B, dB/dt), the dofs and span bases. */
struct bcols {
    int n;       /* columns in use: NBC or NBC_RNA */
    int n_const; /* the first n_const columns do not turn: their ad, b, bd are (signed) zeros */
    int dof[NBC_RNA];
    int bas[NBC_RNA];
    double a[NBC_RNA][3], ad[NBC_RNA][3], b[NBC_RNA][3], bd[NBC_RNA][3];
    double c[3], cd[3];  /* basis r */
    double er[3], et[3]; /* blade axis (e_r, coned and tilted with the rigid RNA), in-plane e_t */
    double nrm[3];       /* the aerodynamic normal load's direction (flap direction) */
};

/* The blades' own entries of M, C, K, f and their aerodynamic coefficients as harmonics of
 * the blade's azimuth (model_tab.c): per entry c[0] + c[1] cos psi + c[2] sin psi +
 * c[3] cos 2psi + c[4] sin 2psi, idx[j] the entry (row * NF + col, or the DOF for f) of
 * blade j. Kinds: M, C / w, K at rest, K / w^2, K / wd, f at rest, f / w^2, f / wd. */
enum { TAB_M, TAB_C, TAB_K0, TAB_K2, TAB_KD, TAB_F0, TAB_F2, TAB_FD, TAB_KINDS };
#define TAB_MAX 64
struct tab_ent {
    int idx[3];
    double c[5];
};
struct tab_aero { /* (a_k . n) Sn[bas] + (a_k . e_t) St[bas] summed over the columns k */
    int dof[3], bas;
    double cn[5], ct[5];
};
/* the packed lists (model_tab.c tab_pack): every entry's five coefficients by harmonic
 * (h[k][v]) and its index per blade (ix[j][v]): M, then C, K0, K2, F0, F2 (one block for the
 * assembly at a constant rotor speed), KD, FD, the aerodynamic coefficients' cn and ct, and
 * copies of the coupling's M entries; a pass evaluates a run of entries two at a time */
#define TAB_NV (TAB_KINDS * TAB_MAX + 2 * NF * 4 + TAB_MAX)
enum { TAB_B_CN = TAB_KINDS, TAB_B_CT, TAB_B_CPL, TAB_BLOCKS };
struct blade_tab {
    int on; /* fitted and checked (else the column-pair assembly is used) */
    int n[TAB_KINDS], na;
    int n_cpl, cpl[TAB_MAX]; /* the M entries of the blade-tower coupling (tower row, blade
                              * column), by index into e[TAB_M] */
    struct tab_ent e[TAB_KINDS][TAB_MAX];
    struct tab_aero a[NF * 4];
    int lo[TAB_BLOCKS], hi[TAB_BLOCKS]; /* block b's packed entries: lo[b] .. hi[b] - 1 */
    double h[5][TAB_NV];
    int ix[3][TAB_NV];
};

struct owt_model {
    struct owt_model_params p;
    struct owt_model_loads loads;
    struct owt_model_in in;
    int n;       /* active coordinates */
    int act[NF]; /* full index of active k */
    int pos[NF]; /* active position of full index, -1 */
    size_t nx;
    double M0[NF * NF], C0[NF * NF], K0[NF * NF];
    double Mc[NF * NF]; /* M0 + the azimuth-independent blade part (blade_const, rotor_const) */
    /* the rigid RNA's rotor on the tower and pile DOFs, summed over the blades
     * (mdl_rotor_const): C = w C_w, K = w^2 K_w2 + wd K_wd, f += w^2 f_w2 + wd f_wd + f_0 */
    struct owt_rotor_tower {
        int on;
        double C_w[NF * NF], K_w2[NF * NF], K_wd[NF * NF];
        double f_w2[NF], f_wd[NF], f_0[NF];
    } rot;
    /* blade span integrals: basis 0 = 1, 1 = r, 2 = phi_flap, 3 = phi_edge */
    double I[4][4];
    double kel_flap, kel_edge, kcf_flap, kcf_edge, kg_flap, kg_edge;
    double phi_tip; /* phi1 at the top of the flexible member */
    double h_hub_m; /* hub above the pile tip */
    double ax_hub[NF], ay_hub[NF];
    /* rigid RNA (p.rna_rigid): tower-top slope rows (dx/dz, dy/dz at the top), the rotor
     * apex offset from the tower top, the overhang's constant gravity force and section
     * moments, the spin inertia besides the blades (hub, generator) riding the roll */
    double sx[NF], sy[NF];
    double hub_dx_m, hub_dz_m;
    double cos_tilt, sin_tilt, cos_cone, sin_cone; /* of p.shaft_tilt_rad, p.precone_rad */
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
    double SX[2][NF], SY[2][NF]; /* sum m (z - zs) a_row over everything above (no blades) */
    double PX[2][NF], PY[2][NF]; /* sum m_grav (a_row(z) - a_row(zs)) for P-delta */
    /* aero elements */
    size_t nel;
    const double *r_el, *w_el;
    double phif_el[OWT_MODEL_MAX_AERO], phie_el[OWT_MODEL_MAX_AERO];
    double phif_d1_el[OWT_MODEL_MAX_AERO]; /* d phi_flap / dr */
    double arm_el[OWT_MODEL_MAX_AERO];     /* (r - hub radius) x weight: blade-root moments */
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
    unsigned long aero_gen; /* bumped whenever the held loads change */
    /* spread solve (k > 1 from aero.bem_spread_hold_s, per step only, not in exact mode): each
     * update solves a share of the elements (phase: updates since the coupling was set) */
    int aero_exact;
    unsigned aero_phase;
    /* time-only wave loads (Q7, Q9, Q11, section moments) per distinct stage time */
    struct wave_entry {
        int valid;
        double t_s, Q[5], eta_m;
    } wcache[4];
    /* the wave integral's shapes at its fixed nodes (owt_wave_fixed_nodes: stretching mean),
     * [g * 5 + j], for the wave of that depth and node count (wnode_n 0: none) */
    size_t wnode_n;
    double wnode_depth_m;
    double wnode_psi[OWT_WAVE_MAX_GAUSS * 5];
    /* a single component: its node sums (owt_wave_regular_moments) for the wave number
     * wnode_k_radpm (0: none) */
    double wnode_k_radpm;
    double wnode_P[10];
    int wcache_next;
    /* memo of the last RHS: (t, x, inputs, held loads) -> xdot and the scratch below */
    int memo_valid;
    unsigned long memo_gen;
    double memo_t;
    struct owt_model_in memo_in;
    double memo_x[OWT_MODEL_MAX_X], memo_xdot[OWT_MODEL_MAX_X];
    double memo_r0[NF], memo_wd; /* its residual without the damper's actuator force */
    /* Cholesky factor of the active M at the azimuth psi1 it was formed for: M depends on
     * the azimuth alone (Mc + the blades' columns), so the RK stages at the same azimuth
     * (2 and 3 with the prescribed rotor speed) share it */
    int chol_valid;
    double chol_psi1;
    double chol_L[NF * NF];
    /* scratch */
    double Mf[NF * NF], Cf[NF * NF], Kf[NF * NF], ff[NF], Qf[NF];
    double ba[NF];
    double qdd_full[NF], q_full[NF], qd_full[NF];
    struct bcols bcs[3];              /* blade columns of the last assemble (outputs reuse them) */
    int bcs_valid;                    /* 0 when the tables assembled: mdl_last_bcs forms them */
    double asm_psi[3], asm_w, asm_wd; /* the rotor state of the last assemble */
    double asm_T[3][5];               /* its blades' harmonics */
    /* how much of M the tables form (owt_model_rhs: none when the factor is kept, only the
     * blade-tower coupling when the Schur complement comes from its harmonics) */
    int asm_M_level;
    /* the structural part of the last tabulated assemble (mdl_assemble): Mf (to sasm_M),
     * Cf, Kf and f without the loads (sasm_f) at the rotor state sasm_key = (psi1, w, wd),
     * and the blades' aerodynamic coefficients at that azimuth (when sasm_aero) */
    int sasm_valid, sasm_M, sasm_aero;
    double sasm_key[3];
    double sasm_f[NF];
    double sasm_cn[3][NF * 4], sasm_ct[3][NF * 4];
    struct blade_tab tab;
    /* the block solve (model_tab.c mdl_tab_schur): the blades' 6 x 6 block of M is constant
     * and diagonal (Dinv: its inverse), only the blade-tower coupling B turns; the factor is
     * that of the Schur complement S = M_tt - B D^-1 B^T (chol_L, n - 6 rows) and BD = B D^-1 */
    int schur_on;
    double Dinv[6];
    double schur_BD[NF][6];
    /* S as harmonics of the first blade's azimuth (mdl_tab_schur_harm): the blades' terms
     * B D^-1 B^T are degree-2 trigonometric polynomials squared, summed over three blades
     * 120 deg apart, so S = S0 + S3c cos 3psi + S3s sin 3psi (lower triangle, [a * nt + b]) */
    int schur_harm;
    double schur_S[3][(NF - 6) * (NF - 6)];
    /* the residual's pattern (mdl_tab_pattern): per active row a the full columns k whose C or
     * K entry can be non-zero in the tabulated assembly, rpat_col[rpat_start[a] ..
     * rpat_start[a + 1] - 1], increasing (rpat_on 0: every active column) */
    int rpat_on;
    int rpat_start[NF + 1];
    int rpat_col[NF * NF];
    int reference; /* owt_model_set_reference: the column-pair assembly */
    struct owt_model_counts cnt;
    double last_soil[4];
};

/* model.c (parameters, creation) */
void mdl_gauss_legendre(int n, double *x, double *w);
/* model_kin.c (column and blade kinematics, blade assembly) */
double mdl_tower_phi(const struct owt_model *m, double z, double *dz1, double *dz2);
void mdl_col_rows(const struct owt_model *m, double z, double *ax, double *ay);
void mdl_add_outer(double *M, const double *a, const double *b, double s);
void mdl_seg_mass(const struct owt_model *m, const struct owt_model_seg *s, double u, double z,
                  double *m_tot, double *m_grav);
int mdl_blade_integrals(struct owt_model *m, struct owt_diag *d);
void mdl_blade_cols(const struct owt_model *m, int j, double psi, double w, double wd,
                    struct bcols *bc);
/* the same with cos psi, sin psi given */
void mdl_blade_cols_cs(const struct owt_model *m, int j, double cp, double sp, double w, double wd,
                       struct bcols *bc);
double mdl_dot3(const double *a, const double *b);
void mdl_cross3(const double *a, const double *b, double *o);
void mdl_blade_const(struct owt_model *m, double *M);
void mdl_blade_assemble(struct owt_model *m, int j, const struct bcols *bc, double w, double *M,
                        double *C, double *K, double *f);
void mdl_rotor_const(struct owt_model *m, double *Mc);
void mdl_rotor_assemble(const struct owt_model *m, double w, double wd, double *C, double *K,
                        double *f);
/* model_tab.c (the blades' entries as harmonics of the azimuth) */
int mdl_tab_build(struct owt_model *m);
void mdl_tab_harmonics(double psi, double T[5]);
void mdl_tab_blade(const struct owt_model *m, int j, const double T[5], double w, double wd,
                   double *M, double *C, double *K, double *f);
void mdl_tab_aero_coef(const struct owt_model *m, const double T[5], double *cn, double *ct);
void mdl_tab_aero(const struct owt_model *m, int j, const double *cn, const double *ct, double *f);
void mdl_tab_schur(struct owt_model *m);
void mdl_tab_pattern(struct owt_model *m);
void mdl_tab_blade_coupling(const struct owt_model *m, int j, const double T[5], double *M);
void mdl_tab_schur_harm(struct owt_model *m);
void mdl_schur_direct(const struct owt_model *m, const double *M, double *S);
/* model_rhs.c (right-hand side) */
void mdl_last_bcs(struct owt_model *m);
void mdl_rotor_state(const struct owt_model *m, double t, const double *x, double *psi1, double *w);
int mdl_wave_loads(struct owt_model *m, double t, const struct wave_entry **out);
void mdl_wave_nodes(struct owt_model *m);
int mdl_assemble(struct owt_model *m, double t, const double *x, int with_loads, double *wd_out);

#endif
