/* SPDX-License-Identifier: MIT */
/*
 * Wide lines, polylines and antialiased hairlines: covered areas against
 * closed forms (rectangles, caps, joins, rings), per-pixel coverage against
 * the oracle's exact area, far endpoints against near ones on the same
 * exact line, and round caps and joins far wider than the canvas against
 * their discs, a larger surface and a bound on their outline.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../check.h"
#include "../oracle/oracle.h"
#include "raster.h"

#define SIDE 128

struct canvas {
	uint32_t px[SIDE * SIDE];
	struct raster_surface s;
};

static struct raster_ctx *ctx;
static struct canvas cv;

static void clear(void)
{
	memset(cv.px, 0, sizeof(cv.px));
	cv.s = (struct raster_surface){.pixels = cv.px,
				       .width = SIDE,
				       .height = SIDE,
				       .stride = SIDE,
				       .clip = {0, 0, SIDE, SIDE}};
}

static struct raster_style pen(double width, enum raster_cap cap, enum raster_join join)
{
	struct raster_style st = raster_style_default();

	st.line_width = width;
	st.cap = cap;
	st.join = join;
	return st;
}

/* Covered area in px^2: opaque white on transparent black leaves coverage in alpha. */
static double area(void)
{
	double sum = 0;

	for (int i = 0; i < SIDE * SIDE; i++)
		sum += (cv.px[i] >> 24) / 255.0;
	return sum;
}

static int line(double x0, double y0, double x1, double y1, const struct raster_style *st)
{
	return raster_draw_line(ctx, &cv.s, (struct raster_point){x0, y0},
				(struct raster_point){x1, y1}, st);
}

static int poly(const struct raster_point *p, uint32_t n, bool closed,
		const struct raster_style *st)
{
	return raster_stroke_polyline(ctx, &cv.s, p, n, closed, st);
}

/* Max per-pixel error (in 1/255) of the canvas against the exact area of a quadrilateral. */
static double error_vs_quad(const struct oracle_pt q[4])
{
	struct oracle_image *img = oracle_image_create(SIDE, SIDE);
	struct oracle_error err = {0};
	uint32_t count = 4;

	oracle_area(img, q, &count, 1);
	oracle_compare(cv.px, SIDE, img, 0xffffffff, 0, &err);
	oracle_image_destroy(img);
	return err.max;
}

/* The rectangle of half width h around a -> b, as the oracle sees it. */
static void quad_of(double ax, double ay, double bx, double by, double h, struct oracle_pt q[4])
{
	double len = hypot(bx - ax, by - ay), nx = -(by - ay) / len * h, ny = (bx - ax) / len * h;

	q[0] = (struct oracle_pt){ax + nx, ay + ny};
	q[1] = (struct oracle_pt){bx + nx, by + ny};
	q[2] = (struct oracle_pt){bx - nx, by - ny};
	q[3] = (struct oracle_pt){ax - nx, ay - ny};
}

static uint64_t rng_state = 0x2545f4914f6cdd1du;

static double rnd(double lo, double hi)
{
	rng_state ^= rng_state << 13;
	rng_state ^= rng_state >> 7;
	rng_state ^= rng_state << 17;
	return lo + (hi - lo) * (double)(rng_state >> 11) / 0x1p53;
}

/* A horizontal wide line covers exactly its rectangle, pixel by pixel. */
static void test_horizontal_is_rectangle(void)
{
	struct raster_style st = pen(6.4, RASTER_CAP_BUTT, RASTER_JOIN_MITER);
	struct oracle_pt q[4];

	clear();
	CHECK(line(10.3, 40.7, 90.9, 40.7, &st) == 0, "draw failed");
	CHECK(fabs(area() - 80.6 * 6.4) < 0.5, "area %.3f, rectangle %.3f", area(), 80.6 * 6.4);
	quad_of(10.3, 40.7, 90.9, 40.7, 3.2, q);
	double e = error_vs_quad(q);

	CHECK(e <= 1.0, "max pixel error %.2f/255", e);
}

/* Any wide butt line is its rotated rectangle, and so is the AA hairline at width 1. */
static void test_random_lines_are_rectangles(void)
{
	double worst = 0;

	for (int n = 0; n < 200; n++) {
		double w = n % 4 ? rnd(1.5, 20) : 0.5;
		struct raster_style st = pen(w, RASTER_CAP_BUTT, RASTER_JOIN_MITER);
		double ax = rnd(-20, SIDE + 20), ay = rnd(-20, SIDE + 20);
		double bx = rnd(-20, SIDE + 20), by = rnd(-20, SIDE + 20);
		struct oracle_pt q[4];

		clear();
		line(ax, ay, bx, by, &st);
		quad_of(ax, ay, bx, by, w > 1 ? w / 2 : 0.5, q);
		worst = fmax(worst, error_vs_quad(q));
	}
	/* the fill snaps vertices to 1/256 px: up to 1.5/255 besides the 8-bit rounding */
	CHECK(worst <= 2.0, "max pixel error %.2f/255", worst);
}

