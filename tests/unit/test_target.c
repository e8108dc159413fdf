/* SPDX-License-Identifier: MIT */
/*
 * Draws through a target against the same draws without one, and the
 * private interface (target.h) that other draws capture and apply with
 * against the public draws: a stencil
 * test that always passes and keeps the stencil, with no mask, changes no
 * pixel of any draw kind in any aa mode under any operator (but for the
 * second rounding of per-pixel colours, bounded below); failing input and
 * a scratch limit leave the pixels, the stencil, the masks and the depth
 * buffer as they were.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../image.h"
#include "blend.h"
#include "raster.h"
#include "target.h"

#define RNG_SEED 0x7a46e75eed5ull
#include "../rng.h"

#define W 61
#define H 47

static struct raster_ctx *ctx;

/* A random premultiplied pixel. */
static uint32_t rnd_pixel(void)
{
	uint32_t a = (uint32_t)rnd_int(0, 255), p = a << 24;

	for (int k = 0; k < 3; k++)
		p |= (uint32_t)rnd_int(0, (int)a) << 8 * k;
	return p;
}

/* A random straight-alpha colour, opaque half of the time. */
static uint32_t rnd_color(void)
{
	uint32_t a = rnd() < 0.5 ? 255 : (uint32_t)rnd_int(0, 255);

	return a << 24 | ((uint32_t)rnd_int(0, 0xffffff));
}

static void fill_random(struct img *im)
{
	for (size_t i = 0; i < (size_t)im->s.stride * H; i++)
		im->px[i] = rnd_pixel();
}

static uint8_t stencil_v[W * H];
static float depth_z[2][W * H];

enum kind {
	POLYGON,
	RECT,
	LINE,
	LINES,
	STROKE,
	MESH_SOLID,
	MESH_COLOR,
	MESH_TEX,
	IMAGE,
	KIND_COUNT
};
static const char *const kind_name[KIND_COUNT] = {
	"polygon",	     "rect",	      "line",  "lines", "stroke", "mesh",
	"mesh+colour+depth", "textured mesh", "image",
};

/* One random draw of a kind, drawn the same way on any surface. */
struct draw {
	enum kind kind;
	struct raster_style style;
	struct raster_point pts[16];
	uint32_t npts;
	bool closed;
	struct raster_vertex vx[12];
	uint32_t nvx;
	struct raster_depth_test test;
	bool white_texel; /* an image drawn with one opaque white texel: its coverage */
};

static uint32_t texels[8 * 8];
static struct raster_texture tex = {texels, 8, 8, 8, NULL, false};
static struct raster_sampler sampler = {&tex, RASTER_FILTER_BILINEAR, RASTER_WRAP_REPEAT,
					RASTER_WRAP_CLAMP};
static const uint32_t white_px = 0xffffffffu;
static struct raster_texture white_tex = {&white_px, 1, 1, 1, NULL, true};
static struct raster_sampler white_sampler = {&white_tex, RASTER_FILTER_BILINEAR,
					      RASTER_WRAP_REPEAT, RASTER_WRAP_CLAMP};

static struct raster_point rnd_point(double margin)
{
	return (struct raster_point){rnd_in(-margin, W + margin), rnd_in(-margin, H + margin)};
}

static void make_quad(struct draw *d)
{
	double x0 = rnd_in(-5, W / 2), y0 = rnd_in(-5, H / 2);
	double x1 = x0 + rnd_in(4, W), y1 = y0 + rnd_in(4, H), e = rnd_in(0, 3);
	int how = rnd_int(0, 2);

	if (how == 0) { /* texels 1:1 */
		x0 = floor(x0), y0 = floor(y0), x1 = x0 + 8, y1 = y0 + 8, e = 0;
	} else if (how == 1) { /* a scaled rectangle */
		e = 0;
	}
	d->pts[0] = (struct raster_point){x0, y0};
	d->pts[1] = (struct raster_point){x1, y0 + e};
	d->pts[2] = (struct raster_point){x1 + e, y1};
	d->pts[3] = (struct raster_point){x0 - e, y1};
	d->npts = 4;
}

static void make_mesh(struct draw *d, bool uv)
{
	d->nvx = 3 * (uint32_t)rnd_int(1, 4);
	for (uint32_t i = 0; i < d->nvx; i++) {
		struct raster_point p = rnd_point(6);

		d->vx[i] = (struct raster_vertex){
			p.x,	    p.y, rnd_in(0, 1), 1, rnd_in(-0.5, 1.5), rnd_in(-0.5, 1.5),
			rnd_color()};
	}
	(void)uv;
}

static struct draw make_draw(enum kind k, enum raster_aa aa, enum raster_blend op)
{
	struct draw d = {.kind = k, .style = raster_style_default()};

	d.style.aa = aa;
	d.style.blend = op;
	d.style.color = rnd_color();
	d.style.seed = (uint32_t)rnd_int(0, 1000);
	d.style.rule = rnd() < 0.5 ? RASTER_FILL_NONZERO : RASTER_FILL_EVEN_ODD;
	switch (k) {
	case POLYGON:
		d.npts = (uint32_t)rnd_int(3, 9);
		for (uint32_t i = 0; i < d.npts; i++)
			d.pts[i] = rnd_point(8);
		break;
	case RECT:
		d.pts[0] = rnd_point(4);
		d.pts[1] = (struct raster_point){rnd_in(-W / 2, W / 2), rnd_in(-H / 2, H / 2)};
		break;
	case LINE:
	case LINES:
		/* lines in bands of rows 12 apart: no pixel is drawn by two of them */
		d.npts = k == LINE ? 2 : 8;
		d.style.line_width = rnd() < 0.5 ? 0 : rnd_in(1, 3);
		for (uint32_t i = 0; i < d.npts; i++)
			d.pts[i] = (struct raster_point){rnd_in(-4, W + 4),
							 12 * (i / 2) + rnd_in(3, 9)};
		break;
	case STROKE:
		d.npts = (uint32_t)rnd_int(1, 6);
		d.closed = rnd() < 0.5;
		d.style.line_width = rnd() < 0.4 ? rnd_in(0, 1) : rnd_in(1, 9);
		d.style.join = (enum raster_join)rnd_int(0, RASTER_JOIN_COUNT - 1);
		d.style.cap = (enum raster_cap)rnd_int(0, RASTER_CAP_COUNT - 1);
		for (uint32_t i = 0; i < d.npts; i++)
			d.pts[i] = rnd_point(6);
		break;
	case MESH_SOLID:
	case MESH_COLOR:
	case MESH_TEX:
		make_mesh(&d, k == MESH_TEX);
		d.test = (struct raster_depth_test){(enum raster_depth_func)rnd_int(1, 7),
						    rnd() < 0.7};
		break;
	default:
		make_quad(&d);
		break;
	}
	return d;
}

