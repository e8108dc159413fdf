/* SPDX-License-Identifier: MIT */
/*
 * Aliased fill of any rings: an edge table sorted by first sample row and
 * the active edges, kept sorted by crossing. Each row's crossings are swept
 * left to right accumulating the winding number, and runs that pass the
 * fill rule become spans [left crossing, right crossing): with the crossing
 * rounded up to the next pixel centre that is the top-left rule, so
 * polygons sharing an edge set each pixel along it exactly once.
 *
 * The active edges are the edges themselves (copied in as they start), so
 * one pass over them per row sweeps the row, steps each edge to the next
 * row and puts it back in order for that row.
 */
#include <errno.h>
#include <stdlib.h>

#include "blend.h"
#include "fill.h"
#include "target.h"

/*
 * The most moves a row's insertion sort may make, SORT_MOVES an edge and
 * SORT_MOVES_ROW more, before the row is sorted in O(n) instead.
 */
#define SORT_MOVES 4
#define SORT_MOVES_ROW 64

/* An edge starting on the current row: its crossing beside its index, for a compact sort. */
struct slot {
	int32_t x;
	uint32_t i;
};

/* Insertion sort by crossing, stable. */
static void sort_slots(struct slot *s, uint32_t n)
{
	for (uint32_t i = 1; i < n; i++) {
		struct slot k = s[i];
		uint32_t j = i;

		for (; j > 0 && s[j - 1].x > k.x; j--)
			s[j] = s[j - 1];
		s[j] = k;
	}
}

static int slot_cmp(const void *a, const void *b)
{
	const struct slot *p = a, *q = b;

	return (p->x > q->x) - (p->x < q->x);
}

/*
 * Merges the k edges starting on this row, staged in add[], into the sorted
 * act[0, na), after any active edge of the same crossing. Sorting the
 * newcomers first keeps a row with many of them O(k log k + na) rather
 * than O(k na) by insertion. Backwards, so a write (at i + j - 1 >= i)
 * never lands on an active edge not yet read.
 */
static uint32_t merge_starting(struct scan_edge *act, uint32_t na, const struct scan_edge *e,
			       struct slot *add, uint32_t k)
{
	uint32_t i = na, j = k, out = na + k;

	if (k > 16)
		qsort(add, k, sizeof(*add), slot_cmp);
	else
		sort_slots(add, k);
	while (j > 0) {
		if (i > 0 && act[i - 1].x > add[j - 1].x)
			act[--out] = act[--i];
		else
			act[--out] = e[add[--j].i];
	}
	return na + k;
}

/* Moves act[n] left past the edges of act[0, n) of a larger crossing; returns how many. */
static uint32_t sift_left(struct scan_edge *act, uint32_t n)
{
	struct scan_edge a = act[n];
	uint32_t j = n;

	for (; j > 0 && act[j - 1].x > a.x; j--)
		act[j] = act[j - 1];
	act[j] = a;
	return n - j;
}

/*
 * Sorts act[0, n) by crossing, stable, in O(n): the order sift_left would
 * have made. The crossings' bytes by counting, least significant first
 * (a pass whose byte all share is skipped), in slots s and s + n, then
 * each edge moved once along the cycles of the permutation.
 */
static void sort_by_crossing(struct scan_edge *act, uint32_t n, struct slot *s)
{
	uint32_t count[4][256] = { { 0 } };
	struct slot *from = s, *to = s + n;

	for (uint32_t i = 0; i < n; i++) {
		uint32_t key = (uint32_t)act[i].x ^ 0x80000000u;

		s[i] = (struct slot){ (int32_t)key, i };
		for (int b = 0; b < 4; b++)
			count[b][(key >> (8 * b)) & 0xff]++;
	}
	for (int b = 0; b < 4; b++) {
		uint32_t at = 0;

		if (count[b][((uint32_t)from[0].x >> (8 * b)) & 0xff] == n)
			continue;
		for (int d = 0; d < 256; d++) {
			uint32_t c = count[b][d];

			count[b][d] = at;
			at += c;
		}
		for (uint32_t i = 0; i < n; i++)
			to[count[b][((uint32_t)from[i].x >> (8 * b)) & 0xff]++] = from[i];
		struct slot *t = from;

		from = to;
		to = t;
	}
	/* from[k].i is the edge that goes to k; the top bit marks a slot done */
	for (uint32_t k = 0; k < n; k++) {
		if (from[k].i & 0x80000000u || from[k].i == k)
			continue;

		struct scan_edge first = act[k];
		uint32_t j = k;

		for (;;) {
			uint32_t src = from[j].i;

			from[j].i |= 0x80000000u;
			if (src == k) {
				act[j] = first;
				break;
			}
			act[j] = act[src];
			j = src;
		}
	}
}

