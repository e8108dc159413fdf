/* SPDX-License-Identifier: MIT */
/*
 * What presenting leaves in the mem file, against a model of the layers
 * kept here in floating point (premultiplied SRC_OVER onto black): a
 * translucent layer with nothing beneath it, damaged inside it and across
 * its edge; frames of a full-screen opaque layer (presented directly) with
 * the previous frame still whole on the back page, the frame counter
 * counting every present and the front index alternating; and composed
 * frames after direct ones, where the shadow lagged the direct frames.
 */
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "backends/mem_format.h"
#include "check.h"
#include "harness.h"

#define W 160
#define H 120

static struct daemon d;

/* A layer as the test sees it: premultiplied RGBA in [0, 1] per pixel. */
struct model_layer {
	int x, y, w, h, z;
	bool visible;
	double (*px)[4];
	struct client *c;
};

static void premultiply(uint32_t argb, double out[4])
{
	double a = (argb >> 24) / 255.0;

	out[0] = a;
	for (int ch = 0; ch < 3; ch++)
		out[1 + ch] = (argb >> (16 - 8 * ch) & 0xff) / 255.0 * a;
}

static void model_clear(struct model_layer *l, uint32_t argb)
{
	for (int i = 0; i < l->w * l->h; i++)
		premultiply(argb, l->px[i]);
}

/* SRC_OVER of an integer-aligned rectangle (layer coordinates). */
static void model_rect(struct model_layer *l, int x0, int y0, int w, int h, uint32_t argb)
{
	double s[4];

	premultiply(argb, s);
	for (int y = y0; y < y0 + h && y < l->h; y++) {
		for (int x = x0; x < x0 + w && x < l->w; x++) {
			double *p = l->px[y * l->w + x];

			for (int ch = 0; ch < 4; ch++)
				p[ch] = s[ch] + p[ch] * (1 - s[0]);
		}
	}
}

/* The expected output frame: visible layers in ascending z over black. */
static void model_frame(struct model_layer *ls, int n, uint32_t *out)
{
	for (int y = 0; y < H; y++) {
		for (int x = 0; x < W; x++) {
			double rgb[3] = {0, 0, 0};

			for (int z = -8; z <= 8; z++) {
				for (int i = 0; i < n; i++) {
					const struct model_layer *l = &ls[i];
					int lx = x - l->x, ly = y - l->y;
					const double *p;

					if (l->z != z || !l->visible || lx < 0 || ly < 0 ||
					    lx >= l->w || ly >= l->h)
						continue;
					p = l->px[ly * l->w + lx];
					for (int ch = 0; ch < 3; ch++)
						rgb[ch] = p[1 + ch] + rgb[ch] * (1 - p[0]);
				}
			}
			out[y * W + x] = (uint32_t)lround(rgb[0] * 255) << 16 |
					 (uint32_t)lround(rgb[1] * 255) << 8 |
					 (uint32_t)lround(rgb[2] * 255);
		}
	}
}

static bool model_open(struct model_layer *l)
{
	l->px = calloc((size_t)l->w * (size_t)l->h, sizeof(*l->px));
	l->c = client_open(&d);
	if (l->c)
		client_layer(l->c, l->x, l->y, (uint32_t)l->w, (uint32_t)l->h, l->z, l->visible);
	return l->px && l->c;
}

static void model_close(struct model_layer *l)
{
	client_close(l->c);
	free(l->px);
}

static void send_rect(struct model_layer *l, int x, int y, int w, int h, uint32_t argb)
{
	client_color(l->c, argb);
	client_rect(l->c, (float)x, (float)y, (float)w, (float)h);
	model_rect(l, x, y, w, h, argb);
}

static void send_clear(struct model_layer *l, uint32_t argb)
{
	client_clear(l->c, argb);
	model_clear(l, argb);
}

/* Pixels of img that differ from want by more than 2 per channel (the first is reported). */
static int compare(const uint32_t *img, const uint32_t *want, const char *what)
{
	int bad = 0;

	for (int i = 0; i < W * H; i++) {
		if (pixel_diff(img[i], want[i]) > 2 && bad++ == 0)
			CHECK(0, "%s: pixel (%d, %d) is %#08x, expected %#08x", what, i % W, i / W,
			      img[i], want[i]);
	}
	return bad;
}

