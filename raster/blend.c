/* SPDX-License-Identifier: MIT */
/*
 * The blend operators of raster.h, per channel in integers. With s the
 * colour, c the coverage and d the pixel, all in 1/255 units, s' = s c /
 * 255 is kept exact as s c, in units of 1/65025, and each operator's result
 * is formed exactly in units of 1/65025 (SRC's in 1/255^2) and rounded once:
 * every channel is within 1/2 of the double-precision result. The results
 * are monotonic in every input, and a channel <= alpha in both inputs
 * bounds the result's channel by its alpha, so results stay premultiplied.
 * SRC_OVER is blend_pixel of blend_cover, the fill loops' own arithmetic,
 * so that both paths give the same pixels.
 *
 * At full coverage s' = s is whole and every result is a sum of products
 * of bytes over 255, so runs go four pixels at a time in 16-bit lanes, as
 * blend_mul4 does, with the same single rounding: the same pixels as one
 * by one.
 */
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "blend.h"

typedef uint8_t blend_v16 __attribute__((vector_size(16)));
typedef int16_t blend_s8 __attribute__((vector_size(16)));

#ifdef __SSE2__
/* Bytes added, saturated at 255: one instruction with SSE2. */
static inline blend_v16 add_saturated(blend_v16 a, blend_v16 b)
{
	return (blend_v16)_mm_adds_epu8((__m128i)a, (__m128i)b);
}
#else
/* Bytes added, saturated at 255: a sum that wraps is below b. */
static inline blend_v16 add_saturated(blend_v16 a, blend_v16 b)
{
	blend_v16 r = a + b;

	return r | (blend_v16)(r < b);
}
#endif

/* The draw's colour at one coverage, as the operators take it. */
struct term {
	uint32_t src, cov; /* the colour; coverage 0 .. 255 */
	uint32_t covered;  /* s' rounded to 1/255: blend_cover(src, cov) */
	uint32_t s[4];	   /* s' exact, 1/65025 units, channel k at bit 8k (s[3] alpha) */
	uint32_t ia;	   /* 65025 - s[3]: 1 - a_s' */
};

static inline struct term term_make(uint32_t src, uint32_t cov)
{
	struct term t = {.src = src, .cov = cov, .covered = blend_cover(src, cov)};

	for (int k = 0; k < 4; k++)
		t.s[k] = (src >> 8 * k & 255) * cov;
	t.ia = 65025 - t.s[3];
	return t;
}

/* n / 65025 rounded to nearest (never a tie: 65025 is odd), n < 2^32 - 32512. */
static inline uint32_t div65025(uint32_t n)
{
	return (n + 32512) / 65025;
}

static inline uint32_t op_src_over(uint32_t d, const struct term *t)
{
	uint32_t ia = 255 - (t->covered >> 24);

	return ia ? t->covered + blend_mul(d, ia) : t->covered;
}

/* s c + d (255 - c) rounded from 1/255^2 to 1/255: two channels a word, as blend_mul. */
static inline uint32_t op_src(uint32_t d, const struct term *t)
{
	uint32_t c = t->cov, ic = 255 - c;
	uint32_t rb = (t->src & 0x00ff00ffu) * c + (d & 0x00ff00ffu) * ic + 0x00800080u;
	uint32_t ag = (t->src >> 8 & 0x00ff00ffu) * c + (d >> 8 & 0x00ff00ffu) * ic + 0x00800080u;

	rb = ((rb + ((rb >> 8) & 0x00ff00ffu)) >> 8) & 0x00ff00ffu;
	ag = (ag + ((ag >> 8) & 0x00ff00ffu)) & 0xff00ff00u;
	return rb | ag;
}

/* s' (rounded: d is whole) plus d, each channel saturated at 255. */
static inline uint32_t op_add(uint32_t d, const struct term *t)
{
	uint32_t rb = (t->covered & 0x00ff00ffu) + (d & 0x00ff00ffu);
	uint32_t ag = (t->covered >> 8 & 0x00ff00ffu) + (d >> 8 & 0x00ff00ffu);

	/* a lane past 255 has bit 8 set: turn it into 0xff */
	rb |= 0x01000100u - (rb >> 8 & 0x00010001u);
	ag |= 0x01000100u - (ag >> 8 & 0x00010001u);
	return (rb & 0x00ff00ffu) | (ag & 0x00ff00ffu) << 8;
}

