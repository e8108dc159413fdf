// SPDX-License-Identifier: MIT
/*
 * librasterd connections against a fake daemon on a socketpair: the
 * handshake, batching (no write per command), flushing a full batch,
 * requests bigger than a batch, and sticky fatal errors.
 */
#include <fcntl.h>
#include <stdlib.h>
#include <sys/un.h>
#include <sys/wait.h>

#include "../check.h"
#include "client_peer.h"

#define LINE_BYTES 24	/* one LINE request on the wire */
#define BATCH (64 * 1024)	/* the send buffer's size, as documented in client.h */

static void test_handshake_sends_hello_and_keeps_welcome(void)
{
	struct proto_welcome w = peer_welcome();
	struct proto_request r;
	struct rd_conn *c = NULL;
	const struct rd_info *i;
	uint32_t buf[4];
	int peer;

	CHECK(peer_connect(&w, &peer, &c) == 0, "connects");
	CHECK(peer_read(peer, buf, sizeof(buf), &r) == PROTO_ERR_NONE, "a valid request");
	CHECK(r.opcode == PROTO_HELLO && r.u.hello.version == PROTO_VERSION, "HELLO version 1");
	i = rd_info(c);
	CHECK(i->width == 320 && i->height == 240 && i->format == RD_FORMAT_RGB565, "display");
	CHECK(i->caps == (RD_CAPS_LAYERS | RD_CAPS_SNAPSHOT), "caps");
	CHECK(i->max_points == PROTO_MAX_POINTS && i->max_client_memory == 1u << 26, "limits");
	CHECK(rd_last_request(c) == 1, "HELLO is request 1");
	CHECK(rd_fd(c) >= 0 && rd_fd(c) != peer, "fd");
	rd_disconnect(c);
	close(peer);
}

static void test_version_mismatch_fails(void)
{
	struct proto_welcome w = peer_welcome();
	struct proto_error_event e = { 1, PROTO_ERR_VERSION, 3 };
	struct rd_conn *c = NULL;
	int sv[2], peer;

	w.version = 2;
	CHECK(peer_connect(&w, &peer, &c) == -EPROTONOSUPPORT, "welcome of version 2");
	close(peer);
	socketpair(AF_UNIX, SOCK_STREAM, 0, sv);
	peer_send(sv[1], PROTO_ERROR, 0, &e, sizeof(e), "old", 3);
	CHECK(rd_connect_fd(sv[0], &c) == -EPROTONOSUPPORT, "HELLO refused");
	close(sv[1]);
}

static void test_handshake_failures(void)
{
	struct proto_presented p = { 1, 0, 0, 0 };
	struct rd_conn *c = NULL;
	int sv[2];

	socketpair(AF_UNIX, SOCK_STREAM, 0, sv);
	close(sv[1]);
	CHECK(rd_connect_fd(sv[0], &c) == -ECONNRESET, "peer gone before HELLO");
	socketpair(AF_UNIX, SOCK_STREAM, 0, sv);
	peer_send(sv[1], PROTO_PRESENTED, 0, &p, sizeof(p), NULL, 0);
	CHECK(rd_connect_fd(sv[0], &c) == -EPROTO, "an event before WELCOME");
	close(sv[1]);
	CHECK(rd_connect_fd(-1, &c) == -EBADF, "a bad fd");
}

