/* SPDX-License-Identifier: MIT */
/*
 * Polygon fill, rectangles and clears. Coverage is checked against the
 * independent oracle in tests/oracle (exact areas, dense sampling, pixel
 * centres) and against properties: meshes sharing edges cover each pixel
 * once, the convex walk equals the edge table, clipped equals unclipped,
 * invalid input leaves the surface untouched.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../image.h"
#include "../oracle/oracle.h"
#include "blend.h"
#include "fill.h"
#include "raster.h"

#define PI 3.14159265358979323846
#define WHITE 0xffffffffu
#define BLACK 0xff000000u
/* Exact AA against the exact oracle, in 1/255: 8-bit rounding plus 1/256-px snapping. */
#define EXACT_MAX 2.0

static struct raster_ctx *ctx;

/* Largest difference of the blue channel between a and b over the surface. */
static int max_diff(const struct img *a, const struct img *b)
{
	int worst = 0;

	for (int y = 0; y < a->s.height; y++) {
		for (int x = 0; x < a->s.width; x++) {
			int d = abs((int)(px(a, x, y) & 0xff) - (int)(px(b, x, y) & 0xff));

			worst = d > worst ? d : worst;
		}
	}
	return worst;
}

static int fill(struct img *im, const struct raster_point *p, const uint32_t *counts,
		uint32_t nc, enum raster_aa aa, enum raster_fill_rule rule, uint32_t color)
{
	struct raster_style st = raster_style_default();

	st.aa = aa;
	st.rule = rule;
	st.color = color;
	st.seed = 7;
	return raster_fill_polygon(ctx, &im->s, p, counts, nc, &st);
}

static int fill1(struct img *im, const struct raster_point *p, uint32_t n, enum raster_aa aa)
{
	return fill(im, p, &n, 1, aa, RASTER_FILL_NONZERO, WHITE);
}

/* xorshift64*, so failures reproduce. */
static uint64_t rng = 0x2545f4914f6cdd1dull;

