/* bem.c: the blade-element momentum rotor (owt/aero.h): the inflow of every element, the
 * spread solve's schedule and holds, the quasi-static blade torsion (update_torsion) and the
 * rotor's loads. One element's solve and loads: bem_solve.c. Precone and the blade's
 * prebend enter as a local cone angle (CCBlade): the normal velocity is Vx cos(cone), loads
 * are resolved back along the rotor axis. Construction: bem_build.c. docs/model-aero.md
 * gives every choice and the accuracy against the IEA-22 steady states. */
#include "owt/aero.h"

#include <math.h>
#include <stdint.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "aero_impl.h"
#include "owt/wind.h"

#define NB AERO_NB

/* The outboard sums of the section torque, from the tip. */
struct tq_sums {
    double ax, rad, tan, mom;
};

/* The beam model's section torque about the shear centre (docs/model-aero.md, "Blade
 * torsion"): at element k, with the sums over the elements outboard (half of its own),
 *   T_k = sum w (m_aero + m_inertia) + y_s F1 - x_s F2,
 * m_aero the pitching moment per length about the reference axis (mom), m_inertia the
 * moment of the centrifugal force's part normal to the deflected axis, m W^2 r_plane sin(cone),
 * acting at the mass centre (x_cm f2 - y_cm f1) and the propeller moment W^2 (M44 - M55)
 * sin(th) cos(th); F1, F2 the internal shear force (the outboard resultant of the aerodynamic
 * and centrifugal loads) in the section's flapwise and chordwise directions at k. Element k
 * with its loads pn, pt, mom and the cos, sin of its section pitch c0, s0; the elements are
 * taken from the tip (s: the sums so far). */
static inline double beam_step(const struct owt_aero *a, size_t k, double pn, double pt, double mom,
                               double c0, double s0, struct tq_sums *s)
{
    const double w2 = a->omega2_rad2ps2;
    const double w = a->w_m[k], cc = a->cone_c_scr[k], sc = a->cone_s_scr[k];
    const double f_rad = a->mass_kgpm[k] * w2 * a->rplane_m[k]; /* centrifugal, radial */
    const double f_n = f_rad * sc; /* its part normal to the axis, along the normal of pn */
    const double mk =
        w * (mom + f_n * (a->xcm_m[k] * s0 - a->ycm_m[k] * c0) + w2 * a->dinert_kgm[k] * s0 * c0);
    /* the element's loads in rotor coordinates: axial, radial, tangential (half) */
    const double h_ax = 0.5 * w * pn * cc, h_tan = 0.5 * w * pt;
    const double h_rad = 0.5 * w * (pn * sc + f_rad);
    const double ax = s->ax + h_ax, rad = s->rad + h_rad, tan_ = s->tan + h_tan;
    /* the resultant at k: normal to the deflected axis, then the section's axes */
    const double f_norm = ax * cc + rad * sc;
    const double f1 = c0 * f_norm + s0 * tan_, f2 = s0 * f_norm - c0 * tan_;
    const double tq = s->mom + 0.5 * mk + a->ys_m[k] * f1 - a->xs_m[k] * f2;
    s->mom += mk;
    s->ax += 2.0 * h_ax;
    s->rad += 2.0 * h_rad;
    s->tan += 2.0 * h_tan;
    return tq;
}

/* The section model's torque at element k: the pitching moments outboard, half of its own. */
static inline double section_step(const struct owt_aero *a, size_t k, double mom, struct tq_sums *s)
{
    const double mw = mom * a->w_m[k], tq = s->mom + 0.5 * mw;
    s->mom += mw;
    return tq;
}

/* beam_step with the section angle's products held (aero.torsion_angle_hold_s,
 * docs/model-aero.md "Blade torsion"): tc of the element's hold, refreshed by
 * beam_angle_refresh; ys f1 - xs f2 = tc0 f_norm + tc1 tan. */
static inline double beam_step_held(const struct owt_aero *a, size_t k, double pn, double pt,
                                    double mom, const double tc[4], struct tq_sums *s)
{
    const double w2 = a->omega2_rad2ps2;
    const double w = a->w_m[k], cc = a->cone_c_scr[k], sc = a->cone_s_scr[k];
    const double f_rad = a->mass_kgpm[k] * w2 * a->rplane_m[k]; /* centrifugal, radial */
    const double f_n = f_rad * sc;
    const double mk = w * (mom + f_n * tc[2] + w2 * tc[3]);
    const double h_ax = 0.5 * w * pn * cc, h_tan = 0.5 * w * pt;
    const double h_rad = 0.5 * w * (pn * sc + f_rad);
    const double ax = s->ax + h_ax, rad = s->rad + h_rad, tan_ = s->tan + h_tan;
    const double f_norm = ax * cc + rad * sc;
    const double tq = s->mom + 0.5 * mk + tc[0] * f_norm + tc[1] * tan_;
    s->mom += mk;
    s->ax += 2.0 * h_ax;
    s->rad += 2.0 * h_rad;
    s->tan += 2.0 * h_tan;
    return tq;
}

