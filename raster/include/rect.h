/* SPDX-License-Identifier: MIT */
/*
 * Integer rectangles, the one algebra of them that the rasterizer, the
 * daemon's damage, layers, compositor and backends share. Half-open:
 * [x0, x1) x [y0, y1); empty when x0 >= x1 or y0 >= y1. All pure.
 */
#ifndef RASTER_RECT_H
#define RASTER_RECT_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

struct raster_rect {
	int32_t x0, y0, x1, y1;
};

static inline int32_t rect_min(int32_t a, int32_t b)
{
	return a < b ? a : b;
}

static inline int32_t rect_max(int32_t a, int32_t b)
{
	return a > b ? a : b;
}

/* [0, w) x [0, h). */
static inline struct raster_rect raster_rect_of_size(int32_t w, int32_t h)
{
	return (struct raster_rect){0, 0, w, h};
}

static inline bool raster_rect_empty(struct raster_rect r)
{
	return r.x0 >= r.x1 || r.y0 >= r.y1;
}

/* The rectangle common to a and b (empty when they do not meet). */
static inline struct raster_rect raster_rect_intersect(struct raster_rect a, struct raster_rect b)
{
	return (struct raster_rect){rect_max(a.x0, b.x0), rect_max(a.y0, b.y0),
				    rect_min(a.x1, b.x1), rect_min(a.y1, b.y1)};
}

/* The bounding box of a and b (both taken as they are, empty or not). */
static inline struct raster_rect raster_rect_union(struct raster_rect a, struct raster_rect b)
{
	return (struct raster_rect){rect_min(a.x0, b.x0), rect_min(a.y0, b.y0),
				    rect_max(a.x1, b.x1), rect_max(a.y1, b.y1)};
}

/* Whether a and b share a pixel. */
static inline bool raster_rect_overlap(struct raster_rect a, struct raster_rect b)
{
	return !raster_rect_empty(raster_rect_intersect(a, b));
}

/* Whether every pixel of inner lies in outer (inner non-empty). */
static inline bool raster_rect_contains(struct raster_rect outer, struct raster_rect inner)
{
	return outer.x0 <= inner.x0 && outer.y0 <= inner.y0 && outer.x1 >= inner.x1 &&
	       outer.y1 >= inner.y1;
}

/* Pixels in r; 0 when empty. */
static inline int64_t raster_rect_area(struct raster_rect r)
{
	return raster_rect_empty(r) ? 0 : (int64_t)(r.x1 - r.x0) * (r.y1 - r.y0);
}

/* v rounded down into [lo, hi]; NaN gives lo. */
static inline int32_t raster_clamp(double v, int32_t lo, int32_t hi)
{
	return v >= lo ? v <= hi ? (int32_t)v : hi : lo;
}

/*
 * The pixels that the box [x0, x1] x [y0, y1] of real coordinates touches
 * (outward to whole pixels), limited to bound: any finite or infinite box
 * gives a rectangle inside bound.
 */
static inline struct raster_rect raster_rect_cover(double x0, double y0, double x1, double y1,
						   struct raster_rect bound)
{
	return (struct raster_rect){
		raster_clamp(floor(x0), bound.x0, bound.x1),
		raster_clamp(floor(y0), bound.y0, bound.y1),
		raster_clamp(ceil(x1), bound.x0, bound.x1),
		raster_clamp(ceil(y1), bound.y0, bound.y1),
	};
}

#endif
