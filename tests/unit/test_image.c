/* SPDX-License-Identifier: MIT */
/*
 * raster_draw_image. A quad in perspective against the projective map
 * solved here in double (the 8 x 8 system of the unit square's corners,
 * inverted per pixel centre), for nearest, bilinear and trilinear (its
 * level of detail from the exact Jacobian); max and mean errors printed.
 * The fast paths (texels 1:1 on whole pixels, scaled axis-aligned
 * rectangles) against the same quad drawn as the two-triangle textured
 * mesh raster.h describes, pixel for pixel, in every filter, wrap, aa
 * mode and operator that reaches them; that they were taken, by the
 * scratch they leave in a new context. The splash case: opaque texels
 * copied, translucent ones SRC_OVER within rounding. Clipped equals
 * unclipped then cropped; bad input refused with nothing drawn; huge,
 * tiny, sliver and far-away quads.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../image.h"
#include "raster.h"

static struct raster_ctx *ctx;

#define RNG_SEED 0x6a09e667f3bcc909ull
#include "../rng.h"

static uint32_t rnd_texel(bool opaque)
{
	uint32_t a = opaque ? 255 : (uint32_t)rnd_int(0, 255), p = a << 24;

	if (!opaque && rnd() < 0.2)
		return rnd() < 0.5 ? 0 : 0xff000000u | (uint32_t)rnd_int(0, 0xffffff);
	for (int sh = 0; sh < 24; sh += 8)
		p |= (uint32_t)rnd_int(0, (int)a) << sh;
	return p;
}

static double chan(uint32_t p, int k)
{
	return (double)(p >> (8 * k) & 0xff);
}

static bool valid_premul(uint32_t p)
{
	uint32_t a = p >> 24;

	return (p >> 16 & 0xff) <= a && (p >> 8 & 0xff) <= a && (p & 0xff) <= a;
}

/* A texture of its own texels, a stride past its width, with its mip levels. */
struct ttex {
	uint32_t *px, *mips;
	struct raster_texture t;
};

static struct ttex ttex_new(int w, int h, bool opaque)
{
	int stride = w + 1;
	struct ttex x = { .px = malloc(sizeof(uint32_t) * (size_t)stride * (size_t)h) };
	size_t n = raster_mipmap_bytes(w, h);

	for (int i = 0; i < stride * h; i++)
		x.px[i] = rnd_texel(opaque);
	x.t = (struct raster_texture){ x.px, w, h, stride, NULL, opaque };
	x.mips = malloc(n ? n : 1);
	CHECK(raster_mipmap_build(&x.t, x.mips, NULL) == 0, "mipmaps");
	x.t.mipmaps = x.mips;
	return x;
}

static void ttex_free(struct ttex *x)
{
	free(x->px);
	free(x->mips);
}

static void fill_random(struct img *im)
{
	for (int i = 0; i < im->s.stride * im->s.height; i++)
		im->px[i] = rnd_texel(false);
}

static struct raster_style style_of(enum raster_aa aa, enum raster_blend op)
{
	struct raster_style st = raster_style_default();

	st.aa = aa;
	st.blend = op;
	st.seed = 5;
	st.color = 0x80ff0000u; /* not used by images */
	return st;
}

/* The quad as raster.h's two-triangle textured mesh, affine (a rectangle's corner w's are equal). */
static int draw_as_mesh(struct raster_surface *s, const struct raster_sampler *sm,
			const struct raster_point q[4], const struct raster_style *style)
{
	static const double uv[4][2] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } };
	uint32_t idx[6] = { 0, 1, 2, 0, 2, 3 };
	struct raster_vertex v[4];
	struct raster_style st = *style;

	for (int i = 0; i < 4; i++)
		v[i] = (struct raster_vertex){ q[i].x, q[i].y, 0, 1, uv[i][0], uv[i][1], 0 };

	struct raster_mesh m = { v, 4, RASTER_VERTEX_UV, idx, 6, RASTER_TRIANGLES, sm };

	st.color = 0xffffffffu;
	return raster_draw_mesh(ctx, s, &m, &st, NULL, NULL);
}

/* ---- the reference: the projective map and the sampler ---- */

/*
 * The map of the unit square's corners (0,0) (1,0) (1,1) (0,1) onto q,
 * as the 3 x 3 matrix h (h[8] = 1), from the 8 x 8 system by Gaussian
 * elimination with partial pivoting; then its inverse.
 */
