// SPDX-License-Identifier: MIT
/* Sutherland-Hodgman clipping to a box, with exact intersections. */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "bigint.h"
#include "clip.h"

/* Up to this magnitude the double formula is within 2^-25 px. */
#define CLIP_DOUBLE_MAX 67108864.0

struct clip_box oracle_guard_box(int w, int h)
{
	return (struct clip_box){-1, -1, w + 1.0, h + 1.0};
}

void oracle_poly_init(struct clip_poly *p)
{
	memset(p, 0, sizeof(*p));
}

void oracle_poly_finish(struct clip_poly *p)
{
	free(p->pts);
	free(p->counts);
	oracle_poly_init(p);
}

static int grow(void **buf, size_t *cap, size_t want, size_t elem)
{
	if (want <= *cap)
		return 0;
	size_t cap2 = *cap ? *cap : 64;
	while (cap2 < want)
		cap2 *= 2;
	void *p = realloc(*buf, cap2 * elem);
	if (!p)
		return -ENOMEM;
	*buf = p;
	*cap = cap2;
	return 0;
}

int oracle_poly_check(const struct oracle_pt *pts, const uint32_t *counts, uint32_t ncontours)
{
	size_t n = 0;

	if (ncontours && (!pts || !counts))
		return -EINVAL;
	for (uint32_t i = 0; i < ncontours; i++)
		n += counts[i];
	for (size_t i = 0; i < n; i++) {
		if (!isfinite(pts[i].x) || !isfinite(pts[i].y))
			return -EINVAL;
	}
	return 0;
}

/* The exact value of v0 + (c - u0)(v1 - v0)/(u1 - u0), rounded. */
static double cross_exact(const double in[5])
{
	struct big b[5], num, den, t;
	int exp[5], emin = 0;
	bool any = false;

	for (int i = 0; i < 5; i++) {
		big_from_double(&b[i], &exp[i], in[i]);
		if (b[i].n > 0 && (!any || exp[i] < emin))
			emin = exp[i];
		any |= b[i].n > 0;
	}
	for (int i = 0; i < 5; i++)
		big_shl(&b[i], &b[i], (unsigned)(exp[i] - emin));
	/* in = {u0, v0, u1, v1, c} */
	big_sub(&den, &b[2], &b[0]);
	big_mul(&num, &b[1], &den);
	big_sub(&t, &b[4], &b[0]);
	big_sub(&b[3], &b[3], &b[1]);
	big_mul(&t, &t, &b[3]);
	big_add(&num, &num, &t);
	return big_ratio_to_double(&num, &den, emin);
}

double oracle_clip_cross(double u0, double v0, double u1, double v1, double c)
{
	if (u0 > u1 || (u0 == u1 && v0 > v1))
		return oracle_clip_cross(u1, v1, u0, v0, c);

	double in[5] = {u0, v0, u1, v1, c};
	bool small = true;
	for (int i = 0; i < 5; i++)
		small &= fabs(in[i]) <= CLIP_DOUBLE_MAX;
	if (!small)
		return cross_exact(in);

	double v = v0 + (c - u0) * (v1 - v0) / (u1 - u0);
	double lo = fmin(v0, v1), hi = fmax(v0, v1);
	return fmin(fmax(v, lo), hi);
}

/* One side of the box: keep points with sign * (coord - c) <= 0. */
struct side {
	int axis; /* 0: x, 1: y */
	double sign, c;
};

static double coord(struct oracle_pt p, int axis)
{
	return axis ? p.y : p.x;
}

static bool inside(struct oracle_pt p, struct side s)
{
	return s.sign * (coord(p, s.axis) - s.c) <= 0;
}

static struct oracle_pt crossing(struct oracle_pt a, struct oracle_pt b, struct side s)
{
	struct oracle_pt r;

	if (s.axis) {
		r.y = s.c;
		r.x = oracle_clip_cross(a.y, a.x, b.y, b.x, s.c);
	} else {
		r.x = s.c;
		r.y = oracle_clip_cross(a.x, a.y, b.x, b.y, s.c);
	}
	return r;
}

