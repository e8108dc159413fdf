/* SPDX-License-Identifier: MIT */
/*
 * The stencil test and the clip masks: every comparison and operation
 * against a scalar reference; clipping to a star drawn into the stencil;
 * the winding number counted in the stencil by a polygon's fan triangles,
 * against the nonzero fill; an antialiased mask against the exact
 * coverages of the double-precision oracle; random polygons through
 * every func and op on stencils and clip masks of runs of one value
 * against a per-pixel reference; the target's scratch cleared over each
 * draw's box whatever it held.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../image.h"
#include "../oracle/oracle.h"
#include "raster.h"

#define RNG_SEED 0x5e7c11ull
#include "../rng.h"

#define W 53
#define H 41

static struct raster_ctx *ctx;
static uint8_t sv[W * H], mv[W * H];
static struct raster_stencil stencil = {sv, W, H, W};

static uint32_t rnd_pixel(void)
{
	uint32_t a = (uint32_t)rnd_int(0, 255), p = a << 24;

	for (int k = 0; k < 3; k++)
		p |= (uint32_t)rnd_int(0, (int)a) << 8 * k;
	return p;
}

static void fill_random(struct img *im)
{
	for (size_t i = 0; i < (size_t)im->s.stride * H; i++)
		im->px[i] = rnd_pixel();
}

static bool ref_passes(enum raster_stencil_func f, unsigned r, unsigned v)
{
	switch (f) {
	case RASTER_STENCIL_NEVER:
		return false;
	case RASTER_STENCIL_LESS:
		return r < v;
	case RASTER_STENCIL_LEQUAL:
		return r <= v;
	case RASTER_STENCIL_EQUAL:
		return r == v;
	case RASTER_STENCIL_GREATER:
		return r > v;
	case RASTER_STENCIL_GEQUAL:
		return r >= v;
	case RASTER_STENCIL_NOTEQUAL:
		return r != v;
	default:
		return true;
	}
}

static unsigned ref_op(enum raster_stencil_op op, unsigned v, unsigned ref)
{
	switch (op) {
	case RASTER_STENCIL_KEEP:
		return v;
	case RASTER_STENCIL_ZERO:
		return 0;
	case RASTER_STENCIL_REPLACE:
		return ref;
	case RASTER_STENCIL_INCR:
		return v < 255 ? v + 1 : 255;
	case RASTER_STENCIL_DECR:
		return v > 0 ? v - 1 : 0;
	case RASTER_STENCIL_INCR_WRAP:
		return (v + 1) & 255;
	case RASTER_STENCIL_DECR_WRAP:
		return (v + 255) & 255;
	default:
		return ~v & 255;
	}
}

/* A value near ref (so that the comparisons go both ways), or any. */
static uint8_t rnd_near(uint8_t ref)
{
	return rnd() < 0.5 ? (uint8_t)(ref + rnd_int(-2, 2)) : (uint8_t)rnd_int(0, 255);
}

/*
 * Every func, op_pass and op_fail, random ref, mask and write_mask, on a
 * random stencil: an aliased rect's pixels are the plain draw's where the
 * reference passes and the background elsewhere; every stencil value is
 * the reference's at the rect's pixels and as it was elsewhere.
 */
