/* SPDX-License-Identifier: MIT */
/*
 * The compositor: the output's XRGB8888 shadow frame and its damage. It
 * recomposes only damaged rectangles, from the topmost layer that covers a
 * rectangle opaquely (or the black background) upward, in z order, with
 * premultiplied SRC_OVER, and skips layers that do not touch a rectangle.
 *
 * When one opaque layer covers the whole output and nothing visible lies
 * above it, that layer's published surface is the frame: the backend reads
 * it directly (its X byte is the layer's alpha, which conversion ignores)
 * and the shadow catches up afterwards, off the present path.
 *
 * With worker threads (workers.h), a damaged rectangle of at least
 * COMPOSITOR_SPLIT_PIXELS (a full frame, not a small update) is composed,
 * and caught up, in parts of rows, one a thread: each pixel is composed
 * as it would be in one piece, so the frame is the same.
 */
#ifndef COMPOSITOR_H
#define COMPOSITOR_H

#include <stddef.h>
#include <stdint.h>

#include "damage.h"
#include "layer.h"
#include "workers.h"

#define COMPOSITOR_SPLIT_PIXELS (1u << 17)

struct compositor {
	uint32_t *shadow; /* opaque 0x00RRGGBB, stride == width */
	uint32_t width, height;
	struct damage damage; /* output area to recompose, inside the frame */
	const uint32_t *frame; /* what to present: shadow, or a layer's pixels */
	int32_t frame_stride;  /* in pixels */
	const struct layer *direct; /* the layer frame points into, or NULL */
	struct damage lag;	    /* where the shadow lags the frame */
	struct workers *workers;    /* NULL after init (one thread); its owner's */
};

/* A black frame, all damaged: 0 or -ENOMEM. */
int compositor_init(struct compositor *c, uint32_t width, uint32_t height);
void compositor_finish(struct compositor *c);

/* Mark rectangles of the output (any coordinates; clipped here) for recomposing. */
void compositor_damage(struct compositor *c, const struct damage *d);

/*
 * Recompose the damaged area from the published state of layers (any order,
 * invisible ones included; the array is reordered). The damage stays set
 * for the backend; compositor_damage_done() clears it once the backend took it.
 */
void compositor_compose(struct compositor *c, const struct layer **layers, size_t n);
void compositor_damage_done(struct compositor *c);

/*
 * Bring the shadow up to the frame last composed (after the backend took
 * it, before any layer is published or destroyed again).
 */
void compositor_catch_up(struct compositor *c);

#endif
