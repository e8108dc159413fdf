// SPDX-License-Identifier: MIT
/*
 * The aliased hairline reference, straight from the definition above
 * raster_draw_line in raster.h, in exact integer arithmetic: no stepping,
 * each visible column (or row) is one exact floor division.
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>

#include "bigint.h"
#include "oracle.h"

/* r = floor(256 v + 1/2) exactly. */
static void snap(struct big *r, double v)
{
	struct big half, den;
	int e;

	/* v = M 2^e, so 256 v + 1/2 = (M 2^(e+9) + 1) / 2 */
	big_from_double(r, &e, v);
	if (r->n == 0)
		return;
	if (e + 9 >= 0) {
		big_shl(r, r, (unsigned)(e + 9));
		big_from_i64(&half, 1);
		big_add(r, r, &half);
		big_from_i64(&den, 2);
	} else {
		/* (M + 2^-(e+9)) / 2^-(e+8) */
		big_pow2(&half, (unsigned)-(e + 9));
		big_add(r, r, &half);
		big_pow2(&den, (unsigned)-(e + 8));
	}
	big_divmod(r, &half, r, &den);
}

/* A line in major/minor coordinates; plot() maps them back to x and y. */
struct walk {
	struct big u0, v0, u1, v1; /* snapped endpoints, major axis u */
	struct big ulo, uhi;	   /* min and max of u0, u1 */
	int nu, nv;		   /* window extent along u and v */
	bool transpose;		   /* u is y */
};

static void plot(struct oracle_mask *m, const struct walk *wk, int64_t u, int64_t v)
{
	int64_t x = wk->transpose ? v : u, y = wk->transpose ? u : v;

	m->v[y * m->w + x] = ORACLE_IN;
}

/*
 * Column u: when min(U0,U1) <= C = 256 u + 128 <= max(U0,U1), the row is
 * floor(Vc / 256) with Vc = V0 + (C - U0)(V1 - V0)/(U1 - U0), that is
 * floor(num / den) with num = V0 (U1 - U0) + (C - U0)(V1 - V0) and
 * den = 256 (U1 - U0), both negated when U1 < U0 so that den > 0.
 */
static void walk_column(struct oracle_mask *m, const struct walk *wk, int64_t u,
			const struct big *du, const struct big *dv, const struct big *den)
{
	struct big c, num, t, lim, q, r;
	int64_t v;

	big_from_i64(&c, 256 * u + 128);
	if (big_cmp(&c, &wk->ulo) < 0 || big_cmp(&c, &wk->uhi) > 0)
		return;
	big_mul(&num, &wk->v0, du);
	big_sub(&t, &c, &wk->u0);
	big_mul(&t, &t, dv);
	big_add(&num, &num, &t);
	if (big_sign(du) < 0)
		big_neg(&num, &num);
	big_from_i64(&lim, wk->nv);
	big_mul(&lim, &lim, den);
	if (big_sign(&num) < 0 || big_cmp(&num, &lim) >= 0)
		return; /* the row is outside the window */
	big_divmod(&q, &r, &num, den);
	if (big_to_i64(&q, &v))
		plot(m, wk, u, v);
}

static void walk_line(struct oracle_mask *m, const struct walk *wk)
{
	struct big du, dv, den, k;

	big_sub(&du, &wk->u1, &wk->u0);
	big_sub(&dv, &wk->v1, &wk->v0);
	big_from_i64(&k, 256);
	big_mul(&den, &du, &k);
	den.neg = false;
	for (int64_t u = 0; u < wk->nu; u++)
		walk_column(m, wk, u, &du, &dv, &den);
}

int oracle_line(struct oracle_mask *m, struct oracle_pt a, struct oracle_pt b)
{
	struct big x0, y0, x1, y1, dx, dy;
	struct walk wk;

	if (!m || !isfinite(a.x) || !isfinite(a.y) || !isfinite(b.x) || !isfinite(b.y))
		return -EINVAL;
	snap(&x0, a.x);
	snap(&y0, a.y);
	snap(&x1, b.x);
	snap(&y1, b.y);
	if (big_cmp(&x0, &x1) == 0 && big_cmp(&y0, &y1) == 0)
		return 0;
	big_sub(&dx, &x1, &x0);
	big_sub(&dy, &y1, &y0);
	big_abs(&dx, &dx);
	big_abs(&dy, &dy);
	wk.transpose = big_cmp(&dx, &dy) < 0;
	wk.u0 = wk.transpose ? y0 : x0;
	wk.v0 = wk.transpose ? x0 : y0;
	wk.u1 = wk.transpose ? y1 : x1;
	wk.v1 = wk.transpose ? x1 : y1;
	bool swap = big_cmp(&wk.u0, &wk.u1) > 0;
	wk.ulo = swap ? wk.u1 : wk.u0;
	wk.uhi = swap ? wk.u0 : wk.u1;
	wk.nu = wk.transpose ? m->h : m->w;
	wk.nv = wk.transpose ? m->w : m->h;
	walk_line(m, &wk);
	return 0;
}
