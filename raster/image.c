/* SPDX-License-Identifier: MIT */
/*
 * raster_draw_image: a texture drawn into a quad by the projective map of
 * the unit square onto it.
 *
 * The map's denominator at corner i (its w) is, up to scale, the area of
 * the triangle of the other three corners: with P_i = w_i (q_i, 1) the
 * map's homogeneous corners, P_2 = P_1 + P_3 - P_0 solves to w_i ∝ A_i.
 * Those four areas are also the turns at the corners, so the quad is
 * convex with its corners in order exactly when they share one strict
 * sign. The general path draws the quad as the textured mesh (q0 q1 q2),
 * (q0 q2 q3) with these w's: u / w, v / w and 1 / w are then the inverse
 * map's numerators and denominator, linear on screen, and the mesh's
 * perspective-correct interpolation is the projective map itself. Corner
 * w's within 2^-40 of each other (a parallelogram, up to rounding) make
 * the mesh affine, off the projective map by under 2^-40 of the texture.
 *
 * Two fast paths give the general path's pixels without its passes:
 *  - texels 1:1 on whole pixels (an axis-aligned quad of the texture's
 *    size at integer corners): every filter samples texel centres there,
 *    so rows are copied (opaque texels under SRC_OVER or SRC) or blended;
 *  - other axis-aligned rectangles under nearest or bilinear sampling,
 *    aliased or with whole-pixel edges (so that every pixel drawn is fully
 *    covered): the mesh's own planes (u then depends on x alone, v on y
 *    alone, bit for bit in either triangle) tabulated per column and per
 *    row, the same taps the per-pixel sample takes.
 */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "blend.h"
#include "image.h"
#include "mesh.h"

/* Texels of an axis-aligned row gathered before they are blended together. */
#define IMAGE_CHUNK 64

static const double corner_uv[4][2] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } };

/*
 * The corners' w, normalized to the largest (1), from the quad's four
 * areas in double, scaled by powers of two so that huge and tiny quads
 * neither overflow nor underflow; false when the quad is not strictly
 * convex with its corners in order around it, *flat too when it has no
 * area at all (its corners on one line: a rectangle of width or height 0).
 */
static bool quad_w(const struct raster_point q[4], double w[4], bool *flat)
{
	double big = 0, spread = 0, k, x[4], y[4], a[4], top = 0;
	int e;

	for (int i = 0; i < 4; i++)
		big = fmax(big, fmax(fabs(q[i].x), fabs(q[i].y)));
	k = big > 0x1p500 ? 0x1p-600 : 1.0;
	for (int i = 0; i < 4; i++) {
		x[i] = q[i].x * k - q[0].x * k;
		y[i] = q[i].y * k - q[0].y * k;
		spread = fmax(spread, fmax(fabs(x[i]), fabs(y[i])));
	}
	*flat = !(spread > 0);
	if (*flat)
		return false;
	frexp(spread, &e);
	for (int i = 0; i < 4; i++) {
		x[i] = ldexp(x[i], -e);
		y[i] = ldexp(y[i], -e);
	}
	for (int i = 0; i < 4; i++) {
		int j = (i + 1) & 3, l = (i + 2) & 3, m = (i + 3) & 3;

		a[i] = (x[l] - x[j]) * (y[m] - y[j]) - (y[l] - y[j]) * (x[m] - x[j]);
		top = fmax(top, fabs(a[i]));
	}
	*flat = top == 0;
	for (int i = 0; i < 4; i++) {
		if (!(a[i] * a[0] > 0))
			return false;
		w[i] = fabs(a[i]) / top;
		if (!(w[i] > 0))
			return false;
	}
	return true;
}

static int check(const struct raster_ctx *ctx, const struct raster_surface *s,
		 const struct raster_sampler *sampler, const struct raster_point q[4],
		 const struct raster_style *style, double w[4])
{
	bool flat;

	if (raster_style_check(style) || !ctx || raster_surface_check(s) ||
	    tex_sampler_check(sampler) || !q)
		return -EINVAL;
	for (int i = 0; i < 4; i++)
		if (!isfinite(q[i].x) || !isfinite(q[i].y))
			return -EINVAL;
	if (quad_w(q, w, &flat))
		return 0;
	return flat ? 1 : -EINVAL;
}