static int draw_on(struct raster_surface *s, const struct draw *d, struct raster_depth *depth)
{
	const struct raster_style *st = &d->style;
	uint32_t attrs = d->kind == MESH_COLOR ? RASTER_VERTEX_COLOR | RASTER_VERTEX_Z
			 : d->kind == MESH_TEX ? RASTER_VERTEX_UV | RASTER_VERTEX_COLOR
					       : 0;
	struct raster_mesh mesh = {d->vx,
				   d->nvx,
				   attrs,
				   NULL,
				   d->nvx,
				   RASTER_TRIANGLES,
				   d->kind == MESH_TEX ? &sampler : NULL};

	switch (d->kind) {
	case POLYGON:
		return raster_fill_polygon(ctx, s, d->pts, &d->npts, 1, st);
	case RECT:
		return raster_fill_rect(ctx, s, d->pts[0].x, d->pts[0].y, d->pts[1].x, d->pts[1].y,
					st);
	case LINE:
		return raster_draw_line(ctx, s, d->pts[0], d->pts[1], st);
	case LINES:
		return raster_draw_lines(ctx, s, d->pts, d->npts / 2, st);
	case STROKE:
		return raster_stroke_polyline(ctx, s, d->pts, d->npts, d->closed, st);
	case MESH_COLOR:
		return raster_draw_mesh(ctx, s, &mesh, st, depth, &d->test);
	case MESH_SOLID:
	case MESH_TEX:
		return raster_draw_mesh(ctx, s, &mesh, st, NULL, NULL);
	default:
		return raster_draw_image(ctx, s, d->white_texel ? &white_sampler : &sampler, d->pts,
					 st);
	}
}

/*
 * How many times the draw sets each pixel: only an aliased hairline
 * polyline sets a pixel twice (where its segments meet), which a target
 * blends once; 1 for every pixel of any other draw.
 */
static void hits(const struct draw *d, struct img *count)
{
	struct raster_style one = d->style;

	memset(count->px, 0, sizeof(uint32_t) * (size_t)count->s.stride * H);
	if (d->kind != STROKE || d->style.line_width > 1 || d->style.aa != RASTER_AA_NONE)
		return;
	one.color = 0x01010101u;
	one.blend = RASTER_BLEND_ADD;
	for (uint32_t i = 0; i + 1 < d->npts; i++)
		raster_draw_line(ctx, &count->s, d->pts[i], d->pts[i + 1], &one);
	if (d->closed && d->npts > 2)
		raster_draw_line(ctx, &count->s, d->pts[d->npts - 1], d->pts[0], &one);
}

/* Whether the draw's colour varies per pixel and the operator rounds s' = c s a second time. */
static int rounding_bound(const struct draw *d)
{
	bool colors = d->kind == MESH_COLOR || d->kind == MESH_TEX || d->kind == IMAGE;

	if (!colors || d->style.blend == RASTER_BLEND_SRC_OVER ||
	    d->style.blend == RASTER_BLEND_ADD)
		return 0;
	return d->style.blend == RASTER_BLEND_MULTIPLY ? 2 : 1;
}

static int channel_diff(uint32_t a, uint32_t b)
{
	int m = 0;

	for (int k = 0; k < 4; k++) {
		int e = abs((int)(a >> 8 * k & 255) - (int)(b >> 8 * k & 255));

		m = e > m ? e : m;
	}
	return m;
}

static int worst[KIND_COUNT][RASTER_BLEND_COUNT];

/* One draw with and without a target that always passes and keeps. */
static void compare_once(const struct draw *d, struct raster_rect clip)
{
	struct img plain = img_new(W, H, 0), through = img_new(W, H, 0), once = img_new(W, H, 0);
	struct img count = img_new(W, H, 0);
	struct raster_stencil st = {stencil_v, W, H, W};
	struct raster_stencil_test test = {RASTER_STENCIL_ALWAYS,    (uint8_t)rnd_int(0, 255),
					   (uint8_t)rnd_int(0, 255), RASTER_STENCIL_KEEP,
					   RASTER_STENCIL_KEEP,	     (uint8_t)rnd_int(0, 255)};
	struct raster_target t = {&st, &test, NULL, NULL, RASTER_MASK_REPLACE, false};
	struct raster_depth z0 = {depth_z[0], W, H, W}, z1 = {depth_z[1], W, H, W};
	uint8_t before[W * H];

	fill_random(&plain);
	memcpy(through.px, plain.px, sizeof(uint32_t) * (size_t)plain.s.stride * H);
	memcpy(once.px, plain.px, sizeof(uint32_t) * (size_t)plain.s.stride * H);
	for (int i = 0; i < W * H; i++) {
		stencil_v[i] = (uint8_t)rnd_int(0, 255);
		depth_z[0][i] = depth_z[1][i] = (float)rnd_in(0, 1);
	}
	memcpy(before, stencil_v, sizeof(before));
	plain.s.clip = through.s.clip = once.s.clip = clip;
	through.s.target = &t;

	int e0 = draw_on(&plain.s, d, &z0), e1 = draw_on(&through.s, d, &z1);

	CHECK(e0 == 0 && e1 == 0, "%s: %d %d", kind_name[d->kind], e0, e1);
	CHECK(!memcmp(before, stencil_v, sizeof(before)), "%s: KEEP changed the stencil",
	      kind_name[d->kind]);
	CHECK(!memcmp(depth_z[0], depth_z[1], sizeof(depth_z[0])), "%s aa %d: depth differs",
	      kind_name[d->kind], d->style.aa);
	hits(d, &count);

	struct raster_style full = d->style;

	full.aa = RASTER_AA_NONE;
	for (int y = 0; y < H; y++) {
		for (int x = 0; x < W; x++) {
			uint32_t want = px(&plain, x, y);

			if (px(&count, x, y) >> 24 >= 2) {
				raster_fill_rect(ctx, &once.s, x, y, 1, 1, &full);
				want = px(&once, x, y);
			}

			int e = channel_diff(want, px(&through, x, y));
			int *w = &worst[d->kind][d->style.blend];

			*w = e > *w ? e : *w;
			CHECK(e <= rounding_bound(d), "%s aa %d op %d at %d,%d: %08x, want %08x",
			      kind_name[d->kind], d->style.aa, d->style.blend, x, y,
			      px(&through, x, y), want);
			if (e > rounding_bound(d))
				goto out;
		}
	}
out:
	img_free(&plain), img_free(&through), img_free(&once), img_free(&count);
}

