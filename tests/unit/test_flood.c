/* SPDX-License-Identifier: MIT */
/*
 * Flood fill (raster.h, raster_flood_fill) against a naive reference: a
 * per-pixel breadth-first search with a visited map, in this file, on the
 * surface as it was. Random mazes, spirals, checkerboards (where 4- and
 * 8-connectivity differ), colour noise under tolerances, an antialiased
 * circle outline whose fringe is boundary within a tolerance, a full
 * 1920x1080 fill, random clips: the same region, the same count, each of
 * its pixels blended as a 1x1 aliased raster_fill_rect blends it, every
 * other pixel untouched. Seeds outside the box, on the boundary, on the
 * fill colour itself; through a target (stencil, clip mask, mask out) as
 * the same pixels drawn one by one through it; bad input, and -E2BIG under a small context limit,
 * leaving the surface as it was; the scratch bytes of the worst shapes for
 * runs (a comb, an 8-connected checkerboard) bounded by the runs, and the
 * open fill's far below its pixels. The fill that paints as it goes (one
 * colour at every region pixel) against the one that finds the region
 * first (forced through a target that changes nothing), pixel for pixel;
 * every limit from 4 KiB to 4 MiB filling right or refusing untouched.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "raster.h"

#define RNG_SEED 0x5eedf100d001ull
#include "../rng.h"

/* The fill's scratch, as raster.h states it: at most 64 bytes a run, plus 8 KiB. */
#define RUN_BYTES 64
#define BUF_FLOOR 8192

static struct raster_ctx *ctx;

struct img {
	struct raster_surface s;
	uint32_t *px;
};

static struct img img_new(int32_t w, int32_t h)
{
	int32_t stride = w + 5;
	uint32_t *px = calloc((size_t)stride * (size_t)h, sizeof(uint32_t));
	struct img m = {{px, w, h, stride, {0, 0, w, h}, NULL}, px};

	return m;
}

static void img_free(struct img *m)
{
	free(m->px);
}

static size_t img_words(const struct img *m)
{
	return (size_t)m->s.stride * (size_t)m->s.height;
}

static uint32_t premul(uint32_t argb)
{
	uint32_t a = argb >> 24, p = a << 24;

	for (int i = 0; i < 24; i += 8)
		p |= ((2 * (argb >> i & 255) * a + 255) / 510) << i;
	return p;
}

/* The reference's match: every channel within tol. */
static bool ref_near(uint32_t p, uint32_t k, uint32_t tol)
{
	for (int i = 0; i < 32; i += 8) {
		int d = (int)(p >> i & 255) - (int)(k >> i & 255);
		if (abs(d) > (int)tol)
			return false;
	}
	return true;
}

/*
 * The region by breadth-first search over pixels: mask[y * w + x] = 1 for
 * each of its pixels; returns the count and the region's maximal runs.
 */
static uint64_t ref_region(const struct raster_surface *s, const struct raster_flood *f,
			   uint8_t *mask, uint64_t *runs)
{
	int32_t w = s->width, h = s->height;
	struct raster_rect b = raster_rect_intersect(s->clip, raster_rect_of_size(w, h));
	const uint32_t *px = s->pixels;
	uint64_t count = 0;

	memset(mask, 0, (size_t)w * (size_t)h);
	*runs = 0;
	if (f->x < b.x0 || f->x >= b.x1 || f->y < b.y0 || f->y >= b.y1)
		return 0;

	uint32_t key = f->mode == RASTER_FLOOD_SEED ? px[(size_t)f->y * s->stride + f->x]
						    : premul(f->boundary);
	bool want = f->mode == RASTER_FLOOD_SEED;
	int32_t *q = malloc(2 * sizeof(int32_t) * (size_t)w * (size_t)h);
	size_t head = 0, tail = 0;

	if (ref_near(px[(size_t)f->y * s->stride + f->x], key, f->tolerance) != want) {
		free(q);
		return 0;
	}
	q[tail++] = f->x, q[tail++] = f->y;
	mask[(size_t)f->y * w + f->x] = 1;
	while (head < tail) {
		int32_t x = q[head++], y = q[head++];

		count++;
		for (int dy = -1; dy <= 1; dy++) {
			for (int dx = -1; dx <= 1; dx++) {
				int32_t nx = x + dx, ny = y + dy;

				if ((!dx && !dy) || (f->connectivity == 4 && dx && dy))
					continue;
				if (nx < b.x0 || nx >= b.x1 || ny < b.y0 || ny >= b.y1 ||
				    mask[(size_t)ny * w + nx])
					continue;
				if (ref_near(px[(size_t)ny * s->stride + nx], key, f->tolerance) !=
				    want)
					continue;
				mask[(size_t)ny * w + nx] = 1;
				q[tail++] = nx, q[tail++] = ny;
			}
		}
	}
	free(q);
	for (int32_t y = 0; y < h; y++)
		for (int32_t x = 0; x < w; x++)
			*runs +=
				mask[(size_t)y * w + x] && (x == 0 || !mask[(size_t)y * w + x - 1]);
	return count;
}

