/* SPDX-License-Identifier: MIT */
/*
 * Paths: the flattening keeps every curve within its tolerance of the
 * polyline with the fewest steps raster.h's bound allows (dense samples of
 * each curve against its own segment, the bound one step short of it);
 * raster_fill_path is raster_fill_polygon of that flattening; the
 * coverage mask is within raster.h's bound of the exact area of the
 * curves (the oracle's own flattening by halving, filled exactly) at
 * sizes 4 to 2000 px under rotations, is raster_fill_path's exact
 * coverage bit for bit, and is clipped to the mask as an unclipped one
 * is cut. Hostile input is refused before anything is written.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RNG_SEED 0x5eed0f9a7c3ull
#include "../check.h"
#include "../rng.h"
#include "path_gen.h"
#include "fill.h"

/* The oracle flattens within this: its own share of the error, sqrt 2 of it per pixel. */
#define ORACLE_TOL 1e-4
/* raster.h's bound for a path's pixels, plus the oracle's share. */
#define COVERAGE_MAX (1.23 + 1.5 * ORACLE_TOL * 255)

static struct raster_ctx *ctx;

/* The point of the curve of n + 1 control points c at t, in Bernstein form. */
static struct raster_point bezier(const struct raster_point *c, int n, double t)
{
	double u = 1 - t, w[4];

	if (n == 2)
		w[0] = u * u, w[1] = 2 * u * t, w[2] = t * t;
	else
		w[0] = u * u * u, w[1] = 3 * u * u * t, w[2] = 3 * u * t * t, w[3] = t * t * t;

	struct raster_point p = {0, 0};

	for (int i = 0; i <= n; i++)
		p.x += w[i] * c[i].x, p.y += w[i] * c[i].y;
	return p;
}

