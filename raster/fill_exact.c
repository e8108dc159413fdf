/* SPDX-License-Identifier: MIT */
/*
 * Exact area coverage, the idea of FreeType's "gray" rasterizer: each edge
 * adds to the pixel cells it passes through the height it spans there
 * (cover) and twice the area left of it inside the cell (area), in units of
 * 1/1024 px (CELL_ONE). Sweeping a row from the left, the running sum of
 * covers is CELL_ONE times the winding number right of the cells seen so
 * far, so a cell's coverage is 2 CELL_ONE (covers to its left + its cover)
 * - its area, in units of 1/FULL px, and the pixels between cells share the
 * running sum.
 *
 * Rows are processed top to bottom with an active edge list; each active
 * edge walks down by a DDA, so its x at every row boundary costs no
 * division. A row's cells live in a dense array over the polygon's bounding
 * box with one bit per cell marking those touched: the sweep visits them in
 * x order by scanning the bits, so nothing is sorted, untouched columns cost
 * one bitmap word per 64 cells, and cells are zeroed as they are read.
 *
 * Summed cover and area are exact while the winding number takes at most
 * two adjacent values in a pixel. Each cell remembers the first edge that
 * reached it and a second one, its neighbour in the contour; when any
 * other edge arrives too (one not neighbouring the first, or a third, even
 * if it neighbours the second), the cell is computed exactly from the
 * row's pieces instead (fill_overlap.c). Horizontal edges reach cells for this
 * purpose only. A single simple ring (every triangle, every stroked
 * segment, a star outline) has winding numbers 0 and 1 only, so none of
 * this is needed; when it is also narrow, with few pixels for its edges'
 * cells, its cells are kept instead as a dense row of differences whose
 * running sum is the coverage value of each pixel, and the row between
 * its leftmost and rightmost cell is swept and blended four pixels at a
 * time, without bitmap, tags or per-cell branches, the four coverages
 * going from registers to the blend (a store of each and a load of the
 * four would stall on store forwarding).
 *
 * The edges come from rings, or from parts of ring edges that bound
 * winding numbers 0 and 1 only (fill_exact_parts): simple, whatever their
 * number; a part's walk is its whole edge's, started at its first row.
 *
 * Cover and area are summed modulo 2^32: even-odd coverage only depends on
 * the sum modulo 2 FULL = 2^22 and stays exact; nonzero coverage is exact up
 * to a winding number of 1023 inside one pixel.
 */
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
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

/* How many rows ahead of the sweep pixels are prefetched. */
#define PREFETCH_ROWS 4

#define TAG_COMPLEX 0x80000000u

/*
 * Simple rings at most this many pixels wide, with at most this many
 * pixels per cell their edges cross, take the dense row: its cost per
 * pixel is several times a span's, its cost per cell a fraction of the
 * sparse sweep's.
 */
#define DENSE_PITCH 256
#define DENSE_AREA 5
/* The dense row reads differences up to three cells past its last one, plus one. */
#define DENSE_PAD 4

struct cell {
	uint32_t cover, area;
	uint32_t tag;		/* id of the first edge here, | TAG_COMPLEX */
	uint32_t second;	/* id of the second edge here, a neighbour of the first */
};

/*
 * An edge, or a part of one, top to bottom, x relative to the grid's left,
 * and its walk down: x at each row boundary is the whole edge's, rounded.
 */
struct cedge {
	int32_t row;		/* first pixel row; the sort key */
	int32_t x0, y0, x1, y1, dir;
	uint32_t id;		/* index + 1 */
	uint32_t wrap;		/* for a contour's first or last edge the other one's id */
	int32_t x;		/* x where the current row's piece starts */
	int32_t piece_row;	/* row of the piece last stored for it, and its index */
	uint32_t piece;
	int32_t dy;		/* the whole edge's height: y1 - y0 unless a part */
	int64_t q, rem, lift, mod;	/* |x - x0| at the next row boundary, and its step */
};

/* The cells of one row over the bounding box, and the row's edge pieces. */
struct row {
	struct cell *cells;
	uint64_t *bits;
	int32_t pitch, words;
	int32_t x0;		/* pixel of cell 0 */
	int32_t xend;		/* cells from here on lie right of the clip */
	struct row_piece *pieces;
	uint32_t npieces;
	uint32_t vertices;	/* pieces ending inside the row */
	const struct cedge *e;	/* all edges, by id - 1 */
	bool simple;		/* one simple ring: no cell needs tagging */
	uint32_t *diff;		/* for a narrow simple ring, pitch + DENSE_PAD differences */
	int32_t lo, hi;		/* the cells of the row's pieces */
};

