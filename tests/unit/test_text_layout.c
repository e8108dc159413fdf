/* SPDX-License-Identifier: MIT */
/*
 * Layouts: alignment and baseline move the whole line by the advance and
 * the font's metrics; a rotated layout is the upright one's points mapped;
 * right-to-left runs come in reverse, one level deep; missing glyphs come
 * from the fallback face, as that face shapes them alone; the extents hold
 * every pixel text_draw sets, within a pixel of the outermost ones; a
 * glyph filled straight onto the surface (no cache) gives the cached
 * mask's pixels; hostile input (64 KiB, invalid UTF-8 at known offsets,
 * 10,000 combining marks, sizes 0, 1e6, NaN) is refused or laid out in
 * bounded time and memory.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../check.h"
#include "text_fixture.h"

#define PI 3.14159265358979323846
#define W 640
#define H 400

static struct text_engine *engine;
static struct text_font *sans, *deva;
static struct raster_ctx *ctx;
static uint32_t pixels[W * H];
static struct raster_surface surf = {pixels, W, H, W, {0, 0, W, H}, NULL};

static const char *arabic = "\u0645\u0631\u062d\u0628\u0627 \u0628\u0627\u0644\u0639\u0627\u0644\u0645";

static struct text_layout *make(const struct text_params *p, const char *text)
{
	struct text_layout *l = NULL;
	const char *why;
	int err = text_layout_make(engine, p, text, strlen(text), &l, &why);

	CHECK(err == 0, "layout of \"%s\": %d %s", text, err, why ? why : "");
	return l;
}

static double seconds(void)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + t.tv_nsec * 1e-9;
}

/* Every glyph of b is a's moved by (dx, dy). */
static void moved(const struct text_layout *a, const struct text_layout *b, double dx, double dy,
		  const char *what)
{
	CHECK(text_layout_glyphs(a) == text_layout_glyphs(b), "%s: same glyphs", what);
	for (uint32_t i = 0; i < text_layout_glyphs(a) && i < text_layout_glyphs(b); i++) {
		struct text_glyph g = text_layout_glyph(a, i), h = text_layout_glyph(b, i);

		CHECK(g.id == h.id && fabs(h.x - g.x - dx) < 1e-9 && fabs(h.y - g.y - dy) < 1e-9,
		      "%s: glyph %u at %g,%g, expected %g,%g", what, i, h.x, h.y, g.x + dx, g.y + dy);
	}
}

static void test_alignment_and_baseline(void)
{
	struct text_params p = text_params_default(sans);
	struct text_layout *left, *l;
	struct text_extents e;
	double w;
	static const struct {
		enum text_align a;
		double k;	/* the shift, in advances */
	} ltr[] = {{TEXT_ALIGN_START, 0}, {TEXT_ALIGN_CENTER, -0.5}, {TEXT_ALIGN_END, -1},
		   {TEXT_ALIGN_RIGHT, -1}};

	p.size = 20;
	p.x = 300.3;
	p.y = 100.1;
	p.align = TEXT_ALIGN_LEFT;
	left = make(&p, "Baseline, glyphs & joy");
	if (!left)
		return;
	text_layout_extents(left, &e);
	w = e.advance_x;
	CHECK(w > 150 && e.advance_y == 0, "advance %g,%g", e.advance_x, e.advance_y);
	CHECK(fabs(text_layout_glyph(left, 0).x - p.x) < 2, "LEFT starts at the origin");
	for (int i = 0; i < 4; i++) {
		p.align = ltr[i].a;
		l = make(&p, "Baseline, glyphs & joy");
		if (l)
			moved(left, l, ltr[i].k * w, 0, "alignment");
		text_layout_destroy(l);
	}
	p.align = TEXT_ALIGN_LEFT;
	CHECK(e.ascent > 0.7 * p.size && e.descent > 0.1 * p.size && e.ascent < 1.2 * p.size,
	      "ascent %g descent %g", e.ascent, e.descent);
	CHECK(e.ink_y0 < p.y - 0.6 * p.size && e.ink_y1 > p.y + 0.1 * p.size, "ink around the baseline");
	p.baseline = TEXT_BASELINE_TOP;
	l = make(&p, "Baseline, glyphs & joy");
	if (l) {
		struct text_extents t;

		moved(left, l, 0, e.ascent, "top");
		text_layout_extents(l, &t);
		CHECK(t.ink_y0 >= p.y, "the ink lies below the top: %g", t.ink_y0);
	}
	text_layout_destroy(l);
	p.baseline = TEXT_BASELINE_BOTTOM;
	l = make(&p, "Baseline, glyphs & joy");
	if (l)
		moved(left, l, 0, -e.descent, "bottom");
	text_layout_destroy(l);
	p.baseline = TEXT_BASELINE_MIDDLE;
	l = make(&p, "Baseline, glyphs & joy");
	if (l)
		moved(left, l, 0, (e.ascent - e.descent) / 2, "middle");
	text_layout_destroy(l);
	text_layout_destroy(left);
}

