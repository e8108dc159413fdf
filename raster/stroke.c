/* SPDX-License-Identifier: MIT */
/*
 * Wide lines and polylines as outlines filled by raster_fill_polygon with
 * the nonzero rule. A polyline becomes one closed contour per run: the
 * left offset line forward, the end cap, the right offset line backward,
 * the start cap (a closed polyline: the left loop and the reversed right
 * loop). Outer joins are miters (bevels past the miter limit), bevels or
 * arcs; an inner join is the crossing of the two offset lines, so the
 * contour is the outline itself with winding number 1. When that crossing
 * lies beyond what is left of either segment (very sharp turns) the inner
 * side runs through the vertex instead, and where the stroke overlaps
 * itself the winding number is 2: still inside under nonzero, and the
 * exact fill resolves the pixels where such regions meet. A run with a
 * segment shorter than the width could wind a loop backwards; it is drawn
 * as a union of positively wound pieces instead (rectangles, join wedges,
 * half discs).
 *
 * Far-away geometry: everything drawn for a vertex or segment lies within
 * reach = w/2 max(miter limit, sqrt 2) of it, so segments are first cut to
 * the surface grown by reach + 2 px (the guard box; not the clip, so that
 * the outline does not depend on the clip): a vertex outside it
 * ends a run with an invisible butt end, and nothing of its join or cap
 * could reach the surface. On the surface the cut segment's outline equals
 * the whole segment's (a covered point's foot on the segment lies within
 * w/2 of the surface, so inside the guard box). Directions come from the
 * original points, positions from the cut ones, so no coordinate beyond
 * the guard box is ever offset. (Widths beyond 2^29 px cap the guard box
 * at 2^30 px; such strokes cover the surface wherever they pass.)
 *
 * Arcs (round joins and caps, the round dot) are flattened to within
 * 1/512 px only inside the view box, the surface grown by 2 px (again not
 * the clip), and clamped onto its border elsewhere (arc.c): a round join
 * of a stroke 10^7 px wide costs a few points, not a whole circle's.
 */
#include <errno.h>
#include <math.h>

#include "arc.h"
#include "ctx.h"
#include "fill.h"
#include "hairline.h"
#include "line_cut.h"
#include "raster.h"
#include "stroke.h"

/* Wider strokes are drawn this wide: on any surface they cover all the same pixels near their path.
 */
#define MAX_HALF_WIDTH 0x1p40

struct box {
	double x0, y0, x1, y1;
};

/*
 * The outline being built: points in ctx->outline, counts in
 * ctx->contours; start is the first point of the open contour. err is
 * sticky: the first -ENOMEM or -E2BIG stops all output.
 */
struct outline {
	struct raster_ctx *ctx;
	uint32_t npts, ncont, start;
	int err;
};

/* What the outline needs to know about the stroke. */
struct pen {
	double hw;     /* half width */
	double limit2; /* miter limit squared, at least 1 */
	double sides;  /* of a whole circle of radius hw, arc_sides */
	enum raster_cap cap;
	enum raster_join join;
	struct box guard;
	struct arc_view view;
};

/* A vertex of a run: its point, the direction and length of the segment leaving it. */
struct node {
	struct raster_point p, d;
	double len;
};

/* A run: n nodes, n - 1 segments when open, n when closed. */
struct run {
	const struct node *v;
	uint32_t n;
	bool closed, cap_a, cap_b;
	enum raster_cap cap;
};

/* A segment cut to the guard box. */
struct piece {
	struct raster_point a, b;
	bool a_cut, b_cut, visible;
};

static struct raster_point pt(double x, double y)
{
	return (struct raster_point){x, y};
}

static struct raster_point along(struct raster_point p, struct raster_point v, double k)
{
	return pt(p.x + k * v.x, p.y + k * v.y);
}

static struct raster_point left(struct raster_point d)
{
	return pt(-d.y, d.x);
}

