/* SPDX-License-Identifier: MIT */
/*
 * The daemon's cost model against the rasterizer ("cost" lines): each
 * image and textured-mesh path timed on the daemon's default 800 x 480
 * layer beside what daemon/band.c estimates for it (band_profile, its
 * rows and one band's preparation), and the texture work outside the
 * bands (conversion per format, a memfd's conversion with its page
 * faults, the opacity scan, mip levels) beside BAND_COST_TEXEL_*; and
 * polygons and motions plain and through a target (stencil and mask),
 * beside the model's target and motion terms.
 * ms is the median CPU time of the repetitions, model_ms the estimate in
 * band.h's units (about a nanosecond here), ratio = model_ms / ms. The
 * model is to be an upper bound within about twice the truth: target
 * 1 <= ratio <= 2.5 (the margin over 2 is the machine's noise).
 *
 * Textures: 64 x 64 (in cache), the layer's size (1:1, opaque or not)
 * and 4096 x 2048 (32 MiB, minified, each sample a cache miss), of random
 * translucent texels unless opaque. Quads: the texture 1:1, the layer's
 * rectangle (the scaled fast paths under nearest and bilinear), the same
 * inset by a quarter pixel (the general path once antialiased), a square
 * rotated by 30 degrees over the layer and a trapezoid in perspective.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "band.h"
#include "bench.h"
#include "canvas.h"
#include "proto.h"
#include "rng.h"
#include "textures.h"
#include "timing.h"

#define WIDTH 800
#define HEIGHT 480
#define MAX_REPS 64
#define SEED 7
#define RATIO_LO 1.0
#define RATIO_HI 2.5

enum tex_kind { TEX_SMALL, TEX_LAYER, TEX_LAYER_OPAQUE, TEX_BIG, TEX_WIDE, TEX_KINDS };
enum quad_kind {
	QUAD_ONE,
	QUAD_AXIS,
	QUAD_INSET,
	QUAD_ROTATED,
	QUAD_PERSP,
	QUAD_DIAMOND,
	QUAD_SLIVER
};

static const int32_t tex_size[TEX_KINDS][2] = {
	[TEX_SMALL] = {64, 64},
	[TEX_LAYER] = {WIDTH, HEIGHT},
	[TEX_LAYER_OPAQUE] = {WIDTH, HEIGHT},
	[TEX_BIG] = {4096, 2048},
	[TEX_WIDE] = {16384, 512},
};
static const char *const tex_name[TEX_KINDS] = {"64x64", "layer", "layer_opaque", "4096x2048",
						"16384x512"};
static const char *const quad_name[] = {"one",	 "axis",    "inset", "rotated",
					"persp", "diamond", "sliver"};
static const char *const filter_name[] = {"nearest", "bilinear", "trilinear"};
static const char *const aa_name[RASTER_AA_COUNT] = {
	"none", "exact", "grid2", "grid4", "grid8", "grid16", "jitter", "stochastic", "adaptive"};
static const char *const op_name[RASTER_BLEND_COUNT] = {"src_over", "src",    "add",
							"multiply", "screen", "dst_out"};

struct rig {
	struct raster_surface s;
	uint32_t *bg;
	struct raster_ctx *ctx;
	struct raster_texture tex[TEX_KINDS];
	uint64_t *rows;
	unsigned reps;
	unsigned within, lines;
};

/* Random premultiplied texels, translucent (alpha 1 .. 254) unless opaque. */
static uint32_t *random_texels(struct rng *g, size_t n, bool opaque)
{
	uint32_t *p = malloc(n * sizeof(*p));

	for (size_t i = 0; p && i < n; i++) {
		uint64_t v = rng_next(g);
		uint32_t a = opaque ? 255 : 1 + (uint32_t)(v & 255) % 254, t = a << 24;

		for (int c = 0; c < 3; c++)
			t |= (uint32_t)((v >> (16 + 8 * c) & 255) * a / 255) << 8 * c;
		p[i] = t;
	}
	return p;
}

static int rig_init(struct rig *r, const struct bench_opts *o)
{
	struct rng g = {SEED};

	*r = (struct rig){.reps = o->reps < 5 ? 5 : o->reps > MAX_REPS ? MAX_REPS : o->reps};
	if (canvas_init(&r->s, WIDTH, HEIGHT))
		return -ENOMEM;
	r->bg = random_texels(&g, (size_t)WIDTH * HEIGHT, false);
	r->ctx = raster_ctx_create();
	r->rows = malloc(BAND_PROFILE_WORDS * (HEIGHT + 1) * sizeof(*r->rows));
	if (!r->bg || !r->ctx || !r->rows)
		return -ENOMEM;
	for (int k = 0; k < TEX_KINDS; k++) {
		int32_t w = tex_size[k][0], h = tex_size[k][1];
		uint32_t *px = random_texels(&g, (size_t)w * h, k == TEX_LAYER_OPAQUE);
		uint32_t *mips = malloc(raster_mipmap_bytes(w, h));
		struct raster_texture t = {px, w, h, w, mips, k == TEX_LAYER_OPAQUE};

		r->tex[k] = t;
		if (!px || !mips || raster_mipmap_build(&t, mips, NULL))
			return -ENOMEM;
	}
	return 0;
}

static void rig_finish(struct rig *r)
{
	for (int k = 0; k < TEX_KINDS; k++) {
		free((void *)r->tex[k].pixels);
		free((void *)r->tex[k].mipmaps);
	}
	free(r->rows);
	raster_ctx_destroy(r->ctx);
	free(r->bg);
	canvas_finish(&r->s);
}

static void quad_of(enum quad_kind k, const struct raster_texture *t, struct raster_point q[4])
{
	double c = cos(M_PI / 6), s = sin(M_PI / 6), h = 0.5 * hypot(WIDTH, HEIGHT);
	double x0 = 0, y0 = 0, x1 = WIDTH, y1 = HEIGHT;

	if (k == QUAD_ONE)
		x1 = t->width, y1 = t->height;
	if (k == QUAD_INSET)
		x0 = y0 = 0.25, x1 -= 0.25, y1 -= 0.25;
	q[0] = (struct raster_point){x0, y0}, q[1] = (struct raster_point){x1, y0};
	q[2] = (struct raster_point){x1, y1}, q[3] = (struct raster_point){x0, y1};
	if (k == QUAD_PERSP)
		q[0].x = WIDTH / 4.0, q[1].x = 3 * WIDTH / 4.0;
	if (k == QUAD_DIAMOND) {
		q[0] = (struct raster_point){400, 40}, q[1] = (struct raster_point){600, 240};
		q[2] = (struct raster_point){400, 440}, q[3] = (struct raster_point){200, 240};
	}
	if (k == QUAD_SLIVER) {
		q[0] = (struct raster_point){0, 0}, q[1] = (struct raster_point){4, 0};
		q[2] = (struct raster_point){800, 480}, q[3] = (struct raster_point){796, 480};
	}
	if (k != QUAD_ROTATED)
		return;
	for (int i = 0; i < 4; i++) {
		double dx = (i == 1 || i == 2 ? h : -h), dy = (i >= 2 ? h : -h);

		q[i] = (struct raster_point){WIDTH / 2.0 + c * dx - s * dy,
					     HEIGHT / 2.0 + s * dx + c * dy};
	}
}

/* The model's cost of req: its rows and one band's preparation, in ms. */
static double model_ms(struct rig *r, const struct proto_request *req,
		       const struct raster_style *st, const struct raster_sampler *smp)
{
	uint64_t prep, sum = 0;
	double points;

	band_profile(req, st, smp, &r->s, r->rows, &prep, &points);
	for (int32_t i = 0; i < HEIGHT; i++)
		sum += r->rows[i];
	return (double)(sum + prep) * 1e-6;
}

/* One measurement of a draw against its estimate: its line. */
static void report(struct rig *r, const char *what, double ms, double model)
{
	double ratio = model / ms;
	bool pass = ratio >= RATIO_LO && ratio <= RATIO_HI;

	r->lines++;
	r->within += pass;
	printf("cost %s ms=%.3f model_ms=%.3f ratio=%.2f target=%.1f<=ratio<=%.1f pass=%s\n", what,
	       ms, model, ratio, RATIO_LO, RATIO_HI, pass ? "yes" : "no");
}

