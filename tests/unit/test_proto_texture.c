// SPDX-License-Identifier: MIT
/*
 * proto: TEXTURE, TEXTURE_DATA, TEXTURE_MEMFD, TEXTURE_DAMAGE,
 * FREE_TEXTURE, SET_TEXTURE, IMAGE (float32 and float64) and SET_BLEND.
 * Messages are written here byte by byte from proto.h's layout (not by
 * the encoder under test) and decoded from exact-size heap copies, so
 * that sanitizers catch any read past their end. Each is decoded valid,
 * then with every field out of range on each side of its bound, with a
 * size a word short or long, and truncated; every refusal comes with a
 * reason.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "proto.h"
#include "proto_msg.h"

static void texture_sizes_formats_and_ids(void)
{
	struct proto_texture t = {7, 16384, 1, PROTO_TEXEL_A8};
	struct proto_request req;
	const char *why;

	CHECK(decode(build(PROTO_TEXTURE, 0, &t, sizeof(t), NULL, 0), &req, &why) ==
			      PROTO_ERR_NONE &&
		      req.u.texture.id == 7 && req.u.texture.width == 16384 &&
		      req.u.texture.height == 1 && req.u.texture.format == PROTO_TEXEL_A8,
	      "a 16384 x 1 A8 texture: %s", why);
	for (uint32_t f = PROTO_TEXEL_ARGB8888; f < PROTO_TEXEL_END; f++) {
		t = (struct proto_texture){1, 3, 5, f};
		CHECK(code_of(PROTO_TEXTURE, 0, &t, sizeof(t), NULL, 0) == PROTO_ERR_NONE,
		      "format %u", f);
	}
	t = (struct proto_texture){0, 3, 5, PROTO_TEXEL_A8};
	CHECK(code_of(PROTO_TEXTURE, 0, &t, sizeof(t), NULL, 0) == PROTO_ERR_BAD_VALUE, "id 0");
	for (uint32_t f = 0; f < 2; f++) {
		t = (struct proto_texture){1, 3, 5, f ? PROTO_TEXEL_END : 0};
		CHECK(code_of(PROTO_TEXTURE, 0, &t, sizeof(t), NULL, 0) == PROTO_ERR_BAD_VALUE,
		      "format %u", t.format);
	}
	const uint32_t sides[][2] = {{0, 1}, {1, 0}, {16385, 1}, {1, 16385}, {UINT32_MAX, 1}};
	for (size_t i = 0; i < sizeof(sides) / sizeof(sides[0]); i++) {
		t = (struct proto_texture){1, sides[i][0], sides[i][1], PROTO_TEXEL_A8};
		CHECK(code_of(PROTO_TEXTURE, 0, &t, sizeof(t), NULL, 0) == PROTO_ERR_LIMIT,
		      "size %u x %u", t.width, t.height);
	}
	t = (struct proto_texture){1, 3, 5, PROTO_TEXEL_A8};
	CHECK(code_of(PROTO_TEXTURE, 0, &t, sizeof(t) - 4, NULL, 0) == PROTO_ERR_BAD_SIZE, "short");
	CHECK(code_of(PROTO_TEXTURE, 0, &t, sizeof(t), &t, 4) == PROTO_ERR_BAD_SIZE, "long");
	CHECK(truncated(PROTO_TEXTURE, &t, sizeof(t)) == PROTO_ERR_BAD_SIZE, "truncated");
	CHECK(code_of(PROTO_TEXTURE, PROTO_F64, &t, sizeof(t), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "F64 taken");
}

/*
 * TEXTURE_DATA of r with bytes of texels following (the count its w, h,
 * format need, or not); *same: the decoded rectangle and texels are the
 * message's.
 */
static enum proto_error data_code(const struct proto_texture_rect *r, size_t bytes,
				  struct proto_request *req, bool *same)
{
	static uint8_t texels[1u << 20];
	struct msg m;
	const char *why;
	enum proto_error e;

	for (size_t i = 0; i < bytes && i < sizeof(texels); i++)
		texels[i] = (uint8_t)(i * 7 + 1);
	m = build(PROTO_TEXTURE_DATA, 0, r, sizeof(*r), texels, bytes);
	e = proto_decode_request(m.b, m.len, req, &why);
	*same = e == PROTO_ERR_NONE && !memcmp(&req->u.texture_data.r, r, sizeof(*r)) &&
		req->u.texture_data.texels == m.b + 8 + sizeof(*r) &&
		!memcmp(req->u.texture_data.texels, texels, bytes);
	free(m.b);
	return e;
}

