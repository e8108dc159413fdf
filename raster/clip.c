/* SPDX-License-Identifier: MIT */
/*
 * Clipping polygons to the clip box in double precision, then converting
 * them to fixed point (24.8, or 22.10 for the exact fill).
 *
 * Instead of cutting contours, every boundary point is clamped into the box:
 * f(x, y) = (clamp(x, x0, x1), clamp(y, y0, y1)). The straight homotopy from
 * a contour to its image never crosses the open box (a clamped point moves
 * towards the box along coordinates that stay outside it), so the winding
 * number of every point inside the box is unchanged, under either fill rule.
 * Pieces outside the box land on its border: horizontal ones add nothing,
 * vertical ones at x0 stand in for everything left of the box, and those at
 * x1 lie right of every pixel drawn. f is linear between the points where
 * an edge crosses a side of the box, so each edge is split there, giving at
 * most five points per edge; clamped coordinates are at most RASTER_MAX_DIM,
 * 2^24 even in 22.10, far inside 32 bits. No guard band is needed: the artificial
 * vertical edges lie on whole pixel boundaries, where they contribute
 * exactly full or no coverage.
 */
#include <errno.h>
#include <math.h>

#include "fill.h"

/* A double-double: the unevaluated sum hi + lo. */
struct dd {
	double hi, lo;
};

/* a - b exactly (Knuth's two-sum). */
static struct dd dd_sub(double a, double b)
{
	double s = a - b;
	double v = s - a;

	return (struct dd){ s, (a - (s - v)) - (b + v) };
}

static struct dd dd_norm(double hi, double lo)
{
	double s = hi + lo;

	return (struct dd){ s, lo - (s - hi) };
}

/* a * b with a relative error below 2^-102. */
static struct dd dd_mul(struct dd a, struct dd b)
{
	double p = a.hi * b.hi;
	double e = fma(a.hi, b.hi, -p);

	e += a.hi * b.lo + a.lo * b.hi;
	return dd_norm(p, e);
}

/* n / d with a relative error below 2^-100. */
static struct dd dd_div(struct dd n, struct dd d)
{
	double q = n.hi / d.hi;
	double p = q * d.hi;
	double pe = fma(q, d.hi, -p);
	double r = ((n.hi - p) - pe) + n.lo - q * d.lo;

	return dd_norm(q, r / d.hi);
}

/*
 * The b coordinate where the line through (a0, b0) and (a1, b1) meets a = c
 * (a0 != a1). The offset from the endpoint nearer to c is computed in
 * double-double from exact differences, so the error is at most
 * 2^-100 |b - b_near| + ulp(b)/2: below 2^-30 px whenever the nearer
 * endpoint is within 2^70 px of the box, and below 1/256 px even with both
 * endpoints 2^92 px away. Coordinates above 2^480 are scaled by a power of
 * two first so that no product overflows.
 */
static double cross_at(double a0, double b0, double a1, double b1, double c)
{
	double m = fmax(fmax(fabs(a0), fabs(a1)), fmax(fabs(b0), fabs(b1)));
	double k = m > 0x1p480 ? 0x1p-540 : 1.0;

	if (fabs(c - a1) < fabs(c - a0)) {
		double t = a0, u = b0;

		a0 = a1, b0 = b1, a1 = t, b1 = u;
	}
	a0 *= k, b0 *= k, a1 *= k, b1 *= k, c *= k;
	struct dd q = dd_div(dd_mul(dd_sub(c, a0), dd_sub(b1, b0)), dd_sub(a1, a0));
	struct dd s = dd_sub(b0, -q.hi);

	return (s.hi + (s.lo + q.lo)) / k;
}

/* Writes the clamped rings of one polygon. */
struct emitter {
	struct fix_point *pts, *start;
	double x0, y0, x1, y1;
	struct fix_point lo, hi; /* the box's corners in fixed point */
	struct fix_point min, max;
	int32_t shift;
};

/*
 * Whether a, b, c lie on one side of the box's border (corners lo, hi):
 * then the edges a -> b -> c add up to a -> c (horizontal ones add nothing,
 * vertical ones on one line the signed rows between their ends), so b can
 * go. What lies outside the box collapses to a few points on its border,
 * and a fill of one band of a long outline holds little more than what
 * crosses the band.
 */
static bool on_one_side(struct fix_point lo, struct fix_point hi, struct fix_point a,
			struct fix_point b, struct fix_point c)
{
	if (a.y == b.y && b.y == c.y)
		return b.y == lo.y || b.y == hi.y;
	return a.x == b.x && b.x == c.x && (b.x == lo.x || b.x == hi.x);
}

