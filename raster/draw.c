/* SPDX-License-Identifier: MIT */
/*
 * The public draw calls. A surface without a target is drawn on directly
 * by the internal draw (polygon.c, line.c, stroke.c, mesh.c, image.c),
 * which checks all its input; a surface with one goes through target.c,
 * which makes the same internal draw onto scratch surfaces over the
 * draw's bounding box, here: its points' box grown by what the draw can
 * reach past them (one pixel of antialiasing; a stroke's reach), within
 * clip ∩ surface; a polygon, line, stroke or image also gives the points
 * its pixels lie near, so that only each row's span of them is applied.
 * An aliased polygon or single hairline, which sets each of its pixels
 * once, skips the scratch: its pixels go through the target as it draws
 * them (target_frags), unless mask_out is to be zeroed where it does not
 * reach; so does an exact polygon of one contour or 1 px line with its
 * coverage where its ring is convex (fill_exact_convex.c), each one fill
 * handed the fragments as paint.frags, and through the scratch where not.
 */
#include <errno.h>
#include <math.h>

#include "fill.h"
#include "hairline.h"
#include "image.h"
#include "line.h"
#include "line_aa.h"
#include "mesh.h"
#include "stroke.h"
#include "target.h"

/* A bounding box of points, grown point by point (NaN stays NaN). */
struct bbox {
	double x0, y0, x1, y1;
};

static struct bbox bbox_empty(void)
{
	return (struct bbox){INFINITY, INFINITY, -INFINITY, -INFINITY};
}

static void bbox_add(struct bbox *b, double x, double y)
{
	if (!isfinite(x) || !isfinite(y)) {
		*b = (struct bbox){NAN, NAN, NAN, NAN};
		return;
	}
	b->x0 = fmin(b->x0, x), b->y0 = fmin(b->y0, y);
	b->x1 = fmax(b->x1, x), b->y1 = fmax(b->y1, y);
}

static void bbox_points(struct bbox *b, const struct raster_point *pts, size_t n)
{
	for (size_t i = 0; i < n && pts; i++)
		bbox_add(b, pts[i].x, pts[i].y);
}

/* The box of b grown by pad on s; no points: nothing, unless a point is not finite. */
static struct raster_rect bbox_rect(const struct raster_surface *s, struct bbox b, double pad)
{
	if (b.x0 > b.x1 || b.y0 > b.y1)
		return (struct raster_rect){0, 0, 0, 0};
	return target_box(s, b.x0, b.y0, b.x1, b.y1, pad);
}

/* How far past its points a line or stroke in style may draw (NaN: the whole box). */
static double line_pad(const struct raster_style *style)
{
	return style ? raster_style_reach(style) : NAN;
}

/* Through the target over box, the apply step visiting only the rows' spans o gives. */
static int through(struct raster_ctx *ctx, struct raster_surface *s,
		   int (*draw)(struct raster_ctx *, struct raster_surface *,
			       const struct raster_style *, const void *, bool),
		   const void *arg, const struct raster_style *style, struct raster_rect box,
		   const struct target_outline *o)
{
	struct target_draw d = {draw, arg, style, box, false, NULL};

	return target_draw_near(ctx, s, &d, o);
}

struct polygon_args {
	const struct raster_point *pts;
	const uint32_t *counts;
	uint32_t ncontours;
};

static int polygon_pass(struct raster_ctx *ctx, struct raster_surface *s,
			const struct raster_style *st, const void *arg, bool coverage)
{
	const struct polygon_args *a = arg;

	(void)coverage;
	return polygon_fill(ctx, s, a->pts, a->counts, a->ncontours, st);
}

int raster_fill_polygon(struct raster_ctx *ctx, struct raster_surface *s,
			const struct raster_point *pts, const uint32_t *counts, uint32_t ncontours,
			const struct raster_style *style)
{
	if (!s)
		return -EINVAL;
	if (!s->target)
		return polygon_fill(ctx, s, pts, counts, ncontours, style);

	struct polygon_args a = {pts, counts, ncontours};
	struct bbox b = bbox_empty();
	size_t total = 0;
	struct target_frags f;
	/* rings of more contours are never convex */
	bool frags =
		style && style->method != RASTER_METHOD_TESSELLATE &&
		(style->aa == RASTER_AA_NONE || (style->aa == RASTER_AA_EXACT && ncontours == 1));
	int err = frags ? target_frags_init(&f, ctx, s, style) : 1;

	if (!err)
		err = polygon_fill_frags(ctx, s, pts, counts, ncontours, style, &f);
	if (err <= 0)
		return err;

	for (uint32_t i = 0; i < ncontours && counts; i++)
		total += counts[i];
	bbox_points(&b, pts, total);

	struct target_outline o = {pts, counts, ncontours, 1};

	return through(ctx, s, polygon_pass, &a, style, bbox_rect(s, b, 1), &o);
}

