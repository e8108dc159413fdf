/* SPDX-License-Identifier: MIT */
/*
 * Damage lists. Overlapping rectangles are merged into their bounding box,
 * which keeps the list non-overlapping at the cost of some over-drawing;
 * a full list merges the new rectangle into the neighbour that grows least.
 */
#include <stdint.h>
#include <string.h>

#include "damage.h"

static void remove_at(struct damage *d, size_t i)
{
	d->r[i] = d->r[--d->n];
}

/* Index of the rectangle whose union with r adds the least area. */
static size_t cheapest_merge(const struct damage *d, struct raster_rect r)
{
	size_t best = 0;
	int64_t best_cost = INT64_MAX;

	for (size_t i = 0; i < d->n; i++) {
		int64_t cost =
			raster_rect_area(raster_rect_union(d->r[i], r)) - raster_rect_area(d->r[i]);
		if (cost < best_cost) {
			best_cost = cost;
			best = i;
		}
	}
	return best;
}

void damage_clear(struct damage *d)
{
	d->n = 0;
}

void damage_add(struct damage *d, struct raster_rect r)
{
	size_t i = 0;

	if (raster_rect_empty(r))
		return;
	while (i < d->n) {
		/* the list is disjoint: inside one rectangle, r meets no other */
		if (raster_rect_contains(d->r[i], r))
			return;
		if (raster_rect_overlap(d->r[i], r)) {
			r = raster_rect_union(d->r[i], r);
			remove_at(d, i);
			i = 0;
		} else {
			i++;
		}
	}
	if (d->n == DAMAGE_MAX_RECTS) {
		i = cheapest_merge(d, r);
		r = raster_rect_union(d->r[i], r);
		remove_at(d, i);
		damage_add(d, r);
		return;
	}
	d->r[d->n++] = r;
}

void damage_add_all(struct damage *d, const struct damage *from)
{
	for (size_t i = 0; i < from->n; i++)
		damage_add(d, from->r[i]);
}

bool damage_empty(const struct damage *d)
{
	return d->n == 0;
}

void damage_ages_init(struct damage_ages *a, unsigned nbuf, uint32_t width, uint32_t height)
{
	memset(a, 0, sizeof(*a));
	a->nbuf = nbuf > DAMAGE_MAX_BUFFERS ? DAMAGE_MAX_BUFFERS : nbuf;
	a->width = width;
	a->height = height;
}

void damage_ages_invalidate(struct damage_ages *a)
{
	for (unsigned i = 0; i < a->nbuf; i++) {
		a->valid[i] = false;
		damage_clear(&a->missed[i]);
	}
}

void damage_ages_take(struct damage_ages *a, unsigned i, const struct damage *now,
		      struct damage *out)
{
	struct raster_rect all = raster_rect_of_size((int32_t)a->width, (int32_t)a->height);

	damage_clear(out);
	if (i >= a->nbuf)
		return;
	if (a->valid[i]) {
		*out = a->missed[i];
		damage_add_all(out, now);
	} else {
		damage_add(out, all);
	}
	for (unsigned j = 0; j < a->nbuf; j++) {
		if (j != i)
			damage_add_all(&a->missed[j], now);
	}
	damage_clear(&a->missed[i]);
	a->valid[i] = true;
}
