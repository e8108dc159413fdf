/* SPDX-License-Identifier: MIT */
/*
 * raster_fill_polygon_motion: motion blur as the mean of a polygon's
 * coverage at n instants of the shutter.
 *
 * Everything is checked first, the polygon's place at every instant
 * included (a pose that carries a point past double's range is -EINVAL),
 * and every scratch buffer is reserved before the first instant is drawn.
 * Each instant's coverage is the polygon fill itself (polygon_fill,
 * opaque white onto a zeroed scratch surface of s's size, so a supersampling
 * mode's seeded samples fall where they would on s), added into a per-pixel
 * sum held in a second scratch surface. The sums become the mean coverage,
 * rounded once, and target_apply blends it with the style's colour and
 * operator (through s's target when it has one). s is written only then,
 * so an error at any instant leaves it as it was.
 *
 * The work is bounded by the shape's sweep, not the surface: the box is the
 * drawable box ∩ the union of the instants' bounding boxes (grown by 1 px),
 * and each instant is drawn, summed and zeroed again over its own box alone.
 */
#include <errno.h>
#include <math.h>

#include "blend.h"
#include "ctx.h"
#include "fill.h"
#include "hash.h"
#include "target.h"

/* Salt of the time samples' hash, apart from the spatial samples' seeds. */
#define TIME_SALT 0x74696d65

/* The linear interpolation of a to b at t, exactly a when they are equal, never overflowing. */
static double lerp(double a, double b, double t)
{
	return a == b ? a : a * (1 - t) + b * t;
}

double raster_motion_time(const struct raster_motion *mo, uint32_t i)
{
	double u = (double)(hash_of(mo->seed ^ TIME_SALT, (int32_t)i, 0, 0) >> 8) * 0x1p-24;
	double n = mo->samples;

	switch (mo->time) {
	case RASTER_TIME_JITTER:
		return (i + u) / n;
	case RASTER_TIME_STOCHASTIC:
		return u;
	default:
		return (i + 0.5) / n;
	}
}

struct raster_instant raster_motion_instant(const struct raster_motion *mo, double t)
{
	double a = lerp(mo->from.angle, mo->to.angle, t);
	double k = lerp(mo->from.scale, mo->to.scale, t);
	double c = a == 0 ? k : cos(a) * k, s = a == 0 ? 0 : sin(a) * k;

	return (struct raster_instant){ c - 1, -s, s, c - 1, lerp(mo->from.tx, mo->to.tx, t),
					lerp(mo->from.ty, mo->to.ty, t), c == 1 && s == 0 };
}

/* p at the instant: written as p plus a correction, so the identity leaves p exactly. */
struct raster_point raster_motion_move(const struct raster_instant *in, struct raster_point pivot,
				       struct raster_point p)
{
	double dx = p.x - pivot.x, dy = p.y - pivot.y;

	if (in->still)
		return (struct raster_point){p.x + in->tx, p.y + in->ty};
	return (struct raster_point){p.x + (in->m00 * dx + in->m01 * dy) + in->tx,
				     p.y + (in->m10 * dx + in->m11 * dy) + in->ty};
}

static bool pose_ok(const struct raster_pose *p)
{
	return isfinite(p->tx) && isfinite(p->ty) && isfinite(p->angle) && isfinite(p->scale) &&
	       p->scale > 0;
}

static int check_motion(const struct raster_motion *mo)
{
	if (!mo || mo->samples < 1 || mo->samples > RASTER_MAX_TIME_SAMPLES ||
	    (unsigned)mo->time >= RASTER_TIME_COUNT)
		return -EINVAL;
	if (!pose_ok(&mo->from) || !pose_ok(&mo->to) || !isfinite(mo->pivot.x) ||
	    !isfinite(mo->pivot.y))
		return -EINVAL;
	return 0;
}

/*
 * Each instant's box within s's clip into boxes[i] (empty where the polygon is
 * out of it), their union into *all; -EINVAL when a moved point is not
 * finite. Every point is checked here, moved or not.
 */
static int instant_boxes(const struct raster_point *pts, size_t n, const struct raster_motion *mo,
			 const struct raster_surface *s, struct raster_rect *boxes,
			 struct raster_rect *all)
{
	*all = (struct raster_rect){0, 0, 0, 0};
	for (uint32_t i = 0; i < mo->samples; i++) {
		struct raster_instant in = raster_motion_instant(mo, raster_motion_time(mo, i));
		double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;

		for (size_t j = 0; j < n; j++) {
			struct raster_point q = raster_motion_move(&in, mo->pivot, pts[j]);

			if (!isfinite(pts[j].x) || !isfinite(pts[j].y) || !isfinite(q.x) ||
			    !isfinite(q.y))
				return -EINVAL;
			x0 = fmin(x0, q.x);
			y0 = fmin(y0, q.y);
			x1 = fmax(x1, q.x);
			y1 = fmax(y1, q.y);
		}
		boxes[i] = n ? target_box(s, x0, y0, x1, y1, 1) : (struct raster_rect){0, 0, 0, 0};
		if (!raster_rect_empty(boxes[i]))
			*all = raster_rect_empty(*all) ? boxes[i]
						       : raster_rect_union(*all, boxes[i]);
	}
	return 0;
}

