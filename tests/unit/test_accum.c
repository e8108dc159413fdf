/* SPDX-License-Identifier: MIT */
/*
 * Accumulation buffers (raster.h, raster_accum). Each operation against a
 * double-precision reference of glAccum's formula on random premultiplied
 * surfaces and buffers, limited to rect ∩ clip ∩ surface with everything
 * outside left as it was; bad input refused with nothing written. The
 * precision claim: 64 sub-frames of translucent shapes averaged through the
 * buffer land within 1/2 of 1/255 of the exact mean of the 8-bit frames,
 * where the best 8-bit running average drifts by several 1/255. Temporal
 * antialiasing: a shape drawn aliased K times at sub-pixel offsets of a
 * (0, 2)-net and averaged converges to the exact area coverage oracle.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../oracle/oracle.h"
#include "raster.h"

#define RNG_SEED 0x5eed0acc0001ull
#include "../rng.h"

#define W 37
#define H 29

static struct raster_ctx *ctx;

static uint32_t ch(uint32_t p, int k)
{
	return p >> 8 * k & 255;
}

static bool premultiplied(uint32_t p)
{
	return ch(p, 0) <= ch(p, 3) && ch(p, 1) <= ch(p, 3) && ch(p, 2) <= ch(p, 3);
}

/* A random premultiplied pixel, alpha often 0 or 255. */
static uint32_t rnd_premul(void)
{
	int k = rnd_int(0, 7);
	uint32_t a = k == 0 ? 0 : k == 1 ? 255 : (uint32_t)rnd_int(0, 255), p = a << 24;

	for (int i = 0; i < 3; i++)
		p |= (uint32_t)rnd_int(0, (int)a) << 8 * i;
	return p;
}

/* Channel c (0 r, 1 g, 2 b, 3 a: the buffer's order) of p, in 1/255. */
static double chan(uint32_t p, int c)
{
	static const int shift[4] = {16, 8, 0, 24};

	return (double)(p >> shift[c] & 255);
}

struct fixture {
	struct raster_surface s;
	struct raster_accum acc;
	uint32_t px[H * (W + 3)];
	float rgba[H * (4 * W + 5)];
};

static void fixture_init(struct fixture *f)
{
	f->s = (struct raster_surface){f->px, W, H, W + 3, {0, 0, W, H}, NULL};
	f->acc = (struct raster_accum){f->rgba, W, H, 4 * W + 5};
	for (size_t i = 0; i < sizeof(f->px) / sizeof(f->px[0]); i++)
		f->px[i] = rnd_premul();
	for (size_t i = 0; i < sizeof(f->rgba) / sizeof(f->rgba[0]); i++)
		f->rgba[i] = (float)rnd_in(-0.5, 1.5);
}

static const char *const op_names[] = {"load", "accum", "mult", "add", "return"};

/* The double-precision result of op at one value of the buffer (a) and its pixel's channel (v,
 * 1/255). */
static double ref_acc(enum raster_accum_op op, double a, double v, double value)
{
	switch (op) {
	case RASTER_ACCUM_LOAD:
		return value * v / 255;
	case RASTER_ACCUM_ACCUM:
		return a + value * v / 255;
	case RASTER_ACCUM_MULT:
		return a * value;
	case RASTER_ACCUM_ADD:
		return a + value;
	default:
		return a;
	}
}

/* RETURN's channel c of a pixel in 1/255, before rounding, from the pixel's four buffer values. */
static double ref_return(const float *a, int c, double value)
{
	double al = fmin(fmax(value * a[3], 0), 1);
	double x = fmin(fmax(value * a[c], 0), c == 3 ? 1 : al);

	return 255 * x;
}

/* One op on a random fixture, a random clip and rect (or none): everything checked against the
 * copy. */
