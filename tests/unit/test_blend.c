/* SPDX-License-Identifier: MIT */
/*
 * Blend operators (raster.h, enum raster_blend). blend.c's arithmetic
 * against a double-precision reference of raster.h's formulas, on every
 * pair of replicated channels and on random premultiplied pixels; SRC_OVER
 * through the operator helpers equal to blend_pixel bit for bit. Drawing:
 * solid pixels of rects and polygons over varied destinations against the
 * formula at full coverage where the exact area oracle says the shape
 * covers the pixel; edge pixels against the formula at the coverage the
 * draw has there; every call, AA mode and fill method honouring the
 * operator (a draw with op over D equals the formula applied to the same
 * draw SRC_OVER onto transparent black), images on each of their paths and
 * textured meshes too, with every filter and wrap; each pixel combined once (onto
 * transparent black every operator but DST_OUT gives the SRC_OVER pixels
 * exactly, however often the shape overlaps itself); bands equal one draw;
 * bad operators refused. Every result is checked to stay premultiplied.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../image.h"
#include "../oracle/oracle.h"
#include "blend.h"
#include "raster.h"

#define WHITE 0xffffffffu
#define W 40
#define H 32
/* blend.c rounds its exact result once: 1/2 of 1/255, plus double rounding. */
#define EXACT_OP 0.5000001
/* SRC_OVER rounds coverage into s' and a_s' first: up to 1.5/255 below full coverage. */
#define SRC_OVER_PARTIAL 1.5
/* The property of drawing: s' read back from a SRC_OVER draw, itself rounded. */
#define DRAW_TOL 2.0

static const enum raster_blend ops[] = {
	RASTER_BLEND_SRC_OVER, RASTER_BLEND_SRC,    RASTER_BLEND_ADD,
	RASTER_BLEND_MULTIPLY, RASTER_BLEND_SCREEN, RASTER_BLEND_DST_OUT,
};
static const char *const op_names[] = {"src_over", "src", "add", "multiply", "screen", "dst_out"};
#define NOPS (sizeof(ops) / sizeof(ops[0]))

static struct raster_ctx *ctx;

/* xorshift64*, so failures reproduce. */
static uint64_t rng = 0x9e3779b97f4a7c15ull;

static uint32_t rnd32(void)
{
	rng ^= rng >> 12;
	rng ^= rng << 25;
	rng ^= rng >> 27;
	return (uint32_t)((rng * 2685821657736338717ull) >> 32);
}

static double rnd_in(double lo, double hi)
{
	return lo + (hi - lo) * (rnd32() / 4294967296.0);
}

static uint32_t ch(uint32_t p, int k)
{
	return p >> 8 * k & 255;
}

static bool premultiplied(uint32_t p)
{
	return ch(p, 0) <= ch(p, 3) && ch(p, 1) <= ch(p, 3) && ch(p, 2) <= ch(p, 3);
}

/* A random premultiplied pixel: alpha often 0 or 255, channels often 0 or alpha. */
static uint32_t rnd_premul(void)
{
	uint32_t k = rnd32() % 8, a = k == 0 ? 0 : k == 1 ? 255 : rnd32() % 256, p = a << 24;

	for (int i = 0; i < 3; i++) {
		uint32_t j = rnd32() % 6, c = j == 0 ? 0 : j == 1 ? a : rnd32() % (a + 1);

		p |= c << 8 * i;
	}
	return p;
}

/* A random straight colour for a style or a vertex: often opaque, sometimes transparent. */
static uint32_t rnd_argb(void)
{
	uint32_t k = rnd32() % 8, c = rnd32();

	return k < 3 ? c | 0xff000000u : k == 3 ? c & 0x00ffffffu : c;
}

/*
 * raster.h's formula for op, per channel, in double: sp is s' (s times
 * the coverage c), spa its alpha, d and da the pixel's; all in 0 .. 1.
 */
static double formula(enum raster_blend op, double sp, double spa, double c, double d, double da)
{
	switch (op) {
	case RASTER_BLEND_SRC_OVER:
		return sp + d * (1 - spa);
	case RASTER_BLEND_SRC:
		return sp + d * (1 - c);
	case RASTER_BLEND_ADD:
		return fmin(1, sp + d);
	case RASTER_BLEND_MULTIPLY:
		return sp * d + sp * (1 - da) + d * (1 - spa);
	case RASTER_BLEND_SCREEN:
		return sp + d - sp * d;
	default:
		return d * (1 - spa);
	}
}

/* Largest channel error, in 1/255, of got against the formula of s' (0 .. 255 each) at c over d. */
static double error_of(uint32_t got, enum raster_blend op, const double sp[4], double c, uint32_t d)
{
	double worst = 0;

	for (int k = 0; k < 4; k++) {
		double want = 255 * formula(op, sp[k] / 255, sp[3] / 255, c, ch(d, k) / 255.0,
					    ch(d, 3) / 255.0);
		double e = fabs(ch(got, k) - want);

		worst = e > worst ? e : worst;
	}
	return worst;
}

/* s' = s c exactly, for the colour s (premultiplied) at coverage cov / 255. */
static void covered(uint32_t s, uint32_t cov, double sp[4])
{
	for (int k = 0; k < 4; k++)
		sp[k] = ch(s, k) * (cov / 255.0);
}

/* The bound blend.c keeps for op at coverage cov. */
static double bound(enum raster_blend op, uint32_t cov)
{
	return op == RASTER_BLEND_SRC_OVER && cov < 255 ? SRC_OVER_PARTIAL : EXACT_OP;
}

/* ---- the arithmetic ---- */

/* One check of blend_any against the formula; the worst error is kept per op. */
static int check_any(enum raster_blend op, uint32_t d, uint32_t s, uint32_t cov, double *worst)
{
	uint32_t got = blend_any(d, s, cov, op);
	double sp[4], e;

	covered(s, cov, sp);
	e = error_of(got, op, sp, cov / 255.0, d);
	*worst = e > *worst ? e : *worst;
	return (e > bound(op, cov)) + !premultiplied(got) + (cov == 0 && got != d);
}

/*
 * Every pair of channel values s, d, each replicated into all four
 * channels (so s and d are premultiplied and every channel tests the same
 * case), at coverages from 0 to 255; then random premultiplied pixels.
 * Zero coverage leaves d exactly as it was under every operator.
 */
static void test_operators_match_double_reference(void)
{
	static const uint32_t covs[] = {0, 1, 2, 64, 127, 128, 200, 254, 255};

	for (size_t o = 0; o < NOPS; o++) {
		double worst = 0;
		int bad = 0;

		for (uint32_t sv = 0; sv < 256; sv++)
			for (uint32_t dv = 0; dv < 256; dv++)
				for (size_t i = 0; i < sizeof(covs) / sizeof(covs[0]); i++)
					bad += check_any(ops[o], dv * 0x01010101u, sv * 0x01010101u,
							 covs[i], &worst);
		for (int i = 0; i < 400000; i++) {
			uint32_t d = rnd_premul(), s = rnd_premul(), cov = rnd32() % 256;

			bad += check_any(ops[o], d, s, cov, &worst);
		}
		CHECK(bad == 0,
		      "%s: %d results off the formula, not premultiplied or not the "
		      "destination at zero coverage (worst %.3f/255)",
		      op_names[o], bad, worst);
		printf("# %s: worst channel error %.3f/255\n", op_names[o], worst);
	}
}

/*
 * A channel past its alpha in d (no premultiplied pixel): every channel
 * still gets its own formula (MULTIPLY's, whose result could pass 1, with
 * such a channel taken as the alpha), no carry into the next; a run four
 * pixels at a time gives the pixels one by one do.
 */
