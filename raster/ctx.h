/* SPDX-License-Identifier: MIT */
/* Scratch memory of the rasterizer: grown between calls, never per pixel. */
#ifndef RASTER_CTX_H
#define RASTER_CTX_H

#include <errno.h>
#include <stdbool.h>
#include <stddef.h>

/* What a context's buffers hold in all, how much they may, and whether the limit stopped the last failed growth. */
struct raster_mem {
	size_t used, limit;
	bool over;
};

/* The error of the last failed raster_buf_reserve on a buffer counted in m. */
static inline int raster_mem_error(const struct raster_mem *m)
{
	return m->over ? -E2BIG : -ENOMEM;
}

/* A growable byte buffer; size is its capacity in bytes, counted in *mem. */
struct raster_buf {
	void *data;
	size_t size;
	struct raster_mem *mem;
};

/*
 * Make b hold at least bytes; keeps contents. 0, -E2BIG when its context's
 * limit does not leave room, or -ENOMEM (b unchanged either way).
 */
int raster_buf_reserve(struct raster_buf *b, size_t bytes);

/* Like raster_buf_reserve for a buffer its users keep all zero between calls. */
int raster_buf_reserve_zeroed(struct raster_buf *b, size_t bytes);

/* Frees b's memory: it holds nothing. */
void raster_buf_release(struct raster_buf *b);

/*
 * Exact fills raster_fill_polygons holds to draw them band by band
 * together (fill_exact.c): n of them in fills, their edges and orders in
 * the first used bytes of edges, room for scratch bytes more past them
 * (their bands' sweep's); held only while on.
 */
struct raster_held {
	struct raster_buf fills, edges;
	size_t used, scratch;
	uint32_t n;
	bool on;
};

struct raster_ctx {
	/* used by the polygon fill; cells, bits and scan are kept all zero */
	struct raster_buf edges, cells, scan;
	struct raster_buf ring, ring_counts, order, bits;
	/* used by the stroker: the outline's points and counts, the deduplicated path, its runs */
	struct raster_buf outline, contours, path, nodes;
	/* the caller's points, raster_ctx_points */
	struct raster_buf points;
	/* used by the tessellation: its sweep, then the triangles or the fill method's edge parts */
	struct raster_buf tess_edges, tess_nodes, tess_links, tess_ends, tess_heap, tess_traps;
	struct raster_buf tess_sites, tess_out;
	/*
	 * used by the mesh: its triangles, their order and strips, the union
	 * outlines of its strips, working space; mask and owner are kept all zero
	 */
	struct raster_buf mesh_tris, mesh_order, mesh_rings, mesh_work, mesh_mask, mesh_owner;
	/* used by raster_draw_image: a scaled rectangle's texels per column and per row */
	struct raster_buf image;
	/*
	 * used by a draw through a target (target.c): two scratch surfaces of
	 * the surface's size (coverage, colours), the depth saved under them
	 */
	struct raster_buf target_slot[2], target_depth;
	/* used by a draw through a target: the spans of its box's rows it can write */
	struct raster_buf target_rows;
	/* used by raster_fill_polygon_motion: the polygon's points at one instant */
	struct raster_buf motion;
	/*
	 * the pixels [lo, hi) of each slot that may not be 0, within the
	 * pixels known to be 0 but for those: target.c
	 */
	size_t target_dirty[2][2], target_zero[2][2];
	/* used by raster_flood_fill: the region's runs (or the painting fill's spans), the table that finds runs */
	struct raster_buf flood, flood_hash;
	/* used by raster_fill_path and raster_path_coverage: the flattened path's points, then its counts */
	struct raster_buf flat;
	/* used by raster_path_coverage's dense fill (fill_dense.c): which edges reached each cell */
	struct raster_buf dense_stamps;
	/*
	 * used by raster_draw_lines16 off the hairline path and
	 * raster_fill_polygon16 off its small one: the points as doubles
	 */
	struct raster_buf ends16;
	/* used by raster_fill_polygons: the exact fills it holds */
	struct raster_held held;
	struct raster_mem mem;
};

#endif
