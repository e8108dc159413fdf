/* SPDX-License-Identifier: MIT */
/*
 * The passes over one strip of a mesh, after the coverage mask (the union
 * of the strip's triangles, filled by the fill of the aa mode) is made:
 *
 *  1. owner: each triangle, in the mesh's order, samples the pixel centres
 *     of the strip with the polygon fill's own edge arithmetic (scan_edge:
 *     exact integers on the 24.8 corners, the top-left rule), so that
 *     triangles sharing an edge give each centre along it to exactly one of
 *     them, as one polygon fill would. A centre passing the depth test
 *     makes the triangle its owner (later ones replace earlier ones, so
 *     with depth writes the nearest wins) and writes its z.
 *  2. touch (antialiased modes only): each triangle visits the pixels its
 *     closed polygon touches. A covered pixel whose centre no triangle
 *     contains takes the touching triangle nearest its centre, tested (not
 *     written) at its point nearest the centre. In adaptive mode with
 *     per-vertex colour, the touching triangles are also kept per pixel
 *     for the colour samples.
 *  3. shade: every pixel once: the owner's colour interpolated at the
 *     centre (or at the point nearest it), textured times the texel
 *     sampled there (mesh_texture.c), times the mask's coverage (255
 *     without antialiasing), SRC_OVER with blend.h's rounding. The
 *     passes' scratch is zeroed again as it is read.
 *
 * Colour and z are interpolated in double relative to a vertex (without
 * W as planes, with W from barycentric weights made perspective-correct:
 * a/w and 1/w are linear on screen) and clamped to the range of the
 * triangle's vertices, so that slivers and far-away vertices stay within
 * what the vertices say. A pixel's values depend on its place alone, not
 * on where a run of pixels starts, so that a clip changes none of them.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "blend.h"
#include "mesh.h"

/*
 * Adaptive colour: a pixel whose colour samples differ by more than this
 * (in 1/255, any channel) is refined. A smooth Gouraud mesh differs by
 * its gradient over about half a pixel, so meshes varying by up to some
 * 10/255 per pixel are never refined.
 */
#define REFINE_THRESHOLD 8.0

static inline int32_t min32(int32_t a, int32_t b)
{
	return a < b ? a : b;
}

static inline int32_t max32(int32_t a, int32_t b)
{
	return a > b ? a : b;
}

/* floor(v) for v within the guard band (no libm call in the loops). */
static inline int32_t floor_px(double v)
{
	return (int32_t)(v + 65536.0) - 65536;
}

/* floor(v) clamped to lo .. hi, for any v (NaN to lo). */
static inline int32_t ref_px(double v, int32_t lo, int32_t hi)
{
	return v > lo ? (v < hi ? floor_px(v) : hi) : lo;
}

/* ---- interpolation ---- */

static void interp_init(const struct mesh *m, const struct mesh_tri *t, struct mesh_interp *ip)
{
	const struct raster_vertex *v[3] = { &m->vx[t->v[0]], &m->vx[t->v[1]], &m->vx[t->v[2]] };
	bool color = m->attrs & RASTER_VERTEX_COLOR, zs = m->attrs & RASTER_VERTEX_Z;

	ip->bx = t->bx, ip->by = t->by;
	ip->l1x = t->l1x, ip->l1y = t->l1y, ip->l2x = t->l2x, ip->l2y = t->l2y;
	for (int k = 0; k < MESH_NCH; k++) {
		double a[3];

		if (k == MESH_CH_Z && !m->depth) {
			ip->base[k] = ip->d1[k] = ip->d2[k] = ip->gx[k] = ip->gy[k] = 0;
			ip->lo[k] = ip->hi[k] = 0;
			continue;
		}
		for (int i = 0; i < 3; i++) {
			uint32_t c = color ? v[i]->color : m->color;

			a[i] = k == MESH_CH_Z ? (zs ? v[i]->z : 0.0) : (double)(c >> (24 - 8 * k) & 0xff);
		}
		ip->base[k] = a[0];
		ip->d1[k] = a[1] - a[0];
		ip->d2[k] = a[2] - a[0];
		ip->gx[k] = ip->l1x * ip->d1[k] + ip->l2x * ip->d2[k];
		ip->gy[k] = ip->l1y * ip->d1[k] + ip->l2y * ip->d2[k];
		ip->lo[k] = a[0] < a[1] ? a[0] : a[1];
		ip->lo[k] = a[2] < ip->lo[k] ? a[2] : ip->lo[k];
		ip->hi[k] = a[0] > a[1] ? a[0] : a[1];
		ip->hi[k] = a[2] > ip->hi[k] ? a[2] : ip->hi[k];
	}
	ip->persp = m->attrs & RASTER_VERTEX_W;
	if (ip->persp) {
		ip->q0 = 1 / v[0]->w;
		ip->q1 = 1 / v[1]->w;
		ip->q2 = 1 / v[2]->w;
	}
}

/* The screen-space weights of v[1] and v[2] at (x, y). */
static inline void interp_raw(const struct mesh_interp *ip, double x, double y, double *l1,
			      double *l2)
{
	double dx = x - ip->bx, dy = y - ip->by;

	*l1 = ip->l1x * dx + ip->l1y * dy;
	*l2 = ip->l2x * dx + ip->l2y * dy;
}

/* Screen-space weights made perspective-correct. */
static inline void interp_weights(const struct mesh_interp *ip, double *l1, double *l2)
{
	double a = (1 - *l1 - *l2) * ip->q0, b = *l1 * ip->q1, c = *l2 * ip->q2, s = a + b + c;

	if (s > 0 && s < INFINITY) {
		*l1 = b / s;
		*l2 = c / s;
	}
}