static void op_once(enum raster_accum_op op, bool with_rect)
{
	static struct fixture f, old;
	double value = rnd_int(0, 3) == 0 ? rnd_in(-2, 2) : rnd_in(0, 1.5);

	fixture_init(&f);
	f.s.clip = (struct raster_rect){rnd_int(-5, W / 2), rnd_int(-5, H / 2),
					rnd_int(W / 2, W + 5), rnd_int(H / 2, H + 5)};
	struct raster_rect rect = {rnd_int(-8, W), rnd_int(-8, H), rnd_int(0, W + 8),
				   rnd_int(0, H + 8)};
	struct raster_rect box = raster_rect_intersect(f.s.clip, raster_rect_of_size(W, H));

	if (with_rect)
		box = raster_rect_intersect(box, rect);
	old = f;
	CHECK(raster_accum(&f.acc, &f.s, op, (float)value, with_rect ? &rect : NULL) == 0, "%s",
	      op_names[op]);

	double worst_acc = 0, worst_px = 0;
	bool outside_ok = true, valid = true;

	for (int32_t y = 0; y < H; y++) {
		for (int32_t x = 0; x < W; x++) {
			bool in = x >= box.x0 && x < box.x1 && y >= box.y0 && y < box.y1;
			size_t pi = (size_t)y * (size_t)f.s.stride + (size_t)x;
			size_t ai = (size_t)y * (size_t)f.acc.stride + 4 * (size_t)x;
			uint32_t p = f.px[pi];

			valid = valid && (op != RASTER_ACCUM_RETURN || !in || premultiplied(p));
			if (!in || op == RASTER_ACCUM_RETURN)
				outside_ok = outside_ok &&
					     !memcmp(&f.rgba[ai], &old.rgba[ai], 4 * sizeof(float));
			if (!in || op != RASTER_ACCUM_RETURN)
				outside_ok = outside_ok && p == old.px[pi];
			if (!in)
				continue;
			for (int c = 0; c < 4; c++) {
				if (op == RASTER_ACCUM_RETURN) {
					double d = fabs(chan(p, c) -
							ref_return(&old.rgba[ai], c, (float)value));
					worst_px = fmax(worst_px, d);
					continue;
				}
				double r = ref_acc(op, old.rgba[ai + c], chan(old.px[pi], c),
						   (float)value);
				worst_acc = fmax(worst_acc,
						 fabs(f.rgba[ai + c] - r) / fmax(1, fabs(r)));
			}
		}
	}
	/* float arithmetic: two or three roundings of 2^-24 each. */
	CHECK(worst_acc <= 4e-7, "%s: buffer off by %g (relative)", op_names[op], worst_acc);
	/* rounded once to nearest: 1/2, and a float rounding of the product. */
	CHECK(worst_px <= 0.5 + 1e-4, "%s: pixel off by %g/255", op_names[op], worst_px);
	CHECK(valid, "%s: a returned pixel is not premultiplied", op_names[op]);
	CHECK(outside_ok, "%s: wrote outside rect ∩ clip or into what it must not", op_names[op]);
}

static void test_ops_against_reference(void)
{
	for (int op = 0; op < RASTER_ACCUM_OP_COUNT; op++)
		for (int i = 0; i < 40; i++)
			op_once((enum raster_accum_op)op, i % 2);
}

/* RETURN of values far outside 0 .. 1, negative, and colour above alpha: clamped into valid pixels.
 */
static void test_return_clamps(void)
{
	static struct fixture f;
	const float cases[][4] = {
		{2, 3, 4, 5},
		{-1, -2, -3, -4},
		{0.9f, 0.2f, 0.1f, 0.5f},
		{0.5f, 0.5f, 0.5f, 0},
		{1e30f, -1e30f, 0.25f, 1e30f},
		{0.1f, 0.2f, 0.3f, -0.5f},
	};
	size_t n = sizeof(cases) / sizeof(cases[0]);

	fixture_init(&f);
	for (size_t i = 0; i < n; i++)
		memcpy(&f.rgba[4 * i], cases[i], sizeof(cases[i]));
	CHECK(raster_accum(&f.acc, &f.s, RASTER_ACCUM_RETURN, 1, NULL) == 0, "return");
	for (size_t i = 0; i < n; i++) {
		uint32_t p = f.px[i];
		double a = fmin(fmax(cases[i][3], 0), 1);

		CHECK(premultiplied(p), "case %zu: %08x not premultiplied", i, p);
		for (int c = 0; c < 4; c++) {
			double want = 255 * fmin(fmax(cases[i][c], 0), c == 3 ? 1 : a);
			CHECK(fabs(chan(p, c) - want) <= 0.5, "case %zu channel %d: %g, not %g", i,
			      c, chan(p, c), want);
		}
	}
}

