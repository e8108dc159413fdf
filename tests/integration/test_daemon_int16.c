/* SPDX-License-Identifier: MIT */
/*
 * int16 points (PROTO_I16) against the real daemon: SEGMENTS, POLYLINE,
 * POLYGON and POLYGONS of random whole-pixel geometry draw byte for byte
 * the front page of the same values sent as float32, aliased and exact
 * AA, hairline and wide, opaque (the hairline's storing walk) and
 * translucent, over the whole layer and under a clip whose edges the
 * objects cross; among the points the layer's edges, one past them, and
 * the extremes -32768 and 32767, so that lines cross the whole int16
 * range. Hostile forms draw nothing and are refused by number: a point
 * short or over, a count over the limit, float64 and int16 together,
 * int16 on a request that does not take it; the connection stays usable.
 */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "harness.h"
#define RNG_SEED 0x1616161616161616ull
#include "rng.h"

#define W 160
#define H 120
#define NSEG 400
#define NPOLY 100
#define MAXPTS (NPOLY * 6)
#define BACKGROUND 0xff102030u
/* The front page's pixels under the layer (all rows but the last). */
#define LAYER_PIXELS ((size_t)W * (H - 1))

static struct daemon d;

/* A coordinate: mostly in and around the layer, sometimes an edge or an extreme. */
static int16_t coord(int size)
{
	static const int16_t special[] = {0, -1, 1, -32768, 32767, -32767, 0, 0};
	int k = rnd_int(0, 15);

	if (k == 0)
		return special[rnd_int(0, 7)];
	if (k == 1)
		return (int16_t)(rnd_int(0, 1) ? size : size - 1);
	return (int16_t)rnd_int(-20, size + 20);
}

/* An int16 near v: v plus -spread .. spread, wrapped as the cast does. */
static int16_t near(int16_t v, int spread)
{
	return (int16_t)(uint16_t)(v + rnd_int(-spread, spread));
}

struct geometry {
	struct proto_point16 seg16[2 * NSEG], pts16[MAXPTS];
	struct proto_point seg[2 * NSEG], pts[MAXPTS];
	uint32_t counts[NPOLY], npts;
};

static void make(struct geometry *g, uint64_t seed)
{
	rng = seed * RNG_SEED;
	for (int i = 0; i < 2 * NSEG; i++) {
		g->seg16[i] = (struct proto_point16){coord(W), coord(H)};
		/* half of them short, near the previous end: the x11perf kind */
		if (i % 2 && rnd_int(0, 1))
			g->seg16[i] = (struct proto_point16){near(g->seg16[i - 1].x, 10),
							     near(g->seg16[i - 1].y, 10)};
		g->seg[i] = (struct proto_point){g->seg16[i].x, g->seg16[i].y};
	}
	g->npts = 0;
	for (int i = 0; i < NPOLY; i++) {
		int16_t cx = coord(W), cy = coord(H);

		g->counts[i] = (uint32_t)rnd_int(3, 6);
		for (uint32_t k = 0; k < g->counts[i]; k++, g->npts++) {
			struct proto_point16 q = {near(cx, 20), near(cy, 20)};

			if (rnd_int(0, 9) == 0)
				q = (struct proto_point16){coord(W), coord(H)};
			g->pts16[g->npts] = q;
			g->pts[g->npts] = (struct proto_point){q.x, q.y};
		}
	}
}

enum shape { SEGMENTS, POLYLINE, POLYGON, POLYGONS };

static const char *const shape_name[] = {"segments", "polyline", "polygon", "polygons"};