static double seg_dist(struct raster_point p, struct raster_point a, struct raster_point b)
{
	double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
	double t = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0;

	t = t < 0 ? 0 : t > 1 ? 1 : t;
	return hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

/* The chord distance raster.h bounds one step by: |B''| max / 8. */
static double step_bound(const struct raster_point *c, int n)
{
	double d1 = hypot(c[0].x - 2 * c[1].x + c[2].x, c[0].y - 2 * c[1].y + c[2].y);

	if (n == 2)
		return d1 / 4;

	double d2 = hypot(c[1].x - 2 * c[2].x + c[3].x, c[1].y - 2 * c[2].y + c[3].y);

	return 0.75 * fmax(d1, d2);
}

/*
 * One curve of n + 1 random control points s px across, flattened under a
 * random rotation within tol: every segment holds its parameter interval's
 * samples within tol, and one step fewer would pass tol by the bound.
 */
static void curve_case(int n, double s, double tol, double *worst, uint64_t *steps)
{
	struct raster_point c[4], mc[4];
	struct raster_affine m = gen_rotation(rnd_in(0, 2 * GEN_PI), rnd_in(0.5, 2), rnd_in(-9, 9),
					      rnd_in(-9, 9));
	uint8_t ops[2] = {RASTER_PATH_MOVE, (uint8_t)n};
	const struct raster_point *pts;
	const uint32_t *counts;
	uint32_t nc;

	for (int i = 0; i <= n; i++) {
		c[i] = (struct raster_point){rnd_in(0, s), rnd_in(0, s)};
		mc[i] = (struct raster_point){m.xx * c[i].x + m.xy * c[i].y + m.x0,
					      m.yx * c[i].x + m.yy * c[i].y + m.y0};
	}

	struct raster_path path = {ops, 2, c, (uint32_t)n + 1};
	int err = raster_path_flatten(ctx, &path, &m, tol, &pts, &counts, &nc);

	CHECK(err == 0 && nc == 1, "flatten: %d, %u contours", err, nc);
	if (err || nc != 1)
		return;

	uint32_t k = counts[0] - 1;
	double b = step_bound(mc, n);

	CHECK(k >= 1, "no steps");
	CHECK(b / ((double)k * k) <= tol, "n = %u steps: bound %g > tol %g", k, b / k / k, tol);
	CHECK(k == 1 || b / ((double)(k - 1) * (k - 1)) > tol, "n = %u is more than the bound needs", k);
	CHECK(pts[0].x == mc[0].x && pts[0].y == mc[0].y, "starts at the mapped start");
	CHECK(pts[k].x == mc[n].x && pts[k].y == mc[n].y, "ends at the mapped end");
	*steps += k;
	for (uint32_t i = 0; i < k; i++) {
		for (int j = 0; j <= 16; j++) {
			double t = (i + j / 16.0) / k, d = seg_dist(bezier(mc, n, t), pts[i], pts[i + 1]);

			*worst = fmax(*worst, d / tol);
			if (d > tol * (1 + 1e-9) + 1e-12) {
				CHECK(0, "curve n=%d s=%g: t=%g is %g px off segment %u (tol %g)", n, s,
				      t, d, i, tol);
				return;
			}
		}
	}
}

static void test_flattening_within_tolerance_with_fewest_steps(void)
{
	const double tols[] = {RASTER_PATH_TOLERANCE, 0.25, 1e-6};
	double worst = 0;
	uint64_t steps = 0;

	for (int ti = 0; ti < 3; ti++)
		for (int i = 0; i < 600; i++)
			curve_case(rnd_int(2, 3), exp(rnd_in(log(0.01), log(2000))), tols[ti], &worst,
				   &steps);
	printf("#   worst sample %.3f of the tolerance, %llu steps\n", worst,
	       (unsigned long long)steps);
	/* the bound is tight for quadratics: some sample comes close to it */
	CHECK(worst > 0.5, "the polylines are finer than needed (%.3f)", worst);
}

/* Lines and moves are the mapped points themselves; every MOVE starts a contour. */
static void test_contours_and_lines(void)
{
	uint8_t ops[] = {RASTER_PATH_MOVE, RASTER_PATH_LINE, RASTER_PATH_LINE, RASTER_PATH_MOVE,
			 RASTER_PATH_MOVE, RASTER_PATH_LINE};
	struct raster_point p[] = {{1, 2}, {3, 4}, {5, -6}, {7, 8}, {9, 10}, {-11, 12}};
	struct raster_path path = {ops, 6, p, 6};
	struct raster_affine m = {2, 0.5, -1, 3, 0.25, -7};
	const struct raster_point *pts;
	const uint32_t *counts;
	uint32_t nc;

	CHECK(raster_path_flatten(ctx, &path, &m, 0.1, &pts, &counts, &nc) == 0, "flatten");
	CHECK(nc == 3 && counts[0] == 3 && counts[1] == 1 && counts[2] == 2, "contours %u", nc);
	for (int i = 0; i < 6; i++)
		CHECK(pts[i].x == 2 * p[i].x + 0.5 * p[i].y + 0.25 &&
			      pts[i].y == -p[i].x + 3 * p[i].y - 7,
		      "point %d mapped", i);
	CHECK(raster_path_flatten(ctx, &path, NULL, 0.1, &pts, &counts, &nc) == 0, "identity");
	CHECK(pts[5].x == -11 && pts[5].y == 12, "NULL is the identity");

	struct raster_affine id = raster_affine_identity();

	CHECK(id.xx == 1 && id.yy == 1 && !id.xy && !id.yx && !id.x0 && !id.y0, "identity");

	struct raster_path empty = {NULL, 0, NULL, 0};

	CHECK(raster_path_flatten(ctx, &empty, NULL, 0.1, &pts, &counts, &nc) == 0 && nc == 0,
	      "an empty path has no contours");
}

/* Every refusal of the flattening: -EINVAL or -E2BIG and no output. */
static void test_flatten_refuses_hostile_input(void)
{
	uint8_t ops[] = {RASTER_PATH_MOVE, RASTER_PATH_QUAD, RASTER_PATH_CUBIC};
	struct raster_point p[6] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}, {5, 5}, {0, 0}};
	struct raster_path ok = {ops, 3, p, 6}, bad;
	const struct raster_point *pts = NULL;
	const uint32_t *counts;
	uint32_t nc;