/* Whether edges with ids a != b meet at a vertex of their contour. */
static bool neighbours(const struct cedge *e, uint32_t a, uint32_t b)
{
	const struct cedge *lo = &e[(a < b ? a : b) - 1];
	uint32_t hi = a < b ? b : a;

	if (hi == lo->id + 1)	/* unless lo ends its contour and hi starts the next */
		return !(lo->wrap && lo->wrap < lo->id);
	return lo->wrap == hi;
}

/* Whether edge id is not horizontal and runs in y as dir does. */
static bool runs(const struct cedge *e, uint32_t id, int32_t dir)
{
	return e[id - 1].dir == dir && e[id - 1].y0 != e[id - 1].y1;
}

/*
 * Edge id reaches a cell that edge first reached before it. Only one edge,
 * or two that are neighbours, leave at most two adjacent winding numbers
 * in the pixel: a third edge, even one neighbouring the second, can make
 * three (the chain A - B - C with A and C side by side, B beyond them).
 * Unless the chain of neighbours (first to second, the cell's chain so
 * far) and the new edge, a neighbour of one of its ends, all run one way
 * in y: consecutive edges going one way are a graph x(y) within the row,
 * which meets each line of the row once, so the pixel holds the winding
 * number left of it and that plus dir only. Curves flattened into many
 * short edges put long such chains in one pixel.
 */
static void note_other(const struct row *g, struct cell *ce, uint32_t first, uint32_t id)
{
	int32_t dir = g->e[id - 1].dir;
	bool chain = ce->second && runs(g->e, id, dir) && runs(g->e, first, dir) &&
		     runs(g->e, ce->second, dir);

	if (!ce->second && neighbours(g->e, first, id))
		ce->second = id;
	else if (chain && neighbours(g->e, ce->second, id))
		ce->second = id;
	else if (chain && neighbours(g->e, first, id))
		ce->tag = id | (ce->tag & TAG_COMPLEX);
	else
		ce->tag |= TAG_COMPLEX;
}

static inline void cell_add(struct row *g, int32_t c, int32_t cover, int32_t area,
			    const struct cedge *e)
{
	struct cell *ce = &g->cells[c];
	uint32_t first = ce->tag & ~TAG_COMPLEX;

	if (g->diff) {
		g->diff[c] += ((uint32_t)cover << (CELL_SHIFT + 1)) - (uint32_t)area;
		g->diff[c + 1] += (uint32_t)area;
		return;
	}
	ce->cover += (uint32_t)cover;
	ce->area += (uint32_t)area;
	g->bits[c >> 6] |= 1ull << (c & 63);
	if (g->simple)
		return;
	if (!first)
		ce->tag = e->id;
	else if (first != e->id && e->id != ce->second)
		note_other(g, ce, first, e->id);
}

/*
 * The whole cells c0 .. c1 - 1 that a piece h high and dx wide crosses,
 * whose height up to c0 is y (and rem / dx); returns the height up to c1.
 */
static int32_t add_middle(struct row *g, const struct cedge *e, int32_t c0, int32_t c1,
			  int32_t y, int32_t rem, int32_t h, int32_t dx)
{
	int32_t lift = (h << CELL_SHIFT) / dx, mod = (h << CELL_SHIFT) % dx;
	int32_t dir = e->dir, prev = y;

	for (int32_t c = c0; c < c1; c++) {
		int32_t carry;

		rem += mod;
		carry = rem >= dx;	/* unpredictable: kept free of branches */
		rem -= dx & -carry;
		y += lift + carry;
		cell_add(g, c, dir * (y - prev), dir * (y - prev) * CELL_ONE, e);
		prev = y;
	}
	return y;
}

/*
 * The piece of edge e inside the row, from x = xa to x = xb, h > 0 high,
 * split at cell boundaries. A piece spans height in proportion to its
 * width, rounded to nearest at each boundary, and always h in total.
 */
