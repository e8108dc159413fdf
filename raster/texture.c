/* SPDX-License-Identifier: MIT */
/*
 * Textures: their check, the mip levels (their layout, their box filter,
 * rebuilt over a dirty part alone) and the samples of raster.h's filters.
 *
 * Mip level k (1, 2, ...) of a w x h texture is max(1, w >> k) by
 * max(1, h >> k), stored one after another from level 1, each tightly
 * (its stride is its width). Each texel of level k is the area-weighted
 * mean of the texels of level k - 1 its square covers: along an axis of
 * n texels halved to m, texel i covers [i n / m, (i + 1) n / m), two
 * texels for an even n, two and a part of a third for an odd one (all n
 * when m is 1). In units of 1 / m of a texel the overlaps are integers,
 * so the mean is an exact integer ratio, rounded to nearest (halves up);
 * for even sizes that is (a + b + c + d + 2) / 4.
 */
#include <errno.h>
#include <math.h>

#include "texture.h"

int raster_texture_check(const struct raster_texture *t)
{
	if (!t || !t->pixels)
		return -EINVAL;
	if (t->width < 1 || t->width > RASTER_MAX_DIM || t->height < 1 ||
	    t->height > RASTER_MAX_DIM || t->stride < t->width)
		return -EINVAL;
	return 0;
}

int tex_sampler_check(const struct raster_sampler *s)
{
	if (!s || raster_texture_check(s->texture))
		return -EINVAL;
	if ((unsigned)s->filter >= RASTER_FILTER_COUNT ||
	    (unsigned)s->wrap_u >= RASTER_WRAP_COUNT || (unsigned)s->wrap_v >= RASTER_WRAP_COUNT)
		return -EINVAL;
	return 0;
}

static int32_t half(int32_t n)
{
	return n > 1 ? n >> 1 : 1;
}

size_t raster_mipmap_bytes(int32_t width, int32_t height)
{
	size_t n = 0;

	if (width < 1 || width > RASTER_MAX_DIM || height < 1 || height > RASTER_MAX_DIM)
		return 0;
	while (width > 1 || height > 1) {
		width = half(width);
		height = half(height);
		n += (size_t)width * (size_t)height;
	}
	return n * sizeof(uint32_t);
}

/* The levels of texture t with mipmaps mem (NULL: level 0 alone); their count. */
static int32_t levels(const struct raster_texture *t, const uint32_t *mem, struct tex_level *lv)
{
	int32_t n = 1;

	lv[0] = (struct tex_level){ t->pixels, t->width, t->height, t->stride };
	if (!mem)
		return 1;
	for (; lv[n - 1].w > 1 || lv[n - 1].h > 1; n++) {
		int32_t w = half(lv[n - 1].w), h = half(lv[n - 1].h);

		lv[n] = (struct tex_level){ mem, w, h, w };
		mem += (size_t)w * (size_t)h;
	}
	return n;
}

void tex_init(struct tex *t, const struct raster_sampler *s)
{
	bool mips = s->filter == RASTER_FILTER_TRILINEAR && s->texture->mipmaps;

	t->nlv = levels(s->texture, mips ? s->texture->mipmaps : NULL, t->lv);
	t->filter = s->filter;
	t->wrap_u = s->wrap_u;
	t->wrap_v = s->wrap_v;
}

/* ---- sampling ---- */

/*
 * x reduced to a range whose floor fits 32 bits without changing what the
 * wrap makes of it: clamped just past the edges, or moved by whole
 * periods (fmod is exact). NaN and infinities go to 0.
 */
static double reduce(double x, int32_t n, enum raster_wrap w)
{
	if (fabs(x) < 0x1p30)
		return x;
	if (w == RASTER_WRAP_CLAMP)
		return x < 0 ? -1.0 : x > 0 ? (double)n : 0.0;
	x = fmod(x, w == RASTER_WRAP_REPEAT ? (double)n : 2.0 * n);
	return isfinite(x) ? x : 0.0;
}

/* floor(x) for |x| < 2^30. */
static int32_t floor32(double x)
{
	int32_t i = (int32_t)x;

	return i > x ? i - 1 : i;
}

int32_t tex_index_wrapped(double x, int32_t n, enum raster_wrap w)
{
	return tex_wrap(floor32(reduce(x, n, w)), n, w);
}

/*
 * The place a - 2^15 of tex_tap is (a / 2^16 - 1/2) 2^16 exactly, so that
 * near coordinates, which reduce leaves alone, round to the same taps.
 */
struct tex_tap tex_tap_wrapped(double a, int32_t n, enum raster_wrap w)
{
	int64_t x = tex_round(reduce(a / 65536.0 - 0.5, n, w) * 65536.0);
	int32_t i = (int32_t)(x >> 16);

	return (struct tex_tap){tex_wrap(i, n, w), tex_wrap(i + 1, n, w), (uint32_t)x & 0xffff};
}

