/* SPDX-License-Identifier: MIT */
/*
 * A layer's extra buffers beside its pixels: the depth buffer (floats,
 * FLT_MAX when allocated), the stencil buffer (8 bits, 0), the clip mask
 * (8 bits of coverage, 255) and the accumulation buffer (four floats a
 * pixel, 0). Each is the size of the layer's drawing surface, allocated at
 * its first use, and freed with the layer, when the layer's size changes,
 * or on FREE_BUFFERS; a layer that never uses one holds no memory for it.
 * Their bytes count against the client's memory limit (buffers_bytes);
 * they are mapped (mmap), so that freeing one gives its pages back at once.
 * Kinds are named by the protocol's PROTO_BUFFER_* bits. Owned by the layer.
 */
#ifndef BUFFERS_H
#define BUFFERS_H

#include <stdint.h>

#include "proto.h"
#include "raster.h"

struct layer_buffers {
	struct raster_depth depth;     /* z NULL until first used */
	struct raster_stencil stencil; /* v NULL until first used */
	struct raster_mask mask;       /* a NULL until first used */
	struct raster_accum accum;     /* rgba NULL until first used */
	uint64_t bytes;		       /* what they all hold: kept as each is mapped and unmapped,
					  since it is asked before every draw */
};

/* Bytes a buffer of kind (one PROTO_BUFFER_* bit) takes beside a w x h surface; 0 for no kind. */
uint64_t buffers_kind_bytes(uint32_t kind, uint32_t w, uint32_t h);

/* A kind's name for messages ("depth", "stencil", "mask", "accumulation"). */
const char *buffers_kind_name(uint32_t kind);

/* The PROTO_BUFFER_* bits of the buffers allocated now. */
uint32_t buffers_kinds(const struct layer_buffers *b);

/* Bytes the buffers named by which (PROTO_BUFFER_* bits) hold now. */
uint64_t buffers_held(const struct layer_buffers *b, uint32_t which);

/* Bytes all the buffers hold now (buffers_held of them all, without the sum). */
uint64_t buffers_bytes(const struct layer_buffers *b);

/* Which of the buffers named by which a w x h surface lacks (absent, or of another size). */
uint32_t buffers_missing(const struct layer_buffers *b, uint32_t which, uint32_t w, uint32_t h);

/*
 * Allocate those of the buffers named by which that are not yet there for
 * a w x h surface (one of another size is made again), each filled with
 * its first value: 0, or -ENOMEM with none of them allocated by this call.
 * The caller checks their bytes against the memory limit first.
 */
int buffers_alloc(struct layer_buffers *b, uint32_t which, uint32_t w, uint32_t h);

/* Free the buffers named by PROTO_BUFFER_* bits. */
void buffers_free(struct layer_buffers *b, uint32_t which);

/* Free them all (the layer's size changed, or it is gone). */
void buffers_finish(struct layer_buffers *b);

#endif
