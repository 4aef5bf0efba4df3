/* test_aero_bem_ref: the fast BEM solver (Newton with the residual's analytic slope from the
 * element's last root moved by its linear prediction, second-order load correction,
 * bucket-indexed polars, inlined sin/cos/exp and tip/hub loss; Brent as the fallback) against the same rotor in exact mode (owt_aero_set_exact: Brent on the full
 * bracket to rounding, no warm start; mode 2: with the same 2 torsion passes per call), for
 * the same sequence of calls: the IEA-22 steady-state points (torsion and rigid) and two
 * turbulent runs that call the rotor as RK4 does (4 calls per 10 ms step, stages t, t+h/2,
 * t+h/2, t+h) with moving hub and blades: the two differ only in how each element's root is
 * found. Also the default 2 passes against a converged twist (exact mode 1, 16 passes), the
 * residual-evaluation counter, determinism after owt_aero_reset(), no unconverged element.
 *
 * (Until the aerodynamic-centre and shear-centre-rigidity changes of the second session the
 * reference was a table recorded from the original solver at commit 1ba350b; the physics
 * changed, the table no longer applied, and the exact mode is that original solver with
 * a tighter tolerance.) */
#include <math.h>
#include <string.h>

#include "aero_fixture.h"
#include "check.h"
#include "owt/aero.h"
#include "owt/cfg.h"
#include "owt/wind.h"

#define NQ 4 /* recorded quantities: thrust, torque, power, blade-1 flap root moment */
#define NSTEADY 8
#define NRIGID 3 /* rigid rotor at 8, 11, 25 m/s */
#define NTURB 2
#define TSTEPS 500 /* 5 s */
#define TEVERY 25
#define NTREC (TSTEPS / TEVERY)

static double pn_s[3][1024], pt_s[3][1024], fv_s[3][1024], ev_s[3][1024];

static void record(const struct owt_aero *a, const struct owt_aero_out *o, double q[NQ])
{
    size_t n = owt_aero_n_elements(a);
    const double *r = owt_aero_element_r_m(a), *w = owt_aero_element_w_m(a);
    double m = 0.0;
    for (size_t i = 0; i < n; i++)
        m += w[i] * pn_s[0][i] * (r[i] - owt_aero_hub_radius_m(a));
    q[0] = o->thrust_N;
    q[1] = o->torque_Nm;
    q[2] = o->power_W;
    q[3] = m;
}

/* Steady uniform wind at the schedule's pitch and speed, 30 calls from a reset (the carried
 * twist converges over the calls). */
static unsigned steady_point(struct owt_aero *a, double v, double q[NQ], unsigned long *evals,
                             unsigned long *calls)
{
    double pitch, omega;
    CHECK_OK(owt_aero_schedule(a, v, &pitch, &omega));
    struct owt_wind *w = NULL;
    CHECK_OK(owt_wind_steady(v, owt_aero_hub_height_m(a), 0.0, &w));
    owt_aero_set_wind(a, w);
    struct owt_aero_in in = {.t_s = 0.0, .rotor_speed_radps = omega};
    struct owt_aero_out o;
    memset(&o, 0, sizeof o);
    for (int j = 0; j < 3; j++) {
        in.azimuth_rad[j] = 0.4 + 2.0 * M_PI * j / 3.0;
        in.pitch_rad[j] = pitch;
        o.pn_Npm[j] = pn_s[j];
        o.pt_Npm[j] = pt_s[j];
    }
    unsigned bad = 0;
    for (int k = 0; k < 30; k++) {
        CHECK_OK(owt_aero_loads(a, &in, &o));
        bad += o.unconverged;
        if (k == 0)
            continue; /* the first call after a reset converges the twist (16 passes, Brent) */
        *evals += o.iterations;
        (*calls)++;
    }
    record(a, &o, q);
    return bad;
}

/* Turbulent run: 15x15 field over 300 m (the simulator's), 4 calls per 10 ms RK4 step for
 * nsteps steps, sinusoidal hub fore-aft/side-side and blade flap/edge velocities and a pitch
 * wobble; recorded every 25th step at its last stage. */
