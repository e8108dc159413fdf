// SPDX-License-Identifier: MIT
/*
 * proto: round trips of every message, one crafted message per rejection
 * reason, and truncation of every message at every byte. Each message is
 * decoded from an exact-size heap copy so that sanitizers catch any read
 * past its end.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "proto.h"

#define MAXMSG 4096

struct msg {
	uint32_t buf[MAXMSG / 4];
	size_t len;
};

static struct msg make(uint16_t op, uint16_t flags, const void *payload,
		       size_t plen, const void *tail, size_t tlen)
{
	struct msg m;

	m.len = proto_encode(m.buf, sizeof(m.buf), op, flags, payload, plen, tail, tlen);
	return m;
}

/* Decode from an exact-size heap copy; req must outlive nothing (pointers into the copy are not used after). */
static enum proto_error decode_copy(const void *bytes, size_t len,
				    struct proto_request *req)
{
	const char *why = NULL;
	enum proto_error e;
	void *copy = malloc(len ? len : 1);

	memcpy(copy, bytes, len);
	e = proto_decode_request(copy, len, req, &why);
	if (e != PROTO_ERR_NONE && (!why || !*why))
		e = PROTO_ERR_COUNT;	/* every rejection must say why */
	free(copy);
	return e;
}

static void set_size(struct msg *m, uint32_t size)
{
	memcpy((uint8_t *)m->buf + 4, &size, 4);
}

static enum proto_error decode(struct msg *m, struct proto_request *req)
{
	const char *why;

	return proto_decode_request(m->buf, m->len, req, &why);
}

static void test_encode_matches_hand_built_bytes(void)
{
	/* LINE (8), flags 0, size 24, then 1.0f 2.0f -0.5f 1e10f */
	static const uint8_t want[24] = {
		8, 0, 0, 0, 24, 0, 0, 0,
		0x00, 0x00, 0x80, 0x3f, 0x00, 0x00, 0x00, 0x40,
		0x00, 0x00, 0x00, 0xbf, 0xf9, 0x02, 0x15, 0x50,
	};
	struct proto_line l = { { 1.0f, 2.0f }, { -0.5f, 1e10f } };
	struct msg m = make(PROTO_LINE, 0, &l, sizeof(l), NULL, 0);

	CHECK(m.len == 24, "len %zu", m.len);
	CHECK(!memcmp(m.buf, want, 24), "bytes differ");
}

static void test_encode_pads_tail_with_zeros(void)
{
	struct proto_error_event e = { 7, PROTO_ERR_BAD_VALUE, 5 };
	uint8_t b[64];
	size_t len;

	memset(b, 0xaa, sizeof(b));
	len = proto_encode(b, sizeof(b), PROTO_ERROR, 0, &e, sizeof(e), "hello", 5);
	CHECK(len == 28, "len %zu", len);
	CHECK(!memcmp(b + 20, "hello\0\0\0", 8), "text or padding wrong");
	CHECK(b[28] == 0xaa, "wrote past the message");
}

static void test_encode_refuses_what_does_not_fit(void)
{
	static uint8_t src[PROTO_MAX_MESSAGE], dst[PROTO_MAX_MESSAGE];

	CHECK(proto_encode(dst, 15, PROTO_LINE, 0, src, 8, NULL, 0) == 0, "cap 15 < 16");
	CHECK(proto_encode(dst, 16, PROTO_LINE, 0, src, 8, NULL, 0) == 16, "cap 16 fits");
	CHECK(proto_encode(dst, sizeof(dst), PROTO_POLYLINE, 0, src, 4, src,
			   PROTO_MAX_MESSAGE - 12) == PROTO_MAX_MESSAGE, "exactly the maximum");
	CHECK(proto_encode(dst, sizeof(dst), PROTO_POLYLINE, 0, src, 4, src,
			   PROTO_MAX_MESSAGE - 11) == 0, "over the maximum");
	CHECK(proto_encode(dst, sizeof(dst), PROTO_POLYLINE, 0, src, 4, src,
			   SIZE_MAX - 2) == 0, "overflowing tail");
}

static void test_check_header(void)
{
	struct proto_header h = { PROTO_LINE, 0, 8 };

	CHECK(proto_check_header(&h) == 0, "8 is fine");
	h.size = 4;
	CHECK(proto_check_header(&h) == -EPROTO, "4 < header");
	h.size = 14;
	CHECK(proto_check_header(&h) == -EPROTO, "not a multiple of 4");
	h.size = PROTO_MAX_MESSAGE;
	CHECK(proto_check_header(&h) == 0, "the maximum is allowed");
	h.size = PROTO_MAX_MESSAGE + 4;
	CHECK(proto_check_header(&h) == -EPROTO, "over the maximum");
	h.size = UINT32_MAX & ~3u;
	CHECK(proto_check_header(&h) == -EPROTO, "huge");
}

static void test_round_trip_fixed_requests(void)
{
	struct proto_hello hello = { 1 };
	struct proto_set_color col = { 0x80ff2010 };
	struct proto_set_aa aa = { PROTO_AA_STOCHASTIC, 12345 };
	struct proto_set_stroke st = { 3.5f, PROTO_CAP_ROUND, PROTO_JOIN_BEVEL, 4.0f };
	struct proto_set_fill_rule fr = { PROTO_FILL_EVEN_ODD };
	struct proto_set_clip clip = { -5, 7, 100, 200 };
	struct proto_clear clr = { 0xff000000 };
	struct proto_line line = { { -1e30f, 0.5f }, { 3.25f, 1e30f } };
	struct proto_rect rect = { 1.5f, 2.5f, 0.0f, 10.0f };
	struct proto_set_layer lay = { -10, 20, 30, 40, -3, 1 };
	struct proto_sync sync = { 0xdeadbeef };
	struct proto_snapshot snap = { 3, 4, 5, 6 };
	struct {
		uint16_t op;
		const void *p;
		size_t n;
	} cases[] = {
		{ PROTO_HELLO, &hello, sizeof(hello) },
		{ PROTO_SET_COLOR, &col, sizeof(col) },
		{ PROTO_SET_AA, &aa, sizeof(aa) },
		{ PROTO_SET_STROKE, &st, sizeof(st) },
		{ PROTO_SET_FILL_RULE, &fr, sizeof(fr) },
		{ PROTO_SET_CLIP, &clip, sizeof(clip) },
		{ PROTO_CLEAR, &clr, sizeof(clr) },
		{ PROTO_LINE, &line, sizeof(line) },
		{ PROTO_RECT, &rect, sizeof(rect) },
		{ PROTO_SET_LAYER, &lay, sizeof(lay) },
		{ PROTO_PRESENT, NULL, 0 },
		{ PROTO_SYNC, &sync, sizeof(sync) },
		{ PROTO_SNAPSHOT, &snap, sizeof(snap) },
	};

	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		struct msg m = make(cases[i].op, 0, cases[i].p, cases[i].n, NULL, 0);
		struct proto_request r;
		enum proto_error e = decode_copy(m.buf, m.len, &r);

		CHECK(m.len == 8 + cases[i].n, "%s: len %zu", proto_opcode_name(cases[i].op), m.len);
		CHECK(e == PROTO_ERR_NONE, "%s: %s", proto_opcode_name(cases[i].op), proto_error_name(e));
		CHECK(r.opcode == cases[i].op, "opcode %u", r.opcode);
		CHECK(cases[i].n == 0 || cases[i].op == PROTO_LINE || cases[i].op == PROTO_RECT ||
			      !memcmp(&r.u, cases[i].p, cases[i].n),
		      "%s: payload differs", proto_opcode_name(cases[i].op));
	}
}