/* v clamped to channel k's range; NaN to its bottom. */
static inline double clamp_ch(const struct mesh_interp *ip, int k, double v)
{
	v = v > ip->lo[k] ? v : ip->lo[k];
	return v < ip->hi[k] ? v : ip->hi[k];
}

/* Channel k at (x, y). */
static inline double interp_at(const struct mesh_interp *ip, int k, double x, double y)
{
	if (!ip->persp)
		return clamp_ch(ip, k, ip->base[k] + ip->gx[k] * (x - ip->bx) + ip->gy[k] * (y - ip->by));

	double l1, l2;

	interp_raw(ip, x, y, &l1, &l2);
	interp_weights(ip, &l1, &l2);
	return clamp_ch(ip, k, ip->base[k] + l1 * ip->d1[k] + l2 * ip->d2[k]);
}

static inline float interp_z(const struct mesh_interp *ip, double x, double y)
{
	return (float)interp_at(ip, MESH_CH_Z, x, y);
}

/* The straight colour at (x, y): A, R, G, B in 0 .. 255. */
static void interp_color(const struct mesh_interp *ip, double x, double y, double c[4])
{
	if (!ip->persp) {
		double dx = x - ip->bx, dy = y - ip->by;

		for (int k = 0; k < 4; k++)
			c[k] = clamp_ch(ip, k, ip->base[k] + ip->gx[k] * dx + ip->gy[k] * dy);
		return;
	}

	double l1, l2;

	interp_raw(ip, x, y, &l1, &l2);
	interp_weights(ip, &l1, &l2);
	for (int k = 0; k < 4; k++)
		c[k] = clamp_ch(ip, k, ip->base[k] + l1 * ip->d1[k] + l2 * ip->d2[k]);
}

/*
 * A straight colour premultiplied and rounded: c a / 255 per channel to
 * nearest, which for whole channels is exactly blend_premultiply (c a /
 * 255 is never within 1/510 of a half, far more than the rounding of the
 * product by 1/255 moves it).
 */
static inline uint32_t premul(const double c[4])
{
	double a = c[0], k = a * (1.0 / 255);

	return (uint32_t)(a + 0.5) << 24 | (uint32_t)(c[1] * k + 0.5) << 16 |
	       (uint32_t)(c[2] * k + 0.5) << 8 | (uint32_t)(c[3] * k + 0.5);
}

void mesh_strip_setup(const struct mesh *m, struct strip *st)
{
	bool color = m->attrs & RASTER_VERTEX_COLOR, planes = color || m->depth || m->tex;
	bool runs = (color || m->tex) && !(m->attrs & RASTER_VERTEX_W);

	for (uint32_t k = 0; k < st->nact; k++) {
		struct mesh_stri *s = &st->tri[k];

		/* the active triangles lie anywhere in the mesh: their records and vertices are fetched ahead */
		if (k + 16 < st->nact)
			__builtin_prefetch(&m->tri[st->act[k + 16]]);
		if (planes && k + 8 < st->nact) {
			const struct mesh_tri *ahead = &m->tri[st->act[k + 8]];

			for (int i = 0; i < 3; i++)
				__builtin_prefetch(&m->vx[ahead->v[i]]);
		}
		s->t = &m->tri[st->act[k]];
		s->p = mesh_tri_pts(m, s->t);
		s->np = s->t->npts;
		s->sign = s->t->sign;
		s->persp = m->attrs & RASTER_VERTEX_W;
		s->tt = NULL;
		if (m->tex) {
			const struct raster_vertex *v[3] = { &m->vx[s->t->v[0]], &m->vx[s->t->v[1]],
							     &m->vx[s->t->v[2]] };

			mesh_tex_setup(m->tex, s->t, v, s->persp, &st->ttri[k]);
			s->tt = &st->ttri[k];
		}
		if (!planes)
			continue;

		const struct mesh_interp *ip = &s->ip;

		interp_init(m, s->t, &s->ip);
		/* a pixel near the first vertex, in the surface: the same whatever the clip */
		s->xr = ref_px(ip->bx, 0, m->width);
		s->yr = ref_px(ip->by, 0, m->height);
		if (!runs)
			continue;

		double dx = s->xr + 0.5 - ip->bx, dy = s->yr + 0.5 - ip->by;

		/* lanes B, G, R, A: the bytes of a pixel in memory order */
		for (int i = 0; i < 4; i++) {
			int ch = 3 - i;

			s->fc[i] = (float)(ip->base[ch] + ip->gx[ch] * dx + ip->gy[ch] * dy);
			s->fgx[i] = (float)ip->gx[ch];
			s->fgy[i] = (float)ip->gy[ch];
			s->flo[i] = (float)ip->lo[ch];
			s->fhi[i] = (float)ip->hi[ch];
		}
	}
}

/* ---- geometry ---- */

struct dpt {
	double x, y;
};

/* The snapped polygon in pixels. */
static uint32_t poly_of(const struct mesh_stri *s, struct dpt *q)
{
	for (uint32_t i = 0; i < s->np; i++)
		q[i] = (struct dpt){ s->p[i].x / (double)FIX_ONE, s->p[i].y / (double)FIX_ONE };
	return s->np;
}

/*
 * The point of polygon q (orientation sign) nearest (cx, cy), into *n;
 * returns the squared distance (0 inside).
 */
static double nearest(const struct dpt *q, uint32_t np, int sign, double cx, double cy,
		      struct dpt *n)
{
	double best = INFINITY;
	bool inside = true;