/*
 * s' (d + 1 - a_d) + d (1 - a_s'), at most 1 for a premultiplied d; a
 * channel of d past its alpha counts as the alpha.
 */
static inline uint32_t op_multiply(uint32_t d, const struct term *t)
{
	uint32_t da = d >> 24, out = 0;

	for (int k = 0; k < 4; k++) {
		uint32_t dc = d >> 8 * k & 255;

		dc = dc < da ? dc : da;
		out |= div65025(t->s[k] * (dc + 255 - da) + dc * t->ia) << 8 * k;
	}
	return out;
}

/* s' + d (1 - s'), channel by channel. */
static inline uint32_t op_screen(uint32_t d, const struct term *t)
{
	uint32_t out = 0;

	for (int k = 0; k < 4; k++) {
		uint32_t dc = d >> 8 * k & 255;

		out |= div65025(255 * t->s[k] + dc * (65025 - t->s[k])) << 8 * k;
	}
	return out;
}

/* d (1 - a_s'). */
static inline uint32_t op_dst_out(uint32_t d, const struct term *t)
{
	uint32_t out = 0;

	for (int k = 0; k < 4; k++)
		out |= div65025((d >> 8 * k & 255) * t->ia) << 8 * k;
	return out;
}

/* Each 16-bit lane n <= 65025 of rb (channels B, R) and ag (G, A) over 255, as blend_mul. */
static inline blend_v4 div255_4(blend_v8 rb, blend_v8 ag)
{
	rb += 0x80;
	ag += 0x80;
	rb = (rb + (rb >> 8)) >> 8;
	ag = (ag + (ag >> 8)) & 0xff00;
	return (blend_v4)(rb | ag);
}

/*
 * The operators at full coverage on four pixels d with their four colours
 * s (premultiplied; one colour four times for a run of it). The channels
 * of each pixel in its 16-bit lanes: B, R of rb and G, A of ag.
 */

/* ADD: bytes added, saturated. */
static inline blend_v4 solid_add(blend_v4 d, blend_v4 s)
{
	return (blend_v4)add_saturated((blend_v16)d, (blend_v16)s);
}

/* 255 - the alpha of each pixel of v, in both of its lanes. */
static inline blend_v8 inverse_alpha(blend_v4 v)
{
	v >>= 24;
	return 255 - (blend_v8)(v | v << 16);
}

/* MULTIPLY: (s (d + 255 - a_d) + d (255 - a_s)) / 255. */
static inline blend_v4 solid_multiply(blend_v4 d, blend_v4 s)
{
	blend_v8 da = 255 - inverse_alpha(d), ia = inverse_alpha(s);
	blend_v8 rb = (blend_v8)d & 0xff, ag = (blend_v8)d >> 8, m;

	/* channels past their alpha count as the alpha, as op_multiply has them (signed: bytes) */
	m = (blend_v8)((blend_s8)rb > (blend_s8)da);
	rb = (rb & ~m) | (da & m);
	m = (blend_v8)((blend_s8)ag > (blend_s8)da);
	ag = (ag & ~m) | (da & m);
	return div255_4(((blend_v8)s & 0xff) * (rb + 255 - da) + rb * ia,
			((blend_v8)s >> 8) * (ag + 255 - da) + ag * ia);
}

/* SCREEN: s + d (255 - s) / 255, channel by channel. */
static inline blend_v4 solid_screen(blend_v4 d, blend_v4 s)
{
	blend_v8 rb = (blend_v8)d & 0xff, ag = (blend_v8)d >> 8;

	return div255_4(rb * (255 - ((blend_v8)s & 0xff)), ag * (255 - ((blend_v8)s >> 8))) + s;
}

/* DST_OUT: d (255 - a_s) / 255. */
static inline blend_v4 solid_dst_out(blend_v4 d, blend_v4 s)
{
	return blend_mul4(d, inverse_alpha(s));
}

/* SRC: the colours. */
static inline blend_v4 solid_src(blend_v4 d, blend_v4 s)
{
	(void)d;
	return s;
}

typedef uint32_t op_fn(uint32_t d, const struct term *t);
typedef blend_v4 op4_fn(blend_v4 d, blend_v4 s);

/*
 * One operator over a run, four pixels at a time by f4 when given (full
 * coverage), the rest by f: inlined with f and f4 known, so that they are.
 */
