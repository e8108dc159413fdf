/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <string.h>

#include "bigint.h"

static void normalize(struct bigint *a)
{
	while (a->n > 0 && a->d[a->n - 1] == 0)
		a->n--;
	if (a->n == 0)
		a->neg = false;
}

struct bigint bigint_from_i64(int64_t v)
{
	struct bigint r = {.neg = v < 0};
	uint64_t m = v < 0 ? -(uint64_t)v : (uint64_t)v;

	r.d[0] = (uint32_t)m;
	r.d[1] = (uint32_t)(m >> 32);
	r.n = 2;
	normalize(&r);
	return r;
}

static struct bigint shift_left(const struct bigint *a, int bits)
{
	struct bigint r = {.neg = a->neg};
	int limbs = bits / 32, sh = bits % 32;

	for (int i = a->n - 1; i >= 0; i--) {
		uint64_t v = (uint64_t)a->d[i] << sh;
		r.d[i + limbs + 1] |= (uint32_t)(v >> 32);
		r.d[i + limbs] |= (uint32_t)v;
	}
	r.n = a->n + limbs + 1;
	normalize(&r);
	return r;
}

/*
 * Below 2^54, 256 x < 2^62 and v - floor(v) is exact, so the rounding is
 * exact too. Above, x is an integer m 2^e with a 53-bit m and 256 x is exact.
 */
struct bigint bigint_snap(double x)
{
	if (fabs(x) < 0x1p54) {
		double v = 256.0 * x, f = floor(v);

		return bigint_from_i64((int64_t)f + (v - f >= 0.5));
	}
	int e;
	double m = frexp(x, &e);
	struct bigint r = bigint_from_i64((int64_t)ldexp(m, 53));

	return shift_left(&r, e - 53 + 8);
}

int bigint_sign(const struct bigint *a)
{
	return a->n == 0 ? 0 : a->neg ? -1 : 1;
}

static int cmp_mag(const struct bigint *a, const struct bigint *b)
{
	if (a->n != b->n)
		return a->n < b->n ? -1 : 1;
	for (int i = a->n - 1; i >= 0; i--) {
		if (a->d[i] != b->d[i])
			return a->d[i] < b->d[i] ? -1 : 1;
	}
	return 0;
}

int bigint_cmp(const struct bigint *a, const struct bigint *b)
{
	int sa = bigint_sign(a), sb = bigint_sign(b);

	if (sa != sb)
		return sa < sb ? -1 : 1;
	return sa < 0 ? -cmp_mag(a, b) : cmp_mag(a, b);
}

bool bigint_fits(const struct bigint *a, int bits)
{
	if (a->n > 2)
		return false;
	uint64_t m = a->d[0] | (a->n > 1 ? (uint64_t)a->d[1] << 32 : 0);

	return m >> bits == 0;
}

int64_t bigint_to_i64(const struct bigint *a)
{
	const int64_t lim = INT64_C(1) << 62;

	if (!bigint_fits(a, 62))
		return a->neg ? -lim : lim;
	int64_t m = (int64_t)(a->d[0] | (a->n > 1 ? (uint64_t)a->d[1] << 32 : 0));

	return a->neg ? -m : m;
}

/* |a| + |b| with the sign neg. */
static struct bigint add_mag(const struct bigint *a, const struct bigint *b, bool neg)
{
	struct bigint r = {.neg = neg};
	int n = a->n > b->n ? a->n : b->n;
	uint64_t carry = 0;

	for (int i = 0; i < n; i++) {
		carry += (uint64_t)(i < a->n ? a->d[i] : 0) + (i < b->n ? b->d[i] : 0);
		r.d[i] = (uint32_t)carry;
		carry >>= 32;
	}
	r.d[n] = (uint32_t)carry;
	r.n = n + 1;
	normalize(&r);
	return r;
}

/* |a| - |b| with the sign neg, for |a| >= |b|. */
static struct bigint sub_mag(const struct bigint *a, const struct bigint *b, bool neg)
{
	struct bigint r = {.neg = neg, .n = a->n};
	int64_t borrow = 0;

	for (int i = 0; i < a->n; i++) {
		int64_t v = (int64_t)a->d[i] - (i < b->n ? b->d[i] : 0) - borrow;

		borrow = v < 0;
		r.d[i] = (uint32_t)(v + (borrow << 32));
	}
	normalize(&r);
	return r;
}