struct rect_args {
	double x, y, w, h;
};

static int rect_pass(struct raster_ctx *ctx, struct raster_surface *s,
		     const struct raster_style *st, const void *arg, bool coverage)
{
	const struct rect_args *a = arg;

	(void)coverage;
	return polygon_fill_rect(ctx, s, a->x, a->y, a->w, a->h, st);
}

int raster_fill_rect(struct raster_ctx *ctx, struct raster_surface *s, double x, double y, double w,
		     double h, const struct raster_style *style)
{
	if (!s)
		return -EINVAL;
	if (!s->target)
		return polygon_fill_rect(ctx, s, x, y, w, h, style);

	struct rect_args a = {x, y, w, h};
	struct bbox b = bbox_empty();

	bbox_add(&b, x, y);
	bbox_add(&b, x + w, y + h);
	return through(ctx, s, rect_pass, &a, style, bbox_rect(s, b, 1), NULL);
}

struct lines_args {
	const struct raster_point *ends;
	size_t count;
};

static int line_pass(struct raster_ctx *ctx, struct raster_surface *s,
		     const struct raster_style *st, const void *arg, bool coverage)
{
	const struct raster_point *ab = arg;

	(void)coverage;
	return line_draw(ctx, s, ab[0], ab[1], st);
}

int raster_draw_line(struct raster_ctx *ctx, struct raster_surface *s, struct raster_point a,
		     struct raster_point b, const struct raster_style *style)
{
	if (!s)
		return -EINVAL;
	if (!s->target)
		return line_draw(ctx, s, a, b, style);

	struct raster_point ab[2] = {a, b};
	struct bbox bb = bbox_empty();
	struct target_frags f;
	bool frags = style && style->line_width <= 1 &&
		     (style->aa == RASTER_AA_NONE || style->aa == RASTER_AA_EXACT);
	int err = frags ? target_frags_init(&f, ctx, s, style) : 1;

	if (!err && !(isfinite(a.x) && isfinite(a.y) && isfinite(b.x) && isfinite(b.y)))
		return -EINVAL;
	if (!err && style->aa == RASTER_AA_NONE) {
		hairline_draw_frags(s, a, b, &f);
		return 0;
	}
	if (!err)
		err = line_draw_aa(ctx, s, a, b, style, &f);
	if (err <= 0)
		return err;

	bbox_points(&bb, ab, 2);

	struct target_outline o = {ab, NULL, 1, line_pad(style)};

	return through(ctx, s, line_pass, ab, style, bbox_rect(s, bb, o.pad), &o);
}

static int lines_pass(struct raster_ctx *ctx, struct raster_surface *s,
		      const struct raster_style *st, const void *arg, bool coverage)
{
	const struct lines_args *a = arg;

	(void)coverage;
	return line_draw_many(ctx, s, a->ends, a->count, st);
}

int raster_draw_lines(struct raster_ctx *ctx, struct raster_surface *s,
		      const struct raster_point *ends, size_t count,
		      const struct raster_style *style)
{
	if (!s)
		return -EINVAL;
	if (!s->target)
		return line_draw_many(ctx, s, ends, count, style);

	struct lines_args a = {ends, count};
	struct bbox b = bbox_empty();

	bbox_points(&b, ends, 2 * count);

	struct target_outline o = {ends, NULL, (uint32_t)count, line_pad(style)};

	return through(ctx, s, lines_pass, &a, style, bbox_rect(s, b, o.pad),
		       count <= UINT32_MAX ? &o : NULL);
}

int raster_draw_lines16(struct raster_ctx *ctx, struct raster_surface *s,
			const struct raster_point16 *ends, size_t count,
			const struct raster_style *style)
{
	const struct raster_point *p;
	int err;

	if (!s)
		return -EINVAL;
	if (!s->target)
		return line_draw_many16(ctx, s, ends, count, style);
	if (count && !ends)
		return -EINVAL;
	p = line_widen16(ctx, ends, count, &err);
	return p ? raster_draw_lines(ctx, s, p, count, style) : err;
}

int raster_fill_polygon16(struct raster_ctx *ctx, struct raster_surface *s,
			  const struct raster_point16 *pts, const uint32_t *counts,
			  uint32_t ncontours, const struct raster_style *style)
{
	const struct raster_point *p;
	int err;

	if (!s)
		return -EINVAL;
	if (!s->target)
		return polygon_fill16(ctx, s, pts, counts, ncontours, style);
	p = polygon_widen16(ctx, pts, counts, ncontours, &err);
	return p ? raster_fill_polygon(ctx, s, p, counts, ncontours, style) : err;
}

