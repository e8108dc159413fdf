/* SPDX-License-Identifier: MIT */
/*
 * Conversion from the XRGB8888 shadow to every scanout format, against a
 * packing written here from the formats' definitions (float rounding for
 * 16-bit channels); only the rectangle is written; ordered dithering keeps
 * each pixel within one step and the mean of every 4x4 cell within 1/32 step.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "convert.h"
#include "proto.h"

#define W 37
#define H 23

static uint32_t channel(uint32_t p, int shift)
{
	return p >> shift & 0xff;
}

static uint32_t q(uint32_t v, uint32_t max)
{
	return (uint32_t)lround(v * (double)max / 255.0);
}

/* The expected bytes of pixel p in format, little-endian. */
static void pack(uint32_t format, uint32_t p, uint8_t out[4])
{
	uint32_t r = channel(p, 16), g = channel(p, 8), b = channel(p, 0), v = 0;

	switch (format) {
	case PROTO_FORMAT_XRGB8888:
		v = p & 0xffffff;
		break;
	case PROTO_FORMAT_ARGB8888:
		v = 0xff000000u | p;
		break;
	case PROTO_FORMAT_XBGR8888:
		v = b << 16 | g << 8 | r;
		break;
	case PROTO_FORMAT_RGB565:
		v = q(r, 31) << 11 | q(g, 63) << 5 | q(b, 31);
		break;
	case PROTO_FORMAT_BGR565:
		v = q(b, 31) << 11 | q(g, 63) << 5 | q(r, 31);
		break;
	case PROTO_FORMAT_RGB888:
		v = b | g << 8 | r << 16;
		break;
	}
	for (int i = 0; i < 4; i++)
		out[i] = (uint8_t)(v >> (8 * i));
}

static void every_format_packs_like_its_definition(void)
{
	static const uint32_t formats[] = {
		PROTO_FORMAT_XRGB8888, PROTO_FORMAT_ARGB8888, PROTO_FORMAT_XBGR8888,
		PROTO_FORMAT_RGB565,   PROTO_FORMAT_BGR565,   PROTO_FORMAT_RGB888,
	};
	static uint32_t src[W * H];
	static uint8_t dst[H * (W * 4 + 4)];
	struct raster_rect r = {3, 2, 31, 20};
	unsigned seed = 3;

	for (int i = 0; i < W * H; i++)
		src[i] = (uint32_t)rand_r(&seed) & 0xffffff;
	for (size_t f = 0; f < sizeof(formats) / sizeof(formats[0]); f++) {
		unsigned bpp = proto_format_bpp(formats[f]);
		size_t stride = W * bpp + 4;
		int bad = 0;

		memset(dst, 0xab, sizeof(dst));
		convert_rect(formats[f], dst, stride, src, W, r, false);
		for (int y = 0; y < H; y++) {
			for (int x = 0; x < W; x++) {
				uint8_t want[4] = {0xab, 0xab, 0xab, 0xab};
				bool in = x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1;

				if (in)
					pack(formats[f], src[y * W + x], want);
				if (memcmp(dst + y * stride + x * bpp, want, bpp) && bad++ == 0)
					CHECK(0, "format %u pixel (%d, %d) %s the rectangle",
					      formats[f], x, y, in ? "inside" : "outside");
			}
		}
	}
}

static void dithering_is_unbiased(void)
{
	static uint32_t src[16 * 16];
	static uint16_t dst[16 * 16];
	struct raster_rect r = {0, 0, 16, 16};

	for (uint32_t v = 0; v < 256; v++) {
		double x = v * 31 / 255.0;

		for (int i = 0; i < 16 * 16; i++)
			src[i] = v << 16;
		convert_rect(PROTO_FORMAT_RGB565, dst, 32, src, 16, r, true);
		for (int cell = 0; cell < 16; cell++) {
			double sum = 0;

			for (int i = 0; i < 16; i++) {
				int px = cell % 4 * 4 + i % 4, py = cell / 4 * 4 + i / 4;
				uint32_t out = dst[py * 16 + px] >> 11;

				CHECK(fabs(out - x) < 1, "v %u: %u is over a step from %.3f", v,
				      out, x);
				sum += out;
			}
			if (fabs(sum / 16 - x) > 1 / 32.0 + 1e-9) {
				CHECK(0, "v %u: cell mean %.4f, exact %.4f", v, sum / 16, x);
				return;
			}
		}
	}
}

int main(void)
{
	RUN(every_format_packs_like_its_definition);
	RUN(dithering_is_unbiased);
	return check_done();
}
