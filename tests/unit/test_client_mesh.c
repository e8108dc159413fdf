// SPDX-License-Identifier: MIT
/*
 * librasterd meshes, depth, fill method and tessellation against a fake
 * daemon: each call queues one request that proto decodes to the caller's
 * values, in the smallest encoding and index size that hold them; one mesh
 * is compared with bytes built by hand; rd_tessellate gathers the TRIANGLES
 * events of its answer, returns a refusal with its request number, and
 * takes events that break the protocol as fatal.
 */
#include <math.h>
#include <stdlib.h>
#include <sys/wait.h>

#include "../check.h"
#include "client_peer.h"

static uint32_t buf[PROTO_MAX_MESSAGE / 4];

/* Flush and decode the next request; false unless it is valid and op. */
static bool next(struct peer_fixture *f, uint16_t op)
{
	return fixture_next(f, buf, sizeof(buf), op);
}

static void test_depth_and_method_calls(void)
{
	struct peer_fixture f;

	if (!fixture_start(&f))
		return;
	CHECK(rd_set_depth(f.c, true, RD_DEPTH_GEQUAL, false) == 0 && next(&f, PROTO_SET_DEPTH) &&
		      f.r.u.set_depth.enable == 1 && f.r.u.set_depth.func == PROTO_DEPTH_GEQUAL &&
		      f.r.u.set_depth.write == 0,
	      "set_depth on");
	CHECK(rd_set_depth(f.c, false, RD_DEPTH_ALWAYS, true) == 0 && next(&f, PROTO_SET_DEPTH) &&
		      f.r.u.set_depth.enable == 0 && f.r.u.set_depth.func == PROTO_DEPTH_ALWAYS &&
		      f.r.u.set_depth.write == 1,
	      "set_depth off");
	CHECK(rd_clear_depth(f.c, -2.5f) == 0 && next(&f, PROTO_CLEAR_DEPTH) &&
		      f.r.u.clear_depth.z == -2.5f,
	      "clear_depth");
	CHECK(rd_free_buffers(f.c, RD_BUFFER_DEPTH) == 0 && next(&f, PROTO_FREE_BUFFERS) &&
		      f.r.u.free_buffers.buffers == PROTO_BUFFER_DEPTH,
	      "free_buffers");
	CHECK(rd_set_fill_method(f.c, RD_METHOD_TESSELLATE) == 0 &&
		      next(&f, PROTO_SET_FILL_METHOD) &&
		      f.r.u.set_fill_method.method == PROTO_METHOD_TESSELLATE,
	      "set_fill_method");
	/* values out of range are the daemon's to refuse: sent as given */
	CHECK(rd_set_fill_method(f.c, (enum rd_fill_method)7) == 0 && rd_flush(f.c) == 0 &&
		      peer_read(f.peer, buf, sizeof(buf), &f.r) == PROTO_ERR_BAD_VALUE,
	      "method 7 sent, refused by proto");
	CHECK(rd_last_request(f.c) == 7, "six requests after HELLO: %u", rd_last_request(f.c));
	fixture_stop(&f);
}

static const struct rd_vertex quad[4] = {
	{0.5, 1.5, 0.25, 1, 0, 0, 0xff102030},
	{100.25, 2, -3, 2, 1, 0, 0x80405060},
	{3, 200.75, (double)1e30f, 0.5, 0, 1, 0x00708090},
	{40, 50, 0, 4, 0.125, 0.875, 0xffffffff},
};

