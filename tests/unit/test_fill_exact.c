/* SPDX-License-Identifier: MIT */
/*
 * The exact fill's vertices in 22.10 fixed point (1/1024 px, the size of
 * its cells): slivers stay within the 8-bit rounding of the exact area
 * oracle, and surfaces of the largest side, with vertices at the far end
 * of the fixed-point range or far outside it, neither overflow nor wrap.
 * Simple rings skip the checks for edges meeting in a cell: they stay
 * exact, small ones and ones wider than a word of quads and taller than a
 * band of rows, and ones round a point far off their box's centre (crossing
 * themselves, too), and rings that are simple but for one touch, fold or second turn
 * are still computed exactly (against the sampling oracle), and so are
 * self-crossing rings, clipped or not, clipped equal to unclipped inside,
 * and rings drawn as two stripes of rows, each with its own clip.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../oracle/oracle.h"
#include "raster.h"

#define PI 3.14159265358979323846
#define WHITE 0xffffffffu
#define BLACK 0xff000000u
/* 8-bit rounding (1/2) plus what snapping to 1/1024 px may add. */
#define FINE_MAX 1.0
/* Against the sampling oracle, whose own error is up to 1/256 per edge in a pixel. */
#define SAMPLED_MAX 2.0
/* The same for the few edges of a small self-crossing ring in one pixel (0.71 seen). */
#define CROSSING_MAX 1.5

static struct raster_ctx *ctx;

/* xorshift64*, so failures reproduce. */
static uint64_t rng = 0x9e3779b97f4a7c15ull;

static double rnd_in(double lo, double hi)
{
	rng ^= rng >> 12;
	rng ^= rng << 25;
	rng ^= rng >> 27;
	return lo + (hi - lo) * (double)((rng * 2685821657736338717ull) >> 11) * 0x1p-53;
}

/*
 * Max error (1/255) of the exact fill of p, white on black, against the
 * area oracle, or the sampling oracle when sampled. 0 < cut < h: filled as
 * two stripes, rows above cut with a clip of their own, then those below,
 * as the daemon's threads draw.
 */
static struct oracle_error oracle_error(int w, int h, const struct raster_point *p, uint32_t n,
					enum raster_fill_rule rule, bool sampled, int cut)
{
	struct raster_surface s = { malloc(sizeof(uint32_t) * (size_t)w * (size_t)h), w, h, w,
				    { 0, 0, w, h }, NULL };
	struct raster_style st = raster_style_default();
	struct oracle_image *cov = oracle_image_create(w, h);
	struct oracle_pt *o = malloc(sizeof(*o) * n);
	struct oracle_error e = { 0 };

	for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
		s.pixels[i] = BLACK;
	for (uint32_t i = 0; i < n; i++)
		o[i] = (struct oracle_pt){ p[i].x, p[i].y };
	st.rule = rule;
	if (cut > 0 && cut < h) {
		s.clip = (struct raster_rect){ 0, 0, w, cut };
		CHECK(raster_fill_polygon(ctx, &s, p, &n, 1, &st) == 0, "fill above");
		s.clip = (struct raster_rect){ 0, cut, w, h };
	}
	CHECK(raster_fill_polygon(ctx, &s, p, &n, 1, &st) == 0, "fill");
	CHECK((sampled ? oracle_sample(cov, o, &n, 1, rule == RASTER_FILL_EVEN_ODD ?
						  ORACLE_EVEN_ODD : ORACLE_NONZERO, ORACLE_SAMPLES)
		       : oracle_area(cov, o, &n, 1)) == 0, "oracle");
	CHECK(oracle_compare(s.pixels, s.stride, cov, WHITE, BLACK, &e) == 0, "compare");
	oracle_image_destroy(cov);
	free(o);
	free(s.pixels);
	return e;
}

static struct oracle_error exact_error(int w, int h, const struct raster_point *p, uint32_t n,
				       enum raster_fill_rule rule)
{
	return oracle_error(w, h, p, n, rule, false, 0);
}

/*
 * Triangles 20 to 60 px long and 0.02 to 0.5 px wide at every angle: with
 * vertices snapped to 1/256 px these reached 1.5/255.
 */
