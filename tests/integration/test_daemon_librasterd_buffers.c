/* SPDX-License-Identifier: MIT */
/*
 * The stencil, mask, colour-write, accumulation, motion, flood and stats
 * calls of librasterd against the real daemon, read back by snapshot:
 * rd_stats counts each buffer as the protocol sizes it, from its first use
 * to rd_free_buffers; a stencil star drawn aliased clips an opaque
 * rectangle to exactly the pixel centres inside the star (a point-in-
 * polygon test in double), colour writes off drawing nothing; a rectangle
 * through a star in the mask is the star filled directly, within 1/255;
 * the accumulated mean of two frames is their mean within rounding, and
 * only inside the clip; a motion without motion is the polygon, and a
 * turning wheel is raster_fill_polygon_motion's; a flood fill takes the
 * region a breadth-first search of the frame before it finds; values out
 * of range are refused, naming the request.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "harness.h"
#include "raster.h"
#include "rasterd.h"

#define W 120
#define H 90
#define BG 0xff203040u
#define PI 3.14159265358979323846

static struct daemon d;

/* Present, wait until shown, copy the display into px (W * H): 0 or -errno. */
static int show(struct rd_conn *c, uint32_t *px)
{
	int64_t frame = rd_present(c);
	int ret =
		frame < 0 ? (int)frame : rd_wait_presented(c, (uint32_t)frame, HARNESS_TIMEOUT_MS);

	return ret ? ret : rd_snapshot(c, 0, 0, W, H, px);
}

static struct rd_conn *open_conn(void)
{
	struct rd_conn *c = NULL;

	CHECK(rd_connect(d.socket, &c) == 0, "connect");
	return c;
}

/* A five-pointed star around (cx, cy), outer radius r, in p[10]. */
static void star(struct rd_dpoint *p, double cx, double cy, double r)
{
	for (int i = 0; i < 10; i++) {
		double a = -PI / 2 + PI * i / 5, q = i % 2 ? 0.42 * r : r;

		p[i] = (struct rd_dpoint){cx + q * cos(a), cy + q * sin(a)};
	}
}

static void test_stats_count_each_buffer(void)
{
	struct rd_conn *c = open_conn();
	struct rd_stats s0, s;
	const uint64_t px = (uint64_t)W * H;

	if (!c)
		return;
	CHECK(rd_info(c)->caps & RD_CAPS_BUFFERS, "caps 0x%x without buffers", rd_info(c)->caps);
	CHECK(rd_stats(c, &s0) == 0, "stats");
	CHECK(s0.width == W && s0.height == H && s0.stencil == 0 && s0.mask == 0 && s0.accum == 0 &&
		      s0.limit == rd_info(c)->max_client_memory,
	      "a new layer: %ux%u, stencil %llu, mask %llu, accum %llu, limit %llu", s0.width,
	      s0.height, (unsigned long long)s0.stencil, (unsigned long long)s0.mask,
	      (unsigned long long)s0.accum, (unsigned long long)s0.limit);
	rd_clear_stencil(c, 0);
	rd_clear_mask(c, 255);
	rd_accum(c, RD_ACCUM_LOAD, 1);
	CHECK(rd_stats(c, &s) == 0 && s.stencil == px && s.mask == px && s.accum == 16 * px,
	      "8 bits, 8 bits and four floats a pixel: %llu %llu %llu",
	      (unsigned long long)s.stencil, (unsigned long long)s.mask,
	      (unsigned long long)s.accum);
	CHECK(s.total - s0.total == 18 * px, "the total grew by %llu",
	      (unsigned long long)(s.total - s0.total));
	CHECK(s.total >= s.pixels + s.depth + s.stencil + s.mask + s.accum + s.texture_bytes,
	      "the total counts every kind");
	rd_free_buffers(c, RD_BUFFER_STENCIL);
	CHECK(rd_stats(c, &s) == 0 && s.stencil == 0 && s.mask == px &&
		      s.total - s0.total == 17 * px,
	      "stencil freed");
	rd_free_buffers(c, RD_BUFFER_ALL);
	CHECK(rd_stats(c, &s) == 0 && s.stencil == 0 && s.mask == 0 && s.accum == 0 &&
		      s.depth == 0 && s.total == s0.total,
	      "all freed: total %llu, at first %llu", (unsigned long long)s.total,
	      (unsigned long long)s0.total);
	CHECK(rd_sync(c, NULL) == 0, "nothing refused");
	rd_disconnect(c);
}