static unsigned turb_run(struct owt_aero *a, double v, uint64_t seed, int nsteps, int every,
                         double (*q)[NQ], unsigned long *evals, unsigned long *calls)
{
    struct owt_wind_turb_params tp;
    owt_wind_turb_defaults(&tp, v, 20.0, seed);
    struct owt_wind *w = NULL;
    CHECK_OK(owt_wind_generate(&tp, &w));
    owt_aero_set_wind(a, w);
    double pitch, omega;
    CHECK_OK(owt_aero_schedule(a, v, &pitch, &omega));
    size_t n = owt_aero_n_elements(a);
    const double *r = owt_aero_element_r_m(a);
    struct owt_aero_out o;
    memset(&o, 0, sizeof o);
    unsigned bad = 0;
    const double h = 0.01, stage[4] = {0.0, 0.5, 0.5, 1.0};
    int rec = 0;
    for (int k = 0; k < nsteps; k++) {
        for (int s = 0; s < 4; s++) {
            double t = (k + stage[s]) * h;
            struct owt_aero_in in = {.t_s = t,
                                     .rotor_speed_radps = omega * (1.0 + 0.02 * sin(0.9 * t)),
                                     .hub_disp_fa_m = 0.4 * sin(1.3 * t),
                                     .hub_vel_fa_mps = 0.52 * cos(1.3 * t),
                                     .hub_vel_ss_mps = 0.2 * sin(2.1 * t)};
            for (int j = 0; j < 3; j++) {
                in.azimuth_rad[j] = omega * t + 2.0 * M_PI * j / 3.0;
                in.pitch_rad[j] = pitch + 0.01 * sin(0.5 * t + j);
                for (size_t i = 0; i < n; i++) {
                    fv_s[j][i] = 1.5 * sin(4.0 * t + j) * r[i] / 142.0;
                    ev_s[j][i] = 0.5 * cos(6.0 * t + j) * r[i] / 142.0;
                }
                in.flap_vel_mps[j] = fv_s[j];
                in.edge_vel_mps[j] = ev_s[j];
                o.pn_Npm[j] = pn_s[j];
                o.pt_Npm[j] = pt_s[j];
            }
            CHECK_OK(owt_aero_loads(a, &in, &o));
            bad += o.unconverged;
            *evals += o.iterations;
            (*calls)++;
        }
        if ((k + 1) % every == 0)
            record(a, &o, q[rec++]);
    }
    return bad;
}

static const double steady_speeds[] = {5, 8, 11, 12, 15, 20, 24, 25};
static const double rigid_speeds[NRIGID] = {8, 11, 25};
static const double turb_speeds[NTURB] = {11.0, 25.0};

/* Relative error of a recorded quantity. The flap moment and thrust are compared to their
 * own value; torque and power near zero (5 m/s turbulence never gets there, but the check
 * must not blow up) relative to max(|ref|, 1 MN m / 1 MW). */
static double rel_err(double x, double ref, double floor_abs)
{
    double s = fabs(ref) > floor_abs ? fabs(ref) : floor_abs;
    return fabs(x - ref) / s;
}

static double worst[NQ], worst2[NQ];

static void compare(const char *what, double v, const double q[NQ], const double ref[NQ],
                    double tol)
{
    static const double floors[NQ] = {1e4, 1e5, 1e5, 1e5};
    for (int k = 0; k < NQ; k++) {
        double e = rel_err(q[k], ref[k], floors[k]);
        if (e > worst[k])
            worst[k] = e;
        CHECK_(e <= tol, "%s V=%g quantity %d: %.10g vs ref %.10g (rel %.3g > %.3g)", what, v, k,
               q[k], ref[k], e, tol);
    }
}

