// SPDX-License-Identifier: MIT
/*
 * Fonts and text against the real daemon on the mem backend, through its
 * socket. The pixels TEXT leaves on the screen equal what the text
 * engine's own text_draw makes in this process of the same font file,
 * text and style on a surface cleared the same way (both are rasterd's
 * engine: this proves the daemon hands it the right font, parameters,
 * clip and style, and draws every glyph of a text cut into slices across
 * loop turns). Beside that, properties that do not lean on the engine:
 * TEXT_MEASURE's ink box holds every pixel TEXT changed and is tight
 * within a pixel; a clip leaves everything outside it as it was and what
 * is inside as drawn without it; a font from a sealed memfd draws what
 * the same bytes from a file do; a replaced font measures as the new one;
 * a font's bytes show in STATS and go with FONT_CLOSE. Refusals with
 * their codes and words: a font id never opened, size 0 and 1e6 (by
 * proto), invalid UTF-8 naming its byte offset, a FIFO, a device and a
 * directory refused at once, a memfd without F_SEAL_WRITE or
 * F_SEAL_SHRINK, a 65th font, a pattern nothing matches.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "harness.h"
#include "raster.h"
#include "text.h"

#define W 320
#define H 160
#define BG 0xff203040u
#define FG 0xffe0d0a0u

static struct daemon d;
static struct text_engine *engine;
static char sans_path[4096], bold_path[4096];
static uint32_t sans_index, bold_index;

static double now_ms(void)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

/* A font file fontconfig matches to pattern, in this process (the daemon's is the same machine). */
static bool match(const char *pattern, char *path, uint32_t *index)
{
	const char *why = NULL;
	char *p = NULL;

	if (text_font_match(engine, pattern, &p, index, &why) < 0)
		return false;
	snprintf(path, 4096, "%s", p);
	free(p);
	return true;
}

static uint32_t font_open(struct client *c, uint32_t id, uint32_t kind, const char *name,
			  uint32_t index)
{
	struct proto_font_open f = {id, kind, index, (uint32_t)strlen(name)};

	return client_send(c, PROTO_FONT_OPEN, 0, &f, sizeof(f), name, strlen(name));
}

static struct proto_text text_of(uint32_t font, double size, double x, double y, size_t len)
{
	return (struct proto_text){.font = font, .size = size, .x = x, .y = y,
				   .m = {1, 0, 0, 1}, .len = (uint32_t)len};
}

static uint32_t text(struct client *c, const struct proto_text *t, const char *utf8)
{
	return client_send(c, PROTO_TEXT, 0, t, sizeof(*t), utf8, t->len);
}

/* TEXT_MEASURE of t and utf8: the extents, all 0 when none came (checked). */
static struct proto_text_extents measure(struct client *c, struct proto_text t, const char *utf8)
{
	static uint32_t token = 0x7e570000;
	struct proto_text_extents none = {0};
	struct proto_event ev;

	t.token = ++token;
	client_send(c, PROTO_TEXT_MEASURE, 0, &t, sizeof(t), utf8, t.len);
	if (client_wait(c, PROTO_TEXT_EXTENTS, &ev, HARNESS_TIMEOUT_MS) != 1) {
		CHECK(0, "no TEXT_EXTENTS");
		return none;
	}
	CHECK(ev.u.text_extents.token == token, "TEXT_EXTENTS token %u for %u",
	      ev.u.text_extents.token, token);
	return ev.u.text_extents;
}

static struct proto_stats_data stats(struct client *c)
{
	static uint32_t token = 0x57a70000;
	struct proto_stats_data none = {0};
	struct proto_event ev;

	client_send(c, PROTO_STATS, 0, &(struct proto_stats){++token}, 4, NULL, 0);
	if (client_wait(c, PROTO_STATS_DATA, &ev, HARNESS_TIMEOUT_MS) != 1) {
		CHECK(0, "no STATS_DATA");
		return none;
	}
	return ev.u.stats;
}

/* The font file's bytes, malloc'd, in *len. */
static uint8_t *file_bytes(const char *path, size_t *len)
{
	int fd = open(path, O_RDONLY | O_CLOEXEC);
	struct stat st;
	uint8_t *b = NULL;

	if (fd >= 0 && fstat(fd, &st) == 0 && (b = malloc((size_t)st.st_size)) &&
	    pread(fd, b, (size_t)st.st_size, 0) == st.st_size)
		*len = (size_t)st.st_size;
	else {
		free(b);
		b = NULL;
	}
	if (fd >= 0)
		close(fd);
	return b;
}

