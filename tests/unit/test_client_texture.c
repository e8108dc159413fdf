// SPDX-License-Identifier: MIT
/*
 * librasterd textures, images and blending against a fake daemon: each
 * call's requests decode (proto) to the caller's values; a texture's
 * texels, sent in bands, reassemble to the caller's bytes whatever the
 * stride, in bands of as many whole rows as fit a message (a row longer
 * than the daemon's limit in pieces of one row); a memfd reaches the peer
 * as a descriptor of the same file, once, with its request's first byte,
 * also when the socket is full; what the wire cannot carry is -EINVAL with
 * nothing sent; and each request takes one number.
 */
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "../check.h"
#include "client_peer.h"

static uint32_t buf[PROTO_MAX_MESSAGE / 4];

/* Flush and decode the next request; false unless it is valid and op. */
static bool next(struct peer_fixture *f, uint16_t op)
{
	return fixture_next(f, buf, sizeof(buf), op);
}

/* A test's own bytes: splitmix64 from seed. */
static void fill(uint8_t *p, size_t n, uint64_t seed)
{
	for (size_t i = 0; i < n; i++) {
		uint64_t z = (seed += 0x9e3779b97f4a7c15u);

		z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
		z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
		p[i] = (uint8_t)(z ^ (z >> 31));
	}
}

/* The size of the message last read into buf. */
static uint32_t message_size(void)
{
	return ((const struct proto_header *)buf)->size;
}

static void test_blend_and_sampler_state(void)
{
	struct peer_fixture f;
	uint32_t before;

	CHECK(fixture_start(&f), "fixture");
	if (!f.c)
		return;
	before = rd_last_request(f.c);
	for (int op = RD_BLEND_SRC_OVER; op <= RD_BLEND_DST_OUT; op++)
		CHECK(rd_set_blend(f.c, (enum rd_blend)op) == 0 && next(&f, PROTO_SET_BLEND) &&
			      f.r.u.set_blend.op == (uint32_t)op,
		      "blend %d", op);
	CHECK(rd_set_blend(f.c, (enum rd_blend)6) == 0 && rd_flush(f.c) == 0 &&
		      peer_read(f.peer, buf, sizeof(buf), &f.r) == PROTO_ERR_BAD_VALUE,
	      "blend 6 sent, refused by proto: the daemon's to refuse");
	CHECK(rd_set_texture(f.c, 7, RD_FILTER_TRILINEAR, RD_WRAP_REPEAT, RD_WRAP_MIRROR) == 0 &&
		      next(&f, PROTO_SET_TEXTURE) && f.r.u.set_texture.id == 7 &&
		      f.r.u.set_texture.filter == PROTO_FILTER_TRILINEAR &&
		      f.r.u.set_texture.wrap_u == PROTO_WRAP_REPEAT &&
		      f.r.u.set_texture.wrap_v == PROTO_WRAP_MIRROR,
	      "set_texture");
	CHECK(rd_set_texture(f.c, 0, RD_FILTER_NEAREST, RD_WRAP_CLAMP, RD_WRAP_CLAMP) == 0 &&
		      next(&f, PROTO_SET_TEXTURE) && f.r.u.set_texture.id == 0,
	      "set_texture 0: none");
	CHECK(rd_free_texture(f.c, 0xffffffffu) == 0 && next(&f, PROTO_FREE_TEXTURE) &&
		      f.r.u.free_texture.id == 0xffffffffu,
	      "free_texture");
	CHECK(rd_texture_damage(f.c, 3, 16383, 0, 1, 16384) == 0 && next(&f, PROTO_TEXTURE_DAMAGE) &&
		      f.r.u.texture_data.r.id == 3 && f.r.u.texture_data.r.format == 0 &&
		      f.r.u.texture_data.r.x == 16383 && f.r.u.texture_data.r.y == 0 &&
		      f.r.u.texture_data.r.w == 1 && f.r.u.texture_data.r.h == 16384 &&
		      !f.r.u.texture_data.texels,
	      "damage of the last column");
	CHECK(rd_last_request(f.c) == before + 11, "11 requests: %u", rd_last_request(f.c) - before);
	fixture_stop(&f);
}

/* Corners (x, y) as decoded, against want as float32 (f32) or as they are. */
static bool same_quad(const struct proto_request *r, const struct rd_dpoint want[4], bool f32)
{
	for (int i = 0; i < 4; i++) {
		double x = f32 ? (float)want[i].x : want[i].x, y = f32 ? (float)want[i].y : want[i].y;

		if (r->u.image.q[i].x != x || r->u.image.q[i].y != y)
			return false;
	}
	return true;
}

