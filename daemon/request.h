/* SPDX-License-Identifier: MIT */
/*
 * Carrying out decoded requests on a client's drawing state and layer.
 * What a request needs beyond its client is the environment: the
 * rasterizer's scratch state, the compositor (damage, the composed frame
 * for SNAPSHOT), the output's description and the stacking order of new
 * layers. Owned by the server, which passes it in.
 */
#ifndef REQUEST_H
#define REQUEST_H

#include <stdbool.h>
#include <stdint.h>

#include "backend.h"
#include "panel.h"
#include "session.h"
#include "compositor.h"
#include "proto.h"
#include "raster.h"

struct request_env {
	struct raster_ctx *raster;
	struct compositor *comp;
	const struct backend_desc *desc;
	uint32_t *next_seq; /* stacking order of the next new layer */
	uint32_t max_clients;
	uint64_t max_draw_ns; /* CPU time a request's bands may take in all, then LIMIT */
	struct panel *panel;  /* blank and brightness; NULL: the display has neither */
};

/*
 * Carry out request number c->requests; failures are answered by ERROR.
 * False when only a band of a long draw was done (band.h): the same
 * request is to be dispatched again, in a later loop turn.
 */
bool request_dispatch(const struct request_env *env, struct client *c,
		      const struct proto_request *req);

/*
 * Carry out a texture request (TEXTURE, TEXTURE_DATA, TEXTURE_MEMFD,
 * TEXTURE_DAMAGE, FREE_TEXTURE; request_texture.c): false for any other.
 */
bool request_texture(struct client *c, const struct proto_request *req);

/*
 * SUBSCRIBE, BLANK and SET_BRIGHTNESS carried out (request_panel.c):
 * false for any other request.
 */
bool request_panel(const struct request_env *env, struct client *c,
		   const struct proto_request *req);

/*
 * An INPUT or POWER event for the client, queued when it subscribed to
 * its kind; request_panel_flush() moves what waits into the client's
 * event queue while that holds less than PANEL_EVENTS_ROOM bytes, so
 * that a client that does not read them loses the oldest, never its
 * connection, and holds no more than SESSION_PANEL_EVENTS of them.
 */
#define PANEL_EVENTS_ROOM (16u << 10)
void request_panel_input(struct client *c, const struct proto_input *in);
void request_panel_power(struct client *c, const struct proto_power *p);
void request_panel_flush(struct client *c);

/* Whether opcode draws (LINE ... IMAGE, MOTION, FLOOD): the requests a target applies to. */
bool request_draws(uint16_t opcode);

/* The layer's buffers req uses (PROTO_BUFFER_* bits; request_buffers.c). */
uint32_t request_buffers_used(const struct client *c, const struct proto_request *req);

/*
 * Allocate the buffers req uses that the layer lacks, their bytes within
 * left: false when refused (answered: LIMIT naming the buffer, or
 * NO_MEMORY), nothing allocated then.
 */
bool request_buffers_ready(struct client *c, const struct proto_request *req, uint64_t left);

/*
 * The target a draw of opcode is given from the client's stencil, mask
 * and colour-write state and the layer's buffers (which exist:
 * request_buffers_ready): NULL when the request does not draw or none of
 * that state is on, so that plain draws go as before.
 */
struct raster_target *request_target(struct client *c, uint16_t opcode);

/* SET_STENCIL, SET_MASK, SET_COLOR_WRITE and STATS carried out: false for any other. */
bool request_buffers_state(struct client *c, const struct proto_request *req);

/* CLEAR_STENCIL or CLEAR_MASK over the clip (its buffer exists). */
void request_clear_buffer(struct client *c, const struct proto_request *req);

/* ACCUM over the clip (the accumulation buffer exists); RETURN damages the clip. */
void request_accum(struct client *c, const struct proto_accum *a);

/*
 * Answer request number c->requests, of opcode, by ERROR {code,
 * "name: text"}: every refusal names its request.
 */
void request_refuse(struct client *c, uint16_t opcode, uint32_t code, const char *text);

#endif