/*
 * ---- float64 coordinates (PROTO_F64) ----
 *
 * Values float32 cannot hold (a half beyond 2^24, a fraction beyond 2^53
 * / 8, beyond float's range) beside ones it can.
 */
static const double f64_values[] = {
	10000030.5, 1e15 + 0.375, -10000030.5,	-1e15 - 0.125, 0.1,	  1e300,
	-7,	    2.5,	  123456789.25, -0.0,	       3.0000001, 1e-300,
};
#define NF64 (sizeof(f64_values) / sizeof(f64_values[0]))

/* Point i of a sequence taken from f64_values, the same for every request (1: RECT's w, h >= 0). */
static struct proto_point64 f64_point(size_t i)
{
	return (struct proto_point64){f64_values[i % NF64], f64_values[(i * 5 + 3) % NF64]};
}

/* The float a value narrows to in a float32 request (past float's range: the largest float). */
static float narrow(double v)
{
	return fabs(v) <= FLT_MAX ? (float)v : copysignf(FLT_MAX, (float)(v > 0) - 0.5f);
}

/* n such points as float64 or, narrowed, as float32: the bytes written. */
static size_t write_points(uint8_t *dst, size_t n, bool f64)
{
	for (size_t i = 0; i < n; i++) {
		struct proto_point64 d = f64_point(i);
		struct proto_point f = {narrow(d.x), narrow(d.y)};

		if (f64)
			memcpy(dst + i * sizeof(d), &d, sizeof(d));
		else
			memcpy(dst + i * sizeof(f), &f, sizeof(f));
	}
	return n * (f64 ? sizeof(struct proto_point64) : sizeof(struct proto_point));
}

/* A request of npts points of op, in either encoding; polygons get the runs counts. */
static struct msg points_msg(uint16_t op, bool f64, const uint32_t *runs, uint32_t nruns,
			     size_t npts)
{
	uint16_t flags = f64 ? PROTO_F64 : 0;
	uint8_t tail[MAXMSG];
	uint32_t count = op == PROTO_SEGMENTS ? (uint32_t)npts / 2 : (uint32_t)npts;
	size_t off = 0;

	if (op == PROTO_LINE || op == PROTO_RECT)
		return make(op, flags, NULL, 0, tail, write_points(tail, 2, f64));
	if (runs) {
		count = nruns;
		memcpy(tail, runs, nruns * 4);
		off = nruns * 4;
	}
	off += write_points(tail + off, npts, f64);
	return make(op, flags, &count, 4, tail, off);
}

/* The points a decoded request hands out, as doubles: their number. */
static size_t request_points(const struct proto_request *r, struct proto_point64 *out)
{
	const struct proto_points *pts = r->u.polyline.pts;
	size_t n = r->u.polyline.count;

	switch (r->opcode) {
	case PROTO_LINE:
		out[0] = r->u.line.a;
		out[1] = r->u.line.b;
		return 2;
	case PROTO_RECT:
		out[0] = (struct proto_point64){r->u.rect.x, r->u.rect.y};
		out[1] = (struct proto_point64){r->u.rect.w, r->u.rect.h};
		return 2;
	case PROTO_SEGMENTS:
		pts = r->u.segments.pts;
		n = 2 * (size_t)r->u.segments.count;
		break;
	case PROTO_POLYGON:
	case PROTO_POLYGONS:
		pts = r->u.polygon.pts;
		n = r->u.polygon.npoints;
		break;
	}
	for (size_t i = 0; i < n; i++)
		out[i] = proto_points_get(pts, proto_request_f64(r), i);
	return n;
}

/*
 * Decode m from a heap copy that starts offset bytes past an 8-aligned
 * address (4 puts every double that an aligned message has at a multiple
 * of 8 at an odd multiple of 4, and the other way round), and read its
 * points out before the copy goes.
 */
static enum proto_error decode_points_at(const struct msg *m, size_t offset,
					 struct proto_request *r, struct proto_point64 *out,
					 size_t *n)
{
	uint8_t *copy = malloc(m->len + 8);
	const char *why = NULL;
	enum proto_error e;

	memcpy(copy + offset, m->buf, m->len);
	e = proto_decode_request(copy + offset, m->len, r, &why);
	*n = e == PROTO_ERR_NONE ? request_points(r, out) : 0;
	if (e != PROTO_ERR_NONE && (!why || !*why))
		e = PROTO_ERR_COUNT;
	free(copy);
	return e;
}

static const uint16_t point_ops[] = {PROTO_LINE,     PROTO_RECT,    PROTO_POLYLINE,
				     PROTO_SEGMENTS, PROTO_POLYGON, PROTO_POLYGONS};

/* A sample of op: two points (LINE, RECT), three segments, runs of 3, 0 and 4 points. */
static struct msg point_sample(uint16_t op, bool f64, size_t *npts)
{
	static const uint32_t runs[3] = {3, 0, 4};
	bool polygons = op == PROTO_POLYGON || op == PROTO_POLYGONS;

	*npts = op == PROTO_LINE || op == PROTO_RECT ? 2 : op == PROTO_SEGMENTS ? 6 : 7;
	return points_msg(op, f64, polygons ? runs : NULL, 3, *npts);
}

/*
 * Every request with points, in both encodings, decoded at both alignments:
 * float64 hands out the very doubles sent, float32 the floats they narrow
 * to; the float32 message is the one the protocol had before PROTO_F64.
 */