/* cos, sin of element i's section pitch twist + pitch - t (cpj, spj: of the pitch): twist +
 * pitch by the angle sum, the elastic twist t (|t| <= 0.3 rad) by its series (error < 2e-9) */
static inline void section_angle(const struct owt_aero *a, size_t i, double cpj, double spj,
                                 double t, double *c0, double *s0)
{
    const double cr = a->cos_tw[i] * cpj - a->sin_tw[i] * spj,
                 sr = a->sin_tw[i] * cpj + a->cos_tw[i] * spj;
    const double t2 = t * t;
    const double ct = 1.0 + t2 * (-0.5 + t2 * (1.0 / 24.0 - t2 / 720.0)),
                 st = t * (1.0 + t2 * (-1.0 / 6.0 + t2 * (1.0 / 120.0 - t2 / 5040.0)));
    *c0 = cr * ct + sr * st;
    *s0 = sr * ct - cr * st;
}

/* The held products of beam_step_held at element i's section angle (c0, s0). */
static inline void beam_angle_refresh(const struct owt_aero *a, size_t i, double c0, double s0,
                                      double tc[4])
{
    tc[0] = a->ys_m[i] * c0 - a->xs_m[i] * s0;
    tc[1] = a->ys_m[i] * s0 + a->xs_m[i] * c0;
    tc[2] = a->xcm_m[i] * s0 - a->ycm_m[i] * c0;
    tc[3] = a->dinert_kgm[i] * s0 * c0;
}

/* The twist at element k from the section torque tq_k, integrating T / GJ from the root (tw:
 * the integral to k's inner edge, advanced). A stalled or reversed blade far from any
 * operating point can drive the fixed point somewhere unphysical: the twist is bounded to
 * +-0.3 rad (17 deg). */
static inline double twist_step(const struct owt_aero *a, size_t k, double tq_k, double *tw)
{
    const double inc = a->w_m[k] * tq_k / a->gj_Nm2[k], t = *tw + 0.5 * inc;
    *tw += inc;
    return t > 0.3 ? 0.3 : t < -0.3 ? -0.3 : t;
}

/* Blade j's twist from the section torque tq. */
static void twist_integral(struct owt_aero *a, int j, const double *tq)
{
    double tw = 0.0;
    for (size_t k = 0; k < a->n; k++)
        a->tors_rad[j][k] = twist_step(a, k, tq[k], &tw);
}

/* Static torsion of one blade from the loads of a pass in the scratch (pitching moments;
 * the beam model also pn, pt and the section angles): the torque carried at each element,
 * then the twist. */
static void update_torsion(struct owt_aero *a, int j)
{
    double *tq = a->mom_Nmpm + a->n; /* scratch: section torque */
    struct tq_sums s = {0};
    for (size_t k = a->n; k-- > 0;)
        tq[k] = a->tors_beam ? beam_step(a, k, a->pn_scr[k], a->pt_scr[k], a->mom_Nmpm[k],
                                         a->th_c_scr[k], a->th_s_scr[k], &s)
                             : section_step(a, k, a->mom_Nmpm[k], &s);
    twist_integral(a, j, tq);
}

/* A held element's loads moved from its solve by (dvx, dvy, dtheta). */
static inline void hold_apply(const double L0[3], const double jac[9], double dx, double dy,
                              double dth, double L[3])
{
    for (int k = 0; k < 3; k++)
        L[k] = L0[k] + jac[3 * k] * dx + jac[3 * k + 1] * dy + jac[3 * k + 2] * dth;
}

/* Finite inputs, else OWT_E_RANGE. */
static int aero_in_check(const struct owt_aero_in *in)
{
    if (!isfinite(in->t_s) || !isfinite(in->rotor_speed_radps) || !isfinite(in->hub_disp_fa_m) ||
        !isfinite(in->hub_vel_fa_mps) || !isfinite(in->hub_vel_ss_mps))
        return OWT_E_RANGE;
    for (int j = 0; j < NB; j++)
        if (!isfinite(in->azimuth_rad[j]) || !isfinite(in->pitch_rad[j]))
            return OWT_E_RANGE;
    return 0;
}