/*
 * Row y: blends the runs whose winding number passes the rule, and steps
 * each edge on to row y + 1 once it has been swept, dropping those that
 * end and sorting the rest for that row by insertion (stable, as the
 * crossings change order little from row to row, and not at all where no
 * edges cross). An edge is moved to out <= a before it is stepped, so
 * that the usual edge, still in order, is stepped in place and never
 * copied. Straight edges swap once a pair, but all in one row if they
 * cross there (a fan of n edges through one point: n^2 / 2 moves): past
 * SORT_MOVES moves an edge the rest are left where they are and the row's
 * edges are sorted in O(n) by sort_by_crossing (slots, room for 2 n),
 * to the same order. evenodd is a constant at each call, so each rule has
 * its own loop (under even-odd w is the parity alone). Returns how many
 * edges stay.
 */
static inline __attribute__((always_inline)) uint32_t
sweep_row(const struct paint *p, struct scan_edge *act, uint32_t n, int32_t y, struct slot *slots,
	  bool evenodd)
{
	uint32_t *row = paint_row(p, y);
	int32_t rule = evenodd ? 1 : -1;	/* inside: w & rule != 0 */
	int32_t w = 0, x = 0, last = INT32_MIN;	/* last: the crossing of out[-1] */
	struct scan_edge *out = act;
	uint64_t moves = 0, most = SORT_MOVES * (uint64_t)n + SORT_MOVES_ROW;

	for (struct scan_edge *a = act; a < act + n; a++) {
		bool was = w & rule;

		w = evenodd ? w ^ 1 : w + a->dir;
		if (was != (bool)(w & rule)) {
			if (was && a->x > x && p->frags)
				target_frags_run(p->frags, y, x, a->x);
			else if (was && a->x > x)
				blend_op_span(row + x, a->x - x, p->color, 255, p->op);
			x = a->x;
		}
		if (a->row_end <= y + 1)
			continue;
		if (out != a)
			*out = *a;
		scan_edge_step(out);
		if (out->x >= last)
			last = out->x;
		else if (moves <= most)
			moves += sift_left(act, (uint32_t)(out - act));
		out++;
	}
	if (moves > most)
		sort_by_crossing(act, (uint32_t)(out - act), slots);
	return (uint32_t)(out - act);
}

/* Builds the edges of all rings; returns how many cover a sample row. */
static uint32_t build_edges(const struct rings *r, struct scan_edge *e)
{
	const struct fix_point *v = r->pts;
	uint32_t n = 0;

	for (uint32_t c = 0; c < r->ncontours; v += r->counts[c], c++) {
		for (uint32_t i = 0; i < r->counts[c]; i++) {
			uint32_t j = i + 1 < r->counts[c] ? i + 1 : 0;

			n += scan_edge_init(&e[n], v[i], v[j]);
		}
	}
	return n;
}

int fill_aliased(struct raster_ctx *ctx, const struct rings *r, const struct paint *p)
{
	if (raster_buf_reserve(&ctx->edges, 2 * (size_t)r->npts * sizeof(struct scan_edge)))
		return raster_mem_error(&ctx->mem);

	struct scan_edge *e = ctx->edges.data;
	uint32_t n = build_edges(r, e);
	int32_t row0 = INT32_MAX, row1 = INT32_MIN;

	for (uint32_t i = 0; i < n; i++) {
		row0 = e[i].row < row0 ? e[i].row : row0;
		row1 = e[i].row_end > row1 ? e[i].row_end : row1;
	}
	if (!n)
		return 0;
	if (raster_buf_reserve(&ctx->order, (5 * (size_t)n + (size_t)(row1 - row0) + 1) *
				sizeof(uint32_t)))
		return raster_mem_error(&ctx->mem);

	struct scan_edge *act = e + n;
	uint32_t *order = ctx->order.data, *starts = order + n;
	struct slot *add = (struct slot *)(starts + (row1 - row0) + 1);
	uint32_t na = 0;

	scan_order(order, starts, e, sizeof(*e), n, row0, row1 - row0);
	for (int32_t y = row0; y < row1; y++) {
		uint32_t k0 = starts[y - row0], k = starts[y - row0 + 1] - k0;

		for (uint32_t m = 0; m < k; m++)
			add[m] = (struct slot){ e[order[k0 + m]].x, order[k0 + m] };
		na = merge_starting(act, na, e, add, k);
		if (p->evenodd)
			na = sweep_row(p, act, na, y, add, true);
		else
			na = sweep_row(p, act, na, y, add, false);
	}
	return 0;
}