double tex_lod(const struct tex *t, const double d[4])
{
	double w = t->lv[0].w, h = t->lv[0].h;
	double ax = d[0] * w, ay = d[1] * h, bx = d[2] * w, by = d[3] * h;
	double a = ax * ax + ay * ay, b = bx * bx + by * by;

	return 0.5 * log2(a > b ? a : b);
}

bool tex_bilinear_at(const struct tex *t, const double d[4])
{
	return t->filter == RASTER_FILTER_BILINEAR ||
	       (t->filter == RASTER_FILTER_TRILINEAR && (t->nlv == 1 || !(tex_lod(t, d) > 0)));
}

typedef float vf4 __attribute__((vector_size(16)));
typedef int32_t vi4 __attribute__((vector_size(16)));

#ifdef __SSE2__
/* The 8.8 lanes of each pixel, in units of a channel. */
static inline void channels(tex_vu16 v, vf4 *first, vf4 *second)
{
	__m128i z = _mm_setzero_si128();

	*first = _mm_cvtepi32_ps(_mm_unpacklo_epi16((__m128i)v, z)) * (1.0f / 256);
	*second = _mm_cvtepi32_ps(_mm_unpackhi_epi16((__m128i)v, z)) * (1.0f / 256);
}

/* Four lanes of 0 .. 255 to a pixel's bytes. */
static inline uint32_t bytes4(vi4 q)
{
	__m128i w = _mm_packs_epi32((__m128i)q, (__m128i)q);

	return (uint32_t)_mm_cvtsi128_si32(_mm_packus_epi16(w, w));
}
#else
typedef uint16_t vu16x4 __attribute__((vector_size(8)));
typedef uint8_t vu8x4 __attribute__((vector_size(4)));

/* The 8.8 lanes of each pixel, in units of a channel. */
static inline void channels(tex_vu16 v, vf4 *first, vf4 *second)
{
	vu16x4 a = __builtin_shufflevector(v, v, 0, 1, 2, 3),
	       b = __builtin_shufflevector(v, v, 4, 5, 6, 7);

	*first = __builtin_convertvector(a, vf4) * (1.0f / 256);
	*second = __builtin_convertvector(b, vf4) * (1.0f / 256);
}

/* Four lanes of 0 .. 255 to a pixel's bytes. */
static inline uint32_t bytes4(vi4 q)
{
	vu8x4 b = __builtin_convertvector(q, vu8x4);
	uint32_t out;

	memcpy(&out, &b, sizeof(out));
	return out;
}
#endif

/* The bilinear samples at (u, v) of levels k and k + 1, one pixel each of tex_mix2. */
static tex_vu16 levels_at(const struct tex *t, int32_t k, double u, double v)
{
	const struct tex_level *a = &t->lv[k], *b = &t->lv[k + 1];
	struct tex_tap ax = tex_tap(u, a->w, t->wrap_u), ay = tex_tap(v, a->h, t->wrap_v);
	struct tex_tap bx = tex_tap(u, b->w, t->wrap_u), by = tex_tap(v, b->h, t->wrap_v);
	uint16_t fa = (uint16_t)ax.w, fb = (uint16_t)bx.w, ga = (uint16_t)ay.w, gb = (uint16_t)by.w;

	return tex_mix2(tex_pair(a, ax.i0, ax.i1, ay.i0), tex_pair(a, ax.i0, ax.i1, ay.i1),
			tex_pair(b, bx.i0, bx.i1, by.i0), tex_pair(b, bx.i0, bx.i1, by.i1),
			(tex_vu16){fa, fa, fa, fa, fb, fb, fb, fb},
			(tex_vu16){ga, ga, ga, ga, gb, gb, gb, gb});
}

/*
 * Trilinear's blend of the two levels' samples in v by f: rounded to
 * nearest, colour channels held to the alpha first, so that
 * single-precision rounding never makes an invalid pixel.
 */
static uint32_t mix_levels(tex_vu16 v, float f)
{
	vf4 a, b;

	channels(v, &a, &b);
	a += (b - a) * f;

	vf4 al = {a[3], a[3], a[3], a[3]};
	vi4 m = a < al;

	a = (vf4)(((vi4)a & m) | ((vi4)al & ~m));
	return bytes4(__builtin_convertvector(a + 0.5f, vi4));
}

uint32_t tex_trilinear(const struct tex *t, double u, double v, double lod)
{
	if (t->nlv == 1 || !(lod > 0)) /* magnified, or no footprint to tell */
		return tex_pack(tex_bilinear(t, 0, u, v));
	if (!(lod < t->nlv - 1))
		return tex_pack(tex_bilinear(t, t->nlv - 1, u, v));

	int32_t k = (int32_t)lod;

	return mix_levels(levels_at(t, k, u, v), (float)(lod - k));
}

uint32_t tex_sample(const struct tex *t, double u, double v, const double d[4])
{
	if (t->filter == RASTER_FILTER_NEAREST)
		return tex_nearest(t, u, v);
	if (t->filter == RASTER_FILTER_BILINEAR || t->nlv == 1)
		return tex_pack(tex_bilinear(t, 0, u, v));
	return tex_trilinear(t, u, v, tex_lod(t, d));
}