/*
 * Fill m with f and style and check it against the reference: the count,
 * every region pixel as a 1x1 aliased rectangle of style blends it on the
 * old surface, every other pixel as it was; scratch within the runs'
 * bound. Returns the count.
 */
static uint64_t fill_and_check(struct img *m, const struct raster_flood *f,
			       const struct raster_style *st, const char *what)
{
	size_t words = img_words(m);
	uint32_t *old = malloc(words * sizeof(uint32_t));
	uint32_t *want = malloc(words * sizeof(uint32_t));
	uint8_t *mask = malloc((size_t)m->s.width * (size_t)m->s.height);
	uint64_t runs, count = ref_region(&m->s, f, mask, &runs), got = 12345;
	struct raster_style px_style = *st;
	struct raster_surface ws = m->s;

	memcpy(old, m->px, words * sizeof(uint32_t));
	memcpy(want, m->px, words * sizeof(uint32_t));
	ws.pixels = want;
	ws.clip = raster_rect_of_size(m->s.width, m->s.height);
	px_style.aa = RASTER_AA_NONE;
	for (int32_t y = 0; y < m->s.height; y++)
		for (int32_t x = 0; x < m->s.width; x++)
			if (mask[(size_t)y * m->s.width + x])
				raster_fill_rect(ctx, &ws, x, y, 1, 1, &px_style);
	raster_ctx_trim(ctx, 0);
	CHECK(raster_flood_fill(ctx, &m->s, f, st, &got) == 0, "%s: fill", what);
	CHECK(got == count, "%s: filled %llu, reference %llu", what, (unsigned long long)got,
	      (unsigned long long)count);

	size_t bad = 0, first = 0;

	for (size_t i = 0; i < words; i++)
		if (m->px[i] != want[i] && !bad++)
			first = i;
	CHECK(!bad, "%s: %zu pixels differ, first at (%zu, %zu): %08x, not %08x (was %08x)", what,
	      bad, first % (size_t)m->s.stride, first / (size_t)m->s.stride, m->px[first],
	      want[first], old[first]);
	CHECK(raster_ctx_bytes(ctx) <= RUN_BYTES * runs + BUF_FLOOR,
	      "%s: %zu scratch bytes for %llu runs", what, raster_ctx_bytes(ctx),
	      (unsigned long long)runs);
	free(old);
	free(want);
	free(mask);
	return count;
}

static struct raster_flood seed_at(int32_t x, int32_t y, uint32_t conn)
{
	return (struct raster_flood){x, y, RASTER_FLOOD_SEED, conn, 0, 0};
}

static struct raster_style style_of(uint32_t color, enum raster_blend op)
{
	struct raster_style st = raster_style_default();

	st.color = color;
	st.blend = op;
	return st;
}

/* A random opaque colour, never one of the scenes' few. */
static uint32_t rnd_paint(void)
{
	return 0xff000000u | (uint32_t)rnd_int(0x000100, 0xfffffe);
}

static void test_mazes(void)
{
	for (int t = 0; t < 30; t++) {
		struct img m = img_new(rnd_int(1, 70), rnd_int(1, 50));
		double density = rnd_in(0.2, 0.6);

		for (int32_t y = 0; y < m.s.height; y++)
			for (int32_t x = 0; x < m.s.width; x++)
				m.px[(size_t)y * m.s.stride + x] =
					rnd() < density ? 0xff000000u : 0xffffffffu;

		struct raster_flood f = seed_at(rnd_int(0, m.s.width - 1),
						rnd_int(0, m.s.height - 1), t % 2 ? 8 : 4);
		struct raster_style st = style_of(t % 3 ? rnd_paint() : 0x80ff4020u,
						  (enum raster_blend)(t % RASTER_BLEND_COUNT));

		fill_and_check(&m, &f, &st, "maze");
		img_free(&m);
	}
}

