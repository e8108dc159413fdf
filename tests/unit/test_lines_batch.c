// SPDX-License-Identifier: MIT
/*
 * raster_draw_lines: a batch draws exactly the pixels of the same lines
 * drawn one by one with raster_draw_line (aliased, exact AA, wide; inside
 * the clip, crossing it, far outside it, degenerate), translucent so that
 * the order shows; a batch with one bad point or a bad style draws nothing.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "raster.h"

#define W 97
#define H 83
#define N 400

static uint32_t one[W * H], batch[W * H];
static struct raster_point ends[2 * N];

static uint32_t rnd(void)
{
	static uint32_t x = 0x2545f491u;

	x ^= x << 13;
	x ^= x >> 17;
	x ^= x << 5;
	return x;
}

static double coord(double lo, double hi)
{
	return lo + (hi - lo) * (rnd() % 100000) / 100000.0 + (rnd() % 4) / 256.0;
}

/* Mostly short lines inside, some crossing the clip, some far away or points. */
static void make_lines(void)
{
	for (int i = 0; i < N; i++) {
		struct raster_point a = {coord(-10, W + 10), coord(-10, H + 10)};
		double len = i % 5 ? 12 : 80, t = coord(0, 6.3);
		struct raster_point b = {a.x + len * cos(t), a.y + len * sin(t)};

		if (i % 37 == 0)
			b = (struct raster_point){i % 2 ? 3e9 : -1e25, coord(-1e6, 1e6)};
		if (i % 41 == 0)
			b = a;
		ends[2 * i] = a;
		ends[2 * i + 1] = b;
	}
}

static struct raster_surface surface(uint32_t *px)
{
	for (int i = 0; i < W * H; i++)
		px[i] = 0xff203040u;
	return (struct raster_surface){px, W, H, W, {5, 3, W - 7, H - 4}, NULL};
}

static void compare(struct raster_ctx *ctx, enum raster_aa aa, double width, const char *what)
{
	struct raster_style st = raster_style_default();
	struct raster_surface a = surface(one), b = surface(batch);
	int err = 0, differ = 0, drawn = 0;

	st.aa = aa;
	st.line_width = width;
	st.color = 0x9060c0e0u;
	for (int i = 0; i < N && !err; i++)
		err = raster_draw_line(ctx, &a, ends[2 * i], ends[2 * i + 1], &st);
	CHECK(err == 0, "%s: one by one: %d", what, err);
	CHECK(raster_draw_lines(ctx, &b, ends, N, &st) == 0, "%s: batch", what);
	for (int i = 0; i < W * H; i++) {
		differ += one[i] != batch[i];
		drawn += one[i] != 0xff203040u;
	}
	CHECK(drawn > W * H / 10, "%s: only %d pixels drawn", what, drawn);
	CHECK(differ == 0, "%s: %d pixels differ", what, differ);
}

static void test_batch_equals_one_by_one(void)
{
	struct raster_ctx *ctx = raster_ctx_create();

	CHECK(ctx, "context");
	if (!ctx)
		return;
	compare(ctx, RASTER_AA_NONE, 0, "aliased hairlines");
	compare(ctx, RASTER_AA_EXACT, 0, "exact hairlines");
	compare(ctx, RASTER_AA_EXACT, 2.5, "exact, width 2.5");
	compare(ctx, RASTER_AA_NONE, 3, "aliased, width 3");
	raster_ctx_destroy(ctx);
}

static void test_bad_input_draws_nothing(void)
{
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_style st = raster_style_default();
	struct raster_surface s = surface(batch);
	struct raster_point bad[2 * N];
	bool clean = true;

	CHECK(ctx, "context");
	if (!ctx)
		return;
	st.aa = RASTER_AA_NONE;
	memcpy(bad, ends, sizeof(bad));
	bad[2 * N - 1].y = NAN;
	CHECK(raster_draw_lines(ctx, &s, bad, N, &st) == -EINVAL, "NaN in the last line");
	bad[2 * N - 1].y = 0;
	bad[0].x = -INFINITY;
	CHECK(raster_draw_lines(ctx, &s, bad, N, &st) == -EINVAL, "-Inf in the first line");
	st.aa = RASTER_AA_COUNT;
	CHECK(raster_draw_lines(ctx, &s, ends, N, &st) == -EINVAL, "bad style");
	for (int i = 0; i < W * H; i++)
		clean &= batch[i] == 0xff203040u;
	CHECK(clean, "a refused batch drew");
	st.aa = RASTER_AA_NONE;
	CHECK(raster_draw_lines(ctx, &s, NULL, 0, &st) == 0, "an empty batch");
	raster_ctx_destroy(ctx);
}

int main(void)
{
	make_lines();
	RUN(test_batch_equals_one_by_one);
	RUN(test_bad_input_draws_nothing);
	return check_done();
}
