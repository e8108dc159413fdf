/* SPDX-License-Identifier: MIT */
/*
 * A layer's extra buffers beside its pixels: the depth buffer now (the
 * stencil and accumulation buffers are to join it here). Each is the size
 * of the layer's drawing surface, allocated at its first use, and freed
 * with the layer, when the layer's size changes, or on FREE_BUFFERS; a
 * layer that never uses one holds no memory for it. Their bytes count
 * against the client's memory limit (buffers_bytes). Owned by the layer.
 */
#ifndef BUFFERS_H
#define BUFFERS_H

#include <stdint.h>

#include "proto.h"
#include "raster.h"

struct layer_buffers {
	struct raster_depth depth; /* depth.z NULL until first used */
};

/* Bytes of a depth buffer of w x h. */
uint64_t buffers_depth_bytes(uint32_t w, uint32_t h);

/* Bytes the buffers hold now. */
uint64_t buffers_bytes(const struct layer_buffers *b);

/*
 * The depth buffer of a w x h surface, allocated (every value FLT_MAX) if
 * it is not yet: NULL when out of memory. The caller checks its bytes
 * against the memory limit first.
 */
struct raster_depth *buffers_depth(struct layer_buffers *b, uint32_t w, uint32_t h);

/* Free the buffers named by PROTO_BUFFER_* bits. */
void buffers_free(struct layer_buffers *b, uint32_t which);

/* Free them all (the layer's size changed, or it is gone). */
void buffers_finish(struct layer_buffers *b);

#endif
