/* SPDX-License-Identifier: MIT */
/*
 * The texture requests: TEXTURE and TEXTURE_DATA (inline textures),
 * TEXTURE_MEMFD (with the descriptor that came with it) and
 * TEXTURE_DAMAGE, FREE_TEXTURE. They draw nothing; what proto checked
 * (ids, sizes, formats, rectangles within 16384) is not checked again,
 * what depends on the client's textures and memory is.
 */
#include <errno.h>
#include <stdio.h>
#include <unistd.h>

#include "band.h"
#include "request.h"
#include "textures.h"

/* A refusal naming the texture: "opcode: texture N ...". */
static void refuse_id(struct client *c, uint16_t opcode, uint32_t code, uint32_t id,
		      const char *what)
{
	char text[64];

	snprintf(text, sizeof(text), "texture %u %s", id, what);
	request_refuse(c, opcode, code, text);
}

/* The texture a request names, or NULL (answered). */
static struct texture *named(struct client *c, uint16_t opcode, uint32_t id)
{
	struct texture *t = textures_find(&c->textures, id);

	if (!t)
		refuse_id(c, opcode, PROTO_ERR_STATE, id, "does not exist");
	return t;
}

/*
 * Whether a texture of bytes may take id's place: within the count of
 * textures and the memory limit (what it replaces is freed). Answered when not.
 */
static bool room_for(struct client *c, uint16_t opcode, uint32_t id, uint64_t bytes)
{
	const struct texture *old = textures_find(&c->textures, id);
	uint64_t used = session_memory(c) - (old ? texture_bytes(old) : 0);

	if (!old && c->textures.count >= TEXTURE_MAX) {
		request_refuse(c, opcode, PROTO_ERR_LIMIT, "too many textures (1024 a client)");
		return false;
	}
	if (used + bytes > CONN_MAX_MEMORY) {
		request_refuse(c, opcode, PROTO_ERR_LIMIT,
			       "texture over the per-client memory limit");
		return false;
	}
	return true;
}

/* Into the table, or destroyed (answered): false then. */
static bool put(struct client *c, uint16_t opcode, struct texture *t)
{
	if (textures_put(&c->textures, t) < 0) {
		texture_destroy(t);
		request_refuse(c, opcode, PROTO_ERR_NO_MEMORY, "no memory for the texture");
		return false;
	}
	return true;
}

/* t has texels to read: the client's later requests wait for them (session.c). */
static void read_later(struct client *c, struct texture *t)
{
	if (texture_busy(t, false)) {
		c->busy = t;
		c->busy_levels = false;
	}
}

static void do_texture(struct client *c, const struct proto_texture *m)
{
	struct texture *t;

	if (!room_for(c, PROTO_TEXTURE, m->id, texture_texel_bytes(m->width, m->height)))
		return;
	t = texture_create(m->id, m->width, m->height, m->format);
	if (!t) {
		request_refuse(c, PROTO_TEXTURE, PROTO_ERR_NO_MEMORY, "no memory for the texture");
		return;
	}
	put(c, PROTO_TEXTURE, t);
}

/* Whether r lies inside t (proto bounds each side by 16384, so nothing overflows). */
static bool inside(const struct texture *t, const struct proto_texture_rect *r)
{
	return r->x + r->w <= (uint32_t)t->tex.width && r->y + r->h <= (uint32_t)t->tex.height;
}

static void do_texture_data(struct client *c, const struct proto_request *req)
{
	const struct proto_texture_rect *r = &req->u.texture_data.r;
	struct texture *t = named(c, PROTO_TEXTURE_DATA, r->id);

	if (!t)
		return;
	if (t->memfd)
		refuse_id(c, PROTO_TEXTURE_DATA, PROTO_ERR_STATE, r->id,
			  "is a memfd's: write the memfd and send TEXTURE_DAMAGE");
	else if (r->format != t->format)
		request_refuse(c, PROTO_TEXTURE_DATA, PROTO_ERR_BAD_VALUE,
			       "texel format is not the texture's");
	else if (!inside(t, r))
		request_refuse(c, PROTO_TEXTURE_DATA, PROTO_ERR_BAD_VALUE,
			       "rectangle outside the texture");
	else {
		texture_write(t, r, req->u.texture_data.texels);
		c->turn_work += texture_convert_cost(t->format, (uint64_t)r->w * r->h);
	}
}

/* TEXTURE_MEMFD with fd, checked, mapped and put in the table (or answered). */
static void memfd_texture(struct client *c, const struct proto_texture_memfd *m, int fd)
{
	const char *why = "";
	struct texture *t;
	bool sealed;

	if (!room_for(c, PROTO_TEXTURE_MEMFD, m->id, 0))
		return;
	if (texture_memfd_check(fd, m, &sealed, &why) < 0) {
		request_refuse(c, PROTO_TEXTURE_MEMFD, PROTO_ERR_BAD_VALUE, why);
		return;
	}
	if (!room_for(c, PROTO_TEXTURE_MEMFD, m->id, texture_memfd_bytes(m)))
		return;
	t = texture_create_memfd(fd, m, sealed);
	if (!t && errno == ENOMEM)
		request_refuse(c, PROTO_TEXTURE_MEMFD, PROTO_ERR_NO_MEMORY,
			       "no memory for the texture");
	else if (!t)
		request_refuse(c, PROTO_TEXTURE_MEMFD, PROTO_ERR_BAD_VALUE,
			       "the memfd cannot be mapped for reading");
	else if (put(c, PROTO_TEXTURE_MEMFD, t))
		read_later(c, t);
}

static void do_texture_memfd(struct client *c, const struct proto_texture_memfd *m)
{
	int fd = conn_take_fd(c->conn, sizeof(struct proto_header) + sizeof(*m));

	if (fd < 0) {
		request_refuse(c, PROTO_TEXTURE_MEMFD, PROTO_ERR_BAD_VALUE,
			       "no descriptor came with it");
		return;
	}
	memfd_texture(c, m, fd);
	close(fd);
}

static void do_texture_damage(struct client *c, const struct proto_texture_rect *r)
{
	struct texture *t = named(c, PROTO_TEXTURE_DAMAGE, r->id);

	if (!t)
		return;
	if (!t->memfd)
		refuse_id(c, PROTO_TEXTURE_DAMAGE, PROTO_ERR_STATE, r->id,
			  "is not a memfd's: TEXTURE_DATA writes it");
	else if (!inside(t, r))
		request_refuse(c, PROTO_TEXTURE_DAMAGE, PROTO_ERR_BAD_VALUE,
			       "rectangle outside the texture");
	else {
		texture_damage(t, r);
		read_later(c, t);
	}
}

bool request_texture(struct client *c, const struct proto_request *req)
{
	switch (req->opcode) {
	case PROTO_TEXTURE:
		do_texture(c, &req->u.texture);
		return true;
	case PROTO_TEXTURE_DATA:
		do_texture_data(c, req);
		return true;
	case PROTO_TEXTURE_MEMFD:
		do_texture_memfd(c, &req->u.texture_memfd);
		return true;
	case PROTO_TEXTURE_DAMAGE:
		do_texture_damage(c, &req->u.texture_data.r);
		return true;
	case PROTO_FREE_TEXTURE:
		if (!textures_free(&c->textures, req->u.free_texture.id))
			refuse_id(c, PROTO_FREE_TEXTURE, PROTO_ERR_STATE,
				  req->u.free_texture.id, "does not exist");
		return true;
	default:
		return false;
	}
}
