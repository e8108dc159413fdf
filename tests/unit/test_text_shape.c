/* SPDX-License-Identifier: MIT */
/*
 * Shaping against HarfBuzz's own command-line shaper, hb-shape, run here
 * on the same font file and text: every glyph id, cluster (in bytes),
 * advance and offset of a layout is hb-shape's, for Latin with kerning and
 * a ligature, Arabic (joining forms, right to left) and Devanagari
 * (reordering, conjuncts, marks). The layout is made at size = units per
 * em, so that its pixels are font units and must agree exactly.
 */
#include <hb.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../check.h"
#include "text_fixture.h"

#define MAX_GLYPHS 256

struct hb_glyph {
	uint32_t id, cluster;
	int dx, dy, ax, ay;
};

static struct text_engine *engine;

/* hb-shape's glyphs for text with font file path; -1 when it cannot be run. */
static int run_hb_shape(const char *path, const char *text, const char *lang, const char *features,
		    struct hb_glyph *g)
{
	char tmp[] = "/tmp/text-shape-XXXXXX", cmd[1024], line[65536];
	int fd = mkstemp(tmp), n = 0;
	FILE *p;
	char *s;

	if (fd < 0)
		return -1;
	if (write(fd, text, strlen(text)) != (ssize_t)strlen(text)) {
		close(fd);
		unlink(tmp);
		return -1;
	}
	close(fd);
	snprintf(cmd, sizeof(cmd),
		 "hb-shape --no-glyph-names --utf8-clusters --font-funcs=ot --language=%s %s%s "
		 "--text-file='%s' '%s'",
		 lang, features ? "--features=" : "", features ? features : "", tmp, path);
	p = popen(cmd, "r");
	if (!p || !fgets(line, sizeof(line), p)) {
		if (p)
			pclose(p);
		unlink(tmp);
		return -1;
	}
	pclose(p);
	unlink(tmp);
	s = line[0] == '[' ? line + 1 : line;
	while (*s && *s != ']' && *s != '\n' && n < MAX_GLYPHS) {
		struct hb_glyph h = {0};
		char *end;

		h.id = (uint32_t)strtoul(s, &end, 10);
		if (*end != '=')
			return -1;
		h.cluster = (uint32_t)strtoul(end + 1, &end, 10);
		if (*end == '@') {
			h.dx = (int)strtol(end + 1, &end, 10);
			h.dy = (int)strtol(end + 1, &end, 10);
		}
		if (*end == '+')
			h.ax = (int)strtol(end + 1, &end, 10);
		if (*end == ',')
			h.ay = (int)strtol(end + 1, &end, 10);
		g[n++] = h;
		s = *end == '|' ? end + 1 : end;
	}
	return n;
}

static unsigned upem_of(const char *path)
{
	hb_blob_t *blob = hb_blob_create_from_file(path);
	hb_face_t *face = hb_face_create(blob, 0);
	unsigned upem = hb_face_get_upem(face);

	hb_face_destroy(face);
	hb_blob_destroy(blob);
	return upem;
}

/* Our layout of text equals hb-shape's glyphs; their count in *n. */
static void agree(const char *pattern, const char *family, const char *text, const char *lang,
		  int *n)
{
	struct hb_glyph ref[MAX_GLYPHS];
	struct text_layout *l = NULL;
	char *path = NULL;
	struct text_font *f = fixture_font(engine, pattern, &path);
	struct text_params p;
	const char *why;
	double pen = 0;
	int err;

	*n = 0;
	CHECK(f, "font %s", pattern);
	if (!f)
		return;
	CHECK(strcmp(text_font_family(f), family) == 0, "%s is %s", pattern, text_font_family(f));
	*n = run_hb_shape(path, text, lang, NULL, ref);
	CHECK(*n > 0, "hb-shape runs on %s", path);
	p = text_params_default(f);
	p.size = upem_of(path);
	p.align = TEXT_ALIGN_LEFT;
	p.language = lang;
	err = text_layout_make(engine, &p, text, strlen(text), &l, &why);
	CHECK(err == 0, "layout %d %s", err, why ? why : "");
	if (err == 0 && *n > 0) {
		CHECK(text_layout_glyphs(l) == (uint32_t)*n, "%u glyphs, hb-shape %d",
		      text_layout_glyphs(l), *n);
		for (int i = 0; i < *n && i < (int)text_layout_glyphs(l); i++) {
			struct text_glyph g = text_layout_glyph(l, (uint32_t)i);

			CHECK(g.id == ref[i].id && g.cluster == ref[i].cluster,
			      "glyph %d: %u=%u, hb-shape %u=%u", i, g.id, g.cluster, ref[i].id,
			      ref[i].cluster);
			CHECK(g.advance_x == ref[i].ax && g.advance_y == ref[i].ay,
			      "glyph %d: advance %g,%g, hb-shape %d,%d", i, g.advance_x, g.advance_y,
			      ref[i].ax, ref[i].ay);
			CHECK(fabs(g.x - (pen + ref[i].dx)) < 1e-9 && fabs(g.y + ref[i].dy) < 1e-9,
			      "glyph %d at %g,%g, hb-shape %g,%d", i, g.x, g.y, pen + ref[i].dx,
			      -ref[i].dy);
			pen += ref[i].ax;
			CHECK(!g.fallback, "glyph %d from no fallback", i);
		}
	}
	text_layout_destroy(l);
	text_font_destroy(f);
	free(path);
}

