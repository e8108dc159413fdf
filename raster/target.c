/* SPDX-License-Identifier: MIT */
/*
 * A draw through a target: its coverage and colours captured on scratch
 * surfaces, then applied pixel by pixel with the stencil test, the clip
 * mask and the mask written, as raster.h's "Stencil, masks and colour
 * writes" says.
 *
 * The stencil test and its two ops are tables of the 256 stencil values,
 * made once a draw, so that a fragment's test and write are two loads.
 * The fragments of a draw are the pixels its captured coverage is not 0
 * at and the clip mask (when there is one) is not 0 at; the clip mask
 * multiplies the coverage first, c m / 255 rounded to whole 1/255, and
 * the blend then rounds once more, as it does at any coverage.
 */
#include <errno.h>
#include <string.h>

#include "blend.h"
#include "fill.h"
#include "target.h"

int target_scratch(struct raster_ctx *ctx, const struct raster_surface *s,
		   struct raster_rect box, int slot, struct raster_surface *out)
{
	struct raster_rect b = raster_rect_intersect(box, surface_box(s));
	size_t n = (size_t)s->width * (size_t)s->height;
	struct raster_buf *buf = &ctx->target_slot[slot];
	int err = raster_buf_reserve(buf, n * sizeof(uint32_t));

	if (err)
		return err;
	*out = (struct raster_surface){ buf->data, s->width, s->height, s->width, b, NULL };
	for (int32_t y = b.y0; y < b.y1; y++)
		memset(out->pixels + (size_t)y * (size_t)s->width + (size_t)b.x0, 0,
		       (size_t)(b.x1 - b.x0) * sizeof(uint32_t));
	return 0;
}

struct raster_rect target_box(const struct raster_surface *s, double x0, double y0, double x1,
			      double y1, double pad)
{
	struct raster_rect all = surface_box(s);

	if (!isfinite(x0 - pad) || !isfinite(y0 - pad) || !isfinite(x1 + pad) ||
	    !isfinite(y1 + pad))
		return all;
	return raster_rect_cover(x0 - pad, y0 - pad, x1 + pad, y1 + pad, all);
}

/* Whether (ref & mask) func (v & mask), rm = ref & mask. */
static bool stencil_passes(enum raster_stencil_func func, uint32_t rm, uint32_t vm)
{
	switch (func) {
	case RASTER_STENCIL_NEVER:
		return false;
	case RASTER_STENCIL_LESS:
		return rm < vm;
	case RASTER_STENCIL_LEQUAL:
		return rm <= vm;
	case RASTER_STENCIL_EQUAL:
		return rm == vm;
	case RASTER_STENCIL_GREATER:
		return rm > vm;
	case RASTER_STENCIL_GEQUAL:
		return rm >= vm;
	case RASTER_STENCIL_NOTEQUAL:
		return rm != vm;
	default:
		return true;
	}
}

static uint8_t stencil_op(enum raster_stencil_op op, uint8_t v, uint8_t ref)
{
	switch (op) {
	case RASTER_STENCIL_ZERO:
		return 0;
	case RASTER_STENCIL_REPLACE:
		return ref;
	case RASTER_STENCIL_INCR:
		return v == 255 ? 255 : v + 1;
	case RASTER_STENCIL_DECR:
		return v == 0 ? 0 : v - 1;
	case RASTER_STENCIL_INCR_WRAP:
		return (uint8_t)(v + 1);
	case RASTER_STENCIL_DECR_WRAP:
		return (uint8_t)(v - 1);
	case RASTER_STENCIL_INVERT:
		return (uint8_t)~v;
	default:
		return v;
	}
}

/* What a draw applies, made once: the stencil's tables, the buffers, the colour. */
struct apply {
	const struct raster_target *t;
	bool pass[256];
	uint8_t on_pass[256], on_fail[256];
	uint32_t color;
	enum raster_blend op;
	bool blend;
};

static void apply_init(struct apply *a, const struct raster_target *t, uint32_t color,
		       enum raster_blend op)
{
	*a = (struct apply){ .t = t, .color = color, .op = op, .blend = !t || !t->no_color };
	if (!t || !t->stencil)
		return;

	const struct raster_stencil_test *st = t->stencil_test;
	uint8_t wm = st->write_mask;

