// SPDX-License-Identifier: MIT
/*
 * Drawing state, drawing commands, the layer and present: each call encodes
 * one request into the connection's send buffer. The float and the double
 * drawing calls share one encoder of coordinates, which picks the wire's
 * float32 or float64 by the values; meshes pick theirs the same way.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <string.h>

#include "client.h"

_Static_assert((int)RD_AA_ADAPTIVE == (int)PROTO_AA_ADAPTIVE, "aa modes");
_Static_assert((int)RD_FILL_EVEN_ODD == (int)PROTO_FILL_EVEN_ODD, "fill rules");
_Static_assert((int)RD_CAP_SQUARE == (int)PROTO_CAP_SQUARE, "caps");
_Static_assert(RD_CAPS_I16 == PROTO_CAPS_I16, "caps");
_Static_assert(sizeof(struct rd_point16) == sizeof(struct proto_point16), "point16");
_Static_assert((int)RD_JOIN_BEVEL == (int)PROTO_JOIN_BEVEL, "joins");
_Static_assert(sizeof(struct rd_dpoint) == sizeof(struct proto_point64), "double points");
_Static_assert((int)RD_TRIANGLE_FAN == (int)PROTO_TOPO_FAN, "topologies");
_Static_assert((int)RD_DEPTH_ALWAYS == (int)PROTO_DEPTH_ALWAYS, "depth functions");
_Static_assert((int)RD_METHOD_TESSELLATE == (int)PROTO_METHOD_TESSELLATE, "fill methods");
_Static_assert(RD_VERTEX_COLOR == PROTO_VERTEX_COLOR && RD_VERTEX_Z == PROTO_VERTEX_Z &&
		       RD_VERTEX_W == PROTO_VERTEX_W && RD_VERTEX_UV == PROTO_VERTEX_UV &&
		       RD_VERTEX_ALL == PROTO_VERTEX_ALL,
	       "vertex attributes");
_Static_assert(RD_BUFFER_DEPTH == PROTO_BUFFER_DEPTH, "buffers");
_Static_assert((int)RD_BLEND_DST_OUT == (int)PROTO_BLEND_DST_OUT, "blend operators");

/* Queue a request that has a fixed payload and nothing after it. */
static int queue_fixed(struct rd_conn *c, uint16_t opcode, const void *payload, size_t len)
{
	return conn_queue(c, opcode, 0, payload, len, NULL, 0);
}

int rd_set_color(struct rd_conn *c, uint32_t argb)
{
	struct proto_set_color m = {argb};

	return queue_fixed(c, PROTO_SET_COLOR, &m, sizeof(m));
}

int rd_set_aa(struct rd_conn *c, enum rd_aa mode, uint32_t seed)
{
	struct proto_set_aa m = {(uint32_t)mode, seed};

	return queue_fixed(c, PROTO_SET_AA, &m, sizeof(m));
}

int rd_set_stroke(struct rd_conn *c, float width, enum rd_cap cap, enum rd_join join,
		  float miter_limit)
{
	struct proto_set_stroke m = {width, (uint32_t)cap, (uint32_t)join, miter_limit};

	return queue_fixed(c, PROTO_SET_STROKE, &m, sizeof(m));
}

int rd_set_fill_rule(struct rd_conn *c, enum rd_fill_rule rule)
{
	struct proto_set_fill_rule m = {(uint32_t)rule};

	return queue_fixed(c, PROTO_SET_FILL_RULE, &m, sizeof(m));
}

int rd_set_clip(struct rd_conn *c, int32_t x, int32_t y, uint32_t w, uint32_t h)
{
	struct proto_set_clip m = {x, y, w, h};

	return queue_fixed(c, PROTO_SET_CLIP, &m, sizeof(m));
}

int rd_reset_clip(struct rd_conn *c)
{
	struct proto_set_clip m = {0, 0, 0, 0};

	return conn_queue(c, PROTO_SET_CLIP, PROTO_CLIP_RESET, &m, sizeof(m), NULL, 0);
}

int rd_set_depth(struct rd_conn *c, bool enable, enum rd_depth_func func, bool write)
{
	struct proto_set_depth m = {enable, (uint32_t)func, write};

	return queue_fixed(c, PROTO_SET_DEPTH, &m, sizeof(m));
}

