/* SPDX-License-Identifier: MIT */
/*
 * The seeded randomness of the sampling modes: a 32-bit integer hash of a
 * seed and a sample's integer coordinates, so that a seed gives the same
 * samples whatever else is drawn (no state between calls).
 */
#ifndef RASTER_HASH_H
#define RASTER_HASH_H

#include <stdint.h>

/* A 32-bit integer hash with good avalanche (lowbias32). */
static inline uint32_t hash_mix(uint32_t x)
{
	x ^= x >> 16;
	x *= 0x7feb352du;
	x ^= x >> 15;
	x *= 0x846ca68bu;
	x ^= x >> 16;
	return x;
}

/* The hash of seed and three coordinates. */
static inline uint32_t hash_of(uint32_t seed, int32_t a, int32_t b, int32_t c)
{
	return hash_mix(seed ^
			hash_mix((uint32_t)a ^ hash_mix((uint32_t)b ^ hash_mix((uint32_t)c))));
}

#endif