int main(void)
{
    struct owt_cfg *cfg = NULL, *cfg2 = NULL, *cfg3 = NULL, *cfg4 = NULL, *cfg5 = NULL;
    struct owt_aero *a = aero_fixture(&cfg, NULL);
    struct owt_aero *ex = aero_fixture(&cfg2, NULL);
    struct owt_aero *rigid = aero_fixture(&cfg3, "torsion_passes_count=0");
    struct owt_aero *rigid_ex = aero_fixture(&cfg4, "torsion_passes_count=0");
    struct owt_aero *conv = aero_fixture(&cfg5, NULL); /* exact mode 1: converged twist */
    if (!a || !ex || !rigid || !rigid_ex || !conv)
        return CHECK_DONE();
    owt_aero_set_exact(ex, 2);
    owt_aero_set_exact(rigid_ex, 2);
    owt_aero_set_exact(conv, 1);
    unsigned long evals = 0, calls = 0, ev_steady = 0, c_steady = 0, e0 = 0, c0 = 0;
    double q[NQ], qr[NQ], tq[NTREC][NQ], tr[NTREC][NQ];
    unsigned bad = 0;
    size_t n = owt_aero_n_elements(a);

    /* 0.1 %: the budget stated in docs/model-aero.md for the fast solver (measured below) */
    for (int k = 0; k < NSTEADY; k++) {
        bad += steady_point(a, steady_speeds[k], q, &ev_steady, &c_steady);
        bad += steady_point(ex, steady_speeds[k], qr, &e0, &c0);
        compare("steady", steady_speeds[k], q, qr, 1e-3);
    }
    for (int k = 0; k < NRIGID; k++) {
        bad += steady_point(rigid, rigid_speeds[k], q, &e0, &c0);
        bad += steady_point(rigid_ex, rigid_speeds[k], qr, &e0, &c0);
        compare("rigid", rigid_speeds[k], q, qr, 1e-3);
    }
    double tc[NTREC][NQ];
    for (int k = 0; k < NTURB; k++) {
        bad += turb_run(a, turb_speeds[k], 11u + (uint64_t)k, TSTEPS, TEVERY, tq, &evals, &calls);
        bad += turb_run(ex, turb_speeds[k], 11u + (uint64_t)k, TSTEPS, TEVERY, tr, &e0, &c0);
        bad += turb_run(conv, turb_speeds[k], 11u + (uint64_t)k, TSTEPS, TEVERY, tc, &e0, &c0);
        for (int s = 0; s < NTREC; s++) {
            compare("turbulent", turb_speeds[k], tq[s], tr[s], 1e-3);
            for (int m = 0; m < NQ; m++) {
                double e = rel_err(tq[s][m], tc[s][m], m == 0 ? 1e4 : 1e5);
                worst2[m] = e > worst2[m] ? e : worst2[m];
            }
        }
    }
    printf("worst relative difference fast vs exact solver: thrust %.2e torque %.2e power %.2e "
           "flap moment %.2e\n",
           worst[0], worst[1], worst[2], worst[3]);
    /* the twist's lag: 2 passes per call against a twist converged in every call (each pass
     * removes ~75 % of the remaining error with the reference-axis aerodynamic centre);
     * measured 4.9e-4 in torque and power, 4.3e-3 in the flap moment */
    printf("turbulent, 2 torsion passes vs the converged twist: thrust %.2e torque %.2e power "
           "%.2e flap moment %.2e\n",
           worst2[0], worst2[1], worst2[2], worst2[3]);
    CHECK(worst2[0] < 1e-3 && worst2[1] < 1e-3 && worst2[2] < 1e-3 && worst2[3] < 1e-2);
    CHECK_EQ_U64(bad, 0);

    /* cost of the default rotor: residual evaluations per element and call */
    double per_el_turb = (double)evals / ((double)calls * 3.0 * (double)n);
    double per_el_steady = (double)ev_steady / ((double)c_steady * 3.0 * (double)n);
    printf("residual evaluations per element and call (2 torsion passes): turbulent %.2f, steady "
           "%.2f\n",
           per_el_turb, per_el_steady);
    /* torsion on, 2 passes: two solves per element and call, the floor is 2 evaluations
     * (the original Brent took about 19, the secant with its carried slope 2.66 turbulent
     * and 2.10 steady; Newton from the predicted root measured 2.02 and 2.00) */
    CHECK(per_el_turb > 1.0 && per_el_turb < 2.2);
    CHECK(per_el_steady > 0.5 && per_el_steady < 2.05);

    /* determinism: the same calls after owt_aero_reset() give the same bits */
    {
        double t1[NTREC][NQ], t2[NTREC][NQ];
        unsigned long e1 = 0, c1 = 0, e2 = 0, c2 = 0;
        turb_run(a, 15.0, 5u, 100, TEVERY, t1, &e1, &c1);
        turb_run(a, 15.0, 5u, 100, TEVERY, t2, &e2, &c2); /* set_wind resets the rotor */
        /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bit for bit is the assertion */
        CHECK(memcmp(t1, t2, sizeof(double) * 4 * NQ) == 0);
        CHECK_EQ_U64(e1, e2);
    }
    owt_aero_free(&a);
    owt_aero_free(&ex);
    owt_aero_free(&rigid);
    owt_aero_free(&rigid_ex);
    owt_aero_free(&conv);
    owt_cfg_free(&cfg);
    owt_cfg_free(&cfg2);
    owt_cfg_free(&cfg3);
    owt_cfg_free(&cfg4);
    owt_cfg_free(&cfg5);
    return CHECK_DONE();
}
