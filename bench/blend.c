/* SPDX-License-Identifier: MIT */
/*
 * Blend operators ("blend" lines): each operator's cost against SRC_OVER's
 * on the same scene, and against cairo drawing the same scene with the
 * same operator, in one process at 1920x1080. Scenes: the compare part's
 * 100 polygons of 100 vertices spanning the screen (exact AA; a fifth of
 * them in the quick run) and one rectangle of whole pixels covering the
 * surface, in a semi-opaque colour over a background of varied
 * premultiplied pixels, copied back (untimed) before every frame. Each
 * repetition draws our frame, then cairo's. cost = ms / src_over_ms;
 * ratio = cairo_ms / ms; mean_diff is the mean absolute difference of the
 * two pictures over every channel (1/255), showing both drew the same.
 * Targets: cost <= 2 for the polygons (an operator's arithmetic is a part
 * of their time), and for the rectangle, where it is all of it, ms <=
 * 1.2 x cairo_ms (cairo's own SIMD code, the clear's margin over memset).
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "canvas.h"
#include "draw.h"
#include "peer.h"
#include "rng.h"
#include "timing.h"

#define WIDTH 1920
#define HEIGHT 1080
#define MAX_REPS 64
#define SEED 2
#define ARGB 0x80e05020u
#define POLYGONS 100

static const struct op {
	enum raster_blend blend;
	cairo_operator_t cairo;
	const char *name;
} ops[] = {
	{RASTER_BLEND_SRC_OVER, CAIRO_OPERATOR_OVER, "src_over"},
	{RASTER_BLEND_SRC, CAIRO_OPERATOR_SOURCE, "src"},
	{RASTER_BLEND_ADD, CAIRO_OPERATOR_ADD, "add"},
	{RASTER_BLEND_MULTIPLY, CAIRO_OPERATOR_MULTIPLY, "multiply"},
	{RASTER_BLEND_SCREEN, CAIRO_OPERATOR_SCREEN, "screen"},
	{RASTER_BLEND_DST_OUT, CAIRO_OPERATOR_DEST_OUT, "dst_out"},
};

#define NOPS (sizeof(ops) / sizeof(ops[0]))

struct rig {
	struct raster_surface ours, theirs;
	uint32_t *bg;
	struct raster_ctx *ctx;
	cairo_t *cr;
	unsigned reps;
	const struct scene *sc; /* NULL: the full-surface rectangle */
};

static void restore(const struct rig *r, struct raster_surface *s)
{
	memcpy(s->pixels, r->bg, sizeof(uint32_t) * WIDTH * HEIGHT);
}

static int draw_ours(struct rig *r, const struct op *op)
{
	struct raster_style st = raster_style_default();

	st.color = ARGB;
	st.blend = op->blend;
	if (!r->sc)
		return raster_fill_rect(r->ctx, &r->ours, 0, 0, WIDTH, HEIGHT, &st);
	return draw_scene(r->ctx, &r->ours, r->sc, &st);
}

static void draw_theirs(struct rig *r, const struct op *op)
{
	if (!r->sc)
		peer_fill_rect(r->cr, 0, 0, WIDTH, HEIGHT, ARGB, op->cairo);
	else
		peer_draw_scene(r->cr, r->sc, ARGB, true, op->cairo);
}

/* Median ms of ours and cairo's, one untimed frame each first. */
static int measure(struct rig *r, const struct op *op, double *ours_ms, double *theirs_ms)
{
	double ours[MAX_REPS], theirs[MAX_REPS], t0;
	int err = 0;

	for (unsigned i = 0; i <= r->reps && !err; i++) {
		unsigned k = i ? i - 1 : 0; /* i == 0 is the warm-up */

		restore(r, &r->ours);
		t0 = timing_now_ms();
		err = draw_ours(r, op);
		ours[k] = timing_now_ms() - t0;
		restore(r, &r->theirs);
		t0 = timing_now_ms();
		draw_theirs(r, op);
		theirs[k] = timing_now_ms() - t0;
	}
	*ours_ms = timing_median(ours, r->reps);
	*theirs_ms = timing_median(theirs, r->reps);
	return err;
}