/* Every bad input: -EINVAL, surface and buffer as they were. */
static void test_bad_input(void)
{
	static struct fixture f, old;

	fixture_init(&f);
	old = f;

	struct raster_accum a = f.acc;
	struct raster_surface s = f.s;

	a.width = W - 1;
	CHECK(raster_accum(&a, &f.s, RASTER_ACCUM_RETURN, 1, NULL) == -EINVAL, "width");
	a = f.acc, a.height = H + 1;
	CHECK(raster_accum(&a, &f.s, RASTER_ACCUM_LOAD, 1, NULL) == -EINVAL, "height");
	a = f.acc, a.stride = 4 * W - 1;
	CHECK(raster_accum(&a, &f.s, RASTER_ACCUM_ADD, 1, NULL) == -EINVAL, "stride");
	a = f.acc, a.stride = -4 * W;
	CHECK(raster_accum(&a, &f.s, RASTER_ACCUM_ADD, 1, NULL) == -EINVAL, "negative stride");
	a = f.acc, a.rgba = NULL;
	CHECK(raster_accum(&a, &f.s, RASTER_ACCUM_MULT, 1, NULL) == -EINVAL, "no floats");
	CHECK(raster_accum(NULL, &f.s, RASTER_ACCUM_MULT, 1, NULL) == -EINVAL, "no buffer");
	CHECK(raster_accum(&f.acc, NULL, RASTER_ACCUM_MULT, 1, NULL) == -EINVAL, "no surface");
	s.stride = W - 1;
	CHECK(raster_accum(&f.acc, &s, RASTER_ACCUM_RETURN, 1, NULL) == -EINVAL, "surface");
	CHECK(raster_accum(&f.acc, &f.s, RASTER_ACCUM_OP_COUNT, 1, NULL) == -EINVAL, "op");
	CHECK(raster_accum(&f.acc, &f.s, (enum raster_accum_op) - 1, 1, NULL) == -EINVAL, "op -1");
	CHECK(raster_accum(&f.acc, &f.s, RASTER_ACCUM_RETURN, NAN, NULL) == -EINVAL, "NaN");
	CHECK(raster_accum(&f.acc, &f.s, RASTER_ACCUM_ACCUM, INFINITY, NULL) == -EINVAL, "inf");
	CHECK(raster_accum(&f.acc, &f.s, RASTER_ACCUM_LOAD, -INFINITY, NULL) == -EINVAL, "-inf");
	CHECK(!memcmp(&f, &old, sizeof(f)), "something was written");
}

/* A random star-shaped (so simple) polygon of n points around (cx, cy). */
static void star(struct raster_point *p, int n, double cx, double cy, double r0, double r1)
{
	double phase = rnd_in(0, 2 * M_PI);

	for (int i = 0; i < n; i++) {
		double t = phase + 2 * M_PI * (i + rnd_in(0.1, 0.9)) / n, r = rnd_in(r0, r1);
		p[i] = (struct raster_point){cx + r * cos(t), cy + r * sin(t)};
	}
}

#define SUB 64
#define SW 48
#define SH 40
#define SHAPES 6
#define SPTS 9

/*
 * The precision claim. 64 sub-frames, each SHAPES translucent overlapping
 * polygons (alpha 0.3 .. 0.6) moved a little from frame to frame, drawn
 * with exact AA on a cleared surface; the buffer's average against the
 * exact mean of the 8-bit frames, and the best 8-bit running average (each
 * step R = R + (F - R) / k correctly rounded) against the same.
 */
static void test_average_precision(void)
{
	static uint32_t px[SW * SH];
	static float rgba[4 * SW * SH];
	static double sum[4 * SW * SH];
	static uint32_t run8[4 * SW * SH];
	struct raster_surface s = {px, SW, SH, SW, {0, 0, SW, SH}, NULL};
	struct raster_accum acc = {rgba, SW, SH, 4 * SW};
	struct raster_point base[SHAPES][SPTS], moved[SPTS];
	uint32_t colors[SHAPES], count = SPTS;
	struct raster_style st = raster_style_default();

	for (int k = 0; k < SHAPES; k++) {
		star(base[k], SPTS, rnd_in(10, SW - 10), rnd_in(10, SH - 10), 4, 18);
		colors[k] = (uint32_t)rnd_int(77, 153) << 24 | (uint32_t)rnd_int(0, 0xffffff);
	}
	memset(sum, 0, sizeof(sum));
	memset(run8, 0, sizeof(run8));
	CHECK(raster_accum(&acc, &s, RASTER_ACCUM_MULT, 0, NULL) == 0, "zero");
	for (int f = 1; f <= SUB; f++) {
		CHECK(raster_clear(&s, NULL, 0) == 0, "clear");
		for (int k = 0; k < SHAPES; k++) {
			double dx = rnd_in(-1.5, 1.5), dy = rnd_in(-1.5, 1.5);

			for (int i = 0; i < SPTS; i++)
				moved[i] =
					(struct raster_point){base[k][i].x + dx, base[k][i].y + dy};
			st.color = colors[k];
			CHECK(raster_fill_polygon(ctx, &s, moved, &count, 1, &st) == 0, "fill");
		}
		CHECK(raster_accum(&acc, &s, RASTER_ACCUM_ACCUM, 1.0f / SUB, NULL) == 0, "accum");
		for (int i = 0; i < SW * SH; i++) {
			for (int c = 0; c < 4; c++) {
				uint32_t v = (uint32_t)chan(px[i], c), *r = &run8[4 * i + c];
				uint32_t num = (uint32_t)(f - 1) * *r + v;

				sum[4 * i + c] += v;
				*r = (2 * num + (uint32_t)f) / (2 * (uint32_t)f);
			}
		}
	}
	CHECK(raster_accum(&acc, &s, RASTER_ACCUM_RETURN, 1, NULL) == 0, "return");

	double worst = 0, worst8 = 0;

	for (int i = 0; i < SW * SH; i++) {
		for (int c = 0; c < 4; c++) {
			double mean = sum[4 * i + c] / SUB;

			worst = fmax(worst, fabs(chan(px[i], c) - mean));
			worst8 = fmax(worst8, fabs(run8[4 * i + c] - mean));
		}
	}
	printf("# average of %d sub-frames: max error %.4f/255 through the buffer, "
	       "%.4f/255 as an 8-bit running average\n",
	       SUB, worst, worst8);
	/* one rounding to nearest, and float sums of 64 terms: far below 1e-3. */
	CHECK(worst <= 0.5 + 1e-3, "buffer's average off by %g/255", worst);
	CHECK(worst8 > worst + 1, "the 8-bit average (%g) is not worse", worst8);
	CHECK(worst8 >= 3, "the 8-bit average drifts only %g/255", worst8);
}