/*
 * AA hairline: total coverage = length x 1, up to the fill's 1/256 px
 * vertex snap (which can widen the 1 px rectangle by 1/256 along its length).
 */
static void test_aa_hairline_length(void)
{
	struct raster_style st = raster_style_default();
	double worst = 0;

	for (int n = 0; n < 200; n++) {
		double ax = rnd(5, SIDE - 5), ay = rnd(5, SIDE - 5), bx = rnd(5, SIDE - 5),
		       by = rnd(5, SIDE - 5);

		clear();
		line(ax, ay, bx, by, &st);
		double len = hypot(bx - ax, by - ay);

		worst = fmax(worst, fabs(area() - len) / (len / 256 + 0.05));
	}
	CHECK(worst <= 1, "coverage differs from length by %.2f x (length / 256 + 0.05)", worst);
}

/* Caps: round adds a half disc per end, square w^2 / 2 per end, butt nothing. */
static void test_caps(void)
{
	const double w = 12, len = 60;
	struct raster_style butt = pen(w, RASTER_CAP_BUTT, RASTER_JOIN_MITER);
	struct raster_style round = pen(w, RASTER_CAP_ROUND, RASTER_JOIN_MITER);
	struct raster_style square = pen(w, RASTER_CAP_SQUARE, RASTER_JOIN_MITER);

	clear();
	line(34.25, 64.5, 34.25 + len, 64.5, &butt);
	CHECK(fabs(area() - len * w) < 0.5, "butt %.3f vs %.3f", area(), len * w);
	clear();
	line(34.25, 64.5, 34.25 + len, 64.5, &round);
	double r = w / 2, want = len * w + M_PI * r * r;

	CHECK(fabs(area() - want) < 0.5, "round %.3f vs %.3f", area(), want);
	clear();
	line(34.25, 64.5, 34.25 + len, 64.5, &square);
	CHECK(fabs(area() - (len + w) * w) < 0.5, "square %.3f vs %.3f", area(), (len + w) * w);
	/* the same along a diagonal, where square caps are not axis-aligned */
	clear();
	line(30, 30, 30 + len / M_SQRT2, 30 + len / M_SQRT2, &square);
	CHECK(fabs(area() - (len + w) * w) < 0.5, "diagonal square %.3f vs %.3f", area(),
	      (len + w) * w);
	clear();
	line(30, 30, 30 + len / M_SQRT2, 30 + len / M_SQRT2, &round);
	CHECK(fabs(area() - want) < 0.5, "diagonal round %.3f vs %.3f", area(), want);
}

/* Zero-length segments and subpaths: a dot for round and square caps, nothing for butt. */
static void test_dots(void)
{
	const double w = 10;
	struct raster_style round = pen(w, RASTER_CAP_ROUND, RASTER_JOIN_MITER);
	struct raster_style square = pen(w, RASTER_CAP_SQUARE, RASTER_JOIN_MITER);
	struct raster_style butt = pen(w, RASTER_CAP_BUTT, RASTER_JOIN_MITER);
	struct raster_point same[3] = {{50.3, 60.1}, {50.3, 60.1}, {50.3, 60.1}};

	clear();
	line(50.3, 60.1, 50.3, 60.1, &round);
	CHECK(fabs(area() - M_PI * 25) < 0.3, "round dot %.3f vs %.3f", area(), M_PI * 25);
	clear();
	line(50.3, 60.1, 50.3, 60.1, &square);
	CHECK(fabs(area() - w * w) < 0.3, "square dot %.3f vs %.3f", area(), w * w);
	clear();
	line(50.3, 60.1, 50.3, 60.1, &butt);
	CHECK(area() == 0, "butt dot drew %.3f", area());
	clear();
	poly(same, 3, false, &round);
	CHECK(fabs(area() - M_PI * 25) < 0.3, "zero-length subpath %.3f", area());
	clear();
	poly(same, 3, false, &butt);
	CHECK(area() == 0, "butt zero-length subpath drew %.3f", area());
}

/*
 * A right-angle corner of width 8: miter fills the corner square (640 px^2),
 * bevel half of it (632), round a quarter disc (624 + 4 pi). The miter
 * ratio of 90 degrees is sqrt 2, so a limit just below it bevels.
 */
static void test_joins(void)
{
	struct raster_point p[3] = {{10, 10}, {50, 10}, {50, 50}};
	struct {
		enum raster_join join;
		double limit, want;
	} cases[] = {
		{RASTER_JOIN_MITER, 4, 640},
		{RASTER_JOIN_MITER, 1.42, 640},
		{RASTER_JOIN_MITER, 1.41, 632},
		{RASTER_JOIN_BEVEL, 4, 632},
		{RASTER_JOIN_ROUND, 4, 624 + 4 * M_PI},
	};

	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		struct raster_style st = pen(8, RASTER_CAP_BUTT, cases[i].join);

		st.miter_limit = cases[i].limit;
		clear();
		CHECK(poly(p, 3, false, &st) == 0, "stroke failed");
		CHECK(fabs(area() - cases[i].want) < 0.3, "join %d limit %.2f: %.3f vs %.3f",
		      cases[i].join, cases[i].limit, area(), cases[i].want);
	}
}

