/* SPDX-License-Identifier: MIT */
/*
 * Segments cut to a box and their directions (line_cut.c), for the code
 * that offsets segments into outlines: the antialiased hairline and the
 * stroker. Points are finite.
 */
#ifndef RASTER_LINE_CUT_H
#define RASTER_LINE_CUT_H

#include <stdbool.h>

#include "raster.h"

/*
 * Cut a -> b to the box [x0, x1] x [y0, y1] (a box near the surface, within
 * +-2^31 px): false when nothing of it lies inside; the ends inside are
 * left as they are. Exact to 1/512 px whatever the endpoints. When an
 * endpoint lies beyond 2^26 px the box is first widened to whole pixels.
 */
bool line_cut(struct raster_point *a, struct raster_point *b, double x0, double y0, double x1,
	      double y1);

/*
 * Unit direction of a -> b without overflow for any finite points; false
 * when they are equal (or too close for a direction).
 */
bool line_direction(struct raster_point a, struct raster_point b, struct raster_point *d);

#endif
