/* SPDX-License-Identifier: MIT */
/*
 * Requests (daemon/request.h) carried out through their environment on a
 * client with a small output, the events read back off a socketpair:
 * HELLO comes first and once, state requests set the drawing style, a
 * draw damages its box grown by the stroke's reach, PRESENT publishes a
 * frame to the compositor, SYNC is answered and SNAPSHOT copies the frame.
 * WELCOME offers meshes, tessellation, textures and blending; SET_BLEND
 * and SET_TEXTURE are drawing state; the depth state and fill method
 * are drawing state; a MESH without depth holds no depth buffer and one
 * with depth allocates it (counted in the layer's memory) and draws within
 * the memory left after it; exactly the drawing opcodes draw; CLEAR_DEPTH
 * sets the clip's values, FREE_BUFFERS drops the buffer; TESSELLATE is
 * answered by TRIANGLES covering the polygon's area. Draws at once are
 * charged to the turn from the end of the one before, and give back the
 * rasterizer's scratch only when they grew it (texts too). A TEXT's cost
 * up front counts the mask its target zeroes.
 */
#include <float.h>
#include <math.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "clock.h"
#include "daemon_peer.h"
#include "log.h"
#include "request.h"
#include "session.h"
#define RNG_SEED 0x1616a5a5c3c3e7e7ull
#include "../rng.h"
#ifdef HAVE_TEXT
#include "text.h"
#endif
#include "../check.h"

#define W 32
#define H 24

/* What the rig's daemon says of itself in SERVER_INFO_DATA. */
#define RIG_VERSION "9.8.7-rig"
#define RIG_BACKEND "mem:32x24:xrgb8888"
#define RIG_BACKENDS "mem fake"

/* Points of the star whose exact fill takes more scratch than request.c keeps (4 MiB). */
#define STAR_POINTS 60000u
#define SCRATCH_KEPT (4u << 20)

struct rig {
	struct backend_desc desc;
	struct compositor comp;
	uint32_t next_seq;
	struct request_env env;
	struct client *c;
	int peer;
	uint8_t msg[PROTO_MAX_MESSAGE] __attribute__((aligned(4)));
	uint8_t ev_buf[8192] __attribute__((aligned(4)));
};

static struct rig rig;

static int rig_open(void)
{
	int sv[2];

	memset(&rig, 0, sizeof(rig));
	rig.desc = (struct backend_desc){W, H, PROTO_FORMAT_XRGB8888};
	rig.env = (struct request_env){raster_ctx_create(), &rig.comp, &rig.desc,
				       &rig.next_seq,	    3,	       UINT64_MAX, NULL, NULL,
				       RIG_VERSION,	    RIG_BACKEND, RIG_BACKENDS, NULL};
	if (!rig.env.raster || compositor_init(&rig.comp, W, H) < 0)
		return -1;
	compositor_damage_done(&rig.comp); /* the first, black frame is not these tests' */
	if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK, 0, sv) < 0)
		return -1;
	rig.peer = sv[1];
	rig.c = session_create(sv[0]);
	return rig.c ? 0 : -1;
}

static void rig_close(void)
{
	session_destroy(rig.c);
	close(rig.peer);
	compositor_finish(&rig.comp);
	raster_ctx_destroy(rig.env.raster);
#ifdef HAVE_TEXT
	text_engine_destroy(rig.env.text);
#endif
}

/*
 * Carry out one request as the client's batch would: its dispatch result
 * (false: a band of it drawn, the rest to come), or with whole all of it,
 * dispatched again until done as the loop's later turns do.
 */
static bool request_bands(uint16_t opcode, uint16_t flags, const void *payload, size_t len,
			  bool whole)
{
	size_t n = proto_encode(rig.msg, sizeof(rig.msg), opcode, flags, payload, len, NULL, 0);
	struct proto_request req;
	const char *why;
	bool done;

	if (!n || proto_decode_request(rig.msg, n, &req, &why) != PROTO_ERR_NONE) {
		CHECK(0, "request %s not encoded: %s", proto_opcode_name(opcode), why);
		return false;
	}
	rig.c->requests++;
	do
		done = request_dispatch(&rig.env, rig.c, &req);
	while (whole && !done);
	return done;
}

static bool request(uint16_t opcode, uint16_t flags, const void *payload, size_t len)
{
	return request_bands(opcode, flags, payload, len, false);
}

/* The next event the client was sent, or opcode 0. */
static struct proto_event next_event(void)
{
	struct proto_event ev = {0};

	conn_flush(rig.c->conn);
	if (!peer_event(rig.peer, rig.ev_buf, sizeof(rig.ev_buf), &ev))
		ev.opcode = 0;
	return ev;
}

static void hello(void)
{
	struct proto_hello h = {PROTO_VERSION};

	request(PROTO_HELLO, 0, &h, sizeof(h));
	CHECK(next_event().opcode == PROTO_WELCOME, "no WELCOME");
}

