/* SPDX-License-Identifier: MIT */
/*
 * rasterd's text: fonts read by FreeType, UTF-8 shaped by HarfBuzz, glyph
 * outlines filled by the rasterizer's exact antialiasing (raster.h,
 * raster_path_coverage) and kept as coverage masks in a bounded cache.
 *
 * One struct text_engine per thread that draws text (the daemon has one):
 * FreeType's library, fontconfig's configuration (loaded at the first
 * pattern lookup) and the glyph cache. No other I/O: the caller reads a
 * font's bytes (a file, a client's memfd) and hands them over.
 *
 * Coordinates are the rasterizer's: pixels, y down. A line of text is laid
 * out on its baseline from an origin, then mapped by the caller's matrix
 * about that origin (a rotated label), then drawn.
 *
 * Errors are negative errnos with a static text in *why (for a client's
 * ERROR; NULL when there is nothing to add): -EINVAL a bad value, -EILSEQ
 * invalid UTF-8 (text_utf8_invalid names the byte offset), -E2BIG over a
 * TEXT_MAX_*, -ENOMEM, -ENOENT no font matches.
 */
#ifndef TEXT_H
#define TEXT_H

#include <stddef.h>
#include <stdint.h>

#include "raster.h"

/* Bytes of UTF-8 in one layout. */
#define TEXT_MAX_BYTES (64u << 10)
/*
 * The largest em size in pixels, after the matrix (its larger singular
 * value times size): a glyph's outline then spans at most a few times
 * this, its flattening a few thousand points a curve.
 */
#define TEXT_MAX_SIZE 4096.0
/* Bytes of a font file or buffer. */
#define TEXT_MAX_FONT_BYTES (64u << 20)
/* Default bound of the glyph cache, in bytes of masks and entries. */
#define TEXT_CACHE_DEFAULT (8u << 20)
/*
 * Glyphs whose mask would pass this many pixels are not cached: they are
 * filled straight onto the surface, which costs what the mask would.
 */
#define TEXT_CACHE_MAX_GLYPH_PIXELS (256u * 256u)

struct text_engine;
struct text_font;
struct text_layout;

/* An engine whose glyph cache holds at most cache_bytes; NULL and errno on failure. */
struct text_engine *text_engine_create(size_t cache_bytes);
void text_engine_destroy(struct text_engine *e); /* NULL-safe; after every font and layout */

/*
 * Bytes the glyph cache holds now (its masks, and the memory of masks let
 * go that it keeps for the next ones), and the glyphs it holds.
 */
size_t text_cache_bytes(const struct text_engine *e);
uint32_t text_cache_glyphs(const struct text_engine *e);
/* Counters since creation: masks found in the cache, masks made. */
uint64_t text_cache_hits(const struct text_engine *e);
uint64_t text_cache_misses(const struct text_engine *e);
/* Empty the cache of masks (benchmarks, tests); it keeps their memory for the next ones. */
void text_cache_clear(struct text_engine *e);

/*
 * The font file and face index fontconfig gives for pattern ("DejaVu
 * Sans:bold", "monospace", "Noto Sans Arabic"): its path, malloc'd, in
 * *path. -ENOENT when fontconfig finds no font file at all, -EINVAL for a
 * pattern it cannot parse. Loads fontconfig's configuration at the first
 * call (tens of ms with warm caches).
 */
int text_font_match(struct text_engine *e, const char *pattern, char **path, uint32_t *index,
		    const char **why);

/*
 * A face of the font in bytes[0 .. len) (TrueType, OpenType, CFF,
 * collections: index is the face in it). The bytes stay the caller's
 * until release(arg) is called, when the font is destroyed (release may be
 * NULL); they must not change meanwhile (HarfBuzz checks a table once and
 * then trusts it). On failure release is not called. Fonts without
 * outlines (bitmap-only) are -EINVAL.
 */
struct text_font *text_font_open(struct text_engine *e, const uint8_t *bytes, size_t len,
				 uint32_t index, void (*release)(void *arg), void *arg,
				 int *err, const char **why);

