/* SPDX-License-Identifier: MIT */
/*
 * Textures (raster.h's Textures section) and textured meshes. Against
 * double-precision references written here from raster.h's words:
 * nearest, bilinear and trilinear samples (texture.h's tex_sample, a
 * private entry point) in every wrap mode, near, negative and far
 * coordinates included; mip levels against an area-weighted box filter
 * of the level below (odd sizes, 1 x N), and a partial rebuild against a
 * full one. Textured meshes: a white texture draws the untextured mesh,
 * bit for bit; u, v (perspective-correct with W) against barycentric
 * interpolation in double, read back through a texture holding its own
 * coordinates; trilinear's level of detail against the exact derivatives;
 * bad samplers refused with nothing drawn. Bilinear's integer arithmetic
 * at its worst texels and fractions; a triangle's rows (two pixels at a
 * time without W) against its samples one by one, bit for bit, rounding
 * ties included; drawn affine meshes (turned squares, random triangles)
 * against the reference, within raster.h's bound.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../image.h"
#include "mesh.h"
#include "raster.h"
#include "texture.h"

/*
 * raster.h's bound on a sample beyond the rounding to 8 bits, in 1/255:
 * 2/256 of integer lerps and 255 / 2^17 per axis of coordinates rounded to
 * 1/65536 texel; trilinear's blend of two levels in single precision adds
 * 2^-13.
 */
#define BILINEAR_SLACK (3.0 / 256)
#define TRILINEAR_SLACK (3.0 / 256 + 1.0 / 8192)

static struct raster_ctx *ctx;

#define RNG_SEED 0x2545f4914f6cdd1dull
#include "../rng.h"

/* A random premultiplied texel; opaque when asked. */
static uint32_t rnd_texel(bool opaque)
{
	uint32_t a = opaque ? 255 : (uint32_t)rnd_int(0, 255), p = a << 24;

	for (int sh = 0; sh < 24; sh += 8)
		p |= (uint32_t)rnd_int(0, (int)a) << sh;
	return p;
}

static double chan(uint32_t p, int k)
{
	return (double)(p >> (8 * k) & 0xff);
}

/* A texture of its own texels, a stride past its width. */
struct ttex {
	uint32_t *px, *mips;
	struct raster_texture t;
};

static struct ttex ttex_new(int w, int h, bool opaque)
{
	int stride = w + 2;
	struct ttex x = { .px = malloc(sizeof(uint32_t) * (size_t)stride * (size_t)h) };

	for (int i = 0; i < stride * h; i++)
		x.px[i] = rnd_texel(opaque);
	x.t = (struct raster_texture){ x.px, w, h, stride, NULL, opaque };
	return x;
}

static void ttex_mips(struct ttex *x)
{
	size_t n = raster_mipmap_bytes(x->t.width, x->t.height);

	x->mips = malloc(n ? n : 1);
	CHECK(raster_mipmap_build(&x->t, x->mips, NULL) == 0, "mipmaps");
	x->t.mipmaps = x->mips;
}

static void ttex_free(struct ttex *x)
{
	free(x->px);
	free(x->mips);
}

/* ---- the reference ---- */

/* Level k of a w x h texture: its size and where it starts in the mipmaps (in texels). */
static void ref_level(int w, int h, int k, int *lw, int *lh, size_t *at)
{
	*at = 0;
	*lw = w, *lh = h;
	for (int i = 1; i <= k; i++) {
		*lw = w >> i > 0 ? w >> i : 1;
		*lh = h >> i > 0 ? h >> i : 1;
		if (i < k)
			*at += (size_t)*lw * (size_t)*lh;
	}
}

static int ref_levels(int w, int h)
{
	int n = 1;

	while (w >> (n - 1) > 1 || h >> (n - 1) > 1)
		n++;
	return n;
}

/* Texel (i, j) of level k of t, read straight from raster.h's layout. */
static uint32_t ref_texel(const struct raster_texture *t, int k, int i, int j)
{
	int lw, lh;
	size_t at;

	if (k == 0)
		return t->pixels[(size_t)j * (size_t)t->stride + (size_t)i];
	ref_level(t->width, t->height, k, &lw, &lh, &at);
	return t->mipmaps[at + (size_t)j * (size_t)lw + (size_t)i];
}

/* Integer texel index i (a double) on an axis of n texels under the wrap. */
static int ref_wrap(double i, int n, enum raster_wrap w)
{
	if (w == RASTER_WRAP_CLAMP)
		return i < 0 ? 0 : i >= n ? n - 1 : (int)i;
	if (w == RASTER_WRAP_REPEAT) {
		double m = fmod(i, n);

		return (int)(m < 0 ? m + n : m);
	}
	double m = fmod(i, 2.0 * n);

	m = m < 0 ? m + 2.0 * n : m;
	return (int)(m < n ? m : 2.0 * n - 1 - m);
}

static void ref_nearest(const struct raster_sampler *s, int k, double u, double v, double out[4])
{
	int lw, lh;
	size_t at;

	ref_level(s->texture->width, s->texture->height, k, &lw, &lh, &at);

	uint32_t p = ref_texel(s->texture, k, ref_wrap(floor(u * lw), lw, s->wrap_u),
			       ref_wrap(floor(v * lh), lh, s->wrap_v));

	for (int c = 0; c < 4; c++)
		out[c] = chan(p, c);
}

/* Bilinear on level k: the four texel centres around (u, v), centres at (i + 1/2) / n. */
static void ref_bilinear(const struct raster_sampler *s, int k, double u, double v, double out[4])
{
	int lw, lh;
	size_t at;

	ref_level(s->texture->width, s->texture->height, k, &lw, &lh, &at);

	double x = u * lw - 0.5, y = v * lh - 0.5, fx = x - floor(x), fy = y - floor(y);
	int i0 = ref_wrap(floor(x), lw, s->wrap_u), i1 = ref_wrap(floor(x) + 1, lw, s->wrap_u);
	int j0 = ref_wrap(floor(y), lh, s->wrap_v), j1 = ref_wrap(floor(y) + 1, lh, s->wrap_v);

	for (int c = 0; c < 4; c++)
		out[c] = (1 - fx) * (1 - fy) * chan(ref_texel(s->texture, k, i0, j0), c) +
			 fx * (1 - fy) * chan(ref_texel(s->texture, k, i1, j0), c) +
			 (1 - fx) * fy * chan(ref_texel(s->texture, k, i0, j1), c) +
			 fx * fy * chan(ref_texel(s->texture, k, i1, j1), c);
}

/* The documented rule; d as tex_sample takes it: du/dx, dv/dx, du/dy, dv/dy. */
static void ref_sample(const struct raster_sampler *s, double u, double v, const double d[4],
		       double out[4])
{
	const struct raster_texture *t = s->texture;

	if (s->filter == RASTER_FILTER_NEAREST) {
		ref_nearest(s, 0, u, v, out);
		return;
	}
	if (s->filter == RASTER_FILTER_BILINEAR || !t->mipmaps) {
		ref_bilinear(s, 0, u, v, out);
		return;
	}

	double rx = hypot(d[0] * t->width, d[1] * t->height);
	double ry = hypot(d[2] * t->width, d[3] * t->height);
	double lod = log2(fmax(rx, ry));
	int last = ref_levels(t->width, t->height) - 1;

	if (lod <= 0) {
		ref_bilinear(s, 0, u, v, out);
	} else if (lod >= last) {
		ref_bilinear(s, last, u, v, out);
	} else {
		double a[4], b[4], f = lod - floor(lod);

		ref_bilinear(s, (int)floor(lod), u, v, a);
		ref_bilinear(s, (int)floor(lod) + 1, u, v, b);
		for (int c = 0; c < 4; c++)
			out[c] = a[c] + f * (b[c] - a[c]);
	}
}

