/* SPDX-License-Identifier: MIT */
/*
 * Arcs flattened only where they can be seen: a round join or cap of a
 * stroke millions of pixels wide is mostly far off the surface, and
 * flattening its whole circle to within 1/512 px would take millions of
 * points. Inside the view box chords keep within 1/512 px of the arc for
 * every radius; outside it the arc is clamped onto the box's border, a
 * handful of points at most.
 */
#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include "arc.h"

/* Distance allowed between an arc and its chords, in px (< 1/255 of a pixel's coverage). */
#define ARC_TOLERANCE (1.0 / 512)

/*
 * Chords of one stretch of arc at most, a guard that the flattening cannot
 * reach. Sides of a circle of radius r number at most 16 pi sqrt(r) + 1
 * (acos(1 - x) >= sqrt(2x), asin y >= y), so a stretch turning by
 * phi <= pi takes at most 8 sqrt(r) phi + 2 chords. It lies in the view
 * box, on the border of the convex set disc ∩ box, so its length r phi is
 * at most the box's perimeter L: 8 sqrt(r phi phi) + 2 <= 8 sqrt(pi L) + 2,
 * which is 3632 for the view of a 16384 x 16384 surface (L = 4 x 16388).
 */
#define ARC_MAX_STEPS 4096

/* The two ends, 8 crossings of the view's sides, 4 extrema of x and y. */
#define ARC_MAX_BREAKS 14

/* Turns from an arc's start (magnitudes, ascending) where it is split. */
struct breaks {
	double t[ARC_MAX_BREAKS];
	uint32_t n;
};

/*
 * The points of a partly visible arc so far: clamped, without repeats, and
 * with every run along one side of the view kept to its two ends (the path
 * between stays on that side). pending is held back until the next point
 * shows whether it ends such a run; last was sent before it.
 */
struct clamped {
	const struct arc_view *view;
	const struct arc_sink *sink;
	struct raster_point last, pending;
	bool held;
};

double arc_sides(double r)
{
	if (r <= ARC_TOLERANCE * 2)
		return 8;
	double n = ceil(M_PI / acos(1 - ARC_TOLERANCE / r));

	/*
	 * acos(1 - tol / r) is good to 1e-7 while n < 2^16; beyond, 1 - tol / r
	 * has lost the digits that matter, and the half-angle form
	 * r (1 - cos(pi / n)) = 2 r sin^2(pi / 2n) keeps them.
	 */
	if (n >= 65536)
		n = ceil(M_PI / (2 * asin(sqrt(ARC_TOLERANCE / (2 * r)))));
	return n < 8 ? 8 : n;
}

/* The point of a at the turn s from its start. */
static struct raster_point arc_at(const struct arc *a, double s)
{
	double co = cos(s), si = sin(s);

	return (struct raster_point){a->c.x + a->r * (a->from.x * co - a->from.y * si),
				     a->c.y + a->r * (a->from.x * si + a->from.y * co)};
}

static bool in_view(struct raster_point p, const struct arc_view *v)
{
	return p.x >= v->x0 && p.x <= v->x1 && p.y >= v->y0 && p.y <= v->y1;
}

/* Chords for a stretch turning by s, each turning by at most 2 pi / sides. */
static uint32_t steps(double sides, double s)
{
	double n = ceil(sides * fabs(s) / (2 * M_PI));

	return n < ARC_MAX_STEPS ? (uint32_t)n : ARC_MAX_STEPS;
}

/* A break at the absolute angle alpha when a passes it strictly between its ends. */
static void break_at(struct breaks *b, const struct arc *a, double a0, double alpha)
{
	double t = fmod(a->phi < 0 ? a0 - alpha : alpha - a0, 2 * M_PI);

	t = t < 0 ? t + 2 * M_PI : t;
	if (t > 0 && t < fabs(a->phi))
		b->t[b->n++] = t;
}

/*
 * Breaks where the coordinate c + r cos(alpha - off) of a meets the side
 * at v: x for off 0, y for off pi/2. With |u| >= 1 the circle misses the
 * side or touches it where an extremum breaks already, so acos never sees
 * an argument beyond +-1.
 */
static void break_crossings(struct breaks *b, const struct arc *a, double a0, double c, double v,
			    double off)
{
	double u = (v - c) / a->r;

	if (!(fabs(u) < 1))
		return;
	break_at(b, a, a0, off + acos(u));
	break_at(b, a, a0, off - acos(u));
}

/* All the breaks of a against view, with its two ends, in order. */
static void breaks_find(struct breaks *b, const struct arc *a, const struct arc_view *view)
{
	double a0 = atan2(a->from.y, a->from.x);

	b->t[0] = 0;
	b->n = 1;
	for (int k = 0; k < 4; k++)
		break_at(b, a, a0, k * M_PI / 2);
	break_crossings(b, a, a0, a->c.x, view->x0, 0);
	break_crossings(b, a, a0, a->c.x, view->x1, 0);
	break_crossings(b, a, a0, a->c.y, view->y0, M_PI / 2);
	break_crossings(b, a, a0, a->c.y, view->y1, M_PI / 2);
	for (uint32_t i = 2; i < b->n; i++) {
		double t = b->t[i];
		uint32_t j = i;

		for (; t < b->t[j - 1]; j--)
			b->t[j] = b->t[j - 1];
		b->t[j] = t;
	}
	b->t[b->n++] = fabs(a->phi);
}

