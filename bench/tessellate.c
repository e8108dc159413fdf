/* SPDX-License-Identifier: MIT */
/*
 * The tessellation: the bench's star and polygon scenes filled with the
 * tessellate method against the scanline method (time, and the triangles
 * raster_tessellate makes of them), then raster_tessellate's time and
 * triangle count against vertex count, n = 100 ... 100,000, for a star (a
 * ring of n points whose radius alternates) and a random simple polygon
 * (random radii at increasing angles). The sweep is O(n log n) for these
 * (no crossings): target slope <= 1.3. The quick run stops at 10,000.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "canvas.h"
#include "scene.h"
#include "timing.h"

#define WIDTH 1920
#define HEIGHT 1080
#define PI 3.14159265358979323846
#define MAX_REPS 64
#define MAX_POINTS 8
#define MAX_VERTICES 100000
#define COLOUR 0x80e05020u

/* Median ms of filling every shape of sc with st; the first, untimed run grows scratch. */
static double time_scene(struct raster_ctx *ctx, struct raster_surface *s, const struct scene *sc,
			 const struct raster_style *st, unsigned reps, int *err)
{
	double t[MAX_REPS];

	for (unsigned r = 0; r <= reps && !*err; r++) {
		double t0;

		canvas_zero(s);
		t0 = timing_now_ms();
		for (uint32_t i = 0; i < sc->nshapes && !*err; i++) {
			uint32_t n = scene_npoints(sc, i);

			*err = raster_fill_polygon(ctx, s, scene_points(sc, i), &n, 1, st);
		}
		if (r)
			t[r - 1] = timing_now_ms() - t0;
	}
	return *err ? NAN : timing_median(t, reps);
}

static size_t scene_triangles(struct raster_ctx *ctx, const struct scene *sc, int *err)
{
	size_t total = 0, n;
	const struct raster_triangle *t;

	for (uint32_t i = 0; i < sc->nshapes && !*err; i++) {
		uint32_t k = scene_npoints(sc, i);

		*err = raster_tessellate(ctx, scene_points(sc, i), &k, 1, sc->rule, &t, &n);
		total += n;
	}
	return total;
}

static int bench_scenes(struct raster_ctx *ctx, struct raster_surface *s, unsigned reps)
{
	static const struct { enum scene_id id; uint32_t count; } scenes[] = {
		{ SCENE_STARS, 1000 }, { SCENE_POLYGONS, 100 } };
	static const enum raster_aa aa[] = { RASTER_AA_EXACT, RASTER_AA_NONE };
	int err = 0;

	for (size_t i = 0; i < 2 && !err; i++) {
		struct scene *sc = scene_create(scenes[i].id, scenes[i].count, WIDTH, HEIGHT, 1);
		size_t tris;

		if (!sc)
			return -ENOMEM;
		tris = scene_triangles(ctx, sc, &err);
		for (size_t m = 0; m < 2 && !err; m++) {
			struct raster_style st = raster_style_default();
			double scan, tess;

			st.color = COLOUR;
			st.aa = aa[m];
			st.rule = sc->rule;
			scan = time_scene(ctx, s, sc, &st, reps, &err);
			st.method = RASTER_METHOD_TESSELLATE;
			tess = time_scene(ctx, s, sc, &st, reps, &err);
			printf("tessellate scene=%s shapes=%u mode=%s scanline_ms=%.3f tessellate_ms=%.3f "
			       "ratio=%.2f triangles=%zu\n",
			       scene_name(scenes[i].id), sc->nshapes, aa[m] == RASTER_AA_NONE ? "none" : "exact",
			       scan, tess, tess / scan, tris);
		}
		scene_destroy(sc);
	}
	return err;
}

static uint64_t rng = 0x2545f4914f6cdd1du;

static double rnd(void)
{
	rng ^= rng >> 12, rng ^= rng << 25, rng ^= rng >> 27;
	return (double)((rng * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}

/* n points at increasing angles: radius alternating 400 / 200 (star) or random in 100 .. 500. */
static void make_shape(struct raster_point *p, uint32_t n, bool star)
{
	for (uint32_t i = 0; i < n; i++) {
		double a = 2 * PI * i / n, r = star ? (i % 2 ? 200 : 400) : 100 + 400 * rnd();

		p[i] = (struct raster_point){ WIDTH / 2.0 + r * cos(a), HEIGHT / 2.0 + r * sin(a) };
	}
}

static int series(struct raster_ctx *ctx, struct raster_point *p, bool star, uint32_t max,
		  unsigned reps)
{
	const char *name = star ? "star" : "random";
	double x[MAX_POINTS], ms[MAX_POINTS], t[MAX_REPS];
	unsigned k = 0, from;
	int err = 0;

	for (uint32_t n = 100; n <= max && !err; n = k % 2 ? n * 3 : n / 3 * 10) {
		const struct raster_triangle *tri;
		size_t count = 0;

		make_shape(p, n, star);
		for (unsigned r = 0; r <= reps && !err; r++) {
			double t0 = timing_now_ms();

			err = raster_tessellate(ctx, p, &n, 1, RASTER_FILL_NONZERO, &tri, &count);
			if (r)
				t[r - 1] = timing_now_ms() - t0;
		}
		if (err)
			break;
		x[k] = n;
		ms[k] = timing_median(t, reps);
		printf("tessellate series=%s vertices=%u ms=%.4f triangles=%zu per_vertex=%.2f\n", name,
		       n, ms[k], count, (double)count / n);
		k++;
	}

	double slope = scaling_slope(x, ms, k, &from);

	if (isnan(slope))
		printf("tessellate series=%s slope=n/a (time hardly grows)\n", name);
	else
		printf("tessellate series=%s slope=%.3f fit_from=%.0f fit_to=%.0f target=slope<=1.3 "
		       "pass=%s\n", name, slope, x[from], x[k - 1], slope <= 1.3 ? "yes" : "no");
	return err;
}

int bench_tessellate(const struct bench_opts *o)
{
	struct raster_point *p = malloc(MAX_VERTICES * sizeof(*p));
	struct raster_ctx *ctx = raster_ctx_create();
	unsigned reps = o->reps > MAX_REPS ? MAX_REPS : o->reps < 1 ? 1 : o->reps;
	struct raster_surface s;
	int err = canvas_init(&s, WIDTH, HEIGHT);

	if (!p || !ctx)
		err = err ? err : -ENOMEM;
	printf("# tessellate: on %dx%d, ms = median CPU ms of %u\n", WIDTH, HEIGHT, reps);
	if (!err)
		err = bench_scenes(ctx, &s, reps);
	for (int star = 1; star >= 0 && !err; star--)
		err = series(ctx, p, star, o->quick ? MAX_VERTICES / 10 : MAX_VERTICES, reps);
	canvas_finish(&s);
	raster_ctx_destroy(ctx);
	free(p);
	return err;
}