static void test_non_premultiplied_destination_stays_in_bytes(void)
{
	int bad = 0;

	for (size_t o = 0; o < NOPS; o++) {
		for (int i = 0; i < 100000; i++) {
			uint32_t d[5], e[5], s = rnd_premul(), cov = i % 3 ? rnd32() % 256 : 255;
			double sp[4];

			for (int k = 0; k < 5; k++)
				d[k] = e[k] = rnd32();
			blend_op_span(e, 5, s, cov, ops[o]);
			covered(s, cov, sp);
			for (int j = 0; j < 5; j++) {
				uint32_t got = blend_any(d[j], s, cov, ops[o]), da = ch(d[j], 3);

				bad += got != e[j];
				for (int k = 0; k < 4; k++) {
					uint32_t dc = ch(d[j], k);
					double want;

					if (ops[o] == RASTER_BLEND_MULTIPLY)
						dc = dc < da ? dc : da;
					want = 255 * formula(ops[o], sp[k] / 255, sp[3] / 255,
							     cov / 255.0, dc / 255.0, da / 255.0);
					bad += fabs(ch(got, k) - want) > bound(ops[o], cov);
				}
			}
		}
	}
	CHECK(bad == 0, "%d channels off their own formula over a non-premultiplied pixel", bad);
}

/*
 * SRC_OVER through blend_op_pixel, blend_op_span, blend_any and
 * blend_any_span is blend_pixel of blend_cover, bit for bit, and so is
 * blend_cover4; every other operator's span equals its pixels one by one.
 */
static void test_src_over_helpers_equal_blend_pixel(void)
{
	int bad = 0;

	for (int i = 0; i < 20000; i++) {
		uint32_t d[37], e[37], f[37], g[37], h[37], s = rnd_premul(), cov = rnd32() % 256;
		int32_t n = (int32_t)(rnd32() % 38);

		if (i % 4 == 0)
			s |= 0xff000000u; /* an opaque colour: the store path */
		if (i % 5 == 0)
			cov = 255;
		for (int k = 0; k < 37; k++)
			d[k] = e[k] = f[k] = g[k] = h[k] = rnd_premul();
		for (int k = 0; k < n; k++)
			blend_pixel(&d[k], blend_cover(s, cov));
		blend_op_span(e, n, s, cov, RASTER_BLEND_SRC_OVER);
		blend_any_span(f, n, s, cov, RASTER_BLEND_SRC_OVER);
		for (int k = 0; k < n; k++) {
			blend_op_pixel(&g[k], s, cov, RASTER_BLEND_SRC_OVER);
			h[k] = blend_any(h[k], s, cov, RASTER_BLEND_SRC_OVER);
		}
		bad += memcmp(d, e, sizeof(d)) != 0;
		bad += memcmp(d, f, sizeof(d)) != 0;
		bad += memcmp(d, g, sizeof(d)) != 0;
		bad += memcmp(d, h, sizeof(d)) != 0;

		/* four pixels at once, each its own coverage */
		uint32_t q[4], r[4], c4[4];

		for (int k = 0; k < 4; k++) {
			q[k] = r[k] = rnd_premul();
			c4[k] = rnd32() % 4 ? rnd32() % 256 : 255 * (rnd32() & 1);
			c4[k] |= c4[k] << 16;
			blend_op_pixel(&r[k], s, c4[k] & 255, RASTER_BLEND_SRC_OVER);
		}
		blend_v4 a, sv = (blend_v4){0} + s;

		memcpy(&a, c4, sizeof(a));
		blend_cover4(q, a, sv);
		bad += memcmp(q, r, sizeof(q)) != 0;

		/* the other operators: a span is its pixels */
		enum raster_blend op = ops[1 + rnd32() % (NOPS - 1)];

		for (int k = 0; k < n; k++)
			e[k] = blend_any(f[k] = d[k], s, cov, op);
		blend_op_span(f, n, s, cov, op);
		bad += memcmp(e, f, (size_t)n * sizeof(*e)) != 0;
	}
	CHECK(bad == 0, "%d SRC_OVER helpers or spans differ from blend_pixel", bad);
}

/*
 * blend_op_pixels (colours a pixel each, as textures give them) is
 * blend_any of each pixel, for every operator: runs of every length from
 * every offset, without a mask and with masks whose coverages are full in
 * runs of four (the vector path), partial, zero or mixed.
 */
static void test_pixels_are_blend_any_of_each(void)
{
	enum { N = 41 };
	int bad = 0, checked = 0;

	for (int rep = 0; rep < 4000; rep++) {
		uint32_t d[N], e[N], f[N], src[N], mask[N];
		enum raster_blend op = ops[rep % NOPS];
		int kind = rep / NOPS % 4, n = (int)(rnd32() % N), at = (int)(rnd32() % 4);

		for (int k = 0; k < N; k++) {
			uint32_t c = kind == 1 ? 255 : kind == 2 ? rnd32() % 256 : rnd32() % 3 ? 255 : rnd32() % 256;

			d[k] = rnd_premul();
			src[k] = rnd_premul();
			mask[k] = c << 24 | (rnd32() & 0xffffff);
		}
		if (at + n > N)
			n = N - at;
		memcpy(e, d, sizeof(d));
		memcpy(f, d, sizeof(d));
		for (int k = at; k < at + n; k++) {
			uint32_t cov = kind ? mask[k] >> 24 : 255;

			if (cov)
				e[k] = blend_any(e[k], src[k], cov, op);
		}
		blend_op_pixels(f + at, src + at, kind ? mask + at : NULL, n, op);
		bad += memcmp(e, f, sizeof(e)) != 0;
		checked++;
	}
	CHECK(bad == 0, "%d of %d runs of blend_op_pixels differ from blend_any of each pixel", bad,
	      checked);
}

/*
 * blend_any_quad (the edge pixels of a band row, four coverages at once;
 * AVX2 where the CPU has it) and blend_any_quad4 (SSE2) are blend_any of
 * each pixel whose coverage is not 0, for every operator:
 * coverages 0, 255, near either end and random, random premultiplied
 * colours and pixels, none to four pixels.
 */
static void test_quads_are_blend_any_of_each(void)
{
	static const uint32_t edge[] = { 0, 1, 2, 127, 128, 253, 254, 255 };
	int bad = 0, checked = 0;

	for (int rep = 0; rep < 200000; rep++) {
		enum raster_blend op = ops[rep % NOPS];
		uint32_t d[4], e[4], f[4], src = rnd_premul();
		int32_t n = rep / NOPS % 5 ? 4 : (int32_t)(rnd32() % 4);
		blend_v4 cov;

		for (int k = 0; k < 4; k++) {
			cov[k] = rnd32() % 2 ? edge[rnd32() % 8] : rnd32() % 256;
			f[k] = e[k] = d[k] = rnd_premul();
		}
		for (int k = 0; k < n; k++)
			if (cov[k])
				e[k] = blend_any(e[k], src, cov[k], op);
		blend_any_quad(d, cov, n, src, op);
		blend_any_quad4(f, cov, n, src, op);
		bad += memcmp(d, e, sizeof(d)) != 0 || memcmp(f, e, sizeof(f)) != 0;
		checked++;
	}
	CHECK(bad == 0, "%d of %d quads differ from blend_any of each pixel", bad, checked);
}

#if defined(__x86_64__) || defined(__i386__)
/*
 * blend_any_oct (a band row's pairs of quads at eight coverages, in AVX2;
 * MULTIPLY, SCREEN and DST_OUT eight in one step) is blend_any of each
 * pixel whose coverage is not 0, for every operator: coverages 0, 255,
 * near either end and random, in both halves, random premultiplied
 * colours and pixels (and channels past their alpha, which MULTIPLY
 * counts as the alpha), untouched around the eight.
 */
