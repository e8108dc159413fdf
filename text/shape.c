/* SPDX-License-Identifier: MIT */
/*
 * Shaping: UTF-8 checked, cut into runs of one script (common and
 * inherited characters join the run before them), each run shaped by
 * HarfBuzz in its script's direction, the clusters whose glyphs the font
 * lacks shaped again with the fallback face, and the runs put in visual
 * order by one level of embedding: runs against the paragraph's direction
 * reversed among themselves.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"

/* HarfBuzz may make several glyphs of a character: at most this many in a layout. */
#define MAX_GLYPHS (8u * TEXT_MAX_BYTES)

/* The length of the valid UTF-8 sequence at s[i], its code point in *cp; 0 when invalid. */
static size_t decode(const uint8_t *s, size_t len, size_t i, uint32_t *cp)
{
	uint8_t c = s[i], lo = 0x80, hi = 0xbf;
	size_t n;

	if (c < 0x80) {
		*cp = c;
		return 1;
	}
	if (c >= 0xc2 && c <= 0xdf) {
		n = 2;
		*cp = c & 0x1f;
	} else if (c >= 0xe0 && c <= 0xef) {
		n = 3;
		*cp = c & 0x0f;
		lo = c == 0xe0 ? 0xa0 : 0x80;
		hi = c == 0xed ? 0x9f : 0xbf;
	} else if (c >= 0xf0 && c <= 0xf4) {
		n = 4;
		*cp = c & 0x07;
		lo = c == 0xf0 ? 0x90 : 0x80;
		hi = c == 0xf4 ? 0x8f : 0xbf;
	} else {
		return 0;
	}
	if (len - i < n)
		return 0;
	for (size_t k = 1; k < n; k++) {
		uint8_t b = s[i + k];

		if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xbf))
			return 0;
		*cp = *cp << 6 | (b & 0x3f);
	}
	return n;
}

size_t text_utf8_invalid(const char *utf8, size_t len)
{
	const uint8_t *s = (const uint8_t *)utf8;
	uint32_t cp;

	for (size_t i = 0, n; i < len; i += n)
		if (!(n = decode(s, len, i, &cp)))
			return i;
	return len;
}

struct run {
	uint32_t start, end;	/* bytes */
	hb_script_t script;
	bool rtl;
	uint32_t first, count;	/* its glyphs in the output */
};

static bool neutral(hb_script_t s)
{
	return s == HB_SCRIPT_COMMON || s == HB_SCRIPT_INHERITED || s == HB_SCRIPT_UNKNOWN;
}

/* Runs of one script; *nruns of them in runs (room for one a character). */
static void itemize(const uint8_t *s, size_t len, struct run *runs, uint32_t *nruns)
{
	hb_unicode_funcs_t *uf = hb_unicode_funcs_get_default();
	uint32_t n = 0, cp;

	for (size_t i = 0, k; i < len; i += k) {
		hb_script_t sc;

		k = decode(s, len, i, &cp);
		sc = hb_unicode_script(uf, cp);
		if (n && (neutral(sc) || sc == runs[n - 1].script)) {
			runs[n - 1].end = (uint32_t)(i + k);
			continue;
		}
		if (n && neutral(runs[n - 1].script)) {
			runs[n - 1].script = sc;	/* leading neutrals take the first script */
			runs[n - 1].end = (uint32_t)(i + k);
			continue;
		}
		runs[n++] = (struct run){(uint32_t)i, (uint32_t)(i + k), sc, false, 0, 0};
	}
	*nruns = n;
}

struct out {
	struct shaped_glyph *g;
	uint32_t count, cap;
};

static int out_grow(struct out *o, uint32_t more)
{
	uint32_t cap = o->cap ? o->cap : 64;
	struct shaped_glyph *g;

	if (more > MAX_GLYPHS - o->count)
		return -E2BIG;
	while (cap - o->count < more)
		cap *= 2;
	if (cap == o->cap)
		return 0;
	g = realloc(o->g, (size_t)cap * sizeof(*g));
	if (!g)
		return -ENOMEM;
	o->g = g;
	o->cap = cap;
	return 0;
}

