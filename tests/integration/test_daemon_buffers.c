/* SPDX-License-Identifier: MIT */
/*
 * The stencil, the clip mask, colour writes, accumulation, MOTION, FLOOD
 * and STATS through the real daemon on the mem backend. Every request is
 * sent through the socket and the same drawing is made in this process
 * by the rasterizer into a surface of the layer's size with the same
 * target (stencil, mask and accumulation buffers of its own): the front
 * page must show exactly those pixels (a MOTION drawn in bands: within
 * the rounding where a band's clip cuts an edge). Beside that oracle, properties
 * the pictures must have whatever the rasterizer does: pixels whose
 * stencil fails or whose mask is 0 keep the background, colour writes off
 * leave the frame as it was; and what STATS counts: a flat-colour 2D scene
 * holds no depth, stencil, mask or accumulation memory, each kind shows
 * its bytes (4, 1, 1, 16 a pixel) after its first use, and 0 after
 * FREE_BUFFERS, the total moving by exactly as much; a buffer that would
 * pass the per-client memory limit is refused with LIMIT naming it, and
 * nothing changes.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "band.h"
#include "check.h"
#include "harness.h"
#include "raster.h"

#define W 160
#define H 120
#define BACKGROUND 0xff203040u

static struct daemon d;

/* The same drawing made here: pixels and buffers of the layer's size, the target as the daemon
 * builds it. */
static struct scene {
	uint32_t px[W * H];
	uint8_t st[W * H], mk[W * H];
	float acc[4 * W * H];
	struct raster_stencil stencil;
	struct raster_mask mask;
	struct raster_accum accum;
	struct raster_surface s;
	struct raster_ctx *ctx;
	struct raster_style style;
	struct raster_stencil_test test;
	struct raster_target target;
	bool stencil_on, mask_use, mask_write, no_color;
} sc;

static void scene_begin(void)
{
	memset(sc.st, 0, sizeof(sc.st));
	memset(sc.mk, 255, sizeof(sc.mk));
	memset(sc.acc, 0, sizeof(sc.acc));
	sc.stencil = (struct raster_stencil){sc.st, W, H, W};
	sc.mask = (struct raster_mask){sc.mk, W, H, W};
	sc.accum = (struct raster_accum){sc.acc, W, H, 4 * W};
	sc.s = (struct raster_surface){sc.px, W, H, W, {0, 0, W, H}, NULL};
	sc.style = raster_style_default();
	sc.test = (struct raster_stencil_test){
		RASTER_STENCIL_ALWAYS, 0, 0xff, RASTER_STENCIL_KEEP, RASTER_STENCIL_KEEP, 0xff};
	sc.target = (struct raster_target){0};
	sc.stencil_on = sc.mask_use = sc.mask_write = sc.no_color = false;
	if (!sc.ctx)
		sc.ctx = raster_ctx_create();
	raster_clear(&sc.s, NULL, BACKGROUND);
}

/* The local target from the state, as request_target makes it. */
static void scene_target(void)
{
	sc.target = (struct raster_target){sc.stencil_on ? &sc.stencil : NULL,
					   &sc.test,
					   sc.mask_use ? &sc.mask : NULL,
					   sc.mask_write ? &sc.mask : NULL,
					   sc.target.mask_op,
					   sc.no_color};
	sc.s.target =
		sc.stencil_on || sc.mask_use || sc.mask_write || sc.no_color ? &sc.target : NULL;
}

/* Both sides: the drawing state. */
static void both_color(struct client *c, uint32_t argb)
{
	client_color(c, argb);
	sc.style.color = argb;
}

static void both_aa(struct client *c, uint32_t aa)
{
	client_send(c, PROTO_SET_AA, 0, &(struct proto_set_aa){aa, 11}, sizeof(struct proto_set_aa),
		    NULL, 0);
	sc.style.aa = (enum raster_aa)aa;
	sc.style.seed = 11;
}