static inline __attribute__((always_inline)) void run4(uint32_t *d, int32_t n, const struct term *t,
						       op4_fn *f4, op_fn *f)
{
	blend_v4 s = (blend_v4){0} + t->src;
	int32_t i = 0;

	for (; f4 && i + 4 <= n; i += 4) {
		blend_v4 v;

		memcpy(&v, d + i, sizeof(v));
		v = f4(v, s);
		memcpy(d + i, &v, sizeof(v));
	}
	for (; i < n; i++)
		d[i] = f(d[i], t);
}

/* The operator f over a run, four at a time by f4 at full coverage: both inlined. */
static inline __attribute__((always_inline)) void run(uint32_t *d, int32_t n, const struct term *t,
						      op4_fn *f4, op_fn *f)
{
	if (t->cov == 255)
		run4(d, n, t, f4, f);
	else
		run4(d, n, t, NULL, f);
}

#if defined(__x86_64__) || defined(__i386__)
typedef int16_t blend_ws16 __attribute__((vector_size(32)));

/* div255_4 of eight pixels. */
__attribute__((target("avx2"))) static inline blend_w8 div255_8(blend_w16 rb, blend_w16 ag)
{
	rb += 0x80;
	ag += 0x80;
	rb = (rb + (rb >> 8)) >> 8;
	ag = (ag + (ag >> 8)) & 0xff00;
	return (blend_w8)(rb | ag);
}

/* solid_multiply of eight pixels: the same arithmetic in sixteen 16-bit lanes. */
__attribute__((target("avx2"))) static inline blend_w8 solid_multiply8(blend_w8 d, blend_w8 s)
{
	blend_w8 a = d >> 24, b = s >> 24;
	blend_w16 da = (blend_w16)(a | a << 16), ia = 255 - (blend_w16)(b | b << 16);
	blend_w16 rb = (blend_w16)d & 0xff, ag = (blend_w16)d >> 8, m;

	m = (blend_w16)((blend_ws16)rb > (blend_ws16)da);
	rb = (rb & ~m) | (da & m);
	m = (blend_w16)((blend_ws16)ag > (blend_ws16)da);
	ag = (ag & ~m) | (da & m);
	return div255_8(((blend_w16)s & 0xff) * (rb + 255 - da) + rb * ia,
			((blend_w16)s >> 8) * (ag + 255 - da) + ag * ia);
}

/* solid_add of eight pixels. */
__attribute__((target("avx2"))) static inline blend_w8 solid_add8(blend_w8 d, blend_w8 s)
{
	return (blend_w8)_mm256_adds_epu8((__m256i)d, (__m256i)s);
}

/* MULTIPLY's or ADD's run at full coverage eight pixels a step, the rest as run4 has them. */
__attribute__((target("avx2"))) static void solid_run8(uint32_t *d, int32_t n,
							const struct term *t, bool add)
{
	blend_w8 s = (blend_w8){0} + t->src, v;
	int32_t i = 0;

	for (; i + 8 <= n; i += 8) {
		memcpy(&v, d + i, sizeof(v));
		v = add ? solid_add8(v, s) : solid_multiply8(v, s);
		memcpy(d + i, &v, sizeof(v));
	}
	if (add)
		run4(d + i, n - i, t, solid_add, op_add);
	else
		run4(d + i, n - i, t, solid_multiply, op_multiply);
}

typedef int16_t blend_zs32 __attribute__((vector_size(64)));

#define AVX512 "avx512f,avx512bw"

/* div255_8 of sixteen pixels. */
__attribute__((target(AVX512))) static inline blend_z16 div255_16(blend_z32 rb, blend_z32 ag)
{
	rb += 0x80;
	ag += 0x80;
	rb = (rb + (rb >> 8)) >> 8;
	ag = (ag + (ag >> 8)) & 0xff00;
	return (blend_z16)(rb | ag);
}

/* solid_multiply8 of sixteen pixels: the same arithmetic in 32 16-bit lanes. */
__attribute__((target(AVX512))) static inline blend_z16 solid_multiply16(blend_z16 d, blend_z16 s)
{
	blend_z16 a = d >> 24, b = s >> 24;
	blend_z32 da = (blend_z32)(a | a << 16), ia = 255 - (blend_z32)(b | b << 16);
	blend_z32 rb = (blend_z32)d & 0xff, ag = (blend_z32)d >> 8, m;

	m = (blend_z32)((blend_zs32)rb > (blend_zs32)da);
	rb = (rb & ~m) | (da & m);
	m = (blend_z32)((blend_zs32)ag > (blend_zs32)da);
	ag = (ag & ~m) | (da & m);
	return div255_16(((blend_z32)s & 0xff) * (rb + 255 - da) + rb * ia,
			 ((blend_z32)s >> 8) * (ag + 255 - da) + ag * ia);
}

