/* test_harmonics.c: rotor harmonics in the nacelle fore-aft acceleration (issue 15). 25 m/s
 * steady wind (shear 0.14), the schedule's pitch and rated speed 7.061 rpm, fixed base, no
 * waves, start: static, 200 s at 0.01 s; the amplitude spectrum of the last 160 s (bins of
 * 1/160 Hz) by direct DFT from 0.1 to 1.0 Hz. With the tower shadow (aero.tower_shadow) the
 * spectrum has peaks at 3P and 6P of the rotor speed: the largest bin within 3 bins of each
 * is within one bin of it and stands 10x above the median bin (3P 0.0050 m/s^2, 60x; 6P
 * 0.0044, 52x). The shear and the tilt alone already give a 3P line (the same run without
 * the shadow: 0.0102 m/s^2, 6P 8.7e-4); the shadow's 3P opposes it at this pitch and its 6P
 * adds: asserted only that the shadow changes both lines by more than 30 %. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "sim_fixture.h"
#include "owt/simulator.h"

#define NSTEP 20000
#define NSKIP 4000
#define DT 0.01

static double acc[NSTEP];

static int run(int shadow, double *omega)
{
    const char *sets[] = {"simulation.use_aero=true",
                          "wind.kind=steady",
                          "wind.hub_speed_mps=25",
                          "simulation.schedule_wind_mps=25",
                          "simulation.use_waves=false",
                          "simulation.initial.start=static",
                          shadow ? "aero.tower_shadow=true" : "aero.tower_shadow=false",
                          NULL};
    struct owt_sim *s = sim_fixture_fixed(sets);
    CHECK(s != NULL);
    if (!s)
        return -1;
    struct owt_sim_out y;
    int rc = 0;
    for (int k = 0; k < NSTEP && !rc; k++) {
        rc = owt_sim_step(s, NULL, &y);
        acc[k] = y.nacelle_accel_fa_mps2;
    }
    *omega = y.rotor_speed_radps;
    CHECK_OK(rc);
    owt_sim_free(&s);
    return rc;
}

static double dft_amp(double f)
{
    double re = 0, im = 0;
    const int n = NSTEP - NSKIP;
    for (int k = 0; k < n; k++) {
        double ph = 2.0 * M_PI * f * k * DT;
        re += acc[NSKIP + k] * cos(ph);
        im -= acc[NSKIP + k] * sin(ph);
    }
    return 2.0 * hypot(re, im) / n;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#define NB 145 /* bins 16..160: 0.1 .. 1.0 Hz */
static double amp[NB];

/* amplitude of the harmonic; the peak check against the spectrum's median */
static double harmonic(double fh, double df, double median, const char *name)
{
    const int kh = (int)lround(fh / df);
    int kbest = kh;
    double best = 0;
    for (int k = kh - 3; k <= kh + 3; k++) {
        double a = amp[k - 16];
        if (a > best)
            best = a, kbest = k;
    }
    printf("  %s %.4f Hz: peak bin %.4f Hz, amplitude %.3g m/s^2 (%.1f x the median)\n", name, fh,
           kbest * df, best, best / median);
    CHECK(abs(kbest - kh) <= 1 || fabs(kbest * df - fh) <= df);
    CHECK(best > 10.0 * median);
    return best;
}

int main(void)
{
    double a3[2] = {0, 0}, a6[2] = {0, 0};
    for (int sh = 1; sh >= 0; sh--) {
        double w;
        if (run(sh, &w))
            return CHECK_DONE();
        const double df = 1.0 / ((NSTEP - NSKIP) * DT), fp = w / (2.0 * M_PI);
        for (int k = 0; k < NB; k++)
            amp[k] = dft_amp((k + 16) * df);
        static double sorted[NB];
        memcpy(sorted, amp, sizeof amp);
        qsort(sorted, NB, sizeof *sorted, cmp);
        const double median = sorted[NB / 2];
        printf("tower shadow %s, rotor %.4f rad/s (1P %.4f Hz), median bin %.3g m/s^2\n",
               sh ? "on" : "off", w, fp, median);
        if (sh) {
            a3[1] = harmonic(3 * fp, df, median, "3P");
            a6[1] = harmonic(6 * fp, df, median, "6P");
        } else {
            const int k3 = (int)lround(3 * fp / df), k6 = (int)lround(6 * fp / df);
            for (int k = -1; k <= 1; k++) {
                a3[0] = fmax(a3[0], amp[k3 + k - 16]);
                a6[0] = fmax(a6[0], amp[k6 + k - 16]);
            }
            printf("  without the shadow: 3P %.3g, 6P %.3g m/s^2\n", a3[0], a6[0]);
        }
    }
    CHECK(fabs(a3[1] / a3[0] - 1.0) > 0.3);
    CHECK(fabs(a6[1] / a6[0] - 1.0) > 0.3);
    return CHECK_DONE();
}
