// SPDX-License-Identifier: MIT
/*
 * Fuzz target: the protocol decoder. The input is a byte stream framed as
 * the daemon frames it; every whole message is decoded both as a request
 * and as an event, and what a successful decode hands out is checked to
 * lie inside the message and within the protocol's limits (textures'
 * sides, rectangles and rows, image corners finite, enums in range).
 */
#include <math.h>
#include <string.h>

#include "fuzz.h"
#include "proto.h"

static bool inside(const void *p, size_t n, const uint8_t *msg, size_t len)
{
	const uint8_t *b = p;

	return b >= msg && n <= len && b - msg <= (ptrdiff_t)(len - n);
}

static bool finite_point(struct proto_point64 p)
{
	return isfinite(p.x) && isfinite(p.y);
}

/*
 * n points of r, in its encoding, inside the message and finite; int16
 * ones only on the requests that take them, within int16's range.
 */
static void check_points(const struct proto_request *r, const struct proto_points *p, uint32_t n,
			 const uint8_t *msg, size_t len)
{
	enum proto_coords enc = proto_request_coords(r);
	size_t size = enc == PROTO_COORDS_F64	? sizeof(struct proto_point64)
		      : enc == PROTO_COORDS_I16 ? sizeof(struct proto_point16)
						: sizeof(struct proto_point);

	FUZZ_ASSERT(n <= PROTO_MAX_POINTS);
	FUZZ_ASSERT(inside(p, (size_t)n * size, msg, len));
	FUZZ_ASSERT(enc != PROTO_COORDS_I16 ||
		    (r->opcode != PROTO_TESSELLATE && !(r->flags & PROTO_F64)));
	for (uint32_t i = 0; i < n; i++) {
		struct proto_point64 q = proto_points_get(p, enc, i);

		FUZZ_ASSERT(finite_point(q));
		FUZZ_ASSERT(enc != PROTO_COORDS_I16 ||
			    (fabs(q.x) <= 32768 && fabs(q.y) <= 32768 && q.x == (int16_t)q.x));
	}
}

static void check_polygon(const struct proto_request *r, const uint8_t *msg, size_t len)
{
	uint64_t sum = 0;

	FUZZ_ASSERT(r->u.polygon.ncontours <= PROTO_MAX_CONTOURS);
	FUZZ_ASSERT(inside(r->u.polygon.counts, (size_t)r->u.polygon.ncontours * 4, msg, len));
	for (uint32_t i = 0; i < r->u.polygon.ncontours; i++)
		sum += r->u.polygon.counts[i];
	FUZZ_ASSERT(sum == r->u.polygon.npoints);
	check_points(r, r->u.polygon.pts, r->u.polygon.npoints, msg, len);
}

/* A decoded mesh: its arrays inside the message, every index in range, every vertex sane. */
static void check_mesh(const struct proto_request *r, const uint8_t *msg, size_t len)
{
	const struct proto_mesh *m = &r->u.mesh.m;

	FUZZ_ASSERT(inside(r->u.mesh.vertices, (size_t)m->nvertices * r->u.mesh.vertex_size, msg,
			   len));
	FUZZ_ASSERT(!m->nindices ||
		    inside(r->u.mesh.indices, (size_t)m->nindices * m->index_size, msg, len));
	for (uint32_t i = 0; i < m->nindices; i++)
		FUZZ_ASSERT(proto_index_get(r, i) < m->nvertices);
	for (uint32_t i = 0; i < m->nvertices; i++) {
		struct proto_vertex64 v = proto_vertex_get(r, i);

		FUZZ_ASSERT(finite_point((struct proto_point64){v.x, v.y}) && isfinite(v.z) &&
			    isfinite(v.u) && isfinite(v.v) && isfinite(v.w) && v.w > 0);
	}
}

/* A decoded texture rectangle: id set, not empty, within 16384; TEXTURE_DATA's rows inside. */
static void check_texture_rect(const struct proto_request *r, const uint8_t *msg, size_t len)
{
	const struct proto_texture_rect *t = &r->u.texture_data.r;

	FUZZ_ASSERT(t->id && t->w && t->h && t->x + (uint64_t)t->w <= PROTO_MAX_TEXTURE_DIM &&
		    t->y + (uint64_t)t->h <= PROTO_MAX_TEXTURE_DIM);
	if (r->opcode == PROTO_TEXTURE_DAMAGE) {
		FUZZ_ASSERT(!t->format && !r->u.texture_data.texels);
		return;
	}
	FUZZ_ASSERT(proto_texel_bpp(t->format) &&
		    inside(r->u.texture_data.texels,
			   (size_t)t->w * t->h * proto_texel_bpp(t->format), msg, len));
}

