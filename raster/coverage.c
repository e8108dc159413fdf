/* SPDX-License-Identifier: MIT */
/*
 * raster_draw_coverage: a solid colour blended at the coverage an A8 mask
 * gives, the glyph blit of cached text. Each pixel is blended as the
 * polygon fill blends a pixel of that exact coverage (blend_op_pixel,
 * blend_cover4 for SRC_OVER), so the two agree bit for bit. SRC_OVER goes
 * eight pixels a step in AVX2 where the CPU has it (asked once a blit),
 * two rows of them a step in AVX-512, the rows' last four two rows at a
 * time, else four a step; the other operators take runs of one coverage
 * as spans and the rest four pixels at once (blend_any_quad). Through a
 * target the mask is captured as any draw is (target.c).
 */
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <errno.h>
#include <string.h>

#include "blend.h"
#include "fill.h"
#include "target.h"

/* Where cov lands on s: [x0, x1) x [y0, y1) within clip ∩ surface, cov's pixel (0, 0) at (ox, oy). */
static inline struct raster_rect coverage_box(const struct raster_surface *s,
					      const struct raster_mask *cov, int32_t ox, int32_t oy)
{
	struct raster_rect all = raster_surface_box(s);
	int64_t x1 = (int64_t)ox + cov->width, y1 = (int64_t)oy + cov->height;

	return raster_rect_intersect(all, (struct raster_rect){ox, oy,
							       x1 < all.x1 ? (int32_t)x1 : all.x1,
							       y1 < all.y1 ? (int32_t)y1 : all.y1});
}

/* What a blit covers: n pixels of each of h rows, at d and c, dp and cp apart (pixels, bytes). */
struct rows {
	uint32_t *d;
	const uint8_t *c;
	size_t dp, cp;
	int32_t n, h;
};

#ifdef __SSE2__
/* The four coverage bytes at c as blend_cover4 takes them: byte i in both halves of lane i. */
static inline blend_v4 lanes4(const uint8_t *c)
{
	int32_t w;
	__m128i z = _mm_setzero_si128(), v;

	memcpy(&w, c, sizeof(w));
	v = _mm_unpacklo_epi8(_mm_cvtsi32_si128(w), z);
	v = _mm_unpacklo_epi16(v, v);
	return (blend_v4)v;
}
#else
/* The four coverage bytes at c as blend_cover4 takes them: byte i in both halves of lane i. */
static inline blend_v4 lanes4(const uint8_t *c)
{
	blend_v4 a = {c[0], c[1], c[2], c[3]};

	return a | a << 16;
}
#endif

/*
 * SRC_OVER of the last n < 8 pixels of a row: four a step, then one by
 * one (inlined into over_rows_avx2 too: its AVX2 code calls no SSE code).
 */
static inline __attribute__((always_inline)) void over_tail(uint32_t *d, const uint8_t *c,
							    int32_t n, uint32_t color)
{
	int32_t i = 0;

	if (n >= 4) {
		uint32_t w;

		memcpy(&w, c, sizeof(w));
		if (w)
			blend_cover4(d, lanes4(c), (blend_v4){0} + color);
		i = 4;
	}
	for (; i < n; i++)
		if (c[i])
			blend_pixel(d + i, blend_cover(color, c[i]));
}

/*
 * One row of SRC_OVER: eight zero bytes skipped a step, four pixels a
 * step, four full ones of an opaque colour stored.
 */
static void row_over(uint32_t *d, const uint8_t *c, int32_t n, uint32_t color)
{
	blend_v4 s = (blend_v4){0} + color;
	bool opaque = color >> 24 == 255;
	int32_t i = 0;

	for (; i + 8 <= n; i += 8) {
		uint64_t w8;

		memcpy(&w8, c + i, sizeof(w8));
		if (!w8)
			continue;
		for (int h = 0; h < 8; h += 4) {
			uint32_t w;

			memcpy(&w, c + i + h, sizeof(w));
			if (w == 0xffffffffu && opaque)
				memcpy(d + i + h, &s, sizeof(s));
			else if (w)
				blend_cover4(d + i + h, lanes4(c + i + h), s);
		}
	}
	over_tail(d + i, c + i, n - i, color);
}

#if defined(__x86_64__) || defined(__i386__)
/*
 * Pixels to the right of a vector step fetched with it: a line of text's
 * masks come left to right a few pixels apart, each row of a mask a
 * surface stride from the next, which the CPU's own prefetching does not
 * follow; without it the first touch of each cache line of the surface
 * waits on memory when the surface is not in the cache (the bench's page
 * of text took 1.4 times as long on a core whose cache the surface did
 * not fit). Two cache lines ahead.
 */
