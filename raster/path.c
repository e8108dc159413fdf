/* SPDX-License-Identifier: MIT */
/*
 * Paths of lines and Bézier curves (raster.h, "Paths"): checked, mapped
 * by an affine map and flattened into closed polylines, then filled as
 * raster_fill_polygon fills them, or turned into an A8 coverage mask by
 * the exact fill.
 *
 * A curve is cut into n equal parameter steps. The chord of a piece h
 * long in t strays from the curve by at most h^2 / 8 times the largest
 * |B''| on it: B'' = 2 (p0 - 2 p1 + p2) for a quadratic, and for a cubic
 * 6 times a blend of its two second differences, so at most 6 times the
 * larger. n is the fewest steps whose bound is within the tolerance. The
 * points are the curve's own at t = i / n, each evaluated from the control
 * points (no forward differences whose errors add up), the last one the
 * end point itself.
 */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "fill.h"
#include "target.h"

struct raster_affine raster_affine_identity(void)
{
	return (struct raster_affine){1, 0, 0, 1, 0, 0};
}

/* The points each op takes. */
static const uint32_t op_points[RASTER_PATH_OP_COUNT] = {1, 1, 2, 3};

/* A flattened path: closed contours as raster_fill_polygon takes them, and their points' box. */
struct flat {
	const struct raster_point *pts;
	const uint32_t *counts;
	uint32_t ncontours;
	size_t npts;
	double x0, y0, x1, y1;
};

static bool affine_finite(const struct raster_affine *m)
{
	return isfinite(m->xx) && isfinite(m->xy) && isfinite(m->yx) && isfinite(m->yy) &&
	       isfinite(m->x0) && isfinite(m->y0);
}

/*
 * -EINVAL unless every op is in range, the path begins with MOVE (or is
 * empty), takes exactly its npts points and every one is finite.
 */
static int path_check(const struct raster_path *path, const struct raster_affine *m)
{
	uint64_t need = 0;

	if (!path || (path->nops && !path->ops) || (path->npts && !path->pts) ||
	    (m && !affine_finite(m)))
		return -EINVAL;
	if (path->nops && path->ops[0] != RASTER_PATH_MOVE)
		return -EINVAL;
	for (uint32_t i = 0; i < path->nops; i++) {
		if (path->ops[i] >= RASTER_PATH_OP_COUNT)
			return -EINVAL;
		need += op_points[path->ops[i]];
	}
	if (need != path->npts)
		return -EINVAL;
	for (uint32_t i = 0; i < path->npts; i++)
		if (!isfinite(path->pts[i].x) || !isfinite(path->pts[i].y))
			return -EINVAL;
	return 0;
}

static struct raster_point map(const struct raster_affine *m, struct raster_point p)
{
	return (struct raster_point){m->xx * p.x + m->xy * p.y + m->x0,
				     m->yx * p.x + m->yy * p.y + m->y0};
}

/* a - 2 b + c, the second difference of three control points. */
static double second_diff(struct raster_point a, struct raster_point b, struct raster_point c)
{
	return hypot(a.x - 2 * b.x + c.x, a.y - 2 * b.y + c.y);
}

/*
 * The fewest n >= 1 with bound / n^2 <= tol: bound is the chord's
 * distance for one step. More than RASTER_PATH_MAX_POINTS (so too many)
 * when it would not fit, bound infinite included.
 */
static uint64_t curve_steps(double bound, double tol)
{
	if (!(bound > tol))
		return 1;

	double r = sqrt(bound / tol);

	if (!(r <= RASTER_PATH_MAX_POINTS))
		return (uint64_t)RASTER_PATH_MAX_POINTS + 1;

	uint64_t n = (uint64_t)ceil(r);

	while (n > 1 && bound / ((double)(n - 1) * (double)(n - 1)) <= tol)
		n--;
	while (bound / ((double)n * (double)n) > tol)
		n++;
	return n;
}

/* Where a walk writes: NULL pts counts only. */
struct walk {
	struct raster_point *pts;
	uint32_t *counts;
	size_t npts;
	uint32_t ncontours;
	double x0, y0, x1, y1;
};

/* Writes p (finite) and grows the box by it; counts only without w->pts. */
static void put(struct walk *w, struct raster_point p)
{
	if (w->pts) {
		w->pts[w->npts] = p;
		w->counts[w->ncontours - 1]++;
		w->x0 = p.x < w->x0 ? p.x : w->x0, w->y0 = p.y < w->y0 ? p.y : w->y0;
		w->x1 = p.x > w->x1 ? p.x : w->x1, w->y1 = p.y > w->y1 ? p.y : w->y1;
	}
	w->npts++;
}

/*
 * The n points of a curve after its start, written at w's end with its
 * contour's count and its box grown once for them all: point i < n is
 * at[i] (made by the caller), the last one the curve's end point.
 */
