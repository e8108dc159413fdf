/* SPDX-License-Identifier: MIT */
/*
 * raster_draw_coverage: a pixel drawn at coverage c is the polygon fill's
 * pixel of exact coverage c, bit for bit, under every operator, with and
 * without a target (stencil, clip mask, mask writes, no colour): against
 * raster_fill_polygon of the path whose coverage the mask is, and pixel by
 * pixel against a rectangle c/255 px wide for random masks at every
 * alignment (zero words, full words, runs), and against raster.h's
 * formulas in integers, rounded as blend.c says, for every width, stride,
 * operator and cut by the clip (every step of the vector blits and their
 * tails). Placed anywhere, it draws what an unclipped draw draws inside
 * clip ∩ surface and nothing else; SRC_OVER stays within raster.h's
 * 1.5/255 of the formula in double; hostile input is refused before
 * anything is written. raster_draw_coverages of a batch is each of its
 * masks drawn in order.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RNG_SEED 0xc0fe7a9e5ull
#include "../check.h"
#include "../rng.h"
#include "path_gen.h"

static struct raster_ctx *ctx;

static uint32_t premultiplied(void)
{
	uint32_t a = (uint32_t)rnd_int(0, 255), px = a << 24;

	for (int k = 0; k < 3; k++)
		px |= (uint32_t)rnd_int(0, (int)a) << 8 * k;
	return px;
}

/* A colour that is often opaque, sometimes transparent. */
static uint32_t colour(void)
{
	uint32_t rgb = (uint32_t)rnd_int(0, 0xffffff);
	int k = rnd_int(0, 5);

	return (k == 0 ? 0u : k < 3 ? 0xffu : (uint32_t)rnd_int(1, 254)) << 24 | rgb;
}

static void fill_random(uint32_t *px, size_t n)
{
	for (size_t i = 0; i < n; i++)
		px[i] = premultiplied();
}

/* A target of the kind k names over w x h buffers: stencil test and writes, clip mask, mask out. */
struct targets {
	struct raster_stencil st;
	struct raster_stencil_test test;
	struct raster_mask clip, out;
	struct raster_target t;
};

static void targets_init(struct targets *tg, uint8_t *st, uint8_t *clip, uint8_t *out, int w,
			 int h, int k, bool replace_ok)
{
	size_t n = (size_t)w * (size_t)h;

	for (size_t i = 0; i < n; i++) {
		st[i] = (uint8_t)rnd_int(0, 3);
		clip[i] = (uint8_t)(rnd_int(0, 2) ? rnd_int(0, 255) : 255);
		out[i] = (uint8_t)rnd_int(0, 255);
	}
	tg->st = (struct raster_stencil){st, w, h, w};
	tg->test = (struct raster_stencil_test){(enum raster_stencil_func)rnd_int(0, 7),
						(uint8_t)rnd_int(0, 3), 0xff,
						(enum raster_stencil_op)rnd_int(0, 7),
						(enum raster_stencil_op)rnd_int(0, 7), 0xff};
	tg->clip = (struct raster_mask){clip, w, h, w};
	tg->out = (struct raster_mask){out, w, h, w};
	tg->t = (struct raster_target){
		k & 1 ? &tg->st : NULL,
		k & 1 ? &tg->test : NULL,
		k & 2 ? &tg->clip : NULL,
		k & 4 ? &tg->out : NULL,
		(enum raster_mask_op)(replace_ok ? rnd_int(0, 3) : rnd_int(2, 3)),
		(k & 8) != 0,
	};
}

/*
 * Equal targets of kind k for surfaces a and b (the same random draws,
 * each over its own stencil and mask-out bytes, one clip mask); none for
 * k 16.
 */
static void twin_targets(struct raster_surface *a, struct raster_surface *b, struct targets *ta,
			 struct targets *tb, uint8_t *sa, uint8_t *sb, uint8_t *clip, uint8_t *oa,
			 uint8_t *ob, int k, bool replace_ok)
{
	uint64_t keep = rng;

	if (k >= 16)
		return;
	targets_init(ta, sa, clip, oa, a->width, a->height, k, replace_ok);
	rng = keep;
	targets_init(tb, sb, clip, ob, b->width, b->height, k, replace_ok);
	a->target = &ta->t, b->target = &tb->t;
}

