// SPDX-License-Identifier: MIT
/* Coverage images and pixel masks, the oracles' outputs. */
#include <stdbool.h>
#include <stdlib.h>

#include "oracle.h"

static bool size_ok(int w, int h)
{
	return w >= 1 && h >= 1 && w <= 65536 && h <= 65536;
}

struct oracle_image *oracle_image_create(int w, int h)
{
	if (!size_ok(w, h))
		return NULL;
	struct oracle_image *img = malloc(sizeof(*img));
	if (!img)
		return NULL;
	img->w = w;
	img->h = h;
	img->cov = calloc((size_t)w * (size_t)h, sizeof(*img->cov));
	if (!img->cov) {
		free(img);
		return NULL;
	}
	return img;
}

void oracle_image_destroy(struct oracle_image *img)
{
	if (!img)
		return;
	free(img->cov);
	free(img);
}

struct oracle_mask *oracle_mask_create(int w, int h)
{
	if (!size_ok(w, h))
		return NULL;
	struct oracle_mask *m = malloc(sizeof(*m));
	if (!m)
		return NULL;
	m->w = w;
	m->h = h;
	m->v = calloc((size_t)w * (size_t)h, sizeof(*m->v));
	if (!m->v) {
		free(m);
		return NULL;
	}
	return m;
}

void oracle_mask_destroy(struct oracle_mask *m)
{
	if (!m)
		return;
	free(m->v);
	free(m);
}

double oracle_image_sum(const struct oracle_image *img)
{
	double sum = 0;

	for (size_t i = 0; i < (size_t)img->w * (size_t)img->h; i++)
		sum += img->cov[i];
	return sum;
}