static bool is_rect(struct raster_rect r, int32_t x0, int32_t y0, int32_t x1, int32_t y1)
{
	return r.x0 == x0 && r.y0 == y0 && r.x1 == x1 && r.y1 == y1;
}

static void hello_comes_first_and_once(void)
{
	struct proto_set_color color = {0xff00ff00};
	struct proto_hello h = {PROTO_VERSION};
	struct proto_event ev;

	CHECK(rig_open() == 0, "setup");
	request(PROTO_SET_COLOR, 0, &color, sizeof(color));
	ev = next_event();
	CHECK(ev.opcode == PROTO_ERROR && ev.u.error.e.request == 1 &&
		      ev.u.error.e.code == PROTO_ERR_STATE,
	      "a request before HELLO not refused with STATE");
	CHECK(rig.c->style.color != 0xff00ff00, "a request before HELLO set the colour");
	request(PROTO_HELLO, 0, &h, sizeof(h));
	ev = next_event();
	CHECK(ev.opcode == PROTO_WELCOME && ev.u.welcome.width == W && ev.u.welcome.height == H &&
		      ev.u.welcome.max_clients == 3 &&
		      ev.u.welcome.max_client_memory == CONN_MAX_MEMORY,
	      "WELCOME does not describe the environment's output");
	CHECK(rig.c->hello_done && rig.next_seq == 1 && rig.c->layer.draw.width == W,
	      "HELLO made no layer of the output's size, or did not take a stacking number");
	request(PROTO_HELLO, 0, &h, sizeof(h));
	ev = next_event();
	CHECK(ev.opcode == PROTO_ERROR && ev.u.error.e.request == 3 &&
		      ev.u.error.e.code == PROTO_ERR_STATE,
	      "a second HELLO not refused");
	rig_close();
}

static void state_requests_set_the_style(void)
{
	struct proto_set_color color = {0x80102030};
	struct proto_set_stroke stroke = {3, PROTO_CAP_ROUND, PROTO_JOIN_BEVEL, 2};
	struct proto_set_aa aa = {PROTO_AA_GRID4, 9};
	struct proto_set_fill_rule rule = {PROTO_FILL_EVEN_ODD};
	struct proto_set_blend blend = {PROTO_BLEND_DST_OUT};
	struct proto_set_texture tex = {77, PROTO_FILTER_TRILINEAR, PROTO_WRAP_MIRROR,
					PROTO_WRAP_REPEAT};
	const struct raster_sampler *smp;
	const struct raster_style *st;

	CHECK(rig_open() == 0, "setup");
	smp = &rig.c->binding.sampler;
	hello();
	request(PROTO_SET_BLEND, 0, &blend, sizeof(blend));
	request(PROTO_SET_TEXTURE, 0, &tex, sizeof(tex));
	CHECK(rig.c->style.blend == RASTER_BLEND_DST_OUT, "blend %d", rig.c->style.blend);
	CHECK(rig.c->binding.id == 77 && smp->filter == RASTER_FILTER_TRILINEAR &&
		      smp->wrap_u == RASTER_WRAP_MIRROR && smp->wrap_v == RASTER_WRAP_REPEAT,
	      "texture binding not set");
	request(PROTO_SET_COLOR, 0, &color, sizeof(color));
	request(PROTO_SET_STROKE, 0, &stroke, sizeof(stroke));
	request(PROTO_SET_AA, 0, &aa, sizeof(aa));
	request(PROTO_SET_FILL_RULE, 0, &rule, sizeof(rule));
	st = &rig.c->style;
	CHECK(st->color == 0x80102030, "colour %08x", st->color);
	CHECK(st->line_width == 3 && st->cap == RASTER_CAP_ROUND && st->join == RASTER_JOIN_BEVEL &&
		      st->miter_limit == 2,
	      "stroke not set");
	CHECK(st->aa == RASTER_AA_GRID4 && st->seed == 9, "antialiasing not set");
	CHECK(st->rule == RASTER_FILL_EVEN_ODD, "fill rule not set");
	CHECK(rig.c->conn->out_len == 0, "a state request was answered");
	rig_close();
}

static void a_draw_damages_its_box(void)
{
	struct proto_rect rect = {4, 5, 6, 3};
	struct proto_line line = {{2, 20}, {8, 20}};
	const struct damage *d;

	CHECK(rig_open() == 0, "setup");
	d = &rig.c->layer.pending;
	hello();
	request(PROTO_RECT, 0, &rect, sizeof(rect));
	/* the box grown by a pixel of antialiasing, outward to whole pixels */
	CHECK(d->n == 1 && is_rect(d->r[0], 3, 4, 11, 9),
	      "RECT damaged %zu rects, first %d,%d-%d,%d", d->n, d->r[0].x0, d->r[0].y0, d->r[0].x1,
	      d->r[0].y1);
	CHECK(rig.c->layer.draw.pixels[6 * W + 6] != 0, "RECT drew nothing");
	damage_clear(&rig.c->layer.pending);
	request(PROTO_LINE, 0, &line, sizeof(line));
	/* a hairline with the default miter limit 4 reaches 1/2 * 4 + 1 px past its points */
	CHECK(d->n == 1 && is_rect(d->r[0], 0, 17, 11, 23), "LINE damaged %d,%d-%d,%d", d->r[0].x0,
	      d->r[0].y0, d->r[0].x1, d->r[0].y1);
	rig_close();
}

