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
void line_draw_aliased(struct raster_surface *s, struct raster_point a, struct raster_point b,
		       uint32_t argb);

/* The antialiased 1-px hairline: exact coverage of its 1 x length rectangle. */
int line_draw_aa(struct raster_ctx *ctx, struct raster_surface *s, struct raster_point a,
		 struct raster_point b, const struct raster_style *style);

/*
 * Cut a -> b to the box [x0, x1] x [y0, y1] (a box near the surface, within
 * +-2^31 px): false when nothing of it lies inside; the ends inside are
 * left as they are. Exact to 1/512 px whatever the endpoints (line_cut.c).
 */
bool line_cut(struct raster_point *a, struct raster_point *b, double x0, double y0, double x1,
	      double y1);

/*
 * Unit direction of a -> b without overflow for any finite points; false
 * when they are equal (or too close for a direction).
 */
bool line_direction(struct raster_point a, struct raster_point b, struct raster_point *d);

#endif
