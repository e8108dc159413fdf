/* SPDX-License-Identifier: MIT */
/*
 * The aliased hairline against its definition in raster.h: a direct
 * per-column evaluation for moderate endpoints, an exact integer check of
 * every visible column for huge ones, and the properties A->B == B->A and
 * clipped == unclipped; translucent lines on the same pixels, each blended
 * as SRC_OVER in double. The antialiased line against the oracle's exact
 * area of its 1 px rectangle, on both sides of the range where its
 * direction takes one sqrt.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../oracle/oracle.h"
#include "raster.h"

#define BIG 96 /* side of the reference surface */
#define ON 0xffffffffu

struct canvas {
	uint32_t px[BIG * BIG];
	struct raster_surface s;
};

static struct raster_ctx *ctx;

static void canvas_init(struct canvas *c, int w, int h, struct raster_rect clip)
{
	memset(c->px, 0, sizeof(c->px));
	c->s = (struct raster_surface){
		.pixels = c->px, .width = w, .height = h, .stride = BIG, .clip = clip};
}

static void canvas_full(struct canvas *c)
{
	canvas_init(c, BIG, BIG, (struct raster_rect){0, 0, BIG, BIG});
}

static int draw(struct canvas *c, double x0, double y0, double x1, double y1)
{
	struct raster_style st = raster_style_default();

	st.aa = RASTER_AA_NONE;
	st.color = ON;
	st.line_width = 0;
	return raster_draw_line(ctx, &c->s, (struct raster_point){x0, y0},
				(struct raster_point){x1, y1}, &st);
}

/* Deterministic xorshift so failures reproduce. */
static uint64_t rng_state = 0x9e3779b97f4a7c15u;

static uint64_t rnd(void)
{
	rng_state ^= rng_state << 13;
	rng_state ^= rng_state >> 7;
	rng_state ^= rng_state << 17;
	return rng_state;
}

/* A coordinate on the 1/512 grid in [lo, hi): odd numerators are snapping ties. */
static double rnd_coord(double lo, double hi)
{
	int64_t span = (int64_t)((hi - lo) * 512);

	return lo + (double)(int64_t)(rnd() % (uint64_t)span) / 512.0;
}

static int64_t snap(double x)
{
	return (int64_t)floor(256.0 * x + 0.5); /* exact on the 1/512 grid */
}

static int64_t floor_div(int64_t a, int64_t b)
{
	if (b < 0) {
		a = -a;
		b = -b;
	}
	return a / b - (a % b < 0);
}

/*
 * The definition evaluated column by column, independently of any loop:
 * marks ref[y][x] for every pixel of the BIG x BIG window.
 */
static void reference(uint8_t *ref, double ax, double ay, double bx, double by)
{
	int64_t x0 = snap(ax), y0 = snap(ay), x1 = snap(bx), y1 = snap(by);
	bool xmajor = llabs(x1 - x0) >= llabs(y1 - y0);
	int64_t u0 = xmajor ? x0 : y0, v0 = xmajor ? y0 : x0;
	int64_t u1 = xmajor ? x1 : y1, v1 = xmajor ? y1 : x1;

	memset(ref, 0, BIG * BIG);
	if (x0 == x1 && y0 == y1)
		return;
	for (int64_t i = -4; i < BIG + 4; i++) {
		int64_t c = 256 * i + 128;

		if (c < (u0 < u1 ? u0 : u1) || c > (u0 > u1 ? u0 : u1))
			continue;
		int64_t v = floor_div(v0 * (u1 - u0) + (c - u0) * (v1 - v0), 256 * (u1 - u0));
		int64_t x = xmajor ? i : v, y = xmajor ? v : i;

		if (x >= 0 && x < BIG && y >= 0 && y < BIG)
			ref[y * BIG + x] = 1;
	}
}

static int diff_ref(const struct canvas *c, const uint8_t *ref)
{
	int bad = 0;

	for (int y = 0; y < BIG; y++)
		for (int x = 0; x < BIG; x++)
			bad += (c->px[y * BIG + x] == ON) != ref[y * BIG + x];
	return bad;
}

