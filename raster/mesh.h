/* SPDX-License-Identifier: MIT */
/*
 * Internals of raster_draw_mesh (mesh_draw, which draw.c calls). A mesh is drawn as one shape,
 * strip of rows by strip of rows: mesh.c       checks the input, sets up the triangles that reach
 * the clip box, cuts the box into strips, bins the triangles to the strips they touch and reserves
 * all scratch first; mesh_tri.c   one triangle: clipped in double to the guard band around the
 * surface, snapped to 24.8, its interpolation planes; mesh_ring.c  the outline of a strip's
 * triangles for the coverage mask: edges that two triangles share cancel out; mesh_pass.c  the
 * passes over a strip: owners at pixel centres (with the depth test), touching triangles at the
 * antialiased border, then one blend per pixel; mesh_texture.c  a textured triangle's texture
 * coordinates at a point (perspective-correct with W, with their exact derivatives) and its texels
 * for a run of pixels; depth.c      depth buffers: their check and raster_depth_clear.
 *
 * Everything here takes input that mesh.c has checked.
 */
#ifndef RASTER_MESH_H
#define RASTER_MESH_H

#include <stdbool.h>
#include <stdint.h>

#include "fill.h"
#include "raster.h"
#include "texture.h"

/*
 * Triangles are clipped in double to the surface grown by this many pixels
 * on every side (not to the clip, so that a mesh drawn in bands under
 * different clips is snapped the same way in each): snapped coordinates
 * lie within -2^14 .. 2^15 px, at most 2^23 in 24.8, so a difference of two
 * fits 25 bits and a product of two differences 50.
 */
#define MESH_GUARD 16384

/* A triangle clipped to the guard band's four sides has at most seven corners. */
#define MESH_POLY_MAX 7

/* Slack, in 24.8 units, of the pixel rows and columns a triangle is said to touch. */
#define MESH_EPS 4

/* Touching triangles kept per pixel in adaptive mode, for the colour samples. */
#define MESH_CAND 4

/*
 * A pixel's owner in a strip: 0 none; t + 1 for triangle t, whose polygon
 * contains the centre and passed the depth test; MESH_FALLBACK | (t + 1)
 * for a triangle touching a pixel whose centre no triangle contains;
 * MESH_HIDDEN when triangles contain the centre but none passed the test.
 */
#define MESH_FALLBACK 0x80000000u
#define MESH_HIDDEN 0xffffffffu
#define MESH_MAX_TRIS 0x7ffffff0u

/* A triangle that reaches the clip box, set up for drawing. */
struct mesh_tri {
	uint32_t v[3];		/* its vertices' indices, in the mesh's order */
	uint32_t poly;		/* with npts > 3: its corners, at pool + poly */
	struct fix_point p[3];	/* with npts == 3: its snapped corners */
	int32_t row0, row1;	/* the rows of the box it touches, with MESH_EPS */
	int32_t col0, col1;	/* and its columns */
	uint8_t npts;		/* 3, or up to MESH_POLY_MAX once clipped */
	int8_t sign;		/* the snapped polygon's orientation: +1 or -1 */
	bool flip;		/* the vertices run clockwise in double: reversed for the mask */
	/* barycentric planes: weight of v[1] = l1x (x - bx) + l1y (y - by), of v[2] likewise */
	double bx, by;
	double l1x, l1y, l2x, l2y;
};

/* One draw: the checked input and the triangles set up from it. */
struct mesh {
	const struct raster_vertex *vx;
	uint32_t attrs;
	struct mesh_tri *tri;
	const struct fix_point *pool;
	uint32_t ntri;
	struct raster_rect box;		/* clip ∩ surface, then cut to what the triangles touch */
	int32_t width, height;		/* the surface's */
	enum raster_aa aa;
	enum raster_blend blend;	/* style->blend, each pixel's operator */
	uint32_t color;			/* style->color straight, for a mesh without COLOR */
	struct raster_depth *depth;	/* NULL: no test */
	enum raster_depth_func func;
	bool write;
	bool refine;			/* adaptive with per-vertex colour: colour samples */
	const struct tex *tex;		/* NULL: untextured */
};

/* A triangle's attributes: A, R, G, B (straight, 0 .. 255) and z. */
#define MESH_CH_Z 4
#define MESH_NCH 5