static double rnd(void)
{
	rng ^= rng >> 12;
	rng ^= rng << 25;
	rng ^= rng >> 27;
	return (double)((rng * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}

static double rnd_in(double lo, double hi)
{
	return lo + (hi - lo) * rnd();
}

static struct oracle_pt *to_oracle(const struct raster_point *p, size_t n)
{
	struct oracle_pt *o = malloc(sizeof(*o) * (n ? n : 1));

	for (size_t i = 0; i < n; i++)
		o[i] = (struct oracle_pt){ p[i].x, p[i].y };
	return o;
}

static size_t total_of(const uint32_t *counts, uint32_t nc)
{
	size_t t = 0;

	for (uint32_t i = 0; i < nc; i++)
		t += counts[i];
	return t;
}

/* The oracle's coverage image: exact areas, or dense samples when sampled. */
static struct oracle_image *oracle_cov(int w, int h, const struct raster_point *p,
				       const uint32_t *counts, uint32_t nc,
				       enum raster_fill_rule rule, bool sampled)
{
	struct oracle_image *img = oracle_image_create(w, h);
	struct oracle_pt *o = to_oracle(p, total_of(counts, nc));
	enum oracle_rule r = rule == RASTER_FILL_EVEN_ODD ? ORACLE_EVEN_ODD : ORACLE_NONZERO;
	int err = sampled ? oracle_sample(img, o, counts, nc, r, ORACLE_SAMPLES)
			  : oracle_area(img, o, counts, nc);

	CHECK(err == 0, "oracle failed: %d", err);
	free(o);
	return img;
}

/* Max and rms channel error (1/255) of white-on-black im against cov. */
static struct oracle_error error_of(const struct img *im, const struct oracle_image *cov)
{
	struct oracle_error e = { 0 };

	CHECK(oracle_compare(im->px, im->s.stride, cov, WHITE, BLACK, &e) == 0, "compare");
	return e;
}

/* Exact-mode error of a polygon against the oracle on a w x h surface. */
static struct oracle_error exact_error(int w, int h, const struct raster_point *p,
				       const uint32_t *counts, uint32_t nc,
				       enum raster_fill_rule rule, bool sampled)
{
	struct img im = img_new(w, h, BLACK);
	struct oracle_image *cov = oracle_cov(w, h, p, counts, nc, rule, sampled);
	int err = fill(&im, p, counts, nc, RASTER_AA_EXACT, rule, WHITE);
	struct oracle_error e = error_of(&im, cov);

	CHECK(err == 0, "fill failed: %d", err);
	oracle_image_destroy(cov);
	img_free(&im);
	return e;
}

/* n random points on a circle, in angle order: a convex polygon. */
static void random_convex(struct raster_point *p, uint32_t n, double cx, double cy, double r)
{
	double a[64];

	for (uint32_t i = 0; i < n; i++)
		a[i] = rnd_in(0, 2 * PI);
	for (uint32_t i = 1; i < n; i++)
		for (uint32_t j = i; j > 0 && a[j - 1] > a[j]; j--) {
			double t = a[j];

			a[j] = a[j - 1], a[j - 1] = t;
		}
	for (uint32_t i = 0; i < n; i++)
		p[i] = (struct raster_point){ cx + r * cos(a[i]), cy + r * sin(a[i]) };
}

/* A star polygon {n/k} around (cx, cy): self-intersecting for k > 1. */
static void star(struct raster_point *p, uint32_t n, uint32_t k, double cx, double cy,
		 double r, double phase)
{
	for (uint32_t i = 0; i < n; i++) {
		double a = phase + 2 * PI * (double)(i * k % n) / n;

		p[i] = (struct raster_point){ cx + r * cos(a), cy + r * sin(a) };
	}
}

/* Simple polygons: exact coverage within 1/255 plus the 8-bit rounding. */
static void test_exact_matches_area_oracle(void)
{
	double worst = 0, rms = 0;
	int cases = 0;

	for (int k = 0; k < 300; k++, cases++) {
		struct raster_point p[12];
		uint32_t n = 3 + (uint32_t)(k % 10);

		random_convex(p, n, rnd_in(5, 35), rnd_in(5, 35), rnd_in(0.3, 25));
		struct oracle_error e = exact_error(40, 40, p, &n, 1, RASTER_FILL_NONZERO, false);

		CHECK(e.max <= EXACT_MAX, "case %d: max error %.3f/255 at %d,%d", k, e.max, e.max_x,
		      e.max_y);
		worst = fmax(worst, e.max);
		rms += e.rms;
	}
	printf("#   exact vs area oracle: %d convex polygons, max %.3f/255, mean rms %.4f/255\n",
	       cases, worst, rms / cases);
}

/* Wide shapes are rasterized in bands of rows; edges carry across them. */
static void test_exact_wide_shapes_cross_bands(void)
{
	for (int k = 0; k < 12; k++) {
		struct raster_point p[8];
		uint32_t n = 3 + (uint32_t)(k % 6);

		random_convex(p, n, rnd_in(1500, 2500), rnd_in(15, 25), 1400);
		for (uint32_t i = 0; i < n; i++)
			p[i].y = 20 + (p[i].y - 20) / 60;	/* flatten to ~45 px high */
		struct oracle_error e = exact_error(4000, 40, p, &n, 1, k & 1, false);

		CHECK(e.max <= EXACT_MAX, "case %d: max error %.3f/255 at %d,%d", k, e.max, e.max_x,
		      e.max_y);
	}
}

/* Holes wound the other way, with and without the even-odd rule. */
static void test_exact_holes_both_rules(void)
{
	for (int k = 0; k < 50; k++) {
		double cx = rnd_in(15, 25), cy = rnd_in(15, 25);
		struct raster_point p[8];
		uint32_t counts[2] = { 4, 4 };

		star(p, 4, 1, cx, cy, 14, rnd_in(0, PI));
		random_convex(p + 4, 4, cx, cy, rnd_in(2, 6));
		for (int i = 0; i < 2; i++) {	/* reverse the hole */
			struct raster_point t = p[4 + i];

			p[4 + i] = p[7 - i], p[7 - i] = t;
		}
		for (int r = 0; r < RASTER_FILL_COUNT; r++) {
			struct oracle_error e = exact_error(40, 40, p, counts, 2, r, false);

			CHECK(e.max <= EXACT_MAX, "hole %d rule %d: max %.3f at %d,%d", k, r, e.max,
			      e.max_x, e.max_y);
		}
	}
}

/* Self-intersecting stars and winding +-3, both rules, against dense sampling. */
static void test_exact_rules_on_stars_and_winding_3(void)
{
	struct raster_point p[12];
	uint32_t n = 0;
	double worst = 0;

	for (int k = 0; k < 12; k++) {
		uint32_t cnt = k < 4 ? 5 : k < 8 ? 7 : 12;
		uint32_t step = k < 4 ? 2 : k < 8 ? 3 : 5;

		n = cnt;
		star(p, cnt, step, rnd_in(14, 18), rnd_in(14, 18), rnd_in(8, 14), rnd_in(0, PI));
		for (int r = 0; r < RASTER_FILL_COUNT; r++) {
			struct oracle_error e = exact_error(32, 32, p, &n, 1, r, true);

			CHECK(e.max <= 2.0, "star %u/%u rule %d: max %.3f at %d,%d", cnt, step, r,
			      e.max, e.max_x, e.max_y);
			worst = fmax(worst, e.max);
		}
	}
	for (int sign = -1; sign <= 1; sign += 2) {
		struct raster_point q[12];
		uint32_t three[3] = { 4, 4, 4 };
		struct raster_point sq[4] = { { 4.3, 5.1 }, { 25.6, 7.2 }, { 22.4, 26.9 }, { 6.2, 20.8 } };

		for (int c = 0; c < 3; c++)
			for (int i = 0; i < 4; i++)
				q[c * 4 + i] = sq[sign > 0 ? i : 3 - i];
		for (int r = 0; r < RASTER_FILL_COUNT; r++) {
			struct img im = img_new(32, 32, BLACK);
			struct img one = img_new(32, 32, BLACK);

			fill(&im, q, three, 3, RASTER_AA_EXACT, r, WHITE);
			fill(&one, q, three, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO, WHITE);
			/* winding 3 is inside under both rules: the same as winding 1 */
			int off = max_diff(&im, &one);

			CHECK(off <= 1, "winding %d rule %d: %d/255 away from winding 1", 3 * sign, r,
			      off);
			img_free(&im);
			img_free(&one);
		}
	}
	printf("#   exact vs sampling oracle on stars: max %.3f/255\n", worst);
}

/* Two squares overlapping: winding 2 in the overlap, a hole under even-odd. */
static void test_exact_winding_2_even_odd_hole(void)
{
	struct raster_point p[8] = { { 2.5, 2.5 }, { 20.25, 2.5 }, { 20.25, 20.75 }, { 2.5, 20.75 },
				     { 10.1, 9.9 }, { 29.3, 9.9 }, { 29.3, 28.6 }, { 10.1, 28.6 } };
	uint32_t counts[2] = { 4, 4 };

	for (int r = 0; r < RASTER_FILL_COUNT; r++) {
		struct oracle_error e = exact_error(32, 32, p, counts, 2, r, true);

		CHECK(e.max <= EXACT_MAX, "rule %d: max %.3f at %d,%d", r, e.max, e.max_x, e.max_y);
	}
}

/*
 * Random triangles of either orientation overlapping in every way: several
 * contours' edges meet inside pixels, windings run from -4 to 4.
 */
static void test_exact_overlapping_contours(void)
{
	double worst = 0;

	for (int k = 0; k < 40; k++) {
		struct raster_point p[12];
		uint32_t counts[4] = { 3, 3, 3, 3 };

		for (int i = 0; i < 12; i++)
			p[i] = (struct raster_point){ rnd_in(2, 30), rnd_in(2, 30) };

		struct oracle_error e = exact_error(32, 32, p, counts, 4, k & 1, true);

		CHECK(e.max <= EXACT_MAX + 0.5, "case %d rule %d: max %.3f at %d,%d", k, k & 1, e.max,
		      e.max_x, e.max_y);
		worst = fmax(worst, e.max);
	}
	printf("#   exact vs sampling oracle on overlapping triangles: max %.3f/255\n", worst);
}

/* Pixels set where the oracle says out or unset where it says in. */
static int centre_mismatches(const struct img *im, const struct oracle_mask *m)
{
	int bad = 0;

	for (int y = 0; y < m->h; y++) {
		for (int x = 0; x < m->w; x++) {
			uint8_t c = m->v[y * m->w + x];

			bad += c != ORACLE_AMBIGUOUS && (px(im, x, y) != 0) != (c == ORACLE_IN);
		}
	}
	return bad;
}

/* Fills im by p aliased in white: its pixels that differ from the centre oracle's classes. */
static int aliased_mismatches(struct img *im, const struct raster_point *p, uint32_t n,
			      enum raster_fill_rule rule)
{
	struct oracle_mask *m = oracle_mask_create(im->s.width, im->s.height);
	struct oracle_pt *o = to_oracle(p, n);
	int bad;

	CHECK(fill(im, p, &n, 1, RASTER_AA_NONE, rule, WHITE) == 0, "fill");
	CHECK(oracle_centres(m, o, &n, 1, rule == RASTER_FILL_EVEN_ODD ? ORACLE_EVEN_ODD
									: ORACLE_NONZERO) == 0,
	      "oracle");
	bad = centre_mismatches(im, m);
	free(o);
	oracle_mask_destroy(m);
	return bad;
}

/* Random polygons, both rules: pixel centres against the oracle's classes. */
static void test_aliased_matches_centre_oracle(void)
{
	int bad = 0, checked = 0;

	for (int k = 0; k < 200; k++) {
		struct raster_point p[12];
		uint32_t n = 3 + (uint32_t)(k % 10);
		enum raster_fill_rule rule = k & 1 ? RASTER_FILL_EVEN_ODD : RASTER_FILL_NONZERO;

		for (uint32_t i = 0; i < n; i++)
			p[i] = (struct raster_point){ rnd_in(-4, 36), rnd_in(-4, 36) };
		if (k % 3 == 0)	/* some on the 1/2 px grid: centres exactly on edges */
			for (uint32_t i = 0; i < n; i++)
				p[i] = (struct raster_point){ floor(p[i].x * 2) / 2, floor(p[i].y * 2) / 2 };

		struct img im = img_new(32, 32, 0);

		bad += aliased_mismatches(&im, p, n, rule);
		checked += 32 * 32;
		img_free(&im);
	}
	CHECK(bad == 0, "%d of %d pixels differ from the centre oracle", bad, checked);
}

/*
 * Rectangles as polygons, their sides on the 1/2 px grid (half of them
 * through pixel centres), in both orientations, against the top-left rule
 * written out: pixel (x, y) is set when x0 <= x + 1/2 < x1 and y0 <= y +
 * 1/2 < y1. The centre oracle leaves centres on edges ambiguous; this is
 * where the edge walk's first and last rows show.
 */
static void test_aliased_rectangles_take_the_top_left_rule(void)
{
	int bad = 0;

	for (int k = 0; k < 400; k++) {
		double x0 = floor(rnd_in(-3, 30) * 2) / 2, x1 = x0 + floor(rnd_in(0.5, 12) * 2) / 2;
		double y0 = floor(rnd_in(-3, 30) * 2) / 2, y1 = y0 + floor(rnd_in(0.5, 12) * 2) / 2;
		struct raster_point p[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
		uint32_t n = 4;
		struct img im = img_new(32, 32, 0);

		if (k % 2) { /* the other way round */
			p[1] = (struct raster_point){x0, y1};
			p[3] = (struct raster_point){x1, y0};
		}
		CHECK(fill(&im, p, &n, 1, RASTER_AA_NONE, RASTER_FILL_NONZERO, WHITE) == 0, "fill");
		for (int y = 0; y < 32; y++)
			for (int x = 0; x < 32; x++) {
				bool in = x0 <= x + 0.5 && x + 0.5 < x1 && y0 <= y + 0.5 && y + 0.5 < y1;

				bad += (px(&im, x, y) != 0) != in;
			}
		img_free(&im);
	}
	CHECK(bad == 0, "%d pixels of 400 rectangles differ from the top-left rule", bad);
}

/* Vertex i of the kth attacking polygon on a w x h surface (see below). */
static struct raster_point attack_point(int k, uint32_t i, int w, int h)
{
	double x = rnd_in(-40, w + 40), y = rnd_in(-40, h + 40);

	switch (k % 4) {
	case 1: /* near-horizontal edges: ys within a few 1/256 px of a row's centre */
		y = floor(y) + 0.5 + rnd_in(-0.02, 0.02);
		break;
	case 2: /* slivers: every other vertex far away, huge coordinates */
		if (i % 2)
			x = rnd_in(-1e9, 1e9), y = rnd_in(-1e9, 1e9);
		break;
	case 3: /* on the 1/2 px grid: centres exactly on edges, vertical and shared ys */
		x = floor(x * 2) / 2, y = floor(y * 2) / 2;
		break;
	}
	return (struct raster_point){ x, y };
}

/*
 * Large random polygons (self-intersecting, so edges cross and swap
 * places between rows; long, short and empty spans; near-horizontal,
 * huge and grid-aligned edges; both rules) against the centre oracle, and
 * the same fill in translucent colours (the SRC_OVER span paths, short
 * and long) equal to blend_pixel of the colour exactly on the pixels the
 * opaque fill set, over a varied background, and nowhere else.
 */
static void test_aliased_large_polygons_and_spans(void)
{
	const int w = 256, h = 160;
	const uint32_t colors[] = { 0x80e05020u, 0x01ffffffu, 0xfe102030u };
	int bad = 0, off = 0, checked = 0;

	for (int k = 0; k < 24; k++) {
		struct raster_point p[120];
		uint32_t n = 3 + (uint32_t)(k * 37 % 118);
		enum raster_fill_rule rule = k & 1 ? RASTER_FILL_EVEN_ODD : RASTER_FILL_NONZERO;
		struct img im = img_new(w, h, 0);

		for (uint32_t i = 0; i < n; i++)
			p[i] = attack_point(k, i, w, h);
		bad += aliased_mismatches(&im, p, n, rule);
		checked += w * h;
		for (size_t c = 0; c < sizeof(colors) / sizeof(colors[0]); c++) {
			struct img t = img_new(w, h, 0), bg = img_new(w, h, 0);
			uint32_t s = blend_premultiply(colors[c]);

			for (int y = 0; y < h; y++)
				for (int x = 0; x < w; x++) {
					uint32_t a = (uint32_t)(rnd() * 256);

					t.px[y * t.s.stride + x] = bg.px[y * bg.s.stride + x] =
						blend_mul((uint32_t)(rnd() * 4294967296.0) | 0xff000000u, a);
				}
			CHECK(fill(&t, p, &n, 1, RASTER_AA_NONE, rule, colors[c]) == 0, "fill");
			for (int y = 0; y < h; y++)
				for (int x = 0; x < w; x++) {
					uint32_t want = px(&bg, x, y);

					if (px(&im, x, y))
						blend_pixel(&want, s);
					off += px(&t, x, y) != want;
				}
			img_free(&t);
			img_free(&bg);
		}
		img_free(&im);
	}
	CHECK(bad == 0, "%d of %d pixels differ from the centre oracle", bad, checked);
	CHECK(off == 0, "%d translucent pixels differ from blend_pixel on the opaque fill", off);
}

/*
 * Fans: n points alternating between the left of one row and the right of
 * another a few rows lower, so that every edge passes near one point and
 * the active edges reverse their order there (about n^2 / 2 moves of an
 * insertion sort in one row, past which the row is sorted at once):
 * against the centre oracle, both rules, some points on the 1/2 px grid
 * (equal crossings).
 */
static void test_aliased_fans_reverse_their_edges(void)
{
	const int w = 256, h = 48;
	static struct raster_point p[2048];
	int bad = 0, checked = 0;

	for (int k = 0; k < 12; k++) {
		uint32_t n = 96u << (k % 5);
		enum raster_fill_rule rule = k & 1 ? RASTER_FILL_EVEN_ODD : RASTER_FILL_NONZERO;
		double y0 = rnd_in(2, 20), rows = 1 + k % 4 + rnd();
		struct img im = img_new(w, h, 0);

		n = n > 2048 ? 2048 : n;
		for (uint32_t i = 0; i < n; i++) {
			double a = 2 + (w - 4) * (double)(i / 2) / (n / 2) + rnd_in(0, 0.3);

			if (k % 3 == 0)
				a = floor(a * 2) / 2;
			p[i] = i % 2 ? (struct raster_point){ w - a, y0 + rows }
				     : (struct raster_point){ a, y0 };
		}
		bad += aliased_mismatches(&im, p, n, rule);
		checked += w * h;
		img_free(&im);
	}
	CHECK(bad == 0, "%d of %d pixels differ from the centre oracle", bad, checked);
}

/* Rings through the internal clip step, as the dispatcher sees them. */
static struct rings rings_of(struct img *im, const struct raster_point *p, uint32_t n)
{
	struct rings r;

	CHECK(clip_rings(ctx, p, &n, 1, raster_surface_box(&im->s), false, &r) == 0, "clip");
	return r;
}

/* A random coordinate in 0 .. 40: whole, half, on the border, 7 or any, so that rings degenerate. */
static double tri_coord(void)
{
	double v = rnd_in(0, 40);
	int k = (int)(rnd() * 5);

	return k == 0 ? round(v) : k == 1 ? round(v) + 0.5 : k == 2 ? (rnd() < 0.5 ? 0 : 40)
	       : k == 3 ? 7.0 : v;
}

/*
 * clip_small_inside makes the ring clip_rings_fixed makes of a small
 * contour (3 .. CLIP_SMALL points) inside the box, point for point, in
 * 24.8 and 22.10: collinear, repeated and border points among them (no
 * ring from either for some, fewer points for others).
 */
static void test_small_ring_equals_clip(void)
{
	static const int32_t shifts[2] = { FIX_SHIFT, CELL_SHIFT };
	struct raster_rect box = { 0, 0, 40, 40 };
	int bad = 0, rings = 0, none = 0, fewer = 0;

	for (int k = 0; k < 30000; k++) {
		struct raster_point p[CLIP_SMALL];
		struct fix_point v[CLIP_SMALL];
		uint32_t n = 3 + (uint32_t)(k / 2 % (CLIP_SMALL - 2)), count = 0;
		struct rings a, b;
		int32_t shift = shifts[k & 1];

		for (uint32_t i = 0; i < n; i++)
			p[i] = (struct raster_point){ tri_coord(), tri_coord() };
		if (k % 7 == 0)
			p[n - 1] = p[k % 2];
		if (k % 11 == 0) /* on one line */
			p[2] = (struct raster_point){ 2 * p[1].x - p[0].x, 2 * p[1].y - p[0].y };
		for (uint32_t i = 0; i < n; i++)
			p[i] = (struct raster_point){ fmin(fmax(p[i].x, 0), 40), fmin(fmax(p[i].y, 0), 40) };
		CHECK(clip_rings_fixed(ctx, p, &n, 1, box, true, shift, &a) == 0, "clip");
		bool made = clip_small_inside(p, n, box, shift, v, &count, &b);

		rings += made;
		none += !a.ncontours;
		bad += made != (a.ncontours == 1);
		if (!made || a.ncontours != 1)
			continue;
		fewer += a.counts[0] < n;
		bad += b.ncontours != 1 || b.counts != &count || count != a.counts[0] ||
		       b.npts != a.npts || b.shift != a.shift || b.pts != v ||
		       memcmp(b.pts, a.pts, count * sizeof(*v)) ||
		       memcmp(&b.box, &a.box, sizeof(box)) || memcmp(&b.min, &a.min, sizeof(b.min)) ||
		       memcmp(&b.max, &a.max, sizeof(b.max));
	}
	CHECK(bad == 0, "%d contours made other rings than the clip", bad);
	CHECK(rings > 10000 && none > 500 && fewer > 1000,
	      "%d rings (%d of fewer points), %d without area: not every kind", rings, fewer, none);
}

/* The convex span walk sets exactly the pixels the edge table sets. */
static void test_convex_walk_equals_edge_table(void)
{
	int walked = 0;

	for (int k = 0; k < 400; k++) {
		struct raster_point p[16];
		uint32_t n = 3 + (uint32_t)(k % 13);
		struct img a = img_new(48, 48, 0), b = img_new(48, 48, 0);
		struct paint pa = { .s = &a.s, .color = WHITE, .op = RASTER_BLEND_SRC_OVER, .evenodd = k & 1 };
		struct paint pb = { .s = &b.s, .color = WHITE, .op = RASTER_BLEND_SRC_OVER, .evenodd = k & 1 };

		random_convex(p, n, rnd_in(-10, 58), rnd_in(-10, 58), rnd_in(0.2, 40));
		if (k % 4 == 0)
			for (uint32_t i = 0; i < n; i++)
				p[i] = (struct raster_point){ round(p[i].x) + 0.5, round(p[i].y) };

		struct rings r = rings_of(&a, p, n);

		if (r.ncontours) {
			bool took = fill_convex(&r, &pa);

			walked += took;
			CHECK(fill_aliased(ctx, &r, &pb) == 0, "edge table");
			CHECK(!took || img_same(&a, &b), "case %d: walk and edge table differ", k);
		}
		img_free(&a);
		img_free(&b);
	}
	CHECK(walked > 300, "only %d convex polygons took the walk", walked);

	/* a non-monotone ring is refused and draws nothing */
	struct raster_point w[6] = { { 2, 2 }, { 30, 2 }, { 30, 30 }, { 16, 8 }, { 2, 30 }, { 2, 2.5 } };
	struct img c = img_new(32, 32, 0), z = img_new(32, 32, 0);
	struct paint pc = { .s = &c.s, .color = WHITE, .op = RASTER_BLEND_SRC_OVER };
	struct rings r = rings_of(&c, w, 6);

	CHECK(!fill_convex(&r, &pc), "a W shape took the convex walk");
	CHECK(img_same(&c, &z), "a refused walk drew");
	img_free(&c);
	img_free(&z);
}

/*
 * The first pixel whose centre is at or right of edge t -> u (t.y < u.y)
 * on sample row r, from its definition: the least i with the centre
 * (256 i + 128, 256 r + 128) not left of the edge, a cross product (below
 * 2^50) tested from a guess in doubles onwards, no division.
 */
static int64_t first_right(struct fix_point t, struct fix_point u, int64_t r)
{
	int64_t dx = u.x - t.x, dy = u.y - t.y, cy = 256 * r + 128 - t.y;
	int64_t i = (int64_t)floor((t.x + (double)dx * (double)cy / (double)dy - 128) / 256);

	while ((256 * i + 128 - t.x) * dy < dx * cy)
		i++;
	while ((256 * (i - 1) + 128 - t.x) * dy >= dx * cy)
		i--;
	return i;
}

/* A coordinate in 24.8 of a random size: within a pixel, a few, or up to 2^24. */
static int32_t edge_coord(int32_t base)
{
	static const int32_t reach[5] = { 1, 256, 4096, 1 << 21, 1 << 24 };
	int32_t d = (int32_t)(rnd() * reach[(int)(rnd() * 5)]);

	d = base + (rnd() < 0.5 ? -d : d);
	return d < 0 ? 0 : d > 1 << 24 ? 1 << 24 : d;
}

/*
 * scan_edge_init, _step and _skip against first_right on every sample
 * row of random edges in both directions: within a pixel and up to 2^24
 * long, near-horizontal and vertical ones, either side of the 2^21 where
 * the set-up changes from 32 to 64 bits, and rows before the first.
 */
static void test_scan_edge_follows_definition(void)
{
	int rows = 0;

	for (int k = 0; k < 20000; k++) {
		int32_t bx = (int32_t)rnd_in(0, (1 << 24) - (1 << 21));
		int32_t by = (int32_t)rnd_in(0, (1 << 24) - (1 << 21));
		struct fix_point a = { edge_coord(bx), edge_coord(by) };
		struct fix_point b = { edge_coord(bx), edge_coord(by) };
		struct scan_edge e, s;

		if (k % 5 == 0) /* the threshold: dx or dy just below or at 2^21 */
			b = (struct fix_point){ a.x + (1 << 21) - 1 + (k & 1), a.y + (1 << 21) - (k & 2) };
		bool any = scan_edge_init(&e, a, b);
		struct fix_point t = a.y < b.y ? a : b, u = a.y < b.y ? b : a;
		int64_t r0 = (t.y - 128 + 255) >> 8, r1 = (u.y - 128 + 255) >> 8;

		CHECK(any == (r0 < r1), "edge %d: rows %d", k, (int)(r1 - r0));
		if (!any)
			continue;
		CHECK(e.row == r0 && e.row_end == r1 && e.dir == (a.y < b.y ? 1 : -1), "edge %d rows", k);
		for (int64_t r = r0, n = 0; r < r1 && n < 64; r++, n++, rows++) {
			CHECK(e.x == first_right(t, u, r), "edge %d row %lld: x %d, not %lld", k,
			      (long long)r, e.x, (long long)first_right(t, u, r));
			scan_edge_step(&e);
		}
		int32_t skip = (int32_t)rnd_in(0, (double)(r1 - r0));

		scan_edge_init(&s, a, b);
		scan_edge_skip(&s, skip);
		CHECK(s.x == first_right(t, u, r0 + skip), "edge %d: skip %d", k, skip);
	}
	CHECK(rows > 200000, "only %d rows", rows);
}

/* Adds 1 to hits[] for every pixel the triangle a b c sets, aliased. */
static void count_triangle(int *hits, int w, int h, struct raster_point a,
			   struct raster_point b, struct raster_point c)
{
	struct img im = img_new(w, h, 0);
	struct raster_point t[3] = { a, b, c };

	CHECK(fill1(&im, t, 3, RASTER_AA_NONE) == 0, "fill");
	for (int y = 0; y < h; y++)
		for (int x = 0; x < w; x++)
			hits[y * w + x] += px(&im, x, y) != 0;
	img_free(&im);
}

/* Vertex (i, j) of an n x n mesh of cells from -4: jittered inside, snapped if asked. */
static struct raster_point mesh_vertex(int i, int j, int n, double cell, bool snap)
{
	double x = -4 + i * cell, y = -4 + j * cell;

	if (i > 0 && i < n && j > 0 && j < n) {
		x += rnd_in(-cell / 4, cell / 4);
		y += rnd_in(-cell / 4, cell / 4);
	}
	if (snap)	/* onto the half-pixel grid: vertices on centres and edges */
		x = round(x * 2) / 2, y = round(y * 2) / 2;
	return (struct raster_point){ x, y };
}

/*
 * Top-left rule: a jittered grid mesh reaching past the surface, with
 * vertices often on pixel centres and edges, sets every pixel exactly once.
 */
static void test_mesh_sets_every_pixel_once(void)
{
	enum { N = 7, W = 24 };
	int bad = 0;

	for (int m = 0; m < 12; m++) {
		struct raster_point v[N + 1][N + 1];
		int hits[W * W] = { 0 };
		double cell = (W + 8.0) / N;

		for (int i = 0; i <= N; i++)
			for (int j = 0; j <= N; j++)
				v[i][j] = mesh_vertex(i, j, N, cell, m % 2);
		for (int i = 0; i < N; i++) {
			for (int j = 0; j < N; j++) {
				bool flip = (i + j + m) & 1;

				count_triangle(hits, W, W, v[i][j], v[i + 1][j],
					       flip ? v[i][j + 1] : v[i + 1][j + 1]);
				count_triangle(hits, W, W, flip ? v[i + 1][j] : v[i][j],
					       v[i + 1][j + 1], v[i][j + 1]);
			}
		}
		for (int k = 0; k < W * W; k++)
			bad += hits[k] != 1;
	}
	CHECK(bad == 0, "%d pixels not set exactly once", bad);
}

/* Whether p turns the same way at every vertex. */
static bool convex(const struct raster_point *p, uint32_t n)
{
	int sign = 0;

	for (uint32_t i = 0; i < n; i++) {
		struct raster_point a = p[i], b = p[(i + 1) % n], c = p[(i + 2) % n];
		double cross = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
		int s = (cross > 0) - (cross < 0);

		if (s && sign && s != sign)
			return false;
		sign = s ? s : sign;
	}
	return true;
}

/* A fan of triangles sets exactly the pixels of the polygon it splits. */
static void test_fan_equals_polygon(void)
{
	int bad = 0;

	for (int k = 0; k < 60; k++) {
		enum { W = 32 };
		struct raster_point p[12];
		uint32_t n = 4 + (uint32_t)(k % 8);
		int hits[W * W] = { 0 };
		struct img whole = img_new(W, W, 0);

		random_convex(p, n, rnd_in(8, 24), rnd_in(8, 24), rnd_in(4, 20));
		if (k % 2)
			for (uint32_t i = 0; i < n; i++)
				p[i] = (struct raster_point){ round(p[i].x) + 0.5, round(p[i].y) + 0.5 };
		if (!convex(p, n)) {	/* snapping can dent it; a fan needs it convex */
			img_free(&whole);
			continue;
		}
		fill1(&whole, p, n, RASTER_AA_NONE);
		for (uint32_t i = 1; i + 1 < n; i++)
			count_triangle(hits, W, W, p[0], p[i], p[i + 1]);
		for (int y = 0; y < W; y++)
			for (int x = 0; x < W; x++)
				bad += hits[y * W + x] != (px(&whole, x, y) != 0);
		img_free(&whole);
	}
	CHECK(bad == 0, "%d pixels differ between fans and their polygons", bad);
}

/* Exact AA: two triangles sharing an edge sum to the quad within 1/255. */
static void test_exact_shared_edge_sums_to_one(void)
{
	int worst = 0;

	for (int k = 0; k < 100; k++) {
		enum { W = 32 };
		struct raster_point q[4];

		random_convex(q, 4, rnd_in(10, 22), rnd_in(10, 22), rnd_in(3, 18));

		struct raster_point t0[3] = { q[0], q[1], q[2] }, t1[3] = { q[0], q[2], q[3] };
		struct img a = img_new(W, W, 0), b = img_new(W, W, 0), all = img_new(W, W, 0);

		fill1(&a, t0, 3, RASTER_AA_EXACT);
		fill1(&b, t1, 3, RASTER_AA_EXACT);
		fill1(&all, q, 4, RASTER_AA_EXACT);
		for (int y = 0; y < W; y++) {
			for (int x = 0; x < W; x++) {
				int sum = (int)(px(&a, x, y) >> 24) + (int)(px(&b, x, y) >> 24);
				int d = abs(sum - (int)(px(&all, x, y) >> 24));

				worst = d > worst ? d : worst;
			}
		}
		img_free(&a);
		img_free(&b);
		img_free(&all);
	}
	CHECK(worst <= 1, "coverages of the halves miss the whole by %d/255", worst);
}

/* Every AA mode approximates the exact coverage, grids better as k grows. */
static void test_aa_modes_approach_exact(void)
{
	static const enum raster_aa modes[] = {
		RASTER_AA_GRID2, RASTER_AA_GRID4, RASTER_AA_GRID8, RASTER_AA_GRID16,
		RASTER_AA_JITTER, RASTER_AA_STOCHASTIC, RASTER_AA_ADAPTIVE, RASTER_AA_EXACT,
	};
	/* rms bounds in 1/255: a k x k grid misses by ~1/k along edges */
	static const double rms_max[] = { 16, 8, 4, 2.5, 10, 14, 6, 0.5 };
	double rms[8] = { 0 };
	enum { W = 40, SHAPES = 40 };

	for (int k = 0; k < SHAPES; k++) {
		struct raster_point p[10];
		uint32_t n = 3 + (uint32_t)(k % 7);

		random_convex(p, n, rnd_in(12, 28), rnd_in(12, 28), rnd_in(4, 19));

		struct oracle_image *cov = oracle_cov(W, W, p, &n, 1, RASTER_FILL_NONZERO, false);

		for (int m = 0; m < 8; m++) {
			struct img im = img_new(W, W, BLACK);

			CHECK(fill1(&im, p, n, modes[m]) == 0, "mode %d failed", modes[m]);
			rms[m] += error_of(&im, cov).rms / SHAPES;
			img_free(&im);
		}
		oracle_image_destroy(cov);
	}
	for (int m = 0; m < 8; m++)
		CHECK(rms[m] <= rms_max[m], "mode %d: rms %.3f/255 above %.1f", modes[m], rms[m],
		      rms_max[m]);
	for (int m = 1; m < 4; m++)
		CHECK(rms[m] < rms[m - 1], "grid %d no better than grid %d (%.3f >= %.3f)",
		      2 << m, 1 << m, rms[m], rms[m - 1]);
	CHECK(rms[6] < rms[0], "adaptive no better than its 2x2 coarse grid");
	printf("#   rms/255: grid2 %.2f grid4 %.2f grid8 %.2f grid16 %.2f jitter %.2f "
	       "stochastic %.2f adaptive %.2f exact %.3f\n",
	       rms[0], rms[1], rms[2], rms[3], rms[4], rms[5], rms[6], rms[7]);
}

/* The random modes are reproducible from style->seed and change with it. */
static void test_random_modes_follow_seed(void)
{
	struct raster_point p[5];

	random_convex(p, 5, 16, 16, 13);
	for (int aa = RASTER_AA_JITTER; aa <= RASTER_AA_STOCHASTIC; aa++) {
		struct img a = img_new(32, 32, 0), b = img_new(32, 32, 0), c = img_new(32, 32, 0);
		struct raster_style st = raster_style_default();
		uint32_t n = 5;

		st.aa = aa;
		st.seed = 1;
		raster_fill_polygon(ctx, &a.s, p, &n, 1, &st);
		raster_fill_polygon(ctx, &b.s, p, &n, 1, &st);
		st.seed = 2;
		raster_fill_polygon(ctx, &c.s, p, &n, 1, &st);
		CHECK(img_same(&a, &b), "mode %d: same seed, different pixels", aa);
		CHECK(!img_same(&a, &c), "mode %d: the seed changes nothing", aa);
		img_free(&a);
		img_free(&b);
		img_free(&c);
	}
}

/*
 * raster_fill_polygons equals raster_fill_polygon called on each polygon
 * in turn, the loop the daemon ran: the same pixels, the same error and
 * the polygons drawn before it, in every mode, for batches of convex and
 * concave polygons in, across and outside the surface, with a non-finite
 * point somewhere in some. A NULL drawn changes nothing but the count
 * not being written.
 */
static void test_polygons_equal_one_by_one(void)
{
	int bad = 0, failed = 0;

	for (int k = 0; k < 300; k++) {
		struct raster_point p[40 * 8];
		uint32_t counts[40], n = (uint32_t)(rnd() * 40), total = 0, drawn = 7, one = 0;
		struct raster_style st = raster_style_default();
		struct img a = img_new(48, 48, 0x40201008u), b = img_new(48, 48, 0x40201008u);
		struct img c = img_new(48, 48, 0x40201008u);
		int ea = 0, eb, ec;

		st.aa = (enum raster_aa)(k % RASTER_AA_COUNT);
		st.rule = (enum raster_fill_rule)(k / 2 % 2);
		st.color = k & 4 ? 0x80c0a060u : 0xff3060c0u;
		for (uint32_t i = 0; i < n; i++) {
			counts[i] = 3 + (uint32_t)(rnd() * 6);
			random_convex(p + total, counts[i], rnd_in(-10, 58), rnd_in(-10, 58), rnd_in(0.2, 20));
			if (i % 3 == 2) /* a concave one */
				p[total + 1] = (struct raster_point){ rnd_in(-10, 58), rnd_in(-10, 58) };
			total += counts[i];
		}
		if (n && k % 5 == 0)
			p[(uint32_t)(rnd() * total)].y = NAN;
		eb = raster_fill_polygons(ctx, &b.s, p, counts, n, &st, &drawn);
		ec = raster_fill_polygons(ctx, &c.s, p, counts, n, &st, NULL);
		for (const struct raster_point *q = p; one < n; q += counts[one++]) {
			ea = raster_fill_polygon(ctx, &a.s, q, &counts[one], 1, &st);
			if (ea < 0)
				break;
		}
		failed += eb < 0;
		bad += ea != eb || drawn != one || !img_same(&a, &b);
		bad += ec != eb || !img_same(&c, &b);
		img_free(&a);
		img_free(&b);
		img_free(&c);
	}
	CHECK(bad == 0, "%d batches differ from their polygons one by one", bad);
	CHECK(failed > 20, "only %d batches failed", failed);

	struct raster_style st = raster_style_default();
	struct raster_point t[3] = { { 1, 1 }, { 9, 2 }, { 5, 8 } };
	uint32_t three = 3, drawn = 7;
	struct img im = img_new(12, 12, 0);

	st.blend = RASTER_BLEND_COUNT;
	CHECK(raster_fill_polygons(ctx, &im.s, t, &three, 0, &st, &drawn) == 0 && drawn == 0,
	      "no polygons: the style is not looked at, as by none of raster_fill_polygon");
	CHECK(raster_fill_polygons(ctx, &im.s, t, &three, 1, &st, &drawn) == -EINVAL && drawn == 0,
	      "a bad style refused");
	CHECK(raster_fill_polygons(ctx, &im.s, t, &three, 1, &st, NULL) == -EINVAL,
	      "a bad style refused without a count");
	st = raster_style_default();
	CHECK(raster_fill_polygons(ctx, &im.s, t, NULL, 1, &st, NULL) == -EINVAL,
	      "no counts refused without a count");
	img_free(&im);
}

/*
 * Every style field out of its range and every impossible surface is
 * refused (-EINVAL, nothing drawn) by the fill, field by field, and the
 * edges of the ranges are taken: the definitions in raster.h, one field
 * at a time, against the checks that test them all at once.
 */
static void test_bad_style_and_surface_refused(void)
{
	const double widths[] = { NAN, INFINITY, -INFINITY };
	struct raster_point p[3] = { { 1, 1 }, { 20, 2 }, { 15, 18 } };
	uint32_t n = 3;
	struct img ref = img_new(24, 24, 0x80402010u), im = img_new(24, 24, 0x80402010u);
	struct raster_style ok = raster_style_default();
	int bad = 0;

	for (int f = 0; f < 6; f++) {
		static const unsigned limits[6] = { RASTER_AA_COUNT, RASTER_FILL_COUNT, RASTER_CAP_COUNT,
						    RASTER_JOIN_COUNT, RASTER_METHOD_COUNT,
						    RASTER_BLEND_COUNT };
		const unsigned values[4] = { limits[f], limits[f] + 1, ~0u, limits[f] - 1 };

		for (int v = 0; v < 4; v++) {
			struct raster_style st = ok;
			unsigned *field[6] = { (unsigned *)&st.aa, (unsigned *)&st.rule, (unsigned *)&st.cap,
					       (unsigned *)&st.join, (unsigned *)&st.method,
					       (unsigned *)&st.blend };
			int want = v == 3 ? 0 : -EINVAL;

			*field[f] = values[v];
			st.color = 0; /* an accepted style draws nothing either */
			bad += raster_style_check(&st) != want;
			bad += raster_fill_polygon(ctx, &im.s, p, &n, 1, &st) != want;
		}
	}
	for (int w = 0; w < 3; w++) {
		struct raster_style a = ok, b = ok;

		a.line_width = widths[w];
		b.miter_limit = widths[w];
		bad += raster_style_check(&a) != -EINVAL || raster_style_check(&b) != -EINVAL;
		bad += raster_fill_polygon(ctx, &im.s, p, &n, 1, &a) != -EINVAL;
		bad += raster_fill_polygon(ctx, &im.s, p, &n, 1, &b) != -EINVAL;
	}
	ok.line_width = -1e300, ok.miter_limit = 1e300;
	bad += raster_style_check(&ok) != 0;
	CHECK(bad == 0, "%d style fields judged otherwise than their ranges", bad);

	const struct { int32_t w, h, stride; bool pixels; int want; } surfaces[] = {
		{ 0, 24, 24, true, -EINVAL }, { 24, 0, 24, true, -EINVAL },
		{ -1, 24, 24, true, -EINVAL }, { 24, 24, 23, true, -EINVAL },
		{ RASTER_MAX_DIM + 1, 1, RASTER_MAX_DIM + 1, true, -EINVAL },
		{ 1, RASTER_MAX_DIM + 1, 1, true, -EINVAL }, { 24, 24, 24, false, -EINVAL },
		{ 24, 1, 24, true, 0 }, { 1, 24, 24, true, 0 }, { 12, 12, 24, true, 0 },
	};

	bad = 0;
	ok = raster_style_default();
	for (size_t k = 0; k < sizeof(surfaces) / sizeof(surfaces[0]); k++) {
		struct raster_surface s = im.s;

		s.width = surfaces[k].w, s.height = surfaces[k].h, s.stride = surfaces[k].stride;
		s.pixels = surfaces[k].pixels ? s.pixels : NULL;
		s.clip = raster_rect_of_size(0, 0); /* accepted, nothing drawn */
		bad += raster_surface_check(&s) != surfaces[k].want;
		bad += raster_fill_polygon(ctx, &s, p, &n, 1, &ok) != surfaces[k].want;
	}
	CHECK(bad == 0, "%d surfaces judged otherwise than their bounds", bad);
	CHECK(img_same(&im, &ref), "a refused call drew");
	img_free(&im);
	img_free(&ref);
}

/* NaN or Inf anywhere: -EINVAL for every mode and rule, nothing drawn. */
static void test_non_finite_rejected_untouched(void)
{
	const double bad[] = { NAN, INFINITY, -INFINITY };
	struct raster_point p[7] = { { 1, 1 }, { 20, 2 }, { 15, 18 },
				     { 3, 3 }, { 9, 4 }, { 8, 9 }, { 2, 7 } };
	uint32_t counts[2] = { 3, 4 };
	struct img ref = img_new(24, 24, 0x80402010u);

	for (int b = 0; b < 3; b++) {
		for (int at = 0; at < 14; at++) {
			struct raster_point q[7];

			memcpy(q, p, sizeof(q));
			if (at & 1)
				q[at / 2].y = bad[b];
			else
				q[at / 2].x = bad[b];
			for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
				struct img im = img_new(24, 24, 0x80402010u);

				CHECK(fill(&im, q, counts, 2, aa, aa & 1, WHITE) == -EINVAL,
				      "point %d aa %d accepted", at / 2, aa);
				CHECK(img_same(&im, &ref), "point %d aa %d drew", at / 2, aa);
				img_free(&im);
			}
		}
	}
	struct raster_style st = raster_style_default();

	for (int b = 0; b < 3; b++) {
		CHECK(raster_fill_rect(ctx, &ref.s, bad[b], 1, 2, 2, &st) == -EINVAL, "rect x");
		CHECK(raster_fill_rect(ctx, &ref.s, 1, 1, 2, bad[b], &st) == -EINVAL, "rect h");
	}
	st.aa = RASTER_AA_COUNT;
	CHECK(fill1(&ref, p, 3, RASTER_AA_COUNT) == -EINVAL, "aa out of range");
	CHECK(raster_fill_polygon(ctx, &ref.s, p, NULL, 1, &st) == -EINVAL, "no counts");
	struct img im = img_new(24, 24, 0x80402010u);

	CHECK(img_same(&im, &ref), "a rejected call drew");
	img_free(&im);
	img_free(&ref);
}

/* Vertices far away: the visible part matches the oracle, nothing wraps. */
static void test_huge_coordinates(void)
{
	const double big[] = { 1e7, 1e9, 1e18, FLT_MAX, 0x1p60 + 3 };

	for (int b = 0; b < 5; b++) {
		double B = big[b];
		struct raster_point shapes[][3] = {
			{ { -B, -B }, { B, 5.3 }, { 7.7, B } },
			{ { 12.25, 3.5 }, { B, B * 0.75 }, { -B * 0.5, B } },
			{ { -B, 20.5 }, { B, 9.7 }, { 5.1, -B } },
			{ { 3.3, -B }, { 30.1, -B }, { 16.6, 14.2 } },
			{ { -B, -B }, { B, -B }, { 16.0, 16.0 } },
		};
		for (int k = 0; k < 5; k++) {
			uint32_t n = 3;
			struct oracle_error e = exact_error(32, 32, shapes[k], &n, 1,
							    RASTER_FILL_NONZERO, false);

			CHECK(e.max <= EXACT_MAX, "big %g shape %d: max %.3f at %d,%d", B, k, e.max,
			      e.max_x, e.max_y);
		}
	}
	/* shapes wholly right of or below the surface draw nothing */
	const double off[] = { 65536, 65536.0 * 65536, 0x1p31, 1e18 };

	for (int k = 0; k < 4; k++) {
		struct raster_point t[3] = { { off[k] + 1, 2 }, { off[k] + 20, 3 }, { off[k] + 8, 20 } };
		struct raster_point u[3] = { { 2, off[k] + 1 }, { 20, off[k] + 3 }, { 8, off[k] + 20 } };

		for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
			struct img im = img_new(32, 32, 0), z = img_new(32, 32, 0);

			fill1(&im, t, 3, aa);
			fill1(&im, u, 3, aa);
			CHECK(img_same(&im, &z), "a shape at %g drew with aa %d", off[k], aa);
			img_free(&im);
			img_free(&z);
		}
	}
}

/* A polygon spanning +-1e7 with a small visible piece, every mode. */
static void test_far_polygon_visible_piece(void)
{
	struct raster_point p[5] = { { -1e7, -1e7 }, { 1e7, -1e7 + 13.25 }, { 1e7, 1e7 },
				     { 20.5, 17.75 }, { -1e7, 1e7 } };
	uint32_t n = 5;
	struct oracle_image *cov = oracle_cov(32, 32, p, &n, 1, RASTER_FILL_NONZERO, false);

	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		struct img im = img_new(32, 32, BLACK);

		CHECK(fill1(&im, p, n, aa) == 0, "aa %d", aa);
		struct oracle_error e = error_of(&im, cov);

		CHECK(aa == RASTER_AA_NONE || e.max <= (aa == RASTER_AA_EXACT ? EXACT_MAX : 128),
		      "aa %d: max %.3f", aa, e.max);
		CHECK(e.rms <= (aa == RASTER_AA_EXACT ? 0.5 : 40), "aa %d: rms %.3f", aa, e.rms);
		img_free(&im);
	}
	oracle_image_destroy(cov);
}