/* Whether (x, y) is inside polygon p of n points (crossings), and not within eps of an edge. */
static int inside(const struct rd_dpoint *p, int n, double x, double y, double eps)
{
	bool in = false;

	for (int i = 0, j = n - 1; i < n; j = i++) {
		double ex = p[i].x - p[j].x, ey = p[i].y - p[j].y;
		double t = ((x - p[j].x) * ex + (y - p[j].y) * ey) / (ex * ex + ey * ey);
		double qx = p[j].x + fmin(1, fmax(0, t)) * ex,
		       qy = p[j].y + fmin(1, fmax(0, t)) * ey;

		if (hypot(x - qx, y - qy) < eps)
			return -1;
		if ((p[i].y > y) != (p[j].y > y) && x < p[j].x + (y - p[j].y) * ex / ey)
			in = !in;
	}
	return in;
}

static void test_stencil_star_clips_to_pixel_centres(void)
{
	struct rd_conn *c = open_conn();
	uint32_t *px = calloc(W * H, 4), ten = 10;
	struct rd_dpoint p[10];
	int bad = 0, in = 0;

	if (!c || !px)
		goto out;
	star(p, 60.3, 46.1, 40);
	rd_clear(c, BG);
	rd_set_aa(c, RD_AA_NONE, 0);
	rd_set_stencil(c, true, RD_STENCIL_ALWAYS, 1, 0xff, RD_STENCIL_KEEP, RD_STENCIL_REPLACE,
		       0xff);
	rd_set_color_write(c, false);
	rd_set_color(c, 0xffffffff);
	rd_polygon_d(c, p, &ten, 1);
	CHECK(show(c, px) == 0, "shown");
	for (int i = 0; i < W * H; i++)
		bad += px[i] != BG;
	CHECK(bad == 0, "colour writes off: %d pixels drawn", bad);
	rd_set_color_write(c, true);
	rd_set_stencil(c, true, RD_STENCIL_EQUAL, 1, 0xff, RD_STENCIL_KEEP, RD_STENCIL_KEEP, 0xff);
	rd_set_aa(c, RD_AA_EXACT, 0);
	rd_set_color(c, 0xffe0a040);
	rd_rect(c, 0, 0, W, H);
	CHECK(show(c, px) == 0, "shown");
	for (int y = 0; y < H; y++) {
		for (int x = 0; x < W; x++) {
			int k = inside(p, 10, x + 0.5, y + 0.5, 1e-6);

			in += k == 1;
			if (k >= 0 && px[y * W + x] != (k ? 0xffe0a040u : BG) && bad++ == 0)
				CHECK(0, "pixel (%d, %d) is 0x%08x, its centre %s the star", x, y,
				      px[y * W + x], k ? "inside" : "outside");
		}
	}
	CHECK(bad == 0 && in > 1000, "%d pixels wrong, %d inside", bad, in);
	CHECK(rd_sync(c, NULL) == 0, "nothing refused");
out:
	free(px);
	rd_disconnect(c);
}

/* Worst channel difference of two pixel arrays, and how many pixels are neither a nor b. */
static int worst(const uint32_t *a, const uint32_t *b, uint32_t fg, uint32_t bg, int *partial)
{
	int w = 0;

	*partial = 0;
	for (int i = 0; i < W * H; i++) {
		int dd = pixel_diff(a[i] & 0xffffff, b[i] & 0xffffff);

		w = dd > w ? dd : w;
		*partial += a[i] != fg && a[i] != bg;
	}
	return w;
}