static void test_matches_definition(void)
{
	static struct canvas c;
	static uint8_t ref[BIG * BIG];
	int failures = 0;

	for (int n = 0; n < 4000; n++) {
		double ax = rnd_coord(-20, BIG + 20), ay = rnd_coord(-20, BIG + 20);
		double bx = rnd_coord(-20, BIG + 20), by = rnd_coord(-20, BIG + 20);

		if (n % 4 == 0) /* exact diagonals and axis-parallel lines */
			by = ay + (n % 8 ? bx - ax : 0);
		canvas_full(&c);
		draw(&c, ax, ay, bx, by);
		reference(ref, ax, ay, bx, by);
		int bad = diff_ref(&c, ref);

		if (bad && failures++ < 5)
			CHECK(bad == 0, "(%.9g,%.9g)-(%.9g,%.9g): %d pixels differ", ax, ay, bx, by,
			      bad);
	}
	CHECK(failures == 0, "%d of 4000 lines differ from the definition", failures);
}

/* A line from a whole or half pixel with slope +-1/2, +-1/4 or +-1, x-major or (yx) y-major. */
static void tie_line(double l[4], bool yx)
{
	double len = (double)(rnd() % 80) / 2, k = 1.0 / (double)(1 << (rnd() % 3));
	double a = (double)(rnd() % (2 * BIG)) / 2 - 8, b = (double)(rnd() % (2 * BIG)) / 2 - 8;
	double da = len, db = (rnd() % 2 ? k : -k) * len;

	l[0] = a;
	l[1] = b;
	l[2] = a + (yx ? db : da);
	l[3] = b + (yx ? da : db);
}

/* Ties everywhere: endpoints on whole and half pixels, slopes 1/2, 1/4, 1. */
static void test_symmetric(void)
{
	static struct canvas c, d;
	int failures = 0;

	for (int n = 0; n < 6000; n++) {
		double l[4];

		if (n % 2) {
			tie_line(l, n % 4 == 1);
		} else {
			for (int i = 0; i < 4; i++)
				l[i] = rnd_coord(-10, BIG + 10);
		}
		canvas_full(&c);
		canvas_full(&d);
		draw(&c, l[0], l[1], l[2], l[3]);
		draw(&d, l[2], l[3], l[0], l[1]);
		if (memcmp(c.px, d.px, sizeof(c.px)) && failures++ < 5)
			CHECK(0, "(%g,%g)-(%g,%g) differs from its reverse", l[0], l[1], l[2],
			      l[3]);
	}
	CHECK(failures == 0, "%d of 6000 lines differ from their reverse", failures);
}

/* Major columns (rows when ymajor) in [lo, hi] that do not hold exactly one pixel, and others that
 * hold any. */
static int column_errors(const struct canvas *c, bool ymajor, int lo, int hi)
{
	int bad = 0;

	for (int i = 0; i < BIG; i++) {
		int count = 0;

		for (int j = 0; j < BIG; j++)
			count += (ymajor ? c->px[i * BIG + j] : c->px[j * BIG + i]) == ON;
		bad += count != (i >= lo && i <= hi);
	}
	return bad;
}

/* Exactly one pixel per major-axis column inside the line's extent, in all octants. */
static void test_octants(void)
{
	static struct canvas c;

	for (int n = 0; n < 1600; n++) {
		int oct = n % 8;
		double len = 5.0037 + (double)(rnd() % 3000) / 100,
		       t = (double)(rnd() % 1000) / 1000;
		double du = len * ((oct & 1) ? -1 : 1), dv = len * t * ((oct & 2) ? -1 : 1);
		double dx = (oct & 4) ? dv : du, dy = (oct & 4) ? du : dv;
		double ax = 48.3, ay = 47.7, u = (oct & 4) ? ay : ax, d = (oct & 4) ? dy : dx;

		canvas_full(&c);
		draw(&c, ax, ay, ax + dx, ay + dy);
		int bad = column_errors(&c, oct & 4, (int)ceil(fmin(u, u + d) - 0.5),
					(int)floor(fmax(u, u + d) - 0.5));

		CHECK(bad == 0, "octant %d, d=(%g,%g): %d major columns without exactly one pixel",
		      oct, dx, dy, bad);
	}
}

/* Endpoints at pixel centres are set; a zero-length line draws nothing. */
static void test_endpoints(void)
{
	static struct canvas c;

	for (int n = 0; n < 1000; n++) {
		int ax = (int)(rnd() % BIG), ay = (int)(rnd() % BIG);
		int bx = (int)(rnd() % BIG), by = (int)(rnd() % BIG);

		canvas_full(&c);
		draw(&c, ax + 0.5, ay + 0.5, bx + 0.5, by + 0.5);
		if (ax == bx && ay == by) {
			CHECK(c.px[ay * BIG + ax] == 0, "zero-length line at (%d,%d) drew", ax, ay);
			continue;
		}
		CHECK(c.px[ay * BIG + ax] == ON && c.px[by * BIG + bx] == ON,
		      "(%d,%d)-(%d,%d) misses an endpoint", ax, ay, bx, by);
	}
}

