/* SPDX-License-Identifier: MIT */
/* The drawing style: its default, its validation and how far a stroke reaches. */
#include <math.h>

#include "fill.h"

struct raster_style raster_style_default(void)
{
	return (struct raster_style){
		.color = 0xffffffffu,
		.aa = RASTER_AA_EXACT,
		.rule = RASTER_FILL_NONZERO,
		.line_width = 0.0,
		.cap = RASTER_CAP_BUTT,
		.join = RASTER_JOIN_MITER,
		.miter_limit = 4.0,
		.seed = 0,
		.method = RASTER_METHOD_SCANLINE,
		.blend = RASTER_BLEND_SRC_OVER,
	};
}

int raster_style_check(const struct raster_style *style)
{
	return style_check(style);
}

double raster_style_half_width(const struct raster_style *style)
{
	return style->line_width > 1 ? style->line_width / 2 : 0.5;
}

double raster_style_reach(const struct raster_style *style)
{
	double k = style->join == RASTER_JOIN_MITER && style->miter_limit > M_SQRT2
			   ? style->miter_limit
			   : M_SQRT2;

	return raster_style_half_width(style) * k + 1;
}
