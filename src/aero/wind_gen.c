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

/* the work arrays of one generation: point positions (py, pz: np each), the factorisation
 * order (perm, hub first), distances in that order (rr), the coherence matrix and its
 * factor (cm), the phases (ph), the Fourier coefficients of every point (X: np x nf), and
 * one point's spectrum and time series for the inverse FFT (spec, ts) */
struct wind_work {
    size_t np, nf, nt;
    double *py, *pz, *cm, *rr, *ts;
    size_t *perm;
    double complex *ph;
    fftw_complex *X, *spec;
    fftw_plan plan;
    double rmin_m; /* the distance of the two nearest points */
};

static void work_free(struct wind_work *k)
{
    if (k->plan)
        fftw_destroy_plan(k->plan);
    fftw_free(k->ts);
    fftw_free(k->spec);
    fftw_free(k->X);
    free(k->ph);
    free(k->rr);
    free(k->cm);
    free(k->perm);
    free(k->py);
}

static int work_alloc(struct wind_work *k, size_t np, size_t nt)
{
    const size_t nf = nt / 2 + 1;
    memset(k, 0, sizeof *k);
    k->np = np;
    k->nf = nf;
    k->nt = nt;
    k->py = malloc(2 * np * sizeof(double));
    k->perm = malloc(np * sizeof(size_t));
    k->cm = malloc(np * np * sizeof(double));
    k->rr = malloc(np * np * sizeof(double));
    k->ph = malloc(np * sizeof(double complex));
    k->X = fftw_malloc(np * nf * sizeof(fftw_complex));
    k->spec = fftw_malloc(nf * sizeof(fftw_complex));
    k->ts = fftw_malloc(nt * sizeof(double));
    if (!k->py || !k->perm || !k->cm || !k->rr || !k->ph || !k->X || !k->spec || !k->ts)
        return OWT_E_NOMEM;
    k->plan = fftw_plan_dft_c2r_1d((int)nt, k->spec, k->ts, FFTW_ESTIMATE);
    if (!k->plan)
        return OWT_E_NOMEM;
    k->pz = k->py + np;
    return 0;
}

/* the grid points of w, their order (the point nearest the hub first, then the others in
 * grid order), their distances in that order and the smallest one */
static void work_points(struct wind_work *k, const struct owt_wind *w, size_t ny, size_t nz,
                        double hub_height_m)
{
    const size_t np = k->np;
    double *py = k->py, *pz = k->pz;
    size_t hub = 0;
    double best = INFINITY;
    for (size_t iz = 0; iz < nz; iz++)
        for (size_t iy = 0; iy < ny; iy++) {
            size_t g = iz * ny + iy;
            py[g] = w->y0_m + (double)iy * w->dy_m;
            pz[g] = w->z0_m + (double)iz * w->dz_m;
            double dd = py[g] * py[g] + (pz[g] - hub_height_m) * (pz[g] - hub_height_m);
            if (dd < best - 1e-9) {
                best = dd;
                hub = g;
            }
        }
    k->perm[0] = hub;
    for (size_t g = 0, j = 1; g < np; g++)
        if (g != hub)
            k->perm[j++] = g;
    double rmin = INFINITY;
    for (size_t a = 0; a < np; a++)
        for (size_t b = 0; b < np; b++) {
            size_t ga = k->perm[a], gb = k->perm[b];
            double r = hypot(py[ga] - py[gb], pz[ga] - pz[gb]);
            k->rr[a * np + b] = r;
            if (a != b && r < rmin)
                rmin = r;
        }
    k->rmin_m = rmin;
}

/* the Fourier coefficients X of velocity component comp (0 u, 1 v, 2 w) at every point,
 * the phases drawn from rng in frequency, then point order */