static void homography(const struct raster_point q[4], double inv[9])
{
	static const double sq[4][2] = { { 0, 0 }, { 1, 0 }, { 1, 1 }, { 0, 1 } };
	double a[8][9] = { { 0 } }, h[9];

	for (int i = 0; i < 4; i++) {
		double s = sq[i][0], t = sq[i][1], x = q[i].x, y = q[i].y;
		double r0[9] = { s, t, 1, 0, 0, 0, -x * s, -x * t, x };
		double r1[9] = { 0, 0, 0, s, t, 1, -y * s, -y * t, y };

		memcpy(a[2 * i], r0, sizeof(r0));
		memcpy(a[2 * i + 1], r1, sizeof(r1));
	}
	for (int c = 0; c < 8; c++) {
		int p = c;

		for (int r = c + 1; r < 8; r++)
			if (fabs(a[r][c]) > fabs(a[p][c]))
				p = r;
		for (int k = 0; k < 9; k++) {
			double t = a[c][k];

			a[c][k] = a[p][k], a[p][k] = t;
		}
		for (int r = 0; r < 8; r++) {
			if (r == c)
				continue;

			double f = a[r][c] / a[c][c];

			for (int k = c; k < 9; k++)
				a[r][k] -= f * a[c][k];
		}
	}
	for (int i = 0; i < 8; i++)
		h[i] = a[i][8] / a[i][i];
	h[8] = 1;

	double det = h[0] * (h[4] * h[8] - h[5] * h[7]) - h[1] * (h[3] * h[8] - h[5] * h[6]) +
		     h[2] * (h[3] * h[7] - h[4] * h[6]);

	inv[0] = (h[4] * h[8] - h[5] * h[7]) / det;
	inv[1] = (h[2] * h[7] - h[1] * h[8]) / det;
	inv[2] = (h[1] * h[5] - h[2] * h[4]) / det;
	inv[3] = (h[5] * h[6] - h[3] * h[8]) / det;
	inv[4] = (h[0] * h[8] - h[2] * h[6]) / det;
	inv[5] = (h[2] * h[3] - h[0] * h[5]) / det;
	inv[6] = (h[3] * h[7] - h[4] * h[6]) / det;
	inv[7] = (h[1] * h[6] - h[0] * h[7]) / det;
	inv[8] = (h[0] * h[4] - h[1] * h[3]) / det;
}

/* (s, t) at (x, y) and the Jacobian ds/dx, dt/dx, ds/dy, dt/dy. */
static void unmap(const double m[9], double x, double y, double *s, double *t, double jac[4])
{
	double d = m[6] * x + m[7] * y + m[8];

	*s = (m[0] * x + m[1] * y + m[2]) / d;
	*t = (m[3] * x + m[4] * y + m[5]) / d;
	jac[0] = (m[0] - *s * m[6]) / d;
	jac[1] = (m[3] - *t * m[6]) / d;
	jac[2] = (m[1] - *s * m[7]) / d;
	jac[3] = (m[4] - *t * m[7]) / d;
}

static int ref_wrap(double i, int n, enum raster_wrap w)
{
	if (w == RASTER_WRAP_CLAMP)
		return i < 0 ? 0 : i >= n ? n - 1 : (int)i;

	double p = w == RASTER_WRAP_REPEAT ? n : 2.0 * n, m = fmod(i, p);

	m = m < 0 ? m + p : m;
	return (int)(m < n ? m : 2.0 * n - 1 - m);
}

static void ref_level(const struct raster_texture *t, int k, int *w, int *h, const uint32_t **px,
		      int *stride)
{
	*w = t->width, *h = t->height, *px = t->pixels, *stride = t->stride;
	for (int i = 1; i <= k; i++) {
		if (i > 1)
			*px += (size_t)*w * (size_t)*h;
		else
			*px = t->mipmaps;
		*w = *w > 1 ? *w / 2 : 1;
		*h = *h > 1 ? *h / 2 : 1;
		*stride = *w;
	}
}

static void ref_bilinear(const struct raster_sampler *sm, int k, double u, double v, double out[4])
{
	int w, h, stride;
	const uint32_t *px;

	ref_level(sm->texture, k, &w, &h, &px, &stride);

	double x = u * w - 0.5, y = v * h - 0.5, fx = x - floor(x), fy = y - floor(y);
	int i0 = ref_wrap(floor(x), w, sm->wrap_u), i1 = ref_wrap(floor(x) + 1, w, sm->wrap_u);
	int j0 = ref_wrap(floor(y), h, sm->wrap_v), j1 = ref_wrap(floor(y) + 1, h, sm->wrap_v);

	for (int c = 0; c < 4; c++)
		out[c] = (1 - fx) * (1 - fy) * chan(px[j0 * stride + i0], c) +
			 fx * (1 - fy) * chan(px[j0 * stride + i1], c) +
			 (1 - fx) * fy * chan(px[j1 * stride + i0], c) + fx * fy * chan(px[j1 * stride + i1], c);
}