static void test_mask_star_is_the_star_filled(void)
{
	struct rd_conn *c = open_conn();
	uint32_t *a = calloc(W * H, 4), *b = calloc(W * H, 4), ten = 10;
	struct rd_dpoint p[10];
	int w, partial = 0;

	if (!c || !a || !b)
		goto out;
	star(p, 58.7, 44.2, 38);
	rd_clear(c, BG);
	rd_clear_mask(c, 0);
	rd_set_mask(c, false, true, RD_MASK_UNION);
	rd_set_color_write(c, false);
	rd_polygon_d(c, p, &ten, 1);
	rd_set_color_write(c, true);
	rd_set_mask(c, true, false, RD_MASK_REPLACE);
	rd_set_color(c, 0xff40c0ff);
	rd_rect(c, 0, 0, W, H);
	rd_set_mask(c, false, false, RD_MASK_REPLACE);
	CHECK(show(c, a) == 0, "masked shown");
	rd_clear(c, BG);
	rd_polygon_d(c, p, &ten, 1);
	CHECK(show(c, b) == 0, "filled shown");
	w = worst(a, b, 0xff40c0ff, BG, &partial);
	CHECK(w <= 1 && partial > 50, "%d/255 off the star filled, %d edge pixels", w, partial);
	CHECK(rd_sync(c, NULL) == 0, "nothing refused");
out:
	free(a);
	free(b);
	rd_disconnect(c);
}

static void test_accum_mean_inside_the_clip(void)
{
	struct rd_conn *c = open_conn();
	uint32_t *px = calloc(W * H, 4);
	int bad = 0;

	if (!c || !px)
		goto out;
	/* (0.5 * 0xff0000c0 + 0.5 * 0xffff40ff) per channel: 7f.8, 20, df.8 */
	rd_clear(c, 0xff0000c0);
	rd_accum(c, RD_ACCUM_LOAD, 0.5f);
	rd_clear(c, 0xffff40ff);
	rd_accum(c, RD_ACCUM_ACCUM, 0.5f);
	rd_set_clip(c, 10, 20, 50, 30);
	rd_accum(c, RD_ACCUM_RETURN, 1);
	rd_reset_clip(c);
	CHECK(show(c, px) == 0, "shown");
	for (int y = 0; y < H; y++) {
		for (int x = 0; x < W; x++) {
			bool in = x >= 10 && x < 60 && y >= 20 && y < 50;
			uint32_t v = px[y * W + x], g = v >> 8 & 0xff, bl = v & 0xff;
			uint32_t r = v >> 16 & 0xff;
			/* 0x7f.8 and 0xdf.8: either neighbour is within the one rounding */
			bool ok = in ? (r == 0x7f || r == 0x80) && g == 0x20 &&
						  (bl == 0xdf || bl == 0xe0)
				     : v == 0xffff40ffu;

			if (!ok && bad++ == 0)
				CHECK(0, "pixel (%d, %d) is 0x%08x", x, y, v);
		}
	}
	CHECK(bad == 0, "%d pixels wrong", bad);
	rd_free_buffers(c, RD_BUFFER_ACCUM);
	CHECK(rd_sync(c, NULL) == 0, "nothing refused");
out:
	free(px);
	rd_disconnect(c);
}

/* The wheel of spokes, as a polygon of SPOKES contours. */
#define SPOKES 6
static void spokes(struct rd_dpoint *p, uint32_t *counts, double cx, double cy, double r)
{
	for (int i = 0; i < SPOKES; i++) {
		double a = 2 * PI * i / SPOKES, ca = cos(a), sa = sin(a), t = 2.5;

		p[4 * i] = (struct rd_dpoint){cx - sa * t, cy + ca * t};
		p[4 * i + 1] = (struct rd_dpoint){cx + ca * r - sa * t, cy + sa * r + ca * t};
		p[4 * i + 2] = (struct rd_dpoint){cx + ca * r + sa * t, cy + sa * r - ca * t};
		p[4 * i + 3] = (struct rd_dpoint){cx + sa * t, cy - ca * t};
		counts[i] = 4;
	}
}