/* The pixels inside a clip window or a small surface equal the full drawing's there. */
static void test_clipped_equals_unclipped(void)
{
	static struct canvas full, part;
	int failures = 0;

	for (int n = 0; n < 4000; n++) {
		double ax = rnd_coord(-30, BIG + 30), ay = rnd_coord(-30, BIG + 30);
		double bx = rnd_coord(-30, BIG + 30), by = rnd_coord(-30, BIG + 30);
		struct raster_rect r = {(int)(rnd() % BIG), (int)(rnd() % BIG), 0, 0};

		r.x1 = r.x0 + 1 + (int)(rnd() % 24);
		r.y1 = r.y0 + 1 + (int)(rnd() % 24);
		canvas_full(&full);
		draw(&full, ax, ay, bx, by);
		if (n % 2)
			canvas_init(&part, BIG, BIG, r);
		else /* a small surface with a clip reaching past it */
			canvas_init(&part, r.x1 < BIG ? r.x1 : BIG, r.y1 < BIG ? r.y1 : BIG,
				    (struct raster_rect){r.x0, r.y0, BIG * 2, BIG * 2});
		draw(&part, ax, ay, bx, by);
		int bad = 0;

		for (int y = 0; y < BIG; y++)
			for (int x = 0; x < BIG; x++) {
				bool in = x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1 &&
					  x < BIG && y < BIG;

				bad += part.px[y * BIG + x] != (in ? full.px[y * BIG + x] : 0);
			}
		if (bad && failures++ < 5)
			CHECK(0, "(%g,%g)-(%g,%g) clip [%d,%d)x[%d,%d): %d pixels differ", ax, ay,
			      bx, by, r.x0, r.x1, r.y0, r.y1, bad);
	}
	CHECK(failures == 0, "%d of 4000 clipped lines differ", failures);
}

/*
 * Exact integers for the huge-endpoint check, written independently of the
 * rasterizer: base 2^16 digits held in int64, only add, multiply and sign.
 */
#define TN 160

struct tn {
	int64_t d[TN];
};

static void tn_norm(struct tn *a)
{
	for (int i = 0; i < TN - 1; i++) {
		int64_t c = a->d[i] >= 0 ? a->d[i] >> 16 : -((-a->d[i] + 65535) >> 16);

		a->d[i] -= c * 65536;
		a->d[i + 1] += c;
	}
}

static int tn_sign(struct tn a)
{
	tn_norm(&a);
	for (int i = TN - 1; i >= 0; i--)
		if (a.d[i])
			return a.d[i] > 0 ? 1 : -1;
	return 0;
}

static int tn_len(const struct tn *a)
{
	int n = TN;

	while (n > 0 && a->d[n - 1] == 0)
		n--;
	return n;
}

static struct tn tn_int(int64_t v)
{
	struct tn r = {{0}};
	int neg = v < 0;
	uint64_t m = neg ? -(uint64_t)v : (uint64_t)v;

	for (int i = 0; i < 4; i++)
		r.d[i] = (int64_t)(m >> (16 * i) & 0xffff) * (neg ? -1 : 1);
	return r;
}

/* floor(256 x + 1/2) for any finite x. */
static struct tn tn_snap(double x)
{
	if (fabs(x) < 0x1p52) {
		double v = 256.0 * x, f = floor(v);

		return tn_int((int64_t)f + (v - f >= 0.5));
	}
	int e, sign = x < 0 ? -1 : 1;
	int64_t m = (int64_t)ldexp(fabs(frexp(x, &e)), 53);
	int shift = e - 53 + 8;
	struct tn r = {{0}};

	for (int i = 0; i < 4; i++)
		r.d[i + shift / 16] = sign * ((m >> (16 * i) & 0xffff) << (shift % 16));
	return r;
}

static struct tn tn_lin(const struct tn *a, int sa, const struct tn *b, int sb)
{
	struct tn r;

	for (int i = 0; i < TN; i++)
		r.d[i] = sa * a->d[i] + sb * b->d[i];
	return r;
}

/* |a| with digits in [0, 2^16); *sign gets a's sign. */
static struct tn tn_abs(struct tn a, int *sign)
{
	*sign = tn_sign(a);
	a = tn_lin(&a, *sign, &a, 0);
	tn_norm(&a);
	return a;
}

static struct tn tn_mul(struct tn a, struct tn b)
{
	struct tn r = {{0}};
	int sa, sb;

	a = tn_abs(a, &sa);
	b = tn_abs(b, &sb);
	int na = tn_len(&a), nb = tn_len(&b);