/* A square spiral wall of width 1: one long corridor, runs turning at every ring. */
static void test_spiral(void)
{
	struct img m = img_new(81, 81);
	int32_t lo = 0, hi = 80;

	for (size_t i = 0; i < img_words(&m); i++)
		m.px[i] = 0xffffffffu;
	while (lo + 2 <= hi) {
		for (int32_t i = lo; i <= hi; i++) {
			m.px[(size_t)lo * m.s.stride + i] = 0xff0000ffu;
			m.px[(size_t)hi * m.s.stride + i] = 0xff0000ffu;
			m.px[(size_t)i * m.s.stride + hi] = 0xff0000ffu;
			if (i > lo + 2)
				m.px[(size_t)i * m.s.stride + lo] = 0xff0000ffu;
		}
		m.px[(size_t)(lo + 2) * m.s.stride + lo + 1] = 0xff0000ffu;
		lo += 2, hi -= 2;
	}
	for (uint32_t conn = 4; conn <= 8; conn += 4) {
		struct img c = img_new(81, 81);
		struct raster_flood f = seed_at(1, 1, conn);
		struct raster_style st = style_of(0xff00ff00u, RASTER_BLEND_SRC_OVER);

		memcpy(c.px, m.px, img_words(&m) * sizeof(uint32_t));
		CHECK(fill_and_check(&c, &f, &st, "spiral") > 1000, "the corridor is long");
		img_free(&c);
	}
	img_free(&m);
}

/* Checkerboards: 4-connected a cell is alone, 8-connected every cell of its colour joins. */
static void test_checkerboard(void)
{
	for (int cell = 1; cell <= 3; cell++) {
		for (uint32_t conn = 4; conn <= 8; conn += 4) {
			struct img m = img_new(45, 33);
			uint64_t same = 0;

			for (int32_t y = 0; y < m.s.height; y++)
				for (int32_t x = 0; x < m.s.width; x++) {
					bool dark = (x / cell + y / cell) % 2;
					m.px[(size_t)y * m.s.stride + x] =
						dark ? 0xff000000u : 0xffffffffu;
					same += !dark;
				}

			struct raster_flood f = seed_at(0, 0, conn);
			struct raster_style st = style_of(0xff336699u, RASTER_BLEND_SRC_OVER);
			uint64_t n = fill_and_check(&m, &f, &st, "checkerboard");

			if (conn == 4)
				CHECK(n == (uint64_t)(cell * cell), "4-connected: %llu",
				      (unsigned long long)n);
			else
				CHECK(n == same, "8-connected: %llu of %llu", (unsigned long long)n,
				      (unsigned long long)same);
			img_free(&m);
		}
	}
}

/* Colour noise around a few bases under tolerances 0 .. 255, seed and boundary modes. */
static void test_noise_tolerance(void)
{
	static const uint32_t tols[] = {0, 1, 4, 12, 30, 60, 255};

	for (int t = 0; t < 28; t++) {
		struct img m = img_new(53, 41);
		uint32_t base[3] = {premul(0xff808080u), premul(0xc0406080u), premul(0xff20e040u)};

		for (size_t i = 0; i < img_words(&m); i++) {
			uint32_t b = base[rnd_int(0, 2)], p = 0;

			for (int c = 0; c < 32; c += 8) {
				int v = (int)(b >> c & 255) + rnd_int(-20, 20);
				p |= (uint32_t)(v < 0 ? 0 : v > 255 ? 255 : v) << c;
			}
			m.px[i] = p;
		}

		struct raster_flood f = seed_at(rnd_int(0, 52), rnd_int(0, 40), t % 2 ? 8 : 4);

		f.tolerance = tols[t % 7];
		if (t % 4 == 3) {
			f.mode = RASTER_FLOOD_BOUNDARY;
			f.boundary = 0xff20e040u;
		}

		struct raster_style st = style_of(0xe0102030u, (enum raster_blend)(t % 6));

		fill_and_check(&m, &f, &st, "noise");
		img_free(&m);
	}
}

/*
 * An antialiased circle outline on white: its fringe blends the stroke
 * into the background, so whether a fringe pixel is boundary depends on
 * the tolerance; the region inside grows as the tolerance falls.
 */
static void test_aa_outline(void)
{
	uint64_t last = 0;

	for (int k = 0; k < 4; k++) {
		static const uint32_t tols[] = {250, 160, 80, 10};
		struct img m = img_new(90, 80);
		struct raster_point pts[96];
		struct raster_style pen = style_of(0xff000000u, RASTER_BLEND_SRC_OVER);

		for (int i = 0; i < 96; i++)
			pts[i] = (struct raster_point){45.3 + 30 * cos(i * M_PI / 48),
						       40.6 + 30 * sin(i * M_PI / 48)};
		pen.line_width = 2.5;
		CHECK(raster_clear(&m.s, NULL, 0xffffffffu) == 0, "clear");
		CHECK(raster_stroke_polyline(ctx, &m.s, pts, 96, true, &pen) == 0, "stroke");

		struct raster_flood f = {45, 40, RASTER_FLOOD_BOUNDARY, 4, 0xff000000u, tols[k]};
		struct raster_style st = style_of(0xffff0000u, RASTER_BLEND_SRC_OVER);
		uint64_t n = fill_and_check(&m, &f, &st, "aa outline");

		CHECK(n > last, "tolerance %u: %llu pixels, not more than %llu", tols[k],
		      (unsigned long long)n, (unsigned long long)last);
		CHECK(n < (uint64_t)(M_PI * 31 * 31), "tolerance %u: leaked out (%llu)", tols[k],
		      (unsigned long long)n);
		last = n;

		f.mode = RASTER_FLOOD_SEED;
		f.x = 2, f.y = 2; /* outside: white within tolerance, stopped by the ring */
		fill_and_check(&m, &f, &st, "aa outline, seed outside");
		img_free(&m);
	}
}

