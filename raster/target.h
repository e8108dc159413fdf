/* SPDX-License-Identifier: MIT */
/*
 * Draws through a struct raster_target (raster.h, "Stencil, masks and
 * colour writes"), in two steps: the draw is made onto scratch surfaces
 * of the surface's size held in ctx (its coverage as the alpha of opaque
 * white drawn with SRC_OVER onto 0, and where the colour varies per pixel
 * its colours s' = c s drawn the same way), then target_apply tests and
 * writes the stencil and the masks and blends the pixels over the draw's
 * box. draw.c makes the public draws this way; any other draw that can
 * capture its coverage (motion blur, flood fill) can use the same two
 * calls, with or without a target. An aliased polygon or hairline hands
 * its pixels to target_frags as it makes them, in one step, and so does
 * an exact convex fill its coverage (paint.frags, fill.h).
 */
#ifndef RASTER_TARGET_H
#define RASTER_TARGET_H

#include <stdbool.h>
#include <stdint.h>

#include "ctx.h"
#include "raster.h"

/*
 * Scratch surface slot (0 or 1) of ctx, of s's width and height (stride
 * = width), clip = box ∩ s's clip ∩ surface, every pixel in that box 0,
 * target NULL. Valid until the next call with the same slot; s must be
 * checked. 0, -ENOMEM or -E2BIG (nothing changed then).
 */
int target_scratch(struct raster_ctx *ctx, const struct raster_surface *s, struct raster_rect box,
		   int slot, struct raster_surface *out);

/* 0 when m is set, 1 .. RASTER_MAX_DIM a side, stride >= width, else -EINVAL (stencil.c). */
int mask_check(const struct raster_mask *m);

/*
 * Apply a captured draw to s over box (∩ clip ∩ surface): the alpha of
 * cov's pixels is the draw's coverage c. colors NULL: the draw's colour
 * is the premultiplied color; else colors' pixels are its colours with
 * the coverage applied (s' = c s, premultiplied). Pixels where c is 0 are
 * no fragments. With s->target set (and checked), each fragment is
 * multiplied by the clip mask, tested against and written into the
 * stencil, written into mask_out and then blended with op unless
 * no_color, as raster.h says; REPLACE and INTERSECT zero mask_out over
 * the rest of clip ∩ surface. Without a target, just the blend.
 */
void target_apply(struct raster_surface *s, struct raster_rect box,
		  const struct raster_surface *cov, const struct raster_surface *colors,
		  uint32_t color, enum raster_blend op);

/*
 * The pixels of [x0, x1] x [y0, y1] grown by pad on every side, within
 * s's clip ∩ surface; all of clip ∩ surface when a value is not finite.
 */
struct raster_rect target_box(const struct raster_surface *s, double x0, double y0, double x1,
			      double y1, double pad);

/*
 * One public draw through s->target. draw makes it on a scratch surface
 * with style st (the caller's, its colour and blend replaced) and checks
 * all its input, as the internal draw functions do; coverage tells the
 * coverage pass (st opaque white) from the colour pass (the caller's
 * colours, SRC_OVER). box holds every pixel the draw can touch. colors:
 * the colour varies per pixel, so a colour pass is made first; depth: a
 * depth buffer the draw writes, put back as it was after the colour pass
 * so that both passes see the same depth.
 */
struct target_draw {
	int (*draw)(struct raster_ctx *ctx, struct raster_surface *s, const struct raster_style *st,
		    const void *arg, bool coverage);
	const void *arg;
	const struct raster_style *style;
	struct raster_rect box;
	bool colors;
	struct raster_depth *depth;
};

/*
 * s, s->target and ctx checked, all scratch reserved, the passes made,
 * then target_apply: 0, -EINVAL, -ENOMEM or -E2BIG, and nothing written
 * (pixels, stencil, masks, depth) unless 0.
 */
int target_draw(struct raster_ctx *ctx, struct raster_surface *s, const struct target_draw *d);