static struct raster_rect rnd_clip(void)
{
	if (rnd() < 0.5)
		return (struct raster_rect){0, 0, W, H};
	return (struct raster_rect){rnd_int(-3, W / 2), rnd_int(-3, H / 2), rnd_int(W / 2, W + 3),
				    rnd_int(H / 2, H + 3)};
}

static void always_keep_changes_no_pixel(void)
{
	for (uint32_t i = 0; i < 64; i++)
		texels[i] = rnd_pixel();
	for (int k = 0; k < KIND_COUNT; k++)
		for (int aa = 0; aa < RASTER_AA_COUNT; aa++)
			for (int op = 0; op < RASTER_BLEND_COUNT; op++)
				for (int n = 0; n < 3; n++) {
					struct draw d = make_draw((enum kind)k, (enum raster_aa)aa,
								  (enum raster_blend)op);

					compare_once(&d, rnd_clip());
				}
	for (int k = 0; k < KIND_COUNT; k++) {
		printf("# %-18s largest difference per operator (1/255):", kind_name[k]);
		for (int op = 0; op < RASTER_BLEND_COUNT; op++)
			printf(" %d", worst[k][op]);
		printf("\n");
	}
}

static uint8_t mask_v[W * H];

/* Everything a draw through a target may write, to tell whether it did. */
struct state {
	struct img im;
	uint8_t stencil[W * H], mask[W * H];
	float z[W * H];
};

static void save(struct state *st, const struct img *im)
{
	memcpy(st->im.px, im->px, sizeof(uint32_t) * (size_t)im->s.stride * H);
	memcpy(st->stencil, stencil_v, sizeof(st->stencil));
	memcpy(st->mask, mask_v, sizeof(st->mask));
	memcpy(st->z, depth_z[0], sizeof(st->z));
}

static bool same(const struct state *st, const struct img *im)
{
	return img_same(&st->im, im) && !memcmp(st->stencil, stencil_v, sizeof(st->stencil)) &&
	       !memcmp(st->mask, mask_v, sizeof(st->mask)) &&
	       !memcmp(st->z, depth_z[0], sizeof(st->z));
}

/* A target that writes everything: stencil INVERT on pass, the mask REPLACEd, the pixels. */
static struct raster_stencil the_stencil = {stencil_v, W, H, W};
static const struct raster_stencil_test invert = {
	RASTER_STENCIL_ALWAYS, 0, 255, RASTER_STENCIL_KEEP, RASTER_STENCIL_INVERT, 255};
static struct raster_mask the_mask = {mask_v, W, H, W};

static void randomize(struct img *im)
{
	fill_random(im);
	for (int i = 0; i < W * H; i++) {
		stencil_v[i] = (uint8_t)rnd_int(0, 255);
		mask_v[i] = (uint8_t)rnd_int(0, 255);
		depth_z[0][i] = (float)rnd_in(0, 1);
	}
}

/* A NaN in the draw's first point, or its first vertex. */
static void poison(struct draw *d)
{
	d->pts[0].x = NAN;
	d->vx[0].y = NAN;
}

static void failing_input_writes_nothing(void)
{
	struct img im = img_new(W, H, 0);
	struct state *st = malloc(sizeof(*st));
	struct raster_target t = {&the_stencil,	       &invert, &the_mask, &the_mask,
				  RASTER_MASK_REPLACE, false};
	struct raster_depth z = {depth_z[0], W, H, W};

	st->im = img_new(W, H, 0);
	im.s.target = &t;
	for (int k = 0; k < KIND_COUNT; k++) {
		struct draw d = make_draw((enum kind)k, RASTER_AA_EXACT, RASTER_BLEND_SRC);
		struct raster_stencil small = {stencil_v, W - 1, H, W};
		struct raster_stencil_test bad = invert;

		randomize(&im);
		save(st, &im);
		poison(&d);
		CHECK(draw_on(&im.s, &d, &z) == -EINVAL && same(st, &im), "%s: NaN", kind_name[k]);
		d = make_draw((enum kind)k, RASTER_AA_EXACT, RASTER_BLEND_SRC);
		t.stencil = &small;
		CHECK(draw_on(&im.s, &d, &z) == -EINVAL && same(st, &im), "%s: stencil's size",
		      kind_name[k]);
		t.stencil = &the_stencil;
		bad.op_pass = RASTER_STENCIL_OP_COUNT;
		t.stencil_test = &bad;
		CHECK(draw_on(&im.s, &d, &z) == -EINVAL && same(st, &im), "%s: stencil op",
		      kind_name[k]);
		t.stencil_test = NULL;
		CHECK(draw_on(&im.s, &d, &z) == -EINVAL && same(st, &im), "%s: no test",
		      kind_name[k]);
		t.stencil_test = &invert;
		t.mask_op = RASTER_MASK_OP_COUNT;
		CHECK(draw_on(&im.s, &d, &z) == -EINVAL && same(st, &im), "%s: mask op",
		      kind_name[k]);
		t.mask_op = RASTER_MASK_REPLACE;
		d.style.blend = RASTER_BLEND_COUNT;
		CHECK(draw_on(&im.s, &d, &z) == -EINVAL && same(st, &im), "%s: blend",
		      kind_name[k]);
		d.style.blend = RASTER_BLEND_SRC;
		CHECK(draw_on(&im.s, &d, &z) == 0 && !same(st, &im), "%s: the good draw writes",
		      kind_name[k]);
	}
	img_free(&st->im);
	free(st);
	img_free(&im);
}

