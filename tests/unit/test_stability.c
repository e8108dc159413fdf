// SPDX-License-Identifier: MIT
/*
 * Numerical stability of the rasterizer's public API, each case checked
 * against the independent oracle (tests/oracle/) or a property: huge and
 * non-finite coordinates, very long lines, wrap-around, degenerate and
 * sliver polygons, a million vertices in one pixel, shared edges, fill
 * rules, coordinates on pixel centres and edges, near-axis edges, line
 * symmetry and clipping, sharp joins and zero-length caps, odd clips.
 *
 * Every surface is surrounded by a guard band of known pixels that no
 * drawing call may touch, so out-of-bounds writes fail even without ASan.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../check.h"
#include "../oracle/oracle.h"
#include "raster.h"

#define PI 3.14159265358979323846
#define WHITE 0xffffffffu
#define GUARD 4
#define GUARD_PX 0x5a5a5a5au
/* Exact AA against the exact oracle: 8-bit rounding plus 1/256-px snapping. */
#define EXACT_MAX 2.0
#define EXACT_RMS 0.75
/* A hang fails the program instead of stalling CI. */
#define ALARM_SECONDS 300

/* RUN of a test that takes the fill method m, named for it. */
#define RUN_METHOD(fn, m) RUN_NAMED(fn(m), m ? #fn " (tessellate)" : #fn)

struct canvas {
	uint32_t *buf;
	struct raster_surface s;
	size_t len;
	enum raster_fill_method method;	/* of every polygon fill on it, strokes and AA lines too */
};

/* Set every surface pixel to transparent black, leaving the guard band. */
static void clear(struct canvas *c)
{
	for (int y = 0; y < c->s.height; y++)
		memset(c->s.pixels + (size_t)y * (size_t)c->s.stride, 0,
		       sizeof(uint32_t) * (size_t)c->s.width);
}

static struct canvas canvas_create(int w, int h, enum raster_fill_method m)
{
	struct canvas c;
	int stride = w + 2 * GUARD;

	c.len = (size_t)stride * (size_t)(h + 2 * GUARD);
	c.buf = malloc(c.len * sizeof(*c.buf));
	for (size_t i = 0; i < c.len; i++)
		c.buf[i] = GUARD_PX;
	c.s = (struct raster_surface){
		.pixels = c.buf + (size_t)GUARD * (size_t)stride + GUARD,
		.width = w,
		.height = h,
		.stride = stride,
		.clip = {0, 0, w, h},
	};
	c.method = m;
	clear(&c);
	return c;
}

static void canvas_destroy(struct canvas *c)
{
	free(c->buf);
}

static uint32_t px(const struct canvas *c, int x, int y)
{
	return c->s.pixels[(size_t)y * (size_t)c->s.stride + (size_t)x];
}

/* Count guard pixels that were written. */
static size_t guard_damage(const struct canvas *c)
{
	size_t bad = 0;

	for (size_t i = 0; i < c->len; i++) {
		size_t off = i - (size_t)(c->s.pixels - c->buf);
		size_t y = off / (size_t)c->s.stride, x = off % (size_t)c->s.stride;
		bool inside = i >= (size_t)(c->s.pixels - c->buf) && y < (size_t)c->s.height &&
			      x < (size_t)c->s.width;
		bad += !inside && c->buf[i] != GUARD_PX;
	}
	return bad;
}

/* Number of surface pixels that are not transparent black. */
static size_t painted(const struct canvas *c)
{
	size_t n = 0;

	for (int y = 0; y < c->s.height; y++) {
		for (int x = 0; x < c->s.width; x++)
			n += px(c, x, y) != 0;
	}
	return n;
}

/* Opaque white, aa, rule and the canvas's fill method. */
static struct raster_style style_of(const struct canvas *c, enum raster_aa aa,
				    enum raster_fill_rule rule)
{
	struct raster_style st = raster_style_default();

	st.color = WHITE;
	st.aa = aa;
	st.rule = rule;
	st.method = c->method;
	return st;
}

static size_t total_points(const uint32_t *counts, uint32_t ncontours)
{
	size_t n = 0;

	for (uint32_t i = 0; i < ncontours; i++)
		n += counts[i];
	return n;
}

static int fill(struct canvas *c, const struct oracle_pt *p, const uint32_t *counts,
		uint32_t ncontours, enum raster_aa aa, enum raster_fill_rule rule)
{
	size_t n = total_points(counts, ncontours);
	struct raster_point *rp = malloc((n ? n : 1) * sizeof(*rp));
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_style st = style_of(c, aa, rule);

	for (size_t i = 0; i < n; i++)
		rp[i] = (struct raster_point){p[i].x, p[i].y};
	int ret = raster_fill_polygon(ctx, &c->s, rp, counts, ncontours, &st);
	raster_ctx_destroy(ctx);
	free(rp);
	return ret;
}

static int line(struct canvas *c, struct oracle_pt a, struct oracle_pt b, enum raster_aa aa)
{
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_style st = style_of(c, aa, RASTER_FILL_NONZERO);

	st.line_width = 0;
	int ret = raster_draw_line(ctx, &c->s, (struct raster_point){a.x, a.y},
				   (struct raster_point){b.x, b.y}, &st);
	raster_ctx_destroy(ctx);
	return ret;
}

static int stroke(struct canvas *c, const struct oracle_pt *p, uint32_t n,
		  const struct raster_style *st)
{
	struct raster_point rp[16];
	struct raster_ctx *ctx = raster_ctx_create();

	for (uint32_t i = 0; i < n; i++)
		rp[i] = (struct raster_point){p[i].x, p[i].y};
	int ret = raster_stroke_polyline(ctx, &c->s, rp, n, false, st);
	raster_ctx_destroy(ctx);
	return ret;
}

/* The surface against exact area coverage of the same polygon. */
static struct oracle_error vs_area(const struct canvas *c, const struct oracle_pt *p,
				   const uint32_t *counts, uint32_t ncontours)
{
	struct oracle_image *img = oracle_image_create(c->s.width, c->s.height);
	struct oracle_error e = {.max = INFINITY};

	if (oracle_area(img, p, counts, ncontours) == 0)
		oracle_compare(c->s.pixels, c->s.stride, img, WHITE, 0, &e);
	oracle_image_destroy(img);
	return e;
}

/* The surface against 1024 x 1024 stratified samples per pixel under rule. */
static struct oracle_error vs_sample(const struct canvas *c, const struct oracle_pt *p,
				     const uint32_t *counts, uint32_t ncontours,
				     enum oracle_rule rule)
{
	struct oracle_image *img = oracle_image_create(c->s.width, c->s.height);
	struct oracle_error e = {.max = INFINITY};

	if (oracle_sample(img, p, counts, ncontours, rule, 1024) == 0)
		oracle_compare(c->s.pixels, c->s.stride, img, WHITE, 0, &e);
	oracle_image_destroy(img);
	return e;
}

/* Pixels where an aliased fill disagrees with the unambiguous centre classes. */
static int vs_centres(const struct canvas *c, const struct oracle_pt *p, const uint32_t *counts,
		      uint32_t ncontours, enum oracle_rule rule)
{
	struct oracle_mask *m = oracle_mask_create(c->s.width, c->s.height);
	int bad = 0;

	if (oracle_centres(m, p, counts, ncontours, rule))
		bad = -1;
	for (int y = 0; y < m->h && bad >= 0; y++) {
		for (int x = 0; x < m->w; x++) {
			uint8_t want = m->v[(size_t)y * (size_t)m->w + (size_t)x];
			uint32_t got = px(c, x, y);
			bad += want == ORACLE_AMBIGUOUS ? got != 0 && got != WHITE
							: got != (want == ORACLE_IN ? WHITE : 0);
		}
	}
	oracle_mask_destroy(m);
	return bad;
}

/* Pixels where a surface of aliased lines differs from the oracle's mask. */
static int vs_lines(const struct canvas *c, const struct oracle_mask *m)
{
	int bad = 0;

	for (int y = 0; y < m->h; y++) {
		for (int x = 0; x < m->w; x++)
			bad += px(c, x, y) !=
			       (m->v[(size_t)y * (size_t)m->w + (size_t)x] ? WHITE : 0);
	}
	return bad;
}

static int vs_line(const struct canvas *c, struct oracle_pt a, struct oracle_pt b)
{
	struct oracle_mask *m = oracle_mask_create(c->s.width, c->s.height);
	int bad = oracle_line(m, a, b) ? -1 : vs_lines(c, m);

	oracle_mask_destroy(m);
	return bad;
}