/*
 * A POLYGON of int16 points damages the rectangle of the same polygon sent
 * as float32: random polygons of 3 to 6 points inside the layer, across
 * its edges and wholly past them (no damage then), one point, and the
 * extremes -32768 and 32767.
 */
static void an_int16_polygon_damages_as_floats(void)
{
	int bad = 0, damaged = 0;

	CHECK(rig_open() == 0, "setup");
	hello();
	for (int k = 0; k < 400; k++) {
		struct {
			uint32_t ncontours, count;
			float p[12];
		} f = {1, (uint32_t)rnd_int(1, 6), {0}};
		struct {
			uint32_t ncontours, count;
			struct proto_point16 p[6];
		} q = {1, f.count, {{0}}};
		struct damage want;
		const struct damage *d = &rig.c->layer.pending;
		int lo = k % 4 == 3 ? W + 2 : -20, hi = k % 4 == 3 ? 3 * W : W + 20;

		for (uint32_t i = 0; i < f.count; i++) {
			int x = rnd_int(lo, hi), y = rnd_int(lo, hi);

			if (k % 8 == 5 && i == 0)
				x = rnd_int(0, 1) ? INT16_MIN : INT16_MAX;
			q.p[i] = (struct proto_point16){(int16_t)x, (int16_t)y};
			f.p[2 * i] = (float)x;
			f.p[2 * i + 1] = (float)y;
		}
		damage_clear(&rig.c->layer.pending);
		request(PROTO_POLYGON, 0, &f, sizeof(f.ncontours) + sizeof(f.count) + 8 * f.count);
		want = *d;
		damage_clear(&rig.c->layer.pending);
		request(PROTO_POLYGON, PROTO_I16, &q, sizeof(q.ncontours) + sizeof(q.count) + 4 * q.count);
		damaged += want.n > 0;
		bad += d->n != want.n || (d->n && !is_rect(d->r[0], want.r[0].x0, want.r[0].y0,
							    want.r[0].x1, want.r[0].y1));
	}
	CHECK(next_event().opcode == 0, "a POLYGON was refused");
	CHECK(!bad, "%d of 400 int16 POLYGONs damaged other than as floats", bad);
	CHECK(damaged > 200 && damaged < 400, "%d of 400 POLYGONs damaged", damaged);
	rig_close();
}

/*
 * The draws at once of a turn are charged by the coarse clock, one read
 * each: a turn's work is the wall time since its first draw began (a tick
 * short at most, never more than the wall time around the draws), on top
 * of the work charged before it; work charged on its own between draws
 * is not charged again by the next draw.
 */
static void draws_at_once_are_charged_their_turn(void)
{
	struct proto_rect rect = {1, 1, 30, 20};
	struct timespec res;
	uint64_t a, b, c, t1, tick, before;

	clock_getres(CLOCK_MONOTONIC_COARSE, &res);
	tick = (uint64_t)res.tv_sec * 1000000000u + (uint64_t)res.tv_nsec;
	before = 3 * tick;
	CHECK(rig_open() == 0, "setup");
	hello();
	rig.c->turn_work = before;
	rig.c->turn_start = 0;
	a = clock_now_ns();
	request(PROTO_RECT, 0, &rect, sizeof(rect));
	b = clock_now_ns();
	do {
		c = clock_now_ns();
		request(PROTO_RECT, 0, &rect, sizeof(rect));
	} while (c - b < 3 * tick);
	t1 = clock_now_ns();
	CHECK(rig.c->turn_work + tick > before + (c - b),
	      "charged %llu ns of draws over %llu ns after %llu ns before",
	      (unsigned long long)rig.c->turn_work, (unsigned long long)(c - b),
	      (unsigned long long)before);
	CHECK(rig.c->turn_work <= before + (t1 - a) + tick,
	      "charged %llu ns of a turn of %llu ns after %llu ns before",
	      (unsigned long long)rig.c->turn_work, (unsigned long long)(t1 - a),
	      (unsigned long long)before);
	rig.c->turn_work += before; /* as texture work charged on its own does */
	a = rig.c->turn_work;
	b = clock_now_ns();
	request(PROTO_RECT, 0, &rect, sizeof(rect));
	CHECK(rig.c->turn_work - a <= clock_now_ns() - b + tick,
	      "a draw after other work charged it again");
	rig.c->turn_start = 0; /* as a band leaves it */
	a = rig.c->turn_work;
	b = clock_now_ns();
	request(PROTO_RECT, 0, &rect, sizeof(rect));
	CHECK(rig.c->turn_work - a <= clock_now_ns() - b + tick,
	      "a draw after a band charged from before it");
	rig_close();
}

