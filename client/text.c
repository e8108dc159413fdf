// SPDX-License-Identifier: MIT
/*
 * Fonts and text: a font opened by the daemon from a path or a fontconfig
 * pattern, or from bytes the client passes in a sealed memfd; closing it;
 * a line of text drawn, or measured in a round trip answered by one
 * TEXT_EXTENTS whose token is the request's number.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "client.h"

_Static_assert(RD_MAX_FONT_NAME == PROTO_MAX_FONT_NAME && RD_MAX_FONT_BYTES == PROTO_MAX_FONT_BYTES &&
		       RD_MAX_TEXT == PROTO_MAX_TEXT && (int)RD_MAX_TEXT_SIZE == (int)PROTO_MAX_TEXT_SIZE,
	       "text limits");
_Static_assert((int)RD_ALIGN_RIGHT == (int)PROTO_ALIGN_RIGHT, "alignments");
_Static_assert((int)RD_BASELINE_BOTTOM == (int)PROTO_BASELINE_BOTTOM, "baselines");
_Static_assert((int)RD_DIR_RTL == (int)PROTO_DIR_RTL, "directions");
_Static_assert((int)RD_HINT_LIGHT == (int)PROTO_HINT_LIGHT, "hinting");
_Static_assert(RD_CAPS_TEXT == PROTO_CAPS_TEXT, "caps");

/* FONT_OPEN of a path (absolute) or a pattern. */
static int font_open(struct rd_conn *c, uint32_t id, uint32_t kind, const char *name,
		     uint32_t index)
{
	size_t len = name ? strnlen(name, RD_MAX_FONT_NAME + 1) : 0;
	struct proto_font_open m = {id, kind, index, (uint32_t)len};

	if (c->fatal)
		return c->fatal;
	if (!id || !len || len > RD_MAX_FONT_NAME || (kind == PROTO_FONT_FILE && name[0] != '/'))
		return -EINVAL;
	return conn_queue(c, PROTO_FONT_OPEN, 0, &m, sizeof(m), name, len);
}

int rd_font_open(struct rd_conn *c, uint32_t id, const char *path, uint32_t index)
{
	return font_open(c, id, PROTO_FONT_FILE, path, index);
}

int rd_font_match(struct rd_conn *c, uint32_t id, const char *pattern)
{
	return font_open(c, id, PROTO_FONT_PATTERN, pattern, 0);
}

int rd_font_memfd(struct rd_conn *c, uint32_t id, int fd, uint64_t offset, uint64_t length,
		  uint32_t index)
{
	struct proto_font_memfd m = {id, index, offset, length};

	if (c->fatal)
		return c->fatal;
	if (!id || fd < 0 || !length || length > RD_MAX_FONT_BYTES)
		return -EINVAL;
	/* a descriptor that is not open would fail the write, and the connection with it */
	if (fcntl(fd, F_GETFD) < 0)
		return -EBADF;
	return conn_queue_fd(c, PROTO_FONT_MEMFD, &m, sizeof(m), fd);
}

/* A memfd holding the len bytes, sealed against any change: the descriptor, or -errno. */
static int sealed_copy(const void *bytes, size_t len)
{
	const uint8_t *p = bytes;
	int fd = memfd_create("rasterd-font", MFD_CLOEXEC | MFD_ALLOW_SEALING), err;
	size_t done = 0;
	ssize_t n;

	if (fd < 0)
		return -errno;
	while (done < len) {
		n = write(fd, p + done, len - done);
		if (n < 0 && errno == EINTR)
			continue;
		if (n == 0)
			errno = EIO;
		if (n <= 0)
			goto close_fd;
		done += (size_t)n;
	}
	if (fcntl(fd, F_ADD_SEALS, F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_WRITE) < 0)
		goto close_fd;
	return fd;
close_fd:
	err = -errno;
	close(fd);
	return err;
}

int rd_font_data(struct rd_conn *c, uint32_t id, const void *bytes, size_t len, uint32_t index)
{
	int fd, ret;

	if (c->fatal)
		return c->fatal;
	if (!id || !bytes || !len || len > RD_MAX_FONT_BYTES)
		return -EINVAL;
	fd = sealed_copy(bytes, len);
	if (fd < 0)
		return fd;
	ret = rd_font_memfd(c, id, fd, 0, len, index);
	close(fd);
	return ret;
}

int rd_font_close(struct rd_conn *c, uint32_t id)
{
	struct proto_font_close m = {id};

	if (c->fatal)
		return c->fatal;
	if (!id)
		return -EINVAL;
	return conn_queue(c, PROTO_FONT_CLOSE, 0, &m, sizeof(m), NULL, 0);
}

