/* SPDX-License-Identifier: MIT */
/*
 * The glyph cache: its bytes never pass its bound whatever sizes,
 * matrices and quarter positions an attacker draws (and the heap grows by
 * no more than it counts); the least recently used mask goes first; hits
 * and misses are the distinct keys a layout's glyphs make; masks over
 * TEXT_CACHE_MAX_GLYPH_PIXELS or over the bound are drawn but not held; a
 * font's masks go with it; text_draw_cost sees the cache and, through a
 * target, charges what text_draw does; a line drawn at once is the line
 * drawn glyph by glyph.
 */
#include <malloc.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#define RNG_SEED 0x2545f4914f6cdd1dull
#include "../rng.h"
#include "text_fixture.h"

#define W 512
#define H 512

static struct raster_ctx *ctx;
static uint32_t pixels[W * H];
static struct raster_surface surf = {pixels, W, H, W, {0, 0, W, H}, NULL};

/* Draw text by p onto the surface; the layout's glyph count, or -1. */
static int draw(struct text_engine *e, const struct text_params *p, const char *text)
{
	struct raster_style style = raster_style_default();
	struct text_layout *l;
	const char *why;
	uint32_t next = 0;
	int n, err = text_layout_make(e, p, text, strlen(text), &l, &why);

	if (err)
		return -1;
	err = text_draw(e, ctx, &surf, l, &style, &next, UINT64_MAX);
	n = err || next != text_layout_glyphs(l) ? -1 : (int)next;
	text_layout_destroy(l);
	return n;
}

/*
 * The heap's bytes in use, in chunks and in mmapped blocks (where glibc puts
 * a large scratch once its threshold allows), but the context's scratch
 * (which filling large glyphs grows); 0 under a sanitizer's allocator, which
 * mallinfo2 does not see.
 */
static size_t heap_bytes(void)
{
	struct mallinfo2 m = mallinfo2();
	size_t used = m.uordblks + m.hblkhd, scratch = raster_ctx_bytes(ctx);

	return used > scratch ? used - scratch : 0;
}

static void test_bound_under_attack(void)
{
	const size_t bound = 256u << 10;
	struct text_engine *e = text_engine_create(bound);
	struct text_font *f = e ? fixture_font(e, "DejaVu Sans", NULL) : NULL;
	const char *words[] = {"Sphinx of black quartz", "judge my vow", "0123456789", "@&%$#!?",
			       "WAVE wave", "\u00e9t\u00e9 \u00e0 Z\u00fcrich"};
	size_t worst = 0, heap0, heap_first = 0, heap_worst = 0;
	struct text_params p;

	CHECK(e && f, "engine and font");
	if (!f)
		goto out;
	p = text_params_default(f);
	/* outlines are loaded once per glyph: load them first, so that the heap's growth is the cache's */
	for (int i = 0; i < 6; i++)
		draw(e, &p, words[i]);
	text_cache_clear(e);
	heap0 = heap_bytes();
	for (int i = 0; i < 3000; i++) {
		double a = rnd_in(-3.2, 3.2), sc = rnd_in(0.5, 1.5);

		p.size = rnd_in(4, 60);
		p.x = rnd_in(-50, W);
		p.y = rnd_in(0, H + 50);
		p.m[0] = sc * cos(a);
		p.m[1] = -sin(a);
		p.m[2] = sc * sin(a);
		p.m[3] = cos(a);
		CHECK(draw(e, &p, words[i % 6]) > 0, "drawn");
		size_t grown = heap_bytes() > heap0 ? heap_bytes() - heap0 : 0;

		worst = text_cache_bytes(e) > worst ? text_cache_bytes(e) : worst;
		if (i < 1500)
			heap_first = grown > heap_first ? grown : heap_first;
		heap_worst = grown > heap_worst ? grown : heap_worst;
	}
	CHECK(worst <= bound, "cache held %zu bytes, bound %zu", worst, bound);
	CHECK(worst > bound * 9 / 10, "the cache was filled: %zu of %zu", worst, bound);
	/*
	 * Beside the cache's bytes, the masks' chunk headers and the font
	 * libraries' own state (not broken down): +406 KB for a cache of
	 * 256 KB, measured, reached within the first 1,200 layouts.
	 */
	CHECK(heap_worst <= bound + bound / 2 + (64u << 10),
	      "the heap grew by %zu for a cache of %zu", heap_worst, bound);
	CHECK(heap_worst <= heap_first + (32u << 10),
	      "the heap grew on: %zu in the first 1,500 layouts, %zu in all", heap_first, heap_worst);
	CHECK(text_cache_misses(e) > 10000, "%llu masks made", (unsigned long long)text_cache_misses(e));
	printf("# 3000 attacker layouts: cache at most %zu of %zu bytes, heap +%zu, %u masks held, "
	       "%llu hits, %llu misses\n",
	       worst, bound, heap_worst, text_cache_glyphs(e), (unsigned long long)text_cache_hits(e),
	       (unsigned long long)text_cache_misses(e));
	text_font_destroy(f);
	CHECK(text_cache_glyphs(e) == 0, "a font's masks go with it: %u left", text_cache_glyphs(e));
out:
	text_engine_destroy(e);
}