static void funcs_and_ops_match_the_reference(void)
{
	struct img bg = img_new(W, H, 0), plain = img_new(W, H, 0), cov = img_new(W, H, 0);
	struct img im = img_new(W, H, 0);
	struct raster_style st = raster_style_default();
	uint8_t before[W * H];
	int bad = 0;

	st.aa = RASTER_AA_NONE;
	for (int f = 0; f < RASTER_STENCIL_FUNC_COUNT; f++)
		for (int op = 0; op < RASTER_STENCIL_OP_COUNT * RASTER_STENCIL_OP_COUNT; op++) {
			struct raster_stencil_test t = {
				(enum raster_stencil_func)f,
				(uint8_t)rnd_int(0, 255),
				rnd() < 0.3 ? 255 : (uint8_t)rnd_int(0, 255),
				(enum raster_stencil_op)(op % RASTER_STENCIL_OP_COUNT),
				(enum raster_stencil_op)(op / RASTER_STENCIL_OP_COUNT),
				rnd() < 0.3 ? 255 : (uint8_t)rnd_int(0, 255),
			};
			struct raster_target tg = {&stencil, &t, NULL, NULL, RASTER_MASK_REPLACE,
						   false};
			double x = rnd_in(-5, W), y = rnd_in(-5, H), w = rnd_in(-20, 40),
			       h = rnd_in(-20, 30);
			struct raster_rect clip = {rnd_int(-2, 20), rnd_int(-2, 15),
						   rnd_int(25, W + 2), rnd_int(20, H + 2)};

			fill_random(&bg);
			for (int i = 0; i < W * H; i++)
				sv[i] = rnd_near(t.ref);
			memcpy(before, sv, sizeof(sv));
			memcpy(plain.px, bg.px, sizeof(uint32_t) * (size_t)bg.s.stride * H);
			memcpy(im.px, bg.px, sizeof(uint32_t) * (size_t)bg.s.stride * H);
			memset(cov.px, 0, sizeof(uint32_t) * (size_t)cov.s.stride * H);
			st.color = 0xff000000u | (uint32_t)rnd_int(0, 0xffffff);
			st.blend = (enum raster_blend)rnd_int(0, RASTER_BLEND_COUNT - 1);
			plain.s.clip = im.s.clip = cov.s.clip = clip;
			raster_fill_rect(ctx, &plain.s, x, y, w, h, &st);
			raster_fill_rect(ctx, &cov.s, x, y, w, h,
					 &(struct raster_style){.color = 0xffffffffu,
								.aa = RASTER_AA_NONE,
								.miter_limit = 4});
			im.s.target = &tg;
			CHECK(raster_fill_rect(ctx, &im.s, x, y, w, h, &st) == 0, "draws");
			for (int i = 0; i < W * H && bad < 5; i++) {
				int px_x = i % W, px_y = i / W;
				bool in = px(&cov, px_x, px_y) >> 24;
				unsigned v = before[i], rm = t.ref & t.mask;
				bool pass = ref_passes(t.func, rm, v & t.mask);
				unsigned nv = ref_op(pass ? t.op_pass : t.op_fail, v, t.ref);
				unsigned want_v =
					in ? (v & ~t.write_mask) | (nv & t.write_mask) : v;
				uint32_t want =
					in && pass ? px(&plain, px_x, px_y) : px(&bg, px_x, px_y);

				if (sv[i] != want_v || px(&im, px_x, px_y) != want) {
					bad++;
					CHECK(false,
					      "func %d ops %d/%d ref %02x mask %02x wm %02x at "
					      "%d,%d: "
					      "v %02x -> %02x want %02x, pixel %08x want %08x",
					      t.func, t.op_pass, t.op_fail, t.ref, t.mask,
					      t.write_mask, px_x, px_y, v, sv[i], want_v,
					      px(&im, px_x, px_y), want);
				}
			}
		}
	img_free(&bg), img_free(&plain), img_free(&cov), img_free(&im);
}

static void copy_img(struct img *dst, const struct img *src)
{
	memcpy(dst->px, src->px, sizeof(uint32_t) * (size_t)src->s.stride * H);
}

/*
 * The coverage of a polygon in an aa mode, as the alpha of white drawn
 * onto 0 under cov's clip (a clip that cuts the polygon may move its
 * edges by a rounding, so a draw is compared with one under its clip).
 */
static void coverage(struct img *cov, const struct raster_point *pts, const uint32_t *counts,
		     uint32_t n, enum raster_aa aa, enum raster_fill_rule rule, uint32_t seed)
{
	struct raster_style st = raster_style_default();

	st.aa = aa;
	st.seed = seed;
	st.rule = rule;
	cov->s.target = NULL;
	memset(cov->px, 0, sizeof(uint32_t) * (size_t)cov->s.stride * H);
	raster_fill_polygon(ctx, &cov->s, pts, counts, n, &st);
}

/* A picture of antialiased draws of every kind on im: a mesh, a polygon, a stroke, a line. */
static void picture(struct img *im)
{
	struct raster_style st = raster_style_default();
	struct raster_vertex v[3] = {
		{2, 3, 0, 1, 0, 0, 0xffff0000u},
		{50, 9, 0, 1, 0, 0, 0x8000ff00u},
		{20, 39, 0, 1, 0, 0, 0xc00000ffu},
	};
	struct raster_mesh mesh = {v, 3, RASTER_VERTEX_COLOR, NULL, 3, RASTER_TRIANGLES, NULL};
	struct raster_point poly[5] = {{30, 1}, {52, 20}, {40, 40}, {8, 30}, {26.5, 18.2}};
	struct raster_point line[4] = {{1, 38}, {25.3, 2.2}, {51, 37}, {3, 20.5}};
	uint32_t five = 5;

	CHECK(raster_draw_mesh(ctx, &im->s, &mesh, &st, NULL, NULL) == 0, "mesh");
	st.color = 0x9033aa66u;
	CHECK(raster_fill_polygon(ctx, &im->s, poly, &five, 1, &st) == 0, "polygon");
	st.color = 0xe0ffffffu;
	st.line_width = 3.5;
	st.join = RASTER_JOIN_ROUND;
	CHECK(raster_stroke_polyline(ctx, &im->s, line, 4, false, &st) == 0, "stroke");
	st.line_width = 0;
	st.color = 0xff000000u;
	CHECK(raster_draw_line(ctx, &im->s, line[0], line[2], &st) == 0, "line");
}

