/* SPDX-License-Identifier: MIT */
/*
 * Wide lines and polylines: the stroke is the union of simple pieces, one
 * quadrilateral per segment, one per join (bevel triangle, miter quad or
 * disc), one per round cap (disc), square caps lengthening their segment.
 * All pieces are wound the same way and filled in one raster_fill_polygon
 * call with the nonzero rule, so overlaps count once and the result is the
 * exact outline's coverage.
 *
 * Far-away geometry: every piece lies within reach = w/2 max(miter limit,
 * sqrt 2) of its vertex or segment, so segments are first cut to the clip
 * box grown by reach + 2 px (the guard box), and joins and caps at vertices
 * outside it are left out: nothing of them could reach the clip. Inside
 * the clip the cut segment's quad equals the whole segment's (a covered
 * point's foot on the segment lies within w/2 of the clip, so in the guard
 * box). Segment directions come from the original points, the positions
 * from the cut ones, so no coordinate beyond the guard box is ever offset.
 * (Widths beyond 2^29 px cap the guard box at 2^30 px; such strokes cover
 * the surface wherever they pass, so far joins may then be dropped.)
 */
#include <errno.h>
#include <math.h>

#include "ctx.h"
#include "fill.h"
#include "line.h"
#include "raster.h"

/* Coverage error allowed to a disc's polygon, in px (< 1/255 per pixel). */
#define DISC_TOLERANCE (1.0 / 512)
#define DISC_MAX_SIDES 65536

struct box {
	double x0, y0, x1, y1;
};

/* The outline being built in ctx->outline (points) and ctx->contours (counts). */
struct outline {
	struct raster_ctx *ctx;
	uint32_t npts, ncont;
};

/* What the pieces need to know about the stroke. */
struct pen {
	double hw;		/* half width */
	double limit2;		/* miter limit squared, at least 1 */
	enum raster_cap cap;
	enum raster_join join;
	struct box guard;
};

/* A segment cut to the guard box: a -> b along the unit direction d. */
struct piece {
	struct raster_point a, b, d;
	bool a_cut, b_cut, visible;
};

static struct raster_point pt(double x, double y)
{
	return (struct raster_point){ x, y };
}

static struct raster_point along(struct raster_point p, struct raster_point v, double k)
{
	return pt(p.x + k * v.x, p.y + k * v.y);
}

static bool in_box(struct raster_point p, const struct box *b)
{
	return p.x >= b->x0 && p.x <= b->x1 && p.y >= b->y0 && p.y <= b->y1;
}

/* Room for a contour of n points at the end of the outline; NULL when out of memory. */
static struct raster_point *contour_add(struct outline *o, uint32_t n)
{
	struct raster_ctx *ctx = o->ctx;
	size_t npts = (size_t)o->npts + n;

	if (npts > UINT32_MAX / 2 ||
	    raster_buf_reserve(&ctx->outline, npts * sizeof(struct raster_point)) ||
	    raster_buf_reserve(&ctx->contours, ((size_t)o->ncont + 1) * sizeof(uint32_t)))
		return NULL;
	struct raster_point *p = (struct raster_point *)ctx->outline.data + o->npts;

	((uint32_t *)ctx->contours.data)[o->ncont++] = n;
	o->npts = (uint32_t)npts;
	return p;
}

static int emit(struct outline *o, const struct raster_point *src, uint32_t n)
{
	struct raster_point *p = contour_add(o, n);

	if (!p)
		return -ENOMEM;
	for (uint32_t i = 0; i < n; i++)
		p[i] = src[i];
	return 0;
}

/*
 * Sides of a disc's inscribed polygon whose sagitta r (1 - cos(pi / n)) is
 * within DISC_TOLERANCE, capped for absurd radii.
 */
static uint32_t disc_sides(double r)
{
	if (r <= DISC_TOLERANCE * 2)
		return 8;
	double n = ceil(M_PI / acos(1 - DISC_TOLERANCE / r));

	return n < 8 ? 8 : n > DISC_MAX_SIDES ? DISC_MAX_SIDES : (uint32_t)n;
}

static int emit_disc(struct outline *o, struct raster_point c, double r)
{
	uint32_t n = disc_sides(r);
	struct raster_point *p = contour_add(o, n);

	if (!p)
		return -ENOMEM;
	for (uint32_t i = 0; i < n; i++) {
		double t = 2 * M_PI * i / n;

		p[i] = pt(c.x + r * cos(t), c.y + r * sin(t));
	}
	return 0;
}

