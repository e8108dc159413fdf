/* SPDX-License-Identifier: MIT */
/*
 * The aliased hairline of raster.h: Bresenham's decision variable, entered
 * exactly at the first visible pixel, so clipping changes nothing.
 *
 * After snapping, the line is written in its major axis u and minor axis v,
 * relative to the clip's corner (a shift by whole pixels changes no floor),
 * with DU = U1 - U0 > 0 and |DV| <= DU. Column i, centre C = 256 i + 128,
 * gets the row q(i) = floor(N(i) / 256 DU) with N(i) = V0 DU + (C - U0) DV,
 * which is the definition's floor(Yc / 256) multiplied out.
 *
 * The loop: N(i + 1) = N(i) + 256 DV. With R = N - 256 DU q in [0, 256 DU),
 * a step adds 256 DV to R and moves q by one when R leaves [0, 256 DU). All
 * terms of that test but R mod 256 are multiples of 256 and R mod 256 never
 * changes, so r = floor(R / 256) in [0, DU) takes the same decisions with
 * DV and DU in place of 256 DV and 256 DU. For DV >= 0 the step is "if
 * r >= E then r -= E, q += 1 else r += DV" with E = DU - DV: r stays in
 * [0, DU), so nothing wider than DU is ever formed. For DV < 0 the mirror
 * r' = DU - 1 - r obeys the same rule with |DV|, q moving by -1.
 *
 * The entry: the visible columns are those with U0 <= C <= U1, inside the
 * clip's u range, and whose row lies inside the clip's v range; q is
 * monotonic, so the last condition is a range found by one division per
 * clip edge (first_col). Then q and r of the first column come from one
 * floor division. All of that is exact: int64 when every endpoint is
 * within 2^20 px (products then stay below 2^61), struct bigint otherwise;
 * the loop runs in int64 whenever DU < 2^62. Work is proportional to the
 * visible pixels whatever the line's length. A line with both ends inside
 * the clip, the common case, needs none of that: its columns and rows are
 * all visible and its entry takes no division (draw_inside64); nor does one
 * wholly beyond one side of the clip (outside64), as when a long request is
 * drawn in bands of rows.
 *
 * Through a target (hairline_draw_frags) the walk writes no pixel: it
 * hands its pixels' places, a few dozen at a time, to target_frags_pixels,
 * which tests and blends each as the target says.
 */
#include <math.h>
#include <stddef.h>

#include "bigint.h"
#include "blend.h"
#include "fill.h"
#include "hairline.h"
#include "target.h"

/*
 * Where the walk writes: u and v are the line's major and minor axes.
 * frags set: no pixel is written, the index counts 1 a column and 2^32 a
 * row from the clip's corner x0, y0 and goes to frags.
 */
struct frame {
	uint32_t *pix;		  /* the clip's top-left pixel */
	ptrdiff_t step_u, step_v; /* index steps along u and v */
	int64_t w, h;		  /* clip extent along u and v */
	uint32_t color;		  /* premultiplied */
	enum raster_blend op;
	const struct target_frags *frags;
	int32_t x0, y0;
};

/* Visible columns first .. last; row of the first one. */
struct run {
	int64_t first, last, row;
};

/* The snapped line in its frame, u0 < u1, |dv| <= du. */
struct seg64 {
	int64_t u0, v0, u1, dv, du;
};

struct segw {
	struct bigint u0, v0, u1, dv, du;
};

static int64_t min64(int64_t a, int64_t b)
{
	return a < b ? a : b;
}

static int64_t max64(int64_t a, int64_t b)
{
	return a > b ? a : b;
}

static int64_t abs64(int64_t a)
{
	return a < 0 ? -a : a;
}

/* floor(a / b) for b > 0. */
static int64_t floordiv(int64_t a, int64_t b)
{
	return a / b - (a % b < 0);
}

/* floor(a / 256): GCC's >> of a negative integer is arithmetic. */
static int64_t floor256(int64_t a)
{
	return a >> 8;
}

/*
 * How the walk writes a pixel: the colour stored, blended over, by the
 * operator, or its index handed to the target's fragments.
 */
enum put { PUT_STORE, PUT_OVER, PUT_OP, PUT_FRAG };

/* Pixels handed to target_frags_pixels at a time. */
#define FRAG_BATCH 64

