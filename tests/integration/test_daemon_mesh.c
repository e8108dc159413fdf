/* SPDX-License-Identifier: MIT */
/*
 * MESH, the depth buffer and TESSELLATE through the real daemon:
 *  - a mesh sent through the socket shows exactly what raster_draw_mesh
 *    draws of it in this process (every topology and index size, several
 *    AA modes), and so does a mesh the daemon draws in bands (its own cost
 *    model says so), depth included;
 *  - the depth test keeps the nearer of two interpenetrating triangles
 *    (checked against their planes' z at each pixel centre), and its func,
 *    write flag, CLEAR_DEPTH and FREE_BUFFERS do what proto.h says;
 *  - a layer that never uses depth holds no memory for it: on a layer
 *    whose surfaces fill most of the per-client limit, a SNAPSHOT fits
 *    before the depth buffer exists, not while it does, and again after
 *    FREE_BUFFERS; a layer too big for one gets LIMIT at the first MESH
 *    with depth, and the same mesh without depth is drawn;
 *  - bad and hostile meshes are answered by an ERROR naming the request,
 *    and draw nothing;
 *  - TESSELLATE's triangles cover the polygon: each pixel centre the
 *    polygon holds under its fill rule lies in exactly one triangle, the
 *    others in none, and their areas add up to the polygon's.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "band.h"
#include "check.h"
#include "harness.h"
#include "oracle.h"
#include "raster.h"

#define W 160
#define H 120
#define BACKGROUND 0xff203040u

static struct daemon d;

/* A test vertex: position, depth, colour (not premultiplied). */
struct tvert {
	float x, y, z;
	uint32_t color;
};

/* A mesh as this test builds it; encoded for the wire and converted for the rasterizer alike. */
struct tmesh {
	uint16_t attrs;
	uint8_t topology, index_size; /* index_size 0: no indices */
	uint32_t nv, ni;
	struct tvert *v;
	uint32_t *idx;
};

static uint8_t wire[PROTO_MAX_MESSAGE] __attribute__((aligned(8)));

static size_t put_f(uint8_t *b, float f)
{
	memcpy(b, &f, 4);
	return 4;
}

/* The MESH payload of m in wire: its size. */
static size_t encode_mesh(const struct tmesh *m)
{
	struct proto_mesh h = {m->nv, m->index_size ? m->ni : 0, m->attrs, m->topology,
			       m->index_size};
	size_t n = sizeof(h);

	memcpy(wire, &h, sizeof(h));
	for (uint32_t i = 0; i < m->nv; i++) {
		n += put_f(wire + n, m->v[i].x);
		n += put_f(wire + n, m->v[i].y);
		if (m->attrs & PROTO_VERTEX_Z)
			n += put_f(wire + n, m->v[i].z);
		if (m->attrs & PROTO_VERTEX_COLOR) {
			memcpy(wire + n, &m->v[i].color, 4);
			n += 4;
		}
	}
	for (uint32_t i = 0; m->index_size && i < m->ni; i++) {
		uint16_t s = (uint16_t)m->idx[i];

		memcpy(wire + n, m->index_size == 2 ? (void *)&s : (void *)&m->idx[i],
		       m->index_size);
		n += m->index_size;
	}
	while (n % 4)
		wire[n++] = 0;
	return n;
}

static uint32_t send_mesh(struct client *c, const struct tmesh *m)
{
	return client_send(c, PROTO_MESH, 0, wire, encode_mesh(m), NULL, 0);
}

/* m drawn by the rasterizer here onto a BACKGROUND surface, depth tested when test is set. */
static int reference(const struct tmesh *m, const struct raster_style *st,
		     const struct raster_depth_test *test, struct raster_depth *depth, uint32_t *px)
{
	struct raster_surface s = {px, W, H, W, {0, 0, W, H}, NULL};
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_vertex *v = calloc(m->nv, sizeof(*v));
	int err = ctx && v ? raster_clear(&s, NULL, BACKGROUND) : -1;

	for (uint32_t i = 0; v && i < m->nv; i++)
		v[i] = (struct raster_vertex){m->v[i].x, m->v[i].y, m->v[i].z,	  1,
					      0,	 0,	    m->v[i].color};
	if (!err) {
		struct raster_mesh rm = {v,
					 m->nv,
					 m->attrs,
					 m->index_size ? m->idx : NULL,
					 m->index_size ? m->ni : m->nv,
					 (enum raster_topology)m->topology, NULL};

		err = raster_draw_mesh(ctx, &s, &rm, st, test ? depth : NULL, test);
	}
	free(v);
	raster_ctx_destroy(ctx);
	return err;
}

