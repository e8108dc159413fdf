/* SPDX-License-Identifier: MIT */
/*
 * The random numbers of the unit tests: xorshift64 from a seed the test
 * names (RNG_SEED, defined before this header), so that a failure repeats
 * run after run.
 */
#ifndef TESTS_RNG_H
#define TESTS_RNG_H

#include <stdint.h>

static uint64_t rng = RNG_SEED;

/* Uniform in [0, 1), 53 bits. */
static inline double rnd(void)
{
	rng ^= rng << 13;
	rng ^= rng >> 7;
	rng ^= rng << 17;
	return (double)(rng >> 11) / 9007199254740992.0;
}

static inline double rnd_in(double lo, double hi)
{
	return lo + (hi - lo) * rnd();
}

/* Uniform in lo .. hi, both included. */
static inline int rnd_int(int lo, int hi)
{
	return lo + (int)(rnd() * (hi - lo + 1));
}

#endif
