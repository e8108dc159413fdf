/* SPDX-License-Identifier: MIT */
/*
 * Exact area coverage of one convex ring, pixel by pixel in closed form.
 *
 * The ring's vertices cut its rows into pieces, horizontal bands inside
 * which one edge of the left chain and one of the right bound it; each
 * piece of a row is a trapezoid whose two edges span its height. For a
 * rectangle R of that piece's height and a pixel's width, R's part inside
 * the trapezoid is R less its parts beyond each edge, and those do not
 * meet (the edges do not cross inside the band), so
 *   area(R inside) = A_L(R) + A_R(R) - area(R),
 * where A_i(R) is the area of R on the inner side of edge i's line. That
 * holds for every rectangle of the row, not only those the edges meet:
 * where an edge's line misses R, A_i is area(R) or 0, and the formula
 * gives 0 outside and area(R) inside. A pixel's coverage is the sum over
 * the row's pieces (one, but in rows holding a vertex).
 *
 * A_i is the distribution function of the offset of a uniform point of R
 * from the line: with n the line's unit normal, R w = 1 wide and h high,
 * a = max(|nx|, |ny| h), b = min(..), the offset n . (p - centre) is a
 * X + b Y for X, Y uniform on [-1/2, 1/2], whose density is a trapezoid
 * from -k to k, k = (a + b) / 2, flat between -m and m, m = (a - b) / 2.
 * At t, the signed distance of R's centre inside the line,
 *   A_i / h - 1/2 = [ (c1 + k)^2 - (k - c3)^2 ] / (2 a b) + c2 / a,
 * c1, c2, c3 being t clamped to [-k, -m], [-m, m] and [m, k]: odd in t,
 * 0 at t = 0, 1/2 from t = k on. Where b is below a 2^-12 (0 for an
 * axis-aligned edge) the ramp is taken for linear, k = m = a / 2, off by
 * at most b / 8a (h 2^-15). Along a row t is linear in x, so a run of
 * pixels costs a few vector operations each: eight a step in float
 * where the CPU has AVX2 and FMA (t from its double value at the step's
 * first pixel, within 2^-20 px where it matters, |t| < 9), whatever the
 * pixels go to (SRC_OVER blended eight at a time, the other operators
 * four, A8 coverage), so that all of them take the same coverages; rows
 * of more pieces than those steps take, and CPUs without, four a step in
 * double (AVX2) or one by one (plain C), the same arithmetic, bit for
 * bit, with no fused multiply-adds in either.
 *
 * Each pixel's coverage comes from the ring, its row and its column alone
 * (in float, from where its step starts, within the 2^-20 px): rows drawn
 * in any order, or apart, give the same pixels of one ring. A clip makes
 * another ring, whose points on the clip's sides are snapped to the
 * fixed point; inside, its pixels are those of the whole ring within
 * that snapping. A row's pixels left of every left edge's columns and
 * right of every right edge's are outside; those right of every left
 * edge's and left of every right edge's are inside every piece and go as
 * one span.
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "blend.h"
#include "fill.h"
#include "fill_exact_convex.h"
#include "target.h"

/*
 * Rows that the closed form covers in at most this many pixels, eight a
 * step, have no span in between: the steps cost less than the span.
 */
#define SPAN_MIN 16

/* The closed form's constants for an edge and a piece's height h (the file's comment). */
struct ramp {
	double k, m, qs, ls;	/* qs = h / (2 a b), ls = h / a */
};

/* An edge of a chain, top to bottom. */
struct cvx_edge {
	double nx, ny, c;	/* inner unit normal and offset: nx x + ny y + c > 0 inside (px) */
	double xt, yt, dxdy;	/* its top end and its slope dx / dy (px) */
	double k0;		/* in a whole row y, the signed distance of pixel x's centre is nx x + k0 + ny y */
	double anx, any;	/* |nx|, |ny| */
	double inx, iny, q;	/* 1 / |nx|, 1 / |ny|, 1 / (2 |nx| |ny|): ramp_of's divisions, made once */
	struct ramp whole;	/* for a piece a whole row high */
	int32_t ytop, ybot;	/* fixed point */
};

/* An edge in a piece: the signed distance from pixel x's centre is nx x + t0. */
struct term {
	double nx, t0;
	struct ramp r;
};

/* A piece of a row: its two edges, and the columns each meets there (first, last). */
struct piece {
	struct term l, r;
	int32_t l0, l1, r0, r1;
};

/*
 * The columns of a row's np pieces: from the first a left edge meets (lo)
 * and the last (xl) to the first a right edge meets (xr) and the last (hi).
 */
static void piece_columns(const struct piece *pc, uint32_t np, int32_t *lo, int32_t *xl,
			  int32_t *xr, int32_t *hi)
{
	*lo = pc[0].l0, *xl = pc[0].l1, *xr = pc[0].r0, *hi = pc[0].r1;
	for (uint32_t k = 1; k < np; k++) {
		*lo = pc[k].l0 < *lo ? pc[k].l0 : *lo;
		*xl = pc[k].l1 > *xl ? pc[k].l1 : *xl;
		*xr = pc[k].r0 < *xr ? pc[k].r0 : *xr;
		*hi = pc[k].r1 > *hi ? pc[k].r1 : *hi;
	}
}

size_t fill_exact_convex_bytes(uint32_t npts)
{
	return (size_t)npts * sizeof(struct cvx_edge) + ((size_t)npts + 2) * sizeof(struct piece);
}

static inline double min2(double a, double b)
{
	return a < b ? a : b;
}

static inline double max2(double a, double b)
{
	return a > b ? a : b;
}

/* The shortest b, relative to a, kept: below it the ramp is taken for linear. */
#define RAMP_MIN_B 0x1p-12

/*
 * The ramp of e for a piece h high, without a division: a b = |nx| |ny| h
 * whichever of the two a is, so qs = h / (2 a b) is e's q, and ls = h / a
 * is the least of h / |nx| and 1 / |ny|.
 */
