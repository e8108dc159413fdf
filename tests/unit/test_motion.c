/* SPDX-License-Identifier: MIT */
/*
 * raster_fill_polygon_motion against the time integral of exact coverage
 * (oracle_motion, itself checked against the analytic integral of a
 * translating rectangle): one instant of a still shape is the polygon fill
 * pixel for pixel in every AA mode; the error shrinks as instants are
 * added, under a derived bound for regular instants; regular and jittered
 * instants fall one in each stratum of the shutter, stochastic ones not;
 * seeded placements repeat; the clip holds; through a target it is the
 * fill's draw; bad input, overflowing poses and a small context limit draw
 * nothing. The wagon wheel: k spokes turned by just under and
 * by exactly one period a frame strobe backwards and stand still at one
 * instant a frame, and blur into a ring with no spokes to follow when each
 * frame integrates its whole interval.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define RNG_SEED 0x6d6f74696f6e2121ull

#include "../check.h"
#include "../oracle/oracle.h"
#include "../oracle/wheel.h"
#include "../rng.h"
#include "raster.h"

#define WHITE 0xffffffffu
#define W 64
#define H 64
#define MAX_PTS 64
/* One instant's exact fill within its 8-bit rounding and 1/1024-px snapping (test_fill_exact). */
#define FILL_MAX 1.0
#define DEG (M_PI / 180)

static struct raster_ctx *ctx;

/* A w x h surface of its own pixels, cleared to bg. */
static struct raster_surface surface_new(int w, int h, uint32_t bg)
{
	struct raster_surface s = {
		malloc(sizeof(uint32_t) * (size_t)w * h), w, h, w, {0, 0, w, h}, NULL};

	for (int i = 0; i < w * h; i++)
		s.pixels[i] = bg;
	return s;
}

static bool same_pixels(const struct raster_surface *a, const struct raster_surface *b)
{
	return !memcmp(a->pixels, b->pixels, sizeof(uint32_t) * (size_t)a->width * a->height);
}

static struct raster_style style_of(enum raster_aa aa)
{
	struct raster_style st = raster_style_default();

	st.aa = aa;
	st.seed = 7;
	return st;
}

static struct raster_motion still(uint32_t samples, enum raster_time time)
{
	struct raster_pose p = {0, 0, 0, 1};

	return (struct raster_motion){{13.7, -4.2}, p, p, samples, time, 99};
}

static void to_oracle(const struct raster_point *p, size_t n, struct oracle_pt *o)
{
	for (size_t i = 0; i < n; i++)
		o[i] = (struct oracle_pt){p[i].x, p[i].y};
}

static struct oracle_pose oracle_pose_of(struct raster_pose p)
{
	return (struct oracle_pose){p.tx, p.ty, p.angle, p.scale};
}

/* A shape and its motion, for the error measurements. */
struct moving {
	const char *name;
	struct raster_point pts[MAX_PTS];
	uint32_t n;
	struct raster_motion mo;
	struct oracle_image *ref; /* oracle_motion of 1024 instants */
};

static void moving_reference(struct moving *m)
{
	struct oracle_pt o[MAX_PTS];

	to_oracle(m->pts, m->n, o);
	m->ref = oracle_image_create(W, H);
	CHECK(oracle_motion(m->ref, o, &m->n, 1, (struct oracle_pt){m->mo.pivot.x, m->mo.pivot.y},
			    oracle_pose_of(m->mo.from), oracle_pose_of(m->mo.to), 1024) == 0,
	      "%s: reference", m->name);
}