/*
 * p appended to the ring begun at start and ending before end, dropped
 * when it repeats the last point, or replacing the last one that
 * on_one_side lets go: the ring's new end. On pointers and values, so
 * that the loop over a contour inside the box keeps them in registers.
 */
static inline __attribute__((always_inline)) struct fix_point *
emit_to(const struct fix_point *start, struct fix_point *end, struct fix_point lo,
	struct fix_point hi, struct fix_point p)
{
	if (end > start && end[-1].x == p.x && end[-1].y == p.y)
		return end;
	if (end - start >= 2 && on_one_side(lo, hi, end[-2], end[-1], p)) {
		end[-1] = p;
		return end[-2].x == p.x && end[-2].y == p.y ? end - 1 : end;
	}
	*end = p;
	return end + 1;
}

static void emit_fix(struct emitter *em, int32_t x, int32_t y)
{
	em->pts = emit_to(em->start, em->pts, em->lo, em->hi, (struct fix_point){ x, y });
}

static void emit(struct emitter *em, double x, double y)
{
	x = fmin(fmax(x, em->x0), em->x1);
	y = fmin(fmax(y, em->y0), em->y1);
	emit_fix(em, fix_round(x, em->shift), fix_round(y, em->shift));
}

/* Emits the points where the in-band piece e -> x of p -> q meets x = c. */
static void split_x(struct emitter *em, struct raster_point p, struct raster_point q,
		    struct raster_point e, struct raster_point x)
{
	double side[2] = { em->x0, em->x1 };
	int first = e.x < x.x ? 0 : 1;
	double ylo = fmin(e.y, x.y), yhi = fmax(e.y, x.y);

	for (int i = 0; i < 2; i++) {
		double c = side[first ^ i];

		if ((e.x < c && c < x.x) || (x.x < c && c < e.x))
			emit(em, c, fmin(fmax(cross_at(p.x, p.y, q.x, q.y, c), ylo), yhi));
	}
}

/* Emits f of the edge p -> q, except f(p), which the previous edge emitted. */
static void clip_edge(struct emitter *em, struct raster_point p, struct raster_point q)
{
	double lo = em->y0, hi = em->y1;
	struct raster_point e = p, x = q;

	if ((p.y <= lo && q.y <= lo) || (p.y >= hi && q.y >= hi)) {
		emit(em, q.x, q.y);
		return;
	}
	if (p.y < lo || p.y > hi)
		e = (struct raster_point){ cross_at(p.y, p.x, q.y, q.x, p.y < lo ? lo : hi),
					   p.y < lo ? lo : hi };
	if (q.y < lo || q.y > hi)
		x = (struct raster_point){ cross_at(p.y, p.x, q.y, q.x, q.y < lo ? lo : hi),
					   q.y < lo ? lo : hi };
	emit(em, e.x, e.y);
	split_x(em, p, q, e, x);
	emit(em, x.x, x.y);
	emit(em, q.x, q.y);
}

/* True when the ring of n points encloses some area, i.e. is not collinear. */
static bool ring_has_area(const struct fix_point *v, uint32_t n)
{
	int64_t ax = v[1].x - v[0].x, ay = v[1].y - v[0].y;

	for (uint32_t i = 2; i < n; i++) {
		int64_t bx = v[i].x - v[0].x, by = v[i].y - v[0].y;

		if (ax * by != ay * bx)
			return true;
	}
	return false;
}

/* Closes the ring begun at em->start; keeps it when it has area. */
static bool ring_finish(struct emitter *em)
{
	struct fix_point *s = em->start;

	while (em->pts - s > 1 && em->pts[-1].x == s->x && em->pts[-1].y == s->y)
		em->pts--;
	if (em->pts - s < 3 || !ring_has_area(s, (uint32_t)(em->pts - s))) {
		em->pts = s;
		return false;
	}
	for (struct fix_point *v = s; v < em->pts; v++) {
		em->min.x = v->x < em->min.x ? v->x : em->min.x;
		em->min.y = v->y < em->min.y ? v->y : em->min.y;
		em->max.x = v->x > em->max.x ? v->x : em->max.x;
		em->max.y = v->y > em->max.y ? v->y : em->max.y;
	}
	return true;
}

static void clip_contour(struct emitter *em, const struct raster_point *c, uint32_t n,
			 bool inside)
{
	if (inside) {
		const struct fix_point *start = em->start;
		struct fix_point *end = em->pts, lo = em->lo, hi = em->hi;
		int32_t shift = em->shift;

		for (uint32_t i = 0; i < n; i++)
			end = emit_to(start, end, lo, hi,
				      (struct fix_point){ fix_round(c[i].x, shift),
							  fix_round(c[i].y, shift) });
		em->pts = end;
		return;
	}
	emit(em, c[n - 1].x, c[n - 1].y);
	for (uint32_t i = 0; i < n; i++)
		clip_edge(em, i ? c[i - 1] : c[n - 1], c[i]);
}

