/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "canvas.h"

static size_t canvas_bytes(const struct raster_surface *s)
{
	size_t bytes = (size_t)s->stride * s->height * sizeof(uint32_t);

	return (bytes + 63) & ~(size_t)63;
}

int canvas_init(struct raster_surface *s, int32_t width, int32_t height)
{
	*s = (struct raster_surface){NULL, width, height, width, {0, 0, width, height}};
	s->pixels = aligned_alloc(64, canvas_bytes(s));
	if (!s->pixels)
		return -ENOMEM;
	canvas_zero(s);
	return 0;
}

void canvas_finish(struct raster_surface *s)
{
	free(s->pixels);
	s->pixels = NULL;
}

void canvas_zero(struct raster_surface *s)
{
	memset(s->pixels, 0, canvas_bytes(s));
	s->clip = (struct raster_rect){0, 0, s->width, s->height};
}
