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
	*s = (struct raster_surface){NULL, width, height, width, {0, 0, width, height}, NULL};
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

double canvas_diff(const struct raster_surface *a, const struct raster_surface *b, double *max)
{
	double sum = 0;
	int worst = 0;

	for (int32_t y = 0; y < a->height; y++) {
		const uint32_t *pa = a->pixels + (size_t)y * a->stride;
		const uint32_t *pb = b->pixels + (size_t)y * b->stride;

		for (int32_t x = 0; x < a->width; x++)
			for (int k = 0; k < 32; k += 8) {
				int d = abs((int)(pa[x] >> k & 255) - (int)(pb[x] >> k & 255));

				sum += d;
				worst = d > worst ? d : worst;
			}
	}
	if (max)
		*max = worst;
	return sum / (4.0 * a->width * a->height);
}