/* The sample raster.h defines; false for nearest within 1e-6 texel of a texel's edge. */
static bool ref_sample(const struct raster_sampler *sm, double u, double v, const double jac[4],
		       double out[4])
{
	const struct raster_texture *t = sm->texture;

	if (sm->filter == RASTER_FILTER_NEAREST) {
		double x = u * t->width, y = v * t->height;

		if (fabs(x - round(x)) < 1e-6 || fabs(y - round(y)) < 1e-6)
			return false;

		uint32_t p = t->pixels[ref_wrap(floor(y), t->height, sm->wrap_v) * t->stride +
				       ref_wrap(floor(x), t->width, sm->wrap_u)];

		for (int c = 0; c < 4; c++)
			out[c] = chan(p, c);
		return true;
	}

	double lod = log2(fmax(hypot(jac[0] * t->width, jac[1] * t->height),
			       hypot(jac[2] * t->width, jac[3] * t->height)));
	int last = 0;

	for (int w = t->width, h = t->height; w > 1 || h > 1; last++)
		w = w > 1 ? w / 2 : 1, h = h > 1 ? h / 2 : 1;
	if (sm->filter == RASTER_FILTER_BILINEAR || lod <= 0) {
		ref_bilinear(sm, 0, u, v, out);
	} else if (lod >= last) {
		ref_bilinear(sm, last, u, v, out);
	} else {
		double a[4], b[4], f = lod - floor(lod);

		ref_bilinear(sm, (int)floor(lod), u, v, a);
		ref_bilinear(sm, (int)floor(lod) + 1, u, v, b);
		for (int c = 0; c < 4; c++)
			out[c] = a[c] + f * (b[c] - a[c]);
	}
	return true;
}

