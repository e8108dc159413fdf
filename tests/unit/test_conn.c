/* SPDX-License-Identifier: MIT */
/*
 * The daemon's transport (daemon/conn.h) over a socketpair: messages are
 * framed whatever pieces they arrive in, compaction moves only what it
 * should and keeps messages 4-byte aligned, an event queue over
 * CONN_OUT_MAX marks the connection dead, and ERROR texts (queued or sent
 * to a refused socket) are cut at PROTO_MAX_ERROR_TEXT bytes, never lost.
 * Passed descriptors go to the message they came with, in order; the
 * FIFO's bound stops reading rather than drop one; one that came with a
 * consumed message, a truncated control message's and those left at the
 * end are closed (a pipe's read end sees EOF once the test closes its own
 * write end: no copy is left open).
 */
#include <fcntl.h>
#include <stdint.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include "conn.h"
#include "daemon_peer.h"
#include "log.h"
#include "../check.h"

struct pair {
	struct conn *c;
	int peer;
};

static int pair_open(struct pair *p)
{
	int sv[2];

	if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, sv) < 0)
		return -1;
	p->peer = sv[1];
	p->c = conn_create(sv[0]);
	return p->c ? 0 : -1;
}

static void pair_close(struct pair *p)
{
	conn_destroy(p->c);
	close(p->peer);
}

/* A SYNC request with token t, as a client would write it: its size. */
static size_t sync_request(uint8_t *buf, uint32_t t)
{
	struct proto_sync s = {t};

	return proto_encode(buf, 64, PROTO_SYNC, 0, &s, sizeof(s), NULL, 0);
}

/* A POLYLINE of n points: its size. */
static size_t polyline_request(uint8_t *buf, size_t cap, uint32_t n)
{
	struct proto_point pts[64] = {{0}};
	uint32_t count = n;

	return proto_encode(buf, cap, PROTO_POLYLINE, 0, &count, sizeof(count), pts,
			    n * sizeof(pts[0]));
}

/* Write bytes to the connection and let it read them all. */
static void deliver(struct pair *p, const void *bytes, size_t len)
{
	if (write(p->peer, bytes, len) != (ssize_t)len)
		CHECK(0, "write of %zu bytes", len);
	conn_read(p->c);
}

/* The token of the SYNC at the input's head, -1 when none is complete. */
static int64_t next_sync(struct conn *c)
{
	struct proto_header h;
	struct proto_request req;
	const char *why;

	if (!conn_next(c, &h))
		return -1;
	if (proto_decode_request(c->in + c->in_pos, h.size, &req, &why) != PROTO_ERR_NONE ||
	    req.opcode != PROTO_SYNC)
		return -2;
	conn_consume(c, h.size);
	return req.u.sync.token;
}

static void messages_are_framed_across_partial_reads(void)
{
	uint8_t a[64], b[64], both[128];
	size_t na = sync_request(a, 7), nb = sync_request(b, 8);
	struct pair p;

	if (pair_open(&p) < 0) {
		CHECK(0, "setup");
		return;
	}
	memcpy(both, a, na);
	memcpy(both + na, b, nb);
	deliver(&p, both, 5); /* not even a header */
	CHECK(next_sync(p.c) == -1 && !p.c->dead, "a message framed from 5 bytes");
	deliver(&p, both + 5, na - 5 + 3); /* the first and 3 bytes of the second */
	CHECK(next_sync(p.c) == 7, "first message not framed when complete");
	CHECK(next_sync(p.c) == -1, "second message framed from 3 bytes");
	for (size_t i = na + 3; i < na + nb; i++)
		deliver(&p, both + i, 1);
	CHECK(next_sync(p.c) == 8, "second message not framed byte by byte");
	CHECK(next_sync(p.c) == -1 && p.c->in_pos == p.c->in_len, "input left over");
	pair_close(&p);
}

static void a_broken_header_marks_the_connection_dead(void)
{
	struct proto_header h = {PROTO_SYNC, 0, 6}; /* not a multiple of 4, below a header */
	struct proto_header out;
	struct pair p;

	if (pair_open(&p) < 0) {
		CHECK(0, "setup");
		return;
	}
	deliver(&p, &h, sizeof(h));
	CHECK(!conn_next(p.c, &out) && p.c->dead, "a 6-byte message accepted");
	pair_close(&p);
}