/* Sum of the coverage (alpha) of a white-on-transparent image, in px^2. */
static double coverage_sum(const struct img *im)
{
	double sum = 0;

	for (int y = 0; y < im->s.height; y++)
		for (int x = 0; x < im->s.width; x++)
			sum += (px(im, x, y) >> 24) / 255.0;
	return sum;
}

/* Repeated, all-equal and collinear vertices; slivers; a million tiny edges. */
static void test_degenerate_polygons(void)
{
	struct raster_point tri[3] = { { 3.2, 4.1 }, { 27.9, 9.3 }, { 10.4, 29.2 } };
	struct raster_point dup[8] = { tri[0], tri[0], tri[1], tri[1], tri[1], tri[2], tri[0], tri[0] };
	struct raster_point same[4] = { { 5.5, 5.5 }, { 5.5, 5.5 }, { 5.5, 5.5 }, { 5.5, 5.5 } };
	struct raster_point line[4] = { { 1, 1 }, { 9.5, 9.5 }, { 30, 30 }, { 4.25, 4.25 } };
	struct raster_point flat[3] = { { 1, 7 }, { 31, 7 }, { 12, 7 } };

	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		struct img a = img_new(32, 32, 0), b = img_new(32, 32, 0), z = img_new(32, 32, 0);

		fill1(&a, tri, 3, aa);
		fill1(&b, dup, 8, aa);
		CHECK(img_same(&a, &b), "aa %d: repeated vertices change the fill", aa);
		fill1(&z, same, 4, aa);
		fill1(&z, line, 4, aa);
		fill1(&z, flat, 3, aa);
		CHECK(coverage_sum(&z) == 0, "aa %d: a zero-area polygon drew", aa);
		img_free(&a);
		img_free(&b);
		img_free(&z);
	}

	/* a 1e-6 px x 1000 px sliver covers almost nothing, clipped to the surface */
	struct raster_point sliver[4] = { { -480, 10.3 }, { 520, 10.3 }, { 520, 10.300001 },
					  { -480, 10.300001 } };
	uint32_t n = 4;
	struct oracle_error e = exact_error(32, 32, sliver, &n, 1, RASTER_FILL_NONZERO, false);

	CHECK(e.max <= 1.0, "sliver: max %.3f", e.max);

	/* a million vertices on a circle inside one pixel: area pi r^2 */
	uint32_t big = 1000000;
	struct raster_point *c = malloc(sizeof(*c) * big);
	double r = 0.4;

	for (uint32_t i = 0; i < big; i++)
		c[i] = (struct raster_point){ 5.5 + r * cos(2 * PI * i / big),
					      7.5 + r * sin(2 * PI * i / big) };
	for (int aa = RASTER_AA_EXACT; aa <= RASTER_AA_GRID16; aa += 3) {
		struct img im = img_new(12, 12, 0);

		CHECK(fill1(&im, c, big, aa) == 0, "million vertices, aa %d", aa);
		CHECK(fabs(coverage_sum(&im) - PI * r * r) <= 1.5 / 255,
		      "million vertices, aa %d: covered %.4f, want %.4f", aa, coverage_sum(&im),
		      PI * r * r);
		img_free(&im);
	}
	free(c);
}

