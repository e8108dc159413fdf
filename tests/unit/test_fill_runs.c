/* SPDX-License-Identifier: MIT */
/*
 * The exact fill's cells reached by several consecutive edges of one
 * contour: curves flattened into many short edges (circles, ellipses,
 * quadratic and cubic outlines, rings with holes, glyph-like shapes of
 * several contours, started anywhere in the ring, either way round) stay
 * within the 8-bit rounding of the exact area oracle; and the cases where
 * three winding numbers meet in a pixel among such edges are still
 * computed exactly: contours overlapping, internally tangent, a figure
 * eight crossing itself, a curl looping inside one pixel, a spike folding
 * back, each against an exact oracle composed from the areas of convex
 * pieces; spirals and random walks of short edges inside one pixel (the
 * generator that tries to beat the fill's criterion) against the
 * tessellating method, which resolves the winding number by its sweep.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define RNG_SEED 0x5eed0f1a7c0de5ull
#include "../check.h"
#include "../oracle/oracle.h"
#include "../rng.h"
#include "raster.h"

#define PI 3.14159265358979323846
/* Flattening tolerance of the curves: RASTER_PATH_TOLERANCE, edges of ~0.7 px at 200 px. */
#define TOL (1.0 / 1024)
/* 8-bit rounding (1/2) plus what snapping to 1/1024 px may add (as test_fill_exact.c). */
#define FINE_MAX 1.0
/* The tessellated exact fill is within 1/255 of the scanline one (raster.h). */
#define TESS_MAX 1
#define MAX_PTS 8192

static struct raster_ctx *ctx;

/* A polygon of several contours under construction. */
struct poly {
	struct raster_point p[MAX_PTS];
	uint32_t counts[16];
	uint32_t n, nc;
};

static void poly_close(struct poly *q, uint32_t start)
{
	q->counts[q->nc++] = q->n - start;
}

/* Alpha of q filled white on black, w x h, under rule and method; the caller frees. */
static uint8_t *fill_alpha(int w, int h, const struct poly *q, enum raster_fill_rule rule,
			   enum raster_fill_method method)
{
	struct raster_surface s = { calloc((size_t)w * (size_t)h, sizeof(uint32_t)), w, h, w,
				    { 0, 0, w, h }, NULL };
	struct raster_style st = raster_style_default();
	uint8_t *a = malloc((size_t)w * (size_t)h);

	st.rule = rule;
	st.method = method;
	CHECK(raster_fill_polygon(ctx, &s, q->p, q->counts, q->nc, &st) == 0, "fill");
	for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
		a[i] = (uint8_t)(s.pixels[i] >> 24);
	free(s.pixels);
	return a;
}

/* Exact area coverage of points p[0 .. n - 1] as one polygon (winding 0 or one sign). */
static struct oracle_image *area_of(int w, int h, const struct raster_point *p, uint32_t n)
{
	struct oracle_image *img = oracle_image_create(w, h);
	struct oracle_pt *o = malloc(sizeof(*o) * n);

	for (uint32_t i = 0; i < n; i++)
		o[i] = (struct oracle_pt){ p[i].x, p[i].y };
	CHECK(oracle_area(img, o, &n, 1) == 0, "oracle");
	free(o);
	return img;
}

/* The largest |alpha - 255 cov| over the image, and where. */
static double max_error(const uint8_t *a, const double *cov, int w, int h, int *at)
{
	double worst = 0;

	for (int i = 0; i < w * h; i++) {
		double d = fabs(a[i] - 255 * cov[i]);

		if (d > worst)
			worst = d, *at = i;
	}
	return worst;
}

/*
 * An ellipse about (cx, cy), radii rx and ry, turned by rot, from angle
 * a0, clockwise on screen when dir is 1: flattened within TOL.
 */
static void add_ellipse(struct poly *q, double cx, double cy, double rx, double ry, double rot,
			double a0, int dir)
{
	double r = fmax(rx, ry);
	uint32_t n = (uint32_t)ceil(PI / acos(1 - TOL / r)), start = q->n;

	n = n < 8 ? 8 : n;
	for (uint32_t i = 0; i < n; i++) {
		double a = a0 + dir * 2 * PI * i / n, x = rx * cos(a), y = ry * sin(a);

		q->p[q->n++] = (struct raster_point){ cx + x * cos(rot) - y * sin(rot),
						      cy + x * sin(rot) + y * cos(rot) };
	}
	poly_close(q, start);
}

