/* aero_impl.h: private pieces shared by the aero sources. */
#ifndef OWT_AERO_IMPL_H
#define OWT_AERO_IMPL_H

#include <stddef.h>
#include <stdint.h>

/* Upper bound on blade elements (warm-start storage lives inside struct owt_aero). */
#define AERO_MAX_ELEM 1024

/* Airfoil polar, piecewise linear in the angle of attack (radians, increasing). */
struct aero_polar {
    size_t n;
    const double *alpha_rad, *cl, *cd, *cm;
};

/* xoshiro256** (Blackman & Vigna 2018), seeded through splitmix64. */
struct aero_rng {
    uint64_t s[4];
};
void aero_rng_seed(struct aero_rng *r, uint64_t seed);
uint64_t aero_rng_next(struct aero_rng *r);
double aero_rng_uniform(struct aero_rng *r); /* [0, 1), 53 bits */

#endif