static void present_publishes_a_frame(void)
{
	struct proto_rect rect = {1, 1, 4, 4};

	CHECK(rig_open() == 0, "setup");
	hello();
	request(PROTO_RECT, 0, &rect, sizeof(rect));
	CHECK(!frame_is_queued(&rig.c->frames) && damage_empty(&rig.comp.damage),
	      "a draw published something");
	request(PROTO_PRESENT, 0, NULL, 0);
	CHECK(frame_is_queued(&rig.c->frames) && rig.c->frames.queued == 1,
	      "PRESENT queued no frame 1");
	CHECK(!damage_empty(&rig.comp.damage) && rig.comp.damage.r[0].x0 == 0 &&
		      rig.comp.damage.r[0].x1 == 6,
	      "PRESENT did not hand the drawn box to the compositor");
	rig_close();
}

static void sync_is_answered(void)
{
	struct proto_sync sync = {42};
	struct proto_event ev;

	CHECK(rig_open() == 0, "setup");
	hello();
	CHECK(request(PROTO_SYNC, 0, &sync, sizeof(sync)), "SYNC not done at once");
	ev = next_event();
	CHECK(ev.opcode == PROTO_SYNC_DONE && ev.u.sync_done.token == 42, "no SYNC_DONE 42");
	rig_close();
}

static void snapshot_copies_the_composed_frame(void)
{
	struct proto_snapshot q = {W - 2, 1, 10, 2};

	CHECK(rig_open() == 0, "setup");
	hello();
	rig.comp.shadow[1 * W + W - 1] = 0x00123456;
	request(PROTO_SNAPSHOT, 0, &q, sizeof(q));
	CHECK(snapshot_active(&rig.c->snapshot) && is_rect(rig.c->snapshot.rect, W - 2, 1, W, 3),
	      "SNAPSHOT not clipped to the output");
	CHECK(rig.c->snapshot.pixels[1] == 0x00123456, "the copy is not the frame's");
	rig_close();
}

static void welcome_offers_meshes_tessellation_textures_and_blending(void)
{
	struct proto_hello h = {PROTO_VERSION};
	struct proto_event ev;

	CHECK(rig_open() == 0, "setup");
	request(PROTO_HELLO, 0, &h, sizeof(h));
	ev = next_event();
	CHECK(ev.opcode == PROTO_WELCOME && (ev.u.welcome.caps & PROTO_CAPS_MESH) &&
		      (ev.u.welcome.caps & PROTO_CAPS_TESSELLATE) &&
		      (ev.u.welcome.caps & PROTO_CAPS_TEXTURE) && (ev.u.welcome.caps & PROTO_CAPS_BLEND),
	      "WELCOME caps %#x", ev.u.welcome.caps);
	rig_close();
}

/* len bytes at text are s, all of it. */
static bool text_is(const char *text, uint32_t len, const char *s)
{
	return len == strlen(s) && !memcmp(text, s, len);
}

/*
 * SERVER_INFO is offered in WELCOME and answered with the environment's
 * version, backend spec and backend names under the request's token; a
 * spec longer than PROTO_MAX_INFO_TEXT is cut to it, and a missing text
 * is empty.
 */
static void server_info_names_the_daemon(void)
{
	static char spec[3 * PROTO_MAX_INFO_TEXT];
	struct proto_hello h = {PROTO_VERSION};
	struct proto_server_info q = {77};
	struct proto_event ev;

	CHECK(rig_open() == 0, "setup");
	request(PROTO_HELLO, 0, &h, sizeof(h));
	ev = next_event();
	CHECK(ev.opcode == PROTO_WELCOME && (ev.u.welcome.caps & PROTO_CAPS_SERVER_INFO),
	      "WELCOME does not offer SERVER_INFO: caps %#x", ev.u.welcome.caps);
	CHECK(request(PROTO_SERVER_INFO, 0, &q, sizeof(q)), "SERVER_INFO not done at once");
	ev = next_event();
	CHECK(ev.opcode == PROTO_SERVER_INFO_DATA && ev.u.server_info.d.token == 77,
	      "no SERVER_INFO_DATA 77: %s", proto_opcode_name(ev.opcode));
	CHECK(text_is(ev.u.server_info.version, ev.u.server_info.d.version_len, RIG_VERSION) &&
		      text_is(ev.u.server_info.backend, ev.u.server_info.d.backend_len,
			      RIG_BACKEND) &&
		      text_is(ev.u.server_info.backends, ev.u.server_info.d.backends_len,
			      RIG_BACKENDS),
	      "SERVER_INFO_DATA texts are not the environment's");

	memset(spec, 'x', sizeof(spec) - 1);
	rig.env.backend = spec;
	rig.env.version = NULL;
	request(PROTO_SERVER_INFO, 0, &q, sizeof(q));
	ev = next_event();
	CHECK(ev.opcode == PROTO_SERVER_INFO_DATA &&
		      ev.u.server_info.d.backend_len == PROTO_MAX_INFO_TEXT &&
		      !memcmp(ev.u.server_info.backend, spec, PROTO_MAX_INFO_TEXT) &&
		      ev.u.server_info.d.version_len == 0,
	      "a long spec is not cut to %u bytes, or a missing version not empty",
	      PROTO_MAX_INFO_TEXT);
	rig_close();
}

