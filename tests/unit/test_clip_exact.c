/* SPDX-License-Identifier: MIT */
/*
 * A clip rectangle changes no pixel inside it: a fill or stroke drawn with
 * any clip equals, pixel for pixel, the same drawn without one, compared
 * inside the clip, and leaves every pixel outside it as it was. Random
 * polygons simple and self-intersecting, both fill rules, every AA mode
 * (the random ones with random seeds), coordinates far outside the surface
 * and inside one pixel, vertices on the clip's sides and on pixel centres.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "raster.h"

#define MAX_PTS 64
#define W 64
#define H 48

static struct raster_ctx *ctx;

/* xorshift64*, so failures reproduce. */
static uint64_t rng = 0x2545f4914f6cdd1dull;

static uint64_t rnd(void)
{
	rng ^= rng >> 12;
	rng ^= rng << 25;
	rng ^= rng >> 27;
	return rng * 2685821657736338717ull;
}

static double rnd_in(double lo, double hi)
{
	return lo + (hi - lo) * (double)(rnd() >> 11) * 0x1p-53;
}

static int32_t rnd_int(int32_t lo, int32_t hi)
{
	return lo + (int32_t)(rnd() % (uint64_t)(hi - lo + 1));
}

struct img {
	struct raster_surface s;
	uint32_t *before;
};

/* A w x h surface over a background of varied pixels, so that blending shows. */
static struct img img_new(int32_t w, int32_t h)
{
	size_t n = (size_t)w * (size_t)h;
	struct img im = {{malloc(n * sizeof(uint32_t)), w, h, w, {0, 0, w, h}},
			 malloc(n * sizeof(uint32_t))};

	for (size_t i = 0; i < n; i++)
		im.s.pixels[i] = 0xff000000u | (uint32_t)(i * 2654435761u >> 8);
	memcpy(im.before, im.s.pixels, n * sizeof(uint32_t));
	return im;
}

static void img_reset(struct img *im, struct raster_rect clip)
{
	memcpy(im->s.pixels, im->before, (size_t)im->s.width * (size_t)im->s.height * 4);
	im->s.clip = clip;
}

static void img_free(struct img *im)
{
	free(im->s.pixels);
	free(im->before);
}

/*
 * Pixels of b that differ from a inside clip, or from b's background
 * outside it.
 */
static int clip_mismatches(const struct img *a, const struct img *b, struct raster_rect clip)
{
	int bad = 0;

	for (int32_t y = 0; y < a->s.height; y++) {
		for (int32_t x = 0; x < a->s.width; x++) {
			size_t i = (size_t)y * (size_t)a->s.width + (size_t)x;
			bool in = x >= clip.x0 && x < clip.x1 && y >= clip.y0 && y < clip.y1;

			bad += b->s.pixels[i] != (in ? a->s.pixels[i] : b->before[i]);
		}
	}
	return bad;
}

/* A random clip: often a band or a thin strip, sometimes past the surface. */
static struct raster_rect random_clip(int32_t w, int32_t h)
{
	int32_t x0 = rnd_int(-4, w), y0 = rnd_int(-4, h);

	switch (rnd() % 4) {
	case 0:
		return (struct raster_rect){0, y0, w, y0 + rnd_int(1, 30)};
	case 1:
		return (struct raster_rect){x0, y0, x0 + 1, y0 + rnd_int(1, h)};
	case 2:
		return (struct raster_rect){x0, y0, x0 + rnd_int(1, 8), y0 + 1};
	default:
		return (struct raster_rect){x0, y0, x0 + rnd_int(1, w + 4), y0 + rnd_int(1, h + 4)};
	}
}

/* A coordinate of one of the kinds that stress the clip along axis size n. */
static double random_coord(int kind, int32_t n, int32_t clip0, int32_t clip1, double c)
{
	switch (kind) {
	case 0: /* on a 1/16 grid around the surface */
		return floor(rnd_in(-10, n + 10) * 16) / 16;
	case 1: /* on a side of the clip, or a pixel centre */
		return rnd() % 2 ? (rnd() % 2 ? clip0 : clip1) : rnd_int(-2, n + 1) + 0.5;
	case 2: /* far outside, now and then */
		return rnd() % 4 ? rnd_in(-2, n + 2) : rnd_in(-1e7, 1e7) * (rnd() % 2 ? 1 : 1e8);
	default: /* inside one or two pixels */
		return c + rnd_in(-1.5, 1.5);
	}
}