/*
 * At 0.1 degrees between the segments the miter would reach 1146 half
 * widths: a limit of 4 bevels and the area stays that of the two arms; a
 * limit of 2000 keeps the miter, whose spike fills the rest of the row.
 */
static void test_sharp_miter(void)
{
	const double w = 4, len = 80, a = 0.1 * M_PI / 180;
	struct raster_point p[3] = {
		{20, 64}, {20 + len, 64}, {20 + len - len * cos(a), 64 + len * sin(a)}};
	struct raster_style st = pen(w, RASTER_CAP_BUTT, RASTER_JOIN_MITER);

	clear();
	poly(p, 3, false, &st);
	double bevel = area();

	CHECK(bevel <= 2 * len * w && bevel >= len * w, "bevelled area %.3f out of [%g, %g]", bevel,
	      len * w, 2 * len * w);
	CHECK(bevel < len * w + len * len * sin(a) + w * w, "bevelled area %.3f too big", bevel);
	st.miter_limit = 2000;
	clear();
	poly(p, 3, false, &st);
	CHECK(area() > bevel + 50, "miter %.3f not beyond bevel %.3f", area(), bevel);
}

/* A closed square ring of width 4 is outer minus inner square; open, it misses one corner. */
static void test_closed(void)
{
	struct raster_point p[5] = {{40, 40}, {80, 40}, {80, 80}, {40, 80}, {40, 40}};
	struct raster_style st = pen(4, RASTER_CAP_BUTT, RASTER_JOIN_MITER);

	clear();
	poly(p, 4, true, &st);
	CHECK(fabs(area() - (44 * 44 - 36 * 36)) < 0.3, "closed %.3f vs %d", area(),
	      44 * 44 - 36 * 36);
	clear();
	poly(p, 5, true, &st);
	CHECK(fabs(area() - (44 * 44 - 36 * 36)) < 0.3, "closed, repeated end %.3f", area());
	clear();
	poly(p, 5, false, &st);
	CHECK(fabs(area() - (44 * 44 - 36 * 36 - 4)) < 0.3, "open %.3f vs %d", area(),
	      44 * 44 - 36 * 36 - 4);
}

/*
 * Far endpoints on the same exact line as near ones (through the origin,
 * slope 1/2 and 3/8 scaled by powers of two) give the same pixels.
 */
/* Largest alpha difference between the canvas and a saved image. */
static int max_difference(const uint32_t *img)
{
	int worst = 0;

	for (int i = 0; i < SIDE * SIDE; i++) {
		int d = abs((int)(cv.px[i] >> 24) - (int)(img[i] >> 24));

		worst = d > worst ? d : worst;
	}
	return worst;
}

static void test_far_endpoints(void)
{
	static uint32_t near[SIDE * SIDE];
	const double widths[] = {0, 1, 7.5};
	const double scales[] = {0x1p40, 0x1p100, 0x1p126, 0x1p900};
	int worst = 0;

	for (int n = 0; n < 24; n++) {
		double sx = n % 2 ? 8 : 2, sy = n % 2 ? 3 : 1, m = scales[n / 6];
		struct raster_style st = pen(widths[n / 2 % 3], RASTER_CAP_BUTT, RASTER_JOIN_MITER);

		clear();
		line(-sx * 256, -sy * 256, sx * 256, sy * 256, &st);
		memcpy(near, cv.px, sizeof(near));
		clear();
		CHECK(line(-sx * m, -sy * m, sx * m, sy * m, &st) == 0, "refused");
		worst = max_difference(near) > worst ? max_difference(near) : worst;
	}
	CHECK(worst <= 3, "far endpoints change a pixel by %d/255", worst);
}

/*
 * The stroke as a union of independently built pieces (a rectangle per
 * segment, a triangle, quadrilateral or disc per join, a square or disc per
 * cap), each wound counterclockwise, sampled by the oracle under nonzero.
 */
struct pieces {
	struct oracle_pt pts[16384];
	uint32_t counts[256], npts, n;
};

static void piece_add(struct pieces *ps, const struct oracle_pt *p, uint32_t n)
{
	double a = 0;
	struct oracle_pt *dst = ps->pts + ps->npts;

	for (uint32_t i = 0, j = n - 1; i < n; j = i++)
		a += p[j].x * p[i].y - p[i].x * p[j].y;
	for (uint32_t i = 0; i < n; i++)
		dst[i] = a >= 0 ? p[i] : p[n - 1 - i];
	ps->counts[ps->n++] = n;
	ps->npts += n;
}

