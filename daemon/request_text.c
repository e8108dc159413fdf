// SPDX-License-Identifier: MIT
/*
 * The font and text requests: FONT_OPEN (a file, or a fontconfig
 * pattern), FONT_MEMFD (with its descriptor), FONT_CLOSE, TEXT and
 * TEXT_MEASURE, through the server's one text engine. What proto checked
 * (ids, kinds, lengths, sizes after the matrix, enums) is not checked
 * again; what depends on the client's fonts and memory is.
 *
 * TEXT is laid out once, costed by text_draw_cost over the layer's clip
 * through the target it is drawn through and refused (LIMIT, nothing
 * drawn) when the whole would pass BAND_REQUEST_MAX; then drawn a slice
 * of glyphs at a time, each within what the loop turn has left of
 * BAND_BUDGET, every other turn (as bands are, band.h), the layout kept
 * in the client meanwhile, its bytes counted, and the client's later
 * requests waiting. Its damage is the ink box of the glyphs (grown by a
 * pixel for the quarter-pixel rounding of their origins), inside the clip.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "band.h"
#include "clock.h"
#include "fonts.h"
#include "request.h"
#include "text.h"

int request_text_start(struct request_env *env, size_t cache_bytes)
{
	env->text = text_engine_create(cache_bytes);
	return env->text ? 0 : -errno;
}

void request_text_stop(struct request_env *env)
{
	text_engine_destroy(env->text);
	env->text = NULL;
}

/* A refusal naming font id: "opcode: font N what". */
static void refuse_font(struct client *c, uint16_t opcode, uint32_t code, const char *which,
			uint32_t id, const char *what)
{
	char text[80];

	snprintf(text, sizeof(text), "%s %u %s", which, id, what);
	request_refuse(c, opcode, code, text);
}

/*
 * What a font of id may use: the client's memory left with the font it
 * replaces given back; answered (LIMIT) and false when the table is full.
 */
static bool font_room(struct client *c, uint16_t opcode, uint32_t id, uint64_t *left)
{
	if (!fonts_find(&c->fonts, id) && c->fonts.count >= PROTO_MAX_FONTS) {
		request_refuse(c, opcode, PROTO_ERR_LIMIT, "too many fonts (64 a client)");
		return false;
	}
	*left = request_memory_left(c) + fonts_bytes_of(&c->fonts, id);
	return true;
}

/* Put an opened font under id, if what the engine made of it fits too. */
static void font_keep(struct client *c, uint16_t opcode, uint32_t id, struct font_opened f,
		      uint64_t left)
{
	if (fonts_opened_bytes(f) > left) {
		text_font_destroy(f.font);
		request_refuse(c, opcode, PROTO_ERR_LIMIT, "font over the per-client memory limit");
		return;
	}
	fonts_put(&c->fonts, id, f);
}

static void do_font_open(const struct request_env *env, struct client *c,
			 const struct proto_request *req)
{
	const struct proto_font_open *o = &req->u.font_open.f;
	char name[PROTO_MAX_FONT_NAME + 1], text[PROTO_MAX_ERROR_TEXT];
	uint32_t code, index = o->index;
	const char *why = NULL;
	struct font_opened f;
	char *path = name;
	uint64_t left;
	int err;

	if (!font_room(c, PROTO_FONT_OPEN, o->id, &left))
		return;
	memcpy(name, req->u.font_open.name, o->len);
	name[o->len] = '\0';
	if (o->kind == PROTO_FONT_PATTERN) {
		uint32_t matched;

		err = text_font_match(env->text, name, &path, &matched, &why);
		if (err < 0) {
			request_refuse(c, PROTO_FONT_OPEN, PROTO_ERR_BAD_VALUE,
				       err == -ENOENT ? "no font matches the pattern"
						      : why ? why : "fontconfig cannot parse the pattern");
			return;
		}
		index += matched;
	}
	err = fonts_open_file(env->text, path, index, left, &f, &code, text, sizeof(text));
	if (path != name)
		free(path);
	if (err < 0)
		request_refuse(c, PROTO_FONT_OPEN, code, text);
	else
		font_keep(c, PROTO_FONT_OPEN, o->id, f, left);
}

