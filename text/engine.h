/* SPDX-License-Identifier: MIT */
/*
 * The text engine's internals, shared by text/'s own files: the engine,
 * fonts and their outlines, the glyph cache, layouts.
 */
#ifndef TEXT_ENGINE_H
#define TEXT_ENGINE_H

#include <ft2build.h>
#include FT_FREETYPE_H
#include <fontconfig/fontconfig.h>
#include <hb.h>
#include <stdbool.h>

#include "text.h"

/*
 * A glyph's outline as a raster path: in font units, y up (unhinted), or in
 * pixels at its size, y up (hinted). ops and pts follow the struct in one
 * allocation.
 */
struct outline {
	struct raster_path path;
	struct raster_point lo, hi;	/* the points' box (every curve lies in it) */
};

/* The glyph cache's key: a glyph of a font at a size, matrix, hinting and quarter position. */
struct glyph_key {
	uint32_t font;		/* the font's serial */
	uint32_t glyph;
	double size;
	double m[4];
	uint8_t hinting;
	uint8_t qx, qy;		/* the origin's fraction in quarter pixels, 0 .. 3 */
};

/* A cached coverage mask: its pixel (0, 0) lands on the origin's whole pixel plus (x0, y0). */
struct glyph_entry {
	struct glyph_entry *next;	/* in its bucket */
	struct glyph_entry *newer, *older;
	struct glyph_key key;
	uint64_t hash;
	int32_t x0, y0, w, h;
	uint8_t a[];
};

/* Size classes of entries' memory: four a doubling, from 64 bytes up. */
#define CACHE_CLASSES (4 * 58)

/*
 * Masks by key in chained buckets, most recently used first on a list;
 * the memory of entries let go kept by size class for the masks to come
 * (reused without the kernel's page faults on fresh memory); bytes and
 * spare bytes at most max together.
 */
struct glyph_cache {
	struct glyph_entry **buckets;
	uint32_t nbuckets;	/* a power of two, or 0 */
	uint32_t count;
	size_t bytes, max;
	struct glyph_entry *newest, *oldest;
	struct glyph_entry *spare[CACHE_CLASSES];	/* chained by next */
	size_t spare_bytes;
	uint64_t hits, misses;
};

struct text_engine {
	FT_Library ft;
	FT_Memory memory;
	size_t ft_bytes;	/* what FreeType holds now, through memory */
	FcConfig *fc;		/* NULL until the first pattern */
	struct glyph_cache cache;
	uint32_t serial;	/* the last font's */
	/* an outline a font does not keep, until the next one */
	struct outline outline;
	/* a hinted (or not kept) outline's points, grown as needed */
	struct raster_point *pts;
	uint8_t *ops;
	uint32_t pts_cap, ops_cap;
	/* the flattening of the glyph filled now or text_glyph_path's (flatten.c), grown as needed */
	struct raster_point *flat_pts;
	uint32_t *flat_counts;
	uint32_t flat_pts_cap, flat_counts_cap;
};

struct text_font {
	struct text_engine *e;
	uint32_t serial;
	FT_Face face;
	hb_font_t *hb;
	void (*release)(void *arg);
	void *arg;
	double upem;
	double ascender, descender, height;	/* font units, descender negative */
	uint32_t glyph_count;
	struct outline **outlines;	/* unhinted, by glyph, loaded at first use */
	size_t kept, keep;		/* bytes of outlines kept, and the most it keeps */
	uint64_t bytes;			/* besides the font's bytes */
};

/* One glyph of a layout: where it goes, where text_draw puts it and what that takes. */
struct layout_glyph {
	uint32_t id, cluster;
	bool fallback;
	double x, y;		/* its origin, after the matrix */
	double adv_x, adv_y;	/* before the matrix */
	int64_t qx, qy;		/* the origin rounded to quarter pixels, in quarters */
	/* the ink's whole pixels relative to the origin's, (qx >> 2, qy >> 2); empty: no ink */
	struct raster_rect mask;
	uint32_t segments, length;	/* of its outline flattened, rounded up (outline_work) */
	uint64_t hash;			/* of its cache key (layout_key) */
};

struct text_layout {
	struct text_engine *e;
	const struct text_font *font, *fallback;
	double size, m[4];
	enum text_hinting hinting;
	struct text_extents ext;
	uint32_t count;
	struct layout_glyph *glyphs;
};

/* engine.c: FreeType's allocations counted into e->ft_bytes. */

/* font.c */
/*
 * The unhinted outline of glyph id (< glyph_count), loaded at first use
 * and kept while the font's bound allows, else in e's scratch until its
 * next use; NULL and -errno in *err.
 */
