/* SPDX-License-Identifier: MIT */
/*
 * The plan of a draw of int16 points (daemon/band.c, the hairline bound in
 * integers and the points' box in lanes) is the plan of the same values
 * sent as float32, which hold every int16 exactly: for random batches of
 * aliased segments and polylines (open and closed) with ends inside the
 * clip, on its edges and +-1 past them, on the guard's edges and +-1 past
 * them, and at -32768 and 32767, in clips that are the whole surface or
 * inset in it, the same answer, bands, stripes and cuts; with no room for
 * a profile too, where a draw the bound does not find cheap is refused,
 * so that the bound's answer shows. Both outcomes of the bound, both of
 * the guard (no end beyond it, some) and stripes occur, so that no path
 * goes untested; so does the count of lines where the bound passes the
 * budget, and the counts either side of it.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "band.h"
#include "../check.h"

#define MAX_PTS 8192

static struct proto_point16 q16[MAX_PTS];
static struct proto_point q32[MAX_PTS];

/* Edges an end is drawn near: the clip's, the surface's, the guard's (reach 4 at width <= 1). */
static int32_t near_edge(struct raster_rect clip, int32_t w, int32_t h, bool xaxis)
{
	int32_t edges[] = {xaxis ? clip.x0 : clip.y0, xaxis ? clip.x1 : clip.y1, 0,
			   xaxis ? w : h, -4, (xaxis ? w : h) + 4, -32768, 32767};
	int32_t v = edges[rand() % 8] + rand() % 3 - 1;

	return v < -32768 ? -32768 : v > 32767 ? 32767 : v;
}

/* A random int16 coordinate: mostly inside the surface, some near an edge, some anywhere. */
static int16_t coord(struct raster_rect clip, int32_t w, int32_t h, bool xaxis, int far)
{
	int k = rand() % 16;

	if (k < far)
		return (int16_t)near_edge(clip, w, h, xaxis);
	if (k < far + 2)
		return (int16_t)(rand() % 65536 - 32768);
	return (int16_t)(rand() % (xaxis ? w : h));
}

struct plan_result {
	int err;
	struct band b;
};

/*
 * band_plan of the request with room bytes for the client: with none, a
 * draw the bound finds cheap is drawn at once (0) and any other refused
 * (-E2BIG, no room for its rows), so that the bound's answer shows.
 */
static struct plan_result plan(uint16_t opcode, uint16_t flags, const void *p, uint32_t n,
			       const struct raster_style *st, const struct raster_surface *s,
			       size_t room)
{
	struct proto_request req = {.opcode = opcode, .flags = flags};
	struct plan_result r;
	const char *why = "";

	memset(&r, 0, sizeof(r));
	if (opcode == PROTO_SEGMENTS)
		req.u.segments.count = n / 2, req.u.segments.pts = (const struct proto_points *)p;
	/* as proto_decode_request gives int16 SEGMENTS */
	if (opcode == PROTO_SEGMENTS && (flags & PROTO_I16))
		proto_segments16_extent(p, n / 2, &req.u.segments.extent);
	else if (opcode != PROTO_SEGMENTS)
		req.u.polyline.count = n, req.u.polyline.pts = (const struct proto_points *)p;
	r.err = band_plan(&r.b, &req, st, NULL, s, room, &why);
	return r;
}

static bool same_plan(const struct plan_result *a, const struct plan_result *b)
{
	return a->err == b->err && a->b.count == b->b.count && a->b.stripe == b->b.stripe &&
	       !memcmp(a->b.ends, b->b.ends, a->b.count * sizeof(a->b.ends[0])) &&
	       !memcmp(a->b.cuts, b->b.cuts, a->b.count * sizeof(a->b.cuts[0]));
}

/* Whether an end lies beyond the guard of a line of width <= 1 (reach 4). */
static bool beyond_guard(uint32_t n, int32_t w, int32_t h)
{
	for (uint32_t i = 0; i < n; i++) {
		if (q16[i].x < -4 || q16[i].y < -4 || q16[i].x > w + 4 || q16[i].y > h + 4)
			return true;
	}
	return false;
}

