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
 * on the clip. A segment whose rectangle lies beyond a side of the clip
 * (as most do in a stripe of a frame) is dropped before its normal is
 * taken; an exact rectangle, a convex ring, goes to the convex fill at
 * once where it lies inside the clip, else clipped straight to the exact
 * fill (quad_exact).
 */
#include <math.h>

#include "blend.h"
#include "fill.h"
#include "fill_exact_convex.h"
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
	double m = fabs(dx) > fabs(dy) ? fabs(dx) : fabs(dy);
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

/*
 * The least of |dx|, |dy| for which a segment's quad stays convex once
 * its corners are snapped to the exact fill's cells: each corner moves by
 * at most half a cell on each axis, each side by at most 2^-CELL_SHIFT
 * sqrt 2 px, and a corner of the 1 x length rectangle turns over only
 * when those moves times 1 + length reach its cross product, length:
 * never from length 1/16 on (by a factor of about 40).
 */
#define CONVEX_MIN 0x1p-4

/*
 * The exact fill of the quad q of a -> b: polygon_fill_frags's fill of
 * it, the same pixels, without the checks that line_draw_aa's input has
 * passed. Inside box, without the convex test that the quad passes
 * (CONVEX_MIN): straight from its ring to the convex fill; across box's
 * sides, clipped as polygon_fill_frags clips it, to the exact fill. 1,
 * nothing drawn, where it does not serve (and without ctx, which
 * polygon_fill_frags refuses).
 */
static int quad_exact(struct raster_ctx *ctx, struct raster_surface *s,
		      const struct raster_point q[4], struct raster_point a, struct raster_point b,
		      const struct raster_style *style, const struct target_frags *f)
{
	struct raster_rect box = raster_surface_box(s);
	struct paint p = {
		.s = s, .color = blend_premultiply(style->color), .op = style->blend, .frags = f,
	};
	struct raster_point lo = q[0], hi = q[0];
	uint32_t four = 4;
	bool inside;
	struct rings r;
	int err;

	if (!ctx || style->aa != RASTER_AA_EXACT || style->method == RASTER_METHOD_TESSELLATE ||
	    (fabs(b.x - a.x) < CONVEX_MIN && fabs(b.y - a.y) < CONVEX_MIN))
		return 1;
	for (int i = 1; i < 4; i++) {
		lo.x = q[i].x < lo.x ? q[i].x : lo.x;
		lo.y = q[i].y < lo.y ? q[i].y : lo.y;
		hi.x = q[i].x > hi.x ? q[i].x : hi.x;
		hi.y = q[i].y > hi.y ? q[i].y : hi.y;
	}
	/* polygon_fill_frags's tests of its points, on the quad's */
	inside = lo.x >= box.x0 && hi.x <= box.x1 && lo.y >= box.y0 && hi.y <= box.y1;
	if (hi.x <= box.x0 || lo.x >= box.x1 || hi.y <= box.y0 || lo.y >= box.y1 ||
	    (!f && !blend_visible(style->color, style->blend)))
		return 0;
	err = clip_rings_fixed(ctx, q, &four, 1, box, inside, CELL_SHIFT, &r);
	if (err || !r.ncontours)
		return err;
	if (!inside)
		return fill_exact(ctx, &r, &p);
	if (raster_buf_reserve(&ctx->edges, fill_exact_convex_bytes(r.npts)))
		return raster_mem_error(&ctx->mem);
	return fill_exact_convex(ctx, &r, &p) ? 0 : 1;
}

/*
 * Whether the rectangle of a -> b lies on or beyond a side of box, with
 * room to spare: its corners lie within 1/2 px of the segment (and of its
 * cut, within 1/512 px of it), so that polygon_fill_frags, which draws
 * nothing of a ring whose points all do, would draw nothing of it.
 */
static bool beyond(struct raster_point a, struct raster_point b, struct raster_rect box)
{
	return (a.y > b.y ? a.y : b.y) + 1 <= box.y0 || (a.y < b.y ? a.y : b.y) - 1 >= box.y1 ||
	       (a.x > b.x ? a.x : b.x) + 1 <= box.x0 || (a.x < b.x ? a.x : b.x) - 1 >= box.x1;
}

/* p inside [-2, x1] x [-2, y1]: line_cut leaves such an end as it is. */
static bool in_grown(struct raster_point p, double x1, double y1)
{
	return p.x >= -2 && p.x <= x1 && p.y >= -2 && p.y <= y1;
}

/*
 * line_draw_aa of a line not dropped at once. Not inlined: a line dropped
 * at once then saves none of the registers that this needs.
 */
__attribute__((noinline)) static int line_draw_aa_near(struct raster_ctx *ctx,
							struct raster_surface *s,
							struct raster_point a, struct raster_point b,
							const struct raster_style *style,
							const struct target_frags *f)
{
	double x1 = s->width + 2, y1 = s->height + 2;
	struct raster_point n;

	if (!half_normal(a, b, &n))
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
	int err = quad_exact(ctx, s, q, a, b, style, f);
	struct raster_style fill = *style;

	if (err <= 0)
		return err;
	fill.rule = RASTER_FILL_NONZERO;
	return polygon_fill_frags(ctx, s, q, &count, 1, &fill, f);
}

int line_draw_aa(struct raster_ctx *ctx, struct raster_surface *s, struct raster_point a,
		 struct raster_point b, const struct raster_style *style,
		 const struct target_frags *f)
{
	struct raster_rect c = raster_surface_box(s);

	if (c.x0 >= c.x1 || c.y0 >= c.y1 || (ctx && beyond(a, b, c)))
		return 0;
	return line_draw_aa_near(ctx, s, a, b, style, f);
}
