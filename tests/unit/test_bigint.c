/* SPDX-License-Identifier: MIT */
/*
 * The rasterizer's fixed-capacity integers (raster/bigint.h): against
 * __int128 wherever the values fit, against identities for values of up to
 * a thousand bits ((a + b) - b == a, a b / b == a with remainder 0, floor
 * division's remainder in [0, b) with q b + r == a), and bigint_snap
 * against floor(256 x + 1/2) in long double or, for huge x, the bits of x
 * shifted. Values are built and read limb by limb here, not through the
 * functions under test.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "../check.h"
#include "bigint.h"

#define ROUNDS 20000
#define LARGE_LIMBS 32 /* products of two stay within BIGINT_LIMBS */

_Static_assert(LDBL_MANT_DIG >= 64, "the snap reference needs a 64-bit long double mantissa");
_Static_assert(2 * LARGE_LIMBS + 1 <= BIGINT_LIMBS, "large values must multiply within capacity");

__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

static uint64_t rng_state = 0x2545f4914f6cdd1du;

static uint64_t rnd(void)
{
	rng_state ^= rng_state << 13;
	rng_state ^= rng_state >> 7;
	rng_state ^= rng_state << 17;
	return rng_state;
}

/* n within capacity, no leading zero limb, zero never negative. */
static bool well_formed(const struct bigint *a)
{
	if (a->n < 0 || a->n > BIGINT_LIMBS)
		return false;
	return a->n == 0 ? !a->neg : a->d[a->n - 1] != 0;
}

static struct bigint from_i128(i128 v)
{
	struct bigint r = {.neg = v < 0};
	u128 m = v < 0 ? -(u128)v : (u128)v;

	for (; m; m >>= 32)
		r.d[r.n++] = (uint32_t)m;
	return r;
}

/* false unless a is well formed and |a| < 2^127. */
static bool to_i128(const struct bigint *a, i128 *v)
{
	u128 m = 0;

	if (!well_formed(a) || a->n > 4 || (a->n == 4 && a->d[3] >> 31))
		return false;
	for (int i = a->n - 1; i >= 0; i--)
		m = m << 32 | a->d[i];
	*v = a->neg ? -(i128)m : (i128)m;
	return true;
}

static bool is(const struct bigint *a, i128 v)
{
	i128 got;

	return to_i128(a, &got) && got == v;
}

static bool same(const struct bigint *a, const struct bigint *b)
{
	return well_formed(a) && well_formed(b) && a->n == b->n && a->neg == b->neg &&
	       !memcmp(a->d, b->d, sizeof(a->d[0]) * (size_t)a->n);
}

/* Random sign and up to maxbits bits, sometimes all ones so that carries ripple. */
static i128 rand_i128(int maxbits)
{
	int bits = (int)(rnd() % (uint64_t)(maxbits + 1));
	u128 m = rnd() % 4 ? (u128)rnd() << 64 | rnd() : ~(u128)0;

	m = bits ? m >> (128 - bits) : 0;
	return rnd() & 1 ? -(i128)m : (i128)m;
}

/* Random sign and 1 .. limbs limbs, top limb nonzero, sometimes runs of all-ones limbs. */
static struct bigint rand_large(int limbs)
{
	struct bigint r = {.n = 1 + (int)(rnd() % (uint64_t)limbs), .neg = rnd() & 1};
	bool ones = rnd() % 4 == 0;

	for (int i = 0; i < r.n; i++)
		r.d[i] = ones && rnd() % 8 ? UINT32_MAX : (uint32_t)rnd();
	if (!r.d[r.n - 1])
		r.d[r.n - 1] = 1;
	return r;
}

static i128 floordiv128(i128 a, i128 b)
{
	return a / b - (a % b < 0);
}

static void test_from_i64(void)
{
	const int64_t edge[] = {0,
				1,
				-1,
				INT32_MAX,
				(int64_t)INT32_MAX + 1,
				UINT32_MAX,
				-(int64_t)UINT32_MAX - 1,
				INT64_MAX,
				INT64_MIN};

	for (size_t i = 0; i < sizeof(edge) / sizeof(edge[0]); i++) {
		struct bigint a = bigint_from_i64(edge[i]);

		CHECK(is(&a, edge[i]), "from_i64(%lld)", (long long)edge[i]);
	}
	for (int i = 0; i < ROUNDS; i++) {
		int64_t v = (int64_t)rnd() >> (rnd() % 64);
		struct bigint a = bigint_from_i64(v);

		CHECK(is(&a, v), "from_i64(%lld)", (long long)v);
	}
}

