// SPDX-License-Identifier: MIT
/*
 * proto: the batched requests SEGMENTS and POLYGONS. Round trips, both at
 * their limits, and every malformed form (wrong counts, too many, NaN and
 * Inf anywhere, undefined flags) refused with the error code proto.h
 * documents, and float64 batches; test_proto.c truncates them at every byte
 * with the other requests. Messages are decoded from exact-size heap copies so that
 * sanitizers catch any read past their end.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "proto.h"

static uint32_t msg[PROTO_MAX_MESSAGE / 4];

/* Encode op with a u32 count and tail, decode a heap copy of exactly len bytes. */
static enum proto_error round_trip(uint16_t op, uint16_t flags, uint32_t count, const void *tail,
				   size_t tail_len, size_t len_delta, struct proto_request *r,
				   void **copy)
{
	size_t len = proto_encode(msg, sizeof(msg), op, flags, &count, 4, tail, tail_len);
	const char *why = NULL;
	enum proto_error e;

	len -= len_delta;
	*copy = malloc(len ? len : 1);
	memcpy(*copy, msg, len);
	e = proto_decode_request(*copy, len, r, &why);
	if (e != PROTO_ERR_NONE && (!why || !*why))
		return PROTO_ERR_COUNT; /* every refusal must say why */
	return e;
}

static enum proto_error decode_only(uint16_t op, uint16_t flags, uint32_t count, const void *tail,
				    size_t tail_len)
{
	struct proto_request r;
	void *copy;
	enum proto_error e = round_trip(op, flags, count, tail, tail_len, 0, &r, &copy);

	free(copy);
	return e;
}

static void test_segments_round_trip(void)
{
	const struct proto_line l[3] = {
		{{0.5f, 1.5f}, {10, 2}}, {{-1e30f, 3}, {1e30f, -4}}, {{7, 7}, {7, 7}}};
	struct proto_request r;
	void *copy;

	CHECK(round_trip(PROTO_SEGMENTS, 0, 3, l, sizeof(l), 0, &r, &copy) == PROTO_ERR_NONE,
	      "decodes");
	CHECK(r.opcode == PROTO_SEGMENTS && r.u.segments.count == 3, "count %u",
	      r.u.segments.count);
	CHECK(!memcmp(r.u.segments.pts, l, sizeof(l)), "segments differ");
	CHECK((const uint8_t *)r.u.segments.pts == (const uint8_t *)copy + 12,
	      "segments do not point into the message");
	free(copy);
	CHECK(decode_only(PROTO_SEGMENTS, 0, 0, NULL, 0) == PROTO_ERR_NONE, "no segments");
	CHECK(!strcmp(proto_opcode_name(PROTO_SEGMENTS), "segments"), "name");
}

static void test_segments_at_the_limit(void)
{
	static struct proto_line l[PROTO_MAX_SEGMENTS + 1];
	struct proto_request r;
	void *copy;

	/* the most allowed, then one more (the message would still fit 1 MiB) */
	CHECK(round_trip(PROTO_SEGMENTS, 0, PROTO_MAX_SEGMENTS, l,
			 PROTO_MAX_SEGMENTS * sizeof(*l), 0, &r, &copy) == PROTO_ERR_NONE &&
		      r.u.segments.count == PROTO_MAX_SEGMENTS,
	      "the maximum");
	free(copy);
	CHECK(decode_only(PROTO_SEGMENTS, 0, PROTO_MAX_SEGMENTS + 1, l, sizeof(l)) ==
		      PROTO_ERR_LIMIT,
	      "one over the maximum");
	CHECK(decode_only(PROTO_SEGMENTS, 0, UINT32_MAX, l, sizeof(*l)) == PROTO_ERR_LIMIT,
	      "count 2^32 - 1");
}

static void test_segments_wrong_counts(void)
{
	const struct proto_line l[3] = {{{0, 0}, {1, 1}}, {{2, 2}, {3, 3}}, {{4, 4}, {5, 5}}};
	struct proto_request r;
	void *copy;

	CHECK(decode_only(PROTO_SEGMENTS, 0, 3, l, 2 * sizeof(*l)) == PROTO_ERR_BAD_SIZE,
	      "3 announced, 2 present");
	CHECK(decode_only(PROTO_SEGMENTS, 0, 2, l, 3 * sizeof(*l)) == PROTO_ERR_BAD_SIZE,
	      "2 announced, 3 present");
	CHECK(decode_only(PROTO_SEGMENTS, 0, 1, l, 8) == PROTO_ERR_BAD_SIZE, "half a segment");
	CHECK(decode_only(PROTO_SEGMENTS, 0, 0, l, 4) == PROTO_ERR_BAD_SIZE, "a stray word");
	/* no count at all: only the header */
	CHECK(round_trip(PROTO_SEGMENTS, 0, 0, NULL, 0, 4, &r, &copy) == PROTO_ERR_BAD_SIZE,
	      "no count");
	free(copy);
	CHECK(decode_only(PROTO_SEGMENTS, 1, 1, l, sizeof(*l)) == PROTO_ERR_BAD_VALUE, "flag 1");
}

