/* SPDX-License-Identifier: MIT */
/*
 * Exact signed integers of fixed capacity for the line code's rare paths:
 * coordinates snapped to 1/256 px from any finite double are below 2^1033,
 * so sums and products of two of them stay below 2^2070 < 2^(32 BIGINT_LIMBS).
 * Values are small structs passed by pointer and returned by value; nothing
 * allocates. The results of all functions may alias their arguments.
 */
#ifndef RASTER_BIGINT_H
#define RASTER_BIGINT_H

#include <stdbool.h>
#include <stdint.h>

#define BIGINT_LIMBS 68

/* Sign and magnitude d[0 .. n), least significant limb first, d[n - 1] != 0; zero is n == 0. */
struct bigint {
	uint32_t d[BIGINT_LIMBS];
	int n;
	bool neg;
};

struct bigint bigint_from_i64(int64_t v);
/* floor(256 x + 1/2) exactly, for a finite x. */
struct bigint bigint_snap(double x);

int bigint_sign(const struct bigint *a);
int bigint_cmp(const struct bigint *a, const struct bigint *b);
/* |a| < 2^bits, bits in 1 .. 63. */
bool bigint_fits(const struct bigint *a, int bits);
/* a clamped to [-2^62, 2^62]. */
int64_t bigint_to_i64(const struct bigint *a);

struct bigint bigint_add(const struct bigint *a, const struct bigint *b);
struct bigint bigint_sub(const struct bigint *a, const struct bigint *b);
struct bigint bigint_mul(const struct bigint *a, const struct bigint *b);
/* In place on magnitudes, for the per-pixel walk: r += |b|; r -= |b| when |r| >= |b|. */
void bigint_add_in(struct bigint *r, const struct bigint *b);
void bigint_sub_in(struct bigint *r, const struct bigint *b);
/* floor(a / b) for b > 0; *rem (may be NULL) gets a - b floor(a / b), in [0, b). */
struct bigint bigint_divfloor(const struct bigint *a, const struct bigint *b, struct bigint *rem);

#endif