static int work_coeffs(struct wind_work *k, int comp, double sigma1, double V, double lambda1,
                       double df, struct aero_rng *rng)
{
    const size_t np = k->np, nf = k->nf;
    double *cm = k->cm;
    memset(k->X, 0, np * nf * sizeof(fftw_complex));
    for (size_t m = 1; m + 1 < nf; m++) {
        double f = (double)m * df;
        double amp = sqrt(owt_wind_kaimal_psd(comp, f, sigma1, V, lambda1) * df / 2.0);
        for (size_t j = 0; j < np; j++)
            k->ph[j] = cexp(I * 2.0 * M_PI * aero_rng_uniform(rng));
        double c =
            12.0 * sqrt((f / V) * (f / V) + (0.12 / (8.1 * lambda1)) * (0.12 / (8.1 * lambda1)));
        if (comp != 0 || exp(-c * k->rmin_m) < 1e-12) {
            for (size_t a = 0; a < np; a++) {
                double complex x = amp * k->ph[a];
                k->X[k->perm[a] * nf + m] = x;
            }
            continue;
        }
        /* lower triangle, column-major: cm[b * np + a] = C(a, b), a >= b */
        for (size_t b = 0; b < np; b++)
            for (size_t a = b; a < np; a++)
                cm[b * np + a] = exp(-c * k->rr[a * np + b]);
        lapack_int info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', (lapack_int)np, cm, (lapack_int)np);
        if (info != 0)
            return OWT_E_LINALG;
        for (size_t a = 0; a < np; a++) {
            double complex x = 0.0;
            for (size_t b = 0; b <= a; b++)
                x += cm[b * np + a] * k->ph[b];
            x *= amp;
            k->X[k->perm[a] * nf + m] = x;
        }
    }
    return 0;
}

/* each point's time series of component comp by the inverse FFT into w (u: plus the
 * power-law mean) */
static void work_series(struct wind_work *k, struct owt_wind *w, int comp, size_t ny, size_t nz,
                        const struct owt_wind_turb_params *p)
{
    const size_t nf = k->nf, nt = k->nt;
    for (size_t g = 0; g < k->np; g++) {
        memcpy(k->spec, k->X + g * nf, nf * sizeof(fftw_complex));
        fftw_execute(k->plan);
        size_t iy = g % ny, iz = g / ny;
        double mean = 0.0;
        if (comp == 0)
            mean = k->pz[g] > 0.0 ? p->hub_speed_mps * pow(k->pz[g] / p->hub_height_m, p->shear_exp)
                                  : 0.0;
        for (size_t it = 0; it < nt; it++)
            w->vel_mps[((it * nz + iz) * ny + iy) * WIND_POINT_FLOATS + (size_t)comp] =
                (float)(mean + k->ts[it]);
    }
}

int owt_wind_generate(const struct owt_wind_turb_params *p, struct owt_wind **out)
{
    *out = NULL;
    if (!(p->hub_speed_mps > 0.0) || !(p->hub_height_m > 0.0) || p->ny < 2 || p->nz < 2 ||
        p->ny * p->nz > 4096 || !(p->width_m > 0.0) || !(p->height_m > 0.0) || !(p->dt_s > 0.0) ||
        p->nt < 4 || (p->nt & 1u) || !isfinite(p->shear_exp) || (int)p->turb_class < 0 ||
        (int)p->turb_class > 2 || !(p->hub_height_m - 0.5 * p->height_m > 0.0))
        return OWT_E_RANGE;
    const size_t ny = p->ny, nz = p->nz, np = ny * nz, nt = p->nt;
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

    struct wind_work k;
    rc = work_alloc(&k, np, nt);
    if (!rc) {
        work_points(&k, w, ny, nz, p->hub_height_m);
        struct aero_rng rng;
        aero_rng_seed(&rng, p->seed);
        for (int comp = 0; comp < 3 && !rc; comp++) {
            rc = work_coeffs(&k, comp, sigma1, V, lambda1, df, &rng);
            if (!rc)
                work_series(&k, w, comp, ny, nz, p);
        }
    }
    work_free(&k);
    if (rc)
        owt_wind_free(&w);
    else
        wind_grid_finish(w);
    *out = w;
    return rc;
}
