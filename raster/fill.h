/* SPDX-License-Identifier: MIT */
/*
 * Internal interfaces of the polygon fill. A fill runs in three steps:
 *   polygon.c   validates the input and picks the path for style->aa;
 *   clip.c      clamps the contours into the clip box in double precision
 *               and converts them to closed rings in fixed point: 24.8, or
 *               22.10 for the exact fill, whose cells are 1/1024 px;
 *   fill_*.c    turn the rings into coverage and blend it onto the surface.
 * The tessellating method (tessellate_fill.c) sweeps the rings into
 * trapezoids first and hands the exact and supersampling fills the parts
 * of ring edges that bound them (struct edge_part) instead of the rings.
 */
#ifndef RASTER_FILL_H
#define RASTER_FILL_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#if defined(__SSE2__) && defined(__x86_64__)
#include <emmintrin.h>
#endif

#include "ctx.h"
#include "raster.h"

#define FIX_SHIFT 8
#define FIX_ONE (1 << FIX_SHIFT)

struct fix_point {
	int32_t x, y;
};

/*
 * A polygon clamped into box, in fixed point with shift fraction bits:
 * ncontours closed rings of counts[i] points each (at least 3, never all
 * collinear), no two consecutive points equal. Every point lies in box;
 * min/max bound them all. Coordinates lie in 0 .. RASTER_MAX_DIM << shift,
 * at most 2^24 (the bounds in raster.h).
 */
struct rings {
	const struct fix_point *pts;
	const uint32_t *counts;
	uint32_t ncontours, npts;
	int32_t shift;		/* FIX_SHIFT or CELL_SHIFT */
	struct raster_rect box;
	struct fix_point min, max;
};

/*
 * Where and how the fill loops write. color is premultiplied, op the
 * operator it is blended with (blend.h). row0 is the row that s->pixels
 * starts at: 0 for a surface, the first row of a strip for a scratch
 * buffer holding only some rows (the mesh's coverage mask). a8 set (the
 * exact fill only): each pixel's coverage is stored there, byte x of row
 * y at a8 + y * a8_stride + x, in place of blending onto s (whose pixels
 * are not used, its width and height still bound the rows). frags set
 * (the aliased fills and the exact fill, row0 0): each run of pixels goes
 * to target_frags_run (target.h) in place of the blend, and each pixel of
 * an exact fill's coverage to target_frags_span or target_frags_cover;
 * the exact fill takes them for a convex ring or a simple one alone
 * (fill_exact).
 */
struct target_frags;

struct paint {
	struct raster_surface *s;
	uint32_t color;
	enum raster_blend op;
	bool evenodd;
	int32_t row0;
	uint8_t *a8;
	int32_t a8_stride;
	const struct target_frags *frags;
};

static inline uint32_t *paint_row(const struct paint *p, int32_t y)
{
	return p->s->pixels + (size_t)(y - p->row0) * (size_t)p->s->stride;
}

/*
 * Pixels to fixed point with shift fraction bits, rounded to nearest, ties
 * to even; v within the clip box. lrint's result in the default rounding
 * mode, which on x86-64 is cvtsd2si's (glibc's lrint is that instruction):
 * taken inline there, since without -fno-math-errno the compiler calls lrint.
 */
#if defined(__SSE2__) && defined(__x86_64__)
static inline int32_t fix_round(double v, int32_t shift)
{
	return (int32_t)_mm_cvtsd_si64(_mm_set_sd(v * (double)(1 << shift)));
}
#else
static inline int32_t fix_round(double v, int32_t shift)
{
	return (int32_t)lrint(v * (double)(1 << shift));
}
#endif

/* Whether winding number w is inside under the paint's rule. */
static inline bool paint_inside(const struct paint *p, int32_t w)
{
	return p->evenodd ? (w & 1) : w != 0;
}

/*
 * raster_fill_polygon and raster_fill_rect on s's pixels alone (s->target
 * is not looked at): every input checked, as raster.h says, then filled.
 */
int polygon_fill(struct raster_ctx *ctx, struct raster_surface *s, const struct raster_point *pts,
		 const uint32_t *counts, uint32_t ncontours, const struct raster_style *style);

/*
 * raster_fill_polygon16 on s's pixels alone: a small contour inside the
 * clip without doubles, any other through polygon_widen16 and polygon_fill.
 */
