/* SPDX-License-Identifier: MIT */
/*
 * How time grows with the work: one polygon drawn with more and more
 * vertices at a fixed size, and with a fixed 100 vertices at a growing size.
 * The work should be edges plus covered pixels, so the time beyond the
 * series' first point should grow with an exponent (log-log slope) of at
 * most about 1 against vertex count and against covered area: 1 where that
 * term dominates, less where per-row or per-call costs still show.
 *
 * The polygon is a ring of n points around the canvas centre with the radius
 * alternating between r and r - d (concave at every other vertex, never the
 * convex fast path), semi-opaque so every pixel is blended.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "canvas.h"
#include "timing.h"

#define WIDTH 1920
#define HEIGHT 1080
#define PI 3.14159265358979323846
#define MAX_REPS 64
#define MAX_POINTS 16
#define MAX_VERTICES 1000000
#define COLOUR 0x80e05020u

struct series {
	const char *name;
	unsigned npoints;
	double x[MAX_POINTS], ms[MAX_POINTS];
};

static void make_ring(struct raster_point *p, uint32_t n, double r, double d)
{
	for (uint32_t i = 0; i < n; i++) {
		double a = 2 * PI * i / n, k = i % 2 ? r - d : r;

		p[i] = (struct raster_point){WIDTH / 2.0 + k * cos(a), HEIGHT / 2.0 + k * sin(a)};
	}
}

static double ring_area(const struct raster_point *p, uint32_t n)
{
	double a = 0;

	for (uint32_t i = 0, j = n - 1; i < n; j = i++)
		a += p[j].x * p[i].y - p[i].x * p[j].y;
	return fabs(a) / 2;
}

/* Append the median time of drawing p to se; the untimed first draw grows scratch. */
static int time_polygon(struct raster_ctx *ctx, struct raster_surface *s,
			const struct raster_point *p, uint32_t n, const struct raster_style *st,
			unsigned reps, struct series *se)
{
	double t[MAX_REPS], t0;
	int err = raster_fill_polygon(ctx, s, p, &n, 1, st);

	if (err)
		return err;
	for (unsigned i = 0; i < reps; i++) {
		canvas_zero(s);
		t0 = timing_now_ms();
		raster_fill_polygon(ctx, s, p, &n, 1, st);
		t[i] = timing_now_ms() - t0;
	}
	se->ms[se->npoints++] = timing_median(t, reps);
	return 0;
}

double scaling_slope(const double *x, const double *ms, unsigned npoints, unsigned *from)
{
	double sx = 0, sy = 0, sxx = 0, sxy = 0, t0 = ms[0];
	unsigned n = 0;

	*from = npoints;
	for (unsigned i = 1; i < npoints; i++) {
		double lx, ly;

		if (ms[i] < 1.5 * t0)
			continue;
		*from = *from < i ? *from : i;
		lx = log(x[i]);
		ly = log(ms[i] - t0);
		sx += lx;
		sy += ly;
		sxx += lx * lx;
		sxy += lx * ly;
		n++;
	}
	return n < 2 ? NAN : (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

static void report_slope(const struct series *se, const char *mode)
{
	unsigned from;
	double slope = scaling_slope(se->x, se->ms, se->npoints, &from);

	if (isnan(slope)) {
		printf("scaling series=%s mode=%s slope=n/a (time hardly grows)\n", se->name, mode);
		return;
	}
	printf("scaling series=%s mode=%s slope=%.3f fit_from=%.0f fit_to=%.0f "
	       "target=slope<=1.2 pass=%s\n",
	       se->name, mode, slope, se->x[from], se->x[se->npoints - 1],
	       slope <= 1.2 ? "yes" : "no");
}

static void report_point(const struct series *se, const char *mode, uint32_t n, double area)
{
	printf("scaling series=%s mode=%s vertices=%u area=%.0f ms=%.4f\n", se->name, mode, n, area,
	       se->ms[se->npoints - 1]);
}

/* Vertex counts 10, 30, 100 ... 1,000,000 around a ring of radius 200. */
static int series_vertices(struct raster_ctx *ctx, struct raster_surface *s,
			   const struct raster_style *st, const char *mode, struct raster_point *p,
			   unsigned reps)
{
	struct series se = {"vertices", 0, {0}, {0}};
	int err;

	for (uint32_t n = 10; n <= MAX_VERTICES && se.npoints < MAX_POINTS;) {
		make_ring(p, n, 200, 0.5);
		se.x[se.npoints] = n;
		err = time_polygon(ctx, s, p, n, st, reps, &se);
		if (err)
			return err;
		report_point(&se, mode, n, ring_area(p, n));
		n = se.npoints % 2 ? n * 3 : n / 3 * 10;
	}
	report_slope(&se, mode);
	return 0;
}

/* 100 vertices, radius 4 to 512 px: covered area grows 16384-fold. */
static int series_area(struct raster_ctx *ctx, struct raster_surface *s,
		       const struct raster_style *st, const char *mode, struct raster_point *p,
		       unsigned reps)
{
	struct series se = {"area", 0, {0}, {0}};
	int err;

	for (double r = 4; r <= 512; r *= 2) {
		make_ring(p, 100, r, 0.1 * r);
		se.x[se.npoints] = ring_area(p, 100);
		err = time_polygon(ctx, s, p, 100, st, reps, &se);
		if (err)
			return err;
		report_point(&se, mode, 100, se.x[se.npoints - 1]);
	}
	report_slope(&se, mode);
	return 0;
}

int bench_scaling(const struct bench_opts *o)
{
	static const enum raster_aa aa[] = {RASTER_AA_EXACT, RASTER_AA_NONE};
	struct raster_point *p = malloc(MAX_VERTICES * sizeof(*p));
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_style st = raster_style_default();
	unsigned reps = o->reps > MAX_REPS ? MAX_REPS : o->reps < 1 ? 1 : o->reps;
	struct raster_surface s;
	int err = canvas_init(&s, WIDTH, HEIGHT);

	if (!p || !ctx)
		err = -ENOMEM;
	st.color = COLOUR;
	printf("# scaling: one polygon on %dx%d, ms = median CPU ms of %u\n", WIDTH, HEIGHT, reps);
	for (size_t m = 0; m < sizeof(aa) / sizeof(aa[0]) && !err; m++) {
		const char *mode = aa[m] == RASTER_AA_NONE ? "none" : "exact";

		st.aa = aa[m];
		err = series_vertices(ctx, &s, &st, mode, p, reps);
		if (!err)
			err = series_area(ctx, &s, &st, mode, p, reps);
	}
	canvas_finish(&s);
	raster_ctx_destroy(ctx);
	free(p);
	return err;
}