/*
 * A triangle's attributes as planes: channel k at (x, y) is base[k] +
 * gx[k] (x - bx) + gy[k] (y - by) without W; with W, the weights of v[1]
 * and v[2] (l1, l2: planes too) are made perspective-correct first, and
 * channel k is base[k] + l1 d1[k] + l2 d2[k]. Either way clamped to lo[k]
 * .. hi[k], the vertices' range.
 */
struct mesh_interp {
	double bx, by, l1x, l1y, l2x, l2y;
	double base[MESH_NCH], gx[MESH_NCH], gy[MESH_NCH], d1[MESH_NCH], d2[MESH_NCH];
	double lo[MESH_NCH], hi[MESH_NCH];
	double q0, q1, q2;	/* 1 / w with W */
	bool persp;
};

typedef float mesh_vf4 __attribute__((vector_size(16)));

/*
 * A textured triangle's texture coordinates, from its barycentric planes
 * (those of mesh_tri) and its vertices' u, v relative to v[0]: without W
 * the planes u0 + ux (x - bx) + uy (y - by) and likewise v; with W the
 * weights made perspective-correct as for the other attributes. Either
 * way clamped to the vertices' range.
 */
struct mesh_ttri {
	const struct tex *tex;
	double bx, by, l1x, l1y, l2x, l2y;
	double u0, du1, du2, v0, dv1, dv2;
	double ux, uy, vx, vy;
	double ulo, uhi, vlo, vhi;
	double q0, q1, q2;	/* 1 / w with W */
	bool persp;
	/*
	 * Without W, bilinear from level 0 everywhere (the filter, or a
	 * magnified trilinear) and |u w|, |v h| below 2^15 texels: rows are
	 * sampled two pixels at a time, their taps in 32 bits.
	 */
	bool pairs;
};

/*
 * A triangle of a strip's active list, set up for its passes. With
 * colour and without W, its colour planes also in single precision for
 * the runs of pixels it owns: at (x, y) the straight channels (lanes B, G,
 * R, A) are fc + fgx (x - xr) + fgy (y - yr), from a pixel (xr, yr) near
 * its first vertex.
 */
struct mesh_stri {
	mesh_vf4 fc, fgx, fgy, flo, fhi;	/* first: what a run of pixels reads */
	int32_t xr, yr;
	bool persp;
	uint8_t np;
	int8_t sign;
	const struct mesh_tri *t;
	const struct fix_point *p;
	const struct mesh_ttri *tt;	/* textured: its texture coordinates, else NULL */
	struct mesh_interp ip;	/* with colour, a depth test or a texture */
};

/*
 * A strip of rows y0 .. y1 - 1 of the box, and its scratch. Pixel (x, y)
 * is mask[(y - y0) * mstride + x] (the coverage mask, columns from 0 as the
 * fills write them) and own[(y - y0) * w + x - box.x0], like best and
 * cand (MESH_CAND entries per pixel). lo[i], hi[i] bound the pixels of row
 * y0 + i that the passes touched. Owners and candidates are positions in
 * the active list plus one (so later in the list is later in the mesh).
 */
struct strip {
	int32_t y0, y1;
	uint32_t *mask;
	int32_t mstride;
	uint32_t *own;
	uint32_t *cand;
	float *best;
	int32_t *lo, *hi;
	int32_t w;
	const uint32_t *act;	/* the triangles touching the strip, in the mesh's order */
	uint32_t nact;
	struct mesh_stri *tri;	/* nact of them, set up by mesh_strip_setup */
	const uint8_t *border;	/* per active triangle: has an edge on the outline */
	struct mesh_ttri *ttri;	/* textured: nact of them, beside tri */
};

static inline const struct fix_point *mesh_tri_pts(const struct mesh *m, const struct mesh_tri *t)
{
	return t->npts == 3 ? t->p : m->pool + t->poly;
}

/* Whether a fragment at depth z passes against the stored value d. */
static inline bool depth_pass(enum raster_depth_func f, float z, float d)
{
	switch (f) {
	case RASTER_DEPTH_NEVER:
		return false;
	case RASTER_DEPTH_LESS:
		return z < d;
	case RASTER_DEPTH_LEQUAL:
		return z <= d;
	case RASTER_DEPTH_EQUAL:
		return z == d;
	case RASTER_DEPTH_GREATER:
		return z > d;
	case RASTER_DEPTH_GEQUAL:
		return z >= d;
	case RASTER_DEPTH_NOTEQUAL:
		return z != d;
	default:
		return true;
	}
}

