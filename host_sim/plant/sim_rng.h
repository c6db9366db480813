// SPDX-License-Identifier: Apache-2.0
/*
 * sim_rng.h - a small deterministic pseudo-random generator for the plant's
 * sensor noise.
 *
 * Algorithm: xorshift64* (Vigna, "An experimental exploration of Marsaglia's
 * xorshift generators", 2016): state s, s ^= s >> 12, s ^= s << 25,
 * s ^= s >> 27, output s * 2685821657736338717.  The seed is spread with
 * splitmix64 first, so any seed (0 included) gives a good nonzero state.
 * Gaussian samples come from the Box-Muller transform; the second sample of
 * each pair is kept for the next call.
 *
 * The caller owns the state; the same seed always gives the same sequence on
 * every host (no libc rand(), no globals).
 */
#ifndef SIM_RNG_H
#define SIM_RNG_H

#include <stdbool.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint64_t s;   /**< xorshift state, never 0 */
    double spare; /**< second Box-Muller sample */
    bool has_spare;
} sim_rng_t;

/** Start the generator from any 64-bit seed. */
void sim_rng_seed(sim_rng_t *r, uint64_t seed);

/** Next 64 random bits. */
uint64_t sim_rng_next(sim_rng_t *r);

/** Uniform in the open interval (0, 1). */
double sim_rng_uniform(sim_rng_t *r);

/** Standard normal sample (mean 0, variance 1). */
double sim_rng_gauss(sim_rng_t *r);

#ifdef __cplusplus
}
#endif

#endif /* SIM_RNG_H */