/*
 * A star drawn into the stencil (no colour, aliased), then a picture with
 * the EQUAL test: the picture drawn alone where the star's aliased fill
 * covers the pixel, the background elsewhere, pixel for pixel.
 */
static void star_clips_a_picture(void)
{
	struct img bg = img_new(W, H, 0), alone = img_new(W, H, 0), cov = img_new(W, H, 0);
	struct img im = img_new(W, H, 0);
	struct raster_point star[5];
	uint32_t five = 5;
	const struct raster_stencil_test write = {
		RASTER_STENCIL_ALWAYS, 1, 255, RASTER_STENCIL_KEEP, RASTER_STENCIL_REPLACE, 255};
	const struct raster_stencil_test equal = {
		RASTER_STENCIL_EQUAL, 1, 255, RASTER_STENCIL_KEEP, RASTER_STENCIL_KEEP, 255};
	struct raster_target t = {&stencil, &write, NULL, NULL, RASTER_MASK_REPLACE, true};
	struct raster_style st = raster_style_default();

	for (int i = 0; i < 5; i++) {
		double a = 4 * M_PI * i / 5 + 0.3;

		star[i] = (struct raster_point){26 + 20 * sin(a), 21 - 19 * cos(a)};
	}
	fill_random(&bg);
	copy_img(&alone, &bg);
	copy_img(&im, &bg);
	picture(&alone);
	coverage(&cov, star, &five, 1, RASTER_AA_NONE, RASTER_FILL_NONZERO, 0);
	memset(sv, 0, sizeof(sv));
	st.aa = RASTER_AA_NONE;
	im.s.target = &t;
	CHECK(raster_fill_polygon(ctx, &im.s, star, &five, 1, &st) == 0, "star");
	CHECK(img_same(&im, &bg), "no_color drew");
	t.no_color = false;
	t.stencil_test = &equal;
	picture(&im);

	int inside = 0, bad = 0;

	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++) {
			bool in = px(&cov, x, y) >> 24 == 255;
			uint32_t want = in ? px(&alone, x, y) : px(&bg, x, y);

			inside += in;
			CHECK(sv[y * W + x] == in, "stencil at %d,%d", x, y);
			if (px(&im, x, y) != want && bad++ < 5)
				CHECK(false, "at %d,%d (%s): %08x, want %08x", x, y,
				      in ? "in" : "out", px(&im, x, y), want);
		}
	CHECK(inside > 300 && inside < W * H / 2, "the star covers %d pixels", inside);
	img_free(&bg), img_free(&alone), img_free(&cov), img_free(&im);
}

/*
 * Points for the winding trick: random, slivers, near-horizontal, huge,
 * each on the 1/256-px grid (a sliver's turn computed from points off it
 * need not have the sign of the triangle the rasterizer draws).
 */
static uint32_t hostile_polygon(int kind, struct raster_point *p)
{
	uint32_t n = (uint32_t)rnd_int(3, 14);

	for (uint32_t i = 0; i < n; i++) {
		switch (kind) {
		case 0:
			p[i] = (struct raster_point){rnd_in(-10, W + 10), rnd_in(-10, H + 10)};
			break;
		case 1: /* slivers: points close to one line */
			p[i].x = rnd_in(-10, W + 10);
			p[i].y = 5 + 0.6 * p[i].x + rnd_in(-0.02, 0.02);
			break;
		case 2: /* near-horizontal edges */
			p[i].x = rnd_in(-10, W + 10);
			p[i].y = rnd_int(2, H - 2) + (rnd() < 0.5 ? 0.5 : 0) + rnd_in(-1e-6, 1e-6);
			break;
		case 3: /* huge coordinates, mixed with near ones */
			p[i] = rnd() < 0.5
				       ? (struct raster_point){rnd_in(-1e7, 1e7), rnd_in(-1e7, 1e7)}
				       : (struct raster_point){rnd_in(0, W), rnd_in(0, H)};
			break;
		default: /* far beyond: 1e15 */
			p[i] = (struct raster_point){rnd_in(-1e15, 1e15), rnd_in(-1e15, 1e15)};
			if (rnd() < 0.3)
				p[i] = (struct raster_point){rnd_in(0, W), rnd_in(0, H)};
			break;
		}
		/* on the 1/256-px grid, as the rasterizer snaps them: a turn's sign is then exact
		 */
		p[i] = (struct raster_point){round(p[i].x * 256) / 256, round(p[i].y * 256) / 256};
	}
	return n;
}