	*n = (struct dpt){ cx, cy };
	for (uint32_t i = 0; i < np; i++) {
		struct dpt a = q[i], b = q[i + 1 < np ? i + 1 : 0];
		double ex = b.x - a.x, ey = b.y - a.y, len = ex * ex + ey * ey;
		double t = len > 0 ? ((cx - a.x) * ex + (cy - a.y) * ey) / len : 0;

		if ((ex * (cy - a.y) - ey * (cx - a.x)) * sign < 0)
			inside = false;
		t = t < 0 ? 0 : t > 1 ? 1 : t;

		double px = a.x + t * ex, py = a.y + t * ey;
		double d = (cx - px) * (cx - px) + (cy - py) * (cy - py);

		if (d < best) {
			best = d;
			*n = (struct dpt){ px, py };
		}
	}
	if (inside) {
		*n = (struct dpt){ cx, cy };
		return 0;
	}
	return best;
}

/* Whether (x, y) lies in the closed polygon q. */
static bool contains(const struct dpt *q, uint32_t np, int sign, double x, double y)
{
	for (uint32_t i = 0; i < np; i++) {
		struct dpt a = q[i], b = q[i + 1 < np ? i + 1 : 0];

		if (((b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x)) * sign < 0)
			return false;
	}
	return true;
}

/* ---- pass 1: owners at pixel centres ---- */

/* scan_edge_init's edge started at sample row from at the earliest (scan_edge_skip, exact). */
static bool edge_from(struct scan_edge *e, struct fix_point a, struct fix_point b, int32_t from)
{
	if (!scan_edge_init(e, a, b))
		return false;
	if (e->row < from) {
		if (from >= e->row_end)
			return false;
		scan_edge_skip(e, from - e->row);
		e->row = from;
	}
	return true;
}

/* A triangle's edges walked down the rows of a strip, for its spans of centres. */
struct walk {
	struct scan_edge e[MESH_POLY_MAX];
	uint32_t ne;
	int32_t first, end;	/* rows with spans: first .. end - 1 */
};

static bool walk_start(struct walk *w, const struct mesh_stri *s, int32_t r0, int32_t r1)
{
	w->ne = 0;
	w->first = r1;
	w->end = r1;
	for (uint32_t i = 0; i < s->np; i++) {
		struct scan_edge *e = &w->e[w->ne];

		if (edge_from(e, s->p[i], s->p[i + 1 < s->np ? i + 1 : 0], r0) && e->row < r1) {
			w->first = e->row < w->first ? e->row : w->first;
			w->ne++;
		}
	}
	return w->ne;
}

/*
 * The spans of centres of row y inside the polygon (nonzero winding, the
 * top-left rule), into x0[], x1[]; returns how many. Then steps the edges.
 */
static uint32_t walk_row(struct walk *w, int32_t y, int32_t *x0, int32_t *x1)
{
	int32_t xs[MESH_POLY_MAX], ds[MESH_POLY_MAX];
	uint32_t c = 0, n = 0;

	for (uint32_t i = 0; i < w->ne; i++) {
		const struct scan_edge *e = &w->e[i];

		if (e->row > y || y >= e->row_end)
			continue;

		uint32_t j = c++;

		for (; j > 0 && xs[j - 1] > e->x; j--)
			xs[j] = xs[j - 1], ds[j] = ds[j - 1];
		xs[j] = e->x, ds[j] = e->dir;
	}
	if (c == 2 && ds[0] + ds[1] == 0) {
		x0[0] = xs[0], x1[0] = xs[1];
		n = xs[0] < xs[1];
	} else {
		for (uint32_t i = 0, start = 0; i < c; i++) {
			int32_t was = 0, wnd = 0;

			for (uint32_t j = 0; j < i; j++)
				was += ds[j];
			wnd = was + ds[i];
			if (!was && wnd)
				start = i;
			else if (was && !wnd && xs[start] < xs[i])
				x0[n] = xs[start], x1[n++] = xs[i];
		}
	}
	for (uint32_t i = 0; i < w->ne; i++)
		if (w->e[i].row <= y && w->e[i].row_end > y + 1)
			scan_edge_step(&w->e[i]);
	return n;
}

static inline void widen(struct strip *st, int32_t y, int32_t x0, int32_t x1)
{
	int32_t i = y - st->y0;

	st->lo[i] = x0 < st->lo[i] ? x0 : st->lo[i];
	st->hi[i] = x1 > st->hi[i] ? x1 : st->hi[i];
}

/* own_span with the depth test. */
static void own_span_depth(const struct mesh *m, struct strip *st, uint32_t id,
			   const struct mesh_stri *s, int32_t y, int32_t x0, int32_t x1)
{
	const struct mesh_interp *ip = &s->ip;
	uint32_t *own = st->own + (size_t)(y - st->y0) * (size_t)st->w;
	int32_t bx0 = m->box.x0;
	float *dz = m->depth->z + (size_t)y * (size_t)m->depth->stride;
	bool zs = m->attrs & RASTER_VERTEX_Z, plane = zs && !ip->persp;
	double gz = ip->gx[MESH_CH_Z], zlo = ip->lo[MESH_CH_Z], zhi = ip->hi[MESH_CH_Z];
	double zr = ip->base[MESH_CH_Z] + gz * (s->xr + 0.5 - ip->bx) +
		    ip->gy[MESH_CH_Z] * (y + 0.5 - ip->by);

	/* each pixel's z from its place alone (as shade_run's colours), in double */
	for (int32_t x = x0; x < x1; x++) {
		float zf = 0;
		uint32_t *o = &own[x - bx0];

		if (plane) {
			double z = zr + gz * (x - s->xr);

			z = z > zlo ? z : zlo;
			zf = (float)(z < zhi ? z : zhi);
		} else if (zs) {
			zf = interp_z(ip, x + 0.5, y + 0.5);
		}

		if (depth_pass(m->func, zf, dz[x])) {
			*o = id;
			if (m->write)
				dz[x] = zf;
		} else if (!*o) {
			*o = MESH_HIDDEN;
		}
	}
}