/*
 * The walk over the run, with r the entry remainder in [0, du), writing
 * each pixel as put says (inlined, so that walk64 has a loop of its own
 * for each): an opaque colour under SRC_OVER is stored, which is what
 * blending it at full coverage gives; a translucent one is blended over
 * with its inverse alpha taken once.
 * du, |dv| and r are below 2^62, so r + |dv| cannot overflow.
 */
static inline __attribute__((always_inline)) void
walk64_put(const struct frame *f, const struct run *run, int64_t r, int64_t du, int64_t dv,
	   enum put put)
{
	int64_t a = dv < 0 ? -dv : dv, e = du - a;
	ptrdiff_t step = dv < 0 ? -f->step_v : f->step_v;
	ptrdiff_t at = run->first * f->step_u + run->row * f->step_v, step_u = f->step_u;
	uint32_t *pix = f->pix, color = f->color; /* locals: the stores cannot change them */
	uint32_t ia = 255 - (color >> 24);
	uint64_t batch[FRAG_BATCH];
	size_t k = 0;

	if (dv < 0)
		r = du - 1 - r;
	/*
	 * Blending, a branch, not a select: the steps along v recur with the
	 * slope, so they are mostly predicted, and r then waits on no compare.
	 * Storing, a select: the loop is then short enough that a mispredicted
	 * step costs more than the compare r waits on (x11perf's segments of
	 * 10, 100 and 500 px in all directions: 15-25 % less time a line).
	 * (GCC 12 makes a branch of the store's select too.) Unrolled by 4:
	 * a column is a handful of instructions, and the loop's own compare
	 * and jump were a fifth of them (seg10: 174 -> 158 instructions a
	 * segment, 4 % less time; 500 px segments 10 % less).
	 */
#pragma GCC unroll 4
	for (int64_t i = run->first; i <= run->last; i++) {
		if (put == PUT_STORE)
			pix[at] = color;
		else if (put == PUT_OVER)
			pix[at] = color + blend_mul(pix[at], ia);
		else if (put == PUT_OP)
			blend_op_pixel(&pix[at], color, 255, f->op);
		else
			batch[k++] = (uint64_t)at;
		if (put == PUT_FRAG && k == FRAG_BATCH) {
			target_frags_pixels(f->frags, f->x0, f->y0, batch, k);
			k = 0;
		}
		at += step_u;
		if (put == PUT_STORE) {
			bool up = r >= e;

			r += up ? -e : a;
			at += up ? step : 0;
		} else if (r >= e) {
			r -= e;
			at += step;
		} else {
			r += a;
		}
	}
	if (put == PUT_FRAG && k)
		target_frags_pixels(f->frags, f->x0, f->y0, batch, k);
}

/*
 * One function a way of writing, each aligned to 64 bytes so that its
 * loop's place in the CPU's fetch windows does not move with the code
 * linked before it: at 16 mod 64 the aliased lines of the compare part ran
 * 25-35 % slower on the same instructions.
 */
static __attribute__((aligned(64), noinline)) void
walk64_store(const struct frame *f, const struct run *run, int64_t r, int64_t du, int64_t dv)
{
	walk64_put(f, run, r, du, dv, PUT_STORE);
}

static __attribute__((aligned(64), noinline)) void
walk64_over(const struct frame *f, const struct run *run, int64_t r, int64_t du, int64_t dv)
{
	walk64_put(f, run, r, du, dv, PUT_OVER);
}

static __attribute__((aligned(64), noinline)) void
walk64_op(const struct frame *f, const struct run *run, int64_t r, int64_t du, int64_t dv)
{
	walk64_put(f, run, r, du, dv, PUT_OP);
}

static __attribute__((aligned(64), noinline)) void
walk64_frag(const struct frame *f, const struct run *run, int64_t r, int64_t du, int64_t dv)
{
	walk64_put(f, run, r, du, dv, PUT_FRAG);
}

static void walk64(const struct frame *f, const struct run *run, int64_t r, int64_t du,
		   int64_t dv)
{
	if (f->frags)
		walk64_frag(f, run, r, du, dv);
	else if (f->op != RASTER_BLEND_SRC_OVER)
		walk64_op(f, run, r, du, dv);
	else if (f->color >> 24 == 255)
		walk64_store(f, run, r, du, dv);
	else
		walk64_over(f, run, r, du, dv);
}

