/* SPDX-License-Identifier: MIT */
/*
 * Worker threads (daemon/workers.h) on the compare part's scenes at
 * 1920x1080, alpha 0.5: each frame drawn whole by one thread (ms_1), in
 * two stripes of rows one after the other by one thread as the daemon
 * does with --threads 1 (ms_1s), and in the same two stripes by two
 * threads (ms_2), each stripe with its own rasterizer context. The
 * stripes are cut at the middle row (the daemon cuts where its cost model
 * halves the rows' cost; these scenes spread evenly). speedup =
 * ms_1 / ms_2; cost_1 = ms_1s / ms_1, what the stripes cost one thread;
 * same=yes when both striped frames are byte-identical. Then a full
 * frame composed (raster_compose_row) in one piece and in two halves.
 * Times are wall-clock (CLOCK_MONOTONIC): the point is the second core;
 * on a shared machine another process's load shows in them, so every
 * figure is a median. Targets: speedup >= 1.5 for the scenes and the
 * composition; cost_1 <= 1.1.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench.h"
#include "canvas.h"
#include "draw.h"
#include "timing.h"
#include "workers.h"

#define WIDTH 1920
#define HEIGHT 1080
#define MAX_REPS 64
#define MAX_WAYS 3
#define SEED 2

struct stripes_job {
	struct raster_ctx *ctx[2];
	struct raster_surface s;
	const struct scene *sc;
	const struct raster_style *st;
	const uint32_t *src; /* compose: the layer */
};

