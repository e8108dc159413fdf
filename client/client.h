/* SPDX-License-Identifier: MIT */
/*
 * librasterd internals shared by its files: the connection (conn.c), the
 * events it receives (events.c), the requests drawn (draw.c), textures and
 * images (texture.c), the layer's other buffers (buffers.c), display power
 * and the queues of INPUT and POWER events (panel.c), fonts and text
 * (text.c) and the replies awaited in events (snapshot.c, tessellate.c,
 * buffers.c's stats, text.c's measure).
 * conn.c and events.c call each other (a write that meets a full socket
 * reads events meanwhile; waiting for an event flushes first); the other
 * files call into those two, tessellate.c and buffers.c into draw.c's
 * encoder of polygons and texture.c into its encoder of coordinates.
 */
#ifndef CLIENT_H
#define CLIENT_H

#include <stddef.h>
#include <stdint.h>

#include "proto.h"
#include "rasterd.h"

/* Queued requests are written once they would pass this many bytes. */
#define CONN_BATCH_BYTES (64u * 1024)

/*
 * The INPUT and POWER events of the kinds subscribed to, each kind in a
 * ring of RD_EVENT_QUEUE allocated at its first subscription (panel.c).
 */
struct panel_ring {
	uint32_t head, len;	/* oldest slot, events held */
	uint64_t dropped;	/* the oldest dropped for a newer one */
};

struct panel_events {
	uint32_t subscribed;	/* RD_EVENT_* of the last SUBSCRIBE queued */
	uint32_t asked;		/* every kind ever subscribed to */
	uint64_t received;	/* INPUT and POWER events read, queued or not */
	struct rd_input *inputs;
	struct rd_power *powers;
	struct panel_ring input_ring, power_ring;
};

/*
 * A request answered by a run of events (SNAPSHOT, by its SNAPSHOT_DATA
 * bands; TESSELLATE, by TRIANGLES), owned by the call that waits for the
 * answer: events.c hands it each event of the answer and a refusal of the
 * request, and knows nothing of what the answer means.
 */
struct conn_reply {
	uint32_t request;	/* the request's number */
	uint16_t opcode;	/* the event that carries the answer */
	int result;		/* 1 while pending, then 0 or a negative errno */
	struct rd_error *error;	/* where a refusal is described, or NULL */
	/* Take one event of the answer: 0, or a negative errno, fatal to the connection. */
	int (*take)(struct conn_reply *r, const struct proto_event *ev);
};

struct rd_conn {
	int fd;
	int fatal;		/* first fatal error, sticky; 0 while usable */
	uint32_t requests;	/* number of the last request queued */
	uint32_t presents;	/* PRESENT requests queued */
	uint32_t presented;	/* newest frame reported on screen */
	uint64_t presented_ns;
	uint32_t wait_frame;	/* frame rd_wait_presented() waits for */
	uint32_t sync_token;	/* SYNC being waited for, 0 if none */
	bool sync_done;
	bool welcomed;
	struct rd_info info;
	bool refused;		/* error holds the first refusal since the last sync */
	struct rd_error error;
	struct conn_reply *reply; /* awaited, or NULL */
	struct panel_events panel;

	uint8_t *out;		/* requests not yet written */
	size_t out_len, out_cap;
	uint8_t *in;		/* bytes read but not yet handled */
	size_t in_len, in_cap;
	uint8_t *scratch;	/* polygon counts and points made contiguous */
	size_t scratch_cap;
};

/* Record a fatal error unless one is already there; returns the sticky one. */
int conn_fail(struct rd_conn *c, int err);

/*
 * Queue one request (see proto_encode); flushes first when the batch is
 * full. 0, -E2BIG (nothing queued), -ENOMEM or the fatal error.
 */
int conn_queue(struct rd_conn *c, uint16_t opcode, uint16_t flags,
	       const void *payload, size_t payload_len,
	       const void *tail, size_t tail_len);

/*
 * Write everything queued, then queue one request of a fixed payload and
 * write it at once with fd passed alongside (SCM_RIGHTS, one descriptor),
 * attached to the request's first byte and sent once whatever the socket
 * takes in each write. 0, -ENOMEM or the fatal error.
 */
int conn_queue_fd(struct rd_conn *c, uint16_t opcode, const void *payload, size_t len, int fd);

/*
 * Make room for a request of n bytes now (flushing what is queued when it
 * would not fit the batch), so that requests of up to n bytes queued next
 * need no allocation: 0, -ENOMEM or the fatal error.
 */
int conn_reserve(struct rd_conn *c, size_t n);

/* A buffer of at least n bytes owned by the connection, or NULL. */
void *conn_scratch(struct rd_conn *c, size_t n);

/* Write everything queued, handling events meanwhile and the waiting ones after. */
int conn_flush(struct rd_conn *c);

/* Read what has arrived without blocking and handle every whole event. */
int events_read(struct rd_conn *c);

/*
 * Flush, then handle events until done(c) is true: 0, -ETIMEDOUT after
 * timeout_ms (< 0: no limit), or the fatal error.
 */
int events_wait(struct rd_conn *c, bool (*done)(const struct rd_conn *c),
		int timeout_ms);

/*
 * Wait for the answer r describes (its opcode, take and error set) to the
 * request queued last: r registered as c->reply, events handled until it
 * is complete, then unregistered. r->result, or the fatal error.
 */
int events_await(struct rd_conn *c, struct conn_reply *r);

/*
 * Queue a POLYGON-shaped request (POLYGON, POLYGONS, TESSELLATE; MOTION):
 * a fixed payload of len bytes (NULL: the u32 n, as POLYGON's), n point
 * counts, then the points, struct rd_point or (dbl) struct rd_dpoint, in
 * the encoding the values need. As rd_polygon()'s errors.
 */
int draw_queue_runs(struct rd_conn *c, uint16_t opcode, const void *head, size_t len,
		    const void *pts, const uint32_t *counts, uint32_t n, bool dbl);

/*
 * Queue a request of a fixed payload (len bytes) followed by n coordinates,
 * doubles when dbl else floats: as float32 when each is a float exactly,
 * else as float64 (PROTO_F64). As rd_line()'s errors.
 */
int draw_queue_coords(struct rd_conn *c, uint16_t opcode, const void *payload, size_t len,
		      const void *v, size_t n, bool dbl);

/*
 * Queue an INPUT or POWER event (panel.c): 0, or -EPROTO for a kind never
 * subscribed to (one no longer subscribed to is discarded).
 */
int panel_take_input(struct rd_conn *c, const struct proto_input *in);
int panel_take_power(struct rd_conn *c, const struct proto_power *p);

/* Free the event queues. */
void panel_finish(struct rd_conn *c);

/* The errno for a refusal code carried by ERROR. */
int events_refusal_errno(uint32_t code);

#endif
