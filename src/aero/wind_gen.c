/* wind_gen.c: turbulent wind field by Veers' method (P. S. Veers, "Three-dimensional wind
 * simulation", Sandia SAND88-0152, 1988), with the IEC 61400-1 ed.3 normal turbulence model:
 * Kaimal spectra of u, v, w (Annex C) and the exponential coherence of u (eq. C.2); v and w
 * are uncorrelated between points, as IEC specifies coherence for u only.
 *
 * For each frequency f_m = m / T (m = 1 .. nt/2 - 1) the coherence matrix of the P grid
 * points is factored C = H H^T (LAPACK dpotrf) and the Fourier coefficient of point i is
 * X_i = sqrt(S(f_m) df / 2) sum_j H_ij exp(i theta_j) with independent uniform phases
 * theta_j; an inverse real FFT (FFTW) gives each point's periodic time series, whose
 * variance is sum S(f_m) df. The hub point is ordered first in the factorisation, so its
 * row of H is (1, 0, ...) and its spectrum is the target exactly; the other points carry
 * the usual random-phase mixing. Above the frequency where the coherence of the two
 * nearest points drops below 1e-12, H is the identity (skipping the factorisation changes
 * nothing at double precision). Zero mean, the Nyquist and f = 0 terms are zero. */
#include <complex.h> /* before fftw3.h: fftw_complex is then double complex */
#include <fftw3.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aero_impl.h"
#include "owt/wind.h"
#include "wind_impl.h"

