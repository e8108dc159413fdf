/* SPDX-License-Identifier: MIT */
/*
 * raster_draw_line and raster_draw_lines: every input checked once, then
 * each line handed to the path its width and style->aa ask for: the aliased
 * hairline (hairline.c), the antialiased one (line_aa.c) or the stroker
 * (stroke.c).
 */
#include <errno.h>
#include <math.h>
#include <stddef.h>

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
		return line_draw_aa(ctx, s, a, b, style);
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