/* The general path: the quad as a textured mesh of two triangles sharing q0 q2. */
static int draw_mesh(struct raster_ctx *ctx, struct raster_surface *s,
		     const struct raster_sampler *sampler, const struct raster_point q[4],
		     const double w[4], const struct raster_style *style)
{
	static const uint32_t idx[6] = { 0, 1, 2, 0, 2, 3 };
	double lo = fmin(fmin(w[0], w[1]), fmin(w[2], w[3]));
	bool affine = 1 - lo <= 0x1p-40;
	struct raster_vertex v[4];
	struct raster_style st = *style;

	for (int i = 0; i < 4; i++)
		v[i] = (struct raster_vertex){ q[i].x, q[i].y, 0, affine ? 1 : w[i],
					       corner_uv[i][0], corner_uv[i][1], 0xffffffffu };

	struct raster_mesh mesh = { v, 4, RASTER_VERTEX_UV | (affine ? 0 : RASTER_VERTEX_W),
				    idx, 6, RASTER_TRIANGLES, sampler };

	st.color = 0xffffffffu;
	return mesh_draw(ctx, s, &mesh, &st, NULL, NULL);
}

/* Whether q is an axis-aligned rectangle with q0 q1 along x (convex, as checked). */
static bool axis_rect(const struct raster_point q[4])
{
	return q[0].y == q[1].y && q[1].x == q[2].x && q[2].y == q[3].y && q[3].x == q[0].x;
}

/*
 * SRC_OVER of n texels onto a row, one to one, eight at a time in two
 * vectors (sixteen in two AVX2 ones where the CPU has them, over_row8),
 * blend_pixel's arithmetic per lane (an opaque texel leaves
 * itself, a transparent one the pixel, exactly). Without a test per group:
 * an image's translucent texels rarely come in runs of eight opaque or
 * transparent ones, and the branch cost more than it saved.
 */
static int32_t over_row8(uint32_t *d, const uint32_t *t, int32_t n);

static void over_row(uint32_t *d, const uint32_t *t, int32_t n)
{
	int32_t i = over_row8(d, t, n);

	for (; i + 8 <= n; i += 8) {
		blend_v4 s0, s1, v0, v1, i0, i1;

		memcpy(&s0, t + i, sizeof(s0));
		memcpy(&s1, t + i + 4, sizeof(s1));
		memcpy(&v0, d + i, sizeof(v0));
		memcpy(&v1, d + i + 4, sizeof(v1));
		i0 = 255 - (s0 >> 24);
		i1 = 255 - (s1 >> 24);
		v0 = s0 + blend_mul4(v0, (blend_v8)(i0 | i0 << 16));
		v1 = s1 + blend_mul4(v1, (blend_v8)(i1 | i1 << 16));
		memcpy(d + i, &v0, sizeof(v0));
		memcpy(d + i + 4, &v1, sizeof(v1));
	}
	for (; i < n; i++)
		blend_pixel(d + i, t[i]);
}

#if defined(__x86_64__) || defined(__i386__)
/* over_row's steps sixteen texels at a time in AVX2 vectors: how many it took. */
__attribute__((target("avx2"))) static int32_t over_row_avx2(uint32_t *d, const uint32_t *t,
							      int32_t n)
{
	int32_t i = 0;

	for (; i + 16 <= n; i += 16) {
		blend_w8 s0, s1, v0, v1, i0, i1;

		memcpy(&s0, t + i, sizeof(s0));
		memcpy(&s1, t + i + 8, sizeof(s1));
		memcpy(&v0, d + i, sizeof(v0));
		memcpy(&v1, d + i + 8, sizeof(v1));
		i0 = 255 - (s0 >> 24);
		i1 = 255 - (s1 >> 24);
		v0 = s0 + blend_mul8(v0, (blend_w16)(i0 | i0 << 16));
		v1 = s1 + blend_mul8(v1, (blend_w16)(i1 | i1 << 16));
		memcpy(d + i, &v0, sizeof(v0));
		memcpy(d + i + 8, &v1, sizeof(v1));
	}
	return i;
}