/* A measurement against a bound the model keeps far above it: only ratio >= 1 is the target. */
static void report_bound(struct rig *r, const char *what, double ms, double model)
{
	double ratio = model / ms;

	r->lines++;
	r->within += ratio >= RATIO_LO;
	printf("cost %s ms=%.3f model_ms=%.3f ratio=%.2f target=%.1f<=ratio pass=%s\n", what, ms,
	       model, ratio, RATIO_LO, ratio >= RATIO_LO ? "yes" : "no");
}

/* A draw to time: an image, or a mesh. */
struct draw {
	const struct raster_sampler *smp;
	const struct raster_style *st;
	const struct raster_point *q; /* the image's quad, or NULL */
	const struct raster_mesh *mesh;
};

/* Median ms of the draw over the background, copied back (untimed) before each. */
static int time_draw(struct rig *r, const struct draw *d, double *ms)
{
	double v[MAX_REPS + 1];
	int err = 0;

	for (unsigned i = 0; i <= r->reps && !err; i++) {
		double t0;

		memcpy(r->s.pixels, r->bg, sizeof(uint32_t) * WIDTH * HEIGHT);
		t0 = timing_now_ms();
		err = d->q ? raster_draw_image(r->ctx, &r->s, d->smp, d->q, d->st)
			   : raster_draw_mesh(r->ctx, &r->s, d->mesh, d->st, NULL, NULL);
		v[i] = timing_now_ms() - t0;
	}
	*ms = timing_median(v + 1, r->reps); /* v[0] is the warm-up */
	return err;
}

static int image(struct rig *r, enum tex_kind tk, enum quad_kind qk, enum raster_filter f,
		 enum raster_aa aa, enum raster_blend op)
{
	struct raster_sampler smp = {&r->tex[tk], f, RASTER_WRAP_CLAMP, RASTER_WRAP_CLAMP};
	struct raster_style st = raster_style_default();
	struct proto_request req = {.opcode = PROTO_IMAGE};
	struct raster_point q[4];
	struct draw d = {&smp, &st, q, NULL};
	char what[160];
	double ms;
	int err;

	st.aa = aa;
	st.blend = op;
	quad_of(qk, &r->tex[tk], q);
	req.u.image.i = (struct proto_image){1, (uint32_t)f};
	for (int i = 0; i < 4; i++)
		req.u.image.q[i] = (struct proto_point64){q[i].x, q[i].y};
	err = time_draw(r, &d, &ms);
	if (err)
		return err;
	snprintf(what, sizeof(what), "draw=image quad=%s texture=%s filter=%s aa=%s op=%s",
		 quad_name[qk], tex_name[tk], filter_name[f], aa_name[aa], op_name[op]);
	report(r, what, ms, model_ms(r, &req, &st, &smp));
	return 0;
}

/* Cells of the textured mesh a side: 2 * MESH_CELLS^2 triangles over the layer. */
#define MESH_CELLS 16

/*
 * A grid mesh over the layer (its inner vertices moved at random by up
 * to a third of a cell), u v over 0 .. repeat, w at random in 1 .. 4 when
 * persp; the request as the wire has it, decoded into req over msg.
 */
static int textured_mesh(struct rig *r, enum tex_kind tk, enum raster_filter f, enum raster_aa aa,
			 double repeat, bool persp, enum raster_blend op)
{
	enum { NV = (MESH_CELLS + 1) * (MESH_CELLS + 1), NI = 6 * MESH_CELLS * MESH_CELLS };
	static struct raster_vertex v[NV];
	static uint32_t idx[NI];
	static uint8_t msg[NV * 20 + NI * 4 + 64] __attribute__((aligned(4)));
	uint8_t tail[NV * 20 + NI * 4];
	struct raster_sampler smp = {tk < TEX_KINDS ? &r->tex[tk] : NULL, f, RASTER_WRAP_REPEAT,
				     RASTER_WRAP_MIRROR};
	const struct raster_sampler *sp = tk < TEX_KINDS ? &smp : NULL;
	struct raster_style st = raster_style_default();
	uint16_t attrs = PROTO_VERTEX_UV | (persp ? PROTO_VERTEX_W : 0);
	struct proto_mesh pm = {NV, NI, attrs, PROTO_TOPO_LIST, 4};
	uint32_t vs = proto_vertex_size(attrs, false), n = 0;
	struct raster_mesh m = {v,   NV, RASTER_VERTEX_UV | (persp ? RASTER_VERTEX_W : 0),
				idx, NI, RASTER_TRIANGLES,
				sp};
	struct draw d = {sp, &st, NULL, &m};
	struct rng g = {SEED};
	struct proto_request req;
	const char *why;
	char what[160];
	double ms;
	int err;

	for (int j = 0; j <= MESH_CELLS; j++) {
		for (int i = 0; i <= MESH_CELLS; i++) {
			bool inner = i > 0 && j > 0 && i < MESH_CELLS && j < MESH_CELLS;
			float f32[5] = {(float)((i + (inner ? rng_range(&g, -0.3, 0.3) : 0)) *
						WIDTH / MESH_CELLS),
					(float)((j + (inner ? rng_range(&g, -0.3, 0.3) : 0)) *
						HEIGHT / MESH_CELLS),
					persp ? (float)rng_range(&g, 1, 4) : 1.0f,
					(float)(repeat * i / MESH_CELLS),
					(float)(repeat * j / MESH_CELLS)};
			uint32_t k = (uint32_t)(j * (MESH_CELLS + 1) + i);

			memcpy(tail + k * vs, f32, 8);
			memcpy(tail + k * vs + 8, persp ? f32 + 2 : f32 + 3, vs - 8);
			v[k] = (struct raster_vertex){f32[0], f32[1], 0,	  f32[2],
						      f32[3], f32[4], 0xffffffffu};
		}
	}
	for (uint32_t j = 0; j < MESH_CELLS; j++) {
		for (uint32_t i = 0; i < MESH_CELLS; i++) {
			uint32_t a = j * (MESH_CELLS + 1) + i, b = a + 1, c = a + MESH_CELLS + 1;
			uint32_t e[6] = {a, b, c + 1, a, c + 1, c};

			memcpy(idx + n, e, sizeof(e));
			n += 6;
		}
	}
	memcpy(tail + NV * vs, idx, sizeof(idx));
	if (proto_decode_request(msg,
				 proto_encode(msg, sizeof(msg), PROTO_MESH, 0, &pm, sizeof(pm),
					      tail, NV * vs + sizeof(idx)),
				 &req, &why) != PROTO_ERR_NONE)
		return -EINVAL;
	st.aa = aa;
	st.blend = op;
	err = time_draw(r, &d, &ms);
	if (err)
		return err;
	snprintf(what, sizeof(what),
		 "draw=mesh triangles=%d texture=%s filter=%s aa=%s uv=0..%g%s%s%s", NI / 3,
		 tk < TEX_KINDS ? tex_name[tk] : "none", sp ? filter_name[f] : "none", aa_name[aa],
		 repeat, persp ? " w=1..4" : "", op ? " op=" : "", op ? op_name[op] : "");
	report(r, what, ms, model_ms(r, &req, &st, sp));
	return 0;
}

