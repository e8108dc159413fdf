/* SPDX-License-Identifier: MIT */
/*
 * The cost model and the split of long draws (daemon/band.h): the bands
 * cover the clip's rows once each, in order, and none costs more than the
 * budget unless it is a single row; what no split bounds is refused; the
 * profile counts only rows inside the clip, hairlines by their pixels (a
 * batch drawn at once by its bound is never one the profile would split),
 * small requests drawn at once by a bound never under the profile, a
 * fill through a target charged in every row at least its target pixel
 * for each pixel the rasterizer covers there (shapes of little area over
 * many rows, slivers, combs, spikes to 10^7), a plain aliased or exact
 * fill charged a pixel in every row for each pixel it covers there (the
 * same shapes), a convex or monotone
 * ring's fill call in every row it draws at least its walk and pixels
 * (and a ring the clip cuts at the general rates),
 * a MOTION in every row at least each instant's box, posed where the
 * rasterizer takes it (jittered and stochastic times too), and its
 * picture's pixels blended,
 * round caps by the points the stroker makes of them; the flat polygon
 * that lies in one row is refused, and heavy legitimate draws are not.
 * Meshes cost their triangles' rows (only those), a full-layer mesh of a
 * message's worth of triangles is refused and huge coordinates cost no
 * more than the layer; a fill by tessellation costs more than the
 * scanline one (aliased), an exact fill crossing itself more than its
 * points in the order of their angle, random polygons in small boxes at
 * least the steps of their exact pixels and the moves of their aliased
 * rows' sort, a random polygon of 65,536 points by tessellation is
 * never drawn in one turn, and a batch of 8 such polygons, each at its
 * tessellation's bound, is refused. An image costs its box's rows only,
 * a 1:1 opaque one less than a translucent one and that less than one
 * scaled and filtered, filters in order (a magnified trilinear rectangle
 * as a bilinear one, the rasterizer's path for it), any operator but
 * SRC_OVER more, a rotated quad more than the rectangle of its box's size
 * and each of its rows by the pixels it covers there, a quad to 10^15 no
 * more than the layer's; a textured mesh more than the same mesh
 * untextured, its triangles' texels far apart more than near.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "band.h"
#include "../check.h"

static uint64_t rows[BAND_PROFILE_WORDS * (RASTER_MAX_DIM + 1)];
static struct band b;

static uint64_t sum(const uint64_t *r, int32_t n)
{
	uint64_t s = 0;

	for (int32_t i = 0; i < n; i++)
		s += r[i];
	return s;
}

/* Random row costs around the budget, with a few rows far heavier. */
static void random_rows(int32_t h)
{
	for (int32_t i = 0; i < h; i++)
		rows[i] = (uint64_t)(rand() % 1000) * (BAND_BUDGET / 4000) +
			  (rand() % 50 == 0 ? BAND_BUDGET * (uint64_t)(rand() % 5) : 0);
}

static void bands_cover_the_rows_once_within_the_budget(void)
{
	for (int t = 0; t < 2000; t++) {
		int32_t y0 = rand() % 2000 - 1000, h = 2 + rand() % 3000;
		struct raster_rect clip = {0, y0, 1 + rand() % 300, y0 + h}, r;
		uint64_t prep = (uint64_t)(rand() % 4) * (BAND_BUDGET / 8);
		const char *why = "";
		int32_t y = clip.y0;
		int n = 0, bad = 0, over = 0;

		random_rows(h);
		if (band_cut(&b, clip, rows, prep, &why) < 0 || !band_active(&b))
			continue;
		while (band_active(&b)) {
			r = band_next(&b);
			bad += r.y0 != y || r.y1 <= r.y0 || r.x0 != clip.x0 || r.x1 != clip.x1;
			over += r.y1 - r.y0 > 1 &&
				prep + sum(rows + (r.y0 - clip.y0), r.y1 - r.y0) > BAND_BUDGET;
			y = r.y1;
			n++;
		}
		CHECK(!bad && y == clip.y1, "clip rows %d..%d: bands end at %d, %d wrong", clip.y0,
		      clip.y1, y, bad);
		CHECK(!over, "%d of %d bands over the budget", over, n);
	}
}

/*
 * Bands that take longer than the model said are split in parts after
 * them, quicker ones joined again; the parts still cover every row once.
 */
static void slow_bands_are_split_after_them(void)
{
	for (int t = 0; t < 500; t++) {
		int32_t h = 100 + rand() % 2000;
		struct raster_rect clip = {0, 0, 64, h}, r;
		const char *why = "";
		int32_t y = 0;
		uint32_t most = 1;
		int bad = 0, n = 0, slow = rand() % 40;

		random_rows(h);
		if (band_cut(&b, clip, rows, 0, &why) < 0 || !band_active(&b))
			continue;
		while (band_active(&b)) {
			r = band_next(&b);
			bad += r.y0 != y || r.y1 <= r.y0;
			/* the first slow bands are slower than the model by far, the rest quick */
			band_took(&b, n++ < slow ? 4 * BAND_SPLIT_OVER : BAND_SPLIT_UNDER / 2);
			CHECK(b.parts <= BAND_MAX_PARTS, "%u parts", b.parts);
			most = b.parts > most ? b.parts : most;
			y = r.y1;
		}
		CHECK(!bad && y == clip.y1, "rows 0..%d: bands end at %d, %d wrong", h, y, bad);
		CHECK(slow < 5 || most == BAND_MAX_PARTS, "%d slow bands: at most %u parts", slow,
		      most);
	}
}

static void short_draws_are_not_split(void)
{
	struct raster_rect clip = {0, 0, 1920, 1080};
	const char *why = "";

	for (int i = 0; i < 1080; i++)
		rows[i] = BAND_BUDGET / 2160;
	CHECK(band_cut(&b, clip, rows, 0, &why) == 0 && !band_active(&b),
	      "a draw of the budget split");
	rows[0] = BAND_TURN_MAX;
	CHECK(band_cut(&b, (struct raster_rect){0, 5, 1920, 6}, rows, 0, &why) == 0 &&
		      !band_active(&b),
	      "a one-row clip of the most a turn may cost split or refused");
}

/* The cost of rows [a, e) of rows[]. */
static uint64_t rows_cost(int32_t a, int32_t e)
{
	uint64_t sum = 0;

	for (int32_t i = a; i < e; i++)
		sum += rows[i];
	return sum;
}

/*
 * A band (or a draw done at once) worth stripes is cut strictly inside
 * its rows where neither stripe costs over half plus its heaviest row;
 * one not worth them (cheap, or its preparation too dear) is not cut.
 */
static void stripes_halve_the_cost(void)
{
	struct raster_rect clip = {0, 0, 1920, 1080};
	const char *why = "";
	unsigned seed = 7;

	for (int round = 0; round < 200; round++) {
		int32_t h = 2 + rand_r(&seed) % 1079;
		uint64_t scale = round % 2 ? BAND_BUDGET / 40 : BAND_BUDGET / 4000, most = 0;
		uint64_t prep = round % 5 == 0 ? BAND_BUDGET / 4 : 0;
		int bad = 0;

		clip.y1 = h;
		for (int32_t i = 0; i < h; i++) {
			rows[i] = (uint64_t)(rand_r(&seed) % 1000) * scale / 1000;
			most = rows[i] > most ? rows[i] : most;
		}
		if (band_cut(&b, clip, rows, prep, &why) < 0) {
			CHECK(0, "refused: %s", why);
			continue;
		}
		for (uint32_t k = 0; k < (b.count ? b.count : 1); k++) {
			int32_t a = k ? b.ends[k - 1] : 0, e = b.count ? b.ends[k] : h;
			uint64_t sum = rows_cost(a, e), cut = b.cuts[k];
			bool worth = e - a >= 2 && sum >= BAND_STRIPE_MIN &&
				     sum >= BAND_STRIPE_PREP * (prep);

			if (worth != (cut != 0) ||
			    (cut && (cut <= (uint64_t)a || cut >= (uint64_t)e ||
				     2 * rows_cost(a, (int32_t)cut) > sum + 2 * most ||
				     2 * rows_cost((int32_t)cut, e) > sum + 2 * most)))
				bad++;
		}
		CHECK(!bad, "rows %d, prep %llu: %d bands cut wrong", h, (unsigned long long)prep,
		      bad);
		CHECK(b.count || b.stripe == (b.cuts[0] ? clip.y0 + b.cuts[0] : 0),
		      "a draw at once's cut not in stripe");
		while (band_active(&b)) {
			uint32_t k = b.next;
			struct raster_rect r = band_next(&b);

			CHECK(b.stripe == (b.cuts[k] ? clip.y0 + b.cuts[k] : 0) &&
				      (!b.stripe || (b.stripe > r.y0 && b.stripe < r.y1)),
			      "band %u: stripe %d outside rows %d..%d", k, b.stripe, r.y0, r.y1);
		}
	}
}

static void what_no_split_bounds_is_refused(void)
{
	struct raster_rect clip = {0, 0, 800, 480};
	const char *why = "";

	for (int i = 0; i < 480; i++)
		rows[i] = BAND_BUDGET / 100;
	rows[200] = BAND_TURN_MAX + 1;
	CHECK(band_cut(&b, clip, rows, 0, &why) == -E2BIG && !band_active(&b),
	      "a row over the most a turn may cost accepted");
	rows[200] = BAND_TURN_MAX / 2;
	CHECK(band_cut(&b, clip, rows, BAND_TURN_MAX / 2 + 1, &why) == -E2BIG,
	      "a row and the preparation over the most a turn may cost accepted");
	CHECK(band_cut(&b, clip, rows, 0, &why) == 0 && band_active(&b), "a heavy row refused: %s",
	      why);
	for (int i = 0; i < 480; i++)
		rows[i] = BAND_REQUEST_MAX / 400;
	CHECK(band_cut(&b, clip, rows, 0, &why) == -E2BIG && !band_active(&b),
	      "a request over the most a request may cost accepted");
}

/* What plan() gives band_plan as the client's room, and what band_profile found of its points. */
static size_t plan_room = SIZE_MAX;
static double plan_points;

/* A request of n points p (segments: n / 2 lines) drawn with st into a w x h clip. */
static int plan(uint16_t opcode, const struct proto_point *p, uint32_t n, uint32_t ncontours,
		const struct raster_style *st, struct raster_rect clip, uint64_t *cost,
		uint64_t *prep)
{
	static uint32_t counts[PROTO_MAX_CONTOURS];
	struct raster_surface s = {NULL, clip.x1, clip.y1, clip.x1, clip, NULL};
	struct proto_request req = {.opcode = opcode};
	const char *why = "";

	for (uint32_t i = 0; i < ncontours; i++)
		counts[i] = n / ncontours;
	if (opcode == PROTO_SEGMENTS)
		req.u.segments.count = n / 2, req.u.segments.pts = (const struct proto_points *)p;
	else if (opcode == PROTO_POLYLINE)
		req.u.polyline.count = n, req.u.polyline.pts = (const struct proto_points *)p;
	else
		req.u.polygon.ncontours = ncontours, req.u.polygon.npoints = n,
		req.u.polygon.counts = counts, req.u.polygon.pts = (const struct proto_points *)p;
	band_profile(&req, st, NULL, &s, rows, prep, &plan_points);
	*cost = sum(rows, clip.y1 - clip.y0);
	return band_plan(&b, &req, st, NULL, &s, plan_room, &why);
}

static struct proto_point pts[PROTO_MAX_POINTS];

static void random_points(uint32_t n, float x0, float y0, float w, float h)
{
	srand(7);
	for (uint32_t i = 0; i < n; i++)
		pts[i] = (struct proto_point){x0 + w * (float)rand() / (float)RAND_MAX,
					      y0 + h * (float)rand() / (float)RAND_MAX};
}

static uint64_t polygon_cost(float x0, float y0, float w, float h, struct raster_rect clip)
{
	struct raster_style st = raster_style_default();
	uint64_t cost, prep;

	random_points(500, x0, y0, w, h);
	plan(PROTO_POLYGON, pts, 500, 1, &st, clip, &cost, &prep);
	return cost;
}

static void cost_counts_rows_inside_the_clip(void)
{
	struct raster_rect clip = {0, 100, 640, 200};
	uint64_t inside = polygon_cost(0, 100, 640, 100, clip);

	CHECK(polygon_cost(0, 300, 640, 100, clip) == 0, "rows below the clip counted");
	CHECK(polygon_cost(0, -500, 640, 550, clip) == 0, "rows above the clip counted");
	CHECK(polygon_cost(0, 0, 640, 300, clip) <
		      polygon_cost(0, 0, 640, 300, (struct raster_rect){0, 0, 640, 300}),
	      "a narrower clip costs as much");
	/* edges right of the clip are clamped to its side: a row each, no cells */
	CHECK(polygon_cost(20000, 100, 640, 100, clip) < inside,
	      "edges right of the clip cost as much as those inside: %llu vs %llu",
	      (unsigned long long)polygon_cost(20000, 100, 640, 100, clip),
	      (unsigned long long)inside);
}