static void test_octs_are_blend_any_of_each(void)
{
	static const uint32_t edge[] = { 0, 1, 2, 127, 128, 253, 254, 255 };
	int bad = 0, checked = 0;

	if (!__builtin_cpu_supports("avx2")) {
		printf("# no AVX2 here: blend_any_oct is not called\n");
		return;
	}
	for (int rep = 0; rep < 100000; rep++) {
		enum raster_blend op = ops[rep % NOPS];
		uint32_t d[10], e[10], src = rnd_premul();
		blend_v4 lo, hi;

		for (int k = 0; k < 10; k++)
			e[k] = d[k] = rep % 7 ? rnd_premul() : rnd32();
		for (int k = 0; k < 4; k++) {
			lo[k] = rnd32() % 2 ? edge[rnd32() % 8] : rnd32() % 256;
			hi[k] = rnd32() % 2 ? edge[rnd32() % 8] : rnd32() % 256;
		}
		for (int k = 0; k < 8; k++) {
			uint32_t cov = k < 4 ? lo[k] : hi[k - 4];

			if (cov)
				e[1 + k] = blend_any(e[1 + k], src, cov, op);
		}
		blend_any_oct(d + 1, lo, hi, src, op);
		bad += memcmp(d, e, sizeof(d)) != 0;
		checked++;
	}
	CHECK(bad == 0, "%d of %d octs differ from blend_any of each pixel", bad, checked);
}
#else
static void test_octs_are_blend_any_of_each(void)
{
	printf("# not x86: no blend_any_oct\n");
}
#endif

/*
 * blend_any_span (runs of one colour at one coverage; MULTIPLY's and
 * ADD's at full coverage eight pixels a step where the CPU has AVX2) is
 * blend_any of each pixel, for every operator, runs of every length up to
 * 70 from every offset, at full and at random coverage, untouched around
 * the run.
 */
static void test_spans_are_blend_any_of_each(void)
{
	enum { MAX = 70, PAD = 8 };
	uint32_t d[MAX + 2 * PAD], e[MAX + 2 * PAD];
	int bad = 0, checked = 0;

	for (int rep = 0; rep < 20000; rep++) {
		enum raster_blend op = ops[rep % NOPS];
		int32_t n = (int32_t)(rnd32() % (MAX + 1)), at = (int32_t)(rnd32() % PAD);
		uint32_t src = rnd_premul(), cov = rnd32() % 4 ? 255 : rnd32() % 256;

		for (int k = 0; k < MAX + 2 * PAD; k++)
			e[k] = d[k] = rnd_premul();
		for (int k = 0; k < n; k++)
			e[at + k] = blend_any(e[at + k], src, cov, op);
		blend_any_span(d + at, n, src, cov, op);
		bad += memcmp(d, e, sizeof(d)) != 0;
		checked++;
	}
	CHECK(bad == 0, "%d of %d spans differ from blend_any of each pixel", bad, checked);
}

/* blend_mul4 is blend_mul in every lane, for every channel value and factor. */
static void test_mul4_equals_mul_exhaustively(void)
{
	int bad = 0;

	for (uint32_t a = 0; a < 256; a++) {
		for (uint32_t x = 0; x < 256; x += 4) {
			/* four pixels, each channel a different value x .. x + 3 */
			uint32_t in[4], out[4];
			blend_v4 v;

			for (uint32_t k = 0; k < 4; k++)
				in[k] = (x + k) * 0x01010101u ^ (k << 8 | k << 24);
			memcpy(&v, in, sizeof(v));
			v = blend_mul4(v, (blend_v8){ 0 } + (uint16_t)a);
			memcpy(out, &v, sizeof(v));
			for (uint32_t k = 0; k < 4; k++)
				bad += out[k] != blend_mul(in[k], a);
		}
	}
	CHECK(bad == 0, "%d pixels of blend_mul4 differ from blend_mul", bad);
}

/*
 * Runs of every length to 300 at every alignment: blend_fill is n stores
 * of the colour and touches nothing else; blend_span of a translucent
 * colour (four pixels a step, the last four overlapping; eight a step
 * past BLEND_SPAN_LONG where the CPU has AVX2) is blend_pixel of each, and
 * so is blend_span4 at every length, the long runs' path without AVX2.
 */
static void test_long_runs_equal_their_pixels(void)
{
	enum { MAX = 300, PAD = 8 };
	static uint32_t d[MAX + 2 * PAD], e[MAX + 2 * PAD], f[MAX + 2 * PAD];
	int bad = 0;

	for (int32_t n = 0; n <= MAX; n++) {
		for (int32_t at = 0; at < 4; at++) {
			uint32_t s = rnd_premul() & 0xfeffffffu, v = rnd32();

			s = s >> 24 ? s : s | 0x01000000u; /* translucent, not transparent */
			for (int k = 0; k < MAX + 2 * PAD; k++)
				d[k] = e[k] = rnd_premul();
			memcpy(f, d, sizeof(f));
			blend_span(d + PAD + at, n, s);
			blend_span4(f + PAD + at, n, s); /* the path without AVX2 */
			for (int k = 0; k < n; k++)
				blend_pixel(&e[PAD + at + k], s);
			bad += memcmp(d, e, sizeof(d)) != 0;
			bad += memcmp(f, e, sizeof(f)) != 0;
			blend_fill(d + PAD + at, (size_t)n, v);
			for (int k = 0; k < n; k++)
				e[PAD + at + k] = v;
			bad += memcmp(d, e, sizeof(d)) != 0;
		}
	}
	CHECK(bad == 0, "%d runs differ from their pixels one by one", bad);
}

/* SRC_OVER's formula for one pixel: s + d (255 - a_s) / 255 in each channel, correctly rounded. */
static uint32_t over_formula(uint32_t d, uint32_t s)
{
	uint32_t ia = 255 - (s >> 24), r = 0;

	for (int k = 0; k < 4; k++)
		r |= (ch(s, k) + (2 * ch(d, k) * ia + 255) / 510) << 8 * k;
	return r;
}

#if defined(__x86_64__) || defined(__i386__)
/* blend_span16 of the n >= 16 pixels at d, if the CPU has AVX-512 F and BW; whether it ran. */
static bool span16_if_cpu(uint32_t *d, int32_t n, uint32_t s)
{
	if (!__builtin_cpu_supports("avx512bw"))
		return false;
	blend_span16(d, n, s);
	return true;
}
#else
static bool span16_if_cpu(uint32_t *d, int32_t n, uint32_t s)
{
	(void)d, (void)n, (void)s;
	return false;
}
#endif

enum { RUN_MAX = 80, RUN_PAD = 16 };

/*
 * A translucent run of n pixels at offset at past a 64-byte boundary, by
 * blend_span16 if sixteen, else blend_span, onto random premultiplied
 * pixels: whether it differs from SRC_OVER's formula pixel by pixel or
 * touches a pixel around it; -1 if the CPU cannot run blend_span16.
 */
static int run_differs(bool sixteen, int32_t n, int32_t at, uint32_t s)
{
	static _Alignas(64) uint32_t d[RUN_MAX + 2 * RUN_PAD], e[RUN_MAX + 2 * RUN_PAD];
	uint32_t *r = d + RUN_PAD + at, *q = e + RUN_PAD + at;

	for (int k = 0; k < RUN_MAX + 2 * RUN_PAD; k++)
		d[k] = e[k] = rnd_premul();
	for (int k = 0; k < n; k++)
		q[k] = over_formula(q[k], s);
	if (!sixteen)
		blend_span(r, n, s);
	else if (!span16_if_cpu(r, n, s))
		return -1;
	return memcmp(d, e, sizeof(d)) != 0;
}

