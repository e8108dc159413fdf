/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>

#include "rng.h"
#include "scene.h"

#define PI 3.14159265358979323846

/* A random point at least margin px inside the canvas (or its centre). */
static struct raster_point rng_centre(struct rng *r, const struct scene *sc, double margin)
{
	double mx = fmin(margin, sc->width / 2.0);
	double my = fmin(margin, sc->height / 2.0);

	return (struct raster_point){rng_range(r, mx, sc->width - mx),
				     rng_range(r, my, sc->height - my)};
}

static struct raster_point polar(struct raster_point c, double radius, double angle)
{
	return (struct raster_point){c.x + radius * cos(angle), c.y + radius * sin(angle)};
}

static void gen_triangle(struct rng *r, const struct scene *sc, struct raster_point *p)
{
	struct raster_point c = rng_centre(r, sc, 15);
	double a = rng_range(r, 0, 2 * PI);

	for (int i = 0; i < 3; i++)
		p[i] = polar(c, rng_range(r, 8, 14), a + i * 2 * PI / 3 + rng_range(r, -0.4, 0.4));
}

static void gen_star(struct rng *r, const struct scene *sc, struct raster_point *p)
{
	double outer = rng_range(r, 45, 55);
	struct raster_point c = rng_centre(r, sc, outer);
	double a = rng_range(r, 0, 2 * PI);

	for (int i = 0; i < 20; i++)
		p[i] = polar(c, i % 2 ? 0.4 * outer : outer, a + i * PI / 10);
}

static void gen_sliver(struct rng *r, const struct scene *sc, struct raster_point *p)
{
	double len = rng_range(r, 100, 200);
	struct raster_point c = rng_centre(r, sc, len / 2 + 1);
	double a = rng_range(r, 0, 2 * PI);
	double w = rng_range(r, 0.02, 0.5);

	p[0] = polar(c, len / 2, a);
	p[1] = polar(c, len / 2, a + PI);
	p[2] = polar(c, w, a + PI / 2);
}

/* Radii and angles chosen so the polygon stays simple and spans the canvas. */
static void gen_polygon(struct rng *r, const struct scene *sc, struct raster_point *p)
{
	double cx = sc->width / 2.0, cy = sc->height / 2.0;

	for (int i = 0; i < 100; i++) {
		double a = (i + rng_range(r, 0.05, 0.95)) * 2 * PI / 100;
		double k = rng_range(r, 0.1, 0.999);

		p[i].x = cx + k * cx * cos(a);
		p[i].y = cy + k * cy * sin(a);
	}
}

static void gen_line(struct rng *r, const struct scene *sc, struct raster_point *p)
{
	double len = rng_range(r, 90, 110);
	struct raster_point c = rng_centre(r, sc, len / 2 + 1);
	double a = rng_range(r, 0, 2 * PI);

	p[0] = polar(c, len / 2, a);
	p[1] = polar(c, len / 2, a + PI);
}

struct scene_kind {
	const char *name;
	uint32_t npoints;
	enum raster_fill_rule rule;
	void (*gen)(struct rng *r, const struct scene *sc, struct raster_point *p);
};

static const struct scene_kind kinds[SCENE_COUNT] = {
	[SCENE_TRIANGLES] = {"triangles", 3, RASTER_FILL_NONZERO, gen_triangle},
	[SCENE_STARS] = {"stars", 20, RASTER_FILL_EVEN_ODD, gen_star},
	[SCENE_SLIVERS] = {"slivers", 3, RASTER_FILL_NONZERO, gen_sliver},
	[SCENE_POLYGONS] = {"polygons", 100, RASTER_FILL_NONZERO, gen_polygon},
	[SCENE_LINES] = {"lines", 2, RASTER_FILL_NONZERO, gen_line},
};

const struct scene_workload scene_compare[SCENE_COMPARE_COUNT] = {
	{SCENE_LINES, 10000},
	{SCENE_TRIANGLES, 10000},
	{SCENE_STARS, 1000},
	{SCENE_POLYGONS, 100},
};

const char *scene_name(enum scene_id id)
{
	return kinds[id].name;
}

struct scene *scene_create(enum scene_id id, uint32_t count, int32_t width, int32_t height,
			   uint64_t seed)
{
	const struct scene_kind *k = &kinds[id];
	struct scene *sc = calloc(1, sizeof(*sc));
	struct rng r = {seed ^ ((uint64_t)id << 56)};

	if (!sc)
		return NULL;
	*sc = (struct scene){id, k->rule, width, height, count, NULL, NULL};
	sc->first = malloc((count + 1) * sizeof(*sc->first));
	sc->pts = malloc((size_t)count * k->npoints * sizeof(*sc->pts));
	if (!sc->first || !sc->pts) {
		scene_destroy(sc);
		return NULL;
	}
	for (uint32_t i = 0; i <= count; i++)
		sc->first[i] = i * k->npoints;
	for (uint32_t i = 0; i < count; i++)
		k->gen(&r, sc, sc->pts + sc->first[i]);
	return sc;
}

void scene_destroy(struct scene *sc)
{
	if (!sc)
		return;
	free(sc->first);
	free(sc->pts);
	free(sc);
}

struct raster_rect scene_bounds(const struct scene *sc, uint32_t i, int32_t pad)
{
	const struct raster_point *p = scene_points(sc, i);
	double x0 = p[0].x, y0 = p[0].y, x1 = p[0].x, y1 = p[0].y;

	for (uint32_t j = 1; j < scene_npoints(sc, i); j++) {
		x0 = fmin(x0, p[j].x);
		y0 = fmin(y0, p[j].y);
		x1 = fmax(x1, p[j].x);
		y1 = fmax(y1, p[j].y);
	}
	return (struct raster_rect){(int32_t)floor(x0) - pad, (int32_t)floor(y0) - pad,
				    (int32_t)ceil(x1) + pad, (int32_t)ceil(y1) + pad};
}