/* Edges on pixel centres, pixel edges, the clip edge, and one ulp off axis. */
static void test_exact_on_special_positions(void)
{
	const double offs[] = { 0, 0.5, 1.0 / 256, 0.5 + 1.0 / 512 };

	for (int k = 0; k < 4; k++) {
		double o = offs[k];
		struct raster_point sq[4] = { { o, o }, { 32 - o, o }, { 32 - o, 32 - o }, { o, 32 - o } };
		struct raster_point ulp[4] = { { 4 + o, 3 }, { nextafter(4 + o, 9), 29 },
					       { 28, nextafter(29, 0) }, { 28 - o, 3 } };
		uint32_t n = 4;
		struct oracle_error e = exact_error(32, 32, sq, &n, 1, RASTER_FILL_NONZERO, false);

		CHECK(e.max <= 1.0, "square inset %g: max %.3f at %d,%d", o, e.max, e.max_x, e.max_y);
		e = exact_error(32, 32, ulp, &n, 1, RASTER_FILL_NONZERO, false);
		CHECK(e.max <= 1.0, "ulp edges %g: max %.3f at %d,%d", o, e.max, e.max_x, e.max_y);
	}
}

/*
 * Draws p with and without clip r in mode aa: nothing outside r, and inside
 * at most tol away. The cut edges are rounded on their own, so a sample
 * within 1/256 px of an edge may flip, at most one per sub-row of a pixel
 * (adaptive may then refine a pixel or not); exact differs by rounding.
 */
