// SPDX-License-Identifier: MIT
/* Schoolbook arbitrary-precision integers for the exact oracles. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bigint.h"

static void trim(struct big *r)
{
	while (r->n > 0 && r->d[r->n - 1] == 0)
		r->n--;
	if (r->n == 0)
		r->neg = false;
}

static void need(int limbs)
{
	if (limbs > BIG_LIMBS)
		abort();
}

void big_from_i64(struct big *r, int64_t v)
{
	uint64_t m = v < 0 ? 0 - (uint64_t)v : (uint64_t)v;

	r->neg = v < 0;
	r->d[0] = (uint32_t)m;
	r->d[1] = (uint32_t)(m >> 32);
	r->n = 2;
	trim(r);
}

void big_pow2(struct big *r, unsigned bits)
{
	struct big one;

	big_from_i64(&one, 1);
	big_shl(r, &one, bits);
}

void big_from_double(struct big *r, int *exp, double x)
{
	int e;
	double f = frexp(x, &e); /* x = f 2^e, 0.5 <= |f| < 1 */

	big_from_i64(r, (int64_t)ldexp(f, 53));
	*exp = e - 53;
}

int big_sign(const struct big *a)
{
	return a->n == 0 ? 0 : a->neg ? -1 : 1;
}

/* The sign of a - b: the oracle orders numbers only by subtracting them. */
int big_cmp(const struct big *a, const struct big *b)
{
	struct big d;

	big_sub(&d, a, b);
	return big_sign(&d);
}

int big_bitlen(const struct big *a)
{
	if (a->n == 0)
		return 0;
	int bits = 32 * (a->n - 1);
	for (uint32_t top = a->d[a->n - 1]; top; top >>= 1)
		bits++;
	return bits;
}

void big_neg(struct big *r, const struct big *a)
{
	*r = *a;
	r->neg = !a->neg && a->n > 0;
}

void big_abs(struct big *r, const struct big *a)
{
	*r = *a;
	r->neg = false;
}

void big_shl(struct big *r, const struct big *a, unsigned bits)
{
	int limbs = (int)(bits / 32), s = (int)(bits % 32);
	struct big t = {.n = a->n + limbs + 1, .neg = a->neg};

	if (a->n == 0) {
		*r = *a;
		return;
	}
	need(t.n);
	memset(t.d, 0, sizeof(t.d[0]) * (size_t)t.n);
	for (int i = 0; i < a->n; i++) {
		uint64_t v = (uint64_t)a->d[i] << s;
		t.d[i + limbs] |= (uint32_t)v;
		t.d[i + limbs + 1] = (uint32_t)(v >> 32);
	}
	trim(&t);
	*r = t;
}

/* |r| = |a| + |b| */
static void mag_add(struct big *r, const struct big *a, const struct big *b)
{
	int n = a->n > b->n ? a->n : b->n;
	uint64_t carry = 0;

	need(n + 1);
	for (int i = 0; i < n; i++) {
		carry += (i < a->n ? a->d[i] : 0) + (uint64_t)(i < b->n ? b->d[i] : 0);
		r->d[i] = (uint32_t)carry;
		carry >>= 32;
	}
	r->d[n] = (uint32_t)carry;
	r->n = n + 1;
}

/*
 * |r| = |a| - |b| modulo 2^(32 n), n the longer length, untrimmed. Returns
 * the borrow out of the top limb: 1 exactly when |a| < |b|.
 */
static int mag_sub(struct big *r, const struct big *a, const struct big *b)
{
	int n = a->n > b->n ? a->n : b->n;
	int64_t borrow = 0;

	for (int i = 0; i < n; i++) {
		int64_t v = (int64_t)(i < a->n ? a->d[i] : 0) - (i < b->n ? b->d[i] : 0) - borrow;
		borrow = v < 0;
		r->d[i] = (uint32_t)(v + (borrow ? (int64_t)1 << 32 : 0));
	}
	r->n = n;
	return (int)borrow;
}