/* The half disc at the end p of the segment from q, on the far side of p. */
static void piece_half_disc(struct pieces *ps, struct raster_point p, struct raster_point q,
			    double r)
{
	struct oracle_pt pts[257];
	double a = atan2(q.y - p.y, q.x - p.x) + M_PI / 2;

	for (int i = 0; i <= 256; i++)
		pts[i] = (struct oracle_pt){p.x + r * cos(a + M_PI * i / 256),
					    p.y + r * sin(a + M_PI * i / 256)};
	piece_add(ps, pts, 257);
}

static void piece_join(struct pieces *ps, struct raster_point p, struct raster_point a,
		       struct raster_point b, double h, const struct raster_style *st)
{
	double ux = (p.x - a.x) / hypot(p.x - a.x, p.y - a.y),
	       uy = (p.y - a.y) / hypot(p.x - a.x, p.y - a.y);
	double vx = (b.x - p.x) / hypot(b.x - p.x, b.y - p.y),
	       vy = (b.y - p.y) / hypot(b.x - p.x, b.y - p.y);
	double side = ux * vy - uy * vx > 0 ? -h : h, dot = ux * vx + uy * vy;
	struct oracle_pt e0 = {p.x - uy * side, p.y + ux * side},
			 e1 = {p.x - vy * side, p.y + vx * side};
	/* the miter tip: where the outer edges meet */
	double t = (e1.x - e0.x) * vy - (e1.y - e0.y) * vx, den = ux * vy - uy * vx;
	struct oracle_pt tip = {e0.x + ux * t / den, e0.y + uy * t / den};
	double ratio = 1 / sqrt((1 + dot) / 2);

	if (st->join == RASTER_JOIN_ROUND) { /* the sector between the outer corners */
		double a0 = atan2(e0.y - p.y, e0.x - p.x), a1 = atan2(e1.y - p.y, e1.x - p.x);
		double sweep = remainder(a1 - a0, 2 * M_PI);
		struct oracle_pt q[258] = {{p.x, p.y}};

		for (int i = 0; i <= 256; i++)
			q[i + 1] = (struct oracle_pt){p.x + h * cos(a0 + sweep * i / 256),
						      p.y + h * sin(a0 + sweep * i / 256)};
		piece_add(ps, q, 258);
	} else if (st->join == RASTER_JOIN_MITER && ratio <= st->miter_limit) {
		struct oracle_pt q[4] = {{p.x, p.y}, e0, tip, e1};

		piece_add(ps, q, 4);
	} else {
		struct oracle_pt q[3] = {{p.x, p.y}, e0, e1};

		piece_add(ps, q, 3);
	}
}

static void pieces_of(struct pieces *ps, const struct raster_point *v, int n,
		      const struct raster_style *st)
{
	double h = st->line_width / 2;

	ps->n = ps->npts = 0;
	for (int k = 0; k + 1 < n; k++) {
		struct oracle_pt q[4];
		double len = hypot(v[k + 1].x - v[k].x, v[k + 1].y - v[k].y);
		double dx = (v[k + 1].x - v[k].x) / len * h, dy = (v[k + 1].y - v[k].y) / len * h;
		double ex0 = 0, ex1 = 0;

		if (st->cap == RASTER_CAP_SQUARE) {
			ex0 = k == 0;
			ex1 = k + 2 == n;
		}
		quad_of(v[k].x - dx * ex0, v[k].y - dy * ex0, v[k + 1].x + dx * ex1,
			v[k + 1].y + dy * ex1, h, q);
		piece_add(ps, q, 4);
		if (k > 0)
			piece_join(ps, v[k], v[k - 1], v[k + 1], h, st);
	}
	if (st->cap == RASTER_CAP_ROUND) {
		piece_half_disc(ps, v[0], v[1], h);
		piece_half_disc(ps, v[n - 1], v[n - 2], h);
	}
}

/* Distance from p to the segment a b. */
static double point_segment(struct raster_point p, struct raster_point a, struct raster_point b)
{
	double dx = b.x - a.x, dy = b.y - a.y;
	double t = fmax(0, fmin(1, ((p.x - a.x) * dx + (p.y - a.y) * dy) / (dx * dx + dy * dy)));

	return hypot(p.x - a.x - t * dx, p.y - a.y - t * dy);
}

/* Whether the segments a b and c d cross (strictly). */
static bool segments_cross(struct raster_point a, struct raster_point b, struct raster_point c,
			   struct raster_point d)
{
	double d1 = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
	double d2 = (b.x - a.x) * (d.y - a.y) - (b.y - a.y) * (d.x - a.x);
	double d3 = (d.x - c.x) * (a.y - c.y) - (d.y - c.y) * (a.x - c.x);
	double d4 = (d.x - c.x) * (b.y - c.y) - (d.y - c.y) * (b.x - c.x);

	return d1 * d2 < 0 && d3 * d4 < 0;
}

/*
 * Whether segments that do not share a vertex come within gap of each
 * other: there the stroke overlaps itself, and the exact-area fill's
 * nonzero rule sums the overlap instead of uniting it.
 */