static void check_clip(const struct raster_point *p, uint32_t n, int rule, struct raster_rect r,
		       enum raster_aa aa, int k)
{
	static const int tol[RASTER_AA_COUNT] = { 255, 1, 128, 64, 32, 16, 64, 255, 255 };
	struct img full = img_new(32, 32, BLACK), cl = img_new(32, 32, BLACK);
	bool wider = r.x0 <= 0 && r.y0 <= 0 && r.x1 >= 32 && r.y1 >= 32;
	int worst = 0, outside = 0;

	cl.s.clip = r;
	fill(&full, p, &n, 1, aa, rule, WHITE);
	fill(&cl, p, &n, 1, aa, rule, WHITE);
	for (int y = 0; y < 32; y++) {
		for (int x = 0; x < 32; x++) {
			bool in = x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
			int a = (int)(px(&cl, x, y) & 0xff);
			int d = abs(a - (int)(px(&full, x, y) & 0xff));

			outside += !in && a != 0;
			worst = in && d > worst ? d : worst;
		}
	}
	CHECK(!outside, "case %d aa %d: %d pixels outside the clip drawn", k, aa, outside);
	CHECK(worst <= (wider ? 0 : tol[aa]), "case %d clip %d,%d,%d,%d aa %d: off by %d/255", k,
	      r.x0, r.y0, r.x1, r.y1, aa, worst);
	img_free(&full);
	img_free(&cl);
}