static void set_aa(struct client *c, uint32_t aa)
{
	client_send(c, PROTO_SET_AA, 0, &(struct proto_set_aa){aa, 3}, sizeof(struct proto_set_aa),
		    NULL, 0);
}

static void set_depth(struct client *c, uint32_t enable, uint32_t func, uint32_t write)
{
	client_send(c, PROTO_SET_DEPTH, 0, &(struct proto_set_depth){enable, func, write},
		    sizeof(struct proto_set_depth), NULL, 0);
}

/* Pixels of the front page differing from ref (0x..RRGGBB compared), -1 if unreadable. */
static int front_differences(const uint32_t *ref)
{
	struct front f;
	int bad = 0;

	if (front_read(&d, &f) < 0)
		return -1;
	for (uint32_t i = 0; i < W * H; i++)
		bad += (f.xrgb[i] & 0xffffff) != (ref[i] & 0xffffff);
	front_free(&f);
	return bad;
}

static float frand(float lo, float hi)
{
	return lo + (hi - lo) * (float)rand() / (float)RAND_MAX;
}

/* n random vertices over the surface and a margin, translucent colours, z in [0, 1]. */
static void random_vertices(struct tmesh *m, uint32_t n, float margin)
{
	m->v = calloc(n, sizeof(*m->v));
	m->nv = n;
	for (uint32_t i = 0; m->v && i < n; i++)
		m->v[i] = (struct tvert){frand(-margin, W + margin), frand(-margin, H + margin),
					 frand(0, 1), (uint32_t)rand() | 0x40000000u};
}

static void mesh_free(struct tmesh *m)
{
	free(m->v);
	free(m->idx);
	*m = (struct tmesh){0};
}

/* Draw m through the daemon and here: the pixels that differ, or -1. */
static int through_daemon(const struct tmesh *m, uint32_t aa, bool depth, uint32_t *ref)
{
	struct raster_style st = raster_style_default();
	struct raster_depth_test test = {RASTER_DEPTH_LESS, true};
	float *z = malloc(sizeof(float) * W * H);
	struct raster_depth buf = {z, W, H, W};
	struct client *c = client_open(&d);
	struct answer a;
	int bad = -1;

	for (int i = 0; z && i < W * H; i++)
		z[i] = 3.402823466e38f;
	st.aa = (enum raster_aa)aa;
	st.seed = 3;
	if (!c || !z || reference(m, &st, depth ? &test : NULL, &buf, ref) < 0)
		goto out;
	client_clear(c, BACKGROUND);
	client_color(c, st.color);
	set_aa(c, aa);
	set_depth(c, depth, PROTO_DEPTH_LESS, 1);
	send_mesh(c, m);
	a = client_answer(c);
	CHECK(a.synced && a.errors == 0, "MESH answered by ERROR: %s", a.text);
	if (client_present_wait(c))
		bad = front_differences(ref);
out:
	client_close(c);
	free(z);
	return bad;
}

static uint32_t ref[W * H];

static void meshes_equal_the_rasterizers(void)
{
	static const uint8_t topo[] = {PROTO_TOPO_LIST, PROTO_TOPO_STRIP, PROTO_TOPO_FAN};
	static const uint8_t isize[] = {0, 2, 4};
	static const uint32_t aa[] = {PROTO_AA_NONE, PROTO_AA_EXACT, PROTO_AA_GRID4};

	srand(11);
	for (int t = 0; t < 3; t++) {
		for (int k = 0; k < 3; k++) {
			struct tmesh m = {PROTO_VERTEX_COLOR, topo[t], isize[k], 0, 30, NULL, NULL};
			int bad;

			random_vertices(&m, 24, 20);
			m.idx = calloc(m.ni, sizeof(uint32_t));
			for (uint32_t i = 0; m.idx && i < m.ni; i++)
				m.idx[i] = (uint32_t)rand() % m.nv;
			if (!isize[k])
				m.nv = m.ni = 24 - (topo[t] == PROTO_TOPO_LIST ? 0 : 1);
			bad = through_daemon(&m, aa[(t + k) % 3], false, ref);
			CHECK(bad == 0, "topology %d, index size %d, aa %u: %d pixels differ", t,
			      isize[k], aa[(t + k) % 3], bad);
			mesh_free(&m);
		}
	}
}

