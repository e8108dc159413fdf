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
 *
 * A row is taken as runs of pixels that share their coverage, stencil
 * value and clip mask value, the zeros between them skipped 32 pixels a
 * step and the runs measured 16 a step (the end in its block by the bits
 * of the pixels that differ): each run is one test, one stencil write and
 * one span of the blend, so a draw's solid interior
 * costs about what the plain draw's span does. Where the draw gives the
 * segments its pixels lie near (target_spans.c), each row is searched over
 * its span alone, and a short span pixel by pixel: a line's row is a few
 * pixels of a box that may be a hundred wide.
 *
 * An aliased draw that sets each pixel once (a polygon, one hairline)
 * needs no scratch at all: target_frags applies the runs and pixels it
 * would set as it makes them, each a fragment of coverage 255, with the
 * same run and apply steps; so does an exact convex fill (a triangle, an
 * antialiased line) its runs and pixels at their coverage. Only where
 * mask_out is zeroed beyond the fragments (REPLACE, INTERSECT) does such
 * a draw still take the scratch, whose apply step visits the rest of the
 * box.
 */
#include <errno.h>
#include <string.h>

#include "blend.h"
#include "fill.h"
#include "target.h"

/*
 * A slot's pixels are 0 outside [dirty[0], dirty[1]) within [zero[0],
 * zero[1]), which holds the dirty range; outside that range they are
 * unknown (a buffer just grown is all unknown). Zeroing the range a draw
 * needs, and only what it adds, keeps the cost with the box: a fresh
 * buffer of the surface's size is never cleared whole (through bands cut
 * from a tall surface, each band's draw would clear it all again after
 * the scratch was given back).
 */
static void scratch_zero(uint32_t *px, size_t *zero, size_t lo, size_t hi)
{
	if (zero[1] <= zero[0]) {
		memset(px + lo, 0, (hi - lo) * sizeof(uint32_t));
		zero[0] = lo;
		zero[1] = hi;
		return;
	}
	if (lo < zero[0]) {
		memset(px + lo, 0, (zero[0] - lo) * sizeof(uint32_t));
		zero[0] = lo;
	}
	if (hi > zero[1]) {
		memset(px + zero[1], 0, (hi - zero[1]) * sizeof(uint32_t));
		zero[1] = hi;
	}
}

int target_scratch(struct raster_ctx *ctx, const struct raster_surface *s, struct raster_rect box,
		   int slot, struct raster_surface *out)
{
	struct raster_rect b = raster_rect_intersect(box, raster_surface_box(s));
	size_t w = (size_t)s->width, n = w * (size_t)s->height;
	struct raster_buf *buf = &ctx->target_slot[slot];
	size_t *dirty = ctx->target_dirty[slot], *zero = ctx->target_zero[slot], old = buf->size;
	int err = raster_buf_reserve(buf, n * sizeof(uint32_t));

	if (err)
		return err;

	uint32_t *px = buf->data;

	if (buf->size != old)
		dirty[0] = dirty[1] = zero[0] = zero[1] = 0;
	if (dirty[1] > dirty[0])
		memset(px + dirty[0], 0, (dirty[1] - dirty[0]) * sizeof(uint32_t));
	dirty[0] = dirty[1] = 0;
	if (!raster_rect_empty(b)) {
		dirty[0] = (size_t)b.y0 * w + (size_t)b.x0;
		dirty[1] = (size_t)(b.y1 - 1) * w + (size_t)b.x1;
		scratch_zero(px, zero, dirty[0], dirty[1]);
	}
	*out = (struct raster_surface){px, s->width, s->height, s->width, b, NULL};
	return 0;
}

struct raster_rect target_box(const struct raster_surface *s, double x0, double y0, double x1,
			      double y1, double pad)
{
	struct raster_rect all = raster_surface_box(s);

	if (!isfinite(x0 - pad) || !isfinite(y0 - pad) || !isfinite(x1 + pad) ||
	    !isfinite(y1 + pad))
		return all;
	return raster_rect_cover(x0 - pad, y0 - pad, x1 + pad, y1 + pad, all);
}

