/* SPDX-License-Identifier: MIT */
/*
 * Textures as the drawing calls sample them (texture.c): a checked
 * sampler with its mip levels found, the texels a filter takes for a
 * coordinate under its wrap, and the samples, in single precision, of
 * premultiplied texels. The per-axis steps are shared, so that a draw
 * that tabulates them per column and per row (image.c) takes exactly the
 * texels and weights the per-pixel sample does; they are inline where a
 * texel falls inside the texture, the wraps out of line.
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

/* Whether t samples as bilinear from level 0 wherever the derivatives are d. */
bool tex_bilinear_at(const struct tex *t, const double d[4]);

/* ---- the steps of a sample, inline ---- */

/* A bilinear filter's two texels along an axis and the weight of the second. */
struct tex_tap {
	int32_t i0, i1;
	float f;
};

/*
 * The texel holding x (in texels) on an axis of n under the wrap, and
 * the two texels either side of x - 1/2 with the second's weight, where
 * they fall past the edge or x is far (texture.c).
 */
int32_t tex_index_wrapped(double x, int32_t n, enum raster_wrap w);
struct tex_tap tex_tap_wrapped(double x, int32_t n, enum raster_wrap w);

/* The texel holding coordinate u on an axis of n texels: floor(u n), wrapped. */
static inline int32_t tex_index(double u, int32_t n, enum raster_wrap w)
{
	double x = u * n;

	if (x >= 0 && x < n)
		return (int32_t)x;
	return tex_index_wrapped(x, n, w);
}

/*
 * The two texel centres either side of coordinate u (centres at
 * (i + 1/2) / n): x = u n - 1/2, texels floor(x) and floor(x) + 1 wrapped,
 * the second weighted by x - floor(x).
 */
static inline struct tex_tap tex_tap(double u, int32_t n, enum raster_wrap w)
{
	double x = u * n - 0.5;

	if (x >= 0 && x < n - 1) {
		int32_t i = (int32_t)x;

		return (struct tex_tap){ i, i + 1, (float)(x - i) };
	}
	return tex_tap_wrapped(x, n, w);
}

typedef float tex_vf4 __attribute__((vector_size(16)));
typedef int32_t tex_vi4 __attribute__((vector_size(16)));
typedef uint8_t tex_vu8x4 __attribute__((vector_size(4)));

/* A texel's channels, lanes B, G, R, A (the bytes in memory order). */
static inline tex_vf4 tex_unpack(uint32_t p)
{
#ifdef __SSE2__
	__m128i z = _mm_setzero_si128(), v = _mm_cvtsi32_si128((int)p);

	return (tex_vf4)_mm_cvtepi32_ps(_mm_unpacklo_epi16(_mm_unpacklo_epi8(v, z), z));
#else
	tex_vu8x4 b;

	memcpy(&b, &p, sizeof(p));
	return __builtin_convertvector(b, tex_vf4);
#endif
}

/*
 * Channels back to a premultiplied texel, rounded to nearest; colour
 * channels are held to the alpha first, so that single-precision rounding
 * never makes an invalid pixel.
 */
static inline uint32_t tex_pack(tex_vf4 v)
{
	tex_vf4 a = { v[3], v[3], v[3], v[3] };
	tex_vi4 m = v < a;
	tex_vi4 q;
	uint32_t out;

	v = (tex_vf4)(((tex_vi4)v & m) | ((tex_vi4)a & ~m));
	q = __builtin_convertvector(v + 0.5f, tex_vi4);
#ifdef __SSE2__
	__m128i w = _mm_packs_epi32((__m128i)q, (__m128i)q);

	out = (uint32_t)_mm_cvtsi128_si32(_mm_packus_epi16(w, w));
#else
	tex_vu8x4 b = __builtin_convertvector(q, tex_vu8x4);

	memcpy(&out, &b, sizeof(out));
#endif
	return out;
}

/* The bilinear mean of level l's four texels at taps x and y, unrounded. */
static inline tex_vf4 tex_bilerp(const struct tex_level *l, struct tex_tap x, struct tex_tap y)
{
	const uint32_t *r0 = l->px + (size_t)y.i0 * (size_t)l->stride;
	const uint32_t *r1 = l->px + (size_t)y.i1 * (size_t)l->stride;
	tex_vf4 a = tex_unpack(r0[x.i0]), b = tex_unpack(r0[x.i1]);
	tex_vf4 c = tex_unpack(r1[x.i0]), d = tex_unpack(r1[x.i1]);
	tex_vf4 top = a + (b - a) * x.f, bottom = c + (d - c) * x.f;

	return top + (bottom - top) * y.f;
}

/* The nearest filter's texel at (u, v). */
static inline uint32_t tex_nearest(const struct tex *t, double u, double v)
{
	const struct tex_level *l = &t->lv[0];

	return l->px[(size_t)tex_index(v, l->h, t->wrap_v) * (size_t)l->stride +
		     (size_t)tex_index(u, l->w, t->wrap_u)];
}

/* The bilinear sample of level k at (u, v), unrounded. */
static inline tex_vf4 tex_bilinear(const struct tex *t, int32_t k, double u, double v)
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