/* A convex octagon of radius 9 translated by (30, 11); a 36 x 5 bar turned by 70 degrees. */
static void moving_shapes(struct moving *tr, struct moving *rot)
{
	*tr = (struct moving){.name = "translating octagon", .n = 8};
	for (int i = 0; i < 8; i++)
		tr->pts[i] = (struct raster_point){14.3 + 9 * cos(i * M_PI / 4 + 0.3),
						   20.6 + 9 * sin(i * M_PI / 4 + 0.3)};
	tr->mo = (struct raster_motion){{0, 0}, {0, 0, 0, 1}, {30, 11, 0, 1}, 1, 0, 5};
	*rot = (struct moving){.name = "rotating bar", .n = 4};
	rot->pts[0] = (struct raster_point){14.1, 29.6};
	rot->pts[1] = (struct raster_point){50.1, 29.6};
	rot->pts[2] = (struct raster_point){50.1, 34.6};
	rot->pts[3] = (struct raster_point){14.1, 34.6};
	rot->mo = (struct raster_motion){{32.1, 32.1}, {0, 0, 0, 1}, {0, 0, 70 * DEG, 1}, 1, 0, 5};
	moving_reference(tr);
	moving_reference(rot);
}

/* Mean and max error (1/255) of the motion fill, opaque white on 0, against m's reference. */
static void motion_error(const struct moving *m, uint32_t samples, enum raster_time time,
			 double *mean, double *max)
{
	struct raster_surface s = surface_new(W, H, 0);
	struct raster_style st = style_of(RASTER_AA_EXACT);
	struct raster_motion mo = m->mo;
	double sum = 0;

	mo.samples = samples;
	mo.time = time;
	CHECK(raster_fill_polygon_motion(ctx, &s, m->pts, &m->n, 1, &mo, &st) == 0, "%s: draw",
	      m->name);
	*max = 0;
	for (int i = 0; i < W * H; i++) {
		double e = fabs((s.pixels[i] >> 24) - 255 * m->ref->cov[i]);

		sum += e;
		*max = fmax(*max, e);
	}
	*mean = sum / (W * H);
	free(s.pixels);
}

/*
 * The integral over t of the overlap of [a + v t, b + v t] with the pixel
 * [p, p + 1]: clamp(b + v t) - clamp(a + v t), each the mean of the clamp
 * over [c, c + v], by its antiderivative.
 */
static double clamp_antiderivative(double u, double p)
{
	if (u < p)
		return p * u;
	if (u <= p + 1)
		return (u * u + p * p) / 2;
	return ((p + 1) * (p + 1) + p * p) / 2 + (p + 1) * (u - p - 1);
}

static double mean_clamp(double c, double v, double p)
{
	if (v == 0)
		return fmin(fmax(c, p), p + 1);
	return (clamp_antiderivative(c + v, p) - clamp_antiderivative(c, p)) / v;
}

static double overlap(double a, double b, double p)
{
	return fmax(0, fmin(b, p + 1) - fmax(a, p));
}

/*
 * The reference against the analytic integral: a rectangle translating
 * along x, then along y, its coverage linear in t between at most four
 * kinks a pixel, each of slope jump at most |v| and costing at most
 * |v| / (8 n^2) in the mean of n regular instants.
 */
