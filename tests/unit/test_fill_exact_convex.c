/* SPDX-License-Identifier: MIT */
/*
 * The exact fill of convex rings, each pixel's area in closed form:
 * random convex polygons of every size (inside one pixel, slivers, far
 * beyond the surface, axis-aligned, with near-horizontal edges, 1-px
 * lines' quads) stay within the rounding of the exact area oracle and
 * within 1/255 of the cell sweep (the tessellating method's exact fill,
 * which convex rings no longer take by default); the same ring run
 * backwards or started at another point gives the same pixels; a clip,
 * or rows drawn as two stripes, leaves the pixels inside as drawn whole
 * (within the 1/1024-px snapping of the points the clip makes) and none
 * outside drawn; under every operator the fill's pixels are those
 * raster_draw_coverage gives at its A8 coverage (raster_path_coverage).
 */
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../oracle/oracle.h"
#include "raster.h"

#define RNG_SEED 0x2545f4914f6cdd1dull
#include "../rng.h"

#define PI 3.14159265358979323846
#define WHITE 0xffffffffu
#define BLACK 0xff000000u
/* 8-bit rounding (1/2) plus what snapping to 1/1024 px may add (as test_fill_exact.c). */
#define FINE_MAX 1.0
/* The most points a ring here has. */
#define MAX_POINTS 64

static struct raster_ctx *ctx;


/* A convex ring of n points round (cx, cy): angles sorted round an ellipse rx x ry turned by a. */
static void convex_ring(struct raster_point *p, uint32_t n, double cx, double cy, double rx,
			double ry, double a)
{
	double t[MAX_POINTS];

	for (uint32_t i = 0; i < n; i++)
		t[i] = (i + rnd_in(0.02, 0.98)) * 2 * PI / n;
	for (uint32_t i = 0; i < n; i++) {
		double x = rx * cos(t[i]), y = ry * sin(t[i]);

		p[i] = (struct raster_point){ cx + x * cos(a) - y * sin(a),
					      cy + x * sin(a) + y * cos(a) };
	}
}

/* One of the shapes the tests draw, case k on a w x h surface. */
static uint32_t random_shape(struct raster_point *p, int k, int w, int h)
{
	double cx = rnd_in(0, w), cy = rnd_in(0, h), a = rnd_in(0, 2 * PI);
	uint32_t n = 3 + (uint32_t)rnd_in(0, 10);

	switch (k % 8) {
	case 0: /* inside one pixel or a few */
		convex_ring(p, n, cx, cy, rnd_in(0.02, 0.6), rnd_in(0.02, 0.6), a);
		return n;
	case 1: /* small */
		convex_ring(p, n, cx, cy, rnd_in(0.5, 5), rnd_in(0.5, 5), a);
		return n;
	case 2: /* a sliver: a thin ellipse or a thin triangle */
		convex_ring(p, n, cx, cy, rnd_in(5, 40), rnd_in(0.01, 0.3), a);
		return n;
	case 3: /* large, often crossing the surface's sides */
		convex_ring(p, n + 20, cx, cy, rnd_in(10, w), rnd_in(10, h), a);
		return n + 20;
	case 4: /* an axis-aligned rectangle, on whole pixels or not */
	{
		double x0 = rnd_in(-5, w), y0 = rnd_in(-5, h), x1 = x0 + rnd_in(0.1, 30);
		double y1 = y0 + rnd_in(0.1, 30);

		if (k & 8)
			x0 = floor(x0), y0 = floor(y0), x1 = ceil(x1), y1 = floor(y1) + 0.5;
		p[0] = (struct raster_point){ x0, y0 };
		p[1] = (struct raster_point){ x1, y0 };
		p[2] = (struct raster_point){ x1, y1 };
		p[3] = (struct raster_point){ x0, y1 };
		return 4;
	}
	case 5: /* near-horizontal and near-vertical edges */
		convex_ring(p, 4, cx, cy, rnd_in(5, 40), rnd_in(2, 10), (k & 8 ? PI / 2 : 0) +
			    rnd_in(-0.01, 0.01));
		return 4;
	case 6: /* a 1-px line's quad, as raster_draw_line fills it */
	{
		double len = rnd_in(2, 60), dx = cos(a) / 2, dy = sin(a) / 2;
		double ex = cx + len * cos(a), ey = cy + len * sin(a);

		p[0] = (struct raster_point){ cx - dy, cy + dx };
		p[1] = (struct raster_point){ ex - dy, ey + dx };
		p[2] = (struct raster_point){ ex + dy, ey - dx };
		p[3] = (struct raster_point){ cx + dy, cy - dx };
		return 4;
	}
	default: /* far vertices, clamped onto the surface's sides */
		convex_ring(p, 3, cx, cy, rnd_in(1e5, 1e9), rnd_in(1e5, 1e9), a);
		return 3;
	}
}