/* Four keys of one mask size: sizes a millionth apart. */
static int draw_key(struct text_engine *e, struct text_font *f, int k)
{
	struct text_params p = text_params_default(f);

	p.size = 40 + k * 1e-6;
	p.x = 100;
	p.y = 100;
	return draw(e, &p, "o");
}

static void test_lru_order(void)
{
	struct text_engine *big = text_engine_create(1u << 20), *e = NULL;
	struct text_font *f = big ? fixture_font(big, "DejaVu Sans", NULL) : NULL, *g = NULL;
	size_t three, four;
	uint64_t hits, misses;

	CHECK(f, "font");
	if (!f)
		goto out;
	for (int k = 0; k < 3; k++)
		draw_key(big, f, k);
	three = text_cache_bytes(big);
	draw_key(big, f, 3);
	four = text_cache_bytes(big);
	CHECK(text_cache_glyphs(big) == 4 && four > three, "four masks, %zu then %zu bytes", three, four);
	/* room for three masks and not four */
	e = text_engine_create(four - 1);
	g = e ? fixture_font(e, "DejaVu Sans", NULL) : NULL;
	CHECK(g, "font");
	if (!g)
		goto out;
	for (int k = 0; k < 3; k++)
		draw_key(e, g, k);
	CHECK(text_cache_glyphs(e) == 3 && text_cache_misses(e) == 3, "three held");
	draw_key(e, g, 0);	/* 0 is now the most recent: 1 the least */
	CHECK(text_cache_hits(e) == 1, "a hit");
	draw_key(e, g, 3);	/* lets 1 go */
	CHECK(text_cache_glyphs(e) == 3, "%u held", text_cache_glyphs(e));
	hits = text_cache_hits(e);
	misses = text_cache_misses(e);
	draw_key(e, g, 0);
	draw_key(e, g, 2);
	draw_key(e, g, 3);
	CHECK(text_cache_hits(e) == hits + 3 && text_cache_misses(e) == misses,
	      "0, 2 and 3 held: %llu hits", (unsigned long long)(text_cache_hits(e) - hits));
	draw_key(e, g, 1);
	CHECK(text_cache_misses(e) == misses + 1, "1 was let go");
	CHECK(text_cache_bytes(e) < four, "%zu bytes", text_cache_bytes(e));
out:
	text_font_destroy(f);
	text_font_destroy(g);
	text_engine_destroy(big);
	text_engine_destroy(e);
}