/* Whether the decoded mesh holds vertices v as attrs sends them (float32 narrowing unless f64). */
static bool same_vertices(const struct proto_request *r, const struct rd_vertex *v, uint32_t n,
			  uint32_t attrs)
{
	bool f64 = proto_request_f64(r);

	for (uint32_t i = 0; i < n; i++) {
		struct proto_vertex64 p = proto_vertex_get(r, i);
		double want[6] = {v[i].x, v[i].y, attrs & RD_VERTEX_Z ? v[i].z : 0,
				  attrs & RD_VERTEX_W ? v[i].w : 1, attrs & RD_VERTEX_UV ? v[i].u : 0,
				  attrs & RD_VERTEX_UV ? v[i].v : 0};
		double got[6] = {p.x, p.y, p.z, p.w, p.u, p.v};

		for (int k = 0; k < 6; k++)
			if (got[k] != (f64 ? want[k] : (float)want[k]))
				return false;
		if (p.color != (attrs & RD_VERTEX_COLOR ? v[i].color : 0))
			return false;
	}
	return true;
}

static void test_mesh_sends_what_it_is_given(void)
{
	static const uint32_t idx[6] = {0, 1, 2, 2, 1, 3};
	struct peer_fixture f;

	if (!fixture_start(&f))
		return;
	for (uint32_t attrs = 0; attrs <= RD_VERTEX_ALL; attrs++) {
		CHECK(rd_mesh(f.c, quad, 4, idx, 6, RD_TRIANGLES, attrs) == 0 && next(&f, PROTO_MESH),
		      "attrs %#x queued and valid", attrs);
		CHECK(f.r.u.mesh.m.nvertices == 4 && f.r.u.mesh.m.nindices == 6 &&
			      f.r.u.mesh.m.attrs == attrs && f.r.u.mesh.m.topology == PROTO_TOPO_LIST &&
			      f.r.u.mesh.m.index_size == 2 && !proto_request_f64(&f.r),
		      "attrs %#x: header", attrs);
		CHECK(same_vertices(&f.r, quad, 4, attrs), "attrs %#x: vertices", attrs);
		for (uint32_t i = 0; i < 6; i++)
			CHECK(proto_index_get(&f.r, i) == idx[i], "attrs %#x: index %u", attrs, i);
	}
	CHECK(rd_mesh(f.c, quad, 4, NULL, 0, RD_TRIANGLE_FAN, RD_VERTEX_COLOR) == 0 &&
		      next(&f, PROTO_MESH) && f.r.u.mesh.m.index_size == 0 &&
		      f.r.u.mesh.indices == NULL && f.r.u.mesh.m.topology == PROTO_TOPO_FAN &&
		      proto_index_get(&f.r, 3) == 3,
	      "no indices: the vertices in order");
	CHECK(rd_mesh(f.c, quad, 4, idx, 4, RD_TRIANGLE_STRIP, 0) == 0 && next(&f, PROTO_MESH) &&
		      f.r.u.mesh.m.topology == PROTO_TOPO_STRIP && f.r.u.mesh.m.nindices == 4,
	      "strip");
	CHECK(rd_mesh(f.c, NULL, 0, NULL, 0, RD_TRIANGLES, 0) == 0 && next(&f, PROTO_MESH) &&
		      f.r.u.mesh.m.nvertices == 0,
	      "an empty mesh");
	fixture_stop(&f);
}

/*
 * Queue and flush a mesh too big for the socket's buffer from a child,
 * while this process reads it: whether it arrived as a valid MESH.
 */
