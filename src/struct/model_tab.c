/* model_tab.c: the blades' own rows and columns of M, C, K and f as tabulated functions of
 * the blade's azimuth (docs/model.md 3, "Blade rows as harmonics").
 *
 * Every column of a blade's A is A + B cos psi + C sin psi with constant vectors (model_kin.c
 * col_abc), its rate and B follow from psi' = w, so each entry the blade adds is a
 * trigonometric polynomial of degree <= 2 in its azimuth: M(psi), C = w C1(psi),
 * K = K0(psi) + w^2 K2(psi) + wd Kd(psi), f likewise, and the aerodynamic coefficients
 * a_k . n and a_k . e_t of each column. The five harmonics (1, cos, sin, cos 2psi, sin 2psi)
 * of every entry are fitted once at creation from the column-pair assembly
 * (mdl_blade_assemble) at five azimuths and three (w, wd), which is exact for that degree, and
 * checked at another azimuth and speed; per RHS a blade then costs five products an entry. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "model_impl.h"

#define NH 5 /* harmonics 1, cos, sin, cos 2, sin 2 */

enum { CASE_REST, CASE_W, CASE_WD, NCASE };

/* blade 0's contribution at (psi, w, wd): what mdl_blade_assemble adds, and the aerodynamic
 * coefficients summed per (DOF, span basis) */
struct b0 {
    double M[NF * NF], C[NF * NF], K[NF * NF], f[NF];
    double an[NF][4], at[NF][4];
};

static void blade0_eval(struct owt_model *m, double psi, double w, double wd, struct b0 *o)
{
    struct bcols bc;
    memset(o, 0, sizeof *o);
    mdl_blade_cols(m, 0, psi, w, wd, &bc);
    mdl_blade_assemble(m, 0, &bc, w, o->M, o->C, o->K, o->f);
    for (int k = 0; k < bc.n; k++) {
        o->an[bc.dof[k]][bc.bas[k]] += mdl_dot3(bc.a[k], bc.nrm);
        o->at[bc.dof[k]][bc.bas[k]] += mdl_dot3(bc.a[k], bc.et);
    }
}

static void harmonics(double psi, double T[NH])
{
    const double c = cos(psi), s = sin(psi);
    T[0] = 1.0;
    T[1] = c;
    T[2] = s;
    T[3] = (c - s) * (c + s);
    T[4] = 2.0 * s * c;
}

static double dot5(const double *c, const double *T)
{
    return c[0] + c[1] * T[1] + c[2] * T[2] + c[3] * T[3] + c[4] * T[4];
}

/* One packed entry (model_impl.h blade_tab h, ix) at position v. */
static void pack_put(struct blade_tab *t, int v, const double c[NH], const int idx[3])
{
    for (int h = 0; h < NH; h++)
        t->h[h][v] = c[h];
    for (int j = 0; j < 3; j++)
        t->ix[j][v] = idx[j];
}

/* The packed lists of the kinds and the aerodynamic coefficients (the coupling's block is
 * filled by mdl_tab_schur_harm): C, K0, K2, F0, F2 follow each other, the assembly at a
 * constant rotor speed evaluates them in one run. */
static void tab_pack(struct blade_tab *t)
{
    static const int order[TAB_KINDS] = {TAB_M,  TAB_C,  TAB_K0, TAB_K2,
                                         TAB_F0, TAB_F2, TAB_KD, TAB_FD};
    int v = 0;
    for (int o = 0; o < TAB_KINDS; o++) {
        const int kind = order[o];
        t->lo[kind] = v;
        for (int e = 0; e < t->n[kind]; e++)
            pack_put(t, v++, t->e[kind][e].c, t->e[kind][e].idx);
        t->hi[kind] = v;
    }
    t->lo[TAB_B_CN] = v;
    for (int a = 0; a < t->na; a++)
        pack_put(t, v++, t->a[a].cn, t->a[a].dof);
    t->hi[TAB_B_CN] = v;
    t->lo[TAB_B_CT] = v;
    for (int a = 0; a < t->na; a++)
        pack_put(t, v++, t->a[a].ct, t->a[a].dof);
    t->hi[TAB_B_CT] = v;
    t->lo[TAB_B_CPL] = t->hi[TAB_B_CPL] = v;
}

/* out[e - lo] = dot5 of the packed entries lo .. hi - 1: the same products and sums in the
 * same order as dot5 (bit for bit), two entries per SSE2 operation. */
