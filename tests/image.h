/* SPDX-License-Identifier: MIT */
/* Test images: surfaces with pixels of their own, the stride wider than the width. */
#ifndef TESTS_IMAGE_H
#define TESTS_IMAGE_H

#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "raster.h"

struct img {
	uint32_t *px;
	struct raster_surface s;
};

/* A w x h image of bg, with 3 columns beyond the width in its stride (bg too). */
static inline struct img img_new(int w, int h, uint32_t bg)
{
	int stride = w + 3;
	struct img im = { .px = malloc(sizeof(uint32_t) * (size_t)stride * (size_t)h) };

	for (size_t i = 0; i < (size_t)stride * (size_t)h; i++)
		im.px[i] = bg;
	im.s = (struct raster_surface){ im.px, w, h, stride, { 0, 0, w, h }, NULL };
	return im;
}

static inline void img_free(struct img *im)
{
	free(im->px);
}

static inline uint32_t px(const struct img *im, int x, int y)
{
	return im->px[(size_t)y * (size_t)im->s.stride + (size_t)x];
}

/* Whether a and b hold the same pixels, the columns beyond the width included. */
static inline bool img_same(const struct img *a, const struct img *b)
{
	size_t n = (size_t)a->s.stride * (size_t)a->s.height;

	return a->s.stride == b->s.stride && !memcmp(a->px, b->px, n * sizeof(uint32_t));
}

#endif