static void test_full_hd(void)
{
	struct img m = img_new(1920, 1080);
	struct raster_flood f = seed_at(960, 540, 4);
	struct raster_style st = style_of(0xff123456u, RASTER_BLEND_SRC_OVER);
	uint64_t n = 0;

	CHECK(raster_clear(&m.s, NULL, 0xff808080u) == 0, "clear");
	CHECK(fill_and_check(&m, &f, &st, "1920x1080") == 1920 * 1080, "count");
	raster_ctx_trim(ctx, 0);
	f.connectivity = 8;
	CHECK(raster_flood_fill(ctx, &m.s, &f, &st, &n) == 0 && n == 1920 * 1080, "again: %llu",
	      (unsigned long long)n);
	CHECK(raster_ctx_bytes(ctx) <= RUN_BYTES * 1080 + BUF_FLOOR,
	      "an open fill's scratch is its 1080 runs': %zu bytes", raster_ctx_bytes(ctx));
	img_free(&m);
}

/* Seeds outside the box, on the boundary, on the fill colour: documented results. */
static void test_seeds(void)
{
	struct img m = img_new(30, 20);
	struct raster_style st = style_of(0xffffffffu, RASTER_BLEND_SRC_OVER);
	uint64_t n = 99;

	for (size_t i = 0; i < img_words(&m); i++)
		m.px[i] = rnd() < 0.3 ? 0xff000000u : 0xffffffffu;

	uint32_t *old = malloc(img_words(&m) * sizeof(uint32_t));

	memcpy(old, m.px, img_words(&m) * sizeof(uint32_t));

	const int32_t outside[][2] = {{-1, 0}, {0, -1}, {30, 5}, {5, 20}, {INT32_MIN, INT32_MAX}};

	for (size_t i = 0; i < sizeof(outside) / sizeof(outside[0]); i++) {
		struct raster_flood f = seed_at(outside[i][0], outside[i][1], 4);

		n = 99;
		CHECK(raster_flood_fill(ctx, &m.s, &f, &st, &n) == 0 && n == 0, "outside %zu", i);
	}
	/* inside the surface, outside its clip */
	m.s.clip = (struct raster_rect){10, 5, 20, 15};
	struct raster_flood f = seed_at(3, 3, 8);
	CHECK(raster_flood_fill(ctx, &m.s, &f, &st, &n) == 0 && n == 0, "outside the clip");
	m.s.clip = (struct raster_rect){20, 5, 10, 15};
	f = seed_at(15, 10, 8);
	CHECK(raster_flood_fill(ctx, &m.s, &f, &st, &n) == 0 && n == 0, "empty clip");
	m.s.clip = raster_rect_of_size(30, 20);

	/* boundary mode, seed on the boundary colour (within tolerance) */
	m.px[7 * m.s.stride + 7] = 0xff050505u;
	f = (struct raster_flood){7, 7, RASTER_FLOOD_BOUNDARY, 4, 0xff000000u, 5};
	n = 99;
	CHECK(raster_flood_fill(ctx, &m.s, &f, &st, &n) == 0 && n == 0, "seed on the boundary");
	m.px[7 * m.s.stride + 7] = old[7 * m.s.stride + 7];
	CHECK(!memcmp(old, m.px, img_words(&m) * sizeof(uint32_t)), "something was drawn");

	/* the fill colour is the seed's: the region is found once and painted as it was */
	for (int32_t y = 0; y < 20; y++)
		for (int32_t x = 0; x < 30; x++)
			if (m.px[y * m.s.stride + x] == 0xffffffffu) {
				f = seed_at(x, y, 8);
				y = 20;
				break;
			}
	uint64_t want = fill_and_check(&m, &f, &st, "fill colour = seed colour");
	CHECK(want > 0, "a white seed");
	CHECK(!memcmp(old, m.px, img_words(&m) * sizeof(uint32_t)), "white on white changed");
	free(old);
	img_free(&m);
}