static double rnd(uint64_t *s)
{
	*s ^= *s >> 12;
	*s ^= *s << 25;
	*s ^= *s >> 27;
	return (double)((*s * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}

/* Orient a contour clockwise on screen (positive shoelace) so pieces add up under nonzero. */
static void orient(struct oracle_pt *p, int n)
{
	double a = 0;

	for (int i = 0; i < n; i++)
		a += p[i].x * p[(i + 1) % n].y - p[(i + 1) % n].x * p[i].y;
	for (int i = 0; a < 0 && i < n / 2; i++) {
		struct oracle_pt t = p[i];
		p[i] = p[n - 1 - i];
		p[n - 1 - i] = t;
	}
}

/* 1. Far vertices: the visible part is right and nothing overflows or hangs. */
static void check_far_polygon(double L, enum raster_fill_method m)
{
	/* the half plane below y = x, and a band 10 .. 40 px high across the surface */
	struct oracle_pt tri[3] = {{-L, -L}, {L, -L}, {L, L}};
	struct oracle_pt band[4] = {{-L, 10.25}, {L, 20.5}, {L, 40}, {-L, 30}};
	uint32_t n3 = 3, n4 = 4;
	struct canvas c = canvas_create(64, 64, m);

	CHECK(fill(&c, tri, &n3, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == 0,
	      "far %g: fill failed", L);
	struct oracle_error e = vs_area(&c, tri, &n3, 1);
	CHECK(e.max <= EXACT_MAX, "far %g triangle: max error %.2f/255 at (%d, %d)", L, e.max,
	      e.max_x, e.max_y);
	clear(&c);
	CHECK(fill(&c, tri, &n3, 1, RASTER_AA_NONE, RASTER_FILL_NONZERO) == 0,
	      "far %g: fill failed", L);
	CHECK(vs_centres(&c, tri, &n3, 1, ORACLE_NONZERO) == 0,
	      "far %g aliased triangle: %d pixels wrong", L,
	      vs_centres(&c, tri, &n3, 1, ORACLE_NONZERO));
	clear(&c);
	CHECK(fill(&c, band, &n4, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == 0,
	      "far %g: fill failed", L);
	e = vs_area(&c, band, &n4, 1);
	CHECK(e.max <= EXACT_MAX, "far %g band: max error %.2f/255 at (%d, %d)", L, e.max, e.max_x,
	      e.max_y);
	CHECK(guard_damage(&c) == 0, "far %g: wrote outside the surface", L);
	canvas_destroy(&c);
}

static void check_far_lines(double L, enum raster_fill_method m)
{
	struct canvas c = canvas_create(64, 64, m);
	const struct oracle_pt a[3][2] = {
		{{-L, -L}, {L, L}},
		{{L, 3.25}, {-L, 3.25}},
		{{20.5, -L}, {20.5, L}},
	};
	/* the same lines cut to [-8, 72]^2, where a 1 px wide rectangle is representable */
	const struct oracle_pt near[3][2] = {
		{{-8, -8}, {72, 72}},
		{{72, 3.25}, {-8, 3.25}},
		{{20.5, -8}, {20.5, 72}},
	};

	for (int k = 0; k < 3; k++) {
		clear(&c);
		CHECK(line(&c, a[k][0], a[k][1], RASTER_AA_NONE) == 0, "far %g line %d failed", L,
		      k);
		CHECK(vs_line(&c, a[k][0], a[k][1]) == 0,
		      "far %g line %d: %d pixels differ from Bresenham", L, k,
		      vs_line(&c, a[k][0], a[k][1]));
		struct oracle_pt r[4];
		uint32_t n = 4;
		oracle_segment_rect(r, near[k][0], near[k][1], 0.5);
		clear(&c);
		CHECK(line(&c, a[k][0], a[k][1], RASTER_AA_EXACT) == 0, "far %g AA line %d failed",
		      L, k);
		struct oracle_error e = vs_area(&c, r, &n, 1);
		CHECK(e.max <= EXACT_MAX, "far %g AA line %d: max error %.2f/255 at (%d, %d)", L, k,
		      e.max, e.max_x, e.max_y);
	}
	CHECK(guard_damage(&c) == 0, "far %g: wrote outside the surface", L);
	canvas_destroy(&c);
}

/*
 * Every sampling mode draws a band given by far vertices exactly as the
 * same band given by near ones: its edges rise 10 px over 2 L, so within
 * the surface they are the rows y = 15.375 and y = 35 to within 1e-7 px.
 */
static void check_far_modes(double L, enum raster_fill_method m)
{
	struct oracle_pt far[4] = {{-L, 10.25}, {L, 20.5}, {L, 40}, {-L, 30}};
	struct oracle_pt near[4] = {{-1, 15.375}, {65, 15.375}, {65, 35}, {-1, 35}};
	uint32_t n = 4;
	struct canvas a = canvas_create(64, 64, m), b = canvas_create(64, 64, m);

	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		int differ = 0;
		clear(&a);
		clear(&b);
		CHECK(fill(&a, far, &n, 1, aa, RASTER_FILL_NONZERO) == 0, "fill failed");
		fill(&b, near, &n, 1, aa, RASTER_FILL_NONZERO);
		for (int i = 0; i < 64 * 64; i++)
			differ += abs((int)(px(&a, i % 64, i / 64) >> 24) -
				      (int)(px(&b, i % 64, i / 64) >> 24)) > 1;
		CHECK(differ == 0, "far %g, aa %d: %d pixels differ from the near band", L, aa,
		      differ);
	}
	CHECK(guard_damage(&a) == 0, "far %g: wrote outside the surface", L);
	canvas_destroy(&a);
	canvas_destroy(&b);
}

/*
 * The rectangle [-L, L] x [10.25, 30.25], and a 4 px wide stroke from
 * (-L, 10) to (L, 20), which is the band 13 .. 17 where visible.
 */
static void check_far_stroke(double L, enum raster_fill_method m)
{
	struct canvas c = canvas_create(64, 32, m);
	struct oracle_pt p[2] = {{-L, 10}, {L, 20}};
	struct oracle_pt band[4] = {{-L, 8}, {L, 18}, {L, 22}, {-L, 12}};
	uint32_t n = 4;
	struct raster_style st = style_of(&c, RASTER_AA_EXACT, RASTER_FILL_NONZERO);

	struct oracle_pt rect[4] = {{-L, 10.25}, {L, 10.25}, {L, 30.25}, {-L, 30.25}};
	struct raster_ctx *ctx = raster_ctx_create();

	CHECK(raster_fill_rect(ctx, &c.s, -L, 10.25, 2 * L, 20, &st) == 0, "far %g: rect failed",
	      L);
	struct oracle_error e = vs_area(&c, rect, &n, 1);
	CHECK(e.max <= EXACT_MAX, "far %g rect: max error %.2f/255 at (%d, %d)", L, e.max, e.max_x,
	      e.max_y);
	raster_ctx_destroy(ctx);
	clear(&c);
	st.line_width = 4;
	CHECK(stroke(&c, p, 2, &st) == 0, "far %g: stroke failed", L);
	e = vs_area(&c, band, &n, 1);
	CHECK(e.max <= EXACT_MAX, "far %g stroke: max error %.2f/255 at (%d, %d)", L, e.max,
	      e.max_x, e.max_y);
	CHECK(guard_damage(&c) == 0, "far %g: wrote outside the surface", L);
	canvas_destroy(&c);
}

static void test_far_vertices_draw_the_visible_part_exactly(enum raster_fill_method m)
{
	const double fars[] = {1e9, 1e18, FLT_MAX};

	for (int k = 0; k < 3; k++) {
		check_far_polygon(fars[k], m);
		check_far_lines(fars[k], m);
		check_far_modes(fars[k], m);
		check_far_stroke(fars[k], m);
	}
}

/* 2. NaN or Inf anywhere: -EINVAL and not one pixel changes. */
static void check_rejected(double bad, int which, enum raster_fill_method m)
{
	struct canvas c = canvas_create(16, 16, m);
	struct oracle_pt p[4] = {{1, 1}, {14, 2}, {13, 14}, {2, 12}};
	uint32_t n = 4;
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_style st = style_of(&c, RASTER_AA_EXACT, RASTER_FILL_NONZERO);

	if (which & 1)
		p[which / 2].y = bad;
	else
		p[which / 2].x = bad;
	for (int aa = 0; aa < RASTER_AA_COUNT; aa++)
		CHECK(fill(&c, p, &n, 1, aa, RASTER_FILL_EVEN_ODD) == -EINVAL,
		      "fill aa %d accepted %g", aa, bad);
	struct oracle_pt a = p[which / 2], b = p[(which / 2 + 1) % 4];
	CHECK(line(&c, a, b, RASTER_AA_NONE) == -EINVAL, "aliased line accepted %g", bad);
	CHECK(line(&c, b, a, RASTER_AA_EXACT) == -EINVAL, "AA line accepted %g", bad);
	st.line_width = 3;
	CHECK(stroke(&c, p, 4, &st) == -EINVAL, "stroke accepted %g", bad);
	CHECK(raster_fill_rect(ctx, &c.s, p[which / 2].x, p[which / 2].y, 5, 5, &st) == -EINVAL,
	      "rect accepted %g", bad);
	CHECK(raster_fill_rect(ctx, &c.s, 2, 2, p[which / 2].x, p[which / 2].y, &st) == -EINVAL,
	      "rect size accepted %g", bad);
	CHECK(painted(&c) == 0 && guard_damage(&c) == 0, "a rejected call drew %zu pixels",
	      painted(&c));
	raster_ctx_destroy(ctx);
	canvas_destroy(&c);
}

/* Also in a contour too short to draw, and in the style's widths and limits. */
static void check_rejected_elsewhere(double bad, enum raster_fill_method m)
{
	struct canvas c = canvas_create(16, 16, m);
	struct oracle_pt p[5] = {{1, 1}, {14, 2}, {13, 14}, {bad, 3}, {4, 4}};
	uint32_t counts[2] = {3, 2};
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_point a = {1, 1}, b = {14, 2}, q[3] = {{1, 1}, {14, 2}, {13, 14}};
	struct raster_style st = style_of(&c, RASTER_AA_EXACT, RASTER_FILL_NONZERO);

	CHECK(fill(&c, p, counts, 2, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == -EINVAL,
	      "%g in a two-point contour was accepted", bad);
	st.line_width = bad;
	CHECK(raster_draw_line(ctx, &c.s, a, b, &st) == -EINVAL, "line width %g accepted", bad);
	st.line_width = 3;
	st.miter_limit = bad;
	CHECK(raster_stroke_polyline(ctx, &c.s, q, 3, false, &st) == -EINVAL,
	      "miter limit %g accepted", bad);
	CHECK(painted(&c) == 0 && guard_damage(&c) == 0, "a rejected call drew %zu pixels",
	      painted(&c));
	raster_ctx_destroy(ctx);
	canvas_destroy(&c);
}

static void test_nan_or_inf_vertex_is_rejected_and_draws_nothing(enum raster_fill_method m)
{
	const double bad[3] = {NAN, INFINITY, -INFINITY};

	for (int k = 0; k < 3; k++) {
		for (int which = 0; which < 8; which++)
			check_rejected(bad[k], which, m);
		check_rejected_elsewhere(bad[k], m);
	}
}

/* 3. Very long lines: the visible pixels are exactly the oracle's. */
static void test_long_lines_match_exact_bresenham(void)
{
	const double lens[] = {16384, 20000, 16777216, 3e7, 1e12};
	struct canvas c = canvas_create(256, 256, RASTER_METHOD_SCANLINE);
	uint64_t seed = 0x5eed;
	int bad_lines = 0, worst = 0;

	for (int k = 0; k < 200; k++) {
		double L = lens[k % 5], t = rnd(&seed) * 2 * PI;
		struct oracle_pt m = {rnd(&seed) * 256, rnd(&seed) * 256};
		double dx = cos(t), dy = sin(t), s = L / fmax(fabs(dx), fabs(dy));
		struct oracle_pt a = {m.x - dx * s * rnd(&seed), m.y - dy * s * rnd(&seed)};
		struct oracle_pt b = {a.x + dx * s, a.y + dy * s};
		clear(&c);
		CHECK(line(&c, a, b, RASTER_AA_NONE) == 0, "line failed");
		int bad = vs_line(&c, a, b);
		bad_lines += bad != 0;
		worst = bad > worst ? bad : worst;
	}
	CHECK(bad_lines == 0, "%d of 200 long lines differ from Bresenham (worst: %d pixels)",
	      bad_lines, worst);
	CHECK(guard_damage(&c) == 0, "wrote outside the surface");
	canvas_destroy(&c);
}

/* 4. Nothing wraps: shapes at 65536 and 2^32 stay there; tiny and widest surfaces. */
static void test_shapes_far_right_do_not_wrap_around(enum raster_fill_method m)
{
	const double xs[] = {65536, 65536 + 2, 4294967296.0, 4294967296.0 + 3, 1099511627776.0};
	struct canvas c = canvas_create(64, 64, m);
	struct raster_ctx *ctx = raster_ctx_create();

	for (int k = 0; k < 5; k++) {
		double x = xs[k];
		struct oracle_pt p[3] = {{x + 1, 1}, {x + 40, 5}, {x + 10, 50}};
		uint32_t n = 3;
		struct raster_style st = style_of(&c, RASTER_AA_EXACT, RASTER_FILL_NONZERO);
		for (int aa = 0; aa < RASTER_AA_COUNT; aa++)
			CHECK(fill(&c, p, &n, 1, aa, RASTER_FILL_NONZERO) == 0, "fill failed");
		CHECK(line(&c, p[0], p[2], RASTER_AA_NONE) == 0, "line failed");
		CHECK(line(&c, p[0], p[1], RASTER_AA_EXACT) == 0, "line failed");
		CHECK(raster_fill_rect(ctx, &c.s, x, 2, 30, 30, &st) == 0, "rect failed");
		st.line_width = 5;
		CHECK(stroke(&c, p, 3, &st) == 0, "stroke failed");
		CHECK(painted(&c) == 0, "a shape at x = %.0f drew %zu pixels on a 64 px surface", x,
		      painted(&c));
	}
	CHECK(guard_damage(&c) == 0, "wrote outside the surface");
	raster_ctx_destroy(ctx);
	canvas_destroy(&c);
}

static void test_one_pixel_and_widest_surfaces_are_exact(enum raster_fill_method m)
{
	struct oracle_pt half[3] = {{-1, -1}, {2, -1}, {2, 2}};
	struct oracle_pt wedge[3] = {{0.3, 0.2}, {16383.9, 0.9}, {0.1, 3.7}};
	uint32_t n = 3;
	struct canvas one = canvas_create(1, 1, m), wide = canvas_create(RASTER_MAX_DIM, 4, m);
	struct canvas over = canvas_create(RASTER_MAX_DIM + 1, 1, m);

	CHECK(fill(&one, half, &n, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == 0, "fill failed");
	struct oracle_error e = vs_area(&one, half, &n, 1);
	CHECK(e.max <= EXACT_MAX, "1x1: error %.2f/255", e.max);
	CHECK(fill(&wide, wedge, &n, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == 0, "fill failed");
	e = vs_area(&wide, wedge, &n, 1);
	CHECK(e.max <= EXACT_MAX, "16384 wide: max error %.2f/255 at (%d, %d)", e.max, e.max_x,
	      e.max_y);
	clear(&wide);
	CHECK(line(&wide, wedge[0], wedge[1], RASTER_AA_NONE) == 0, "line failed");
	CHECK(vs_line(&wide, wedge[0], wedge[1]) == 0, "16384 wide: line differs from Bresenham");
	CHECK(raster_surface_check(&over.s) == -EINVAL,
	      "a surface wider than RASTER_MAX_DIM passed");
	CHECK(fill(&over, wedge, &n, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == -EINVAL,
	      "fill on a too-wide surface was accepted");
	CHECK(guard_damage(&one) == 0 && guard_damage(&wide) == 0 && painted(&over) == 0,
	      "wrote outside the surface");
	canvas_destroy(&one);
	canvas_destroy(&wide);
	canvas_destroy(&over);
}

/* 5. Degenerate polygons draw nothing (zero area), or exactly their area. */
static void test_zero_area_polygons_draw_nothing(enum raster_fill_method m)
{
	const struct oracle_pt shapes[4][4] = {
		{{2, 5}, {20, 5}, {9.3, 5}, {30, 5}},		  /* horizontal only */
		{{7.3, 7.7}, {7.3, 7.7}, {7.3, 7.7}, {7.3, 7.7}}, /* all equal */
		{{1, 1}, {10.5, 20}, {30, 59}, {5.75, 10.5}},	  /* collinear */
		{{12.5, 3}, {12.5, 40}, {12.5, 3}, {12.5, 9}},	  /* vertical only */
	};
	uint32_t n = 4;
	struct canvas c = canvas_create(32, 64, m);

	for (int k = 0; k < 4; k++) {
		for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
			CHECK(fill(&c, shapes[k], &n, 1, aa, RASTER_FILL_NONZERO) == 0,
			      "fill failed");
			CHECK(fill(&c, shapes[k], &n, 1, aa, RASTER_FILL_EVEN_ODD) == 0,
			      "fill failed");
		}
		CHECK(painted(&c) == 0, "zero-area shape %d drew %zu pixels", k, painted(&c));
	}
	CHECK(guard_damage(&c) == 0, "wrote outside the surface");
	canvas_destroy(&c);
}

static void test_repeated_vertices_and_zero_length_edges_change_nothing(enum raster_fill_method m)
{
	struct oracle_pt rep[9] = {{3.2, 2.1},	 {3.2, 2.1}, {28.7, 6.4}, {28.7, 6.4}, {28.7, 6.4},
				   {17.1, 29.3}, {3.2, 2.1}, {3.2, 2.1},  {3.2, 2.1}};
	struct oracle_pt tri[3] = {{3.2, 2.1}, {28.7, 6.4}, {17.1, 29.3}};
	uint32_t n9 = 9, n3 = 3;
	struct canvas c = canvas_create(32, 32, m);

	CHECK(fill(&c, rep, &n9, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == 0, "fill failed");
	struct oracle_error e = vs_area(&c, tri, &n3, 1);
	CHECK(e.max <= EXACT_MAX, "repeated vertices: max error %.2f/255 at (%d, %d)", e.max,
	      e.max_x, e.max_y);
	clear(&c);
	CHECK(fill(&c, rep, &n9, 1, RASTER_AA_NONE, RASTER_FILL_EVEN_ODD) == 0, "fill failed");
	CHECK(vs_centres(&c, tri, &n3, 1, ORACLE_EVEN_ODD) == 0,
	      "repeated vertices aliased: %d pixels wrong",
	      vs_centres(&c, tri, &n3, 1, ORACLE_EVEN_ODD));
	canvas_destroy(&c);
}

/* 6. A sliver 1e-6 px wide and 1000 px long: coverage ~ its area, no spikes. */
static void test_micro_sliver_coverage_is_its_area(enum raster_fill_method m)
{
	const double w = 1e-6;
	const struct oracle_pt slivers[3][4] = {
		{{10, 10}, {1010, 13.5}, {1010, 13.5 + w}, {10, 10 + w}},
		{{500.25, 2}, {500.25 + w, 2}, {500.25 + w, 30}, {500.25, 30}},
		{{3, 1}, {1003, 30}, {1003 + w, 30}, {3 + w, 1}},
	};
	uint32_t n = 4;
	struct canvas c = canvas_create(1024, 32, m);

	for (int k = 0; k < 3; k++) {
		clear(&c);
		CHECK(fill(&c, slivers[k], &n, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == 0,
		      "fill failed");
		struct oracle_error e = vs_area(&c, slivers[k], &n, 1);
		CHECK(e.max <= EXACT_MAX, "sliver %d: spike of %.2f/255 at (%d, %d)", k, e.max,
		      e.max_x, e.max_y);
		clear(&c);
		CHECK(fill(&c, slivers[k], &n, 1, RASTER_AA_NONE, RASTER_FILL_NONZERO) == 0,
		      "fill failed");
		CHECK(vs_centres(&c, slivers[k], &n, 1, ORACLE_NONZERO) == 0,
		      "aliased sliver %d: %d pixels wrong", k,
		      vs_centres(&c, slivers[k], &n, 1, ORACLE_NONZERO));
	}
	canvas_destroy(&c);
}

/* 7. A million vertices inside one pixel: the right coverage, and quickly. */
static void test_million_vertices_in_one_pixel(enum raster_fill_method m)
{
	const uint32_t n = 1000000;
	struct oracle_pt *p = malloc(sizeof(*p) * n);
	struct canvas c = canvas_create(5, 5, m);

	/* a simple star: radii alternate 0.45 and 0.1 around (2.5, 2.5) */
	for (uint32_t i = 0; i < n; i++) {
		double a = 2 * PI * i / n, r = i % 2 ? 0.1 : 0.45;
		p[i] = (struct oracle_pt){2.5 + r * cos(a), 2.5 + r * sin(a)};
	}
	alarm(60);
	CHECK(fill(&c, p, &n, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == 0, "fill failed");
	struct oracle_error e = vs_area(&c, p, &n, 1);
	CHECK(e.max <= EXACT_MAX, "max error %.2f/255 at (%d, %d)", e.max, e.max_x, e.max_y);
	clear(&c);
	CHECK(fill(&c, p, &n, 1, RASTER_AA_NONE, RASTER_FILL_EVEN_ODD) == 0, "fill failed");
	CHECK(vs_centres(&c, p, &n, 1, ORACLE_EVEN_ODD) == 0, "aliased: %d pixels wrong",
	      vs_centres(&c, p, &n, 1, ORACLE_EVEN_ODD));
	alarm(ALARM_SECONDS);
	canvas_destroy(&c);
	free(p);
}

/* 8. Two triangles sharing an edge: aliased, every pixel once; exact, sums to 1. */
static void test_shared_edge_is_covered_exactly_once(enum raster_fill_method m)
{
	const struct oracle_pt a[3] = {{1.3, 1.7}, {40.2, 5.1}, {20.7, 58.9}};
	const struct oracle_pt b[3] = {{40.2, 5.1}, {62.4, 50.3}, {20.7, 58.9}};
	const struct oracle_pt quad[4] = {{1.3, 1.7}, {40.2, 5.1}, {62.4, 50.3}, {20.7, 58.9}};
	uint32_t n3 = 3, n4 = 4;
	struct canvas c = canvas_create(64, 64, m), d = canvas_create(64, 64, m);
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_style half = style_of(&c, RASTER_AA_NONE, RASTER_FILL_NONZERO);
	struct raster_point ra[3], rb[3];
	int twice = 0;

	for (int i = 0; i < 3; i++) {
		ra[i] = (struct raster_point){a[i].x, a[i].y};
		rb[i] = (struct raster_point){b[i].x, b[i].y};
	}
	half.color = 0x80ffffffu; /* a pixel drawn twice would reach alpha 0xc0 */
	raster_fill_polygon(ctx, &c.s, ra, &n3, 1, &half);
	raster_fill_polygon(ctx, &c.s, rb, &n3, 1, &half);
	for (int i = 0; i < 64 * 64; i++)
		twice += (px(&c, i % 64, i / 64) >> 24) > 0x80;
	CHECK(twice == 0, "%d pixels were drawn by both triangles", twice);
	CHECK(fill(&d, quad, &n4, 1, RASTER_AA_NONE, RASTER_FILL_NONZERO) == 0, "fill failed");
	int differ = 0;
	for (int i = 0; i < 64 * 64; i++)
		differ += (px(&c, i % 64, i / 64) != 0) != (px(&d, i % 64, i / 64) != 0);
	CHECK(differ == 0, "the two triangles and their union differ in %d pixels (gaps)", differ);
	raster_ctx_destroy(ctx);
	canvas_destroy(&c);
	canvas_destroy(&d);
}

static void test_shared_edge_exact_coverages_sum_to_one(enum raster_fill_method m)
{
	const struct oracle_pt a[3] = {{1.3, 1.7}, {40.2, 5.1}, {20.7, 58.9}};
	const struct oracle_pt b[3] = {{40.2, 5.1}, {62.4, 50.3}, {20.7, 58.9}};
	const struct oracle_pt quad[4] = {{1.3, 1.7}, {40.2, 5.1}, {62.4, 50.3}, {20.7, 58.9}};
	uint32_t n3 = 3, n4 = 4;
	struct canvas c = canvas_create(64, 64, m), d = canvas_create(64, 64, m);
	struct oracle_image *img = oracle_image_create(64, 64);
	double worst = 0;

	fill(&c, a, &n3, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO);
	fill(&d, b, &n3, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO);
	oracle_area(img, quad, &n4, 1);
	for (int i = 0; i < 64 * 64; i++) {
		double sum = (px(&c, i % 64, i / 64) >> 24) + (px(&d, i % 64, i / 64) >> 24);
		worst = fmax(worst, fabs(sum - 255 * img->cov[i]));
	}
	CHECK(worst <= EXACT_MAX, "the two coverages miss their union's by %.2f/255", worst);
	oracle_image_destroy(img);
	canvas_destroy(&c);
	canvas_destroy(&d);
}

/* 9. Fill rules: an even-odd star, and stacked contours with winding up to +-3. */
static void check_rules(const struct oracle_pt *p, const uint32_t *counts, uint32_t nc,
			enum raster_aa aa, const char *what, enum raster_fill_method m)
{
	struct canvas c = canvas_create(32, 32, m);
	const enum raster_fill_rule rr[2] = {RASTER_FILL_NONZERO, RASTER_FILL_EVEN_ODD};
	const enum oracle_rule orr[2] = {ORACLE_NONZERO, ORACLE_EVEN_ODD};

	for (int k = 0; k < 2; k++) {
		clear(&c);
		CHECK(fill(&c, p, counts, nc, aa, rr[k]) == 0, "fill failed");
		if (aa == RASTER_AA_NONE) {
			int bad = vs_centres(&c, p, counts, nc, orr[k]);
			CHECK(bad == 0, "%s, %s: %d pixels wrong", what, k ? "even-odd" : "nonzero",
			      bad);
			continue;
		}
		struct oracle_error e = vs_sample(&c, p, counts, nc, orr[k]);
		CHECK(e.max <= EXACT_MAX + 0.5, "%s, %s: max error %.2f/255 at (%d, %d)", what,
		      k ? "even-odd" : "nonzero", e.max, e.max_x, e.max_y);
	}
	canvas_destroy(&c);
}

/* A pentagram, then three squares offset along the diagonal in three windings. */
static void check_rule_shapes(enum raster_aa aa, enum raster_fill_method m)
{
	struct oracle_pt star[5], sq[12];
	uint32_t n5 = 5, n4[3] = {4, 4, 4};

	for (int i = 0; i < 5; i++) {
		double a = (-90 + 144 * i) * PI / 180;
		star[i] = (struct oracle_pt){16.3 + 14 * cos(a), 16.1 + 14 * sin(a)};
	}
	check_rules(star, &n5, 1, aa, "pentagram", m);
	for (int k = 0; k < 3; k++) {
		double o = 3.3 * k;
		struct oracle_pt s[4] = {{2.2 + o, 2.7 + o},
					 {22.6 + o, 2.7 + o},
					 {22.6 + o, 21.4 + o},
					 {2.2 + o, 21.4 + o}};
		memcpy(sq + 4 * k, s, sizeof(s));
	}
	check_rules(sq, n4, 3, aa, "three squares wound alike (winding 3)", m);
	for (int i = 0; i < 12; i++)
		sq[i] = (struct oracle_pt){sq[i].y, sq[i].x}; /* mirrored: winding -3 */
	check_rules(sq, n4, 3, aa, "three squares wound the other way (winding -3)", m);
	struct oracle_pt t = sq[5];
	sq[5] = sq[7];
	sq[7] = t; /* the middle square reversed: windings -1, 0 and +1 mix */
	check_rules(sq, n4, 3, aa, "mixed orientations", m);
}

static void test_fill_rules_aliased_on_star_and_winding_three(enum raster_fill_method m)
{
	check_rule_shapes(RASTER_AA_NONE, m);
}

/*
 * Exact coverage under the rule, also in pixels where edges of overlapping
 * contours cross: summing signed areas per pixel and applying the rule
 * afterwards over-counts there (two overlapping squares give 0.9, not 0.7).
 */
static void test_fill_rules_exact_where_contours_overlap_in_a_pixel(enum raster_fill_method m)
{
	check_rule_shapes(RASTER_AA_EXACT, m);
}

/*
 * Six random triangles of random orientation overlap in every way: windings
 * from -6 to 6, edges of several contours crossing inside one pixel.
 */
static void test_random_overlapping_triangles_under_both_rules(enum raster_fill_method m)
{
	struct canvas c = canvas_create(32, 32, m);
	uint64_t seed = 5;
	int bad_exact = 0, bad_aliased = 0;
	double worst = 0;

	for (int k = 0; k < 60; k++) {
		struct oracle_pt p[18];
		uint32_t counts[6] = {3, 3, 3, 3, 3, 3};
		enum oracle_rule rule = k % 2 ? ORACLE_EVEN_ODD : ORACLE_NONZERO;
		enum raster_fill_rule rr = k % 2 ? RASTER_FILL_EVEN_ODD : RASTER_FILL_NONZERO;
		for (int i = 0; i < 18; i++)
			p[i] = (struct oracle_pt){2 + rnd(&seed) * 28, 2 + rnd(&seed) * 28};
		clear(&c);
		fill(&c, p, counts, 6, RASTER_AA_EXACT, rr);
		struct oracle_error e = vs_sample(&c, p, counts, 6, rule);
		bad_exact += e.max > EXACT_MAX + 0.5;
		worst = fmax(worst, e.max);
		clear(&c);
		fill(&c, p, counts, 6, RASTER_AA_NONE, rr);
		bad_aliased += vs_centres(&c, p, counts, 6, rule) != 0;
	}
	CHECK(bad_exact == 0, "exact: %d of 60 sets of triangles off (worst %.2f/255)", bad_exact,
	      worst);
	CHECK(bad_aliased == 0, "aliased: %d of 60 sets of triangles off", bad_aliased);
	canvas_destroy(&c);
}

/* 10. Coordinates exactly on pixel centres, pixel edges and the clip edge. */
static void test_vertices_on_centres_edges_and_clip_edges(enum raster_fill_method m)
{
	struct oracle_pt on_centres[4] = {{2.5, 2.5}, {20.5, 4.5}, {28.5, 27.5}, {6.5, 19.5}};
	struct oracle_pt on_edges[4] = {{3, 4}, {27, 4}, {27, 9}, {3, 9}};
	struct oracle_pt across[4] = {{8, 8}, {24, 10}, {24, 30}, {2, 20}};
	uint32_t n4 = 4;
	struct canvas c = canvas_create(32, 32, m);

	CHECK(fill(&c, on_centres, &n4, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == 0,
	      "fill failed");
	struct oracle_error e = vs_area(&c, on_centres, &n4, 1);
	CHECK(e.max <= EXACT_MAX, "on centres: max error %.2f/255", e.max);
	clear(&c);
	CHECK(fill(&c, on_centres, &n4, 1, RASTER_AA_NONE, RASTER_FILL_NONZERO) == 0,
	      "fill failed");
	CHECK(vs_centres(&c, on_centres, &n4, 1, ORACLE_NONZERO) == 0,
	      "on centres, aliased: %d wrong", vs_centres(&c, on_centres, &n4, 1, ORACLE_NONZERO));
	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		clear(&c);
		CHECK(fill(&c, on_edges, &n4, 1, aa, RASTER_FILL_NONZERO) == 0, "fill failed");
		e = vs_area(&c, on_edges, &n4, 1);
		CHECK(e.max == 0, "pixel-aligned rectangle, aa %d: error %.2f/255 at (%d, %d)", aa,
		      e.max, e.max_x, e.max_y);
	}
	/* clip edges at 8 and 24: a vertex on the clip corner, an edge along x = 24 */
	clear(&c);
	c.s.clip = (struct raster_rect){8, 8, 24, 24};
	CHECK(fill(&c, across, &n4, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == 0, "fill failed");
	struct canvas full = canvas_create(32, 32, m);
	fill(&full, across, &n4, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO);
	int bad = 0;
	for (int i = 0; i < 32 * 32; i++) {
		int x = i % 32, y = i / 32;
		bool in = x >= 8 && x < 24 && y >= 8 && y < 24;
		bad += px(&c, x, y) != (in ? px(&full, x, y) : 0);
	}
	CHECK(bad == 0, "clipped fill differs from the unclipped one in %d pixels", bad);
	canvas_destroy(&full);
	canvas_destroy(&c);
}

/*
 * Rectangles whose sides run through pixel centres: the top-left rule keeps
 * the centres on the left and top sides and drops those on the right and
 * bottom, so a w x h rectangle sets exactly w x h pixels, and the staircase
 * of such steps exactly its area.
 */
static void test_aliased_centre_aligned_sides_follow_the_top_left_rule(enum raster_fill_method m)
{
	struct canvas c = canvas_create(32, 32, m);
	struct oracle_pt stair[8] = {{1.5, 1.5},   {9.5, 1.5},	 {9.5, 6.5},   {20.5, 6.5},
				     {20.5, 30.5}, {14.5, 30.5}, {14.5, 12.5}, {1.5, 12.5}};
	uint32_t n8 = 8, n4 = 4;
	int bad = 0;

	for (int w = 1; w <= 5; w++) {
		for (int h = 1; h <= 5; h++) {
			struct oracle_pt r[4] = {
				{3.5, 2.5}, {3.5 + w, 2.5}, {3.5 + w, 2.5 + h}, {3.5, 2.5 + h}};
			clear(&c);
			fill(&c, r, &n4, 1, RASTER_AA_NONE, RASTER_FILL_NONZERO);
			bad += painted(&c) != (size_t)(w * h) || px(&c, 3, 2) != WHITE ||
			       px(&c, 2 + w, 1 + h) != WHITE;
		}
	}
	CHECK(bad == 0, "%d of 25 centre-aligned rectangles break the top-left rule", bad);
	clear(&c);
	CHECK(fill(&c, stair, &n8, 1, RASTER_AA_NONE, RASTER_FILL_NONZERO) == 0, "fill failed");
	CHECK(painted(&c) == 8 * 11 + 11 * 6 + 6 * 18, "staircase: %zu pixels set, want its area",
	      painted(&c));
	clear(&c);
	CHECK(fill(&c, stair, &n8, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == 0, "fill failed");
	struct oracle_error e = vs_area(&c, stair, &n8, 1);
	CHECK(e.max <= EXACT_MAX, "staircase, exact: max error %.2f/255 at (%d, %d)", e.max,
	      e.max_x, e.max_y);
	canvas_destroy(&c);
}

/* Lines between pixel centres and between pixel corners, against the oracle. */
static void test_lines_through_centres_and_corners_match_bresenham(void)
{
	struct canvas c = canvas_create(24, 24, RASTER_METHOD_SCANLINE);
	int bad = 0;

	for (int k = 0; k < 400; k++) {
		double off = k % 2 ? 0.5 : 0;
		struct oracle_pt a = {k % 23 + off, (k / 23) % 23 + off};
		struct oracle_pt b = {(k * 7) % 23 + off, (k * 13) % 23 + off};
		clear(&c);
		line(&c, a, b, RASTER_AA_NONE);
		bad += vs_line(&c, a, b) != 0;
	}
	CHECK(bad == 0, "%d of 400 lines on centres or corners differ from Bresenham", bad);
	canvas_destroy(&c);
}

/* 11. Edges one ulp away from vertical and horizontal. */
static void check_near_axis(struct canvas *c, double v)
{
	double up = nextafter(v, INFINITY), dn = nextafter(v, -INFINITY);
	struct oracle_pt vert[4] = {{3.25, 4.75}, {v, 4.75}, {up, 40.5}, {3.25, 40.5}};
	struct oracle_pt horz[4] = {{2.5, dn}, {44.25, v}, {44.25, 30.75}, {2.5, 30.75}};
	struct oracle_pt la = {v, 0.5}, lb = {up, 47.5}, lc = {0.5, v}, ld = {47.5, dn};
	uint32_t n = 4;

	for (int k = 0; k < 2; k++) {
		const struct oracle_pt *q = k ? horz : vert;
		clear(c);
		CHECK(fill(c, q, &n, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == 0, "fill failed");
		struct oracle_error e = vs_area(c, q, &n, 1);
		CHECK(e.max <= EXACT_MAX, "%s at %g: max error %.2f/255 at (%d, %d)",
		      k ? "near-horizontal" : "near-vertical", v, e.max, e.max_x, e.max_y);
		clear(c);
		CHECK(fill(c, q, &n, 1, RASTER_AA_NONE, RASTER_FILL_NONZERO) == 0, "fill failed");
		CHECK(vs_centres(c, q, &n, 1, ORACLE_NONZERO) == 0,
		      "%s at %g, aliased: %d pixels wrong", k ? "near-horizontal" : "near-vertical",
		      v, vs_centres(c, q, &n, 1, ORACLE_NONZERO));
	}
	clear(c);
	CHECK(line(c, la, lb, RASTER_AA_NONE) == 0 && vs_line(c, la, lb) == 0,
	      "near-vertical line at %g differs from Bresenham", v);
	clear(c);
	CHECK(line(c, lc, ld, RASTER_AA_NONE) == 0 && vs_line(c, lc, ld) == 0,
	      "near-horizontal line at %g differs from Bresenham", v);
}

static void test_edges_one_ulp_off_axis(enum raster_fill_method m)
{
	const double at[] = {10, 10.5, 20.75, 31 + 1.0 / 512};
	struct canvas c = canvas_create(48, 48, m);

	for (int k = 0; k < 4; k++)
		check_near_axis(&c, at[k]);
	canvas_destroy(&c);
}

/*
 * 12. A->B equals B->A and clipping changes nothing, for thousands of random
 * lines: exactly for aliased lines; for antialiased ones (whose clipped
 * rectangle snaps to 1/256 px at other points) within the tolerance that
 * each has against the exact coverage of its 1 x length rectangle.
 */
static bool aa_line_exact(const struct canvas *c, struct oracle_pt a, struct oracle_pt b)
{
	struct oracle_pt r[4];
	uint32_t n = 4;

	if (a.x == b.x && a.y == b.y)
		return true;
	oracle_segment_rect(r, a, b, 0.5);
	struct oracle_error e = vs_area(c, r, &n, 1);
	return e.max <= EXACT_MAX;
}

static void test_lines_are_symmetric_and_clip_invariant(enum raster_fill_method m)
{
	struct canvas ab = canvas_create(64, 64, m), ba = canvas_create(64, 64, m),
		      cl = canvas_create(64, 64, m);
	uint64_t seed = 42;
	int asym = 0, clipdiff = 0, wrong = 0, aa_asym = 0, aa_clipdiff = 0, aa_wrong = 0;

	for (int k = 0; k < 3000; k++) {
		struct oracle_pt a = {rnd(&seed) * 200 - 68, rnd(&seed) * 200 - 68};
		struct oracle_pt b = {rnd(&seed) * 200 - 68, rnd(&seed) * 200 - 68};
		struct raster_rect r = {(int)(rnd(&seed) * 32), (int)(rnd(&seed) * 32),
					32 + (int)(rnd(&seed) * 33), 32 + (int)(rnd(&seed) * 33)};
		enum raster_aa aa = k % 2 ? RASTER_AA_NONE : RASTER_AA_EXACT;
		clear(&ab);
		clear(&ba);
		clear(&cl);
		cl.s.clip = r;
		line(&ab, a, b, aa);
		line(&ba, b, a, aa);
		line(&cl, a, b, aa);
		for (int i = 0; i < 64 * 64; i++) {
			int x = i % 64, y = i / 64;
			bool in = x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;
			uint32_t p = px(&ab, x, y), q = px(&ba, x, y);
			int d = abs((int)(p >> 24) - (int)(q >> 24));
			asym += aa == RASTER_AA_NONE && p != q;
			aa_asym += aa != RASTER_AA_NONE && d > EXACT_MAX;
			int dc = abs((int)(px(&cl, x, y) >> 24) - (int)((in ? p : 0) >> 24));
			clipdiff += aa == RASTER_AA_NONE && px(&cl, x, y) != (in ? p : 0);
			aa_clipdiff += aa != RASTER_AA_NONE && dc > EXACT_MAX;
		}
		if (aa == RASTER_AA_NONE)
			wrong += vs_line(&ab, a, b) != 0;
		else if (k % 20 == 0)
			aa_wrong += !aa_line_exact(&ab, a, b);
	}
	CHECK(asym == 0, "aliased A->B and B->A differ in %d pixels", asym);
	CHECK(aa_asym == 0, "antialiased A->B and B->A differ by more than 2/255 in %d pixels",
	      aa_asym);
	CHECK(aa_wrong == 0, "%d of 150 antialiased lines are not their 1 px wide rectangle",
	      aa_wrong);
	CHECK(clipdiff == 0, "clipped and unclipped aliased lines differ in %d pixels", clipdiff);
	CHECK(aa_clipdiff == 0,
	      "clipped and unclipped antialiased lines differ by more than 2/255 in %d pixels",
	      aa_clipdiff);
	CHECK(wrong == 0, "%d of 1500 aliased lines differ from Bresenham", wrong);
	canvas_destroy(&ab);
	canvas_destroy(&ba);
	canvas_destroy(&cl);
}

/* 13a. A join at 0.1 degrees: the miter limit engages and it is bevelled. */
static void test_sharp_miter_is_limited_to_a_bevel(enum raster_fill_method m)
{
	const double t = 0.1 * PI / 180, hw = 2;
	struct oracle_pt p[3] = {{10, 32}, {50, 32}, {50 - 40 * cos(t), 32 + 40 * sin(t)}};
	struct oracle_pt o[11];
	uint32_t counts[3] = {4, 4, 3};
	struct canvas c = canvas_create(64, 64, m);
	struct raster_style st = style_of(&c, RASTER_AA_EXACT, RASTER_FILL_NONZERO);

	st.line_width = 2 * hw;
	st.join = RASTER_JOIN_MITER;
	st.miter_limit = 4;
	CHECK(stroke(&c, p, 3, &st) == 0, "stroke failed");
	oracle_segment_rect(o, p[0], p[1], hw);
	oracle_segment_rect(o + 4, p[1], p[2], hw);
	/* the bevel: the joint and the two outer corners (the first rectangle's q - n, the second's
	 * p - n) */
	o[8] = p[1];
	o[9] = (struct oracle_pt){p[1].x, p[1].y - hw};
	double dx = p[2].x - p[1].x, dy = p[2].y - p[1].y, l = hypot(dx, dy);
	o[10] = (struct oracle_pt){p[1].x - dy / l * hw, p[1].y + dx / l * hw};
	orient(o + 8, 3);
	struct oracle_error e = vs_sample(&c, o, counts, 3, ORACLE_NONZERO);
	CHECK(e.max <= EXACT_MAX + 0.5, "0.1 degree join: max error %.2f/255 at (%d, %d)", e.max,
	      e.max_x, e.max_y);
	int beyond = 0;
	for (int x = 53; x < 64; x++) {
		for (int y = 0; y < 64; y++)
			beyond += px(&c, x, y) != 0;
	}
	CHECK(beyond == 0, "the join reaches %d pixels past its bevel", beyond);
	CHECK(guard_damage(&c) == 0, "wrote outside the surface");
	canvas_destroy(&c);
}

/*
 * Random bevel-joined, butt-capped polylines: the stroke is the union of one
 * rectangle per segment and one triangle per join on its outer side.
 */
static void check_bevel_stroke(struct canvas *c, const struct oracle_pt *p, int n, double hw,
			       int *bad, double *worst)
{
	struct oracle_pt o[8 * 4];
	uint32_t counts[16];
	uint32_t nc = 0, at = 0;
	struct raster_style st = style_of(c, RASTER_AA_EXACT, RASTER_FILL_NONZERO);

	for (int i = 0; i + 1 < n; i++) {
		oracle_segment_rect(o + at, p[i], p[i + 1], hw);
		counts[nc++] = 4;
		at += 4;
	}
	for (int i = 1; i + 1 < n; i++) {
		double ax = p[i].x - p[i - 1].x, ay = p[i].y - p[i - 1].y;
		double bx = p[i + 1].x - p[i].x, by = p[i + 1].y - p[i].y;
		double la = hypot(ax, ay), lb = hypot(bx, by),
		       side = ax * by - ay * bx > 0 ? -1 : 1;
		o[at] = p[i];
		o[at + 1] = (struct oracle_pt){p[i].x - side * ay / la * hw,
					       p[i].y + side * ax / la * hw};
		o[at + 2] = (struct oracle_pt){p[i].x - side * by / lb * hw,
					       p[i].y + side * bx / lb * hw};
		orient(o + at, 3);
		counts[nc++] = 3;
		at += 3;
	}
	st.line_width = 2 * hw;
	st.join = RASTER_JOIN_BEVEL;
	clear(c);
	stroke(c, p, (uint32_t)n, &st);
	struct oracle_error e = vs_sample(c, o, counts, nc, ORACLE_NONZERO);
	*bad += e.max > EXACT_MAX + 0.5;
	*worst = fmax(*worst, e.max);
}

/* Gentle turns (at most 45 degrees, segments at least 6 px): the pieces overlap only at joins. */
static void test_gently_turning_bevel_strokes_are_their_outline(enum raster_fill_method m)
{
	struct canvas c = canvas_create(48, 48, m);
	uint64_t seed = 7;
	int bad = 0;
	double worst = 0;

	for (int k = 0; k < 40; k++) {
		struct oracle_pt p[5] = {{6 + rnd(&seed), 20 + rnd(&seed) * 8}};
		double heading = (rnd(&seed) - 0.5) * PI / 4;
		for (int i = 1; i < 5; i++) {
			double len = 6 + rnd(&seed) * 3;
			p[i] = (struct oracle_pt){p[i - 1].x + len * cos(heading),
						  p[i - 1].y + len * sin(heading)};
			heading += (rnd(&seed) - 0.5) * PI / 2;
		}
		check_bevel_stroke(&c, p, 5, 0.75 + rnd(&seed) * 1.75, &bad, &worst);
	}
	CHECK(bad == 0, "%d of 40 gently turning strokes off (worst %.2f/255)", bad, worst);
	canvas_destroy(&c);
}

/*
 * Random polylines that cross themselves and turn back sharply: where the
 * overlapping pieces' edges cross inside a pixel the exact fill must still
 * count the overlap once (see tests/KNOWN_FAILURES.md).
 */
static void test_self_overlapping_bevel_strokes_are_their_outline(enum raster_fill_method m)
{
	struct canvas c = canvas_create(40, 40, m);
	uint64_t seed = 99;
	int bad = 0;
	double worst = 0;

	for (int k = 0; k < 40; k++) {
		struct oracle_pt p[5];
		for (int i = 0; i < 5; i++)
			p[i] = (struct oracle_pt){4 + rnd(&seed) * 32, 4 + rnd(&seed) * 32};
		check_bevel_stroke(&c, p, 5, 0.75 + rnd(&seed) * 2, &bad, &worst);
	}
	CHECK(bad == 0, "%d of 40 self-overlapping strokes off (worst %.2f/255)", bad, worst);
	canvas_destroy(&c);
}

/*
 * Below the limit the miter stays: a 90 degree turn (miter ratio sqrt 2 < 4)
 * of a 4 px wide stroke has a square outer corner.
 */
static void test_right_angle_miter_keeps_its_corner(enum raster_fill_method m)
{
	struct oracle_pt p[3] = {{6.3, 8.6}, {25.7, 8.6}, {25.7, 27.2}};
	struct oracle_pt o[12];
	uint32_t counts[3] = {4, 4, 4};
	struct canvas c = canvas_create(32, 32, m);
	struct raster_style st = style_of(&c, RASTER_AA_EXACT, RASTER_FILL_NONZERO);

	st.line_width = 4;
	st.join = RASTER_JOIN_MITER;
	st.miter_limit = 4;
	CHECK(stroke(&c, p, 3, &st) == 0, "stroke failed");
	oracle_segment_rect(o, p[0], p[1], 2);
	oracle_segment_rect(o + 4, p[1], p[2], 2);
	o[8] = p[1];
	o[9] = (struct oracle_pt){25.7, 6.6};
	o[10] = (struct oracle_pt){27.7, 6.6};
	o[11] = (struct oracle_pt){27.7, 8.6};
	orient(o + 8, 4);
	struct oracle_error e = vs_sample(&c, o, counts, 3, ORACLE_NONZERO);
	CHECK(e.max <= EXACT_MAX + 0.5, "90 degree miter: max error %.2f/255 at (%d, %d)", e.max,
	      e.max_x, e.max_y);
	canvas_destroy(&c);
}

/* 13b. Zero-length subpaths: round cap a disc, square cap a square, butt nothing. */
static void test_zero_length_subpaths_draw_their_caps(enum raster_fill_method m)
{
	struct oracle_pt p[2] = {{15.3, 14.6}, {15.3, 14.6}};
	struct oracle_pt sq[4] = {{12.3, 11.6}, {18.3, 11.6}, {18.3, 17.6}, {12.3, 17.6}};
	struct oracle_pt disc[256];
	uint32_t n4 = 4, n256 = 256;
	struct canvas c = canvas_create(32, 32, m);
	struct raster_style st = style_of(&c, RASTER_AA_EXACT, RASTER_FILL_NONZERO);

	for (int i = 0; i < 256; i++)
		disc[i] = (struct oracle_pt){15.3 + 3 * cos(2 * PI * i / 256),
					     14.6 + 3 * sin(2 * PI * i / 256)};
	st.line_width = 6;
	st.cap = RASTER_CAP_BUTT;
	CHECK(stroke(&c, p, 2, &st) == 0 && painted(&c) == 0, "butt cap on a point drew %zu pixels",
	      painted(&c));
	st.cap = RASTER_CAP_SQUARE;
	CHECK(stroke(&c, p, 2, &st) == 0, "stroke failed");
	struct oracle_error e = vs_area(&c, sq, &n4, 1);
	CHECK(e.max <= EXACT_MAX, "square cap on a point: max error %.2f/255 at (%d, %d)", e.max,
	      e.max_x, e.max_y);
	clear(&c);
	st.cap = RASTER_CAP_ROUND;
	CHECK(stroke(&c, p, 2, &st) == 0, "stroke failed");
	e = vs_area(&c, disc, &n256, 1);
	/* a round cap may be flattened: allow 1/32 px of radial error */
	CHECK(e.max <= 255.0 / 32 && e.rms <= 2, "round cap on a point: max %.2f/255 rms %.2f",
	      e.max, e.rms);
	canvas_destroy(&c);
}

static void test_zero_length_segment_inside_a_polyline_changes_nothing(enum raster_fill_method m)
{
	struct oracle_pt p[4] = {{4.2, 5.1}, {20.6, 9.3}, {20.6, 9.3}, {9.9, 27.4}};
	struct oracle_pt q[3] = {p[0], p[1], p[3]};
	struct canvas a = canvas_create(32, 32, m), b = canvas_create(32, 32, m);
	struct raster_style st = style_of(&a, RASTER_AA_EXACT, RASTER_FILL_NONZERO);
	int differ = 0;

	st.line_width = 3.5;
	for (int j = 0; j < RASTER_JOIN_COUNT; j++) {
		st.join = j;
		clear(&a);
		clear(&b);
		stroke(&a, p, 4, &st);
		stroke(&b, q, 3, &st);
		for (int i = 0; i < 32 * 32; i++)
			differ += abs((int)(px(&a, i % 32, i / 32) >> 24) -
				      (int)(px(&b, i % 32, i / 32) >> 24)) > 1;
	}
	CHECK(differ == 0, "a repeated point changes %d pixels of the stroke", differ);
	canvas_destroy(&a);
	canvas_destroy(&b);
}

/* 14. A clip rectangle larger than the surface, and empty or inverted clips. */
static void test_clip_larger_than_surface_is_cut_to_it(enum raster_fill_method m)
{
	struct oracle_pt p[4] = {{-50.5, -20.25}, {90.75, 3.5}, {40.1, 80.3}, {-10, 30}};
	uint32_t n = 4;
	struct canvas c = canvas_create(32, 32, m);
	const struct raster_rect clips[3] = {
		{-100, -100, 1000, 1000},
		{INT32_MIN, INT32_MIN, INT32_MAX, INT32_MAX},
		{-5, 0, 32, 4000},
	};

	for (int k = 0; k < 3; k++) {
		clear(&c);
		c.s.clip = clips[k];
		CHECK(fill(&c, p, &n, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == 0, "fill failed");
		struct oracle_error e = vs_area(&c, p, &n, 1);
		CHECK(e.max <= EXACT_MAX, "clip %d: max error %.2f/255", k, e.max);
		CHECK(line(&c, p[0], p[2], RASTER_AA_NONE) == 0 &&
			      line(&c, p[1], p[3], RASTER_AA_EXACT) == 0,
		      "line failed");
		CHECK(guard_damage(&c) == 0, "clip %d: wrote outside the surface", k);
	}
	const struct raster_rect empty[2] = {{20, 5, 10, 30}, {40, 40, 50, 50}};
	for (int k = 0; k < 2; k++) {
		clear(&c);
		c.s.clip = empty[k];
		fill(&c, p, &n, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO);
		line(&c, p[0], p[2], RASTER_AA_NONE);
		CHECK(painted(&c) == 0 && guard_damage(&c) == 0, "empty clip %d: drew %zu pixels",
		      k, painted(&c));
	}
	canvas_destroy(&c);
}

/*
 * Random star-shaped (so simple) polygons around the surface's centre whose
 * vertices lie anywhere from 1 px to 1e38 px away: the visible part of each
 * is right in both the exact and the aliased path.
 */
static void test_random_polygons_with_far_vertices_are_exact(enum raster_fill_method m)
{
	struct canvas c = canvas_create(48, 48, m);
	struct oracle_pt p[12];
	uint32_t n = 12;
	uint64_t seed = 2024;
	int bad_exact = 0, bad_aliased = 0;
	double worst = 0;

	for (int k = 0; k < 150; k++) {
		for (uint32_t i = 0; i < n; i++) {
			double a = 2 * PI * (i + rnd(&seed) * 0.9) / n,
			       r = pow(10, rnd(&seed) * 38);
			p[i] = (struct oracle_pt){24.3 + r * cos(a), 23.9 + r * sin(a)};
		}
		clear(&c);
		fill(&c, p, &n, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO);
		struct oracle_error e = vs_area(&c, p, &n, 1);
		bad_exact += e.max > EXACT_MAX;
		worst = fmax(worst, e.max);
		clear(&c);
		fill(&c, p, &n, 1, RASTER_AA_NONE, RASTER_FILL_EVEN_ODD);
		bad_aliased += vs_centres(&c, p, &n, 1, ORACLE_EVEN_ODD) != 0;
	}
	CHECK(bad_exact == 0, "%d of 150 polygons off in the exact path (worst %.2f/255)",
	      bad_exact, worst);
	CHECK(bad_aliased == 0, "%d of 150 polygons off in the aliased path", bad_aliased);
	canvas_destroy(&c);
}

/* 15. A polygon spanning +-1e7 with a small visible piece: that piece is right. */
static void test_huge_polygon_visible_piece_is_exact(enum raster_fill_method m)
{
	struct oracle_pt p[4] = {
		{-1e7, -1e7 + 3.3}, {1e7, 1e7 - 7.1}, {1e7 + 0.5, 1e7 + 40}, {-1e7, 3e6}};
	uint32_t n = 4;
	struct canvas c = canvas_create(64, 64, m);

	CHECK(fill(&c, p, &n, 1, RASTER_AA_EXACT, RASTER_FILL_NONZERO) == 0, "fill failed");
	struct oracle_error e = vs_area(&c, p, &n, 1);
	CHECK(e.max <= EXACT_MAX && e.rms <= EXACT_RMS, "max error %.2f/255 at (%d, %d), rms %.2f",
	      e.max, e.max_x, e.max_y, e.rms);
	clear(&c);
	CHECK(fill(&c, p, &n, 1, RASTER_AA_NONE, RASTER_FILL_NONZERO) == 0, "fill failed");
	CHECK(vs_centres(&c, p, &n, 1, ORACLE_NONZERO) == 0, "aliased: %d pixels wrong",
	      vs_centres(&c, p, &n, 1, ORACLE_NONZERO));
	canvas_destroy(&c);
}

int main(void)
{
	alarm(ALARM_SECONDS);
	RUN(test_long_lines_match_exact_bresenham);
	RUN(test_lines_through_centres_and_corners_match_bresenham);
	for (int m = 0; m < RASTER_METHOD_COUNT; m++) {
		RUN_METHOD(test_far_vertices_draw_the_visible_part_exactly, m);
		RUN_METHOD(test_nan_or_inf_vertex_is_rejected_and_draws_nothing, m);
		RUN_METHOD(test_shapes_far_right_do_not_wrap_around, m);
		RUN_METHOD(test_one_pixel_and_widest_surfaces_are_exact, m);
		RUN_METHOD(test_zero_area_polygons_draw_nothing, m);
		RUN_METHOD(test_repeated_vertices_and_zero_length_edges_change_nothing, m);
		RUN_METHOD(test_micro_sliver_coverage_is_its_area, m);
		RUN_METHOD(test_million_vertices_in_one_pixel, m);
		RUN_METHOD(test_shared_edge_is_covered_exactly_once, m);
		RUN_METHOD(test_shared_edge_exact_coverages_sum_to_one, m);
		RUN_METHOD(test_fill_rules_aliased_on_star_and_winding_three, m);
		RUN_METHOD(test_fill_rules_exact_where_contours_overlap_in_a_pixel, m);
		RUN_METHOD(test_random_overlapping_triangles_under_both_rules, m);
		RUN_METHOD(test_vertices_on_centres_edges_and_clip_edges, m);
		RUN_METHOD(test_aliased_centre_aligned_sides_follow_the_top_left_rule, m);
		RUN_METHOD(test_edges_one_ulp_off_axis, m);
		RUN_METHOD(test_lines_are_symmetric_and_clip_invariant, m);
		RUN_METHOD(test_sharp_miter_is_limited_to_a_bevel, m);
		RUN_METHOD(test_right_angle_miter_keeps_its_corner, m);
		RUN_METHOD(test_gently_turning_bevel_strokes_are_their_outline, m);
		RUN_METHOD(test_self_overlapping_bevel_strokes_are_their_outline, m);
		RUN_METHOD(test_zero_length_subpaths_draw_their_caps, m);
		RUN_METHOD(test_zero_length_segment_inside_a_polyline_changes_nothing, m);
		RUN_METHOD(test_clip_larger_than_surface_is_cut_to_it, m);
		RUN_METHOD(test_huge_polygon_visible_piece_is_exact, m);
		RUN_METHOD(test_random_polygons_with_far_vertices_are_exact, m);
	}
	return check_done();
}