static struct raster_surface surface_new(int w, int h, uint32_t fill)
{
	struct raster_surface s = { malloc(sizeof(uint32_t) * (size_t)w * (size_t)h), w, h, w,
				    { 0, 0, w, h }, NULL };

	for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
		s.pixels[i] = fill;
	return s;
}

/* p filled white on black with the method and clip c; the caller frees the pixels. */
static struct raster_surface fill_white(int w, int h, const struct raster_point *p, uint32_t n,
					enum raster_fill_method method, struct raster_rect c)
{
	struct raster_surface s = surface_new(w, h, BLACK);
	struct raster_style st = raster_style_default();

	st.method = method;
	s.clip = c;
	if (n & 1)
		st.rule = RASTER_FILL_EVEN_ODD;	/* both rules agree on a convex ring */
	CHECK(raster_fill_polygon(ctx, &s, p, &n, 1, &st) == 0, "fill");
	return s;
}

/* The most two surfaces' pixels differ in a channel, over the pixels of r. */
static int max_diff(const struct raster_surface *a, const struct raster_surface *b,
		    struct raster_rect r)
{
	int worst = 0;

	for (int y = r.y0; y < r.y1; y++) {
		for (int x = r.x0; x < r.x1; x++) {
			uint32_t u = a->pixels[(size_t)y * a->stride + x];
			uint32_t v = b->pixels[(size_t)y * b->stride + x];

			for (int c = 0; c < 32; c += 8) {
				int d = abs((int)((u >> c) & 0xff) - (int)((v >> c) & 0xff));

				worst = d > worst ? d : worst;
			}
		}
	}
	return worst;
}

/*
 * Random convex rings of every kind: within the rounding of the area
 * oracle, and within 1/255 of the cell sweep.
 */
static void test_convex_within_rounding(void)
{
	const int w = 67, h = 45;
	double worst = 0;
	int worst_sweep = 0;

	for (int k = 0; k < 1600; k++) {
		struct raster_point p[MAX_POINTS];
		uint32_t n = random_shape(p, k, w, h);
		struct raster_rect all = { 0, 0, w, h };
		struct raster_surface s = fill_white(w, h, p, n, RASTER_METHOD_SCANLINE, all);
		struct raster_surface t = fill_white(w, h, p, n, RASTER_METHOD_TESSELLATE, all);
		struct oracle_image *cov = oracle_image_create(w, h);
		struct oracle_pt o[MAX_POINTS];
		struct oracle_error e = { 0 };
		int d = max_diff(&s, &t, all);

		for (uint32_t i = 0; i < n; i++)
			o[i] = (struct oracle_pt){ p[i].x, p[i].y };
		CHECK(oracle_area(cov, o, &n, 1) == 0, "oracle");
		CHECK(oracle_compare(s.pixels, s.stride, cov, WHITE, BLACK, &e) == 0, "compare");
		CHECK(e.max <= FINE_MAX, "case %d (kind %d): max %.3f/255 at %d,%d", k, k % 8,
		      e.max, e.max_x, e.max_y);
		CHECK(d <= 1, "case %d (kind %d): %d/255 from the cell sweep", k, k % 8, d);
		worst = fmax(worst, e.max);
		worst_sweep = d > worst_sweep ? d : worst_sweep;
		oracle_image_destroy(cov);
		free(s.pixels);
		free(t.pixels);
	}
	printf("#   vs area oracle: max %.3f/255; vs the cell sweep: max %d/255\n", worst,
	       worst_sweep);
}

/* Whether every point of p lies on the w x h surface: no clamping changes the ring. */
static bool on_surface(const struct raster_point *p, uint32_t n, int w, int h)
{
	for (uint32_t i = 0; i < n; i++)
		if (p[i].x < 0 || p[i].x > w || p[i].y < 0 || p[i].y > h)
			return false;
	return true;
}