/*
 * What a draw's pixels lie near: closed rings (ring i counts[i] points,
 * the last joined to the first) or, counts NULL, n segments of two ends
 * each; every pixel the draw can write lies within pad, in x and in y, of
 * a point of one of their segments, or between two such pixels of its
 * row. A fill's rings with pad 1 are one (a point inside has its rings to
 * its left and its right on its row), and so are a line's or a stroke's
 * points with its style's reach (raster_style_reach).
 */
struct target_outline {
	const struct raster_point *pts;
	const uint32_t *counts;
	uint32_t n;
	double pad;
};

/* The pixels [x0, x1) of a row that a draw can write; none when x0 >= x1. */
struct target_span {
	int32_t x0, x1;
};

/* How many segments o has (a ring of n points has n). */
size_t target_segments(const struct target_outline *o);

/*
 * spans[y - box.y0] for each row y of box (not empty): the pixels of row
 * y within box that o says the draw can write (target_spans.c); false,
 * spans not set, when a point or pad is not finite or beyond 2^24 pixels.
 * The points are read as o says: the caller's draw has taken them so.
 */
bool target_spans(struct target_span *spans, struct raster_rect box,
		  const struct target_outline *o);

/*
 * target_draw whose apply step visits only the spans of o's rows: every
 * pixel of the box when o is NULL, target_spans says false, or o has more
 * than one segment for each 32 pixels of the box's width (its spans would
 * cost more than the search for fragments they save). The same pixels,
 * stencil and masks either way.
 */
int target_draw_near(struct raster_ctx *ctx, struct raster_surface *s, const struct target_draw *d,
		     const struct target_outline *o);

/*
 * What a draw applies (target.c): the target, its stencil test and ops as
 * tables of the 256 stencil values (keep: both ops leave every value as it
 * is, no stencil writes), the colour, and whether the coverage is zeroed
 * as it is read.
 */
struct target_ops {
	const struct raster_target *t;
	uint32_t color;
	enum raster_blend op;
	bool blend, zero, keep;
	bool pass[256];
	uint8_t on_pass[256], on_fail[256];
};

/*
 * A draw that makes each of its pixels once, through s->target without
 * scratch: an aliased draw's pixels are fragments of coverage 255, an
 * exact convex fill's (fill_exact_convex.c) fragments of its coverage,
 * applied as the draw makes them, which is what target_draw gives for the
 * same draw (its coverage pass and apply step made at once). A fill gets
 * them as paint.frags (fill.h). only: no clip mask and no mask_out, so
 * that the apply reads and writes nothing but the stencil and the pixels.
 */
struct target_frags {
	struct raster_surface *s;
	struct target_ops ops;
	bool only;
};

/*
 * f set for a draw in style st on s through s->target: 0; 1 when the
 * draw must go through target_draw instead (mask_op sets mask_out where
 * the draw does not reach); else target_draw's checks' -EINVAL, and f
 * not set. Nothing is written.
 */
int target_frags_init(struct target_frags *f, const struct raster_ctx *ctx,
		      struct raster_surface *s, const struct raster_style *st);

/* The fragments [x0, x1) of row y, within s's clip ∩ surface (none when x0 >= x1). */
void target_frags_run(const struct target_frags *f, int32_t y, int32_t x0, int32_t x1);

/*
 * The fragments [x0, x1) of row y at one coverage c (1 .. 255), and the
 * n fragments from x of row y at the coverages c[i] (0: no fragment):
 * within s's clip ∩ surface. What target_draw's apply step makes of the
 * same coverages on its scratch.
 */
void target_frags_span(const struct target_frags *f, int32_t y, int32_t x0, int32_t x1, uint32_t c);
void target_frags_cover(const struct target_frags *f, int32_t y, int32_t x, int32_t n,
			const uint32_t *c);

/*
 * n fragments, the i-th at x0 + (at[i] mod 2^32), y0 + (at[i] >> 32),
 * within s's clip ∩ surface: a hairline's pixels, its walk's offsets
 * counting 1 a column and 2^32 a row.
 */
void target_frags_pixels(const struct target_frags *f, int32_t x0, int32_t y0, const uint64_t *at,
			 size_t n);

#endif
