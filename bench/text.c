/* SPDX-License-Identifier: MIT */
/*
 * Text ("bench text-cached", "bench text-uncached", "text" lines): rasterd's
 * text engine (text.h: text_layout_make, text_draw) against cairo's
 * cairo_show_glyphs through cairo-ft, in one process at 1920x1080, both
 * with DejaVu Sans read from the same bytes, unhinted (FT_LOAD_NO_HINTING,
 * hint style none, hint metrics off), antialias gray, and drawing the same
 * glyph ids at the same origins: those of rasterd's layouts
 * (text_layout_glyph). Each repetition draws rasterd's picture, then
 * cairo's, each onto its surface cleared just before (untimed), so that
 * both start from the same state of the CPU's caches; the medians are
 * compared, ratio = cairo_ms / ms, the glyphs per
 * second of both. The timed part of each side is the draw alone (the
 * glyphs are laid out before, the way cairo_show_glyphs is handed them);
 * rasterd's layout time is reported beside it.
 *
 * cached: a page of 12-px text, the lines of a paragraph repeated to fill
 * 1920x1080 (~25,000 glyphs), one text_draw of a line's layout against one
 * cairo_show_glyphs of its glyphs, both caches warmed by an untimed page.
 * uncached: 1,000 glyphs at 200 px, glyph i at its own size 200 + i/1000
 * px, at whole-pixel origins on a grid of cells, one draw call a glyph;
 * before every repetition (untimed) rasterd's cache is emptied
 * (text_cache_clear) and cairo is given a new FT_Face and font face, whose
 * 1,000 scaled fonts (one a size) are created then, so that neither side
 * finds a mask it made before and cairo's time is rendering and
 * compositing, not setting up its fonts. Every glyph is a miss on both
 * sides (rasterd's misses are counted).
 *
 * The pictures are compared so that nobody wins by drawing less: mean and
 * max channel difference (1/255) and the ratio of the two pictures' sums
 * of alpha (ink). cairo 1.16 puts glyph origins on whole pixels where
 * rasterd puts them on quarter pixels, so the page differs at the edges
 * of glyphs; the uncached glyphs stand at whole pixels and differ only by
 * the two rasterizers (exact area against FreeType's flattening).
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo-ft.h>
#include <cairo.h>

#include "bench.h"
#include "canvas.h"
#include "text.h"
#include "timing.h"

#define WIDTH 1920
#define HEIGHT 1080
#define MAX_REPS 64
#define ARGB 0xff1c2a3cu
#define FONT "DejaVu Sans"

#define PAGE_SIZE 12.0
#define PAGE_MARGIN 8.0
#define PAGE_MAX_LINES 128

#define BIG_SIZE 200.0
#define BIG_GLYPHS 1000u
#define BIG_COLS 10
#define BIG_ROWS 4

static const char paragraph[] =
	"Every system a user would put beside a display daemon draws text: a boot splash, a "
	"panel's gauges, a kiosk's menus. The glyphs of a font are outlines of lines and curves "
	"in font units; shaped by HarfBuzz into positioned glyph ids, scaled to the size in "
	"pixels, flattened within a thousandth of a pixel and filled with exact area coverage, "
	"they become masks kept in a cache, and a page of small text is mostly the cost of "
	"blending those masks (quickly, 0123456789 times, with kerning: AV To Wa yo).";

struct font_pair {
	struct text_font *ours;
	FT_Face face;			/* cairo's, from the same bytes */
	cairo_font_face_t *theirs;
};

struct rig {
	struct raster_surface ours, theirs;
	struct raster_ctx *ctx;
	struct text_engine *engine;
	FT_Library ft;
	uint8_t *font_bytes;
	size_t font_len;
	uint32_t font_index;
	struct font_pair font;
	cairo_font_options_t *options;
	cairo_t *cr;
	struct raster_style style;
	unsigned reps;
};