/* The engine's font of path in this process. */
static struct text_font *local_font(const char *path, uint32_t index)
{
	const char *why = NULL;
	size_t len = 0;
	uint8_t *b = file_bytes(path, &len);
	int err = 0;
	struct text_font *f = b ? text_font_open(engine, b, len, index, free, b, &err, &why) : NULL;

	if (!f)
		free(b);
	CHECK(f, "%s cannot be opened here: %d %s", path, err, why ? why : "");
	return f;
}

/*
 * What the engine draws in this process of t and utf8 with font f, on a
 * W x H surface cleared to BG, clipped to clip: malloc'd premultiplied ARGB.
 */
static uint32_t *local_draw(struct text_font *f, const struct proto_text *t, const char *utf8,
			    struct raster_rect clip)
{
	uint32_t *px = malloc(sizeof(uint32_t) * W * H);
	struct raster_surface s = {px, W, H, W, clip, NULL};
	struct raster_style st = raster_style_default();
	struct text_params p = text_params_default(f);
	struct raster_ctx *ctx = raster_ctx_create();
	struct text_layout *l = NULL;
	const char *why = NULL;
	uint32_t next = 0;

	for (int i = 0; i < W * H; i++)
		px[i] = BG;
	st.color = FG;
	p.size = t->size;
	p.x = t->x;
	p.y = t->y;
	memcpy(p.m, t->m, sizeof(p.m));
	p.align = (enum text_align)t->align;
	p.baseline = (enum text_baseline)t->baseline;
	p.dir = (enum text_direction)t->direction;
	p.hinting = (enum text_hinting)t->hinting;
	CHECK(text_layout_make(engine, &p, utf8, t->len, &l, &why) == 0, "local layout: %s",
	      why ? why : "");
	CHECK(!l || text_draw(engine, ctx, &s, l, &st, &next, UINT64_MAX) == 0, "local draw");
	text_layout_destroy(l);
	raster_ctx_destroy(ctx);
	return px;
}

/* Clear to BG, draw t in FG, present: the front page, read into *f. */
static bool draw_and_read(struct client *c, const struct proto_text *t, const char *utf8,
			  struct front *f)
{
	client_clear(c, BG);
	client_color(c, FG);
	text(c, t, utf8);
	return client_present_wait(c) && front_read(&d, f) == 0;
}

/* The front page's pixels against a local surface: how many differ, and by how much at most. */
static int compare(const struct front *f, const uint32_t *px, int *worst)
{
	int n = 0;

	*worst = 0;
	for (int i = 0; i < W * H; i++) {
		int e = pixel_diff(f->xrgb[i], px[i] & 0xffffff);

		n += e > 0;
		*worst = e > *worst ? e : *worst;
	}
	return n;
}

static struct raster_rect all(void)
{
	return raster_rect_of_size(W, H);
}

static void text_draws_what_the_engine_draws(void)
{
	static const char *const lines[] = {
		"Hamburgefonstiv AVAWAY ffi 0123",
		"\xc3\x85ngstr\xc3\xb6m \xe2\x80\x94 na\xc3\xafve caf\xc3\xa9",
		"\xd8\xa7\xd9\x84\xd8\xb9\xd8\xb1\xd8\xa8\xd9\x8a\xd8\xa9",	/* Arabic, right to left */
	};
	struct client *c = client_open(&d);
	struct text_font *f = local_font(sans_path, sans_index);
	double c30 = cos(0.5), s30 = sin(0.5);

	CHECK(c && (c->welcome.caps & PROTO_CAPS_TEXT), "WELCOME lacks PROTO_CAPS_TEXT");
	font_open(c, 1, PROTO_FONT_PATTERN, "DejaVu Sans", 0);
	for (size_t i = 0; c && f && i < 3 * sizeof(lines) / sizeof(lines[0]); i++) {
		const char *u = lines[i % 3];
		struct proto_text t = text_of(1, 11 + 9.37 * (double)i, 6.3 + i, 40 + 9 * (double)i,
					      strlen(u));
		struct front fr;
		uint32_t *px;
		int worst, n;

		if (i >= 3) {
			/* turned about the origin and stretched; right-aligned and centred */
			t.m[0] = c30 * (i % 2 ? 1 : 0.7), t.m[1] = -s30;
			t.m[2] = s30 * (i % 2 ? 1 : 0.7), t.m[3] = c30;
			t.x = 160, t.y = 80;
			t.align = (uint32_t)(i % 2 ? PROTO_ALIGN_CENTER : PROTO_ALIGN_RIGHT);
			t.baseline = (uint32_t)(i % 4);
		}
		if (i >= 6)
			t.hinting = PROTO_HINT_LIGHT;
		CHECK(draw_and_read(c, &t, u, &fr), "line %zu not drawn", i);
		px = local_draw(f, &t, u, all());
		n = compare(&fr, px, &worst);
		CHECK(n == 0, "line %zu: %d pixels differ from the engine's, by up to %d", i, n, worst);
		free(px);
		front_free(&fr);
	}
	CHECK(c && client_answer(c).errors == 0, "refusals: %s", client_answer(c).text);
	text_font_destroy(f);
	client_close(c);
}

