/* SPDX-License-Identifier: MIT */
/*
 * raster_draw_coverage: a solid colour blended at the coverage an A8 mask
 * gives, the glyph blit of cached text. Each pixel is blended as the
 * polygon fill blends a pixel of that exact coverage (blend_op_pixel,
 * blend_cover4 for SRC_OVER), so the two agree bit for bit. Through a
 * target the mask is captured as any draw is (target.c).
 */
#include <errno.h>
#include <string.h>

#include "blend.h"
#include "fill.h"
#include "target.h"

/* Where cov lands on s: [x0, x1) x [y0, y1) within clip ∩ surface, cov's pixel (0, 0) at (ox, oy). */
static struct raster_rect coverage_box(const struct raster_surface *s,
				       const struct raster_mask *cov, int32_t ox, int32_t oy)
{
	struct raster_rect all = surface_box(s);
	int64_t x1 = (int64_t)ox + cov->width, y1 = (int64_t)oy + cov->height;

	return raster_rect_intersect(all, (struct raster_rect){ox, oy,
							       x1 < all.x1 ? (int32_t)x1 : all.x1,
							       y1 < all.y1 ? (int32_t)y1 : all.y1});
}

/* One row of SRC_OVER: zero words skipped, four pixels a step. */
static void row_over(uint32_t *d, const uint8_t *c, int32_t n, uint32_t color)
{
	blend_v4 s = (blend_v4){0} + color;
	int32_t i = 0;

	while (i + 4 <= n) {
		uint64_t w8;
		uint32_t w4;

		if (i + 8 <= n) {
			memcpy(&w8, c + i, sizeof(w8));
			if (!w8) {
				i += 8;
				continue;
			}
		}
		memcpy(&w4, c + i, sizeof(w4));
		if (w4) {
			blend_v4 a = {c[i], c[i + 1], c[i + 2], c[i + 3]};

			blend_cover4(d + i, a | a << 16, s);
		}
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
