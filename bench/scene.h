/* SPDX-License-Identifier: MIT */
/*
 * The benchmark's scenes: deterministic sets of shapes, the same for our
 * rasterizer, the oracle and cairo; our rasterizer draws a scene's
 * polygons by raster_fill_polygons, as the daemon draws a POLYGONS
 * request, and its lines one call each (draw.h).
 *
 *  triangles  random triangles with sides of about 20 px
 *  stars      concave 10-point stars (20 vertices, outer radius about 50,
 *             inner 20), filled even-odd
 *  slivers    triangles 100-200 px long and 0.02-0.5 px wide
 *  polygons   simple 100-vertex polygons (random radii around the canvas
 *             centre, angles in order) spanning the whole canvas
 *  lines      segments of about 100 px at random angles
 *
 * Every shape lies inside the canvas.
 */
#ifndef BENCH_SCENE_H
#define BENCH_SCENE_H

#include <stdint.h>

#include "raster.h"

enum scene_id {
	SCENE_TRIANGLES,
	SCENE_STARS,
	SCENE_SLIVERS,
	SCENE_POLYGONS,
	SCENE_LINES,
	SCENE_COUNT
};

/* The compare scenes: each kind and its shape count, in the bench's order. */
struct scene_workload {
	enum scene_id id;
	uint32_t count;
};

#define SCENE_COMPARE_COUNT 4
extern const struct scene_workload scene_compare[SCENE_COMPARE_COUNT];

struct scene {
	enum scene_id id;
	enum raster_fill_rule rule;
	int32_t width, height; /* the canvas the shapes were placed in */
	uint32_t nshapes;
	uint32_t *first; /* shape i is pts[first[i] .. first[i + 1]) */
	struct raster_point *pts;
};

/*
 * Create count shapes of kind id inside a width x height canvas (at least
 * 8 x 8), the same ones for the same seed. NULL on allocation failure.
 */
struct scene *scene_create(enum scene_id id, uint32_t count, int32_t width, int32_t height,
			   uint64_t seed);
void scene_destroy(struct scene *sc); /* NULL-safe */

const char *scene_name(enum scene_id id);

/* Number of points of shape i. */
static inline uint32_t scene_npoints(const struct scene *sc, uint32_t i)
{
	return sc->first[i + 1] - sc->first[i];
}

static inline const struct raster_point *scene_points(const struct scene *sc, uint32_t i)
{
	return sc->pts + sc->first[i];
}

/* Smallest integer rectangle holding shape i, grown by pad pixels each side. */
struct raster_rect scene_bounds(const struct scene *sc, uint32_t i, int32_t pad);

#endif
