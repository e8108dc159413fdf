/* SPDX-License-Identifier: MIT */
/*
 * raster_fill_polygon, raster_fill_polygons, raster_fill_polygons16 and
 * raster_fill_rect, and raster_fill_polygon16 without a target:
 * validation of every input before anything is drawn, then the path that
 * the style and the shape need.
 */
#include <errno.h>
#include <math.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "blend.h"
#include "fill.h"
#include "tessellate.h"

static int check_call(const struct raster_ctx *ctx, const struct raster_surface *s,
		      const struct raster_style *style)
{
	int err = style_check(style);

	if (err)
		return err;
	if (!ctx)
		return -EINVAL;
	return surface_check(s);
}

/*
 * -EINVAL unless every point is finite; *inside tells whether all lie in
 * box, *beyond whether all lie on or beyond one side of it, so that the
 * contours, clamped into box, lie on its border and cover nothing. With
 * SSE2 a point's x and y in the two lanes of one register, their minima,
 * maxima and p - p (0 when finite, NaN otherwise) summed, tested once at
 * the end: no branch a point (a triangle's were a third of its cost
 * before it is clipped, and all of it for one beyond the rows of a
 * stripe).
 */
#ifdef __SSE2__
static int check_points(const struct raster_point *pts, size_t n, struct raster_rect box,
			bool *inside, bool *beyond)
{
	__m128d lo = _mm_set1_pd(INFINITY), hi = _mm_set1_pd(-INFINITY), nan = _mm_setzero_pd();
	__m128d b0 = _mm_cvtepi32_pd(_mm_set_epi32(0, 0, box.y0, box.x0));
	__m128d b1 = _mm_cvtepi32_pd(_mm_set_epi32(0, 0, box.y1, box.x1));

	_Static_assert(sizeof(struct raster_point) == 2 * sizeof(double), "x, y in one register");
	for (size_t i = 0; i < n; i++) {
		__m128d p = _mm_loadu_pd(&pts[i].x);

		nan = _mm_add_pd(nan, _mm_sub_pd(p, p));
		lo = _mm_min_pd(lo, p);
		hi = _mm_max_pd(hi, p);
	}
	if (_mm_movemask_pd(_mm_cmpunord_pd(nan, nan)))
		return -EINVAL;
	/* both lanes: x and y */
	*inside = _mm_movemask_pd(_mm_and_pd(_mm_cmpge_pd(lo, b0), _mm_cmple_pd(hi, b1))) == 3;
	*beyond = _mm_movemask_pd(_mm_or_pd(_mm_cmple_pd(hi, b0), _mm_cmpge_pd(lo, b1))) != 0;
	return 0;
}
#else
static int check_points(const struct raster_point *pts, size_t n, struct raster_rect box,
			bool *inside, bool *beyond)
{
	double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;

	for (size_t i = 0; i < n; i++) {
		double x = pts[i].x, y = pts[i].y;

		if (!isfinite(x) || !isfinite(y))
			return -EINVAL;
		x0 = x < x0 ? x : x0;
		x1 = x > x1 ? x : x1;
		y0 = y < y0 ? y : y0;
		y1 = y > y1 ? y : y1;
	}
	*inside = x0 >= box.x0 && x1 <= box.x1 && y0 >= box.y0 && y1 <= box.y1;
	*beyond = x1 <= box.x0 || x0 >= box.x1 || y1 <= box.y0 || y0 >= box.y1;
	return 0;
}
#endif

static int fill_rings(struct raster_ctx *ctx, const struct rings *r, const struct paint *p,
		      const struct raster_style *style)
{
	switch (style->aa) {
	case RASTER_AA_NONE:
		if (fill_convex(r, p))
			return 0;
		return fill_aliased(ctx, r, p);
	case RASTER_AA_EXACT:
		return fill_exact(ctx, r, p);
	default:
		return fill_super(ctx, r, p, style->aa, style->seed);
	}
}