/* Images: 1:1 by operator, the scaled fast paths, the general path by filter, AA and operator. */
static int images(struct rig *r, bool quick)
{
	int err = image(r, TEX_LAYER_OPAQUE, QUAD_ONE, RASTER_FILTER_BILINEAR, RASTER_AA_EXACT,
			RASTER_BLEND_SRC_OVER);

	for (int op = 0; op < RASTER_BLEND_COUNT && !err; op++)
		err = image(r, TEX_LAYER, QUAD_ONE, RASTER_FILTER_BILINEAR, RASTER_AA_EXACT,
			    (enum raster_blend)op);
	for (int tk = TEX_SMALL; tk <= TEX_BIG && !err; tk += TEX_BIG - TEX_SMALL)
		for (int f = 0; f < RASTER_FILTER_COUNT && !err; f++)
			err = image(r, (enum tex_kind)tk, QUAD_AXIS, (enum raster_filter)f,
				    RASTER_AA_NONE, RASTER_BLEND_SRC_OVER);
	for (int tk = TEX_SMALL; tk <= TEX_BIG && !err; tk += TEX_BIG - TEX_SMALL)
		for (int f = 0; f < RASTER_FILTER_COUNT && !err; f++)
			for (int aa = 0; aa < RASTER_AA_COUNT && !err; aa++)
				if (!quick || aa <= RASTER_AA_GRID4)
					err = image(r, (enum tex_kind)tk, QUAD_ROTATED,
						    (enum raster_filter)f, (enum raster_aa)aa,
						    RASTER_BLEND_SRC_OVER);
	for (int f = 0; f < RASTER_FILTER_COUNT && !err; f++) {
		err = image(r, TEX_WIDE, QUAD_ROTATED, (enum raster_filter)f, RASTER_AA_NONE,
			    RASTER_BLEND_SRC_OVER);
		if (!err)
			err = image(r, TEX_WIDE, QUAD_AXIS, (enum raster_filter)f, RASTER_AA_NONE,
				    RASTER_BLEND_SRC_OVER);
	}
	for (int op = 0; op < RASTER_BLEND_COUNT && !err; op++)
		err = image(r, TEX_SMALL, QUAD_ROTATED, RASTER_FILTER_BILINEAR, RASTER_AA_EXACT,
			    (enum raster_blend)op);
	/* a sliver's pixels are mostly of partial coverage: blended one by one */
	for (int op = 0; op < RASTER_BLEND_COUNT && !err; op++)
		err = image(r, TEX_SMALL, QUAD_SLIVER, RASTER_FILTER_BILINEAR, RASTER_AA_EXACT,
			    (enum raster_blend)op);
	for (int qk = QUAD_DIAMOND; qk <= QUAD_SLIVER && !err; qk++)
		for (int aa = RASTER_AA_NONE; aa <= RASTER_AA_GRID16 && !err; aa += 5)
			err = image(r, TEX_SMALL, (enum quad_kind)qk, RASTER_FILTER_BILINEAR,
				    (enum raster_aa)aa, RASTER_BLEND_SRC_OVER);
	for (int f = 0; f < RASTER_FILTER_COUNT && !err; f++) {
		err = image(r, TEX_SMALL, QUAD_INSET, (enum raster_filter)f, RASTER_AA_EXACT,
			    RASTER_BLEND_SRC_OVER);
		for (int tk = TEX_SMALL; tk <= TEX_BIG && !err; tk += TEX_BIG - TEX_SMALL)
			err = image(r, (enum tex_kind)tk, QUAD_PERSP, (enum raster_filter)f,
				    RASTER_AA_EXACT, RASTER_BLEND_SRC_OVER);
	}
	return err;
}

static int meshes(struct rig *r, bool quick)
{
	static const enum raster_aa modes[] = {RASTER_AA_NONE, RASTER_AA_EXACT, RASTER_AA_GRID4,
					       RASTER_AA_GRID16, RASTER_AA_ADAPTIVE};
	int err = 0;

	for (size_t a = 0; a < (quick ? 2 : sizeof(modes) / sizeof(*modes)) && !err; a++)
		err = textured_mesh(r, TEX_KINDS, RASTER_FILTER_NEAREST, modes[a], 1, false,
				    RASTER_BLEND_SRC_OVER);
	for (int tk = TEX_SMALL; tk <= TEX_BIG && !err; tk += TEX_BIG - TEX_SMALL)
		for (int f = 0; f < RASTER_FILTER_COUNT && !err; f++)
			for (size_t a = 0; a < (quick ? 2 : sizeof(modes) / sizeof(*modes)) && !err;
			     a++)
				err = textured_mesh(r, (enum tex_kind)tk, (enum raster_filter)f,
						    modes[a], tk == TEX_SMALL ? 8 : 1, false,
						    RASTER_BLEND_SRC_OVER);
	/* operators: untextured pixels blended one by one, textured ones in runs */
	for (int op = 1; op < RASTER_BLEND_COUNT && !err; op++) {
		err = textured_mesh(r, TEX_KINDS, RASTER_FILTER_NEAREST, RASTER_AA_EXACT, 1, false,
				    (enum raster_blend)op);
		if (!err)
			err = textured_mesh(r, TEX_SMALL, RASTER_FILTER_BILINEAR, RASTER_AA_EXACT, 8,
					    false, (enum raster_blend)op);
	}
	for (int f = 0; f < RASTER_FILTER_COUNT && !err; f++) {
		err = textured_mesh(r, TEX_WIDE, (enum raster_filter)f, RASTER_AA_EXACT, 1, false,
				    RASTER_BLEND_SRC_OVER);
		if (!err)
			err = textured_mesh(r, TEX_BIG, (enum raster_filter)f, RASTER_AA_EXACT, 1,
					    true, RASTER_BLEND_SRC_OVER);
		for (double rep = 2; rep <= 1024 && !err; rep *= 2)
			err = textured_mesh(r, TEX_BIG, (enum raster_filter)f, RASTER_AA_EXACT, rep,
					    false, RASTER_BLEND_SRC_OVER);
	}
	return err;
}

/* A request of opcode with payload and tail, decoded into req from buf (kept by the caller). */
static int request_of(uint8_t *buf, size_t cap, uint16_t opcode, uint16_t flags,
		      const void *payload, size_t len, const void *tail, size_t tail_len,
		      struct proto_request *req)
{
	const char *why;
	size_t n = proto_encode(buf, cap, opcode, flags, payload, len, tail, tail_len);

	return n && proto_decode_request(buf, n, req, &why) == PROTO_ERR_NONE ? 0 : -EINVAL;
}

/* n points of a random polygon over the layer, or a star of n points at its centre of radius r. */
static void shape_points(struct rng *g, struct raster_point *p, uint32_t n, double r)
{
	for (uint32_t i = 0; i < n; i++) {
		double a = 2 * M_PI * i / n, k = i % 2 ? r * 0.45 : r;

		p[i] = r > 0 ? (struct raster_point){WIDTH / 2.0 + k * cos(a),
						     HEIGHT / 2.0 + k * sin(a)}
			     : (struct raster_point){rng_range(g, 0, WIDTH),
						     rng_range(g, 0, HEIGHT)};
	}
}

/* Median ms of fill() over the background, copied back (untimed) before each. */
static double time_fill(struct rig *r, int (*fill)(struct rig *r, const void *arg), const void *arg)
{
	double v[MAX_REPS + 1];

	for (unsigned i = 0; i <= r->reps; i++) {
		double t0;

		memcpy(r->s.pixels, r->bg, sizeof(uint32_t) * WIDTH * HEIGHT);
		t0 = timing_now_ms();
		if (fill(r, arg))
			return -1;
		v[i] = timing_now_ms() - t0;
	}
	return timing_median(v + 1, r->reps);
}

/*
 * A polygon or a motion to draw, as the rasterizer takes it and as the
 * daemon's request; or polys polygons of n points each, one after the
 * other in p, as the daemon draws POLYGONS (a fill call each).
 */
struct shape {
	const struct raster_point *p;
	uint32_t n;
	const struct raster_motion *m; /* NULL: a polygon */
	const struct raster_style *st;
	uint32_t polys; /* over 1: POLYGONS */
	bool bound;	/* an attack on the model: only ratio >= 1 is the target */
	/*
	 * through the target, its stencil's values: 0 as the draws before left
	 * them, 1 alternating pixel by pixel, 2 in runs of 1 or 2 pixels at
	 * random (the dearest runs a pixel: their ends mispredicted), 3
	 * alternating where the shape covers (drawn plainly first), one value
	 * elsewhere: its runs all where it covers
	 */
	int stencil;
};

static int fill_shape(struct rig *r, const void *arg)
{
	const struct shape *sh = arg;
	int err = 0;

	if (sh->m)
		return raster_fill_polygon_motion(r->ctx, &r->s, sh->p, &sh->n, 1, sh->m, sh->st);
	for (uint32_t i = 0; i < (sh->polys > 1 ? sh->polys : 1) && err >= 0; i++)
		err = raster_fill_polygon(r->ctx, &r->s, sh->p + (size_t)i * sh->n, &sh->n, 1,
					  sh->st);
	return err < 0 ? err : 0;
}