/* solid_screen of sixteen pixels. */
__attribute__((target(AVX512))) static inline blend_z16 solid_screen16(blend_z16 d, blend_z16 s)
{
	blend_z32 rb = (blend_z32)d & 0xff, ag = (blend_z32)d >> 8;

	return div255_16(rb * (255 - ((blend_z32)s & 0xff)), ag * (255 - ((blend_z32)s >> 8))) + s;
}

/*
 * MULTIPLY's (or SCREEN's) run of n >= 16 pixels at full coverage
 * sixteen a step, the last sixteen blended before the others are stored
 * and stored after them: where they overlap the steps before, both wrote
 * the same values.
 */
__attribute__((target(AVX512))) static void solid_run16(uint32_t *d, int32_t n, uint32_t src,
							bool screen)
{
	blend_z16 s = (blend_z16){0} + src, v, last;
	int32_t i = 0;

	memcpy(&last, d + n - 16, sizeof(last));
	last = screen ? solid_screen16(last, s) : solid_multiply16(last, s);
	for (; i + 16 < n; i += 16) {
		memcpy(&v, d + i, sizeof(v));
		v = screen ? solid_screen16(v, s) : solid_multiply16(v, s);
		memcpy(d + i, &v, sizeof(v));
	}
	memcpy(d + n - 16, &last, sizeof(last));
}

/*
 * Whether a MULTIPLY or SCREEN run went sixteen pixels a step: full
 * coverage, 16 or more, AVX-512 (measured: 100 frame-sized polygons'
 * MULTIPLY spans took a third of their frame eight a step).
 */
static bool solid_wide16(uint32_t *d, int32_t n, const struct term *t, bool screen)
{
	if (t->cov != 255 || n < 16 || !__builtin_cpu_supports("avx512f") ||
	    !__builtin_cpu_supports("avx512bw"))
		return false;
	solid_run16(d, n, t->src, screen);
	return true;
}

/* Whether a MULTIPLY or ADD run went eight pixels a step: full coverage, AVX2. */
static bool solid_wide(uint32_t *d, int32_t n, const struct term *t, bool add)
{
	if (t->cov != 255 || n < 8 || !__builtin_cpu_supports("avx2"))
		return false;
	solid_run8(d, n, t, add);
	return true;
}
#else
static bool solid_wide16(uint32_t *d, int32_t n, const struct term *t, bool screen)
{
	(void)d, (void)n, (void)t, (void)screen;
	return false;
}

static bool solid_wide(uint32_t *d, int32_t n, const struct term *t, bool add)
{
	(void)d, (void)n, (void)t, (void)add;
	return false;
}
#endif

void blend_any_span(uint32_t *d, int32_t n, uint32_t src, uint32_t cov, enum raster_blend op)
{
	struct term t = term_make(src, cov);

	switch (op) {
	case RASTER_BLEND_SRC:
		if (cov == 255)
			blend_fill(d, (size_t)(n > 0 ? n : 0), src);
		else
			run4(d, n, &t, NULL, op_src);
		break;
	case RASTER_BLEND_ADD:
		if (!solid_wide(d, n, &t, true))
			run(d, n, &t, solid_add, op_add);
		break;
	case RASTER_BLEND_MULTIPLY:
		if (!solid_wide16(d, n, &t, false) && !solid_wide(d, n, &t, false))
			run(d, n, &t, solid_multiply, op_multiply);
		break;
	case RASTER_BLEND_SCREEN:
		if (!solid_wide16(d, n, &t, true))
			run(d, n, &t, solid_screen, op_screen);
		break;
	case RASTER_BLEND_DST_OUT:
		run(d, n, &t, solid_dst_out, op_dst_out);
		break;
	default:
		run4(d, n, &t, NULL, op_src_over);
		break;
	}
}

/*
 * Colours src[i] at coverages mask[i] >> 24 (255 without a mask) onto d[i]
 * by one operator: four pixels at a time by f4 where all four are at full
 * coverage, the others one by one by f (both inlined, known).
 */