/* A rotated (and scaled) layout is the upright layout's points mapped about the origin. */
static void test_rotation(void)
{
	struct text_params p = text_params_default(sans);
	const double a = 37 * PI / 180, c = cos(a), s = sin(a), k = 1.5;
	struct text_layout *up, *rot;
	struct text_extents eu, er;

	p.size = 18;
	p.x = 200;
	p.y = 150;
	p.align = TEXT_ALIGN_CENTER;
	p.baseline = TEXT_BASELINE_MIDDLE;
	up = make(&p, "Rotated label");
	p.m[0] = k * c;
	p.m[1] = -k * s;
	p.m[2] = k * s;
	p.m[3] = k * c;
	rot = make(&p, "Rotated label");
	if (!up || !rot)
		goto out;
	for (uint32_t i = 0; i < text_layout_glyphs(up); i++) {
		struct text_glyph g = text_layout_glyph(up, i), h = text_layout_glyph(rot, i);
		double ux = g.x - p.x, uy = g.y - p.y;

		CHECK(fabs(h.x - (p.x + p.m[0] * ux + p.m[1] * uy)) < 1e-9 &&
		      fabs(h.y - (p.y + p.m[2] * ux + p.m[3] * uy)) < 1e-9,
		      "glyph %u at %g,%g", i, h.x, h.y);
	}
	text_layout_extents(up, &eu);
	text_layout_extents(rot, &er);
	CHECK(fabs(er.advance_x - p.m[0] * eu.advance_x) < 1e-9 &&
	      fabs(er.advance_y - p.m[2] * eu.advance_x) < 1e-9, "advance mapped");
out:
	text_layout_destroy(up);
	text_layout_destroy(rot);
}

static bool is_arabic(const char *text, uint32_t cluster)
{
	return (uint8_t)text[cluster] == 0xd8 || (uint8_t)text[cluster] == 0xd9;
}