/* Induction only for a turning rotor: the momentum balance is the rotor's, and with the
 * rotor parked or idling the tangential inflow of an element is its own edgewise velocity,
 * whose sign flips every half cycle (a per-element switch there pumped the edge mode,
 * docs/model-aero.md). Weight by the tip-speed ratio: none at or below
 * induction_off_tsr_ratio, all from induction_full_tsr_ratio, smoothstep between. */
static double induction_weight(const struct owt_aero *a, double omega_radps, double u_hub_mps)
{
    double lam = fabs(omega_radps) * a->r_tip_m / fmax(fabs(u_hub_mps), 1.0);
    double x = (lam - a->ind_tsr_off) / (a->ind_tsr_full - a->ind_tsr_off);
    return x <= 0.0 ? 0.0 : x >= 1.0 ? 1.0 : x * x * (3.0 - 2.0 * x);
}

/* Potential flow round the tower at the element's height (undeformed tower axis; the
 * free-stream u there scales the change) added to the sampled wind uvw at the element's
 * position (px, py, pz) from the apex. */
static void tower_shadow(const struct owt_aero *a, double px, double py, double pz, double uvw[3],
                         double zk_max)
{
    double zk = (pz - a->twr_z0_m) / a->twr_dz_m;
    if (zk >= 0.0 && zk <= zk_max) { /* zk_max: twr_n - 1 */
        size_t k = (size_t)zk;
        if (k + 1 >= a->twr_n)
            k = a->twr_n - 2;
        double f = zk - (double)k, R = a->twr_R_m[k] + f * (a->twr_R_m[k + 1] - a->twr_R_m[k]);
        double du, dv;
        aero_tower_potential(a->hub_x_m + px, py, R, &du, &dv);
        uvw[1] += dv * uvw[0];
        uvw[0] += du * uvw[0];
    }
}

/* The inflow of blade j's elements without induction into the scratch: normal vx_scr[i],
 * tangential vx_scr[n + i], and the cosine of the deflected local cone cone_c_scr[i]. The
 * elements' positions first, then the wind at all of them in one batch. */
