/* SPDX-License-Identifier: MIT */
/*
 * Supersampled coverage: regular k x k grids, jittered (stratified),
 * stochastic and adaptive sampling, all with a box filter.
 *
 * Samples lie on sub-rows: a pattern puts `rows` sub-rows into each pixel
 * row and `cols` samples into each pixel on every sub-row. Each sub-row's
 * edge crossings are sorted and swept with the winding number like an
 * aliased scanline, and every sample inside a passing run counts; pixels
 * that a run covers whole count all their samples at once.
 *  - grid k: sub-rows and samples at the centres of a k x k grid;
 *  - jitter: a 4 x 4 grid of strata, one sample placed at random in each;
 *    the random y of a stratum row is shared by the pixels of a pixel row;
 *  - stochastic: 16 samples, each uniform in the pixel; again each sample's
 *    y is shared along the pixel row and its x is drawn per pixel;
 *  - adaptive: a 2 x 2 grid first, then an 8 x 8 grid only in pixels whose
 *    four coarse samples disagree.
 * Random positions come from a hash of style->seed and the sample's pixel
 * and index, so a seed gives the same picture whatever else is drawn.
 *
 * The edges come from rings, or from parts of ring edges (fill_super_parts):
 * a part counts only on its sub-rows, its crossings those of its whole edge.
 */
#include <errno.h>

#include "blend.h"
#include "fill.h"
#include "hash.h"

struct pattern {
	enum raster_aa aa;
	int32_t rows, cols;
	uint32_t seed;
};

/* An edge, top to bottom, the sub-rows it counts on, and its crossing with the current one. */
struct sedge {
	int32_t row, row_end;	/* pixel rows it reaches into; row is the sort key */
	int32_t x0, y0, dx, dy, dir;
	int32_t ya, yb;		/* sub-rows ya <= y < yb (24.8): the edge's, or a part's */
	int32_t c;		/* first 24.8 x at or right of the crossing */
	bool on;		/* whether it crosses the current sub-row */
};

struct sampler {
	const struct paint *p;
	enum raster_aa mode;
	struct pattern pt;	/* the current pass's; adaptive has two */
	struct sedge *e;
	uint32_t *act, na;
	uint32_t *tmp;		/* na entries of scratch for sorting act */
	uint16_t *count;	/* samples inside, per pixel; zero between rows */
	const uint16_t *coarse;	/* when set, only pixels with 1 .. 3 coarse samples */
	int32_t xmin, xmax;	/* pixels counted on this row */
};

/* 24.8 offset within pixel row y of sub-row j. */
static int32_t sub_row(const struct pattern *pt, int32_t y, int32_t j)
{
	if (pt->aa == RASTER_AA_JITTER)
		return j * 64 + (int32_t)(hash_of(pt->seed, y, j, -1) & 63);
	if (pt->aa == RASTER_AA_STOCHASTIC)
		return (int32_t)(hash_of(pt->seed, y, j, -1) & 255);
	return (j * FIX_ONE + FIX_ONE / 2) / pt->rows;
}

/* 24.8 offset within pixel x of sample m on sub-row j of row y. */
static int32_t sub_col(const struct pattern *pt, int32_t x, int32_t y, int32_t j, int32_t m)
{
	uint32_t seed = pt->seed ^ 0x9e3779b9u;

	if (pt->aa == RASTER_AA_JITTER)
		return m * 64 + (int32_t)(hash_of(seed, x, y, j * 4 + m) & 63);
	if (pt->aa == RASTER_AA_STOCHASTIC)
		return (int32_t)(hash_of(seed, x, y, j) & 255);
	return (m * FIX_ONE + FIX_ONE / 2) / pt->cols;
}

