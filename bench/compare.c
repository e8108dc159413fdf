/* SPDX-License-Identifier: MIT */
/*
 * Our rasterizer against cairo's image backend, one process, 1920x1080.
 * Each repetition draws our frame and then cairo's, so both see the same
 * load on a shared machine; the medians are compared. mean_diff (mean
 * absolute difference of the two pictures' alpha, 1/255 units) shows both
 * drew the same thing. The quick run draws a fifth of each workload's shapes.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "canvas.h"
#include "draw.h"
#include "peer.h"
#include "timing.h"

#define WIDTH 1920
#define HEIGHT 1080
#define MAX_REPS 64
#define SEED 2
#define CLEAR_ARGB 0xff336699u

struct rig {
	struct raster_surface ours, theirs;
	struct raster_ctx *ctx;
	cairo_t *cr;
	unsigned reps;
	bool quick; /* a fifth of the shapes */
};

struct medians {
	double ours, theirs;
};

static double time_ours(struct rig *r, const struct scene *sc, const struct raster_style *st)
{
	double t0;

	canvas_zero(&r->ours);
	t0 = timing_now_ms();
	draw_scene(r->ctx, &r->ours, sc, st);
	return timing_now_ms() - t0;
}

static double time_theirs(struct rig *r, const struct scene *sc, uint32_t argb, bool aa)
{
	double t0;

	canvas_zero(&r->theirs);
	t0 = timing_now_ms();
	peer_draw_scene(r->cr, sc, argb, aa, CAIRO_OPERATOR_OVER);
	return timing_now_ms() - t0;
}

/* One untimed frame each first: it grows scratch memory and checks the input. */
static int measure_scene(struct rig *r, const struct scene *sc, const struct raster_style *st,
			 struct medians *m)
{
	double ours[MAX_REPS], theirs[MAX_REPS];
	bool aa = st->aa != RASTER_AA_NONE;
	int err;

	canvas_zero(&r->ours);
	err = draw_scene(r->ctx, &r->ours, sc, st);
	if (err)
		return err;
	time_theirs(r, sc, st->color, aa);
	for (unsigned i = 0; i < r->reps; i++) {
		ours[i] = time_ours(r, sc, st);
		theirs[i] = time_theirs(r, sc, st->color, aa);
	}
	m->ours = timing_median(ours, r->reps);
	m->theirs = timing_median(theirs, r->reps);
	return 0;
}

static double mean_diff(const struct raster_surface *a, const struct raster_surface *b)
{
	double sum = 0;

	for (int32_t y = 0; y < a->height; y++) {
		const uint32_t *pa = a->pixels + (size_t)y * a->stride;
		const uint32_t *pb = b->pixels + (size_t)y * b->stride;

		for (int32_t x = 0; x < a->width; x++)
			sum += abs((int)(pa[x] >> 24) - (int)(pb[x] >> 24));
	}
	return sum / ((double)a->width * a->height);
}

static void print_scene(const struct rig *r, const struct scene *sc, const struct raster_style *st,
			const struct medians *m)
{
	double ratio = m->theirs / m->ours;
	bool opaque = st->color >> 24 == 0xff;
	/* issue 15: exact AA 7x cairo translucent, 5.5x opaque */
	double target = st->aa == RASTER_AA_NONE ? 2.5 : opaque ? 5.5 : 7.0;

	printf("bench scene=%s mode=%s alpha=%.2f shapes=%u ms=%.3f cairo_ms=%.3f ratio=%.2f "
	       "mean_diff=%.3f target=ratio>=%.1f pass=%s\n",
	       scene_name(sc->id), st->aa == RASTER_AA_NONE ? "none" : "exact",
	       (st->color >> 24) / 255.0, sc->nshapes, m->ours, m->theirs, ratio,
	       mean_diff(&r->ours, &r->theirs), target, ratio >= target ? "yes" : "no");
}