/* A scene: its layouts, and their glyphs as cairo takes them. */
struct scene_text {
	struct text_layout **layouts;
	uint32_t nlayouts;
	cairo_glyph_t *glyphs;
	uint32_t *first;	/* glyphs of layout k: glyphs[first[k] .. first[k + 1]) */
	uint32_t nglyphs;
	double layout_ms;	/* the median time making every layout */
};

static int read_font(struct rig *r)
{
	const char *why = NULL;
	char *path = NULL;
	FILE *f;
	long len;
	int err = text_font_match(r->engine, FONT, &path, &r->font_index, &why);

	if (err) {
		fprintf(stderr, "bench: text: no font %s: %s\n", FONT, why ? why : "");
		return err;
	}
	f = fopen(path, "rb");
	free(path);
	if (!f)
		return -errno;
	err = -EIO;
	if (fseek(f, 0, SEEK_END) || (len = ftell(f)) <= 0 || fseek(f, 0, SEEK_SET))
		goto out;
	r->font_len = (size_t)len;
	r->font_bytes = malloc(r->font_len);
	if (r->font_bytes && fread(r->font_bytes, 1, r->font_len, f) == r->font_len)
		err = 0;
out:
	fclose(f);
	return err;
}

static const cairo_user_data_key_t face_key;

static void done_face(void *face)
{
	FT_Done_Face(face);
}

/* cairo's font face over a new FT_Face of the font's bytes, unhinted. */
static cairo_font_face_t *cairo_face(struct rig *r)
{
	cairo_font_face_t *ff;
	FT_Face face;

	if (FT_New_Memory_Face(r->ft, r->font_bytes, (FT_Long)r->font_len, (FT_Long)r->font_index,
			       &face))
		return NULL;
	ff = cairo_ft_font_face_create_for_ft_face(face, FT_LOAD_NO_HINTING);
	if (cairo_font_face_status(ff) ||
	    cairo_font_face_set_user_data(ff, &face_key, face, done_face)) {
		cairo_font_face_destroy(ff);
		FT_Done_Face(face);
		return NULL;
	}
	return ff;
}

static void set_colour(cairo_t *cr, uint32_t argb)
{
	cairo_set_source_rgba(cr, (argb >> 16 & 255) / 255.0, (argb >> 8 & 255) / 255.0,
			      (argb & 255) / 255.0, (argb >> 24) / 255.0);
}

static cairo_t *cairo_over(struct raster_surface *s)
{
	cairo_surface_t *cs = cairo_image_surface_create_for_data(
		(unsigned char *)s->pixels, CAIRO_FORMAT_ARGB32, s->width, s->height, s->stride * 4);
	cairo_t *cr = cairo_create(cs);

	cairo_surface_destroy(cs);
	if (cairo_status(cr)) {
		cairo_destroy(cr);
		return NULL;
	}
	return cr;
}

static int rig_init(struct rig *r, const struct bench_opts *o)
{
	const char *why = NULL;
	int err;

	*r = (struct rig){.reps = o->reps < 5 ? 5 : o->reps > MAX_REPS ? MAX_REPS : o->reps,
			  .style = raster_style_default()};
	r->style.color = ARGB;
	if (canvas_init(&r->ours, WIDTH, HEIGHT) || canvas_init(&r->theirs, WIDTH, HEIGHT))
		return -ENOMEM;
	r->ctx = raster_ctx_create();
	r->engine = text_engine_create(TEXT_CACHE_DEFAULT);
	r->cr = cairo_over(&r->theirs);
	r->options = cairo_font_options_create();
	if (!r->ctx || !r->engine || !r->cr || cairo_font_options_status(r->options) ||
	    FT_Init_FreeType(&r->ft))
		return -ENOMEM;
	cairo_font_options_set_antialias(r->options, CAIRO_ANTIALIAS_GRAY);
	cairo_font_options_set_hint_style(r->options, CAIRO_HINT_STYLE_NONE);
	cairo_font_options_set_hint_metrics(r->options, CAIRO_HINT_METRICS_OFF);
	cairo_set_font_options(r->cr, r->options);
	set_colour(r->cr, ARGB);
	err = read_font(r);
	if (err)
		return err;
	r->font.ours = text_font_open(r->engine, r->font_bytes, r->font_len, r->font_index, NULL,
				      NULL, &err, &why);
	if (!r->font.ours) {
		fprintf(stderr, "bench: text: %s\n", why ? why : "font");
		return err;
	}
	r->font.theirs = cairo_face(r);
	return r->font.theirs ? 0 : -ENOMEM;
}