static inline struct ramp ramp_of(const struct cvx_edge *e, double h)
{
	double anyh = e->any * h;
	double a = max2(e->anx, anyh), b = min2(e->anx, anyh), ls = min2(h * e->inx, e->iny);

	if (b < a * RAMP_MIN_B)
		return (struct ramp){ a / 2, a / 2, 0, ls };
	return (struct ramp){ (a + b) / 2, (a - b) / 2, e->q, ls };
}

/* A_i / h - 1/2, times h, of the term e at pixel x: the file's formula. */
static inline double term_at(const struct term *e, double x)
{
	double t = e->nx * x + e->t0;
	double u1 = min2(max2(t, -e->r.k), -e->r.m) + e->r.k;
	double u3 = e->r.k - min2(max2(t, e->r.m), e->r.k);
	double c2 = min2(max2(t, -e->r.m), e->r.m);

	return e->r.qs * (u1 * u1 - u3 * u3) + e->r.ls * c2;
}

/* Coverage 0 .. 255 of an area in px, rounded to nearest. */
static inline uint32_t area_coverage(double a)
{
	return (uint32_t)min2(max2(a * 255 + 0.5, 0), 255);
}

/* The turn of the ring: +1 or -1, the sign of its first turn that is not straight on. */
static int ring_turn(const struct fix_point *v, uint32_t n)
{
	for (uint32_t i = 0; i < n; i++) {
		struct fix_point a = v[i], b = v[(i + 1) % n], c = v[(i + 2) % n];
		int64_t cross = (int64_t)(b.x - a.x) * (c.y - b.y) - (int64_t)(b.y - a.y) * (c.x - b.x);

		if (cross)
			return cross > 0 ? 1 : -1;
	}
	return 0;
}

/*
 * The edge a -> b (a.y != b.y) with the inner normal of a ring of turn s,
 * from its ends top first: the same bits whichever way the ring runs.
 */
static struct cvx_edge edge_of(struct fix_point a, struct fix_point b, int s, double unit)
{
	double dx = (double)b.x - a.x, dy = (double)b.y - a.y, inv = s / sqrt(dx * dx + dy * dy);
	double nx = -dy * inv, ny = dx * inv;
	struct fix_point t = a.y < b.y ? a : b, u = a.y < b.y ? b : a;
	struct cvx_edge e = {
		.nx = nx, .ny = ny, .c = -(nx * t.x + ny * t.y) * unit,
		.xt = t.x * unit, .yt = t.y * unit, .dxdy = (double)(u.x - t.x) / (u.y - t.y),
		.ytop = t.y, .ybot = u.y,
	};

	e.k0 = nx * 0.5 + ny * 0.5 + e.c;
	/* a.y != b.y: nx is not 0; ny is 0 on a vertical edge, whose ramp is linear */
	e.anx = fabs(nx);
	e.any = fabs(ny);
	e.inx = 1 / e.anx;
	e.iny = 1 / e.any;
	e.q = e.inx * e.iny / 2;
	e.whole = ramp_of(&e, 1);
	return e;
}

static void reverse(struct cvx_edge *e, uint32_t i, uint32_t j)
{
	for (; i + 1 < j; i++, j--) {
		struct cvx_edge t = e[i];

		e[i] = e[j - 1];
		e[j - 1] = t;
	}
}

/*
 * Orders a chain of n edges, a rotation of the ring's order (forward or
 * backward), top to bottom; whether they then join from min.y to max.y.
 */
static bool chain_order(struct cvx_edge *e, uint32_t n, bool backward, int32_t top, int32_t bottom)
{
	uint32_t first = 0;

	if (!n)
		return false;
	if (backward)
		reverse(e, 0, n);
	for (uint32_t i = 1; i < n; i++)
		first = e[i].ytop < e[first].ytop ? i : first;
	/* rotated left by first, unless it is first already */
	if (first) {
		reverse(e, 0, first);
		reverse(e, first, n);
		reverse(e, 0, n);
	}
	for (uint32_t i = 0; i + 1 < n; i++)
		if (e[i].ybot != e[i + 1].ytop)
			return false;
	return e[0].ytop == top && e[n - 1].ybot == bottom;
}

/*
 * The ring's edges that are not horizontal as its left chain (inner
 * normal to the right: at *l, *nl of them) and its right chain (at *r,
 * *nr), each top to bottom, into room for npts edges at e; unit: a pixel
 * in fixed point. In the ring's order a chain runs up or down as the ring
 * turns.
 */
static bool chains_of(const struct rings *rg, double unit, struct cvx_edge *e, struct cvx_edge **l,
		      uint32_t *nl, struct cvx_edge **r, uint32_t *nr)
{
	const struct fix_point *v = rg->pts;
	uint32_t n = rg->npts, left = 0;
	int s = ring_turn(v, n);

	if (!s)
		return false;
	for (uint32_t i = 0; i < n; i++)
		left += s * (v[i + 1 < n ? i + 1 : 0].y - v[i].y) < 0;
	*l = e;
	*r = e + left;
	*nl = *nr = 0;
	for (uint32_t i = 0; i < n; i++) {
		struct fix_point a = v[i], b = v[i + 1 < n ? i + 1 : 0];
		int64_t up = (int64_t)s * (b.y - a.y);

		if (up)
			*(up < 0 ? &(*l)[(*nl)++] : &(*r)[(*nr)++]) = edge_of(a, b, s, unit);
	}
	return chain_order(*l, *nl, s > 0, rg->min.y, rg->max.y) &&
	       chain_order(*r, *nr, s < 0, rg->min.y, rg->max.y);
}

/* x of e's line at y (px). */
static inline double edge_x(const struct cvx_edge *e, double y)
{
	return e->xt + (y - e->yt) * e->dxdy;
}

/*
 * e in the piece ya .. yb (fixed point) of row y, of centre ym (px), h
 * high; the columns it meets there at *c0, *c1.
 */