static void both_stencil(struct client *c, bool on, uint32_t func, uint8_t ref, uint8_t mask,
			 uint8_t wmask, uint8_t fail, uint8_t pass)
{
	struct proto_set_stencil p = {on, func, ref, mask, wmask, 0, fail, pass, 0};

	client_send(c, PROTO_SET_STENCIL, 0, &p, sizeof(p), NULL, 0);
	sc.stencil_on = on;
	sc.test = (struct raster_stencil_test){
		(enum raster_stencil_func)func, ref,  mask, (enum raster_stencil_op)fail,
		(enum raster_stencil_op)pass,	wmask};
	scene_target();
}

static void both_mask(struct client *c, bool use, bool write, uint32_t op)
{
	struct proto_set_mask p = {use, write, op};

	client_send(c, PROTO_SET_MASK, 0, &p, sizeof(p), NULL, 0);
	sc.mask_use = use;
	sc.mask_write = write;
	sc.target.mask_op = (enum raster_mask_op)op;
	scene_target();
}

static void both_color_write(struct client *c, bool on)
{
	client_send(c, PROTO_SET_COLOR_WRITE, 0, &(struct proto_set_color_write){on}, 4, NULL, 0);
	sc.no_color = !on;
	scene_target();
}

static void both_clear(struct client *c, uint32_t argb)
{
	client_clear(c, argb);
	raster_clear(&sc.s, NULL, argb);
}

/* Both sides: a polygon of one contour (float64 points on the wire). */
static void both_polygon(struct client *c, const struct raster_point *p, uint32_t n)
{
	uint8_t tail[4 + 64 * 16];

	memcpy(tail, &n, 4);
	memcpy(tail + 4, p, n * sizeof(*p));
	client_send(c, PROTO_POLYGON, PROTO_F64, &(struct proto_polygon){1}, 4, tail,
		    4 + n * sizeof(*p));
	CHECK(raster_fill_polygon(sc.ctx, &sc.s, p, &n, 1, &sc.style) == 0, "local polygon");
}

static void both_rect(struct client *c, double x, double y, double w, double h)
{
	struct proto_rect64 r = {x, y, w, h};

	client_send(c, PROTO_RECT, PROTO_F64, &r, sizeof(r), NULL, 0);
	CHECK(raster_fill_rect(sc.ctx, &sc.s, x, y, w, h, &sc.style) == 0, "local rect");
}

static void both_line(struct client *c, double x0, double y0, double x1, double y1)
{
	struct proto_line64 l = {{x0, y0}, {x1, y1}};

	client_send(c, PROTO_LINE, PROTO_F64, &l, sizeof(l), NULL, 0);
	CHECK(raster_draw_line(sc.ctx, &sc.s, (struct raster_point){x0, y0},
			       (struct raster_point){x1, y1}, &sc.style) == 0,
	      "local line");
}

static void both_motion(struct client *c, const struct raster_point *p, uint32_t n,
			const struct proto_motion *m)
{
	uint8_t tail[4 + 64 * 16];
	struct raster_motion rm = {{m->pivot_x, m->pivot_y},
				   {m->from.tx, m->from.ty, m->from.angle, m->from.scale},
				   {m->to.tx, m->to.ty, m->to.angle, m->to.scale},
				   m->samples,
				   (enum raster_time)m->time,
				   m->seed};

	struct raster_rect clip = sc.s.clip, stripe[2];
	int k;

	memcpy(tail, &n, 4);
	memcpy(tail + 4, p, n * sizeof(*p));
	client_send(c, PROTO_MOTION, PROTO_F64, m, sizeof(*m), tail, 4 + n * sizeof(*p));
	/* in the daemon's stripes when it cuts the draw; at once when it draws it in bands */
	k = harness_stripes(PROTO_MOTION, PROTO_F64, m, sizeof(*m), tail, 4 + n * sizeof(*p),
			    &sc.style, &sc.s, stripe);
	if (k == 0)
		stripe[k++] = clip;
	for (int i = 0; i < k; i++) {
		sc.s.clip = stripe[i];
		CHECK(raster_fill_polygon_motion(sc.ctx, &sc.s, p, &n, 1, &rm, &sc.style) == 0,
		      "local motion");
	}
	sc.s.clip = clip;
}

