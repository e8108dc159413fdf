// SPDX-License-Identifier: MIT
/*
 * proto: MESH, SET_DEPTH, CLEAR_DEPTH, FREE_BUFFERS, SET_FILL_METHOD,
 * TESSELLATE and the TRIANGLES event. Meshes are written here byte by byte
 * from proto.h's layout (not by any encoder under test), in every
 * combination of attributes, both encodings and every index size, and read
 * back through proto_vertex_get() and proto_index_get(); each refusal
 * proto.h names is crafted once and must come with a reason. Messages are
 * decoded from exact-size heap copies so that sanitizers catch any read
 * past their end.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "proto.h"

static uint32_t buf[PROTO_MAX_MESSAGE / 4];

/* A mesh as the tests describe it; vertices carry every attribute, attrs picks. */
struct mesh_spec {
	uint16_t attrs;
	uint8_t topology;
	uint8_t index_size;	/* 0: no index array */
	bool f64;
	uint32_t nvertices, nindices;
	const struct proto_vertex64 *v;
	const uint32_t *idx;
};

static size_t put(uint8_t *dst, const void *src, size_t n)
{
	memcpy(dst, src, n);
	return n;
}

static size_t put_coord(uint8_t *dst, double d, bool f64)
{
	float f = (float)d;

	return f64 ? put(dst, &d, 8) : put(dst, &f, 4);
}

/* The tail of a MESH message (vertices, indices, padding): its length. */
static size_t mesh_tail(uint8_t *t, const struct mesh_spec *s)
{
	size_t off = 0;

	for (uint32_t i = 0; i < s->nvertices; i++) {
		const struct proto_vertex64 *v = &s->v[i];

		off += put_coord(t + off, v->x, s->f64);
		off += put_coord(t + off, v->y, s->f64);
		if (s->attrs & PROTO_VERTEX_Z)
			off += put_coord(t + off, v->z, s->f64);
		if (s->attrs & PROTO_VERTEX_W)
			off += put_coord(t + off, v->w, s->f64);
		if (s->attrs & PROTO_VERTEX_UV) {
			off += put_coord(t + off, v->u, s->f64);
			off += put_coord(t + off, v->v, s->f64);
		}
		if (s->attrs & PROTO_VERTEX_COLOR)
			off += put(t + off, &v->color, 4);
	}
	for (uint32_t i = 0; i < s->nindices; i++) {
		uint16_t s16 = (uint16_t)s->idx[i];

		off += s->index_size == 2 ? put(t + off, &s16, 2) : put(t + off, &s->idx[i], 4);
	}
	while (off % 4)
		t[off++] = 0;
	return off;
}

/* Encode s into buf, tail_delta bytes more (or fewer) than it needs: the message length. */
static size_t mesh_msg(const struct mesh_spec *s, long tail_delta)
{
	static uint8_t tail[PROTO_MAX_MESSAGE];
	struct proto_mesh h = {s->nvertices, s->nindices, s->attrs, s->topology, s->index_size};
	size_t n = mesh_tail(tail, s);

	if (tail_delta > 0)
		memset(tail + n, 0, (size_t)tail_delta);
	return proto_encode(buf, sizeof(buf), PROTO_MESH, s->f64 ? PROTO_F64 : 0, &h, sizeof(h),
			    tail, (size_t)((long)n + tail_delta));
}

/* Decode len bytes of buf from a heap copy offset bytes past an 8-aligned address. */
static enum proto_error decode_at(size_t len, size_t offset, struct proto_request *r,
				  uint8_t **copy, const char **why)
{
	enum proto_error e;

	*copy = malloc(len + 8);
	memcpy(*copy + offset, buf, len);
	*why = NULL;
	e = proto_decode_request(*copy + offset, len, r, why);
	if (e != PROTO_ERR_NONE && (!*why || !**why))
		e = PROTO_ERR_COUNT;	/* every refusal must say why */
	return e;
}

/* Decode and free: the error, and *why has the reason (static text, outlives the copy). */
static enum proto_error decode_why(size_t len, const char **why)
{
	struct proto_request r;
	uint8_t *copy;
	enum proto_error e = decode_at(len, 0, &r, &copy, why);