/*
 * Under every limit of scratch from 0 up, in steps of 4 KiB, a draw
 * through a target fails with -E2BIG and writes nothing, until it fits.
 */
static void scratch_limit_writes_nothing(void)
{
	struct img im = img_new(W, H, 0);
	struct state *st = malloc(sizeof(*st));
	struct raster_target t = {&the_stencil,	       &invert, &the_mask, &the_mask,
				  RASTER_MASK_REPLACE, false};
	struct raster_depth z = {depth_z[0], W, H, W};
	struct raster_ctx *main_ctx = ctx;

	st->im = img_new(W, H, 0);
	im.s.target = &t;
	for (int k = 0; k < KIND_COUNT; k++) {
		struct draw d = make_draw((enum kind)k, RASTER_AA_EXACT, RASTER_BLEND_SRC_OVER);
		int err = -E2BIG;
		size_t limit = 0;

		for (; err == -E2BIG; limit += 4096) {
			ctx = raster_ctx_create();
			raster_ctx_set_limit(ctx, limit);
			randomize(&im);
			save(st, &im);
			err = draw_on(&im.s, &d, &z);
			CHECK(err == 0 || (err == -E2BIG && same(st, &im)), "%s: limit %zu: %d",
			      kind_name[k], limit, err);
			CHECK(raster_ctx_bytes(ctx) <= limit, "%s: %zu bytes past %zu",
			      kind_name[k], raster_ctx_bytes(ctx), limit);
			raster_ctx_trim(ctx, 0);
			CHECK(raster_ctx_bytes(ctx) == 0, "trim keeps %zu", raster_ctx_bytes(ctx));
			raster_ctx_destroy(ctx);
		}
		CHECK(limit > 4096 * 3, "%s fit in %zu bytes", kind_name[k], limit - 4096);
	}
	ctx = main_ctx;
	img_free(&st->im);
	free(st);
	img_free(&im);
}

/*
 * One context's scratch serves surfaces of any size in turn: polygons
 * through an always-passing target on surfaces of changing sizes (the
 * scratch's rows move with the width) are the plain ones, every time.
 */
static void scratch_follows_the_surface(void)
{
	static const int32_t sizes[][2] = {{W, H}, {17, 90}, {90, 17}, {1, 1},
					   {W, H}, {200, 3}, {3, 200}, {W, H}};
	uint8_t *sv = calloc(200 * 200, 1);
	struct raster_stencil_test always = {RASTER_STENCIL_ALWAYS, 0,	255, RASTER_STENCIL_KEEP,
					     RASTER_STENCIL_KEEP,   255};

	for (int round = 0; round < 40; round++) {
		const int32_t *wh = sizes[round % 8];
		struct img a = img_new(wh[0], wh[1], 0x80402010u),
			   b = img_new(wh[0], wh[1], 0x80402010u);
		struct raster_stencil st = {sv, wh[0], wh[1], wh[0]};
		struct raster_target t = {&st, &always, NULL, NULL, RASTER_MASK_REPLACE, false};
		struct raster_style style = raster_style_default();
		struct raster_point p[6];
		uint32_t n = 6;

		for (int i = 0; i < 6; i++)
			p[i] = (struct raster_point){rnd_in(-5, wh[0] + 5), rnd_in(-5, wh[1] + 5)};
		style.aa = (enum raster_aa)(round % RASTER_AA_COUNT);
		style.color = rnd_color();
		b.s.target = &t;
		CHECK(raster_fill_polygon(ctx, &a.s, p, &n, 1, &style) == 0 &&
			      raster_fill_polygon(ctx, &b.s, p, &n, 1, &style) == 0,
		      "draws");
		CHECK(img_same(&a, &b), "round %d, %dx%d: not the plain draw", round, wh[0], wh[1]);
		img_free(&a), img_free(&b);
	}
	free(sv);
}

/*
 * The interface other draws use: a polygon's coverage (and a mesh's
 * colours) captured with target_scratch and applied with target_apply
 * give the public draw's pixels and, through a target, its stencil, bit
 * for bit, under every aa mode and operator (SRC_OVER for the mesh's
 * colours, which every other operator rounds once more).
 */
