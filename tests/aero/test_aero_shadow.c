/* test_aero_shadow.c: the tower influence of the BEM rotor (aero.tower_shadow, AeroDyn's
 * TwrPotent = 1, docs/model-aero.md).
 * 1. The potential-flow velocity change at three upwind distances (2, 3, 5 tower radii on
 *    the axis) and three points off it, against the complex potential of a uniform flow past
 *    a cylinder, w = u - i v = U (1 - R^2 / zeta^2), zeta = x + i y (1e-15); nothing inside.
 * 2. The rotor with one blade pointing down in a steady uniform wind, parked (no induction):
 *    only that blade's elements below the tower top lose normal load; the other two blades
 *    and its elements above the top are unchanged to the bit. */
#include <complex.h>
#include <math.h>
#include <string.h>

#include "../../src/aero/aero_impl.h"
#include "aero_fixture.h"
#include "check.h"
#include "owt/aero.h"
#include "owt/cfg.h"
#include "owt/wind.h"

static void test_formula(void)
{
    const double R = 4.0;
    const double pts[6][2] = {{-2, 0}, {-3, 0}, {-5, 0}, {-3, 2}, {-2.5, -1.5}, {4, 1}};
    for (int k = 0; k < 6; k++) {
        double x = pts[k][0] * R, y = pts[k][1] * R, du, dv;
        aero_tower_potential(x, y, R, &du, &dv);
        double complex z = (x + I * y) / R, w = 1.0 - 1.0 / (z * z);
        double u_ref = creal(w) - 1.0, v_ref = -cimag(w);
        printf("x/R %+.1f y/R %+.1f: du %.12f (%.12f) dv %.12f (%.12f)\n", pts[k][0], pts[k][1], du,
               u_ref, dv, v_ref);
        CHECK_NEAR(du, u_ref, 1e-15);
        CHECK_NEAR(dv, v_ref, 1e-15);
        if (k < 3) /* on the axis: -1/xb^2 (a quarter, a ninth, a 25th of the wind) */
            CHECK_NEAR(du, -1.0 / (pts[k][0] * pts[k][0]), 1e-15);
    }
    double du, dv;
    aero_tower_potential(0.5, 0.5, R, &du, &dv); /* inside */
    CHECK(du == 0.0 && dv == 0.0);
}

static void loads(struct owt_aero *a, double pn[3][AERO_MAX_ELEM])
{
    struct owt_aero_in in;
    memset(&in, 0, sizeof in);
    struct owt_aero_out out;
    memset(&out, 0, sizeof out);
    static double pt[3][AERO_MAX_ELEM];
    for (int j = 0; j < 3; j++) {
        in.azimuth_rad[j] = M_PI + 2.0 * M_PI * j / 3.0; /* blade 1 down */
        in.pitch_rad[j] = 0.0;
        out.pn_Npm[j] = pn[j];
        out.pt_Npm[j] = pt[j];
    }
    owt_aero_set_exact(a, 1);
    CHECK_OK(owt_aero_loads(a, &in, &out));
}

static void test_rotor(void)
{
    struct owt_cfg *c0 = NULL, *c1 = NULL;
    struct owt_aero *a0 = aero_fixture(&c0, NULL), *a1 = aero_fixture(&c1, "tower_shadow=true");
    if (!a0 || !a1)
        return;
    struct owt_wind *w0 = NULL, *w1 = NULL;
    CHECK_OK(owt_wind_steady(12.0, 170.0, 0.0, &w0));
    CHECK_OK(owt_wind_steady(12.0, 170.0, 0.0, &w1));
    owt_aero_set_wind(a0, w0);
    owt_aero_set_wind(a1, w1);
    static double p0[3][AERO_MAX_ELEM], p1[3][AERO_MAX_ELEM];
    loads(a0, p0);
    loads(a1, p1);
    const size_t n = owt_aero_n_elements(a0);
    const double *r = owt_aero_element_r_m(a0);
    int same23 = 1, above_same = 1, below_less = 1, nbelow = 0;
    double worst = 0;
    for (size_t e = 0; e < n; e++) {
        same23 &= p0[1][e] == p1[1][e] && p0[2][e] == p1[2][e];
        const double z = 170.0 - r[e] * cos(4.0 * M_PI / 180.0);
        if (z > 164.386 + 1.0)
            above_same &= p0[0][e] == p1[0][e];
        else if (z < 164.386 - 1.0 && r[e] > 20.0) {
            nbelow++;
            below_less &= p1[0][e] < p0[0][e];
            worst = fmin(worst, p1[0][e] / p0[0][e] - 1.0);
        }
    }
    printf("blade down, 12 m/s parked: %d elements below the top lose load (largest %.2f %%)\n",
           nbelow, 100 * worst);
    CHECK(same23);
    CHECK(above_same);
    CHECK(nbelow > (int)(2 * n / 3)); /* 51 of the 58 midpoints, 27 of the 30 Gauss elements */
    CHECK(below_less);
    owt_aero_free(&a0);
    owt_aero_free(&a1);
    owt_cfg_free(&c0);
    owt_cfg_free(&c1);
}

int main(void)
{
    test_formula();
    test_rotor();
    return CHECK_DONE();
}
