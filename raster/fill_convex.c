/* SPDX-License-Identifier: MIT */
/*
 * Aliased fill of y-monotone rings by a left/right span walk, without an
 * edge table or any sorting. A ring whose edges change vertical direction
 * exactly twice consists of two chains from its top to its bottom; every
 * convex polygon is one. Each sample row then crosses exactly one edge of
 * each chain, and the pixels between the two crossings have winding number
 * +-1, inside under both fill rules. The crossings come from the same
 * scan_edge as in the edge-table path, so both paths set the same pixels.
 */
#include <stddef.h>

#include "blend.h"
#include "fill.h"
#include "target.h"
#include "turns.h"

/* One chain: from the top vertex, walking the ring forwards or backwards. */
struct chain {
	const struct fix_point *v;
	uint32_t n, at;
	struct scan_edge e;
};

/*
 * Moves to the chain's next edge with a sample row, backwards along the
 * ring (back) or forwards; false at its bottom. Inlined: a small polygon's
 * walk calls it about once an edge, and the call's saves and restores cost
 * as much as its loop; back is known where it is called.
 */
static inline __attribute__((always_inline)) bool chain_next(struct chain *c, bool back)
{
	for (uint32_t k = 0; k < c->n; k++) {
		uint32_t from = c->at;

		/* no % c->n: a division an edge costs more than the edge's rows */
		c->at = back ? (c->at ? c->at - 1 : c->n - 1) : (c->at + 1 < c->n ? c->at + 1 : 0);
		if (c->v[c->at].y < c->v[from].y)
			return false;
		if (scan_edge_down(&c->e, c->v[from], c->v[c->at]))
			return true;
	}
	return false;
}

/*
 * True when the ring changes vertical direction exactly twice; *top gets
 * its top vertex. Stops at the third change along the ring (a ring that
 * is not monotone, such as a star, is told apart early).
 */
static bool ring_monotone(const struct fix_point *v, uint32_t n, uint32_t *top)
{
	struct raster_turns t = {0, 0, 0};

	*top = 0;
	if (n == 3) { /* a triangle (with area, as every ring) turns twice */
		*top = v[1].y < v[0].y ? 1 : 0;
		*top = v[2].y < v[*top].y ? 2 : *top;
		return true;
	}
	for (uint32_t i = 0; i < n && t.changes <= 2; i++) {
		int32_t dy = v[i + 1 < n ? i + 1 : 0].y - v[i].y;

		if (v[i].y < v[*top].y)
			*top = i;
		raster_turns_step(&t, (dy > 0) - (dy < 0));
	}
	return raster_turns_closed(&t) == 2;
}

/*
 * Two edges' crossings stepped at once, one edge a lane (the last two
 * unused): GCC's generic vectors, which every target compiles, SSE2's
 * where there is SSE2. In 32 bits: the rings lie in the surface, so an
 * edge's den = 256 dy is at most 2^30, and 0 <= err, step_err < den.
 */
typedef int32_t lanes32 __attribute__((vector_size(16)));
_Static_assert((int64_t)FIX_ONE * FIX_ONE * RASTER_MAX_DIM <= INT32_MAX, "den in 32 bits");

/* Two edges in lanes 0 and 1: scan_edge's x, err, step, step_err and den. */
struct lanes {
	lanes32 x, err, step, step_err, den;
};

/* Edges e0 and e1 into lanes 0 and 1, built in registers (no lane stored alone). */
static inline __attribute__((always_inline)) void
lanes_of(struct lanes *l, const struct scan_edge *e0, const struct scan_edge *e1)
{
	l->x = (lanes32){e0->x, e1->x, 0, 0};
	l->err = (lanes32){(int32_t)e0->err, (int32_t)e1->err, 0, 0};
	l->step = (lanes32){(int32_t)e0->step, (int32_t)e1->step, 0, 0};
	l->step_err = (lanes32){(int32_t)e0->step_err, (int32_t)e1->step_err, 0, 0};
	l->den = (lanes32){(int32_t)e0->den, (int32_t)e1->den, 0, 0};
}

/* What rows_put changed of lanes 0 and 1, back into e0 and e1. */
static inline __attribute__((always_inline)) void
lanes_back(const struct lanes *l, struct scan_edge *e0, struct scan_edge *e1)
{
	e0->x = l->x[0], e0->err = l->err[0];
	e1->x = l->x[1], e1->err = l->err[1];
}

/*
 * How many rows ahead rows_put fetches the pixels where its next rows'
 * spans start (to a pixel a row: the edges' steps without their carries).
 * A tall thin span walk misses a cache line a row, at a stride the
 * hardware's prefetch does not follow (the stride plus the edges' slant):
 * a sliver 2 px wide across 800 x 480 took 19 ns a row after a system
 * call, 7 with this.
 */
#define ROWS_AHEAD 4

/*
 * Rows y .. end - 1 between the two edges, which both cross them, blended
 * onto the paint's pixels: the edges' state in the lanes of registers
 * (scan_edge_step of both in one step of each lane) and the paint's in
 * locals, so that no row waits on a store of the last nor reloads what a
 * pixel store might have changed, and the row's pixels by a step of the
 * stride, the row ROWS_AHEAD below fetched. store: the colour is opaque
 * under SRC_OVER, so each run is stored (blend_fill) with no test of the
 * operator or the alpha a row (inlined, a loop of its own). sorted: lane
 * 0's crossing is never right of lane 1's, else each row takes the
 * lesser. The lanes are left at row end.
 */