/* A layout's misses are its distinct (glyph, quarter position) keys; drawn again, all hits. */
static void test_hits_and_misses(void)
{
	struct text_engine *e = text_engine_create(TEXT_CACHE_DEFAULT);
	struct text_font *f = e ? fixture_font(e, "DejaVu Sans", NULL) : NULL;
	struct text_params p;
	struct text_layout *l = NULL;
	const char *text = "minimum illumination: millimetre", *why;
	uint32_t keys[64], nkeys = 0, inked = 0;

	CHECK(f, "font");
	if (!f)
		goto out;
	p = text_params_default(f);
	p.size = 13.3;
	p.x = 5.1;
	p.y = 40.7;
	CHECK(text_layout_make(e, &p, text, strlen(text), &l, &why) == 0, "layout");
	for (uint32_t i = 0; l && i < text_layout_glyphs(l); i++) {
		struct text_glyph g = text_layout_glyph(l, i);
		long qx = lround(floor(g.x * 4 + 0.5)), qy = lround(floor(g.y * 4 + 0.5));
		uint32_t key = g.id << 4 | (uint32_t)(qx & 3) << 2 | (uint32_t)(qy & 3);
		bool seen = false;

		if (text[g.cluster] == ' ')
			continue;	/* no ink */
		inked++;
		for (uint32_t k = 0; k < nkeys; k++)
			seen |= keys[k] == key;
		if (!seen)
			keys[nkeys++] = key;
	}
	CHECK(draw(e, &p, text) > 0, "drawn");
	CHECK(text_cache_misses(e) == nkeys && text_cache_hits(e) == inked - nkeys,
	      "%llu misses, %llu hits; %u keys of %u glyphs", (unsigned long long)text_cache_misses(e),
	      (unsigned long long)text_cache_hits(e), nkeys, inked);
	CHECK(text_cache_glyphs(e) == nkeys, "%u held", text_cache_glyphs(e));
	CHECK(nkeys < inked, "the text repeats keys");
	draw(e, &p, text);
	CHECK(text_cache_misses(e) == nkeys && text_cache_hits(e) == 2 * inked - nkeys, "all hits");
	text_cache_clear(e);
	CHECK(text_cache_glyphs(e) == 0, "cleared");
out:
	text_layout_destroy(l);
	text_font_destroy(f);
	text_engine_destroy(e);
}

static uint64_t ink(void)
{
	uint64_t sum = 0;

	for (int i = 0; i < W * H; i++)
		sum += pixels[i] >> 24;
	return sum;
}

/* Glyphs too large for the cache, by pixels or by its bound, are drawn and not held. */
static void test_too_large(void)
{
	struct text_engine *e = text_engine_create(8u << 10);
	struct text_font *f = e ? fixture_font(e, "DejaVu Sans", NULL) : NULL;
	struct text_params p;

	CHECK(f, "font");
	if (!f)
		goto out;
	p = text_params_default(f);
	p.x = 10;
	p.y = 400;
	p.size = 380;	/* a W of more than 256 x 256 px */
	memset(pixels, 0, sizeof(pixels));
	CHECK(draw(e, &p, "W") == 1 && ink() > 255u * 20000, "a large W drawn: %llu",
	      (unsigned long long)ink());
	CHECK(text_cache_glyphs(e) == 0 && text_cache_misses(e) == 0, "not cached");
	p.size = 150;	/* under the pixel limit, over the 8 KiB bound */
	memset(pixels, 0, sizeof(pixels));
	CHECK(draw(e, &p, "W") == 1 && ink() > 255u * 3000, "drawn");
	CHECK(text_cache_glyphs(e) == 0 && text_cache_bytes(e) <= (8u << 10), "not held: %zu bytes",
	      text_cache_bytes(e));
out:
	text_font_destroy(f);
	text_engine_destroy(e);
}

/* The cost sees the cache and the box: cached glyphs cost less, glyphs outside the box almost nothing. */
static void test_cost(void)
{
	struct text_engine *e = text_engine_create(TEXT_CACHE_DEFAULT);
	struct text_font *f = e ? fixture_font(e, "DejaVu Sans", NULL) : NULL;
	struct raster_style style = raster_style_default();
	struct text_layout *l = NULL;
	struct text_params p;
	const char *why;
	uint64_t cold, warm, away;
	uint32_t next = 0, n;

	CHECK(f, "font");
	if (!f)
		goto out;
	p = text_params_default(f);
	p.size = 24;
	p.y = 100;
	CHECK(text_layout_make(e, &p, "Cost of glyphs", 14, &l, &why) == 0, "layout");
	if (!l)
		goto out;
	n = text_layout_glyphs(l);
	cold = text_draw_cost(e, l, 0, n, surf.clip, NULL);
	CHECK(text_draw(e, ctx, &surf, l, &style, &next, UINT64_MAX) == 0 && next == n, "drawn");
	warm = text_draw_cost(e, l, 0, n, surf.clip, NULL);
	/* what each glyph outside the box adds to the call's own cost */
	away = text_draw_cost(e, l, 0, n, (struct raster_rect){0, 200, W, H}, NULL) -
	       text_draw_cost(e, l, 0, 1, (struct raster_rect){0, 200, W, H}, NULL);
	CHECK(warm * 3 < cold, "cached %llu, uncached %llu", (unsigned long long)warm,
	      (unsigned long long)cold);
	CHECK(away <= 8u * (n - 1), "outside the box: %llu", (unsigned long long)away);
	/* a budget of one glyph's cost draws glyphs one or a few at a time */
	text_cache_clear(e);
	next = 0;
	CHECK(text_draw(e, ctx, &surf, l, &style, &next, 1) == 0 && next == 1, "one glyph: %u", next);
out:
	text_layout_destroy(l);
	text_font_destroy(f);
	text_engine_destroy(e);
}

