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

/* raster_draw_lines16 on s's pixels alone, checked as raster.h says. */
int line_draw_many16(struct raster_ctx *ctx, struct raster_surface *s,
		     const struct raster_point16 *ends, size_t count,
		     const struct raster_style *style);

/*
 * 2 count ends as doubles in ctx's scratch, or NULL with *err -EINVAL (no
 * ctx), -ENOMEM or -E2BIG.
 */
struct raster_point *line_widen16(struct raster_ctx *ctx, const struct raster_point16 *ends,
				  size_t count, int *err);

#endif