/* The rings r, clipped into s's box, filled in style (f NULL) or handed to f. */
static inline __attribute__((always_inline)) int
fill_clipped(struct raster_ctx *ctx, struct raster_surface *s, const struct rings *r,
	     const struct raster_style *style, const struct target_frags *f)
{
	struct paint p = {
		.s = s,
		.color = blend_premultiply(style->color),
		.op = style->blend,
		.evenodd = style->rule == RASTER_FILL_EVEN_ODD,
		.frags = f,
	};

	if (style->method == RASTER_METHOD_TESSELLATE)
		return fill_tessellated(ctx, r, &p, style->aa, style->seed);
	return fill_rings(ctx, r, &p, style);
}

/* The fixed-point fraction bits of style's fill: the exact fill's cells are finer than 24.8. */
static int32_t fill_shift(const struct raster_style *style)
{
	return style->aa == RASTER_AA_EXACT ? CELL_SHIFT : FIX_SHIFT;
}

/* polygon_fill_frags once check_call has passed. */
static int fill_checked(struct raster_ctx *ctx, struct raster_surface *s,
			const struct raster_point *pts, const uint32_t *counts, uint32_t ncontours,
			const struct raster_style *style, const struct target_frags *f)
{
	size_t total = 0;
	bool inside, beyond;
	int err;

	if (ncontours && !counts)
		return -EINVAL;
	for (uint32_t i = 0; i < ncontours; i++)
		total += counts[i];
	if (total && !pts)
		return -EINVAL;

	struct raster_rect box = raster_surface_box(s);

	err = check_points(pts, total, box, &inside, &beyond);
	if (err || beyond || box.x0 >= box.x1 || box.y0 >= box.y1 ||
	    (!f && !blend_visible(style->color, style->blend)))
		return err;

	struct rings r;
	struct fix_point small[CLIP_SMALL];
	uint32_t nsmall;

	/* a small shape in the box needs neither the clip's splits nor its buffer */
	if (inside && ncontours == 1 && counts[0] >= 3 && counts[0] <= CLIP_SMALL) {
		if (!clip_small_inside(pts, counts[0], box, fill_shift(style), small, &nsmall, &r))
			return 0;
	} else {
		err = clip_rings_fixed(ctx, pts, counts, ncontours, box, inside, fill_shift(style),
				       &r);
		if (err || !r.ncontours)
			return err;
	}
	return fill_clipped(ctx, s, &r, style, f);
}

/* f NULL: polygon_fill. */
int polygon_fill_frags(struct raster_ctx *ctx, struct raster_surface *s,
		       const struct raster_point *pts, const uint32_t *counts, uint32_t ncontours,
		       const struct raster_style *style, const struct target_frags *f)
{
	int err = check_call(ctx, s, style);

	return err ? err : fill_checked(ctx, s, pts, counts, ncontours, style, f);
}

/*
 * The polygons of a batch one by one, each counts[i] points of size bytes
 * from pts: without a target the call is checked once for all of them (a
 * batch of small ones spent a good part of each on the checks) and each
 * filled by one(.., true); through a target each by one(.., false), which
 * checks it alone. The count drawn in *drawn (when not NULL). Exact
 * fills without a target are held meanwhile (fill_exact_flush), to be
 * drawn band by band together at the end, or before a polygon fill_exact
 * does not hold; a polygon refused for room while they are is filled
 * again once their room is given back, as it would have been without.
 * The room they took is given back at the end, so a later call has what
 * it would have had.
 */