static void rig_finish(struct rig *r)
{
	if (r->cr)
		cairo_destroy(r->cr);
	if (r->font.theirs)
		cairo_font_face_destroy(r->font.theirs);
	if (r->options)
		cairo_font_options_destroy(r->options);
	/* The scaled fonts cairo holds over, and with them the FT_Faces, before FreeType. */
	cairo_debug_reset_static_data();
	if (r->ft)
		FT_Done_FreeType(r->ft);
	text_font_destroy(r->font.ours);
	text_engine_destroy(r->engine);
	raster_ctx_destroy(r->ctx);
	free(r->font_bytes);
	canvas_finish(&r->theirs);
	canvas_finish(&r->ours);
}

static void scene_free(struct scene_text *sc)
{
	for (uint32_t k = 0; k < sc->nlayouts && sc->layouts; k++)
		text_layout_destroy(sc->layouts[k]);
	free(sc->layouts);
	free(sc->glyphs);
	free(sc->first);
	*sc = (struct scene_text){0};
}

static int layout(struct rig *r, const struct text_params *p, const char *s, size_t len,
		  struct text_layout **out)
{
	const char *why = NULL;
	int err = text_layout_make(r->engine, p, s, len, out, &why);

	if (err)
		fprintf(stderr, "bench: text: layout: %s\n", why ? why : strerror(-err));
	return err;
}

/* Every layout's glyphs as cairo_glyph_t, in the layouts' order. */
static int collect_glyphs(struct scene_text *sc)
{
	uint32_t n = 0;

	sc->first = malloc(sizeof(*sc->first) * (sc->nlayouts + 1));
	if (!sc->first)
		return -ENOMEM;
	for (uint32_t k = 0; k < sc->nlayouts; k++) {
		sc->first[k] = n;
		n += text_layout_glyphs(sc->layouts[k]);
	}
	sc->first[sc->nlayouts] = n;
	sc->nglyphs = n;
	sc->glyphs = malloc(sizeof(*sc->glyphs) * (n ? n : 1));
	if (!sc->glyphs)
		return -ENOMEM;
	for (uint32_t k = 0; k < sc->nlayouts; k++)
		for (uint32_t i = sc->first[k]; i < sc->first[k + 1]; i++) {
			struct text_glyph g = text_layout_glyph(sc->layouts[k], i - sc->first[k]);

			sc->glyphs[i] = (cairo_glyph_t){g.id, g.x, g.y};
		}
	return 0;
}

/*
 * The page's lines: text (the paragraph repeated) laid out as one line,
 * broken at the last space before the pen passes the page's width, as
 * many lines as the page's height holds. starts[k], ends[k] are byte
 * offsets of line k in text; its baseline is returned in baseline[k].
 */