/* Whether the daemon's cost model draws m in bands on the W x H output. */
static bool split_by_daemon(const struct tmesh *m, uint32_t aa)
{
	uint8_t msg[sizeof(struct proto_header) + sizeof(wire)] __attribute__((aligned(8)));
	size_t n = proto_encode(msg, sizeof(msg), PROTO_MESH, 0, wire, encode_mesh(m), NULL, 0);
	struct raster_surface s = {NULL, W, H, W, {0, 0, W, H}, NULL};
	struct raster_style st = raster_style_default();
	struct proto_request req;
	struct band b;
	const char *why = "";

	st.aa = (enum raster_aa)aa;
	if (!n || proto_decode_request(msg, n, &req, &why) != PROTO_ERR_NONE)
		return false;
	return band_plan(&b, &req, &st, NULL, &s, 32u << 20, &why) == 0 && band_active(&b) && b.count > 2;
}

static void a_mesh_in_bands_equals_it_at_once(void)
{
	static const uint32_t aa[] = {PROTO_AA_EXACT, PROTO_AA_NONE};

	for (int k = 0; k < 2; k++) {
		struct tmesh m = {.attrs = PROTO_VERTEX_COLOR | PROTO_VERTEX_Z};
		int bad;

		srand(21 + k);
		random_vertices(&m, 3 * 3000, 40);
		CHECK(split_by_daemon(&m, aa[k]), "aa %u: the cost model does not split the mesh",
		      aa[k]);
		bad = through_daemon(&m, aa[k], true, ref);
		CHECK(bad == 0, "aa %u, depth LESS: %d pixels of the banded mesh differ", aa[k],
		      bad);
		mesh_free(&m);
	}
}

/*
 * Two triangles over the whole surface that pierce each other along
 * x = W / 2: A's z grows from left to right, B's falls. Their z at a
 * pixel centre, and the colour the test should keep there.
 */
#define COLOR_A 0xffff0000u
#define COLOR_B 0xff0000ffu

static struct tvert pierce[6];

static void pierce_make(void)
{
	float x0 = -3 * W, x1 = 4 * W, y0 = -H, y1 = 4 * H;

	/* both triangles are one plane each: z is linear in x alone */
	pierce[0] = (struct tvert){x0, y0, 0, COLOR_A};
	pierce[1] = (struct tvert){x1, y0, 1, COLOR_A};
	pierce[2] = (struct tvert){x0, y1, 0, COLOR_A};
	pierce[3] = (struct tvert){x0, y0, 1, COLOR_B};
	pierce[4] = (struct tvert){x1, y0, 0, COLOR_B};
	pierce[5] = (struct tvert){x0, y1, 1, COLOR_B};
}

static double z_a(double x)
{
	return (x + 3 * W) / (7.0 * W);
}

static double z_b(double x)
{
	return 1 - z_a(x);
}

/* Send triangle A or B (0 or 1) of pierce. */
static void send_pierce(struct client *c, int which)
{
	struct tmesh m = {PROTO_VERTEX_COLOR | PROTO_VERTEX_Z,
			  PROTO_TOPO_LIST,
			  0,
			  3,
			  0,
			  pierce + 3 * which,
			  NULL};

	send_mesh(c, &m);
}

/*
 * Whether the front page shows, at every pixel centre whose z of A and B
 * differ by more than 1e-3 (and inside both triangles: all of the surface
 * here), the colour want(x) says; counts the others.
 */
static int pierce_check(uint32_t (*want)(double x))
{
	struct front f;
	int bad = 0;

	if (front_read(&d, &f) < 0)
		return -1;
	for (int y = 0; y < H; y++) {
		for (int x = 0; x < W; x++) {
			double cx = x + 0.5;

			if (fabs(z_a(cx) - z_b(cx)) < 1e-3)
				continue;
			bad += (f.xrgb[y * W + x] & 0xffffff) != (want(cx) & 0xffffff);
		}
	}
	front_free(&f);
	return bad;
}

static uint32_t nearer(double x)
{
	return z_a(x) < z_b(x) ? COLOR_A : COLOR_B;
}

static uint32_t farther(double x)
{
	return z_a(x) > z_b(x) ? COLOR_A : COLOR_B;
}

static uint32_t only_b(double x)
{
	(void)x;
	return COLOR_B;
}

/* CLEAR_DEPTH to 0.5 over x < 40 after A: B passes LESS there only where its z < 0.5. */
static uint32_t b_after_clear(double x)
{
	if (x >= 40)
		return nearer(x);
	return z_b(x) < 0.5 ? COLOR_B : COLOR_A;
}

/* Draw A then B under the depth state set by setup; bad pixels against want. */
static int pierce_run(void (*setup)(struct client *c), uint32_t (*want)(double x))
{
	struct client *c = client_open(&d);
	struct answer a;
	int bad = -1;

	if (!c)
		return -1;
	client_clear(c, BACKGROUND);
	set_aa(c, PROTO_AA_NONE);
	set_depth(c, 1, PROTO_DEPTH_LESS, 1);
	setup(c);
	a = client_answer(c);
	if (a.errors == 0 && client_present_wait(c))
		bad = pierce_check(want);
	CHECK(a.synced && a.errors == 0, "ERROR %s", a.text);
	client_close(c);
	return bad;
}