static void hairlines_cost_their_pixels(void)
{
	struct raster_style st = raster_style_default();
	struct raster_rect clip = {0, 0, 1920, 1080};
	uint64_t longer, shorter, far, prep;

	st.aa = RASTER_AA_NONE;
	for (uint32_t i = 0; i < 2000; i += 2) {
		pts[i] = (struct proto_point){(float)(i % 1000), (float)(i % 500)};
		pts[i + 1] = (struct proto_point){pts[i].x + 400, pts[i].y + 300};
	}
	plan(PROTO_SEGMENTS, pts, 2000, 1, &st, clip, &longer, &prep);
	CHECK(!band_active(&b), "1,000 hairlines of 500 px split");
	for (uint32_t i = 0; i < 2000; i += 2)
		pts[i + 1] = (struct proto_point){pts[i].x + 40, pts[i].y + 30};
	plan(PROTO_SEGMENTS, pts, 2000, 1, &st, clip, &shorter, &prep);
	CHECK(shorter * 5 < longer && shorter * 20 > longer,
	      "lines ten times as long cost %llu against %llu", (unsigned long long)longer,
	      (unsigned long long)shorter);
	for (uint32_t i = 0; i < 2000; i += 2)
		pts[i + 1] = (struct proto_point){1e30f, pts[i].y + 0.5f};
	plan(PROTO_SEGMENTS, pts, 2000, 1, &st, clip, &far, &prep);
	CHECK(far <= 1000 * 4 * 1924, "lines to 1e30 cost %llu", (unsigned long long)far);
}

/*
 * A batch of aliased hairlines is drawn at once, its rows not profiled,
 * when a bound of its cost is within the budget: whatever the lines, a
 * batch the profile puts over the budget is split all the same (SEGMENTS
 * and POLYLINE, lengths from a pixel to the layer's, ends far outside).
 */
static void hairline_bound_covers_the_profile(void)
{
	struct raster_style st = raster_style_default();
	struct raster_rect clip = {0, 0, 1920, 1080};
	int over = 0, under = 0;
	uint64_t cost, prep;

	st.aa = RASTER_AA_NONE;
	srand(11);
	for (int k = 0; k < 120; k++) {
		uint16_t opcode = k % 2 ? PROTO_POLYLINE : PROTO_SEGMENTS;
		uint32_t n = 2 * (1 + (uint32_t)rand() % (PROTO_MAX_SEGMENTS / 4));
		float len = (float)(1 << (k / 2 % 12)) * (float)rand() / (float)RAND_MAX;

		for (uint32_t i = 0; i < n; i++) {
			float x = 1920.0f * (float)rand() / (float)RAND_MAX;
			float y = 1080.0f * (float)rand() / (float)RAND_MAX;

			pts[i] = (struct proto_point){x, y};
			if (i % 2)
				pts[i] = (struct proto_point){
					pts[i - 1].x + len * (float)rand() / (float)RAND_MAX,
					pts[i - 1].y + len * (float)rand() / (float)RAND_MAX};
			if (k % 7 == 0 && i == n - 1)
				pts[i].x = 1e30f;
		}
		plan(opcode, pts, n, 1, &st, clip, &cost, &prep);
		if (cost + prep > BAND_BUDGET) {
			over++;
			CHECK(band_active(&b), "batch %d (%u points) of %llu drawn at once", k, n,
			      (unsigned long long)(cost + prep));
		} else {
			under++;
		}
	}
	CHECK(over > 10 && under > 10, "batches over the budget %d, under it %d", over, under);
}

/*
 * Small requests (up to 64 points) are drawn at once by a bound found
 * without a profile; the bound must never be under the profile: a random
 * polygon, batch of polygons, stroke or segments of a few points, any AA
 * mode and width, over clips of a few pixels to the largest layer, that
 * the profile puts over the budget is split all the same.
 */
static void cheap_bound_covers_the_profile(void)
{
	static const uint16_t ops[] = {PROTO_POLYGON, PROTO_POLYGONS, PROTO_POLYLINE,
				       PROTO_SEGMENTS};
	int over = 0, under = 0;
	uint64_t cost, prep;

	srand(13);
	for (int k = 0; k < 4000; k++) {
		struct raster_style st = raster_style_default();
		uint16_t opcode = ops[k % 4];
		int32_t w = 1 + rand() % RASTER_MAX_DIM, h = 1 + rand() % RASTER_MAX_DIM;
		struct raster_rect clip = {0, 0, w, h};
		uint32_t ncontours = opcode == PROTO_POLYGONS ? 1 + (uint32_t)rand() % 16 : 1;
		uint32_t n = ncontours * (2 + (uint32_t)rand() % (64 / ncontours - 1));
		float size = (float)w * (float)rand() / (float)RAND_MAX;

		if (k % 3 == 0)
			w = h = 1 + rand() % 64, clip = (struct raster_rect){0, 0, w, h};
		st.aa = (enum raster_aa)(rand() % RASTER_AA_COUNT);
		st.line_width = powf(10, 3 * (float)rand() / (float)RAND_MAX - 1);
		st.cap = (enum raster_cap)(rand() % 3);
		st.join = (enum raster_join)(rand() % 3);
		for (uint32_t i = 0; i < n; i++)
			pts[i] = (struct proto_point){
				(float)w * (float)rand() / (float)RAND_MAX +
					size * (float)rand() / (float)RAND_MAX,
				(float)h * (float)rand() / (float)RAND_MAX +
					size * (float)rand() / (float)RAND_MAX};
		plan(opcode, pts, n - n % (opcode == PROTO_SEGMENTS ? 2 : 1), ncontours, &st, clip,
		     &cost, &prep);
		if (cost + prep > BAND_BUDGET) {
			over++;
			CHECK(band_active(&b),
			      "request %d (opcode %u, %u points, %d x %d) of %llu drawn at once", k,
			      opcode, n, w, h, (unsigned long long)(cost + prep));
		} else {
			under++;
		}
	}
	CHECK(over > 100 && under > 100, "requests over the budget %d, under it %d", over, under);
}

static void round_caps_cost_their_points(void)
{
	struct raster_style st = raster_style_default();
	struct raster_rect clip = {0, 0, 800, 480};
	uint64_t cost, wide, narrow;

	st.line_width = 1e7f;
	st.cap = RASTER_CAP_ROUND;
	random_points(8, 0, 0, 800, 480);
	plan(PROTO_SEGMENTS, pts, 8, 1, &st, clip, &cost, &wide);
	st.line_width = 3;
	plan(PROTO_SEGMENTS, pts, 8, 1, &st, clip, &cost, &narrow);
	/* flattened where seen, clamped elsewhere: a cap of width 1e7 is a handful of points */
	CHECK(wide < 4 * narrow, "caps of width 1e7 prepare for %llu, of width 3 for %llu",
	      (unsigned long long)wide, (unsigned long long)narrow);
	st.line_width = 2000;
	plan(PROTO_SEGMENTS, pts, 8, 1, &st, clip, &cost, &wide);
	/* radius 1,000: the arcs are seen over most of the surface, hundreds of points each */
	CHECK(wide > 5 * narrow, "caps of width 2000 prepare for %llu, of width 3 for %llu",
	      (unsigned long long)wide, (unsigned long long)narrow);
}

static void flat_polygon_is_refused(void)
{
	struct raster_style st = raster_style_default();
	uint64_t cost, prep;

	for (uint32_t i = 0; i < PROTO_MAX_POINTS; i++)
		pts[i] = (struct proto_point){(float)(i % 2) * 16384,
					      200.25f + (float)(i % 4) * 0.125f};
	CHECK(plan(PROTO_POLYGON, pts, PROTO_MAX_POINTS, 1, &st,
		   (struct raster_rect){0, 0, 16384, 480}, &cost, &prep) == -E2BIG,
	      "65,536 edges in one row of 16,384 px accepted (cost %llu)",
	      (unsigned long long)cost);
}

static void heavy_legitimate_draws_are_planned(void)
{
	struct raster_style st = raster_style_default();
	struct raster_rect full = {0, 0, 1920, 1080};
	uint64_t cost, prep;

	random_points(PROTO_MAX_POINTS, 0, 0, 1920, 1080);
	CHECK(plan(PROTO_POLYGON, pts, PROTO_MAX_POINTS, 1, &st, full, &cost, &prep) == 0 &&
		      band_active(&b),
	      "a random polygon of 65,536 points over 1920 x 1080 not split (cost %llu)",
	      (unsigned long long)cost);
	CHECK(plan(PROTO_POLYGONS, pts, PROTO_MAX_POINTS, PROTO_MAX_CONTOURS, &st, full, &cost,
		   &prep) == 0,
	      "4,096 random polygons refused (cost %llu)", (unsigned long long)cost);
	for (uint32_t i = 0; i < PROTO_MAX_POINTS; i += 2)
		pts[i + 1] = (struct proto_point){pts[i].x + 4, pts[i].y + 3};
	st.line_width = 3;
	st.cap = RASTER_CAP_ROUND;
	CHECK(plan(PROTO_SEGMENTS, pts, PROTO_MAX_POINTS, 1, &st, full, &cost, &prep) == 0,
	      "32,768 short wide segments refused (cost %llu, preparation %llu)",
	      (unsigned long long)cost, (unsigned long long)prep);
}

static void memory_is_judged_before_drawing(void)
{
	struct raster_style st = raster_style_default();
	struct raster_rect clip = {0, 0, 800, 480};
	uint64_t cost, prep;
	double polygon;

	random_points(PROTO_MAX_POINTS, 0, 0, 800, 480);
	plan(PROTO_POLYGON, pts, PROTO_MAX_POINTS, 1, &st, clip, &cost, &prep);
	polygon = plan_points;
	CHECK(polygon == PROTO_MAX_POINTS, "a polygon's fill holds its %u points, not %.0f",
	      PROTO_MAX_POINTS, polygon);
	plan_room = (size_t)(polygon * BAND_BYTES_PER_POINT / 2);
	CHECK(plan(PROTO_POLYGON, pts, PROTO_MAX_POINTS, 1, &st, clip, &cost, &prep) == -E2BIG,
	      "a polygon of 65,536 points accepted with room for half its scratch");
	plan(PROTO_POLYGONS, pts, PROTO_MAX_POINTS, PROTO_MAX_CONTOURS, &st, clip, &cost, &prep);
	CHECK(plan_points == PROTO_MAX_POINTS / PROTO_MAX_CONTOURS,
	      "polygons filled one by one hold one's points at a time, not %.0f", plan_points);
	st.line_width = 3;
	st.join = RASTER_JOIN_ROUND;
	plan(PROTO_POLYLINE, pts, PROTO_MAX_POINTS, 1, &st, clip, &cost, &prep);
	CHECK(plan_points > 4 * polygon, "a round stroke's outline: %.0f points for %u",
	      plan_points, PROTO_MAX_POINTS);
	plan_room = SIZE_MAX;
}

/* A MESH request of n triangles (a list over the vertices v, indices idx of u16) in clip. */
static int plan_mesh(const float *v, uint32_t nv, const uint16_t *idx, uint32_t ni,
		     struct raster_rect clip, uint64_t *cost, uint64_t *prep)
{
	struct raster_style st = raster_style_default();
	struct raster_surface s = {NULL, clip.x1, clip.y1, clip.x1, clip, NULL};
	struct proto_request req = {.opcode = PROTO_MESH};
	const char *why = "";

	req.u.mesh.m = (struct proto_mesh){nv, ni, 0, PROTO_TOPO_LIST, idx ? 2 : 0};
	req.u.mesh.vertex_size = 8;
	req.u.mesh.vertices = (const uint8_t *)v;
	req.u.mesh.indices = (const uint8_t *)idx;
	band_profile(&req, &st, NULL, &s, rows, prep, &plan_points);
	*cost = sum(rows, clip.y1 - clip.y0);
	return band_plan(&b, &req, &st, NULL, &s, plan_room, &why);
}

static void meshes_cost_their_triangles_rows(void)
{
	struct raster_rect clip = {0, 0, 200, 100};
	float one[6] = {10, 10.5f, 190, 15, 20, 20.5f},
	      two[12] = {10, 10.5f, 190, 15, 20, 20.5f, 10, 10.5f, 190, 15, 20, 20.5f};
	uint64_t c1, c2, prep;
	int inside = 0, outside = 0;

	plan_mesh(one, 3, NULL, 0, clip, &c1, &prep);
	for (int y = 0; y < 100; y++) {
		inside += y >= 10 && y <= 20 && rows[y] > 180;
		outside += (y < 10 || y > 20) && rows[y] != 0;
	}
	CHECK(inside == 11 && outside == 0,
	      "a triangle over rows 10-20: %d of its rows cost its box, %d others cost", inside,
	      outside);
	plan_mesh(two, 6, NULL, 0, clip, &c2, &prep);
	CHECK(c2 > c1 + c1 / 2, "a second triangle over the first costs little: %llu for %llu",
	      (unsigned long long)c2, (unsigned long long)c1);
}