/* Clip in[0 .. n) against one side into out (room for 2n); returns the new count. */
static size_t clip_side(struct oracle_pt *out, const struct oracle_pt *in, size_t n, struct side s)
{
	size_t m = 0;

	for (size_t i = 0; i < n; i++) {
		struct oracle_pt prev = in[i ? i - 1 : n - 1], cur = in[i];
		bool pin = inside(prev, s), cin = inside(cur, s);
		if (pin != cin)
			out[m++] = crossing(prev, cur, s);
		if (cin)
			out[m++] = cur;
	}
	return m;
}

struct clip_scratch {
	struct oracle_pt *a, *b;
	size_t cap_a, cap_b;
};

/* Clip one contour through the four sides; the result is left in sc->a. */
static int clip_contour(struct clip_scratch *sc, const struct oracle_pt *pts, size_t n,
			struct clip_box box, size_t *out_n)
{
	const struct side sides[4] = {
		{0, -1, box.x0},
		{0, 1, box.x1},
		{1, -1, box.y0},
		{1, 1, box.y1},
	};

	if (grow((void **)&sc->a, &sc->cap_a, n, sizeof(*sc->a)))
		return -ENOMEM;
	memcpy(sc->a, pts, n * sizeof(*pts));
	for (int i = 0; i < 4 && n > 0; i++) {
		if (grow((void **)&sc->b, &sc->cap_b, 2 * n, sizeof(*sc->b)))
			return -ENOMEM;
		n = clip_side(sc->b, sc->a, n, sides[i]);
		struct oracle_pt *t = sc->a;
		size_t tc = sc->cap_a;
		sc->a = sc->b;
		sc->cap_a = sc->cap_b;
		sc->b = t;
		sc->cap_b = tc;
	}
	*out_n = n;
	return 0;
}

static int append(struct clip_poly *p, const struct oracle_pt *pts, size_t n)
{
	if (grow((void **)&p->pts, &p->cap_pts, p->npts + n, sizeof(*p->pts)) ||
	    grow((void **)&p->counts, &p->cap_counts, p->ncontours + 1, sizeof(*p->counts)))
		return -ENOMEM;
	memcpy(p->pts + p->npts, pts, n * sizeof(*pts));
	p->npts += n;
	p->counts[p->ncontours++] = (uint32_t)n;
	return 0;
}

/* -1: disjoint from the box, 1: inside it, 0: crosses its sides. */
static int locate(const struct oracle_pt *pts, size_t n, struct clip_box box)
{
	struct clip_box bb = {pts[0].x, pts[0].y, pts[0].x, pts[0].y};

	for (size_t i = 1; i < n; i++) {
		bb.x0 = fmin(bb.x0, pts[i].x);
		bb.x1 = fmax(bb.x1, pts[i].x);
		bb.y0 = fmin(bb.y0, pts[i].y);
		bb.y1 = fmax(bb.y1, pts[i].y);
	}
	if (bb.x1 < box.x0 || bb.x0 > box.x1 || bb.y1 < box.y0 || bb.y0 > box.y1)
		return -1;
	if (bb.x0 >= box.x0 && bb.x1 <= box.x1 && bb.y0 >= box.y0 && bb.y1 <= box.y1)
		return 1;
	return 0;
}

static int clip_one(struct clip_poly *out, struct clip_scratch *sc, const struct oracle_pt *pts,
		    size_t n, struct clip_box box)
{
	int where = locate(pts, n, box);

	if (where < 0)
		return 0;
	if (where > 0)
		return append(out, pts, n);
	int err = clip_contour(sc, pts, n, box, &n);
	if (err || n < 3)
		return err;
	return append(out, sc->a, n);
}

int oracle_clip_to_box(struct clip_poly *out, const struct oracle_pt *pts, const uint32_t *counts,
		       uint32_t ncontours, struct clip_box box)
{
	struct clip_scratch sc = {0};
	int err = 0;

	out->npts = out->ncontours = 0;
	for (uint32_t i = 0; i < ncontours && !err; i++) {
		if (counts[i] >= 3)
			err = clip_one(out, &sc, pts, counts[i], box);
		pts += counts[i];
	}
	free(sc.a);
	free(sc.b);
	return err;
}