/* Both sides: a flood fill; the pixels it filled here. */
static uint64_t both_flood(struct client *c, const struct proto_flood *f)
{
	struct raster_flood rf = {
		f->x,	     f->y,	  (enum raster_flood_mode)f->mode, f->connectivity,
		f->boundary, f->tolerance};
	uint64_t filled = 0;

	client_send(c, PROTO_FLOOD, 0, f, sizeof(*f), NULL, 0);
	CHECK(raster_flood_fill(sc.ctx, &sc.s, &rf, &sc.style, &filled) == 0, "local flood");
	return filled;
}

static void both_accum(struct client *c, uint32_t op, float value)
{
	struct proto_accum a = {op, value};

	client_send(c, PROTO_ACCUM, 0, &a, sizeof(a), NULL, 0);
	CHECK(raster_accum(&sc.accum, &sc.s, (enum raster_accum_op)op, value, NULL) == 0,
	      "local accum");
}

static void both_clip(struct client *c, int32_t x, int32_t y, uint32_t w, uint32_t h)
{
	struct proto_set_clip k = {x, y, w, h};

	client_send(c, PROTO_SET_CLIP, 0, &k, sizeof(k), NULL, 0);
	sc.s.clip = (struct raster_rect){x, y, x + (int32_t)w, y + (int32_t)h};
}

/* A five-pointed star around (cx, cy), its points in p (10). */
static void star(struct raster_point *p, double cx, double cy, double r)
{
	for (int i = 0; i < 10; i++) {
		double a = M_PI * i / 5 - M_PI / 2, k = i % 2 ? r * 0.4 : r;

		p[i] = (struct raster_point){cx + k * cos(a), cy + k * sin(a)};
	}
}

/* A disc of n points. */
static void disc(struct raster_point *p, int n, double cx, double cy, double r)
{
	for (int i = 0; i < n; i++)
		p[i] = (struct raster_point){cx + r * cos(2 * M_PI * i / n),
					     cy + r * sin(2 * M_PI * i / n)};
}

/* A picture over all of the layer: translucent and opaque fills, a line, a moving triangle. */
static void picture(struct client *c)
{
	struct raster_point tri[3] = {{-10, 20.5}, {170, 5.25}, {90, 130}};
	struct raster_point quad[4] = {{5, 100}, {150, 90.5}, {140, 118}, {20, 115}};
	struct raster_point mover[3] = {{60, 40}, {100, 45}, {75, 80}};
	struct proto_motion m = {
		8, PROTO_TIME_REGULAR, 3, 1, 80, 60, {0, 0, 0, 1}, {12, -6, 0.4, 1.2}};

	both_color(c, 0xffd04020u);
	both_rect(c, 0, 0, W, H);
	both_color(c, 0x8020c0f0u);
	both_polygon(c, tri, 3);
	both_color(c, 0xff30ff60u);
	both_polygon(c, quad, 4);
	both_color(c, 0xc0ffffffu);
	both_line(c, 3.5, 3.5, 150.25, 110.75);
	both_color(c, 0xe0f0e020u);
	both_motion(c, mover, 3, &m);
}

/* Pixels of the front page that differ from the local picture, -1 if unreadable. */
static int front_differences(void)
{
	struct front f;
	int bad = 0;

	if (front_read(&d, &f) < 0)
		return -1;
	for (int i = 0; i < W * H; i++)
		bad += (f.xrgb[i] & 0xffffff) != (sc.px[i] & 0xffffff);
	front_free(&f);
	return bad;
}

/* Present, and the front page against the local picture. */
static void shows_the_scene(struct client *c, const char *what)
{
	struct answer a = client_answer(c);
	int bad;

	CHECK(a.errors == 0, "%s: ERROR %s '%s'", what, proto_error_name(a.code), a.text);
	bad = client_present_wait(c) ? front_differences() : -1;
	CHECK(bad == 0, "%s: %d pixels differ from the rasterizer's", what, bad);
}