/* A long text at a large size is drawn in many slices over many loop turns: every glyph lands. */
static void a_text_in_slices_draws_every_glyph(void)
{
	struct client *c = client_open(&d);
	struct text_font *f = local_font(sans_path, sans_index);
	char *u = malloc(8192);
	struct proto_text t;
	struct front fr;
	uint32_t *px;
	int worst, n;

	for (int i = 0; i < 4095; i++)
		u[i] = (char)('!' + (i * 7) % 90);
	u[4095] = 0;
	/* 4095 glyphs at 90 px turned 80 degrees, each a mask of its own position */
	t = text_of(1, 90, 5, 5, 4095);
	t.m[0] = cos(1.4), t.m[1] = -sin(1.4), t.m[2] = sin(1.4), t.m[3] = cos(1.4);
	font_open(c, 1, PROTO_FONT_FILE, sans_path, sans_index);
	CHECK(draw_and_read(c, &t, u, &fr), "not drawn");
	px = local_draw(f, &t, u, all());
	n = compare(&fr, px, &worst);
	CHECK(n == 0, "%d pixels differ from the engine's, by up to %d", n, worst);
	CHECK(client_answer(c).errors == 0, "refused: %s", client_answer(c).text);
	free(px);
	front_free(&fr);
	/* an o under 3,000 combining acutes at 120 px: the same mask blended 3,000 times */
	u[0] = 'o';
	for (int i = 0; i < 3000; i++)
		memcpy(u + 1 + 2 * i, "\xcc\x81", 2);
	t = text_of(1, 120, 100, 140, 6001);
	CHECK(draw_and_read(c, &t, u, &fr), "marks not drawn");
	px = local_draw(f, &t, u, all());
	n = compare(&fr, px, &worst);
	CHECK(n == 0, "marks: %d pixels differ from the engine's, by up to %d", n, worst);
	CHECK(client_answer(c).errors == 0, "marks refused: %s", client_answer(c).text);
	free(px);
	front_free(&fr);
	free(u);
	text_font_destroy(f);
	client_close(c);
}