/*
 * The ring backwards, and started at another point: the same pixels, bit
 * for bit, when it lies on the surface; within 1/255 when clamping onto
 * the surface's sides makes other rings of it (the points it adds and
 * removes depend on where the ring starts).
 */
static void test_orientation_and_start_do_not_matter(void)
{
	const int w = 53, h = 41;
	int exact = 0;

	for (int k = 0; k < 400; k++) {
		struct raster_point p[MAX_POINTS], q[MAX_POINTS];
		uint32_t n = random_shape(p, k, w, h), m = (uint32_t)k % n;
		struct raster_rect all = { 0, 0, w, h };
		struct raster_surface a = fill_white(w, h, p, n, RASTER_METHOD_SCANLINE, all);
		int most = on_surface(p, n, w, h) ? 0 : 1;

		exact += !most;
		for (int back = 0; back < 2; back++) {
			for (uint32_t i = 0; i < n; i++)
				q[i] = p[back ? (m + n - i) % n : (m + i) % n];

			struct raster_surface b = fill_white(w, h, q, n, RASTER_METHOD_SCANLINE, all);
			int d = max_diff(&a, &b, all);

			CHECK(d <= most, "case %d (kind %d): %s from point %u differs by %d", k, k % 8,
			      back ? "backwards" : "forwards", m, d);
			free(b.pixels);
		}
		free(a.pixels);
	}
	printf("#   %d of 400 rings on the surface, equal bit for bit\n", exact);
}

/*
 * A random clip, and the rows drawn as two stripes each with its own
 * clip: inside the clip the pixels drawn whole, within 1/255 (the clip's
 * points are snapped to 1/1024 px), outside it none touched; the stripes
 * (whose rings clamping folds along the cut, straightened for the convex
 * fill) within the rounding of the area oracle.
 */
static void test_clipped_and_striped_equal_whole(void)
{
	const int w = 61, h = 47;
	int worst = 0;

	for (int k = 0; k < 600; k++) {
		struct raster_point p[MAX_POINTS];
		uint32_t n = random_shape(p, k, w, h);
		int32_t x0 = (int32_t)rnd_in(0, w - 1), y0 = (int32_t)rnd_in(0, h - 1);
		struct raster_rect all = { 0, 0, w, h };
		struct raster_rect c = { x0, y0, x0 + 1 + (int32_t)rnd_in(0, w - x0),
					 y0 + 1 + (int32_t)rnd_in(0, h - y0) };
		struct raster_surface whole = fill_white(w, h, p, n, RASTER_METHOD_SCANLINE, all);
		struct raster_surface cut = fill_white(w, h, p, n, RASTER_METHOD_SCANLINE, c);
		struct raster_surface none = surface_new(w, h, BLACK);
		int cut_row = 1 + (int)rnd_in(0, h - 1);
		struct raster_surface stripes = fill_white(w, h, p, n, RASTER_METHOD_SCANLINE,
							   (struct raster_rect){ 0, 0, w, cut_row });
		struct raster_style st = raster_style_default();
		struct oracle_image *cov = oracle_image_create(w, h);
		struct oracle_pt o[MAX_POINTS];
		struct oracle_error e = { 0 };
		int d;

		for (uint32_t i = 0; i < n; i++)
			o[i] = (struct oracle_pt){ p[i].x, p[i].y };
		d = max_diff(&whole, &cut, c);
		CHECK(d <= 1, "case %d (kind %d): clipped off by %d", k, k % 8, d);
		/* outside the clip the surface is as it was */
		for (int y = 0; y < h; y++)
			for (int x = 0; x < w; x++)
				if (x >= c.x0 && x < c.x1 && y >= c.y0 && y < c.y1)
					cut.pixels[(size_t)y * w + x] = BLACK;
		CHECK(max_diff(&cut, &none, all) == 0, "case %d (kind %d): drawn outside the clip",
		      k, k % 8);
		stripes.clip = (struct raster_rect){ 0, cut_row, w, h };
		CHECK(raster_fill_polygon(ctx, &stripes, p, &n, 1, &st) == 0, "fill below");
		d = max_diff(&whole, &stripes, all);
		CHECK(d <= 1, "case %d (kind %d) cut at %d: stripes off by %d", k, k % 8, cut_row, d);
		CHECK(oracle_area(cov, o, &n, 1) == 0, "oracle");
		CHECK(oracle_compare(stripes.pixels, stripes.stride, cov, WHITE, BLACK, &e) == 0,
		      "compare");
		CHECK(e.max <= FINE_MAX, "case %d (kind %d) cut at %d: stripes %.3f/255 from the oracle",
		      k, k % 8, cut_row, e.max);
		worst = d > worst ? d : worst;
		oracle_image_destroy(cov);
		free(whole.pixels);
		free(cut.pixels);
		free(none.pixels);
		free(stripes.pixels);
	}
	printf("#   stripes vs whole: max %d/255\n", worst);
}