int polygon_fill16(struct raster_ctx *ctx, struct raster_surface *s,
		   const struct raster_point16 *pts, const uint32_t *counts, uint32_t ncontours,
		   const struct raster_style *style);

/*
 * The contours' points as doubles in ctx's scratch, or NULL with *err
 * -EINVAL (no ctx, NULL counts or points), -ENOMEM or -E2BIG.
 */
const struct raster_point *polygon_widen16(struct raster_ctx *ctx, const struct raster_point16 *pts,
					   const uint32_t *counts, uint32_t ncontours, int *err);

/*
 * raster_style_check and raster_surface_check, inline for the fills that
 * check every call (a shape missing the clip costs little more than its
 * checks): one test of all the fields, | and & in place of || and &&.
 * w - w is 0 for a finite w, NaN otherwise.
 */
static inline int style_check(const struct raster_style *st)
{
	if (!st)
		return -EINVAL;

	bool bad = ((unsigned)st->aa >= RASTER_AA_COUNT) | ((unsigned)st->rule >= RASTER_FILL_COUNT) |
		   ((unsigned)st->cap >= RASTER_CAP_COUNT) | ((unsigned)st->join >= RASTER_JOIN_COUNT) |
		   ((unsigned)st->method >= RASTER_METHOD_COUNT) |
		   ((unsigned)st->blend >= RASTER_BLEND_COUNT);

	bad |= !((st->line_width - st->line_width) + (st->miter_limit - st->miter_limit) == 0);
	return bad ? -EINVAL : 0;
}

static inline int surface_check(const struct raster_surface *s)
{
	if (!s || !s->pixels)
		return -EINVAL;

	bool bad = (s->width < 1) | (s->width > RASTER_MAX_DIM) | (s->height < 1) |
		   (s->height > RASTER_MAX_DIM) | (s->stride < s->width);

	return bad ? -EINVAL : 0;
}

/*
 * polygon_fill aliased or exact (style->aa RASTER_AA_NONE or
 * RASTER_AA_EXACT, not tessellated) of s's pixels through s->target by
 * f's fragments (target_frags_init), drawn whatever the colour: its
 * stencil and masks are written even where it blends nothing. 1, nothing
 * drawn, where the exact fill does not take them (fill_exact). f NULL:
 * polygon_fill.
 */
int polygon_fill_frags(struct raster_ctx *ctx, struct raster_surface *s,
		       const struct raster_point *pts, const uint32_t *counts, uint32_t ncontours,
		       const struct raster_style *style, const struct target_frags *f);
int polygon_fill_rect(struct raster_ctx *ctx, struct raster_surface *s, double x, double y,
		      double w, double h, const struct raster_style *style);

/*
 * Clamp the contours into box and convert them to rings stored in ctx, with
 * shift fraction bits (FIX_SHIFT or CELL_SHIFT). inside: every point is
 * known to lie in box already (no clamping needed). 0 or -ENOMEM.
 */
int clip_rings_fixed(struct raster_ctx *ctx, const struct raster_point *pts,
		     const uint32_t *counts, uint32_t ncontours,
		     struct raster_rect box, bool inside, int32_t shift, struct rings *out);

/*
 * Reserves what clip_rings_fixed needs for total points in ncontours
 * contours, so that a caller can make sure of it before drawing anything.
 * 0 or -ENOMEM / -E2BIG.
 */
int clip_rings_reserve(struct raster_ctx *ctx, size_t total, uint32_t ncontours);

/* The most points clip_small_inside takes. */
#define CLIP_SMALL 8

/*
 * The ring clip_rings_fixed makes of one contour of n (3 .. CLIP_SMALL)
 * points that all lie in box (inside), without its buffer: in v, which
 * out points to, and *count, out's count. False when clip_rings_fixed
 * keeps no ring (no area).
 */
bool clip_small_inside(const struct raster_point *pts, uint32_t n, struct raster_rect box,
		       int32_t shift, struct fix_point v[CLIP_SMALL], uint32_t *count,
		       struct rings *out);

/*
 * clip_small_inside of n (3 .. CLIP_SMALL) whole points, converted by a
 * shift (exactly what fix_round makes of the same values as doubles): 1
 * and the ring in out when all lie in box; 0 when nothing is drawn (no
 * area, or all on or beyond one side of box, where clamped they would
 * cover nothing); -1 when some lie outside box (for clip_rings_fixed).
 */