/* Right to left: Arabic glyphs come in falling cluster order, left to right, Latin rising, one level. */
static void test_rtl_order(void)
{
	struct text_params p = text_params_default(sans);
	char mixed[256];
	struct text_layout *l;
	struct text_extents e;
	uint32_t n;

	p.x = 400;
	p.y = 100;
	l = make(&p, arabic);	/* AUTO: right to left, START: the line ends at the origin */
	if (l) {
		n = text_layout_glyphs(l);
		for (uint32_t i = 1; i < n; i++)
			CHECK(text_layout_glyph(l, i).cluster < text_layout_glyph(l, i - 1).cluster,
			      "glyph %u's cluster falls", i);
		text_layout_extents(l, &e);
		CHECK(e.ink_x1 <= p.x + 1 && e.ink_x0 < p.x - 50, "right to left from the origin: %g .. %g",
		      e.ink_x0, e.ink_x1);
	}
	text_layout_destroy(l);
	/* Latin, Arabic, Latin in a left-to-right line; the same in a right-to-left one */
	snprintf(mixed, sizeof(mixed), "abc %s def", arabic);
	for (int rtl = 0; rtl < 2; rtl++) {
		uint32_t prev = 0, seen_ar = 0, order[3] = {0}, runs = 0;
		bool prev_ar = false;

		p.dir = rtl ? TEXT_DIR_RTL : TEXT_DIR_LTR;
		l = make(&p, mixed);
		if (!l)
			continue;
		n = text_layout_glyphs(l);
		for (uint32_t i = 0; i < n; i++) {
			struct text_glyph g = text_layout_glyph(l, i);
			bool ar = is_arabic(mixed, g.cluster);

			if (mixed[g.cluster] == ' ')
				continue;	/* spaces join the run before them */
			if (runs == 0 || ar != prev_ar) {
				if (runs < 3)
					order[runs] = g.cluster;
				runs++;
			} else if (ar) {
				CHECK(g.cluster <= prev, "Arabic falls within its run: %u after %u", g.cluster,
				      prev);
			} else {
				CHECK(g.cluster >= prev, "Latin rises within its run: %u after %u", g.cluster,
				      prev);
			}
			seen_ar += ar;
			prev = g.cluster;
			prev_ar = ar;
			if (i)
				CHECK(g.x >= text_layout_glyph(l, i - 1).x - 1e-9 ||
				      text_layout_glyph(l, i - 1).advance_x == 0,
				      "visual order runs left to right");
		}
		CHECK(runs == 3 && seen_ar >= 10, "%u runs", runs);
		/* LTR: abc, Arabic, def; RTL: def, Arabic, abc (the Latin runs swap sides) */
		CHECK(rtl ? order[0] > order[2] : order[0] < order[2], "run order for %s", rtl ? "RTL" : "LTR");
		text_layout_destroy(l);
	}
}

/* Devanagari missing from DejaVu Sans comes from the fallback, as the fallback shapes it alone. */
static void test_fallback(void)
{
	const char *word = "\u0928\u092e\u0938\u094d\u0924\u0947";
	struct text_params p = text_params_default(sans);
	struct text_layout *with, *without, *alone;
	char text[128];
	uint32_t fb = 0, notdef = 0, k = 0;

	snprintf(text, sizeof(text), "say %s now", word);
	p.size = 1000;	/* in Lohit's font units: advances compare exactly */
	without = make(&p, text);
	p.fallback = deva;
	with = make(&p, text);
	p.font = deva;
	p.fallback = NULL;
	alone = make(&p, word);
	if (!with || !without || !alone)
		goto out;
	for (uint32_t i = 0; i < text_layout_glyphs(without); i++)
		notdef += text_layout_glyph(without, i).id == 0;
	CHECK(notdef >= 4, "DejaVu Sans lacks Devanagari: %u missing", notdef);
	for (uint32_t i = 0; i < text_layout_glyphs(with); i++) {
		struct text_glyph g = text_layout_glyph(with, i);

		CHECK(g.id != 0, "glyph %u found", i);
		if (!g.fallback) {
			CHECK(g.cluster < 4 || g.cluster >= 4 + strlen(word), "glyph %u from the font", i);
			continue;
		}
		fb++;
		if (k < text_layout_glyphs(alone)) {
			struct text_glyph a = text_layout_glyph(alone, k++);

			CHECK(a.id == g.id && a.cluster + 4 == g.cluster && a.advance_x == g.advance_x,
			      "fallback glyph %u is %u=%u+%g, alone %u=%u+%g", i, g.id, g.cluster,
			      g.advance_x, a.id, a.cluster, a.advance_x);
		}
	}
	CHECK(fb == text_layout_glyphs(alone), "%u fallback glyphs, %u alone", fb,
	      text_layout_glyphs(alone));
out:
	text_layout_destroy(with);
	text_layout_destroy(without);
	text_layout_destroy(alone);
}