static struct raster_point neg(struct raster_point d)
{
	return pt(-d.x, -d.y);
}

static bool in_box(struct raster_point p, const struct box *b)
{
	return p.x >= b->x0 && p.x <= b->x1 && p.y >= b->y0 && p.y <= b->y1;
}

static void put(struct outline *o, struct raster_point p)
{
	size_t bytes = ((size_t)o->npts + 1) * sizeof(p);

	if (o->err)
		return;
	if (o->npts >= UINT32_MAX / 2) {
		o->err = -ENOMEM;
		return;
	}
	if (raster_buf_reserve(&o->ctx->outline, bytes)) {
		o->err = raster_mem_error(&o->ctx->mem);
		return;
	}
	((struct raster_point *)o->ctx->outline.data)[o->npts++] = p;
}

static void contour_end(struct outline *o)
{
	size_t bytes = ((size_t)o->ncont + 1) * sizeof(uint32_t);

	if (o->err)
		return;
	if (raster_buf_reserve(&o->ctx->contours, bytes)) {
		o->err = raster_mem_error(&o->ctx->mem);
		return;
	}
	((uint32_t *)o->ctx->contours.data)[o->ncont++] = o->npts - o->start;
	o->start = o->npts;
}

/* put for arc_flatten's sink. */
static void put_point(void *o, struct raster_point p)
{
	put(o, p);
}

/* The inner points of the arc around c from c + hw from, turning by phi. */
static void arc(struct outline *o, const struct pen *pen, struct raster_point c,
		struct raster_point from, double phi)
{
	struct arc a = {.c = c, .from = from, .r = pen->hw, .phi = phi};
	struct arc_sink sink = {.put = put_point, .data = o};

	arc_flatten(&a, pen->sides, &pen->view, &sink);
}

/*
 * The outer join at p, between p + hw nin and p + hw nout (not emitted).
 * The miter's length over the width is 1 / sin(theta / 2) =
 * 1 / sqrt((1 + dot) / 2) for the angle theta between the segments, within
 * the limit when (1 + dot) limit^2 >= 2.
 */
static void outer_join(struct outline *o, const struct pen *pen, struct raster_point p,
		       struct raster_point nin, struct raster_point nout, double cross, double dot)
{
	if (pen->join == RASTER_JOIN_ROUND)
		arc(o, pen, p, nin, -fabs(atan2(cross, dot)));
	else if (pen->join == RASTER_JOIN_MITER && (1 + dot) * pen->limit2 >= 2)
		put(o, along(p, pt(nin.x + nout.x, nin.y + nout.y), pen->hw / (1 + dot)));
}

/*
 * The left offset line's corner at p, from direction din to dout, with lin
 * and lout of the two segments still free on this side. Turning left makes
 * it the inner side: the offset lines cross at p + hw (nin + nout) / (1 +
 * dot), which lies t = hw cross / (1 + dot) from p along both segments.
 * Returns the length t taken from the outgoing segment (0 if none).
 */
static double join(struct outline *o, const struct pen *pen, struct raster_point p,
		   struct raster_point din, struct raster_point dout, double lin, double lout)
{
	struct raster_point nin = left(din), nout = left(dout);
	double cross = din.x * dout.y - din.y * dout.x, dot = din.x * dout.x + din.y * dout.y;
	double hw = pen->hw;

	if (cross == 0 && dot > 0) {
		put(o, along(p, nin, hw));
		return 0;
	}
	if (cross > 0 && hw * cross <= (1 + dot) * fmin(lin, lout)) {
		put(o, along(p, pt(nin.x + nout.x, nin.y + nout.y), hw / (1 + dot)));
		return hw * cross / (1 + dot);
	}
	put(o, along(p, nin, hw));
	if (cross > 0)
		put(o, p);
	else
		outer_join(o, pen, p, nin, nout, cross, dot);
	put(o, along(p, nout, hw));
	return 0;
}