	free(copy);
	return e;
}

static enum proto_error decode_len(size_t len)
{
	const char *why;

	return decode_why(len, &why);
}

/* Six vertices with every attribute distinct, float32-exact except where f64 matters. */
static const struct proto_vertex64 six[6] = {
	{0.5, 1.5, 0.25, 1, 0, 0, 0xff102030},
	{100.25, 2, -3, 2, 1, 0, 0x80405060},
	{3, 200.75, 1e30, 0.5, 0, 1, 0x00708090},
	{10000030.5, -7, 0.1, 4, 0.125, 0.875, 0xffffffff},
	{-1e15 - 0.125, 1e-300, 5, 1e-3, -2, 3, 0},
	{2.5, 3.0000001, -0.0, 8, 1e300, -1e300, 0x12345678},
};

/* What vertex v decodes to with attrs and an encoding: absent attributes at their defaults. */
static struct proto_vertex64 expect(const struct proto_vertex64 *v, uint16_t attrs, bool f64)
{
	struct proto_vertex64 e = {v->x, v->y, 0, 1, 0, 0, 0};

	if (attrs & PROTO_VERTEX_Z)
		e.z = v->z;
	if (attrs & PROTO_VERTEX_W)
		e.w = v->w;
	if (attrs & PROTO_VERTEX_UV) {
		e.u = v->u;
		e.v = v->v;
	}
	if (attrs & PROTO_VERTEX_COLOR)
		e.color = v->color;
	if (!f64) {
		e.x = (float)e.x;
		e.y = (float)e.y;
		e.z = (float)e.z;
		e.w = (float)e.w;
		e.u = (float)e.u;
		e.v = (float)e.v;
	}
	return e;
}

static bool same_vertex(struct proto_vertex64 a, struct proto_vertex64 b)
{
	return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w && a.u == b.u &&
	       a.v == b.v && signbit(a.z) == signbit(b.z) && a.color == b.color;
}

/*
 * Vertices of the round trip: float32 would narrow the last two out of
 * float's range, so it has four with indices; without indices, a list of 3.
 */
static uint32_t vertices_for(bool f64, uint8_t isz)
{
	return !isz ? 3 : f64 ? 6 : 4;
}

static void check_mesh_round_trip(uint16_t attrs, bool f64, uint8_t isz)
{
	static const uint32_t idx[6] = {3, 0, 1, 2, 2, 1};
	struct mesh_spec s = {attrs, PROTO_TOPO_LIST, isz, f64, vertices_for(f64, isz),
			      isz ? 6 : 0, six, idx};
	size_t len = mesh_msg(&s, 0);

	for (size_t off = 0; off <= 4; off += 4) {
		struct proto_request r;
		const char *why;
		uint8_t *copy;
		enum proto_error e = decode_at(len, off, &r, &copy, &why);
		size_t bad = 0;

		CHECK(e == PROTO_ERR_NONE, "attrs %#x f64 %d isz %u: %s (%s)", attrs, f64, isz,
		      proto_error_name(e), e ? why : "");
		if (e != PROTO_ERR_NONE) {
			free(copy);
			continue;
		}
		CHECK(r.opcode == PROTO_MESH && r.u.mesh.m.nvertices == s.nvertices &&
			      r.u.mesh.m.nindices == s.nindices && r.u.mesh.m.attrs == attrs &&
			      r.u.mesh.m.index_size == isz && proto_request_f64(&r) == f64,
		      "attrs %#x f64 %d isz %u: header", attrs, f64, isz);
		CHECK((r.u.mesh.indices == NULL) == (isz == 0), "index array present iff indices");
		for (uint32_t i = 0; i < s.nvertices; i++)
			bad += !same_vertex(proto_vertex_get(&r, i), expect(&six[i], attrs, f64)) ;
		for (uint32_t i = 0; i < (isz ? s.nindices : s.nvertices); i++)
			bad += proto_index_get(&r, i) != (isz ? idx[i] : i);
		CHECK(bad == 0, "attrs %#x f64 %d isz %u at +%zu: %zu values differ", attrs, f64,
		      isz, off, bad);
		free(copy);
	}
}