/* The largest channel difference of p from the reference. */
static double off_by(uint32_t p, const double ref[4])
{
	double worst = 0;

	for (int c = 0; c < 4; c++)
		worst = fmax(worst, fabs(chan(p, c) - ref[c]));
	return worst;
}

static bool valid_premul(uint32_t p)
{
	uint32_t a = p >> 24;

	return (p >> 16 & 0xff) <= a && (p >> 8 & 0xff) <= a && (p & 0xff) <= a;
}

/* ---- checks and sizes ---- */

static void test_texture_check(void)
{
	uint32_t texels[12] = { 0 };
	struct raster_texture good = { texels, 3, 4, 3, NULL, false }, t;

	CHECK(raster_texture_check(&good) == 0, "a good texture");
	CHECK(raster_texture_check(NULL) == -EINVAL, "NULL");
	t = good, t.pixels = NULL;
	CHECK(raster_texture_check(&t) == -EINVAL, "no pixels");
	t = good, t.width = 0;
	CHECK(raster_texture_check(&t) == -EINVAL, "width 0");
	t = good, t.height = -1;
	CHECK(raster_texture_check(&t) == -EINVAL, "height -1");
	t = good, t.width = RASTER_MAX_DIM + 1, t.stride = t.width;
	CHECK(raster_texture_check(&t) == -EINVAL, "too wide");
	t = good, t.height = RASTER_MAX_DIM + 1;
	CHECK(raster_texture_check(&t) == -EINVAL, "too high");
	t = good, t.stride = 2;
	CHECK(raster_texture_check(&t) == -EINVAL, "stride below the width");
	t = good, t.width = RASTER_MAX_DIM, t.height = RASTER_MAX_DIM, t.stride = RASTER_MAX_DIM;
	CHECK(raster_texture_check(&t) == 0, "the largest");
}

static void test_mipmap_bytes(void)
{
	static const int sizes[][2] = { { 1, 1 }, { 2, 1 }, { 1, 2 }, { 3, 3 }, { 5, 1 }, { 1, 7 },
					{ 64, 64 }, { 640, 480 }, { 1920, 1080 }, { 16384, 1 },
					{ 16384, 16384 }, { 13, 1000 } };

	for (size_t i = 0; i < sizeof(sizes) / sizeof(sizes[0]); i++) {
		int w = sizes[i][0], h = sizes[i][1], lw = w, lh = h;
		size_t at, sum = 0;

		for (int k = 1; k < ref_levels(w, h); k++) {
			ref_level(w, h, k, &lw, &lh, &at);
			sum += (size_t)lw * (size_t)lh;
		}
		CHECK(lw == 1 && lh == 1, "%dx%d: the last level is %dx%d", w, h, lw, lh);
		CHECK(raster_mipmap_bytes(w, h) == 4 * sum, "%dx%d: %zu bytes, not %zu", w, h,
		      raster_mipmap_bytes(w, h), 4 * sum);
	}
	CHECK(raster_mipmap_bytes(1, 1) == 0, "1x1 has no mip levels");
	CHECK(raster_mipmap_bytes(0, 5) == 0 && raster_mipmap_bytes(5, -1) == 0 &&
		      raster_mipmap_bytes(RASTER_MAX_DIM + 1, 1) == 0,
	      "bad sizes have none");
}

/* ---- mip levels ---- */

/* The overlap of [a, b) and [c, d). */
static double overlap(double a, double b, double c, double d)
{
	return fmax(0.0, fmin(b, d) - fmax(a, c));
}

/*
 * Every texel of levels 1 .. against the area-weighted mean of the texels
 * of the level below that its square covers (texel i of an axis of n
 * halved to m covering [i n / m, (i + 1) n / m)), rounded to nearest,
 * halves up.
 */
static double check_levels(const struct raster_texture *t)
{
	double worst = 0;

	for (int k = 1; k < ref_levels(t->width, t->height); k++) {
		int sw, sh, dw, dh;
		size_t at;

		ref_level(t->width, t->height, k - 1, &sw, &sh, &at);
		ref_level(t->width, t->height, k, &dw, &dh, &at);
		for (int j = 0; j < dh; j++) {
			for (int i = 0; i < dw; i++) {
				double x0 = (double)i * sw / dw, x1 = (double)(i + 1) * sw / dw;
				double y0 = (double)j * sh / dh, y1 = (double)(j + 1) * sh / dh;
				double m[4] = { 0, 0, 0, 0 }, area = 0;

				for (int b = (int)y0; b < sh && b < y1; b++) {
					for (int a = (int)x0; a < sw && a < x1; a++) {
						double wt = overlap(x0, x1, a, a + 1) * overlap(y0, y1, b, b + 1);
						uint32_t p = ref_texel(t, k - 1, a, b);

						for (int c = 0; c < 4; c++)
							m[c] += wt * chan(p, c);
						area += wt;
					}
				}
				for (int c = 0; c < 4; c++)
					m[c] /= area;

				uint32_t got = ref_texel(t, k, i, j);
				bool nearest = true;

				/* a mean is a ratio of integers over at most 2^28: a half is exact, or 2^-29 away */
				for (int c = 0; c < 4; c++)
					nearest = nearest && chan(got, c) == floor(m[c] + 0.5 + 1e-10);
				worst = fmax(worst, off_by(got, m));
				CHECK(nearest && valid_premul(got),
				      "%dx%d level %d texel %d,%d: %08x, mean %.3f %.3f %.3f %.3f", t->width,
				      t->height, k, i, j, got, m[0], m[1], m[2], m[3]);
			}
		}
	}
	return worst;
}

static void test_mip_levels(void)
{
	static const int sizes[][2] = { { 1, 1 }, { 2, 2 },  { 3, 3 },	{ 5, 1 },  { 1, 9 },
					{ 1, 2 }, { 7, 5 },  { 13, 1 }, { 2, 17 }, { 33, 31 },
					{ 64, 64 }, { 100, 3 }, { 129, 65 } };
	double worst = 0;

	for (size_t i = 0; i < sizeof(sizes) / sizeof(sizes[0]); i++) {
		struct ttex x = ttex_new(sizes[i][0], sizes[i][1], i & 1);

		ttex_mips(&x);
		worst = fmax(worst, check_levels(&x.t));
		ttex_free(&x);
	}
	printf("# mip texels: at most %.3f from the box filter's mean\n", worst);

	/* premultiplied texels stay premultiplied; an opaque texture stays opaque */
	struct ttex x = ttex_new(37, 23, true);
	int lw, lh;
	size_t at, n;
	bool opaque = true;

	ttex_mips(&x);
	ref_level(37, 23, ref_levels(37, 23) - 1, &lw, &lh, &at);
	n = at + (size_t)lw * (size_t)lh;
	for (size_t k = 0; k < n; k++)
		opaque = opaque && x.mips[k] >> 24 == 255;
	CHECK(opaque, "an opaque texture's levels are opaque");
	ttex_free(&x);
}