/* Random contours in p, their counts in counts; returns how many contours. */
static uint32_t random_polygon(struct raster_point *p, uint32_t *counts, struct raster_rect clip)
{
	uint32_t nc = 1 + (uint32_t)(rnd() % 3), at = 0;
	int kind = (int)(rnd() % 4);
	double cx = rnd_in(0, W), cy = rnd_in(0, H);

	for (uint32_t c = 0; c < nc; c++) {
		counts[c] = 3 + (uint32_t)(rnd() % (MAX_PTS / 3 - 3));
		if (rnd() % 3 == 0) { /* a convex one: a regular polygon */
			double r = kind == 3 ? rnd_in(0.1, 2) : rnd_in(1, 40), t = rnd_in(0, 7);

			for (uint32_t i = 0; i < counts[c]; i++, at++)
				p[at] = (struct raster_point){
					cx + r * cos(t + 6.283185 * i / counts[c]),
					cy + r * sin(t + 6.283185 * i / counts[c])};
			continue;
		}
		for (uint32_t i = 0; i < counts[c]; i++, at++)
			p[at] = (struct raster_point){random_coord(kind, W, clip.x0, clip.x1, cx),
						      random_coord(kind, H, clip.y0, clip.y1, cy)};
	}
	return nc;
}

static struct raster_style random_style(void)
{
	struct raster_style st = raster_style_default();

	st.aa = (enum raster_aa)(rnd() % RASTER_AA_COUNT);
	st.rule = (enum raster_fill_rule)(rnd() % RASTER_FILL_COUNT);
	st.seed = (uint32_t)rnd();
	st.color = rnd() % 2 ? 0xffffffffu : 0x80000000u | (uint32_t)(rnd() & 0x7fffffff);
	return st;
}

/* Fills drawn with a clip equal fills without one, inside it. */
static void test_fill_clip_changes_nothing_inside(void)
{
	struct img a = img_new(W, H), b = img_new(W, H);
	struct raster_point p[MAX_PTS];
	uint32_t counts[3];
	int failed = 0, drawn = 0;

	for (int k = 0; k < 6000; k++) {
		struct raster_rect clip = random_clip(W, H);
		uint32_t nc = random_polygon(p, counts, clip);
		struct raster_style st = random_style();

		img_reset(&a, (struct raster_rect){0, 0, W, H});
		img_reset(&b, clip);
		CHECK(raster_fill_polygon(ctx, &a.s, p, counts, nc, &st) == 0, "fill");
		CHECK(raster_fill_polygon(ctx, &b.s, p, counts, nc, &st) == 0, "clipped fill");
		drawn += memcmp(a.s.pixels, a.before, sizeof(uint32_t) * W * H) != 0;

		int bad = clip_mismatches(&a, &b, clip);

		if (bad && failed++ < 5)
			CHECK(false, "case %d, aa %d, rule %d, clip %d %d %d %d: %d pixels differ",
			      k, st.aa, st.rule, clip.x0, clip.y0, clip.x1, clip.y1, bad);
	}
	CHECK(failed == 0, "%d of 6000 clipped fills differ", failed);
	CHECK(drawn > 4000, "only %d of 6000 fills drew anything", drawn);
	img_free(&a);
	img_free(&b);
}

/* Strokes, whose outlines take the same fill path, likewise. */
static void test_stroke_clip_changes_nothing_inside(void)
{
	struct img a = img_new(W, H), b = img_new(W, H);
	struct raster_point p[16];
	int failed = 0;

	for (int k = 0; k < 1500; k++) {
		struct raster_rect clip = random_clip(W, H);
		struct raster_style st = random_style();
		uint32_t n = 2 + (uint32_t)(rnd() % 14);
		int kind = (int)(rnd() % 3);

		for (uint32_t i = 0; i < n; i++)
			p[i] = (struct raster_point){random_coord(kind, W, clip.x0, clip.x1, 0),
						     random_coord(kind, H, clip.y0, clip.y1, 0)};
		st.line_width = rnd_in(1.01, 12);
		st.cap = (enum raster_cap)(rnd() % RASTER_CAP_COUNT);
		st.join = (enum raster_join)(rnd() % RASTER_JOIN_COUNT);
		img_reset(&a, (struct raster_rect){0, 0, W, H});
		img_reset(&b, clip);
		CHECK(raster_stroke_polyline(ctx, &a.s, p, n, k & 1, &st) == 0, "stroke");
		CHECK(raster_stroke_polyline(ctx, &b.s, p, n, k & 1, &st) == 0, "clipped stroke");

		int bad = clip_mismatches(&a, &b, clip);

		if (bad && failed++ < 5)
			CHECK(false, "case %d, aa %d, clip %d %d %d %d: %d pixels differ", k, st.aa,
			      clip.x0, clip.y0, clip.x1, clip.y1, bad);
	}
	CHECK(failed == 0, "%d of 1500 clipped strokes differ", failed);
	img_free(&a);
	img_free(&b);
}