static int break_lines(struct rig *r, const char *text, size_t len, uint32_t *starts,
		       uint32_t *ends, double *baseline, uint32_t *nlines)
{
	struct text_params p = text_params_default(r->font.ours);
	struct text_layout *all;
	struct text_extents ext;
	double width = WIDTH - 2 * PAGE_MARGIN, x0 = 0, step;
	uint32_t start = 0, space = 0, space_i = 0, n, k = 0, max;
	bool open = false;
	int err;

	p.size = PAGE_SIZE;
	err = layout(r, &p, text, len, &all);
	if (err)
		return err;
	text_layout_extents(all, &ext);
	step = ceil(ext.ascent + ext.descent + ext.line_gap);
	max = (uint32_t)((HEIGHT - 2 * PAGE_MARGIN - ext.ascent - ext.descent) / step) + 1;
	max = max > PAGE_MAX_LINES ? PAGE_MAX_LINES : max;
	n = text_layout_glyphs(all);
	for (uint32_t i = 0; i < n && k < max; i++) {
		struct text_glyph g = text_layout_glyph(all, i);

		if (g.cluster < start)
			continue;
		if (!open)
			x0 = g.x, open = true;
		if (text[g.cluster] == ' ')
			space = g.cluster, space_i = i;
		if (g.x + g.advance_x - x0 <= width || space <= start)
			continue;
		starts[k] = start, ends[k] = space;
		baseline[k] = PAGE_MARGIN + ceil(ext.ascent) + k * step;
		k++;
		start = space + 1, i = space_i, open = false;
	}
	text_layout_destroy(all);
	*nlines = k;
	return k == max ? 0 : -EINVAL;
}

/* The paragraph repeated until it fills more than a page. */
static char *page_text(size_t *len)
{
	size_t plen = strlen(paragraph), copies = 48000 / (plen + 1) + 1;
	char *t = malloc(copies * (plen + 1));

	if (!t)
		return NULL;
	for (size_t c = 0; c < copies; c++) {
		memcpy(t + c * (plen + 1), paragraph, plen);
		t[c * (plen + 1) + plen] = ' ';
	}
	*len = copies * (plen + 1) - 1;
	return t;
}

static int make_page(struct rig *r, struct scene_text *sc)
{
	uint32_t starts[PAGE_MAX_LINES], ends[PAGE_MAX_LINES], nlines = 0;
	double baseline[PAGE_MAX_LINES], ms[MAX_REPS];
	struct text_params p = text_params_default(r->font.ours);
	size_t len;
	char *text = page_text(&len);
	int err;

	if (!text)
		return -ENOMEM;
	err = break_lines(r, text, len, starts, ends, baseline, &nlines);
	sc->layouts = calloc(nlines, sizeof(*sc->layouts));
	if (!err && !sc->layouts)
		err = -ENOMEM;
	p.size = PAGE_SIZE;
	p.x = PAGE_MARGIN;
	/* Every repetition lays the page out again; the last one's layouts are kept. */
	for (unsigned rep = 0; rep < r->reps && !err; rep++) {
		double t0;

		for (uint32_t k = 0; k < sc->nlayouts; k++)
			text_layout_destroy(sc->layouts[k]);
		sc->nlayouts = 0;
		t0 = timing_now_ms();
		for (uint32_t k = 0; k < nlines && !err; k++) {
			p.y = baseline[k];
			err = layout(r, &p, text + starts[k], ends[k] - starts[k], &sc->layouts[k]);
			sc->nlayouts += !err;
		}
		ms[rep] = timing_now_ms() - t0;
	}
	free(text);
	if (err)
		return err;
	sc->layout_ms = timing_median(ms, r->reps);
	return collect_glyphs(sc);
}

