/* SPDX-License-Identifier: MIT */
/*
 * Worker threads do not change a pixel: two daemons, --threads 1 and
 * --threads 2, on the mem backend are sent the same scenes, and their
 * front pages must be byte for byte equal. The scenes are ones the
 * daemon cuts into stripes (checked against its cost model, so that the
 * test cannot pass by cutting nothing): large translucent polygons drawn
 * at once, a batch of trapezoids over the layer, a wide stroke; and a
 * translucent layer over them all, so that the full frame is composed in
 * parts; a CLEAR of the layer, cut in stripes too, sets every row. The
 * daemon with one thread draws the stripes one after the other; its
 * pixels equal the rasterizer's drawn here in the same stripes. A random
 * polygon of many points is drawn in bands, each cut in stripes: a band
 * that takes over BAND_SPLIT_OVER of CPU has the later ones drawn in
 * parts (band_took), which depends on the machine's speed (a sanitizer's,
 * a load's) whatever the threads, so there the two daemons agree within
 * the bands' rounding (two 8-bit steps each).
 */
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "band.h"
#include "check.h"
#include "harness.h"

#define W 1280
#define H 720
#define BACKGROUND 0xff102030u

static struct daemon one, two;

/* n points of a polygon around the centre, at random radii, angles in order. */
static void spanning(struct proto_point *p, uint32_t n, unsigned *seed)
{
	for (uint32_t i = 0; i < n; i++) {
		double a = 6.283185307179586 * i / n, r = 0.2 + 0.8 * (rand_r(seed) % 1000) / 1e3;

		p[i] = (struct proto_point){(float)(W / 2 + r * W / 2 * cos(a)),
					    (float)(H / 2 + r * H / 2 * sin(a))};
	}
}

static uint32_t send_polygon(struct client *c, const struct proto_point *p, uint32_t n)
{
	uint32_t head[2] = {1, n};

	return client_send(c, PROTO_POLYGON, 0, head, sizeof(head), p, n * sizeof(*p));
}

/* The first scene's polygon is cut in two stripes by the cost model, and drawn so here too. */
static bool polygon_is_cut(const struct proto_point *p, uint32_t n, uint32_t *px)
{
	uint32_t head[2] = {1, n};
	struct raster_surface s = {px, W, H, W, {0, 0, W, H}, NULL};
	struct raster_style st = raster_style_default();
	struct raster_point q[100];
	struct raster_rect stripe[2];
	struct raster_ctx *ctx = raster_ctx_create();
	int k = harness_stripes(PROTO_POLYGON, 0, head, sizeof(head), p, n * sizeof(*p), &st, &s,
				stripe);

	for (uint32_t i = 0; i < n; i++)
		q[i] = (struct raster_point){p[i].x, p[i].y};
	st.color = 0x80ff8020u;
	raster_clear(&s, NULL, BACKGROUND);
	for (int i = 0; ctx && i < k; i++) {
		s.clip = stripe[i];
		raster_fill_polygon(ctx, &s, q, &n, 1, &st);
	}
	raster_ctx_destroy(ctx);
	return k == 2;
}

/* A random polygon of 20,000 points over the layer, drawn in bands. */
static void banded(struct client *c, unsigned seed)
{
	static struct proto_point p[20000];

	for (uint32_t i = 0; i < 20000; i++)
		p[i] = (struct proto_point){(float)(rand_r(&seed) % (W * 4)) / 4,
					    (float)(rand_r(&seed) % (H * 4)) / 4};
	client_clear(c, BACKGROUND);
	client_color(c, 0x60f0f040u);
	send_polygon(c, p, 20000);
}