int clip_small16(const struct raster_point16 *pts, uint32_t n, const struct raster_rect *box,
		 int32_t shift, struct fix_point v[CLIP_SMALL], uint32_t *count, struct rings *out);

/* clip_rings_fixed to 24.8. */
int clip_rings(struct raster_ctx *ctx, const struct raster_point *pts,
	       const uint32_t *counts, uint32_t ncontours,
	       struct raster_rect box, bool inside, struct rings *out);

/*
 * Exact area coverage (fill_exact.c). 0 or -ENOMEM; with p->frags set, 1
 * and nothing drawn unless r is one convex ring, whose coverage goes to
 * them (fill_exact_convex), or one simple ring, whose cell sweep hands
 * them its coverage (band_sweep).
 */
int fill_exact(struct raster_ctx *ctx, const struct rings *r, const struct paint *p);

/*
 * While ctx->held.on, fill_exact holds the fills of simple rings whose
 * box holds many pixels (fill_exact.c) onto pixels instead of drawing
 * them, while it has room (else it draws them at once): fill_exact_flush
 * draws them, band by band of rows across all of them, each pixel's in
 * the order they came, bit for bit the pixels fill_exact draws them one
 * by one; fill_exact draws those held before it draws any other fill,
 * and fill_exact_parts never runs while any are. None held after it.
 */
void fill_exact_flush(struct raster_ctx *ctx);

/* fill_exact_flush, then the room of the fills held given back, and no more held. */
void fill_exact_release(struct raster_ctx *ctx);

/*
 * The part y0 <= y < y1 of a ring's edge top -> bottom (top.y < bottom.y,
 * top.y <= y0 < y1 <= bottom.y) in the rings' fixed point, counted with
 * winding number dir. A fill of parts computes every crossing of a part
 * from its whole edge, with the arithmetic it uses for the edge in a
 * ring, so a part lies on its edge as exactly as the edge itself.
 */
struct edge_part {
	struct fix_point top, bottom;
	int32_t y0, y1;
	int32_t dir;
};

/*
 * n parts bounding a region of winding number 0 or 1 (the sides of
 * trapezoids that do not overlap), in box; min and max bound the ends of
 * their edges, shift is the rings' (FIX_SHIFT or CELL_SHIFT).
 */
struct parts {
	const struct edge_part *e;
	uint32_t n;
	int32_t shift;
	struct raster_rect box;
	struct fix_point min, max;
};

/*
 * fill_exact of the region the parts bound: a part walks its whole edge's
 * xs at row boundaries and starts and ends where that walk's rounding puts
 * its edge, so parts that meet there share the point. 0 or -ENOMEM.
 */
int fill_exact_parts(struct raster_ctx *ctx, const struct parts *pt, const struct paint *p);

/*
 * Reserves what fill_exact needs for rings of npts points whose box is
 * pitch pixels wide (max.x - min.x in pixels, plus one) and nrows high.
 */
int fill_exact_reserve(struct raster_ctx *ctx, uint32_t npts, int32_t pitch, int32_t nrows);

/*
 * Whether the ring of n >= 3 points at v is star-shaped (so simple) from
 * the centre of its box, or, in up to tries - 1 more tries, from that
 * point moved off the edges it lies beyond: a ring round a point its
 * box's centre misses (a polygon of random radii round a point, its box
 * lopsided) is mostly found in a try or two. Most stars and rings round a
 * centre pass it, sparing a test of every pair of edges; false proves
 * nothing (fill_exact.c).
 */
bool ring_star_shaped(const struct fix_point *v, uint32_t n, int tries);

/* The most cells (pixels of the rings' box) fill_dense takes. */
#define DENSE_MAX_CELLS (1u << 18)

/*
 * The rings' coverage stored into every byte of mask (whose box is the
 * rings' clip box), fill_exact's bit for bit, by a dense accumulator over
 * the rings' box (fill_dense.c); r has CELL_SHIFT fraction bits. 0, or 1
 * and the mask untouched where it cannot vouch for fill_exact's pixels
 * (a ring fill_exact may find convex, a single ring whose sweep only
 * fill_exact's test of every pair of edges would choose, more than a few
 * thousand cells it may find complex, a box past DENSE_MAX_CELLS) or has
 * no room (then the mask may be written: the caller clears it).
 */