/* The characters of the paragraph but its spaces, one a layout, at sizes 200 + i/1000 px. */
static int make_big(struct rig *r, struct scene_text *sc)
{
	struct text_params p = text_params_default(r->font.ours);
	double cw = (double)WIDTH / BIG_COLS, ch = (double)HEIGHT / BIG_ROWS, ms[MAX_REPS];
	int err = 0;

	sc->layouts = calloc(BIG_GLYPHS, sizeof(*sc->layouts));
	if (!sc->layouts)
		return -ENOMEM;
	for (unsigned rep = 0; rep < r->reps && !err; rep++) {
		size_t c = 0;
		double t0;

		for (uint32_t k = 0; k < sc->nlayouts; k++)
			text_layout_destroy(sc->layouts[k]);
		sc->nlayouts = 0;
		t0 = timing_now_ms();
		for (uint32_t i = 0; i < BIG_GLYPHS && !err; i++, c++) {
			uint32_t cell = i % (BIG_COLS * BIG_ROWS);

			while (paragraph[c % (sizeof(paragraph) - 1)] == ' ')
				c++;
			p.size = BIG_SIZE + i / 1000.0;
			p.x = floor(cell % BIG_COLS * cw + 4);
			p.y = floor(cell / BIG_COLS * ch + 0.8 * ch);
			err = layout(r, &p, &paragraph[c % (sizeof(paragraph) - 1)], 1,
				     &sc->layouts[i]);
			sc->nlayouts += !err;
		}
		ms[rep] = timing_now_ms() - t0;
	}
	if (err)
		return err;
	sc->layout_ms = timing_median(ms, r->reps);
	return collect_glyphs(sc);
}

static int draw_ours(struct rig *r, const struct scene_text *sc, uint32_t from, uint32_t to)
{
	for (uint32_t k = from; k < to; k++) {
		uint32_t next = 0;
		int err = text_draw(r->engine, r->ctx, &r->ours, sc->layouts[k], &r->style, &next,
				    UINT64_MAX);

		if (err)
			return err;
	}
	return 0;
}

/* Layouts [from, to) of sc, layout k at the size of sf[k], or sf[0] for all when one. */
static void draw_theirs(struct rig *r, const struct scene_text *sc, uint32_t from, uint32_t to,
			cairo_scaled_font_t *const *sf, bool one)
{
	cairo_surface_mark_dirty(cairo_get_target(r->cr));
	for (uint32_t k = from; k < to; k++) {
		cairo_set_scaled_font(r->cr, sf[one ? 0 : k]);
		cairo_show_glyphs(r->cr, sc->glyphs + sc->first[k], (int)(sc->first[k + 1] - sc->first[k]));
	}
	cairo_surface_flush(cairo_get_target(r->cr));
}

static cairo_scaled_font_t *scaled_font(struct rig *r, cairo_font_face_t *ff, double size)
{
	cairo_matrix_t fm, ctm;

	cairo_matrix_init_scale(&fm, size, size);
	cairo_matrix_init_identity(&ctm);
	return cairo_scaled_font_create(ff, &fm, &ctm, r->options);
}

static uint64_t ink(const struct raster_surface *s)
{
	uint64_t sum = 0;

	for (int32_t y = 0; y < s->height; y++)
		for (int32_t x = 0; x < s->width; x++)
			sum += s->pixels[(size_t)y * s->stride + x] >> 24;
	return sum;
}

static void print_picture(const struct rig *r, const char *scene, uint32_t glyphs)
{
	double max, mean = canvas_diff(&r->ours, &r->theirs, &max);
	uint64_t a = ink(&r->ours), b = ink(&r->theirs);

	printf("text picture scene=%s glyphs=%u mean_diff=%.4f max_diff=%.0f ink=%.0f "
	       "cairo_ink=%.0f ink_ratio=%.4f\n",
	       scene, glyphs, mean, max, a / 255.0, b / 255.0, b ? (double)a / (double)b : 0.0);
}