static void test_slivers_within_rounding(void)
{
	double worst = 0;

	for (int k = 0; k < 400; k++) {
		double len = rnd_in(20, 60), a = rnd_in(0, 2 * PI), w = rnd_in(0.02, 0.5);
		double cx = rnd_in(31, 33), cy = rnd_in(31, 33);
		struct raster_point p[3] = {
			{ cx + len / 2 * cos(a), cy + len / 2 * sin(a) },
			{ cx - len / 2 * cos(a), cy - len / 2 * sin(a) },
			{ cx + w * cos(a + PI / 2), cy + w * sin(a + PI / 2) },
		};
		struct oracle_error e = exact_error(64, 64, p, 3, RASTER_FILL_NONZERO);

		CHECK(e.max <= FINE_MAX, "sliver %d: max %.3f/255 at %d,%d", k, e.max, e.max_x,
		      e.max_y);
		worst = fmax(worst, e.max);
	}
	printf("#   slivers vs area oracle: max %.3f/255\n", worst);
}

/*
 * Surfaces RASTER_MAX_DIM long: vertices at the far end, where 22.10 is
 * 2^24, and vertices far outside clamped there, under both rules.
 */
static void test_largest_side_no_overflow(void)
{
	const double far[] = { RASTER_MAX_DIM, 1e7, 1e18, FLT_MAX };
	const int32_t m = RASTER_MAX_DIM;

	for (int k = 0; k < 4; k++) {
		double f = far[k];
		struct raster_point across[3] = { { -f, 0.3 }, { f, 1.7 }, { m - 0.25, 3.9 } };
		struct raster_point down[3] = { { 0.4, -f }, { 3.6, m - 0.75 }, { 2.1, f } };
		struct raster_point corner[4] = { { m - 3.3, 0.1 }, { m - 0.01, 0.2 },
						  { m - 0.02, 3.95 }, { m - 2.5, 3.5 } };

		for (int rule = 0; rule < RASTER_FILL_COUNT; rule++) {
			struct oracle_error e = exact_error(m, 4, across, 3, rule);

			CHECK(e.max <= FINE_MAX, "across %g rule %d: max %.3f at %d,%d", f, rule,
			      e.max, e.max_x, e.max_y);
			e = exact_error(4, m, down, 3, rule);
			CHECK(e.max <= FINE_MAX, "down %g rule %d: max %.3f at %d,%d", f, rule, e.max,
			      e.max_x, e.max_y);
			e = exact_error(m, 4, corner, 4, rule);
			CHECK(e.max <= FINE_MAX, "corner rule %d: max %.3f at %d,%d", rule, e.max,
			      e.max_x, e.max_y);
		}
	}
}

/*
 * A star-shaped ring of n vertices round (cx, cy): vertex i at a random
 * angle inside the i-th of n equal sectors of the circle, so the ring is
 * simple, and at a random distance from rmin to rmax.
 */
static void star_ring(struct raster_point *p, uint32_t n, double cx, double cy, double rmin,
		      double rmax)
{
	for (uint32_t i = 0; i < n; i++) {
		double a = (i + rnd_in(0.05, 0.95)) * 2 * PI / n, r = rnd_in(rmin, rmax);

		p[i] = (struct raster_point){ cx + r * cos(a), cy + r * sin(a) };
	}
}

/* Where a test's random star-shaped rings lie: the surface, and the ranges drawn from. */
struct star_spec {
	int w, h;
	double cx[2], cy[2];  /* the centre */
	double rmin, rmax[2]; /* the nearest distance, and the range of the farthest */
};

/*
 * Case k of s: a star-shaped ring of n vertices (at most 100) round a
 * random centre, filled under each rule within the rounding of the area
 * oracle.
 */
static void star_within_rounding(const struct star_spec *s, int k, uint32_t n)
{
	struct raster_point p[100];
	double cx = rnd_in(s->cx[0], s->cx[1]), cy = rnd_in(s->cy[0], s->cy[1]);
	double rmax = rnd_in(s->rmax[0], s->rmax[1]);

	star_ring(p, n, cx, cy, s->rmin, rmax);
	for (int rule = 0; rule < RASTER_FILL_COUNT; rule++) {
		struct oracle_error e = exact_error(s->w, s->h, p, n, rule);

		CHECK(e.max <= FINE_MAX, "case %d rule %d: max %.3f at %d,%d", k, rule, e.max,
		      e.max_x, e.max_y);
	}
}