int fill_dense(struct raster_ctx *ctx, const struct rings *r, const struct raster_mask *mask,
	       bool evenodd);

/* The exact fill's cells subdivide a pixel into 1024 x 1024 units. */
#define CELL_SHIFT 10
#define CELL_ONE (1 << CELL_SHIFT)

/* A piece of an edge inside one pixel row, in cell units, y from the row's top. */
struct row_piece {
	int32_t x0, y0, x1, y1;	/* y0 < y1 */
	int32_t dir;
};

/*
 * Exact coverage 0 .. 255 of pixel x (in the pieces' x units) of a row
 * whose n edge pieces are pc, under the rule; -1 when too many pieces
 * meet there to afford it (fill_overlap.c).
 */
int overlap_coverage(const struct row_piece *pc, uint32_t n, int32_t x, bool evenodd);

/* Pixel-centre sampling, edge table + active edge list (fill_aliased.c). */
int fill_aliased(struct raster_ctx *ctx, const struct rings *r, const struct paint *p);

/*
 * Pixel-centre sampling of a single y-monotone ring (every convex polygon
 * is one) by a left/right span walk; false (nothing drawn) for other rings.
 */
bool fill_convex(const struct rings *r, const struct paint *p);

/* Supersampling for the grid, jitter, stochastic and adaptive modes. */
int fill_super(struct raster_ctx *ctx, const struct rings *r, const struct paint *p,
	       enum raster_aa aa, uint32_t seed);

/*
 * fill_super of the region the 24.8 parts bound: each part's crossings
 * are its whole edge's, so a sample is inside exactly where it is inside
 * the rings whose trapezoids' sides the parts are. 0 or -ENOMEM.
 */
int fill_super_parts(struct raster_ctx *ctx, const struct parts *pt, const struct paint *p,
		     enum raster_aa aa, uint32_t seed);

/*
 * fill_super of the pixel rows y0 .. y1 - 1 only: the rings may reach
 * past them (clamped to r->box as ever) and are sampled exactly as a fill
 * of all their rows samples those rows, so rows filled band by band equal
 * one fill, sample for sample.
 */
int fill_super_rows(struct raster_ctx *ctx, const struct rings *r, const struct paint *p,
		    enum raster_aa aa, uint32_t seed, int32_t y0, int32_t y1);

/* Reserves what fill_super needs for npts points, nrows rows, a box reaching x = width. */
int fill_super_reserve(struct raster_ctx *ctx, uint32_t npts, int32_t nrows, int32_t width);

/*
 * An edge sampled at pixel centres. Sample row r is y = r + 1/2; the edge
 * covers rows row .. row_end - 1 (top inclusive, bottom exclusive). x is
 * the first pixel whose centre is at or right of the crossing on the
 * current row, so a span [x_left, x_right) applies the top-left rule.
 */
struct scan_edge {
	int32_t row, row_end;
	int32_t x, dir;		/* dir: +1 for a downward edge, -1 upward */
	int64_t err, den;	/* x = (crossing numerator + err) / den */
	int64_t step, step_err;	/* per row: x += step, err -= step_err */
};

/* Set up e for the segment a -> b; false when it covers no sample row. */
bool scan_edge_init(struct scan_edge *e, struct fix_point a, struct fix_point b);

/* scan_edge_init of a segment known to go down (a.y <= b.y), as a convex chain's do. */
bool scan_edge_down(struct scan_edge *e, struct fix_point a, struct fix_point b);

/* Advance e to the next sample row. */
static inline void scan_edge_step(struct scan_edge *e)
{
	int64_t err = e->err - e->step_err;
	int64_t carry = err < 0;	/* unpredictable: kept free of branches */

	e->x += (int32_t)(e->step + carry);
	e->err = err + (e->den & -carry);
}

/* Advance e by rows >= 0 sample rows at once, exactly as that many scan_edge_steps. */
void scan_edge_skip(struct scan_edge *e, int32_t rows);

/*
 * Stable counting sort of n records of size bytes by the int32_t at their
 * start (a row in row0 .. row0 + nrows - 1). Writes record indices to
 * order and nrows + 1 bucket starts to starts.
 */
void scan_order(uint32_t *order, uint32_t *starts, const void *recs, size_t size,
		uint32_t n, int32_t row0, int32_t nrows);

#endif