/* The same walk for du >= 2^62. */
static void walk_wide(const struct frame *f, const struct run *run, struct bigint r,
		      const struct bigint *du, const struct bigint *dv)
{
	struct bigint a = *dv, e;
	ptrdiff_t step = dv->neg ? -f->step_v : f->step_v;
	ptrdiff_t at = run->first * f->step_u + run->row * f->step_v;

	a.neg = false;
	e = bigint_sub(du, &a);
	if (dv->neg) {
		struct bigint one = bigint_from_i64(1);

		r = bigint_sub(du, &r);
		r = bigint_sub(&r, &one);
	}
	for (int64_t i = run->first; i <= run->last; i++) {
		uint64_t one = (uint64_t)at;

		if (f->frags)
			target_frags_pixels(f->frags, f->x0, f->y0, &one, 1);
		else
			blend_op_pixel(&f->pix[at], f->color, 255, f->op);
		at += f->step_u;
		if (bigint_cmp(&r, &e) >= 0) {
			bigint_sub_in(&r, &e);
			at += step;
		} else {
			bigint_add_in(&r, &a);
		}
	}
}

/* First column whose row is >= k (dv > 0) or < k (dv < 0). */
static int64_t first_col64(const struct seg64 *l, int64_t k)
{
	int64_t p = (256 * k - l->v0) * l->du;
	int64_t t = l->dv > 0 ? -floordiv(-p, l->dv) : floordiv(-p, -l->dv) + 1;

	return -floor256(128 - l->u0 - t);
}

/* Narrow [first, last] to the columns whose rows lie in [0, h). */
static void clip_rows64(const struct seg64 *l, int64_t h, struct run *run)
{
	int64_t lo = l->dv > 0 ? 0 : h, hi = l->dv > 0 ? h : 0;

	if (l->dv == 0)
		return;
	run->first = max64(run->first, first_col64(l, lo));
	run->last = min64(run->last, first_col64(l, hi) - 1);
}

static void draw64(const struct frame *f, const struct seg64 *l)
{
	struct run run = {
		.first = max64(0, -floor256(128 - l->u0)),
		.last = min64(f->w - 1, floor256(l->u1 - 128)),
	};

	clip_rows64(l, f->h, &run);
	if (run.first > run.last)
		return;
	int64_t d = 256 * l->du;
	int64_t n = l->v0 * l->du + (256 * run.first + 128 - l->u0) * l->dv;

	run.row = floordiv(n, d);
	if (run.row < 0 || run.row >= f->h)
		return;
	walk64(f, &run, (n - run.row * d) / 256, l->du, l->dv);
}

/*
 * A line whose ends lie inside the frame (the clip): every column between
 * them is visible and so is its row, so nothing is clipped and the entry
 * needs no division. With V0 = 256 a + b and t = C - U0 in [0, 256) for the
 * first column, N = 256 DU a + M with M = b DU + t DV in (-256 DU, 512 DU),
 * so q is a - 1, a or a + 1 and R = N - 256 DU q follows from M.
 */
static bool inside64(const struct frame *f, const struct seg64 *l)
{
	int64_t v1 = l->v0 + l->dv, uw = 256 * f->w, vh = 256 * f->h;

	return l->u0 >= 0 && l->u1 < uw && l->v0 >= 0 && l->v0 < vh && v1 >= 0 && v1 < vh;
}

/* A line beyond one side of the frame: none of its columns or rows is visible. */
static bool outside64(const struct frame *f, const struct seg64 *l)
{
	int64_t v1 = l->v0 + l->dv, uw = 256 * f->w, vh = 256 * f->h;

	return l->u1 < 0 || l->u0 >= uw || (l->v0 < 0 && v1 < 0) || (l->v0 >= vh && v1 >= vh);
}

static void draw_inside64(const struct frame *f, const struct seg64 *l)
{
	struct run run = {
		.first = -floor256(128 - l->u0),
		.last = floor256(l->u1 - 128),
		.row = floor256(l->v0), /* v0 >= 0 */
	};
	int64_t d = 256 * l->du;
	int64_t m = (l->v0 & 255) * l->du + (256 * run.first + 128 - l->u0) * l->dv;

	if (run.first > run.last)
		return;
	if (m < 0) {
		m += d;
		run.row--;
	} else if (m >= d) {
		m -= d;
		run.row++;
	}
	walk64(f, &run, floor256(m), l->du, l->dv); /* m >= 0 */
}

static struct bigint affine_wide(int64_t k, int64_t c, const struct bigint *x)
{
	struct bigint kk = bigint_from_i64(k), cc = bigint_from_i64(c);

