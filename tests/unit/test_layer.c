/* SPDX-License-Identifier: MIT */
/*
 * Layers: geometry is published by present, not before; drawn rectangles
 * accumulate and come out of present in output coordinates (a move damages
 * the old and the new place); present publishes the drawn pixels; the
 * drawing surface catches up with the published one in begin_draw, except
 * inside the clip when the command overwrites it; opacity follows CLEARs;
 * a new size starts transparent and damaged whole. The extra buffers: none
 * (no memory) until first used, a depth buffer of the drawing surface's
 * size filled with FLT_MAX, counted in the layer's memory, freed by name,
 * with a new size and with the layer.
 */
#include <float.h>
#include <string.h>

#include "../check.h"
#include "layer.h"
#include "raster.h"

static uint32_t px(const struct raster_surface *s, int x, int y)
{
	return s->pixels[(size_t)y * s->stride + x];
}

static bool rect_eq(struct raster_rect a, struct raster_rect b)
{
	return a.x0 == b.x0 && a.y0 == b.y0 && a.x1 == b.x1 && a.y1 == b.y1;
}

/* Whether d lists exactly the one rectangle r. */
static bool damage_is(const struct damage *d, struct raster_rect r)
{
	return d->n == 1 && rect_eq(d->r[0], r);
}

static void init(struct layer *l, int32_t x, int32_t y, uint32_t w, uint32_t h)
{
	struct layer_geom g = {x, y, w, h, 0, true};

	CHECK(layer_init(l, &g, 1) == 0, "layer_init");
}

static void draw_rect(struct layer *l, struct raster_rect r, uint32_t argb)
{
	layer_begin_draw(l, false);
	raster_clear(&l->draw, &r, argb);
	layer_damage(l, r);
}

static void geometry_is_published_by_present(void)
{
	struct layer l;
	struct layer_geom g = {20, -3, 10, 6, 2, true};
	struct damage out = {0};

	init(&l, 1, 2, 10, 6);
	CHECK(rect_eq(layer_output_rect(&l), (struct raster_rect){1, 2, 11, 8}), "initial place");
	CHECK(layer_set_geometry(&l, &g) == 0, "set");
	CHECK(rect_eq(layer_output_rect(&l), (struct raster_rect){1, 2, 11, 8}),
	      "not moved before present");
	damage_clear(&out);
	CHECK(layer_present(&l, &out) == 0, "present");
	CHECK(rect_eq(layer_output_rect(&l), (struct raster_rect){20, -3, 30, 3}), "moved");
	CHECK(l.cur.z == 2, "z published");
	CHECK(out.n == 2, "a move damages the old and the new place: %zu", out.n);
	layer_finish(&l);
}

static void drawn_damage_comes_out_in_output_coordinates(void)
{
	struct layer l;
	struct damage out = {0};

	init(&l, 100, 50, 40, 30);
	layer_damage(&l, (struct raster_rect){1, 2, 5, 6});
	layer_damage(&l, (struct raster_rect){3, 4, 8, 9}); /* overlaps: merged */
	layer_damage(&l, (struct raster_rect){20, 20, 22, 21});
	damage_clear(&out);
	CHECK(layer_present(&l, &out) == 0, "present");
	CHECK(out.n == 2, "%zu rectangles", out.n);
	CHECK(rect_eq(out.r[0], (struct raster_rect){101, 52, 108, 59}) ||
		      rect_eq(out.r[1], (struct raster_rect){101, 52, 108, 59}),
	      "the merged pair, offset by the layer's place");
	damage_clear(&out);
	CHECK(layer_present(&l, &out) == 0 && out.n == 0, "nothing drawn, nothing damaged");
	layer_finish(&l);
}

static void an_invisible_layer_damages_nothing_until_shown(void)
{
	struct layer l;
	struct layer_geom g = {0, 0, 8, 8, 0, false};
	struct damage out = {0};

	init(&l, 0, 0, 8, 8);
	layer_set_geometry(&l, &g);
	damage_clear(&out);
	layer_present(&l, &out);
	CHECK(damage_is(&out, (struct raster_rect){0, 0, 8, 8}), "hiding damages its place");
	draw_rect(&l, (struct raster_rect){0, 0, 2, 2}, 0xffffffffu);
	damage_clear(&out);
	layer_present(&l, &out);
	CHECK(out.n == 0, "drawing while hidden: %zu rectangles", out.n);
	layer_finish(&l);
}