int owt_wind_generate(const struct owt_wind_turb_params *p, struct owt_wind **out)
{
    *out = NULL;
    if (!(p->hub_speed_mps > 0.0) || !(p->hub_height_m > 0.0) || p->ny < 2 || p->nz < 2 ||
        p->ny * p->nz > 4096 || !(p->width_m > 0.0) || !(p->height_m > 0.0) || !(p->dt_s > 0.0) ||
        p->nt < 4 || (p->nt & 1u) || !isfinite(p->shear_exp) || (int)p->turb_class < 0 ||
        (int)p->turb_class > 2 || !(p->hub_height_m - 0.5 * p->height_m > 0.0))
        return OWT_E_RANGE;
    const size_t ny = p->ny, nz = p->nz, np = ny * nz, nt = p->nt, nf = nt / 2 + 1;
    const double V = p->hub_speed_mps;
    const double lambda1 = p->lambda1_m > 0.0 ? p->lambda1_m : 0.7 * fmin(p->hub_height_m, 60.0);
    const double sigma1 = owt_wind_sigma1_mps(p->turb_class, V);
    const double df = 1.0 / ((double)nt * p->dt_s);
    struct owt_wind *w = NULL;
    int rc = wind_grid_alloc(nt, ny, nz, &w);
    if (rc)
        return rc;
    w->hub_speed_mps = V;
    w->hub_height_m = p->hub_height_m;
    w->shear_exp = p->shear_exp;
    w->dt_s = p->dt_s;
    w->dy_m = p->width_m / (double)(ny - 1);
    w->dz_m = p->height_m / (double)(nz - 1);
    w->y0_m = -0.5 * p->width_m;
    w->z0_m = p->hub_height_m - 0.5 * p->height_m;
    w->periodic = 1;

    double *py = malloc(2 * np * sizeof(double));
    size_t *perm = malloc(np * sizeof(size_t));
    double *cm = malloc(np * np * sizeof(double));
    double *rr = malloc(np * np * sizeof(double));
    double complex *ph = malloc(np * sizeof(double complex));
    fftw_complex *X = fftw_malloc(np * nf * sizeof(fftw_complex));
    fftw_complex *spec = fftw_malloc(nf * sizeof(fftw_complex));
    double *ts = fftw_malloc(nt * sizeof(double));
    fftw_plan plan = NULL;
    if (!py || !perm || !cm || !rr || !ph || !X || !spec || !ts) {
        rc = OWT_E_NOMEM;
        goto done;
    }
    plan = fftw_plan_dft_c2r_1d((int)nt, spec, ts, FFTW_ESTIMATE);
    if (!plan) {
        rc = OWT_E_NOMEM;
        goto done;
    }
    double *pz = py + np;
    /* point order: the grid point nearest the hub first, then the others in grid order */
    size_t hub = 0;
    double best = INFINITY;
    for (size_t iz = 0; iz < nz; iz++)
        for (size_t iy = 0; iy < ny; iy++) {
            size_t g = iz * ny + iy;
            py[g] = w->y0_m + (double)iy * w->dy_m;
            pz[g] = w->z0_m + (double)iz * w->dz_m;
            double dd = py[g] * py[g] + (pz[g] - p->hub_height_m) * (pz[g] - p->hub_height_m);
            if (dd < best - 1e-9) {
                best = dd;
                hub = g;
            }
        }
    perm[0] = hub;
    for (size_t g = 0, k = 1; g < np; g++)
        if (g != hub)
            perm[k++] = g;
    double rmin = INFINITY;
    for (size_t a = 0; a < np; a++)
        for (size_t b = 0; b < np; b++) {
            size_t ga = perm[a], gb = perm[b];
            double r = hypot(py[ga] - py[gb], pz[ga] - pz[gb]);
            rr[a * np + b] = r;
            if (a != b && r < rmin)
                rmin = r;
        }

    struct aero_rng rng;
    aero_rng_seed(&rng, p->seed);
    for (int k = 0; k < 3; k++) {
        memset(X, 0, np * nf * sizeof(fftw_complex));
        for (size_t m = 1; m + 1 < nf; m++) {
            double f = (double)m * df;
            double amp = sqrt(owt_wind_kaimal_psd(k, f, sigma1, V, lambda1) * df / 2.0);
            for (size_t j = 0; j < np; j++)
                ph[j] = cexp(I * 2.0 * M_PI * aero_rng_uniform(&rng));
            double c = 12.0 * sqrt((f / V) * (f / V) +
                                   (0.12 / (8.1 * lambda1)) * (0.12 / (8.1 * lambda1)));
            if (k != 0 || exp(-c * rmin) < 1e-12) {
                for (size_t a = 0; a < np; a++) {
                    double complex x = amp * ph[a];
                    X[perm[a] * nf + m] = x;
                }
                continue;
            }
            /* lower triangle, column-major: cm[b * np + a] = C(a, b), a >= b */
            for (size_t b = 0; b < np; b++)
                for (size_t a = b; a < np; a++)
                    cm[b * np + a] = exp(-c * rr[a * np + b]);
            lapack_int info =
                LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', (lapack_int)np, cm, (lapack_int)np);
            if (info != 0) {
                rc = OWT_E_LINALG;
                goto done;
            }
            for (size_t a = 0; a < np; a++) {
                double complex x = 0.0;
                for (size_t b = 0; b <= a; b++)
                    x += cm[b * np + a] * ph[b];
                x *= amp;
                X[perm[a] * nf + m] = x;
            }
        }
        for (size_t g = 0; g < np; g++) {
            memcpy(spec, X + g * nf, nf * sizeof(fftw_complex));
            fftw_execute(plan);
            size_t iy = g % ny, iz = g / ny;
            double mean = 0.0;
            if (k == 0)
                mean = pz[g] > 0.0 ? V * pow(pz[g] / p->hub_height_m, p->shear_exp) : 0.0;
            for (size_t it = 0; it < nt; it++)
                w->vel_mps[((it * nz + iz) * ny + iy) * 3 + (size_t)k] = (float)(mean + ts[it]);
        }
    }
done:
    if (plan)
        fftw_destroy_plan(plan);
    fftw_free(ts);
    fftw_free(spec);
    fftw_free(X);
    free(ph);
    free(rr);
    free(cm);
    free(perm);
    free(py);
    if (rc)
        owt_wind_free(&w);
    *out = w;
    return rc;
}