static void both_less(struct client *c)
{
	send_pierce(c, 0);
	send_pierce(c, 1);
}

static void depth_off(struct client *c)
{
	set_depth(c, 0, PROTO_DEPTH_LESS, 1);
	both_less(c);
}

static void greater_after_clear(struct client *c)
{
	client_send(c, PROTO_CLEAR_DEPTH, 0, &(struct proto_clear_depth){-1},
		    sizeof(struct proto_clear_depth), NULL, 0);
	set_depth(c, 1, PROTO_DEPTH_GREATER, 1);
	both_less(c);
}

static void a_without_write(struct client *c)
{
	set_depth(c, 1, PROTO_DEPTH_LESS, 0);
	send_pierce(c, 0);
	set_depth(c, 1, PROTO_DEPTH_LESS, 1);
	send_pierce(c, 1);
}

static void free_between(struct client *c)
{
	send_pierce(c, 0);
	client_send(c, PROTO_FREE_BUFFERS, 0, &(struct proto_free_buffers){PROTO_BUFFER_DEPTH},
		    sizeof(struct proto_free_buffers), NULL, 0);
	send_pierce(c, 1);
}

static void clear_part(struct client *c)
{
	send_pierce(c, 0);
	client_send(c, PROTO_SET_CLIP, 0, &(struct proto_set_clip){0, 0, 40, H},
		    sizeof(struct proto_set_clip), NULL, 0);
	client_send(c, PROTO_CLEAR_DEPTH, 0, &(struct proto_clear_depth){0.5f},
		    sizeof(struct proto_clear_depth), NULL, 0);
	client_send(c, PROTO_SET_CLIP, PROTO_CLIP_RESET, &(struct proto_set_clip){0},
		    sizeof(struct proto_set_clip), NULL, 0);
	client_send(c, PROTO_FREE_BUFFERS, 0, &(struct proto_free_buffers){0},
		    sizeof(struct proto_free_buffers), NULL, 0);
	send_pierce(c, 1);
}

static void the_depth_test_keeps_the_nearer(void)
{
	int bad;

	pierce_make();
	bad = pierce_run(both_less, nearer);
	CHECK(bad == 0, "LESS with writes: %d pixels not the nearer triangle's", bad);
	bad = pierce_run(depth_off, only_b);
	CHECK(bad == 0, "depth off: %d pixels not the later triangle's", bad);
	bad = pierce_run(greater_after_clear, farther);
	CHECK(bad == 0, "GREATER after CLEAR_DEPTH -1: %d pixels not the farther one's", bad);
	bad = pierce_run(a_without_write, only_b);
	CHECK(bad == 0, "A drawn without writes still hid B at %d pixels", bad);
	bad = pierce_run(free_between, only_b);
	CHECK(bad == 0, "FREE_BUFFERS kept A's depth at %d pixels", bad);
	bad = pierce_run(clear_part, b_after_clear);
	CHECK(bad == 0, "CLEAR_DEPTH in the clip (and FREE_BUFFERS of nothing): %d pixels", bad);
}

/* A snapshot of the output's corner: 1 when its data came, 0 when refused (code in *code). */
static int snapshot(struct client *c, uint32_t *code)
{
	struct proto_event ev;

	client_send(c, PROTO_SNAPSHOT, 0, &(struct proto_snapshot){0, 0, W, H},
		    sizeof(struct proto_snapshot), NULL, 0);
	while (client_next_event(c, &ev, HARNESS_TIMEOUT_MS) == 1) {
		if (ev.opcode == PROTO_ERROR) {
			*code = ev.u.error.e.code;
			return 0;
		}
		if (ev.opcode == PROTO_SNAPSHOT_DATA && (ev.flags & PROTO_SNAPSHOT_LAST))
			return 1;
	}
	return -1;
}

/*
 * Bytes left of the limit: CONN_MAX_MEMORY less the input buffer and the
 * event queue bound (daemon/conn.h: 64 MiB, 1 MiB, 256 KiB).
 */
#define LEFT ((64u << 20) - PROTO_MAX_MESSAGE - (256u << 10))