static void meshes_of_full_layer_triangles_are_refused(void)
{
	static uint16_t idx[240000];
	float full[6] = {-1000, -1000, 3000, -1000, -1000, 3000};
	float huge[6] = {-1e30f, -1e30f, 1e30f, -1e30f, -1e30f, 1e30f};
	struct raster_rect clip = {0, 0, 800, 480};
	uint64_t cost, prep, hcost;

	for (uint32_t i = 0; i < 240000; i++)
		idx[i] = (uint16_t)(i % 3);
	CHECK(plan_mesh(full, 3, idx, 240000, clip, &cost, &prep) == -E2BIG,
	      "80,000 full-layer triangles accepted (cost %llu)", (unsigned long long)cost);
	CHECK(plan_mesh(full, 3, idx, 3000, clip, &cost, &prep) == 0 && band_active(&b),
	      "1,000 full-layer triangles not split (cost %llu)", (unsigned long long)cost);
	plan_mesh(huge, 3, idx, 3000, clip, &hcost, &prep);
	CHECK(hcost <= cost + cost / 8,
	      "triangles reaching 1e30 cost %llu, those reaching 3000 px %llu",
	      (unsigned long long)hcost, (unsigned long long)cost);
}

static void tessellating_fills_cost_more(void)
{
	struct raster_style st = raster_style_default();
	struct raster_rect full = {0, 0, 800, 480};
	uint64_t scan, tess, prep;

	/* aliased: the exact scanline also pays the pixels where crossing edges meet */
	st.aa = RASTER_AA_NONE;
	random_points(500, 0, 0, 800, 480);
	plan(PROTO_POLYGON, pts, 500, 1, &st, full, &scan, &prep);
	st.method = RASTER_METHOD_TESSELLATE;
	plan(PROTO_POLYGON, pts, 500, 1, &st, full, &tess, &prep);
	CHECK(tess > 2 * scan, "a tessellating fill's rows cost %llu, the scanline's %llu",
	      (unsigned long long)tess, (unsigned long long)scan);
	random_points(PROTO_MAX_POINTS, 0, 0, 800, 480);
	CHECK(plan(PROTO_POLYGON, pts, PROTO_MAX_POINTS, 1, &st, full, &tess, &prep) == -E2BIG ||
		      band_active(&b),
	      "a random polygon of 65,536 points drawn by tessellation in one turn");
	/* each polygon of a batch is tessellated on its own, each up to its scratch bound */
	CHECK(plan(PROTO_POLYGONS, pts, PROTO_MAX_POINTS, 8, &st, full, &tess, &prep) == -E2BIG,
	      "8 random polygons of 8,192 points tessellated in one band");
}

static int by_angle(const void *x, const void *y)
{
	const struct proto_point *p = x, *q = y;
	double u = atan2(p->y - 240.0, p->x - 400.0), v = atan2(q->y - 240.0, q->x - 400.0);

	return (u > v) - (u < v);
}

/*
 * An exact fill of a polygon crossing itself costs the pixels where its
 * edges meet: the same random points in the order of their angle about
 * the centre (no crossings) cost a fraction of it; a convex polygon of as
 * many points (two edges a row) about its aliased fill.
 */
static void crossing_edges_cost_their_meetings(void)
{
	struct raster_style st = raster_style_default();
	struct raster_rect full = {0, 0, 800, 480};
	uint64_t crossing, simple, convex, aliased, prep;

	st.aa = RASTER_AA_EXACT;
	random_points(256, 0, 0, 800, 480);
	plan(PROTO_POLYGON, pts, 256, 1, &st, full, &crossing, &prep);
	qsort(pts, 256, sizeof(pts[0]), by_angle);
	plan(PROTO_POLYGON, pts, 256, 1, &st, full, &simple, &prep);
	for (int i = 0; i < 256; i++)
		pts[i] = (struct proto_point){400 + 390 * (float)cos(i * M_PI / 128),
					      240 + 230 * (float)sin(i * M_PI / 128)};
	plan(PROTO_POLYGON, pts, 256, 1, &st, full, &convex, &prep);
	st.aa = RASTER_AA_NONE;
	plan(PROTO_POLYGON, pts, 256, 1, &st, full, &aliased, &prep);
	CHECK(crossing > 4 * simple, "a self-crossing polygon's rows cost %llu, its simple one's %llu",
	      (unsigned long long)crossing, (unsigned long long)simple);
	CHECK(convex < 2 * aliased, "a convex polygon's exact rows cost %llu, aliased %llu",
	      (unsigned long long)convex, (unsigned long long)aliased);
}

#define TW 400
#define TH 300

/*
 * Each row's cost of n points p as ncontours contours (POLYGON, or
 * POLYGONS when each) through target t less without one, in out[TH].
 */
static void target_rows(const struct proto_point *p, uint32_t n, uint32_t ncontours, bool each,
			const struct raster_style *st, struct raster_target *t, uint64_t *out)
{
	static uint32_t counts[PROTO_MAX_CONTOURS];
	static uint64_t plain[TH];
	struct raster_surface s = {NULL, TW, TH, TW, {0, 0, TW, TH}, NULL};
	struct proto_request req = {.opcode = each ? PROTO_POLYGONS : PROTO_POLYGON};
	uint64_t prep;
	double points;

	for (uint32_t i = 0; i < ncontours; i++)
		counts[i] = n / ncontours;
	req.u.polygon.ncontours = ncontours, req.u.polygon.npoints = n;
	req.u.polygon.counts = counts, req.u.polygon.pts = (const struct proto_points *)p;
	band_profile(&req, st, NULL, &s, rows, &prep, &points);
	memcpy(plain, rows, sizeof(plain));
	s.target = t;
	band_profile(&req, st, NULL, &s, rows, &prep, &points);
	for (int32_t y = 0; y < TH; y++)
		out[y] = rows[y] - plain[y];
}

/*
 * A stencil's values in runs: kind 0 one value, 1 alternating pixel by
 * pixel, 2 runs of 1 to 8 pixels.
 */
static void stencil_runs(uint8_t *v, int kind)
{
	for (int32_t i = 0, len = 0; i < TW * TH; i++) {
		if (kind == 1 || (kind == 2 && len-- == 0)) {
			len = rand() % 8;
			v[i] = (uint8_t)(i ? v[i - 1] + 1 : 0);
			continue;
		}
		v[i] = i && kind ? v[i - 1] : 0;
	}
}

/* n points p filled as ncontours contours (each: one fill call apiece) onto a cleared s. */
static void fill_points(struct raster_ctx *ctx, struct raster_surface *s,
			const struct proto_point *p, uint32_t n, uint32_t ncontours, bool each,
			const struct raster_style *st)
{
	static struct raster_point q[PROTO_MAX_POINTS];
	static uint32_t counts[PROTO_MAX_CONTOURS];

	memset(s->pixels, 0, sizeof(uint32_t) * TW * TH);
	for (uint32_t i = 0; i < n; i++)
		q[i] = (struct raster_point){p[i].x, p[i].y};
	for (uint32_t i = 0; i < ncontours; i++)
		counts[i] = n / ncontours;
	if (!each) {
		CHECK(raster_fill_polygon(ctx, s, q, counts, ncontours, st) >= 0, "fill failed");
		return;
	}
	for (uint32_t i = 0; i < ncontours; i++)
		CHECK(raster_fill_polygon(ctx, s, q + i * (n / ncontours), counts + i, 1, st) >= 0,
		      "fill %u failed", i);
}

/*
 * The shapes that try to beat the covered pixels' bound through a target
 * (few pixels of area over many rows, or many pixels in few rows): kind 0
 * random points, 1 a zigzag of thin teeth down the layer, 2 a comb of
 * teeth 0.3 px wide, 3 slivers 0.3 px across whose sides move 5 to 300 px
 * a row, 4 a spiral whose points' mean lies outside it, 5 a spike to 10^7, 6 a star, 7 tiny polygons.
 */
static uint32_t attack_points(int kind, uint32_t n, float s)
{
	for (uint32_t i = 0; i < n; i++) {
		float r = (float)rand() / (float)RAND_MAX, a = (float)(2 * M_PI * i / n);

		switch (kind) {
		case 0:
			pts[i] = (struct proto_point){TW * r, TH * (float)rand() / (float)RAND_MAX};
			break;
		case 1:
			pts[i] = (struct proto_point){i % 2 ? TW * 0.9f : TW * 0.1f,
						      (float)i * TH / n + (i % 2 ? 0.4f * s : 0)};
			break;
		case 2:
			pts[i] = (struct proto_point){(float)(i / 2) * TW / n + (i % 4 == 1 || i % 4 == 2 ? 0.3f : 0),
						      i % 4 == 0 || i % 4 == 3 ? 1.5f : TH - 2.25f};
			break;
		case 3:
			/* 0.3 px across, its sides 5 to 300 px a row */
			pts[i] = (struct proto_point){
				(i % 4 >= 2 ? TW - 20.0f : 20.0f) + (i % 4 == 1 || i % 4 == 2 ? 0.3f : 0),
				TH / 3.0f + (i % 4 >= 2 ? 1.0f + s : 0) + (float)(i / 4)};
			break;
		case 4:
			pts[i] = (struct proto_point){
				TW / 2.0f + (float)i / n * TH / 2.2f * cosf(3 * a),
				TH / 2.0f + (float)i / n * TH / 2.2f * sinf(3 * a)};
			break;
		case 5:
			pts[i] = i == 0 ? (struct proto_point){1e7f * (r - 0.5f), 1e7f}
				       : (struct proto_point){TW / 2.0f + s * cosf(a), TH / 2.0f + s * sinf(a)};
			break;
		case 6:
			pts[i] = (struct proto_point){TW / 2.0f + (i % 2 ? 0.3f : 1) * TH / 2.1f * cosf(a),
						      TH / 2.0f + (i % 2 ? 0.3f : 1) * TH / 2.1f * sinf(a)};
			break;
		default:
			pts[i] = (struct proto_point){TW * r + s * 0.01f * cosf(a),
						      (float)(i / 4 * 7 % TH) + s * 0.01f * sinf(a)};
			break;
		}
	}
	return n;
}

/*
 * The k-th attack shape of a series: its kind (k % 8), contours (64 tiny
 * polygons, or 4 every third pair of eights), points, whether its
 * contours go one POLYGONS each, and its points in pts.
 */
struct attack {
	int kind;
	uint32_t n, ncontours;
	bool each;
};

static struct attack attack_shape(int k)
{
	struct attack a = {k % 8, 0, 0, k / 8 % 2 == 1};

	a.ncontours = a.kind == 7 ? 64 : k / 8 % 3 == 2 ? 4 : 1;
	a.n = a.ncontours * (a.kind == 2 ? 64 : 3 + (uint32_t)rand() % 60);

	float size = 0.5f + 60.0f * (float)rand() / (float)RAND_MAX;

	a.n -= a.n % a.ncontours;
	if (a.kind == 2 || a.kind == 3)
		a.n -= a.n % 4;
	attack_points(a.kind, a.n, size);
	return a;
}

/* The pixels of row y of px that a fill has touched. */
static uint64_t row_covered(const uint32_t *px, int32_t y)
{
	uint64_t c = 0;

	for (int32_t x = 0; x < TW; x++)
		c += px[y * TW + x] != 0;
	return c;
}

/*
 * The runs the apply step takes in row y of px (a fill drawn onto a
 * cleared surface, its colour telling its coverage) over the stencil v:
 * covered pixels whose left neighbour is not covered, or has another
 * coverage or stencil value.
 */
static uint64_t row_runs(const uint32_t *px, const uint8_t *v, int32_t y)
{
	uint64_t n = 0;

	for (int32_t x = 0, i = y * TW; x < TW; x++, i++)
		n += px[i] && (x == 0 || px[i - 1] != px[i] || v[i - 1] != v[i]);
	return n;
}

/*
 * Through a target a covered pixel costs BAND_TARGET_ONE and a run
 * BAND_TARGET_RUN, at most BAND_TARGET_PIXEL a pixel in all: in every row
 * the target's part of the profile is at least that for the pixels the
 * rasterizer covers there and their runs over the stencil (counted on a
 * surface drawn in process), for the attack shapes above, one polygon or
 * a batch, under aliased, exact and sampled AA, both fill rules, over
 * stencils of one value, of alternating values, of runs of 1 to 8 pixels
 * and of alternating values only where the fill covers (the runs all
 * where the model counts them), tested always and kept or incremented
 * (the batch's later calls then read what the earlier ones may have
 * written, and are charged each pixel as a run).
 */