static int draw_all(struct text_engine *e, const struct text_layout *l)
{
	struct raster_style style = raster_style_default();
	uint32_t next = 0;
	int err = text_draw(e, ctx, &surf, l, &style, &next, UINT64_MAX);

	return err ? err : next == text_layout_glyphs(l) ? 0 : -1;
}

/* Every pixel text_draw sets meets the ink box, and the box is within a pixel of the outermost ones. */
static void test_extents_hold_pixels(void)
{
	static const double angles[] = {0, 12, -45, 90, 163};
	struct text_params p = text_params_default(sans);

	p.x = 320.4;
	p.y = 200.7;
	p.align = TEXT_ALIGN_CENTER;
	p.baseline = TEXT_BASELINE_MIDDLE;
	for (int k = 0; k < 5; k++) {
		double a = angles[k] * PI / 180;
		int x0 = W, y0 = H, x1 = -1, y1 = -1, outside = 0;
		struct text_layout *l;
		struct text_extents e;

		p.size = 9 + 11 * k;
		p.m[0] = cos(a);
		p.m[1] = -sin(a);
		p.m[2] = sin(a);
		p.m[3] = cos(a);
		p.fallback = deva;
		p.hinting = k == 2 || k == 3 ? TEXT_HINT_LIGHT : TEXT_HINT_NONE;
		l = make(&p, k % 2 ? "Quick \u0928\u092e\u0938\u094d\u0924\u0947 jigs" : "gypsy QUARTZ {[@]}");
		if (!l)
			continue;
		memset(pixels, 0, sizeof(pixels));
		CHECK(draw_all(engine, l) == 0, "drawn");
		text_layout_extents(l, &e);
		for (int y = 0; y < H; y++)
			for (int x = 0; x < W; x++) {
				if (!pixels[y * W + x])
					continue;
				outside += !(x + 1 > e.ink_x0 && x < e.ink_x1 && y + 1 > e.ink_y0 && y < e.ink_y1);
				x0 = x < x0 ? x : x0;
				y0 = y < y0 ? y : y0;
				x1 = x > x1 ? x : x1;
				y1 = y > y1 ? y : y1;
			}
		CHECK(outside == 0, "angle %g: %d pixels outside the ink box", angles[k], outside);
		CHECK(x1 >= 0 && fabs(e.ink_x0 - x0) <= 1 && fabs(e.ink_y0 - y0) <= 1 &&
		      fabs(e.ink_x1 - (x1 + 1)) <= 1 && fabs(e.ink_y1 - (y1 + 1)) <= 1,
		      "angle %g: ink %g,%g .. %g,%g, pixels %d,%d .. %d,%d", angles[k], e.ink_x0, e.ink_y0,
		      e.ink_x1, e.ink_y1, x0, y0, x1 + 1, y1 + 1);
		text_layout_destroy(l);
	}
}

/* The topmost row of ink of an E at 13 px: its largest coverage. */
static uint32_t top_row_peak(enum text_hinting hinting)
{
	struct text_params p = text_params_default(sans);
	struct text_layout *l;
	uint32_t peak = 0;
	int top = -1;

	p.size = 13;
	p.x = 50;
	p.y = 50;
	p.hinting = hinting;
	l = make(&p, "EEE");
	memset(pixels, 0, sizeof(pixels));
	if (!l || draw_all(engine, l))
		return 0;
	for (int y = 0; y < H && top < 0; y++)
		for (int x = 0; x < W; x++)
			if (pixels[y * W + x])
				top = y;
	for (int x = 0; top >= 0 && x < W; x++)
		peak = (pixels[top * W + x] >> 24) > peak ? pixels[top * W + x] >> 24 : peak;
	text_layout_destroy(l);
	return peak;
}