static bool next_big_mesh(struct peer_fixture *f, const struct rd_vertex *v, uint32_t nv,
			  const uint32_t *idx, uint32_t ni)
{
	int status = -1;
	bool ok;
	pid_t pid = fork();

	if (pid == 0)
		_exit(rd_mesh(f->c, v, nv, idx, ni, RD_TRIANGLES, 0) || rd_flush(f->c));
	ok = peer_read(f->peer, buf, sizeof(buf), &f->r) == PROTO_ERR_NONE &&
	     f->r.opcode == PROTO_MESH;
	waitpid(pid, &status, 0);
	return ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

/* u32 indices once one index needs them; float64 once a coordinate sent is not a float. */
static void test_mesh_picks_index_size_and_encoding(void)
{
	static struct rd_vertex many[65537];
	uint32_t idx[3] = {0, 65535, 2};
	struct rd_vertex v[3] = {quad[0], quad[1], quad[2]};
	struct peer_fixture f;

	if (!fixture_start(&f))
		return;
	for (uint32_t i = 0; i < 65537; i++)
		many[i] = (struct rd_vertex){i % 300, i / 300, 0, 1, 0, 0, 0};
	CHECK(next_big_mesh(&f, many, 65537, idx, 3) && f.r.u.mesh.m.index_size == 2 &&
		      proto_index_get(&f.r, 1) == 65535,
	      "index 65535 is a u16");
	idx[1] = 65536;
	CHECK(next_big_mesh(&f, many, 65537, idx, 3) && f.r.u.mesh.m.index_size == 4 && proto_index_get(&f.r, 1) == 65536 &&
		      proto_vertex_get(&f.r, 65536).x == 65536 % 300,
	      "index 65536 makes them u32");
	idx[1] = 1;
	v[1].z = 0.1;
	CHECK(rd_mesh(f.c, v, 3, idx, 3, RD_TRIANGLES, RD_VERTEX_COLOR) == 0 &&
		      next(&f, PROTO_MESH) && !proto_request_f64(&f.r),
	      "a z not sent does not need float64");
	CHECK(rd_mesh(f.c, v, 3, idx, 3, RD_TRIANGLES, RD_VERTEX_Z) == 0 && next(&f, PROTO_MESH) &&
		      proto_request_f64(&f.r) && proto_vertex_get(&f.r, 1).z == 0.1 &&
		      same_vertices(&f.r, v, 3, RD_VERTEX_Z),
	      "z 0.1 sent as float64, exactly");
	v[1].z = 0;
	v[2].x = 10000030.5;
	CHECK(rd_mesh(f.c, v, 3, NULL, 0, RD_TRIANGLES, 0) == 0 && next(&f, PROTO_MESH) &&
		      proto_request_f64(&f.r) && proto_vertex_get(&f.r, 2).x == 10000030.5,
	      "x beyond float's precision");
	v[2].x = 3;
	v[0].v = 1e300;
	CHECK(rd_mesh(f.c, v, 3, NULL, 0, RD_TRIANGLES, RD_VERTEX_UV) == 0 &&
		      next(&f, PROTO_MESH) && proto_request_f64(&f.r) &&
		      proto_vertex_get(&f.r, 0).v == 1e300,
	      "v beyond float's range");
	fixture_stop(&f);
}

/* One coloured vertex through three u16 indices of a strip, as proto.h lays it out. */
static void test_mesh_wire_bytes(void)
{
	static const uint8_t want[] = {
		18, 0, 0, 0, 40, 0, 0, 0,		/* MESH, flags 0, 40 bytes */
		1, 0, 0, 0, 3, 0, 0, 0, 1, 0, 1, 2,	/* 1 vertex, 3 indices, colour, strip, u16 */
		0, 0, 0x80, 0x3f, 0, 0, 0x20, 0xc1,	/* x 1, y -10 */
		0x44, 0x33, 0x22, 0x11,			/* 0x11223344 */
		0, 0, 0, 0, 0, 0, 0, 0,			/* 0 0 0, padding */
	};
	const struct rd_vertex v = {1, -10, 7, 7, 7, 7, 0x11223344};
	uint8_t got[sizeof(want)];
	struct peer_fixture f;

	if (!fixture_start(&f))
		return;
	CHECK(rd_mesh(f.c, &v, 1, (const uint32_t[3]){0, 0, 0}, 3, RD_TRIANGLE_STRIP,
		      RD_VERTEX_COLOR) == 0 &&
		      rd_flush(f.c) == 0 && peer_pending(f.peer) == (int)sizeof(want) &&
		      read_all(f.peer, got, sizeof(got)) && !memcmp(got, want, sizeof(want)),
	      "bytes differ");
	fixture_stop(&f);
}

static void test_mesh_bad_arguments_queue_nothing(void)
{
	static const uint32_t idx[3] = {0, 1, 2};
	struct peer_fixture f;
	uint32_t before;

	if (!fixture_start(&f))
		return;
	before = rd_last_request(f.c);
	CHECK(rd_mesh(f.c, NULL, 3, NULL, 0, RD_TRIANGLES, 0) == -EINVAL, "NULL vertices");
	CHECK(rd_mesh(f.c, quad, 3, NULL, 3, RD_TRIANGLES, 0) == -EINVAL, "NULL indices");
	CHECK(rd_mesh(f.c, quad, 3, idx, 3, RD_TRIANGLES, 0x10) == -EINVAL, "attrs bit 4");
	CHECK(rd_mesh(f.c, quad, 3, idx, 3, RD_TRIANGLES, 1u << 16) == -EINVAL, "attrs bit 16");
	CHECK(rd_mesh(f.c, quad, 3, idx, 3, (enum rd_topology)3, 0) == -EINVAL, "topology 3");
	CHECK(rd_mesh(f.c, quad, 3, idx, 3, (enum rd_topology)259, 0) == -EINVAL,
	      "topology 259, which a u8 would make 3");
	CHECK(rd_last_request(f.c) == before, "no request numbers used");
	CHECK(rd_flush(f.c) == 0 && peer_pending(f.peer) == 0, "nothing written");
	CHECK(rd_mesh(f.c, quad, 2, idx, 3, RD_TRIANGLES, 0) == 0 && rd_flush(f.c) == 0 &&
		      peer_read(f.peer, buf, sizeof(buf), &f.r) == PROTO_ERR_BAD_VALUE,
	      "an index out of range is the daemon's to refuse");
	fixture_stop(&f);
}

/* Child: read one request of exactly the message limit; 0 when it is a valid MESH. */
static int read_largest(int fd)
{
	struct proto_request r;

	return peer_read(fd, buf, sizeof(buf), &r) == PROTO_ERR_NONE && r.opcode == PROTO_MESH &&
			       ((const struct proto_header *)buf)->size == PROTO_MAX_MESSAGE
		       ? 0
		       : 1;
}

/*
 * A strip of 131,069 float32 vertices (x, y) and two u16 indices makes a
 * MESH of exactly 1 MiB; one vertex more, or one coordinate that needs
 * float64, is refused without using a request number.
 */
static void test_mesh_of_the_limit_is_sent_and_more_refused(void)
{
	uint32_t nv = (PROTO_MAX_MESSAGE - 20 - 4) / 8;
	struct rd_vertex *v = calloc(nv + 1, sizeof(*v));
	const uint32_t idx[2] = {0, 1};
	struct peer_fixture f;
	int status = -1;
	uint32_t before;
	pid_t pid;

	if (!v || !fixture_start(&f))
		return;
	before = rd_last_request(f.c);
	CHECK(rd_mesh(f.c, v, nv + 1, NULL, 0, RD_TRIANGLE_STRIP, 0) == -E2BIG,
	      "one vertex more than fits");
	CHECK(rd_mesh(f.c, v, nv, idx, 2, RD_TRIANGLE_STRIP, RD_VERTEX_COLOR) == -E2BIG,
	      "a colour more than fits");
	v[7].y = 0.1;
	CHECK(rd_mesh(f.c, v, nv, idx, 2, RD_TRIANGLE_STRIP, 0) == -E2BIG,
	      "float64 takes twice the bytes");
	v[7].y = 0;
	CHECK(rd_last_request(f.c) == before, "no request number used");
	CHECK(rd_mesh(f.c, v, nv, idx, 2, RD_TRIANGLE_STRIP, 0) == 0, "1 MiB mesh queued");
	pid = fork();
	if (pid == 0) {
		int ret;

		close(rd_fd(f.c));
		ret = read_largest(f.peer);

		free(v);
		_exit(ret);
	}
	CHECK(pid > 0 && rd_flush(f.c) == 0, "written");
	fixture_stop(&f);
	waitpid(pid, &status, 0);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0, "the peer read no 1 MiB mesh");
	free(v);
}

