/* SPDX-License-Identifier: MIT */
/*
 * Layouts: the shaped glyphs placed on the baseline from the origin by the
 * alignment and baseline, mapped by the matrix, each with what text_draw
 * and its cost need (its quarter-rounded origin, the box of its ink there,
 * its cache key's hash), and the line's extents.
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "engine.h"

/* Origins beyond this are refused: a glyph's position then stays exact in quarter pixels. */
#define MAX_ORIGIN 1e9

int layout_check_size(double size, const double m[4], const char **why)
{
	double s, det, big;

	for (int i = 0; i < 4; i++)
		if (!isfinite(m[i])) {
			*why = "matrix not finite";
			return -EINVAL;
		}
	if (!(size > 0) || !(size <= TEXT_MAX_SIZE)) {
		*why = "size not in (0, TEXT_MAX_SIZE]";
		return -EINVAL;
	}
	/* the larger singular value of m */
	s = m[0] * m[0] + m[1] * m[1] + m[2] * m[2] + m[3] * m[3];
	det = m[0] * m[3] - m[1] * m[2];
	big = sqrt(0.5 * (s + sqrt(fmax(0, s * s - 4 * det * det))));
	if (!(big * size <= TEXT_MAX_SIZE)) {
		*why = "size after the matrix over TEXT_MAX_SIZE";
		return -EINVAL;
	}
	return 0;
}

struct text_params text_params_default(const struct text_font *font)
{
	return (struct text_params){.font = font, .size = 16, .m = {1, 0, 0, 1}};
}

static int check_params(const struct text_engine *e, const struct text_params *p, const char **why)
{
	if (!p->font || p->font->e != e || (p->fallback && p->fallback->e != e)) {
		*why = "font not of this engine";
		return -EINVAL;
	}
	if ((unsigned)p->align >= TEXT_ALIGN_COUNT || (unsigned)p->baseline >= TEXT_BASELINE_COUNT ||
	    (unsigned)p->dir >= TEXT_DIR_COUNT || (unsigned)p->hinting >= TEXT_HINT_COUNT) {
		*why = "alignment, baseline, direction or hinting out of range";
		return -EINVAL;
	}
	if (!(fabs(p->x) <= MAX_ORIGIN) || !(fabs(p->y) <= MAX_ORIGIN)) {
		*why = "origin not finite or too far";
		return -EINVAL;
	}
	return layout_check_size(p->size, p->m, why);
}

/* Where the line starts, before the matrix, from the alignment: width w, right-to-left or not. */
static double align_x(enum text_align a, double w, bool rtl)
{
	switch (a) {
	case TEXT_ALIGN_START:
		return rtl ? -w : 0;
	case TEXT_ALIGN_CENTER:
		return -w / 2;
	case TEXT_ALIGN_END:
		return rtl ? 0 : -w;
	case TEXT_ALIGN_RIGHT:
		return -w;
	default:
		return 0;
	}
}

/* Where the baseline lies below the origin, before the matrix. */
static double baseline_y(enum text_baseline b, double ascent, double descent)
{
	switch (b) {
	case TEXT_BASELINE_TOP:
		return ascent;
	case TEXT_BASELINE_MIDDLE:
		return (ascent - descent) / 2;
	case TEXT_BASELINE_BOTTOM:
		return -descent;
	default:
		return 0;
	}
}

void layout_key(const struct text_layout *l, const struct layout_glyph *g, struct glyph_key *k)
{
	*k = (struct glyph_key){(g->fallback ? l->fallback : l->font)->serial, g->id, l->size,
				{l->m[0], l->m[1], l->m[2], l->m[3]}, (uint8_t)l->hinting,
				(uint8_t)(g->qx & 3), (uint8_t)(g->qy & 3)};
}

/* A glyph's ink at origin (0, 0): its exact box and what filling it takes. */
struct ink {
	uint32_t key;		/* id << 1 | fallback, plus 1; 0: an empty slot */
	bool inked;
	double box[4];
	uint32_t segments, length;
};

/* The glyphs' inks met so far, by glyph: a layout repeats few glyphs many times. */
struct ink_memo {
	struct ink *slots;
	uint32_t mask, used;	/* slots - 1 (a power of two less one), slots in use */
};

