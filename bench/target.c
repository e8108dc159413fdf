/* SPDX-License-Identifier: MIT */
/*
 * Draws through a target ("target" lines): the compare part's scenes at
 * 1920x1080 drawn with a stencil test (EQUAL 0 on a stencil of 0s, so
 * every fragment passes, KEEP), and with that test and a clip mask of
 * 255s, against the same draws on the same surface without a target; each
 * repetition draws the plain frame, then the target's. The quick run
 * draws a fifth of each scene's shapes. cost = target_ms / plain_ms, the
 * price of the scratch passes (clear, capture, apply over each draw's
 * box), or for an aliased polygon or line, which takes no scratch, of its
 * fragments' tests; target cost <= 3.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "canvas.h"
#include "draw.h"
#include "timing.h"

#define WIDTH 1920
#define HEIGHT 1080
#define MAX_REPS 64
#define SEED 2
#define ARGB 0x80e05020u

struct rig {
	struct raster_surface s;
	struct raster_ctx *ctx;
	struct raster_stencil stencil;
	struct raster_mask mask;
	unsigned reps;
};

static double time_frame(struct rig *r, const struct scene *sc, const struct raster_style *st,
			 struct raster_target *t)
{
	double t0;

	canvas_zero(&r->s);
	r->s.target = t;
	t0 = timing_now_ms();
	draw_scene(r->ctx, &r->s, sc, st);
	t0 = timing_now_ms() - t0;
	r->s.target = NULL;
	return t0;
}

static void run_one(struct rig *r, const struct scene *sc, enum raster_aa aa, bool masked)
{
	static const struct raster_stencil_test equal = {
		RASTER_STENCIL_EQUAL, 0, 255, RASTER_STENCIL_KEEP, RASTER_STENCIL_KEEP, 255};
	struct raster_target t = {&r->stencil,	       &equal, masked ? &r->mask : NULL, NULL,
				  RASTER_MASK_REPLACE, false};
	struct raster_style st = raster_style_default();
	double plain[MAX_REPS], through[MAX_REPS];

	st.color = ARGB;
	st.aa = aa;
	time_frame(r, sc, &st, &t); /* scratch grown, untimed */
	for (unsigned k = 0; k < r->reps; k++) {
		plain[k] = time_frame(r, sc, &st, NULL);
		through[k] = time_frame(r, sc, &st, &t);
	}

	double p = timing_median(plain, r->reps), q = timing_median(through, r->reps);

	printf("target scene=%s shapes=%u aa=%s with=%s plain_ms=%.2f target_ms=%.2f cost=%.2f "
	       "target=<=3 pass=%s\n",
	       scene_name(sc->id), sc->nshapes, aa == RASTER_AA_NONE ? "none" : "exact",
	       masked ? "stencil+mask" : "stencil", p, q, q / p, q / p <= 3 ? "yes" : "no");
}

int bench_target(const struct bench_opts *o)
{
	size_t n = (size_t)WIDTH * HEIGHT;
	struct rig r = {
		.ctx = raster_ctx_create(),
		.stencil = {calloc(n, 1), WIDTH, HEIGHT, WIDTH},
		.mask = {malloc(n), WIDTH, HEIGHT, WIDTH},
		.reps = o->reps > MAX_REPS ? MAX_REPS
			: o->reps < 1	   ? 1
					   : o->reps,
	};
	int err = canvas_init(&r.s, WIDTH, HEIGHT);

	if (!r.ctx || !r.stencil.v || !r.mask.a)
		err = err ? err : -ENOMEM;
	if (!err)
		memset(r.mask.a, 255, n);
	printf("# target: on %dx%d, ms = median CPU ms of %u\n", WIDTH, HEIGHT, r.reps);
	for (size_t i = 0; i < SCENE_COMPARE_COUNT && !err; i++) {
		uint32_t count = o->quick ? scene_compare[i].count / 5 : scene_compare[i].count;
		struct scene *sc = scene_create(scene_compare[i].id, count, WIDTH, HEIGHT, SEED);

		if (!sc) {
			err = -ENOMEM;
			break;
		}
		run_one(&r, sc, RASTER_AA_EXACT, false);
		run_one(&r, sc, RASTER_AA_NONE, false);
		if (!o->quick)
			run_one(&r, sc, RASTER_AA_EXACT, true);
		scene_destroy(sc);
	}
	if (r.s.pixels)
		canvas_finish(&r.s);
	free(r.stencil.v);
	free(r.mask.a);
	raster_ctx_destroy(r.ctx);
	return err;
}
