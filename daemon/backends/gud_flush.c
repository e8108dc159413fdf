/* SPDX-License-Identifier: MIT */
/* A GUD flush plan: damage to rectangles to bands to device pixels to LZ4 (see gud_flush.h). */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <lz4.h>

#include "convert.h"
#include "gud_flush.h"
#include "proto.h"
#include "raster.h"

/* The formats convert.c writes with the same bytes. */
static uint32_t proto_of(uint8_t format)
{
	switch (format) {
	case GUD_FORMAT_RGB565:
		return PROTO_FORMAT_RGB565;
	case GUD_FORMAT_RGB888:
		return PROTO_FORMAT_RGB888;
	case GUD_FORMAT_XRGB8888:
		return PROTO_FORMAT_XRGB8888;
	case GUD_FORMAT_ARGB8888:
		return PROTO_FORMAT_ARGB8888;
	}
	return 0;
}

/* BT.601 luma in 1/256: 0.299, 0.587, 0.114 -> 77, 150, 29 (sum 256). */
static uint32_t luma(uint32_t p)
{
	return (77 * (p >> 16 & 0xff) + 150 * (p >> 8 & 0xff) + 29 * (p & 0xff) + 128) >> 8;
}

/* v (0..255) rounded to 0..max. */
static uint32_t level(uint32_t v, uint32_t max)
{
	return (v * max + 127) / 255;
}

static uint8_t pixel_byte(uint8_t format, uint32_t p)
{
	if (format == GUD_FORMAT_R8)
		return (uint8_t)luma(p);
	return (uint8_t)(level(p >> 16 & 0xff, 7) << 5 | level(p >> 8 & 0xff, 7) << 2 |
			 level(p & 0xff, 3));
}

/* One row of a sub-byte format: bits per pixel, the leftmost in the high bits. */
static void row_packed(uint8_t format, unsigned bits, uint8_t *dst, const uint32_t *src, uint32_t n)
{
	unsigned per_byte = 8 / bits;

	memset(dst, 0, ((size_t)n * bits + 7) / 8);
	for (uint32_t x = 0; x < n; x++) {
		uint32_t p = src[x], v;

		if (format == GUD_FORMAT_R1)
			v = luma(p) >= 128;
		else
			v = (p >> 23 & 1) << 2 | (p >> 15 & 1) << 1 | (p >> 7 & 1);
		dst[x / per_byte] |= (uint8_t)(v << ((per_byte - 1 - x % per_byte) * bits));
	}
}

void gud_convert_rect(uint8_t format, uint8_t *dst, const uint32_t *frame, int32_t stride,
		      struct raster_rect r)
{
	unsigned bits = gud_format_bits(format);
	uint32_t w = (uint32_t)(r.x1 - r.x0);
	size_t pitch = gud_format_pitch(format, w);
	const uint32_t *src = frame + (size_t)r.y0 * (size_t)stride + r.x0;

	if (!bits || raster_rect_empty(r))
		return;
	if (proto_of(format)) {
		/* convert.c writes at the rectangle's coordinates: give it the rectangle at 0, 0.
		 */
		struct raster_rect at0 = {0, 0, (int32_t)w, r.y1 - r.y0};

		convert_rect(proto_of(format), dst, pitch, src, stride, at0, false);
		return;
	}
	for (int32_t y = r.y0; y < r.y1; y++, src += stride, dst += pitch) {
		if (bits < 8) {
			row_packed(format, bits, dst, src, w);
			continue;
		}
		for (uint32_t x = 0; x < w; x++)
			dst[x] = pixel_byte(format, src[x]);
	}
}

static uint64_t rect_bytes(uint8_t format, struct raster_rect r)
{
	if (raster_rect_empty(r))
		return 0;
	return (uint64_t)gud_format_pitch(format, (uint32_t)(r.x1 - r.x0)) *
	       (uint64_t)(r.y1 - r.y0);
}

static uint64_t rect_cost(uint8_t format, struct raster_rect r)
{
	return rect_bytes(format, r) + GUD_FLUSH_RECT_COST;
}

static uint64_t rects_cost(uint8_t format, const struct raster_rect *r, size_t n)
{
	uint64_t cost = 0;

	for (size_t i = 0; i < n; i++)
		cost += rect_cost(format, r[i]);
	return cost;
}

/* Merge r[a] and r[b] into r[a]; drop r[b] and every other rectangle the merge covers. */
static size_t merge(struct raster_rect *r, size_t n, size_t a, size_t b)
{
	struct raster_rect m = raster_rect_union(r[a], r[b]);
	size_t k = 0;

	for (size_t i = 0; i < n; i++) {
		if (i != a && raster_rect_contains(m, r[i]))
			continue;
		r[k++] = i == a ? m : r[i];
	}
	return k;
}