	for (uint32_t v = 0; v < 256; v++) {
		uint8_t keep = (uint8_t)(v & ~wm);

		a->pass[v] = stencil_passes(st->func, st->ref & st->mask, v & st->mask);
		a->on_pass[v] = keep | (stencil_op(st->op_pass, (uint8_t)v, st->ref) & wm);
		a->on_fail[v] = keep | (stencil_op(st->op_fail, (uint8_t)v, st->ref) & wm);
	}
}

/* a b / 255 of two bytes, correctly rounded. */
static uint32_t mul255(uint32_t a, uint32_t b)
{
	return blend_mul(a, b) & 255;
}

/* mask_op of coverage c onto the mask value m. */
static uint8_t mask_write(enum raster_mask_op op, uint32_t m, uint32_t c)
{
	switch (op) {
	case RASTER_MASK_REPLACE:
		return (uint8_t)c;
	case RASTER_MASK_INTERSECT:
		return (uint8_t)mul255(m, c);
	case RASTER_MASK_UNION:
		return (uint8_t)(c + mul255(m, 255 - c));
	default:
		return (uint8_t)mul255(m, 255 - c);
	}
}

/* The rows of one pixel row y that a draw reads and writes (NULL: none). */
struct row {
	uint32_t *d;
	const uint32_t *cov, *colors;
	uint8_t *stencil, *mask_out;
	const uint8_t *clip_mask;
};

static struct row row_at(const struct apply *a, struct raster_surface *s, int32_t y,
			 const struct raster_surface *cov, const struct raster_surface *colors)
{
	const struct raster_target *t = a->t;
	struct row r = {
		.d = s->pixels + (size_t)y * (size_t)s->stride,
		.cov = cov->pixels + (size_t)y * (size_t)cov->stride,
	};

	if (colors)
		r.colors = colors->pixels + (size_t)y * (size_t)colors->stride;
	if (t && t->stencil)
		r.stencil = t->stencil->v + (size_t)y * (size_t)t->stencil->stride;
	if (t && t->mask_out)
		r.mask_out = t->mask_out->a + (size_t)y * (size_t)t->mask_out->stride;
	if (t && t->clip_mask)
		r.clip_mask = t->clip_mask->a + (size_t)y * (size_t)t->clip_mask->stride;
	return r;
}

/* The pixel's blend at captured coverage c0, clip mask m, final coverage c. */
static void blend_fragment(const struct apply *a, const struct row *r, int32_t x, uint32_t c0,
			   uint32_t m, uint32_t c)
{
	if (!r->colors) {
		blend_op_pixel(r->d + x, a->color, c, a->op);
		return;
	}
	if (a->op == RASTER_BLEND_SRC)
		r->d[x] = blend_src_masked(r->d[x], r->colors[x], c0, m);
	else
		blend_op_pixel(r->d + x, r->colors[x], m, a->op);
}

/* One fragment: the pixel x of row r, whose captured coverage c0 is not 0. */
static void fragment(const struct apply *a, const struct row *r, int32_t x, uint32_t c0)
{
	uint32_t m = 255, c = c0;

	if (r->clip_mask) {
		m = r->clip_mask[x];
		if (!m) {
			if (r->mask_out)
				r->mask_out[x] = mask_write(a->t->mask_op, r->mask_out[x], 0);
			return;
		}
		c = mul255(c0, m);
	}
	if (r->stencil) {
		uint8_t v = r->stencil[x];

		if (a->pass[v]) {
			r->stencil[x] = a->on_pass[v];
		} else {
			r->stencil[x] = a->on_fail[v];
			c = m = 0;
		}
	}
	if (r->mask_out)
		r->mask_out[x] = mask_write(a->t->mask_op, r->mask_out[x], c);
	if (a->blend && m && c)
		blend_fragment(a, r, x, c0, m, c);
}

/* Whether mask_op sets the mask where the draw does not reach. */
static bool mask_clears(const struct raster_target *t)
{
	return t && t->mask_out &&
	       (t->mask_op == RASTER_MASK_REPLACE || t->mask_op == RASTER_MASK_INTERSECT);
}

static void apply_row(const struct apply *a, const struct row *r, int32_t x0, int32_t x1)
{
	bool clears = mask_clears(a->t);

	for (int32_t x = x0; x < x1;) {
		int32_t e = x;

		while (e < x1 && !(r->cov[e] >> 24))
			e++;
		if (clears && e > x)
			memset(r->mask_out + x, 0, (size_t)(e - x));
		if (e == x1)
			break;
		fragment(a, r, e, r->cov[e] >> 24);
		x = e + 1;
	}
}

