// SPDX-License-Identifier: MIT
/*
 * Encoding, decoding and validation of rasterd messages (see proto.h).
 * Every length field is checked against the message length with 64-bit
 * arithmetic before anything it counts is read.
 */
#include <errno.h>
#include <math.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "proto.h"

#define HDR sizeof(struct proto_header)

_Static_assert(sizeof(struct proto_set_stroke) == 16, "set_stroke layout");
_Static_assert(sizeof(struct proto_set_clip) == 16, "set_clip layout");
_Static_assert(sizeof(struct proto_line) == 16, "line layout");
_Static_assert(sizeof(struct proto_line64) == 32, "line64 layout");
_Static_assert(sizeof(struct proto_rect) == 16, "rect layout");
_Static_assert(sizeof(struct proto_rect64) == 32, "rect64 layout");
_Static_assert(sizeof(struct proto_set_layer) == 24, "set_layer layout");
_Static_assert(sizeof(struct proto_snapshot) == 16, "snapshot layout");
_Static_assert(sizeof(struct proto_welcome) == 40, "welcome layout");
_Static_assert(sizeof(struct proto_error_event) == 12, "error layout");
_Static_assert(sizeof(struct proto_presented) == 24, "presented layout");
_Static_assert(sizeof(struct proto_snapshot_data) == 24, "snapshot_data layout");
_Static_assert(sizeof(struct proto_mesh) == 12, "mesh layout");
_Static_assert(sizeof(struct proto_set_depth) == 12, "set_depth layout");
_Static_assert(sizeof(struct proto_triangles) == 16, "triangles layout");
_Static_assert(sizeof(struct proto_texture) == 16, "texture layout");
_Static_assert(sizeof(struct proto_texture_rect) == 24, "texture_rect layout");
_Static_assert(sizeof(struct proto_texture_memfd) == 32, "texture_memfd layout");
_Static_assert(sizeof(struct proto_set_texture) == 16, "set_texture layout");
_Static_assert(sizeof(struct proto_image) == 8, "image layout");
_Static_assert(sizeof(struct proto_set_stencil) == 16, "set_stencil layout");
_Static_assert(sizeof(struct proto_set_mask) == 12, "set_mask layout");
_Static_assert(sizeof(struct proto_accum) == 8, "accum layout");
_Static_assert(sizeof(struct proto_pose) == 32, "pose layout");
_Static_assert(sizeof(struct proto_motion) == 96, "motion layout");
_Static_assert(sizeof(struct proto_flood) == 24, "flood layout");
_Static_assert(sizeof(struct proto_stats_data) == 80, "stats_data layout");
_Static_assert(sizeof(struct proto_font_open) == 16, "font_open layout");
_Static_assert(sizeof(struct proto_font_memfd) == 24, "font_memfd layout");
_Static_assert(sizeof(struct proto_font_close) == 4, "font_close layout");

/* What the decoder of one request opcode needs to know. */
struct request_rule {
	size_t payload;		/* fixed payload bytes */
	size_t payload64;	/* the same with PROTO_F64, when flags has it */
	bool variable;		/* payload followed by counted data */
	uint16_t flags;		/* flags the opcode defines */
};

#define F64 PROTO_F64
#define I16 PROTO_I16

static const struct request_rule request_rules[PROTO_REQUEST_END] = {
	[PROTO_HELLO] = {sizeof(struct proto_hello), 0, false, 0},
	[PROTO_SET_COLOR] = {sizeof(struct proto_set_color), 0, false, 0},
	[PROTO_SET_AA] = {sizeof(struct proto_set_aa), 0, false, 0},
	[PROTO_SET_STROKE] = {sizeof(struct proto_set_stroke), 0, false, 0},
	[PROTO_SET_FILL_RULE] = {sizeof(struct proto_set_fill_rule), 0, false, 0},
	[PROTO_SET_CLIP] = {sizeof(struct proto_set_clip), 0, false, PROTO_CLIP_RESET},
	[PROTO_CLEAR] = {sizeof(struct proto_clear), 0, false, 0},
	[PROTO_LINE] = {sizeof(struct proto_line), sizeof(struct proto_line64), false, F64},
	[PROTO_POLYLINE] = {sizeof(struct proto_polyline), sizeof(struct proto_polyline), true,
			    PROTO_POLYLINE_CLOSED | F64 | I16},
	[PROTO_POLYGON] = {sizeof(struct proto_polygon), sizeof(struct proto_polygon), true,
			   F64 | I16},
	[PROTO_RECT] = {sizeof(struct proto_rect), sizeof(struct proto_rect64), false, F64},
	[PROTO_SET_LAYER] = {sizeof(struct proto_set_layer), 0, false, 0},
	[PROTO_PRESENT] = {0, 0, false, 0},
	[PROTO_SYNC] = {sizeof(struct proto_sync), 0, false, 0},
	[PROTO_SNAPSHOT] = {sizeof(struct proto_snapshot), 0, false, 0},
	[PROTO_SEGMENTS] = {sizeof(struct proto_segments), sizeof(struct proto_segments), true,
			    F64 | I16},
	[PROTO_POLYGONS] = {sizeof(struct proto_polygons), sizeof(struct proto_polygons), true,
			    F64 | I16},
	[PROTO_MESH] = {sizeof(struct proto_mesh), sizeof(struct proto_mesh), true, F64},
	[PROTO_SET_DEPTH] = {sizeof(struct proto_set_depth), 0, false, 0},
	[PROTO_CLEAR_DEPTH] = {sizeof(struct proto_clear_depth), 0, false, 0},
	[PROTO_FREE_BUFFERS] = {sizeof(struct proto_free_buffers), 0, false, 0},
	[PROTO_SET_FILL_METHOD] = {sizeof(struct proto_set_fill_method), 0, false, 0},
	[PROTO_TESSELLATE] = {sizeof(struct proto_polygon), sizeof(struct proto_polygon), true,
			      F64},
	[PROTO_TEXTURE] = {sizeof(struct proto_texture), 0, false, 0},
	[PROTO_TEXTURE_DATA] = {sizeof(struct proto_texture_rect), 0, true, 0},
	[PROTO_TEXTURE_MEMFD] = {sizeof(struct proto_texture_memfd), 0, false, 0},
	[PROTO_TEXTURE_DAMAGE] = {sizeof(struct proto_texture_rect), 0, false, 0},
	[PROTO_FREE_TEXTURE] = {sizeof(struct proto_free_texture), 0, false, 0},
	[PROTO_SET_TEXTURE] = {sizeof(struct proto_set_texture), 0, false, 0},
	[PROTO_IMAGE] = {sizeof(struct proto_image) + 4 * sizeof(struct proto_point),
			 sizeof(struct proto_image) + 4 * sizeof(struct proto_point64), false, F64},
	[PROTO_SET_BLEND] = {sizeof(struct proto_set_blend), 0, false, 0},
	[PROTO_SET_STENCIL] = {sizeof(struct proto_set_stencil), 0, false, 0},
	[PROTO_CLEAR_STENCIL] = {sizeof(struct proto_clear_stencil), 0, false, 0},
	[PROTO_SET_MASK] = {sizeof(struct proto_set_mask), 0, false, 0},
	[PROTO_CLEAR_MASK] = {sizeof(struct proto_clear_mask), 0, false, 0},
	[PROTO_SET_COLOR_WRITE] = {sizeof(struct proto_set_color_write), 0, false, 0},
	[PROTO_ACCUM] = {sizeof(struct proto_accum), 0, false, 0},
	[PROTO_MOTION] = {sizeof(struct proto_motion), sizeof(struct proto_motion), true, F64},
	[PROTO_FLOOD] = {sizeof(struct proto_flood), 0, false, 0},
	[PROTO_STATS] = {sizeof(struct proto_stats), 0, false, 0},
	[PROTO_SUBSCRIBE] = {sizeof(struct proto_subscribe), 0, false, 0},
	[PROTO_BLANK] = {sizeof(struct proto_blank), 0, false, 0},
	[PROTO_SET_BRIGHTNESS] = {sizeof(struct proto_set_brightness), 0, false, 0},
	[PROTO_FONT_OPEN] = {sizeof(struct proto_font_open), 0, true, 0},
	[PROTO_FONT_MEMFD] = {sizeof(struct proto_font_memfd), 0, false, 0},
	[PROTO_FONT_CLOSE] = {sizeof(struct proto_font_close), 0, false, 0},
	[PROTO_TEXT] = {sizeof(struct proto_text), 0, true, 0},
	[PROTO_TEXT_MEASURE] = {sizeof(struct proto_text), 0, true, 0},
	[PROTO_SERVER_INFO] = {sizeof(struct proto_server_info), 0, false, 0},
};

int proto_check_header(const struct proto_header *h)
{
	if (h->size < HDR || h->size % 4 || h->size > PROTO_MAX_MESSAGE)
		return -EPROTO;
	return 0;
}

static enum proto_error fail(const char **why, enum proto_error code,
			     const char *text)
{
	*why = text;
	return code;
}

static bool finite_point(struct proto_point64 p)
{
	return isfinite(p.x) && isfinite(p.y);
}