static void blade_inflow(struct owt_aero *a, const struct owt_aero_in *in, int j)
{
    const size_t n = a->n;
    double *vxs = a->vx_scr, *vys = a->vx_scr + n, *cone_c = a->cone_c_scr;
    double *xw = a->pos_scr, *pxs = xw + n, *pys = pxs + n, *pzs = pys + n;
    const double ct = a->cos_tilt, st = a->sin_tilt, omega = in->rotor_speed_radps;
    double sp = sin(in->azimuth_rad[j]), cp = cos(in->azimuth_rad[j]);
    /* rotor axis n = (ct, 0, -st) (tilt nose up), radial er and tangential et (rotation) in
     * the rotor plane; without tilt er = (0, -sin, cos), et = (0, -cos, -sin) */
    double erx = st * cp, ery = -sp, erz = ct * cp;
    double etx = -st * sp, ety = -cp, etz = -ct * sp;
    const double *fv = in->flap_vel_mps[j], *ev = in->edge_vel_mps[j];
    const double *fd = a->defl_geom ? in->flap_disp_m[j] : NULL;
    const double *fs = a->defl_geom ? in->flap_slope_rad[j] : NULL;
    const double hub_z = a->hub_height_m, hub_x = in->hub_disp_fa_m;
    for (size_t i = 0; i < n; i++) {
        double rp = a->rplane_m[i];
        /* element: apex + (x_m + flap) n + rp er, from the tower axis (hub_x_m) */
        double xa = a->x_m[i] + (fd ? fd[i] : 0.0);
        double px = xa * ct + rp * erx;
        pxs[i] = px;
        pys[i] = rp * ery;
        pzs[i] = hub_z - xa * st + rp * erz;
        xw[i] = hub_x + px;
    }
    owt_wind_sample_n(a->wind, in->t_s, n, xw, pys, pzs, a->uvw_scr);
    /* the hub's share of each relative velocity, the same for every element (the products
     * the expressions below had per element, so the same bits) */
    const double hax = in->hub_vel_fa_mps * ct, hrx = in->hub_vel_fa_mps * erx,
                 hry = in->hub_vel_ss_mps * ery, hty = in->hub_vel_ss_mps * ety,
                 htx = in->hub_vel_fa_mps * etx;
    const double zk_max = (double)(a->twr_n - 1);
    if (a->twr_shadow)
        for (size_t i = 0; i < n; i++)
            tower_shadow(a, pxs[i], pys[i], pzs[i], a->uvw_scr + 3 * i, zk_max);
    size_t i = 0;
#ifdef __SSE2__
    /* two elements a time, each lane the arithmetic of the loop below (the same bits) */
    const __m128d v_ct = _mm_set1_pd(ct), v_st = _mm_set1_pd(st), v_erx = _mm_set1_pd(erx),
                  v_ery = _mm_set1_pd(ery), v_erz = _mm_set1_pd(erz), v_etx = _mm_set1_pd(etx),
                  v_ety = _mm_set1_pd(ety), v_etz = _mm_set1_pd(etz), v_om = _mm_set1_pd(omega),
                  v_hax = _mm_set1_pd(hax), v_hrx = _mm_set1_pd(hrx), v_hry = _mm_set1_pd(hry),
                  v_hty = _mm_set1_pd(hty), v_htx = _mm_set1_pd(htx), one = _mm_set1_pd(1.0),
                  zero = _mm_setzero_pd();
    for (; i + 2 <= n; i += 2) {
        const double *w0 = a->uvw_scr + 3 * i;
        const __m128d u = _mm_set_pd(w0[3], w0[0]), v = _mm_set_pd(w0[4], w0[1]),
                      w = _mm_set_pd(w0[5], w0[2]);
        const __m128d fvi = fv ? _mm_loadu_pd(fv + i) : zero,
                      evi = ev ? _mm_loadu_pd(ev + i) : zero;
        const __m128d vax = _mm_sub_pd(
            _mm_sub_pd(_mm_sub_pd(_mm_mul_pd(u, v_ct), _mm_mul_pd(w, v_st)), v_hax), fvi);
        const __m128d vrad =
            _mm_sub_pd(_mm_sub_pd(_mm_add_pd(_mm_add_pd(_mm_mul_pd(u, v_erx), _mm_mul_pd(v, v_ery)),
                                             _mm_mul_pd(w, v_erz)),
                                  v_hrx),
                       v_hry);
        const __m128d vtan = _mm_sub_pd(
            _mm_add_pd(
                _mm_add_pd(_mm_add_pd(_mm_mul_pd(v_om, _mm_loadu_pd(a->rplane_m + i)), evi), v_hty),
                v_htx),
            _mm_add_pd(_mm_add_pd(_mm_mul_pd(u, v_etx), _mm_mul_pd(v, v_ety)),
                       _mm_mul_pd(w, v_etz)));
        __m128d cc = _mm_loadu_pd(a->cos_cone + i), sc = _mm_loadu_pd(a->sin_cone + i);
        if (fs) {
            const __m128d f = _mm_loadu_pd(fs + i);
            const __m128d inv = _mm_div_pd(one, _mm_sqrt_pd(_mm_add_pd(one, _mm_mul_pd(f, f))));
            const __m128d c2 = _mm_mul_pd(_mm_add_pd(cc, _mm_mul_pd(f, sc)), inv);
            sc = _mm_mul_pd(_mm_sub_pd(sc, _mm_mul_pd(f, cc)), inv);
            cc = c2;
        }
        _mm_storeu_pd(cone_c + i, cc);
        _mm_storeu_pd(a->cone_s_scr + i, sc);
        _mm_storeu_pd(vxs + i, _mm_add_pd(_mm_mul_pd(vax, cc), _mm_mul_pd(vrad, sc)));
        _mm_storeu_pd(vys + i, vtan);
    }
#endif
    for (; i < n; i++) {
        double rp = a->rplane_m[i], *uvw = a->uvw_scr + 3 * i;
        /* air velocity relative to the moving blade: axial (along n), radial, tangential */
        double vax = uvw[0] * ct - uvw[2] * st - hax - (fv ? fv[i] : 0.0);
        double vrad = uvw[0] * erx + uvw[1] * ery + uvw[2] * erz - hrx - hry;
        double vtan = omega * rp + (ev ? ev[i] : 0.0) + hty + htx -
                      (uvw[0] * etx + uvw[1] * ety + uvw[2] * etz);
        /* normal to the coned blade (downwind-ish) and tangential inflow; the flap slope s
         * turns the element and its normal back toward n by atan(s): the local cone becomes
         * cone - atan(s), exactly (the blade straightens under load: at rated the IEA-22 tip
         * deflects ~21 m downwind, more than its 17 m of cone and prebend) */
        double cc = a->cos_cone[i], sc = a->sin_cone[i];
        if (fs) {
            const double inv = 1.0 / sqrt(1.0 + fs[i] * fs[i]);
            double c2 = (cc + fs[i] * sc) * inv, s2 = (sc - fs[i] * cc) * inv;
            cc = c2, sc = s2;
        }
        cone_c[i] = cc;
        a->cone_s_scr[i] = sc;
        vxs[i] = vax * cc + vrad * sc;
        vys[i] = vtan;
    }
}