int rd_clear_depth(struct rd_conn *c, float z)
{
	struct proto_clear_depth m = {z};

	return queue_fixed(c, PROTO_CLEAR_DEPTH, &m, sizeof(m));
}

int rd_free_buffers(struct rd_conn *c, uint32_t buffers)
{
	struct proto_free_buffers m = {buffers};

	return queue_fixed(c, PROTO_FREE_BUFFERS, &m, sizeof(m));
}

int rd_set_fill_method(struct rd_conn *c, enum rd_fill_method method)
{
	struct proto_set_fill_method m = {(uint32_t)method};

	return queue_fixed(c, PROTO_SET_FILL_METHOD, &m, sizeof(m));
}

int rd_set_blend(struct rd_conn *c, enum rd_blend op)
{
	struct proto_set_blend m = {(uint32_t)op};

	return queue_fixed(c, PROTO_SET_BLEND, &m, sizeof(m));
}

int rd_clear(struct rd_conn *c, uint32_t argb)
{
	struct proto_clear m = {argb};

	return queue_fixed(c, PROTO_CLEAR, &m, sizeof(m));
}

/*
 * Coordinates as a caller gave them: n floats, or n doubles (two per
 * point; RECT's x, y, w, h are four).
 */
struct coords {
	const void *v;
	size_t n;
	bool dbl;
};

/*
 * Whether float32 carries the double v as it is: a float exactly (out of
 * float's range it is not), or NaN or Inf, which the daemon refuses alike.
 */
static bool is_float(double v)
{
	return !isfinite(v) || (fabs(v) <= FLT_MAX && (double)(float)v == v);
}

static double coord(struct coords v, size_t i)
{
	double d;

	memcpy(&d, (const uint8_t *)v.v + i * sizeof(d), sizeof(d));
	return d;
}

/* Whether the coordinates travel as float64: doubles, one of them not a float. */
static bool coords_f64(struct coords v)
{
	for (size_t i = 0; v.dbl && i < v.n; i++)
		if (!is_float(coord(v, i)))
			return true;
	return false;
}

/* Write the coordinates to dst as float64 when f64, else as float32. */
static void coords_write(uint8_t *dst, struct coords v, bool f64)
{
	if (v.dbl == f64) {
		memcpy(dst, v.v, v.n * (f64 ? sizeof(double) : sizeof(float)));
		return;
	}
	for (size_t i = 0; i < v.n; i++) {
		float f = (float)coord(v, i);

		memcpy(dst + i * sizeof(f), &f, sizeof(f));
	}
}

/*
 * A request made of coordinates: a fixed payload (a u32 count; IMAGE's id
 * and filter; none for LINE and RECT), counts of points, then the
 * coordinates.
 */
struct coords_request {
	uint16_t opcode, flags;
	const void *head; /* the payload, head_len bytes; NULL when none */
	size_t head_len;
	const uint32_t *runs; /* POLYGON(S): nruns point counts; else NULL */
	uint32_t nruns;
	struct coords v;
};

/*
 * Queue q with its coordinates as float32 when each survives the narrowing
 * and as float64 (PROTO_F64) when not, so the daemon draws the numbers the
 * caller gave. Copies through the scratch buffer only when the parts are
 * not one array already or the values must be narrowed.
 */
static int queue_coords(struct rd_conn *c, const struct coords_request *q)
{
	bool f64 = coords_f64(q->v);
	uint16_t flags = q->flags | (f64 ? PROTO_F64 : 0);
	size_t hlen = q->head_len;
	size_t rlen = (size_t)q->nruns * sizeof(*q->runs);
	size_t vlen;
	uint8_t *tail;

	/* runs are bounded by the caller; n by this: no overflow, even with a 32-bit size_t */
	if (q->v.n > PROTO_MAX_MESSAGE / sizeof(float))
		return -E2BIG;
	vlen = q->v.n * (f64 ? sizeof(double) : sizeof(float));
	if (hlen + rlen + vlen > PROTO_MAX_MESSAGE)
		return -E2BIG;
	if (!q->runs && f64 == q->v.dbl)
		return conn_queue(c, q->opcode, flags, q->head, hlen, q->v.v, vlen);
	tail = conn_scratch(c, rlen + vlen);
	if (!tail && rlen + vlen)
		return -ENOMEM;
	if (rlen)
		memcpy(tail, q->runs, rlen);
	if (vlen)
		coords_write(tail + rlen, q->v, f64);
	return conn_queue(c, q->opcode, flags, q->head, hlen, tail, rlen + vlen);
}

