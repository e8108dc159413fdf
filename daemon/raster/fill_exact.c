/* SPDX-License-Identifier: MIT */
/*
 * Exact area coverage, the idea of FreeType's "gray" rasterizer: each edge
 * adds to the pixel cells it passes through the height it spans there
 * (cover) and twice the area left of it inside the cell (area), both in 24.8
 * units. Sweeping a row from the left, the running sum of covers is the
 * winding number times 256 of the area right of the cells seen so far, so a
 * cell's coverage is 512 (covers to its left + its cover) - its area, in
 * units of 1/131072 px, and the pixels between cells share the running sum.
 *
 * Cells live in a dense array per band of rows over the polygon's bounding
 * box, with one bit per cell marking those touched: the sweep visits them in
 * x order by scanning the bits, so nothing is sorted, untouched rows and
 * columns cost one bitmap word per 64 cells, and cells are zeroed as they
 * are read. Edges are bucketed by their first band and kept in an active
 * list while they reach into the band.
 *
 * Cover and area are summed modulo 2^32: even-odd coverage only depends on
 * the sum modulo 2^18 and stays exact; nonzero coverage is exact up to a
 * winding number of 16383 inside one pixel.
 */
#include <errno.h>

#include "blend.h"
#include "fill.h"

/* Cells per band: 256 KiB of cells, which stays in the cache. */
#define BAND_CELLS 32768

/* How many rows ahead of the sweep pixels are prefetched. */
#define PREFETCH_ROWS 4

/* tag: the first edge to reach the cell, plus a flag for a later non-neighbour. */
#define TAG_COMPLEX 0x80000000u

struct cell {
	uint32_t cover, area, tag, pad;
};

/* An edge, top to bottom, x relative to the grid's left edge. */
struct cedge {
	int32_t band;		/* first band it reaches into; the sort key */
	int32_t x0, y0, x1, y1, dir;
};

struct grid {
	struct cell *cells;	/* rows x pitch */
	uint64_t *bits;		/* rows x words: cells touched */
	int32_t pitch, words;
	int32_t x0, row0, rows;	/* pixel of cell 0 in the band, rows in the band */
	int32_t xend;		/* cells from here on lie right of the clip */
	const struct cedge *e;	/* the band's active edges, for complex cells */
	const uint32_t *act;
	uint32_t nact;
	struct row_piece *pieces;
};

static inline void cell_add(struct grid *g, int32_t r, int32_t c, int32_t cover,
			    int32_t area, uint32_t id)
{
	struct cell *ce = &g->cells[(size_t)r * (size_t)g->pitch + (size_t)c];
	uint32_t first = ce->tag & ~TAG_COMPLEX;

	ce->cover += (uint32_t)cover;
	ce->area += (uint32_t)area;
	if (!first)
		ce->tag = id;
	else if (id - first + 1 > 2)	/* neither the same edge nor a neighbour */
		ce->tag |= TAG_COMPLEX;
	g->bits[(size_t)r * (size_t)g->words + (size_t)(c >> 6)] |= 1ull << (c & 63);
}

/*
 * The piece of an edge inside grid row r, from x = xa to x = xb, h > 0 high,
 * split at cell boundaries. A piece spans height in proportion to its width,
 * rounded to nearest at each boundary, and always h in total.
 */
