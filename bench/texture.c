/* SPDX-License-Identifier: MIT */
/*
 * Textures: drawn images and textured meshes against cairo's image
 * patterns and against memcpy, in one process, our draw then cairo's in
 * every repetition ("texture" lines); then the filters' error against
 * time (filter.c).
 *
 *  - quads: 1,000 copies of a 64 x 64 sprite, each a 96 x 96 px square
 *    turned by a random angle, bilinear, onto a cleared 1920x1080 frame:
 *    raster_draw_image per quad, and (reported) a 2-triangle textured
 *    raster_draw_mesh per quad, against cairo filling each quad's path
 *    with the sprite as a transformed surface pattern
 *    (cairo_pattern_set_matrix, CAIRO_FILTER_BILINEAR, CAIRO_EXTEND_PAD,
 *    which is the CLAMP wrap). Target: ratio >= 2.
 *  - splash: a 1920x1080 picture drawn 1:1 at (37, 41) on a 2048x1200
 *    frame. Opaque: against one memcpy of its bytes into the frame, target
 *    ms <= 1.5 x memcpy_ms. With alpha varying over the whole range,
 *    SRC_OVER onto an opaque frame against cairo_set_source_surface and
 *    cairo_paint. Target: ratio >= 1.5.
 *  - minify and the filters' error against time: filter.c.
 * ratio = cairo_ms / ms; mean_diff is the mean channel difference of the
 * two pictures (1/255), which shows both drew the same thing.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "boxfilter.h"
#include "canvas.h"
#include "pattern.h"
#include "peer.h"
#include "rng.h"
#include "texture.h"
#include "timing.h"

#define WIDTH 1920
#define HEIGHT 1080
#define SEED 11
#define PI 3.14159265358979323846
#define SPRITE 64
#define QUAD_SIDE 96.0
#define SPLASH_X 37
#define SPLASH_Y 41
#define SPLASH_FRAME_W 2048
#define SPLASH_FRAME_H 1200

int texture_pair_init(struct texture_pair *p, int32_t w, int32_t h)
{
	*p = (struct texture_pair){0};
	if (canvas_init(&p->ours, w, h) || canvas_init(&p->theirs, w, h))
		return -ENOMEM;
	p->cr = peer_create(&p->theirs);
	return p->cr ? 0 : -ENOMEM;
}

void texture_pair_finish(struct texture_pair *p)
{
	peer_destroy(p->cr);
	p->cr = NULL;
	canvas_finish(&p->ours);
	canvas_finish(&p->theirs);
}

void texture_pair_zero_theirs(struct texture_pair *p)
{
	canvas_zero(&p->theirs);
	cairo_surface_mark_dirty(cairo_get_target(p->cr));
}

/* A quad's corners (where the texture's corners go) and cairo's user-to-texel matrix. */
struct quad {
	struct raster_point q[4];
	cairo_matrix_t m;
};

/* n squares of QUAD_SIDE px at random places (inside the frame) and angles. */
static void make_quads(struct quad *qs, uint32_t n, int32_t tw, int32_t th)
{
	static const double corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
	double h = QUAD_SIDE / 2, reach = h * sqrt(2) + 1;
	struct rng rg = {SEED};

	for (uint32_t i = 0; i < n; i++) {
		double cx = rng_range(&rg, reach, WIDTH - reach);
		double cy = rng_range(&rg, reach, HEIGHT - reach);
		double a = rng_range(&rg, 0, 2 * PI), c = cos(a), s = sin(a);

		for (int k = 0; k < 4; k++) {
			double lx = corner[k][0] * h, ly = corner[k][1] * h;

			qs[i].q[k] =
				(struct raster_point){cx + c * lx - s * ly, cy + s * lx + c * ly};
		}
		cairo_matrix_init_translate(&qs[i].m, cx, cy);
		cairo_matrix_rotate(&qs[i].m, a);
		cairo_matrix_scale(&qs[i].m, QUAD_SIDE / tw, QUAD_SIDE / th);
		cairo_matrix_translate(&qs[i].m, -tw / 2.0, -th / 2.0);
		cairo_matrix_invert(&qs[i].m);
	}
}

/* Quad q as a 2-triangle mesh, (u, v) the texture's corners. */
static void quad_mesh(const struct quad *q, struct raster_vertex v[4])
{
	static const double uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};

	for (int k = 0; k < 4; k++)
		v[k] = (struct raster_vertex){
			.x = q->q[k].x, .y = q->q[k].y, .w = 1, .u = uv[k][0], .v = uv[k][1]};
}