int draw_queue_coords(struct rd_conn *c, uint16_t opcode, const void *payload, size_t len,
		      const void *v, size_t n, bool dbl)
{
	struct coords_request q = {opcode, 0, payload, len, NULL, 0, {v, n, dbl}};

	return queue_coords(c, &q);
}

/* LINE or RECT: four coordinates and nothing else. */
static int queue_four(struct rd_conn *c, uint16_t opcode, struct coords v)
{
	return draw_queue_coords(c, opcode, NULL, 0, v.v, v.n, v.dbl);
}

int rd_line(struct rd_conn *c, float x0, float y0, float x1, float y1)
{
	return queue_four(c, PROTO_LINE,
			  (struct coords){(const float[4]){x0, y0, x1, y1}, 4, false});
}

int rd_rect(struct rd_conn *c, float x, float y, float w, float h)
{
	return queue_four(c, PROTO_RECT, (struct coords){(const float[4]){x, y, w, h}, 4, false});
}

int rd_line_d(struct rd_conn *c, double x0, double y0, double x1, double y1)
{
	return queue_four(c, PROTO_LINE,
			  (struct coords){(const double[4]){x0, y0, x1, y1}, 4, true});
}

int rd_rect_d(struct rd_conn *c, double x, double y, double w, double h)
{
	return queue_four(c, PROTO_RECT, (struct coords){(const double[4]){x, y, w, h}, 4, true});
}

/* POLYLINE or SEGMENTS: a count, then npts points. */
static int queue_points(struct rd_conn *c, uint16_t opcode, uint16_t flags, uint32_t count,
			const void *pts, uint64_t npts, bool dbl)
{
	struct coords_request q = {opcode, flags, &count, sizeof(count), NULL, 0, {pts, 0, dbl}};

	if (npts && !pts)
		return -EINVAL;
	if (npts > PROTO_MAX_MESSAGE / sizeof(struct proto_point))
		return -E2BIG;
	q.v.n = (size_t)npts * 2;
	return queue_coords(c, &q);
}

int rd_polyline(struct rd_conn *c, const struct rd_point *pts, uint32_t count, bool closed)
{
	return queue_points(c, PROTO_POLYLINE, closed ? PROTO_POLYLINE_CLOSED : 0, count, pts,
			    count, false);
}

int rd_polyline_d(struct rd_conn *c, const struct rd_dpoint *pts, uint32_t count, bool closed)
{
	return queue_points(c, PROTO_POLYLINE, closed ? PROTO_POLYLINE_CLOSED : 0, count, pts,
			    count, true);
}

int rd_segments(struct rd_conn *c, const struct rd_point *ends, uint32_t count)
{
	return queue_points(c, PROTO_SEGMENTS, 0, count, ends, 2 * (uint64_t)count, false);
}

int rd_segments_d(struct rd_conn *c, const struct rd_dpoint *ends, uint32_t count)
{
	return queue_points(c, PROTO_SEGMENTS, 0, count, ends, 2 * (uint64_t)count, true);
}

/*
 * A request of int16 points (PROTO_I16): the count (head, 4 bytes), nruns
 * point counts when runs is not NULL, then npts points, sent as they are.
 */