static bool self_near(const struct raster_point *v, int n, double gap)
{
	for (int k = 0; k + 1 < n; k++) {
		for (int l = k + 2; l + 1 < n; l++) {
			double d = fmin(fmin(point_segment(v[k], v[l], v[l + 1]),
					     point_segment(v[k + 1], v[l], v[l + 1])),
					fmin(point_segment(v[l], v[k], v[k + 1]),
					     point_segment(v[l + 1], v[k], v[k + 1])));

			if (d < gap || segments_cross(v[k], v[k + 1], v[l], v[l + 1]))
				return true;
		}
	}
	return false;
}

/* The same for a closed polyline: a rectangle per side, a join at every vertex. */
static void pieces_closed(struct pieces *ps, const struct raster_point *v, int n,
			  const struct raster_style *st)
{
	double h = st->line_width / 2;

	ps->n = ps->npts = 0;
	for (int k = 0; k < n; k++) {
		struct raster_point a = v[k], b = v[(k + 1) % n], c = v[(k + 2) % n];
		struct oracle_pt q[4];

		quad_of(a.x, a.y, b.x, b.y, h, q);
		piece_add(ps, q, 4);
		piece_join(ps, b, a, c, h, st);
	}
}

/* Five points from near the middle, segments minlen .. 40 long, turns up to maxturn. */
static void random_polyline(struct raster_point v[5], double minlen, double maxturn)
{
	double ang = rnd(0, 2 * M_PI);

	v[0] = (struct raster_point){rnd(20, SIDE - 20), rnd(20, SIDE - 20)};
	for (int i = 1; i < 5; i++) {
		double len = rnd(minlen, 40);

		ang += rnd(-maxturn, maxturn);
		v[i] = (struct raster_point){v[i - 1].x + len * cos(ang),
					     v[i - 1].y + len * sin(ang)};
	}
}

/*
 * Random polylines with turns of up to 120 degrees that do not come back
 * onto themselves, against the union of their pieces.
 */
static void test_polylines_vs_pieces(void)
{
	static struct pieces ps;
	struct oracle_image *img = oracle_image_create(SIDE, SIDE);
	double worst = 0;

	for (int n = 0; n < 40; n++) {
		struct raster_style st =
			pen(rnd(2, 14), (enum raster_cap)(n % 3), (enum raster_join)(n / 3 % 3));
		struct raster_point v[5];
		struct oracle_error err = {0};

		st.miter_limit = rnd(1, 6);
		do
			random_polyline(v, st.line_width * 1.5, 2 * M_PI / 3);
		while (self_near(v, 5, st.line_width * 1.5 + 2));
		clear();
		poly(v, 5, false, &st);
		pieces_of(&ps, v, 5, &st);
		oracle_sample(img, ps.pts, ps.counts, ps.n, ORACLE_NONZERO, ORACLE_SAMPLES);
		oracle_compare(cv.px, SIDE, img, 0xffffffff, 0, &err);
		if (err.max > worst)
			worst = err.max;
	}
	oracle_image_destroy(img);
	/* sampling (1/256 per edge in a pixel), the fill's vertex snap, 8-bit rounding */
	CHECK(worst <= 3, "max pixel error %.2f/255 against the union of pieces", worst);
}

/*
 * Pixels of the clip where the clipped and the unclipped stroke differ by
 * more than 2/255: with exact coverage none (the fill clamps edges into the
 * clip and rounds the cut points to 1/256 px anew); aliased, only centres
 * the oracle calls ambiguous (within 1/256 px of an edge of the pieces).
 */
static int clip_differences(const uint32_t *full, struct raster_rect r, bool aliased,
			    const struct pieces *ps, struct oracle_mask *m)
{
	int bad = 0;

	if (aliased)
		oracle_centres(m, ps->pts, ps->counts, ps->n, ORACLE_NONZERO);
	for (int y = r.y0; y < r.y1; y++) {
		for (int x = r.x0; x < r.x1; x++) {
			int a = (int)(cv.px[y * SIDE + x] >> 24),
			    b = (int)(full[y * SIDE + x] >> 24);

			bad += abs(a - b) > 2 &&
			       !(aliased && m->v[y * SIDE + x] == ORACLE_AMBIGUOUS);
		}
	}
	return bad;
}