static void test_mip_bad_input(void)
{
	uint32_t texels[4] = { 0 }, mem[4] = { 1, 2, 3, 4 };
	struct raster_texture t = { texels, 2, 2, 2, NULL, false }, one = { texels, 1, 1, 1, NULL, false };

	CHECK(raster_mipmap_build(NULL, mem, NULL) == -EINVAL, "no texture");
	CHECK(raster_mipmap_build(&t, NULL, NULL) == -EINVAL, "no memory");
	CHECK(raster_mipmap_build(&one, NULL, NULL) == 0, "1x1 needs no memory");
	t.stride = 1;
	CHECK(raster_mipmap_build(&t, mem, NULL) == -EINVAL, "a bad texture");
	CHECK(mem[0] == 1 && mem[1] == 2, "a refused build wrote");
}

/*
 * A texture changed in part: rebuilding over the dirty rectangle alone
 * equals rebuilding all of it; a dirty rectangle past the texture is
 * cut to it, an empty one rebuilds nothing.
 */
static void test_mip_partial_rebuild(void)
{
	for (int iter = 0; iter < 300; iter++) {
		int w = rnd_int(1, 70), h = rnd_int(1, 70);
		struct ttex x = ttex_new(w, h, false);
		size_t bytes = raster_mipmap_bytes(w, h), n = bytes / 4;
		uint32_t *part = malloc(bytes + 4), *full = malloc(bytes + 4);
		struct raster_rect d = { rnd_int(-3, w), rnd_int(-3, h), 0, 0 };

		d.x1 = d.x0 + rnd_int(0, w + 3);
		d.y1 = d.y0 + rnd_int(0, h + 3);
		CHECK(raster_mipmap_build(&x.t, part, NULL) == 0, "first build");
		for (int j = d.y0 < 0 ? 0 : d.y0; j < d.y1 && j < h; j++)
			for (int i = d.x0 < 0 ? 0 : d.x0; i < d.x1 && i < w; i++)
				x.px[(size_t)j * (size_t)x.t.stride + (size_t)i] = rnd_texel(false);
		part[n] = full[n] = 0xdeadbeef;
		CHECK(raster_mipmap_build(&x.t, part, &d) == 0, "partial build");
		CHECK(raster_mipmap_build(&x.t, full, NULL) == 0, "full build");
		CHECK(!memcmp(part, full, bytes), "%dx%d, dirty %d,%d..%d,%d: partial != full", w, h,
		      d.x0, d.y0, d.x1, d.y1);
		CHECK(part[n] == 0xdeadbeef && full[n] == 0xdeadbeef, "wrote past the levels");
		free(part);
		free(full);
		ttex_free(&x);
	}

	/* an empty dirty rectangle leaves the levels as they were */
	struct ttex x = ttex_new(9, 9, false);
	size_t bytes = raster_mipmap_bytes(9, 9);
	uint32_t *mem = malloc(bytes), *copy = malloc(bytes);
	struct raster_rect empty = { 4, 4, 4, 9 }, outside = { 20, 20, 30, 30 };

	CHECK(raster_mipmap_build(&x.t, mem, NULL) == 0, "build");
	memcpy(copy, mem, bytes);
	x.px[0] ^= 0xffu;
	CHECK(raster_mipmap_build(&x.t, mem, &empty) == 0 && !memcmp(mem, copy, bytes),
	      "an empty dirty rectangle rebuilt");
	CHECK(raster_mipmap_build(&x.t, mem, &outside) == 0 && !memcmp(mem, copy, bytes),
	      "a dirty rectangle outside rebuilt");
	free(mem);
	free(copy);
	ttex_free(&x);
}

/* ---- samples ---- */

/* A coordinate: near the texture, past it, negative, far, at texel edges and centres. */
static double rnd_coord(int n)
{
	switch (rnd_int(0, 7)) {
	case 0:
		return rnd_in(-3, 4);
	case 1:
		return rnd_int(-40, 40) / (double)n;				/* texel edges */
	case 2:
		return (rnd_int(-40, 40) + 0.5) / (double)n;			/* texel centres */
	case 3:
		return rnd_in(-1e6, 1e6);
	case 4:
		return (rnd() < 0.5 ? -1 : 1) * (ldexp(1.0, rnd_int(30, 45)) + rnd());	/* past 2^30 texels */
	case 5:
		return (rnd() < 0.5 ? -1 : 1) * ldexp(rnd_in(1, 2), rnd_int(50, 1000));
	case 6:
		return rnd_in(-1, 1) * 1e-300;
	default:
		return rnd_in(0, 1);
	}
}

static void test_nearest_and_bilinear(void)
{
	double worst = 0;
	int n = 0;

	for (int iter = 0; iter < 400; iter++) {
		struct ttex x = ttex_new(rnd_int(1, 9), rnd_int(1, 9), false);
		struct raster_sampler s = { &x.t, (enum raster_filter)rnd_int(0, 1),
					    (enum raster_wrap)rnd_int(0, 2), (enum raster_wrap)rnd_int(0, 2) };
		struct tex t;

		tex_init(&t, &s);
		for (int k = 0; k < 200; k++) {
			double u = rnd_coord(x.t.width), v = rnd_coord(x.t.height), ref[4];
			uint32_t got = tex_sample(&t, u, v, NULL);

			ref_sample(&s, u, v, NULL, ref);
			worst = fmax(worst, off_by(got, ref));
			n++;
			CHECK(off_by(got, ref) <= 0.5 + BILINEAR_SLACK && valid_premul(got),
			      "%dx%d filter %d wrap %d %d at (%.17g, %.17g): %08x, off by %.3f",
			      x.t.width, x.t.height, s.filter, s.wrap_u, s.wrap_v, u, v, got,
			      off_by(got, ref));
		}
		ttex_free(&x);
	}
	printf("# %d nearest and bilinear samples: at most %.4f from the reference\n", n, worst);
}

/* Specific wraps at once: a 3 x 1 texture along u. */
static void test_wrap_modes(void)
{
	uint32_t texels[3] = { 0xff000001u, 0xff000002u, 0xff000003u };
	struct raster_texture tx = { texels, 3, 1, 3, NULL, true };
	/* u at texel centres -4.5 .. 4.5 texels: which texel each mode gives */
	static const int clamp[] = { 1, 1, 1, 1, 1, 2, 3, 3, 3, 3 };
	static const int repeat[] = { 3, 1, 2, 3, 1, 2, 3, 1, 2, 3 };
	static const int mirror[] = { 3, 3, 2, 1, 1, 2, 3, 3, 2, 1 };

	for (int mode = 0; mode < 3; mode++) {
		const int *want = mode == 0 ? clamp : mode == 1 ? repeat : mirror;
		struct raster_sampler s = { &tx, RASTER_FILTER_NEAREST, (enum raster_wrap)mode,
					    RASTER_WRAP_CLAMP };
		struct tex t;

		tex_init(&t, &s);
		for (int i = -4; i < 6; i++) {
			uint32_t got = tex_sample(&t, (i + 0.5) / 3, 0.5, NULL) & 0xff;

			CHECK((int)got == want[i + 4], "wrap %d at texel %d: texel %u, not %d", mode, i,
			      got, want[i + 4]);
		}
	}
}