static void the_ink_box_holds_every_changed_pixel(void)
{
	static const char *const lines[] = {"Quixotic jab, 42!", "gyp\xc3\x85\xc3\x87",
					    "\xd8\xb3\xd9\x84\xd8\xa7\xd9\x85"};
	struct client *c = client_open(&d);

	font_open(c, 3, PROTO_FONT_PATTERN, "DejaVu Sans", 0);
	for (size_t i = 0; c && i < 6; i++) {
		const char *u = lines[i % 3];
		struct proto_text t = text_of(3, 17 + 5.5 * (double)i, 30.25, 100.5, strlen(u));
		struct proto_text_extents e;
		struct front fr;
		int x0 = W, y0 = H, x1 = -1, y1 = -1, outside = 0;

		if (i >= 3)
			t.m[0] = 0.9, t.m[1] = -0.4, t.m[2] = 0.4, t.m[3] = 0.9;
		/* moved so that its ink box is centred on the screen, wholly on it */
		e = measure(c, t, u);
		t.x += W / 2.0 - (e.ink_x0 + e.ink_x1) / 2;
		t.y += H / 2.0 - (e.ink_y0 + e.ink_y1) / 2;
		e = measure(c, t, u);
		CHECK(e.ink_x0 >= 1 && e.ink_y0 >= 1 && e.ink_x1 <= W - 1 && e.ink_y1 <= H - 1,
		      "line %zu: its ink [%g %g %g %g] does not fit the screen", i, e.ink_x0,
		      e.ink_y0, e.ink_x1, e.ink_y1);
		CHECK(draw_and_read(c, &t, u, &fr), "line %zu not drawn", i);
		for (int y = 0; y < H; y++)
			for (int x = 0; x < W; x++) {
				if ((fr.xrgb[y * W + x] & 0xffffff) == (BG & 0xffffff))
					continue;
				x0 = x < x0 ? x : x0, y0 = y < y0 ? y : y0;
				x1 = x > x1 ? x : x1, y1 = y > y1 ? y : y1;
				outside += !(x + 1 > e.ink_x0 && x < e.ink_x1 && y + 1 > e.ink_y0 &&
					     y < e.ink_y1);
			}
		CHECK(x1 >= 0 && outside == 0, "line %zu: %d changed pixels outside the ink box", i,
		      outside);
		/* the ink box is tight: its edges within a pixel of the changed ones' */
		CHECK(fabs(e.ink_x0 - x0) <= 1 && fabs(e.ink_y0 - y0) <= 1 &&
			      fabs(e.ink_x1 - (x1 + 1)) <= 1 && fabs(e.ink_y1 - (y1 + 1)) <= 1,
		      "line %zu: ink [%g %g %g %g], pixels [%d %d %d %d]", i, e.ink_x0, e.ink_y0,
		      e.ink_x1, e.ink_y1, x0, y0, x1 + 1, y1 + 1);
		CHECK(e.glyphs > 0 && e.ascent > 0 && e.descent > 0 && e.advance_x > 0,
		      "line %zu: glyphs %u ascent %g descent %g advance %g", i, e.glyphs, e.ascent,
		      e.descent, e.advance_x);
		front_free(&fr);
	}
	client_close(c);
}

static void a_clip_cuts_nothing_outside_it(void)
{
	const char *u = "Clipped WAVE text";
	struct client *c = client_open(&d);
	struct proto_text t = text_of(2, 48, 8, 90, strlen(u));
	struct proto_set_clip k = {40, 30, 150, 50};
	struct front whole, clipped;
	int wrong_out = 0, wrong_in = 0;

	font_open(c, 2, PROTO_FONT_PATTERN, "DejaVu Sans", 0);
	CHECK(draw_and_read(c, &t, u, &whole), "not drawn");
	client_clear(c, BG);
	client_send(c, PROTO_SET_CLIP, 0, &k, sizeof(k), NULL, 0);
	client_color(c, FG);
	text(c, &t, u);
	CHECK(client_present_wait(c) && front_read(&d, &clipped) == 0, "clipped not drawn");
	for (int y = 0; y < H; y++)
		for (int x = 0; x < W; x++) {
			bool in = x >= 40 && x < 190 && y >= 30 && y < 80;
			uint32_t p = clipped.xrgb[y * W + x] & 0xffffff;

			if (!in)
				wrong_out += p != (BG & 0xffffff);
			else
				wrong_in += pixel_diff(p, whole.xrgb[y * W + x]) > 0;
		}
	CHECK(wrong_out == 0, "%d pixels changed outside the clip", wrong_out);
	CHECK(wrong_in == 0, "%d pixels inside the clip differ from the unclipped text", wrong_in);
	front_free(&whole);
	front_free(&clipped);
	client_close(c);
}

/* The next refusal: its code, and its text holding words. */
static void refused(struct client *c, uint32_t code, const char *words, const char *what)
{
	struct answer a = client_answer(c);

	CHECK(a.errors == 1 && a.code == code && strstr(a.text, words),
	      "%s: %d errors, code %u (%s), \"%s\", wanted %u \"%s\"", what, a.errors, a.code,
	      proto_error_name(a.code), a.text, code, words);
}