static int draw_quads(struct texture_rig *r, struct raster_surface *s, const struct quad *qs,
		      uint32_t n, const struct raster_sampler *sm, bool mesh)
{
	static const uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
	struct raster_style st = raster_style_default();
	struct raster_vertex v[4];
	struct raster_mesh m = {v, 4, RASTER_VERTEX_UV, idx, 6, RASTER_TRIANGLES, sm};
	int err = 0;

	for (uint32_t i = 0; !err && i < n; i++) {
		if (!mesh) {
			err = raster_draw_image(r->ctx, s, sm, qs[i].q, &st);
			continue;
		}
		quad_mesh(&qs[i], v);
		err = raster_draw_mesh(r->ctx, s, &m, &st, NULL, NULL);
	}
	return err;
}

static void cairo_quads(cairo_t *cr, cairo_pattern_t *pat, const struct quad *qs, uint32_t n)
{
	for (uint32_t i = 0; i < n; i++) {
		cairo_pattern_set_matrix(pat, &qs[i].m);
		cairo_set_source(cr, pat);
		cairo_move_to(cr, qs[i].q[0].x, qs[i].q[0].y);
		for (int k = 1; k < 4; k++)
			cairo_line_to(cr, qs[i].q[k].x, qs[i].q[k].y);
		cairo_close_path(cr);
		cairo_fill(cr);
	}
	cairo_surface_flush(cairo_get_target(cr));
}

enum quad_way { QUADS_IMAGE, QUADS_MESH, QUADS_CAIRO, QUADS_WAYS };

struct quad_job {
	const struct quad *qs;
	uint32_t n;
	struct raster_sampler sampler;
	cairo_pattern_t *pat;
};

/* One frame of the quads drawn one way, onto a cleared surface: its ms, *err set on failure. */
static double quad_frame(struct texture_rig *r, struct texture_pair *p, const struct quad_job *j,
			 enum quad_way way, int *err)
{
	double t0;

	if (way == QUADS_CAIRO) {
		texture_pair_zero_theirs(p);
		t0 = timing_now_ms();
		cairo_quads(p->cr, j->pat, j->qs, j->n);
		return timing_now_ms() - t0;
	}
	canvas_zero(&p->ours);
	t0 = timing_now_ms();
	*err = draw_quads(r, &p->ours, j->qs, j->n, &j->sampler, way == QUADS_MESH);
	return timing_now_ms() - t0;
}

/* Every way in turn, repeated (the first round untimed); then ours, each way, against cairo's. */
static int time_quads(struct texture_rig *r, struct texture_pair *p, struct quad_job *j,
		      double ms[QUADS_WAYS], double diff[2])
{
	double t[QUADS_WAYS][TEXTURE_MAX_REPS];
	int err = 0;

	for (unsigned i = 0; !err && i <= r->reps; i++)
		for (int w = 0; !err && w < QUADS_WAYS; w++)
			t[w][i ? i - 1 : 0] = quad_frame(r, p, j, (enum quad_way)w, &err);
	for (int w = 0; !err && w < QUADS_WAYS; w++)
		ms[w] = timing_median(t[w], r->reps);
	for (int w = 0; !err && w < 2; w++) {
		quad_frame(r, p, j, (enum quad_way)w, &err);
		diff[w] = canvas_diff(&p->ours, &p->theirs, NULL);
	}
	return err;
}

static void print_quads(const struct quad_job *j, const double ms[QUADS_WAYS], const double diff[2])
{
	for (int w = 0; w < 2; w++) {
		double ratio = ms[QUADS_CAIRO] / ms[w];

		printf("texture scene=quads draw=%s filter=bilinear quads=%u texture=%dx%d "
		       "side=%.0f ms=%.3f cairo_ms=%.3f ratio=%.2f mean_diff=%.3f",
		       w == QUADS_IMAGE ? "image" : "mesh", j->n, SPRITE, SPRITE, QUAD_SIDE, ms[w],
		       ms[QUADS_CAIRO], ratio, diff[w]);
		if (w == QUADS_IMAGE)
			printf(" target=ratio>=2 pass=%s", ratio >= 2 ? "yes" : "no");
		printf("\n");
	}
}

