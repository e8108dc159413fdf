/* SPDX-License-Identifier: MIT */
/* Connection I/O: bounded buffers, framing, event queue. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <unistd.h>

#include "conn.h"
#include "log.h"
#include "request.h"
#include "server.h"

/* Bytes read per readable event, so one busy client cannot hog a turn. */
#define CONN_READ_CHUNK (64u << 10)

static void peer_credentials(struct conn *c)
{
	struct ucred cred;
	socklen_t len = sizeof(cred);

	if (getsockopt(c->fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) == 0) {
		c->pid = cred.pid;
		c->uid = cred.uid;
	}
}

struct conn *conn_create(struct server *srv, int fd)
{
	struct conn *c = calloc(1, sizeof(*c));

	if (!c || !(c->in = malloc(CONN_IN_SIZE))) {
		free(c);
		close(fd);
		return NULL;
	}
	c->srv = srv;
	c->fd = fd;
	c->pid = -1;
	c->style = raster_style_default();
	peer_credentials(c);
	log_debug("client pid %d uid %u connected", (int)c->pid, (unsigned)c->uid);
	return c;
}

void conn_destroy(struct conn *c)
{
	if (!c)
		return;
	log_debug("client pid %d disconnected", (int)c->pid);
	if (c->hello_done)
		layer_finish(&c->layer);
	close(c->fd);
	free(c->snap);
	free(c->in);
	free(c->out);
	free(c);
}

void conn_read(struct conn *c)
{
	size_t room = CONN_IN_SIZE - c->in_len;
	ssize_t n;

	if (room > CONN_READ_CHUNK)
		room = CONN_READ_CHUNK;
	if (room == 0 || c->dead)
		return;
	n = recv(c->fd, c->in + c->in_len, room, MSG_DONTWAIT);
	if (n > 0) {
		c->in_len += (size_t)n;
	} else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
		c->dead = true;
	}
}

void conn_flush(struct conn *c)
{
	size_t done = 0;

	while (done < c->out_len && !c->dead) {
		ssize_t n =
			send(c->fd, c->out + done, c->out_len - done, MSG_DONTWAIT | MSG_NOSIGNAL);
		if (n < 0 && (errno == EAGAIN || errno == EINTR))
			break;
		if (n < 0)
			c->dead = true;
		else
			done += (size_t)n;
	}
	if (!done)
		return; /* also before the first event, when out is still NULL */
	memmove(c->out, c->out + done, c->out_len - done);
	c->out_len -= done;
}

static int reserve_out(struct conn *c, size_t need)
{
	size_t cap = c->out_cap ? c->out_cap : 4096;
	uint8_t *out;

	if (c->out_len + need > CONN_OUT_MAX)
		return -ENOBUFS;
	while (cap < c->out_len + need)
		cap *= 2;
	if (cap == c->out_cap)
		return 0;
	out = realloc(c->out, cap);
	if (!out)
		return -ENOMEM;
	c->out = out;
	c->out_cap = cap;
	return 0;
}

void conn_send(struct conn *c, uint16_t opcode, uint16_t flags, const void *payload, size_t len,
	       const void *tail, size_t tail_len)
{
	size_t need = sizeof(struct proto_header) + len + ((tail_len + 3) & ~(size_t)3);

	if (c->dead)
		return;
	if (reserve_out(c, need) < 0) {
		log_warn("client pid %d: event queue full, disconnecting", (int)c->pid);
		c->dead = true;
		return;
	}
	c->out_len += proto_encode(c->out + c->out_len, c->out_cap - c->out_len, opcode, flags,
				   payload, len, tail, tail_len);
}

void conn_send_error(struct conn *c, uint32_t request, uint32_t code, const char *text)
{
	size_t len = strlen(text);
	struct proto_error_event e;

	if (len > PROTO_MAX_ERROR_TEXT)
		len = PROTO_MAX_ERROR_TEXT;
	e = (struct proto_error_event){request, code, (uint32_t)len};
	log_debug("client pid %d: request %u: %s: %s", (int)c->pid, request, proto_error_name(code),
		  text);
	conn_send(c, PROTO_ERROR, 0, &e, sizeof(e), text, len);
}

uint64_t conn_memory(uint32_t w, uint32_t h, uint64_t snap_px)
{
	return CONN_IN_SIZE + CONN_OUT_MAX + layer_bytes(w, h) + 4 * snap_px;
}

/*
 * What stops this connection from carrying out its next request now: a
 * snapshot still being sent, or a frame of its own still waiting to be
 * composed (the next PRESENT waits for it; so does a SNAPSHOT, which then
 * shows that frame).
 */
static bool held(const struct conn *c, const struct proto_header *h)
{
	if (c->snap)
		return true;
	return (h->opcode == PROTO_PRESENT || h->opcode == PROTO_SNAPSHOT) && c->queued_frame;
}

/* Frame and carry out the request at the start of the input; false when none could be. */
static bool process_one(struct conn *c, size_t *pos)
{
	struct proto_header h;
	struct proto_request req;
	const char *why = "";
	enum proto_error err;

	if (c->in_len - *pos < sizeof(h))
		return false;
	memcpy(&h, c->in + *pos, sizeof(h));
	if (proto_check_header(&h) < 0) {
		log_warn("client pid %d: broken message header, disconnecting", (int)c->pid);
		c->dead = true;
		return false;
	}
	if (c->in_len - *pos < h.size || held(c, &h))
		return false;
	if (band_active(&c->band) && !band_turn(&c->band))
		return false;
	if (!band_active(&c->band))
		c->requests++;
	err = proto_decode_request(c->in + *pos, h.size, &req, &why);
	if (err != PROTO_ERR_NONE)
		conn_send_error(c, c->requests, err, why);
	else if (!request_dispatch(c, &req))
		return false;
	*pos += h.size;
	return true;
}

/* Queue snapshot bands while the event queue has room. */
static void send_bands(struct conn *c)
{
	while (c->snap && !c->dead && request_snapshot_band(c))
		;
}

/*
 * Whether the unprocessed input should move to the buffer's start: when
 * that moves no more than has been consumed since (so a flood of small
 * requests costs O(1) per byte, not a megabyte per batch), or when the
 * first pending message cannot be completed where it is.
 */
static bool compact_now(const struct conn *c)
{
	size_t left = c->in_len - c->in_pos;
	struct proto_header h;

	if (c->in_pos >= left)
		return true;
	if (left < sizeof(h))
		return CONN_IN_SIZE - c->in_pos < sizeof(h);
	memcpy(&h, c->in + c->in_pos, sizeof(h));
	return h.size > CONN_IN_SIZE - c->in_pos;
}

bool conn_process(struct conn *c)
{
	bool more = true;

	for (int i = 0; i < CONN_BATCH && more && !c->dead; i++) {
		send_bands(c);
		more = process_one(c, &c->in_pos);
	}
	send_bands(c);
	if (c->in_pos && compact_now(c)) {
		/* Messages are multiples of 4 bytes, so the buffer start stays aligned. */
		memmove(c->in, c->in + c->in_pos, c->in_len - c->in_pos);
		c->in_len -= c->in_pos;
		c->in_pos = 0;
	}
	return (more || band_active(&c->band)) && !c->dead;
}

uint32_t conn_wanted_events(const struct conn *c)
{
	uint32_t ev = 0;

	if (c->in_len < CONN_IN_SIZE)
		ev |= EPOLLIN;
	/* A snapshot in progress goes on as soon as the socket takes more. */
	if (c->out_len || c->snap)
		ev |= EPOLLOUT;
	return ev;
}