/* Every attribute combination, both encodings, u16, u32 and no indices, at both alignments. */
static void test_mesh_round_trip(void)
{
	static const uint8_t sizes[3] = {0, 2, 4};

	for (uint16_t attrs = 0; attrs <= PROTO_VERTEX_ALL; attrs++)
		for (int f64 = 0; f64 < 2; f64++)
			for (int k = 0; k < 3; k++)
				check_mesh_round_trip(attrs, f64, sizes[k]);
}

/* One vertex x y z w u v colour and a u16 index array of three, byte for byte. */
static void test_mesh_matches_hand_built_bytes(void)
{
	static const uint8_t want[] = {
		18, 0, 0, 0, 56, 0, 0, 0,			/* MESH, flags 0, size 56 */
		1, 0, 0, 0, 3, 0, 0, 0, 0xf, 0, 1, 2,		/* nv 1, ni 3, attrs, strip, u16 */
		0, 0, 0x80, 0x3f, 0, 0, 0, 0x40,		/* x 1, y 2 */
		0, 0, 0, 0xbf, 0, 0, 0x80, 0x40,		/* z -0.5, w 4 */
		0, 0, 0, 0, 0, 0, 0x80, 0x3f,			/* u 0, v 1 */
		0x44, 0x33, 0x22, 0x11,				/* colour 0x11223344 */
		0, 0, 0, 0, 0, 0, 0, 0,				/* three u16 0, padding */
	};
	const struct proto_vertex64 v = {1, 2, -0.5, 4, 0, 1, 0x11223344};
	struct mesh_spec s = {PROTO_VERTEX_ALL, PROTO_TOPO_STRIP, 2, false, 1, 3, &v,
			      (const uint32_t[3]){0, 0, 0}};
	size_t len = mesh_msg(&s, 0);

	CHECK(len == sizeof(want) && !memcmp(buf, want, sizeof(want)), "len %zu or bytes differ",
	      len);
	CHECK(decode_len(len) == PROTO_ERR_NONE, "decodes");
}

/* proto_vertex_put writes the bytes this file lays out by hand, proto_vertex_size of them. */
static void test_vertex_put_matches_the_layout(void)
{
	for (uint16_t attrs = 0; attrs <= PROTO_VERTEX_ALL; attrs++) {
		for (int f64 = 0; f64 < 2; f64++) {
			struct mesh_spec s = {attrs, PROTO_TOPO_LIST, 0, f64, 1, 0, &six[3], NULL};
			uint8_t want[64], got[64];
			size_t n = mesh_tail(want, &s);
			uint8_t *end = proto_vertex_put(got, &six[3], attrs, f64);

			CHECK(end - got == (ptrdiff_t)proto_vertex_size(attrs, f64) &&
				      (size_t)(end - got) == n && !memcmp(got, want, n),
			      "attrs %#x f64 %d: %td bytes", attrs, f64, end - got);
		}
	}
}

/* The largest u16 index addresses vertex 65535 of 65536. */
static void test_mesh_u16_index_at_its_limit(void)
{
	static struct proto_vertex64 v[65536];
	const uint32_t idx[3] = {0, 65535, 1};
	struct mesh_spec s = {0, PROTO_TOPO_LIST, 2, false, 65536, 3, v, idx};
	struct proto_request r;
	const char *why;
	uint8_t *copy;

	for (uint32_t i = 0; i < 65536; i++)
		v[i] = (struct proto_vertex64){i % 256, i / 256, 0, 1, 0, 0, 0};
	CHECK(decode_at(mesh_msg(&s, 0), 0, &r, &copy, &why) == PROTO_ERR_NONE, "decodes");
	CHECK(proto_index_get(&r, 1) == 65535 && proto_vertex_get(&r, 65535).x == 255 &&
		      proto_vertex_get(&r, 65535).y == 255,
	      "the last vertex through the largest index");
	free(copy);
}

/* The refusal of a mesh and whether its reason mentions word. */
static void check_refused(const struct mesh_spec *s, long delta, enum proto_error want,
			  const char *word, const char *what)
{
	const char *why;
	enum proto_error e = decode_why(mesh_msg(s, delta), &why);

	CHECK(e == want, "%s: %s, not %s", what, proto_error_name(e), proto_error_name(want));
	CHECK(e != want || strstr(why, word), "%s: reason \"%s\" lacks \"%s\"", what, why, word);
}

