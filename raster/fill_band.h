/* SPDX-License-Identifier: MIT */
/*
 * The cells of exact area coverage as fill_exact.c sweeps them: a cell
 * value's coverage, the runs of one coverage between touched cells, and
 * the sweep of a simple ring's band row (fill_band.c).
 */
#ifndef RASTER_FILL_BAND_H
#define RASTER_FILL_BAND_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "blend.h"
#include "fill.h"

/*
 * Cells work in 1/1024 px, the units the vertices are snapped to by
 * polygon.c (rings in 24.8 are refined to them), so that the rounding of
 * row crossings and of heights split between cells adds little to the
 * snapping's.
 */

#define FULL (2u << (2 * CELL_SHIFT))	/* a cell value of one whole pixel */

/* Coverage 0 .. 255 of a cell value in units of 1/FULL px. */
static inline uint32_t cell_coverage(uint32_t v, bool evenodd)
{
	uint32_t a = (int32_t)v < 0 ? -v : v;

	if (evenodd) {
		a &= 2 * FULL - 1;
		a = a > FULL ? 2 * FULL - a : a;
	} else if (a > FULL) {
		a = FULL;
	}
	return (a * 255 + FULL / 2) >> (2 * CELL_SHIFT + 1);
}

/* How many rows ahead of the sweep pixels are prefetched, in rows of at most PREFETCH_PITCH. */
#define PREFETCH_ROWS 4
#define PREFETCH_PITCH 512

/*
 * Starts loading the pixels x0 .. x0 + pitch - 1 of row y, a few rows
 * ahead of the sweep, when the box is narrow: small shapes are bound by
 * the latency of those loads.
 */
static inline void band_prefetch_row(const struct paint *p, int32_t y, int32_t x0, int32_t pitch)
{
	if (y >= p->s->height || pitch > PREFETCH_PITCH || p->a8)
		return;

	const uint32_t *px = paint_row(p, y) + x0;

	for (int32_t x = 0; x < pitch; x += 16)
		__builtin_prefetch(px + x, 1);
}

/*
 * The n pixels from x between touched cells, all with the running sum
 * acc, of the row at d (pixels) or m (a8).
 */
static inline void cell_span(const struct paint *p, uint32_t *d, uint8_t *m, int32_t x, int32_t n,
			     uint32_t acc)
{
	uint32_t cov = cell_coverage(acc << (CELL_SHIFT + 1), p->evenodd);

	if (cov && m)
		memset(m + x, (int)cov, (size_t)n);
	else if (cov)
		blend_op_span(d + x, n, p->color, cov, p->op);
}

/* A span of one coverage between a row's touched pairs of quads: pixels x .. end - 1, sum run. */
struct band_span {
	int32_t x, end;
	uint32_t run;
};

/*
 * The rows of a simple ring's band: covers and areas of their cells,
 * stride cells a row (a multiple of 8), one bit a quad of four cells
 * touched, words words a row; cells from xend on lie right of the clip.
 * Row r is the grid's row y0 + r, whose cell 0 is pixel x0; the pixels go
 * to the paint's surface, or its a8 mask, or its fragments. px: the
 * pixels of cell 0 of row 0, pitch pixels from row to row, that the walk
 * of the band's edges prefetches where it stores a cell (NULL: none, as
 * into an a8 mask or to fragments). scratch: band_scratch_bytes for the
 * band's rows, which the sweep onto pixels under SRC_OVER takes.
 */
struct band_rows {
	uint32_t *cover, *area;
	uint64_t *bits;
	int32_t stride, words, xend;
	int32_t x0, y0;
	const uint32_t *px;
	ptrdiff_t pitch;
	void *scratch;
};

/*
 * The scratch of a band of rows rows of stride cells: one row's spans
 * (at most one a pair and one more), the first pair of each row and one
 * past the last, and each row's touched pairs of quads (stride / 8 at
 * most), with room for 32 more past them, the width of one vector store.
 */
static inline size_t band_scratch_bytes(int32_t stride, int32_t rows)
{
	size_t pairs = (size_t)stride / 8;

	return (pairs + 1) * sizeof(struct band_span) + ((size_t)rows + 1) * sizeof(int32_t) +
	       ((size_t)rows * pairs + 32) * sizeof(uint16_t);
}

/*
 * Sweeps rows 0 .. n - 1 of a band, each on its own, the pixels of row
 * r + PREFETCH_ROWS prefetched (band_prefetch_row) before row r, those
 * of the next band's first rows too: touched quads four
 * pixels at a time (one by one under operators but SRC_OVER, and where
 * the clip cuts them), the pixels between them as spans of one coverage;
 * cells and bits zeroed as read. With p->frags set, the coverages the a8
 * sweep would store go to the fragments instead (target_frags_span a
 * span, target_frags_cover a touched quad's pixels left of the clip),
 * none at 0.
 */
void band_sweep4(const struct band_rows *b, const struct paint *p, int32_t n);

/*
 * band_sweep4, pixel for pixel, eight cells a step (the aligned pairs of
 * quads with one touched) where the CPU has AVX2 and the rows are onto
 * pixels, under SRC_OVER or an operator of blend_oct_op (under SRC_OVER
 * a translucent span of 16 pixels or more sixteen a step where it has
 * AVX-512 too); to the fragments, a pair of quads a target_frags_cover,
 * under any operator. Under SRC_OVER onto pixels where the CPU has
 * AVX-512 VBMI2, each row's touched pairs are listed first, in b's
 * scratch, 32 a vector instruction, then blended two at a time in a pass
 * free of unpredictable branches that lists the spans between them,
 * which are filled after; under the operators of blend_oct_op too, their
 * pairs blended one at a time.
 */
void band_sweep(const struct band_rows *b, const struct paint *p, int32_t n);

#endif