/*
 * Translucent runs of every length 0 .. 80 from every offset 0 .. 15 past
 * a 64-byte boundary equal SRC_OVER's formula pixel by pixel, the pixels
 * around them untouched: blend_span (whichever path the CPU takes:
 * sixteen pixels a step from 64 where it has AVX-512, else eight past
 * BLEND_SPAN_LONG, as under valgrind, whose CPU has none) and, where it
 * has AVX-512, blend_span16 itself at every length from 16. Colours of
 * alpha 0, 1, 254 and random, over random premultiplied pixels.
 */
static void test_sixteen_wide_runs_equal_the_formula(void)
{
	int bad = 0, bad16 = 0, runs16 = 0;

	for (int i = 0; i < (RUN_MAX + 1) * 16 * 4; i++) {
		int32_t n = i / 64, at = i / 4 % 16, c = i % 4;
		uint32_t a = c == 0 ? 0 : c == 1 ? 1 : c == 2 ? 254 : rnd32() % 255;
		uint32_t s = blend_premultiply(a << 24 | (rnd32() & 0xffffff));
		int r16 = n >= 16 ? run_differs(true, n, at, s) : -1;

		bad += run_differs(false, n, at, s);
		bad16 += r16 > 0;
		runs16 += r16 >= 0;
	}
	if (!runs16)
		printf("# no AVX-512 here: blend_span16 is not called\n");
	CHECK(bad == 0, "%d runs of blend_span differ from the formula", bad);
	CHECK(bad16 == 0, "%d of %d runs of blend_span16 differ from the formula", bad16, runs16);
}

/* ---- drawing ---- */

/* A W x H image of random premultiplied pixels, the stride's columns too. */
static struct img varied(void)
{
	struct img im = img_new(W, H, 0);

	for (size_t i = 0; i < (size_t)im.s.stride * H; i++)
		im.px[i] = rnd_premul();
	return im;
}

static struct img copy_of(const struct img *a)
{
	struct img b = img_new(a->s.width, a->s.height, 0);

	memcpy(b.px, a->px, sizeof(uint32_t) * (size_t)a->s.stride * (size_t)a->s.height);
	b.s.clip = a->s.clip;
	return b;
}

static bool all_premultiplied(const struct img *im)
{
	for (size_t i = 0; i < (size_t)im->s.stride * (size_t)im->s.height; i++)
		if (!premultiplied(im->px[i]))
			return false;
	return true;
}

static struct raster_style style_of(uint32_t argb, enum raster_aa aa, enum raster_blend op)
{
	struct raster_style st = raster_style_default();

	st.color = argb;
	st.aa = aa;
	st.blend = op;
	st.seed = 11;
	return st;
}

static void random_convex(struct raster_point *p, uint32_t n, double cx, double cy, double r)
{
	double a0 = rnd_in(0, 6.283185307179586);

	for (uint32_t i = 0; i < n; i++) {
		double a = a0 + 6.283185307179586 * i / n, k = r * rnd_in(0.7, 1);

		p[i] = (struct raster_point){cx + k * cos(a), cy + k * sin(a)};
	}
}

/* Exact area coverage of one contour over the W x H window. */
static struct oracle_image *area_of(const struct raster_point *p, uint32_t n)
{
	struct oracle_image *img = oracle_image_create(W, H);
	struct oracle_pt q[64];

	for (uint32_t i = 0; i < n; i++)
		q[i] = (struct oracle_pt){p[i].x, p[i].y};
	if (img && oracle_area(img, q, &n, 1)) {
		oracle_image_destroy(img);
		return NULL;
	}
	return img;
}

/*
 * Pixels the oracle says the shape covers wholly take the formula at full
 * coverage, within EXACT_OP (SRC_OVER's too: its s' is exact there); those
 * it leaves out keep the destination exactly.
 */
static int check_solid(const struct img *r, const struct img *d, const struct oracle_image *cov,
		       enum raster_blend op, uint32_t argb, int *solid)
{
	uint32_t s = blend_premultiply(argb);
	double sp[4];
	int bad = 0;

	covered(s, 255, sp);
	for (int y = 0; y < H; y++) {
		for (int x = 0; x < W; x++) {
			double c = cov->cov[y * W + x];

			if (c == 1) {
				bad += error_of(px(r, x, y), op, sp, 1, px(d, x, y)) > EXACT_OP;
				*solid += 1;
			} else if (c == 0) {
				bad += px(r, x, y) != px(d, x, y);
			}
		}
	}
	return bad + !all_premultiplied(r);
}

/* One shape of the solid-pixel test: a rect or a polygon through the given call. */
static int draw_solid_shape(int k, struct img *im, const struct raster_style *st,
			    struct raster_point *p, uint32_t *n)
{
	double x0 = rnd_in(-4, 20), y0 = rnd_in(-4, 14), w = rnd_in(2, 30), h = rnd_in(2, 24);

	if (k % 3 == 0) { /* whole pixels: the rect's own fast path */
		x0 = floor(x0), y0 = floor(y0), w = floor(w), h = floor(h);
	}
	if (k % 3 < 2) {
		*n = 4;
		p[0] = (struct raster_point){x0, y0};
		p[1] = (struct raster_point){x0 + w, y0};
		p[2] = (struct raster_point){x0 + w, y0 + h};
		p[3] = (struct raster_point){x0, y0 + h};
		return raster_fill_rect(ctx, &im->s, x0 + w, y0, -w, h, st);
	}
	*n = 3 + rnd32() % 9;
	random_convex(p, *n, rnd_in(5, 35), rnd_in(5, 27), rnd_in(4, 18));
	return raster_fill_polygon(ctx, &im->s, p, n, 1, st);
}

/* Rects (whole-pixel and not) and convex polygons, exact AA, over random pixels. */
static void test_solid_pixels_over_varied_destination(void)
{
	int bad = 0, solid = 0;

	for (size_t o = 0; o < NOPS; o++) {
		for (int k = 0; k < 60; k++) {
			struct img d = varied(), r = copy_of(&d);
			struct raster_style st = style_of(rnd_argb(), RASTER_AA_EXACT, ops[o]);
			struct raster_point p[16];
			uint32_t n;
			int ret = draw_solid_shape(k, &r, &st, p, &n);
			struct oracle_image *cov = area_of(p, n);

			CHECK(ret == 0 && cov, "draw %d", ret);
			if (cov)
				bad += check_solid(&r, &d, cov, ops[o], st.color, &solid);
			oracle_image_destroy(cov);
			img_free(&d);
			img_free(&r);
		}
	}
	CHECK(bad == 0, "%d solid pixels off the formula (or pixels outside changed)", bad);
	CHECK(solid > 20000, "only %d solid pixels checked", solid);
}

/*
 * Draws the same shape three times: opaque white SRC_OVER onto
 * transparent black (its alpha is the coverage), the colour SRC_OVER onto
 * transparent black (s' at every pixel), the colour with op over d.
 */
struct shot {
	struct img cov, sp, r;
};

typedef int draw_fn(struct img *im, const void *shape, uint32_t argb, enum raster_blend op,
		    bool white);

static int shoot(draw_fn *draw, const void *shape, const struct img *d, uint32_t argb,
		 enum raster_blend op, struct shot *sh)
{
	int err;

	sh->cov = img_new(W, H, 0);
	sh->sp = img_new(W, H, 0);
	sh->r = copy_of(d);
	sh->cov.s.clip = sh->sp.s.clip = d->s.clip;
	err = draw(&sh->cov, shape, WHITE, RASTER_BLEND_SRC_OVER, true);
	err = err ? err : draw(&sh->sp, shape, argb, RASTER_BLEND_SRC_OVER, false);
	return err ? err : draw(&sh->r, shape, argb, op, false);
}