static void put_run(struct walk *w, struct raster_point *at, uint64_t n, struct raster_point end)
{
	double x0 = w->x0, y0 = w->y0, x1 = w->x1, y1 = w->y1;

	at[n - 1] = end;
	for (uint64_t i = 0; i < n; i++) {
		double x = at[i].x, y = at[i].y;

		x0 = x < x0 ? x : x0, y0 = y < y0 ? y : y0;
		x1 = x > x1 ? x : x1, y1 = y > y1 ? y : y1;
	}
	w->x0 = x0, w->y0 = y0, w->x1 = x1, w->y1 = y1;
	w->counts[w->ncontours - 1] += (uint32_t)n;
	w->npts += n;
}

/* The points of a quadratic after p0 at t = i / n, i = 1 .. n. */
static void put_quad(struct walk *w, const struct raster_point *p, uint64_t n)
{
	double bx = 2 * (p[1].x - p[0].x), by = 2 * (p[1].y - p[0].y);
	double ax = p[0].x - 2 * p[1].x + p[2].x, ay = p[0].y - 2 * p[1].y + p[2].y;
	struct raster_point *at;

	if (!w->pts) {
		w->npts += n;
		return;
	}
	at = w->pts + w->npts;
	for (uint64_t i = 1; i < n; i++) {
		double t = (double)i / (double)n;

		at[i - 1] = (struct raster_point){p[0].x + t * (bx + t * ax), p[0].y + t * (by + t * ay)};
	}
	put_run(w, at, n, p[2]);
}

/* The points of a cubic after p0 at t = i / n, i = 1 .. n. */
static void put_cubic(struct walk *w, const struct raster_point *p, uint64_t n)
{
	double c1x = 3 * (p[1].x - p[0].x), c1y = 3 * (p[1].y - p[0].y);
	double c2x = 3 * (p[0].x - 2 * p[1].x + p[2].x), c2y = 3 * (p[0].y - 2 * p[1].y + p[2].y);
	double c3x = p[3].x - p[0].x + 3 * (p[1].x - p[2].x);
	double c3y = p[3].y - p[0].y + 3 * (p[1].y - p[2].y);
	struct raster_point *at;

	if (!w->pts) {
		w->npts += n;
		return;
	}
	at = w->pts + w->npts;
	for (uint64_t i = 1; i < n; i++) {
		double t = (double)i / (double)n;

		at[i - 1] = (struct raster_point){p[0].x + t * (c1x + t * (c2x + t * c3x)),
						  p[0].y + t * (c1y + t * (c2y + t * c3y))};
	}
	put_run(w, at, n, p[3]);
}

/*
 * Walks the checked path under m: counts (w->pts NULL) or writes its
 * flattening. -EINVAL when a mapped point is not finite, -E2BIG past
 * RASTER_PATH_MAX_POINTS.
 */
static int walk_path(struct walk *w, const struct raster_path *path, const struct raster_affine *m,
		     double tol)
{
	struct raster_point cur = {0, 0}, q[4];
	uint32_t k = 0;

	for (uint32_t i = 0; i < path->nops; i++) {
		uint8_t op = path->ops[i];
		uint32_t np = op_points[op];
		uint64_t n = 1;

		q[0] = cur;
		for (uint32_t j = 0; j < np; j++) {
			q[j + 1] = map(m, path->pts[k++]);
			if (!isfinite(q[j + 1].x) || !isfinite(q[j + 1].y))
				return -EINVAL;
		}
		if (op == RASTER_PATH_MOVE) {
			if (w->pts)
				w->counts[w->ncontours] = 0;
			w->ncontours++;
			put(w, q[1]);
		} else if (op == RASTER_PATH_LINE) {
			put(w, q[1]);
		} else if (op == RASTER_PATH_QUAD) {
			n = curve_steps(second_diff(q[0], q[1], q[2]) / 4, tol);
			if (n <= RASTER_PATH_MAX_POINTS)
				put_quad(w, q, n);
		} else {
			n = curve_steps(0.75 * fmax(second_diff(q[0], q[1], q[2]),
						    second_diff(q[1], q[2], q[3])),
					tol);
			if (n <= RASTER_PATH_MAX_POINTS)
				put_cubic(w, q, n);
		}
		if (n > RASTER_PATH_MAX_POINTS || w->npts > RASTER_PATH_MAX_POINTS)
			return -E2BIG;
		cur = q[np];
	}
	return 0;
}

/* The flattening of path under m (NULL: the identity) within tol, held in buf. */
static int path_flatten(struct raster_buf *buf, const struct raster_path *path,
			const struct raster_affine *m, double tol, struct flat *out)
{
	struct raster_affine id = raster_affine_identity();
	int err = path_check(path, m);

	if (err)
		return err;
	if (!(tol > 0) || !isfinite(tol))
		return -EINVAL;
	m = m ? m : &id;

	struct walk w = {NULL, NULL, 0, 0, INFINITY, INFINITY, -INFINITY, -INFINITY};

	err = walk_path(&w, path, m, tol);
	if (err)
		return err;

	size_t bytes = w.npts * sizeof(struct raster_point) + w.ncontours * sizeof(uint32_t);

	if (raster_buf_reserve(buf, bytes ? bytes : 1))
		return raster_mem_error(buf->mem);
	w.pts = buf->data;
	w.counts = (uint32_t *)(w.pts + w.npts);
	w.npts = w.ncontours = 0;
	walk_path(&w, path, m, tol);
	*out = (struct flat){w.pts, w.counts, w.ncontours, w.npts, w.x0, w.y0, w.x1, w.y1};
	return 0;
}