/* The segment's rectangle, square caps lengthening the uncut ends. */
static int emit_segment(struct outline *o, const struct pen *pen, const struct piece *s,
			bool cap_a, bool cap_b)
{
	struct raster_point n = pt(-s->d.y, s->d.x), a = s->a, b = s->b;
	double hw = pen->hw;

	if (pen->cap == RASTER_CAP_SQUARE && cap_a && !s->a_cut)
		a = along(a, s->d, -hw);
	if (pen->cap == RASTER_CAP_SQUARE && cap_b && !s->b_cut)
		b = along(b, s->d, hw);
	struct raster_point q[4] = {
		along(a, n, hw), along(b, n, hw), along(b, n, -hw), along(a, n, -hw),
	};
	return emit(o, q, 4);
}

/*
 * The join at p from direction d0 to d1, on the outer side. The miter's
 * length over the width is 1 / sin(theta / 2) = 1 / sqrt((1 + d0.d1) / 2)
 * for the angle theta between the segments, so it stays within the limit
 * when (1 + d0.d1) limit^2 >= 2; otherwise it falls back to a bevel.
 */
static int emit_join(struct outline *o, const struct pen *pen, struct raster_point p,
		     struct raster_point d0, struct raster_point d1)
{
	double cross = d0.x * d1.y - d0.y * d1.x, dot = d0.x * d1.x + d0.y * d1.y;
	double side = cross > 0 ? -pen->hw : pen->hw;
	struct raster_point o0 = pt(-d0.y, d0.x), o1 = pt(-d1.y, d1.x);

	if (pen->join == RASTER_JOIN_ROUND)
		return emit_disc(o, p, pen->hw);
	if (cross == 0 && dot > 0)
		return 0;
	struct raster_point q[4] = { p, along(p, o0, side), p, along(p, o1, side) };

	if (pen->join == RASTER_JOIN_MITER && (1 + dot) * pen->limit2 >= 2) {
		struct raster_point m = pt(o0.x + o1.x, o0.y + o1.y);

		q[2] = along(p, m, side / (1 + dot));
		return emit(o, q, 4);
	}
	q[2] = q[3];
	return emit(o, q, 3);
}

static int emit_cap(struct outline *o, const struct pen *pen, struct raster_point p)
{
	if (pen->cap != RASTER_CAP_ROUND || !in_box(p, &pen->guard))
		return 0;
	return emit_disc(o, p, pen->hw);
}

/* A zero-length subpath: a dot for round and square caps, nothing for butt. */
static int emit_dot(struct outline *o, const struct pen *pen, struct raster_point p)
{
	double h = pen->hw;
	struct raster_point q[4] = {
		pt(p.x - h, p.y - h), pt(p.x + h, p.y - h), pt(p.x + h, p.y + h), pt(p.x - h, p.y + h),
	};

	if (!in_box(p, &pen->guard) || pen->cap == RASTER_CAP_BUTT)
		return 0;
	if (pen->cap == RASTER_CAP_ROUND)
		return emit_disc(o, p, h);
	return emit(o, q, 4);
}

/* Cut a -> b to the guard box; s->visible says whether anything is left. */
static void cut(const struct pen *pen, struct raster_point a, struct raster_point b,
		struct piece *s)
{
	s->a = a;
	s->b = b;
	s->a_cut = !in_box(a, &pen->guard);
	s->b_cut = !in_box(b, &pen->guard);
	s->visible = true;
	if (s->a_cut || s->b_cut)
		s->visible = line_cut(&s->a, &s->b, pen->guard.x0, pen->guard.y0,
				      pen->guard.x1, pen->guard.y1);
}

/* Flip every contour to positive signed area so that nonzero gives the union. */
static void orient(struct outline *o)
{
	struct raster_point *p = o->ctx->outline.data;
	const uint32_t *counts = o->ctx->contours.data;

	for (uint32_t c = 0; c < o->ncont; p += counts[c++]) {
		uint32_t n = counts[c];
		double area = 0;

		for (uint32_t i = 0, j = n - 1; i < n; j = i++)
			area += (p[j].x - p[i].x) * (p[j].y + p[i].y);
		for (uint32_t i = 0; area < 0 && i < n / 2; i++) {
			struct raster_point t = p[i];

			p[i] = p[n - 1 - i];
			p[n - 1 - i] = t;
		}
	}
}

/* Pieces of segment k of the path of n distinct points, and the join at its start. */
static int emit_step(struct outline *o, const struct pen *pen, const struct raster_point *v,
		     uint32_t n, bool closed, uint32_t k, struct raster_point *prev_d)
{
	struct piece s;
	uint32_t next = k + 1 == n ? 0 : k + 1;
	bool first = k == 0 && !closed, last = next == n - 1 && !closed;
	int err;

	if (!line_direction(v[k], v[next], &s.d))
		return 0;
	cut(pen, v[k], v[next], &s);
	if ((k > 0 || closed) && in_box(v[k], &pen->guard)) {
		err = emit_join(o, pen, v[k], *prev_d, s.d);
		if (err)
			return err;
	}
	*prev_d = s.d;
	if (!s.visible)
		return 0;
	return emit_segment(o, pen, &s, first, last);
}