/* Inside a clip window a stroke's pixels are those of the unclipped stroke. */
static void test_clipped_equals_unclipped(void)
{
	static uint32_t full[SIDE * SIDE];
	static struct pieces ps;
	struct oracle_mask *m = oracle_mask_create(SIDE, SIDE);
	int bad = 0, outside = 0;

	for (int n = 0; n < 150; n++) {
		struct raster_style st =
			pen(rnd(1.5, 16), (enum raster_cap)(n % 3), (enum raster_join)(n / 3 % 3));
		struct raster_point v[4];
		struct raster_rect r = {(int)rnd(0, SIDE - 2), (int)rnd(0, SIDE - 2), 0, 0};

		r.x1 = r.x0 + 1 + (int)rnd(0, SIDE - r.x0 - 1);
		r.y1 = r.y0 + 1 + (int)rnd(0, SIDE - r.y0 - 1);
		st.aa = n % 4 ? RASTER_AA_EXACT : RASTER_AA_NONE;
		st.line_width = n % 4 == 1 ? 0 : st.line_width; /* an antialiased hairline */
		for (int i = 0; i < 4; i++)
			v[i] = (struct raster_point){rnd(-40, SIDE + 40), rnd(-40, SIDE + 40)};
		clear();
		poly(v, 4, false, &st);
		if (st.aa != RASTER_AA_NONE)
			line(v[0].x, v[0].y, v[3].x, v[3].y, &st);
		memcpy(full, cv.px, sizeof(full));
		clear();
		cv.s.clip = r;
		poly(v, 4, false, &st);
		if (st.aa != RASTER_AA_NONE)
			line(v[0].x, v[0].y, v[3].x, v[3].y, &st);
		for (int i = 0; i < SIDE * SIDE; i++) {
			int x = i % SIDE, y = i / SIDE;

			outside += cv.px[i] && !(x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1);
		}
		pieces_of(&ps, v, 4, &st);
		bad += clip_differences(full, r, st.aa == RASTER_AA_NONE, &ps, m);
	}
	oracle_mask_destroy(m);
	CHECK(outside == 0, "%d pixels drawn outside the clip", outside);
	CHECK(bad == 0, "%d pixels of clipped strokes differ from the unclipped ones", bad);
}

/*
 * Short segments, turns up to 180 degrees, self-overlaps, open and closed: against the
 * oracle's union of pieces too, drawn with 16 x 16 supersampling so that
 * overlaps inside a pixel cost the fill nothing and what is measured is the
 * stroker's outline (a hole or a spur would show as a whole pixel wrong).
 */
static void test_degenerate_polylines_vs_pieces(void)
{
	static struct pieces ps;
	struct oracle_image *img = oracle_image_create(SIDE, SIDE);
	double worst = 0;

	for (int n = 0; n < 300; n++) {
		struct raster_style st =
			pen(rnd(2, 14), (enum raster_cap)(n % 3), (enum raster_join)(n / 3 % 3));
		struct raster_point v[5];
		struct oracle_error err = {0};

		st.aa = RASTER_AA_GRID16;
		st.miter_limit = rnd(1, 6);
		random_polyline(v, 0.5, M_PI);
		clear();
		poly(v, 5, n % 4 == 0, &st);
		if (n % 4 == 0)
			pieces_closed(&ps, v, 5, &st);
		else
			pieces_of(&ps, v, 5, &st);
		oracle_sample(img, ps.pts, ps.counts, ps.n, ORACLE_NONZERO, ORACLE_SAMPLES);
		oracle_compare(cv.px, SIDE, img, 0xffffffff, 0, &err);
		worst = fmax(worst, err.max);
	}
	oracle_image_destroy(img);
	/* 256 samples a pixel: an edge crossing it is off by up to ~1/16 */
	CHECK(worst <= 24, "max pixel error %.2f/255 against the union of pieces", worst);
}

/* The unit vector at angle a. */
static struct raster_point unit(double a)
{
	return (struct raster_point){cos(a), sin(a)};
}

static struct raster_point step(struct raster_point p, struct raster_point d, double k)
{
	return (struct raster_point){p.x + k * d.x, p.y + k * d.y};
}

/*
 * The disc of radius r around c, as far as it reaches the canvas grown by
 * 4 px, when c lies outside that box: the sector from c spanning the box's
 * corners, its arc cut into chords of sagitta 10^-6 px.
 */
static void piece_disc_near(struct pieces *ps, struct raster_point c, double r)
{
	static struct oracle_pt q[4096];
	const double lo = -4, hi = SIDE + 4;
	double mid = atan2(SIDE / 2.0 - c.y, SIDE / 2.0 - c.x), a0 = 0, a1 = 0;

	if (hypot(fmax(fmax(lo - c.x, c.x - hi), 0), fmax(fmax(lo - c.y, c.y - hi), 0)) >= r)
		return;
	for (int k = 0; k < 4; k++) {
		double a = remainder(atan2((k / 2 ? hi : lo) - c.y, (k % 2 ? hi : lo) - c.x) - mid,
				     2 * M_PI);

		a0 = fmin(a0, a);
		a1 = fmax(a1, a);
	}
	a0 -= (a1 - a0) / 64;
	a1 += (a1 - a0) / 64;
	int n = (int)ceil((a1 - a0) * r / sqrt(8e-6 * r));

	CHECK(n < 4095, "disc of radius %g needs %d chords", r, n);
	n = n < 4095 ? n : 4094;
	q[0] = (struct oracle_pt){c.x, c.y};
	for (int i = 0; i <= n; i++) {
		struct raster_point p = step(c, unit(mid + a0 + (a1 - a0) * i / n), r);

		q[i + 1] = (struct oracle_pt){p.x, p.y};
	}
	piece_add(ps, q, (uint32_t)n + 2);
}

/*
 * A round-capped, round-joined polyline whose segments are longer than it
 * is wide, near the canvas: its rectangles and the discs at its points.
 */
