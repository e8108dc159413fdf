/* SPDX-License-Identifier: MIT */
/*
 * An outline's quadratics flattened into chords that straddle the curve,
 * for the masks and fills text_draw makes: within the rasterizer's
 * RASTER_PATH_TOLERANCE of the curve like raster_path_flatten's chords,
 * with about 1/sqrt 2 as many of them (the exact fill's work follows the
 * chords).
 *
 * On a quadratic B(t) = p0 + t b + t^2 a (a = p0 - 2 p1 + p2) the chord
 * from B(t0) to B(t1) differs from the curve at the same t by
 * a (t - t0)(t - t1): along a, from 0 at its ends to |a| h^2 / 4 at its
 * middle (h = t1 - t0), all on one side. raster_path_flatten keeps that
 * within the tolerance tol. Here the points between the curve's ends are
 * moved by -a h^2 / 8, so that the difference runs from -|a| h^2 / 8 to
 * |a| h^2 / 8 along a: within tol when |a| h^2 <= 8 tol, twice the square
 * of raster_path_flatten's step. The two chords at the curve's ends,
 * which start on the curve, are END h long in t: their difference,
 * a h^2 (END^2 u (u - 1) + u / 8) at u in [0, 1] of the chord, stays
 * within |a| h^2 / 8 as long as END^2 <= (3 + 2 sqrt 2) / 8 (END at most
 * 0.8536). A curve that one chord keeps within tol, or that this cuts
 * into no fewer chords than raster_path_flatten, is cut as
 * raster_path_flatten cuts it. Lines and moves are mapped as they are; an
 * outline with cubics is left to raster_path_flatten.
 */
#include <errno.h>
#include <math.h>

#include "engine.h"

/* The end chords' length in t, as a part of the others' (below the bound 0.8536). */
#define END 0.85

/*
 * How a quadratic with second difference |a| = d is cut: n chords (the
 * last one ending on p2), straddling (*inner the interior chords' length
 * in t) or, when inner is 0, raster_path_flatten's equal steps.
 */
struct cut {
	uint64_t n;
	double inner;
};

static struct cut cut_quad(double d, double tol)
{
	double r = sqrt(d / (4 * tol)), s = sqrt(d / (8 * tol)) - 2 * END;
	uint64_t n0, m;

	if (!(d / 4 > tol))
		return (struct cut){1, 0};
	if (!(r <= RASTER_PATH_MAX_POINTS))
		return (struct cut){(uint64_t)RASTER_PATH_MAX_POINTS + 1, 0};
	n0 = (uint64_t)ceil(r);
	while (d / 4 > tol * (double)n0 * (double)n0)
		n0++;
	/* the fewest interior chords m, of 1 / (m + 2 END) in t, with d h^2 <= 8 tol */
	m = s > 0 ? (uint64_t)ceil(s) : 0;
	while (m > 0 && d <= 8 * tol * ((double)m - 1 + 2 * END) * ((double)m - 1 + 2 * END))
		m--;
	while (d > 8 * tol * ((double)m + 2 * END) * ((double)m + 2 * END))
		m++;
	if (m + 2 >= n0)
		return (struct cut){n0, 0};
	return (struct cut){m + 2, 1 / ((double)m + 2 * END)};
}

/* The chords' ends after p[0] of the quadratic p[0 .. 2] cut by c, into at. */
static void put_quad(const struct raster_point p[3], struct cut c, struct raster_point *at)
{
	double bx = 2 * (p[1].x - p[0].x), by = 2 * (p[1].y - p[0].y);
	double ax = p[0].x - 2 * p[1].x + p[2].x, ay = p[0].y - 2 * p[1].y + p[2].y;
	double h = c.inner, lift = -h * h / 8, t0 = END * h;

	for (uint64_t i = 1; i < c.n; i++) {
		double t = h ? t0 + (double)(i - 1) * h : (double)i / (double)c.n;

		at[i - 1] = (struct raster_point){p[0].x + t * (bx + t * ax) + lift * ax,
						  p[0].y + t * (by + t * ay) + lift * ay};
	}
	at[c.n - 1] = p[2];
}

/* Room in e's flattening scratch for n more points after npts: 0, -ENOMEM or -E2BIG. */
static int room(struct text_engine *e, uint64_t npts, uint64_t n)
{
	if (npts + n > RASTER_PATH_MAX_POINTS)
		return -E2BIG;
	return engine_flat_scratch(e, (uint32_t)(npts + n), 0);
}

int outline_flatten(struct text_engine *e, const struct outline *o, const struct raster_affine *a,
		    struct glyph_poly *out)
{
	const struct raster_path *p = &o->path;
	struct raster_point q[3], cur = {0, 0};
	uint32_t nc = 0, k = 0;
	uint64_t npts = 0;
	int err;

	for (uint32_t i = 0; i < p->nops; i++)
		if (p->ops[i] == RASTER_PATH_CUBIC)
			return 1;
	for (uint32_t i = 0; i < p->nops; i++) {
		uint8_t op = p->ops[i];
		uint32_t n = op == RASTER_PATH_QUAD ? 2 : 1;
		struct cut c = {1, 0};

		for (uint32_t j = 0; j < n; j++)
			q[j] = outline_point(a, p->pts[k++]);
		if (op == RASTER_PATH_QUAD) {
			double ax = cur.x - 2 * q[0].x + q[1].x, ay = cur.y - 2 * q[0].y + q[1].y;

			c = cut_quad(sqrt(ax * ax + ay * ay), RASTER_PATH_TOLERANCE);
		}
		if (!nc && op != RASTER_PATH_MOVE)
			return -EINVAL;
		err = room(e, npts, c.n);
		if (!err && op == RASTER_PATH_MOVE)
			err = engine_flat_scratch(e, 0, nc + 1);
		if (err)
			return err;
		if (op == RASTER_PATH_QUAD)
			put_quad((const struct raster_point[3]){cur, q[0], q[1]}, c,
				 e->flat_pts + npts);
		else
			e->flat_pts[npts] = q[0];
		if (op == RASTER_PATH_MOVE)
			e->flat_counts[nc++] = 0;
		e->flat_counts[nc - 1] += (uint32_t)c.n;
		npts += c.n;
		cur = q[n - 1];
	}
	*out = (struct glyph_poly){e->flat_pts, e->flat_counts, nc, (uint32_t)npts};
	return 0;
}