/* Greedy: merge the pair saving the most while some merge costs no more than its two parts. */
static size_t merge_near(uint8_t format, struct raster_rect *r, size_t n)
{
	for (;;) {
		size_t best_a = 0, best_b = 0;
		int64_t best = -1;

		for (size_t a = 0; a < n; a++) {
			for (size_t b = a + 1; b < n; b++) {
				int64_t saving =
					(int64_t)(rect_cost(format, r[a]) +
						  rect_cost(format, r[b])) -
					(int64_t)rect_cost(format, raster_rect_union(r[a], r[b]));

				if (saving > best) {
					best = saving;
					best_a = a;
					best_b = b;
				}
			}
		}
		if (best < 0)
			return n;
		n = merge(r, n, best_a, best_b);
	}
}

size_t gud_flush_rects(const struct gud_flush_params *p, const struct damage *damage,
		       struct raster_rect out[DAMAGE_MAX_RECTS])
{
	int32_t block = (int32_t)gud_format_block(p->format);
	struct raster_rect bound = {0, 0, 0, 0};
	size_t n = 0;

	for (size_t i = 0; i < damage->n && i < DAMAGE_MAX_RECTS; i++) {
		struct raster_rect r = damage->r[i];

		if (raster_rect_empty(r))
			continue;
		r.x0 -= r.x0 % block;
		bound = n ? raster_rect_union(bound, r) : r;
		out[n++] = r;
	}
	if (n == 0 || p->mode == GUD_FLUSH_BOUNDING) {
		out[0] = bound;
		return n ? 1 : 0;
	}
	n = merge_near(p->format, out, n);
	if (rects_cost(p->format, out, n) > rect_cost(p->format, bound)) {
		out[0] = bound;
		n = 1;
	}
	return n;
}

static int grow(void **buf, size_t *cap, size_t need, size_t elem)
{
	void *p;

	if (need <= *cap)
		return 0;
	p = realloc(*buf, need * elem);
	if (!p)
		return -ENOMEM;
	*buf = p;
	*cap = need;
	return 0;
}

/* The widest strip of a rectangle whose one row fits the buffer, a multiple of the block. */
static uint32_t strip_width(uint8_t format, uint32_t width, uint32_t max_buffer)
{
	uint64_t fit = (uint64_t)max_buffer * 8 / gud_format_bits(format);

	fit -= fit % gud_format_block(format);
	return fit < width ? (uint32_t)fit : width;
}

/* Bands of r: strips as wide as a row fits, each cut into as many rows as fit. */
static size_t count_bands(uint8_t format, struct raster_rect r, uint32_t max_buffer)
{
	uint32_t w = (uint32_t)(r.x1 - r.x0), h = (uint32_t)(r.y1 - r.y0);
	uint32_t sw = strip_width(format, w, max_buffer);
	size_t rows = max_buffer / gud_format_pitch(format, sw);
	size_t strips = (w + sw - 1) / sw;

	return strips * ((h + rows - 1) / rows);
}

/* Append band b of the plan's rectangle: convert, then LZ4 when it comes out smaller. */
static void fill_band(struct gud_flush_plan *plan, const struct gud_flush_params *p,
		      const uint32_t *frame, int32_t stride, struct raster_rect b, size_t *offset)
{
	struct gud_flush_band *band = &plan->band[plan->nbands++];
	size_t len = (size_t)rect_bytes(p->format, b);
	uint8_t *out = plan->data + *offset;
	int packed = 0;

	band->req = (struct gud_set_buffer){
		.x = (uint32_t)b.x0,
		.y = (uint32_t)b.y0,
		.width = (uint32_t)(b.x1 - b.x0),
		.height = (uint32_t)(b.y1 - b.y0),
		.length = (uint32_t)len,
	};
	band->offset = *offset;
	band->size = len;
	if (p->lz4 && len > 1) {
		gud_convert_rect(p->format, plan->scratch, frame, stride, b);
		packed = LZ4_compress_default((const char *)plan->scratch, (char *)out, (int)len,
					      (int)len - 1);
	}
	if (packed > 0) {
		band->req.compression = GUD_COMPRESSION_LZ4;
		band->req.compressed_length = (uint32_t)packed;
		band->size = (size_t)packed;
	} else if (p->lz4 && len > 1) {
		memcpy(out, plan->scratch, len);
	} else {
		gud_convert_rect(p->format, out, frame, stride, b);
	}
	*offset += band->size;
	plan->pixel_bytes += len;
	plan->bulk_bytes += band->size;
}

static void add_bands(struct gud_flush_plan *plan, const struct gud_flush_params *p,
		      const uint32_t *frame, int32_t stride, struct raster_rect r,
		      uint32_t max_buffer, size_t *offset)
{
	uint32_t sw = strip_width(p->format, (uint32_t)(r.x1 - r.x0), max_buffer);
	int32_t rows = (int32_t)(max_buffer / gud_format_pitch(p->format, sw));

	for (int32_t x = r.x0; x < r.x1; x += (int32_t)sw) {
		for (int32_t y = r.y0; y < r.y1; y += rows) {
			struct raster_rect b = {x, y, rect_min(x + (int32_t)sw, r.x1),
						rect_min(y + rows, r.y1)};

			fill_band(plan, p, frame, stride, b, offset);
		}
	}
}