#define MEMO_MAX_SLOTS 4096u

static int measure_ink(const struct text_layout *l, const struct layout_glyph *g, struct ink *ink)
{
	struct text_font *f = (struct text_font *)(g->fallback ? l->fallback : l->font);
	struct raster_affine a;
	struct outline hinted;
	const struct outline *o;
	double segs, len;
	int err = 0;

	if (l->hinting == TEXT_HINT_LIGHT) {
		err = font_outline_hinted(f, g->id, l->size, &hinted);
		o = &hinted;
		a = outline_map(1.0, l->m, 0, 0);
	} else {
		o = font_outline(f, g->id, &err);
		a = outline_map(l->size / f->upem, l->m, 0, 0);
	}
	if (err)
		return err;
	ink->inked = outline_box(o, &a, ink->box);
	ink->segments = ink->length = 0;
	if (ink->inked) {
		outline_work(o, &a, &segs, &len);
		ink->segments = segs < 1e9 ? (uint32_t)segs + 1 : 1000000000u;
		ink->length = len < 1e9 ? (uint32_t)len + 1 : 1000000000u;
	}
	return 0;
}

/* g's ink, from the memo or measured (and kept while the memo has room). */
static int find_ink(const struct text_layout *l, const struct layout_glyph *g, struct ink_memo *m,
		    struct ink *out)
{
	uint32_t key = (g->id << 1 | g->fallback) + 1, i = (key * 0x9e3779b1u) & m->mask;
	int err;

	for (; m->slots[i].key; i = (i + 1) & m->mask)
		if (m->slots[i].key == key) {
			*out = m->slots[i];
			return 0;
		}
	err = measure_ink(l, g, out);
	if (!err && m->used < m->mask / 2) {
		out->key = key;
		m->slots[i] = *out;
		m->used++;
	}
	return err;
}

/*
 * Where text_draw puts glyph g (its origin rounded to a quarter pixel),
 * the box of its ink there, exact (grown into ext's ink box) and in whole
 * pixels, what filling it takes and its cache key's hash.
 */
static int place_ink(struct text_layout *l, struct layout_glyph *g, struct ink_memo *memo,
		     struct text_extents *ext)
{
	double ox, oy, ix, iy, box[4];
	struct glyph_key key;
	struct ink ink;
	int err;

	g->qx = (int64_t)floor(g->x * 4 + 0.5);
	g->qy = (int64_t)floor(g->y * 4 + 0.5);
	ox = (double)g->qx / 4;
	oy = (double)g->qy / 4;
	ix = floor(ox);
	iy = floor(oy);
	layout_key(l, g, &key);
	g->hash = cache_hash(&key);
	err = find_ink(l, g, memo, &ink);
	if (err)
		return err;
	g->mask = (struct raster_rect){0, 0, 0, 0};
	g->segments = ink.segments;
	g->length = ink.length;
	if (!ink.inked)
		return 0;
	box[0] = ink.box[0] + (ox - ix);
	box[1] = ink.box[1] + (oy - iy);
	box[2] = ink.box[2] + (ox - ix);
	box[3] = ink.box[3] + (oy - iy);
	g->mask = (struct raster_rect){(int32_t)floor(box[0]), (int32_t)floor(box[1]),
				       (int32_t)ceil(box[2]), (int32_t)ceil(box[3])};
	ext->ink_x0 = fmin(ext->ink_x0, ix + box[0]);
	ext->ink_y0 = fmin(ext->ink_y0, iy + box[1]);
	ext->ink_x1 = fmax(ext->ink_x1, ix + box[2]);
	ext->ink_y1 = fmax(ext->ink_y1, iy + box[3]);
	return 0;
}