/*
 * A path's mask drawn with raster_draw_coverage equals raster_fill_polygon
 * of its flattening at exact AA, pixels, stencil and mask out, for every
 * operator, every kind of target and none, on a surface wider than the mask.
 */
static void test_equals_polygon_fill_of_the_same_shape(void)
{
	enum { W = 61, H = 47, MW = 50, MH = 40 };
	static uint32_t pa[W * H], pb[W * H];
	static uint8_t sa[W * H], sb[W * H], ca[W * H], oa[W * H], ob[W * H], m[MW * MH];
	struct raster_mask mask = {m, MW, MH, MW};
	int bad = 0;

	for (int k = 0; k < 600; k++) {
		struct gen_path g;
		struct raster_style style = raster_style_default();
		struct raster_surface a = {pa, W, H, W, {0, 0, W, H}, NULL}, b = a;
		struct targets ta, tb;
		int kind = k % 17;	/* 16: no target */
		const struct raster_point *pts;
		const uint32_t *counts;
		uint32_t nc;

		b.pixels = pb;
		if (k % 3)
			gen_blob(&g, (struct raster_point){rnd_in(12, 38), rnd_in(12, 28)}, rnd_in(1, 11),
				 k & 1);
		else
			gen_any(&g, 0.5, 0.5, MW - 0.5, MH - 0.5);
		style.rule = (enum raster_fill_rule)(k / 2 % 2);
		style.blend = (enum raster_blend)(k % RASTER_BLEND_COUNT);
		style.color = colour();
		fill_random(pa, W * H);
		memcpy(pb, pa, sizeof(pa));
		twin_targets(&a, &b, &ta, &tb, sa, sb, ca, oa, ob, kind, true);

		struct raster_path path = gen_raster(&g);

		CHECK(raster_path_coverage(ctx, &mask, &path, NULL, style.rule) == 0, "coverage");
		CHECK(raster_draw_coverage(ctx, &a, &mask, 0, 0, &style) == 0, "draw coverage");
		CHECK(raster_path_flatten(ctx, &path, NULL, RASTER_PATH_TOLERANCE, &pts, &counts, &nc) == 0,
		      "flatten");
		CHECK(raster_fill_polygon(ctx, &b, pts, counts, nc, &style) == 0, "fill polygon");
		if (memcmp(pa, pb, sizeof(pa)) || (kind < 16 && (memcmp(sa, sb, sizeof(sa)) ||
								 memcmp(oa, ob, sizeof(oa))))) {
			CHECK(bad < 5, "case %d: blend %d, target kind %d, colour %08x differ", k,
			      style.blend, kind, style.color);
			bad++;
		}
	}
	CHECK(!bad, "%d cases differ", bad);
}

/* Random masks: runs of 0, runs of 255, runs of one value, noise. */
static void random_mask(uint8_t *m, size_t n)
{
	for (size_t i = 0; i < n;) {
		size_t run = (size_t)rnd_int(1, 20);
		int kind = rnd_int(0, 4);
		uint8_t v = (uint8_t)rnd_int(1, 254);

		for (; run-- && i < n; i++)
			m[i] = kind == 0 ? 0 : kind == 1 ? 255 : kind == 2 ? v : (uint8_t)rnd_int(0, 255);
	}
}

/*
 * Each pixel of a random mask against the polygon fill of a rectangle
 * c/255 px wide in that pixel (exact AA: coverage c), drawn one by one;
 * widths 1 .. 40, every x, every operator; through targets whose writes
 * are each pixel's own (stencil, clip mask, UNION or SUBTRACT).
 */