#define REFUSED(want, path, m, tol, what)                                                          \
	CHECK(raster_path_flatten(ctx, path, m, tol, &pts, &counts, &nc) == (want), what)

	REFUSED(0, &ok, NULL, 0.1, "the good path");
	CHECK(raster_path_flatten(NULL, &ok, NULL, 0.1, &pts, &counts, &nc) == -EINVAL, "NULL ctx");
	CHECK(raster_path_flatten(ctx, &ok, NULL, 0.1, NULL, &counts, &nc) == -EINVAL, "NULL pts");
	REFUSED(-EINVAL, NULL, NULL, 0.1, "NULL path");
	REFUSED(-EINVAL, &ok, NULL, 0, "tolerance 0");
	REFUSED(-EINVAL, &ok, NULL, -1, "tolerance < 0");
	REFUSED(-EINVAL, &ok, NULL, NAN, "tolerance NaN");
	REFUSED(-EINVAL, &ok, NULL, INFINITY, "tolerance infinite");
	bad = ok, bad.npts = 5;
	REFUSED(-EINVAL, &bad, NULL, 0.1, "too few points");
	bad = ok, bad.npts = 7;
	REFUSED(-EINVAL, &bad, NULL, 0.1, "too many points");
	bad = ok, bad.ops = ops + 1, bad.nops = 2, bad.npts = 5;
	REFUSED(-EINVAL, &bad, NULL, 0.1, "not starting with MOVE");
	bad = ok, bad.ops = NULL;
	REFUSED(-EINVAL, &bad, NULL, 0.1, "ops NULL");
	bad = ok, bad.pts = NULL;
	REFUSED(-EINVAL, &bad, NULL, 0.1, "pts NULL");

	uint8_t wild[] = {RASTER_PATH_MOVE, RASTER_PATH_OP_COUNT};

	bad = ok, bad.ops = wild, bad.nops = 2, bad.npts = 2;
	REFUSED(-EINVAL, &bad, NULL, 0.1, "op out of range");

	const double nonfinite[] = {NAN, INFINITY, -INFINITY};

	for (int i = 0; i < 3; i++) {
		struct raster_point q[6];
		struct raster_affine m = raster_affine_identity();

		memcpy(q, p, sizeof(q));
		q[3].y = nonfinite[i];
		bad = ok, bad.pts = q;
		REFUSED(-EINVAL, &bad, NULL, 0.1, "a point not finite");
		m.yx = nonfinite[i];
		REFUSED(-EINVAL, &ok, &m, 0.1, "m not finite");
	}

	/* finite in, infinite after the map */
	struct raster_affine big = {DBL_MAX, DBL_MAX, 0, 1, 0, 0};
	struct raster_point far[6] = {{0, 0}, {DBL_MAX, 1}, {1, 1}, {0, 1}, {1, 0}, {0, 0}};

	REFUSED(-EINVAL, &ok, &big, 0.1, "a mapped point past double's range");
	bad = ok, bad.pts = far;
	REFUSED(-E2BIG, &bad, NULL, 0.1, "a curve DBL_MAX across");

	/* parts past RASTER_PATH_MAX_POINTS, one curve or all of them */
	struct raster_point q2[3] = {{0, 0}, {1e6, 0}, {0, 1e6}};
	uint8_t two[2] = {RASTER_PATH_MOVE, RASTER_PATH_QUAD};

	bad = (struct raster_path){two, 2, q2, 3};
	REFUSED(-E2BIG, &bad, NULL, 1e-9, "one curve of too many parts");

	uint8_t many[9];
	struct raster_point qs[17];

	many[0] = RASTER_PATH_MOVE;
	qs[0] = (struct raster_point){0, 0};
	for (int i = 0; i < 8; i++) {
		many[i + 1] = RASTER_PATH_QUAD;
		qs[2 * i + 1] = (struct raster_point){1e6, 0};
		qs[2 * i + 2] = (struct raster_point){0, (i & 1) ? 0 : 1};
	}
	bad = (struct raster_path){many, 9, qs, 17};
	/* each curve needs about 707,000 steps at 1e-6 px: together past 2^22 */
	REFUSED(0, &bad, NULL, 1e-3, "the same curves at a coarser tolerance");
	REFUSED(-E2BIG, &bad, NULL, 1e-6, "curves of too many parts in all");

	raster_ctx_set_limit(ctx, raster_ctx_bytes(ctx));
	REFUSED(-E2BIG, &bad, NULL, 2e-5, "past the context's limit");
	raster_ctx_set_limit(ctx, SIZE_MAX);
#undef REFUSED
}

static uint32_t *surface_new(struct raster_surface *s, int w, int h, uint32_t seed)
{
	uint32_t *px = malloc(sizeof(uint32_t) * (size_t)w * (size_t)h);

	for (size_t i = 0; i < (size_t)w * (size_t)h; i++) {
		uint32_t a = (uint32_t)(i * 2654435761u + seed) >> 24, v = (uint32_t)(i * 40503u) ^ seed;

		px[i] = a << 24 | ((v & 0xff) * a / 255) << 16 | ((v >> 8 & 0xff) * a / 255) << 8 |
			((v >> 16 & 0xff) * a / 255);
	}
	*s = (struct raster_surface){px, w, h, w, {0, 0, w, h}, NULL};
	return px;
}

/*
 * raster_fill_path is raster_fill_polygon of raster_path_flatten's
 * polygon, bit for bit, in every aa mode and fill method, and through a
 * target; it leaves the caller's points in ctx's room alone.
 */
