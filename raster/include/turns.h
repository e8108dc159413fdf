/* SPDX-License-Identifier: MIT */
/*
 * The changes of direction of one axis around a closed ring, counted from
 * the signs of its edges' steps along it (a level step, sign 0, changes
 * nothing): the one count behind the rasterizer's convex test of its
 * fixed-point rings (fill_exact.c), its aliased fill's monotone test
 * (fill_convex.c) and the daemon's cost model's guess of the paths a ring
 * takes (daemon/band.c). A convex ring changes direction
 * at most twice on each axis, a y-monotone one exactly twice in y. All
 * inline and pure.
 */
#ifndef RASTER_TURNS_H
#define RASTER_TURNS_H

#include <stdint.h>

/* The steps so far: the first and the last non-zero sign, and the changes between them. */
struct raster_turns {
	int first, last;
	uint32_t changes;
};

/* One more step of sign s (-1, 0, 1) along the ring. */
static inline void raster_turns_step(struct raster_turns *t, int s)
{
	if (!s)
		return;
	t->changes += t->first && s != t->last;
	t->first = t->first ? t->first : s;
	t->last = s;
}

/* The changes once the ring is closed: the last step against the first is one too. */
static inline uint32_t raster_turns_closed(const struct raster_turns *t)
{
	return t->changes + (t->first != t->last);
}

#endif