static void shot_free(struct shot *sh)
{
	img_free(&sh->cov);
	img_free(&sh->sp);
	img_free(&sh->r);
}

/*
 * The draw with op over d against the formula of the SRC_OVER draw's s'
 * and coverage, within tol per pixel; where the coverage is 0 the pixel
 * is d's exactly. Returns the pixels that fail; *edge counts the partly
 * covered ones.
 */
static int check_shot(const struct shot *sh, const struct img *d, enum raster_blend op, double tol,
		      int *edge)
{
	int bad = !all_premultiplied(&sh->r);

	for (int y = 0; y < H; y++) {
		for (int x = W; x < d->s.stride; x++) /* the stride's columns beyond the width */
			bad += px(&sh->r, x, y) != px(d, x, y);
		for (int x = 0; x < W; x++) {
			uint32_t c = px(&sh->cov, x, y) >> 24, s = px(&sh->sp, x, y);
			double sp[4];

			for (int k = 0; k < 4; k++)
				sp[k] = ch(s, k);
			if (!c) {
				bad += px(&sh->r, x, y) != px(d, x, y);
				continue;
			}
			*edge += c < 255;
			bad += error_of(px(&sh->r, x, y), op, sp, c / 255.0, px(d, x, y)) > tol;
		}
	}
	return bad;
}

struct poly {
	struct raster_point p[48];
	uint32_t counts[3], nc;
	struct raster_style st;
};

static int draw_poly(struct img *im, const void *shape, uint32_t argb, enum raster_blend op,
		     bool white)
{
	const struct poly *pl = shape;
	struct raster_style st = pl->st;

	(void)white;
	st.color = argb;
	st.blend = op;
	return raster_fill_polygon(ctx, &im->s, pl->p, pl->counts, pl->nc, &st);
}

/* Random polygons: convex, star-like with holes, self-intersecting; any rule and method. */
static void random_poly(struct poly *pl, enum raster_aa aa)
{
	uint32_t n = 0;

	pl->nc = rnd32() % 2 ? 1 : 2 + rnd32() % 2;
	for (uint32_t c = 0; c < pl->nc; c++) {
		uint32_t k = 3 + rnd32() % 13;

		if (rnd32() % 2) {
			random_convex(pl->p + n, k, rnd_in(0, W), rnd_in(0, H), rnd_in(2, 20));
		} else {
			for (uint32_t i = 0; i < k; i++)
				pl->p[n + i] =
					(struct raster_point){rnd_in(-6, W + 6), rnd_in(-6, H + 6)};
		}
		pl->counts[c] = k;
		n += k;
	}
	pl->st = style_of(0, aa, RASTER_BLEND_SRC_OVER);
	pl->st.rule = rnd32() % 2 ? RASTER_FILL_EVEN_ODD : RASTER_FILL_NONZERO;
	pl->st.method = rnd32() % 2 ? RASTER_METHOD_TESSELLATE : RASTER_METHOD_SCANLINE;
	pl->st.seed = rnd32();
}

/*
 * Exact AA edge pixels at the coverage the draw has there (the opaque
 * white draw's alpha): within blend.c's bound of the formula; and that
 * coverage is the shape's, within 2/255 of the exact area oracle.
 */
static void test_edge_pixels_take_their_coverage(void)
{
	int bad = 0, edge = 0, far = 0;

	for (size_t o = 0; o < NOPS; o++) {
		for (int k = 0; k < 40; k++) {
			struct img d = varied();
			struct poly pl;
			struct shot sh;
			uint32_t argb = rnd_argb();
			double tol = ops[o] == RASTER_BLEND_SRC_OVER ? SRC_OVER_PARTIAL : EXACT_OP;

			random_poly(&pl, RASTER_AA_EXACT);
			pl.nc = 1;
			pl.st.method = k % 2 ? RASTER_METHOD_TESSELLATE : RASTER_METHOD_SCANLINE;
			random_convex(pl.p, pl.counts[0], rnd_in(5, 35), rnd_in(5, 27),
				      rnd_in(1, 16));
			CHECK(shoot(draw_poly, &pl, &d, argb, ops[o], &sh) == 0, "draw");

			/* the exact s' of the colour at the draw's own coverage */
			uint32_t s = blend_premultiply(argb);
			struct oracle_image *cov = area_of(pl.p, pl.counts[0]);

			for (int y = 0; y < H; y++) {
				for (int x = 0; x < W; x++) {
					uint32_t c = px(&sh.cov, x, y) >> 24;
					double sp[4];

					covered(s, c, sp);
					edge += c > 0 && c < 255;
					bad += error_of(px(&sh.r, x, y), ops[o], sp, c / 255.0,
							px(&d, x, y)) > tol;
					far += cov && fabs(c - 255 * cov->cov[y * W + x]) > 2.0;
				}
			}
			bad += !all_premultiplied(&sh.r);
			oracle_image_destroy(cov);
			shot_free(&sh);
			img_free(&d);
		}
	}
	CHECK(bad == 0, "%d pixels off the formula at their coverage", bad);
	CHECK(far == 0, "%d coverages off the exact area", far);
	CHECK(edge > 5000, "only %d edge pixels", edge);
}

/* A random clip for the property tests: often the whole surface. */
static struct raster_rect rnd_clip(void)
{
	if (rnd32() % 3)
		return (struct raster_rect){0, 0, W, H};
	return (struct raster_rect){(int32_t)(rnd32() % 15), (int32_t)(rnd32() % 12),
				    20 + (int32_t)(rnd32() % 25), 16 + (int32_t)(rnd32() % 20)};
}

/* Runs the property of check_shot on n random shapes of one kind, every operator. */
static int property(draw_fn *draw, const void *const *shapes, int n, int *edge)
{
	int bad = 0;

	for (int k = 0; k < n; k++) {
		for (size_t o = 0; o < NOPS; o++) {
			struct img d = varied();
			struct shot sh;
			uint32_t argb = rnd_argb();
			int err;

			d.s.clip = rnd_clip();
			err = shoot(draw, shapes[k], &d, argb, ops[o], &sh);
			CHECK(err == 0, "draw: %d", err);
			bad += check_shot(&sh, &d, ops[o], DRAW_TOL, edge);
			shot_free(&sh);
			img_free(&d);
		}
	}
	return bad;
}

/* Every AA mode with both methods and rules, on every operator. */
static void test_polygons_every_mode_take_the_operator(void)
{
	static struct poly pl[RASTER_AA_COUNT * 8];
	const void *shapes[RASTER_AA_COUNT * 8];
	int edge = 0, bad;

	for (int i = 0; i < RASTER_AA_COUNT * 8; i++) {
		random_poly(&pl[i], (enum raster_aa)(i % RASTER_AA_COUNT));
		shapes[i] = &pl[i];
	}
	bad = property(draw_poly, shapes, RASTER_AA_COUNT * 8, &edge);
	CHECK(bad == 0, "%d pixels off the formula", bad);
	CHECK(edge > 5000, "only %d edge pixels", edge);
}

struct rect {
	double x, y, w, h;
	enum raster_aa aa;
};

static int draw_rect(struct img *im, const void *shape, uint32_t argb, enum raster_blend op,
		     bool white)
{
	const struct rect *r = shape;
	struct raster_style st = style_of(argb, r->aa, op);

	(void)white;
	return raster_fill_rect(ctx, &im->s, r->x, r->y, r->w, r->h, &st);
}