/*
 * A clip leaves outside pixels untouched and draws the same inside. Shapes
 * with every point on or beyond one side of the clip draw nothing without
 * being clipped: ones touching a side from outside, and, against that
 * shortcut, a triangle round the whole clip whose points lie beyond three
 * different sides, which covers most of it. One inside but for its tip
 * past y1 is clipped (x and y told apart: its y stay within the clip's x).
 */
static void test_clipped_equals_unclipped(void)
{
	struct raster_rect clips[] = { { 5, 7, 21, 19 }, { -100, -50, 1000, 1000 }, { 0, 0, 1, 1 },
				       { 30, 0, 32, 32 } };
	const struct raster_point edge[][3] = {
		{ { 5, 2 }, { 5, 30 }, { 1.5, 12 } },		/* on x0, left of it */
		{ { 2, 19 }, { 30, 19 }, { 14.3, 31.7 } },	/* on y1, below it */
		{ { 21, 7 }, { 28, 19 }, { 21, 19 } },		/* on x1, right of it */
		{ { -4, 7 }, { 40, 7 }, { 14, -9 } },		/* on y0, above it */
		{ { -2.5, 4 }, { 30.5, 3.5 }, { 14, 31 } },	/* round the clip */
		{ { 6, 8 }, { 18, 8 }, { 12, 20.5 } },		/* in but for its tip below y1 */
	};

	for (int k = 0; k < 6; k++)
		for (int aa = 0; aa < RASTER_AA_COUNT; aa++)
			check_clip(edge[k], 3, k & 1, clips[0], aa, 100 + k);

	for (int k = 0; k < 40; k++) {
		struct raster_point p[9];
		uint32_t n = 3 + (uint32_t)(k % 7);

		for (uint32_t i = 0; i < n; i++)
			p[i] = (struct raster_point){ rnd_in(-8, 40), rnd_in(-8, 40) };
		for (int c = 0; c < 4; c++)
			for (int aa = 0; aa < RASTER_AA_COUNT; aa++)
				check_clip(p, n, k & 1, clips[c], aa, k);
	}
}