static void test_each_pixel_is_the_fill_at_its_coverage(void)
{
	enum { W = 48, H = 6 };
	static uint32_t pa[W * H], pb[W * H];
	static uint8_t sa[W * H], sb[W * H], ca[W * H], oa[W * H], ob[W * H], m[40 * 5];
	int bad = 0;

	for (int k = 0; k < 480; k++) {
		int mw = rnd_int(1, 40), mh = rnd_int(1, 5), x = rnd_int(0, W - mw), y = rnd_int(0, 1);
		struct raster_mask mask = {m, mw, mh, mw};
		struct raster_style style = raster_style_default();
		struct raster_surface a = {pa, W, H, W, {0, 0, W, H}, NULL}, b = a;
		struct targets ta, tb;
		int kind = k % 17;

		b.pixels = pb;
		style.blend = (enum raster_blend)(k / 17 % RASTER_BLEND_COUNT);
		style.color = colour();
		random_mask(m, (size_t)mw * (size_t)mh);
		fill_random(pa, W * H);
		memcpy(pb, pa, sizeof(pa));
		twin_targets(&a, &b, &ta, &tb, sa, sb, ca, oa, ob, kind, false);
		CHECK(raster_draw_coverage(ctx, &a, &mask, x, y, &style) == 0, "draw");
		for (int j = 0; j < mh; j++)
			for (int i = 0; i < mw; i++) {
				uint8_t c = m[j * mw + i];

				if (c)
					CHECK(raster_fill_rect(ctx, &b, x + i, y + j, c / 255.0, 1, &style) == 0,
					      "rect");
			}
		if (memcmp(pa, pb, sizeof(pa)) || (kind < 16 && (memcmp(sa, sb, sizeof(sa)) ||
								 memcmp(oa, ob, sizeof(oa))))) {
			CHECK(bad < 5, "case %d: %dx%d at %d, blend %d, kind %d, colour %08x differ", k,
			      mw, mh, x, style.blend, kind, style.color);
			bad++;
		}
	}
	CHECK(!bad, "%d cases differ", bad);
}

/* n / q rounded to nearest, q odd (no ties). */
static uint32_t div_round(uint64_t n, uint64_t q)
{
	return (uint32_t)((2 * n + q) / (2 * q));
}

/*
 * Channel k of raster.h's operator op, straight from its formula: the
 * colour s (premultiplied) at coverage c onto d, each channel formed
 * exactly and rounded once, SRC_OVER's s' rounded to 1/255 first.
 */
static uint32_t ref_channel(uint32_t d, uint32_t s, uint32_t c, enum raster_blend op, int k)
{
	uint32_t dk = d >> 8 * k & 255, da = d >> 24, sk = s >> 8 * k & 255, sa = s >> 24;
	uint32_t sc = div_round((uint64_t)sk * c, 255), sac = div_round((uint64_t)sa * c, 255), v;

	switch (op) {
	case RASTER_BLEND_SRC_OVER:
		return sc + div_round((uint64_t)dk * (255 - sac), 255);
	case RASTER_BLEND_SRC:
		return div_round((uint64_t)sk * c + (uint64_t)dk * (255 - c), 255);
	case RASTER_BLEND_ADD:
		v = sc + dk;
		return v < 255 ? v : 255;
	case RASTER_BLEND_MULTIPLY:
		return div_round((uint64_t)sk * c * (dk + 255 - da) + (uint64_t)dk * (65025 - sa * c),
				 65025);
	case RASTER_BLEND_SCREEN:
		return div_round(255ull * sk * c + (uint64_t)dk * (65025 - sk * c), 65025);
	default:
		return div_round((uint64_t)dk * (65025 - sa * c), 65025);
	}
}

static uint32_t ref_pixel(uint32_t d, uint32_t s, uint32_t c, enum raster_blend op)
{
	uint32_t out = 0;

	for (int k = 0; k < 4; k++)
		out |= ref_channel(d, s, c, op, k) << 8 * k;
	return out;
}

/* argb (straight alpha) premultiplied, each channel rounded to nearest. */
static uint32_t ref_premultiply(uint32_t argb)
{
	uint32_t a = argb >> 24, out = a << 24;

	for (int k = 0; k < 3; k++)
		out |= div_round((uint64_t)(argb >> 8 * k & 255) * a, 255) << 8 * k;
	return out;
}

/*
 * The blit against the formulas of raster.h pixel by pixel (ref_pixel of
 * each covered pixel inside clip ∩ surface, every other pixel as it was):
 * random masks of every width 1 .. 40 (every length of the eight-, four-
 * and one-pixel steps, rows paired or alone), strides past the width,
 * every operator, colours opaque, translucent and transparent, placed
 * across each edge of a random clip and of the surface.
 */