	for (int i = 0; i < na; i++)
		for (int j = 0; j < nb && i + j < TN; j++)
			r.d[i + j] += a.d[i] * b.d[j];
	return tn_lin(&r, sa * sb, &r, 0);
}

/*
 * Check column i (major axis) of a huge line against the definition:
 * row q is right iff 256 q DU <= V0 DU + (C - U0) DV < 256 (q + 1) DU,
 * i.e. DU (V0 - 256 q) + DV (C - U0) is >= 0 and the same with q + 1 is < 0
 * (DU > 0). q = INT64_MIN means "no pixel": then the row must be outside
 * [qlo, qhi) or C outside [U0, U1].
 */
struct huge {
	struct tn u0, v0, u1, du, dv;
};

static int huge_eval(const struct huge *h, int64_t i, int64_t q)
{
	struct tn c = tn_int(256 * i + 128), vq = tn_int(256 * q);
	struct tn cu = tn_lin(&c, 1, &h->u0, -1), vd = tn_lin(&h->v0, 1, &vq, -1);
	struct tn a = tn_mul(h->du, vd), b = tn_mul(h->dv, cu);

	return tn_sign(tn_lin(&a, 1, &b, 1));
}

static bool huge_column_ok(const struct huge *h, int64_t i, int64_t q, int64_t qlo, int64_t qhi)
{
	struct tn c = tn_int(256 * i + 128);
	struct tn s0 = tn_lin(&c, 1, &h->u0, -1), s1 = tn_lin(&h->u1, 1, &c, -1);
	bool inside = tn_sign(s0) >= 0 && tn_sign(s1) >= 0;

	if (q != INT64_MIN)
		return inside && huge_eval(h, i, q) >= 0 && huge_eval(h, i, q + 1) < 0;
	return !inside || huge_eval(h, i, qlo) < 0 || huge_eval(h, i, qhi) >= 0;
}

static struct huge huge_make(double ax, double ay, double bx, double by, bool *xmajor)
{
	struct tn x0 = tn_snap(ax), y0 = tn_snap(ay), x1 = tn_snap(bx), y1 = tn_snap(by);
	struct tn dx = tn_lin(&x1, 1, &x0, -1), dy = tn_lin(&y1, 1, &y0, -1);
	struct tn sum = tn_lin(&dx, 1, &dy, 1), dif = tn_lin(&dx, 1, &dy, -1);
	/* |dx| >= |dy| iff (dx + dy)(dx - dy) >= 0 */
	struct huge h;

	*xmajor = tn_sign(tn_mul(sum, dif)) >= 0;
	h = *xmajor ? (struct huge){x0, y0, x1, dx, dy} : (struct huge){y0, x0, y1, dy, dx};
	if (tn_sign(h.du) < 0) {
		struct tn t = h.u0;

		h.u0 = h.u1;
		h.u1 = t;
		h.v0 = tn_lin(&h.v0, 1, &h.dv, 1);
		h.du = tn_lin(&h.du, -1, &h.du, 0);
		h.dv = tn_lin(&h.dv, -1, &h.dv, 0);
	}
	return h;
}

#define IN0 8 /* the clip of the huge-line checks: [IN0, IN1)^2 */
#define IN1 (BIG - 8)

static void canvas_inset(struct canvas *c)
{
	canvas_init(c, BIG, BIG, (struct raster_rect){IN0, IN0, IN1, IN1});
}

static bool inside(int i)
{
	return i >= IN0 && i < IN1;
}

/*
 * Verify every major column of an inset canvas: nothing outside the clip,
 * and inside it what the definition says. Returns the number of bad columns.
 */
static int huge_check(const struct canvas *c, double ax, double ay, double bx, double by,
		      int *visible)
{
	bool xmajor;
	struct huge h = huge_make(ax, ay, bx, by, &xmajor);
	int bad = 0;

	for (int i = 0; i < BIG; i++) {
		int64_t q = INT64_MIN;
		int count = 0, outside = 0;

		for (int j = 0; j < BIG; j++) {
			if ((xmajor ? c->px[j * BIG + i] : c->px[i * BIG + j]) != ON)
				continue;
			q = j;
			count++;
			outside += !inside(i) || !inside(j);
		}
		*visible += count;
		if (outside || count > 1)
			bad++;
		else if (inside(i))
			bad += !huge_column_ok(&h, i, q, IN0, IN1);
	}
	return bad;
}