static void test_segments_not_finite(void)
{
	const float bad[] = {NAN, INFINITY, -INFINITY};

	for (int k = 0; k < 3; k++) {
		for (int i = 0; i < 3 * 4; i++) {
			struct proto_line l[3] = {
				{{0, 0}, {1, 1}}, {{2, 2}, {3, 3}}, {{4, 4}, {5, 5}}};

			((float *)l)[i] = bad[k];
			CHECK(decode_only(PROTO_SEGMENTS, 0, 3, l, sizeof(l)) ==
				      PROTO_ERR_BAD_VALUE,
			      "value %d at float %d", k, i);
		}
	}
}

/* counts, then the points (all zero unless pts is given), as one tail. */
static size_t runs_tail(uint8_t *tail, const uint32_t *counts, uint32_t n,
			const struct proto_point *pts)
{
	size_t np = 0;

	for (uint32_t i = 0; i < n; i++)
		np += counts[i];
	memcpy(tail, counts, n * 4);
	if (pts)
		memcpy(tail + n * 4, pts, np * 8);
	else
		memset(tail + n * 4, 0, np * 8);
	return n * 4 + np * 8;
}

static void test_polygons_round_trip(void)
{
	const uint32_t counts[3] = {3, 0, 4};
	const struct proto_point pts[7] = {{0, 0}, {1, 0}, {0, 1}, {5, 5}, {6, 5}, {6, 6}, {5, 6}};
	uint8_t tail[256];
	size_t tl = runs_tail(tail, counts, 3, pts);
	struct proto_request r;
	void *copy;

	CHECK(round_trip(PROTO_POLYGONS, 0, 3, tail, tl, 0, &r, &copy) == PROTO_ERR_NONE,
	      "decodes");
	CHECK(r.opcode == PROTO_POLYGONS && r.u.polygon.ncontours == 3 &&
		      r.u.polygon.npoints == 7,
	      "counts %u %u", r.u.polygon.ncontours, r.u.polygon.npoints);
	CHECK(!memcmp(r.u.polygon.counts, counts, sizeof(counts)), "polygon counts");
	CHECK(!memcmp(r.u.polygon.pts, pts, sizeof(pts)), "points differ");
	free(copy);
	CHECK(decode_only(PROTO_POLYGONS, 0, 0, NULL, 0) == PROTO_ERR_NONE, "no polygons");
	CHECK(!strcmp(proto_opcode_name(PROTO_POLYGONS), "polygons"), "name");
}

static void test_polygons_at_the_limits(void)
{
	static uint32_t counts[PROTO_MAX_CONTOURS + 1];
	static uint8_t tail[(PROTO_MAX_CONTOURS + 1) * 4 + (PROTO_MAX_POINTS + 1) * 8];
	uint32_t n = PROTO_MAX_CONTOURS;

	for (uint32_t i = 0; i < n; i++)
		counts[i] = PROTO_MAX_POINTS / n;
	CHECK(decode_only(PROTO_POLYGONS, 0, n, tail, runs_tail(tail, counts, n, NULL)) ==
		      PROTO_ERR_NONE,
	      "4096 polygons, 65536 points");
	counts[n - 1]++;
	CHECK(decode_only(PROTO_POLYGONS, 0, n, tail, runs_tail(tail, counts, n, NULL)) ==
		      PROTO_ERR_LIMIT,
	      "one point more");
	counts[n - 1]--;
	counts[n] = 0;
	CHECK(decode_only(PROTO_POLYGONS, 0, n + 1, tail, runs_tail(tail, counts, n + 1, NULL)) ==
		      PROTO_ERR_LIMIT,
	      "one polygon more");
}

