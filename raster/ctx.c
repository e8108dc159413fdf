/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "ctx.h"
#include "raster.h"

int raster_buf_reserve(struct raster_buf *b, size_t bytes)
{
	if (bytes <= b->size)
		return 0;
	size_t size = b->size ? b->size : 4096;
	while (size < bytes) {
		if (size > SIZE_MAX / 2)
			return -ENOMEM;
		size *= 2;
	}
	void *data = realloc(b->data, size);
	if (!data)
		return -ENOMEM;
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

struct raster_ctx *raster_ctx_create(void)
{
	return calloc(1, sizeof(struct raster_ctx));
}

static void buf_finish(struct raster_buf *b)
{
	free(b->data);
	b->data = NULL;
	b->size = 0;
}

void raster_ctx_destroy(struct raster_ctx *ctx)
{
	if (!ctx)
		return;
	buf_finish(&ctx->edges);
	buf_finish(&ctx->cells);
	buf_finish(&ctx->scan);
	buf_finish(&ctx->ring);
	buf_finish(&ctx->ring_counts);
	buf_finish(&ctx->order);
	buf_finish(&ctx->bits);
	buf_finish(&ctx->outline);
	buf_finish(&ctx->contours);
	buf_finish(&ctx->path);
	buf_finish(&ctx->nodes);
	buf_finish(&ctx->points);
	free(ctx);
}

struct raster_point *raster_ctx_points(struct raster_ctx *ctx, size_t n)
{
	if (raster_buf_reserve(&ctx->points, (n ? n : 1) * sizeof(struct raster_point)) < 0)
		return NULL;
	return ctx->points.data;
}