static void test_trilinear(void)
{
	double worst = 0;
	int n = 0;

	for (int iter = 0; iter < 200; iter++) {
		struct ttex x = ttex_new(rnd_int(1, 70), rnd_int(1, 70), false);
		struct raster_sampler s = { &x.t, RASTER_FILTER_TRILINEAR,
					    (enum raster_wrap)rnd_int(0, 2), (enum raster_wrap)rnd_int(0, 2) };
		struct tex t;

		if (iter % 7)
			ttex_mips(&x);
		tex_init(&t, &s);
		for (int k = 0; k < 100; k++) {
			double u = rnd_in(-2, 3), v = rnd_in(-2, 3), ref[4], d[4];
			double scale = ldexp(1.0, rnd_int(-4, 9)) / (x.t.width > x.t.height ? x.t.width : x.t.height);

			for (int c = 0; c < 4; c++)
				d[c] = rnd_in(-1, 1) * scale;
			if (k == 0)
				d[0] = d[1] = d[2] = d[3] = 0;	/* no footprint: level 0 */

			uint32_t got = tex_sample(&t, u, v, d);

			ref_sample(&s, u, v, d, ref);
			worst = fmax(worst, off_by(got, ref));
			n++;
			CHECK(off_by(got, ref) <= 0.5 + TRILINEAR_SLACK && valid_premul(got),
			      "%dx%d%s d %g %g %g %g at (%g, %g): %08x, off by %.3f", x.t.width,
			      x.t.height, x.mips ? "" : " no mipmaps", d[0], d[1], d[2], d[3], u, v,
			      got, off_by(got, ref));
		}
		ttex_free(&x);
	}
	printf("# %d trilinear samples: at most %.4f from the reference\n", n, worst);

	/* a footprint of NaN or infinity is no crash: level 0 or the last */
	struct ttex x = ttex_new(16, 16, false);
	struct raster_sampler s = { &x.t, RASTER_FILTER_TRILINEAR, RASTER_WRAP_REPEAT,
				    RASTER_WRAP_REPEAT };
	struct tex t;
	double bad[4] = { NAN, 0, 0, 0 }, huge[4] = { INFINITY, 0, 0, 0 }, ref[4];

	ttex_mips(&x);
	tex_init(&t, &s);
	s.filter = RASTER_FILTER_BILINEAR;
	ref_sample(&s, 0.3, 0.6, NULL, ref);
	CHECK(off_by(tex_sample(&t, 0.3, 0.6, bad), ref) <= 0.52, "NaN footprint: level 0");
	CHECK(tex_sample(&t, 0.3, 0.6, huge) == ref_texel(&x.t, 4, 0, 0), "infinite footprint: the last level");
	ttex_free(&x);
}

/* ---- textured meshes ---- */

static struct raster_style style_of(enum raster_aa aa, uint32_t color)
{
	struct raster_style st = raster_style_default();

	st.aa = aa;
	st.color = color;
	st.seed = 11;
	return st;
}

/*
 * A texture of white texels is the identity: each mode, attribute set
 * and depth test draws the untextured mesh's pixels and depths exactly.
 */
static void test_white_texture_is_untextured(void)
{
	static const enum raster_aa modes[] = { RASTER_AA_NONE, RASTER_AA_EXACT, RASTER_AA_GRID4,
						RASTER_AA_STOCHASTIC, RASTER_AA_ADAPTIVE };
	uint32_t white[4] = { ~0u, ~0u, ~0u, ~0u };
	struct raster_texture wt = { white, 2, 2, 2, NULL, true };
	int diffs = 0, cases = 0;

	for (int iter = 0; iter < 120; iter++) {
		struct raster_vertex v[24];
		uint32_t idx[36];
		uint32_t attrs = (uint32_t)rnd_int(0, 7) | RASTER_VERTEX_UV;
		bool with_depth = iter & 1;
		struct raster_sampler s = { &wt, (enum raster_filter)(iter % 3), RASTER_WRAP_REPEAT,
					    RASTER_WRAP_MIRROR };
		struct img a = img_new(60, 50, 0xff203040u), b = img_new(60, 50, 0xff203040u);
		float za[60 * 50], zb[60 * 50];
		struct raster_depth da = { za, 60, 50, 60 }, db = { zb, 60, 50, 60 };
		struct raster_depth_test test = { RASTER_DEPTH_LESS, true };
		struct raster_style st = style_of(modes[iter % 5], 0xc0ff8040u);

		for (int i = 0; i < 60 * 50; i++)
			za[i] = zb[i] = 0.8f;
		for (int i = 0; i < 24; i++)
			v[i] = (struct raster_vertex){ rnd_in(-10, 70), rnd_in(-10, 60), rnd(), rnd_in(0.2, 4),
						       rnd_in(-2, 3), rnd_in(-2, 3),
						       (uint32_t)(rnd() * 4294967296.0) };
		for (int i = 0; i < 36; i++)
			idx[i] = (uint32_t)rnd_int(0, 23);

		struct raster_mesh plain = { v, 24, attrs, idx, 36, RASTER_TRIANGLES, NULL };
		struct raster_mesh tex = plain;

		plain.attrs &= ~RASTER_VERTEX_UV;
		tex.sampler = &s;
		CHECK(raster_draw_mesh(ctx, &a.s, &plain, &st, with_depth ? &da : NULL, &test) == 0, "plain");
		CHECK(raster_draw_mesh(ctx, &b.s, &tex, &st, with_depth ? &db : NULL, &test) == 0, "textured");
		diffs += !img_same(&a, &b) || memcmp(za, zb, sizeof(za));
		cases++;
		img_free(&a);
		img_free(&b);
	}
	CHECK(!diffs, "%d of %d white-textured meshes differ from untextured ones", diffs, cases);
}

/*
 * A texture of one opaque texel value T under white draws the untextured
 * mesh of colour T, antialiased edges (where a pixel takes its colour at
 * a point of a triangle other than its centre) and depth tests included.
 */
