/* SPDX-License-Identifier: MIT */
/*
 * raster_draw_coverage: a solid colour blended at the coverage an A8 mask
 * gives, the glyph blit of cached text. Each pixel is blended as the
 * polygon fill blends a pixel of that exact coverage (blend_op_pixel,
 * blend_cover4 for SRC_OVER), so the two agree bit for bit. Through a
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
static struct raster_rect coverage_box(const struct raster_surface *s,
				       const struct raster_mask *cov, int32_t ox, int32_t oy)
{
	struct raster_rect all = raster_surface_box(s);
	int64_t x1 = (int64_t)ox + cov->width, y1 = (int64_t)oy + cov->height;

	return raster_rect_intersect(all, (struct raster_rect){ox, oy,
							       x1 < all.x1 ? (int32_t)x1 : all.x1,
							       y1 < all.y1 ? (int32_t)y1 : all.y1});
}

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
	if (i + 4 <= n) {
		uint32_t w;

		memcpy(&w, c + i, sizeof(w));
		if (w)
			blend_cover4(d + i, lanes4(c + i), s);
		i += 4;
	}
	for (; i < n; i++)
		if (c[i])
			blend_pixel(d + i, blend_cover(color, c[i]));
}

/* One row of any other operator, runs of one coverage as spans. */
static void row_op(uint32_t *d, const uint8_t *c, int32_t n, uint32_t color, enum raster_blend op)
{
	for (int32_t i = 0, e; i < n; i = e) {
		e = i + 1;
		if (!c[i])
			continue;
		while (e < n && c[e] == c[i])
			e++;
		blend_op_span(d + i, e - i, color, c[i], op);
	}
}

/* cov drawn onto s's pixels alone (target not looked at), everything checked. */
static void coverage_blend(struct raster_surface *s, const struct raster_mask *cov, int32_t ox,
			   int32_t oy, uint32_t color, enum raster_blend op)
{
	struct raster_rect b = coverage_box(s, cov, ox, oy);

	for (int32_t y = b.y0; y < b.y1; y++) {
		uint32_t *d = s->pixels + (size_t)y * (size_t)s->stride + b.x0;
		const uint8_t *c = cov->a + (size_t)(y - oy) * (size_t)cov->stride +
				   (size_t)((int64_t)b.x0 - ox);

		if (op == RASTER_BLEND_SRC_OVER)
			row_over(d, c, b.x1 - b.x0, color);
		else
			row_op(d, c, b.x1 - b.x0, color, op);
	}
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