static void send_sync_done(int peer, uint32_t token)
{
	struct proto_sync_done s = {token};

	peer_send(peer, PROTO_SYNC_DONE, 0, &s, sizeof(s), NULL, 0);
}

/* A TRIANGLES event for request: n triangles whose coordinates count up from first. */
static void send_triangles(int peer, uint32_t request, uint32_t n, uint32_t total, bool last,
			   double first)
{
	struct proto_triangles t = {request, n, total, 0};
	double c[6 * 8];

	for (uint32_t i = 0; i < 6 * n; i++)
		c[i] = first + i;
	peer_send(peer, PROTO_TRIANGLES, last ? PROTO_TRIANGLES_LAST : 0, &t, sizeof(t), c,
		  n * 6 * sizeof(double));
}

static void test_tessellate_gathers_triangles(void)
{
	const struct rd_dpoint pts[5] = {{0, 0}, {10, 0}, {0, 10}, {1, 1}, {2, 10000030.5}};
	const uint32_t counts[2] = {3, 2};
	struct rd_triangle *tris = NULL;
	struct peer_fixture f;
	uint32_t n = 99;
	bool ok = true;

	if (!fixture_start(&f))
		return;
	/* TESSELLATE will be request 2: two triangles, then one, coordinates 0.25, 1.25 ... */
	send_triangles(f.peer, 2, 2, 3, false, 0.25);
	send_triangles(f.peer, 2, 1, 3, true, 12.25);
	CHECK(rd_tessellate(f.c, pts, counts, 2, &tris, &n, NULL) == 0 && n == 3 && tris,
	      "three triangles: %u", n);
	for (uint32_t i = 0; tris && i < 3; i++)
		ok = ok && tris[i].a.x == 0.25 + 6 * i && tris[i].a.y == 1.25 + 6 * i &&
		     tris[i].b.x == 2.25 + 6 * i && tris[i].b.y == 3.25 + 6 * i &&
		     tris[i].c.x == 4.25 + 6 * i && tris[i].c.y == 5.25 + 6 * i;
	CHECK(ok, "triangles in order, exact");
	free(tris);
	CHECK(peer_read(f.peer, buf, sizeof(buf), &f.r) == PROTO_ERR_NONE &&
		      f.r.opcode == PROTO_TESSELLATE && proto_request_f64(&f.r) &&
		      f.r.u.polygon.ncontours == 2 && f.r.u.polygon.counts[0] == 3 &&
		      f.r.u.polygon.counts[1] == 2 &&
		      proto_points_get(f.r.u.polygon.pts, true, 4).y == 10000030.5,
	      "the request: a float64 polygon");
	send_triangles(f.peer, 3, 0, 0, true, 0);
	CHECK(rd_tessellate(f.c, pts, counts, 1, &tris, &n, NULL) == 0 && n == 0 && !tris,
	      "no triangles");
	CHECK(peer_read(f.peer, buf, sizeof(buf), &f.r) == PROTO_ERR_NONE &&
		      f.r.opcode == PROTO_TESSELLATE && !proto_request_f64(&f.r),
	      "float32 when it holds the points");
	fixture_stop(&f);
}