static void test_mesh_refuses_bad_headers(void)
{
	const uint32_t idx[3] = {0, 1, 2};
	struct mesh_spec s = {0, PROTO_TOPO_LIST, 0, false, 3, 0, six, idx};
	struct proto_mesh h = {0};

	s.attrs = 0x10;
	check_refused(&s, 0, PROTO_ERR_BAD_VALUE, "attribute", "attrs bit 4");
	s.attrs = 0x8000;
	check_refused(&s, 0, PROTO_ERR_BAD_VALUE, "attribute", "attrs bit 15");
	s.attrs = 0;
	s.topology = PROTO_TOPO_COUNT;
	check_refused(&s, 0, PROTO_ERR_BAD_VALUE, "topology", "topology 3");
	s.topology = 0xff;
	check_refused(&s, 0, PROTO_ERR_BAD_VALUE, "topology", "topology 255");
	s.topology = PROTO_TOPO_LIST;
	s.index_size = 2;
	check_refused(&s, 0, PROTO_ERR_BAD_VALUE, "index size", "index size 2 without indices");
	s.nindices = 3;
	for (uint8_t isz = 0; isz < 9; isz++) {
		if (isz == 2 || isz == 4)
			continue;
		s.index_size = isz == 0 ? 0 : isz;
		s.nindices = 3;
		/* written as u32 indices; the size is refused before the length is looked at */
		h = (struct proto_mesh){3, 3, 0, PROTO_TOPO_LIST, isz};
		CHECK(proto_encode(buf, sizeof(buf), PROTO_MESH, 0, &h, sizeof(h), NULL, 0) &&
			      decode_len(proto_message_size(sizeof(h), 0)) == PROTO_ERR_BAD_VALUE,
		      "index size %u with indices", isz);
	}
	s.index_size = 0;
	s.nindices = 0;
	for (uint16_t flags = 1; flags; flags <<= 1) {
		struct proto_mesh m = {0};
		size_t len = proto_encode(buf, sizeof(buf), PROTO_MESH, flags, &m, sizeof(m),
					  NULL, 0);

		CHECK(decode_len(len) == (flags == PROTO_F64 ? PROTO_ERR_NONE : PROTO_ERR_BAD_VALUE),
		      "flags %#x on an empty mesh", flags);
	}
	CHECK(proto_encode(buf, sizeof(buf), PROTO_MESH, 0, &h, 8, NULL, 0) &&
		      decode_len(16) == PROTO_ERR_BAD_SIZE,
	      "payload shorter than the mesh header");
}

/* Counts that do not match the payload, in both encodings and with every index size. */
static void test_mesh_refuses_counts_that_do_not_match(void)
{
	static const uint32_t idx[6] = {0, 1, 2, 2, 1, 0};
	static const uint8_t sizes[3] = {0, 2, 4};

	for (int f64 = 0; f64 < 2; f64++) {
		for (int k = 0; k < 3; k++) {
			struct mesh_spec s = {PROTO_VERTEX_COLOR | PROTO_VERTEX_Z, PROTO_TOPO_STRIP,
					      sizes[k], f64, 3, sizes[k] ? 5 : 0, six, idx};
			struct proto_mesh h = {UINT32_MAX, 0, 0, PROTO_TOPO_STRIP, 0};

			CHECK(decode_len(mesh_msg(&s, 0)) == PROTO_ERR_NONE, "f64 %d isz %u: valid",
			      f64, sizes[k]);
			check_refused(&s, 4, PROTO_ERR_BAD_SIZE, "count", "4 bytes too many");
			check_refused(&s, -4, PROTO_ERR_BAD_SIZE, "count", "4 bytes too few");
			check_refused(&s, 8 * 5, PROTO_ERR_BAD_SIZE, "count", "a vertex too many");
			s.nvertices = 2;
			s.nindices = s.nindices ? 3 : 0;
			check_refused(&s, -(long)mesh_tail((uint8_t[256]){0}, &s),
				      PROTO_ERR_BAD_SIZE, "count", "no data at all");
			/* 2^32 - 1 vertices, which wraps a 32-bit byte count */
			h.index_size = 0;
			CHECK(decode_len(proto_encode(buf, sizeof(buf), PROTO_MESH, 0, &h, sizeof(h),
						      NULL, 0)) == PROTO_ERR_BAD_SIZE,
			      "2^32 - 1 vertices");
			h = (struct proto_mesh){0, UINT32_MAX, 0, PROTO_TOPO_STRIP, 4};
			CHECK(decode_len(proto_encode(buf, sizeof(buf), PROTO_MESH, 0, &h, sizeof(h),
						      NULL, 0)) == PROTO_ERR_BAD_SIZE,
			      "2^32 - 1 indices");
		}
	}
}