/*
 * Random star-shaped polygons: simple, concave, 4 to 60 vertices, some
 * crossing the sides of a surface whose width is no multiple of four.
 */
static void test_simple_rings_within_rounding(void)
{
	const struct star_spec s = { 61, 64, { 10, 51 }, { 10, 54 }, 1, { 6, 29 } };

	for (int k = 0; k < 120; k++)
		star_within_rounding(&s, k, 4 + (uint32_t)(k % 57));
}

/*
 * Random star-shaped polygons wider than a 64-bit word of quads (256 px)
 * and taller than a band of rows, many crossing the sides of a surface
 * whose width is no multiple of four (the clip cuts a quad): edges carried
 * from band to band and quads in several words of a row stay exact.
 */
static void test_large_simple_rings_within_rounding(void)
{
	const struct star_spec s = { 701, 301, { 100, 601 }, { 50, 251 }, 5, { 150, 420 } };

	for (int k = 0; k < 16; k++)
		star_within_rounding(&s, k, 5 + (uint32_t)(k * 6));
}

/*
 * Rings of random radii, from a tenth of the farthest, round a point off
 * their box's centre, which the test for simple rings proves star-shaped
 * from a point it moves off the edges it lies beyond: within the rounding
 * of the area oracle. The same rings with two neighbours' angles swapped,
 * most crossing themselves there, whichever point is tried: as the
 * sampling oracle has them.
 */
static void test_lopsided_rings_within_rounding(void)
{
	for (int k = 0; k < 80; k++) {
		struct raster_point p[60], t;
		uint32_t n = 12 + (uint32_t)(k % 48), j = (uint32_t)rnd_in(0, n - 1);
		enum raster_fill_rule rule = k & 1 ? RASTER_FILL_EVEN_ODD : RASTER_FILL_NONZERO;
		struct oracle_error e;

		star_ring(p, n, rnd_in(75, 85), rnd_in(60, 70), 6, 60);
		e = exact_error(160, 130, p, n, rule);
		CHECK(e.max <= FINE_MAX, "case %d rule %d: max %.3f at %d,%d", k, rule, e.max,
		      e.max_x, e.max_y);
		t = p[j], p[j] = p[j + 1], p[j + 1] = t;
		e = oracle_error(160, 130, p, n, rule, true, 0);
		CHECK(e.max <= SAMPLED_MAX, "case %d rule %d swapped at %u: max %.3f at %d,%d", k,
		      rule, j, e.max, e.max_x, e.max_y);
	}
}

/*
 * One ring through a vertex twice (two triangles meeting at a point), one
 * with a zero-width spike folding back on itself, one going round a square
 * twice (winding 2, a hole under even-odd): none is simple, so cells where
 * its edges meet are computed exactly.
 */
static void test_nearly_simple_rings_exact(void)
{
	struct raster_point touch[6] = { { 4.2, 4.1 }, { 27.7, 4.6 }, { 16.3, 16.4 },
					 { 28.1, 27.9 }, { 4.4, 27.3 }, { 16.3, 16.4 } };
	struct raster_point spike[7] = { { 4.3, 4.2 }, { 20.6, 4.2 }, { 20.6, 1.3 }, { 20.6, 4.2 },
					 { 27.9, 4.2 }, { 27.9, 27.6 }, { 4.3, 27.6 } };
	struct raster_point twice[8] = { { 5.3, 6.1 }, { 26.7, 5.2 }, { 25.9, 27.4 }, { 6.2, 26.6 },
					 { 5.3, 6.1 }, { 26.7, 5.2 }, { 25.9, 27.4 }, { 6.2, 26.6 } };
	const struct { const struct raster_point *p; uint32_t n; const char *name; } rings[] = {
		{ touch, 6, "touch" }, { spike, 7, "spike" }, { twice, 8, "twice" },
	};

	for (int k = 0; k < 3; k++) {
		for (int rule = 0; rule < RASTER_FILL_COUNT; rule++) {
			struct oracle_error e = oracle_error(32, 32, rings[k].p, rings[k].n, rule, true, 0);

			CHECK(e.max <= SAMPLED_MAX, "%s rule %d: max %.3f at %d,%d", rings[k].name,
			      rule, e.max, e.max_x, e.max_y);
		}
	}
}