static void row_piece(struct grid *g, int32_t r, int32_t xa, int32_t xb, int32_t h,
		      int32_t dir, uint32_t id)
{
	int32_t xl = xa < xb ? xa : xb, xr = xa < xb ? xb : xa;
	int32_t c0 = xl >> FIX_SHIFT, c1 = (xr - 1) >> FIX_SHIFT;
	int32_t dh = dir * h;

	if (c1 <= c0) {
		cell_add(g, r, c0, dh, dh * (xl + xr - 2 * (c0 << FIX_SHIFT)), id);
		return;
	}

	int32_t dx = xr - xl;
	int32_t num = h * (((c0 + 1) << FIX_SHIFT) - xl) + dx / 2;
	int32_t y = num / dx, rem = num % dx;
	int32_t lift = (h << FIX_SHIFT) / dx, mod = (h << FIX_SHIFT) % dx;
	int32_t prev = y;

	cell_add(g, r, c0, dir * y, dir * y * ((xl & (FIX_ONE - 1)) + FIX_ONE), id);
	for (int32_t c = c0 + 1; c < c1; c++) {
		y += lift;
		rem += mod;
		if (rem >= dx) {
			rem -= dx;
			y++;
		}
		cell_add(g, r, c, dir * (y - prev), dir * (y - prev) * FIX_ONE, id);
		prev = y;
	}
	cell_add(g, r, c1, dir * (h - prev), dir * (h - prev) * (xr - (c1 << FIX_SHIFT)), id);
}

/* |x - x0| at height y of e, rounded to nearest: numerator and quotient. */
static int64_t edge_offset(const struct cedge *e, int64_t adx, int32_t y, int64_t *rem)
{
	int64_t dy = e->y1 - e->y0;
	int64_t num = adx * (y - e->y0) + dy / 2;

	*rem = num % dy;
	return num / dy;
}

/* Adds the part of e between ytop and ybot (24.8, row boundaries) to the grid. */
/*
 * A horizontal edge adds nothing, but the winding number changes along it
 * inside the row it crosses: its cells are tagged so that they are checked
 * for meeting other edges like the rest.
 */
static void edge_flat(struct grid *g, const struct cedge *e, uint32_t id)
{
	int32_t xl = e->x0 < e->x1 ? e->x0 : e->x1, xr = e->x0 < e->x1 ? e->x1 : e->x0;

	if (!(e->y0 & (FIX_ONE - 1)))
		return;
	for (int32_t c = xl >> FIX_SHIFT; c <= (xr - 1) >> FIX_SHIFT; c++)
		cell_add(g, (e->y0 >> FIX_SHIFT) - g->row0, c, 0, 0, id);
}

static void edge_band(struct grid *g, const struct cedge *e, int32_t ytop, int32_t ybot)
{
	uint32_t id = (uint32_t)(e - g->e) + 1;

	if (e->y0 == e->y1) {
		edge_flat(g, e, id);
		return;
	}
	int32_t y = e->y0 > ytop ? e->y0 : ytop;
	int32_t ye = e->y1 < ybot ? e->y1 : ybot;
	int64_t dy = e->y1 - e->y0;
	int64_t adx = e->x1 > e->x0 ? e->x1 - e->x0 : e->x0 - e->x1;
	int32_t sx = e->x1 > e->x0 ? 1 : -1;
	int64_t rem, lift = adx * FIX_ONE / dy, mod = adx * FIX_ONE % dy;
	int32_t x = e->x0 + sx * (int32_t)edge_offset(e, adx, y, &rem);
	int32_t yn = (y & ~(FIX_ONE - 1)) + FIX_ONE;
	int64_t q = edge_offset(e, adx, yn, &rem);
	int32_t r = (y >> FIX_SHIFT) - g->row0;

	for (; yn < ye; yn += FIX_ONE, r++) {
		int32_t xn = e->x0 + sx * (int32_t)q;

		row_piece(g, r, x, xn, yn - y, e->dir, id);
		x = xn;
		y = yn;
		q += lift;
		rem += mod;
		if (rem >= dy) {
			rem -= dy;
			q++;
		}
	}
	if (ye > y)
		row_piece(g, r, x, ye == e->y1 ? e->x1 : e->x0 + sx * (int32_t)q, ye - y, e->dir,
			  id);
}

