// SPDX-License-Identifier: MIT
/*
 * proto: FONT_OPEN, FONT_MEMFD, FONT_CLOSE, TEXT, TEXT_MEASURE and the
 * TEXT_EXTENTS event. Payloads are written byte by byte, little-endian at
 * the offsets of proto.h's structs (not through them), into exact-size
 * heap copies (proto_msg.h), and decoded: valid values decode to what was
 * written, and every value past its bound is refused with the code
 * proto.h gives it: id 0, unknown kinds and enums, names and texts empty,
 * at and past their limits, lengths that disagree with the message size
 * (one byte, one word, 2^32 - 1), a path not absolute, a NUL in a name,
 * sizes 0, negative, NaN, Inf and past 4096 px after the matrix (its
 * larger singular value, computed here from the eigenvalues of m^T m),
 * matrices and origins not finite, a language not NUL-padded, a token on
 * TEXT, every undefined flag; TEXT_EXTENTS with any number not finite or
 * a negative metric.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "proto.h"
#include "proto_msg.h"

#define NELEM(a) (sizeof(a) / sizeof((a)[0]))

static void put32(uint8_t *b, size_t off, uint32_t v)
{
	for (int i = 0; i < 4; i++)
		b[off + i] = (uint8_t)(v >> (8 * i));
}

static void put64(uint8_t *b, size_t off, uint64_t v)
{
	for (int i = 0; i < 8; i++)
		b[off + i] = (uint8_t)(v >> (8 * i));
}

static void putd(uint8_t *b, size_t off, double d)
{
	uint64_t v;

	memcpy(&v, &d, 8);
	put64(b, off, v);
}

/* A FONT_OPEN payload: id @0, kind @4, index @8, len @12. */
static void font_open_payload(uint8_t p[16], uint32_t id, uint32_t kind, uint32_t index,
			      uint32_t len)
{
	put32(p, 0, id);
	put32(p, 4, kind);
	put32(p, 8, index);
	put32(p, 12, len);
}

/* FONT_OPEN of name (n bytes) with len in the payload: its code; decoded into *req. */
static enum proto_error font_open(uint32_t id, uint32_t kind, uint32_t len, const char *name,
				  size_t n, struct proto_request *req)
{
	uint8_t p[16];
	const char *why;
	enum proto_error e;

	font_open_payload(p, id, kind, 3, len);
	e = decode(build(PROTO_FONT_OPEN, 0, p, 16, name, n), req, &why);
	CHECK(e == PROTO_ERR_NONE || (why && *why), "font_open refused without a reason");
	return e;
}

static void font_open_valid(void)
{
	static const char path[] = "/usr/share/fonts/truetype/a font.ttf";
	static const char pattern[] = "DejaVu Sans:bold";
	struct proto_request req;
	char *longest = malloc(PROTO_MAX_FONT_NAME);

	CHECK(font_open(7, PROTO_FONT_FILE, sizeof(path) - 1, path, sizeof(path) - 1, &req) ==
			      PROTO_ERR_NONE &&
		      req.opcode == PROTO_FONT_OPEN && req.u.font_open.f.id == 7 &&
		      req.u.font_open.f.kind == PROTO_FONT_FILE &&
		      req.u.font_open.f.index == 3 &&
		      req.u.font_open.f.len == sizeof(path) - 1,
	      "a font path not decoded as written");
	CHECK(font_open(0xffffffffu, PROTO_FONT_PATTERN, sizeof(pattern) - 1, pattern,
			sizeof(pattern) - 1, &req) == PROTO_ERR_NONE &&
		      req.u.font_open.f.id == 0xffffffffu &&
		      req.u.font_open.f.kind == PROTO_FONT_PATTERN,
	      "a font pattern not decoded");
	/* a pattern need not start with '/', a one-byte name is enough */
	CHECK(font_open(1, PROTO_FONT_PATTERN, 1, "x", 1, &req) == PROTO_ERR_NONE,
	      "a one-byte pattern refused");
	CHECK(font_open(1, PROTO_FONT_FILE, 1, "/", 1, &req) == PROTO_ERR_NONE,
	      "the path / refused by the decoder (the daemon's open refuses it)");
	memset(longest, 'a', PROTO_MAX_FONT_NAME);
	longest[0] = '/';
	for (uint32_t kind = 0; kind < PROTO_FONT_KIND_COUNT; kind++) {
		uint8_t p[16];
		struct msg m;
		const char *why;

		font_open_payload(p, 2, kind, 0, PROTO_MAX_FONT_NAME);
		m = build(PROTO_FONT_OPEN, 0, p, 16, longest, PROTO_MAX_FONT_NAME);
		CHECK(proto_decode_request(m.b, m.len, &req, &why) == PROTO_ERR_NONE &&
			      req.u.font_open.name == (const char *)m.b + 24 &&
			      !memcmp(req.u.font_open.name, longest, PROTO_MAX_FONT_NAME),
		      "a name of 1024 bytes refused or moved (kind %u)", kind);
		free(m.b);
	}
	free(longest);
}