static void test_reference_is_the_analytic_integral(void)
{
	const double x0 = 10.3, x1 = 17.8, y0 = 5.25, y1 = 12.6, v = 23.7;
	struct oracle_pt rect[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
	struct oracle_image *ref = oracle_image_create(W, H);
	double bound = 4 * v / (8.0 * 1024 * 1024) + 1e-12, worst = 0;
	uint32_t four = 4;

	for (int axis = 0; axis < 2; axis++) {
		struct oracle_pose to = {axis ? 0 : v, axis ? v : 0, 0, 1};

		CHECK(oracle_motion(ref, rect, &four, 1, (struct oracle_pt){0, 0},
				    (struct oracle_pose){0, 0, 0, 1}, to, 1024) == 0,
		      "reference");
		for (int y = 0; y < H; y++) {
			for (int x = 0; x < W; x++) {
				double want = axis ? overlap(x0, x1, x) * (mean_clamp(y1, v, y) -
									   mean_clamp(y0, v, y))
						   : overlap(y0, y1, y) * (mean_clamp(x1, v, x) -
									   mean_clamp(x0, v, x));
				double e = fabs(ref->cov[y * W + x] - want);

				CHECK(e <= bound, "axis %d pixel %d,%d: %.3g off (bound %.3g)",
				      axis, x, y, e, bound);
				worst = fmax(worst, e);
			}
		}
	}
	printf("#   reference vs analytic integral: max %.3g (bound %.3g)\n", worst, bound);
	oracle_image_destroy(ref);
}

/* A random 7-point polygon (self-intersecting in general) in the window. */
static uint32_t random_polygon(struct raster_point *p)
{
	for (int i = 0; i < 7; i++)
		p[i] = (struct raster_point){rnd_in(4, 60), rnd_in(4, 60)};
	return 7;
}

/* One instant of a shape that does not move is raster_fill_polygon's picture, pixel for pixel. */
static void test_one_still_instant_is_the_fill(void)
{
	static const struct raster_pose moved = {3, -2, 0, 1};

	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		for (int k = 0; k < 12; k++) {
			struct raster_point p[7], q[7];
			uint32_t n = random_polygon(p);
			struct raster_style st = style_of(aa);
			struct raster_motion mo =
				still(1, (enum raster_time)(k % RASTER_TIME_COUNT));
			struct raster_surface a = surface_new(W, H, 0x80402010u);
			struct raster_surface b = surface_new(W, H, 0x80402010u);

			st.color = 0xc0ff8040u;
			st.blend = (enum raster_blend)(k % RASTER_BLEND_COUNT);
			st.rule = (enum raster_fill_rule)(k / 2 % RASTER_FILL_COUNT);
			if (k % 4 == 3) {
				mo.from = mo.to = moved;
				for (int i = 0; i < 7; i++)
					q[i] = (struct raster_point){p[i].x + moved.tx,
								     p[i].y + moved.ty};
			} else {
				memcpy(q, p, sizeof(q));
			}
			CHECK(raster_fill_polygon_motion(ctx, &a, p, &n, 1, &mo, &st) == 0,
			      "motion");
			CHECK(raster_fill_polygon(ctx, &b, q, &n, 1, &st) == 0, "fill");
			CHECK(same_pixels(&a, &b), "aa %d polygon %d: pixels differ", aa, k);
			free(a.pixels);
			free(b.pixels);
		}
	}
}

/* Error against the reference falls as instants are added, for every placement and both motions. */
static void test_error_falls_with_instants(void)
{
	static const uint32_t ns[] = {1, 4, 16, 64, 256};
	static const char *names[] = {"regular", "jitter", "stochastic"};
	struct moving shapes[2];

	moving_shapes(&shapes[0], &shapes[1]);
	for (int sh = 0; sh < 2; sh++) {
		for (int t = 0; t < RASTER_TIME_COUNT; t++) {
			double prev = INFINITY, mean, max;

			printf("#   %s, %s:", shapes[sh].name, names[t]);
			for (size_t i = 0; i < sizeof(ns) / sizeof(ns[0]); i++) {
				motion_error(&shapes[sh], ns[i], (enum raster_time)t, &mean, &max);
				printf(" N=%u %.3f/%.2f", ns[i], mean, max);
				CHECK(mean < prev, "%s %s: N=%u mean %.4f not below %.4f",
				      shapes[sh].name, names[t], ns[i], mean, prev);
				prev = mean;
			}
			printf(" (mean/max)\n");
		}
	}
	for (int sh = 0; sh < 2; sh++)
		oracle_image_destroy(shapes[sh].ref);
}

/*
 * Regular instants of a rectangle translating along x at v px a shutter:
 * a pixel's coverage is linear in t but for at most four kinks of slope
 * jump <= v, each costing the mean of N instants at most v / (8 N^2), so
 * the picture is within 255 v / (2 N^2) of the integral, plus FILL_MAX for
 * the instants' own fills and 1/2 for rounding their mean once.
 */