static void test_blit_is_the_formula_of_each_pixel(void)
{
	enum { W = 53, H = 23, MAXW = 40, MAXH = 9, MAXS = 47 };
	static uint32_t px[W * H], want[W * H];
	static uint8_t m[MAXS * MAXH];
	int bad = 0, drawn = 0;

	for (int k = 0; k < 4000; k++) {
		int mw = k % MAXW + 1, mh = rnd_int(1, MAXH), stride = mw + rnd_int(0, MAXS - mw);
		int32_t x = rnd_int(-mw, W), y = rnd_int(-mh, H);
		struct raster_mask mask = {m, mw, mh, stride};
		struct raster_style style = raster_style_default();
		struct raster_rect clip = {rnd_int(-2, W / 3), rnd_int(-2, H / 3),
					   rnd_int(2 * W / 3, W + 2), rnd_int(2 * H / 3, H + 2)};
		uint32_t src;

		if (k % 3 == 0)
			clip = (struct raster_rect){0, 0, W, H};

		struct raster_surface s = {px, W, H, W, clip, NULL};
		int32_t cx0 = clip.x0 > 0 ? clip.x0 : 0, cy0 = clip.y0 > 0 ? clip.y0 : 0;
		int32_t cx1 = clip.x1 < W ? clip.x1 : W, cy1 = clip.y1 < H ? clip.y1 : H;
		style.blend = k % 2 ? RASTER_BLEND_SRC_OVER
				    : (enum raster_blend)rnd_int(0, RASTER_BLEND_COUNT - 1);
		style.color = colour();
		src = ref_premultiply(style.color);
		random_mask(m, sizeof(m));
		fill_random(px, W * H);
		memcpy(want, px, sizeof(px));
		for (int j = 0; j < mh; j++)
			for (int i = 0; i < mw; i++) {
				int32_t u = x + i, v = y + j;
				uint8_t c = m[j * stride + i];

				if (u >= cx0 && u < cx1 && v >= cy0 && v < cy1 && c &&
				    ((style.color >> 24) || style.blend == RASTER_BLEND_SRC)) {
					want[v * W + u] = ref_pixel(want[v * W + u], src, c, style.blend);
					drawn++;
				}
			}
		CHECK(raster_draw_coverage(ctx, &s, &mask, x, y, &style) == 0, "draw");

		int wrong = 0;

		for (int i = 0; i < W * H; i++)
			wrong += px[i] != want[i];
		if (wrong && bad++ < 5)
			printf("#   case %d: %dx%d (stride %d) at %d,%d clip %d,%d-%d,%d, blend %d, "
			       "colour %08x: %d pixels differ\n", k, mw, mh, stride, x, y, clip.x0,
			       clip.y0, clip.x1, clip.y1, style.blend, style.color, wrong);
	}
	printf("#   %d pixels blended\n", drawn);
	CHECK(!bad, "%d cases differ", bad);
}

/*
 * Placed partly outside the clip and the surface, or far away at
 * INT32_MIN and INT32_MAX, the mask draws inside clip ∩ surface what an
 * unclipped draw on a larger surface draws there, and nothing outside,
 * with and without a target (whose stencil and masks are cut the same).
 */
