/* SPDX-License-Identifier: MIT */
/*
 * Outlines mapped onto the surface: the map from font units (or hinted
 * pixels), their exact box under it, their length (what filling costs) and
 * text_glyph_path (their flattening, flatten.c).
 */
#include <errno.h>
#include <math.h>

#include "engine.h"

struct raster_affine outline_map(double s, const double m[4], double x, double y)
{
	return (struct raster_affine){m[0] * s, -m[1] * s, m[2] * s, -m[3] * s, x, y};
}

static void grow(double box[4], double x, double y)
{
	box[0] = fmin(box[0], x);
	box[1] = fmin(box[1], y);
	box[2] = fmax(box[2], x);
	box[3] = fmax(box[3], y);
}

/* The quadratic a b c (one axis) at its extremum, if it has one inside (0, 1), into [lo, hi]. */
static void quad_extremum(double a, double b, double c, double *lo, double *hi)
{
	double den = a - 2 * b + c, t, u, v;

	if (den == 0)
		return;
	t = (a - b) / den;
	if (!(t > 0 && t < 1))
		return;
	u = 1 - t;
	v = u * u * a + 2 * t * u * b + t * t * c;
	*lo = fmin(*lo, v);
	*hi = fmax(*hi, v);
}

static double cubic_at(double p0, double p1, double p2, double p3, double t)
{
	double u = 1 - t;

	return u * u * u * p0 + 3 * t * u * u * p1 + 3 * t * t * u * p2 + t * t * t * p3;
}

/* The cubic p0 .. p3 (one axis) at the zeros of its derivative inside (0, 1), into [lo, hi]. */
static void cubic_extrema(double p0, double p1, double p2, double p3, double *lo, double *hi)
{
	double d0 = p1 - p0, d1 = p2 - p1, d2 = p3 - p2;
	double a = d0 - 2 * d1 + d2, b = d1 - d0, c = d0, t[2];
	int n = 0;

	if (fabs(a) < 1e-12 * (fabs(d0) + fabs(d1) + fabs(d2))) {
		if (b != 0)
			t[n++] = -c / (2 * b);
	} else {
		double disc = b * b - a * c;

		if (disc >= 0) {
			double r = sqrt(disc);

			t[n++] = (-b + r) / a;
			t[n++] = (-b - r) / a;
		}
	}
	for (int i = 0; i < n; i++) {
		if (t[i] > 0 && t[i] < 1) {
			double v = cubic_at(p0, p1, p2, p3, t[i]);

			*lo = fmin(*lo, v);
			*hi = fmax(*hi, v);
		}
	}
}

static bool inside(const double box[4], struct raster_point p)
{
	return p.x >= box[0] && p.x <= box[2] && p.y >= box[1] && p.y <= box[3];
}

bool outline_box(const struct outline *o, const struct raster_affine *a, double box[4])
{
	const struct raster_path *p = &o->path;
	struct raster_point cur = {0, 0}, q[3];
	uint32_t k = 0;

	box[0] = box[1] = INFINITY;
	box[2] = box[3] = -INFINITY;
	for (uint32_t i = 0; i < p->nops; i++) {
		switch (p->ops[i]) {
		case RASTER_PATH_MOVE:
		case RASTER_PATH_LINE:
			cur = outline_point(a, p->pts[k++]);
			grow(box, cur.x, cur.y);
			break;
		case RASTER_PATH_QUAD:
			q[0] = outline_point(a, p->pts[k]);
			q[1] = outline_point(a, p->pts[k + 1]);
			k += 2;
			grow(box, q[1].x, q[1].y);
			if (!inside(box, q[0])) {
				quad_extremum(cur.x, q[0].x, q[1].x, &box[0], &box[2]);
				quad_extremum(cur.y, q[0].y, q[1].y, &box[1], &box[3]);
			}
			cur = q[1];
			break;
		default:
			q[0] = outline_point(a, p->pts[k]);
			q[1] = outline_point(a, p->pts[k + 1]);
			q[2] = outline_point(a, p->pts[k + 2]);
			k += 3;
			grow(box, q[2].x, q[2].y);
			if (!inside(box, q[0]) || !inside(box, q[1])) {
				cubic_extrema(cur.x, q[0].x, q[1].x, q[2].x, &box[0], &box[2]);
				cubic_extrema(cur.y, q[0].y, q[1].y, q[2].y, &box[1], &box[3]);
			}
			cur = q[2];
			break;
		}
	}
	return box[0] < box[2] && box[1] < box[3];
}

