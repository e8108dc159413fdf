/* SPDX-License-Identifier: MIT */
/*
 * The compositor and its row blend against per-pixel references:
 * raster_compose_row is SRC_OVER for every alpha; layers stack in z order
 * (equal z: the later layer on top); a frame of translucent layers at any
 * offsets is the per-pixel SRC_OVER of all of them on black, whether layers
 * are skipped beneath an opaque one or not; only damage is recomposed; a
 * full-screen opaque layer is presented directly and the shadow catches up.
 */
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "compositor.h"
#include "layer.h"
#include "raster.h"

#define W 40
#define H 30

/* A premultiplied pixel of alpha a with random channels (each <= a). */
static uint32_t random_pixel(unsigned *seed, uint32_t a)
{
	uint32_t p = a << 24;

	for (int shift = 0; shift < 24; shift += 8)
		p |= (uint32_t)rand_r(seed) % (a + 1) << shift;
	return p;
}

/* SRC_OVER of premultiplied src onto XRGB dst, one channel at a time. */
static uint32_t over_reference(uint32_t src, uint32_t dst)
{
	uint32_t ia = 255 - (src >> 24), out = 0;

	if (!src)
		return dst;
	for (int shift = 0; shift < 24; shift += 8) {
		uint32_t s = src >> shift & 0xff, d = dst >> shift & 0xff;

		out |= (s + (d * ia + 127) / 255) << shift;
	}
	return out;
}

static void compose_row_is_src_over_for_every_alpha(void)
{
	unsigned seed = 3;
	uint32_t src[67], dst[67], want[67];

	for (uint32_t a = 0; a < 256; a++) {
		for (size_t n = 0; n <= 67; n += 1 + n / 8) {
			for (size_t i = 0; i < n; i++) {
				int kind = rand_r(&seed) % 4;

				/* Mostly alpha a; some transparent and opaque pixels mix groups. */
				src[i] = random_pixel(&seed, kind == 0 ? 0 : kind == 1 ? 255 : a);
				dst[i] = (uint32_t)rand_r(&seed) & 0xffffff;
				want[i] = over_reference(src[i], dst[i]);
			}
			raster_compose_row(dst, src, n);
			for (size_t i = 0; i < n; i++) {
				if (dst[i] != want[i]) {
					CHECK(0,
					      "alpha %u, n %zu, pixel %zu: src %08x gives %08x, "
					      "want %08x",
					      a, n, i, src[i], dst[i], want[i]);
					return;
				}
			}
		}
	}
}

static void compose_row_leaves_pixels_past_n_alone(void)
{
	uint32_t src[9], dst[9];

	for (int i = 0; i < 9; i++) {
		src[i] = 0x80402010u;
		dst[i] = 0x00abcdefu;
	}
	raster_compose_row(dst, src, 5);
	CHECK(dst[4] != 0x00abcdefu, "pixel 4 blended");
	for (int i = 5; i < 9; i++)
		CHECK(dst[i] == 0x00abcdefu, "pixel %d: %08x", i, dst[i]);
}

struct scene {
	struct compositor c;
	struct layer l[4];
	const struct layer *order[4];
	size_t n;
};

/* A presented layer of w x h at (x, y) with z: random pixels when seed is given, else argb. */
static struct layer *add_layer(struct scene *s, int32_t x, int32_t y, uint32_t w, uint32_t h,
			       int32_t z, uint32_t argb, unsigned *seed)
{
	struct layer_geom g = {x, y, w, h, z, true};
	struct layer *l = &s->l[s->n];
	struct damage out;

	CHECK(layer_init(l, &g, (uint32_t)s->n) == 0, "layer_init");
	layer_begin_draw(l, true);
	if (seed) {
		for (size_t i = 0; i < (size_t)w * h; i++)
			l->draw.pixels[i] = random_pixel(seed, (uint32_t)rand_r(seed) % 256);
	} else {
		raster_clear(&l->draw, &l->draw.clip, argb);
		layer_note_clear(l, l->draw.clip, argb);
	}
	layer_damage(l, l->draw.clip);
	damage_clear(&out);
	CHECK(layer_present(l, &out) == 0, "layer_present");
	compositor_damage(&s->c, &out);
	s->order[s->n] = l;
	return &s->l[s->n++];
}