/* Appends the cubic a b c d flattened in equal steps, a excluded. */
static void add_cubic(struct poly *q, struct raster_point a, struct raster_point b,
		      struct raster_point c, struct raster_point d)
{
	double ddx = fmax(fabs(a.x - 2 * b.x + c.x), fabs(b.x - 2 * c.x + d.x));
	double ddy = fmax(fabs(a.y - 2 * b.y + c.y), fabs(b.y - 2 * c.y + d.y));
	/* |B''| <= 6 max |second differences|; a chord strays at most |B''| / (8 n^2) */
	uint32_t n = (uint32_t)ceil(sqrt(6 * hypot(ddx, ddy) / (8 * TOL)));

	n = n < 1 ? 1 : n;
	for (uint32_t i = 1; i <= n; i++) {
		double t = (double)i / n, s = 1 - t;

		q->p[q->n++] = (struct raster_point){
			s * s * s * a.x + 3 * s * s * t * b.x + 3 * s * t * t * c.x + t * t * t * d.x,
			s * s * s * a.y + 3 * s * s * t * b.y + 3 * s * t * t * c.y + t * t * t * d.y
		};
	}
}

static void add_quad(struct poly *q, struct raster_point a, struct raster_point b,
		     struct raster_point c)
{
	uint32_t n = (uint32_t)ceil(sqrt(hypot(a.x - 2 * b.x + c.x, a.y - 2 * b.y + c.y) /
					 (4 * TOL)));

	n = n < 1 ? 1 : n;
	for (uint32_t i = 1; i <= n; i++) {
		double t = (double)i / n, s = 1 - t;

		q->p[q->n++] = (struct raster_point){ s * s * a.x + 2 * s * t * b.x + t * t * c.x,
						      s * s * a.y + 2 * s * t * b.y + t * t * c.y };
	}
}

/*
 * A circle as four cubics (a glyph's 'o'), about (cx, cy), radius r,
 * counter-clockwise on screen when ccw, first cubic k of four.
 */
static void add_cubic_circle(struct poly *q, double cx, double cy, double r, bool ccw, int k)
{
	const double kappa = 0.5522847498;
	uint32_t start = q->n;
	struct raster_point v[4];

	for (int i = 0; i < 4; i++) {
		double a = (ccw ? -1 : 1) * PI / 2 * (i + k);

		v[i] = (struct raster_point){ cx + r * cos(a), cy + r * sin(a) };
	}
	q->p[q->n++] = v[0];
	for (int i = 0; i < 4; i++) {
		struct raster_point a = v[i], d = v[(i + 1) % 4];
		double s = ccw ? -1 : 1;
		struct raster_point b = { a.x - s * kappa * (a.y - cy), a.y + s * kappa * (a.x - cx) };
		struct raster_point c = { d.x + s * kappa * (d.y - cy), d.y - s * kappa * (d.x - cx) };

		add_cubic(q, a, b, c, d);
	}
	q->n--;		/* the last point is the first again */
	poly_close(q, start);
}

/* A rounded rectangle of four quadratic corners (a TrueType outline) x0 < x1, y0 < y1. */
static void add_rounded_rect(struct poly *q, double x0, double y0, double x1, double y1,
			     double rad, bool reverse)
{
	uint32_t start = q->n;
	struct raster_point c[4][3] = {
		{ { x1 - rad, y0 }, { x1, y0 }, { x1, y0 + rad } },
		{ { x1, y1 - rad }, { x1, y1 }, { x1 - rad, y1 } },
		{ { x0 + rad, y1 }, { x0, y1 }, { x0, y1 - rad } },
		{ { x0, y0 + rad }, { x0, y0 }, { x0 + rad, y0 } },
	};

	for (int i = 0; i < 4; i++) {
		q->p[q->n++] = c[i][0];
		add_quad(q, c[i][0], c[i][1], c[i][2]);
	}
	if (reverse)
		for (uint32_t i = start, j = q->n - 1; i < j; i++, j--) {
			struct raster_point t = q->p[i];

			q->p[i] = q->p[j], q->p[j] = t;
		}
	poly_close(q, start);
}