static void print_bench(const char *name, const struct scene_text *sc, double ms, double cairo_ms,
			double size, double target, const char *extra)
{
	double ratio = cairo_ms / ms;

	printf("text split scene=%s layout_ms=%.3f draw_ms=%.3f layout_ns_per_glyph=%.1f "
	       "draw_ns_per_glyph=%.1f ratio_with_layout=%.2f\n",
	       name + 5, sc->layout_ms, ms, sc->layout_ms * 1e6 / sc->nglyphs,
	       ms * 1e6 / sc->nglyphs, cairo_ms / (ms + sc->layout_ms));
	printf("bench %s font=\"%s\" size=%g glyphs=%u%s ms=%.3f cairo_ms=%.3f "
	       "glyphs_per_s=%.0f cairo_glyphs_per_s=%.0f ratio=%.2f target=ratio>=%.1f pass=%s\n",
	       name, FONT, size, sc->nglyphs, extra, ms, cairo_ms, sc->nglyphs / ms * 1e3,
	       sc->nglyphs / cairo_ms * 1e3, ratio, target, ratio >= target ? "yes" : "no");
}

/* The page's other operators, each against cairo's of the same formula. */
static const struct {
	enum raster_blend op;
	cairo_operator_t theirs;
	const char *name;
} page_ops[] = {
	{RASTER_BLEND_SRC, CAIRO_OPERATOR_SOURCE, "src"},
	{RASTER_BLEND_ADD, CAIRO_OPERATOR_ADD, "add"},
	{RASTER_BLEND_MULTIPLY, CAIRO_OPERATOR_MULTIPLY, "multiply"},
	{RASTER_BLEND_SCREEN, CAIRO_OPERATOR_SCREEN, "screen"},
	{RASTER_BLEND_DST_OUT, CAIRO_OPERATOR_DEST_OUT, "dst_out"},
};

/* The cached page drawn under each of page_ops, both sides onto a cleared surface a repetition. */
static int bench_page_ops(struct rig *r, const struct scene_text *sc, cairo_scaled_font_t *sf)
{
	double ours[MAX_REPS], theirs[MAX_REPS], t0;
	int err = 0;

	for (size_t k = 0; k < sizeof(page_ops) / sizeof(page_ops[0]) && !err; k++) {
		r->style.blend = page_ops[k].op;
		cairo_set_operator(r->cr, page_ops[k].theirs);
		for (unsigned rep = 0; rep < r->reps && !err; rep++) {
			canvas_zero(&r->ours);
			t0 = timing_now_ms();
			err = draw_ours(r, sc, 0, sc->nlayouts);
			ours[rep] = timing_now_ms() - t0;
			canvas_zero(&r->theirs);
			t0 = timing_now_ms();
			draw_theirs(r, sc, 0, sc->nlayouts, &sf, true);
			theirs[rep] = timing_now_ms() - t0;
		}
		double ms = timing_median(ours, r->reps), cairo_ms = timing_median(theirs, r->reps);

		if (!err)
			printf("text op scene=cached op=%s glyphs=%u ms=%.3f cairo_ms=%.3f ratio=%.2f\n",
			       page_ops[k].name, sc->nglyphs, ms, cairo_ms, cairo_ms / ms);
	}
	r->style.blend = RASTER_BLEND_SRC_OVER;
	cairo_set_operator(r->cr, CAIRO_OPERATOR_OVER);
	return err;
}

static int bench_page(struct rig *r)
{
	struct scene_text sc = {0};
	double ours[MAX_REPS], theirs[MAX_REPS], t0;
	cairo_scaled_font_t *sf = NULL;
	int err = make_page(r, &sc);

	if (!err) {
		sf = scaled_font(r, r->font.theirs, PAGE_SIZE);
		err = cairo_scaled_font_status(sf) ? -ENOMEM : 0;
	}
	/* rep 0 warms both caches, untimed. */
	for (unsigned rep = 0; rep <= r->reps && !err; rep++) {
		canvas_zero(&r->ours);
		t0 = timing_now_ms();
		err = draw_ours(r, &sc, 0, sc.nlayouts);
		ours[rep ? rep - 1 : 0] = timing_now_ms() - t0;
		canvas_zero(&r->theirs);
		t0 = timing_now_ms();
		draw_theirs(r, &sc, 0, sc.nlayouts, &sf, true);
		theirs[rep ? rep - 1 : 0] = timing_now_ms() - t0;
	}
	if (!err) {
		char extra[64];

		snprintf(extra, sizeof(extra), " lines=%u", sc.nlayouts);
		print_bench("text-cached", &sc, timing_median(ours, r->reps),
			    timing_median(theirs, r->reps), PAGE_SIZE, 2, extra);
		print_picture(r, "cached", sc.nglyphs);
		err = bench_page_ops(r, &sc, sf);
	}
	cairo_scaled_font_destroy(sf);
	scene_free(&sc);
	return err;
}