static void int16_plans_are_float_plans(void)
{
	static const int32_t sizes[][2] = {{1920, 1080}, {64, 48}, {1, 1}, {32767, 3}};
	int same = 0, runs = 0, refused = 0, at_once = 0, striped = 0, far = 0, near = 0;

	srand(15);
	for (int it = 0; it < 3000; it++) {
		int32_t w = sizes[it % 4][0], h = sizes[it % 4][1];
		struct raster_rect clip = {0, 0, w, h};
		struct raster_style st = raster_style_default();
		uint16_t opcode = it % 3 ? PROTO_SEGMENTS : PROTO_POLYLINE;
		uint16_t closed = opcode == PROTO_POLYLINE && it % 2 ? PROTO_POLYLINE_CLOSED : 0;
		uint32_t n = (uint32_t)(rand() % (it % 5 ? 64 : MAX_PTS)) + 1;
		int farness = it % 4 == 0 ? 0 : it % 4;

		if (it % 2 && w > 2 && h > 2)
			clip = (struct raster_rect){w / 4, h / 3, w - w / 5, h - 1};
		st.aa = RASTER_AA_NONE;
		st.line_width = it % 7 ? 0 : 1;
		if (opcode == PROTO_SEGMENTS)
			n += n % 2;
		for (uint32_t i = 0; i < n; i++) {
			q16[i] = (struct proto_point16){coord(clip, w, h, true, farness),
							coord(clip, w, h, false, farness)};
			q32[i] = (struct proto_point){q16[i].x, q16[i].y};
		}

		struct raster_surface s = {NULL, w, h, w, clip, NULL};

		for (int k = 0; k < 2; k++) {
			size_t room = k ? SIZE_MAX : 0;
			struct plan_result a = plan(opcode, PROTO_I16 | closed, q16, n, &st, &s, room);
			struct plan_result b = plan(opcode, closed, q32, n, &st, &s, room);

			runs++;
			same += same_plan(&a, &b);
			CHECK(same_plan(&a, &b),
			      "run %d (%s%s, %u points, %dx%d, room %zu): int16 err %d bands %u "
			      "stripe %d, float err %d bands %u stripe %d",
			      it, opcode == PROTO_SEGMENTS ? "segments" : "polyline",
			      closed ? " closed" : "", n, w, h, room, a.err, a.b.count, a.b.stripe,
			      b.err, b.b.count, b.b.stripe);
			refused += !k && b.err == -E2BIG;
			at_once += !k && b.err == 0;
			striped += k && b.b.stripe != 0;
		}
		if (beyond_guard(n, w, h))
			far++;
		else
			near++;
	}
	CHECK(same == runs, "%d of %d plans differ", runs - same, runs);
	CHECK(refused > 50 && at_once > 50, "both outcomes of the bound: %d over it, %d under",
	      refused, at_once);
	CHECK(striped > 0, "no draw cut in stripes");
	CHECK(far > 50 && near > 50, "both sides of the guard: %d with an end beyond, %d none",
	      far, near);
}

/* n / 2 segments from (x0, y0) to (x1, y1), as int16 and as float32. */
static void shape(uint32_t n, int32_t x0, int32_t y0, int32_t x1, int32_t y1)
{
	for (uint32_t i = 0; i < n; i += 2) {
		q16[i] = (struct proto_point16){(int16_t)x0, (int16_t)y0};
		q16[i + 1] = (struct proto_point16){(int16_t)x1, (int16_t)y1};
		q32[i] = (struct proto_point){q16[i].x, q16[i].y};
		q32[i + 1] = (struct proto_point){q16[i + 1].x, q16[i + 1].y};
	}
}

/*
 * The budget's edge: batches of one shape of segment, 1, 2, ... of them,
 * with no room for a profile: the same count is the last drawn at once
 * (the bound's sum to the unit), for lines inside the guard, reaching its
 * edge, 1 px past it (each such line then costs a far cut more), and to
 * -32768 and 32767.
 */