/*
 * The winding number in the stencil: a polygon split into the fan
 * triangles (p0, pi, pi+1), each drawn aliased with INCR_WRAP when it
 * turns one way and DECR_WRAP the other, leaves the stencil not 0 exactly
 * at the pixels of the polygon's aliased nonzero fill.
 */
static void fan_triangles_count_the_winding(void)
{
	struct img cov = img_new(W, H, 0), im = img_new(W, H, 0);
	struct raster_stencil_test t = {RASTER_STENCIL_ALWAYS, 0,  255, RASTER_STENCIL_KEEP,
					RASTER_STENCIL_KEEP,   255};
	struct raster_target tg = {&stencil, &t, NULL, NULL, RASTER_MASK_REPLACE, true};
	struct raster_style st = raster_style_default();
	int failed = 0, set = 0;

	st.aa = RASTER_AA_NONE;
	im.s.target = &tg;
	for (int trial = 0; trial < 1500 && failed < 3; trial++) {
		struct raster_point p[14];
		int kind = trial % 5;
		uint32_t n = hostile_polygon(kind, p), three = 3;

		coverage(&cov, p, &n, 1, RASTER_AA_NONE, RASTER_FILL_NONZERO, 0);
		memset(sv, 0, sizeof(sv));
		for (uint32_t i = 1; i + 1 < n; i++) {
			struct raster_point tri[3] = {p[0], p[i], p[i + 1]};
			double turn = (p[i].x - p[0].x) * (p[i + 1].y - p[0].y) -
				      (p[i].y - p[0].y) * (p[i + 1].x - p[0].x);

			t.op_pass = turn > 0 ? RASTER_STENCIL_INCR_WRAP : RASTER_STENCIL_DECR_WRAP;
			CHECK(raster_fill_polygon(ctx, &im.s, tri, &three, 1, &st) == 0,
			      "triangle");
		}
		for (int i = 0; i < W * H; i++) {
			bool in = px(&cov, i % W, i / W) >> 24;

			set += in;
			if ((sv[i] != 0) != in) {
				failed++;
				CHECK(false, "kind %d trial %d n %u at %d,%d: stencil %u, fill %d",
				      kind, trial, n, i % W, i / W, sv[i], in);
				break;
			}
		}
	}
	CHECK(set > 100000, "only %d pixels set in all", set);
	img_free(&cov), img_free(&im);
}

/* A random convex polygon, clockwise on screen (y down), of 3 .. 8 points. */
static uint32_t convex(struct raster_point *p)
{
	uint32_t n = (uint32_t)rnd_int(3, 8);
	double cx = rnd_in(5, W - 5), cy = rnd_in(5, H - 5), r = rnd_in(4, 30), a0 = rnd_in(0, 7);
	double step = 2 * M_PI / n;

	for (uint32_t i = 0; i < n; i++) {
		double a = a0 + step * (i + rnd_in(-0.3, 0.3));

		p[i] = (struct raster_point){cx + r * cos(a), cy + r * sin(a)};
	}
	return n;
}

static struct oracle_image *exact(const struct raster_point *p, uint32_t n)
{
	struct oracle_image *img = oracle_image_create(W, H);

	oracle_area(img, (const struct oracle_pt *)p, &n, 1);
	return img;
}

/* The part of convex a (na points) inside convex b, both clockwise: Sutherland-Hodgman. */
static uint32_t intersect(const struct raster_point *a, uint32_t na, const struct raster_point *b,
			  uint32_t nb, struct raster_point *out)
{
	struct raster_point buf[2][64];
	uint32_t n = na;

	memcpy(buf[0], a, na * sizeof(*a));
	for (uint32_t e = 0; e < nb && n; e++) {
		struct raster_point p = b[e], q = b[(e + 1) % nb], *src = buf[e & 1],
				    *dst = buf[~e & 1];
		uint32_t m = 0;

		for (uint32_t i = 0; i < n; i++) {
			struct raster_point u = src[i], v = src[(i + 1) % n];
			double su = (q.x - p.x) * (u.y - p.y) - (q.y - p.y) * (u.x - p.x);
			double sv_ = (q.x - p.x) * (v.y - p.y) - (q.y - p.y) * (v.x - p.x);

			if (su >= 0)
				dst[m++] = u;
			if ((su >= 0) != (sv_ >= 0)) {
				double t = su / (su - sv_);

				dst[m++] = (struct raster_point){u.x + t * (v.x - u.x),
								 u.y + t * (v.y - u.y)};
			}
		}
		n = m;
	}
	memcpy(out, buf[nb & 1], n * sizeof(*out));
	return n;
}