static void test_regular_within_bound(void)
{
	struct moving m = {.name = "translating rectangle", .n = 4};
	const double v = 23.7;

	m.pts[0] = (struct raster_point){10.3, 5.25};
	m.pts[1] = (struct raster_point){17.8, 5.25};
	m.pts[2] = (struct raster_point){17.8, 12.6};
	m.pts[3] = (struct raster_point){10.3, 12.6};
	m.mo = (struct raster_motion){{0, 0}, {0, 0, 0, 1}, {v, 0, 0, 1}, 1, 0, 5};
	moving_reference(&m);
	for (uint32_t n = 1; n <= RASTER_MAX_TIME_SAMPLES; n *= 2) {
		double bound = 255 * v / (2.0 * n * n) + FILL_MAX + 0.5, mean, max;

		motion_error(&m, n, RASTER_TIME_REGULAR, &mean, &max);
		printf("#   %s, regular N=%u: mean %.3f max %.3f (bound %.3f)\n", m.name, n, mean,
		       max, bound);
		CHECK(max <= bound, "N=%u: max %.3f over bound %.3f", n, max, bound);
	}
	oracle_image_destroy(m.ref);
}

/*
 * Where the instants fall: a 1-px bar moved 16 px over the shutter, aliased,
 * sets one pixel column per instant, column floor(1 + 16 t). Regular and
 * jittered instants, one in each sixteenth of the shutter, set every column
 * 1 .. 16 once (each 255 / 16, rounded); stochastic ones, independent, miss
 * some and hit others twice (all sixteen distinct has probability 16! /
 * 16^16, about 10^-6).
 */
static void test_instants_are_stratified(void)
{
	struct raster_point bar[4] = {{0.5, 2}, {1.5, 2}, {1.5, 6}, {0.5, 6}};
	uint32_t four = 4;

	for (int t = 0; t < RASTER_TIME_COUNT; t++) {
		struct raster_surface s = surface_new(24, 8, 0);
		struct raster_style st = style_of(RASTER_AA_NONE);
		struct raster_motion mo = {{0, 0}, {0, 0, 0, 1}, {16, 0, 0, 1}, 16, t, 3};
		bool even = true;

		CHECK(raster_fill_polygon_motion(ctx, &s, bar, &four, 1, &mo, &st) == 0, "draw");
		for (int x = 0; x < 24; x++) {
			uint32_t want = x >= 1 && x <= 16 ? (255 + 8) / 16 : 0;

			for (int y = 0; y < 8; y++)
				even = even &&
				       s.pixels[y * 24 + x] >> 24 == (y >= 2 && y < 6 ? want : 0);
		}
		CHECK(even == (t != RASTER_TIME_STOCHASTIC), "time %d: columns %s", t,
		      even ? "even" : "uneven");
		free(s.pixels);
	}
}

/* Jittered and stochastic instants come from the seed alone: the same seed the same picture. */
static void test_seeded_placements_repeat(void)
{
	struct moving tr, rot;

	moving_shapes(&tr, &rot);
	for (int t = 0; t < RASTER_TIME_COUNT; t++) {
		struct raster_surface a = surface_new(W, H, 0), b = surface_new(W, H, 0);
		struct raster_surface c = surface_new(W, H, 0);
		struct raster_style st = style_of(RASTER_AA_STOCHASTIC);
		struct raster_motion mo = rot.mo;

		mo.samples = 8;
		mo.time = (enum raster_time)t;
		CHECK(raster_fill_polygon_motion(ctx, &a, rot.pts, &rot.n, 1, &mo, &st) == 0, "a");
		CHECK(raster_fill_polygon_motion(ctx, &c, tr.pts, &tr.n, 1, &tr.mo, &st) == 0,
		      "between");
		CHECK(raster_fill_polygon_motion(ctx, &b, rot.pts, &rot.n, 1, &mo, &st) == 0, "b");
		CHECK(same_pixels(&a, &b), "time %d: one seed, two pictures", t);
		memset(c.pixels, 0, sizeof(uint32_t) * W * H);
		mo.seed ^= 0x5555;
		CHECK(raster_fill_polygon_motion(ctx, &c, rot.pts, &rot.n, 1, &mo, &st) == 0, "c");
		/* regular instants ignore the seed; the random ones move with it */
		CHECK(same_pixels(&a, &c) == (t == RASTER_TIME_REGULAR),
		      "time %d: another seed %s the picture", t,
		      t == RASTER_TIME_REGULAR ? "changed" : "kept");
		free(a.pixels);
		free(b.pixels);
		free(c.pixels);
	}
	oracle_image_destroy(tr.ref);
	oracle_image_destroy(rot.ref);
}

