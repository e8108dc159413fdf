// SPDX-License-Identifier: MIT
/*
 * Paths of lines and Bézier curves flattened for the oracles, by halving:
 * a curve whose control points all lie within tol of its chord is within
 * tol of it (the curve lies in the control points' convex hull, and the
 * distance to a segment is a convex function, largest at a corner of the
 * hull); any other curve is split at t = 1/2 by de Casteljau's construction
 * and each half flattened the same way.
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>

#include "oracle.h"

/* Halvings at most: 2^-60 of a curve is far below any tolerance asked. */
#define MAX_DEPTH 60

struct out {
	struct oracle_pt *pts;
	uint32_t *counts;
	size_t npts, cap;
	uint32_t ncontours, cap_counts;
	int err;
};

static void push(struct out *o, struct oracle_pt p)
{
	if (o->err)
		return;
	if (o->npts == o->cap) {
		size_t cap = o->cap ? 2 * o->cap : 256;
		struct oracle_pt *n = realloc(o->pts, cap * sizeof(*n));

		if (!n) {
			o->err = -ENOMEM;
			return;
		}
		o->pts = n, o->cap = cap;
	}
	o->pts[o->npts++] = p;
	o->counts[o->ncontours - 1]++;
}

static int start_contour(struct out *o)
{
	if (o->ncontours == o->cap_counts) {
		uint32_t cap = o->cap_counts ? 2 * o->cap_counts : 16;
		uint32_t *n = realloc(o->counts, cap * sizeof(*n));

		if (!n)
			return -ENOMEM;
		o->counts = n, o->cap_counts = cap;
	}
	o->counts[o->ncontours++] = 0;
	return 0;
}

/* Distance from p to the segment a b. */
static double seg_dist(struct oracle_pt p, struct oracle_pt a, struct oracle_pt b)
{
	double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
	double t = l2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / l2 : 0;

	t = t < 0 ? 0 : t > 1 ? 1 : t;
	return hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

static struct oracle_pt mid(struct oracle_pt a, struct oracle_pt b)
{
	return (struct oracle_pt){(a.x + b.x) / 2, (a.y + b.y) / 2};
}

/* The curve of n + 1 control points c (n = 2 or 3) after c[0], within tol. */
static void curve(struct out *o, const struct oracle_pt *c, int n, double tol, int depth)
{
	bool flat = true;

	for (int i = 1; i < n; i++)
		flat = flat && seg_dist(c[i], c[0], c[n]) <= tol;
	if (flat || depth >= MAX_DEPTH) {
		push(o, c[n]);
		return;
	}

	/* de Casteljau at 1/2: the rows of midpoints */
	struct oracle_pt r[4][4];

	for (int i = 0; i <= n; i++)
		r[0][i] = c[i];
	for (int k = 1; k <= n; k++)
		for (int i = 0; i + k <= n; i++)
			r[k][i] = mid(r[k - 1][i], r[k - 1][i + 1]);

	struct oracle_pt left[4], right[4];

	for (int k = 0; k <= n; k++) {
		left[k] = r[k][0];
		right[k] = r[n - k][k];
	}
	curve(o, left, n, tol, depth + 1);
	curve(o, right, n, tol, depth + 1);
}

int oracle_flatten(const uint8_t *ops, uint32_t nops, const struct oracle_pt *pts, uint32_t npts,
		   double tol, struct oracle_poly *poly)
{
	struct out o = {0};
	struct oracle_pt c[4] = {{0, 0}};
	uint32_t k = 0;

	if (!poly || !(tol > 0) || (nops && (!ops || ops[0] != ORACLE_MOVE)))
		return -EINVAL;
	for (uint32_t i = 0; i < nops && !o.err; i++) {
		int n = ops[i] == ORACLE_MOVE || ops[i] == ORACLE_LINE ? 1
			: ops[i] == ORACLE_QUAD				? 2
			: ops[i] == ORACLE_CUBIC			? 3
									: -1;

		if (n < 0 || k + (uint32_t)n > npts) {
			o.err = -EINVAL;
			break;
		}
		for (int j = 1; j <= n; j++)
			c[j] = pts[k++];
		if (ops[i] == ORACLE_MOVE) {
			o.err = start_contour(&o);
			push(&o, c[1]);
		} else if (n == 1) {
			push(&o, c[1]);
		} else {
			curve(&o, c, n, tol, 0);
		}
		c[0] = c[n];
	}
	if (!o.err && k != npts)
		o.err = -EINVAL;
	if (o.err) {
		free(o.pts);
		free(o.counts);
		return o.err;
	}
	*poly = (struct oracle_poly){o.pts, o.counts, o.ncontours, o.npts};
	return 0;
}

void oracle_poly_free(struct oracle_poly *poly)
{
	free(poly->pts);
	free(poly->counts);
	*poly = (struct oracle_poly){0};
}