static void test_constant_texture_is_its_colour(void)
{
	static const enum raster_aa modes[] = { RASTER_AA_EXACT, RASTER_AA_GRID2, RASTER_AA_JITTER,
						RASTER_AA_ADAPTIVE, RASTER_AA_NONE };
	int diffs = 0;

	for (int iter = 0; iter < 100; iter++) {
		uint32_t c = rnd_texel(true), texels[6] = { c, c, c, c, c, c };
		struct raster_texture t = { texels, 3, 2, 3, NULL, true };
		struct raster_sampler s = { &t, (enum raster_filter)(iter % 3), (enum raster_wrap)(iter % 3),
					    RASTER_WRAP_CLAMP };
		struct raster_vertex v[12];
		uint32_t attrs = RASTER_VERTEX_UV | (iter & 2 ? RASTER_VERTEX_W : 0) | RASTER_VERTEX_Z;
		struct img a = img_new(40, 40, 0xff102030u), b = img_new(40, 40, 0xff102030u);
		float za[40 * 40], zb[40 * 40];
		struct raster_depth da = { za, 40, 40, 40 }, db = { zb, 40, 40, 40 };
		struct raster_depth_test test = { RASTER_DEPTH_LESS, true };
		struct raster_style plain_st = style_of(modes[iter % 5], c), tex_st = style_of(modes[iter % 5], ~0u);

		for (int i = 0; i < 40 * 40; i++)
			za[i] = zb[i] = 0.7f;
		for (int i = 0; i < 12; i++)
			v[i] = (struct raster_vertex){ rnd_in(-5, 45), rnd_in(-5, 45), rnd(), rnd_in(0.5, 2),
						       rnd_in(-1, 2), rnd_in(-1, 2), 0 };

		struct raster_mesh plain = { v, 12, attrs & ~RASTER_VERTEX_UV, NULL, 12, RASTER_TRIANGLES, NULL };
		struct raster_mesh tex = { v, 12, attrs, NULL, 12, RASTER_TRIANGLES, &s };

		CHECK(raster_draw_mesh(ctx, &a.s, &plain, &plain_st, &da, &test) == 0, "plain");
		CHECK(raster_draw_mesh(ctx, &b.s, &tex, &tex_st, &db, &test) == 0, "textured");
		diffs += !img_same(&a, &b) || memcmp(za, zb, sizeof(za));
		img_free(&a);
		img_free(&b);
	}
	CHECK(!diffs, "%d of 100 meshes of one texel differ from meshes of its colour", diffs);
}

/*
 * The coordinates a textured mesh samples, perspective-correct with W:
 * a 256 x 256 nearest texture whose texel (i, j) holds i in red and j in
 * green reads floor(256 u), floor(256 v) back at every pixel centre; the
 * reference interpolates u / w, v / w and 1 / w barycentrically in double.
 * Centres within 1/4096 of a texel edge or 1/64 px of a triangle's edge
 * are left out.
 */
static void test_mesh_uv_perspective_correct(void)
{
	uint32_t *texels = malloc(sizeof(uint32_t) * 256 * 256);
	struct raster_texture t = { texels, 256, 256, 256, NULL, true };
	struct raster_sampler s = { &t, RASTER_FILTER_NEAREST, RASTER_WRAP_CLAMP, RASTER_WRAP_CLAMP };
	int checked = 0, wrong = 0;

	for (int j = 0; j < 256; j++)
		for (int i = 0; i < 256; i++)
			texels[j * 256 + i] = 0xff000000u | (uint32_t)i << 16 | (uint32_t)j << 8;
	for (int iter = 0; iter < 60; iter++) {
		bool persp = iter % 3 != 0;
		struct raster_vertex v[3];
		struct img im = img_new(80, 80, 0);
		struct raster_style st = style_of(RASTER_AA_NONE, 0xffffffffu);

		for (int k = 0; k < 3; k++)
			v[k] = (struct raster_vertex){ rnd_in(-20, 100), rnd_in(-20, 100), 0,
						       persp ? exp(rnd_in(-2.5, 2.5)) : 1, rnd(), rnd(), 0 };

		struct raster_mesh m = { v, 3, RASTER_VERTEX_UV | (persp ? RASTER_VERTEX_W : 0), NULL, 3,
					 RASTER_TRIANGLES, &s };
		double d = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);

		CHECK(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL) == 0, "draw");
		for (int y = 0; y < 80 && fabs(d) > 1; y++) {
			for (int x = 0; x < 80; x++) {
				double cx = x + 0.5, cy = y + 0.5, b[3], e[3];

				b[1] = ((cx - v[0].x) * (v[2].y - v[0].y) - (cy - v[0].y) * (v[2].x - v[0].x)) / d;
				b[2] = ((v[1].x - v[0].x) * (cy - v[0].y) - (v[1].y - v[0].y) * (cx - v[0].x)) / d;
				b[0] = 1 - b[1] - b[2];
				for (int k = 0; k < 3; k++) {
					int k1 = (k + 1) % 3;
					double len = hypot(v[k1].x - v[k].x, v[k1].y - v[k].y);

					e[k] = fabs((v[k1].x - v[k].x) * (cy - v[k].y) - (v[k1].y - v[k].y) * (cx - v[k].x)) / len;
				}
				if (b[0] < 0 || b[1] < 0 || b[2] < 0 || e[0] < 1.0 / 64 || e[1] < 1.0 / 64 ||
				    e[2] < 1.0 / 64)
					continue;

				double q = 0, uq = 0, vq = 0;

				for (int k = 0; k < 3; k++) {
					q += b[k] / v[k].w;
					uq += b[k] * v[k].u / v[k].w;
					vq += b[k] * v[k].v / v[k].w;
				}

				double u = uq / q * 256, vv = vq / q * 256;

				if (fabs(u - floor(u + 0.5)) < 1.0 / 16 || fabs(vv - floor(vv + 0.5)) < 1.0 / 16)
					continue;

				uint32_t p = px(&im, x, y);
				int gi = (int)(p >> 16 & 0xff), gj = (int)(p >> 8 & 0xff);

				checked++;
				if (gi != (int)floor(u) || gj != (int)floor(vv)) {
					if (wrong++ < 5)
						CHECK(false, "%s triangle %d, pixel %d,%d: texel %d,%d, not %.4f,%.4f",
						      persp ? "perspective" : "affine", iter, x, y, gi, gj, u, vv);
				}
			}
		}
		img_free(&im);
	}
	CHECK(!wrong && checked > 20000, "%d of %d centres read the wrong texel", wrong, checked);
	printf("# %d pixel centres read their texel back\n", checked);
	free(texels);
}

/*
 * Trilinear's level of detail in a mesh, from the exact derivatives of the
 * perspective-correct u, v at each centre: mip levels made by hand, level
 * k all grey 30 k, read back the level of detail a pixel samples (30 lod),
 * against lod from central differences of the double reference.
 */