static inline __attribute__((always_inline)) int
fill_batch(struct raster_ctx *ctx, struct raster_surface *s, const void *pts, size_t size,
	   const uint32_t *counts, uint32_t n, const struct raster_style *style, uint32_t *drawn,
	   int (*one)(struct raster_ctx *, struct raster_surface *, const void *, const uint32_t *,
		      const struct raster_style *, bool))
{
	bool whole = s && !s->target;
	int err = whole && n ? check_call(ctx, s, style) : 0;
	bool hold = whole && n && !err && style->aa == RASTER_AA_EXACT &&
		    style->method == RASTER_METHOD_SCANLINE;
	const char *at = pts;
	uint32_t i = 0;

	if (!err && n && !counts)
		err = -EINVAL;
	if (hold)
		ctx->held.on = true;
	for (; !err && i < n; at += (size_t)counts[i++] * size) {
		err = one(ctx, s, at, &counts[i], style, whole);
		/* out of room with fills held: theirs given back, and the rest one by one */
		if ((err == -E2BIG || err == -ENOMEM) && hold && ctx->held.on) {
			fill_exact_release(ctx);
			err = one(ctx, s, at, &counts[i], style, whole);
		}
		if (err < 0)
			break;
		err = 0;
	}
	/* the held buffers given back: they hold a batch, not one polygon, and count against the limit */
	if (hold)
		fill_exact_release(ctx);
	if (drawn)
		*drawn = i;
	return err;
}

static int fill_one(struct raster_ctx *ctx, struct raster_surface *s, const void *pts,
		    const uint32_t *count, const struct raster_style *style, bool checked)
{
	return checked ? fill_checked(ctx, s, pts, count, 1, style, NULL)
		       : raster_fill_polygon(ctx, s, pts, count, 1, style);
}

int raster_fill_polygons(struct raster_ctx *ctx, struct raster_surface *s,
			 const struct raster_point *pts, const uint32_t *counts, uint32_t n,
			 const struct raster_style *style, uint32_t *drawn)
{
	return fill_batch(ctx, s, pts, sizeof(*pts), counts, n, style, drawn, fill_one);
}

/*
 * One small contour of whole points without a target, as fill_checked
 * fills it; 1 when some lie outside the box, for polygon_widen16.
 */
static int fill_small16(struct raster_ctx *ctx, struct raster_surface *s,
			const struct raster_point16 *pts, uint32_t n,
			const struct raster_style *style)
{
	struct raster_rect box = raster_surface_box(s);
	struct fix_point small[CLIP_SMALL];
	uint32_t nsmall;
	struct rings r;
	int in;

	if (box.x0 >= box.x1 || box.y0 >= box.y1 || !blend_visible(style->color, style->blend))
		return 0;
	in = clip_small16(pts, n, &box, fill_shift(style), small, &nsmall, &r);
	if (in <= 0)
		return -in;
	return fill_clipped(ctx, s, &r, style, NULL);
}

const struct raster_point *polygon_widen16(struct raster_ctx *ctx, const struct raster_point16 *pts,
					   const uint32_t *counts, uint32_t ncontours, int *err)
{
	size_t total = 0;
	struct raster_point *p;

	*err = -EINVAL;
	if (!ctx || (ncontours && !counts))
		return NULL;
	for (uint32_t i = 0; i < ncontours; i++)
		total += counts[i];
	if (total && !pts)
		return NULL;
	*err = -E2BIG;
	if (total > SIZE_MAX / sizeof(*p))
		return NULL;
	*err = raster_buf_reserve(&ctx->ends16, total * sizeof(*p) + 1);
	if (*err)
		return NULL;
	p = ctx->ends16.data;
	for (size_t i = 0; i < total; i++)
		p[i] = (struct raster_point){pts[i].x, pts[i].y};
	return p;
}

/* polygon_fill16 once check_call has passed. */
static int fill_checked16(struct raster_ctx *ctx, struct raster_surface *s,
			  const struct raster_point16 *pts, const uint32_t *counts,
			  uint32_t ncontours, const struct raster_style *style)
{
	const struct raster_point *p;
	int err;

	if (ncontours == 1 && counts && pts && counts[0] >= 3 && counts[0] <= CLIP_SMALL) {
		err = fill_small16(ctx, s, pts, counts[0], style);
		if (err <= 0)
			return err;
	}
	p = polygon_widen16(ctx, pts, counts, ncontours, &err);
	return p ? fill_checked(ctx, s, p, counts, ncontours, style, NULL) : err;
}