/*
 * A clipped draw leaves every pixel outside the clip as it was, and inside
 * it is the unclipped draw as nearly as the polygon fill's own clipping
 * allows: clamped into a box, its vertices snap anew (1/1024 px for the
 * exact fill, within 1/255 then; 1/256 px for the others, which may move a
 * sample across an edge).
 */
static void test_clip_holds(void)
{
	static const struct raster_rect clips[] = {
		{20, 25, 41, 39}, {0, 0, 64, 30}, {35, 0, 64, 64}, {70, 70, 90, 90}, {5, 5, 5, 60}};
	struct moving tr, rot;

	moving_shapes(&tr, &rot);
	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		for (size_t c = 0; c < sizeof(clips) / sizeof(clips[0]); c++) {
			const struct moving *sh = c % 2 ? &tr : &rot;
			struct raster_surface a = surface_new(W, H, 0xff102030u);
			struct raster_surface b = surface_new(W, H, 0xff102030u);
			struct raster_style st = style_of(aa);
			struct raster_motion mo = sh->mo;
			struct raster_rect r = clips[c];
			double sum = 0, max = 0;
			int64_t inside = 0;
			bool kept = true;

			mo.samples = 12;
			mo.time = RASTER_TIME_JITTER;
			b.clip = r;
			CHECK(raster_fill_polygon_motion(ctx, &a, sh->pts, &sh->n, 1, &mo, &st) ==
				      0,
			      "a");
			CHECK(raster_fill_polygon_motion(ctx, &b, sh->pts, &sh->n, 1, &mo, &st) ==
				      0,
			      "b");
			for (int y = 0; y < H; y++) {
				for (int x = 0; x < W; x++) {
					uint32_t pa = a.pixels[y * W + x], pb = b.pixels[y * W + x];
					double d = abs((int)(pa & 0xff) - (int)(pb & 0xff));

					if (!(x >= r.x0 && x < r.x1 && y >= r.y0 && y < r.y1)) {
						kept = kept && pb == 0xff102030u;
						continue;
					}
					sum += d;
					max = fmax(max, d);
					inside++;
				}
			}
			CHECK(kept, "aa %d clip %zu: drew outside the clip", aa, c);
			CHECK(aa != RASTER_AA_EXACT || max <= 1, "clip %zu: exact differs by %.0f",
			      c, max);
			CHECK(!inside || sum / inside <= 0.1,
			      "aa %d clip %zu: mean difference %.3f", aa, c, sum / inside);
			free(a.pixels);
			free(b.pixels);
		}
	}
	oracle_image_destroy(tr.ref);
	oracle_image_destroy(rot.ref);
}

/* Whether some of the n bytes of v are not b. */
static bool changed(const uint8_t *v, uint8_t b, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (v[i] != b)
			return true;
	return false;
}

/*
 * Through a target, one still instant is raster_fill_polygon through the
 * same target: pixels, stencil and the mask written, with a clip mask;
 * and a draw that covers nothing still clears mask_out under REPLACE, as
 * any draw does.
 */
