// SPDX-License-Identifier: MIT
/*
 * Textures and the images drawn from them: a texture made in the daemon's
 * memory and its texels sent in bands of rows that each fit one message,
 * a texture of a memfd (its descriptor passed with the request), damage,
 * freeing, the texture of meshes, and IMAGE draws of a rectangle or a
 * quad, whose corners travel as float32 when they are floats exactly.
 */
#include <errno.h>
#include <fcntl.h>
#include <string.h>

#include "client.h"

_Static_assert((int)RD_TEXEL_A8 == (int)PROTO_TEXEL_A8, "texel formats");
_Static_assert((int)RD_FILTER_TRILINEAR == (int)PROTO_FILTER_TRILINEAR, "filters");
_Static_assert((int)RD_WRAP_MIRROR == (int)PROTO_WRAP_MIRROR, "wraps");
_Static_assert(RD_CAPS_TEXTURE == PROTO_CAPS_TEXTURE && RD_CAPS_BLEND == PROTO_CAPS_BLEND,
	       "caps");

/* A texture's size and format as the wire allows them. */
static bool texture_ok(uint32_t id, uint32_t w, uint32_t h, enum rd_texel_format format)
{
	return id && w && h && w <= PROTO_MAX_TEXTURE_DIM && h <= PROTO_MAX_TEXTURE_DIM &&
	       proto_texel_bpp((uint32_t)format);
}

/* A rectangle of a texture as the wire allows it: non-empty, inside 16384 x 16384. */
static bool rect_ok(uint32_t id, uint32_t x, uint32_t y, uint32_t w, uint32_t h)
{
	return id && w && h && w <= PROTO_MAX_TEXTURE_DIM && h <= PROTO_MAX_TEXTURE_DIM &&
	       x <= PROTO_MAX_TEXTURE_DIM - w && y <= PROTO_MAX_TEXTURE_DIM - h;
}

/*
 * Bytes of texels one TEXTURE_DATA may carry: what the daemon's message
 * limit (the protocol's, if it reported more) leaves after the header and
 * the rectangle, down to a multiple of 4 so that the padding fits too.
 */
static size_t band_room(const struct rd_conn *c)
{
	size_t limit = c->info.max_message < PROTO_MAX_MESSAGE ? c->info.max_message
							       : PROTO_MAX_MESSAGE;
	size_t head = sizeof(struct proto_header) + sizeof(struct proto_texture_rect);

	return limit > head ? (limit - head) & ~(size_t)3 : 0;
}

/* Texels to send: w x h of format at pixels, rows stride bytes apart. */
struct texels {
	uint32_t id, format, bpp;
	uint32_t x, y, w, h;
	const uint8_t *pixels;
	size_t stride;
};

/*
 * One TEXTURE_DATA of the w x h texels at column col, row row of t (the
 * texture's x + col, y + row), packed through the scratch buffer when
 * their rows are not already one run of bytes.
 */
static int queue_piece(struct rd_conn *c, const struct texels *t, uint32_t col, uint32_t row,
		       uint32_t w, uint32_t h)
{
	struct proto_texture_rect m = {t->id, t->format, t->x + col, t->y + row, w, h};
	const uint8_t *src = t->pixels + row * t->stride + (size_t)col * t->bpp;
	size_t line = (size_t)w * t->bpp;
	uint8_t *packed;

	if (h == 1 || line == t->stride)
		return conn_queue(c, PROTO_TEXTURE_DATA, 0, &m, sizeof(m), src, line * h);
	packed = conn_scratch(c, line * h);
	if (!packed)
		return -ENOMEM;
	for (uint32_t j = 0; j < h; j++)
		memcpy(packed + j * line, src + j * t->stride, line);
	return conn_queue(c, PROTO_TEXTURE_DATA, 0, &m, sizeof(m), packed, line * h);
}

/*
 * How t is cut: bands of *rows whole rows (as many as fit one message), or,
 * for a row longer than that (only under a daemon's small message limit),
 * pieces of one row, *cols texels each (*rows 0).
 */
static void cut(const struct rd_conn *c, const struct texels *t, uint32_t *rows, uint32_t *cols)
{
	size_t room = band_room(c), line = (size_t)t->w * t->bpp;

	*rows = line > room ? 0 : room / line < t->h ? (uint32_t)(room / line) : t->h;
	*cols = *rows ? t->w : (uint32_t)(room / t->bpp);
}

/*
 * Allocate now what sending t needs (the send buffer's room for its
 * largest request, the scratch to pack rows), so that no request of it is
 * queued unless all can be: 0, -E2BIG (no texel fits a message), -ENOMEM
 * or the fatal error.
 */
static int prepare(struct rd_conn *c, const struct texels *t)
{
	size_t line = (size_t)t->w * t->bpp, largest;
	uint32_t rows, cols;

	if (band_room(c) < t->bpp)
		return -E2BIG;
	cut(c, t, &rows, &cols);
	largest = rows ? rows * line : (size_t)cols * t->bpp;
	if (rows > 1 && line != t->stride && !conn_scratch(c, largest))
		return -ENOMEM;
	return conn_reserve(c, proto_message_size(sizeof(struct proto_texture_rect), largest));
}