/* The parts raster_path_flatten cuts a curve into: its bound's second difference d over n^2 within tolerance. */
static double parts(double d)
{
	double n = ceil(sqrt(d / RASTER_PATH_TOLERANCE));

	return n < 1 ? 1 : n;
}

void outline_work(const struct outline *o, const struct raster_affine *a, double *segments,
		  double *length)
{
	const struct raster_path *p = &o->path;
	struct raster_point prev = {0, 0}, start = {0, 0}, q[3];
	double segs = 0, len = 0;

	for (uint32_t k = 0, i = 0; i < p->nops; i++) {
		uint32_t n = p->ops[i] == RASTER_PATH_QUAD ? 2 : p->ops[i] == RASTER_PATH_CUBIC ? 3 : 1;

		for (uint32_t j = 0; j < n; j++)
			q[j] = outline_point(a, p->pts[k++]);
		if (p->ops[i] == RASTER_PATH_MOVE) {
			len += hypot(prev.x - start.x, prev.y - start.y);
			start = prev = q[0];
			segs++;
			continue;
		}
		if (p->ops[i] == RASTER_PATH_QUAD)
			segs += parts(hypot(prev.x - 2 * q[0].x + q[1].x, prev.y - 2 * q[0].y + q[1].y) / 8);
		else if (p->ops[i] == RASTER_PATH_CUBIC)
			segs += parts(0.75 * fmax(hypot(prev.x - 2 * q[0].x + q[1].x,
						     prev.y - 2 * q[0].y + q[1].y),
					       hypot(q[0].x - 2 * q[1].x + q[2].x,
						     q[0].y - 2 * q[1].y + q[2].y)));
		else
			segs++;
		for (uint32_t j = 0; j < n; j++) {
			len += hypot(q[j].x - prev.x, q[j].y - prev.y);
			prev = q[j];
		}
	}
	*segments = segs;
	*length = len + hypot(prev.x - start.x, prev.y - start.y);
}

/* o mapped by a, curves and all, into e's scratch (where a hinted o lies already: in place). */
static int mapped(struct text_engine *e, const struct outline *o, const struct raster_affine *a,
		  struct raster_path *path)
{
	int err = engine_scratch(e, 0, o->path.npts);

	if (err)
		return err;
	for (uint32_t i = 0; i < o->path.npts; i++)
		e->pts[i] = outline_point(a, o->path.pts[i]);
	*path = (struct raster_path){o->path.ops, o->path.nops, e->pts, o->path.npts};
	return 0;
}

int text_glyph_path(struct text_engine *e, const struct text_font *f, uint32_t id, double size,
		    const double m[4], enum text_hinting hinting, double x, double y,
		    struct raster_path *path)
{
	struct text_font *font = (struct text_font *)f;
	struct raster_affine a;
	struct outline hinted;
	const struct outline *o;
	struct glyph_poly g;
	const char *why;
	int err;

	if (!e || !f || f->e != e || !m || !path || id >= f->glyph_count ||
	    (unsigned)hinting >= TEXT_HINT_COUNT || !isfinite(x) || !isfinite(y) ||
	    layout_check_size(size, m, &why))
		return -EINVAL;
	if (hinting == TEXT_HINT_LIGHT) {
		err = font_outline_hinted(font, id, size, &hinted);
		if (err)
			return err;
		o = &hinted;
		a = outline_map(1.0, m, x, y);
	} else {
		o = font_outline(font, id, &err);
		if (!o)
			return err;
		a = outline_map(size / f->upem, m, x, y);
	}
	err = outline_flatten(e, o, &a, &g);
	if (err == 1)
		return mapped(e, o, &a, path);
	if (!err)
		err = engine_scratch(e, g.npts, 0);
	if (err)
		return err;
	/* the contours as moves and lines */
	for (uint32_t c = 0, i = 0; c < g.ncontours; i += g.counts[c++])
		for (uint32_t j = 0; j < g.counts[c]; j++)
			e->ops[i + j] = j ? RASTER_PATH_LINE : RASTER_PATH_MOVE;
	*path = (struct raster_path){e->ops, g.npts, g.pts, g.npts};
	return 0;
}