/* r = a + (b_neg ? -|b| : |b|) */
static void add_signed(struct big *r, const struct big *a, const struct big *b, bool b_neg)
{
	struct big t;

	if (a->neg == b_neg) {
		mag_add(&t, a, b);
		t.neg = a->neg;
	} else if (!mag_sub(&t, a, b)) {
		t.neg = a->neg;
	} else {
		mag_sub(&t, b, a);
		t.neg = b_neg;
	}
	trim(&t);
	*r = t;
}

void big_add(struct big *r, const struct big *a, const struct big *b)
{
	add_signed(r, a, b, b->neg);
}

void big_sub(struct big *r, const struct big *a, const struct big *b)
{
	add_signed(r, a, b, !b->neg && b->n > 0);
}

void big_mul(struct big *r, const struct big *a, const struct big *b)
{
	struct big t = {.n = a->n + b->n, .neg = a->neg != b->neg};

	need(t.n);
	memset(t.d, 0, sizeof(t.d[0]) * (size_t)t.n);
	for (int i = 0; i < a->n; i++) {
		uint64_t carry = 0;
		for (int j = 0; j < b->n; j++) {
			carry += (uint64_t)a->d[i] * b->d[j] + t.d[i + j];
			t.d[i + j] = (uint32_t)carry;
			carry >>= 32;
		}
		t.d[i + b->n] = (uint32_t)carry;
	}
	trim(&t);
	*r = t;
}

/* Truncating division of magnitudes, one quotient bit at a time. */
static void mag_divmod(struct big *q, struct big *m, const struct big *a, const struct big *b)
{
	struct big rem = *a, one, bit, sh, diff;
	int top = big_bitlen(a) - big_bitlen(b);

	rem.neg = false;
	diff.neg = false;
	big_from_i64(q, 0);
	big_from_i64(&one, 1);
	for (int i = top; i >= 0; i--) {
		big_shl(&sh, b, (unsigned)i);
		if (mag_sub(&diff, &rem, &sh))
			continue; /* the trial subtraction borrowed: rem < b 2^i */
		trim(&diff);
		rem = diff;
		big_shl(&bit, &one, (unsigned)i);
		big_add(q, q, &bit);
	}
	*m = rem;
}

void big_divmod(struct big *q, struct big *m, const struct big *a, const struct big *b)
{
	struct big tq, tm, one;
	bool neg = a->neg != b->neg;

	if (b->n == 0)
		abort();
	mag_divmod(&tq, &tm, a, b);
	tq.neg = neg && tq.n > 0;
	tm.neg = a->neg && tm.n > 0;
	if (neg && tm.n > 0) {
		/* truncation rounded towards zero: step down to the floor */
		big_from_i64(&one, 1);
		big_sub(&tq, &tq, &one);
		big_add(&tm, &tm, b);
	}
	*q = tq;
	*m = tm;
}

bool big_to_i64(const struct big *a, int64_t *out)
{
	if (big_bitlen(a) > 63)
		return false;
	uint64_t m = a->n > 0 ? a->d[0] : 0;
	if (a->n > 1)
		m |= (uint64_t)a->d[1] << 32;
	*out = a->neg ? -(int64_t)m : (int64_t)m;
	return true;
}

double big_ratio_to_double(const struct big *n, const struct big *d, int exp)
{
	struct big num = *n, den = *d, q, m;
	int s = big_bitlen(d) - big_bitlen(n) + 64;
	double v = 0;

	num.neg = den.neg = false;
	if (s > 0)
		big_shl(&num, &num, (unsigned)s);
	else
		big_shl(&den, &den, (unsigned)-s);
	big_divmod(&q, &m, &num, &den); /* 64 or 65 significant bits */
	for (int i = q.n - 1; i >= 0; i--)
		v = v * 4294967296.0 + q.d[i];
	v = ldexp(v, exp - s);
	return n->neg != d->neg ? -v : v;
}
