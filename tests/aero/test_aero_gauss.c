/* test_aero_gauss.c: the rotor on fewer, Gauss-weighted blade elements
 * (aero.gauss_panels_count, gauss_points_count, owt/aero.h) against the 58 station
 * midpoints (gauss_panels_count = 0) of config/aero.yaml's rotor: the full rotor of the simulator (shaft tilt, precone and
 * prebend, tower shadow, torsion, Prandtl tip and hub loss), rigid, in steady uniform wind
 * on the OpenFAST schedule (pitch, rotor speed) at 5, 8, 11, 15, 20 and 25 m/s, exact
 * solves, each quantity the mean over one revolution (36 azimuths): thrust, torque and the
 * blade-1 root moments out of plane and in plane (from pn and pt, arm from the root).
 * The layout of docs/model-aero.md "Gauss elements" (6 panels of 5 points: 30 elements, the
 * default) stays within the bound measured for it (% of the 58-station value, worst speed and
 * quantity; the rule is 1 %). (The coupled turbulent case decides the layout:
 * 6 x 4, 0.29 % here, is 1.0 % in nacelle side-side acceleration over 600 s; test_spread.) With arguments ("key=value key=value" each) it prints
 * the same table for those layouts and asserts nothing. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "aero_fixture.h"
#include "check.h"
#include "owt/aero.h"
#include "owt/wind.h"

#define NAZ 36
#define NSPEED 6

static const double speeds_mps[NSPEED] = {5, 8, 11, 15, 20, 25};

/* the full rotor of the simulator: the fixture's reference switches set back */
static struct owt_aero *rotor(struct owt_cfg **cfg, const char *layout)
{
    struct owt_aero *a = aero_fixture(cfg, "shaft_tilt_deg=6");
    struct owt_diag d = {0};
    if (!a)
        return NULL;
    owt_aero_free(&a);
    CHECK_OK(owt_cfg_set(*cfg, "tower_shadow=true", &d));
    for (const char *p = layout; p && *p;) {
        char kv[64];
        size_t n = strcspn(p, " ");
        if (n >= sizeof kv)
            n = sizeof kv - 1;
        memcpy(kv, p, n);
        kv[n] = 0;
        CHECK_OK(owt_cfg_set(*cfg, kv, &d));
        p += n;
        p += strspn(p, " ");
    }
    CHECK_OK(owt_aero_create(owt_cfg_root(*cfg), NULL, &a, &d));
    return a;
}

/* mean thrust, torque, blade-1 root moments (out of plane, in plane) at each speed */
static int loads(struct owt_aero *a, double q[NSPEED][4])
{
    const size_t n = owt_aero_n_elements(a);
    const double *r = owt_aero_element_r_m(a), *w = owt_aero_element_w_m(a);
    const double rh = owt_aero_hub_radius_m(a);
    static double pn[3][1024], pt[3][1024];
    owt_aero_set_exact(a, 1);
    for (int s = 0; s < NSPEED; s++) {
        struct owt_wind *wd = NULL;
        if (owt_wind_steady(speeds_mps[s], owt_aero_hub_height_m(a), 0.0, &wd))
            return -1;
        owt_aero_set_wind(a, wd);
        double pitch, om;
        CHECK_OK(owt_aero_schedule(a, speeds_mps[s], &pitch, &om));
        memset(q[s], 0, sizeof q[s]);
        for (int k = 0; k < NAZ; k++) {
            struct owt_aero_in in;
            memset(&in, 0, sizeof in);
            struct owt_aero_out out;
            memset(&out, 0, sizeof out);
            for (int j = 0; j < 3; j++) {
                in.azimuth_rad[j] = 2.0 * M_PI * (k / (double)NAZ + j / 3.0);
                in.pitch_rad[j] = pitch;
                out.pn_Npm[j] = pn[j];
                out.pt_Npm[j] = pt[j];
            }
            in.rotor_speed_radps = om;
            if (owt_aero_loads(a, &in, &out))
                return -1;
            double mo = 0, mi = 0;
            for (size_t e = 0; e < n; e++) {
                mo += pn[0][e] * (r[e] - rh) * w[e];
                mi += pt[0][e] * (r[e] - rh) * w[e];
            }
            q[s][0] += out.thrust_N / NAZ;
            q[s][1] += out.torque_Nm / NAZ;
            q[s][2] += mo / NAZ;
            q[s][3] += mi / NAZ;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    static const char *const names[4] = {"thrust", "torque", "root oop", "root ip"};
    struct owt_cfg *c0 = NULL;
    struct owt_aero *a0 = rotor(&c0, "gauss_panels_count=0");
    double ref[NSPEED][4], q[NSPEED][4];
    if (!a0 || loads(a0, ref))
        return CHECK_DONE();
    /* the layouts asserted */
    static const struct {
        const char *set;
        double bound_pct;
    } layouts[] = {
        {"gauss_panels_count=6 gauss_points_count=5", 0.15}, /* measured 0.090 % */
    };
    for (size_t l = 0; l < sizeof layouts / sizeof layouts[0] || argc > 1; l++) {
        char set[128];
        double bound = 1.0;
        if (argc > 1) {
            if ((int)l + 1 >= argc)
                break;
            snprintf(set, sizeof set, "%s", argv[l + 1]);
        } else {
            snprintf(set, sizeof set, "%s", layouts[l].set);
            bound = layouts[l].bound_pct;
        }
        struct owt_cfg *c = NULL;
        struct owt_aero *a = rotor(&c, set);
        if (!a || loads(a, q))
            break;
        double worst = 0.0;
        printf("%s (%zu elements):\n", set, owt_aero_n_elements(a));
        for (int s = 0; s < NSPEED; s++) {
            printf("  %4.0f m/s:", speeds_mps[s]);
            for (int k = 0; k < 4; k++) {
                const double e = 100.0 * (q[s][k] - ref[s][k]) / fabs(ref[s][k]);
                printf(" %s %+.3f %%", names[k], e);
                worst = fmax(worst, fabs(e));
            }
            printf("\n");
        }
        printf("  worst %.3f %% (bound %.3g %%)\n", worst, bound);
        if (argc <= 1)
            CHECK(worst <= bound);
        owt_aero_free(&a);
        owt_cfg_free(&c);
    }
    owt_aero_free(&a0);
    owt_cfg_free(&c0);
    return CHECK_DONE();
}