static inline struct term term_of(const struct cvx_edge *e, int32_t ya, int32_t yb, int32_t y, double ym,
			   double h, double unit, bool whole, int32_t *c0, int32_t *c1)
{
	double xa = edge_x(e, ya * unit), xb = edge_x(e, yb * unit);
	struct term t = { e->nx, e->k0 + e->ny * y, e->whole };

	if (!whole) {
		t.t0 = e->nx * 0.5 + e->ny * ym + e->c;
		t.r = ramp_of(e, h);
	}
	/* x >= 0 up to rounding: truncation is the floor */
	*c0 = (int32_t)min2(xa, xb);
	*c1 = (int32_t)max2(xa, xb);
	return t;
}

/*
 * Where a row's pixels go: pixels (a8 and f NULL), a8 coverage, both
 * indexed by absolute x, or f's fragments of row y; avx2: whether the CPU
 * has it.
 */
struct out {
	uint32_t *d;
	uint8_t *a8;
	const struct paint *p;
	const struct target_frags *f;
	int32_t y;
	bool avx2;
};

/*
 * How many rows ahead of the one drawn its pixels are asked for: a ring's
 * rows are a stride apart, which the CPU's own prefetch does not follow,
 * and a canvas may be larger than its caches.
 */
#define PREFETCH_ROWS 5

/*
 * The cache lines of a row's pixels d at columns xl and xr (px), taken
 * into first .. last (columns, as doubles: a row's loop converts them
 * once), and the line midway, where a row of a small shape between
 * its edges lies in a third line (the middle of a triangle of 20 px).
 * Inlined always: GCC (12, -O2) drops a call to it that it does not
 * inline, as a call without effects.
 */
__attribute__((always_inline)) static inline void prefetch_cols(const uint32_t *d, double xl,
							       double xr, double first,
							       double last)
{
	int32_t c0 = (int32_t)min2(max2(xl, first), last);
	int32_t c1 = (int32_t)max2(min2(xr, last), first);

	__builtin_prefetch(d + c0);
	__builtin_prefetch(d + c1);
	__builtin_prefetch(d + ((c0 + c1) >> 1));
}

/* prefetch_cols of row y's pixels d at edges l and r (their lines). */
__attribute__((always_inline)) static inline void prefetch_row(const uint32_t *d,
							      const struct cvx_edge *l,
							      const struct cvx_edge *r, int32_t y,
							      int32_t xbeg, int32_t xend)
{
	prefetch_cols(d, edge_x(l, y), edge_x(r, y + 1), xbeg, xend - 1);
}

/*
 * prefetch_row of rows y0 .. y1 - 1 where o's rows are pixels (a8 and
 * fragments are near at hand).
 */
__attribute__((always_inline)) static inline void prefetch_rows(const struct out *o,
							       const struct cvx_edge *l,
							       const struct cvx_edge *r, int32_t y0,
							       int32_t y1, struct raster_rect b)
{
	for (int32_t y = y0; !o->p->a8 && !o->f && y < y1; y++)
		prefetch_row(paint_row(o->p, y), l, r, y, b.x0, b.x1);
}

static inline void out_pixel(const struct out *o, int32_t x, uint32_t cov)
{
	if (cov && o->a8)
		o->a8[x] = (uint8_t)cov;
	else if (cov && o->f)
		target_frags_cover(o->f, o->y, x, 1, &cov);
	else if (cov)
		blend_op_pixel(o->d + x, o->p->color, cov, o->p->op);
}

/* Pixels x0 .. x1 (inclusive) of the row's np pieces at pc, one at a time. */
static void zone1(const struct piece *pc, uint32_t np, int32_t x0, int32_t x1, const struct out *o)
{
	for (int32_t x = x0; x <= x1; x++) {
		double a = 0;

		for (uint32_t k = 0; k < np; k++)
			a += term_at(&pc[k].l, x) + term_at(&pc[k].r, x);
		out_pixel(o, x, area_coverage(a));
	}
}

/*
 * The pieces of row y into pc, the chains' edges l and r from *li and *ri
 * on (moved on past those that end above it), unit as chains_of's; how
 * many, and their height in all at *h.
 */
static uint32_t row_pieces(const struct cvx_edge *l, const struct cvx_edge *r, uint32_t *li,
			   uint32_t *ri, int32_t y, const struct rings *rg, double unit,
			   struct piece *pc, double *h)
{
	int32_t one = 1 << rg->shift, top = y * one, bot = top + one;
	int32_t ya = top > rg->min.y ? top : rg->min.y;
	uint32_t np = 0;

	*h = 0;
	for (; ya < bot && ya < rg->max.y; np++) {
		const struct cvx_edge *el, *er;

		while (l[*li].ybot <= ya)
			++*li;
		while (r[*ri].ybot <= ya)
			++*ri;
		el = &l[*li];
		er = &r[*ri];

		int32_t yb = bot < el->ybot ? bot : el->ybot;

		yb = yb < er->ybot ? yb : er->ybot;

		bool whole = ya == top && yb == bot;
		double ym = (double)ya * unit / 2 + (double)yb * unit / 2, hp = (yb - ya) * unit;

		pc[np].l = term_of(el, ya, yb, y, ym, hp, unit, whole, &pc[np].l0, &pc[np].l1);
		pc[np].r = term_of(er, ya, yb, y, ym, hp, unit, whole, &pc[np].r0, &pc[np].r1);
		*h += hp;
		ya = yb;
	}
	return np;
}

static void row_draw(const struct piece *pc, uint32_t np, double h, int32_t y,
		     struct raster_rect b, struct out o);

#if defined(__x86_64__) || defined(__i386__)
/* A term's constants in every lane. */
struct vterm {
	__m256d nx, k, m, nk, nm, qs, ls;
};

__attribute__((target("avx2"))) static inline struct vterm vterm_of(double nx,
								    const struct ramp *r)
{
	return (struct vterm){ _mm256_set1_pd(nx), _mm256_set1_pd(r->k), _mm256_set1_pd(r->m),
			       _mm256_set1_pd(-r->k), _mm256_set1_pd(-r->m), _mm256_set1_pd(r->qs),
			       _mm256_set1_pd(r->ls) };
}