/* Present l's drawing and compare the front page with the model. */
static void present_check(struct model_layer *ls, int n, struct model_layer *l, const char *what)
{
	uint32_t *want = malloc(W * H * 4);
	struct front f;

	CHECK(client_present_wait(l->c) > 0, "%s: present", what);
	CHECK(want && front_read(&d, &f) == 0, "%s: read front", what);
	if (want && f.xrgb) {
		model_frame(ls, n, want);
		CHECK(compare(f.xrgb, want, what) == 0, "%s: front page differs", what);
	}
	front_free(&f);
	free(want);
}

/*
 * A translucent layer alone is composed from the background where damage
 * crosses its edge, and copied where the damage lies inside it.
 */
static void translucent_layer_over_background(void)
{
	struct model_layer ls[2] = {
		{20, 10, 80, 60, 0, true, NULL, NULL},
		{50, 30, 60, 50, 1, true, NULL, NULL},
	};

	if (!model_open(&ls[0]) || !model_open(&ls[1])) {
		CHECK(0, "setup");
		goto out;
	}
	send_clear(&ls[1], 0);
	present_check(ls, 2, &ls[1], "transparent layer on top");
	send_clear(&ls[0], 0x80ff2000);
	present_check(ls, 2, &ls[0], "translucent clear, damage across the edge");
	send_rect(&ls[0], 4, 4, 20, 15, 0xff10c0e0);
	present_check(ls, 2, &ls[0], "opaque rectangle inside the layer");
	send_rect(&ls[0], 2, 30, 25, 20, 0x4000ff00);
	present_check(ls, 2, &ls[0], "translucent rectangle inside the layer");
	send_clear(&ls[1], 0xa00000ff);
	present_check(ls, 2, &ls[1], "overlapping translucent layer");
	send_rect(&ls[0], 40, 30, 30, 20, 0xc0ffffff);
	present_check(ls, 2, &ls[0], "damage under the upper layer");
	ls[1].visible = false;
	client_layer(ls[1].c, ls[1].x, ls[1].y, (uint32_t)ls[1].w, (uint32_t)ls[1].h, ls[1].z,
		     false);
	present_check(ls, 2, &ls[1], "upper layer hidden");
out:
	model_close(&ls[0]);
	model_close(&ls[1]);
}

/* Both pages of the mem file, expanded to 0x00RRGGBB (the file is XRGB8888). */
struct pages {
	uint32_t front;
	uint64_t frame;
	uint32_t *px[MEM_PAGES];
};

static int pages_read(struct pages *p)
{
	int fd = open(d.mem, O_RDONLY | O_CLOEXEC);
	struct stat st;
	const uint8_t *map;
	const struct mem_header *h;
	int ret = -1;

	if (fd < 0)
		return -1;
	if (fstat(fd, &st) < 0 || (size_t)st.st_size < sizeof(struct mem_header)) {
		close(fd);
		return -1;
	}
	map = mmap(NULL, (size_t)st.st_size, PROT_READ, MAP_SHARED, fd, 0);
	close(fd);
	if (map == MAP_FAILED)
		return -1;
	h = (const struct mem_header *)map;
	if (h->format == PROTO_FORMAT_XRGB8888 && h->width == W && h->height == H &&
	    h->header_size + (uint64_t)MEM_PAGES * h->page_size <= (uint64_t)st.st_size) {
		p->front = h->front;
		p->frame = h->frame;
		for (unsigned i = 0; i < MEM_PAGES; i++) {
			p->px[i] = malloc(W * H * 4);
			for (int y = 0; p->px[i] && y < H; y++)
				memcpy(p->px[i] + y * W,
				       map + h->header_size + i * h->page_size + (size_t)y * h->stride,
				       W * 4);
		}
		ret = p->px[0] && p->px[1] ? 0 : -1;
	}
	munmap((void *)map, (size_t)st.st_size);
	return ret;
}

static void pages_free(struct pages *p)
{
	for (unsigned i = 0; i < MEM_PAGES; i++)
		free(p->px[i]);
}

/*
 * Present, then check the front page shows the model, the back page the
 * previous frame (want_prev), the counter went up by one and the pages
 * flipped. want_prev becomes this frame.
 */
static void flip_check(struct model_layer *ls, int n, struct model_layer *l, uint32_t *want_prev,
		       struct pages *prev, const char *what)
{
	uint32_t *want = malloc(W * H * 4);
	struct pages p = {0};