/* Rectangles, which clamp themselves before they reach the fill, likewise. */
static void test_rect_clip_changes_nothing_inside(void)
{
	struct img a = img_new(W, H), b = img_new(W, H);
	int failed = 0;

	for (int k = 0; k < 2000; k++) {
		struct raster_rect clip = random_clip(W, H);
		struct raster_style st = random_style();
		int kind = (int)(rnd() % 3);
		double x = random_coord(kind, W, clip.x0, clip.x1, 0);
		double y = random_coord(kind, H, clip.y0, clip.y1, 0);
		double w = random_coord(kind, W, clip.x0, clip.x1, 0) - x;
		double h = random_coord(kind, H, clip.y0, clip.y1, 0) - y;

		img_reset(&a, (struct raster_rect){0, 0, W, H});
		img_reset(&b, clip);
		CHECK(raster_fill_rect(ctx, &a.s, x, y, w, h, &st) == 0, "rect");
		CHECK(raster_fill_rect(ctx, &b.s, x, y, w, h, &st) == 0, "clipped rect");

		int bad = clip_mismatches(&a, &b, clip);

		if (bad && failed++ < 5)
			CHECK(false, "case %d, aa %d, clip %d %d %d %d: %d pixels differ", k, st.aa,
			      clip.x0, clip.y0, clip.x1, clip.y1, bad);
	}
	CHECK(failed == 0, "%d of 2000 clipped rectangles differ", failed);
	img_free(&a);
	img_free(&b);
}

/*
 * A 12,000-point polygon on 160 x 120 drawn whole equals it drawn in bands
 * of 30 rows, aliased and exact: the bands a long request is drawn in. The
 * supersampling modes, whose rows cost more, take its first 1,500 points.
 */
static void test_bands_equal_whole(void)
{
	enum { BW = 160, BH = 120, N = 12000, BAND = 30 };
	struct raster_point *p = malloc(sizeof(*p) * N);
	struct img a = img_new(BW, BH), b = img_new(BW, BH);

	for (uint32_t i = 0; i < N; i++)
		p[i] = (struct raster_point){floor(rnd_in(-10, BW + 10) * 16) / 16,
					     floor(rnd_in(-10, BH + 10) * 16) / 16};
	for (int m = 0; m < 2 * RASTER_AA_COUNT; m++) {
		struct raster_style st = raster_style_default();

		st.aa = (enum raster_aa)(m / 2);
		st.rule = (enum raster_fill_rule)(m % 2);
		st.seed = 77;
		uint32_t n = st.aa <= RASTER_AA_EXACT ? N : 1500;

		img_reset(&a, (struct raster_rect){0, 0, BW, BH});
		img_reset(&b, (struct raster_rect){0, 0, BW, BH});
		CHECK(raster_fill_polygon(ctx, &a.s, p, &n, 1, &st) == 0, "whole");
		for (int32_t y = 0; y < BH; y += BAND) {
			b.s.clip = (struct raster_rect){0, y, BW, y + BAND};
			CHECK(raster_fill_polygon(ctx, &b.s, p, &n, 1, &st) == 0, "band");
		}
		CHECK(memcmp(a.s.pixels, b.s.pixels, sizeof(uint32_t) * BW * BH) == 0,
		      "aa %d rule %d: bands differ from the whole", st.aa, st.rule);
	}
	free(p);
	img_free(&a);
	img_free(&b);
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_fill_clip_changes_nothing_inside);
	RUN(test_stroke_clip_changes_nothing_inside);
	RUN(test_rect_clip_changes_nothing_inside);
	RUN(test_bands_equal_whole);
	raster_ctx_destroy(ctx);
	return check_done();
}
