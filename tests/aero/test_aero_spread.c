/* test_aero_spread: the spread solve (aero.bem_spread_hold_s, owt_aero_loads_spread)
 * against fresh solves. An element that is not due is its last solve moved linearly to the
 * call's inflow and section pitch: after a change of the hub, flap or edge velocity, the
 * rotor speed, the azimuth (moving the elements through the shear) or the pitch, its loads
 * match a re-solve of the same input to second order (the linear dependence carries the
 * aerodynamic damping). k = 1 is owt_aero_loads(). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "owt/aero.h"
#include "owt/cfg.h"
#include "owt/wind.h"

#define K 4

static double pn_s[3][1024], pt_s[3][1024], pn_e[3][1024], pt_e[3][1024];
static double fv[3][1024], ev[3][1024];

static void setup_out(struct owt_aero_out *o, double (*pn)[1024], double (*pt)[1024])
{
    memset(o, 0, sizeof *o);
    for (int j = 0; j < 3; j++) {
        o->pn_Npm[j] = pn[j];
        o->pt_Npm[j] = pt[j];
    }
}

/* config/aero.yaml with the test's settings: no torsion (the twist would move between the
 * calls compared), steady wind set below */
static struct owt_aero *rotor(struct owt_cfg **cfg, int spread)
{
    char path[1024], set[64];
    struct owt_diag d = {0};
    check_source_path(path, sizeof path, "config/aero.yaml");
    struct owt_aero *a = NULL;
    int rc = owt_cfg_load(path, cfg, &d);
    snprintf(set, sizeof set, "bem_spread_hold_s=%g", 0.01 * (spread - 1)); /* k 10 ms steps */
    if (rc == 0)
        rc = owt_cfg_set(*cfg, "torsion_passes_count=0", &d);
    if (rc == 0)
        rc = owt_cfg_set(*cfg, set, &d);
    if (rc == 0)
        rc = owt_aero_create(owt_cfg_root(*cfg), NULL, &a, &d);
    if (rc == 0)
        CHECK(owt_aero_set_call_step(a, 0.01) == spread);
    if (rc) {
        char buf[1200];
        fprintf(stderr, "%s\n", owt_diag_format(&d, buf, sizeof buf));
    }
    CHECK_OK(rc);
    return a;
}

static void set_wind(struct owt_aero *a, double v) /* steady, shear exponent 0.14 */
{
    struct owt_wind *w = NULL;
    CHECK_OK(owt_wind_steady(v, owt_aero_hub_height_m(a), 0.14, &w));
    owt_aero_set_wind(a, w);
}