/* Collects the pieces of the active edges inside grid row r; returns how many. */
static uint32_t row_pieces(const struct grid *g, int32_t r)
{
	int32_t top = (g->row0 + r) << FIX_SHIFT;
	uint32_t n = 0;
	int64_t rem;

	for (uint32_t i = 0; i < g->nact; i++) {
		const struct cedge *e = &g->e[g->act[i]];
		int32_t ys = e->y0 > top ? e->y0 : top;
		int32_t ye = e->y1 < top + FIX_ONE ? e->y1 : top + FIX_ONE;
		int64_t adx = e->x1 > e->x0 ? e->x1 - e->x0 : e->x0 - e->x1;
		int32_t sx = e->x1 > e->x0 ? 1 : -1;

		if (ys >= ye)
			continue;
		g->pieces[n++] = (struct row_piece){
			e->x0 + sx * (int32_t)edge_offset(e, adx, ys, &rem), ys - top,
			e->x0 + sx * (int32_t)edge_offset(e, adx, ye, &rem), ye - top, e->dir,
		};
	}
	return n;
}

/* Coverage 0 .. 255 of a cell value in units of 1/131072 px. */
static inline uint32_t coverage(uint32_t v, bool evenodd)
{
	uint32_t a = (int32_t)v < 0 ? -v : v;

	if (evenodd) {
		a &= 0x3ffff;
		a = a > 0x20000 ? 0x40000 - a : a;
	} else if (a > 0x20000) {
		a = 0x20000;
	}
	return (a * 255 + 0x10000) >> 17;
}

static void sweep_row(struct grid *g, const struct paint *p, int32_t r)
{
	uint64_t *bits = g->bits + (size_t)r * (size_t)g->words;
	struct cell *cells = g->cells + (size_t)r * (size_t)g->pitch;
	uint32_t *dst = paint_row(p, g->row0 + r) + g->x0;
	uint32_t acc = 0, cov, npieces = UINT32_MAX;
	int32_t next = 0;

	for (int32_t w = 0; w < g->words; w++) {
		for (uint64_t m = bits[w]; m; m &= m - 1) {
			int32_t c = w * 64 + __builtin_ctzll(m);
			struct cell ce = cells[c];

			cov = coverage(acc << 9, p->evenodd);
			if (cov && c > next)
				blend_span(dst + next, c - next, blend_cover(p->color, cov));
			cells[c] = (struct cell){ 0, 0, 0, 0 };
			acc += ce.cover;
			cov = coverage((acc << 9) - ce.area, p->evenodd);
			if (ce.tag & TAG_COMPLEX) {
				int exact;

				npieces = npieces == UINT32_MAX ? row_pieces(g, r) : npieces;
				exact = overlap_coverage(g->pieces, npieces, c, p->evenodd);
				cov = exact < 0 ? cov : (uint32_t)exact;
			}
			if (cov && c < g->xend)
				blend_pixel(dst + c, blend_cover(p->color, cov));
			next = c + 1;
		}
		bits[w] = 0;
	}
}

/* Builds the edges relative to the grid, horizontal ones too; returns how many. */
static uint32_t build_edges(const struct rings *rg, struct cedge *e, int32_t x0,
			    int32_t row0, int32_t band_rows, int32_t nbands)
{
	const struct fix_point *v = rg->pts;
	int32_t ox = x0 << FIX_SHIFT;
	uint32_t n = 0;

	for (uint32_t c = 0; c < rg->ncontours; v += rg->counts[c], c++) {
		for (uint32_t i = 0; i < rg->counts[c]; i++) {
			struct fix_point a = v[i], b = v[i + 1 < rg->counts[c] ? i + 1 : 0];
			int32_t dir = a.y < b.y ? 1 : -1;

			if (dir < 0) {
				struct fix_point t = a;

				a = b, b = t;
			}

			int32_t band = ((a.y >> FIX_SHIFT) - row0) / band_rows;

			/* a horizontal edge on the bottom of the last row lies below it */
			band = band < nbands ? band : nbands - 1;
			e[n++] = (struct cedge){ band, a.x - ox, a.y, b.x - ox, b.y, dir };
		}
	}
	return n;
}

/*
 * Starts loading the pixels of row r of the band, a few rows ahead of the
 * sweep: blending small shapes is bound by the latency of those loads.
 */