/* Light hinting snaps horizontal edges to whole pixels: the E's top bar fills its row. */
static void test_light_hinting(void)
{
	uint32_t hinted = top_row_peak(TEXT_HINT_LIGHT), plain = top_row_peak(TEXT_HINT_NONE);

	CHECK(hinted == 255, "hinted top row peaks at %u", hinted);
	CHECK(plain > 0 && plain < 250, "unhinted top row peaks at %u", plain);
}

/* Without a cache every glyph is filled straight onto the surface: the same pixels as masks give. */
static void test_direct_equals_cached(void)
{
	static uint32_t cached[W * H];
	struct text_engine *none = text_engine_create(0);
	struct text_font *f = none ? fixture_font(none, "DejaVu Sans", NULL) : NULL;
	struct text_params p = text_params_default(sans);
	struct text_layout *a, *b = NULL;
	int differ = 0;

	CHECK(f, "font");
	p.size = 27.3;
	p.x = 30.6;
	p.y = 200.2;
	p.m[0] = cos(0.3);
	p.m[1] = -sin(0.3);
	p.m[2] = sin(0.3);
	p.m[3] = cos(0.3);
	a = make(&p, "Same pixels, cached or not");
	if (f) {
		struct text_layout *l = NULL;
		const char *why;

		p.font = f;
		text_layout_make(none, &p, "Same pixels, cached or not", 26, &l, &why);
		b = l;
	}
	if (!a || !b)
		goto out;
	memset(pixels, 0, sizeof(pixels));
	CHECK(draw_all(engine, a) == 0, "cached");
	memcpy(cached, pixels, sizeof(pixels));
	memset(pixels, 0, sizeof(pixels));
	CHECK(draw_all(none, b) == 0, "direct");
	CHECK(text_cache_glyphs(none) == 0, "nothing cached");
	for (int i = 0; i < W * H; i++)
		differ += cached[i] != pixels[i];
	CHECK(differ == 0, "%d pixels differ", differ);
out:
	text_layout_destroy(a);
	text_layout_destroy(b);
	text_font_destroy(f);
	text_engine_destroy(none);
}

static int try_make(const struct text_params *p, const char *text, size_t len, const char **why)
{
	struct text_layout *l = NULL;
	int err = text_layout_make(engine, p, text, len, &l, why);

	text_layout_destroy(l);
	return err;
}

static void test_invalid_utf8(void)
{
	static const struct {
		const char *s;
		size_t at;
	} bad[] = {
		{"ok \x80 stray", 3}, {"ab\xc0\x80", 2}, {"x\xe0\x80\x80", 1}, {"surrogate \xed\xa0\x80", 10},
		{"big \xf4\x90\x80\x80", 4}, {"cut \xe2\x82", 4}, {"\xf5\x80\x80\x80", 0},
		{"\xc3\xa9t\xc3\xa9 \xe2\x82\xac\xff", 9}, {"short \xc3", 6},
	};
	struct text_params p = text_params_default(sans);
	const char *why;

	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		size_t len = strlen(bad[i].s);

		CHECK(try_make(&p, bad[i].s, len, &why) == -EILSEQ && why, "case %zu refused", i);
		CHECK(text_utf8_invalid(bad[i].s, len) == bad[i].at, "case %zu at %zu, expected %zu", i,
		      text_utf8_invalid(bad[i].s, len), bad[i].at);
	}
	CHECK(text_utf8_invalid("\xf0\x9f\x98\x80 \xc3\xa9", 7) == 7, "valid 4- and 2-byte forms");
	CHECK(try_make(&p, "nul\0inside", 10, &why) == 0, "a NUL is valid UTF-8");
}