static void depth_and_fill_method_are_drawing_state(void)
{
	struct proto_set_depth depth = {1, PROTO_DEPTH_GREATER, 0};
	struct proto_set_fill_method method = {PROTO_METHOD_TESSELLATE};

	CHECK(rig_open() == 0, "setup");
	hello();
	CHECK(!rig.c->depth.enabled && rig.c->depth.test.func == RASTER_DEPTH_LESS &&
		      rig.c->depth.test.write && rig.c->style.method == RASTER_METHOD_SCANLINE,
	      "the default state is not depth off, LESS, writing, scanline");
	request(PROTO_SET_DEPTH, 0, &depth, sizeof(depth));
	request(PROTO_SET_FILL_METHOD, 0, &method, sizeof(method));
	CHECK(rig.c->depth.enabled && rig.c->depth.test.func == RASTER_DEPTH_GREATER &&
		      !rig.c->depth.test.write,
	      "SET_DEPTH not taken");
	CHECK(rig.c->style.method == RASTER_METHOD_TESSELLATE, "SET_FILL_METHOD not taken");
	CHECK(buffers_bytes(&rig.c->layer.buffers) == 0, "enabling depth allocated a buffer");
	CHECK(rig.c->conn->out_len == 0, "a state request was answered");
	rig_close();
}

/* A MESH of one triangle of the default colour, x and y only. */
static void mesh_request(void)
{
	struct {
		struct proto_mesh m;
		float v[6];
	} mesh = {{3, 0, 0, PROTO_TOPO_LIST, 0}, {4, 4, 20, 5, 6, 15}};

	request(PROTO_MESH, 0, &mesh, sizeof(mesh));
}

static void meshes_hold_a_depth_buffer_only_with_depth(void)
{
	struct proto_set_depth depth = {1, PROTO_DEPTH_LESS, 1};
	const struct damage *d;

	CHECK(rig_open() == 0, "setup");
	hello();
	d = &rig.c->layer.pending;
	mesh_request();
	CHECK(rig.c->conn->out_len == 0, "MESH answered");
	CHECK(rig.c->layer.draw.pixels[8 * W + 8] != 0, "MESH drew nothing");
	CHECK(d->n == 1 && is_rect(d->r[0], 3, 3, 21, 16), "MESH damaged %d,%d-%d,%d", d->r[0].x0,
	      d->r[0].y0, d->r[0].x1, d->r[0].y1);
	CHECK(buffers_bytes(&rig.c->layer.buffers) == 0 &&
		      layer_memory(&rig.c->layer, W, H) == layer_bytes(W, H),
	      "a MESH without depth holds %llu bytes of buffers",
	      (unsigned long long)buffers_bytes(&rig.c->layer.buffers));
	request(PROTO_SET_DEPTH, 0, &depth, sizeof(depth));
	mesh_request();
	CHECK(rig.c->layer.buffers.depth.z && rig.c->layer.buffers.depth.width == W &&
		      layer_memory(&rig.c->layer, W, H) == layer_bytes(W, H) + 4 * W * H,
	      "a MESH with depth did not allocate a counted depth buffer of the layer's size");
	CHECK(rig.c->layer.buffers.depth.z[8 * W + 8] == 0,
	      "the triangle's z 0 was not written where it was drawn");
	rig_close();
}

/*
 * A draw is given what the client may use once the buffers it uses are
 * made: a MESH with depth that allocates the depth buffer draws within
 * the memory left after it, one without within all that was left.
 */
static void a_draw_is_given_the_memory_left_after_its_buffers(void)
{
	struct proto_set_depth depth = {1, PROTO_DEPTH_LESS, 1};
	size_t before;

	CHECK(rig_open() == 0, "setup");
	hello();
	before = request_memory_left(rig.c);
	mesh_request();
	CHECK(rig.c->draw_left == before && request_memory_left(rig.c) == before,
	      "a MESH without depth given %zu bytes of %zu", rig.c->draw_left, before);
	request(PROTO_SET_DEPTH, 0, &depth, sizeof(depth));
	mesh_request();
	CHECK(request_memory_left(rig.c) == before - 4 * W * H &&
		      rig.c->draw_left == request_memory_left(rig.c),
	      "a MESH that made the depth buffer given %zu bytes, %zu left after it of %zu",
	      rig.c->draw_left, request_memory_left(rig.c), before);
	mesh_request();
	CHECK(rig.c->draw_left == before - 4 * W * H, "a MESH with the depth buffer given %zu bytes",
	      rig.c->draw_left);
	rig_close();
}