/*
 * n points in the request's encoding (float32 widens to double exactly, NaN
 * and Inf too); int16 ones are all finite.
 */
static bool finite_points(const struct proto_request *r, const struct proto_points *p, size_t n)
{
	enum proto_coords enc = proto_request_coords(r);

	if (enc == PROTO_COORDS_I16)
		return true;
	for (size_t i = 0; i < n; i++)
		if (!finite_point(proto_points_get(p, enc, i)))
			return false;
	return true;
}

/* Bytes of one point in the request's encoding. */
static uint64_t point_size(const struct proto_request *r)
{
	static const uint8_t size[] = {
		[PROTO_COORDS_F32] = sizeof(struct proto_point),
		[PROTO_COORDS_F64] = sizeof(struct proto_point64),
		[PROTO_COORDS_I16] = sizeof(struct proto_point16),
	};

	return size[proto_request_coords(r)];
}

/* A rectangle size that keeps x + w within 64-bit signed arithmetic's ease. */
static bool sane_size(uint32_t w, uint32_t h)
{
	return w <= INT32_MAX && h <= INT32_MAX;
}

static enum proto_error check_stroke(const struct proto_set_stroke *s,
				     const char **why)
{
	if (!isfinite(s->width) || s->width < 0)
		return fail(why, PROTO_ERR_BAD_VALUE, "stroke width must be finite and >= 0");
	if (s->cap >= PROTO_CAP_COUNT)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown line cap");
	if (s->join >= PROTO_JOIN_COUNT)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown line join");
	if (!isfinite(s->miter_limit) || s->miter_limit < 1)
		return fail(why, PROTO_ERR_BAD_VALUE, "miter limit must be finite and >= 1");
	return PROTO_ERR_NONE;
}

static enum proto_error check_clip(const struct proto_request *r, const char **why)
{
	const struct proto_set_clip *c = &r->u.set_clip;

	if (!sane_size(c->w, c->h))
		return fail(why, PROTO_ERR_BAD_VALUE, "clip size over 2^31 - 1");
	if ((r->flags & PROTO_CLIP_RESET) && c->w && c->h)
		return fail(why, PROTO_ERR_BAD_VALUE, "clip reset needs w or h of 0");
	return PROTO_ERR_NONE;
}

static enum proto_error check_rect(const struct proto_rect64 *q, const char **why)
{
	if (!finite_point((struct proto_point64){q->x, q->y}) ||
	    !finite_point((struct proto_point64){q->w, q->h}))
		return fail(why, PROTO_ERR_BAD_VALUE, "rectangle not finite");
	if (q->w < 0 || q->h < 0)
		return fail(why, PROTO_ERR_BAD_VALUE, "rectangle size negative");
	return PROTO_ERR_NONE;
}

static enum proto_error check_layer(const struct proto_set_layer *l,
				    const char **why)
{
	if (!sane_size(l->w, l->h))
		return fail(why, PROTO_ERR_BAD_VALUE, "layer size over 2^31 - 1");
	if (!l->w != !l->h)
		return fail(why, PROTO_ERR_BAD_VALUE, "layer w and h must both be 0 or both not");
	if (l->visible > 1)
		return fail(why, PROTO_ERR_BAD_VALUE, "layer visible must be 0 or 1");
	return PROTO_ERR_NONE;
}

static enum proto_error check_snapshot(const struct proto_snapshot *s,
				       const char **why)
{
	if (!sane_size(s->w, s->h))
		return fail(why, PROTO_ERR_BAD_VALUE, "snapshot size over 2^31 - 1");
	if (!s->w != !s->h)
		return fail(why, PROTO_ERR_BAD_VALUE, "snapshot w and h must both be 0 or both not");
	return PROTO_ERR_NONE;
}

static enum proto_error check_depth(const struct proto_set_depth *d, const char **why)
{
	if (d->enable > 1)
		return fail(why, PROTO_ERR_BAD_VALUE, "depth enable must be 0 or 1");
	if (d->func >= PROTO_DEPTH_FUNC_COUNT)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown depth function");
	if (d->write > 1)
		return fail(why, PROTO_ERR_BAD_VALUE, "depth write must be 0 or 1");
	return PROTO_ERR_NONE;
}

/* A texture's size and format, as TEXTURE and TEXTURE_MEMFD give them. */
static enum proto_error check_texture_size(uint32_t id, uint32_t w, uint32_t h, uint32_t format,
					   const char **why)
{
	if (!id)
		return fail(why, PROTO_ERR_BAD_VALUE, "texture id 0 names no texture");
	if (!w || !h || w > PROTO_MAX_TEXTURE_DIM || h > PROTO_MAX_TEXTURE_DIM)
		return fail(why, PROTO_ERR_LIMIT, "texture size must be 1 .. 16384 a side");
	if (!proto_texel_bpp(format))
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown texel format");
	return PROTO_ERR_NONE;
}

/* TEXTURE_MEMFD's rows: each inside an offset a file can have. */
static enum proto_error check_memfd(const struct proto_texture_memfd *t, const char **why)
{
	enum proto_error e = check_texture_size(t->id, t->width, t->height, t->format, why);
	uint64_t row = (uint64_t)t->width * proto_texel_bpp(t->format);

	if (e != PROTO_ERR_NONE)
		return e;
	if (t->stride < row)
		return fail(why, PROTO_ERR_BAD_VALUE, "memfd stride shorter than a row");
	if (t->reserved)
		return fail(why, PROTO_ERR_BAD_VALUE, "memfd reserved field must be 0");
	/* offset < 2^62 and the rows < 2^46 bytes: the sum fits an off_t */
	if (t->offset >> 62)
		return fail(why, PROTO_ERR_BAD_VALUE, "memfd offset too large");
	return PROTO_ERR_NONE;
}

/* A rectangle of a texture (its size is checked against the texture by the daemon). */
static enum proto_error check_texture_rect(const struct proto_texture_rect *t, const char **why)
{
	if (!t->id)
		return fail(why, PROTO_ERR_BAD_VALUE, "texture id 0 names no texture");
	if (!t->w || !t->h || t->x > PROTO_MAX_TEXTURE_DIM || t->y > PROTO_MAX_TEXTURE_DIM ||
	    t->w > PROTO_MAX_TEXTURE_DIM - t->x || t->h > PROTO_MAX_TEXTURE_DIM - t->y)
		return fail(why, PROTO_ERR_BAD_VALUE, "texture rectangle empty or past 16384");
	return PROTO_ERR_NONE;
}

static enum proto_error check_set_texture(const struct proto_set_texture *t, const char **why)
{
	if (t->filter >= PROTO_FILTER_COUNT)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown texture filter");
	if (t->wrap_u >= PROTO_WRAP_COUNT || t->wrap_v >= PROTO_WRAP_COUNT)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown texture wrap");
	return PROTO_ERR_NONE;
}

/* Values of the texture requests of a fixed size. */
static enum proto_error check_texture_fixed(const struct proto_request *r, const char **why)
{
	switch (r->opcode) {
	case PROTO_TEXTURE:
		return check_texture_size(r->u.texture.id, r->u.texture.width,
					  r->u.texture.height, r->u.texture.format, why);
	case PROTO_TEXTURE_MEMFD:
		return check_memfd(&r->u.texture_memfd, why);
	case PROTO_TEXTURE_DAMAGE:
		if (r->u.texture_data.r.format)
			return fail(why, PROTO_ERR_BAD_VALUE, "texture damage format must be 0");
		return check_texture_rect(&r->u.texture_data.r, why);
	case PROTO_FREE_TEXTURE:
		if (!r->u.free_texture.id)
			return fail(why, PROTO_ERR_BAD_VALUE, "texture id 0 names no texture");
		return PROTO_ERR_NONE;
	case PROTO_SET_TEXTURE:
		return check_set_texture(&r->u.set_texture, why);
	default:
		if (r->u.set_blend.op >= PROTO_BLEND_COUNT)
			return fail(why, PROTO_ERR_BAD_VALUE, "unknown blend operator");
		return PROTO_ERR_NONE;
	}
}

static bool bool_field(uint32_t v)
{
	return v <= 1;
}

/* Values of the stencil, mask, colour-write, accumulation and flood requests. */
static enum proto_error check_buffers_fixed(const struct proto_request *r, const char **why)
{
	const struct proto_set_stencil *st = &r->u.set_stencil;
	const struct proto_set_mask *mk = &r->u.set_mask;
	const struct proto_flood *fl = &r->u.flood;

