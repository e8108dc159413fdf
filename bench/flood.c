/* SPDX-License-Identifier: MIT */
/*
 * Flood fills at 1920x1080, each against wmemset of as many pixels as it
 * filled (the floor of any fill: every pixel written once) and against a
 * naive per-pixel search (a queue of pixels and a byte map of those seen,
 * cleared in the timing, painting as it goes), in turn in every
 * repetition, the surface copied back untimed before each fill:
 *
 *  open          one colour over the whole frame, 4-connected
 *  maze          a perfect maze of 1-px corridors and walls, 4-connected:
 *                about half the frame, short runs turning everywhere
 *  checkerboard  1-px cells, 8-connected: half the frame, every pixel a
 *                run of its own, the worst case for runs
 *  bars          full rows every fourth row joined by 1-px teeth at every
 *                other column, 4-connected: each tooth on a bar wider than
 *                itself, which a fill that walks runs to find them again
 *                would walk once per tooth (quadratic)
 *
 * ms_per_mpx is the fill's median per million pixels filled; ratio_memset =
 * ms / memset_ms, target <= 3 on the open fill and the maze (the
 * checkerboard's and the bars' runs of one pixel cannot be stored at
 * memset's speed and are reported without one); ratio_bfs = bfs_ms / ms.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

#include "bench.h"
#include "canvas.h"
#include "rng.h"
#include "timing.h"

#define WIDTH 1920
#define HEIGHT 1080
#define MAX_REPS 64
#define WALL 0xff000000u
#define FLOOR 0xffc0c0c0u
#define PAINT 0xff2060a0u

enum scene_kind { OPEN, MAZE, CHECKER, BARS, NKINDS };
static const char *const kind_names[] = {"open", "maze", "checkerboard", "bars"};

/* A perfect maze by depth-first search: cells at odd pixels, carved walls between them. */
static int make_maze(uint32_t *px)
{
	int32_t cw = (WIDTH - 1) / 2, ch = (HEIGHT - 1) / 2;
	uint32_t *stack = malloc(sizeof(uint32_t) * (size_t)cw * (size_t)ch);
	struct rng r = {7};
	size_t n = 0;

	if (!stack)
		return -ENOMEM;
	for (size_t i = 0; i < (size_t)WIDTH * HEIGHT; i++)
		px[i] = WALL;
	px[WIDTH + 1] = FLOOR;
	stack[n++] = 0;
	while (n) {
		int32_t c = (int32_t)stack[n - 1], cx = c % cw, cy = c / cw, k = 0;
		int32_t next[4];

		static const int32_t d[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
		for (int j = 0; j < 4; j++) {
			int32_t nx = cx + d[j][0], ny = cy + d[j][1];

			if (nx >= 0 && nx < cw && ny >= 0 && ny < ch &&
			    px[(size_t)(2 * ny + 1) * WIDTH + 2 * nx + 1] == WALL)
				next[k++] = j;
		}
		if (!k) {
			n--;
			continue;
		}
		int j = next[rng_next(&r) % (uint64_t)k];
		int32_t nx = cx + d[j][0], ny = cy + d[j][1];

		px[(size_t)(2 * cy + 1 + d[j][1]) * WIDTH + 2 * cx + 1 + d[j][0]] = FLOOR;
		px[(size_t)(2 * ny + 1) * WIDTH + 2 * nx + 1] = FLOOR;
		stack[n++] = (uint32_t)(ny * cw + nx);
	}
	free(stack);
	return 0;
}

static int make_scene(enum scene_kind kind, uint32_t *px)
{
	if (kind == MAZE)
		return make_maze(px);
	for (int32_t y = 0; y < HEIGHT; y++)
		for (int32_t x = 0; x < WIDTH; x++)
			px[(size_t)y * WIDTH + x] = kind == OPEN   ? FLOOR
						    : kind == BARS ? (y % 4 && x % 2 ? WALL : FLOOR)
						    : (x + y) % 2 == 0 ? FLOOR
								       : WALL;
	return 0;
}

/* The naive fill: every pixel queued once, a byte per pixel marks it seen; 0 or 8 connected. */
static uint64_t bfs_fill(uint32_t *px, uint8_t *seen, uint32_t *queue, int32_t sx, int32_t sy,
			 bool eight)
{
	uint32_t key = px[(size_t)sy * WIDTH + sx];
	size_t head = 0, tail = 0;

	memset(seen, 0, (size_t)WIDTH * HEIGHT);
	queue[tail++] = (uint32_t)(sy * WIDTH + sx);
	seen[sy * WIDTH + sx] = 1;
	while (head < tail) {
		uint32_t i = queue[head++];
		int32_t x = (int32_t)(i % WIDTH), y = (int32_t)(i / WIDTH);

		px[i] = PAINT;
		for (int32_t dy = -1; dy <= 1; dy++) {
			for (int32_t dx = -1; dx <= 1; dx++) {
				int32_t nx = x + dx, ny = y + dy;
				size_t j = (size_t)ny * WIDTH + (size_t)nx;

				if ((!dx && !dy) || (!eight && dx && dy) || nx < 0 || nx >= WIDTH ||
				    ny < 0 || ny >= HEIGHT || seen[j] || px[j] != key)
					continue;
				seen[j] = 1;
				queue[tail++] = (uint32_t)j;
			}
		}
	}
	return tail;
}

struct flood_work {
	struct raster_ctx *ctx;
	struct raster_surface s;
	uint32_t *scene, *mem;
	uint8_t *seen;
	uint32_t *queue;
};

static int flood_scene(struct flood_work *w, enum scene_kind kind, const struct bench_opts *o)
{
	struct raster_style st = raster_style_default();
	int32_t seed = kind == BARS ? 0 : 1; /* a corridor's, a floor's pixel */
	struct raster_flood f = {seed, seed, RASTER_FLOOD_SEED, kind == CHECKER ? 8 : 4, 0, 0};
	double tf[MAX_REPS], tm[MAX_REPS], tb[MAX_REPS];
	unsigned reps = o->reps > MAX_REPS ? MAX_REPS : o->reps;
	size_t bytes = sizeof(uint32_t) * WIDTH * HEIGHT;
	uint64_t filled = 0, bfs_filled = 0;
	int err = make_scene(kind, w->scene);

	st.color = PAINT;
	for (unsigned i = 0; i < reps && !err; i++) {
		double t0;

		memcpy(w->s.pixels, w->scene, bytes);
		t0 = timing_now_ms();
		err = raster_flood_fill(w->ctx, &w->s, &f, &st, &filled);
		tf[i] = timing_now_ms() - t0;

		t0 = timing_now_ms();
		wmemset((wchar_t *)w->mem, (wchar_t)PAINT, (size_t)filled);
		tm[i] = timing_now_ms() - t0;

		memcpy(w->s.pixels, w->scene, bytes);
		t0 = timing_now_ms();
		bfs_filled = bfs_fill(w->s.pixels, w->seen, w->queue, seed, seed, kind == CHECKER);
		tb[i] = timing_now_ms() - t0;
	}
	if (err)
		return err;
	if (bfs_filled != filled)
		fprintf(stderr, "flood: %s: %llu pixels, the search %llu\n", kind_names[kind],
			(unsigned long long)filled, (unsigned long long)bfs_filled);

	double ms = timing_median(tf, reps), mem_ms = timing_median(tm, reps);
	double bfs_ms = timing_median(tb, reps), ratio = ms / mem_ms;

	printf("bench flood scene=%s filled=%llu ms=%.3f ms_per_mpx=%.3f memset_ms=%.3f "
	       "ratio_memset=%.2f bfs_ms=%.3f ratio_bfs=%.2f scratch_bytes=%zu reps=%u",
	       kind_names[kind], (unsigned long long)filled, ms, ms * 1e6 / (double)filled, mem_ms,
	       ratio, bfs_ms, bfs_ms / ms, raster_ctx_bytes(w->ctx), reps);
	if (kind == OPEN || kind == MAZE)
		printf(" target=ratio_memset<=3 pass=%s", ratio <= 3 ? "yes" : "no");
	printf("\n");
	return 0;
}

int bench_flood(const struct bench_opts *o)
{
	struct flood_work w = {raster_ctx_create(), {0}, NULL, NULL, NULL, NULL};
	size_t n = (size_t)WIDTH * HEIGHT;
	int err = canvas_init(&w.s, WIDTH, HEIGHT);

	w.scene = malloc(n * sizeof(uint32_t));
	w.mem = malloc(n * sizeof(uint32_t));
	w.seen = malloc(n);
	w.queue = malloc(n * sizeof(uint32_t));
	if (err || !w.ctx || !w.scene || !w.mem || !w.seen || !w.queue)
		err = -ENOMEM;
	printf("# flood: %dx%d, median CPU ms; ratio_memset = ms / wmemset of the pixels filled, "
	       "ratio_bfs = per-pixel search ms / ms\n",
	       WIDTH, HEIGHT);
	for (int k = 0; k < NKINDS && !err; k++)
		err = flood_scene(&w, (enum scene_kind)k, o);
	free(w.scene);
	free(w.mem);
	free(w.seen);
	free(w.queue);
	canvas_finish(&w.s);
	raster_ctx_destroy(w.ctx);
	return err;
}
