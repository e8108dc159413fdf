// SPDX-License-Identifier: MIT
/*
 * The aliased polygon reference: winding number at every pixel centre, and
 * "ambiguous" where a centre is so close to an edge that snapping the
 * vertices to 1/256 px may move it to the other side.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "sample.h"

#define NEAR (1.0 / 256)

static double dist_to_segment(struct oracle_pt p, struct oracle_pt a, struct oracle_pt b)
{
	double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
	double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0;

	t = fmin(1, fmax(0, t));
	return hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

/* x-extent of the part of segment ab with |y - yc| <= NEAR. */
static void band_extent(struct oracle_pt a, struct oracle_pt b, double yc, double *lo, double *hi)
{
	if (a.y == b.y) {
		*lo = fmin(a.x, b.x);
		*hi = fmax(a.x, b.x);
		return;
	}
	double t0 = (yc - NEAR - a.y) / (b.y - a.y), t1 = (yc + NEAR - a.y) / (b.y - a.y);
	t0 = fmin(1, fmax(0, t0));
	t1 = fmin(1, fmax(0, t1));
	double xa = a.x + t0 * (b.x - a.x), xb = a.x + t1 * (b.x - a.x);
	*lo = fmin(xa, xb);
	*hi = fmax(xa, xb);
}

/* Mark the centres of row j that lie within NEAR of segment ab. */
static void mark_row(struct oracle_mask *m, struct oracle_pt a, struct oracle_pt b, int j)
{
	double yc = j + 0.5, lo, hi;

	band_extent(a, b, yc, &lo, &hi);
	int i0 = (int)fmax(0, floor(lo - NEAR - 0.5));
	int i1 = (int)fmin(m->w - 1, ceil(hi + NEAR - 0.5));
	for (int i = i0; i <= i1; i++) {
		struct oracle_pt c = {i + 0.5, yc};
		if (dist_to_segment(c, a, b) <= NEAR)
			m->v[(size_t)j * (size_t)m->w + (size_t)i] = ORACLE_AMBIGUOUS;
	}
}

static void mark_edge(struct oracle_mask *m, struct oracle_pt a, struct oracle_pt b)
{
	int j0 = (int)fmax(0, floor(fmin(a.y, b.y) - NEAR - 0.5));
	int j1 = (int)fmin(m->h - 1, ceil(fmax(a.y, b.y) + NEAR - 0.5));

	for (int j = j0; j <= j1; j++)
		mark_row(m, a, b, j);
}

static void mark_ambiguous(struct oracle_mask *m, const struct clip_poly *poly)
{
	const struct oracle_pt *c = poly->pts;

	for (size_t k = 0; k < poly->ncontours; c += poly->counts[k], k++) {
		for (uint32_t i = 0; i < poly->counts[k]; i++)
			mark_edge(m, c[i], c[(i + 1) % poly->counts[k]]);
	}
}

int oracle_centres(struct oracle_mask *m, const struct oracle_pt *pts, const uint32_t *counts,
		   uint32_t ncontours, enum oracle_rule rule)
{
	size_t npix;
	uint32_t *hits;
	struct clip_poly poly;
	int err;

	if (!m || (rule != ORACLE_NONZERO && rule != ORACLE_EVEN_ODD) ||
	    oracle_poly_check(pts, counts, ncontours))
		return -EINVAL;
	npix = (size_t)m->w * (size_t)m->h;
	hits = malloc(npix * sizeof(*hits));
	if (!hits)
		return -ENOMEM;
	oracle_poly_init(&poly);
	err = oracle_clip_to_box(&poly, pts, counts, ncontours, oracle_guard_box(m->w, m->h));
	if (!err)
		err = oracle_sample_counts(hits, m->w, m->h, &poly, rule, 1);
	if (!err) {
		for (size_t i = 0; i < npix; i++)
			m->v[i] = hits[i] ? ORACLE_IN : ORACLE_OUT;
		mark_ambiguous(m, &poly);
	}
	oracle_poly_finish(&poly);
	free(hits);
	return err;
}
