/* SPDX-License-Identifier: MIT */
/* Damage-driven composition of the published layers into the shadow frame. */
#include <errno.h>
#include <stdlib.h>

#include "compositor.h"
#include "convert.h"
#include "raster.h"

#define BACKGROUND 0x000000u

static struct raster_rect frame_rect(const struct compositor *c)
{
	return raster_rect_of_size((int32_t)c->width, (int32_t)c->height);
}

int compositor_init(struct compositor *c, uint32_t width, uint32_t height)
{
	c->shadow = calloc((size_t)width * height, 4);
	if (!c->shadow)
		return -ENOMEM;
	c->width = width;
	c->height = height;
	c->frame = c->shadow;
	c->frame_stride = (int32_t)width;
	c->direct = NULL;
	c->workers = NULL;
	damage_clear(&c->lag);
	damage_clear(&c->damage);
	damage_add(&c->damage, frame_rect(c));
	return 0;
}

void compositor_finish(struct compositor *c)
{
	free(c->shadow);
	c->shadow = NULL;
}

void compositor_damage(struct compositor *c, const struct damage *d)
{
	struct raster_rect frame = frame_rect(c);

	for (size_t i = 0; i < d->n; i++)
		damage_add(&c->damage, raster_rect_intersect(d->r[i], frame));
}

void compositor_damage_done(struct compositor *c)
{
	damage_clear(&c->damage);
}

static bool below(const struct layer *a, const struct layer *b)
{
	return a->cur.z < b->cur.z || (a->cur.z == b->cur.z && a->seq < b->seq);
}

/* Insertion sort bottom to top: few layers, often already in order. */
static void sort_layers(const struct layer **l, size_t n)
{
	for (size_t i = 1; i < n; i++) {
		const struct layer *key = l[i];
		size_t j = i;

		for (; j > 0 && below(key, l[j - 1]); j--)
			l[j] = l[j - 1];
		l[j] = key;
	}
}

/*
 * SRC_OVER of layer l onto the shadow inside r (output coordinates, inside
 * l), or a copy of it (copy: l is opaque, or lies on the black background).
 */
static void blend_layer(struct compositor *c, const struct layer *l, struct raster_rect r,
			bool copy)
{
	const struct raster_surface *s = &l->shown;
	int32_t n = r.x1 - r.x0;

	for (int32_t y = r.y0; y < r.y1; y++) {
		const uint32_t *src =
			s->pixels + (size_t)(y - l->cur.y) * s->stride + (r.x0 - l->cur.x);
		uint32_t *dst = c->shadow + (size_t)y * c->width + r.x0;

		if (copy)
			convert_row_xrgb(dst, src, (size_t)n);
		else
			raster_compose_row(dst, src, (size_t)n);
	}
}

static void fill(struct compositor *c, struct raster_rect r, uint32_t xrgb)
{
	for (int32_t y = r.y0; y < r.y1; y++) {
		uint32_t *dst = c->shadow + (size_t)y * c->width + r.x0;

		for (int32_t x = 0; x < r.x1 - r.x0; x++)
			dst[x] = xrgb;
	}
}

/* Index of the topmost visible layer that covers r opaquely, or n when none. */
static size_t opaque_base(const struct layer **l, size_t n, struct raster_rect r)
{
	for (size_t i = n; i-- > 0;) {
		if (l[i]->cur.visible && l[i]->shown_opaque &&
		    raster_rect_contains(layer_output_rect(l[i]), r))
			return i;
	}
	return n;
}

/* Index of the lowest visible layer from i on that touches r, or n when none. */
static size_t touching(const struct layer **l, size_t i, size_t n, struct raster_rect r)
{
	for (; i < n; i++) {
		if (l[i]->cur.visible && raster_rect_overlap(r, layer_output_rect(l[i])))
			return i;
	}
	return n;
}

/*
 * A premultiplied pixel over black is its own colour: a layer covering r
 * with nothing beneath it is copied, not blended onto a cleared background.
 */
_Static_assert(BACKGROUND == 0, "the background is black");

static void compose_rect(struct compositor *c, const struct layer **l, size_t n,
			 struct raster_rect r)
{
	size_t i = opaque_base(l, n, r);
	bool copy = i < n;