/* Random clips over mazes: the region stops at the clip, nothing outside is touched. */
static void test_clip(void)
{
	for (int t = 0; t < 30; t++) {
		struct img m = img_new(60, 45);

		for (size_t i = 0; i < img_words(&m); i++)
			m.px[i] = rnd() < 0.25 ? 0xff000000u : 0xffffffffu;
		m.s.clip = (struct raster_rect){rnd_int(-5, 30), rnd_int(-5, 22), rnd_int(30, 65),
						rnd_int(22, 50)};

		struct raster_flood f = seed_at(rnd_int(0, 59), rnd_int(0, 44), t % 2 ? 4 : 8);
		struct raster_style st = style_of(rnd_paint(), RASTER_BLEND_SRC);

		fill_and_check(&m, &f, &st, "clip");
		img_free(&m);
	}
}

/*
 * Through a target (a stencil test, a clip mask, a mask written with
 * UNION): the region goes through the target like any draw, so the
 * pixels, the stencil and the mask equal those of the region's pixels
 * drawn one by one as 1x1 aliased rectangles through a copy of the same
 * target (each pixel is one fragment either way). A bad target is
 * -EINVAL with nothing written.
 */
static void test_target(void)
{
	enum { TW = 47, TH = 35 };
	static uint8_t sv[2][TW * TH], cm[TW * TH], mo[2][TW * TH];

	for (int t = 0; t < 12; t++) {
		struct img m = img_new(TW, TH), ref = img_new(TW, TH);

		for (size_t i = 0; i < img_words(&m); i++)
			m.px[i] = rnd() < 0.3 ? 0xff000000u : 0xff808080u;
		memcpy(ref.px, m.px, img_words(&m) * sizeof(uint32_t));
		for (int i = 0; i < TW * TH; i++) {
			sv[0][i] = sv[1][i] = (uint8_t)rnd_int(0, 2);
			cm[i] = (uint8_t)(rnd() < 0.5 ? 255 : rnd_int(0, 255));
			mo[0][i] = mo[1][i] = (uint8_t)rnd_int(0, 255);
		}

		struct raster_stencil_test test = {
			RASTER_STENCIL_LESS, 0,	  0xff, RASTER_STENCIL_INVERT,
			RASTER_STENCIL_INCR, 0xff};
		struct raster_mask clip = {cm, TW, TH, TW};
		struct raster_stencil st[2] = {{sv[0], TW, TH, TW}, {sv[1], TW, TH, TW}};
		struct raster_mask out[2] = {{mo[0], TW, TH, TW}, {mo[1], TW, TH, TW}};
		struct raster_target tg[2];

		for (int k = 0; k < 2; k++)
			tg[k] = (struct raster_target){
				&st[k],	   &test, t % 2 ? &clip : NULL, &out[k], RASTER_MASK_UNION,
				t % 3 == 2};
		m.s.target = &tg[0];
		ref.s.target = &tg[1];

		struct raster_flood f =
			seed_at(rnd_int(0, TW - 1), rnd_int(0, TH - 1), t % 2 ? 8 : 4);
		struct raster_style sty = style_of(0xc0ff2040u, (enum raster_blend)(t % 6)),
				    one = sty;
		uint8_t *mask = malloc(TW * TH);
		uint64_t runs, n = 0, count = ref_region(&m.s, &f, mask, &runs);

		one.aa = RASTER_AA_NONE;
		for (int i = 0; i < TW * TH; i++)
			if (mask[i])
				CHECK(raster_fill_rect(ctx, &ref.s, i % TW, i / TW, 1, 1, &one) ==
					      0,
				      "pixel");
		CHECK(raster_flood_fill(ctx, &m.s, &f, &sty, &n) == 0 && n == count, "fill: %llu",
		      (unsigned long long)n);
		CHECK(!memcmp(m.px, ref.px, img_words(&m) * sizeof(uint32_t)), "pixels differ");
		CHECK(!memcmp(sv[0], sv[1], sizeof(sv[0])), "stencils differ");
		CHECK(!memcmp(mo[0], mo[1], sizeof(mo[0])), "masks differ");

		/* a stencil of the wrong size: nothing written anywhere */
		st[0].width = TW - 1;
		memcpy(ref.px, m.px, img_words(&m) * sizeof(uint32_t));
		CHECK(raster_flood_fill(ctx, &m.s, &f, &sty, &n) == -EINVAL, "bad target");
		CHECK(!memcmp(m.px, ref.px, img_words(&m) * sizeof(uint32_t)), "drawn");
		CHECK(!memcmp(mo[0], mo[1], sizeof(mo[0])), "mask written");
		free(mask);
		img_free(&m);
		img_free(&ref);
	}
}