/* The centres x0 .. x1 - 1 of row y inside triangle id (position + 1): depth test and owner. */
static inline void own_span(const struct mesh *m, struct strip *st, uint32_t id,
			    const struct mesh_stri *s, int32_t y, int32_t x0, int32_t x1)
{
	widen(st, y, x0, x1);
	if (m->depth) {
		own_span_depth(m, st, id, s, y, x0, x1);
		return;
	}

	blend_fill(st->own + (size_t)(y - st->y0) * (size_t)st->w + (x0 - m->box.x0),
		   (size_t)(x1 - x0), id);
}

/*
 * A triangle's rows r0 .. r1 - 1: the same spans as the walk, with the
 * corners sorted by y once. The edge from the top corner to the bottom one
 * crosses every row with centres; the other side is the upper short edge
 * above the middle corner's first row and the lower one from there.
 */
static void owner_tri(const struct mesh *m, struct strip *st, uint32_t id,
		      const struct mesh_stri *s, int32_t r0, int32_t r1)
{
	struct fix_point a = s->p[0], b = s->p[1], c = s->p[2], t;
	struct scan_edge lng, up, low;

	if (b.y < a.y)
		t = a, a = b, b = t;
	if (c.y < b.y)
		t = b, b = c, c = t;
	if (b.y < a.y)
		t = a, a = b, b = t;
	if (!edge_from(&lng, a, c, r0))
		return;

	bool has_up = edge_from(&up, a, b, r0), has_low = edge_from(&low, b, c, r0);
	int32_t end = min32(lng.row_end, r1);

	for (int32_t y = lng.row; y < end; y++) {
		const struct scan_edge *e = has_up && y < up.row_end ? &up : &low;
		int32_t x0 = max32(min32(lng.x, e->x), m->box.x0);
		int32_t x1 = min32(max32(lng.x, e->x), m->box.x1);

		if (x0 < x1)
			own_span(m, st, id, s, y, x0, x1);
		scan_edge_step(&lng);
		if (has_up && y < up.row_end)
			scan_edge_step(&up);
		else if (has_low && y >= low.row)
			scan_edge_step(&low);
	}
}

/*
 * Starts loading the depth rows of the strip that its triangles reach:
 * the triangles visit them in no order, a cache miss each time otherwise.
 */
static void prefetch_depth(const struct mesh *m, const struct strip *st)
{
	int32_t x0 = m->box.x1, x1 = m->box.x0;

	for (uint32_t k = 0; k < st->nact; k++) {
		const struct mesh_stri *s = &st->tri[k];

		for (uint32_t i = 0; i < s->np; i++) {
			x0 = min32(x0, s->p[i].x >> FIX_SHIFT);
			x1 = max32(x1, (s->p[i].x >> FIX_SHIFT) + 1);
		}
	}
	x0 = max32(x0, m->box.x0);
	x1 = min32(x1, m->box.x1);
	for (int32_t y = st->y0; y < st->y1; y++) {
		const float *dz = m->depth->z + (size_t)y * (size_t)m->depth->stride;

		for (int32_t x = x0; x < x1; x += 16)
			__builtin_prefetch(dz + x, 1);
	}
}

void mesh_owner_pass(const struct mesh *m, struct strip *st)
{
	if (m->depth)
		prefetch_depth(m, st);
	for (uint32_t k = 0; k < st->nact; k++) {
		const struct mesh_stri *s = &st->tri[k];
		int32_t r0 = max32(st->y0, s->t->row0), r1 = min32(st->y1, s->t->row1);
		struct walk w;

		if (s->np == 3) {
			owner_tri(m, st, k + 1, s, r0, r1);
			continue;
		}
		if (!walk_start(&w, s, r0, r1))
			continue;
		for (int32_t y = w.first; y < w.end; y++) {
			int32_t x0[MESH_POLY_MAX], x1[MESH_POLY_MAX];
			uint32_t n = walk_row(&w, y, x0, x1);

			for (uint32_t i = 0; i < n; i++) {
				int32_t a = max32(x0[i], m->box.x0), b = min32(x1[i], m->box.x1);

				if (a < b)
					own_span(m, st, k + 1, s, y, a, b);
			}
		}
	}
}

/* ---- pass 2: touching triangles at the antialiased border ---- */

/* Adds id to a pixel's candidates, dropping the earliest when full. */
static void cand_add(uint32_t *c, uint32_t id)
{
	int k = 0;

	for (; k < MESH_CAND && c[k]; k++)
		if (c[k] == id)
			return;
	if (k == MESH_CAND) {
		memmove(c, c + 1, (MESH_CAND - 1) * sizeof(*c));
		k = MESH_CAND - 1;
	}
	c[k] = id;
}

/*
 * Whether a touching triangle's colour is seen beside the owner's, for the
 * adaptive colour samples: where it is not behind the owner, at its point
 * n nearest the centre (z within float precision of the owner's there
 * counts as the same surface: a shared edge).
 */
static bool seen_beside(const struct mesh *m, const struct strip *st, float zu, uint32_t owner,
			struct dpt n)
{
	float zt = interp_z(&st->tri[owner - 1].ip, n.x, n.y);

	return depth_pass(m->func, zu, zt) || fabsf(zu - zt) <= 0x1p-20f * fmaxf(fabsf(zu), fabsf(zt));
}

/* A polygon's edges, top to bottom, for its x extent within bands of rows. */
struct extent {
	double y0[MESH_POLY_MAX], y1[MESH_POLY_MAX], x0[MESH_POLY_MAX], x1[MESH_POLY_MAX];
	double slope[MESH_POLY_MAX];
	uint32_t n;
};