/*
 * Rings cut into two stripes of rows: clamping lays what lies beyond a
 * stripe along its top or bottom side, runs of horizontal edges folding
 * back and forth, which are straightened before a ring is tested for
 * being simple. Star-shaped rings round a centre near the cut, crossing it
 * twice or more; combs whose teeth cross the cut, each tooth a run
 * on the side; an arch whose legs cross it at every cut, one run each,
 * the stripe below holding two pieces; and a ring going round twice
 * (winding 2): every stripe stays within the rounding of the area oracle
 * for simple rings and of the sampling oracle for the others.
 */
static void test_striped_rings_within_rounding(void)
{
	const struct raster_point arch[8] = { { 4.3, 24.6 }, { 4.6, 4.2 }, { 28.2, 4.4 },
					      { 27.7, 27.3 }, { 20.4, 27.1 }, { 20.7, 10.5 },
					      { 10.2, 10.8 }, { 12.6, 28.9 } };
	const struct raster_point twice[8] = { { 5.3, 6.1 }, { 26.7, 5.2 }, { 25.9, 27.4 },
					       { 6.2, 26.6 }, { 5.3, 6.1 }, { 26.7, 5.2 },
					       { 25.9, 27.4 }, { 6.2, 26.6 } };

	for (int k = 0; k < 60; k++) {
		struct raster_point p[100];
		uint32_t n = 5 + (uint32_t)(k * 3 % 96);
		int cut = (int)rnd_in(20, 180);
		double cx = rnd_in(60, 240), cy = cut + rnd_in(-10, 10), rmax = rnd_in(40, 140);

		star_ring(p, n, cx, cy, 3, rmax);
		for (int rule = 0; rule < RASTER_FILL_COUNT; rule++) {
			struct oracle_error e = oracle_error(301, 201, p, n, rule, false, cut);

			CHECK(e.max <= FINE_MAX, "star %d rule %d cut %d: max %.3f at %d,%d", k,
			      rule, cut, e.max, e.max_x, e.max_y);
		}
	}
	for (int k = 0; k < 20; k++) {
		struct raster_point p[3 * 21 + 2];
		uint32_t teeth = 2 + (uint32_t)k, n = 0;
		int cut = (int)rnd_in(30, 60);

		for (uint32_t t = 0; t < teeth; t++) {
			double x = 10 + 280.0 * t / teeth, wd = 280.0 / teeth;

			p[n++] = (struct raster_point){ x + rnd_in(0, 0.3) * wd, rnd_in(cut - 20, cut - 1) };
			p[n++] = (struct raster_point){ x + rnd_in(0.3, 0.6) * wd, rnd_in(cut + 1, 90) };
			p[n++] = (struct raster_point){ x + rnd_in(0.6, 0.95) * wd, rnd_in(cut - 20, cut - 1) };
		}
		p[n++] = (struct raster_point){ 290, 5 };
		p[n++] = (struct raster_point){ 10, 5 };
		for (int rule = 0; rule < RASTER_FILL_COUNT; rule++) {
			struct oracle_error e = oracle_error(301, 101, p, n, rule, false, cut);

			CHECK(e.max <= FINE_MAX, "comb %d rule %d cut %d: max %.3f at %d,%d", k,
			      rule, cut, e.max, e.max_x, e.max_y);
		}
	}
	for (int cut = 1; cut < 32; cut++) {
		for (int rule = 0; rule < RASTER_FILL_COUNT; rule++) {
			struct oracle_error e = oracle_error(32, 32, arch, 8, rule, false, cut);
			struct oracle_error t = oracle_error(32, 32, twice, 8, rule, true, cut);

			CHECK(e.max <= FINE_MAX, "arch rule %d cut %d: max %.3f at %d,%d", rule, cut,
			      e.max, e.max_x, e.max_y);
			CHECK(t.max <= SAMPLED_MAX, "twice rule %d cut %d: max %.3f at %d,%d", rule,
			      cut, t.max, t.max_x, t.max_y);
		}
	}
}

/* Alpha of pixels w x h of p filled white on black with clip r under rule; the caller frees. */
static uint8_t *fill_alpha(int w, int h, const struct raster_point *p, uint32_t n,
			   enum raster_fill_rule rule, struct raster_rect r)
{
	struct raster_surface s = { malloc(sizeof(uint32_t) * (size_t)w * (size_t)h), w, h, w,
				    r, NULL };
	struct raster_style st = raster_style_default();
	uint8_t *a = malloc((size_t)w * (size_t)h);