static void test_fill_path_is_the_flattening_filled(void)
{
	const int w = 67, h = 53;
	struct raster_stencil_test test = {RASTER_STENCIL_ALWAYS, 1, 0xff, RASTER_STENCIL_KEEP,
					   RASTER_STENCIL_INCR, 0xff};
	uint8_t sa[67 * 53] = {0}, sb[67 * 53] = {0};
	struct raster_stencil st_a = {sa, w, h, w}, st_b = {sb, w, h, w};
	struct raster_target ta = {&st_a, &test, NULL, NULL, 0, false};
	struct raster_target tb = {&st_b, &test, NULL, NULL, 0, false};

	for (int k = 0; k < 40; k++) {
		struct gen_path g;
		struct raster_surface a, b;
		struct raster_style style = raster_style_default();
		struct raster_affine m = gen_rotation(rnd_in(0, 7), rnd_in(0.5, 1.5), 33, 26);
		const struct raster_point *pts;
		const uint32_t *counts;
		uint32_t nc, seed = (uint32_t)rnd_int(0, 1 << 30);

		gen_any(&g, -40, -40, 40, 40);
		style.aa = (enum raster_aa)(k % RASTER_AA_COUNT);
		style.rule = (enum raster_fill_rule)(k / 3 % 2);
		style.method = (enum raster_fill_method)(k / 5 % 2);
		style.blend = (enum raster_blend)(k % RASTER_BLEND_COUNT);
		style.color = (uint32_t)rnd_int(0, 1 << 30) * 4u + 3;
		surface_new(&a, w, h, seed);
		surface_new(&b, w, h, seed);
		if (k & 1)
			a.target = &ta, b.target = &tb;

		struct raster_path path = gen_raster(&g);
		struct raster_point *room = raster_ctx_points(ctx, 4);

		room[3] = (struct raster_point){1234.5, -6};
		CHECK(raster_fill_path(ctx, &a, &path, &m, &style) == 0, "fill path %d", k);
		CHECK(room[3].x == 1234.5 && room[3].y == -6, "the room is left alone");
		CHECK(raster_path_flatten(ctx, &path, &m, RASTER_PATH_TOLERANCE, &pts, &counts, &nc) == 0,
		      "flatten %d", k);
		CHECK(raster_fill_polygon(ctx, &b, pts, counts, nc, &style) == 0, "fill polygon %d", k);
		CHECK(!memcmp(a.pixels, b.pixels, sizeof(uint32_t) * (size_t)(w * h)),
		      "case %d (aa %d, blend %d): the pixels differ", k, style.aa, style.blend);
		CHECK(!memcmp(sa, sb, sizeof(sa)), "case %d: the stencils differ", k);
		free(a.pixels);
		free(b.pixels);
	}
}

/* A refused path draws nothing; so does one of too many parts, and a bad style or surface. */
static void test_fill_path_refusals_draw_nothing(void)
{
	struct raster_surface s;
	uint32_t *px = surface_new(&s, 16, 16, 7), *copy = malloc(16 * 16 * 4);
	uint8_t ops[] = {RASTER_PATH_MOVE, RASTER_PATH_QUAD, RASTER_PATH_LINE};
	struct raster_point p[4] = {{1, 1}, {30, 1}, {1, 14}, {NAN, 3}};
	struct raster_path path = {ops, 3, p, 4};
	struct raster_style style = raster_style_default();

	memcpy(copy, px, 16 * 16 * 4);
	CHECK(raster_fill_path(ctx, &s, &path, NULL, &style) == -EINVAL, "NaN");
	p[3].x = 1e300;
	CHECK(raster_fill_path(ctx, &s, &path, NULL, &style) == 0, "far away is fine");
	memcpy(px, copy, 16 * 16 * 4);
	p[1].x = 1e300;
	CHECK(raster_fill_path(ctx, &s, &path, NULL, &style) == -E2BIG, "a curve too long");
	p[1].x = 30;
	style.blend = RASTER_BLEND_COUNT;
	CHECK(raster_fill_path(ctx, &s, &path, NULL, &style) == -EINVAL, "bad style");
	style = raster_style_default();
	CHECK(raster_fill_path(NULL, &s, &path, NULL, &style) == -EINVAL, "NULL ctx");
	CHECK(raster_fill_path(ctx, NULL, &path, NULL, &style) == -EINVAL, "NULL surface");
	CHECK(raster_fill_path(ctx, &s, NULL, NULL, &style) == -EINVAL, "NULL path");
	CHECK(!memcmp(px, copy, 16 * 16 * 4), "nothing drawn");
	free(px);
	free(copy);
}

/* Max error (1/255) of g's coverage in a w x h mask against the oracle; counts pixels too. */
static double coverage_error(const struct gen_path *g, int w, int h, int *where_x, int *where_y)
{
	uint8_t *a = malloc((size_t)w * (size_t)h);
	struct raster_mask mask = {a, w, h, w};
	struct raster_path path = gen_raster(g);
	struct oracle_image *img = oracle_image_create(w, h);
	struct oracle_poly poly;
	double worst = 0;

	CHECK(raster_path_coverage(ctx, &mask, &path, NULL, RASTER_FILL_NONZERO) == 0, "coverage");
	CHECK(gen_oracle(g, ORACLE_TOL, &poly) == 0, "oracle flatten");
	CHECK(oracle_area(img, poly.pts, poly.counts, poly.ncontours) == 0, "oracle area");
	for (int i = 0; i < w * h; i++) {
		double e = fabs(a[i] - 255 * img->cov[i]);

		if (e > worst) {
			worst = e;
			*where_x = i % w, *where_y = i / w;
		}
	}
	oracle_poly_free(&poly);
	oracle_image_destroy(img);
	free(a);
	return worst;
}