static void test_bad_values(void)
{
	struct text_params p = text_params_default(sans);
	const double sizes[] = {0, -1, 1e6, NAN, INFINITY, 4096.5};
	struct text_engine *other = text_engine_create(0);
	struct text_font *alien = other ? fixture_font(other, "DejaVu Sans", NULL) : NULL;
	const char *why;

	for (int i = 0; i < 6; i++) {
		p.size = sizes[i];
		CHECK(try_make(&p, "x", 1, &why) == -EINVAL, "size %g refused", sizes[i]);
	}
	p.size = 4096;
	CHECK(try_make(&p, "x", 1, &why) == 0, "size 4096 taken");
	p.m[0] = p.m[3] = 1.01;
	CHECK(try_make(&p, "x", 1, &why) == -EINVAL, "4096 scaled past the limit refused");
	p = text_params_default(sans);
	p.m[1] = NAN;
	CHECK(try_make(&p, "x", 1, &why) == -EINVAL, "NaN matrix");
	p = text_params_default(sans);
	p.x = NAN;
	CHECK(try_make(&p, "x", 1, &why) == -EINVAL, "NaN origin");
	p = text_params_default(sans);
	p.align = TEXT_ALIGN_COUNT;
	CHECK(try_make(&p, "x", 1, &why) == -EINVAL, "align");
	p = text_params_default(sans);
	p.hinting = (enum text_hinting)7;
	CHECK(try_make(&p, "x", 1, &why) == -EINVAL, "hinting");
	p = text_params_default(alien);
	CHECK(try_make(&p, "x", 1, &why) == -EINVAL, "a font of another engine");
	p = text_params_default(NULL);
	CHECK(try_make(&p, "x", 1, &why) == -EINVAL, "no font");
	p = text_params_default(sans);
	CHECK(try_make(&p, "", 0, &why) == 0, "empty text");
	{
		uint8_t junk[256];
		int err;

		memset(junk, 0x5a, sizeof(junk));
		CHECK(!text_font_open(engine, junk, sizeof(junk), 0, NULL, NULL, &err, &why) &&
		      err == -EINVAL, "junk is no font");
	}
	text_font_destroy(alien);
	text_engine_destroy(other);
}

/* 64 KiB of text, one byte more, 10,000 marks on one base: bounded time and memory. */
/*
 * A base's first 30 marks are shaped together, as a stream-safe text's
 * (UAX #15) are: a longer run of marks starts again after every 30, so
 * its glyphs before the cut are those of the base with 30 marks alone,
 * and 30,000 marks (60 KB) cost 1,000 short runs, not 30,000^2 look-backs.
 */
static void test_long_mark_runs(void)
{
	struct text_params p = text_params_default(sans);
	struct text_layout *a = NULL, *b = NULL;
	char *s = malloc(1 + 2 * 30000);
	const char *why;
	double t;

	if (!s)
		return;
	s[0] = 'a';
	for (int i = 0; i < 30000; i++) {
		s[1 + 2 * i] = (char)0xcc;
		s[2 + 2 * i] = (char)0x81;
	}
	CHECK(text_layout_make(engine, &p, s, 1 + 2 * 30, &a, &why) == 0, "30 marks");
	CHECK(text_layout_make(engine, &p, s, 1 + 2 * 40, &b, &why) == 0, "40 marks");
	if (a && b) {
		/* HarfBuzz composes a + U+0301 into one glyph where the font has it */
		CHECK(text_layout_glyphs(a) >= 30 && text_layout_glyphs(b) == text_layout_glyphs(a) + 10,
		      "%u, %u glyphs",
		      text_layout_glyphs(a), text_layout_glyphs(b));
		for (uint32_t i = 0; i < text_layout_glyphs(a); i++) {
			struct text_glyph ga = text_layout_glyph(a, i), gb = text_layout_glyph(b, i);

			CHECK(ga.id == gb.id && ga.x == gb.x && ga.y == gb.y,
			      "glyph %u: %u at %g,%g against %u at %g,%g", i, ga.id, ga.x, ga.y, gb.id,
			      gb.x, gb.y);
		}
	}
	text_layout_destroy(a);
	text_layout_destroy(b);
	b = NULL;
	t = seconds();
	CHECK(text_layout_make(engine, &p, s, 1 + 2 * 30000, &b, &why) == 0, "30,000 marks");
	printf("# 30,000 marks on one base laid out in %.3f s\n", seconds() - t);
	text_layout_destroy(b);
	free(s);
}