static void test_commands_are_batched(void)
{
	struct proto_request r;
	uint32_t buf[8];
	int peer, n = 0;
	struct rd_conn *c = peer_start(&peer);

	CHECK(c != NULL, "connects");
	if (!c)
		return;
	for (int i = 0; i < 1000; i++)
		rd_line(c, (float)i, 0, 0, (float)i);
	CHECK(peer_pending(peer) == 0, "1000 lines wrote %d bytes", peer_pending(peer));
	CHECK(rd_last_request(c) == 1001, "requests %u", rd_last_request(c));
	CHECK(rd_flush(c) == 0, "flush");
	CHECK(peer_pending(peer) == 1000 * LINE_BYTES, "flushed %d bytes", peer_pending(peer));
	while (peer_pending(peer) > 0 && peer_read(peer, buf, sizeof(buf), &r) == PROTO_ERR_NONE) {
		CHECK(r.opcode == PROTO_LINE && r.u.line.a.x == (float)n && r.u.line.b.y == (float)n,
		      "line %d", n);
		n++;
	}
	CHECK(n == 1000, "%d lines decoded", n);
	rd_disconnect(c);
	close(peer);
}

static void test_full_batch_is_written(void)
{
	int peer, fit = BATCH / LINE_BYTES;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	for (int i = 0; i < fit; i++)
		rd_line(c, 0, 0, 1, 1);
	CHECK(peer_pending(peer) == 0, "a full batch is still held: %d", peer_pending(peer));
	rd_line(c, 0, 0, 1, 1);
	CHECK(peer_pending(peer) == fit * LINE_BYTES, "the batch went out: %d", peer_pending(peer));
	rd_disconnect(c);
	CHECK(peer_pending(peer) == (fit + 1) * LINE_BYTES, "disconnect flushes the rest");
	close(peer);
}

/* Child: read one request and exit 0 when it is a polyline of n points. */
static void read_polyline(int peer, uint32_t n)
{
	static uint32_t buf[PROTO_MAX_MESSAGE / 4];
	struct proto_request r;

	if (peer_read(peer, buf, sizeof(buf), &r) != PROTO_ERR_NONE)
		_exit(1);
	if (r.opcode != PROTO_POLYLINE || r.u.polyline.count != n)
		_exit(2);
	for (uint32_t i = 0; i < n; i++)
		if (proto_points_get(r.u.polyline.pts, proto_request_f64(&r), i).x != (float)i)
			_exit(3);
	_exit(0);
}

static void test_request_bigger_than_a_batch(void)
{
	uint32_t n = PROTO_MAX_POINTS;
	struct rd_point *pts = calloc(n, sizeof(*pts));
	int peer, status = -1;
	struct rd_conn *c = peer_start(&peer);
	pid_t pid;

	if (!c || !pts)
		return;
	for (uint32_t i = 0; i < n; i++)
		pts[i].x = (float)i;
	pid = fork();
	if (pid == 0)
		read_polyline(peer, n);
	CHECK(rd_polyline(c, pts, n, false) == 0, "512 KiB polyline queued");
	CHECK(rd_flush(c) == 0, "and written");
	waitpid(pid, &status, 0);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0, "peer got it whole: %d", status);
	free(pts);
	rd_disconnect(c);
	close(peer);
}

static void test_fatal_error_is_sticky(void)
{
	struct rd_error e;
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	close(peer);
	CHECK(rd_line(c, 0, 0, 1, 1) == 0, "queued before anyone noticed");
	CHECK(rd_flush(c) == -ECONNRESET, "flush meets the closed peer (no SIGPIPE)");
	CHECK(rd_line(c, 0, 0, 1, 1) == -ECONNRESET, "later calls fail alike");
	CHECK(rd_present(c) == -ECONNRESET, "present");
	CHECK(rd_sync(c, &e) == -ECONNRESET && e.request == 0 && e.message[0], "sync: %s", e.message);
	CHECK(rd_dispatch(c) == -ECONNRESET, "dispatch");
	CHECK(rd_snapshot(c, 0, 0, 1, 1, (uint32_t[1]){ 0 }) == -ECONNRESET, "snapshot");
	rd_disconnect(c);
}

static void test_protocol_violation_is_fatal(void)
{
	struct proto_header bad = { PROTO_PRESENTED, 0, 6 };
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	CHECK(write(peer, &bad, sizeof(bad)) == sizeof(bad), "write");
	CHECK(rd_dispatch(c) == -EPROTO, "size 6 breaks the frame");
	CHECK(rd_line(c, 0, 0, 1, 1) == -EPROTO, "sticky");
	rd_disconnect(c);
	close(peer);
}