static void stencil_clips_a_picture(void)
{
	struct client *c = client_open(&d);
	struct raster_point p[10];
	int outside = 0, inside = 0;

	if (!c)
		return;
	scene_begin();
	both_clear(c, BACKGROUND);
	/* the star writes 1 into the stencil, nothing into the pixels */
	both_aa(c, PROTO_AA_NONE);
	both_stencil(c, true, PROTO_DEPTH_ALWAYS, 1, 0xff, 0xff, PROTO_STENCIL_KEEP,
		     PROTO_STENCIL_REPLACE);
	both_color_write(c, false);
	star(p, 80, 60, 55);
	both_polygon(c, p, 10);
	both_color_write(c, true);
	both_aa(c, PROTO_AA_EXACT);
	both_stencil(c, true, PROTO_DEPTH_EQUAL, 1, 0xff, 0, PROTO_STENCIL_KEEP,
		     PROTO_STENCIL_KEEP);
	picture(c);
	shows_the_scene(c, "stencilled picture");
	for (int i = 0; i < W * H; i++) {
		outside += sc.st[i] == 0 && sc.px[i] != BACKGROUND;
		inside += sc.st[i] == 1 && sc.px[i] != BACKGROUND;
	}
	CHECK(outside == 0 && inside > 2000,
	      "%d pixels drawn where the stencil fails, %d where it passes", outside, inside);
	client_close(c);
}

static void mask_clips_a_picture(void)
{
	struct client *c = client_open(&d);
	struct raster_point p[64];
	int outside = 0, partial = 0;

	if (!c)
		return;
	scene_begin();
	both_clear(c, BACKGROUND);
	/* the mask: 0, then an antialiased disc added */
	client_send(c, PROTO_CLEAR_MASK, 0, &(struct proto_clear_mask){0}, 4, NULL, 0);
	CHECK(raster_mask_clear(&sc.mask, NULL, 0) == 0, "local mask clear");
	both_mask(c, false, true, PROTO_MASK_UNION);
	both_color_write(c, false);
	disc(p, 64, 70.3, 55.7, 40.2);
	both_polygon(c, p, 64);
	both_color_write(c, true);
	both_mask(c, true, false, PROTO_MASK_REPLACE);
	picture(c);
	shows_the_scene(c, "masked picture");
	for (int i = 0; i < W * H; i++) {
		outside += sc.mk[i] == 0 && sc.px[i] != BACKGROUND;
		partial += sc.mk[i] > 0 && sc.mk[i] < 255;
	}
	CHECK(outside == 0 && partial > 100,
	      "%d pixels drawn where the mask is 0; %d partial mask values", outside, partial);
	client_close(c);
}

static struct proto_stats_data stats(struct client *c)
{
	static uint32_t token = 0x57a70000;
	struct proto_stats_data none = {0};
	struct proto_event ev;

	client_send(c, PROTO_STATS, 0, &(struct proto_stats){++token}, 4, NULL, 0);
	if (client_wait(c, PROTO_STATS_DATA, &ev, HARNESS_TIMEOUT_MS) != 1) {
		CHECK(0, "no STATS_DATA");
		return none;
	}
	CHECK(ev.u.stats.token == token, "STATS_DATA token %u for %u", ev.u.stats.token, token);
	return ev.u.stats;
}

