/* SPDX-License-Identifier: MIT */
/*
 * The sweep of a simple ring's band rows (raster/fill_band.c) on random
 * rows: band_sweep (eight cells a step in AVX2 where the CPU has it, under
 * SRC_OVER and under MULTIPLY, SCREEN and DST_OUT; translucent SRC_OVER
 * spans sixteen pixels a step in AVX-512 where it has that too, and
 * rows under SRC_OVER, MULTIPLY, SCREEN and DST_OUT over their touched
 * pairs listed first where it has AVX-512 VBMI2, the AVX2 loops then
 * tested under valgrind, whose CPU has
 * no AVX-512) gives
 * band_sweep4's pixels byte for byte, and both give those of a plain
 * reference that takes the cells one at a time, with every operator, onto
 * pixels and into an a8 mask, clipped anywhere in the row, across bitmap
 * words; both leave every cell and bit zero. Through a target's
 * fragments, both give what the reference's coverages give handed to
 * them one pixel at a time.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#define RNG_SEED 0x5eedba4d0001ull
#include "../rng.h"
#include "blend.h"
#include "fill_band.h"
#include "target.h"

#define MAX_STRIDE 1040
#define MAX_ROWS 6
#define MARGIN 8	/* pixels right of the band on the surface, and its x0 at most */

struct rig {
	uint32_t cover[MAX_ROWS * MAX_STRIDE], area[MAX_ROWS * MAX_STRIDE];
	uint64_t bits[MAX_ROWS * 5];
	uint32_t px[MAX_ROWS * (MAX_STRIDE + 2 * MARGIN)];
	uint8_t a8[MAX_ROWS * (MAX_STRIDE + 2 * MARGIN)];
	uint32_t scratch[1024];	/* band_scratch_bytes(MAX_STRIDE, MAX_ROWS) and more */
	struct band_rows b;
	int32_t rows;
};

/* A cell value of either sign within 2 of where its coverage steps to the next. */
static uint32_t near_step(void)
{
	int64_t k = rnd_int(0, 256), v = (k * (2 * (int64_t)FULL) - FULL / 2 + 254) / 255;

	v += rnd_int(-2, 2);
	return (uint32_t)(rnd() < 0.5 ? v : -v);
}

/*
 * Random rows: each touched quad's cells with covers whose running sum
 * stays within one winding (-CELL_ONE .. CELL_ONE, as a simple ring's
 * does) and ends at 0, and any area a cell may hold, half of them near
 * a step of the coverage; some quads touched with no cover. In half the
 * rows the sum takes whole windings only, as between a ring's edges, so
 * that spans are wholly inside or outside; some rows are sparse, their
 * spans hundreds of pixels long.
 */
static void random_band(struct rig *r)
{
	int32_t stride = 8 * rnd_int(1, MAX_STRIDE / 8);

	memset(r->cover, 0, sizeof(r->cover));
	memset(r->area, 0, sizeof(r->area));
	memset(r->bits, 0, sizeof(r->bits));
	r->rows = rnd_int(1, MAX_ROWS);
	r->b = (struct band_rows){ .cover = r->cover, .area = r->area, .bits = r->bits,
				   .stride = stride, .words = (stride + 255) / 256,
				   .xend = rnd() < 0.5 ? stride + MARGIN : rnd_int(0, stride),
				   .x0 = rnd_int(0, MARGIN), .y0 = 0 };
	for (int32_t y = 0; y < r->rows; y++) {
		int32_t run = 0, quads = stride / 4;
		double density = rnd() < 0.2 ? rnd_in(0.002, 0.02) : rnd_in(0.02, 0.9);
		bool whole = rnd() < 0.5;

		for (int32_t q = 0; q < quads; q++) {
			if (rnd() >= density)
				continue;
			r->bits[y * r->b.words + q / 64] |= 1ull << (q % 64);
			for (int32_t k = 0; k < 4 && rnd() < 0.7; k++) {
				int32_t c = y * stride + 4 * q + k;
				int32_t to = whole ? CELL_ONE * rnd_int(-1, 1) : rnd_int(-CELL_ONE, CELL_ONE);

				r->cover[c] = (uint32_t)(to - run);
				r->area[c] = rnd() < 0.5 ? (uint32_t)rnd_int(-2 * (int)FULL, 2 * (int)FULL)
							 : ((uint32_t)to << (CELL_SHIFT + 1)) - near_step();
				run = to;
			}
		}
		/* the row's last cell brings the sum back to 0, as a ring's row ends */
		r->bits[y * r->b.words + (quads - 1) / 64] |= 1ull << ((quads - 1) % 64);
		r->cover[y * stride + stride - 1] -= (uint32_t)run;
	}
}

static void random_pixels(struct rig *r)
{
	for (size_t i = 0; i < sizeof(r->px) / sizeof(r->px[0]); i++) {
		uint32_t a = (uint32_t)rnd_int(0, 255), v = a << 24;

		for (int k = 0; k < 3; k++)
			v |= (uint32_t)rnd_int(0, (int)a) << (8 * k);
		r->px[i] = v;
		r->a8[i] = (uint8_t)rnd_int(0, 255);
	}
}

