/* test_aero_slopes: the analytic derivatives of the BEM element solve (bem_solve.c
 * residual_slopes, state_load_slopes: the Newton slope dR/dphi, dR/dtheta, the inductions'
 * and the loads' slopes that the warm start's prediction and the spread solve's hold use)
 * against central differences of the residual itself, on every element of the default rotor
 * at inflow angles over the windmill branch: the legacy BEM with the tabulated and with the
 * evaluated tip/hub-loss factors (the momentum and Buhl's high-induction branches) and the
 * polar BEM (AeroDyn's empirical thrust and its k' scaling): within 1e-4 relative (a wrong
 * term is off by its own size; measured <= 1e-5, the central differences' own error near
 * phi = pi/2). A point with a polar or loss-table node within the step (the one-sided
 * slopes differ there) is skipped. */
#include <math.h>
#include <stdio.h>

#include "../../src/aero/aero_impl.h"
#include "aero_fixture.h"
#include "check.h"

#define NPHI 60

static double rel(double x, double ref, double floor)
{
    double s = fabs(ref) > floor ? fabs(ref) : floor;
    return fabs(x - ref) / s;
}

static int near_node(const struct aero_polar *p, double alpha, double h)
{
    for (size_t k = 0; k < p->n; k++)
        if (fabs(p->alpha_rad[k] - alpha) <= h)
            return 1;
    return 0;
}

static int near_int(double u, double h)
{
    return fabs(u - floor(u + 0.5)) <= h;
}

/* one rotor: every element at NPHI inflow angles, three inflow states; counts the points
 * checked and those in the high-induction branch (k above k_hi) */
static void check_rotor(const char *what, const char *set, double k_hi)
{
    struct owt_cfg *cfg = NULL;
    struct owt_aero *a = aero_fixture(&cfg, set);
    if (!a)
        return;
    /* one call fills the elements' cone cosines (the polar BEM's k factor) */
    struct owt_aero_in in = {.rotor_speed_radps = 0.6, .t_s = 0.0};
    struct owt_aero_out o = {0};
    CHECK_OK(owt_aero_loads(a, &in, &o));
    const size_t n = owt_aero_n_elements(a);
    const double *r = owt_aero_element_r_m(a);
    static const double vxs[3] = {4.0, 9.0, 20.0}, ths[3] = {0.0, 0.05, 0.3};
    const double hp = 1e-6, ht = 1e-6;
    unsigned checked = 0, skipped = 0, high = 0;
    double worst[4] = {0};
    for (size_t i = 0; i < n; i++)
        for (int m = 0; m < 3; m++) {
            const double vx = vxs[m], vy = 0.75 * r[i], th = ths[m] + 0.1 * (double)i / (double)n;
            for (int p = 0; p < NPHI; p++) {
                const double phi = 0.01 + (M_PI / 2 - 0.02) * (double)p / (NPHI - 1);
                struct aero_slope_probe c, pp, pm, tp, tm;
                if (aero_element_slopes(a, i, vx, vy, th, phi, &c))
                    continue;
                if (aero_element_slopes(a, i, vx, vy, th, phi + hp, &pp) ||
                    aero_element_slopes(a, i, vx, vy, th, phi - hp, &pm) ||
                    aero_element_slopes(a, i, vx, vy, th + ht, phi, &tp) ||
                    aero_element_slopes(a, i, vx, vy, th - ht, phi, &tm))
                    continue;
                /* finite differences of R, a, a', L along phi and theta */
                const double fp[6] = {pp.R, tp.R, pp.a, tp.a, pp.ap, tp.ap},
                             fm[6] = {pm.R, tm.R, pm.a, tm.a, pm.ap, tm.ap},
                             f0[6] = {c.R, c.R, c.a, c.a, c.ap, c.ap};
                double fd[12], fw[12], bw[12], an[12], sc[12];
                for (int q = 0; q < 6; q++) {
                    const double h = q % 2 ? ht : hp;
                    fd[q] = (fp[q] - fm[q]) / (2.0 * h);
                    fw[q] = (fp[q] - f0[q]) / h;
                    bw[q] = (f0[q] - fm[q]) / h;
                    an[q] = c.d[q];
                    sc[q] = q < 2 ? 1.0 : 1e-2;
                }
                for (int l = 0; l < 3; l++) {
                    fd[6 + l] = (pp.L[l] - pm.L[l]) / (2.0 * hp);
                    fw[6 + l] = (pp.L[l] - c.L[l]) / hp;
                    bw[6 + l] = (c.L[l] - pm.L[l]) / hp;
                    an[6 + l] = c.dl[l];
                    fd[9 + l] = (tp.L[l] - tm.L[l]) / (2.0 * ht);
                    fw[9 + l] = (tp.L[l] - c.L[l]) / ht;
                    bw[9 + l] = (c.L[l] - tm.L[l]) / ht;
                    an[9 + l] = c.dlth[l];
                    sc[6 + l] = sc[9 + l] = 1e-3 * (fabs(c.L[0]) + fabs(c.L[1]) + 1.0);
                }
                /* a polar node or a loss-table node within the step: the two one-sided
                 * slopes differ there */
                int kink =
                    near_node(&a->pol[i], phi - th, 2.0 * (hp + ht)) ||
                    (a->f_tab && near_int(phi * a->f_tab_inv_rad, 2.0 * hp * a->f_tab_inv_rad));
                for (int q = 0; q < 12; q++) /* a branch switch (none expected) */
                    kink |= rel(fw[q], bw[q], sc[q]) > 1e-2;
                if (kink) {
                    skipped++;
                    continue;
                }
                checked++;
                high += c.k > k_hi;
                for (int q = 0; q < 12; q++) {
                    const double e = rel(an[q], fd[q], sc[q]);
                    const int g = q < 2 ? 0 : q < 6 ? 1 : q < 9 ? 2 : 3;
                    worst[g] = e > worst[g] ? e : worst[g];
                    CHECK_(e < 1e-4,
                           "%s element %zu phi %.4f: derivative %d %.9g vs differences %.9g", what,
                           i, phi, q, an[q], fd[q]);
                }
            }
        }
    printf("%s: %u points checked (%u in the high-induction branch), %u skipped at nodes; worst "
           "relative difference R %.1e, a and a' %.1e, loads along phi %.1e, along theta %.1e\n",
           what, checked, high, skipped, worst[0], worst[1], worst[2], worst[3]);
    CHECK(checked > 100 * n);
    CHECK(high > 10);
    CHECK(skipped < checked / 100);
    owt_aero_free(&a);
    owt_cfg_free(&cfg);
}

int main(void)
{
    check_rotor("legacy, tabulated loss", NULL, 2.0 / 3.0);
    check_rotor("legacy, evaluated loss", "prandtl_table_count=0", 2.0 / 3.0);
    check_rotor("polar", "bem_model=polar", 0.35355339059327373 / (1.0 - 0.35355339059327373));
    return CHECK_DONE();
}
