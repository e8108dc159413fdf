/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "ctx.h"
#include "raster.h"

int raster_buf_reserve(struct raster_buf *b, size_t bytes)
{
	if (bytes <= b->size)
		return 0;
	size_t size = b->size ? b->size : 4096;

	b->mem->over = false;
	while (size < bytes) {
		if (size > SIZE_MAX / 2)
			return -ENOMEM;
		size *= 2;
	}
	b->mem->over = b->mem->used > b->mem->limit ||
		       size - b->size > b->mem->limit - b->mem->used;
	if (b->mem->over)
		return -E2BIG;
	void *data = realloc(b->data, size);
	if (!data)
		return -ENOMEM;
	b->mem->used += size - b->size;
	b->data = data;
	b->size = size;
	return 0;
}

int raster_buf_reserve_zeroed(struct raster_buf *b, size_t bytes)
{
	size_t old = b->size;
	int err = raster_buf_reserve(b, bytes);

	if (!err && b->size != old)
		memset(b->data, 0, b->size);
	return err;
}

/* Every buffer of a context, for what applies to all of them. */
static const size_t buf_offsets[] = {
	offsetof(struct raster_ctx, edges),	     offsetof(struct raster_ctx, cells),
	offsetof(struct raster_ctx, scan),	     offsetof(struct raster_ctx, ring),
	offsetof(struct raster_ctx, ring_counts),    offsetof(struct raster_ctx, order),
	offsetof(struct raster_ctx, bits),	     offsetof(struct raster_ctx, outline),
	offsetof(struct raster_ctx, contours),	     offsetof(struct raster_ctx, path),
	offsetof(struct raster_ctx, nodes),	     offsetof(struct raster_ctx, points),
	offsetof(struct raster_ctx, tess_edges),     offsetof(struct raster_ctx, tess_nodes),
	offsetof(struct raster_ctx, tess_links),     offsetof(struct raster_ctx, tess_ends),
	offsetof(struct raster_ctx, tess_heap),	     offsetof(struct raster_ctx, tess_traps),
	offsetof(struct raster_ctx, tess_sites),     offsetof(struct raster_ctx, tess_out),
	offsetof(struct raster_ctx, mesh_tris),	     offsetof(struct raster_ctx, mesh_order),
	offsetof(struct raster_ctx, mesh_rings),     offsetof(struct raster_ctx, mesh_work),
	offsetof(struct raster_ctx, mesh_mask),	     offsetof(struct raster_ctx, mesh_owner),
	offsetof(struct raster_ctx, image),	     offsetof(struct raster_ctx, target_slot[0]),
	offsetof(struct raster_ctx, target_slot[1]), offsetof(struct raster_ctx, target_depth),
	offsetof(struct raster_ctx, motion),	     offsetof(struct raster_ctx, flood),
	offsetof(struct raster_ctx, flood_hash),     offsetof(struct raster_ctx, flat),
	offsetof(struct raster_ctx, ends16),	     offsetof(struct raster_ctx, target_rows),
	offsetof(struct raster_ctx, dense_stamps),   offsetof(struct raster_ctx, held.fills),
	offsetof(struct raster_ctx, held.edges),
};
#define NBUFS (sizeof(buf_offsets) / sizeof(buf_offsets[0]))
_Static_assert(NBUFS * sizeof(struct raster_buf) + 2 * sizeof(size_t[2][2]) +
			       sizeof(struct raster_mem) + sizeof(struct raster_held) -
			       2 * sizeof(struct raster_buf) ==
		       sizeof(struct raster_ctx),
	       "every buffer is listed");

static struct raster_buf *buf_at(struct raster_ctx *ctx, size_t i)
{
	return (struct raster_buf *)((char *)ctx + buf_offsets[i]);
}

struct raster_ctx *raster_ctx_create(void)
{
	struct raster_ctx *ctx = calloc(1, sizeof(struct raster_ctx));

	if (!ctx)
		return NULL;
	ctx->mem.limit = SIZE_MAX;
	for (size_t i = 0; i < NBUFS; i++)
		buf_at(ctx, i)->mem = &ctx->mem;
	return ctx;
}

void raster_buf_release(struct raster_buf *b)
{
	b->mem->used -= b->size;
	free(b->data);
	b->data = NULL;
	b->size = 0;
}

void raster_ctx_destroy(struct raster_ctx *ctx)
{
	if (!ctx)
		return;
	for (size_t i = 0; i < NBUFS; i++)
		raster_buf_release(buf_at(ctx, i));
	free(ctx);
}

size_t raster_ctx_bytes(const struct raster_ctx *ctx)
{
	return ctx->mem.used;
}

void raster_ctx_set_limit(struct raster_ctx *ctx, size_t bytes)
{
	ctx->mem.limit = bytes;
}

void raster_ctx_trim(struct raster_ctx *ctx, size_t keep)
{
	for (size_t i = 0; i < NBUFS; i++) {
		if (buf_at(ctx, i)->size > keep)
			raster_buf_release(buf_at(ctx, i));
	}
}

void *raster_ctx_room(struct raster_ctx *ctx, size_t bytes)
{
	if (raster_buf_reserve(&ctx->points, bytes ? bytes : 1) < 0)
		return NULL;
	return ctx->points.data;
}

struct raster_point *raster_ctx_points(struct raster_ctx *ctx, size_t n)
{
	if (n > SIZE_MAX / sizeof(struct raster_point))
		return NULL;
	return raster_ctx_room(ctx, n * sizeof(struct raster_point));
}