static void font_open_refusals(void)
{
	struct proto_request req;
	char *big = malloc(PROTO_MAX_FONT_NAME + 8);
	uint8_t p[16];

	memset(big, 'a', PROTO_MAX_FONT_NAME + 8);
	big[0] = '/';
	CHECK(font_open(0, PROTO_FONT_FILE, 6, "/a.ttf", 6, &req) == PROTO_ERR_BAD_VALUE,
	      "font id 0 accepted");
	for (uint32_t kind = PROTO_FONT_KIND_COUNT; kind < 6; kind++)
		CHECK(font_open(1, kind, 6, "/a.ttf", 6, &req) == PROTO_ERR_BAD_VALUE,
		      "font kind %u accepted", kind);
	CHECK(font_open(1, 0xffffffffu, 6, "/a.ttf", 6, &req) == PROTO_ERR_BAD_VALUE,
	      "font kind 0xffffffff accepted");
	CHECK(font_open(1, PROTO_FONT_PATTERN, 0, NULL, 0, &req) == PROTO_ERR_BAD_VALUE,
	      "an empty pattern accepted");
	CHECK(font_open(1, PROTO_FONT_FILE, 0, NULL, 0, &req) == PROTO_ERR_BAD_VALUE,
	      "an empty path accepted");
	CHECK(font_open(1, PROTO_FONT_FILE, PROTO_MAX_FONT_NAME + 1, big, PROTO_MAX_FONT_NAME + 1,
			&req) == PROTO_ERR_LIMIT,
	      "a name of 1025 bytes not refused LIMIT");
	CHECK(font_open(1, PROTO_FONT_PATTERN, 0xffffffffu, big, 8, &req) == PROTO_ERR_LIMIT,
	      "a name length of 2^32 - 1 not refused LIMIT");
	CHECK(font_open(1, PROTO_FONT_FILE, 5, "a.ttf", 5, &req) == PROTO_ERR_BAD_VALUE,
	      "a relative path accepted");
	CHECK(font_open(1, PROTO_FONT_FILE, 7, "./a.ttf", 7, &req) == PROTO_ERR_BAD_VALUE,
	      "a relative path ./ accepted");
	CHECK(font_open(1, PROTO_FONT_FILE, 7, "/a\0.ttf", 7, &req) == PROTO_ERR_BAD_VALUE,
	      "a path with a NUL accepted");
	CHECK(font_open(1, PROTO_FONT_PATTERN, 4, "ab\0\0", 4, &req) == PROTO_ERR_BAD_VALUE,
	      "a pattern ending in NULs accepted");
	/* len against the message: 6 bytes of name pad to 8; len 4 needs 4, len 9 needs 12 */
	for (uint32_t len = 5; len <= 8; len++)
		CHECK(font_open(1, PROTO_FONT_FILE, len, "/a.ttfxy", len, &req) == PROTO_ERR_NONE,
		      "len %u in its own padded message refused", len);
	CHECK(font_open(1, PROTO_FONT_FILE, 4, "/a.ttfxy", 8, &req) == PROTO_ERR_BAD_SIZE,
	      "len one word shorter than the name accepted");
	CHECK(font_open(1, PROTO_FONT_FILE, 9, "/a.ttfxy", 8, &req) == PROTO_ERR_BAD_SIZE,
	      "len one byte past the message accepted");
	CHECK(font_open(1, PROTO_FONT_FILE, 1024, "/a.ttfxy", 8, &req) == PROTO_ERR_BAD_SIZE,
	      "len 1024 in a short message accepted");
	font_open_payload(p, 1, 0, 0, 0);
	CHECK(code_of(PROTO_FONT_OPEN, 0, p, 12, NULL, 0) == PROTO_ERR_BAD_SIZE,
	      "a FONT_OPEN a word short accepted");
	CHECK(truncated(PROTO_FONT_OPEN, p, 16) == PROTO_ERR_BAD_SIZE, "a truncated FONT_OPEN");
	font_open_payload(p, 1, 0, 0, 6);
	for (int b = 0; b < 16; b++)
		CHECK(code_of(PROTO_FONT_OPEN, (uint16_t)(1u << b), p, 16, "/a.ttf", 6) ==
			      PROTO_ERR_BAD_VALUE,
		      "FONT_OPEN took flag bit %d", b);
	free(big);
}