int raster_path_flatten(struct raster_ctx *ctx, const struct raster_path *path,
			const struct raster_affine *m, double tolerance,
			const struct raster_point **pts, const uint32_t **counts,
			uint32_t *ncontours)
{
	struct flat f;
	int err;

	if (!ctx || !pts || !counts || !ncontours)
		return -EINVAL;
	err = path_flatten(&ctx->points, path, m, tolerance, &f);
	if (err)
		return err;
	*pts = f.pts;
	*counts = f.counts;
	*ncontours = f.ncontours;
	return 0;
}

int raster_fill_path(struct raster_ctx *ctx, struct raster_surface *s,
		     const struct raster_path *path, const struct raster_affine *m,
		     const struct raster_style *style)
{
	struct flat f;
	int err = raster_style_check(style);

	if (!err && (!ctx || raster_surface_check(s)))
		err = -EINVAL;
	if (!err)
		err = path_flatten(&ctx->flat, path, m, RASTER_PATH_TOLERANCE, &f);
	if (err)
		return err;
	return raster_fill_polygon(ctx, s, f.pts, f.counts, f.ncontours, style);
}

/* The exact area coverage of the flattening f under rule into mask (checked). */
static int flat_coverage(struct raster_ctx *ctx, struct raster_mask *mask, const struct flat *f,
			 enum raster_fill_rule rule)
{
	int32_t w = mask->width, h = mask->height;
	struct raster_rect box = raster_rect_of_size(w, h);
	struct raster_surface area = {NULL, w, h, w, box, NULL};
	bool inside = f->x0 >= 0 && f->y0 >= 0 && f->x1 <= w && f->y1 <= h;
	struct rings r;
	int err = clip_rings_fixed(ctx, f->pts, f->counts, f->ncontours, box, inside, CELL_SHIFT, &r);

	if (!err && r.ncontours)
		err = fill_exact_reserve(ctx, r.npts, (r.max.x >> CELL_SHIFT) - (r.min.x >> CELL_SHIFT) + 1,
					 ((r.max.y + CELL_ONE - 1) >> CELL_SHIFT) - (r.min.y >> CELL_SHIFT));
	if (err)
		return err;
	if (r.ncontours && !fill_dense(ctx, &r, mask, rule == RASTER_FILL_EVEN_ODD))
		return 0;
	for (int32_t y = 0; y < h; y++)
		memset(mask->a + (size_t)y * (size_t)mask->stride, 0, (size_t)w);
	if (!r.ncontours)
		return 0;

	struct paint p = {
		.s = &area,
		.evenodd = rule == RASTER_FILL_EVEN_ODD,
		.a8 = mask->a,
		.a8_stride = mask->stride,
	};

	return fill_exact(ctx, &r, &p);
}

int raster_path_coverage(struct raster_ctx *ctx, struct raster_mask *mask,
			 const struct raster_path *path, const struct raster_affine *m,
			 enum raster_fill_rule rule)
{
	struct flat f;
	int err = 0;

	if (!ctx || mask_check(mask) || (unsigned)rule >= RASTER_FILL_COUNT)
		return -EINVAL;
	err = path_flatten(&ctx->flat, path, m, RASTER_PATH_TOLERANCE, &f);
	if (err)
		return err;
	return flat_coverage(ctx, mask, &f, rule);
}

int raster_polygon_coverage(struct raster_ctx *ctx, struct raster_mask *mask,
			    const struct raster_point *pts, const uint32_t *counts,
			    uint32_t ncontours, enum raster_fill_rule rule)
{
	struct flat f = {pts, counts, ncontours, 0, INFINITY, INFINITY, -INFINITY, -INFINITY};
	double nan = 0;

	if (!ctx || mask_check(mask) || (unsigned)rule >= RASTER_FILL_COUNT ||
	    (ncontours && !counts))
		return -EINVAL;
	for (uint32_t i = 0; i < ncontours; i++)
		f.npts += counts[i];
	if (f.npts && !pts)
		return -EINVAL;
	/* x - x is 0 unless x is not finite: summed, tested once (no branch a point) */
	for (size_t i = 0; i < f.npts; i++) {
		double x = pts[i].x, y = pts[i].y;

		nan += (x - x) + (y - y);
		f.x0 = x < f.x0 ? x : f.x0, f.y0 = y < f.y0 ? y : f.y0;
		f.x1 = x > f.x1 ? x : f.x1, f.y1 = y > f.y1 ? y : f.y1;
	}
	if (nan != 0)
		return -EINVAL;
	return flat_coverage(ctx, mask, &f, rule);
}