	switch (r->opcode) {
	case PROTO_SET_STENCIL:
		if (!bool_field(st->enable) || st->reserved || st->reserved2)
			return fail(why, PROTO_ERR_BAD_VALUE, "stencil enable must be 0 or 1, reserved 0");
		if (st->func >= PROTO_DEPTH_FUNC_COUNT)
			return fail(why, PROTO_ERR_BAD_VALUE, "unknown stencil function");
		if (st->op_fail >= PROTO_STENCIL_OP_COUNT || st->op_pass >= PROTO_STENCIL_OP_COUNT)
			return fail(why, PROTO_ERR_BAD_VALUE, "unknown stencil operation");
		return PROTO_ERR_NONE;
	case PROTO_CLEAR_STENCIL:
	case PROTO_CLEAR_MASK:
		if (r->u.clear_stencil.value > 255)
			return fail(why, PROTO_ERR_BAD_VALUE, "clear value must be 0 .. 255");
		return PROTO_ERR_NONE;
	case PROTO_SET_MASK:
		if (!bool_field(mk->use) || !bool_field(mk->write))
			return fail(why, PROTO_ERR_BAD_VALUE, "mask use and write must be 0 or 1");
		if (mk->op >= PROTO_MASK_OP_COUNT)
			return fail(why, PROTO_ERR_BAD_VALUE, "unknown mask operation");
		return PROTO_ERR_NONE;
	case PROTO_SET_COLOR_WRITE:
		if (!bool_field(r->u.set_color_write.enable))
			return fail(why, PROTO_ERR_BAD_VALUE, "colour write must be 0 or 1");
		return PROTO_ERR_NONE;
	case PROTO_ACCUM:
		if (r->u.accum.op >= PROTO_ACCUM_OP_COUNT)
			return fail(why, PROTO_ERR_BAD_VALUE, "unknown accumulation operation");
		if (!isfinite(r->u.accum.value))
			return fail(why, PROTO_ERR_BAD_VALUE, "accumulation value not finite");
		return PROTO_ERR_NONE;
	default:
		if (fl->mode >= PROTO_FLOOD_MODE_COUNT)
			return fail(why, PROTO_ERR_BAD_VALUE, "unknown flood fill mode");
		if (fl->connectivity != 4 && fl->connectivity != 8)
			return fail(why, PROTO_ERR_BAD_VALUE, "flood connectivity must be 4 or 8");
		if (fl->tolerance > 255)
			return fail(why, PROTO_ERR_BAD_VALUE, "flood tolerance must be 0 .. 255");
		return PROTO_ERR_NONE;
	}
}

/* Values of the display power and event requests. */
static enum proto_error check_panel_fixed(const struct proto_request *r, const char **why)
{
	switch (r->opcode) {
	case PROTO_SUBSCRIBE:
		if (r->u.subscribe.events & ~PROTO_SUBSCRIBE_ALL)
			return fail(why, PROTO_ERR_BAD_VALUE, "unknown event bits");
		return PROTO_ERR_NONE;
	case PROTO_BLANK:
		if (!bool_field(r->u.blank.blank))
			return fail(why, PROTO_ERR_BAD_VALUE, "blank must be 0 or 1");
		return PROTO_ERR_NONE;
	default:
		if (r->u.set_brightness.percent > 100)
			return fail(why, PROTO_ERR_BAD_VALUE, "brightness must be 0 .. 100");
		return PROTO_ERR_NONE;
	}
}

/* Values of FONT_MEMFD and FONT_CLOSE. */
static enum proto_error check_font_fixed(const struct proto_request *r, const char **why)
{
	const struct proto_font_memfd *f = &r->u.font_memfd;

	if (r->opcode == PROTO_FONT_CLOSE)
		return r->u.font_close.id ? PROTO_ERR_NONE
					  : fail(why, PROTO_ERR_BAD_VALUE, "font id 0 names no font");
	if (!f->id)
		return fail(why, PROTO_ERR_BAD_VALUE, "font id 0 names no font");
	if (!f->length)
		return fail(why, PROTO_ERR_BAD_VALUE, "font memfd length 0");
	if (f->length > PROTO_MAX_FONT_BYTES)
		return fail(why, PROTO_ERR_LIMIT, "font memfd length over 64 MiB");
	/* offset < 2^62 and length <= 2^26: the end fits an off_t */
	if (f->offset >> 62)
		return fail(why, PROTO_ERR_BAD_VALUE, "font memfd offset too large");
	return PROTO_ERR_NONE;
}

/* Values of the fixed-size requests, once their size is known to be right. */
static enum proto_error check_fixed(const struct proto_request *r, const char **why)
{
	switch (r->opcode) {
	case PROTO_SET_AA:
		if (r->u.set_aa.mode >= PROTO_AA_COUNT)
			return fail(why, PROTO_ERR_BAD_VALUE, "unknown antialiasing mode");
		return PROTO_ERR_NONE;
	case PROTO_SET_STROKE:
		return check_stroke(&r->u.set_stroke, why);
	case PROTO_SET_FILL_RULE:
		if (r->u.set_fill_rule.rule >= PROTO_FILL_COUNT)
			return fail(why, PROTO_ERR_BAD_VALUE, "unknown fill rule");
		return PROTO_ERR_NONE;
	case PROTO_SET_CLIP:
		return check_clip(r, why);
	case PROTO_LINE:
		if (!finite_point(r->u.line.a) || !finite_point(r->u.line.b))
			return fail(why, PROTO_ERR_BAD_VALUE, "line end not finite");
		return PROTO_ERR_NONE;
	case PROTO_RECT:
		return check_rect(&r->u.rect, why);
	case PROTO_SET_LAYER:
		return check_layer(&r->u.set_layer, why);
	case PROTO_SNAPSHOT:
		return check_snapshot(&r->u.snapshot, why);
	case PROTO_SET_DEPTH:
		return check_depth(&r->u.set_depth, why);
	case PROTO_CLEAR_DEPTH:
		if (!isfinite(r->u.clear_depth.z))
			return fail(why, PROTO_ERR_BAD_VALUE, "depth clear value not finite");
		return PROTO_ERR_NONE;
	case PROTO_FREE_BUFFERS:
		if (r->u.free_buffers.buffers & ~PROTO_BUFFER_ALL)
			return fail(why, PROTO_ERR_BAD_VALUE, "unknown buffer bits");
		return PROTO_ERR_NONE;
	case PROTO_SET_FILL_METHOD:
		if (r->u.set_fill_method.method >= PROTO_METHOD_COUNT)
			return fail(why, PROTO_ERR_BAD_VALUE, "unknown fill method");
		return PROTO_ERR_NONE;
	case PROTO_TEXTURE:
	case PROTO_TEXTURE_MEMFD:
	case PROTO_TEXTURE_DAMAGE:
	case PROTO_FREE_TEXTURE:
	case PROTO_SET_TEXTURE:
	case PROTO_SET_BLEND:
		return check_texture_fixed(r, why);
	case PROTO_SET_STENCIL:
	case PROTO_CLEAR_STENCIL:
	case PROTO_SET_MASK:
	case PROTO_CLEAR_MASK:
	case PROTO_SET_COLOR_WRITE:
	case PROTO_ACCUM:
	case PROTO_FLOOD:
		return check_buffers_fixed(r, why);
	case PROTO_SUBSCRIBE:
	case PROTO_BLANK:
	case PROTO_SET_BRIGHTNESS:
		return check_panel_fixed(r, why);
	case PROTO_FONT_MEMFD:
	case PROTO_FONT_CLOSE:
		return check_font_fixed(r, why);
	default:
		return PROTO_ERR_NONE;
	}
}

static enum proto_error decode_polyline(const uint8_t *m, size_t len,
					struct proto_request *r, const char **why)
{
	uint32_t count;

	memcpy(&count, m + HDR, sizeof(count));
	if (count > PROTO_MAX_POINTS)
		return fail(why, PROTO_ERR_LIMIT, "polyline has too many points");
	if ((uint64_t)HDR + 4 + (uint64_t)count * point_size(r) != len)
		return fail(why, PROTO_ERR_BAD_SIZE, "size does not match the point count");
	r->u.polyline.count = count;
	r->u.polyline.pts = (const struct proto_points *)(m + HDR + 4);
	if (!finite_points(r, r->u.polyline.pts, count))
		return fail(why, PROTO_ERR_BAD_VALUE, "polyline point not finite");
	return PROTO_ERR_NONE;
}

static enum proto_error decode_segments(const uint8_t *m, size_t len,
					struct proto_request *r, const char **why)
{
	uint32_t count;

	memcpy(&count, m + HDR, sizeof(count));
	if (count > PROTO_MAX_SEGMENTS)
		return fail(why, PROTO_ERR_LIMIT, "too many segments");
	if ((uint64_t)HDR + 4 + (uint64_t)count * 2 * point_size(r) != len)
		return fail(why, PROTO_ERR_BAD_SIZE, "size does not match the segment count");
	r->u.segments.count = count;
	r->u.segments.pts = (const struct proto_points *)(m + HDR + 4);
	if (!finite_points(r, r->u.segments.pts, 2 * (size_t)count))
		return fail(why, PROTO_ERR_BAD_VALUE, "segment end not finite");
	if (r->flags & PROTO_I16)
		proto_segments16_extent((const struct proto_point16 *)r->u.segments.pts, count,
					&r->u.segments.extent);
	return PROTO_ERR_NONE;
}

/* What decode_runs says about each way a POLYGON or POLYGONS can be wrong. */
struct runs_text {
	const char *too_many_runs, *too_small, *too_many_points, *mismatch, *not_finite;
};

static const struct runs_text polygon_text = {
	"polygon has too many contours", "size too small for the contour counts",
	"polygon has too many points", "size does not match the point counts",
	"polygon point not finite",
};