/* 1,000 rotated bilinear sprites (200 quick), image and mesh, against cairo. */
static int bench_quads(struct texture_rig *r)
{
	uint32_t n = r->quick ? 200 : 1000;
	struct quad *qs = malloc(n * sizeof(*qs));
	struct pattern sprite;
	struct texture_pair p = {0};
	cairo_surface_t *cs = NULL;
	struct quad_job j = {
		qs, n, {NULL, RASTER_FILTER_BILINEAR, RASTER_WRAP_CLAMP, RASTER_WRAP_CLAMP}, NULL};
	double ms[QUADS_WAYS], diff[2];
	int err = pattern_init(&sprite, SPRITE, SPRITE);

	if (!err)
		err = texture_pair_init(&p, WIDTH, HEIGHT);
	if (!err) {
		pattern_sprite(&sprite);
		j.sampler.texture = &sprite.tex;
		cs = peer_texture(&sprite.tex);
		j.pat = cs ? cairo_pattern_create_for_surface(cs) : NULL;
	}
	if (!err && (!qs || !j.pat))
		err = -ENOMEM;
	if (!err) {
		make_quads(qs, n, SPRITE, SPRITE);
		cairo_pattern_set_filter(j.pat, CAIRO_FILTER_BILINEAR);
		cairo_pattern_set_extend(j.pat, CAIRO_EXTEND_PAD);
		err = time_quads(r, &p, &j, ms, diff);
	}
	if (!err)
		print_quads(&j, ms, diff);
	if (j.pat)
		cairo_pattern_destroy(j.pat);
	if (cs)
		cairo_surface_destroy(cs);
	texture_pair_finish(&p);
	pattern_finish(&sprite);
	free(qs);
	return err;
}

/* A w x h picture drawn 1:1 with its top-left corner at (SPLASH_X, SPLASH_Y). */
static void splash_quad(const struct pattern *img, struct raster_point q[4])
{
	double x1 = SPLASH_X + img->tex.width, y1 = SPLASH_Y + img->tex.height;

	q[0] = (struct raster_point){SPLASH_X, SPLASH_Y};
	q[1] = (struct raster_point){x1, SPLASH_Y};
	q[2] = (struct raster_point){x1, y1};
	q[3] = (struct raster_point){SPLASH_X, y1};
}

/* The frame before every splash: opaque gradients, the same each time. */
static void splash_background(uint32_t *bg, int32_t w, int32_t h)
{
	for (int32_t y = 0; y < h; y++)
		for (int32_t x = 0; x < w; x++)
			bg[(size_t)y * w + x] = 0xff000000u | (uint32_t)(x * 255 / w) << 8 |
						(uint32_t)(y * 255 / h);
}

enum splash_way { SPLASH_OURS, SPLASH_MEMCPY, SPLASH_CAIRO, SPLASH_WAYS };

struct splash_job {
	const struct pattern *img;
	const uint32_t *bg; /* the frame's pixels before each draw */
	size_t frame_bytes;
	struct raster_point q[4];
	cairo_surface_t *cs;
};

/* One splash drawn one way onto the background: its ms, *err set on failure. */
static double splash_frame(struct texture_rig *r, struct texture_pair *p,
			   const struct splash_job *j, enum splash_way way, int *err)
{
	struct raster_sampler sm = {&j->img->tex, RASTER_FILTER_BILINEAR, RASTER_WRAP_CLAMP,
				    RASTER_WRAP_CLAMP};
	struct raster_style st = raster_style_default();
	size_t bytes = (size_t)j->img->tex.width * j->img->tex.height * sizeof(uint32_t);
	double t0;

	if (way == SPLASH_CAIRO) {
		memcpy(p->theirs.pixels, j->bg, j->frame_bytes);
		cairo_surface_mark_dirty(cairo_get_target(p->cr));
		t0 = timing_now_ms();
		cairo_set_source_surface(p->cr, j->cs, SPLASH_X, SPLASH_Y);
		cairo_paint(p->cr);
		cairo_surface_flush(cairo_get_target(p->cr));
		return timing_now_ms() - t0;
	}
	memcpy(p->ours.pixels, j->bg, j->frame_bytes);
	t0 = timing_now_ms();
	if (way == SPLASH_MEMCPY)
		memcpy(p->ours.pixels, j->img->texels, bytes);
	else
		*err = raster_draw_image(r->ctx, &p->ours, &sm, j->q, &st);
	return timing_now_ms() - t0;
}

/* Pixels of ours that differ from the image inside the quad or from the background outside. */
static size_t splash_mismatch(const struct texture_pair *p, const struct splash_job *j)
{
	const struct raster_texture *t = &j->img->tex;
	size_t bad = 0;

	for (int32_t y = 0; y < p->ours.height; y++)
		for (int32_t x = 0; x < p->ours.width; x++) {
			size_t at = (size_t)y * p->ours.stride + x;
			bool in = x >= SPLASH_X && x < SPLASH_X + t->width && y >= SPLASH_Y &&
				  y < SPLASH_Y + t->height;
			uint32_t want =
				in ? t->pixels[(size_t)(y - SPLASH_Y) * t->stride + (x - SPLASH_X)]
				   : j->bg[at];

			bad += p->ours.pixels[at] != want;
		}
	return bad;
}

