// SPDX-License-Identifier: MIT
/*
 * raster_fill_polygon16: integer points fill exactly the pixels of the
 * same values as doubles through raster_fill_polygon, on every path (the
 * small contour inside the clip taken without doubles, in every AA mode,
 * both rules, storing opaque, blending translucent, under another
 * operator, by the tessellating method; contours that repeat points or
 * touch the clip's border, which go through the emitter; contours across
 * or outside the clip, of more than 8 points or several, and through a
 * target, which widen the points first), with points inside the clip, on
 * its and the surface's edges, one past them, and at the extremes -32768
 * and 32767; the same for a batch (raster_fill_polygons16); bad input is
 * refused as raster_fill_polygon refuses it.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "raster.h"

#define W 61
#define H 53
#define N 400	/* polygons */
#define MOST 12 /* points a contour */
#define BACKGROUND 0xff203040u

static uint32_t wide[W * H], narrow[W * H];
static struct raster_point pts[N * 2 * MOST];
static struct raster_point16 pts16[N * 2 * MOST];
static uint32_t counts[N * 2], ncontours[N];

static uint32_t rnd(void)
{
	static uint32_t x = 0x2c1b3c6du;

	x ^= x << 13;
	x ^= x >> 17;
	x ^= x << 5;
	return x;
}

/* The clip and the surface's edges, one past them, sometimes an extreme. */
static int16_t edge(int size, int clip0, int clip1)
{
	static const int16_t far[] = {-32768, 32767, -32767, 32766};
	int edges[] = {0, -1, size, size + 1, clip0, clip0 - 1, clip1, clip1 + 1};

	return rnd() % 5 ? (int16_t)edges[rnd() % 8] : far[rnd() % 4];
}

/*
 * Polygon i: most of them small, in the clip (x11perf's triangles and
 * their like); some with a point on an edge, repeated or collinear; some
 * of many points or two contours.
 */
static uint32_t make_polygon(uint32_t i, struct raster_point16 *p)
{
	uint32_t kind = rnd() % 10, nc = kind == 9 ? 2 : 1, total = 0;
	int cx = 8 + (int)(rnd() % (W - 16)), cy = 6 + (int)(rnd() % (H - 12));

	ncontours[i] = nc;
	for (uint32_t k = 0; k < nc; k++) {
		uint32_t n = kind >= 8 ? 3 + rnd() % (MOST - 2) : 3 + (kind < 5 ? 0 : rnd() % 6);
		int r = kind == 7 ? 40 : 6;

		for (uint32_t j = 0; j < n; j++) {
			struct raster_point16 *q = &p[total + j];

			q->x = (int16_t)(cx + (int)(rnd() % (unsigned)(2 * r + 1)) - r);
			q->y = (int16_t)(cy + (int)(rnd() % (unsigned)(2 * r + 1)) - r);
			if (kind == 6 && j == 1)
				*q = q[-1]; /* a repeated point */
			if (kind == 6 && j == 2 && rnd() % 2)
				*q = (struct raster_point16){(int16_t)(2 * q[-1].x - q[-2].x),
							     (int16_t)(2 * q[-1].y - q[-2].y)};
			if (kind == 7 && rnd() % 3 == 0)
				q->x = edge(W, 4, W - 5);
			if (kind == 7 && rnd() % 3 == 0)
				q->y = edge(H, 3, H - 4);
		}
		counts[2 * i + k] = n;
		total += n;
	}
	return total;
}

static void make_polygons(void)
{
	struct raster_point16 *p = pts16;

	for (uint32_t i = 0; i < N; i++)
		p += make_polygon(i, p);
	for (size_t i = 0; i < (size_t)(p - pts16); i++)
		pts[i] = (struct raster_point){pts16[i].x, pts16[i].y};
}

static struct raster_surface surface(uint32_t *px)
{
	for (int i = 0; i < W * H; i++)
		px[i] = BACKGROUND;
	return (struct raster_surface){px, W, H, W, {4, 3, W - 5, H - 4}, NULL};
}

static void compare(struct raster_ctx *ctx, const struct raster_style *st, bool target,
		    const char *what)
{
	struct raster_surface a = surface(wide), b = surface(narrow);
	struct raster_target t = {0};
	size_t at = 0;
	int differ = 0, drawn = 0, errs = 0;

	if (target)
		a.target = b.target = &t;
	for (uint32_t i = 0; i < N; i++) {
		errs += raster_fill_polygon(ctx, &a, pts + at, counts + 2 * i, ncontours[i], st) !=
			0;
		errs += raster_fill_polygon16(ctx, &b, pts16 + at, counts + 2 * i, ncontours[i],
					      st) != 0;
		for (uint32_t k = 0; k < ncontours[i]; k++)
			at += counts[2 * i + k];
	}
	for (int i = 0; i < W * H; i++) {
		differ += wide[i] != narrow[i];
		drawn += wide[i] != BACKGROUND;
	}
	CHECK(errs == 0, "%s: %d calls failed", what, errs);
	CHECK(drawn > W * H / 4, "%s: only %d pixels drawn", what, drawn);
	CHECK(differ == 0, "%s: %d pixels differ", what, differ);
}

