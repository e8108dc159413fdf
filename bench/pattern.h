/* SPDX-License-Identifier: MIT */
/*
 * The texture benchmarks' test images: premultiplied ARGB32 texels in
 * memory of their own (64-byte aligned, stride equal to the width, which
 * cairo's image backend also takes), described as a struct raster_texture.
 *
 *  sprite  a 64 x 64 picture: an 8-px checker of two colours under a
 *          diagonal gradient, a disc and a ring; opaque
 *  splash  a full-screen picture: colour gradients and per-pixel noise;
 *          opaque, or with alpha varying smoothly over the whole range
 *          0 .. 255 (few runs of equal alpha)
 *  detail  fine detail at every scale: red a zone plate cos(pi r^2 / n)
 *          (its frequency rising from 0 at the centre to the Nyquist
 *          limit at r = n/2), green a 1-texel checker whose contrast grows
 *          left to right, blue a vertical gradient times a 2-texel checker;
 *          opaque
 */
#ifndef BENCH_PATTERN_H
#define BENCH_PATTERN_H

#include <stdbool.h>

#include "raster.h"

struct pattern {
	struct raster_texture tex; /* tex.pixels is texels */
	uint32_t *texels;
};

/* Allocate a w x h pattern (1 .. RASTER_MAX_DIM a side), texels 0. 0 or -ENOMEM. */
int pattern_init(struct pattern *p, int32_t w, int32_t h);
void pattern_finish(struct pattern *p);

/* Fill p with the picture of that name; each sets tex.opaque to what it drew. */
void pattern_sprite(struct pattern *p);
void pattern_splash(struct pattern *p, bool alpha);
void pattern_detail(struct pattern *p);

#endif