static void refusals_name_what_is_wrong(void)
{
	struct client *c = client_open(&d);
	struct proto_text t = text_of(7, 20, 10, 50, 5);
	double t0;

	text(c, &t, "hello");
	refused(c, PROTO_ERR_STATE, "text: font 7 does not exist", "a font never opened");
	t.token = 5;
	client_send(c, PROTO_TEXT_MEASURE, 0, &t, sizeof(t), "hello", 5);
	refused(c, PROTO_ERR_STATE, "text_measure: font 7 does not exist", "measure, no font");
	client_send(c, PROTO_FONT_CLOSE, 0, &(struct proto_font_close){7}, 4, NULL, 0);
	refused(c, PROTO_ERR_STATE, "font 7 does not exist", "closing a font never opened");
	font_open(c, 7, PROTO_FONT_PATTERN, "DejaVu Sans", 0);
	t = text_of(7, 20, 10, 50, 5);
	t.fallback = 8;
	text(c, &t, "hello");
	refused(c, PROTO_ERR_STATE, "fallback font 8 does not exist", "a fallback never opened");
	t = text_of(7, 0, 10, 50, 5);
	text(c, &t, "hello");
	refused(c, PROTO_ERR_BAD_VALUE, "size", "size 0");
	t = text_of(7, 1e6, 10, 50, 5);
	text(c, &t, "hello");
	refused(c, PROTO_ERR_LIMIT, "over 4096", "size 1e6");
	t = text_of(7, 2000, 10, 50, 5);
	t.m[0] = t.m[3] = 3;
	text(c, &t, "hello");
	refused(c, PROTO_ERR_LIMIT, "over 4096", "size 2000 scaled 3 times");
	t = text_of(7, 20, 10, 50, 17);
	text(c, &t, "valid, then \xff!!!!");
	refused(c, PROTO_ERR_BAD_VALUE, "invalid UTF-8 at byte 12", "a stray byte at 12");
	t = text_of(7, 20, 10, 50, 6);
	text(c, &t, "ab\xc0\xafzz");
	refused(c, PROTO_ERR_BAD_VALUE, "invalid UTF-8 at byte 2", "an overlong '/' at 2");
	t = text_of(7, 20, 10, 50, 4);
	text(c, &t, "abc\xe2");
	refused(c, PROTO_ERR_BAD_VALUE, "invalid UTF-8 at byte 3", "cut short at 3");
	t = text_of(7, 20, 10, 50, 5);
	t.token = 9;
	client_send(c, PROTO_TEXT_MEASURE, 0, &t, sizeof(t), "\xed\xa0\x80zz", 5);
	refused(c, PROTO_ERR_BAD_VALUE, "invalid UTF-8 at byte 0", "a surrogate measured");
	t0 = now_ms();
	font_open(c, 9, PROTO_FONT_PATTERN, "No Such Family At All 1234:weight=black", 0);
	/* fontconfig falls back to some font; either way the answer is an open or a refusal */
	CHECK(client_answer(c).synced, "a pattern not answered");
	CHECK_TIME(now_ms() - t0 < 5000, "a pattern took %.0f ms", now_ms() - t0);
	font_open(c, 9, PROTO_FONT_FILE, "/no/such/font.ttf", 0);
	refused(c, PROTO_ERR_BAD_VALUE, "cannot open: No such file", "a missing file");
	font_open(c, 9, PROTO_FONT_FILE, "/", 0);
	refused(c, PROTO_ERR_BAD_VALUE, "not a regular file", "a directory");
	font_open(c, 9, PROTO_FONT_FILE, "/dev/zero", 0);
	refused(c, PROTO_ERR_BAD_VALUE, "not a regular file", "a device");
	font_open(c, 9, PROTO_FONT_FILE, "/etc/hostname", 0);
	refused(c, PROTO_ERR_BAD_VALUE, "not a font", "a file that is not a font");
	font_open(c, 9, PROTO_FONT_FILE, "fonts/relative.ttf", 0);
	refused(c, PROTO_ERR_BAD_VALUE, "not absolute", "a relative path");
	font_open(c, 9, PROTO_FONT_FILE, sans_path, 77);
	refused(c, PROTO_ERR_BAD_VALUE, "font_open:", "a face index the file lacks");
	client_close(c);
}

/* A FIFO nobody writes: opened non-blocking, refused at once, the daemon serving on. */
static void a_fifo_is_refused_at_once(void)
{
	struct client *c = client_open(&d);
	char path[256];
	double t0;

	snprintf(path, sizeof(path), "%s/font.fifo", d.dir);
	CHECK(mkfifo(path, 0666) == 0, "mkfifo: %s", strerror(errno));
	t0 = now_ms();
	font_open(c, 4, PROTO_FONT_FILE, path, 0);
	refused(c, PROTO_ERR_BAD_VALUE, "not a regular file", "a FIFO");
	CHECK_TIME(now_ms() - t0 < 1000, "the FIFO took %.0f ms to refuse", now_ms() - t0);
	unlink(path);
	client_close(c);
}