	CHECK(client_present_wait(l->c) > 0, "%s: present", what);
	CHECK(want && pages_read(&p) == 0, "%s: read pages", what);
	if (want && p.px[0]) {
		model_frame(ls, n, want);
		CHECK(compare(p.px[p.front], want, what) == 0, "%s: front page", what);
		CHECK(compare(p.px[1 - p.front], want_prev, what) == 0,
		      "%s: back page is not the previous frame", what);
		CHECK(p.frame == prev->frame + 1, "%s: frame %llu after %llu", what,
		      (unsigned long long)p.frame, (unsigned long long)prev->frame);
		CHECK(p.front != prev->front, "%s: front page %u twice", what, p.front);
		memcpy(want_prev, want, W * H * 4);
	}
	*prev = (struct pages){p.front, p.frame, {NULL, NULL}};
	pages_free(&p);
	free(want);
}

/*
 * A full-screen opaque layer is presented directly, frame after frame;
 * then a second layer appears on top (composed frames whose damage is only
 * its rectangle), the first draws beneath and beside it, and the second
 * hides again.
 */
static void direct_and_composed_frames_on_both_pages(void)
{
	struct model_layer ls[2] = {
		{0, 0, W, H, 0, true, NULL, NULL},
		{40, 30, 50, 40, 1, false, NULL, NULL},
	};
	uint32_t *prev_img = calloc(W * H, 4);
	struct pages prev = {0};

	if (!prev_img || !model_open(&ls[0]) || !model_open(&ls[1])) {
		CHECK(0, "setup");
		goto out;
	}
	/* Settle: the hidden layer takes its place, the full-screen one fills the frame. */
	CHECK(client_present_wait(ls[1].c) > 0, "hidden layer present");
	send_clear(&ls[0], 0xff102030);
	CHECK(client_present_wait(ls[0].c) > 0, "first clear");
	model_frame(ls, 2, prev_img);
	CHECK(pages_read(&prev) == 0, "read pages");
	pages_free(&prev);
	prev.px[0] = prev.px[1] = NULL;

	send_clear(&ls[0], 0xff405060);
	flip_check(ls, 2, &ls[0], prev_img, &prev, "direct: full clear");
	send_rect(&ls[0], 10, 10, 30, 20, 0xffe0c000);
	flip_check(ls, 2, &ls[0], prev_img, &prev, "direct: small rectangle");
	send_rect(&ls[0], 100, 60, 40, 40, 0x8000ffff);
	flip_check(ls, 2, &ls[0], prev_img, &prev, "direct: translucent rectangle");
	send_clear(&ls[0], 0xff000000);
	send_rect(&ls[0], 0, 0, W, 1, 0xffffffff);
	send_rect(&ls[0], 0, H - 1, W, 1, 0xffffffff);
	flip_check(ls, 2, &ls[0], prev_img, &prev, "direct: clear and first and last rows");
	send_rect(&ls[0], 30, 20, 100, 80, 0xff20a040);
	flip_check(ls, 2, &ls[0], prev_img, &prev, "direct: large rectangle");

	ls[1].visible = true;
	client_layer(ls[1].c, ls[1].x, ls[1].y, (uint32_t)ls[1].w, (uint32_t)ls[1].h, ls[1].z,
		     true);
	send_clear(&ls[1], 0x80ffffff);
	flip_check(ls, 2, &ls[1], prev_img, &prev, "composed: layer shown on top");
	send_rect(&ls[0], 5, 5, 20, 20, 0xffff0000);
	flip_check(ls, 2, &ls[0], prev_img, &prev, "composed: beside the upper layer");
	send_rect(&ls[0], 50, 40, 60, 10, 0xff0000ff);
	flip_check(ls, 2, &ls[0], prev_img, &prev, "composed: beneath the upper layer");
	ls[1].visible = false;
	client_layer(ls[1].c, ls[1].x, ls[1].y, (uint32_t)ls[1].w, (uint32_t)ls[1].h, ls[1].z,
		     false);
	flip_check(ls, 2, &ls[1], prev_img, &prev, "direct again: upper layer hidden");
	send_rect(&ls[0], 120, 90, 30, 20, 0xff808080);
	flip_check(ls, 2, &ls[0], prev_img, &prev, "direct again: small rectangle");
out:
	free(prev_img);
	model_close(&ls[0]);
	model_close(&ls[1]);
}

int main(void)
{
	if (daemon_start(&d, "160x120", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(translucent_layer_over_background);
	RUN(direct_and_composed_frames_on_both_pages);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