static void test_mesh_trilinear_lod(void)
{
	int size = 128, nlv = 8;
	uint32_t *texels = malloc(sizeof(uint32_t) * (size_t)size * (size_t)size);
	size_t bytes = raster_mipmap_bytes(size, size);
	uint32_t *mips = malloc(bytes);
	struct raster_texture t = { texels, size, size, size, mips, true };
	struct raster_sampler s = { &t, RASTER_FILTER_TRILINEAR, RASTER_WRAP_REPEAT, RASTER_WRAP_REPEAT };
	double worst = 0;
	int checked = 0;

	for (int i = 0; i < size * size; i++)
		texels[i] = 0xff000000u;
	for (int k = 1, at = 0; k < nlv; k++) {
		int n = (size >> k) * (size >> k);

		for (int i = 0; i < n; i++)
			mips[at + i] = 0xff000000u | (uint32_t)(30 * k) * 0x010101u;
		at += n;
	}
	for (int iter = 0; iter < 30; iter++) {
		struct raster_vertex v[3];
		struct img im = img_new(64, 64, 0);
		struct raster_style st = style_of(RASTER_AA_NONE, 0xffffffffu);
		double span = ldexp(1.0, rnd_int(-2, 7));

		for (int k = 0; k < 3; k++)
			v[k] = (struct raster_vertex){ rnd_in(-10, 74), rnd_in(-10, 74), 0, exp(rnd_in(-1.5, 1.5)),
						       rnd_in(0, span), rnd_in(0, span), 0 };

		struct raster_mesh m = { v, 3, RASTER_VERTEX_UV | RASTER_VERTEX_W, NULL, 3,
					 RASTER_TRIANGLES, &s };
		double d = (v[1].x - v[0].x) * (v[2].y - v[0].y) - (v[1].y - v[0].y) * (v[2].x - v[0].x);

		CHECK(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL) == 0, "draw");
		for (int y = 0; y < 64 && fabs(d) > 1; y++) {
			for (int x = 0; x < 64; x++) {
				double uv[3][2], h = 1e-4;
				bool in = true;

				/* u, v at the centre and a step to the right and below */
				for (int p = 0; p < 3; p++) {
					double cx = x + 0.5 + (p == 1 ? h : 0), cy = y + 0.5 + (p == 2 ? h : 0), b[3];
					double q = 0, uq = 0, vq = 0;

					b[1] = ((cx - v[0].x) * (v[2].y - v[0].y) - (cy - v[0].y) * (v[2].x - v[0].x)) / d;
					b[2] = ((v[1].x - v[0].x) * (cy - v[0].y) - (v[1].y - v[0].y) * (cx - v[0].x)) / d;
					b[0] = 1 - b[1] - b[2];
					in = in && b[0] > 0.01 && b[1] > 0.01 && b[2] > 0.01;
					for (int k = 0; k < 3; k++) {
						q += b[k] / v[k].w;
						uq += b[k] * v[k].u / v[k].w;
						vq += b[k] * v[k].v / v[k].w;
					}
					uv[p][0] = uq / q, uv[p][1] = vq / q;
				}
				if (!in)
					continue;

				double rx = hypot((uv[1][0] - uv[0][0]) / h * size, (uv[1][1] - uv[0][1]) / h * size);
				double ry = hypot((uv[2][0] - uv[0][0]) / h * size, (uv[2][1] - uv[0][1]) / h * size);
				double lod = log2(fmax(rx, ry));

				/* forward differences are off by about h times the second derivative: 1e-4 */
				lod = lod < 0 ? 0 : lod > nlv - 1 ? nlv - 1 : lod;

				double got = (double)(px(&im, x, y) & 0xff), err = fabs(got - 30 * lod);

				worst = fmax(worst, err);
				checked++;
				CHECK(err <= 0.5 + 0.05, "triangle %d pixel %d,%d: grey %.0f, lod %.4f", iter, x, y,
				      got, lod);
			}
		}
		img_free(&im);
	}
	printf("# %d centres' level of detail: at most %.3f grey (1/30 level) off\n", checked, worst);
	CHECK(checked > 10000, "only %d centres checked", checked);
	free(texels);
	free(mips);
}

/*
 * Bilinear's integer lerps where their floors lose most: every 2 x 2
 * texture of extreme and middle channels (0 and 255 side by side, 1, 254,
 * 127, 128) at the texel centres, halfway between them and at random
 * fractions, within the bound; equal texels give themselves back exactly.
 */
static void test_bilinear_worst_cases(void)
{
	static const uint32_t levels[] = {0x00000000u, 0xffffffffu, 0x01010101u, 0xfefefefeu,
					  0x80808080u, 0x7f7f7f7fu, 0xff000000u, 0xff00ff00u};
	double worst = 0;
	int n = 0;

	for (int q = 0; q < 8 * 8 * 8 * 8; q++) {
		uint32_t texels[4] = {levels[q & 7], levels[q >> 3 & 7], levels[q >> 6 & 7],
				      levels[q >> 9]};
		struct raster_texture tx = {texels, 2, 2, 2, NULL, false};
		struct raster_sampler s = {&tx, RASTER_FILTER_BILINEAR, RASTER_WRAP_CLAMP,
					   RASTER_WRAP_CLAMP};
		struct tex t;
		bool valid = true;

		for (int k = 0; k < 4; k++)
			valid = valid && valid_premul(texels[k]);
		if (!valid)
			continue;
		tex_init(&t, &s);
		for (int k = 0; k < 40; k++) {
			/* centres at 1/4 and 3/4: u in between samples the four texels */
			double u = 0.25 + 0.5 * rnd(), v = 0.25 + 0.5 * rnd(), ref[4];
			uint32_t got;

			if (k < 9)
				u = 0.25 + 0.5 * (k % 3) / 2, v = 0.25 + 0.5 * (k / 3) / 2;
			got = tex_sample(&t, u, v, NULL);
			ref_sample(&s, u, v, NULL, ref);
			worst = fmax(worst, off_by(got, ref));
			n++;
			CHECK(off_by(got, ref) <= 0.5 + BILINEAR_SLACK && valid_premul(got),
			      "texels %08x %08x %08x %08x at (%.17g, %.17g): %08x, off by %.4f",
			      texels[0], texels[1], texels[2], texels[3], u, v, got,
			      off_by(got, ref));
			if (texels[0] == texels[1] && texels[1] == texels[2] &&
			    texels[2] == texels[3])
				CHECK(got == texels[0], "equal texels %08x: %08x", texels[0], got);
		}
	}
	printf("# %d bilinear samples of extreme texels: at most %.4f from the reference\n", n,
	       worst);
}

/* The triangle of vertices v, set up for sampling t as a mesh does it. */
static void ttri_of(const struct tex *t, const struct raster_vertex v[3], bool persp,
		    struct mesh_ttri *tt)
{
	const struct raster_vertex *vp[3] = {&v[0], &v[1], &v[2]};
	struct mesh_tri tri;

	mesh_tri_planes(&tri, vp);
	mesh_tex_setup(t, &tri, vp, persp, tt);
}

/* Pixels of the row run x0 .. x1 - 1 at y that differ from the samples one by one. */
static int row_differs(const struct mesh_ttri *tt, int32_t x0, int32_t x1, int32_t y)
{
	uint32_t out[64];
	int bad = 0;

	mesh_tex_row(tt, x0, x1, y, out);
	for (int32_t x = x0; x < x1; x++) {
		uint32_t one = mesh_tex_at(tt, x + 0.5, y + 0.5);

		if (out[x - x0] != one && bad++ < 3)
			CHECK(false, "row %d..%d at %d,%d: %08x, alone %08x", x0, x1, x, y,
			      out[x - x0], one);
	}
	return bad;
}

/*
 * A textured triangle's rows (mesh_texture.c: two pixels at a time
 * without W) against its samples one pixel at a time at the same centres,
 * bit for bit, for runs starting anywhere (a pixel depends on its place
 * alone): every filter and wrap, with W and without, textures 1 texel wide
 * to 70, coordinates near the texture and past the rows' reach of 2^15
 * texels, where they take the per-pixel path.
 */