/* Counts the samples of sub-row j of row y in [lo, hi) (24.8). */
static void count_run(struct sampler *sm, int32_t y, int32_t j, int32_t lo, int32_t hi)
{
	int32_t xa = lo >> FIX_SHIFT, xb = (hi - 1) >> FIX_SHIFT;

	sm->xmin = xa < sm->xmin ? xa : sm->xmin;
	sm->xmax = xb > sm->xmax ? xb : sm->xmax;
	for (int32_t x = xa; x <= xb; x++) {
		int32_t px = x << FIX_SHIFT;

		if (sm->coarse && !(sm->coarse[x] & 3))
			continue;
		if (px >= lo && px + FIX_ONE <= hi) {
			sm->count[x] += (uint16_t)sm->pt.cols;
			continue;
		}
		for (int32_t m = 0; m < sm->pt.cols; m++) {
			int32_t s = px + sub_col(&sm->pt, x, y, j, m);

			sm->count[x] += s >= lo && s < hi;
		}
	}
}

/* Stable bottom-up merge sort of act by edge crossing, through tmp: O(n log n) for any order. */
static void merge_active(struct sampler *sm)
{
	uint32_t *src = sm->act, *dst = sm->tmp, n = sm->na;

	for (uint32_t w = 1; w < n; w *= 2) {
		for (uint32_t lo = 0; lo < n; lo += 2 * w) {
			uint32_t mid = lo + w < n ? lo + w : n, hi = lo + 2 * w < n ? lo + 2 * w : n;
			uint32_t a = lo, b = mid, k = lo;

			while (a < mid && b < hi)
				dst[k++] = sm->e[src[b]].c < sm->e[src[a]].c ? src[b++] : src[a++];
			while (a < mid)
				dst[k++] = src[a++];
			while (b < hi)
				dst[k++] = src[b++];
		}
		uint32_t *t = src;

		src = dst;
		dst = t;
	}
	if (src != sm->act)
		memcpy(sm->act, src, n * sizeof(*src));
}

/*
 * Stable, so the order of equal crossings is the same either way: insertion
 * for the usual nearly sorted list, a merge sort when many are out of order
 * (a first sub-row, or thousands of crossing edges).
 */
static void sort_active(struct sampler *sm)
{
	uint32_t descents = 0;

	for (uint32_t i = 1; i < sm->na; i++)
		descents += sm->e[sm->act[i - 1]].c > sm->e[sm->act[i]].c;
	if (descents > 32) {
		merge_active(sm);
		return;
	}
	for (uint32_t i = 1; i < sm->na; i++) {
		uint32_t k = sm->act[i], j = i;

		for (; j > 0 && sm->e[sm->act[j - 1]].c > sm->e[k].c; j--)
			sm->act[j] = sm->act[j - 1];
		sm->act[j] = k;
	}
}

static void sample_sub_row(struct sampler *sm, int32_t y, int32_t j)
{
	int32_t ys = (y << FIX_SHIFT) + sub_row(&sm->pt, y, j);
	int32_t w = 0, lo = 0;

	for (uint32_t i = 0; i < sm->na; i++) {
		struct sedge *e = &sm->e[sm->act[i]];
		int64_t n = (int64_t)e->x0 * e->dy + (int64_t)e->dx * (ys - e->y0);
		int64_t c = n / e->dy;

		e->on = e->ya <= ys && ys < e->yb;
		if (e->on)
			e->c = (int32_t)(c * e->dy < n ? c + 1 : c);
	}
	sort_active(sm);
	for (uint32_t i = 0; i < sm->na; i++) {
		const struct sedge *e = &sm->e[sm->act[i]];

		if (!e->on)
			continue;
		if (paint_inside(sm->p, w) && e->c > lo)
			count_run(sm, y, j, lo, e->c);
		w += e->dir;
		lo = e->c;
	}
}

static void sample_row(struct sampler *sm, int32_t y)
{
	for (int32_t j = 0; j < sm->pt.rows; j++)
		sample_sub_row(sm, y, j);
}