/* Every way in turn, repeated (the first round untimed); ours is left drawn, then cairo's. */
static int time_splash(struct texture_rig *r, struct texture_pair *p, const struct splash_job *j,
		       double ms[SPLASH_WAYS])
{
	static const enum splash_way order[] = {SPLASH_MEMCPY, SPLASH_OURS, SPLASH_CAIRO};
	double t[SPLASH_WAYS][TEXTURE_MAX_REPS];
	int err = 0;

	for (unsigned i = 0; !err && i <= r->reps; i++)
		for (int w = 0; !err && w < SPLASH_WAYS; w++)
			t[order[w]][i ? i - 1 : 0] = splash_frame(r, p, j, order[w], &err);
	for (int w = 0; !err && w < SPLASH_WAYS; w++)
		ms[w] = timing_median(t[w], r->reps);
	return err;
}

static int splash_opaque(struct texture_rig *r, struct texture_pair *p, struct splash_job *j)
{
	double ms[SPLASH_WAYS];
	int err = time_splash(r, p, j, ms);

	if (!err)
		printf("texture scene=splash alpha=opaque size=%dx%d at=%d,%d ms=%.3f "
		       "memcpy_ms=%.3f cairo_ms=%.3f memcpy_ratio=%.2f mismatch=%zu "
		       "target=ms<=1.5*memcpy_ms pass=%s\n",
		       j->img->tex.width, j->img->tex.height, SPLASH_X, SPLASH_Y, ms[SPLASH_OURS],
		       ms[SPLASH_MEMCPY], ms[SPLASH_CAIRO], ms[SPLASH_OURS] / ms[SPLASH_MEMCPY],
		       splash_mismatch(p, j),
		       ms[SPLASH_OURS] <= 1.5 * ms[SPLASH_MEMCPY] ? "yes" : "no");
	return err;
}

static int splash_alpha(struct texture_rig *r, struct texture_pair *p, struct splash_job *j)
{
	double ms[SPLASH_WAYS], max, diff;
	int err = time_splash(r, p, j, ms);

	if (err)
		return err;
	diff = canvas_diff(&p->ours, &p->theirs, &max);
	printf("texture scene=splash alpha=varied size=%dx%d at=%d,%d ms=%.3f cairo_ms=%.3f "
	       "ratio=%.2f memcpy_ms=%.3f mean_diff=%.3f max_diff=%.0f target=ratio>=1.5 pass=%s\n",
	       j->img->tex.width, j->img->tex.height, SPLASH_X, SPLASH_Y, ms[SPLASH_OURS],
	       ms[SPLASH_CAIRO], ms[SPLASH_CAIRO] / ms[SPLASH_OURS], ms[SPLASH_MEMCPY], diff, max,
	       ms[SPLASH_CAIRO] / ms[SPLASH_OURS] >= 1.5 ? "yes" : "no");
	return 0;
}

/* The splash opaque, then with alpha; each a cairo surface over its texels. */
static int bench_splash(struct texture_rig *r)
{
	struct texture_pair p = {0};
	struct pattern img;
	struct splash_job j = {.img = &img};
	uint32_t *bg = NULL;
	int err = pattern_init(&img, WIDTH, HEIGHT);

	if (!err)
		err = texture_pair_init(&p, SPLASH_FRAME_W, SPLASH_FRAME_H);
	j.frame_bytes = (size_t)SPLASH_FRAME_W * SPLASH_FRAME_H * sizeof(uint32_t);
	if (!err && !(bg = malloc(j.frame_bytes)))
		err = -ENOMEM;
	if (!err) {
		splash_background(bg, SPLASH_FRAME_W, SPLASH_FRAME_H);
		j.bg = bg;
		splash_quad(&img, j.q);
	}
	for (int alpha = 0; !err && alpha < 2; alpha++) {
		pattern_splash(&img, alpha);
		j.cs = peer_texture(&img.tex);
		err = !j.cs ? -ENOMEM : alpha ? splash_alpha(r, &p, &j) : splash_opaque(r, &p, &j);
		if (j.cs)
			cairo_surface_destroy(j.cs);
	}
	free(bg);
	texture_pair_finish(&p);
	pattern_finish(&img);
	return err;
}

int bench_texture(const struct bench_opts *o)
{
	FILE *csv = accuracy_csv_open(o->csv, false);
	struct texture_rig r = {raster_ctx_create(),
				o->reps < 3		     ? 3
				: o->reps > TEXTURE_MAX_REPS ? TEXTURE_MAX_REPS
							     : o->reps,
				o->quick};
	int err = r.ctx ? 0 : -ENOMEM;

	if (o->csv && !csv)
		err = -errno;
	printf("# texture: cairo %s, ms = median CPU ms of %u repetitions, ratio = cairo_ms / ms\n",
	       cairo_version_string(), r.reps);
	if (!err)
		err = bench_quads(&r);
	if (!err)
		err = bench_splash(&r);
	if (!err)
		err = texture_filters(&r, csv);
	if (csv)
		fclose(csv);
	raster_ctx_destroy(r.ctx);
	return err;
}
