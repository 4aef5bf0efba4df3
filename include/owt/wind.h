/* wind.h: the inflow seen by the rotor.
 *
 * Three kinds of field, one sampling call:
 * - steady: uniform speed at the hub with power-law shear (exponent may be 0);
 * - hub: a hub-height time series u(t) (piecewise linear), the same over the rotor apart
 *   from shear;
 * - full field: u, v, w on a y-z grid over time, either generated here (IEC 61400-1 normal
 *   turbulence model, Kaimal spectra, IEC exponential coherence of u, Veers' method,
 *   power-law mean shear) or read from a TurbSim `.bts` file. Taylor's frozen turbulence:
 *   the grid is convected at the hub mean speed, so a point x metres downwind sees the field
 *   at t - x / U_hub. Samples are bilinear in y-z and linear in time; the field repeats
 *   periodically in time (Veers' method produces a periodic record); outside the grid the
 *   nearest edge value is used.
 *
 * Frame: x downwind, y lateral (to the left looking downwind), z up from mean sea level;
 * the grid is centred on y = 0. Components: u along x, v along y, w along z.
 * Generation is deterministic: the same parameters and seed give a bit-identical field
 * (own xoshiro256** generator, FFTW in ESTIMATE mode).
 *
 * Create/generate/read/write allocate or do I/O and are not RT-safe; owt_wind_sample() and
 * owt_wind_sample_n() are RT-safe (no allocation, bounded work). */
#ifndef OWT_WIND_H
#define OWT_WIND_H

#include <stddef.h>
#include <stdint.h>

#include "owt/err.h"

struct owt_cfg_node;
struct owt_wind;

enum owt_wind_kind { OWT_WIND_STEADY = 1, OWT_WIND_HUB, OWT_WIND_GRID };

/* IEC 61400-1 turbulence categories A, B, C: I_ref = 0.16, 0.14, 0.12. */
enum owt_wind_class { OWT_WIND_CLASS_A = 0, OWT_WIND_CLASS_B, OWT_WIND_CLASS_C };

struct owt_wind_turb_params {
    double hub_speed_mps; /* mean u at the hub */
    double hub_height_m;  /* 170 for the IEA-22 */
    enum owt_wind_class turb_class;
    double shear_exp;         /* power-law exponent alpha (0.14 offshore) */
    size_t ny, nz;            /* grid points (>= 2 each) */
    double width_m, height_m; /* grid extent in y and z, centred on the hub */
    double dt_s;              /* time step of the record */
    size_t nt;                /* time samples (even; the record is periodic with nt*dt) */
    uint64_t seed;
    double lambda1_m; /* IEC turbulence scale parameter; <= 0: 0.7*min(z_hub, 60) = 42 m */
};

/* Defaults: class A, alpha 0.14, 15 x 15 points over 300 m x 300 m at 170 m, dt 0.1 s. */
void owt_wind_turb_defaults(struct owt_wind_turb_params *p, double hub_speed_mps, double duration_s,
                            uint64_t seed);
/* sigma_1 of the normal turbulence model: I_ref (0.75 V_hub + 5.6). */
double owt_wind_sigma1_mps(enum owt_wind_class c, double hub_speed_mps);

/* Kaimal spectrum (IEC 61400-1 Annex C, one-sided, per Hz) of component k = 0, 1, 2 (u, v, w)
 * for the given sigma_1 and Lambda_1: sigma_k = (1, 0.8, 0.5) sigma_1,
 * L_k = (8.1, 2.7, 0.66) Lambda_1, S_k(f) = 4 sigma_k^2 L_k/V / (1 + 6 f L_k/V)^(5/3). */
double owt_wind_kaimal_psd(int k, double f_Hz, double sigma1_mps, double hub_speed_mps,
                           double lambda1_m);
/* IEC exponential coherence of u between two points r metres apart:
 * exp(-12 sqrt((f r / V)^2 + (0.12 r / L_c)^2)), L_c = 8.1 Lambda_1. */
double owt_wind_iec_coherence(double f_Hz, double dist_m, double hub_speed_mps, double lambda1_m);

int owt_wind_steady(double hub_speed_mps, double hub_height_m, double shear_exp,
                    struct owt_wind **out);
/* Hub-height series: n samples (t_s increasing), copied. */
int owt_wind_hub_series(const double *t_s, const double *u_mps, size_t n, double hub_height_m,
                        double shear_exp, struct owt_wind **out);
/* Generate a turbulent field (Veers' method). Returns OWT_E_RANGE for bad parameters,
 * OWT_E_LINALG if a coherence matrix is not positive definite, OWT_E_NOMEM. */
int owt_wind_generate(const struct owt_wind_turb_params *p, struct owt_wind **out);

/* From the `wind` config mapping: `kind: steady | hub | turbulent | bts` with its keys
 * (see config/wind.yaml). */
int owt_wind_create(const struct owt_cfg_node *wind, struct owt_wind **out, struct owt_diag *d);
void owt_wind_free(struct owt_wind **w); /* NULL-safe, clears *w */

/* TurbSim full-field binary (.bts, header ID 7 = not periodic, 8 = periodic, as TurbSim writes): velocities stored as
 * int16 with a per-component slope/intercept, so a round trip is exact to
 * (range / 65534). The tower points are written as none (ntwr = 0) and skipped on read. */
int owt_wind_write_bts(const struct owt_wind *w, const char *path, const char *description);
int owt_wind_read_bts(const char *path, double hub_height_m_override, struct owt_wind **out,
                      struct owt_diag *d); /* override <= 0: use the file's zhub */

/* Velocity (u, v, w) at time t and point (x, y, z); RT-safe. */
void owt_wind_sample(const struct owt_wind *w, double t_s, double x_m, double y_m, double z_m,
                     double uvw_mps[3]);
/* The same at n points (x_m[p], y_m[p], z_m[p]) at time t: uvw_mps[3 p + k], each bit for
 * bit what owt_wind_sample() gives for that point, the field's constants read once for the
 * batch; RT-safe. */
void owt_wind_sample_n(const struct owt_wind *w, double t_s, size_t n, const double *x_m,
                       const double *y_m, const double *z_m, double *uvw_mps);

enum owt_wind_kind owt_wind_kind(const struct owt_wind *w);
double owt_wind_hub_speed_mps(const struct owt_wind *w); /* mean u at the hub */
double owt_wind_hub_height_m(const struct owt_wind *w);

/* Grid access (full fields only; otherwise zero sizes / NULL). Layout of the velocity array:
 * index ((it * nz + iz) * ny + iy) * stride + k, k = 0, 1, 2 for u, v, w; z from bottom up,
 * y from -width/2 to +width/2. u includes the mean (with shear). The floats k = 3, 4, 5 of
 * each point are the sampler's copy of w, u, v at the next time step (step 0 after the last
 * of a periodic record). */
struct owt_wind_grid {
    size_t nt, ny, nz;
    double dt_s, dy_m, dz_m;
    double y0_m, z0_m;    /* first grid point */
    size_t stride;        /* floats from one point to the next: 6 */
    const float *vel_mps; /* borrowed */
};
int owt_wind_grid(const struct owt_wind *w, struct owt_wind_grid *g);

#endif