static void depth_memory_counts_and_is_zero_unused(void)
{
	/* 12 bytes a pixel (surfaces and depth) fit, with room to draw but not to snapshot */
	uint32_t w = 1024, h = (LEFT - 40000) / 12 / w, code = 0;
	struct tvert v[3] = {{10, 10, 0, COLOR_A}, {50, 10, 0, COLOR_A}, {10, 50, 0, COLOR_A}};
	struct tmesh m = {PROTO_VERTEX_COLOR, PROTO_TOPO_LIST, 0, 3, 0, v, NULL};
	struct client *c = client_open(&d);
	struct answer a;

	CHECK(LEFT - 12ull * w * h < W * H * 4 && 8ull * w * h + W * H * 4 < LEFT, "sizes");
	if (!c)
		return;
	client_layer(c, 0, 0, w, h, 0, true);
	CHECK(snapshot(c, &code) == 1, "a snapshot beside a layer without depth refused (%u)",
	      code);
	/* CLEAR_DEPTH brings the depth buffer without a draw's scratch */
	client_send(c, PROTO_CLEAR_DEPTH, 0, &(struct proto_clear_depth){1},
		    sizeof(struct proto_clear_depth), NULL, 0);
	a = client_answer(c);
	CHECK(a.errors == 0, "CLEAR_DEPTH with a depth buffer that fits refused: %s", a.text);
	code = 0;
	CHECK(snapshot(c, &code) == 0 && code == PROTO_ERR_LIMIT,
	      "a snapshot beside the depth buffer not refused by the memory limit");
	client_send(c, PROTO_FREE_BUFFERS, 0, &(struct proto_free_buffers){PROTO_BUFFER_ALL},
		    sizeof(struct proto_free_buffers), NULL, 0);
	CHECK(snapshot(c, &code) == 1, "the freed depth buffer still counts");

	/* a layer of 8 bytes a pixel that has no room for 4 more */
	h = LEFT / 10 / w;
	client_layer(c, 0, 0, w, h, 0, true);
	set_depth(c, 1, PROTO_DEPTH_LESS, 1);
	send_mesh(c, &m);
	a = client_answer(c);
	CHECK(a.errors == 1 && a.code == PROTO_ERR_LIMIT && text_names(a.text, "mesh"),
	      "MESH with depth over the limit answered %d errors, %u '%s'", a.errors, a.code,
	      a.text);
	set_depth(c, 0, PROTO_DEPTH_LESS, 1);
	send_mesh(c, &m);
	a = client_answer(c);
	CHECK(a.errors == 0, "the same MESH without depth refused: %s", a.text);
	client_close(c);
}

/* Send m and expect one ERROR of code naming MESH, and the front page unchanged. */
static void refused(const char *what, const struct tmesh *m, uint32_t code)
{
	struct client *c = client_open(&d);
	struct answer a;
	uint32_t n;
	int bad;

	if (!c)
		return;
	client_clear(c, BACKGROUND);
	set_depth(c, 1, PROTO_DEPTH_LESS, 1);
	n = send_mesh(c, m);
	a = client_answer(c);
	CHECK(a.errors == 1 && a.request == n && a.code == code && text_names(a.text, "mesh"),
	      "%s: answered %d errors, the first {%u, %s, '%s'}", what, a.errors, a.request,
	      proto_error_name(a.code), a.text);
	for (int i = 0; i < W * H; i++)
		ref[i] = BACKGROUND;
	bad = client_present_wait(c) ? front_differences(ref) : -1;
	CHECK(bad == 0, "%s: %d pixels drawn", what, bad);
	client_close(c);
}

static void bad_meshes_draw_nothing(void)
{
	struct tvert v[4] = {{10, 10, 0, COLOR_A},
			     {100, 10, 0, COLOR_A},
			     {10, 100, 0, COLOR_A},
			     {100, 100, 0, COLOR_A}};
	uint32_t idx[6] = {0, 1, 2, 1, 2, 4};
	struct tmesh m = {PROTO_VERTEX_COLOR, PROTO_TOPO_LIST, 2, 4, 6, v, idx};

	refused("an index out of range", &m, PROTO_ERR_BAD_VALUE);
	idx[5] = 3;
	m.ni = 5;
	refused("a list of 5 indices", &m, PROTO_ERR_BAD_VALUE);
	m.ni = 6;
	v[2].x = NAN;
	refused("a NaN vertex", &m, PROTO_ERR_BAD_VALUE);
	v[2].x = 10;
	m.topology = PROTO_TOPO_COUNT;
	refused("an unknown topology", &m, PROTO_ERR_BAD_VALUE);
}

/* How long a request and its SYNC took to be answered, in ms; the answer in *a. */
static double timed(struct client *c, const struct tmesh *m, struct answer *a)
{
	struct timespec t0, t1;

	clock_gettime(CLOCK_MONOTONIC, &t0);
	send_mesh(c, m);
	*a = client_answer(c);
	clock_gettime(CLOCK_MONOTONIC, &t1);
	return (double)(t1.tv_sec - t0.tv_sec) * 1e3 + (double)(t1.tv_nsec - t0.tv_nsec) / 1e6;
}