/* Turns contour ci of q to start at its point k (a ring's wrap-around anywhere). */
static void rotate_start(struct poly *q, uint32_t ci, uint32_t k)
{
	uint32_t off = 0, n = q->counts[ci];
	struct raster_point *tmp = malloc(sizeof(*tmp) * n);

	for (uint32_t i = 0; i < ci; i++)
		off += q->counts[i];
	for (uint32_t i = 0; i < n; i++)
		tmp[i] = q->p[off + (i + k) % n];
	memcpy(q->p + off, tmp, sizeof(*tmp) * n);
	free(tmp);
}

/* The exact area oracle of a polygon whose winding number is 0 or 1 everywhere. */
static void check_simple_contours(const struct poly *q, int w, int h, const char *name,
				  double *worst)
{
	struct oracle_image *img = oracle_image_create(w, h);
	struct oracle_pt *o = malloc(sizeof(*o) * q->n);

	for (uint32_t i = 0; i < q->n; i++)
		o[i] = (struct oracle_pt){ q->p[i].x, q->p[i].y };
	CHECK(oracle_area(img, o, q->counts, q->nc) == 0, "oracle");
	for (int rule = 0; rule < RASTER_FILL_COUNT; rule++) {
		uint8_t *a = fill_alpha(w, h, q, rule, RASTER_METHOD_SCANLINE);
		int at = 0;
		double e = max_error(a, img->cov, w, h, &at);

		CHECK(e <= FINE_MAX, "%s rule %d: %.3f/255 at %d,%d", name, rule, e, at % w, at / w);
		*worst = fmax(*worst, e);
		free(a);
	}
	free(o);
	oracle_image_destroy(img);
}

/*
 * Flattened curves of winding number 0 and 1: circles of 0.6 to 120 px,
 * turned ellipses, four-cubic circles with a hole (an 'o'), rounded
 * rectangles of quadratics with a hole, and several disjoint rings in one
 * polygon, every contour started at a random point, either way round.
 */
static void test_flattened_curves_within_rounding(void)
{
	static struct poly q;
	double worst = 0;

	for (int k = 0; k < 60; k++) {
		double r = k < 20 ? rnd_in(0.6, 8) : rnd_in(8, 120), cx = r + rnd_in(2, 3);
		double cy = r + rnd_in(2, 3);
		int w = (int)(2 * r) + 6, dir = k & 1 ? 1 : -1;

		double f = k % 3 == 0 ? 1 : rnd_in(0.2, 1), rot = rnd_in(0, PI);

		q.n = q.nc = 0;
		add_ellipse(&q, cx, cy, r, r * f, rot, rnd_in(0, 2 * PI), dir);
		if (k % 2 == 0 && r > 3)	/* a hole the other way, inside by a margin */
			add_ellipse(&q, cx + rnd_in(-0.05, 0.05) * r * f, cy, r * rnd_in(0.2, 0.5),
				    r * f * rnd_in(0.2, 0.5), rot, rnd_in(0, 2 * PI), -dir);
		check_simple_contours(&q, w, w, "ellipse", &worst);
	}
	for (int k = 0; k < 16; k++) {
		double r = rnd_in(20, 100), c = r + rnd_in(2, 3);
		int w = (int)(2 * r) + 6;

		q.n = q.nc = 0;
		add_cubic_circle(&q, c, c + rnd_in(-0.5, 0.5), r, k & 1, k % 4);
		add_cubic_circle(&q, c + rnd_in(-0.2, 0.2) * r, c, r * rnd_in(0.4, 0.75), !(k & 1),
				 (k + 1) % 4);
		rotate_start(&q, 0, (uint32_t)rnd_int(0, (int)q.counts[0] - 1));
		check_simple_contours(&q, w, w, "cubic o", &worst);

		double x0 = rnd_in(2, 3), y0 = rnd_in(2, 3), x1 = x0 + 2 * r, y1 = y0 + rnd_in(r, 2 * r);

		q.n = q.nc = 0;
		add_rounded_rect(&q, x0, y0, x1, y1, rnd_in(0.3, 0.5) * r, k & 1);
		add_rounded_rect(&q, x0 + r * 0.3, y0 + r * 0.3, x1 - r * 0.3, y1 - r * 0.3,
				 rnd_in(0.1, 0.19) * r, !(k & 1));
		rotate_start(&q, 1, (uint32_t)rnd_int(0, (int)q.counts[1] - 1));
		check_simple_contours(&q, w, (int)(y1 + 3), "quadratic ring", &worst);
	}
	for (int k = 0; k < 8; k++) {	/* a line of small rings, a few px apart */
		int w = 120;

		q.n = q.nc = 0;
		for (int i = 0; i < 8; i++) {
			double r = rnd_in(2, 6), cx = 8 + 13.5 * i + rnd_in(-0.5, 0.5);

			add_ellipse(&q, cx, 10 + rnd_in(-1, 1), r, r * rnd_in(0.5, 1), rnd_in(0, PI),
				    rnd_in(0, 2 * PI), (i + k) & 1 ? 1 : -1);
		}
		check_simple_contours(&q, w, 20, "rings", &worst);
	}
	printf("#   flattened curves vs area oracle: max %.3f/255\n", worst);
}