static void test_rects_take_the_operator(void)
{
	static struct rect rc[60];
	const void *shapes[60];
	int edge = 0, bad;

	for (int i = 0; i < 60; i++) {
		rc[i] = (struct rect){rnd_in(-5, 30), rnd_in(-5, 25), rnd_in(-30, 40),
				      rnd_in(-25, 30), (enum raster_aa)(i % RASTER_AA_COUNT)};
		if (i % 3 == 0)
			rc[i] = (struct rect){floor(rc[i].x), floor(rc[i].y), floor(rc[i].w),
					      floor(rc[i].h), rc[i].aa};
		shapes[i] = &rc[i];
	}
	bad = property(draw_rect, shapes, 60, &edge);
	CHECK(bad == 0, "%d pixels off the formula", bad);
}

/* Lines: single aliased and AA hairlines, batches of apart ones, wide strokes, 1-px polylines. */
struct line {
	struct raster_point p[12];
	uint32_t n;
	int call; /* 0 draw_line, 1 draw_lines, 2 stroke_polyline */
	bool closed;
	struct raster_style st;
};

static int draw_line(struct img *im, const void *shape, uint32_t argb, enum raster_blend op,
		     bool white)
{
	const struct line *l = shape;
	struct raster_style st = l->st;

	(void)white;
	st.color = argb;
	st.blend = op;
	if (l->call == 0)
		return raster_draw_line(ctx, &im->s, l->p[0], l->p[1], &st);
	if (l->call == 1)
		return raster_draw_lines(ctx, &im->s, l->p, l->n / 2, &st);
	return raster_stroke_polyline(ctx, &im->s, l->p, l->n, l->closed, &st);
}

static void random_line(struct line *l, int i)
{
	l->call = i % 3;
	l->st = style_of(0, (enum raster_aa)(rnd32() % RASTER_AA_COUNT), RASTER_BLEND_SRC_OVER);
	l->st.cap = (enum raster_cap)(rnd32() % RASTER_CAP_COUNT);
	l->st.join = (enum raster_join)(rnd32() % RASTER_JOIN_COUNT);
	l->st.seed = rnd32();
	l->closed = rnd32() & 1;
	if (l->call == 0) {
		/* a segment: aliased or AA hairline, or a wide stroke */
		l->n = 2;
		l->p[0] = (struct raster_point){rnd_in(-5, W + 5), rnd_in(-5, H + 5)};
		l->p[1] = (struct raster_point){rnd_in(-5, W + 5), rnd_in(-5, H + 5)};
		l->st.line_width = (i / 3) % 2 ? 0 : rnd_in(0, 7);
		if ((i / 3) % 4 == 1)
			l->st.aa = RASTER_AA_NONE;
		if ((i / 3) % 8 == 1) {
			/* ends 2^56 px away: the aliased walk's wide integers */
			struct raster_point m = {W / 2.0, H / 2.0},
					    u = {l->p[1].x - l->p[0].x, l->p[1].y - l->p[0].y};

			l->p[0] = (struct raster_point){m.x - u.x * 0x1p56, m.y - u.y * 0x1p56};
			l->p[1] = (struct raster_point){m.x + u.x * 0x1p56, m.y + u.y * 0x1p56};
		}
	} else if (l->call == 1) {
		/* parallel lines 4 px apart: no pixel is drawn by two of them */
		double dx = rnd_in(10, 30), dy = rnd_in(-2, 2), x = rnd_in(0, 8);

		l->n = 12;
		for (uint32_t k = 0; k < 6; k++) {
			l->p[2 * k] = (struct raster_point){x, 2 + 5.0 * k};
			l->p[2 * k + 1] = (struct raster_point){x + dx, 2 + 5.0 * k + dy};
		}
		l->st.line_width = rnd_in(0, 1);
	} else {
		/* a polyline as one shape: a wide stroke, or a 1-px AA stroke */
		l->n = 2 + rnd32() % 10;
		for (uint32_t k = 0; k < l->n; k++)
			l->p[k] = (struct raster_point){rnd_in(-3, W + 3), rnd_in(-3, H + 3)};
		l->st.line_width = rnd32() % 3 ? rnd_in(1.01, 8) : rnd_in(0, 1);
		if (l->st.line_width <= 1 && l->st.aa == RASTER_AA_NONE)
			l->st.aa = RASTER_AA_EXACT; /* aliased polylines set their vertices twice */
	}
}

static void test_lines_and_strokes_take_the_operator(void)
{
	static struct line ln[90];
	const void *shapes[90];
	int edge = 0, bad, aliased = 0;

	for (int i = 0; i < 90; i++) {
		random_line(&ln[i], i);
		aliased += ln[i].st.aa == RASTER_AA_NONE && ln[i].st.line_width <= 1;
		shapes[i] = &ln[i];
	}
	bad = property(draw_line, shapes, 90, &edge);
	CHECK(bad == 0, "%d pixels off the formula", bad);
	CHECK(edge > 2000 && aliased >= 5, "only %d edge pixels, %d aliased hairlines", edge,
	      aliased);
}

/* Meshes with per-vertex colour (the white draw makes every vertex white), maybe W and depth. */
struct mesh_shape {
	struct raster_vertex v[24];
	struct raster_mesh m;
	struct raster_style st;
	bool depth;
	float z[W * H];
};

static int draw_mesh(struct img *im, const void *shape, uint32_t argb, enum raster_blend op,
		     bool white)
{
	const struct mesh_shape *ms = shape;
	struct raster_vertex v[24];
	struct raster_mesh m = ms->m;
	struct raster_style st = ms->st;
	float z[W * H];
	struct raster_depth depth = {z, W, H, W};
	struct raster_depth_test test = {RASTER_DEPTH_LESS, true};

	memcpy(v, ms->v, sizeof(v));
	memcpy(z, ms->z, sizeof(z));
	for (uint32_t i = 0; white && i < m.nvertices; i++)
		v[i].color = WHITE;
	m.vertices = v;
	st.color = argb;
	st.blend = op;
	return raster_draw_mesh(ctx, &im->s, &m, &st, ms->depth ? &depth : NULL, &test);
}

static void random_mesh(struct mesh_shape *ms, int i)
{
	uint32_t n = 3 * (1 + rnd32() % 8);

	for (uint32_t k = 0; k < n; k++)
		ms->v[k] = (struct raster_vertex){
			rnd_in(-4, W + 4), rnd_in(-4, H + 4), rnd_in(0, 1), rnd_in(0.5, 4), 0, 0,
			rnd_argb()};
	for (int k = 0; k < W * H; k++)
		ms->z[k] = (float)rnd_in(0.2, 1);
	ms->m = (struct raster_mesh){ms->v, n, RASTER_VERTEX_COLOR, NULL, n, RASTER_TRIANGLES,
				     NULL};
	if (i % 3 == 1)
		ms->m.attrs |= RASTER_VERTEX_W;
	ms->depth = i % 4 == 2;
	if (ms->depth)
		ms->m.attrs |= RASTER_VERTEX_Z;
	if (i % 5 == 3)
		ms->m.topology = RASTER_TRIANGLE_STRIP;
	ms->st = style_of(0, (enum raster_aa)(i % RASTER_AA_COUNT), RASTER_BLEND_SRC_OVER);
	ms->st.seed = rnd32();
}

static void test_meshes_take_the_operator(void)
{
	static struct mesh_shape ms[RASTER_AA_COUNT * 5];
	const void *shapes[RASTER_AA_COUNT * 5];
	int edge = 0, bad;

	for (int i = 0; i < RASTER_AA_COUNT * 5; i++) {
		random_mesh(&ms[i], i);
		shapes[i] = &ms[i];
	}
	bad = property(draw_mesh, shapes, RASTER_AA_COUNT * 5, &edge);
	CHECK(bad == 0, "%d pixels off the formula", bad);
	CHECK(edge > 2000, "only %d edge pixels", edge);

	/* without per-vertex colour: style->color, transparent ones included */
	for (int i = 0; i < RASTER_AA_COUNT * 5; i++)
		ms[i].m.attrs &= ~RASTER_VERTEX_COLOR;
	bad = property(draw_mesh, shapes, RASTER_AA_COUNT * 5, &edge);
	CHECK(bad == 0, "%d pixels of flat meshes off the formula", bad);
}