static void add_piece(struct row *g, const struct cedge *e, int32_t xa, int32_t xb,
		      int32_t h)
{
	int32_t xl = xa < xb ? xa : xb, xr = xa < xb ? xb : xa;
	int32_t c0 = xl >> CELL_SHIFT, c1 = (xr - 1) >> CELL_SHIFT;
	int32_t dir = e->dir, dh = dir * h;

	g->lo = c0 < g->lo ? c0 : g->lo;
	g->hi = c1 > g->hi ? c1 : c0 > g->hi ? c0 : g->hi;	/* c1 < c0 on a cell side */
	if (c1 <= c0) {
		cell_add(g, c0, dh, dh * (xl + xr - 2 * (c0 << CELL_SHIFT)), e);
		return;
	}

	int32_t dx = xr - xl;
	int32_t num = h * (((c0 + 1) << CELL_SHIFT) - xl) + dx / 2;
	int32_t y = num / dx;

	cell_add(g, c0, dir * y, dir * y * ((xl & (CELL_ONE - 1)) + CELL_ONE), e);
	if (c1 > c0 + 1)	/* the second division only for a piece crossing 3+ cells */
		y = add_middle(g, e, c0 + 1, c1, y, num % dx, h, dx);
	cell_add(g, c1, dir * (h - y), dir * (h - y) * (xr - (c1 << CELL_SHIFT)), e);
}

/* |x - x at the top| of an edge adx wide and dy > 0 high, at height h below its top, rounded. */
static int64_t edge_run(int64_t adx, int32_t dy, int64_t h)
{
	return (adx * h + dy / 2) / dy;
}

/*
 * Prepares the walk of e, which lies on an edge adx wide whose top is at
 * y = top: |x - x0| at the first row boundary below y0, rounded.
 */
static void edge_start(struct cedge *e, int32_t top, int64_t adx)
{
	int32_t dy = e->dy;
	int64_t num = adx * ((e->y0 | (CELL_ONE - 1)) + 1 - top) + dy / 2;

	e->x = e->x0;
	if (!dy)
		return;
	e->q = num / dy - edge_run(adx, dy, e->y0 - top);
	e->rem = num % dy;
	e->lift = (adx << CELL_SHIFT) / dy;
	e->mod = (adx << CELL_SHIFT) % dy;
}

/*
 * A horizontal edge adds nothing, but the winding number changes along it
 * inside its row: its cells are tagged so that they are checked for meeting
 * other edges like the rest.
 */
static void edge_flat(struct row *g, const struct cedge *e)
{
	int32_t xl = e->x0 < e->x1 ? e->x0 : e->x1, xr = e->x0 < e->x1 ? e->x1 : e->x0;

	if (!(e->y0 & (CELL_ONE - 1)))
		return;
	for (int32_t c = xl >> CELL_SHIFT; c <= (xr - 1) >> CELL_SHIFT; c++)
		cell_add(g, c, 0, 0, e);
}

/* Adds e's piece inside the row starting at top and steps e to the next row. */
static void edge_row(struct row *g, struct cedge *e, int32_t top)
{
	if (e->y0 == e->y1) {
		if (!g->simple)
			edge_flat(g, e);
		return;
	}

	int32_t ys = e->y0 > top ? e->y0 : top;
	int32_t ye = e->y1 < top + CELL_ONE ? e->y1 : top + CELL_ONE;
	int32_t dy = e->dy;
	int32_t xb = ye == e->y1 ? e->x1 : e->x0 + (int32_t)(e->x1 > e->x0 ? e->q : -e->q);

	add_piece(g, e, e->x, xb, ye - ys);
	if (!g->simple) {	/* the pieces serve the overlap checks only */
		e->piece_row = top;
		e->piece = g->npieces;
		g->vertices += ys > top || ye < top + CELL_ONE;
		g->pieces[g->npieces++] = (struct row_piece){ e->x, ys - top, xb, ye - top, e->dir };
	}
	e->x = xb;

	int64_t rem = e->rem + e->mod, carry = rem >= dy;	/* free of branches */

	e->rem = rem - (dy & -carry);
	e->q += e->lift + carry;
}

/* Tags the touched cells c0 .. c1 complex unless edges a and b alone reached them. */
static void tag_wedge(struct row *g, int32_t c0, int32_t c1, uint32_t a, uint32_t b)
{
	for (int32_t c = c0; c <= c1; c++) {
		uint32_t first = g->cells[c].tag & ~TAG_COMPLEX, second = g->cells[c].second;
		bool ours = (first == a || first == b) && (!second || second == a || second == b);

		if ((g->bits[c >> 6] >> (c & 63) & 1) && !ours)
			g->cells[c].tag |= TAG_COMPLEX;
	}
}