static int sealed_memfd(const uint8_t *b, size_t len, size_t offset, unsigned seals)
{
	int fd = memfd_create("font", MFD_CLOEXEC | MFD_ALLOW_SEALING);

	if (fd < 0 || ftruncate(fd, (off_t)(offset + len)) < 0 ||
	    pwrite(fd, b, len, (off_t)offset) != (ssize_t)len ||
	    (seals && fcntl(fd, F_ADD_SEALS, seals) < 0)) {
		CHECK(0, "memfd: %s", strerror(errno));
		if (fd >= 0)
			close(fd);
		return -1;
	}
	return fd;
}

static void memfd_fonts_need_both_seals(void)
{
	static const char *u = "memfd AVA";
	struct client *c = client_open(&d);
	size_t len = 0;
	uint8_t *b = file_bytes(sans_path, &len);
	struct proto_font_memfd m = {5, sans_index, 4096 + 12, len};
	struct proto_text t = text_of(5, 33, 12, 100, strlen(u));
	struct front from_file, from_memfd;
	int fd, worst;

	CHECK(b && len > 0, "cannot read %s", sans_path);
	if (!b || !c) {
		client_close(c);
		return;
	}
	fd = sealed_memfd(b, len, m.offset, 0);
	client_send_fds(c, PROTO_FONT_MEMFD, &m, sizeof(m), &fd, 1);
	refused(c, PROTO_ERR_BAD_VALUE, "not sealed against shrinking", "no seals");
	close(fd);
	fd = sealed_memfd(b, len, m.offset, F_SEAL_SHRINK);
	client_send_fds(c, PROTO_FONT_MEMFD, &m, sizeof(m), &fd, 1);
	refused(c, PROTO_ERR_BAD_VALUE, "not sealed against writing", "F_SEAL_SHRINK only");
	close(fd);
	fd = sealed_memfd(b, len, m.offset, F_SEAL_WRITE);
	client_send_fds(c, PROTO_FONT_MEMFD, &m, sizeof(m), &fd, 1);
	refused(c, PROTO_ERR_BAD_VALUE, "not sealed against shrinking", "F_SEAL_WRITE only");
	close(fd);
	fd = sealed_memfd(b, len - 1, m.offset, F_SEAL_SHRINK | F_SEAL_WRITE);
	client_send_fds(c, PROTO_FONT_MEMFD, &m, sizeof(m), &fd, 1);
	refused(c, PROTO_ERR_BAD_VALUE, "smaller than its font", "a byte short");
	close(fd);
	client_send_fds(c, PROTO_FONT_MEMFD, &m, sizeof(m), NULL, 0);
	refused(c, PROTO_ERR_BAD_VALUE, "no descriptor", "no descriptor");
	fd = open(sans_path, O_RDONLY | O_CLOEXEC);
	client_send_fds(c, PROTO_FONT_MEMFD, &m, sizeof(m), &fd, 1);
	refused(c, PROTO_ERR_BAD_VALUE, "not a memfd", "a plain file");
	close(fd);
	/* both seals: it draws what the file does */
	fd = sealed_memfd(b, len, m.offset, F_SEAL_SHRINK | F_SEAL_WRITE | F_SEAL_GROW);
	client_send_fds(c, PROTO_FONT_MEMFD, &m, sizeof(m), &fd, 1);
	close(fd);
	CHECK(client_answer(c).errors == 0, "a sealed memfd refused: %s", client_answer(c).text);
	CHECK(draw_and_read(c, &t, u, &from_memfd), "memfd text not drawn");
	font_open(c, 5, PROTO_FONT_FILE, sans_path, sans_index);
	CHECK(draw_and_read(c, &t, u, &from_file), "file text not drawn");
	CHECK(compare(&from_file, from_memfd.xrgb, &worst) == 0,
	      "the memfd's font draws other pixels than the file's (by %d)", worst);
	front_free(&from_file);
	front_free(&from_memfd);
	free(b);
	client_close(c);
}