const struct outline *font_outline(struct text_font *f, uint32_t id, int *err);
/*
 * The outline of id hinted at size (light autohinting), in pixels, y up,
 * in e's scratch until the next use of it. 0, -EINVAL, -ENOMEM.
 */
int font_outline_hinted(struct text_font *f, uint32_t id, double size, struct outline *out);

/* outline.c */
/* The affine map from an outline's units to the surface: scale s, y flipped, matrix m, origin (x, y). */
struct raster_affine outline_map(double s, const double m[4], double x, double y);
/* Point p of an outline mapped by a. */
static inline struct raster_point outline_point(const struct raster_affine *a, struct raster_point p)
{
	return (struct raster_point){a->xx * p.x + a->xy * p.y + a->x0,
				     a->yx * p.x + a->yy * p.y + a->y0};
}
/* The exact box of o's curves mapped by a: false when o has no ink. */
bool outline_box(const struct outline *o, const struct raster_affine *a, double box[4]);
/*
 * What filling o mapped by a takes: the segments raster_path_flatten cuts
 * it into, and its length in px along its control polygon (at least the
 * cells its edges cross).
 */
void outline_work(const struct outline *o, const struct raster_affine *a, double *segments,
		  double *length);
/* Grow e's scratch to hold nops ops and npts points: 0 or -ENOMEM. */
int engine_scratch(struct text_engine *e, uint32_t nops, uint32_t npts);
/* Grow e's flattening scratch to hold npts points and ncontours counts (doubling): 0 or -ENOMEM. */
int engine_flat_scratch(struct text_engine *e, uint32_t npts, uint32_t ncontours);

/* flatten.c */
/* An outline flattened: contours as raster_fill_polygon takes them. */
struct glyph_poly {
	const struct raster_point *pts;
	const uint32_t *counts;
	uint32_t ncontours, npts;
};
/*
 * o mapped by a, its quadratics cut into chords that straddle them within
 * RASTER_PATH_TOLERANCE (fewer than raster_path_flatten makes), into *out
 * in e's flattening scratch (until its next use): what text_draw fills.
 * 1 when o has cubics (left to raster_path_flatten, nothing made), 0,
 * -EINVAL (o not begun by a move), -ENOMEM, -E2BIG (past
 * RASTER_PATH_MAX_POINTS).
 */
int outline_flatten(struct text_engine *e, const struct outline *o, const struct raster_affine *a,
		    struct glyph_poly *out);

/* cache.c */
void cache_init(struct glyph_cache *c, size_t max);
void cache_fini(struct glyph_cache *c);
void cache_clear(struct glyph_cache *c);
uint64_t cache_hash(const struct glyph_key *k);
/* g found and used: counted as a hit and made the most recent. */
void cache_touch(struct glyph_cache *c, struct glyph_entry *g);
/* The entry of k, or NULL, without touching the order or the counters. */
const struct glyph_entry *cache_peek(const struct glyph_cache *c, const struct glyph_key *k,
				     uint64_t hash);
/* Bytes an entry of w x h pixels counts: its size class's. */
size_t cache_entry_bytes(int32_t w, int32_t h);
/*
 * A new entry of w x h for k, its pixels for the caller to write, inserted
 * as most recent after the least recent ones are let go to make room;
 * NULL when it cannot be held (too large for the bound, or no memory).
 */
struct glyph_entry *cache_insert(struct glyph_cache *c, const struct glyph_key *k, uint64_t hash,
				 int32_t x0, int32_t y0, int32_t w, int32_t h);
/* Let entry g go (its memory kept as a spare). */
void cache_remove(struct glyph_cache *c, struct glyph_entry *g);
/* Let go every entry of font serial. */
void cache_drop_font(struct glyph_cache *c, uint32_t font);

/* layout.c */
/* The cache key of l's glyph g. */
void layout_key(const struct text_layout *l, const struct layout_glyph *g, struct glyph_key *k);
/* 0 when size and m are finite and size > 0 is at most TEXT_MAX_SIZE after m, else -EINVAL and *why. */
int layout_check_size(double size, const double m[4], const char **why);

/* shape.c */
/*
 * Shape utf8 by p into glyphs in visual order (ids, clusters, fallback,
 * advances and offsets in font units of their face, y up). *glyphs is
 * malloc'd, *count its length. 0, -EILSEQ, -ENOMEM.
 */
struct shaped_glyph {
	uint32_t id, cluster;
	bool fallback;
	int32_t adv_x, adv_y, off_x, off_y;
};
int shape_text(const struct text_params *p, const char *utf8, size_t len,
	       struct shaped_glyph **glyphs, uint32_t *count, bool *rtl, const char **why);

#endif
