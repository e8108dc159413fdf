/* SPDX-License-Identifier: MIT */
/*
 * Blending onto premultiplied ARGB32 pixels: SRC_OVER of a solid colour as
 * inline helpers for the fill loops, and every operator of raster.h through
 * blend_op_span and blend_op_pixel, which take SRC_OVER's inline path and
 * hand the other operators to blend.c. Colours here are already
 * premultiplied (every channel <= alpha); coverage is 0 .. 255.
 */
#ifndef RASTER_BLEND_H
#define RASTER_BLEND_H

#include <stdbool.h>
#include <stdint.h>
#include <string.h>
#include <wchar.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "raster.h"

/* glibc's wmemset stores 32-bit words faster than a plain loop compiles to. */
_Static_assert(sizeof(wchar_t) == sizeof(uint32_t), "wchar_t must be 32 bits");

/*
 * Four pixels as one vector (GCC and clang extensions, SSE2 or NEON code),
 * and the same pixels as the eight 16-bit lanes that blend_mul's halves are.
 */
typedef uint32_t blend_v4 __attribute__((vector_size(16)));
typedef uint16_t blend_v8 __attribute__((vector_size(16)));

/* Runs at least this long are stored by wmemset. */
#define BLEND_FILL_LONG 24

/*
 * n copies of v: short runs by a few stores that may overlap (two of 2,
 * of 4 or of 8 pixels, so that the run's length decides one branch and no
 * loop), long runs by wmemset.
 */
static inline void blend_fill(uint32_t *d, size_t n, uint32_t v)
{
	blend_v4 q = (blend_v4){ 0 } + v;
	uint64_t v2 = (uint64_t)v << 32 | v;

	if (n >= BLEND_FILL_LONG) {
		wmemset((wchar_t *)d, (wchar_t)v, n);
	} else if (n >= 16) {
		memcpy(d, &q, sizeof(q));
		memcpy(d + 4, &q, sizeof(q));
		memcpy(d + 8, &q, sizeof(q));
		memcpy(d + 12, &q, sizeof(q));
		memcpy(d + n - 8, &q, sizeof(q));
		memcpy(d + n - 4, &q, sizeof(q));
	} else if (n >= 8) {
		memcpy(d, &q, sizeof(q));
		memcpy(d + 4, &q, sizeof(q));
		memcpy(d + n - 8, &q, sizeof(q));
		memcpy(d + n - 4, &q, sizeof(q));
	} else if (n >= 4) {
		memcpy(d, &q, sizeof(q));
		memcpy(d + n - 4, &q, sizeof(q));
	} else if (n >= 2) {
		memcpy(d, &v2, sizeof(v2));
		memcpy(d + n - 2, &v2, sizeof(v2));
	} else if (n) {
		*d = v;
	}
}

/* Each byte of x times a / 255, correctly rounded for every input. */
static inline uint32_t blend_mul(uint32_t x, uint32_t a)
{
	uint32_t rb = (x & 0x00ff00ffu) * a + 0x00800080u;
	uint32_t ag = ((x >> 8) & 0x00ff00ffu) * a + 0x00800080u;

	rb = ((rb + ((rb >> 8) & 0x00ff00ffu)) >> 8) & 0x00ff00ffu;
	ag = (ag + ((ag >> 8) & 0x00ff00ffu)) & 0xff00ff00u;
	return rb | ag;
}

/* 0xAARRGGBB with straight alpha to premultiplied. */
static inline uint32_t blend_premultiply(uint32_t argb)
{
	return blend_mul(argb | 0xff000000u, argb >> 24);
}

/* SRC_OVER of src (premultiplied, coverage already applied) onto *d. */
static inline void blend_pixel(uint32_t *d, uint32_t src)
{
	uint32_t ia = 255 - (src >> 24);

	*d = ia ? src + blend_mul(*d, ia) : src;
}

/* The high halves of the eight 16-bit products a b (one SSE2 instruction). */
#ifdef __SSE2__
static inline blend_v8 blend_mulhi8(blend_v8 a, blend_v8 b)
{
	return (blend_v8)_mm_mulhi_epu16((__m128i)a, (__m128i)b);
}
#else
static inline blend_v8 blend_mulhi8(blend_v8 a, blend_v8 b)
{
	typedef uint32_t wide __attribute__((vector_size(32)));
	wide p = __builtin_convertvector(a, wide) * __builtin_convertvector(b, wide);

	return __builtin_convertvector(p >> 16, blend_v8);
}
#endif