static void test_clipped_is_cut_unclipped(void)
{
	enum { W = 37, H = 29, M = 40, BW = W + 2 * M, BH = H + 2 * M };
	static uint32_t px[W * H], big[BW * BH], before[W * H];
	static uint8_t m[50 * 45], st[W * H], stb[BW * BH], stw[W * H];
	const int32_t far[] = {INT32_MIN, INT32_MIN + 1, -60, INT32_MAX - 3, INT32_MAX};

	for (int k = 0; k < 300; k++) {
		int mw = rnd_int(1, 50), mh = rnd_int(1, 45);
		int32_t x = rnd_int(-mw - 2, W + 2), y = rnd_int(-mh - 2, H + 2);
		struct raster_mask mask = {m, mw, mh, mw};
		struct raster_style style = raster_style_default();
		struct raster_rect clip = {rnd_int(-3, W / 2), rnd_int(-3, H / 2), rnd_int(W / 2, W + 3),
					   rnd_int(H / 2, H + 3)};
		struct raster_surface s = {px, W, H, W, clip, NULL};
		struct raster_surface b = {big, BW, BH, BW, {0, 0, BW, BH}, NULL};
		struct raster_stencil_test test = {RASTER_STENCIL_ALWAYS, 0, 0xff, RASTER_STENCIL_KEEP,
						   RASTER_STENCIL_INCR, 0xff};
		struct raster_stencil sst = {st, W, H, W}, bst = {stb, BW, BH, BW};
		struct raster_target ts = {&sst, &test, NULL, NULL, 0, false};
		struct raster_target tb = {&bst, &test, NULL, NULL, 0, false};
		bool target = k & 1, away = k % 7 == 0;

		if (away) {
			x = far[rnd_int(0, 4)];
			y = far[rnd_int(0, 4)];
		}
		style.blend = (enum raster_blend)rnd_int(0, RASTER_BLEND_COUNT - 1);
		style.color = colour();
		random_mask(m, (size_t)mw * (size_t)mh);
		fill_random(px, W * H);
		memcpy(before, px, sizeof(px));
		memset(st, 0, sizeof(st));
		memset(stb, 0, sizeof(stb));
		for (int j = 0; j < H; j++)
			memcpy(big + (size_t)(j + M) * BW + M, px + j * W, W * sizeof(uint32_t));
		if (target)
			s.target = &ts, b.target = &tb;
		CHECK(raster_draw_coverage(ctx, &s, &mask, x, y, &style) == 0, "clipped");
		if (!away)
			CHECK(raster_draw_coverage(ctx, &b, &mask, x + M, y + M, &style) == 0, "whole");
		memcpy(stw, st, sizeof(st));

		int wrong = 0;

		for (int j = 0; j < H; j++)
			for (int i = 0; i < W; i++) {
				bool in = i >= clip.x0 && i < clip.x1 && j >= clip.y0 && j < clip.y1 && !away;
				uint32_t want = in ? big[(size_t)(j + M) * BW + i + M] : before[j * W + i];
				uint8_t want_st = in ? stb[(size_t)(j + M) * BW + i + M] : 0;

				wrong += px[j * W + i] != want || (target && stw[j * W + i] != want_st);
			}
		CHECK(!wrong, "case %d: %dx%d at %d,%d clip %d,%d-%d,%d: %d pixels wrong", k, mw, mh,
		      x, y, clip.x0, clip.y0, clip.x1, clip.y1, wrong);
	}
}

/*
 * Opaque white onto black at coverage c gives c in every colour channel;
 * any colour under SRC_OVER within raster.h's 1.5/255 of the formula in
 * double, s' = c s, d = s' + d (1 - a_s'), s the colour premultiplied.
 */
static void test_src_over_against_the_formula(void)
{
	enum { W = 64, H = 16 };
	static uint32_t px[W * H], bg[W * H];
	static uint8_t m[W * H];
	struct raster_mask mask = {m, W, H, W};
	struct raster_surface s = {px, W, H, W, {0, 0, W, H}, NULL};
	struct raster_style style = raster_style_default();
	double worst = 0;
	int white = 0;

	random_mask(m, sizeof(m));
	for (int i = 0; i < W * H; i++)
		px[i] = 0xff000000u;
	CHECK(raster_draw_coverage(ctx, &s, &mask, 0, 0, &style) == 0, "white");
	for (int i = 0; i < W * H; i++)
		white += px[i] != (0xff000000u | m[i] * 0x010101u);
	CHECK(!white, "%d pixels are not their coverage", white);
	for (int k = 0; k < 40; k++) {
		style.color = colour();
		random_mask(m, sizeof(m));
		fill_random(bg, W * H);
		memcpy(px, bg, sizeof(px));
		CHECK(raster_draw_coverage(ctx, &s, &mask, 0, 0, &style) == 0, "draw");

		double sa = (style.color >> 24) / 255.0;

		for (int i = 0; i < W * H; i++) {
			double c = m[i] / 255.0, as = c * sa;

			for (int ch = 0; ch < 4; ch++) {
				/* the premultiplied colour, each channel rounded once */
				double sc = ch == 3 ? sa
						    : floor((style.color >> 8 * ch & 255) * sa + 0.5) / 255;
				double d = (bg[i] >> 8 * ch & 255) / 255.0;
				double want = c * sc + d * (1 - as);

				worst = fmax(worst, fabs((px[i] >> 8 * ch & 255) - 255 * want));
			}
		}
	}
	printf("#   SRC_OVER against the formula: max %.3f/255\n", worst);
	CHECK(worst <= 1.5, "SRC_OVER off by %.3f/255", worst);
}

