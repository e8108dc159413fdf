/* SPDX-License-Identifier: MIT */
/*
 * The daemon under misbehaving clients: one SIGKILLed in the middle of a
 * frame and of a message, one that never reads its events, too many
 * clients, an oversized layer; and its clean exit on SIGTERM.
 */
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "harness.h"

#define W 120
#define H 90

static struct daemon d;

/* Poll the front page until every pixel is xrgb: true when it got there in time. */
static bool front_becomes(uint32_t xrgb)
{
	for (int i = 0; i < HARNESS_TIMEOUT_MS / 10; i++) {
		struct front f;
		bool all = front_read(&d, &f) == 0;

		for (int p = 0; all && p < W * H; p++)
			all = f.xrgb[p] == xrgb;
		front_free(&f);
		if (all)
			return true;
		usleep(10000);
	}
	return false;
}

/* The child: show red, draw green without presenting, send half a polygon, then wait to die. */
static void doomed_client(int ready_fd)
{
	struct client *c = client_open(&d);
	uint8_t *half = calloc(1, 200000);
	struct proto_header h = {PROTO_POLYGON, 0, 400000};

	if (!c || !half)
		_exit(1);
	client_layer(c, 0, 0, 0, 0, 5, true);
	client_clear(c, 0xffff0000);
	if (!client_present_wait(c))
		_exit(1);
	client_clear(c, 0xff00ff00);
	memcpy(half, &h, sizeof(h));
	client_send_raw(c, half, 200000);
	if (write(ready_fd, "r", 1) != 1)
		_exit(1);
	pause();
	_exit(0);
}

static void client_killed_mid_frame_leaves_display_consistent(void)
{
	struct client *other = client_open(&d);
	int pipefd[2];
	char byte;
	pid_t pid;

	CHECK(other && pipe(pipefd) == 0, "setup");
	if (!other)
		return;
	client_clear(other, 0xff0000ff);
	CHECK(client_present_wait(other) > 0, "other client present");
	pid = fork();
	if (pid == 0)
		doomed_client(pipefd[1]);
	CHECK(read(pipefd[0], &byte, 1) == 1, "child did not get ready");
	CHECK(front_all(&d, 0xff0000, (size_t)W * H),
	      "the killed client's presented red frame is not shown");
	kill(pid, SIGKILL);
	waitpid(pid, NULL, 0);
	CHECK(front_becomes(0x0000ff), "display did not return to the other client's blue");
	client_clear(other, 0xff00ffff);
	CHECK(client_present_wait(other) > 0, "other client stuck after the kill");
	CHECK(front_all(&d, 0x00ffff, (size_t)W * H), "other client's new frame not shown");
	close(pipefd[0]);
	close(pipefd[1]);
	client_close(other);
}

/* A client that does not read must neither stall others nor grow the daemon without bound. */
static void client_that_never_reads(void)
{
	struct client *lazy = client_open(&d), *busy = client_open(&d);
	struct proto_sync s = {1};
	struct proto_event ev;
	int events = 0, ret;

	CHECK(lazy && busy, "setup");
	if (!lazy || !busy)
		goto out;
	for (int i = 0; i < 2000; i++)
		client_send(lazy, PROTO_SYNC, 0, &s, sizeof(s), NULL, 0);
	for (int i = 0; i < 10; i++)
		CHECK(client_present_wait(busy) == (uint32_t)i + 1, "busy client frame %d", i + 1);
	/* Now flood: its event queue overflows and the daemon lets it go. */
	for (int i = 0; i < 200000; i++) {
		if (!client_send(lazy, PROTO_SYNC, 0, &s, sizeof(s), NULL, 0))
			break;
	}
	while ((ret = client_next_event(lazy, &ev, HARNESS_TIMEOUT_MS)) == 1)
		events++;
	CHECK(ret == 0, "flooding client not disconnected (ret %d after %d events)", ret, events);
	CHECK(events < 200000, "all %d events delivered: the queue is unbounded", events);
	CHECK(client_sync(busy) == 0, "busy client broken by the flood");
out:
	client_close(lazy);
	client_close(busy);
}

static void oversized_layer_is_refused(void)
{
	struct client *c = client_open(&d);
	struct proto_event ev;
	uint32_t n;

	CHECK(c, "setup");
	if (!c)
		return;
	n = client_layer(c, 0, 0, 16000, 16000, 0, true);
	CHECK(client_next_event(c, &ev, HARNESS_TIMEOUT_MS) == 1 && ev.opcode == PROTO_ERROR &&
		      ev.u.error.e.request == n && ev.u.error.e.code == PROTO_ERR_LIMIT,
	      "no LIMIT error for a 16000x16000 layer");
	CHECK(client_sync(c) == 0, "connection unusable after the refusal");
	client_close(c);
}

static void too_many_clients_are_refused(void)
{
	struct client *c[5] = {0};
	struct client *extra;
	struct proto_event ev;

	/* The daemon was started with --max-clients 4. */
	for (int i = 0; i < 4; i++) {
		c[i] = client_open(&d);
		CHECK(c[i], "client %d of 4 refused", i + 1);
	}
	extra = client_connect(&d);
	CHECK(extra, "connect");
	if (extra) {
		CHECK(client_next_event(extra, &ev, HARNESS_TIMEOUT_MS) == 1 &&
			      ev.opcode == PROTO_ERROR && ev.u.error.e.code == PROTO_ERR_LIMIT,
		      "fifth client not told why");
		CHECK(client_next_event(extra, &ev, HARNESS_TIMEOUT_MS) == 0,
		      "fifth client not closed");
	}
	client_close(extra);
	for (int i = 0; i < 4; i++)
		client_close(c[i]);
}

static void sigterm_exits_zero_and_removes_socket(void)
{
	struct client *c = client_open(&d);

	/* The clients closed just before leave their slots once reaped (slow under valgrind). */
	for (int i = 0; i < 100 && !c; i++) {
		usleep(20000);
		c = client_open(&d);
	}
	CHECK(c, "setup");
	CHECK(daemon_signal_wait(&d, SIGTERM) == 0, "exit status not 0");
	CHECK(access(d.socket, F_OK) != 0, "socket file left behind");
	client_close(c);
}

int main(void)
{
	const char *extra[] = {"--max-clients", "4", NULL};

	if (daemon_start(&d, "120x90", extra) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(client_killed_mid_frame_leaves_display_consistent);
	RUN(client_that_never_reads);
	RUN(oversized_layer_is_refused);
	RUN(too_many_clients_are_refused);
	RUN(sigterm_exits_zero_and_removes_socket);
	daemon_cleanup(&d);
	return check_done();
}