static void test_peer_hangup_is_reported(void)
{
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	close(peer);
	CHECK(rd_dispatch(c) == -ECONNRESET, "hangup");
	rd_disconnect(c);
}

/* Child: accept one connection on the listening fd and welcome it. */
static void serve_one(int lfd)
{
	struct proto_welcome w = peer_welcome();
	struct proto_request r;
	uint32_t buf[4];
	int fd = accept(lfd, NULL, NULL);

	if (fd < 0 || peer_read(fd, buf, sizeof(buf), &r) != PROTO_ERR_NONE)
		_exit(1);
	w.width = 7;
	_exit(peer_send(fd, PROTO_WELCOME, 0, &w, sizeof(w), NULL, 0) ? 0 : 1);
}

static void test_connect_by_path(void)
{
	struct sockaddr_un a = { .sun_family = AF_UNIX };
	char path[200], longpath[200];
	struct rd_conn *c = NULL;
	int lfd, status = -1;
	pid_t pid;

	snprintf(path, sizeof(path), "/tmp/rd-test-%d.sock", (int)getpid());
	strcpy(a.sun_path, path);
	lfd = socket(AF_UNIX, SOCK_STREAM, 0);
	unlink(path);
	CHECK(bind(lfd, (struct sockaddr *)&a, sizeof(a)) == 0 && listen(lfd, 1) == 0, "listen");
	pid = fork();
	if (pid == 0)
		serve_one(lfd);
	setenv("RASTERD_SOCKET", path, 1);
	CHECK(rd_connect(NULL, &c) == 0, "connects through $RASTERD_SOCKET");
	CHECK(c && rd_info(c)->width == 7, "to our server");
	waitpid(pid, &status, 0);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0, "server saw HELLO");
	rd_disconnect(c);
	close(lfd);
	unlink(path);
	CHECK(rd_connect(path, &c) == -ENOENT, "no socket there any more");
	memset(longpath, 'x', sizeof(longpath) - 1);
	longpath[sizeof(longpath) - 1] = '\0';
	CHECK(rd_connect(longpath, &c) == -ENAMETOOLONG, "path too long");
	unsetenv("RASTERD_SOCKET");
}

static bool fd_open(int fd)
{
	return fcntl(fd, F_GETFD) >= 0;
}

static void test_descriptors_are_closed(void)
{
	struct proto_welcome w = peer_welcome();
	struct rd_conn *c = NULL;
	int sv[2], fd, peer;

	CHECK(peer_connect(&w, &peer, &c) == 0, "connects");
	fd = rd_fd(c);
	rd_disconnect(c);
	CHECK(!fd_open(fd), "rd_disconnect closes the socket");
	close(peer);
	socketpair(AF_UNIX, SOCK_STREAM, 0, sv);
	w.version = 9;
	peer_send(sv[1], PROTO_WELCOME, 0, &w, sizeof(w), NULL, 0);
	CHECK(rd_connect_fd(sv[0], &c) < 0 && !fd_open(sv[0]), "a failed handshake closes it too");
	close(sv[1]);
	rd_disconnect(NULL);
}

int main(void)
{
	RUN(test_handshake_sends_hello_and_keeps_welcome);
	RUN(test_version_mismatch_fails);
	RUN(test_handshake_failures);
	RUN(test_commands_are_batched);
	RUN(test_full_batch_is_written);
	RUN(test_request_bigger_than_a_batch);
	RUN(test_fatal_error_is_sticky);
	RUN(test_protocol_violation_is_fatal);
	RUN(test_peer_hangup_is_reported);
	RUN(test_connect_by_path);
	RUN(test_descriptors_are_closed);
	return check_done();
}