static void present_publishes_the_drawn_pixels(void)
{
	struct layer l;
	struct damage out = {0};

	init(&l, 0, 0, 8, 8);
	draw_rect(&l, (struct raster_rect){2, 2, 4, 4}, 0xff112233u);
	CHECK(px(&l.shown, 2, 2) == 0, "not shown before present");
	damage_clear(&out);
	layer_present(&l, &out);
	CHECK(px(&l.shown, 2, 2) == 0xff112233u && px(&l.shown, 3, 3) == 0xff112233u,
	      "shown after present: %08x", px(&l.shown, 2, 2));
	CHECK(px(&l.shown, 4, 4) == 0, "only what was drawn");
	CHECK(l.stale.n == 1, "the drawing surface lags by the presented damage");
	layer_finish(&l);
}

static void begin_draw_copies_the_stale_region_back(void)
{
	struct layer l;
	struct damage out = {0};

	init(&l, 0, 0, 8, 8);
	draw_rect(&l, (struct raster_rect){1, 1, 3, 3}, 0xff0000ffu);
	damage_clear(&out);
	layer_present(&l, &out);
	layer_begin_draw(&l, false);
	CHECK(px(&l.draw, 1, 1) == 0xff0000ffu && px(&l.draw, 2, 2) == 0xff0000ffu,
	      "caught up: %08x", px(&l.draw, 1, 1));
	CHECK(l.stale.n == 0, "nothing stale after catching up");
	/* Incremental drawing: the next frame keeps the first one's pixels. */
	draw_rect(&l, (struct raster_rect){5, 5, 6, 6}, 0xff00ff00u);
	layer_present(&l, &out);
	CHECK(px(&l.shown, 1, 1) == 0xff0000ffu && px(&l.shown, 5, 5) == 0xff00ff00u,
	      "both frames' pixels shown");
	layer_finish(&l);
}

static void a_clear_of_the_clip_skips_the_copy_inside_it(void)
{
	struct layer l;
	struct damage out = {0};

	init(&l, 0, 0, 8, 8);
	draw_rect(&l, (struct raster_rect){0, 0, 2, 2}, 0xff0000ffu); /* inside the clip below */
	draw_rect(&l, (struct raster_rect){5, 5, 8, 8}, 0xff00ff00u); /* crosses it */
	damage_clear(&out);
	layer_present(&l, &out);
	l.draw.clip = (struct raster_rect){0, 0, 6, 6};
	layer_begin_draw(&l, true);
	CHECK(px(&l.draw, 0, 0) == 0, "inside the clip: not copied (%08x)", px(&l.draw, 0, 0));
	CHECK(px(&l.draw, 7, 7) == 0xff00ff00u, "crossing the clip: copied (%08x)",
	      px(&l.draw, 7, 7));
	layer_finish(&l);
}

static void opacity_follows_clears(void)
{
	struct layer l;
	struct damage out = {0};
	struct raster_rect all = raster_rect_of_size(8, 8), part = {0, 0, 4, 8};

	init(&l, 0, 0, 8, 8);
	CHECK(!l.shown_opaque, "a new layer is transparent");
	layer_note_clear(&l, part, 0xff000000u);
	layer_present(&l, &out);
	CHECK(!l.shown_opaque, "an opaque clear of part of it");
	layer_note_clear(&l, all, 0xff000000u);
	CHECK(!l.shown_opaque, "not before present");
	layer_present(&l, &out);
	CHECK(l.shown_opaque, "an opaque clear of all of it");
	layer_note_clear(&l, part, 0xfe000000u);
	layer_present(&l, &out);
	CHECK(!l.shown_opaque, "a translucent clear forgets it");
	layer_finish(&l);
}

static void a_new_size_starts_transparent_and_damaged_whole(void)
{
	struct layer l;
	struct layer_geom g = {4, 4, 12, 5, 0, true};
	struct damage out = {0};

	init(&l, 4, 4, 8, 8);
	draw_rect(&l, raster_rect_of_size(8, 8), 0xffffffffu);
	layer_note_clear(&l, raster_rect_of_size(8, 8), 0xffffffffu);
	layer_present(&l, &out);
	l.draw.clip = (struct raster_rect){1, 1, 2, 2};
	CHECK(layer_set_geometry(&l, &g) == 0, "resize");
	CHECK(l.draw.width == 12 && l.draw.height == 5 && px(&l.draw, 0, 0) == 0,
	      "a transparent drawing surface of the new size");
	CHECK(rect_eq(l.draw.clip, raster_rect_of_size(12, 5)), "the clip reset");
	CHECK(damage_is(&l.pending, raster_rect_of_size(12, 5)), "pending damage is all of it");
	CHECK(l.shown.width == 8, "shown keeps the old size until present");
	damage_clear(&out);
	CHECK(layer_present(&l, &out) == 0, "present");
	CHECK(l.shown.width == 12 && l.shown.height == 5 && !l.shown_opaque, "published");
	layer_finish(&l);
}