/* The distance from (x, y) inside convex quad q to its nearest side; negative outside. */
static double inside_by(const struct raster_point q[4], double x, double y)
{
	double best = INFINITY, turn = 0;

	for (int i = 0; i < 4; i++) {
		struct raster_point a = q[i], b = q[(i + 1) & 3], c = q[(i + 2) & 3];

		turn += (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
	}
	for (int i = 0; i < 4; i++) {
		struct raster_point a = q[i], b = q[(i + 1) & 3];
		double cr = (b.x - a.x) * (y - a.y) - (b.y - a.y) * (x - a.x);

		best = fmin(best, (turn > 0 ? cr : -cr) / hypot(b.x - a.x, b.y - a.y));
	}
	return best;
}

/* A convex quad in perspective: a rectangle's corners moved by a random projective tilt. */
static void rnd_perspective_quad(struct raster_point q[4], double size)
{
	double cx = rnd_in(size * 0.4, size * 0.6), cy = rnd_in(size * 0.4, size * 0.6);
	double hw = rnd_in(0.15, 0.45) * size, hh = rnd_in(0.15, 0.45) * size;
	double ang = rnd_in(0, 6.283185307179586), tx = rnd_in(-0.8, 0.8) / size, ty = rnd_in(-0.8, 0.8) / size;
	static const double c[4][2] = { { -1, -1 }, { 1, -1 }, { 1, 1 }, { -1, 1 } };

	for (int i = 0; i < 4; i++) {
		double x = c[i][0] * hw, y = c[i][1] * hh, w = 1 + tx * x + ty * y;
		double rx = x * cos(ang) - y * sin(ang), ry = x * sin(ang) + y * cos(ang);

		q[i] = (struct raster_point){ cx + rx / w, cy + ry / w };
	}
}

/* ---- tests ---- */

/*
 * Pixel centres inside the quad (by more than 1/64 px, so the 1/256-px
 * snapping of its corners cannot move them out) against the exact
 * projective map and the reference sampler; centres outside by as much
 * are untouched.
 */
static void test_perspective_exact(void)
{
	static const char *names[] = { "nearest", "bilinear", "trilinear" };

	for (int f = 0; f < 3; f++) {
		double worst = 0, sum = 0;
		long n = 0, outside_drawn = 0;

		for (int iter = 0; iter < 40; iter++) {
			struct ttex x = ttex_new(rnd_int(2, 40), rnd_int(2, 40), iter & 1);
			struct raster_sampler sm = { &x.t, (enum raster_filter)f, (enum raster_wrap)(iter % 3),
						     (enum raster_wrap)((iter / 3) % 3) };
			struct img im = img_new(96, 96, 0);
			struct raster_style st = style_of(RASTER_AA_NONE, RASTER_BLEND_SRC_OVER);
			struct raster_point q[4];
			double inv[9];

			rnd_perspective_quad(q, 96);
			homography(q, inv);
			CHECK(raster_draw_image(ctx, &im.s, &sm, q, &st) == 0, "draw");
			for (int y = 0; y < 96; y++) {
				for (int xx = 0; xx < 96; xx++) {
					double cx = xx + 0.5, cy = y + 0.5, s, t, jac[4], ref[4];
					double in = inside_by(q, cx, cy);
					uint32_t p = px(&im, xx, y);

					if (in < -1.0 / 64) {
						outside_drawn += p != 0;
						continue;
					}
					if (in < 1.0 / 64)
						continue;
					unmap(inv, cx, cy, &s, &t, jac);
					if (!ref_sample(&sm, s, t, jac, ref))
						continue;
					for (int c = 0; c < 4; c++) {
						double e = fabs(chan(p, c) - ref[c]);

						worst = fmax(worst, e);
						sum += e;
					}
					n += 4;
				}
			}
			img_free(&im);
			ttex_free(&x);
		}
		printf("# perspective %s: %ld channels, error max %.4f mean %.4f (in 1/255)\n", names[f], n,
		       worst, sum / (double)n);
		/* raster.h's bound: 1/2 + 3/256, trilinear 2^-13 more */
		CHECK(worst <= 0.5 + 3.0 / 256 + 1.0 / 8192, "%s: off by %.4f", names[f], worst);
		CHECK(n > 100000, "%s: only %ld channels", names[f], n);
		CHECK(!outside_drawn, "%s: %ld pixels outside drawn", names[f], outside_drawn);
	}
}

/* Antialiased: the pixels fully inside have the aliased draw's colour; the rest are no brighter than it could be. */
static void test_perspective_antialiased(void)
{
	for (int iter = 0; iter < 20; iter++) {
		struct ttex x = ttex_new(rnd_int(2, 30), rnd_int(2, 30), true);
		struct raster_sampler sm = { &x.t, RASTER_FILTER_BILINEAR, RASTER_WRAP_CLAMP, RASTER_WRAP_CLAMP };
		struct img a = img_new(80, 80, 0), b = img_new(80, 80, 0);
		struct raster_style none = style_of(RASTER_AA_NONE, RASTER_BLEND_SRC_OVER);
		struct raster_style exact = style_of(RASTER_AA_EXACT, RASTER_BLEND_SRC_OVER);
		struct raster_point q[4];
		int diff = 0, partial = 0;

		rnd_perspective_quad(q, 80);
		CHECK(raster_draw_image(ctx, &a.s, &sm, q, &none) == 0, "aliased");
		CHECK(raster_draw_image(ctx, &b.s, &sm, q, &exact) == 0, "exact");
		for (int y = 0; y < 80; y++) {
			for (int xx = 0; xx < 80; xx++) {
				bool whole = true;

				for (int k = 0; k < 4; k++)
					whole = whole && inside_by(q, xx + (k & 1), y + (k >> 1)) > 1.0 / 64;
				if (whole)
					diff += px(&a, xx, y) != px(&b, xx, y);
				else
					partial += px(&b, xx, y) != 0;
			}
		}
		CHECK(!diff, "quad %d: %d whole pixels differ between aliased and exact", iter, diff);
		CHECK(partial > 0, "quad %d: no antialiased edge", iter);
		img_free(&a);
		img_free(&b);
		ttex_free(&x);
	}
}

static const enum raster_aa aa_modes[] = { RASTER_AA_NONE, RASTER_AA_EXACT, RASTER_AA_GRID4,
					   RASTER_AA_STOCHASTIC, RASTER_AA_ADAPTIVE, RASTER_AA_JITTER };

/*
 * A draw of q onto two copies of a random background: the image, and the
 * two-triangle mesh; whether they match. The image's scratch in a new
 * context goes to *bytes.
 */
static bool image_equals_mesh(const struct raster_sampler *sm, const struct raster_point q[4],
			      const struct raster_style *st, struct raster_rect clip, size_t *bytes)
{
	struct img a = img_new(64, 48, 0), b;
	struct raster_ctx *fresh = raster_ctx_create();
	bool same;

	fill_random(&a);
	b = img_new(64, 48, 0);
	memcpy(b.px, a.px, sizeof(uint32_t) * (size_t)a.s.stride * (size_t)a.s.height);
	a.s.clip = b.s.clip = clip;
	CHECK(raster_draw_image(fresh, &a.s, sm, q, st) == 0, "image");
	CHECK(draw_as_mesh(&b.s, sm, q, st) == 0, "mesh");
	*bytes = raster_ctx_bytes(fresh);
	same = img_same(&a, &b);
	raster_ctx_destroy(fresh);
	img_free(&a);
	img_free(&b);
	return same;
}

static struct raster_rect rnd_clip(void)
{
	if (rnd() < 0.5)
		return (struct raster_rect){ 0, 0, 64, 48 };

	struct raster_rect r = { rnd_int(-5, 40), rnd_int(-5, 30), 0, 0 };

	r.x1 = r.x0 + rnd_int(0, 50);
	r.y1 = r.y0 + rnd_int(0, 40);
	return r;
}

/*
 * Texels 1:1 on whole pixels: every filter samples texel centres there,
 * so the copy or the row blend must be the mesh's pixels, in every wrap,
 * aa mode and operator; the path takes no scratch at all.
 */
static void test_one_to_one_equals_mesh(void)
{
	static const int sizes[][2] = { { 1, 1 }, { 49, 3 }, { 1, 17 }, { 17, 1 }, { 7, 7 }, { 97, 13 },
					{ 20, 60 }, { 33, 31 } };
	int bad = 0, cases = 0, scratch = 0;

	for (int iter = 0; iter < 400; iter++) {
		const int *sz = sizes[iter % 8];
		struct ttex x = ttex_new(sz[0], sz[1], iter & 1);
		struct raster_sampler sm = { &x.t, (enum raster_filter)rnd_int(0, 2),
					     (enum raster_wrap)rnd_int(0, 2), (enum raster_wrap)rnd_int(0, 2) };
		struct raster_style st = style_of(aa_modes[iter % 6],
						  rnd() < 0.5 ? RASTER_BLEND_SRC_OVER : RASTER_BLEND_SRC);
		double x0 = rnd_int(-sz[0], 64), y0 = rnd_int(-sz[1], 48);
		struct raster_point q[4] = { { x0, y0 }, { x0 + sz[0], y0 }, { x0 + sz[0], y0 + sz[1] },
					     { x0, y0 + sz[1] } };
		size_t bytes;

		if (iter % 5 == 0)
			x.t.mipmaps = NULL;
		if (!image_equals_mesh(&sm, q, &st, rnd_clip(), &bytes) && bad++ < 5)
			CHECK(false, "%dx%d at %g,%g filter %d wrap %d %d aa %d op %d: image != mesh", sz[0],
			      sz[1], x0, y0, sm.filter, sm.wrap_u, sm.wrap_v, st.aa, st.blend);
		scratch += bytes != 0;
		cases++;
		ttex_free(&x);
	}
	CHECK(!bad, "%d of %d 1:1 images differ from the mesh", bad, cases);
	CHECK(!scratch, "%d of %d 1:1 images took scratch (not the 1:1 path)", scratch, cases);
}

/* A rectangle's edge: a whole pixel, a half, or anything (aliased only). */
static double rnd_edge(double lo, double hi, bool whole)
{
	double v = rnd_in(lo, hi);

	if (whole)
		return floor(v);
	switch (rnd_int(0, 3)) {
	case 0:
		return floor(v) + 0.5;
	case 1:
		return floor(v) + 1.0 / 512;	/* snaps to a half of 1/256 */
	default:
		return v;
	}
}

/*
 * Scaled axis-aligned rectangles, mirrored too: nearest, bilinear and a
 * magnifying trilinear, the mesh's pixels exactly, aliased with any edges
 * and antialiased with whole-pixel edges; only the column and row tables
 * as scratch. A minifying trilinear and fractional edges antialiased take
 * the mesh.
 */
static void test_scaled_rect_equals_mesh(void)
{
	int bad = 0, cases = 0, scratch = 0;

	for (int iter = 0; iter < 1500; iter++) {
		bool aliased = iter % 3 == 0;
		struct ttex x = ttex_new(rnd_int(1, 24), rnd_int(1, 24), iter & 4);
		enum raster_filter f = (enum raster_filter)rnd_int(0, 2);
		struct raster_sampler sm = { &x.t, f, (enum raster_wrap)rnd_int(0, 2),
					     (enum raster_wrap)rnd_int(0, 2) };
		struct raster_style st = style_of(aliased ? RASTER_AA_NONE : aa_modes[1 + iter % 5],
						  rnd() < 0.5 ? RASTER_BLEND_SRC_OVER : RASTER_BLEND_SRC);
		double xa = rnd_edge(-20, 70, !aliased), xb = rnd_edge(-20, 70, !aliased);
		double ya = rnd_edge(-20, 60, !aliased), yb = rnd_edge(-20, 60, !aliased);
		struct raster_point q[4] = { { xa, ya }, { xb, ya }, { xb, yb }, { xa, yb } };
		size_t bytes;
		bool minified = f == RASTER_FILTER_TRILINEAR &&
				(x.t.width > fabs(xb - xa) || x.t.height > fabs(yb - ya));

		if (xa == xb || ya == yb) {
			ttex_free(&x);
			continue;
		}
		if (f == RASTER_FILTER_TRILINEAR && iter % 4 == 0)
			x.t.mipmaps = NULL, minified = false;
		if (!image_equals_mesh(&sm, q, &st, rnd_clip(), &bytes) && bad++ < 5)
			CHECK(false, "%dx%d to %g,%g..%g,%g filter %d wrap %d %d aa %d: image != mesh",
			      x.t.width, x.t.height, xa, ya, xb, yb, f, sm.wrap_u, sm.wrap_v, st.aa);
		/* the tables take one buffer of 4096 bytes here; the mesh four or more */
		scratch += !minified && bytes > 4096;
		cases++;
		ttex_free(&x);
	}
	CHECK(!bad, "%d of %d scaled rectangles differ from the mesh", bad, cases);
	CHECK(!scratch, "%d of %d scaled rectangles took the mesh's path", scratch, cases);
}

/* The splash: an opaque texture 1:1 is copied; a translucent one is SRC_OVER'd within rounding. */
static void test_splash(void)
{
	for (int opaque = 0; opaque < 2; opaque++) {
		struct ttex x = ttex_new(50, 30, opaque);
		struct raster_sampler sm = { &x.t, RASTER_FILTER_BILINEAR, RASTER_WRAP_REPEAT, RASTER_WRAP_CLAMP };
		struct img im = img_new(64, 48, 0), before;
		struct raster_style st = style_of(RASTER_AA_EXACT, RASTER_BLEND_SRC_OVER);
		struct raster_point q[4] = { { 7, 9 }, { 57, 9 }, { 57, 39 }, { 7, 39 } };
		double worst = 0;
		int outside = 0;

		fill_random(&im);
		before = img_new(64, 48, 0);
		memcpy(before.px, im.px, sizeof(uint32_t) * (size_t)im.s.stride * 48);
		CHECK(raster_draw_image(ctx, &im.s, &sm, q, &st) == 0, "draw");
		for (int y = 0; y < 48; y++) {
			for (int xx = 0; xx < 64; xx++) {
				uint32_t got = px(&im, xx, y), d = px(&before, xx, y);

				if (xx < 7 || xx >= 57 || y < 9 || y >= 39) {
					outside += got != d;
					continue;
				}

				uint32_t t = x.px[(y - 9) * x.t.stride + (xx - 7)];
				double a = chan(t, 3) / 255;

				for (int c = 0; c < 4; c++)
					worst = fmax(worst, fabs(chan(got, c) - (chan(t, c) + chan(d, c) * (1 - a))));
				CHECK(valid_premul(got), "invalid pixel %08x", got);
			}
		}
		CHECK(!outside, "%d pixels outside changed", outside);
		CHECK(worst <= (opaque ? 0 : 0.5 + 1e-9), "%s: off by %.3f", opaque ? "opaque" : "translucent",
		      worst);
		img_free(&im);
		img_free(&before);
		ttex_free(&x);
	}
}

static int chan_diff(uint32_t a, uint32_t b)
{
	int worst = 0;

	for (int k = 0; k < 4; k++)
		worst = fmax(worst, fabs(chan(a, k) - chan(b, k)));
	return worst;
}

/*
 * Any quad drawn under a clip is the quad drawn unclipped, cropped to it,
 * and nothing outside the clip changes. Exactly for the fast paths, for
 * aliased draws and for clips of whole rows (bands); a general quad under
 * a clip of some columns, antialiased, within what the mesh allows there
 * (test_mesh: its supersampled coverage at the clip's sides samples an
 * outline cut to them).
 */
static void test_clip_equals_crop(void)
{
	static const int tol[RASTER_AA_COUNT] = { 0, 1, 128, 64, 32, 16, 64, 255, 255 };
	int bad = 0, exact = 0;

	for (int iter = 0; iter < 400; iter++) {
		struct ttex x = ttex_new(rnd_int(1, 20), rnd_int(1, 20), iter & 1);
		struct raster_sampler sm = { &x.t, (enum raster_filter)rnd_int(0, 2),
					     (enum raster_wrap)rnd_int(0, 2), (enum raster_wrap)rnd_int(0, 2) };
		struct raster_style st = style_of(aa_modes[iter % 6], RASTER_BLEND_SRC_OVER);
		struct img full = img_new(64, 48, 0), cut, keep;
		struct raster_rect clip = rnd_clip();
		struct raster_point q[4];
		int kind = iter % 3;

		if ((iter / 3) % 2)
			clip.x0 = 0, clip.x1 = 64;
		if (kind == 0) {
			rnd_perspective_quad(q, 60);
		} else {
			double x0 = rnd_int(-10, 60), y0 = rnd_int(-10, 40);
			double w = kind == 1 ? x.t.width : rnd_int(1, 40), h = kind == 1 ? x.t.height : rnd_int(1, 40);

			q[0] = (struct raster_point){ x0, y0 }, q[1] = (struct raster_point){ x0 + w, y0 };
			q[2] = (struct raster_point){ x0 + w, y0 + h }, q[3] = (struct raster_point){ x0, y0 + h };
		}
		fill_random(&full);
		cut = img_new(64, 48, 0);
		keep = img_new(64, 48, 0);
		memcpy(cut.px, full.px, sizeof(uint32_t) * (size_t)full.s.stride * 48);
		memcpy(keep.px, full.px, sizeof(uint32_t) * (size_t)full.s.stride * 48);
		cut.s.clip = clip;
		CHECK(raster_draw_image(ctx, &full.s, &sm, q, &st) == 0, "unclipped");
		CHECK(raster_draw_image(ctx, &cut.s, &sm, q, &st) == 0, "clipped");

		bool band = clip.x0 <= 0 && clip.x1 >= 64;
		int allowed = kind || band || st.aa == RASTER_AA_NONE ? 0 : tol[st.aa];

		exact += !allowed;
		for (int y = 0; y < 48; y++) {
			for (int xx = 0; xx < 64 + 3; xx++) {
				bool in = xx < 64 && xx >= clip.x0 && xx < clip.x1 && y >= clip.y0 && y < clip.y1;
				uint32_t want = in ? px(&full, xx, y) : px(&keep, xx, y);
				int d = chan_diff(px(&cut, xx, y), want);

				if ((in ? d > allowed : d != 0) && bad++ < 5)
					CHECK(false, "quad %d (aa %d) pixel %d,%d: %08x, not %08x", iter, st.aa, xx,
					      y, px(&cut, xx, y), want);
			}
		}
		img_free(&full);
		img_free(&cut);
		img_free(&keep);
		ttex_free(&x);
	}
	CHECK(!bad, "%d pixels differ", bad);
	CHECK(exact > 250, "only %d exact cases", exact);
}

static void test_bad_input(void)
{
	uint32_t texels[4] = { ~0u, ~0u, ~0u, ~0u };
	struct raster_texture good_t = { texels, 2, 2, 2, NULL, true }, t = good_t;
	struct raster_sampler good = { &good_t, RASTER_FILTER_BILINEAR, RASTER_WRAP_CLAMP,
				       RASTER_WRAP_CLAMP }, sm = good;
	struct raster_point ok[4] = { { 2, 2 }, { 30, 3 }, { 28, 29 }, { 4, 27 } }, q[4];
	struct img im = img_new(32, 32, 0xff000000u), z = img_new(32, 32, 0xff000000u);
	struct raster_style st = style_of(RASTER_AA_EXACT, RASTER_BLEND_SRC_OVER), bst;
	int n = 0;

#define BAD(expr, why) do { \
		int e_ = (expr); \
		CHECK(e_ == -EINVAL, "%s: %d, not -EINVAL", why, e_); \
		n++; \
	} while (0)
#define QUAD(a, b, c, d, why) do { \
		struct raster_point p_[4] = { a, b, c, d }; \
		BAD(raster_draw_image(ctx, &im.s, &good, p_, &st), why); \
	} while (0)