/* A FONT_MEMFD payload: id @0, index @4, offset @8, length @16. */
static enum proto_error font_memfd(uint32_t id, uint32_t index, uint64_t offset,
				   uint64_t length, struct proto_request *req)
{
	uint8_t p[24];
	const char *why;
	enum proto_error e;

	put32(p, 0, id);
	put32(p, 4, index);
	put64(p, 8, offset);
	put64(p, 16, length);
	e = decode(build(PROTO_FONT_MEMFD, 0, p, 24, NULL, 0), req, &why);
	CHECK(e == PROTO_ERR_NONE || (why && *why), "font_memfd refused without a reason");
	return e;
}

static void font_memfd_fields(void)
{
	struct proto_request req;
	uint8_t p[32] = {0};

	CHECK(font_memfd(9, 2, 4096, 12345, &req) == PROTO_ERR_NONE &&
		      req.opcode == PROTO_FONT_MEMFD && req.u.font_memfd.id == 9 &&
		      req.u.font_memfd.index == 2 && req.u.font_memfd.offset == 4096 &&
		      req.u.font_memfd.length == 12345,
	      "FONT_MEMFD not decoded as written");
	CHECK(font_memfd(1, 0, 0, 1, &req) == PROTO_ERR_NONE, "one byte refused");
	CHECK(font_memfd(1, 0, (1ull << 62) - 1, PROTO_MAX_FONT_BYTES, &req) == PROTO_ERR_NONE,
	      "the largest offset and length refused");
	CHECK(font_memfd(0, 0, 0, 100, &req) == PROTO_ERR_BAD_VALUE, "font id 0 accepted");
	CHECK(font_memfd(1, 0, 0, 0, &req) == PROTO_ERR_BAD_VALUE, "length 0 accepted");
	CHECK(font_memfd(1, 0, 0, PROTO_MAX_FONT_BYTES + 1ull, &req) == PROTO_ERR_LIMIT,
	      "length 64 MiB + 1 not refused LIMIT");
	CHECK(font_memfd(1, 0, 0, UINT64_MAX, &req) == PROTO_ERR_LIMIT,
	      "length 2^64 - 1 not refused LIMIT");
	CHECK(font_memfd(1, 0, 1ull << 62, 1, &req) == PROTO_ERR_BAD_VALUE,
	      "offset 2^62 accepted");
	CHECK(font_memfd(1, 0, UINT64_MAX, 1, &req) == PROTO_ERR_BAD_VALUE,
	      "offset 2^64 - 1 accepted");
	put32(p, 0, 1);
	put64(p, 16, 10);
	CHECK(code_of(PROTO_FONT_MEMFD, 0, p, 20, NULL, 0) == PROTO_ERR_BAD_SIZE,
	      "FONT_MEMFD a word short");
	CHECK(code_of(PROTO_FONT_MEMFD, 0, p, 28, NULL, 0) == PROTO_ERR_BAD_SIZE,
	      "FONT_MEMFD a word long");
	CHECK(truncated(PROTO_FONT_MEMFD, p, 24) == PROTO_ERR_BAD_SIZE, "FONT_MEMFD truncated");
	for (int b = 0; b < 16; b++)
		CHECK(code_of(PROTO_FONT_MEMFD, (uint16_t)(1u << b), p, 24, NULL, 0) ==
			      PROTO_ERR_BAD_VALUE,
		      "FONT_MEMFD took flag bit %d", b);
}

