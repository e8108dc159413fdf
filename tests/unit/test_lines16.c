// SPDX-License-Identifier: MIT
/*
 * raster_draw_lines16: integer ends draw exactly the pixels of the same
 * values as doubles through raster_draw_lines, on every path (the aliased
 * hairline's own, storing opaque, blending translucent, under another
 * operator; exact AA, wide, and through a target, which widen the points
 * first), with ends inside the clip, on its and the surface's edges, one
 * past them, and at the extremes -32768 and 32767; bad input (a bad style,
 * NULL ends, no context where one is needed) is refused and draws nothing.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "raster.h"

#define W 97
#define H 83
#define N 600
#define BACKGROUND 0xff203040u

static uint32_t wide[W * H], narrow[W * H];
static struct raster_point ends[2 * N];
static struct raster_point16 ends16[2 * N];

static uint32_t rnd(void)
{
	static uint32_t x = 0x16a5f491u;

	x ^= x << 13;
	x ^= x >> 17;
	x ^= x << 5;
	return x;
}

/* Mostly in and around the surface; its edges and the clip's; sometimes an extreme. */
static int16_t coord(int size, int clip0, int clip1)
{
	static const int16_t far[] = {-32768, 32767, -32767, 32766};
	int edges[] = {0, -1, size, size - 1, clip0, clip0 - 1, clip1, clip1 - 1};

	switch (rnd() % 12) {
	case 0:
		return far[rnd() % 4];
	case 1:
	case 2:
		return (int16_t)edges[rnd() % 8];
	default:
		return (int16_t)((int)(rnd() % (unsigned)(size + 30)) - 15);
	}
}

static void make_lines(void)
{
	for (int i = 0; i < 2 * N; i++) {
		ends16[i] = (struct raster_point16){coord(W, 5, W - 7), coord(H, 3, H - 4)};
		if (i % 2 && rnd() % 2) /* short ones, the x11perf kind */
			ends16[i] = (struct raster_point16){
				(int16_t)(ends16[i - 1].x + (int)(rnd() % 25) - 12),
				(int16_t)(ends16[i - 1].y + (int)(rnd() % 25) - 12)};
		if (i % 83 == 1)
			ends16[i] = ends16[i - 1]; /* a point */
		ends[i] = (struct raster_point){ends16[i].x, ends16[i].y};
	}
}

static struct raster_surface surface(uint32_t *px)
{
	for (int i = 0; i < W * H; i++)
		px[i] = BACKGROUND;
	return (struct raster_surface){px, W, H, W, {5, 3, W - 7, H - 4}, NULL};
}

static void compare(struct raster_ctx *ctx, enum raster_aa aa, double width, uint32_t argb,
		    enum raster_blend op, bool target, const char *what)
{
	struct raster_style st = raster_style_default();
	struct raster_surface a = surface(wide), b = surface(narrow);
	struct raster_target t = {0};
	int differ = 0, drawn = 0;

	st.aa = aa;
	st.line_width = width;
	st.color = argb;
	st.blend = op;
	if (target)
		a.target = b.target = &t;
	CHECK(raster_draw_lines(ctx, &a, ends, N, &st) == 0, "%s: doubles", what);
	CHECK(raster_draw_lines16(ctx, &b, ends16, N, &st) == 0, "%s: int16", what);
	for (int i = 0; i < W * H; i++) {
		differ += wide[i] != narrow[i];
		drawn += wide[i] != BACKGROUND;
	}
	CHECK(drawn > W * H / 10, "%s: only %d pixels drawn", what, drawn);
	CHECK(differ == 0, "%s: %d pixels differ", what, differ);
}

static void test_int16_equals_doubles(void)
{
	struct raster_ctx *ctx = raster_ctx_create();

	CHECK(ctx, "context");
	if (!ctx)
		return;
	compare(ctx, RASTER_AA_NONE, 0, 0xffe0c060u, RASTER_BLEND_SRC_OVER, false, "opaque hairlines");
	compare(ctx, RASTER_AA_NONE, 1, 0x9060c0e0u, RASTER_BLEND_SRC_OVER, false,
		"translucent hairlines");
	compare(ctx, RASTER_AA_NONE, 0, 0x9060c0e0u, RASTER_BLEND_ADD, false, "hairlines, ADD");
	compare(ctx, RASTER_AA_EXACT, 0, 0x9060c0e0u, RASTER_BLEND_SRC_OVER, false,
		"exact hairlines");
	compare(ctx, RASTER_AA_EXACT, 2.5, 0x9060c0e0u, RASTER_BLEND_SRC_OVER, false,
		"exact, width 2.5");
	compare(ctx, RASTER_AA_NONE, 3, 0xffe0c060u, RASTER_BLEND_SRC_OVER, false,
		"aliased, width 3");
	compare(ctx, RASTER_AA_NONE, 0, 0x9060c0e0u, RASTER_BLEND_SRC_OVER, true,
		"hairlines through a target");
	raster_ctx_destroy(ctx);
}

static void test_bad_input_draws_nothing(void)
{
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_style st = raster_style_default();
	struct raster_surface s = surface(narrow);
	bool clean = true;

	CHECK(ctx, "context");
	if (!ctx)
		return;
	st.aa = RASTER_AA_COUNT;
	CHECK(raster_draw_lines16(ctx, &s, ends16, N, &st) == -EINVAL, "bad aa");
	st.aa = RASTER_AA_NONE;
	st.blend = RASTER_BLEND_COUNT;
	CHECK(raster_draw_lines16(ctx, &s, ends16, N, &st) == -EINVAL, "bad operator");
	st.blend = RASTER_BLEND_SRC_OVER;
	CHECK(raster_draw_lines16(ctx, &s, NULL, 3, &st) == -EINVAL, "NULL ends");
	CHECK(raster_draw_lines16(ctx, NULL, ends16, N, &st) == -EINVAL, "NULL surface");
	st.aa = RASTER_AA_EXACT;
	CHECK(raster_draw_lines16(NULL, &s, ends16, N, &st) == -EINVAL, "exact without a context");
	s.stride = W - 1;
	CHECK(raster_draw_lines16(ctx, &s, ends16, N, &st) == -EINVAL, "bad surface");
	for (int i = 0; i < W * H; i++)
		clean &= narrow[i] == BACKGROUND;
	CHECK(clean, "a refused batch drew");
	s.stride = W;
	st.aa = RASTER_AA_NONE;
	CHECK(raster_draw_lines16(NULL, &s, NULL, 0, &st) == 0, "an empty batch");
	CHECK(raster_draw_lines16(NULL, &s, ends16, N, &st) == 0, "hairlines need no context");
	raster_ctx_destroy(ctx);
}

int main(void)
{
	make_lines();
	RUN(test_int16_equals_doubles);
	RUN(test_bad_input_draws_nothing);
	return check_done();
}
