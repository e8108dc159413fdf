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
 * Antialiased, the trapezoids' triangles, all of positive area, become one
 * nonzero shape of 3-point rings for the aa mode's fill: triangles that
 * share an edge share its rounded points, so their coverages sum exactly;
 * only where a corner of one lies on another's edge may rounding leave a
 * sliver of half a fixed-point unit.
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
			blend_span(paint_row(p, y) + l.x, r.x - l.x, p->color);
		scan_edge_step(&l);
		scan_edge_step(&r);
	}
}

/* Appends tri's rounded ring unless rounding left it without area; returns its points. */
static uint32_t tri_ring(struct fix_point *out, const struct raster_triangle *t, struct rings *r)
{
	struct fix_point a = { (int32_t)lrint(t->a.x), (int32_t)lrint(t->a.y) };
	struct fix_point b = { (int32_t)lrint(t->b.x), (int32_t)lrint(t->b.y) };
	struct fix_point c = { (int32_t)lrint(t->c.x), (int32_t)lrint(t->c.y) };
	int64_t area = (int64_t)(b.x - a.x) * (c.y - a.y) - (int64_t)(b.y - a.y) * (c.x - a.x);

	if (area <= 0)
		return 0;
	out[0] = a, out[1] = b, out[2] = c;
	for (int i = 0; i < 3; i++) {
		r->min.x = out[i].x < r->min.x ? out[i].x : r->min.x;
		r->min.y = out[i].y < r->min.y ? out[i].y : r->min.y;
		r->max.x = out[i].x > r->max.x ? out[i].x : r->max.x;
		r->max.y = out[i].y > r->max.y ? out[i].y : r->max.y;
	}
	return 3;
}

/* The trapezoids' triangles as rings in ctx, for the antialiased fills. */
static int tri_rings(struct raster_ctx *ctx, const struct rings *in, const struct tess_trap *traps,
		     size_t n, struct rings *out)
{
	if (2 * n > UINT32_MAX / 3 ||
	    raster_buf_reserve(&ctx->tess_out, (6 * n + 1) * sizeof(struct fix_point)) ||
	    raster_buf_reserve(&ctx->tess_counts, (2 * n + 1) * sizeof(uint32_t)))
		return raster_mem_error(&ctx->mem);

	struct fix_point *pts = ctx->tess_out.data;
	uint32_t *counts = ctx->tess_counts.data;

	*out = (struct rings){ .pts = pts, .counts = counts, .shift = in->shift, .box = in->box,
			       .min = { INT32_MAX, INT32_MAX }, .max = { INT32_MIN, INT32_MIN } };
	for (size_t i = 0; i < n; i++) {
		struct raster_triangle t[2];
		unsigned k = tess_trap_triangles(ctx->tess_edges.data, &traps[i], 0, t);

		for (unsigned j = 0; j < k; j++) {
			uint32_t m = tri_ring(pts + out->npts, &t[j], out);

			if (m) {
				counts[out->ncontours++] = m;
				out->npts += m;
			}
		}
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

	struct rings tr;
	struct paint nonzero = *p;

	err = tri_rings(ctx, r, traps, n, &tr);
	if (err || !tr.ncontours)
		return err;
	nonzero.evenodd = false;
	if (aa == RASTER_AA_EXACT)
		return fill_exact(ctx, &tr, &nonzero);
	return fill_super(ctx, &tr, &nonzero, aa, seed);
}