/*
 * The clip mask: shape A's exact coverage written into a mask (REPLACE),
 * then shape B drawn over a background through it: every channel within
 * 2.5/255 of bg + (fg - bg) cov_A cov_B, both exact coverages from the
 * oracle. Also measured: how far cov_A cov_B is from the area of A ∩ B at
 * the pixels both edges cross.
 */
static void mask_multiplies_coverages(void)
{
	struct img im = img_new(W, H, 0);
	struct raster_mask mask = {mv, W, H, W};
	struct raster_target write = {NULL, NULL, NULL, &mask, RASTER_MASK_REPLACE, true};
	struct raster_target clip = {NULL, NULL, &mask, NULL, RASTER_MASK_REPLACE, false};
	struct raster_style st = raster_style_default();
	double worst = 0, prod_max = 0, prod_sum = 0, mask_err = 0;
	long prod_n = 0;

	for (int trial = 0; trial < 600; trial++) {
		struct raster_point a[8], b[8], ab[80];
		uint32_t na = convex(a), nb = convex(b), nab = intersect(a, na, b, nb, ab);
		struct oracle_image *ca = exact(a, na), *cb = exact(b, nb), *cab = exact(ab, nab);
		uint32_t bg = 0xff000000u | (uint32_t)rnd_int(0, 0xffffff);
		uint32_t fg = 0xff000000u | (uint32_t)rnd_int(0, 0xffffff);

		for (size_t i = 0; i < (size_t)im.s.stride * H; i++)
			im.px[i] = bg;
		memset(mv, rnd_int(0, 255), sizeof(mv));
		im.s.target = &write;
		st.color = fg;
		CHECK(raster_fill_polygon(ctx, &im.s, a, &na, 1, &st) == 0, "A");
		im.s.target = &clip;
		CHECK(raster_fill_polygon(ctx, &im.s, b, &nb, 1, &st) == 0, "B");
		for (int y = 0; y < H; y++)
			for (int x = 0; x < W; x++) {
				double ka = ca->cov[y * W + x], kb = cb->cov[y * W + x];
				double kab = nab >= 3 ? cab->cov[y * W + x] : 0;

				for (int k = 0; k < 3; k++) {
					double f = fg >> 8 * k & 255, g = bg >> 8 * k & 255;
					double e = fabs((px(&im, x, y) >> 8 * k & 255) -
							(g + (f - g) * ka * kb));

					worst = fmax(worst, e);
				}
				mask_err = fmax(mask_err, fabs(mv[y * W + x] - 255 * ka));
				if (ka > 0 && ka < 1 && kb > 0 && kb < 1) {
					double e = 255 * fabs(ka * kb - kab);

					prod_max = fmax(prod_max, e);
					prod_sum += e;
					prod_n++;
				}
			}
		oracle_image_destroy(ca), oracle_image_destroy(cb), oracle_image_destroy(cab);
	}
	CHECK(worst <= 2.5, "a pixel %g/255 from colour x cov_A x cov_B", worst);
	CHECK(mask_err <= 1, "the mask %g/255 from cov_A", mask_err);
	CHECK(prod_n > 1000, "only %ld pixels where both edges cross", prod_n);
	printf("# clip mask: mask within %.3f/255 of cov_A, pixels within %.3f/255 of fg cov_A "
	       "cov_B over bg\n",
	       mask_err, worst);
	printf("# cov_A cov_B against the area of A ∩ B where both edges cross (%ld pixels): "
	       "max %.1f/255, mean %.2f/255\n",
	       prod_n, prod_max, prod_sum / (double)prod_n);
	img_free(&im);
}

static uint32_t mul255(uint32_t a, uint32_t b)
{
	return (a * b + 127) / 255;
}

/* mask_out's value d after mask_op of coverage cc at a pixel in the clip or not. */
static uint32_t ref_mask(enum raster_mask_op op, bool clipped, uint32_t d, uint32_t cc)
{
	switch (op) {
	case RASTER_MASK_REPLACE:
		return clipped ? cc : d;
	case RASTER_MASK_INTERSECT:
		return clipped ? mul255(d, cc) : d;
	case RASTER_MASK_UNION:
		return cc + mul255(d, 255 - cc);
	default:
		return mul255(d, 255 - cc);
	}
}

/*
 * Every mask op, a clip mask (the same buffer as mask_out, or another)
 * and a stencil test, on random values, against the scalar formulas of
 * raster.h: an antialiased polygon whose coverage c (captured alone)
 * becomes c m / 255, 0 where the stencil fails.
 */