/* Scenes into the daemon's layer, the same for the same seed. */
static void scenes(struct client *c, unsigned seed)
{
	static struct proto_point p[20000];
	uint32_t head[1 + 500];

	client_clear(c, BACKGROUND);
	for (int i = 0; i < 6; i++) {
		client_color(c, 0x80ff8020u ^ (uint32_t)i * 0x00102030u);
		spanning(p, 100, &seed);
		send_polygon(c, p, 100);
	}
	/* trapezoids over the layer, one POLYGONS */
	head[0] = 500;
	for (uint32_t i = 0; i < 500; i++) {
		float x = (float)(rand_r(&seed) % (W - 80)), y = (float)(rand_r(&seed) % (H - 80));
		float skew = (float)(rand_r(&seed) % 40) - 20;

		head[1 + i] = 4;
		p[4 * i] = (struct proto_point){x + 20 + skew, y};
		p[4 * i + 1] = (struct proto_point){x + 60 + skew, y};
		p[4 * i + 2] = (struct proto_point){x + 80, y + 80};
		p[4 * i + 3] = (struct proto_point){x, y + 80};
	}
	client_color(c, 0xa020c0f0u);
	client_send(c, PROTO_POLYGONS, 0, head, sizeof(head), p, 2000 * sizeof(*p));
	/* a wide stroke of long segments */
	spanning(p, 64, &seed);
	client_color(c, 0xc0ff40a0u);
	client_send(c, PROTO_SET_STROKE, 0,
		    &(struct proto_set_stroke){40, PROTO_CAP_ROUND, PROTO_JOIN_ROUND, 4},
		    sizeof(struct proto_set_stroke), NULL, 0);
	client_send(c, PROTO_POLYLINE, PROTO_POLYLINE_CLOSED, &(struct proto_polyline){64},
		    sizeof(struct proto_polyline), p, 64 * sizeof(*p));
}

/* Both daemons drew the same: the pixels that differ by over most, -1 if unread. */
static int fronts_differ_by(int most)
{
	struct front a, b;
	int bad = 0;

	if (front_read(&one, &a) < 0)
		return -1;
	if (front_read(&two, &b) < 0) {
		front_free(&a);
		return -1;
	}
	for (int i = 0; i < W * H; i++)
		bad += most ? pixel_diff(a.xrgb[i], b.xrgb[i]) > most : a.xrgb[i] != b.xrgb[i];
	front_free(&a);
	front_free(&b);
	return bad;
}

static void one_and_two_threads_draw_the_same(void)
{
	struct client *c1 = client_open(&one), *c2 = client_open(&two);
	struct answer a1, a2;
	int bad;

	if (!c1 || !c2) {
		CHECK(0, "no connection");
		goto out;
	}
	scenes(c1, 3);
	scenes(c2, 3);
	a1 = client_answer(c1);
	a2 = client_answer(c2);
	CHECK(a1.errors == 0 && a2.errors == 0, "refused: %s %s", a1.text, a2.text);
	CHECK(client_present_wait(c1) && client_present_wait(c2), "not presented");
	bad = fronts_differ_by(0);
	CHECK(bad == 0, "%d pixels differ between 1 and 2 threads", bad);
out:
	client_close(c1);
	client_close(c2);
}

/* A translucent layer over a drawn one on both: the full frame composed in parts. */
static void a_composed_frame_is_the_same(void)
{
	struct client *b1 = client_open(&one), *b2 = client_open(&two);
	struct client *t1 = client_open(&one), *t2 = client_open(&two);
	struct client *all[4] = {b1, b2, t1, t2};
	int bad;

	if (!b1 || !b2 || !t1 || !t2) {
		CHECK(0, "no connection");
		goto out;
	}
	for (int i = 0; i < 2; i++) {
		scenes(all[i], 11);
		client_layer(all[2 + i], 0, 0, W, H, 1, true);
		client_clear(all[2 + i], 0x80402010u);
		client_color(all[2 + i], 0x90e0e0e0u);
		client_rect(all[2 + i], 100.5f, 50.25f, 900, 500);
	}
	for (int i = 0; i < 4; i++)
		CHECK(client_answer(all[i]).errors == 0 && client_present_wait(all[i]),
		      "client %d: refused or not presented", i);
	bad = fronts_differ_by(0);
	CHECK(bad == 0, "%d pixels of the composed frame differ between 1 and 2 threads", bad);
out:
	for (int i = 0; i < 4; i++)
		client_close(all[i]);
}