static void scratch_and_apply_are_the_draw(void)
{
	static uint8_t sv2[W * H];
	struct img a = img_new(W, H, 0), b = img_new(W, H, 0);
	struct raster_stencil st = {stencil_v, W, H, W}, st2 = {sv2, W, H, W};
	const struct raster_stencil_test lequal = {
		RASTER_STENCIL_LEQUAL, 100, 0xf0, RASTER_STENCIL_INCR, RASTER_STENCIL_INVERT, 0x3f};
	struct raster_target ta = {&st, &lequal, NULL, NULL, RASTER_MASK_REPLACE, false};
	struct raster_target tb = {&st2, &lequal, NULL, NULL, RASTER_MASK_REPLACE, false};

	for (int round = 0; round < 4 * RASTER_AA_COUNT * RASTER_BLEND_COUNT; round++) {
		bool colors = round % 2, targeted = round / 2 % 2;
		int mode = round / 4;
		struct draw d = make_draw(colors ? MESH_COLOR : POLYGON,
					  (enum raster_aa)(mode % RASTER_AA_COUNT),
					  (enum raster_blend)(mode / RASTER_AA_COUNT));
		struct raster_rect box = {rnd_int(0, 10), rnd_int(0, 10), W, H};
		struct raster_surface cov, col;

		if (colors)
			d.style.blend = RASTER_BLEND_SRC_OVER;

		struct draw white = d;

		white.style.color = 0xffffffffu;
		white.style.blend = RASTER_BLEND_SRC_OVER;
		if (colors)
			white.kind = MESH_SOLID; /* the outline alone */
		fill_random(&a);
		memcpy(b.px, a.px, sizeof(uint32_t) * (size_t)a.s.stride * H);
		for (int i = 0; i < W * H; i++)
			stencil_v[i] = sv2[i] = (uint8_t)rnd_int(0, 255);
		a.s.clip = b.s.clip = box;
		a.s.target = targeted ? &ta : NULL;
		b.s.target = targeted ? &tb : NULL;
		CHECK(draw_on(&a.s, &d, NULL) == 0, "the draw");
		CHECK(target_scratch(ctx, &b.s, box, 0, &cov) == 0, "slot 0");
		CHECK(draw_on(&cov, &white, NULL) == 0, "coverage");
		if (colors) {
			CHECK(target_scratch(ctx, &b.s, box, 1, &col) == 0, "slot 1");
			CHECK(draw_on(&col, &d, NULL) == 0, "colours");
		}
		target_apply(&b.s, box, &cov, colors ? &col : NULL,
			     blend_premultiply(d.style.color), d.style.blend);
		CHECK(img_same(&a, &b), "round %d (%s, aa %d, op %d, %s): not the draw", round,
		      kind_name[d.kind], d.style.aa, d.style.blend, targeted ? "target" : "plain");
		CHECK(!memcmp(stencil_v, sv2, sizeof(sv2)), "round %d: stencils differ", round);
	}
	img_free(&a), img_free(&b);
}

/* A surface wide enough that a draw of up to 12 segments has its rows' spans taken. */
#define SW 384
#define SH 40

/*
 * Draws that try to put a pixel outside their rows' spans: a level and an
 * upright line, a thin diagonal from corner to corner, ends far beyond
 * the clip (and beyond 2^24, where the spans give way to the box), a
 * point with round caps, slivers that reach one row or one column of
 * their box, a triangle of far vertices, a sharp miter, square caps on a
 * wide diagonal, a batch of lines, a thin image quad and a polygon with
 * points far outside.
 */
#define EDGE_CASES 14

static struct draw edge_draw(int i, enum raster_aa aa)
{
	struct draw d = {.style = raster_style_default()};
	struct raster_point *p = d.pts;

	d.style.aa = aa;
	d.style.color = rnd_color();
	d.style.seed = (uint32_t)rnd_int(0, 1000);
	d.kind = LINE;
	d.npts = 2;
	d.style.line_width = rnd() < 0.5 ? 0 : rnd_in(1, 4);
	switch (i) {
	case 0:
		p[0] = (struct raster_point){-5, 10.3}, p[1] = (struct raster_point){SW + 5, 11.1};
		break;
	case 1:
		p[0] = (struct raster_point){200.5, -10},
		p[1] = (struct raster_point){200.5, SH + 9};
		break;
	case 2:
		p[0] = (struct raster_point){0.1, 0.1},
		p[1] = (struct raster_point){SW - 0.1, SH - 0.1};
		break;
	case 3:
		p[0] = (struct raster_point){-1e5, -1e4 + 7},
		p[1] = (struct raster_point){1e5, 1e4 + 9};
		break;
	case 4:
		p[0] = (struct raster_point){-1e9, 20.2}, p[1] = (struct raster_point){1e9, 21.7};
		break;
	case 5:
		d.kind = STROKE;
		d.npts = 1;
		d.style.line_width = 3;
		d.style.cap = RASTER_CAP_ROUND;
		p[0] = (struct raster_point){100.5, 20.5};
		break;
	case 6: /* within one row */
		d.kind = POLYGON;
		d.npts = 3;
		p[0] = (struct raster_point){10, 5.999}, p[1] = (struct raster_point){370, 6.001};
		p[2] = (struct raster_point){190, 6.0005};
		break;
	case 7: /* within one column */
		d.kind = POLYGON;
		d.npts = 3;
		p[0] = (struct raster_point){200.001, -3},
		p[1] = (struct raster_point){200.002, SH + 3};
		p[2] = (struct raster_point){200.9995, 20};
		break;
	case 8:
		d.kind = POLYGON;
		d.npts = 3;
		p[0] = (struct raster_point){-1e5, 20}, p[1] = (struct raster_point){1e5, 19};
		p[2] = (struct raster_point){200, 1e5};
		break;
	case 9:
		d.kind = STROKE;
		d.npts = 3;
		d.style.line_width = 3;
		d.style.join = RASTER_JOIN_MITER;
		d.style.miter_limit = 200;
		p[0] = (struct raster_point){10, 10}, p[1] = (struct raster_point){300, 20};
		p[2] = (struct raster_point){10, 30};
		break;
	case 10:
		d.kind = STROKE;
		d.npts = 2;
		d.style.line_width = 9;
		d.style.cap = RASTER_CAP_SQUARE;
		p[0] = (struct raster_point){30, 2}, p[1] = (struct raster_point){340, 37};
		break;
	case 11:
		/* hairlines in bands of rows 5 apart: no pixel is drawn by two of them */
		d.kind = LINES;
		d.npts = 16;
		d.style.line_width = 0;
		for (int k = 0; k < 16; k++)
			p[k] = (struct raster_point){rnd_in(-20, SW + 20),
						     5 * (k / 2) + rnd_in(1.5, 3.5)};
		break;
	case 12:
		d.kind = IMAGE;
		d.npts = 4;
		p[0] = (struct raster_point){5, 3}, p[1] = (struct raster_point){7, 2};
		p[2] = (struct raster_point){380, 37}, p[3] = (struct raster_point){378, 38};
		break;
	default:
		d.kind = POLYGON;
		d.npts = 8;
		for (int k = 0; k < 8; k++)
			p[k] = rnd() < 0.3
				       ? (struct raster_point){rnd_in(-1e6, 1e6), rnd_in(-1e6, 1e6)}
				       : (struct raster_point){rnd_in(0, SW), rnd_in(0, SH)};
		break;
	}
	return d;
}

