// SPDX-License-Identifier: MIT
/*
 * Fuzz target: the daemon's per-client path, in process. The input is
 * what a client writes to its socket; it goes through the real framing,
 * decoding, dispatch, drawing and event queue of daemon/conn.c,
 * daemon/session.c and daemon/request.c on a small output, in chunks as the
 * socket would deliver them, and its frames through the server's own
 * compose and PRESENTED steps (server_compose, server_send_presented).
 * No backend: what a backend does with a composed frame (conversion, a
 * file or a device) is not this target's, and without one no file or
 * device is opened per input; every frame counts as shown at once. The
 * events are read off a socketpair like a client would. After every step
 * the client (its textures too) must stay within the per-client memory cap and its event
 * queue within CONN_OUT_MAX. At the end the peer shuts its write side:
 * the client must then carry out and answer what it holds and be done.
 */
#include <errno.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "fuzz.h"
#include "log.h"
#include "request.h"
#include "session.h"
#include "server.h"

#define FUZZ_WIDTH 64
#define FUZZ_HEIGHT 48
/* Bytes the socket hands over at once, so requests straddle reads. */
#define FUZZ_CHUNK 4093

/* What the server gives the requests: its output, compositor and rasterizer state. */
struct output {
	struct backend_desc desc;
	struct compositor comp;
	uint32_t next_seq;
	uint64_t frame; /* output frames shown */
	struct request_env env;
	struct stripes stripes; /* one thread: the cut draws' path, stripe after stripe */
};

static int output_init(struct output *o)
{
	memset(o, 0, sizeof(*o));
	o->desc = (struct backend_desc){FUZZ_WIDTH, FUZZ_HEIGHT, PROTO_FORMAT_XRGB8888};
	o->env = (struct request_env){raster_ctx_create(), &o->comp, &o->desc,
				      &o->next_seq,	   1,	     UINT64_MAX, NULL, NULL,
				      NULL,		   NULL,     NULL, &o->stripes};
	if (!o->env.raster || stripes_init(&o->stripes, NULL, o->env.raster) < 0 ||
	    compositor_init(&o->comp, FUZZ_WIDTH, FUZZ_HEIGHT) < 0) {
		stripes_finish(&o->stripes);
		raster_ctx_destroy(o->env.raster);
		return -ENOMEM;
	}
	return 0;
}

static void output_finish(struct output *o)
{
	compositor_finish(&o->comp);
	stripes_finish(&o->stripes);
	raster_ctx_destroy(o->env.raster);
}

/* The server loop's present step with a display that shows every frame at once. */
static void present(struct output *o, struct client *c)
{
	const struct layer *layers[1];

	if (!server_compose(&o->comp, &c, 1, layers))
		return;
	compositor_damage_done(&o->comp);
	server_send_presented(&c, 1, ++o->frame, 0);
}

static void drain(int fd)
{
	uint8_t sink[4096];

	while (recv(fd, sink, sizeof(sink), MSG_DONTWAIT) > 0)
		;
}

static void check_memory(const struct client *c)
{
	uint64_t held = 0;

	FUZZ_ASSERT(c->conn->out_cap <= CONN_OUT_MAX);
	held += textures_bytes(&c->textures);
	if (snapshot_active(&c->snapshot))
		held += snapshot_bytes(c->snapshot.rect);
	if (c->hello_done)
		held += layer_memory(&c->layer, (uint32_t)c->layer.draw.width,
				     (uint32_t)c->layer.draw.height);
	FUZZ_ASSERT(conn_memory(held) <= CONN_MAX_MEMORY);
}

/* Carry out what is buffered until the client waits for more input. */
static void run(struct output *o, struct client *c, int peer)
{
	struct conn *conn = c->conn;

	for (;;) {
		size_t before = conn->in_len - conn->in_pos;
		bool more = session_process(c, &o->env);

		present(o, c);
		conn_flush(conn);
		compositor_catch_up(&o->comp);
		drain(peer);
		check_memory(c);
		if (conn->dead || (!more && !snapshot_active(&c->snapshot) &&
				   conn->in_len - conn->in_pos == before))
			return;
	}
}

/* EOF after the input: what is left runs, is answered, and the session is done. */
static void half_close(struct output *o, struct client *c, int peer)
{
	shutdown(peer, SHUT_WR);
	conn_read(c->conn);
	if (!c->conn->eof)
		return; /* a full input buffer is not read: its requests run first */
	run(o, c, peer);
	for (int i = 0; i < 4 && c->conn->out_len; i++) {
		conn_flush(c->conn);
		drain(peer);
	}
	FUZZ_ASSERT(c->conn->dead || session_done(c));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct output o;
	struct client *c;
	int sv[2];
	size_t pos = 0;

	log_set_level(LOG_LEVEL_ERROR);
	if (output_init(&o) < 0)
		return 0;
	if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, sv) < 0) {
		output_finish(&o);
		return 0;
	}
	c = session_create(sv[0]);
	while (c && !c->conn->dead && pos < size) {
		struct conn *conn = c->conn;
		size_t n = size - pos;

		if (n > FUZZ_CHUNK)
			n = FUZZ_CHUNK;
		if (n > CONN_IN_SIZE - conn->in_len)
			n = CONN_IN_SIZE - conn->in_len;
		/* A full input buffer always holds a request that can run: no stall. */
		FUZZ_ASSERT(n > 0);
		memcpy(conn->in + conn->in_len, data + pos, n);
		conn->in_len += n;
		pos += n;
		run(&o, c, sv[1]);
	}
	if (c && !c->conn->dead)
		half_close(&o, c, sv[1]);
	session_destroy(c);
	close(sv[1]);
	output_finish(&o);
	return 0;
}