static int place(struct text_layout *l, const struct text_params *p, const struct shaped_glyph *sg,
		 bool rtl)
{
	const struct text_font *f = p->font;
	double s = p->size / f->upem, w = 0, pen_x, pen_y, ascent, descent;
	struct text_extents *ext = &l->ext;
	struct ink_memo memo = {NULL, MEMO_MAX_SLOTS - 1, 0};
	int err = 0;

	while (memo.mask > 15 && memo.mask / 2 >= 2 * l->count)
		memo.mask /= 2;
	memo.slots = calloc(memo.mask + 1, sizeof(*memo.slots));
	if (!memo.slots)
		return -ENOMEM;
	for (uint32_t i = 0; i < l->count; i++)
		w += sg[i].adv_x * (p->size / (sg[i].fallback ? p->fallback : f)->upem);
	ascent = f->ascender * s;
	descent = -f->descender * s;
	pen_x = align_x(p->align, w, rtl);
	pen_y = baseline_y(p->baseline, ascent, descent);
	*ext = (struct text_extents){
		.advance_x = p->m[0] * w, .advance_y = p->m[2] * w,
		.ink_x0 = INFINITY, .ink_y0 = INFINITY, .ink_x1 = -INFINITY, .ink_y1 = -INFINITY,
		.ascent = ascent, .descent = descent,
		.line_gap = (f->height - f->ascender + f->descender) * s, .glyphs = l->count};
	for (uint32_t i = 0; i < l->count; i++) {
		struct layout_glyph *g = &l->glyphs[i];
		double gs = p->size / (sg[i].fallback ? p->fallback : f)->upem;
		double ux = pen_x + sg[i].off_x * gs, uy = pen_y - sg[i].off_y * gs;

		*g = (struct layout_glyph){.id = sg[i].id, .cluster = sg[i].cluster,
					   .fallback = sg[i].fallback,
					   .x = p->x + p->m[0] * ux + p->m[1] * uy,
					   .y = p->y + p->m[2] * ux + p->m[3] * uy,
					   .adv_x = sg[i].adv_x * gs, .adv_y = sg[i].adv_y * gs};
		pen_x += g->adv_x;
		pen_y -= g->adv_y;
		err = place_ink(l, g, &memo, ext);
		if (err)
			break;
	}
	free(memo.slots);
	if (!(ext->ink_x0 <= ext->ink_x1)) {
		ext->ink_x0 = ext->ink_y0 = 0;
		ext->ink_x1 = ext->ink_y1 = -1;
	}
	return err;
}

int text_layout_make(struct text_engine *e, const struct text_params *p, const char *utf8,
		     size_t len, struct text_layout **out, const char **why)
{
	struct shaped_glyph *sg;
	struct text_layout *l;
	uint32_t count;
	bool rtl;
	int err;

	*why = NULL;
	if (!e || !p || !out || (!utf8 && len)) {
		*why = "no engine, parameters or text";
		return -EINVAL;
	}
	if (len > TEXT_MAX_BYTES) {
		*why = "text longer than TEXT_MAX_BYTES";
		return -E2BIG;
	}
	err = check_params(e, p, why);
	if (err)
		return err;
	err = shape_text(p, len ? utf8 : "", len, &sg, &count, &rtl, why);
	if (err)
		return err;
	l = calloc(1, sizeof(*l));
	if (l)
		l->glyphs = malloc((size_t)(count ? count : 1) * sizeof(*l->glyphs));
	if (!l || !l->glyphs) {
		err = -ENOMEM;
		goto fail;
	}
	*l = (struct text_layout){e, p->font, p->fallback, p->size, {p->m[0], p->m[1], p->m[2], p->m[3]},
				  p->hinting, l->ext, count, l->glyphs};
	err = place(l, p, sg, rtl);
	if (err)
		goto fail;
	free(sg);
	*out = l;
	return 0;

fail:
	free(sg);
	text_layout_destroy(l);
	return err;
}

void text_layout_destroy(struct text_layout *l)
{
	if (!l)
		return;
	free(l->glyphs);
	free(l);
}

void text_layout_extents(const struct text_layout *l, struct text_extents *ext)
{
	*ext = l->ext;
}

uint32_t text_layout_glyphs(const struct text_layout *l)
{
	return l->count;
}

uint64_t text_layout_bytes(const struct text_layout *l)
{
	return sizeof(*l) + (uint64_t)l->count * sizeof(*l->glyphs);
}

struct text_glyph text_layout_glyph(const struct text_layout *l, uint32_t i)
{
	const struct layout_glyph *g = &l->glyphs[i < l->count ? i : 0];

	if (i >= l->count)
		return (struct text_glyph){0};
	return (struct text_glyph){g->id, g->cluster, g->fallback, g->x, g->y, g->adv_x, g->adv_y};
}
