// SPDX-License-Identifier: MIT
/*
 * The rasterizer's scratch memory: what it holds is counted, a limit stops
 * its growth with -E2BIG before anything is drawn, and a trim gives it back.
 */
#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "raster.h"

#define SIDE 64
#define NPTS 20000

static uint32_t pixels[SIDE * SIDE];

static struct raster_surface surface(void)
{
	memset(pixels, 0, sizeof(pixels));
	return (struct raster_surface){pixels, SIDE, SIDE, SIDE, raster_rect_of_size(SIDE, SIDE), NULL};
}

/* A star of NPTS points around the surface's centre: many edges, all of them visible. */
static struct raster_point *star(void)
{
	struct raster_point *p = malloc(NPTS * sizeof(*p));

	for (uint32_t i = 0; i < NPTS; i++) {
		double a = 2 * M_PI * i / NPTS, r = i % 2 ? 30 : 5;

		p[i] = (struct raster_point){32 + r * cos(a), 32 + r * sin(a)};
	}
	return p;
}

static bool all_zero(void)
{
	for (size_t i = 0; i < SIDE * SIDE; i++) {
		if (pixels[i])
			return false;
	}
	return true;
}

static void scratch_is_counted_and_trimmed(void)
{
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_surface s = surface();
	struct raster_style st = raster_style_default();
	struct raster_point *p = star();
	uint32_t n = NPTS;

	CHECK(raster_ctx_bytes(ctx) == 0, "a new context holds %zu bytes", raster_ctx_bytes(ctx));
	CHECK(raster_fill_polygon(ctx, &s, p, &n, 1, &st) == 0, "the star is drawn");
	CHECK(raster_ctx_bytes(ctx) >= NPTS * 8, "%zu bytes of scratch for %u points",
	      raster_ctx_bytes(ctx), NPTS);
	raster_ctx_trim(ctx, 0);
	CHECK(raster_ctx_bytes(ctx) == 0, "trimmed to nothing: %zu bytes", raster_ctx_bytes(ctx));
	CHECK(raster_fill_polygon(ctx, &s, p, &n, 1, &st) == 0, "drawn again after the trim");
	free(p);
	raster_ctx_destroy(ctx);
}

static void limit_refuses_before_drawing(void)
{
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_surface s = surface();
	struct raster_style st = raster_style_default();
	struct raster_point *p = star();
	uint32_t n = NPTS;

	raster_ctx_set_limit(ctx, 64 << 10);
	CHECK(raster_fill_polygon(ctx, &s, p, &n, 1, &st) == -E2BIG, "over the limit: -E2BIG");
	CHECK(all_zero(), "nothing drawn");
	CHECK(raster_ctx_bytes(ctx) <= 64 << 10, "%zu bytes held under a 64 KiB limit",
	      raster_ctx_bytes(ctx));
	st.line_width = 3;
	CHECK(raster_stroke_polyline(ctx, &s, p, NPTS, true, &st) == -E2BIG,
	      "a stroke over the limit: -E2BIG");
	CHECK(raster_ctx_points(ctx, 1 << 20) == NULL, "points over the limit: none");
	CHECK(raster_ctx_room(ctx, 16 << 20) == NULL, "room over the limit: none");
	CHECK(raster_ctx_points(ctx, SIZE_MAX / 8) == NULL, "a point count whose bytes overflow: none");
	raster_ctx_set_limit(ctx, SIZE_MAX);
	CHECK(raster_ctx_room(ctx, 1000) == (void *)raster_ctx_points(ctx, 10),
	      "room and points are one buffer");
	CHECK((uintptr_t)raster_ctx_room(ctx, 24) % _Alignof(max_align_t) == 0,
	      "room aligned for any type");
	CHECK(raster_fill_polygon(ctx, &s, p, &n, 1, &st) == 0, "drawn once the limit is lifted");
	raster_ctx_set_limit(ctx, raster_ctx_bytes(ctx) / 2);
	CHECK(raster_ctx_points(ctx, 1 << 20) == NULL, "a limit below what is held stops growth");
	CHECK(!all_zero(), "and something is drawn");
	free(p);
	raster_ctx_destroy(ctx);
}

int main(void)
{
	RUN(scratch_is_counted_and_trimmed);
	RUN(limit_refuses_before_drawing);
	return check_done();
}