/* A texture of TEX x TEX texels: random premultiplied ones, and all white for the coverage. */
#define TEX 8
static uint32_t texels[TEX * TEX], white_texels[TEX * TEX];
static uint32_t mips[TEX * TEX], white_mips[TEX * TEX];

struct image_shape {
	struct raster_point q[4];
	struct raster_sampler s;
	struct raster_style st;
	struct mesh_shape *mesh; /* NULL: raster_draw_image of q */
};

static int draw_textured(struct img *im, const void *shape, uint32_t argb, enum raster_blend op,
			 bool white)
{
	const struct image_shape *is = shape;
	struct raster_texture t = {white ? white_texels : texels, TEX, TEX, TEX,
				   white ? white_mips : mips, white};
	struct raster_sampler sm = is->s;
	struct raster_style st = is->st;

	sm.texture = &t;
	st.blend = op;
	if (!is->mesh)
		return raster_draw_image(ctx, &im->s, &sm, is->q, &st);

	struct mesh_shape ms = *is->mesh;

	ms.m.sampler = &sm;
	return draw_mesh(im, &ms, argb, op, white);
}

/* Quads that take each path of raster_draw_image: texels 1:1, scaled rectangles, any quad. */
static void random_image(struct image_shape *is, int i)
{
	double x = floor(rnd_in(-6, W - 2)), y = floor(rnd_in(-6, H - 2));
	double w = i % 3 == 0 ? TEX : rnd_in(3, 30), h = i % 3 == 0 ? TEX : rnd_in(3, 30);

	if (i % 2) { /* whole-pixel edges, for the scaled rectangles in every AA mode */
		w = ceil(w);
		h = ceil(h);
	}
	double a = rnd_in(0, 6.283), c = cos(a), sn = sin(a);

	is->mesh = NULL;
	is->st = style_of(0, (enum raster_aa)(rnd32() % RASTER_AA_COUNT), RASTER_BLEND_SRC_OVER);
	is->st.seed = rnd32();
	is->s = (struct raster_sampler){NULL, (enum raster_filter)(rnd32() % RASTER_FILTER_COUNT),
					(enum raster_wrap)(rnd32() % RASTER_WRAP_COUNT),
					(enum raster_wrap)(rnd32() % RASTER_WRAP_COUNT)};
	if (i % 3 == 2) { /* turned about its centre */
		double cx = x + w / 2, cy = y + h / 2, hx[4] = {-1, 1, 1, -1}, hy[4] = {-1, -1, 1, 1};

		for (int k = 0; k < 4; k++)
			is->q[k] = (struct raster_point){cx + c * hx[k] * w / 2 - sn * hy[k] * h / 2,
							 cy + sn * hx[k] * w / 2 + c * hy[k] * h / 2};
		return;
	}
	is->q[0] = (struct raster_point){x, y};
	is->q[1] = (struct raster_point){x + w, y};
	is->q[2] = (struct raster_point){x + w, y + h};
	is->q[3] = (struct raster_point){x, y + h};
}

static void test_images_and_textured_meshes_take_the_operator(void)
{
	static struct image_shape is[RASTER_AA_COUNT * 12];
	static struct mesh_shape ms[RASTER_AA_COUNT * 6];
	struct raster_texture t = {texels, TEX, TEX, TEX, NULL, false};
	struct raster_texture tw = {white_texels, TEX, TEX, TEX, NULL, true};
	const void *shapes[RASTER_AA_COUNT * 12];
	int edge = 0, bad, n = RASTER_AA_COUNT * 12;

	for (int k = 0; k < TEX * TEX; k++) {
		texels[k] = rnd_premul();
		white_texels[k] = WHITE;
	}
	CHECK(raster_mipmap_bytes(TEX, TEX) <= sizeof(mips), "mip levels fit");
	CHECK(raster_mipmap_build(&t, mips, NULL) == 0 && raster_mipmap_build(&tw, white_mips, NULL) == 0,
	      "mip levels built");
	for (int i = 0; i < n; i++) {
		random_image(&is[i], i);
		if (i % 4 == 3) { /* a textured mesh with u, v from the vertices' places */
			struct mesh_shape *m = &ms[i / 4];

			random_mesh(m, i / 4);
			m->m.attrs |= RASTER_VERTEX_UV;
			for (uint32_t k = 0; k < m->m.nvertices; k++) {
				m->v[k].u = m->v[k].x / 16;
				m->v[k].v = m->v[k].y / 16;
			}
			is[i].mesh = m;
		}
		shapes[i] = &is[i];
	}
	bad = property(draw_textured, shapes, n, &edge);
	CHECK(bad == 0, "%d pixels off the formula", bad);
	CHECK(edge > 1000, "only %d edge pixels", edge);
}

/*
 * Onto transparent black every operator but DST_OUT leaves exactly s'
 * (what SRC_OVER leaves), DST_OUT leaves 0: a pixel combined twice would
 * show. Shapes that overlap themselves many times: overlapping contours
 * (winding up to 3), self-crossing strokes with round joins, meshes of
 * overlapping triangles, 1-px AA polylines crossing themselves.
 */
static void test_each_pixel_combined_once(void)
{
	int bad = 0;

	for (int k = 0; k < 90; k++) {
		struct poly pl;
		struct line ln;
		struct mesh_shape *ms = malloc(sizeof(*ms));
		draw_fn *draw[3] = {draw_poly, draw_line, draw_mesh};
		const void *shape[3] = {&pl, &ln, ms};
		uint32_t argb = rnd_argb();

		random_poly(&pl, (enum raster_aa)(k % RASTER_AA_COUNT));
		pl.st.rule = RASTER_FILL_NONZERO;
		random_line(&ln, 2);
		ln.st.aa = (enum raster_aa)(k % RASTER_AA_COUNT);
		ln.st.join = RASTER_JOIN_ROUND;
		if (ln.st.aa == RASTER_AA_NONE)
			ln.st.line_width = rnd_in(1.5, 8);
		random_mesh(ms, k);
		for (int s = 0; s < 3; s++) {
			struct img want = img_new(W, H, 0);

			CHECK(draw[s](&want, shape[s], argb, RASTER_BLEND_SRC_OVER, false) == 0,
			      "draw");
			for (size_t o = 1; o < NOPS; o++) {
				struct img got = img_new(W, H, 0), zero = img_new(W, H, 0);
				bool erase = ops[o] == RASTER_BLEND_DST_OUT;

				CHECK(draw[s](&got, shape[s], argb, ops[o], false) == 0, "draw");
				bad += !img_same(&got, erase ? &zero : &want);
				img_free(&got);
				img_free(&zero);
			}
			img_free(&want);
		}
		free(ms);
	}
	CHECK(bad == 0, "%d draws onto transparent black differ from s'", bad);
}

/* Largest channel difference of two images. */
static int max_diff(const struct img *a, const struct img *b)
{
	int worst = 0;

	for (int y = 0; y < H; y++) {
		for (int x = 0; x < W; x++) {
			for (int k = 0; k < 4; k++) {
				int d = abs((int)ch(px(a, x, y), k) - (int)ch(px(b, x, y), k));

				worst = d > worst ? d : worst;
			}
		}
	}
	return worst;
}

/*
 * A mesh or an aliased hairline drawn in two bands of rows (two clips)
 * equals one draw, for every operator: exactly, as the SRC_OVER draws do
 * (test_mesh), but for exact AA meshes, whose strips a clip cuts
 * differently: there within the coverage's rounding. (A polygon is
 * clipped in double, which may move an edge by more.)
 */