/*
 * A mesh of 80,000 triangles each over the whole layer (one message of
 * 480 KB of indices) costs 40 s on an 800 x 480 layer: refused at once. A
 * fan of 20,000 slivers from one corner and triangles reaching 10^30 are
 * drawn or refused, and answered.
 */
static void hostile_meshes_are_bounded(void)
{
	struct tvert big[3] = {{-1000, -1000, 0, 0x80ffffff},
			       {3000, -1000, 0, 0x80ffffff},
			       {-1000, 3000, 0, 0x80ffffff}};
	struct tmesh m = {PROTO_VERTEX_COLOR, PROTO_TOPO_LIST, 2, 3, 240000, big, NULL};
	struct client *c = client_open(&d);
	struct answer a;
	double ms;

	if (!c)
		return;
	m.idx = calloc(m.ni, sizeof(uint32_t));
	for (uint32_t i = 0; m.idx && i < m.ni; i++)
		m.idx[i] = i % 3;
	client_layer(c, 0, 0, 800, 480, 0, true);
	ms = timed(c, &m, &a);
	CHECK(a.errors == 1 && a.code == PROTO_ERR_LIMIT && text_names(a.text, "mesh"),
	      "80,000 full-layer triangles: %d errors, '%s'", a.errors, a.text);
	CHECK_TIME(ms < 1000, "the refusal took %.0f ms", ms);
	free(m.idx);
	client_layer(c, 0, 0, W, H, 0, true);

	m = (struct tmesh){.attrs = PROTO_VERTEX_COLOR, .topology = PROTO_TOPO_FAN, .nv = 20002};
	m.v = calloc(m.nv, sizeof(*m.v));
	for (uint32_t i = 0; m.v && i < m.nv; i++)
		m.v[i] = i ? (struct tvert){W, H * (float)i / m.nv, 0, 0xff80ff80}
			   : (struct tvert){0, 0, 0, 0xff80ff80};
	ms = timed(c, &m, &a);
	CHECK(a.synced && (a.errors == 0 || a.code == PROTO_ERR_LIMIT), "a fan of slivers: '%s'",
	      a.text);
	printf("# a fan of 20,000 slivers: %s in %.0f ms\n", a.errors ? "refused" : "drawn", ms);
	mesh_free(&m);

	m = (struct tmesh){.attrs = PROTO_VERTEX_COLOR, .topology = PROTO_TOPO_STRIP, .nv = 4000};
	m.v = calloc(m.nv, sizeof(*m.v));
	for (uint32_t i = 0; m.v && i < m.nv; i++)
		m.v[i] = (struct tvert){(i & 1) ? 1e30f : -1e30f, (i & 2) ? 1e30f : -1e29f, 0,
					0xff8080ff};
	ms = timed(c, &m, &a);
	CHECK(a.synced && (a.errors == 0 || a.code == PROTO_ERR_LIMIT), "huge coordinates: '%s'",
	      a.text);
	printf("# a strip of 3,998 triangles reaching 1e30: %s in %.0f ms\n",
	       a.errors ? "refused" : "drawn", ms);
	mesh_free(&m);
	client_close(c);
}

/* ---- TESSELLATE ---- */

struct tess {
	uint32_t total, events, count;
	bool last_seen, in_order;
	double (*tri)[6];
	struct answer a;
};

/* Send TESSELLATE of the contours and collect its TRIANGLES events (and the SYNC after). */
static void tessellate(struct client *c, const struct proto_point *p, const uint32_t *counts,
		       uint32_t ncontours, uint32_t rule, struct tess *t)
{
	uint32_t head[1 + 64] = {ncontours}, npoints = 0, n;
	struct proto_event ev;

	for (uint32_t i = 0; i < ncontours; i++)
		npoints += counts[i], head[1 + i] = counts[i];
	*t = (struct tess){.in_order = true};
	client_send(c, PROTO_SET_FILL_RULE, 0, &(struct proto_set_fill_rule){rule},
		    sizeof(struct proto_set_fill_rule), NULL, 0);
	n = client_send(c, PROTO_TESSELLATE, 0, head, (1 + ncontours) * 4, p, npoints * sizeof(*p));
	client_send(c, PROTO_SYNC, 0, &(struct proto_sync){9}, sizeof(struct proto_sync), NULL, 0);
	while (client_next_event(c, &ev, HARNESS_TIMEOUT_MS) == 1 && ev.opcode != PROTO_SYNC_DONE) {
		if (ev.opcode == PROTO_ERROR && t->a.errors++ == 0) {
			t->a.code = ev.u.error.e.code;
			memcpy(t->a.text, ev.u.error.text, ev.u.error.e.len);
			t->a.text[ev.u.error.e.len] = 0;
		}
		if (ev.opcode != PROTO_TRIANGLES)
			continue;
		t->in_order = t->in_order && !t->last_seen && ev.u.triangles.t.request == n;
		t->total = ev.u.triangles.t.total;
		t->tri = realloc(t->tri, sizeof(*t->tri) * (t->count + ev.u.triangles.t.count + 1));
		memcpy(t->tri + t->count, ev.u.triangles.coords, 48 * ev.u.triangles.t.count);
		t->count += ev.u.triangles.t.count;
		t->events++;
		t->last_seen = ev.flags & PROTO_TRIANGLES_LAST;
	}
}

