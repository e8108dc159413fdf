/* SPDX-License-Identifier: MIT */
/* The line dispatch's entry points (line.c), for draw.c. */
#ifndef RASTER_LINE_H
#define RASTER_LINE_H

#include <stddef.h>

#include "raster.h"

/*
 * raster_draw_line and raster_draw_lines on s's pixels alone (s->target
 * is not looked at): every input checked, as raster.h says, then drawn.
 */
int line_draw(struct raster_ctx *ctx, struct raster_surface *s, struct raster_point a,
	      struct raster_point b, const struct raster_style *style);
int line_draw_many(struct raster_ctx *ctx, struct raster_surface *s,
		   const struct raster_point *ends, size_t count, const struct raster_style *style);

#endif
