/* SPDX-License-Identifier: MIT */
/* Scratch memory of the rasterizer: grown between calls, never per pixel. */
#ifndef RASTER_CTX_H
#define RASTER_CTX_H

#include <stddef.h>

/* A growable byte buffer; size is its capacity in bytes. */
struct raster_buf {
	void *data;
	size_t size;
};

/* Make b hold at least bytes; keeps contents. 0 or -ENOMEM (b unchanged). */
int raster_buf_reserve(struct raster_buf *b, size_t bytes);

struct raster_ctx {
	/* used by the polygon fill */
	struct raster_buf edges, cells, scan;
	/* used by the stroker */
	struct raster_buf outline, contours;
};

#endif