static bool params_valid(const struct gud_flush_params *p, const struct damage *damage,
			 uint32_t max_buffer)
{
	struct raster_rect mode = {0, 0, (int32_t)p->width, (int32_t)p->height};

	if (!gud_format_bits(p->format) || p->width < 1 || p->height < 1 ||
	    p->width > RASTER_MAX_DIM || p->height > RASTER_MAX_DIM ||
	    (uint64_t)max_buffer * 8 < gud_format_bits(p->format) * gud_format_block(p->format) ||
	    damage->n > DAMAGE_MAX_RECTS)
		return false;
	for (size_t i = 0; i < damage->n; i++) {
		if (!raster_rect_empty(damage->r[i]) && !raster_rect_contains(mode, damage->r[i]))
			return false;
	}
	return true;
}

/* The plan of rectangles r[0, n): 0 or -ENOMEM (the plan is then empty). */
static int build(struct gud_flush_plan *plan, const struct gud_flush_params *p,
		 const uint32_t *frame, int32_t stride, const struct raster_rect *r, size_t n,
		 uint32_t max_buffer)
{
	size_t nbands = 0, offset = 0, biggest = 0;
	uint64_t bytes = 0;

	plan->nbands = plan->nrects = 0;
	plan->pixel_bytes = plan->bulk_bytes = 0;
	for (size_t i = 0; i < n; i++) {
		nbands += count_bands(p->format, r[i], max_buffer);
		bytes += rect_bytes(p->format, r[i]);
	}
	biggest = bytes < max_buffer ? (size_t)bytes : max_buffer;
	if (grow((void **)&plan->band, &plan->band_cap, nbands, sizeof(*plan->band)) ||
	    grow((void **)&plan->data, &plan->data_cap, (size_t)bytes, 1) ||
	    (p->lz4 && grow((void **)&plan->scratch, &plan->scratch_cap, biggest, 1)))
		return -ENOMEM;
	plan->nrects = n;
	for (size_t i = 0; i < n; i++)
		add_bands(plan, p, frame, stride, r[i], max_buffer, &offset);
	return 0;
}

/* What a built plan costs in the model: its bulk bytes and GUD_FLUSH_RECT_COST a band. */
static uint64_t plan_cost(const struct gud_flush_plan *plan)
{
	return plan->bulk_bytes + (uint64_t)plan->nbands * GUD_FLUSH_RECT_COST;
}

/* Exchange what plan and its spare hold. */
static void swap_spare(struct gud_flush_plan *plan)
{
	struct gud_flush_plan *spare = plan->spare, t = *plan;

	*plan = *spare;
	*spare = t;
	plan->spare = spare;
	spare->spare = NULL;
}

int gud_flush_plan_build(struct gud_flush_plan *plan, const struct gud_flush_params *p,
			 const uint32_t *frame, int32_t stride, const struct damage *damage)
{
	uint32_t max_buffer = p->max_buffer_size && p->max_buffer_size < GUD_FLUSH_MAX_BUFFER
				      ? p->max_buffer_size
				      : GUD_FLUSH_MAX_BUFFER;
	struct gud_flush_params bounding = *p;
	struct raster_rect r[DAMAGE_MAX_RECTS], bound;
	size_t n;
	int ret;

	plan->nbands = plan->nrects = 0;
	plan->pixel_bytes = plan->bulk_bytes = 0;
	if (!params_valid(p, damage, max_buffer))
		return -EINVAL;
	n = gud_flush_rects(p, damage, r);
	ret = build(plan, p, frame, stride, r, n, max_buffer);
	if (ret || !p->lz4 || p->mode != GUD_FLUSH_RECTS || n < 2)
		return ret;
	/* Compressed, the bounding rectangle may cost less than the rectangles: build both. */
	bounding.mode = GUD_FLUSH_BOUNDING;
	bound = r[0];
	for (size_t i = 1; i < n; i++)
		bound = raster_rect_union(bound, r[i]);
	if (!plan->spare && !(plan->spare = calloc(1, sizeof(*plan->spare))))
		return 0;
	if (build(plan->spare, &bounding, frame, stride, &bound, 1, max_buffer) == 0 &&
	    plan_cost(plan->spare) < plan_cost(plan))
		swap_spare(plan);
	return 0;
}

void gud_flush_plan_finish(struct gud_flush_plan *plan)
{
	if (plan->spare) {
		gud_flush_plan_finish(plan->spare);
		free(plan->spare);
	}
	free(plan->band);
	free(plan->data);
	free(plan->scratch);
	*plan = (struct gud_flush_plan){0};
}