/* Clips polygon a (n points) to the side of line p -> q where the cross product times side >= 0. */
static uint32_t clip_half(const struct raster_point *a, uint32_t n, struct raster_point p,
			  struct raster_point q, double side, struct raster_point *out)
{
	uint32_t m = 0;

	for (uint32_t i = 0; i < n; i++) {
		struct raster_point u = a[i], v = a[(i + 1) % n];
		double su = side * ((q.x - p.x) * (u.y - p.y) - (q.y - p.y) * (u.x - p.x));
		double sv = side * ((q.x - p.x) * (v.y - p.y) - (q.y - p.y) * (v.x - p.x));

		if (su >= 0)
			out[m++] = u;
		if ((su >= 0) != (sv >= 0)) {
			double t = su / (su - sv);

			out[m++] = (struct raster_point){ u.x + t * (v.x - u.x), u.y + t * (v.y - u.y) };
		}
	}
	return m;
}

/* The intersection of convex polygons a (na) and b (nb, turning the way side says), into out. */
static uint32_t convex_meet(const struct raster_point *a, uint32_t na, const struct raster_point *b,
			    uint32_t nb, double side, struct raster_point *out)
{
	struct raster_point *t = malloc(sizeof(*t) * (na + 2 * nb + 4) * 2);
	struct raster_point *cur = t, *nxt = t + na + 2 * nb + 4;
	uint32_t n = na;

	memcpy(cur, a, sizeof(*a) * na);
	for (uint32_t i = 0; i < nb && n; i++) {
		struct raster_point *s;

		n = clip_half(cur, n, b[i], b[(i + 1) % nb], side, nxt);
		s = cur, cur = nxt, nxt = s;
	}
	memcpy(out, cur, sizeof(*out) * n);
	free(t);
	return n;
}

/*
 * Two flattened ellipses as two contours of one polygon, overlapping,
 * touching from inside, or nearly tangent, wound the same way (winding 2
 * where they overlap) or opposite ways (winding 1 and -1 beside 0): the
 * cells where the two curves run through the same pixels hold consecutive
 * edges of both and must be computed exactly. Oracle: nonzero coverage is
 * A + B - (A n B) the same way round, A + B - 2 (A n B) otherwise, even-odd
 * A + B - 2 (A n B); A n B is the convex polygons' intersection, each
 * term's exact area coverage the oracle's.
 */
