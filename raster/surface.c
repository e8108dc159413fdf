/* SPDX-License-Identifier: MIT */
/* Surfaces: their validation, their drawable box, and SRC clears. */

#include "blend.h"
#include "fill.h"

int raster_surface_check(const struct raster_surface *s)
{
	return surface_check(s);
}

int raster_clear(struct raster_surface *s, const struct raster_rect *rect, uint32_t argb)
{
	int err = raster_surface_check(s);

	if (err)
		return err;

	struct raster_rect r = raster_surface_box(s);

	if (rect)
		r = raster_rect_intersect(r, *rect);
	if (r.x0 >= r.x1 || r.y0 >= r.y1)
		return 0;

	uint32_t v = blend_premultiply(argb);
	size_t w = (size_t)(r.x1 - r.x0), stride = (size_t)s->stride;
	uint32_t *row = s->pixels + (size_t)r.y0 * stride + (size_t)r.x0;

	if (w == stride) {
		blend_fill(row, w * (size_t)(r.y1 - r.y0), v);
		return 0;
	}
	for (int32_t y = r.y0; y < r.y1; y++, row += stride)
		blend_fill(row, w, v);
	return 0;
}