/* The spread's slot of blade j's element 0: element i of blade j is solved in the calls whose
 * phase is (i + spread_slot0(k, j)) mod k. The blades are shifted by one element for k up
 * to 5 (every phase takes about n/k elements of each blade) and by a third of k beyond, so
 * that with k above the n elements of a blade the 3n elements still cover the k phases
 * evenly (at most ceil(3n/k) solves in a call; shifted by one, the phases past n + 2
 * would solve none and the others three). */
static inline int spread_slot0(int k_sp, int j)
{
    return j * (k_sp / NB > 1 ? k_sp / NB : 1);
}

/* What the passes of one call share. */
struct loads_pass {
    struct bem_ctx c;
    double s_ind;
    int phase;  /* < 0: every element solved; else the spread's share due this call */
    int spread; /* the spread solve: keep the holds */
    int all;    /* solve every element (first call after a reset, exact mode, phase < 0) */
    double cos_pitch, sin_pitch; /* of the blade (beam torsion) */
    double thrust_N, torque_Nm;
    unsigned bad;
};

/* Element i's loads to the rotor's and to out (pn_out, pt_out may be NULL). */
static inline void loads_out(const struct owt_aero *a, struct loads_pass *p, size_t i, double pn,
                             double pt, double *pn_out, double *pt_out)
{
    if (pn_out)
        pn_out[i] = pn;
    if (pt_out)
        pt_out[i] = pt;
    p->thrust_N += a->w_m[i] * pn * a->cone_c_scr[i]; /* along n, from the deflected normal */
    p->torque_Nm += a->w_m[i] * pt * a->rplane_m[i];
}

/* One torsion pass over blade j (the inflow of blade_inflow): the share of the elements due
 * is solved in the first pass, every other load is its hold moved linearly (also by the
 * twist of the passes); the loads go to the torsion's scratch. The last pass adds the
 * blade's loads to the rotor's and to out. */
static void blade_pass(struct owt_aero *a, struct owt_aero_out *out, struct loads_pass *p, int j,
                       double pitch_rad, int ps, int last)
{
    const double *vxs = a->vx_scr, *vys = a->vx_scr + a->n;
    const int k_sp = a->spread_k;
    const double *tors_rad = a->tors_rad[j];
    int res = spread_slot0(k_sp, j) % k_sp; /* element i's slot, counted (not divided) */
    for (size_t i = 0; i < a->n; i++) {
        double L[3];
        struct aero_hold *ho = &a->hold[j][i];
        int b = 0;
        const double theta = a->twist_rad[i] + pitch_rad - tors_rad[i];
        const int due = res == p->phase;
        if (++res == k_sp)
            res = 0;
        if (!p->all && (ps > 0 || !due)) {
            hold_apply(ho->L, ho->jac, vxs[i] - ho->vx, vys[i] - ho->vy, theta - ho->th, L);
        } else {
            const int keep = p->spread && (p->all ? last : 1);
            b = aero_solve_element(a, &p->c, j, i, vxs[i], vys[i], theta, p->s_ind, L,
                                   keep ? ho->jac : NULL);
            if (keep) {
                memcpy(ho->L, L, sizeof ho->L);
                ho->vx = vxs[i];
                ho->vy = vys[i];
                ho->th = theta;
            }
        }
        a->mom_Nmpm[i] = L[2];
        if (a->tors_beam) {
            a->pn_scr[i] = L[0];
            a->pt_scr[i] = L[1];
            section_angle(a, i, p->cos_pitch, p->sin_pitch, tors_rad[i], &a->th_c_scr[i],
                          &a->th_s_scr[i]);
        }
        if (last) {
            p->bad += (unsigned)b;
            loads_out(a, p, i, L[0], L[1], out->pn_Npm[j], out->pt_Npm[j]);
        }
    }
}

