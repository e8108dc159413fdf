/* SPDX-License-Identifier: MIT */
/*
 * Layers: a drawing surface, a published surface, publication by swapping
 * them, and a lazy catch-up of the drawing surface before it is drawn again.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "layer.h"

uint64_t layer_bytes(uint32_t w, uint32_t h)
{
	return 2 * 4 * (uint64_t)w * h;
}

uint64_t layer_memory(const struct layer *l, uint32_t w, uint32_t h)
{
	bool same = w == (uint32_t)l->draw.width && h == (uint32_t)l->draw.height;

	return layer_bytes(w, h) + (same ? buffers_bytes(&l->buffers) : 0);
}

static int surface_alloc(struct raster_surface *s, uint32_t w, uint32_t h)
{
	uint32_t *pixels = calloc((size_t)w * h, 4);

	if (!pixels)
		return -ENOMEM;
	free(s->pixels);
	s->pixels = pixels;
	s->width = (int32_t)w;
	s->height = (int32_t)h;
	s->stride = (int32_t)w;
	s->clip = raster_rect_of_size(s->width, s->height);
	return 0;
}

static void copy_rect(struct raster_surface *dst, const struct raster_surface *src,
		      struct raster_rect r)
{
	for (int32_t y = r.y0; y < r.y1; y++) {
		memcpy(dst->pixels + (size_t)y * dst->stride + r.x0,
		       src->pixels + (size_t)y * src->stride + r.x0, (size_t)(r.x1 - r.x0) * 4);
	}
}

static struct raster_rect geom_rect(const struct layer_geom *g)
{
	return (struct raster_rect){g->x, g->y, g->x + (int32_t)g->w, g->y + (int32_t)g->h};
}

static bool geom_equal(const struct layer_geom *a, const struct layer_geom *b)
{
	return a->x == b->x && a->y == b->y && a->w == b->w && a->h == b->h && a->z == b->z &&
	       a->visible == b->visible;
}

int layer_init(struct layer *l, const struct layer_geom *g, uint32_t seq)
{
	memset(l, 0, sizeof(*l));
	if (surface_alloc(&l->draw, g->w, g->h) < 0 || surface_alloc(&l->shown, g->w, g->h) < 0) {
		layer_finish(l);
		return -ENOMEM;
	}
	l->next = l->cur = *g;
	l->seq = seq;
	return 0;
}

void layer_finish(struct layer *l)
{
	free(l->draw.pixels);
	free(l->shown.pixels);
	l->draw.pixels = l->shown.pixels = NULL;
	buffers_finish(&l->buffers);
}

int layer_set_geometry(struct layer *l, const struct layer_geom *g)
{
	bool resize = g->w != (uint32_t)l->draw.width || g->h != (uint32_t)l->draw.height;

	if (resize) {
		if (surface_alloc(&l->draw, g->w, g->h) < 0)
			return -ENOMEM;
		buffers_finish(&l->buffers);
		l->draw_opaque = false;
		damage_clear(&l->stale);
		damage_clear(&l->pending);
		damage_add(&l->pending, raster_rect_of_size(l->draw.width, l->draw.height));
	}
	l->next = *g;
	return 0;
}

void layer_begin_draw(struct layer *l, bool overwrites_clip)
{
	for (size_t i = 0; i < l->stale.n; i++) {
		if (!overwrites_clip || !raster_rect_contains(l->draw.clip, l->stale.r[i]))
			copy_rect(&l->draw, &l->shown, l->stale.r[i]);
	}
	damage_clear(&l->stale);
}

void layer_damage(struct layer *l, struct raster_rect rect)
{
	damage_add(&l->pending, rect);
}

void layer_note_clear(struct layer *l, struct raster_rect rect, uint32_t argb)
{
	if (argb >> 24 != 0xff)
		l->draw_opaque = false;
	else if (raster_rect_contains(rect, raster_rect_of_size(l->draw.width, l->draw.height)))
		l->draw_opaque = true;
}

void layer_note_translucent(struct layer *l)
{
	l->draw_opaque = false;
}

/* The damage of this present in output coordinates. */
static void output_damage(const struct layer *l, bool moved, struct damage *out)
{
	struct raster_rect old = geom_rect(&l->cur), now = geom_rect(&l->next);

	if (moved) {
		if (l->cur.visible)
			damage_add(out, old);
		if (l->next.visible)
			damage_add(out, now);
		return;
	}
	if (!l->next.visible)
		return;
	for (size_t i = 0; i < l->pending.n; i++) {
		struct raster_rect r = l->pending.r[i];

		damage_add(out, (struct raster_rect){r.x0 + now.x0, r.y0 + now.y0, r.x1 + now.x0,
						     r.y1 + now.y0});
	}
}

/*
 * Swap the pixels of draw and shown (their clips stay): shown now holds the
 * drawing, and draw holds the previous frame, which lacks this present's
 * damage until layer_begin_draw() copies it back.
 */
static void swap_pixels(struct layer *l)
{
	uint32_t *p = l->draw.pixels;

	l->draw.pixels = l->shown.pixels;
	l->shown.pixels = p;
	l->stale = l->pending;
}

int layer_present(struct layer *l, struct damage *out)
{
	bool moved = !geom_equal(&l->cur, &l->next);

	if (l->shown.width != l->draw.width || l->shown.height != l->draw.height) {
		if (surface_alloc(&l->shown, (uint32_t)l->draw.width, (uint32_t)l->draw.height) < 0)
			return -ENOMEM;
	}
	if (l->pending.n) {
		layer_begin_draw(l, false);
		swap_pixels(l);
	}
	l->shown_opaque = l->draw_opaque;
	output_damage(l, moved, out);
	l->cur = l->next;
	damage_clear(&l->pending);
	return 0;
}

struct raster_rect layer_output_rect(const struct layer *l)
{
	return geom_rect(&l->cur);
}