	for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
		s.pixels[i] = BLACK;
	st.rule = rule;
	CHECK(raster_fill_polygon(ctx, &s, p, &n, 1, &st) == 0, "fill");
	for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
		a[i] = (uint8_t)s.pixels[i];
	free(s.pixels);
	return a;
}

/*
 * Worst difference (1/255) of p filled with clip r from p filled without
 * it, and of both from the sampling oracle, over the pixels of r inside
 * the surface and at least 1 px from r's border.
 */
static void clip_errors(int w, int h, const struct raster_point *p, uint32_t n,
			enum raster_fill_rule rule, struct raster_rect r, double *clip, double *vs)
{
	uint8_t *full = fill_alpha(w, h, p, n, rule, (struct raster_rect){ 0, 0, w, h });
	uint8_t *cut = fill_alpha(w, h, p, n, rule, r);
	struct oracle_image *cov = oracle_image_create(w, h);
	struct oracle_pt *o = malloc(sizeof(*o) * n);

	for (uint32_t i = 0; i < n; i++)
		o[i] = (struct oracle_pt){ p[i].x, p[i].y };
	CHECK(oracle_sample(cov, o, &n, 1, rule == RASTER_FILL_EVEN_ODD ? ORACLE_EVEN_ODD :
				ORACLE_NONZERO, ORACLE_SAMPLES) == 0, "oracle");
	*clip = *vs = 0;
	for (int y = r.y0 + 1 > 0 ? r.y0 + 1 : 0; y < r.y1 - 1 && y < h; y++) {
		for (int x = r.x0 + 1 > 0 ? r.x0 + 1 : 0; x < r.x1 - 1 && x < w; x++) {
			size_t i = (size_t)y * (size_t)w + (size_t)x;
			double want = cov->cov[i] * 255;

			*clip = fmax(*clip, abs(full[i] - cut[i]));
			*vs = fmax(*vs, fmax(fabs(full[i] - want), fabs(cut[i] - want)));
		}
	}
	oracle_image_destroy(cov);
	free(o);
	free(cut);
	free(full);
}

/*
 * A clip cuts a ring into another ring, starting elsewhere, with clamped
 * points and new edges on the clip's border, yet leaves the winding number
 * inside as it was: pixels at least 1 px inside the clip stay as drawn
 * unclipped, and as the oracle says. Self-intersecting rings of 4 to 8
 * points in a 20 px square cross each other in many pixels, where three
 * edges of a contour (A - B - C, A and C neighbours of B only) meet; and
 * the ring of a report where such a pixel, 4 px inside the clip, went
 * from 0x6d to 0x0b.
 */
static void test_clipped_self_crossing_rings(void)
{
	const struct raster_point report[6] = {
		{ 26.76, 2.9978125 }, { 42.56, 58.055625 }, { 32.84, 40.14171875 },
		{ 38.46, 50.6578125 }, { 24.55, 0.425625 }, { 42.36, 41.3934375 },
	};
	double worst_clip = 0, worst_vs = 0, dc, dv;

	for (int rule = 0; rule < RASTER_FILL_COUNT; rule++) {
		clip_errors(64, 64, report, 6, rule, (struct raster_rect){ 3, 2, 60, 63 }, &dc, &dv);
		CHECK(dc <= 1 && dv <= CROSSING_MAX, "report rule %d: clip %.0f, oracle %.3f/255",
		      rule, dc, dv);
	}
	for (int k = 0; k < 400; k++) {
		struct raster_point p[8];
		uint32_t n = 4 + (uint32_t)(k % 5);
		int32_t x0 = (int32_t)rnd_in(-3, 12), y0 = (int32_t)rnd_in(-3, 12);
		struct raster_rect r = { x0, y0, x0 + (int32_t)rnd_in(3, 20),
					 y0 + (int32_t)rnd_in(3, 20) };
		enum raster_fill_rule rule = k & 1 ? RASTER_FILL_EVEN_ODD : RASTER_FILL_NONZERO;

		for (uint32_t i = 0; i < n; i++)
			p[i] = (struct raster_point){ rnd_in(2, 22), rnd_in(2, 22) };
		clip_errors(24, 24, p, n, rule, r, &dc, &dv);
		CHECK(dc <= 1, "case %d rule %d clip %d,%d,%d,%d: clipped off by %.0f/255", k, rule,
		      r.x0, r.y0, r.x1, r.y1, dc);
		CHECK(dv <= CROSSING_MAX, "case %d rule %d: %.3f/255 from the oracle", k, rule, dv);
		worst_clip = fmax(worst_clip, dc);
		worst_vs = fmax(worst_vs, dv);
	}
	printf("#   clipped vs unclipped: max %.0f/255; vs sampling oracle: max %.3f/255\n",
	       worst_clip, worst_vs);
}