/* The spread's passes of blade j when its last pass gives the loads only (aero_loads_core):
 * the elements due this call solved (in the order of the elements), then each torsion pass
 * from the tip with the torque (every load but the fresh solves' in the first pass its hold
 * moved linearly: the pass, beam_torque and the hold loop in one), the twist integral from
 * the root and, after the last update, the loads at that twist from their holds, in the
 * same loop. The arithmetic of blade_pass and update_torsion, element by element. A hold
 * moved linearly is (L0 + jac_x dvx + jac_y dvy) + jac_th dtheta, evaluated left to right:
 * the part in brackets, the same in every pass of the call, is made once (in the first
 * pass, into the scratch hb) and each pass adds its own twist's term, the same bits. */
static void spread_passes(struct owt_aero *a, struct owt_aero_out *out, struct loads_pass *p, int j,
                          double pitch_rad, int updates)
{
    const size_t n = a->n;
    const double *vxs = a->vx_scr, *vys = a->vx_scr + n;
    const int k_sp = a->spread_k, beam = a->tors_beam;
    double *tors_rad = a->tors_rad[j], *tq = a->mom_Nmpm + n;
    /* the holds moved to this call's inflow: pn, pt, moment (scratch of blade_pass) */
    double *hb0 = a->pn_scr, *hb1 = a->pt_scr, *hb2 = a->mom_Nmpm;
    const int first = ((p->phase - spread_slot0(k_sp, j)) % k_sp + k_sp) % k_sp; /* slot = phase */
    for (size_t i = (size_t)first; i < n; i += (size_t)k_sp) {
        struct aero_hold *ho = &a->hold[j][i];
        const double theta = a->twist_rad[i] + pitch_rad - tors_rad[i];
        double L[3];
        p->bad += (unsigned)aero_solve_element(a, &p->c, j, i, vxs[i], vys[i], theta, p->s_ind, L,
                                               ho->jac);
        memcpy(ho->L, L, sizeof ho->L);
        ho->vx = vxs[i];
        ho->vy = vys[i];
        ho->th = theta;
    }
    /* the section angle's products held (torsion_angle_hold_s): blade j refreshes them in
     * the calls (tors_call + slot) mod k = 0, the blades a third of k apart, and in its first
     * call of the spread after a reset; in a refresh the passes after the first keep them */
    const int k_ang = a->tors_angle_k, held = beam && k_ang > 1;
    int refresh = 0;
    if (held) {
        refresh = !a->tc_ok[j] ||
                  (a->tors_call + (unsigned)spread_slot0(k_ang, j)) % (unsigned)k_ang == 0;
        a->tc_ok[j] = 1;
    }
    for (int u = 0; u < updates; u++, refresh = 0) {
        struct tq_sums s = {0};
        int res = (int)((n - 1 + (size_t)spread_slot0(k_sp, j)) % (size_t)k_sp); /* counted down */
        for (size_t k = n; k-- > 0;) {
            const struct aero_hold *ho = &a->hold[j][k];
            const double *jac = ho->jac;
            const double dth = a->twist_rad[k] + pitch_rad - tors_rad[k] - ho->th;
            double L[3];
            if (u == 0) {
                const double dx = vxs[k] - ho->vx, dy = vys[k] - ho->vy;
                hb0[k] = ho->L[0] + jac[0] * dx + jac[1] * dy;
                hb1[k] = ho->L[1] + jac[3] * dx + jac[4] * dy;
                hb2[k] = ho->L[2] + jac[6] * dx + jac[7] * dy;
            }
            if (u == 0 && res == p->phase) {
                memcpy(L, ho->L, sizeof L);
            } else {
                L[0] = hb0[k] + jac[2] * dth;
                L[1] = hb1[k] + jac[5] * dth;
                L[2] = hb2[k] + jac[8] * dth;
            }
            res = res == 0 ? k_sp - 1 : res - 1;
            if (held) {
                double *tc = a->hold[j][k].tc;
                if (refresh) {
                    double c0, s0;
                    section_angle(a, k, p->cos_pitch, p->sin_pitch, tors_rad[k], &c0, &s0);
                    beam_angle_refresh(a, k, c0, s0, tc);
                }
                tq[k] = beam_step_held(a, k, L[0], L[1], L[2], tc, &s);
            } else if (beam) {
                double c0, s0;
                section_angle(a, k, p->cos_pitch, p->sin_pitch, tors_rad[k], &c0, &s0);
                tq[k] = beam_step(a, k, L[0], L[1], L[2], c0, s0, &s);
            } else {
                tq[k] = section_step(a, k, L[2], &s);
            }
        }
        if (u + 1 < updates) {
            twist_integral(a, j, tq);
            continue;
        }
        double tw = 0.0, *pn_out = out->pn_Npm[j], *pt_out = out->pt_Npm[j];
        for (size_t k = 0; k < n; k++) {
            const struct aero_hold *ho = &a->hold[j][k];
            const double t = twist_step(a, k, tq[k], &tw);
            const double dth = a->twist_rad[k] + pitch_rad - t - ho->th;
            tors_rad[k] = t;
            loads_out(a, p, k, hb0[k] + ho->jac[2] * dth, hb1[k] + ho->jac[5] * dth, pn_out,
                      pt_out);
        }
    }
}