/* The cap at an end p leaving in direction d, between p + hw n and p - hw n. */
static void cap(struct outline *o, const struct pen *pen, enum raster_cap c, struct raster_point p,
		struct raster_point d)
{
	struct raster_point n = left(d);

	if (c == RASTER_CAP_ROUND) {
		arc(o, pen, p, n, -M_PI);
	} else if (c == RASTER_CAP_SQUARE) {
		put(o, along(along(p, n, pen->hw), d, pen->hw));
		put(o, along(along(p, n, -pen->hw), d, pen->hw));
	}
}

/*
 * Each side of a run is walked once; used is what the previous inner join
 * took from the segment now entering, so that two inner joins never claim
 * the same part of a segment (their offset corners would cross).
 */
static void open_run(struct outline *o, const struct pen *pen, const struct run *r)
{
	const struct node *v = r->v;
	uint32_t m = r->n;
	struct raster_point dl = v[m - 2].d;
	double used = 0;

	put(o, along(v[0].p, left(v[0].d), pen->hw));
	for (uint32_t j = 1; j + 1 < m; j++)
		used = join(o, pen, v[j].p, v[j - 1].d, v[j].d, v[j - 1].len - used, v[j].len);
	put(o, along(v[m - 1].p, left(dl), pen->hw));
	if (r->cap_b)
		cap(o, pen, r->cap, v[m - 1].p, dl);
	put(o, along(v[m - 1].p, left(dl), -pen->hw));
	used = 0;
	for (uint32_t j = m - 2; j > 0; j--)
		used = join(o, pen, v[j].p, neg(v[j].d), neg(v[j - 1].d), v[j].len - used,
			    v[j - 1].len);
	put(o, along(v[0].p, left(v[0].d), -pen->hw));
	if (r->cap_a)
		cap(o, pen, r->cap, v[0].p, neg(v[0].d));
	contour_end(o);
}

/*
 * The left loop forward, then the right loop backward. The first join of a
 * loop takes t0 from the segment that the last join leaves by.
 */
static void closed_run(struct outline *o, const struct pen *pen, const struct run *r)
{
	const struct node *v = r->v;
	uint32_t m = r->n;
	double used = 0, t0 = 0;

	for (uint32_t j = 0; j < m; j++) {
		uint32_t i = j ? j - 1 : m - 1;
		double lout = v[j].len - (j == m - 1 ? t0 : 0);

		used = join(o, pen, v[j].p, v[i].d, v[j].d, v[i].len - used, lout);
		t0 = j ? t0 : used;
	}
	contour_end(o);
	used = 0;
	for (uint32_t k = 0; k < m; k++) {
		uint32_t j = m - 1 - k, i = j ? j - 1 : m - 1;
		double lout = v[i].len - (k == m - 1 ? t0 : 0);

		used = join(o, pen, v[j].p, neg(v[j].d), neg(v[i].d), v[j].len - used, lout);
		t0 = k ? t0 : used;
	}
	contour_end(o);
}

/*
 * Reverse the contours from first on. All the contours of a stroke must
 * wind one way, so that the nonzero rule unites its runs and pieces
 * instead of cancelling them; all are built wound negatively (the left
 * offset line forward and the right one back, joins and caps turning from
 * left to right), and are filled wound positively. Their signed area could
 * not tell the way: an arc clamped onto the view box's border changes the
 * area outside the view, and may change its sign.
 */
static void reverse(struct outline *o, uint32_t first, uint32_t first_pt)
{
	if (o->err || o->ncont == first)
		return;
	struct raster_point *p = (struct raster_point *)o->ctx->outline.data + first_pt;
	const uint32_t *counts = o->ctx->contours.data;

	for (uint32_t c = first; c < o->ncont; p += counts[c++]) {
		for (uint32_t i = 0, n = counts[c]; i < n / 2; i++) {
			struct raster_point t = p[i];

			p[i] = p[n - 1 - i];
			p[n - 1 - i] = t;
		}
	}
}