/* Blends row y from the counts (of total samples each) and zeroes them. */
static void emit_row(struct sampler *sm, int32_t y, uint32_t total)
{
	uint32_t *dst = paint_row(sm->p, y);
	int32_t x = sm->xmin;

	while (x <= sm->xmax) {
		uint16_t v = sm->count[x];
		int32_t end = x + 1;

		while (end <= sm->xmax && sm->count[end] == v)
			sm->count[end++] = 0;
		sm->count[x] = 0;
		if (v)
			blend_op_span(dst + x, end - x, sm->p->color,
				      (v * 255u + total / 2) / total, sm->p->op);
		x = end;
	}
}

/* Adaptive: fine counts where the coarse ones disagree, full or empty elsewhere. */
static void adaptive_row(struct sampler *sm, uint16_t *fine, int32_t y)
{
	uint16_t *coarse = sm->count;
	int32_t xmin, xmax;

	sm->pt = (struct pattern){ RASTER_AA_GRID2, 2, 2, 0 };
	sample_row(sm, y);
	xmin = sm->xmin, xmax = sm->xmax;
	sm->pt = (struct pattern){ RASTER_AA_GRID8, 8, 8, 0 };
	sm->coarse = coarse;
	sm->count = fine;
	sample_row(sm, y);
	for (int32_t x = xmin; x <= xmax; x++) {
		fine[x] = coarse[x] & 3 ? fine[x] : coarse[x] ? 64 : 0;
		coarse[x] = 0;
	}
	sm->xmin = xmin, sm->xmax = xmax;
	emit_row(sm, y, 64);
	sm->count = coarse;
	sm->coarse = NULL;
}

static struct pattern pattern_of(enum raster_aa aa, uint32_t seed)
{
	switch (aa) {
	case RASTER_AA_GRID2:
		return (struct pattern){ aa, 2, 2, seed };
	case RASTER_AA_GRID4:
	case RASTER_AA_JITTER:
		return (struct pattern){ aa, 4, 4, seed };
	case RASTER_AA_GRID8:
		return (struct pattern){ aa, 8, 8, seed };
	case RASTER_AA_STOCHASTIC:
		return (struct pattern){ aa, 16, 1, seed };
	default:
		return (struct pattern){ aa, 16, 16, seed };
	}
}

/* The edge top -> bottom counted with dir on the sub-rows ya <= y < yb. */
static struct sedge sedge_of(struct fix_point top, struct fix_point bottom, int32_t ya, int32_t yb,
			     int32_t dir)
{
	return (struct sedge){ ya >> FIX_SHIFT, ((yb - 1) >> FIX_SHIFT) + 1, top.x, top.y,
			       bottom.x - top.x, bottom.y - top.y, dir, ya, yb, 0, false };
}

/* The edges of r reaching into rows row0 .. row1 - 1, each starting there at the earliest. */
static uint32_t ring_edges(const struct rings *r, struct sedge *e, int32_t row0, int32_t row1)
{
	const struct fix_point *v = r->pts;
	uint32_t n = 0;

	for (uint32_t c = 0; c < r->ncontours; v += r->counts[c], c++) {
		for (uint32_t i = 0; i < r->counts[c]; i++) {
			struct fix_point a = v[i], b = v[i + 1 < r->counts[c] ? i + 1 : 0];
			struct sedge s;

			if (a.y == b.y)
				continue;
			s = a.y < b.y ? sedge_of(a, b, a.y, b.y, 1) : sedge_of(b, a, b.y, a.y, -1);
			if (s.row_end <= row0 || s.row >= row1)
				continue;
			s.row = s.row > row0 ? s.row : row0;
			e[n++] = s;
		}
	}
	return n;
}