/* Every bad input: -EINVAL and nothing drawn. */
static void test_bad_input(void)
{
	struct img m = img_new(16, 16);
	struct raster_style st = style_of(0xffff0000u, RASTER_BLEND_SRC_OVER), bad = st;
	struct raster_flood f = seed_at(3, 3, 4);
	struct raster_surface s = m.s;

	CHECK(raster_flood_fill(NULL, &m.s, &f, &st, NULL) == -EINVAL, "no ctx");
	CHECK(raster_flood_fill(ctx, NULL, &f, &st, NULL) == -EINVAL, "no surface");
	CHECK(raster_flood_fill(ctx, &m.s, NULL, &st, NULL) == -EINVAL, "no flood");
	CHECK(raster_flood_fill(ctx, &m.s, &f, NULL, NULL) == -EINVAL, "no style");
	s.stride = 3;
	CHECK(raster_flood_fill(ctx, &s, &f, &st, NULL) == -EINVAL, "bad surface");
	bad.blend = RASTER_BLEND_COUNT;
	CHECK(raster_flood_fill(ctx, &m.s, &f, &bad, NULL) == -EINVAL, "bad blend");
	f.connectivity = 6;
	CHECK(raster_flood_fill(ctx, &m.s, &f, &st, NULL) == -EINVAL, "connectivity 6");
	f.connectivity = 0;
	CHECK(raster_flood_fill(ctx, &m.s, &f, &st, NULL) == -EINVAL, "connectivity 0");
	f = seed_at(3, 3, 4), f.tolerance = 256;
	CHECK(raster_flood_fill(ctx, &m.s, &f, &st, NULL) == -EINVAL, "tolerance 256");
	f = seed_at(3, 3, 4), f.mode = RASTER_FLOOD_MODE_COUNT;
	CHECK(raster_flood_fill(ctx, &m.s, &f, &st, NULL) == -EINVAL, "mode");
	f.mode = (enum raster_flood_mode) - 1;
	CHECK(raster_flood_fill(ctx, &m.s, &f, &st, NULL) == -EINVAL, "mode -1");
	for (size_t i = 0; i < img_words(&m); i++)
		CHECK(m.px[i] == 0, "pixel %zu drawn", i);
	img_free(&m);
}

/* A comb: teeth one pixel wide under a bar, every row of teeth as many runs as teeth. */
static void comb(struct img *m)
{
	for (int32_t y = 0; y < m->s.height; y++)
		for (int32_t x = 0; x < m->s.width; x++)
			m->px[(size_t)y * m->s.stride + x] =
				y == 0 || x % 2 == 0 ? 0xffffffffu : 0xff000000u;
}

/*
 * Bars every fourth row joined by teeth one pixel wide: every tooth sits
 * on a bar wider than itself on both sides, the case a fill that walks a
 * run to find it again would walk once per tooth.
 */
static void bars(struct img *m)
{
	for (int32_t y = 0; y < m->s.height; y++)
		for (int32_t x = 0; x < m->s.width; x++)
			m->px[(size_t)y * m->s.stride + x] =
				y % 4 == 0 || x % 2 == 0 ? 0xffffffffu : 0xff000000u;
}

/* An 8-connected checkerboard: every region pixel a run of its own. */
static void checker(struct img *m)
{
	for (int32_t y = 0; y < m->s.height; y++)
		for (int32_t x = 0; x < m->s.width; x++)
			m->px[(size_t)y * m->s.stride + x] =
				(x + y) % 2 ? 0xff000000u : 0xffffffffu;
}

/*
 * The shapes with the most runs for their pixels: scratch stays within
 * the runs' bound (fill_and_check), and a limit below what they need
 * gives -E2BIG with the surface untouched; the same limit fills an open
 * surface of the same size, whose runs are few.
 */