/*
 * Below a top vertex (or above a bottom one) inside the row, the winding
 * number left of the pixels between its two edges changes within the row,
 * so another edge there can make three values meet in one pixel: such
 * cells are computed exactly too. Each vertex is found from its first edge
 * and the next one in the contour, so this is linear in the row's edges.
 */
static void tag_vertices(struct row *g, const struct cedge *e, const uint32_t *act,
			 uint32_t n, int32_t top)
{
	const struct row_piece *pc = g->pieces;

	for (uint32_t i = 0; i < n; i++) {
		const struct cedge *a = &e[act[i]];
		const struct cedge *b = &e[a->wrap && a->wrap < a->id ? a->wrap - 1 : a->id];

		if (a->y0 == a->y1 || b->y0 == b->y1 || b->piece_row != top)
			continue;

		const struct row_piece *p = &pc[a->piece], *q = &pc[b->piece];
		bool vtop = p->y0 > 0 && q->y0 == p->y0 && q->x0 == p->x0;
		bool vbot = p->y1 < CELL_ONE && q->y1 == p->y1 && q->x1 == p->x1;

		if (!vtop && !vbot)
			continue;

		int32_t lo = p->x0 < p->x1 ? p->x0 : p->x1, hi = p->x0 < p->x1 ? p->x1 : p->x0;

		lo = q->x0 < lo ? q->x0 : q->x1 < lo ? q->x1 : lo;
		hi = q->x0 > hi ? q->x0 : q->x1 > hi ? q->x1 : hi;
		tag_wedge(g, lo >> CELL_SHIFT, hi >> CELL_SHIFT, a->id, b->id);
	}
}

/* Coverage 0 .. 255 of a cell value in units of 1/FULL px. */
static inline uint32_t coverage(uint32_t v, bool evenodd)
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

/*
 * The n pixels from x between touched cells, all with the running sum
 * acc, of the row at d (pixels) or m (a8).
 */
static inline void sweep_span(const struct paint *p, uint32_t *d, uint8_t *m, int32_t x, int32_t n,
			      uint32_t acc)
{
	uint32_t cov = coverage(acc << (CELL_SHIFT + 1), p->evenodd);

	if (cov && m)
		memset(m + x, (int)cov, (size_t)n);
	else if (cov)
		blend_op_span(d + x, n, p->color, cov, p->op);
}

/* The row of pixels (NULL for a8) and of a8 coverage (NULL for pixels) that row y of g writes. */
static void paint_rows(const struct paint *p, const struct row *g, int32_t y, uint32_t **d,
		       uint8_t **m)
{
	*d = NULL;
	*m = NULL;
	if (p->a8)
		*m = p->a8 + (size_t)y * (size_t)p->a8_stride + g->x0;
	else
		*d = paint_row(p, y) + g->x0;
}

static void sweep_row(struct row *g, const struct paint *p, int32_t y)
{
	uint32_t *dst, acc = 0, cov;
	uint8_t *a8;
	int32_t next = 0;

	paint_rows(p, g, y, &dst, &a8);
	for (int32_t w = 0; w < g->words; w++) {
		for (uint64_t m = g->bits[w]; m; m &= m - 1) {
			int32_t c = w * 64 + __builtin_ctzll(m);
			struct cell ce = g->cells[c];

			if (c > next)
				sweep_span(p, dst, a8, next, c - next, acc);
			g->cells[c] = (struct cell){ 0, 0, 0, 0 };
			acc += ce.cover;
			cov = coverage((acc << (CELL_SHIFT + 1)) - ce.area, p->evenodd);
			if (ce.tag & TAG_COMPLEX) {
				int exact = overlap_coverage(g->pieces, g->npieces, c, p->evenodd);

				cov = exact < 0 ? cov : (uint32_t)exact;
			}
			if (cov && c < g->xend && a8)
				a8[c] = (uint8_t)cov;
			else if (cov && c < g->xend)
				blend_op_pixel(dst + c, p->color, cov, p->op);
			next = c + 1;
		}
		g->bits[w] = 0;
	}
}