static double wall_ms(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

/* The surface's rows of stripe i of two, cut at the middle. */
static struct raster_surface stripe(const struct raster_surface *s, unsigned i)
{
	struct raster_surface r = *s;

	r.clip = (struct raster_rect){0, i ? HEIGHT / 2 : 0, WIDTH, i ? HEIGHT : HEIGHT / 2};
	return r;
}

static void draw_stripe(void *arg, unsigned i)
{
	struct stripes_job *j = arg;
	struct raster_surface s = stripe(&j->s, i);

	draw_scene(j->ctx[i], &s, j->sc, j->st);
}

static void compose_half(void *arg, unsigned i)
{
	struct stripes_job *j = arg;

	for (int32_t y = i ? HEIGHT / 2 : 0; y < (i ? HEIGHT : HEIGHT / 2); y++)
		raster_compose_row(j->s.pixels + (size_t)y * j->s.stride, j->src + (size_t)y * WIDTH,
				   WIDTH);
}

/* One way of drawing a job: its parts, the pool that runs them (NULL: the caller), its canvas. */
struct timed {
	struct workers *pool;
	void (*job)(void *, unsigned);
	unsigned n;
	struct raster_surface s;
	double ms; /* the median */
};

/*
 * The median wall ms of reps runs of each way, the canvas zeroed first,
 * the ways taking turns in every repetition: a change of the cores' speed
 * during the measurement (seen on this shared machine) then moves all of
 * them alike, not one block of runs. nways <= MAX_WAYS.
 */
static void time_runs(struct stripes_job *j, struct timed *w, size_t nways, unsigned reps)
{
	double t[MAX_WAYS][MAX_REPS], t0;

	for (unsigned i = 0; i <= reps; i++) {
		for (size_t k = 0; k < nways; k++) {
			j->s = w[k].s;
			canvas_zero(&j->s);
			t0 = wall_ms();
			workers_run(w[k].pool, w[k].job, j, w[k].n);
			t[k][i ? i - 1 : 0] = wall_ms() - t0; /* i == 0 is the untimed warm-up */
		}
	}
	for (size_t k = 0; k < nways; k++)
		w[k].ms = timing_median(t[k], reps);
}

static void whole(void *arg, unsigned i)
{
	struct stripes_job *j = arg;

	(void)i;
	draw_scene(j->ctx[0], &j->s, j->sc, j->st);
}

static int scene_line(struct workers *pool, struct stripes_job *j, struct raster_surface *two,
		      const struct scene_workload *w, unsigned reps, bool quick)
{
	struct scene *sc = scene_create(w->id, quick ? w->count / 5 : w->count, WIDTH, HEIGHT, SEED);
	struct raster_surface one = j->s;
	struct timed ways[] = {
		{NULL, whole, 1, one, 0},
		{NULL, draw_stripe, 2, one, 0},
		{pool, draw_stripe, 2, *two, 0},
	};
	double ms1, ms1s, ms2, speedup;
	bool same;

	if (!sc)
		return -ENOMEM;
	j->sc = sc;
	time_runs(j, ways, 3, reps);
	j->s = one;
	ms1 = ways[0].ms;
	ms1s = ways[1].ms;
	ms2 = ways[2].ms;
	same = !memcmp(one.pixels, two->pixels, (size_t)WIDTH * HEIGHT * 4);
	speedup = ms1 / ms2;
	printf("threads scene=%s mode=%s alpha=0.50 shapes=%u ms_1=%.3f ms_1s=%.3f ms_2=%.3f "
	       "speedup=%.2f cost_1=%.2f same=%s target=speedup>=1.5,cost_1<=1.1,same pass=%s\n",
	       scene_name(sc->id), j->st->aa == RASTER_AA_NONE ? "none" : "exact", sc->nshapes,
	       ms1, ms1s, ms2, speedup, ms1s / ms1, same ? "yes" : "no",
	       speedup >= 1.5 && ms1s <= 1.1 * ms1 && same ? "yes" : "no");
	scene_destroy(sc);
	return 0;
}

static void compose_line(struct workers *pool, struct stripes_job *j, unsigned reps)
{
	uint32_t *src = malloc((size_t)WIDTH * HEIGHT * 4);
	struct timed ways[] = {
		{NULL, compose_half, 2, j->s, 0},
		{pool, compose_half, 2, j->s, 0},
	};
	double ms1, ms2;

	if (!src)
		return;
	for (size_t i = 0; i < (size_t)WIDTH * HEIGHT; i++)
		src[i] = (uint32_t)(i * 2654435761u) & 0x7f7f7f7fu; /* translucent, premultiplied */
	j->src = src;
	time_runs(j, ways, 2, reps);
	ms1 = ways[0].ms;
	ms2 = ways[1].ms;
	printf("threads scene=compose size=%dx%d ms_1=%.3f ms_2=%.3f speedup=%.2f "
	       "target=speedup>=1.5 pass=%s\n",
	       WIDTH, HEIGHT, ms1, ms2, ms1 / ms2, ms1 / ms2 >= 1.5 ? "yes" : "no");
	free(src);
}

int bench_threads(const struct bench_opts *o)
{
	static const enum raster_aa modes[] = {RASTER_AA_EXACT, RASTER_AA_NONE};
	unsigned reps = o->reps < 5 ? 5 : o->reps > MAX_REPS ? MAX_REPS : o->reps;
	struct workers *pool = workers_create(2);
	struct raster_style st = raster_style_default();
	struct stripes_job j = {.st = &st};
	struct raster_surface two = {0};
	int err = 0;

	j.ctx[0] = raster_ctx_create();
	j.ctx[1] = raster_ctx_create();
	if (!pool || !j.ctx[0] || !j.ctx[1] || canvas_init(&j.s, WIDTH, HEIGHT) ||
	    canvas_init(&two, WIDTH, HEIGHT)) {
		err = -ENOMEM;
		goto out;
	}
	st.color = 0x80336699u;
	for (size_t m = 0; m < 2 && !err; m++) {
		st.aa = modes[m];
		for (size_t w = 0; w < SCENE_COMPARE_COUNT && !err; w++)
			err = scene_line(pool, &j, &two, &scene_compare[w], reps, o->quick);
	}
	if (!err)
		compose_line(pool, &j, reps);
out:
	canvas_finish(&two);
	canvas_finish(&j.s);
	raster_ctx_destroy(j.ctx[0]);
	raster_ctx_destroy(j.ctx[1]);
	workers_destroy(pool);
	return err;
}
