/* SPDX-License-Identifier: MIT */
/*
 * A draw in stripes of rows (band.h's BAND_STRIPES): each stripe is drawn
 * into its own rows of the layer, with a raster_ctx of its own (stripe i
 * always with context i, whichever thread draws it), by the worker pool.
 * Context 0 is the server's, the one requests convert their geometry
 * into (raster_ctx_points, raster_ctx_room), which the others only read.
 *
 * The scratch of every context counts against the client whose request
 * it draws: before a cut draw, the room the client has left beyond what
 * the contexts already hold is shared out equally, so that all of them
 * together stay within it (request.c's scratch_limit gives context 0 all
 * of it for a draw not cut). Owned by the server.
 */
#ifndef STRIPES_H
#define STRIPES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "band.h"
#include "raster.h"
#include "workers.h"

struct stripes {
	struct workers *pool;		  /* NULL: one thread */
	struct raster_ctx *ctx[BAND_STRIPES]; /* ctx[0] is the server's, not owned */
	uint64_t others_ns;		  /* CPU time of stripes drawn on other threads */
};

/*
 * The rasterizer's call of a draw: into s (its clip the stripe's), with
 * ctx, as stripe i (0 when the draw is not cut); 0 or a negative errno.
 */
typedef int stripe_draw_fn(void *arg, unsigned i, struct raster_ctx *ctx,
			   struct raster_surface *s);

/* ctx0 the server's, and the contexts of the other stripes: 0 or -ENOMEM. */
int stripes_init(struct stripes *st, struct workers *pool, struct raster_ctx *ctx0);
void stripes_finish(struct stripes *st);

/*
 * The cut draw of stripes_draw: cut strictly inside clip's rows (clip is
 * raster_surface_box(s)) and s without a target.
 */
int stripes_draw_cut(struct stripes *st, struct raster_surface *s, struct raster_rect clip,
		     int32_t cut, size_t left, bool whole, stripe_draw_fn *draw, void *arg);

/*
 * Draw into s with draw(arg, ...): when cut lies strictly inside s's clip
 * rows and s has no target (whose stencil and masks are not cut), in
 * BAND_STRIPES stripes of rows (the first ending at cut) in
 * parallel, scratch within left bytes in all; else as one call with
 * ctx[0] and s, untouched. The first stripe's error that is not 0, else 0.
 * whole: draw draws nothing when it fails (not so POLYGONS and SEGMENTS,
 * which keep what they drew before); then a stripe refused its share of
 * the room (-E2BIG) while another was drawn is drawn again, alone, with
 * all of left that the other contexts do not hold, so that a draw the
 * room holds whole is never left with some of its stripes only. Only a
 * stripe that needs more than all of left fails then beside a drawn one.
 * Inline, so that a draw not cut (every small one) pays for the test of
 * cut and nothing else.
 */
static inline int stripes_draw(struct stripes *st, struct raster_surface *s, int32_t cut,
			       size_t left, bool whole, stripe_draw_fn *draw, void *arg)
{
	struct raster_rect clip = raster_surface_box(s);

	if (cut <= clip.y0 || cut >= clip.y1 || s->target)
		return draw(arg, 0, st->ctx[0], s);
	return stripes_draw_cut(st, s, clip, cut, left, whole, draw, arg);
}

/*
 * Limits and trimming of the other stripes' contexts, as request.c does
 * for ctx[0]: each trimmed to keep bytes per buffer (0: every buffer).
 */
void stripes_trim(struct stripes *st, size_t keep);

/* The scratch the other stripes' contexts hold. */
size_t stripes_bytes(const struct stripes *st);

/* The CPU time the other threads spent on stripes since the last call. */
uint64_t stripes_take_others_ns(struct stripes *st);

#endif