static void extent_init(struct extent *ex, const struct dpt *q, uint32_t np)
{
	ex->n = np;
	for (uint32_t i = 0; i < np; i++) {
		struct dpt a = q[i], b = q[i + 1 < np ? i + 1 : 0];

		if (a.y > b.y) {
			struct dpt t = a;

			a = b, b = t;
		}
		ex->y0[i] = a.y, ex->x0[i] = a.x, ex->y1[i] = b.y, ex->x1[i] = b.x;
		ex->slope[i] = b.y > a.y ? (b.x - a.x) / (b.y - a.y) : 0;
	}
}

/*
 * The centres of row y (at height y + 1/2) that lie inside the polygon by
 * more than 1/1024 px, as pixels *x0 .. *x1 - 1 (perhaps none): the
 * snapped polygon's own rule gives them to it, so no triangle falls back
 * there. For a convex polygon, between its leftmost and rightmost
 * crossing of the height.
 */
static void extent_inner(const struct extent *ex, double yc, int32_t *x0, int32_t *x1)
{
	double l = INFINITY, h = -INFINITY;
	uint32_t c = 0;

	for (uint32_t i = 0; i < ex->n; i++) {
		if (!(ex->y0[i] < yc && yc < ex->y1[i]))
			continue;

		double x = ex->x0[i] + (yc - ex->y0[i]) * ex->slope[i];

		l = x < l ? x : l;
		h = x > h ? x : h;
		c++;
	}
	*x0 = *x1 = 0;
	if (c == 2 && h - l > 2.0 / 1024) {	/* a polygon crossed twice there: convex */
		*x0 = floor_px(l + 1.0 / 1024 - 0.5) + 1;
		*x1 = floor_px(h - 1.0 / 1024 - 0.5) + 1;
	}
}

/* The x extent of the polygon between heights ylo and yhi; false when it has none there. */
static bool extent_band(const struct extent *ex, double ylo, double yhi, double *lo, double *hi)
{
	double l = INFINITY, h = -INFINITY;

	for (uint32_t i = 0; i < ex->n; i++) {
		if (ex->y1[i] < ylo || ex->y0[i] > yhi)
			continue;

		double xa, xb;

		if (ex->y1[i] == ex->y0[i]) {
			xa = ex->x0[i], xb = ex->x1[i];
		} else {
			double ya = ex->y0[i] > ylo ? ex->y0[i] : ylo, yb = ex->y1[i] < yhi ? ex->y1[i] : yhi;

			xa = ex->x0[i] + (ya - ex->y0[i]) * ex->slope[i];
			xb = ex->x0[i] + (yb - ex->y0[i]) * ex->slope[i];
		}
		l = xa < l ? xa : l;
		l = xb < l ? xb : l;
		h = xa > h ? xa : h;
		h = xb > h ? xb : h;
	}
	*lo = l, *hi = h;
	return l <= h;
}

void mesh_touch_pass(const struct mesh *m, struct strip *st)
{
	const double eps = MESH_EPS / (double)FIX_ONE;
	bool zs = m->depth && (m->attrs & RASTER_VERTEX_Z);

	for (uint32_t k = 0; k < st->nact; k++) {
		const struct mesh_stri *s = &st->tri[k];
		int32_t r0 = max32(st->y0, s->t->row0), r1 = min32(st->y1, s->t->row1);
		uint32_t id = k + 1;

		/* without colour samples, only a triangle on the outline reaches a pixel to fall back on */
		if (!m->refine && !st->border[k])
			continue;
		struct dpt q[MESH_POLY_MAX];
		uint32_t np = poly_of(s, q);
		struct extent ex;

		extent_init(&ex, q, np);
		for (int32_t y = r0; y < r1; y++) {
			double lo, hi;

			if (!extent_band(&ex, y - eps, y + 1 + eps, &lo, &hi))
				continue;

			int32_t x0 = max32(floor_px(lo - eps), m->box.x0);
			int32_t x1 = min32(floor_px(hi + eps) + 1, m->box.x1);

			if (x0 >= x1)
				continue;
			widen(st, y, x0, x1);

			size_t row = (size_t)(y - st->y0) * (size_t)st->w;
			uint32_t *own = st->own + row;
			const uint32_t *mask = st->mask + (size_t)(y - st->y0) * (size_t)st->mstride;
			float *dz = m->depth ? m->depth->z + (size_t)y * (size_t)m->depth->stride : NULL;
			int32_t in0 = 0, in1 = 0;

			/* without colour samples, pixels whose centre it surely contains are not its business */
			if (!m->refine)
				extent_inner(&ex, y + 0.5, &in0, &in1);
			for (int32_t x = x0; x < x1; x++) {
				size_t i = (size_t)(x - m->box.x0);

				if (x >= in0 && x < in1) {
					x = in1 - 1;
					continue;
				}
				uint32_t o = own[i];
				bool fb = !o || (o != MESH_HIDDEN && (o & MESH_FALLBACK));

				if (o == id || o == MESH_HIDDEN || !(mask[x] >> 24) || (!fb && !m->refine))
					continue;

				struct dpt n;
				double d = nearest(q, np, s->sign, x + 0.5, y + 0.5, &n);

				if (m->depth) {
					float z = zs ? interp_z(&s->ip, n.x, n.y) : 0.0f;

					if (fb ? !depth_pass(m->func, z, dz[x]) : !seen_beside(m, st, z, o, n))
						continue;
				}
				if (fb && (!o || d <= st->best[row + i])) {
					own[i] = MESH_FALLBACK | id;
					st->best[row + i] = (float)d;
				}
				if (m->refine)
					cand_add(st->cand + (row + i) * MESH_CAND, id);
			}
		}
	}
}

/* ---- pass 3: one blend per pixel ---- */