static void compaction_moves_little_and_keeps_alignment(void)
{
	static uint8_t msg[4096];
	size_t big = polyline_request(msg, sizeof(msg), 63), small;
	uint8_t s[64];
	struct pair p;

	if (pair_open(&p) < 0) {
		CHECK(0, "setup");
		return;
	}
	small = sync_request(s, 1);
	/* One small message consumed, a big one and half a SYNC after it: nothing moves. */
	deliver(&p, s, small);
	deliver(&p, msg, big);
	deliver(&p, s, small / 2);
	CHECK(next_sync(p.c) == 1, "setup: first SYNC");
	conn_compact(p.c);
	CHECK(p.c->in_pos == small, "compaction moved %zu bytes to win %zu",
	      p.c->in_len - p.c->in_pos, small);
	/* The big one consumed too: more consumed than left, so the rest moves to the start. */
	struct proto_header h;
	CHECK(conn_next(p.c, &h) && h.size == big, "big message not framed");
	conn_consume(p.c, h.size);
	conn_compact(p.c);
	CHECK(p.c->in_pos == 0 && p.c->in_len == small / 2, "not compacted: pos %zu, len %zu",
	      p.c->in_pos, p.c->in_len);
	CHECK(((uintptr_t)(p.c->in + p.c->in_pos) & 3) == 0, "message start not 4-byte aligned");
	deliver(&p, s + small / 2, small - small / 2);
	CHECK(next_sync(p.c) == 1, "the SYNC cut by the compaction not framed");
	pair_close(&p);
}

static void a_message_that_cannot_complete_in_place_is_moved(void)
{
	uint8_t msg[64] = {0};
	size_t small = sync_request(msg, 3);
	struct proto_header h = {PROTO_POLYLINE, 0, CONN_IN_SIZE};
	struct pair p;

	if (pair_open(&p) < 0) {
		CHECK(0, "setup");
		return;
	}
	/* A SYNC, then the start of a largest message: 24 bytes of it. */
	memcpy(msg + small, &h, sizeof(h));
	deliver(&p, msg, small + 24);
	CHECK(next_sync(p.c) == 3, "setup: SYNC");
	conn_compact(p.c);
	CHECK(p.c->in_pos == 0 && p.c->in_len == 24,
	      "a largest message left where it cannot complete: pos %zu", p.c->in_pos);
	pair_close(&p);
}

static void an_event_queue_over_its_bound_marks_dead(void)
{
	static uint32_t pixels[16384]; /* 64 KiB */
	struct proto_snapshot_data d = {0, 0, 16384, 1, 16384, 1};
	struct pair p;
	int sent = 0;

	if (pair_open(&p) < 0) {
		CHECK(0, "setup");
		return;
	}
	while (!p.c->dead && sent < 100) {
		conn_send(p.c, PROTO_SNAPSHOT_DATA, 0, &d, sizeof(d), pixels, sizeof(pixels));
		sent++;
		CHECK(p.c->out_len <= CONN_OUT_MAX && p.c->out_cap <= CONN_OUT_MAX,
		      "queue at %zu bytes, room %zu", p.c->out_len, p.c->out_cap);
	}
	CHECK(p.c->dead, "not dead after %d events of 64 KiB", sent);
	CHECK(sent == (int)(CONN_OUT_MAX / proto_message_size(sizeof(d), sizeof(pixels))) + 1,
	      "dead after %d events", sent);
	pair_close(&p);
}

static void long_text(char *text, size_t len)
{
	for (size_t i = 0; i < len; i++)
		text[i] = (char)('a' + i % 26);
	text[len] = 0;
}

