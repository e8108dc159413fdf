/* SPDX-License-Identifier: MIT */
/*
 * Textures as the drawing calls sample them (texture.c): a checked
 * sampler with its mip levels found, the texels a filter takes for a
 * coordinate under its wrap, and the samples of premultiplied texels.
 * The per-axis steps are shared, so that a draw that tabulates them per
 * column and per row (image.c) or steps them along a row (mesh_texture.c)
 * takes exactly the texels and weights the per-pixel sample does; they
 * are inline where both texels fall inside the texture, edges and far
 * coordinates out of line.
 *
 * Bilinear is integer arithmetic on 16-bit lanes, two pixels to a vector
 * (GCC and clang vector extensions, SSE2 or NEON code): a coordinate
 * x = u n - 1/2 is rounded to 1/65536 texel, its whole part the first
 * texel, its fraction w the second's weight, and each lerp of channels
 * held as c 256 (8.8) is a + hi(b w) - hi(a w), hi(p) = floor(p / 2^16),
 * then rounded once to 8 bits. Each lerp stays within its two ends and
 * is within 1/256 of exact (the two floors), so the mean of four texels is
 * within 2/256, and rounding x moves it by at most 255 / 2^17 per axis:
 * a sample is within 1/2 + 3/256 of 1/255 of the double-precision rule,
 * monotonic in every texel (so premultiplied), and a mean of equal texels
 * is that texel.
 */
#ifndef RASTER_TEXTURE_H
#define RASTER_TEXTURE_H

#include <stdint.h>
#include <string.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "raster.h"

/* Levels of a texture RASTER_MAX_DIM (2^14) a side: 2^14 .. 1. */
#define TEX_MAX_LEVELS 15

struct tex_level {
	const uint32_t *px;
	int32_t w, h, stride;
};

/*
 * A checked sampler: level 0 is the texture, levels 1 .. nlv - 1 its
 * mipmaps when it has them and the filter is trilinear (nlv is 1
 * otherwise, and trilinear samples as bilinear).
 */
struct tex {
	struct tex_level lv[TEX_MAX_LEVELS];
	int32_t nlv;
	enum raster_filter filter;
	enum raster_wrap wrap_u, wrap_v;
};

/* 0 when s, its texture and its enums are valid, else -EINVAL. */
int tex_sampler_check(const struct raster_sampler *s);

/* t set up from a checked sampler. */
void tex_init(struct tex *t, const struct raster_sampler *s);

/*
 * Trilinear's level of detail for the derivatives d (du/dx, dv/dx,
 * du/dy, dv/dy): log2 of rho in level 0's texels per pixel; NaN when the
 * derivatives are not finite.
 */
double tex_lod(const struct tex *t, const double d[4]);

/*
 * The premultiplied sample of t at (u, v) with its filter; d, the
 * derivatives for tex_lod, is read by trilinear alone (NULL otherwise).
 */
uint32_t tex_sample(const struct tex *t, double u, double v, const double d[4]);

/*
 * The trilinear sample of t at (u, v) for level of detail lod (tex_lod's,
 * which a footprint that does not vary gives once for all its pixels).
 */
uint32_t tex_trilinear(const struct tex *t, double u, double v, double lod);

/* Whether t samples as bilinear from level 0 wherever the derivatives are d. */
bool tex_bilinear_at(const struct tex *t, const double d[4]);

/* ---- the steps of a sample, inline ---- */

/*
 * A bilinear filter's two texels along an axis and the weight of the
 * second, in 1/65536 (0 .. 65535).
 */
struct tex_tap {
	int32_t i0, i1;
	uint32_t w;
};

/* Texel index i of an axis of n texels under the wrap, for |i| <= 2^30 + 1. */
static inline int32_t tex_wrap(int32_t i, int32_t n, enum raster_wrap w)
{
	if (i >= 0 && i < n)
		return i;
	if (w == RASTER_WRAP_CLAMP)
		return i < 0 ? 0 : n - 1;
	if (w == RASTER_WRAP_REPEAT) {
		i %= n;
		return i < 0 ? i + n : i;
	}
	i %= 2 * n;
	i = i < 0 ? i + 2 * n : i;
	return i < n ? i : 2 * n - 1 - i;
}

/*
 * The texel holding x (in texels) on an axis of n under the wrap, and
 * tex_tap's taps for a = u n 2^16 where they do not both lie inside the
 * texture or u n is past 2^30 (texture.c).
 */