static void test_overlapping_contours_exact(void)
{
	static struct poly q;
	static struct raster_point meet[2 * MAX_PTS];
	double worst = 0;

	for (int k = 0; k < 40; k++) {
		double r = rnd_in(3, 40), cx = 2 * r + 4, cy = 2 * r + 4;
		double r2 = k % 4 == 0 ? r - rnd_in(0.01, 0.6) : r * rnd_in(0.3, 1);
		/* internally tangent, within a fraction of a pixel, or anywhere across */
		double d = k % 4 == 0 ? r - r2 + rnd_in(-0.3, 0.3) : rnd_in(0, 1) * (r + r2);
		double a = rnd_in(0, 2 * PI);
		int w = (int)(4 * r) + 8, dir2 = k & 1 ? 1 : -1;

		q.n = q.nc = 0;
		add_ellipse(&q, cx, cy, r, r * (k % 3 ? 1 : rnd_in(0.5, 1)), rnd_in(0, PI),
			    rnd_in(0, 2 * PI), 1);
		add_ellipse(&q, cx + d * cos(a), cy + d * sin(a), r2,
			    r2 * (k % 5 ? 1 : rnd_in(0.5, 1)), rnd_in(0, PI), rnd_in(0, 2 * PI), dir2);

		uint32_t na = q.counts[0], nb = q.counts[1];
		/* a ring of growing angle has its inside left of its edges (a positive cross) */
		uint32_t nm = convex_meet(q.p, na, q.p + na, nb, dir2 > 0 ? 1 : -1, meet);
		struct oracle_image *A = area_of(w, w, q.p, na), *B = area_of(w, w, q.p + na, nb);
		struct oracle_image *M = nm >= 3 ? area_of(w, w, meet, nm) : NULL;
		double *want = malloc(sizeof(double) * (size_t)(w * w));

		for (int rule = 0; rule < RASTER_FILL_COUNT; rule++) {
			double keep = rule == RASTER_FILL_NONZERO && dir2 > 0 ? 1 : 2;
			uint8_t *al = fill_alpha(w, w, &q, rule, RASTER_METHOD_SCANLINE);
			int at = 0;

			for (int i = 0; i < w * w; i++)
				want[i] = A->cov[i] + B->cov[i] - keep * (M ? M->cov[i] : 0);

			double e = max_error(al, want, w, w, &at);

			CHECK(e <= FINE_MAX, "case %d rule %d dir %d: %.3f/255 at %d,%d", k, rule, dir2,
			      e, at % w, at / w);
			worst = fmax(worst, e);
			free(al);
		}
		free(want);
		oracle_image_destroy(A);
		oracle_image_destroy(B);
		if (M)
			oracle_image_destroy(M);
	}
	printf("#   overlapping contours vs composed area oracle: max %.3f/255\n", worst);
}

/*
 * A figure eight (x = a cos t, y = b sin t cos t, turned, its crossing at
 * a random point): one contour crossing itself where its flattened curve
 * runs, its lobes wound opposite ways. Oracle: the two lobes' areas.
 */
static void test_figure_eight_exact(void)
{
	static struct poly q;
	double worst = 0;

	for (int k = 0; k < 30; k++) {
		double a = rnd_in(2, 30), b = a * rnd_in(0.2, 1.5), rot = rnd_in(0, PI);
		double ox = a + 4 + rnd(), oy = a + 4 + rnd();
		uint32_t half = (uint32_t)ceil(PI / acos(1 - TOL / fmax(a, b))) / 2 + 4;
		int w = (int)(2 * a + 2 * b) + 10;

		q.n = q.nc = 0;
		for (uint32_t i = 0; i < 2 * half; i++) {
			double t = -PI / 2 + PI * i / half, x = a * cos(t), y = b * sin(t) * cos(t);

			if (i == half)
				x = y = 0;	/* the crossing, exactly */
			q.p[q.n++] = (struct raster_point){ ox + x * cos(rot) - y * sin(rot),
							    oy + x * sin(rot) + y * cos(rot) };
		}
		q.p[0] = (struct raster_point){ ox, oy };
		poly_close(&q, 0);

		struct raster_point *lobe2 = malloc(sizeof(*lobe2) * half);

		for (uint32_t i = 0; i < half; i++)
			lobe2[i] = q.p[half + i];

		struct oracle_image *L1 = area_of(w, w, q.p, half), *L2 = area_of(w, w, lobe2, half);

		for (int i = 0; i < w * w; i++)
			L1->cov[i] += L2->cov[i];
		for (int rule = 0; rule < RASTER_FILL_COUNT; rule++) {
			uint8_t *al = fill_alpha(w, w, &q, rule, RASTER_METHOD_SCANLINE);
			int at = 0;
			double e = max_error(al, L1->cov, w, w, &at);

			CHECK(e <= FINE_MAX, "case %d rule %d: %.3f/255 at %d,%d", k, rule, e, at % w,
			      at / w);
			worst = fmax(worst, e);
			free(al);
		}
		oracle_image_destroy(L1);
		oracle_image_destroy(L2);
		free(lobe2);
	}
	printf("#   figure eights vs lobe areas: max %.3f/255\n", worst);
}

/*
 * A flattened circle with a curl: at one of its vertices X the contour
 * runs round a small loop of 3 to 16 short edges, 0.05 to 0.45 px across,
 * back to X and on: consecutive edges of one contour turning a whole turn
 * inside a pixel or two. Wound the circle's way the loop has winding 2
 * (covered under nonzero, a hole under even-odd), the other way winding 0
 * (a hole under both); or the contour runs out along a spike and back,
 * folding onto itself (nothing changes). Oracle: the circle's area less
 * the loop's where the loop is a hole.
 */