	kk = bigint_mul(&kk, x);
	return bigint_add(&kk, &cc);
}

/* first_col64 in bigint arithmetic, clamped to +-2^62. */
static int64_t first_col_wide(const struct segw *l, int64_t k)
{
	struct bigint p = affine_wide(-1, 256 * k, &l->v0), t, n;
	struct bigint c256 = bigint_from_i64(256), one = bigint_from_i64(1);

	p = bigint_mul(&p, &l->du);
	p.neg = p.n && !p.neg;
	if (l->dv.neg) {
		struct bigint adv = l->dv;

		adv.neg = false;
		t = bigint_divfloor(&p, &adv, NULL);
		t = bigint_add(&t, &one);
	} else {
		t = bigint_divfloor(&p, &l->dv, NULL);
		t.neg = t.n && !t.neg;
	}
	n = affine_wide(-1, 128, &l->u0);
	n = bigint_sub(&n, &t);
	n = bigint_divfloor(&n, &c256, NULL);
	return -bigint_to_i64(&n);
}

static void clip_rows_wide(const struct segw *l, int64_t h, struct run *run)
{
	int64_t lo = l->dv.neg ? h : 0, hi = l->dv.neg ? 0 : h;

	if (l->dv.n == 0)
		return;
	run->first = max64(run->first, first_col_wide(l, lo));
	run->last = min64(run->last, first_col_wide(l, hi) - 1);
}

/* Column range of U0 <= C <= U1, clamped to [0, w). */
static void columns_wide(const struct segw *l, int64_t w, struct run *run)
{
	struct bigint c256 = bigint_from_i64(256), x;

	x = affine_wide(-1, 128, &l->u0);
	x = bigint_divfloor(&x, &c256, NULL);
	run->first = max64(0, -bigint_to_i64(&x));
	x = affine_wide(1, -128, &l->u1);
	x = bigint_divfloor(&x, &c256, NULL);
	run->last = min64(w - 1, bigint_to_i64(&x));
}

static void draw_wide(const struct frame *f, const struct segw *l)
{
	struct run run;
	struct bigint n, d, q, r, c256 = bigint_from_i64(256);

	columns_wide(l, f->w, &run);
	clip_rows_wide(l, f->h, &run);
	if (run.first > run.last)
		return;
	d = bigint_mul(&c256, &l->du);
	n = affine_wide(-1, 256 * run.first + 128, &l->u0);
	n = bigint_mul(&n, &l->dv);
	q = bigint_mul(&l->v0, &l->du);
	n = bigint_add(&n, &q);
	q = bigint_divfloor(&n, &d, &r);
	if (q.neg || !bigint_fits(&q, 31) || bigint_to_i64(&q) >= f->h)
		return;
	run.row = bigint_to_i64(&q);
	r = bigint_divfloor(&r, &c256, NULL);
	if (bigint_fits(&l->du, 62))
		walk64(f, &run, bigint_to_i64(&r), bigint_to_i64(&l->du), bigint_to_i64(&l->dv));
	else
		walk_wide(f, &run, r, &l->du, &l->dv);
}

/*
 * Where a batch of lines draws: the clip ∩ surface, and the walk's frames
 * for y-major (frame[0]) and x-major (frame[1]) lines, colour premultiplied.
 */
struct target {
	struct raster_surface *s;
	struct raster_rect c;
	struct frame frame[2];
};

/* false when the clip ∩ surface is empty. */
static bool target_make(struct raster_surface *s, uint32_t argb, enum raster_blend op,
			struct target *t)
{
	struct raster_rect c = raster_surface_box(s);
	uint32_t *pix = s->pixels + (ptrdiff_t)c.y0 * s->stride + c.x0;
	uint32_t color = blend_premultiply(argb);

	if (c.x0 >= c.x1 || c.y0 >= c.y1)
		return false;
	t->s = s;
	t->c = c;
	t->frame[0] =
		(struct frame){pix, s->stride, 1, c.y1 - c.y0, c.x1 - c.x0, color, op, NULL, 0, 0};
	t->frame[1] =
		(struct frame){pix, 1, s->stride, c.x1 - c.x0, c.y1 - c.y0, color, op, NULL, 0, 0};
	return true;
}

