/* SPDX-License-Identifier: MIT */
/*
 * Composition of several clients' layers: overlapping translucent layers in
 * z order, restacking, hiding and an opaque layer covering the others,
 * against an expected frame computed here pixel by pixel in floating point
 * (non-premultiplied SRC_OVER onto a black background).
 */
#include <math.h>
#include <string.h>

#include "check.h"
#include "harness.h"

#define W 160
#define H 120

static struct daemon d;

/* One client's layer as the test sees it: a rectangle of one colour. */
struct flat_layer {
	int x, y, w, h, z;
	bool visible;
	uint32_t argb; /* not premultiplied */
	struct client *c;
};

static bool inside(const struct flat_layer *l, int x, int y)
{
	return l->visible && x >= l->x && x < l->x + l->w && y >= l->y && y < l->y + l->h;
}

/* The expected pixel: layers in ascending z (ties: the order given). */
static uint32_t expected(const struct flat_layer *ls, int n, int x, int y)
{
	double rgb[3] = {0, 0, 0};
	int order[8];

	for (int i = 0; i < n; i++)
		order[i] = i;
	for (int i = 1; i < n; i++) {
		for (int j = i; j > 0 && ls[order[j]].z < ls[order[j - 1]].z; j--) {
			int t = order[j];

			order[j] = order[j - 1];
			order[j - 1] = t;
		}
	}
	for (int k = 0; k < n; k++) {
		const struct flat_layer *l = &ls[order[k]];
		double a = (l->argb >> 24) / 255.0;

		if (!inside(l, x, y))
			continue;
		for (int ch = 0; ch < 3; ch++) {
			double v = (l->argb >> (16 - 8 * ch) & 0xff) / 255.0;

			rgb[ch] = v * a + rgb[ch] * (1 - a);
		}
	}
	return (uint32_t)lround(rgb[0] * 255) << 16 | (uint32_t)lround(rgb[1] * 255) << 8 |
	       (uint32_t)lround(rgb[2] * 255);
}

/* Present every layer, then compare the whole front page. */
static void check_frame(struct flat_layer *ls, int n, const char *what)
{
	struct front f;
	int bad = 0, worst = 0;

	for (int i = 0; i < n; i++) {
		client_layer(ls[i].c, ls[i].x, ls[i].y, (uint32_t)ls[i].w, (uint32_t)ls[i].h,
			     ls[i].z, ls[i].visible);
		CHECK(client_present_wait(ls[i].c) > 0, "%s: layer %d present", what, i);
	}
	CHECK(front_read(&d, &f) == 0, "%s: read front", what);
	for (int y = 0; f.xrgb && y < H; y++) {
		for (int x = 0; x < W; x++) {
			int e = pixel_diff(f.xrgb[y * W + x], expected(ls, n, x, y));

			worst = e > worst ? e : worst;
			if (e > 2 && bad++ == 0)
				CHECK(0, "%s: pixel (%d, %d) is %#06x, expected %#06x", what, x, y,
				      f.xrgb[y * W + x], expected(ls, n, x, y));
		}
	}
	CHECK(bad == 0, "%s: %d pixels off by more than 2 (worst %d)", what, bad, worst);
	front_free(&f);
}

static void paint(struct flat_layer *l)
{
	client_clear(l->c, l->argb);
}

static void overlapping_layers_compose_in_z_order(void)
{
	struct flat_layer ls[3] = {
		{0, 0, W, H, 0, true, 0xff203040, NULL},
		{20, 10, 80, 60, 5, true, 0x80ff2000, NULL},
		{60, 40, 90, 70, 3, true, 0xc01060ff, NULL},
	};

	for (int i = 0; i < 3; i++) {
		ls[i].c = client_open(&d);
		CHECK(ls[i].c, "client %d", i);
		if (!ls[i].c)
			goto out;
	}
	/* Size the layers before painting: a new size starts transparent. */
	for (int i = 0; i < 3; i++) {
		client_layer(ls[i].c, ls[i].x, ls[i].y, (uint32_t)ls[i].w, (uint32_t)ls[i].h,
			     ls[i].z, ls[i].visible);
		paint(&ls[i]);
	}
	check_frame(ls, 3, "z 0, 5, 3");
	ls[2].z = 9;
	check_frame(ls, 3, "restacked z 0, 5, 9");
	ls[1].visible = false;
	check_frame(ls, 3, "middle layer hidden");
	ls[1].visible = true;
	ls[0].z = 20;
	check_frame(ls, 3, "opaque layer on top covers all");
	ls[0].z = 0;
	ls[1].x = -30;
	ls[1].y = 90;
	check_frame(ls, 3, "layer moved partly off the output");
out:
	for (int i = 0; i < 3; i++)
		client_close(ls[i].c);
}

/* A layer that goes away leaves what was beneath it. */
static void closed_client_layer_goes_away(void)
{
	struct flat_layer ls[2] = {
		{0, 0, W, H, 0, true, 0xff405060, NULL},
		{30, 30, 50, 50, 1, true, 0xffffffff, NULL},
	};

	for (int i = 0; i < 2; i++) {
		ls[i].c = client_open(&d);
		CHECK(ls[i].c, "client %d", i);
		if (!ls[i].c)
			return;
		client_layer(ls[i].c, ls[i].x, ls[i].y, (uint32_t)ls[i].w, (uint32_t)ls[i].h,
			     ls[i].z, true);
		paint(&ls[i]);
	}
	check_frame(ls, 2, "two layers");
	client_close(ls[1].c);
	ls[1].visible = false;
	/* The next frame of the remaining client must not show the closed one. */
	client_color(ls[0].c, 0xff405060);
	check_frame(ls, 1, "after the top client closed");
	client_close(ls[0].c);
}

int main(void)
{
	if (daemon_start(&d, "160x120", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(overlapping_layers_compose_in_z_order);
	RUN(closed_client_layer_goes_away);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