static void eval_run(const struct blade_tab *t, const double T[NH], int lo, int hi,
                     double *restrict out)
{
    const double *restrict h0 = t->h[0], *restrict h1 = t->h[1], *restrict h2 = t->h[2],
                           *restrict h3 = t->h[3], *restrict h4 = t->h[4];
    int e = lo;
#ifdef __SSE2__
    const __m128d t1 = _mm_set1_pd(T[1]), t2 = _mm_set1_pd(T[2]), t3 = _mm_set1_pd(T[3]),
                  t4 = _mm_set1_pd(T[4]);
    for (; e + 1 < hi; e += 2) {
        __m128d s = _mm_loadu_pd(h0 + e);
        s = _mm_add_pd(s, _mm_mul_pd(_mm_loadu_pd(h1 + e), t1));
        s = _mm_add_pd(s, _mm_mul_pd(_mm_loadu_pd(h2 + e), t2));
        s = _mm_add_pd(s, _mm_mul_pd(_mm_loadu_pd(h3 + e), t3));
        s = _mm_add_pd(s, _mm_mul_pd(_mm_loadu_pd(h4 + e), t4));
        _mm_storeu_pd(out + (e - lo), s);
    }
#endif
    for (; e < hi; e++)
        out[e - lo] = h0[e] + h1[e] * T[1] + h2[e] * T[2] + h3[e] * T[3] + h4[e] * T[4];
}

/* DOF of blade j for blade 0's DOF d (edge 0, flap 3; the tower and pile DOFs stay) */
static int dof_j(int d, int j)
{
    return d < 6 ? d + j : d;
}

/* the five harmonics of samples v[k] at psi_k = 2 pi k / 5 (T[k]: their harmonics) */
static void fit5(const double v[NH], double T[NH][NH], double c[NH])
{
    for (int h = 0; h < NH; h++) {
        double s = 0.0;
        for (int k = 0; k < NH; k++)
            s += v[k] * T[k][h];
        c[h] = (h == 0 ? 1.0 : 2.0) * s / NH;
    }
}

static int add_ent(struct blade_tab *t, int kind, int row, int col, const double c[NH])
{
    int nz = 0;
    for (int h = 0; h < NH; h++)
        nz |= c[h] != 0.0;
    if (!nz)
        return 0;
    if (t->n[kind] >= TAB_MAX)
        return -1;
    struct tab_ent *e = &t->e[kind][t->n[kind]++];
    for (int j = 0; j < 3; j++)
        e->idx[j] = col < 0 ? dof_j(row, j) : dof_j(row, j) * NF + dof_j(col, j);
    memcpy(e->c, c, sizeof e->c);
    return 0;
}

/* samples of one entry of the three cases: kind's value at azimuth k (the w and wd parts as
 * differences from the case at rest) */
static double sample(struct b0 s[NCASE][NH], int kind, int k, int i)
{
    switch (kind) {
    case TAB_M:
        return s[CASE_REST][k].M[i];
    case TAB_C:
        return s[CASE_W][k].C[i];
    case TAB_K0:
        return s[CASE_REST][k].K[i];
    case TAB_K2:
        return s[CASE_W][k].K[i] - s[CASE_REST][k].K[i];
    case TAB_KD:
        return s[CASE_WD][k].K[i] - s[CASE_REST][k].K[i];
    case TAB_F0:
        return s[CASE_REST][k].f[i];
    case TAB_F2:
        return s[CASE_W][k].f[i] - s[CASE_REST][k].f[i];
    default:
        return s[CASE_WD][k].f[i] - s[CASE_REST][k].f[i];
    }
}

static void tab_eval0(const struct owt_model *m, double psi, double w, double wd, struct b0 *o)
{
    memset(o, 0, sizeof *o);
    double T[NH];
    harmonics(psi, T);
    mdl_tab_blade(m, 0, T, w, wd, o->M, o->C, o->K, o->f);
    const struct blade_tab *t = &m->tab;
    for (int a = 0; a < t->na; a++) {
        o->an[t->a[a].dof[0]][t->a[a].bas] += dot5(t->a[a].cn, T);
        o->at[t->a[a].dof[0]][t->a[a].bas] += dot5(t->a[a].ct, T);
    }
}

/* largest |difference| against the largest |value| of n numbers */
static int close_all(const double *a, const double *b, size_t n)
{
    double dmax = 0.0, vmax = 0.0;
    for (size_t i = 0; i < n; i++) {
        dmax = fmax(dmax, fabs(a[i] - b[i]));
        vmax = fmax(vmax, fabs(a[i]));
    }
    return dmax <= 1e-11 * vmax;
}