static void error_text_is_cut_at_the_protocol_limit(void)
{
	static uint8_t buf[4096] __attribute__((aligned(4)));
	char text[PROTO_MAX_ERROR_TEXT + 100];
	struct proto_event ev;
	struct pair p;

	long_text(text, sizeof(text) - 1);
	if (pair_open(&p) < 0) {
		CHECK(0, "setup");
		return;
	}
	conn_send_error(p.c, 5, PROTO_ERR_BAD_VALUE, text);
	conn_flush(p.c);
	CHECK(peer_event(p.peer, buf, sizeof(buf), &ev) && ev.opcode == PROTO_ERROR, "no ERROR");
	CHECK(ev.u.error.e.request == 5 && ev.u.error.e.code == PROTO_ERR_BAD_VALUE, "fields");
	CHECK(ev.u.error.e.len == PROTO_MAX_ERROR_TEXT &&
		      memcmp(ev.u.error.text, text, PROTO_MAX_ERROR_TEXT) == 0,
	      "text of %u bytes", ev.u.error.e.len);
	pair_close(&p);
}

static void a_refusal_carries_the_longest_text_whole(void)
{
	static uint8_t buf[4096] __attribute__((aligned(4)));
	char text[PROTO_MAX_ERROR_TEXT + 1];
	struct proto_event ev;
	int sv[2];

	long_text(text, PROTO_MAX_ERROR_TEXT);
	CHECK(CONN_ERROR_MAX >=
		      proto_message_size(sizeof(struct proto_error_event), PROTO_MAX_ERROR_TEXT),
	      "CONN_ERROR_MAX too small for the longest ERROR");
	CHECK(socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK, 0, sv) == 0, "setup");
	conn_refuse(sv[0], PROTO_ERR_LIMIT, text);
	CHECK(peer_event(sv[1], buf, sizeof(buf), &ev) && ev.opcode == PROTO_ERROR,
	      "the refused socket got no ERROR");
	CHECK(ev.u.error.e.request == 0 && ev.u.error.e.code == PROTO_ERR_LIMIT, "fields");
	CHECK(ev.u.error.e.len == PROTO_MAX_ERROR_TEXT &&
		      memcmp(ev.u.error.text, text, PROTO_MAX_ERROR_TEXT) == 0,
	      "text of %u bytes", ev.u.error.e.len);
	CHECK(recv(sv[1], buf, sizeof(buf), 0) == 0, "refused socket not closed");
	close(sv[1]);
}

/* Send bytes with n descriptors in one sendmsg(), then let the connection read once. */
static void deliver_fds(struct pair *p, const void *bytes, size_t len, const int *fds, int n)
{
	union {
		struct cmsghdr h;
		char buf[CMSG_SPACE(8 * sizeof(int))];
	} ctl;
	struct iovec iov = {(void *)bytes, len};
	struct msghdr m = {.msg_iov = &iov, .msg_iovlen = 1};
	struct cmsghdr *h;

	memset(&ctl, 0, sizeof(ctl));
	m.msg_control = ctl.buf;
	m.msg_controllen = CMSG_SPACE((size_t)n * sizeof(int));
	h = CMSG_FIRSTHDR(&m);
	h->cmsg_level = SOL_SOCKET;
	h->cmsg_type = SCM_RIGHTS;
	h->cmsg_len = CMSG_LEN((size_t)n * sizeof(int));
	memcpy(CMSG_DATA(h), fds, (size_t)n * sizeof(int));
	CHECK(sendmsg(p->peer, &m, 0) == (ssize_t)len, "sendmsg");
	conn_read(p->c);
}

/* A pipe whose read end does not block. */
static void pipe_of(int fds[2])
{
	CHECK(pipe2(fds, O_NONBLOCK | O_CLOEXEC) == 0, "pipe");
}

/*
 * Close the test's write end of pipe p: true when that was the last one
 * (the read end sees EOF), so no copy of it is open anywhere else.
 */
static bool last_writer_closed(int p[2])
{
	char b;
	bool eof;

	close(p[1]);
	eof = read(p[0], &b, 1) == 0;
	close(p[0]);
	return eof;
}

/* Whether fds a and b are the same open file. */
static bool same_file(int a, int b)
{
	struct stat x, y;

	return fstat(a, &x) == 0 && fstat(b, &y) == 0 && x.st_ino == y.st_ino &&
	       x.st_dev == y.st_dev;
}