/* The stencil v alternating pixel by pixel where sh, drawn plainly, covers; 0 elsewhere. */
static int stencil_covered(struct rig *r, const struct shape *sh, uint8_t *v)
{
	const uint32_t *px = r->s.pixels;
	int err;

	memcpy(r->s.pixels, r->bg, sizeof(uint32_t) * WIDTH * HEIGHT);
	err = fill_shape(r, sh);
	for (size_t i = 0; i < (size_t)WIDTH * HEIGHT; i++)
		v[i] = px[i] != r->bg[i] ? (uint8_t)((i + i / WIDTH) % 2 * 7) : 0;
	return err;
}

/*
 * One shape timed and modelled, plain and through a target (a stencil
 * test that always passes and writes, the mask multiplying and
 * intersecting), as the daemon hands them to the rasterizer.
 */
static int shape_cost(struct rig *r, const char *name, const struct shape *sh, uint8_t *buf,
		      size_t cap)
{
	static uint8_t st_v[WIDTH * HEIGHT], mk_a[WIDTH * HEIGHT], kept[WIDTH * HEIGHT];
	struct raster_stencil stencil = {st_v, WIDTH, HEIGHT, WIDTH};
	struct raster_mask mask = {mk_a, WIDTH, HEIGHT, WIDTH};
	struct raster_stencil_test test = {RASTER_STENCIL_ALWAYS,    1,	  0xff, RASTER_STENCIL_KEEP,
					   RASTER_STENCIL_INCR_WRAP, 0xff};
	struct raster_target t = {&stencil, &test, &mask, &mask, RASTER_MASK_INTERSECT, false};
	struct rng g = {SEED};
	uint32_t polys = sh->polys > 1 ? sh->polys : 1;
	size_t npts = (size_t)polys * sh->n, tail = 4 * polys + npts * sizeof(struct raster_point);
	uint8_t *pts = malloc(tail);
	struct proto_request req;
	char what[160];
	double ms, model;
	int err;

	if (!pts)
		return -ENOMEM;
	for (uint32_t i = 0; i < polys; i++)
		memcpy(pts + 4 * i, &sh->n, 4);
	memcpy(pts + 4 * polys, sh->p, npts * sizeof(*sh->p));
	if (sh->m) {
		const struct raster_motion *m = sh->m;
		struct proto_motion pm = {m->samples,
					  m->time,
					  m->seed,
					  1,
					  m->pivot.x,
					  m->pivot.y,
					  {m->from.tx, m->from.ty, m->from.angle, m->from.scale},
					  {m->to.tx, m->to.ty, m->to.angle, m->to.scale}};

		err = request_of(buf, cap, PROTO_MOTION, PROTO_F64, &pm, sizeof(pm), pts, tail,
				 &req);
	} else {
		err = request_of(buf, cap, polys > 1 ? PROTO_POLYGONS : PROTO_POLYGON, PROTO_F64,
				 &polys, 4, pts, tail, &req);
	}
	free(pts);
	memset(mk_a, 255, sizeof(mk_a));
	/* runs of one pixel: each covered pixel tested, written and blended alone */
	if (sh->stencil)
		memcpy(kept, st_v, sizeof(st_v));
	for (size_t i = 0; sh->stencil == 1 && i < sizeof(st_v); i++)
		st_v[i] = (uint8_t)((i + i / WIDTH) % 2 * 7);
	for (size_t i = 0, len = 0; sh->stencil == 2 && i < sizeof(st_v); i++) {
		/* a new value after a run of 2, or at random after a run of 1 */
		bool next = i == 0 || len == 2 || rng_next(&g) % 2;

		st_v[i] = (uint8_t)(i == 0 ? 0 : st_v[i - 1] + (next ? 7 : 0));
		len = next ? 1 : len + 1;
	}
	if (sh->stencil == 3 && !err)
		err = stencil_covered(r, sh, st_v);
	/* the stencil's values change nothing without the target: no plain line for them */
	for (int k = sh->stencil != 0; k < 2 && !err; k++) {
		r->s.target = k ? &t : NULL;
		ms = time_fill(r, fill_shape, sh);
		model = model_ms(r, &req, sh->st, NULL);
		snprintf(what, sizeof(what), "%s %s aa=%s", k ? "target" : "plain", name,
			 aa_name[sh->st->aa]);
		if (ms < 0)
			err = -EINVAL;
		else if (sh->bound)
			report_bound(r, what, ms, model);
		else
			report(r, what, ms, model);
		/* the mask intersected again and again tends to 0: put it back */
		memset(mk_a, 255, sizeof(mk_a));
	}
	r->s.target = NULL;
	/* the others' stencil as it was: each draw leaves its increments for the next */
	if (sh->stencil)
		memcpy(st_v, kept, sizeof(st_v));
	return err;
}

/* Teeth of the comb: 4 points each. */
#define COMB_TEETH 1024

/*
 * A comb of COMB_TEETH teeth across the layer, each from the top row to
 * the bottom one, half the pitch (0.78 px) wide: every row holds all its
 * edges and every pixel two of them, which do not cross (the exact fill's
 * pixels where edges meet, the aliased fill's edges in a row).
 */
static void comb_points(struct raster_point *p)
{
	double pitch = (double)WIDTH / COMB_TEETH;

	for (int i = 0; i < COMB_TEETH; i++) {
		double x = i * pitch;

		p[4 * i] = (struct raster_point){x, HEIGHT - 0.5};
		p[4 * i + 1] = (struct raster_point){x, 0.5};
		p[4 * i + 2] = (struct raster_point){x + pitch / 2, 0.5};
		p[4 * i + 3] = (struct raster_point){x + pitch / 2, HEIGHT - 0.5};
	}
}

/* Small polygons in one request, as POLYGONS draws them: a fill call each. */
#define TRAPEZOIDS 1000

/*
 * TRAPEZOIDS trapezoids of side size px, each skewed by its own amount,
 * in cells of twice that over the layer's top left 600 x 480 (wrapping),
 * as x11perf's aatrap tests draw them: the fill calls' own work.
 */
static int trapezoids(struct rig *r, int size, enum raster_aa aa, uint8_t *buf, size_t cap)
{
	static struct raster_point p[4 * TRAPEZOIDS];
	struct raster_style st = raster_style_default();
	int cell = 2 * size, per_col = 480 / cell, cols = 600 / cell;
	char name[64];

	st.color = 0xc080ff40u;
	st.aa = aa;
	for (int i = 0; i < TRAPEZOIDS; i++) {
		double s = size, skew = size - i % (size + 1);
		double x = (double)(i / per_col % cols * cell) + s;
		double y = (double)(i % per_col * cell);

		p[4 * i] = (struct raster_point){x - skew, y};
		p[4 * i + 1] = (struct raster_point){x - skew + s, y};
		p[4 * i + 2] = (struct raster_point){x + skew, y + s};
		p[4 * i + 3] = (struct raster_point){x + skew - s, y + s};
	}
	snprintf(name, sizeof(name), "polygons=%d trapezoid=%d", TRAPEZOIDS, size);
	return shape_cost(r, name, &(struct shape){p, 4, NULL, &st, TRAPEZOIDS, false, 0}, buf, cap);
}

/*
 * COLUMNS convex quads of width w down the layer's rows, each its own
 * fill call at fractional columns: each row is a cache line of its own
 * and the span walk's steps and the span's set-up are all there is (an
 * attack on the convex fill calls' terms: ratio >= 1 alone). Clipped,
 * the columns reach 1/64 px past the layer's top and bottom, so that the
 * general paths fill them (an attack on their edges' terms).
 */
#define COLUMNS 200
static int columns(struct rig *r, double w, bool clipped, enum raster_aa aa, uint8_t *buf,
		   size_t cap)
{
	static struct raster_point p[4 * COLUMNS];
	struct raster_style st = raster_style_default();
	double y0 = clipped ? -1.0 / 64 : 1.5, y1 = clipped ? HEIGHT + 1.0 / 64 : HEIGHT - 1.5;
	char name[64];

	st.color = 0xc080ff40u;
	st.aa = aa;
	for (int i = 0; i < COLUMNS; i++) {
		double x = 1.3 + fmod(3.7 * i, WIDTH - w - 3);

		p[4 * i] = (struct raster_point){x, y0};
		p[4 * i + 1] = (struct raster_point){x + w, y0};
		p[4 * i + 2] = (struct raster_point){x + w, y1};
		p[4 * i + 3] = (struct raster_point){x, y1};
	}
	snprintf(name, sizeof(name), "polygons=%d column=%g%s", COLUMNS, w,
		 clipped ? " clipped" : "");
	return shape_cost(r, name, &(struct shape){p, 4, NULL, &st, COLUMNS, true, 0}, buf, cap);
}