int32_t tex_index_wrapped(double x, int32_t n, enum raster_wrap w);
struct tex_tap tex_tap_wrapped(double a, int32_t n, enum raster_wrap w);

/* The texel holding x (in texels) on an axis of n texels: floor(x), wrapped. */
static inline int32_t tex_texel(double x, int32_t n, enum raster_wrap w)
{
	if (x >= 0 && x < n)
		return (int32_t)x;
	return tex_index_wrapped(x, n, w);
}

/* The texel holding coordinate u on an axis of n texels: floor(u n), wrapped. */
static inline int32_t tex_index(double u, int32_t n, enum raster_wrap w)
{
	return tex_texel(u * n, n, w);
}

/* The bits of 1.5 2^52, whose units are whole: x + 1.5 2^52 rounds x to an integer. */
#define TEX_ROUND_BIAS 0x1.8p52
#define TEX_ROUND_BITS 0x4338000000000000u

/* x rounded to an integer, ties to even, for |x| < 2^51. */
static inline int64_t tex_round(double x)
{
	double t = x + TEX_ROUND_BIAS;
	uint64_t b;

	memcpy(&b, &t, sizeof(b));
	return (int64_t)(b - TEX_ROUND_BITS);
}

/*
 * The two texel centres either side of coordinate u (centres at
 * (i + 1/2) / n): with a = u (n 2^16), x = a - 2^15 rounded is the place
 * in 1/65536 texel from the first centre, texels floor(x / 2^16) and the
 * next, wrapped, the second weighted by x mod 2^16. The row loops of
 * mesh_texture.c take the same steps two pixels at a time.
 */
static inline struct tex_tap tex_tap(double u, int32_t n, enum raster_wrap w)
{
	double a = u * (n * 65536.0);

	if (a > -0x1p46 && a < 0x1p46) {
		int64_t x = tex_round(a - 32768.0);
		int32_t i = (int32_t)(x >> 16);

		if (i >= 0 && i < n - 1)
			return (struct tex_tap){i, i + 1, (uint32_t)x & 0xffff};
	}
	return tex_tap_wrapped(a, n, w);
}

/*
 * Channels in 16-bit lanes, two pixels: lanes 0 .. 3 the first's B, G, R,
 * A (a pixel's bytes in memory order), 4 .. 7 the second's.
 */
typedef uint16_t tex_vu16 __attribute__((vector_size(16)));
typedef uint8_t tex_vu8 __attribute__((vector_size(16)));
typedef uint32_t tex_vu32 __attribute__((vector_size(16)));
typedef uint64_t tex_vu64 __attribute__((vector_size(16)));

#ifdef __SSE2__
/* floor(a b / 2^16) per lane: one instruction with SSE2. */
static inline tex_vu16 tex_mulhi(tex_vu16 a, tex_vu16 b)
{
	return (tex_vu16)_mm_mulhi_epu16((__m128i)a, (__m128i)b);
}

/* Lanes of 0 .. 255 to bytes, the first pixel's in the low word. */
static inline uint64_t tex_bytes(tex_vu16 v)
{
	__m128i b = _mm_packus_epi16((__m128i)v, (__m128i)v);
	uint64_t out;

	memcpy(&out, &b, sizeof(out));
	return out;
}
#else
typedef uint32_t tex_vu32x8 __attribute__((vector_size(32)));
typedef uint8_t tex_vu8x8 __attribute__((vector_size(8)));

/* floor(a b / 2^16) per lane. */
static inline tex_vu16 tex_mulhi(tex_vu16 a, tex_vu16 b)
{
	tex_vu32x8 p =
		__builtin_convertvector(a, tex_vu32x8) * __builtin_convertvector(b, tex_vu32x8);

	return __builtin_convertvector(p >> 16, tex_vu16);
}

/* Lanes of 0 .. 255 to bytes, the first pixel's in the low word. */
static inline uint64_t tex_bytes(tex_vu16 v)
{
	tex_vu8x8 b = __builtin_convertvector(v, tex_vu8x8);
	uint64_t out;

	memcpy(&out, &b, sizeof(out));
	return out;
}
#endif

/*
 * a + (b - a) w / 2^16 per lane of 8.8 channels, as a - hi(a w) + hi(b w):
 * between a and b, within 1/256 of exact. w is 0 .. 65535.
 */
static inline tex_vu16 tex_lerp(tex_vu16 a, tex_vu16 b, tex_vu16 w)
{
	return a - tex_mulhi(a, w) + tex_mulhi(b, w);
}

