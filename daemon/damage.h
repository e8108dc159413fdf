/* SPDX-License-Identifier: MIT */
/*
 * Damage regions: small lists of rectangles, and the per-buffer age tracking
 * that tells a backend what a buffer missed since it was last shown.
 */
#ifndef DAMAGE_H
#define DAMAGE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "rect.h"

/* At most this many rectangles; past it they merge into their bounding box. */
#define DAMAGE_MAX_RECTS 16

struct damage {
	size_t n;
	struct raster_rect r[DAMAGE_MAX_RECTS];
};

void damage_clear(struct damage *d);
/* Add r (clipped to nothing if empty); keeps rectangles non-overlapping. */
void damage_add(struct damage *d, struct raster_rect r);
void damage_add_all(struct damage *d, const struct damage *from);
bool damage_empty(const struct damage *d);

/*
 * N scanout buffers shown in turn. Before writing buffer i, ask for what it
 * must receive: the new damage plus everything presented since buffer i
 * was last written. A buffer never written gets the whole frame.
 */
#define DAMAGE_MAX_BUFFERS 3
struct damage_ages {
	unsigned nbuf;
	uint32_t width, height;
	bool valid[DAMAGE_MAX_BUFFERS];
	struct damage missed[DAMAGE_MAX_BUFFERS];
};

void damage_ages_init(struct damage_ages *a, unsigned nbuf, uint32_t width, uint32_t height);
/* Forget all buffer contents (after a mode set, regaining DRM master ...). */
void damage_ages_invalidate(struct damage_ages *a);
/* out = what buffer i needs for a present with damage now; records now as missed by the others. */
void damage_ages_take(struct damage_ages *a, unsigned i, const struct damage *now, struct damage *out);

#endif
