// SPDX-License-Identifier: MIT
/*
 * Legal requests that cost as much as the limits allow, against the real
 * daemon on its default output (mem, 800x480, default options), each with
 * a well-behaved client presenting frames in a loop beside it (a child
 * process): that client's frames must keep reaching the screen promptly
 * (p99 and max of PRESENT -> PRESENTED), the attacker must get its answer
 * (drawn, or LIMIT at once), a new client must be welcomed promptly, and
 * the daemon's memory must come back once the attacker leaves. Among them
 * the buffers' family: huge MOTIONs, a flood of a checkerboard over the
 * memory limit, stencil and mask spam, ACCUM on a layer at the limit.
 * tests/hostile/README.md states the bounds.
 */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "attack.h"
#include "probe.h"
#include "attack_check.h"

#define W 800
#define H 480
#define SIGTERM_MS 100.0

static struct daemon d;
static long idle_rss_kb;

static uint32_t rng_state = 12345;

static float rnd(float max)
{
	rng_state = rng_state * 1664525u + 1013904223u;
	return (float)(rng_state >> 8) / (float)(1u << 24) * max;
}

static void set_stroke(struct client *c, float width, uint32_t cap, uint32_t join)
{
	struct proto_set_aa aa = {PROTO_AA_EXACT, 0};
	struct proto_set_stroke st = {width, cap, join, 4};

	client_send(c, PROTO_SET_AA, 0, &aa, sizeof(aa), NULL, 0);
	client_send(c, PROTO_SET_STROKE, 0, &st, sizeof(st), NULL, 0);
}

/* One attack: the watch beside it, a new client during it, the answer after it. */
static void attack(const char *what, void (*send_attack)(struct client *c, uint32_t n), uint32_t n)
{
	struct watch w;
	struct client *c = client_open(&d);

	CHECK(c != NULL, "%s: attacker not welcomed", what);
	if (!c || watch_start(&w, &d) < 0)
		return;
	send_attack(c, n);
	usleep(50000);
	welcome_prompt(&d, what, 0);
	answered(c, what);
	watch_check(&w, what, 0);
	client_close(c);
	memory_returned(&d, idle_rss_kb, what);
}

static void wide_segments(struct client *c, uint32_t n)
{
	struct proto_segments s = {n};
	struct proto_line *l = malloc(n * sizeof(*l));

	for (uint32_t i = 0; i < n; i++)
		l[i] = (struct proto_line){{rnd(W), rnd(H)}, {rnd(W), rnd(H)}};
	set_stroke(c, 1e7f, PROTO_CAP_ROUND, PROTO_JOIN_ROUND);
	client_send(c, PROTO_SEGMENTS, 0, &s, sizeof(s), l, n * sizeof(*l));
	free(l);
}

/* Whether the daemon runs under a wrapper (valgrind): draws take 20-50 times as long. */
static bool wrapped(void)
{
	const char *w = getenv("RASTERD_WRAPPER");

	return w && *w;
}

/* Whether so: draws that take seconds take minutes there, left to the native runs. */
static bool skipped_when_wrapped(void)
{
	if (wrapped())
		printf("# skipped under a wrapper: the draw takes minutes there\n");
	return wrapped();
}

/* Drawn, in bands for about 3 s. */
static void wide_round_strokes_4096_segments(void)
{
	if (!skipped_when_wrapped())
		attack("width 1e7, 4,096 segments", wide_segments, 4096);
}

/*
 * Round strokes of width 3 through random points over the output: 65,536
 * points need about 460 MB of the rasterizer's scratch (outline, rings,
 * edges), over the client's 64 MiB, and are refused at once; 8,192 are
 * drawn, in bands.
 */
static void round_stroke(struct client *c, uint32_t n)
{
	struct proto_polyline pl = {n};
	struct proto_point *p = attack_costly_points(W, H);

	set_stroke(c, 3, PROTO_CAP_ROUND, PROTO_JOIN_ROUND);
	if (p)
		client_send(c, PROTO_POLYLINE, 0, &pl, sizeof(pl), p, n * sizeof(*p));
	free(p);
}