/*
 * A CLEAR of the whole layer (over BAND_STRIPE_AREA pixels: cleared in
 * two stripes of rows) after a scene sets every pixel, on one thread and
 * on two: the front holds its colour everywhere.
 */
static void a_large_clear_sets_every_row(void)
{
	struct daemon *d[2] = {&one, &two};

	CHECK((uint64_t)W * H >= BAND_STRIPE_AREA, "the layer is not cleared in stripes");
	for (int k = 0; k < 2; k++) {
		struct client *c = client_open(d[k]);
		struct front f;
		int bad = 0;

		if (!c) {
			CHECK(0, "no connection");
			continue;
		}
		scenes(c, 5);
		client_clear(c, 0xff336699u);
		CHECK(client_answer(c).errors == 0 && client_present_wait(c),
		      "%d threads: refused or not presented", k + 1);
		if (front_read(d[k], &f) == 0) {
			for (uint32_t i = 0; i < f.width * f.height; i++)
				bad += f.xrgb[i] != 0x336699u;
			front_free(&f);
		} else {
			bad = -1;
		}
		CHECK(bad == 0, "%d threads: %d pixels not cleared", k + 1, bad);
		client_close(c);
	}
}

static void bands_agree_within_their_rounding(void)
{
	struct client *c1 = client_open(&one), *c2 = client_open(&two);
	int bad;

	if (!c1 || !c2) {
		CHECK(0, "no connection");
		goto out;
	}
	banded(c1, 9);
	banded(c2, 9);
	CHECK(client_answer(c1).errors == 0 && client_answer(c2).errors == 0, "refused");
	CHECK(client_present_wait(c1) && client_present_wait(c2), "not presented");
	bad = fronts_differ_by(4);
	CHECK(bad == 0, "%d pixels differ by over 4/255 between 1 and 2 threads", bad);
out:
	client_close(c1);
	client_close(c2);
}

/* With one thread the daemon's stripes are the rasterizer's in the same stripes. */
static void stripes_are_the_rasterizers(void)
{
	static struct proto_point p[100];
	static uint32_t px[W * H];
	struct client *c = client_open(&one);
	unsigned seed = 5;
	struct front f;
	int bad = 0;

	if (!c)
		return;
	spanning(p, 100, &seed);
	CHECK(polygon_is_cut(p, 100, px), "a polygon over the layer is not cut in stripes");
	client_clear(c, BACKGROUND);
	client_color(c, 0x80ff8020u);
	send_polygon(c, p, 100);
	CHECK(client_answer(c).errors == 0 && client_present_wait(c), "not drawn");
	if (front_read(&one, &f) == 0) {
		for (int i = 0; i < W * H; i++)
			bad += f.xrgb[i] != (px[i] & 0xffffff);
		front_free(&f);
	} else {
		bad = -1;
	}
	CHECK(bad == 0, "%d pixels differ from the rasterizer's in the same stripes", bad);
	client_close(c);
}

int main(void)
{
	static const char *const args1[] = {"--threads", "1", NULL};
	static const char *const args2[] = {"--threads", "2", NULL};

	if (daemon_start(&one, "1280x720", args1) < 0 || daemon_start(&two, "1280x720", args2) < 0) {
		printf("not ok - daemons did not start\n");
		daemon_stop(&one);
		return 1;
	}
	RUN(one_and_two_threads_draw_the_same);
	RUN(a_composed_frame_is_the_same);
	RUN(a_large_clear_sets_every_row);
	RUN(bands_agree_within_their_rounding);
	RUN(stripes_are_the_rasterizers);
	CHECK(daemon_stop(&one) == 0 && daemon_stop(&two) == 0, "daemons did not exit cleanly");
	return check_done();
}