/* Close the contour just built as one piece of a union, wound positively. */
static void piece_end(struct outline *o)
{
	uint32_t first_pt = o->start;

	contour_end(o);
	reverse(o, o->ncont - 1, first_pt);
}

/* The rectangle of a -> b, lengthened by hw at the ends that get square caps. */
static void piece_segment(struct outline *o, const struct pen *pen, struct raster_point a,
			  struct raster_point b, struct raster_point d, bool sq_a, bool sq_b)
{
	struct raster_point n = left(d);

	a = along(a, d, sq_a ? -pen->hw : 0);
	b = along(b, d, sq_b ? pen->hw : 0);
	put(o, along(a, n, pen->hw));
	put(o, along(b, n, pen->hw));
	put(o, along(b, n, -pen->hw));
	put(o, along(a, n, -pen->hw));
	piece_end(o);
}

/* The join at p as a piece: the wedge between the segments' outer corners. */
static void piece_join(struct outline *o, const struct pen *pen, struct raster_point p,
		       struct raster_point din, struct raster_point dout)
{
	double cross = din.x * dout.y - din.y * dout.x, dot = din.x * dout.x + din.y * dout.y;

	if (cross == 0 && dot > 0)
		return;
	if (cross > 0) { /* the outer side is the left one of the way back */
		struct raster_point t = din;

		din = neg(dout);
		dout = neg(t);
		cross = -cross;
	}
	put(o, p);
	put(o, along(p, left(din), pen->hw));
	outer_join(o, pen, p, left(din), left(dout), cross, dot);
	put(o, along(p, left(dout), pen->hw));
	piece_end(o);
}

static void piece_cap(struct outline *o, const struct pen *pen, struct raster_point p,
		      struct raster_point d)
{
	put(o, along(p, left(d), pen->hw));
	cap(o, pen, RASTER_CAP_ROUND, p, d);
	put(o, along(p, left(d), -pen->hw));
	piece_end(o);
}

/*
 * The run as a union of pieces, each wound positively: a rectangle per
 * segment, a wedge per join, a half disc per round cap. The fill's nonzero
 * rule makes their union exact whatever the run's shape.
 */
static void run_pieces(struct outline *o, const struct pen *pen, const struct run *r)
{
	const struct node *v = r->v;
	uint32_t m = r->n, nseg = r->closed ? m : m - 1;
	bool square = r->cap == RASTER_CAP_SQUARE, round = r->cap == RASTER_CAP_ROUND;

	for (uint32_t j = 0; j < nseg; j++) {
		uint32_t k = j + 1 == m ? 0 : j + 1;

		piece_segment(o, pen, v[j].p, v[k].p, v[j].d, square && r->cap_a && j == 0,
			      square && r->cap_b && j + 1 == nseg && !r->closed);
	}
	for (uint32_t j = r->closed ? 0 : 1; j < nseg; j++)
		piece_join(o, pen, v[j].p, v[j ? j - 1 : m - 1].d, v[j].d);
	if (round && r->cap_a)
		piece_cap(o, pen, v[0].p, neg(v[0].d));
	if (round && r->cap_b)
		piece_cap(o, pen, v[m - 1].p, v[m - 2].d);
}

/*
 * Whether the run's outline keeps winding numbers positive: every segment
 * at least as long as the stroke is wide, so that no end edge or outer
 * corner reaches behind a neighbouring segment's end (which would wind a
 * loop the other way and cut a hole).
 */
static bool run_long(const struct pen *pen, const struct run *r)
{
	uint32_t nseg = r->closed ? r->n : r->n - 1;

	for (uint32_t j = 0; j < nseg; j++) {
		if (r->v[j].len < 2 * pen->hw)
			return false;
	}
	return true;
}

