// SPDX-License-Identifier: MIT
/*
 * Drawing state, drawing commands, the layer and present: each call encodes
 * one request into the connection's send buffer.
 */
#include <errno.h>
#include <string.h>

#include "client.h"

_Static_assert((int)RD_AA_ADAPTIVE == (int)PROTO_AA_ADAPTIVE, "aa modes");
_Static_assert((int)RD_FILL_EVEN_ODD == (int)PROTO_FILL_EVEN_ODD, "fill rules");
_Static_assert((int)RD_CAP_SQUARE == (int)PROTO_CAP_SQUARE, "caps");
_Static_assert((int)RD_JOIN_BEVEL == (int)PROTO_JOIN_BEVEL, "joins");

/* Queue a request that has a fixed payload and nothing after it. */
static int queue_fixed(struct rd_conn *c, uint16_t opcode, const void *payload,
		       size_t len)
{
	return conn_queue(c, opcode, 0, payload, len, NULL, 0);
}

int rd_set_color(struct rd_conn *c, uint32_t argb)
{
	struct proto_set_color m = { argb };

	return queue_fixed(c, PROTO_SET_COLOR, &m, sizeof(m));
}

int rd_set_aa(struct rd_conn *c, enum rd_aa mode, uint32_t seed)
{
	struct proto_set_aa m = { (uint32_t)mode, seed };

	return queue_fixed(c, PROTO_SET_AA, &m, sizeof(m));
}

int rd_set_stroke(struct rd_conn *c, float width, enum rd_cap cap,
		  enum rd_join join, float miter_limit)
{
	struct proto_set_stroke m = { width, (uint32_t)cap, (uint32_t)join, miter_limit };

	return queue_fixed(c, PROTO_SET_STROKE, &m, sizeof(m));
}

int rd_set_fill_rule(struct rd_conn *c, enum rd_fill_rule rule)
{
	struct proto_set_fill_rule m = { (uint32_t)rule };

	return queue_fixed(c, PROTO_SET_FILL_RULE, &m, sizeof(m));
}

int rd_set_clip(struct rd_conn *c, int32_t x, int32_t y, uint32_t w, uint32_t h)
{
	struct proto_set_clip m = { x, y, w, h };

	return queue_fixed(c, PROTO_SET_CLIP, &m, sizeof(m));
}

int rd_reset_clip(struct rd_conn *c)
{
	struct proto_set_clip m = { 0, 0, 0, 0 };

	return conn_queue(c, PROTO_SET_CLIP, PROTO_CLIP_RESET, &m, sizeof(m), NULL, 0);
}

int rd_clear(struct rd_conn *c, uint32_t argb)
{
	struct proto_clear m = { argb };

	return queue_fixed(c, PROTO_CLEAR, &m, sizeof(m));
}

int rd_line(struct rd_conn *c, float x0, float y0, float x1, float y1)
{
	struct proto_line m = { { x0, y0 }, { x1, y1 } };

	return queue_fixed(c, PROTO_LINE, &m, sizeof(m));
}

int rd_polyline(struct rd_conn *c, const struct rd_point *pts, uint32_t count,
		bool closed)
{
	struct proto_polyline m = { count };

	if (count && !pts)
		return -EINVAL;
	if (count > PROTO_MAX_MESSAGE / sizeof(*pts))
		return -E2BIG;
	return conn_queue(c, PROTO_POLYLINE, closed ? PROTO_POLYLINE_CLOSED : 0,
			  &m, sizeof(m), pts, (size_t)count * sizeof(*pts));
}

/* Queue POLYGON or POLYGONS: n point counts, then the points, as one tail. */
static int queue_runs(struct rd_conn *c, uint16_t opcode, const struct rd_point *pts,
		      const uint32_t *counts, uint32_t n)
{
	uint64_t npts = 0;
	size_t clen, plen;
	uint8_t *tail;

	if (n && !counts)
		return -EINVAL;
	if (n > PROTO_MAX_MESSAGE / 4)
		return -E2BIG;
	for (uint32_t i = 0; i < n; i++)
		npts += counts[i];
	if (npts && !pts)
		return -EINVAL;
	if (npts > PROTO_MAX_MESSAGE / sizeof(*pts))
		return -E2BIG;
	/* both bounded by the message size: no overflow, even with a 32-bit size_t */
	clen = (size_t)n * 4;
	plen = (size_t)npts * sizeof(*pts);
	tail = conn_scratch(c, clen + plen);
	if (!tail && clen + plen)
		return -ENOMEM;
	if (clen)
		memcpy(tail, counts, clen);
	if (plen)
		memcpy(tail + clen, pts, plen);
	return conn_queue(c, opcode, 0, &n, sizeof(n), tail, clen + plen);
}

int rd_polygon(struct rd_conn *c, const struct rd_point *pts,
	       const uint32_t *counts, uint32_t ncontours)
{
	return queue_runs(c, PROTO_POLYGON, pts, counts, ncontours);
}

int rd_polygons(struct rd_conn *c, const struct rd_point *pts,
		const uint32_t *counts, uint32_t npolygons)
{
	return queue_runs(c, PROTO_POLYGONS, pts, counts, npolygons);
}

int rd_segments(struct rd_conn *c, const struct rd_point *ends, uint32_t count)
{
	struct proto_segments m = { count };

	_Static_assert(sizeof(struct proto_line) == 2 * sizeof(*ends), "segment layout");
	if (count && !ends)
		return -EINVAL;
	if (count > PROTO_MAX_MESSAGE / sizeof(struct proto_line))
		return -E2BIG;
	return conn_queue(c, PROTO_SEGMENTS, 0, &m, sizeof(m), ends,
			  (size_t)count * sizeof(struct proto_line));
}

int rd_rect(struct rd_conn *c, float x, float y, float w, float h)
{
	struct proto_rect m = { x, y, w, h };

	return queue_fixed(c, PROTO_RECT, &m, sizeof(m));
}

int rd_layer(struct rd_conn *c, int32_t x, int32_t y, uint32_t w, uint32_t h,
	     int32_t z, bool visible)
{
	struct proto_set_layer m = { x, y, w, h, z, visible };

	return queue_fixed(c, PROTO_SET_LAYER, &m, sizeof(m));
}

int64_t rd_present(struct rd_conn *c)
{
	int ret = conn_queue(c, PROTO_PRESENT, 0, NULL, 0, NULL, 0);

	if (ret < 0)
		return ret;
	c->presents++;
	ret = conn_flush(c);
	if (ret < 0)
		return ret;
	return c->presents;
}