/*
 * Pixels where the triangles do not partition the polygon's centres: a
 * centre the polygon holds (oracle_centres under rule) in other than
 * exactly one triangle, or one it does not hold in any. Centres within
 * 1/256 px of an edge of the polygon or of a triangle are not counted.
 */
static int cover_errors(const struct proto_point *p, const uint32_t *counts, uint32_t ncontours,
			uint32_t rule, const struct tess *t, double *area)
{
	struct oracle_mask *poly = oracle_mask_create(W, H), *tri = oracle_mask_create(W, H);
	uint32_t npoints = 0, three = 3;
	struct oracle_pt *q;
	int *hits = calloc(W * H, sizeof(int)), bad = 0;
	bool *skip = calloc(W * H, sizeof(bool));

	for (uint32_t i = 0; i < ncontours; i++)
		npoints += counts[i];
	q = malloc(sizeof(*q) * npoints);
	*area = 0;
	if (!poly || !tri || !q || !hits || !skip) {
		bad = -1;
		goto out;
	}
	for (uint32_t i = 0; i < npoints; i++)
		q[i] = (struct oracle_pt){p[i].x, p[i].y};
	oracle_centres(poly, q, counts, ncontours,
		       rule == PROTO_FILL_EVEN_ODD ? ORACLE_EVEN_ODD : ORACLE_NONZERO);
	for (uint32_t k = 0; k < t->count; k++) {
		const double *v = t->tri[k];
		struct oracle_pt tp[3] = {{v[0], v[1]}, {v[2], v[3]}, {v[4], v[5]}};

		*area += ((v[2] - v[0]) * (v[5] - v[1]) - (v[4] - v[0]) * (v[3] - v[1])) / 2;
		oracle_centres(tri, tp, &three, 1, ORACLE_NONZERO);
		for (int i = 0; i < W * H; i++) {
			hits[i] += tri->v[i] == ORACLE_IN;
			skip[i] = skip[i] || tri->v[i] == ORACLE_AMBIGUOUS;
		}
	}
	for (int i = 0; i < W * H; i++) {
		if (skip[i] || poly->v[i] == ORACLE_AMBIGUOUS)
			continue;
		bad += hits[i] != (poly->v[i] == ORACLE_IN);
	}
out:
	oracle_mask_destroy(poly);
	oracle_mask_destroy(tri);
	free(q);
	free(hits);
	free(skip);
	return bad;
}

/* Shoelace area of simple contours (holes wound the other way). */
static double shoelace(const struct proto_point *p, const uint32_t *counts, uint32_t ncontours)
{
	double a = 0;

	for (uint32_t i = 0, k = 0; i < ncontours; k += counts[i++]) {
		for (uint32_t j = 0; j < counts[i]; j++) {
			struct proto_point u = p[k + j], v = p[k + (j + 1) % counts[i]];

			a += (double)u.x * v.y - (double)v.x * u.y;
		}
	}
	return fabs(a) / 2;
}

static void check_tessellation(const char *what, const struct proto_point *p,
			       const uint32_t *counts, uint32_t ncontours, uint32_t rule,
			       double want_area)
{
	struct client *c = client_open(&d);
	struct tess t;
	double area;
	int bad;

	if (!c)
		return;
	tessellate(c, p, counts, ncontours, rule, &t);
	CHECK(t.a.errors == 0, "%s: ERROR '%s'", what, t.a.text);
	CHECK(t.events >= 1 && t.last_seen && t.in_order && t.total == t.count,
	      "%s: %u events, last %d, in order %d, total %u of %u", what, t.events, t.last_seen,
	      t.in_order, t.total, t.count);
	bad = cover_errors(p, counts, ncontours, rule, &t, &area);
	CHECK(bad == 0, "%s: %d pixel centres not covered exactly once as the polygon is", what,
	      bad);
	CHECK(want_area < 0 || fabs(area - want_area) < 1e-6 * want_area + 1e-3,
	      "%s: the triangles' area %.6f, the polygon's %.6f", what, area, want_area);
	free(t.tri);
	client_close(c);
}