/* the check at an azimuth and speed the fit did not use (d, t: scratch) */
static int tab_check(struct owt_model *m, struct b0 *d, struct b0 *t)
{
    const double psi = 1.2345, w = 0.81, wd = 0.07;
    blade0_eval(m, psi, w, wd, d);
    tab_eval0(m, psi, w, wd, t);
    return close_all(d->M, t->M, NF * NF) && close_all(d->C, t->C, NF * NF) &&
           close_all(d->K, t->K, NF * NF) && close_all(d->f, t->f, NF) &&
           close_all(&d->an[0][0], &t->an[0][0], NF * 4) &&
           close_all(&d->at[0][0], &t->at[0][0], NF * 4);
}

static void fit_tables(struct owt_model *m, struct b0 s[NCASE][NH]);

int mdl_tab_build(struct owt_model *m)
{
    struct blade_tab *t = &m->tab;
    memset(t, 0, sizeof *t);
    if (!m->p.rotor)
        return 0;
    struct b0(*s)[NH] = malloc(NCASE * sizeof *s); /* scratch at creation only (about 25 kB) */
    if (!s)
        return OWT_E_NOMEM;
    fit_tables(m, s);
    free(s);
    return 0;
}

static void fit_tables(struct owt_model *m, struct b0 s[NCASE][NH])
{
    struct blade_tab *t = &m->tab;
    double T[NH][NH];
    for (int k = 0; k < NH; k++) {
        const double psi = 2.0 * M_PI * k / NH;
        harmonics(psi, T[k]);
        blade0_eval(m, psi, 0.0, 0.0, &s[CASE_REST][k]);
        blade0_eval(m, psi, 1.0, 0.0, &s[CASE_W][k]);
        blade0_eval(m, psi, 0.0, 1.0, &s[CASE_WD][k]);
    }
    int rc = 0;
    for (int kind = 0; kind < TAB_KINDS && rc == 0; kind++) {
        const int nent = kind >= TAB_F0 ? NF : NF * NF;
        for (int i = 0; i < nent && rc == 0; i++) {
            double v[NH], c[NH];
            for (int k = 0; k < NH; k++)
                v[k] = sample(s, kind, k, i);
            fit5(v, T, c);
            rc = add_ent(t, kind, kind >= TAB_F0 ? i : i / NF, kind >= TAB_F0 ? -1 : i % NF, c);
        }
    }
    for (int d = 0; d < NF && rc == 0; d++)
        for (int b = 0; b < 4; b++) {
            double cn[NH], ct[NH], vn[NH], vt[NH];
            for (int k = 0; k < NH; k++) {
                vn[k] = s[CASE_REST][k].an[d][b];
                vt[k] = s[CASE_REST][k].at[d][b];
            }
            fit5(vn, T, cn);
            fit5(vt, T, ct);
            int nz = 0;
            for (int h = 0; h < NH; h++)
                nz |= cn[h] != 0.0 || ct[h] != 0.0;
            if (!nz)
                continue;
            struct tab_aero *a = &t->a[t->na++];
            for (int j = 0; j < 3; j++)
                a->dof[j] = dof_j(d, j);
            a->bas = b;
            memcpy(a->cn, cn, sizeof cn);
            memcpy(a->ct, ct, sizeof ct);
        }
    if (rc == 0)
        tab_pack(t);
    t->on = rc == 0 && tab_check(m, &s[CASE_REST][0], &s[CASE_W][0]);
}

/* Blade j's entries at its harmonics T into M (NULL: not needed, the factor is kept), C, K
 * and f: kind by kind in the order of the entries, as dot5 one entry after the other did. */
void mdl_tab_blade(const struct owt_model *m, int j, const double T[5], double w, double wd,
                   double *M, double *C, double *K, double *f)
{
    const struct blade_tab *t = &m->tab;
    const int *ix = t->ix[j];
    const double w2 = w * w;
    double v[TAB_NV];
    if (M) {
        eval_run(t, T, t->lo[TAB_M], t->hi[TAB_M], v + t->lo[TAB_M]);
        for (int e = t->lo[TAB_M]; e < t->hi[TAB_M]; e++)
            M[ix[e]] += v[e];
    }
    eval_run(t, T, t->lo[TAB_C], t->hi[TAB_F2], v + t->lo[TAB_C]);
    for (int e = t->lo[TAB_C]; e < t->hi[TAB_C]; e++)
        C[ix[e]] += w * v[e];
    for (int e = t->lo[TAB_K0]; e < t->hi[TAB_K0]; e++)
        K[ix[e]] += v[e];
    for (int e = t->lo[TAB_K2]; e < t->hi[TAB_K2]; e++)
        K[ix[e]] += w2 * v[e];
    for (int e = t->lo[TAB_F0]; e < t->hi[TAB_F0]; e++)
        f[ix[e]] += v[e];
    for (int e = t->lo[TAB_F2]; e < t->hi[TAB_F2]; e++)
        f[ix[e]] += w2 * v[e];
    if (wd != 0.0) { /* the rotor's acceleration: only with the rotor-speed DOF */
        eval_run(t, T, t->lo[TAB_KD], t->hi[TAB_FD], v + t->lo[TAB_KD]);
        for (int e = t->lo[TAB_KD]; e < t->hi[TAB_KD]; e++)
            K[ix[e]] += wd * v[e];
        for (int e = t->lo[TAB_FD]; e < t->hi[TAB_FD]; e++)
            f[ix[e]] += wd * v[e];
    }
}