static inline __attribute__((always_inline)) void
rows_put(const struct paint *p, struct lanes *l, int32_t y, int32_t end, bool store, bool sorted)
{
	uint32_t *row = paint_row(p, y), color = p->color;
	ptrdiff_t stride = p->s->stride;
	enum raster_blend op = p->op;
	lanes32 x = l->x, err = l->err;

	for (; y < end; y++, row += stride) {
		int32_t x0 = sorted || x[0] < x[1] ? x[0] : x[1];
		int32_t x1 = sorted || x[0] < x[1] ? x[1] : x[0];
		lanes32 carry, ahead = x + ROWS_AHEAD * l->step;
		int32_t xa = sorted || ahead[0] < ahead[1] ? ahead[0] : ahead[1];

		if (y + ROWS_AHEAD < end)
			__builtin_prefetch(row + ROWS_AHEAD * stride + xa, 1);
		if (store)
			blend_fill(row + x0, (size_t)(x1 - x0), color);
		else
			blend_op_span(row + x0, x1 - x0, color, 255, op);
		err -= l->step_err;
		carry = err >> 31; /* -1 where the remainder went below 0 */
		x += l->step - carry;
		err += l->den & carry;
	}
	l->x = x, l->err = err;
}

/*
 * The walk from the chains' first edges down to the bottom, a's in lane
 * 1 when la, else in lane 0: the rows of each pair of edges, then the
 * next edge of the chain whose edge ended, and the lanes built again.
 * sorted as rows_put's.
 */
static inline __attribute__((always_inline)) void
walk_put(const struct paint *p, struct chain *a, struct chain *b, bool store, bool sorted, bool la)
{
	struct scan_edge *e0 = la ? &b->e : &a->e, *e1 = la ? &a->e : &b->e;
	struct lanes l;

	lanes_of(&l, e0, e1);
	for (int32_t y = a->e.row;;) {
		int32_t end = a->e.row_end < b->e.row_end ? a->e.row_end : b->e.row_end;

		rows_put(p, &l, y, end, store, sorted);
		lanes_back(&l, e0, e1);
		y = end;
		if ((a->e.row_end <= y && !chain_next(a, false)) ||
		    (b->e.row_end <= y && !chain_next(b, true)))
			return;
		lanes_of(&l, e0, e1);
	}
}

/*
 * walk_put, whose rows need not be sorted for a triangle: it is convex, so
 * on every sample row the edge on its left crosses at or left of the one
 * on its right, and so do their first pixels at or right of the crossings.
 * The chain forwards along the ring (a) is the right one when the ring
 * turns clockwise on the screen (y down): a positive cross product.
 */
static inline __attribute__((always_inline)) void
walk_put_ring(const struct paint *p, const struct rings *r, struct chain *a, struct chain *b,
	      bool store)
{
	const struct fix_point *v = r->pts;

	if (r->npts == 3) {
		int64_t turn = (int64_t)(v[1].x - v[0].x) * (v[2].y - v[0].y) -
			       (int64_t)(v[1].y - v[0].y) * (v[2].x - v[0].x);

		walk_put(p, a, b, store, true, turn > 0);
	} else {
		walk_put(p, a, b, store, false, false);
	}
}

/* The rows y .. end - 1 of rows_put handed to the paint's target fragments, run by run. */
static void frag_rows(const struct paint *p, struct scan_edge *a, struct scan_edge *b, int32_t y,
		      int32_t end)
{
	struct scan_edge ea = *a, eb = *b;
	const struct target_frags *frags = p->frags;

	for (; y < end; y++) {
		int32_t x0 = ea.x < eb.x ? ea.x : eb.x;
		int32_t x1 = ea.x < eb.x ? eb.x : ea.x;

		target_frags_run(frags, y, x0, x1);
		scan_edge_step(&ea);
		scan_edge_step(&eb);
	}
	a->x = ea.x, a->err = ea.err;
	b->x = eb.x, b->err = eb.err;
}

/* walk_put's walk by frag_rows. */
static void walk_frags(const struct paint *p, struct chain *a, struct chain *b)
{
	for (int32_t y = a->e.row;;) {
		int32_t end = a->e.row_end < b->e.row_end ? a->e.row_end : b->e.row_end;

		frag_rows(p, &a->e, &b->e, y, end);
		y = end;
		if ((a->e.row_end <= y && !chain_next(a, false)) ||
		    (b->e.row_end <= y && !chain_next(b, true)))
			return;
	}
}

bool fill_convex(const struct rings *r, const struct paint *p)
{
	uint32_t top;

	if (r->ncontours != 1 || !ring_monotone(r->pts, r->npts, &top))
		return false;

	struct chain a = { .v = r->pts, .n = r->npts, .at = top };
	struct chain b = { .v = r->pts, .n = r->npts, .at = top };

	if (!chain_next(&a, false) || !chain_next(&b, true))
		return true;
	if (a.e.row != b.e.row)
		return false;
	if (p->frags)
		walk_frags(p, &a, &b);
	else if (p->op == RASTER_BLEND_SRC_OVER && p->color >> 24 == 255)
		walk_put_ring(p, r, &a, &b, true);
	else
		walk_put_ring(p, r, &a, &b, false);
	return true;
}
