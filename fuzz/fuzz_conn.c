// SPDX-License-Identifier: MIT
/*
 * Fuzz target: the daemon's per-connection path, in process. The input is
 * what a client writes to its socket; it goes through the real framing,
 * decoding, dispatch, drawing, presenting and event queue of daemon/conn.c
 * and daemon/request.c on a small output, in chunks as the socket would
 * deliver them. The events are read off a socketpair like a client would.
 * After every step the connection must stay within the per-client memory
 * cap and its event queue within CONN_OUT_MAX.
 */
#include <errno.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "conn.h"
#include "fuzz.h"
#include "log.h"
#include "server.h"

#define FUZZ_WIDTH 64
#define FUZZ_HEIGHT 48
/* Bytes the socket hands over at once, so requests straddle reads. */
#define FUZZ_CHUNK 4093

static int server_setup(struct server *s)
{
	memset(s, 0, sizeof(*s));
	s->epoll_fd = s->listen_fd = s->signal_fd = s->backend_fd = -1;
	s->desc = (struct backend_desc){FUZZ_WIDTH, FUZZ_HEIGHT, PROTO_FORMAT_XRGB8888};
	s->max_clients = 1;
	s->raster = raster_ctx_create();
	if (!s->raster || compositor_init(&s->comp, FUZZ_WIDTH, FUZZ_HEIGHT) < 0) {
		raster_ctx_destroy(s->raster);
		return -ENOMEM;
	}
	return 0;
}

static void server_teardown(struct server *s)
{
	compositor_finish(&s->comp);
	raster_ctx_destroy(s->raster);
}

/* What the server loop does with a published frame: compose it and show it at once. */
static void present(struct server *s, struct conn *c)
{
	const struct layer *layers[1] = {&c->layer};

	if (!c->queued_frame)
		return;
	compositor_compose(&s->comp, layers, 1);
	compositor_damage_done(&s->comp);
	c->queued_frame = 0;
}

static void drain(int fd)
{
	uint8_t sink[4096];

	while (recv(fd, sink, sizeof(sink), MSG_DONTWAIT) > 0)
		;
}

static void check_memory(const struct conn *c)
{
	uint64_t snap = 0;

	FUZZ_ASSERT(c->out_cap <= CONN_OUT_MAX);
	if (c->snap)
		snap = (uint64_t)(c->snap_rect.x1 - c->snap_rect.x0) *
		       (uint64_t)(c->snap_rect.y1 - c->snap_rect.y0);
	if (c->hello_done)
		FUZZ_ASSERT(conn_memory((uint32_t)c->layer.draw.width,
					(uint32_t)c->layer.draw.height, snap) <= CONN_MAX_MEMORY);
}

/* Carry out what is buffered until the connection waits for more input. */
static void run(struct server *s, struct conn *c, int peer)
{
	for (;;) {
		size_t before = c->in_len - c->in_pos;
		bool more = conn_process(c);

		present(s, c);
		conn_flush(c);
		drain(peer);
		check_memory(c);
		if (c->dead || (!more && !c->snap && c->in_len - c->in_pos == before))
			return;
	}
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct server s;
	struct conn *c;
	int sv[2];
	size_t pos = 0;

	log_set_level(LOG_LEVEL_ERROR);
	if (server_setup(&s) < 0)
		return 0;
	if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, sv) < 0) {
		server_teardown(&s);
		return 0;
	}
	c = conn_create(&s, sv[0]);
	while (c && !c->dead && pos < size) {
		size_t n = size - pos;

		if (n > FUZZ_CHUNK)
			n = FUZZ_CHUNK;
		if (n > CONN_IN_SIZE - c->in_len)
			n = CONN_IN_SIZE - c->in_len;
		/* A full input buffer always holds a request that can run: no stall. */
		FUZZ_ASSERT(n > 0);
		memcpy(c->in + c->in_len, data + pos, n);
		c->in_len += n;
		pos += n;
		run(&s, c, sv[1]);
	}
	conn_destroy(c);
	close(sv[1]);
	server_teardown(&s);
	return 0;
}