/*
 * Steep thin quads and slivers along the surface's right side down to its
 * last row, which each row draws in steps of several pixels: within the
 * rounding of the area oracle, and (under ASan, with the surface's
 * pixels allocated to its last one) no step reaches past the clip.
 */
static void test_right_side_stays_inside(void)
{
	const int w = 37, h = 23;
	double worst = 0;

	for (int k = 0; k < 400; k++) {
		/* from an end at the bottom right corner, or above it, up and to the left */
		double len = rnd_in(3, 40), a = PI / 2 - rnd_in(0, 0.9), wd = rnd_in(0.05, 1.2) / 2;
		double dx = cos(a), dy = sin(a);
		double x = rnd_in(w - 4, w + 1) - len * dx, y = rnd_in(h - 6, h + 1) - len * dy;
		struct raster_point p[4] = {
			{ x - wd * dy, y + wd * dx }, { x + len * dx - wd * dy, y + len * dy + wd * dx },
			{ x + len * dx + wd * dy, y + len * dy - wd * dx }, { x + wd * dy, y - wd * dx },
		};
		uint32_t n = 4;
		struct raster_surface s = fill_white(w, h, p, n, RASTER_METHOD_SCANLINE,
						     (struct raster_rect){ 0, 0, w, h });
		struct oracle_image *cov = oracle_image_create(w, h);
		struct oracle_pt o[4];
		struct oracle_error e = { 0 };

		for (uint32_t i = 0; i < n; i++)
			o[i] = (struct oracle_pt){ p[i].x, p[i].y };
		CHECK(oracle_area(cov, o, &n, 1) == 0, "oracle");
		CHECK(oracle_compare(s.pixels, s.stride, cov, WHITE, BLACK, &e) == 0, "compare");
		CHECK(e.max <= FINE_MAX, "case %d: max %.3f/255 at %d,%d", k, e.max, e.max_x, e.max_y);
		worst = fmax(worst, e.max);
		oracle_image_destroy(cov);
		free(s.pixels);
	}
	printf("#   along the right side vs area oracle: max %.3f/255\n", worst);
}

/*
 * The pixels of ring p (n points) filled in colour under op over a random
 * background of a w x h surface that are not those raster_draw_coverage
 * gives at the fill's A8 coverage (raster_path_coverage), reported
 * (the first few) as case k's.
 */
static long off_a8(const struct raster_point *p, uint32_t n, int w, int h, enum raster_blend op,
		   uint32_t colour, int k)
{
	uint8_t ops[MAX_POINTS];
	struct raster_path path = { ops, n, (struct raster_point *)p, n };
	struct raster_mask m = { malloc((size_t)w * h), w, h, w };
	struct raster_affine id = raster_affine_identity();
	struct raster_style st = raster_style_default();
	struct raster_surface a = surface_new(w, h, 0), b = surface_new(w, h, 0);
	long off = 0;

	for (uint32_t i = 0; i < n; i++)
		ops[i] = i ? RASTER_PATH_LINE : RASTER_PATH_MOVE;
	for (size_t i = 0; i < (size_t)w * h; i++) {
		uint32_t al = (uint32_t)rnd_in(0, 256), v = (uint32_t)rnd_in(0, 1 << 24);
		uint32_t px = al << 24;

		for (int c = 0; c < 24; c += 8)
			px |= (((v >> c) & 0xff) * al / 255) << c;
		a.pixels[i] = b.pixels[i] = px;
	}
	st.blend = op;
	st.color = colour;
	CHECK(raster_fill_polygon(ctx, &a, p, &n, 1, &st) == 0, "fill");
	CHECK(raster_path_coverage(ctx, &m, &path, &id, RASTER_FILL_NONZERO) == 0, "a8");
	CHECK(raster_draw_coverage(ctx, &b, &m, 0, 0, &st) == 0, "draw a8");
	for (size_t i = 0; i < (size_t)w * h; i++) {
		bool same = a.pixels[i] == b.pixels[i];

		off += !same;
		CHECK(same || off > 5, "case %d op %d: pixel %zu, %08x, not %08x of its a8 %u", k,
		      op, i, a.pixels[i], b.pixels[i], m.a[i]);
	}
	free(a.pixels);
	free(b.pixels);
	free(m.a);
	return off;
}

