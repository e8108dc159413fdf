/* SPDX-License-Identifier: MIT */
/*
 * Depth buffers: their check, and raster_depth_clear. The test itself is
 * made by the mesh's passes (mesh_pass.c, depth_pass in mesh.h).
 */
#include <errno.h>
#include <math.h>

#include "mesh.h"

int depth_check(const struct raster_depth *depth)
{
	if (!depth || !depth->z)
		return -EINVAL;
	if (depth->width < 1 || depth->width > RASTER_MAX_DIM || depth->height < 1 ||
	    depth->height > RASTER_MAX_DIM || depth->stride < depth->width)
		return -EINVAL;
	return 0;
}

int raster_depth_clear(struct raster_depth *depth, const struct raster_rect *rect, float z)
{
	int err = depth_check(depth);

	if (err)
		return err;
	if (!isfinite(z))
		return -EINVAL;

	struct raster_rect r = raster_rect_of_size(depth->width, depth->height);

	if (rect)
		r = raster_rect_intersect(r, *rect);
	if (raster_rect_empty(r))
		return 0;
	for (int32_t y = r.y0; y < r.y1; y++) {
		float *row = depth->z + (size_t)y * (size_t)depth->stride;

		for (int32_t x = r.x0; x < r.x1; x++)
			row[x] = z;
	}
	return 0;
}