static double rnd_huge(void)
{
	static const double mags[] = {0x1p21, 0x1p24,  0x1p31,	0x1p40, 0x1p53, 0x1p64,
				      1e30,   0x1p120, FLT_MAX, 1e300,	DBL_MAX};
	double m = mags[rnd() % (sizeof(mags) / sizeof(mags[0]))];
	double f = (double)(rnd() % 1000000) / 1000000;

	return (rnd() % 2 ? -1 : 1) * m * (m == DBL_MAX ? 1 : 0.5 + f);
}

/* Far endpoints around a point on the window, on both sides or one. */
static void test_huge_endpoints(void)
{
	static struct canvas c;
	int failures = 0, visible = 0;

	for (int n = 0; n < 600; n++) {
		double px = rnd_coord(0, BIG), py = rnd_coord(0, BIG);
		double dx = rnd_huge(), dy = rnd_huge() * 0.5 * (double)(rnd() % 3);
		double ax = px + dx, ay = py + dy, bx = px - dx * (n % 3 ? 1 : 1e-30),
		       by = py - dy * (n % 3 ? 1 : 1e-30);

		if (n % 5 == 0) { /* the classic corner cases: both coordinates extreme */
			ax = -FLT_MAX;
			ay = (n % 2 ? -1 : 1) * FLT_MAX;
			bx = FLT_MAX;
			by = (n % 2 ? 1 : -1) * FLT_MAX * (1 - (double)(n % 7) * 1e-9);
		}
		canvas_inset(&c);
		CHECK(draw(&c, ax, ay, bx, by) == 0, "huge line refused");
		int bad = huge_check(&c, ax, ay, bx, by, &visible);

		if (bad && failures++ < 5)
			CHECK(0, "(%a,%a)-(%a,%a): %d columns wrong", ax, ay, bx, by, bad);
	}
	CHECK(failures == 0, "%d of 600 huge lines wrong", failures);
	CHECK(visible > 600 * 20, "only %d pixels visible: the test draws too little", visible);
}

/* Lines of 2^24 px and more, seen through a window, against the exact check. */
static void test_long_lines(void)
{
	static struct canvas c;
	int failures = 0, visible = 0;

	for (int n = 0; n < 300; n++) {
		double len = (n % 3 ? 0x1p24 : 0x1p14) * (1 + (double)(rnd() % 60)),
		       t = (double)(rnd() % 100000) / 100000;
		double ax = rnd_coord(0, BIG) - len * t, ay = rnd_coord(0, BIG);
		double bx = ax + len, by = ay + (double)((int64_t)(rnd() % 200) - 100) * 0.37;

		if (n % 2) {
			double s = ax;

			ax = ay;
			ay = s;
			s = bx;
			bx = by;
			by = s;
		}
		canvas_inset(&c);
		draw(&c, ax, ay, bx, by);
		int bad = huge_check(&c, ax, ay, bx, by, &visible);

		if (bad && failures++ < 5)
			CHECK(0, "(%a,%a)-(%a,%a): %d columns wrong", ax, ay, bx, by, bad);
	}
	CHECK(failures == 0, "%d of 300 long lines wrong", failures);
	CHECK(visible > 300 * 30, "only %d pixels visible", visible);
}

/*
 * Exact ties far from the origin: through (0, y) with slope 2/q (q = 3, 5,
 * 7) every q-th column centre falls on a row boundary; endpoints 2^50 .. 2^58
 * px away make DU exceed 2^62, so the wide loop decides the ties.
 */
static void test_huge_ties(void)
{
	static struct canvas c, d;
	int failures = 0, visible = 0;

	for (int n = 0; n < 400; n++) {
		double k = ldexp(1, 50 + (int)(rnd() % 9)), q = (double)(3 + 2 * (rnd() % 3));
		double y = 16 * (double)(rnd() % 6), sy = rnd() % 2 ? 1 : -1;
		double ax = -q * k, ay = y - sy * 2 * k, bx = rnd() % 2 ? 0 : q * k,
		       by = bx ? y + sy * 2 * k : y;

		if (n % 2) {
			double t = ax;

			ax = ay;
			ay = t;
			t = bx;
			bx = by;
			by = t;
		}
		canvas_inset(&c);
		canvas_inset(&d);
		draw(&c, ax, ay, bx, by);
		draw(&d, bx, by, ax, ay);
		int bad = huge_check(&c, ax, ay, bx, by, &visible);

		bad += memcmp(c.px, d.px, sizeof(c.px)) != 0;
		if (bad && failures++ < 5)
			CHECK(0, "(%a,%a)-(%a,%a): %d columns wrong", ax, ay, bx, by, bad);
	}
	CHECK(failures == 0, "%d of 400 tie lines wrong", failures);
	CHECK(visible > 400 * 20, "only %d pixels visible", visible);
}

