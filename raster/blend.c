/* SPDX-License-Identifier: MIT */
/*
 * The blend operators of raster.h, per channel in integers. With s the
 * colour, c the coverage and d the pixel, all in 1/255 units, s' = s c /
 * 255 is kept exact as s c, in units of 1/65025, and each operator's result
 * is formed exactly in units of 1/65025 (SRC's in 1/255^2) and rounded once:
 * every channel is within 1/2 of the double-precision result. The results
 * are monotonic in every input, and a channel <= alpha in both inputs
 * bounds the result's channel by its alpha, so results stay premultiplied.
 * SRC_OVER is blend_pixel of blend_cover, the fill loops' own arithmetic,
 * so that both paths give the same pixels.
 */
#include "blend.h"

/* The draw's colour at one coverage, as the operators take it. */
struct term {
	uint32_t src, cov;	/* the colour; coverage 0 .. 255 */
	uint32_t covered;	/* s' rounded to 1/255: blend_cover(src, cov) */
	uint32_t s[4];		/* s' exact, 1/65025 units, channel k at bit 8k (s[3] alpha) */
	uint32_t ia;		/* 65025 - s[3]: 1 - a_s' */
};

static struct term term_make(uint32_t src, uint32_t cov)
{
	struct term t = {.src = src, .cov = cov, .covered = blend_cover(src, cov)};

	for (int k = 0; k < 4; k++)
		t.s[k] = (src >> 8 * k & 255) * cov;
	t.ia = 65025 - t.s[3];
	return t;
}

/* n / 65025 rounded to nearest (never a tie: 65025 is odd), n < 2^32 - 32512. */
static inline uint32_t div65025(uint32_t n)
{
	return (n + 32512) / 65025;
}

static inline uint32_t op_src_over(uint32_t d, const struct term *t)
{
	uint32_t ia = 255 - (t->covered >> 24);

	return ia ? t->covered + blend_mul(d, ia) : t->covered;
}

/* s c + d (255 - c) rounded from 1/255^2 to 1/255: two channels a word, as blend_mul. */
static inline uint32_t op_src(uint32_t d, const struct term *t)
{
	uint32_t c = t->cov, ic = 255 - c;
	uint32_t rb = (t->src & 0x00ff00ffu) * c + (d & 0x00ff00ffu) * ic + 0x00800080u;
	uint32_t ag = (t->src >> 8 & 0x00ff00ffu) * c + (d >> 8 & 0x00ff00ffu) * ic + 0x00800080u;

	rb = ((rb + ((rb >> 8) & 0x00ff00ffu)) >> 8) & 0x00ff00ffu;
	ag = (ag + ((ag >> 8) & 0x00ff00ffu)) & 0xff00ff00u;
	return rb | ag;
}

/* s' (rounded: d is whole) plus d, each channel saturated at 255. */
static inline uint32_t op_add(uint32_t d, const struct term *t)
{
	uint32_t rb = (t->covered & 0x00ff00ffu) + (d & 0x00ff00ffu);
	uint32_t ag = (t->covered >> 8 & 0x00ff00ffu) + (d >> 8 & 0x00ff00ffu);

	/* a lane past 255 has bit 8 set: turn it into 0xff */
	rb |= 0x01000100u - (rb >> 8 & 0x00010001u);
	ag |= 0x01000100u - (ag >> 8 & 0x00010001u);
	return (rb & 0x00ff00ffu) | (ag & 0x00ff00ffu) << 8;
}

/*
 * s' (d + 1 - a_d) + d (1 - a_s'); at most 1 for a premultiplied d,
 * clamped for any other.
 */
static inline uint32_t op_multiply(uint32_t d, const struct term *t)
{
	uint32_t da = d >> 24, out = 0;

	for (int k = 0; k < 4; k++) {
		uint32_t dc = d >> 8 * k & 255;
		uint32_t v = div65025(t->s[k] * (dc + 255 - da) + dc * t->ia);

		out |= (v < 255 ? v : 255) << 8 * k;
	}
	return out;
}

/* s' + d (1 - s'), channel by channel. */
static inline uint32_t op_screen(uint32_t d, const struct term *t)
{
	uint32_t out = 0;

	for (int k = 0; k < 4; k++) {
		uint32_t dc = d >> 8 * k & 255;

		out |= div65025(255 * t->s[k] + dc * (65025 - t->s[k])) << 8 * k;
	}
	return out;
}

/* d (1 - a_s'). */
static inline uint32_t op_dst_out(uint32_t d, const struct term *t)
{
	uint32_t out = 0;

	for (int k = 0; k < 4; k++)
		out |= div65025((d >> 8 * k & 255) * t->ia) << 8 * k;
	return out;
}

typedef uint32_t op_fn(uint32_t d, const struct term *t);

/* One operator over a run: inlined with f known, so that f is too. */
static inline __attribute__((always_inline)) void run(uint32_t *d, int32_t n,
						      const struct term *t, op_fn *f)
{
	for (int32_t i = 0; i < n; i++)
		d[i] = f(d[i], t);
}

void blend_any_span(uint32_t *d, int32_t n, uint32_t src, uint32_t cov, enum raster_blend op)
{
	struct term t = term_make(src, cov);

	switch (op) {
	case RASTER_BLEND_SRC:
		if (cov == 255)
			blend_fill(d, (size_t)(n > 0 ? n : 0), src);
		else
			run(d, n, &t, op_src);
		break;
	case RASTER_BLEND_ADD:
		run(d, n, &t, op_add);
		break;
	case RASTER_BLEND_MULTIPLY:
		run(d, n, &t, op_multiply);
		break;
	case RASTER_BLEND_SCREEN:
		run(d, n, &t, op_screen);
		break;
	case RASTER_BLEND_DST_OUT:
		run(d, n, &t, op_dst_out);
		break;
	default:
		run(d, n, &t, op_src_over);
		break;
	}
}

uint32_t blend_any(uint32_t d, uint32_t src, uint32_t cov, enum raster_blend op)
{
	blend_any_span(&d, 1, src, cov, op);
	return d;
}
