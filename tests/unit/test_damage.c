/* SPDX-License-Identifier: MIT */
/*
 * Damage lists and buffer ages, by their properties on random input: the
 * list never overlaps itself, stays within DAMAGE_MAX_RECTS, and covers
 * every pixel added; a buffer is given at least every pixel presented since
 * it was last written, and the whole frame when never written.
 */
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "damage.h"

#define W 64
#define H 48

static struct raster_rect random_rect(unsigned *seed)
{
	int x = rand_r(seed) % W, y = rand_r(seed) % H;
	int w = rand_r(seed) % 20, h = rand_r(seed) % 20;

	return (struct raster_rect){x, y, x + w, y + h};
}

/* Paint r into a W x H coverage map (clipped), adding 1 per pixel. */
static void paint(uint8_t *map, struct raster_rect r)
{
	for (int y = r.y0 < 0 ? 0 : r.y0; y < r.y1 && y < H; y++)
		for (int x = r.x0 < 0 ? 0 : r.x0; x < r.x1 && x < W; x++)
			map[y * W + x]++;
}

static void list_is_disjoint_and_covers_what_was_added(void)
{
	unsigned seed = 1;

	for (int round = 0; round < 500; round++) {
		uint8_t added[W * H] = {0}, listed[W * H] = {0};
		struct damage d;
		int n = 1 + rand_r(&seed) % 40;

		damage_clear(&d);
		for (int i = 0; i < n; i++) {
			struct raster_rect r = random_rect(&seed);

			paint(added, r);
			damage_add(&d, r);
		}
		CHECK(d.n <= DAMAGE_MAX_RECTS, "round %d: %zu rectangles", round, d.n);
		for (size_t i = 0; i < d.n; i++)
			paint(listed, d.r[i]);
		for (int p = 0; p < W * H; p++) {
			if ((added[p] && !listed[p]) || listed[p] > 1) {
				CHECK(0, "round %d: pixel %d added %u times, listed %u times",
				      round, p, added[p], listed[p]);
				return;
			}
		}
	}
}

static void empty_rectangles_add_nothing(void)
{
	struct damage d;

	damage_clear(&d);
	damage_add(&d, (struct raster_rect){5, 5, 5, 9});
	damage_add(&d, (struct raster_rect){5, 5, 9, 4});
	CHECK(damage_empty(&d), "%zu rectangles from empty input", d.n);
}

/* Three buffers shown in turn: each gets what it missed since it was last written. */
static void ages_give_each_buffer_what_it_missed(void)
{
	unsigned seed = 7;
	uint8_t stale[3][W * H];
	struct damage_ages a;

	damage_ages_init(&a, 3, W, H);
	memset(stale, 1, sizeof(stale));
	for (int frame = 0; frame < 300; frame++) {
		unsigned i = (unsigned)frame % 3;
		struct damage now, out;
		uint8_t given[W * H] = {0};

		damage_clear(&now);
		for (int k = rand_r(&seed) % 4; k > 0; k--)
			damage_add(&now, random_rect(&seed));
		if (frame == 150) {
			damage_ages_invalidate(&a);
			memset(stale, 1, sizeof(stale));
		}
		for (size_t k = 0; k < now.n; k++)
			for (unsigned b = 0; b < 3; b++)
				paint(stale[b], now.r[k]);
		damage_ages_take(&a, i, &now, &out);
		for (size_t k = 0; k < out.n; k++)
			paint(given, out.r[k]);
		for (int p = 0; p < W * H; p++) {
			if (stale[i][p] && !given[p]) {
				CHECK(0, "frame %d buffer %u: pixel %d missed", frame, i, p);
				return;
			}
		}
		memset(stale[i], 0, sizeof(stale[i]));
	}
}

int main(void)
{
	RUN(list_is_disjoint_and_covers_what_was_added);
	RUN(empty_rectangles_add_nothing);
	RUN(ages_give_each_buffer_what_it_missed);
	return check_done();
}
