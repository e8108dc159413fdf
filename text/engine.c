/* SPDX-License-Identifier: MIT */
/*
 * The engine: FreeType's library (its allocations counted, so that a font
 * knows what it holds), fontconfig's configuration (loaded at the first
 * pattern), the glyph cache and the scratch of outlines.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include FT_MODULE_H

/* Every FreeType block carries its size in front, so that frees are counted. */
union block_head {
	size_t size;
	max_align_t align;
};

static void *ft_alloc(FT_Memory m, long size)
{
	struct text_engine *e = m->user;
	union block_head *b = malloc(sizeof(*b) + (size_t)size);

	if (!b)
		return NULL;
	b->size = (size_t)size;
	e->ft_bytes += (size_t)size;
	return b + 1;
}

static void ft_free(FT_Memory m, void *p)
{
	struct text_engine *e = m->user;
	union block_head *b;

	if (!p)
		return;
	b = (union block_head *)p - 1;
	e->ft_bytes -= b->size;
	free(b);
}

static void *ft_realloc(FT_Memory m, long cur, long size, void *p)
{
	struct text_engine *e = m->user;
	union block_head *b = p ? (union block_head *)p - 1 : NULL;
	size_t old = b ? b->size : 0;
	union block_head *n;

	(void)cur;
	n = realloc(b, sizeof(*n) + (size_t)size);
	if (!n)
		return NULL;
	n->size = (size_t)size;
	e->ft_bytes += (size_t)size - old;
	return n + 1;
}

struct text_engine *text_engine_create(size_t cache_bytes)
{
	struct text_engine *e = calloc(1, sizeof(*e));

	if (!e)
		goto fail;
	e->memory = calloc(1, sizeof(*e->memory));
	if (!e->memory)
		goto fail_engine;
	*e->memory = (struct FT_MemoryRec_){.user = e, .alloc = ft_alloc, .free = ft_free,
					     .realloc = ft_realloc};
	if (FT_New_Library(e->memory, &e->ft))
		goto fail_memory;
	FT_Add_Default_Modules(e->ft);
	cache_init(&e->cache, cache_bytes);
	return e;

fail_memory:
	free(e->memory);
fail_engine:
	free(e);
fail:
	errno = ENOMEM;
	return NULL;
}

void text_engine_destroy(struct text_engine *e)
{
	if (!e)
		return;
	cache_fini(&e->cache);
	if (e->fc)
		FcConfigDestroy(e->fc);
	FT_Done_Library(e->ft);
	free(e->memory);
	free(e->pts);
	free(e->ops);
	free(e->flat_pts);
	free(e->flat_counts);
	free(e);
}

/* p, of *cap elements of size bytes, grown to hold n > *cap (doubling); NULL when out of memory. */
static void *grow(void *p, uint32_t *cap, uint32_t n, size_t size)
{
	uint64_t want = *cap ? *cap : 256;

	while (want < n)
		want *= 2;
	want = want > UINT32_MAX ? n : want;
	p = realloc(p, (size_t)want * size);
	if (p)
		*cap = (uint32_t)want;
	return p;
}

int engine_scratch(struct text_engine *e, uint32_t nops, uint32_t npts)
{
	void *p;

	if (nops > e->ops_cap) {
		p = grow(e->ops, &e->ops_cap, nops, 1);
		if (!p)
			return -ENOMEM;
		e->ops = p;
	}
	if (npts > e->pts_cap) {
		p = grow(e->pts, &e->pts_cap, npts, sizeof(*e->pts));
		if (!p)
			return -ENOMEM;
		e->pts = p;
	}
	return 0;
}

int engine_flat_scratch(struct text_engine *e, uint32_t npts, uint32_t ncontours)
{
	void *p;

	if (npts > e->flat_pts_cap) {
		p = grow(e->flat_pts, &e->flat_pts_cap, npts, sizeof(*e->flat_pts));
		if (!p)
			return -ENOMEM;
		e->flat_pts = p;
	}
	if (ncontours > e->flat_counts_cap) {
		p = grow(e->flat_counts, &e->flat_counts_cap, ncontours, sizeof(*e->flat_counts));
		if (!p)
			return -ENOMEM;
		e->flat_counts = p;
	}
	return 0;
}

size_t text_cache_bytes(const struct text_engine *e)
{
	return e->cache.bytes + e->cache.spare_bytes;
}

uint32_t text_cache_glyphs(const struct text_engine *e)
{
	return e->cache.count;
}

uint64_t text_cache_hits(const struct text_engine *e)
{
	return e->cache.hits;
}

uint64_t text_cache_misses(const struct text_engine *e)
{
	return e->cache.misses;
}

void text_cache_clear(struct text_engine *e)
{
	cache_clear(&e->cache);
}

int text_font_match(struct text_engine *e, const char *pattern, char **path, uint32_t *index,
		    const char **why)
{
	FcPattern *pat, *match;
	FcResult result;
	FcChar8 *file;
	int idx = 0, err = 0;

	*why = NULL;
	if (!e || !pattern || !path || !index) {
		*why = "no pattern";
		return -EINVAL;
	}
	if (!e->fc) {
		e->fc = FcInitLoadConfigAndFonts();
		if (!e->fc) {
			*why = "fontconfig's configuration cannot be loaded";
			return -ENOENT;
		}
	}
	pat = FcNameParse((const FcChar8 *)pattern);
	if (!pat) {
		*why = "fontconfig cannot parse the pattern";
		return -EINVAL;
	}
	if (!FcConfigSubstitute(e->fc, pat, FcMatchPattern)) {
		FcPatternDestroy(pat);
		return -ENOMEM;
	}
	FcDefaultSubstitute(pat);
	match = FcFontMatch(e->fc, pat, &result);
	FcPatternDestroy(pat);
	if (!match || FcPatternGetString(match, FC_FILE, 0, &file) != FcResultMatch) {
		*why = "no font matches the pattern";
		err = -ENOENT;
		goto out;
	}
	FcPatternGetInteger(match, FC_INDEX, 0, &idx);
	*path = strdup((const char *)file);
	if (!*path) {
		err = -ENOMEM;
		goto out;
	}
	*index = idx < 0 ? 0 : (uint32_t)idx;
out:
	if (match)
		FcPatternDestroy(match);
	return err;
}