static void sample_rows(struct sampler *sm, const uint32_t *order, const uint32_t *starts,
			int32_t row0, int32_t row1, uint16_t *fine)
{
	uint32_t total = (uint32_t)(sm->pt.rows * sm->pt.cols);

	for (int32_t y = row0; y < row1; y++) {
		uint32_t keep = 0;

		for (uint32_t k = starts[y - row0]; k < starts[y - row0 + 1]; k++)
			sm->act[sm->na++] = order[k];
		sm->xmin = INT32_MAX, sm->xmax = INT32_MIN;
		if (sm->mode == RASTER_AA_ADAPTIVE)
			adaptive_row(sm, fine, y);
		else
			sample_row(sm, y), emit_row(sm, y, total);
		for (uint32_t i = 0; i < sm->na; i++)
			if (sm->e[sm->act[i]].row_end > y + 1)
				sm->act[keep++] = sm->act[i];
		sm->na = keep;
	}
}

int fill_super_reserve(struct raster_ctx *ctx, uint32_t npts, int32_t nrows, int32_t width)
{
	if (raster_buf_reserve(&ctx->edges, npts * sizeof(struct sedge)) ||
	    raster_buf_reserve(&ctx->order, (3 * (size_t)npts + (size_t)nrows + 1) *
				sizeof(uint32_t)) ||
	    raster_buf_reserve_zeroed(&ctx->scan, 2 * (size_t)width * sizeof(uint16_t)))
		return raster_mem_error(&ctx->mem);
	return 0;
}

/*
 * Samples the n edges in ctx->edges over rows row0 .. row1 - 1 of pixels
 * 0 .. width - 1, fill_super_reserve having made room for them.
 */
static void sample_edges(struct raster_ctx *ctx, uint32_t n, int32_t row0, int32_t row1,
			 size_t width, const struct paint *p, enum raster_aa aa, uint32_t seed)
{
	struct sampler sm = {
		.p = p, .mode = aa, .pt = pattern_of(aa, seed), .e = ctx->edges.data,
		.count = ctx->scan.data,
	};
	uint32_t *order = ctx->order.data, *starts = order + 3 * (size_t)n;

	sm.act = order + n;
	sm.tmp = order + 2 * (size_t)n;
	scan_order(order, starts, sm.e, sizeof(*sm.e), n, row0, row1 - row0);
	sample_rows(&sm, order, starts, row0, row1, sm.count + width);
}

int fill_super_rows(struct raster_ctx *ctx, const struct rings *r, const struct paint *p,
		    enum raster_aa aa, uint32_t seed, int32_t y0, int32_t y1)
{
	int32_t row0 = r->min.y >> FIX_SHIFT;
	int32_t row1 = ((r->max.y - 1) >> FIX_SHIFT) + 1;

	row0 = row0 > y0 ? row0 : y0;
	row1 = row1 < y1 ? row1 : y1;
	if (row0 >= row1)
		return 0;

	int err = fill_super_reserve(ctx, r->npts, row1 - row0, r->box.x1);

	if (err)
		return err;
	sample_edges(ctx, ring_edges(r, ctx->edges.data, row0, row1), row0, row1,
		     (size_t)r->box.x1, p, aa, seed);
	return 0;
}

int fill_super(struct raster_ctx *ctx, const struct rings *r, const struct paint *p,
	       enum raster_aa aa, uint32_t seed)
{
	return fill_super_rows(ctx, r, p, aa, seed, INT32_MIN, INT32_MAX);
}

int fill_super_parts(struct raster_ctx *ctx, const struct parts *pt, const struct paint *p,
		     enum raster_aa aa, uint32_t seed)
{
	int32_t row0 = pt->min.y >> FIX_SHIFT, row1 = ((pt->max.y - 1) >> FIX_SHIFT) + 1;
	int err = fill_super_reserve(ctx, pt->n, row1 - row0, pt->box.x1);

	if (err)
		return err;

	struct sedge *e = ctx->edges.data;

	for (uint32_t i = 0; i < pt->n; i++) {
		const struct edge_part *a = &pt->e[i];

		e[i] = sedge_of(a->top, a->bottom, a->y0, a->y1, a->dir);
	}
	sample_edges(ctx, pt->n, row0, row1, (size_t)pt->box.x1, p, aa, seed);
	return 0;
}