static const struct runs_text polygons_text = {
	"too many polygons", "size too small for the polygon counts",
	"polygons have too many points in all", "size does not match the point counts",
	"polygon point not finite",
};

/*
 * nc u32 point counts at byte head of the payload, then the points of all
 * of them: POLYGON, POLYGONS, TESSELLATE (head 4) and MOTION.
 */
static enum proto_error decode_runs(const uint8_t *m, size_t len, struct proto_request *r,
				    size_t head, uint32_t nc, struct proto_runs *out,
				    const struct runs_text *text, const char **why)
{
	const uint32_t *counts = (const uint32_t *)(m + HDR + head);
	uint64_t sum = 0;

	if (nc > PROTO_MAX_CONTOURS)
		return fail(why, PROTO_ERR_LIMIT, text->too_many_runs);
	if ((uint64_t)HDR + head + (uint64_t)nc * 4 > len)
		return fail(why, PROTO_ERR_BAD_SIZE, text->too_small);
	for (uint32_t i = 0; i < nc; i++)
		sum += counts[i];
	if (sum > PROTO_MAX_POINTS)
		return fail(why, PROTO_ERR_LIMIT, text->too_many_points);
	if ((uint64_t)HDR + head + (uint64_t)nc * 4 + sum * point_size(r) != len)
		return fail(why, PROTO_ERR_BAD_SIZE, text->mismatch);
	out->ncontours = nc;
	out->npoints = (uint32_t)sum;
	out->counts = counts;
	out->pts = (const struct proto_points *)(counts + nc);
	if (!finite_points(r, out->pts, sum))
		return fail(why, PROTO_ERR_BAD_VALUE, text->not_finite);
	return PROTO_ERR_NONE;
}

/* POLYGON's layout: its contour count, then decode_runs. */
static enum proto_error decode_polygon(const uint8_t *m, size_t len, struct proto_request *r,
				       const struct runs_text *text, const char **why)
{
	uint32_t nc;

	memcpy(&nc, m + HDR, sizeof(nc));
	return decode_runs(m, len, r, 4, nc, &r->u.polygon, text, why);
}

static bool finite_pose(const struct proto_pose *p)
{
	return isfinite(p->tx) && isfinite(p->ty) && isfinite(p->angle) && isfinite(p->scale) &&
	       p->scale > 0;
}

/* MOTION: the motion, then a polygon as POLYGON's. */
static enum proto_error decode_motion(const uint8_t *m, size_t len, struct proto_request *r,
				      const char **why)
{
	struct proto_motion *mo = &r->u.motion.m;
	enum proto_error e;

	memcpy(mo, m + HDR, sizeof(*mo));
	e = decode_runs(m, len, r, sizeof(*mo), mo->ncontours, &r->u.motion.poly,
			&polygon_text, why);
	if (e != PROTO_ERR_NONE)
		return e;
	if (mo->samples < 1 || mo->samples > PROTO_MAX_TIME_SAMPLES)
		return fail(why, PROTO_ERR_BAD_VALUE, "motion samples must be 1 .. 256");
	if (mo->time >= PROTO_TIME_COUNT)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown time sample placement");
	if (!isfinite(mo->pivot_x) || !isfinite(mo->pivot_y) || !finite_pose(&mo->from) ||
	    !finite_pose(&mo->to))
		return fail(why, PROTO_ERR_BAD_VALUE, "motion pose not finite or scale not > 0");
	return PROTO_ERR_NONE;
}

/* A vertex's coordinates in the request's encoding, then a u32 colour. */
uint32_t proto_vertex_size(uint16_t attrs, bool f64)
{
	uint32_t coords = 2 + !!(attrs & PROTO_VERTEX_Z) + !!(attrs & PROTO_VERTEX_W) +
			  2 * !!(attrs & PROTO_VERTEX_UV);

	return coords * (f64 ? 8 : 4) + (attrs & PROTO_VERTEX_COLOR ? 4 : 0);
}

/* One coordinate of a vertex at b, as a double: the bytes after it. */
static const uint8_t *read_coord(const uint8_t *b, bool f64, double *out)
{
	float f;

	if (f64) {
		memcpy(out, b, sizeof(*out));
		return b + sizeof(*out);
	}
	memcpy(&f, b, sizeof(f));
	*out = f;
	return b + sizeof(f);
}

struct proto_vertex64 proto_vertex_get(const struct proto_request *req, uint32_t i)
{
	const uint8_t *b = req->u.mesh.vertices + (size_t)i * req->u.mesh.vertex_size;
	uint16_t attrs = req->u.mesh.m.attrs;
	bool f64 = proto_request_f64(req);
	struct proto_vertex64 v = {.w = 1};

	b = read_coord(b, f64, &v.x);
	b = read_coord(b, f64, &v.y);
	if (attrs & PROTO_VERTEX_Z)
		b = read_coord(b, f64, &v.z);
	if (attrs & PROTO_VERTEX_W)
		b = read_coord(b, f64, &v.w);
	if (attrs & PROTO_VERTEX_UV) {
		b = read_coord(b, f64, &v.u);
		b = read_coord(b, f64, &v.v);
	}
	if (attrs & PROTO_VERTEX_COLOR)
		memcpy(&v.color, b, sizeof(v.color));
	return v;
}

static uint8_t *put_coord(uint8_t *b, double d, bool f64)
{
	float f = (float)d;

	if (f64) {
		memcpy(b, &d, sizeof(d));
		return b + sizeof(d);
	}
	memcpy(b, &f, sizeof(f));
	return b + sizeof(f);
}

uint8_t *proto_vertex_put(uint8_t *b, const struct proto_vertex64 *v, uint16_t attrs, bool f64)
{
	b = put_coord(b, v->x, f64);
	b = put_coord(b, v->y, f64);
	if (attrs & PROTO_VERTEX_Z)
		b = put_coord(b, v->z, f64);
	if (attrs & PROTO_VERTEX_W)
		b = put_coord(b, v->w, f64);
	if (attrs & PROTO_VERTEX_UV) {
		b = put_coord(b, v->u, f64);
		b = put_coord(b, v->v, f64);
	}
	if (attrs & PROTO_VERTEX_COLOR) {
		memcpy(b, &v->color, sizeof(v->color));
		b += sizeof(v->color);
	}
	return b;
}

/* The fields of a MESH header on their own, before any count is trusted. */
static enum proto_error check_mesh_header(const struct proto_mesh *h, const char **why)
{
	if (h->attrs & ~PROTO_VERTEX_ALL)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown vertex attribute bits");
	if (h->topology >= PROTO_TOPO_COUNT)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown mesh topology");
	if (h->nindices ? h->index_size != 2 && h->index_size != 4 : h->index_size != 0)
		return fail(why, PROTO_ERR_BAD_VALUE,
			    "index size must be 2 or 4 with indices, 0 without");
	return PROTO_ERR_NONE;
}

/* The indices and vertices of a MESH whose size is known to be right. */
static enum proto_error check_mesh_data(const struct proto_request *r, const char **why)
{
	const struct proto_mesh *h = &r->u.mesh.m;
	uint32_t count = h->nindices ? h->nindices : h->nvertices;

	if (h->topology == PROTO_TOPO_LIST && count % 3)
		return fail(why, PROTO_ERR_BAD_VALUE,
			    "triangle list count is not a multiple of 3");
	for (uint32_t i = 0; i < h->nindices; i++)
		if (proto_index_get(r, i) >= h->nvertices)
			return fail(why, PROTO_ERR_BAD_VALUE, "mesh index out of range");
	for (uint32_t i = 0; i < h->nvertices; i++) {
		struct proto_vertex64 v = proto_vertex_get(r, i);

		if (!finite_point((struct proto_point64){v.x, v.y}) ||
		    !finite_point((struct proto_point64){v.z, v.w}) ||
		    !finite_point((struct proto_point64){v.u, v.v}))
			return fail(why, PROTO_ERR_BAD_VALUE, "mesh vertex not finite");
		if (v.w <= 0)
			return fail(why, PROTO_ERR_BAD_VALUE, "mesh vertex w <= 0");
	}
	return PROTO_ERR_NONE;
}

static enum proto_error decode_mesh(const uint8_t *m, size_t len, struct proto_request *r,
				    const char **why)
{
	struct proto_mesh *h = &r->u.mesh.m;
	enum proto_error e;
	uint64_t vbytes, ibytes;

	memcpy(h, m + HDR, sizeof(*h));
	e = check_mesh_header(h, why);
	if (e != PROTO_ERR_NONE)
		return e;
	r->u.mesh.vertex_size = proto_vertex_size(h->attrs, proto_request_f64(r));
	vbytes = (uint64_t)h->nvertices * r->u.mesh.vertex_size;
	ibytes = ((uint64_t)h->nindices * h->index_size + 3) & ~(uint64_t)3;
	if (HDR + sizeof(*h) + vbytes + ibytes != len)
		return fail(why, PROTO_ERR_BAD_SIZE,
			    "size does not match the vertex and index counts");
	r->u.mesh.vertices = m + HDR + sizeof(*h);
	r->u.mesh.indices = h->nindices ? r->u.mesh.vertices + vbytes : NULL;
	return check_mesh_data(r, why);
}

