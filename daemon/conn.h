/* SPDX-License-Identifier: MIT */
/*
 * One client connection: non-blocking socket I/O with bounded buffers,
 * framing by the message header, the drawing state and the layer.
 *
 * Memory per client (reported in WELCOME as max_client_memory) is the
 * fixed input buffer (one largest message), the event queue, both layer
 * surfaces and a pending snapshot copy; a SET_LAYER or SNAPSHOT that would
 * pass CONN_MAX_MEMORY fails with PROTO_ERR_LIMIT. An event queue that
 * would pass CONN_OUT_MAX (a client that does not read its events) closes
 * the connection. Snapshot bands are queued only as the queue drains.
 *
 * A connection whose previous frame still waits to be composed holds its
 * next PRESENT or SNAPSHOT (and what follows) until then, so every frame is
 * shown, PRESENTED events arrive in order and a snapshot shows the
 * connection's last presented frame. Owned by the server.
 */
#ifndef CONN_H
#define CONN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "band.h"
#include "layer.h"
#include "proto.h"
#include "raster.h"

#define CONN_IN_SIZE PROTO_MAX_MESSAGE
#define CONN_OUT_MAX (256u << 10)
#define CONN_MAX_MEMORY (64u << 20)
/* Requests carried out per connection and loop turn, for fairness. */
#define CONN_BATCH 256

struct server;

struct conn {
	struct server *srv;
	int fd;
	pid_t pid;
	uid_t uid;
	uint32_t events; /* epoll interest now */
	bool dead;	 /* destroyed at the end of the loop turn */

	uint8_t *in; /* CONN_IN_SIZE bytes, 4-byte aligned */
	size_t in_pos, in_len; /* in[in_pos, in_len) is not carried out yet */
	uint8_t *out;
	size_t out_len, out_cap;

	uint32_t requests; /* requests framed so far */
	bool hello_done;
	struct raster_style style;
	struct layer layer; /* valid once hello_done */
	struct band band;   /* the request at in_pos, when it is drawn band by band */

	uint32_t frames;	 /* PRESENTs carried out */
	uint32_t queued_frame;	 /* published, not yet composed (0: none) */
	uint32_t inflight_frame; /* composed, not yet on screen (0: none) */

	uint32_t *snap; /* snapshot copy being sent, or NULL */
	struct raster_rect snap_rect;
	int32_t snap_row; /* next row of snap_rect to send */
};

/* Take over a connected socket fd: NULL (fd closed) on failure. */
struct conn *conn_create(struct server *srv, int fd);
void conn_destroy(struct conn *c); /* NULL-safe */

/* The socket is readable / writable: read or send what can be done now. */
void conn_read(struct conn *c);
void conn_flush(struct conn *c);

/*
 * Carry out up to CONN_BATCH buffered requests, or one band of a long
 * draw; true when more could run now.
 */
bool conn_process(struct conn *c);

/* Queue an event; over CONN_OUT_MAX marks the connection dead. */
void conn_send(struct conn *c, uint16_t opcode, uint16_t flags, const void *payload, size_t len,
	       const void *tail, size_t tail_len);
void conn_send_error(struct conn *c, uint32_t request, uint32_t code, const char *text);

/* The epoll interest the connection needs now (EPOLLIN, EPOLLOUT). */
uint32_t conn_wanted_events(const struct conn *c);

/* Bytes of memory the connection would hold with a layer of w x h and a snapshot of snap_px. */
uint64_t conn_memory(uint32_t w, uint32_t h, uint64_t snap_px);

#endif