int clip_rings_reserve(struct raster_ctx *ctx, size_t total, uint32_t ncontours)
{
	if (total > UINT32_MAX / 6 ||
	    raster_buf_reserve(&ctx->ring, (5 * total + ncontours) * sizeof(struct fix_point)) ||
	    raster_buf_reserve(&ctx->ring_counts, ncontours * sizeof(uint32_t)))
		return raster_mem_error(&ctx->mem);
	return 0;
}

int clip_rings_fixed(struct raster_ctx *ctx, const struct raster_point *pts,
		     const uint32_t *counts, uint32_t ncontours,
		     struct raster_rect box, bool inside, int32_t shift, struct rings *out)
{
	size_t total = 0;

	for (uint32_t i = 0; i < ncontours; i++)
		total += counts[i];

	int err = clip_rings_reserve(ctx, total, ncontours);

	if (err)
		return err;

	struct emitter em = {
		.pts = ctx->ring.data, .x0 = box.x0, .y0 = box.y0, .x1 = box.x1, .y1 = box.y1,
		.lo = { box.x0 * (1 << shift), box.y0 * (1 << shift) },
		.hi = { box.x1 * (1 << shift), box.y1 * (1 << shift) },
		.min = { INT32_MAX, INT32_MAX }, .max = { INT32_MIN, INT32_MIN }, .shift = shift,
	};
	uint32_t *rc = ctx->ring_counts.data;

	out->ncontours = 0;
	for (uint32_t i = 0; i < ncontours; pts += counts[i], i++) {
		if (counts[i] < 3)
			continue;
		em.start = em.pts;
		clip_contour(&em, pts, counts[i], inside);
		if (ring_finish(&em))
			rc[out->ncontours++] = (uint32_t)(em.pts - em.start);
	}
	out->pts = ctx->ring.data;
	out->counts = rc;
	out->npts = (uint32_t)(em.pts - out->pts);
	out->shift = shift;
	out->box = box;
	out->min = em.min;
	out->max = em.max;
	return 0;
}

/*
 * One contour inside the box through clip_contour into v, the emitter's
 * buffer: what the emitter keeps of it (0: no ring).
 */
static uint32_t small_emitted(const struct raster_point *pts, uint32_t n, struct raster_rect box,
			      int32_t shift, struct fix_point *v, struct fix_point *min,
			      struct fix_point *max)
{
	struct emitter em = {
		.pts = v, .start = v,
		.lo = { box.x0 * (1 << shift), box.y0 * (1 << shift) },
		.hi = { box.x1 * (1 << shift), box.y1 * (1 << shift) },
		.min = { INT32_MAX, INT32_MAX }, .max = { INT32_MIN, INT32_MIN }, .shift = shift,
	};

	clip_contour(&em, pts, n, true);
	if (!ring_finish(&em))
		return 0;
	*min = em.min;
	*max = em.max;
	return (uint32_t)(em.pts - v);
}

/* A point's two coordinates in one word, so that one compare tells two points apart. */
static uint64_t fix_key(struct fix_point q)
{
	return (uint64_t)(uint32_t)q.x << 32 | (uint32_t)q.y;
}

/*
 * Whether the ring of n points v (all in box, min and max their bounds)
 * is kept whole when it has area: with no point equal to the one before
 * it (the last before the first) and none on the border of the box
 * (where on_one_side looks; all lie in it, so the bounds tell) it leaves
 * emit_to and ring_finish nothing to drop or replace, as any triangle.
 * Any other goes through the emitter.
 */
static inline __attribute__((always_inline)) bool
small_plain(const struct fix_point *v, uint32_t n, struct raster_rect box, int32_t shift,
	    struct fix_point min, struct fix_point max)
{
	/* a triangle with area repeats no point, nor are three on one side of the box */
	if (n == 3)
		return true;

	uint64_t repeats = 0, last = fix_key(v[n - 1]);

	for (uint32_t i = 0; i < n; i++) {
		uint64_t k = fix_key(v[i]);

		repeats |= k == last;
		last = k;
	}
	return !repeats && min.x != box.x0 * (1 << shift) && min.y != box.y0 * (1 << shift) &&
	       max.x != box.x1 * (1 << shift) && max.y != box.y1 * (1 << shift);
}