/* phase < 0: every element solved (owt_aero_loads); else the spread solve
 * (owt_aero_loads_spread): element i of blade j is solved when its slot is the phase, the
 * others are their hold moved linearly to this call's inflow and section pitch. */
static int aero_loads_core(struct owt_aero *a, const struct owt_aero_in *in,
                           struct owt_aero_out *out, int phase)
{
    int rc = aero_in_check(in);
    if (rc)
        return rc;
    struct loads_pass p = {.c = {.tip_loss = a->tip_loss,
                                 .hub_loss = a->hub_loss,
                                 .polar = a->bem_polar,
                                 .xtol = a->exact ? 0.0 : 1e-10},
                           .phase = phase};
    double uvw[3];
    owt_wind_sample(a->wind, in->t_s, in->hub_disp_fa_m, 0.0, a->hub_height_m, uvw);
    out->hub_wind_mps = uvw[0];
    p.s_ind = induction_weight(a, in->rotor_speed_radps, uvw[0]);
    /* spread: the first call after a reset (and exact mode) solves every element */
    p.spread = phase >= 0;
    p.all = !p.spread || !a->have_prev || a->exact;
    a->omega2_rad2ps2 = in->rotor_speed_radps * in->rotor_speed_radps;
    for (int j = 0; j < NB; j++) {
        blade_inflow(a, in, j);
        /* Torsion passes: each solves the blade with the twist of the previous pass (the
         * first with the previous call's), then updates the twist from the moments. Exact
         * mode 1, and the first call after a reset (the twist starts from zero, not from the
         * previous call's), converge the twist; otherwise the configured passes. */
        const int passes =
            a->torsion_passes > 0
                ? (a->exact == 1 || !a->have_prev ? AERO_EXACT_PASSES : a->torsion_passes)
                : 1;
        p.cos_pitch = a->tors_beam ? cos(in->pitch_rad[j]) : 1.0;
        p.sin_pitch = a->tors_beam ? sin(in->pitch_rad[j]) : 0.0;
        /* With the spread every load of a pass after the first is its hold moved linearly:
         * the last pass gives the loads at the twist of the pass before, and the update
         * after it is not made (the next call starts from that twist; docs/model-aero.md
         * "Spread solve") */
        if (p.spread && !p.all && a->torsion_passes > 0 && passes > 1) {
            spread_passes(a, out, &p, j, in->pitch_rad[j], passes - 1);
            continue;
        }
        a->tc_ok[j] = 0; /* the held section angle is refreshed in the next spread call */
        for (int ps = 0; ps < passes; ps++) {
            blade_pass(a, out, &p, j, in->pitch_rad[j], ps, ps + 1 == passes);
            if (a->torsion_passes > 0)
                update_torsion(a, j);
        }
    }
    a->have_prev = 1;
    a->tors_call++;
    out->thrust_N = p.thrust_N;
    out->torque_Nm = p.torque_Nm;
    out->power_W = p.torque_Nm * in->rotor_speed_radps;
    out->unconverged = p.bad;
    out->iterations = p.c.evals;
    return 0;
}

int owt_aero_loads(struct owt_aero *a, const struct owt_aero_in *in, struct owt_aero_out *out)
{
    return aero_loads_core(a, in, out, -1);
}

/* The calls a quantity is held for at most hold_s: k = 1 + round(hold / step). An element
 * solved every k calls is held k - 1 steps: the largest age of a solve, not k steps, is what
 * sets the spread's accuracy (docs/model-aero.md "Spread solve"); hold <= 1 s (the keys'
 * bound), k capped for a step far below 1 us. */
static int hold_calls(double hold_s, double step_s)
{
    const double k = 1.0 + floor(hold_s / step_s + 0.5);
    return k < 1.0 ? 1 : k > 1e6 ? 1000000 : (int)k;
}