struct shaper {
	const struct text_params *p;
	const char *utf8;
	size_t len;
	hb_buffer_t *buf;
	hb_language_t lang;
	struct out out;
};

/* Shape bytes [start, end) of the text with font in run's direction and script, in logical order. */
static int shape_piece(struct shaper *sh, const struct text_font *font, const struct run *r,
		       uint32_t start, uint32_t end)
{
	hb_buffer_t *b = sh->buf;

	hb_buffer_clear_contents(b);
	hb_buffer_add_utf8(b, sh->utf8, (int)sh->len, start, (int)(end - start));
	hb_buffer_set_direction(b, r->rtl ? HB_DIRECTION_RTL : HB_DIRECTION_LTR);
	hb_buffer_set_script(b, r->script);
	hb_buffer_set_language(b, sh->lang);
	hb_buffer_set_flags(b, (start == 0 ? HB_BUFFER_FLAG_BOT : 0) |
			       (end == sh->len ? HB_BUFFER_FLAG_EOT : 0));
	hb_shape(font->hb, b, NULL, 0);
	if (!hb_buffer_allocation_successful(b))
		return -ENOMEM;
	if (r->rtl)
		hb_buffer_reverse(b);
	return 0;
}

/* Append the buffer's glyphs [from, to). */
static int append(struct shaper *sh, uint32_t from, uint32_t to, bool fallback)
{
	hb_glyph_info_t *info = hb_buffer_get_glyph_infos(sh->buf, NULL);
	hb_glyph_position_t *pos = hb_buffer_get_glyph_positions(sh->buf, NULL);
	int err = out_grow(&sh->out, to - from);

	if (err)
		return err;
	for (uint32_t i = from; i < to; i++)
		sh->out.g[sh->out.count++] = (struct shaped_glyph){
			info[i].codepoint, info[i].cluster, fallback, pos[i].x_advance,
			pos[i].y_advance, pos[i].x_offset, pos[i].y_offset};
	return 0;
}

static bool has_notdef(hb_buffer_t *b, uint32_t from, uint32_t to)
{
	hb_glyph_info_t *info = hb_buffer_get_glyph_infos(b, NULL);

	for (uint32_t i = from; i < to; i++)
		if (info[i].codepoint == 0)
			return true;
	return false;
}

/* The end (exclusive) of the cluster starting at glyph i of n, logical order. */
static uint32_t cluster_end(const hb_glyph_info_t *info, uint32_t n, uint32_t i)
{
	uint32_t c = info[i].cluster;

	while (i < n && info[i].cluster == c)
		i++;
	return i;
}

/*
 * The main font's glyphs of run r, logical order, in the buffer: each
 * maximal stretch of clusters with a missing glyph is shaped again with
 * the fallback face and taken from it when it has them all.
 */
static int shape_fallback(struct shaper *sh, const struct run *r)
{
	hb_buffer_t *main_buf = sh->buf, *fb = hb_buffer_create();
	hb_glyph_info_t *info;
	uint32_t n, i = 0;
	int err = 0;

	if (!hb_buffer_allocation_successful(fb))
		return -ENOMEM;
	info = hb_buffer_get_glyph_infos(main_buf, &n);
	while (i < n && !err) {
		uint32_t j = cluster_end(info, n, i), k, start, end;

		if (!has_notdef(main_buf, i, j)) {
			sh->buf = main_buf;
			err = append(sh, i, j, false);
			i = j;
			continue;
		}
		for (k = j; k < n && has_notdef(main_buf, k, cluster_end(info, n, k));)
			k = cluster_end(info, n, k);
		start = info[i].cluster;
		end = k < n ? info[k].cluster : r->end;
		sh->buf = fb;
		err = shape_piece(sh, sh->p->fallback, r, start, end);
		if (!err && !has_notdef(fb, 0, hb_buffer_get_length(fb))) {
			err = append(sh, 0, hb_buffer_get_length(fb), true);
		} else if (!err) {
			sh->buf = main_buf;
			err = append(sh, i, k, false);
		}
		i = k;
	}
	sh->buf = main_buf;
	hb_buffer_destroy(fb);
	return err;
}