static void test_round_trip_points_in_both_encodings(void)
{
	for (size_t k = 0; k < sizeof(point_ops) / sizeof(point_ops[0]); k++) {
		for (int f64 = 0; f64 < 2; f64++) {
			size_t npts, n, bad = 0;
			struct msg m = point_sample(point_ops[k], f64, &npts);
			const char *name = proto_opcode_name(point_ops[k]);
			struct proto_point64 got[8];
			struct proto_request r;

			for (size_t off = 0; off <= 4; off += 4) {
				CHECK(decode_points_at(&m, off, &r, got, &n) == PROTO_ERR_NONE &&
					      n == npts,
				      "%s f64 %d at +%zu: %zu points", name, f64, off, n);
				for (size_t i = 0; i < n; i++) {
					struct proto_point64 w = f64_point(i);

					if (!f64)
						w = (struct proto_point64){narrow(w.x),
									   narrow(w.y)};
					bad += memcmp(&got[i], &w, sizeof(w)) != 0;
				}
			}
			CHECK(bad == 0, "%s f64 %d: %zu points differ", name, f64, bad);
			CHECK(r.flags == (f64 ? PROTO_F64 : 0), "%s flags %#x", name, r.flags);
		}
	}
}

static void test_encode_f64_line_matches_hand_built_bytes(void)
{
	/* LINE (8), flags 0x8000, size 40, then 0.5 -2 10000030.5 1e15 */
	static const uint8_t want[40] = {
		8,    0,    0,	  0x80, 40, 0, 0,    0,	   0,	 0,    0,    0,	   0, 0,
		0xe0, 0x3f, 0,	  0,	0,  0, 0,    0,	   0,	 0xc0, 0,    0,	   0, 0xd0,
		0xd3, 0x12, 0x63, 0x41, 0,  0, 0x34, 0x26, 0xf5, 0x6b, 0x0c, 0x43,
	};
	const double v[4] = {0.5, -2, 10000030.5, 1e15};
	struct msg m = make(PROTO_LINE, PROTO_F64, v, sizeof(v), NULL, 0);
	struct proto_request r;

	CHECK(m.len == 40 && !memcmp(m.buf, want, 40), "bytes differ");
	CHECK(decode(&m, &r) == PROTO_ERR_NONE && r.u.line.b.x == 10000030.5 &&
		      r.u.line.b.y == 1e15,
	      "decoded");
}

/* A float64 payload sized as float32 (or the other way), or a point short or over: BAD_SIZE. */
static void test_reject_f64_sizes(void)
{
	uint8_t tail[MAXMSG] = {0};
	uint32_t three = 3, counts[2] = {1, 2};
	struct proto_request r;
	struct msg m;

	for (int k = 0; k < 2; k++) {
		uint16_t op = k ? PROTO_RECT : PROTO_LINE;

		m = make(op, PROTO_F64, tail, 16, NULL, 0);
		CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "%s f64 of 16 bytes",
		      proto_opcode_name(op));
		m = make(op, 0, tail, 32, NULL, 0);
		CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "%s f32 of 32 bytes",
		      proto_opcode_name(op));
		m = make(op, PROTO_F64, tail, 36, NULL, 0);
		CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "%s f64 of 36 bytes",
		      proto_opcode_name(op));
	}
	m = make(PROTO_POLYLINE, PROTO_F64, &three, 4, tail, 3 * 8);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "f64 polyline with float32 points");
	m = make(PROTO_POLYLINE, PROTO_F64, &three, 4, tail, 2 * 16 + 8);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "f64 polyline half a point short");
	m = make(PROTO_POLYLINE, PROTO_F64, &three, 4, tail, 4 * 16);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "f64 polyline a point over");
	m = make(PROTO_POLYLINE, 0, &three, 4, tail, 3 * 16);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "f32 polyline with float64 points");
	memcpy(tail, counts, 8);
	m = make(PROTO_POLYGON, PROTO_F64, (uint32_t[1]){2}, 4, tail, 8 + 3 * 8);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "f64 polygon with float32 points");
	m = make(PROTO_POLYGON, PROTO_F64, (uint32_t[1]){2}, 4, tail, 8 + 3 * 16 + 4);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "f64 polygon a word over");
	m = make(PROTO_POLYGON, PROTO_F64, (uint32_t[1]){2}, 4, tail, 8 + 3 * 16);
	CHECK(decode(&m, &r) == PROTO_ERR_NONE && r.u.polygon.npoints == 3, "f64 polygon");
}

/* NaN, Inf or -Inf in any coordinate of a float64 request is refused; 1e300 is not. */
static void test_reject_non_finite_f64(void)
{
	const double bad[] = {NAN, INFINITY, -INFINITY};

	for (size_t k = 0; k < sizeof(point_ops) / sizeof(point_ops[0]); k++) {
		size_t npts, n, refused = 0, tried = 0;
		struct msg m = point_sample(point_ops[k], true, &npts);
		size_t first = m.len - npts * sizeof(struct proto_point64);
		struct proto_point64 got[8];
		struct proto_request r;

		for (size_t at = first; at < m.len; at += sizeof(double), tried++) {
			struct msg t = m;

			memcpy((uint8_t *)t.buf + at, &bad[tried % 3], sizeof(double));
			refused += decode_points_at(&t, 4, &r, got, &n) == PROTO_ERR_BAD_VALUE;
		}
		CHECK(tried == 2 * npts && refused == tried, "%s: %zu of %zu refused",
		      proto_opcode_name(point_ops[k]), refused, tried);
	}
}

/* PROTO_F64 on a request without coordinates is an undefined flag. */
static void test_reject_f64_where_undefined(void)
{
	uint32_t zero[8] = {0};

	for (uint16_t op = PROTO_HELLO; op < PROTO_REQUEST_END; op++) {
		/* MESH, TESSELLATE (test_proto_mesh.c), IMAGE (test_proto_texture.c) and MOTION take it too */
		bool takes = op == PROTO_MESH || op == PROTO_TESSELLATE || op == PROTO_IMAGE ||
			     op == PROTO_MOTION;

		for (size_t k = 0; k < sizeof(point_ops) / sizeof(point_ops[0]); k++)
			takes |= point_ops[k] == op;
		if (takes)
			continue;
		for (size_t len = 0; len <= 24; len += 4) {
			struct msg m = make(op, PROTO_F64, zero, len, NULL, 0);
			struct proto_request r;

			CHECK(decode(&m, &r) == PROTO_ERR_BAD_VALUE, "%s with %zu bytes",
			      proto_opcode_name(op), len);
		}
	}
}

/*
 * The point limit counts points in either encoding, but a float64 polyline
 * reaches the message limit first: 65535 points fit in one, 65536 do not.
 */
static void test_f64_points_within_the_message_limit(void)
{
	static uint32_t msg[PROTO_MAX_MESSAGE / 4];
	static uint8_t pts[PROTO_MAX_POINTS * 16];
	uint32_t count = PROTO_MAX_POINTS - 1;
	struct proto_request r;
	const char *why;
	size_t len;

	len = proto_encode(msg, sizeof(msg), PROTO_POLYLINE, PROTO_F64, &count, 4, pts,
			   (size_t)count * 16);
	CHECK(len == 12 + (size_t)count * 16, "65535 points: len %zu", len);
	CHECK(proto_decode_request(msg, len, &r, &why) == PROTO_ERR_NONE &&
		      r.u.polyline.count == count,
	      "65535 float64 points decode");
	count++;
	CHECK(proto_encode(msg, sizeof(msg), PROTO_POLYLINE, PROTO_F64, &count, 4, pts,
			   (size_t)count * 16) == 0,
	      "65536 float64 points make a message over the limit");
}