/*
 * COLUMNS slivers 0.3 px across lying along 700 px of one row, each its
 * own fill call: an exact convex edge's piece across many columns,
 * resolved with the other side's in each of them (an attack on the
 * convex fill calls' column term: ratio >= 1 alone).
 */
static int flat_slivers(struct rig *r, enum raster_aa aa, uint8_t *buf, size_t cap)
{
	static struct raster_point p[4 * COLUMNS];
	struct raster_style st = raster_style_default();

	st.color = 0xc080ff40u;
	st.aa = aa;
	for (int i = 0; i < COLUMNS; i++) {
		double y = 2.25 + (double)(i % (HEIGHT - 4));

		p[4 * i] = (struct raster_point){10, y};
		p[4 * i + 1] = (struct raster_point){10.3, y};
		p[4 * i + 2] = (struct raster_point){710.3, y + 0.5};
		p[4 * i + 3] = (struct raster_point){710, y + 0.5};
	}
	return shape_cost(r, "polygons=200 flat_sliver=700",
			  &(struct shape){p, 4, NULL, &st, COLUMNS, true, 0}, buf, cap);
}

/*
 * polys polygons of n points each (0: none) in one POLYGONS request, each
 * a triangle of about a pixel at random over the layer: through the
 * target, whose mask is intersected, each fill call zeroes the mask over
 * the whole clip outside its box (raster/target.c), however little it
 * covers (an attack on the target's per-call terms: ratio >= 1 alone).
 */
static int tiny_calls(struct rig *r, uint32_t n, uint32_t polys, enum raster_aa aa, uint8_t *buf,
		      size_t cap)
{
	static struct raster_point p[PROTO_MAX_POINTS];
	struct raster_style st = raster_style_default();
	struct rng g = {SEED};
	char name[64];

	st.color = 0xc080ff40u;
	st.aa = aa;
	for (uint32_t c = 0; c < polys; c++) {
		double x = rng_range(&g, 1, WIDTH - 2), y = rng_range(&g, 1, HEIGHT - 2);

		for (uint32_t i = 0; i < n; i++)
			p[c * n + i] = (struct raster_point){x + (i == 1), y + (i == 2)};
	}
	snprintf(name, sizeof(name), "polygons=%u tiny=%u", polys, n);
	return shape_cost(r, name, &(struct shape){p, n, NULL, &st, polys, true, 0}, buf, cap);
}

/* The layer of far_mask_calls: 2 Mi pixels, over BAND_MASK_NEAR. */
#define FAR_W 1920
#define FAR_H 1080

/*
 * The tiny calls' attack (PROTO_MAX_CONTOURS polygons of no point) on a
 * layer of FAR_W x FAR_H through a mask replaced, whose 2 MiB no longer
 * stay in the cache between calls (an attack on BAND_MASK_PIXEL_FAR:
 * ratio >= 1 alone).
 */
static int far_mask_calls(struct rig *r, uint8_t *buf, size_t cap)
{
	static uint32_t counts[PROTO_MAX_CONTOURS];
	struct raster_point none = {0, 0};
	uint8_t *mk = malloc((size_t)FAR_W * FAR_H);
	uint64_t *rows = malloc(BAND_PROFILE_WORDS * (FAR_H + 1) * sizeof(*rows));
	struct raster_mask mask = {mk, FAR_W, FAR_H, FAR_W};
	struct raster_target t = {NULL, NULL, NULL, &mask, RASTER_MASK_REPLACE, false};
	struct raster_style st = raster_style_default();
	uint32_t polys = PROTO_MAX_CONTOURS;
	struct raster_surface s;
	struct proto_request req;
	double v[MAX_REPS + 1], points, model = 0;
	uint64_t prep;
	int err = canvas_init(&s, FAR_W, FAR_H);

	if (!mk || !rows || err) {
		err = -ENOMEM;
		goto out;
	}
	err = request_of(buf, cap, PROTO_POLYGONS, PROTO_F64, &polys, 4, counts, sizeof(counts),
			 &req);
	s.target = &t;
	memset(mk, 255, (size_t)FAR_W * FAR_H);
	for (unsigned i = 0; i <= r->reps && !err; i++) {
		double t0 = timing_now_ms();

		for (uint32_t c = 0; c < polys && !err; c++)
			err = raster_fill_polygon(r->ctx, &s, &none, &counts[c], 1, &st);
		v[i] = timing_now_ms() - t0;
	}
	if (!err) {
		band_profile(&req, &st, NULL, &s, rows, &prep, &points);
		for (int32_t i = 0; i < FAR_H; i++)
			model += (double)rows[i];
		report_bound(r, "target=mask_replace layer=1920x1080 polygons=4096 tiny=0 aa=exact",
			     timing_median(v + 1, r->reps), (model + (double)prep) * 1e-6);
	}
out:
	canvas_finish(&s);
	free(rows);
	free(mk);
	return err < 0 ? err : 0;
}

/* One POLYGONS request (1: a POLYGON) of polys polygons of n points p, named kind=n, by aa. */
static int polygons_cost(struct rig *r, const struct raster_point *p, uint32_t n, uint32_t polys,
			 enum raster_aa aa, const char *kind, uint8_t *buf, size_t cap)
{
	struct raster_style st = raster_style_default();
	char name[64];

	st.color = 0xc080ff40u;
	st.aa = aa;
	snprintf(name, sizeof(name), "polygons=%u %s=%u", polys, kind, n);
	return shape_cost(r, name, &(struct shape){p, n, NULL, &st, polys, true, 0}, buf, cap);
}

/*
 * polys polygons (1: a POLYGON, else one POLYGONS request) of n points
 * each, zigzagging 3 px wide down 400 rows in an order that makes their
 * edges cross (each point 13 / n of the height below the last, wrapping):
 * few points a call and many rows, or many edges meeting in every pixel
 * of a narrow box (attacks on the small calls' and the exact overlap's
 * terms: ratio >= 1 alone).
 */
static int zigzags(struct rig *r, uint32_t n, uint32_t polys, enum raster_aa aa, uint8_t *buf,
		   size_t cap)
{
	static struct raster_point p[PROTO_MAX_POINTS];

	for (uint32_t c = 0; c < polys; c++)
		for (uint32_t i = 0; i < n; i++)
			p[c * n + i] = (struct raster_point){
				(double)(c * 7 % 780) + 5 + (i % 2 ? 3 : 0) + 2.0 * i / n,
				40 + (double)(i * 13 % n) * 400 / n};
	return polygons_cost(r, p, n, polys, aa, "zigzag", buf, cap);
}

/*
 * polys polygons of n points each in one POLYGONS request, zigzagging
 * 790 px across the layer within one row in the same crossing order, each
 * edge nearly level: every pixel of the row holds a piece of each edge,
 * a part inside it and one left of it (an attack on the exact overlap's
 * terms for pieces across many columns: ratio >= 1 alone).
 */
static int flat_zigzags(struct rig *r, uint32_t n, uint32_t polys, uint8_t *buf, size_t cap)
{
	static struct raster_point p[PROTO_MAX_POINTS];

	for (uint32_t c = 0; c < polys; c++)
		for (uint32_t i = 0; i < n; i++)
			p[c * n + i] = (struct raster_point){5 + (i % 2 ? 790 : 0) + 0.01 * i,
							     40.3 + (double)(i * 13 % n) / n};
	return polygons_cost(r, p, n, polys, RASTER_AA_EXACT, "flat_zigzag", buf, cap);
}

/*
 * polys polygons of n points each in one POLYGONS request (1: a POLYGON),
 * each a fan 3 rows high whose edges all pass near one point midway, so
 * that the aliased fill's active edges reverse their order between its
 * rows: about n^2 / 2 moves of an insertion sort in one row (an attack on
 * the edge table's term, aliased or sampled by aa: ratio >= 1 alone).
 */