/* A decoded TEXTURE or TEXTURE_MEMFD: id, sides and format in range; a memfd's rows sane. */
static void check_texture(const struct proto_request *r)
{
	const struct proto_texture_memfd *m = &r->u.texture_memfd;
	uint32_t id = r->opcode == PROTO_TEXTURE ? r->u.texture.id : m->id;
	uint32_t w = r->opcode == PROTO_TEXTURE ? r->u.texture.width : m->width;
	uint32_t h = r->opcode == PROTO_TEXTURE ? r->u.texture.height : m->height;
	uint32_t f = r->opcode == PROTO_TEXTURE ? r->u.texture.format : m->format;

	FUZZ_ASSERT(id && w && h && w <= PROTO_MAX_TEXTURE_DIM && h <= PROTO_MAX_TEXTURE_DIM &&
		    proto_texel_bpp(f));
	if (r->opcode == PROTO_TEXTURE_MEMFD)
		FUZZ_ASSERT(m->stride >= (uint64_t)w * proto_texel_bpp(f) && !m->reserved &&
			    !(m->offset >> 62));
}

static void check_request(const uint8_t *msg, size_t len)
{
	struct proto_request r;
	const char *why = NULL;
	enum proto_error err = proto_decode_request(msg, len, &r, &why);

	if (err != PROTO_ERR_NONE) {
		FUZZ_ASSERT(err < PROTO_ERR_COUNT);
		FUZZ_ASSERT(why && *why && strlen(why) <= PROTO_MAX_ERROR_TEXT);
		return;
	}
	FUZZ_ASSERT(r.opcode >= PROTO_HELLO && r.opcode < PROTO_REQUEST_END);
	if (r.opcode == PROTO_POLYLINE)
		check_points(&r, r.u.polyline.pts, r.u.polyline.count, msg, len);
	else if (r.opcode == PROTO_POLYGON || r.opcode == PROTO_POLYGONS ||
		 r.opcode == PROTO_TESSELLATE)
		check_polygon(&r, msg, len);
	else if (r.opcode == PROTO_MESH)
		check_mesh(&r, msg, len);
	else if (r.opcode == PROTO_SEGMENTS)
		check_points(&r, r.u.segments.pts, 2 * r.u.segments.count, msg, len);
	else if (r.opcode == PROTO_RECT)
		FUZZ_ASSERT(isfinite(r.u.rect.x) && isfinite(r.u.rect.y) && r.u.rect.w >= 0 &&
			    r.u.rect.h >= 0);
	else if (r.opcode == PROTO_LINE)
		FUZZ_ASSERT(finite_point(r.u.line.a) && finite_point(r.u.line.b));
	else if (r.opcode == PROTO_TEXTURE_DATA || r.opcode == PROTO_TEXTURE_DAMAGE)
		check_texture_rect(&r, msg, len);
	else if (r.opcode == PROTO_TEXTURE || r.opcode == PROTO_TEXTURE_MEMFD)
		check_texture(&r);
	else if (r.opcode == PROTO_IMAGE)
		FUZZ_ASSERT(r.u.image.i.id && r.u.image.i.filter < PROTO_FILTER_COUNT &&
			    finite_point(r.u.image.q[0]) && finite_point(r.u.image.q[1]) &&
			    finite_point(r.u.image.q[2]) && finite_point(r.u.image.q[3]));
	else if (r.opcode == PROTO_SET_TEXTURE)
		FUZZ_ASSERT(r.u.set_texture.filter < PROTO_FILTER_COUNT &&
			    r.u.set_texture.wrap_u < PROTO_WRAP_COUNT &&
			    r.u.set_texture.wrap_v < PROTO_WRAP_COUNT);
	else if (r.opcode == PROTO_SET_BLEND)
		FUZZ_ASSERT(r.u.set_blend.op < PROTO_BLEND_COUNT);
}

static void check_event(const uint8_t *msg, size_t len)
{
	struct proto_event ev;

	if (proto_decode_event(msg, len, &ev) < 0)
		return;
	FUZZ_ASSERT(ev.opcode >= PROTO_WELCOME && ev.opcode < PROTO_EVENT_END);
	if (ev.opcode == PROTO_ERROR)
		FUZZ_ASSERT(inside(ev.u.error.text, ev.u.error.e.len, msg, len));
	if (ev.opcode == PROTO_SNAPSHOT_DATA)
		FUZZ_ASSERT(inside(ev.u.snapshot.pixels,
				   (size_t)ev.u.snapshot.d.w * ev.u.snapshot.d.h * 4, msg, len));
	if (ev.opcode == PROTO_TRIANGLES)
		FUZZ_ASSERT(inside(ev.u.triangles.coords, (size_t)ev.u.triangles.t.count * 48, msg,
				   len));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	size_t pos = 0;
	struct proto_header h;

	while (size - pos >= sizeof(h)) {
		memcpy(&h, data + pos, sizeof(h));
		if (proto_check_header(&h) < 0 || h.size > size - pos)
			break;
		/* A buffer of exactly the message, so ASan sees any read past it. */
		uint8_t *msg = malloc(h.size);

		if (!msg)
			break;
		memcpy(msg, data + pos, h.size);
		check_request(msg, h.size);
		check_event(msg, h.size);
		free(msg);
		pos += h.size;
	}
	return 0;
}
