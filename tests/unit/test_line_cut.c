/* SPDX-License-Identifier: MIT */
/*
 * line_cut and line_direction (raster/line_cut.h) against the oracle's
 * exact crossing of a segment with a line u = c (oracle_clip_cross, exact
 * for coordinates of any size). Segments near the box and segments with
 * ends out to 1e300: the ends inside the box come back as they were, a
 * cut end lies on the box's boundary and within the header's 1/512 px of
 * the true line, a segment that clearly misses the box is refused and one
 * that clearly crosses it is kept.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "../check.h"
#include "../oracle/clip.h"
#include "line_cut.h"

#define ROUNDS 20000
#define PI 3.14159265358979323846
/*
 * A snapped end moves by 1/512 px along each axis, so at a given major
 * coordinate the cut line is within 2/512 px of the true one along the
 * minor axis; the rest is the rounding of the cut point to double.
 */
#define LINE_TOL (2.0 / 512 + 1e-6)
#define BOX_TOL 1e-6
/* Segments this far inside or outside the box are clearly kept or refused. */
#define CLEAR (1.0 / 64)

struct box {
	double x0, y0, x1, y1;
};

/* Whole-pixel boxes like the ones line_cut's users pass: the surface grown by a margin. */
static const struct box boxes[] = {
	{-2, -2, 66, 34},
	{-2, -2, 16386, 16386},
	{-700, -500, 1700, 1300},
};

static uint64_t rng_state = 0x853c49e6748fea9bu;

static uint64_t rnd(void)
{
	rng_state ^= rng_state << 13;
	rng_state ^= rng_state >> 7;
	rng_state ^= rng_state << 17;
	return rng_state;
}

static double uniform(double lo, double hi)
{
	return lo + (hi - lo) * (double)(rnd() >> 11) * 0x1p-53;
}

/* A length from 2^-4 to 1e300, spread over the magnitudes. */
static double any_length(void)
{
	return pow(10, uniform(-1.2, 300));
}

static bool in_box(struct raster_point p, const struct box *b, double tol)
{
	return p.x >= b->x0 - tol && p.x <= b->x1 + tol && p.y >= b->y0 - tol && p.y <= b->y1 + tol;
}

static bool same_point(struct raster_point p, struct raster_point q)
{
	return !memcmp(&p, &q, sizeof(p));
}

static bool x_major(struct raster_point a, struct raster_point b)
{
	return fabs(0.5 * b.x - 0.5 * a.x) >= fabs(0.5 * b.y - 0.5 * a.y);
}

/* Whether p lies within LINE_TOL of the line through a and b, along its minor axis. */
static bool on_line(struct raster_point p, struct raster_point a, struct raster_point b)
{
	if (x_major(a, b))
		return fabs(p.y - oracle_clip_cross(a.x, a.y, b.x, b.y, p.x)) <= LINE_TOL;
	return fabs(p.x - oracle_clip_cross(a.y, a.x, b.y, b.x, p.y)) <= LINE_TOL;
}

static bool on_boundary(struct raster_point p, const struct box *b)
{
	double d = fmin(fmin(fabs(p.x - b->x0), fabs(p.x - b->x1)),
			fmin(fabs(p.y - b->y0), fabs(p.y - b->y1)));

	return in_box(p, b, BOX_TOL) && d <= BOX_TOL;
}

/*
 * The reference: over the box's extent of the major axis u, the true
 * segment's minor coordinate v runs between its values at the two ends of
 * that extent. 1 when the segment crosses the box by more than CLEAR, -1
 * when it misses it by more than CLEAR, 0 in between.
 */
static int reference(struct raster_point a, struct raster_point b, const struct box *bx)
{
	bool xm = x_major(a, b);
	double ua = xm ? a.x : a.y, va = xm ? a.y : a.x, ub = xm ? b.x : b.y, vb = xm ? b.y : b.x;
	double u0 = xm ? bx->x0 : bx->y0, u1 = xm ? bx->x1 : bx->y1;
	double v0 = xm ? bx->y0 : bx->x0, v1 = xm ? bx->y1 : bx->x1;
	double lo = fmax(fmin(ua, ub), u0), hi = fmin(fmax(ua, ub), u1);

	if (lo > hi + CLEAR)
		return -1;
	if (lo > hi - CLEAR)
		return 0;
	double p = oracle_clip_cross(ua, va, ub, vb, lo), q = oracle_clip_cross(ua, va, ub, vb, hi);
	double vlo = fmin(p, q), vhi = fmax(p, q);

	if (vhi < v0 - CLEAR || vlo > v1 + CLEAR)
		return -1;
	return fmin(vhi, v1) - fmax(vlo, v0) > CLEAR ? 1 : 0;
}

