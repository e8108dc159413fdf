/* SPDX-License-Identifier: MIT */
/*
 * Texture coordinates of a textured mesh's triangle, and its samples.
 *
 * Coordinates come from the triangle's barycentric planes relative to
 * v[0], as colour and z do (mesh_pass.c): without W, u and v are planes
 * in screen space; with W, the weights l1, l2 of v[1], v[2] are made
 * perspective-correct, L_i = l_i q_i / s with s = (1 - l1 - l2) q0 +
 * l1 q1 + l2 q2 (q_i = 1 / w_i), which is u / w and 1 / w linear on
 * screen. Trilinear's derivatives are exact at the point: with s_x =
 * l1x (q1 - q0) + l2x (q2 - q0), dL1/dx = (l1x q1 - L1 s_x) / s, and
 * likewise for L2 and y. Each pixel's coordinates follow from its place
 * alone, so a clip or a strip changes none of them.
 *
 * A row of a triangle without W goes two pixels at a time: each pixel's
 * u, v by mesh_tex_plane's own double arithmetic from its place, in
 * vector lanes; nearest then gathers tex_nearest's texels; bilinear takes
 * the taps by tex_tap's arithmetic, in lanes too, the texels of both taps
 * inside the texture as two 64-bit loads (else wrapped one by one) and
 * the mean by tex_mix2. So each pixel is the one tex_sample gives at its
 * centre, bit for bit, whatever run it is part of.
 */
#include <math.h>
#include <string.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "mesh.h"

/* Below this many texels in magnitude, a tap's place in 1/65536 texel fits 32 bits. */
#define PAIRS_REACH 32767.0

void mesh_tex_setup(const struct tex *tex, const struct mesh_tri *t,
		    const struct raster_vertex *const v[3], bool persp, struct mesh_ttri *tt)
{
	tt->tex = tex;
	tt->bx = t->bx, tt->by = t->by;
	tt->l1x = t->l1x, tt->l1y = t->l1y, tt->l2x = t->l2x, tt->l2y = t->l2y;
	tt->u0 = v[0]->u, tt->du1 = v[1]->u - v[0]->u, tt->du2 = v[2]->u - v[0]->u;
	tt->v0 = v[0]->v, tt->dv1 = v[1]->v - v[0]->v, tt->dv2 = v[2]->v - v[0]->v;
	tt->ux = t->l1x * tt->du1 + t->l2x * tt->du2;
	tt->uy = t->l1y * tt->du1 + t->l2y * tt->du2;
	tt->vx = t->l1x * tt->dv1 + t->l2x * tt->dv2;
	tt->vy = t->l1y * tt->dv1 + t->l2y * tt->dv2;
	tt->ulo = fmin(fmin(v[0]->u, v[1]->u), v[2]->u);
	tt->uhi = fmax(fmax(v[0]->u, v[1]->u), v[2]->u);
	tt->vlo = fmin(fmin(v[0]->v, v[1]->v), v[2]->v);
	tt->vhi = fmax(fmax(v[0]->v, v[1]->v), v[2]->v);
	tt->persp = persp;
	tt->pairs = false;
	if (persp) {
		tt->q0 = 1 / v[0]->w;
		tt->q1 = 1 / v[1]->w;
		tt->q2 = 1 / v[2]->w;
		return;
	}

	const double d[4] = {tt->ux, tt->vx, tt->uy, tt->vy};
	double w = tex->lv[0].w, h = tex->lv[0].h;

	tt->pairs = tex->filter != RASTER_FILTER_NEAREST && tex_bilinear_at(tex, d) &&
		    fmax(-tt->ulo, tt->uhi) * w < PAIRS_REACH &&
		    fmax(-tt->vlo, tt->vhi) * h < PAIRS_REACH;
}

/*
 * The coordinates at (x, y) and, when d is set, their derivatives du/dx,
 * dv/dx, du/dy, dv/dy there.
 */
static inline void uv_at(const struct mesh_ttri *tt, double x, double y, double *u, double *v,
			 double *d)
{
	if (!tt->persp) {
		mesh_tex_plane(tt, x, y, u, v);
		if (d)
			d[0] = tt->ux, d[1] = tt->vx, d[2] = tt->uy, d[3] = tt->vy;
		return;
	}

	double dx = x - tt->bx, dy = y - tt->by;
	double l1 = tt->l1x * dx + tt->l1y * dy, l2 = tt->l2x * dx + tt->l2y * dy;
	double a = (1 - l1 - l2) * tt->q0, b = l1 * tt->q1, c = l2 * tt->q2, s = a + b + c;
	double L1 = l1, L2 = l2;
	bool ok = s > 0 && s < INFINITY;

	if (ok) {
		L1 = b / s;
		L2 = c / s;
	}
	*u = mesh_clamp(tt->u0 + L1 * tt->du1 + L2 * tt->du2, tt->ulo, tt->uhi);
	*v = mesh_clamp(tt->v0 + L1 * tt->dv1 + L2 * tt->dv2, tt->vlo, tt->vhi);
	if (!d)
		return;

	double r = ok ? 1 / s : 0;
	double sx = tt->l1x * (tt->q1 - tt->q0) + tt->l2x * (tt->q2 - tt->q0);
	double sy = tt->l1y * (tt->q1 - tt->q0) + tt->l2y * (tt->q2 - tt->q0);
	double a1x = (tt->l1x * tt->q1 - L1 * sx) * r, a2x = (tt->l2x * tt->q2 - L2 * sx) * r;
	double a1y = (tt->l1y * tt->q1 - L1 * sy) * r, a2y = (tt->l2y * tt->q2 - L2 * sy) * r;

	d[0] = a1x * tt->du1 + a2x * tt->du2;
	d[1] = a1x * tt->dv1 + a2x * tt->dv2;
	d[2] = a1y * tt->du1 + a2y * tt->du2;
	d[3] = a1y * tt->dv1 + a2y * tt->dv2;
}