static void target_bound_covers_the_fragments(void)
{
	static uint32_t px[TW * TH];
	static uint8_t v[TW * TH];
	static uint64_t diff[TH];
	static const enum raster_aa modes[] = {RASTER_AA_NONE, RASTER_AA_EXACT, RASTER_AA_GRID4,
					       RASTER_AA_STOCHASTIC};
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_surface s = {px, TW, TH, TW, {0, 0, TW, TH}, NULL};
	struct raster_stencil stencil = {v, TW, TH, TW};
	struct raster_stencil_test test = {RASTER_STENCIL_ALWAYS, 1, 0xff, RASTER_STENCIL_KEEP,
					   RASTER_STENCIL_KEEP, 0xff};
	struct raster_target t = {&stencil, &test, NULL, NULL, RASTER_MASK_REPLACE, false};
	uint64_t covered = 0, charged = 0;

	CHECK(ctx != NULL, "no context");
	srand(17);
	for (int k = 0; ctx && k < 480; k++) {
		struct raster_style st = raster_style_default();
		struct attack a = attack_shape(k);
		int kind = a.kind;
		uint32_t n = a.n, ncontours = a.ncontours;

		st.aa = modes[k / 16 % 4];
		st.rule = k / 64 % 2 ? RASTER_FILL_EVEN_ODD : RASTER_FILL_NONZERO;
		test.op_pass = k / 4 % 2 ? RASTER_STENCIL_INCR_WRAP : RASTER_STENCIL_KEEP;
		fill_points(ctx, &s, pts, n, ncontours, a.each, &st);
		stencil_runs(v, k % 4 == 3 ? 1 : k % 4);
		for (int32_t i = 0; k % 4 == 3 && i < TW * TH; i++)
			v[i] = px[i] ? v[i] : 0;
		target_rows(pts, n, ncontours, a.each, &st, &t, diff);
		for (int32_t y = 0; y < TH; y++) {
			uint64_t c = row_covered(px, y), runs = row_runs(px, v, y);
			double least = (double)c * BAND_TARGET_ONE +
				       fmin((double)runs * BAND_TARGET_RUN,
					     (double)c * (BAND_TARGET_PIXEL - BAND_TARGET_ONE));

			covered += c;
			charged += diff[y];
			CHECK((double)diff[y] >= least,
			      "shape %d (kind %d, %u points, %u contours, aa %d, stencil %d) row %d: "
			      "%llu charged, %llu covered in %llu runs",
			      k, kind, n, ncontours, (int)st.aa, k % 4, y, (unsigned long long)diff[y],
			      (unsigned long long)c, (unsigned long long)runs);
		}
	}
	CHECK(charged < 8 * BAND_TARGET_PIXEL * covered,
	      "the target's rows charged %llu for %llu pixels covered", (unsigned long long)charged,
	      (unsigned long long)covered);
	raster_ctx_destroy(ctx);
}

/*
 * What the target holds is what its charge grows with: in all, a stencil
 * of one value is charged no more than one of runs of 1 to 8 pixels, and
 * that no more than one of alternating values, which is charged more for
 * most shapes (a fill call is charged the less of its runs and its pixels
 * each as a run of its own: the attack shapes, aliased and exact, a
 * stencil tested and kept); a target without a stencil or masks as one
 * of one value, row by row.
 */
static void target_charges_grow_with_the_runs(void)
{
	static uint8_t v[TW * TH];
	static uint64_t diff[3][TH], bare[TH];
	struct raster_stencil stencil = {v, TW, TH, TW};
	struct raster_stencil_test test = {RASTER_STENCIL_ALWAYS, 1, 0xff, RASTER_STENCIL_KEEP,
					   RASTER_STENCIL_KEEP, 0xff};
	struct raster_target t = {&stencil, &test, NULL, NULL, RASTER_MASK_REPLACE, false};
	struct raster_target none = {0};
	int more = 0;

	srand(29);
	for (int k = 0; k < 96; k++) {
		struct raster_style st = raster_style_default();
		struct attack a = attack_shape(k);
		uint64_t all[3] = {0};

		st.aa = k % 2 ? RASTER_AA_EXACT : RASTER_AA_NONE;
		for (int r = 0; r < 3; r++) {
			stencil_runs(v, r == 0 ? 0 : r == 1 ? 2 : 1);
			target_rows(pts, a.n, a.ncontours, a.each, &st, &t, diff[r]);
			all[r] = sum(diff[r], TH);
		}
		target_rows(pts, a.n, a.ncontours, a.each, &st, &none, bare);
		for (int32_t y = 0; y < TH; y++)
			CHECK(bare[y] == diff[0][y], "shape %d row %d: no stencil %llu, one value %llu",
			      k, y, (unsigned long long)bare[y], (unsigned long long)diff[0][y]);
		CHECK(all[0] <= all[1] && all[1] <= all[2],
		      "shape %d: one value %llu, runs %llu, alternating %llu in all", k,
		      (unsigned long long)all[0], (unsigned long long)all[1],
		      (unsigned long long)all[2]);
		more += all[2] > all[0];
	}
	CHECK(more >= 96 / 2, "alternating values charged more than one value for %d shapes of 96",
	      more);
}

/*
 * The stencil's runs are charged only where a fill call may cover: a
 * triangle over half its box, and a star of 10 points, whose rows are
 * charged as much over a stencil alternating 6 pixels or more beyond
 * the pixels they cover in each row they cover (the plain fill's) as
 * over one value, and more over one alternating everywhere; aliased and
 * exact, one polygon and POLYGONS.
 */
static void target_runs_beyond_a_call_cost_nothing(void)
{
	static uint32_t px[TW * TH];
	static uint8_t v[TW * TH];
	static uint64_t one[TH], beyond[TH], all[TH];
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_surface s = {px, TW, TH, TW, {0, 0, TW, TH}, NULL};
	struct raster_stencil stencil = {v, TW, TH, TW};
	struct raster_stencil_test test = {RASTER_STENCIL_ALWAYS, 1, 0xff, RASTER_STENCIL_KEEP,
					   RASTER_STENCIL_KEEP, 0xff};
	struct raster_target t = {&stencil, &test, NULL, NULL, RASTER_MASK_REPLACE, false};

	CHECK(ctx != NULL, "no context");
	for (int k = 0; ctx && k < 8; k++) {
		struct raster_style st = raster_style_default();
		uint32_t n = k % 2 ? 10 : 3;

		st.aa = k / 2 % 2 ? RASTER_AA_EXACT : RASTER_AA_NONE;
		if (n == 3) {
			pts[0] = (struct proto_point){10.5f, 10.25f};
			pts[1] = (struct proto_point){TW - 10.5f, 10.25f};
			pts[2] = (struct proto_point){10.5f, TH - 10.75f};
		} else {
			attack_points(6, n, 0);
		}
		fill_points(ctx, &s, pts, n, 1, k / 4, &st);
		stencil_runs(v, 0);
		target_rows(pts, n, 1, k / 4, &st, &t, one);
		stencil_runs(v, 1);
		target_rows(pts, n, 1, k / 4, &st, &t, all);
		/* alternating from 6 pixels past a row's last covered one, and before its first */
		for (int32_t y = 0; y < TH; y++) {
			int32_t x0 = TW, x1 = -1;

			for (int32_t x = 0; x < TW; x++)
				if (px[y * TW + x]) {
					x0 = x < x0 ? x : x0;
					x1 = x;
				}
			for (int32_t x = 0; x < TW; x++)
				v[y * TW + x] = x1 >= 0 && (x >= x1 + 6 || x <= x0 - 6)
							? (uint8_t)(x % 2)
							: 0;
		}
		target_rows(pts, n, 1, k / 4, &st, &t, beyond);
		for (int32_t y = 0; y < TH; y++)
			CHECK(beyond[y] == one[y],
			      "shape %d row %d: %llu charged over runs beyond it, %llu over one value", k,
			      y, (unsigned long long)beyond[y], (unsigned long long)one[y]);
		CHECK(sum(all, TH) > sum(one, TH),
		      "shape %d: alternating everywhere %llu, one value %llu in all", k,
		      (unsigned long long)sum(all, TH), (unsigned long long)sum(one, TH));
	}
	raster_ctx_destroy(ctx);
}

/*
 * A batch's fill calls after one that writes the stencil are charged as
 * what it leaves there, unread: POLYGONS of 40 teeth 3 px wide, each
 * incrementing the stencil under it, then 4 rectangles across them. In
 * every row the rectangles' pixels and their runs over the stencil the
 * teeth left (drawn through the target in process) are charged at least,
 * aliased and exact.
 */
static void written_stencils_are_not_trusted(void)
{
	enum { TEETH = 40, RECTS = 4 };
	static uint32_t px[TW * TH];
	static uint8_t v[TW * TH];
	static uint64_t diff[TH];
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_surface s = {px, TW, TH, TW, {0, 0, TW, TH}, NULL};
	struct raster_stencil stencil = {v, TW, TH, TW};
	struct raster_stencil_test test = {RASTER_STENCIL_ALWAYS, 1, 0xff, RASTER_STENCIL_KEEP,
					   RASTER_STENCIL_INCR_WRAP, 0xff};
	struct raster_target t = {&stencil, &test, NULL, NULL, RASTER_MASK_REPLACE, false};
	const struct raster_point all[4] = {{5.5, 100.5}, {TW - 5.5, 100.5}, {TW - 5.5, 150.5},
					    {5.5, 150.5}};

	CHECK(ctx != NULL, "no context");
	for (int i = 0; i < TEETH; i++)
		for (int j = 0; j < 4; j++)
			pts[4 * i + j] = (struct proto_point){
				(float)(10 * i + 8) + (j == 1 || j == 2 ? 3.0f : 0), j < 2 ? 2.0f : TH - 2.0f};
	for (int i = TEETH; i < TEETH + RECTS; i++)
		for (int j = 0; j < 4; j++)
			pts[4 * i + j] = (struct proto_point){(float)all[j].x, (float)all[j].y};
	for (int aa = 0; ctx && aa < 2; aa++) {
		struct raster_style st = raster_style_default();

		st.aa = aa ? RASTER_AA_EXACT : RASTER_AA_NONE;
		memset(v, 0, sizeof(v));
		target_rows(pts, 4 * (TEETH + RECTS), TEETH + RECTS, true, &st, &t, diff);
		/* the teeth drawn through the target; a rectangle's pixels, drawn plainly */
		s.target = &t;
		fill_points(ctx, &s, pts, 4 * TEETH, TEETH, true, &st);
		s.target = NULL;
		memset(px, 0, sizeof(px));
		CHECK(raster_fill_polygon(ctx, &s, all, &(uint32_t){4}, 1, &st) >= 0, "fill failed");
		for (int32_t y = 0; y < TH; y++) {
			uint64_t c = row_covered(px, y), runs = row_runs(px, v, y);
			double least = RECTS * ((double)c * BAND_TARGET_ONE +
						fmin((double)runs * BAND_TARGET_RUN,
						     (double)c * (BAND_TARGET_PIXEL - BAND_TARGET_ONE)));

			CHECK((double)diff[y] >= least,
			      "aa %d row %d: %llu charged, %d rectangles of %llu pixels in %llu runs", aa,
			      y, (unsigned long long)diff[y], RECTS, (unsigned long long)c,
			      (unsigned long long)runs);
		}
	}
	raster_ctx_destroy(ctx);
}

/*
 * The runs the apply step may take in row y of px (a fill drawn onto a
 * cleared surface) over the stencil v and the clip mask m: covered pixels
 * whose left neighbour is not covered, or has another coverage, stencil
 * or mask value (a pixel of mask 0 is no fragment at all: more than the
 * rasterizer takes).
 */
static uint64_t row_runs_masked(const uint32_t *px, const uint8_t *v, const uint8_t *m, int32_t y)
{
	uint64_t n = 0;

	for (int32_t x = 0, i = y * TW; x < TW; x++, i++)
		n += px[i] && (x == 0 || px[i - 1] != px[i] || v[i - 1] != v[i] || m[i - 1] != m[i]);
	return n;
}

/*
 * The points of call c of a pile of calls polygons of per points around
 * (cx, cy) into pts: kind 0 random, 1 stars, 2 spikes, 3 slivers 1 px
 * across moving 2.5 px a row down the pile (partial pixels all along,
 * antialiased), and last a square of per (12) points over them all (each
 * of its rows' runs those the slivers' edges left).
 */
static void pile_points(int kind, uint32_t c, uint32_t calls, uint32_t per, float cx, float cy,
			float size)
{
	for (uint32_t i = 0; i < per; i++) {
		float a = (float)(2 * M_PI * i / per) + (float)c * 0.37f;
		float r = kind == 0   ? size * (float)rand() / (float)RAND_MAX
			  : kind == 1 ? (i % 2 ? 0.3f : 1) * size
				      : (i % 2 ? 0.02f : 1) * size;
		float x = cx + r * cosf(a) + (float)(c % 5), y = cy + r * sinf(a) - (float)(c % 3);
		/* along one side down, the other up; the square's sides 3 points each */
		float side = (float)(i % 3) / 3, x0 = cx - size + 2 * size * (float)c / (float)calls;

		if (kind == 3 && c + 1 < calls) {
			float t = (float)(i < per / 2 ? i : per - 1 - i) / (float)(per / 2 - 1);

			x = x0 + 5 * size * (t - 0.5f) + (i < per / 2 ? 0 : 1);
			y = cy - size + 2 * size * t;
		} else if (kind == 3) {
			x = cx + size * (i < 3 ? 2 * side - 1 : i < 6 ? 1 : i < 9 ? 1 - 2 * side : -1);
			y = cy + size * (i < 3 ? -1 : i < 6 ? 2 * side - 1 : i < 9 ? 1 : 1 - 2 * side);
		}
		pts[c * per + i] = (struct proto_point){x, y};
	}
}

