/* SPDX-License-Identifier: MIT */
/*
 * The fill method RASTER_METHOD_TESSELLATE: the clamped fixed-point rings
 * (exact in double) are swept into trapezoids.
 *
 * Aliased, each trapezoid's sample rows are filled between its left and
 * right ring edges, stepped with the scan_edge arithmetic of the scanline
 * fill: every pixel centre gets the same integer inside/outside decision,
 * so the pixels are the scanline fill's (the trapezoids of a row, between
 * consecutive edges that pass the rule, make up its spans).
 *
 * Antialiased, each trapezoid gives the aa mode's fill its left ring edge
 * over its rows, counted +1, and its right one, counted -1 (struct
 * edge_part), rather than triangles whose corners are rounded off the
 * edges. The supersampling fills compute a part's crossings from its whole
 * edge, as for the ring, so they decide every sample exactly as the
 * scanline fill does and set its pixels. The exact fill walks a part along
 * its whole edge's row-boundary xs and cuts it only where a trapezoid
 * begins or ends, at a y rounded up to its cells and an x rounded as the
 * walk rounds it, shared by the parts that meet there: each cut lies within
 * a cell unit of the edge. The parts bound winding numbers 0 and 1 only, so
 * no cell needs the overlap computation, and pixels where the scanline fill
 * keeps a summed coverage (too many edges meet in them) come out exact.
 */
#include <math.h>

#include "blend.h"
#include "tessellate.h"

/* The edges of the rings; how many are not horizontal. */
static uint32_t ring_edges(const struct rings *r, struct tess_edge *e)
{
	const struct fix_point *v = r->pts;
	uint32_t n = 0;

	for (uint32_t c = 0; c < r->ncontours; v += r->counts[c], c++) {
		for (uint32_t i = 0; i < r->counts[c]; i++) {
			struct fix_point a = v[i], b = v[i + 1 < r->counts[c] ? i + 1 : 0];

			n += tess_edge_set(&e[n], a.x, a.y, b.x, b.y);
		}
	}
	return n;
}

/* The first sample row at or below y (24.8): centres 256 r + 128 >= y. */
static int32_t first_row(double y)
{
	return (int32_t)ceil((y - FIX_ONE / 2) / FIX_ONE);
}

static bool edge_rows(struct scan_edge *se, const struct tess_edge *e, int32_t row)
{
	struct fix_point a = { (int32_t)e->x0, (int32_t)e->y0 };
	struct fix_point b = { (int32_t)e->x1, (int32_t)e->y1 };

	if (!scan_edge_init(se, a, b))
		return false;
	scan_edge_skip(se, row - se->row);
	return true;
}

/* The centres of t's rows, y0 <= centre < y1, between its edges. */
static void fill_trap(const struct paint *p, const struct tess_edge *e, const struct tess_trap *t)
{
	int32_t y = first_row(t->y0), y1 = first_row(t->y1);
	struct scan_edge l, r;

	if (y >= y1 || !edge_rows(&l, &e[t->left], y) || !edge_rows(&r, &e[t->right], y))
		return;
	for (; y < y1; y++) {
		if (r.x > l.x)
			blend_op_span(paint_row(p, y) + l.x, r.x - l.x, p->color, 255, p->op);
		scan_edge_step(&l);
		scan_edge_step(&r);
	}
}

/*
 * A y of the sweep (exact in double at ring vertices, rounded at
 * crossings), within lo .. hi, in the rings' fixed point: rounded up, so
 * that a supersampling row at integer y lies in [part_y(y0), part_y(y1))
 * exactly when it lies in [y0, y1); the exact fill is as well served by
 * any rounding that both sides of a trapezoid and the one below share.
 */
static int32_t part_y(double y, double lo, double hi)
{
	return (int32_t)ceil(fmin(fmax(y, lo), hi));
}

static struct edge_part part_of(const struct tess_edge *e, int32_t y0, int32_t y1, int32_t dir)
{
	return (struct edge_part){ { (int32_t)e->x0, (int32_t)e->y0 },
				   { (int32_t)e->x1, (int32_t)e->y1 }, y0, y1, dir };
}

/*
 * The trapezoids' sides as parts in ctx: each its left edge counted +1 and
 * its right edge -1 over its rows, for the antialiased fills.
 */
static int trap_parts(struct raster_ctx *ctx, const struct rings *r, const struct tess_trap *traps,
		      size_t n, struct parts *out)
{
	const struct tess_edge *e = ctx->tess_edges.data;

	if (n > UINT32_MAX / 2 ||
	    raster_buf_reserve(&ctx->tess_out, (2 * n + 1) * sizeof(struct edge_part)))
		return raster_mem_error(&ctx->mem);

	struct edge_part *pt = ctx->tess_out.data;

	*out = (struct parts){ .e = pt, .shift = r->shift, .box = r->box, .min = r->min,
			       .max = r->max };
	for (size_t i = 0; i < n; i++) {
		const struct tess_edge *l = &e[traps[i].left], *rt = &e[traps[i].right];
		double lo = fmax(l->y0, rt->y0), hi = fmin(l->y1, rt->y1);
		int32_t y0 = part_y(traps[i].y0, lo, hi), y1 = part_y(traps[i].y1, lo, hi);

		if (y0 >= y1)
			continue;
		pt[out->n++] = part_of(l, y0, y1, 1);
		pt[out->n++] = part_of(rt, y0, y1, -1);
	}
	return 0;
}

int fill_tessellated(struct raster_ctx *ctx, const struct rings *r, const struct paint *p,
		     enum raster_aa aa, uint32_t seed)
{
	const struct tess_trap *traps;
	size_t n;

	if (raster_buf_reserve(&ctx->tess_edges, (size_t)r->npts * sizeof(struct tess_edge)))
		return raster_mem_error(&ctx->mem);

	int err = tess_sweep(ctx, ring_edges(r, ctx->tess_edges.data), p->evenodd, &traps, &n);

	if (err)
		return err;
	if (aa == RASTER_AA_NONE) {
		for (size_t i = 0; i < n; i++)
			fill_trap(p, ctx->tess_edges.data, &traps[i]);
		return 0;
	}

	struct parts pt;
	struct paint nonzero = *p;

	err = trap_parts(ctx, r, traps, n, &pt);
	if (err || !pt.n)
		return err;
	nonzero.evenodd = false;
	if (aa == RASTER_AA_EXACT)
		return fill_exact_parts(ctx, &pt, &nonzero);
	return fill_super_parts(ctx, &pt, &nonzero, aa, seed);
}