/* 'o' under 100 combining graves (U+0300) at 12 px, its origin at (100, 100); NULL if not made. */
static struct text_layout *marks_layout(struct text_engine *e, struct text_font *f)
{
	struct text_params p = text_params_default(f);
	struct text_layout *l = NULL;
	char text[1 + 2 * 100];
	const char *why;

	text[0] = 'o';
	for (int i = 0; i < 100; i++)
		text[1 + 2 * i] = (char)0xcc, text[2 + 2 * i] = (char)0x80;
	p.size = 12;
	p.x = p.y = 100;
	CHECK(text_layout_make(e, &p, text, sizeof(text), &l, &why) == 0, "layout");
	return l;
}

/*
 * Through a target whose mask is replaced, each glyph drawn zeroes the
 * mask over the whole box outside it: text_draw's budget counts that, at
 * least 4 for each row a glyph wrote and 0.012 for each byte (daemon/band.h's
 * BAND_MASK_ROW and BAND_MASK_PIXEL), counted on the mask set to 255
 * before each glyph of 100 combining marks drawn one by one.
 */
static void test_target_cost(void)
{
	static uint8_t mk[W * H];
	struct text_engine *e = text_engine_create(TEXT_CACHE_DEFAULT);
	struct text_font *f = e ? fixture_font(e, "DejaVu Sans", NULL) : NULL;
	struct raster_style style = raster_style_default();
	struct raster_mask mask = {mk, W, H, W};
	struct raster_target t = {NULL, NULL, NULL, &mask, RASTER_MASK_REPLACE, false};
	struct raster_surface s = surf;
	struct text_layout *l = NULL;
	double least = 0;
	uint32_t next = 0, n;

	CHECK(f, "font");
	if (!f)
		goto out;
	l = marks_layout(e, f);
	if (!l)
		goto out;
	s.target = &t;
	n = text_layout_glyphs(l);
	for (uint32_t i = 0; i < n; i = next) {
		uint32_t rows = 0, zeroed = 0;

		memset(mk, 255, sizeof(mk));
		CHECK(text_draw(e, ctx, &s, l, &style, &next, 1) == 0 && next == i + 1, "glyph %u",
		      i);
		for (int32_t y = 0; y < H; y++) {
			uint32_t z = 0;

			for (int32_t x = 0; x < W; x++)
				z += mk[y * W + x] != 255;
			rows += z > 0;
			zeroed += z;
		}
		if (i)
			least += rows * 4.0 + zeroed * 0.012;
	}
	/* all within a budget of what those after the first cost at least: not drawn at once */
	next = 0;
	CHECK(text_draw(e, ctx, &s, l, &style, &next, (uint64_t)least) == 0 && next < n,
	      "%u of %u glyphs drawn within %.0f, what all but the first zero", next, n, least);
out:
	text_layout_destroy(l);
	text_font_destroy(f);
	text_engine_destroy(e);
}

/*
 * The least budget with which one text_draw draws all of l onto s, from
 * an empty cache each time when cold: limit + 1 when none up to limit
 * does, 0 on an error.
 */
static uint64_t least_budget(struct text_engine *e, struct raster_surface *s,
			     const struct text_layout *l, uint64_t limit, bool cold)
{
	struct raster_style style = raster_style_default();
	uint64_t lo = 1, hi = limit + 1;

	while (lo < hi) {
		uint64_t mid = lo + (hi - lo) / 2;
		uint32_t next = 0;

		if (cold)
			text_cache_clear(e);
		if (text_draw(e, ctx, s, l, &style, &next, mid))
			return 0;
		if (next == text_layout_glyphs(l))
			hi = mid;
		else
			lo = mid + 1;
	}
	return lo;
}

/*
 * The cost up front through a target is what text_draw charges through
 * it: with the glyphs cached (nothing to make, every glyph's charge known
 * before), text_draw_cost less a call's own set-up (what two calls cost
 * more than one) is the least budget with which text_draw draws the
 * layout at once, for no target, a stencil, a mask added to and a mask
 * replaced or intersected (zeroed over the box at each glyph); with the
 * cache cold (each mark counted as made, where the draw makes it once)
 * that budget is within it. 'o' and 100 combining marks.
 */
