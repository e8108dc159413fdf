/* SPDX-License-Identifier: MIT */
/*
 * Fonts: a FreeType face and a HarfBuzz font over the caller's bytes, and
 * the face's unhinted outlines in font units, each loaded once (what every
 * size and matrix of it is filled from) and counted in the font's bytes,
 * up to a bound (past it, loaded at each use).
 */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include FT_OUTLINE_H

/*
 * The unhinted outlines a font keeps: twice its bytes, at least this. A
 * font whose composite glyphs all name one huge glyph would otherwise
 * make its bytes' worth of outlines many times over.
 */
#define KEEP_MIN_BYTES ((size_t)4 << 20)

/* What HarfBuzz holds for a face beyond its bytes (its lazily made accelerators), estimated. */
#define HB_FONT_BYTES (64u << 10)

struct text_font *text_font_open(struct text_engine *e, const uint8_t *bytes, size_t len,
				 uint32_t index, void (*release)(void *arg), void *arg,
				 int *err, const char **why)
{
	struct text_font *f;
	size_t before;
	hb_blob_t *blob;
	hb_face_t *face;

	*why = NULL;
	if (!e || !bytes || len == 0 || len > TEXT_MAX_FONT_BYTES || index > 0xffff) {
		*err = len > TEXT_MAX_FONT_BYTES ? -E2BIG : -EINVAL;
		*why = *err == -E2BIG ? "font larger than TEXT_MAX_FONT_BYTES" : "no font bytes or bad face index";
		return NULL;
	}
	f = calloc(1, sizeof(*f));
	if (!f) {
		*err = -ENOMEM;
		return NULL;
	}
	f->e = e;
	before = e->ft_bytes;
	if (FT_New_Memory_Face(e->ft, bytes, (FT_Long)len, (FT_Long)index, &f->face)) {
		*err = -EINVAL;
		*why = "FreeType cannot read the font";
		goto fail;
	}
	if (!FT_IS_SCALABLE(f->face) || f->face->units_per_EM == 0) {
		*err = -EINVAL;
		*why = "the font has no outlines";
		goto fail_face;
	}
	blob = hb_blob_create((const char *)bytes, (unsigned)len, HB_MEMORY_MODE_READONLY, NULL, NULL);
	face = hb_face_create(blob, index);
	hb_blob_destroy(blob);
	f->hb = hb_font_create(face);
	hb_face_destroy(face);
	if (f->hb == hb_font_get_empty()) {
		*err = -ENOMEM;
		goto fail_face;
	}
	f->upem = f->face->units_per_EM;
	hb_font_set_scale(f->hb, (int)f->upem, (int)f->upem);
	f->glyph_count = (uint32_t)f->face->num_glyphs;
	f->outlines = calloc(f->glyph_count ? f->glyph_count : 1, sizeof(*f->outlines));
	if (!f->outlines) {
		*err = -ENOMEM;
		goto fail_hb;
	}
	f->ascender = f->face->ascender;
	f->descender = f->face->descender;
	f->height = f->face->height;
	f->bytes = sizeof(*f) + (e->ft_bytes - before) + HB_FONT_BYTES +
		   (uint64_t)f->glyph_count * sizeof(*f->outlines);
	f->keep = KEEP_MIN_BYTES > 2 * len ? KEEP_MIN_BYTES : 2 * len;
	f->serial = ++e->serial;
	f->release = release;
	f->arg = arg;
	*err = 0;
	return f;

fail_hb:
	hb_font_destroy(f->hb);
fail_face:
	FT_Done_Face(f->face);
fail:
	free(f);
	return NULL;
}

void text_font_destroy(struct text_font *f)
{
	if (!f)
		return;
	cache_drop_font(&f->e->cache, f->serial);
	for (uint32_t i = 0; i < f->glyph_count; i++)
		free(f->outlines[i]);
	free(f->outlines);
	hb_font_destroy(f->hb);
	FT_Done_Face(f->face);
	if (f->release)
		f->release(f->arg);
	free(f);
}

uint64_t text_font_bytes(const struct text_font *f)
{
	return f->bytes;
}

const char *text_font_family(const struct text_font *f)
{
	return f->face->family_name ? f->face->family_name : "";
}

const char *text_font_style(const struct text_font *f)
{
	return f->face->style_name ? f->face->style_name : "";
}

uint32_t text_font_glyph_count(const struct text_font *f)
{
	return f->glyph_count;
}

/* FT_Outline_Decompose's callbacks append to a path being built in the engine's scratch. */
struct builder {
	struct outline *o;
	uint8_t *ops;
	struct raster_point *pts;
	double scale;
};

