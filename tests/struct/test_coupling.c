/* test_coupling.c: aerodynamic coupling per integrator step (the BEM evaluated once at the
 * step start with that instant's structural velocities, loads held over the step; the
 * real-time default) against per stage (every RK4 stage calls the BEM).
 *
 * 1. The paper's 25 m/s turbulent case (SPI, regular wave, IEC class A field), 10 s at
 *    dt = 0.01 s: nacelle fore-aft displacement, tower-base moment and thrust of the two
 *    couplings agree to a small fraction of each signal's range.
 * 2. Aerodynamic damping is kept: at 15 m/s in steady wind (fixed base, no waves) the
 *    thrust applied at t = 0 starts a fore-aft free vibration about the deflected state;
 *    its logarithmic decrement gives the damping ratio, which is far above the 0.1 %
 *    structural value with both couplings and the same within a few per cent.
 * 3. Per step at dt = 0.001 s converges to per stage (measured: 10x smaller difference
 *    than at 0.01 s, first order in dt) and stays bounded.
 * 4. Reset replays bit-identically with the BEM, and the step allocates nothing. */
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "sim_fixture.h"
#include "owt/modal.h"
#include "owt/cfg.h"
#include "owt/err.h"
#include "owt/simulator.h"

static struct owt_sim *make_sim(const char *const *sets)
{
    return sim_fixture(sets, NULL);
}

#define NMAX 4000
static double sig[2][3][NMAX]; /* [coupling][nacelle x, tower-base M_fa, thrust][step] */

static int run(const char *const *base, const char *coupling, const char *dt, int n, int slot)
{
    const char *sets[16];
    int k = 0;
    for (; base[k]; k++)
        sets[k] = base[k];
    sets[k++] = coupling;
    sets[k++] = dt;
    sets[k] = NULL;
    struct owt_sim *s = make_sim(sets);
    if (!s)
        return -1;
    struct owt_sim_out o;
    int rc = 0;
    for (int i = 0; i < n && !rc; i++) {
        rc = owt_sim_step(s, NULL, &o);
        sig[slot][0][i] = o.nacelle_disp_fa_m;
        sig[slot][1][i] = o.tower_base_moment_fa_Nm;
        sig[slot][2][i] = o.rotor_thrust_N;
    }
    owt_sim_free(&s);
    return rc;
}

/* max |per step - per stage| of signal q over n steps divided by the per-stage range */
static double rel_diff(int q, int n)
{
    double lo = INFINITY, hi = -INFINITY, e = 0;
    for (int i = 0; i < n; i++) {
        double a = sig[0][q][i], b = sig[1][q][i];
        lo = fmin(lo, b), hi = fmax(hi, b);
        e = fmax(e, fabs(a - b));
    }
    return e / (hi - lo);
}

/* the paper's 25 m/s case (config/paper/paper.yaml) on top of config/default.yaml */
static const char *const turb[] = {"simulation.use_aero=true",
                                   "simulation.hub_force.kind=none",
                                   "wind.kind=turbulent",
                                   "wind.hub_speed_mps=25",
                                   "simulation.schedule_wind_mps=25",
                                   "wind.duration_s=20",
                                   "simulation.integrator_dt_s=0",
                                   NULL};

static void test_turbulent(void)
{
    const int n = 1000; /* 10 s */
    CHECK_OK(run(turb, "simulation.aero_coupling=per_step", "simulation.dt_s=0.01", n, 0));
    CHECK_OK(run(turb, "simulation.aero_coupling=per_stage", "simulation.dt_s=0.01", n, 1));
    double ex = rel_diff(0, n), em = rel_diff(1, n), et = rel_diff(2, n);
    printf("25 m/s turbulent, dt 0.01 s, per step vs per stage (max |diff| / range): nacelle x "
           "%.2e, tower-base M_fa %.2e, thrust %.2e\n",
           ex, em, et);
    /* The held loads lag the stage values by at most one step: the difference is first order
     * in dt times the load rate. Measured over 10 s: 1.0e-3 of the range (x, M_fa), thrust
     * 3.6e-3 (the flap DOFs are aero-damped most). Bound: 1 % of the range. */
    CHECK(ex < 0.01);
    CHECK(em < 0.01);
    CHECK(et < 0.01);
}

/* 3. dt = 0.001 s per step against per stage at 0.001 s over 2 s: must agree better than
 * the 0.01 s runs did over the same 2 s (the coupling error vanishes with dt). */
static void test_small_dt(void)
{
    const int n10 = 200, n1 = 2000;
    CHECK_OK(run(turb, "simulation.aero_coupling=per_step", "simulation.dt_s=0.01", n10, 0));
    CHECK_OK(run(turb, "simulation.aero_coupling=per_stage", "simulation.dt_s=0.01", n10, 1));
    double e10 = rel_diff(1, n10);
    CHECK_OK(run(turb, "simulation.aero_coupling=per_step", "simulation.dt_s=0.001", n1, 0));
    CHECK_OK(run(turb, "simulation.aero_coupling=per_stage", "simulation.dt_s=0.001", n1, 1));
    double e1 = rel_diff(1, n1);
    int finite = 1;
    for (int i = 0; i < n1; i++)
        finite &= isfinite(sig[0][0][i]) && fabs(sig[0][0][i]) < 10.0;
    printf("tower-base M_fa per step vs per stage over 2 s: dt 0.01 s %.2e, dt 0.001 s %.2e of "
           "the range\n",
           e10, e1);
    CHECK(finite);
    CHECK(e1 < e10);
}