/* The run's outline as one contour (two when closed), or as pieces when its segments are short. */
static void emit_run(struct outline *o, const struct pen *pen, const struct run *r)
{
	uint32_t first = o->ncont, first_pt = o->npts;

	if (!r->closed && r->n < 2)
		return;
	if (!run_long(pen, r)) {
		run_pieces(o, pen, r);
		return;
	}
	if (r->closed)
		closed_run(o, pen, r);
	else
		open_run(o, pen, r);
	reverse(o, first, first_pt);
}

/* A zero-length subpath: a dot for round and square caps, nothing for butt. */
static void dot(struct outline *o, const struct pen *pen, struct raster_point p)
{
	struct raster_point d = {1, 0};

	if (!in_box(p, &pen->guard) || pen->cap == RASTER_CAP_BUTT)
		return;
	put(o, along(p, left(d), pen->hw));
	cap(o, pen, pen->cap, p, d);
	put(o, along(p, left(d), -pen->hw));
	cap(o, pen, pen->cap, p, neg(d));
	contour_end(o);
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
		s->visible = line_cut(&s->a, &s->b, pen->guard.x0, pen->guard.y0, pen->guard.x1,
				      pen->guard.y1);
}

/*
 * The open sequence u[0 .. m) split into runs at the guard box; caps says
 * which cap its two real ends get.
 */
static void open_runs(struct outline *o, const struct pen *pen, const struct raster_point *u,
		      uint32_t m, enum raster_cap caps, struct node *v)
{
	struct run r = {.v = v, .cap = caps};
	struct piece s = {.b_cut = true};

	for (uint32_t k = 0; k + 1 < m; k++) {
		struct raster_point d;

		if (!line_direction(u[k], u[k + 1], &d))
			continue;
		cut(pen, u[k], u[k + 1], &s);
		if (s.visible && r.n == 0) {
			v[r.n++].p = s.a;
			r.cap_a = k == 0 && !s.a_cut;
		}
		if (s.visible) {
			v[r.n - 1].d = d;
			v[r.n - 1].len = hypot(s.b.x - s.a.x, s.b.y - s.a.y);
			v[r.n++].p = s.b;
		}
		if (!s.visible || s.b_cut) {
			emit_run(o, pen, &r);
			r.n = 0;
		}
	}
	r.cap_b = !s.b_cut;
	emit_run(o, pen, &r);
}

static bool all_in(const struct pen *pen, const struct raster_point *v, uint32_t n)
{
	for (uint32_t i = 0; i < n; i++) {
		if (!in_box(v[i], &pen->guard))
			return false;
	}
	return true;
}

/*
 * A closed path of n >= 3 points wholly inside the guard box is one closed
 * run; otherwise it is opened at a vertex outside the box, where its butt
 * ends cannot be seen. A closed path of 2 points is its segment with the
 * join standing in for the caps (round, or a bevel that adds nothing).
 */
static void closed_runs(struct outline *o, const struct pen *pen, struct raster_point *v,
			uint32_t n, struct node *nodes)
{
	uint32_t far = 0;

	if (n == 2) {
		open_runs(o, pen, v, 2,
			  pen->join == RASTER_JOIN_ROUND ? RASTER_CAP_ROUND : RASTER_CAP_BUTT,
			  nodes);
		return;
	}
	if (all_in(pen, v, n)) {
		struct run r = {.v = nodes, .closed = true};

		for (uint32_t k = 0; k < n; k++) {
			struct raster_point b = v[k + 1 == n ? 0 : k + 1];

			nodes[r.n].p = v[k];
			nodes[r.n].len = hypot(b.x - v[k].x, b.y - v[k].y);
			r.n += line_direction(v[k], b, &nodes[r.n].d);
		}
		emit_run(o, pen, &r);
		return;
	}
	while (in_box(v[far], &pen->guard))
		far++;
	/* rotate v[far] to the front and repeat it at the end */
	for (uint32_t i = 0; i < far; i++)
		v[n + i] = v[i];
	v[n + far] = v[far];
	open_runs(o, pen, v + far, n + 1, RASTER_CAP_BUTT, nodes);
}