static void do_font_memfd(const struct request_env *env, struct client *c,
			  const struct proto_font_memfd *m)
{
	int fd = conn_take_fd(c->conn, sizeof(struct proto_header) + sizeof(*m));
	char text[PROTO_MAX_ERROR_TEXT];
	struct font_opened f;
	uint64_t left;
	uint32_t code;

	if (fd < 0) {
		request_refuse(c, PROTO_FONT_MEMFD, PROTO_ERR_BAD_VALUE,
			       "no descriptor came with it");
		return;
	}
	if (font_room(c, PROTO_FONT_MEMFD, m->id, &left)) {
		if (fonts_open_memfd(env->text, fd, m, left, &f, &code, text, sizeof(text)) < 0)
			request_refuse(c, PROTO_FONT_MEMFD, code, text);
		else
			font_keep(c, PROTO_FONT_MEMFD, m->id, f, left);
	}
	close(fd);
}

_Static_assert((int)PROTO_ALIGN_COUNT == (int)TEXT_ALIGN_COUNT &&
		       (int)PROTO_ALIGN_RIGHT == (int)TEXT_ALIGN_RIGHT &&
		       (int)PROTO_BASELINE_COUNT == (int)TEXT_BASELINE_COUNT &&
		       (int)PROTO_BASELINE_BOTTOM == (int)TEXT_BASELINE_BOTTOM &&
		       (int)PROTO_DIR_RTL == (int)TEXT_DIR_RTL &&
		       (int)PROTO_HINT_LIGHT == (int)TEXT_HINT_LIGHT,
	       "text enums");
_Static_assert(PROTO_MAX_TEXT == TEXT_MAX_BYTES && PROTO_MAX_FONT_BYTES == TEXT_MAX_FONT_BYTES &&
		       (int)PROTO_MAX_TEXT_SIZE == (int)TEXT_MAX_SIZE,
	       "text limits");

/* The layout of a TEXT or TEXT_MEASURE, or NULL (answered). */
static struct text_layout *lay_out(const struct request_env *env, struct client *c,
				   const struct proto_request *req)
{
	const struct proto_text *t = &req->u.text.t;
	struct text_params p = {
		.font = fonts_find(&c->fonts, t->font),
		.fallback = fonts_find(&c->fonts, t->fallback),
		.size = t->size,
		.x = t->x,
		.y = t->y,
		.m = {t->m[0], t->m[1], t->m[2], t->m[3]},
		.align = (enum text_align)t->align,
		.baseline = (enum text_baseline)t->baseline,
		.dir = (enum text_direction)t->direction,
		.hinting = (enum text_hinting)t->hinting,
		.language = t->language[0] ? t->language : NULL, /* NUL-padded (proto) */
	};
	struct text_layout *l = NULL;
	const char *why = NULL;
	char text[64];
	int err;

	if (!p.font) {
		refuse_font(c, req->opcode, PROTO_ERR_STATE, "font", t->font, "does not exist");
		return NULL;
	}
	/* the outlines fonts keep grow as glyphs are first used: past the limit, no more */
	if (!request_memory_left(c)) {
		request_refuse(c, req->opcode, PROTO_ERR_LIMIT,
			       "fonts grown over the per-client memory limit (close one)");
		return NULL;
	}
	if (t->fallback && !p.fallback) {
		refuse_font(c, req->opcode, PROTO_ERR_STATE, "fallback font", t->fallback,
			    "does not exist");
		return NULL;
	}
	err = text_layout_make(env->text, &p, req->u.text.utf8, t->len, &l, &why);
	if (err == -EILSEQ) {
		snprintf(text, sizeof(text), "invalid UTF-8 at byte %zu",
			 text_utf8_invalid(req->u.text.utf8, t->len));
		request_refuse(c, req->opcode, PROTO_ERR_BAD_VALUE, text);
	} else if (err == -ENOMEM) {
		request_refuse(c, req->opcode, PROTO_ERR_NO_MEMORY, "no memory for the layout");
	} else if (err < 0) {
		request_refuse(c, req->opcode, err == -E2BIG ? PROTO_ERR_LIMIT : PROTO_ERR_BAD_VALUE,
			       why ? why : "the text cannot be laid out");
	}
	return err < 0 ? NULL : l;
}