/* The ring of *count points v (none: false) in out. */
static inline __attribute__((always_inline)) bool
small_ring(const struct fix_point *v, const uint32_t *count, struct raster_rect box, int32_t shift,
	   struct fix_point min, struct fix_point max, struct rings *out)
{
	if (!*count)
		return false;
	*out = (struct rings){ .pts = v, .counts = count, .ncontours = 1, .npts = *count,
			       .shift = shift, .box = box, .min = min, .max = max };
	return true;
}

/* The points converted in one pass, their bounds in registers. */
static inline __attribute__((always_inline)) bool
small_inside(const struct raster_point *pts, uint32_t n, struct raster_rect box, int32_t shift,
	     struct fix_point *v, uint32_t *count, struct rings *out)
{
	struct fix_point min = { INT32_MAX, INT32_MAX }, max = { INT32_MIN, INT32_MIN };

	for (uint32_t i = 0; i < n; i++) {
		struct fix_point q = { fix_round(pts[i].x, shift), fix_round(pts[i].y, shift) };

		min.x = q.x < min.x ? q.x : min.x;
		min.y = q.y < min.y ? q.y : min.y;
		max.x = q.x > max.x ? q.x : max.x;
		max.y = q.y > max.y ? q.y : max.y;
		v[i] = q;
	}
	if (small_plain(v, n, box, shift, min, max))
		*count = ring_has_area(v, n) ? n : 0;
	else
		*count = small_emitted(pts, n, box, shift, v, &min, &max);
	return small_ring(v, count, box, shift, min, max, out);
}

/* A triangle's loops unrolled: the common small shape. */
bool clip_small_inside(const struct raster_point *pts, uint32_t n, struct raster_rect box,
		       int32_t shift, struct fix_point v[CLIP_SMALL], uint32_t *count,
		       struct rings *out)
{
	if (n == 3)
		return small_inside(pts, 3, box, shift, v, count, out);
	return small_inside(pts, n, box, shift, v, count, out);
}

/*
 * clip_small16 with its loops unrolled for a triangle: the points
 * converted and bounded in one pass, the bounds (in pixels) compared with
 * the box's (the same comparisons as of the doubles with the box's).
 */
static inline __attribute__((always_inline)) int
small16(const struct raster_point16 *pts, uint32_t n, struct raster_rect box, int32_t shift,
	struct fix_point *v, uint32_t *count, struct rings *out)
{
	struct fix_point min = { INT32_MAX, INT32_MAX }, max = { INT32_MIN, INT32_MIN };

#pragma GCC unroll 8
	for (uint32_t i = 0; i < n; i++) {
		struct fix_point q = { pts[i].x, pts[i].y };

		min.x = q.x < min.x ? q.x : min.x;
		min.y = q.y < min.y ? q.y : min.y;
		max.x = q.x > max.x ? q.x : max.x;
		max.y = q.y > max.y ? q.y : max.y;
		v[i] = (struct fix_point){ q.x * (1 << shift), q.y * (1 << shift) };
	}
	if (max.x <= box.x0 || min.x >= box.x1 || max.y <= box.y0 || min.y >= box.y1)
		return 0;
	if (min.x < box.x0 || max.x > box.x1 || min.y < box.y0 || max.y > box.y1)
		return -1;
	min = (struct fix_point){ min.x * (1 << shift), min.y * (1 << shift) };
	max = (struct fix_point){ max.x * (1 << shift), max.y * (1 << shift) };
	if (small_plain(v, n, box, shift, min, max)) {
		*count = ring_has_area(v, n) ? n : 0;
	} else {
		struct raster_point wide[CLIP_SMALL];

		for (uint32_t i = 0; i < n; i++)
			wide[i] = (struct raster_point){ pts[i].x, pts[i].y };
		*count = small_emitted(wide, n, box, shift, v, &min, &max);
	}
	return small_ring(v, count, box, shift, min, max, out);
}

/*
 * The box by address, read field by field: passed in two registers it was
 * spilled and reloaded as one vector, a load that waits on both stores.
 */
int clip_small16(const struct raster_point16 *pts, uint32_t n, const struct raster_rect *box,
		 int32_t shift, struct fix_point v[CLIP_SMALL], uint32_t *count, struct rings *out)
{
	struct raster_rect b = { box->x0, box->y0, box->x1, box->y1 };

	if (n == 3)
		return small16(pts, 3, b, shift, v, count, out);
	return small16(pts, n, b, shift, v, count, out);
}

int clip_rings(struct raster_ctx *ctx, const struct raster_point *pts,
	       const uint32_t *counts, uint32_t ncontours,
	       struct raster_rect box, bool inside, struct rings *out)
{
	return clip_rings_fixed(ctx, pts, counts, ncontours, box, inside, FIX_SHIFT, out);
}