static void test_target_as_the_fill(void)
{
	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		struct raster_point p[7];
		uint32_t n = random_polygon(p);
		uint8_t sv[2][W * H], mv[2][W * H], cm[W * H];
		struct raster_stencil stencil[2] = {{sv[0], W, H, W}, {sv[1], W, H, W}};
		struct raster_mask out[2] = {{mv[0], W, H, W}, {mv[1], W, H, W}};
		struct raster_mask clip = {cm, W, H, W};
		struct raster_stencil_test test = {
			RASTER_STENCIL_LESS, 3,	  0xff, RASTER_STENCIL_KEEP,
			RASTER_STENCIL_INCR, 0xff};
		struct raster_target t[2];
		struct raster_surface s[2] = {surface_new(W, H, 0xff204060u),
					      surface_new(W, H, 0xff204060u)};
		struct raster_style st = style_of(aa);
		struct raster_motion mo = still(1, RASTER_TIME_JITTER);

		for (int i = 0; i < W * H; i++) {
			sv[0][i] = sv[1][i] = (uint8_t)(i % 7);
			mv[0][i] = mv[1][i] = 0x55;
			cm[i] = (uint8_t)(i * 37);
		}
		for (int k = 0; k < 2; k++) {
			t[k] = (struct raster_target){&stencil[k],	 &test, &clip, &out[k],
						      RASTER_MASK_UNION, false};
			s[k].target = &t[k];
		}
		st.color = 0xa0ff2080u;
		CHECK(raster_fill_polygon_motion(ctx, &s[0], p, &n, 1, &mo, &st) == 0, "motion");
		CHECK(raster_fill_polygon(ctx, &s[1], p, &n, 1, &st) == 0, "fill");
		CHECK(same_pixels(&s[0], &s[1]), "aa %d: pixels differ", aa);
		CHECK(!memcmp(sv[0], sv[1], sizeof(sv[0])), "aa %d: stencils differ", aa);
		CHECK(!memcmp(mv[0], mv[1], sizeof(mv[0])), "aa %d: masks differ", aa);
		CHECK(memchr(mv[0], 0x55, sizeof(mv[0])) && changed(mv[0], 0x55, W * H),
		      "aa %d: the mask was not written", aa);
		/* nothing covered: REPLACE still writes 0 over the clip */
		for (uint32_t i = 0; i < n; i++)
			p[i].x += 1000;
		t[0].mask_op = RASTER_MASK_REPLACE;
		CHECK(raster_fill_polygon_motion(ctx, &s[0], p, &n, 1, &mo, &st) == 0, "away");
		CHECK(mv[0][0] == 0 && mv[0][W * H - 1] == 0, "aa %d: mask kept away from the draw",
		      aa);
		free(s[0].pixels);
		free(s[1].pixels);
	}
}

