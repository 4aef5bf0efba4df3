/* wind_impl.h: the wind field object shared by wind.c (sampling, config), wind_gen.c
 * (Veers' method) and bts.c (TurbSim files). */
#ifndef OWT_WIND_IMPL_H
#define OWT_WIND_IMPL_H

#include <stddef.h>

#include "owt/wind.h"

/* Floats per point and time step of the full field: u, v, w at the step, then w, u, v at the
 * next step (the first after the last for a periodic record, the last again otherwise), so
 * the two time planes a sample interpolates between are one address. */
#define WIND_POINT_FLOATS 6

/* The sampler's constants, set once the field is complete (wind_grid_finish). */
struct wind_sampler {
    double yz0_m[2], dyz_m[2], n1yz[2], imaxyz[2]; /* y in [0], z in [1]; see grid_axis */
    double t_dx_s, t_n1, per;                      /* time axis as one of grid_axis; nt */
    size_t t_imax;
    ptrdiff_t plane, row, oy, oz; /* floats: time step, z row; next point in y, in z */
    int taylor, full;             /* full: two points or more in y and in z */
    int avx;                      /* the AVX loop for the full, periodic, Taylor case (same bits) */
};

struct owt_wind {
    enum owt_wind_kind kind;
    double hub_speed_mps, hub_height_m, shear_exp;
    /* hub series */
    size_t nh;
    double *h_t_s, *h_u_mps;
    /* full field */
    size_t nt, ny, nz;
    double dt_s, dy_m, dz_m, y0_m, z0_m;
    int periodic;
    float *vel_mps; /* ((it * nz + iz) * ny + iy) * WIND_POINT_FLOATS + k, see above */
    struct wind_sampler smp;
};

/* Allocate an empty full-field object (vel_mps of nt*ny*nz*WIND_POINT_FLOATS floats,
 * zeroed). The builder fills k = 0, 1, 2 of every point and step, sets the sizes, spacings,
 * hub values and periodic, then calls wind_grid_finish(). */
int wind_grid_alloc(size_t nt, size_t ny, size_t nz, struct owt_wind **out);
/* The next step's values of every point and the sampler's constants. */
void wind_grid_finish(struct owt_wind *w);
/* The AVX loop on (if the CPU has AVX) or off, for the test of both against the reference. */
void wind_sampler_avx(struct owt_wind *w, int on);

#endif