static void test_target_cost_up_front(void)
{
	static uint8_t mk[W * H], st[W * H];
	struct raster_stencil_test test = {RASTER_STENCIL_ALWAYS, 0, 0xff, RASTER_STENCIL_KEEP,
					   RASTER_STENCIL_KEEP, 0xff};
	struct raster_stencil stencil = {st, W, H, W};
	struct raster_mask mask = {mk, W, H, W};
	struct raster_target targets[] = {
		{&stencil, &test, NULL, NULL, RASTER_MASK_REPLACE, false},
		{NULL, NULL, NULL, &mask, RASTER_MASK_UNION, false},
		{NULL, NULL, NULL, &mask, RASTER_MASK_REPLACE, false},
		{NULL, NULL, NULL, &mask, RASTER_MASK_INTERSECT, false},
	};
	static const char *const names[] = {"none", "stencil", "mask union", "mask replace",
					    "mask intersect"};
	struct text_engine *e = text_engine_create(TEXT_CACHE_DEFAULT);
	struct text_font *f = e ? fixture_font(e, "DejaVu Sans", NULL) : NULL;
	const uint64_t limit = 1ull << 32; /* over what any of these costs */
	struct text_layout *l = NULL;
	uint32_t n;

	CHECK(f, "font");
	if (!f)
		goto out;
	l = marks_layout(e, f);
	if (!l)
		goto out;
	n = text_layout_glyphs(l);
	for (size_t k = 0; k <= sizeof(targets) / sizeof(targets[0]); k++) {
		struct raster_target *t = k ? &targets[k - 1] : NULL;
		struct raster_surface s = surf;
		uint64_t cold, warm, call, least;

		/* a box about the glyphs, so that each draw zeroes a little of the mask */
		s.clip = (struct raster_rect){60, 60, 160, 160};
		s.target = t;
		text_cache_clear(e);
		cold = text_draw_cost(e, l, 0, n, s.clip, t);
		least = least_budget(e, &s, l, limit, true);
		CHECK(least && least <= cold, "%s, cold: %llu up front, %llu drawn", names[k],
		      (unsigned long long)cold, (unsigned long long)least);
		warm = text_draw_cost(e, l, 0, n, s.clip, t);
		call = text_draw_cost(e, l, 0, 1, s.clip, t) +
		       text_draw_cost(e, l, 1, n, s.clip, t) - warm;
		/* the last draw left every glyph cached */
		least = least_budget(e, &s, l, limit, false);
		CHECK(warm - call == least, "%s, cached: %llu up front (%llu a call), %llu drawn",
		      names[k], (unsigned long long)warm, (unsigned long long)call,
		      (unsigned long long)least);
	}
out:
	text_layout_destroy(l);
	text_font_destroy(f);
	text_engine_destroy(e);
}

/* A layout drawn twice by text_draw onto s, whole or glyph by glyph (budget 1): 0, or -1. */
static int draw_twice(struct text_engine *e, struct raster_surface *s, const struct text_params *p,
		      const char *text, const struct raster_style *style, bool whole)
{
	struct text_layout *l = NULL;
	const char *why;
	int err = text_layout_make(e, p, text, strlen(text), &l, &why);

	for (int k = 0; k < 2 && !err; k++)
		for (uint32_t next = 0; next < text_layout_glyphs(l) && !err;)
			err = text_draw(e, ctx, s, l, style, &next, whole ? UINT64_MAX : 1);
	text_layout_destroy(l);
	return err ? -1 : 0;
}

/*
 * A line drawn in one text_draw (cached masks blitted in runs, past the
 * length of a run, with masks made and let go in between: a cache of 8
 * KiB holds a fraction of the line's) is the line drawn glyph by glyph,
 * bit for bit, translucent over itself, with and without a stencil.
 */