/* The opcodes that draw, as the protocol lists them (request.h); no other number does. */
static void exactly_the_drawing_opcodes_draw(void)
{
	static const uint16_t draws[] = {PROTO_LINE,	 PROTO_POLYLINE, PROTO_POLYGON, PROTO_RECT,
					 PROTO_SEGMENTS, PROTO_POLYGONS, PROTO_MESH,	PROTO_IMAGE,
					 PROTO_MOTION,	 PROTO_FLOOD,	 PROTO_TEXT};
	unsigned wrong = 0;

	for (uint32_t op = 0; op <= UINT16_MAX; op++) {
		bool listed = false;

		for (size_t i = 0; i < sizeof(draws) / sizeof(draws[0]); i++)
			listed |= draws[i] == op;
		if (request_draws((uint16_t)op) != listed && !wrong++)
			CHECK(0, "opcode %u (%s) draws: %d", op, proto_opcode_name((uint16_t)op),
			      request_draws((uint16_t)op));
	}
	CHECK(wrong == 0, "%u opcodes wrong", wrong);
}

/* 80,000 triangles over the whole of an 800 x 480 layer: refused by the cost model. */
static void a_refused_mesh_leaves_no_depth_buffer(void)
{
	static struct {
		struct proto_mesh m;
		float v[6];
		uint16_t idx[240000];
	} big = {{3, 240000, 0, PROTO_TOPO_LIST, 2}, {-1000, -1000, 3000, -1000, -1000, 3000}, {0}};
	struct proto_set_layer layer = {0, 0, 800, 480, 0, 1};
	struct proto_set_depth depth = {1, PROTO_DEPTH_LESS, 1};
	struct proto_event ev;

	for (uint32_t i = 0; i < 240000; i++)
		big.idx[i] = (uint16_t)(i % 3);
	CHECK(rig_open() == 0, "setup");
	hello();
	request(PROTO_SET_LAYER, 0, &layer, sizeof(layer));
	request(PROTO_SET_DEPTH, 0, &depth, sizeof(depth));
	request(PROTO_MESH, 0, &big, sizeof(big));
	ev = next_event();
	CHECK(ev.opcode == PROTO_ERROR && ev.u.error.e.code == PROTO_ERR_LIMIT &&
		      ev.u.error.e.len > 5 && memcmp(ev.u.error.text, "mesh:", 5) == 0,
	      "80,000 full-layer triangles not refused with a LIMIT naming the mesh");
	CHECK(!rig.c->layer.buffers.depth.z && buffers_bytes(&rig.c->layer.buffers) == 0,
	      "the refused mesh left its depth buffer");
	rig_close();
}

static void clear_depth_sets_the_clip_and_free_buffers_drops_it(void)
{
	struct proto_set_clip clip = {2, 3, 5, 4};
	struct proto_clear_depth z = {0.25f};
	struct proto_free_buffers all = {PROTO_BUFFER_ALL};
	int wrong = 0;

	CHECK(rig_open() == 0, "setup");
	hello();
	request(PROTO_SET_CLIP, 0, &clip, sizeof(clip));
	request(PROTO_CLEAR_DEPTH, 0, &z, sizeof(z));
	CHECK(rig.c->conn->out_len == 0, "CLEAR_DEPTH answered");
	for (int y = 0; rig.c->layer.buffers.depth.z && y < H; y++) {
		for (int x = 0; x < W; x++) {
			bool in = x >= 2 && x < 7 && y >= 3 && y < 7;
			float v = rig.c->layer.buffers.depth.z[y * W + x];

			wrong += in ? v != 0.25f : v != FLT_MAX;
		}
	}
	CHECK(rig.c->layer.buffers.depth.z && wrong == 0,
	      "CLEAR_DEPTH: %d values not 0.25 in the clip and FLT_MAX outside", wrong);
	request(PROTO_FREE_BUFFERS, 0, &all, sizeof(all));
	CHECK(!rig.c->layer.buffers.depth.z && buffers_bytes(&rig.c->layer.buffers) == 0,
	      "FREE_BUFFERS kept the depth buffer");
	rig_close();
}

static void tessellate_answers_triangles_of_the_polygon(void)
{
	struct {
		uint32_t ncontours, count;
		float p[8];
	} square = {1, 4, {2, 2, 12, 2, 12, 12, 2, 12}};
	struct proto_event ev;
	double area = 0;

	CHECK(rig_open() == 0, "setup");
	hello();
	request(PROTO_TESSELLATE, 0, &square, sizeof(square));
	ev = next_event();
	CHECK(ev.opcode == PROTO_TRIANGLES && ev.u.triangles.t.request == rig.c->requests &&
		      ev.u.triangles.t.count == ev.u.triangles.t.total &&
		      ev.u.triangles.t.count >= 2 && (ev.flags & PROTO_TRIANGLES_LAST),
	      "TESSELLATE of a square not answered by one last TRIANGLES event");
	for (uint32_t i = 0; ev.opcode == PROTO_TRIANGLES && i < ev.u.triangles.t.count; i++) {
		double v[6];

		memcpy(v, ev.u.triangles.coords + 48 * (size_t)i, sizeof(v));
		area += ((v[2] - v[0]) * (v[5] - v[1]) - (v[4] - v[0]) * (v[3] - v[1])) / 2;
	}
	CHECK(fabs(area - 100) < 1e-9, "the triangles cover %.9f px², not the square's 100", area);
	CHECK(damage_empty(&rig.c->layer.pending), "TESSELLATE damaged the layer");
	rig_close();
}

