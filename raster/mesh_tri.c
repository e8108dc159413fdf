/* SPDX-License-Identifier: MIT */
/*
 * One triangle of a mesh, set up for drawing: clipped to the guard band,
 * snapped to 24.8, its rows, its orientation and its interpolation planes.
 *
 * Watertight clipping: a triangle with a vertex past the guard band (the
 * surface grown by MESH_GUARD px) is clipped to it in double, one side of
 * the band after the other (Sutherland-Hodgman). Where an edge crosses a
 * side, the crossing is computed from the edge's two endpoints taken in a
 * fixed order (the lexicographically smaller first), never from the order
 * the triangle lists them in. Two triangles that share an edge therefore
 * cut it at the same points, bit for bit, side after side, so its visible
 * piece is the same segment in both and snaps to the same 24.8 segment:
 * the top-left rule then gives each centre along it to exactly one of
 * them. The pieces added along the band's sides lie MESH_GUARD px outside
 * the surface, where no pixel is drawn.
 *
 * Interpolation does not use the snapped corners: attributes are defined
 * on the vertices as given, through barycentric planes relative to vertex
 * v[0], computed in double with the determinant free of cancellation.
 */
#include <math.h>

#include "mesh.h"

struct dpt {
	double x, y;
};

static bool in_guard(const struct mesh *m, double x, double y)
{
	return x >= -MESH_GUARD && x <= (double)m->width + MESH_GUARD && y >= -MESH_GUARD &&
	       y <= (double)m->height + MESH_GUARD;
}

bool mesh_tri_inside(const struct mesh *m, const uint32_t v[3])
{
	for (int k = 0; k < 3; k++)
		if (!in_guard(m, m->vx[v[k]].x, m->vx[v[k]].y))
			return false;
	return true;
}

/* a d - b c, without the cancellation of two rounded products (Kahan). */
static double det2(double a, double b, double c, double d)
{
	double w = b * c;
	double e = fma(-b, c, w);
	double f = fma(a, d, -w);

	return f + e;
}

/*
 * The point where segment p q meets the line x = c (axis 0) or y = c
 * (axis 1), p and q on either side of it. The result depends only on the
 * set {p, q}: the pair is put in a fixed order, and the offset is taken
 * from the endpoint nearer the line (the first on a tie). Coordinates past
 * 2^500 are scaled down first so that no difference overflows.
 */
static struct dpt cut(struct dpt p, struct dpt q, int axis, double c)
{
	if (q.x < p.x || (q.x == p.x && q.y < p.y)) {
		struct dpt t = p;

		p = q, q = t;
	}

	double pa = axis ? p.y : p.x, pb = axis ? p.x : p.y;
	double qa = axis ? q.y : q.x, qb = axis ? q.x : q.y;
	double big = fmax(fmax(fabs(pa), fabs(pb)), fmax(fabs(qa), fabs(qb)));
	double k = big > 0x1p500 ? 0x1p-600 : 1.0;
	double b;

	pa *= k, pb *= k, qa *= k, qb *= k;
	if (fabs(c * k - qa) < fabs(c * k - pa))
		b = qb + (c * k - qa) / (pa - qa) * (pb - qb);
	else
		b = pb + (c * k - pa) / (qa - pa) * (qb - pb);
	b = fmin(fmax(b, fmin(pb, qb)), fmax(pb, qb)) / k;
	return axis ? (struct dpt){ b, c } : (struct dpt){ c, b };
}

/* The polygon in[0 .. n) clipped to the side axis >= c (keep_low false) or <= c. */
static uint32_t clip_side(const struct dpt *in, uint32_t n, struct dpt *out, int axis, double c,
			  bool keep_low)
{
	uint32_t k = 0;

	for (uint32_t i = 0; i < n; i++) {
		struct dpt p = in[i], q = in[i + 1 < n ? i + 1 : 0];
		double pa = axis ? p.y : p.x, qa = axis ? q.y : q.x;
		bool pin = keep_low ? pa <= c : pa >= c, qin = keep_low ? qa <= c : qa >= c;

		if (pin)
			out[k++] = p;
		if (pin != qin)
			out[k++] = cut(p, q, axis, c);
	}
	return k;
}

/*
 * v rounded to the nearest integer, ties to even: lrint's result in the
 * default rounding mode (fix_round's, so that corners snap as the polygon
 * fill's do), without a call; for |v| < 2^51.
 */
static int32_t round_even(double v)
{
	return (int32_t)((v + 0x1.8p52) - 0x1.8p52);
}

static struct fix_point snap(struct dpt p)
{
	return (struct fix_point){ round_even(p.x * FIX_ONE), round_even(p.y * FIX_ONE) };
}