/* TEXTURE_DATA: the rectangle, then its rows of texels. */
static enum proto_error decode_texture_data(const uint8_t *m, size_t len,
					    struct proto_request *r, const char **why)
{
	struct proto_texture_rect *t = &r->u.texture_data.r;
	enum proto_error e;
	uint64_t bytes;

	memcpy(t, m + HDR, sizeof(*t));
	e = check_texture_rect(t, why);
	if (e != PROTO_ERR_NONE)
		return e;
	if (!proto_texel_bpp(t->format))
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown texel format");
	bytes = (uint64_t)t->w * t->h * proto_texel_bpp(t->format);
	if (HDR + sizeof(*t) + ((bytes + 3) & ~(uint64_t)3) != len)
		return fail(why, PROTO_ERR_BAD_SIZE, "size does not match the texel rectangle");
	r->u.texture_data.texels = m + HDR + sizeof(*t);
	return PROTO_ERR_NONE;
}

/* IMAGE: the texture and filter, then the quad's corners as doubles. */
static enum proto_error decode_image(const uint8_t *m, struct proto_request *r, const char **why)
{
	const struct proto_points *pts =
		(const struct proto_points *)(m + HDR + sizeof(struct proto_image));

	memcpy(&r->u.image.i, m + HDR, sizeof(r->u.image.i));
	for (size_t i = 0; i < 4; i++) {
		r->u.image.q[i] = proto_points_get(pts, proto_request_f64(r), i);
		if (!finite_point(r->u.image.q[i]))
			return fail(why, PROTO_ERR_BAD_VALUE, "image corner not finite");
	}
	if (!r->u.image.i.id)
		return fail(why, PROTO_ERR_BAD_VALUE, "texture id 0 names no texture");
	if (r->u.image.i.filter >= PROTO_FILTER_COUNT)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown texture filter");
	return PROTO_ERR_NONE;
}

/* LINE and RECT: two pairs of coordinates, copied out as doubles. */
static enum proto_error decode_pairs(const uint8_t *m, struct proto_request *r, const char **why)
{
	const struct proto_points *pts = (const struct proto_points *)(m + HDR);
	struct proto_point64 p = proto_points_get(pts, proto_request_f64(r), 0);
	struct proto_point64 q = proto_points_get(pts, proto_request_f64(r), 1);

	if (r->opcode == PROTO_LINE)
		r->u.line = (struct proto_line64){p, q};
	else
		r->u.rect = (struct proto_rect64){p.x, p.y, q.x, q.y};
	return check_fixed(r, why);
}

/* FONT_OPEN: the font's id and kind, then its path or pattern. */
static enum proto_error decode_font_open(const uint8_t *m, size_t len, struct proto_request *r,
					 const char **why)
{
	struct proto_font_open *f = &r->u.font_open.f;
	const char *name = (const char *)(m + HDR + sizeof(*f));

	memcpy(f, m + HDR, sizeof(*f));
	if (f->len > PROTO_MAX_FONT_NAME)
		return fail(why, PROTO_ERR_LIMIT, "font path or pattern over 1024 bytes");
	if (proto_message_size(sizeof(*f), f->len) != len)
		return fail(why, PROTO_ERR_BAD_SIZE, "size does not match the font name's length");
	if (!f->id)
		return fail(why, PROTO_ERR_BAD_VALUE, "font id 0 names no font");
	if (f->kind >= PROTO_FONT_KIND_COUNT)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown font kind");
	if (!f->len)
		return fail(why, PROTO_ERR_BAD_VALUE, "font path or pattern empty");
	if (memchr(name, '\0', f->len))
		return fail(why, PROTO_ERR_BAD_VALUE, "font path or pattern holds a NUL");
	if (f->kind == PROTO_FONT_FILE && name[0] != '/')
		return fail(why, PROTO_ERR_BAD_VALUE, "font path not absolute");
	r->u.font_open.name = name;
	return PROTO_ERR_NONE;
}

static double absd(double v)
{
	return v < 0 ? -v : v;
}

/*
 * Whether size times the larger singular value of m (xx xy yx yy, finite)
 * is within (0, PROTO_MAX_TEXT_SIZE]: PROTO_ERR_NONE, PROTO_ERR_LIMIT over
 * it, PROTO_ERR_BAD_VALUE when it is 0. Without a square root (proto
 * needs no libm): with k the largest |m[i]|, m/k has singular values in
 * [0, 2], and s = size k times that larger one is at most L = max / (size k)
 * when L^2 - (m/k)^T (m/k) is positive semi-definite.
 */
static enum proto_error check_text_scale(double size, const double m[4])
{
	double k = 0, n[4], a, b, d, l;

	for (int i = 0; i < 4; i++)
		k = absd(m[i]) > k ? absd(m[i]) : k;
	if (k == 0 || size * k == 0)
		return PROTO_ERR_BAD_VALUE;
	if (!(size * k <= PROTO_MAX_TEXT_SIZE))
		return PROTO_ERR_LIMIT;
	for (int i = 0; i < 4; i++)
		n[i] = m[i] / k;
	a = n[0] * n[0] + n[2] * n[2];
	b = n[0] * n[1] + n[2] * n[3];
	d = n[1] * n[1] + n[3] * n[3];
	l = PROTO_MAX_TEXT_SIZE / (size * k);
	l *= l;
	if (l < a || l < d || (l - a) * (l - d) < b * b)
		return PROTO_ERR_LIMIT;
	return PROTO_ERR_NONE;
}

/* A BCP 47 tag of letters, digits and '-', NUL-padded: at most 7 bytes, or all zero. */
static bool language_ok(const char lang[PROTO_TEXT_LANGUAGE])
{
	size_t n = strnlen(lang, PROTO_TEXT_LANGUAGE);

	if (n == PROTO_TEXT_LANGUAGE)
		return false;
	for (size_t i = 0; i < n; i++) {
		unsigned char c = (unsigned char)lang[i];

		if (!(c == '-' || (c >= '0' && c <= '9') || ((c | 0x20) >= 'a' && (c | 0x20) <= 'z')))
			return false;
	}
	for (size_t i = n; i < PROTO_TEXT_LANGUAGE; i++)
		if (lang[i])
			return false;
	return true;
}

/* TEXT and TEXT_MEASURE's fields, the UTF-8 aside (the daemon's shaper reads it). */
static enum proto_error check_text(const struct proto_request *r, const char **why)
{
	const struct proto_text *t = &r->u.text.t;
	bool finite = isfinite(t->x) && isfinite(t->y);

	for (int i = 0; i < 4; i++)
		finite = finite && isfinite(t->m[i]);
	if (!t->font)
		return fail(why, PROTO_ERR_BAD_VALUE, "font id 0 names no font");
	if (!isfinite(t->size) || t->size <= 0)
		return fail(why, PROTO_ERR_BAD_VALUE, "text size must be finite and > 0");
	if (!finite)
		return fail(why, PROTO_ERR_BAD_VALUE, "text origin or matrix not finite");
	switch (check_text_scale(t->size, t->m)) {
	case PROTO_ERR_LIMIT:
		return fail(why, PROTO_ERR_LIMIT, "text size over 4096 px after the matrix");
	case PROTO_ERR_BAD_VALUE:
		return fail(why, PROTO_ERR_BAD_VALUE, "text matrix scales the size to 0");
	default:
		break;
	}
	if (t->align >= PROTO_ALIGN_COUNT)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown text alignment");
	if (t->baseline >= PROTO_BASELINE_COUNT)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown text baseline");
	if (t->direction >= PROTO_DIR_COUNT)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown text direction");
	if (t->hinting >= PROTO_HINT_COUNT)
		return fail(why, PROTO_ERR_BAD_VALUE, "unknown text hinting");
	if (!language_ok(t->language))
		return fail(why, PROTO_ERR_BAD_VALUE,
			    "text language not a NUL-padded tag of letters, digits and '-'");
	if (r->opcode == PROTO_TEXT && t->token)
		return fail(why, PROTO_ERR_BAD_VALUE, "text token must be 0 (TEXT_MEASURE's)");
	return PROTO_ERR_NONE;
}

/* TEXT and TEXT_MEASURE: struct proto_text, then len bytes of UTF-8. */
static enum proto_error decode_text(const uint8_t *m, size_t len, struct proto_request *r,
				    const char **why)
{
	struct proto_text *t = &r->u.text.t;

	memcpy(t, m + HDR, sizeof(*t));
	if (t->len > PROTO_MAX_TEXT)
		return fail(why, PROTO_ERR_LIMIT, "text over 65536 bytes");
	if (proto_message_size(sizeof(*t), t->len) != len)
		return fail(why, PROTO_ERR_BAD_SIZE, "size does not match the text's length");
	r->u.text.utf8 = (const char *)(m + HDR + sizeof(*t));
	return check_text(r, why);
}

enum proto_error proto_decode_request(const void *msg, size_t len,
				      struct proto_request *req, const char **why)
{
	const uint8_t *m = msg;
	const struct request_rule *rule;
	struct proto_header h;
	size_t payload;

