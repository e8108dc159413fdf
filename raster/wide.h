/* SPDX-License-Identifier: MIT */
/*
 * Exact signed integers of fixed capacity for the line code's rare paths:
 * coordinates snapped to 1/256 px from any finite double are below 2^1033,
 * so sums and products of two of them stay below 2^2070 < 2^(32 WIDE_LIMBS).
 * Values are small structs passed by pointer and returned by value; nothing
 * allocates. The results of all functions may alias their arguments.
 */
#ifndef RASTER_WIDE_H
#define RASTER_WIDE_H

#include <stdbool.h>
#include <stdint.h>

#define WIDE_LIMBS 68

/* Sign and magnitude d[0 .. n), least significant limb first, d[n - 1] != 0; zero is n == 0. */
struct wide {
	uint32_t d[WIDE_LIMBS];
	int n;
	bool neg;
};

struct wide wide_from_i64(int64_t v);
/* floor(256 x + 1/2) exactly, for a finite x. */
struct wide wide_snap(double x);

int wide_sign(const struct wide *a);
int wide_cmp(const struct wide *a, const struct wide *b);
/* |a| < 2^bits, bits in 1 .. 63. */
bool wide_fits(const struct wide *a, int bits);
/* a clamped to [-2^62, 2^62]. */
int64_t wide_to_i64(const struct wide *a);

struct wide wide_add(const struct wide *a, const struct wide *b);
struct wide wide_sub(const struct wide *a, const struct wide *b);
struct wide wide_mul(const struct wide *a, const struct wide *b);
/* In place on magnitudes, for the per-pixel walk: r += |b|; r -= |b| when |r| >= |b|. */
void wide_add_in(struct wide *r, const struct wide *b);
void wide_sub_in(struct wide *r, const struct wide *b);
/* floor(a / b) for b > 0; *rem (may be NULL) gets a - b floor(a / b), in [0, b). */
struct wide wide_divfloor(const struct wide *a, const struct wide *b, struct wide *rem);

#endif