static void pieces_round(struct pieces *ps, const struct raster_point *v, int n, double r)
{
	ps->n = ps->npts = 0;
	for (int k = 0; k + 1 < n; k++) {
		struct oracle_pt q[4];

		quad_of(v[k].x, v[k].y, v[k + 1].x, v[k + 1].y, r, q);
		piece_add(ps, q, 4);
	}
	for (int k = 0; k < n; k++)
		piece_disc_near(ps, v[k], r);
}

/* Max error (in 1/255) of a round polyline of radius r against its rectangles and discs. */
static double round_error(const struct raster_point *v, int n, double r)
{
	static struct pieces ps;
	struct oracle_image *img = oracle_image_create(SIDE, SIDE);
	struct raster_style st = pen(2 * r, RASTER_CAP_ROUND, RASTER_JOIN_ROUND);
	struct oracle_error err = {0};

	clear();
	CHECK(poly(v, (uint32_t)n, false, &st) == 0, "stroke of width %g refused", 2 * r);
	pieces_round(&ps, v, n, r);
	oracle_sample(img, ps.pts, ps.counts, ps.n, ORACLE_NONZERO, 4096);
	oracle_compare(cv.px, SIDE, img, 0xffffffff, 0, &err);
	oracle_image_destroy(img);
	return err.max;
}

/*
 * Round caps and joins millions of pixels wide whose rims cross the canvas
 * are flattened to within 1/512 px there, whatever the radius: a segment
 * 10^7 px wide with its cap's rim through the canvas, and polylines
 * 2 x 10^4 px wide with a join's or a cap's rim through it, against their
 * rectangles and discs sampled 4096 x 4096 a pixel.
 */
static void test_huge_round_caps_and_joins(void)
{
	double worst = 0;

	for (int n = 0; n < 12; n++) {
		double r = n < 4 ? 5e6 : 1e4, u = rnd(0, 2 * M_PI), turn = rnd(0.3, 1.2);
		struct raster_point q = {rnd(20, SIDE - 20), rnd(20, SIDE - 20)}, v[3];

		/* the rim passes near q, on the far side of v[0] or v[1] from the rest */
		if (n < 8) {
			v[0] = step(q, unit(u), -(r + rnd(-20, 20)));
			v[1] = step(v[0], unit(u + rnd(-1, 1)), -4 * r);
			v[2] = step(v[1], unit(rnd(0, 2 * M_PI)), 4 * r);
		} else {
			v[1] = step(q, unit(u), -(r + rnd(-20, 20)));
			v[0] = step(v[1], unit(u + turn), -4 * r);
			v[2] = step(v[1], unit(u - turn), -4 * r);
		}
		worst = fmax(worst, round_error(v, n < 4 ? 2 : 3, r));
	}
	CHECK(worst <= 1.5, "max pixel error %.2f/255 against rectangles and discs", worst);
}

/*
 * The outline of a round-joined zigzag 10^7 px wide of 65,536 points costs
 * a few points a join, not a whole circle's: on an 800 x 480 surface, drawn
 * as a band that holds none of it (the outline is built all the same), the
 * context stays within 32 MiB, which leaves its outline at most 2^20
 * points (16 a point of the polyline; half of the rest is the copy of the
 * path and its nodes).
 */
static void test_wide_zigzag_cost(void)
{
	static uint32_t px[800 * 480];
	static struct raster_point p[65536];
	struct raster_surface s = {.pixels = px, .width = 800, .height = 480, .stride = 800};
	struct raster_style st = pen(1e7, RASTER_CAP_ROUND, RASTER_JOIN_ROUND);
	struct raster_ctx *c = raster_ctx_create();
	struct timespec t0, t1;

	for (int i = 0; i < 65536; i++)
		p[i] = (struct raster_point){400 + (i % 2) * 0.5, 240 + i % 3};
	s.clip = (struct raster_rect){0, 480, 800, 960};
	raster_ctx_set_limit(c, 32u << 20);
	clock_gettime(CLOCK_MONOTONIC, &t0);
	int err = raster_stroke_polyline(c, &s, p, 65536, false, &st);

	clock_gettime(CLOCK_MONOTONIC, &t1);
	printf("# zigzag outline: %.1f ms, context %.1f MiB\n",
	       (t1.tv_sec - t0.tv_sec) * 1e3 + (t1.tv_nsec - t0.tv_nsec) / 1e6,
	       raster_ctx_bytes(c) / 1048576.0);
	CHECK(err == 0, "zigzag refused: %d", err);
	CHECK(raster_ctx_bytes(c) <= 32u << 20, "context holds %zu bytes", raster_ctx_bytes(c));
	raster_ctx_destroy(c);
}

/*
 * Round strokes of radii 1 .. 10^6 whose first point lies within 0.2 .. 1.1
 * radii of the canvas's edge, inside or outside, its cap (or dot) and the
 * join after it turned anywhere: the canvas gets the pixels that the same
 * stroke, moved by (2048, 2048), gives the window [2048, 2048 + SIDE)^2 of a
 * surface 4224 px square, whose view box clamps the arcs elsewhere or not
 * at all, within 1/255 and the fill's rounding. (A piece of the stroke
 * oriented by its clamped area would come out wound the wrong way here.)
 */