/*
 * Pixels of ring p (n + 3 points, the last 3 left free) filled white on
 * black onto a w x h surface, alone or (with_far) beside a triangle in the
 * surface's top left 12 x 12 px, which makes the rings two contours.
 */
static uint32_t *fill_with_far(int w, int h, struct raster_point *p, uint32_t n, bool with_far)
{
	struct raster_surface s = { malloc(sizeof(uint32_t) * (size_t)w * (size_t)h), w, h, w,
				    { 0, 0, w, h }, NULL };
	struct raster_style st = raster_style_default();
	uint32_t counts[2] = { n, 3 };

	for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
		s.pixels[i] = BLACK;
	p[n] = (struct raster_point){ 2.3, 2.6 };
	p[n + 1] = (struct raster_point){ 9.7, 3.1 };
	p[n + 2] = (struct raster_point){ 4.1, 10.2 };
	CHECK(raster_fill_polygon(ctx, &s, p, counts, with_far ? 2 : 1, &st) == 0, "fill");
	return s.pixels;
}

/*
 * A simple ring's cells, walked a band at a time (the whole rows of its
 * steep and of its shallow edges each by a loop of their own), are those
 * of the row-by-row walk that rings of two contours take: a star-shaped
 * ring, never convex (so that it is swept into cells alone too), edges at
 * every slope, has the same pixels bit for bit alone as beside a far
 * triangle (its edges far apart, so that no cell of it needs the exact
 * overlap).
 */
static void test_band_walk_equals_row_walk(void)
{
	const int w = 403, h = 301;

	for (int k = 0; k < 400; k++) {
		struct raster_point p[35];
		uint32_t n = 6 + 2 * (uint32_t)(k % 13), diff = 0;
		double cx = rnd_in(180, 220), cy = rnd_in(140, 160);

		for (uint32_t i = 0; i < n; i++) {	/* every other point in: never convex */
			double a = (i + rnd_in(0.2, 0.8)) * 2 * PI / n;
			double r = i & 1 ? rnd_in(30, 60) : rnd_in(100, 135);

			p[i] = (struct raster_point){ cx + r * cos(a), cy + r * sin(a) };
		}
		uint32_t *alone = fill_with_far(w, h, p, n, false);
		uint32_t *two = fill_with_far(w, h, p, n, true);

		for (int y = 12; y < h; y++)
			for (int x = 12; x < w; x++)
				diff += alone[(size_t)y * w + x] != two[(size_t)y * w + x];
		CHECK(diff == 0, "case %d (%u points): %u pixels differ", k, n, diff);
		free(alone);
		free(two);
	}
}

/* A w x h surface, stride w + 3, of a pattern of colours and alphas, so that every operator changes it. */
static struct raster_surface patterned(int w, int h)
{
	struct raster_surface s = { malloc(sizeof(uint32_t) * (size_t)(w + 3) * (size_t)h), w, h,
				    w + 3, { 0, 0, w, h }, NULL };

	for (int y = 0; y < h; y++)
		for (int x = 0; x < w + 3; x++) {
			uint32_t a = (uint32_t)(x * 7 + y * 3) & 255;
			uint32_t c = (uint32_t)(x * 5 ^ y * 11) * 0x010203u;

			s.pixels[(size_t)y * (size_t)s.stride + (size_t)x] =
				a << 24 | (((c >> 16 & 255) * a / 255) << 16) |
				(((c >> 8 & 255) * a / 255) << 8) | ((c & 255) * a / 255);
		}
	return s;
}

/*
 * Shape kind of a batch at p, its points' count: a star-shaped ring over
 * most of the surface (the batch holds those), one across the surface's
 * side, a convex one, a small star-shaped one, a ring crossing itself, a
 * convex one across the top or bottom (convex once the folds its clamping
 * lays along the side are straightened).
 */