/* SRC_OVER of colour argb with coverage c over premultiplied dst, in doubles. */
static uint32_t over(uint32_t dst, uint32_t argb, double c)
{
	double a = (argb >> 24) / 255.0 * c;
	uint32_t out = 0;

	for (int sh = 0; sh < 32; sh += 8) {
		double s = sh == 24 ? 255.0 : ((argb >> sh) & 0xff);
		double v = s * a + ((dst >> sh) & 0xff) * (1 - a);

		out |= (uint32_t)lround(v) << sh;
	}
	return out;
}

static bool near(uint32_t a, uint32_t b, int tol)
{
	for (int sh = 0; sh < 32; sh += 8)
		if (abs((int)((a >> sh) & 0xff) - (int)((b >> sh) & 0xff)) > tol)
			return false;
	return true;
}

/* Rectangles: whole-pixel ones exactly, others like their polygon. */
static void test_fill_rect(void)
{
	struct raster_style st = raster_style_default();
	struct img im = img_new(20, 20, 0xff204060u);
	uint32_t color = 0x80c08040u;
	int bad = 0;

	st.color = color;
	CHECK(raster_fill_rect(ctx, &im.s, 12, 15, -9, -11, &st) == 0, "negative size");
	for (int y = 0; y < 20; y++)
		for (int x = 0; x < 20; x++)
			bad += !near(px(&im, x, y), x >= 3 && x < 12 && y >= 4 && y < 15
						 ? over(0xff204060u, color, 1) : 0xff204060u, 1);
	CHECK(bad == 0, "%d pixels of a whole-pixel rect are wrong", bad);
	img_free(&im);

	for (int k = 0; k < 50; k++) {
		double x = rnd_in(-5, 30), y = rnd_in(-5, 30), w = rnd_in(-20, 20), h = rnd_in(-20, 20);
		struct raster_point q[4] = { { x, y }, { x + w, y }, { x + w, y + h }, { x, y + h } };

		for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
			struct img a = img_new(32, 32, BLACK), b = img_new(32, 32, BLACK);

			st.aa = aa;
			st.color = WHITE;
			st.seed = 7;
			CHECK(raster_fill_rect(ctx, &a.s, x, y, w, h, &st) == 0, "rect");
			fill1(&b, q, 4, aa);
			if (aa == RASTER_AA_EXACT) {
				struct oracle_error e = { 0 };
				struct oracle_image *cov = oracle_cov(32, 32, q, (uint32_t[]){ 4 }, 1,
								      RASTER_FILL_NONZERO, false);

				e = error_of(&a, cov);
				CHECK(e.max <= EXACT_MAX, "rect %d: max %.3f", k, e.max);
				oracle_image_destroy(cov);
			} else {
				CHECK(img_same(&a, &b), "rect %d aa %d differs from its polygon", k, aa);
			}
			img_free(&a);
			img_free(&b);
		}
	}
	/* huge rects fill the clip */
	struct img h = img_new(16, 16, 0);

	h.s.clip = (struct raster_rect){ 2, 3, 9, 11 };
	st.aa = RASTER_AA_EXACT;
	CHECK(raster_fill_rect(ctx, &h.s, -1e300, -1e308, DBL_MAX, DBL_MAX, &st) == 0, "huge");
	bad = 0;
	for (int y = 0; y < 16; y++)
		for (int x = 0; x < 16; x++)
			bad += px(&h, x, y) != (x >= 2 && x < 9 && y >= 3 && y < 11 ? WHITE : 0);
	CHECK(bad == 0, "huge rect: %d pixels wrong", bad);
	img_free(&h);
}