/* term_at of four pixels xv, t0 in every lane: the same operations in the same order. */
__attribute__((target("avx2"))) static inline __m256d vterm_at(const struct vterm *v, __m256d t0,
								__m256d xv)
{
	__m256d t = _mm256_add_pd(_mm256_mul_pd(v->nx, xv), t0);
	__m256d u1 = _mm256_add_pd(_mm256_min_pd(_mm256_max_pd(t, v->nk), v->nm), v->k);
	__m256d u3 = _mm256_sub_pd(v->k, _mm256_min_pd(_mm256_max_pd(t, v->m), v->k));
	__m256d c2 = _mm256_min_pd(_mm256_max_pd(t, v->nm), v->m);
	__m256d q = _mm256_sub_pd(_mm256_mul_pd(u1, u1), _mm256_mul_pd(u3, u3));

	return _mm256_add_pd(_mm256_mul_pd(v->qs, q), _mm256_mul_pd(v->ls, c2));
}

__attribute__((target("avx2"))) static inline __m256d term4(const struct term *e, __m256d xv)
{
	struct vterm v = vterm_of(e->nx, &e->r);

	return vterm_at(&v, _mm256_set1_pd(e->t0), xv);
}

/* area_coverage of four areas, in the low 32 bits of each. */
__attribute__((target("avx2"))) static inline blend_v4 coverage4(__m256d a)
{
	const __m256d zero = _mm256_setzero_pd();

	a = _mm256_add_pd(_mm256_mul_pd(a, _mm256_set1_pd(255)), _mm256_set1_pd(0.5));
	a = _mm256_min_pd(_mm256_max_pd(a, zero), _mm256_set1_pd(255));
	return (blend_v4)_mm256_cvttpd_epi32(a);
}

/* zone1, four pixels a step: their coverages blended four at a time under SRC_OVER. */
__attribute__((target("avx2"))) static void zone4(const struct piece *pc, uint32_t np,
						   int32_t x0, int32_t x1, const struct out *o)
{
	const __m256d lanes = _mm256_set_pd(3, 2, 1, 0), zero = _mm256_setzero_pd();
	const blend_v4 s = (blend_v4){ 0 } + o->p->color;
	bool four = o->d && o->p->op == RASTER_BLEND_SRC_OVER;

	for (int32_t x = x0; x <= x1; x += 4) {
		__m256d xv = _mm256_add_pd(_mm256_set1_pd((double)x), lanes), a = zero;
		int32_t n = x1 - x + 1 < 4 ? x1 - x + 1 : 4;
		blend_v4 cov;

		for (uint32_t k = 0; k < np; k++)
			a = _mm256_add_pd(a, _mm256_add_pd(term4(&pc[k].l, xv), term4(&pc[k].r, xv)));
		cov = coverage4(a);
		if (four && n == 4) {
			blend_cover4(o->d + x, cov | cov << 16, s);
		} else if (o->d && o->p->op != RASTER_BLEND_SRC_OVER) {
			blend_any_quad(o->d + x, cov, n, o->p->color, o->p->op);
		} else {
			for (int32_t i = 0; i < n; i++)
				out_pixel(o, x + i, cov[i]);
		}
	}
}

/*
 * A term's constants in every lane, in float, for the formula's odd form:
 * at s = |t|, A_i / h - 1/2 = ls min(s, m) + qs (b^2 - (k - c3)^2), of
 * t's sign. nxl: nx times the lane.
 */
struct fterm {
	__m256 nxl, nxq, k, m, qs, ls, b2;	/* nxq: nx times the lane's place in its half */
};

#define FLOAT_TARGET __attribute__((target("avx2,fma")))

FLOAT_TARGET static inline struct fterm fterm_of(double nx, const struct ramp *r)
{
	const __m256 lanes = _mm256_set_ps(7, 6, 5, 4, 3, 2, 1, 0);
	const __m256 quads = _mm256_set_ps(3, 2, 1, 0, 3, 2, 1, 0);
	double b = r->k - r->m;

	return (struct fterm){ _mm256_mul_ps(_mm256_set1_ps((float)nx), lanes),
			       _mm256_mul_ps(_mm256_set1_ps((float)nx), quads),
			       _mm256_set1_ps((float)r->k), _mm256_set1_ps((float)r->m),
			       _mm256_set1_ps((float)r->qs), _mm256_set1_ps((float)r->ls),
			       _mm256_set1_ps((float)(b * b)) };
}

/* term_at of eight pixels whose t are t, in float. */
FLOAT_TARGET __attribute__((always_inline)) static inline __m256 fterm_t(const struct fterm *v,
								       __m256 t)
{
	const __m256 sign = _mm256_set1_ps(-0.0f);
	__m256 a = _mm256_andnot_ps(sign, t);
	__m256 w = _mm256_sub_ps(v->k, _mm256_min_ps(_mm256_max_ps(a, v->m), v->k));
	__m256 g = _mm256_fmadd_ps(v->qs, _mm256_fnmadd_ps(w, w, v->b2),
				   _mm256_mul_ps(v->ls, _mm256_min_ps(a, v->m)));

	return _mm256_xor_ps(g, _mm256_and_ps(t, sign));
}

/* fterm_t of the eight pixels whose t are t0 + nx lane (lane 0 .. 7). */
FLOAT_TARGET __attribute__((always_inline)) static inline __m256 fterm_at(const struct fterm *v,
									double t0)
{
	return fterm_t(v, _mm256_add_ps(_mm256_set1_ps((float)t0), v->nxl));
}

/* fterm_t of four pixels whose t are t0 + nx lane, then four whose t are t1 + nx (lane - 4). */
FLOAT_TARGET __attribute__((always_inline)) static inline __m256 fterm_at2(const struct fterm *v,
									 double t0, double t1)
{
	return fterm_t(v, _mm256_add_ps(_mm256_set_m128(_mm_set1_ps((float)t1),
							_mm_set1_ps((float)t0)), v->nxq));
}

/* A whole-row edge of a row: its float constants, nx and t0 in double. */
struct fedge {
	struct fterm v;
	double nx, t0;
};

