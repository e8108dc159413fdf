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
 * Summed cover and area give the integral of the winding number over the
 * pixel, which is its coverage while the winding number takes at most two
 * adjacent values there. Between two points of a pixel the winding number
 * changes by the signed count of the edges that the segment joining them
 * crosses, and only edges reaching the pixel's cell can cross it: if every
 * segment inside the pixel crosses them with a net count of -1, 0 or +1,
 * the pixel holds two adjacent values at most, whatever lies left of it.
 * Two kinds of runs of consecutive edges of one contour do so:
 *   an arc: convex, its directions within an angle below 180 degrees; its
 *     distance to any line is monotone or has one extremum, so it crosses
 *     the line at most twice, the second time the other way;
 *   a graph x(y): every edge running one way in y, none horizontal; along
 *     a line that is not horizontal its crossings come in the order of
 *     their y, where its offset from the line changes sign, so they
 *     alternate in orientation, and a horizontal line it crosses once.
 * Each cell remembers the edges that reached it as such a run lo .. hi of
 * one contour (its wrap-around included), which of the two it still is,
 * and the sign of its turns. An edge joins the run at either end when the
 * run stays one or the other; it may join a few edges past an end, those
 * between checked the same way (the active edges come in order of their
 * tops, not of the contour; the edges between arrive later or never, and
 * the arguments hold for any of a run's edges). Any other edge makes the
 * cell complex, and it is computed exactly from the row's pieces instead
 * (fill_overlap.c). Horizontal edges reach cells too, for this purpose
 * only. An arc's total turning is kept below 180 degrees step by step:
 * each turn is below 180 degrees (a fold back ends the arc), so the
 * turning after one more is below 360, and below 180 exactly while the
 * cross product of the run's first and last directions has the turns'
 * sign. The directions are the edges' own, exact on the snapped vertices;
 * the rounding of crossings moves the edges inside a cell as it does in
 * any simple cell. Along a flattened curve most cells are reached by a
 * few consecutive edges of one contour, an arc or a graph or both (a
 * graph through an inflection, an arc round a top or bottom), and stay
 * simple. A vertex inside the row (the winding number left of the pixel
 * changing within it) needs nothing more: an edge that does not reach the
 * cell crosses no segment inside the pixel.
 *
 * A convex ring (every triangle, every stroked segment, also once the
 * folds that clamping into a band of rows lays along the band's sides
 * are straightened) is not swept into cells at all: fill_exact_convex.c
 * gives each pixel its area in closed form.
 *
 * A single simple ring (a star outline) has winding numbers 0 and 1
 * only, so none of this is needed:
 * its cells are kept instead in a band of rows, dense arrays of cover and
 * of area with one bit per quad (four cells) touched. Each edge walks all
 * its rows in the band at once (the same walk, in the same order, as row
 * by row), then each row's touched quads are swept in x order
 * (fill_band.c): the running sums of a quad's covers by shifted adds, its
 * four coverages from registers to a four-pixel blend (eight, a pair of
 * quads, in AVX2), and the pixels between touched quads, of one
 * coverage, as a span. The band is swept long after
 * its cells were stored, so a quad's load does not wait on the stores of
 * its four cells (a load of what was just stored in pieces stalls on
 * store forwarding).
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
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "blend.h"
#include "fill.h"
#include "fill_band.h"
#include "fill_exact_convex.h"
#include "fill_run.h"
#include "turns.h"

/*
 * About the most cells a band holds: its covers and areas (256 KB, 512 KB
 * wide) stay in L2, where the walk's scattered adds find them as fast as
 * in smaller bands, while each band more costs every active edge a start.
 */
#define BAND_CELLS 32768
#define BAND_WIDE_ROWS 32
#define BAND_WIDE_CELLS 65536

struct cell {
	uint32_t cover, area;
	uint32_t lo;		/* id of the run's first edge in its contour, | TAG_COMPLEX; 0: none */
	uint32_t hi;		/* id of its last edge, | the turn */
};

/*
 * An edge, or a part of one, top to bottom, x relative to the grid's left,
 * and its walk down: x at each row boundary is the whole edge's, rounded.
 */
struct cedge {
	int32_t row;		/* first pixel row; the sort key */
	int32_t x0, y0, x1, y1, dir;
	struct run_edge run;	/* id: index + 1 */
	int32_t x;		/* x where the current row's piece starts */
	int32_t xs;		/* not simple: x where the row just walked had its piece start */
	int32_t dy;		/* the whole edge's height: y1 - y0 unless a part */
	int64_t q, rem, lift, mod;	/* |x - x0| at the next row boundary, and its step */
};

/* Edges as their runs see them (fill_run.h). */
static inline struct run_edges cedge_runs(const struct cedge *e)
{
	return (struct run_edges){ (const char *)&e->run, sizeof *e };
}

/* The cells of one row over the bounding box, and the row's edge pieces. */
struct row {
	struct cell *cells;
	uint64_t *bits;
	int32_t pitch, words;
	int32_t x0;		/* pixel of cell 0 */
	int32_t xend;		/* cells from here on lie right of the clip */
	struct row_piece *pieces;	/* the row's, made when a cell first needs them */
	uint32_t npieces;
	const struct cedge *e;	/* all edges, by id - 1 */
	const uint32_t *act;	/* the row's active edges, nact of them */
	uint32_t nact;
	bool simple;		/* one simple ring: no cell needs tagging */
	uint32_t *cover, *area;	/* simple: the band's row the pieces go to, in place of cells */
	uint64_t *quads;	/* simple: its bits of quads touched */
};

/* Marks quads c0 / 4 .. c1 / 4 of a band's row touched (c0 <= c1). */
static inline void mark_quads(uint64_t *quads, int32_t c0, int32_t c1)
{
	int32_t q0 = c0 >> 2, q1 = c1 >> 2;

	if (q0 >> 6 == q1 >> 6) {	/* bits q0 .. q1 of the word: 2 << 63 wraps to 0 */
		quads[q0 >> 6] |= (2ull << (q1 & 63)) - (1ull << (q0 & 63));
		return;
	}
	for (int32_t q = q0; q <= q1; q++)
		quads[q >> 6] |= 1ull << (q & 63);
}

/*
 * The walk of an edge through its cells is inlined where it is used, for a
 * simple ring (into a band's row, simple a constant true) or for any other
 * (into the tagged cells), so that each copy is free of the other's tests.
 */
#define WALK static inline __attribute__((always_inline))

WALK void cell_add(struct row *g, int32_t c, int32_t cover, int32_t area, const struct cedge *e,
		   bool simple)
{
	struct cell *ce;

	if (simple) {	/* a held fill's grid has no cells */
		g->cover[c] += (uint32_t)cover;
		g->area[c] += (uint32_t)area;
		return;
	}
	ce = &g->cells[c];
	ce->cover += (uint32_t)cover;
	ce->area += (uint32_t)area;
	g->bits[c >> 6] |= 1ull << (c & 63);
	if (!ce->lo)
		ce->lo = ce->hi = e->run.id;
	else if (!(ce->lo & TAG_COMPLEX) && !run_join(cedge_runs(g->e), &ce->lo, &ce->hi, &e->run))
		ce->lo |= TAG_COMPLEX;
}

/*
 * The whole cells c0 .. c1 - 1 that a piece h high and dx wide crosses,
 * whose height up to c0 is y (and rem / dx); returns the height up to c1.
 */
WALK int32_t add_middle(struct row *g, const struct cedge *e, int32_t c0, int32_t c1, int32_t y,
			int32_t rem, int32_t h, int32_t dx, bool simple)
{
	int32_t lift = (h << CELL_SHIFT) / dx, mod = (h << CELL_SHIFT) % dx;
	int32_t dir = e->dir, prev = y;

	for (int32_t c = c0; c < c1; c++) {
		int32_t carry;

		rem += mod;
		carry = rem >= dx;	/* unpredictable: kept free of branches */
		rem -= dx & -carry;
		y += lift + carry;
		cell_add(g, c, dir * (y - prev), dir * (y - prev) * CELL_ONE, e, simple);
		prev = y;
	}
	return y;
}

/*
 * The piece of edge e inside the row, from x = xa to x = xb, h > 0 high,
 * split at cell boundaries. A piece spans height in proportion to its
 * width, rounded to nearest at each boundary, and always h in total.
 */
WALK void add_piece(struct row *g, const struct cedge *e, int32_t xa, int32_t xb, int32_t h,
		    bool simple)
{
	int32_t xl = xa < xb ? xa : xb, xr = xa < xb ? xb : xa;
	int32_t c0 = xl >> CELL_SHIFT, c1 = (xr - 1) >> CELL_SHIFT;
	int32_t dir = e->dir, dh = dir * h;

	if (simple)
		mark_quads(g->quads, c0, c1 > c0 ? c1 : c0);
	if (c1 <= c0) {	/* c1 < c0 on a cell side */
		cell_add(g, c0, dh, dh * (xl + xr - 2 * (c0 << CELL_SHIFT)), e, simple);
		return;
	}

	int32_t dx = xr - xl;
	int32_t num = h * (((c0 + 1) << CELL_SHIFT) - xl) + dx / 2;
	int32_t y = num / dx;

	cell_add(g, c0, dir * y, dir * y * ((xl & (CELL_ONE - 1)) + CELL_ONE), e, simple);
	if (c1 > c0 + 1)	/* the second division only for a piece crossing 3+ cells */
		y = add_middle(g, e, c0 + 1, c1, y, num % dx, h, dx, simple);
	cell_add(g, c1, dir * (h - y), dir * (h - y) * (xr - (c1 << CELL_SHIFT)), e, simple);
}

/* |x - x at the top| of an edge adx wide and dy > 0 high, at height h below its top, rounded. */
static int64_t edge_run(int64_t adx, int32_t dy, int64_t h)
{
	return (adx * h + dy / 2) / dy;
}

/*
 * Prepares the walk of e, which lies on an edge adx wide whose top is at
 * y = top: |x - x0| at the first row boundary below y0, rounded. An edge
 * within one row (most of a flattened curve's) has no boundary to cross:
 * its one piece ends at x1, and its walk stays unset (zero).
 */
static void edge_start(struct cedge *e, int32_t top, int64_t adx)
{
	int32_t dy = e->dy;
	int64_t num = adx * ((e->y0 | (CELL_ONE - 1)) + 1 - top) + dy / 2;

	e->x = e->x0;
	e->q = e->rem = e->lift = e->mod = 0;
	if (!dy || e->y0 >> CELL_SHIFT == (e->y1 - 1) >> CELL_SHIFT)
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
		cell_add(g, c, 0, 0, e, false);
}

/* Steps the walk of e, dy high, to the next row boundary. */
WALK void edge_step(struct cedge *e, int32_t dy)
{
	int64_t rem = e->rem + e->mod, carry = rem >= dy;	/* free of branches */

	e->rem = rem - (dy & -carry);
	e->q += e->lift + carry;
}

/* Adds e's piece inside the row starting at top and steps e to the next row. */
WALK void edge_row(struct row *g, struct cedge *e, int32_t top, bool simple)
{
	if (e->y0 == e->y1) {
		if (!simple)
			edge_flat(g, e);
		return;
	}

	int32_t ys = e->y0 > top ? e->y0 : top;
	int32_t ye = e->y1 < top + CELL_ONE ? e->y1 : top + CELL_ONE;
	int32_t dy = e->dy;
	int32_t xb = ye == e->y1 ? e->x1 : e->x0 + (int32_t)(e->x1 > e->x0 ? e->q : -e->q);

	add_piece(g, e, e->x, xb, ye - ys, simple);
	if (!simple)	/* the exact overlap's pieces, should a cell need them (row_pieces) */
		e->xs = e->x;
	e->x = xb;
	edge_step(e, dy);
}

/*
 * The end of walk_steep's or walk_shallow's rows: the edge's walk (x, the
 * next end xb, the remainder rem) and the row pointers (cover, area as its
 * offset from cover, quads) stored back.
 */
static inline __attribute__((always_inline)) void
walk_done(struct row *at, struct cedge *e, int32_t sx, int32_t x, int32_t xb, int32_t rem,
	  uint32_t *cover, ptrdiff_t area, uint64_t *quads)
{
	e->q = sx * (xb - e->x0);
	e->rem = rem;
	e->x = x;
	at->cover = cover;
	at->area = cover + area;
	at->quads = quads;
}

/*
 * The rows of a simple ring's edge e (not horizontal) that it crosses from
 * top to bottom, bottom not its end, are walked by walk_steep or
 * walk_shallow: each piece is a whole row high and ends where the walk
 * has got to, so that the cells' arithmetic is that of a constant height.
 * Each row prefetches the pixel of its first cell in the pixels at px
 * (cell 0 of the first row, b->pitch from row to row; NULL: none), which
 * the band's sweep blends long after: its loads then find them cached.
 * steep_rows: the n whole rows from at of a steep edge, one whose walk
 * steps x by at most a cell a row (lift < CELL_ONE), so that each piece
 * lies in one cell or two: add_piece's arithmetic on the same pieces,
 * with its state in 32 bits (every value below 2^25) and without the
 * cases of pieces three cells wide.
 */
WALK void steep_rows(struct row *at, struct cedge *e, const struct band_rows *b, int32_t n,
		     const uint32_t *px, const int32_t sx, const int32_t dir)
{
	const ptrdiff_t area = at->area - at->cover, stride = b->stride, words = b->words;
	const ptrdiff_t pitch = b->pitch;
	uint32_t *cover = at->cover, *end = cover + n * stride;
	uint64_t *quads = at->quads;
	int32_t rem = (int32_t)(e->rem - e->dy), mod = (int32_t)e->mod, dy = e->dy;
	int32_t step = sx * (int32_t)e->lift, x = e->x, xb = e->x0 + sx * (int32_t)e->q;

	for (ptrdiff_t at_px = 0; cover != end; cover += stride, quads += words, at_px += pitch) {
		int32_t xl = sx > 0 ? x : xb, xr = sx > 0 ? xb : x;
		int32_t c0 = xl >> CELL_SHIFT, f0 = xl & (CELL_ONE - 1), r = xr - xl + f0;
		uint32_t *c = cover + c0;

		if (px)
			__builtin_prefetch(px + at_px + c0, 1);
		quads[c0 >> 8] |= 1ull << ((c0 >> 2) & 63);
		if (r <= CELL_ONE) {
			c[0] += (uint32_t)(dir * CELL_ONE);
			c[area] += (uint32_t)(dir * CELL_ONE * (f0 + r));
		} else {
			int32_t dx = xr - xl, c1 = c0 + 1;
			int32_t h0 = dir * ((((CELL_ONE - f0) << CELL_SHIFT) + dx / 2) / dx);
			int32_t h1 = dir * CELL_ONE - h0;

			c[0] += (uint32_t)h0;
			c[area] += (uint32_t)(h0 * (f0 + CELL_ONE));
			c[1] += (uint32_t)h1;
			c[1 + area] += (uint32_t)(h1 * (r - CELL_ONE));
			quads[c1 >> 8] |= 1ull << ((c1 >> 2) & 63);
		}
		int32_t carry = (rem += mod) >= 0;	/* free of branches */

		x = xb;
		rem -= dy & -carry;
		xb += step + (sx & -carry);
	}
	walk_done(at, e, sx, x, xb, rem + dy, cover, area, quads);
}

/*
 * steep_rows with its directions in x (sx) and y (e->dir) constants, so
 * that each row takes its piece's ends in order without comparing them
 * and its heights without multiplying by dir.
 */
static void walk_steep(struct row *at, struct cedge *e, const struct band_rows *b, int32_t sx,
		       int32_t n, const uint32_t *px)
{
	if (sx > 0 && e->dir > 0)
		steep_rows(at, e, b, n, px, 1, 1);
	else if (sx > 0)
		steep_rows(at, e, b, n, px, 1, -1);
	else if (e->dir > 0)
		steep_rows(at, e, b, n, px, -1, 1);
	else
		steep_rows(at, e, b, n, px, -1, -1);
}

/*
 * shallow_rows: the n whole rows from at of a shallow edge, one whose
 * walk steps x by a cell or more a row (lift >= CELL_ONE): add_piece's
 * arithmetic on the same pieces, with its state in 32 bits (every value
 * below 2^25). A piece is lift or lift + 1 wide, so its middle cells'
 * height step (add_middle's) takes two values, divided out once, and it
 * crosses the same number of them in every row or one more: the loop over
 * them has the edge's count, and the one more is added, or 0 where there
 * is none, without a branch that the row decides.
 */
WALK void shallow_rows(struct row *at, struct cedge *e, const struct band_rows *b, int32_t n,
		       const uint32_t *px, const int32_t sx, const int32_t dir)
{
	const ptrdiff_t area = at->area - at->cover, stride = b->stride, words = b->words;
	const ptrdiff_t pitch = b->pitch;
	const int32_t full = CELL_ONE << CELL_SHIFT, lift = (int32_t)e->lift;
	const int32_t steps[2] = { full / lift, full / (lift + 1) };
	const int32_t mods[2] = { full % lift, full % (lift + 1) };
	uint32_t *cover = at->cover, *end = cover + n * stride;
	uint64_t *quads = at->quads;
	int32_t rem = (int32_t)(e->rem - e->dy), mod = (int32_t)e->mod, dy = e->dy;
	int32_t x = e->x, xb = e->x0 + sx * (int32_t)e->q;
	/* the middle cells a piece crosses: fixed of them, or one more */
	const int32_t fixed = ((lift - 1) >> CELL_SHIFT) > 1 ? ((lift - 1) >> CELL_SHIFT) - 1 : 0;

	for (ptrdiff_t at_px = 0; cover != end; cover += stride, quads += words, at_px += pitch) {
		int32_t xl = sx > 0 ? x : xb, xr = sx > 0 ? xb : x, dx = xr - xl, k = dx != lift;
		int32_t c0 = xl >> CELL_SHIFT, c1 = (xr - 1) >> CELL_SHIFT;
		int32_t num = ((((c0 + 1) << CELL_SHIFT) - xl) << CELL_SHIFT) + dx / 2;
		int32_t y = num / dx, r = num % dx;

		if (px)
			__builtin_prefetch(px + at_px + c0, 1);

		mark_quads(quads, c0, c1);	/* c1 >= c0: dx >= CELL_ONE */
		if (c1 == c0) {
			cover[c0] += (uint32_t)(dir * CELL_ONE);
			cover[c0 + area] +=
				(uint32_t)(dir * CELL_ONE * (xl + xr - 2 * (c0 << CELL_SHIFT)));
		} else {
			cover[c0] += (uint32_t)(dir * y);
			cover[c0 + area] +=
				(uint32_t)(dir * y * ((xl & (CELL_ONE - 1)) + CELL_ONE));
			int32_t c = c0 + 1;

			for (int32_t j = 0; j < fixed; j++, c++) {
				int32_t carry, d;

				r += mods[k];
				carry = r >= dx;	/* unpredictable: kept free of branches */
				r -= dx & -carry;
				d = dir * (steps[k] + carry);
				y += steps[k] + carry;
				cover[c] += (uint32_t)d;
				cover[c + area] += (uint32_t)(d * CELL_ONE);
			}
			/* the one more a piece may cross, its height masked to 0 where it does not */
			{
				int32_t on = -(c < c1), carry = r + mods[k] >= dx;
				int32_t h = (steps[k] + carry) & on, d = dir * h;

				y += h;
				cover[c] += (uint32_t)d;
				cover[c + area] += (uint32_t)(d * CELL_ONE);
			}
			cover[c1] += (uint32_t)(dir * (CELL_ONE - y));
			cover[c1 + area] +=
				(uint32_t)(dir * (CELL_ONE - y) * (xr - (c1 << CELL_SHIFT)));
		}
		int32_t carry = (rem += mod) >= 0;	/* free of branches */

		x = xb;
		rem -= dy & -carry;
		xb += sx * lift + (sx & -carry);
	}
	walk_done(at, e, sx, x, xb, rem + dy, cover, area, quads);
}

/* shallow_rows with sx and e->dir constants, as walk_steep. */
static void walk_shallow(struct row *at, struct cedge *e, const struct band_rows *b, int32_t sx,
			 int32_t n, const uint32_t *px)
{
	if (sx > 0 && e->dir > 0)
		shallow_rows(at, e, b, n, px, 1, 1);
	else if (sx > 0)
		shallow_rows(at, e, b, n, px, 1, -1);
	else if (e->dir > 0)
		shallow_rows(at, e, b, n, px, -1, 1);
	else
		shallow_rows(at, e, b, n, px, -1, -1);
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

/*
 * The pieces of the row starting at top of its active edges (but the
 * horizontal ones), from where each edge's walk started and ended in the
 * row: made only for a row with a cell that needs the exact overlap, as
 * few are.
 */
static void row_pieces(struct row *g, int32_t top)
{
	g->npieces = 0;
	for (uint32_t i = 0; i < g->nact; i++) {
		const struct cedge *e = &g->e[g->act[i]];
		int32_t ys = e->y0 > top ? e->y0 : top;
		int32_t ye = e->y1 < top + CELL_ONE ? e->y1 : top + CELL_ONE;

		if (e->y0 != e->y1)
			g->pieces[g->npieces++] =
				(struct row_piece){ e->xs, ys - top, e->x, ye - top, e->dir };
	}
}

static void sweep_row(struct row *g, const struct paint *p, int32_t y)
{
	uint32_t *dst, acc = 0, cov;
	uint8_t *a8;
	int32_t next = 0;
	bool pieces = false;

	paint_rows(p, g, y, &dst, &a8);
	for (int32_t w = 0; w < g->words; w++) {
		for (uint64_t m = g->bits[w]; m; m &= m - 1) {
			int32_t c = w * 64 + __builtin_ctzll(m);
			struct cell ce = g->cells[c];

			if (c > next)
				cell_span(p, dst, a8, next, c - next, acc);
			g->cells[c] = (struct cell){ 0, 0, 0, 0 };
			acc += ce.cover;
			cov = cell_coverage((acc << (CELL_SHIFT + 1)) - ce.area, p->evenodd);
			if (ce.lo & TAG_COMPLEX) {
				if (!pieces)
					row_pieces(g, y << CELL_SHIFT);
				pieces = true;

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

			/* field by field: zeroing the whole edge first costs more than the rest */
			struct cedge *d = &e[n];

			d->row = row;
			d->x0 = (a.x - ox) << fine, d->y0 = a.y << fine;
			d->x1 = (b.x - ox) << fine, d->y1 = b.y << fine;
			d->dir = dir, d->run.id = n + 1, d->run.wrap = 0, d->run.ring = first;
			d->dy = (b.y - a.y) << fine;
			d->run.vx = dir * (d->x1 - d->x0), d->run.vy = dir * d->dy;
			edge_start(d, d->y0, (int64_t)abs(b.x - a.x) << fine);
			n++;
		}
		e[first - 1].run.wrap = n;
		e[n - 1].run.wrap = first;
		for (uint32_t id = first; id <= n; id++)
			run_step_into(&e[run_prev(cedge_runs(e), id) - 1].run, &e[id - 1].run);
	}
	return n;
}

/*
 * Builds the parts' edges relative to the grid, each between its ends'
 * xs as the walk of its whole edge rounds them.
 */
static void part_edges(const struct parts *pt, struct cedge *e, int32_t left)
{
	int32_t fine = CELL_SHIFT - pt->shift, ox = left << pt->shift;

	for (uint32_t i = 0; i < pt->n; i++) {
		const struct edge_part *a = &pt->e[i];
		int32_t top = a->top.y << fine, dy = (a->bottom.y - a->top.y) << fine;
		int32_t y0 = a->y0 << fine, y1 = a->y1 << fine, tx = (a->top.x - ox) << fine;
		int64_t adx = (int64_t)abs(a->bottom.x - a->top.x) << fine;
		int32_t sx = a->bottom.x < a->top.x ? -1 : 1;
		int32_t x0 = tx + sx * (int32_t)edge_run(adx, dy, y0 - top);
		int32_t x1 = tx + sx * (int32_t)edge_run(adx, dy, y1 - top);

		e[i] = (struct cedge){ .row = y0 >> CELL_SHIFT, .x0 = x0, .y0 = y0, .x1 = x1,
				       .y1 = y1, .dir = a->dir, .run.id = i + 1,
				       .dy = dy };
		edge_start(&e[i], top, adx);
	}
}

/* Steps the active edges past row y, dropping those that end in it. */
static uint32_t rows_pass(struct row *g, const struct paint *p, struct cedge *e,
			  uint32_t *act, uint32_t n, int32_t y)
{
	int32_t top = y << CELL_SHIFT;
	uint32_t keep = 0;

	g->act = act;
	g->nact = n;
	for (uint32_t i = 0; i < n; i++)
		edge_row(g, &e[act[i]], top, false);
	band_prefetch_row(p, y + PREFETCH_ROWS, g->x0, g->pitch);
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

/*
 * Whether the rings are one convex polygon: every turn the same way (or
 * straight on) and each axis changing direction at most twice around it,
 * which rules out a ring turning round twice, as a pentagram does.
 */
static bool rings_convex(const struct rings *rg)
{
	const struct fix_point *v = rg->pts;
	uint32_t n = rg->npts;
	struct raster_turns xs = {0}, ys = {0};
	int turn = 0;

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
		raster_turns_step(&xs, sign(ux));
		raster_turns_step(&ys, sign(uy));
	}
	return raster_turns_closed(&xs) <= 2 && raster_turns_closed(&ys) <= 2;
}

/* Twice the signed area of the triangle a b c: its sign is the turn a -> b -> c. */
static int64_t orient(struct fix_point a, struct fix_point b, struct fix_point c)
{
	return (int64_t)(b.x - a.x) * (c.y - a.y) - (int64_t)(b.y - a.y) * (c.x - a.x);
}

/* The box of a segment: its ends' least and greatest coordinates. */
struct seg_box {
	int32_t x0, y0, x1, y1;
};

static struct seg_box box_of(struct fix_point a, struct fix_point b)
{
	return (struct seg_box){ a.x < b.x ? a.x : b.x, a.y < b.y ? a.y : b.y,
				 a.x < b.x ? b.x : a.x, a.y < b.y ? b.y : a.y };
}

/* Whether boxes p and q share a point: free of branches, tried for every pair of edges. */
static bool boxes_meet(const struct seg_box *p, const struct seg_box *q)
{
	return (p->x0 <= q->x1) & (q->x0 <= p->x1) & (p->y0 <= q->y1) & (q->y0 <= p->y1);
}

/*
 * Whether segments a b and c d, whose boxes meet, share a point; also true
 * for some that only come close.
 */
static bool segments_meet(struct fix_point a, struct fix_point b, struct fix_point c,
			  struct fix_point d)
{
	int s1 = sign(orient(c, d, a)), s2 = sign(orient(c, d, b));
	int s3 = sign(orient(a, b, c)), s4 = sign(orient(a, b, d));

	return s1 * s2 <= 0 && s3 * s4 <= 0;	/* touching or collinear counts */
}

/* The most points ring_star_shaped tries before those pairs. */
#define STAR_TRIES 4

/*
 * The points of a ring that are not inside a run along a horizontal side
 * of the box, copied to kept; their number. Clamping puts whatever of the
 * ring lies above or below the box on those sides, as runs of horizontal
 * edges, often folding back: a run bounds nothing inside the box and
 * moving it along the side to the straight edge from its first point to
 * its last never crosses the open box, so the winding numbers inside are
 * those of the ring without the points between.
 */
static uint32_t ring_kept(const struct rings *rg, struct fix_point *kept)
{
	const struct fix_point *v = rg->pts;
	int32_t top = rg->box.y0 * (1 << rg->shift), bottom = rg->box.y1 * (1 << rg->shift);
	uint32_t n = rg->npts, m = 0;

	for (uint32_t i = 0; i < n; i++) {
		int32_t y = v[i].y;

		if ((y != top && y != bottom) || v[i ? i - 1 : n - 1].y != y ||
		    v[i + 1 < n ? i + 1 : 0].y != y)
			kept[m++] = v[i];
	}
	return m;
}

/*
 * Whether the ring of rg, straightened along the box's horizontal sides
 * (ring_kept, into kept, *count points), is convex, and then rings of it
 * at out: clamping a convex polygon into a band of rows lays what lies
 * beyond the band along its sides, folding back where the ring starts
 * there, and inside the box the straightened ring has its pixels.
 */
static bool kept_convex(const struct rings *rg, struct fix_point *kept, uint32_t *count,
			struct rings *out)
{
	*count = ring_kept(rg, kept);
	*out = *rg;
	out->pts = kept;
	out->counts = count;
	out->npts = *count;
	out->min = out->max = kept[0];
	for (uint32_t i = 1; i < *count; i++) {
		out->min.x = kept[i].x < out->min.x ? kept[i].x : out->min.x;
		out->min.y = kept[i].y < out->min.y ? kept[i].y : out->min.y;
		out->max.x = kept[i].x > out->max.x ? kept[i].x : out->max.x;
		out->max.y = kept[i].y > out->max.y ? kept[i].y : out->max.y;
	}
	return *count >= 3 && rings_convex(out);
}

/*
 * Whether the ring of n >= 3 points at v winds once round the point c,
 * every edge turning the same way round c (the sign of the cross product
 * of the vectors from c to its ends, never 0), the way turn if not 0:
 * then the angles of its points round c grow through one turn and each
 * ray from c meets it once, so it is simple, star-shaped from c. Two
 * edges then meet only at the vertex of neighbours, and none folds back.
 * O(n).
 */
static bool star_from(const struct fix_point *v, uint32_t n, struct fix_point c, int turn)
{
	uint32_t crossings = 0;

	for (uint32_t i = 0; i < n; i++) {
		struct fix_point a = v[i], b = v[i + 1 < n ? i + 1 : 0];
		int s = sign(orient(c, a, b));

		if (!s || (turn && s != turn))
			return false;
		turn = s;
		/* the line through c, crossed twice a turn round it */
		crossings += (a.y <= c.y) != (b.y <= c.y);
	}
	return crossings == 2;
}

/*
 * How far past an edge's line (in units of the points) ring_star_shaped
 * moves a point off the edge's wrong side: beyond the point's rounding to
 * the grid.
 */
#define STAR_MARGIN 2.0

/*
 * Moves the point (*cx, *cy) to the side of each edge of the ring of n
 * points at v that the ring's area turns to (turn), STAR_MARGIN past the
 * edge's line, where it lies on the other side, edge by edge; then into
 * the ring's box lo .. hi, where any point it is star-shaped from lies.
 */
static void star_move(const struct fix_point *v, uint32_t n, int turn, struct fix_point lo,
		      struct fix_point hi, double *cx, double *cy)
{
	for (uint32_t i = 0; i < n; i++) {
		struct fix_point a = v[i], b = v[i + 1 < n ? i + 1 : 0];
		double dx = (double)b.x - a.x, dy = (double)b.y - a.y, len = hypot(dx, dy);
		/* len times the point's distance past the edge's line, on the ring's side */
		double past = turn * (dx * (*cy - a.y) - dy * (*cx - a.x));

		if (len > 0 && past < STAR_MARGIN * len) {
			double t = (STAR_MARGIN * len - past) / (len * len);

			*cx -= t * turn * dy;
			*cy += t * turn * dx;
		}
	}
	*cx = fmin(fmax(*cx, lo.x), hi.x);
	*cy = fmin(fmax(*cy, lo.y), hi.y);
}

/* fill.h; star_from the box's centre, then from points star_move finds. */
bool ring_star_shaped(const struct fix_point *v, uint32_t n, int tries)
{
	struct fix_point lo = v[0], hi = v[0];
	int64_t area = 0;
	double cx, cy;
	int turn;

	for (uint32_t i = 1; i < n; i++) {
		lo.x = v[i].x < lo.x ? v[i].x : lo.x;
		lo.y = v[i].y < lo.y ? v[i].y : lo.y;
		hi.x = v[i].x > hi.x ? v[i].x : hi.x;
		hi.y = v[i].y > hi.y ? v[i].y : hi.y;
	}
	cx = lo.x + (hi.x - lo.x) / 2;
	cy = lo.y + (hi.y - lo.y) / 2;
	if (star_from(v, n, (struct fix_point){ (int32_t)cx, (int32_t)cy }, 0))
		return true;
	for (uint32_t i = 1; tries > 1 && i + 1 < n; i++)
		area += orient(v[0], v[i], v[i + 1]);
	turn = sign(area);
	for (int k = 1; turn && k < tries; k++) {
		star_move(v, n, turn, lo, hi, &cx, &cy);
		if (star_from(v, n, (struct fix_point){ (int32_t)lrint(cx), (int32_t)lrint(cy) }, turn))
			return true;
	}
	return false;
}

/*
 * Whether the ring, of edges length px long, is a simple polygon once its
 * runs along the box's horizontal sides are straightened (ring_kept, into
 * room for its points at kept): no two edges meet except neighbours at
 * their common vertex, and those do not fold back onto each other. Then
 * the winding number is 0 or +-1 everywhere inside the box. Exact on the
 * fixed-point ring, O(n^2); false, untested, for rings with too many
 * points for their length.
 */
static bool ring_simple(const struct rings *rg, double length, struct fix_point *kept)
{
	const struct fix_point *v = kept;
	uint32_t n = ring_kept(rg, kept);
	struct seg_box box[SIMPLE_MAX_POINTS];	/* edge i's, from v[i] to the next point */
	bool pairs = n <= SIMPLE_MAX_POINTS && (double)n * n <= SIMPLE_COST * length;

	/* more tries at star-shaped only where the pairs would be tried after them */
	if (n >= 3 && ring_star_shaped(v, n, pairs ? STAR_TRIES : 1))
		return true;
	if (!pairs)
		return false;
	for (uint32_t i = 0; i < n; i++)
		box[i] = box_of(v[i], v[i + 1 < n ? i + 1 : 0]);
	for (uint32_t i = 0; i < n; i++) {
		struct fix_point a = v[i], b = v[(i + 1) % n], c = v[(i + 2) % n];

		if (!orient(a, b, c) && (int64_t)(b.x - a.x) * (c.x - b.x) +
					   (int64_t)(b.y - a.y) * (c.y - b.y) < 0)
			return false;
		/* the edges that are not i's neighbours: j > i + 1, and j = n - 1 only past i = 0 */
		for (uint32_t j = i + 2; j < n - !i; j++)
			if (boxes_meet(&box[i], &box[j]) &&
			    segments_meet(a, b, v[j], v[j + 1 < n ? j + 1 : 0]))
				return false;
	}
	return true;
}

/* The length |dx| + |dy| of a ring's edges in px, about the number of cells they cross. */
static double ring_length(const struct rings *rg)
{
	const struct fix_point *v = rg->pts;
	uint32_t n = rg->npts;
	double len = 0;

	for (uint32_t i = 0; i < n; i++) {
		struct fix_point a = v[i], b = v[i + 1 < n ? i + 1 : 0];

		len += fabs((double)b.x - a.x) + fabs((double)b.y - a.y);
	}
	return ldexp(len, -rg->shift);
}

/* A band's cells a row: the grid's, in whole pairs of quads (band_sweep's eight cells). */
static int32_t band_stride(int32_t pitch)
{
	return (pitch + 7) & ~7;
}

/*
 * A band's rows for a grid pitch cells wide and nrows high: BAND_CELLS
 * cells, but for wide grids BAND_WIDE_ROWS rows of up to BAND_WIDE_CELLS
 * cells in all (each band costs every active edge a start, which a few
 * rows do not repay); at most the grid's rows, so that a small shape's
 * cells take room of its own size; at least one row.
 */
static int32_t band_rows(int32_t pitch, int32_t nrows)
{
	int32_t stride = band_stride(pitch), rows = BAND_CELLS / stride;
	int32_t wide = BAND_WIDE_CELLS / stride < BAND_WIDE_ROWS ? BAND_WIDE_CELLS / stride
								  : BAND_WIDE_ROWS;

	rows = rows > wide ? rows : wide;
	rows = rows < nrows ? rows : nrows;
	return rows > 1 ? rows : 1;
}

int fill_exact_reserve(struct raster_ctx *ctx, uint32_t npts, int32_t pitch, int32_t nrows)
{
	size_t order = (2 * (size_t)npts + (size_t)nrows + 1) * sizeof(uint32_t) +
		       band_scratch_bytes(band_stride(pitch), band_rows(pitch, nrows));
	size_t words = ((size_t)pitch + 63) / 64, cells = (size_t)pitch * sizeof(struct cell);
	size_t rows = (size_t)band_rows(pitch, nrows), stride = (size_t)band_stride(pitch);
	size_t band_words = rows * ((stride + 255) / 256);
	size_t band_cells = 2 * rows * stride * sizeof(uint32_t);
	size_t edges = npts * (sizeof(struct cedge) + sizeof(struct row_piece));
	size_t convex = fill_exact_convex_bytes(npts);

	if (npts > RUN_ID)	/* edge ids must leave a cell's flag bits free */
		return raster_mem_error(&ctx->mem);
	if (raster_buf_reserve_zeroed(&ctx->cells, cells > band_cells ? cells : band_cells) ||
	    raster_buf_reserve_zeroed(&ctx->bits, (words > band_words ? words : band_words) *
				      sizeof(uint64_t)) ||
	    raster_buf_reserve(&ctx->edges, edges > convex ? edges : convex) ||
	    raster_buf_reserve(&ctx->order, order))
		return raster_mem_error(&ctx->mem);
	return 0;
}

/* The grid of cells over min .. max (with shift fraction bits), clipped by box. */
static struct row grid_of(struct raster_rect box, struct fix_point min, struct fix_point max,
			  int32_t shift)
{
	struct row g = { .x0 = min.x >> shift };

	g.xend = box.x1 - g.x0;
	g.pitch = (max.x >> shift) - g.x0 + 1;
	g.words = (g.pitch + 63) / 64;
	return g;
}

/* Moves the walk's row at to the next row of band b. */
static inline void band_next(struct row *at, const struct band_rows *b)
{
	at->cover += b->stride;
	at->area += b->stride;
	at->quads += b->words;
}

/*
 * Adds the pieces of e in rows y0 .. y1 - 1 of band b, which starts at row
 * y0: the first and last by edge_row, those between a whole row high. The walk works on copies, which the cells' stores cannot alias.
 */
static void edge_band(const struct row *g, struct cedge *e, const struct band_rows *b,
		      int32_t y0, int32_t y1)
{
	int32_t y = e->row > y0 ? e->row : y0, last = (e->y1 - 1) >> CELL_SHIFT;
	size_t r = (size_t)(y - y0);
	struct row at = *g;
	struct cedge w = *e;

	if (w.y0 == w.y1)
		return;
	at.cover = b->cover + r * (size_t)b->stride;
	at.area = b->area + r * (size_t)b->stride;
	at.quads = b->bits + r * (size_t)b->words;
	y1 = last < y1 ? last + 1 : y1;
	for (; y < y1; y++) {
		bool whole = y << CELL_SHIFT >= w.y0 && (y + 1) << CELL_SHIFT < w.y1;

		if (whole)	/* from here on every row but the edge's last */
			break;
		edge_row(&at, &w, y << CELL_SHIFT, true);
		band_next(&at, b);
	}
	int32_t sx = w.x1 > w.x0 ? 1 : -1, end = y1 < last ? y1 : last;
	const uint32_t *px = b->px ? b->px + (y - y0) * b->pitch : NULL;

	if (w.lift < CELL_ONE && end > y)
		walk_steep(&at, &w, b, sx, end - y, px);
	else if (end > y)
		walk_shallow(&at, &w, b, sx, end - y, px);
	y = end > y ? end : y;
	if (y < y1)
		edge_row(&at, &w, y << CELL_SHIFT, true);
	*e = w;
}

/*
 * The walk of a simple ring's n edges e by bands over rows row0 .. row1 -
 * 1 of the grid g: order holds them by first row (scan_order), starts the
 * first of each row in order, act the na active ones.
 */
struct band_walk {
	struct row g;
	struct cedge *e;
	uint32_t *order, *act, *starts;
	uint32_t n, na;
	int32_t row0, row1;
};

/* The band of rows rows of g's cells in ctx's cells and bits onto p, its sweep's scratch at scratch. */
static struct band_rows band_of(struct raster_ctx *ctx, const struct row *g, int32_t rows,
				const struct paint *p, void *scratch)
{
	int32_t stride = band_stride(g->pitch);
	struct band_rows b = { .cover = ctx->cells.data, .bits = ctx->bits.data, .stride = stride,
			       .words = (stride + 255) / 256, .xend = g->xend, .x0 = g->x0,
			       .pitch = p->s->stride, .scratch = scratch };

	b.area = b.cover + (size_t)rows * (size_t)stride;
	return b;
}

/*
 * Walks w's edges through rows y0 .. y1 - 1 in band b, whose first row is
 * y0, and sweeps them: the edges starting there join the active ones,
 * those ending there leave.
 */
static void band_pass(struct band_walk *w, struct band_rows *b, const struct paint *p, int32_t y0,
		      int32_t y1)
{
	uint32_t keep = 0;

	for (uint32_t k = w->starts[y0 - w->row0]; k < w->starts[y1 - w->row0]; k++)
		w->act[w->na++] = w->order[k];
	b->y0 = y0;
	b->px = p->a8 || p->frags ? NULL : paint_row(p, y0) + b->x0;
	for (uint32_t i = 0; i < w->na; i++)
		edge_band(&w->g, &w->e[w->act[i]], b, y0, y1);
	band_sweep(b, p, y1 - y0);
	for (uint32_t i = 0; i < w->na; i++)
		if (w->e[w->act[i]].y1 > y1 << CELL_SHIFT)
			w->act[keep++] = w->act[i];
	w->na = keep;
}

/*
 * Sweeps rows row0 .. row1 - 1 of a simple ring's n edges in ctx->edges,
 * by bands, their order in ctx->order (sweep_edges).
 */
static void sweep_band(struct raster_ctx *ctx, struct row *g, uint32_t n, int32_t row0,
		       int32_t row1, const struct paint *p)
{
	uint32_t *order = ctx->order.data;
	struct band_walk w = { *g, ctx->edges.data, order, order + n, order + 2 * n, n, 0, row0,
			       row1 };
	int32_t rows = band_rows(g->pitch, row1 - row0);
	struct band_rows b = band_of(ctx, g, rows, p, w.starts + (row1 - row0) + 1);

	for (int32_t y0 = row0; y0 < row1; y0 += rows)
		band_pass(&w, &b, p, y0, row1 - y0 < rows ? row1 : y0 + rows);
}

/*
 * Sweeps rows row0 .. row1 - 1 of the n edges in ctx->edges, which
 * reserve has made room for: simple ones by bands, the others row by row.
 */
static void sweep_edges(struct raster_ctx *ctx, struct row *g, uint32_t n, int32_t row0,
			int32_t row1, const struct paint *p)
{
	struct cedge *e = ctx->edges.data;
	uint32_t *order = ctx->order.data, *act = order + n, *starts = act + n;
	uint32_t na = 0;

	g->cells = ctx->cells.data;
	g->bits = ctx->bits.data;
	g->pieces = (struct row_piece *)(e + n);
	g->e = e;
	scan_order(order, starts, e, sizeof(*e), n, row0, row1 - row0);
	for (int32_t y = row0; y < row0 + PREFETCH_ROWS; y++)
		band_prefetch_row(p, y, g->x0, g->pitch);
	if (g->simple) {
		sweep_band(ctx, g, n, row0, row1, p);
		return;
	}
	for (int32_t y = row0; y < row1; y++) {
		for (uint32_t k = starts[y - row0]; k < starts[y - row0 + 1]; k++)
			act[na++] = order[k];
		if (na)
			na = rows_pass(g, p, e, act, na, y);
	}
}

/*
 * Held fills are drawn by bands of HELD_ROWS rows across all of them: a
 * band's pixels (HELD_ROWS rows of a frame 1920 wide take 240 KB) and its
 * cells stay in L2 while every fill composites into it, where each frame-
 * sized fill drawn alone sweeps the whole frame through L3. Only a ring
 * whose box holds HELD_MIN_PIXELS pixels or more (half of an L2 of 1 MB)
 * and HELD_MIN_ROWS rows is held: a smaller one stays in L2 alone, and
 * held it only pays more bands (measured: 1,000 stars 100 px wide, 12%
 * slower held).
 */
#define HELD_ROWS 32
#define HELD_MIN_ROWS (2 * HELD_ROWS)
#define HELD_MIN_PIXELS (1 << 17)
/* Held edges and orders past this are drawn first: a batch holds this much, not all its points. */
#define HELD_MAX_BYTES (4u << 20)

/* A fill held: its paint, its walk, and where its edges and orders lie in held.edges. */
struct held_fill {
	struct paint p;
	struct band_walk w;
	size_t at;
};

/* The bytes in held.edges of a walk of n edges over nrows rows: edges, order, act and starts. */
static size_t held_bytes(uint32_t n, int32_t nrows)
{
	size_t words = 2 * (size_t)n + (size_t)nrows + 1;

	return n * sizeof(struct cedge) + (words * sizeof(uint32_t) + 7) / 8 * 8;
}

/* Points w's edges and orders at at, held_bytes of them. */
static void walk_at(struct band_walk *w, char *at)
{
	w->e = (struct cedge *)(void *)at;
	w->order = (uint32_t *)(void *)(w->e + w->n);
	w->act = w->order + w->n;
	w->starts = w->act + w->n;
}

/* Holds the fill of rg (its grid g, rows row0 .. row1 - 1): 0, or an error when held has no room. */
static int held_add(struct raster_ctx *ctx, const struct rings *rg, const struct row *g,
		    int32_t row0, int32_t row1, const struct paint *p)
{
	struct raster_held *h = &ctx->held;
	size_t bytes = held_bytes(rg->npts, row1 - row0);
	size_t scratch = band_scratch_bytes(band_stride(g->pitch), HELD_ROWS);
	struct held_fill *f;

	scratch = scratch > h->scratch ? scratch : h->scratch;
	if (raster_buf_reserve(&h->fills, (h->n + 1) * sizeof(*f)) ||
	    raster_buf_reserve(&h->edges, h->used + bytes + scratch))
		return raster_mem_error(&ctx->mem);
	h->scratch = scratch;
	f = (struct held_fill *)h->fills.data + h->n++;
	*f = (struct held_fill){ .p = *p, .w = { .g = *g, .n = rg->npts, .row0 = row0, .row1 = row1 },
				 .at = h->used };
	walk_at(&f->w, (char *)h->edges.data + h->used);
	build_edges(rg, f->w.e, g->x0, row1);
	scan_order(f->w.order, f->w.starts, f->w.e, sizeof(struct cedge), f->w.n, row0,
		   row1 - row0);
	h->used += bytes;
	return 0;
}

/*
 * Whether the fill of a simple ring rg (grid g, rows row0 .. row1 - 1) is
 * held, with room for it made by drawing those held before where needed.
 * A held ring's band of HELD_ROWS rows takes no more cells and bits than
 * fill_exact_reserve has reserved for its own bands; its sweep's scratch
 * is held's own, since the fill that draws those held before it may keep
 * its points in ctx->order (kept_convex).
 */
static bool hold(struct raster_ctx *ctx, const struct rings *rg, const struct row *g,
		 int32_t row0, int32_t row1, const struct paint *p)
{
	if (!ctx->held.on || p->a8 || p->frags || row1 - row0 < HELD_MIN_ROWS ||
	    (int64_t)g->pitch * (row1 - row0) < HELD_MIN_PIXELS ||
	    band_rows(g->pitch, row1 - row0) < HELD_ROWS)
		return false;
	if (ctx->held.used + held_bytes(rg->npts, row1 - row0) > HELD_MAX_BYTES)
		fill_exact_flush(ctx);
	if (!held_add(ctx, rg, g, row0, row1, p))
		return true;
	fill_exact_flush(ctx);
	return !held_add(ctx, rg, g, row0, row1, p);
}

/*
 * Starts loading w's active edges, which its band's pass walks next: a
 * band of all held fills does not leave them cached from the band before.
 */
static void walk_prefetch(const struct band_walk *w)
{
	for (uint32_t i = 0; i < w->na; i++) {
		__builtin_prefetch(&w->e[w->act[i]], 1);
		__builtin_prefetch((const char *)&w->e[w->act[i]] + 64, 1);
	}
}

void fill_exact_flush(struct raster_ctx *ctx)
{
	struct raster_held *h = &ctx->held;
	struct held_fill *f = h->fills.data;
	int32_t top = INT32_MAX, bottom = INT32_MIN;

	for (uint32_t i = 0; i < h->n; i++) {
		walk_at(&f[i].w, (char *)h->edges.data + f[i].at);
		top = f[i].w.row0 < top ? f[i].w.row0 : top;
		bottom = f[i].w.row1 > bottom ? f[i].w.row1 : bottom;
	}
	for (int32_t y = top; y < bottom; y += HELD_ROWS) {
		for (uint32_t i = 0; i < h->n; i++) {
			struct band_walk *w = &f[i].w;
			int32_t y0 = y > w->row0 ? y : w->row0;
			int32_t y1 = bottom - y > HELD_ROWS ? y + HELD_ROWS : bottom;
			struct band_rows b;

			y1 = y1 < w->row1 ? y1 : w->row1;
			if (y0 >= y1)
				continue;
			if (i + 1 < h->n)
				walk_prefetch(&f[i + 1].w);
			b = band_of(ctx, &w->g, HELD_ROWS, &f[i].p,
				    (char *)h->edges.data + h->used);
			band_pass(w, &b, &f[i].p, y0, y1);
		}
	}
	h->n = 0;
	h->used = h->scratch = 0;
}

void fill_exact_release(struct raster_ctx *ctx)
{
	fill_exact_flush(ctx);
	raster_buf_release(&ctx->held.fills);
	raster_buf_release(&ctx->held.edges);
	ctx->held.on = false;
}

int fill_exact(struct raster_ctx *ctx, const struct rings *rg, const struct paint *p)
{
	int32_t row0 = rg->min.y >> rg->shift;
	int32_t row1 = (rg->max.y + (1 << rg->shift) - 1) >> rg->shift;
	struct row g = grid_of(rg->box, rg->min, rg->max, rg->shift);
	bool convex = rings_convex(rg);
	const struct rings *cv = rg;
	struct rings kept;
	uint32_t nkept;
	int err;

	bool on_side = rg->min.y == rg->box.y0 * (1 << rg->shift) ||
		       rg->max.y == rg->box.y1 * (1 << rg->shift);

	if (!convex && rg->ncontours == 1 && on_side) {
		if (raster_buf_reserve(&ctx->order, rg->npts * sizeof(struct fix_point)))
			return raster_mem_error(&ctx->mem);
		convex = kept_convex(rg, ctx->order.data, &nkept, &kept);
		cv = &kept;
	}
	/* a convex ring needs no cells; those held are drawn before it */
	if (convex && ctx->held.n)
		fill_exact_flush(ctx);
	if (convex && raster_buf_reserve(&ctx->edges, fill_exact_convex_bytes(cv->npts)))
		return raster_mem_error(&ctx->mem);
	if (convex && fill_exact_convex(ctx, cv, p))
		return 0;
	err = fill_exact_reserve(ctx, rg->npts, g.pitch, row1 - row0);
	if (err)
		return err;
	/* order, room for 2 npts + 1 words, is free until the sweep */
	g.simple = rg->ncontours == 1 && ring_simple(rg, ring_length(rg), ctx->order.data);
	if (p->frags && !g.simple)
		return 1;
	if (g.simple && hold(ctx, rg, &g, row0, row1, p))
		return 0;
	if (ctx->held.n)
		fill_exact_flush(ctx);

	uint32_t n = build_edges(rg, ctx->edges.data, g.x0, row1);

	sweep_edges(ctx, &g, n, row0, row1, p);
	return 0;
}

/* Winding numbers 0 and 1 only: no cell needs the exact overlap. */
int fill_exact_parts(struct raster_ctx *ctx, const struct parts *pt, const struct paint *p)
{
	int32_t row0 = pt->min.y >> pt->shift;
	int32_t row1 = (pt->max.y + (1 << pt->shift) - 1) >> pt->shift;
	struct row g = grid_of(pt->box, pt->min, pt->max, pt->shift);
	int err = fill_exact_reserve(ctx, pt->n, g.pitch, row1 - row0);

	if (err)
		return err;
	part_edges(pt, ctx->edges.data, g.x0);
	g.simple = true;
	sweep_edges(ctx, &g, pt->n, row0, row1, p);
	return 0;
}