static void test_tessellate_refused(void)
{
	const struct rd_dpoint pts[3] = {{0, 0}, {10, 0}, {0, NAN}};
	const uint32_t three = 3;
	struct proto_error_event e = {2, PROTO_ERR_BAD_VALUE, 24};
	struct rd_triangle *tris = (struct rd_triangle *)buf;
	struct peer_fixture f;
	struct rd_error err;
	uint32_t n = 5;

	if (!fixture_start(&f))
		return;
	peer_send(f.peer, PROTO_ERROR, 0, &e, sizeof(e), "polygon point not finite", 24);
	CHECK(rd_tessellate(f.c, pts, &three, 1, &tris, &n, &err) == -EINVAL,
	      "the refusal returned directly");
	CHECK(!tris && n == 0, "no triangles on error");
	CHECK(err.request == 2 && err.code == RD_REFUSED_VALUE &&
		      !strcmp(err.message, "polygon point not finite"),
	      "refusal described: %u %u %s", err.request, err.code, err.message);
	send_sync_done(f.peer, 3);
	CHECK(rd_sync(f.c, NULL) == 0, "and not again by rd_sync");
	CHECK(rd_tessellate(f.c, pts, &three, 1, NULL, &n, NULL) == -EINVAL, "NULL tris");
	CHECK(rd_tessellate(f.c, NULL, &three, 1, &tris, &n, NULL) == -EINVAL, "NULL points");
	CHECK(rd_last_request(f.c) == 3, "no request queued for bad arguments");
	fixture_stop(&f);
}