static void a_font_id_in_use_is_replaced(void)
{
	const char *u = "Replaced";
	struct client *c = client_open(&d);
	struct text_font *bold = local_font(bold_path, bold_index);
	struct proto_text t = text_of(6, 40, 0, 0, strlen(u));
	struct proto_text_extents sans, replaced;
	struct text_params p = text_params_default(bold);
	struct text_layout *l = NULL;
	struct text_extents e = {0};
	const char *why;

	font_open(c, 6, PROTO_FONT_FILE, sans_path, sans_index);
	sans = measure(c, t, u);
	font_open(c, 6, PROTO_FONT_FILE, bold_path, bold_index);
	replaced = measure(c, t, u);
	p.size = 40;
	if (bold && text_layout_make(engine, &p, u, strlen(u), &l, &why) == 0)
		text_layout_extents(l, &e);
	CHECK(replaced.advance_x == e.advance_x && replaced.ink_x1 == e.ink_x1,
	      "the replaced font measures %g, the bold one %g", replaced.advance_x, e.advance_x);
	CHECK(sans.advance_x != replaced.advance_x, "the same advance %g before and after",
	      sans.advance_x);
	CHECK(client_answer(c).errors == 0, "refused: %s", client_answer(c).text);
	text_layout_destroy(l);
	text_font_destroy(bold);
	client_close(c);
}

static void fonts_count_in_stats_and_their_number_is_bounded(void)
{
	struct client *c = client_open(&d);
	struct stat st;
	struct proto_stats_data s0, s1, s2, s3;
	int refusals = 0;

	CHECK(stat(sans_path, &st) == 0, "stat %s", sans_path);
	s0 = stats(c);
	font_open(c, 11, PROTO_FONT_FILE, sans_path, sans_index);
	s1 = stats(c);
	CHECK(s1.total >= s0.total + (uint64_t)st.st_size,
	      "a font of %lld bytes raised the total from %llu to %llu", (long long)st.st_size,
	      (unsigned long long)s0.total, (unsigned long long)s1.total);
	font_open(c, 11, PROTO_FONT_FILE, sans_path, sans_index);
	s2 = stats(c);
	CHECK(s2.total == s1.total, "replacing a font with itself changed the total %llu -> %llu",
	      (unsigned long long)s1.total, (unsigned long long)s2.total);
	client_send(c, PROTO_FONT_CLOSE, 0, &(struct proto_font_close){11}, 4, NULL, 0);
	s3 = stats(c);
	CHECK(s3.total == s0.total, "closed, the total is %llu, not %llu",
	      (unsigned long long)s3.total, (unsigned long long)s0.total);
	for (uint32_t id = 1; id <= PROTO_MAX_FONTS; id++)
		font_open(c, 1000 + id, PROTO_FONT_FILE, sans_path, sans_index);
	CHECK(client_answer(c).errors == 0, "64 fonts refused: %s", client_answer(c).text);
	font_open(c, 2000, PROTO_FONT_FILE, sans_path, sans_index);
	refused(c, PROTO_ERR_LIMIT, "too many fonts", "a 65th font");
	font_open(c, 1001, PROTO_FONT_FILE, bold_path, bold_index);
	refusals = client_answer(c).errors;
	CHECK(refusals == 0, "replacing one of 64 refused");
	client_send(c, PROTO_FONT_CLOSE, 0, &(struct proto_font_close){1064}, 4, NULL, 0);
	font_open(c, 2000, PROTO_FONT_FILE, sans_path, sans_index);
	CHECK(client_answer(c).errors == 0, "a font after one closed refused");
	client_close(c);
}

int main(void)
{
	engine = text_engine_create(TEXT_CACHE_DEFAULT);
	if (!engine || !match("DejaVu Sans", sans_path, &sans_index) ||
	    !match("DejaVu Sans:bold", bold_path, &bold_index) ||
	    daemon_start(&d, "320x160", NULL) < 0) {
		printf("not ok - start (engine, fonts or daemon)\n");
		return 1;
	}
	RUN(text_draws_what_the_engine_draws);
	RUN(a_text_in_slices_draws_every_glyph);
	RUN(the_ink_box_holds_every_changed_pixel);
	RUN(a_clip_cuts_nothing_outside_it);
	RUN(refusals_name_what_is_wrong);
	RUN(a_fifo_is_refused_at_once);
	RUN(memfd_fonts_need_both_seals);
	RUN(a_font_id_in_use_is_replaced);
	RUN(fonts_count_in_stats_and_their_number_is_bounded);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	text_engine_destroy(engine);
	return check_done();
}