static void do_text_measure(const struct request_env *env, struct client *c,
			    const struct proto_request *req)
{
	struct text_layout *l = lay_out(env, c, req);
	struct text_extents e;
	struct proto_text_extents x;

	if (!l)
		return;
	if (text_layout_bytes(l) > request_memory_left(c)) {
		text_layout_destroy(l);
		request_refuse(c, PROTO_TEXT_MEASURE, PROTO_ERR_LIMIT,
			       "text layout over the per-client memory limit");
		return;
	}
	text_layout_extents(l, &e);
	text_layout_destroy(l);
	x = (struct proto_text_extents){req->u.text.t.token, e.glyphs, e.advance_x, e.advance_y,
					e.ink_x0, e.ink_y0, e.ink_x1, e.ink_y1, e.ascent, e.descent,
					e.line_gap};
	conn_send(c->conn, PROTO_TEXT_EXTENTS, 0, &x, sizeof(x), NULL, 0);
}

/* Without an engine (an environment made without one) the requests are not handled. */
static bool no_engine(const struct request_env *env, struct client *c, uint16_t opcode)
{
	if (env->text)
		return false;
	request_refuse(c, opcode, PROTO_ERR_BAD_OPCODE, "this daemon has no text engine");
	return true;
}

/* One of the requests that draw nothing; its time counts against the turn (session.c). */
static void carry_out(const struct request_env *env, struct client *c,
		      const struct proto_request *req)
{
	uint64_t t0 = clock_now_ns();

	switch (req->opcode) {
	case PROTO_FONT_OPEN:
		do_font_open(env, c, req);
		break;
	case PROTO_FONT_MEMFD:
		do_font_memfd(env, c, &req->u.font_memfd);
		break;
	case PROTO_FONT_CLOSE:
		if (!fonts_close(&c->fonts, req->u.font_close.id))
			refuse_font(c, PROTO_FONT_CLOSE, PROTO_ERR_STATE, "font",
				    req->u.font_close.id, "does not exist");
		break;
	default:
		do_text_measure(env, c, req);
		break;
	}
	c->turn_work += clock_now_ns() - t0;
}

bool request_text(const struct request_env *env, struct client *c,
		  const struct proto_request *req)
{
	if (req->opcode != PROTO_FONT_OPEN && req->opcode != PROTO_FONT_MEMFD &&
	    req->opcode != PROTO_FONT_CLOSE && req->opcode != PROTO_TEXT_MEASURE)
		return false;
	if (!no_engine(env, c, req->opcode))
		carry_out(env, c, req);
	return true;
}

static void job_end(struct client *c)
{
	text_layout_destroy(c->text.layout);
	c->text = (struct text_job){NULL, 0, 0, 0};
}

/*
 * Before TEXT's first slice: its layout made and kept, within the
 * client's memory, its cost within BAND_REQUEST_MAX, the buffers its
 * target uses allocated. False when refused (answered), nothing kept.
 */