static void mask_ops_match_the_reference(void)
{
	static uint8_t other[W * H], before[W * H], in[W * H], sbefore[W * H];
	struct img im = img_new(W, H, 0), cov = img_new(W, H, 0);
	struct raster_mask mo = {mv, W, H, W}, mi = {other, W, H, W};
	struct raster_stencil_test t = {RASTER_STENCIL_LESS, 100, 255, RASTER_STENCIL_KEEP,
					RASTER_STENCIL_KEEP, 255};
	struct raster_target tg = {&stencil, &t, &mi, &mo, RASTER_MASK_REPLACE, false};
	struct raster_style st = raster_style_default();
	int bad = 0;

	for (int trial = 0; trial < 200 && bad < 5; trial++) {
		struct raster_point p[8];
		uint32_t n = convex(p);
		bool shared = trial % 2;

		tg.mask_op = (enum raster_mask_op)(trial / 2 % RASTER_MASK_OP_COUNT);
		tg.clip_mask = shared ? &mo : trial % 3 ? &mi : NULL;
		tg.stencil = trial % 5 ? &stencil : NULL;
		st.aa = (enum raster_aa)rnd_int(0, RASTER_AA_COUNT - 1);
		for (int i = 0; i < W * H; i++) {
			mv[i] = (uint8_t)rnd_int(0, 255);
			other[i] = rnd() < 0.2 ? 0 : (uint8_t)rnd_int(0, 255);
			sv[i] = (uint8_t)rnd_int(0, 255);
		}
		memcpy(before, mv, sizeof(mv));
		memcpy(sbefore, sv, sizeof(sv));
		memcpy(in, shared ? mv : other, sizeof(in));
		im.s.clip = (struct raster_rect){3, 2, W - 4, H - 1};
		im.s.target = &tg;
		st.seed = (uint32_t)trial;
		cov.s.clip = im.s.clip;
		coverage(&cov, p, &n, 1, st.aa, RASTER_FILL_NONZERO, st.seed);
		CHECK(raster_fill_polygon(ctx, &im.s, p, &n, 1, &st) == 0, "draws");
		for (int i = 0; i < W * H; i++) {
			int x = i % W, y = i / W;
			bool clipped = x >= 3 && x < W - 4 && y >= 2 && y < H - 1;
			uint32_t c = clipped ? px(&cov, x, y) >> 24 : 0,
				 m = tg.clip_mask ? in[i] : 255;
			bool frag = c && m;
			bool pass = !tg.stencil || !frag || 100 < sbefore[i];
			uint32_t cc = frag && pass ? mul255(c, m) : 0, d = before[i];
			uint32_t want = ref_mask(tg.mask_op, clipped, d, cc);

			if (mv[i] != want && bad++ < 5)
				CHECK(false,
				      "op %d clip %s aa %d at %d,%d: %u, want %u (c %u m %u d %u)",
				      tg.mask_op, shared ? "shared" : "other", st.aa, x, y, mv[i],
				      want, c, m, d);
			CHECK(sv[i] == sbefore[i], "KEEP wrote the stencil");
		}
	}
	img_free(&im), img_free(&cov);
}

/* A few rects of one value each over v (so that long runs share a value), then noise in one. */
static void blocks(uint8_t *v, uint8_t near, bool binary)
{
	memset(v, binary ? 255 : near, W * H);
	for (int k = 0; k < 6; k++) {
		int x0 = rnd_int(0, W - 1), y0 = rnd_int(0, H - 1);
		int x1 = rnd_int(x0 + 1, W), y1 = rnd_int(y0 + 1, H);
		uint8_t b = binary ? (uint8_t)(rnd() < 0.5 ? 0 : 255) : rnd_near(near);
		bool noise = k == 5 && !binary;

		for (int y = y0; y < y1; y++)
			for (int x = x0; x < x1; x++)
				v[y * W + x] = noise ? rnd_near(near) : b;
	}
}

/*
 * Random polygons (both aa modes, both rules, every operator) through
 * every func, op_pass and op_fail on a stencil of rects of one value
 * (long runs that share a value, as the apply step takes them) and a
 * clip mask of rects of 0 and 255, against a reference made
 * independently: the plain draw where the pixel's coverage (captured
 * alone) is not 0, its clip mask is 255 and the test passes, the
 * background elsewhere; the stencil and mask_out by the formulas.
 */