/* The outline a draw of d is taken near, as draw.c gives it (target.h). */
static struct target_outline outline_of(const struct draw *d)
{
	double reach = raster_style_reach(&d->style);

	switch (d->kind) {
	case LINE:
		return (struct target_outline){d->pts, NULL, 1, reach};
	case LINES:
		return (struct target_outline){d->pts, NULL, d->npts / 2, reach};
	case STROKE:
		return (struct target_outline){d->pts, &d->npts, 1, reach};
	default: /* a polygon, an image's quad */
		return (struct target_outline){d->pts, &d->npts, 1, 1};
	}
}

/*
 * Every pixel a draw writes lies in its row's span (target_spans over the
 * whole surface), and the draw through a target that always passes and
 * keeps, writing mask_out by REPLACE, is the plain draw: the same pixels
 * (an image's too, whose coverage is its own draw's with a white texel),
 * the coverage in mask_out over the clip, 0 elsewhere in the clip, and
 * the coverage slot left 0 over the pixels it keeps 0 (a written pixel
 * the apply step skipped would stay there).
 */
static void spans_hold_every_pixel_drawn(void)
{
	static uint8_t sv[SW * SH], mo[SW * SH], mbefore[SW * SH];
	static struct target_span spans[SH];
	struct img plain = img_new(SW, SH, 0), through = img_new(SW, SH, 0);
	struct img cov = img_new(SW, SH, 0);
	struct raster_stencil st = {sv, SW, SH, SW};
	struct raster_mask mask = {mo, SW, SH, SW};
	struct raster_stencil_test test = {RASTER_STENCIL_ALWAYS, 0,  255, RASTER_STENCIL_KEEP,
					   RASTER_STENCIL_KEEP,	  255};
	struct raster_target t = {&st, &test, NULL, &mask, RASTER_MASK_REPLACE, false};
	int bad = 0;

	for (int round = 0; round < 3 * EDGE_CASES * RASTER_AA_COUNT && bad < 5; round++) {
		struct draw d = edge_draw(round % EDGE_CASES,
					  (enum raster_aa)(round / EDGE_CASES % RASTER_AA_COUNT));
		struct raster_rect clip =
			round / EDGE_CASES / RASTER_AA_COUNT == 0
				? (struct raster_rect){0, 0, SW, SH}
				: (struct raster_rect){rnd_int(-3, 40), rnd_int(-3, 8),
						       rnd_int(SW - 40, SW + 3),
						       rnd_int(SH - 8, SH + 3)};
		struct draw white = d;
		struct target_outline o = outline_of(&d);
		struct raster_rect all = raster_rect_intersect(clip, raster_rect_of_size(SW, SH));

		if (d.kind != IMAGE && rnd() < 0.5)
			d.style.blend = (enum raster_blend)rnd_int(0, RASTER_BLEND_COUNT - 1);
		white.style.color = 0xffffffffu;
		white.style.blend = RASTER_BLEND_SRC_OVER;
		if (d.kind == IMAGE)
			white.white_texel = true; /* its own coverage */
		for (int i = 0; i < SW * SH; i++)
			plain.px[i / SW * plain.s.stride + i % SW] = rnd_pixel();
		memcpy(through.px, plain.px, sizeof(uint32_t) * (size_t)plain.s.stride * SH);
		memset(cov.px, 0, sizeof(uint32_t) * (size_t)cov.s.stride * SH);
		for (int i = 0; i < SW * SH; i++)
			mo[i] = mbefore[i] = (uint8_t)rnd_int(0, 255);
		plain.s.clip = through.s.clip = cov.s.clip = clip;
		through.s.target = &t;
		CHECK(draw_on(&cov.s, &white, NULL) == 0 && draw_on(&plain.s, &d, NULL) == 0 &&
			      draw_on(&through.s, &d, NULL) == 0,
		      "case %d: a draw failed", round % EDGE_CASES);

		bool measured = target_spans(spans, raster_rect_of_size(SW, SH), &o);

		CHECK(measured || round % EDGE_CASES == 4, "case %d: no spans", round % EDGE_CASES);
		for (int y = 0; y < SH; y++) {
			for (int x = 0; x < SW; x++) {
				uint32_t c = px(&cov, x, y) >> 24;
				bool in = x >= all.x0 && x < all.x1 && y >= all.y0 && y < all.y1;
				uint8_t want_m = in ? (uint8_t)c : mbefore[y * SW + x];
				bool ok = px(&through, x, y) == px(&plain, x, y) &&
					  mo[y * SW + x] == want_m;

				if (c && measured)
					ok = ok && x >= spans[y].x0 && x < spans[y].x1;
				if (!ok && bad++ < 5)
					CHECK(false,
					      "case %d aa %d op %d at %d,%d: c %u span [%d, %d) "
					      "pixel %08x want %08x mask %u want %u",
					      round % EDGE_CASES, d.style.aa, d.style.blend, x, y,
					      c, spans[y].x0, spans[y].x1, px(&through, x, y),
					      px(&plain, x, y), mo[y * SW + x], want_m);
			}
		}

		/* the slot's pixels known to be 0 (target_scratch), which hold the draw's box */
		const uint32_t *slot = ctx->target_slot[0].data;

		for (size_t i = ctx->target_zero[0][0]; i < ctx->target_zero[0][1]; i++)
			if (slot[i] && bad++ < 5)
				CHECK(false, "case %d aa %d: coverage %08x left at %zu",
				      round % EDGE_CASES, d.style.aa, slot[i], i);
	}
	img_free(&plain), img_free(&through), img_free(&cov);
}

