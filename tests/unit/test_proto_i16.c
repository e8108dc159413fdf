// SPDX-License-Identifier: MIT
/*
 * proto: int16 points (PROTO_I16) on POLYLINE, POLYGON, SEGMENTS and
 * POLYGONS. Each decodes to the points written, read back through
 * proto_points_get() as the doubles they are (the extremes -32768 and
 * 32767 too), pointing into the message; every truncation of the message
 * and every size off by a point is refused with BAD_SIZE, counts over the
 * limits with LIMIT, float64 and int16 together and int16 on any other
 * request with BAD_VALUE, each refusal saying why. Messages are decoded
 * from exact-size heap copies so that sanitizers catch any read past
 * their end. proto_points16_box is the box found point by point, and
 * proto_segments16_extent the box and the sums found segment by segment.
 */
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "proto.h"

static uint32_t msg[PROTO_MAX_MESSAGE / 4];

/* Decode a heap copy of the first len bytes of msg; PROTO_ERR_COUNT if a refusal says nothing. */
static enum proto_error decode_len(size_t len, struct proto_request *r, void **copy)
{
	const char *why = NULL;
	enum proto_error e;

	*copy = malloc(len ? len : 1);
	memcpy(*copy, msg, len);
	e = proto_decode_request(*copy, len, r, &why);
	return e != PROTO_ERR_NONE && (!why || !*why) ? PROTO_ERR_COUNT : e;
}

/* op with a u32 count, then tail; the encoded length. */
static size_t encode(uint16_t op, uint16_t flags, uint32_t count, const void *tail, size_t len)
{
	return proto_encode(msg, sizeof(msg), op, flags, &count, 4, tail, len);
}

static enum proto_error decode_only(uint16_t op, uint16_t flags, uint32_t count,
				    const void *tail, size_t len)
{
	struct proto_request r;
	void *copy;
	enum proto_error e = decode_len(encode(op, flags, count, tail, len), &r, &copy);

	free(copy);
	return e;
}

static const struct proto_point16 pts[6] = {
	{0, 0}, {-32768, 32767}, {32767, -32768}, {-1, 1}, {1919, 1079}, {-32767, 12}};

static bool points_read_back(const struct proto_request *r, const struct proto_points *p,
			     size_t n)
{
	enum proto_coords enc = proto_request_coords(r);

	for (size_t i = 0; i < n; i++) {
		struct proto_point64 q = proto_points_get(p, enc, i);

		if (q.x != pts[i].x || q.y != pts[i].y)
			return false;
	}
	return enc == PROTO_COORDS_I16;
}

static void test_round_trips(void)
{
	uint8_t tail[8 + sizeof(pts)];
	struct proto_request r;
	void *copy;

	struct proto_segments16_extent e;

	CHECK(decode_len(encode(PROTO_SEGMENTS, PROTO_I16, 3, pts, sizeof(pts)), &r, &copy) ==
			      PROTO_ERR_NONE &&
		      r.u.segments.count == 3 && points_read_back(&r, r.u.segments.pts, 6) &&
		      (const uint8_t *)r.u.segments.pts == (const uint8_t *)copy + 12,
	      "segments");
	/* the decoded extent is the segments' */
	proto_segments16_extent(pts, 3, &e);
	CHECK(!memcmp(&e, &r.u.segments.extent, sizeof(e)), "segments' extent");
	free(copy);
	CHECK(decode_len(encode(PROTO_POLYLINE, PROTO_I16 | PROTO_POLYLINE_CLOSED, 6, pts,
				sizeof(pts)),
			 &r, &copy) == PROTO_ERR_NONE &&
		      r.u.polyline.count == 6 && points_read_back(&r, r.u.polyline.pts, 6) &&
		      (r.flags & PROTO_POLYLINE_CLOSED),
	      "polyline");
	free(copy);
	memcpy(tail, (const uint32_t[2]){4, 2}, 8);
	memcpy(tail + 8, pts, sizeof(pts));
	for (int k = 0; k < 2; k++) {
		uint16_t op = k ? PROTO_POLYGONS : PROTO_POLYGON;

		CHECK(decode_len(encode(op, PROTO_I16, 2, tail, sizeof(tail)), &r, &copy) ==
				      PROTO_ERR_NONE &&
			      r.u.polygon.ncontours == 2 && r.u.polygon.npoints == 6 &&
			      points_read_back(&r, r.u.polygon.pts, 6),
		      "%s", proto_opcode_name(op));
		free(copy);
	}
	CHECK(decode_only(PROTO_SEGMENTS, PROTO_I16, 0, NULL, 0) == PROTO_ERR_NONE, "no segments");
}