/* g rotated by a at a random subpixel offset, into a mask that holds it with a margin. */
static double placed_error(struct gen_path *g, double a, const char *what, double s)
{
	struct raster_affine m = gen_rotation(a, 1, 0, 0);
	double x0, y0, x1, y1;
	int wx = 0, wy = 0;

	gen_map(g, &m);
	gen_box(g, &x0, &y0, &x1, &y1);
	m = (struct raster_affine){1, 0, 0, 1, 1.5 - x0 + rnd(), 1.5 - y0 + rnd()};
	gen_map(g, &m);

	int w = (int)ceil(x1 - x0) + 4, h = (int)ceil(y1 - y0) + 4;
	double e = coverage_error(g, w, h, &wx, &wy);

	CHECK(e <= COVERAGE_MAX, "%s %.1f px at %.3f rad: %.3f/255 at %d,%d", what, s, a, e, wx, wy);
	return e;
}

/*
 * Convex quadratics and cubics closed by their chords, 4 to 2000 px, at
 * any angle, and blobs with holes: within raster.h's bound of exact.
 */
static void test_coverage_within_bound_of_exact_area(void)
{
	double worst[3] = {0}, sizes[] = {4, 7, 12, 30, 75, 200, 600, 2000};

	for (int si = 0; si < 8; si++) {
		int reps = sizes[si] > 500 ? 2 : 12;

		for (int r = 0; r < reps; r++) {
			struct gen_path g;
			double s = sizes[si] * rnd_in(0.8, 1.25);

			gen_convex_curve(&g, s, false);
			worst[0] = fmax(worst[0], placed_error(&g, rnd_in(0, 7), "quadratic", s));
			gen_convex_curve(&g, s, true);
			worst[1] = fmax(worst[1], placed_error(&g, rnd_in(0, 7), "cubic", s));
			if (s > 600)
				continue;
			gen_blob(&g, (struct raster_point){0, 0}, s / 2, r & 1);
			worst[2] = fmax(worst[2], placed_error(&g, rnd_in(0, 7), "blob", s));
		}
	}
	printf("#   against exact area: quadratics %.3f/255, cubics %.3f/255, blobs %.3f/255"
	       " (raster.h: 1.23)\n",
	       worst[0], worst[1], worst[2]);
}

/*
 * The mask is raster_fill_path's exact coverage bit for bit (opaque white
 * onto black: each colour channel is the coverage) on a surface of the
 * mask's size, under both rules, for any path (self-crossing included).
 */
static void test_coverage_is_fill_path_exact(void)
{
	const int w = 45, h = 38;
	uint8_t a[45 * 38];
	uint32_t px[45 * 38];
	struct raster_mask mask = {a, w, h, w};
	struct raster_surface s = {px, w, h, w, {0, 0, w, h}, NULL};
	int bad = 0;

	for (int k = 0; k < 200; k++) {
		struct gen_path g;
		struct raster_style style = raster_style_default();
		struct raster_affine m = gen_rotation(rnd_in(0, 7), rnd_in(0.1, 2), rnd_in(0, 45),
						      rnd_in(0, 38));

		gen_any(&g, -30, -30, 30, 30);
		style.rule = (enum raster_fill_rule)(k & 1);
		memset(a, 0x5a, sizeof(a));
		for (int i = 0; i < w * h; i++)
			px[i] = 0xff000000u;

		struct raster_path path = gen_raster(&g);

		CHECK(raster_path_coverage(ctx, &mask, &path, &m, style.rule) == 0, "coverage %d", k);
		CHECK(raster_fill_path(ctx, &s, &path, &m, &style) == 0, "fill %d", k);
		for (int i = 0; i < w * h; i++)
			bad += a[i] != (px[i] & 0xff);
	}
	CHECK(!bad, "%d pixels differ", bad);
}

/*
 * A random path for the dense fill: mostly shapes it takes (blobs, with
 * holes or several side by side, nested rings wound either way, convex
 * curves), some it must leave to the exact fill (anything at all), at any
 * size from a few pixels to a glyph's, anywhere on the sub-pixel grid.
 */
static void dense_case(struct gen_path *g, int k, double size, struct raster_affine *m)
{
	struct raster_point c = {size / 2, size / 2};

	switch (k % 5) {
	case 0:
		gen_blob(g, c, size / 2, k & 8);
		break;
	case 1:	/* two blobs side by side, close enough to share pixels at times */
		gen_blob(g, (struct raster_point){size / 4, size / 2}, size / 4, false);
		gen_ring(g, (struct raster_point){size * 0.74, size / 2}, size * 0.2, size / 4,
			 rnd_int(4, 9), k & 8);
		break;
	case 2:	/* a ring in a ring in a ring, the middle one either way */
		g->nops = g->npts = 0;
		gen_ring(g, c, 0.45 * size, 0.5 * size, rnd_int(4, 9), false);
		gen_ring(g, c, 0.28 * size, 0.38 * size, rnd_int(4, 9), !(k & 8));
		gen_ring(g, c, 0.1 * size, 0.2 * size, rnd_int(4, 9), false);
		break;
	case 3:
		gen_convex_curve(g, size, k & 8);
		break;
	default:
		gen_any(g, 0, 0, size, size);
		break;
	}
	*m = gen_rotation(rnd_in(0, 7), rnd_in(0.9, 1.1), rnd_in(1, 2), rnd_in(1, 2));
}