static void int16_plans_at_the_budget(void)
{
	struct raster_rect clip = {0, 0, 1920, 1080};
	struct raster_surface s = {NULL, 1920, 1080, 1920, clip, NULL};
	struct raster_style st = raster_style_default();
	/* the guard is the surface grown by 4 (width <= 1, miter limit 4) */
	static const int32_t shapes[][4] = {
		{0, 0, 300, 1000},	    {0, 1084, 300, 10},	   {0, 1085, 300, 10},
		{1924, 0, 1624, 1000},  {1925, 0, 1625, 1000}, {-4, 5, 296, 1005},
		{-5, 5, 295, 1005},	    {0, -4, 900, 1000},	   {0, -5, 900, 1000},
		{-32768, 7, 32767, 900}, {10, 32767, 30, -32768}, {5, 5, 1500, 5},
	};
	int flips = 0;

	st.aa = RASTER_AA_NONE;
	st.line_width = 0;
	for (size_t k = 0; k < sizeof(shapes) / sizeof(shapes[0]); k++) {
		uint32_t last_at_once = 0;
		const int32_t *sh = shapes[k];

		for (uint32_t n = 2; n <= MAX_PTS; n += 2) {
			shape(n, sh[0], sh[1], sh[2], sh[3]);

			struct plan_result a = plan(PROTO_SEGMENTS, PROTO_I16, q16, n, &st, &s, 0);
			struct plan_result b = plan(PROTO_SEGMENTS, 0, q32, n, &st, &s, 0);

			CHECK(same_plan(&a, &b), "shape %zu, %u segments: int16 %d, float %d", k,
			      n / 2, a.err, b.err);
			if (b.err == 0)
				last_at_once = n;
			else if (last_at_once == n - 2)
				flips++;
			if (b.err)
				break;
		}
	}
	CHECK(flips == (int)(sizeof(shapes) / sizeof(shapes[0])),
	      "the bound's edge was crossed for %d of the shapes", flips);
}

/*
 * The stripes' box counts every point: 400 segments 700 px long in the
 * top-left 700 x 400 px, whose box with the stripes' pad is under
 * BAND_STRIPE_AREA, and one more point where the box then passes it, at
 * each place among the points (each lane of four, the last ones): the
 * draw is cut in stripes, as with float32, and without that point it is
 * not.
 */
static void int16_stripes_box_counts_every_point(void)
{
	struct raster_rect clip = {0, 0, 1920, 1080};
	struct raster_surface s = {NULL, 1920, 1080, 1920, clip, NULL};
	struct raster_style st = raster_style_default();

	st.aa = RASTER_AA_NONE;
	st.line_width = 0;
	for (uint32_t far = 0; far < 14; far++) {
		uint32_t n = 800 + 2 * (far % 2 ? 1 : 2), at = far < 10 ? n - 1 - far : far - 10;

		for (uint32_t i = 0; i < n; i++) {
			q16[i] = (struct proto_point16){(int16_t)(i % 2 * 699), (int16_t)(i / 2 % 400)};
			q32[i] = (struct proto_point){q16[i].x, q16[i].y};
		}
		q16[at] = (struct proto_point16){760, 760};
		q32[at] = (struct proto_point){760, 760};

		struct plan_result a = plan(PROTO_SEGMENTS, PROTO_I16, q16, n, &st, &s, SIZE_MAX);
		struct plan_result b = plan(PROTO_SEGMENTS, 0, q32, n, &st, &s, SIZE_MAX);

		CHECK(same_plan(&a, &b) && b.b.stripe != 0,
		      "point %u of %u far: int16 stripe %d, float stripe %d", at, n, a.b.stripe,
		      b.b.stripe);
		q16[at] = q16[at ^ 1];
		q32[at] = q32[at ^ 1];
		a = plan(PROTO_SEGMENTS, PROTO_I16, q16, n, &st, &s, SIZE_MAX);
		b = plan(PROTO_SEGMENTS, 0, q32, n, &st, &s, SIZE_MAX);
		CHECK(same_plan(&a, &b) && b.b.stripe == 0,
		      "none far (point %u of %u): int16 stripe %d, float stripe %d", at, n,
		      a.b.stripe, b.b.stripe);
	}
}

int main(void)
{
	RUN(int16_plans_are_float_plans);
	RUN(int16_plans_at_the_budget);
	RUN(int16_stripes_box_counts_every_point);
	return check_done();
}