/*
 * A batch's fill call after calls that wrote the stencil and the clip
 * mask is charged the runs they may have left under it (band.c's
 * written_runs): batches of 2 to 40 polygons of 3 to 12 points piled on
 * one another (random, stars, spikes, and slivers under a square over
 * them all), through a target that
 * increments the stencil and intersects or replaces the clip mask, or
 * writes one of them, aliased, exact and grid4, over stencils of one
 * value and of runs. Drawn call by call in process, each call's pixels and
 * runs over what the calls before it left: in every row the target's part
 * of the profile is at least their sum (at BAND_TARGET_ONE a pixel and
 * BAND_TARGET_RUN a run, or BAND_TARGET_PIXEL a pixel), and what the last
 * call adds to it (the profile less that of the batch without it) at
 * least the last call's.
 */
static void written_targets_bound_the_runs_left(void)
{
	static uint32_t px[TW * TH];
	static uint8_t v[TW * TH], mk[TW * TH];
	static uint64_t diff[TH], prior[TH];
	static double least[TH], least_last[TH];
	static const enum raster_aa modes[] = {RASTER_AA_NONE, RASTER_AA_EXACT, RASTER_AA_GRID4};
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_surface s = {px, TW, TH, TW, {0, 0, TW, TH}, NULL};
	struct raster_stencil stencil = {v, TW, TH, TW};
	struct raster_mask mask = {mk, TW, TH, TW};
	struct raster_stencil_test test = {RASTER_STENCIL_ALWAYS,    1,	  0xff, RASTER_STENCIL_KEEP,
					   RASTER_STENCIL_INCR_WRAP, 0xff};

	CHECK(ctx != NULL, "no context");
	srand(37);
	for (int k = 0; ctx && k < 216; k++) {
		struct raster_style st = raster_style_default();
		struct raster_target t = {&stencil, &test, &mask, &mask,
					  k % 2 ? RASTER_MASK_INTERSECT : RASTER_MASK_REPLACE, false};
		uint32_t calls = 2 + (uint32_t)rand() % 39, per = 3 + (uint32_t)rand() % 10;
		float cx = TW * (0.2f + 0.6f * (float)rand() / (float)RAND_MAX);
		float cy = TH * (0.2f + 0.6f * (float)rand() / (float)RAND_MAX);
		float size = 2 + 80 * (float)rand() / (float)RAND_MAX;
		bool rough = k / 54 % 2 && k / 18 % 4 != 3;

		st.aa = modes[k / 2 % 3];
		if (k / 6 % 3 == 1)
			t.stencil = NULL;
		else if (k / 6 % 3 == 2)
			t.mask_out = NULL;
		/* few slivers over a large polygon: its pixels' runs those they leave */
		if (k / 18 % 4 == 3)
			per = 12, calls = 6 + calls % 10, size = 60 + size / 4;
		for (uint32_t c = 0; c < calls; c++)
			pile_points(k / 18 % 4, c, calls, per, cx, cy, size);
		/* one value under the slivers, so that their runs decide */
		stencil_runs(v, rough ? 2 : 0);
		for (int32_t i = 0; i < TW * TH; i++)
			mk[i] = (uint8_t)(rough ? 255 - i % 7 * 20 : 255);
		target_rows(pts, (calls - 1) * per, calls - 1, true, &st, &t, prior);
		target_rows(pts, calls * per, calls, true, &st, &t, diff);
		memset(least, 0, sizeof(least));
		for (uint32_t c = 0; c < calls; c++) {
			static struct raster_point q[16];

			for (uint32_t i = 0; i < per; i++)
				q[i] = (struct raster_point){pts[c * per + i].x, pts[c * per + i].y};
			memset(px, 0, sizeof(px));
			s.target = NULL;
			CHECK(raster_fill_polygon(ctx, &s, q, &per, 1, &st) >= 0, "fill failed");
			for (int32_t y = 0; y < TH; y++) {
				uint64_t n = row_covered(px, y), runs = row_runs_masked(px, v, mk, y);

				double one = (double)n * BAND_TARGET_ONE +
					     fmin((double)runs * BAND_TARGET_RUN,
						  (double)n * (BAND_TARGET_PIXEL - BAND_TARGET_ONE));

				least[y] += one;
				least_last[y] = one;
			}
			s.target = &t;
			CHECK(raster_fill_polygon(ctx, &s, q, &per, 1, &st) >= 0, "fill failed");
		}
		s.target = NULL;
		for (int32_t y = 0; y < TH; y++) {
			CHECK((double)diff[y] >= least[y],
			      "batch %d (%u calls of %u points, aa %d, mask op %d) row %d: %llu "
			      "charged, %.0f least",
			      k, calls, per, (int)st.aa, (int)t.mask_op, y, (unsigned long long)diff[y],
			      least[y]);
			CHECK((double)diff[y] - (double)prior[y] >= least_last[y],
			      "batch %d (%u calls of %u points, aa %d, mask op %d) row %d: the last "
			      "call charged %.0f, %.0f least",
			      k, calls, per, (int)st.aa, (int)t.mask_op, y,
			      (double)diff[y] - (double)prior[y], least_last[y]);
		}
	}
	raster_ctx_destroy(ctx);
}

/*
 * Through a target whose mask is replaced or intersected, each fill call
 * zeroes the mask over the whole clip outside its box, however little it
 * covers: batches of polygons of no point, of a pixel, outside the clip
 * and across it, drawn call by call in process over a clip inside the
 * surface with the mask set to 255 before each call, so that every byte
 * a call zeroes shows. In every row the profile charges at least
 * BAND_MASK_ROW for each call that wrote the row and BAND_MASK_PIXEL for
 * each byte written there.
 */
static void cleared_masks_cost_every_call_the_clip(void)
{
	static uint32_t px[TW * TH];
	static uint8_t mk[TW * TH];
	static uint32_t counts[PROTO_MAX_CONTOURS];
	static struct raster_point q[PROTO_MAX_POINTS];
	static double least[TH];
	static const enum raster_aa modes[] = {RASTER_AA_NONE, RASTER_AA_EXACT, RASTER_AA_GRID4};
	const struct raster_rect clip = {30, 20, TW - 30, TH - 20};
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_surface s = {px, TW, TH, TW, clip, NULL};
	struct raster_mask mask = {mk, TW, TH, TW};
	struct proto_request req = {.opcode = PROTO_POLYGONS};
	uint64_t prep;
	double points;

	CHECK(ctx != NULL, "no context");
	srand(41);
	for (int k = 0; ctx && k < 12; k++) {
		struct raster_style st = raster_style_default();
		struct raster_target t = {NULL, NULL, NULL, &mask,
					  k % 2 ? RASTER_MASK_INTERSECT : RASTER_MASK_REPLACE, false};
		uint32_t calls = 8 + (uint32_t)rand() % 24, n = 0;

		st.aa = modes[k / 2 % 3];
		for (uint32_t c = 0; c < calls; c++) {
			/* none, a pixel in the clip, one beyond it, a triangle across it */
			float x = (float)(rand() % TW), y = (float)(rand() % TH);
			float big = c % 4 == 3 ? TW : 1;

			counts[c] = c % 4 ? 3 : 0;
			if (c % 4 == 2)
				y = (float)(rand() % clip.y0);
			for (uint32_t i = 0; i < counts[c]; i++)
				pts[n + i] = (struct proto_point){x + (i == 1 ? big : 0),
								  y + (i == 2 ? big : 0)};
			n += counts[c];
		}
		req.u.polygon.ncontours = calls, req.u.polygon.npoints = n;
		req.u.polygon.counts = counts, req.u.polygon.pts = (const struct proto_points *)pts;
		s.target = &t;
		band_profile(&req, &st, NULL, &s, rows, &prep, &points);
		memset(least, 0, sizeof(least));
		for (uint32_t c = 0, j = 0; c < calls; j += counts[c++]) {
			for (uint32_t i = 0; i < counts[c]; i++)
				q[i] = (struct raster_point){pts[j + i].x, pts[j + i].y};
			memset(mk, 255, sizeof(mk));
			CHECK(raster_fill_polygon(ctx, &s, q, &counts[c], 1, &st) >= 0,
			      "fill failed");
			for (int32_t y = 0; y < TH; y++) {
				uint32_t zeroed = 0;

				for (int32_t x = 0; x < TW; x++)
					zeroed += mk[y * TW + x] != 255;
				least[y] += zeroed ? BAND_MASK_ROW + zeroed * BAND_MASK_PIXEL : 0;
			}
		}
		for (int32_t y = clip.y0; y < clip.y1; y++)
			CHECK((double)rows[y - clip.y0] >= least[y],
			      "batch %d (%u calls, aa %d, mask op %d) row %d: %llu charged, %.0f least",
			      k, calls, (int)st.aa, (int)t.mask_op, y,
			      (unsigned long long)rows[y - clip.y0], least[y]);
	}
	raster_ctx_destroy(ctx);
}

/* per (1/100) more in out[y] for each pixel of row y of the box of px's covered pixels. */
static void add_box_rows(const uint32_t *px, uint64_t *out, uint64_t per)
{
	int32_t x0 = TW, x1 = -1, y0 = TH, y1 = -1;

	for (int32_t y = 0; y < TH; y++)
		for (int32_t x = 0; x < TW; x++)
			if (px[y * TW + x]) {
				x0 = x < x0 ? x : x0, x1 = x > x1 ? x : x1;
				y0 = y < y0 ? y : y0, y1 = y;
			}
	for (int32_t y = y0; y <= y1; y++)
		out[y] += (uint64_t)(x1 - x0 + 1) * per;
}

/*
 * rows: the profile of a MOTION of the one contour of *count points at q
 * (put in pts, as f32) moving by m, in style st onto s.
 */
static void profile_motion(const struct raster_motion *m, const struct raster_point *q,
			   const uint32_t *count, const struct raster_style *st,
			   const struct raster_surface *s)
{
	struct proto_request req = {.opcode = PROTO_MOTION};
	uint64_t prep;
	double points;

	for (uint32_t i = 0; i < *count; i++)
		pts[i] = (struct proto_point){(float)q[i].x, (float)q[i].y};
	req.u.motion.m = (struct proto_motion){m->samples,
					       (uint32_t)m->time,
					       m->seed,
					       1,
					       m->pivot.x,
					       m->pivot.y,
					       {m->from.tx, m->from.ty, m->from.angle, m->from.scale},
					       {m->to.tx, m->to.ty, m->to.angle, m->to.scale}};
	req.u.motion.poly = (struct proto_runs){1, *count, count, (const struct proto_points *)pts};
	band_profile(&req, st, NULL, s, rows, &prep, &points);
}

/*
 * A MOTION's instants lie where the rasterizer takes them: its regular,
 * jittered and stochastic times (raster_motion_time), not the regular
 * ones alone. Motions of 1 to 8 samples of random polygons and stars a
 * third of the layer's size that cross it so fast that only an instant
 * within 10^-3 of the shutter of one chosen sample is near it (an instant
 * the regular times miss), or of 1 to 64 samples of polygons of 3 to 6
 * points over the layer moving slowly (their boxes' pixels the most of
 * their work): in every row the profile charges at
 * least 0.45 for each pixel of the box of what each instant covers (the
 * instant drawn alone, a motion of one pose: drawn and summed over its
 * box) and 3 for each pixel of the motion's picture (its blend).
 */
