/* SPDX-License-Identifier: MIT */
/*
 * Exact coverage of one pixel where edges meet that may make three
 * winding numbers there (any but one run of consecutive edges that
 * fill_exact.c can vouch for): contours overlapping, a polygon crossing
 * itself, a contour looping or folding inside the pixel. Summed cover and
 * area give the integral of the winding number over the pixel, which is
 * the covered area only while the winding number takes at most two
 * adjacent values there (two overlapping squares would give 0.9 instead
 * of 0.7).
 *
 * Here the row's edge pieces are clamped into the pixel as in clip.c:
 * parts left of it become vertical at its left side, parts right of it are
 * dropped. The pixel is cut into horizontal strips at every endpoint and
 * every crossing of two pieces; inside a strip no pieces cross, so sorting
 * them once by x and sweeping the winding number gives the covered area as
 * a sum of exact trapezoids. Each strip's sort starts from the order of
 * the strip before, and each piece's slope is divided once: k pieces
 * crossing each other make about k^2 / 2 strips of k steps each.
 */
#include <stdlib.h>

#include "fill.h"

/*
 * Past this many pieces in the row, the pixel keeps its summed coverage:
 * resolving a pixel costs O(pieces in the row), and a polygon whose every
 * row holds thousands of crossing edges (random points) would otherwise
 * cost pixels x pieces, seconds of a one-threaded daemon for one request.
 */
#define MAX_ROW_PIECES 256
#define MAX_SEGS 24
#define MAX_LEFT 48
#define MAX_EVENTS (2 + 2 * (MAX_SEGS + MAX_LEFT) + MAX_SEGS * (MAX_SEGS - 1) / 2)

/* A piece inside the pixel, u and v in cell units from its corner, v0 < v1; du = du/dv. */
struct seg {
	double u0, v0, u1, v1;
	int dir;
	double du;
};

struct pixel {
	struct seg seg[MAX_SEGS];	/* crossing the inside */
	struct seg left[MAX_LEFT];	/* on the left side, u = 0 */
	uint32_t nseg, nleft;
	int base;		/* winding of the left pieces spanning the whole row */
	bool evenodd;
};

static bool add(struct seg *to, uint32_t *n, uint32_t max, struct seg s)
{
	if (s.v1 <= s.v0)
		return true;
	if (*n >= max)
		return false;
	s.du = (s.u1 - s.u0) / (s.v1 - s.v0);
	to[(*n)++] = s;
	return true;
}

/* Splits piece p at the pixel's sides into left, inside and right parts. */
static bool add_piece(struct pixel *px, const struct row_piece *p, double left)
{
	double xa = p->x0 - left, xb = p->x1 - left;
	double t[4] = { 0, 1, 1, 1 };
	int nt = 1;

	for (double side = 0; side <= CELL_ONE; side += CELL_ONE)
		if ((xa - side) * (xb - side) < 0)
			t[nt++] = (side - xa) / (xb - xa);
	t[nt] = 1;
	if (nt == 3 && t[1] > t[2]) {
		double s = t[1];

		t[1] = t[2], t[2] = s;
	}
	for (int i = 0; i < nt; i++) {
		double ua = xa + (xb - xa) * t[i], ub = xa + (xb - xa) * t[i + 1];
		double va = p->y0 + (p->y1 - p->y0) * t[i], vb = p->y0 + (p->y1 - p->y0) * t[i + 1];
		double um = (ua + ub) / 2;
		struct seg s = { ua, va, ub, vb, p->dir, 0 };

		if (um >= CELL_ONE)
			continue;
		if (um <= 0 && va <= 0 && vb >= CELL_ONE)
			px->base += p->dir;
		else if (um <= 0 && !add(px->left, &px->nleft, MAX_LEFT,
					 (struct seg){ 0, va, 0, vb, p->dir, 0 }))
			return false;
		if (um > 0 && !add(px->seg, &px->nseg, MAX_SEGS, s))
			return false;
	}
	return true;
}

