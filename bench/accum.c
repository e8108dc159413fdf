/* SPDX-License-Identifier: MIT */
/*
 * Temporal antialiasing across frames through the accumulation buffer:
 * the stars scene drawn K times aliased (RASTER_AA_NONE), each frame
 * shifted by a point of Hammersley's (0, 2)-net over the pixel (the client
 * moves the coordinates), every frame added into a float buffer with
 * weight 1/K (raster_accum ACCUM) and the mean returned once, for K = 1 ..
 * 64; and the same scene drawn once with exact coverage beside it.
 *
 * ms is the median CPU time of the whole 1920x1080 frame: K times clearing,
 * moving the points, drawing and accumulating, then the return. Errors as
 * the accuracy part's: the first stars each alone in a window of its
 * bounding box, against the oracle's exact area coverage, rms and mean
 * over the windows' pixels and channels, max the largest, in 1/255.
 * Written as accuracy lines (scene temporal_aa, mode K1 .. K64, exact) and
 * as rows of the accuracy CSV and plot.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "canvas.h"
#include "draw.h"
#include "scene.h"
#include "timing.h"
#include "tests/oracle/oracle.h"

#define WIDTH 1920
#define HEIGHT 1080
#define SEED 1
#define PAD 2
#define MAX_REPS 64
#define KMAX 64

/* Point i of the K-point net, as the offset of the shapes from their place: x, y in (-1/2, 1/2). */
static struct raster_point net_offset(uint32_t i, uint32_t k)
{
	uint32_t r = 0;

	for (uint32_t b = 1, v = i; b < k; b <<= 1, v >>= 1)
		r = r << 1 | (v & 1);
	return (struct raster_point){(i + 0.5) / k - 0.5, (r + 0.5) / k - 0.5};
}

/* One picture of sc into s: K jittered aliased frames averaged (k > 0), or exact coverage (k 0). */
static int render(struct raster_ctx *ctx, struct raster_surface *s, struct raster_accum *acc,
		  const struct scene *sc, struct scene *moved, uint32_t k)
{
	struct raster_style st = raster_style_default();
	size_t npts = sc->first[sc->nshapes];
	int err = 0;

	canvas_zero(s);
	if (!k)
		return draw_scene(ctx, s, sc, &st);
	st.aa = RASTER_AA_NONE;
	for (uint32_t i = 0; i < k && !err; i++) {
		struct raster_point d = net_offset(i, k);

		for (size_t j = 0; j < npts; j++)
			moved->pts[j] =
				(struct raster_point){sc->pts[j].x + d.x, sc->pts[j].y + d.y};
		canvas_zero(s);
		err = draw_scene(ctx, s, moved, &st);
		if (!err)
			err = raster_accum(acc, s, i ? RASTER_ACCUM_ACCUM : RASTER_ACCUM_LOAD,
					   1.0f / (float)k, NULL);
	}
	return err ? err : raster_accum(acc, s, RASTER_ACCUM_RETURN, 1, NULL);
}

/* A scene's copy for its moved points: the same shapes, points of its own. */
static int scene_copy(struct scene *to, const struct scene *from)
{
	size_t npts = from->first[from->nshapes];

	*to = *from;
	to->pts = malloc(npts * sizeof(*to->pts));
	if (!to->pts)
		return -ENOMEM;
	memcpy(to->pts, from->pts, npts * sizeof(*to->pts));
	return 0;
}

struct taa_errors {
	double sumsq, sum, max;
	uint64_t values;
};

/* The error of shape i of sc rendered alone in its window with k frames. */
static int shape_error(struct raster_ctx *ctx, const struct scene *sc, uint32_t i, uint32_t k,
		       struct taa_errors *e)
{
	struct raster_rect r = scene_bounds(sc, i, PAD);
	int32_t w = r.x1 - r.x0, h = r.y1 - r.y0;
	uint32_t n = scene_npoints(sc, i), first[2] = {0, n};
	struct scene one = {sc->id, sc->rule, w, h, 1, first, NULL}, moved;
	struct raster_surface win;
	struct oracle_image *cov = oracle_image_create(w, h);
	struct oracle_pt *o = malloc(n * sizeof(*o));
	float *rgba = malloc(4 * sizeof(float) * (size_t)w * (size_t)h);
	struct raster_accum acc = {rgba, w, h, 4 * w};
	int err = canvas_init(&win, w, h);