/* Every bad input is -EINVAL with nothing drawn, a pose that overflows a point included. */
static void test_bad_input_draws_nothing(void)
{
	struct raster_point p[4] = {{10, 10}, {30, 10}, {30, 30}, {10, 30}};
	struct raster_surface s = surface_new(W, H, 0x11223344u),
			      ref = surface_new(W, H, 0x11223344u);
	struct raster_style st = style_of(RASTER_AA_EXACT), bad_style = st;
	uint32_t four = 4;
	const struct raster_motion good = {{20, 20}, {0, 0, 0, 1}, {5, 3, 1, 2}, 8, 0, 1};
	struct raster_motion bad[20];
	int nbad = 0;

	for (int i = 0; i < 20; i++)
		bad[i] = good;
	bad[nbad++].samples = 0;
	bad[nbad++].samples = RASTER_MAX_TIME_SAMPLES + 1;
	bad[nbad++].time = RASTER_TIME_COUNT;
	bad[nbad++].time = (enum raster_time) - 1;
	bad[nbad++].from.tx = NAN;
	bad[nbad++].to.ty = INFINITY;
	bad[nbad++].from.angle = -INFINITY;
	bad[nbad++].to.scale = 0;
	bad[nbad++].from.scale = -1;
	bad[nbad++].to.scale = NAN;
	bad[nbad++].pivot.x = NAN;
	bad[nbad++].pivot.y = INFINITY;
	/* finite poses that carry a point past double's range at some instant */
	bad[nbad].to.scale = 1e300;
	bad[nbad++].pivot.x = -1e10;
	bad[nbad] = (struct raster_motion){
		{-1.7e308, 0}, {1.7e308, 0, 0, 1}, {1.7e308, 0, 0, 2}, 8, 0, 1};
	nbad++;
	for (int i = 0; i < nbad; i++)
		CHECK(raster_fill_polygon_motion(ctx, &s, p, &four, 1, &bad[i], &st) == -EINVAL,
		      "motion %d accepted", i);
	CHECK(raster_fill_polygon_motion(ctx, &s, p, &four, 1, NULL, &st) == -EINVAL,
	      "NULL motion");
	CHECK(raster_fill_polygon_motion(NULL, &s, p, &four, 1, &good, &st) == -EINVAL, "NULL ctx");
	CHECK(raster_fill_polygon_motion(ctx, &s, p, NULL, 1, &good, &st) == -EINVAL,
	      "NULL counts");
	CHECK(raster_fill_polygon_motion(ctx, &s, NULL, &four, 1, &good, &st) == -EINVAL,
	      "NULL points");
	bad_style.aa = RASTER_AA_COUNT;
	CHECK(raster_fill_polygon_motion(ctx, &s, p, &four, 1, &good, &bad_style) == -EINVAL,
	      "bad style");
	/* a bad point is refused even where the clip would never see it */
	s.clip = (struct raster_rect){0, 0, 0, 0};
	p[3].y = NAN;
	CHECK(raster_fill_polygon_motion(ctx, &s, p, &four, 1, &good, &st) == -EINVAL, "NaN point");
	s.clip = (struct raster_rect){0, 0, W, H};
	CHECK(same_pixels(&s, &ref), "a refused call drew");
	/* a huge but finite motion draws what reaches the surface, without overflow */
	p[3].y = 30;
	struct raster_motion far = good;

	far.from.tx = -1e300;
	far.to.tx = 1e300;
	CHECK(raster_fill_polygon_motion(ctx, &s, p, &four, 1, &far, &st) == 0, "far motion");
	/* points at the ends of double's range, translated only: p - pivot is never needed */
	struct raster_point huge[3] = {{-1.7e308, -1.7e308}, {1.7e308, 10}, {10, 1.7e308}};
	uint32_t three = 3;

	far = (struct raster_motion){{-1e308, 0}, {0, 0, 0, 1}, {40, 0, 0, 1}, 4, 0, 1};
	CHECK(raster_fill_polygon_motion(ctx, &s, huge, &three, 1, &far, &st) == 0,
	      "huge points translated");
	free(s.pixels);
	free(ref.pixels);
}

/*
 * Under every context limit in a sweep, the call either draws all of its
 * picture or returns -E2BIG having drawn nothing: a shape that grows over
 * the shutter, so the later instants need more scratch than the first.
 */
static void test_limit_draws_all_or_nothing(void)
{
	struct raster_point p[4] = {{28, 28}, {36, 29}, {35, 36}, {29, 35}};
	struct raster_motion mo = {{32, 32}, {0, 0, 0, 0.5}, {0, 0, 1, 7}, 16, 0, 1};
	struct raster_style st = style_of(RASTER_AA_GRID8);
	struct raster_surface want = surface_new(W, H, 0xff000000u);
	uint32_t four = 4;
	int full = 0, refused = 0;

	CHECK(raster_fill_polygon_motion(ctx, &want, p, &four, 1, &mo, &st) == 0, "unlimited");
	for (size_t limit = 0; limit < (size_t)1 << 22; limit = limit * 5 / 4 + 512) {
		struct raster_ctx *small = raster_ctx_create();
		struct raster_surface s = surface_new(W, H, 0xff000000u);
		struct raster_surface bg = surface_new(W, H, 0xff000000u);
		int err;

		raster_ctx_set_limit(small, limit);
		err = raster_fill_polygon_motion(small, &s, p, &four, 1, &mo, &st);
		CHECK(err == 0 || err == -E2BIG, "limit %zu: %d", limit, err);
		CHECK(same_pixels(&s, err ? &bg : &want), "limit %zu: err %d, wrong picture", limit,
		      err);
		CHECK(raster_ctx_bytes(small) <= limit, "limit %zu passed: %zu", limit,
		      raster_ctx_bytes(small));
		full += !err;
		refused += err == -E2BIG;
		raster_ctx_destroy(small);
		free(s.pixels);
		free(bg.pixels);
	}
	CHECK(full && refused, "the sweep drew %d times and refused %d", full, refused);
	free(want.pixels);
}