static void test_int16_equals_doubles(void)
{
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_style st = raster_style_default();

	CHECK(ctx, "context");
	if (!ctx)
		return;
	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		char what[32];

		st.aa = (enum raster_aa)aa;
		st.color = aa % 2 ? 0x9060c0e0u : 0xffe0c060u;
		st.rule = (enum raster_fill_rule)(aa / 2 % 2);
		snprintf(what, sizeof(what), "aa mode %d", aa);
		compare(ctx, &st, false, what);
	}
	st = raster_style_default();
	st.color = 0x9060c0e0u;
	st.blend = RASTER_BLEND_ADD;
	compare(ctx, &st, false, "aliased, ADD");
	st.blend = RASTER_BLEND_SRC_OVER;
	st.method = RASTER_METHOD_TESSELLATE;
	compare(ctx, &st, false, "aliased, tessellated");
	st.aa = RASTER_AA_EXACT;
	compare(ctx, &st, false, "exact, tessellated");
	st = raster_style_default();
	st.color = 0x9060c0e0u;
	compare(ctx, &st, true, "aliased through a target");
	st.aa = RASTER_AA_EXACT;
	compare(ctx, &st, true, "exact through a target");
	raster_ctx_destroy(ctx);
}

/*
 * raster_fill_polygons16 of the one-contour polygons in one batch draws
 * what raster_fill_polygons draws of the same doubles, with and without
 * a target, and counts them all drawn (drawn may be NULL).
 */
static void test_batch_equals_doubles(void)
{
	static struct raster_point one[N * MOST];
	static struct raster_point16 one16[N * MOST];
	static uint32_t one_counts[N];
	struct raster_ctx *ctx = raster_ctx_create();
	uint32_t n = 0, total = 0;
	size_t at = 0;

	CHECK(ctx, "context");
	if (!ctx)
		return;
	for (uint32_t i = 0; i < N; i++) {
		uint32_t k = counts[2 * i];

		if (ncontours[i] == 1) {
			memcpy(one + total, pts + at, k * sizeof(*one));
			memcpy(one16 + total, pts16 + at, k * sizeof(*one16));
			one_counts[n++] = k;
			total += k;
		}
		at += k + (ncontours[i] == 2 ? counts[2 * i + 1] : 0);
	}
	for (int k = 0; k < 4; k++) {
		struct raster_style st = raster_style_default();
		struct raster_surface a = surface(wide), b = surface(narrow);
		struct raster_target t = {0};
		uint32_t da = 0, db = 0;
		int ea, eb, differ = 0;

		st.aa = k % 2 ? RASTER_AA_EXACT : RASTER_AA_NONE;
		st.color = 0x9060c0e0u;
		if (k >= 2)
			a.target = b.target = &t;
		ea = raster_fill_polygons(ctx, &a, one, one_counts, n, &st, &da);
		eb = raster_fill_polygons16(ctx, &b, one16, one_counts, n, &st,
					    k == 3 ? NULL : &db);
		for (int i = 0; i < W * H; i++)
			differ += wide[i] != narrow[i];
		CHECK(ea == 0 && eb == 0 && da == n && (k == 3 || db == n),
		      "batch %d: errors %d, %d, drawn %u, %u of %u", k, ea, eb, da, db, n);
		CHECK(differ == 0, "batch %d: %d pixels differ", k, differ);
	}
	CHECK(n > N / 2, "only %u polygons in the batch", n);
	struct raster_surface s = surface(wide);
	struct raster_style st = raster_style_default();

	CHECK(raster_fill_polygons16(NULL, &s, one16, one_counts, n, &st, NULL) == -EINVAL,
	      "a batch without a context refused");
	raster_ctx_destroy(ctx);
}

/* Each refusal as raster_fill_polygon's of the same doubles, and nothing drawn. */
static void test_bad_input_refused_alike(void)
{
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_style st = raster_style_default(), bad = st;
	struct raster_surface s = surface(narrow), odd = s;
	struct raster_point16 t16[3] = {{10, 10}, {30, 12}, {20, 30}};
	struct raster_point t[3] = {{10, 10}, {30, 12}, {20, 30}};
	uint32_t three = 3;
	bool clean = true;

	CHECK(ctx, "context");
	if (!ctx)
		return;
	bad.aa = RASTER_AA_COUNT;
	odd.stride = W - 1;
	CHECK(raster_fill_polygon16(ctx, &s, t16, &three, 1, &bad) == -EINVAL &&
		      raster_fill_polygon(ctx, &s, t, &three, 1, &bad) == -EINVAL,
	      "bad aa");
	CHECK(raster_fill_polygon16(ctx, &odd, t16, &three, 1, &st) == -EINVAL &&
		      raster_fill_polygon(ctx, &odd, t, &three, 1, &st) == -EINVAL,
	      "bad surface");
	CHECK(raster_fill_polygon16(NULL, &s, t16, &three, 1, &st) == -EINVAL &&
		      raster_fill_polygon(NULL, &s, t, &three, 1, &st) == -EINVAL,
	      "no context");
	CHECK(raster_fill_polygon16(ctx, NULL, t16, &three, 1, &st) == -EINVAL, "NULL surface");
	CHECK(raster_fill_polygon16(ctx, &s, NULL, &three, 1, &st) == -EINVAL &&
		      raster_fill_polygon(ctx, &s, NULL, &three, 1, &st) == -EINVAL,
	      "NULL points");
	CHECK(raster_fill_polygon16(ctx, &s, t16, NULL, 1, &st) == -EINVAL &&
		      raster_fill_polygon(ctx, &s, t, NULL, 1, &st) == -EINVAL,
	      "NULL counts");
	for (int i = 0; i < W * H; i++)
		clean &= narrow[i] == BACKGROUND;
	CHECK(clean, "a refused polygon drew");
	CHECK(raster_fill_polygon16(ctx, &s, NULL, NULL, 0, &st) == 0 &&
		      raster_fill_polygon(ctx, &s, NULL, NULL, 0, &st) == 0,
	      "no contours");
	raster_ctx_destroy(ctx);
}

int main(void)
{
	make_polygons();
	RUN(test_int16_equals_doubles);
	RUN(test_batch_equals_doubles);
	RUN(test_bad_input_refused_alike);
	return check_done();
}