/* Translucent colours blend SRC_OVER with their coverage. */
static void test_translucent_blend(void)
{
	struct raster_point p[4] = { { 2.3, 3.1 }, { 29.4, 5.2 }, { 25.3, 28.8 }, { 4.6, 22.1 } };
	uint32_t n = 4, bg = 0xff3366ccu;
	const uint32_t colors[] = { 0x80ff8000u, 0x01ffffffu, 0xfe102030u, 0xff00ff00u };
	struct img cov = img_new(32, 32, 0);

	fill1(&cov, p, n, RASTER_AA_EXACT);
	for (int k = 0; k < 4; k++) {
		struct img im = img_new(32, 32, bg);
		int bad = 0;

		fill(&im, p, &n, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO, colors[k]);
		for (int y = 0; y < 32; y++)
			for (int x = 0; x < 32; x++)
				bad += !near(px(&im, x, y),
					     over(bg, colors[k], (px(&cov, x, y) >> 24) / 255.0), 1);
		CHECK(bad == 0, "colour %08x: %d pixels off by more than 1", colors[k], bad);
		img_free(&im);
	}
	struct img z = img_new(32, 32, bg), ref = img_new(32, 32, bg);

	fill(&z, p, &n, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO, 0x00ffffffu);
	CHECK(img_same(&z, &ref), "a transparent colour drew");
	img_free(&z);
	img_free(&ref);
	img_free(&cov);
}

/* Clears: SRC of the premultiplied colour over clip ∩ rect, nothing else. */
static void test_clear(void)
{
	struct img im = img_new(10, 8, 0x11111111u);
	struct raster_rect r = { -3, 2, 6, 100 };
	int bad = 0;

	im.s.clip = (struct raster_rect){ 1, 0, 9, 7 };
	CHECK(raster_clear(&im.s, &r, 0x80ff4000u) == 0, "clear");
	for (int y = 0; y < 8; y++) {
		for (int x = 0; x < im.s.stride; x++) {
			bool in = x >= 1 && x < 6 && y >= 2 && y < 7;

			bad += px(&im, x, y) != (in ? 0x80802000u : 0x11111111u);
		}
	}
	CHECK(bad == 0, "%d pixels wrong after a rect clear", bad);
	CHECK(raster_clear(&im.s, NULL, 0xff0000ffu) == 0, "full clear");
	CHECK(px(&im, 1, 0) == 0xff0000ffu && px(&im, 8, 6) == 0xff0000ffu &&
	      px(&im, 0, 0) == 0x11111111u && px(&im, 9, 7) == 0x11111111u, "clip ignored");
	CHECK(raster_clear(&im.s, &(struct raster_rect){ 5, 5, 2, 9 }, 0) == 0, "empty rect");
	CHECK(px(&im, 3, 6) == 0xff0000ffu, "an empty rect cleared");

	struct img one = img_new(1, 1, 0);

	CHECK(raster_clear(&one.s, NULL, 0xffabcdefu) == 0 && one.px[0] == 0xffabcdefu &&
	      one.px[1] == 0, "1x1 clear");
	one.s.stride = 0;
	CHECK(raster_clear(&one.s, NULL, 0) == -EINVAL, "stride < width accepted");
	img_free(&one);
	img_free(&im);
}

/* The smallest and widest surfaces. */
static void test_surface_extremes(void)
{
	struct raster_point p[3] = { { -5, -5 }, { 20000, 0.5 }, { 0.5, 3 } };
	struct img wide = img_new(RASTER_MAX_DIM, 2, 0), one = img_new(1, 1, 0);

	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		CHECK(fill1(&wide, p, 3, aa) == 0, "widest surface, aa %d", aa);
		CHECK(fill1(&one, p, 3, aa) == 0, "1x1 surface, aa %d", aa);
	}
	CHECK(px(&wide, RASTER_MAX_DIM - 1, 0) != 0 && px(&one, 0, 0) != 0, "nothing drawn");
	CHECK(one.px[1] == 0, "drew right of a 1x1 surface");
	wide.s.width = RASTER_MAX_DIM + 1;
	CHECK(fill1(&wide, p, 3, RASTER_AA_EXACT) == -EINVAL, "too wide accepted");
	img_free(&wide);
	img_free(&one);
}

/*
 * fix_round rounds as lrint does in the default rounding mode: to nearest,
 * ties to even, at 24.8 and 22.10, over the clip box's range (the inline
 * conversion on x86-64 must not differ from the libm call anywhere).
 */
static void test_fix_round_is_lrint(void)
{
	const int32_t shifts[] = { FIX_SHIFT, 10 };
	int bad = 0;

	for (int s = 0; s < 2; s++) {
		double one = (double)(1 << shifts[s]);

		for (int32_t k = -4096; k <= 4096; k++) {
			double tie = (k + 0.5) / one, near = nextafter(tie, k < 0 ? -1e9 : 1e9);

			bad += fix_round(tie, shifts[s]) != (int32_t)lrint(tie * one);
			bad += fix_round(near, shifts[s]) != (int32_t)lrint(near * one);
		}
		for (int i = 0; i < 100000; i++) {
			double v = rnd_in(-RASTER_MAX_DIM, RASTER_MAX_DIM);

			bad += fix_round(v, shifts[s]) != (int32_t)lrint(v * one);
		}
		bad += fix_round(RASTER_MAX_DIM, shifts[s]) != (int32_t)lrint(RASTER_MAX_DIM * one);
		bad += fix_round(-0.0, shifts[s]) != 0;
	}
	CHECK(bad == 0, "%d values rounded otherwise than lrint", bad);
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_exact_matches_area_oracle);
	RUN(test_exact_wide_shapes_cross_bands);
	RUN(test_exact_holes_both_rules);
	RUN(test_exact_rules_on_stars_and_winding_3);
	RUN(test_exact_winding_2_even_odd_hole);
	RUN(test_exact_overlapping_contours);
	RUN(test_aliased_matches_centre_oracle);
	RUN(test_aliased_rectangles_take_the_top_left_rule);
	RUN(test_aliased_large_polygons_and_spans);
	RUN(test_convex_walk_equals_edge_table);
	RUN(test_small_ring_equals_clip);
	RUN(test_scan_edge_follows_definition);
	RUN(test_mesh_sets_every_pixel_once);
	RUN(test_fan_equals_polygon);
	RUN(test_exact_shared_edge_sums_to_one);
	RUN(test_aa_modes_approach_exact);
	RUN(test_random_modes_follow_seed);
	RUN(test_non_finite_rejected_untouched);
	RUN(test_bad_style_and_surface_refused);
	RUN(test_polygons_equal_one_by_one);
	RUN(test_huge_coordinates);
	RUN(test_far_polygon_visible_piece);
	RUN(test_degenerate_polygons);
	RUN(test_exact_on_special_positions);
	RUN(test_clipped_equals_unclipped);
	RUN(test_fill_rect);
	RUN(test_translucent_blend);
	RUN(test_clear);
	RUN(test_surface_extremes);
	RUN(test_fix_round_is_lrint);
	RUN(test_aliased_fans_reverse_their_edges);
	raster_ctx_destroy(ctx);
	return check_done();
}
