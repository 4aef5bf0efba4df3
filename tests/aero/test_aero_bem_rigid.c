/* test_aero_bem_rigid: the BEM rotor with rigid blades (torsion off) on a rigid structure
 * in steady wind, against the two rigid-rotor references that come with the IEA-22 data:
 *
 *  - the WISDEM steady-state table (steady_state_wisdem.csv: CCBlade, rigid blades, the
 *    windIO polars, WISDEM's own pitch and rotor-speed schedule, in the windIO shear
 *    exponent 0.14 -- WISDEM connects env.shear_exp to its power curve's shearExp);
 *  - the ROSCO rotor-performance surfaces (cp_ct_cq.csv: CCBlade on this same AeroDyn
 *    deck, 20 tip-speed ratios x 20 pitch angles, uniform wind).
 *
 * The OpenFAST and HAWC2 steady states are aeroelastic (BeamDyn / HAWC2 blades that twist
 * under load) and are checked with the torsion model in test_aero_bem; above rated the
 * rigid-rotor references themselves lie +34..+64 % above them (docs/model-aero.md). */
#include <math.h>
#include <string.h>

#include "aero_fixture.h"
#include "check.h"
#include "owt/aero.h"
#include "owt/cfg.h"
#include "owt/wind.h"

#define SHEAR_WINDIO 0.14 /* windIO environment.shear_exp (turbine.csv shear_exponent) */

static double pn_s[3][1024], pt_s[3][1024];

/* Rotor loads averaged over the azimuth (a sheared inflow varies with it; the three
 * blades repeat every 120 deg: 4 positions 30 deg apart), each position converged. */
static void rotor_point(struct owt_aero *a, double v, double shear, double pitch_rad,
                        double omega_radps, double *power_W, double *thrust_N, unsigned *bad)
{
    struct owt_wind *w = NULL;
    CHECK_OK(owt_wind_steady(v, owt_aero_hub_height_m(a), shear, &w));
    owt_aero_set_wind(a, w);
    int naz = shear != 0.0 ? 4 : 1;
    *power_W = *thrust_N = 0.0;
    for (int k = 0; k < naz; k++) {
        struct owt_aero_in in = {.t_s = 0.0, .rotor_speed_radps = omega_radps};
        struct owt_aero_out o;
        for (int j = 0; j < 3; j++) {
            in.azimuth_rad[j] = 2.0 * M_PI * j / 3.0 + k * (M_PI / 6.0);
            in.pitch_rad[j] = pitch_rad;
            o.pn_Npm[j] = pn_s[j];
            o.pt_Npm[j] = pt_s[j];
        }
        for (int it = 0; it < 3; it++)
            CHECK_OK(owt_aero_loads(a, &in, &o));
        *power_W += o.power_W / naz;
        *thrust_N += o.thrust_N / naz;
        *bad += o.unconverged;
    }
}

static double col(const struct owt_csv *t, size_t row, const char *name)
{
    int c = owt_csv_col(t, name);
    CHECK(c >= 0);
    return c >= 0 ? owt_csv_num(t, row, (size_t)c) : NAN;
}