static int queue16(struct rd_conn *c, uint16_t opcode, uint16_t flags, uint32_t count,
		   const uint32_t *runs, const struct rd_point16 *pts, uint64_t npts)
{
	size_t rlen = runs ? (size_t)count * sizeof(*runs) : 0, vlen;
	uint8_t *tail;

	if (!(c->info.caps & RD_CAPS_I16))
		return -EOPNOTSUPP;
	if (npts && !pts)
		return -EINVAL;
	if (npts > PROTO_MAX_MESSAGE / sizeof(*pts) || rlen > PROTO_MAX_MESSAGE)
		return -E2BIG;
	vlen = (size_t)npts * sizeof(*pts);
	if (sizeof(count) + rlen + vlen > PROTO_MAX_MESSAGE)
		return -E2BIG;
	if (!rlen)
		return conn_queue(c, opcode, flags | PROTO_I16, &count, sizeof(count), pts, vlen);
	tail = conn_scratch(c, rlen + vlen);
	if (!tail)
		return -ENOMEM;
	memcpy(tail, runs, rlen);
	if (vlen)
		memcpy(tail + rlen, pts, vlen);
	return conn_queue(c, opcode, flags | PROTO_I16, &count, sizeof(count), tail, rlen + vlen);
}

/* The points of n runs of counts[i] points each, in *npts; -EINVAL, -E2BIG. */
static int sum_counts(const uint32_t *counts, uint32_t n, uint64_t *npts)
{
	*npts = 0;
	if (n && !counts)
		return -EINVAL;
	if (n > PROTO_MAX_MESSAGE / 4)
		return -E2BIG;
	for (uint32_t i = 0; i < n; i++)
		*npts += counts[i];
	return 0;
}

/* POLYGON(S) of int16 points: counts[i] points each, n of them. */
static int queue_runs16(struct rd_conn *c, uint16_t opcode, const struct rd_point16 *pts,
			const uint32_t *counts, uint32_t n)
{
	uint64_t npts;
	int ret = sum_counts(counts, n, &npts);

	return ret ? ret : queue16(c, opcode, 0, n, counts, pts, npts);
}

int rd_polyline16(struct rd_conn *c, const struct rd_point16 *pts, uint32_t count, bool closed)
{
	return queue16(c, PROTO_POLYLINE, closed ? PROTO_POLYLINE_CLOSED : 0, count, NULL, pts,
		       count);
}

int rd_segments16(struct rd_conn *c, const struct rd_point16 *ends, uint32_t count)
{
	return queue16(c, PROTO_SEGMENTS, 0, count, NULL, ends, 2 * (uint64_t)count);
}

int rd_polygon16(struct rd_conn *c, const struct rd_point16 *pts, const uint32_t *counts,
		 uint32_t ncontours)
{
	return queue_runs16(c, PROTO_POLYGON, pts, counts, ncontours);
}

int rd_polygons16(struct rd_conn *c, const struct rd_point16 *pts, const uint32_t *counts,
		  uint32_t npolygons)
{
	return queue_runs16(c, PROTO_POLYGONS, pts, counts, npolygons);
}

int draw_queue_runs(struct rd_conn *c, uint16_t opcode, const void *head, size_t len,
		    const void *pts, const uint32_t *counts, uint32_t n, bool dbl)
{
	struct coords_request q = {opcode, 0, head ? head : &n, head ? len : sizeof(n),
				   counts, n, {pts, 0, dbl}};
	uint64_t npts;
	int ret = sum_counts(counts, n, &npts);

	if (ret)
		return ret;
	if (npts && !pts)
		return -EINVAL;
	if (npts > PROTO_MAX_MESSAGE / sizeof(struct proto_point))
		return -E2BIG;
	q.v.n = (size_t)npts * 2;
	return queue_coords(c, &q);
}

int rd_polygon(struct rd_conn *c, const struct rd_point *pts, const uint32_t *counts,
	       uint32_t ncontours)
{
	return draw_queue_runs(c, PROTO_POLYGON, NULL, 0, pts, counts, ncontours, false);
}

int rd_polygon_d(struct rd_conn *c, const struct rd_dpoint *pts, const uint32_t *counts,
		 uint32_t ncontours)
{
	return draw_queue_runs(c, PROTO_POLYGON, NULL, 0, pts, counts, ncontours, true);
}

int rd_polygons(struct rd_conn *c, const struct rd_point *pts, const uint32_t *counts,
		uint32_t npolygons)
{
	return draw_queue_runs(c, PROTO_POLYGONS, NULL, 0, pts, counts, npolygons, false);
}

int rd_polygons_d(struct rd_conn *c, const struct rd_dpoint *pts, const uint32_t *counts,
		  uint32_t npolygons)
{
	return draw_queue_runs(c, PROTO_POLYGONS, NULL, 0, pts, counts, npolygons, true);
}