static void motions_cost_their_instants(void)
{
	static uint32_t px[TW * TH];
	static uint64_t covered[TH];
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_surface s = {px, TW, TH, TW, {0, 0, TW, TH}, NULL};

	CHECK(ctx != NULL, "no context");
	srand(31);
	for (int k = 0; ctx && k < 240; k++) {
		struct raster_style st = raster_style_default();
		bool slow = k / 3 % 2 == 0;
		uint32_t n = 3 + (uint32_t)rand() % (slow ? 4 : 30), count = n;
		static struct raster_point q[64];
		struct raster_motion m = {{TW / 2.0, TH / 2.0},
					  {0, 0, 0, 1},
					  {0, 0, 0, 1},
					  1 + (uint32_t)rand() % (slow ? 64 : 8),
					  (enum raster_time)(k % 3),
					  (uint32_t)rand()};
		double fast = slow ? 60 : 1e6, t, sx = rand() % 2 ? 1 : -1, shrink = slow ? 1 : 3;

		st.aa = k / 6 % 2 ? RASTER_AA_EXACT : RASTER_AA_NONE;
		attack_points(k % 2 ? 6 : 0, n, 10);
		for (uint32_t i = 0; i < n; i++)
			q[i] = (struct raster_point){(pts[i].x - TW / 2.0) / shrink + TW / 2.0,
						     (pts[i].y - TH / 2.0) / shrink + TH / 2.0};
		/* the chosen sample's instant over the layer, the others far from it when fast */
		t = raster_motion_time(&m, (uint32_t)rand() % m.samples);
		m.from = (struct raster_pose){-sx * fast * t, -fast * t / 3, -t, 1 + t};
		m.to = (struct raster_pose){sx * fast * (1 - t), fast * (1 - t) / 3, 1 - t,
					    1 - (1 - t) / 2};
		memset(covered, 0, sizeof(covered));
		for (uint32_t i = 0; i < m.samples; i++) {
			double u = raster_motion_time(&m, i);
			struct raster_pose at = {m.from.tx + u * (m.to.tx - m.from.tx),
						 m.from.ty + u * (m.to.ty - m.from.ty),
						 m.from.angle + u * (m.to.angle - m.from.angle),
						 m.from.scale + u * (m.to.scale - m.from.scale)};
			struct raster_motion one = {m.pivot, at, at, 1, RASTER_TIME_REGULAR, 0};

			memset(px, 0, sizeof(px));
			CHECK(raster_fill_polygon_motion(ctx, &s, q, &count, 1, &one, &st) >= 0,
			      "instant %u failed", i);
			add_box_rows(px, covered, 45);
		}
		memset(px, 0, sizeof(px));
		CHECK(raster_fill_polygon_motion(ctx, &s, q, &count, 1, &m, &st) >= 0,
		      "motion %d failed", k);
		for (int32_t y = 0; y < TH; y++)
			if (row_covered(px, y) * 300 > covered[y])
				covered[y] = row_covered(px, y) * 300;
		profile_motion(&m, q, &count, &st, &s);
		for (int32_t y = 0; y < TH; y++)
			CHECK(rows[y] * 100 >= covered[y],
			      "motion %d (%u points, %u samples, time %d, aa %d) row %d: %llu charged, "
			      "%.2f covered",
			      k, n, m.samples, (int)m.time, (int)st.aa, y, (unsigned long long)rows[y],
			      covered[y] / 100.0);
	}
	raster_ctx_destroy(ctx);
}

/*
 * Poses whose differences overflow (from -1e308 to +1e308) are posed half
 * way at 0, as the rasterizer interpolates them, not at the infinity of
 * from + t (to - from): a rectangle over most of the layer, its one
 * instant drawn in process, is charged at least 3 a pixel it covers in
 * every row (the row test above), aliased and exact, moving in x, y,
 * angle and all three.
 */
static void motions_pose_as_drawn(void)
{
	static uint32_t px[TW * TH];
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_surface s = {px, TW, TH, TW, {0, 0, TW, TH}, NULL};
	static struct raster_point q[4] = {{2, 2}, {TW - 2, 2}, {TW - 2, TH - 2}, {2, TH - 2}};
	uint32_t count = 4;

	CHECK(ctx != NULL, "no context");
	for (int k = 0; ctx && k < 8; k++) {
		struct raster_style st = raster_style_default();
		double big = 1e308, x = k % 4 == 0 || k % 4 == 3 ? big : 0;
		double y = k % 4 == 1 || k % 4 == 3 ? big : 0, a = k % 4 >= 2 ? big : 0;
		struct raster_motion m = {{TW / 2.0, TH / 2.0},
					  {-x, -y, -a, 1},
					  {x, y, a, 1},
					  1,
					  RASTER_TIME_REGULAR,
					  0};

		st.aa = k >= 4 ? RASTER_AA_EXACT : RASTER_AA_NONE;
		memset(px, 0, sizeof(px));
		CHECK(raster_fill_polygon_motion(ctx, &s, q, &count, 1, &m, &st) >= 0,
		      "motion %d failed", k);
		profile_motion(&m, q, &count, &st, &s);
		for (int32_t y0 = 0; y0 < TH; y0++)
			CHECK(rows[y0] >= row_covered(px, y0) * 3,
			      "motion %d (aa %d) row %d: %llu charged, %llu pixels covered", k,
			      (int)st.aa, y0, (unsigned long long)rows[y0],
			      (unsigned long long)row_covered(px, y0));
	}
	raster_ctx_destroy(ctx);
}

/*
 * A plain fill's pixel, aliased or exact, is charged only where its
 * edges' triangles from its points' mean reach in its row (band.c's
 * add_call_box): MULTIPLY adds 0.3 to each pixel charged (op_fill_cost),
 * so the profile under MULTIPLY less under SRC_OVER, over 0.3, counts
 * the pixels charged in each row, each range of them rounded up once (at
 * most a pixel for each of the call's points). In every row that count
 * is at least the pixels the rasterizer covers there (counted on a
 * surface drawn in process), for the attack shapes above, one polygon or
 * a batch, both fill rules.
 */
static void plain_fills_cost_the_pixels_they_cover(void)
{
	static uint32_t px[TW * TH];
	static uint64_t over[TH];
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_surface s = {px, TW, TH, TW, {0, 0, TW, TH}, NULL};

	CHECK(ctx != NULL, "no context");
	srand(29);
	for (int k = 0; ctx && k < 320; k++) {
		struct raster_style st = raster_style_default();
		struct attack a = attack_shape(k);
		int kind = a.kind;
		uint32_t n = a.n, ncontours = a.ncontours;
		static uint32_t counts[PROTO_MAX_CONTOURS];
		struct proto_request req = {.opcode = a.each ? PROTO_POLYGONS : PROTO_POLYGON};
		uint64_t prep;
		double points;

		st.aa = k / 16 % 2 ? RASTER_AA_EXACT : RASTER_AA_NONE;
		st.rule = k / 32 % 2 ? RASTER_FILL_EVEN_ODD : RASTER_FILL_NONZERO;
		for (uint32_t i = 0; i < ncontours; i++)
			counts[i] = n / ncontours;
		req.u.polygon.ncontours = ncontours, req.u.polygon.npoints = n;
		req.u.polygon.counts = counts, req.u.polygon.pts = (const struct proto_points *)pts;
		band_profile(&req, &st, NULL, &s, rows, &prep, &points);
		memcpy(over, rows, sizeof(over));
		st.blend = RASTER_BLEND_MULTIPLY;
		band_profile(&req, &st, NULL, &s, rows, &prep, &points);
		st.blend = RASTER_BLEND_SRC_OVER;
		fill_points(ctx, &s, pts, n, ncontours, a.each, &st);
		for (int32_t y = 0; y < TH; y++) {
			uint64_t c = row_covered(px, y);

			CHECK((double)(rows[y] - over[y]) / 0.3 + n >= (double)c,
			      "shape %d (kind %d, %u points, %u contours, aa %d) row %d: %.0f pixels "
			      "charged, %llu covered",
			      k, kind, n, ncontours, (int)st.aa, y, (double)(rows[y] - over[y]) / 0.3,
			      (unsigned long long)c);
		}
	}
	raster_ctx_destroy(ctx);
}

/*
 * Convex and y-monotone rings, the shapes whose fill calls take the
 * rasterizer's convex paths (band.c's COST_CONVEX_*), made to draw many
 * rows or pixels for little charge: kind 0 random triangles, 1 slivers
 * 0.3 px across whose sides move up to 300 px a row, 2 columns 1-3 px
 * wide down the layer, 3 rings of 5-16 points whose two chains zigzag
 * (monotone, not convex), 4 columns 3 px wide on the layer's left border
 * (not clipped),
 * 5 tiny quads, 6 trapezoids of level sides 1 px across at the top,
 * the layer's width at the bottom; n points a ring, the rings' points
 * into pts: their count.
 */
static uint32_t convex_attack(int kind, uint32_t rings, uint32_t n)
{
	for (uint32_t c = 0; c < rings; c++) {
		float r = (float)rand() / (float)RAND_MAX, cx = 20 + (TW - 40) * r;
		float cy = 20 + (TH - 40) * (float)rand() / (float)RAND_MAX, s = 300 * r;

		for (uint32_t i = 0; i < n; i++) {
			struct proto_point *q = &pts[c * n + i];
			float t = (float)(i + 1) / (float)(n / 2 + 1);

			if (kind == 0)
				*q = (struct proto_point){TW * (float)rand() / (float)RAND_MAX,
							  TH * (float)rand() / (float)RAND_MAX};
			else if (kind == 1)
				*q = (struct proto_point){(i >= 2 ? TW - 10.0f : 10.0f) +
								  (i == 1 || i == 2 ? 0.3f : 0),
							  cy / 4 + (i >= 2 ? 1 + TW / (1 + s) : 0)};
			else if (kind == 2)
				*q = (struct proto_point){cx + (i == 1 || i == 2 ? 1 + 2 * r : 0),
							  i >= 2 ? TH - 0.5f : 0.5f};
			else if (kind == 3 && i < n / 2)
				*q = (struct proto_point){cx + (i % 2 ? 15.0f : 0), cy - 15 + 30 * t};
			else if (kind == 3)
				*q = (struct proto_point){cx - 20 - (i % 2 ? 15.0f : 0),
							  cy + 15 - 30 * (float)(i - n / 2) / (float)(n - n / 2)};
			else if (kind == 4)
				*q = (struct proto_point){i == 1 || i == 2 ? 3 : 0, i >= 2 ? TH : 0};
			else if (kind == 5)
				*q = (struct proto_point){cx + (i == 1 || i == 2 ? 0.1f : 0),
							  cy + (i >= 2 ? 0.1f : 0)};
			else
				*q = (struct proto_point){i == 0 ? cx : i == 1 ? cx + 1 : i == 2 ? TW - 2 : 1,
							  i >= 2 ? cy : 1.5f};
		}
	}
	return rings * n;
}

/*
 * A convex or monotone ring's fill call walks its rows (aliased: two
 * edges stepped and a span, 4-11 ns a row of a narrow one measured, the
 * row 4 below fetched; exact, the closed form's, more) and blends each
 * pixel it draws (0.084-0.11 ns aliased, 0.14 exact on a rectangle over
 * most of 800 x 480): in every row the profile is at least 14 and a
 * pixel drawn there 0.14 aliased, 0.2 exact (counted on a surface drawn
 * in process), for the attack shapes above, one polygon or a batch,
 * aliased and exact; and
 * so does a column on the layer's left border pushed 1/64 px past it
 * (clipped, so filled by the general paths at their rates: `rasterbench
 * cost`'s clipped columns take what those on the convex paths do).
 */
static void convex_fills_cost_the_rows_they_draw(void)
{
	static uint32_t px[TW * TH];
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_surface s = {px, TW, TH, TW, {0, 0, TW, TH}, NULL};

	CHECK(ctx != NULL, "no context");
	srand(23);
	for (int k = 0; ctx && k < 420; k++) {
		struct raster_style st = raster_style_default();
		int kind = k % 7;
		uint32_t n = kind == 0 ? 3 : kind == 3 ? 5 + (uint32_t)rand() % 12 : 4;
		uint32_t rings = k / 7 % 2 ? 1 + (uint32_t)rand() % 8 : 1;
		struct proto_request req = {.opcode = rings > 1 ? PROTO_POLYGONS : PROTO_POLYGON};
		uint32_t counts[8] = {n, n, n, n, n, n, n, n}, total = convex_attack(kind, rings, n);
		uint64_t prep;
		double points;

		st.aa = k / 14 % 2 ? RASTER_AA_EXACT : RASTER_AA_NONE;
		req.u.polygon.ncontours = rings, req.u.polygon.npoints = total;
		req.u.polygon.counts = counts, req.u.polygon.pts = (const struct proto_points *)pts;
		/* a column on the border, then pushed past it */
		for (int past = 0; past < 1 + (kind == 4 && rings == 1); past++) {
			if (past)
				pts[0].x = -1.0f / 64;
			band_profile(&req, &st, NULL, &s, rows, &prep, &points);
			fill_points(ctx, &s, pts, total, rings, true, &st);
			for (int32_t y = 0; y < TH; y++) {
				uint64_t c = 0;

				for (int32_t x = 0; x < TW; x++)
					c += px[y * TW + x] != 0;
				CHECK(!c || (double)rows[y] >= 14 + (st.aa ? 0.2 : 0.14) * (double)c,
				      "shape %d (kind %d, %u rings of %u points, aa %d%s) row %d: %llu "
				      "charged, %llu pixels drawn",
				      k, kind, rings, n, (int)st.aa, past ? ", past the border" : "", y,
				      (unsigned long long)rows[y], (unsigned long long)c);
			}
		}
	}
	raster_ctx_destroy(ctx);
}

/* Past this many pieces in a row, the exact fill resolves none of its pixels. */
#define ROW_PIECES 256

/*
 * The steps the exact fill takes where pieces of one polygon's row y
 * meet (raster/fill_overlap.c), from the polygon's n points p alone: in
 * each pixel its fill wrote (px, row y of TW) holding k >= 2 pieces
 * inside it (at most 24) and l parts left of it (those not a whole row
 * high; at most 48), 2 + 2 (k + l) events and the crossings of its
 * inside parts, each strip between two events k + l steps; each such
 * pixel also scans the row's m pieces and sorts its ev events (by
 * insertion, about ev^2 / 4 moves, up to 32; past that by qsort, some
 * ev log2(ev) calls of its comparison, 3 steps each).
 */