/* Bit-reversed i of a 32-bit word, as a fraction: the base-2 radical inverse. */
static double radical_inverse2(uint32_t i)
{
	i = (i << 16) | (i >> 16);
	i = ((i & 0x00ff00ffu) << 8) | ((i & 0xff00ff00u) >> 8);
	i = ((i & 0x0f0f0f0fu) << 4) | ((i & 0xf0f0f0f0u) >> 4);
	i = ((i & 0x33333333u) << 2) | ((i & 0xccccccccu) >> 2);
	i = ((i & 0x55555555u) << 1) | ((i & 0xaaaaaaaau) >> 1);
	return i / 4294967296.0;
}

#define TW 64
#define TH 64
#define TPTS 14

struct taa_error {
	double mean, max; /* over the pixels the outline touches, in 1/255 */
	double over; /* the largest error less its pixel's bound (<= 0 when every pixel keeps it) */
};

/* Whether the segment a b meets the open square of pixel (x, y) (Liang-Barsky). */
static bool crosses(struct raster_point a, struct raster_point b, int x, int y)
{
	double t0 = 0, t1 = 1, d[2] = {b.x - a.x, b.y - a.y}, o[2] = {a.x, a.y}, lo[2] = {x, y};

	for (int k = 0; k < 2; k++) {
		if (d[k] == 0) {
			if (o[k] <= lo[k] || o[k] >= lo[k] + 1)
				return false;
			continue;
		}
		double u = (lo[k] - o[k]) / d[k], v = (lo[k] + 1 - o[k]) / d[k];

		t0 = fmax(t0, fmin(u, v));
		t1 = fmin(t1, fmax(u, v));
	}
	return t0 < t1;
}

/*
 * A polygon drawn aliased K times (K a power of 2), shifted by the K
 * points of Hammersley's (0, m, 2)-net over the pixel, x (i + 1/2) / K and
 * y the radical inverse of i plus 1/(2K), less 1/2 each: pixel centres
 * then sample the shape at that net (mirrored), and each pixel's value is
 * the fraction of its points inside the shape, against the exact area
 * coverage.
 *
 * The bound: a net of K = 2^m points has exactly one point in every cell
 * of any nx x ny grid of the pixel with nx ny = K, so the estimate is
 * exact in every cell the outline misses and off by at most the whole
 * cell, 1/K, in each it crosses. A straight edge crosses at most nx + ny -
 * 1 cells, least for nx, ny = 2^floor(m/2), 2^ceil(m/2); so a pixel that n
 * edges cross is within n (nx + ny - 1) / K of 255, plus RETURN's rounding
 * (1/2).
 */