#define P(x, y) ((struct raster_point){ x, y })
	BAD(raster_draw_image(NULL, &im.s, &good, ok, &st), "no context");
	BAD(raster_draw_image(ctx, NULL, &good, ok, &st), "no surface");
	BAD(raster_draw_image(ctx, &im.s, NULL, ok, &st), "no sampler");
	BAD(raster_draw_image(ctx, &im.s, &good, NULL, &st), "no quad");
	BAD(raster_draw_image(ctx, &im.s, &good, ok, NULL), "no style");
	sm.texture = NULL;
	BAD(raster_draw_image(ctx, &im.s, &sm, ok, &st), "no texture");
	sm.texture = &t, t.pixels = NULL;
	BAD(raster_draw_image(ctx, &im.s, &sm, ok, &st), "no texels");
	t = good_t, t.width = 0;
	BAD(raster_draw_image(ctx, &im.s, &sm, ok, &st), "width 0");
	t = good_t, t.stride = 1;
	BAD(raster_draw_image(ctx, &im.s, &sm, ok, &st), "stride below the width");
	t = good_t, t.height = RASTER_MAX_DIM + 1;
	BAD(raster_draw_image(ctx, &im.s, &sm, ok, &st), "too high");
	t = good_t, sm.filter = RASTER_FILTER_COUNT;
	BAD(raster_draw_image(ctx, &im.s, &sm, ok, &st), "an unknown filter");
	sm = good, sm.wrap_u = RASTER_WRAP_COUNT;
	BAD(raster_draw_image(ctx, &im.s, &sm, ok, &st), "an unknown u wrap");
	sm = good, sm.wrap_v = (enum raster_wrap)99;
	BAD(raster_draw_image(ctx, &im.s, &sm, ok, &st), "an unknown v wrap");
	bst = st, bst.aa = RASTER_AA_COUNT;
	BAD(raster_draw_image(ctx, &im.s, &good, ok, &bst), "an unknown aa mode");
	for (int i = 0; i < 8; i++) {
		static const double bad[] = { NAN, INFINITY, -INFINITY };

		for (int k = 0; k < 3; k++) {
			memcpy(q, ok, sizeof(q));
			if (i & 1)
				q[i / 2].y = bad[k];
			else
				q[i / 2].x = bad[k];
			BAD(raster_draw_image(ctx, &im.s, &good, q, &st), "a corner not finite");
		}
	}
	QUAD(P(2, 2), P(28, 29), P(30, 3), P(4, 27), "corners out of order (a bow tie)");
	QUAD(P(2, 2), P(30, 3), P(10, 10), P(4, 27), "not convex (a dart)");
	QUAD(P(2, 2), P(16, 2), P(30, 2), P(16, 20), "three corners in a line");
	QUAD(P(2, 2), P(30, 2), P(30, 2), P(4, 27), "two corners the same");
	/* no area at all: nothing drawn, and no error (a rectangle of width 0) */
	CHECK(raster_draw_image(ctx, &im.s, &good,
				(struct raster_point[4]){ P(5, 5), P(5, 5), P(5, 5), P(5, 5) }, &st) == 0,
	      "one point");
	CHECK(raster_draw_image(ctx, &im.s, &good,
				(struct raster_point[4]){ P(2, 2), P(30, 2), P(30, 2), P(2, 2) }, &st) == 0,
	      "no height");
	CHECK(raster_draw_image(ctx, &im.s, &good,
				(struct raster_point[4]){ P(7, 2), P(7, 2), P(7, 9), P(7, 9) }, &st) == 0,
	      "no width");
	QUAD(P(0, 0), P(10, 0), P(0, 10), P(10, 10), "a rectangle's corners crossed");