static int compare_scene(struct rig *r, const struct scene_workload *w,
			 const struct raster_style *st)
{
	uint32_t count = r->quick ? w->count / 5 : w->count;
	struct scene *sc = scene_create(w->id, count, WIDTH, HEIGHT, SEED);
	struct medians m;
	int err;

	if (!sc)
		return -ENOMEM;
	err = measure_scene(r, sc, st, &m);
	if (err)
		fprintf(stderr, "bench: scene %s: %s\n", scene_name(w->id), strerror(-err));
	else
		print_scene(r, sc, st, &m);
	scene_destroy(sc);
	return err;
}

/* raster_clear against memset of the same memory and cairo's SOURCE paint. */
static void compare_clear(struct rig *r)
{
	double ours[MAX_REPS], mem[MAX_REPS], theirs[MAX_REPS], t0;
	size_t bytes = (size_t)r->ours.stride * r->ours.height * sizeof(uint32_t);
	struct medians m;
	double memset_ms;

	for (unsigned i = 0; i <= r->reps; i++) {
		unsigned k = i ? i - 1 : 0; /* i == 0 is the untimed warm-up */

		t0 = timing_now_ms();
		raster_clear(&r->ours, NULL, CLEAR_ARGB);
		ours[k] = timing_now_ms() - t0;
		t0 = timing_now_ms();
		memset(r->ours.pixels, 0x5a, bytes);
		mem[k] = timing_now_ms() - t0;
		t0 = timing_now_ms();
		peer_clear(r->cr, CLEAR_ARGB);
		theirs[k] = timing_now_ms() - t0;
	}
	m.ours = timing_median(ours, r->reps);
	m.theirs = timing_median(theirs, r->reps);
	memset_ms = timing_median(mem, r->reps);
	printf("bench scene=clear mode=src ms=%.3f memset_ms=%.3f cairo_ms=%.3f ratio=%.2f "
	       "memset_ratio=%.2f target=ms<=1.2*memset_ms pass=%s\n",
	       m.ours, memset_ms, m.theirs, m.theirs / m.ours, m.ours / memset_ms,
	       m.ours <= 1.2 * memset_ms ? "yes" : "no");
}

/* Both AA settings of every workload in one colour. */
static int compare_colour(struct rig *r, uint32_t argb)
{
	static const enum raster_aa modes[] = {RASTER_AA_EXACT, RASTER_AA_NONE};
	struct raster_style st = raster_style_default();
	int err = 0;

	st.color = argb;
	for (size_t m = 0; m < sizeof(modes) / sizeof(modes[0]); m++) {
		st.aa = modes[m];
		for (size_t w = 0; w < SCENE_COMPARE_COUNT; w++) {
			int e = compare_scene(r, &scene_compare[w], &st);

			err = e ? e : err;
		}
	}
	return err;
}

static int rig_init(struct rig *r, const struct bench_opts *o)
{
	*r = (struct rig){.reps = o->reps < 5	       ? 5
				  : o->reps > MAX_REPS ? MAX_REPS
						       : o->reps,
			  .quick = o->quick};
	if (canvas_init(&r->ours, WIDTH, HEIGHT) || canvas_init(&r->theirs, WIDTH, HEIGHT))
		return -ENOMEM;
	r->ctx = raster_ctx_create();
	r->cr = peer_create(&r->theirs);
	return r->ctx && r->cr ? 0 : -ENOMEM;
}

static void rig_finish(struct rig *r)
{
	peer_destroy(r->cr);
	raster_ctx_destroy(r->ctx);
	canvas_finish(&r->theirs);
	canvas_finish(&r->ours);
}

int bench_compare(const struct bench_opts *o)
{
	struct rig r;
	int err = rig_init(&r, o);

	if (!err) {
		printf("# bench: %ux%u, cairo %s, ms = median CPU ms per frame of %u repetitions, "
		       "ratio = cairo_ms / ms\n",
		       WIDTH, HEIGHT, cairo_version_string(), r.reps);
		compare_clear(&r);
		err = compare_colour(&r, 0x80e05020u);
	}
	if (!err && !o->quick)
		err = compare_colour(&r, 0xffe05020u);
	rig_finish(&r);
	return err;
}