/* A u16 index array of odd length needs its two bytes of padding. */
static void test_mesh_u16_padding_counts(void)
{
	static const uint32_t idx[3] = {0, 1, 2};
	struct mesh_spec s = {0, PROTO_TOPO_LIST, 2, false, 3, 3, six, idx};
	struct proto_mesh h = {3, 3, 0, PROTO_TOPO_LIST, 2};
	uint8_t tail[64];
	size_t n = mesh_tail(tail, &s);

	CHECK(n == 3 * 8 + 8, "three u16 and padding: %zu bytes", n);
	CHECK(decode_len(mesh_msg(&s, 0)) == PROTO_ERR_NONE, "padded to 4");
	/* the same bytes with the header claiming the unpadded length is no message */
	CHECK(proto_encode(buf, sizeof(buf), PROTO_MESH, 0, &h, sizeof(h), tail, n - 4) &&
		      decode_len(8 + 12 + n - 4) == PROTO_ERR_BAD_SIZE,
	      "padding cut off");
}

static void test_mesh_refuses_list_counts(void)
{
	static const uint32_t idx[6] = {0, 1, 2, 2, 1, 0};
	struct mesh_spec s = {0, PROTO_TOPO_LIST, 0, false, 4, 0, six, idx};

	check_refused(&s, 0, PROTO_ERR_BAD_VALUE, "multiple of 3", "a list of 4 vertices");
	s.nvertices = 3;
	s.index_size = 4;
	s.nindices = 5;
	check_refused(&s, 0, PROTO_ERR_BAD_VALUE, "multiple of 3", "a list of 5 indices");
	s.nindices = 6;
	CHECK(decode_len(mesh_msg(&s, 0)) == PROTO_ERR_NONE, "a list of 6 indices");
	for (uint8_t topo = PROTO_TOPO_STRIP; topo <= PROTO_TOPO_FAN; topo++) {
		s.topology = topo;
		for (uint32_t n = 0; n < 6; n++) {
			s.nindices = n;
			s.index_size = n ? 2 : 0;
			CHECK(decode_len(mesh_msg(&s, 0)) == PROTO_ERR_NONE,
			      "topology %u with %u indices", topo, n);
		}
	}
}

static void test_mesh_refuses_indices_out_of_range(void)
{
	uint32_t idx[6] = {0, 1, 2, 2, 1, 0};
	struct mesh_spec s = {0, PROTO_TOPO_LIST, 2, false, 3, 6, six, idx};

	for (uint8_t isz = 2; isz <= 4; isz += 2) {
		s.index_size = isz;
		idx[4] = 3;
		check_refused(&s, 0, PROTO_ERR_BAD_VALUE, "index", "index == nvertices");
		idx[4] = isz == 2 ? 0xffff : UINT32_MAX;
		check_refused(&s, 0, PROTO_ERR_BAD_VALUE, "index", "largest index");
		idx[4] = 2;
		CHECK(decode_len(mesh_msg(&s, 0)) == PROTO_ERR_NONE, "index nvertices - 1");
	}
	s.nvertices = 0;
	check_refused(&s, 0, PROTO_ERR_BAD_VALUE, "index", "indices without vertices");
	s.nindices = 0;
	s.index_size = 0;
	CHECK(decode_len(mesh_msg(&s, 0)) == PROTO_ERR_NONE, "an empty mesh");
}

