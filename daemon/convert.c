/* SPDX-License-Identifier: MIT */
/*
 * XRGB8888 to scanout formats, one row at a time. 16-bit formats round to
 * nearest, or with dithering use a 4x4 Bayer matrix as an unbiased offset
 * (the mean of floor(v * max / 255 + (b + 1/2) / 16) over the 16 cells is
 * v * max / 255), so flat gradients show no bands.
 */
#include <string.h>

#include "convert.h"
#include "proto.h"

static const uint8_t bayer4[4][4] = {
	{0, 8, 2, 10},
	{12, 4, 14, 6},
	{3, 11, 1, 9},
	{15, 7, 13, 5},
};

/* An 8-bit channel v to max (31 or 63); b is the Bayer cell or -1 for rounding. */
static uint32_t quantize(uint32_t v, uint32_t max, int b)
{
	if (b < 0)
		return (v * max + 127) / 255;
	return (32 * v * max + (2u * (uint32_t)b + 1) * 255) / (32 * 255);
}

static uint16_t pack565(uint32_t hi, uint32_t mid, uint32_t lo, int b)
{
	return (uint16_t)(quantize(hi, 31, b) << 11 | quantize(mid, 63, b) << 5 |
			  quantize(lo, 31, b));
}

static void row_565(uint16_t *dst, const uint32_t *src, int32_t x0, int32_t x1, int32_t y,
		    bool dither, bool bgr)
{
	for (int32_t x = x0; x < x1; x++) {
		uint32_t p = src[x];
		uint32_t r = p >> 16 & 0xff, g = p >> 8 & 0xff, b = p & 0xff;
		int cell = dither ? bayer4[y & 3][x & 3] : -1;

		dst[x] = bgr ? pack565(b, g, r, cell) : pack565(r, g, b, cell);
	}
}

static void row_888(uint8_t *dst, const uint32_t *src, int32_t x0, int32_t x1)
{
	for (int32_t x = x0; x < x1; x++) {
		uint32_t p = src[x];

		dst[3 * x] = (uint8_t)p;
		dst[3 * x + 1] = (uint8_t)(p >> 8);
		dst[3 * x + 2] = (uint8_t)(p >> 16);
	}
}

/* Four pixels as one vector (GCC and clang extensions, SSE2 or NEON code). */
typedef uint32_t pixels4 __attribute__((vector_size(16)));

void convert_row_xrgb(uint32_t *restrict dst, const uint32_t *restrict src, size_t n)
{
	const pixels4 mask = {0xffffffu, 0xffffffu, 0xffffffu, 0xffffffu};
	size_t x = 0;

	for (; x + 8 <= n; x += 8) {
		pixels4 a, b;

		memcpy(&a, src + x, sizeof(a));
		memcpy(&b, src + x + 4, sizeof(b));
		a &= mask;
		b &= mask;
		memcpy(dst + x, &a, sizeof(a));
		memcpy(dst + x + 4, &b, sizeof(b));
	}
	for (; x < n; x++)
		dst[x] = src[x] & 0xffffffu;
}

static void row_32(uint32_t *dst, const uint32_t *src, int32_t x0, int32_t x1, uint32_t format)
{
	if (format == PROTO_FORMAT_XRGB8888) {
		convert_row_xrgb(dst + x0, src + x0, (size_t)(x1 - x0));
		return;
	}
	for (int32_t x = x0; x < x1; x++) {
		uint32_t p = src[x];

		if (format == PROTO_FORMAT_ARGB8888)
			dst[x] = 0xff000000u | p;
		else
			dst[x] = (p & 0xff00u) | (p >> 16 & 0xffu) | (p & 0xffu) << 16;
	}
}

void convert_rect(uint32_t format, void *dst, size_t dst_stride, const uint32_t *src,
		  int32_t src_stride, struct raster_rect r, bool dither)
{
	for (int32_t y = r.y0; y < r.y1; y++) {
		const uint32_t *s = src + (size_t)y * (size_t)src_stride;
		void *d = (uint8_t *)dst + (size_t)y * dst_stride;

		switch (format) {
		case PROTO_FORMAT_RGB565:
		case PROTO_FORMAT_BGR565:
			row_565(d, s, r.x0, r.x1, y, dither, format == PROTO_FORMAT_BGR565);
			break;
		case PROTO_FORMAT_RGB888:
			row_888(d, s, r.x0, r.x1);
			break;
		case PROTO_FORMAT_XRGB8888:
		case PROTO_FORMAT_ARGB8888:
		case PROTO_FORMAT_XBGR8888:
			row_32(d, s, r.x0, r.x1, format);
			break;
		default:
			return;
		}
	}
}