static void test_image_is_a_quad_in_the_smallest_encoding(void)
{
	const struct rd_dpoint rect[4] = {{10, 20.5}, {40.25, 20.5}, {40.25, 60.5}, {10, 60.5}};
	const struct rd_dpoint tenth[4] = {{0.1, 0}, {0.1 + 0.2, 0}, {0.1 + 0.2, 1e7 + 0.5},
					   {0.1, 1e7 + 0.5}};
	const struct rd_dpoint quad[4] = {{5, 1}, {90.5, 7}, {80, 70.75}, {-3.5, 60}};
	struct peer_fixture f;

	CHECK(fixture_start(&f), "fixture");
	if (!f.c)
		return;
	CHECK(rd_image(f.c, 9, 10, 20.5, 30.25, 40, RD_FILTER_NEAREST) == 0 && next(&f, PROTO_IMAGE) &&
		      !proto_request_f64(&f.r) && message_size() == 8 + 8 + 32 &&
		      f.r.u.image.i.id == 9 && f.r.u.image.i.filter == PROTO_FILTER_NEAREST &&
		      same_quad(&f.r, rect, false),
	      "a rectangle of floats: corners clockwise from the top-left, float32");
	CHECK(rd_image(f.c, 9, 0.1, 0, 0.2, 1e7 + 0.5, RD_FILTER_TRILINEAR) == 0 &&
		      next(&f, PROTO_IMAGE) && proto_request_f64(&f.r) &&
		      message_size() == 8 + 8 + 64 && f.r.u.image.i.filter == PROTO_FILTER_TRILINEAR &&
		      same_quad(&f.r, tenth, false),
	      "0.1 and 1e7 + 0.5: float64, the corners exactly x + w and y + h");
	CHECK(rd_image_quad(f.c, 2, quad, RD_FILTER_BILINEAR) == 0 && next(&f, PROTO_IMAGE) &&
		      !proto_request_f64(&f.r) && f.r.u.image.i.id == 2 && same_quad(&f.r, quad, false),
	      "a quad of floats, in its order");
	CHECK(rd_image(f.c, 1, 3, 4, 0, 0, RD_FILTER_BILINEAR) == 0 && next(&f, PROTO_IMAGE),
	      "an empty rectangle is sent: a degenerate quad, the daemon's to refuse");
	CHECK(rd_image(f.c, 1, NAN, 4, 1, 1, RD_FILTER_BILINEAR) == 0 && rd_flush(f.c) == 0 &&
		      peer_read(f.peer, buf, sizeof(buf), &f.r) == PROTO_ERR_BAD_VALUE &&
		      message_size() == 8 + 8 + 32,
	      "NaN goes as float32, refused by proto");
	CHECK(rd_image(f.c, 0, 1, 1, 1, 1, (enum rd_filter)3) == 0 && rd_flush(f.c) == 0 &&
		      peer_read(f.peer, buf, sizeof(buf), &f.r) == PROTO_ERR_BAD_VALUE,
	      "id 0 and filter 3 sent, refused by proto");
	fixture_stop(&f);
}