static void test_round_trip_polyline(void)
{
	struct proto_point pts[3] = { { 0, 0 }, { 10.5f, -3 }, { 1e20f, 7 } };
	struct proto_polyline pl = { 3 };
	struct msg m = make(PROTO_POLYLINE, PROTO_POLYLINE_CLOSED, &pl, sizeof(pl),
			    pts, sizeof(pts));
	struct proto_request r;

	CHECK(m.len == 8 + 4 + 24, "len %zu", m.len);
	CHECK(decode(&m, &r) == PROTO_ERR_NONE, "decodes");
	CHECK(r.flags == PROTO_POLYLINE_CLOSED, "flags %u", r.flags);
	CHECK(r.u.polyline.count == 3, "count %u", r.u.polyline.count);
	CHECK(!memcmp(r.u.polyline.pts, pts, sizeof(pts)), "points differ");

	pl.count = 0;
	m = make(PROTO_POLYLINE, 0, &pl, sizeof(pl), NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_NONE && r.u.polyline.count == 0, "empty polyline");
}

/* A polygon message with the given contour counts and all-zero points. */
static struct msg polygon_msg(const uint32_t *counts, uint32_t nc, const struct proto_point *pts)
{
	uint8_t tail[MAXMSG];
	size_t np = 0;

	for (uint32_t i = 0; i < nc; i++)
		np += counts[i];
	memcpy(tail, counts, nc * 4);
	if (pts)
		memcpy(tail + nc * 4, pts, np * 8);
	else
		memset(tail + nc * 4, 0, np * 8);
	return make(PROTO_POLYGON, 0, &nc, 4, tail, nc * 4 + np * 8);
}

static void test_round_trip_polygon(void)
{
	uint32_t counts[2] = { 3, 4 };
	struct proto_point pts[7] = {
		{ 0, 0 }, { 10, 0 }, { 0, 10 },
		{ 1, 1 }, { 2, 1 }, { 2, 2 }, { 1, 2 },
	};
	struct msg m = polygon_msg(counts, 2, pts);
	struct proto_request r;

	CHECK(m.len == 8 + 4 + 8 + 56, "len %zu", m.len);
	CHECK(decode(&m, &r) == PROTO_ERR_NONE, "decodes");
	CHECK(r.u.polygon.ncontours == 2 && r.u.polygon.npoints == 7, "counts %u %u",
	      r.u.polygon.ncontours, r.u.polygon.npoints);
	CHECK(r.u.polygon.counts[0] == 3 && r.u.polygon.counts[1] == 4, "contour counts");
	CHECK(!memcmp(r.u.polygon.pts, pts, sizeof(pts)), "points differ");
}

static void test_polygon_at_the_limits(void)
{
	static uint32_t tail[PROTO_MAX_CONTOURS + PROTO_MAX_POINTS * 2];
	static uint32_t msg[PROTO_MAX_MESSAGE / 4];
	uint32_t nc = PROTO_MAX_CONTOURS;
	struct proto_request r;
	const char *why;
	size_t len;

	/* 4096 contours holding 65536 points in all: the most allowed */
	for (uint32_t i = 0; i < nc; i++)
		tail[i] = PROTO_MAX_POINTS / nc;
	len = proto_encode(msg, sizeof(msg), PROTO_POLYGON, 0, &nc, 4, tail, sizeof(tail));
	CHECK(len == 12 + sizeof(tail), "len %zu", len);
	CHECK(proto_decode_request(msg, len, &r, &why) == PROTO_ERR_NONE, "decodes");
	CHECK(r.u.polygon.npoints == PROTO_MAX_POINTS, "npoints %u", r.u.polygon.npoints);
	/* one more point in the last contour is over the limit */
	tail[nc - 1]++;
	len = proto_encode(msg, sizeof(msg), PROTO_POLYGON, 0, &nc, 4, tail, sizeof(tail));
	CHECK(proto_decode_request(msg, len, &r, &why) == PROTO_ERR_LIMIT, "one point more");
}

static void test_reject_broken_frames(void)
{
	struct proto_set_color c = { 1 };
	struct msg m = make(PROTO_SET_COLOR, 0, &c, 4, NULL, 0);
	struct proto_request r;
	const char *why;

	CHECK(proto_decode_request(m.buf, 4, &r, &why) == PROTO_ERR_BAD_SIZE, "len < 8");
	CHECK(proto_decode_request(m.buf, 16, &r, &why) == PROTO_ERR_BAD_SIZE, "len != size");
	set_size(&m, 10);
	m.len = 10;
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "size not a multiple of 4");
}

static void test_reject_unknown_opcodes(void)
{
	uint16_t ops[] = { 0, PROTO_REQUEST_END, 0x7fff, PROTO_WELCOME, 0xffff };

	for (size_t i = 0; i < sizeof(ops) / sizeof(ops[0]); i++) {
		struct msg m = make(ops[i], 0, NULL, 0, NULL, 0);
		struct proto_request r;

		CHECK(decode(&m, &r) == PROTO_ERR_BAD_OPCODE, "opcode 0x%x", ops[i]);
	}
}

static void test_reject_wrong_fixed_sizes(void)
{
	uint32_t zero[16] = { 0 };

	for (uint16_t op = PROTO_HELLO; op < PROTO_REQUEST_END; op++) {
		struct proto_request r;
		struct msg m;

		if (op == PROTO_POLYLINE || op == PROTO_POLYGON || op == PROTO_TEXTURE_DATA)
			continue;
		m = make(op, 0, zero, 0, NULL, 0);
		if (op != PROTO_PRESENT)
			CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "%s empty", proto_opcode_name(op));
		m = make(op, 0, zero, 28, NULL, 0);
		CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "%s too long", proto_opcode_name(op));
	}
}

static void test_reject_undefined_flags(void)
{
	struct proto_line l = { { 0, 0 }, { 1, 1 } };
	struct proto_polyline pl = { 0 };
	struct proto_set_clip clip = { 0, 0, 0, 0 };
	struct proto_request r;
	struct msg m;

	m = make(PROTO_LINE, 1, &l, sizeof(l), NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_VALUE, "line flag 1");
	m = make(PROTO_POLYLINE, 2, &pl, sizeof(pl), NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_VALUE, "polyline flag 2");
	m = make(PROTO_SET_CLIP, 0x8000 | PROTO_CLIP_RESET, &clip, sizeof(clip), NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_VALUE, "clip flag 0x8000");
	m = make(PROTO_SET_CLIP, PROTO_CLIP_RESET, &clip, sizeof(clip), NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_NONE && r.flags == PROTO_CLIP_RESET, "clip reset");
}