/* A tessellation answered by events that break the protocol: fatal. */
static void check_broken(void (*send)(int peer), const char *what)
{
	const struct rd_dpoint pts[3] = {{0, 0}, {10, 0}, {0, 10}};
	const uint32_t three = 3;
	struct rd_triangle *tris;
	struct peer_fixture f;
	uint32_t n;

	if (!fixture_start(&f))
		return;
	send(f.peer);
	CHECK(rd_tessellate(f.c, pts, &three, 1, &tris, &n, NULL) == -EPROTO && !tris && n == 0,
	      "%s", what);
	CHECK(rd_set_depth(f.c, false, RD_DEPTH_LESS, false) == -EPROTO, "%s: sticky", what);
	fixture_stop(&f);
}

static void send_wrong_request(int peer)
{
	send_triangles(peer, 7, 1, 1, true, 0);
}

static void send_changing_total(int peer)
{
	send_triangles(peer, 2, 1, 3, false, 0);
	send_triangles(peer, 2, 1, 2, true, 0);
}

static void send_too_few(int peer)
{
	send_triangles(peer, 2, 1, 3, false, 0);
	send_triangles(peer, 2, 1, 3, true, 0);
}

static void send_too_many(int peer)
{
	send_triangles(peer, 2, 2, 3, false, 0);
	send_triangles(peer, 2, 2, 3, true, 0);
}

static void send_unasked(int peer)
{
	send_triangles(peer, 2, 1, 1, true, 0);
	send_triangles(peer, 2, 1, 1, true, 0);
}

static void test_tessellate_broken_answers_are_fatal(void)
{
	check_broken(send_wrong_request, "another request's triangles");
	check_broken(send_changing_total, "a total that changes");
	check_broken(send_too_few, "last event before the total");
	check_broken(send_too_many, "more than the total");
}

/* Triangles after the answer is complete are unasked for: fatal at the next read. */
static void test_triangles_unasked_for(void)
{
	const struct rd_dpoint pts[3] = {{0, 0}, {10, 0}, {0, 10}};
	const uint32_t three = 3;
	struct rd_triangle *tris;
	struct peer_fixture f;
	uint32_t n;

	if (!fixture_start(&f))
		return;
	send_unasked(f.peer);
	CHECK(rd_tessellate(f.c, pts, &three, 1, &tris, &n, NULL) == 0 && n == 1,
	      "the answer taken");
	free(tris);
	CHECK(rd_dispatch(f.c) == -EPROTO, "the second answer is not asked for");
	fixture_stop(&f);
}

int main(void)
{
	RUN(test_depth_and_method_calls);
	RUN(test_mesh_sends_what_it_is_given);
	RUN(test_mesh_picks_index_size_and_encoding);
	RUN(test_mesh_wire_bytes);
	RUN(test_mesh_bad_arguments_queue_nothing);
	RUN(test_mesh_of_the_limit_is_sent_and_more_refused);
	RUN(test_tessellate_gathers_triangles);
	RUN(test_tessellate_refused);
	RUN(test_tessellate_broken_answers_are_fatal);
	RUN(test_triangles_unasked_for);
	return check_done();
}