/* The frames of target_make handing their pixels to f: a column 1, a row 2^32. */
static void target_frags(struct target *t, const struct target_frags *f)
{
	for (int i = 0; i < 2; i++) {
		t->frame[i].pix = NULL;
		t->frame[i].frags = f;
		t->frame[i].x0 = t->c.x0;
		t->frame[i].y0 = t->c.y0;
	}
	t->frame[0].step_u = t->frame[1].step_v = (ptrdiff_t)1 << 32;
	t->frame[0].step_v = t->frame[1].step_u = 1;
}

/*
 * floor(256 x + 1/2) for |x| < 2^20, on integers (no libm call, no
 * SSE4.1): v - trunc(v) is exact (Sterbenz), in (-1, 1), and says whether
 * rounding moves up, down or not at all.
 */
static int64_t snap64(double x)
{
	double v = 256.0 * x;
	int64_t f = (int64_t)v; /* towards zero */
	double frac = v - (double)f;

	return f + (frac >= 0.5) - (frac < -0.5);
}

/*
 * The line between snapped ends (1/256 px, relative to the clip's corner),
 * each within 2^28 of it: inlined into the float and the integer entries.
 */
static inline __attribute__((always_inline)) void
aliased_snapped(const struct target *t, int64_t x0, int64_t y0, int64_t x1, int64_t y1)
{
	bool xmajor = abs64(x1 - x0) >= abs64(y1 - y0);
	const struct frame *f = &t->frame[xmajor];
	struct seg64 l;

	if (x0 == x1 && y0 == y1)
		return;
	if (xmajor)
		l = (struct seg64){.u0 = x0, .v0 = y0, .u1 = x1, .du = x1 - x0, .dv = y1 - y0};
	else
		l = (struct seg64){.u0 = y0, .v0 = x0, .u1 = y1, .du = y1 - y0, .dv = x1 - x0};
	if (l.du < 0) {
		l = (struct seg64){
			.u0 = l.u1, .v0 = l.v0 + l.dv, .u1 = l.u0, .du = -l.du, .dv = -l.dv};
	}
	if (inside64(f, &l))
		draw_inside64(f, &l);
	else if (!outside64(f, &l))
		draw64(f, &l);
}

static void aliased64(const struct target *t, struct raster_point a, struct raster_point b)
{
	int64_t ox = 256 * (int64_t)t->c.x0, oy = 256 * (int64_t)t->c.y0;

	aliased_snapped(t, snap64(a.x) - ox, snap64(a.y) - oy, snap64(b.x) - ox, snap64(b.y) - oy);
}

static struct bigint snap_wide(double x, int32_t origin)
{
	struct bigint v = bigint_snap(x), o = bigint_from_i64(256 * (int64_t)origin);

	return bigint_sub(&v, &o);
}

static void aliased_wide(const struct target *t, struct raster_point a, struct raster_point b)
{
	struct bigint x0 = snap_wide(a.x, t->c.x0), y0 = snap_wide(a.y, t->c.y0);
	struct bigint x1 = snap_wide(b.x, t->c.x0), y1 = snap_wide(b.y, t->c.y0);
	struct bigint dx = bigint_sub(&x1, &x0), dy = bigint_sub(&y1, &y0), adx = dx, ady = dy;
	struct segw l;

	if (dx.n == 0 && dy.n == 0)
		return;
	adx.neg = ady.neg = false;
	bool xmajor = bigint_cmp(&adx, &ady) >= 0;

	if (xmajor)
		l = (struct segw){.u0 = x0, .v0 = y0, .u1 = x1, .du = dx, .dv = dy};
	else
		l = (struct segw){.u0 = y0, .v0 = x0, .u1 = y1, .du = dy, .dv = dx};
	if (l.du.neg) {
		l.v0 = bigint_add(&l.v0, &l.dv);
		x0 = l.u0;
		l.u0 = l.u1;
		l.u1 = x0;
		l.du.neg = false;
		l.dv.neg = l.dv.n && !l.dv.neg;
	}
	draw_wide(&t->frame[xmajor], &l);
}

static void aliased(const struct target *t, struct raster_point a, struct raster_point b)
{
	const double near = 0x1p20;

	if (fabs(a.x) < near && fabs(a.y) < near && fabs(b.x) < near && fabs(b.y) < near)
		aliased64(t, a, b);
	else
		aliased_wide(t, a, b);
}

void hairline_draw(struct raster_surface *s, struct raster_point a, struct raster_point b,
		   uint32_t argb, enum raster_blend op)
{
	struct target t;

	if (target_make(s, argb, op, &t))
		aliased(&t, a, b);
}

