// SPDX-License-Identifier: MIT
/*
 * raster_tessellate and the fill method RASTER_METHOD_TESSELLATE against
 * oracles computed here: the winding number of a point (triangles that
 * contain it: one inside, none outside), shoelace areas, and the scanline
 * fill's pixels for the same polygon and style.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../oracle/oracle.h"
#include "raster.h"

#define MAXPTS 4096
#define PI 3.14159265358979323846

struct poly {
	struct raster_point p[MAXPTS];
	uint32_t counts[8];
	uint32_t nc, n;
	bool simple;		/* no two edges cross: the area is the shoelace's */
};

static uint64_t rng = 0x1234567887654321u;

static double rnd(void)
{
	rng ^= rng >> 12;
	rng ^= rng << 25;
	rng ^= rng >> 27;
	return (double)((rng * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}

static void add_contour(struct poly *q, const struct raster_point *p, uint32_t n)
{
	memcpy(q->p + q->n, p, n * sizeof(*p));
	q->counts[q->nc++] = n;
	q->n += n;
}

/* A star-shaped contour about (cx, cy): n points at increasing angles, radii in [r0, r1]. */
static void star(struct poly *q, double cx, double cy, uint32_t n, double r0, double r1,
		 bool alternate, bool reverse)
{
	struct raster_point p[MAXPTS];

	for (uint32_t i = 0; i < n; i++) {
		double a = 2 * PI * (reverse ? n - i : i) / n;
		double r = alternate ? (i & 1 ? r0 : r1) : r0 + (r1 - r0) * rnd();

		p[i] = (struct raster_point){ cx + r * cos(a), cy + r * sin(a) };
	}
	add_contour(q, p, n);
}

/* Kind 0 convex, 1 concave, 2 star, 3 with holes, 4 self-intersecting, within [0, size). */
static void make_poly(struct poly *q, int kind, double size)
{
	double c = size / 2, r = size * 0.45;

	q->nc = q->n = 0;
	q->simple = kind < 4;
	switch (kind) {
	case 0:
		star(q, c, c, 3 + (uint32_t)(rnd() * 20), r, r, false, rnd() < 0.5);
		break;
	case 1:
		star(q, c, c, 5 + (uint32_t)(rnd() * 60), r * 0.2, r, false, rnd() < 0.5);
		break;
	case 2:
		star(q, c, c, 2 * (3 + (uint32_t)(rnd() * 30)), r * 0.4, r, true, rnd() < 0.5);
		break;
	case 3:
		star(q, c, c, 4 + (uint32_t)(rnd() * 30), r * 0.8, r, false, false);
		star(q, c - r * 0.3, c, 3 + (uint32_t)(rnd() * 10), r * 0.1, r * 0.25, false, true);
		star(q, c + r * 0.35, c, 3 + (uint32_t)(rnd() * 10), r * 0.1, r * 0.25, false, true);
		break;
	default: {
		struct raster_point p[64];
		uint32_t n = 3 + (uint32_t)(rnd() * 40);

		for (uint32_t i = 0; i < n; i++)
			p[i] = (struct raster_point){ size * rnd(), size * rnd() };
		add_contour(q, p, n);
		if (rnd() < 0.5) {
			n = 3 + (uint32_t)(rnd() * 10);
			for (uint32_t i = 0; i < n; i++)
				p[i] = (struct raster_point){ size * rnd(), size * rnd() };
			add_contour(q, p, n);
		}
	}
	}
}

/* The winding number of (x, y) around q, by signed crossings of the ray to +x. */
static int winding(const struct poly *q, double x, double y)
{
	const struct raster_point *p = q->p;
	int w = 0;

	for (uint32_t c = 0; c < q->nc; p += q->counts[c], c++) {
		for (uint32_t i = 0; i < q->counts[c]; i++) {
			struct raster_point a = p[i], b = p[(i + 1) % q->counts[c]];
			double s = (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);

			if (a.y <= y && b.y > y && s > 0)
				w++;
			else if (b.y <= y && a.y > y && s < 0)
				w--;
		}
	}
	return w;
}

/* Distance from (x, y) to the nearest edge of q. */
static double edge_distance(const struct poly *q, double x, double y)
{
	const struct raster_point *p = q->p;
	double d = INFINITY;

	for (uint32_t c = 0; c < q->nc; p += q->counts[c], c++) {
		for (uint32_t i = 0; i < q->counts[c]; i++) {
			struct raster_point a = p[i], b = p[(i + 1) % q->counts[c]];
			double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
			double t = l2 > 0 ? fmin(fmax(((x - a.x) * dx + (y - a.y) * dy) / l2, 0), 1) : 0;

			d = fmin(d, hypot(x - a.x - t * dx, y - a.y - t * dy));
		}
	}
	return d;
}

static double cross(struct raster_point a, struct raster_point b, struct raster_point c)
{
	return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

static bool strictly_inside(const struct raster_triangle *t, double x, double y)
{
	struct raster_point p = { x, y };

	return cross(t->a, t->b, p) > 0 && cross(t->b, t->c, p) > 0 && cross(t->c, t->a, p) > 0;
}

static double shoelace(const struct poly *q)
{
	const struct raster_point *p = q->p;
	double s = 0;

	for (uint32_t c = 0; c < q->nc; p += q->counts[c], c++) {
		double a = 0;

		for (uint32_t i = 0; i < q->counts[c]; i++) {
			struct raster_point u = p[i], v = p[(i + 1) % q->counts[c]];

			a += u.x * v.y - v.x * u.y;
		}
		s += a / 2;
	}
	return fabs(s);
}

struct verdict {
	int bad_tri, bad_points, points;
	double area;
};

/*
 * Checks the triangles of q under rule at random points and a grid's centres
 * (a little off the diagonals, where the triangles of a square meet).
 */
static struct verdict judge(const struct poly *q, enum raster_fill_rule rule,
			    const struct raster_triangle *t, size_t n, double size, double eps)
{
	struct verdict v = { 0 };

	for (size_t i = 0; i < n; i++) {
		double a = cross(t[i].a, t[i].b, t[i].c);

		v.bad_tri += !(a > 0) || !isfinite(t[i].a.x + t[i].a.y + t[i].b.x + t[i].b.y +
						   t[i].c.x + t[i].c.y);
		v.area += a / 2;
	}
	for (int k = 0; k < 1024 + 32 * 32; k++) {
		double x = k < 1024 ? size * rnd() : size * ((k - 1024) % 32 + 0.5) / 32;
		double y = k < 1024 ? size * rnd() : size * ((k - 1024) / 32 + 0.5123) / 32;
		int w = winding(q, x, y);
		int in = rule == RASTER_FILL_EVEN_ODD ? (w & 1) : w != 0, hits = 0;

		if (edge_distance(q, x, y) < eps)
			continue;
		for (size_t i = 0; i < n; i++)
			hits += strictly_inside(&t[i], x, y);
		v.points++;
		v.bad_points += hits != in;
	}
	return v;
}

/* Every kind of polygon, both rules: one triangle over inside points, none outside. */
static void test_triangles_cover_the_region_once(void)
{
	struct raster_ctx *ctx = raster_ctx_create();
	static struct poly q;
	int bad = 0, badtri = 0, badarea = 0, tried = 0;

	for (int it = 0; it < 200; it++) {
		int kind = it % 5;
		enum raster_fill_rule rule = (it / 5) & 1 ? RASTER_FILL_EVEN_ODD : RASTER_FILL_NONZERO;
		const struct raster_triangle *t;
		size_t n;

		make_poly(&q, kind, 100);
		CHECK(raster_tessellate(ctx, q.p, q.counts, q.nc, rule, &t, &n) == 0, "failed");

		struct verdict v = judge(&q, rule, t, n, 100, 1e-6);

		tried += v.points;
		bad += v.bad_points;
		badtri += v.bad_tri;
		if (q.simple && fabs(v.area - shoelace(&q)) > 1e-9 * shoelace(&q) + 1e-9)
			badarea++;
	}
	CHECK(bad == 0, "%d of %d points covered wrongly", bad, tried);
	CHECK(badtri == 0, "%d triangles without positive area or not finite", badtri);
	CHECK(badarea == 0, "%d simple polygons whose triangles' area is not theirs", badarea);
	raster_ctx_destroy(ctx);
}

/* The same at scales from 1e-100 to 1e100, where only relative precision is left. */
static void test_extreme_scales(void)
{
	struct raster_ctx *ctx = raster_ctx_create();
	static struct poly q;
	int bad = 0;
	const double scales[] = { 1e-100, 1e-9, 1e9, 1e100 };

	for (int it = 0; it < 40; it++) {
		double s = scales[it % 4];
		const struct raster_triangle *t;
		size_t n;

		make_poly(&q, (it / 4) % 5, 100 * s);
		CHECK(raster_tessellate(ctx, q.p, q.counts, q.nc, RASTER_FILL_NONZERO, &t, &n) == 0,
		      "failed");

		struct verdict v = judge(&q, RASTER_FILL_NONZERO, t, n, 100 * s, 1e-6 * s);

		bad += v.bad_points + v.bad_tri;
	}
	CHECK(bad == 0, "%d points or triangles wrong", bad);
	raster_ctx_destroy(ctx);
}

/* Collinear overlapping edges, vertices on edges, repeated points, near-horizontal edges. */
static void test_degenerate_contours(void)
{
	struct raster_ctx *ctx = raster_ctx_create();
	static struct poly q;
	static const struct raster_point shapes[][8] = {
		{ { 0, 0 }, { 10, 0 }, { 10, 10 }, { 0, 10 }, { 0, 0 }, { 10, 0 }, { 10, 10 }, { 0, 10 } },
		{ { 0, 0 }, { 10, 0 }, { 10, 5 }, { 5, 5 }, { 10, 5 }, { 10, 10 }, { 0, 10 }, { 0, 0 } },
		{ { 0, 0 }, { 20, 1e-12 }, { 20, 10 }, { 10, 5 }, { 0, 10 - 1e-13 }, { 0, 5 }, { 0, 5 }, { 0, 5 } },
		{ { 0, 0 }, { 10, 10 }, { 10, 0 }, { 0, 10 }, { 5, 5 }, { 5, 0 }, { 5, 10 }, { 5, 5 } },
		{ { 3, 3 }, { 3, 3 }, { 3, 3 }, { 7, 3 }, { 7, 3 }, { 7, 7 }, { 3, 7 }, { 3, 3 } },
	};
	int bad = 0;

	for (size_t s = 0; s < sizeof(shapes) / sizeof(shapes[0]); s++) {
		for (int rule = 0; rule < 2; rule++) {
			const struct raster_triangle *t;
			size_t n;

			q.nc = q.n = 0;
			add_contour(&q, shapes[s], 8);
			CHECK(raster_tessellate(ctx, q.p, q.counts, q.nc, rule, &t, &n) == 0, "failed");

			struct verdict v = judge(&q, rule, t, n, 20, 1e-6);

			bad += v.bad_points + v.bad_tri;
		}
	}
	CHECK(bad == 0, "%d points or triangles wrong", bad);
	raster_ctx_destroy(ctx);
}

/*
 * A fuzzed polygon of vertices from 1e-309 to 1e265 px: scaled, the edges
 * near the origin lie 2^-870 apart, where their x order at the sweep line
 * disagrees with the active list's by rounding, which left the winding
 * number of an edge that joined there unset.
 */
static void test_x_order_off_by_rounding(void)
{
	static const struct raster_point pts[] = {
		{ 0x1.0000000000000p-6, 0x1.0000000000000p-6 },
		{ 0x1.4010000000000p+7, 0x1.0000000000000p-5 },
		{ -0x1.4000000000000p+5, 0x1.0000000000000p-6 },
		{ 0x1.8040000000000p+4, 0x1.f600000000000p+2 }, { 0x1.fd00000000000p+2, 0 },
		{ 0x1.0000000000000p-5, 0 }, { 0x1.8000000000000p+0, 0 },
		{ 0x1.0000000000000p-3, 0x1.f700000000000p+2 }, { 0x0.001fd00030001p-1022, 0 },
		{ 0, -0x1.b800000000000p+7 }, { 0x0.00000000000c9p-1022, 0 }, { 0, 0 },
		{ 0x1.0000000000000p+2, 0x1.fd00000000000p+2 }, { 0x1.3000000000000p-1, 0 },
		{ 0x1.8040000000000p+4, 0x1.f600000000000p+2 }, { 0x1.fd00000000000p+2, 0 },
		{ 0x1.4010000000000p+7, 0 }, { 0x1.a594000000000p+8, 0x1.9594000000000p+8 },
		{ 0x1.9594000000000p+8, 0x1.9594000000000p+8 },
		{ -0x1.e66c000000000p+8, 0x1.9594000000000p+8 },
		{ 0x1.9594000000000p+8, 0x1.e000000000000p-2 },
		{ 0x1.4160000000000p+7, 0x1.0000000000000p-6 },
		{ 0x1.8000000000000p-5, 0x1.8000000000000p-4 },
		{ 0x0.61800089d0006p-1022, 0x1.2000000000000p-3 },
		{ 0x0.0660008400001p-1022, 0x1.4000000000000p-4 }, { 0x0.72400027d0003p-1022, 0 },
		{ 0x1.4000000000000p-4, 0x0.30b0001480000p-1022 }, { 0, 0x1.8000000000000p-4 },
		{ 0x1.0000000000000p-4, 0x1.0000000000000p-3 },
		{ 0x1.c000000000000p-4, 0x1.2000000000000p-3 },
		{ 0x0.0ce0008330004p-1022, 0x1.4000000000000p-4 },
		{ 0x1.0000000000000p-6, 0x1.0000000000000p-5 }, { 0x1.4000000000000p-4, 0 },
		{ 0x1.c000000000000p-4, 0x0.31c00040b0000p-1022 }, { 0, 0x1.8000000000000p-4 },
		{ 0x1.0000000000000p-6, 0x1.0000000000000p-3 },
		{ 0x1.0034200068605p+769, 0x1.5c00000000000p+8 },
		{ 0x1.1400000000000p+8, -0x1.a800000000000p+7 },
		{ 0x1.9800000000000p+7, 0x1.d400000000000p+8 },
		{ -0x1.1000000000000p+6, 0x1.c000000000000p+4 }, { 0, 0x1.6000000000000p+7 },
		{ -0x1.d800000000000p+7, 0x1.e000000000000p+7 },
		{ 0x1.c000000000000p+8, -0x1.9c00000000000p+8 },
		{ -0x1.6000000000000p+5, 0x1.c000000000000p+4 },
		{ 0x1.6000000000000p+7, 0x1.5000000000000p+8 },
		{ 0x1.7c00000000000p+8, 0x1.a400000000000p+8 },
		{ 0x1.9000000000000p+7, -0x1.5800000000000p+7 },
		{ -0x1.f000000000000p+7, 0x1.cc00000000000p+8 },
		{ -0x1.3000000000000p+8, -0x1.c000000000000p+4 },
		{ 0x1.f800000000000p+7, 0x1.9000000000000p+6 },
		{ -0x1.5800000000000p+8, 0x1.6800000000000p+7 },
		{ -0x1.0c00000000000p+8, -0x1.ac00000000000p+8 },
		{ 0x1.c000000000000p+7, 0x1.1000000000000p+6 },
		{ 0x1.a000000000000p+8, 0x1.9800000000000p+8 },
		{ 0x1.4800000000000p+7, 0x1.f000000000000p+8 },
		{ -0x1.5000000000000p+6, -0x1.0800000000000p+7 },
		{ 0x1.b400000000000p+8, 0x1.c000000000000p+8 },
		{ -0x1.9800000000000p+7, -0x1.6000000000000p+6 },
		{ 0x1.0000000000000p+5, 0x1.4000000000000p+4 },
		{ -0x1.6000000000000p+6, 0x1.e000000000000p+6 },
		{ 0x1.4800000000000p+7, -0x1.bc00000000000p+8 },
		{ 0x1.1000000000000p+8, 0x1.a000000000000p+6 },
		{ 0x1.e400000000000p+8, 0x1.e000000000000p+8 },
		{ -0x1.d000000000000p+8, -0x1.c800000000000p+8 },
		{ -0x1.e800000000000p+8, -0x1.7000000000000p+6 },
		{ 0x1.bc00000000000p+8, 0x1.b000000000000p+8 },
		{ 0x1.1400000000000p+8, -0x1.2800000000000p+7 },
		{ 0x1.a000000000000p+7, -0x1.c000000000000p+5 },
		{ -0x1.1000000000000p+6, 0x1.e000000000000p+5 },
		{ -0x1.0000000000000p+2, -0x1.c800000000000p+8 },
		{ -0x1.e000000000000p+7, 0x1.2000000000000p+7 },
		{ 0x1.c000000000000p+8, -0x1.d800000000000p+8 },
		{ -0x1.4000000000000p+5, -0x1.8000000000000p+8 },
		{ 0x1.6000000000000p+7, -0x1.c000000000000p+5 },
		{ 0x1.7800000000000p+8, 0x1.a400000000000p+8 },
		{ 0x1.8800000000000p+7, -0x1.a000000000000p+7 },
		{ -0x1.e800000000000p+7, -0x1.0800000000000p+7 },
		{ -0x1.2c00000000000p+8, 0x1.0000000000000p+2 },
		{ 0x1.f800000000000p+7, -0x1.d400000000000p+8 },
		{ -0x1.5800000000000p+8, 0x1.7000000000000p+7 },
		{ -0x1.0c00000000000p+8, -0x1.8c00000000000p+8 },
		{ 0x1.c800000000000p+7, -0x1.3800000000000p+8 },
		{ 0x1.a000000000000p+8, -0x1.4000000000000p+4 },
		{ 0x1.4800000000000p+7, 0x1.9400000000000p+8 },
		{ -0x1.6000000000000p+6, -0x1.0c00000000000p+8 },
		{ 0x1.b400000000000p+8, -0x1.a800000000000p+7 },
		{ -0x1.9000000000000p+7, -0x1.c000000000000p+5 },
		{ 0x1.0000000000000p+5, -0x1.dc00000000000p+8 },
		{ -0x1.6000000000000p+6, 0x1.c000000000000p+7 },
		{ 0x1.4800000000000p+7, -0x1.4400000000000p+8 },
		{ 0x1.1000000000000p+8, -0x1.e000000000000p+7 },
		{ 0x1.e800000000000p+8, 0x1.0000000000000p+4 },
		{ -0x1.d000000000000p+8, 0x1.8000000000000p+8 },
		{ -0x1.ec00000000000p+8, -0x1.4800000000000p+8 },
		{ 0x1.b800000000000p+8, -0x1.2000000000000p+8 },
		{ 0x1.1400000000000p+8, -0x1.c000000000000p+6 },
		{ 0x1.a800000000000p+7, -0x1.e800000000000p+8 },
		{ -0x1.1000000000000p+6, 0x1.0c00000000000p+8 },
		{ -0x1.0000000000000p+2, -0x1.f000000000000p+7 },
		{ -0x1.e800000000000p+7, -0x1.5000000000000p+7 },
		{ 0x1.c000000000000p+8, 0x1.a000000000000p+5 },
		{ -0x1.4000000000000p+5, 0x1.7000000000000p+8 },
		{ 0x1.6000000000000p+7, -0x1.8800000000000p+8 },
		{ 0x1.7800000000000p+8, -0x1.6c00000000000p+8 },
		{ 0x1.8800000000000p+7, -0x1.5000000000000p+7 },
		{ -0x1.e800000000000p+7, -0x1.f000000000000p+8 },
		{ -0x1.2c00000000000p+8, 0x1.3800000000000p+8 },
		{ 0x1.f800000000000p+7, -0x1.6000000000000p+7 },
		{ -0x1.5c00000000000p+8, -0x1.9000000000000p+6 },
		{ -0x1.1000000000000p+8, 0x1.5000000000000p+6 },
		{ 0x1.d000000000000p+7, 0x1.5c00000000000p+8 },
		{ 0x1.a400000000000p+8, -0x1.c800000000000p+8 },
		{ 0x1.4800000000000p+7, -0x1.bc00000000000p+8 },
		{ -0x1.7000000000000p+6, -0x1.b800000000000p+7 },
		{ 0x1.b000000000000p+8, -0x1.f400000000000p+8 },
		{ -0x1.9000000000000p+7, 0x1.6400000000000p+8 },
		{ 0x1.2000000000000p+5, -0x1.9000000000000p+6 },
		{ -0x1.6000000000000p+6, -0x1.c000000000000p+4 },
		{ 0x1.4000000000000p+7, 0x1.d000000000000p+6 },
		{ 0x1.1000000000000p+8, 0x1.4800000000000p+8 },
		{ 0x1.e800000000000p+8, 0x1.f800000000000p+8 },
		{ -0x1.cc00000000000p+8, 0x1.f800000000000p+8 },
		{ -0x1.ec00000000000p+8, -0x1.1400000000000p+8 },
		{ 0x1.b400000000000p+8, -0x1.fc00000000000p+8 },
		{ 0x1.1800000000000p+8, 0x1.9400000000000p+8 },
		{ 0x1.a800000000000p+7, -0x1.8000000000000p+4 },
		{ -0x1.0000000000000p+6, 0x1.4000000000000p+5 },
		{ -0x1.0000000000000p+3, 0x1.2800000000000p+7 },
		{ -0x1.e800000000000p+7, 0x1.3000000000000p+8 },
		{ 0x1.c400000000000p+8, 0x1.b800000000000p+8 },
		{ -0x1.2000000000000p+5, 0x1.ac00000000000p+8 },
		{ 0x1.6000000000000p+7, -0x1.4800000000000p+8 },
		{ 0x1.7400000000000p+8, -0x1.0000000000000p+9 },
		{ 0x1.8000000000000p+7, 0x1.c000000000000p+8 },
		{ -0x1.e000000000000p+7, 0x1.a000000000000p+5 },
		{ -0x1.2800000000000p+8, 0x1.b000000000000p+6 },
		{ 0x1.f800000000000p+7, 0x1.6000000000000p+7 },
		{ -0x1.6000000000000p+8, 0x1.1800000000000p+8 },
		{ -0x1.1000000000000p+8, 0x1.7400000000000p+8 },
		{ 0x1.d000000000000p+7, 0x1.6000000000000p+8 },
		{ 0x1.a800000000000p+8, -0x1.7c00000000000p+8 },
		{ 0x1.4800000000000p+7, -0x1.0000000000000p+9 },
		{ -0x1.7000000000000p+6, 0x1.f000000000000p+8 },
		{ 0x1.b000000000000p+8, 0x1.0000000000000p+7 },
		{ -0x1.8800000000000p+7, 0x1.6000000000000p+7 },
		{ 0x1.2000000000000p+5, 0x1.9800000000000p+7 },
		{ -0x1.7000000000000p+6, 0x1.0000000000000p+8 },
		{ 0x1.3800000000000p+7, 0x1.3400000000000p+8 },
		{ 0x1.1000000000000p+8, 0x1.1400000000000p+8 }, { 0x1.ec00000000000p+8, 0 },
		{ 0x1.0000000000000p-4, 0x1.2000000000000p-3 }, { 0, 0x1.0000000000000p-3 },
		{ 0x1.0000000000000p-6, 0x1.8000000000000p-4 },
		{ 0x0.6fc0003090005p-1022, 0x0.0ad0003550000p-1022 }, { 0, 0x1.0000000000000p-5 },
		{ 0x1.0000000000000p-5, 0x1.4000000000000p-4 },
		{ 0x1.8000000000000p-4, 0x1.0000000000000p-3 },
		{ 0x1.8000000000000p-4, 0x1.2000000000000p-3 },
		{ 0x1.0000000000000p-5, 0x1.0000000000000p-3 }, { 0, 0x1.8000000000000p-4 },
		{ 0x1.8000000000000p-5, 0x0.0dc0006dc0002p-1022 }, { 0x1.8000000000000p-4, 0 },
		{ 0x0.06300028f0001p-1022, 0x1.4000000000000p-4 },
		{ 0x0.72100084f0003p-1022, 0x1.2000000000000p-3 },
		{ 0x1.4000000000000p-4, 0x1.0000000000000p-3 },
		{ 0x1.0000000000000p-6, 0x0.2e60000ac0005p-1022 },
		{ 0x1.0000000000000p-4, 0x0.0b800073f0000p-1022 },
		{ 0x0.0d400029f0004p-1022, 0x1.4000000000000p-4 },
		{ 0x1.0000000000000p-6, 0x1.0000000000000p-3 },
		{ 0x1.4000000000000p-4, 0x1.2000000000000p-3 },
		{ 0x1.c000000000000p-4, 0x1.0000000000000p-3 },
		{ 0x1.0000000000000p-4, 0x0.2d500007c0005p-1022 },
		{ 0x1.0000000000000p-6, 0x0.0be0005e60000p-1022 },
		{ 0x0.3550002af0006p-1022, 0x1.8000000000000p+1 },
		{ 0x1.8300000000000p+8, 0x1.4000000000000p-4 },
		{ 0x1.1800000000000p+5, -0x1.0800000000000p+5 }, { 0x1.f600000000000p+2, 0 }, { 0, 0 },
		{ 0, 0x1.d000000000000p+7 }, { 0x1.0400000000000p+1, 0 },
		{ 0x1.9bd8000000000p+8, 0x1.0000000000000p+8 },
		{ -0x1.0000000000000p+9, -0x1.0000000000000p+9 }, { 0, 0x1.e000000000000p-2 },
		{ 0x1.9d9c000000000p+8, -0x1.9da0000000000p+8 },
		{ 0x1.9d9c000000000p+8, 0x1.9d9c000000000p+8 },
		{ 0x1.9d9c000000000p+8, 0x1.0000000000000p-5 },
		{ -0x1.0000000000000p+9, -0x1.23f8000000000p+8 },
		{ 0x1.2800000000000p+8, 0x1.a400000000000p+8 },
		{ 0x1.4000000000000p+8, 0x1.fc00000000000p+8 },
		{ 0x1.c400000000000p+8, 0x1.e000000000000p+8 },
		{ -0x1.8400000000000p+8, -0x1.8800000000000p+7 },
		{ -0x1.a000000000000p+8, -0x1.e000000000000p+7 },
		{ 0x1.0400000000000p+8, -0x1.d000000000000p+7 },
		{ 0x1.2000000000000p+5, -0x1.e000000000000p+7 },
		{ -0x1.2000000000000p+7, -0x1.0000000000000p+8 },
		{ 0x1.0000000000000p+7, -0x1.b000000000000p+7 },
		{ -0x1.7000000000000p+6, 0x1.d400000000000p+8 },
		{ 0x1.8c00000000000p+8, 0x1.fc00000000000p+8 },
		{ -0x1.b000000000000p+7, 0x1.b000000000000p+8 },
		{ 0x1.1000000000000p+7, -0x1.1000000000000p+8 },
		{ -0x1.f000000000000p+8, -0x1.3000000000000p+8 },
		{ 0x1.4000000000000p+8, -0x1.0000000000000p+8 },
		{ -0x1.4c00000000000p+8, -0x1.a800000000000p+7 },
		{ -0x1.d800000000000p+8, -0x1.7800000000000p+7 },
		{ 0x1.f800000000000p+7, -0x1.1800000000000p+7 },
		{ -0x1.6000000000000p+7, -0x1.fc00000000000p+8 },
		{ -0x1.6000000000000p+7, 0x1.fc00000000000p+8 },
		{ 0x1.c000000000000p+6, 0x1.7c00000000000p+8 },
		{ 0x1.0400000000000p+8, -0x1.5c00000000000p+8 },
		{ 0x1.9000000000000p+7, -0x1.7400000000000p+8 },
		{ 0x1.6000000000000p+6, -0x1.1c00000000000p+8 },
		{ 0x1.ec00000000000p+8, -0x1.7000000000000p+7 },
		{ -0x1.5800000000000p+8, -0x1.e000000000000p+6 },
		{ -0x1.a000000000000p+6, -0x1.0000000000000p+6 },
		{ -0x1.0000000000000p+4, -0x1.cc00000000000p+8 },
		{ 0x1.5000000000000p+8, 0x1.fc00000000000p+8 },
		{ 0x1.2800000000000p+8, 0x1.4800000000000p+8 },
		{ 0x1.4400000000000p+8, -0x1.a800000000000p+8 },
		{ 0x1.c400000000000p+8, -0x1.b400000000000p+8 },
		{ -0x1.8400000000000p+8, -0x1.3000000000000p+8 },
		{ -0x1.a400000000000p+8, -0x1.3000000000000p+7 },
		{ 0x1.0400000000000p+8, -0x1.a000000000000p+5 },
		{ 0x1.4000000000000p+5, 0x1.8000000000000p+3 },
		{ -0x1.2000000000000p+7, -0x1.9c00000000000p+8 },
		{ 0x1.0000000000000p+7, 0x1.f800000000000p+8 },
		{ -0x1.8000000000000p+6, 0x1.1400000000000p+8 },
		{ 0x1.8c00000000000p+8, -0x1.f400000000000p+8 },
		{ -0x1.a800000000000p+7, -0x1.f400000000000p+8 },
		{ 0x1.1000000000000p+7, 0x1.e000000000000p-2 }, { 0x1.4940000000000p+7, 0 },
		{ 0, -0x1.e6a0000000000p+5 }, { 0x1.6480000000000p+4, 0 }, { 0, 0 },
		{ 0x1.1000000000000p+5, 0 }, { 0, 0 }, { 0, -0x1.e000000000000p+5 },
		{ -0x1.2000000000000p+5, 0x1.fe00000000000p+1 },
		{ 0x1.4000000000000p-4, 0x1.8000000000000p-4 },
		{ -0x1.7e70006290000p+639, -0x1.de7e7e7e7e7e7p+630 },
		{ -0x1.007e7e7e7e7e7p-287, -0x1.f000000000000p+8 },
		{ -0x1.f000000000000p+6, 0x1.3c00000000000p+8 },
		{ 0x1.0000000000000p+4, -0x1.4c00000000000p+8 },
		{ 0x1.6000000000000p+6, -0x1.d400000000000p+8 },
		{ -0x1.6c00000000000p+8, 0x1.f800000000000p+7 },
		{ 0x1.f000000000000p+8, -0x1.6800000000000p+7 },
		{ 0x1.c000000000000p+7, -0x1.6000000000000p+7 },
		{ 0x1.bc00000000000p+8, 0x1.c000000000000p+6 },
		{ 0x1.c800000000000p+8, 0x1.0800000000000p+8 },
		{ -0x1.5c00000000000p+8, 0x1.9000000000000p+7 },
		{ -0x1.7000000000000p+6, 0x1.5000000000000p+6 }, { 0, 0x1.0000000000000p-4 },
		{ 0x1.8000000000000p-5, 0 }, { 0x1.8000000000000p-4, 0x1.0000000000000p-6 },
		{ 0x1.0000000000000p-3, 0x0.6fc00097b0005p-1022 },
		{ 0x1.0000000000000p-3, 0x1.8000000000000p-5 }, { 0x1.4000000000000p-4, 0 },
		{ 0x1.0000000000000p-5, 0x1.0000000000000p-5 }, { 0, 0x1.8000000000000p-4 },
		{ 0x0.32800069e0000p-1022, 0x1.0000000000000p-5 }, { 0x1.8000000000000p-4, 0 },
		{ 0x1.0000000000000p-3, 0x1.8000000000000p-5 },
		{ 0x1.2000000000000p-3, 0x0.61f00081c0006p-1022 },
		{ 0x1.4000000000000p-4, 0x0.0630002530001p-1022 }, { 0, 0x0.7220000fa0003p-1022 },
		{ 0x1.8000000000000p-5, 0x1.4000000000000p-4 },
		{ 0x1.8000000000000p-4, 0x1.0000000000000p-6 }, { 0x1.0000000000000p-3, 0 },
		{ 0x1.2000000000000p-3, 0x1.0000000000000p-4 },
		{ 0x1.0000000000000p-3, 0x1.c000000000000p-4 },
		{ 0x1.4000000000000p-4, 0x0.0d30002430004p-1022 }, { 0, 0x1.0000000000000p-6 },
		{ 0x1.0000000000000p-6, 0x1.4000000000000p-4 },
		{ 0x1.8000000000000p-5, 0x1.c000000000000p-4 },
		{ 0x1.8000000000000p-4, 0x1.0000000000000p-4 },
		{ 0x0.97400007b0008p-1022, 0x1.0000000000000p-6 },
		{ 0x1.0000000000000p-3, 0x0.6fb0005220005p-1022 },
		{ 0x1.0000000000000p-5, 0x1.8000000000000p-5 }, { 0, 0 },
		{ 0x1.0000000000000p-6, 0x1.0000000000000p-5 },
		{ 0x1.8000000000000p-5, 0x1.8000000000000p-4 },
		{ 0x1.8000000000000p-4, 0x1.8000000000000p-4 }, { 0x0.9710002960008p-1022, 0 },
		{ 0x0.50700030b0007p-1022, 0x0.61e0002250006p-1022 }, { 0, 0x0.0640001150001p-1022 },
		{ 0x1.8000000000000p-5, 0x0.7220006850003p-1022 },
		{ 0x0.96e0005820008p-1022, 0x1.0000000000000p-6 },
		{ 0x0.4fb0000ae0007p-1022, 0x1.0000000000000p-4 },
		{ 0x1.0000000000000p-5, 0x1.c000000000000p-4 }, { 0, 0x0.0d300011f0004p-1022 },
		{ 0x1.8000000000000p-5, 0x1.0000000000000p-6 },
		{ 0x1.8000000000000p-4, 0x1.4000000000000p-4 },
		{ 0x0.96b0007310008p-1022, 0x1.0000000000000p-4 },
		{ 0x0.4e800007a0007p-1022, 0x1.0000000000000p-6 },
		{ 0x1.0000000000000p-5, 0x0.6fb00008d0005p-1022 },
		{ 0x1.0000000000000p-6, 0x1.8000000000000p-5 },
		{ 0x1.8000000000000p-5, 0x1.8000000000000p-4 },
		{ 0x1.5400000000000p+1, 0x1.4c00000000000p+0 },
		{ 0x0.9670006730008p-1022, 0x1.8000000000000p-4 },
		{ 0x1.c000000000000p-4, 0x1.0000000000000p-5 },
		{ 0x0.1f90000420004p-1022, 0x1.8000000000000p-5 }, { 0, 0x0.61e0001330006p-1022 },
		{ 0x1.8000000000000p-5, 0x1.4210006bb0001p-1017 },
		{ 0x1.2000000000000p+5, 0x1.e680000000000p+3 },
		{ 0x1.2c60000000000p+5, 0x1.c880000000000p+4 },
		{ 0x1.ed40000000000p+4, 0x1.6080000000000p+4 },
		{ 0x1.3040000000000p+4, 0x1.4e00000000000p+2 },
		{ 0x1.eb00000000000p+2, 0x1.5c00000000000p+1 },
		{ 0x1.0e00000000000p+1, 0x1.2340000000000p+4 },
		{ 0x1.3e00000000000p+2, 0x1.cfc0000000000p+4 },
		{ 0x1.dc80000000000p+3, 0x1.a200000000000p+1 }, { 0, 0 },
		{ 0x1.2000000000000p-3, 0x1.1800000000000p+8 },
		{ 0x1.33a0000000000p+5, 0x1.e000000000000p+6 },
		{ 0x1.7800000000000p+8, 0x1.1000000000000p+8 },
		{ -0x1.6c00000000000p+8, 0x1.8800000000000p+7 },
		{ -0x1.4800000000000p+8, 0x1.3000000000000p+6 },
		{ -0x1.1800000000000p+7, 0x1.e800000000000p+8 },
		{ -0x1.ec00000000000p+8, -0x1.5000000000000p+8 },
		{ 0x1.2400000000000p+8, -0x1.7000000000000p+6 },
		{ -0x1.a800000000000p+7, -0x1.4000000000000p+4 },
		{ -0x1.0800000000000p+7, 0x1.4400000000000p+8 },
		{ 0x1.1000000000000p+6, 0x1.2400000000000p+8 },
		{ 0x1.6400000000000p+8, 0x1.5000000000000p+8 },
		{ -0x1.a800000000000p+8, 0x1.cc00000000000p+8 },
		{ -0x1.9400000000000p+8, -0x1.8c00000000000p+8 },
		{ -0x1.8800000000000p+7, -0x1.b000000000000p+8 },
		{ -0x1.f400000000000p+8, 0x1.0800000000000p+8 },
		{ 0x1.5000000000000p+8, 0x1.a000000000000p+5 },
		{ -0x1.1000000000000p+7, -0x1.1000000000000p+7 },
		{ -0x1.0000000000000p+6, 0x1.d000000000000p+6 },
		{ 0x1.9000000000000p+6, -0x1.b000000000000p+6 },
		{ 0x1.5000000000000p+8, 0x1.9000000000000p+8 },
		{ -0x1.e800000000000p+8, -0x1.9000000000000p+7 },
		{ 0x1.2800000000000p+7, 0x1.0000000000000p-4 },
		{ 0x1.c000000000000p-4, 0x1.0000000000000p-6 }, { 0x1.4000000000000p-4, 0 },
		{ 0x1.0000000000000p-6, 0x1.0000000000000p-6 }, { 0, 0x0.70200048e0003p-1022 },
		{ 0x1.c000000000000p-4, 0x1.2000000000000p-3 },
		{ 0x0.0d200094f0004p-1022, 0x1.c000000000000p-4 },
		{ 0x1.0000000000000p-6, 0x1.0000000000000p-4 },
		{ 0x1.4000000000000p-4, 0x1.0000000000000p-6 }, { 0x1.c000000000000p-4, 0 },
		{ 0x1.0000000000000p-4, 0x1.0000000000000p-6 }, { 0, 0x1.0000000000000p-4 },
		{ 0x1.0000000000000p-6, 0x1.c000000000000p-4 },
		{ 0x0.6fa0009290005p-1022, 0x1.2000000000000p-3 },
		{ 0x1.8000000000000p-5, 0x1.c000000000000p-4 }, { 0, 0x1.0000000000000p-4 },
		{ 0x1.0000000000000p-5, 0x1.0000000000000p-6 }, { 0x1.8000000000000p-4, 0 },
		{ 0x1.8000000000000p-4, 0x1.0000000000000p-6 },
		{ 0x1.0000000000000p-5, 0x1.0000000000000p-4 }, { 0, 0x1.c000000000000p-4 },
		{ 0x1.8000000000000p-5, 0x1.2000000000000p-3 },
		{ 0x0.61d0009430006p-1022, 0x1.c000000000000p-4 },
		{ 0x0.06400044e0001p-1022, 0x1.0000000000000p-6 },
		{ 0x0.7230000800003p-1022, 0x1.0000000000000p-6 },
		{ 0x1.4000000000000p-4, 0x1.0000000000000p-4 },
		{ 0x1.0000000000000p-6, 0x1.c000000000000p-4 }, { 0, 0x1.2000000000000p-3 },
		{ 0x1.0000000000000p-4, 0x1.2000000000000p-3 },
		{ 0x1.c000000000000p-4, 0x1.c000000000000p-4 },
		{ 0x0.0d100043b0004p-1022, 0x1.0000000000000p-6 }, { 0x1.0000000000000p-6, 0 },
		{ 0x1.4000000000000p-4, 0x1.0000000000000p-6 },
		{ 0x1.c000000000000p-4, 0x1.0000000000000p-4 },
		{ 0x1.0000000000000p-4, 0x1.c000000000000p-4 }, { 0, 0x1.2000000000000p-3 },
		{ 0x1.0000000000000p-6, 0x1.2000000000000p-3 },
		{ 0x0.6fa0007330005p-1022, 0x1.0000000000000p-4 },
		{ 0x1.8000000000000p-5, 0x1.0000000000000p-6 }, { 0, 0 },
		{ 0x1.0000000000000p-5, 0x1.0000000000000p-6 },
		{ 0x1.8000000000000p-4, 0x1.0000000000000p-4 },
		{ 0x1.8000000000000p-4, 0x1.c000000000000p-4 },
		{ 0x1.9408000000000p+8, 0x1.9594000000000p+8 },
		{ 0x1.9594000000000p+8, 0x1.9594000000000p+8 },
		{ 0x1.1e00000000000p+2, -0x1.0000000000000p+1 }, { 0x1.c000000000000p-4, 0 },
		{ 0x1.0100000000000p+2, 0x1.1000000000000p+8 },
		{ 0x1.0800000000000p+8, 0x1.b800000000000p+8 },
		{ -0x1.d000000000000p+8, -0x1.2000000000000p+6 },
		{ -0x1.0000000000000p+9, 0x1.5000000000000p+7 },
		{ -0x1.c000000000000p+8, 0x1.9400000000000p+8 },
		{ 0x1.f800000000000p+7, 0x1.b800000000000p+7 },
		{ 0x1.2000000000000p+8, -0x1.0400000000000p+8 },
		{ 0x1.f000000000000p+7, -0x1.4c00000000000p+8 },
		{ 0x1.a800000000000p+7, 0x1.f800000000000p+7 },
		{ 0x1.9000000000000p+7, -0x1.3c00000000000p+8 },
		{ 0x1.3000000000000p+7, -0x1.f800000000000p+7 },
		{ -0x1.0000000000000p+9, 0x1.a000000000000p+7 },
		{ -0x1.0000000000000p+9, 0x1.8400000000000p+8 },
		{ -0x1.8c00000000000p+8, 0x1.5800000000000p+7 },
		{ 0x1.4800000000000p+8, -0x1.c000000000000p+5 },
		{ 0x1.6000000000000p+8, 0x1.bc00000000000p+8 },
		{ 0x1.1000000000000p+8, -0x1.c800000000000p+7 },
		{ 0x1.7000000000000p+7, 0x1.0000000000000p+3 },
		{ 0x1.0800000000000p+7, -0x1.3000000000000p+6 },
		{ 0x1.3000000000000p+6, 0x1.8000000000000p+7 },
		{ 0x1.d000000000000p+8, 0x1.1400000000000p+8 },
		{ -0x1.0000000000000p+9, 0x1.c800000000000p+8 },
		{ -0x1.5800000000000p+8, -0x1.e000000000000p+8 },
		{ 0x1.9400000000000p+8, -0x1.d800000000000p+8 },
		{ 0x1.a400000000000p+8, 0x1.d800000000000p+8 },
		{ 0x1.2800000000000p+8, 0x1.1400000000000p+8 },
		{ 0x1.3800000000000p+7, 0x1.6800000000000p+7 },
		{ 0x1.e000000000000p+5, -0x1.4000000000000p+6 }, { 0, 0x1.4000000000000p+4 },
		{ 0x1.a000000000000p+8, -0x1.b000000000000p+7 },
		{ -0x1.fc00000000000p+8, 0x1.b800000000000p+8 },
		{ -0x1.2400000000000p+8, -0x1.2000000000000p+6 },
		{ 0x1.e000000000000p+8, 0x1.5000000000000p+7 },
		{ 0x1.e400000000000p+8, 0x1.9400000000000p+8 },
		{ 0x1.4000000000000p+8, 0x1.b000000000000p+7 },
		{ 0x1.f000000000000p+6, -0x1.0400000000000p+8 },
		{ -0x1.0000000000000p+3, -0x1.4800000000000p+8 }, { -0x1.3000000000000p+6, 0 },
		{ -0x1.0000000000000p+8, 0x1.4040000000000p+4 },
		{ 0x1.d000000000000p+7, -0x1.0000000000000p+8 },
		{ -0x1.2000000000000p+5, 0x1.0000000000000p+5 },
		{ 0x1.e000000000000p+3, 0x1.f700000000000p+2 },
		{ 0x1.c000000000000p-4, 0x1.0000000000000p-6 }, { 0x1.0000000000000p-4, 0 },
		{ 0, 0x1.0000000000000p-6 }, { 0x1.0000000000000p-6, 0x1.0000000000000p-4 },
		{ 0x1.4000000000000p-4, 0x1.c000000000000p-4 },
		{ 0x1.c000000000000p-4, 0x1.2000000000000p-3 },
		{ 0x0.06f0009170003p-1022, 0x0.3da0001c80006p-1022 },
		{ 0x1.8000000000000p-4, 0x1.0000000000000p-6 },
		{ 0x0.3300000840006p-1022, 0x0.49f0000450001p-1022 },
		{ 0x1.0000000000000p-5, 0x1.c000000000000p-4 },
		{ 0x1.8000000000000p-4, 0x1.2000000000000p-3 },
		{ 0x1.0000000000000p-5, 0x0.3c70000450006p-1022 },
		{ 0x1.8000000000000p-5, 0x1.0000000000000p-6 },
		{ 0x0.3a40000860006p-1022, 0x1.0000000000000p-5 }, { 0x1.0000000000000p-6, 0 },
		{ 0, 0x1.8000000000000p-5 }, { 0x0.4d70006df0001p-1022, 0x1.8000000000000p-4 },
		{ 0x1.c000000000000p-4, 0x0.0650009670001p-1022 },
		{ 0x0.6a80003d10008p-1022, 0x1.c000000000000p-4 },
		{ 0x1.8000000000000p-5, 0x1.4000000000000p-4 },
		{ 0x1.0000000000000p-6, 0x1.0000000000000p-6 }, { 0, 0 },
		{ 0x1.0000000000000p-5, 0x1.0000000000000p-4 },
		{ 0x0.7d500073f0004p-1022, 0x0.0d000096b0004p-1022 },
		{ 0x0.6950001200008p-1022, 0x1.4000000000000p-4 },
		{ 0x1.8000000000000p-5, 0x1.c000000000000p-4 },
		{ 0x1.0000000000000p-6, 0x1.0000000000000p-4 }, { 0, 0 },
		{ 0x1.0000000000000p-5, 0x1.0000000000000p-6 },
		{ 0x0.7e40005ec0004p-1022, 0x0.34d00096e0006p-1022 },
		{ 0x0.6830000490008p-1022, 0x1.0000000000000p-5 },
		{ 0x1.8000000000000p-5, 0x1.8000000000000p-4 },
		{ 0x1.0000000000000p-6, 0x1.8000000000000p-4 }, { 0, 0x1.0000000000000p-5 },
		{ 0x1.0000000000000p-5, 0 }, { 0x1.4000000000000p-4, 0x1.8000000000000p-5 },
		{ 0x0.9720006df0007p-1022, 0x1.8000000000000p-4 }, { 0x0.6710001e20008p-1022, 0 },
		{ 0x1.8000000000000p-5, 0x0.72400010b0003p-1022 }, { 0, 0x1.4000000000000p-4 },
		{ 0x1.0000000000000p-5, 0x1.0000000000000p-6 }, { 0x1.4000000000000p-4, 0 },
		{ 0x1.0000000000000p-3, 0x1.0000000000000p-4 },
		{ 0x1.2000000000000p-3, 0x1.c000000000000p-4 },
		{ 0x0.65f0004cc0008p-1022, 0x0.1210003490000p-1022 },
		{ 0x1.0000000000000p-6, 0x1.4000000000000p-4 }, { 0, 0x1.7e7e7e7e7e7e7p-241 },
		{ 0x1.1400000000000p+8, 0x1.c000000000000p+5 },
		{ 0x1.c000000000000p+7, 0x1.e000000000000p+8 },
		{ 0x1.0000000000000p+6, -0x1.4000000000000p+8 },
		{ 0x1.dc00000000000p+8, -0x1.3000000000000p+6 },
		{ -0x1.e000000000000p+7, -0x1.c000000000000p+4 },
		{ 0x1.3000000000000p+8, 0x1.3000000000000p+8 },
		{ 0x1.b800000000000p+7, 0x1.2000000000000p+8 },
		{ -0x1.c000000000000p+4, 0x1.6000000000000p+8 },
		{ -0x1.8000000000000p+8, 0x1.d800000000000p+8 },
		{ 0x1.5400000000000p+8, -0x1.9800000000000p+8 },
		{ 0x1.2c00000000000p+8, -0x1.7e7e7e7e7e7e7p+639 },
		{ -0x1.7e7e7e7e7e7e7p+639, -0x1.b0000000000e7p+781 }, { 0x1.6480000000000p+4, 0 }, { 0, 0 },
		{ 0x1.0000000000000p-3, 0x1.9a00000000000p+3 },
		{ 0x1.f700000000000p+2, 0x1.0000000000000p-6 },
		{ -0x1.f364000000000p+8, 0x1.4000000000000p+7 },
		{ -0x1.b000000000000p+6, 0x1.4000000000000p-4 },
		{ 0x1.0000000000000p-5, 0x1.0000000000000p-3 }, { 0, 0x1.2000000000000p-3 },
		{ 0x1.8000000000000p-5, 0x1.0000000000000p-3 },
		{ 0x1.0000000062900p+609, -0x1.a800000000000p+7 }, { -0x1.6f6f6f6f6f600p+880, 0 },
		{ 0, 0x1.3000000000000p+7 }, { -0x1.f000000000000p+6, -0x1.e000000000000p+5 },
		{ 0x1.9400000000000p+8, -0x1.7000000000000p+8 },
		{ -0x1.0000000000000p+1, 0x1.4000000000000p-4 }, { 0, 0x1.60c0000000000p+4 },
		{ 0x1.8a00000000000p+4, -0x1.4000000000000p+5 }, { 0, 0x1.0000000000000p-5 },
		{ 0x1.0000000000000p-6, 0x1.7d00000000000p+2 },
		{ 0x1.0000000000000p+2, 0x1.0000000000000p+2 }, { 0, -0x1.4000000000000p+5 },
		{ -0x1.6f6f6f6f6f6f6p+880, -0x1.6f6f6f6f6f6f6p+880 },
		{ 0x1.6f6f6f6f6f6f6p-992, -0x1.8000000000000p+3 },
		{ -0x1.6f6f6f601f6f6p+880, 0x1.0180000000000p+4 }, { 0x0.0000001fd0001p-1022, 0 }, { 0, 0 }
	};
	struct raster_ctx *ctx = raster_ctx_create();
	static struct poly q;
	const struct raster_triangle *t;
	size_t n;

	q.nc = q.n = 0;
	add_contour(&q, pts, sizeof(pts) / sizeof(pts[0]));
	CHECK(raster_tessellate(ctx, q.p, q.counts, q.nc, RASTER_FILL_NONZERO, &t, &n) == 0,
	      "failed");

	struct verdict v = judge(&q, RASTER_FILL_NONZERO, t, n, 512, 1e-6);

	/* not v.bad_tri: a double cross product cannot sign a triangle with a vertex at 1e265 */
	CHECK(v.bad_points == 0, "%d of %d points covered wrongly", v.bad_points, v.points);
	raster_ctx_destroy(ctx);
}

/* NaN and Inf, missing pointers, a rule out of range: -EINVAL. The limit: -E2BIG. */
static void test_bad_input_and_limit(void)
{
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_point p[3] = { { 0, 0 }, { 1, 0 }, { NAN, 1 } };
	uint32_t three = 3;
	const struct raster_triangle *t;
	size_t n;
	static struct poly q;

	CHECK(raster_tessellate(ctx, p, &three, 1, RASTER_FILL_NONZERO, &t, &n) == -EINVAL, "NaN");
	p[2].x = INFINITY;
	CHECK(raster_tessellate(ctx, p, &three, 1, RASTER_FILL_NONZERO, &t, &n) == -EINVAL, "Inf");
	p[2].x = 0;
	CHECK(raster_tessellate(ctx, p, &three, 1, RASTER_FILL_COUNT, &t, &n) == -EINVAL, "rule");
	CHECK(raster_tessellate(ctx, NULL, &three, 1, RASTER_FILL_NONZERO, &t, &n) == -EINVAL, "pts");
	CHECK(raster_tessellate(NULL, p, &three, 1, RASTER_FILL_NONZERO, &t, &n) == -EINVAL, "ctx");
	CHECK(raster_tessellate(ctx, p, &three, 1, RASTER_FILL_NONZERO, &t, &n) == 0 && n == 1,
	      "one triangle: %zu", n);
	CHECK(raster_tessellate(ctx, p, NULL, 0, RASTER_FILL_NONZERO, &t, &n) == 0 && n == 0,
	      "nothing");

	struct raster_ctx *small = raster_ctx_create();

	make_poly(&q, 2, 100);
	raster_ctx_set_limit(small, 4096);
	CHECK(raster_tessellate(small, q.p, q.counts, q.nc, RASTER_FILL_NONZERO, &t, &n) == -E2BIG,
	      "limit");
	raster_ctx_destroy(small);
	raster_ctx_destroy(ctx);
}

#define W 96
#define H 80

struct fill_case {
	enum raster_aa aa;
	enum raster_fill_rule rule;
	struct raster_rect clip;
	uint32_t seed;
};

/*
 * Where the exact scanline fill is wrong: more edges meet in a pixel than
 * it resolves exactly (fill_overlap.c), and it keeps their summed coverage.
 */
struct scanline_miss {
	int pixels;		/* more than 1/255 off the sampled oracle */
	double tess_error;	/* the tessellated fill's largest error there, in 1/255 */
};

struct difference {
	int worst;		/* largest channel difference, but at misses */
	struct scanline_miss miss;
};

/* The sampled coverage of q at pixel i, 0 .. 255; img is filled on first use. */
static double oracle_at(struct oracle_image **img, const struct poly *q, struct fill_case fc,
			size_t i)
{
	static struct oracle_pt p[MAXPTS];

	if (!*img) {
		*img = oracle_image_create(W, H);
		for (uint32_t k = 0; k < q->n; k++)
			p[k] = (struct oracle_pt){ q->p[k].x, q->p[k].y };
		oracle_sample(*img, p, q->counts, q->nc,
			      fc.rule == RASTER_FILL_EVEN_ODD ? ORACLE_EVEN_ODD : ORACLE_NONZERO,
			      ORACLE_SAMPLES);
	}
	return i % W >= (size_t)fc.clip.x0 && i % W < (size_t)fc.clip.x1 &&
	       i / W >= (size_t)fc.clip.y0 && i / W < (size_t)fc.clip.y1 ?
		       (*img)->cov[i] * 255 : 0;
}

/*
 * How the scanline fill (a) and the tessellated fill (b) of q differ; in
 * the exact mode, pixels more than 1/255 apart are checked against the
 * sampled oracle, and those where the scanline fill is off it are misses.
 */
static struct difference compare_fills(const uint32_t *a, const uint32_t *b, const struct poly *q,
				       struct fill_case fc)
{
	struct oracle_image *img = NULL;
	struct difference df = { 0 };

	for (size_t i = 0; i < W * H; i++) {
		int d = abs((int)(a[i] & 0xff) - (int)(b[i] & 0xff));
		double o = d > 1 && fc.aa == RASTER_AA_EXACT ? oracle_at(&img, q, fc, i) : -1;

		if (o >= 0 && fabs((a[i] & 0xff) - o) > 1) {
			df.miss.pixels++;
			df.miss.tess_error = fmax(df.miss.tess_error, fabs((b[i] & 0xff) - o));
		} else {
			df.worst = d > df.worst ? d : df.worst;
		}
	}
	oracle_image_destroy(img);
	return df;
}

/* How the scanline and tessellated fills of q differ. */
static struct difference fill_difference(struct raster_ctx *ctx, const struct poly *q,
					 struct fill_case fc, int *err)
{
	static uint32_t a[W * H], b[W * H];
	struct raster_surface s = { a, W, H, W, fc.clip, NULL };
	struct raster_style st = raster_style_default();

	st.color = 0xffffffffu;
	st.aa = fc.aa;
	st.rule = fc.rule;
	st.seed = fc.seed;
	memset(a, 0, sizeof(a));
	memset(b, 0, sizeof(b));
	*err = raster_fill_polygon(ctx, &s, q->p, q->counts, q->nc, &st);
	s.pixels = b;
	st.method = RASTER_METHOD_TESSELLATE;
	*err = *err ? *err : raster_fill_polygon(ctx, &s, q->p, q->counts, q->nc, &st);
	return compare_fills(a, b, q, fc);
}

/* Random placement: shifted, scaled (from tiny to 1e9), sometimes squashed flat. */
static void place(struct poly *q, int it)
{
	double s = it % 7 == 0 ? 2e7 : it % 7 == 1 ? 0.02 : 1;
	double ox = it % 7 == 0 ? -1e9 * rnd() : rnd() * 10 - 5, oy = rnd() * 10 - 5;
	double squash = it % 5 == 0 ? 1e-3 : 1;

	for (uint32_t i = 0; i < q->n; i++) {
		q->p[i].x = q->p[i].x * s + ox;
		q->p[i].y = (q->p[i].y - 50) * s * squash + 40 + oy;
	}
}

/* Aliased: the tessellated fill sets exactly the scanline fill's pixels. */
static void test_aliased_fill_is_the_scanline_fill(void)
{
	struct raster_ctx *ctx = raster_ctx_create();
	static struct poly q;
	int bad = 0, err = 0;

	for (int it = 0; it < 400; it++) {
		struct fill_case fc = { RASTER_AA_NONE, it & 1, { 0, 0, W, H }, 0 };

		if (it % 3 == 0)
			fc.clip = (struct raster_rect){ 7, 5, 70, 61 };
		make_poly(&q, (it / 2) % 5, 100);
		place(&q, it);
		bad += fill_difference(ctx, &q, fc, &err).worst != 0;
		CHECK(err == 0, "fill failed: %d", err);
	}
	CHECK(bad == 0, "%d of 400 polygons differ", bad);
	raster_ctx_destroy(ctx);
}

/*
 * Antialiased, every mode (same seed), every kind and placement of polygon,
 * tiny ones with dozens of crossings in a pixel too: the supersampled
 * tessellated fills set exactly the scanline fill's pixels (the same
 * samples decided by the same edge arithmetic); the exact one is within
 * 1/255 of it (the two round their cells apart), but where the scanline
 * fill is off the sampled oracle: there it is within 1/255 of the oracle.
 */
static void test_antialiased_fill_is_the_scanline_fill(void)
{
	struct raster_ctx *ctx = raster_ctx_create();
	static struct poly q;
	int err = 0, misses = 0;

	for (enum raster_aa aa = RASTER_AA_EXACT; aa < RASTER_AA_COUNT; aa++) {
		int worst = 0;

		for (int it = 0; it < 140; it++) {
			struct fill_case fc = { aa, it & 1, { 0, 0, W, H }, (uint32_t)it };
			struct difference d;

			if (it % 3 == 0)
				fc.clip = (struct raster_rect){ 7, 5, 70, 61 };
			make_poly(&q, (it / 2) % 5, 100);
			place(&q, it);
			d = fill_difference(ctx, &q, fc, &err);
			CHECK(err == 0, "fill failed: %d", err);
			CHECK(d.miss.tess_error <= 1, "aa %d, polygon %d: %.2f/255 off the oracle", aa,
			      it, d.miss.tess_error);
			worst = d.worst > worst ? d.worst : worst;
			misses += d.miss.pixels;
		}
		CHECK(worst <= (aa == RASTER_AA_EXACT), "aa %d: %d/255 apart", aa, worst);
	}
	CHECK(misses > 0, "no pixel where the scanline fill misses: the oracle went untested");
	raster_ctx_destroy(ctx);
}

int main(void)
{
	RUN(test_triangles_cover_the_region_once);
	RUN(test_extreme_scales);
	RUN(test_degenerate_contours);
	RUN(test_bad_input_and_limit);
	RUN(test_aliased_fill_is_the_scanline_fill);
	RUN(test_antialiased_fill_is_the_scanline_fill);
	RUN(test_x_order_off_by_rounding);
	return check_done();
}