/* The geometry as shape, its points int16 or float32. */
static void send_shape(struct client *c, const struct geometry *g, enum shape s, bool i16)
{
	static uint8_t tail[NPOLY * 4 + MAXPTS * sizeof(struct proto_point)];
	size_t ps = i16 ? sizeof(struct proto_point16) : sizeof(struct proto_point);
	uint16_t flags = i16 ? PROTO_I16 : 0;
	uint32_t n;

	if (s == SEGMENTS || s == POLYLINE) {
		n = s == SEGMENTS ? NSEG : 2 * NSEG;
		client_send(c, s == SEGMENTS ? PROTO_SEGMENTS : PROTO_POLYLINE,
			    flags | (s == POLYLINE ? PROTO_POLYLINE_CLOSED : 0), &n, 4,
			    i16 ? (const void *)g->seg16 : (const void *)g->seg, 2 * NSEG * ps);
		return;
	}
	n = s == POLYGON ? 5 : NPOLY; /* POLYGON: 5 contours of one polygon */
	memcpy(tail, g->counts, n * 4);
	uint32_t np = 0;

	for (uint32_t i = 0; i < n; i++)
		np += g->counts[i];
	memcpy(tail + n * 4, i16 ? (const void *)g->pts16 : (const void *)g->pts, np * ps);
	client_send(c, s == POLYGON ? PROTO_POLYGON : PROTO_POLYGONS, flags, &n, 4, tail,
		    n * 4 + np * ps);
}

struct state {
	uint32_t aa;
	float width;
	uint32_t argb;
	bool clip;
	const char *what;
};

/* A presented background (the layer a row short: composed by its damage), then the state. */
static bool prepare(struct client *c, const struct state *st)
{
	struct proto_set_aa a = {st->aa, 0};
	struct proto_set_stroke k = {st->width, PROTO_CAP_SQUARE, PROTO_JOIN_MITER, 4};
	struct proto_set_clip clip = {17, 11, W - 40, H - 31};

	client_layer(c, 0, 0, W, H - 1, 0, true);
	client_send(c, PROTO_SET_CLIP, PROTO_CLIP_RESET, &(struct proto_set_clip){0}, 16, NULL, 0);
	client_clear(c, BACKGROUND);
	if (!client_present_wait(c))
		return false;
	if (st->clip)
		client_send(c, PROTO_SET_CLIP, 0, &clip, sizeof(clip), NULL, 0);
	client_send(c, PROTO_SET_AA, 0, &a, sizeof(a), NULL, 0);
	client_send(c, PROTO_SET_STROKE, 0, &k, sizeof(k), NULL, 0);
	client_color(c, st->argb);
	return true;
}

/* The front page after the shape, into out; pixels other than the background, or -1. */
static int picture(struct client *c, const struct geometry *g, enum shape s, bool i16,
		   const struct state *st, uint32_t *out)
{
	struct front f = {0};
	int drawn = 0;

	if (!prepare(c, st))
		return -1;
	send_shape(c, g, s, i16);
	if (!client_present_wait(c) || front_read(&d, &f) < 0) {
		front_free(&f);
		return -1;
	}
	memcpy(out, f.xrgb, W * H * 4);
	for (int i = 0; i < W * H; i++)
		drawn += out[i] != (BACKGROUND & 0xffffff);
	front_free(&f);
	return drawn;
}

static void compare(struct client *c, const struct geometry *g, enum shape s,
		    const struct state *st)
{
	static uint32_t a[W * H], b[W * H];
	int na = picture(c, g, s, false, st, a), nb = picture(c, g, s, true, st, b);
	int differ = 0, first = -1;

	for (int i = 0; i < W * H; i++)
		if (a[i] != b[i] && !differ++)
			first = i;
	CHECK(na > 20 && na == nb, "%s, %s: %d pixels drawn from floats, %d from int16",
	      shape_name[s], st->what, na, nb);
	CHECK(!differ, "%s, %s: %d pixels differ, first (%d, %d): %#x float, %#x int16",
	      shape_name[s], st->what, differ, first % W, first / W, first >= 0 ? a[first] : 0,
	      first >= 0 ? b[first] : 0);
}

static const struct state states[] = {
	{PROTO_AA_NONE, 0, 0xffe0a030u, false, "aliased hairline, opaque"},
	{PROTO_AA_NONE, 0, 0x90e0a030u, true, "aliased hairline, translucent, clipped"},
	{PROTO_AA_NONE, 0, 0xff30a0e0u, true, "aliased hairline, opaque, clipped"},
	{PROTO_AA_EXACT, 0, 0x90e0a030u, false, "exact hairline"},
	{PROTO_AA_EXACT, 3, 0x90e0a030u, true, "exact, width 3, clipped"},
	{PROTO_AA_NONE, 2, 0xffe0a030u, false, "aliased, width 2"},
};