#undef BAD
#undef QUAD
#undef P
	CHECK(img_same(&im, &z), "refused and empty images drew");
	CHECK(n == 43, "%d cases", n);

	/* either turn of the corners is in order; a rectangle too */
	struct raster_point rev[4] = { ok[3], ok[2], ok[1], ok[0] };

	CHECK(raster_draw_image(ctx, &im.s, &good, rev, &st) == 0, "counter-clockwise corners");
	CHECK(raster_draw_image(ctx, &im.s, &good, ok, &st) == 0, "clockwise corners");
	CHECK(!img_same(&im, &z), "the good quads drew nothing");
	img_free(&im);
	img_free(&z);
}

/*
 * Huge, tiny, sliver and far-away quads: 0 or (degenerate once in double)
 * -EINVAL, never a crash; pixels stay premultiplied and nothing outside
 * the clip changes.
 */
static void test_extreme_quads(void)
{
	struct ttex x = ttex_new(5, 3, false);
	int refused = 0, drawn = 0;

	for (int iter = 0; iter < 600; iter++) {
		struct raster_sampler sm = { &x.t, (enum raster_filter)(iter % 3), (enum raster_wrap)(iter % 3),
					     (enum raster_wrap)((iter / 3) % 3) };
		struct raster_style st = style_of(aa_modes[iter % 6], RASTER_BLEND_SRC_OVER);
		struct img im = img_new(40, 30, 0), keep;
		struct raster_rect clip = { 3, 4, 35, 26 };
		double scale = ldexp(1.0, rnd_int(-1000, 1000)), cx = rnd_in(-1, 1) * ldexp(1.0, rnd_int(0, 1000));
		struct raster_point q[4];
		int kind = iter % 4, ret;

		if (kind == 0) {	/* any scale about any centre */
			rnd_perspective_quad(q, 1);
			for (int i = 0; i < 4; i++)
				q[i] = (struct raster_point){ cx + (q[i].x - 0.5) * scale, 15 + (q[i].y - 0.5) * scale };
		} else if (kind == 1) {	/* a sliver across the surface */
			double t = ldexp(1.0, rnd_int(-60, 0));

			q[0] = (struct raster_point){ -5, 10 }, q[1] = (struct raster_point){ 45, 12 };
			q[2] = (struct raster_point){ 45, 12 + t }, q[3] = (struct raster_point){ -5, 10 + t * rnd() };
		} else if (kind == 2) {	/* a huge rectangle or one far away */
			double a = rnd() < 0.5 ? -1e300 : rnd_in(-1e9, 1e9), b = rnd() < 0.5 ? 1e300 : a + rnd_in(1, 1e6);

			q[0] = (struct raster_point){ a, a }, q[1] = (struct raster_point){ b, a };
			q[2] = (struct raster_point){ b, b }, q[3] = (struct raster_point){ a, b };
		} else {		/* a near-degenerate perspective: one corner almost on a side */
			double e = ldexp(1.0, rnd_int(-50, -1));

			q[0] = (struct raster_point){ 2, 2 }, q[1] = (struct raster_point){ 38, 2 };
			q[2] = (struct raster_point){ 38, 28 }, q[3] = (struct raster_point){ 20 - e, 15 + e };
		}
		fill_random(&im);
		keep = img_new(40, 30, 0);
		memcpy(keep.px, im.px, sizeof(uint32_t) * (size_t)im.s.stride * 30);
		im.s.clip = clip;
		ret = raster_draw_image(ctx, &im.s, &sm, q, &st);
		CHECK(ret == 0 || ret == -EINVAL, "kind %d: %d", kind, ret);
		refused += ret == -EINVAL;
		drawn += ret == 0 && !img_same(&im, &keep);

		int bad = 0;

		for (int y = 0; y < 30; y++)
			for (int xx = 0; xx < 43; xx++) {
				bool in = xx < 40 && xx >= clip.x0 && xx < clip.x1 && y >= clip.y0 && y < clip.y1;

				bad += !valid_premul(px(&im, xx, y)) ||
				       (!in && px(&im, xx, y) != px(&keep, xx, y)) ||
				       (ret && px(&im, xx, y) != px(&keep, xx, y));
			}
		CHECK(!bad, "kind %d: %d bad pixels", kind, bad);
		img_free(&im);
		img_free(&keep);
	}
	printf("# 600 extreme quads: %d drew, %d refused as degenerate in double\n", drawn, refused);
	CHECK(drawn > 100, "only %d drew", drawn);
	ttex_free(&x);
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_perspective_exact);
	RUN(test_perspective_antialiased);
	RUN(test_one_to_one_equals_mesh);
	RUN(test_scaled_rect_equals_mesh);
	RUN(test_splash);
	RUN(test_clip_equals_crop);
	RUN(test_bad_input);
	RUN(test_extreme_quads);
	raster_ctx_destroy(ctx);
	return check_done();
}
