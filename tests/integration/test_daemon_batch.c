/* SPDX-License-Identifier: MIT */
/*
 * The batched requests against the real daemon: SEGMENTS and POLYGONS draw
 * exactly the pixels of the same objects sent one by one (LINE, POLYGON),
 * aliased and exact AA, hairline and wide, in a translucent colour (so the
 * order of overlapping objects shows) and crossing the layer's edges. Each
 * picture is drawn into a presented background, so a batch's damage must
 * cover all it drew for the front page to show it. A batch with one bad
 * value is refused whole, by number, and draws nothing.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "harness.h"

#define W 200
#define H 150
#define NSEG 300
#define NPOLY 120
#define BACKGROUND 0xff102030u
/* The front page's pixels under the layer (all rows but the last). */
#define LAYER_PIXELS ((size_t)W * (H - 1))

static struct daemon d;
static struct proto_line segs[NSEG];
static uint32_t counts[NPOLY];
static struct proto_point pts[NPOLY * 5];
static uint32_t npts;

/* Segments of every direction and length, some far outside the layer. */
static void make_segments(void)
{
	for (int i = 0; i < NSEG; i++) {
		double a = i * 2.399963, r = 2 + (i * 37 % 90);
		float x = (float)(i * 53 % (W + 40) - 20) + 0.3f * (i % 7);
		float y = (float)(i * 29 % (H + 40) - 20) + 0.1f * (i % 5);

		segs[i] = (struct proto_line){
			{x, y}, {(float)(x + r * cos(a)), (float)(y + r * sin(a))}};
	}
	segs[7].b = (struct proto_point){1e9f, -3e8f};	  /* far off, crossing */
	segs[8].a = segs[8].b = (struct proto_point){5, 5}; /* a point */
}

/* Triangles, quadrilaterals and pentagons; some convex, some not, some clipped. */
static void make_polygons(void)
{
	npts = 0;
	for (int i = 0; i < NPOLY; i++) {
		float cx = (float)(i * 41 % (W + 20) - 10), cy = (float)(i * 23 % (H + 20) - 10);
		double r = 3 + i % 25;

		counts[i] = i == 5 ? 0 : 3 + i % 3; /* an empty one draws nothing either way */
		for (uint32_t k = 0; k < counts[i]; k++) {
			double a = i + k * 2 * 3.14159265 / counts[i] * (k % 2 && i % 4 ? 1.7 : 1);

			pts[npts++] = (struct proto_point){(float)(cx + r * cos(a)),
							   (float)(cy + 0.25f + r * sin(a))};
		}
	}
}

static void set_state(struct client *c, uint32_t aa, float width)
{
	struct proto_set_aa a = {aa, 0};
	struct proto_set_stroke s = {width, PROTO_CAP_ROUND, PROTO_JOIN_ROUND, 4};

	client_send(c, PROTO_SET_AA, 0, &a, sizeof(a), NULL, 0);
	client_send(c, PROTO_SET_STROKE, 0, &s, sizeof(s), NULL, 0);
}

/*
 * A presented background, so that only the next frame's damage is composed
 * anew: the layer is a row short of the output, so that it is composed by
 * its damage rather than shown directly.
 */
static bool background(struct client *c)
{
	client_layer(c, 0, 0, W, H - 1, 0, true);
	client_send(c, PROTO_SET_CLIP, PROTO_CLIP_RESET, &(struct proto_set_clip){0}, 16, NULL, 0);
	client_clear(c, BACKGROUND);
	return client_present_wait(c) != 0;
}

static void send_segments(struct client *c, bool batched, uint32_t n)
{
	if (batched) {
		client_send(c, PROTO_SEGMENTS, 0, &n, 4, segs, n * sizeof(*segs));
		return;
	}
	for (uint32_t i = 0; i < n; i++)
		client_send(c, PROTO_LINE, 0, &segs[i], sizeof(segs[i]), NULL, 0);
}

static void send_polygons(struct client *c, bool batched, uint32_t n)
{
	static uint8_t tail[NPOLY * 4 + sizeof(pts)];
	uint32_t one = 1, at = 0;

	if (batched) {
		for (uint32_t i = 0; i < n; i++)
			at += counts[i];
		memcpy(tail, counts, n * 4);
		memcpy(tail + n * 4, pts, at * sizeof(*pts));
		client_send(c, PROTO_POLYGONS, 0, &n, 4, tail, n * 4 + at * sizeof(*pts));
		return;
	}
	for (uint32_t i = 0; i < n; at += counts[i++]) {
		memcpy(tail, &counts[i], 4);
		memcpy(tail + 4, &pts[at], counts[i] * sizeof(*pts));
		client_send(c, PROTO_POLYGON, 0, &one, 4, tail, 4 + counts[i] * sizeof(*pts));
	}
}

/*
 * Draw the objects one way, present, and copy the front page into out;
 * returns the number of pixels that differ from the background.
 */