static double strip_steps(const struct proto_point *p, uint32_t n, int32_t y, const uint32_t *px)
{
	static double xa[ROW_PIECES], xb[ROW_PIECES], ya[ROW_PIECES], yb[ROW_PIECES];
	uint32_t m = 0;
	double steps = 0;

	for (uint32_t i = 0; i < n; i++) {
		struct proto_point a = p[i], e = p[(i + 1) % n];
		double y0 = fmax(fmin(a.y, e.y), y), y1 = fmin(fmax(a.y, e.y), y + 1.0);

		if (a.y == e.y || !(y0 < y1))
			continue;
		if (m == ROW_PIECES)
			return 0;
		xa[m] = a.x + (e.x - a.x) * ((y0 - a.y) / (e.y - a.y));
		xb[m] = a.x + (e.x - a.x) * ((y1 - a.y) / (e.y - a.y));
		ya[m] = y0, yb[m++] = y1;
	}
	for (int32_t c = 0; c < TW; c++) {
		double u0[64], v0[64], u1[64], v1[64];
		uint32_t k = 0, l = 0, ev = 2;

		for (uint32_t i = 0; px[c] && i < m; i++) {
			double lo = fmin(xa[i], xb[i]), hi = fmax(xa[i], xb[i]), t0, t1;

			if (lo >= c + 1)
				continue;
			if (hi <= c) {
				bool whole = ya[i] == y && yb[i] == y + 1.0;

				l += !whole, ev += 2 * !whole;
				continue;
			}
			l += lo < c, ev += 2 * (lo < c);
			if (k == 25)
				continue;
			/* the part inside [c, c + 1] */
			t0 = xa[i] == xb[i] ? 0 : ((xa[i] < xb[i] ? c : c + 1.0) - xa[i]) / (xb[i] - xa[i]);
			t1 = xa[i] == xb[i] ? 1 : ((xa[i] < xb[i] ? c + 1.0 : c) - xa[i]) / (xb[i] - xa[i]);
			t0 = fmax(0, fmin(1, t0)), t1 = fmax(0, fmin(1, t1));
			u0[k] = xa[i] + (xb[i] - xa[i]) * t0, v0[k] = ya[i] + (yb[i] - ya[i]) * t0;
			u1[k] = xa[i] + (xb[i] - xa[i]) * t1, v1[k++] = ya[i] + (yb[i] - ya[i]) * t1;
			ev += 2;
		}
		if (k < 2 || k > 24 || l > 48)
			continue;
		for (uint32_t i = 0; i < k; i++)
			for (uint32_t j = 0; j < i; j++) {
				double d1 = (u1[i] - u0[i]) * (v0[j] - v0[i]) - (v1[i] - v0[i]) * (u0[j] - u0[i]);
				double d2 = (u1[i] - u0[i]) * (v1[j] - v0[i]) - (v1[i] - v0[i]) * (u1[j] - u0[i]);
				double d3 = (u1[j] - u0[j]) * (v0[i] - v0[j]) - (v1[j] - v0[j]) * (u0[i] - u0[j]);
				double d4 = (u1[j] - u0[j]) * (v1[i] - v0[j]) - (v1[j] - v0[j]) * (u1[i] - u0[j]);

				ev += d1 * d2 < 0 && d3 * d4 < 0;
			}
		steps += (ev - 1.0) * (k + l) + m + (ev > 32 ? 3 * ev * log2(ev) : ev * ev / 4.0);
	}
	return steps;
}

/*
 * Polygons of POLYGONS that try to beat the exact overlap's terms, npoly
 * of them, their counts in counts: kind 0 zigzags 3 px wide down the
 * layer, their points in an order that makes their edges cross; 1 the
 * same within a row or four; 2 zigzags across the layer within one row;
 * 3 the same over ten rows, each edge nearly level; 4 tiny random
 * polygons piled in one place; 5 spirals; 6 one random polygon of 48
 * points among tiny ones; 7 stars of differing points in the same rows.
 */
static uint32_t overlap_attack(int kind, uint32_t *counts, uint32_t npoly)
{
	uint32_t t = 0;

	for (uint32_t c = 0; c < npoly; c++) {
		uint32_t n = kind == 6 && c == 0 ? 48 : kind == 7 ? 5 + c % 20 : 4 + (uint32_t)rand() % 21;
		float w = kind == 1 ? 1.0f + (float)(rand() % 3) : kind >= 2 && kind <= 3 ? TW - 10.0f : 3;
		float h = kind == 0 ? TH - 20.0f : kind == 1 ? (float)(1 + rand() % 4) : kind == 3 ? 10.0f : 0.7f;

		counts[c] = n;
		for (uint32_t i = 0; i < n; i++, t++) {
			float r = (float)rand() / (float)RAND_MAX, a = (float)(2 * M_PI * i / n);

			if (kind <= 3)
				pts[t] = (struct proto_point){5 + (i % 2 ? w : 0) + 0.01f * (float)i,
							      10.3f + (float)(i * 13 % n) * h / (float)n};
			else if (kind == 4 || (kind == 6 && c > 0))
				pts[t] = (struct proto_point){100 + 6 * r, 50 + 6 * (float)rand() / (float)RAND_MAX};
			else if (kind == 6)
				pts[t] = (struct proto_point){TW * r, TH * (float)rand() / (float)RAND_MAX};
			else if (kind == 5)
				pts[t] = (struct proto_point){TW / 2.0f + (float)i / n * 120 * cosf(3 * a),
							      TH / 2.0f + (float)i / n * 120 * sinf(3 * a)};
			else
				pts[t] = (struct proto_point){TW / 2.0f + (i % 2 ? 20.0f : 190.0f) * cosf(2 * a),
							      150 + (i % 2 ? 1.0f : 3.0f) * sinf(2 * a)};
		}
	}
	return t;
}

/*
 * An exact fill's row costs at least 1 (ns) for each strip step its
 * overlap pixels take (strip_steps, on the pixels the rasterizer wrote;
 * measured at 1.1-2.6 ns a step): POLYGONS of the attack shapes above,
 * each polygon drawn on its own as the daemon draws them.
 */
static void overlap_bound_covers_the_strips(void)
{
	static uint32_t px[TW * TH], counts[PROTO_MAX_CONTOURS];
	static struct raster_point q[PROTO_MAX_POINTS];
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_surface s = {px, TW, TH, TW, {0, 0, TW, TH}, NULL};
	struct raster_style st = raster_style_default();
	double charged = 0, stepped = 0;

	CHECK(ctx != NULL, "no context");
	st.aa = RASTER_AA_EXACT;
	srand(19);
	for (int r = 0; ctx && r < 64; r++) {
		int kind = r % 8;
		uint32_t npoly = 8 + (uint32_t)rand() % 24, n = overlap_attack(kind, counts, npoly);
		struct proto_request req = {.opcode = PROTO_POLYGONS};
		uint64_t prep;
		double points;

		req.u.polygon.ncontours = npoly, req.u.polygon.npoints = n;
		req.u.polygon.counts = counts, req.u.polygon.pts = (const struct proto_points *)pts;
		band_profile(&req, &st, NULL, &s, rows, &prep, &points);
		memset(px, 0, sizeof(px));
		for (uint32_t i = 0; i < n; i++)
			q[i] = (struct raster_point){pts[i].x, pts[i].y};
		for (uint32_t c = 0, k = 0; c < npoly; k += counts[c++])
			CHECK(raster_fill_polygon(ctx, &s, q + k, counts + c, 1, &st) >= 0, "fill failed");
		for (int32_t y = 0; y < TH; y++) {
			double steps = 0;

			for (uint32_t c = 0, k = 0; c < npoly; k += counts[c++])
				steps += strip_steps(pts + k, counts[c], y, px + y * TW);
			charged += (double)rows[y];
			stepped += steps;
			CHECK((double)rows[y] >= steps,
			      "request %d (kind %d, %u polygons) row %d: %llu charged, %.0f steps", r,
			      kind, npoly, y, (unsigned long long)rows[y], steps);
		}
	}
	CHECK(stepped > 1e7, "the attacks took only %.0f steps", stepped);
	CHECK(charged < 40 * stepped, "the rows charged %.0f for %.0f steps", charged, stepped);
	raster_ctx_destroy(ctx);
}

/*
 * A random polygon of 64 to 320 points in a small box (30 x 30, 60 x 60,
 * 100 x 20, 390 x 60), one POLYGON (its pairs charged up to 256): nearly every pixel of its box holds
 * pieces crossing and parts left of it that end in the row: the polygon
 * costs at least 3 (ns) for each step its overlap pixels take (strip_steps;
 * 2.9-3.2 measured for 256 points in 30 x 30 and 60 x 60, 1.9-2.3 in
 * 790 x 60 and 390 x 60, more for fewer points), and each row at least
 * 1.2 (the pair and step terms alone charged 2.1-2.8 a step in all, down
 * to 1.0 in a row).
 */
static void boxed_random_polygons_cost_their_pixels(void)
{
	static const float box[][2] = {{30, 30}, {60, 60}, {100, 20}, {390, 60}};
	static const uint32_t points[] = {64, 128, 256, 320};
	static uint32_t px[TW * TH];
	static struct raster_point q[320];
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_surface s = {px, TW, TH, TW, {0, 0, TW, TH}, NULL};
	struct raster_style st = raster_style_default();
	double stepped = 0;

	CHECK(ctx != NULL, "no context");
	st.aa = RASTER_AA_EXACT;
	for (size_t k = 0; ctx && k < sizeof(box) / sizeof(*box); k++)
		for (size_t j = 0; j < sizeof(points) / sizeof(*points); j++) {
			struct proto_request req = {.opcode = PROTO_POLYGON};
			uint32_t n = points[j];
			uint64_t prep;
			double pts_kept, steps = 0, charged = 0;

			random_points(n, 5.25f, 20.25f, box[k][0], box[k][1]);
			req.u.polygon.ncontours = 1, req.u.polygon.npoints = n;
			req.u.polygon.counts = &n, req.u.polygon.pts = (const struct proto_points *)pts;
			band_profile(&req, &st, NULL, &s, rows, &prep, &pts_kept);
			memset(px, 0, sizeof(px));
			for (uint32_t i = 0; i < n; i++)
				q[i] = (struct raster_point){pts[i].x, pts[i].y};
			CHECK(raster_fill_polygon(ctx, &s, q, &n, 1, &st) >= 0, "fill failed");
			for (int32_t y = 0; y < TH; y++) {
				double row = strip_steps(pts, n, y, px + y * TW);

				steps += row;
				charged += (double)rows[y];
				CHECK((double)rows[y] >= 1.2 * row,
				      "%u points in %.0f x %.0f, row %d: %llu charged, %.0f steps", n,
				      (double)box[k][0], (double)box[k][1], y,
				      (unsigned long long)rows[y], row);
			}
			CHECK(charged >= 3 * steps, "%u points in %.0f x %.0f: %.0f charged, %.0f steps",
			      n, (double)box[k][0], (double)box[k][1], charged, steps);
			stepped += steps;
		}
	CHECK(stepped > 1e7, "the polygons took only %.0f steps", stepped);
	raster_ctx_destroy(ctx);
}

/*
 * The aliased fill's sort of row y's edges (raster/fill_aliased.c) from
 * the n points p alone: the pairs of edges sampled both at row y and the
 * next whose order there differs (the insertion sort's moves) in *moves,
 * the edges sampled at y returned.
 */
static uint32_t row_reorders(const struct proto_point *p, uint32_t n, int32_t y, double *moves)
{
	static double x0[PROTO_MAX_POINTS], x1[PROTO_MAX_POINTS];
	double c0 = y + 0.5, c1 = y + 1.5;
	uint32_t e = 0, m = 0;

	for (uint32_t i = 0; i < n; i++) {
		struct proto_point a = p[i], c = p[(i + 1) % n];
		double lo = fmin(a.y, c.y), hi = fmax(a.y, c.y);

		if (!(lo <= c0 && c0 < hi))
			continue;
		e++;
		if (!(c1 < hi))
			continue;
		x0[m] = a.x + (c.x - a.x) * ((c0 - a.y) / (c.y - a.y));
		x1[m++] = a.x + (c.x - a.x) * ((c1 - a.y) / (c.y - a.y));
	}
	*moves = 0;
	for (uint32_t i = 0; i < m; i++)
		for (uint32_t j = 0; j < i; j++)
			*moves += (x0[i] - x0[j]) * (x1[i] - x1[j]) < 0;
	return e;
}

/*
 * A random aliased polygon of 256 to 2,048 points in a box of 60 x 60,
 * 390 x 60 or 200 x 200 (one POLYGON) reorders many of its edges every
 * row: each row costs at least 8 (ns) for each of its e edges, 1.5 for
 * each move of its insertion sort up to 4 e + 64 (fill_aliased.c's
 * cap) and 6 an edge more past it (measured: 20-24 ns an edge row in
 * such rows of 341 edges, 8 where edges change order little; the edge
 * rate alone charged 14).
 */