/* Every refusal draws nothing: pixels, stencil and mask out as they were. */
static void test_refusals_draw_nothing(void)
{
	enum { W = 20, H = 20 };
	static uint32_t px[W * H], copy[W * H];
	static uint8_t m[10 * 10], st[W * H];
	struct raster_mask mask = {m, 10, 10, 10}, bad;
	struct raster_surface s = {px, W, H, W, {0, 0, W, H}, NULL}, sb;
	struct raster_style style = raster_style_default();
	struct raster_stencil_test test = {RASTER_STENCIL_ALWAYS, 0, 0xff, RASTER_STENCIL_KEEP,
					   RASTER_STENCIL_INCR, 0xff};
	struct raster_stencil sst = {st, W, H, W};
	struct raster_target t = {&sst, &test, NULL, NULL, 0, false};

	memset(m, 200, sizeof(m));
	memset(st, 0, sizeof(st));
	fill_random(px, W * H);
	memcpy(copy, px, sizeof(px));
	CHECK(raster_draw_coverage(NULL, &s, &mask, 0, 0, &style) == -EINVAL, "NULL ctx");
	CHECK(raster_draw_coverage(ctx, NULL, &mask, 0, 0, &style) == -EINVAL, "NULL surface");
	CHECK(raster_draw_coverage(ctx, &s, NULL, 0, 0, &style) == -EINVAL, "NULL mask");
	CHECK(raster_draw_coverage(ctx, &s, &mask, 0, 0, NULL) == -EINVAL, "NULL style");
	bad = mask, bad.a = NULL;
	CHECK(raster_draw_coverage(ctx, &s, &bad, 0, 0, &style) == -EINVAL, "mask bytes NULL");
	bad = mask, bad.width = 0;
	CHECK(raster_draw_coverage(ctx, &s, &bad, 0, 0, &style) == -EINVAL, "width 0");
	bad = mask, bad.height = -1;
	CHECK(raster_draw_coverage(ctx, &s, &bad, 0, 0, &style) == -EINVAL, "height < 0");
	bad = mask, bad.stride = 9;
	CHECK(raster_draw_coverage(ctx, &s, &bad, 0, 0, &style) == -EINVAL, "stride < width");
	bad = mask, bad.width = RASTER_MAX_DIM + 1, bad.stride = RASTER_MAX_DIM + 1;
	CHECK(raster_draw_coverage(ctx, &s, &bad, 0, 0, &style) == -EINVAL, "too wide");
	style.blend = RASTER_BLEND_COUNT;
	CHECK(raster_draw_coverage(ctx, &s, &mask, 0, 0, &style) == -EINVAL, "blend");
	style = raster_style_default();
	style.aa = RASTER_AA_COUNT;
	CHECK(raster_draw_coverage(ctx, &s, &mask, 0, 0, &style) == -EINVAL, "aa");
	style = raster_style_default();
	sb = s, sb.stride = W - 1;
	CHECK(raster_draw_coverage(ctx, &sb, &mask, 0, 0, &style) == -EINVAL, "surface stride");
	sb = s, sb.pixels = NULL;
	CHECK(raster_draw_coverage(ctx, &sb, &mask, 0, 0, &style) == -EINVAL, "surface pixels");

	/* a bad target, and a good one whose scratch would pass ctx's limit */
	struct raster_stencil_test wild = test;

	wild.func = RASTER_STENCIL_FUNC_COUNT;
	t.stencil_test = &wild;
	s.target = &t;
	CHECK(raster_draw_coverage(ctx, &s, &mask, 0, 0, &style) == -EINVAL, "bad target");
	t.stencil_test = &test;

	struct raster_ctx *small = raster_ctx_create();

	raster_ctx_set_limit(small, 1000);
	CHECK(raster_draw_coverage(small, &s, &mask, 0, 0, &style) == -E2BIG, "scratch limit");
	raster_ctx_destroy(small);

	int sum = 0;

	for (int i = 0; i < W * H; i++)
		sum += st[i];
	CHECK(!memcmp(px, copy, sizeof(px)) && !sum, "something was drawn");

	/* within the limits, drawn */
	CHECK(raster_draw_coverage(ctx, &s, &mask, 5, 5, &style) == 0, "good");
	CHECK(st[5 * W + 5] == 1 && st[4 * W + 4] == 0, "the stencil written where it covers");
}

/*
 * raster_draw_coverages of a batch of overlapping masks (random sizes and
 * places, some partly or wholly off the surface and its clip) draws what
 * raster_draw_coverage of each in the batch's order draws: pixels,
 * stencil and mask out, every operator, every kind of target and none.
 * A bad mask among them, or none where n asks for some, is refused before
 * anything is drawn; no masks draw nothing.
 */