/* Queue t's requests as cut() cuts it. */
static int queue_texels(struct rd_conn *c, const struct texels *t)
{
	uint32_t rows, cols;
	int ret = 0;

	cut(c, t, &rows, &cols);
	for (uint32_t y = 0; rows && ret == 0 && y < t->h; y += rows)
		ret = queue_piece(c, t, 0, y, t->w, t->h - y < rows ? t->h - y : rows);
	for (uint32_t y = 0; !rows && ret == 0 && y < t->h; y++)
		for (uint32_t x = 0; ret == 0 && x < t->w; x += cols)
			ret = queue_piece(c, t, x, y, t->w - x < cols ? t->w - x : cols, 1);
	return ret;
}

int rd_texture(struct rd_conn *c, uint32_t id, uint32_t width, uint32_t height,
	       enum rd_texel_format format, const void *pixels, uint32_t stride)
{
	struct proto_texture m = {id, width, height, (uint32_t)format};
	struct texels t = {id, (uint32_t)format, proto_texel_bpp((uint32_t)format), 0, 0, width, height,
			   pixels, stride};
	int ret;

	if (c->fatal)
		return c->fatal;
	if (!texture_ok(id, width, height, format) ||
	    (pixels && stride < (uint64_t)width * t.bpp))
		return -EINVAL;
	ret = pixels ? prepare(c, &t) : 0;
	if (ret == 0)
		ret = conn_queue(c, PROTO_TEXTURE, 0, &m, sizeof(m), NULL, 0);
	if (ret < 0 || !pixels)
		return ret;
	return queue_texels(c, &t);
}

int rd_texture_update(struct rd_conn *c, uint32_t id, uint32_t x, uint32_t y, uint32_t w,
		      uint32_t h, enum rd_texel_format format, const void *pixels,
		      uint32_t stride)
{
	struct texels t = {id, (uint32_t)format, proto_texel_bpp((uint32_t)format),
			   x, y, w, h, pixels, stride};
	int ret;

	if (c->fatal)
		return c->fatal;
	if (!rect_ok(id, x, y, w, h) || !t.bpp || !pixels || stride < (uint64_t)w * t.bpp)
		return -EINVAL;
	ret = prepare(c, &t);
	return ret < 0 ? ret : queue_texels(c, &t);
}

int rd_texture_memfd(struct rd_conn *c, uint32_t id, uint32_t width, uint32_t height,
		     enum rd_texel_format format, int fd, uint64_t offset, uint32_t stride)
{
	struct proto_texture_memfd m = {id, width, height, (uint32_t)format, stride, 0, offset};

	if (c->fatal)
		return c->fatal;
	if (!texture_ok(id, width, height, format) ||
	    stride < (uint64_t)width * proto_texel_bpp((uint32_t)format) || fd < 0)
		return -EINVAL;
	/* a descriptor that is not open would fail the write, and the connection with it */
	if (fcntl(fd, F_GETFD) < 0)
		return -EBADF;
	return conn_queue_fd(c, PROTO_TEXTURE_MEMFD, &m, sizeof(m), fd);
}

int rd_texture_damage(struct rd_conn *c, uint32_t id, uint32_t x, uint32_t y, uint32_t w,
		      uint32_t h)
{
	struct proto_texture_rect m = {id, 0, x, y, w, h};

	if (c->fatal)
		return c->fatal;
	if (!rect_ok(id, x, y, w, h))
		return -EINVAL;
	return conn_queue(c, PROTO_TEXTURE_DAMAGE, 0, &m, sizeof(m), NULL, 0);
}

int rd_free_texture(struct rd_conn *c, uint32_t id)
{
	struct proto_free_texture m = {id};

	if (c->fatal)
		return c->fatal;
	if (!id)
		return -EINVAL;
	return conn_queue(c, PROTO_FREE_TEXTURE, 0, &m, sizeof(m), NULL, 0);
}

int rd_set_texture(struct rd_conn *c, uint32_t id, enum rd_filter filter, enum rd_wrap wrap_u,
		   enum rd_wrap wrap_v)
{
	struct proto_set_texture m = {id, (uint32_t)filter, (uint32_t)wrap_u, (uint32_t)wrap_v};

	return conn_queue(c, PROTO_SET_TEXTURE, 0, &m, sizeof(m), NULL, 0);
}

int rd_image_quad(struct rd_conn *c, uint32_t id, const struct rd_dpoint q[4],
		  enum rd_filter filter)
{
	struct proto_image m = {id, (uint32_t)filter};

	if (!q)
		return -EINVAL;
	return draw_queue_coords(c, PROTO_IMAGE, &m, sizeof(m), q, 8, true);
}

/*
 * The rectangle's corners, clockwise from the top-left. A negative size
 * is refused here: the quad of one negative side is out of order (the
 * daemon would refuse it), but that of two is the image turned half
 * round, which the daemon would draw.
 */
int rd_image(struct rd_conn *c, uint32_t id, double x, double y, double w, double h,
	     enum rd_filter filter)
{
	const struct rd_dpoint q[4] = {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}};

	if (c->fatal)
		return c->fatal;
	if (w < 0 || h < 0)
		return -EINVAL;
	return rd_image_quad(c, id, q, filter);
}