static void long_round_strokes_keep_others_prompt(void)
{
	if (skipped_when_wrapped())
		return;
	attack("width 3, round, 65,536 random points", round_stroke, PROTO_MAX_POINTS);
	attack("width 3, round, 8,192 random points", round_stroke, 8192);
}

static void wide_round_strokes_32768_segments(void)
{
	attack("width 1e7, 32,768 segments", wide_segments, 32768);
}

/* A polyline whose points zigzag within a pixel: a round join at every one. */
static void zigzag(struct client *c, uint32_t n, float width)
{
	struct proto_polyline pl = {n};
	struct proto_point *p = malloc(n * sizeof(*p));

	for (uint32_t i = 0; i < n; i++)
		p[i] = (struct proto_point){400 + (float)(i % 2) * 0.5f, 240 + (float)(i % 3)};
	set_stroke(c, width, PROTO_CAP_ROUND, PROTO_JOIN_ROUND);
	client_send(c, PROTO_POLYLINE, 0, &pl, sizeof(pl), p, n * sizeof(*p));
	free(p);
}

static void zigzag_1e7(struct client *c, uint32_t n)
{
	zigzag(c, n, 1e7f);
}

static void zigzag_1000(struct client *c, uint32_t n)
{
	zigzag(c, n, 1000);
}

static void zigzag_300(struct client *c, uint32_t n)
{
	zigzag(c, n, 300);
}

static void wide_polyline_memory_is_bounded(void)
{
	attack("width 1e7, polyline of 65,536", zigzag_1e7, 65536);
	attack("width 1000, polyline of 16,384", zigzag_1000, 16384);
	attack("width 300, polyline of 65,536", zigzag_300, 65536);
}

/* POLYGON of one contour of n points made by at(i), sent count times with exact AA. */
static void send_polygon(struct client *c, uint32_t n, struct proto_point (*at)(uint32_t i),
			 int count)
{
	struct proto_set_aa aa = {PROTO_AA_EXACT, 0};
	struct proto_polygon pg = {1};
	size_t tail = 4 + n * sizeof(struct proto_point);
	uint8_t *buf = malloc(tail);
	struct proto_point *p = (struct proto_point *)(buf + 4);

	memcpy(buf, &n, 4);
	for (uint32_t i = 0; i < n; i++)
		p[i] = at(i);
	client_send(c, PROTO_SET_AA, 0, &aa, sizeof(aa), NULL, 0);
	for (int i = 0; i < count; i++)
		client_send(c, PROTO_POLYGON, 0, &pg, sizeof(pg), buf, tail);
	free(buf);
}

/* Every edge inside one row, across a 16,384-px layer. */
static struct proto_point flat_point(uint32_t i)
{
	return (struct proto_point){(float)(i % 2) * 16384, 200.25f + (float)(i % 4) * 0.125f};
}

static void flat(struct client *c, uint32_t n)
{
	struct proto_set_layer layer = {0, 0, 16384, H, 0, 1};

	client_send(c, PROTO_SET_LAYER, 0, &layer, sizeof(layer), NULL, 0);
	send_polygon(c, n, flat_point, 1);
}

static void flat_polygons_are_refused(void)
{
	attack("flat polygon of 65,536 on 16,384 px", flat, 65536);
}

static struct proto_point random_point(uint32_t i)
{
	(void)i;
	return (struct proto_point){rnd(W), rnd(H)};
}

/*
 * SIGTERM while what load sends is being drawn, band by band, on a daemon
 * of its own: it exits within a band or so.
 */
