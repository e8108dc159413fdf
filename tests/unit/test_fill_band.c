/* SPDX-License-Identifier: MIT */
/*
 * The sweep of a simple ring's band rows (raster/fill_band.c) on random
 * rows: band_sweep (eight cells a step in AVX2 where the CPU has it, under
 * SRC_OVER and under MULTIPLY, SCREEN and DST_OUT) gives
 * band_sweep4's pixels byte for byte, and both give those of a plain
 * reference that takes the cells one at a time, with every operator, onto
 * pixels and into an a8 mask, clipped anywhere in the row, across bitmap
 * words; both leave every cell and bit zero.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#define RNG_SEED 0x5eedba4d0001ull
#include "../rng.h"
#include "blend.h"
#include "fill_band.h"

#define MAX_STRIDE 1040
#define MAX_ROWS 6
#define MARGIN 8	/* pixels right of the band on the surface, and its x0 at most */

struct rig {
	uint32_t cover[MAX_ROWS * MAX_STRIDE], area[MAX_ROWS * MAX_STRIDE];
	uint64_t bits[MAX_ROWS * 5];
	uint32_t px[MAX_ROWS * (MAX_STRIDE + 2 * MARGIN)];
	uint8_t a8[MAX_ROWS * (MAX_STRIDE + 2 * MARGIN)];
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

	if (!__builtin_cpu_supports("avx2"))
		printf("# no AVX2 here: band_sweep is band_sweep4\n");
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

int main(void)
{
	RUN(test_sweeps_agree_with_reference);
	return check_done();
}