static void texture_data_carries_its_rows(void)
{
	struct proto_request req;

	for (uint32_t f = PROTO_TEXEL_ARGB8888; f < PROTO_TEXEL_END; f++) {
		/* 5 x 3 texels: 15, 30 or 60 bytes, padded to 4 */
		struct proto_texture_rect r = {9, f, 16379, 2, 5, 3};
		size_t bytes = 15u * proto_texel_bpp(f);
		bool same;

		CHECK(data_code(&r, bytes, &req, &same) == PROTO_ERR_NONE, "format %u", f);
		CHECK(same, "format %u: texels or rectangle not the message's", f);
		/* one padding word more or less: the rows do not match */
		CHECK(data_code(&r, ((bytes + 3) & ~(size_t)3) + 4, &req, &same) == PROTO_ERR_BAD_SIZE,
		      "format %u: a word long", f);
		if (bytes > 4)
			CHECK(data_code(&r, ((bytes + 3) & ~(size_t)3) - 4, &req, &same) ==
				      PROTO_ERR_BAD_SIZE,
			      "format %u: a word short", f);
	}
	const struct proto_texture_rect bad[] = {
		{0, PROTO_TEXEL_A8, 0, 0, 1, 1},      {1, 0, 0, 0, 1, 1},
		{1, PROTO_TEXEL_END, 0, 0, 1, 1},     {1, PROTO_TEXEL_A8, 0, 0, 0, 1},
		{1, PROTO_TEXEL_A8, 0, 0, 1, 0},      {1, PROTO_TEXEL_A8, 16384, 0, 1, 1},
		{1, PROTO_TEXEL_A8, 0, 16384, 1, 1},  {1, PROTO_TEXEL_A8, 16380, 0, 5, 1},
		{1, PROTO_TEXEL_A8, 0, 0, 1, 16385},  {1, PROTO_TEXEL_A8, UINT32_MAX, 0, 2, 1},
		{1, PROTO_TEXEL_A8, 2, 0, UINT32_MAX, 1},
	};
	bool same;

	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++)
		CHECK(data_code(&bad[i], 4, &req, &same) == PROTO_ERR_BAD_VALUE, "bad rectangle %zu",
		      i);
	/* 16384 x 16384 ARGB is a GiB: no message holds it, and the count does not wrap */
	struct proto_texture_rect huge = {1, PROTO_TEXEL_ARGB8888, 0, 0, 16384, 16384};
	CHECK(data_code(&huge, (1u << 20) - 64, &req, &same) == PROTO_ERR_BAD_SIZE,
	      "a GiB of texels");
	struct proto_texture_rect r = {1, PROTO_TEXEL_A8, 0, 0, 1, 1};
	CHECK(code_of(PROTO_TEXTURE_DATA, 0, &r, 20, NULL, 0) == PROTO_ERR_BAD_SIZE,
	      "shorter than its rectangle");
	CHECK(truncated(PROTO_TEXTURE_DATA, &r, sizeof(r)) == PROTO_ERR_BAD_SIZE, "truncated");
}

