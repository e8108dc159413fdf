// SPDX-License-Identifier: MIT
/*
 * Drives one output backend directly, without the daemon, in the guest:
 * a full frame of a known pattern, then small damaged rectangles on top,
 * asking the host (the link on fd 3) for a screendump after each present;
 * then, through the backend's blank hook, the display blanked, one more
 * rectangle presented while it is, and the display shown again.
 * The host recomputes the same frames to check both scanout buffers.
 * usage: present SPEC     (SPEC as for rasterd --backend)
 *
 * Pattern of frame pixel (x, y): RGB((7x) & 255, (5y) & 255, (3(x+y)) & 255);
 * the rectangles are listed in rects[] below and in vm/check.py.
 */
#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "backend.h"

#define LINK_FD 3

struct state {
	uint64_t frames, last_frame;
	bool in_order;
};

static const struct {
	struct raster_rect r;
	uint32_t rgb;
} rects[] = {
	{{10, 10, 60, 40}, 0xff0000},
	{{200, 100, 260, 141}, 0x00ff00},
	{{33, 21, 97, 80}, 0x2040c0},
};
/* Presented while the display is blanked. */
static const struct raster_rect dark_rect = {300, 200, 380, 260};
#define DARK_RGB 0xffff00

static void on_presented(void *data, uint64_t frame, uint64_t time_ns)
{
	struct state *s = data;

	(void)time_ns;
	s->in_order = s->in_order && frame == s->last_frame + 1;
	s->last_frame = frame;
	s->frames++;
}

/* Send one line to the host and wait for its answer. */
static int host(const char *cmd, const char *arg)
{
	char answer[64];
	size_t n = 0;

	dprintf(LINK_FD, "%s %s\n", cmd, arg);
	while (n < sizeof(answer) && read(LINK_FD, answer + n, 1) == 1 && answer[n] != '\n')
		n++;
	return n > 0 ? 0 : -EIO;
}

static void fill_pattern(uint32_t *px, uint32_t w, uint32_t h)
{
	for (uint32_t y = 0; y < h; y++) {
		for (uint32_t x = 0; x < w; x++)
			px[y * w + x] = ((7 * x) & 255) << 16 | ((5 * y) & 255) << 8 |
					((3 * (x + y)) & 255);
	}
}

static void fill_rect(uint32_t *px, uint32_t w, struct raster_rect r, uint32_t rgb)
{
	for (int32_t y = r.y0; y < r.y1; y++) {
		for (int32_t x = r.x0; x < r.x1; x++)
			px[(size_t)y * w + (size_t)x] = rgb;
	}
}

/* Present, then dispatch the backend's events until the frame is on screen. */
static int present_wait(const struct backend_impl *impl, struct backend *b, struct state *s,
			const uint32_t *px, uint32_t w, const struct raster_rect *damage)
{
	uint64_t want = s->frames + 1;
	struct damage one = {1, {*damage}};
	int ret = impl->present(b, px, (int32_t)w, &one);
	struct pollfd p = {.fd = impl->fd(b), .events = POLLIN};

	while (ret == 0 && s->frames < want) {
		if (poll(&p, 1, 3000) != 1)
			return -ETIMEDOUT;
		ret = impl->dispatch(b);
	}
	return ret;
}

/* Blank, present a rectangle while blanked, unblank: a dump after each. */
static int run_blanked(const struct backend_impl *impl, struct backend *b, struct state *s,
		       uint32_t *px, uint32_t w)
{
	int ret = impl->blank(b, true);

	if (ret == 0)
		host("dump", "blanked");
	if (ret == 0) {
		fill_rect(px, w, dark_rect, DARK_RGB);
		ret = present_wait(impl, b, s, px, w, &dark_rect);
	}
	if (ret == 0)
		host("dump", "blanked-frame");
	if (ret == 0)
		ret = impl->blank(b, false);
	if (ret == 0)
		host("dump", "unblanked");
	return ret;
}

static int run(const struct backend_impl *impl, struct backend *b, struct state *s)
{
	struct backend_desc d;
	char name[32];

	impl->describe(b, &d);
	uint32_t *px = calloc((size_t)d.width * d.height, 4);
	struct raster_rect all = {0, 0, (int32_t)d.width, (int32_t)d.height};
	int ret = px ? 0 : -ENOMEM;

	printf("present: %ux%u format %u\n", d.width, d.height, d.format);
	if (ret == 0)
		host("dump", "created");
	if (ret == 0) {
		fill_pattern(px, d.width, d.height);
		ret = present_wait(impl, b, s, px, d.width, &all);
	}
	if (ret == 0)
		host("dump", "full");
	for (size_t i = 0; ret == 0 && i < sizeof(rects) / sizeof(rects[0]); i++) {
		fill_rect(px, d.width, rects[i].r, rects[i].rgb);
		ret = present_wait(impl, b, s, px, d.width, &rects[i].r);
		snprintf(name, sizeof(name), "rect%zu", i + 1);
		if (ret == 0)
			host("dump", name);
	}
	if (ret == 0 && impl->blank)
		ret = run_blanked(impl, b, s, px, d.width);
	free(px);
	return ret;
}

int main(int argc, char **argv)
{
	const struct backend_impl *impl = argc > 1 ? backend_find(argv[1]) : NULL;
	struct state s = {.in_order = true};
	struct backend_listener l = {on_presented, &s};

	if (!impl) {
		fprintf(stderr, "usage: present SPEC (a drm or fbdev backend)\n");
		return 2;
	}
	struct backend *b = impl->create(backend_args(argv[1]), &l);

	if (!b)
		return 1;
	int ret = run(impl, b, &s);

	impl->destroy(b);
	printf("present: %s, %llu frames on screen, numbered %s\n", ret ? strerror(-ret) : "done",
	       (unsigned long long)s.frames, s.in_order ? "in order" : "out of order");
	return ret == 0 && s.in_order && s.frames == (impl->blank ? 5u : 4u) ? 0 : 1;
}
