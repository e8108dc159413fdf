/* SPDX-License-Identifier: MIT */
/*
 * A fake daemon for the librasterd tests: the other end of a socketpair,
 * driven by the test itself. Events a call will wait for are written
 * before the call (the socket holds them), and the requests the library
 * wrote are read back (with the descriptors passed along) and decoded with
 * proto.
 */
#ifndef TESTS_CLIENT_PEER_H
#define TESTS_CLIENT_PEER_H

#include <errno.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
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

/* Descriptors that came with the bytes read (SCM_RIGHTS), in order; those past v are closed. */
#define PEER_MAX_FDS 4
struct peer_fds {
	int v[PEER_MAX_FDS];
	int n;		/* received, kept or not */
	int with_header; /* of them, those that came with a message's header */
};

/* Take the descriptors of one recvmsg into fds (or close them when fds is NULL). */
static inline void take_fds(struct msghdr *m, struct peer_fds *fds)
{
	for (struct cmsghdr *h = CMSG_FIRSTHDR(m); h; h = CMSG_NXTHDR(m, h)) {
		size_t k = (h->cmsg_len - CMSG_LEN(0)) / sizeof(int);

		for (size_t i = 0; h->cmsg_level == SOL_SOCKET && h->cmsg_type == SCM_RIGHTS && i < k;
		     i++) {
			int got;

			memcpy(&got, CMSG_DATA(h) + i * sizeof(int), sizeof(int));
			if (fds && fds->n < PEER_MAX_FDS)
				fds->v[fds->n] = got;
			else
				close(got);
			if (fds)
				fds->n++;
		}
	}
}

/* Read n bytes, taking the descriptors that come with them into fds (NULL: closed). */
static inline bool recv_all(int fd, void *buf, size_t n, struct peer_fds *fds)
{
	union {
		struct cmsghdr h;
		char buf[CMSG_SPACE(PEER_MAX_FDS * sizeof(int))];
	} ctl;
	uint8_t *p = buf;
	ssize_t r;

	while (n) {
		struct iovec iov = {p, n};
		struct msghdr m = {.msg_iov = &iov, .msg_iovlen = 1, .msg_control = ctl.buf,
				   .msg_controllen = sizeof(ctl.buf)};

		r = recvmsg(fd, &m, MSG_CMSG_CLOEXEC);
		if (r <= 0)
			return false;
		take_fds(&m, fds);
		p += r;
		n -= (size_t)r;
	}
	return true;
}

static inline bool read_all(int fd, void *buf, size_t n)
{
	return recv_all(fd, buf, n, NULL);
}

/*
 * Read one request into buf (blocking) and decode it into r, taking the
 * descriptors that come with it into fds (NULL: closed): the decode
 * result, or PROTO_ERR_COUNT when no whole message could be read.
 */
static inline enum proto_error peer_read_fds(int fd, uint32_t *buf, size_t cap,
					     struct proto_request *r, struct peer_fds *fds)
{
	struct proto_header h;
	const char *why;
	int before = fds ? fds->n : 0;

	if (!recv_all(fd, buf, sizeof(h), fds))
		return PROTO_ERR_COUNT;
	if (fds)
		fds->with_header += fds->n - before;
	memcpy(&h, buf, sizeof(h));
	if (h.size < sizeof(h) || h.size > cap ||
	    !recv_all(fd, (uint8_t *)buf + 8, h.size - 8, fds))
		return PROTO_ERR_COUNT;
	return proto_decode_request(buf, h.size, r, &why);
}

static inline enum proto_error peer_read(int fd, uint32_t *buf, size_t cap,
					 struct proto_request *r)
{
	return peer_read_fds(fd, buf, cap, r, NULL);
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

/* Connect with WELCOME w and consume the HELLO. */
static inline struct rd_conn *peer_start_with(const struct proto_welcome *w, int *peer)
{
	struct proto_request r;
	struct rd_conn *c = NULL;
	uint32_t buf[4];

	if (peer_connect(w, peer, &c) < 0)
		return NULL;
	if (peer_read(*peer, buf, sizeof(buf), &r) != PROTO_ERR_NONE || r.opcode != PROTO_HELLO) {
		rd_disconnect(c);
		return NULL;
	}
	return c;
}

/* Connect with the default WELCOME and consume the HELLO. */
static inline struct rd_conn *peer_start(int *peer)
{
	struct proto_welcome w = peer_welcome();

	return peer_start_with(&w, peer);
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

/* The same with WELCOME w (a daemon's own limits, say). */
static inline bool fixture_start_with(struct peer_fixture *f, const struct proto_welcome *w)
{
	f->c = peer_start_with(w, &f->peer);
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