/* Coordinate c of v: x, y, z, w, u, v. */
static double *coord(struct proto_vertex64 *v, int c)
{
	double *const c6[6] = {&v->x, &v->y, &v->z, &v->w, &v->u, &v->v};

	return c6[c];
}

/* NaN, Inf and -Inf in each coordinate a vertex carries; w of 0, below and NaN. */
static void test_mesh_refuses_bad_coordinates(void)
{
	const double bad[3] = {NAN, INFINITY, -INFINITY};

	for (int f64 = 0; f64 < 2; f64++) {
		for (int c = 0; c < 6; c++) {
			for (int k = 0; k < 3; k++) {
				struct proto_vertex64 v[3] = {six[0], six[1], six[2]};
				struct mesh_spec s = {PROTO_VERTEX_ALL, PROTO_TOPO_LIST, 0, f64, 3, 0,
						      v, NULL};

				*coord(&v[2], c) = bad[k];
				check_refused(&s, 0, PROTO_ERR_BAD_VALUE, "finite",
					      "a coordinate not finite");
				/* a coordinate the mesh does not carry is not looked at */
				s.attrs = 0;
				CHECK(decode_len(mesh_msg(&s, 0)) == (c < 2 ? PROTO_ERR_BAD_VALUE
									    : PROTO_ERR_NONE),
				      "f64 %d coordinate %d without attributes", f64, c);
			}
		}
		for (int k = 0; k < 3; k++) {
			struct proto_vertex64 v[3] = {six[0], six[1], six[2]};
			struct mesh_spec s = {PROTO_VERTEX_W, PROTO_TOPO_LIST, 0, f64, 3, 0, v, NULL};

			v[1].w = (double[3]){0, -1, -0.0}[k];
			check_refused(&s, 0, PROTO_ERR_BAD_VALUE, "w <= 0", "w <= 0");
			v[1].w = f64 ? 1e-300 : FLT_MIN;
			CHECK(decode_len(mesh_msg(&s, 0)) == PROTO_ERR_NONE, "the least w > 0");
		}
	}
}

static enum proto_error decode_fixed(uint16_t op, const void *p, size_t n, const char **why)
{
	return decode_why(proto_encode(buf, sizeof(buf), op, 0, p, n, NULL, 0), why);
}

static void test_depth_requests(void)
{
	const char *why;

	for (uint32_t e = 0; e < 3; e++) {
		for (uint32_t f = 0; f <= PROTO_DEPTH_FUNC_COUNT; f++) {
			for (uint32_t w = 0; w < 3; w++) {
				struct proto_set_depth d = {e, f, w};
				struct proto_request r;
				uint8_t *copy;
				bool ok = e < 2 && f < PROTO_DEPTH_FUNC_COUNT && w < 2;
				size_t len = proto_encode(buf, sizeof(buf), PROTO_SET_DEPTH, 0, &d,
							  sizeof(d), NULL, 0);
				enum proto_error got = decode_at(len, 0, &r, &copy, &why);

				CHECK(got == (ok ? PROTO_ERR_NONE : PROTO_ERR_BAD_VALUE),
				      "set_depth %u %u %u: %s", e, f, w, proto_error_name(got));
				CHECK(!ok || !memcmp(&r.u.set_depth, &d, sizeof(d)), "fields");
				CHECK(ok || strstr(why, "depth"), "reason \"%s\"", why);
				free(copy);
			}
		}
	}
	CHECK(decode_fixed(PROTO_SET_DEPTH, (uint32_t[4]){0}, 16, &why) == PROTO_ERR_BAD_SIZE,
	      "set_depth 16 bytes");
	CHECK(decode_fixed(PROTO_SET_DEPTH, (uint32_t[4]){0}, 8, &why) == PROTO_ERR_BAD_SIZE,
	      "set_depth 8 bytes");
	for (int k = 0; k < 5; k++) {
		float z = (float[5]){0, -0.0f, FLT_MAX, -FLT_MAX, 1e-45f}[k];

		CHECK(decode_fixed(PROTO_CLEAR_DEPTH, &z, 4, &why) == PROTO_ERR_NONE,
		      "clear_depth %g", z);
	}
	for (int k = 0; k < 3; k++) {
		float z = (float[3]){NAN, INFINITY, -INFINITY}[k];

		CHECK(decode_fixed(PROTO_CLEAR_DEPTH, &z, 4, &why) == PROTO_ERR_BAD_VALUE &&
			      strstr(why, "finite"),
		      "clear_depth %g", z);
	}
	for (uint32_t bit = 0; bit < 32; bit++) {
		uint32_t b = 1u << bit;

		CHECK(decode_fixed(PROTO_FREE_BUFFERS, &b, 4, &why) ==
			      (b & PROTO_BUFFER_ALL ? PROTO_ERR_NONE : PROTO_ERR_BAD_VALUE),
		      "free_buffers %#x", b);
	}
	CHECK(decode_fixed(PROTO_FREE_BUFFERS, (uint32_t[1]){0}, 4, &why) == PROTO_ERR_NONE,
	      "free_buffers 0");
}