/*
 * raster_draw_mesh on s's pixels alone (s->target is not looked at):
 * every input checked, as raster.h says, then drawn.
 */
int mesh_draw(struct raster_ctx *ctx, struct raster_surface *s, const struct raster_mesh *mesh,
	      const struct raster_style *style, struct raster_depth *depth,
	      const struct raster_depth_test *test);

/* 0 when depth is usable (z set, sizes 1 .. RASTER_MAX_DIM, stride >= width), else -EINVAL. */
int depth_check(const struct raster_depth *depth);

/* Whether the triangle's vertices all lie in m's guard band (no clipping needed). */
bool mesh_tri_inside(const struct mesh *m, const uint32_t v[3]);

/*
 * Set t up from vertices v: false when it is degenerate once snapped or
 * touches no pixel of the box. A triangle reaching past the guard band is
 * clipped to it and its corners written at pool + *npool (at most
 * MESH_POLY_MAX), *npool growing by their count.
 */
bool mesh_tri_setup(const struct mesh *m, const uint32_t v[3], struct mesh_tri *t,
		    struct fix_point *pool, uint32_t *npool);

/*
 * The barycentric planes (bx .. l2y) of t, whose vertices are v, as
 * mesh_tri_setup makes them.
 */
void mesh_tri_planes(struct mesh_tri *t, const struct raster_vertex *const v[3]);

/*
 * Bytes of working space mesh_ring_build needs for n triangles, and the
 * outline of the union of triangles act[0 .. n) (their double vertices,
 * each triangle counter-clockwise): the edges left when every edge two of
 * them share, once each way, is cancelled, chained into closed rings. Its
 * nonzero winding number is the triangles' summed one, so inside the rings
 * is the triangles' union. *pts and *counts point into work. border[i]
 * tells whether triangle act[i] has an edge left in the outline: only
 * those reach a pixel that the union covers but whose centre it leaves out
 * (the union's boundary crosses such a pixel, and the boundary is made of
 * their edges).
 */
size_t mesh_ring_bytes(uint32_t n);
void mesh_ring_build(void *work, const struct mesh *m, const uint32_t *act, uint32_t n,
		     const struct raster_point **pts, const uint32_t **counts, uint32_t *nrings,
		     uint8_t *border);

/*
 * Textured triangles (mesh_texture.c). mesh_tex_setup makes tt from t's
 * planes and its vertices v for sampling tex, perspective-correct when
 * persp. mesh_tex_at is the sample at (x, y); mesh_tex_row the samples at
 * the centres of pixels x0 .. x1 - 1 of row y, into out[0 ..).
 */
void mesh_tex_setup(const struct tex *tex, const struct mesh_tri *t,
		    const struct raster_vertex *const v[3], bool persp, struct mesh_ttri *tt);
uint32_t mesh_tex_at(const struct mesh_ttri *tt, double x, double y);
void mesh_tex_row(const struct mesh_ttri *tt, int32_t x0, int32_t x1, int32_t y, uint32_t *out);

/* v clamped to lo .. hi; NaN to lo. */
static inline double mesh_clamp(double v, double lo, double hi)
{
	v = v > lo ? v : lo;
	return v < hi ? v : hi;
}

/*
 * Texture coordinates at (x, y) of a triangle without W, clamped: the
 * row's term first, as mesh_tex_row steps along a row; shared by image.c's
 * tables (of an axis-aligned rectangle, whose ux or vx is 0).
 */
static inline void mesh_tex_plane(const struct mesh_ttri *tt, double x, double y, double *u,
				  double *v)
{
	double dx = x - tt->bx, dy = y - tt->by;

	*u = mesh_clamp(tt->u0 + tt->uy * dy + tt->ux * dx, tt->ulo, tt->uhi);
	*v = mesh_clamp(tt->v0 + tt->vy * dy + tt->vx * dx, tt->vlo, tt->vhi);
}

/*
 * The passes over a strip (mesh_pass.c), in this order, after setting up
 * its active triangles; touch only with antialiasing.
 */
void mesh_strip_setup(const struct mesh *m, struct strip *st);
void mesh_owner_pass(const struct mesh *m, struct strip *st);
void mesh_touch_pass(const struct mesh *m, struct strip *st);
void mesh_shade_pass(const struct mesh *m, struct strip *st, struct raster_surface *s);

#endif
