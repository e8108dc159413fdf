/* SPDX-License-Identifier: MIT */
/* Drawing a scene with our rasterizer, as a client would. */
#ifndef BENCH_DRAW_H
#define BENCH_DRAW_H

#include "raster.h"
#include "scene.h"

/*
 * Shape i of sc: a polygon through raster_fill_polygon with the scene's fill
 * rule, or a line through raster_draw_line. style->rule is ignored.
 */
int draw_shape(struct raster_ctx *ctx, struct raster_surface *s, const struct scene *sc, uint32_t i,
	       const struct raster_style *style);

/*
 * Every shape of sc; the first error stops it. Polygons by
 * raster_fill_polygons, up to 256 a call, as the daemon draws a POLYGONS
 * request (pixels equal to draw_shape's one by one); lines one by one.
 */
int draw_scene(struct raster_ctx *ctx, struct raster_surface *s, const struct scene *sc,
	       const struct raster_style *style);

/* Every line of a line scene with the floating-point DDA of bench/dda.h. */
void draw_scene_dda(struct raster_surface *s, const struct scene *sc, uint32_t argb);

#endif
