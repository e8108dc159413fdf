/* SPDX-License-Identifier: MIT */
/* A layer's extra buffers: allocated on first use, freed by name or all at once. */
#include <errno.h>
#include <float.h>
#include <string.h>
#include <sys/mman.h>

#include "buffers.h"

/* Bytes a pixel of each kind takes. */
static uint64_t pixel_bytes(uint32_t kind)
{
	switch (kind) {
	case PROTO_BUFFER_DEPTH:
		return sizeof(float);
	case PROTO_BUFFER_STENCIL:
	case PROTO_BUFFER_MASK:
		return 1;
	case PROTO_BUFFER_ACCUM:
		return 4 * sizeof(float);
	default:
		return 0;
	}
}

uint64_t buffers_kind_bytes(uint32_t kind, uint32_t w, uint32_t h)
{
	return pixel_bytes(kind) * w * h;
}

const char *buffers_kind_name(uint32_t kind)
{
	switch (kind) {
	case PROTO_BUFFER_DEPTH:
		return "depth";
	case PROTO_BUFFER_STENCIL:
		return "stencil";
	case PROTO_BUFFER_MASK:
		return "mask";
	case PROTO_BUFFER_ACCUM:
		return "accumulation";
	default:
		return "unknown";
	}
}

/* The memory of a kind's buffer, NULL when it is not allocated. */
static void *memory_of(const struct layer_buffers *b, uint32_t kind)
{
	switch (kind) {
	case PROTO_BUFFER_DEPTH:
		return b->depth.z;
	case PROTO_BUFFER_STENCIL:
		return b->stencil.v;
	case PROTO_BUFFER_MASK:
		return b->mask.a;
	default:
		return b->accum.rgba;
	}
}

/* Width and height of a kind's buffer (0, 0 when not allocated). */
static void size_of(const struct layer_buffers *b, uint32_t kind, uint32_t *w, uint32_t *h)
{
	int32_t bw = b->accum.width, bh = b->accum.height;

	if (kind == PROTO_BUFFER_DEPTH)
		bw = b->depth.width, bh = b->depth.height;
	else if (kind == PROTO_BUFFER_STENCIL)
		bw = b->stencil.width, bh = b->stencil.height;
	else if (kind == PROTO_BUFFER_MASK)
		bw = b->mask.width, bh = b->mask.height;
	*w = (uint32_t)bw;
	*h = (uint32_t)bh;
}

uint32_t buffers_kinds(const struct layer_buffers *b)
{
	uint32_t bits = 0;

	/* none is allocated without bytes: the common layer, with none, looks at none */
	for (uint32_t k = 1; b->bytes && k <= PROTO_BUFFER_ALL; k <<= 1)
		bits |= memory_of(b, k) ? k : 0;
	return bits;
}

uint64_t buffers_held(const struct layer_buffers *b, uint32_t which)
{
	uint64_t sum = 0;
	uint32_t w, h;

	for (uint32_t k = 1; k <= PROTO_BUFFER_ALL; k <<= 1) {
		if (!(which & k) || !memory_of(b, k))
			continue;
		size_of(b, k, &w, &h);
		sum += buffers_kind_bytes(k, w, h);
	}
	return sum;
}

uint64_t buffers_bytes(const struct layer_buffers *b)
{
	return b->bytes;
}

/*
 * The buffers are mapped, not taken from malloc: their pages go back to
 * the system when they are freed, whatever malloc keeps, and come zeroed,
 * which is the stencil's and the accumulation buffer's first value.
 */
static void *map(size_t bytes)
{
	void *p = mmap(NULL, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);

	return p == MAP_FAILED ? NULL : p;
}

static void unmap(struct layer_buffers *b, void *p, uint32_t kind, int32_t w, int32_t h)
{
	uint64_t bytes = buffers_kind_bytes(kind, (uint32_t)w, (uint32_t)h);

	if (!p)
		return;
	munmap(p, bytes);
	b->bytes -= bytes;
}

/* Allocate one kind's buffer of w x h, filled with its first value: 0 or -ENOMEM. */
static int alloc_one(struct layer_buffers *b, uint32_t kind, uint32_t w, uint32_t h)
{
	size_t n = (size_t)w * h;
	void *p = map(n * pixel_bytes(kind));
	int32_t iw = (int32_t)w, ih = (int32_t)h;

	if (!p)
		return -ENOMEM;
	b->bytes += n * pixel_bytes(kind);
	switch (kind) {
	case PROTO_BUFFER_DEPTH:
		b->depth = (struct raster_depth){p, iw, ih, iw};
		for (size_t i = 0; i < n; i++)
			b->depth.z[i] = FLT_MAX;
		break;
	case PROTO_BUFFER_STENCIL:
		b->stencil = (struct raster_stencil){p, iw, ih, iw};
		break;
	case PROTO_BUFFER_MASK:
		memset(p, 0xff, n);
		b->mask = (struct raster_mask){p, iw, ih, iw};
		break;
	default:
		b->accum = (struct raster_accum){p, iw, ih, 4 * iw};
		break;
	}
	return 0;
}

uint32_t buffers_missing(const struct layer_buffers *b, uint32_t which, uint32_t w, uint32_t h)
{
	uint32_t bits = 0, bw, bh;

	for (uint32_t k = 1; k <= PROTO_BUFFER_ALL; k <<= 1) {
		if (!(which & k))
			continue;
		size_of(b, k, &bw, &bh);
		if (!(memory_of(b, k) && bw == w && bh == h))
			bits |= k;
	}
	return bits;
}

int buffers_alloc(struct layer_buffers *b, uint32_t which, uint32_t w, uint32_t h)
{
	uint32_t todo = buffers_missing(b, which, w, h), made = 0;

	for (uint32_t k = 1; k <= PROTO_BUFFER_ALL; k <<= 1) {
		if (!(todo & k))
			continue;
		buffers_free(b, k);
		if (alloc_one(b, k, w, h) < 0) {
			buffers_free(b, made);
			return -ENOMEM;
		}
		made |= k;
	}
	return 0;
}

void buffers_free(struct layer_buffers *b, uint32_t which)
{
	if (which & PROTO_BUFFER_DEPTH) {
		unmap(b, b->depth.z, PROTO_BUFFER_DEPTH, b->depth.width, b->depth.height);
		b->depth = (struct raster_depth){0};
	}
	if (which & PROTO_BUFFER_STENCIL) {
		unmap(b, b->stencil.v, PROTO_BUFFER_STENCIL, b->stencil.width, b->stencil.height);
		b->stencil = (struct raster_stencil){0};
	}
	if (which & PROTO_BUFFER_MASK) {
		unmap(b, b->mask.a, PROTO_BUFFER_MASK, b->mask.width, b->mask.height);
		b->mask = (struct raster_mask){0};
	}
	if (which & PROTO_BUFFER_ACCUM) {
		unmap(b, b->accum.rgba, PROTO_BUFFER_ACCUM, b->accum.width, b->accum.height);
		b->accum = (struct raster_accum){0};
	}
}

void buffers_finish(struct layer_buffers *b)
{
	buffers_free(b, PROTO_BUFFER_ALL);
}