static void aliased_reorders_cost_their_moves(void)
{
	static const float box[][2] = {{60, 60}, {390, 60}, {200, 200}};
	struct raster_surface s = {NULL, TW, TH, TW, {0, 0, TW, TH}, NULL};
	struct raster_style st = raster_style_default();
	double over = 0;

	st.aa = RASTER_AA_NONE;
	for (size_t k = 0; k < sizeof(box) / sizeof(*box); k++)
		for (uint32_t n = 256; n <= 2048; n *= 2) {
			struct proto_request req = {.opcode = PROTO_POLYGON};
			uint64_t prep;
			double points;

			random_points(n, 5.25f, 20.25f, box[k][0], box[k][1]);
			req.u.polygon.ncontours = 1, req.u.polygon.npoints = n;
			req.u.polygon.counts = &n, req.u.polygon.pts = (const struct proto_points *)pts;
			band_profile(&req, &st, NULL, &s, rows, &prep, &points);
			for (int32_t y = 0; y < TH; y++) {
				double moves, most, work;
				uint32_t e = row_reorders(pts, n, y, &moves);

				most = 4.0 * e + 64;
				over += moves > most;
				work = 8.0 * e + 1.5 * fmin(moves, most) + (moves > most ? 6.0 * e : 0);
				CHECK((double)rows[y] >= work,
				      "%u points in %.0f x %.0f, row %d: %llu charged, %u edges, %.0f "
				      "moves",
				      n, (double)box[k][0], (double)box[k][1], y,
				      (unsigned long long)rows[y], e, moves);
			}
		}
	CHECK(over > 100, "only %.0f rows were sorted past the insertion's cap", over);
}

/* The whole profile's cost of an IMAGE of t into q with filter and blend on a 640 x 480 layer. */
static uint64_t image_cost_aa(const struct raster_texture *t, const double q[8],
			      enum raster_filter filter, enum raster_blend blend, enum raster_aa aa,
			      uint64_t *row_cost)
{
	uint32_t px[1];
	struct raster_surface s = {px, 640, 480, 640, {0, 0, 640, 480}, NULL};
	struct raster_style st = raster_style_default();
	struct raster_sampler smp = {t, filter, RASTER_WRAP_CLAMP, RASTER_WRAP_CLAMP};
	struct proto_request req = {.opcode = PROTO_IMAGE};
	uint64_t prep;
	double points;

	st.aa = aa;
	st.blend = blend;
	req.u.image.i = (struct proto_image){1, (uint32_t)filter};
	for (int i = 0; i < 4; i++)
		req.u.image.q[i] = (struct proto_point64){q[2 * i], q[2 * i + 1]};
	CHECK(band_profile(&req, &st, &smp, &s, rows, &prep, &points), "image not profiled");
	if (row_cost)
		*row_cost = rows[*row_cost];
	return sum(rows, 480) + prep;
}

static uint64_t image_cost(const struct raster_texture *t, const double q[8],
			   enum raster_filter filter, enum raster_blend blend, uint64_t *row_cost)
{
	return image_cost_aa(t, q, filter, blend, raster_style_default().aa, row_cost);
}

static void images_cost_their_pixels_by_filter(void)
{
	uint32_t texels[1];
	struct raster_texture opaque = {texels, 200, 100, 200, NULL, true}, clear = opaque;
	struct raster_texture mipped = clear;
	const double one[8] = {10, 250, 210, 250, 210, 350, 10, 350};
	const double scaled[8] = {10, 250, 310, 250, 310, 400, 10, 400};
	const double small[8] = {10, 250, 110, 250, 110, 300, 10, 300};
	const double layer[8] = {0, 0, 640, 0, 640, 480, 0, 480};
	const double huge[8] = {-1e15, -1e15, 1e15, -1e15, 1e15, 1e15, -1e15, 1e15};
	/* a square of side 200 turned by 45 degrees: 141 px either side of its centre */
	const double diamond[8] = {300, 100, 441.4, 241.4, 300, 382.8, 158.6, 241.4};
	uint64_t copy, blend, near, bil, tri, r0 = 300, r1 = 300, out = 100, top = 110, mid = 241;

	clear.opaque = false;
	mipped.mipmaps = texels;
	copy = image_cost(&opaque, one, RASTER_FILTER_BILINEAR, RASTER_BLEND_SRC_OVER, &out);
	blend = image_cost(&clear, one, RASTER_FILTER_BILINEAR, RASTER_BLEND_SRC_OVER, NULL);
	CHECK(out == 0, "a row outside the image costs %llu", (unsigned long long)out);
	CHECK(copy < blend, "1:1 opaque %llu, translucent %llu", (unsigned long long)copy,
	      (unsigned long long)blend);
	CHECK(image_cost(&opaque, one, RASTER_FILTER_BILINEAR, RASTER_BLEND_ADD, NULL) ==
			      image_cost(&clear, one, RASTER_FILTER_BILINEAR, RASTER_BLEND_ADD,
					 NULL) &&
		      image_cost(&clear, one, RASTER_FILTER_BILINEAR, RASTER_BLEND_ADD, NULL) >
			      blend,
	      "a 1:1 opaque image under ADD is blended as a translucent one, over SRC_OVER's");
	near = image_cost(&clear, scaled, RASTER_FILTER_NEAREST, RASTER_BLEND_SRC_OVER, NULL);
	bil = image_cost(&clear, scaled, RASTER_FILTER_BILINEAR, RASTER_BLEND_SRC_OVER, NULL);
	tri = image_cost(&mipped, scaled, RASTER_FILTER_TRILINEAR, RASTER_BLEND_SRC_OVER, NULL);
	CHECK(blend < near && near < bil && bil == tri,
	      "1:1 %llu, nearest %llu, bilinear %llu, "
	      "magnified trilinear %llu",
	      (unsigned long long)blend, (unsigned long long)near, (unsigned long long)bil,
	      (unsigned long long)tri);
	/* minified, trilinear samples two levels where bilinear takes its tables */
	CHECK(image_cost(&mipped, small, RASTER_FILTER_TRILINEAR, RASTER_BLEND_SRC_OVER, NULL) >
		      2 * image_cost(&mipped, small, RASTER_FILTER_BILINEAR, RASTER_BLEND_SRC_OVER,
				     NULL),
	      "a minified trilinear rectangle costs no more than a bilinear one");
	for (int op = RASTER_BLEND_SRC; op < RASTER_BLEND_COUNT; op++)
		CHECK(image_cost(&clear, scaled, RASTER_FILTER_NEAREST, (enum raster_blend)op,
				 NULL) > near,
		      "operator %d costs no more than SRC_OVER", op);
	/* the diamond covers its box's middle row across, its top row at a point */
	image_cost(&clear, diamond, RASTER_FILTER_BILINEAR, RASTER_BLEND_SRC_OVER, &top);
	image_cost(&clear, diamond, RASTER_FILTER_BILINEAR, RASTER_BLEND_SRC_OVER, &mid);
	CHECK(top * 4 < mid, "the diamond's row at its top %llu, at its middle %llu",
	      (unsigned long long)top, (unsigned long long)mid);
	/*
	 * under grid4, whose edges cost by their rows alike (the exact outline's by
	 * their pixels); its slabs' parts at their wider ends add a quarter
	 */
	CHECK(image_cost_aa(&clear, diamond, RASTER_FILTER_BILINEAR, RASTER_BLEND_SRC_OVER,
			    RASTER_AA_GRID4, NULL) * 4 <
		      image_cost_aa(
			      &clear,
			      (const double[8]){158.6, 100, 441.4, 100, 441.4, 382.8, 158.6, 382.8},
			      RASTER_FILTER_BILINEAR, RASTER_BLEND_SRC_OVER, RASTER_AA_GRID4, NULL) *
			      3,
	      "the diamond (half its box) costs over three quarters of its box");
	image_cost(&clear, layer, RASTER_FILTER_TRILINEAR, RASTER_BLEND_SRC_OVER, &r0);
	image_cost(&clear, huge, RASTER_FILTER_TRILINEAR, RASTER_BLEND_SRC_OVER, &r1);
	CHECK(r1 <= r0 + 100, "a row of a 10^15 quad %llu, of the layer's %llu",
	      (unsigned long long)r1, (unsigned long long)r0);
}

/* The whole profile's cost of a quad mesh over the 640 x 480 layer, u v over 0 .. k, sampling smp.
 */
static uint64_t quad_mesh_cost(double k, const struct raster_sampler *smp)
{
	const float v[8] = {0, 0, 640, 0, 640, 480, 0, 480};
	const uint16_t idx[6] = {0, 1, 2, 0, 2, 3};
	uint32_t px[1];
	struct raster_surface s = {px, 640, 480, 640, {0, 0, 640, 480}, NULL};
	struct raster_style st = raster_style_default();
	static uint8_t msg[256] __attribute__((aligned(4)));
	struct proto_mesh m = {4, 6, PROTO_VERTEX_UV, PROTO_TOPO_LIST, 2};
	uint8_t tail[4 * 16 + 12];
	struct proto_request req;
	const char *why;
	uint64_t prep;
	double points;

	for (int i = 0; i < 4; i++) {
		float uv[2] = {(float)(k * (i == 1 || i == 2)), (float)(k * (i >= 2))};

		memcpy(tail + 16 * i, v + 2 * i, 8);
		memcpy(tail + 16 * i + 8, uv, 8);
	}
	memcpy(tail + 64, idx, sizeof(idx));
	CHECK(proto_decode_request(msg, proto_encode(msg, sizeof(msg), PROTO_MESH, 0, &m, sizeof(m),
						     tail, sizeof(tail)),
				   &req, &why) == PROTO_ERR_NONE,
	      "mesh: %s", why);
	band_profile(&req, &st, smp, &s, rows, &prep, &points);
	return sum(rows, 480) + prep;
}

static void textured_meshes_cost_their_samples(void)
{
	uint32_t texels[1];
	struct raster_texture t = {texels, 64, 64, 64, NULL, false}, big = t;
	struct raster_sampler smp = {&t, RASTER_FILTER_TRILINEAR, RASTER_WRAP_REPEAT,
				     RASTER_WRAP_CLAMP};
	struct raster_sampler far = {&big, RASTER_FILTER_BILINEAR, RASTER_WRAP_REPEAT,
				     RASTER_WRAP_REPEAT};
	uint64_t plain = quad_mesh_cost(1, NULL), textured = quad_mesh_cost(1, &smp);

	big.width = big.stride = 4096;
	big.height = 2048;
	CHECK(textured > plain + 640 * 480, "textured %llu, untextured %llu",
	      (unsigned long long)textured, (unsigned long long)plain);
	CHECK(quad_mesh_cost(8, &smp) > textured, "u v past 0 .. 1 cost no more");
	/* 64 times over a 32 MiB texture: every tap a cache line of its own */
	CHECK(quad_mesh_cost(64, &far) > quad_mesh_cost(1, &far) + 640 * 480 * 40,
	      "far taps %llu, near ones %llu", (unsigned long long)quad_mesh_cost(64, &far),
	      (unsigned long long)quad_mesh_cost(1, &far));
	t.width = t.stride = 4096;
	CHECK(quad_mesh_cost(64, &smp) <= quad_mesh_cost(8, &smp) + 1000,
	      "trilinear samples the level that fits: no far taps");
}

int main(void)
{
	RUN(bands_cover_the_rows_once_within_the_budget);
	RUN(slow_bands_are_split_after_them);
	RUN(short_draws_are_not_split);
	RUN(stripes_halve_the_cost);
	RUN(what_no_split_bounds_is_refused);
	RUN(cost_counts_rows_inside_the_clip);
	RUN(hairlines_cost_their_pixels);
	RUN(hairline_bound_covers_the_profile);
	RUN(cheap_bound_covers_the_profile);
	RUN(target_bound_covers_the_fragments);
	RUN(target_charges_grow_with_the_runs);
	RUN(target_runs_beyond_a_call_cost_nothing);
	RUN(written_stencils_are_not_trusted);
	RUN(written_targets_bound_the_runs_left);
	RUN(cleared_masks_cost_every_call_the_clip);
	RUN(plain_fills_cost_the_pixels_they_cover);
	RUN(motions_cost_their_instants);
	RUN(motions_pose_as_drawn);
	RUN(convex_fills_cost_the_rows_they_draw);
	RUN(overlap_bound_covers_the_strips);
	RUN(boxed_random_polygons_cost_their_pixels);
	RUN(aliased_reorders_cost_their_moves);
	RUN(round_caps_cost_their_points);
	RUN(flat_polygon_is_refused);
	RUN(heavy_legitimate_draws_are_planned);
	RUN(memory_is_judged_before_drawing);
	RUN(meshes_cost_their_triangles_rows);
	RUN(meshes_of_full_layer_triangles_are_refused);
	RUN(tessellating_fills_cost_more);
	RUN(crossing_edges_cost_their_meetings);
	RUN(images_cost_their_pixels_by_filter);
	RUN(textured_meshes_cost_their_samples);
	return check_done();
}