static void test_whole_is_glyph_by_glyph(void)
{
	static uint32_t one[W * H];
	static uint8_t st_all[W * H], st_one[W * H];
	static const char line[] = "Whole lines of glyphs, 0123456789 (and some again): glyphs, "
				   "lines, whole; AV To Wa yo @#%&";
	struct raster_stencil_test test = {RASTER_STENCIL_ALWAYS, 0, 0xff, RASTER_STENCIL_KEEP,
					   RASTER_STENCIL_INCR, 0xff};
	struct raster_stencil sa = {st_all, W, H, W}, so = {st_one, W, H, W};
	struct raster_target ta = {&sa, &test, NULL, NULL, 0, false};
	struct raster_target to = {&so, &test, NULL, NULL, 0, false};
	struct raster_style style = raster_style_default();

	style.color = 0x9c3060d0u;
	for (int k = 0; k < 2; k++) {
		struct raster_surface all = surf, glyphs = surf;
		struct text_engine *a = text_engine_create(8u << 10);
		struct text_engine *b = text_engine_create(8u << 10);
		struct text_font *fa = a ? fixture_font(a, "DejaVu Sans", NULL) : NULL;
		struct text_font *fb = b ? fixture_font(b, "DejaVu Sans", NULL) : NULL;
		struct text_params pa, pb;

		CHECK(fa && fb, "fonts");
		if (!fa || !fb)
			goto next;
		pa = text_params_default(fa), pb = text_params_default(fb);
		pa.size = pb.size = 11.3;
		pa.x = pb.x = 3.1;
		pa.y = pb.y = 40.6;
		glyphs.pixels = one;
		memset(pixels, 0, sizeof(pixels));
		memset(one, 0, sizeof(one));
		memset(st_all, 0, sizeof(st_all));
		memset(st_one, 0, sizeof(st_one));
		if (k)
			all.target = &ta, glyphs.target = &to;
		CHECK(draw_twice(a, &all, &pa, line, &style, true) == 0 &&
		      draw_twice(b, &glyphs, &pb, line, &style, false) == 0, "drawn");
		CHECK(text_cache_misses(a) > 2 * text_cache_glyphs(a),
		      "masks let go: %llu misses, %u held",
		      (unsigned long long)text_cache_misses(a), text_cache_glyphs(a));
		CHECK(ink() > 0 && !memcmp(pixels, one, sizeof(one)) &&
			      !memcmp(st_all, st_one, sizeof(st_one)),
		      "%s: whole and glyph by glyph differ", k ? "stencil" : "no target");
next:
		text_font_destroy(fa);
		text_font_destroy(fb);
		text_engine_destroy(a);
		text_engine_destroy(b);
	}
}

/* A font keeps at most max(4 MiB, twice its bytes) of outlines; past that they are loaded at each use. */
static void test_outlines_bounded(void)
{
	struct text_engine *e = text_engine_create(0);
	struct text_font *f = e ? fixture_font(e, "DejaVu Sans", NULL) : NULL;
	const double m[4] = {1, 0, 0, 1};
	uint64_t before, pts_first = 0, pts_again = 0;
	struct raster_path path;
	uint32_t n;

	CHECK(f, "font");
	if (!f)
		goto out;
	before = text_font_bytes(f);
	n = text_font_glyph_count(f);
	for (int pass = 0; pass < 2; pass++)
		for (uint32_t id = 0; id < n; id++) {
			CHECK(text_glyph_path(e, f, id, 100, m, TEXT_HINT_NONE, 0, 0, &path) == 0, "glyph %u", id);
			*(pass ? &pts_again : &pts_first) += path.npts;
		}
	CHECK(pts_first == pts_again && pts_first > 100000u, "the same outlines both times: %llu points",
	      (unsigned long long)pts_first);
	CHECK(text_font_bytes(f) - before <= (4u << 20) + 4096, "%u glyphs' outlines kept in %llu bytes", n,
	      (unsigned long long)(text_font_bytes(f) - before));
	printf("# %u glyphs, %llu points: %llu bytes of outlines kept\n", n,
	       (unsigned long long)pts_first, (unsigned long long)(text_font_bytes(f) - before));
out:
	text_font_destroy(f);
	text_engine_destroy(e);
}

int main(void)
{
	ctx = raster_ctx_create();
	CHECK(ctx, "ctx");
	RUN(test_bound_under_attack);
	RUN(test_lru_order);
	RUN(test_hits_and_misses);
	RUN(test_too_large);
	RUN(test_cost);
	RUN(test_target_cost);
	RUN(test_target_cost_up_front);
	RUN(test_whole_is_glyph_by_glyph);
	RUN(test_outlines_bounded);
	raster_ctx_destroy(ctx);
	return check_done();
}