static void test_curls_exact(void)
{
	static struct poly q;
	double worst = 0;

	for (int k = 0; k < 300; k++) {
		double r = rnd_in(4, 60), c = r + 4 + rnd(), lr = rnd_in(0.025, 0.225);
		int w = (int)(2 * r) + 10, kind = k % 3;
		uint32_t n = (uint32_t)ceil(PI / acos(1 - TOL / r)), at = (uint32_t)rnd_int(0, (int)n - 1);
		uint32_t m = (uint32_t)rnd_int(3, 16);
		struct raster_point loop[17];

		q.n = q.nc = 0;
		for (uint32_t i = 0; i < n; i++) {
			double a = 2 * PI * i / n;
			struct raster_point x = { c + r * cos(a), c + r * sin(a) };

			q.p[q.n++] = x;
			if (i != at)
				continue;

			double in = kind == 1 ? -1 : 1;	/* the loop's way round: 1 the circle's */
			/* loop centre just inside the circle, on the way to the centre */
			struct raster_point lc = { x.x - lr * cos(a), x.y - lr * sin(a) };

			for (uint32_t j = 1; j < m; j++) {
				double b = a + in * 2 * PI * j / m;

				loop[j] = (struct raster_point){ lc.x + lr * cos(b), lc.y + lr * sin(b) };
			}
			if (kind == 2) {	/* a spike: out to a point and back the same way */
				struct raster_point tip = { x.x - 2 * lr * cos(a + 0.7),
							    x.y - 2 * lr * sin(a + 0.7) };

				q.p[q.n++] = tip;
			} else {
				for (uint32_t j = 1; j < m; j++)
					q.p[q.n++] = loop[j];
			}
			q.p[q.n++] = x;
		}
		poly_close(&q, 0);

		loop[0] = (struct raster_point){ c + r * cos(2 * PI * at / n), c + r * sin(2 * PI * at / n) };
		struct oracle_image *L = area_of(w, w, loop, m);
		struct oracle_image *ring = NULL;

		/* the circle alone: the contour without the excursion */
		{
			struct raster_point *cp = malloc(sizeof(*cp) * n);

			for (uint32_t i = 0; i < n; i++)
				cp[i] = (struct raster_point){ c + r * cos(2 * PI * i / n),
							       c + r * sin(2 * PI * i / n) };
			ring = area_of(w, w, cp, n);
			free(cp);
		}
		for (int rule = 0; rule < RASTER_FILL_COUNT; rule++) {
			bool hole = kind == 1 || (kind == 0 && rule == RASTER_FILL_EVEN_ODD);
			double *want = malloc(sizeof(double) * (size_t)(w * w));
			uint8_t *al = fill_alpha(w, w, &q, rule, RASTER_METHOD_SCANLINE);
			int where = 0;

			for (int i = 0; i < w * w; i++)
				want[i] = ring->cov[i] - (hole ? L->cov[i] : 0);

			double e = max_error(al, want, w, w, &where);

			CHECK(e <= FINE_MAX, "case %d kind %d rule %d: %.3f/255 at %d,%d", k, kind, rule,
			      e, where % w, where / w);
			worst = fmax(worst, e);
			free(al);
			free(want);
		}
		oracle_image_destroy(L);
		oracle_image_destroy(ring);
	}
	printf("#   curls and spikes vs composed area oracle: max %.3f/255\n", worst);
}

/* The largest difference of q's exact fill by scanline and by tessellation, and where. */
static int tess_diff(const struct poly *q, int w, int h, enum raster_fill_rule rule, int *at)
{
	uint8_t *a = fill_alpha(w, h, q, rule, RASTER_METHOD_SCANLINE);
	uint8_t *b = fill_alpha(w, h, q, rule, RASTER_METHOD_TESSELLATE);
	int worst = 0;

	for (int i = 0; i < w * h; i++)
		if (abs(a[i] - b[i]) > worst)
			worst = abs(a[i] - b[i]), *at = i;
	free(a);
	free(b);
	return worst;
}