static void test_add_sub_mul_match_int128(void)
{
	for (int i = 0; i < ROUNDS; i++) {
		i128 x = rand_i128(126), y = rand_i128(126), p = rand_i128(63), q = rand_i128(63);
		struct bigint a = from_i128(x), b = from_i128(y), c = from_i128(p),
			      d = from_i128(q);
		struct bigint sum = bigint_add(&a, &b), diff = bigint_sub(&a, &b);
		struct bigint prod = bigint_mul(&c, &d), self = bigint_sub(&a, &a);

		CHECK(is(&sum, x + y), "sum of round %d", i);
		CHECK(is(&diff, x - y), "difference of round %d", i);
		CHECK(is(&prod, p * q), "product of round %d", i);
		CHECK(is(&self, 0), "a - a of round %d", i);
	}
}

static void test_aliased_results(void)
{
	for (int i = 0; i < ROUNDS / 10; i++) {
		i128 x = rand_i128(62), y = rand_i128(62);
		struct bigint a = from_i128(x), b = from_i128(y);

		a = bigint_add(&a, &b);
		CHECK(is(&a, x + y), "a = a + b");
		a = bigint_mul(&a, &a);
		CHECK(is(&a, (x + y) * (x + y)), "a = a a");
		b = bigint_sub(&a, &b);
		CHECK(is(&b, (x + y) * (x + y) - y), "b = a - b");
	}
}

static void test_sign_cmp_fits_to_i64(void)
{
	const i128 lim = (i128)1 << 62;

	for (int i = 0; i < ROUNDS; i++) {
		i128 x = rand_i128(100), y = rnd() % 8 ? rand_i128(100) : x;
		struct bigint a = from_i128(x), b = from_i128(y);
		int bits = 1 + (int)(rnd() % 63);
		u128 mag = x < 0 ? -(u128)x : (u128)x;
		i128 clamped = x < -lim ? -lim : x > lim ? lim : x;

		CHECK(bigint_sign(&a) == (x > 0) - (x < 0), "sign of round %d", i);
		CHECK(bigint_cmp(&a, &b) == (x > y) - (x < y), "cmp of round %d", i);
		CHECK(bigint_fits(&a, bits) == (mag >> bits == 0), "fits %d bits, round %d", bits,
		      i);
		CHECK(bigint_to_i64(&a) == clamped, "to_i64 of round %d", i);
	}
}

static void test_divfloor_matches_int128(void)
{
	for (int i = 0; i < ROUNDS; i++) {
		i128 x = rand_i128(126), y = rand_i128(64);
		struct bigint a, b, q, r;

		y = y < 0 ? -y : y;
		y += !y;
		a = from_i128(x);
		b = from_i128(y);
		q = bigint_divfloor(&a, &b, &r);
		CHECK(is(&q, floordiv128(x, y)), "quotient of round %d", i);
		CHECK(is(&r, x - y * floordiv128(x, y)), "remainder of round %d", i);
		q = bigint_divfloor(&a, &b, NULL);
		CHECK(is(&q, floordiv128(x, y)), "quotient without remainder, round %d", i);
	}
}

static void test_in_place_magnitudes(void)
{
	for (int i = 0; i < ROUNDS; i++) {
		i128 x = rand_i128(120), y = rand_i128(120);
		struct bigint r = from_i128(x < 0 ? -x : x), b = from_i128(y);
		i128 mx = x < 0 ? -x : x, my = y < 0 ? -y : y;

		bigint_add_in(&r, &b);
		CHECK(is(&r, mx + my), "r += |b|, round %d", i);
		bigint_sub_in(&r, &b);
		CHECK(is(&r, mx), "r -= |b|, round %d", i);
	}
}