static double mean_diff(const struct raster_surface *a, const struct raster_surface *b)
{
	double sum = 0;

	for (size_t i = 0; i < (size_t)WIDTH * HEIGHT; i++)
		for (int k = 0; k < 32; k += 8)
			sum += abs((int)(a->pixels[i] >> k & 255) - (int)(b->pixels[i] >> k & 255));
	return sum / (4.0 * WIDTH * HEIGHT);
}

static int run_scene(struct rig *r)
{
	const char *name = r->sc ? "polygons" : "rect";
	double src_over_ms = 0;

	for (size_t o = 0; o < NOPS; o++) {
		double ms, cairo_ms;
		int err = measure(r, &ops[o], &ms, &cairo_ms);

		if (err)
			return err;
		src_over_ms = o ? src_over_ms : ms;

		double cost = ms / src_over_ms, ratio = cairo_ms / ms;
		bool pass = r->sc ? cost <= 2.0 : ms <= 1.2 * cairo_ms;

		printf("blend scene=%s mode=exact op=%s alpha=%.2f ms=%.3f src_over_ms=%.3f "
		       "cost=%.2f cairo_ms=%.3f ratio=%.2f mean_diff=%.3f target=%s pass=%s\n",
		       name, ops[o].name, (ARGB >> 24) / 255.0, ms, src_over_ms, cost, cairo_ms,
		       ratio, mean_diff(&r->ours, &r->theirs),
		       r->sc ? "cost<=2.0" : "ms<=1.2*cairo_ms", pass ? "yes" : "no");
	}
	return 0;
}

/* Random premultiplied pixels, a quarter of them opaque and an eighth transparent. */
static void fill_background(uint32_t *bg)
{
	struct rng g = {SEED};

	for (size_t i = 0; i < (size_t)WIDTH * HEIGHT; i++) {
		uint64_t v = rng_next(&g);
		uint32_t k = v & 7, a = k < 2 ? 255 : k == 2 ? 0 : (uint32_t)(v >> 8 & 255);
		uint32_t p = a << 24;

		for (int c = 0; c < 3; c++)
			p |= (uint32_t)((v >> (16 + 8 * c) & 255) * a / 255) << 8 * c;
		bg[i] = p;
	}
}

static int rig_init(struct rig *r, const struct bench_opts *o)
{
	*r = (struct rig){.reps = o->reps < 5 ? 5 : o->reps > MAX_REPS ? MAX_REPS : o->reps};
	if (canvas_init(&r->ours, WIDTH, HEIGHT) || canvas_init(&r->theirs, WIDTH, HEIGHT))
		return -ENOMEM;
	r->bg = malloc(sizeof(uint32_t) * WIDTH * HEIGHT);
	r->ctx = raster_ctx_create();
	r->cr = peer_create(&r->theirs);
	if (!r->bg || !r->ctx || !r->cr)
		return -ENOMEM;
	fill_background(r->bg);
	return 0;
}

static void rig_finish(struct rig *r)
{
	peer_destroy(r->cr);
	raster_ctx_destroy(r->ctx);
	free(r->bg);
	canvas_finish(&r->theirs);
	canvas_finish(&r->ours);
}

int bench_blend(const struct bench_opts *o)
{
	struct rig r;
	struct scene *sc = NULL;
	int err = rig_init(&r, o);

	if (!err) {
		sc = scene_create(SCENE_POLYGONS, o->quick ? POLYGONS / 5 : POLYGONS, WIDTH, HEIGHT,
				  SEED);
		err = sc ? 0 : -ENOMEM;
	}
	if (!err) {
		printf("# blend: %ux%u, cairo %s, ms = median CPU ms per frame of %u repetitions, "
		       "cost = ms / src_over_ms, ratio = cairo_ms / ms\n",
		       WIDTH, HEIGHT, cairo_version_string(), r.reps);
		r.sc = sc;
		err = run_scene(&r);
	}
	if (!err) {
		r.sc = NULL;
		err = run_scene(&r);
	}
	scene_destroy(sc);
	rig_finish(&r);
	return err;
}
