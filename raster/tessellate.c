/* SPDX-License-Identifier: MIT */
/*
 * raster_tessellate: the input checked, scaled by a power of two so that
 * its largest coordinate lies in [1/2, 1) (exact, and no product of
 * differences can overflow or lose everything to underflow), swept into
 * trapezoids, and each trapezoid split into its two triangles, scaled back.
 */
#include <errno.h>
#include <math.h>

#include "tessellate.h"

/* The exponent e of the largest |coordinate|, which lies in [2^(e-1), 2^e). */
static int scale_exponent(const struct raster_point *pts, size_t n)
{
	double m = 0;
	int e = 0;

	for (size_t i = 0; i < n; i++)
		m = fmax(m, fmax(fabs(pts[i].x), fabs(pts[i].y)));
	frexp(m, &e);
	return e;
}

/* The non-horizontal edges of the contours, scaled by 2^-exp; how many. */
static uint32_t build_edges(struct tess_edge *e, const struct raster_point *pts,
			    const uint32_t *counts, uint32_t ncontours, int exp)
{
	uint32_t n = 0;

	for (uint32_t c = 0; c < ncontours; pts += counts[c], c++) {
		for (uint32_t i = 0; counts[c] >= 3 && i < counts[c]; i++) {
			struct raster_point a = pts[i], b = pts[i + 1 < counts[c] ? i + 1 : 0];

			n += tess_edge_set(&e[n], ldexp(a.x, -exp), ldexp(a.y, -exp),
					   ldexp(b.x, -exp), ldexp(b.y, -exp));
		}
	}
	return n;
}

static int check_input(const struct raster_ctx *ctx, const struct raster_point *pts,
		       const uint32_t *counts, uint32_t ncontours, enum raster_fill_rule rule,
		       const struct raster_triangle **tris, const size_t *count, size_t *total)
{
	*total = 0;
	if (!ctx || !tris || !count || (ncontours && !counts) ||
	    (unsigned)rule >= RASTER_FILL_COUNT)
		return -EINVAL;
	for (uint32_t i = 0; i < ncontours; i++)
		*total += counts[i];
	if (*total && !pts)
		return -EINVAL;
	for (size_t i = 0; i < *total; i++) {
		if (!isfinite(pts[i].x) || !isfinite(pts[i].y))
			return -EINVAL;
	}
	return 0;
}

int raster_tessellate(struct raster_ctx *ctx, const struct raster_point *pts,
		      const uint32_t *counts, uint32_t ncontours, enum raster_fill_rule rule,
		      const struct raster_triangle **tris, size_t *count)
{
	size_t total, ntraps;
	int err = check_input(ctx, pts, counts, ncontours, rule, tris, count, &total);

	if (err)
		return err;
	*tris = NULL;
	*count = 0;
	if (total > UINT32_MAX / 2 ||
	    raster_buf_reserve(&ctx->tess_edges, (total ? total : 1) * sizeof(struct tess_edge)))
		return raster_mem_error(&ctx->mem);

	int exp = scale_exponent(pts, total);
	uint32_t n = build_edges(ctx->tess_edges.data, pts, counts, ncontours, exp);
	const struct tess_trap *traps;

	err = tess_sweep(ctx, n, rule == RASTER_FILL_EVEN_ODD, &traps, &ntraps);
	if (err)
		return err;
	if (raster_buf_reserve(&ctx->tess_out, (2 * ntraps + 1) * sizeof(struct raster_triangle)))
		return raster_mem_error(&ctx->mem);

	struct raster_triangle *out = ctx->tess_out.data;
	size_t m = 0;

	for (size_t i = 0; i < ntraps; i++)
		m += tess_trap_triangles(ctx->tess_edges.data, &traps[i], exp, out + m);
	*tris = out;
	*count = m;
	return 0;
}