/* area_coverage of eight areas a, in float. */
FLOAT_TARGET __attribute__((always_inline)) static inline __m256i coverage8(__m256 a)
{
	a = _mm256_add_ps(_mm256_mul_ps(a, _mm256_set1_ps(255)), _mm256_set1_ps(0.5f));
	a = _mm256_min_ps(_mm256_max_ps(a, _mm256_setzero_ps()), _mm256_set1_ps(255));
	return _mm256_cvttps_epi32(a);
}

/*
 * SRC_OVER of the colour s onto the eight pixels v at the coverages of
 * their areas a; opaque: s is, so that c s has the coverage c for its
 * alpha (blend_mul of 255 and c is c) and the pixels' factor 255 - c needs
 * no wait for c s (the same pixels as blend_cover8).
 */
FLOAT_TARGET __attribute__((always_inline)) static inline __m256i over8(__m256 a, blend_w8 s,
								      __m256i v, bool opaque)
{
	__m256i cov = coverage8(a);
	blend_w16 c = (blend_w16)_mm256_or_si256(cov, _mm256_slli_epi32(cov, 16));

	if (opaque)
		return (__m256i)(blend_mul8(s, c) + blend_mul8((blend_w8)v, 255 - c));
	return (__m256i)blend_cover8((blend_w8)v, c, s);
}

/*
 * Where the float steps' pixels go, row by row: the row of pixels d
 * (NULL for the others), blended under op (SRC_OVER eight at a time, the
 * colour s in every lane), the row of a8 coverages, both indexed by
 * absolute x, or the fragments f of row y. Every sink takes the same
 * coverages, so that a fill onto pixels under any operator, its coverage
 * to a target's scratch and its fragments through the target agree bit
 * for bit.
 */
struct fsink {
	uint32_t *d;
	uint8_t *a8;
	const struct target_frags *f;
	int32_t y;
	blend_w8 s;
	uint32_t color;
	enum raster_blend op;
	bool opaque;	/* color is */
};

/* n (1 .. 4) coverages c of pixels x .. x + n - 1 to a sink that is not SRC_OVER onto pixels. */
static inline void emit4(const struct fsink *k, int32_t x, int32_t n, const uint32_t *c)
{
	if (k->a8) {
		for (int32_t i = 0; i < n; i++)
			if (c[i])
				k->a8[x + i] = (uint8_t)c[i];
		return;
	}
	if (k->f) {
		target_frags_cover(k->f, k->y, x, n, c);
		return;
	}
	blend_any_quad(k->d + x, (blend_v4){ c[0], c[1], c[2], c[3] }, n, k->color, k->op);
}

/* Pixels x .. x + 7 at the coverages of their areas a, the first n (1 .. 8) of them inside the clip. */
FLOAT_TARGET __attribute__((always_inline)) static inline void emit8(const struct fsink *k,
								    int32_t x, int32_t n, __m256 a)
{
	uint32_t c[8];

	if (k->d && k->op == RASTER_BLEND_SRC_OVER && n == 8) {
		__m256i v = _mm256_loadu_si256((const __m256i *)(k->d + x));

		_mm256_storeu_si256((__m256i *)(k->d + x), over8(a, k->s, v, k->opaque));
		return;
	}
	_mm256_storeu_si256((__m256i *)c, coverage8(a));
	if (k->d && k->op == RASTER_BLEND_SRC_OVER) {
		for (int32_t i = 0; i < n; i++)
			if (c[i])
				blend_pixel(k->d + x + i, blend_cover(k->s[0], c[i]));
		return;
	}
	if (k->f) {
		target_frags_cover(k->f, k->y, x, n, c);
		return;
	}
	emit4(k, x, n < 4 ? n : 4, c);
	if (n > 4)
		emit4(k, x + 4, n - 4, c + 4);
}

/* Pixels x .. x + 3 of row k (lanes 0 .. 3) and x1 .. x1 + 3 of row k1 (lanes 4 .. 7). */
FLOAT_TARGET __attribute__((always_inline)) static inline void emit4x2(const struct fsink *k,
								      int32_t x,
								      const struct fsink *k1,
								      int32_t x1, __m256 a)
{
	uint32_t c[8];

	if (k->d && k->op == RASTER_BLEND_SRC_OVER) {
		__m256i v = _mm256_inserti128_si256(
			_mm256_castsi128_si256(_mm_loadu_si128((const __m128i *)(k->d + x))),
			_mm_loadu_si128((const __m128i *)(k1->d + x1)), 1);

		v = over8(a, k->s, v, k->opaque);
		_mm_storeu_si128((__m128i *)(k->d + x), _mm256_castsi256_si128(v));
		_mm_storeu_si128((__m128i *)(k1->d + x1), _mm256_extracti128_si256(v, 1));
		return;
	}
	_mm256_storeu_si256((__m256i *)c, coverage8(a));
	emit4(k, x, 4, c);
	emit4(k1, x1, 4, c + 4);
}

/* Spans up to this long onto pixels under SRC_OVER are blended by short_span. */
#define SHORT_SPAN 16

/*
 * The n (1 .. SHORT_SPAN) pixels d set to s, whose lanes are one opaque
 * colour, without reading them: a store waits for no load that misses.
 */
FLOAT_TARGET __attribute__((always_inline)) static inline void fill_span(uint32_t *d, int32_t n,
									blend_w8 s)
{
	if (n < 4) {
		for (int32_t i = 0; i < n; i++)
			d[i] = s[0];
	} else if (n < 8) {
		_mm_storeu_si128((__m128i *)d, _mm256_castsi256_si128((__m256i)s));
		_mm_storeu_si128((__m128i *)(d + n - 4), _mm256_castsi256_si128((__m256i)s));
	} else {
		_mm256_storeu_si256((__m256i *)d, (__m256i)s);
		_mm256_storeu_si256((__m256i *)(d + n - 8), (__m256i)s);
	}
}

/*
 * blend_op_span under SRC_OVER of the n (1 .. SHORT_SPAN) pixels d at
 * coverage cov (1 .. 255), inline: the colour itself where it is opaque
 * and cov 255 (fill_span), else one by one below four, else two steps
 * of eight pixels, or of four (the halves of one), whose pixels may
 * overlap, both loaded before either is stored, so that every pixel is
 * blended once and as it was. The calls that it saves cost a short row
 * more than its pixels.
 */