static void test_rows_equal_samples(void)
{
	int bad = 0, rows = 0, pairs = 0, far = 0;

	for (int iter = 0; iter < 800; iter++) {
		struct ttex x = ttex_new(rnd_int(1, 70), rnd_int(1, 70), iter & 1);
		struct raster_sampler s = {&x.t, (enum raster_filter)rnd_int(0, 2),
					   (enum raster_wrap)rnd_int(0, 2),
					   (enum raster_wrap)rnd_int(0, 2)};
		bool persp = iter % 4 == 3;
		/* a span of u, v: a few textures, or some 2^15 texels either side */
		double span = iter % 5 == 4 ? rnd_in(30000, 34000) / x.t.width : rnd_in(0.2, 3);
		struct raster_vertex v[3];
		struct mesh_ttri tt;
		struct tex t;

		if (iter % 3 == 0)
			ttex_mips(&x);
		tex_init(&t, &s);
		for (int k = 0; k < 3; k++)
			v[k] = (struct raster_vertex){rnd_in(-20, 100),
						      rnd_in(-20, 100),
						      0,
						      persp ? exp(rnd_in(-1, 1)) : 1,
						      rnd_in(-span, span),
						      rnd_in(-span, span),
						      0};
		ttri_of(&t, v, persp, &tt);
		pairs += tt.pairs;
		far += !persp && span > 100 && !tt.pairs;
		for (int r = 0; r < 8; r++) {
			int32_t y = rnd_int(-10, 100), x0 = rnd_int(-20, 100);

			bad += row_differs(&tt, x0, x0 + rnd_int(1, 64), y);
			rows++;
		}
		ttex_free(&x);
	}
	CHECK(!bad, "%d pixels of %d rows differ from their samples", bad, rows);
	CHECK(pairs > 100 && far > 20, "paths: %d triangles by pairs, %d past their reach", pairs,
	      far);
}

/*
 * Centres whose place falls exactly halfway between two steps of 1/65536
 * texel, every other pixel, at texel edges and centres: the row's vector
 * lanes round them as tex_tap does, and both within the bound of the
 * reference.
 */
static void test_rows_at_rounding_ties(void)
{
	struct ttex x = ttex_new(8, 8, false);
	struct raster_sampler s = {&x.t, RASTER_FILTER_BILINEAR, RASTER_WRAP_REPEAT,
				   RASTER_WRAP_MIRROR};
	struct tex t;
	int bad = 0;

	tex_init(&t, &s);
	for (int k = 0; k < 64; k++) {
		/* u n 2^16 - 2^15 = (x + 1/2) / 2 + c: a half at every even x for c = 1/4 + k */
		double c = 0.25 + k * 8192.0 - 40000, u0 = (c + 32768.0) / 524288.0,
		       s0 = 1.0 / 1048576;
		struct raster_vertex v[3] = {{0, 0, 0, 1, u0, u0, 0},
					     {64, 0, 0, 1, u0 + 64 * s0, u0, 0},
					     {0, 64, 0, 1, u0, u0 + 64 * s0, 0}};
		struct mesh_ttri tt;

		ttri_of(&t, v, false, &tt);
		CHECK(tt.pairs, "tie %d: not by pairs", k);
		for (int32_t y = 0; y < 4; y++) {
			bad += row_differs(&tt, 0, 64, y);
			for (int32_t xx = 0; xx < 8; xx++) {
				double u = u0 + s0 * (xx + 0.5), vv = u0 + s0 * (y + 0.5), ref[4];
				uint32_t got = mesh_tex_at(&tt, xx + 0.5, y + 0.5);

				ref_sample(&s, u, vv, NULL, ref);
				CHECK(off_by(got, ref) <= 0.5 + BILINEAR_SLACK,
				      "tie %d at %d,%d: off by %.4f", k, xx, y, off_by(got, ref));
			}
		}
	}
	CHECK(!bad, "%d pixels at ties differ from their samples", bad);
	ttex_free(&x);
}

/*
 * Drawn affine textured meshes against the reference: turned squares (an
 * image's two triangles, the benchmark's sprites) and random triangles,
 * bilinear and trilinear, every wrap, aliased; each centre inside by more
 * than 1/64 px against ref_sample at its barycentric u, v in double.
 */
static void test_mesh_affine_samples(void)
{
	double worst = 0, sum = 0;
	long n = 0;

	for (int iter = 0; iter < 120; iter++) {
		struct ttex x = ttex_new(rnd_int(2, 64), rnd_int(2, 64), iter & 1);
		enum raster_filter f = iter & 2 ? RASTER_FILTER_TRILINEAR : RASTER_FILTER_BILINEAR;
		struct raster_sampler s = {&x.t, f, (enum raster_wrap)(iter % 3),
					   (enum raster_wrap)(iter / 3 % 3)};
		struct img im = img_new(96, 96, 0);
		struct raster_style st = style_of(RASTER_AA_NONE, 0xffffffffu);
		double cx = rnd_in(30, 66), cy = rnd_in(30, 66), h = rnd_in(5, 40),
		       a = rnd_in(0, 6.3);
		double span = rnd_in(0.3, 3), off = rnd_in(-1, 1);
		static const double corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
		struct raster_vertex v[4];
		uint32_t idx[6] = {0, 1, 2, 0, 2, 3};

		if (iter % 3 == 0)
			ttex_mips(&x);
		for (int k = 0; k < 4; k++) {
			double lx = corner[k][0] * h, ly = corner[k][1] * h;

			v[k] = (struct raster_vertex){cx + cos(a) * lx - sin(a) * ly,
						      cy + sin(a) * lx + cos(a) * ly,
						      0,
						      1,
						      off + span * (k == 1 || k == 2),
						      off + span * (k >= 2),
						      0};
		}
		if (iter % 4 == 3) /* a random triangle */
			for (int k = 0; k < 3; k++)
				v[k] = (struct raster_vertex){
					rnd_in(-10, 106), rnd_in(-10, 106), 0, 1,
					rnd_in(-2, 3),	  rnd_in(-2, 3),    0};

		struct raster_mesh m = {
			v, 4, RASTER_VERTEX_UV, idx, iter % 4 == 3 ? 3 : 6, RASTER_TRIANGLES, &s};

		CHECK(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL) == 0, "draw");
		for (int t = 0; t < (int)m.nindices / 3; t++) {
			const struct raster_vertex *p[3] = {&v[idx[3 * t]], &v[idx[3 * t + 1]],
							    &v[idx[3 * t + 2]]};
			double d = (p[1]->x - p[0]->x) * (p[2]->y - p[0]->y) -
				   (p[1]->y - p[0]->y) * (p[2]->x - p[0]->x);

			if (fabs(d) < 1)
				continue;

			/* the planes' derivatives, for trilinear's level of detail */
			double b1x = (p[2]->y - p[0]->y) / d, b1y = -(p[2]->x - p[0]->x) / d;
			double b2x = -(p[1]->y - p[0]->y) / d, b2y = (p[1]->x - p[0]->x) / d;
			double du1 = p[1]->u - p[0]->u, du2 = p[2]->u - p[0]->u;
			double dv1 = p[1]->v - p[0]->v, dv2 = p[2]->v - p[0]->v;
			double jac[4] = {b1x * du1 + b2x * du2, b1x * dv1 + b2x * dv2,
					 b1y * du1 + b2y * du2, b1y * dv1 + b2y * dv2};

			for (int y = 0; y < 96; y++) {
				for (int xx = 0; xx < 96; xx++) {
					double qx = xx + 0.5, qy = y + 0.5, b[3], e = INFINITY,
					       ref[4];

					b[1] = ((qx - p[0]->x) * (p[2]->y - p[0]->y) -
						(qy - p[0]->y) * (p[2]->x - p[0]->x)) /
					       d;
					b[2] = ((p[1]->x - p[0]->x) * (qy - p[0]->y) -
						(p[1]->y - p[0]->y) * (qx - p[0]->x)) /
					       d;
					b[0] = 1 - b[1] - b[2];
					for (int k = 0; k < 3; k++) {
						const struct raster_vertex *e0 = p[k],
									   *e1 = p[(k + 1) % 3];

						e = fmin(e, fabs((e1->x - e0->x) * (qy - e0->y) -
								 (e1->y - e0->y) * (qx - e0->x)) /
								    hypot(e1->x - e0->x,
									  e1->y - e0->y));
					}
					if (b[0] < 0 || b[1] < 0 || b[2] < 0 || e < 1.0 / 64)
						continue;
					ref_sample(&s, p[0]->u + b[1] * du1 + b[2] * du2,
						   p[0]->v + b[1] * dv1 + b[2] * dv2, jac, ref);

					double err = off_by(px(&im, xx, y), ref);

					worst = fmax(worst, err);
					sum += err;
					n++;
					CHECK(err <= 0.5 + TRILINEAR_SLACK,
					      "mesh %d pixel %d,%d: %08x, off by %.4f", iter, xx, y,
					      px(&im, xx, y), err);
				}
			}
		}
		img_free(&im);
		ttex_free(&x);
	}
	printf("# %ld affine textured pixels: at most %.4f from the reference, %.4f on average\n",
	       n, worst, sum / (double)n);
	CHECK(n > 100000, "only %ld pixels checked", n);
}