static void color_writes_off_leave_the_pixels(void)
{
	struct client *c = client_open(&d);
	struct proto_stats_data s;

	if (!c)
		return;
	scene_begin();
	both_clear(c, BACKGROUND);
	picture(c);
	shows_the_scene(c, "the first picture");
	both_color_write(c, false);
	both_aa(c, PROTO_AA_GRID4);
	picture(c);
	both_clear(c, BACKGROUND); /* CLEAR is not a draw: it writes anyway */
	both_color_write(c, true);
	both_aa(c, PROTO_AA_EXACT);
	picture(c);
	both_color_write(c, false);
	both_color(c, 0xff000000u);
	both_rect(c, 0, 0, W, H);
	shows_the_scene(c, "drawn again with colour writes off");
	s = stats(c);
	CHECK(s.stencil == 0 && s.mask == 0 && s.depth == 0 && s.accum == 0,
	      "colour writes off alone allocated buffers: %llu %llu %llu %llu",
	      (unsigned long long)s.stencil, (unsigned long long)s.mask,
	      (unsigned long long)s.depth, (unsigned long long)s.accum);
	client_close(c);
}

static void accumulated_subframes_equal_raster_accum(void)
{
	struct client *c = client_open(&d);
	struct raster_point p[10];
	double sum = 0;

	if (!c)
		return;
	scene_begin();
	for (int i = 0; i < 8; i++) {
		both_clear(c, BACKGROUND);
		both_color(c, 0xfff0d060u);
		star(p, 40 + 9.37 * i, 60 + 1.5 * i, 30);
		both_polygon(c, p, 10);
		both_accum(c, i ? PROTO_ACCUM_ACCUM : PROTO_ACCUM_LOAD, 0.125f);
	}
	/* RETURN inside a clip: outside it the last sub-frame stays */
	both_clip(c, 10, 8, 140, 100);
	both_accum(c, PROTO_ACCUM_RETURN, 1.0f);
	shows_the_scene(c, "eight sub-frames returned");
	for (int i = 0; i < 4 * W * H; i++)
		sum += sc.acc[i];
	CHECK(sum > 0, "nothing accumulated");
	client_close(c);
}

static void motion_equals_the_rasterizers(void)
{
	static const uint32_t times[] = {PROTO_TIME_REGULAR, PROTO_TIME_JITTER,
					 PROTO_TIME_STOCHASTIC};
	struct raster_point p[10];

	star(p, 50, 50, 30);
	for (int t = 0; t < 3; t++) {
		struct client *c = client_open(&d);
		struct proto_motion m = {
			t == 0 ? 1 : 24,       times[t], 7u + t, 1, 50, 50, {0, 0, 0, 1},
			{60, 20, t * 1.3, 0.6}};

		if (!c)
			return;
		scene_begin();
		both_clear(c, BACKGROUND);
		both_aa(c, t == 2 ? PROTO_AA_GRID2 : PROTO_AA_EXACT);
		both_color(c, 0xd0ff8040u);
		both_motion(c, p, 10, &m);
		shows_the_scene(c, "a moving star");
		client_close(c);
	}
}

/*
 * A MOTION the daemon's cost model cuts into bands (checked with band.c
 * here) equals the rasterizer drawing it at once, but where a band's clip
 * cuts an edge: within two 8-bit steps.
 */