/* sum += the coverage (alpha) of cov over r, leaving cov 0 there for the next instant. */
static void add_coverage(struct raster_surface *sum, struct raster_surface *cov,
			 struct raster_rect r)
{
	for (int32_t y = r.y0; y < r.y1; y++) {
		uint32_t *d = sum->pixels + (size_t)y * (size_t)sum->stride;
		uint32_t *c = cov->pixels + (size_t)y * (size_t)cov->stride;

		for (int32_t x = r.x0; x < r.x1; x++) {
			d[x] += c[x] >> 24;
			c[x] = 0;
		}
	}
}

/*
 * The sums of n instants over r made their mean coverage, rounded once, as
 * opaque white's. (s + n/2) / n is a multiply by m = ceil(2^32 / n): with
 * s + n/2 < 2^17 and m n - 2^32 < n, the product's error stays below
 * 2^-15 < 1/n of the quotient, so the floor is exact.
 */
static void mean_coverage(struct raster_surface *sum, struct raster_rect r, uint32_t n)
{
	uint64_t m = ((1ull << 32) + n - 1) / n;

	for (int32_t y = r.y0; y < r.y1; y++) {
		uint32_t *d = sum->pixels + (size_t)y * (size_t)sum->stride;

		for (int32_t x = r.x0; x < r.x1; x++)
			d[x] = (uint32_t)((d[x] + n / 2) * m >> 32) * 0x01010101u;
	}
}

/*
 * Draw every instant of the checked polygon into sum, over the boxes: each
 * onto cov (0 over all the boxes) clipped to its own box, which
 * add_coverage leaves 0 again.
 */
static int sum_instants(struct raster_ctx *ctx, struct raster_surface cov,
			const struct raster_point *pts, const uint32_t *counts, uint32_t ncontours,
			size_t n, const struct raster_motion *mo, const struct raster_style *style,
			const struct raster_rect *boxes, struct raster_surface *sum)
{
	struct raster_point *q = ctx->motion.data;
	struct raster_style white = *style;
	int err = 0;

	white.color = 0xffffffffu;
	white.blend = RASTER_BLEND_SRC_OVER;
	for (uint32_t i = 0; i < mo->samples && !err; i++) {
		struct raster_instant in = raster_motion_instant(mo, raster_motion_time(mo, i));

		if (raster_rect_empty(boxes[i]))
			continue;
		for (size_t j = 0; j < n; j++)
			q[j] = raster_motion_move(&in, mo->pivot, pts[j]);
		cov.clip = boxes[i];
		err = polygon_fill(ctx, &cov, q, counts, ncontours, &white);
		if (!err)
			add_coverage(sum, &cov, boxes[i]);
	}
	return err;
}

int raster_fill_polygon_motion(struct raster_ctx *ctx, struct raster_surface *s,
			       const struct raster_point *pts, const uint32_t *counts,
			       uint32_t ncontours, const struct raster_motion *motion,
			       const struct raster_style *style)
{
	struct raster_rect boxes[RASTER_MAX_TIME_SAMPLES], all;
	struct raster_surface sum, cov;
	size_t n = 0;
	int err = raster_style_check(style);

	if (!err)
		err = ctx ? raster_surface_check(s) : -EINVAL;
	if (!err && s->target)
		err = raster_target_check(s->target, s->width, s->height);
	if (!err)
		err = check_motion(motion);
	if (err || (ncontours && !counts))
		return err ? err : -EINVAL;
	for (uint32_t i = 0; i < ncontours; i++)
		n += counts[i];
	if (n && !pts)
		return -EINVAL;
	err = instant_boxes(pts, n, motion, s, boxes, &all);
	/* through a target even a draw that covers nothing writes the masks */
	if (err ||
	    (!s->target && (raster_rect_empty(all) || !blend_visible(style->color, style->blend))))
		return err;
	err = raster_buf_reserve(&ctx->motion, n * sizeof(struct raster_point));
	if (!err)
		err = target_scratch(ctx, s, all, 0, &cov);
	if (!err)
		err = target_scratch(ctx, s, all, 1, &sum);
	if (!err)
		err = sum_instants(ctx, cov, pts, counts, ncontours, n, motion, style, boxes, &sum);
	if (err)
		return err;
	mean_coverage(&sum, all, motion->samples);
	target_apply(s, all, &sum, NULL, blend_premultiply(style->color), style->blend);
	return 0;
}
