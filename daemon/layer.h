/* SPDX-License-Identifier: MIT */
/*
 * A client's layer: where its drawing lands and what the compositor shows.
 *
 * Two premultiplied ARGB32 surfaces of the same size: the client draws into
 * draw; PRESENT swaps the pixels of draw and shown (O(1)) and publishes the
 * geometry set since the last present. The new drawing surface then lacks
 * the damage just presented ("stale"); it is copied back from shown only
 * before the next drawing command, and not at all where that command
 * overwrites it, so incremental drawing costs what it changes. The compositor reads only shown
 * and the published geometry, so a half-drawn frame or a half-applied move
 * is never on screen. Contents persist from frame to frame.
 *
 * Beside the pixels, the extra buffers draws may use (buffers.h: the depth
 * buffer), allocated at their first use and freed with the layer or when
 * its size changes.
 *
 * A layer belongs to its connection; it goes away with it (the compositor
 * then shows what was beneath it).
 */
#ifndef LAYER_H
#define LAYER_H

#include <stdbool.h>
#include <stdint.h>

#include "buffers.h"
#include "damage.h"
#include "raster.h"

/* Layer offsets are limited so that output coordinates fit in int32_t. */
#define LAYER_MAX_OFFSET (1 << 24)

struct layer_geom {
	int32_t x, y; /* top-left on the output, |x|, |y| <= LAYER_MAX_OFFSET */
	uint32_t w, h;
	int32_t z; /* higher is nearer the viewer */
	bool visible;
};

struct layer {
	struct raster_surface draw, shown;
	struct damage pending;		/* layer coordinates, drawn since PRESENT */
	struct damage stale;		/* where draw lags shown (layer coordinates) */
	bool draw_opaque, shown_opaque; /* every pixel has alpha 255 */
	struct layer_geom next, cur;	/* set by SET_LAYER / published */
	uint32_t seq;			/* stacking among equal z: later on top */
	struct layer_buffers buffers;	/* the size of draw */
};

/* Pixel bytes a layer of w x h holds (both surfaces). */
uint64_t layer_bytes(uint32_t w, uint32_t h);

/*
 * Bytes l holds once its size is w x h: both surfaces, and its extra
 * buffers unless that is a new size (they are freed then).
 */
uint64_t layer_memory(const struct layer *l, uint32_t w, uint32_t h);

/* Allocate a transparent layer with geometry g: 0 or -ENOMEM. */
int layer_init(struct layer *l, const struct layer_geom *g, uint32_t seq);
void layer_finish(struct layer *l);

/*
 * Set the geometry published at the next present. A new size replaces the
 * drawing surface by a transparent one, resets its clip and frees the extra
 * buffers: 0 or -ENOMEM
 * (then nothing changed).
 */
int layer_set_geometry(struct layer *l, const struct layer_geom *g);

/*
 * Call before a drawing command writes draw: brings it up to date with the
 * published contents. overwrites_clip: the command sets every pixel inside
 * draw's clip (a CLEAR), so what lies inside need not be copied.
 */
void layer_begin_draw(struct layer *l, bool overwrites_clip);

/* Record that rect (layer coordinates, clipped to the layer) was drawn. */
void layer_damage(struct layer *l, struct raster_rect rect);

/* A CLEAR of rect (already clipped) to argb: keeps the opacity flag exact. */
void layer_note_clear(struct layer *l, struct raster_rect rect, uint32_t argb);

/* A draw that may have left pixels translucent (a blend that lowers alpha, ACCUM RETURN). */
void layer_note_translucent(struct layer *l);

/*
 * PRESENT: publish the drawing and the geometry. Adds what changed on the
 * output, in output coordinates (unclipped), to out. 0 or -ENOMEM (a new
 * size could not be allocated; nothing was published).
 */
int layer_present(struct layer *l, struct damage *out);

/* The published rectangle on the output (unclipped). */
struct raster_rect layer_output_rect(const struct layer *l);

#endif