static double u_at(const struct seg *s, double v)
{
	return s->u0 + s->du * (v - s->v0);
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* Insertion for the few events of most pixels, qsort for the crossings of many pieces. */
static void sort(double *v, uint32_t n)
{
	if (n > 32) {
		qsort(v, n, sizeof(*v), cmp_double);
		return;
	}
	for (uint32_t i = 1; i < n; i++) {
		double x = v[i];
		uint32_t j = i;

		for (; j > 0 && v[j - 1] > x; j--)
			v[j] = v[j - 1];
		v[j] = x;
	}
}

/* Collects strip boundaries: ends of all parts and crossings of inside parts. */
static uint32_t events(const struct pixel *px, double *ev)
{
	uint32_t n = 0;

	ev[n++] = 0;
	ev[n++] = CELL_ONE;
	for (uint32_t i = 0; i < px->nleft; i++)
		ev[n++] = px->left[i].v0, ev[n++] = px->left[i].v1;
	for (uint32_t i = 0; i < px->nseg; i++) {
		const struct seg *a = &px->seg[i];

		ev[n++] = a->v0, ev[n++] = a->v1;
		for (uint32_t j = 0; j < i; j++) {
			const struct seg *b = &px->seg[j];
			double lo = a->v0 > b->v0 ? a->v0 : b->v0, hi = a->v1 < b->v1 ? a->v1 : b->v1;
			double d0 = u_at(a, lo) - u_at(b, lo), d1 = u_at(a, hi) - u_at(b, hi);

			if (lo < hi && d0 * d1 < 0)
				ev[n++] = lo + (hi - lo) * d0 / (d0 - d1);
		}
	}
	sort(ev, n);
	return n;
}

/*
 * The inside pieces a strip crosses, in their order across it: kept from
 * strip to strip, since between two strips only the pieces that end,
 * begin or cross at the event between them move, so each strip's sort
 * starts from the order before and is nearly done.
 */
struct order {
	uint8_t at[MAX_SEGS];
	uint32_t n, members; /* members: a bit per piece in at */
};

/* Covered area of the strip [v0, v1], o left its order. */
static double strip_area(const struct pixel *px, double v0, double v1, struct order *o)
{
	double vm = (v0 + v1) / 2, um[MAX_SEGS];
	int w = px->base;
	uint32_t n = 0, now = 0;
	double area = 0, prev = 0;

	for (uint32_t i = 0; i < px->nleft; i++)
		w += px->left[i].v0 <= vm && vm < px->left[i].v1 ? px->left[i].dir : 0;
	for (uint32_t i = 0; i < px->nseg; i++)
		now |= (uint32_t)(px->seg[i].v0 <= vm && vm < px->seg[i].v1) << i;
	for (uint32_t i = 0; i < o->n; i++)
		if (now >> o->at[i] & 1)
			o->at[n++] = o->at[i];
	for (uint32_t i = 0; i < px->nseg; i++)
		if ((now & ~o->members) >> i & 1)
			o->at[n++] = (uint8_t)i;
	o->n = n;
	o->members = now;
	for (uint32_t i = 0; i < n; i++) {
		double u = u_at(&px->seg[o->at[i]], vm);
		uint8_t k = o->at[i];
		uint32_t j = i;

		for (; j > 0 && um[j - 1] > u; j--)
			um[j] = um[j - 1], o->at[j] = o->at[j - 1];
		um[j] = u, o->at[j] = k;
	}
	for (uint32_t i = 0; i <= n; i++) {
		const struct seg *sg = i < n ? &px->seg[o->at[i]] : NULL;
		double next = sg ? u_at(sg, v0) + u_at(sg, v1) : 2.0 * CELL_ONE;
		bool in = px->evenodd ? (w & 1) : w != 0;

		area += in ? (next - prev) / 2 * (v1 - v0) : 0;
		prev = next;
		w += sg ? sg->dir : 0;
	}
	return area;
}

int overlap_coverage(const struct row_piece *pc, uint32_t n, int32_t x, bool evenodd)
{
	struct pixel px;	/* only the counts need zeroing, not ~3 KiB of arrays */
	double ev[MAX_EVENTS], area = 0;
	int32_t left = x * CELL_ONE;

	if (n > MAX_ROW_PIECES)
		return -1;
	px.nseg = px.nleft = 0;
	px.base = 0;
	px.evenodd = evenodd;

	for (uint32_t i = 0; i < n; i++) {
		const struct row_piece *q = &pc[i];
		int32_t lo = q->x0 < q->x1 ? q->x0 : q->x1, hi = q->x0 < q->x1 ? q->x1 : q->x0;

		if (lo >= left + CELL_ONE)
			continue;
		if (hi <= left && q->y0 == 0 && q->y1 == CELL_ONE)
			px.base += q->dir;	/* the common case, without splitting */
		else if (!add_piece(&px, q, left))
			return -1;
	}

	uint32_t ne = events(&px, ev);
	struct order o = { .n = 0, .members = 0 };

	for (uint32_t i = 0; i + 1 < ne; i++)
		if (ev[i + 1] > ev[i])
			area += strip_area(&px, ev[i], ev[i + 1], &o);
	return (int)(area * 255 / (CELL_ONE * CELL_ONE) + 0.5);
}