/* Destroy a font, its cached glyphs first; NULL-safe. Layouts made with it must be gone. */
void text_font_destroy(struct text_font *f);

/*
 * Bytes the font holds beyond its font bytes (FreeType's face, HarfBuzz's
 * font, tables, the unhinted outlines it keeps): it grows as glyphs are
 * first laid out or drawn, by at most max(4 MiB, twice the font's bytes)
 * past what it was when opened.
 */
uint64_t text_font_bytes(const struct text_font *f);

/* The family and style names ("DejaVu Sans", "Bold"), never NULL. */
const char *text_font_family(const struct text_font *f);
const char *text_font_style(const struct text_font *f);
uint32_t text_font_glyph_count(const struct text_font *f);

enum text_align {
	TEXT_ALIGN_START,	/* the origin at the line's start: left of LTR, right of RTL */
	TEXT_ALIGN_CENTER,
	TEXT_ALIGN_END,
	TEXT_ALIGN_LEFT,
	TEXT_ALIGN_RIGHT,
	TEXT_ALIGN_COUNT
};

enum text_baseline {
	TEXT_BASELINE_ALPHABETIC,	/* origin on the baseline */
	TEXT_BASELINE_TOP,		/* origin at the ascent above it */
	TEXT_BASELINE_MIDDLE,		/* halfway between ascent and descent */
	TEXT_BASELINE_BOTTOM,		/* at the descent below it */
	TEXT_BASELINE_COUNT
};

enum text_direction {
	TEXT_DIR_AUTO,	/* from the first character with a strong direction */
	TEXT_DIR_LTR,
	TEXT_DIR_RTL,
	TEXT_DIR_COUNT
};

enum text_hinting {
	TEXT_HINT_NONE,		/* unhinted outlines at fractional positions (the default) */
	TEXT_HINT_LIGHT,	/* FreeType's light autohinter: vertical snapping only */
	TEXT_HINT_COUNT
};

/*
 * How a line is laid out. It is shaped in runs of one script and
 * direction: characters of the common and inherited scripts (spaces,
 * digits, punctuation, combining marks) join the run before them. The
 * paragraph direction is dir (AUTO: the first strong run's); runs of the
 * other direction are placed in reverse order among themselves (one level
 * of embedding: no numbers within right-to-left text reordered, no
 * explicit embeddings). Glyphs the font lacks (glyph 0) are shaped again
 * with fallback, when not NULL, cluster by cluster.
 */
struct text_params {
	const struct text_font *font;
	const struct text_font *fallback;	/* NULL: none */
	double size;		/* em size in px, > 0, at most TEXT_MAX_SIZE after m */
	double x, y;		/* the origin */
	double m[4];		/* xx xy yx yy about the origin; {1, 0, 0, 1} upright */
	enum text_align align;
	enum text_baseline baseline;
	enum text_direction dir;
	enum text_hinting hinting;
	const char *language;	/* BCP 47 ("ar", "hi"), NULL: none */
};

/* Upright, size 16 at (0, 0), start, alphabetic, auto, unhinted, no fallback. */
struct text_params text_params_default(const struct text_font *font);

/*
 * What a layout measures, in surface pixels after the matrix: the line's
 * advance (its width along the baseline, left to right before the matrix,
 * mapped: (m[0] w, m[2] w), for right-to-left lines too), the box of the
 * ink (the union of the glyphs' exact outline boxes where text_draw puts
 * them, origins rounded to 1/4 px: every pixel it sets meets the box;
 * empty, x0 > x1, when no glyph has ink), the font's ascent, descent and
 * line gap at size (before the matrix, positive up and down) and the
 * glyph count.
 */
struct text_extents {
	double advance_x, advance_y;
	double ink_x0, ink_y0, ink_x1, ink_y1;
	double ascent, descent, line_gap;
	uint32_t glyphs;
};

/*
 * Shape and place utf8[0 .. len) by p: at most TEXT_MAX_BYTES, no NUL
 * needed. Work and memory are linear in len: HarfBuzz places a mark by
 * looking back to its base, so a run of more than 30 combining marks is
 * shaped again from every 30th (as UAX #15's stream-safe text limits
 * them), the later ones as marks without a base; 30,000 marks on one base
 * lay out in about 20 ms. 0 and *out, or -EINVAL, -EILSEQ, -E2BIG, -ENOMEM.
 */