/*
 * blend_mul of four pixels by the factors a, one per 16-bit lane (each
 * pixel's factor in both its lanes): the products fit 16 bits, and
 * blend_mul's (t + (t >> 8)) >> 8 of t = x a + 128 is (t 257) >> 16 for
 * every t below 2^16 (test_blend tries them all).
 */
static inline blend_v4 blend_mul4(blend_v4 x, blend_v8 a)
{
	const blend_v8 k = (blend_v8){ 0 } + 257;
	blend_v8 rb = ((blend_v8)x & 0xff) * a + 0x80;
	blend_v8 ag = ((blend_v8)x >> 8) * a + 0x80;

	return (blend_v4)(blend_mulhi8(rb, k) | blend_mulhi8(ag, k) << 8);
}

/*
 * SRC_OVER of src onto the n >= W pixels at d, W a step in vectors of
 * type V, by MUL(pixels, a) + src (a: 255 - src's alpha in every 16-bit
 * lane): the last W are blended before the others are written and stored
 * after them, so where they overlap the steps before, both wrote the same
 * values. blend_span4, span_avx2 and blend_span16_inline are this loop at
 * their widths.
 */
#define BLEND_SPAN_STEPS(V, W, MUL, d, n, a, src) \
	do { \
		V span_v, span_last; \
		int32_t span_i = 0; \
		memcpy(&span_last, (d) + (n) - (W), sizeof(span_last)); \
		span_last = MUL(span_last, a) + (src); \
		for (; span_i + (W) < (n); span_i += (W)) { \
			memcpy(&span_v, (d) + span_i, sizeof(span_v)); \
			span_v = MUL(span_v, a) + (src); \
			memcpy((d) + span_i, &span_v, sizeof(span_v)); \
		} \
		memcpy((d) + (n) - (W), &span_last, sizeof(span_last)); \
	} while (0)

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>

/* Eight pixels as one AVX2 vector, and as its sixteen 16-bit lanes. */
typedef uint32_t blend_w8 __attribute__((vector_size(32)));
typedef uint16_t blend_w16 __attribute__((vector_size(32)));

/*
 * blend_mul4 of eight pixels, for functions built for AVX2 (behind a
 * check that the CPU has it): the same arithmetic, bit for bit.
 */
__attribute__((target("avx2"))) static inline blend_w8 blend_mul8(blend_w8 x, blend_w16 a)
{
	const __m256i k = (__m256i)((blend_w16){ 0 } + 257);
	__m256i rb = (__m256i)(((blend_w16)x & 0xff) * a + 0x80);
	__m256i ag = (__m256i)(((blend_w16)x >> 8) * a + 0x80);

	rb = _mm256_mulhi_epu16(rb, k);
	ag = _mm256_slli_epi16(_mm256_mulhi_epu16(ag, k), 8);
	return (blend_w8)_mm256_or_si256(rb, ag);
}

/*
 * blend_cover4 of eight pixels, for functions built for AVX2: the colours
 * s scaled by the coverages a (pixel i's in both 16-bit halves of lane i)
 * over the eight pixels d, bit for bit; the pixels blended.
 */
__attribute__((target("avx2"))) static inline blend_w8 blend_cover8(blend_w8 d, blend_w16 a,
								    blend_w8 s)
{
	/* each pixel's alpha byte into both 16-bit halves of its lane */
	const __m256i alpha = _mm256_setr_epi8(3, -1, 3, -1, 7, -1, 7, -1, 11, -1, 11, -1, 15, -1,
					       15, -1, 3, -1, 3, -1, 7, -1, 7, -1, 11, -1, 11, -1,
					       15, -1, 15, -1);
	blend_w8 c = blend_mul8(s, a);
	blend_w16 ia = 255 - (blend_w16)_mm256_shuffle_epi8((__m256i)c, alpha);

	return c + blend_mul8(d, ia);
}

/* Sixteen pixels as one AVX-512 vector, and as its thirty-two 16-bit lanes. */
typedef uint32_t blend_z16 __attribute__((vector_size(64)));
typedef uint16_t blend_z32 __attribute__((vector_size(64)));

/*
 * blend_mul4 of sixteen pixels, for functions built for AVX-512 (F and BW,
 * behind a check that the CPU has them): the same arithmetic, bit for bit.
 */
