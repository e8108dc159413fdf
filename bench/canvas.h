/* SPDX-License-Identifier: MIT */
/*
 * Pixel memory for the bench's surfaces: 64-byte aligned, stride equal to
 * the width, which is also what cairo's image backend wants for ARGB32, so
 * cairo can draw into the same kind of memory.
 */
#ifndef BENCH_CANVAS_H
#define BENCH_CANVAS_H

#include "raster.h"

/* Allocate a width x height surface cleared to 0, clip = all. 0 or -ENOMEM. */
int canvas_init(struct raster_surface *s, int32_t width, int32_t height);
void canvas_finish(struct raster_surface *s);

/* Set every pixel to 0 (transparent black) and the clip to the whole surface. */
void canvas_zero(struct raster_surface *s);

/*
 * The mean absolute difference of every channel of two pictures of the
 * same size, in 1/255; the largest into *max unless max is NULL.
 */
double canvas_diff(const struct raster_surface *a, const struct raster_surface *b, double *max);

#endif
