/* SPDX-License-Identifier: MIT */
/*
 * Cutting a segment to a box before it is offset into an outline, so that
 * no far-away coordinate is ever used where sub-pixel precision matters.
 *
 * Near the box (every coordinate within 2^26 px) the cut is Liang-Barsky in
 * double: the cut points are off by at most 2^-26 px. Farther out double is
 * not enough (a line between +-1e30 crossing the screen needs 200 bits),
 * so the cut runs on the endpoints snapped to 1/256 px as exact integers:
 * the parameters t of the box edges are exact rationals, compared by cross
 * multiplication, and the cut points are exact rationals rounded to double
 * at the end. The snap moves the line by at most 1/512 px near the box.
 */
#include <math.h>

#include "bigint.h"
#include "line_cut.h"

#define NEAR 0x1p26

/* t = n / d with d > 0. */
struct ratio {
	struct bigint n, d;
};

static bool ratio_less(const struct ratio *a, const struct ratio *b)
{
	struct bigint l = bigint_mul(&a->n, &b->d), r = bigint_mul(&b->n, &a->d);

	return bigint_cmp(&l, &r) < 0;
}

/*
 * Narrow [t0, t1] to where p0 + t dp lies in [e0, e1] (all in 1/256 px);
 * false when nothing is left.
 */
static bool narrow(struct ratio *t0, struct ratio *t1, const struct bigint *p0,
		   const struct bigint *dp, const struct bigint *e0, const struct bigint *e1)
{
	struct ratio lo = {bigint_sub(e0, p0), *dp}, hi = {bigint_sub(e1, p0), *dp};

	if (dp->n == 0)
		return bigint_cmp(p0, e0) >= 0 && bigint_cmp(p0, e1) <= 0;
	if (dp->neg) {
		struct ratio t = lo;

		lo = hi;
		hi = t;
		lo.n.neg = lo.n.n && !lo.n.neg;
		hi.n.neg = hi.n.n && !hi.n.neg;
		lo.d.neg = hi.d.neg = false;
	}
	if (ratio_less(t0, &lo))
		*t0 = lo;
	if (ratio_less(&hi, t1))
		*t1 = hi;
	return ratio_less(t0, t1);
}

/* (p0 + t dp) / 256 rounded to double. */
static double at(const struct bigint *p0, const struct bigint *dp, const struct ratio *t)
{
	struct bigint v = bigint_mul(p0, &t->d), w = bigint_mul(&t->n, dp), rem;
	struct bigint scale = bigint_from_i64(INT64_C(1) << 60);

	v = bigint_add(&v, &w);
	v = bigint_divfloor(&v, &t->d, &rem);
	rem = bigint_mul(&rem, &scale);
	rem = bigint_divfloor(&rem, &t->d, NULL);
	return ((double)bigint_to_i64(&v) + ldexp((double)bigint_to_i64(&rem), -60)) / 256;
}

static bool cut_exact(struct raster_point *a, struct raster_point *b, double x0, double y0,
		      double x1, double y1)
{
	struct bigint ax = bigint_snap(a->x), ay = bigint_snap(a->y);
	struct bigint bx = bigint_snap(b->x), by = bigint_snap(b->y);
	struct bigint dx = bigint_sub(&bx, &ax), dy = bigint_sub(&by, &ay);
	struct bigint ex0 = bigint_from_i64((int64_t)floor(x0) * 256),
		      ex1 = bigint_from_i64((int64_t)ceil(x1) * 256);
	struct bigint ey0 = bigint_from_i64((int64_t)floor(y0) * 256),
		      ey1 = bigint_from_i64((int64_t)ceil(y1) * 256);
	struct ratio t0 = {bigint_from_i64(0), bigint_from_i64(1)},
		     t1 = {bigint_from_i64(1), bigint_from_i64(1)};
	struct ratio t0_start = t0, t1_start = t1;

	if (!narrow(&t0, &t1, &ax, &dx, &ex0, &ex1) || !narrow(&t0, &t1, &ay, &dy, &ey0, &ey1))
		return false;
	struct raster_point na = {at(&ax, &dx, &t0), at(&ay, &dy, &t0)};
	struct raster_point nb = {at(&ax, &dx, &t1), at(&ay, &dy, &t1)};

	if (ratio_less(&t0_start, &t0))
		*a = na;
	if (ratio_less(&t1, &t1_start))
		*b = nb;
	return true;
}

/* Liang-Barsky: narrow [*t0, *t1] to where p + t d lies in [lo, hi]. */
static bool narrow_double(double *t0, double *t1, double p, double d, double lo, double hi)
{
	if (d == 0)
		return p >= lo && p <= hi;
	double ta = (lo - p) / d, tb = (hi - p) / d;

	*t0 = fmax(*t0, fmin(ta, tb));
	*t1 = fmin(*t1, fmax(ta, tb));
	return *t0 < *t1;
}

bool line_direction(struct raster_point a, struct raster_point b, struct raster_point *d)
{
	double dx = 0.25 * b.x - 0.25 * a.x, dy = 0.25 * b.y - 0.25 * a.y;
	double len = hypot(dx, dy);

	if (!(len > 0))
		return false;
	*d = (struct raster_point){dx / len, dy / len};
	return true;
}

bool line_cut(struct raster_point *a, struct raster_point *b, double x0, double y0, double x1,
	      double y1)
{
	double dx = b->x - a->x, dy = b->y - a->y, t0 = 0, t1 = 1;
	double far = fmax(fmax(fabs(a->x), fabs(a->y)), fmax(fabs(b->x), fabs(b->y)));

	if (!(far < NEAR))
		return cut_exact(a, b, x0, y0, x1, y1);
	if (!narrow_double(&t0, &t1, a->x, dx, x0, x1) ||
	    !narrow_double(&t0, &t1, a->y, dy, y0, y1))
		return false;
	struct raster_point na = {a->x + t0 * dx, a->y + t0 * dy};
	struct raster_point nb = {a->x + t1 * dx, a->y + t1 * dy};

	if (t0 > 0)
		*a = na;
	if (t1 < 1)
		*b = nb;
	return true;
}
