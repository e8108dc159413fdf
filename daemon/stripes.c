/* SPDX-License-Identifier: MIT */
/* A draw cut in stripes of rows, each with its own rasterizer context, on the worker pool. */
#include <errno.h>
#include <pthread.h>

#include "clock.h"
#include "stripes.h"

_Static_assert(BAND_STRIPES == 2, "a draw is cut at one row (band.h)");

/* One cut draw: what each stripe is given and what it answers. */
struct stripe_run {
	struct stripes *st;
	stripe_draw_fn *draw;
	void *arg;
	pthread_t caller;
	struct raster_surface s[BAND_STRIPES];
	int err[BAND_STRIPES];
	uint64_t others_ns[BAND_STRIPES];
};

static void stripe_job(void *data, unsigned i)
{
	struct stripe_run *run = data;
	bool other = !pthread_equal(pthread_self(), run->caller);
	uint64_t t0 = other ? clock_cpu_ns() : 0;

	run->err[i] = run->draw(run->arg, i, run->st->ctx[i], &run->s[i]);
	run->others_ns[i] = other ? clock_cpu_ns() - t0 : 0;
}

int stripes_init(struct stripes *st, struct workers *pool, struct raster_ctx *ctx0)
{
	*st = (struct stripes){.pool = pool, .ctx = {ctx0}};
	for (unsigned i = 1; i < BAND_STRIPES; i++) {
		st->ctx[i] = raster_ctx_create();
		if (!st->ctx[i])
			return -ENOMEM;
	}
	return 0;
}

void stripes_finish(struct stripes *st)
{
	for (unsigned i = 1; i < BAND_STRIPES; i++) {
		raster_ctx_destroy(st->ctx[i]);
		st->ctx[i] = NULL;
	}
}

size_t stripes_bytes(const struct stripes *st)
{
	size_t n = 0;

	for (unsigned i = 1; i < BAND_STRIPES; i++)
		n += raster_ctx_bytes(st->ctx[i]);
	return n;
}

void stripes_trim(struct stripes *st, size_t keep)
{
	for (unsigned i = 1; i < BAND_STRIPES; i++)
		raster_ctx_trim(st->ctx[i], keep);
}

/* Share the room left beyond what the contexts hold equally among them. */
static void share_room(struct stripes *st, size_t left)
{
	size_t held, room;

	if (raster_ctx_bytes(st->ctx[0]) + stripes_bytes(st) > left)
		stripes_trim(st, 0);
	held = raster_ctx_bytes(st->ctx[0]) + stripes_bytes(st);
	room = held < left ? (left - held) / BAND_STRIPES : 0;
	for (unsigned i = 0; i < BAND_STRIPES; i++)
		raster_ctx_set_limit(st->ctx[i], raster_ctx_bytes(st->ctx[i]) + room);
}

/*
 * Stripe i, refused its share of the room, drawn again alone on this
 * thread with all of left that the other contexts do not hold, the other
 * stripes' contexts emptied first (ctx[0] keeps the request's geometry).
 */
static void redraw(struct stripe_run *run, unsigned i, size_t left)
{
	struct stripes *st = run->st;
	size_t others = 0;

	for (unsigned k = 1; k < BAND_STRIPES; k++) {
		if (k != i)
			raster_ctx_trim(st->ctx[k], 0);
	}
	for (unsigned k = 0; k < BAND_STRIPES; k++) {
		if (k != i)
			others += raster_ctx_bytes(st->ctx[k]);
	}
	raster_ctx_set_limit(st->ctx[i], others < left ? left - others : 0);
	run->err[i] = run->draw(run->arg, i, st->ctx[i], &run->s[i]);
}

int stripes_draw_cut(struct stripes *st, struct raster_surface *s, struct raster_rect clip,
		     int32_t cut, size_t left, bool whole, stripe_draw_fn *draw, void *arg)
{
	bool drawn = false;
	struct stripe_run run = {st, draw, arg, pthread_self(), {*s, *s}, {0}, {0}};

	run.s[0].clip = clip;
	run.s[0].clip.y1 = cut;
	run.s[1].clip = clip;
	run.s[1].clip.y0 = cut;
	share_room(st, left);
	workers_run(st->pool, stripe_job, &run, BAND_STRIPES);
	for (unsigned i = 0; i < BAND_STRIPES; i++) {
		st->others_ns += run.others_ns[i];
		drawn = drawn || !run.err[i];
	}
	/* a stripe drawn beside one out of room: that one drawn again with all of it */
	for (unsigned i = 0; whole && drawn && i < BAND_STRIPES; i++) {
		if (run.err[i] == -E2BIG)
			redraw(&run, i, left);
	}
	raster_ctx_set_limit(st->ctx[0], left);
	for (unsigned i = 0; i < BAND_STRIPES; i++) {
		if (run.err[i])
			return run.err[i];
	}
	return 0;
}

uint64_t stripes_take_others_ns(struct stripes *st)
{
	uint64_t ns = st->others_ns;

	st->others_ns = 0;
	return ns;
}