/* The same wheel turned by m with the raster library, over BG, into px. */
static int local_motion(const struct rd_dpoint *dp, const uint32_t *counts,
			const struct rd_motion *m, uint32_t argb, uint32_t *px)
{
	struct raster_surface s = {px, W, H, W, {0, 0, W, H}, NULL};
	struct raster_style st = raster_style_default();
	struct raster_motion rm = {
		.pivot = {m->pivot.x, m->pivot.y},
		.from = {m->from.tx, m->from.ty, m->from.angle, m->from.scale},
		.to = {m->to.tx, m->to.ty, m->to.angle, m->to.scale},
		.samples = m->samples,
		.time = (enum raster_time)m->time,
		.seed = m->seed,
	};
	struct proto_motion pm = {m->samples,
				  m->time,
				  m->seed,
				  SPOKES,
				  m->pivot.x,
				  m->pivot.y,
				  {m->from.tx, m->from.ty, m->from.angle, m->from.scale},
				  {m->to.tx, m->to.ty, m->to.angle, m->to.scale}};
	uint8_t tail[SPOKES * 4 + sizeof(struct raster_point[4 * SPOKES])];
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_point p[4 * SPOKES];
	struct raster_rect stripe[2];
	int err = ctx ? raster_clear(&s, NULL, BG) : -1, k;

	for (int i = 0; i < 4 * SPOKES; i++)
		p[i] = (struct raster_point){dp[i].x, dp[i].y};
	st.color = argb;
	/* in the stripes the daemon cuts it in */
	memcpy(tail, counts, SPOKES * 4);
	memcpy(tail + SPOKES * 4, p, sizeof(p));
	k = harness_stripes(PROTO_MOTION, PROTO_F64, &pm, sizeof(pm), tail, sizeof(tail), &st, &s,
			    stripe);
	for (int i = 0; i < k && err == 0; i++) {
		s.clip = stripe[i];
		err = raster_fill_polygon_motion(ctx, &s, p, counts, SPOKES, &rm, &st);
	}
	raster_ctx_destroy(ctx);
	return err || k == 0 ? -1 : 0;
}

static void test_motion(void)
{
	struct rd_motion m = {.pivot = {60.25, 45.5},
			      .from = {0, 0, 0, 1},
			      .to = {0, 0, 0, 1},
			      .samples = 8,
			      .time = RD_TIME_REGULAR};
	struct rd_conn *c = open_conn();
	uint32_t *a = calloc(W * H, 4), *b = calloc(W * H, 4), counts[SPOKES];
	struct rd_dpoint p[4 * SPOKES];
	int w, partial, bad = 0;

	if (!c || !a || !b)
		goto out;
	spokes(p, counts, 60.25, 45.5, 40);
	rd_clear(c, BG);
	rd_set_color(c, 0xffe8eef8);
	rd_motion(c, p, counts, SPOKES, &m);
	CHECK(show(c, a) == 0, "still motion shown");
	rd_clear(c, BG);
	rd_polygon_d(c, p, counts, SPOKES);
	CHECK(show(c, b) == 0, "polygon shown");
	w = worst(a, b, 0xffe8eef8, BG, &partial);
	CHECK(w <= 1, "a motion that does not move is %d/255 off its polygon", w);
	m.to = (struct rd_pose){3, -2, 0.6, 1.1};
	m.samples = 24;
	m.time = RD_TIME_JITTER;
	m.seed = 77;
	rd_clear(c, BG);
	rd_motion(c, p, counts, SPOKES, &m);
	CHECK(show(c, a) == 0, "turning wheel shown");
	CHECK(local_motion(p, counts, &m, 0xffe8eef8, b) == 0, "local motion");
	for (int i = 0; i < W * H; i++)
		bad += (a[i] & 0xffffff) != (b[i] & 0xffffff);
	worst(a, b, 0xffe8eef8, BG, &partial);
	CHECK(bad == 0 && partial > 500,
	      "%d pixels differ from raster_fill_polygon_motion's, %d "
	      "blurred",
	      bad, partial);
	CHECK(rd_sync(c, NULL) == 0, "nothing refused");
out:
	free(a);
	free(b);
	rd_disconnect(c);
}