static inline __attribute__((always_inline)) void pixels4(uint32_t *d, const uint32_t *src,
							   const uint32_t *mask, int32_t n,
							   op4_fn *f4, op_fn *f)
{
	for (int32_t i = 0; i < n;) {
		const uint64_t full = 0xff000000ff000000u;
		uint64_t h[2] = {full, full};

		if (mask && i + 4 <= n)
			memcpy(h, mask + i, sizeof(h));
		if (i + 4 <= n && (h[0] & h[1] & full) == full) {
			blend_v4 v, s;

			memcpy(&v, d + i, sizeof(v));
			memcpy(&s, src + i, sizeof(s));
			v = f4(v, s);
			memcpy(d + i, &v, sizeof(v));
			i += 4;
			continue;
		}
		for (int32_t e = i + 4 <= n ? i + 4 : n; i < e; i++) {
			uint32_t cov = mask ? mask[i] >> 24 : 255;

			if (cov) {
				struct term t = term_make(src[i], cov);

				d[i] = f(d[i], &t);
			}
		}
	}
}

void blend_any_pixels(uint32_t *d, const uint32_t *src, const uint32_t *mask, int32_t n,
		      enum raster_blend op)
{
	switch (op) {
	case RASTER_BLEND_SRC:
		pixels4(d, src, mask, n, solid_src, op_src);
		break;
	case RASTER_BLEND_ADD:
		pixels4(d, src, mask, n, solid_add, op_add);
		break;
	case RASTER_BLEND_MULTIPLY:
		pixels4(d, src, mask, n, solid_multiply, op_multiply);
		break;
	case RASTER_BLEND_SCREEN:
		pixels4(d, src, mask, n, solid_screen, op_screen);
		break;
	case RASTER_BLEND_DST_OUT:
		pixels4(d, src, mask, n, solid_dst_out, op_dst_out);
		break;
	default:
		for (int32_t i = 0; i < n; i++) {
			uint32_t cov = mask ? mask[i] >> 24 : 255;

			if (cov)
				blend_pixel(d + i, blend_cover(src[i], cov));
		}
		break;
	}
}

#ifdef __SSE2__
/*
 * div65025 in every lane, n < 2^26: (n + 32512) M / 2^42 with M =
 * ceil(2^42 / 65025), whose excess M 65025 - 2^42 < 65025 keeps the
 * quotient exact for n + 32512 < 2^42 / 65025 (the products by pmuludq,
 * two lanes at a time).
 */
static inline __attribute__((always_inline)) blend_v4 div65025_4(blend_v4 n)
{
	const __m128i m = _mm_set1_epi32(67636241);
	__m128i t = (__m128i)(n + 32512);
	__m128i even = _mm_srli_epi64(_mm_mul_epu32(t, m), 42);
	__m128i odd = _mm_srli_epi64(_mm_mul_epu32(_mm_srli_epi64(t, 32), m), 42);

	return (blend_v4)_mm_or_si128(even, _mm_slli_epi64(odd, 32));
}
#else
static inline __attribute__((always_inline)) blend_v4 div65025_4(blend_v4 n)
{
	return (n + 32512) / 65025;
}
#endif

/* Channel k of four pixels, one a lane. */
static inline __attribute__((always_inline)) blend_v4 channel(blend_v4 v, int k)
{
	return v >> (8 * k) & 255;
}

/*
 * The operators in 1/65025 of op_multiply, op_screen and op_dst_out on
 * four pixels d at coverages c (one a lane), channel by channel in 32-bit
 * lanes, each rounded once by div65025_4: the same results.
 */
static inline __attribute__((always_inline)) blend_v4 quad_multiply(blend_v4 d, uint32_t src, blend_v4 c)
{
	blend_v4 da = d >> 24, ia = 65025 - (src >> 24) * c, out = { 0 };

	for (int k = 0; k < 4; k++) {
		blend_v4 dc = channel(d, k), m = dc < da;

		dc = (dc & m) | (da & ~m);
		out |= div65025_4((src >> 8 * k & 255) * c * (dc + 255 - da) + dc * ia) << 8 * k;
	}
	return out;
}

static inline __attribute__((always_inline)) blend_v4 quad_screen(blend_v4 d, uint32_t src, blend_v4 c)
{
	blend_v4 out = { 0 };

	for (int k = 0; k < 4; k++) {
		blend_v4 sk = (src >> 8 * k & 255) * c;

		out |= div65025_4(255 * sk + channel(d, k) * (65025 - sk)) << 8 * k;
	}
	return out;
}

