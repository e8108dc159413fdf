/* SPDX-License-Identifier: MIT */
/*
 * The antialiased hairline: the segment's 1 px wide rectangle (butt ends)
 * filled with the style's coverage mode, so with RASTER_AA_EXACT every
 * pixel gets exactly the area of the rectangle inside it and the total
 * coverage equals the length. The segment is first cut to the surface
 * grown by 2 px, so a far endpoint is never offset (a point of the
 * rectangle on the surface has its foot on the segment within 1/2 px of
 * the surface, inside the grown box) and the cut ends lie off the surface.
 * The surface rather than the clip, so that the outline does not depend
 * on the clip.
 */
#include "fill.h"
#include "line_aa.h"
#include "line_cut.h"

int line_draw_aa(struct raster_ctx *ctx, struct raster_surface *s, struct raster_point a,
		 struct raster_point b, const struct raster_style *style,
		 const struct target_frags *f)
{
	struct raster_rect c = raster_surface_box(s);
	struct raster_style fill = *style;
	struct raster_point d;

	if (c.x0 >= c.x1 || c.y0 >= c.y1 || !line_direction(a, b, &d))
		return 0;
	if (!line_cut(&a, &b, -2, -2, s->width + 2, s->height + 2))
		return 0;
	struct raster_point n = {-d.y / 2, d.x / 2};
	struct raster_point q[4] = {
		{a.x + n.x, a.y + n.y},
		{b.x + n.x, b.y + n.y},
		{b.x - n.x, b.y - n.y},
		{a.x - n.x, a.y - n.y},
	};
	uint32_t count = 4;

	fill.rule = RASTER_FILL_NONZERO;
	return polygon_fill_frags(ctx, s, q, &count, 1, &fill, f);
}