/* The oracle's independent exact Bresenham agrees on lines of every magnitude. */
static void test_vs_oracle(void)
{
	static struct canvas c;
	struct oracle_mask *m = oracle_mask_create(BIG, BIG);
	int failures = 0;

	for (int n = 0; n < 1500 && m; n++) {
		double scale = ldexp(1, (int)(rnd() % 120)) * (n % 3 == 0 ? 1e-30 : 1);
		double ax =
			rnd_coord(0, BIG) + scale * (double)((int64_t)(rnd() % 2001) - 1000) / 7;
		double ay =
			rnd_coord(0, BIG) + scale * (double)((int64_t)(rnd() % 2001) - 1000) / 7;
		double bx = rnd_coord(0, BIG) - (ax - BIG / 2),
		       by = rnd_coord(0, BIG) - (ay - BIG / 2);
		int bad = 0;

		memset(m->v, ORACLE_OUT, BIG * BIG);
		oracle_line(m, (struct oracle_pt){ax, ay}, (struct oracle_pt){bx, by});
		canvas_full(&c);
		draw(&c, ax, ay, bx, by);
		for (int i = 0; i < BIG * BIG; i++)
			bad += (c.px[i] == ON) != (m->v[i] == ORACLE_IN);
		if (bad && failures++ < 5)
			CHECK(0, "(%a,%a)-(%a,%a): %d pixels differ from the oracle", ax, ay, bx,
			      by, bad);
	}
	CHECK(m && failures == 0, "%d of 1500 lines differ from the oracle", failures);
	oracle_mask_destroy(m);
}

static int draw_aa(struct canvas *c, struct oracle_pt a, struct oracle_pt b)
{
	struct raster_style st = raster_style_default();

	st.aa = RASTER_AA_EXACT;
	st.color = ON;
	st.line_width = 0;
	return raster_draw_line(ctx, &c->s, (struct raster_point){a.x, a.y},
				(struct raster_point){b.x, b.y}, &st);
}

/* Largest channel error of the surface against the exact area of p -> q's 1 px rectangle. */
static double aa_error(const struct canvas *c, struct oracle_pt p, struct oracle_pt q)
{
	struct oracle_pt r[4];
	struct oracle_image *img = oracle_image_create(BIG, BIG);
	struct oracle_error e = {.max = INFINITY};
	uint32_t n = 4;

	oracle_segment_rect(r, p, q, 0.5);
	if (img && oracle_area(img, r, &n, 1) == 0)
		oracle_compare(c->px, BIG, img, ON, 0, &e);
	oracle_image_destroy(img);
	return e.max;
}

/*
 * Lines on the surface, and lines through far endpoints whose differences
 * lie below, at and beyond 2^400 (or overflow), against the rectangle of
 * the part on the surface (the far ones cut to [-8, BIG + 8]^2 by hand,
 * which is exact for these diagonals and horizontals).
 */
static void test_aa_vs_area(void)
{
	static struct canvas c;
	const double fars[] = {0x1p398, 0x1p399, 0x1p400, DBL_MAX};
	int failures = 0;

	for (int n = 0; n < 400; n++) {
		struct oracle_pt a = {rnd_coord(-4, BIG + 4), rnd_coord(-4, BIG + 4)};
		struct oracle_pt b = {rnd_coord(-4, BIG + 4), rnd_coord(-4, BIG + 4)};

		canvas_full(&c);
		if (a.x == b.x && a.y == b.y)
			continue;
		CHECK(draw_aa(&c, a, b) == 0, "AA line refused");
		double e = aa_error(&c, a, b);
		if (e > 1.5 && failures++ < 5)
			CHECK(0, "(%a,%a)-(%a,%a): max error %.2f/255", a.x, a.y, b.x, b.y, e);
	}
	for (int k = 0; k < 4; k++) {
		double L = fars[k];
		const struct oracle_pt far[2][2] = {{{-L, -L}, {L, L}}, {{L, 40.25}, {-L, 40.25}}};
		const struct oracle_pt near[2][2] = {{{-8, -8}, {BIG + 8, BIG + 8}},
						     {{BIG + 8, 40.25}, {-8, 40.25}}};

		for (int j = 0; j < 2; j++) {
			canvas_full(&c);
			CHECK(draw_aa(&c, far[j][0], far[j][1]) == 0, "far AA line refused");
			double e = aa_error(&c, near[j][0], near[j][1]);
			if (e > 1.5 && failures++ < 5)
				CHECK(0, "far %a line %d: max error %.2f/255", L, j, e);
		}
	}
	CHECK(failures == 0, "%d AA lines off their exact area", failures);
}