/*
 * Every operator, translucent and opaque, over a random background: each
 * pixel of the fill is the pixel raster_draw_coverage gives at the fill's
 * A8 coverage (raster_path_coverage), bit for bit, as raster.h promises:
 * the fill onto pixels under SRC_OVER, under the other operators and to
 * A8 takes the same coverages.
 */
static void test_operators_and_a8_agree(void)
{
	const int w = 48, h = 40;
	const uint32_t colours[2] = { 0x80e05020u, 0xff3060c0u };
	long off = 0, pixels = 0;

	for (int k = 0; k < 240; k++) {
		struct raster_point p[MAX_POINTS];
		uint32_t n = random_shape(p, k, w, h);

		if (k % 8 == 7)
			continue;	/* far points: the path's flattening maps them apart */
		off += off_a8(p, n, w, h, (enum raster_blend)(k % RASTER_BLEND_COUNT),
			      colours[(k / RASTER_BLEND_COUNT) & 1], k);
		pixels += w * h;
	}
	CHECK(off == 0, "%ld of %ld pixels not those of their a8 coverage", off, pixels);
	printf("#   fill vs its a8 coverage: %ld of %ld pixels apart\n", off, pixels);
}

/*
 * Short rows, translucent and opaque, under SRC_OVER and one other
 * operator: steep parallelograms 4 to 24 px wide, whose edges meet a few
 * pixels of each row with 0 to 20 between them, and triangles of 8 to 14
 * px radius (the bench's) take the same coverages as their A8 coverage,
 * bit for bit.
 */
static void test_short_rows_agree(void)
{
	const int w = 40, h = 32;
	const uint32_t colours[2] = { 0x80e05020u, 0xff3060c0u };
	long off = 0, pixels = 0;

	for (int k = 0; k < 400; k++) {
		struct raster_point p[4];
		double x = rnd_in(2, 12), y = rnd_in(1, 4), wide = rnd_in(4, 24);
		double s = rnd_in(-0.3, 0.3) * (h - 8), a = rnd_in(0, 2 * PI);
		uint32_t n = 4;

		if (k & 1) {
			p[0] = (struct raster_point){ x, y };
			p[1] = (struct raster_point){ x + wide, y };
			p[2] = (struct raster_point){ x + wide + s, h - y };
			p[3] = (struct raster_point){ x + s, h - y };
		} else {
			for (uint32_t i = 0; i < 3; i++)
				p[i] = (struct raster_point){
					w / 2.0 + rnd_in(8, 14) * cos(a + i * 2 * PI / 3),
					h / 2.0 + rnd_in(8, 14) * sin(a + i * 2 * PI / 3)
				};
			n = 3;
		}
		enum raster_blend op = k & 2 ? RASTER_BLEND_SRC_OVER
					     : (enum raster_blend)(k % RASTER_BLEND_COUNT);

		off += off_a8(p, n, w, h, op, colours[(k >> 2) & 1], k);
		pixels += w * h;
	}
	CHECK(off == 0, "%ld of %ld pixels not those of their a8 coverage", off, pixels);
	printf("#   short rows vs their a8 coverage: %ld of %ld pixels apart\n", off, pixels);
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_convex_within_rounding);
	RUN(test_orientation_and_start_do_not_matter);
	RUN(test_clipped_and_striped_equal_whole);
	RUN(test_right_side_stays_inside);
	RUN(test_operators_and_a8_agree);
	RUN(test_short_rows_agree);
	raster_ctx_destroy(ctx);
	return check_done();
}