/*
 * The generator that tries to beat the criterion: a contour whose run of
 * 3 to 14 (two contours: 8) short consecutive edges (0.02 to 0.6 px) wanders inside one or
 * two pixels, closed by two long edges far round; its turns one way with
 * steps summing to about 180 degrees (just below and just above the
 * bound), beyond it (spirals of up to three turns), zigzags of both signs,
 * near folds (turns of nearly 180 degrees), exact folds back along the last
 * edge between turns one way, and straight runs; sometimes a
 * second contour of the same kind through the same pixel (fewer edges in
 * all than fill_overlap.c resolves in one pixel: past them the scanline
 * fill keeps the summed coverage, as raster.h says). Oracle: the
 * tessellating method, whose sweep resolves the winding number before its
 * trapezoids are filled (no cell of it needs the check).
 */
static void test_generated_runs_against_tessellation(void)
{
	static struct poly q;
	int worst = 0;

	for (int k = 0; k < 3000; k++) {
		int w = 12, h = 12;

		q.n = q.nc = 0;
		for (int c = 0, nc = k % 4 == 3 ? 2 : 1; c < nc; c++) {
			uint32_t start = q.n, m = (uint32_t)rnd_int(3, nc == 2 ? 8 : 14);
			int mode = rnd_int(0, 6);
			double total = mode == 0 ? PI * rnd_in(0.8, 1.2) : mode == 1 ? rnd_in(1.2, 6) * PI
				       : PI * rnd_in(0, 0.9);
			double a = rnd_in(0, 2 * PI), x = 5 + rnd_in(0, 1), y = 5 + rnd_in(0, 1);
			double len = rnd_in(0.02, 0.3), sgn = rnd() < 0.5 ? -1 : 1;

			if (mode == 6)
				x = round(x * 1024) / 1024, y = round(y * 1024) / 1024;
			q.p[q.n++] = (struct raster_point){ x, y };
			for (uint32_t i = 0; i < m; i++) {
				double turn;

				if (mode <= 2)	/* one way round, summing to total */
					turn = sgn * total / m * rnd_in(0.5, 1.5);
				else if (mode == 3)	/* zigzag */
					turn = (i & 1 ? 1 : -1) * rnd_in(0.1, 2.5);
				else if (mode == 4)	/* near folds */
					turn = sgn * (PI - rnd_in(0, 0.1)) * (rnd() < 0.5 ? 1 : -1);
				else if (mode == 6)	/* turns one way and exact folds */
					turn = sgn * rnd_in(0.3, 0.7) * PI;
				else
					turn = 0;
				a += turn;
				x += len * rnd_in(0.3, 1.7) * cos(a);
				y += len * rnd_in(0.3, 1.7) * sin(a);
				if (mode == 6 && i > 0 && rnd() < 0.4) {
					/* back along the last edge, 1 to 3 times its length */
					struct raster_point u = q.p[q.n - 2], v = q.p[q.n - 1];
					double f = rnd_int(1, 3);

					x = v.x - f * (v.x - u.x), y = v.y - f * (v.y - u.y);
				}
				if (mode == 6)	/* on the fill's 1/1024 grid, so that a fold stays exact */
					x = round(x * 1024) / 1024, y = round(y * 1024) / 1024;
				q.p[q.n++] = (struct raster_point){ x, y };
			}
			/* far round: the contour closes through points outside the pixels */
			double b = rnd_in(0, 2 * PI);

			q.p[q.n++] = (struct raster_point){ 6 + 5 * cos(b), 6 + 5 * sin(b) };
			q.p[q.n++] = (struct raster_point){ 6 + 5 * cos(b + 2), 6 + 5 * sin(b + 2) };
			poly_close(&q, start);
			rotate_start(&q, q.nc - 1, (uint32_t)rnd_int(0, (int)q.counts[q.nc - 1] - 1));
		}
		for (int rule = 0; rule < RASTER_FILL_COUNT; rule++) {
			int at = 0, d = tess_diff(&q, w, h, rule, &at);

			CHECK(d <= TESS_MAX, "case %d rule %d: %d/255 apart at %d,%d", k, rule, d, at % w,
			      at / w);
			worst = d > worst ? d : worst;
		}
	}
	printf("#   generated runs: scanline vs tessellated max %d/255 apart\n", worst);
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_flattened_curves_within_rounding);
	RUN(test_overlapping_contours_exact);
	RUN(test_figure_eight_exact);
	RUN(test_curls_exact);
	RUN(test_generated_runs_against_tessellation);
	raster_ctx_destroy(ctx);
	return check_done();
}