struct stroke_args {
	const struct raster_point *pts;
	uint32_t count;
	bool closed;
};

static int stroke_pass(struct raster_ctx *ctx, struct raster_surface *s,
		       const struct raster_style *st, const void *arg, bool coverage)
{
	const struct stroke_args *a = arg;

	(void)coverage;
	return stroke_draw(ctx, s, a->pts, a->count, a->closed, st);
}

int raster_stroke_polyline(struct raster_ctx *ctx, struct raster_surface *s,
			   const struct raster_point *pts, uint32_t count, bool closed,
			   const struct raster_style *style)
{
	if (!s)
		return -EINVAL;
	if (!s->target)
		return stroke_draw(ctx, s, pts, count, closed, style);

	struct stroke_args a = {pts, count, closed};
	struct bbox b = bbox_empty();

	bbox_points(&b, pts, count);

	/* the polyline as one ring: its closing segment, if open, only adds pixels */
	struct target_outline o = {pts, &count, 1, line_pad(style)};

	return through(ctx, s, stroke_pass, &a, style, bbox_rect(s, b, o.pad), &o);
}

struct mesh_args {
	const struct raster_mesh *mesh;
	struct raster_depth *depth;
	const struct raster_depth_test *test;
};

/* The coverage pass draws the mesh's outline alone: no colours, no texture. */
static int mesh_pass(struct raster_ctx *ctx, struct raster_surface *s,
		     const struct raster_style *st, const void *arg, bool coverage)
{
	const struct mesh_args *a = arg;
	struct raster_mesh m = *a->mesh;

	if (coverage) {
		m.attrs &= ~(RASTER_VERTEX_COLOR | RASTER_VERTEX_UV);
		m.sampler = NULL;
	}
	return mesh_draw(ctx, s, &m, st, a->depth, a->test);
}

int raster_draw_mesh(struct raster_ctx *ctx, struct raster_surface *s,
		     const struct raster_mesh *mesh, const struct raster_style *style,
		     struct raster_depth *depth, const struct raster_depth_test *test)
{
	if (!s)
		return -EINVAL;
	if (!s->target)
		return mesh_draw(ctx, s, mesh, style, depth, test);
	if (!mesh || (mesh->nvertices && !mesh->vertices))
		return -EINVAL;

	struct mesh_args a = {mesh, depth, test};
	struct bbox b = bbox_empty();

	for (uint32_t i = 0; i < mesh->nvertices; i++)
		bbox_add(&b, mesh->vertices[i].x, mesh->vertices[i].y);

	struct target_draw d = {
		mesh_pass,
		&a,
		style,
		bbox_rect(s, b, 1),
		(mesh->attrs & RASTER_VERTEX_COLOR) || mesh->sampler,
		depth,
	};

	return target_draw(ctx, s, &d);
}

struct image_args {
	const struct raster_sampler *sampler;
	const struct raster_point *q;
};

/* One opaque white texel, whose image is the coverage of any image on the same quad. */
static const uint32_t white_texel = 0xffffffffu;

/*
 * The coverage pass draws the quad as the image itself does (its mesh's
 * rule, its axis-aligned paths), in the same aa mode, with the white
 * texel: an image's own pixels are not always its quad's fill's (a thin
 * quad's, aliased or on a grid of samples).
 */
static int image_pass(struct raster_ctx *ctx, struct raster_surface *s,
		      const struct raster_style *st, const void *arg, bool coverage)
{
	const struct image_args *a = arg;
	struct raster_texture white = {&white_texel, 1, 1, 1, NULL, true};
	struct raster_sampler sm;

	if (!coverage || !a->sampler)
		return image_draw(ctx, s, a->sampler, a->q, st);
	/* its filter and wraps pick no path; nearest samples the texel cheapest */
	sm = (struct raster_sampler){&white, RASTER_FILTER_NEAREST, RASTER_WRAP_CLAMP,
				     RASTER_WRAP_CLAMP};
	return image_draw(ctx, s, &sm, a->q, st);
}

int raster_draw_image(struct raster_ctx *ctx, struct raster_surface *s,
		      const struct raster_sampler *sampler, const struct raster_point q[4],
		      const struct raster_style *style)
{
	if (!s)
		return -EINVAL;
	if (!s->target)
		return image_draw(ctx, s, sampler, q, style);
	if (!q)
		return -EINVAL;

	struct image_args a = {sampler, q};
	struct bbox b = bbox_empty();

	bbox_points(&b, q, 4);

	struct target_draw d = {image_pass, &a, style, bbox_rect(s, b, 1), true, NULL};
	uint32_t four = 4;
	struct target_outline o = {q, &four, 1, 1};

	return target_draw_near(ctx, s, &d, &o);
}
