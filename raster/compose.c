/* SPDX-License-Identifier: MIT */
/*
 * SRC_OVER of a row of premultiplied pixels onto an XRGB row, four pixels a
 * step: all-opaque groups are copied and all-transparent ones skipped
 * without a per-pixel test; the rest blend as one vector.
 */
#include "blend.h"
#include "raster.h"

#define RGB 0x00ffffffu

void raster_compose_row(uint32_t *restrict dst, const uint32_t *restrict src, size_t n)
{
	const blend_v4 rgb = {RGB, RGB, RGB, RGB};
	size_t x = 0;

	for (; x + 4 <= n; x += 4) {
		blend_v4 p, a, v;

		memcpy(&p, src + x, sizeof(p));
		a = p >> 24;
		if ((a[0] & a[1] & a[2] & a[3]) == 0xff) {
			p &= rgb;
			memcpy(dst + x, &p, sizeof(p));
		} else if (p[0] | p[1] | p[2] | p[3]) {
			a = 255 - a;
			memcpy(&v, dst + x, sizeof(v));
			v = (p + blend_mul4(v, (blend_v8)(a | a << 16))) & rgb;
			memcpy(dst + x, &v, sizeof(v));
		}
	}
	for (; x < n; x++) {
		uint32_t p = src[x];

		if (p)
			dst[x] = (p + blend_mul(dst[x], 255 - (p >> 24))) & RGB;
	}
}