static int32_t over_row8(uint32_t *d, const uint32_t *t, int32_t n)
{
	return __builtin_cpu_supports("avx2") ? over_row_avx2(d, t, n) : 0;
}
#else
static int32_t over_row8(uint32_t *d, const uint32_t *t, int32_t n)
{
	(void)d, (void)t, (void)n;
	return 0;
}
#endif

/*
 * n texels onto a row, one to one: opaque runs copied where the operator
 * makes them the result (SRC_OVER, SRC), transparent runs skipped where
 * it leaves the pixel as it was (every operator but SRC), the rest blended.
 */
static void blend_row(uint32_t *d, const uint32_t *t, int32_t n, enum raster_blend op)
{
	bool copy = op == RASTER_BLEND_SRC_OVER || op == RASTER_BLEND_SRC;
	bool skip = op != RASTER_BLEND_SRC;

	for (int32_t i = 0; i < n;) {
		int32_t e = i + 1;

		if (copy && t[i] >> 24 == 255) {
			while (e < n && t[e] >> 24 == 255)
				e++;
			memcpy(d + i, t + i, (size_t)(e - i) * sizeof(*d));
		} else if (skip && !t[i]) {
			while (e < n && !t[e])
				e++;
		} else {
			while (e < n && !(copy && t[e] >> 24 == 255) && !(skip && !t[e]))
				e++;
			blend_op_pixels(d + i, t + i, NULL, e - i, op);
		}
		i = e;
	}
}

/*
 * Texels 1:1 on whole pixels: the quad is axis-aligned, the texture's size,
 * not mirrored, with integer corners. False (nothing drawn) otherwise.
 */
static bool draw_one_to_one(struct raster_surface *s, const struct raster_texture *t,
			    const struct raster_point q[4], enum raster_blend op)
{
	double x = q[0].x, y = q[0].y;

	if (!axis_rect(q) || !(fabs(x) < 0x1p31 && fabs(y) < 0x1p31) || x != floor(x) ||
	    y != floor(y) || q[1].x != x + t->width || q[3].y != y + t->height)
		return false;

	struct raster_rect box =
		raster_rect_cover(x, y, x + t->width, y + t->height, raster_surface_box(s));
	int64_t x0 = (int64_t)x, y0 = (int64_t)y;
	bool copy = t->opaque && (op == RASTER_BLEND_SRC_OVER || op == RASTER_BLEND_SRC);
	int32_t n = box.x1 - box.x0;

	if (raster_rect_empty(box))
		return true;
	for (int32_t r = box.y0; r < box.y1; r++) {
		const uint32_t *src = t->pixels + (size_t)(r - y0) * (size_t)t->stride +
				      (size_t)(box.x0 - x0);
		uint32_t *dst = s->pixels + (size_t)r * (size_t)s->stride + box.x0;

		if (copy)
			memcpy(dst, src, (size_t)n * sizeof(*dst));
		else if (op == RASTER_BLEND_SRC_OVER)
			over_row(dst, src, n);
		else
			blend_row(dst, src, n, op);
	}
	return true;
}

/*
 * The first pixel whose centre is at or past coordinate v as the mesh
 * snaps it (24.8, to nearest even), the top-left rule's: for v within a
 * few pixels of 0 .. lim; beyond, the nearest end of that range.
 */
static int32_t first_centre(double v, int32_t lim)
{
	int32_t f = fix_round(fmin(fmax(v, -4.0), lim + 4.0), FIX_SHIFT);

	return (f - FIX_ONE / 2 + FIX_ONE - 1) >> FIX_SHIFT;
}

/* What a column's or a row's coordinate samples: its texel (in i0), or its bilinear taps. */
static struct tex_tap axis_tap(bool nearest, double u, int32_t n, enum raster_wrap w)
{
	return nearest ? (struct tex_tap){ tex_index(u, n, w), 0, 0 } : tex_tap(u, n, w);
}

/*
 * An axis-aligned rectangle sampled nearest or bilinear, each pixel drawn
 * being fully covered (aliased, or whole-pixel edges): the general path's
 * pixels, from tables of the taps per column and per row. 1 drawn, 0 not
 * taken (nothing drawn), or a scratch error.
 */
