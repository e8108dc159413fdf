/* SPDX-License-Identifier: MIT */
/* What the texture part (texture.c) shares with its scaled-texture scenes (filter.c). */
#ifndef BENCH_TEXTURE_H
#define BENCH_TEXTURE_H

#include <stdbool.h>
#include <stdio.h>
#include <cairo.h>

#include "raster.h"

#define TEXTURE_MAX_REPS 64

struct texture_rig {
	struct raster_ctx *ctx;
	unsigned reps; /* 3 .. TEXTURE_MAX_REPS */
	bool quick;
};

/* Our surface and cairo's, the same size, and cairo drawing into the second. */
struct texture_pair {
	struct raster_surface ours, theirs;
	cairo_t *cr;
};

/* Both w x h and cleared: 0 or -ENOMEM. finish is safe after a failed init. */
int texture_pair_init(struct texture_pair *p, int32_t w, int32_t h);
void texture_pair_finish(struct texture_pair *p);

/* Clear cairo's surface, telling cairo its pixels changed. */
void texture_pair_zero_theirs(struct texture_pair *p);

/*
 * The detail pattern minified 1/8 against cairo ("texture scene=minify"
 * lines), then its filters' error against time at scales 1/16 .. 8
 * ("accuracy" lines and rows of csv, when not NULL).
 */
int texture_filters(struct texture_rig *r, FILE *csv);

#endif