/*
 * The cells one at a time: a running sum, each cell's coverage (by the
 * nonzero rule, which the even-odd one agrees with while the winding
 * number is 0 or 1), one pixel each.
 */
static void reference(const struct rig *r, const struct paint *p)
{
	for (int32_t y = 0; y < r->rows; y++) {
		const uint32_t *cv = r->cover + y * r->b.stride, *ar = r->area + y * r->b.stride;
		uint32_t *d = paint_row(p, y) + r->b.x0, acc = 0;
		uint8_t *m = p->a8 ? p->a8 + y * p->a8_stride + r->b.x0 : NULL;

		for (int32_t x = 0; x < r->b.stride && x < r->b.xend; x++) {
			uint32_t cov;

			acc += cv[x];
			cov = cell_coverage((acc << (CELL_SHIFT + 1)) - ar[x], false);
			if (cov && m)
				m[x] = (uint8_t)cov;
			else if (cov)
				blend_op_pixel(d + x, p->color, cov, p->op);
		}
	}
}

static bool band_zero(const struct rig *r)
{
	for (size_t i = 0; i < sizeof(r->cover) / sizeof(r->cover[0]); i++)
		if (r->cover[i] || r->area[i])
			return false;
	for (size_t i = 0; i < sizeof(r->bits) / sizeof(r->bits[0]); i++)
		if (r->bits[i])
			return false;
	return true;
}

/* One random band through sweep, into a copy of the rig's pixels. */
static void sweep_copy(const struct rig *r, struct rig *out, const struct paint *p,
		       void (*sweep)(const struct band_rows *, const struct paint *, int32_t))
{
	struct paint q = *p;
	struct raster_surface s = *p->s;

	*out = *r;
	out->b.cover = out->cover;
	out->b.area = out->area;
	out->b.bits = out->bits;
	out->b.scratch = out->scratch;
	s.pixels = out->px;
	q.s = &s;
	q.a8 = p->a8 ? out->a8 : NULL;
	if (sweep)
		sweep(&out->b, &q, out->rows);
	else
		reference(out, &q);
	CHECK(!sweep || band_zero(out), "cells or bits left set");
}

static void test_sweeps_agree_with_reference(void)
{
	static struct rig r, wide, four, ref;
	int failures = 0;

#if defined(__x86_64__) || defined(__i386__)
	if (!__builtin_cpu_supports("avx2"))
#endif
		printf("# no AVX2 here: band_sweep is band_sweep4\n");
	CHECK(band_scratch_bytes(MAX_STRIDE, MAX_ROWS) <= sizeof(r.scratch), "the rig holds the scratch");
	for (int i = 0; i < 3000 && failures < 5; i++) {
		struct raster_surface s = { .pixels = r.px, .height = MAX_ROWS };
		struct paint p = { .s = &s, .op = (enum raster_blend)rnd_int(0, RASTER_BLEND_COUNT - 1),
				   .evenodd = rnd() < 0.5 };
		uint32_t straight = (uint32_t)rnd_int(0, 0xffffff) | (uint32_t)rnd_int(0, 255) << 24;

		random_band(&r);
		random_pixels(&r);
		s.width = r.b.stride + 2 * MARGIN;
		s.stride = s.width;
		p.color = blend_premultiply(i % 3 ? straight : straight | 0xff000000u);
		if (rnd() < 0.15) {
			p.a8 = r.a8;
			p.a8_stride = s.width;
		}
		if (i % 4)	/* mostly SRC_OVER onto pixels, the rows the AVX2 sweep takes */
			p = (struct paint){ .s = &s, .color = p.color, .evenodd = p.evenodd };
		sweep_copy(&r, &wide, &p, band_sweep);
		sweep_copy(&r, &four, &p, band_sweep4);
		sweep_copy(&r, &ref, &p, NULL);
		if (memcmp(wide.px, four.px, sizeof(r.px)) || memcmp(wide.a8, four.a8, sizeof(r.a8)) ||
		    memcmp(four.px, ref.px, sizeof(r.px)) || memcmp(four.a8, ref.a8, sizeof(r.a8))) {
			CHECK(0, "case %d: stride %d xend %d op %d a8 %d: sweeps differ", i,
			      r.b.stride, r.b.xend, p.op, p.a8 != NULL);
			failures++;
		}
	}
}

/*
 * The reference's coverages handed to p's fragments one pixel at a time,
 * at their pixels on the target's surface.
 */
static void reference_frags(const struct rig *r, const struct paint *p)
{
	for (int32_t y = 0; y < r->rows; y++) {
		const uint32_t *cv = r->cover + y * r->b.stride, *ar = r->area + y * r->b.stride;
		uint32_t acc = 0;

		for (int32_t x = 0; x < r->b.stride && x < r->b.xend; x++) {
			uint32_t cov;

			acc += cv[x];
			cov = cell_coverage((acc << (CELL_SHIFT + 1)) - ar[x], false);
			target_frags_cover(p->frags, y, r->b.x0 + x, 1, &cov);
		}
	}
}