static void sigterm_during(const char *what, void (*load)(struct client *c))
{
	const char *const extra[] = {NULL};
	struct daemon d2;
	struct client *c;
	double t0, ms;
	int status;

	if (daemon_start(&d2, "800x480", extra) < 0) {
		CHECK(0, "second daemon_start");
		return;
	}
	c = client_open(&d2);
	CHECK(c != NULL, "attacker not welcomed");
	if (c)
		load(c);
	usleep(300000);
	t0 = attack_now_ms();
	status = daemon_stop(&d2);
	ms = attack_now_ms() - t0;
	printf("# SIGTERM during %s: exit %d in %.1f ms\n", what, status, ms);
	CHECK(status == 0, "exit status %d", status);
	CHECK_TIME(ms <= attack_scaled(SIGTERM_MS), "SIGTERM -> exit took %.1f ms > %.0f ms", ms,
		   attack_scaled(SIGTERM_MS));
	client_close(c);
}

/* The longest draws the daemon accepts: a queue of 65,536-point random polygons. */
static void long_polygons(struct client *c)
{
	send_polygon(c, 65536, random_point, 8);
}

static void sigterm_during_a_long_draw_ends_promptly(void)
{
	sigterm_during("long draws", long_polygons);
}

/*
 * The first ERROR before the SYNC_DONE of a SYNC sent now: 1 and *ev, 0
 * when none came, -1 when SYNC_DONE did not come either.
 */
static int error_before_sync(struct client *c, struct proto_event *ev)
{
	struct proto_sync sync = {1};
	struct proto_event e;
	int found = 0, ret;

	client_send(c, PROTO_SYNC, 0, &sync, sizeof(sync), NULL, 0);
	while ((ret = client_next_event(c, &e, HARNESS_TIMEOUT_MS)) == 1) {
		if (e.opcode == PROTO_SYNC_DONE)
			return found;
		if (e.opcode == PROTO_ERROR && !found) {
			*ev = e;
			found = 1;
		}
	}
	return -1;
}

/*
 * The buffers' family: MOTION, FLOOD, the stencil, the mask and
 * accumulation at what the limits allow.
 */

/* MOTION of samples time samples of n random points (jittered), exact AA. */
static void motion(struct client *c, uint32_t n, uint32_t samples)
{
	struct proto_set_aa aa = {PROTO_AA_EXACT, 0};
	struct proto_motion m = {samples, PROTO_TIME_JITTER, 5, 1, W / 2, H / 2, {0, 0, 0, 1},
				 {40, 25, 1.5, 1.25}};
	size_t tail = 4 + n * sizeof(struct proto_point);
	uint8_t *buf = malloc(tail);
	struct proto_point *p = (struct proto_point *)(buf + 4);

	memcpy(buf, &n, 4);
	for (uint32_t i = 0; i < n; i++)
		p[i] = (struct proto_point){rnd(W), rnd(H)};
	client_send(c, PROTO_SET_AA, 0, &aa, sizeof(aa), NULL, 0);
	client_send(c, PROTO_MOTION, 0, &m, sizeof(m), buf, tail);
	free(buf);
}

static void motion_256(struct client *c, uint32_t n)
{
	motion(c, n, 256);
}

/*
 * The same, through a stencil test and a mask (each draw costs its
 * target's two steps): 64 samples take seconds natively, and under
 * valgrind over what an answer may wait, so it gets 8 there.
 */
static uint32_t masked_samples(void)
{
	return wrapped() ? 8 : 64;
}

static void motion_masked(struct client *c, uint32_t n)
{
	struct proto_set_stencil st = {1, PROTO_DEPTH_ALWAYS, 1, 0xff, 0xff, 0,
				       PROTO_STENCIL_KEEP, PROTO_STENCIL_INCR, 0};
	struct proto_set_mask mk = {1, 1, PROTO_MASK_INTERSECT};

	client_send(c, PROTO_SET_STENCIL, 0, &st, sizeof(st), NULL, 0);
	client_send(c, PROTO_SET_MASK, 0, &mk, sizeof(mk), NULL, 0);
	motion(c, n, masked_samples());
}

static void huge_motions_are_refused_or_split(void)
{
	char what[64];

	attack("MOTION of 256 samples x 65,536 points", motion_256, 65536);
	attack("MOTION of 256 samples x 2,000 points", motion_256, 2000);
	snprintf(what, sizeof(what), "MOTION of %u samples x 500 points, stencilled and masked",
		 masked_samples());
	attack(what, motion_masked, 500);
}