static int draw_scaled(struct raster_ctx *ctx, struct raster_surface *s, const struct tex *tx,
		       const struct raster_point q[4], enum raster_aa aa, enum raster_blend op)
{
	const struct raster_vertex v[3] = {
		{ q[0].x, q[0].y, 0, 1, 0, 0, 0 },
		{ q[1].x, q[1].y, 0, 1, 1, 0, 0 },
		{ q[2].x, q[2].y, 0, 1, 1, 1, 0 },
	};
	const struct raster_vertex *vp[3] = { &v[0], &v[1], &v[2] };
	double lx = fmin(q[0].x, q[1].x), hx = fmax(q[0].x, q[1].x);
	double ly = fmin(q[0].y, q[2].y), hy = fmax(q[0].y, q[2].y);
	struct mesh_tri t;
	struct mesh_ttri tt;

	if (!axis_rect(q) ||
	    (aa != RASTER_AA_NONE && (lx != floor(lx) || hx != floor(hx) || ly != floor(ly) ||
				      hy != floor(hy))))
		return 0;
	mesh_tri_planes(&t, vp);
	mesh_tex_setup(tx, &t, vp, false, &tt);

	const double d[4] = { tt.ux, tt.vx, tt.uy, tt.vy };

	if (tt.uy != 0 || tt.vx != 0 ||
	    !(tx->filter == RASTER_FILTER_NEAREST || tex_bilinear_at(tx, d)))
		return 0;

	struct raster_rect centres = { first_centre(lx, s->width), first_centre(ly, s->height),
				       first_centre(hx, s->width), first_centre(hy, s->height) };
	struct raster_rect box = raster_rect_intersect(raster_surface_box(s), centres);

	if (raster_rect_empty(box))
		return 1;

	int32_t nc = box.x1 - box.x0, nr = box.y1 - box.y0;

	if (raster_buf_reserve(&ctx->image, ((size_t)nc + (size_t)nr) * sizeof(struct tex_tap)))
		return raster_mem_error(&ctx->mem);

	struct tex_tap *col = ctx->image.data, *row = col + nc;
	const struct tex_level *l = &tx->lv[0];
	bool nearest = tx->filter == RASTER_FILTER_NEAREST;
	double u, vv;

	for (int32_t x = box.x0; x < box.x1; x++) {
		mesh_tex_plane(&tt, x + 0.5, box.y0 + 0.5, &u, &vv);
		col[x - box.x0] = axis_tap(nearest, u, l->w, tx->wrap_u);
	}
	for (int32_t y = box.y0; y < box.y1; y++) {
		mesh_tex_plane(&tt, box.x0 + 0.5, y + 0.5, &u, &vv);
		row[y - box.y0] = axis_tap(nearest, vv, l->h, tx->wrap_v);
	}
	for (int32_t y = box.y0; y < box.y1; y++) {
		uint32_t *dst = s->pixels + (size_t)y * (size_t)s->stride + box.x0;
		struct tex_tap ty = row[y - box.y0];
		const uint32_t *src = l->px + (size_t)ty.i0 * (size_t)l->stride;

		/* the row's texels a chunk at a time, blended together */
		for (int32_t i = 0; i < nc; i += IMAGE_CHUNK) {
			uint32_t texel[IMAGE_CHUNK];
			int32_t k = nc - i < IMAGE_CHUNK ? nc - i : IMAGE_CHUNK;

			for (int32_t j = 0; j < k; j++)
				texel[j] = nearest ? src[col[i + j].i0]
						   : tex_pack(tex_bilerp(l, col[i + j], ty));
			blend_op_pixels(dst + i, texel, NULL, k, op);
		}
	}
	return 1;
}

int image_draw(struct raster_ctx *ctx, struct raster_surface *s,
	       const struct raster_sampler *sampler, const struct raster_point q[4],
	       const struct raster_style *style)
{
	double w[4];
	int err = check(ctx, s, sampler, q, style, w);
	struct tex tx;

	if (err)
		return err < 0 ? err : 0; /* 1: a quad with no area draws nothing */
	if (raster_rect_empty(raster_surface_box(s)))
		return 0;
	if (draw_one_to_one(s, sampler->texture, q, style->blend))
		return 0;
	tex_init(&tx, sampler);
	err = draw_scaled(ctx, s, &tx, q, style->aa, style->blend);
	if (err)
		return err < 0 ? err : 0;
	return draw_mesh(ctx, s, sampler, q, w, style);
}
