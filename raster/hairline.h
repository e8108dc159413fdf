/* SPDX-License-Identifier: MIT */
/*
 * The aliased hairline of raster.h's definition (hairline.c), for the line
 * dispatch and the stroker. Input is already checked: a checked surface,
 * finite points; argb is 0xAARRGGBB, not premultiplied, blended with op.
 */
#ifndef RASTER_HAIRLINE_H
#define RASTER_HAIRLINE_H

#include <stddef.h>
#include <stdint.h>

#include "raster.h"

/* The line a -> b inside the clip. */
void hairline_draw(struct raster_surface *s, struct raster_point a, struct raster_point b,
		   uint32_t argb, enum raster_blend op);

struct target_frags;

/*
 * The line a -> b inside the clip, its pixels handed to f (target.h) in
 * place of the blend: s is f's surface.
 */
void hairline_draw_frags(struct raster_surface *s, struct raster_point a, struct raster_point b,
			 const struct target_frags *f);

/* count lines ends[2i] -> ends[2i + 1], in order; cheaper per line than one call each. */
void hairline_draw_lines(struct raster_surface *s, const struct raster_point *ends, size_t count,
			 uint32_t argb, enum raster_blend op);

/* The same of integer ends: exactly the lines of those values as doubles. */
void hairline_draw_lines16(struct raster_surface *s, const struct raster_point16 *ends,
			   size_t count, uint32_t argb, enum raster_blend op);

#endif
