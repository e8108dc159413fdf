/* SPDX-License-Identifier: MIT */
/*
 * The oracle's arbitrary-precision integers (internal to tests/oracle/).
 *
 * Sign-magnitude, base 2^32 limbs, fixed capacity: enough for exact sums
 * and products of any finite doubles scaled to a common exponent (a double
 * is at most 2098 bits wide then, a product of two 4196). Schoolbook
 * algorithms only, chosen for being obviously right, not fast. Exceeding
 * the capacity is a bug in the caller and aborts.
 */
#ifndef ORACLE_BIGINT_H
#define ORACLE_BIGINT_H

#include <stdbool.h>
#include <stdint.h>

#define BIG_LIMBS 160

/* d[0 .. n) is the magnitude, least significant first, d[n - 1] != 0; zero is n == 0, !neg. */
struct big {
	uint32_t d[BIG_LIMBS];
	int n;
	bool neg;
};

void big_from_i64(struct big *r, int64_t v);
/* r = 2^bits. */
void big_pow2(struct big *r, unsigned bits);
/* Split a finite x into r * 2^exp exactly; exp is meaningless for 0. */
void big_from_double(struct big *r, int *exp, double x);

int big_sign(const struct big *a);
int big_cmp(const struct big *a, const struct big *b);
/* Number of significant bits of |a|, 0 for zero. */
int big_bitlen(const struct big *a);

/* r may alias a or b in all of these. */
void big_neg(struct big *r, const struct big *a);
void big_abs(struct big *r, const struct big *a);
void big_shl(struct big *r, const struct big *a, unsigned bits);
void big_add(struct big *r, const struct big *a, const struct big *b);
void big_sub(struct big *r, const struct big *a, const struct big *b);
void big_mul(struct big *r, const struct big *a, const struct big *b);
/* Floor division: q = floor(a / b), m = a - q b (sign of b); b != 0. */
void big_divmod(struct big *q, struct big *m, const struct big *a, const struct big *b);

/* a as int64 when it fits: true; false otherwise. */
bool big_to_i64(const struct big *a, int64_t *out);
/* n / d * 2^exp rounded to a double (within 2 ulp); d != 0. */
double big_ratio_to_double(const struct big *n, const struct big *d, int exp);

#endif
