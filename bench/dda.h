/* SPDX-License-Identifier: MIT */
/*
 * The classic floating-point DDA line, the benchmark's point of comparison
 * for raster_draw_line's exact Bresenham: aliased, one pixel per column of
 * the major axis between the endpoints like raster.h's definition, but the
 * minor coordinate is accumulated in double, so rounding drifts along the
 * line and ties fall either way.
 */
#ifndef BENCH_DDA_H
#define BENCH_DDA_H

#include <stdint.h>

#include "raster.h"

/* Draw a -> b in argb (0xAARRGGBB, SRC_OVER) inside s->clip; non-finite input draws nothing. */
void dda_line(struct raster_surface *s, double x0, double y0, double x1, double y1, uint32_t argb);

#endif