void hairline_draw_frags(struct raster_surface *s, struct raster_point a, struct raster_point b,
			 const struct target_frags *f)
{
	struct target t;

	if (!target_make(s, f->ops.color, f->ops.op, &t))
		return;
	target_frags(&t, f);
	aliased(&t, a, b);
}

void hairline_draw_lines(struct raster_surface *s, const struct raster_point *ends, size_t count,
			 uint32_t argb, enum raster_blend op)
{
	struct target t;

	if (!target_make(s, argb, op, &t))
		return;
	for (size_t i = 0; i < count; i++)
		aliased(&t, ends[2 * i], ends[2 * i + 1]);
}

/*
 * Lines of at most this many columns walk inlined when storing (their
 * call costs as much as their walk); longer ones call walk64_store, whose
 * loop runs 7-13 % faster than the same loop inlined into the batch.
 */
#define SHORT_LINE 32

/*
 * A line of whole-pixel ends (relative to the clip's corner, |x| < 2^17):
 * aliased_snapped's line, its common case entered without the general
 * entry's arithmetic. With U0, V0 whole, draw_inside64's first column is
 * U0, its last U1 - 1, its row V0, and M = 128 DV in 256ths: q is V0, or
 * V0 - 1 with M + 256 DU when DV < 0. store: the frames' colour is opaque
 * under SRC_OVER and no target takes the pixels, so that a short line
 * inside takes walk64_store's walk inlined.
 */
static inline __attribute__((always_inline)) void aliased_whole(const struct target *t, int64_t x0,
								int64_t y0, int64_t x1, int64_t y1,
								bool store)
{
	int64_t dx = x1 - x0, dy = y1 - y0;
	bool xmajor = abs64(dx) >= abs64(dy);
	const struct frame *f = &t->frame[xmajor];
	int64_t u0 = xmajor ? x0 : y0, v0 = xmajor ? y0 : x0, du = xmajor ? dx : dy;
	int64_t dv = xmajor ? dy : dx;

	if (du == 0)
		return; /* dx == dy == 0: nothing */
	if (du < 0) {
		u0 += du;
		v0 += dv;
		du = -du;
		dv = -dv;
	}
	int64_t u1 = u0 + du, v1 = v0 + dv;

	/* u0, u1 in [0, w) and v0, v1 in [0, h): a negative one is huge unsigned */
	if ((uint64_t)u0 < (uint64_t)f->w && (uint64_t)u1 < (uint64_t)f->w &&
	    (uint64_t)v0 < (uint64_t)f->h && (uint64_t)v1 < (uint64_t)f->h) {
		struct run run = {u0, u1 - 1, v0 - (dv < 0)};
		int64_t r = 128 * dv + (dv < 0 ? 256 * du : 0);

		if (store && du <= SHORT_LINE)
			walk64_put(f, &run, r, 256 * du, 256 * dv, PUT_STORE);
		else
			walk64(f, &run, r, 256 * du, 256 * dv);
		return;
	}
	struct seg64 l = {256 * u0, 256 * v0, 256 * u1, 256 * dv, 256 * du};

	if (!outside64(f, &l))
		draw64(f, &l);
}

/* whole pixels snap to 256 times themselves: no rounding, no range to test */
static inline __attribute__((always_inline)) void
lines16(const struct target *t, const struct raster_point16 *ends, size_t count, bool store)
{
	for (size_t i = 0; i < count; i++) {
		struct raster_point16 a = ends[2 * i], b = ends[2 * i + 1];

		aliased_whole(t, (int64_t)a.x - t->c.x0, (int64_t)a.y - t->c.y0,
			      (int64_t)b.x - t->c.x0, (int64_t)b.y - t->c.y0, store);
	}
}

/*
 * The opaque SRC_OVER batch: the storing walk inlined into the loop over
 * the lines, no call and no choice of walk a line; aligned as the walks
 * are (walk64_store).
 */
static __attribute__((aligned(64), noinline)) void
lines16_store(const struct target *t, const struct raster_point16 *ends, size_t count)
{
	lines16(t, ends, count, true);
}

void hairline_draw_lines16(struct raster_surface *s, const struct raster_point16 *ends,
			   size_t count, uint32_t argb, enum raster_blend op)
{
	struct target t;

	if (!target_make(s, argb, op, &t))
		return;
	if (op == RASTER_BLEND_SRC_OVER && t.frame[0].color >> 24 == 255)
		lines16_store(&t, ends, count);
	else
		lines16(&t, ends, count, false);
}
