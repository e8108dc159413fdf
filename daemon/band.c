/* SPDX-License-Identifier: MIT */
#include <math.h>

#include "band.h"
#include "minmax.h"

/* Rows of clip that [min(a, b) - pad, max(a, b) + pad] meets. */
static uint64_t rows_met(double a, double b, double pad, struct raster_rect clip)
{
	double lo = max_d(min_d(a, b) - pad, clip.y0), hi = min_d(max_d(a, b) + pad, clip.y1);

	return hi >= lo ? (uint64_t)(hi - lo) + 1 : 0;
}

/* The closed contours of a fill: one edge from each point to the next. */
static uint64_t fill_cost(const struct proto_points *p, bool f64, const uint32_t *counts,
			  uint32_t n, struct raster_rect clip)
{
	uint64_t cost = 0;

	for (size_t i = 0, k = 0; i < n; k += counts[i++]) {
		for (uint32_t j = 0; j < counts[i]; j++)
			cost += rows_met(proto_points_get(p, f64, k + j).y,
					 proto_points_get(p, f64, k + (j + 1) % counts[i]).y, 0,
					 clip);
	}
	return cost;
}

/* How a stroke's segments are drawn. */
struct pen {
	double pad;    /* half width and AA */
	bool hairline; /* aliased, 1 px: by pixels, not by an outline */
};

/*
 * A segment: an aliased hairline by its pixels in the clip's rows (summed,
 * then made edge rows); a wider or antialiased one by its outline's two
 * sides and a join or cap at its end.
 */
static uint64_t segment_cost(struct proto_point64 a, struct proto_point64 b, const struct pen *pen,
			     struct raster_rect clip)
{
	if (pen->hairline) {
		double dx = fabs(b.x - a.x), dy = fabs(b.y - a.y);
		double rows = (double)rows_met(a.y, b.y, 0, clip);
		/* no more columns than the clip has: the rest is not drawn */
		double cols = min_d(dx, (double)clip.x1 - clip.x0);

		return (uint64_t)min_d(rows * max_d(1, dx / max_d(dy, 1)), cols + rows);
	}
	return 2 * rows_met(a.y, b.y, pen->pad, clip) + rows_met(b.y, b.y, pen->pad, clip);
}

static uint64_t stroke_cost(const struct proto_request *req, const struct pen *pen,
			    struct raster_rect clip)
{
	const struct proto_points *p = req->u.polyline.pts;
	bool f64 = proto_request_f64(req);
	uint32_t n = req->u.polyline.count;
	uint64_t cost = 0;

	for (uint32_t i = 0; i + 1 < n; i++)
		cost += segment_cost(proto_points_get(p, f64, i), proto_points_get(p, f64, i + 1),
				     pen, clip);
	if (n > 1 && (req->flags & PROTO_POLYLINE_CLOSED))
		cost += segment_cost(proto_points_get(p, f64, n - 1), proto_points_get(p, f64, 0),
				     pen, clip);
	return cost;
}

uint64_t band_cost(const struct proto_request *req, const struct raster_style *st,
		   struct raster_rect clip, uint64_t *prep)
{
	struct pen pen = {raster_style_half_width(st) + 1,
			  st->line_width <= 1 && st->aa == RASTER_AA_NONE};
	uint64_t per_point = pen.hairline ? 1 : BAND_PREP_STROKE;
	const struct proto_points *l = req->u.segments.pts;
	bool f64 = proto_request_f64(req);
	uint64_t cost = 0;

	switch (req->opcode) {
	case PROTO_POLYGON:
	case PROTO_POLYGONS:
		*prep = (uint64_t)req->u.polygon.npoints * BAND_PREP_FILL;
		return fill_cost(req->u.polygon.pts, f64, req->u.polygon.counts,
				 req->u.polygon.ncontours, clip);
	case PROTO_POLYLINE:
		*prep = (uint64_t)req->u.polyline.count * per_point;
		cost = stroke_cost(req, &pen, clip);
		return pen.hairline ? cost / BAND_HAIRLINE_PIXELS : cost;
	case PROTO_SEGMENTS:
		*prep = (uint64_t)req->u.segments.count * 2 * per_point;
		for (uint32_t i = 0; i < req->u.segments.count; i++) {
			struct proto_point64 a = proto_points_get(l, f64, 2 * (size_t)i);
			struct proto_point64 b = proto_points_get(l, f64, 2 * (size_t)i + 1);

			cost += segment_cost(a, b, &pen, clip) +
				(pen.hairline ? 0 : rows_met(a.y, a.y, pen.pad, clip));
		}
		return pen.hairline ? cost / BAND_HAIRLINE_PIXELS : cost;
	default:
		*prep = 0;
		return 0;
	}
}

bool band_begin(struct band *b, struct raster_rect clip, uint64_t cost, uint64_t prep)
{
	int64_t h = (int64_t)clip.y1 - clip.y0;
	uint64_t n = cost / BAND_EDGE_ROWS;

	if (prep && n > cost / prep)
		n = cost / prep;
	if (n < 2 || h < 2 || clip.x0 >= clip.x1)
		return false;
	if (n > (uint64_t)h)
		n = (uint64_t)h;
	*b = (struct band){.clip = clip,
			   .next = clip.y0,
			   .rows = (int32_t)((h + (int64_t)n - 1) / (int64_t)n)};
	return true;
}

struct raster_rect band_next(struct band *b)
{
	struct raster_rect r = b->clip;

	r.y0 = b->next;
	r.y1 = b->clip.y1 - r.y0 > b->rows ? r.y0 + b->rows : b->clip.y1;
	b->next = r.y1;
	if (b->next >= b->clip.y1)
		b->rows = 0;
	return r;
}