#define FETCH_AHEAD 32

/* The eight coverage bytes of w as blend_cover8 takes them: byte i in both halves of lane i. */
__attribute__((target("avx2"))) static inline blend_w16 lanes8(uint64_t w)
{
	const __m256i pick = _mm256_setr_epi8(0, -1, 0, -1, 1, -1, 1, -1, 2, -1, 2, -1, 3, -1, 3,
					      -1, 4, -1, 4, -1, 5, -1, 5, -1, 6, -1, 6, -1, 7, -1,
					      7, -1);

	return (blend_w16)_mm256_shuffle_epi8(_mm256_set1_epi64x((int64_t)w), pick);
}

/*
 * Eight pixels: a zero word skipped, a full one of an opaque s stored; the
 * pixels FETCH_AHEAD on fetched.
 */
__attribute__((target("avx2"))) static inline void over8(uint32_t *d, const uint8_t *c,
							 blend_w8 s, bool opaque)
{
	uint64_t w;
	blend_w8 v;

	__builtin_prefetch(d + FETCH_AHEAD, 1);
	memcpy(&w, c, sizeof(w));
	if (w == UINT64_MAX && opaque) {
		memcpy(d, &s, sizeof(s));
	} else if (w) {
		memcpy(&v, d, sizeof(v));
		v = blend_cover8(v, lanes8(w), s);
		memcpy(d, &v, sizeof(v));
	}
}

/*
 * Pixels [0, n8) of each row by over8; rows of eight (most glyphs of
 * small text) by a loop of their own, free of the columns' steps.
 */
__attribute__((target("avx2"))) static inline void over_eights(uint32_t *d, size_t dp,
							       const uint8_t *c, size_t cp,
							       int32_t n8, int32_t h, blend_w8 s)
{
	bool opaque = s[0] >> 24 == 255;

	if (n8 == 8) {
		for (int32_t y = 0; y < h; y++, d += dp, c += cp)
			over8(d, c, s, opaque);
		return;
	}
	for (int32_t y = 0; y < h; y++, d += dp, c += cp)
		for (int32_t i = 0; i < n8; i += 8)
			over8(d + i, c + i, s, opaque);
}

/*
 * Four pixels at the same place of each row, two rows a step as one
 * eight-pixel vector (a row alone left for the last).
 */
__attribute__((target("avx2"))) static inline void over_fours(uint32_t *d, size_t dp,
							      const uint8_t *c, size_t cp,
							      int32_t h, blend_w8 s)
{
	int32_t y = 0;

	for (; y + 2 <= h; y += 2, d += 2 * dp, c += 2 * cp) {
		uint32_t lo, hi;
		__m128i v0, v1;
		blend_w8 v;

		memcpy(&lo, c, sizeof(lo));
		memcpy(&hi, c + cp, sizeof(hi));
		if (!(lo | hi))
			continue;
		memcpy(&v0, d, sizeof(v0));
		memcpy(&v1, d + dp, sizeof(v1));
		v = (blend_w8)_mm256_inserti128_si256(_mm256_castsi128_si256(v0), v1, 1);
		v = blend_cover8(v, lanes8((uint64_t)hi << 32 | lo), s);
		v0 = _mm256_castsi256_si128((__m256i)v);
		v1 = _mm256_extracti128_si256((__m256i)v, 1);
		memcpy(d, &v0, sizeof(v0));
		memcpy(d + dp, &v1, sizeof(v1));
	}
	if (y < h)
		over_tail(d, c, 4, (uint32_t)s[0]);
}

/*
 * row_over of r's rows: eight a step, then the rows' last four by pairs
 * of rows, the rest one by one.
 */
__attribute__((target("avx2"))) static void over_rows_avx2(const struct rows *r, uint32_t color)
{
	const blend_w8 s = (blend_w8){0} + color;
	int32_t n8 = r->n & ~7, n4 = r->n & ~3;

	over_eights(r->d, r->dp, r->c, r->cp, n8, r->h, s);
	if (n4 > n8)
		over_fours(r->d + n8, r->dp, r->c + n8, r->cp, r->h, s);
	if (r->n > n4)
		for (int32_t y = 0; y < r->h; y++)
			over_tail(r->d + (size_t)y * r->dp + n4, r->c + (size_t)y * r->cp + n4,
				  r->n - n4, color);
	/*
	 * The upper halves of the vector registers cleared on every way out:
	 * GCC 12 left them set on a way past a call to the tail (before it
	 * was inlined), and the SSE code that ran next (cairo's, in bench
	 * text) took 1.8 times as long.
	 */
	_mm256_zeroupper();
}