/* Coverage 0 .. 255 of dense cell c, the running sum v stepped past it; zeroes c. */
static inline uint32_t dense_step(struct row *g, int32_t c, uint32_t *v)
{
	uint32_t a;

	*v += g->diff[c];
	g->diff[c] = 0;
	a = (int32_t)*v < 0 ? -*v : *v;
	a = a < FULL ? a : FULL;	/* winding 0 or 1: both rules agree */
	return (a * 255 + FULL / 2) >> (2 * CELL_SHIFT + 1);
}

typedef int32_t dense_v4 __attribute__((vector_size(16)));

/*
 * dense_step of cells c .. c + 3 at once, as blend_cover4 takes them: the
 * running sums by two shifted adds, v the sum before them in every lane.
 */
static inline blend_v4 dense_step4(struct row *g, int32_t c, dense_v4 *v)
{
	const dense_v4 zero = { 0 };
	dense_v4 x, m;

	memcpy(&x, g->diff + c, sizeof(x));
	memcpy(g->diff + c, &zero, sizeof(zero));
	x += __builtin_shufflevector(x, zero, 4, 0, 1, 2);
	x += __builtin_shufflevector(x, zero, 4, 4, 0, 1);
	x += *v;
	*v = __builtin_shufflevector(x, x, 3, 3, 3, 3);
	m = x >> 31;
	x = (x ^ m) - m;
	m = x > (int32_t)FULL;	/* winding 0 or 1: both rules agree */
	x = (x & ~m) | ((int32_t)FULL & m);
	x = ((x << 8) - x + (int32_t)(FULL / 2)) >> (2 * CELL_SHIFT + 1);
	return (blend_v4)(x | x << 16);
}

/*
 * The row of a narrow simple ring: running sums of the differences, zeroed
 * as read. Cells from xend on lie right of the clip, maybe past the
 * surface, and are never blended; a group of four may run past the last
 * cell while it stays left of xend, zero coverage leaving a pixel as it was.
 */
static void sweep_dense(struct row *g, const struct paint *p, int32_t y)
{
	uint32_t *dst;
	uint8_t *m;
	int32_t c = g->lo, hi = g->hi, end = hi < g->xend ? hi + 1 : g->xend;
	blend_v4 s = (blend_v4){ 0 } + p->color;
	dense_v4 v4 = { 0 };
	uint32_t v;
	/* four cells at a time under SRC_OVER (or into a8), one by one under the other operators */
	int32_t quads = p->op == RASTER_BLEND_SRC_OVER || p->a8 ? g->xend : c;

	paint_rows(p, g, y, &dst, &m);
	for (; m && c < end && c + 4 <= quads; c += 4) {
		blend_v4 a = dense_step4(g, c, &v4);

		for (int k = 0; k < 4; k++)
			m[c + k] = (uint8_t)a[k];
	}
	for (; !m && c < end && c + 4 <= quads; c += 4)
		blend_cover4(dst + c, dense_step4(g, c, &v4), s);
	for (v = (uint32_t)v4[0]; c < end; c++) {
		uint32_t a = dense_step(g, c, &v);

		if (a && m)
			m[c] = (uint8_t)a;
		else if (a)
			blend_op_pixel(dst + c, p->color, a, p->op);
	}
	for (; c <= hi + 1; c++)	/* right of the clip: only zeroed */
		g->diff[c] = 0;
	g->lo = INT32_MAX;
	g->hi = INT32_MIN;
}

/* Builds the rings' edges relative to the grid, horizontal ones too; returns how many. */
static uint32_t build_edges(const struct rings *rg, struct cedge *e, int32_t x0, int32_t row1)
{
	const struct fix_point *v = rg->pts;
	int32_t fine = CELL_SHIFT - rg->shift, ox = x0 << rg->shift;
	uint32_t n = 0;

	for (uint32_t c = 0; c < rg->ncontours; v += rg->counts[c], c++) {
		uint32_t first = n + 1, cnt = rg->counts[c];

		for (uint32_t i = 0; i < cnt; i++) {
			struct fix_point a = v[i], b = v[i + 1 < cnt ? i + 1 : 0];
			int32_t dir = a.y < b.y ? 1 : -1;

			if (dir < 0) {
				struct fix_point t = a;

				a = b, b = t;
			}
			/* a horizontal edge on the bottom of the last row lies below it */
			int32_t row = a.y >> rg->shift < row1 ? a.y >> rg->shift : row1 - 1;

			e[n] = (struct cedge){ .row = row, .x0 = (a.x - ox) << fine, .y0 = a.y << fine,
					       .x1 = (b.x - ox) << fine, .y1 = b.y << fine, .dir = dir,
					       .id = n + 1, .piece_row = -1, .dy = (b.y - a.y) << fine };
			edge_start(&e[n], e[n].y0, (int64_t)abs(b.x - a.x) << fine);
			n++;
		}
		e[first - 1].wrap = n;
		e[n - 1].wrap = first;
	}
	return n;
}