static void test_hostile_lengths(void)
{
	struct text_params p = text_params_default(sans);
	char *big = malloc(TEXT_MAX_BYTES + 1);
	struct text_layout *l = NULL;
	const char *why;
	double t;
	int err;

	if (!big)
		return;
	for (size_t i = 0; i < TEXT_MAX_BYTES + 1; i++)
		big[i] = (char)(' ' + i % 95);
	CHECK(try_make(&p, big, TEXT_MAX_BYTES + 1, &why) == -E2BIG, "64 KiB + 1 refused");
	p.size = 4096;
	p.m[0] = p.m[3] = cos(1.0);
	p.m[1] = -sin(1.0);
	p.m[2] = sin(1.0);
	t = seconds();
	err = text_layout_make(engine, &p, big, TEXT_MAX_BYTES, &l, &why);
	t = seconds() - t;
	CHECK(err == 0 && l, "64 KiB at 4096 px rotated: %d", err);
	if (l) {
		uint64_t cost;

		CHECK(text_layout_bytes(l) <= 128u * TEXT_MAX_BYTES, "%llu bytes",
		      (unsigned long long)text_layout_bytes(l));
		CHECK(t < 10, "laid out in %.2f s", t);
		cost = text_draw_cost(engine, l, 0, text_layout_glyphs(l), surf.clip, NULL);
		printf("# 64 KiB at 4096 px rotated: %u glyphs laid out in %.3f s, %llu bytes, cost on "
		       "%dx%d %llu\n", text_layout_glyphs(l), t, (unsigned long long)text_layout_bytes(l),
		       W, H, (unsigned long long)cost);
	}
	text_layout_destroy(l);
	l = NULL;
	/* "a" and 10,000 combining acute accents (2 bytes each) */
	big[0] = 'a';
	for (int i = 0; i < 10000; i++) {
		big[1 + 2 * i] = (char)0xcc;
		big[2 + 2 * i] = (char)0x81;
	}
	p = text_params_default(sans);
	p.x = 100;
	p.y = 300;
	t = seconds();
	err = text_layout_make(engine, &p, big, 20001, &l, &why);
	t = seconds() - t;
	CHECK(err == 0 && l, "10,000 marks: %d", err);
	if (l) {
		uint32_t next = 0;
		struct raster_style style = raster_style_default();

		CHECK(text_layout_glyphs(l) <= 10001 * 2, "%u glyphs", text_layout_glyphs(l));
		CHECK(t < 10, "10,000 marks laid out in %.2f s", t);
		t = seconds();
		CHECK(text_draw(engine, ctx, &surf, l, &style, &next, UINT64_MAX) == 0, "drawn");
		printf("# 10,000 marks: %u glyphs, laid out and drawn in %.3f s\n", text_layout_glyphs(l),
		       seconds() - t);
	}
	text_layout_destroy(l);
	free(big);
}

int main(void)
{
	engine = text_engine_create(TEXT_CACHE_DEFAULT);
	ctx = raster_ctx_create();
	sans = engine ? fixture_font(engine, "DejaVu Sans", NULL) : NULL;
	deva = engine ? fixture_font(engine, "Lohit Devanagari", NULL) : NULL;
	CHECK(ctx && sans && deva, "engine and fonts");
	if (!ctx || !sans || !deva)
		return check_done();
	RUN(test_alignment_and_baseline);
	RUN(test_rotation);
	RUN(test_rtl_order);
	RUN(test_fallback);
	RUN(test_extents_hold_pixels);
	RUN(test_light_hinting);
	RUN(test_direct_equals_cached);
	RUN(test_invalid_utf8);
	RUN(test_bad_values);
	RUN(test_hostile_lengths);
	RUN(test_long_mark_runs);
	text_font_destroy(sans);
	text_font_destroy(deva);
	raster_ctx_destroy(ctx);
	text_engine_destroy(engine);
	return check_done();
}