static struct taa_error taa_run(const struct raster_point *poly, const struct oracle_image *cov,
				int k)
{
	static uint32_t px[TW * TH];
	static float rgba[4 * TW * TH];
	struct raster_surface s = {px, TW, TH, TW, {0, 0, TW, TH}, NULL};
	struct raster_accum acc = {rgba, TW, TH, 4 * TW};
	struct raster_style st = raster_style_default();
	struct raster_point p[TPTS];
	uint32_t count = TPTS;
	struct taa_error e = {0, 0, -INFINITY};
	int edge = 0, m = 0, nx, ny;

	while ((1 << m) < k)
		m++;
	nx = 1 << m / 2, ny = 1 << (m + 1) / 2;
	st.aa = RASTER_AA_NONE;
	for (int i = 0; i < k; i++) {
		double dx = (i + 0.5) / k - 0.5, dy = radical_inverse2((uint32_t)i) + 0.5 / k - 0.5;

		for (int j = 0; j < TPTS; j++)
			p[j] = (struct raster_point){poly[j].x + dx, poly[j].y + dy};
		CHECK(raster_clear(&s, NULL, 0) == 0, "clear");
		CHECK(raster_fill_polygon(ctx, &s, p, &count, 1, &st) == 0, "fill");
		CHECK(raster_accum(&acc, &s, i ? RASTER_ACCUM_ACCUM : RASTER_ACCUM_LOAD, 1.0f / k,
				   NULL) == 0,
		      "accum");
	}
	CHECK(raster_accum(&acc, &s, RASTER_ACCUM_RETURN, 1, NULL) == 0, "return");
	for (int y = 0; y < TH; y++) {
		for (int x = 0; x < TW; x++) {
			double c = cov->cov[y * TW + x];
			int n = 0;

			for (int j = 0; j < TPTS; j++)
				n += crosses(poly[j], poly[(j + 1) % TPTS], x, y);
			if (!n)
				continue;
			double bound = 255.0 * n * (nx + ny - 1) / k + 0.5;

			for (int ch4 = 0; ch4 < 4; ch4++) {
				double d = fabs(chan(px[y * TW + x], ch4) - 255 * c);
				e.mean += d / 4;
				e.max = fmax(e.max, d);
				e.over = fmax(e.over, d - bound);
			}
			edge++;
		}
	}
	e.mean /= edge ? edge : 1;
	return e;
}

/*
 * Temporal antialiasing across frames: K = 1 .. 64 jittered aliased
 * frames of random star-shaped polygons against the exact coverage, every
 * pixel within taa_run's bound, and K = 64 better than K = 4 in the mean
 * by at least the Monte Carlo rate, sqrt(16) (each crossed cell's error
 * averages to 0 over where its point lies, so the sum of n (nx + ny - 1)
 * such errors grows as its square root), and in the maximum.
 */
static void test_temporal_aa(void)
{
	static const int ks[] = {1, 2, 4, 8, 16, 32, 64};
	struct oracle_image *cov = oracle_image_create(TW, TH);
	struct raster_point poly[TPTS];
	struct oracle_pt o[TPTS];
	uint32_t count = TPTS;
	struct taa_error sum[7];
	const int trials = 6;

	CHECK(cov != NULL, "oracle image");
	if (!cov)
		return;
	for (size_t i = 0; i < 7; i++)
		sum[i] = (struct taa_error){0, 0, -INFINITY};
	for (int t = 0; t < trials; t++) {
		star(poly, TPTS, TW / 2.0, TH / 2.0, 14, 30);
		for (int j = 0; j < TPTS; j++)
			o[j] = (struct oracle_pt){poly[j].x, poly[j].y};
		CHECK(oracle_area(cov, o, &count, 1) == 0, "oracle");
		for (size_t i = 0; i < 7; i++) {
			struct taa_error e = taa_run(poly, cov, ks[i]);
			sum[i].mean += e.mean / trials;
			sum[i].max = fmax(sum[i].max, e.max);
			sum[i].over = fmax(sum[i].over, e.over);
		}
	}
	for (size_t i = 0; i < 7; i++) {
		printf("# temporal AA K=%d: mean %.3f/255, max %.3f/255 over edge pixels\n", ks[i],
		       sum[i].mean, sum[i].max);
		CHECK(sum[i].over <= 1e-9, "K=%d: a pixel passes its bound by %g/255", ks[i],
		      sum[i].over);
	}
	CHECK(sum[6].mean < sum[2].mean / 4, "mean at K=64 (%g) not below K=4's / 4 (%g)",
	      sum[6].mean, sum[2].mean / 4);
	CHECK(sum[6].max < sum[2].max, "max at K=64 (%g) not below K=4's (%g)", sum[6].max,
	      sum[2].max);
	oracle_image_destroy(cov);
}

int main(void)
{
	ctx = raster_ctx_create();
	if (!ctx)
		return 1;
	RUN(test_ops_against_reference);
	RUN(test_return_clamps);
	RUN(test_bad_input);
	RUN(test_average_precision);
	RUN(test_temporal_aa);
	raster_ctx_destroy(ctx);
	return check_done();
}