static void font_close_fields(void)
{
	struct proto_request req;
	const char *why;
	uint8_t p[8] = {0};

	put32(p, 0, 0xfffffffeu);
	CHECK(decode(build(PROTO_FONT_CLOSE, 0, p, 4, NULL, 0), &req, &why) == PROTO_ERR_NONE &&
		      req.opcode == PROTO_FONT_CLOSE && req.u.font_close.id == 0xfffffffeu,
	      "FONT_CLOSE not decoded as written");
	CHECK(code_of(PROTO_FONT_CLOSE, 0, p, 8, NULL, 0) == PROTO_ERR_BAD_SIZE,
	      "FONT_CLOSE a word long");
	CHECK(code_of(PROTO_FONT_CLOSE, 0, p, 0, NULL, 0) == PROTO_ERR_BAD_SIZE,
	      "FONT_CLOSE without its id");
	CHECK(truncated(PROTO_FONT_CLOSE, p, 4) == PROTO_ERR_BAD_SIZE, "FONT_CLOSE truncated");
	for (int b = 0; b < 16; b++)
		CHECK(code_of(PROTO_FONT_CLOSE, (uint16_t)(1u << b), p, 4, NULL, 0) ==
			      PROTO_ERR_BAD_VALUE,
		      "FONT_CLOSE took flag bit %d", b);
	put32(p, 0, 0);
	CHECK(code_of(PROTO_FONT_CLOSE, 0, p, 4, NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "FONT_CLOSE of id 0 accepted");
}

/* The fields of a TEXT payload, written at their offsets by text_payload. */
struct text_fields {
	uint32_t font, fallback;
	double size, x, y, m[4];
	uint32_t align, baseline, direction, hinting;
	char language[8];
	uint32_t token, len;
};

static struct text_fields text_default(void)
{
	return (struct text_fields){
		.font = 5, .size = 16, .x = 10.5, .y = 20.25, .m = {1, 0, 0, 1}, .len = 5};
}

/* font @0 fallback @4 size @8 x @16 y @24 m @32 align @64 baseline @68 direction @72
 * hinting @76 language @80 token @88 len @92 */
static void text_payload(uint8_t p[96], const struct text_fields *f)
{
	put32(p, 0, f->font);
	put32(p, 4, f->fallback);
	putd(p, 8, f->size);
	putd(p, 16, f->x);
	putd(p, 24, f->y);
	for (int i = 0; i < 4; i++)
		putd(p, 32 + 8 * (size_t)i, f->m[i]);
	put32(p, 64, f->align);
	put32(p, 68, f->baseline);
	put32(p, 72, f->direction);
	put32(p, 76, f->hinting);
	memcpy(p + 80, f->language, 8);
	put32(p, 88, f->token);
	put32(p, 92, f->len);
}

/* TEXT (or TEXT_MEASURE) of f with n bytes of utf8 after it: its code; decoded into *req. */
static enum proto_error text_of(uint16_t op, const struct text_fields *f, const char *utf8,
				size_t n, struct proto_request *req)
{
	uint8_t p[96];
	const char *why;
	enum proto_error e;

	text_payload(p, f);
	e = decode(build(op, 0, p, 96, utf8, n), req, &why);
	CHECK(e == PROTO_ERR_NONE || (why && *why), "%s refused without a reason",
	      proto_opcode_name(op));
	return e;
}

static enum proto_error text_code(const struct text_fields *f)
{
	struct proto_request req;

	return text_of(PROTO_TEXT, f, "hello", 5, &req);
}

static void text_valid(void)
{
	struct text_fields f = text_default();
	struct proto_request req;

	f.fallback = 6;
	f.align = PROTO_ALIGN_RIGHT;
	f.baseline = PROTO_BASELINE_BOTTOM;
	f.direction = PROTO_DIR_RTL;
	f.hinting = PROTO_HINT_LIGHT;
	memcpy(f.language, "ar", 2);
	f.m[0] = 0.5;
	f.m[1] = -0.25;
	f.m[2] = 0.125;
	f.m[3] = 2;
	CHECK(text_of(PROTO_TEXT, &f, "hello", 5, &req) == PROTO_ERR_NONE &&
		      req.opcode == PROTO_TEXT && req.u.text.t.font == 5 &&
		      req.u.text.t.fallback == 6 && req.u.text.t.size == 16 &&
		      req.u.text.t.x == 10.5 && req.u.text.t.y == 20.25 &&
		      req.u.text.t.m[0] == 0.5 && req.u.text.t.m[1] == -0.25 &&
		      req.u.text.t.m[2] == 0.125 && req.u.text.t.m[3] == 2 &&
		      req.u.text.t.align == PROTO_ALIGN_RIGHT &&
		      req.u.text.t.baseline == PROTO_BASELINE_BOTTOM &&
		      req.u.text.t.direction == PROTO_DIR_RTL &&
		      req.u.text.t.hinting == PROTO_HINT_LIGHT &&
		      !strcmp(req.u.text.t.language, "ar") && req.u.text.t.token == 0 &&
		      req.u.text.t.len == 5,
	      "TEXT not decoded as written");
	f = text_default();
	f.token = 0xdeadbeefu;
	CHECK(text_of(PROTO_TEXT_MEASURE, &f, "hello", 5, &req) == PROTO_ERR_NONE &&
		      req.opcode == PROTO_TEXT_MEASURE && req.u.text.t.token == 0xdeadbeefu,
	      "TEXT_MEASURE's token not decoded");
	f = text_default();
	f.len = 0;
	CHECK(text_of(PROTO_TEXT, &f, NULL, 0, &req) == PROTO_ERR_NONE && req.u.text.t.len == 0,
	      "an empty text refused");
	/* every value of every enum */
	for (uint32_t a = 0; a < PROTO_ALIGN_COUNT; a++)
		for (uint32_t b = 0; b < PROTO_BASELINE_COUNT; b++)
			for (uint32_t d = 0; d < PROTO_DIR_COUNT; d++)
				for (uint32_t h = 0; h < PROTO_HINT_COUNT; h++) {
					f = text_default();
					f.align = a;
					f.baseline = b;
					f.direction = d;
					f.hinting = h;
					CHECK(text_code(&f) == PROTO_ERR_NONE,
					      "align %u baseline %u direction %u hinting %u", a, b,
					      d, h);
				}
}

/* The UTF-8's length against the message and PROTO_MAX_TEXT. */
static void text_lengths(void)
{
	size_t big = PROTO_MAX_TEXT + 8;
	char *utf8 = malloc(big);
	struct text_fields f = text_default();
	struct proto_request req;

	memset(utf8, 'a', big);
	f.len = PROTO_MAX_TEXT;
	CHECK(text_of(PROTO_TEXT, &f, utf8, PROTO_MAX_TEXT, &req) == PROTO_ERR_NONE &&
		      req.u.text.utf8 && req.u.text.t.len == PROTO_MAX_TEXT,
	      "a text of 65536 bytes refused");
	f.len = PROTO_MAX_TEXT + 1;
	CHECK(text_of(PROTO_TEXT, &f, utf8, PROTO_MAX_TEXT + 1, &req) == PROTO_ERR_LIMIT,
	      "a text of 65537 bytes not refused LIMIT");
	CHECK(text_of(PROTO_TEXT_MEASURE, &f, utf8, PROTO_MAX_TEXT + 1, &req) == PROTO_ERR_LIMIT,
	      "a measured text of 65537 bytes not refused LIMIT");
	f.len = 0xffffffffu;
	CHECK(text_of(PROTO_TEXT, &f, utf8, 8, &req) == PROTO_ERR_LIMIT,
	      "a text length of 2^32 - 1 not refused LIMIT");
	/* 5 bytes pad to 8: len 5 .. 8 fit that message, 4 and 9 do not */
	for (uint32_t len = 5; len <= 8; len++) {
		f.len = len;
		CHECK(text_of(PROTO_TEXT, &f, utf8, len, &req) == PROTO_ERR_NONE,
		      "len %u in its own message refused", len);
	}
	f.len = 4;
	CHECK(text_of(PROTO_TEXT, &f, utf8, 8, &req) == PROTO_ERR_BAD_SIZE,
	      "len a word short of the message accepted");
	f.len = 9;
	CHECK(text_of(PROTO_TEXT, &f, utf8, 8, &req) == PROTO_ERR_BAD_SIZE,
	      "len a byte past the message accepted");
	f.len = 0;
	CHECK(text_of(PROTO_TEXT, &f, utf8, 4, &req) == PROTO_ERR_BAD_SIZE,
	      "len 0 with a word after it accepted");
	f = text_default();
	{
		uint8_t p[96];

		text_payload(p, &f);
		CHECK(code_of(PROTO_TEXT, 0, p, 92, NULL, 0) == PROTO_ERR_BAD_SIZE,
		      "a TEXT a word short of its struct accepted");
		CHECK(truncated(PROTO_TEXT_MEASURE, p, 96) == PROTO_ERR_BAD_SIZE,
		      "a truncated TEXT_MEASURE accepted");
		for (int b = 0; b < 16; b++) {
			CHECK(code_of(PROTO_TEXT, (uint16_t)(1u << b), p, 96, "hello", 5) ==
				      PROTO_ERR_BAD_VALUE,
			      "TEXT took flag bit %d", b);
			CHECK(code_of(PROTO_TEXT_MEASURE, (uint16_t)(1u << b), p, 96, "hello", 5) ==
				      PROTO_ERR_BAD_VALUE,
			      "TEXT_MEASURE took flag bit %d", b);
		}
	}
	free(utf8);
}

/*
 * The larger singular value of m, from m^T m's larger eigenvalue (another
 * formula than the decoder's).
 */
static double sigma_max(const double m[4])
{
	double a = m[0] * m[0] + m[2] * m[2], b = m[0] * m[1] + m[2] * m[3];
	double d = m[1] * m[1] + m[3] * m[3];
	double mean = (a + d) / 2, disc = sqrt((a - d) * (a - d) / 4 + b * b);

	return sqrt(mean + disc);
}

/* size accepted just under the bound that m sets and refused LIMIT just over it. */
static void size_bound(const double m[4], const char *what)
{
	struct text_fields f = text_default();
	double s = PROTO_MAX_TEXT_SIZE / sigma_max(m);

	memcpy(f.m, m, sizeof(f.m));
	f.size = s * (1 - 1e-9);
	CHECK(text_code(&f) == PROTO_ERR_NONE, "%s: size %.9g under the bound refused", what,
	      f.size);
	f.size = s * (1 + 1e-9);
	CHECK(text_code(&f) == PROTO_ERR_LIMIT, "%s: size %.9g over the bound accepted", what,
	      f.size);
}

static void text_sizes(void)
{
	static const double bad[] = {0, -0.0, -1, -1e-300, -INFINITY, INFINITY, NAN};
	struct text_fields f = text_default();
	double c = cos(0.5236), s = sin(0.5236);

	for (size_t i = 0; i < NELEM(bad); i++) {
		f.size = bad[i];
		CHECK(text_code(&f) == PROTO_ERR_BAD_VALUE, "size %g accepted", bad[i]);
	}
	f.size = 1e6;
	CHECK(text_code(&f) == PROTO_ERR_LIMIT, "size 1e6 not refused LIMIT");
	f.size = 4096;
	CHECK(text_code(&f) == PROTO_ERR_NONE, "size 4096 upright refused");
	f.size = nextafter(4096, 5000);
	CHECK(text_code(&f) == PROTO_ERR_LIMIT, "size just over 4096 upright accepted");
	f.size = 1e-300;
	CHECK(text_code(&f) == PROTO_ERR_NONE, "a tiny size refused");
	size_bound((const double[4]){1, 0, 0, 1}, "upright");
	size_bound((const double[4]){2, 0, 0, 2}, "scaled 2");
	size_bound((const double[4]){0.5, 0, 0, 3}, "scaled 0.5 x 3");
	size_bound((const double[4]){c, -s, s, c}, "rotated 30 degrees");
	size_bound((const double[4]){3 * c, -3 * s, s, c}, "rotated and stretched");
	size_bound((const double[4]){1, 3, 0, 1}, "sheared");
	size_bound((const double[4]){-1, 0, 0, 1}, "mirrored");
	size_bound((const double[4]){1, 0, 0, 0}, "singular");
	size_bound((const double[4]){1e-100, 0, 0, 1e-100}, "shrunk 1e-100");
	f = text_default();
	memcpy(f.m, (const double[4]){0, 0, 0, 0}, sizeof(f.m));
	CHECK(text_code(&f) == PROTO_ERR_BAD_VALUE, "a zero matrix accepted");
	/* overflow must not carry a huge matrix under the bound */
	memcpy(f.m, (const double[4]){1e308, 1e308, -1e308, 1e308}, sizeof(f.m));
	CHECK(text_code(&f) == PROTO_ERR_LIMIT, "a matrix of 1e308 accepted");
	memcpy(f.m, (const double[4]){1e308, -1e308, 1e308, -1e308}, sizeof(f.m));
	CHECK(text_code(&f) == PROTO_ERR_LIMIT, "a matrix of +-1e308 accepted");
	f.size = 1e-300;
	CHECK(text_code(&f) == PROTO_ERR_LIMIT, "size 1e-300 by a rank-1 matrix of 2e308 accepted");
	memcpy(f.m, (const double[4]){1e300, 0, 0, 1e300}, sizeof(f.m));
	CHECK(text_code(&f) == PROTO_ERR_NONE, "size 1e-300 by a matrix of 1e300 refused");
	memcpy(f.m, (const double[4]){1e-100, 0, 0, 1e-100}, sizeof(f.m));
	CHECK(text_code(&f) == PROTO_ERR_BAD_VALUE, "size 1e-300 by 1e-100 (0 in doubles) accepted");
}

static void text_numbers(void)
{
	static const double bad[] = {NAN, INFINITY, -INFINITY};

	for (size_t k = 0; k < NELEM(bad); k++) {
		for (int i = 0; i < 4; i++) {
			struct text_fields f = text_default();

			f.m[i] = bad[k];
			CHECK(text_code(&f) == PROTO_ERR_BAD_VALUE, "m[%d] = %g accepted", i,
			      bad[k]);
		}
		struct text_fields f = text_default();

		f.x = bad[k];
		CHECK(text_code(&f) == PROTO_ERR_BAD_VALUE, "x = %g accepted", bad[k]);
		f = text_default();
		f.y = bad[k];
		CHECK(text_code(&f) == PROTO_ERR_BAD_VALUE, "y = %g accepted", bad[k]);
	}
	struct text_fields f = text_default();

	f.x = -1e300;
	f.y = 1e300;
	CHECK(text_code(&f) == PROTO_ERR_NONE, "a finite far origin refused");
}

static void text_enums(void)
{
	static const uint32_t over[] = {0, 1, 2, 0x100, 0x80000000u};
	static const uint32_t count[] = {PROTO_ALIGN_COUNT, PROTO_BASELINE_COUNT, PROTO_DIR_COUNT,
					 PROTO_HINT_COUNT};
	struct text_fields f;

	for (int e = 0; e < 4; e++) {
		for (size_t i = 0; i < NELEM(over); i++) {
			uint32_t v = over[i] >= 0x100 ? over[i] : count[e] + over[i];

			f = text_default();
			*(e == 0 ? &f.align : e == 1 ? &f.baseline : e == 2 ? &f.direction
									      : &f.hinting) = v;
			CHECK(text_code(&f) == PROTO_ERR_BAD_VALUE, "enum %d value %u accepted", e,
			      v);
		}
		f = text_default();
		*(e == 0 ? &f.align : e == 1 ? &f.baseline : e == 2 ? &f.direction : &f.hinting) =
			0xffffffffu;
		CHECK(text_code(&f) == PROTO_ERR_BAD_VALUE, "enum %d 0xffffffff accepted", e);
	}
	f = text_default();
	f.font = 0;
	CHECK(text_code(&f) == PROTO_ERR_BAD_VALUE, "font 0 accepted");
	f = text_default();
	f.fallback = 0xffffffffu;
	CHECK(text_code(&f) == PROTO_ERR_NONE, "a fallback id refused by the decoder");
	f = text_default();
	f.token = 1;
	CHECK(text_code(&f) == PROTO_ERR_BAD_VALUE, "TEXT with token 1 accepted");
	f.token = 0x80000000u;
	CHECK(text_code(&f) == PROTO_ERR_BAD_VALUE, "TEXT with token 2^31 accepted");
}

static void text_languages(void)
{
	static const char *const good[] = {"", "ar", "hi", "en-GB", "zh-Hant", "sr-Latn", "x1"};
	/* 8 bytes each as they are written */
	static const char bad[][8] = {
		"abcdefgh", {'e', 'n', 0, 'x'}, {'e', 0, 0, 0, 0, 0, 0, 1}, "e n", "en_US",
		{(char)0xc3, (char)0xa9}, "ar\n", {0, 'a'}, "a.b",
	};
	struct text_fields f;

	for (size_t i = 0; i < NELEM(good); i++) {
		f = text_default();
		memcpy(f.language, good[i], strlen(good[i]));
		CHECK(text_code(&f) == PROTO_ERR_NONE, "language \"%s\" refused", good[i]);
	}
	for (size_t i = 0; i < NELEM(bad); i++) {
		f = text_default();
		memcpy(f.language, bad[i], 8);
		CHECK(text_code(&f) == PROTO_ERR_BAD_VALUE, "bad language %zu accepted", i);
	}
}

/* A TEXT_EXTENTS payload: token @0 glyphs @4, then nine doubles from @8. */
static void extents_payload(uint8_t p[80], uint32_t token, uint32_t glyphs, const double v[9])
{
	put32(p, 0, token);
	put32(p, 4, glyphs);
	for (int i = 0; i < 9; i++)
		putd(p, 8 + 8 * (size_t)i, v[i]);
}

static int event_of(const uint8_t *payload, size_t len, uint16_t flags, struct proto_event *ev)
{
	struct msg m = build(PROTO_TEXT_EXTENTS, flags, payload, len, NULL, 0);
	int ret = proto_decode_event(m.b, m.len, ev);

	free(m.b);
	return ret;
}

static void extents_event(void)
{
	static const double v[9] = {120.5, -3.25, 1.5, -12, 119, 4.75, 14.8, 3.9, 0.5};
	static const double empty[9] = {20, 0, 1, 1, 0, 0, 12, 3, 0};
	static const double bad[] = {NAN, INFINITY, -INFINITY};
	struct proto_event ev;
	uint8_t p[84] = {0};

	extents_payload(p, 0xabcdef01u, 37, v);
	CHECK(event_of(p, 80, 0, &ev) == 0 && ev.opcode == PROTO_TEXT_EXTENTS &&
		      ev.u.text_extents.token == 0xabcdef01u && ev.u.text_extents.glyphs == 37 &&
		      ev.u.text_extents.advance_x == v[0] &&
		      ev.u.text_extents.advance_y == v[1] && ev.u.text_extents.ink_x0 == v[2] &&
		      ev.u.text_extents.ink_y0 == v[3] && ev.u.text_extents.ink_x1 == v[4] &&
		      ev.u.text_extents.ink_y1 == v[5] && ev.u.text_extents.ascent == v[6] &&
		      ev.u.text_extents.descent == v[7] && ev.u.text_extents.line_gap == v[8],
	      "TEXT_EXTENTS not decoded as written");
	extents_payload(p, 1, 0, empty);
	CHECK(event_of(p, 80, 0, &ev) == 0 && ev.u.text_extents.ink_x0 > ev.u.text_extents.ink_x1,
	      "an empty ink box refused");
	for (int i = 0; i < 9; i++) {
		for (size_t k = 0; k < NELEM(bad); k++) {
			double w[9];

			memcpy(w, v, sizeof(w));
			w[i] = bad[k];
			extents_payload(p, 1, 1, w);
			CHECK(event_of(p, 80, 0, &ev) < 0, "field %d = %g accepted", i, bad[k]);
		}
	}
	for (int i = 6; i < 9; i++) {
		double w[9];

		memcpy(w, v, sizeof(w));
		w[i] = -0.5;
		extents_payload(p, 1, 1, w);
		CHECK(event_of(p, 80, 0, &ev) < 0, "a negative metric %d accepted", i);
	}
	extents_payload(p, 1, 1, v);
	CHECK(event_of(p, 76, 0, &ev) < 0, "TEXT_EXTENTS a word short");
	CHECK(event_of(p, 84, 0, &ev) < 0, "TEXT_EXTENTS a word long");
	CHECK(event_of(p, 0, 0, &ev) < 0, "TEXT_EXTENTS empty");
	for (int b = 0; b < 16; b++)
		CHECK(event_of(p, 80, (uint16_t)(1u << b), &ev) < 0, "TEXT_EXTENTS took flag %d",
		      b);
}

/* What proto_encode makes of the structs decodes to them. */
static void encode_decode_round_trip(void)
{
	static uint32_t buf[64];
	struct proto_font_open fo = {3, PROTO_FONT_PATTERN, 1, 9};
	struct proto_font_memfd fm = {4, 0, 8, 1000};
	struct proto_font_close fc = {4};
	struct proto_text t = {.font = 3, .size = 12, .m = {0, -1, 1, 0}, .token = 77, .len = 3,
			       .language = "hi"};
	struct proto_text_extents x = {77, 3, 30, 0, 1, -9, 29, 2, 11, 3, 1};
	struct proto_request req;
	struct proto_event ev;
	const char *why;
	size_t n;

	n = proto_encode(buf, sizeof(buf), PROTO_FONT_OPEN, 0, &fo, sizeof(fo), "monospace", 9);
	CHECK(n == 36 && proto_decode_request(buf, n, &req, &why) == PROTO_ERR_NONE &&
		      !memcmp(&req.u.font_open.f, &fo, sizeof(fo)) &&
		      !memcmp(req.u.font_open.name, "monospace", 9),
	      "FONT_OPEN round trip");
	n = proto_encode(buf, sizeof(buf), PROTO_FONT_MEMFD, 0, &fm, sizeof(fm), NULL, 0);
	CHECK(n == 32 && proto_decode_request(buf, n, &req, &why) == PROTO_ERR_NONE &&
		      !memcmp(&req.u.font_memfd, &fm, sizeof(fm)),
	      "FONT_MEMFD round trip");
	n = proto_encode(buf, sizeof(buf), PROTO_FONT_CLOSE, 0, &fc, sizeof(fc), NULL, 0);
	CHECK(n == 12 && proto_decode_request(buf, n, &req, &why) == PROTO_ERR_NONE &&
		      req.u.font_close.id == 4,
	      "FONT_CLOSE round trip");
	n = proto_encode(buf, sizeof(buf), PROTO_TEXT_MEASURE, 0, &t, sizeof(t), "abc", 3);
	CHECK(n == 108 && proto_decode_request(buf, n, &req, &why) == PROTO_ERR_NONE &&
		      !memcmp(&req.u.text.t, &t, sizeof(t)) && !memcmp(req.u.text.utf8, "abc", 3),
	      "TEXT_MEASURE round trip");
	n = proto_encode(buf, sizeof(buf), PROTO_TEXT, 0, &t, sizeof(t), "abc", 3);
	CHECK(n == 108 && proto_decode_request(buf, n, &req, &why) == PROTO_ERR_BAD_VALUE,
	      "TEXT with TEXT_MEASURE's token accepted");
	n = proto_encode(buf, sizeof(buf), PROTO_TEXT_EXTENTS, 0, &x, sizeof(x), NULL, 0);
	CHECK(n == 88 && proto_decode_event(buf, n, &ev) == 0 &&
		      !memcmp(&ev.u.text_extents, &x, sizeof(x)),
	      "TEXT_EXTENTS round trip");
	CHECK(!strcmp(proto_opcode_name(PROTO_FONT_OPEN), "font_open") &&
		      !strcmp(proto_opcode_name(PROTO_FONT_MEMFD), "font_memfd") &&
		      !strcmp(proto_opcode_name(PROTO_FONT_CLOSE), "font_close") &&
		      !strcmp(proto_opcode_name(PROTO_TEXT), "text") &&
		      !strcmp(proto_opcode_name(PROTO_TEXT_MEASURE), "text_measure") &&
		      !strcmp(proto_opcode_name(PROTO_TEXT_EXTENTS), "text_extents"),
	      "opcode names");
}

int main(void)
{
	RUN(font_open_valid);
	RUN(font_open_refusals);
	RUN(font_memfd_fields);
	RUN(font_close_fields);
	RUN(text_valid);
	RUN(text_lengths);
	RUN(text_sizes);
	RUN(text_numbers);
	RUN(text_enums);
	RUN(text_languages);
	RUN(extents_event);
	RUN(encode_decode_round_trip);
	return check_done();
}