/* The triangle clipped to the guard band and snapped into out; its corner count. */
static uint32_t clip_guard(const struct mesh *m, const struct dpt *tri, struct fix_point *out)
{
	struct dpt a[MESH_POLY_MAX + 1], b[MESH_POLY_MAX + 1];
	double x1 = (double)m->width + MESH_GUARD, y1 = (double)m->height + MESH_GUARD;
	uint32_t n = 3, k = 0;

	for (int i = 0; i < 3; i++)
		a[i] = tri[i];
	n = clip_side(a, n, b, 0, -MESH_GUARD, false);
	n = clip_side(b, n, a, 0, x1, true);
	n = clip_side(a, n, b, 1, -MESH_GUARD, false);
	n = clip_side(b, n, a, 1, y1, true);
	for (uint32_t i = 0; i < n; i++) {
		struct fix_point f = snap(a[i]);

		if (k && out[k - 1].x == f.x && out[k - 1].y == f.y)
			continue;
		out[k++] = f;
	}
	while (k > 1 && out[k - 1].x == out[0].x && out[k - 1].y == out[0].y)
		k--;
	return k;
}

/* Twice the signed area of the snapped polygon: positive counter-clockwise on screen (y down). */
static int64_t area2(const struct fix_point *p, uint32_t n)
{
	int64_t s = 0;

	for (uint32_t i = 2; i < n; i++)
		s += (int64_t)(p[i - 1].x - p[0].x) * (p[i].y - p[0].y) -
		     (int64_t)(p[i - 1].y - p[0].y) * (p[i].x - p[0].x);
	return s;
}

static int32_t floor_div256(int64_t v)
{
	return (int32_t)(v >= 0 ? v / FIX_ONE : -((-v + FIX_ONE - 1) / FIX_ONE));
}

/*
 * The barycentric planes of the vertices as given; flat (all weight on
 * v[0]) if degenerate. Returns the determinant, whose sign is the
 * vertices' turn.
 */
static double planes(struct mesh_tri *t, const struct dpt *v)
{
	double e1x = v[1].x - v[0].x, e1y = v[1].y - v[0].y;
	double e2x = v[2].x - v[0].x, e2y = v[2].y - v[0].y;
	double p = e1x * e2y, q = e1y * e2x, d = p - q;

	/* fma is slow without the instruction: only where the products cancel */
	if (!(fabs(d) > 0x1p-20 * (fabs(p) + fabs(q))))
		d = det2(e1x, e1y, e2x, e2y);

	t->bx = v[0].x, t->by = v[0].y;
	t->l1x = e2y / d, t->l1y = -e2x / d;
	t->l2x = -e1y / d, t->l2y = e1x / d;
	if (!(d != 0 && isfinite(t->l1x) && isfinite(t->l1y) && isfinite(t->l2x) &&
	      isfinite(t->l2y)))
		t->l1x = t->l1y = t->l2x = t->l2y = 0;
	return d;
}

void mesh_tri_planes(struct mesh_tri *t, const struct raster_vertex *const v[3])
{
	struct dpt d[3];

	for (int k = 0; k < 3; k++)
		d[k] = (struct dpt){ v[k]->x, v[k]->y };
	planes(t, d);
}

bool mesh_tri_setup(const struct mesh *m, const uint32_t v[3], struct mesh_tri *t,
		    struct fix_point *pool, uint32_t *npool)
{
	struct dpt d[3];
	struct fix_point *p = t->p;
	uint32_t n = 3;

	for (int k = 0; k < 3; k++) {
		t->v[k] = v[k];
		d[k] = (struct dpt){ m->vx[v[k]].x, m->vx[v[k]].y };
	}
	if (mesh_tri_inside(m, v)) {
		for (int k = 0; k < 3; k++)
			p[k] = snap(d[k]);
	} else {
		p = pool + *npool;
		n = clip_guard(m, d, p);
		if (n == 3) {	/* cut to a triangle again: kept inline */
			for (int k = 0; k < 3; k++)
				t->p[k] = p[k];
			p = t->p;
		}
	}
	if (n < 3)
		return false;

	int64_t a = area2(p, n);

	if (!a)
		return false;

	int32_t xmin = p[0].x, xmax = p[0].x, ymin = p[0].y, ymax = p[0].y;

	for (uint32_t i = 1; i < n; i++) {
		xmin = p[i].x < xmin ? p[i].x : xmin;
		xmax = p[i].x > xmax ? p[i].x : xmax;
		ymin = p[i].y < ymin ? p[i].y : ymin;
		ymax = p[i].y > ymax ? p[i].y : ymax;
	}

	int32_t c0 = floor_div256((int64_t)xmin - MESH_EPS);
	int32_t c1 = floor_div256((int64_t)xmax + MESH_EPS) + 1;

	t->row0 = floor_div256((int64_t)ymin - MESH_EPS);
	t->row1 = floor_div256((int64_t)ymax + MESH_EPS) + 1;
	t->row0 = t->row0 > m->box.y0 ? t->row0 : m->box.y0;
	t->row1 = t->row1 < m->box.y1 ? t->row1 : m->box.y1;
	if (t->row0 >= t->row1 || c1 <= m->box.x0 || c0 >= m->box.x1)
		return false;
	t->col0 = c0 > m->box.x0 ? c0 : m->box.x0;
	t->col1 = c1 < m->box.x1 ? c1 : m->box.x1;
	t->npts = (uint8_t)n;
	t->sign = a > 0 ? 1 : -1;
	if (n > 3) {
		t->poly = *npool;
		*npool += n;
	}
	double det = planes(t, d);

	t->flip = det < 0 || (det == 0 && t->sign < 0);
	return true;
}