/* A textured mesh modulates by the pixel's colour: texel times colour / 255, per channel. */
static void test_mesh_modulates(void)
{
	uint32_t tx[4] = { 0xff804020u, 0x80402010u, 0xffffffffu, 0x00000000u };
	struct raster_texture t = { tx, 2, 2, 2, NULL, false };
	struct raster_sampler s = { &t, RASTER_FILTER_NEAREST, RASTER_WRAP_CLAMP, RASTER_WRAP_CLAMP };
	struct raster_vertex v[4] = { { 0, 0, 0, 1, 0, 0, 0 }, { 8, 0, 0, 1, 1, 0, 0 },
				      { 8, 8, 0, 1, 1, 1, 0 }, { 0, 8, 0, 1, 0, 1, 0 } };
	uint32_t idx[6] = { 0, 1, 2, 0, 2, 3 };
	struct raster_mesh m = { v, 4, RASTER_VERTEX_UV, idx, 6, RASTER_TRIANGLES, &s };
	uint32_t colour = 0xc0ff8040u, pc = 0;
	struct img im = img_new(8, 8, 0);
	struct raster_style st = style_of(RASTER_AA_NONE, colour);

	/* premultiplied colour, as the untextured mesh has it */
	for (int sh = 0; sh < 24; sh += 8)
		pc |= (uint32_t)floor((colour >> sh & 0xff) * 192.0 / 255 + 0.5) << sh;
	pc |= 0xc0000000u;
	CHECK(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL) == 0, "draw");
	for (int q = 0; q < 4; q++) {
		uint32_t got = px(&im, (q & 1) * 4 + 2, (q >> 1) * 4 + 2), want = 0;

		for (int sh = 0; sh < 32; sh += 8)
			want |= (uint32_t)floor((tx[q] >> sh & 0xff) * (pc >> sh & 0xff) / 255.0 + 0.5) << sh;
		CHECK(got == want, "texel %08x times %08x: %08x, not %08x", tx[q], pc, got, want);
	}
	img_free(&im);
}

static void test_mesh_bad_sampler(void)
{
	uint32_t texels[4] = { ~0u, ~0u, ~0u, ~0u };
	struct raster_texture good_t = { texels, 2, 2, 2, NULL, true }, t;
	struct raster_sampler good = { &good_t, RASTER_FILTER_BILINEAR, RASTER_WRAP_CLAMP,
				       RASTER_WRAP_CLAMP }, s;
	struct raster_vertex v[3] = { { 1, 1, 0, 1, 0, 0, 0 }, { 30, 2, 0, 1, 1, 0, 0 },
				      { 3, 30, 0, 1, 0, 1, 0 } };
	struct raster_mesh m = { v, 3, RASTER_VERTEX_UV, NULL, 3, RASTER_TRIANGLES, &s };
	struct img im = img_new(32, 32, 0xff000000u), z = img_new(32, 32, 0xff000000u);
	struct raster_style st = style_of(RASTER_AA_EXACT, 0xffffffffu);
	int n = 0;

#define BAD(why) do { \
		int e_ = raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL); \
		CHECK(e_ == -EINVAL, "%s: %d, not -EINVAL", why, e_); \
		n++; \
	} while (0)
	s = good, t = good_t, s.texture = &t;
	m.attrs = 0;
	BAD("a sampler without RASTER_VERTEX_UV");
	m.attrs = RASTER_VERTEX_UV;
	s.texture = NULL;
	BAD("no texture");
	s.texture = &t, t.pixels = NULL;
	BAD("no texels");
	t = good_t, t.width = 0;
	BAD("width 0");
	t = good_t, t.height = RASTER_MAX_DIM + 1;
	BAD("too high");
	t = good_t, t.stride = 1;
	BAD("stride below the width");
	t = good_t, s.filter = RASTER_FILTER_COUNT;
	BAD("an unknown filter");
	s = good, s.texture = &t, s.wrap_u = RASTER_WRAP_COUNT;
	BAD("an unknown u wrap");
	s.wrap_u = RASTER_WRAP_CLAMP, s.wrap_v = (enum raster_wrap)-1;
	BAD("an unknown v wrap");
	s.wrap_v = RASTER_WRAP_CLAMP;
	v[2].u = NAN;
	BAD("NaN u");
	v[2].u = 0, v[2].v = INFINITY;
	BAD("infinite v");
	v[2].v = 1;
#undef BAD
	CHECK(img_same(&im, &z), "a refused textured mesh drew");
	CHECK(n == 11, "%d cases", n);
	CHECK(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL) == 0 && !img_same(&im, &z),
	      "the good textured mesh drew nothing");
	img_free(&im);
	img_free(&z);
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_texture_check);
	RUN(test_mipmap_bytes);
	RUN(test_mip_levels);
	RUN(test_mip_bad_input);
	RUN(test_mip_partial_rebuild);
	RUN(test_nearest_and_bilinear);
	RUN(test_wrap_modes);
	RUN(test_trilinear);
	RUN(test_white_texture_is_untextured);
	RUN(test_constant_texture_is_its_colour);
	RUN(test_mesh_uv_perspective_correct);
	RUN(test_mesh_trilinear_lod);
	RUN(test_bilinear_worst_cases);
	RUN(test_rows_equal_samples);
	RUN(test_rows_at_rounding_ties);
	RUN(test_mesh_affine_samples);
	RUN(test_mesh_modulates);
	RUN(test_mesh_bad_sampler);
	raster_ctx_destroy(ctx);
	return check_done();
}
