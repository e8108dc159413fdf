/* SPDX-License-Identifier: MIT */
/*
 * The exact fill's vertices in 22.10 fixed point (1/1024 px, the size of
 * its cells): slivers stay within the 8-bit rounding of the exact area
 * oracle, and surfaces of the largest side, with vertices at the far end
 * of the fixed-point range or far outside it, neither overflow nor wrap.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "../check.h"
#include "../oracle/oracle.h"
#include "raster.h"

#define PI 3.14159265358979323846
#define WHITE 0xffffffffu
#define BLACK 0xff000000u
/* 8-bit rounding (1/2) plus what snapping to 1/1024 px may add. */
#define FINE_MAX 1.0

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

/* Max error (1/255) of the exact fill of p, white on black, against the area oracle. */
static struct oracle_error exact_error(int w, int h, const struct raster_point *p, uint32_t n,
				       enum raster_fill_rule rule)
{
	struct raster_surface s = { malloc(sizeof(uint32_t) * (size_t)w * (size_t)h), w, h, w,
				    { 0, 0, w, h } };
	struct raster_style st = raster_style_default();
	struct oracle_image *cov = oracle_image_create(w, h);
	struct oracle_pt *o = malloc(sizeof(*o) * n);
	struct oracle_error e = { 0 };

	for (size_t i = 0; i < (size_t)w * (size_t)h; i++)
		s.pixels[i] = BLACK;
	for (uint32_t i = 0; i < n; i++)
		o[i] = (struct oracle_pt){ p[i].x, p[i].y };
	st.rule = rule;
	CHECK(raster_fill_polygon(ctx, &s, p, &n, 1, &st) == 0, "fill");
	CHECK(oracle_area(cov, o, &n, 1) == 0, "oracle");
	CHECK(oracle_compare(s.pixels, s.stride, cov, WHITE, BLACK, &e) == 0, "compare");
	oracle_image_destroy(cov);
	free(o);
	free(s.pixels);
	return e;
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

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_slivers_within_rounding);
	RUN(test_largest_side_no_overflow);
	raster_ctx_destroy(ctx);
	return check_done();
}