static void reverse(struct shaped_glyph *g, uint32_t n)
{
	for (uint32_t i = 0; i < n / 2; i++) {
		struct shaped_glyph t = g[i];

		g[i] = g[n - 1 - i];
		g[n - 1 - i] = t;
	}
}

static void reverse_runs(struct run *r, uint32_t n)
{
	for (uint32_t i = 0; i < n / 2; i++) {
		struct run t = r[i];

		r[i] = r[n - 1 - i];
		r[n - 1 - i] = t;
	}
}

/* Runs in visual order: the whole line reversed for RTL, then each group against it reversed. */
static void order_runs(struct run *r, uint32_t n, bool rtl)
{
	if (rtl)
		reverse_runs(r, n);
	for (uint32_t i = 0; i < n;) {
		uint32_t j = i;

		while (j < n && r[j].rtl != rtl)
			j++;
		reverse_runs(r + i, j - i);
		i = j > i ? j : i + 1;
	}
}

static int shape_runs(struct shaper *sh, struct run *runs, uint32_t nruns)
{
	for (uint32_t i = 0; i < nruns; i++) {
		struct run *r = &runs[i];
		uint32_t n;
		int err;

		r->first = sh->out.count;
		err = shape_piece(sh, sh->p->font, r, r->start, r->end);
		if (err)
			return err;
		n = hb_buffer_get_length(sh->buf);
		if (sh->p->fallback && has_notdef(sh->buf, 0, n))
			err = shape_fallback(sh, r);
		else
			err = append(sh, 0, n, false);
		if (err)
			return err;
		r->count = sh->out.count - r->first;
		if (r->rtl)
			reverse(sh->out.g + r->first, r->count);
	}
	return 0;
}

static int visual(struct out *o, struct run *runs, uint32_t nruns, bool rtl)
{
	struct shaped_glyph *v = malloc((size_t)(o->count ? o->count : 1) * sizeof(*v));
	uint32_t k = 0;

	if (!v)
		return -ENOMEM;
	order_runs(runs, nruns, rtl);
	for (uint32_t i = 0; i < nruns; i++) {
		if (!runs[i].count)
			continue;
		memcpy(v + k, o->g + runs[i].first, (size_t)runs[i].count * sizeof(*v));
		k += runs[i].count;
	}
	free(o->g);
	o->g = v;
	return 0;
}

int shape_text(const struct text_params *p, const char *utf8, size_t len,
	       struct shaped_glyph **glyphs, uint32_t *count, bool *rtl, const char **why)
{
	struct shaper sh = {p, utf8, len, NULL, HB_LANGUAGE_INVALID, {0}};
	struct run *runs;
	uint32_t nruns;
	int err;

	if (text_utf8_invalid(utf8, len) < len) {
		*why = "invalid UTF-8";
		return -EILSEQ;
	}
	runs = malloc((len ? len : 1) * sizeof(*runs));
	if (!runs)
		return -ENOMEM;
	itemize((const uint8_t *)utf8, len, runs, &nruns);
	*rtl = p->dir == TEXT_DIR_RTL;
	if (p->dir == TEXT_DIR_AUTO)
		for (uint32_t i = 0; i < nruns; i++)
			if (!neutral(runs[i].script)) {
				*rtl = hb_script_get_horizontal_direction(runs[i].script) ==
				       HB_DIRECTION_RTL;
				break;
			}
	for (uint32_t i = 0; i < nruns; i++)
		runs[i].rtl = neutral(runs[i].script) ? *rtl :
			      hb_script_get_horizontal_direction(runs[i].script) == HB_DIRECTION_RTL;
	if (p->language)
		sh.lang = hb_language_from_string(p->language, -1);
	sh.buf = hb_buffer_create();
	err = hb_buffer_allocation_successful(sh.buf) ? shape_runs(&sh, runs, nruns) : -ENOMEM;
	if (!err)
		err = visual(&sh.out, runs, nruns, *rtl);
	hb_buffer_destroy(sh.buf);
	free(runs);
	if (err) {
		free(sh.out.g);
		if (err == -E2BIG)
			*why = "the text shapes into too many glyphs";
		return err;
	}
	*glyphs = sh.out.g;
	*count = sh.out.count;
	return 0;
}