__attribute__((target("avx512f,avx512bw"))) static inline blend_z16 blend_mul16(blend_z16 x,
										blend_z32 a)
{
	const __m512i k = (__m512i)((blend_z32){ 0 } + 257);
	__m512i rb = (__m512i)(((blend_z32)x & 0xff) * a + 0x80);
	__m512i ag = (__m512i)(((blend_z32)x >> 8) * a + 0x80);

	rb = _mm512_mulhi_epu16(rb, k);
	ag = _mm512_slli_epi16(_mm512_mulhi_epu16(ag, k), 8);
	return (blend_z16)_mm512_or_si512(rb, ag);
}

/*
 * blend_span4 of n >= 16 pixels, bit for bit, sixteen a step, for callers
 * that have checked the CPU has AVX-512 F and BW (blend_span.c).
 */
void blend_span16(uint32_t *d, int32_t n, uint32_t src);

/*
 * blend_span16 inline, for functions built for AVX-512 F and BW whose
 * loops keep constants in vector registers that a call would clobber:
 * n >= 16; the last sixteen as its last four.
 */
__attribute__((target("avx512f,avx512bw"))) static inline void
blend_span16_inline(uint32_t *d, int32_t n, uint32_t src)
{
	const blend_z32 a = (blend_z32){ 0 } + (uint16_t)(255 - (src >> 24));

	BLEND_SPAN_STEPS(blend_z16, 16, blend_mul16, d, n, a, src);
}

/*
 * blend_any_quad of the eight pixels at d, lo the first four's coverages
 * and hi the last four's, for functions built for AVX2 (behind a check
 * that the CPU has it): the same pixels, eight in one step in 32-bit
 * lanes where blend_oct_op(op), else a quad at a time (blend.c).
 */
void blend_any_oct(uint32_t *d, blend_v4 lo, blend_v4 hi, uint32_t src, enum raster_blend op);

/* Whether blend_any_oct takes op's eight pixels in one step: the operators rounded from 1/65025. */
static inline bool blend_oct_op(enum raster_blend op)
{
	return op == RASTER_BLEND_MULTIPLY || op == RASTER_BLEND_SCREEN ||
	       op == RASTER_BLEND_DST_OUT;
}
#endif

/*
 * SRC_OVER of a translucent src (alpha below 255) onto n pixels, four a
 * step (BLEND_SPAN_STEPS).
 */
static inline void blend_span4(uint32_t *d, int32_t n, uint32_t src)
{
	uint32_t ia = 255 - (src >> 24);
	blend_v8 a = (blend_v8){ 0 } + (uint16_t)ia;

	if (n < 4) {
		for (int32_t i = 0; i < n; i++)
			d[i] = src + blend_mul(d[i], ia);
		return;
	}
	BLEND_SPAN_STEPS(blend_v4, 4, blend_mul4, d, n, a, src);
}

/* Runs at least this long are blended by blend_span_long. */
#define BLEND_SPAN_LONG 32

/*
 * blend_span4 of n >= BLEND_SPAN_LONG pixels, bit for bit, sixteen pixels
 * a step where the CPU has AVX-512 (blend_span16), else eight where it has
 * AVX2 (blend_span.c).
 */
void blend_span_long(uint32_t *d, int32_t n, uint32_t src);

/* SRC_OVER of src onto n pixels; an opaque src is a plain store. */
static inline void blend_span(uint32_t *d, int32_t n, uint32_t src)
{
	if (src >> 24 == 255)
		blend_fill(d, (size_t)(n > 0 ? n : 0), src);
	else if (n >= BLEND_SPAN_LONG)
		blend_span_long(d, n, src);
	else
		blend_span4(d, n, src);
}

/* src scaled by coverage cov (0 .. 255). */
static inline uint32_t blend_cover(uint32_t src, uint32_t cov)
{
	return cov == 255 ? src : blend_mul(src, cov);
}

/* blend_pixel of the four pixels c onto the four at d. */
static inline void blend_over4(uint32_t *d, blend_v4 c)
{
	blend_v4 ia = 255 - (c >> 24), v;

	memcpy(&v, d, sizeof(v));
	v = c + blend_mul4(v, (blend_v8)(ia | ia << 16));
	memcpy(d, &v, sizeof(v));
}

/*
 * SRC_OVER of the colours s (one per lane, or four copies of one) scaled
 * by coverage onto the four pixels at d; lane i of a is pixel i's coverage
 * (0 .. 255) in both 16-bit halves. The same as blend_pixel(d + i,
 * blend_cover(s[i], cov)) for each.
 */
static inline void blend_cover4(uint32_t *d, blend_v4 a, blend_v4 s)
{
	blend_over4(d, blend_mul4(s, (blend_v8)a));
}