static int picture(struct client *c, bool polygons, bool batched, uint32_t n, uint32_t aa,
		   float width, uint32_t *out)
{
	struct front f = {0};
	int drawn = 0;

	if (!background(c))
		return -1;
	set_state(c, aa, width);
	client_color(c, 0x90e0a030);
	if (polygons)
		send_polygons(c, batched, n);
	else
		send_segments(c, batched, n);
	if (!client_present_wait(c) || front_read(&d, &f) < 0) {
		front_free(&f);
		return -1;
	}
	memcpy(out, f.xrgb, W * H * 4);
	for (int i = 0; i < W * (H - 1); i++)
		drawn += out[i] != (BACKGROUND & 0xffffff);
	front_free(&f);
	return drawn;
}

/* The first n objects one by one and batched: the same front page. */
static void compare_n(struct client *c, bool polygons, uint32_t n, uint32_t aa, float width,
		      const char *what)
{
	static uint32_t one[W * H], batch[W * H];
	int n1, n2, differ = 0, first = -1;

	n1 = picture(c, polygons, false, n, aa, width, one);
	n2 = picture(c, polygons, true, n, aa, width, batch);
	CHECK(n1 > 10 && n1 == n2, "%s, %u: %d and %d pixels drawn", what, n, n1, n2);
	for (int i = 0; i < W * H; i++) {
		if (one[i] != batch[i] && !differ++)
			first = i;
	}
	CHECK(!differ, "%s, %u: %d pixels differ, first (%d, %d): %#x one by one, %#x batched",
	      what, n, differ, first % W, first / W, first >= 0 ? one[first] : 0,
	      first >= 0 ? batch[first] : 0);
}

/* All objects (they cover most of the layer), and the first few (a small damage). */
static void compare(bool polygons, uint32_t aa, float width, const char *what)
{
	struct client *c = client_open(&d);

	CHECK(c, "connect");
	if (!c)
		return;
	compare_n(c, polygons, polygons ? NPOLY : NSEG, aa, width, what);
	compare_n(c, polygons, 3, aa, width, what);
	CHECK(client_sync(c) == 0, "%s: sync", what);
	client_close(c);
}

static void segments_aliased_equal_lines(void)
{
	compare(false, PROTO_AA_NONE, 0, "aliased hairlines");
}

static void segments_exact_equal_lines(void)
{
	compare(false, PROTO_AA_EXACT, 0, "exact hairlines");
}

static void wide_segments_equal_lines(void)
{
	compare(false, PROTO_AA_EXACT, 3.5f, "exact, width 3.5");
	compare(false, PROTO_AA_NONE, 2, "aliased, width 2");
}

static void polygons_aliased_equal_polygon(void)
{
	compare(true, PROTO_AA_NONE, 0, "aliased polygons");
}

static void polygons_exact_equal_polygon(void)
{
	compare(true, PROTO_AA_EXACT, 0, "exact polygons");
}

static void bad_batches_draw_nothing(void)
{
	struct client *c = client_open(&d);
	uint32_t n = NSEG, np = NPOLY, req;
	static struct proto_line bad[NSEG];
	static uint8_t tail[NPOLY * 4 + sizeof(pts)];

	CHECK(c, "connect");
	if (!c || !background(c))
		return;
	set_state(c, PROTO_AA_NONE, 0);
	memcpy(bad, segs, sizeof(bad));
	bad[NSEG - 1].b.y = NAN;
	req = client_send(c, PROTO_SEGMENTS, 0, &n, 4, bad, sizeof(bad));
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_BAD_VALUE, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "NaN in the last segment");
	req = client_send(c, PROTO_SEGMENTS, 0, &n, 4, segs, sizeof(segs) - 16);
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_BAD_SIZE, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "one segment short");
	n = PROTO_MAX_SEGMENTS + 1;
	req = client_send(c, PROTO_SEGMENTS, 0, &n, 4, segs, sizeof(segs));
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_LIMIT, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "too many segments");
	memcpy(tail, counts, sizeof(counts));
	memcpy(tail + sizeof(counts), pts, npts * sizeof(*pts));
	memcpy(tail + sizeof(counts) + 4, &(float){INFINITY}, 4);
	req = client_send(c, PROTO_POLYGONS, 0, &np, 4, tail, sizeof(counts) + npts * sizeof(*pts));
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_BAD_VALUE, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "Inf in the first polygon");
	np = PROTO_MAX_CONTOURS + 1;
	req = client_send(c, PROTO_POLYGONS, 0, &np, 4, NULL, 0);
	CHECK_REFUSED_CLEAN(c, &d, req, PROTO_ERR_LIMIT, BACKGROUND & 0xffffff, LAYER_PIXELS,
			    "too many polygons");
	CHECK(client_sync(c) == 0, "connection unusable after the refusals");
	client_close(c);
}

int main(void)
{
	make_segments();
	make_polygons();
	if (daemon_start(&d, "200x150", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(segments_aliased_equal_lines);
	RUN(segments_exact_equal_lines);
	RUN(wide_segments_equal_lines);
	RUN(polygons_aliased_equal_polygon);
	RUN(polygons_exact_equal_polygon);
	RUN(bad_batches_draw_nothing);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