/* A simple star of STAR_POINTS points about (cx, cy), radii alternating r0 and r1. */
static void star(struct raster_point *p, double cx, double cy, double r0, double r1)
{
	for (uint32_t i = 0; i < STAR_POINTS; i++) {
		double a = 2 * M_PI * i / STAR_POINTS, r = i % 2 ? r0 : r1;

		p[i] = (struct raster_point){cx + r * cos(a), cy + r * sin(a)};
	}
}

/*
 * The context's scratch grown past what is kept, as another client's long
 * draw leaves it between its bands: the star filled exactly on a surface
 * of the test's own. Its bytes.
 */
static size_t grow_scratch(void)
{
	static uint32_t px[64 * 64];
	static struct raster_point p[STAR_POINTS];
	struct raster_surface s = {px, 64, 64, 64, {0, 0, 64, 64}, NULL};
	struct raster_style st = raster_style_default();
	uint32_t n = STAR_POINTS;

	st.aa = RASTER_AA_EXACT;
	star(p, 32, 32, 20, 30);
	CHECK(raster_fill_polygon(rig.env.raster, &s, p, &n, 1, &st) == 0, "the star not filled");
	return raster_ctx_bytes(rig.env.raster);
}

/*
 * A draw done at once gives back scratch over what is kept only when it
 * grew it: the rest is another's, a long draw's between its bands, which
 * would take it afresh at every band.
 */
static void draws_at_once_give_back_only_the_scratch_they_grew(void)
{
	static struct {
		uint32_t ncontours, count;
		float p[2 * STAR_POINTS];
	} poly = {1, STAR_POINTS, {0}};
	static struct raster_point q[STAR_POINTS];
	struct proto_set_aa aa = {PROTO_AA_EXACT, 0};
	struct proto_rect rect = {4, 5, 6, 3};
	size_t big;

	CHECK(rig_open() == 0, "setup");
	hello();
	big = grow_scratch();
	CHECK(big > SCRATCH_KEPT, "the star took %zu bytes of scratch", big);
	request(PROTO_RECT, 0, &rect, sizeof(rect));
	CHECK(raster_ctx_bytes(rig.env.raster) >= big,
	      "a RECT gave back scratch it did not grow: %zu of %zu bytes left",
	      raster_ctx_bytes(rig.env.raster), big);
	raster_ctx_trim(rig.env.raster, 0);
	star(q, 16, 12, 6, 10);
	for (uint32_t i = 0; i < STAR_POINTS; i++) {
		poly.p[2 * i] = (float)q[i].x;
		poly.p[2 * i + 1] = (float)q[i].y;
	}
	request(PROTO_SET_AA, 0, &aa, sizeof(aa));
	request_bands(PROTO_POLYGON, 0, &poly, sizeof(poly), true);
	CHECK(next_event().opcode == 0, "the POLYGON was refused");
	CHECK(rig.c->layer.draw.pixels[12 * W + 16] != 0, "the POLYGON drew nothing");
	CHECK(raster_ctx_bytes(rig.env.raster) <= SCRATCH_KEPT,
	      "a POLYGON that grew the scratch kept %zu bytes", raster_ctx_bytes(rig.env.raster));
	rig_close();
}

#ifdef HAVE_TEXT
/* A TEXT drawn at once keeps another's scratch as other draws do. */
static void a_text_at_once_gives_back_only_the_scratch_it_grew(void)
{
	static const char pattern[] = "DejaVu Sans";
	struct {
		struct proto_font_open o;
		char name[sizeof(pattern) - 1];
	} font = {{1, PROTO_FONT_PATTERN, 0, sizeof(pattern) - 1}, {0}};
	struct proto_text t = {.font = 1, .size = 14, .x = 2, .y = 16, .m = {1, 0, 0, 1}, .len = 2};
	uint8_t text[sizeof(t) + 4] = {0}; /* the UTF-8 padded to 4 */
	uint32_t ink = 0;
	size_t big;

	memcpy(font.name, pattern, sizeof(font.name));
	memcpy(text, &t, sizeof(t));
	memcpy(text + sizeof(t), "Hi", 2);
	CHECK(rig_open() == 0, "setup");
	rig.env.text = text_engine_create(TEXT_CACHE_DEFAULT);
	CHECK(rig.env.text != NULL, "no text engine");
	hello();
	request(PROTO_FONT_OPEN, 0, &font, sizeof(font));
	CHECK(next_event().opcode == 0, "FONT_OPEN of \"%s\" refused", pattern);
	/* once first, so that its glyphs are cached and the second is drawn in one slice */
	request_bands(PROTO_TEXT, 0, text, sizeof(text), true);
	CHECK(next_event().opcode == 0, "the first TEXT was refused");
	big = grow_scratch();
	rig.c->turn_work = 0; /* a loop turn's start: the budget whole */
	CHECK(request(PROTO_TEXT, 0, text, sizeof(text)), "a short TEXT not drawn at once");
	CHECK(next_event().opcode == 0, "the TEXT was refused");
	for (int32_t i = 0; i < W * H; i++)
		ink |= rig.c->layer.draw.pixels[i];
	CHECK(ink != 0, "the TEXT drew nothing");
	CHECK(raster_ctx_bytes(rig.env.raster) >= big,
	      "a TEXT gave back scratch it did not grow: %zu of %zu bytes left",
	      raster_ctx_bytes(rig.env.raster), big);
	rig_close();
}