static void test_what_the_wire_cannot_carry_is_einval(void)
{
	const uint32_t px[4] = {0};
	const struct rd_dpoint q[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
	struct peer_fixture f;
	uint32_t before;
	int memfd = memfd_create("t", MFD_CLOEXEC);

	CHECK(fixture_start(&f) && memfd >= 0, "fixture");
	if (!f.c)
		return;
	before = rd_last_request(f.c);
	CHECK(rd_texture(f.c, 0, 1, 1, RD_TEXEL_ARGB8888, px, 4) == -EINVAL, "texture id 0");
	CHECK(rd_texture(f.c, 1, 0, 1, RD_TEXEL_ARGB8888, px, 4) == -EINVAL, "width 0");
	CHECK(rd_texture(f.c, 1, 1, 0, RD_TEXEL_ARGB8888, NULL, 0) == -EINVAL, "height 0");
	CHECK(rd_texture(f.c, 1, 16385, 1, RD_TEXEL_A8, NULL, 0) == -EINVAL, "width 16385");
	CHECK(rd_texture(f.c, 1, 1, 16385, RD_TEXEL_A8, NULL, 0) == -EINVAL, "height 16385");
	CHECK(rd_texture(f.c, 1, 1, 1, (enum rd_texel_format)0, px, 4) == -EINVAL, "format 0");
	CHECK(rd_texture(f.c, 1, 1, 1, (enum rd_texel_format)5, px, 4) == -EINVAL, "format 5");
	CHECK(rd_texture(f.c, 1, 2, 2, RD_TEXEL_ARGB8888, px, 7) == -EINVAL, "stride 7 < 8");
	CHECK(rd_texture(f.c, 1, 2, 2, RD_TEXEL_RGB565, px, 3) == -EINVAL, "565 stride 3 < 4");
	CHECK(rd_texture_update(f.c, 1, 0, 0, 1, 1, RD_TEXEL_ARGB8888, NULL, 4) == -EINVAL,
	      "update without pixels");
	CHECK(rd_texture_update(f.c, 0, 0, 0, 1, 1, RD_TEXEL_ARGB8888, px, 4) == -EINVAL,
	      "update of id 0");
	CHECK(rd_texture_update(f.c, 1, 0, 0, 0, 1, RD_TEXEL_ARGB8888, px, 4) == -EINVAL,
	      "update 0 wide");
	CHECK(rd_texture_update(f.c, 1, 16384, 0, 1, 1, RD_TEXEL_A8, px, 4) == -EINVAL,
	      "update at x 16384");
	CHECK(rd_texture_update(f.c, 1, 0xffffffffu, 0, 2, 1, RD_TEXEL_A8, px, 4) == -EINVAL,
	      "update at x 2^32 - 1, 2 wide: x + w wraps to 1");
	CHECK(rd_texture_update(f.c, 1, 0, 16383, 1, 2, RD_TEXEL_A8, px, 4) == -EINVAL,
	      "update past row 16384");
	CHECK(rd_texture_update(f.c, 1, 0, 0, 1, 1, (enum rd_texel_format)9, px, 4) == -EINVAL,
	      "update format 9");
	CHECK(rd_texture_update(f.c, 1, 0, 0, 2, 1, RD_TEXEL_ARGB8888, px, 4) == -EINVAL,
	      "update stride 4 < 8");
	CHECK(rd_texture_memfd(f.c, 1, 1, 1, RD_TEXEL_ARGB8888, -1, 0, 4) == -EINVAL, "fd -1");
	CHECK(rd_texture_memfd(f.c, 0, 1, 1, RD_TEXEL_ARGB8888, memfd, 0, 4) == -EINVAL,
	      "memfd id 0");
	CHECK(rd_texture_memfd(f.c, 1, 2, 1, RD_TEXEL_ARGB8888, memfd, 0, 7) == -EINVAL,
	      "memfd stride 7 < 8");
	CHECK(rd_texture_memfd(f.c, 1, 16385, 1, RD_TEXEL_A8, memfd, 0, 16385) == -EINVAL,
	      "memfd width 16385");
	CHECK(rd_texture_memfd(f.c, 1, 1, 1, RD_TEXEL_A8, 1000, 0, 4) == -EBADF,
	      "a descriptor that is not open");
	CHECK(rd_texture_damage(f.c, 0, 0, 0, 1, 1) == -EINVAL, "damage of id 0");
	CHECK(rd_texture_damage(f.c, 1, 0, 0, 1, 0) == -EINVAL, "damage 0 high");
	CHECK(rd_texture_damage(f.c, 1, 0, 0xffffffffu, 1, 1) == -EINVAL, "damage at y 2^32 - 1");
	CHECK(rd_free_texture(f.c, 0) == -EINVAL, "free id 0");
	CHECK(rd_image(f.c, 1, 0, 0, -1, 1, RD_FILTER_NEAREST) == -EINVAL, "image w -1");
	CHECK(rd_image(f.c, 1, 0, 0, 1, -0.5, RD_FILTER_NEAREST) == -EINVAL, "image h -0.5");
	CHECK(rd_image(f.c, 1, 0, 0, -2, -2, RD_FILTER_NEAREST) == -EINVAL,
	      "w and h negative: the image turned half round, not what was asked");
	CHECK(rd_image_quad(f.c, 1, NULL, RD_FILTER_NEAREST) == -EINVAL, "quad NULL");
	CHECK(rd_last_request(f.c) == before, "no request numbers used: %u",
	      rd_last_request(f.c) - before);
	CHECK(rd_flush(f.c) == 0 && peer_pending(f.peer) == 0, "nothing written");
	CHECK(rd_image_quad(f.c, 1, q, RD_FILTER_NEAREST) == 0 && rd_texture(f.c, 1, 1, 1,
		      RD_TEXEL_ARGB8888, NULL, 0) == 0 && rd_last_request(f.c) == before + 2,
	      "the connection still works; NULL pixels need no stride");
	fixture_stop(&f);
	close(memfd);
}

/*
 * What a peer reassembles from a texture's requests: the texture (or the
 * rectangle) w x h of bpp bytes a texel, the bands seen, each checked to
 * be as many whole rows as fit room bytes, or a piece of one row.
 */
struct assembly {
	uint32_t id, format, bpp;
	uint32_t x0, y0, w, h;
	size_t room;		/* texel bytes a message may carry */
	uint8_t *got;		/* w * h * bpp */
	uint32_t bands, bad;	/* requests read; those not as they should be */
	uint32_t max_size;	/* largest message */
	uint64_t covered;	/* texels received */
};

/* Take one TEXTURE_DATA into a; the row it reached and the column. */
static void take_band(struct assembly *a, const struct proto_request *r, uint32_t *row,
		      uint32_t *col)
{
	const struct proto_texture_rect *t = &r->u.texture_data.r;
	size_t line = (size_t)a->w * a->bpp;
	bool whole = t->x == a->x0 && t->w == a->w;

	a->bands++;
	if (message_size() > a->max_size)
		a->max_size = message_size();
	/* in order: the next rows, or the next piece of the row */
	if (t->id != a->id || t->format != a->format || t->y != a->y0 + *row ||
	    t->x != a->x0 + *col || t->y + t->h > a->y0 + a->h || t->x + t->w > a->x0 + a->w) {
		a->bad++;
		return;
	}
	/* whole rows, as many as fit; or one row's piece, as long as fits (or the rest) */
	if (whole ? line > a->room || (t->h != a->h - *row && (size_t)(t->h + 1) * line <= a->room)
		  : line <= a->room || t->h != 1 ||
			    (t->w != a->w - *col && (size_t)(t->w + 1) * a->bpp <= a->room))
		a->bad++;
	for (uint32_t j = 0; j < t->h; j++)
		memcpy(a->got + ((size_t)(*row + j) * a->w + *col) * a->bpp,
		       r->u.texture_data.texels + (size_t)j * t->w * a->bpp, (size_t)t->w * a->bpp);
	a->covered += (uint64_t)t->w * t->h;
	*col += t->w;
	if (*col == a->w) {
		*col = 0;
		*row += t->h;
	}
}

/* Read TEXTURE_DATA requests from fd until a's rectangle is whole: false on a read error. */
static bool assemble(int fd, struct assembly *a)
{
	struct proto_request r;
	uint32_t row = 0, col = 0;

	while (row < a->h) {
		if (peer_read(fd, buf, sizeof(buf), &r) != PROTO_ERR_NONE ||
		    r.opcode != PROTO_TEXTURE_DATA)
			return false;
		take_band(a, &r, &row, &col);
		if (a->bad)
			return false;
	}
	return true;
}

/*
 * In a child, make texture id w x h of format from pixels (rows stride
 * apart) and flush, while this process reads the TEXTURE and reassembles
 * the bands. The child's exit status is its last request number minus
 * before (255 for an error): returned in *requests.
 */
static bool upload_and_assemble(struct peer_fixture *f, struct assembly *a, const void *pixels,
				uint32_t stride, uint32_t *requests)
{
	uint32_t before = rd_last_request(f->c);
	struct proto_request r;
	int status = -1;
	bool ok;
	pid_t pid = fork();

	if (pid == 0) {
		bool sent = rd_texture(f->c, a->id, a->w, a->h, (enum rd_texel_format)a->format,
				       pixels, stride) == 0 &&
			    rd_flush(f->c) == 0;

		_exit(sent && rd_last_request(f->c) - before < 255 ? rd_last_request(f->c) - before
								  : 255);
	}
	ok = peer_read(f->peer, buf, sizeof(buf), &r) == PROTO_ERR_NONE &&
	     r.opcode == PROTO_TEXTURE && r.u.texture.id == a->id && r.u.texture.width == a->w &&
	     r.u.texture.height == a->h && r.u.texture.format == a->format;
	ok = ok && assemble(f->peer, a);
	waitpid(pid, &status, 0);
	*requests = WIFEXITED(status) ? (uint32_t)WEXITSTATUS(status) : 255;
	return ok && *requests != 255;
}

static struct assembly assembly_of(uint32_t id, uint32_t w, uint32_t h,
				   enum rd_texel_format format, uint32_t max_message)
{
	uint32_t bpp = proto_texel_bpp((uint32_t)format);

	return (struct assembly){.id = id, .format = (uint32_t)format, .bpp = bpp, .w = w, .h = h,
				 .room = ((size_t)max_message - 32) & ~(size_t)3,
				 .got = calloc((size_t)w * h, bpp)};
}

/*
 * 2048 x 2048 ARGB, 16 MiB: bands of 127 rows (127 x 8 KiB + 32 bytes is
 * the most under 1 MiB), 17 of them, equal to the source; the last request
 * number is the 17th band's.
 */
static void test_2048_square_goes_in_bands_of_whole_rows(void)
{
	const uint32_t n = 2048;
	uint8_t *src = malloc((size_t)n * n * 4);
	struct assembly a = assembly_of(5, n, n, RD_TEXEL_ARGB8888, PROTO_MAX_MESSAGE);
	struct peer_fixture f;
	uint32_t requests = 0;

	CHECK(src && a.got && fixture_start(&f), "setup");
	if (!src || !a.got || !f.c)
		goto out;
	fill(src, (size_t)n * n * 4, 1);
	CHECK(upload_and_assemble(&f, &a, src, n * 4, &requests),
	      "texture and bands read (%u bands, %u not as they should be)", a.bands, a.bad);
	CHECK(a.bands == 17 && (n + 126) / 127 == 17, "%u bands", a.bands);
	CHECK(a.max_size <= PROTO_MAX_MESSAGE && a.max_size == 32 + 127 * n * 4,
	      "largest message %u bytes", a.max_size);
	CHECK(a.covered == (uint64_t)n * n && !memcmp(a.got, src, (size_t)n * n * 4),
	      "reassembled texels differ from the source");
	CHECK(requests == 1 + 17, "TEXTURE and 17 bands: %u request numbers", requests);
	CHECK(peer_pending(f.peer) == 0, "nothing after the last band");
	fixture_stop(&f);
out:
	free(src);
	free(a.got);
}

/*
 * One row of 16384 ARGB texels (64 KiB) is one band; under a daemon whose
 * messages are 4 KiB it goes in pieces of 1016 texels, 17 of them.
 */
static void test_16384_row_alone_and_in_pieces(void)
{
	const uint32_t n = 16384;
	uint8_t *src = malloc((size_t)n * 4);
	struct proto_welcome w = peer_welcome();
	struct assembly a = assembly_of(6, n, 1, RD_TEXEL_ARGB8888, PROTO_MAX_MESSAGE);
	struct assembly small = assembly_of(6, n, 1, RD_TEXEL_ARGB8888, 4096);
	struct peer_fixture f;
	uint32_t requests = 0;

	CHECK(src && a.got && small.got && fixture_start(&f), "setup");
	if (!src || !a.got || !small.got || !f.c)
		goto out;
	fill(src, (size_t)n * 4, 2);
	CHECK(upload_and_assemble(&f, &a, src, n * 4, &requests) && a.bands == 1 &&
		      requests == 2 && !memcmp(a.got, src, (size_t)n * 4),
	      "one band: %u bands, %u requests", a.bands, requests);
	fixture_stop(&f);
	w.max_message = 4096;
	CHECK(fixture_start_with(&f, &w), "fixture with 4 KiB messages");
	if (!f.c)
		goto out;
	CHECK(upload_and_assemble(&f, &small, src, n * 4, &requests),
	      "pieces read (%u, %u not as they should be)", small.bands, small.bad);
	CHECK(small.bands == 17 && (4096 - 32) / 4 == 1016 && small.max_size <= 4096 &&
		      requests == 18 && !memcmp(small.got, src, (size_t)n * 4),
	      "%u pieces, largest %u bytes, %u requests", small.bands, small.max_size, requests);
	fixture_stop(&f);
out:
	free(src);
	free(a.got);
	free(small.got);
}

/* Rows w texels of bpp bytes, stride bytes apart, packed: what the wire should carry. */
static void pack(uint8_t *dst, const uint8_t *src, uint32_t w, uint32_t h, uint32_t bpp,
		 size_t stride)
{
	for (uint32_t y = 0; y < h; y++)
		memcpy(dst + (size_t)y * w * bpp, src + y * stride, (size_t)w * bpp);
}

/*
 * Rows with padding between them (filled with other bytes) in each format,
 * in one band and, under 4 KiB messages, in many; A8 rows of 37 bytes,
 * which no multiple of 4 is. Only the rows arrive, packed.
 */
static void test_stride_padding_is_not_sent(void)
{
	static const enum rd_texel_format formats[] = {RD_TEXEL_ARGB8888, RD_TEXEL_ARGB8888_PREMUL,
						       RD_TEXEL_RGB565, RD_TEXEL_A8};
	const uint32_t w = 37, h = 150;
	static uint8_t src[150 * (37 * 4 + 13)], want[150 * 37 * 4];

	for (int small = 0; small < 2; small++) {
		struct proto_welcome wel = peer_welcome();
		struct peer_fixture f;

		wel.max_message = small ? 4096 : PROTO_MAX_MESSAGE;
		CHECK(fixture_start_with(&f, &wel), "fixture");
		if (!f.c)
			return;
		for (size_t k = 0; k < sizeof(formats) / sizeof(formats[0]); k++) {
			uint32_t bpp = proto_texel_bpp((uint32_t)formats[k]);
			uint32_t stride = w * bpp + 13;
			struct assembly a = assembly_of(8, w, h, formats[k], wel.max_message);
			uint32_t requests = 0;

			fill(src, sizeof(src), 10 + k);
			pack(want, src, w, h, bpp, stride);
			CHECK(a.got && upload_and_assemble(&f, &a, src, stride, &requests) &&
				      !memcmp(a.got, want, (size_t)w * h * bpp),
			      "format %d, %s messages: %u bands, %u bad", formats[k],
			      small ? "4 KiB" : "1 MiB", a.bands, a.bad);
			CHECK(requests == 1 + a.bands && (small ? a.bands > 1 : a.bands == 1),
			      "format %d: %u bands, %u requests", formats[k], a.bands, requests);
			free(a.got);
		}
		fixture_stop(&f);
	}
}

/*
 * An update of a rectangle inside a larger picture (the caller's pointer
 * into it, its stride): rows of the rectangle only, at its place.
 */
static void test_update_of_a_rectangle(void)
{
	static uint32_t picture[64 * 300];
	struct proto_welcome wel = peer_welcome();
	struct assembly a = assembly_of(4, 20, 300, RD_TEXEL_ARGB8888, 4096);
	struct proto_request r;
	uint32_t row = 0, col = 0, before;
	struct peer_fixture f;

	wel.max_message = 4096;
	CHECK(a.got && fixture_start_with(&f, &wel), "fixture");
	if (!a.got || !f.c) {
		free(a.got);
		return;
	}
	fill((uint8_t *)picture, sizeof(picture), 20);
	a.x0 = 100;
	a.y0 = 16100;
	before = rd_last_request(f.c);
	/* 20 x 300 texels from column 7 of the 64-texel-wide picture; 12 KB, fits the socket */
	CHECK(rd_texture_update(f.c, 4, 100, 16100, 20, 300, RD_TEXEL_ARGB8888, picture + 7,
				64 * 4) == -EINVAL,
	      "rows past 16384 refused");
	a.h = 200;
	CHECK(rd_texture_update(f.c, 4, 100, 16100, 20, 200, RD_TEXEL_ARGB8888, picture + 7,
				64 * 4) == 0 &&
		      rd_flush(f.c) == 0,
	      "update queued");
	while (row < a.h && peer_read(f.peer, buf, sizeof(buf), &r) == PROTO_ERR_NONE &&
	       r.opcode == PROTO_TEXTURE_DATA && !a.bad)
		take_band(&a, &r, &row, &col);
	CHECK(row == a.h && !a.bad && a.bands == 4, "%u rows in %u bands, %u bad", row, a.bands,
	      a.bad);
	for (uint32_t y = 0; y < a.h; y++)
		CHECK(!memcmp(a.got + (size_t)y * 20 * 4, picture + y * 64 + 7, 20 * 4), "row %u", y);
	CHECK(rd_last_request(f.c) == before + a.bands, "one number per band");
	free(a.got);
	fixture_stop(&f);
}

/* A daemon whose messages cannot hold one texel: -E2BIG before anything is queued. */
static void test_texels_need_room_for_one(void)
{
	struct proto_welcome wel = peer_welcome();
	const uint32_t px = 0;
	struct peer_fixture f;
	uint32_t before;

	wel.max_message = 32;
	CHECK(fixture_start_with(&f, &wel), "fixture");
	if (!f.c)
		return;
	before = rd_last_request(f.c);
	CHECK(rd_texture(f.c, 1, 1, 1, RD_TEXEL_A8, &px, 1) == -E2BIG, "texture with texels");
	CHECK(rd_texture_update(f.c, 1, 0, 0, 1, 1, RD_TEXEL_A8, &px, 1) == -E2BIG, "update");
	CHECK(rd_last_request(f.c) == before && rd_flush(f.c) == 0 && peer_pending(f.peer) == 0,
	      "nothing queued");
	CHECK(rd_texture(f.c, 1, 1, 1, RD_TEXEL_A8, NULL, 0) == 0 && next(&f, PROTO_TEXTURE),
	      "a texture without texels still goes");
	fixture_stop(&f);
}

/* A memfd of n bytes of its own, sealed as a texture's must be; -1 on failure. */
static int sealed_memfd(size_t n)
{
	int fd = memfd_create("texels", MFD_CLOEXEC | MFD_ALLOW_SEALING);

	if (fd < 0)
		return -1;
	if (ftruncate(fd, (off_t)n) < 0 ||
	    fcntl(fd, F_ADD_SEALS, F_SEAL_SHRINK | F_SEAL_GROW | F_SEAL_WRITE) < 0) {
		close(fd);
		return -1;
	}
	return fd;
}

/* Whether a and b are descriptors of one file. */
static bool same_file(int a, int b)
{
	struct stat sa, sb;

	return fstat(a, &sa) == 0 && fstat(b, &sb) == 0 && sa.st_ino == sb.st_ino &&
	       sa.st_dev == sb.st_dev;
}

static void close_fds(struct peer_fds *fds)
{
	for (int i = 0; i < fds->n && i < PEER_MAX_FDS; i++)
		close(fds->v[i]);
	*fds = (struct peer_fds){0};
}

/*
 * The memfd goes with its TEXTURE_MEMFD (flushed by the call, after what
 * was queued before), with the request's header, once; the caller's
 * descriptor stays open; the request carries the caller's values.
 */
static void test_memfd_arrives_once_with_its_request(void)
{
	struct peer_fds fds = {0};
	struct peer_fixture f;
	uint32_t before;
	int fd = sealed_memfd(64 * 4 * 32 + 512);

	CHECK(fd >= 0 && fixture_start(&f), "setup");
	if (fd < 0 || !f.c)
		goto out;
	before = rd_last_request(f.c);
	CHECK(rd_set_color(f.c, 0xff112233) == 0 &&
		      rd_texture_memfd(f.c, 77, 64, 32, RD_TEXEL_ARGB8888_PREMUL, fd, 512, 256) == 0,
	      "queued");
	CHECK(peer_pending(f.peer) == 8 + 4 + 8 + 32, "flushed by the call: %d bytes",
	      peer_pending(f.peer));
	CHECK(rd_set_color(f.c, 0xff445566) == 0 && rd_flush(f.c) == 0, "one request after");
	CHECK(peer_read_fds(f.peer, buf, sizeof(buf), &f.r, &fds) == PROTO_ERR_NONE &&
		      f.r.opcode == PROTO_SET_COLOR && fds.n == 0,
	      "the request before has no descriptor");
	CHECK(peer_read_fds(f.peer, buf, sizeof(buf), &f.r, &fds) == PROTO_ERR_NONE &&
		      f.r.opcode == PROTO_TEXTURE_MEMFD,
	      "TEXTURE_MEMFD");
	CHECK(f.r.u.texture_memfd.id == 77 && f.r.u.texture_memfd.width == 64 &&
		      f.r.u.texture_memfd.height == 32 &&
		      f.r.u.texture_memfd.format == PROTO_TEXEL_ARGB8888_PREMUL &&
		      f.r.u.texture_memfd.stride == 256 && f.r.u.texture_memfd.offset == 512 &&
		      f.r.u.texture_memfd.reserved == 0,
	      "its values");
	CHECK(fds.n == 1 && fds.with_header == 1, "%d descriptors, %d with the header", fds.n,
	      fds.with_header);
	CHECK(fds.n == 1 && same_file(fds.v[0], fd) && fds.v[0] != fd,
	      "a descriptor of the same memfd");
	close_fds(&fds);
	CHECK(peer_read_fds(f.peer, buf, sizeof(buf), &f.r, &fds) == PROTO_ERR_NONE &&
		      f.r.opcode == PROTO_SET_COLOR && fds.n == 0,
	      "the request after has none");
	CHECK(fcntl(fd, F_GETFD) >= 0, "the caller's descriptor is still open");
	CHECK(rd_last_request(f.c) == before + 3, "three requests");
	fixture_stop(&f);
out:
	close_fds(&fds);
	if (fd >= 0)
		close(fd);
}

/*
 * Fill the library's socket to the brim with SET_COLOR requests written
 * past the library (the peer reads them as any others): its next write
 * meets EAGAIN until the peer reads.
 */
static void fill_socket(struct rd_conn *c)
{
	uint32_t msg[3] = {PROTO_SET_COLOR, 12, 0xff000000};

	while (send(rd_fd(c), msg, sizeof(msg), MSG_DONTWAIT | MSG_NOSIGNAL) == sizeof(msg))
		;
}

/* Child: three rounds of a 2 MiB texture, a full socket, a memfd texture; then one request. */
static int upload_rounds(struct rd_conn *c, const uint8_t *src, uint32_t w, uint32_t h, int fd)
{
	for (int i = 0; i < 3; i++) {
		if (rd_texture(c, 1, w, h, RD_TEXEL_ARGB8888, src, w * 4) < 0 || rd_flush(c) < 0)
			return 1;
		fill_socket(c);
		if (rd_texture_memfd(c, 2, 16, 16, RD_TEXEL_ARGB8888, fd, 0, 64) < 0)
			return 1;
	}
	return rd_set_color(c, 1) < 0 || rd_flush(c) < 0;
}

/*
 * With the socket's send buffer small, a 2 MiB texture is written in many
 * writes that each take part of what is queued; then, with the socket full,
 * the TEXTURE_MEMFD's first write meets EAGAIN. Read by this process only
 * after a pause, exactly one descriptor arrives each time, with that
 * request's header, of the same memfd; every texel arrives too.
 */
static void test_memfd_through_a_full_socket(void)
{
	const uint32_t w = 1024, h = 512;
	uint8_t *src = malloc((size_t)w * h * 4);
	struct assembly a = assembly_of(1, w, h, RD_TEXEL_ARGB8888, PROTO_MAX_MESSAGE);
	struct peer_fds fds = {0};
	struct proto_request r;
	struct peer_fixture f;
	int small = 4096, status = -1, fd = sealed_memfd(4096), seen = 0, fills = 0;
	pid_t pid;

	CHECK(src && a.got && fd >= 0 && fixture_start(&f), "setup");
	if (!src || !a.got || fd < 0 || !f.c)
		goto out;
	fill(src, (size_t)w * h * 4, 30);
	setsockopt(rd_fd(f.c), SOL_SOCKET, SO_SNDBUF, &small, sizeof(small));
	pid = fork();
	if (pid == 0)
		_exit(upload_rounds(f.c, src, w, h, fd));
	for (int i = 0; i < 3; i++) {
		int n0 = fds.n, h0 = fds.with_header;

		memset(a.got, 0, (size_t)w * h * 4);
		a.bands = a.bad = 0;
		CHECK(peer_read_fds(f.peer, buf, sizeof(buf), &r, &fds) == PROTO_ERR_NONE &&
			      r.opcode == PROTO_TEXTURE,
		      "round %d: TEXTURE", i);
		CHECK(assemble(f.peer, &a) && !memcmp(a.got, src, (size_t)w * h * 4),
		      "round %d: texels", i);
		usleep(50 * 1000);
		while (peer_read_fds(f.peer, buf, sizeof(buf), &r, &fds) == PROTO_ERR_NONE &&
		       r.opcode == PROTO_SET_COLOR)
			fills++;
		CHECK(r.opcode == PROTO_TEXTURE_MEMFD && r.u.texture_memfd.id == 2,
		      "round %d: TEXTURE_MEMFD after the requests that filled the socket", i);
		CHECK(fds.n == n0 + 1 && fds.with_header == h0 + 1,
		      "round %d: %d descriptors came, %d with its header", i, fds.n - n0,
		      fds.with_header - h0);
		seen += fds.n == n0 + 1 && same_file(fds.v[n0], fd);
	}
	CHECK(peer_read_fds(f.peer, buf, sizeof(buf), &r, &fds) == PROTO_ERR_NONE &&
		      r.opcode == PROTO_SET_COLOR && peer_pending(f.peer) == 0,
	      "the last request");
	waitpid(pid, &status, 0);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0, "the library's side failed");
	CHECK(fills > 3, "the socket was filled: %d requests", fills);
	CHECK(seen == 3 && fds.n == 3, "%d descriptors of the memfd, %d in all", seen, fds.n);
	fixture_stop(&f);
out:
	close_fds(&fds);
	free(src);
	free(a.got);
	if (fd >= 0)
		close(fd);
}

int main(void)
{
	RUN(test_blend_and_sampler_state);
	RUN(test_image_is_a_quad_in_the_smallest_encoding);
	RUN(test_what_the_wire_cannot_carry_is_einval);
	RUN(test_2048_square_goes_in_bands_of_whole_rows);
	RUN(test_16384_row_alone_and_in_pieces);
	RUN(test_stride_padding_is_not_sent);
	RUN(test_update_of_a_rectangle);
	RUN(test_texels_need_room_for_one);
	RUN(test_memfd_arrives_once_with_its_request);
	RUN(test_memfd_through_a_full_socket);
	return check_done();
}