/* A triangle taking part in a pixel's adaptive colour samples. */
struct sampler {
	uint32_t id;
	struct dpt q[MESH_POLY_MAX];
	uint32_t np;
	int sign;
	const struct mesh_interp *ip;
};

static void note(double lo[4], double hi[4], const double c[4])
{
	for (int k = 0; k < 4; k++) {
		lo[k] = c[k] < lo[k] ? c[k] : lo[k];
		hi[k] = c[k] > hi[k] ? c[k] : hi[k];
	}
}

/* The last of the n samplers (in the mesh's order) containing (x, y), or -1. */
static int which(const struct sampler *sp, int n, double x, double y)
{
	for (int k = n - 1; k >= 0; k--)
		if (contains(sp[k].q, sp[k].np, sp[k].sign, x, y))
			return k;
	return -1;
}

/*
 * Whether convex polygons a and b share no inside point: some edge of one
 * has all of the other on its outer side or on it. Exact: the corners are
 * 24.8 values, whose products of differences doubles hold exactly.
 */
static bool apart(const struct sampler *a, const struct sampler *b)
{
	for (int pass = 0; pass < 2; pass++) {
		const struct sampler *p = pass ? b : a, *o = pass ? a : b;

		for (uint32_t i = 0; i < p->np; i++) {
			struct dpt u = p->q[i], v = p->q[i + 1 < p->np ? i + 1 : 0];
			bool all_out = true;

			for (uint32_t j = 0; j < o->np && all_out; j++)
				all_out = ((v.x - u.x) * (o->q[j].y - u.y) - (v.y - u.y) * (o->q[j].x - u.x)) *
						  p->sign <= 0;
			if (all_out)
				return true;
		}
	}
	return false;
}

/* The area of convex polygon q inside pixel (x, y), and its centroid there. */
static double area_in(const struct dpt *q, uint32_t np, int32_t x, int32_t y, struct dpt *c)
{
	struct dpt a[MESH_POLY_MAX + 4], b[MESH_POLY_MAX + 4];
	uint32_t n = np;

	for (uint32_t i = 0; i < np; i++)
		a[i] = (struct dpt){ q[i].x - x, q[i].y - y };
	for (int side = 0; side < 4; side++) {
		bool ax = !(side & 1), low = side < 2;
		uint32_t k = 0;

		for (uint32_t i = 0; i < n; i++) {
			struct dpt p = a[i], r = a[i + 1 < n ? i + 1 : 0];
			double pv = ax ? p.x : p.y, rv = ax ? r.x : r.y, lim = low ? 0 : 1;
			bool pin = low ? pv >= lim : pv <= lim, rin = low ? rv >= lim : rv <= lim;

			if (pin)
				b[k++] = p;
			if (pin != rin) {
				double t = (lim - pv) / (rv - pv);

				b[k] = (struct dpt){ p.x + t * (r.x - p.x), p.y + t * (r.y - p.y) };
				if (ax)
					b[k].x = lim;
				else
					b[k].y = lim;
				k++;
			}
		}
		n = k;
		memcpy(a, b, n * sizeof(*a));
	}

	double s = 0, cx = 0, cy = 0;

	for (uint32_t i = 0; i < n; i++) {
		struct dpt p = a[i], r = a[i + 1 < n ? i + 1 : 0];
		double w = p.x * r.y - r.x * p.y;

		s += w;
		cx += (p.x + r.x) * w;
		cy += (p.y + r.y) * w;
	}
	if (s == 0)
		return 0;
	*c = (struct dpt){ x + cx / (3 * s), y + cy / (3 * s) };
	return fabs(s) / 2;
}

/*
 * Adaptive colour of pixel (x, y) owned by position own (its colour own_c
 * at the centre, or at the point nearest it), beside the touching
 * triangles cand: the colour samples are the 2 x 2 grid's, each from the
 * last triangle containing it, and each triangle's colour at its point
 * nearest the centre (which sees an edge cutting a corner between the
 * four). When they agree within REFINE_THRESHOLD, the owner's colour
 * stands. Otherwise the colour is the mean over the pixel's covered part:
 * exact (each triangle's area in the pixel times its colour at the
 * centroid of that area) when the triangles do not overlap, else the mean
 * of an 8 x 8 grid's samples, each from the last triangle containing it.
 * Means are of premultiplied colours.
 */