/*
 * A TEXT through a mask replaced is refused by its cost up front, nothing
 * drawn, when zeroing the mask at each glyph would pass BAND_REQUEST_MAX:
 * 65,536 tiny glyphs down a layer of 340 x 16384 (each 16384 rows at 4
 * and 0.02 a pixel, 1.16e10 in all); without the mask they are drawn in
 * slices. (Costed without the target, this one was stopped at its first
 * glyph by the scratch the target's draw takes, the layer's size in
 * 32-bit words, past the per-client memory limit.)
 */
static void a_text_through_a_mask_replaced_is_costed_so(void)
{
	enum { GLYPHS = PROTO_MAX_TEXT };
	static const char pattern[] = "DejaVu Sans";
	static uint8_t text[sizeof(struct proto_text) + GLYPHS];
	struct {
		struct proto_font_open o;
		char name[sizeof(pattern) - 1];
	} font = {{1, PROTO_FONT_PATTERN, 0, sizeof(pattern) - 1}, {0}};
	struct proto_text t = {.font = 1, .size = 0.25, .x = 200, .y = 100, .m = {0, -1, 1, 0},
			       .len = GLYPHS};
	struct proto_set_layer layer = {0, 0, 340, RASTER_MAX_DIM, 0, 1};
	struct proto_set_mask replace = {0, 1, PROTO_MASK_REPLACE}, off = {0, 0, 0};
	struct proto_event ev;

	memcpy(font.name, pattern, sizeof(font.name));
	memcpy(text, &t, sizeof(t));
	memset(text + sizeof(t), 'l', GLYPHS);
	CHECK(rig_open() == 0, "setup");
	rig.env.text = text_engine_create(TEXT_CACHE_DEFAULT);
	CHECK(rig.env.text != NULL, "no text engine");
	hello();
	request(PROTO_FONT_OPEN, 0, &font, sizeof(font));
	request(PROTO_SET_LAYER, 0, &layer, sizeof(layer));
	CHECK(next_event().opcode == 0, "FONT_OPEN or SET_LAYER refused");
	request(PROTO_SET_MASK, 0, &replace, sizeof(replace));
	CHECK(request(PROTO_TEXT, 0, text, sizeof(text)),
	      "the TEXT through the mask not done at once");
	ev = next_event();
	CHECK(ev.opcode == PROTO_ERROR && ev.u.error.e.code == PROTO_ERR_LIMIT &&
		      strstr(ev.u.error.text, "would cost"),
	      "the TEXT through the mask not refused by its cost: %s",
	      ev.opcode == PROTO_ERROR ? ev.u.error.text : "no error");
	request(PROTO_SET_MASK, 0, &off, sizeof(off));
	CHECK(!request(PROTO_TEXT, 0, text, sizeof(text)) && next_event().opcode == 0,
	      "the TEXT without the mask not drawn in slices");
	rig_close();
}
#endif

int main(void)
{
	log_set_level(LOG_LEVEL_ERROR);
	RUN(hello_comes_first_and_once);
	RUN(state_requests_set_the_style);
	RUN(a_draw_damages_its_box);
	RUN(an_int16_polygon_damages_as_floats);
	RUN(draws_at_once_are_charged_their_turn);
	RUN(present_publishes_a_frame);
	RUN(sync_is_answered);
	RUN(snapshot_copies_the_composed_frame);
	RUN(welcome_offers_meshes_tessellation_textures_and_blending);
	RUN(depth_and_fill_method_are_drawing_state);
	RUN(server_info_names_the_daemon);
	RUN(meshes_hold_a_depth_buffer_only_with_depth);
	RUN(a_draw_is_given_the_memory_left_after_its_buffers);
	RUN(exactly_the_drawing_opcodes_draw);
	RUN(a_refused_mesh_leaves_no_depth_buffer);
	RUN(clear_depth_sets_the_clip_and_free_buffers_drops_it);
	RUN(tessellate_answers_triangles_of_the_polygon);
	RUN(draws_at_once_give_back_only_the_scratch_they_grew);
#ifdef HAVE_TEXT
	RUN(a_text_at_once_gives_back_only_the_scratch_it_grew);
	RUN(a_text_through_a_mask_replaced_is_costed_so);
#endif
	return check_done();
}