void mdl_tab_harmonics(double psi, double T[5])
{
    harmonics(psi, T);
}

void mdl_tab_aero_coef(const struct owt_model *m, const double T[5], double *cn, double *ct)
{
    const struct blade_tab *t = &m->tab;
    eval_run(t, T, t->lo[TAB_B_CN], t->hi[TAB_B_CN], cn);
    eval_run(t, T, t->lo[TAB_B_CT], t->hi[TAB_B_CT], ct);
}

void mdl_tab_aero(const struct owt_model *m, int j, const double *cn, const double *ct, double *f)
{
    const struct blade_tab *t = &m->tab;
    const double *sn = m->asum_n[j], *st = m->asum_t[j];
    for (int a = 0; a < t->na; a++) {
        const struct tab_aero *e = &t->a[a];
        f[e->dof[j]] += cn[a] * sn[e->bas] + ct[a] * st[e->bas];
    }
}

/* The blades' block of M (DOFs 0..5): Mc's part and the tables' M entries between blade
 * DOFs. It is constant and diagonal (|f| = |e_t| = 1, f . e_t = 0, no blade-blade coupling)
 * to rounding; mdl_tab_schur checks that (1e-13 of the diagonal) and keeps its inverse,
 * else the solve stays the full Cholesky factor. */
void mdl_tab_schur(struct owt_model *m)
{
    m->schur_on = 0;
    if (!m->tab.on)
        return;
    double Db[6 * 6];
    for (int i = 0; i < 6; i++)
        for (int k = 0; k < 6; k++)
            Db[i * 6 + k] = m->Mc[i * NF + k];
    double hmax[6 * 6] = {0};
    const struct blade_tab *t = &m->tab;
    for (int j = 0; j < 3; j++)
        for (int e = 0; e < t->n[TAB_M]; e++) {
            const int idx = t->e[TAB_M][e].idx[j], r = idx / NF, c = idx % NF;
            if (r >= 6 || c >= 6)
                continue;
            Db[r * 6 + c] += t->e[TAB_M][e].c[0];
            for (int h = 1; h < NH; h++)
                hmax[r * 6 + c] = fmax(hmax[r * 6 + c], fabs(t->e[TAB_M][e].c[h]));
        }
    for (int i = 0; i < 6; i++) {
        if (!(Db[i * 6 + i] > 0.0))
            return;
        for (int k = 0; k < 6; k++) {
            const double tol = 1e-13 * sqrt(Db[i * 6 + i] * Db[k * 6 + k]);
            if (hmax[i * 6 + k] > tol || (i != k && fabs(Db[i * 6 + k]) > tol))
                return;
        }
    }
    for (int i = 0; i < 6; i++)
        m->Dinv[i] = 1.0 / Db[i * 6 + i];
    m->schur_on = 1;
}

/* The residual's pattern (model_impl.h rpat_*): the entries of C and K the tabulated assembly
 * can make non-zero (C0, K0, the tables' C and K entries of the three blades, the rotor's
 * tower terms). The residual r = f - C qd - K q then skips the rest, in the same order: the
 * terms skipped are exact zeros. Without a rotor C and K are C0 and K0. */
void mdl_tab_pattern(struct owt_model *m)
{
    m->rpat_on = 0;
    if (m->p.rotor && !m->tab.on)
        return;
    unsigned char nz[NF * NF];
    for (int e = 0; e < NF * NF; e++)
        nz[e] =
            m->C0[e] != 0.0 || m->K0[e] != 0.0 ||
            (m->rot.on && (m->rot.C_w[e] != 0.0 || m->rot.K_w2[e] != 0.0 || m->rot.K_wd[e] != 0.0));
    if (m->p.rotor) {
        static const int kinds[] = {TAB_C, TAB_K0, TAB_K2, TAB_KD};
        for (int q = 0; q < 4; q++)
            for (int e = 0; e < m->tab.n[kinds[q]]; e++)
                for (int j = 0; j < 3; j++)
                    nz[m->tab.e[kinds[q]][e].idx[j]] = 1;
    }
    int np = 0;
    for (int a = 0; a < m->n; a++) {
        m->rpat_start[a] = np;
        for (int b = 0; b < m->n; b++)
            if (nz[m->act[a] * NF + m->act[b]])
                m->rpat_col[np++] = m->act[b];
    }
    m->rpat_start[m->n] = np;
    m->rpat_on = 1;
}