static void a_motion_in_bands_equals_it_at_once(void)
{
	static uint8_t msg[PROTO_MAX_MESSAGE] __attribute__((aligned(8)));
	static struct band b;
	struct client *c = client_open(&d);
	struct raster_point p[48];
	struct proto_motion m = {64,	       PROTO_TIME_JITTER, 9, 1, 80, 60,
				 {0, 0, 0, 1}, {25, -10, 2, 0.7}};
	uint8_t tail[4 + sizeof(p)];
	uint32_t n = 48;
	struct proto_request req;
	const char *why = "";
	int bands = 0, worst = 0;
	struct front f;
	size_t len;

	if (!c)
		return;
	srand(5);
	for (uint32_t i = 0; i < n; i++)
		p[i] = (struct raster_point){rand() % (W * 4) / 4.0, rand() % (H * 4) / 4.0};
	memcpy(tail, &n, 4);
	memcpy(tail + 4, p, sizeof(p));
	len = proto_encode(msg, sizeof(msg), PROTO_MOTION, PROTO_F64, &m, sizeof(m), tail,
			   sizeof(tail));
	scene_begin();
	CHECK(len && proto_decode_request(msg, len, &req, &why) == PROTO_ERR_NONE, "MOTION: %s",
	      why);
	CHECK(band_plan(&b, &req, &sc.style, NULL, &sc.s, SIZE_MAX, &why) == 0, "refused: %s", why);
	while (band_active(&b) && ++bands)
		band_next(&b);
	CHECK(bands >= 2, "the daemon draws it in %d bands, expected 2 or more", bands);
	both_clear(c, BACKGROUND);
	both_color(c, 0xe0a0ff30u);
	both_motion(c, p, n, &m);
	CHECK(client_answer(c).errors == 0, "MOTION refused");
	if (!client_present_wait(c) || front_read(&d, &f) < 0) {
		CHECK(0, "no frame");
		client_close(c);
		return;
	}
	for (int i = 0; i < W * H; i++)
		worst = pixel_diff(f.xrgb[i] & 0xffffff, sc.px[i] & 0xffffff) > worst
				? pixel_diff(f.xrgb[i] & 0xffffff, sc.px[i] & 0xffffff)
				: worst;
	front_free(&f);
	printf("# a motion of 64 instants in %d bands: at most %d/255 from it drawn at once\n", bands,
	       worst);
	CHECK(worst <= 2, "a channel differs by %d/255 from the motion drawn at once", worst);
	client_close(c);
}

static void flood_equals_the_rasterizers(void)
{
	struct client *c = client_open(&d);
	struct raster_point ring[32], hole[32];
	struct proto_flood seed = {80, 60, PROTO_FLOOD_SEED, 4, 0, 0};
	struct proto_flood bound = {2, 2, PROTO_FLOOD_BOUNDARY, 8, 0xffffffffu, 0};
	struct proto_flood away = {-1, 60, PROTO_FLOOD_SEED, 8, 0, 255};
	uint64_t a, b, e;

	if (!c)
		return;
	scene_begin();
	both_clear(c, BACKGROUND);
	both_aa(c, PROTO_AA_NONE);
	both_color(c, 0xffffffffu);
	disc(ring, 32, 80, 60, 50);
	both_polygon(c, ring, 32);
	both_color(c, BACKGROUND);
	disc(hole, 32, 80, 60, 45);
	both_polygon(c, hole, 32);
	both_color(c, 0xff00ff00u);
	a = both_flood(c, &seed);
	both_color(c, 0x80ff0000u);
	b = both_flood(c, &bound);
	e = both_flood(c, &away);
	shows_the_scene(c, "flood fills");
	CHECK(a > 1000 && a < 45 * 45 * 4 && b > 1000 && e == 0,
	      "filled %llu inside the ring, %llu outside it, %llu from a seed off the layer",
	      (unsigned long long)a, (unsigned long long)b, (unsigned long long)e);
	client_close(c);
}

/* Whether s's buffers hold exactly depth, stencil, mask and accum bytes. */
static bool holds(const struct proto_stats_data *s, uint64_t depth, uint64_t stencil, uint64_t mask,
		  uint64_t accum)
{
	return s->depth == depth && s->stencil == stencil && s->mask == mask && s->accum == accum;
}