#define AVX512 "avx512f,avx512bw,avx512vl"

/*
 * Eight pixels of two rows, d and d + dp, at the coverages of lo and hi
 * (eight bytes each) as one sixteen-pixel blend_cover8: the same pixels.
 * Two zero words are skipped, two full ones of an opaque s stored; both
 * rows' pixels FETCH_AHEAD on fetched.
 */
__attribute__((target(AVX512))) static inline void over8x2(uint32_t *d, size_t dp, uint64_t lo,
							   uint64_t hi, blend_z16 s, bool opaque)
{
	/* each pixel's alpha byte into both 16-bit halves of its lane, as blend_cover8 */
	const __m512i alpha = _mm512_broadcast_i32x4(
		_mm_setr_epi8(3, -1, 3, -1, 7, -1, 7, -1, 11, -1, 11, -1, 15, -1, 15, -1));
	__m256i v0, v1;
	blend_z16 c, v, a;
	blend_z32 ia;

	__builtin_prefetch(d + FETCH_AHEAD, 1);
	__builtin_prefetch(d + dp + FETCH_AHEAD, 1);
	if (!(lo | hi))
		return;
	if ((lo & hi) == UINT64_MAX && opaque) {
		memcpy(d, &s, sizeof(v0));
		memcpy(d + dp, &s, sizeof(v0));
		return;
	}
	/* pixel i's coverage in both 16-bit halves of lane i, row d's first */
	a = (blend_z16)_mm512_cvtepu8_epi32(_mm_set_epi64x((int64_t)hi, (int64_t)lo));
	a |= a << 16;
	memcpy(&v0, d, sizeof(v0));
	memcpy(&v1, d + dp, sizeof(v1));
	v = (blend_z16)_mm512_inserti64x4(_mm512_castsi256_si512(v0), v1, 1);
	c = blend_mul16(s, (blend_z32)a);
	ia = 255 - (blend_z32)_mm512_shuffle_epi8((__m512i)c, alpha);
	v = c + blend_mul16(v, ia);
	v0 = _mm512_castsi512_si256((__m512i)v);
	v1 = _mm512_extracti64x4_epi64((__m512i)v, 1);
	memcpy(d, &v0, sizeof(v0));
	memcpy(d + dp, &v1, sizeof(v1));
}

/* over_rows_avx2 with pixels [0, n8) of each pair of rows by over8x2. */
__attribute__((target(AVX512))) static void over_rows_avx512(const struct rows *r, uint32_t color)
{
	const blend_z16 s = (blend_z16){0} + color;
	const blend_w8 s8 = (blend_w8){0} + color;
	bool opaque = color >> 24 == 255;
	int32_t n8 = r->n & ~7, n4 = r->n & ~3, y = 0;
	uint32_t *d = r->d;
	const uint8_t *c = r->c;

	for (; y + 2 <= r->h; y += 2, d += 2 * r->dp, c += 2 * r->cp)
		for (int32_t i = 0; i < n8; i += 8) {
			uint64_t lo, hi;

			memcpy(&lo, c + i, sizeof(lo));
			memcpy(&hi, c + r->cp + i, sizeof(hi));
			over8x2(d + i, r->dp, lo, hi, s, opaque);
		}
	for (int32_t i = 0; y < r->h && i < n8; i += 8)
		over8(d + i, c + i, s8, opaque);
	if (n4 > n8)
		over_fours(r->d + n8, r->dp, r->c + n8, r->cp, r->h, s8);
	if (r->n > n4)
		for (y = 0; y < r->h; y++)
			over_tail(r->d + (size_t)y * r->dp + n4, r->c + (size_t)y * r->cp + n4,
				  r->n - n4, color);
	_mm256_zeroupper();
}

/* Whether r's rows went by over_rows_avx512 or over_rows_avx2: the CPU has AVX-512 or AVX2. */
static bool over_rows8(const struct rows *r, uint32_t color)
{
	if (__builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl")) {
		over_rows_avx512(r, color);
		return true;
	}
	if (!__builtin_cpu_supports("avx2"))
		return false;
	over_rows_avx2(r, color);
	return true;
}
#else
static bool over_rows8(const struct rows *r, uint32_t color)
{
	(void)r, (void)color;
	return false;
}
#endif