/*
 * The client's layer made as large as leaves left bytes of its memory
 * (a side of 2048), from what STATS says it holds beside the layer.
 */
static void layer_leaving(struct client *c, uint64_t left, uint32_t *w, uint32_t *h)
{
	struct proto_event ev;
	struct proto_set_layer l = {0, 0, 2048, 16, 0, 1};
	uint64_t base;

	*w = *h = 0;
	client_send(c, PROTO_STATS, 0, &(struct proto_stats){1}, 4, NULL, 0);
	if (client_wait(c, PROTO_STATS_DATA, &ev, HARNESS_TIMEOUT_MS) != 1)
		return;
	base = ev.u.stats.total - ev.u.stats.pixels;
	l.h = (uint32_t)((ev.u.stats.limit - base - left) / (8 * 2048));
	*w = l.w, *h = l.h;
	client_send(c, PROTO_SET_LAYER, 0, &l, sizeof(l), NULL, 0);
}

/*
 * A 1-px checkerboard over all of a layer that leaves 1 MiB of the
 * client's memory (aliased white diagonals x + y even on transparent),
 * flooded 8-connected from a square of it: the region is every other pixel, each a run of its
 * own, far more runs than the memory left holds.
 */
static void checkerboard_flood(struct client *c, uint32_t n)
{
	struct proto_set_aa aa = {PROTO_AA_NONE, 0};
	struct proto_flood f = {0, 0, PROTO_FLOOD_SEED, 8, 0, 0};
	struct proto_line *l;
	uint32_t w, h, k = 0;

	layer_leaving(c, 1u << 20, &w, &h);
	l = malloc((w + h) / 2 * sizeof(*l) + sizeof(*l));
	/* no CLEAR: one of a layer this size holds the loop over 100 ms (tests/hostile/README.md) */
	client_send(c, PROTO_SET_AA, 0, &aa, sizeof(aa), NULL, 0);
	client_color(c, 0xffffffffu);
	for (uint32_t x = 0; x < w + h; x += 2)
		l[k++] = (struct proto_line){{(float)x + 0.5f, 0.5f},
					     {(float)x - (float)h + 0.5f, (float)h + 0.5f}};
	client_send(c, PROTO_SEGMENTS, 0, &(struct proto_segments){k}, 4, l, k * sizeof(*l));
	client_color(c, 0xff00ff00u);
	for (uint32_t i = 0; i < n; i++)
		client_send(c, PROTO_FLOOD, 0, &f, sizeof(f), NULL, 0);
	free(l);
}

static void floods_over_the_memory_limit_are_refused(void)
{
	attack("FLOOD of a checkerboard over the memory limit", checkerboard_flood, 1);
}

/*
 * n rounds of the stencil and mask requests on the full layer: set,
 * clear, a stencilled, masked full-layer rectangle writing both, and
 * FREE_BUFFERS, so that each round allocates them again.
 */
static void stencil_mask_spam(struct client *c, uint32_t n)
{
	struct proto_set_stencil st = {1, PROTO_DEPTH_LEQUAL, 3, 0xff, 0xff, 0,
				       PROTO_STENCIL_INVERT, PROTO_STENCIL_INCR_WRAP, 0};
	struct proto_set_mask mk = {1, 1, PROTO_MASK_UNION};
	struct proto_rect r = {-5, -5, W + 10, H + 10};
	struct proto_set_aa aa = {PROTO_AA_GRID4, 0};

	client_send(c, PROTO_SET_AA, 0, &aa, sizeof(aa), NULL, 0);
	client_color(c, 0x80406080u);
	for (uint32_t i = 0; i < n; i++) {
		client_send(c, PROTO_SET_STENCIL, 0, &st, sizeof(st), NULL, 0);
		client_send(c, PROTO_CLEAR_STENCIL, 0, &(struct proto_clear_stencil){i & 0xff}, 4,
			    NULL, 0);
		client_send(c, PROTO_SET_MASK, 0, &mk, sizeof(mk), NULL, 0);
		client_send(c, PROTO_CLEAR_MASK, 0, &(struct proto_clear_mask){i & 0x7f}, 4, NULL,
			    0);
		client_send(c, PROTO_RECT, 0, &r, sizeof(r), NULL, 0);
		client_send(c, PROTO_FREE_BUFFERS, 0,
			    &(struct proto_free_buffers){i % 2 ? PROTO_BUFFER_ALL : 0}, 4, NULL, 0);
	}
}

