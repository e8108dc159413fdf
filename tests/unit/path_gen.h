/* SPDX-License-Identifier: MIT */
/*
 * Paths for the path and coverage tests, drawn from rnd() (tests/rng.h,
 * included first): curves closed by their chord whose control polygon is
 * convex (so the closed curve is convex, hence simple: a line crosses a
 * Bézier curve no more often than its control polygon), star-shaped
 * blobs with a hole wound the other way, and anything at all.
 */
#ifndef TESTS_PATH_GEN_H
#define TESTS_PATH_GEN_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include "../oracle/oracle.h"
#include "raster.h"

#define GEN_PI 3.14159265358979323846
#define GEN_MAX_OPS 64

struct gen_path {
	uint8_t ops[GEN_MAX_OPS];
	struct raster_point pts[3 * GEN_MAX_OPS];
	uint32_t nops, npts;
};

static inline struct raster_path gen_raster(const struct gen_path *g)
{
	return (struct raster_path){g->ops, g->nops, g->pts, g->npts};
}

static inline void gen_op(struct gen_path *g, uint8_t op, const struct raster_point *p, int n)
{
	g->ops[g->nops++] = op;
	for (int i = 0; i < n; i++)
		g->pts[g->npts++] = p[i];
}

/* A polar point about c. */
static inline struct raster_point gen_polar(struct raster_point c, double r, double a)
{
	return (struct raster_point){c.x + r * cos(a), c.y + r * sin(a)};
}

static inline double gen_cross(struct raster_point a, struct raster_point b, struct raster_point c)
{
	return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

/*
 * A quadratic (cubic when cubic) s px across from (0, 0) to (s, 0),
 * closed by its chord, its control polygon convex.
 */
static inline void gen_convex_curve(struct gen_path *g, double s, bool cubic)
{
	struct raster_point p[4];

	g->nops = g->npts = 0;
	for (;;) {
		p[0] = (struct raster_point){0, 0};
		p[3] = (struct raster_point){s, 0};
		p[1] = (struct raster_point){rnd_in(-0.5, 1.5) * s, rnd_in(0.05, 1) * s};
		p[2] = (struct raster_point){rnd_in(-0.5, 1.5) * s, rnd_in(0.05, 1) * s};
		if (!cubic)
			break;

		double t0 = gen_cross(p[3], p[0], p[1]), t1 = gen_cross(p[0], p[1], p[2]);
		double t2 = gen_cross(p[1], p[2], p[3]), t3 = gen_cross(p[2], p[3], p[0]);

		if ((t0 > 0 && t1 > 0 && t2 > 0 && t3 > 0) || (t0 < 0 && t1 < 0 && t2 < 0 && t3 < 0))
			break;
	}
	gen_op(g, RASTER_PATH_MOVE, p, 1);
	if (cubic) {
		gen_op(g, RASTER_PATH_CUBIC, p + 1, 3);
	} else {
		p[2] = p[3];
		gen_op(g, RASTER_PATH_QUAD, p + 1, 2);
	}
}

/*
 * A closed contour of k pieces (lines, quadratics, cubics) about c, its
 * points at radii r0 .. r1 and angles increasing within each piece's
 * wedge of 2 pi / k (k >= 4), so that every ray from c crosses it once;
 * reversed: wound the other way.
 */
static inline void gen_ring(struct gen_path *g, struct raster_point c, double r0, double r1, int k,
			    bool reversed)
{
	double step = 2 * GEN_PI / k * (reversed ? -1 : 1), a0 = rnd_in(0, 2 * GEN_PI);
	struct raster_point start = gen_polar(c, rnd_in(r0, r1), a0);

	gen_op(g, RASTER_PATH_MOVE, &start, 1);
	for (int i = 0; i < k; i++) {
		int type = rnd_int(1, 3);
		struct raster_point p[3];
		double f[3] = {rnd(), rnd(), rnd()};

		if (f[0] > f[1]) {
			double t = f[0];

			f[0] = f[1], f[1] = t;
		}
		for (int j = 0; j < type - 1; j++)
			p[j] = gen_polar(c, rnd_in(r0, r1), a0 + step * (i + (type == 2 ? f[2] : f[j])));
		p[type - 1] = i == k - 1 ? start : gen_polar(c, rnd_in(r0, r1), a0 + step * (i + 1));
		gen_op(g, (uint8_t)type, p, type);
	}
}

/* A blob of radius about r about c, with a hole wound the other way when hole. */
static inline void gen_blob(struct gen_path *g, struct raster_point c, double r, bool hole)
{
	g->nops = g->npts = 0;
	gen_ring(g, c, 0.8 * r, r, rnd_int(4, 9), false);
	if (hole)
		gen_ring(g, c, 0.2 * r, 0.5 * r, rnd_int(4, 7), true);
}

/* Anything: contours of random pieces with points in [x0, x1) x [y0, y1). */
static inline void gen_any(struct gen_path *g, double x0, double y0, double x1, double y1)
{
	int contours = rnd_int(1, 3);

	g->nops = g->npts = 0;
	for (int c = 0; c < contours; c++) {
		int k = rnd_int(1, 8);

		for (int i = 0; i <= k; i++) {
			int type = i ? rnd_int(1, 3) : 0, n = type ? type : 1;
			struct raster_point p[3];

			for (int j = 0; j < n; j++)
				p[j] = (struct raster_point){rnd_in(x0, x1), rnd_in(y0, y1)};
			gen_op(g, (uint8_t)type, p, n);
		}
	}
}

/* The path's points mapped by m. */
static inline void gen_map(struct gen_path *g, const struct raster_affine *m)
{
	for (uint32_t i = 0; i < g->npts; i++) {
		struct raster_point p = g->pts[i];

		g->pts[i] = (struct raster_point){m->xx * p.x + m->xy * p.y + m->x0,
						  m->yx * p.x + m->yy * p.y + m->y0};
	}
}

/* A rotation by a and a scale by k about the origin, then a shift. */
static inline struct raster_affine gen_rotation(double a, double k, double x, double y)
{
	return (struct raster_affine){k * cos(a), -k * sin(a), k * sin(a), k * cos(a), x, y};
}

/* The box of the path's points (the curves lie inside it). */
static inline void gen_box(const struct gen_path *g, double *x0, double *y0, double *x1, double *y1)
{
	*x0 = *y0 = INFINITY;
	*x1 = *y1 = -INFINITY;
	for (uint32_t i = 0; i < g->npts; i++) {
		*x0 = fmin(*x0, g->pts[i].x), *x1 = fmax(*x1, g->pts[i].x);
		*y0 = fmin(*y0, g->pts[i].y), *y1 = fmax(*y1, g->pts[i].y);
	}
}

/* The path flattened by the oracle within tol. */
static inline int gen_oracle(const struct gen_path *g, double tol, struct oracle_poly *poly)
{
	struct oracle_pt o[3 * GEN_MAX_OPS];

	for (uint32_t i = 0; i < g->npts; i++)
		o[i] = (struct oracle_pt){g->pts[i].x, g->pts[i].y};
	return oracle_flatten(g->ops, g->nops, o, g->npts, tol, poly);
}

#endif