static void int16_draws_as_floats(void)
{
	static struct geometry g;
	struct client *c = client_open(&d);

	CHECK(c, "connect");
	if (!c)
		return;
	for (uint64_t seed = 1; seed <= 3; seed++) {
		make(&g, seed);
		for (enum shape s = SEGMENTS; s <= POLYGONS; s++)
			for (size_t k = 0; k < sizeof(states) / sizeof(states[0]); k++)
				if (s == SEGMENTS || s == POLYLINE || states[k].width == 0)
					compare(c, &g, s, &states[k]);
	}
	CHECK(client_sync(c) == 0, "sync");
	client_close(c);
}

static void hostile_int16_draws_nothing(void)
{
	static struct geometry g;
	static uint8_t tail[NPOLY * 4 + MAXPTS * 4];
	const struct state st = {PROTO_AA_NONE, 0, 0xffffffffu, false, "hostile"};
	struct client *c = client_open(&d);
	uint32_t n = NSEG, req;

	CHECK(c, "connect");
	if (!c || !prepare(c, &st))
		return;
	make(&g, 7);
	req = client_send(c, PROTO_SEGMENTS, PROTO_I16, &n, 4, g.seg16, sizeof(g.seg16) - 4);
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_BAD_SIZE, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "one end short");
	req = client_send(c, PROTO_SEGMENTS, PROTO_I16, &n, 4, g.seg16, sizeof(g.seg16) + 4);
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_BAD_SIZE, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "one end over");
	/* the same count's float32 points with the int16 flag */
	req = client_send(c, PROTO_SEGMENTS, PROTO_I16, &n, 4, g.seg, sizeof(g.seg));
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_BAD_SIZE, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "float32 points flagged int16");
	n = PROTO_MAX_SEGMENTS + 1;
	req = client_send(c, PROTO_SEGMENTS, PROTO_I16, &n, 4, g.seg16, sizeof(g.seg16));
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_LIMIT, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "too many segments");
	n = UINT32_MAX;
	req = client_send(c, PROTO_POLYLINE, PROTO_I16, &n, 4, g.seg16, sizeof(g.seg16));
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_LIMIT, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "a polyline of 2^32 - 1 points");
	n = NSEG;
	req = client_send(c, PROTO_SEGMENTS, PROTO_I16 | PROTO_F64, &n, 4, g.seg16,
			  sizeof(g.seg16));
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_BAD_VALUE, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "float64 and int16 together");
	req = client_send(c, PROTO_LINE, PROTO_I16, g.seg, 16, NULL, 0);
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_BAD_VALUE, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "int16 on LINE");
	n = 2;
	memcpy(tail, (const uint32_t[2]){3, 0x80000000u}, 8);
	req = client_send(c, PROTO_POLYGONS, PROTO_I16, &n, 4, tail, 8 + 12);
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_LIMIT, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "point counts over the limit");
	n = 1;
	memcpy(tail, (const uint32_t[1]){4}, 4);
	memcpy(tail + 4, g.pts16, 12);
	req = client_send(c, PROTO_POLYGON, PROTO_I16, &n, 4, tail, 4 + 12);
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_BAD_SIZE, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "4 points announced, 3 sent");
	n = 1;
	memcpy(tail, (const uint32_t[1]){3}, 4);
	req = client_send(c, PROTO_TESSELLATE, PROTO_I16, &n, 4, tail, 4 + 12);
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_BAD_VALUE, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "int16 on TESSELLATE");
	CHECK(client_sync(c) == 0, "connection unusable after the refusals");
	client_close(c);
}

int main(void)
{
	if (daemon_start(&d, "160x120", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(int16_draws_as_floats);
	RUN(hostile_int16_draws_nothing);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
