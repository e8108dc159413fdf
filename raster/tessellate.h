/* SPDX-License-Identifier: MIT */
/*
 * Internal interface of the tessellation. A sweep in y over straight edges
 * (tessellate_sweep.c) cuts the region they enclose under a fill rule into
 * trapezoids, each bounded by two edges and two horizontal lines; the public
 * call (tessellate.c) and the fill method (tessellate_fill.c) turn them into
 * triangles or pixels.
 */
#ifndef RASTER_TESSELLATE_H
#define RASTER_TESSELLATE_H

#include <stdbool.h>
#include <stdint.h>

#include "ctx.h"
#include "fill.h"
#include "raster.h"

/* An edge from its top (x0, y0) to its bottom (x1, y1), y0 < y1. */
struct tess_edge {
	double x0, y0, x1, y1;
	int32_t dir;		/* +1 when its contour runs downwards, -1 upwards */
	uint32_t node;		/* the sweep's */
};

/* The part of the region between edges left and right where y0 <= y < y1. */
struct tess_trap {
	uint32_t left, right;
	double y0, y1;
};

/* Sets *e to the edge a -> b; false (nothing set) when it is horizontal. */
bool tess_edge_set(struct tess_edge *e, double ax, double ay, double bx, double by);

/* x of e at y, clamped into its ends: exactly x0 at y0 and x1 at y1, never NaN. */
double tess_edge_x(const struct tess_edge *e, double y);

/*
 * Sweeps the n edges in ctx->tess_edges (finite, |coordinates| <= 2^30) and
 * writes the trapezoids of the region they enclose under the rule: they do
 * not overlap, and every one has y0 < y1 and lies inside. Two trapezoids
 * that follow each other between the same two edges are one. *traps points
 * into ctx. 0, -ENOMEM or -E2BIG.
 */
int tess_sweep(struct raster_ctx *ctx, uint32_t n, bool evenodd,
	       const struct tess_trap **traps, size_t *count);

/*
 * The triangles of t (at most two) that have positive area, written to out
 * scaled by 2^exp; returns how many.
 */
unsigned tess_trap_triangles(const struct tess_edge *e, const struct tess_trap *t, int exp,
			     struct raster_triangle *out);

/* The fill method RASTER_METHOD_TESSELLATE of the rings r: 0, -ENOMEM or -E2BIG. */
int fill_tessellated(struct raster_ctx *ctx, const struct rings *r, const struct paint *p,
		     enum raster_aa aa, uint32_t seed);

#endif