/*
 * Builds the parts' edges relative to the grid, each between its ends'
 * xs as the walk of its whole edge rounds them; and the area the parts
 * bound and their length, as ring_measure measures a ring.
 */
static void part_edges(const struct parts *pt, struct cedge *e, int32_t left, double *area,
		       double *length)
{
	int32_t fine = CELL_SHIFT - pt->shift, ox = left << pt->shift;
	double area2 = 0, len = 0;

	for (uint32_t i = 0; i < pt->n; i++) {
		const struct edge_part *a = &pt->e[i];
		int32_t top = a->top.y << fine, dy = (a->bottom.y - a->top.y) << fine;
		int32_t y0 = a->y0 << fine, y1 = a->y1 << fine, tx = (a->top.x - ox) << fine;
		int64_t adx = (int64_t)abs(a->bottom.x - a->top.x) << fine;
		int32_t sx = a->bottom.x < a->top.x ? -1 : 1;
		int32_t x0 = tx + sx * (int32_t)edge_run(adx, dy, y0 - top);
		int32_t x1 = tx + sx * (int32_t)edge_run(adx, dy, y1 - top);

		e[i] = (struct cedge){ .row = y0 >> CELL_SHIFT, .x0 = x0, .y0 = y0, .x1 = x1,
				       .y1 = y1, .dir = a->dir, .id = i + 1, .piece_row = -1,
				       .dy = dy };
		edge_start(&e[i], top, adx);
		area2 += (double)a->dir * ((double)x0 + x1) * (y1 - y0);
		len += fabs((double)x1 - x0) + (y1 - y0);
	}
	*area = ldexp(fabs(area2) / 2, -2 * CELL_SHIFT);
	*length = ldexp(len, -CELL_SHIFT);
}

/*
 * Starts loading the pixels of row y a few rows ahead of the sweep, when
 * the box is narrow: small shapes are bound by the latency of those loads.
 */
static void prefetch_row(const struct row *g, const struct paint *p, int32_t y)
{
	if (y >= p->s->height || g->pitch > 512 || p->a8)
		return;

	const uint32_t *px = paint_row(p, y) + g->x0;

	for (int32_t x = 0; x < g->pitch; x += 16)
		__builtin_prefetch(px + x, 1);
}

/* Steps the active edges past row y, dropping those that end in it. */
static uint32_t rows_pass(struct row *g, const struct paint *p, struct cedge *e,
			  uint32_t *act, uint32_t n, int32_t y)
{
	int32_t top = y << CELL_SHIFT;
	uint32_t keep = 0;

	g->npieces = g->vertices = 0;
	for (uint32_t i = 0; i < n; i++)
		edge_row(g, &e[act[i]], top);
	if (g->vertices && !g->simple)
		tag_vertices(g, e, act, n, top);
	prefetch_row(g, p, y + PREFETCH_ROWS);
	if (g->diff)
		sweep_dense(g, p, y);
	else
		sweep_row(g, p, y);
	for (uint32_t i = 0; i < n; i++)
		if (e[act[i]].y1 > top + CELL_ONE)
			act[keep++] = act[i];
	return keep;
}

static int sign(int64_t v)
{
	return (v > 0) - (v < 0);
}

/* Notes the sign s of a step in one axis, counting changes; zeros are ignored. */
static void count_turn(int s, int *first, int *last, uint32_t *changes)
{
	if (!s)
		return;
	if (!*first)
		*first = s;
	else if (s != *last)
		(*changes)++;
	*last = s;
}

/*
 * Whether the rings are one convex polygon: every turn the same way (or
 * straight on) and each axis changing direction at most twice around it,
 * which rules out a ring turning round twice, as a pentagram does.
 */
