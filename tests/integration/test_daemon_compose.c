/* SPDX-License-Identifier: MIT */
/*
 * Composition of several clients' layers: overlapping translucent layers in
 * z order, restacking, hiding and an opaque layer covering the others,
 * against an expected frame computed here pixel by pixel in floating point
 * (non-premultiplied SRC_OVER onto a black background); and antialiased
 * drawing in a translucent layer against the rasterizer's own layers
 * blended here.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "harness.h"
#include "raster.h"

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

static void send_triangle(struct client *c, const struct proto_point p[3])
{
	uint8_t tail[4 + 3 * sizeof(struct proto_point)];
	struct proto_polygon poly = {1};
	uint32_t n = 3;

	memcpy(tail, &n, 4);
	memcpy(tail + 4, p, 3 * sizeof(*p));
	client_send(c, PROTO_POLYGON, 0, &poly, sizeof(poly), tail, sizeof(tail));
}

static void draw_triangle(struct raster_ctx *ctx, struct raster_surface *s, uint32_t argb,
			  const struct proto_point p[3])
{
	struct raster_style st = raster_style_default();
	struct raster_point q[3];
	uint32_t n = 3;

	for (int i = 0; i < 3; i++)
		q[i] = (struct raster_point){p[i].x, p[i].y};
	st.color = argb;
	raster_fill_polygon(ctx, s, q, &n, 1, &st);
}

/*
 * Antialiased drawing in a translucent layer over an opaque one: the shown
 * frame is the rasterizer's two layers blended here in floating point.
 */
static void antialiased_translucent_layer_over_opaque(void)
{
	static const struct proto_point back[3] = {{5.5f, 3.25f}, {150.75f, 60.5f}, {20.125f, 115}};
	static const struct proto_point front[3] = {
		{2.5f, 60.75f}, {50.25f, 1.5f}, {97.5f, 66.25f}};
	struct client *a = client_open(&d), *b = client_open(&d);
	uint32_t *pa = calloc(W * H, 4), *pb = calloc(100 * 70, 4);
	struct raster_surface sa = {pa, W, H, W, {0, 0, W, H}, NULL};
	struct raster_surface sb = {pb, 100, 70, 100, {0, 0, 100, 70}, NULL};
	struct raster_ctx *ctx = raster_ctx_create();
	struct front f = {0};
	int worst = 0;

	CHECK(a && b && pa && pb && ctx, "setup");
	if (!a || !b || !pa || !pb || !ctx)
		goto out;
	raster_clear(&sa, NULL, 0xff204060);
	draw_triangle(ctx, &sa, 0xffffd080, back);
	draw_triangle(ctx, &sb, 0x9040ff90, front);
	client_clear(a, 0xff204060);
	client_color(a, 0xffffd080);
	send_triangle(a, back);
	client_layer(b, 30, 20, 100, 70, 1, true);
	client_color(b, 0x9040ff90);
	send_triangle(b, front);
	CHECK(client_present_wait(a) > 0 && client_present_wait(b) > 0, "present");
	CHECK(front_read(&d, &f) == 0, "front page");
	for (int y = 0; f.xrgb && y < H; y++) {
		for (int x = 0; x < W; x++) {
			bool in = x >= 30 && x < 130 && y >= 20 && y < 90;
			uint32_t top = in ? pb[(y - 20) * 100 + x - 30] : 0, want = 0;
			double ia = 1 - (top >> 24) / 255.0;

			for (int sh = 0; sh < 24; sh += 8) {
				double v = (top >> sh & 0xff) + (pa[y * W + x] >> sh & 0xff) * ia;

				want |= (uint32_t)lround(v) << sh;
			}
			int e = pixel_diff(f.xrgb[y * W + x], want);
			worst = e > worst ? e : worst;
		}
	}
	CHECK(f.xrgb && worst <= 1, "largest difference from the blended layers: %d", worst);
out:
	front_free(&f);
	raster_ctx_destroy(ctx);
	free(pa);
	free(pb);
	client_close(a);
	client_close(b);
}

int main(void)
{
	if (daemon_start(&d, "160x120", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(overlapping_layers_compose_in_z_order);
	RUN(closed_client_layer_goes_away);
	RUN(antialiased_translucent_layer_over_opaque);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