/* ---- mip levels ---- */

/*
 * Texel i of an axis of n texels halved to m: the texels of the level
 * below it covers, first .. first + count - 1, each with its overlap in
 * units of 1 / m texel (they sum to n).
 */
struct taps {
	int32_t first, count;
	uint32_t w[3];
};

static struct taps taps_of(int32_t i, int32_t n, int32_t m)
{
	int64_t lo = (int64_t)i * n, hi = lo + n;	/* in units of 1 / m */
	struct taps t = { (int32_t)(lo / m), 0, { 0, 0, 0 } };

	/* at most three: n / m is 2, 2 + 1 / m or (n = 3, m = 1) 3 texels long */
	for (int64_t a = t.first; a * m < hi; a++) {
		int64_t s = a * m > lo ? a * m : lo, e = (a + 1) * m < hi ? (a + 1) * m : hi;

		t.w[t.count++] = (uint32_t)(e - s);
	}
	return t;
}

/* Texel (i, j) of the level above src, whose size is w x h. */
static uint32_t box_texel(const struct tex_level *src, int32_t w, int32_t h, int32_t i, int32_t j)
{
	struct taps tx = taps_of(i, src->w, w), ty = taps_of(j, src->h, h);
	uint64_t sum[4] = { 0, 0, 0, 0 };
	uint64_t den = (uint64_t)src->w * (uint64_t)src->h;
	uint32_t out = 0;

	for (int32_t b = 0; b < ty.count; b++) {
		const uint32_t *row = src->px + (size_t)(ty.first + b) * (size_t)src->stride;

		for (int32_t a = 0; a < tx.count; a++) {
			uint32_t p = row[tx.first + a];
			uint64_t wt = (uint64_t)tx.w[a] * ty.w[b];

			for (int c = 0; c < 4; c++)
				sum[c] += wt * (p >> (8 * c) & 0xff);
		}
	}
	for (int c = 0; c < 4; c++)
		out |= (uint32_t)((2 * sum[c] + den) / (2 * den)) << (8 * c);
	return out;
}

/* The mean of four texels per channel, halves up: (a + b + c + d + 2) / 4. */
static uint32_t mean4(uint32_t a, uint32_t b, uint32_t c, uint32_t d)
{
	const uint32_t lo = 0x00ff00ffu;
	uint32_t rb = (a & lo) + (b & lo) + (c & lo) + (d & lo) + 0x00020002u;
	uint32_t ag = (a >> 8 & lo) + (b >> 8 & lo) + (c >> 8 & lo) + (d >> 8 & lo) + 0x00020002u;

	return (rb >> 2 & lo) | (ag << 6 & ~lo);
}

/* Texels r of dst (the level above src, in the caller's memory) from src. */
static void build_level(const struct tex_level *src, const struct tex_level *dst,
			struct raster_rect r)
{
	bool even = src->w == 2 * dst->w && src->h == 2 * dst->h;

	for (int32_t j = r.y0; j < r.y1; j++) {
		uint32_t *out = (uint32_t *)dst->px + (size_t)j * (size_t)dst->stride;
		const uint32_t *s0 = src->px + (size_t)(2 * j) * (size_t)src->stride;
		const uint32_t *s1 = s0 + src->stride;

		for (int32_t i = r.x0; i < r.x1; i++)
			out[i] = even ? mean4(s0[2 * i], s0[2 * i + 1], s1[2 * i], s1[2 * i + 1])
				      : box_texel(src, dst->w, dst->h, i, j);
	}
}

/* The texels of an axis halved from n to m that depend on texels a0 .. a1 - 1 below. */
static void depends(int32_t a0, int32_t a1, int32_t n, int32_t m, int32_t *i0, int32_t *i1)
{
	*i0 = (int32_t)((int64_t)a0 * m / n);
	*i1 = (int32_t)(((int64_t)a1 * m + n - 1) / n);
}

int raster_mipmap_build(const struct raster_texture *t, uint32_t *mem,
			const struct raster_rect *dirty)
{
	struct tex_level lv[TEX_MAX_LEVELS];
	struct raster_rect r;
	int32_t n;

	if (raster_texture_check(t))
		return -EINVAL;
	if (!mem)
		return raster_mipmap_bytes(t->width, t->height) ? -EINVAL : 0;
	r = raster_rect_of_size(t->width, t->height);
	if (dirty)
		r = raster_rect_intersect(r, *dirty);
	n = levels(t, mem, lv);
	for (int32_t k = 1; k < n && !raster_rect_empty(r); k++) {
		const struct tex_level *s = &lv[k - 1], *d = &lv[k];

		depends(r.x0, r.x1, s->w, d->w, &r.x0, &r.x1);
		depends(r.y0, r.y1, s->h, d->h, &r.y0, &r.y1);
		build_level(s, d, r);
	}
	return 0;
}
