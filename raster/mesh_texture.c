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
 */
#include <math.h>

#include "mesh.h"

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
	if (persp) {
		tt->q0 = 1 / v[0]->w;
		tt->q1 = 1 / v[1]->w;
		tt->q2 = 1 / v[2]->w;
	}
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

void mesh_tex_row(const struct mesh_ttri *tt, int32_t x0, int32_t x1, int32_t y, uint32_t *out)
{
	const struct tex *t = tt->tex;
	double yc = y + 0.5, u, v, d[4];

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
		for (int32_t x = x0; x < x1; x++) {
			uv_at(tt, x + 0.5, yc, &u, &v, d);
			out[x - x0] = tex_sample(t, u, v, d);
		}
		break;
	}
}
