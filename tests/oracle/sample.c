// SPDX-License-Identifier: MIT
/*
 * Stratified sampling by sample rows: the crossings of each row with the
 * polygon's edges are computed once, sorted and swept left to right, and
 * every run of inside samples is added to the pixels it spans.
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "sample.h"

/* A non-horizontal edge with y0 < y1; dir is +1 when drawn downwards. */
struct edge {
	double x0, y0, x1, y1;
	int dir;
};

struct crossing {
	double x;
	int dir;
};

struct sampler {
	const struct edge *edges; /* sorted by y0 */
	size_t nedges, next;	  /* next: first edge not yet activated */
	size_t *active;
	size_t nactive;
	struct crossing *xs;
	int32_t *full; /* w + 1 difference counts of whole pixels */
	int w, n;
	enum oracle_rule rule;
};

static int edge_cmp(const void *a, const void *b)
{
	const struct edge *p = a, *q = b;

	return (p->y0 > q->y0) - (p->y0 < q->y0);
}

static int crossing_cmp(const void *a, const void *b)
{
	const struct crossing *p = a, *q = b;

	return (p->x > q->x) - (p->x < q->x);
}

/* The non-horizontal edges of poly, sorted by their top; NULL on failure. */
static struct edge *edges_build(const struct clip_poly *poly, size_t *count)
{
	struct edge *e = malloc((poly->npts ? poly->npts : 1) * sizeof(*e));
	const struct oracle_pt *c = poly->pts;
	size_t m = 0;

	if (!e)
		return NULL;
	for (size_t k = 0; k < poly->ncontours; c += poly->counts[k], k++) {
		for (uint32_t i = 0; i < poly->counts[k]; i++) {
			struct oracle_pt a = c[i], b = c[(i + 1) % poly->counts[k]];
			if (a.y == b.y)
				continue;
			bool down = a.y < b.y;
			e[m++] = down ? (struct edge){a.x, a.y, b.x, b.y, 1}
				      : (struct edge){b.x, b.y, a.x, a.y, -1};
		}
	}
	qsort(e, m, sizeof(*e), edge_cmp);
	*count = m;
	return e;
}

/* Make the active list hold exactly the edges with y0 <= y < y1. */
static void activate(struct sampler *s, double y)
{
	size_t m = 0;

	for (size_t i = 0; i < s->nactive; i++) {
		if (s->edges[s->active[i]].y1 > y)
			s->active[m++] = s->active[i];
	}
	for (; s->next < s->nedges && s->edges[s->next].y0 <= y; s->next++) {
		if (s->edges[s->next].y1 > y)
			s->active[m++] = s->next;
	}
	s->nactive = m;
}

static bool passes(enum oracle_rule rule, int winding)
{
	return rule == ORACLE_EVEN_ODD ? (winding & 1) != 0 : winding != 0;
}

/* Add the samples with centres in [xa, xb) to the row's counts. */
static void add_run(struct sampler *s, uint32_t *row, double xa, double xb)
{
	double lim = (double)s->n * s->w;
	int64_t k0 = (int64_t)fmax(0, fmin(lim, ceil(s->n * xa - 0.5)));
	int64_t k1 = (int64_t)fmax(0, fmin(lim, ceil(s->n * xb - 0.5)));
	int64_t p0 = k0 / s->n, p1 = k1 / s->n;

	if (k1 <= k0)
		return;
	if (p0 == p1) {
		row[p0] += (uint32_t)(k1 - k0);
		return;
	}
	row[p0] += (uint32_t)(s->n * (p0 + 1) - k0);
	s->full[p0 + 1] += s->n;
	s->full[p1] -= s->n;
	if (p1 < s->w)
		row[p1] += (uint32_t)(k1 - s->n * p1);
}

static void sample_row(struct sampler *s, uint32_t *row, double y)
{
	int winding = 0;

	activate(s, y);
	size_t m = s->nactive;
	for (size_t i = 0; i < m; i++) {
		const struct edge *e = &s->edges[s->active[i]];
		s->xs[i].x = oracle_clip_cross(e->y0, e->x0, e->y1, e->x1, y);
		s->xs[i].dir = e->dir;
	}
	qsort(s->xs, m, sizeof(*s->xs), crossing_cmp);
	for (size_t i = 0; i + 1 < m; i++) {
		winding += s->xs[i].dir;
		if (passes(s->rule, winding))
			add_run(s, row, s->xs[i].x, s->xs[i + 1].x);
	}
}

static void pixel_row(struct sampler *s, uint32_t *row, int j)
{
	int32_t run = 0;

	memset(s->full, 0, sizeof(*s->full) * (size_t)(s->w + 1));
	for (int k = 0; k < s->n; k++)
		sample_row(s, row, j + (k + 0.5) / s->n);
	for (int i = 0; i < s->w; i++) {
		run += s->full[i];
		row[i] += (uint32_t)run;
	}
}

int oracle_sample_counts(uint32_t *counts, int w, int h, const struct clip_poly *poly,
			 enum oracle_rule rule, int n)
{
	struct sampler s = {.w = w, .n = n, .rule = rule};
	struct edge *edges = edges_build(poly, &s.nedges);
	int err = 0;

	memset(counts, 0, sizeof(*counts) * (size_t)w * (size_t)h);
	s.edges = edges;
	s.active = malloc((s.nedges + 1) * sizeof(*s.active));
	s.xs = malloc((s.nedges + 1) * sizeof(*s.xs));
	s.full = malloc(((size_t)w + 1) * sizeof(*s.full));
	if (!edges || !s.active || !s.xs || !s.full) {
		err = -ENOMEM;
		goto out;
	}
	int j0 = s.nedges ? (int)fmax(0, floor(edges[0].y0)) : h;
	for (int j = j0; j < h && (s.next < s.nedges || s.nactive); j++)
		pixel_row(&s, counts + (size_t)j * (size_t)w, j);
out:
	free(s.full);
	free(s.xs);
	free(s.active);
	free(edges);
	return err;
}

int oracle_sample(struct oracle_image *img, const struct oracle_pt *pts, const uint32_t *counts,
		  uint32_t ncontours, enum oracle_rule rule, int n)
{
	size_t npix;
	uint32_t *hits;
	struct clip_poly poly;
	int err;

	if (!img || n < 1 || n > 4096 || (rule != ORACLE_NONZERO && rule != ORACLE_EVEN_ODD) ||
	    oracle_poly_check(pts, counts, ncontours))
		return -EINVAL;
	npix = (size_t)img->w * (size_t)img->h;
	hits = malloc(npix * sizeof(*hits));
	if (!hits)
		return -ENOMEM;
	oracle_poly_init(&poly);
	err = oracle_clip_to_box(&poly, pts, counts, ncontours, oracle_guard_box(img->w, img->h));
	if (!err)
		err = oracle_sample_counts(hits, img->w, img->h, &poly, rule, n);
	for (size_t i = 0; i < npix && !err; i++)
		img->cov[i] = hits[i] / ((double)n * n);
	oracle_poly_finish(&poly);
	free(hits);
	return err;
}