/*
 * The dense fill's masks (fill_dense, which raster_path_coverage tries
 * first) are raster_fill_path's exact coverage bit for bit under both
 * rules, for shapes from 3 to 200 px; it takes most of the simple and
 * nested shapes, and leaves the rest to the exact fill untouched.
 */
static void test_dense_coverage_is_fill_path_exact(void)
{
	enum { N = 1200, W = 212 };
	static uint8_t a[W * W], b[W * W];
	static uint32_t px[W * W];
	int bad = 0, taken = 0, taken_nested = 0, left_untouched = 0, left = 0;

	for (int k = 0; k < N; k++) {
		double size = k % 3 == 0 ? rnd_in(3, 20) : rnd_in(20, 200);
		int w = (int)size + 6, h = (int)size + 5;
		struct raster_mask mask = {a, w, h, w}, dense = {b, w, h, w};
		struct raster_surface s = {px, w, h, w, {0, 0, w, h}, NULL};
		struct raster_style style = raster_style_default();
		const struct raster_point *pts;
		const uint32_t *counts;
		struct raster_affine m;
		struct gen_path g;
		struct rings r;
		uint32_t nc;

		dense_case(&g, k, size, &m);
		style.rule = (enum raster_fill_rule)(k / 5 & 1);

		struct raster_path path = gen_raster(&g);

		for (int i = 0; i < w * h; i++)
			px[i] = 0xff000000u;
		CHECK(raster_path_coverage(ctx, &mask, &path, &m, style.rule) == 0, "coverage %d", k);
		CHECK(raster_fill_path(ctx, &s, &path, &m, &style) == 0, "fill %d", k);
		for (int i = 0; i < w * h; i++)
			bad += a[i] != (px[i] & 0xff);
		/* the same rings into fill_dense alone: taken, or the mask left as it was */
		CHECK(raster_path_flatten(ctx, &path, &m, RASTER_PATH_TOLERANCE, &pts, &counts, &nc) ==
			      0 && clip_rings_fixed(ctx, pts, counts, nc, raster_rect_of_size(w, h),
						     false, CELL_SHIFT, &r) == 0,
		      "rings %d", k);
		memset(b, 0x5a, sizeof(b));
		if (!r.ncontours)
			continue;
		if (fill_dense(ctx, &r, &dense, style.rule == RASTER_FILL_EVEN_ODD) == 0) {
			taken++;
			taken_nested += r.ncontours > 1;
			bad += memcmp(a, b, (size_t)(w * h)) != 0;
		} else {
			left++;
			for (int i = 0; i < w * h && b[i] == 0x5a; i++)
				left_untouched += i == w * h - 1;
		}
	}
	CHECK(!bad, "%d pixels differ", bad);
	CHECK(left_untouched == left, "%d of %d masks left to the exact fill were written",
	      left - left_untouched, left);
	CHECK(taken >= N / 3 && taken_nested >= N / 5, "dense fill took %d of %d (%d nested)", taken,
	      N, taken_nested);
	printf("# dense fill took %d of %d shapes (%d of several contours)\n", taken, N, taken_nested);
}

/*
 * A curl of three edges inside one pixel, turning past 180 degrees and
 * crossing itself (winding numbers 0, 1 and 2 there), in a contour of
 * more than 2 (RUN_GAP + 2) + 2 edges beside a second contour: fill_exact
 * resolves that pixel by its exact overlap; the dense fill takes the
 * shape and gives its pixels, at many sub-pixel offsets, under both rules.
 */