static void test_memory_bound(void)
{
	void (*const make[])(struct img *) = {comb, checker, bars};
	const char *const names[] = {"comb", "checkerboard", "bars"};

	for (size_t k = 0; k < 3; k++) {
		struct img m = img_new(400, 300);
		struct raster_flood f = seed_at(0, 0, 8);
		struct raster_style st = style_of(0xff00ff00u, RASTER_BLEND_SRC_OVER);
		uint64_t n;

		make[k](&m);

		uint32_t *old = malloc(img_words(&m) * sizeof(uint32_t));

		memcpy(old, m.px, img_words(&m) * sizeof(uint32_t));
		raster_ctx_trim(ctx, 0);
		raster_ctx_set_limit(ctx, 64 * 1024);
		CHECK(raster_flood_fill(ctx, &m.s, &f, &st, &n) == -E2BIG, "limit: -E2BIG");
		CHECK(!memcmp(old, m.px, img_words(&m) * sizeof(uint32_t)), "drawn under -E2BIG");
		CHECK(raster_ctx_bytes(ctx) <= 64 * 1024, "past the limit: %zu",
		      raster_ctx_bytes(ctx));
		raster_ctx_set_limit(ctx, SIZE_MAX);
		CHECK(fill_and_check(&m, &f, &st, names[k]) > 400 * 300 / 3,
		      "the region");

		raster_ctx_trim(ctx, 0);
		raster_ctx_set_limit(ctx, 64 * 1024);
		CHECK(raster_clear(&m.s, NULL, 0xffffffffu) == 0, "clear");
		CHECK(raster_flood_fill(ctx, &m.s, &f, &st, &n) == 0 && n == 400 * 300,
		      "an open fill under the same limit");
		raster_ctx_set_limit(ctx, SIZE_MAX);
		raster_ctx_trim(ctx, 0);
		CHECK(raster_ctx_bytes(ctx) == 0, "trim keeps %zu bytes", raster_ctx_bytes(ctx));
		free(old);
		img_free(&m);
	}
}

/*
 * The styles whose fill is one colour at every region pixel, whatever was
 * there (SRC of any colour, SRC_OVER and DST_OUT of opaque ones): the fill
 * paints as it goes. Each of the others has the region found first.
 */
static const struct {
	uint32_t color;
	enum raster_blend op;
} solid_styles[] = {
	{0xff2060a0u, RASTER_BLEND_SRC_OVER}, {0x00000000u, RASTER_BLEND_SRC},
	{0x80ff4020u, RASTER_BLEND_SRC},      {0xff00ff00u, RASTER_BLEND_SRC},
	{0xff102030u, RASTER_BLEND_DST_OUT},
};
#define NSOLID (sizeof(solid_styles) / sizeof(solid_styles[0]))

/* A maze of 1-px walls at density d. */
static void maze(struct img *m, double d)
{
	for (int32_t y = 0; y < m->s.height; y++)
		for (int32_t x = 0; x < m->s.width; x++)
			m->px[(size_t)y * m->s.stride + x] = rnd() < d ? 0xff000000u : 0xffffffffu;
}

/* Colour noise within 20 of a grey: a tolerance decides what joins. */
static void noise(struct img *m, double d)
{
	for (size_t i = 0; i < img_words(m); i++) {
		int v = 128 + rnd_int(-20, 20);

		m->px[i] = rnd() < d ? 0xff000000u : 0xff000000u | (uint32_t)v * 0x010101u;
	}
}

/*
 * The same fill painted as it goes and found first (the second through a
 * target that changes nothing, which takes the fill that finds the region
 * before it paints): the same count, the same pixels. Scenes of every
 * kind, every connectivity, tolerances, random clips; each also against
 * the reference.
 */
static void test_paths_agree(void)
{
	void (*const make[])(struct img *) = {comb, checker, bars};

	for (int t = 0; t < 60; t++) {
		struct img m = img_new(rnd_int(1, 90), rnd_int(1, 70)), slow;
		struct raster_target none = {NULL, NULL, NULL, NULL, RASTER_MASK_REPLACE, false};
		struct raster_flood f = seed_at(rnd_int(0, m.s.width - 1),
						rnd_int(0, m.s.height - 1), t % 2 ? 8 : 4);
		struct raster_style st =
			style_of(solid_styles[t % NSOLID].color, solid_styles[t % NSOLID].op);
		uint64_t n_fast = 0, n_slow = 1;

		if (t % 4 == 0)
			maze(&m, rnd_in(0.2, 0.6));
		else if (t % 4 == 1)
			noise(&m, 0.2), f.tolerance = (uint32_t)rnd_int(0, 40);
		else
			make[t % 3](&m);
		if (t % 5 == 4)
			m.s.clip = (struct raster_rect){rnd_int(-3, m.s.width / 2),
							rnd_int(-3, m.s.height / 2),
							rnd_int(m.s.width / 2, m.s.width + 3),
							rnd_int(m.s.height / 2, m.s.height + 3)};
		slow = m;
		slow.px = malloc(img_words(&m) * sizeof(uint32_t));
		slow.s.pixels = slow.px;
		memcpy(slow.px, m.px, img_words(&m) * sizeof(uint32_t));
		slow.s.target = &none;
		CHECK(raster_flood_fill(ctx, &slow.s, &f, &st, &n_slow) == 0, "found first");
		n_fast = fill_and_check(&m, &f, &st, "painted as it goes");
		CHECK(n_fast == n_slow, "counts %llu, %llu", (unsigned long long)n_fast,
		      (unsigned long long)n_slow);
		CHECK(!memcmp(m.px, slow.px, img_words(&m) * sizeof(uint32_t)),
		      "the two fills differ (scene %d)", t);
		img_free(&m);
		img_free(&slow);
	}
}