static int fans(struct rig *r, uint32_t n, uint32_t polys, enum raster_aa aa, uint8_t *buf,
		size_t cap)
{
	static struct raster_point p[PROTO_MAX_POINTS];

	for (uint32_t c = 0; c < polys; c++)
		for (uint32_t i = 0; i < n; i++) {
			double a = 5 + 390.0 * (i / 2) / (n / 2), y = 20 + c * 440.0 / polys;

			p[c * n + i] = i % 2 ? (struct raster_point){WIDTH - a, y + 3}
					     : (struct raster_point){a, y};
		}
	return polygons_cost(r, p, n, polys, aa, "fan", buf, cap);
}

/*
 * A random polygon of n points in a box of w x h px (one POLYGON): its
 * many edges cross in every pixel of a small box, wide pieces sharing
 * pixels with many others (an attack on the exact overlap's pair and step
 * terms, and on the other modes' edges in a row: ratio >= 1 alone).
 */
static int boxed_random(struct rig *r, uint32_t n, double w, double h, enum raster_aa aa,
			uint8_t *buf, size_t cap)
{
	static struct raster_point p[1024];
	struct rng g = {SEED + n};
	char kind[32];

	for (uint32_t i = 0; i < n; i++)
		p[i] = (struct raster_point){5.25 + rng_range(&g, 0, w), 40.25 + rng_range(&g, 0, h)};
	snprintf(kind, sizeof(kind), "random%.0fx%.0f", w, h);
	return polygons_cost(r, p, n, 1, aa, kind, buf, cap);
}

struct lines {
	const struct raster_point *ends;
	size_t count;
	const struct raster_style *st;
};

static int draw_lines(struct rig *r, const void *arg)
{
	const struct lines *l = arg;

	return raster_draw_lines(r->ctx, &r->s, l->ends, l->count, l->st) < 0 ? -1 : 0;
}

/*
 * TRAPEZOIDS short wide segments in one SEGMENTS request (a fill call
 * each, as x11perf's seg tests but 2 px wide, round capped, antialiased).
 */
static int short_segments(struct rig *r, int size, enum raster_aa aa, uint8_t *buf, size_t cap)
{
	static struct raster_point p[2 * TRAPEZOIDS];
	struct raster_style st = raster_style_default();
	struct lines l = {p, TRAPEZOIDS, &st};
	int cell = size + 4, per_col = 480 / cell, cols = 600 / cell;
	struct proto_request req;
	char what[96];
	double ms;
	int err;

	st.color = 0xc080ff40u;
	st.aa = aa;
	st.line_width = 2;
	st.cap = RASTER_CAP_ROUND;
	for (int i = 0; i < TRAPEZOIDS; i++) {
		double a = 2 * M_PI * i / TRAPEZOIDS, h = size / 2.0;
		double x = (double)(i / per_col % cols * cell) + h + 2;
		double y = (double)(i % per_col * cell) + h + 2;

		p[2 * i] = (struct raster_point){x - h * cos(a), y - h * sin(a)};
		p[2 * i + 1] = (struct raster_point){x + h * cos(a), y + h * sin(a)};
	}
	err = request_of(buf, cap, PROTO_SEGMENTS, PROTO_F64, &(uint32_t){TRAPEZOIDS}, 4, p,
			 sizeof(p), &req);
	if (err)
		return err;
	ms = time_fill(r, draw_lines, &l);
	if (ms < 0)
		return -EINVAL;
	snprintf(what, sizeof(what), "plain segments=%d length=%d width=2 aa=%s", TRAPEZOIDS, size,
		 aa_name[aa]);
	report(r, what, ms, model_ms(r, &req, &st, NULL));
	return 0;
}

/*
 * Polygons and motions, plain and through a target: a star over most of
 * the layer, a random polygon of 256 points, and motions of a star of 10
 * points over 1 to 256 time samples and the random polygon over 16,
 * against band_profile.
 */