static bool text_prepare(const struct request_env *env, struct client *c,
			 const struct proto_request *req)
{
	struct text_layout *l = lay_out(env, c, req);
	char text[96];
	uint64_t cost;

	if (!l)
		return false;
	if (text_layout_bytes(l) > request_memory_left(c)) {
		text_layout_destroy(l);
		request_refuse(c, PROTO_TEXT, PROTO_ERR_LIMIT,
			       "text layout over the per-client memory limit");
		return false;
	}
	/* through the target it will be drawn through, its buffers not made yet (not looked at) */
	cost = text_draw_cost(env->text, l, 0, text_layout_glyphs(l),
			      raster_surface_box(&c->layer.draw), request_target(c, PROTO_TEXT));
	if (cost > BAND_REQUEST_MAX) {
		text_layout_destroy(l);
		snprintf(text, sizeof(text), "text would cost %.3g, over %.3g (about 10 s) to draw",
			 (double)cost, (double)BAND_REQUEST_MAX);
		request_refuse(c, PROTO_TEXT, PROTO_ERR_LIMIT, text);
		return false;
	}
	if (!request_buffers_ready(c, req, request_memory_left(c) - text_layout_bytes(l))) {
		text_layout_destroy(l);
		return false;
	}
	c->text = (struct text_job){l, 0, text_layout_bytes(l), 0};
	return true;
}

/* The damage of the whole text, once, before its first glyph is drawn. */
static void text_damage(struct client *c)
{
	struct text_extents e;

	text_layout_extents(c->text.layout, &e);
	if (e.ink_x0 <= e.ink_x1)
		request_damage_box(c, e.ink_x0, e.ink_y0, e.ink_x1, e.ink_y1, 1);
}

/* text_draw's err answered: LIMIT over the scratch the client may use, else as named. */
static void fail_draw(struct client *c, int err)
{
	if (err == -E2BIG)
		request_refuse(c, PROTO_TEXT, PROTO_ERR_LIMIT,
			       "over the scratch it may use (the per-client memory limit)");
	else if (err == -ENOMEM)
		request_refuse(c, PROTO_TEXT, PROTO_ERR_NO_MEMORY, "out of memory while drawing");
	else
		request_refuse(c, PROTO_TEXT, PROTO_ERR_BAD_VALUE, "the text cannot be drawn");
}

bool request_text_draw(const struct request_env *env, struct client *c,
		       const struct proto_request *req)
{
	uint64_t left = c->turn_work < BAND_BUDGET ? BAND_BUDGET - c->turn_work : 1;
	uint64_t t0, took;
	size_t held;
	bool done;
	int err;

	if (no_engine(env, c, req->opcode))
		return true;
	if (!c->text.layout) {
		t0 = clock_now_ns();
		done = !text_prepare(env, c, req);
		c->turn_work += clock_now_ns() - t0;
		left = c->turn_work < BAND_BUDGET ? BAND_BUDGET - c->turn_work : 1;
		if (done)
			return true;
	}
	/* a text begun and drawn whole in this turn is a draw done at once */
	held = c->text.next == 0 ? request_scratch_bytes(env) : 0;
	request_draw_begin(env, c, req, request_memory_left(c));
	if (c->text.next == 0)
		text_damage(c);
	t0 = clock_cpu_ns();
	err = text_draw(env->text, env->raster, &c->layer.draw, c->text.layout, &c->style,
			&c->text.next, left);
	took = clock_cpu_ns() - t0;
	c->turn_work += took;
	c->text.spent_ns += took;
	done = err < 0 || c->text.next >= text_layout_glyphs(c->text.layout);
	if (err < 0)
		fail_draw(c, err);
	else if (!done && c->text.spent_ns > env->max_draw_ns)
		request_refuse(c, PROTO_TEXT, PROTO_ERR_LIMIT,
			       "draw stopped part way: over its CPU time (--max-draw-ms)");
	done = done || c->text.spent_ns > env->max_draw_ns;
	request_draw_end(env, c, done, held);
	if (done)
		job_end(c);
	return done;
}

uint64_t request_text_bytes(const struct client *c)
{
	return fonts_bytes(&c->fonts) + c->text.bytes;
}

void request_text_finish(struct client *c)
{
	job_end(c);
	fonts_finish(&c->fonts);
}