/* Kerning and the ffi ligature: hb-shape without kerning differs, and "ffi" is one glyph. */
static void test_latin_kerning_ligature(void)
{
	const char *text = "AVATAR office";
	struct hb_glyph kern[MAX_GLYPHS], plain[MAX_GLYPHS];
	char *path = NULL;
	struct text_font *f = fixture_font(engine, "DejaVu Sans", &path);
	int n, nk, np, differ = 0;

	agree("DejaVu Sans", "DejaVu Sans", text, "en", &n);
	CHECK(n > 0 && n < (int)strlen(text), "%d glyphs for %zu characters: a ligature", n,
	      strlen(text));
	nk = path ? run_hb_shape(path, text, "en", NULL, kern) : -1;
	np = path ? run_hb_shape(path, text, "en", "-kern", plain) : -1;
	CHECK(nk == np && nk > 0, "%d and %d glyphs", nk, np);
	for (int i = 0; i < nk && i < np; i++)
		differ += kern[i].ax != plain[i].ax;
	CHECK(differ >= 3, "kerning changes %d advances of AVATAR", differ);
	text_font_destroy(f);
	free(path);
}

static void test_arabic(void)
{
	int n;

	/* "hello world": joining forms, right to left */
	agree("DejaVu Sans", "DejaVu Sans", "\u0645\u0631\u062d\u0628\u0627 \u0628\u0627\u0644\u0639\u0627\u0644\u0645",
	      "ar", &n);
	CHECK(n == 13, "%d glyphs", n);
}

static void test_devanagari(void)
{
	int n;

	/* "namaste duniya": a conjunct, reordered vowel signs, marks placed by offsets */
	agree("Lohit Devanagari", "Lohit Devanagari",
	      "\u0928\u092e\u0938\u094d\u0924\u0947 \u0926\u0941\u0928\u093f\u092f\u093e \u0915\u094d\u0937\u093f",
	      "hi", &n);
	CHECK(n > 8, "%d glyphs", n);
}

/* fontconfig's patterns: a style picks its face, the names come from the font itself. */
static void test_font_match(void)
{
	struct text_font *bold = fixture_font(engine, "DejaVu Sans:bold", NULL);
	struct text_font *mono = fixture_font(engine, "DejaVu Sans Mono", NULL);

	CHECK(bold && strcmp(text_font_family(bold), "DejaVu Sans") == 0 &&
	      strcmp(text_font_style(bold), "Bold") == 0, "bold: %s %s",
	      bold ? text_font_family(bold) : "-", bold ? text_font_style(bold) : "-");
	CHECK(mono && strcmp(text_font_family(mono), "DejaVu Sans Mono") == 0, "mono");
	CHECK(bold && text_font_glyph_count(bold) > 1000 && text_font_bytes(bold) > 0, "glyphs, bytes");
	text_font_destroy(bold);
	text_font_destroy(mono);
}

int main(void)
{
	engine = text_engine_create(TEXT_CACHE_DEFAULT);
	CHECK(engine, "engine");
	if (!engine)
		return check_done();
	RUN(test_latin_kerning_ligature);
	RUN(test_arabic);
	RUN(test_devanagari);
	RUN(test_font_match);
	text_engine_destroy(engine);
	return check_done();
}