	if (len < HDR)
		return fail(why, PROTO_ERR_BAD_SIZE, "message shorter than its header");
	memcpy(&h, m, HDR);
	if (h.size != len || proto_check_header(&h))
		return fail(why, PROTO_ERR_BAD_SIZE, "broken message size");
	if (h.opcode < PROTO_HELLO || h.opcode >= PROTO_REQUEST_END)
		return fail(why, PROTO_ERR_BAD_OPCODE, "unknown request opcode");
	rule = &request_rules[h.opcode];
	if (h.flags & ~rule->flags)
		return fail(why, PROTO_ERR_BAD_VALUE, "undefined flag bits");
	if ((h.flags & (F64 | I16)) == (F64 | I16))
		return fail(why, PROTO_ERR_BAD_VALUE, "points both float64 and int16");
	payload = h.flags & PROTO_F64 ? rule->payload64 : rule->payload;
	if (rule->variable ? len < HDR + payload : len != HDR + payload)
		return fail(why, PROTO_ERR_BAD_SIZE, "size does not match the opcode");
	memset(req, 0, sizeof(*req));
	req->opcode = h.opcode;
	req->flags = h.flags;
	if (h.opcode == PROTO_POLYLINE)
		return decode_polyline(m, len, req, why);
	if (h.opcode == PROTO_POLYGON || h.opcode == PROTO_TESSELLATE)
		return decode_polygon(m, len, req, &polygon_text, why);
	if (h.opcode == PROTO_POLYGONS)
		return decode_polygon(m, len, req, &polygons_text, why);
	if (h.opcode == PROTO_MOTION)
		return decode_motion(m, len, req, why);
	if (h.opcode == PROTO_SEGMENTS)
		return decode_segments(m, len, req, why);
	if (h.opcode == PROTO_MESH)
		return decode_mesh(m, len, req, why);
	if (h.opcode == PROTO_LINE || h.opcode == PROTO_RECT)
		return decode_pairs(m, req, why);
	if (h.opcode == PROTO_TEXTURE_DATA)
		return decode_texture_data(m, len, req, why);
	if (h.opcode == PROTO_IMAGE)
		return decode_image(m, req, why);
	if (h.opcode == PROTO_FONT_OPEN)
		return decode_font_open(m, len, req, why);
	if (h.opcode == PROTO_TEXT || h.opcode == PROTO_TEXT_MEASURE)
		return decode_text(m, len, req, why);
	memcpy(&req->u, m + HDR, rule->payload);
	return check_fixed(req, why);
}

size_t proto_encode(void *buf, size_t cap, uint16_t opcode, uint16_t flags,
		    const void *payload, size_t payload_len,
		    const void *tail, size_t tail_len)
{
	struct proto_header h = { .opcode = opcode, .flags = flags };
	uint8_t *b = buf;
	size_t size;

	if (payload_len > PROTO_MAX_MESSAGE || tail_len > PROTO_MAX_MESSAGE)
		return 0;
	size = proto_message_size(payload_len, tail_len);
	if (size > PROTO_MAX_MESSAGE || size > cap)
		return 0;
	h.size = (uint32_t)size;
	memcpy(b, &h, HDR);
	if (payload_len)
		memcpy(b + HDR, payload, payload_len);
	if (tail_len)
		memcpy(b + HDR + payload_len, tail, tail_len);
	memset(b + HDR + payload_len + tail_len, 0, size - HDR - payload_len - tail_len);
	return size;
}

static int decode_error_event(const uint8_t *m, size_t len, struct proto_event *ev)
{
	struct proto_error_event *e = &ev->u.error.e;

	if (len < HDR + sizeof(*e))
		return -EPROTO;
	memcpy(e, m + HDR, sizeof(*e));
	if (e->len > PROTO_MAX_ERROR_TEXT)
		return -EPROTO;
	if (proto_message_size(sizeof(*e), e->len) != len)
		return -EPROTO;
	ev->u.error.text = (const char *)(m + HDR + sizeof(*e));
	return 0;
}

static int decode_snapshot_event(const uint8_t *m, size_t len, struct proto_event *ev)
{
	struct proto_snapshot_data *d = &ev->u.snapshot.d;

	if (len < HDR + sizeof(*d))
		return -EPROTO;
	memcpy(d, m + HDR, sizeof(*d));
	/* w * h < 2^64; len is bounded, so compare pixel counts, not bytes */
	if ((uint64_t)d->w * d->h != (len - HDR - sizeof(*d)) / 4)
		return -EPROTO;
	if (d->w != d->total_w || d->h > d->total_h)
		return -EPROTO;
	ev->u.snapshot.pixels = (const uint32_t *)(m + HDR + sizeof(*d));
	return 0;
}

static int decode_triangles_event(const uint8_t *m, size_t len, struct proto_event *ev)
{
	struct proto_triangles *t = &ev->u.triangles.t;

	if (len < HDR + sizeof(*t))
		return -EPROTO;
	memcpy(t, m + HDR, sizeof(*t));
	if (HDR + sizeof(*t) + (uint64_t)t->count * 6 * sizeof(double) != len)
		return -EPROTO;
	if (t->count > t->total)
		return -EPROTO;
	ev->u.triangles.coords = m + HDR + sizeof(*t);
	return 0;
}

/* SERVER_INFO_DATA: three texts of at most PROTO_MAX_INFO_TEXT bytes filling the message. */
static int decode_server_info_event(const uint8_t *m, size_t len, struct proto_event *ev)
{
	struct proto_server_info_data *d = &ev->u.server_info.d;
	const char *t = (const char *)(m + HDR + sizeof(*d));

	if (len < HDR + sizeof(*d))
		return -EPROTO;
	memcpy(d, m + HDR, sizeof(*d));
	if (d->version_len > PROTO_MAX_INFO_TEXT || d->backend_len > PROTO_MAX_INFO_TEXT ||
	    d->backends_len > PROTO_MAX_INFO_TEXT)
		return -EPROTO;
	if (proto_message_size(sizeof(*d), (size_t)d->version_len + d->backend_len +
					    d->backends_len) != len)
		return -EPROTO;
	ev->u.server_info.version = t;
	ev->u.server_info.backend = t + d->version_len;
	ev->u.server_info.backends = t + d->version_len + d->backend_len;
	return 0;
}

/* The flags an event opcode defines. */
static uint16_t event_flags(uint16_t opcode)
{
	switch (opcode) {
	case PROTO_SNAPSHOT_DATA:
		return PROTO_SNAPSHOT_LAST;
	case PROTO_TRIANGLES:
		return PROTO_TRIANGLES_LAST;
	default:
		return 0;
	}
}

/* Copy a fixed event payload of exactly n bytes. */
static int decode_fixed_event(const uint8_t *m, size_t len, void *dst, size_t n)
{
	if (len != HDR + n)
		return -EPROTO;
	memcpy(dst, m + HDR, n);
	return 0;
}

/* An INPUT whose pressed is 0 or 1 and whose name ends in NUL. */
static int decode_input_event(const uint8_t *m, size_t len, struct proto_event *ev)
{
	const struct proto_input *in = &ev->u.input;

	if (decode_fixed_event(m, len, &ev->u.input, sizeof(ev->u.input)))
		return -EPROTO;
	if (!bool_field(in->pressed) || in->name[PROTO_INPUT_NAME - 1])
		return -EPROTO;
	return 0;
}

static int decode_power_event(const uint8_t *m, size_t len, struct proto_event *ev)
{
	const struct proto_power *p = &ev->u.power;

	if (decode_fixed_event(m, len, &ev->u.power, sizeof(ev->u.power)))
		return -EPROTO;
	if (!bool_field(p->blanked) || p->reason >= PROTO_POWER_REASON_COUNT || p->reserved ||
	    (p->brightness > 100 && p->brightness != PROTO_BRIGHTNESS_NONE))
		return -EPROTO;
	return 0;
}

/* TEXT_EXTENTS: every number finite, the font's metrics not negative. */
static int decode_text_extents(const uint8_t *m, size_t len, struct proto_event *ev)
{
	const struct proto_text_extents *t = &ev->u.text_extents;

	if (decode_fixed_event(m, len, &ev->u.text_extents, sizeof(*t)))
		return -EPROTO;
	const double v[] = {t->advance_x, t->advance_y, t->ink_x0,   t->ink_y0,  t->ink_x1,
			    t->ink_y1,	   t->ascent,	  t->descent, t->line_gap};

	for (size_t i = 0; i < sizeof(v) / sizeof(v[0]); i++)
		if (!isfinite(v[i]))
			return -EPROTO;
	if (t->ascent < 0 || t->descent < 0 || t->line_gap < 0)
		return -EPROTO;
	return 0;
}

