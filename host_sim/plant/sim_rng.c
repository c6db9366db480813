// SPDX-License-Identifier: Apache-2.0
/*
 * sim_rng.c - xorshift64* and Box-Muller (see sim_rng.h).
 */
#include "sim_rng.h"

#include <math.h>

#include "fja_math.h"

static uint64_t splitmix64(uint64_t x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

void sim_rng_seed(sim_rng_t *r, uint64_t seed)
{
    r->s = splitmix64(seed);
    if (r->s == 0u) {
        r->s = 0x9E3779B97F4A7C15ull; /* xorshift must never hold 0 */
    }
    r->spare = 0.0;
    r->has_spare = false;
}

uint64_t sim_rng_next(sim_rng_t *r)
{
    uint64_t s = r->s;
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    r->s = s;
    return s * 2685821657736338717ull;
}

double sim_rng_uniform(sim_rng_t *r)
{
    /* 53 random bits, offset by half a step so 0 and 1 never occur. */
    const uint64_t bits = sim_rng_next(r) >> 11;
    return ((double)bits + 0.5) * (1.0 / 9007199254740992.0);
}

double sim_rng_gauss(sim_rng_t *r)
{
    if (r->has_spare) {
        r->has_spare = false;
        return r->spare;
    }
    const double u1 = sim_rng_uniform(r);
    const double u2 = sim_rng_uniform(r);
    const double rad = sqrt(-2.0 * log(u1));
    r->spare = rad * sin(FJA_TWO_PI * u2);
    r->has_spare = true;
    return rad * cos(FJA_TWO_PI * u2);
}