/*
 * The operators of raster.h (blend.c), op any of them: src at coverage
 * cov onto d, or onto n pixels at d. Every channel is within 1/2 of the
 * exact result in 1/255 units but SRC_OVER's, which is blend_pixel of
 * blend_cover, bit for bit.
 */
uint32_t blend_any(uint32_t d, uint32_t src, uint32_t cov, enum raster_blend op);
void blend_any_span(uint32_t *d, int32_t n, uint32_t src, uint32_t cov, enum raster_blend op);

/*
 * op of src at coverage cov[k] (0 .. 255) onto d[k] for the n <= 4 pixels
 * at d: blend_any of each pixel whose coverage is not 0, the same pixels,
 * four at a time in vector lanes (blend.c), in AVX2 where the CPU has it.
 */
void blend_any_quad(uint32_t *d, blend_v4 cov, int32_t n, uint32_t src, enum raster_blend op);

/* blend_any_quad in SSE2 (or plain C) alone, as where the CPU lacks AVX2: the same pixels. */
void blend_any_quad4(uint32_t *d, blend_v4 cov, int32_t n, uint32_t src, enum raster_blend op);

/*
 * SRC of a colour s that already carries its coverage cov (s = s0 cov,
 * premultiplied), under a mask m (both 0 .. 255): s m + d (1 - cov m),
 * each channel rounded once (blend.c).
 */
uint32_t blend_src_masked(uint32_t d, uint32_t s, uint32_t cov, uint32_t m);

/* op of src at coverage cov onto n pixels: SRC_OVER inline, as blend_span of blend_cover. */
static inline void blend_op_span(uint32_t *d, int32_t n, uint32_t src, uint32_t cov,
				 enum raster_blend op)
{
	if (op == RASTER_BLEND_SRC_OVER)
		blend_span(d, n, blend_cover(src, cov));
	else
		blend_any_span(d, n, src, cov, op);
}

/* op of src at coverage cov onto *d: SRC_OVER inline, as blend_pixel of blend_cover. */
static inline void blend_op_pixel(uint32_t *d, uint32_t src, uint32_t cov, enum raster_blend op)
{
	if (op == RASTER_BLEND_SRC_OVER)
		blend_pixel(d, blend_cover(src, cov));
	else
		*d = blend_any(*d, src, cov, op);
}

/*
 * op of n colours src[i] (premultiplied) onto d[i], at coverage mask[i] >>
 * 24 (255 when mask is NULL): blend_any of each, the same pixels, runs of
 * four at full coverage four at a time (blend.c). Colours with a channel
 * past their alpha give other (defined) pixels there.
 */
void blend_any_pixels(uint32_t *d, const uint32_t *src, const uint32_t *mask, int32_t n,
		      enum raster_blend op);

/*
 * op of n colours src[i] onto d[i], at coverage mask[i] >> 24 (255 when
 * mask is NULL): blend_op_pixel of each, SRC_OVER four at a time inline,
 * the other operators by blend_any_pixels.
 */
static inline void blend_op_pixels(uint32_t *d, const uint32_t *src, const uint32_t *mask,
				   int32_t n, enum raster_blend op)
{
	int32_t i = 0;

	if (op != RASTER_BLEND_SRC_OVER) {
		blend_any_pixels(d, src, mask, n, op);
		return;
	}
	for (; i + 4 <= n; i += 4) {
		const uint64_t full = 0xff000000ff000000u;
		blend_v4 s, m;
		uint64_t h[2];

		memcpy(&s, src + i, sizeof(s));
		if (mask)
			memcpy(h, mask + i, sizeof(h));
		if (!mask || (h[0] & h[1] & full) == full) {
			blend_over4(d + i, s);
			continue;
		}
		memcpy(&m, mask + i, sizeof(m));
		m >>= 24;
		blend_cover4(d + i, m | m << 16, s);
	}
	for (; i < n; i++) {
		uint32_t cov = mask ? mask[i] >> 24 : 255;

		if (cov)
			blend_pixel(d + i, blend_cover(src[i], cov));
	}
}

/*
 * Whether drawing the colour argb (straight alpha) with op can change a
 * pixel: a transparent colour leaves every pixel as it was, except under
 * SRC, which makes what it covers transparent.
 */
static inline bool blend_visible(uint32_t argb, enum raster_blend op)
{
	return (argb >> 24) || op == RASTER_BLEND_SRC;
}

#endif