int proto_decode_event(const void *msg, size_t len, struct proto_event *ev)
{
	const uint8_t *m = msg;
	struct proto_header h;

	if (len < HDR)
		return -EPROTO;
	memcpy(&h, m, HDR);
	if (h.size != len || proto_check_header(&h))
		return -EPROTO;
	if (h.flags & ~event_flags(h.opcode))
		return -EPROTO;
	memset(ev, 0, sizeof(*ev));
	ev->opcode = h.opcode;
	ev->flags = h.flags;
	switch (h.opcode) {
	case PROTO_WELCOME:
		return decode_fixed_event(m, len, &ev->u.welcome, sizeof(ev->u.welcome));
	case PROTO_ERROR:
		return decode_error_event(m, len, ev);
	case PROTO_PRESENTED:
		return decode_fixed_event(m, len, &ev->u.presented, sizeof(ev->u.presented));
	case PROTO_SYNC_DONE:
		return decode_fixed_event(m, len, &ev->u.sync_done, sizeof(ev->u.sync_done));
	case PROTO_SNAPSHOT_DATA:
		return decode_snapshot_event(m, len, ev);
	case PROTO_TRIANGLES:
		return decode_triangles_event(m, len, ev);
	case PROTO_STATS_DATA:
		return decode_fixed_event(m, len, &ev->u.stats, sizeof(ev->u.stats));
	case PROTO_INPUT:
		return decode_input_event(m, len, ev);
	case PROTO_POWER:
		return decode_power_event(m, len, ev);
	case PROTO_TEXT_EXTENTS:
		return decode_text_extents(m, len, ev);
	case PROTO_SERVER_INFO_DATA:
		return decode_server_info_event(m, len, ev);
	default:
		return -EPROTO;
	}
}

static const char *const request_names[PROTO_REQUEST_END] = {
	[PROTO_HELLO] = "hello",
	[PROTO_SET_COLOR] = "set_color",
	[PROTO_SET_AA] = "set_aa",
	[PROTO_SET_STROKE] = "set_stroke",
	[PROTO_SET_FILL_RULE] = "set_fill_rule",
	[PROTO_SET_CLIP] = "set_clip",
	[PROTO_CLEAR] = "clear",
	[PROTO_LINE] = "line",
	[PROTO_POLYLINE] = "polyline",
	[PROTO_POLYGON] = "polygon",
	[PROTO_RECT] = "rect",
	[PROTO_SET_LAYER] = "set_layer",
	[PROTO_PRESENT] = "present",
	[PROTO_SYNC] = "sync",
	[PROTO_SNAPSHOT] = "snapshot",
	[PROTO_SEGMENTS] = "segments",
	[PROTO_POLYGONS] = "polygons",
	[PROTO_MESH] = "mesh",
	[PROTO_SET_DEPTH] = "set_depth",
	[PROTO_CLEAR_DEPTH] = "clear_depth",
	[PROTO_FREE_BUFFERS] = "free_buffers",
	[PROTO_SET_FILL_METHOD] = "set_fill_method",
	[PROTO_TESSELLATE] = "tessellate",
	[PROTO_TEXTURE] = "texture",
	[PROTO_TEXTURE_DATA] = "texture_data",
	[PROTO_TEXTURE_MEMFD] = "texture_memfd",
	[PROTO_TEXTURE_DAMAGE] = "texture_damage",
	[PROTO_FREE_TEXTURE] = "free_texture",
	[PROTO_SET_TEXTURE] = "set_texture",
	[PROTO_IMAGE] = "image",
	[PROTO_SET_BLEND] = "set_blend",
	[PROTO_SET_STENCIL] = "set_stencil",
	[PROTO_CLEAR_STENCIL] = "clear_stencil",
	[PROTO_SET_MASK] = "set_mask",
	[PROTO_CLEAR_MASK] = "clear_mask",
	[PROTO_SET_COLOR_WRITE] = "set_color_write",
	[PROTO_ACCUM] = "accum",
	[PROTO_MOTION] = "motion",
	[PROTO_FLOOD] = "flood",
	[PROTO_STATS] = "stats",
	[PROTO_SUBSCRIBE] = "subscribe",
	[PROTO_BLANK] = "blank",
	[PROTO_SET_BRIGHTNESS] = "set_brightness",
	[PROTO_FONT_OPEN] = "font_open",
	[PROTO_FONT_MEMFD] = "font_memfd",
	[PROTO_FONT_CLOSE] = "font_close",
	[PROTO_TEXT] = "text",
	[PROTO_TEXT_MEASURE] = "text_measure",
	[PROTO_SERVER_INFO] = "server_info",
};

static const char *const event_names[PROTO_EVENT_END - PROTO_WELCOME] = {
	[PROTO_WELCOME - PROTO_WELCOME] = "welcome",
	[PROTO_ERROR - PROTO_WELCOME] = "error",
	[PROTO_PRESENTED - PROTO_WELCOME] = "presented",
	[PROTO_SYNC_DONE - PROTO_WELCOME] = "sync_done",
	[PROTO_SNAPSHOT_DATA - PROTO_WELCOME] = "snapshot_data",
	[PROTO_TRIANGLES - PROTO_WELCOME] = "triangles",
	[PROTO_STATS_DATA - PROTO_WELCOME] = "stats_data",
	[PROTO_INPUT - PROTO_WELCOME] = "input",
	[PROTO_POWER - PROTO_WELCOME] = "power",
	[PROTO_TEXT_EXTENTS - PROTO_WELCOME] = "text_extents",
	[PROTO_SERVER_INFO_DATA - PROTO_WELCOME] = "server_info_data",
};

const char *proto_opcode_name(uint16_t opcode)
{
	if (opcode >= PROTO_HELLO && opcode < PROTO_REQUEST_END)
		return request_names[opcode];
	if (opcode >= PROTO_WELCOME && opcode < PROTO_EVENT_END)
		return event_names[opcode - PROTO_WELCOME];
	return "unknown";
}

static const char *const error_names[PROTO_ERR_COUNT] = {
	[PROTO_ERR_NONE] = "none",
	[PROTO_ERR_BAD_OPCODE] = "bad opcode",
	[PROTO_ERR_BAD_SIZE] = "bad size",
	[PROTO_ERR_BAD_VALUE] = "bad value",
	[PROTO_ERR_LIMIT] = "over a limit",
	[PROTO_ERR_VERSION] = "unsupported version",
	[PROTO_ERR_STATE] = "not allowed now",
	[PROTO_ERR_NO_MEMORY] = "out of memory",
};

const char *proto_error_name(uint32_t code)
{
	return code < PROTO_ERR_COUNT ? error_names[code] : "unknown";
}

static const char *const format_names[PROTO_FORMAT_END] = {
	[PROTO_FORMAT_XRGB8888] = "xrgb8888", [PROTO_FORMAT_ARGB8888] = "argb8888",
	[PROTO_FORMAT_RGB565] = "rgb565",     [PROTO_FORMAT_RGB888] = "rgb888",
	[PROTO_FORMAT_XBGR8888] = "xbgr8888", [PROTO_FORMAT_BGR565] = "bgr565",
};

const char *proto_format_name(uint32_t format)
{
	return format && format < PROTO_FORMAT_END ? format_names[format] : "unknown";
}

uint32_t proto_format_parse(const char *name)
{
	for (uint32_t f = 1; f < PROTO_FORMAT_END; f++) {
		if (strcmp(name, format_names[f]) == 0)
			return f;
	}
	return 0;
}

unsigned proto_format_bpp(uint32_t format)
{
	switch (format) {
	case PROTO_FORMAT_XRGB8888:
	case PROTO_FORMAT_ARGB8888:
	case PROTO_FORMAT_XBGR8888:
		return 4;
	case PROTO_FORMAT_RGB888:
		return 3;
	case PROTO_FORMAT_RGB565:
	case PROTO_FORMAT_BGR565:
		return 2;
	default:
		return 0;
	}
}

unsigned proto_texel_bpp(uint32_t format)
{
	switch (format) {
	case PROTO_TEXEL_ARGB8888:
	case PROTO_TEXEL_ARGB8888_PREMUL:
		return 4;
	case PROTO_TEXEL_RGB565:
		return 2;
	case PROTO_TEXEL_A8:
		return 1;
	default:
		return 0;
	}
}

/*
 * Four points at a time as eight lanes (x, y, x, y, ...) of GCC's generic
 * vectors, which every target compiles, then the lanes folded (see
 * proto_points16_box for counts not a multiple of four). Lane minima and
 * maxima are SSE2's pminsw and pmaxsw where there is SSE2: one step of the
 * loop's dependency chain in place of a compare, a mask and a merge (a
 * batch of 1000 int16 segments boxed three times was 15 % of the daemon's
 * time on x11perf's seg10, perf).
 */
typedef int16_t lanes16 __attribute__((vector_size(16)));

#ifdef __SSE2__
static lanes16 lanes_min(lanes16 a, lanes16 b)
{
	return (lanes16)_mm_min_epi16((__m128i)a, (__m128i)b);
}

static lanes16 lanes_max(lanes16 a, lanes16 b)
{
	return (lanes16)_mm_max_epi16((__m128i)a, (__m128i)b);
}
/* a with lanes 0 and 1 the least (min) or the greatest x and y of the four points in its lanes. */
static lanes16 lanes_fold(lanes16 a, bool min)
{
	__m128i v = (__m128i)a;

	for (int i = 0; i < 2; i++) {
		__m128i w = i ? _mm_shuffle_epi32(v, _MM_SHUFFLE(2, 3, 0, 1))
			      : _mm_shuffle_epi32(v, _MM_SHUFFLE(1, 0, 3, 2));

		v = min ? _mm_min_epi16(v, w) : _mm_max_epi16(v, w);
	}
	return (lanes16)v;
}
/* Points q[0], q[n / 2], q[n - 1], q[n - 1] in the lanes, 1 <= n <= 3. */
static lanes16 lanes_few(const struct proto_point16 *q, size_t n)
{
	int32_t a, b, c;

	memcpy(&a, q, sizeof(a));
	memcpy(&b, q + n / 2, sizeof(b));
	memcpy(&c, q + n - 1, sizeof(c));
	return (lanes16)_mm_set_epi32(c, c, b, a);
}