/* Every promise of line_cut.h about one call; false after the first broken one. */
static bool cut_keeps_promises(struct raster_point a, struct raster_point b, const struct box *bx)
{
	struct raster_point na = a, nb = b;
	int ref = reference(a, b, bx);
	bool kept = line_cut(&na, &nb, bx->x0, bx->y0, bx->x1, bx->y1);

	if (!kept)
		return ref <= 0 && same_point(na, a) && same_point(nb, b);
	if (ref < 0)
		return false;
	if (in_box(a, bx, 0) ? !same_point(na, a) : !on_boundary(na, bx) || !on_line(na, a, b))
		return false;
	if (in_box(b, bx, 0) ? !same_point(nb, b) : !on_boundary(nb, bx) || !on_line(nb, a, b))
		return false;
	/* the cut keeps the direction: a' comes before b' along a -> b */
	return (0.5 * nb.x - 0.5 * na.x) * (0.5 * b.x - 0.5 * a.x) +
		       (0.5 * nb.y - 0.5 * na.y) * (0.5 * b.y - 0.5 * a.y) >=
	       0;
}

static struct raster_point inside_point(const struct box *b)
{
	return (struct raster_point){uniform(b->x0, b->x1), uniform(b->y0, b->y1)};
}

/* A direction: mostly any angle, sometimes along an axis or a diagonal. */
static struct raster_point direction(void)
{
	double t = rnd() % 4 ? uniform(0, 2 * PI) : (double)(rnd() % 8) * PI / 4;

	return (struct raster_point){cos(t), sin(t)};
}

static struct raster_point along(struct raster_point p, struct raster_point d, double k)
{
	return (struct raster_point){p.x + k * d.x, p.y + k * d.y};
}

static void test_inside_unchanged(void)
{
	for (int i = 0; i < ROUNDS; i++) {
		const struct box *bx = &boxes[i % 3];
		struct raster_point a = inside_point(bx), b = inside_point(bx), na = a, nb = b;

		if (i % 5 == 0)
			b.x = nb.x = bx->x1; /* an end on the boundary is inside */
		CHECK(line_cut(&na, &nb, bx->x0, bx->y0, bx->x1, bx->y1), "round %d", i);
		CHECK(same_point(na, a) && same_point(nb, b), "round %d moved an end inside", i);
	}
}

static void test_one_end_inside(void)
{
	for (int i = 0; i < ROUNDS; i++) {
		const struct box *bx = &boxes[i % 3];
		struct raster_point a = inside_point(bx), b = along(a, direction(), any_length());

		if (i & 1)
			CHECK(cut_keeps_promises(a, b, bx), "round %d: (%a, %a) -> (%a, %a)", i,
			      a.x, a.y, b.x, b.y);
		else
			CHECK(cut_keeps_promises(b, a, bx), "round %d: (%a, %a) -> (%a, %a)", i,
			      b.x, b.y, a.x, a.y);
	}
}

/*
 * Through the box from afar. Far ends rounded to double would move the
 * line off the box, so half the lines pass through the origin (inside
 * every box) with a small rational slope q / p and ends +-(p, q) 2^k,
 * which are exact up to 2^1010 px; the others pass through any point of
 * the box with ends at most 2^40 px away.
 */
static void test_through_the_box(void)
{
	int crossing = 0;

	for (int i = 0; i < ROUNDS; i++) {
		const struct box *bx = &boxes[i % 3];
		struct raster_point a, b;

		if (i & 1) {
			double p = (double)(rnd() % 2047) - 1023, q = (double)(rnd() % 2047) - 1023;
			int k = (int)(rnd() % 1001), j = (int)(rnd() % 1001);

			p += !p && !q;
			a = (struct raster_point){-ldexp(p, k), -ldexp(q, k)};
			b = (struct raster_point){ldexp(p, j), ldexp(q, j)};
		} else {
			struct raster_point c = inside_point(bx), d = direction();

			a = along(c, d, -pow(2, uniform(-2, 40)));
			b = along(c, d, pow(2, uniform(-2, 40)));
		}
		crossing += reference(a, b, bx) > 0;
		CHECK(cut_keeps_promises(a, b, bx), "round %d: (%a, %a) -> (%a, %a)", i, a.x, a.y,
		      b.x, b.y);
	}
	CHECK(crossing > ROUNDS / 2, "only %d of %d segments cross the box clearly", crossing,
	      ROUNDS);
}