/* Every shorter message, and one point over or short, is BAD_SIZE. */
static void test_sizes(void)
{
	static const struct proto_point floats[6];
	uint8_t tail[8 + sizeof(pts) + 4];
	struct proto_request r;
	void *copy;
	size_t len = encode(PROTO_SEGMENTS, PROTO_I16, 3, pts, sizeof(pts));

	for (size_t l = 0; l < len; l++) {
		enum proto_error e = decode_len(l, &r, &copy);

		free(copy);
		CHECK(e == PROTO_ERR_BAD_SIZE, "segments cut to %zu bytes: %d", l, e);
	}
	CHECK(decode_only(PROTO_SEGMENTS, PROTO_I16, 3, pts, sizeof(pts) - 4) == PROTO_ERR_BAD_SIZE,
	      "an end short");
	CHECK(decode_only(PROTO_SEGMENTS, PROTO_I16, 2, pts, sizeof(pts) - 4) == PROTO_ERR_BAD_SIZE,
	      "an end over");
	CHECK(decode_only(PROTO_POLYLINE, PROTO_I16, 5, pts, sizeof(pts)) == PROTO_ERR_BAD_SIZE,
	      "a point over");
	CHECK(decode_only(PROTO_SEGMENTS, PROTO_I16, 3, floats, sizeof(floats)) == PROTO_ERR_BAD_SIZE,
	      "float32's size");
	CHECK(decode_only(PROTO_SEGMENTS, 0, 3, pts, sizeof(pts)) == PROTO_ERR_BAD_SIZE,
	      "int16's size as float32");
	memcpy(tail, (const uint32_t[2]){4, 3}, 8);
	memcpy(tail + 8, pts, sizeof(pts));
	CHECK(decode_only(PROTO_POLYGONS, PROTO_I16, 2, tail, 8 + sizeof(pts)) == PROTO_ERR_BAD_SIZE,
	      "7 points announced, 6 sent");
	CHECK(decode_only(PROTO_POLYGON, PROTO_I16, 2, tail, sizeof(tail)) == PROTO_ERR_NONE,
	      "7 points announced, 7 sent");
	CHECK(decode_only(PROTO_POLYGONS, PROTO_I16, 3, tail, 8) == PROTO_ERR_BAD_SIZE,
	      "counts cut");
}

static void test_limits(void)
{
	static struct proto_point16 many[PROTO_MAX_POINTS + 2];
	uint32_t counts[2] = {PROTO_MAX_POINTS, 1};

	CHECK(decode_only(PROTO_SEGMENTS, PROTO_I16, PROTO_MAX_SEGMENTS, many,
			  PROTO_MAX_POINTS * sizeof(*many)) == PROTO_ERR_NONE,
	      "the most segments");
	CHECK(decode_only(PROTO_SEGMENTS, PROTO_I16, PROTO_MAX_SEGMENTS + 1, many,
			  (PROTO_MAX_POINTS + 2) * sizeof(*many)) == PROTO_ERR_LIMIT,
	      "one segment more (the message would fit)");
	CHECK(decode_only(PROTO_POLYLINE, PROTO_I16, PROTO_MAX_POINTS + 1, many,
			  (PROTO_MAX_POINTS + 1) * sizeof(*many)) == PROTO_ERR_LIMIT,
	      "a point more than a polyline takes");
	CHECK(decode_only(PROTO_SEGMENTS, PROTO_I16, UINT32_MAX, NULL, 0) == PROTO_ERR_LIMIT,
	      "2^32 - 1 segments");
	CHECK(decode_only(PROTO_POLYGONS, PROTO_I16, 2, counts, sizeof(counts)) == PROTO_ERR_LIMIT,
	      "points over the limit in all");
	counts[0] = counts[1] = 0x80000000u;
	CHECK(decode_only(PROTO_POLYGONS, PROTO_I16, 2, counts, sizeof(counts)) == PROTO_ERR_LIMIT,
	      "a sum that wraps in 32 bits");
	CHECK(decode_only(PROTO_POLYGON, PROTO_I16, PROTO_MAX_CONTOURS + 1, NULL, 0) ==
		      PROTO_ERR_LIMIT,
	      "too many contours");
}