static void a_layer_without_depth_holds_no_buffer_memory(void)
{
	struct layer l;
	struct layer_geom g = {0, 0, 10, 6, 0, true};

	init(&l, 0, 0, 10, 6);
	CHECK(buffers_bytes(&l.buffers) == 0 && !l.buffers.depth.z, "a buffer before first use");
	CHECK(layer_memory(&l, 10, 6) == layer_bytes(10, 6) && layer_bytes(10, 6) == 8 * 60,
	      "the layer holds %llu bytes, not its two surfaces' 480",
	      (unsigned long long)layer_memory(&l, 10, 6));
	draw_rect(&l, raster_rect_of_size(10, 6), 0xff00ff00u);
	CHECK(layer_set_geometry(&l, &g) == 0 && layer_memory(&l, 10, 6) == 480,
	      "drawing or moving allocated a buffer");
	layer_finish(&l);
}

static void the_depth_buffer_is_the_surfaces_size_and_farthest(void)
{
	struct layer l;
	struct raster_depth *d;
	float *z;
	bool far = true;

	init(&l, 0, 0, 7, 3);
	d = buffers_alloc(&l.buffers, PROTO_BUFFER_DEPTH, 7, 3) == 0 ? &l.buffers.depth : NULL;
	CHECK(d && d->z && d->width == 7 && d->height == 3 && d->stride >= 7,
	      "depth buffer not of the surface's size");
	for (int i = 0; d && i < 3 * d->stride; i++)
		far = far && (i % d->stride >= 7 || d->z[i] == FLT_MAX);
	CHECK(far, "a new depth buffer is not FLT_MAX everywhere");
	CHECK(buffers_bytes(&l.buffers) == 4 * 21 && buffers_kind_bytes(PROTO_BUFFER_DEPTH, 7, 3) == 84,
	      "depth buffer counted as %llu bytes", (unsigned long long)buffers_bytes(&l.buffers));
	CHECK(layer_memory(&l, 7, 3) == layer_bytes(7, 3) + 84, "the layer does not count it");
	CHECK(layer_memory(&l, 8, 3) == layer_bytes(8, 3),
	      "a new size would keep the buffer in the count");
	z = d ? d->z : NULL;
	if (z)
		z[4] = 0.5f;
	CHECK(z && buffers_alloc(&l.buffers, PROTO_BUFFER_DEPTH, 7, 3) == 0 &&
		      l.buffers.depth.z == z && z[4] == 0.5f,
	      "a second use allocated the buffer again");
	layer_finish(&l);
	CHECK(!l.buffers.depth.z && buffers_bytes(&l.buffers) == 0, "finish kept the buffer");
}

static void buffers_go_by_name_and_with_a_new_size(void)
{
	struct layer l;
	struct layer_geom same = {3, 3, 6, 4, 1, true}, bigger = {0, 0, 9, 4, 0, true};

	init(&l, 0, 0, 6, 4);
	CHECK(buffers_alloc(&l.buffers, PROTO_BUFFER_DEPTH, 6, 4) == 0, "allocate");
	buffers_free(&l.buffers, 0);
	CHECK(l.buffers.depth.z && buffers_bytes(&l.buffers) == 96,
	      "no bit freed the depth buffer");
	buffers_free(&l.buffers, PROTO_BUFFER_DEPTH);
	CHECK(!l.buffers.depth.z && buffers_bytes(&l.buffers) == 0, "FREE_BUFFERS kept it");
	CHECK(buffers_alloc(&l.buffers, PROTO_BUFFER_DEPTH, 6, 4) == 0, "allocate again");
	CHECK(layer_set_geometry(&l, &same) == 0 && buffers_bytes(&l.buffers) == 96,
	      "a move without a new size freed the buffer");
	CHECK(layer_set_geometry(&l, &bigger) == 0 && !l.buffers.depth.z,
	      "a new size kept a buffer of the old size");
	layer_finish(&l);
}

int main(void)
{
	RUN(geometry_is_published_by_present);
	RUN(drawn_damage_comes_out_in_output_coordinates);
	RUN(an_invisible_layer_damages_nothing_until_shown);
	RUN(present_publishes_the_drawn_pixels);
	RUN(begin_draw_copies_the_stale_region_back);
	RUN(a_clear_of_the_clip_skips_the_copy_inside_it);
	RUN(opacity_follows_clears);
	RUN(a_new_size_starts_transparent_and_damaged_whole);
	RUN(a_layer_without_depth_holds_no_buffer_memory);
	RUN(the_depth_buffer_is_the_surfaces_size_and_farthest);
	RUN(buffers_go_by_name_and_with_a_new_size);
	return check_done();
}