FLOAT_TARGET __attribute__((always_inline)) static inline void short_span(uint32_t *d, int32_t n,
									 const struct fsink *k,
									 uint32_t cov)
{
	const blend_w16 c = (blend_w16){ 0 } + (uint16_t)cov;

	if (cov == 255 && k->opaque) {
		fill_span(d, n, k->s);
		return;
	}
	if (n < 4) {
		for (int32_t i = 0; i < n; i++)
			blend_pixel(d + i, blend_cover(k->color, cov));
		return;
	}
	if (n >= 8) {
		__m256i a = _mm256_loadu_si256((const __m256i *)d);
		__m256i b = _mm256_loadu_si256((const __m256i *)(d + n - 8));

		a = (__m256i)blend_cover8((blend_w8)a, c, k->s);
		b = (__m256i)blend_cover8((blend_w8)b, c, k->s);
		_mm256_storeu_si256((__m256i *)d, a);
		_mm256_storeu_si256((__m256i *)(d + n - 8), b);
		return;
	}

	__m256i v = _mm256_inserti128_si256(
		_mm256_castsi128_si256(_mm_loadu_si128((const __m128i *)d)),
		_mm_loadu_si128((const __m128i *)(d + n - 4)), 1);

	v = (__m256i)blend_cover8((blend_w8)v, c, k->s);
	_mm_storeu_si128((__m128i *)d, _mm256_castsi256_si128(v));
	_mm_storeu_si128((__m128i *)(d + n - 4), _mm256_extracti128_si256(v, 1));
}

/* The n pixels from x at coverage cov. */
FLOAT_TARGET __attribute__((always_inline)) static inline void emit_span(const struct fsink *k,
								       int32_t x, int32_t n,
								       uint32_t cov)
{
	if (cov && k->a8)
		memset(k->a8 + x, (int)cov, (size_t)n);
	else if (cov && k->f)
		target_frags_span(k->f, k->y, x, x + n, cov);
	else if (cov && k->op == RASTER_BLEND_SRC_OVER && n <= SHORT_SPAN)
		short_span(k->d + x, n, k, cov);
	else if (cov)
		blend_op_span(k->d + x, n, k->color, cov, k->op);
}

/*
 * The sink of row y of o; frags: whether o->f is set, a constant where
 * this is inlined, so that a sink of pixels carries no test of it.
 */
FLOAT_TARGET __attribute__((always_inline)) static inline struct fsink fsink_of(const struct out *o,
									       int32_t y, blend_w8 s,
									       bool frags)
{
	const struct paint *p = o->p;
	struct fsink k = { NULL, NULL, frags ? o->f : NULL, y, s, p->color, p->op, p->color >> 24 == 255 };

	if (p->a8)
		k.a8 = p->a8 + (size_t)y * (size_t)p->a8_stride;
	else if (!frags)
		k.d = paint_row(p, y);
	return k;
}

/* k moved on by rows rows, stride apart (a8's or the pixels'). */
static inline struct fsink fsink_down(struct fsink k, int32_t rows, size_t stride)
{
	k.y += rows;
	if (k.a8)
		k.a8 += (size_t)rows * stride;
	if (k.d)
		k.d += (size_t)rows * stride;
	return k;
}

/* emit8 of a row whose only piece is a whole row high between l and r. */
FLOAT_TARGET __attribute__((always_inline)) static inline void plain8(const struct fsink *k,
								     int32_t x, int32_t n,
								     const struct fedge *l,
								     const struct fedge *r)
{
	emit8(k, x, n, _mm256_add_ps(fterm_at(&l->v, l->t0 + l->nx * x),
				     fterm_at(&r->v, r->t0 + r->nx * x)));
}

/* The most pieces a row drawn eight pixels a step may have; rows of more go four a step. */
#define ROW8_PIECES 4

/* emit8 of a row of np pieces, whose edges are l[k] and r[k]. */
FLOAT_TARGET __attribute__((always_inline)) static inline void pieces8(const struct fsink *o,
								      int32_t x, int32_t n,
								      const struct fedge *l,
								      const struct fedge *r,
								      uint32_t np)
{
	__m256 a = _mm256_setzero_ps();

	for (uint32_t k = 0; k < np; k++)
		a = _mm256_add_ps(a, _mm256_add_ps(fterm_at(&l[k].v, l[k].t0 + l[k].nx * x),
						   fterm_at(&r[k].v, r[k].t0 + r[k].nx * x)));
	emit8(o, x, n, a);
}

/*
 * row_draw of row y's np (at most ROW8_PIECES) pieces at pc, eight pixels
 * a step as plain_rows8_as goes; frags: fsink_of's.
 */
FLOAT_TARGET __attribute__((always_inline)) static inline void
row_draw8_as(const struct piece *pc, uint32_t np, double h, int32_t y, struct raster_rect b,
	     const struct out *o, bool frags)
{
	const struct fsink k = fsink_of(o, y, (blend_w8){ 0 } + o->p->color, frags);
	const int32_t xend = b.x1;
	struct fedge l[ROW8_PIECES], r[ROW8_PIECES];
	int32_t x, ml, mr, hi;

	piece_columns(pc, np, &x, &ml, &mr, &hi);
	for (uint32_t i = 0; i < np; i++) {
		l[i] = (struct fedge){ fterm_of(pc[i].l.nx, &pc[i].l.r), pc[i].l.nx, pc[i].l.t0 };
		r[i] = (struct fedge){ fterm_of(pc[i].r.nx, &pc[i].r.r), pc[i].r.nx, pc[i].r.t0 };
	}
	x = x > b.x0 ? x : b.x0;
	hi = hi < xend ? hi : xend - 1;
	if (mr > ml + 1 && hi - x >= SPAN_MIN) {
		for (; x <= ml && x <= hi; x += 8)
			pieces8(&k, x, xend - x < 8 ? xend - x : 8, l, r, np);
		if (x < mr && x < xend)
			emit_span(&k, x, (mr < xend ? mr : xend) - x, area_coverage(h));
		x = x > mr ? x : mr;
	}
	for (; x <= hi; x += 8)
		pieces8(&k, x, xend - x < 8 ? xend - x : 8, l, r, np);
}


