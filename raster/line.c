/* SPDX-License-Identifier: MIT */
/*
 * raster_draw_line, raster_draw_lines and raster_draw_lines16: every input checked once, then
 * each line handed to the path its width and style->aa ask for: the aliased
 * hairline (hairline.c), the antialiased one (line_aa.c) or the stroker
 * (stroke.c).
 */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "ctx.h"
#include "hairline.h"
#include "line.h"
#include "line_aa.h"
#include "raster.h"
#include "stroke.h"

static bool point_finite(struct raster_point p)
{
	return isfinite(p.x) && isfinite(p.y);
}

static int check_call(const struct raster_surface *s, const struct raster_style *style)
{
	int ret = raster_surface_check(s);

	return ret ? ret : raster_style_check(style);
}

/* One line of checked input. */
static int draw(struct raster_ctx *ctx, struct raster_surface *s, struct raster_point a,
		struct raster_point b, const struct raster_style *style)
{
	if (style->line_width > 1) {
		struct raster_point pts[2] = {a, b};

		return ctx ? stroke_polyline(ctx, s, pts, 2, false, style) : -EINVAL;
	}
	if (style->aa != RASTER_AA_NONE)
		return line_draw_aa(ctx, s, a, b, style, NULL);
	hairline_draw(s, a, b, style->color, style->blend);
	return 0;
}

int line_draw(struct raster_ctx *ctx, struct raster_surface *s, struct raster_point a,
	      struct raster_point b, const struct raster_style *style)
{
	int ret = check_call(s, style);

	if (ret)
		return ret;
	if (!point_finite(a) || !point_finite(b))
		return -EINVAL;
	return draw(ctx, s, a, b, style);
}

int line_draw_many(struct raster_ctx *ctx, struct raster_surface *s,
		   const struct raster_point *ends, size_t count, const struct raster_style *style)
{
	int ret = check_call(s, style);

	if (ret)
		return ret;
	for (size_t i = 0; i < 2 * count; i++)
		if (!point_finite(ends[i]))
			return -EINVAL;
	if (style->line_width > 1 || style->aa != RASTER_AA_NONE) {
		for (size_t i = 0; i < count && !ret; i++)
			ret = draw(ctx, s, ends[2 * i], ends[2 * i + 1], style);
		return ret;
	}
	hairline_draw_lines(s, ends, count, style->color, style->blend);
	return 0;
}

struct raster_point *line_widen16(struct raster_ctx *ctx, const struct raster_point16 *ends,
				  size_t count, int *err)
{
	struct raster_point *p;

	*err = -EINVAL;
	if (!ctx)
		return NULL;
	*err = -E2BIG;
	if (count > SIZE_MAX / (2 * sizeof(*p)))
		return NULL;
	*err = raster_buf_reserve(&ctx->ends16, 2 * count * sizeof(*p) + 1);
	if (*err)
		return NULL;
	p = ctx->ends16.data;
	for (size_t i = 0; i < 2 * count; i++)
		p[i] = (struct raster_point){ends[i].x, ends[i].y};
	return p;
}

int line_draw_many16(struct raster_ctx *ctx, struct raster_surface *s,
		     const struct raster_point16 *ends, size_t count,
		     const struct raster_style *style)
{
	int ret = check_call(s, style);
	const struct raster_point *p;

	if (ret)
		return ret;
	if (count && !ends)
		return -EINVAL;
	if (style->line_width <= 1 && style->aa == RASTER_AA_NONE) {
		hairline_draw_lines16(s, ends, count, style->color, style->blend);
		return 0;
	}
	p = line_widen16(ctx, ends, count, &ret);
	return p ? line_draw_many(ctx, s, p, count, style) : ret;
}