/* pass[v] = (rm cmp (v & mask)) for the 256 values v: one loop each, as vectors. */
#define PASS_LOOP(cmp)                                                                             \
	for (uint32_t v = 0; v < 256; v++)                                                         \
	pass[v] = rm cmp(v & mask)

/*
 * The stencil test as a table of the 256 values v: pass[v] when
 * (ref & mask) func (v & mask).
 */
static void pass_table(bool *pass, const struct raster_stencil_test *st)
{
	uint32_t rm = st->ref & st->mask, mask = st->mask;

	switch (st->func) {
	case RASTER_STENCIL_NEVER:
		memset(pass, false, 256);
		break;
	case RASTER_STENCIL_LESS:
		PASS_LOOP(<);
		break;
	case RASTER_STENCIL_LEQUAL:
		PASS_LOOP(<=);
		break;
	case RASTER_STENCIL_EQUAL:
		PASS_LOOP(==);
		break;
	case RASTER_STENCIL_GREATER:
		PASS_LOOP(>);
		break;
	case RASTER_STENCIL_GEQUAL:
		PASS_LOOP(>=);
		break;
	case RASTER_STENCIL_NOTEQUAL:
		PASS_LOOP(!=);
		break;
	default:
		memset(pass, true, 256);
		break;
	}
}

/* r[v] = expr for the 256 values v: one loop each, as vectors. */
#define OP_LOOP(expr)                                                                              \
	for (uint32_t v = 0; v < 256; v++)                                                         \
	r[v] = (uint8_t)(expr)

/* An op as a table of the 256 values v: (v & ~write_mask) | (op(v) & write_mask). */
static void op_table(uint8_t *out, enum raster_stencil_op op, const struct raster_stencil_test *st)
{
	uint8_t r[256];

	switch (op) {
	case RASTER_STENCIL_ZERO:
		memset(r, 0, sizeof(r));
		break;
	case RASTER_STENCIL_REPLACE:
		memset(r, st->ref, sizeof(r));
		break;
	case RASTER_STENCIL_INCR:
		OP_LOOP(v + (v < 255));
		break;
	case RASTER_STENCIL_DECR:
		OP_LOOP(v - (v > 0));
		break;
	case RASTER_STENCIL_INCR_WRAP:
		OP_LOOP(v + 1);
		break;
	case RASTER_STENCIL_DECR_WRAP:
		OP_LOOP(v - 1);
		break;
	case RASTER_STENCIL_INVERT:
		OP_LOOP(~v);
		break;
	default:
		OP_LOOP(v);
		break;
	}
	for (uint32_t v = 0; v < 256; v++)
		out[v] = (uint8_t)((v & ~(uint32_t)st->write_mask) | (r[v] & st->write_mask));
}

static void apply_init(struct target_ops *a, const struct raster_target *t, uint32_t color,
		       enum raster_blend op, bool zero)
{
	a->t = t;
	a->color = color;
	a->op = op;
	a->blend = !t || !t->no_color;
	a->zero = zero;
	a->keep = true;
	if (!t || !t->stencil)
		return;

	const struct raster_stencil_test *st = t->stencil_test;

	pass_table(a->pass, st);
	a->keep = !st->write_mask ||
		  (st->op_pass == RASTER_STENCIL_KEEP && st->op_fail == RASTER_STENCIL_KEEP);
	if (a->keep)
		return;
	op_table(a->on_pass, st->op_pass, st);
	op_table(a->on_fail, st->op_fail, st);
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
	int32_t len;   /* how far cov may be read */
	int32_t width; /* how far cov, the stencil and the clip mask may be read: s's width */
	uint32_t *d, *cov;
	const uint32_t *colors;
	uint8_t *stencil, *mask_out;
	const uint8_t *clip_mask;
};