/* Whether a, b and c lie on one side of the view. */
static bool on_one_side(struct raster_point a, struct raster_point b, struct raster_point c,
			const struct arc_view *v)
{
	if (a.x == b.x && b.x == c.x && (a.x == v->x0 || a.x == v->x1))
		return true;
	return a.y == b.y && b.y == c.y && (a.y == v->y0 || a.y == v->y1);
}

static void put_clamped(struct clamped *o, struct raster_point p)
{
	p.x = fmin(fmax(p.x, o->view->x0), o->view->x1);
	p.y = fmin(fmax(p.y, o->view->y0), o->view->y1);
	if (o->held && on_one_side(o->last, o->pending, p, o->view)) {
		o->pending = p;
		return;
	}
	if (o->held && (p.x != o->pending.x || p.y != o->pending.y)) {
		o->sink->put(o->sink->data, o->pending);
		o->last = o->pending;
		o->held = false;
	}
	if (!o->held && (p.x != o->last.x || p.y != o->last.y)) {
		o->pending = p;
		o->held = true;
	}
}

static void flush_clamped(struct clamped *o)
{
	if (o->held)
		o->sink->put(o->sink->data, o->pending);
}

/* The inner points of the whole arc, evenly spaced. */
static void flatten_whole(const struct arc *a, double sides, const struct arc_sink *sink)
{
	uint32_t n = steps(sides, a->phi);

	for (uint32_t i = 1; i < n; i++)
		sink->put(sink->data, arc_at(a, a->phi * i / n));
}

/*
 * Between two consecutive breaks (where x or y crosses a side of the view,
 * or is extremal: absolute angles 0, pi/2, pi, 3 pi/2) each coordinate is
 * monotone and lies wholly below, inside or above the view's range. A piece
 * with both inside is flattened. Any other is replaced by its clamp
 * f(x, y) = (clamp(x, x0, x1), clamp(y, y0, y1)), which is exactly the
 * segment from f of its start to f of its end: one coordinate fixed on a
 * side and the other monotone, or a corner. As for polygons in clip.c, the
 * straight homotopy from the arc to its clamp never crosses the open view
 * (a clamped point moves towards it along coordinates that stay outside),
 * nor do the segments from an end outside the view to its clamp, so the
 * winding number of every point inside the view is unchanged.
 *
 * Radii up to 2^40 and centres far off: a break's angle is poor near a
 * tangent, but every point is c + r (cos, sin) of its turn, clamped, so a
 * poor angle moves a break along the arc, not off it; the coordinate that
 * crosses there is off by a few ulp of r, far less than the view's margin.
 */
void arc_flatten(const struct arc *a, double sides, const struct arc_view *view,
		 const struct arc_sink *sink)
{
	struct breaks b;
	bool visible[ARC_MAX_BREAKS], all = true;
	double sign = a->phi < 0 ? -1 : 1;

	breaks_find(&b, a, view);
	for (uint32_t k = 0; k + 1 < b.n; k++) {
		visible[k] = in_view(arc_at(a, sign * (b.t[k] + b.t[k + 1]) / 2), view);
		all = all && visible[k];
	}
	if (all) {
		flatten_whole(a, sides, sink);
		return;
	}
	struct clamped o = {.view = view, .sink = sink, .last = arc_at(a, 0)};

	put_clamped(&o, o.last);
	for (uint32_t k = 0; k + 1 < b.n; k++) {
		double s0 = sign * b.t[k], s1 = sign * b.t[k + 1];
		uint32_t n = visible[k] ? steps(sides, s1 - s0) : 1;
		struct raster_point end = arc_at(a, s1);

		for (uint32_t i = 1; i < n; i++)
			put_clamped(&o, arc_at(a, s0 + (s1 - s0) * i / n));
		if (k + 2 < b.n || !in_view(end, view))
			put_clamped(&o, end);
	}
	flush_clamped(&o);
}

/*
 * The chords lie on stretches inside the view, whose length is at most
 * the view's perimeter L (see ARC_MAX_STEPS), so they turn by L / r in
 * all; every break may add a point (a stretch's rounding, a clamped end).
 */
double arc_points_bound(double r, double sides, double turn, const struct arc_view *view)
{
	double perimeter = 2 * ((view->x1 - view->x0) + (view->y1 - view->y0));
	double seen = fmin(fabs(turn), perimeter / r);

	return ceil(sides * seen / (2 * M_PI)) + ARC_MAX_BREAKS;
}