static void tessellations_cover_the_polygon(void)
{
	static const struct proto_point star[10] = {{80, 5},	{92.3f, 40}, {150, 42}, {103, 65},
						    {121, 113}, {80, 84.5f}, {39, 113}, {57, 65},
						    {10, 42},	{67.7f, 40}};
	static const struct proto_point holed[8] = {{10, 10},  {150, 10},   {150, 110},
						    {10, 110}, {40.5f, 30}, {40.5f, 90},
						    {120, 90}, {120, 30}};
	static const struct proto_point crossed[5] = {
		{20, 20}, {140, 100}, {140, 20}, {20, 100}, {80, 3}};
	uint32_t ten = 10, eight[2] = {4, 4}, five = 5;

	check_tessellation("a concave star", star, &ten, 1, PROTO_FILL_NONZERO,
			   shoelace(star, &ten, 1));
	check_tessellation("a square with a hole", holed, eight, 2, PROTO_FILL_NONZERO,
			   shoelace(holed, eight, 2) - 2 * shoelace(holed + 4, eight, 1));
	check_tessellation("a self-crossing star, even-odd", star, &ten, 1, PROTO_FILL_EVEN_ODD,
			   -1);
	/* the pentagram's points in star order: its centre has winding 2 */
	static const struct proto_point gram[5] = {
		{80, 5}, {121, 113}, {10, 42}, {150, 42}, {39, 113}};
	check_tessellation("a pentagram, nonzero", gram, &five, 1, PROTO_FILL_NONZERO, -1);
	check_tessellation("a pentagram, even-odd", gram, &five, 1, PROTO_FILL_EVEN_ODD, -1);
	check_tessellation("a bow tie with a peak", crossed, &five, 1, PROTO_FILL_NONZERO, -1);
}

/*
 * Tessellations no loop turn could make (a random polygon of 65,536
 * points: about 10^9 crossings, stopped by the tessellation's scratch
 * bound) or whose triangles do not fit the event queue (a circle of
 * 10,000 points) are refused with LIMIT, naming the request, quickly.
 */
static void oversized_tessellations_are_refused(void)
{
	static struct proto_point p[65536];
	struct client *c = client_open(&d);
	struct timespec t0, t1;
	struct tess t;
	uint32_t n = 65536;

	if (!c)
		return;
	srand(5);
	for (uint32_t i = 0; i < n; i++)
		p[i] = (struct proto_point){frand(0, W), frand(0, H)};
	clock_gettime(CLOCK_MONOTONIC, &t0);
	tessellate(c, p, &n, 1, PROTO_FILL_NONZERO, &t);
	clock_gettime(CLOCK_MONOTONIC, &t1);
	CHECK(t.a.errors == 1 && t.a.code == PROTO_ERR_LIMIT && text_names(t.a.text, "tessellate") &&
		      t.events == 0,
	      "a random polygon of 65,536 points: %d errors, '%s', %u events", t.a.errors, t.a.text,
	      t.events);
	CHECK(t1.tv_sec - t0.tv_sec < 2, "the refusal took over a second");
	free(t.tri);
	n = 10000;
	for (uint32_t i = 0; i < n; i++)
		p[i] = (struct proto_point){(float)(80 + 50 * cos(2 * M_PI * i / n)),
					    (float)(60 + 50 * sin(2 * M_PI * i / n))};
	tessellate(c, p, &n, 1, PROTO_FILL_NONZERO, &t);
	CHECK(t.a.errors == 1 && t.a.code == PROTO_ERR_LIMIT && text_names(t.a.text, "tessellate") &&
		      text_names(t.a.text, "event queue") && t.events == 0,
	      "a circle of 10,000 points: %d errors, '%s', %u events", t.a.errors, t.a.text,
	      t.events);
	free(t.tri);
	client_close(c);
}

int main(void)
{
	if (daemon_start(&d, "160x120", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(meshes_equal_the_rasterizers);
	RUN(a_mesh_in_bands_equals_it_at_once);
	RUN(the_depth_test_keeps_the_nearer);
	RUN(depth_memory_counts_and_is_zero_unused);
	RUN(bad_meshes_draw_nothing);
	RUN(hostile_meshes_are_bounded);
	RUN(tessellations_cover_the_polygon);
	RUN(oversized_tessellations_are_refused);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