/* The rows of pixel row y (cov NULL: a draw's fragments, made without scratch). */
static inline __attribute__((always_inline)) struct row
row_at(const struct target_ops *a, const struct raster_surface *s, int32_t y,
       const struct raster_surface *cov, const struct raster_surface *colors)
{
	const struct raster_target *t = a->t;
	struct row r = {.d = s->pixels + (size_t)y * (size_t)s->stride, .width = s->width};

	if (cov) {
		r.len = cov->stride;
		r.cov = cov->pixels + (size_t)y * (size_t)cov->stride;
	}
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

/* Whether a draw reads and writes nothing but the stencil beside its coverage and pixels. */
static bool stencil_only(const struct row *r)
{
	return !r->colors && !r->mask_out && !r->clip_mask;
}

/* Whether mask_op sets the mask where the draw does not reach. */
static bool mask_clears(const struct raster_target *t)
{
	return t && t->mask_out &&
	       (t->mask_op == RASTER_MASK_REPLACE || t->mask_op == RASTER_MASK_INTERSECT);
}

/* Pixels a block step of the scans below looks at. */
#define BLOCK 16

/*
 * Bit i set where pixel i of the BLOCK at p is not v (pixels_differ), or
 * where byte i of the BLOCK at b is not bv (bytes_differ).
 */
#ifdef __SSE2__
static uint32_t pixels_differ(const uint32_t *p, uint32_t v)
{
	__m128i q[4], w = _mm_set1_epi32((int)v);

	memcpy(q, p, sizeof(q));

	__m128i lo = _mm_packs_epi32(_mm_cmpeq_epi32(q[0], w), _mm_cmpeq_epi32(q[1], w));
	__m128i hi = _mm_packs_epi32(_mm_cmpeq_epi32(q[2], w), _mm_cmpeq_epi32(q[3], w));

	return ~(uint32_t)_mm_movemask_epi8(_mm_packs_epi16(lo, hi)) & 0xffff;
}

static uint32_t bytes_differ(const uint8_t *b, uint8_t bv)
{
	__m128i q;

	memcpy(&q, b, sizeof(q));
	return ~(uint32_t)_mm_movemask_epi8(_mm_cmpeq_epi8(q, _mm_set1_epi8((char)bv))) & 0xffff;
}
#else
static uint32_t pixels_differ(const uint32_t *p, uint32_t v)
{
	uint32_t bits = 0;

	for (int i = 0; i < BLOCK; i++)
		bits |= (uint32_t)(p[i] != v) << i;
	return bits;
}

static uint32_t bytes_differ(const uint8_t *b, uint8_t bv)
{
	uint32_t bits = 0;

	for (int i = 0; i < BLOCK; i++)
		bits |= (uint32_t)(b[i] != bv) << i;
	return bits;
}
#endif

/* Pixels the search for the next fragment looks at a step. */
#define SKIP 32

/* Bit i set where pixel i of the SKIP at p is not 0 (SSE2: compares, packs and two moves). */
#ifdef __SSE2__
static uint32_t nonzero_bits(const uint32_t *p)
{
	__m128i q[8], b[2], z = _mm_setzero_si128();

	memcpy(q, p, sizeof(q));
	for (int i = 0; i < 2; i++) {
		__m128i lo = _mm_packs_epi32(_mm_cmpeq_epi32(q[4 * i], z),
					     _mm_cmpeq_epi32(q[4 * i + 1], z));
		__m128i hi = _mm_packs_epi32(_mm_cmpeq_epi32(q[4 * i + 2], z),
					     _mm_cmpeq_epi32(q[4 * i + 3], z));

		b[i] = _mm_packs_epi16(lo, hi);
	}
	return ~((uint32_t)_mm_movemask_epi8(b[0]) | (uint32_t)_mm_movemask_epi8(b[1]) << 16);
}
#else
static uint32_t nonzero_bits(const uint32_t *p)
{
	uint32_t bits = 0;

	for (int i = 0; i < SKIP; i++)
		bits |= (uint32_t)(p[i] != 0) << i;
	return bits;
}
#endif

/*
 * The first x in [x, x1) where cov is not 0, SKIP pixels a step; x1 if
 * none. The row may be read up to lim >= x1, so that its last step may
 * pass x1 (the bits past it dropped).
 */
static int32_t skip_zeros(const uint32_t *cov, int32_t x, int32_t x1, int32_t lim)
{
	uint32_t bits;

	for (; x + SKIP <= x1; x += SKIP) {
		bits = nonzero_bits(cov + x);
		if (bits)
			return x + __builtin_ctz(bits);
	}
	if (x < x1 && x + SKIP <= lim) {
		bits = nonzero_bits(cov + x) & ((1u << (x1 - x)) - 1);
		return bits ? x + __builtin_ctz(bits) : x1;
	}
	while (x < x1 && !cov[x])
		x++;
	return x;
}

/*
 * The helpers below take only = stencil_only(r) as a constant where they
 * are inlined, so that the usual draw's loops carry no test of the masks,
 * and so is cov: whether the row has coverage (not the fragments of
 * target_frags, all of coverage 255).
 */
#define INLINE static inline __attribute__((always_inline))

/* Whether pixel x of r has the coverage, stencil and clip mask values of pixel x0. */
INLINE bool same_as(const struct row *r, int32_t x, int32_t x0, bool only, bool cov)
{
	return (!cov || r->cov[x] == r->cov[x0]) &&
	       (!r->stencil || r->stencil[x] == r->stencil[x0]) &&
	       (only || !r->clip_mask || r->clip_mask[x] == r->clip_mask[x0]);
}

/* Bit i set where pixel e + i of the BLOCK at e differs from pixel x (same_as). */
INLINE uint32_t block_differs(const struct row *r, int32_t e, int32_t x, bool only, bool cov)
{
	uint32_t bits = cov ? pixels_differ(r->cov + e, r->cov[x]) : 0;

	if (r->stencil)
		bits |= bytes_differ(r->stencil + e, r->stencil[x]);
	if (!only && r->clip_mask)
		bits |= bytes_differ(r->clip_mask + e, r->clip_mask[x]);
	return bits;
}

/*
 * The length of the run from x (x < x1) of pixels with pixel x's coverage,
 * stencil and clip mask values: one fragment, as far as the stencil and
 * the blend of a single colour can tell.
 */
INLINE int32_t uniform_run(const struct row *r, int32_t x, int32_t x1, bool only, bool cov)
{
	int32_t e = x + 1;

	/* most runs of a thin or antialiased edge are short: a few pixels before any block */
	while (e < x1 && e - x < 4 && same_as(r, e, x, only, cov))
		e++;
	if (e - x < 4)
		return e - x;
	/* a block at a time, the run's end found in its block by the bits that differ */
	for (; e + BLOCK <= x1; e += BLOCK) {
		uint32_t bits = block_differs(r, e, x, only, cov);

		if (bits)
			return e + __builtin_ctz(bits) - x;
	}
	/* the last block may pass x1 within the row: the pixels past x1 differ */
	if (e < x1 && e + BLOCK <= r->width)
		return e + __builtin_ctz(block_differs(r, e, x, only, cov) | ~0u << (x1 - e)) - x;
	while (e < x1 && same_as(r, e, x, only, cov))
		e++;
	return e - x;
}

/*
 * The fragment step of a run x .. x + n of pixels with one coverage c (not
 * 0), stencil value and clip mask value, made once: the clip mask, the
 * stencil test, the stencil and mask_out written. The coverage the blend
 * takes (0: none), its clip mask value at *m.
 */
INLINE uint32_t frag_step(const struct target_ops *a, const struct row *r, int32_t x, int32_t n,
			  uint32_t c, bool only, uint32_t *m)
{
	*m = 255;
	if (!only && r->clip_mask) {
		*m = r->clip_mask[x];
		c = *m ? mul255(c, *m) : 0;
	}
	if (r->stencil && *m) {
		uint8_t v = r->stencil[x];

		if (!a->keep)
			memset(r->stencil + x, a->pass[v] ? a->on_pass[v] : a->on_fail[v],
			       (size_t)n);
		if (!a->pass[v])
			c = *m = 0;
	}
	if (!only && r->mask_out && a->t->mask_op == RASTER_MASK_REPLACE)
		memset(r->mask_out + x, (int)c, (size_t)n);
	else if (!only && r->mask_out)
		for (int32_t i = x; i < x + n; i++)
			r->mask_out[i] = mask_write(a->t->mask_op, r->mask_out[i], c);
	return c;
}

/* frag_step of the run x .. x + n at coverage c, then the blend. */
INLINE void apply_run(const struct target_ops *a, const struct row *r, int32_t x, int32_t n,
		      uint32_t c, bool only)
{
	uint32_t m;

	c = frag_step(a, r, x, n, c, only, &m);
	if (!a->blend || !c)
		return;
	if ((only || !r->colors) && a->op == RASTER_BLEND_SRC_OVER && n == 1)
		blend_pixel(r->d + x, blend_cover(a->color, c));
	else if ((only || !r->colors) && a->op == RASTER_BLEND_SRC_OVER)
		blend_span(r->d + x, n, blend_cover(a->color, c));
	else if (only || !r->colors)
		blend_any_span(r->d + x, n, a->color, c, a->op);
	else if (a->op == RASTER_BLEND_SRC)
		for (int32_t i = x; i < x + n; i++)
			r->d[i] = blend_src_masked(r->d[i], r->colors[i], r->cov[i] >> 24, m);
	else
		for (int32_t i = x; i < x + n; i++)
			blend_op_pixel(r->d + i, r->colors[i], m, a->op);
}

/* Spans at most this long are taken pixel by pixel. */
#define SHORT 12

/*
 * One row's fragments in [x0, x1), their coverage zeroed after if a->zero;
 * thin: the span of a line's row, a few pixels of which it sets one or two.
 */
INLINE void apply_row(const struct target_ops *a, const struct row *r, int32_t x0, int32_t x1,
		      bool thin, bool only)
{
	bool clears = !only && mask_clears(a->t);

	/* a pixel its own run: faster than the search for runs over so few */
	if (thin && x1 - x0 <= SHORT) {
		for (int32_t x = x0; x < x1; x++) {
			if (!r->cov[x]) {
				if (clears)
					r->mask_out[x] = 0;
				continue;
			}
			apply_run(a, r, x, 1, r->cov[x] >> 24, only);
			if (a->zero)
				r->cov[x] = 0;
		}
		return;
	}
	for (int32_t x = x0; x < x1;) {
		int32_t e = skip_zeros(r->cov, x, x1, r->len);

		if (clears && e > x)
			memset(r->mask_out + x, 0, (size_t)(e - x));
		for (x = e; x < x1 && r->cov[x];) {
			int32_t n = uniform_run(r, x, x1, only, true);

			apply_run(a, r, x, n, r->cov[x] >> 24, only);
			if (a->zero)
				blend_fill(r->cov + x, (size_t)n, 0);
			x += n;
		}
	}
}

/*
 * Rows ahead of the one applied whose pixels, stencil and clip mask bytes
 * are fetched, over their span (at most FETCH_MAX pixels of it): a small
 * draw's rows lie a surface stride apart, and the first read of each of
 * their cache lines would wait on memory (an antialiased edge's pixel
 * lies anywhere in its row's span).
 */
#define AHEAD 2
#define FETCH_MAX 256

INLINE void fetch_ahead(const struct row *r, const struct raster_surface *s,
			const struct raster_target *t, struct target_span sp, bool only)
{
	int32_t x1 = sp.x1 - sp.x0 > FETCH_MAX ? sp.x0 + FETCH_MAX : sp.x1;
	const uint32_t *d = r->d + AHEAD * s->stride;

	for (int32_t x = sp.x0; x < x1; x += 16)
		__builtin_prefetch(d + x, 1);
	if (sp.x0 < x1)
		__builtin_prefetch(d + x1 - 1, 1);
	for (int32_t x = sp.x0; x < x1 && r->stencil; x += 64)
		__builtin_prefetch(r->stencil + AHEAD * t->stencil->stride + x, 1);
	for (int32_t x = sp.x0; x < x1 && !only && r->clip_mask; x += 64)
		__builtin_prefetch(r->clip_mask + AHEAD * t->clip_mask->stride + x);
}

/* mask_out zeroed over row's pixels of [x0, x1) outside the span sp (within them). */
static void clear_beside(uint8_t *row, int32_t x0, int32_t x1, struct target_span sp)
{
	if (sp.x0 >= sp.x1) {
		memset(row + x0, 0, (size_t)(x1 - x0));
		return;
	}
	memset(row + x0, 0, (size_t)(sp.x0 - x0));
	memset(row + sp.x1, 0, (size_t)(x1 - sp.x1));
}

/*
 * The rows of box from r (its first row's) on, a surface stride apart;
 * of each only its span when spans is not NULL (spans[0] box's first row).
 */
INLINE void apply_rows(const struct target_ops *a, struct row r, struct raster_rect box,
		       const struct raster_surface *s, const struct raster_surface *colors,
		       const struct target_span *spans, bool only)
{
	const struct raster_target *t = a->t;
	bool clears = !only && spans && mask_clears(t);

	for (int32_t y = box.y0;;) {
		struct target_span sp =
			spans ? spans[y - box.y0] : (struct target_span){box.x0, box.x1};

		if (y + AHEAD < box.y1)
			fetch_ahead(&r, s, t,
				    spans ? spans[y + AHEAD - box.y0]
					  : (struct target_span){box.x0, box.x1},
				    only);
		if (sp.x0 < sp.x1)
			apply_row(a, &r, sp.x0, sp.x1, spans, only);
		if (clears)
			clear_beside(r.mask_out, box.x0, box.x1, sp);
		/* no pointer is moved past the last row */
		if (++y == box.y1)
			break;
		r.d += s->stride;
		r.cov += r.len;
		if (r.stencil)
			r.stencil += t->stencil->stride;
		if (!only && r.colors)
			r.colors += colors->stride;
		if (!only && r.mask_out)
			r.mask_out += t->mask_out->stride;
		if (!only && r.clip_mask)
			r.clip_mask += t->clip_mask->stride;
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

/* spans: of box's rows, box within clip ∩ surface; NULL: every pixel of box. */
static void apply(const struct target_ops *a, struct raster_surface *s, struct raster_rect box,
		  const struct raster_surface *cov, const struct raster_surface *colors,
		  const struct target_span *spans)
{
	struct raster_rect all = raster_surface_box(s);

	box = raster_rect_intersect(box, all);
	if (mask_clears(a->t) && !raster_rect_empty(all))
		clear_outside(a->t->mask_out, all, box);
	if (raster_rect_empty(box))
		return;

	struct row r = row_at(a, s, box.y0, cov, colors);

	if (stencil_only(&r))
		apply_rows(a, r, box, s, colors, spans, true);
	else
		apply_rows(a, r, box, s, colors, spans, false);
}

void target_apply(struct raster_surface *s, struct raster_rect box,
		  const struct raster_surface *cov, const struct raster_surface *colors,
		  uint32_t color, enum raster_blend op)
{
	struct target_ops a;

	apply_init(&a, s->target, color, op, false);
	apply(&a, s, box, cov, colors, NULL);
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
		 const struct raster_style *style, const struct raster_depth *z)
{
	int err = raster_surface_check(s);

	if (!err)
		err = raster_target_check(s->target, s->width, s->height);
	if (!err)
		err = raster_style_check(style);
	if (!err && (!ctx || (z && (z->width != s->width || z->height != s->height || !z->z ||
				    z->stride < z->width))))
		err = -EINVAL;
	return err;
}

int target_draw_near(struct raster_ctx *ctx, struct raster_surface *s, const struct target_draw *d,
		     const struct target_outline *o)
{
	int err = check(ctx, s, d->style, d->depth);

	if (err)
		return err;

	struct raster_rect box = raster_rect_intersect(d->box, raster_surface_box(s));
	/* o's counts were read for the box already: they can be read */
	bool by_spans = o && !raster_rect_empty(box) &&
			target_segments(o) <= (size_t)(box.x1 - box.x0) / SKIP;
	bool colors = d->colors;
	struct raster_surface cov, col;
	struct raster_depth *z = colors ? d->depth : NULL;

	err = target_scratch(ctx, s, box, 0, &cov);
	if (!err && colors)
		err = target_scratch(ctx, s, box, 1, &col);
	if (!err && z)
		err = raster_buf_reserve(&ctx->target_depth,
					 (size_t)s->width * (size_t)s->height * sizeof(float));
	if (!err && by_spans)
		err = raster_buf_reserve(&ctx->target_rows,
					 (size_t)(box.y1 - box.y0) * sizeof(struct target_span));
	if (!err && colors)
		err = color_pass(ctx, d, &col, box);
	if (err)
		return err;

	struct raster_style st = *d->style;
	struct target_ops a;

	st.color = 0xffffffffu;
	st.blend = RASTER_BLEND_SRC_OVER;
	err = d->draw(ctx, &cov, &st, d->arg, true);
	if (err)
		return err;

	struct target_span *spans = ctx->target_rows.data;

	/* the draw has taken o's points as they are: they can be read */
	if (!by_spans || !target_spans(spans, box, o))
		spans = NULL;

	/* the coverage slot is left all 0 again: the next draw clears nothing */
	apply_init(&a, s->target, blend_premultiply(d->style->color), d->style->blend, true);
	apply(&a, s, box, &cov, colors ? &col : NULL, spans);
	ctx->target_dirty[0][0] = ctx->target_dirty[0][1] = 0;
	return 0;
}

int target_draw(struct raster_ctx *ctx, struct raster_surface *s, const struct target_draw *d)
{
	return target_draw_near(ctx, s, d, NULL);
}

int target_frags_init(struct target_frags *f, const struct raster_ctx *ctx,
		      struct raster_surface *s, const struct raster_style *st)
{
	int err = check(ctx, s, st, NULL);

	if (err)
		return err;
	if (mask_clears(s->target))
		return 1;
	f->s = s;
	f->only = !s->target->clip_mask && !s->target->mask_out;
	apply_init(&f->ops, s->target, blend_premultiply(st->color), st->blend, false);
	return 0;
}

/*
 * The fragments [x0, x1) of r's row at coverage c, as runs of one stencil
 * and clip mask value (the whole span one run when neither is read).
 */
INLINE void frags_row(const struct target_ops *a, const struct row *r, int32_t x0, int32_t x1,
		      uint32_t c, bool only)
{
	if (!r->stencil && (only || !r->clip_mask)) {
		if (x0 < x1)
			apply_run(a, r, x0, x1 - x0, c, only);
		return;
	}
	for (int32_t x = x0; x < x1;) {
		int32_t n = uniform_run(r, x, x1, only, false);

		apply_run(a, r, x, n, c, only);
		x += n;
	}
}

void target_frags_span(const struct target_frags *f, int32_t y, int32_t x0, int32_t x1, uint32_t c)
{
	struct row r = row_at(&f->ops, f->s, y, NULL, NULL);

	if (f->only)
		frags_row(&f->ops, &r, x0, x1, c, true);
	else
		frags_row(&f->ops, &r, x0, x1, c, false);
}

void target_frags_run(const struct target_frags *f, int32_t y, int32_t x0, int32_t x1)
{
	target_frags_span(f, y, x0, x1, 255);
}

/* The most coverages target_frags_cover takes at once: an exact fill's step. */
#define COVER_MAX 8

/*
 * The blend of colour a->color at the n (<= COVER_MAX) coverages e onto
 * the pixels d, four a step: blend_cover4 or blend_any_quad give each
 * pixel what apply_run's blend of it alone gives (blend.h), and a pixel
 * at coverage 0 is left as it is.
 */
static void blend_cover_n(const struct target_ops *a, uint32_t *d, int32_t n, const uint32_t *e)
{
	const blend_v4 s = (blend_v4){0} + a->color;

	for (int32_t k = 0; k < n; k += 4) {
		int32_t m = n - k < 4 ? n - k : 4;
		blend_v4 cv = {e[k], m > 1 ? e[k + 1] : 0, m > 2 ? e[k + 2] : 0,
			       m > 3 ? e[k + 3] : 0};

		if (a->op != RASTER_BLEND_SRC_OVER)
			blend_any_quad(d + k, cv, m, a->color, a->op);
		else if (m == 4)
			blend_cover4(d + k, cv | cv << 16, s);
		else
			for (int32_t i = k; i < k + m; i++)
				if (e[i])
					blend_pixel(d + i, blend_cover(a->color, e[i]));
	}
}

/*
 * target_frags_cover of r's row: apply_run of each pixel alone, in steps
 * over the n pixels (an exact edge's coverages mostly differ from pixel
 * to pixel): each one's frag_step, then one blend of all of them.
 */
INLINE void frags_cover(const struct target_ops *a, const struct row *r, int32_t x, int32_t n,
			const uint32_t *c, bool only)
{
	uint32_t e[COVER_MAX], m;

	for (int32_t i = 0; i < n; i++)
		e[i] = c[i] ? frag_step(a, r, x + i, 1, c[i], only, &m) : 0;
	if (a->blend)
		blend_cover_n(a, r->d + x, n, e);
}

void target_frags_cover(const struct target_frags *f, int32_t y, int32_t x, int32_t n,
			const uint32_t *c)
{
	struct row r = row_at(&f->ops, f->s, y, NULL, NULL);

	if (f->only)
		frags_cover(&f->ops, &r, x, n, c, true);
	else
		frags_cover(&f->ops, &r, x, n, c, false);
}

/*
 * target_frags_pixels with only = f->only as a constant, each pixel's
 * rows found from row y0's by its strides.
 */
INLINE void frags_pixels(const struct target_frags *f, int32_t x0, int32_t y0, const uint64_t *at,
			 size_t n, bool only)
{
	const struct raster_target *t = f->ops.t;
	struct row r0 = row_at(&f->ops, f->s, y0, NULL, NULL);
	size_t ds = (size_t)f->s->stride, ss = r0.stencil ? (size_t)t->stencil->stride : 0;
	size_t ms = r0.mask_out ? (size_t)t->mask_out->stride : 0;
	size_t cs = r0.clip_mask ? (size_t)t->clip_mask->stride : 0;

	for (size_t i = 0; i < n; i++) {
		size_t y = (size_t)(at[i] >> 32);
		struct row r = r0;

		r.d += y * ds;
		if (r.stencil)
			r.stencil += y * ss;
		if (!only && r.mask_out)
			r.mask_out += y * ms;
		if (!only && r.clip_mask)
			r.clip_mask += y * cs;
		apply_run(&f->ops, &r, x0 + (int32_t)(at[i] & 0xffffffffu), 1, 255, only);
	}
}

void target_frags_pixels(const struct target_frags *f, int32_t x0, int32_t y0, const uint64_t *at,
			 size_t n)
{
	if (f->only)
		frags_pixels(f, x0, y0, at, n, true);
	else
		frags_pixels(f, x0, y0, at, n, false);
}
