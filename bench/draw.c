/* SPDX-License-Identifier: MIT */
#include "dda.h"
#include "draw.h"

int draw_shape(struct raster_ctx *ctx, struct raster_surface *s, const struct scene *sc, uint32_t i,
	       const struct raster_style *style)
{
	const struct raster_point *p = scene_points(sc, i);
	uint32_t n = scene_npoints(sc, i);
	struct raster_style st = *style;

	if (sc->id == SCENE_LINES)
		return raster_draw_line(ctx, s, p[0], p[1], &st);
	st.rule = sc->rule;
	return raster_fill_polygon(ctx, s, p, &n, 1, &st);
}

/* The most polygons of a scene drawn by one call (the daemon draws a POLYGONS request by one). */
#define DRAW_BATCH 256

int draw_scene(struct raster_ctx *ctx, struct raster_surface *s, const struct scene *sc,
	       const struct raster_style *style)
{
	struct raster_style st = *style;
	uint32_t counts[DRAW_BATCH];

	for (uint32_t i = 0; sc->id == SCENE_LINES && i < sc->nshapes; i++) {
		int err = draw_shape(ctx, s, sc, i, style);

		if (err)
			return err;
	}
	st.rule = sc->rule;
	for (uint32_t i = 0; sc->id != SCENE_LINES && i < sc->nshapes; i += DRAW_BATCH) {
		uint32_t n = sc->nshapes - i < DRAW_BATCH ? sc->nshapes - i : DRAW_BATCH;
		int err;

		for (uint32_t k = 0; k < n; k++)
			counts[k] = scene_npoints(sc, i + k);
		err = raster_fill_polygons(ctx, s, scene_points(sc, i), counts, n, &st, NULL);
		if (err)
			return err;
	}
	return 0;
}

void draw_scene_dda(struct raster_surface *s, const struct scene *sc, uint32_t argb)
{
	for (uint32_t i = 0; i < sc->nshapes; i++) {
		const struct raster_point *p = scene_points(sc, i);

		dda_line(s, p[0].x, p[0].y, p[1].x, p[1].y, argb);
	}
}