	if (!copy) {
		i = touching(l, 0, n, r);
		copy = i < n && raster_rect_contains(layer_output_rect(l[i]), r);
		if (!copy)
			fill(c, r, BACKGROUND);
	}
	for (; i < n; i = touching(l, i + 1, n, r)) {
		blend_layer(c, l[i], raster_rect_intersect(r, layer_output_rect(l[i])),
			    copy || l[i]->shown_opaque);
		copy = false;
	}
}

/* Work on rectangle r of the frame, from layers l[0, n). */
typedef void rect_fn(struct compositor *c, const struct layer **l, size_t n, struct raster_rect r);

/* A rectangle's rows in parts, one a thread (compositor.h). */
struct split {
	struct compositor *c;
	const struct layer **l;
	size_t n;
	struct raster_rect r;
	unsigned parts;
	rect_fn *fn;
};

static void split_part(void *arg, unsigned i)
{
	const struct split *sp = arg;
	struct raster_rect p = sp->r;
	int64_t h = sp->r.y1 - sp->r.y0;

	p.y0 = sp->r.y0 + (int32_t)(h * i / sp->parts);
	p.y1 = sp->r.y0 + (int32_t)(h * (i + 1) / sp->parts);
	sp->fn(sp->c, sp->l, sp->n, p);
}

static void in_parts(struct compositor *c, const struct layer **l, size_t n, struct raster_rect r,
		     rect_fn *fn)
{
	struct split sp = {c, l, n, r, workers_threads(c->workers), fn};
	uint64_t area = (uint64_t)(r.x1 - r.x0) * (uint64_t)(r.y1 - r.y0);

	if (sp.parts < 2 || area < COMPOSITOR_SPLIT_PIXELS || r.y1 - r.y0 < (int32_t)sp.parts)
		fn(c, l, n, r);
	else
		workers_run(c->workers, split_part, &sp, sp.parts);
}

/* The layer whose published surface is the whole frame, or NULL. */
static const struct layer *direct_layer(const struct compositor *c, const struct layer **l,
					size_t n)
{
	struct raster_rect frame = frame_rect(c);
	size_t top = n;

	for (size_t i = n; i-- > 0 && top == n;) {
		if (l[i]->cur.visible && raster_rect_overlap(layer_output_rect(l[i]), frame))
			top = i;
	}
	if (top == n || !l[top]->shown_opaque ||
	    !raster_rect_contains(layer_output_rect(l[top]), frame))
		return NULL;
	return l[top];
}

void compositor_compose(struct compositor *c, const struct layer **layers, size_t n)
{
	const struct layer *d;

	sort_layers(layers, n);
	d = direct_layer(c, layers, n);
	if (d) {
		/* The layer covers the frame: its offsets are <= 0. */
		c->frame = d->shown.pixels + (size_t)-d->cur.y * (size_t)d->shown.stride +
			   (size_t)-d->cur.x;
		c->frame_stride = d->shown.stride;
		c->direct = d;
		damage_add_all(&c->lag, &c->damage);
		return;
	}
	damage_add_all(&c->lag, &c->damage);
	for (size_t i = 0; i < c->lag.n; i++)
		in_parts(c, layers, n, c->lag.r[i], compose_rect);
	damage_clear(&c->lag);
	c->frame = c->shadow;
	c->frame_stride = (int32_t)c->width;
	c->direct = NULL;
}

/* The shadow's rows of r from the frame presented directly. */
static void catch_up_rect(struct compositor *c, const struct layer **l, size_t n,
			  struct raster_rect r)
{
	(void)l, (void)n;
	for (int32_t y = r.y0; y < r.y1; y++) {
		convert_row_xrgb(c->shadow + (size_t)y * c->width + r.x0,
				 c->frame + (size_t)y * (size_t)c->frame_stride + r.x0,
				 (size_t)(r.x1 - r.x0));
	}
}

void compositor_catch_up(struct compositor *c)
{
	if (!c->direct)
		return;
	for (size_t i = 0; i < c->lag.n; i++)
		in_parts(c, NULL, 0, c->lag.r[i], catch_up_rect);
	damage_clear(&c->lag);
	c->frame = c->shadow;
	c->frame_stride = (int32_t)c->width;
	c->direct = NULL;
}