/* box from the folded lanes: lanes 0 and 1 of lo, then of hi, widened. */
static void lanes_box(lanes16 lo, lanes16 hi, int32_t box[4])
{
	__m128i v = _mm_unpacklo_epi32((__m128i)lo, (__m128i)hi);

	_mm_storeu_si128((__m128i *)box, _mm_srai_epi32(_mm_unpacklo_epi16(v, v), 16));
}
#else
static lanes16 lanes_fold(lanes16 a, bool min)
{
	for (int k = 2; k < 8; k += 2) {
		a[0] = min ? (a[k] < a[0] ? a[k] : a[0]) : (a[k] > a[0] ? a[k] : a[0]);
		a[1] = min ? (a[k + 1] < a[1] ? a[k + 1] : a[1]) : (a[k + 1] > a[1] ? a[k + 1] : a[1]);
	}
	return a;
}

static lanes16 lanes_min(lanes16 a, lanes16 b)
{
	lanes16 below = a < b;

	return (a & below) | (b & ~below);
}

static lanes16 lanes_max(lanes16 a, lanes16 b)
{
	lanes16 above = a > b;

	return (a & above) | (b & ~above);
}
static lanes16 lanes_few(const struct proto_point16 *q, size_t n)
{
	struct proto_point16 few[4] = {q[0], q[n / 2], q[n - 1], q[n - 1]};
	lanes16 v;

	memcpy(&v, few, sizeof(v));
	return v;
}

static void lanes_box(lanes16 lo, lanes16 hi, int32_t box[4])
{
	box[0] = lo[0];
	box[1] = lo[1];
	box[2] = hi[0];
	box[3] = hi[1];
}
#endif

void proto_points16_box(const struct proto_point16 *q, size_t n, int32_t box[4])
{
	lanes16 v, lo, hi;
	size_t i = 4;

	if (!n) {
		box[0] = box[1] = INT32_MAX;
		box[2] = box[3] = INT32_MIN;
		return;
	}
	/*
	 * No point one at a time: fewer than four fill the lanes with copies
	 * of themselves, and the last four of more are taken again (a point
	 * boxed twice changes nothing), so that a triangle is one step.
	 */
	if (n < 4)
		v = lanes_few(q, n);
	else
		memcpy(&v, q, sizeof(v));
	lo = hi = v;
	for (; i + 4 <= n; i += 4) {
		memcpy(&v, q + i, sizeof(v));
		lo = lanes_min(v, lo);
		hi = lanes_max(v, hi);
	}
	if (n > 4 && i < n) {
		memcpy(&v, q + n - 4, sizeof(v));
		lo = lanes_min(v, lo);
		hi = lanes_max(v, hi);
	}
	lanes_box(lanes_fold(lo, true), lanes_fold(hi, false), box);
}

/* The sums of proto_segments16_extent of segments from, from + 1 .. n - 1, one at a time. */
static void segment_sums(const struct proto_point16 *q, size_t from, size_t n,
			 struct proto_segments16_extent *e)
{
	for (size_t i = from; i < n; i++) {
		int32_t dx = q[2 * i + 1].x - q[2 * i].x, dy = q[2 * i + 1].y - q[2 * i].y;

		dx = dx < 0 ? -dx : dx;
		dy = dy < 0 ? -dy : dy;
		e->spans += (int64_t)dx * dy;
		e->sides += dx + dy;
		e->dx += dx;
		e->level += dy == 0 ? dx : 0;
	}
}

#ifdef __SSE2__
/* The sum of the four 32-bit lanes of v, each taken unsigned. */
static int64_t lanes32_sum(__m128i v)
{
	uint32_t l[4];

	memcpy(l, &v, sizeof(v));
	return (int64_t)l[0] + l[1] + l[2] + l[3];
}

/*
 * The box and the sums of segments 0 .. 4 k - 1 in one pass, four at a
 * time: each end's |dx|, |dy| as max - min in 16-bit lanes (the max and
 * the min grow the box too), then pairs of them multiplied and added
 * (pmaddwd) to 2 |dx| |dy|, widened into 64-bit sums, and to |dx| + |dy|,
 * |dx| and a level segment's |dx| (its |dy| lane's zero mask moved onto
 * its |dx| lane) in 32-bit sums, at most 2^16 a step, moved into e every
 * 2^13 steps. The sums are exact when every |dx| and |dy| is below 2^15
 * (2 |dx| |dy| < 2^31); the caller tells by the box. k >= 1.
 */
static void lane_extent(const struct proto_point16 *q, size_t k, struct proto_segments16_extent *e)
{
	const __m128i ones = _mm_set1_epi16(1), zero = _mm_setzero_si128();
	const __m128i xs = _mm_set1_epi32(1); /* 1 in each |dx| lane, 0 in each |dy| lane */
	__m128i lo = _mm_set1_epi16(INT16_MAX), hi = _mm_set1_epi16(INT16_MIN), sp = zero;

	for (size_t i = 0; i < k;) {
		__m128i sd = zero, sx = zero, lv = zero;

		for (size_t end = k - i < 8192 ? k : i + 8192; i < end; i++) {
			__m128i v[2], d[2];

			memcpy(v, q + 8 * i, sizeof(v));
			for (int j = 0; j < 2; j++) {
				__m128i w = _mm_shuffle_epi32(v[j], _MM_SHUFFLE(2, 3, 0, 1));
				__m128i big = _mm_max_epi16(v[j], w);
				__m128i small = _mm_min_epi16(v[j], w);

				hi = _mm_max_epi16(hi, big);
				lo = _mm_min_epi16(lo, small);
				d[j] = _mm_shuffle_epi32(_mm_sub_epi16(big, small),
							 _MM_SHUFFLE(2, 0, 2, 0));
			}
			/* |dx| |dy| of four segments, and each pair swapped */
			__m128i a = _mm_unpacklo_epi64(d[0], d[1]);
			__m128i b = _mm_shufflehi_epi16(_mm_shufflelo_epi16(a, 0xb1), 0xb1);
			__m128i two_spans = _mm_madd_epi16(a, b);
			__m128i flat = _mm_srli_epi32(_mm_cmpeq_epi16(a, zero), 16); /* dy 0 */
			__m128i level = _mm_and_si128(a, flat);

			sp = _mm_add_epi64(sp, _mm_add_epi64(_mm_unpacklo_epi32(two_spans, zero),
							     _mm_unpackhi_epi32(two_spans, zero)));
			sd = _mm_add_epi32(sd, _mm_madd_epi16(a, ones));
			sx = _mm_add_epi32(sx, _mm_madd_epi16(a, xs));
			lv = _mm_add_epi32(lv, _mm_madd_epi16(level, ones));
		}
		e->sides += lanes32_sum(sd);
		e->dx += lanes32_sum(sx);
		e->level += lanes32_sum(lv);
	}

	int64_t l[2];

	memcpy(l, &sp, sizeof(sp));
	e->spans += (l[0] + l[1]) / 2;
	lanes_box(lanes_fold((lanes16)lo, true), lanes_fold((lanes16)hi, false), e->box);
}

void proto_segments16_extent(const struct proto_point16 *q, size_t n,
			     struct proto_segments16_extent *e)
{
	size_t lanes = n / 4 * 4;
	int32_t tail[4];

	*e = (struct proto_segments16_extent){{INT32_MAX, INT32_MAX, INT32_MIN, INT32_MIN}, 0, 0,
					      0, 0};
	if (lanes)
		lane_extent(q, n / 4, e);
	proto_points16_box(q + 2 * lanes, 2 * (n - lanes), tail);
	e->box[0] = tail[0] < e->box[0] ? tail[0] : e->box[0];
	e->box[1] = tail[1] < e->box[1] ? tail[1] : e->box[1];
	e->box[2] = tail[2] > e->box[2] ? tail[2] : e->box[2];
	e->box[3] = tail[3] > e->box[3] ? tail[3] : e->box[3];
	/* every |dx|, |dy| below 2^15 when the box's sides are, else the sums one at a time */
	if (lanes && ((int64_t)e->box[2] - e->box[0] >= 32768 ||
		      (int64_t)e->box[3] - e->box[1] >= 32768)) {
		e->spans = e->sides = e->dx = e->level = 0;
		lanes = 0;
	}
	segment_sums(q, lanes, n, e);
}
#else
void proto_segments16_extent(const struct proto_point16 *q, size_t n,
			     struct proto_segments16_extent *e)
{
	proto_points16_box(q, 2 * n, e->box);
	e->spans = e->sides = e->dx = e->level = 0;
	segment_sums(q, 0, n, e);
}
#endif