static void each_message_takes_the_descriptor_it_came_with(void)
{
	uint8_t msgs[6][64];
	size_t n = sync_request(msgs[0], 0);
	int pipes[6][2];
	struct proto_header h;
	struct pair p;

	if (pair_open(&p) < 0) {
		CHECK(0, "setup");
		return;
	}
	for (int i = 0; i < 6; i++) {
		sync_request(msgs[i], (uint32_t)i);
		pipe_of(pipes[i]);
		deliver_fds(&p, msgs[i], n, &pipes[i][1], 1);
	}
	/* a read stops after the data that brings descriptors: four reads, then the bound */
	CHECK(p.c->nfds == CONN_MAX_FDS && p.c->in_len == CONN_MAX_FDS * n,
	      "%u descriptors and %zu bytes read", p.c->nfds, p.c->in_len);
	CHECK(!(conn_wanted_events(p.c) & EPOLLIN), "reading while the FIFO is full");
	conn_read(p.c);
	CHECK(p.c->in_len == CONN_MAX_FDS * n, "read past the FIFO's bound");
	for (int i = 0; i < 6; i++) {
		int fd;

		if (!conn_next(p.c, &h)) {
			conn_read(p.c);
			CHECK(conn_next(p.c, &h), "message %d not read once the FIFO had room", i);
		}
		fd = conn_take_fd(p.c, h.size);
		CHECK(fd >= 0 && same_file(fd, pipes[i][1]), "message %d took descriptor %d", i, fd);
		CHECK(conn_take_fd(p.c, h.size) < 0, "message %d took a second one", i);
		conn_consume(p.c, h.size);
		close(fd);
		CHECK(last_writer_closed(pipes[i]), "pipe %d still open elsewhere", i);
	}
	pair_close(&p);
}

static void descriptors_no_message_takes_are_closed(void)
{
	uint8_t msg[64];
	size_t n = sync_request(msg, 1);
	int a[2], b[2], many[2], five[5];
	struct proto_header h;
	struct pair p;

	if (pair_open(&p) < 0) {
		CHECK(0, "setup");
		return;
	}
	pipe_of(a);
	pipe_of(b);
	pipe_of(many);
	/* with a SYNC, consumed: closed, and not the next message's */
	deliver_fds(&p, msg, n, &a[1], 1);
	deliver(&p, msg, n);
	CHECK(conn_next(p.c, &h), "first SYNC");
	conn_consume(p.c, h.size);
	CHECK(conn_next(p.c, &h) && conn_take_fd(p.c, h.size) < 0,
	      "a later message took the first one's descriptor");
	conn_consume(p.c, h.size);
	CHECK(last_writer_closed(a), "a consumed message's descriptor left open");
	/* more than CONN_MAX_FDS in one message: the control message is cut, all closed */
	for (int i = 0; i < 5; i++)
		five[i] = many[1];
	deliver_fds(&p, msg, n, five, 5);
	CHECK(p.c->nfds == 0, "%u of a truncated control message kept", p.c->nfds);
	CHECK(last_writer_closed(many), "a truncated control message's descriptor left open");
	/* still queued when the connection goes */
	deliver_fds(&p, msg, n, &b[1], 1);
	CHECK(p.c->nfds == 1, "the last one not queued");
	pair_close(&p);
	CHECK(last_writer_closed(b), "a queued descriptor left open by conn_destroy");
}

int main(void)
{
	log_set_level(LOG_LEVEL_ERROR);
	RUN(messages_are_framed_across_partial_reads);
	RUN(a_broken_header_marks_the_connection_dead);
	RUN(compaction_moves_little_and_keeps_alignment);
	RUN(a_message_that_cannot_complete_in_place_is_moved);
	RUN(an_event_queue_over_its_bound_marks_dead);
	RUN(error_text_is_cut_at_the_protocol_limit);
	RUN(a_refusal_carries_the_longest_text_whole);
	RUN(each_message_takes_the_descriptor_it_came_with);
	RUN(descriptors_no_message_takes_are_closed);
	return check_done();
}