static bool rings_convex(const struct rings *rg)
{
	const struct fix_point *v = rg->pts;
	uint32_t n = rg->npts, xs = 0, ys = 0;
	int turn = 0, fx = 0, lx = 0, fy = 0, ly = 0;

	if (rg->ncontours != 1)
		return false;
	for (uint32_t i = 0; i < n; i++) {
		uint32_t j = i + 1 < n ? i + 1 : i + 1 - n, k = i + 2 < n ? i + 2 : i + 2 - n;
		int64_t ux = v[j].x - v[i].x, uy = v[j].y - v[i].y;
		int64_t wx = v[k].x - v[j].x, wy = v[k].y - v[j].y;
		int s = sign(ux * wy - uy * wx);

		if (s ? turn && s != turn : ux * wx + uy * wy <= 0)
			return false;
		turn = s ? s : turn;
		count_turn(sign(ux), &fx, &lx, &xs);
		count_turn(sign(uy), &fy, &ly, &ys);
	}
	return xs + (fx != lx) <= 2 && ys + (fy != ly) <= 2;
}

/* Twice the signed area of the triangle a b c: its sign is the turn a -> b -> c. */
static int64_t orient(struct fix_point a, struct fix_point b, struct fix_point c)
{
	return (int64_t)(b.x - a.x) * (c.y - a.y) - (int64_t)(b.y - a.y) * (c.x - a.x);
}

/* Whether segments a b and c d share a point; also true for some that only come close. */
static bool segments_meet(struct fix_point a, struct fix_point b, struct fix_point c,
			  struct fix_point d)
{
	if ((a.x < c.x && a.x < d.x && b.x < c.x && b.x < d.x) ||
	    (a.x > c.x && a.x > d.x && b.x > c.x && b.x > d.x) ||
	    (a.y < c.y && a.y < d.y && b.y < c.y && b.y < d.y) ||
	    (a.y > c.y && a.y > d.y && b.y > c.y && b.y > d.y))
		return false;

	int s1 = sign(orient(c, d, a)), s2 = sign(orient(c, d, b));
	int s3 = sign(orient(a, b, c)), s4 = sign(orient(a, b, d));

	return s1 * s2 <= 0 && s3 * s4 <= 0;	/* touching or collinear counts */
}

/*
 * A ring of n points is tested for being simple only while n is at most
 * SIMPLE_MAX_POINTS and n^2 at most SIMPLE_COST times the length of its
 * edges in px, so that the test costs less than the cells it can save
 * work on.
 */
#define SIMPLE_MAX_POINTS 128
#define SIMPLE_COST 16

/*
 * Whether the ring, of edges length px long, is a simple polygon: no two
 * edges meet except neighbours at their common vertex, and those do not
 * fold back onto each other. Then the winding number is 0 or +-1
 * everywhere. Exact on the fixed-point ring, O(n^2); false, untested, for
 * rings with too many points for their length.
 */
static bool ring_simple(const struct rings *rg, double length)
{
	const struct fix_point *v = rg->pts;
	uint32_t n = rg->npts;

	if (n > SIMPLE_MAX_POINTS || (double)n * n > SIMPLE_COST * length)
		return false;
	for (uint32_t i = 0; i < n; i++) {
		struct fix_point a = v[i], b = v[(i + 1) % n], c = v[(i + 2) % n];

		if (!orient(a, b, c) && (int64_t)(b.x - a.x) * (c.x - b.x) +
					   (int64_t)(b.y - a.y) * (c.y - b.y) < 0)
			return false;
		for (uint32_t j = i + 2; j < n; j++)
			if ((j + 1) % n != i && segments_meet(a, b, v[j], v[(j + 1) % n]))
				return false;
	}
	return true;
}

/*
 * The area of one ring, in px^2, and the length |dx| + |dy| of its edges
 * in px, about the number of cells they cross.
 */
static void ring_measure(const struct rings *rg, double *area, double *length)
{
	const struct fix_point *v = rg->pts;
	uint32_t n = rg->npts;
	double area2 = 0, len = 0;

	for (uint32_t i = 0; i < n; i++) {
		struct fix_point a = v[i], b = v[i + 1 < n ? i + 1 : 0];

		area2 += (double)a.x * b.y - (double)a.y * b.x;
		len += fabs((double)b.x - a.x) + fabs((double)b.y - a.y);
	}
	*area = ldexp(fabs(area2) / 2, -2 * rg->shift);
	*length = ldexp(len, -rg->shift);
}