static void test_flags(void)
{
	static const uint16_t others[] = {PROTO_LINE, PROTO_RECT, PROTO_TESSELLATE, PROTO_MESH,
					  PROTO_IMAGE, PROTO_MOTION, PROTO_SET_COLOR};

	CHECK(decode_only(PROTO_SEGMENTS, PROTO_I16 | PROTO_F64, 3, pts, sizeof(pts)) ==
		      PROTO_ERR_BAD_VALUE,
	      "int16 and float64: int16's size");
	CHECK(decode_only(PROTO_SEGMENTS, PROTO_I16 | PROTO_F64, 3, NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "int16 and float64, no points");
	for (size_t i = 0; i < sizeof(others) / sizeof(others[0]); i++)
		CHECK(decode_only(others[i], PROTO_I16, 0, pts, sizeof(pts)) == PROTO_ERR_BAD_VALUE,
		      "int16 on %s", proto_opcode_name(others[i]));
}

/* The box of q[0..n) one point at a time: the reference. */
static void box_of(const struct proto_point16 *q, size_t n, int32_t box[4])
{
	box[0] = box[1] = INT32_MAX;
	box[2] = box[3] = INT32_MIN;
	for (size_t i = 0; i < n; i++) {
		box[0] = q[i].x < box[0] ? q[i].x : box[0];
		box[1] = q[i].y < box[1] ? q[i].y : box[1];
		box[2] = q[i].x > box[2] ? q[i].x : box[2];
		box[3] = q[i].y > box[3] ? q[i].y : box[3];
	}
}

/*
 * proto_points16_box (lanes of four points, then the rest) against the
 * box found point by point: every count 0 to 40 (each remainder of four,
 * no whole group, one), at every start in a buffer (4-byte points at any
 * 4-byte offset, as in a message), random values with the extremes
 * -32768 and 32767 and their neighbours placed at random, and the least
 * or greatest point in each lane and in the tail.
 */
static void test_box(void)
{
	static const int16_t edges[] = {-32768, -32767, -1, 0, 1, 32766, 32767};
	struct proto_point16 *buf = malloc(48 * sizeof(*buf));
	int bad = 0, runs = 0;

	srand(16);
	for (int it = 0; it < 20000; it++) {
		size_t n = (size_t)(it % 41), at = (size_t)(rand() % 8);
		int32_t want[4], got[4];

		for (size_t i = 0; i < 48; i++) {
			int k = rand() % 4;

			buf[i].x = k ? (int16_t)(rand() % 65536 - 32768) : edges[rand() % 7];
			buf[i].y = k == 1 ? edges[rand() % 7] : (int16_t)(rand() % 200 - 100);
		}
		box_of(buf + at, n, want);
		proto_points16_box(buf + at, n, got);
		runs++;
		if (memcmp(want, got, sizeof(want))) {
			bad++;
			CHECK(false, "n %zu at %zu: %d %d %d %d, want %d %d %d %d", n, at, got[0],
			      got[1], got[2], got[3], want[0], want[1], want[2], want[3]);
		}
	}
	CHECK(!bad, "%d of %d boxes differ", bad, runs);
	free(buf);
}

/* proto_segments16_extent's sums found segment by segment, in int64: spans, sides, dx, level. */
static void sums_of(const struct proto_point16 *q, size_t n, int64_t sums[4])
{
	memset(sums, 0, 4 * sizeof(*sums));
	for (size_t i = 0; i < n; i++) {
		int64_t dx = llabs((long long)q[2 * i + 1].x - q[2 * i].x);
		int64_t dy = llabs((long long)q[2 * i + 1].y - q[2 * i].y);

		sums[0] += dx * dy;
		sums[1] += dx + dy;
		sums[2] += dx;
		sums[3] += dy == 0 ? dx : 0;
	}
}

/* Point i of an extent test's buffer of kind 0 .. 3 (see test_segments_extent). */
static struct proto_point16 extent_point(int kind, size_t i)
{
	static const int16_t edges[] = {-32768, -32767, -1, 0, 1, 32766, 32767};

	if (kind == 0)
		return (struct proto_point16){(int16_t)(rand() % 2400 - 200),
					      (int16_t)(rand() % 1400 - 200)};
	if (kind == 1)
		return (struct proto_point16){
			rand() % 4 ? (int16_t)(rand() % 65536 - 32768) : edges[rand() % 7],
			rand() % 4 ? (int16_t)(rand() % 65536 - 32768) : edges[rand() % 7]};
	if (kind == 2)
		return (struct proto_point16){(int16_t)(i % 2 ? 16383 : -16384),
					      (int16_t)(rand() % 2 ? 16383 : -16384)};
	return (struct proto_point16){(int16_t)(rand() % 600), (int16_t)(rand() % 3)};
}

/*
 * proto_segments16_extent (lanes of four segments, then the rest; one at
 * a time when a box side reaches 2^15) against the box of the ends and the
 * sums found segment by segment: every count 0 to 40 at every start in a
 * buffer, ends spread over a screen (the lanes), over the whole int16
 * range with the extremes placed at random (sides past 2^15), ends just
 * under 2^15 apart on both axes, the lanes' greatest products, and ends
 * on three rows (every other segment level, and some of no length).
 */
static void test_segments_extent(void)
{
	struct proto_point16 *buf = malloc(96 * sizeof(*buf));
	int bad = 0, runs = 0;

	srand(17);
	for (int it = 0; it < 40000; it++) {
		size_t n = (size_t)(it % 41), at = (size_t)(rand() % 8);
		int kind = it / 41 % 4;
		struct proto_segments16_extent got;
		int32_t box[4];
		int64_t sums[4];

		for (size_t i = 0; i < 96; i++)
			buf[i] = extent_point(kind, i);
		box_of(buf + at, 2 * n, box);
		sums_of(buf + at, n, sums);
		proto_segments16_extent(buf + at, n, &got);
		runs++;
		if (memcmp(box, got.box, sizeof(box)) || sums[0] != got.spans ||
		    sums[1] != got.sides || sums[2] != got.dx || sums[3] != got.level) {
			bad++;
			CHECK(false,
			      "kind %d n %zu at %zu: spans %lld sides %lld dx %lld level %lld, "
			      "want %lld %lld %lld %lld",
			      kind, n, at, (long long)got.spans, (long long)got.sides,
			      (long long)got.dx, (long long)got.level, (long long)sums[0],
			      (long long)sums[1], (long long)sums[2], (long long)sums[3]);
		}
	}
	CHECK(!bad, "%d of %d extents differ", bad, runs);
	free(buf);
}

/*
 * A long extent (2^19 segments, 16 times PROTO_MAX_SEGMENTS, 32767 long on
 * both axes or level): the lanes' 32-bit sums carried into 64 bits before
 * they wrap (they would past 2^16 steps of four).
 */
static void test_segments_extent_long(void)
{
	size_t n = (size_t)1 << 19;
	struct proto_point16 *buf = malloc(2 * n * sizeof(*buf));
	struct proto_segments16_extent got;
	int64_t sums[4];

	for (size_t i = 0; i < n; i++) {
		buf[2 * i] = (struct proto_point16){-16384, (int16_t)(-16384 + (int)(i % 3))};
		buf[2 * i + 1] = (struct proto_point16){16383, (int16_t)(i % 2 ? -16384 : 16383)};
	}
	sums_of(buf, n, sums);
	proto_segments16_extent(buf, n, &got);
	CHECK(sums[0] == got.spans && sums[1] == got.sides && sums[2] == got.dx &&
		      sums[3] == got.level,
	      "spans %lld sides %lld dx %lld level %lld, want %lld %lld %lld %lld",
	      (long long)got.spans, (long long)got.sides, (long long)got.dx, (long long)got.level,
	      (long long)sums[0], (long long)sums[1], (long long)sums[2], (long long)sums[3]);
	free(buf);
}

int main(void)
{
	RUN(test_round_trips);
	RUN(test_sizes);
	RUN(test_limits);
	RUN(test_flags);
	RUN(test_box);
	RUN(test_segments_extent);
	RUN(test_segments_extent_long);
	return check_done();
}