int main(void)
{
    char path[1024];
    struct owt_diag d = {0};
    struct owt_cfg *cfg = NULL;
    struct owt_aero *a = aero_fixture(&cfg, "torsion_passes_count=0"); /* rigid blades */
    struct owt_csv *wis = NULL, *surf = NULL;
    CHECK_OK(owt_csv_load(check_data_path(path, sizeof path, "iea22/steady_state_wisdem.csv"), &wis,
                          &d));
    CHECK_OK(owt_csv_load(check_data_path(path, sizeof path, "iea22/cp_ct_cq.csv"), &surf, &d));
    if (!a || !wis || !surf)
        return CHECK_DONE();
    const double rho = 1.225, R = owt_aero_tip_radius_m(a), area = M_PI * R * R;
    unsigned bad = 0;

    /* 1. WISDEM steady states, every row (3..25 m/s, 50 rows), at the table's own pitch and
     * rotor speed. Reference power: the aerodynamic one, cp_aero * 1/2 rho A V^3 (the
     * table's power is electrical). Every row, so 5, 8, rated (11.13), 15, 20 and 25 m/s
     * among them, is held to 5 %. */
    double worst_p = 0.0, worst_t = 0.0, worst_pu = 0.0, worst_tu = 0.0;
    for (size_t r = 0; r < owt_csv_rows(wis); r++) {
        double v = col(wis, r, "wind_speed_mps");
        double pitch = col(wis, r, "pitch_deg") * M_PI / 180.0;
        double omega = col(wis, r, "rotor_speed_rpm") * M_PI / 30.0;
        double p_ref = col(wis, r, "cp_aero") * 0.5 * rho * area * v * v * v;
        double t_ref = col(wis, r, "thrust_N");
        double p, t, pu, tu;
        rotor_point(a, v, SHEAR_WINDIO, pitch, omega, &p, &t, &bad);
        rotor_point(a, v, 0.0, pitch, omega, &pu, &tu, &bad);
        double ep = p / p_ref - 1.0, et = t / t_ref - 1.0;
        printf("WISDEM V=%6.3f pitch %6.2f rpm %5.3f: P %7.3f MW (ref %7.3f, %+5.2f %%)  "
               "T %7.1f kN (ref %7.1f, %+5.2f %%)  [uniform wind: %+5.2f %%, %+5.2f %%]\n",
               v, pitch * 180 / M_PI, omega * 30 / M_PI, p / 1e6, p_ref / 1e6, 100 * ep, t / 1e3,
               t_ref / 1e3, 100 * et, 100 * (pu / p_ref - 1), 100 * (tu / t_ref - 1));
        CHECK_REL(p, p_ref, 0.05);
        CHECK_REL(t, t_ref, 0.05);
        worst_p = fmax(worst_p, fabs(ep));
        worst_t = fmax(worst_t, fabs(et));
        worst_pu = fmax(worst_pu, fabs(pu / p_ref - 1));
        worst_tu = fmax(worst_tu, fabs(tu / t_ref - 1));
    }
    printf("WISDEM, all %zu rows, shear 0.14: largest |dP| %.2f %%, |dT| %.2f %% "
           "(uniform wind: %.2f %%, %.2f %%)\n",
           owt_csv_rows(wis), 100 * worst_p, 100 * worst_t, 100 * worst_pu, 100 * worst_tu);
    /* the measured agreement (0.53 % / 2.99 %) with a margin; the inflow the reference was
     * computed in matters: uniform wind is off by up to 5.6 % / 9.0 % at 25 m/s */
    CHECK(worst_p < 0.02);
    CHECK(worst_t < 0.04);
    CHECK(worst_tu > worst_t);

    /* 2. ROSCO surfaces, uniform wind at 10 m/s, the grid points with TSR 3..13 and pitch
     * -5..30 deg. Where cp >= 0.1 and ct <= 0.96 (below Buhl's high-induction branch, where
     * CCBlade's correction differs) power and thrust coefficients within 3 %; cp within
     * 0.01 absolute wherever ct >= 0.05 (the curves cross zero inside the grid). */
    const double v = 10.0;
    size_t npts = 0, nrel = 0;
    double worst_cp = 0.0, worst_ct = 0.0, worst_abs = 0.0;
    for (size_t r = 0; r < owt_csv_rows(surf); r++) {
        double tsr = col(surf, r, "tsr"), pdeg = col(surf, r, "pitch_deg");
        if (tsr < 3.0 || tsr > 13.0 || pdeg > 30.0)
            continue;
        double cp_ref = col(surf, r, "cp"), ct_ref = col(surf, r, "ct");
        double p, t;
        rotor_point(a, v, 0.0, pdeg * M_PI / 180.0, tsr * v / R, &p, &t, &bad);
        double q = 0.5 * rho * area * v * v, cp = p / (q * v), ct = t / q;
        npts++;
        if (ct_ref >= 0.05) {
            CHECK_NEAR(cp, cp_ref, 0.01);
            worst_abs = fmax(worst_abs, fabs(cp - cp_ref));
        }
        if (cp_ref >= 0.1 && ct_ref <= 0.96) {
            nrel++;
            CHECK_REL(cp, cp_ref, 0.03);
            CHECK_REL(ct, ct_ref, 0.03);
            worst_cp = fmax(worst_cp, fabs(cp / cp_ref - 1));
            worst_ct = fmax(worst_ct, fabs(ct / ct_ref - 1));
        }
    }
    printf("ROSCO surface: %zu points; %zu in the relative band: largest |dcp| %.2f %%, |dct| "
           "%.2f %%; largest |dcp| absolute %.4f\n",
           npts, nrel, 100 * worst_cp, 100 * worst_ct, worst_abs);
    CHECK(npts >= 200 && nrel >= 100);

    /* 3. the rigid references against the aeroelastic OpenFAST steady states, above rated:
     * the rigid surface at the OpenFAST schedule point (15 m/s: 10.72 deg, 7.061 rpm) gives
     * a third more power. This is why test_aero_bem needs the torsion model. */
    {
        double p, t;
        rotor_point(a, 15.0, 0.0, 10.72447207 * M_PI / 180.0, 7.061134385 * M_PI / 30.0, &p, &t,
                    &bad);
        printf("rigid rotor at the OpenFAST 15 m/s point: %.2f MW (OpenFAST 23.09 MW, %+.1f %%)\n",
               p / 1e6, 100 * (p / 23085176.53 - 1));
        CHECK(p > 1.25 * 23085176.53);
    }
    CHECK_EQ_U64(bad, 0);
    owt_csv_free(&wis);
    owt_csv_free(&surf);
    owt_aero_free(&a);
    owt_cfg_free(&cfg);
    return CHECK_DONE();
}
