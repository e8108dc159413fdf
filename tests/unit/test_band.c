/* SPDX-License-Identifier: MIT */
/*
 * The split of long draws into bands (daemon/band.h): the bands cover the
 * clip's rows once each, in order; short draws and one-row clips are not
 * split; no more bands than the preparation allows; and the cost model
 * counts only rows inside the clip.
 */
#include <stdlib.h>

#include "band.h"
#include "../check.h"

static struct raster_rect random_clip(void)
{
	int32_t y0 = rand() % 2000 - 1000, x0 = rand() % 100;

	return (struct raster_rect){x0, y0, x0 + 1 + rand() % 300, y0 + 1 + rand() % 3000};
}

static void bands_cover_the_rows_once_in_order(void)
{
	for (int t = 0; t < 2000; t++) {
		struct raster_rect clip = random_clip(), r;
		uint64_t cost = (uint64_t)rand() * (rand() % 64 + 1),
			 prep = (uint64_t)(rand() % 4096);
		struct band b;
		int32_t y = clip.y0;
		int n = 0, bad = 0;

		if (!band_begin(&b, clip, cost, prep))
			continue;
		while (band_active(&b)) {
			r = band_next(&b);
			bad += r.y0 != y || r.y1 <= r.y0 || r.x0 != clip.x0 || r.x1 != clip.x1;
			y = r.y1;
			n++;
		}
		CHECK(!bad && y == clip.y1, "clip rows %d..%d: bands end at %d, %d wrong", clip.y0,
		      clip.y1, y, bad);
		CHECK(n >= 2 && (uint64_t)n <= cost / BAND_EDGE_ROWS + 1 &&
			      (!prep || (uint64_t)n <= cost / prep + 1),
		      "%d bands for cost %llu, preparation %llu", n, (unsigned long long)cost,
		      (unsigned long long)prep);
	}
}

static void short_draws_are_not_split(void)
{
	struct raster_rect clip = {0, 0, 1920, 1080};
	struct band b;

	CHECK(!band_begin(&b, clip, BAND_EDGE_ROWS, 0), "a draw of the budget split");
	CHECK(!band_begin(&b, clip, 100 * (uint64_t)BAND_EDGE_ROWS, 100 * (uint64_t)BAND_EDGE_ROWS),
	      "split although every band would prepare as much as it draws");
	CHECK(!band_begin(&b, (struct raster_rect){0, 5, 1920, 6}, 1000 * (uint64_t)BAND_EDGE_ROWS,
			  0),
	      "a one-row clip split");
	CHECK(!band_begin(&b, (struct raster_rect){7, 0, 7, 1080}, 1000 * (uint64_t)BAND_EDGE_ROWS,
			  0),
	      "an empty clip split");
	CHECK(band_begin(&b, clip, 1000 * (uint64_t)BAND_EDGE_ROWS, 0) && b.rows == 2,
	      "1000 budgets over 1080 rows: %d rows a band, expected 2", b.rows);
}

/* A polygon of n random points within [x0, x0 + w) x [y0, y0 + h). */
static uint64_t polygon_cost(float x0, float y0, float w, float h, struct raster_rect clip)
{
	static struct proto_point p[500];
	static const uint32_t counts[] = {500};
	struct proto_request req = {.opcode = PROTO_POLYGON};
	struct raster_style st = raster_style_default();
	uint64_t prep;

	srand(7);
	for (int i = 0; i < 500; i++)
		p[i] = (struct proto_point){x0 + w * (float)rand() / (float)RAND_MAX,
					    y0 + h * (float)rand() / (float)RAND_MAX};
	req.u.polygon.ncontours = 1;
	req.u.polygon.npoints = 500;
	req.u.polygon.counts = counts;
	req.u.polygon.pts = (const struct proto_points *)p;
	return band_cost(&req, &st, clip, &prep);
}