static void test_fill_method(void)
{
	const char *why;

	for (uint32_t m = 0; m <= PROTO_METHOD_COUNT + 1; m++)
		CHECK(decode_fixed(PROTO_SET_FILL_METHOD, &m, 4, &why) ==
			      (m < PROTO_METHOD_COUNT ? PROTO_ERR_NONE : PROTO_ERR_BAD_VALUE),
		      "method %u", m);
	CHECK(strstr(why, "method"), "reason \"%s\"", why);
	CHECK(decode_fixed(PROTO_SET_FILL_METHOD, (uint32_t[1]){UINT32_MAX}, 4, &why) ==
		      PROTO_ERR_BAD_VALUE,
	      "method 2^32 - 1");
}

/* TESSELLATE: POLYGON's layout in both encodings. */
static void test_tessellate(void)
{
	const double pts[5][2] = {{0, 0}, {10000030.5, 0}, {0, 10}, {1, 1}, {2, 1e15 + 0.375}};
	const uint32_t counts[2] = {3, 2};
	uint8_t tail[256];

	for (int f64 = 0; f64 < 2; f64++) {
		size_t off = put(tail, counts, 8);
		struct proto_request r;
		const char *why;
		uint8_t *copy;
		size_t len, bad = 0;
		uint32_t nc = 2;

		for (int i = 0; i < 5; i++) {
			off += put_coord(tail + off, pts[i][0], f64);
			off += put_coord(tail + off, pts[i][1], f64);
		}
		len = proto_encode(buf, sizeof(buf), PROTO_TESSELLATE, f64 ? PROTO_F64 : 0, &nc, 4,
				   tail, off);
		CHECK(decode_at(len, 4, &r, &copy, &why) == PROTO_ERR_NONE, "f64 %d decodes", f64);
		CHECK(r.opcode == PROTO_TESSELLATE && r.u.polygon.ncontours == 2 &&
			      r.u.polygon.npoints == 5 && r.u.polygon.counts[1] == 2,
		      "f64 %d counts", f64);
		for (size_t i = 0; i < 5; i++) {
			struct proto_point64 p = proto_points_get(r.u.polygon.pts, f64, i);
			double x = f64 ? pts[i][0] : (float)pts[i][0];
			double y = f64 ? pts[i][1] : (float)pts[i][1];

			bad += p.x != x || p.y != y;
		}
		CHECK(bad == 0, "f64 %d: %zu points differ", f64, bad);
		free(copy);
		CHECK(decode_len(len - 4) == PROTO_ERR_BAD_SIZE, "f64 %d: cut short", f64);
		memcpy(tail + off - (f64 ? 8 : 4), &(double){NAN}, f64 ? 8 : 0);
		memcpy(tail + off - 4, &(float){NAN}, f64 ? 0 : 4);
		len = proto_encode(buf, sizeof(buf), PROTO_TESSELLATE, f64 ? PROTO_F64 : 0, &nc, 4,
				   tail, off);
		CHECK(decode_why(len, &why) == PROTO_ERR_BAD_VALUE && strstr(why, "finite"),
		      "f64 %d: NaN", f64);
	}
	CHECK(proto_encode(buf, sizeof(buf), PROTO_TESSELLATE, 1, (uint32_t[1]){0}, 4, NULL, 0) &&
		      decode_len(12) == PROTO_ERR_BAD_VALUE,
	      "flag 1");
	CHECK(proto_encode(buf, sizeof(buf), PROTO_TESSELLATE, 0,
			   (uint32_t[1]){PROTO_MAX_CONTOURS + 1}, 4, NULL, 0) &&
		      decode_len(12) == PROTO_ERR_LIMIT,
	      "too many contours");
}

