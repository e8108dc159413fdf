/* SPDX-License-Identifier: MIT */
/*
 * Stencil buffers and masks: their checks (raster_target_check) and clears.
 * The test and the writes are made by target.c.
 */
#include <errno.h>
#include <string.h>

#include "target.h"

/* 0 when a byte buffer of w x h (stride >= w) is set, else -EINVAL. */
static int bytes_check(const uint8_t *v, int32_t w, int32_t h, int32_t stride)
{
	if (!v || w < 1 || w > RASTER_MAX_DIM || h < 1 || h > RASTER_MAX_DIM || stride < w)
		return -EINVAL;
	return 0;
}

static int stencil_check(const struct raster_stencil *st)
{
	return st ? bytes_check(st->v, st->width, st->height, st->stride) : -EINVAL;
}

int mask_check(const struct raster_mask *m)
{
	return m ? bytes_check(m->a, m->width, m->height, m->stride) : -EINVAL;
}

static int test_check(const struct raster_stencil_test *t)
{
	if (!t || (unsigned)t->func >= RASTER_STENCIL_FUNC_COUNT ||
	    (unsigned)t->op_fail >= RASTER_STENCIL_OP_COUNT ||
	    (unsigned)t->op_pass >= RASTER_STENCIL_OP_COUNT)
		return -EINVAL;
	return 0;
}

int raster_target_check(const struct raster_target *t, int32_t width, int32_t height)
{
	if (!t || (unsigned)t->mask_op >= RASTER_MASK_OP_COUNT)
		return -EINVAL;
	if (t->stencil && (stencil_check(t->stencil) || test_check(t->stencil_test) ||
			   t->stencil->width != width || t->stencil->height != height))
		return -EINVAL;
	if (t->clip_mask && (mask_check(t->clip_mask) || t->clip_mask->width != width ||
			     t->clip_mask->height != height))
		return -EINVAL;
	if (t->mask_out && (mask_check(t->mask_out) || t->mask_out->width != width ||
			    t->mask_out->height != height))
		return -EINVAL;
	return 0;
}

/* Every byte of v (w x h, stride) inside rect (all when NULL) set to x. */
static void bytes_clear(uint8_t *v, int32_t w, int32_t h, int32_t stride,
			const struct raster_rect *rect, uint8_t x)
{
	struct raster_rect r = raster_rect_of_size(w, h);

	if (rect)
		r = raster_rect_intersect(r, *rect);
	for (int32_t y = r.y0; y < r.y1 && r.x0 < r.x1; y++)
		memset(v + (size_t)y * (size_t)stride + (size_t)r.x0, x, (size_t)(r.x1 - r.x0));
}

int raster_stencil_clear(struct raster_stencil *stencil, const struct raster_rect *rect, uint8_t v)
{
	int err = stencil_check(stencil);

	if (!err)
		bytes_clear(stencil->v, stencil->width, stencil->height, stencil->stride, rect, v);
	return err;
}

int raster_mask_clear(struct raster_mask *mask, const struct raster_rect *rect, uint8_t a)
{
	int err = mask_check(mask);

	if (!err)
		bytes_clear(mask->a, mask->width, mask->height, mask->stride, rect, a);
	return err;
}