static inline __attribute__((always_inline)) blend_v4 quad_dst_out(blend_v4 d, uint32_t src, blend_v4 c)
{
	blend_v4 ia = 65025 - (src >> 24) * c, out = { 0 };

	for (int k = 0; k < 4; k++)
		out |= div65025_4(channel(d, k) * ia) << 8 * k;
	return out;
}

/* SRC at the coverages a (each pixel's in both its lanes): op_src of each pixel. */
static inline __attribute__((always_inline)) blend_v4 quad_src(blend_v4 d, blend_v4 s, blend_v8 a)
{
	blend_v8 ia = 255 - a;

	return div255_4(((blend_v8)s & 0xff) * a + ((blend_v8)d & 0xff) * ia,
			((blend_v8)s >> 8) * a + ((blend_v8)d >> 8) * ia);
}

/* ADD at the coverages a: s' rounded as blend_cover (blend_mul4 is blend_mul), saturated. */
static inline __attribute__((always_inline)) blend_v4 quad_add(blend_v4 d, blend_v4 s, blend_v8 a)
{
	return solid_add(d, blend_mul4(s, a));
}

/* The operator f on the n pixels of d whose coverage is not 0, one by one (inlined, known). */
static inline __attribute__((always_inline)) void quad_each(uint32_t *d, blend_v4 cov, int32_t n,
							     uint32_t src, op_fn *f)
{
	for (int32_t k = 0; k < n; k++) {
		if (cov[k]) {
			struct term t = term_make(src, cov[k]);

			d[k] = f(d[k], &t);
		}
	}
}

/* op of src at coverages cov onto the four pixels d, those at coverage 0 left as they are. */
static inline __attribute__((always_inline)) blend_v4 quad_op(blend_v4 d, uint32_t src, blend_v4 cov, enum raster_blend op)
{
	blend_v4 s = (blend_v4){0} + src, v, keep = cov == 0;
	blend_v8 a = (blend_v8)(cov | cov << 16);

	switch (op) {
	case RASTER_BLEND_SRC:
		v = quad_src(d, s, a);
		break;
	case RASTER_BLEND_ADD:
		v = quad_add(d, s, a);
		break;
	case RASTER_BLEND_MULTIPLY:
		v = quad_multiply(d, src, cov);
		break;
	case RASTER_BLEND_SCREEN:
		v = quad_screen(d, src, cov);
		break;
	default:
		v = quad_dst_out(d, src, cov);
		break;
	}
	return (d & keep) | (v & ~keep);
}

/* Whether op takes quad_op's path: the operators but SRC_OVER, on four pixels. */
static bool quad_vector(int32_t n, enum raster_blend op)
{
	return n == 4 && op != RASTER_BLEND_SRC_OVER && op < RASTER_BLEND_COUNT;
}

void blend_any_quad4(uint32_t *d, blend_v4 cov, int32_t n, uint32_t src, enum raster_blend op)
{
	blend_v4 v;

	if (quad_vector(n, op)) {
		memcpy(&v, d, sizeof(v));
		v = quad_op(v, src, cov, op);
		memcpy(d, &v, sizeof(v));
		return;
	}
	switch (op) {
	case RASTER_BLEND_SRC:
		quad_each(d, cov, n, src, op_src);
		break;
	case RASTER_BLEND_ADD:
		quad_each(d, cov, n, src, op_add);
		break;
	case RASTER_BLEND_MULTIPLY:
		quad_each(d, cov, n, src, op_multiply);
		break;
	case RASTER_BLEND_SCREEN:
		quad_each(d, cov, n, src, op_screen);
		break;
	case RASTER_BLEND_DST_OUT:
		quad_each(d, cov, n, src, op_dst_out);
		break;
	default:
		quad_each(d, cov, n, src, op_src_over);
		break;
	}
}

#if defined(__x86_64__) || defined(__i386__)
/* blend_any_quad4's quad_op built for AVX2, whose 32-bit products are one instruction each. */
__attribute__((target("avx2"))) static void quad_avx2(uint32_t *d, blend_v4 cov, uint32_t src,
						      enum raster_blend op)
{
	blend_v4 v;