static void test_dense_curl_is_resolved_exactly(void)
{
	static const double ring[][2] = {
		{2, 10.25}, {10.05, 10.25}, {10.45, 10.25}, {10.25, 10.45}, {10.25, 10.05}, {18, 10.05},
		{18, 12}, {18, 14}, {18, 16}, {18, 18}, {16, 18}, {12, 18}, {8, 18},
		{4, 18}, {2, 18}, {2, 16}, {2, 14}, {2, 12},
	};
	const int w = 24, h = 24, n = sizeof(ring) / sizeof(ring[0]);
	uint8_t b[24 * 24];
	uint32_t px[24 * 24];
	int bad = 0, taken = 0;

	for (int k = 0; k < 64; k++) {
		struct raster_point pts[sizeof(ring) / sizeof(ring[0]) + 4];
		uint32_t counts[2] = {(uint32_t)n, 4};
		double dx = (k % 8) / 16.0 + 0.01, dy = (k / 8) / 16.0 + 0.02;	/* the curl in one pixel */
		struct raster_mask dense = {b, w, h, w};
		struct raster_surface sf = {px, w, h, w, {0, 0, w, h}, NULL};
		struct raster_style style = raster_style_default();
		struct rings r;

		for (int i = 0; i < n; i++)
			pts[i] = (struct raster_point){ring[i][0] + dx, ring[i][1] + dy};
		pts[n] = (struct raster_point){3 + dx, 3 + dy};
		pts[n + 1] = (struct raster_point){7 + dx, 3 + dy};
		pts[n + 2] = (struct raster_point){7 + dx, 6 + dy};
		pts[n + 3] = (struct raster_point){3 + dx, 6 + dy};
		style.rule = (enum raster_fill_rule)(k & 1);
		for (int i = 0; i < w * h; i++)
			px[i] = 0xff000000u;
		CHECK(raster_fill_polygon(ctx, &sf, pts, counts, 2, &style) == 0, "fill %d", k);
		CHECK(clip_rings_fixed(ctx, pts, counts, 2, raster_rect_of_size(w, h), false,
				       CELL_SHIFT, &r) == 0, "rings %d", k);
		memset(b, 0x5a, sizeof(b));
		if (fill_dense(ctx, &r, &dense, k & 1) == 0)
			taken++;
		for (int i = 0; i < w * h; i++)
			bad += b[i] != (px[i] & 0xff);
	}
	CHECK(!bad && taken == 64, "%d pixels differ; dense fill took %d of 64", bad, taken);
}

/*
 * A mask that holds part of a path is the part of the whole path's mask
 * that it covers (the path shifted by whole pixels): clipping to the mask
 * may move an edge crossing its border by a cell unit, within 1/255.
 */
static void test_coverage_clipped_is_cut_unclipped(void)
{
	uint8_t whole[80 * 80], part[30 * 25];
	struct raster_mask mw = {whole, 80, 80, 80}, mp = {part, 30, 25, 30};
	int off = 0, worst = 0;

	for (int k = 0; k < 60; k++) {
		struct gen_path g;
		int ox = rnd_int(-10, 60), oy = rnd_int(-10, 60);
		struct raster_affine at = {1, 0, 0, 1, -ox, -oy};

		double cx = rnd_in(20, 60), cy = rnd_in(20, 60), r = rnd_in(5, 19);

		/* the whole mask holds the whole blob */
		gen_blob(&g, (struct raster_point){cx, cy}, r, k & 1);

		struct raster_path path = gen_raster(&g);

		CHECK(raster_path_coverage(ctx, &mw, &path, NULL, RASTER_FILL_NONZERO) == 0, "whole");
		CHECK(raster_path_coverage(ctx, &mp, &path, &at, RASTER_FILL_NONZERO) == 0, "part");
		for (int y = 0; y < 25; y++)
			for (int x = 0; x < 30; x++) {
				int wx = x + ox, wy = y + oy;
				int want = wx >= 0 && wy >= 0 && wx < 80 && wy < 80 ? whole[wy * 80 + wx] : 0;
				int d = abs(part[y * 30 + x] - want);

				off += d != 0;
				worst = d > worst ? d : worst;
			}
	}
	printf("#   clipped against unclipped: %d pixels off, by at most %d/255\n", off, worst);
	CHECK(worst <= 1, "clipping moved a pixel by %d/255", worst);
}