static enum proto_error decode_fixed(uint16_t op, const void *p, size_t n)
{
	struct msg m = make(op, 0, p, n, NULL, 0);
	struct proto_request r;

	return decode(&m, &r);
}

static void test_reject_non_finite_floats(void)
{
	float bad[] = { NAN, INFINITY, -INFINITY };

	for (int i = 0; i < 3; i++) {
		for (int k = 0; k < 4; k++) {
			float v[4] = { 1, 1, 1, 1 };

			v[k] = bad[i];
			CHECK(decode_fixed(PROTO_LINE, v, 16) == PROTO_ERR_BAD_VALUE, "line %d %d", i, k);
			CHECK(decode_fixed(PROTO_RECT, v, 16) == PROTO_ERR_BAD_VALUE, "rect %d %d", i, k);
		}
	}
}

static void test_reject_non_finite_points(void)
{
	struct proto_point pts[3] = { { 0, 0 }, { 1, 1 }, { 2, NAN } };
	struct proto_polyline pl = { 3 };
	uint32_t counts[2] = { 1, 2 };
	struct proto_request r;
	struct msg m;

	m = make(PROTO_POLYLINE, 0, &pl, 4, pts, sizeof(pts));
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_VALUE, "polyline NaN");
	pts[2].y = 0;
	pts[0].x = -INFINITY;
	m = polygon_msg(counts, 2, pts);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_VALUE, "polygon -Inf");
}

static void test_reject_enums_out_of_range(void)
{
	struct proto_set_aa aa = { PROTO_AA_COUNT, 0 };
	struct proto_set_fill_rule fr = { PROTO_FILL_COUNT };
	struct proto_set_stroke st = { 1, PROTO_CAP_COUNT, 0, 4 };

	CHECK(decode_fixed(PROTO_SET_AA, &aa, sizeof(aa)) == PROTO_ERR_BAD_VALUE, "aa");
	aa.mode = PROTO_AA_COUNT - 1;
	CHECK(decode_fixed(PROTO_SET_AA, &aa, sizeof(aa)) == PROTO_ERR_NONE, "last aa");
	CHECK(decode_fixed(PROTO_SET_FILL_RULE, &fr, sizeof(fr)) == PROTO_ERR_BAD_VALUE, "rule");
	CHECK(decode_fixed(PROTO_SET_STROKE, &st, sizeof(st)) == PROTO_ERR_BAD_VALUE, "cap");
	st.cap = 0;
	st.join = PROTO_JOIN_COUNT;
	CHECK(decode_fixed(PROTO_SET_STROKE, &st, sizeof(st)) == PROTO_ERR_BAD_VALUE, "join");
}

static void test_reject_bad_stroke(void)
{
	struct proto_set_stroke st = { 0, 0, 0, 1 };

	CHECK(decode_fixed(PROTO_SET_STROKE, &st, sizeof(st)) == PROTO_ERR_NONE, "width 0, limit 1");
	st.width = -0.001f;
	CHECK(decode_fixed(PROTO_SET_STROKE, &st, sizeof(st)) == PROTO_ERR_BAD_VALUE, "negative width");
	st.width = INFINITY;
	CHECK(decode_fixed(PROTO_SET_STROKE, &st, sizeof(st)) == PROTO_ERR_BAD_VALUE, "infinite width");
	st.width = 2;
	st.miter_limit = 0.999f;
	CHECK(decode_fixed(PROTO_SET_STROKE, &st, sizeof(st)) == PROTO_ERR_BAD_VALUE, "limit < 1");
	st.miter_limit = NAN;
	CHECK(decode_fixed(PROTO_SET_STROKE, &st, sizeof(st)) == PROTO_ERR_BAD_VALUE, "limit NaN");
}

static void test_reject_bad_rectangles(void)
{
	struct proto_rect rc = { 0, 0, -1, 1 };
	struct proto_set_layer lay = { 0, 0, 10, 0, 0, 1 };
	struct proto_snapshot snap = { 0, 0, 0, 5 };
	struct proto_set_clip clip = { 0, 0, 0x80000000u, 1 };
	struct proto_request r;
	struct msg m;

	CHECK(decode_fixed(PROTO_RECT, &rc, sizeof(rc)) == PROTO_ERR_BAD_VALUE, "rect w < 0");
	rc.w = 1;
	rc.h = -1e-30f;
	CHECK(decode_fixed(PROTO_RECT, &rc, sizeof(rc)) == PROTO_ERR_BAD_VALUE, "rect h < 0");
	CHECK(decode_fixed(PROTO_SET_LAYER, &lay, sizeof(lay)) == PROTO_ERR_BAD_VALUE, "layer h 0");
	lay.h = 10;
	lay.visible = 2;
	CHECK(decode_fixed(PROTO_SET_LAYER, &lay, sizeof(lay)) == PROTO_ERR_BAD_VALUE, "visible 2");
	lay.visible = 0;
	lay.w = 0x80000000u;
	CHECK(decode_fixed(PROTO_SET_LAYER, &lay, sizeof(lay)) == PROTO_ERR_BAD_VALUE, "layer w 2^31");
	CHECK(decode_fixed(PROTO_SNAPSHOT, &snap, sizeof(snap)) == PROTO_ERR_BAD_VALUE, "snapshot w 0 h 5");
	snap.h = 0;
	CHECK(decode_fixed(PROTO_SNAPSHOT, &snap, sizeof(snap)) == PROTO_ERR_NONE, "whole output");
	CHECK(decode_fixed(PROTO_SET_CLIP, &clip, sizeof(clip)) == PROTO_ERR_BAD_VALUE, "clip w 2^31");
	clip.w = 5;
	clip.h = 5;
	m = make(PROTO_SET_CLIP, PROTO_CLIP_RESET, &clip, sizeof(clip), NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_VALUE, "reset with a non-empty rectangle");
	CHECK(decode_fixed(PROTO_SET_CLIP, &clip, sizeof(clip)) == PROTO_ERR_NONE, "plain clip");
}

static void test_reject_polyline_counts(void)
{
	struct proto_point pts[2] = { { 0, 0 }, { 1, 1 } };
	uint32_t count = 3;
	struct proto_request r;
	struct msg m;

	m = make(PROTO_POLYLINE, 0, &count, 4, pts, sizeof(pts));
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "count 3, 2 points");
	count = 1;
	m = make(PROTO_POLYLINE, 0, &count, 4, pts, sizeof(pts));
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "count 1, 2 points");
	count = PROTO_MAX_POINTS + 1;
	m = make(PROTO_POLYLINE, 0, &count, 4, pts, sizeof(pts));
	CHECK(decode(&m, &r) == PROTO_ERR_LIMIT, "over the point limit");
	count = UINT32_MAX;
	m = make(PROTO_POLYLINE, 0, &count, 4, pts, sizeof(pts));
	CHECK(decode(&m, &r) == PROTO_ERR_LIMIT, "count 2^32 - 1");
	m = make(PROTO_POLYLINE, 0, NULL, 0, NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "no count");
}

