/* SPDX-License-Identifier: MIT */
/* The stroker's entry points (stroke.c): for the line dispatch, and checked for draw.c. */
#ifndef RASTER_STROKE_H
#define RASTER_STROKE_H

#include <stdbool.h>
#include <stdint.h>

#include "raster.h"

/*
 * raster_stroke_polyline on input already checked: a ctx, a checked
 * surface and style, count finite points.
 */
int stroke_polyline(struct raster_ctx *ctx, struct raster_surface *s,
		    const struct raster_point *pts, uint32_t count, bool closed,
		    const struct raster_style *style);

/*
 * raster_stroke_polyline on s's pixels alone (s->target is not looked
 * at): every input checked, as raster.h says, then stroke_polyline.
 */
int stroke_draw(struct raster_ctx *ctx, struct raster_surface *s, const struct raster_point *pts,
		uint32_t count, bool closed, const struct raster_style *style);

#endif