/* The M entries of the blade-tower coupling alone (MDL_M_COUPLING: what schur_factor reads). */
void mdl_tab_blade_coupling(const struct owt_model *m, int j, const double T[5], double *M)
{
    const struct blade_tab *t = &m->tab;
    const int lo = t->lo[TAB_B_CPL], hi = t->hi[TAB_B_CPL], *ix = t->ix[j];
    double v[TAB_MAX];
    eval_run(t, T, lo, hi, v);
    for (int e = lo; e < hi; e++)
        M[ix[e]] += v[e - lo];
}

/* M from the tables at the first blade's azimuth psi1 (scratch C, K, f) and its S. */
static void schur_at(struct owt_model *m, double psi1, double *M, double *C, double *K, double *f,
                     double *S)
{
    memcpy(M, m->Mc, NF * NF * sizeof *M);
    for (int j = 0; j < 3; j++) {
        double T[NH];
        harmonics(psi1 + 2.0 * M_PI * j / 3.0, T);
        mdl_tab_blade(m, j, T, 0.0, 0.0, M, C, K, f);
    }
    const int nt = m->n - 6;
    for (int a = 0; a < nt; a++)
        for (int d = 0; d < 6; d++)
            m->schur_BD[a][d] = M[m->act[6 + a] * NF + d] * m->Dinv[d];
    mdl_schur_direct(m, M, S);
}

/* The Schur complement's harmonics (model_impl.h schur_S): fitted from S at three azimuths
 * 40 deg apart (3 psi a third of a turn apart) and checked at two others (1e-12 of its
 * largest entry; otherwise S is formed from M at each factor as before). Also lists the
 * coupling entries of M (tab.cpl). */
void mdl_tab_schur_harm(struct owt_model *m)
{
    struct blade_tab *t = &m->tab;
    m->schur_harm = 0;
    t->n_cpl = 0;
    t->hi[TAB_B_CPL] = t->lo[TAB_B_CPL];
    if (!m->schur_on)
        return;
    for (int e = 0; e < t->n[TAB_M]; e++) {
        const int idx = t->e[TAB_M][e].idx[0], r = idx / NF, c = idx % NF;
        if (r >= 6 && c < 6) {
            pack_put(t, t->hi[TAB_B_CPL]++, t->e[TAB_M][e].c, t->e[TAB_M][e].idx);
            t->cpl[t->n_cpl++] = e;
        }
    }
    const int nt = m->n - 6, ns = nt * nt;
    double M[NF * NF], C[NF * NF], K[NF * NF], f[NF], S[3][(NF - 6) * (NF - 6)];
    for (int k = 0; k < 3; k++)
        schur_at(m, 2.0 * M_PI * k / 9.0, M, C, K, f, S[k]);
    for (int e = 0; e < ns; e++) {
        double s0 = 0.0, sc = 0.0, ss = 0.0;
        for (int k = 0; k < 3; k++) {
            const double a = 2.0 * M_PI * k / 3.0;
            s0 += S[k][e];
            sc += S[k][e] * cos(a);
            ss += S[k][e] * sin(a);
        }
        m->schur_S[0][e] = s0 / 3.0;
        m->schur_S[1][e] = 2.0 * sc / 3.0;
        m->schur_S[2][e] = 2.0 * ss / 3.0;
    }
    const double check[2] = {1.2345, 4.321};
    double dmax = 0.0, vmax = 0.0;
    for (int c = 0; c < 2; c++) {
        double T[NH];
        harmonics(check[c], T);
        const double c3 = T[3] * T[1] - T[4] * T[2], s3 = T[4] * T[1] + T[3] * T[2];
        schur_at(m, check[c], M, C, K, f, S[0]);
        for (int e = 0; e < ns; e++) {
            const double v = m->schur_S[0][e] + m->schur_S[1][e] * c3 + m->schur_S[2][e] * s3;
            dmax = fmax(dmax, fabs(v - S[0][e]));
            vmax = fmax(vmax, fabs(S[0][e]));
        }
    }
    m->schur_harm = dmax <= 1e-12 * vmax;
}
