/* SPDX-License-Identifier: MIT */
/* The image's entry point (image.c), for draw.c. */
#ifndef RASTER_IMAGE_H
#define RASTER_IMAGE_H

#include "raster.h"

/*
 * raster_draw_image on s's pixels alone (s->target is not looked at):
 * every input checked, as raster.h says, then drawn.
 */
int image_draw(struct raster_ctx *ctx, struct raster_surface *s,
	       const struct raster_sampler *sampler, const struct raster_point q[4],
	       const struct raster_style *style);

#endif