static uint32_t batch_shape(struct raster_point *p, int kind, int w, int h)
{
	uint32_t n = 5 + (uint32_t)rnd_in(0, 60);
	double cx = rnd_in(0.4 * w, 0.6 * w), cy = rnd_in(0.4 * h, 0.6 * h);

	switch (kind) {
	case 0:	/* stretched across: star-shaped still */
		n += 20;
		star_ring(p, n, cx, cy, rnd_in(5, 40), 0.48 * h);
		for (uint32_t i = 0; i < n; i++)
			p[i].x = cx + (p[i].x - cx) * w / h;
		return n;
	case 1:
		star_ring(p, n, rnd_in(-20, w + 20), rnd_in(-20, h + 20), 10, 0.7 * h);
		return n;
	case 2:
		star_ring(p, n, cx, cy, 0.45 * h, 0.45 * h);
		return n;
	case 3:
		star_ring(p, n, cx, cy, 2, 12);
		return n;
	case 4:
		for (uint32_t i = 0; i < n; i++) {
			p[i].x = rnd_in(-10, w + 10);
			p[i].y = rnd_in(-10, h + 10);
		}
		return n;
	default:
		star_ring(p, n, cx, cy < h / 2 ? 0 : h, 40, 40);
		return n;
	}
}

/* Polygons of a batch, as doubles or (small) int16 points, each by raster_fill_polygon(16): the error, *one those drawn. */
static int fill_one_by_one(struct raster_ctx *c, struct raster_surface *s,
			   const struct raster_point *p, const struct raster_point16 *p16,
			   const uint32_t *counts, uint32_t n, const struct raster_style *st,
			   bool small, uint32_t *one)
{
	int err = 0;

	*one = 0;
	for (uint32_t at = 0; *one < n; at += counts[(*one)++]) {
		err = small ? raster_fill_polygon16(c, s, p16 + at, &counts[*one], 1, st)
			    : raster_fill_polygon(c, s, p + at, &counts[*one], 1, st);
		if (err < 0)
			break;
	}
	return err;
}

/*
 * The memory limit of case k, for its batch drawn one by one into a fresh
 * context: what that takes and a little more (room for the polygons, not
 * for holding them too), or less than it takes (some refused).
 */
static size_t batch_limit(int k, struct raster_surface *s, const struct raster_point *p,
			  const struct raster_point16 *p16, const uint32_t *counts, uint32_t n,
			  const struct raster_style *st, bool small)
{
	struct raster_ctx *c = raster_ctx_create();
	uint32_t one;
	size_t used;

	fill_one_by_one(c, s, p, p16, counts, n, st, small, &one);
	used = raster_ctx_bytes(c);
	raster_ctx_destroy(c);
	return k % 16 == 7 ? used + (size_t)rnd_in(0, 4096) : (size_t)(used * rnd_in(0.3, 1));
}

/*
 * raster_fill_polygons, which holds the exact fills of simple rings over
 * most of the surface to draw them band by band of rows across all of
 * them, has the pixels of raster_fill_polygon on each in turn bit for
 * bit, the same error and count drawn: batches of held rings among
 * convex, small, self-crossing and clipped ones, under both rules, every
 * operator, opaque and translucent, inside a clip, as int16 points, and
 * under a memory limit (the same for both contexts) with room for the
 * polygons one by one but not for holding them, or without room for some.
 */