/* Damping ratio from successive maxima/minima of the nacelle displacement after t0. */
static double decay_ratio(const double *x, int n, int i0, double *period_s, double dt)
{
    double amp[64];
    int ext[64], na = 0, last = i0;
    double lastv = x[i0];
    /* extrema alternately; amplitude = half the swing between consecutive extrema */
    for (int i = i0 + 1; i + 1 < n && na < 64; i++) {
        int mx = x[i] > x[i - 1] && x[i] >= x[i + 1], mn = x[i] < x[i - 1] && x[i] <= x[i + 1];
        if ((mx || mn) && i - last > (int)(1.0 / dt)) { /* ignore ripple: >= 1 s apart */
            amp[na] = 0.5 * fabs(x[i] - lastv);
            ext[na++] = i;
            last = i, lastv = x[i];
        }
    }
    if (na < 4)
        return NAN;
    /* amplitudes every half period decay by exp(-zeta pi) (light damping) */
    double z = log(amp[1] / amp[na - 1]) / ((double)(na - 2) * M_PI);
    *period_s = 2.0 * (ext[na - 1] - ext[1]) * dt / (double)(na - 2);
    return z;
}

static void test_damping(void)
{
    const char *const base[] = {"simulation.use_aero=true",
                                "simulation.hub_force.kind=none",
                                "wind.kind=steady",
                                "wind.hub_speed_mps=15",
                                "simulation.schedule_wind_mps=15",
                                "simulation.fixed_base=true",
                                "simulation.use_waves=false",
                                "simulation.integrator_dt_s=0",
                                NULL};
    const int n = 1500; /* 30 s at 0.02 s: ~5 periods of the 0.164 Hz mode */
    CHECK_OK(run(base, "simulation.aero_coupling=per_step", "simulation.dt_s=0.02", n, 0));
    CHECK_OK(run(base, "simulation.aero_coupling=per_stage", "simulation.dt_s=0.02", n, 1));
    double T0, T1;
    double z0 = decay_ratio(sig[0][0], n, 0, &T0, 0.02),
           z1 = decay_ratio(sig[1][0], n, 0, &T1, 0.02);
    printf("15 m/s fore-aft free vibration: damping ratio per step %.4f (period %.2f s), per "
           "stage %.4f (%.2f s); structural 0.001\n",
           z0, T0, z1, T1);
    /* aerodynamic damping of the fore-aft mode at 15 m/s is several per cent (structural:
     * 0.1 %; measured 9.55 %); holding the loads over 0.02 s (1/300 of the period) changed
     * it by 0.5 % (measured); bound 5 %, the period to 1 % */
    CHECK(z1 > 0.02);
    CHECK(z0 > 0.02);
    CHECK(fabs(z0 - z1) < 0.05 * z1);
    CHECK(fabs(T0 - T1) < 0.01 * T1);

    /* The modal analysis (numerical Jacobian, per-stage loads, the rotor in exact mode) of
     * the same configuration gives the same mode: measured zeta 0.0950 vs the decay's
     * 0.0955, undamped 0.1694 Hz vs the decay's damped period 5.92 s (0.1697 Hz undamped).
     * Before the exact mode the BEM's call history (~1e-7 of the loads) reached the 1e-6
     * finite differences: at 11 m/s the collective flap mode came out at -99.6 % damping,
     * here the fore-aft mode in error by a factor up to 3 (docs/model-aero.md). */
    const char *sets[16];
    int k = 0;
    for (; base[k]; k++)
        sets[k] = base[k];
    sets[k] = NULL;
    struct owt_sim *s = make_sim(sets);
    CHECK(s != NULL);
    if (!s)
        return;
    static struct owt_modal_result r;
    CHECK_OK(owt_modal_analyze(owt_sim_model(s), 0.0, NULL, &r));
    int m = owt_modal_find(&r, "tower_fa_1");
    CHECK(m >= 0);
    if (m >= 0) {
        double zm = r.mode[m].damping_ratio, fm = r.mode[m].freq_Hz;
        printf("modal at the same point: tower_fa_1 %.4f Hz, zeta %.4f\n", fm, zm);
        CHECK_REL(zm, z1, 0.05);
        CHECK_REL(fm * sqrt(1.0 - zm * zm), 1.0 / T1, 0.01);
    }
    /* every mode of the operating rotor is damped */
    for (size_t i = 0; i < r.n_modes; i++)
        CHECK(r.mode[i].damping_ratio > 0.0);
    owt_sim_free(&s);
}

/* 4. Per step with the BEM: a reset replays bit-identically (the rotor's warm start and
 * twist are reset too), and the step allocates nothing (glibc in-use bytes unchanged). */
static void test_replay(void)
{
    const char *sets[16];
    int k = 0;
    for (; turb[k]; k++)
        sets[k] = turb[k];
    sets[k++] = "simulation.dt_s=0.01";
    sets[k] = NULL;
    struct owt_sim *s = make_sim(sets);
    CHECK(s != NULL);
    if (!s)
        return;
    struct owt_sim_out a[200], b;
    CHECK_OK(owt_sim_step(s, NULL, &a[0]));
    struct mallinfo2 m0 = mallinfo2();
    for (int i = 1; i < 200; i++)
        owt_sim_step(s, NULL, &a[i]);
    struct mallinfo2 m1 = mallinfo2();
    CHECK_EQ_U64(m1.uordblks, m0.uordblks);
    CHECK_OK(owt_sim_reset(s));
    int same = 1;
    for (int i = 0; i < 200; i++) {
        owt_sim_step(s, NULL, &b);
        /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): bit for bit is the assertion */
        same &= memcmp(&b, &a[i], sizeof b) == 0;
    }
    CHECK(same);
    owt_sim_free(&s);
}

int main(void)
{
    test_damping();
    test_turbulent();
    test_small_dt();
    test_replay();
    return CHECK_DONE();
}