/* The bytes c of the low half of v as lanes c << 8: 8.8 channels. */
static inline tex_vu16 tex_widen_lo(tex_vu8 v)
{
	const tex_vu8 z = {0};

	return (tex_vu16)__builtin_shufflevector(z, v, 0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6,
						 22, 7, 23);
}

/* The bytes c of the high half of v as lanes c << 8. */
static inline tex_vu16 tex_widen_hi(tex_vu8 v)
{
	const tex_vu8 z = {0};

	return (tex_vu16)__builtin_shufflevector(z, v, 8, 24, 9, 25, 10, 26, 11, 27, 12, 28, 13, 29,
						 14, 30, 15, 31);
}

/*
 * The bilinear means of two pixels in 8.8, unrounded: for each, its
 * texels a = (i0, j0) and b = (i1, j0) as one word (a in the low half),
 * "top", and c, d of row j1 likewise, "bottom"; wx and wy the weights of
 * i1 and j1, each pixel's in its four lanes.
 */
static inline tex_vu16 tex_mix2(uint64_t top0, uint64_t bottom0, uint64_t top1, uint64_t bottom1,
				tex_vu16 wx, tex_vu16 wy)
{
	tex_vu32 t = (tex_vu32)(tex_vu64){top0, top1}, b = (tex_vu32)(tex_vu64){bottom0, bottom1};
	tex_vu8 left = (tex_vu8)__builtin_shufflevector(t, b, 0, 2, 4, 6);  /* a0 a1 c0 c1 */
	tex_vu8 right = (tex_vu8)__builtin_shufflevector(t, b, 1, 3, 5, 7); /* b0 b1 d0 d1 */
	tex_vu16 above = tex_lerp(tex_widen_lo(left), tex_widen_lo(right), wx);
	tex_vu16 below = tex_lerp(tex_widen_hi(left), tex_widen_hi(right), wx);

	return tex_lerp(above, below, wy);
}

/* Two pixels' 8.8 channels rounded to premultiplied texels, the first in the low word. */
static inline uint64_t tex_pack2(tex_vu16 v)
{
	return tex_bytes((v + 128) >> 8);
}

/* The first pixel of tex_pack2. */
static inline uint32_t tex_pack(tex_vu16 v)
{
	return (uint32_t)tex_pack2(v);
}

/* Texels (i0, j) and (i1, j) of level l as one word, the first in the low half. */
static inline uint64_t tex_pair(const struct tex_level *l, int32_t i0, int32_t i1, int32_t j)
{
	const uint32_t *r = l->px + (size_t)j * (size_t)l->stride;

	return r[i0] | (uint64_t)r[i1] << 32;
}

/* The bilinear mean of level l's four texels at taps x and y, in 8.8 (lanes 0 .. 3), unrounded. */
static inline tex_vu16 tex_bilerp(const struct tex_level *l, struct tex_tap x, struct tex_tap y)
{
	uint64_t top = tex_pair(l, x.i0, x.i1, y.i0), bottom = tex_pair(l, x.i0, x.i1, y.i1);
	tex_vu16 wx = (tex_vu16){0} + (uint16_t)x.w, wy = (tex_vu16){0} + (uint16_t)y.w;

	return tex_mix2(top, bottom, top, bottom, wx, wy);
}

/* The nearest filter's texel at (u, v). */
static inline uint32_t tex_nearest(const struct tex *t, double u, double v)
{
	const struct tex_level *l = &t->lv[0];

	return l->px[(size_t)tex_index(v, l->h, t->wrap_v) * (size_t)l->stride +
		     (size_t)tex_index(u, l->w, t->wrap_u)];
}

/* The bilinear sample of level k at (u, v), in 8.8 (lanes 0 .. 3), unrounded. */
static inline tex_vu16 tex_bilinear(const struct tex *t, int32_t k, double u, double v)
{
	const struct tex_level *l = &t->lv[k];

	return tex_bilerp(l, tex_tap(u, l->w, t->wrap_u), tex_tap(v, l->h, t->wrap_v));
}

/*
 * Premultiplied texel t times premultiplied colour c, channel by channel
 * (t c / 255, correctly rounded): white leaves t as it is.
 */
static inline uint32_t tex_modulate(uint32_t t, uint32_t c)
{
	uint32_t out = 0;

	if (c == 0xffffffffu)
		return t;
	for (int sh = 0; sh < 32; sh += 8) {
		uint32_t x = (t >> sh & 0xff) * (c >> sh & 0xff) + 128;

		out |= ((x + (x >> 8)) >> 8) << sh;
	}
	return out;
}

#endif