/* The stride of the stencil and the masks of frags_are_the_scratch_draw: not the image's. */
#define FS (W + 5)

/*
 * A random draw in aa of those a target draw takes without scratch (a
 * polygon, one line: aliased, or exact where the ring is convex) and a
 * batch of lines, which takes the scratch: lines of every slope (level,
 * upright, 1:1, steep, shallow) and far ends (past 2^20, where the walk
 * enters by bigints, and past 2^54, where it steps by them), polygons
 * within one pixel, far beyond the surface on all sides, triangles (the
 * convex fills), small regular 16-gons (rows of five pieces and more, the
 * exact convex fill's four-pixel steps), stars and random rings (the
 * exact one's cell sweep), even-odd and nonzero.
 */
static struct draw frag_draw(int i, enum raster_aa aa)
{
	struct draw d = make_draw(i % 3 == 0   ? LINE
				  : i % 3 == 1 ? POLYGON
					       : LINES,
				  aa, (enum raster_blend)rnd_int(0, RASTER_BLEND_COUNT - 1));
	struct raster_point c = rnd_point(4), *p = d.pts;
	double far = rnd() < 0.2 ? 1e9 : rnd() < 0.2 ? 1e18 : 1e5;
	int sub = i / 3 % 5;

	d.style.line_width = rnd() < 0.7 ? 0 : rnd_in(0, 1);
	d.style.color = rnd() < 0.1 ? 0 : rnd_color();
	if (d.kind == LINE && sub < 3) {
		static const double dir[][2] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}, {1, 7}, {7, -1}};
		int k = rnd_int(0, 5);
		double r = sub == 0 ? rnd_in(0, 3) : sub == 1 ? rnd_in(5, 80) : far;

		p[0] = (struct raster_point){c.x - r * dir[k][0], c.y - r * dir[k][1]};
		p[1] = (struct raster_point){c.x + r * dir[k][0], c.y + r * dir[k][1]};
	}
	if (d.kind == POLYGON && sub == 0) { /* within a pixel */
		for (uint32_t k = 0; k < d.npts; k++)
			p[k] = (struct raster_point){c.x + rnd_in(0, 1), c.y + rnd_in(0, 1)};
	} else if (d.kind == POLYGON && sub == 1) { /* far beyond the surface */
		for (uint32_t k = 0; k < d.npts; k++)
			p[k] = (struct raster_point){rnd_in(-far, far), rnd_in(-far, far)};
	} else if (d.kind == POLYGON && sub == 2) { /* a star, its points past the edges */
		d.npts = 10;
		for (uint32_t k = 0; k < d.npts; k++) {
			double r = k % 2 ? rnd_in(3, 20) : rnd_in(20, 60), a = k * 0.6283185307;

			p[k] = (struct raster_point){c.x + r * cos(a), c.y + r * sin(a)};
		}
	} else if (d.kind == POLYGON && sub == 3) { /* a triangle */
		d.npts = 3;
		for (uint32_t k = 0; k < d.npts; k++)
			p[k] = (struct raster_point){c.x + rnd_in(-25, 25), c.y + rnd_in(-25, 25)};
	} else if (d.kind == POLYGON && sub == 4 && rnd() < 0.5) {
		/* a small regular polygon: rows of more pieces than eight-pixel steps take */
		double r = rnd_in(0.5, 6), a0 = rnd_in(0, 1);

		d.npts = 16;
		for (uint32_t k = 0; k < d.npts; k++)
			p[k] = (struct raster_point){c.x + r * cos(a0 + k * 0.3926990817),
						     c.y + r * sin(a0 + k * 0.3926990817)};
	}
	return d;
}

/* The draw of arg on a scratch surface, as target_draw makes it: the plain draw in st. */
static int plain_pass(struct raster_ctx *c, struct raster_surface *s, const struct raster_style *st,
		      const void *arg, bool coverage)
{
	struct draw d = *(const struct draw *)arg;

	(void)c, (void)coverage;
	d.style = *st;
	return draw_on(s, &d, NULL);
}

/* The stencil or a mask: runs of one value, or values at random, or all one. */
static void frag_bytes(uint8_t *v, bool zeros)
{
	int how = rnd_int(0, 2);
	uint8_t run = 0;

	for (int i = 0; i < FS * H; i++) {
		if (how == 0 || rnd() < 0.1)
			run = (uint8_t)(zeros && rnd() < 0.3 ? 0 : rnd_int(0, 255));
		v[i] = how == 2 ? 255 : run;
	}
}

/*
 * A polygon or line in aa through a target is, bit for bit, the same draw
 * made by target_draw through the scratch (the plain draw's coverage,
 * then every pixel of the surface applied): the pixels, the stencil and
 * mask_out, under random stencil tests and ops (INCR_WRAP on pass and
 * INVERT on fail every other round, so that a pixel visited twice or not
 * at all shows), clip masks, mask ops and clips; mask_out's REPLACE and
 * INTERSECT go through the scratch, the others not.
 */