int polygon_fill16(struct raster_ctx *ctx, struct raster_surface *s,
		   const struct raster_point16 *pts, const uint32_t *counts, uint32_t ncontours,
		   const struct raster_style *style)
{
	int err = check_call(ctx, s, style);

	return err ? err : fill_checked16(ctx, s, pts, counts, ncontours, style);
}

static int fill_one16(struct raster_ctx *ctx, struct raster_surface *s, const void *pts,
		      const uint32_t *count, const struct raster_style *style, bool checked)
{
	return checked ? fill_checked16(ctx, s, pts, count, 1, style)
		       : raster_fill_polygon16(ctx, s, pts, count, 1, style);
}

/* raster_fill_polygons of int16 points: the same batch, through fill_checked16. */
int raster_fill_polygons16(struct raster_ctx *ctx, struct raster_surface *s,
			   const struct raster_point16 *pts, const uint32_t *counts, uint32_t n,
			   const struct raster_style *style, uint32_t *drawn)
{
	return fill_batch(ctx, s, pts, sizeof(*pts), counts, n, style, drawn, fill_one16);
}

int polygon_fill(struct raster_ctx *ctx, struct raster_surface *s, const struct raster_point *pts,
		 const uint32_t *counts, uint32_t ncontours, const struct raster_style *style)
{
	return polygon_fill_frags(ctx, s, pts, counts, ncontours, style, NULL);
}

/* Pixels whose centre is at or right of the 24.8 edge x: the top-left rule. */
static int32_t first_centre(double x)
{
	int32_t f = fix_round(x, FIX_SHIFT) - FIX_ONE / 2;

	return f <= 0 ? -((-f) >> FIX_SHIFT) : ((f - 1) >> FIX_SHIFT) + 1;
}

static bool is_whole(double v)
{
	return v == floor(v);
}

/* op of color over the pixel rectangle [x0, x1) x [y0, y1), all of it covered. */
static void fill_pixels(struct raster_surface *s, int32_t x0, int32_t y0, int32_t x1, int32_t y1,
			uint32_t color, enum raster_blend op)
{
	uint32_t *row = s->pixels + (size_t)y0 * (size_t)s->stride;

	for (int32_t y = y0; y < y1; y++, row += s->stride)
		blend_op_span(row + x0, x1 - x0, color, 255, op);
}

int polygon_fill_rect(struct raster_ctx *ctx, struct raster_surface *s, double x, double y,
		      double w, double h, const struct raster_style *style)
{
	int err = check_call(ctx, s, style);

	if (err)
		return err;
	if (!isfinite(x) || !isfinite(y) || !isfinite(w) || !isfinite(h))
		return -EINVAL;

	struct raster_rect box = raster_surface_box(s);
	double x0 = fmax(fmin(x, x + w), box.x0), x1 = fmin(fmax(x, x + w), box.x1);
	double y0 = fmax(fmin(y, y + h), box.y0), y1 = fmin(fmax(y, y + h), box.y1);
	uint32_t color = blend_premultiply(style->color);

	if (!(x0 < x1 && y0 < y1) || !blend_visible(style->color, style->blend))
		return 0;
	if (style->aa == RASTER_AA_NONE) {
		fill_pixels(s, first_centre(x0), first_centre(y0), first_centre(x1),
			    first_centre(y1), color, style->blend);
		return 0;
	}
	if (is_whole(x0) && is_whole(x1) && is_whole(y0) && is_whole(y1)) {
		fill_pixels(s, (int32_t)x0, (int32_t)y0, (int32_t)x1, (int32_t)y1, color,
			    style->blend);
		return 0;
	}

	struct raster_point quad[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
	uint32_t four = 4;

	return polygon_fill(ctx, s, quad, &four, 1, style);
}