static void test_nonfinite(void)
{
	static struct canvas c;
	const double bad[] = {NAN, INFINITY, -INFINITY};

	canvas_full(&c);
	for (int i = 0; i < 3; i++) {
		CHECK(draw(&c, bad[i], 1, 50, 50) == -EINVAL, "x0 %g accepted", bad[i]);
		CHECK(draw(&c, 1, bad[i], 50, 50) == -EINVAL, "y0 %g accepted", bad[i]);
		CHECK(draw(&c, 1, 1, bad[i], 50) == -EINVAL, "x1 %g accepted", bad[i]);
		CHECK(draw(&c, 1, 1, 50, bad[i]) == -EINVAL, "y1 %g accepted", bad[i]);
	}
	int set = 0;

	for (int i = 0; i < BIG * BIG; i++)
		set += c.px[i] != 0;
	CHECK(set == 0, "%d pixels drawn by rejected lines", set);
}

/* A translucent colour is blended SRC_OVER, premultiplied. */
static void test_blend(void)
{
	static struct canvas c;
	struct raster_style st = raster_style_default();

	canvas_full(&c);
	for (int i = 0; i < BIG * BIG; i++)
		c.px[i] = 0xff000080;
	st.aa = RASTER_AA_NONE;
	st.color = 0x80ff0000;
	raster_draw_line(ctx, &c.s, (struct raster_point){0.5, 3.5},
			 (struct raster_point){10.5, 3.5}, &st);
	uint32_t p = c.px[3 * BIG + 5];
	/* 0.502 * 255 + 0.498 * 0 red, 0.498 * 128 blue, opaque */
	CHECK(p >> 24 == 0xff && (p >> 16 & 255) >= 127 && (p >> 16 & 255) <= 129 &&
		      (p & 255) >= 63 && (p & 255) <= 65,
	      "blend gave %08x", p);
}

/* SRC_OVER of premultiplied src onto dst, channel by channel in double. */
static uint32_t over_ref(uint32_t src, uint32_t dst)
{
	double ia = 1 - (src >> 24) / 255.0;
	uint32_t out = 0;

	for (int sh = 0; sh < 32; sh += 8)
		out |= (uint32_t)lround((src >> sh & 255) + (dst >> sh & 255) * ia) << sh;
	return out;
}

/*
 * Lines of translucent colours (and opaque ones, which are stored) over a
 * varied background: each writes exactly the pixels the same line in
 * opaque white does (the definition, test_matches_definition), each of
 * them the double-precision SRC_OVER of the premultiplied colour within
 * one step, and leaves every other pixel as it was.
 */
static void test_translucent_walk(void)
{
	static struct canvas mask, c;
	struct raster_style st = raster_style_default();
	int bad = 0, drawn = 0;

	st.aa = RASTER_AA_NONE;
	for (int k = 0; k < 400; k++) {
		double x0 = rnd_coord(-8, BIG + 8), y0 = rnd_coord(-8, BIG + 8);
		double x1 = rnd_coord(-8, BIG + 8), y1 = rnd_coord(-8, BIG + 8);
		uint32_t a = k % 4 == 0 ? 255 : (uint32_t)(rnd() % 255);
		uint32_t rgb = (uint32_t)rnd() & 0xffffffu, src;

		canvas_full(&mask);
		canvas_full(&c);
		draw(&mask, x0, y0, x1, y1);
		for (int i = 0; i < BIG * BIG; i++)
			c.px[i] = 0xff000000u | (uint32_t)(i * 2654435761u >> 8);
		st.color = a << 24 | rgb;
		raster_draw_line(ctx, &c.s, (struct raster_point){x0, y0},
				 (struct raster_point){x1, y1}, &st);
		src = a << 24;
		for (int sh = 0; sh < 24; sh += 8)
			src |= (uint32_t)lround((rgb >> sh & 255) * a / 255.0) << sh;
		for (int i = 0; i < BIG * BIG; i++) {
			uint32_t bg = 0xff000000u | (uint32_t)(i * 2654435761u >> 8);
			uint32_t want = mask.px[i] ? over_ref(src, bg) : bg;

			drawn += mask.px[i] != 0;
			for (int sh = 0; sh < 32; sh += 8) {
				int d = (int)(c.px[i] >> sh & 255) - (int)(want >> sh & 255);

				bad += abs(d) > 1;
			}
		}
	}
	CHECK(drawn > 4000, "only %d pixels drawn", drawn);
	CHECK(bad == 0, "%d channels off the SRC_OVER reference", bad);
}