/* a + (negate ? -b : b). */
static struct bigint add_signed(const struct bigint *a, const struct bigint *b, bool negate)
{
	bool bneg = b->n != 0 && (b->neg != negate);

	if (a->neg == bneg)
		return add_mag(a, b, a->neg);
	if (cmp_mag(a, b) >= 0)
		return sub_mag(a, b, a->neg);
	return sub_mag(b, a, bneg);
}

struct bigint bigint_add(const struct bigint *a, const struct bigint *b)
{
	return add_signed(a, b, false);
}

struct bigint bigint_sub(const struct bigint *a, const struct bigint *b)
{
	return add_signed(a, b, true);
}

struct bigint bigint_mul(const struct bigint *a, const struct bigint *b)
{
	struct bigint r = {.neg = a->neg != b->neg, .n = a->n + b->n};

	for (int i = 0; i < a->n; i++) {
		uint64_t carry = 0;

		for (int j = 0; j < b->n; j++) {
			carry += (uint64_t)a->d[i] * b->d[j] + r.d[i + j];
			r.d[i + j] = (uint32_t)carry;
			carry >>= 32;
		}
		r.d[i + b->n] = (uint32_t)carry;
	}
	normalize(&r);
	return r;
}

/* Short division by a one-limb |b|. */
static void divmod_short(const struct bigint *a, uint32_t b, struct bigint *q, struct bigint *m)
{
	uint64_t rem = 0;

	*q = (struct bigint){.n = a->n};
	for (int i = a->n - 1; i >= 0; i--) {
		uint64_t cur = rem << 32 | a->d[i];

		q->d[i] = (uint32_t)(cur / b);
		rem = cur % b;
	}
	normalize(q);
	*m = bigint_from_i64((int64_t)rem);
}

/* r = 2 r + bit, in place. */
static void shift_in(struct bigint *r, uint32_t bit)
{
	for (int i = 0; i < r->n; i++) {
		uint32_t v = r->d[i];

		r->d[i] = v << 1 | bit;
		bit = v >> 31;
	}
	if (bit)
		r->d[r->n++] = bit;
}

void bigint_add_in(struct bigint *r, const struct bigint *b)
{
	uint64_t carry = 0;
	int n = r->n > b->n ? r->n : b->n;

	for (int i = 0; i < n; i++) {
		carry += (uint64_t)(i < r->n ? r->d[i] : 0) + (i < b->n ? b->d[i] : 0);
		r->d[i] = (uint32_t)carry;
		carry >>= 32;
	}
	r->n = n;
	if (carry)
		r->d[r->n++] = (uint32_t)carry;
}

void bigint_sub_in(struct bigint *r, const struct bigint *b)
{
	int64_t borrow = 0;

	for (int i = 0; i < r->n; i++) {
		int64_t v = (int64_t)r->d[i] - (i < b->n ? b->d[i] : 0) - borrow;

		borrow = v < 0;
		r->d[i] = (uint32_t)(v + (borrow << 32));
	}
	normalize(r);
}

/* Binary long division of magnitudes: q = |a| / |b|, m = |a| mod |b|. */
static void divmod_mag(const struct bigint *a, const struct bigint *b, struct bigint *q,
		       struct bigint *m)
{
	if (b->n == 1) {
		divmod_short(a, b->d[0], q, m);
		return;
	}
	*q = (struct bigint){.n = a->n};
	*m = (struct bigint){.n = 0};
	for (int bit = 32 * a->n - 1; bit >= 0; bit--) {
		shift_in(m, a->d[bit / 32] >> (bit % 32) & 1);
		if (cmp_mag(m, b) >= 0) {
			bigint_sub_in(m, b);
			q->d[bit / 32] |= UINT32_C(1) << (bit % 32);
		}
	}
	normalize(q);
}

struct bigint bigint_divfloor(const struct bigint *a, const struct bigint *b, struct bigint *rem)
{
	struct bigint q, m;

	divmod_mag(a, b, &q, &m);
	if (a->neg && m.n) {
		struct bigint one = bigint_from_i64(1);

		q = add_mag(&q, &one, false);
		m = sub_mag(b, &m, false);
	}
	q.neg = a->neg && q.n;
	if (rem)
		*rem = m;
	return q;
}