/*
 * One row of any other operator: runs of one coverage as spans, four
 * pixels that start no run of four by blend_any_quad at once.
 */
static void row_op(uint32_t *d, const uint8_t *c, int32_t n, uint32_t color, enum raster_blend op)
{
	for (int32_t i = 0, e; i < n; i = e) {
		uint32_t w = 0;

		e = i + 1;
		if (!c[i])
			continue;
		if (i + 4 <= n)
			memcpy(&w, c + i, sizeof(w));
		if (i + 4 <= n && w != c[i] * 0x01010101u) {
			blend_any_quad(d + i, (blend_v4){c[i], c[i + 1], c[i + 2], c[i + 3]}, 4, color,
				       op);
			e = i + 4;
			continue;
		}
		while (e < n && c[e] == c[i])
			e++;
		blend_op_span(d + i, e - i, color, c[i], op);
	}
}

/*
 * r's rows row by row, any operator (out of line: coverage_blend's AVX2
 * way then sets up no frame for it).
 */
static __attribute__((noinline)) void rows_each(const struct rows *r, uint32_t color,
						enum raster_blend op)
{
	uint32_t *d = r->d;
	const uint8_t *c = r->c;

	for (int32_t y = 0; y < r->h; y++, d += r->dp, c += r->cp) {
		if (op == RASTER_BLEND_SRC_OVER)
			row_over(d, c, r->n, color);
		else
			row_op(d, c, r->n, color, op);
	}
}

/* cov drawn onto s's pixels alone (target not looked at), everything checked. */
static void coverage_blend(struct raster_surface *s, const struct raster_mask *cov, int32_t ox,
			   int32_t oy, uint32_t color, enum raster_blend op)
{
	struct raster_rect b = coverage_box(s, cov, ox, oy);
	struct rows r = {NULL, NULL, (size_t)s->stride, (size_t)cov->stride, 0, 0};

	if (raster_rect_empty(b))
		return;
	r.d = s->pixels + (size_t)b.y0 * r.dp + b.x0;
	r.c = cov->a + (size_t)((int64_t)b.y0 - oy) * r.cp + (size_t)((int64_t)b.x0 - ox);
	r.n = b.x1 - b.x0;
	r.h = b.y1 - b.y0;
	if (op != RASTER_BLEND_SRC_OVER || !over_rows8(&r, color))
		rows_each(&r, color, op);
}

struct coverage_args {
	const struct raster_mask *cov;
	int32_t x, y;
};

static int coverage_pass(struct raster_ctx *ctx, struct raster_surface *s,
			 const struct raster_style *st, const void *arg, bool coverage)
{
	const struct coverage_args *a = arg;

	(void)ctx;
	(void)coverage;
	coverage_blend(s, a->cov, a->x, a->y, blend_premultiply(st->color), st->blend);
	return 0;
}

int raster_draw_coverage(struct raster_ctx *ctx, struct raster_surface *s,
			 const struct raster_mask *cov, int32_t x, int32_t y,
			 const struct raster_style *style)
{
	int err = raster_style_check(style);

	if (!err && (!ctx || raster_surface_check(s) || mask_check(cov)))
		err = -EINVAL;
	if (err)
		return err;
	if (s->target) {
		struct coverage_args a = {cov, x, y};
		struct target_draw d = {coverage_pass, &a, style, coverage_box(s, cov, x, y), false,
					NULL};

		return target_draw(ctx, s, &d);
	}
	if (blend_visible(style->color, style->blend))
		coverage_blend(s, cov, x, y, blend_premultiply(style->color), style->blend);
	return 0;
}

int raster_draw_coverages(struct raster_ctx *ctx, struct raster_surface *s,
			  const struct raster_placed_mask *masks, uint32_t n,
			  const struct raster_style *style)
{
	int err = raster_style_check(style);
	uint32_t color;

	if (!err && (!ctx || raster_surface_check(s) || (n && !masks)))
		err = -EINVAL;
	for (uint32_t i = 0; i < n && !err; i++)
		err = mask_check(&masks[i].mask);
	if (err)
		return err;
	if (s->target) {
		for (uint32_t i = 0; i < n && !err; i++)
			err = raster_draw_coverage(ctx, s, &masks[i].mask, masks[i].x, masks[i].y,
						   style);
		return err;
	}
	if (!blend_visible(style->color, style->blend))
		return 0;
	color = blend_premultiply(style->color);
	for (uint32_t i = 0; i < n; i++)
		coverage_blend(s, &masks[i].mask, masks[i].x, masks[i].y, color, style->blend);
	return 0;
}
