/* modal.h: linear modal analysis of the structural model about an operating point.
 *
 * The right-hand side x' = f(t, x) is linearized by central differences in the 2n
 * structural states (azimuth and rotor speed, if present, are held), with the time frozen
 * at t (for a rotating rotor this is the instantaneous, not the Floquet/MBC, linearization:
 * docs/model.md). Eigenvalues and vectors of the 2n x 2n state matrix come from LAPACK
 * dgeev. Every complex pair lambda = -zeta w +- i w sqrt(1 - zeta^2) gives a mode with
 * undamped natural frequency |lambda| / 2 pi and damping ratio -Re(lambda) / |lambda|.
 * Mode names follow the dominant coordinate family by kinetic-energy share |v_i|^2 M_ii:
 * tower_fa_k, tower_ss_k, pile_fa_k, pile_ss_k, blade_flap_coll, blade_flap_cyc_k,
 * blade_edge_coll, blade_edge_cyc_k, damper_fa, damper_ss (k counts up in frequency).
 *
 * Not RT-safe (allocates LAPACK workspace). */
#ifndef OWT_MODAL_H
#define OWT_MODAL_H

#include <stddef.h>

#include "owt/err.h"
#include "owt/model.h"

struct owt_modal_mode {
    double freq_Hz;        /* undamped natural frequency */
    double damped_freq_Hz; /* Im(lambda) / 2 pi */
    double damping_ratio;
    char name[32];
    double energy_frac[OWT_MODEL_NF]; /* kinetic-energy share per full coordinate */
};

struct owt_modal_result {
    size_t n_modes;
    struct owt_modal_mode mode[OWT_MODEL_NF];
};

/* Modes of the model at (t_s, x) (x: owt_model_n_state values; NULL = initial state),
 * sorted by frequency. OWT_E_LINALG when dgeev fails. */
int owt_modal_analyze(struct owt_model *m, double t_s, const double *x, struct owt_modal_result *r);

/* Modes of the rotating rotor in multi-blade coordinates (Coleman / MBC3, as OpenFAST's
 * MBC3): the model linearized at the initial state at n_azimuth rotor positions over one
 * revolution, each state matrix transformed to the collective / cosine / sine coordinates
 * of the edge and flap families (A_mbc = T^-1 (A T - dT/dt)), averaged, and decomposed.
 * Blade modes are then named blade_{flap,edge}_{coll,fw,bw}: collective, forward and
 * backward whirl in the fixed frame. Needs a rotor at prescribed speed (OWT_E_RANGE with the
 * rotor-speed DOF, without blades, or n_azimuth outside 3..360). */
int owt_modal_analyze_mbc(struct owt_model *m, int n_azimuth, struct owt_modal_result *r);

/* Index of the mode called name, or OWT_E_NOTFOUND. */
int owt_modal_find(const struct owt_modal_result *r, const char *name);

#endif