/*
 * A flood fill by breadth-first search: from (x, y) through the pixels of
 * the seed's colour (boundary 0) or not of boundary, 4- or 8-connected,
 * judged on px as it is, each set to argb once the search is done.
 */
static void bfs_fill(uint32_t *px, int x, int y, int conn, uint32_t boundary, uint32_t argb)
{
	int *q = malloc(sizeof(int) * W * H), head = 0, tail = 0;
	bool *seen = calloc(W * H, 1);
	uint32_t seed = px[y * W + x];

	if (!q || !seen)
		goto out;
	q[tail++] = y * W + x;
	seen[y * W + x] = true;
	while (head < tail) {
		int i = q[head++], cx = i % W, cy = i / W;

		for (int dy = -1; dy <= 1; dy++) {
			for (int dx = -1; dx <= 1; dx++) {
				int nx = cx + dx, ny = cy + dy, j = ny * W + nx;

				if ((dx && dy && conn == 4) || nx < 0 || nx >= W || ny < 0 ||
				    ny >= H || seen[j] ||
				    (boundary ? px[j] == boundary : px[j] != seed))
					continue;
				seen[j] = true;
				q[tail++] = j;
			}
		}
	}
	for (int i = 0; i < tail; i++)
		px[q[i]] = argb;
out:
	free(q);
	free(seen);
}

static void test_flood_takes_the_connected_region(void)
{
	struct rd_conn *c = open_conn();
	uint32_t *before = calloc(W * H, 4), *after = calloc(W * H, 4);
	struct rd_dpoint ring[96];
	uint32_t counts[2] = {48, 48};
	int bad = 0, filled = 0;

	if (!c || !before || !after)
		goto out;
	for (int i = 0; i < 48; i++) {
		double a = 2 * PI * i / 48;

		ring[i] = (struct rd_dpoint){60 + 35 * cos(a), 45 + 35 * sin(a)};
		ring[48 + i] = (struct rd_dpoint){60 + 30 * cos(a), 45 + 30 * sin(a)};
	}
	rd_clear(c, 0xffffffff);
	rd_set_aa(c, RD_AA_NONE, 0);
	rd_set_fill_rule(c, RD_FILL_EVEN_ODD);
	rd_set_color(c, 0xff000000);
	rd_polygon_d(c, ring, counts, 2);
	rd_rect(c, 20, 40, 80, 3); /* a bar across the inside: two regions */
	CHECK(show(c, before) == 0, "ring shown");
	rd_set_color(c, 0xffff0000);
	rd_flood(c, 60, 30, RD_FLOOD_SEED, 4, 0, 0);
	CHECK(show(c, after) == 0, "filled shown");
	bfs_fill(before, 60, 30, 4, 0, 0xffff0000);
	for (int i = 0; i < W * H; i++) {
		bad += before[i] != after[i];
		filled += after[i] == 0xffff0000u;
	}
	CHECK(bad == 0 && filled > 500 && filled < 2000,
	      "seed fill: %d pixels differ from the search's region of %d", bad, filled);
	/* from outside, in boundary mode, 8-connected: all that no black pixel parts from (0, 0) */
	rd_set_color(c, 0xff00ff00);
	rd_flood(c, 0, 0, RD_FLOOD_BOUNDARY, 8, 0xff000000, 0);
	CHECK(show(c, before) == 0, "second fill shown");
	bfs_fill(after, 0, 0, 8, 0xff000000, 0xff00ff00);
	bad = filled = 0;
	for (int i = 0; i < W * H; i++) {
		bad += before[i] != after[i];
		filled += after[i] == 0xff00ff00u;
	}
	CHECK(bad == 0 && filled > W * H / 2, "boundary fill: %d pixels differ of %d", bad, filled);
	CHECK(rd_sync(c, NULL) == 0, "nothing refused");
out:
	free(before);
	free(after);
	rd_disconnect(c);
}