static void stats_count_each_kind_from_its_first_use(void)
{
	struct client *c = client_open(&d);
	struct raster_point p[10];
	struct proto_stats_data s0, s;
	const uint64_t n = W * H;

	if (!c)
		return;
	scene_begin();
	both_clear(c, BACKGROUND);
	star(p, 80, 60, 40);
	both_polygon(c, p, 10);
	both_line(c, 0, 0, 100, 50);
	both_rect(c, 10, 10, 20, 20);
	s0 = stats(c);
	CHECK(holds(&s0, 0, 0, 0, 0) && s0.pixels == 8 * n && s0.width == W && s0.height == H &&
		      s0.textures == 0 && s0.texture_bytes == 0 && s0.limit == 64u << 20 &&
		      s0.total > s0.pixels && s0.total <= s0.limit,
	      "a flat 2D scene: depth %llu stencil %llu mask %llu accum %llu pixels %llu total "
	      "%llu",
	      (unsigned long long)s0.depth, (unsigned long long)s0.stencil,
	      (unsigned long long)s0.mask, (unsigned long long)s0.accum,
	      (unsigned long long)s0.pixels, (unsigned long long)s0.total);
	/* the state alone allocates nothing */
	both_stencil(c, true, PROTO_DEPTH_ALWAYS, 3, 0xff, 0xff, PROTO_STENCIL_KEEP,
		     PROTO_STENCIL_REPLACE);
	both_mask(c, true, false, PROTO_MASK_REPLACE);
	s = stats(c);
	CHECK(holds(&s, 0, 0, 0, 0) && s.total == s0.total, "SET_STENCIL, SET_MASK allocated");
	both_polygon(c, p, 10);
	s = stats(c);
	CHECK(holds(&s, 0, n, n, 0) && s.total == s0.total + 2 * n,
	      "a stencilled, masked draw: stencil %llu mask %llu", (unsigned long long)s.stencil,
	      (unsigned long long)s.mask);
	both_stencil(c, false, PROTO_DEPTH_ALWAYS, 0, 0xff, 0xff, 0, 0);
	both_mask(c, false, false, 0);
	client_send(c, PROTO_FREE_BUFFERS, 0, &(struct proto_free_buffers){PROTO_BUFFER_STENCIL}, 4,
		    NULL, 0);
	s = stats(c);
	CHECK(holds(&s, 0, 0, n, 0) && s.total == s0.total + n, "FREE_BUFFERS STENCIL");
	both_accum(c, PROTO_ACCUM_LOAD, 0.5f);
	client_send(c, PROTO_CLEAR_DEPTH, 0, &(struct proto_clear_depth){0.5f}, 4, NULL, 0);
	client_send(c, PROTO_CLEAR_STENCIL, 0, &(struct proto_clear_stencil){9}, 4, NULL, 0);
	s = stats(c);
	CHECK(holds(&s, 4 * n, n, n, 16 * n) && s.total == s0.total + 22 * n,
	      "each kind's bytes: depth %llu stencil %llu mask %llu accum %llu",
	      (unsigned long long)s.depth, (unsigned long long)s.stencil,
	      (unsigned long long)s.mask, (unsigned long long)s.accum);
	client_send(c, PROTO_FREE_BUFFERS, 0,
		    &(struct proto_free_buffers){PROTO_BUFFER_DEPTH | PROTO_BUFFER_ACCUM}, 4, NULL,
		    0);
	s = stats(c);
	CHECK(holds(&s, 0, n, n, 0), "FREE_BUFFERS DEPTH | ACCUM");
	client_send(c, PROTO_FREE_BUFFERS, 0, &(struct proto_free_buffers){PROTO_BUFFER_ALL}, 4,
		    NULL, 0);
	s = stats(c);
	CHECK(holds(&s, 0, 0, 0, 0) && s.total == s0.total, "FREE_BUFFERS ALL");
	shows_the_scene(c, "the picture the buffers' requests left");
	client_close(c);
}

/* Send one request of payload (tail) and expect one ERROR LIMIT naming it and what; nothing
 * changes. */
static void over_the_limit(struct client *c, uint16_t op, uint16_t flags, const void *payload,
			   size_t len, const void *tail, size_t tail_len, const char *what)
{
	struct proto_stats_data before = stats(c), after;
	uint32_t n = client_send(c, op, flags, payload, len, tail, tail_len);
	struct answer a = client_answer(c);

	CHECK(a.errors == 1 && a.request == n && a.code == PROTO_ERR_LIMIT &&
		      text_names(a.text, proto_opcode_name(op)) && text_names(a.text, what),
	      "%s: %d errors, the first {%u, %s, '%s'}", proto_opcode_name(op), a.errors, a.request,
	      proto_error_name(a.code), a.text);
	after = stats(c);
	CHECK(after.total == before.total &&
		      holds(&after, before.depth, before.stencil, before.mask, before.accum),
	      "%s: refused, and the memory moved from %llu to %llu", proto_opcode_name(op),
	      (unsigned long long)before.total, (unsigned long long)after.total);
}

