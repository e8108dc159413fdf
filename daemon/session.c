/* SPDX-License-Identifier: MIT */
/* A client's batches: taking its messages in turn, holding, dispatch, snapshot bands. */
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>

#include "clock.h"
#include "request.h"
#include "session.h"

struct client *session_create(int fd)
{
	struct conn *conn = conn_create(fd);
	struct client *c;

	if (!conn)
		return NULL;
	c = calloc(1, sizeof(*c));
	if (!c) {
		conn_destroy(conn);
		return NULL;
	}
	c->conn = conn;
	c->style = raster_style_default();
	c->depth = (struct depth_state){false, {RASTER_DEPTH_LESS, true}};
	c->target.test = (struct raster_stencil_test){RASTER_STENCIL_ALWAYS, 0, 0xff,
						      RASTER_STENCIL_KEEP, RASTER_STENCIL_KEEP, 0xff};
	c->busy_slow = 1;
	c->binding.sampler = (struct raster_sampler){NULL, RASTER_FILTER_NEAREST, RASTER_WRAP_CLAMP,
						     RASTER_WRAP_CLAMP};
	return c;
}

void session_destroy(struct client *c)
{
	if (!c)
		return;
	if (c->hello_done)
		layer_finish(&c->layer);
	snapshot_finish(&c->snapshot);
	request_text_finish(c);
	textures_finish(&c->textures);
	conn_destroy(c->conn);
	free(c);
}

/*
 * What stops this client from carrying out its next request now: a
 * snapshot still being sent, or a frame of its own still waiting to be
 * composed (the next PRESENT waits for it; so does a SNAPSHOT, which then
 * shows that frame).
 */
static bool held(const struct client *c, const struct proto_header *h)
{
	if (snapshot_active(&c->snapshot))
		return true;
	return (h->opcode == PROTO_PRESENT || h->opcode == PROTO_SNAPSHOT) &&
	       frame_is_queued(&c->frames);
}

/* Carry out the request at the head of the input; false when none could be. */
static bool process_one(struct client *c, const struct request_env *env)
{
	struct conn *conn = c->conn;
	struct proto_header h;
	struct proto_request req;
	const char *why = "";
	enum proto_error err;

	if (!conn_next(conn, &h) || held(c, &h))
		return false;
	if ((band_active(&c->band) || c->text.layout) && !band_turn(&c->band))
		return false;
	if (!c->again)
		c->requests++;
	err = proto_decode_request(conn->in + conn->in_pos, h.size, &req, &why);
	c->again = false;
	if (err != PROTO_ERR_NONE)
		request_refuse(c, h.opcode, err, why);
	else if (!request_dispatch(env, c, &req))
		c->again = true;
	if (c->again)
		return c->busy != NULL; /* its texture's work goes on now, a band the next turn */
	conn_consume(conn, h.size);
	return true;
}

/*
 * Some of the texture work in progress, within what the turn has left:
 * false when it is done. Where a part took longer than the model said
 * (page faults the machine makes dearer, a loaded machine), the later
 * parts of the work are made smaller by as much, up to BUSY_SLOW_MAX.
 */
#define BUSY_SLOW_MAX 16.0

static bool texture_step(struct client *c)
{
	uint64_t left = c->turn_work < BAND_BUDGET ? BAND_BUDGET - c->turn_work : 0;
	uint64_t t0 = clock_now_ns(), cost, took;

	cost = texture_work(c->busy, c->busy_levels, (uint64_t)((double)left / c->busy_slow));
	took = clock_now_ns() - t0;
	c->turn_work += took > cost ? took : cost;
	if (cost && took > cost * c->busy_slow)
		c->busy_slow = took < cost * BUSY_SLOW_MAX ? (double)took / cost : BUSY_SLOW_MAX;
	if (texture_busy(c->busy, c->busy_levels))
		return true;
	c->busy = NULL;
	c->busy_slow = 1;
	return false;
}

/*
 * Whether the next request is a TEXTURE_DAMAGE of the texture whose
 * texels are being read: it only widens what is left to read, so it is
 * taken at once rather than after the reading (a run of damages then
 * costs one reading of their union, not one each).
 */
static bool damages_busy(const struct client *c)
{
	struct proto_header h;
	uint32_t id;

	if (!c->busy || c->busy_levels || c->again || !conn_next(c->conn, &h) ||
	    h.opcode != PROTO_TEXTURE_DAMAGE || held(c, &h) ||
	    h.size != sizeof(h) + sizeof(struct proto_texture_rect))
		return false;
	memcpy(&id, c->conn->in + c->conn->in_pos + sizeof(h), sizeof(id));
	return id == c->busy->id;
}

bool session_process(struct client *c, const struct request_env *env)
{
	bool more = true;

	c->turn_work = 0;
	c->turn_start = 0;
	for (int i = 0; i < SESSION_BATCH && more && !c->conn->dead && c->turn_work < BAND_BUDGET;
	     i++) {
		if (snapshot_active(&c->snapshot)) /* a call a request saved while none is sent */
			snapshot_send(&c->snapshot, c->conn);
		if (damages_busy(c) || !c->busy || !texture_step(c))
			more = process_one(c, env);
	}
	snapshot_send(&c->snapshot, c->conn);
	conn_compact(c->conn);
	return (more || band_active(&c->band) || c->text.layout || c->busy) && !c->conn->dead;
}

bool session_done(const struct client *c)
{
	/* A band in progress keeps its request at the input's head. */
	return c->conn->eof && !conn_has_message(c->conn) && !frame_is_owed(&c->frames) &&
	       !snapshot_active(&c->snapshot) && c->conn->out_len == 0;
}

uint64_t session_memory(const struct client *c)
{
	uint64_t held = 0;

	/* asked before every draw: a client without textures, fonts or a text asks neither */
	if (c->textures.count)
		held += textures_bytes(&c->textures);
	if (c->fonts.count || c->text.bytes)
		held += request_text_bytes(c);
	if (c->hello_done)
		held += layer_memory(&c->layer, (uint32_t)c->layer.draw.width,
				     (uint32_t)c->layer.draw.height);
	if (snapshot_active(&c->snapshot))
		held += snapshot_bytes(c->snapshot.rect);
	return conn_memory(held);
}

uint32_t session_wanted_events(const struct client *c)
{
	uint32_t ev = conn_wanted_events(c->conn);

	/* A snapshot in progress goes on as soon as the socket takes more. */
	if (snapshot_active(&c->snapshot))
		ev |= EPOLLOUT;
	return ev;
}