/* A new cairo font face and its scaled fonts, one for each glyph's size. */
static int big_fonts(struct rig *r, cairo_font_face_t **ff, cairo_scaled_font_t **sf)
{
	int err = 0;

	*ff = cairo_face(r);
	if (!*ff)
		return -ENOMEM;
	for (uint32_t i = 0; i < BIG_GLYPHS; i++) {
		sf[i] = scaled_font(r, *ff, BIG_SIZE + i / 1000.0);
		err = cairo_scaled_font_status(sf[i]) ? -ENOMEM : err;
	}
	return err;
}

static void big_fonts_free(cairo_font_face_t *ff, cairo_scaled_font_t **sf)
{
	for (uint32_t i = 0; i < BIG_GLYPHS; i++) {
		cairo_scaled_font_destroy(sf[i]);
		sf[i] = NULL;
	}
	cairo_font_face_destroy(ff);
}

static int bench_big(struct rig *r)
{
	static cairo_scaled_font_t *sf[BIG_GLYPHS];
	struct scene_text sc = {0};
	double ours[MAX_REPS], theirs[MAX_REPS], t0;
	uint64_t misses = 0;
	cairo_font_face_t *ff;
	int err = make_big(r, &sc);

	for (unsigned rep = 0; rep < r->reps && !err; rep++) {
		uint64_t m0;

		text_cache_clear(r->engine);
		err = big_fonts(r, &ff, sf);
		canvas_zero(&r->ours);
		m0 = text_cache_misses(r->engine);
		t0 = timing_now_ms();
		err = err ? err : draw_ours(r, &sc, 0, sc.nlayouts);
		ours[rep] = timing_now_ms() - t0;
		misses += text_cache_misses(r->engine) - m0;
		canvas_zero(&r->theirs);
		t0 = timing_now_ms();
		if (!err)
			draw_theirs(r, &sc, 0, sc.nlayouts, sf, false);
		theirs[rep] = timing_now_ms() - t0;
		/* The pictures: one glyph a cell, drawn alone, untimed. */
		if (!err && rep == r->reps - 1) {
			canvas_zero(&r->ours);
			canvas_zero(&r->theirs);
			err = draw_ours(r, &sc, 0, BIG_COLS * BIG_ROWS);
			draw_theirs(r, &sc, 0, BIG_COLS * BIG_ROWS, sf, false);
		}
		big_fonts_free(ff, sf);
	}
	if (!err) {
		char extra[64];

		snprintf(extra, sizeof(extra), " misses_per_rep=%.0f", (double)misses / r->reps);
		print_bench("text-uncached", &sc, timing_median(ours, r->reps),
			    timing_median(theirs, r->reps), BIG_SIZE, 3, extra);
		print_picture(r, "uncached", BIG_COLS * BIG_ROWS);
	}
	scene_free(&sc);
	return err;
}

int bench_text(const struct bench_opts *o)
{
	struct rig r;
	int err = rig_init(&r, o);

	if (!err) {
		printf("# text: %ux%u, %s, cairo %s through cairo-ft, ms = median CPU ms of %u "
		       "repetitions, ratio = cairo_ms / ms\n",
		       WIDTH, HEIGHT, FONT, cairo_version_string(), r.reps);
		err = bench_page(&r);
	}
	if (!err)
		err = bench_big(&r);
	rig_finish(&r);
	return err;
}