static void random_scenes_match_a_per_pixel_reference(void)
{
	static uint8_t before[W * H], clipv[W * H], mbefore[W * H];
	struct img bg = img_new(W, H, 0), plain = img_new(W, H, 0), cov = img_new(W, H, 0);
	struct img im = img_new(W, H, 0);
	struct raster_mask cm = {clipv, W, H, W}, mo = {mv, W, H, W};
	int bad = 0;

	for (int k = 0;
	     k < RASTER_STENCIL_FUNC_COUNT * RASTER_STENCIL_OP_COUNT * RASTER_STENCIL_OP_COUNT &&
	     bad < 5;
	     k++) {
		struct raster_stencil_test t = {
			(enum raster_stencil_func)(k % RASTER_STENCIL_FUNC_COUNT),
			(uint8_t)rnd_int(0, 255),
			rnd() < 0.5 ? 255 : (uint8_t)rnd_int(0, 255),
			(enum raster_stencil_op)(k / RASTER_STENCIL_FUNC_COUNT %
						 RASTER_STENCIL_OP_COUNT),
			(enum raster_stencil_op)(k / RASTER_STENCIL_FUNC_COUNT /
						 RASTER_STENCIL_OP_COUNT),
			rnd() < 0.5 ? 255 : (uint8_t)rnd_int(0, 255),
		};
		struct raster_target tg = {
			&stencil,
			&t,
			rnd() < 0.5 ? &cm : NULL,
			rnd() < 0.5 ? &mo : NULL,
			(enum raster_mask_op)rnd_int(0, RASTER_MASK_OP_COUNT - 1),
			false};
		struct raster_style st = raster_style_default();
		struct raster_point p[8];
		uint32_t n = convex(p);

		st.aa = (enum raster_aa)rnd_int(0, RASTER_AA_COUNT - 1);
		st.rule = rnd() < 0.5 ? RASTER_FILL_NONZERO : RASTER_FILL_EVEN_ODD;
		st.blend = (enum raster_blend)rnd_int(0, RASTER_BLEND_COUNT - 1);
		st.color = rnd() < 0.5 ? 0xff000000u | (uint32_t)rnd_int(0, 0xffffff)
				       : (uint32_t)rnd_int(0, 0x7f) << 24 |
						 (uint32_t)rnd_int(0, 0xffffff);
		st.seed = (uint32_t)k;
		fill_random(&bg);
		blocks(sv, t.ref, false);
		blocks(clipv, 0, true);
		for (int i = 0; i < W * H; i++)
			mv[i] = (uint8_t)rnd_int(0, 255);
		memcpy(before, sv, sizeof(sv));
		memcpy(mbefore, mv, sizeof(mv));
		copy_img(&plain, &bg);
		copy_img(&im, &bg);
		plain.s.clip = im.s.clip = cov.s.clip = (struct raster_rect){
			rnd_int(-2, 10), rnd_int(-2, 8), rnd_int(40, W + 2), rnd_int(30, H + 2)};
		coverage(&cov, p, &n, 1, st.aa, st.rule, st.seed);
		plain.s.target = NULL;
		CHECK(raster_fill_polygon(ctx, &plain.s, p, &n, 1, &st) == 0, "plain draw");
		im.s.target = &tg;
		CHECK(raster_fill_polygon(ctx, &im.s, p, &n, 1, &st) == 0, "draw through");
		for (int i = 0; i < W * H && bad < 5; i++) {
			int x = i % W, y = i / W;
			struct raster_rect c = im.s.clip;
			bool clipped = x >= c.x0 && x < c.x1 && y >= c.y0 && y < c.y1;
			uint32_t cv = px(&cov, x, y) >> 24, m = tg.clip_mask ? clipv[i] : 255;
			bool frag = cv && m;
			unsigned v = before[i];
			bool pass = ref_passes(t.func, t.ref & t.mask, v & t.mask);
			unsigned nv = ref_op(pass ? t.op_pass : t.op_fail, v, t.ref);
			unsigned want_v = frag ? (v & ~t.write_mask) | (nv & t.write_mask) : v;
			uint32_t want = frag && pass ? px(&plain, x, y) : px(&bg, x, y);
			uint32_t want_m = tg.mask_out ? ref_mask(tg.mask_op, clipped, mbefore[i],
								 frag && pass ? cv : 0)
						      : mbefore[i];

			if (sv[i] != want_v || px(&im, x, y) != want || mv[i] != want_m) {
				bad++;
				CHECK(false,
				      "func %d ops %d/%d aa %d op %d at %d,%d: stencil %02x->%02x "
				      "want %02x, pixel %08x want %08x, mask %u want %u",
				      t.func, t.op_pass, t.op_fail, st.aa, st.blend, x, y, v, sv[i],
				      want_v, px(&im, x, y), want, mv[i], want_m);
			}
		}
	}
	img_free(&bg), img_free(&plain), img_free(&cov), img_free(&im);
}