static void prefetch_row(const struct grid *g, const struct paint *p, int32_t r)
{
	if (r >= g->rows || g->row0 + r >= p->s->height || g->pitch > 512)
		return;

	const uint32_t *row = paint_row(p, g->row0 + r) + g->x0;

	for (int32_t x = 0; x < g->pitch; x += 16)
		__builtin_prefetch(row + x, 1);
}

/* Rasterizes the band of the n edges in act; returns how many reach below it. */
static uint32_t band_pass(struct grid *g, const struct paint *p, const struct cedge *e,
			  uint32_t *act, uint32_t n, int32_t last_row)
{
	int32_t ytop = g->row0 << FIX_SHIFT;
	int32_t rows = last_row - g->row0 < g->rows ? last_row - g->row0 : g->rows;
	int32_t ybot = (g->row0 + rows) << FIX_SHIFT;
	uint32_t keep = 0;

	g->act = act;
	g->nact = n;
	for (uint32_t i = 0; i < n; i++)
		edge_band(g, &e[act[i]], ytop, ybot);
	for (int32_t r = 0; r < rows; r++) {
		prefetch_row(g, p, r + PREFETCH_ROWS);
		sweep_row(g, p, r);
	}
	for (uint32_t i = 0; i < n; i++)
		if (e[act[i]].y1 > ybot)
			act[keep++] = act[i];
	return keep;
}

static int reserve(struct raster_ctx *ctx, const struct rings *rg, struct grid *g,
		   int32_t nbands)
{
	size_t cells = (size_t)g->rows * (size_t)g->pitch;
	size_t words = (size_t)g->rows * (size_t)g->words;
	size_t order = 2 * (size_t)rg->npts + (size_t)nbands + 1;

	if (raster_buf_reserve_zeroed(&ctx->cells, cells * sizeof(struct cell)) ||
	    raster_buf_reserve_zeroed(&ctx->bits, words * sizeof(uint64_t)) ||
	    raster_buf_reserve(&ctx->edges, rg->npts * (sizeof(struct cedge) +
							sizeof(struct row_piece))) ||
	    raster_buf_reserve(&ctx->order, order * sizeof(uint32_t)))
		return -ENOMEM;
	g->cells = ctx->cells.data;
	g->bits = ctx->bits.data;
	return 0;
}

int fill_exact(struct raster_ctx *ctx, const struct rings *rg, const struct paint *p)
{
	int32_t row0 = rg->min.y >> FIX_SHIFT;
	int32_t row1 = (rg->max.y + FIX_ONE - 1) >> FIX_SHIFT;
	struct grid g = { .x0 = rg->min.x >> FIX_SHIFT };

	g.xend = rg->box.x1 - g.x0;

	g.pitch = (rg->max.x >> FIX_SHIFT) - g.x0 + 1;
	g.words = (g.pitch + 63) / 64;
	g.rows = BAND_CELLS / g.pitch;
	g.rows = g.rows < 1 ? 1 : g.rows > row1 - row0 ? row1 - row0 : g.rows;

	int32_t nbands = (row1 - row0 + g.rows - 1) / g.rows;

	if (reserve(ctx, rg, &g, nbands))
		return -ENOMEM;

	struct cedge *e = ctx->edges.data;
	uint32_t n = build_edges(rg, e, g.x0, row0, g.rows, nbands);

	g.e = e;
	g.pieces = (struct row_piece *)(e + rg->npts);
	uint32_t *order = ctx->order.data, *act = order + n, *starts = act + n;
	uint32_t na = 0;

	scan_order(order, starts, e, sizeof(*e), n, 0, nbands);
	for (int32_t b = 0; b < nbands; b++) {
		for (uint32_t k = starts[b]; k < starts[b + 1]; k++)
			act[na++] = order[k];
		g.row0 = row0 + b * g.rows;
		na = band_pass(&g, p, e, act, na, row1);
	}
	return 0;
}