static void test_large_identities(void)
{
	for (int i = 0; i < ROUNDS / 4; i++) {
		struct bigint a = rand_large(LARGE_LIMBS), b = rand_large(LARGE_LIMBS);
		struct bigint c = rand_large(LARGE_LIMBS), zero = {0}, m = b, t, u, q, r;

		m.neg = false;
		t = bigint_add(&a, &b);
		t = bigint_sub(&t, &b);
		CHECK(same(&t, &a), "(a + b) - b == a, round %d", i);
		t = bigint_add(&a, &b);
		u = bigint_add(&b, &a);
		CHECK(same(&t, &u), "a + b == b + a, round %d", i);
		t = bigint_mul(&a, &b);
		u = bigint_mul(&b, &a);
		CHECK(same(&t, &u), "a b == b a, round %d", i);
		t = bigint_add(&b, &c);
		t = bigint_mul(&a, &t);
		u = bigint_mul(&a, &b);
		q = bigint_mul(&a, &c);
		u = bigint_add(&u, &q);
		CHECK(same(&t, &u), "a (b + c) == a b + a c, round %d", i);
		t = bigint_mul(&a, &m);
		q = bigint_divfloor(&t, &m, &r);
		CHECK(same(&q, &a) && same(&r, &zero), "a |b| / |b| == a rem 0, round %d", i);
		q = bigint_divfloor(&a, &m, &r);
		CHECK(well_formed(&r) && bigint_sign(&r) >= 0 && bigint_cmp(&r, &m) < 0,
		      "remainder in [0, b), round %d", i);
		t = bigint_mul(&q, &m);
		t = bigint_add(&t, &r);
		CHECK(same(&t, &a), "q b + r == a, round %d", i);
	}
}

/* floor(256 x + 1/2) for |x| < 2^110: 256 x is exact, and so is adding 1/2 to it below 2^62. */
static i128 snap_ref(double x)
{
	long double v = 256.0L * x;

	if (fabsl(v) >= 0x1p62L)
		return (i128)v; /* 256 x is a whole number there */
	if (fabsl(v) >= 1)
		return (i128)floorl(v + 0.5L);
	return v >= 0.5L ? 1 : v >= -0.5L ? 0 : -1;
}

static double rand_double(int min_exp, int max_exp)
{
	double m = (double)(rnd() >> 12) * 0x1p-53 + 0.5; /* [1/2, 1), 53 bits */
	int e = min_exp + (int)(rnd() % (uint64_t)(max_exp - min_exp + 1));

	return ldexp(rnd() & 1 ? -m : m, e);
}

static void test_snap_matches_long_double(void)
{
	const double edge[] = {0,
			       -0.0,
			       1.0 / 512,
			       -1.0 / 512,
			       3.0 / 512,
			       -3.0 / 512,
			       nextafter(1.0 / 512, 0),
			       nextafter(-1.0 / 512, -1),
			       0x1p54,
			       -0x1p54,
			       nextafter(0x1p54, 0),
			       DBL_MIN,
			       -DBL_MIN,
			       0x1p109};

	for (size_t i = 0; i < sizeof(edge) / sizeof(edge[0]); i++) {
		struct bigint s = bigint_snap(edge[i]);

		CHECK(is(&s, snap_ref(edge[i])), "snap(%a)", edge[i]);
	}
	for (int i = 0; i < ROUNDS; i++) {
		double x = rand_double(-70, 109);
		double tie = ((double)((int64_t)rnd() >> 24) + 0.5) / 256;
		struct bigint s = bigint_snap(x), t = bigint_snap(tie);

		CHECK(is(&s, snap_ref(x)), "snap(%a)", x);
		CHECK(is(&t, snap_ref(tie)), "snap(%a), a tie", tie);
	}
}

/* For |x| >= 2^53, x = m 2^e is whole: the snap is m 2^(e + 8), bits set here one by one. */
static void test_snap_huge(void)
{
	for (int i = 0; i < ROUNDS / 4; i++) {
		double x = i ? rand_double(54, 1024) : DBL_MAX;
		int e;
		int64_t m = (int64_t)ldexp(frexp(x, &e), 53);
		uint64_t mag = m < 0 ? -(uint64_t)m : (uint64_t)m;
		struct bigint want = {.neg = m < 0}, s = bigint_snap(x);
		int shift = e - 53 + 8;

		for (int bit = 0; bit < 64; bit++) {
			if (mag >> bit & 1)
				want.d[(bit + shift) / 32] |= UINT32_C(1) << (bit + shift) % 32;
		}
		want.n = (63 - __builtin_clzll(mag) + shift) / 32 + 1;
		CHECK(same(&s, &want), "snap(%a)", x);
	}
}

int main(void)
{
	RUN(test_from_i64);
	RUN(test_add_sub_mul_match_int128);
	RUN(test_aliased_results);
	RUN(test_sign_cmp_fits_to_i64);
	RUN(test_divfloor_matches_int128);
	RUN(test_in_place_magnitudes);
	RUN(test_large_identities);
	RUN(test_snap_matches_long_double);
	RUN(test_snap_huge);
	return check_done();
}