/* A refused coverage leaves the mask as it was. */
static void test_coverage_refusals_leave_the_mask(void)
{
	uint8_t a[16 * 16], copy[16 * 16];
	struct raster_mask mask = {a, 16, 16, 16}, bad;
	uint8_t ops[] = {RASTER_PATH_MOVE, RASTER_PATH_CUBIC};
	struct raster_point p[4] = {{1, 1}, {30, 1}, {1, 14}, {5, 5}};
	struct raster_path path = {ops, 2, p, 4};

	memset(a, 0x77, sizeof(a));
	memcpy(copy, a, sizeof(a));
	CHECK(raster_path_coverage(NULL, &mask, &path, NULL, 0) == -EINVAL, "NULL ctx");
	CHECK(raster_path_coverage(ctx, NULL, &path, NULL, 0) == -EINVAL, "NULL mask");
	CHECK(raster_path_coverage(ctx, &mask, &path, NULL, RASTER_FILL_COUNT) == -EINVAL, "rule");
	CHECK(raster_path_coverage(ctx, &mask, NULL, NULL, 0) == -EINVAL, "NULL path");
	bad = mask, bad.a = NULL;
	CHECK(raster_path_coverage(ctx, &bad, &path, NULL, 0) == -EINVAL, "mask NULL bytes");
	bad = mask, bad.width = 0;
	CHECK(raster_path_coverage(ctx, &bad, &path, NULL, 0) == -EINVAL, "mask width 0");
	bad = mask, bad.stride = 15;
	CHECK(raster_path_coverage(ctx, &bad, &path, NULL, 0) == -EINVAL, "stride < width");
	bad = mask, bad.height = RASTER_MAX_DIM + 1;
	CHECK(raster_path_coverage(ctx, &bad, &path, NULL, 0) == -EINVAL, "too high");
	p[2].y = NAN;
	CHECK(raster_path_coverage(ctx, &mask, &path, NULL, 0) == -EINVAL, "NaN");
	p[2].y = 14;
	p[1].x = 1e200;
	CHECK(raster_path_coverage(ctx, &mask, &path, NULL, 0) == -E2BIG, "too many parts");
	p[1].x = 30;
	path.nops = 1;
	CHECK(raster_path_coverage(ctx, &mask, &path, NULL, 0) == -EINVAL, "too many points");
	path.nops = 2;
	ops[0] = RASTER_PATH_LINE;
	CHECK(raster_path_coverage(ctx, &mask, &path, NULL, 0) == -EINVAL, "no MOVE first");
	CHECK(!memcmp(a, copy, sizeof(a)), "the mask is unchanged");

	/* a path of no area clears the mask */
	struct raster_path empty = {NULL, 0, NULL, 0};
	int sum = 0;

	CHECK(raster_path_coverage(ctx, &mask, &empty, NULL, 0) == 0, "empty");
	for (int i = 0; i < 256; i++)
		sum += a[i];
	CHECK(sum == 0, "an empty path leaves 0 everywhere");
}

/* A singular map flattens the path to no area: nothing covered. */
static void test_singular_map_covers_nothing(void)
{
	uint8_t a[32 * 32];
	struct raster_mask mask = {a, 32, 32, 32};
	struct gen_path g;
	struct raster_affine m = {1, 2, 2, 4, 3, 3};
	int sum = 0;

	gen_blob(&g, (struct raster_point){5, 5}, 4, true);

	struct raster_path path = gen_raster(&g);

	CHECK(raster_path_coverage(ctx, &mask, &path, &m, 0) == 0, "coverage");
	for (int i = 0; i < 32 * 32; i++)
		sum += a[i];
	CHECK(sum == 0, "a singular map covers %d", sum);
}

/*
 * The oracle's flattening itself: a parabolic segment closed by its chord
 * has 2/3 of the area of its control triangle (Archimedes), which the
 * halving's polygon approaches from inside within tol times its length.
 */
static void test_oracle_flattening_has_the_parabolas_area(void)
{
	for (int k = 0; k < 50; k++) {
		struct oracle_pt p[3] = {{rnd_in(0, 50), rnd_in(0, 50)}, {rnd_in(0, 50), rnd_in(0, 50)},
					 {rnd_in(0, 50), rnd_in(0, 50)}};
		uint8_t ops[2] = {ORACLE_MOVE, ORACLE_QUAD};
		struct oracle_poly poly;
		double tri = fabs((p[1].x - p[0].x) * (p[2].y - p[0].y) -
				  (p[2].x - p[0].x) * (p[1].y - p[0].y)) / 2;
		double twice = 0, len = 0;

		CHECK(oracle_flatten(ops, 2, p, 3, 1e-3, &poly) == 0, "flatten");
		for (size_t i = 0; i < poly.npts; i++) {
			struct oracle_pt a = poly.pts[i], b = poly.pts[(i + 1) % poly.npts];

			twice += a.x * b.y - b.x * a.y;
			len += hypot(b.x - a.x, b.y - a.y);
		}
		CHECK(fabs(fabs(twice) / 2 - 2 * tri / 3) <= 1e-3 * len + 1e-9,
		      "area %.9g, want %.9g", fabs(twice) / 2, 2 * tri / 3);
		oracle_poly_free(&poly);
	}
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_oracle_flattening_has_the_parabolas_area);
	RUN(test_flattening_within_tolerance_with_fewest_steps);
	RUN(test_contours_and_lines);
	RUN(test_flatten_refuses_hostile_input);
	RUN(test_fill_path_is_the_flattening_filled);
	RUN(test_fill_path_refusals_draw_nothing);
	RUN(test_coverage_within_bound_of_exact_area);
	RUN(test_coverage_is_fill_path_exact);
	RUN(test_dense_coverage_is_fill_path_exact);
	RUN(test_dense_curl_is_resolved_exactly);
	RUN(test_coverage_clipped_is_cut_unclipped);
	RUN(test_coverage_refusals_leave_the_mask);
	RUN(test_singular_map_covers_nothing);
	raster_ctx_destroy(ctx);
	return check_done();
}