/* Frames of the wheel turning by step a frame, each one instant or n over its interval. */
static void wheel_frames(const struct wheel *wh, double step, uint32_t n, int nframes,
			 struct raster_surface *frames)
{
	struct oracle_pt o[4 * 8];
	struct raster_point p[4 * 8];
	uint32_t counts[8];
	struct raster_style st = style_of(RASTER_AA_EXACT);

	wheel_spokes(wh, 0, o, counts);
	for (int i = 0; i < 4 * wh->k; i++)
		p[i] = (struct raster_point){o[i].x, o[i].y};
	for (int f = 0; f < nframes; f++) {
		struct raster_motion mo = {{wh->c.x, wh->c.y},	      {0, 0, f * step, 1},
					   {0, 0, (f + 1) * step, 1}, n,
					   RASTER_TIME_REGULAR,	      0};

		frames[f] = surface_new(W, H, 0);
		CHECK(raster_fill_polygon_motion(ctx, &frames[f], p, counts, (uint32_t)wh->k, &mo,
						 &st) == 0,
		      "frame %d", f);
	}
}

/*
 * The wagon wheel: 8 spokes (a 45-degree period) turning 7/8 of a period
 * a frame seem to turn back 1/8 of one at one instant a frame, and
 * turning one period they stand still; either way the correlation has a
 * strong peak. Integrated over each frame's interval (16 instants) the
 * spokes smear into a ring: the peak's contrast falls tenfold or more.
 */
static void test_wagon_wheel(void)
{
	const struct wheel wh = {{32, 32}, 8, 6, 28, 3};
	const double period = 2 * M_PI / wh.k;
	const double steps[2] = {period * 7 / 8, period}, seen[2] = {-period / 8, 0};
	enum { NFRAMES = 4 };

	for (int c = 0; c < 2; c++) {
		struct raster_surface one[NFRAMES], blur[NFRAMES];
		double c1 = 1, c16 = 0;

		wheel_frames(&wh, steps[c], 1, NFRAMES, one);
		wheel_frames(&wh, steps[c], 16, NFRAMES, blur);
		for (int f = 0; f + 1 < NFRAMES; f++) {
			struct wheel_turn a, b;

			CHECK(wheel_measure(&wh, one[f].pixels, one[f + 1].pixels, W, W, H, &a) ==
				      0,
			      "measure");
			CHECK(wheel_measure(&wh, blur[f].pixels, blur[f + 1].pixels, W, W, H, &b) ==
				      0,
			      "measure");
			printf("#   wheel turning %.3f deg a frame, frames %d-%d: N=1 seems %.3f "
			       "deg, "
			       "contrast %.4f; N=16 seems %.3f deg, contrast %.4f\n",
			       steps[c] / DEG, f, f + 1, a.angle / DEG, a.contrast, b.angle / DEG,
			       b.contrast);
			CHECK(fabs(a.angle - seen[c]) < 0.25 * DEG,
			      "N=1 turned %.3f deg, aliased to %.3f", a.angle / DEG, seen[c] / DEG);
			c1 = fmin(c1, a.contrast);
			c16 = fmax(c16, b.contrast);
		}
		CHECK(c1 > 0.5, "N=1 contrast %.4f is weak", c1);
		CHECK(c16 * 10 < c1, "N=16 contrast %.4f not a tenth of N=1's %.4f", c16, c1);
		for (int f = 0; f < NFRAMES; f++) {
			free(one[f].pixels);
			free(blur[f].pixels);
		}
	}
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_reference_is_the_analytic_integral);
	RUN(test_one_still_instant_is_the_fill);
	RUN(test_error_falls_with_instants);
	RUN(test_regular_within_bound);
	RUN(test_instants_are_stratified);
	RUN(test_seeded_placements_repeat);
	RUN(test_clip_holds);
	RUN(test_target_as_the_fill);
	RUN(test_bad_input_draws_nothing);
	RUN(test_limit_draws_all_or_nothing);
	RUN(test_wagon_wheel);
	raster_ctx_destroy(ctx);
	return check_done();
}