static int build(struct outline *o, const struct pen *pen, const struct raster_point *v,
		 uint32_t n, bool closed)
{
	uint32_t nseg = closed ? n : n - 1;
	struct raster_point d = { 0, 0 };
	int err = 0;

	if (n == 1)
		return emit_dot(o, pen, v[0]);
	if (closed && !line_direction(v[n - 1], v[0], &d))
		return 0;
	for (uint32_t k = 0; k < nseg && !err; k++)
		err = emit_step(o, pen, v, n, closed, k, &d);
	if (!err && !closed)
		err = emit_cap(o, pen, v[0]);
	if (!err && !closed)
		err = emit_cap(o, pen, v[n - 1]);
	return err;
}

/* Copy pts without consecutive repeats (nor a closing repeat) into ctx->path. */
static int distinct(struct raster_ctx *ctx, const struct raster_point *pts, uint32_t count,
		    bool closed, uint32_t *n)
{
	if (raster_buf_reserve(&ctx->path, (size_t)count * sizeof(*pts)))
		return -ENOMEM;
	struct raster_point *v = ctx->path.data;
	uint32_t m = 0;

	for (uint32_t i = 0; i < count; i++) {
		if (m == 0 || pts[i].x != v[m - 1].x || pts[i].y != v[m - 1].y)
			v[m++] = pts[i];
	}
	if (closed && m > 1 && v[m - 1].x == v[0].x && v[m - 1].y == v[0].y)
		m--;
	*n = m;
	return 0;
}

static struct pen pen_make(const struct raster_surface *s, const struct raster_style *style,
			   double width)
{
	struct raster_rect c = surface_box(s);
	double limit = style->miter_limit > 1 ? style->miter_limit : 1;
	double reach = fmin(width / 2 * (limit > M_SQRT2 ? limit : M_SQRT2) + 2, 0x1p30);

	return (struct pen){
		.hw = width / 2,
		.limit2 = limit * limit,
		.cap = style->cap,
		.join = style->join,
		.guard = { c.x0 - reach, c.y0 - reach, c.x1 + reach, c.y1 + reach },
	};
}

/* The stroke of width w as one nonzero polygon fill. */
static int stroke(struct raster_ctx *ctx, struct raster_surface *s, const struct raster_point *pts,
		  uint32_t count, bool closed, const struct raster_style *style, double width)
{
	struct pen pen = pen_make(s, style, width);
	struct outline o = { .ctx = ctx };
	struct raster_style fill = *style;
	uint32_t n;
	int err = distinct(ctx, pts, count, closed, &n);

	if (err || n == 0)
		return err;
	err = build(&o, &pen, ctx->path.data, n, closed && n > 1);
	if (err || o.ncont == 0)
		return err;
	orient(&o);
	fill.rule = RASTER_FILL_NONZERO;
	return raster_fill_polygon(ctx, s, ctx->outline.data, ctx->contours.data, o.ncont, &fill);
}

static int check_call(struct raster_ctx *ctx, const struct raster_surface *s,
		      const struct raster_point *pts, uint32_t count,
		      const struct raster_style *style)
{
	int err = raster_surface_check(s);

	if (err)
		return err;
	if (!ctx || !style || (count && !pts))
		return -EINVAL;
	err = line_check_style(style);
	for (uint32_t i = 0; i < count && !err; i++) {
		if (!isfinite(pts[i].x) || !isfinite(pts[i].y))
			err = -EINVAL;
	}
	return err;
}

int raster_stroke_polyline(struct raster_ctx *ctx, struct raster_surface *s,
			   const struct raster_point *pts, uint32_t count,
			   bool closed, const struct raster_style *style)
{
	int err = check_call(ctx, s, pts, count, style);

	if (err || count == 0)
		return err;
	if (style->line_width > 1)
		return stroke(ctx, s, pts, count, closed, style, style->line_width);
	if (style->aa != RASTER_AA_NONE)
		return stroke(ctx, s, pts, count, closed, style, 1);
	for (uint32_t i = 0; i + 1 < count; i++)
		line_draw_aliased(s, pts[i], pts[i + 1], style->color);
	if (closed && count > 2)
		line_draw_aliased(s, pts[count - 1], pts[0], style->color);
	return 0;
}