int owt_aero_set_call_step(struct owt_aero *a, double step_s)
{
    if (!(step_s > 0.0) || !isfinite(step_s))
        return OWT_E_RANGE;
    a->spread_k = hold_calls(a->spread_hold_s, step_s);
    /* the same rule for the torsion's held section angle (torsion_angle_hold_s) */
    a->tors_angle_k = hold_calls(a->tors_angle_hold_s, step_s);
    return a->spread_k;
}

int owt_aero_spread_steps(const struct owt_aero *a)
{
    return a->spread_k;
}

int owt_aero_loads_spread(struct owt_aero *a, const struct owt_aero_in *in, unsigned phase,
                          struct owt_aero_out *out)
{
    if (a->spread_k <= 1)
        return aero_loads_core(a, in, out, -1);
    return aero_loads_core(a, in, out, (int)(phase % (unsigned)a->spread_k));
}

void owt_aero_set_exact(struct owt_aero *a, int exact)
{
    a->exact = exact == 1 || exact == 2 ? exact : 0;
}

const double *owt_aero_torsion_rad(const struct owt_aero *a, int blade)
{
    return (blade >= 0 && blade < NB) ? a->tors_rad[blade] : NULL;
}

/* ---- schedule, generator ------------------------------------------------------------ */

double aero_interp(const double *x, const double *y, size_t n, double v)
{
    if (v <= x[0])
        return y[0];
    if (v >= x[n - 1])
        return y[n - 1];
    size_t i = 0;
    while (i + 2 < n && x[i + 1] < v)
        i++;
    double f = (v - x[i]) / (x[i + 1] - x[i]);
    return y[i] + f * (y[i + 1] - y[i]);
}

int owt_aero_schedule(const struct owt_aero *a, double wind_mps, double *pitch_rad,
                      double *rotor_speed_radps)
{
    if (!isfinite(wind_mps))
        return OWT_E_RANGE;
    if (pitch_rad)
        *pitch_rad = aero_interp(a->s_wind_mps, a->s_pitch_rad, a->ns, wind_mps);
    if (rotor_speed_radps)
        *rotor_speed_radps = aero_interp(a->s_wind_mps, a->s_omega_radps, a->ns, wind_mps);
    return 0;
}

double owt_aero_gen_efficiency_ratio(const struct owt_aero *a)
{
    return a->gen_eff;
}

double owt_aero_gen_torque_Nm(const struct owt_aero *a, double rotor_speed_radps)
{
    double w = rotor_speed_radps > 0.0 ? rotor_speed_radps : 0.0;
    double t = a->gen_k_Nms2 * w * w;
    return t < a->gen_rated_Nm ? t : a->gen_rated_Nm;
}

/* ---- accessors ---------------------------------------------------------------------- */

size_t owt_aero_n_elements(const struct owt_aero *a)
{
    return a->n;
}
const double *owt_aero_element_r_m(const struct owt_aero *a)
{
    return a->r_m;
}
const double *owt_aero_element_w_m(const struct owt_aero *a)
{
    return a->w_m;
}
double owt_aero_tip_radius_m(const struct owt_aero *a)
{
    return a->r_tip_m;
}
double owt_aero_hub_radius_m(const struct owt_aero *a)
{
    return a->r_hub_m;
}
double owt_aero_hub_height_m(const struct owt_aero *a)
{
    return a->hub_height_m;
}
const struct owt_wind *owt_aero_wind(const struct owt_aero *a)
{
    return a->wind;
}

void owt_aero_reset(struct owt_aero *a)
{
    a->have_prev = 0;
    a->tors_call = 0;
    for (int j = 0; j < NB; j++) {
        a->tc_ok[j] = 0;
        for (size_t i = 0; i < a->n; i++) {
            a->tors_rad[j][i] = 0.0;
            a->warm[j][i].phi_rad = -1.0;
        }
    }
}

void owt_aero_set_wind(struct owt_aero *a, struct owt_wind *w)
{
    owt_wind_free(&a->wind);
    a->wind = w;
    owt_aero_reset(a);
}

void aero_tower_potential(double x_m, double y_m, double r_m, double *du, double *dv)
{
    const double xb = x_m / r_m, yb = y_m / r_m, q = xb * xb + yb * yb;
    if (!(q > 1.0)) { /* inside the tower: no potential-flow value */
        *du = *dv = 0.0;
        return;
    }
    const double den = q * q;
    *du = (-xb * xb + yb * yb) / den;
    *dv = (-2.0 * xb * yb) / den;
}