	memcpy(&v, d, sizeof(v));
	v = quad_op(v, src, cov, op);
	memcpy(d, &v, sizeof(v));
}

void blend_any_quad(uint32_t *d, blend_v4 cov, int32_t n, uint32_t src, enum raster_blend op)
{
	if (quad_vector(n, op) && __builtin_cpu_supports("avx2"))
		quad_avx2(d, cov, src, op);
	else
		blend_any_quad4(d, cov, n, src, op);
}

/* div65025_4 of eight lanes. */
__attribute__((target("avx2"))) static inline blend_w8 div65025_8(blend_w8 n)
{
	const __m256i m = _mm256_set1_epi32(67636241);
	__m256i t = (__m256i)(n + 32512);
	__m256i even = _mm256_srli_epi64(_mm256_mul_epu32(t, m), 42);
	__m256i odd = _mm256_srli_epi64(_mm256_mul_epu32(_mm256_srli_epi64(t, 32), m), 42);

	return (blend_w8)_mm256_or_si256(even, _mm256_slli_epi64(odd, 32));
}

/* quad_multiply of eight pixels d at coverages c (one a lane): the same arithmetic. */
__attribute__((target("avx2"))) static inline blend_w8 oct_multiply(blend_w8 d, uint32_t src,
								    blend_w8 c)
{
	blend_w8 da = d >> 24, ia = 65025 - (src >> 24) * c, out = { 0 };

	for (int k = 0; k < 4; k++) {
		blend_w8 dc = (blend_w8)_mm256_min_epu32((__m256i)(d >> (8 * k) & 255), (__m256i)da);

		out |= div65025_8((src >> 8 * k & 255) * c * (dc + 255 - da) + dc * ia) << 8 * k;
	}
	return out;
}

/* quad_screen of eight pixels. */
__attribute__((target("avx2"))) static inline blend_w8 oct_screen(blend_w8 d, uint32_t src,
								  blend_w8 c)
{
	blend_w8 out = { 0 };

	for (int k = 0; k < 4; k++) {
		blend_w8 sk = (src >> 8 * k & 255) * c;

		out |= div65025_8(255 * sk + (d >> (8 * k) & 255) * (65025 - sk)) << 8 * k;
	}
	return out;
}

/* quad_dst_out of eight pixels. */
__attribute__((target("avx2"))) static inline blend_w8 oct_dst_out(blend_w8 d, uint32_t src,
								   blend_w8 c)
{
	blend_w8 ia = 65025 - (src >> 24) * c, out = { 0 };

	for (int k = 0; k < 4; k++)
		out |= div65025_8((d >> (8 * k) & 255) * ia) << 8 * k;
	return out;
}

__attribute__((target("avx2"))) void blend_any_oct(uint32_t *d, blend_v4 lo, blend_v4 hi,
						   uint32_t src, enum raster_blend op)
{
	blend_w8 c = (blend_w8)_mm256_set_m128i((__m128i)hi, (__m128i)lo), keep = c == 0, v;

	memcpy(&v, d, sizeof(v));
	switch (op) {
	case RASTER_BLEND_MULTIPLY:
		v = (v & keep) | (oct_multiply(v, src, c) & ~keep);
		break;
	case RASTER_BLEND_SCREEN:
		v = (v & keep) | (oct_screen(v, src, c) & ~keep);
		break;
	case RASTER_BLEND_DST_OUT:
		v = (v & keep) | (oct_dst_out(v, src, c) & ~keep);
		break;
	default:
		blend_any_quad(d, lo, 4, src, op);
		blend_any_quad(d + 4, hi, 4, src, op);
		return;
	}
	memcpy(d, &v, sizeof(v));
}
#else
void blend_any_quad(uint32_t *d, blend_v4 cov, int32_t n, uint32_t src, enum raster_blend op)
{
	blend_any_quad4(d, cov, n, src, op);
}
#endif

uint32_t blend_any(uint32_t d, uint32_t src, uint32_t cov, enum raster_blend op)
{
	blend_any_span(&d, 1, src, cov, op);
	return d;
}

uint32_t blend_src_masked(uint32_t d, uint32_t s, uint32_t cov, uint32_t m)
{
	uint32_t id = 65025 - cov * m, out = 0;

	for (int k = 0; k < 4; k++)
		out |= div65025((s >> 8 * k & 255) * m * 255 + (d >> 8 * k & 255) * id) << 8 * k;
	return out;
}