static void stencil_and_mask_spam_is_spread(void)
{
	attack("stencil and mask requests, 1,000 rounds", stencil_mask_spam, 1000);
}

/*
 * ACCUM on a layer that leaves 1 MiB of the client's memory: every one
 * refused (LIMIT) at once; then the layer back to the output's size and
 * n ACCUMs over all of it, each drawn at once and counted in the turn.
 */
static void accum_at_the_limit(struct client *c, uint32_t n)
{
	struct proto_set_layer full = {0, 0, 0, 0, 0, 1};
	uint32_t w, h;

	layer_leaving(c, 1u << 20, &w, &h);
	for (uint32_t i = 0; i < 200; i++)
		client_send(c, PROTO_ACCUM, 0, &(struct proto_accum){i % PROTO_ACCUM_OP_COUNT, 0.5f},
			    8, NULL, 0);
	client_send(c, PROTO_SET_LAYER, 0, &full, sizeof(full), NULL, 0);
	for (uint32_t i = 0; i < n; i++)
		client_send(c, PROTO_ACCUM, 0,
			    &(struct proto_accum){i % PROTO_ACCUM_OP_COUNT, 1.0f / (float)(i + 1)},
			    8, NULL, 0);
}

static void accum_at_the_memory_limit_is_refused(void)
{
	attack("ACCUM on a layer at the memory limit, then 2,000 on the output", accum_at_the_limit,
	       2000);
}

/*
 * Through a mask replaced, every fill call zeroes the mask over the whole
 * clip outside its box, a polygon of no point or one outside the layer
 * too. n POLYGONS of PROTO_MAX_CONTOURS such polygons (of no point and of
 * a triangle left of the layer, by turns) on a layer of 2048 x 2040, the
 * largest whose target scratch (4 bytes a pixel, grown in powers of two:
 * 16 MiB) fits in the client's memory beside the layer and its mask;
 * under valgrind one on the output's layer (about 1 s there; the eight on
 * the large layer would take a minute). Each of the eight zeroes 4,096
 * times 4 million bytes, 130-220 ms here, which the model once charged
 * nothing and drew at once: a new client's WELCOME took 280-480 ms, the
 * other client's slowest frame 170-345 ms (now 10-14 ms).
 */
static void cleared_mask_calls(struct client *c, uint32_t n)
{
	const uint32_t np = PROTO_MAX_CONTOURS;
	struct proto_set_mask mk = {0, 1, PROTO_MASK_REPLACE};
	struct proto_set_layer layer = {0, 0, 2048, 2040, 0, 1};
	struct proto_polygons pg = {np};
	size_t empty = np * sizeof(uint32_t), full = empty + 3 * np * sizeof(struct proto_point);
	uint32_t *counts = malloc(full);
	struct proto_point *p;

	if (!counts)
		return;
	p = (struct proto_point *)(counts + np);
	if (!wrapped())
		client_send(c, PROTO_SET_LAYER, 0, &layer, sizeof(layer), NULL, 0);
	for (uint32_t i = 0; i < 3 * np; i++)
		p[i] = (struct proto_point){-10 + (float)(i % 3 == 1), 10 + (float)(i % 3 == 2)};
	client_send(c, PROTO_SET_MASK, 0, &mk, sizeof(mk), NULL, 0);
	for (uint32_t i = 0; i < n; i++) {
		for (uint32_t k = 0; k < np; k++)
			counts[k] = i % 2 ? 3 : 0;
		client_send(c, PROTO_POLYGONS, 0, &pg, sizeof(pg), counts, i % 2 ? full : empty);
	}
	free(counts);
}