uint32_t mesh_tex_at(const struct mesh_ttri *tt, double x, double y)
{
	double u, v, d[4];

	uv_at(tt, x, y, &u, &v, tt->tex->filter == RASTER_FILTER_TRILINEAR ? d : NULL);
	return tex_sample(tt->tex, u, v, d);
}

typedef double vd2 __attribute__((vector_size(16)));
typedef int32_t vi4 __attribute__((vector_size(16)));

#ifdef __SSE2__
/* mesh_clamp of both lanes: maxpd and minpd take the second operand for NaN, as it does. */
static inline vd2 clamp2(vd2 x, vd2 lo, vd2 hi)
{
	return _mm_min_pd(_mm_max_pd(x, lo), hi);
}
#else
typedef int64_t vl2 __attribute__((vector_size(16)));

/* mesh_clamp of both lanes. */
static inline vd2 clamp2(vd2 x, vd2 lo, vd2 hi)
{
	vl2 m = x > lo;

	x = (vd2)(((vl2)x & m) | ((vl2)lo & ~m));
	m = x < hi;
	return (vd2)(((vl2)x & m) | ((vl2)hi & ~m));
}
#endif

/* The texel pairs of taps i, i + 1 and j, j + 1 of t's level 0, wrapped. */
static void texel_pairs_wrapped(const struct tex *t, int32_t i, int32_t j, uint64_t *top,
				uint64_t *bottom)
{
	const struct tex_level *l = &t->lv[0];
	int32_t i0 = tex_wrap(i, l->w, t->wrap_u), i1 = tex_wrap(i + 1, l->w, t->wrap_u);

	*top = tex_pair(l, i0, i1, tex_wrap(j, l->h, t->wrap_v));
	*bottom = tex_pair(l, i0, i1, tex_wrap(j + 1, l->h, t->wrap_v));
}

/*
 * The texel pairs of taps i, i + 1 and j, j + 1 (tex_tap's, unwrapped) of
 * level 0, l (a copy, which the stores of a row cannot change): two loads
 * when all four lie inside, else wrapped one by one.
 */
static inline void texel_pairs(const struct tex *t, struct tex_level l, int32_t i, int32_t j,
			       uint64_t *top, uint64_t *bottom)
{
	if ((uint32_t)i < (uint32_t)(l.w - 1) && (uint32_t)j < (uint32_t)(l.h - 1)) {
		const uint32_t *p = l.px + (size_t)j * (size_t)l.stride + (size_t)i;

		memcpy(top, p, sizeof(*top));
		memcpy(bottom, p + l.stride, sizeof(*bottom));
		return;
	}
	texel_pairs_wrapped(t, i, j, top, bottom);
}

/* The bilinear sample at the centre of pixel (x, y), as tex_sample has it. */
static uint32_t bilinear_at(const struct mesh_ttri *tt, int32_t x, int32_t y)
{
	double u, v;

	mesh_tex_plane(tt, x + 0.5, y + 0.5, &u, &v);
	return tex_pack(tex_bilinear(tt->tex, 0, u, v));
}

/* A row's planes in lanes: mesh_tex_plane's terms, the row's first. */
struct row_planes {
	vd2 ru, rv, ux, vx, bx, ulo, uhi, vlo, vhi;
};

static struct row_planes row_planes(const struct mesh_ttri *tt, int32_t y)
{
	double dy = y + 0.5 - tt->by;

	return (struct row_planes){
		.ru = (vd2){0} + (tt->u0 + tt->uy * dy),
		.rv = (vd2){0} + (tt->v0 + tt->vy * dy),
		.ux = (vd2){0} + tt->ux,
		.vx = (vd2){0} + tt->vx,
		.bx = (vd2){0} + tt->bx,
		.ulo = (vd2){0} + tt->ulo,
		.uhi = (vd2){0} + tt->uhi,
		.vlo = (vd2){0} + tt->vlo,
		.vhi = (vd2){0} + tt->vhi,
	};
}

/* u, v at centres xc, as mesh_tex_plane has them. */
static inline void row_uv(const struct row_planes *p, vd2 xc, vd2 *u, vd2 *v)
{
	vd2 dx = xc - p->bx;

	*u = clamp2(p->ru + p->ux * dx, p->ulo, p->uhi);
	*v = clamp2(p->rv + p->vx * dx, p->vlo, p->vhi);
}

