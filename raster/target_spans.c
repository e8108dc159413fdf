/* SPDX-License-Identifier: MIT */
/*
 * The pixels of each row that a draw through a target can write, from
 * the segments its pixels lie near (target.h, struct target_outline), so
 * that the apply step visits those spans alone rather than every pixel
 * of the draw's box: a 100-px line's box is ~70x90 pixels, its spans
 * a few pixels a row.
 *
 * A segment reaches row y (the pixels [y, y + 1) in y) where it lies
 * within pad of it: over y' in [y - pad, y + 1 + pad] the segment's x lie
 * within its line's x at the row's middle plus or minus |dx/dy| (1/2 +
 * pad), and within its ends' x; grown by pad that is the span. Each row's
 * span is the least and greatest of its segments' spans, pixels in
 * between included.
 */
#include <math.h>

#include "target.h"

/* Beyond this a coordinate is not measured: its products would lose the pixels' precision. */
#define FAR 16777216.0

/* Whether the n points at p are finite and within FAR of 0. */
static bool near(const struct raster_point *p, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (!(fabs(p[i].x) <= FAR && fabs(p[i].y) <= FAR))
			return false;
	return true;
}

/* v clamped into [lo, hi] (lo <= hi, NaN gives lo), then rounded down. */
static int32_t clamp_floor(double v, int32_t lo, int32_t hi)
{
	v = v >= lo ? v <= hi ? v : hi : lo;
	/* v + 2^24 is positive: truncation rounds it down */
	return (int32_t)(v + FAR) - (int32_t)FAR;
}

/* Grows the spans of the rows of box that the segment a b reaches within pad. */
static void add_segment(struct target_span *sp, struct raster_rect box, struct raster_point a,
			struct raster_point b, double pad)
{
	if (a.y > b.y) {
		struct raster_point t = a;

		a = b, b = t;
	}

	int32_t y0 = clamp_floor(a.y - pad, box.y0, box.y1);
	int32_t y1 = clamp_floor(b.y + pad + 1, box.y0, box.y1);
	double dy = b.y - a.y, xmin = (a.x < b.x ? a.x : b.x) - pad;
	double xmax = (a.x < b.x ? b.x : a.x) + pad;
	/*
	 * a segment flatter than 1/1024 (or upright) is taken as level, its
	 * ends' x on every row, so that the steps of c stay exact to 1/2^20
	 */
	double k = dy * 1024 > fabs(b.x - a.x) ? (b.x - a.x) / dy : 0;
	double h = k ? fabs(k) * (0.5 + pad) + pad : INFINITY;
	double c = a.x + ((double)y0 + 0.5 - a.y) * k;

	for (int32_t y = y0; y < y1; y++, c += k) {
		double lo = c - h, hi = c + h;
		int32_t x0 = clamp_floor(lo > xmin ? lo : xmin, box.x0, box.x1);
		int32_t x1 = clamp_floor((hi < xmax ? hi : xmax) + 1, box.x0, box.x1);
		struct target_span *s = &sp[y - box.y0];

		s->x0 = x0 < s->x0 ? x0 : s->x0;
		s->x1 = x1 > s->x1 ? x1 : s->x1;
	}
}

size_t target_segments(const struct target_outline *o)
{
	size_t n = o->n;

	if (o->counts) {
		n = 0;
		for (uint32_t i = 0; i < o->n; i++)
			n += o->counts[i];
	}
	return n;
}

bool target_spans(struct target_span *spans, struct raster_rect box, const struct target_outline *o)
{
	size_t n = target_segments(o);
	if (!o->pts || !(o->pad >= 0 && o->pad <= FAR) || !near(o->pts, o->counts ? n : 2 * n))
		return false;
	for (int32_t y = box.y0; y < box.y1; y++)
		spans[y - box.y0] = (struct target_span){box.x1, box.x0};
	if (!o->counts) {
		for (size_t i = 0; i < n; i++)
			add_segment(spans, box, o->pts[2 * i], o->pts[2 * i + 1], o->pad);
		return true;
	}

	const struct raster_point *p = o->pts;

	for (uint32_t c = 0; c < o->n; p += o->counts[c], c++)
		for (uint32_t i = 0; i < o->counts[c]; i++)
			add_segment(spans, box, p[i], p[i + 1 < o->counts[c] ? i + 1 : 0], o->pad);
	return true;
}