/* Lines passing by the box at 1/8 px or more, with ends near or (half of them) anywhere. */
static void test_passing_by(void)
{
	int missing = 0;

	for (int i = 0; i < ROUNDS; i++) {
		const struct box *bx = &boxes[i % 3];
		double cx = (bx->x0 + bx->x1) / 2, cy = (bx->y0 + bx->y1) / 2;
		double r = hypot(bx->x1 - bx->x0, bx->y1 - bx->y0) / 2 + pow(2, uniform(-3, 40));
		struct raster_point n = direction(), d = {-n.y, n.x};
		struct raster_point c = along((struct raster_point){cx, cy}, n, r);
		double s = i & 1 ? any_length() : pow(2, uniform(-2, 40));
		double t = i & 1 ? any_length() : pow(2, uniform(-2, 40));
		struct raster_point a = along(c, d, -s), b = along(c, d, t);

		missing += reference(a, b, bx) < 0;
		CHECK(cut_keeps_promises(a, b, bx), "round %d: (%a, %a) -> (%a, %a)", i, a.x, a.y,
		      b.x, b.y);
	}
	CHECK(missing > ROUNDS / 2, "only %d of %d segments miss the box clearly", missing, ROUNDS);
}

/* Ends on either side of the 2^26 px where the cut turns exact. */
static void test_near_and_far_paths(void)
{
	for (int i = 0; i < ROUNDS; i++) {
		const struct box *bx = &boxes[i % 3];
		struct raster_point p = inside_point(bx), d = direction();
		double s = pow(2, uniform(20, 32)), t = pow(2, uniform(20, 32));
		struct raster_point a = along(p, d, -s), b = along(p, d, t);

		CHECK(cut_keeps_promises(a, b, bx), "round %d: (%a, %a) -> (%a, %a)", i, a.x, a.y,
		      b.x, b.y);
	}
}

/* Wholly beyond one side: refused, whatever the distance. */
static void test_beyond_one_side(void)
{
	for (int i = 0; i < ROUNDS; i++) {
		const struct box *bx = &boxes[i % 3];
		struct raster_point a = inside_point(bx), b = inside_point(bx);
		double da = CLEAR + any_length(), db = CLEAR + any_length();

		switch (i % 4) {
		case 0:
			a.x = bx->x0 - da;
			b.x = bx->x0 - db;
			break;
		case 1:
			a.x = bx->x1 + da;
			b.x = bx->x1 + db;
			break;
		case 2:
			a.y = bx->y0 - da;
			b.y = bx->y0 - db;
			break;
		default:
			a.y = bx->y1 + da;
			b.y = bx->y1 + db;
			break;
		}
		CHECK(!line_cut(&a, &b, bx->x0, bx->y0, bx->x1, bx->y1), "round %d kept", i);
	}
}

/*
 * A box with fractional edges is cut to exactly when the ends are near it;
 * an end beyond 2^26 px widens it to whole pixels first.
 */
static void test_fractional_box(void)
{
	const struct box bx = {-3.75, -2.5, 100.25, 60.125};
	const struct box whole = {floor(bx.x0), floor(bx.y0), ceil(bx.x1), ceil(bx.y1)};

	for (int i = 0; i < ROUNDS; i++) {
		bool far = i & 1;
		struct raster_point a = inside_point(&bx), d = direction();
		struct raster_point b = along(a, d, far ? 1e9 + any_length() : uniform(200, 1e6));
		struct raster_point na = a, nb = b;

		CHECK(line_cut(&na, &nb, bx.x0, bx.y0, bx.x1, bx.y1), "round %d refused", i);
		CHECK(same_point(na, a), "round %d moved the end inside", i);
		CHECK(on_boundary(nb, far ? &whole : &bx) && on_line(nb, a, b),
		      "round %d: (%a, %a) cut to (%a, %a)", i, b.x, b.y, nb.x, nb.y);
	}
}

static void test_direction(void)
{
	struct raster_point d;

	CHECK(!line_direction((struct raster_point){3, 4}, (struct raster_point){3, 4}, &d),
	      "equal points have no direction");
	CHECK(line_direction((struct raster_point){-DBL_MAX, 0}, (struct raster_point){DBL_MAX, 0},
			     &d) &&
		      d.x == 1 && d.y == 0,
	      "-DBL_MAX -> DBL_MAX: (%g, %g)", d.x, d.y);
	for (int i = 0; i < ROUNDS; i++) {
		struct raster_point u = direction(), a = {uniform(-1e6, 1e6), uniform(-1e6, 1e6)};
		double k = any_length();
		struct raster_point b = along(a, u, k);

		if (!line_direction(a, b, &d)) {
			CHECK(0, "round %d: no direction", i);
			continue;
		}
		CHECK(fabs(hypot(d.x, d.y) - 1) < 1e-12, "round %d: length %.17g", i,
		      hypot(d.x, d.y));
		CHECK(k < 1 || (fabs(d.x - u.x) < 1e-6 && fabs(d.y - u.y) < 1e-6),
		      "round %d: (%g, %g) for (%g, %g)", i, d.x, d.y, u.x, u.y);
	}
}

int main(void)
{
	RUN(test_inside_unchanged);
	RUN(test_one_end_inside);
	RUN(test_through_the_box);
	RUN(test_passing_by);
	RUN(test_near_and_far_paths);
	RUN(test_beyond_one_side);
	RUN(test_fractional_box);
	RUN(test_direction);
	return check_done();
}
