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
#include <math.h>

#include "fill.h"
#include "line_aa.h"
#include "line_cut.h"

/*
 * With the larger of |dx|, |dy| in (2^-400, 2^400), dx^2 + dy^2 neither
 * overflows nor underflows (a smaller square lost to underflow is below
 * 2^-222 of the sum), so one sqrt gives the length within an ulp, as
 * line_direction's hypot does, far below the 1/256 px the corners are
 * rounded to. Other differences (or an overflowing one) take
 * line_direction.
 */
#define DIRECT_MAX 0x1p400
#define DIRECT_MIN 0x1p-400

/* Half the unit normal of a -> b; false when a and b are equal. */
static bool half_normal(struct raster_point a, struct raster_point b, struct raster_point *n)
{
	double dx = b.x - a.x, dy = b.y - a.y;
	double m = fmax(fabs(dx), fabs(dy));
	struct raster_point d;

	if (m < DIRECT_MAX && m > DIRECT_MIN) {
		double len = sqrt(dx * dx + dy * dy);

		d = (struct raster_point){dx / len, dy / len};
	} else if (!line_direction(a, b, &d)) {
		return false;
	}
	*n = (struct raster_point){-d.y / 2, d.x / 2};
	return true;
}

/* p inside [-2, x1] x [-2, y1]: line_cut leaves such an end as it is. */
static bool in_grown(struct raster_point p, double x1, double y1)
{
	return p.x >= -2 && p.x <= x1 && p.y >= -2 && p.y <= y1;
}

int line_draw_aa(struct raster_ctx *ctx, struct raster_surface *s, struct raster_point a,
		 struct raster_point b, const struct raster_style *style,
		 const struct target_frags *f)
{
	struct raster_rect c = raster_surface_box(s);
	struct raster_style fill = *style;
	double x1 = s->width + 2, y1 = s->height + 2;
	struct raster_point n;

	if (c.x0 >= c.x1 || c.y0 >= c.y1 || !half_normal(a, b, &n))
		return 0;
	if (!(in_grown(a, x1, y1) && in_grown(b, x1, y1)) && !line_cut(&a, &b, -2, -2, x1, y1))
		return 0;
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