/* Copy pts without consecutive repeats (nor a closing repeat) into ctx->path. */
static int distinct(struct raster_ctx *ctx, const struct raster_point *pts, uint32_t count,
		    bool closed, uint32_t *n)
{
	if (raster_buf_reserve(&ctx->path, ((size_t)count * 2 + 1) * sizeof(*pts)) ||
	    raster_buf_reserve(&ctx->nodes, ((size_t)count + 2) * sizeof(struct node)))
		return raster_mem_error(&ctx->mem);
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
	struct raster_rect c = {0, 0, s->width, s->height};
	double limit = style->miter_limit > 1 ? style->miter_limit : 1;
	double reach = fmin(width / 2 * (limit > M_SQRT2 ? limit : M_SQRT2) + 2, 0x1p30);

	return (struct pen){
		.hw = fmin(width / 2, MAX_HALF_WIDTH),
		.limit2 = limit * limit,
		.sides = arc_sides(fmin(width / 2, MAX_HALF_WIDTH)),
		.cap = style->cap,
		.join = style->join,
		.guard = {c.x0 - reach, c.y0 - reach, c.x1 + reach, c.y1 + reach},
		.view = {c.x0 - 2, c.y0 - 2, c.x1 + 2, c.y1 + 2},
	};
}

double raster_stroke_arc_points(const struct raster_style *style, const struct raster_surface *s,
				double turn)
{
	struct pen pen = pen_make(s, style, 2 * raster_style_half_width(style));

	return arc_points_bound(pen.hw, pen.sides, turn, &pen.view);
}

/* The stroke of width w as one nonzero polygon fill. */
static int stroke(struct raster_ctx *ctx, struct raster_surface *s, const struct raster_point *pts,
		  uint32_t count, bool closed, const struct raster_style *style, double width)
{
	struct pen pen = pen_make(s, style, width);
	struct outline o = {.ctx = ctx};
	struct raster_style fill = *style;
	uint32_t n;
	int err = distinct(ctx, pts, count, closed, &n);

	if (err || n == 0)
		return err;
	struct raster_point *v = ctx->path.data;

	if (n == 1)
		dot(&o, &pen, v[0]);
	else if (closed)
		closed_runs(&o, &pen, v, n, ctx->nodes.data);
	else
		open_runs(&o, &pen, v, n, pen.cap, ctx->nodes.data);
	if (o.err || o.ncont == 0)
		return o.err;
	fill.rule = RASTER_FILL_NONZERO;
	return polygon_fill(ctx, s, ctx->outline.data, ctx->contours.data, o.ncont, &fill);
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
	err = raster_style_check(style);
	for (uint32_t i = 0; i < count && !err; i++) {
		if (!isfinite(pts[i].x) || !isfinite(pts[i].y))
			err = -EINVAL;
	}
	return err;
}

int stroke_polyline(struct raster_ctx *ctx, struct raster_surface *s,
		    const struct raster_point *pts, uint32_t count, bool closed,
		    const struct raster_style *style)
{
	if (style->line_width > 1)
		return stroke(ctx, s, pts, count, closed, style, style->line_width);
	if (style->aa != RASTER_AA_NONE)
		return stroke(ctx, s, pts, count, closed, style, 1);
	for (uint32_t i = 0; i + 1 < count; i++)
		hairline_draw(s, pts[i], pts[i + 1], style->color, style->blend);
	if (closed && count > 2)
		hairline_draw(s, pts[count - 1], pts[0], style->color, style->blend);
	return 0;
}

int stroke_draw(struct raster_ctx *ctx, struct raster_surface *s, const struct raster_point *pts,
		uint32_t count, bool closed, const struct raster_style *style)
{
	int err = check_call(ctx, s, pts, count, style);

	if (err || count == 0)
		return err;
	return stroke_polyline(ctx, s, pts, count, closed, style);
}
