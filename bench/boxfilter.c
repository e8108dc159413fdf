/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "boxfilter.h"

/* The texels one pixel's footprint overlaps along one axis and their weights. */
struct taps {
	int32_t *first; /* per pixel: its first tap in index and weight */
	int32_t *index; /* the texel, clamped into the texture */
	double *weight; /* the overlap's length over the footprint's */
};

static void taps_finish(struct taps *t)
{
	free(t->first);
	free(t->index);
	free(t->weight);
}

/*
 * Pixel p covers [(p - o) / s, (p + 1 - o) / s) in texels; texel k covers
 * [k, k + 1). Indices past 0 .. n - 1 are clamped to the edge.
 */
static int taps_init(struct taps *t, int32_t npixels, double o, double s, int32_t n)
{
	size_t most = (size_t)ceil(1 / s) + 2, k = 0;

	t->first = malloc(((size_t)npixels + 1) * sizeof(*t->first));
	t->index = malloc((size_t)npixels * most * sizeof(*t->index));
	t->weight = malloc((size_t)npixels * most * sizeof(*t->weight));
	if (!t->first || !t->index || !t->weight)
		return -ENOMEM;
	for (int32_t p = 0; p < npixels; p++) {
		double a = (p - o) / s, b = (p + 1 - o) / s;

		t->first[p] = (int32_t)k;
		for (double i = floor(a); i < b; i++) {
			double len = fmin(b, i + 1) - fmax(a, i);

			if (len <= 0)
				continue;
			t->index[k] = i < 0 ? 0 : i > n - 1 ? n - 1 : (int32_t)i;
			t->weight[k++] = len / (b - a);
		}
	}
	t->first[npixels] = (int32_t)k;
	return 0;
}

static double channel(uint32_t argb, int c)
{
	return (double)(argb >> (24 - 8 * c) & 255);
}

/* Pixel (x, y): the weighted sum over its taps in both axes. */
static void render_pixel(const struct raster_texture *t, const struct taps *tx,
			 const struct taps *ty, int32_t x, int32_t y, double out[4])
{
	for (int c = 0; c < 4; c++)
		out[c] = 0;
	for (int32_t kj = ty->first[y]; kj < ty->first[y + 1]; kj++) {
		const uint32_t *row = t->pixels + (size_t)ty->index[kj] * (size_t)t->stride;

		for (int32_t ki = tx->first[x]; ki < tx->first[x + 1]; ki++) {
			double w = ty->weight[kj] * tx->weight[ki];
			uint32_t px = row[tx->index[ki]];

			for (int c = 0; c < 4; c++)
				out[c] += w * channel(px, c);
		}
	}
}

int boxfilter_render(struct boxfilter *ref, const struct raster_texture *t, double x0, double y0,
		     double sx, double sy, int32_t w, int32_t h)
{
	struct taps tx = {0}, ty = {0};
	int err;

	*ref = (struct boxfilter){w, h, NULL};
	if (!t->pixels || t->width < 1 || t->height < 1 || t->stride < t->width || !(sx > 0) ||
	    !(sy > 0) || w < 1 || h < 1)
		return -EINVAL;
	ref->v = malloc((size_t)w * (size_t)h * 4 * sizeof(*ref->v));
	err = ref->v ? taps_init(&tx, w, x0, sx, t->width) : -ENOMEM;
	if (!err)
		err = taps_init(&ty, h, y0, sy, t->height);
	for (int32_t y = 0; !err && y < h; y++)
		for (int32_t x = 0; x < w; x++)
			render_pixel(t, &tx, &ty, x, y, &ref->v[((size_t)y * (size_t)w + x) * 4]);
	taps_finish(&tx);
	taps_finish(&ty);
	if (err)
		boxfilter_finish(ref);
	return err;
}

void boxfilter_finish(struct boxfilter *ref)
{
	free(ref->v);
	ref->v = NULL;
}

void boxfilter_error(const struct boxfilter *ref, const struct raster_surface *s,
		     struct boxfilter_error *e)
{
	double sum = 0, sumsq = 0, worst = 0, n = 0;

	for (int32_t y = 0; y < ref->h; y++)
		for (int32_t x = 0; x < ref->w; x++) {
			uint32_t px = s->pixels[(size_t)y * (size_t)s->stride + (size_t)x];
			const double *want = &ref->v[((size_t)y * (size_t)ref->w + x) * 4];

			for (int c = 1; c < 4; c++) {
				double d = fabs(channel(px, c) - want[c]);

				sum += d;
				sumsq += d * d;
				worst = fmax(worst, d);
				n++;
			}
		}
	*e = (struct boxfilter_error){sum / n, sqrt(sumsq / n), worst};
}