static void test_reject_polygon_counts(void)
{
	uint32_t w[16] = { 0 };
	struct proto_request r;
	struct msg m;

	w[0] = PROTO_MAX_CONTOURS + 1;
	m = make(PROTO_POLYGON, 0, w, 4, NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_LIMIT, "too many contours");
	w[0] = 3;	/* three counts announced, two present */
	w[1] = 0;
	w[2] = 0;
	m = make(PROTO_POLYGON, 0, w, 12, NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "counts past the end");
	w[0] = 2;	/* counts summing past 2^32 */
	w[1] = 0x80000000u;
	w[2] = 0x80000000u;
	m = make(PROTO_POLYGON, 0, w, 12, NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_LIMIT, "sum wraps in 32 bits");
	w[1] = PROTO_MAX_POINTS;
	w[2] = 1;
	m = make(PROTO_POLYGON, 0, w, 12, NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_LIMIT, "sum over the point limit");
	w[1] = 1;
	w[2] = 1;
	m = make(PROTO_POLYGON, 0, w, 12 + 8, NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "2 points announced, 1 present");
	m = make(PROTO_POLYGON, 0, w, 12 + 24, NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_BAD_SIZE, "2 points announced, 3 present");
	w[0] = 0;
	m = make(PROTO_POLYGON, 0, w, 4, NULL, 0);
	CHECK(decode(&m, &r) == PROTO_ERR_NONE && r.u.polygon.npoints == 0, "empty polygon");
}

/* Every valid request used by the truncation test. */
static size_t sample_requests(struct msg *out)
{
	struct proto_point pts[3] = { { 0, 0 }, { 1, 1 }, { 2, 0 } };
	uint32_t counts[2] = { 1, 2 };
	uint32_t three = 3;
	uint32_t p[6] = { 1, 1, 1, 1, 1, 1 };
	float f[8] = { 1, 2, 3, 4, 5, 6, 7, 8 };
	struct proto_set_stroke st = { 2, PROTO_CAP_SQUARE, PROTO_JOIN_ROUND, 4 };
	/* a strip of three coloured vertices through three u16 indices */
	struct proto_mesh mesh = { 3, 3, PROTO_VERTEX_COLOR, PROTO_TOPO_STRIP, 2 };
	uint32_t mesh_tail[3 * 3 + 2] = { 0, 0, 1, 0x3f800000, 0, 2, 0, 0x3f800000, 3,
					  0x00010000, 2 };
	size_t n = 0;

	for (size_t k = 0; k < sizeof(point_ops) / sizeof(point_ops[0]); k++)
		out[n++] = point_sample(point_ops[k], true, &(size_t){0});
	for (uint16_t op = PROTO_HELLO; op < PROTO_REQUEST_END; op++) {
		if (op == PROTO_POLYLINE)
			out[n++] = make(op, 0, &three, 4, pts, sizeof(pts));
		else if (op == PROTO_POLYGON || op == PROTO_POLYGONS || op == PROTO_TESSELLATE) {
			out[n] = polygon_msg(counts, 2, pts);
			memcpy(out[n++].buf, &op, 2); /* POLYGONS and TESSELLATE have POLYGON's layout */
		}
		else if (op == PROTO_MESH)
			out[n++] = make(op, 0, &mesh, sizeof(mesh), mesh_tail, sizeof(mesh_tail));
		else if (op == PROTO_SET_DEPTH || op == PROTO_SET_MASK)
			out[n++] = make(op, 0, p, 12, NULL, 0);
		else if (op == PROTO_SET_STENCIL)
			out[n++] = make(op, 0, (uint32_t[4]){ 1, 3, 0x0000ffff, 0x0302 }, 16, NULL, 0);
		else if (op == PROTO_ACCUM)
			out[n++] = make(op, 0, (uint32_t[2]){ 1, 0x3f800000 }, 8, NULL, 0);
		else if (op == PROTO_FLOOD)
			out[n++] = make(op, 0, (uint32_t[6]){ 1, 1, 0, 8, 0, 3 }, 24, NULL, 0);
		else if (op == PROTO_MOTION) {
			struct proto_motion mo = { 4, PROTO_TIME_JITTER, 7, 2, 1, 2,
						   { 0, 0, 0, 1 }, { 3, 1, 0.5, 2 } };
			uint8_t tail[8 + sizeof(pts)];

			memcpy(tail, counts, 8);
			memcpy(tail + 8, pts, sizeof(pts));
			out[n++] = make(op, 0, &mo, sizeof(mo), tail, sizeof(tail));
		}
		else if (op == PROTO_TEXTURE || op == PROTO_SET_TEXTURE)
			out[n++] = make(op, 0, p, 16, NULL, 0);
		else if (op == PROTO_TEXTURE_DATA)
			out[n++] = make(op, 0, p, 24, &three, 4);
		else if (op == PROTO_TEXTURE_DAMAGE)
			out[n++] = make(op, 0, (uint32_t[6]){ 1, 0, 0, 0, 1, 1 }, 24, NULL, 0);
		else if (op == PROTO_TEXTURE_MEMFD)
			out[n++] = make(op, 0, (uint32_t[8]){ 1, 1, 1, 1, 4 }, 32, NULL, 0);
		else if (op == PROTO_IMAGE)
			out[n++] = make(op, 0, p, 8, f, sizeof(f));
		else if (op == PROTO_SEGMENTS)
			out[n++] = make(op, 0, (uint32_t[1]){ 1 }, 4, f, 16);
		else if (op == PROTO_LINE || op == PROTO_RECT)
			out[n++] = make(op, 0, f, 16, NULL, 0);
		else if (op == PROTO_SET_STROKE)
			out[n++] = make(op, 0, &st, 16, NULL, 0);
		else if (op == PROTO_SET_AA || op == PROTO_SET_FILL_RULE)
			out[n++] = make(op, 0, (uint32_t[2]){ 0, 0 }, op == PROTO_SET_AA ? 8 : 4, NULL, 0);
		else if (op == PROTO_SET_CLIP || op == PROTO_SNAPSHOT)
			out[n++] = make(op, 0, p, 16, NULL, 0);
		else if (op == PROTO_SET_LAYER)
			out[n++] = make(op, 0, p, 24, NULL, 0);
		else if (op == PROTO_PRESENT)
			out[n++] = make(op, 0, NULL, 0, NULL, 0);
		else if (op == PROTO_FONT_OPEN)
			out[n++] = make(op, 0, (uint32_t[4]){ 1, PROTO_FONT_FILE, 0, 6 }, 16, "/a.ttf", 6);
		else if (op == PROTO_FONT_MEMFD)
			out[n++] = make(op, 0, (uint32_t[6]){ 1, 0, 0, 0, 100, 0 }, 24, NULL, 0);
		else if (op == PROTO_TEXT || op == PROTO_TEXT_MEASURE) {
			struct proto_text t = { .font = 1, .size = 12, .m = { 1, 0, 0, 1 }, .len = 5 };

			out[n++] = make(op, 0, &t, sizeof(t), "hello", 5);
		}
		else
			out[n++] = make(op, 0, p, 4, NULL, 0);
	}
	return n;
}

