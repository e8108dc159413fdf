/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pattern.h"
#include "rng.h"

#define PI 3.14159265358979323846

int pattern_init(struct pattern *p, int32_t w, int32_t h)
{
	size_t bytes = ((size_t)w * (size_t)h * sizeof(uint32_t) + 63) & ~(size_t)63;

	*p = (struct pattern){{NULL, w, h, w, NULL, false}, aligned_alloc(64, bytes)};
	if (!p->texels)
		return -ENOMEM;
	memset(p->texels, 0, bytes);
	p->tex.pixels = p->texels;
	return 0;
}

void pattern_finish(struct pattern *p)
{
	free(p->texels);
	p->texels = NULL;
	p->tex.pixels = NULL;
}

/* 0 .. 1 to 0 .. 255, rounded and clamped. */
static uint32_t byte(double v)
{
	return v <= 0 ? 0 : v >= 1 ? 255 : (uint32_t)lround(v * 255);
}

/* Straight alpha and colour (bytes) as a premultiplied pixel, correctly rounded. */
static uint32_t premultiply(uint32_t a, uint32_t r, uint32_t g, uint32_t b)
{
	r = (r * a + 127) / 255;
	g = (g * a + 127) / 255;
	b = (b * a + 127) / 255;
	return a << 24 | r << 16 | g << 8 | b;
}

static uint32_t *texel(struct pattern *p, int32_t i, int32_t j)
{
	return &p->texels[(size_t)j * (size_t)p->tex.stride + (size_t)i];
}

void pattern_sprite(struct pattern *p)
{
	int32_t w = p->tex.width, h = p->tex.height;

	for (int32_t j = 0; j < h; j++)
		for (int32_t i = 0; i < w; i++) {
			double x = (i + 0.5) / w, y = (j + 0.5) / h, d = hypot(x - 0.5, y - 0.5);
			bool dark = ((i >> 3) ^ (j >> 3)) & 1;
			double r = dark ? 0.15 : 0.9, g = dark ? 0.3 : 0.75, b = 0.2 + 0.6 * x * y;

			if (d < 0.22)
				r = 1 - 2 * d, g = 0.2, b = 0.1 + 3 * d;
			else if (d > 0.38 && d < 0.46)
				r = 0.1, g = 0.5 + y / 2, b = 1 - x;
			*texel(p, i, j) = premultiply(255, byte(r), byte(g), byte(b));
		}
	p->tex.opaque = true;
}

void pattern_splash(struct pattern *p, bool alpha)
{
	int32_t w = p->tex.width, h = p->tex.height;
	struct rng rg = {7};

	for (int32_t j = 0; j < h; j++)
		for (int32_t i = 0; i < w; i++) {
			double x = (double)i / w, y = (double)j / h;
			uint32_t noise = (uint32_t)(rng_next(&rg) & 31);
			uint32_t a = alpha ? byte(0.5 + 0.5 * sin(i / 37.0) * cos(j / 23.0)) : 255;

			*texel(p, i, j) = premultiply(a, byte(x), byte(y) ^ noise,
						      byte(0.5 + 0.5 * sin(9 * x * y)));
		}
	p->tex.opaque = !alpha;
}

void pattern_detail(struct pattern *p)
{
	int32_t w = p->tex.width, h = p->tex.height;
	double n = w > h ? w : h;

	for (int32_t j = 0; j < h; j++)
		for (int32_t i = 0; i < w; i++) {
			double x = i + 0.5 - w / 2.0, y = j + 0.5 - h / 2.0;
			double zone = 0.5 + 0.5 * cos(PI * (x * x + y * y) / n);
			double check = (i ^ j) & 1 ? 0.5 : -0.5;
			double green = 0.5 + check * (i + 0.5) / w;
			double blue = (j + 0.5) / h * (((i >> 1) ^ (j >> 1)) & 1 ? 1 : 0.4);

			*texel(p, i, j) = premultiply(255, byte(zone), byte(green), byte(blue));
		}
	p->tex.opaque = true;
}