static void add_point(struct builder *b, const FT_Vector *v)
{
	struct outline *o = b->o;
	struct raster_point p = {v->x * b->scale, v->y * b->scale};

	b->pts[o->path.npts++] = p;
	if (p.x < o->lo.x)
		o->lo.x = p.x;
	if (p.y < o->lo.y)
		o->lo.y = p.y;
	if (p.x > o->hi.x)
		o->hi.x = p.x;
	if (p.y > o->hi.y)
		o->hi.y = p.y;
}

static int move_to(const FT_Vector *to, void *user)
{
	struct builder *b = user;

	b->ops[b->o->path.nops++] = RASTER_PATH_MOVE;
	add_point(b, to);
	return 0;
}

static int line_to(const FT_Vector *to, void *user)
{
	struct builder *b = user;

	b->ops[b->o->path.nops++] = RASTER_PATH_LINE;
	add_point(b, to);
	return 0;
}

static int conic_to(const FT_Vector *c, const FT_Vector *to, void *user)
{
	struct builder *b = user;

	b->ops[b->o->path.nops++] = RASTER_PATH_QUAD;
	add_point(b, c);
	add_point(b, to);
	return 0;
}

static int cubic_to(const FT_Vector *c1, const FT_Vector *c2, const FT_Vector *to, void *user)
{
	struct builder *b = user;

	b->ops[b->o->path.nops++] = RASTER_PATH_CUBIC;
	add_point(b, c1);
	add_point(b, c2);
	add_point(b, to);
	return 0;
}

static const struct outline no_ink = {.lo = {INFINITY, INFINITY}, .hi = {-INFINITY, -INFINITY}};

static const FT_Outline_Funcs decompose = {
	.move_to = move_to, .line_to = line_to, .conic_to = conic_to, .cubic_to = cubic_to,
};

/*
 * The glyph slot's outline into e's scratch, scaled by scale: every point
 * of FreeType's outline at most twice (a conic's implied on-points), a
 * closing line per contour.
 */
static int decompose_slot(struct text_font *f, double scale, struct outline *o)
{
	FT_Outline *ol = &f->face->glyph->outline;
	uint32_t bound;
	struct builder b;
	int err;

	*o = no_ink;
	if (f->face->glyph->format != FT_GLYPH_FORMAT_OUTLINE || ol->n_contours <= 0)
		return 0;
	bound = 2u * (uint32_t)ol->n_points + 2u * (uint32_t)ol->n_contours;
	err = engine_scratch(f->e, bound, 2 * bound);
	if (err)
		return err;
	b = (struct builder){o, f->e->ops, f->e->pts, scale};
	if (FT_Outline_Decompose(ol, &decompose, &b))
		*o = no_ink;
	o->path.ops = f->e->ops;
	o->path.pts = f->e->pts;
	return 0;
}

const struct outline *font_outline(struct text_font *f, uint32_t id, int *err)
{
	struct outline o, *c;
	size_t bytes;

	*err = 0;
	if (f->outlines[id])
		return f->outlines[id];
	if (FT_Load_Glyph(f->face, id, FT_LOAD_NO_SCALE | FT_LOAD_NO_BITMAP))
		o = no_ink;	/* a glyph FreeType cannot load has no ink */
	else if ((*err = decompose_slot(f, 1.0, &o)))
		return NULL;
	bytes = sizeof(*c) + (size_t)o.path.npts * sizeof(struct raster_point) + o.path.nops;
	if (bytes > f->keep - f->kept) {
		/* past what the font may keep: used from the scratch, loaded again next time */
		f->e->outline = o;
		return &f->e->outline;
	}
	c = malloc(bytes);
	if (!c) {
		*err = -ENOMEM;
		return NULL;
	}
	*c = o;
	c->path.pts = (const struct raster_point *)(c + 1);
	c->path.ops = (const uint8_t *)((struct raster_point *)(c + 1) + o.path.npts);
	if (o.path.nops) {
		memcpy(c + 1, o.path.pts, (size_t)o.path.npts * sizeof(struct raster_point));
		memcpy((struct raster_point *)(c + 1) + o.path.npts, o.path.ops, o.path.nops);
	}
	f->outlines[id] = c;
	f->kept += bytes;
	f->bytes += bytes;
	return c;
}

int font_outline_hinted(struct text_font *f, uint32_t id, double size, struct outline *out)
{
	FT_F26Dot6 em = (FT_F26Dot6)(size * 64 + 0.5);

	if (em < 1)
		em = 1;
	if (FT_Set_Char_Size(f->face, 0, em, 72, 72))
		return -EINVAL;
	if (FT_Load_Glyph(f->face, id, FT_LOAD_TARGET_LIGHT | FT_LOAD_NO_BITMAP)) {
		*out = no_ink;
		return 0;
	}
	return decompose_slot(f, 1.0 / 64, out);
}