/*
 * A layer of N pixels, N a sixteenth of what the client may hold beside
 * its transport: its surfaces take 8 N; an accumulation buffer (16 N)
 * never fits beside them; a stencil and a mask do (10 N), and so does a
 * masked draw's scratch (the rasterizer's, 4 N) and then a depth buffer
 * (14 N), after which the scratch of a masked draw no longer does.
 */
static void buffers_over_the_limit_are_refused(void)
{
	struct client *c = client_open(&d);
	struct proto_stats_data s;
	struct raster_point p[10], q[10];
	struct proto_accum ret = {PROTO_ACCUM_RETURN, 1}, load = {PROTO_ACCUM_LOAD, 1};
	uint8_t tail[4 + sizeof(p)];
	uint32_t w = 2048, h, ten = 10;
	uint64_t n, base;

	if (!c)
		return;
	s = stats(c);
	base = s.total - s.pixels;
	n = (s.limit - base) / 16;
	h = (uint32_t)(n / w);
	n = (uint64_t)w * h;
	client_layer(c, 0, 0, w, h, 0, true);
	scene_begin();
	both_clear(c, BACKGROUND);
	s = stats(c);
	CHECK(s.width == w && s.pixels == 8 * n && s.total == base + 8 * n, "the %ux%u layer", w,
	      h);
	over_the_limit(c, PROTO_ACCUM, 0, &ret, sizeof(ret), NULL, 0, "accumulation buffer");
	client_send(c, PROTO_CLEAR_STENCIL, 0, &(struct proto_clear_stencil){1}, 4, NULL, 0);
	CHECK(raster_stencil_clear(&sc.stencil, NULL, 1) == 0, "local stencil clear");
	both_stencil(c, true, PROTO_DEPTH_EQUAL, 1, 0xff, 0, 0, 0);
	both_mask(c, true, false, PROTO_MASK_REPLACE);
	both_color(c, 0xff80ff80u);
	star(p, 80, 60, 40);
	both_polygon(c, p, 10);
	s = stats(c);
	CHECK(holds(&s, 0, n, n, 0) && s.total == base + 10 * n, "stencil and mask beside it");
	client_send(c, PROTO_CLEAR_DEPTH, 0, &(struct proto_clear_depth){0}, 4, NULL, 0);
	s = stats(c);
	CHECK(holds(&s, 4 * n, n, n, 0) && s.total == base + 14 * n, "and a depth buffer");
	over_the_limit(c, PROTO_ACCUM, 0, &load, sizeof(load), NULL, 0, "accumulation buffer");
	/*
	 * the masked draw's scratch is over what is left now: a star's points
	 * in a ring that crosses itself (a simple ring's coverage goes to the
	 * target without scratch)
	 */
	memcpy(tail, &ten, 4);
	star(q, 50, 50, 20);
	for (int i = 0; i < 10; i++)
		p[i] = q[i * 3 % 10];
	memcpy(tail + 4, p, sizeof(p));
	over_the_limit(c, PROTO_POLYGON, PROTO_F64, &(struct proto_polygon){1}, 4, tail,
		       sizeof(tail), "memory limit");
	shows_the_scene(c, "the layer at the limit");
	client_close(c);
}

int main(void)
{
	if (daemon_start(&d, "160x120", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(stencil_clips_a_picture);
	RUN(mask_clips_a_picture);
	RUN(color_writes_off_leave_the_pixels);
	RUN(accumulated_subframes_equal_raster_accum);
	RUN(motion_equals_the_rasterizers);
	RUN(a_motion_in_bands_equals_it_at_once);
	RUN(flood_equals_the_rasterizers);
	RUN(stats_count_each_kind_from_its_first_use);
	RUN(buffers_over_the_limit_are_refused);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	raster_ctx_destroy(sc.ctx);
	return check_done();
}
