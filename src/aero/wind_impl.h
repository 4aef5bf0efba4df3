/* wind_impl.h: the wind field object shared by wind.c (sampling, config), wind_gen.c
 * (Veers' method) and bts.c (TurbSim files). */
#ifndef OWT_WIND_IMPL_H
#define OWT_WIND_IMPL_H

#include <stddef.h>

#include "owt/wind.h"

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
    float *vel_mps; /* ((it * nz + iz) * ny + iy) * 3 + k */
};

/* Allocate an empty full-field object (vel_mps of nt*ny*nz*3 floats, zeroed). */
int wind_grid_alloc(size_t nt, size_t ny, size_t nz, struct owt_wind **out);

#endif