static void test_truncated_requests_are_rejected(void)
{
	static struct msg all[PROTO_REQUEST_END + sizeof(point_ops) / sizeof(point_ops[0])];
	size_t n = sample_requests(all);

	for (size_t i = 0; i < n; i++) {
		struct msg *m = &all[i];
		struct proto_request r;
		uint16_t op;

		memcpy(&op, m->buf, 2);
		CHECK(decode_copy(m->buf, m->len, &r) == PROTO_ERR_NONE, "%s whole", proto_opcode_name(op));
		for (size_t k = 0; k < m->len; k++) {
			struct msg t = *m;

			/* the header still claims the whole size */
			CHECK(decode_copy(t.buf, k, &r) == PROTO_ERR_BAD_SIZE,
			      "%s cut at %zu", proto_opcode_name(op), k);
			/* the header agrees with the cut */
			set_size(&t, (uint32_t)k);
			CHECK(decode_copy(t.buf, k, &r) != PROTO_ERR_NONE,
			      "%s resized to %zu", proto_opcode_name(op), k);
			CHECK(decode_copy(t.buf, k, &r) != PROTO_ERR_COUNT, "%s no reason", proto_opcode_name(op));
		}
	}
}

static int decode_event_copy(const void *bytes, size_t len, struct proto_event *ev)
{
	void *copy = malloc(len ? len : 1);
	int ret;

	memcpy(copy, bytes, len);
	ret = proto_decode_event(copy, len, ev);
	free(copy);
	return ret;
}

static void test_round_trip_events(void)
{
	struct proto_welcome w = { 1, 640, 480, PROTO_FORMAT_RGB565, 3,
				   PROTO_MAX_MESSAGE, PROTO_MAX_POINTS, PROTO_MAX_CONTOURS, 16, 1 << 24 };
	struct proto_presented p = { 7, 0, 1234567890123ull, 987654321ull };
	struct proto_sync_done s = { 42 };
	struct proto_error_event e = { 9, PROTO_ERR_LIMIT, 3 };
	struct proto_snapshot_data d = { 10, 20, 2, 3, 2, 5 };
	uint32_t px[6] = { 1, 2, 3, 4, 5, 6 };
	struct proto_event ev;
	struct msg m;

	m = make(PROTO_WELCOME, 0, &w, sizeof(w), NULL, 0);
	CHECK(proto_decode_event(m.buf, m.len, &ev) == 0 && ev.opcode == PROTO_WELCOME, "welcome");
	CHECK(!memcmp(&ev.u.welcome, &w, sizeof(w)), "welcome fields");
	m = make(PROTO_PRESENTED, 0, &p, sizeof(p), NULL, 0);
	CHECK(proto_decode_event(m.buf, m.len, &ev) == 0, "presented");
	CHECK(!memcmp(&ev.u.presented, &p, sizeof(p)), "presented fields");
	m = make(PROTO_SYNC_DONE, 0, &s, sizeof(s), NULL, 0);
	CHECK(proto_decode_event(m.buf, m.len, &ev) == 0 && ev.u.sync_done.token == 42, "sync_done");
	m = make(PROTO_ERROR, 0, &e, sizeof(e), "abc", 3);
	CHECK(proto_decode_event(m.buf, m.len, &ev) == 0, "error");
	CHECK(ev.u.error.e.request == 9 && ev.u.error.e.code == PROTO_ERR_LIMIT &&
	      ev.u.error.e.len == 3 && !memcmp(ev.u.error.text, "abc", 3), "error fields");
	m = make(PROTO_SNAPSHOT_DATA, PROTO_SNAPSHOT_LAST, &d, sizeof(d), px, sizeof(px));
	CHECK(proto_decode_event(m.buf, m.len, &ev) == 0, "snapshot data");
	CHECK(ev.flags == PROTO_SNAPSHOT_LAST && !memcmp(&ev.u.snapshot.d, &d, sizeof(d)) &&
	      !memcmp(ev.u.snapshot.pixels, px, sizeof(px)), "snapshot fields");
}

static void test_reject_bad_events(void)
{
	struct proto_error_event e = { 1, 1, PROTO_MAX_ERROR_TEXT + 1 };
	struct proto_snapshot_data d = { 0, 0, 2, 3, 2, 3 };
	static char text[PROTO_MAX_ERROR_TEXT + 4];
	uint32_t px[8] = { 0 };
	struct proto_event ev;
	struct msg m;

	m = make(PROTO_ERROR, 0, &e, sizeof(e), text, PROTO_MAX_ERROR_TEXT + 1);
	CHECK(proto_decode_event(m.buf, m.len, &ev) == -EPROTO, "text over the limit");
	e.len = 5;
	m = make(PROTO_ERROR, 0, &e, sizeof(e), text, 12);
	CHECK(proto_decode_event(m.buf, m.len, &ev) == -EPROTO, "text length and size disagree");
	m = make(PROTO_SNAPSHOT_DATA, 0, &d, sizeof(d), px, 5 * 4);
	CHECK(proto_decode_event(m.buf, m.len, &ev) == -EPROTO, "5 pixels for a 2x3 band");
	d.w = 0x10000;
	d.h = 0x10000;	/* w * h * 4 wraps to 0 in 32 bits */
	d.total_w = d.w;
	d.total_h = d.h;
	m = make(PROTO_SNAPSHOT_DATA, 0, &d, sizeof(d), NULL, 0);
	CHECK(proto_decode_event(m.buf, m.len, &ev) == -EPROTO, "wrapping band size");
	d.w = 2;
	d.h = 3;
	d.total_w = 3;
	m = make(PROTO_SNAPSHOT_DATA, 0, &d, sizeof(d), px, 6 * 4);
	CHECK(proto_decode_event(m.buf, m.len, &ev) == -EPROTO, "band narrower than the snapshot");
	d.total_w = 2;
	d.total_h = 2;
	m = make(PROTO_SNAPSHOT_DATA, 0, &d, sizeof(d), px, 6 * 4);
	CHECK(proto_decode_event(m.buf, m.len, &ev) == -EPROTO, "band taller than the snapshot");
	m = make(PROTO_SYNC_DONE, 1, px, 4, NULL, 0);
	CHECK(proto_decode_event(m.buf, m.len, &ev) == -EPROTO, "undefined flag");
	m = make(PROTO_LINE, 0, px, 16, NULL, 0);
	CHECK(proto_decode_event(m.buf, m.len, &ev) == -EPROTO, "a request is no event");
	m = make(PROTO_EVENT_END, 0, NULL, 0, NULL, 0);
	CHECK(proto_decode_event(m.buf, m.len, &ev) == -EPROTO, "unknown event");
}