static void cleared_mask_calls_are_charged(void)
{
	attack("POLYGONS of 4,096 empty or outside polygons through a mask replaced",
	       cleared_mask_calls, wrapped() ? 1 : 8);
}

/*
 * Four MOTIONs of 64 instants of a 500-point polygon, drawn in bands (256
 * instants of 2,000 points are refused at once, see above).
 */
static void long_motions(struct client *c)
{
	for (int i = 0; i < 4; i++)
		motion(c, 500, 64);
}

static void sigterm_during_a_long_motion_ends_promptly(void)
{
	sigterm_during("long motions", long_motions);
}

static void layer_offset_int32_min_refused(void)
{
	struct client *c = client_open(&d);
	struct proto_set_layer l[2] = {{INT32_MIN, 0, 16, 16, 0, 1}, {0, INT32_MIN, 16, 16, 0, 1}};
	struct proto_event ev;

	for (int i = 0; c && i < 2; i++) {
		uint32_t req = client_send(c, PROTO_SET_LAYER, 0, &l[i], sizeof(l[i]), NULL, 0);

		if (error_before_sync(c, &ev) != 1) {
			CHECK(0, "offset %d: accepted", i);
			continue;
		}
		CHECK(ev.u.error.e.request == req && ev.u.error.e.code == PROTO_ERR_BAD_VALUE,
		      "offset %d: request %u code %s", i, ev.u.error.e.request,
		      proto_error_name(ev.u.error.e.code));
	}
	CHECK(c && client_sync(c) == 0, "the connection stays usable");
	client_close(c);
}

/*
 * What the cost model lets through is still stopped once its bands have
 * taken --max-draw-ms of CPU: LIMIT, the rows drawn so far kept, the
 * connection usable.
 */
static void draw_past_its_cpu_time_is_stopped(void)
{
	const char *const extra[] = {"--max-draw-ms", "100", NULL};
	struct proto_event ev;
	struct daemon d2;
	struct client *c;
	int ret;

	if (daemon_start(&d2, "800x480", extra) < 0) {
		CHECK(0, "daemon_start with --max-draw-ms 100");
		return;
	}
	c = client_open(&d2);
	CHECK(c != NULL, "client");
	if (c) {
		send_polygon(c, 65536, random_point, 1);
		ret = error_before_sync(c, &ev);
		CHECK(ret == 1 && ev.u.error.e.code == PROTO_ERR_LIMIT &&
			      memmem(ev.u.error.text, ev.u.error.e.len, "part way", 8) != NULL,
		      "a 65,536-point polygon drawn in bands for over 100 ms of CPU: %s",
		      ret == 1 ? proto_error_name(ev.u.error.e.code) : "no ERROR");
		CHECK(client_sync(c) == 0, "the connection stays usable");
		client_close(c);
	}
	CHECK(daemon_stop(&d2) == 0, "the daemon exits cleanly");
}

int main(void)
{
	const char *const extra[] = {NULL};

	signal(SIGPIPE, SIG_IGN);
	if (daemon_start(&d, "800x480", extra) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	idle_rss_kb = proc_rss_kb(d.pid);
	RUN(layer_offset_int32_min_refused);
	RUN(wide_round_strokes_4096_segments);
	RUN(wide_round_strokes_32768_segments);
	RUN(long_round_strokes_keep_others_prompt);
	RUN(wide_polyline_memory_is_bounded);
	RUN(flat_polygons_are_refused);
	RUN(sigterm_during_a_long_draw_ends_promptly);
	RUN(draw_past_its_cpu_time_is_stopped);
	RUN(huge_motions_are_refused_or_split);
	RUN(floods_over_the_memory_limit_are_refused);
	RUN(stencil_and_mask_spam_is_spread);
	RUN(accum_at_the_memory_limit_is_refused);
	RUN(cleared_mask_calls_are_charged);
	RUN(sigterm_during_a_long_motion_ends_promptly);
	CHECK(daemon_stop(&d) == 0, "daemon exits cleanly");
	return check_done();
}