int fill_exact_reserve(struct raster_ctx *ctx, uint32_t npts, int32_t pitch, int32_t nrows)
{
	size_t order = 2 * (size_t)npts + (size_t)nrows + 1;
	size_t words = ((size_t)pitch + 63) / 64;

	if (raster_buf_reserve_zeroed(&ctx->cells, (size_t)pitch * sizeof(struct cell)) ||
	    raster_buf_reserve_zeroed(&ctx->bits, words * sizeof(uint64_t)) ||
	    raster_buf_reserve(&ctx->edges,
			       npts * (sizeof(struct cedge) + sizeof(struct row_piece))) ||
	    raster_buf_reserve(&ctx->order, (order + (size_t)pitch + DENSE_PAD) *
			       sizeof(uint32_t)))
		return raster_mem_error(&ctx->mem);
	return 0;
}

/* The grid of cells over min .. max (with shift fraction bits), clipped by box. */
static struct row grid_of(struct raster_rect box, struct fix_point min, struct fix_point max,
			  int32_t shift)
{
	struct row g = { .x0 = min.x >> shift, .lo = INT32_MAX, .hi = INT32_MIN };

	g.xend = box.x1 - g.x0;
	g.pitch = (max.x >> shift) - g.x0 + 1;
	g.words = (g.pitch + 63) / 64;
	return g;
}

/*
 * Sweeps rows row0 .. row1 - 1 of the n edges in ctx->edges, which
 * reserve has made room for; dense: through the dense row.
 */
static void sweep_edges(struct raster_ctx *ctx, struct row *g, uint32_t n, int32_t row0,
			int32_t row1, bool dense, const struct paint *p)
{
	struct cedge *e = ctx->edges.data;
	uint32_t *order = ctx->order.data, *act = order + n, *starts = act + n;
	uint32_t na = 0;

	g->cells = ctx->cells.data;
	g->bits = ctx->bits.data;
	g->pieces = (struct row_piece *)(e + n);
	g->e = e;
	if (dense) {
		g->diff = starts + (row1 - row0) + 1;
		memset(g->diff, 0, (size_t)(g->pitch + DENSE_PAD) * sizeof(uint32_t));
	}
	scan_order(order, starts, e, sizeof(*e), n, row0, row1 - row0);
	for (int32_t y = row0; y < row0 + PREFETCH_ROWS; y++)
		prefetch_row(g, p, y);
	for (int32_t y = row0; y < row1; y++) {
		for (uint32_t k = starts[y - row0]; k < starts[y - row0 + 1]; k++)
			act[na++] = order[k];
		if (na)
			na = rows_pass(g, p, e, act, na, y);
	}
}

int fill_exact(struct raster_ctx *ctx, const struct rings *rg, const struct paint *p)
{
	int32_t row0 = rg->min.y >> rg->shift;
	int32_t row1 = (rg->max.y + (1 << rg->shift) - 1) >> rg->shift;
	struct row g = grid_of(rg->box, rg->min, rg->max, rg->shift);
	int err = fill_exact_reserve(ctx, rg->npts, g.pitch, row1 - row0);

	if (err)
		return err;
	double area = 0, length = 0;

	if (rg->ncontours == 1)
		ring_measure(rg, &area, &length);
	g.simple = rings_convex(rg) || (rg->ncontours == 1 && ring_simple(rg, length));

	uint32_t n = build_edges(rg, ctx->edges.data, g.x0, row1);

	sweep_edges(ctx, &g, n, row0, row1,
		    g.simple && g.pitch <= DENSE_PITCH && area <= DENSE_AREA * length, p);
	return 0;
}

/* Winding numbers 0 and 1 only: no cell needs the exact overlap. */
int fill_exact_parts(struct raster_ctx *ctx, const struct parts *pt, const struct paint *p)
{
	int32_t row0 = pt->min.y >> pt->shift;
	int32_t row1 = (pt->max.y + (1 << pt->shift) - 1) >> pt->shift;
	struct row g = grid_of(pt->box, pt->min, pt->max, pt->shift);
	int err = fill_exact_reserve(ctx, pt->n, g.pitch, row1 - row0);
	double area, length;

	if (err)
		return err;
	part_edges(pt, ctx->edges.data, g.x0, &area, &length);
	g.simple = true;
	sweep_edges(ctx, &g, pt->n, row0, row1, g.pitch <= DENSE_PITCH && area <= DENSE_AREA * length,
		    p);
	return 0;
}