static void test_truncated_events_are_rejected(void)
{
	struct proto_welcome w = { 1, 2, 3, 1, 0, 4, 5, 6, 7, 8 };
	struct proto_presented p = { 1, 0, 2, 3 };
	struct proto_error_event e = { 1, 2, 6 };
	struct proto_snapshot_data d = { 0, 0, 1, 2, 1, 2 };
	uint32_t px[2] = { 1, 2 };
	struct msg all[5] = {
		make(PROTO_WELCOME, 0, &w, sizeof(w), NULL, 0),
		make(PROTO_PRESENTED, 0, &p, sizeof(p), NULL, 0),
		make(PROTO_SYNC_DONE, 0, px, 4, NULL, 0),
		make(PROTO_ERROR, 0, &e, sizeof(e), "abcdef", 6),
		make(PROTO_SNAPSHOT_DATA, 1, &d, sizeof(d), px, 8),
	};

	for (size_t i = 0; i < 5; i++) {
		struct proto_event ev;

		CHECK(decode_event_copy(all[i].buf, all[i].len, &ev) == 0, "event %zu whole", i);
		for (size_t k = 0; k < all[i].len; k++) {
			struct msg t = all[i];

			CHECK(decode_event_copy(t.buf, k, &ev) == -EPROTO, "event %zu cut at %zu", i, k);
			set_size(&t, (uint32_t)k);
			CHECK(decode_event_copy(t.buf, k, &ev) == -EPROTO, "event %zu resized to %zu", i, k);
		}
	}
}

static void test_names_and_formats(void)
{
	CHECK(!strcmp(proto_opcode_name(PROTO_POLYGON), "polygon"), "polygon");
	CHECK(!strcmp(proto_opcode_name(PROTO_SNAPSHOT_DATA), "snapshot_data"), "snapshot_data");
	CHECK(!strcmp(proto_opcode_name(PROTO_MESH), "mesh"), "mesh");
	CHECK(!strcmp(proto_opcode_name(PROTO_TESSELLATE), "tessellate"), "tessellate");
	CHECK(!strcmp(proto_opcode_name(PROTO_TRIANGLES), "triangles"), "triangles");
	for (uint16_t op = PROTO_WELCOME; op < PROTO_EVENT_END; op++)
		CHECK(strcmp(proto_opcode_name(op), "unknown"), "event %#x named", op);
	CHECK(!strcmp(proto_opcode_name(0), "unknown"), "0");
	CHECK(!strcmp(proto_opcode_name(PROTO_EVENT_END), "unknown"), "event end");
	for (uint16_t op = PROTO_HELLO; op < PROTO_REQUEST_END; op++)
		CHECK(strcmp(proto_opcode_name(op), "unknown"), "request %u named", op);
	for (uint32_t c = 0; c < PROTO_ERR_COUNT; c++)
		CHECK(strcmp(proto_error_name(c), "unknown"), "error %u named", c);
	CHECK(!strcmp(proto_error_name(PROTO_ERR_COUNT), "unknown"), "error count");
	CHECK(proto_format_bpp(PROTO_FORMAT_XRGB8888) == 4, "xrgb");
	CHECK(proto_format_bpp(PROTO_FORMAT_ARGB8888) == 4, "argb");
	CHECK(proto_format_bpp(PROTO_FORMAT_XBGR8888) == 4, "xbgr");
	CHECK(proto_format_bpp(PROTO_FORMAT_RGB888) == 3, "rgb888");
	CHECK(proto_format_bpp(PROTO_FORMAT_RGB565) == 2, "rgb565");
	CHECK(proto_format_bpp(PROTO_FORMAT_BGR565) == 2, "bgr565");
	CHECK(proto_format_bpp(0) == 0 && proto_format_bpp(PROTO_FORMAT_END) == 0, "unknown");
	for (uint32_t f = 1; f < PROTO_FORMAT_END; f++)
		CHECK(proto_format_parse(proto_format_name(f)) == f &&
			      strstr(PROTO_FORMAT_LIST, proto_format_name(f)),
		      "format %u named %s", f, proto_format_name(f));
	CHECK(!strcmp(proto_format_name(0), "unknown") &&
		      !strcmp(proto_format_name(PROTO_FORMAT_END), "unknown"),
	      "unknown format named");
	CHECK(proto_format_parse("rgb999") == 0 && proto_format_parse("unknown") == 0 &&
		      proto_format_parse("") == 0,
	      "a name that is no format parsed");
	CHECK(!strcmp(proto_format_name(PROTO_FORMAT_RGB565), "rgb565"), "rgb565 spelt");
}

int main(void)
{
	RUN(test_encode_matches_hand_built_bytes);
	RUN(test_encode_pads_tail_with_zeros);
	RUN(test_encode_refuses_what_does_not_fit);
	RUN(test_check_header);
	RUN(test_round_trip_fixed_requests);
	RUN(test_round_trip_points_in_both_encodings);
	RUN(test_encode_f64_line_matches_hand_built_bytes);
	RUN(test_reject_f64_sizes);
	RUN(test_reject_non_finite_f64);
	RUN(test_reject_f64_where_undefined);
	RUN(test_f64_points_within_the_message_limit);
	RUN(test_round_trip_polyline);
	RUN(test_round_trip_polygon);
	RUN(test_polygon_at_the_limits);
	RUN(test_reject_broken_frames);
	RUN(test_reject_unknown_opcodes);
	RUN(test_reject_wrong_fixed_sizes);
	RUN(test_reject_undefined_flags);
	RUN(test_reject_non_finite_floats);
	RUN(test_reject_non_finite_points);
	RUN(test_reject_enums_out_of_range);
	RUN(test_reject_bad_stroke);
	RUN(test_reject_bad_rectangles);
	RUN(test_reject_polyline_counts);
	RUN(test_reject_polygon_counts);
	RUN(test_truncated_requests_are_rejected);
	RUN(test_round_trip_events);
	RUN(test_reject_bad_events);
	RUN(test_truncated_events_are_rejected);
	RUN(test_names_and_formats);
	return check_done();
}
