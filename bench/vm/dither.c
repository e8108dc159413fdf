// SPDX-License-Identifier: MIT
/*
 * RGB565 with and without ordered dithering, against the 8-bit frame it
 * comes from: the per-pixel RMS error, the RMS error after a 4x4 box blur
 * (what the eye averages at viewing distance, where banding shows), and
 * the widest flat band along a slow ramp. Frames: a slow ramp (the worst
 * case for banding), a full-range gradient, and hard-edged flat colours.
 * The 565 values are widened back to 8 bits by bit replication, as
 * scanout hardware (and QEMU) does.
 * usage: dither
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "convert.h"
#include "proto.h"

#define W 640
#define H 480
#define BLUR 4

static uint32_t ramp(int x, int y)
{
	uint32_t v = 64 + (uint32_t)(x * 32 / W); /* 32 levels over the width */

	(void)y;
	return v << 16 | v << 8 | v;
}

static uint32_t gradient(int x, int y)
{
	return (uint32_t)(x * 255 / (W - 1)) << 16 | (uint32_t)(y * 255 / (H - 1)) << 8 |
	       (uint32_t)((x + y) * 255 / (W + H - 2));
}

static uint32_t flat(int x, int y)
{
	static const uint32_t colours[] = {0x102030, 0xe0c040, 0x40a0ff, 0xff8000};

	return colours[(x / 80 + y / 60) % 4];
}

static void widen(uint16_t p, double rgb[3])
{
	uint32_t r = p >> 11, g = p >> 5 & 63, b = p & 31;

	rgb[0] = (double)(r << 3 | r >> 2);
	rgb[1] = (double)(g << 2 | g >> 4);
	rgb[2] = (double)(b << 3 | b >> 2);
}

static double channel(uint32_t p, int c)
{
	return (double)(p >> (16 - 8 * c) & 255);
}

/* Mean over the BLUR x BLUR cell at (x, y) of channel c, of both frames. */
static void blurred(const uint32_t *src, const uint16_t *dst, int x, int y, int c, double *a,
		    double *b)
{
	double rgb[3];

	*a = *b = 0;
	for (int j = 0; j < BLUR; j++) {
		for (int i = 0; i < BLUR; i++) {
			widen(dst[(y + j) * W + x + i], rgb);
			*a += channel(src[(y + j) * W + x + i], c);
			*b += rgb[c];
		}
	}
	*a /= BLUR * BLUR;
	*b /= BLUR * BLUR;
}

static double rms_pixel(const uint32_t *src, const uint16_t *dst)
{
	double sum = 0, rgb[3];

	for (int i = 0; i < W * H; i++) {
		widen(dst[i], rgb);
		for (int c = 0; c < 3; c++)
			sum += pow(rgb[c] - channel(src[i], c), 2);
	}
	return sqrt(sum / (3.0 * W * H));
}

static double rms_blurred(const uint32_t *src, const uint16_t *dst)
{
	double sum = 0, a, b;
	int n = 0;

	for (int y = 0; y + BLUR <= H; y += BLUR) {
		for (int x = 0; x + BLUR <= W; x += BLUR) {
			for (int c = 0; c < 3; c++, n++) {
				blurred(src, dst, x, y, c, &a, &b);
				sum += (a - b) * (a - b);
			}
		}
	}
	return sqrt(sum / n);
}

/* Widest run of equal blurred red values along row 0's cells. */
static int widest_band(const uint32_t *src, const uint16_t *dst)
{
	double a, b, prev = -1;
	int run = 0, widest = 0;

	for (int x = 0; x + BLUR <= W; x += BLUR) {
		blurred(src, dst, x, 0, 0, &a, &b);
		run = fabs(b - prev) < 1e-9 ? run + BLUR : BLUR;
		widest = run > widest ? run : widest;
		prev = b;
	}
	return widest;
}

int main(void)
{
	static const struct {
		const char *name;
		uint32_t (*pixel)(int, int);
	} frames[] = {{"slow ramp", ramp}, {"gradient", gradient}, {"flat colours", flat}};
	uint32_t *src = malloc(sizeof(uint32_t) * W * H);
	uint16_t *dst = malloc(sizeof(uint16_t) * W * H);
	struct raster_rect all = {0, 0, W, H};

	if (!src || !dst)
		return 1;
	printf("# RGB565 against the 8-bit frame (%dx%d); blurred = %dx%d box mean; band in "
	       "pixels\n",
	       W, H, BLUR, BLUR);
	printf("%-13s %-8s %10s %12s %6s\n", "frame", "dither", "rms pixel", "rms blurred", "band");
	for (size_t f = 0; f < sizeof(frames) / sizeof(frames[0]); f++) {
		for (int y = 0; y < H; y++) {
			for (int x = 0; x < W; x++)
				src[y * W + x] = frames[f].pixel(x, y);
		}
		for (int d = 0; d < 2; d++) {
			convert_rect(PROTO_FORMAT_RGB565, dst, W * 2, src, W, all, d);
			printf("%-13s %-8s %10.3f %12.3f %6d\n", frames[f].name,
			       d ? "ordered" : "none", rms_pixel(src, dst), rms_blurred(src, dst),
			       widest_band(src, dst));
		}
	}
	free(src);
	free(dst);
	return 0;
}