/*
 * Rows y0 .. y1 - 1, each of one piece a whole row high between edges l
 * and r: eight pixels a step from the first one an edge meets, but the
 * span between them, every lane's coverage that of its pixel (the closed
 * form holds across the row), those right of the clip left out; a row
 * and the next whose edges meet four pixels each, or a row whose edges
 * meet four pixels apiece, in one step.
 */
FLOAT_TARGET __attribute__((always_inline)) static inline void
plain_rows8_as(const struct cvx_edge *l, const struct cvx_edge *r, int32_t y0, int32_t y1,
	       const struct rings *rg, const struct out *o, bool frags)
{
	const struct paint *p = o->p;
	struct fedge fl = { fterm_of(l->nx, &l->whole), l->nx, 0 };
	struct fedge fr = { fterm_of(r->nx, &r->whole), r->nx, 0 };
	const blend_w8 s = (blend_w8){ 0 } + p->color;
	const int32_t xbeg = rg->box.x0, xend = rg->box.x1;
	/*
	 * the edges and the first row's sink held here, where the pixels'
	 * stores (of types that may alias anything) do not reach them
	 */
	struct fsink k = fsink_of(o, y0, s, frags);
	const size_t stride = p->a8 ? (size_t)p->a8_stride : (size_t)p->s->stride;
	const struct cvx_edge el = *l, er = *r;
	double xl = edge_x(&el, y0), xr = edge_x(&er, y0);
	const int32_t yend = (rg->max.y + (1 << rg->shift) - 1) >> rg->shift;
	/* prefetch_row's columns, PREFETCH_ROWS rows down, from the next row's */
	const double pl = (PREFETCH_ROWS - 1) * el.dxdy, pr = PREFETCH_ROWS * er.dxdy;
	const double pfirst = xbeg, plast = xend - 1;

	l = &el;
	r = &er;
	for (int32_t y = y0; y < y1; y++, k = fsink_down(k, 1, stride)) {
		double xl1 = edge_x(l, y + 1), xr1 = edge_x(r, y + 1);
		int32_t x = (int32_t)min2(xl, xl1), ml = (int32_t)max2(xl, xl1);
		int32_t mr = (int32_t)min2(xr, xr1), hi = (int32_t)max2(xr, xr1);

		/* past this run's rows too, on these edges' lines: near the next edges' */
		if (k.d && y + PREFETCH_ROWS < yend)
			prefetch_cols(k.d + PREFETCH_ROWS * stride, xl1 + pl, xr1 + pr, pfirst, plast);

		fl.t0 = l->k0 + l->ny * y;
		fr.t0 = r->k0 + r->ny * y;
		x = x > xbeg ? x : xbeg;
		hi = hi < xend ? hi : xend - 1;
		if (hi - x < 4 && x + 4 <= xend && y + 1 < y1) {
			/* this row and the next in four pixels each: one step for both */
			double xl2 = edge_x(l, y + 2), xr2 = edge_x(r, y + 2);
			int32_t x1 = (int32_t)min2(xl1, xl2), hi1 = (int32_t)max2(xr1, xr2);

			x1 = x1 > xbeg ? x1 : xbeg;
			if (hi1 - x1 < 4 && x1 + 4 <= xend) {
				const struct fsink k1 = fsink_down(k, 1, stride);
				double tl1 = l->k0 + l->ny * (y + 1), tr1 = r->k0 + r->ny * (y + 1);
				/* the next row's prefetch too, which the loop does not come to */
				if (k1.d && y + 1 + PREFETCH_ROWS < yend)
					prefetch_cols(k1.d + PREFETCH_ROWS * stride, xl2 + pl, xr2 + pr,
						      pfirst, plast);

				__m256 a = _mm256_add_ps(
					fterm_at2(&fl.v, fl.t0 + fl.nx * x, tl1 + fl.nx * x1),
					fterm_at2(&fr.v, fr.t0 + fr.nx * x, tr1 + fr.nx * x1));

				emit4x2(&k, x, &k1, x1, a);
				y++;
				k = k1;
				xl = xl2;
				xr = xr2;
				continue;
			}
		}
		int32_t xr0 = mr > x + 4 ? mr : x + 4;

		if (hi - x >= 8 && ml - x < 4 && hi - xr0 < 4 && xr0 + 4 <= xend) {
			/* both edges' pixels in four each: one step for both, the span between */
			emit4x2(&k, x, &k, xr0, _mm256_add_ps(
					 fterm_at2(&fl.v, fl.t0 + fl.nx * x, fl.t0 + fl.nx * xr0),
					 fterm_at2(&fr.v, fr.t0 + fr.nx * x, fr.t0 + fr.nx * xr0)));
			if (xr0 > x + 4)
				emit_span(&k, x + 4, xr0 - x - 4, 255);
			x = hi + 1;
		} else if (mr > ml + 1 && hi - x >= SPAN_MIN) {
			for (; x <= ml && x <= hi; x += 8)
				plain8(&k, x, xend - x < 8 ? xend - x : 8, &fl, &fr);
			if (x < mr && x < xend)
				emit_span(&k, x, (mr < xend ? mr : xend) - x, 255);
			x = x > mr ? x : mr;
		}
		for (; x <= hi; x += 8)
			plain8(&k, x, xend - x < 8 ? xend - x : 8, &fl, &fr);
		xl = xl1;
		xr = xr1;
	}
}

/*
 * The rows of the ring's chains l and r, pc room for a row's pieces,
 * unit as chains_of's: runs of whole rows between two edges by
 * plain_rows8_as, the other rows by row_draw8_as, but for those of more
 * pieces than it takes; frags: fsink_of's. One function for them all,
 * which no call per run or row leaves and enters again.
 */
