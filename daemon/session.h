/* SPDX-License-Identifier: MIT */
/*
 * One client's session (struct client): its transport, its drawing state
 * and layer, its textures, a long draw in progress, its frames and a
 * snapshot being sent; and the carrying out of its buffered requests in
 * bounded batches.
 *
 * A client whose previous frame still waits to be composed holds its next
 * PRESENT or SNAPSHOT (and what follows) until then, so every frame is
 * shown, PRESENTED events arrive in order and a snapshot shows the
 * client's last presented frame; while a snapshot is being sent, its
 * further requests wait.
 *
 * After EOF on the client's read side, its complete requests are still
 * carried out and what they owe is delivered (ERRORs, SYNC_DONE, PRESENTED
 * for its frames, every snapshot band); an incomplete trailing message is
 * dropped. Then the client is done and the server closes it. Owned by the
 * server.
 */
#ifndef SESSION_H
#define SESSION_H

#include <stdbool.h>
#include <stdint.h>

#include "band.h"
#include "conn.h"
#include "fonts.h"
#include "frame.h"
#include "layer.h"
#include "raster.h"
#include "snapshot.h"
#include "textures.h"

/* Requests carried out per client and loop turn, for fairness. */
#define SESSION_BATCH 256

struct request_env;

/* The depth state of a client's MESH draws (SET_DEPTH): off, LESS and writing at first. */
struct depth_state {
	bool enabled; /* MESH tests and writes the layer's depth buffer */
	struct raster_depth_test test;
};

/* The texture of a client's textured meshes (SET_TEXTURE): id 0, none, at first. */
struct texture_binding {
	uint32_t id;
	struct raster_sampler sampler; /* its filter and wraps; texture NULL */
};

/*
 * What a client's draws test and write beside the pixels (SET_STENCIL,
 * SET_MASK, SET_COLOR_WRITE): no stencil test, no mask, colour written at
 * first. A draw gets a target (request_buffers.c) only while one of them
 * is on.
 */
struct target_state {
	bool stencil; /* the stencil test is on */
	struct raster_stencil_test test;
	bool mask_use, mask_write;
	enum raster_mask_op mask_op;
	bool no_color;		     /* SET_COLOR_WRITE 0 */
	struct raster_target target; /* what the draw at hand is given */
};

/*
 * The INPUT and POWER events a client asked for (SUBSCRIBE) and those
 * waiting to go into its event queue (request_panel.c): at most
 * SESSION_PANEL_EVENTS wait, the oldest dropped when another comes.
 */
#define SESSION_PANEL_EVENTS 32
struct panel_event {
	uint16_t opcode; /* PROTO_INPUT or PROTO_POWER */
	union {
		struct proto_input input;
		struct proto_power power;
	} u;
};
struct panel_events {
	uint32_t subscribed; /* PROTO_SUBSCRIBE_* */
	struct panel_event queue[SESSION_PANEL_EVENTS];
	unsigned head, count;
	uint64_t dropped;
};

/*
 * A TEXT drawn over several loop turns (request_text.c): its layout, kept
 * (and its bytes counted) until its last glyph is drawn; NULL when none.
 */
struct text_layout;
struct text_job {
	struct text_layout *layout;
	uint32_t next;	   /* the first glyph not drawn */
	uint64_t bytes;	   /* the layout's */
	uint64_t spent_ns; /* CPU time of its slices so far */
};

struct client {
	struct conn *conn;
	uint32_t requests; /* requests framed so far */
	bool hello_done;
	uint64_t hello_deadline_ns; /* clock_now_ns() by which HELLO must be done; 0: none */
	struct raster_style style;
	struct depth_state depth;
	struct texture_binding binding;
	struct target_state target;
	struct textures textures;
	struct fonts fonts;
	struct text_job text;
	struct layer layer; /* valid once hello_done */
	struct band band;   /* the request at the input's head, when it is drawn band by band */
	struct frames frames;
	struct snapshot snapshot;
	uint64_t turn_work;   /* texture work and draws this loop turn (band.h): the batch ends past
				 BAND_BUDGET */
	uint64_t turn_start;  /* clock_coarse_ns() at this turn's first draw at once less the work
				 charged before it; 0: none since the turn or its last band began */
	size_t draw_left;     /* request_memory_left when its draw began: what it holds does not
				 change while the draw is drawn, band after band */
	bool again;	      /* the request at the input's head was begun and is not done */
	struct texture *busy; /* a texture whose work (textures.h) is in progress: the later
				 requests wait for it */
	bool busy_levels;     /* its mip levels are built too (a trilinear draw waits for them) */
	double busy_slow;     /* its parts took so many times what the model said (1 at first) */
	struct texture *brought; /* whose levels the draw at the input's head allocated */
	struct panel_events panel;
};

/* Take over a connected socket fd: NULL (fd closed) on failure. */
struct client *session_create(int fd);
void session_destroy(struct client *c); /* NULL-safe */

/*
 * Carry out the texture work in progress and up to SESSION_BATCH buffered
 * requests (fewer once that work and their draws pass BAND_BUDGET), or
 * one band of a long draw or slice of a long text, in env; true when more
 * could run now.
 */
bool session_process(struct client *c, const struct request_env *env);

/*
 * Whether the client, past EOF, has nothing left to carry out and owes
 * nothing: no complete request buffered, no frame waiting for PRESENTED,
 * no snapshot band, no event queued.
 */
bool session_done(const struct client *c);

/*
 * Bytes the client holds (conn_memory() of its layer with its buffers, a
 * snapshot being sent, its textures, its fonts and a text being drawn), to
 * compare with CONN_MAX_MEMORY.
 */
uint64_t session_memory(const struct client *c);

/* The epoll interest the client needs now (EPOLLIN, EPOLLOUT). */
uint32_t session_wanted_events(const struct client *c);

#endif
