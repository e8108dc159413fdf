/* SPDX-License-Identifier: MIT */
/*
 * Every pixel format of the mem backend round-trips a known scene: flat
 * colour bands drawn with SET_CLIP + CLEAR, so the expected colours are
 * exact, read back from the front page and expanded by the harness's own
 * formulas. 8-bit formats must be exact; 16-bit ones within half a step
 * when rounded, and with ordered dithering within one step per pixel and
 * within a small error on average over each 4x4 cell.
 */
#include <stdlib.h>

#include "check.h"
#include "harness.h"

#define W 64
#define H 48

/* The scene: 8 columns of saturated and mixed colours over 3 rows of greys and a ramp. */
static uint32_t scene_pixel(int x, int y)
{
	static const uint32_t colours[8] = {
		0xff0000, 0x00ff00, 0x0000ff, 0xffff00, 0x00ffff, 0xff00ff, 0x123456, 0xfedcba,
	};

	if (y < 16)
		return colours[x / 8];
	if (y < 32) {
		uint32_t v = (uint32_t)x * 4 + 2;

		return v << 16 | (255 - v) << 8 | (v / 2);
	}
	return (uint32_t)(x / 8 * 36) * 0x010101u;
}

static void draw_scene(struct client *c)
{
	for (int y = 0; y < H; y += 16) {
		for (int x = 0; x < W; x++) {
			struct proto_set_clip clip = {x, y, 1, 16};

			client_send(c, PROTO_SET_CLIP, 0, &clip, sizeof(clip), NULL, 0);
			client_clear(c, 0xff000000u | scene_pixel(x, y));
		}
	}
}

struct tolerance {
	int pixel;   /* largest per-channel error of one pixel */
	double mean; /* largest error of a 4x4 cell's mean, per channel */
};

/* Largest error of the 4x4 cell means over the frame. */
static double worst_cell_mean(const uint32_t *got)
{
	double worst = 0;

	for (int cy = 0; cy < H; cy += 4) {
		for (int cx = 0; cx < W; cx += 4) {
			for (int s = 0; s < 24; s += 8) {
				double sum = 0;

				for (int i = 0; i < 16; i++) {
					int x = cx + i % 4, y = cy + i / 4;

					sum += (int)(got[y * W + x] >> s & 0xff) -
					       (int)(scene_pixel(x, y) >> s & 0xff);
				}
				worst = sum / 16 > worst    ? sum / 16
					: -sum / 16 > worst ? -sum / 16
							    : worst;
			}
		}
	}
	return worst;
}

static void round_trip(const char *args, uint32_t format, struct tolerance tol)
{
	struct daemon d;
	struct client *c;
	struct front f;
	int worst = 0;

	if (daemon_start(&d, args, NULL) < 0) {
		CHECK(0, "%s: daemon did not start", args);
		return;
	}
	c = client_open(&d);
	CHECK(c && c->welcome.format == format, "%s: WELCOME format", args);
	if (c) {
		draw_scene(c);
		CHECK(client_present_wait(c) > 0, "%s: present", args);
	}
	CHECK(front_read(&d, &f) == 0 && f.format == format, "%s: front page", args);
	for (int i = 0; f.xrgb && i < W * H; i++) {
		int e = pixel_diff(f.xrgb[i], scene_pixel(i % W, i / W));

		if (e > tol.pixel && worst <= tol.pixel)
			CHECK(0, "%s: pixel (%d, %d) %#08x, expected %#08x", args, i % W, i / W,
			      f.xrgb[i], scene_pixel(i % W, i / W));
		worst = e > worst ? e : worst;
	}
	if (f.xrgb)
		CHECK(worst_cell_mean(f.xrgb) <= tol.mean, "%s: 4x4 mean error %.2f over %.2f",
		      args, worst_cell_mean(f.xrgb), tol.mean);
	front_free(&f);
	client_close(c);
	CHECK(daemon_stop(&d) == 0, "%s: daemon exit", args);
}

static const struct tolerance exact = {0, 0};
/* 5 bits: a step is 255/31 = 8.2; rounded to nearest, off by at most half of it. */
static const struct tolerance rounded = {4, 4.2};
static const struct tolerance dithered = {8, 2.5};

static void xrgb8888(void)
{
	round_trip("64x48:xrgb8888", PROTO_FORMAT_XRGB8888, exact);
}
static void argb8888(void)
{
	round_trip("64x48:argb8888", PROTO_FORMAT_ARGB8888, exact);
}
static void xbgr8888(void)
{
	round_trip("64x48:xbgr8888", PROTO_FORMAT_XBGR8888, exact);
}
static void rgb888(void)
{
	round_trip("64x48:rgb888", PROTO_FORMAT_RGB888, exact);
}
static void rgb565(void)
{
	round_trip("64x48:rgb565", PROTO_FORMAT_RGB565, rounded);
}
static void bgr565(void)
{
	round_trip("64x48:bgr565", PROTO_FORMAT_BGR565, rounded);
}
static void rgb565_dithered(void)
{
	round_trip("64x48:rgb565,dither", PROTO_FORMAT_RGB565, dithered);
}
static void bgr565_dithered(void)
{
	round_trip("64x48:bgr565,dither", PROTO_FORMAT_BGR565, dithered);
}

int main(void)
{
	RUN(xrgb8888);
	RUN(argb8888);
	RUN(xbgr8888);
	RUN(rgb888);
	RUN(rgb565);
	RUN(bgr565);
	RUN(rgb565_dithered);
	RUN(bgr565_dithered);
	return check_done();
}
