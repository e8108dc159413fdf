/* SPDX-License-Identifier: MIT */
/*
 * A fake daemon for the librasterd tests: the other end of a socketpair,
 * driven by the test itself. Events a call will wait for are written
 * before the call (the socket holds them), and the requests the library
 * wrote are read back and decoded with proto.
 */
#ifndef TESTS_CLIENT_PEER_H
#define TESTS_CLIENT_PEER_H

#include <errno.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include "proto.h"
#include "rasterd.h"

static inline struct proto_welcome peer_welcome(void)
{
	return (struct proto_welcome){
		.version = PROTO_VERSION, .width = 320, .height = 240,
		.format = PROTO_FORMAT_RGB565, .caps = PROTO_CAPS_LAYERS | PROTO_CAPS_SNAPSHOT,
		.max_message = PROTO_MAX_MESSAGE, .max_points = PROTO_MAX_POINTS,
		.max_contours = PROTO_MAX_CONTOURS, .max_clients = 16,
		.max_client_memory = 1u << 26,
	};
}

/* Write one message to the library; returns false if it did not all go. */
static inline bool peer_send(int fd, uint16_t op, uint16_t flags, const void *payload,
			     size_t len, const void *tail, size_t tail_len)
{
	static uint32_t buf[PROTO_MAX_MESSAGE / 4];
	size_t n = proto_encode(buf, sizeof(buf), op, flags, payload, len, tail, tail_len);

	return n && write(fd, buf, n) == (ssize_t)n;
}

/* Bytes the library has written and the peer not yet read. */
static inline int peer_pending(int fd)
{
	int n = -1;

	ioctl(fd, FIONREAD, &n);
	return n;
}

static inline bool read_all(int fd, void *buf, size_t n)
{
	uint8_t *p = buf;
	ssize_t r;

	while (n) {
		r = read(fd, p, n);
		if (r <= 0)
			return false;
		p += r;
		n -= (size_t)r;
	}
	return true;
}

/*
 * Read one request into buf (blocking) and decode it into r: the decode
 * result, or PROTO_ERR_COUNT when no whole message could be read.
 */
static inline enum proto_error peer_read(int fd, uint32_t *buf, size_t cap,
					 struct proto_request *r)
{
	struct proto_header h;
	const char *why;

	if (!read_all(fd, buf, sizeof(h)))
		return PROTO_ERR_COUNT;
	memcpy(&h, buf, sizeof(h));
	if (h.size < sizeof(h) || h.size > cap || !read_all(fd, (uint8_t *)buf + 8, h.size - 8))
		return PROTO_ERR_COUNT;
	return proto_decode_request(buf, h.size, r, &why);
}

/*
 * Connect a library connection to a fresh peer that answers HELLO with w.
 * Returns rd_connect_fd()'s result; *peer is the daemon's end (or -1).
 */
static inline int peer_connect(const struct proto_welcome *w, int *peer, struct rd_conn **conn)
{
	int sv[2];

	*peer = -1;
	if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) < 0)
		return -errno;
	if (w && !peer_send(sv[1], PROTO_WELCOME, 0, w, sizeof(*w), NULL, 0))
		return -EIO;
	*peer = sv[1];
	return rd_connect_fd(sv[0], conn);
}

/* Connect with the default WELCOME and consume the HELLO. */
static inline struct rd_conn *peer_start(int *peer)
{
	struct proto_welcome w = peer_welcome();
	struct proto_request r;
	struct rd_conn *c = NULL;
	uint32_t buf[4];

	if (peer_connect(&w, peer, &c) < 0)
		return NULL;
	if (peer_read(*peer, buf, sizeof(buf), &r) != PROTO_ERR_NONE || r.opcode != PROTO_HELLO) {
		rd_disconnect(c);
		return NULL;
	}
	return c;
}

/* A library connection and the peer that plays the daemon, with the last request it decoded. */
struct peer_fixture {
	int peer;
	struct rd_conn *c;
	struct proto_request r;
};

static inline bool fixture_start(struct peer_fixture *f)
{
	f->c = peer_start(&f->peer);
	return f->c != NULL;
}

static inline void fixture_stop(struct peer_fixture *f)
{
	rd_disconnect(f->c);
	close(f->peer);
}

/* Flush and decode the next request into buf (cap bytes); false unless it is valid and op. */
static inline bool fixture_next(struct peer_fixture *f, uint32_t *buf, size_t cap, uint16_t op)
{
	if (rd_flush(f->c) < 0)
		return false;
	return peer_read(f->peer, buf, cap, &f->r) == PROTO_ERR_NONE && f->r.opcode == op;
}

#endif
