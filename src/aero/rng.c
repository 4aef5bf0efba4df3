/* rng.c: xoshiro256** 1.0 (D. Blackman, S. Vigna, 2018, public domain reference code at
 * prng.di.unimi.it), state seeded with splitmix64 so any 64-bit seed is usable. Our own
 * generator so that fields are bit-identical across C libraries (rand() is not). */
#include "aero_impl.h"

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return z ^ (z >> 31);
}

void aero_rng_seed(struct aero_rng *r, uint64_t seed)
{
    uint64_t x = seed;
    for (int i = 0; i < 4; i++)
        r->s[i] = splitmix64(&x);
}

uint64_t aero_rng_next(struct aero_rng *r)
{
    uint64_t *s = r->s;
    uint64_t res = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return res;
}

double aero_rng_uniform(struct aero_rng *r)
{
    return (double)(aero_rng_next(r) >> 11) * 0x1.0p-53;
}