/* A spiral corridor and a 1920x1080 maze, both ways, every solid style. */
static void test_paths_agree_large(void)
{
	struct img m = img_new(1920, 1080), slow = img_new(1920, 1080);
	struct raster_target none = {NULL, NULL, NULL, NULL, RASTER_MASK_REPLACE, false};

	slow.s.target = &none;
	for (size_t k = 0; k < NSOLID; k++) {
		struct raster_flood f = seed_at(961, 541, k % 2 ? 8 : 4);
		struct raster_style st = style_of(solid_styles[k].color, solid_styles[k].op);
		uint64_t n_fast = 0, n_slow = 1;

		maze(&m, 0.3); /* well above percolation: the seed's open block joins most of it */
		for (int32_t y = 539; y < 544; y++)
			for (int32_t x = 959; x < 964; x++)
				m.px[(size_t)y * m.s.stride + x] = 0xffffffffu;
		memcpy(slow.px, m.px, img_words(&m) * sizeof(uint32_t));
		CHECK(raster_flood_fill(ctx, &slow.s, &f, &st, &n_slow) == 0, "found first");
		CHECK(raster_flood_fill(ctx, &m.s, &f, &st, &n_fast) == 0, "painted");
		CHECK(n_fast == n_slow && n_fast > 1000000, "counts %llu, %llu",
		      (unsigned long long)n_fast, (unsigned long long)n_slow);
		CHECK(!memcmp(m.px, slow.px, img_words(&m) * sizeof(uint32_t)),
		      "1920x1080 maze: the two fills differ");
	}
	img_free(&m);
	img_free(&slow);
}

/*
 * Every limit from 4 KiB to 4 MiB, on the shapes with the most runs and
 * a maze: a fill returns 0 with the reference's pixels, or -E2BIG with
 * the surface untouched, and the scratch never passes the limit; the
 * largest limits fill.
 */
static void test_limits(void)
{
	void (*const make[])(struct img *) = {comb, checker, bars};

	for (int k = 0; k < 4; k++) {
		struct img m = img_new(200, 150);
		struct raster_flood f = seed_at(0, 0, k == 1 ? 8 : 4);
		struct raster_style st = style_of(0xff00ff00u, RASTER_BLEND_SRC_OVER);
		uint32_t *old = malloc(img_words(&m) * sizeof(uint32_t));
		int filled = 0, refused = 0;

		if (k < 3)
			make[k](&m);
		else
			maze(&m, 0.3), m.px[0] = 0xffffffffu;
		memcpy(old, m.px, img_words(&m) * sizeof(uint32_t));
		for (size_t limit = 4096; limit <= 4u << 20; limit += limit / 4) {
			uint64_t n = 0;
			int err;

			raster_ctx_trim(ctx, 0);
			raster_ctx_set_limit(ctx, limit);
			err = raster_flood_fill(ctx, &m.s, &f, &st, &n);
			CHECK(raster_ctx_bytes(ctx) <= limit, "limit %zu: %zu bytes", limit,
			      raster_ctx_bytes(ctx));
			raster_ctx_set_limit(ctx, SIZE_MAX);
			if (err == -E2BIG) {
				refused++;
				CHECK(!memcmp(old, m.px, img_words(&m) * sizeof(uint32_t)),
				      "limit %zu: drawn under -E2BIG", limit);
				continue;
			}
			CHECK(err == 0, "limit %zu: %d", limit, err);
			filled++;
			memcpy(m.px, old, img_words(&m) * sizeof(uint32_t));
			raster_ctx_set_limit(ctx, limit);
			fill_and_check(&m, &f, &st, "under a limit");
			raster_ctx_set_limit(ctx, SIZE_MAX);
			memcpy(m.px, old, img_words(&m) * sizeof(uint32_t));
		}
		CHECK(refused > 0 && filled > 0, "shape %d: %d refused, %d filled", k, refused,
		      filled);
		free(old);
		img_free(&m);
	}
}

int main(void)
{
	ctx = raster_ctx_create();
	if (!ctx)
		return 1;
	RUN(test_mazes);
	RUN(test_spiral);
	RUN(test_checkerboard);
	RUN(test_noise_tolerance);
	RUN(test_aa_outline);
	RUN(test_full_hd);
	RUN(test_seeds);
	RUN(test_clip);
	RUN(test_target);
	RUN(test_bad_input);
	RUN(test_memory_bound);
	RUN(test_paths_agree);
	RUN(test_paths_agree_large);
	RUN(test_limits);
	raster_ctx_destroy(ctx);
	return check_done();
}