/* Whether the daemon refused c's last request, and only it, as a bad value (RD_REFUSED_VALUE). */
static bool refused(struct rd_conn *c)
{
	uint32_t last = rd_last_request(c);
	struct rd_error e;

	return rd_sync(c, &e) == -EINVAL && e.request == last && e.code == RD_REFUSED_VALUE &&
	       rd_sync(c, NULL) == 0;
}

/* Values the wire carries but the daemon refuses, each named by its request number. */
static void test_refusals_name_the_request(void)
{
	const struct rd_dpoint tri[3] = {{10, 10}, {50, 10}, {10, 50}};
	const uint32_t three = 3;
	struct rd_motion m = {.from = {0, 0, 0, 1}, .to = {0, 0, 0, 1}, .samples = 0};
	struct rd_conn *c = open_conn();

	if (!c)
		return;
	CHECK(rd_motion(c, tri, &three, 1, &m) == 0 && refused(c), "0 samples");
	m.samples = 257;
	CHECK(rd_motion(c, tri, &three, 1, &m) == 0 && refused(c), "257 samples");
	m.samples = 256;
	m.to.scale = 0;
	CHECK(rd_motion(c, tri, &three, 1, &m) == 0 && refused(c), "scale 0");
	m.to.scale = 1;
	m.from.angle = INFINITY;
	CHECK(rd_motion(c, tri, &three, 1, &m) == 0 && refused(c), "an infinite angle");
	m.from.angle = 0;
	m.time = (enum rd_time)3;
	CHECK(rd_motion(c, tri, &three, 1, &m) == 0 && refused(c), "time 3");
	CHECK(rd_flood(c, 1, 1, RD_FLOOD_SEED, 5, 0, 0) == 0 && refused(c), "connectivity 5");
	CHECK(rd_flood(c, 1, 1, RD_FLOOD_SEED, 4, 0, 256) == 0 && refused(c), "tolerance 256");
	CHECK(rd_flood(c, 1, 1, (enum rd_flood_mode)2, 4, 0, 0) == 0 && refused(c), "mode 2");
	CHECK(rd_set_stencil(c, true, (enum rd_stencil_func)8, 0, 0, RD_STENCIL_KEEP,
			     RD_STENCIL_KEEP, 0) == 0 &&
		      refused(c),
	      "stencil func 8");
	CHECK(rd_set_mask(c, true, false, (enum rd_mask_op)4) == 0 && refused(c), "mask op 4");
	CHECK(rd_accum(c, (enum rd_accum_op)5, 1) == 0 && refused(c), "accum op 5");
	CHECK(rd_accum(c, RD_ACCUM_MULT, NAN) == 0 && refused(c), "accum NaN");
	CHECK(rd_free_buffers(c, 0x10) == 0 && refused(c), "buffer bit 4");
	m.samples = 256;
	m.time = RD_TIME_STOCHASTIC;
	CHECK(rd_motion(c, tri, &three, 1, &m) == 0 &&
		      rd_flood(c, 200, 200, RD_FLOOD_SEED, 8, 0, 0) == 0 && rd_sync(c, NULL) == 0,
	      "256 samples and a seed off the layer are no error");
	rd_disconnect(c);
}

int main(void)
{
	char size[16];

	snprintf(size, sizeof(size), "%dx%d", W, H);
	if (daemon_start(&d, size, NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(test_stats_count_each_buffer);
	RUN(test_stencil_star_clips_to_pixel_centres);
	RUN(test_mask_star_is_the_star_filled);
	RUN(test_accum_mean_inside_the_clip);
	RUN(test_motion);
	RUN(test_flood_takes_the_connected_region);
	RUN(test_refusals_name_the_request);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