static void scene_init(struct scene *s)
{
	memset(s, 0, sizeof(*s));
	CHECK(compositor_init(&s->c, W, H) == 0, "compositor_init");
}

static void scene_finish(struct scene *s)
{
	for (size_t i = 0; i < s->n; i++)
		layer_finish(&s->l[i]);
	compositor_finish(&s->c);
}

static void compose(struct scene *s)
{
	const struct layer *order[4];

	memcpy(order, s->order, sizeof(order));
	compositor_compose(&s->c, order, s->n);
	compositor_damage_done(&s->c);
}

static uint32_t frame_at(const struct compositor *c, int x, int y)
{
	return c->frame[(size_t)y * (size_t)c->frame_stride + (size_t)x] & 0xffffff;
}

/* The frame as SRC_OVER of every layer that covers (x, y), bottom to top (sorted). */
static uint32_t reference_at(const struct layer **sorted, size_t n, int x, int y)
{
	uint32_t px = 0;

	for (size_t i = 0; i < n; i++) {
		const struct layer *l = sorted[i];
		int lx = x - l->cur.x, ly = y - l->cur.y;

		if (l->cur.visible && lx >= 0 && ly >= 0 && lx < (int)l->cur.w &&
		    ly < (int)l->cur.h)
			px = over_reference(l->shown.pixels[(size_t)ly * l->shown.stride + lx], px);
	}
	return px;
}

/* Every pixel of the frame equals the reference of sorted; reports the first miss. */
static void check_frame(const struct compositor *c, const struct layer **sorted, size_t n,
			const char *what)
{
	for (int y = 0; y < H; y++) {
		for (int x = 0; x < W; x++) {
			uint32_t got = frame_at(c, x, y), want = reference_at(sorted, n, x, y);

			if (got != want) {
				CHECK(0, "%s: (%d, %d) is %06x, want %06x", what, x, y, got, want);
				return;
			}
		}
	}
}

static void higher_z_and_later_layers_lie_on_top(void)
{
	struct scene s;
	const struct layer *sorted[3];

	scene_init(&s);
	add_layer(&s, 0, 0, 20, 20, 5, 0xffff0000u, NULL);   /* red, z 5 */
	add_layer(&s, 10, 10, 20, 20, 1, 0xff00ff00u, NULL); /* green, z 1: beneath red */
	add_layer(&s, 15, 15, 20, 10, 5, 0xff0000ffu, NULL); /* blue, z 5, later: above red */
	compose(&s);
	CHECK(frame_at(&s.c, 12, 12) == 0xff0000, "red over green: %06x", frame_at(&s.c, 12, 12));
	CHECK(frame_at(&s.c, 25, 12) == 0x00ff00, "green alone: %06x", frame_at(&s.c, 25, 12));
	CHECK(frame_at(&s.c, 16, 16) == 0x0000ff, "blue over red: %06x", frame_at(&s.c, 16, 16));
	CHECK(frame_at(&s.c, 35, 2) == 0x000000, "background: %06x", frame_at(&s.c, 35, 2));
	sorted[0] = &s.l[1];
	sorted[1] = &s.l[0];
	sorted[2] = &s.l[2];
	check_frame(&s.c, sorted, 3, "z order");
	scene_finish(&s);
}