static int targets_and_motions(struct rig *r, bool quick)
{
	static const uint32_t samples[] = {1, 16, 64, 256};
	static uint8_t buf[PROTO_MAX_MESSAGE] __attribute__((aligned(8)));
	static struct raster_point comb[4 * COMB_TEETH];
	struct raster_point star[10], poly[256];
	const struct raster_point rect[4] = {
		{20.5, 20.5}, {WIDTH - 20.5, 20.5}, {WIDTH - 20.5, HEIGHT - 20.5}, {20.5, HEIGHT - 20.5}};
	struct raster_point twice[8];
	struct raster_style st = raster_style_default();
	struct rng g = {SEED};
	char name[64];
	int err = 0;

	st.color = 0xc080ff40u;
	memcpy(twice, rect, sizeof(rect));
	memcpy(twice + 4, rect, sizeof(rect));
	shape_points(&g, star, 10, 220);
	shape_points(&g, poly, 256, 0);
	comb_points(comb);
	for (int aa = RASTER_AA_NONE; aa <= RASTER_AA_GRID4 && !err; aa += 1 + (aa == 1)) {
		st.aa = (enum raster_aa)aa;
		err = shape_cost(r, "star", &(struct shape){star, 10, NULL, &st, 1, false, 0}, buf,
				 sizeof(buf));
		if (!err)
			err = shape_cost(r, "random256",
					 &(struct shape){poly, 256, NULL, &st, 1, false, 0}, buf,
					 sizeof(buf));
		if (!err && !quick)
			err = shape_cost(r, "comb4096",
					 &(struct shape){comb, 4 * COMB_TEETH, NULL, &st, 1, true, 0},
					 buf, sizeof(buf));
	}
	/*
	 * A rectangle over most of the layer (every pixel of its box covered),
	 * and each other operator on it and on the star, exact; MULTIPLY, the
	 * costliest, aliased too and on the random polygon.
	 */
	for (int op = 0; op < RASTER_BLEND_COUNT && !err; op++)
		for (int aa = RASTER_AA_NONE; aa <= RASTER_AA_EXACT && !err; aa++) {
			bool all = op == RASTER_BLEND_MULTIPLY;

			if (aa == RASTER_AA_NONE && !all && op)
				continue;
			st.aa = (enum raster_aa)aa;
			st.blend = (enum raster_blend)op;
			snprintf(name, sizeof(name), "star op=%s", op_name[op]);
			if (op)
				err = shape_cost(r, name,
						 &(struct shape){star, 10, NULL, &st, 1, false, 0},
						 buf, sizeof(buf));
			snprintf(name, sizeof(name), "rectangle op=%s", op_name[op]);
			if (!err)
				err = shape_cost(r, name,
						 &(struct shape){rect, 4, NULL, &st, 1, false, 0}, buf,
						 sizeof(buf));
			snprintf(name, sizeof(name), "random256 op=%s", op_name[op]);
			if (!err && all)
				err = shape_cost(r, name,
						 &(struct shape){poly, 256, NULL, &st, 1, false, 0},
						 buf, sizeof(buf));
		}
	st.blend = RASTER_BLEND_SRC_OVER;
	/*
	 * The attacks on the target's terms: every covered pixel a run of its
	 * own (a stencil of alternating values), runs of 1 or 2 pixels at
	 * random (each run's end mispredicted), and a sliver across the
	 * layer, whose box is scanned for its few pixels; the same sliver
	 * 1/64 px past the layer's left border, clipped and so filled by the
	 * general paths (an attack on their edges' terms: ratio >= 1 alone).
	 */
	for (int aa = RASTER_AA_NONE; aa <= RASTER_AA_EXACT && !err; aa++) {
		const struct raster_point sliver[4] = {{0, 0}, {2, 0}, {WIDTH, HEIGHT}, {WIDTH - 2, HEIGHT}};
		const double past = -1.0 / 64;
		const struct raster_point clipped[4] = {
			{past, 0}, {2 + past, 0}, {WIDTH + past, HEIGHT}, {WIDTH - 2 + past, HEIGHT}};

		st.aa = (enum raster_aa)aa;
		err = shape_cost(r, "rectangle stencil=alternating",
				 &(struct shape){rect, 4, NULL, &st, 1, false, 1}, buf, sizeof(buf));
		/* and under each other operator, each pixel of a run of its own blended alone */
		for (int op = RASTER_BLEND_SRC; op < RASTER_BLEND_COUNT && !err; op++) {
			st.blend = (enum raster_blend)op;
			snprintf(name, sizeof(name), "rectangle stencil=alternating op=%s",
				 op_name[op]);
			err = shape_cost(r, name, &(struct shape){rect, 4, NULL, &st, 1, false, 1},
					 buf, sizeof(buf));
		}
		/* runs of 1 or 2 at random, under SRC_OVER and the dearest operator */
		for (int i = 0; i < 2 && !err; i++) {
			int op = i ? RASTER_BLEND_SCREEN : RASTER_BLEND_SRC_OVER;

			st.blend = (enum raster_blend)op;
			snprintf(name, sizeof(name), "rectangle stencil=runs12 op=%s", op_name[op]);
			err = shape_cost(r, name, &(struct shape){rect, 4, NULL, &st, 1, false, 2},
					 buf, sizeof(buf));
			/*
			 * twice in one batch: the first call writes the stencil, so
			 * the second is charged the runs it read before the batch
			 * and those the first call's box and edges may leave, or
			 * each pixel as a run of its own (BAND_TARGET_PIXEL), over
			 * runs of 1 or 2 at random
			 */
			snprintf(name, sizeof(name), "polygons=2 rectangle stencil=runs12 op=%s",
				 op_name[op]);
			if (!err)
				err = shape_cost(r, name,
						 &(struct shape){twice, 4, NULL, &st, 2, true, 2}, buf,
						 sizeof(buf));
		}
		/*
		 * the star and the random polygon, whose boxes are mostly empty,
		 * each covered pixel a run of its own and no run elsewhere: the
		 * runs all where the model counts them (in each row between the
		 * call's edges there), under SRC_OVER and the dearest operator
		 */
		for (int i = 0; i < 2 && !err; i++) {
			int op = i ? RASTER_BLEND_SCREEN : RASTER_BLEND_SRC_OVER;

			st.blend = (enum raster_blend)op;
			snprintf(name, sizeof(name), "star stencil=covered op=%s", op_name[op]);
			err = shape_cost(r, name, &(struct shape){star, 10, NULL, &st, 1, true, 3},
					 buf, sizeof(buf));
			snprintf(name, sizeof(name), "random256 stencil=covered op=%s",
				 op_name[op]);
			if (!err)
				err = shape_cost(r, name,
						 &(struct shape){poly, 256, NULL, &st, 1, true, 3},
						 buf, sizeof(buf));
		}
		st.blend = RASTER_BLEND_SRC_OVER;
		if (!err)
			err = shape_cost(r, "sliver", &(struct shape){sliver, 4, NULL, &st, 1, true, 0},
					 buf, sizeof(buf));
		if (!err)
			err = shape_cost(r, "sliver=clipped",
					 &(struct shape){clipped, 4, NULL, &st, 1, true, 0}, buf,
					 sizeof(buf));
	}
	for (int aa = RASTER_AA_NONE; aa <= RASTER_AA_EXACT && !err; aa++)
		for (int size = 10; size <= 100 && !err; size *= 10)
			err = trapezoids(r, size, (enum raster_aa)aa, buf, sizeof(buf));
	for (int aa = RASTER_AA_NONE; aa <= RASTER_AA_EXACT && !err; aa++)
		for (int w = 1; w <= 100 && !err; w *= w < 3 ? 3 : 10)
			err = columns(r, w, false, (enum raster_aa)aa, buf, sizeof(buf));
	for (int aa = RASTER_AA_NONE; aa <= RASTER_AA_EXACT && !err; aa++)
		for (int w = 1; w <= 3 && !err; w += 2)
			err = columns(r, w, true, (enum raster_aa)aa, buf, sizeof(buf));
	for (int aa = RASTER_AA_NONE; aa <= RASTER_AA_EXACT && !err; aa++)
		err = flat_slivers(r, (enum raster_aa)aa, buf, sizeof(buf));
	/* many fill calls of a pixel or none, each clearing the mask over the clip */
	for (int aa = RASTER_AA_NONE; aa <= RASTER_AA_EXACT && !err; aa++)
		for (uint32_t n = 0; n <= 3 && !err; n += 3)
			err = tiny_calls(r, n, PROTO_MAX_CONTOURS, (enum raster_aa)aa, buf,
					 sizeof(buf));
	if (!err)
		err = far_mask_calls(r, buf, sizeof(buf));
	/* batches within a message in float64; and one polygon */
	for (int aa = RASTER_AA_NONE; aa <= RASTER_AA_EXACT && !err; aa++) {
		for (uint32_t n = 3; n <= 48 && !err; n *= 4)
			err = zigzags(r, n, 32768 / n > 4096 ? 4096 : 32768 / n, (enum raster_aa)aa,
				      buf, sizeof(buf));
		if (!err)
			err = zigzags(r, 384, 1, (enum raster_aa)aa, buf, sizeof(buf));
	}
	/* fans reversing the aliased fill's active edges: one, and many down the layer */
	for (uint32_t n = 256; n <= 16384 && !err; n *= 4)
		err = fans(r, n, 1, RASTER_AA_NONE, buf, sizeof(buf));
	if (!err)
		err = fans(r, 256, 100, RASTER_AA_NONE, buf, sizeof(buf));
	if (!err)
		err = fans(r, 4096, 1, RASTER_AA_GRID4, buf, sizeof(buf));
	/* 24-point zigzags down the layer, and across it within one row */
	if (!err)
		err = zigzags(r, 24, 1365, RASTER_AA_EXACT, buf, sizeof(buf));
	for (uint32_t n = 4; n <= 24 && !err; n *= 6)
		err = flat_zigzags(r, n, n == 4 ? 256 : 32, buf, sizeof(buf));
	/* random polygons of 64 to 1,024 points in boxes of 30 x 30, 60 x 60 and 790 x 60 */
	for (int aa = RASTER_AA_NONE; aa <= RASTER_AA_GRID4 && !err; aa += 1 + (aa == 1))
		for (int b = 0; b < 3 && !err; b++)
			for (uint32_t n = 64; n <= 1024 && !err; n *= 4)
				err = boxed_random(r, n, b == 2 ? 790 : 30 * (b + 1), b ? 60 : 30,
						   (enum raster_aa)aa, buf, sizeof(buf));
	for (int size = 10; size <= 100 && !err; size *= 10)
		err = short_segments(r, size, RASTER_AA_EXACT, buf, sizeof(buf));
	st.aa = RASTER_AA_EXACT;
	shape_points(&g, star, 10, 60);
	for (size_t i = 0; i < (quick ? 2 : 4) && !err; i++) {
		struct raster_motion m = {{WIDTH / 2.0, HEIGHT / 2.0}, {0, 0, 0, 1},
					  {200, 60, 1.2, 1.5},	       samples[i],
					  RASTER_TIME_JITTER,	       3};

		snprintf(name, sizeof(name), "motion star samples=%u", samples[i]);
		err = shape_cost(r, name, &(struct shape){star, 10, &m, &st, 1, false, 0}, buf,
				 sizeof(buf));
	}
	if (!err && !quick) {
		/* self-crossing: the exact fill costs many times the fill model at every instant */
		struct raster_motion m = {{WIDTH / 2.0, HEIGHT / 2.0}, {0, 0, 0, 1},
					  {40, 25, 1.5, 1.25},	       16,
					  RASTER_TIME_JITTER,	       3};

		err = shape_cost(r, "motion random256 samples=16",
				 &(struct shape){poly, 256, &m, &st, 1, false, 0}, buf, sizeof(buf));
	}
	if (!err) {
		/*
		 * Attacks on the instants' terms (ratio >= 1 alone): the random
		 * polygon's one stochastic sample posed over the layer, far above
		 * or below it at the shutter's middle (the instant a regular time
		 * would take); the star crossing the layer in 16 samples, each
		 * instant's box apart from the others' (their sums over their
		 * own boxes, not the sweep's).
		 */
		struct raster_motion m = {{WIDTH / 2.0, HEIGHT / 2.0}, {0, 0, 0, 1},
					  {0, 0, 0, 1},		       1,
					  RASTER_TIME_STOCHASTIC,      3};
		double t;

		while (fabs(raster_motion_time(&m, 0) - 0.5) < 0.25)
			m.seed++;
		t = raster_motion_time(&m, 0);
		m.from.ty = -1e4 * t;
		m.to.ty = 1e4 * (1 - t);
		err = shape_cost(r, "motion random256 stochastic samples=1",
				 &(struct shape){poly, 256, &m, &st, 1, true, 0}, buf, sizeof(buf));
		shape_points(&g, star, 10, 20);
		for (int i = 0; i < 10; i++)
			star[i].x -= WIDTH / 2.0 - 30;
		m = (struct raster_motion){{30, HEIGHT / 2.0}, {0, 0, 0, 1}, {WIDTH - 60, 0, 0, 1},
					   16, RASTER_TIME_JITTER, 3};
		if (!err)
			err = shape_cost(r, "motion star fast samples=16",
					 &(struct shape){star, 10, &m, &st, 1, true, 0}, buf,
					 sizeof(buf));
	}
	return err;
}