	one.pts = malloc(n * sizeof(*one.pts));
	if (err || !cov || !o || !rgba || !one.pts)
		err = -ENOMEM;
	for (uint32_t j = 0; !err && j < n; j++) {
		one.pts[j] = (struct raster_point){scene_points(sc, i)[j].x - r.x0,
						   scene_points(sc, i)[j].y - r.y0};
		o[j] = (struct oracle_pt){one.pts[j].x, one.pts[j].y};
	}
	if (!err)
		err = oracle_area(cov, o, &n, 1);
	if (!err && !(err = scene_copy(&moved, &one))) {
		err = render(ctx, &win, &acc, &one, &moved, k);
		free(moved.pts);
	}
	for (int32_t y = 0; !err && y < h; y++) {
		for (int32_t x = 0; x < w; x++) {
			uint32_t p = win.pixels[(size_t)y * win.stride + x];

			for (int c = 0; c < 32; c += 8) {
				double d = fabs((double)(p >> c & 255) - 255 * cov->cov[y * w + x]);

				e->sumsq += d * d;
				e->sum += d;
				e->max = fmax(e->max, d);
				e->values++;
			}
		}
	}
	free(one.pts);
	free(o);
	free(rgba);
	oracle_image_destroy(cov);
	canvas_finish(&win);
	return err;
}

static int time_render(struct raster_ctx *ctx, struct raster_surface *s, struct raster_accum *acc,
		       const struct scene *sc, struct scene *moved, uint32_t k, unsigned reps,
		       double *ms)
{
	double t[MAX_REPS];
	unsigned n = 0;
	int err = 0;

	reps = reps > MAX_REPS ? MAX_REPS : reps < 1 ? 1 : reps;
	for (; n < reps && !err; n++) {
		double t0 = timing_now_ms();

		err = render(ctx, s, acc, sc, moved, k);
		t[n] = timing_now_ms() - t0;
	}
	*ms = timing_median(t, n);
	return err;
}

static int accum_rows(struct raster_ctx *ctx, const struct scene *sc, uint32_t sampled,
		      const struct bench_opts *o, FILE *csv)
{
	struct raster_surface s;
	float *rgba = malloc(4 * sizeof(float) * WIDTH * HEIGHT);
	struct raster_accum acc = {rgba, WIDTH, HEIGHT, 4 * WIDTH};
	struct scene moved = {0};
	int err = canvas_init(&s, WIDTH, HEIGHT);

	if (err || !rgba || scene_copy(&moved, sc))
		err = -ENOMEM;
	for (uint32_t k = 0; !err && k <= KMAX; k = k ? 2 * k : 1) {
		struct taa_errors e = {0, 0, 0, 0};
		char mode[16];
		double ms;

		err = time_render(ctx, &s, &acc, sc, &moved, k,
				  k > 16 ? (o->reps + 1) / 2 : o->reps, &ms);
		for (uint32_t i = 0; !err && i < sampled; i++)
			err = shape_error(ctx, sc, i, k, &e);
		if (err)
			break;
		snprintf(mode, sizeof(mode), k ? "K%u" : "exact", k);

		double rms = sqrt(e.sumsq / (double)e.values), mean = e.sum / (double)e.values;

		printf("accuracy scene=temporal_aa mode=%s frames=%u shapes=%u ms=%.3f rms=%.4f "
		       "mean=%.4f max=%.3f err_shapes=%u\n",
		       mode, k ? k : 1, sc->nshapes, ms, rms, mean, e.max, sampled);
		if (csv)
			fprintf(csv, "temporal_aa,%s,%.6f,%.6f,%.6f,0\n", mode, ms, rms, e.max);
	}
	free(moved.pts);
	free(rgba);
	canvas_finish(&s);
	return err;
}

int bench_accum(const struct bench_opts *o)
{
	struct raster_ctx *ctx = raster_ctx_create();
	struct scene *sc = scene_create(SCENE_STARS, o->quick ? 200 : 1000, WIDTH, HEIGHT, SEED);
	FILE *csv = accuracy_csv_open(o->csv, false);
	int err = ctx && sc ? 0 : -ENOMEM;

	if (o->csv && !csv)
		err = -errno;
	printf("# accuracy: temporal_aa = the stars drawn K times aliased at a net's sub-pixel "
	       "offsets, averaged in a float accumulation buffer; ms per %dx%d frame, errors in "
	       "1/255 against exact coverage\n",
	       WIDTH, HEIGHT);
	if (!err)
		err = accum_rows(ctx, sc, o->quick ? 10 : 40, o, csv);
	if (csv)
		fclose(csv);
	scene_destroy(sc);
	raster_ctx_destroy(ctx);
	return err;
}