static void test_batch_equals_one_by_one(void)
{
	const int w = 720, h = 300;	/* a held ring's box holds 2^17 pixels or more */
	int bad = 0, refused = 0;

	for (int k = 0; k < 96; k++) {
		struct raster_point p[12 * 85];
		struct raster_point16 p16[12 * 85];
		uint32_t counts[12], n = 1 + (uint32_t)(k % 12), total = 0, drawn = 0, one = 0;
		struct raster_style st = raster_style_default();
		struct raster_surface a = patterned(w, h), b = patterned(w, h);
		bool limited = k % 8 == 7, small = k % 4 == 1;
		struct raster_ctx *ca = limited ? raster_ctx_create() : ctx;
		struct raster_ctx *cb = limited ? raster_ctx_create() : ctx;
		int ea, eb;

		st.rule = (enum raster_fill_rule)(k / 2 % 2);
		st.blend = (enum raster_blend)(k % RASTER_BLEND_COUNT);
		st.color = (k & 1 ? 0x80000000u : 0xff000000u) | ((uint32_t)k * 0x2f1b37u & 0xffffff);
		if (k % 3 == 2) {	/* drawn in turn: an initializer's order is unspecified */
			a.clip.x0 = (int32_t)rnd_in(0, 40);
			a.clip.y0 = (int32_t)rnd_in(0, 40);
			a.clip.x1 = (int32_t)rnd_in(640, w);
			a.clip.y1 = (int32_t)rnd_in(240, h);
			b.clip = a.clip;
		}
		for (uint32_t i = 0; i < n; i++) {
			counts[i] = batch_shape(p + total, i % 3 ? 0 : (int)rnd_in(1, 6), w, h);
			total += counts[i];
		}
		for (uint32_t i = 0; i < total; i++)
			p16[i] = (struct raster_point16){ (int16_t)lrint(p[i].x), (int16_t)lrint(p[i].y) };
		if (limited) {
			size_t limit = batch_limit(k, &a, p, p16, counts, n, &st, small);

			free(a.pixels);
			a = patterned(w, h);
			a.clip = b.clip;
			raster_ctx_set_limit(ca, limit);
			raster_ctx_set_limit(cb, limit);
		}
		if (small)
			eb = raster_fill_polygons16(cb, &b, p16, counts, n, &st, &drawn);
		else
			eb = raster_fill_polygons(cb, &b, p, counts, n, &st, &drawn);
		ea = fill_one_by_one(ca, &a, p, p16, counts, n, &st, small, &one);
		refused += eb < 0;
		for (int y = 0; y < h; y++)
			bad += memcmp(a.pixels + (size_t)y * (size_t)a.stride,
				      b.pixels + (size_t)y * (size_t)b.stride,
				      sizeof(uint32_t) * (size_t)a.stride) != 0;
		CHECK(ea == eb && drawn == one, "case %d: error %d, %u drawn; one by one %d, %u", k,
		      eb, drawn, ea, one);
		if (limited) {
			raster_ctx_destroy(ca);
			raster_ctx_destroy(cb);
		}
		free(a.pixels);
		free(b.pixels);
	}
	CHECK(bad == 0, "%d rows differ between batches and their polygons one by one", bad);
	CHECK(refused > 0, "the memory limit refused no batch");
}

/*
 * A batch that held its fills leaves its context no larger than the same
 * polygons drawn one by one leave theirs: the held edges are a batch's,
 * not one polygon's, and a later call under the limit must find the room
 * it would have had.
 */
static void test_batch_gives_room_back(void)
{
	const int w = 720, h = 300;
	struct raster_point p[24 * 85];
	uint32_t counts[24], total = 0, one = 0;
	struct raster_style st = raster_style_default();
	struct raster_surface a = patterned(w, h), b = patterned(w, h);
	struct raster_ctx *ca = raster_ctx_create(), *cb = raster_ctx_create();

	st.color = 0x80402010u;
	for (uint32_t i = 0; i < 24; i++) {
		counts[i] = batch_shape(p + total, 0, w, h);
		total += counts[i];
	}
	CHECK(!raster_fill_polygons(cb, &b, p, counts, 24, &st, NULL), "the batch drawn");
	CHECK(!fill_one_by_one(ca, &a, p, NULL, counts, 24, &st, false, &one), "one by one drawn");
	CHECK(raster_ctx_bytes(cb) <= raster_ctx_bytes(ca),
	      "the batch left %zu bytes in its context, one by one %zu", raster_ctx_bytes(cb),
	      raster_ctx_bytes(ca));
	raster_ctx_destroy(ca);
	raster_ctx_destroy(cb);
	free(a.pixels);
	free(b.pixels);
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_slivers_within_rounding);
	RUN(test_largest_side_no_overflow);
	RUN(test_simple_rings_within_rounding);
	RUN(test_large_simple_rings_within_rounding);
	RUN(test_lopsided_rings_within_rounding);
	RUN(test_nearly_simple_rings_exact);
	RUN(test_clipped_self_crossing_rings);
	RUN(test_striped_rings_within_rounding);
	RUN(test_band_walk_equals_row_walk);
	RUN(test_batch_equals_one_by_one);
	RUN(test_batch_gives_room_back);
	raster_ctx_destroy(ctx);
	return check_done();
}