/*
 * An antialiased line is the fill of its 1 px rectangle, bit for bit:
 * lines of every length (down to 2^-15 px) and direction, on the
 * surface, across its sides and its clip's, in every operator,
 * translucent and opaque, over a varied background, give the pixels
 * raster_fill_polygon gives their quad, its corners the ends offset by
 * half the unit normal (as line_aa.c makes them); without a context each
 * is refused. Ends within 2 px of the surface, which the line keeps uncut;
 * a quarter of the lines along a side of the clip, within 1.5 px of it on
 * either side, where the line is dropped, clipped or drawn whole.
 */
static void test_aa_line_is_its_quad(void)
{
	static struct canvas line, quad;
	int bad = 0;

	for (int k = 0; k < 2400; k++) {
		double len = k % 3 == 0 ? ldexp(1, -(int)(rnd() % 16)) : rnd_coord(0, 40);
		double t = rnd_coord(0, 7), x0 = rnd_coord(-2, BIG + 2), y0 = rnd_coord(-2, BIG + 2);
		struct raster_point a = {x0, y0}, b = {x0 + len * cos(t), y0 + len * sin(t)};
		struct raster_rect clip = {0, 0, BIG, BIG};
		struct raster_style st = raster_style_default();
		uint32_t four = 4;

		if (k & 4)
			clip = (struct raster_rect){(int)(rnd() % 40), (int)(rnd() % 40),
						    48 + (int)(rnd() % 48), 48 + (int)(rnd() % 48)};
		if (k & 16) {
			/* along a side of the clip, within 1.5 px of it, either side */
			int side = (int)(rnd() % 4);
			double at = (side & 1 ? side & 2 ? clip.y1 : clip.y0
					      : side & 2 ? clip.x1 : clip.x0) + rnd_coord(-1.5, 1.5);
			double off = rnd_coord(-1, 1);

			if (side & 1)
				a.y = at, b.y = at + off;
			else
				a.x = at, b.x = at + off;
		}
		b.x = fmin(fmax(b.x, -2), BIG + 2);
		b.y = fmin(fmax(b.y, -2), BIG + 2);

		double dx = b.x - a.x, dy = b.y - a.y, l = sqrt(dx * dx + dy * dy);
		struct raster_point n = {-(dy / l) / 2, (dx / l) / 2};
		struct raster_point q[4] = {
			{a.x + n.x, a.y + n.y}, {b.x + n.x, b.y + n.y},
			{b.x - n.x, b.y - n.y}, {a.x - n.x, a.y - n.y},
		};

		if (l == 0)
			continue;
		canvas_init(&line, BIG, BIG, clip);
		canvas_init(&quad, BIG, BIG, clip);
		for (int i = 0; i < BIG * BIG; i++)
			line.px[i] = quad.px[i] = (uint32_t)(i * 2654435761u) & 0x7f7f7f7fu;
		st.aa = RASTER_AA_EXACT;
		st.rule = RASTER_FILL_NONZERO;
		st.blend = (enum raster_blend)(k % RASTER_BLEND_COUNT);
		st.color = (k & 8 ? 0xff000000u : 0x80000000u) | ((uint32_t)rnd() & 0xffffffu);
		CHECK(raster_draw_line(NULL, &line.s, a, b, &st) == -EINVAL, "line without ctx");
		CHECK(raster_draw_line(ctx, &line.s, a, b, &st) == 0, "line refused");
		CHECK(raster_fill_polygon(ctx, &quad.s, q, &four, 1, &st) == 0, "quad refused");
		for (int i = 0; i < BIG * BIG; i++) {
			bool same = line.px[i] == quad.px[i];

			if (!same && bad++ < 5)
				CHECK(0, "(%a,%a)-(%a,%a) op %d: pixel %d, %08x, not the quad's %08x",
				      a.x, a.y, b.x, b.y, st.blend, i, line.px[i], quad.px[i]);
		}
	}
	CHECK(bad == 0, "%d pixels off the quad's", bad);
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_matches_definition);
	RUN(test_symmetric);
	RUN(test_octants);
	RUN(test_endpoints);
	RUN(test_clipped_equals_unclipped);
	RUN(test_huge_endpoints);
	RUN(test_long_lines);
	RUN(test_huge_ties);
	RUN(test_vs_oracle);
	RUN(test_aa_vs_area);
	RUN(test_nonfinite);
	RUN(test_blend);
	RUN(test_translucent_walk);
	RUN(test_aa_line_is_its_quad);
	raster_ctx_destroy(ctx);
	return check_done();
}
