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

struct stripes;

struct request_env {
	struct raster_ctx *raster;
	struct compositor *comp;
	const struct backend_desc *desc;
	uint32_t *next_seq; /* stacking order of the next new layer */
	uint32_t max_clients;
	uint64_t max_draw_ns; /* CPU time a request's bands may take in all, then LIMIT */
	struct panel *panel;  /* blank and brightness; NULL: the display has neither */
	struct text_engine *text; /* fonts, shaping, glyph cache; NULL: built without text */
	const char *version;	/* the daemon's, for SERVER_INFO; NULL: "" */
	const char *backend;	/* the backend's spec, for SERVER_INFO; NULL: "" */
	const char *backends;	/* the backends built in, one blank apart; NULL: "" */
	struct stripes *stripes; /* draws cut in stripes (its ctx[0] is raster); NULL: never */
};

/*
 * The rasterizer's scratch over what is kept between draws (all stripes'
 * contexts together) given back to the system: after a draw that grew
 * it, at the end of a long draw's bands, and when clients have gone.
 */
void request_scratch_release(const struct request_env *env);

/* The scratch of every context a draw may use (all stripes' together). */
size_t request_scratch_bytes(const struct request_env *env);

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

/*
 * Text (request_text.c; request_text_off.c when built without it). The
 * engine is made once, its glyph cache bounded by cache_bytes: 0, or a
 * negative errno.
 */
int request_text_start(struct request_env *env, size_t cache_bytes);
void request_text_stop(struct request_env *env);

/*
 * FONT_OPEN, FONT_MEMFD, FONT_CLOSE and TEXT_MEASURE carried out: false
 * for any other request (TEXT is drawn by request_text_draw).
 */
bool request_text(const struct request_env *env, struct client *c,
		  const struct proto_request *req);

/*
 * TEXT: laid out, costed and drawn a slice of glyphs within the loop
 * turn's budget: true when it is done (or refused), false when more
 * glyphs are left for a later turn (its layout kept in c->text).
 */
bool request_text_draw(const struct request_env *env, struct client *c,
		       const struct proto_request *req);

/* Bytes of the client's fonts and of a text being drawn. */
uint64_t request_text_bytes(const struct client *c);

/* A text being drawn and every font destroyed (the client is gone). */
void request_text_finish(struct client *c);

/*
 * Around a draw's pixels (request.c): the layer's drawing surface made
 * current, the scratch limited to left, what the client has left
 * (request_memory_left, kept for the draw's bands in draw_left), the target
 * of its stencil, mask and colour-write state set; after it, the target
 * unset and, when done, scratch over what is kept given back if the draw
 * grew it by more than that from held (request_scratch_bytes when it
 * began). What a draw done at once did not grow
 * is another's: a band of a long draw between its turns, which gives it
 * back at its end (given back at every small draw between, each band
 * would take it afresh). A long draw passes held 0.
 */
void request_draw_begin(const struct request_env *env, struct client *c,
			const struct proto_request *req, size_t left);
void request_draw_end(const struct request_env *env, struct client *c, bool done, size_t held);

/* Bytes the client may still use (CONN_MAX_MEMORY less session_memory). */
size_t request_memory_left(const struct client *c);

/*
 * Damage the box [x0, x1] x [y0, y1] grown by pad, inside the clip, unless
 * the draw at hand writes no pixels (SET_COLOR_WRITE 0).
 */
void request_damage_box(struct client *c, double x0, double y0, double x1, double y1, double pad);

/* Whether opcode draws (LINE ... IMAGE, MOTION, FLOOD, TEXT): the requests a target applies to. */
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