static void frags_match_the_scratch(enum raster_aa aa)
{
	static uint8_t sv[2][FS * H], mv[2][FS * H], cm[FS * H];
	struct img a = img_new(W, H, 0), b = img_new(W, H, 0);
	int bad = 0;

	for (int round = 0; round < 3000 && bad < 5; round++) {
		struct draw d = frag_draw(round, aa);
		struct raster_stencil_test test = {
			(enum raster_stencil_func)rnd_int(0, RASTER_STENCIL_FUNC_COUNT - 1),
			(uint8_t)rnd_int(0, 255),
			rnd() < 0.5 ? 255 : (uint8_t)rnd_int(0, 255),
			(enum raster_stencil_op)rnd_int(0, RASTER_STENCIL_OP_COUNT - 1),
			(enum raster_stencil_op)rnd_int(0, RASTER_STENCIL_OP_COUNT - 1),
			rnd() < 0.5 ? 255 : (uint8_t)rnd_int(0, 255)};
		struct raster_stencil st[2] = {{sv[0], W, H, FS}, {sv[1], W, H, FS}};
		struct raster_mask mo[2] = {{mv[0], W, H, FS}, {mv[1], W, H, FS}};
		struct raster_mask clip = {cm, W, H, FS};
		bool stencil = rnd() < 0.8, masked = rnd() < 0.4, out = rnd() < 0.4;
		enum raster_mask_op mop = (enum raster_mask_op)rnd_int(0, RASTER_MASK_OP_COUNT - 1);
		struct raster_target t[2];

		if (round % 2)
			test.op_fail = RASTER_STENCIL_INVERT,
			test.op_pass = RASTER_STENCIL_INCR_WRAP;
		for (int k = 0; k < 2; k++)
			t[k] = (struct raster_target){
				stencil ? &st[k] : NULL, &test, masked ? &clip : NULL,
				out ? &mo[k] : NULL,	 mop,	rnd() < 0.1};
		t[1].no_color = t[0].no_color;
		frag_bytes(sv[0], false);
		frag_bytes(mv[0], false);
		frag_bytes(cm, true);
		memcpy(sv[1], sv[0], sizeof(sv[0]));
		memcpy(mv[1], mv[0], sizeof(mv[0]));
		fill_random(&a);
		memcpy(b.px, a.px, sizeof(uint32_t) * (size_t)a.s.stride * H);
		a.s.clip = b.s.clip = rnd_clip();
		a.s.target = &t[0];
		b.s.target = &t[1];

		struct target_draw td = {plain_pass, &d,  &d.style, raster_surface_box(&b.s),
					 false,	     NULL};
		int e0 = draw_on(&a.s, &d, NULL), e1 = target_draw(ctx, &b.s, &td);
		bool ok = e0 == 0 && e1 == 0 && img_same(&a, &b) &&
			  !memcmp(sv[0], sv[1], sizeof(sv[0])) &&
			  !memcmp(mv[0], mv[1], sizeof(mv[0]));

		if (!ok && bad++ < 5)
			CHECK(false,
			      "aa %d round %d: %s (%g,%g)-(%g,%g) rule %d op %d, func %d ops %d "
			      "%d, "
			      "stencil %d clip mask %d mask_out %d op %d: %d %d, pixels %s, "
			      "stencil %s, "
			      "mask %s",
			      aa, round, kind_name[d.kind], d.pts[0].x, d.pts[0].y, d.pts[1].x,
			      d.pts[1].y, d.style.rule, d.style.blend, test.func, test.op_pass,
			      test.op_fail, stencil, masked, out, mop, e0, e1,
			      img_same(&a, &b) ? "same" : "differ",
			      memcmp(sv[0], sv[1], sizeof(sv[0])) ? "differs" : "same",
			      memcmp(mv[0], mv[1], sizeof(mv[0])) ? "differs" : "same");
	}
	img_free(&a), img_free(&b);
}

/* An aliased polygon or hairline: its pixels go to target_frags as it sets them. */
static void frags_are_the_scratch_draw(void)
{
	frags_match_the_scratch(RASTER_AA_NONE);
}

/* An exact convex polygon or 1 px line: its coverage goes to target_frags as it makes it. */
static void exact_frags_are_the_scratch_draw(void)
{
	frags_match_the_scratch(RASTER_AA_EXACT);
}

/* The surface of exact_stars_take_no_scratch: one whose scratch is far larger than a band's cells. */
#define NS_W 512
#define NS_H 384

/*
 * An exact star (a simple ring, not convex: the cell sweep) through a
 * target takes no scratch: the same draw made through the scratch
 * (target_draw) fails with -E2BIG under a limit of the bytes the star's
 * own draw took.
 */
static void exact_stars_take_no_scratch(void)
{
	static uint8_t sv[NS_W * NS_H];
	struct raster_stencil st = {sv, NS_W, NS_H, NS_W};
	struct raster_target t = {&st, &invert, NULL, NULL, RASTER_MASK_REPLACE, false};
	struct img im = img_new(NS_W, NS_H, 0);
	struct raster_ctx *main_ctx = ctx;

	im.s.target = &t;
	for (int round = 0; round < 20; round++) {
		struct draw d = make_draw(POLYGON, RASTER_AA_EXACT,
					  (enum raster_blend)rnd_int(0, RASTER_BLEND_COUNT - 1));
		struct target_draw td = {plain_pass, &d, &d.style, raster_surface_box(&im.s), false,
					 NULL};
		size_t bytes;
		int err;

		d.npts = 10;
		for (uint32_t k = 0; k < d.npts; k++) {
			double r = k % 2 ? rnd_in(40, 120) : rnd_in(150, 300), a = k * 0.6283185307;

			d.pts[k] = (struct raster_point){NS_W / 2 + r * cos(a), NS_H / 2 + r * sin(a)};
		}
		ctx = raster_ctx_create();
		err = draw_on(&im.s, &d, NULL);
		bytes = raster_ctx_bytes(ctx);
		raster_ctx_destroy(ctx);
		CHECK(err == 0, "round %d: %d", round, err);
		ctx = raster_ctx_create();
		raster_ctx_set_limit(ctx, bytes);
		err = target_draw(ctx, &im.s, &td);
		CHECK(err == -E2BIG, "round %d: the scratch draw fits in the %zu bytes: %d", round,
		      bytes, err);
		raster_ctx_destroy(ctx);
	}
	ctx = main_ctx;
	img_free(&im);
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(always_keep_changes_no_pixel);
	RUN(failing_input_writes_nothing);
	RUN(scratch_limit_writes_nothing);
	RUN(scratch_follows_the_surface);
	RUN(scratch_and_apply_are_the_draw);
	RUN(spans_hold_every_pixel_drawn);
	RUN(frags_are_the_scratch_draw);
	RUN(exact_frags_are_the_scratch_draw);
	RUN(exact_stars_take_no_scratch);
	raster_ctx_destroy(ctx);
	return check_done();
}