static void test_polygons_wrong_counts(void)
{
	uint32_t w[16] = {0};
	uint8_t tail[256];
	struct proto_request r;
	void *copy;

	CHECK(decode_only(PROTO_POLYGONS, 0, 3, w, 8) == PROTO_ERR_BAD_SIZE,
	      "3 counts announced, 2 present");
	w[0] = w[1] = 0x80000000u;
	CHECK(decode_only(PROTO_POLYGONS, 0, 2, w, 8) == PROTO_ERR_LIMIT, "sum wraps in 32 bits");
	w[0] = PROTO_MAX_POINTS;
	w[1] = 1;
	CHECK(decode_only(PROTO_POLYGONS, 0, 2, w, 8) == PROTO_ERR_LIMIT, "sum over the limit");
	w[0] = 3;
	w[1] = 1;
	CHECK(decode_only(PROTO_POLYGONS, 0, 2, tail, runs_tail(tail, w, 2, NULL) - 8) ==
		      PROTO_ERR_BAD_SIZE,
	      "4 points announced, 3 present");
	CHECK(decode_only(PROTO_POLYGONS, 0, 2, tail, runs_tail(tail, w, 2, NULL) + 8) ==
		      PROTO_ERR_BAD_SIZE,
	      "4 points announced, 5 present");
	CHECK(round_trip(PROTO_POLYGONS, 0, 0, NULL, 0, 4, &r, &copy) == PROTO_ERR_BAD_SIZE,
	      "no count");
	free(copy);
	CHECK(decode_only(PROTO_POLYGONS, 0x2000, 0, NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "flag 0x2000");
}

static void test_polygons_not_finite(void)
{
	const uint32_t counts[2] = {3, 3};
	uint8_t tail[256];

	for (int i = 0; i < 12; i++) {
		struct proto_point pts[6] = {{0, 0}, {1, 0}, {0, 1}, {5, 5}, {6, 5}, {6, 6}};

		((float *)pts)[i] = i % 2 ? -INFINITY : NAN;
		CHECK(decode_only(PROTO_POLYGONS, 0, 2, tail, runs_tail(tail, counts, 2, pts)) ==
			      PROTO_ERR_BAD_VALUE,
		      "float %d", i);
	}
}

/*
 * Batches of float64 points: 16 bytes a point, so a count sized for float32
 * points is refused, and the message limit comes before the point limits
 * (32767 segments fit in one message, PROTO_MAX_SEGMENTS do not).
 */
static void test_batches_in_float64(void)
{
	static double ends[PROTO_MAX_SEGMENTS * 4];
	const uint32_t counts[2] = {3, 1};
	uint8_t tail[8 + 4 * 16] = {0};
	uint32_t most = (PROTO_MAX_MESSAGE - 12) / 32;
	struct proto_request r;
	void *copy;

	ends[4 * most - 1] = 10000030.5;
	CHECK(round_trip(PROTO_SEGMENTS, PROTO_F64, most, ends, (size_t)most * 32, 0, &r, &copy) ==
			      PROTO_ERR_NONE &&
		      r.u.segments.count == most &&
		      proto_points_get(r.u.segments.pts, true, 2 * most - 1).y == 10000030.5,
	      "32767 float64 segments");
	free(copy);
	CHECK(proto_encode(msg, sizeof(msg), PROTO_SEGMENTS, PROTO_F64, &most, 4, ends,
			   (size_t)PROTO_MAX_SEGMENTS * 32) == 0,
	      "PROTO_MAX_SEGMENTS float64 segments fit no message");
	CHECK(decode_only(PROTO_SEGMENTS, PROTO_F64, 2, ends, 2 * 16) == PROTO_ERR_BAD_SIZE,
	      "float64 segments sized as float32");
	memcpy(tail, counts, sizeof(counts));
	CHECK(decode_only(PROTO_POLYGONS, PROTO_F64, 2, tail, sizeof(tail)) == PROTO_ERR_NONE,
	      "float64 polygons");
	CHECK(decode_only(PROTO_POLYGONS, PROTO_F64, 2, tail, 8 + 4 * 8) == PROTO_ERR_BAD_SIZE,
	      "float64 polygons sized as float32");
	CHECK(decode_only(PROTO_POLYGONS, PROTO_F64 | 1, 2, tail, sizeof(tail)) ==
		      PROTO_ERR_BAD_VALUE,
	      "an undefined flag beside PROTO_F64");
}

int main(void)
{
	RUN(test_segments_round_trip);
	RUN(test_segments_at_the_limit);
	RUN(test_segments_wrong_counts);
	RUN(test_segments_not_finite);
	RUN(test_polygons_round_trip);
	RUN(test_polygons_at_the_limits);
	RUN(test_polygons_wrong_counts);
	RUN(test_polygons_not_finite);
	RUN(test_batches_in_float64);
	return check_done();
}
