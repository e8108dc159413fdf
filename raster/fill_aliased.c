/* SPDX-License-Identifier: MIT */
/*
 * Aliased fill of any rings: an edge table sorted by first sample row and an
 * active edge list kept sorted by crossing. Each row's crossings are swept
 * left to right accumulating the winding number, and runs that pass the
 * fill rule become spans [left crossing, right crossing): with the crossing
 * rounded up to the next pixel centre that is the top-left rule, so
 * polygons sharing an edge set each pixel along it exactly once.
 */
#include <errno.h>
#include <stdlib.h>

#include "blend.h"
#include "fill.h"

/* An active edge: its crossing kept beside its index, for a compact sort. */
struct slot {
	int32_t x;
	uint32_t i;
};

/* Insertion sort by crossing: the order changes little from row to row. */
static void sort_active(struct slot *act, uint32_t n)
{
	for (uint32_t i = 1; i < n; i++) {
		struct slot k = act[i];
		uint32_t j = i;

		for (; j > 0 && act[j - 1].x > k.x; j--)
			act[j] = act[j - 1];
		act[j] = k;
	}
}

static int slot_cmp(const void *a, const void *b)
{
	const struct slot *p = a, *q = b;

	return (p->x > q->x) - (p->x < q->x);
}

/*
 * Merges the k edges starting on this row, staged in add[], into the sorted
 * act[0, na). Sorting the newcomers first keeps a row with many of them
 * O(k log k + na) rather than O(k na) by insertion. Backwards, so a write
 * (at i + j - 1 >= i) never lands on an active edge not yet read.
 */
static uint32_t merge_starting(struct slot *act, uint32_t na, struct slot *add, uint32_t k)
{
	uint32_t i = na, j = k, out = na + k;

	if (k > 16)
		qsort(add, k, sizeof(*add), slot_cmp);
	else
		sort_active(add, k);
	while (j > 0) {
		if (i > 0 && act[i - 1].x > add[j - 1].x)
			act[--out] = act[--i];
		else
			act[--out] = add[--j];
	}
	return na + k;
}

/* Blends the runs of row y whose winding number passes the rule. */
static void sweep_row(const struct paint *p, const struct scan_edge *e,
		      const struct slot *act, uint32_t n, int32_t y)
{
	uint32_t *row = paint_row(p, y);
	int32_t w = 0, x = 0;

	for (uint32_t i = 0; i < n; i++) {
		bool was = paint_inside(p, w);

		w += e[act[i].i].dir;
		if (was == paint_inside(p, w))
			continue;
		if (was && act[i].x > x)
			blend_op_span(row + x, act[i].x - x, p->color, 255, p->op);
		x = act[i].x;
	}
}

/* Steps the active edges to row y + 1, dropping those that end. */
static uint32_t step_active(struct scan_edge *e, struct slot *act, uint32_t n, int32_t y)
{
	uint32_t keep = 0;

	for (uint32_t i = 0; i < n; i++) {
		struct scan_edge *a = &e[act[i].i];

		if (a->row_end <= y + 1)
			continue;
		scan_edge_step(a);
		act[keep++] = (struct slot){ a->x, act[i].i };
	}
	return keep;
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
	if (raster_buf_reserve(&ctx->edges, (size_t)r->npts * sizeof(struct scan_edge)))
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

	uint32_t *order = ctx->order.data, *starts = order + n;
	struct slot *act = (struct slot *)(starts + (row1 - row0) + 1), *add = act + n;
	uint32_t na = 0;

	scan_order(order, starts, e, sizeof(*e), n, row0, row1 - row0);
	for (int32_t y = row0; y < row1; y++) {
		uint32_t k0 = starts[y - row0], k = starts[y - row0 + 1] - k0;

		sort_active(act, na);
		for (uint32_t m = 0; m < k; m++)
			add[m] = (struct slot){ e[order[k0 + m]].x, order[k0 + m] };
		na = merge_starting(act, na, add, k);
		sweep_row(p, e, act, na, y);
		na = step_active(e, act, na, y);
	}
	return 0;
}