static void test_batch_is_each_in_order(void)
{
	enum { W = 45, H = 29, N = 12, MW = 20, MH = 11 };
	static uint32_t pa[W * H], pb[W * H];
	static uint8_t sa[W * H], sb[W * H], ca[W * H], oa[W * H], ob[W * H], m[N][MW * MH];
	struct raster_placed_mask batch[N];
	int bad = 0;

	for (int k = 0; k < 2000; k++) {
		struct raster_style style = raster_style_default();
		struct raster_rect clip = {rnd_int(-2, W / 3), rnd_int(-2, H / 3),
					   rnd_int(2 * W / 3, W + 2), rnd_int(2 * H / 3, H + 2)};
		struct raster_surface a = {pa, W, H, W, clip, NULL}, b = a;
		uint32_t n = (uint32_t)rnd_int(0, N);
		struct targets ta, tb;
		int kind = k % 17;	/* 16: no target */

		b.pixels = pb;
		for (uint32_t i = 0; i < n; i++) {
			int32_t mw = rnd_int(1, MW), mh = rnd_int(1, MH);
			struct raster_mask mask = {m[i], mw, mh, mw + rnd_int(0, MW - mw)};

			random_mask(m[i], sizeof(m[i]));
			batch[i] = (struct raster_placed_mask){mask, rnd_int(-mw - 2, W + 2),
							       rnd_int(-mh - 2, H + 2)};
		}
		style.blend = k % 2 ? RASTER_BLEND_SRC_OVER
				    : (enum raster_blend)rnd_int(0, RASTER_BLEND_COUNT - 1);
		style.color = colour();
		fill_random(pa, W * H);
		memcpy(pb, pa, sizeof(pa));
		twin_targets(&a, &b, &ta, &tb, sa, sb, ca, oa, ob, kind, true);
		CHECK(raster_draw_coverages(ctx, &a, batch, n, &style) == 0, "batch");
		for (uint32_t i = 0; i < n; i++)
			CHECK(raster_draw_coverage(ctx, &b, &batch[i].mask, batch[i].x, batch[i].y,
						   &style) == 0, "one");
		if (memcmp(pa, pb, sizeof(pa)) || (kind < 16 && (memcmp(sa, sb, sizeof(sa)) ||
								 memcmp(oa, ob, sizeof(oa))))) {
			CHECK(bad < 5, "case %d: %u masks, blend %d, target %d, colour %08x", k, n,
			      style.blend, kind, style.color);
			bad++;
		}
	}
	CHECK(!bad, "%d cases differ", bad);

	struct raster_surface s = {pa, W, H, W, {0, 0, W, H}, NULL};
	struct raster_style style = raster_style_default();

	for (uint32_t i = 0; i < 3; i++)
		batch[i] = (struct raster_placed_mask){{m[i], MW, MH, MW}, 3 * (int32_t)i, 2};
	memset(m[0], 255, sizeof(m[0]));
	fill_random(pa, W * H);
	memcpy(pb, pa, sizeof(pa));
	batch[2].mask.stride = MW - 1;
	CHECK(raster_draw_coverages(ctx, &s, batch, 3, &style) == -EINVAL, "a bad last mask");
	CHECK(raster_draw_coverages(ctx, &s, NULL, 2, &style) == -EINVAL, "NULL masks");
	CHECK(raster_draw_coverages(NULL, &s, batch, 2, &style) == -EINVAL, "NULL ctx");
	CHECK(raster_draw_coverages(ctx, &s, NULL, 0, &style) == 0, "no masks");
	CHECK(!memcmp(pa, pb, sizeof(pa)), "something was drawn");
	CHECK(raster_draw_coverages(ctx, &s, batch, 2, &style) == 0 && memcmp(pa, pb, sizeof(pa)),
	      "the good ones drawn");
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_equals_polygon_fill_of_the_same_shape);
	RUN(test_each_pixel_is_the_fill_at_its_coverage);
	RUN(test_clipped_is_cut_unclipped);
	RUN(test_blit_is_the_formula_of_each_pixel);
	RUN(test_src_over_against_the_formula);
	RUN(test_refusals_draw_nothing);
	RUN(test_batch_is_each_in_order);
	raster_ctx_destroy(ctx);
	return check_done();
}