/* A TRIANGLES event of n triangles whose coordinates are 0.5, 1.5, ... */
static size_t triangles_msg(uint16_t flags, struct proto_triangles t, uint32_t n)
{
	static double c[6 * 16];

	for (uint32_t i = 0; i < 6 * n; i++)
		c[i] = i + 0.5;
	return proto_encode(buf, sizeof(buf), PROTO_TRIANGLES, flags, &t, sizeof(t), c,
			    n * 6 * sizeof(double));
}

static int decode_event_len(size_t len, struct proto_event *ev, uint8_t **copy)
{
	*copy = malloc(len + 4);
	memcpy(*copy + 4, buf, len);
	return proto_decode_event(*copy + 4, len, ev);
}

static void test_triangles_event(void)
{
	struct proto_triangles t = {7, 3, 5, 0};
	struct proto_event ev;
	uint8_t *copy;
	size_t len = triangles_msg(PROTO_TRIANGLES_LAST, t, 3), bad = 0;

	CHECK(len == 8 + 16 + 3 * 48, "len %zu", len);
	CHECK(decode_event_len(len, &ev, &copy) == 0, "decodes");
	CHECK(ev.opcode == PROTO_TRIANGLES && ev.flags == PROTO_TRIANGLES_LAST &&
		      !memcmp(&ev.u.triangles.t, &t, sizeof(t)),
	      "fields");
	for (uint32_t i = 0; i < 18; i++) {
		double d;

		memcpy(&d, ev.u.triangles.coords + 8 * i, 8);
		bad += d != i + 0.5;
	}
	CHECK(bad == 0, "%zu coordinates differ", bad);
	free(copy);
	for (size_t k = 0; k < len; k++) {
		CHECK(decode_event_len(k, &ev, &copy) == -EPROTO, "cut at %zu", k);
		free(copy);
	}
	t.count = 0;
	t.total = 0;
	CHECK(decode_event_len(triangles_msg(PROTO_TRIANGLES_LAST, t, 0), &ev, &copy) == 0 &&
		      ev.u.triangles.t.count == 0,
	      "an empty tessellation");
	free(copy);
	t.count = 2;
	CHECK(decode_event_len(triangles_msg(0, t, 3), &ev, &copy) == -EPROTO, "count 2, 3 sent");
	free(copy);
	t.count = 3;
	t.total = 2;
	CHECK(decode_event_len(triangles_msg(0, t, 3), &ev, &copy) == -EPROTO, "count > total");
	free(copy);
	t.total = 3;
	CHECK(decode_event_len(triangles_msg(2, t, 3), &ev, &copy) == -EPROTO, "flag 2");
	free(copy);
	t.count = UINT32_MAX;
	t.total = UINT32_MAX;
	CHECK(decode_event_len(triangles_msg(0, t, 0), &ev, &copy) == -EPROTO, "count 2^32 - 1");
	free(copy);
}

int main(void)
{
	RUN(test_mesh_round_trip);
	RUN(test_mesh_matches_hand_built_bytes);
	RUN(test_vertex_put_matches_the_layout);
	RUN(test_mesh_u16_index_at_its_limit);
	RUN(test_mesh_refuses_bad_headers);
	RUN(test_mesh_refuses_counts_that_do_not_match);
	RUN(test_mesh_u16_padding_counts);
	RUN(test_mesh_refuses_list_counts);
	RUN(test_mesh_refuses_indices_out_of_range);
	RUN(test_mesh_refuses_bad_coordinates);
	RUN(test_depth_requests);
	RUN(test_fill_method);
	RUN(test_tessellate);
	RUN(test_triangles_event);
	return check_done();
}