/* A row of a triangle without W, nearest: tex_nearest's texels, two pixels a step. */
static void row_nearest(const struct mesh_ttri *tt, int32_t x0, int32_t x1, int32_t y,
			uint32_t *out)
{
	const struct tex *t = tt->tex;
	const struct tex_level l = t->lv[0];
	const struct row_planes p = row_planes(tt, y);
	vd2 nu = (vd2){0} + (double)l.w, nv = (vd2){0} + (double)l.h;
	vd2 xc = {x0 + 0.5, x0 + 1.5};
	int32_t x = x0;

	for (; x + 2 <= x1; x += 2, xc += 2.0) {
		vd2 u, v;

		row_uv(&p, xc, &u, &v);
		u *= nu, v *= nv;
		for (int k = 0; k < 2; k++) {
			size_t i = (size_t)tex_texel(u[k], l.w, t->wrap_u);
			size_t j = (size_t)tex_texel(v[k], l.h, t->wrap_v);

			out[x - x0 + k] = l.px[j * (size_t)l.stride + i];
		}
	}
	if (x < x1) {
		double u, v;

		mesh_tex_plane(tt, x + 0.5, y + 0.5, &u, &v);
		out[x - x0] = tex_nearest(t, u, v);
	}
}

/*
 * A row of a triangle with pairs set, two pixels at a time: u, v as
 * mesh_tex_plane has them, then tex_tap's a - 2^15 rounded (the bias's
 * low 32 bits are the place in 1/65536 texel, |a| < 2^31 here).
 */
static void row_pairs(const struct mesh_ttri *tt, int32_t x0, int32_t x1, int32_t y, uint32_t *out)
{
	const struct tex *t = tt->tex;
	const struct tex_level l = t->lv[0];
	const struct row_planes p = row_planes(tt, y);
	vd2 nu = (vd2){0} + l.w * 65536.0, nv = (vd2){0} + l.h * 65536.0;
	vd2 xc = {x0 + 0.5, x0 + 1.5};
	int32_t x = x0;

	for (; x + 2 <= x1; x += 2, xc += 2.0) {
		vd2 u, v;

		row_uv(&p, xc, &u, &v);

		vd2 au = u * nu - 32768.0 + TEX_ROUND_BIAS, av = v * nv - 32768.0 + TEX_ROUND_BIAS;
		/* the low halves: i0 j0 i1 j1 in 16.16 */
		vi4 q = __builtin_shufflevector((vi4)au, (vi4)av, 0, 4, 2, 6);
		tex_vu16 f = (tex_vu16)(q & 0xffff);
		tex_vu16 wx = __builtin_shufflevector(f, f, 0, 0, 0, 0, 4, 4, 4, 4);
		tex_vu16 wy = __builtin_shufflevector(f, f, 2, 2, 2, 2, 6, 6, 6, 6);
		uint64_t top0, bottom0, top1, bottom1, r;

		q >>= 16;
		texel_pairs(t, l, q[0], q[1], &top0, &bottom0);
		texel_pairs(t, l, q[2], q[3], &top1, &bottom1);
		r = tex_pack2(tex_mix2(top0, bottom0, top1, bottom1, wx, wy));
		memcpy(out + (x - x0), &r, sizeof(r));
	}
	if (x < x1)
		out[x - x0] = bilinear_at(tt, x, y);
}

void mesh_tex_row(const struct mesh_ttri *tt, int32_t x0, int32_t x1, int32_t y, uint32_t *out)
{
	const struct tex *t = tt->tex;
	double yc = y + 0.5, u, v, d[4];

	if (tt->pairs) {
		row_pairs(tt, x0, x1, y, out);
		return;
	}
	if (!tt->persp && t->filter == RASTER_FILTER_NEAREST) {
		row_nearest(tt, x0, x1, y, out);
		return;
	}
	/* the filter chosen once per run */
	switch (t->filter) {
	case RASTER_FILTER_NEAREST:
		for (int32_t x = x0; x < x1; x++) {
			uv_at(tt, x + 0.5, yc, &u, &v, NULL);
			out[x - x0] = tex_nearest(t, u, v);
		}
		break;
	case RASTER_FILTER_BILINEAR:
		for (int32_t x = x0; x < x1; x++) {
			uv_at(tt, x + 0.5, yc, &u, &v, NULL);
			out[x - x0] = tex_pack(tex_bilinear(t, 0, u, v));
		}
		break;
	default:
		if (tt->persp) {
			for (int32_t x = x0; x < x1; x++) {
				uv_at(tt, x + 0.5, yc, &u, &v, d);
				out[x - x0] = tex_sample(t, u, v, d);
			}
			break;
		}
		/* without W the footprint, so the level of detail, is the triangle's (uv_at's d) */
		d[0] = tt->ux, d[1] = tt->vx, d[2] = tt->uy, d[3] = tt->vy;

		double lod = tex_lod(t, d);

		for (int32_t x = x0; x < x1; x++) {
			mesh_tex_plane(tt, x + 0.5, yc, &u, &v);
			out[x - x0] = tex_trilinear(t, u, v, lod);
		}
		break;
	}
}