int text_layout_make(struct text_engine *e, const struct text_params *p, const char *utf8,
		     size_t len, struct text_layout **out, const char **why);
void text_layout_destroy(struct text_layout *l); /* NULL-safe */

/*
 * The byte offset of the first invalid sequence in utf8[0 .. len) (a stray
 * or missing continuation byte, an overlong form, a surrogate, past
 * U+10FFFF, cut short at the end), len when it is all valid: the offset a
 * -EILSEQ of text_layout_make is about (its *why is static).
 */
size_t text_utf8_invalid(const char *utf8, size_t len);

void text_layout_extents(const struct text_layout *l, struct text_extents *ext);
uint32_t text_layout_glyphs(const struct text_layout *l);
uint64_t text_layout_bytes(const struct text_layout *l);

/* One placed glyph: the face it comes from and where its origin lands. */
struct text_glyph {
	uint32_t id;		/* glyph index in its face */
	uint32_t cluster;	/* byte offset of its characters in the text */
	uint32_t fallback;	/* 1: from the fallback face */
	double x, y;		/* its origin on the surface, after the matrix */
	double advance_x, advance_y; /* HarfBuzz's advance, in px, before the matrix */
};

/* Glyph i (< text_layout_glyphs), in visual order, left to right before the matrix. */
struct text_glyph text_layout_glyph(const struct text_layout *l, uint32_t i);

/*
 * What drawing glyphs [from, to) of l onto a surface whose drawing box is
 * box and whose target is target (NULL: none) costs, in the daemon's cost
 * units (daemon/band.h: about a ns): a cached glyph the pixels of its mask
 * within box, a glyph to be rendered the cells its outline crosses and
 * the pixels of its box (clipped), and a glyph outside box almost
 * nothing; through a target each glyph within box its own target call
 * and, where the target replaces or intersects its mask, that mask zeroed
 * over box, as text_draw charges it. Of target only whether it writes a
 * mask and its operator are looked at (its buffers may not exist yet). It
 * looks at the cache, changes nothing.
 */
uint64_t text_draw_cost(struct text_engine *e, const struct text_layout *l, uint32_t from,
			uint32_t to, struct raster_rect box, const struct raster_target *target);

/*
 * Draw glyphs *next, *next + 1, ... of l onto s with style's colour, blend
 * and target (its aa mode and rule do not matter: glyphs are exact and
 * nonzero), until all are drawn or what they cost by text_draw_cost over
 * s's drawing box and target passes budget (one glyph at least); *next
 * then names the first glyph not drawn (text_layout_glyphs when done),
 * what each glyph costs seen as it comes (a mask made by one is cached
 * for those after it). Each glyph's origin is rounded to 1/4
 * px, its mask cached by (font, glyph, size, matrix, hinting, quarter
 * position); a glyph the cache does not hold is filled straight onto s at
 * the same position, with the same pixels. Masks are made in ctx's
 * scratch. 0, -EINVAL (nothing drawn), -ENOMEM, -E2BIG (ctx's limit): on
 * an error, the glyphs before *next are drawn.
 */
int text_draw(struct text_engine *e, struct raster_ctx *ctx, struct raster_surface *s,
	      const struct text_layout *l, const struct raster_style *style, uint32_t *next,
	      uint64_t budget);

/*
 * The outline of glyph id of f at size px and matrix m (xx xy yx yy),
 * origin at (x, y), hinted as hinting says, as a raster path held in the
 * engine until its next text_glyph_path or text_draw: what text_draw
 * fills (its curves flattened as text_draw flattens them). 0, -EINVAL,
 * -ENOMEM, -E2BIG.
 */
int text_glyph_path(struct text_engine *e, const struct text_font *f, uint32_t id, double size,
		    const double m[4], enum text_hinting hinting, double x, double y,
		    struct raster_path *path);

#endif
