/* SPDX-License-Identifier: MIT */
/*
 * Internal entry points of the line code, shared by raster_draw_line and
 * raster_stroke_polyline. Arguments are already validated: finite points, a
 * checked surface, a checked style.
 */
#ifndef RASTER_LINE_H
#define RASTER_LINE_H

#include "raster.h"

/* The aliased hairline defined above raster_draw_line, in colour argb. */
void line_draw_aliased(struct raster_surface *s, struct raster_point a,
		       struct raster_point b, uint32_t argb);

/* The antialiased 1-px hairline: exact coverage of its 1 x length rectangle. */
int line_draw_aa(struct raster_ctx *ctx, struct raster_surface *s,
		 struct raster_point a, struct raster_point b,
		 const struct raster_style *style);

/* 0 when style's enums and numbers are usable, else -EINVAL. */
int line_check_style(const struct raster_style *style);

#endif