FLOAT_TARGET __attribute__((always_inline)) static inline void
rows8_as(const struct cvx_edge *l, const struct cvx_edge *r, const struct rings *rg, double unit,
	 struct piece *pc, const struct out *o, bool frags)
{
	int32_t one = 1 << rg->shift, row0 = rg->min.y >> rg->shift;
	int32_t row1 = (rg->max.y + one - 1) >> rg->shift;
	uint32_t li = 0, ri = 0;

	for (int32_t y = row0; y < row1;) {
		int32_t top = y * one, end;
		uint32_t np;
		double h;

		while (l[li].ybot <= top)
			li++;
		while (r[ri].ybot <= top)
			ri++;
		end = (l[li].ybot < r[ri].ybot ? l[li].ybot : r[ri].ybot) >> rg->shift;
		if (top >= l[li].ytop && top >= r[ri].ytop && end > y) {
			plain_rows8_as(&l[li], &r[ri], y, end, rg, o, frags);
			y = end;
			continue;
		}
		if (y + PREFETCH_ROWS < row1)
			prefetch_rows(o, &l[li], &r[ri], y + PREFETCH_ROWS, y + PREFETCH_ROWS + 1,
				      rg->box);
		np = row_pieces(l, r, &li, &ri, y, rg, unit, pc, &h);
		if (np && np <= ROW8_PIECES)
			row_draw8_as(pc, np, h, y, rg->box, o, frags);
		else if (np)
			row_draw(pc, np, h, y, rg->box, *o);
		y++;
	}
}

FLOAT_TARGET static void rows8(const struct cvx_edge *l, const struct cvx_edge *r,
			       const struct rings *rg, double unit, struct piece *pc,
			       const struct out *o)
{
	if (o->f)
		rows8_as(l, r, rg, unit, pc, o, true);
	else
		rows8_as(l, r, rg, unit, pc, o, false);
}

static void zone(const struct piece *pc, uint32_t np, int32_t x0, int32_t x1, const struct out *o)
{
	if (o->avx2)
		zone4(pc, np, x0, x1, o);
	else
		zone1(pc, np, x0, x1, o);
}

/* Whether the CPU has AVX2 and FMA, which the vector paths are built for. */
static bool cpu_avx2(void)
{
	return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

/* rows8 where it serves (AVX2 and FMA); false, nothing drawn, elsewhere. */
static bool rows_fast(const struct cvx_edge *l, const struct cvx_edge *r, const struct rings *rg,
		      double unit, struct piece *pc, const struct out *o)
{
	if (!o->avx2)
		return false;
	rows8(l, r, rg, unit, pc, o);
	return true;
}
#else
static void zone(const struct piece *pc, uint32_t np, int32_t x0, int32_t x1, const struct out *o)
{
	zone1(pc, np, x0, x1, o);
}

static bool cpu_avx2(void)
{
	return false;
}

static bool rows_fast(const struct cvx_edge *l, const struct cvx_edge *r, const struct rings *rg,
		      double unit, struct piece *pc, const struct out *o)
{
	(void)l, (void)r, (void)rg, (void)unit, (void)pc, (void)o;
	return false;
}
#endif

/*
 * Row y of its np pieces at pc, h high in all, of the clip box's columns
 * b.x0 .. b.x1 - 1 alone: the pixels the edges meet by the closed form,
 * those between them, inside every piece, as one span.
 */
static void row_draw(const struct piece *pc, uint32_t np, double h, int32_t y,
		     struct raster_rect b, struct out o)
{
	const struct paint *p = o.p;
	int32_t xend = b.x1, lo, xl, xr, hi;

	piece_columns(pc, np, &lo, &xl, &xr, &hi);
	hi = hi < xend ? hi : xend - 1;
	lo = lo > b.x0 ? lo : b.x0;
	o.y = y;
	if (p->a8)
		o.a8 = p->a8 + (size_t)y * (size_t)p->a8_stride;
	else if (!o.f)
		o.d = paint_row(p, y);
	if (xr <= xl + 1 || xl >= hi) {
		zone(pc, np, lo, hi, &o);
		return;
	}
	zone(pc, np, lo, xl, &o);

	uint32_t cov = area_coverage(h);
	int32_t end = xr < xend ? xr : xend;

	if (cov && o.a8)
		memset(o.a8 + xl + 1, (int)cov, (size_t)(end - xl - 1));
	else if (cov && o.f)
		target_frags_span(o.f, y, xl + 1, end, cov);
	else if (cov)
		blend_op_span(o.d + xl + 1, end - xl - 1, p->color, cov, p->op);
	zone(pc, np, xr, hi, &o);
}

bool fill_exact_convex(struct raster_ctx *ctx, const struct rings *rg, const struct paint *p)
{
	struct cvx_edge *l, *r;
	uint32_t nl, nr, li = 0, ri = 0;
	int32_t one = 1 << rg->shift, row0 = rg->min.y >> rg->shift;
	int32_t row1 = (rg->max.y + one - 1) >> rg->shift;
	struct out o = { NULL, NULL, p, p->frags, 0, cpu_avx2() };
	/* once a ring, not a division a row */
	const double unit = 1.0 / one;

	/*
	 * the first rows', which no row before them asks for, at the ring's
	 * sides: before its edges are set up, which takes time to hide them in
	 */
	for (int32_t y = row0; !p->a8 && !o.f && y < row0 + PREFETCH_ROWS && y < row1; y++)
		prefetch_cols(paint_row(p, y), rg->min.x * unit, rg->max.x * unit, rg->box.x0,
			      rg->box.x1 - 1);
	if (!chains_of(rg, unit, ctx->edges.data, &l, &nl, &r, &nr))
		return false;

	struct piece *pc = (struct piece *)(l + nl + nr);

	if (rows_fast(l, r, rg, unit, pc, &o))
		return true;
	for (int32_t y = row0; y < row1; y++) {
		uint32_t np;
		double h;

		if (y + PREFETCH_ROWS < row1)
			prefetch_rows(&o, &l[li], &r[ri], y + PREFETCH_ROWS, y + PREFETCH_ROWS + 1,
				      rg->box);
		np = row_pieces(l, r, &li, &ri, y, rg, unit, pc, &h);
		if (np)
			row_draw(pc, np, h, y, rg->box, o);
	}
	return true;
}