/*
 * Median ms of converting 2048 x 2048 texels of a format's random bytes
 * into a new texture, as TEXTURE_DATA does (the texture's memory faulted
 * in by the writing), against texture_convert_cost.
 */
static void conversions(struct rig *r)
{
	enum { SIDE = 2048, N = SIDE * SIDE };
	static const char *const name[] = {"", "argb8888", "argb8888_premul", "rgb565", "a8"};
	uint8_t *src = malloc((size_t)N * 4);
	struct rng g = {SEED};

	for (size_t i = 0; src && i < (size_t)N * 4; i += 8) {
		uint64_t v = rng_next(&g);

		memcpy(src + i, &v, 8);
	}
	for (uint32_t f = 1; src && f < PROTO_TEXEL_END; f++) {
		struct proto_texture_rect rect = {1, f, 0, 0, SIDE, SIDE};
		double v[MAX_REPS];
		char what[96];

		for (unsigned i = 0; i < r->reps; i++) {
			struct texture *t = texture_create(1, SIDE, SIDE, f);
			double t0 = timing_now_ms();

			if (t)
				texture_write(t, &rect, src);
			v[i] = timing_now_ms() - t0;
			texture_destroy(t);
		}
		snprintf(what, sizeof(what), "work=convert format=%s texels=%d", name[f], N);
		report(r, what, timing_median(v, r->reps),
		       (double)texture_convert_cost(f, N) * 1e-6);
	}
	free(src);
}

/* Carry out t's work in parts of BAND_BUDGET, as the daemon does: what the model said, in ms. */
static double work_all(struct texture *t, bool levels)
{
	uint64_t sum = 0;

	while (texture_busy(t, levels))
		sum += texture_work(t, levels, BAND_BUDGET);
	return (double)sum * 1e-6;
}

/* Write len bytes of texels into fd from its start, as a client fills its memfd: 0 or -1. */
static int write_all(int fd, size_t len)
{
	static uint8_t buf[1 << 16];

	memset(buf, 0x5a, sizeof(buf));
	for (size_t at = 0; at < len; at += sizeof(buf))
		if (pwrite(fd, buf, len - at < sizeof(buf) ? len - at : sizeof(buf), (off_t)at) < 0)
			return -1;
	return 0;
}

/*
 * Memfd textures of 2048 x 2048 texels made and read (converted, or
 * scanned in place) in parts as the daemon does, from a sparse memfd
 * whose every page is a hole the reading fills (the model's case), and
 * from one the client wrote (its pages there: the model's bound is far
 * above, target ratio >= 1 only): the median ms.
 */
static void memfd_textures(struct rig *r)
{
	static const struct {
		uint32_t format;
		bool seal_write, written;
		const char *what;
	} kinds[] = {
		{PROTO_TEXEL_A8, false, false, "format=a8 converted"},
		{PROTO_TEXEL_ARGB8888, true, false, "format=argb8888 converted sealed"},
		{PROTO_TEXEL_ARGB8888_PREMUL, true, false, "format=argb8888_premul scanned sealed"},
		{PROTO_TEXEL_ARGB8888_PREMUL, false, false, "format=argb8888_premul scanned"},
		{PROTO_TEXEL_A8, false, true, "format=a8 converted written"},
	};

	for (size_t k = 0; k < sizeof(kinds) / sizeof(*kinds); k++) {
		struct proto_texture_memfd m = {1, 2048, 2048, kinds[k].format, 0, 0, 0};
		double v[MAX_REPS], model = 0;
		char what[128];
		unsigned n = 0;

		m.stride = m.width * proto_texel_bpp(m.format);
		for (unsigned i = 0; i < r->reps; i++) {
			int fd = memfd_create("cost", MFD_CLOEXEC | MFD_ALLOW_SEALING);
			size_t len = (size_t)m.stride * m.height;
			struct texture *t = NULL;
			bool sealed;
			const char *why;
			double t0;

			if (fd < 0 || ftruncate(fd, (off_t)len) < 0 ||
			    (kinds[k].written && write_all(fd, len) < 0) ||
			    fcntl(fd, F_ADD_SEALS,
				  F_SEAL_SHRINK | (kinds[k].seal_write ? F_SEAL_WRITE : 0)) < 0 ||
			    texture_memfd_check(fd, &m, &sealed, &why) < 0) {
				if (fd >= 0)
					close(fd);
				continue;
			}
			t0 = timing_now_ms();
			t = texture_create_memfd(fd, &m, sealed);
			model = t ? work_all(t, false) : 0;
			v[n] = timing_now_ms() - t0;
			n += t != NULL;
			texture_destroy(t);
			close(fd);
		}
		if (!n)
			continue;
		snprintf(what, sizeof(what), "work=memfd %s texels=%u", kinds[k].what,
			 m.width * m.height);
		if (kinds[k].written)
			report_bound(r, what, timing_median(v, n), model);
		else
			report(r, what, timing_median(v, n), model);
	}
}

/*
 * Mip levels of an even and an odd texture allocated and built in parts as
 * the daemon does, whole and again over a dirty square: the median ms.
 */
static void mipmaps(struct rig *r)
{
	static const struct {
		int32_t side, dirty;
	} kinds[] = {{2048, 0}, {2047, 0}, {2048, 256}, {2047, 256}};

	for (size_t k = 0; k < sizeof(kinds) / sizeof(*kinds); k++) {
		int32_t n = kinds[k].side, dn = kinds[k].dirty;
		struct rng g = {SEED};
		uint32_t *px = random_texels(&g, (size_t)n * n, false);
		struct texture *t =
			texture_create(1, (uint32_t)n, (uint32_t)n, PROTO_TEXEL_ARGB8888_PREMUL);
		struct proto_texture_rect all = {
			1, PROTO_TEXEL_ARGB8888_PREMUL, 0, 0, (uint32_t)n, (uint32_t)n};
		struct proto_texture_rect d = {1,
					       PROTO_TEXEL_ARGB8888_PREMUL,
					       (uint32_t)n / 3,
					       (uint32_t)n / 3,
					       (uint32_t)dn,
					       (uint32_t)dn};
		double v[MAX_REPS], model = 0;
		char what[96];

		if (!px || !t) {
			free(px);
			texture_destroy(t);
			continue;
		}
		texture_write(t, &all, (const uint8_t *)px);
		for (unsigned i = 0; i < r->reps; i++) {
			double t0;

			if (!dn)
				texture_free_mipmaps(t);
			else if (texture_mipmaps(t) == 0 && work_all(t, true) >= 0)
				texture_write(t, &d, (const uint8_t *)px);
			t0 = timing_now_ms();
			model = texture_mipmaps(t) == 0 ? work_all(t, true) : 0;
			v[i] = timing_now_ms() - t0;
		}
		snprintf(what, sizeof(what), "work=mipmap side=%d dirty=%d", n, dn);
		report(r, what, timing_median(v, r->reps), model);
		texture_destroy(t);
		free(px);
	}
}

int bench_cost(const struct bench_opts *o)
{
	struct rig r;
	int err = rig_init(&r, o);

	if (!err) {
		printf("# cost: the daemon's cost model (daemon/band.c) against the rasterizer on "
		       "%ux%u, ms = median CPU ms of %u repetitions, ratio = model_ms / ms\n",
		       WIDTH, HEIGHT, r.reps);
		err = images(&r, o->quick);
	}
	if (!err)
		err = meshes(&r, o->quick);
	if (!err)
		err = targets_and_motions(&r, o->quick);
	if (!err) {
		conversions(&r);
		memfd_textures(&r);
		mipmaps(&r);
		printf("cost summary lines=%u within=%u\n", r.lines, r.within);
	}
	rig_finish(&r);
	return err;
}