struct rd_text_style rd_text_style_default(uint32_t font)
{
	return (struct rd_text_style){
		.font = font,
		.size = 16,
		.m = {1, 0, 0, 1},
		.align = RD_ALIGN_START,
		.baseline = RD_BASELINE_ALPHABETIC,
		.direction = RD_DIR_AUTO,
		.hinting = RD_HINT_NONE,
	};
}

/*
 * The TEXT payload of the call's arguments, or false for what rd_text()
 * refuses with -EINVAL. Whether the size stays within RD_MAX_TEXT_SIZE
 * after the matrix, and whether the font is open, are the daemon's to say.
 */
static bool text_payload(double x, double y, const char *utf8, size_t len,
			 const struct rd_text_style *s, struct proto_text *m)
{
	size_t lang = 0;

	if (!s || (!utf8 && len) || len > RD_MAX_TEXT || !s->font || !(s->size > 0) ||
	    !isfinite(s->size) || !isfinite(x) || !isfinite(y))
		return false;
	for (int i = 0; i < 4; i++)
		if (!isfinite(s->m[i]))
			return false;
	if ((unsigned)s->align > RD_ALIGN_RIGHT || (unsigned)s->baseline > RD_BASELINE_BOTTOM ||
	    (unsigned)s->direction > RD_DIR_RTL || (unsigned)s->hinting > RD_HINT_LIGHT)
		return false;
	if (s->language)
		lang = strnlen(s->language, PROTO_TEXT_LANGUAGE);
	if (lang >= PROTO_TEXT_LANGUAGE)
		return false;
	*m = (struct proto_text){
		.font = s->font,
		.fallback = s->fallback,
		.size = s->size,
		.x = x,
		.y = y,
		.m = {s->m[0], s->m[1], s->m[2], s->m[3]},
		.align = (uint32_t)s->align,
		.baseline = (uint32_t)s->baseline,
		.direction = (uint32_t)s->direction,
		.hinting = (uint32_t)s->hinting,
		.len = (uint32_t)len,
	};
	if (lang)
		memcpy(m->language, s->language, lang);
	return true;
}

int rd_text(struct rd_conn *c, double x, double y, const char *utf8, size_t len,
	    const struct rd_text_style *style)
{
	struct proto_text m;

	if (c->fatal)
		return c->fatal;
	if (!text_payload(x, y, utf8, len, style, &m))
		return -EINVAL;
	return conn_queue(c, PROTO_TEXT, 0, &m, sizeof(m), utf8, len);
}

/* The answer awaited by rd_text_measure. */
struct extents_reply {
	struct conn_reply reply; /* first: take_extents() gets the target from it */
	struct rd_text_extents *out;
};

/* One TEXT_EXTENTS answers, and it carries the request's number as its token. */
static int take_extents(struct conn_reply *r, const struct proto_event *ev)
{
	const struct proto_text_extents *e = &ev->u.text_extents;
	struct extents_reply *x = (struct extents_reply *)r;

	if (e->token != r->request)
		return -EPROTO;
	*x->out = (struct rd_text_extents){
		.advance_x = e->advance_x,
		.advance_y = e->advance_y,
		.ink_x0 = e->ink_x0,
		.ink_y0 = e->ink_y0,
		.ink_x1 = e->ink_x1,
		.ink_y1 = e->ink_y1,
		.ascent = e->ascent,
		.descent = e->descent,
		.line_gap = e->line_gap,
		.glyphs = e->glyphs,
	};
	r->result = 0;
	return 0;
}

int rd_text_measure(struct rd_conn *c, double x, double y, const char *utf8, size_t len,
		    const struct rd_text_style *style, struct rd_text_extents *out,
		    struct rd_error *err)
{
	struct extents_reply w = {.out = out};
	struct proto_text m;
	int ret;

	if (err)
		*err = (struct rd_error){0};
	if (!out)
		return -EINVAL;
	*out = (struct rd_text_extents){0};
	if (c->fatal)
		return c->fatal;
	if (!text_payload(x, y, utf8, len, style, &m))
		return -EINVAL;
	m.token = c->requests + 1;
	ret = conn_queue(c, PROTO_TEXT_MEASURE, 0, &m, sizeof(m), utf8, len);
	if (ret < 0)
		return ret;
	w.reply = (struct conn_reply){
		.opcode = PROTO_TEXT_EXTENTS, .take = take_extents, .error = err};
	ret = events_await(c, &w.reply);
	if (ret < 0)
		*out = (struct rd_text_extents){0};
	return ret;
}