static void test_bands_equal_one_draw(void)
{
	int bad = 0;

	for (int k = 0; k < 40; k++) {
		struct line ln;
		struct mesh_shape *ms = malloc(sizeof(*ms));
		draw_fn *draw[2] = {draw_line, draw_mesh};
		const void *shape[2] = {&ln, ms};
		int32_t cut = 1 + (int32_t)(rnd32() % (H - 1));

		random_line(&ln, 0);
		ln.st.aa = RASTER_AA_NONE;
		ln.st.line_width = 0;
		random_mesh(ms, k);
		for (int s = 0; s < 2; s++) {
			for (size_t o = 0; o < NOPS; o++) {
				struct img one = varied(), two = copy_of(&one);
				uint32_t argb = rnd_argb();

				CHECK(draw[s](&one, shape[s], argb, ops[o], false) == 0, "draw");
				two.s.clip = (struct raster_rect){0, 0, W, cut};
				CHECK(draw[s](&two, shape[s], argb, ops[o], false) == 0, "draw");
				two.s.clip = (struct raster_rect){0, cut, W, H};
				CHECK(draw[s](&two, shape[s], argb, ops[o], false) == 0, "draw");
				bad += max_diff(&one, &two) >
				       (s && ms->st.aa == RASTER_AA_EXACT ? 2 : 0);
				img_free(&one);
				img_free(&two);
			}
		}
		free(ms);
	}
	CHECK(bad == 0, "%d banded draws differ from one draw", bad);
}

/*
 * SRC of a transparent colour erases what it covers (no call skips it as
 * invisible); DST_OUT of an opaque one too; both leave the rest as it was.
 */
static void test_src_transparent_and_dst_out_erase(void)
{
	static const uint32_t colours[] = {0x00000000u, 0x00ff8040u};
	struct raster_point a = {4.5, 6.5}, b = {30.5, 6.5}, ends[2] = {a, b};
	struct raster_vertex v[3] = {
		{2, 2, 0, 1, 0, 0, 0}, {38, 4, 0, 1, 0, 0, 0}, {20, 30, 0, 1, 0, 0, 0}};
	struct raster_mesh m = {v, 3, 0, NULL, 3, RASTER_TRIANGLES, NULL};
	int bad = 0;

	for (int i = 0; i < 4; i++) {
		enum raster_blend op = i < 2 ? RASTER_BLEND_SRC : RASTER_BLEND_DST_OUT;
		uint32_t argb = i < 2 ? colours[i] : 0xff000000u | rnd32();
		struct raster_style st = style_of(argb, RASTER_AA_NONE, op);

		for (int call = 0; call < 5; call++) {
			struct img d = varied(), r = copy_of(&d);

			v[0].color = v[1].color = v[2].color = argb;
			m.attrs = call == 4 ? RASTER_VERTEX_COLOR : 0;
			CHECK((call == 0   ? raster_fill_rect(ctx, &r.s, 3, 5, 20, 9, &st)
			       : call == 1 ? raster_draw_line(ctx, &r.s, a, b, &st)
			       : call == 2 ? raster_draw_lines(ctx, &r.s, ends, 1, &st)
					   : raster_draw_mesh(ctx, &r.s, &m, &st, NULL, NULL)) == 0,
			      "draw");
			/* pixels inside become transparent, others keep d */
			for (int y = 0; y < H; y++) {
				for (int x = 0; x < W; x++) {
					bool in = call == 0  ? x >= 3 && x < 23 && y >= 5 && y < 14
						  : call < 3 ? y == 6 && x >= 4 && x <= 30
							     : px(&r, x, y) != px(&d, x, y);

					bad += in ? px(&r, x, y) != 0
						  : px(&r, x, y) != px(&d, x, y);
				}
			}
			img_free(&d);
			img_free(&r);
		}
	}
	CHECK(bad == 0, "%d pixels not erased or changed outside", bad);
}

/* The default operator is SRC_OVER; one past the last, or far out, is refused by every call. */
static void test_bad_operator_refused(void)
{
	static const uint32_t bad_ops[] = {RASTER_BLEND_COUNT, RASTER_BLEND_COUNT + 1, 0x7fffffffu,
					   0xffffffffu};
	struct raster_point p[4] = {{1, 1}, {30, 2}, {20, 25}, {3, 20}};
	struct raster_vertex v[3] = {
		{2, 2, 0, 1, 0, 0, WHITE}, {38, 4, 0, 1, 0, 0, WHITE}, {20, 30, 0, 1, 0, 0, WHITE}};
	struct raster_mesh m = {v, 3, RASTER_VERTEX_COLOR, NULL, 3, RASTER_TRIANGLES, NULL};
	uint32_t four = 4;
	int wrong = 0;

	CHECK(raster_style_default().blend == RASTER_BLEND_SRC_OVER, "default operator");
	for (size_t i = 0; i < sizeof(bad_ops) / sizeof(bad_ops[0]); i++) {
		struct img d = varied(), r = copy_of(&d);
		struct raster_style st = style_of(WHITE, RASTER_AA_EXACT, RASTER_BLEND_SRC_OVER);

		memcpy(&st.blend, &bad_ops[i], sizeof(st.blend));
		wrong += raster_style_check(&st) != -EINVAL;
		wrong += raster_fill_polygon(ctx, &r.s, p, &four, 1, &st) != -EINVAL;
		wrong += raster_fill_rect(ctx, &r.s, 1, 1, 20, 20, &st) != -EINVAL;
		wrong += raster_draw_line(ctx, &r.s, p[0], p[2], &st) != -EINVAL;
		wrong += raster_draw_lines(ctx, &r.s, p, 2, &st) != -EINVAL;
		wrong += raster_stroke_polyline(ctx, &r.s, p, 4, true, &st) != -EINVAL;
		wrong += raster_draw_mesh(ctx, &r.s, &m, &st, NULL, NULL) != -EINVAL;
		st.aa = RASTER_AA_NONE;
		wrong += raster_draw_line(ctx, &r.s, p[0], p[2], &st) != -EINVAL;
		wrong += raster_draw_mesh(ctx, &r.s, &m, &st, NULL, NULL) != -EINVAL;
		st.line_width = 5;
		wrong += raster_stroke_polyline(ctx, &r.s, p, 4, false, &st) != -EINVAL;
		wrong += !img_same(&d, &r);
		img_free(&d);
		img_free(&r);
	}
	CHECK(wrong == 0, "%d calls took a bad operator or drew", wrong);
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_operators_match_double_reference);
	RUN(test_non_premultiplied_destination_stays_in_bytes);
	RUN(test_src_over_helpers_equal_blend_pixel);
	RUN(test_mul4_equals_mul_exhaustively);
	RUN(test_pixels_are_blend_any_of_each);
	RUN(test_quads_are_blend_any_of_each);
	RUN(test_octs_are_blend_any_of_each);
	RUN(test_spans_are_blend_any_of_each);
	RUN(test_long_runs_equal_their_pixels);
	RUN(test_sixteen_wide_runs_equal_the_formula);
	RUN(test_solid_pixels_over_varied_destination);
	RUN(test_edge_pixels_take_their_coverage);
	RUN(test_polygons_every_mode_take_the_operator);
	RUN(test_rects_take_the_operator);
	RUN(test_lines_and_strokes_take_the_operator);
	RUN(test_meshes_take_the_operator);
	RUN(test_images_and_textured_meshes_take_the_operator);
	RUN(test_each_pixel_combined_once);
	RUN(test_bands_equal_one_draw);
	RUN(test_src_transparent_and_dst_out_erase);
	RUN(test_bad_operator_refused);
	raster_ctx_destroy(ctx);
	return check_done();
}