static void cost_counts_rows_inside_the_clip(void)
{
	struct raster_rect clip = {0, 100, 640, 200};
	uint64_t inside = polygon_cost(0, 100, 640, 100, clip);

	CHECK(polygon_cost(0, 300, 640, 100, clip) == 0, "rows below the clip counted");
	CHECK(polygon_cost(0, -500, 640, 550, clip) == 0, "rows above the clip counted");
	CHECK(polygon_cost(5000, 100, 640, 100, clip) == inside,
	      "the cost depends on columns: %llu vs %llu",
	      (unsigned long long)polygon_cost(5000, 100, 640, 100, clip),
	      (unsigned long long)inside);
	/* each edge crosses a third of the rows on average */
	CHECK(inside > 500 * 25 && inside < 500 * 45, "500 edges over 100 rows: cost %llu",
	      (unsigned long long)inside);
	CHECK(polygon_cost(0, 0, 640, 300, clip) <
		      polygon_cost(0, 0, 640, 300, (struct raster_rect){0, 0, 640, 300}),
	      "a narrower clip costs as much");
}

/* Cost and preparation of count aliased hairlines (or 3 px wide AA lines) of dx x dy. */
static void segments(uint32_t count, float dx, float dy, bool wide, uint64_t *cost, uint64_t *prep)
{
	static struct proto_line l[32768];
	struct proto_request req = {.opcode = PROTO_SEGMENTS};
	struct raster_style st = raster_style_default();

	st.aa = wide ? RASTER_AA_EXACT : RASTER_AA_NONE;
	st.line_width = wide ? 3 : 1;
	for (uint32_t i = 0; i < count; i++)
		l[i] = (struct proto_line){{(float)(i % 1000), (float)(i % 500)},
					   {(float)(i % 1000) + dx, (float)(i % 500) + dy}};
	req.u.segments.count = count;
	req.u.segments.pts = (const struct proto_points *)l;
	*cost = band_cost(&req, &st, (struct raster_rect){0, 0, 1920, 1080}, prep);
}

static void hairlines_cost_their_pixels(void)
{
	uint64_t cost, prep, wide_cost, wide_prep;
	struct band b;

	/* x11perf -seg500: 1,000 aliased lines of 500 px a request */
	segments(1000, 400, 300, false, &cost, &prep);
	CHECK(!band_begin(&b, (struct raster_rect){0, 0, 1920, 1080}, cost, prep),
	      "1,000 hairlines of 500 px split (cost %llu)", (unsigned long long)cost);
	segments(1000, 400, 300, true, &wide_cost, &wide_prep);
	CHECK(wide_cost > 4 * cost && wide_prep >= 4 * prep,
	      "a wide line costs no more than a hairline: %llu vs %llu",
	      (unsigned long long)wide_cost, (unsigned long long)cost);
	CHECK(cost > 1000 * 500 / BAND_HAIRLINE_PIXELS / 2 &&
		      cost < 1000 * 500 / BAND_HAIRLINE_PIXELS * 2,
	      "1,000 lines of 500 pixels cost %llu", (unsigned long long)cost);
	/* x-major and y-major lines of the same length cost the same */
	segments(1000, 500, 20, false, &wide_cost, &wide_prep);
	CHECK(wide_cost > cost / 2 && wide_cost < cost * 2, "flat lines cost %llu, steep %llu",
	      (unsigned long long)wide_cost, (unsigned long long)cost);
	/* far beyond the surface: bounded by the clip's columns, no overflow */
	segments(1000, 1e30f, 0.5f, false, &cost, &prep);
	CHECK(cost <= 1000 * (1920 + 2) / BAND_HAIRLINE_PIXELS, "lines to 1e30 cost %llu",
	      (unsigned long long)cost);
	/* short ones add up: 32,768 lines of 5 px are some 20,000 edge rows, not 0 */
	segments(32768, 4, 3, false, &cost, &prep);
	CHECK(cost >= 32768 * 4 / BAND_HAIRLINE_PIXELS, "32,768 lines of 5 px cost %llu",
	      (unsigned long long)cost);
	segments(32768, 1500, 1000, false, &cost, &prep);
	CHECK(band_begin(&b, (struct raster_rect){0, 0, 1920, 1080}, cost, prep),
	      "32,768 hairlines of 1,800 px not split (cost %llu)", (unsigned long long)cost);
}

int main(void)
{
	RUN(bands_cover_the_rows_once_in_order);
	RUN(short_draws_are_not_split);
	RUN(cost_counts_rows_inside_the_clip);
	RUN(hairlines_cost_their_pixels);
	return check_done();
}