static void translucent_layers_are_src_over_of_each_pixel(void)
{
	unsigned seed = 11;

	for (int round = 0; round < 20; round++) {
		struct scene s;
		const struct layer *sorted[4];

		scene_init(&s);
		for (int i = 0; i < 4; i++) {
			int32_t x = rand_r(&seed) % (W + 10) - 10,
				y = rand_r(&seed) % (H + 10) - 10;

			add_layer(&s, x, y, 1 + (uint32_t)rand_r(&seed) % 30,
				  1 + (uint32_t)rand_r(&seed) % 25, i, 0, &seed);
			sorted[i] = &s.l[i];
		}
		compose(&s);
		check_frame(&s.c, sorted, 4, "translucent layers");
		scene_finish(&s);
	}
}

static void layers_beneath_an_opaque_one_change_nothing(void)
{
	unsigned seed = 5;
	struct scene s;
	const struct layer *sorted[4];

	scene_init(&s);
	add_layer(&s, 0, 0, W, H, 0, 0, &seed);		   /* translucent, covered */
	add_layer(&s, 5, 5, 20, 15, 1, 0, &seed);	   /* translucent, covered */
	add_layer(&s, 2, 3, 30, 20, 2, 0xff336699u, NULL); /* opaque, covers both's middle */
	add_layer(&s, 10, 8, 25, 20, 3, 0, &seed);	   /* translucent on top */
	for (int i = 0; i < 4; i++)
		sorted[i] = &s.l[i];
	compose(&s);
	CHECK(s.l[2].shown_opaque, "the solid layer is known to be opaque");
	check_frame(&s.c, sorted, 4, "with covered layers");
	scene_finish(&s);
}

static void only_damage_is_recomposed(void)
{
	struct scene s;
	struct damage d;

	scene_init(&s);
	add_layer(&s, 0, 0, W, H, 0, 0x80ff0000u, NULL);
	compose(&s);
	/* Change the published pixels behind the compositor's back, damage one rectangle. */
	raster_clear(&s.l[0].shown, &s.l[0].shown.clip, 0x800000ffu);
	damage_clear(&d);
	damage_add(&d, (struct raster_rect){4, 5, 9, 7});
	compositor_damage(&s.c, &d);
	compose(&s);
	CHECK(frame_at(&s.c, 4, 5) == 0x000080, "damaged pixel: %06x", frame_at(&s.c, 4, 5));
	CHECK(frame_at(&s.c, 8, 6) == 0x000080, "damaged pixel: %06x", frame_at(&s.c, 8, 6));
	CHECK(frame_at(&s.c, 9, 6) == 0x800000, "undamaged pixel: %06x", frame_at(&s.c, 9, 6));
	CHECK(frame_at(&s.c, 4, 7) == 0x800000, "undamaged pixel: %06x", frame_at(&s.c, 4, 7));
	scene_finish(&s);
}

static void a_full_screen_opaque_layer_is_the_frame(void)
{
	struct scene s;
	const struct layer *sorted[1];

	scene_init(&s);
	add_layer(&s, -3, -2, W + 5, H + 4, 0, 0xff204060u, NULL);
	compose(&s);
	CHECK(s.c.direct == &s.l[0], "presented directly");
	CHECK(s.c.frame == s.l[0].shown.pixels + 2 * s.l[0].shown.stride + 3,
	      "the frame starts at the output's origin in the layer");
	CHECK(s.c.shadow[0] == 0, "the shadow is not written on the present path");
	sorted[0] = &s.l[0];
	check_frame(&s.c, sorted, 1, "direct frame");
	compositor_catch_up(&s.c);
	CHECK(s.c.frame == s.c.shadow && !s.c.direct, "back to the shadow");
	check_frame(&s.c, sorted, 1, "shadow after catching up");
	scene_finish(&s);
}

int main(void)
{
	RUN(compose_row_is_src_over_for_every_alpha);
	RUN(compose_row_leaves_pixels_past_n_alone);
	RUN(higher_z_and_later_layers_lie_on_top);
	RUN(translucent_layers_are_src_over_of_each_pixel);
	RUN(layers_beneath_an_opaque_one_change_nothing);
	RUN(only_damage_is_recomposed);
	RUN(a_full_screen_opaque_layer_is_the_frame);
	return check_done();
}
