/* SPDX-License-Identifier: MIT */
/* A layer's extra buffers: allocated on first use, freed by name or all at once. */
#include <float.h>
#include <stdlib.h>

#include "buffers.h"

uint64_t buffers_depth_bytes(uint32_t w, uint32_t h)
{
	return sizeof(float) * (uint64_t)w * h;
}

uint64_t buffers_bytes(const struct layer_buffers *b)
{
	const struct raster_depth *d = &b->depth;

	return d->z ? buffers_depth_bytes((uint32_t)d->width, (uint32_t)d->height) : 0;
}

struct raster_depth *buffers_depth(struct layer_buffers *b, uint32_t w, uint32_t h)
{
	struct raster_depth *d = &b->depth;
	size_t n = (size_t)w * h;

	if (d->z && d->width == (int32_t)w && d->height == (int32_t)h)
		return d;
	buffers_free(b, PROTO_BUFFER_DEPTH);
	d->z = malloc(n * sizeof(float));
	if (!d->z)
		return NULL;
	for (size_t i = 0; i < n; i++)
		d->z[i] = FLT_MAX;
	d->width = (int32_t)w;
	d->height = (int32_t)h;
	d->stride = (int32_t)w;
	return d;
}

void buffers_free(struct layer_buffers *b, uint32_t which)
{
	if (which & PROTO_BUFFER_DEPTH) {
		free(b->depth.z);
		b->depth = (struct raster_depth){0};
	}
}

void buffers_finish(struct layer_buffers *b)
{
	buffers_free(b, PROTO_BUFFER_ALL);
}