static void texture_memfd_rows_and_offsets(void)
{
	struct proto_texture_memfd m = {3, 100, 20, PROTO_TEXEL_RGB565, 200, 0, (1ull << 62) - 1};
	struct proto_request req;
	const char *why;

	CHECK(decode(build(PROTO_TEXTURE_MEMFD, 0, &m, sizeof(m), NULL, 0), &req, &why) ==
			      PROTO_ERR_NONE &&
		      req.u.texture_memfd.offset == (1ull << 62) - 1 &&
		      req.u.texture_memfd.stride == 200,
	      "a stride of one row, the largest offset: %s", why);
	m.stride = 199;
	CHECK(code_of(PROTO_TEXTURE_MEMFD, 0, &m, sizeof(m), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "stride a byte short");
	m.stride = UINT32_MAX;
	CHECK(code_of(PROTO_TEXTURE_MEMFD, 0, &m, sizeof(m), NULL, 0) == PROTO_ERR_NONE,
	      "the largest stride");
	m.offset = 1ull << 62;
	CHECK(code_of(PROTO_TEXTURE_MEMFD, 0, &m, sizeof(m), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "offset 2^62");
	m.offset = UINT64_MAX;
	CHECK(code_of(PROTO_TEXTURE_MEMFD, 0, &m, sizeof(m), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "offset 2^64 - 1");
	m = (struct proto_texture_memfd){3, 100, 20, PROTO_TEXEL_RGB565, 200, 1, 0};
	CHECK(code_of(PROTO_TEXTURE_MEMFD, 0, &m, sizeof(m), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "reserved set");
	m = (struct proto_texture_memfd){0, 100, 20, PROTO_TEXEL_RGB565, 200, 0, 0};
	CHECK(code_of(PROTO_TEXTURE_MEMFD, 0, &m, sizeof(m), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "id 0");
	m = (struct proto_texture_memfd){1, 16385, 20, PROTO_TEXEL_A8, 1u << 20, 0, 0};
	CHECK(code_of(PROTO_TEXTURE_MEMFD, 0, &m, sizeof(m), NULL, 0) == PROTO_ERR_LIMIT,
	      "too wide");
	m = (struct proto_texture_memfd){1, 1, 1, 9, 4, 0, 0};
	CHECK(code_of(PROTO_TEXTURE_MEMFD, 0, &m, sizeof(m), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "format 9");
	m = (struct proto_texture_memfd){1, 1, 1, PROTO_TEXEL_A8, 4, 0, 0};
	CHECK(code_of(PROTO_TEXTURE_MEMFD, 0, &m, sizeof(m) - 8, NULL, 0) == PROTO_ERR_BAD_SIZE,
	      "without its offset");
	CHECK(truncated(PROTO_TEXTURE_MEMFD, &m, sizeof(m)) == PROTO_ERR_BAD_SIZE, "truncated");
}

static void damage_free_set_texture_and_blend(void)
{
	struct proto_texture_rect r = {4, 0, 0, 0, 16384, 16384};
	struct proto_set_texture st;
	struct proto_request req;
	const char *why;

	CHECK(decode(build(PROTO_TEXTURE_DAMAGE, 0, &r, sizeof(r), NULL, 0), &req, &why) ==
			      PROTO_ERR_NONE &&
		      req.u.texture_data.r.w == 16384 && !req.u.texture_data.texels,
	      "damage of all 16384 x 16384: %s", why);
	r.format = PROTO_TEXEL_A8;
	CHECK(code_of(PROTO_TEXTURE_DAMAGE, 0, &r, sizeof(r), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "damage with a format");
	r = (struct proto_texture_rect){4, 0, 1, 0, 16384, 1};
	CHECK(code_of(PROTO_TEXTURE_DAMAGE, 0, &r, sizeof(r), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "damage past 16384");
	r = (struct proto_texture_rect){0, 0, 0, 0, 1, 1};
	CHECK(code_of(PROTO_TEXTURE_DAMAGE, 0, &r, sizeof(r), NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "damage of id 0");
	r.id = 1;
	CHECK(code_of(PROTO_TEXTURE_DAMAGE, 0, &r, sizeof(r), &r, 4) == PROTO_ERR_BAD_SIZE,
	      "damage with texels");
	CHECK(code_of(PROTO_FREE_TEXTURE, 0, &(uint32_t){5}, 4, NULL, 0) == PROTO_ERR_NONE, "free");
	CHECK(code_of(PROTO_FREE_TEXTURE, 0, &(uint32_t){0}, 4, NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "free id 0");
	CHECK(code_of(PROTO_FREE_TEXTURE, 0, NULL, 0, NULL, 0) == PROTO_ERR_BAD_SIZE, "free empty");
	for (uint32_t f = 0; f <= PROTO_FILTER_COUNT; f++) {
		for (uint32_t w = 0; w <= PROTO_WRAP_COUNT; w++) {
			bool ok = f < PROTO_FILTER_COUNT && w < PROTO_WRAP_COUNT;

			st = (struct proto_set_texture){0, f, w, PROTO_WRAP_MIRROR};
			CHECK(code_of(PROTO_SET_TEXTURE, 0, &st, sizeof(st), NULL, 0) ==
				      (ok ? PROTO_ERR_NONE : PROTO_ERR_BAD_VALUE),
			      "set_texture filter %u wrap_u %u", f, w);
			st = (struct proto_set_texture){UINT32_MAX, f, PROTO_WRAP_REPEAT, w};
			CHECK(code_of(PROTO_SET_TEXTURE, 0, &st, sizeof(st), NULL, 0) ==
				      (ok ? PROTO_ERR_NONE : PROTO_ERR_BAD_VALUE),
			      "set_texture filter %u wrap_v %u", f, w);
		}
	}
	for (uint32_t op = 0; op <= PROTO_BLEND_COUNT; op++)
		CHECK(code_of(PROTO_SET_BLEND, 0, &op, 4, NULL, 0) ==
			      (op < PROTO_BLEND_COUNT ? PROTO_ERR_NONE : PROTO_ERR_BAD_VALUE),
		      "blend %u", op);
	CHECK(code_of(PROTO_SET_BLEND, 0, &(uint32_t[2]){0, 0}, 8, NULL, 0) == PROTO_ERR_BAD_SIZE,
	      "blend long");
}

/* IMAGE of id and filter with the quad's eight coordinates, float32 or float64. */
static enum proto_error image_code(uint32_t id, uint32_t filter, const double q[8], bool f64,
				   size_t drop, struct proto_request *req)
{
	uint8_t tail[64];
	struct proto_image i = {id, filter};
	const char *why;

	for (int k = 0; k < 8; k++) {
		float f = (float)q[k];

		if (f64)
			memcpy(tail + 8 * k, &q[k], 8);
		else
			memcpy(tail + 4 * k, &f, 4);
	}
	return decode(build(PROTO_IMAGE, f64 ? PROTO_F64 : 0, &i, sizeof(i), tail,
			    (f64 ? 64 : 32) - drop),
		      req, &why);
}

static void image_corners_in_both_encodings(void)
{
	/* values float32 cannot hold: the float64 ones must come through exactly */
	const double q[8] = {0.1, -1e300, 16777217, 2.5, 1e-310, 7, -0.0, 3.0000000001};
	struct proto_request req;
	bool exact = true;

	CHECK(image_code(5, PROTO_FILTER_TRILINEAR, q, true, 0, &req) == PROTO_ERR_NONE &&
		      req.u.image.i.id == 5 && req.u.image.i.filter == PROTO_FILTER_TRILINEAR,
	      "float64 image");
	for (int k = 0; k < 4; k++)
		exact &= req.u.image.q[k].x == q[2 * k] && req.u.image.q[k].y == q[2 * k + 1];
	CHECK(exact, "float64 corners not the message's");
	const double f[8] = {1.5, 2, 3, 4.25, -5, 6, 7, 8e9};
	CHECK(image_code(5, PROTO_FILTER_NEAREST, f, false, 0, &req) == PROTO_ERR_NONE,
	      "float32 image");
	exact = true;
	for (int k = 0; k < 4; k++)
		exact &= req.u.image.q[k].x == (float)f[2 * k] &&
			 req.u.image.q[k].y == (float)f[2 * k + 1];
	CHECK(exact, "float32 corners not the message's");
	for (int k = 0; k < 8; k++) {
		const double bad[3] = {NAN, INFINITY, -INFINITY};

		for (int b = 0; b < 3; b++) {
			double v[8];

			memcpy(v, f, sizeof(v));
			v[k] = bad[b];
			CHECK(image_code(5, 0, v, false, 0, &req) == PROTO_ERR_BAD_VALUE &&
				      image_code(5, 0, v, true, 0, &req) == PROTO_ERR_BAD_VALUE,
			      "coordinate %d = %g", k, bad[b]);
		}
	}
	/* 1e300 is finite as a double and Inf as a float32 */
	double far[8] = {1e300, 0, 1, 0, 1, 1, 0, 1};
	CHECK(image_code(5, 0, far, true, 0, &req) == PROTO_ERR_NONE, "1e300 in float64");
	CHECK(image_code(5, 0, far, false, 0, &req) == PROTO_ERR_BAD_VALUE, "1e300 in float32");
	CHECK(image_code(0, 0, f, false, 0, &req) == PROTO_ERR_BAD_VALUE, "id 0");
	CHECK(image_code(5, PROTO_FILTER_COUNT, f, false, 0, &req) == PROTO_ERR_BAD_VALUE,
	      "filter 3");
	CHECK(image_code(5, 0, f, false, 4, &req) == PROTO_ERR_BAD_SIZE, "float32 a word short");
	CHECK(image_code(5, 0, f, true, 32, &req) == PROTO_ERR_BAD_SIZE,
	      "F64 with float32 corners");
	CHECK(code_of(PROTO_IMAGE, 1, &(uint32_t[10]){5}, 40, NULL, 0) == PROTO_ERR_BAD_VALUE,
	      "flag bit 0");
}

int main(void)
{
	RUN(texture_sizes_formats_and_ids);
	RUN(texture_data_carries_its_rows);
	RUN(texture_memfd_rows_and_offsets);
	RUN(damage_free_set_texture_and_blend);
	RUN(image_corners_in_both_encodings);
	return check_done();
}