static uint32_t refine(const struct strip *st, uint32_t own, const uint32_t *cand, int32_t x,
		       int32_t y, const double own_c[4], uint32_t own_premul)
{
	struct sampler sp[MESH_CAND + 1];
	uint32_t ids[MESH_CAND + 1];
	int n = 0, at;
	double lo[4], hi[4], c[4];
	double cx = x + 0.5, cy = y + 0.5;

	/* the candidates are in the mesh's order; the owner goes in among them */
	for (int k = 0; k < MESH_CAND && cand[k]; k++)
		if (cand[k] != own)
			ids[n++] = cand[k];
	if (!n)
		return own_premul;
	for (at = n++; at > 0 && ids[at - 1] > own; at--)
		ids[at] = ids[at - 1];
	ids[at] = own;
	for (int k = 0; k < n; k++) {
		const struct mesh_stri *s = &st->tri[ids[k] - 1];

		sp[k].id = ids[k];
		sp[k].np = poly_of(s, sp[k].q);
		sp[k].sign = s->sign;
		sp[k].ip = &s->ip;
	}
	for (int k = 0; k < 4; k++)
		lo[k] = hi[k] = own_c[k];
	for (int k = 0; k < n; k++) {
		struct dpt p;

		if (sp[k].id == own)
			continue;
		nearest(sp[k].q, sp[k].np, sp[k].sign, cx, cy, &p);
		interp_color(sp[k].ip, p.x, p.y, c);
		note(lo, hi, c);
	}
	for (int j = 0; j < 2; j++) {
		for (int i = 0; i < 2; i++) {
			double sx = x + 0.25 + 0.5 * i, sy = y + 0.25 + 0.5 * j;
			int k = which(sp, n, sx, sy);

			if (k >= 0) {
				interp_color(sp[k].ip, sx, sy, c);
				note(lo, hi, c);
			}
		}
	}

	double spread = 0;

	for (int k = 0; k < 4; k++)
		spread = hi[k] - lo[k] > spread ? hi[k] - lo[k] : spread;
	if (spread <= REFINE_THRESHOLD)
		return own_premul;

	double acc[4] = { 0, 0, 0, 0 }, total = 0;
	bool disjoint = true;

	for (int a = 0; a < n && disjoint; a++)
		for (int b = a + 1; b < n && disjoint; b++)
			disjoint = apart(&sp[a], &sp[b]);
	for (int k = 0; disjoint && k < n; k++) {
		struct dpt ctr;
		double area = area_in(sp[k].q, sp[k].np, x, y, &ctr);

		if (area <= 0)
			continue;
		interp_color(sp[k].ip, ctr.x, ctr.y, c);
		acc[0] += area * c[0];
		for (int ch = 1; ch < 4; ch++)
			acc[ch] += area * c[ch] * c[0] / 255;
		total += area;
	}
	for (int j = 0; !disjoint && j < 8; j++) {
		for (int i = 0; i < 8; i++) {
			double sx = x + (i + 0.5) / 8, sy = y + (j + 0.5) / 8;
			int k = which(sp, n, sx, sy);

			if (k < 0)
				continue;
			interp_color(sp[k].ip, sx, sy, c);
			acc[0] += c[0];
			for (int ch = 1; ch < 4; ch++)
				acc[ch] += c[ch] * c[0] / 255;
			total += 1;
		}
	}
	if (total <= 0)
		return own_premul;

	uint32_t out = 0;

	for (int ch = 0; ch < 4; ch++)
		out |= (uint32_t)(acc[ch] / total + 0.5) << (24 - 8 * ch);
	return out;
}

/* The owner's straight colour at the centre of pixel (x, y). */
static void centre_color(const struct mesh_interp *ip, int32_t x, int32_t y, double c[4])
{
	interp_color(ip, x + 0.5, y + 0.5, c);
}

typedef mesh_vf4 vf4;
typedef int32_t vi4 __attribute__((vector_size(16)));

static inline vf4 vf4_max(vf4 a, vf4 b)
{
	vi4 m = a > b;

	return (vf4)(((vi4)a & m) | ((vi4)b & ~m));
}

static inline vf4 vf4_min(vf4 a, vf4 b)
{
	vi4 m = a < b;

	return (vf4)(((vi4)a & m) | ((vi4)b & ~m));
}

typedef uint8_t vu8x4 __attribute__((vector_size(4)));

/*
 * premul of four channels (lanes B, G, R, A) in single precision, which is
 * exact for whole channels (a product within 2^-20 of c a / 255 rounds the
 * same) and off by far less than the rounding otherwise.
 */
static inline uint32_t premul4(vf4 v)
{
	float a = v[3] * (1.0f / 255);
	vf4 k = { a, a, a, 1.0f };
	vi4 q = __builtin_convertvector(v * k + 0.5f, vi4);
	uint32_t out;

#ifdef __SSE2__
	/* the generic conversion to bytes is lane by lane without SSSE3: two packs instead */
	__m128i w = _mm_packs_epi32((__m128i)q, (__m128i)q);

	out = (uint32_t)_mm_cvtsi128_si32(_mm_packus_epi16(w, w));
#else
	vu8x4 b = __builtin_convertvector(q, vu8x4);

	memcpy(&out, &b, sizeof(out));
#endif
	return out;
}

/* Texels sampled per part of a textured run, on the stack. */
#define TEX_RUN 64

/*
 * shade_run of a textured triangle: each pixel's colour, exactly as
 * shade_run has it, times the pixel's texel (mesh_texture.c), blended a
 * part at a time. A colour that does not vary (lo == hi in every channel,
 * as for a mesh without per-vertex colour) is that of every pixel, and
 * white (an image's) leaves the texels as they are.
 */
static void shade_run_tex(const struct mesh_stri *s, uint32_t *dst, const uint32_t *mask,
			  int32_t x0, int32_t x1, int32_t y, enum raster_blend op)
{
	vf4 c = s->persp ? (vf4){ 0 } : s->fc + s->fgy * (float)(y - s->yr);
	vf4 g = s->fgx, lo = s->flo, hi = s->fhi;
	uint32_t tx[TEX_RUN], col = premul(s->ip.lo);
	int32_t xr = s->xr;
	bool fixed = true;

	for (int k = 0; k < 4; k++)
		fixed = fixed && s->ip.lo[k] == s->ip.hi[k];
	for (int32_t a = x0; a < x1; a += TEX_RUN) {
		int32_t b = min32(a + TEX_RUN, x1);

		mesh_tex_row(s->tt, a, b, y, tx);
		for (int32_t x = a; x < b && !(fixed && col == 0xffffffffu); x++) {
			double cs[4];

			if (mask && !(mask[x] >> 24))
				continue;
			if (!fixed && s->persp) {
				interp_color(&s->ip, x + 0.5, y + 0.5, cs);
				col = premul(cs);
			} else if (!fixed) {
				col = premul4(vf4_min(vf4_max(c + g * (float)(x - xr), lo), hi));
			}
			tx[x - a] = tex_modulate(tx[x - a], col);
		}
		blend_op_pixels(dst + a, tx, mask ? mask + a : NULL, b - a, op);
	}
}