/* Whether a vertex sends a coordinate that float32 does not hold. */
static bool vertex_f64(const struct rd_vertex *v, uint32_t attrs)
{
	if (!is_float(v->x) || !is_float(v->y))
		return true;
	if ((attrs & RD_VERTEX_Z) && !is_float(v->z))
		return true;
	if ((attrs & RD_VERTEX_W) && !is_float(v->w))
		return true;
	return (attrs & RD_VERTEX_UV) && (!is_float(v->u) || !is_float(v->v));
}

static bool vertices_f64(const struct rd_vertex *v, uint32_t n, uint32_t attrs)
{
	for (uint32_t i = 0; i < n; i++)
		if (vertex_f64(&v[i], attrs))
			return true;
	return false;
}

/* The wire's index size: u16 when every index fits, else u32; 0 without indices. */
static uint8_t index_size(const uint32_t *idx, uint32_t n)
{
	for (uint32_t i = 0; i < n; i++)
		if (idx[i] > UINT16_MAX)
			return 4;
	return n ? 2 : 0;
}

/* Bytes of a mesh's vertices and indices (the tail of its request) in the encoding f64 says. */
static uint64_t mesh_bytes(const struct proto_mesh *m, bool f64)
{
	return (uint64_t)m->nvertices * proto_vertex_size(m->attrs, f64) +
	       (uint64_t)m->nindices * m->index_size;
}

/* Whether a mesh request with a tail of len bytes fits in a message. */
static bool mesh_fits(uint64_t len)
{
	return len <= PROTO_MAX_MESSAGE &&
	       proto_message_size(sizeof(struct proto_mesh), (size_t)len) <= PROTO_MAX_MESSAGE;
}

/* The vertices and indices of m as the wire has them, to dst (proto_encode pads them). */
static void mesh_write(uint8_t *dst, const struct proto_mesh *m, bool f64,
		       const struct rd_vertex *v, const uint32_t *idx)
{
	for (uint32_t i = 0; i < m->nvertices; i++) {
		struct proto_vertex64 p = {v[i].x, v[i].y, v[i].z, v[i].w,
					   v[i].u, v[i].v, v[i].color};

		dst = proto_vertex_put(dst, &p, m->attrs, f64);
	}
	for (uint32_t i = 0; i < m->nindices; i++) {
		uint16_t s = (uint16_t)idx[i];

		memcpy(dst, m->index_size == 2 ? (const void *)&s : (const void *)&idx[i],
		       m->index_size);
		dst += m->index_size;
	}
}

int rd_mesh(struct rd_conn *c, const struct rd_vertex *v, uint32_t nv, const uint32_t *idx,
	    uint32_t ni, enum rd_topology topology, uint32_t attrs)
{
	struct proto_mesh m = {nv, ni, (uint16_t)attrs, (uint8_t)topology, 0};
	uint64_t len;
	uint8_t *tail;
	bool f64;

	if ((nv && !v) || (ni && !idx) || (attrs & ~RD_VERTEX_ALL) ||
	    (unsigned)topology > RD_TRIANGLE_FAN)
		return -EINVAL;
	/* the smallest encoding first, so that a mesh far too big is not scanned */
	m.index_size = ni ? 2 : 0;
	if (!mesh_fits(mesh_bytes(&m, false)))
		return -E2BIG;
	m.index_size = index_size(idx, ni);
	f64 = vertices_f64(v, nv, attrs);
	len = mesh_bytes(&m, f64);
	if (!mesh_fits(len))
		return -E2BIG;
	tail = conn_scratch(c, (size_t)len);
	if (!tail && len)
		return -ENOMEM;
	if (len)
		mesh_write(tail, &m, f64, v, idx);
	return conn_queue(c, PROTO_MESH, f64 ? PROTO_F64 : 0, &m, sizeof(m), tail, (size_t)len);
}

int rd_layer(struct rd_conn *c, int32_t x, int32_t y, uint32_t w, uint32_t h, int32_t z,
	     bool visible)
{
	struct proto_set_layer m = {x, y, w, h, z, visible};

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
