/* SPDX-License-Identifier: MIT */
/*
 * The exact area-filtered reference of a texture drawn axis-aligned and
 * scaled, the texture benchmarks' oracle. The texture is taken as what its
 * texels are, a piecewise-constant picture: texel (i, j) is the colour of
 * the screen rectangle [x0 + i sx, x0 + (i + 1) sx) x [y0 + j sy,
 * y0 + (j + 1) sy). Each pixel of the reference is that picture's exact
 * mean over the pixel's square: the square mapped back to texel space and
 * every texel it overlaps weighted by the area of the overlap, partial
 * texels at fractional footprints included, in double. Past the texture's
 * edge the edge texels continue (the CLAMP wrap).
 *
 * At minification this is the box filter of the footprint, the ideal an
 * area-sampling filter aims at; at magnification it is the texture's blocks
 * themselves, which nearest sampling meets exactly where a pixel lies
 * inside one texel and a smooth reconstruction (bilinear) departs from by
 * design.
 */
#ifndef BENCH_BOXFILTER_H
#define BENCH_BOXFILTER_H

#include "raster.h"

/* A w x h reference picture: 4 doubles per pixel, premultiplied a, r, g, b in 0 .. 255. */
struct boxfilter {
	int32_t w, h;
	double *v;
};

/* The mean error of a picture against a reference, in 1/255, over the colour channels. */
struct boxfilter_error {
	double mean, rms, max;
};

/*
 * The reference of the w x h pixels from the origin of t drawn with texel
 * (0, 0) at (x0, y0) and sx x sy px a texel (sx, sy > 0). 0, -EINVAL or
 * -ENOMEM.
 */
int boxfilter_render(struct boxfilter *ref, const struct raster_texture *t, double x0, double y0,
		     double sx, double sy, int32_t w, int32_t h);
void boxfilter_finish(struct boxfilter *ref);

/* The error of s's top-left ref->w x ref->h pixels (s is at least that big). */
void boxfilter_error(const struct boxfilter *ref, const struct raster_surface *s,
		     struct boxfilter_error *e);

#endif