/*
 * Pixels x0 .. x1 - 1 of row y, all owned by one triangle (at their
 * centres), Gouraud-shaded. Each pixel's value depends on its place alone,
 * never on where the run starts (which a clip moves): without W the
 * channels are the planes of mesh_stri, in single precision from a pixel
 * near the first vertex (inside the triangle |g dx| stays within the
 * vertices' range, so the error is some 2^-17); with W the weights are
 * evaluated in double and made perspective-correct.
 */
static void shade_run(const struct mesh_stri *s, uint32_t *dst, const uint32_t *mask, int32_t x0,
		      int32_t x1, int32_t y, enum raster_blend op)
{
	if (s->tt) {
		shade_run_tex(s, dst, mask, x0, x1, y, op);
		return;
	}
	if (s->persp) {
		double c[4];

		for (int32_t x = x0; x < x1; x++) {
			uint32_t cov = mask ? mask[x] >> 24 : 255;

			if (!cov)
				continue;
			interp_color(&s->ip, x + 0.5, y + 0.5, c);
			blend_op_pixel(dst + x, premul(c), cov, op);
		}
		return;
	}

	vf4 c = s->fc + s->fgy * (float)(y - s->yr), g = s->fgx, lo = s->flo, hi = s->fhi;
	int32_t xr = s->xr;

	for (int32_t x = x0; x < x1; x++) {
		uint32_t cov = mask ? mask[x] >> 24 : 255;
		vf4 v = c + g * (float)(x - xr);

		if (cov)
			blend_op_pixel(dst + x, premul4(vf4_min(vf4_max(v, lo), hi)), cov, op);
	}
}

/*
 * A pixel on its own: a fallback owner's, or one with adaptive colour
 * samples; textured, times the texel where its colour was taken (the
 * centre, or the fallback's point nearest it).
 */
static uint32_t pixel_color(const struct strip *st, uint32_t o, const uint32_t *cs, int32_t x,
			    int32_t y)
{
	uint32_t id = o & ~MESH_FALLBACK;
	const struct mesh_stri *t = &st->tri[id - 1];
	struct dpt at = { x + 0.5, y + 0.5 };
	double col[4];
	uint32_t c;

	if (o & MESH_FALLBACK) {
		struct dpt q[MESH_POLY_MAX];

		nearest(q, poly_of(t, q), t->sign, x + 0.5, y + 0.5, &at);
		interp_color(&t->ip, at.x, at.y, col);
	} else {
		centre_color(&t->ip, x, y, col);
	}
	c = premul(col);
	if (cs && cs[0])
		c = refine(st, id, cs, x, y, col, c);
	return t->tt ? tex_modulate(mesh_tex_at(t->tt, at.x, at.y), c) : c;
}

/* The end of the run of owner o in own[x .. hi) (own[x] is o), four entries a step. */
static int32_t run_end(const uint32_t *own, int32_t x, int32_t hi, uint32_t o)
{
	const blend_v4 o4 = (blend_v4){0} + o;
	int32_t end = x + 1;

	for (; end + 4 <= hi; end += 4) {
		blend_v4 v;
		uint64_t d[2];

		memcpy(&v, own + end, sizeof(v));
		v ^= o4;
		memcpy(d, &v, sizeof(d));
		if (d[0] | d[1])
			break;
	}
	while (end < hi && own[end] == o)
		end++;
	return end;
}

void mesh_shade_pass(const struct mesh *m, struct strip *st, struct raster_surface *s)
{
	bool aa = m->aa != RASTER_AA_NONE, flat = !(m->attrs & RASTER_VERTEX_COLOR) && !m->tex;
	uint32_t flat_c = blend_premultiply(m->color);
	int32_t bx0 = m->box.x0;

	for (int32_t y = st->y0; y < st->y1; y++) {
		int32_t lo = st->lo[y - st->y0], hi = st->hi[y - st->y0];

		if (lo >= hi)
			continue;

		size_t row = (size_t)(y - st->y0) * (size_t)st->w;
		uint32_t *own = st->own + row;
		uint32_t *cand = m->refine ? st->cand + row * MESH_CAND : NULL;
		const uint32_t *mask = aa ? st->mask + (size_t)(y - st->y0) * (size_t)st->mstride : NULL;
		uint32_t *dst = s->pixels + (size_t)y * (size_t)s->stride;

		for (int32_t x = lo; x < hi;) {
			uint32_t o = own[x - bx0];
			int32_t end = x + 1;

			if (!o) {
				x++;
				continue;
			}
			if (o == MESH_HIDDEN || (o & MESH_FALLBACK) || cand) {
				uint32_t cs[MESH_CAND] = { 0 };
				uint32_t cov = aa ? mask[x] >> 24 : 255;

				if (cand) {
					memcpy(cs, cand + (size_t)(x - bx0) * MESH_CAND, sizeof(cs));
					memset(cand + (size_t)(x - bx0) * MESH_CAND, 0, sizeof(cs));
				}
				own[x - bx0] = 0;
				if (o != MESH_HIDDEN && cov) {
					uint32_t c = flat ? flat_c : pixel_color(st, o, cand ? cs : NULL, x, y);

					blend_op_pixel(dst + x, c, cov, m->blend);
				}
				x++;
				continue;
			}
			end = run_end(own - bx0, x, hi, o);
			memset(own + (x - bx0), 0, (size_t)(end - x) * sizeof(*own));
			if (flat && !aa) {
				blend_op_span(dst + x, end - x, flat_c, 255, m->blend);
			} else if (flat) {
				for (int32_t i = x; i < end; i++) {
					uint32_t cov = mask[i] >> 24;

					if (cov)
						blend_op_pixel(dst + i, flat_c, cov, m->blend);
				}
			} else {
				shade_run(&st->tri[o - 1], dst, mask, x, end, y, m->blend);
			}
			x = end;
		}
	}
}