static void test_caps_at_the_edge_vs_larger_surface(void)
{
	const int off = 2048, big = SIDE + 2 * off;
	uint32_t *px = calloc((size_t)big * big, sizeof(*px));
	struct raster_surface s = {.pixels = px, .width = big, .height = big, .stride = big};
	int worst = 0;

	s.clip = (struct raster_rect){off, off, off + SIDE, off + SIDE};
	for (int n = 0; n < 300; n++) {
		double r = pow(10, rnd(0, 6)), g = rnd(0, 2 * M_PI), side = rnd(0, SIDE);
		struct raster_point e = n % 4 < 2 ? (struct raster_point){n % 2 ? SIDE : 0, side}
						  : (struct raster_point){side, n % 2 ? SIDE : 0};
		struct raster_style st = pen(2 * r, RASTER_CAP_ROUND, RASTER_JOIN_ROUND);
		struct raster_point v[3], w[3];
		uint32_t count = 1 + n % 3;

		v[0] = step(e, unit(g), -r * rnd(0.2, 1.1));
		v[1] = step(v[0], unit(rnd(0, 2 * M_PI)), rnd(0.3, 3) * r);
		v[2] = step(v[1], unit(rnd(0, 2 * M_PI)), rnd(0.5, 3) * r);
		for (int i = 0; i < 3; i++)
			w[i] = (struct raster_point){v[i].x + off, v[i].y + off};
		clear();
		poly(v, count, false, &st);
		for (int y = off; y < off + SIDE; y++)
			memset(px + (size_t)y * big + off, 0, SIDE * sizeof(*px));
		raster_stroke_polyline(ctx, &s, w, count, false, &st);
		for (int y = 0; y < SIDE; y++) {
			for (int x = 0; x < SIDE; x++) {
				int a = (int)(cv.px[y * SIDE + x] >> 24),
				    b = (int)(px[(size_t)(y + off) * big + x + off] >> 24);

				worst = abs(a - b) > worst ? abs(a - b) : worst;
			}
		}
	}
	free(px);
	CHECK(worst <= 2, "a pixel differs by %d/255 from the larger surface's", worst);
}

static void test_invalid(void)
{
	struct raster_style st = pen(5, RASTER_CAP_ROUND, RASTER_JOIN_ROUND);
	struct raster_point p[3] = {{10, 10}, {NAN, 20}, {30, 30}};

	clear();
	CHECK(poly(p, 3, false, &st) == -EINVAL, "NaN point accepted");
	p[1].x = INFINITY;
	CHECK(poly(p, 3, false, &st) == -EINVAL, "infinite point accepted");
	st.cap = RASTER_CAP_COUNT;
	p[1].x = 20;
	CHECK(poly(p, 3, false, &st) == -EINVAL, "bad cap accepted");
	st = pen(NAN, RASTER_CAP_ROUND, RASTER_JOIN_ROUND);
	CHECK(poly(p, 3, false, &st) == -EINVAL, "NaN width accepted");
	CHECK(area() == 0, "rejected strokes drew %.3f", area());
}

/* An aliased hairline polyline is its segments' hairlines. */
static void test_aliased_polyline(void)
{
	static uint32_t each[SIDE * SIDE];
	struct raster_style st = pen(0, RASTER_CAP_BUTT, RASTER_JOIN_MITER);
	struct raster_point p[6];

	st.aa = RASTER_AA_NONE;
	for (int n = 0; n < 50; n++) {
		for (int i = 0; i < 6; i++)
			p[i] = (struct raster_point){rnd(-10, SIDE + 10), rnd(-10, SIDE + 10)};
		clear();
		for (int i = 0; i < 6; i++)
			line(p[i].x, p[i].y, p[(i + 1) % 6].x, p[(i + 1) % 6].y, &st);
		memcpy(each, cv.px, sizeof(each));
		clear();
		poly(p, 6, true, &st);
		CHECK(memcmp(each, cv.px, sizeof(each)) == 0, "closed polyline %d differs", n);
	}
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_horizontal_is_rectangle);
	RUN(test_random_lines_are_rectangles);
	RUN(test_aa_hairline_length);
	RUN(test_caps);
	RUN(test_dots);
	RUN(test_joins);
	RUN(test_sharp_miter);
	RUN(test_closed);
	RUN(test_far_endpoints);
	RUN(test_polylines_vs_pieces);
	RUN(test_degenerate_polylines_vs_pieces);
	RUN(test_clipped_equals_unclipped);
	RUN(test_huge_round_caps_and_joins);
	RUN(test_wide_zigzag_cost);
	RUN(test_caps_at_the_edge_vs_larger_surface);
	RUN(test_invalid);
	RUN(test_aliased_polyline);
	raster_ctx_destroy(ctx);
	return check_done();
}