/*
 * Scratch a draw through a target finds (left by the draws before it, or
 * handed back by the heap full of other bytes) is cleared over the draw's
 * box: small polygons and their motions at random places, every fifth
 * after the scratch was given back and a block of its size was filled
 * with ones and freed (the next malloc of that size takes those bytes),
 * drawn through a stencil that passes everywhere, are the plain draw's
 * pixels.
 */
static void scratch_is_cleared_over_each_box(void)
{
	struct raster_stencil_test t = {RASTER_STENCIL_ALWAYS, 0, 255, RASTER_STENCIL_KEEP,
					RASTER_STENCIL_KEEP, 255};
	struct raster_target tg = {&stencil, &t, NULL, NULL, RASTER_MASK_REPLACE, false};
	struct img bg = img_new(W, H, 0), plain = img_new(W, H, 0), im = img_new(W, H, 0);
	int bad = 0;

	for (int k = 0; k < 400 && bad < 5; k++) {
		struct raster_style st = raster_style_default();
		double cx = rnd_in(-4, W + 4), cy = rnd_in(-4, H + 4), r = rnd_in(1, 9);
		struct raster_pose still = {0, 0, 0, 1}, moved = {rnd_in(-6, 6), rnd_in(-6, 6),
								   rnd_in(-1, 1), 1};
		struct raster_motion mo = {{cx, cy}, still, moved, 4, RASTER_TIME_REGULAR, 1};
		struct raster_point p[4];
		uint32_t n = 4;
		bool motion = k & 1;
		int e0, e1;

		if (k % 5 == 0) {
			void *junk = malloc(16384);

			raster_ctx_trim(ctx, 0);
			if (junk)
				memset(junk, 0xff, 16384);
			free(junk);
		}
		for (uint32_t i = 0; i < n; i++)
			p[i] = (struct raster_point){cx + r * cos(i * M_PI / 2 + r),
						     cy + r * sin(i * M_PI / 2 + r)};
		st.aa = (enum raster_aa)rnd_int(0, RASTER_AA_COUNT - 1);
		st.color = 0x80000000u | (uint32_t)rnd_int(0, 0xffffff);
		fill_random(&bg);
		copy_img(&plain, &bg);
		copy_img(&im, &bg);
		plain.s.target = NULL;
		im.s.target = &tg;
		e0 = motion ? raster_fill_polygon_motion(ctx, &plain.s, p, &n, 1, &mo, &st)
			    : raster_fill_polygon(ctx, &plain.s, p, &n, 1, &st);
		e1 = motion ? raster_fill_polygon_motion(ctx, &im.s, p, &n, 1, &mo, &st)
			    : raster_fill_polygon(ctx, &im.s, p, &n, 1, &st);
		CHECK(e0 == 0 && e1 == 0, "draws: %d %d", e0, e1);
		for (int i = 0; i < W * H && bad < 5; i++)
			if (im.px[i] != plain.px[i] && bad++ < 5)
				CHECK(false, "%s %d aa %d at %d,%d: %08x through, %08x plain",
				      motion ? "motion" : "polygon", k, st.aa, i % W, i / W, im.px[i],
				      plain.px[i]);
	}
	img_free(&bg), img_free(&plain), img_free(&im);
}

static void clears_stay_in_their_rect(void)
{
	struct raster_mask mask = {mv, W, H, W};
	struct raster_rect r = {-5, 7, 20, 1000};

	memset(sv, 9, sizeof(sv));
	memset(mv, 9, sizeof(mv));
	CHECK(raster_stencil_clear(&stencil, &r, 3) == 0, "stencil clear");
	CHECK(raster_mask_clear(&mask, &r, 4) == 0, "mask clear");
	for (int i = 0; i < W * H; i++) {
		bool in = i % W < 20 && i / W >= 7;

		CHECK(sv[i] == (in ? 3 : 9) && mv[i] == (in ? 4 : 9), "at %d", i);
	}
	CHECK(raster_mask_clear(&mask, NULL, 1) == 0 && mv[0] == 1 && mv[W * H - 1] == 1, "all");
	mask.stride = W - 1;
	CHECK(raster_mask_clear(&mask, NULL, 2) == -EINVAL && mv[0] == 1, "bad stride");
	CHECK(raster_stencil_clear(NULL, NULL, 2) == -EINVAL, "NULL");
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(funcs_and_ops_match_the_reference);
	RUN(star_clips_a_picture);
	RUN(fan_triangles_count_the_winding);
	RUN(mask_multiplies_coverages);
	RUN(mask_ops_match_the_reference);
	RUN(random_scenes_match_a_per_pixel_reference);
	RUN(scratch_is_cleared_over_each_box);
	RUN(clears_stay_in_their_rect);
	raster_ctx_destroy(ctx);
	return check_done();
}
