// SPDX-License-Identifier: MIT
/*
 * librasterd's batches: rd_segments() and rd_polygons() each queue exactly
 * one request, which the fake daemon decodes with proto into the caller's
 * geometry; arguments the library cannot send queue nothing.
 */
#include <math.h>
#include <stdlib.h>

#include "../check.h"
#include "client_peer.h"

static uint32_t buf[PROTO_MAX_MESSAGE / 4];

/* Flush and decode the next request; false unless it is valid and op. */
static bool next(struct rd_conn *c, int peer, uint16_t op, struct proto_request *r)
{
	if (rd_flush(c) < 0)
		return false;
	return peer_read(peer, buf, sizeof(buf), r) == PROTO_ERR_NONE && r->opcode == op;
}

/* Whether end i of a decoded SEGMENTS is p. */
static bool same_point(const struct proto_request *r, int i, struct rd_point p)
{
	struct proto_point64 q = proto_points_get(r->u.segments.pts, proto_request_f64(r), i);

	return q.x == p.x && q.y == p.y;
}

static void test_segments_carry_their_ends(void)
{
	struct rd_point ends[6] = {{1, 2}, {3, 4}, {-5, 6.5f}, {7, 8}, {1e20f, 0}, {0, -1e20f}};
	struct proto_request r;
	uint32_t before;
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	before = rd_last_request(c);
	CHECK(rd_segments(c, ends, 3) == 0 && rd_last_request(c) == before + 1, "one request");
	CHECK(next(c, peer, PROTO_SEGMENTS, &r) && r.u.segments.count == 3, "decodes");
	for (int i = 0; i < 3; i++)
		CHECK(same_point(&r, 2 * i, ends[2 * i]) &&
			      same_point(&r, 2 * i + 1, ends[2 * i + 1]),
		      "segment %d", i);
	CHECK(rd_segments(c, NULL, 0) == 0 && next(c, peer, PROTO_SEGMENTS, &r) &&
		      r.u.segments.count == 0,
	      "no segments");
	rd_disconnect(c);
	close(peer);
}

static void test_polygons_carry_their_points(void)
{
	struct rd_point pts[7] = {{0, 0}, {4, 0}, {0, 4}, {9, 9}, {12, 9}, {12, 12}, {9, 12}};
	uint32_t counts[3] = {3, 0, 4};
	struct proto_request r;
	uint32_t before;
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	before = rd_last_request(c);
	CHECK(rd_polygons(c, pts, counts, 3) == 0 && rd_last_request(c) == before + 1,
	      "one request");
	CHECK(next(c, peer, PROTO_POLYGONS, &r) && r.u.polygon.ncontours == 3 &&
		      r.u.polygon.npoints == 7,
	      "decodes");
	CHECK(!memcmp(r.u.polygon.counts, counts, sizeof(counts)), "counts");
	CHECK(!memcmp(r.u.polygon.pts, pts, sizeof(pts)), "points");
	rd_disconnect(c);
	close(peer);
}

static void test_bad_batches_queue_nothing(void)
{
	struct rd_point *big = calloc(PROTO_MAX_MESSAGE / 8, sizeof(*big));
	uint32_t counts[2] = {2, PROTO_MAX_MESSAGE / 8 - 2};
	uint32_t before;
	int peer;
	struct rd_conn *c = big ? peer_start(&peer) : NULL;

	if (!c) {
		free(big);
		return;
	}
	before = rd_last_request(c);
	CHECK(rd_segments(c, NULL, 1) == -EINVAL, "NULL ends");
	CHECK(rd_polygons(c, NULL, counts, 2) == -EINVAL, "NULL points");
	CHECK(rd_polygons(c, big, NULL, 2) == -EINVAL, "NULL counts");
	CHECK(rd_segments(c, big, PROTO_MAX_MESSAGE / 16) == -E2BIG, "segments over 1 MiB");
	CHECK(rd_polygons(c, big, counts, 2) == -E2BIG, "polygons over 1 MiB");
	CHECK(rd_last_request(c) == before, "no request numbers used");
	CHECK(rd_flush(c) == 0 && peer_pending(peer) == 0, "nothing written");
	big[1].x = NAN;
	CHECK(rd_segments(c, big, 1) == 0, "values are the daemon's to check");
	rd_disconnect(c);
	close(peer);
	free(big);
}

int main(void)
{
	RUN(test_segments_carry_their_ends);
	RUN(test_polygons_carry_their_points);
	RUN(test_bad_batches_queue_nothing);
	return check_done();
}
