/* SPDX-License-Identifier: MIT */
/*
 * A draw cut in stripes (daemon/stripes.h), on one thread and on two: a
 * draw whose second stripe is refused its half of the room while the
 * first is drawn is drawn again with all of it, and its pixels are those
 * of the same cut draw given room to spare; a draw that does not draw
 * whole (POLYGONS, SEGMENTS) is not drawn again; a room too small for
 * either stripe draws nothing; a draw through a target (its stencil and
 * masks are not cut) is one call, the draw made directly.
 */
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "stripes.h"

#define W 256
#define H 256
#define CUT 64
#define BIG 4000 /* points of the random contour below the cut */

static struct raster_point pts[3 + BIG];
static uint32_t counts[2] = {3, BIG};

/* A small triangle above the cut, a random contour of BIG points below it. */
static void make_polygon(void)
{
	srand(3);
	pts[0] = (struct raster_point){10.5, 5.25};
	pts[1] = (struct raster_point){60.25, 20.5};
	pts[2] = (struct raster_point){20.75, 50.5};
	for (int i = 0; i < BIG; i++)
		pts[3 + i] =
			(struct raster_point){W * (double)rand() / RAND_MAX,
					      CUT + 2 + (H - CUT - 4) * (double)rand() / RAND_MAX};
}

/* The draw's calls, per stripe, and their failures. */
struct tally {
	const struct raster_style *st;
	unsigned calls[BAND_STRIPES], failed[BAND_STRIPES];
};

static int fill(void *arg, unsigned i, struct raster_ctx *ctx, struct raster_surface *s)
{
	struct tally *t = arg;
	int err = raster_fill_polygon(ctx, s, pts, counts, 2, t->st);

	t->calls[i]++;
	t->failed[i] += err < 0;
	return err;
}

static uint32_t px[W * H], ref[W * H];

/* The cut draw into px over a grey background, its scratch within left: its error. */
static int draw(struct stripes *sp, size_t left, bool whole, struct tally *t)
{
	struct raster_surface s = {px, W, H, W, {0, 0, W, H}, NULL};

	for (int i = 0; i < W * H; i++)
		px[i] = 0xff808080u;
	for (unsigned i = 1; i < BAND_STRIPES; i++)
		raster_ctx_trim(sp->ctx[i], 0);
	raster_ctx_trim(sp->ctx[0], 0);
	return stripes_draw(sp, &s, CUT, left, whole, fill, t);
}

static bool untouched(void)
{
	for (int i = 0; i < W * H; i++) {
		if (px[i] != 0xff808080u)
			return false;
	}
	return true;
}

static void refused_stripe_is_drawn_again(unsigned threads)
{
	struct raster_style st = raster_style_default();
	struct workers *pool = threads > 1 ? workers_create(threads) : NULL;
	struct raster_ctx *ctx0 = raster_ctx_create();
	struct stripes sp;
	struct tally t = {&st, {0}, {0}};
	size_t need, upper, room;

	CHECK(ctx0 && (threads == 1 || pool), "%u threads: set up", threads);
	if (!ctx0 || stripes_init(&sp, pool, ctx0) < 0) {
		CHECK(0, "stripes_init");
		raster_ctx_destroy(ctx0);
		workers_destroy(pool);
		return;
	}
	st.color = 0xc040a0ffu;
	st.aa = RASTER_AA_EXACT;
	/* with room to spare: the reference, and the scratch its lower stripe needs */
	CHECK(draw(&sp, SIZE_MAX, true, &t) == 0, "%u threads: the draw with room to spare",
	      threads);
	memcpy(ref, px, sizeof(ref));
	need = raster_ctx_bytes(sp.ctx[1]);
	upper = raster_ctx_bytes(sp.ctx[0]);
	room = need + upper + upper / 4;
	CHECK(upper * 2 < need, "%u threads: the upper stripe needs %zu bytes, the lower %zu",
	      threads, upper, need);

	/* room for both stripes but not in halves: the lower refused, drawn again with the rest */
	t = (struct tally){&st, {0}, {0}};
	CHECK(draw(&sp, room, true, &t) == 0, "%u threads: drawn with room for it", threads);
	CHECK(t.failed[1] == 1 && t.calls[1] == 2 && t.failed[0] == 0 && t.calls[0] == 1,
	      "%u threads: stripe calls %u %u, failed %u %u", threads, t.calls[0], t.calls[1],
	      t.failed[0], t.failed[1]);
	CHECK(!memcmp(px, ref, sizeof(ref)),
	      "%u threads: the stripe drawn again differs from the draw with room", threads);
	CHECK(raster_ctx_bytes(sp.ctx[0]) + raster_ctx_bytes(sp.ctx[1]) <= room,
	      "%u threads: the contexts hold %zu bytes over the room %zu", threads,
	      raster_ctx_bytes(sp.ctx[0]) + raster_ctx_bytes(sp.ctx[1]), room);

	/* a draw that keeps what it drew before failing is not drawn again */
	t = (struct tally){&st, {0}, {0}};
	CHECK(draw(&sp, room, false, &t) == -E2BIG && t.calls[1] == 1,
	      "%u threads: a partial draw drawn again (%u calls)", threads, t.calls[1]);

	/* no room for either stripe: refused, nothing drawn */
	t = (struct tally){&st, {0}, {0}};
	CHECK(draw(&sp, 64, true, &t) == -E2BIG && untouched(),
	      "%u threads: a draw without room drew some of its rows (calls %u %u, failed %u %u)",
	      threads, t.calls[0], t.calls[1], t.failed[0], t.failed[1]);

	stripes_finish(&sp);
	raster_ctx_destroy(ctx0);
	workers_destroy(pool);
}

static void one_thread(void)
{
	refused_stripe_is_drawn_again(1);
}

static void two_threads(void)
{
	refused_stripe_is_drawn_again(2);
}

/*
 * A draw through a clip mask, cut or not, is one call as stripe 0 with
 * the server's context: its pixels those of the same draw made directly.
 */
static void target_draw_is_not_cut(void)
{
	static uint8_t m[W * H];
	struct raster_mask mask = {m, W, H, W};
	struct raster_target tg = {.clip_mask = &mask};
	struct raster_style st = raster_style_default();
	struct raster_ctx *ctx0 = raster_ctx_create();
	struct raster_surface s = {px, W, H, W, {0, 0, W, H}, &tg};
	struct stripes sp;
	struct tally t = {&st, {0}, {0}};

	if (!ctx0 || stripes_init(&sp, NULL, ctx0) < 0) {
		CHECK(0, "stripes_init");
		raster_ctx_destroy(ctx0);
		return;
	}
	for (int i = 0; i < W * H; i++)
		m[i] = (uint8_t)(i * 7 % 256);
	st.color = 0xc040a0ffu;
	for (int i = 0; i < W * H; i++)
		ref[i] = px[i] = 0xff808080u;
	s.pixels = ref;
	CHECK(raster_fill_polygon(ctx0, &s, pts, counts, 2, &st) == 0, "the direct draw");
	s.pixels = px;
	CHECK(stripes_draw(&sp, &s, CUT, SIZE_MAX, true, fill, &t) == 0, "the draw");
	CHECK(t.calls[0] == 1 && t.calls[1] == 0, "stripe calls %u %u", t.calls[0], t.calls[1]);
	CHECK(!memcmp(px, ref, sizeof(ref)), "the draw differs from the direct one");
	stripes_finish(&sp);
	raster_ctx_destroy(ctx0);
}

int main(void)
{
	make_polygon();
	RUN(one_thread);
	RUN(two_threads);
	RUN(target_draw_is_not_cut);
	return check_done();
}