int main(void)
{
    struct owt_cfg *cfg = NULL, *cfg1 = NULL;
    struct owt_aero *a = rotor(&cfg, K), *a1 = rotor(&cfg1, 1);
    if (!a || !a1)
        return CHECK_DONE();
    CHECK(owt_aero_spread_steps(a) == K);
    CHECK(owt_aero_spread_steps(a1) == 1);
    const size_t n = owt_aero_n_elements(a);
    const double *r = owt_aero_element_r_m(a), rt = owt_aero_tip_radius_m(a);
    double pitch;
    CHECK_OK(owt_aero_schedule(a, 15.0, &pitch, NULL));
    struct owt_aero_in in = {.t_s = 0.0, .rotor_speed_radps = 7.0 * M_PI / 30.0};
    for (int j = 0; j < 3; j++) {
        in.azimuth_rad[j] = 0.3 + 2.0 * M_PI * j / 3.0;
        in.pitch_rad[j] = pitch;
        in.flap_vel_mps[j] = fv[j];
        in.edge_vel_mps[j] = ev[j];
    }
    struct owt_aero_out o, oe;
    setup_out(&o, pn_s, pt_s);
    setup_out(&oe, pn_e, pt_e);

    /* k = 1: the spread call is owt_aero_loads, bit for bit */
    set_wind(a1, 15.0);
    CHECK_OK(owt_aero_loads_spread(a1, &in, 3, &o));
    owt_aero_reset(a1);
    CHECK_OK(owt_aero_loads(a1, &in, &oe));
    CHECK(o.thrust_N == oe.thrust_N && o.torque_Nm == oe.torque_Nm);

    struct {
        const char *what;
        double hub_fa, flap, edge, domega, daz_deg, dpitch_deg;
    } cases[] = {
        {"hub fore-aft +0.2 m/s", 0.2, 0, 0, 0, 0, 0},
        {"hub fore-aft -0.4 m/s", -0.4, 0, 0, 0, 0, 0},
        {"flap +0.5 m/s at the tip", 0, 0.5, 0, 0, 0, 0},
        {"edge -0.3 m/s at the tip", 0, 0, -0.3, 0, 0, 0},
        {"rotor speed +1 %", 0, 0, 0, 0.01, 0, 0},
        {"azimuth +3 deg (shear)", 0, 0, 0, 0, 3, 0},
        {"pitch +0.3 deg", 0, 0, 0, 0, 0, 0.3},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        /* the first call solves every element; the second (phase 1) solves a quarter at the
         * moved input and moves the rest from the first */
        set_wind(a, 15.0); /* and a reset */
        for (int j = 0; j < 3; j++)
            for (size_t i = 0; i < n; i++)
                fv[j][i] = ev[j][i] = 0.0;
        CHECK_OK(owt_aero_loads_spread(a, &in, 0, &o));
        const double t0 = o.thrust_N, q0 = o.torque_Nm;
        static double pn0[3][1024];
        memcpy(pn0, pn_s, sizeof pn0);
        struct owt_aero_in in2 = in;
        in2.hub_vel_fa_mps = cases[c].hub_fa;
        in2.rotor_speed_radps = in.rotor_speed_radps * (1.0 + cases[c].domega);
        for (int j = 0; j < 3; j++) {
            in2.pitch_rad[j] = pitch + cases[c].dpitch_deg * M_PI / 180.0;
            in2.azimuth_rad[j] = in.azimuth_rad[j] + cases[c].daz_deg * M_PI / 180.0;
            for (size_t i = 0; i < n; i++) {
                fv[j][i] = cases[c].flap * r[i] / rt;
                ev[j][i] = cases[c].edge * r[i] / rt;
            }
        }
        CHECK_OK(owt_aero_loads_spread(a, &in2, 1, &o));
        /* the reference: every element re-solved (exact mode 2, Brent to rounding) */
        owt_aero_set_exact(a, 2);
        CHECK_OK(owt_aero_loads(a, &in2, &oe));
        owt_aero_set_exact(a, 0);
        const double dt = oe.thrust_N - t0, dq = oe.torque_Nm - q0;
        const double et = fabs(o.thrust_N - oe.thrust_N), eq = fabs(o.torque_Nm - oe.torque_Nm);
        /* the worst held element (not due in phase 1), against its own change */
        double emax = 0.0, dmax = 0.0;
        for (int j = 0; j < 3; j++)
            for (size_t i = 0; i < n; i++) {
                if ((int)((i + (size_t)j) % K) == 1)
                    continue;
                emax = fmax(emax, fabs(pn_s[j][i] - pn_e[j][i]));
                dmax = fmax(dmax, fabs(pn_e[j][i] - pn0[j][i]));
            }
        printf("%-26s dthrust %+8.1f kN (spread %+8.1f) dtorque %+8.1f kNm (spread %+8.1f) "
               "worst held pn %.2f %% of its change\n",
               cases[c].what, dt * 1e-3, (o.thrust_N - t0) * 1e-3, dq * 1e-3,
               (o.torque_Nm - q0) * 1e-3, 100 * emax / dmax);
        /* second order: within 3 % of the change (thrust and torque), 5 % for the worst
         * element */
        CHECK(et <= 0.03 * fabs(dt) + 1e-4 * fabs(t0));
        CHECK(eq <= 0.03 * fabs(dq) + 1e-4 * fabs(q0));
        CHECK(emax <= 0.05 * dmax);
    }
    owt_aero_free(&a);
    owt_aero_free(&a1);
    owt_cfg_free(&cfg);
    owt_cfg_free(&cfg1);
    return CHECK_DONE();
}