/* mask_out zeroed over clip ∩ surface outside box (box inside it). */
static void clear_outside(struct raster_mask *mo, struct raster_rect all, struct raster_rect box)
{
	for (int32_t y = all.y0; y < all.y1; y++) {
		uint8_t *row = mo->a + (size_t)y * (size_t)mo->stride;

		if (raster_rect_empty(box) || y < box.y0 || y >= box.y1) {
			memset(row + all.x0, 0, (size_t)(all.x1 - all.x0));
			continue;
		}
		memset(row + all.x0, 0, (size_t)(box.x0 - all.x0));
		memset(row + box.x1, 0, (size_t)(all.x1 - box.x1));
	}
}

void target_apply(struct raster_surface *s, struct raster_rect box,
		  const struct raster_surface *cov, const struct raster_surface *colors,
		  uint32_t color, enum raster_blend op)
{
	struct raster_rect all = surface_box(s);
	struct apply a;

	box = raster_rect_intersect(box, all);
	apply_init(&a, s->target, color, op);
	if (mask_clears(s->target) && !raster_rect_empty(all))
		clear_outside(s->target->mask_out, all, box);
	for (int32_t y = box.y0; y < box.y1; y++) {
		struct row r = row_at(&a, s, y, cov, colors);

		apply_row(&a, &r, box.x0, box.x1);
	}
}

/* Depth values over box copied from src to dst (strides in floats). */
static void copy_depth(float *dst, size_t dst_stride, const float *src, size_t src_stride,
		       struct raster_rect box)
{
	for (int32_t y = box.y0; y < box.y1; y++)
		memcpy(dst + (size_t)y * dst_stride + (size_t)box.x0,
		       src + (size_t)y * src_stride + (size_t)box.x0,
		       (size_t)(box.x1 - box.x0) * sizeof(float));
}

/* The colour pass onto colors, the depth it writes put back as it was. */
static int color_pass(struct raster_ctx *ctx, const struct target_draw *d,
		      struct raster_surface *colors, struct raster_rect box)
{
	struct raster_style st = *d->style;
	struct raster_depth *z = d->depth;
	size_t w = (size_t)colors->width;

	st.blend = RASTER_BLEND_SRC_OVER;
	if (z)
		copy_depth(ctx->target_depth.data, w, z->z, (size_t)z->stride, box);

	int err = d->draw(ctx, colors, &st, d->arg, false);

	if (z)
		copy_depth(z->z, (size_t)z->stride, ctx->target_depth.data, w, box);
	return err;
}

static int check(const struct raster_ctx *ctx, const struct raster_surface *s,
		 const struct target_draw *d)
{
	int err = raster_surface_check(s);

	if (!err)
		err = raster_target_check(s->target, s->width, s->height);
	if (!err)
		err = raster_style_check(d->style);
	if (!err && (!ctx || (d->depth && (d->depth->width != s->width ||
					  d->depth->height != s->height || !d->depth->z ||
					  d->depth->stride < d->depth->width))))
		err = -EINVAL;
	return err;
}

int target_draw(struct raster_ctx *ctx, struct raster_surface *s, const struct target_draw *d)
{
	int err = check(ctx, s, d);

	if (err)
		return err;

	struct raster_rect box = raster_rect_intersect(d->box, surface_box(s));
	bool colors = d->colors;
	struct raster_surface cov, col;
	struct raster_depth *z = colors ? d->depth : NULL;

	err = target_scratch(ctx, s, box, 0, &cov);
	if (!err && colors)
		err = target_scratch(ctx, s, box, 1, &col);
	if (!err && z)
		err = raster_buf_reserve(&ctx->target_depth, (size_t)s->width *
								(size_t)s->height * sizeof(float));
	if (!err && colors)
		err = color_pass(ctx, d, &col, box);
	if (err)
		return err;

	struct raster_style st = *d->style;

	st.color = 0xffffffffu;
	st.blend = RASTER_BLEND_SRC_OVER;
	err = d->draw(ctx, &cov, &st, d->arg, true);
	if (err)
		return err;
	target_apply(s, box, &cov, colors ? &col : NULL, blend_premultiply(d->style->color),
		     d->style->blend);
	return 0;
}