/* The target of frags_copy: a stencil test and its ops, and maybe a clip mask and mask_out. */
struct frag_rig {
	struct raster_ctx *ctx;
	struct raster_style style;
	struct raster_stencil_test test;
	bool masked, out;
	enum raster_mask_op mop;
	uint8_t stencil[MAX_ROWS * (MAX_STRIDE + 2 * MARGIN)];
	uint8_t clip[MAX_ROWS * (MAX_STRIDE + 2 * MARGIN)];
};

/*
 * One random band through sweep (NULL: the reference) to the fragments
 * of a target on a copy of the rig's pixels, its stencil at sv and
 * mask_out at mv (copies of fr's stencil and of r's a8).
 */
static void frags_copy(const struct rig *r, struct rig *out, const struct frag_rig *fr,
		       uint8_t *sv, int32_t width, bool evenodd,
		       void (*sweep)(const struct band_rows *, const struct paint *, int32_t))
{
	struct raster_stencil st = { sv, width, MAX_ROWS, width };
	struct raster_mask cm = { (uint8_t *)fr->clip, width, MAX_ROWS, width };
	struct raster_mask mo = { out->a8, width, MAX_ROWS, width };
	struct raster_target t = { &st, &fr->test, fr->masked ? &cm : NULL, fr->out ? &mo : NULL,
				   fr->mop, false };
	struct raster_surface s = { out->px, width, MAX_ROWS, width, { 0, 0, width, MAX_ROWS },
				    &t };
	struct target_frags f;
	struct paint p = { .s = &s, .color = blend_premultiply(fr->style.color),
			   .op = fr->style.blend, .evenodd = evenodd, .frags = &f };

	*out = *r;
	out->b.cover = out->cover;
	out->b.area = out->area;
	out->b.bits = out->bits;
	out->b.scratch = out->scratch;
	memcpy(sv, fr->stencil, sizeof(fr->stencil));
	CHECK(target_frags_init(&f, fr->ctx, &s, &fr->style) == 0, "the target takes fragments");
	if (sweep)
		sweep(&out->b, &p, out->rows);
	else
		reference_frags(out, &p);
	CHECK(!sweep || band_zero(out), "cells or bits left set");
}

static void test_frags_agree_with_reference(void)
{
	static struct rig r, wide, four, ref;
	static struct frag_rig fr;
	static uint8_t sv[3][sizeof(fr.stencil)];
	int failures = 0;

	fr.ctx = raster_ctx_create();
	for (int i = 0; i < 2000 && failures < 5; i++) {
		int32_t width;
		bool evenodd = rnd() < 0.5;

		random_band(&r);
		random_pixels(&r);
		width = r.b.stride + 2 * MARGIN;
		fr.style = raster_style_default();
		fr.style.color = (uint32_t)rnd_int(0, 0xffffff) | (uint32_t)rnd_int(0, 255) << 24;
		fr.style.blend = (enum raster_blend)rnd_int(0, RASTER_BLEND_COUNT - 1);
		fr.test = (struct raster_stencil_test){
			(enum raster_stencil_func)rnd_int(0, RASTER_STENCIL_FUNC_COUNT - 1),
			(uint8_t)rnd_int(0, 3), 255, RASTER_STENCIL_INVERT, RASTER_STENCIL_INCR_WRAP,
			255 };
		fr.masked = rnd() < 0.5;
		fr.out = rnd() < 0.5;
		fr.mop = rnd() < 0.5 ? RASTER_MASK_UNION : RASTER_MASK_SUBTRACT;
		for (size_t k = 0; k < sizeof(fr.stencil); k++) {
			fr.stencil[k] = (uint8_t)(rnd() < 0.9 ? 0 : rnd_int(0, 3));
			fr.clip[k] = (uint8_t)(rnd() < 0.8 ? 255 : rnd_int(0, 255));
		}
		frags_copy(&r, &wide, &fr, sv[0], width, evenodd, band_sweep);
		frags_copy(&r, &four, &fr, sv[1], width, evenodd, band_sweep4);
		frags_copy(&r, &ref, &fr, sv[2], width, evenodd, NULL);
		if (memcmp(wide.px, ref.px, sizeof(r.px)) || memcmp(four.px, ref.px, sizeof(r.px)) ||
		    memcmp(wide.a8, ref.a8, sizeof(r.a8)) || memcmp(four.a8, ref.a8, sizeof(r.a8)) ||
		    memcmp(sv[0], sv[2], sizeof(sv[0])) || memcmp(sv[1], sv[2], sizeof(sv[1]))) {
			CHECK(0, "case %d: stride %d xend %d op %d: fragments differ", i, r.b.stride,
			      r.b.xend, fr.style.blend);
			failures++;
		}
	}
	raster_ctx_destroy(fr.ctx);
}

int main(void)
{
	RUN(test_sweeps_agree_with_reference);
	RUN(test_frags_agree_with_reference);
	return check_done();
}
