// SPDX-License-Identifier: MIT
/*
 * librasterd events from a fake daemon: refusals reported by rd_sync with
 * their request numbers, PRESENTED and waiting for frames, events split
 * across reads, snapshots assembled from bands, and events that break the
 * protocol.
 */
#include <stdlib.h>
#include <sys/wait.h>

#include "../check.h"
#include "client_peer.h"

static void send_error(int peer, uint32_t request, uint32_t code, const char *text)
{
	struct proto_error_event e = { request, code, (uint32_t)strlen(text) };

	peer_send(peer, PROTO_ERROR, 0, &e, sizeof(e), text, e.len);
}

static void send_sync_done(int peer, uint32_t token)
{
	struct proto_sync_done s = { token };

	peer_send(peer, PROTO_SYNC_DONE, 0, &s, sizeof(s), NULL, 0);
}

static void send_presented(int peer, uint32_t frame, uint64_t time_ns)
{
	struct proto_presented p = { frame, 0, frame + 100, time_ns };

	peer_send(peer, PROTO_PRESENTED, 0, &p, sizeof(p), NULL, 0);
}

static void test_sync_without_refusals(void)
{
	struct proto_request r;
	struct rd_error e;
	uint32_t buf[8];
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	rd_line(c, 0, 0, 1, 1);
	send_sync_done(peer, 3);	/* SYNC will be request 3 */
	CHECK(rd_sync(c, &e) == 0, "no refusal");
	CHECK(peer_read(peer, buf, sizeof(buf), &r) == PROTO_ERR_NONE && r.opcode == PROTO_LINE, "line");
	CHECK(peer_read(peer, buf, sizeof(buf), &r) == PROTO_ERR_NONE && r.opcode == PROTO_SYNC &&
	      r.u.sync.token == 3, "sync token is its request number");
	rd_disconnect(c);
	close(peer);
}

static void test_sync_reports_the_first_refusal(void)
{
	struct rd_error e;
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	rd_set_color(c, 1);			/* 2 */
	rd_set_stroke(c, -1, 0, 0, 4);		/* 3 */
	rd_set_aa(c, 77, 0);			/* 4 */
	send_error(peer, 3, PROTO_ERR_BAD_VALUE, "stroke width must be >= 0");
	send_error(peer, 4, PROTO_ERR_BAD_VALUE, "unknown antialiasing mode");
	send_sync_done(peer, 5);
	CHECK(rd_sync(c, &e) == -EINVAL, "bad value is -EINVAL");
	CHECK(e.request == 3 && e.code == RD_REFUSED_VALUE, "request %u code %u", e.request, e.code);
	CHECK(!strcmp(e.message, "stroke width must be >= 0"), "message '%s'", e.message);
	send_sync_done(peer, 6);
	CHECK(rd_sync(c, NULL) == 0, "the second refusal was before the first sync");
	rd_line(c, 0, 0, 0, 0);		/* 7 */
	send_error(peer, 7, PROTO_ERR_LIMIT, "");
	send_sync_done(peer, 8);
	CHECK(rd_sync(c, &e) == -E2BIG && e.request == 7 && e.message[0] == '\0', "limit, no text");
	rd_disconnect(c);
	close(peer);
}

static void test_refusal_codes_map_to_errno(void)
{
	static const struct {
		uint32_t code;
		int err;
	} map[] = {
		{ PROTO_ERR_BAD_OPCODE, -EOPNOTSUPP }, { PROTO_ERR_BAD_SIZE, -EMSGSIZE },
		{ PROTO_ERR_BAD_VALUE, -EINVAL }, { PROTO_ERR_LIMIT, -E2BIG },
		{ PROTO_ERR_VERSION, -EPROTONOSUPPORT }, { PROTO_ERR_STATE, -EBADFD },
		{ PROTO_ERR_NO_MEMORY, -ENOMEM }, { 999, -EIO },
	};
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	for (size_t i = 0; i < sizeof(map) / sizeof(map[0]); i++) {
		uint32_t req = rd_last_request(c) + 1;

		rd_clear(c, 0);
		send_error(peer, req, map[i].code, "x");
		send_sync_done(peer, req + 1);
		CHECK(rd_sync(c, NULL) == map[i].err, "code %u", map[i].code);
	}
	rd_disconnect(c);
	close(peer);
}

static void test_error_for_an_unsent_request_is_fatal(void)
{
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	send_error(peer, 2, PROTO_ERR_BAD_VALUE, "from the future");
	CHECK(rd_dispatch(c) == -EPROTO, "request 2 was never sent");
	CHECK(rd_sync(c, NULL) == -EPROTO, "and it stays broken");
	rd_disconnect(c);
	close(peer);
}

/* A daemon that answers and hangs up: the answer still counts. */
static void test_answer_before_hangup(void)
{
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	send_sync_done(peer, 2);
	close(peer);
	CHECK(rd_sync(c, NULL) == 0, "SYNC_DONE read after the hangup");
	CHECK(rd_line(c, 0, 0, 1, 1) == -ECONNRESET, "then the connection is gone");
	rd_disconnect(c);
}

static void test_presented_and_waiting(void)
{
	uint64_t t = 0;
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	CHECK(rd_dispatch(c) == 0, "nothing waiting");
	CHECK(rd_presented(c, &t) == 0, "nothing presented yet");
	CHECK(rd_wait_presented(c, 1, 0) == -EINVAL, "frame 1 not presented");
	rd_present(c);
	rd_present(c);
	CHECK(rd_wait_presented(c, 2, 20) == -ETIMEDOUT, "no PRESENTED yet");
	send_presented(peer, 1, 1000);
	CHECK(rd_dispatch(c) == 1 && rd_presented(c, &t) == 1 && t == 1000, "frame 1 at 1000");
	send_presented(peer, 2, 2000);
	CHECK(rd_wait_presented(c, 2, -1) == 0 && rd_presented(c, &t) == 2 && t == 2000, "frame 2");
	CHECK(rd_wait_presented(c, 1, 0) == 0, "frame 1 is long shown");
	send_presented(peer, 1, 3000);	/* late and out of order */
	CHECK(rd_dispatch(c) == 1 && rd_presented(c, NULL) == 2, "the newest frame stays");
	send_presented(peer, 3, 4000);
	CHECK(rd_dispatch(c) == -EPROTO, "frame 3 was never presented");
	rd_disconnect(c);
	close(peer);
}

static void test_present_takes_waiting_events(void)
{
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	CHECK(rd_present(c) == 1, "frame 1");
	send_presented(peer, 1, 10);
	CHECK(rd_present(c) == 2, "frame 2");
	CHECK(rd_presented(c, NULL) == 1, "PRESENTED 1 taken without rd_dispatch");
	rd_disconnect(c);
	close(peer);
}

static void test_refused_connection(void)
{
	struct proto_error_event e = { 0, PROTO_ERR_LIMIT, 4 };
	struct rd_conn *c = NULL;
	int sv[2];

	socketpair(AF_UNIX, SOCK_STREAM, 0, sv);
	peer_send(sv[1], PROTO_ERROR, 0, &e, sizeof(e), "full", 4);
	close(sv[1]);
	CHECK(rd_connect_fd(sv[0], &c) == -EUSERS, "too many clients");
}

static void test_user_not_admitted(void)
{
	struct proto_error_event e = { 0, PROTO_ERR_STATE, 8 };
	struct rd_conn *c = NULL;
	int sv[2];

	socketpair(AF_UNIX, SOCK_STREAM, 0, sv);
	peer_send(sv[1], PROTO_ERROR, 0, &e, sizeof(e), "not you.", 8);
	close(sv[1]);
	CHECK(rd_connect_fd(sv[0], &c) == -EACCES, "a user the daemon does not admit");
}

static void test_event_split_across_reads(void)
{
	uint32_t buf[16];
	struct proto_presented p = { 1, 0, 5, 6 };
	size_t n = proto_encode(buf, sizeof(buf), PROTO_PRESENTED, 0, &p, sizeof(p), NULL, 0);
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	rd_present(c);
	for (size_t k = 0; k < n; k++) {
		CHECK(write(peer, (uint8_t *)buf + k, 1) == 1, "write");
		CHECK(rd_dispatch(c) == (k + 1 == n), "byte %zu", k);
	}
	CHECK(rd_presented(c, NULL) == 1, "whole event taken");
	rd_disconnect(c);
	close(peer);
}

/* A band at output (x, y) of w x h pixels numbered from first. */
static void send_band(int peer, uint32_t x, uint32_t y, uint32_t w, uint32_t h, uint32_t tw,
		      uint32_t th, bool last, uint32_t first)
{
	struct proto_snapshot_data d = { x, y, w, h, tw, th };
	uint32_t *px = malloc((size_t)w * h * 4 + 4);

	for (size_t i = 0; i < (size_t)w * h; i++)
		px[i] = (first + (uint32_t)i) & 0x00ffffff;
	peer_send(peer, PROTO_SNAPSHOT_DATA, last ? PROTO_SNAPSHOT_LAST : 0, &d, sizeof(d),
		  px, (size_t)w * h * 4);
	free(px);
}

static void test_snapshot_gathers_bands(void)
{
	uint32_t px[12], buf[8];
	struct proto_request r;
	bool ordered = true;
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	send_band(peer, 1, 2, 3, 2, 3, 4, false, 0);
	send_band(peer, 1, 4, 3, 1, 3, 4, false, 6);
	send_band(peer, 1, 5, 3, 1, 3, 4, true, 9);
	CHECK(rd_snapshot(c, 1, 2, 3, 4, px) == 0, "snapshot 3x4");
	for (uint32_t i = 0; i < 12; i++)
		ordered = ordered && px[i] == (0xff000000u | i);
	CHECK(ordered, "rows in order, opaque");
	CHECK(peer_read(peer, buf, sizeof(buf), &r) == PROTO_ERR_NONE && r.opcode == PROTO_SNAPSHOT &&
	      r.u.snapshot.x == 1 && r.u.snapshot.y == 2 && r.u.snapshot.w == 3 &&
	      r.u.snapshot.h == 4, "request");
	CHECK(rd_snapshot(c, 0, 0, 0, 5, px) == -EINVAL, "h without w");
	rd_disconnect(c);
	close(peer);
}

/* Child: answer one snapshot of the whole 320x240 display in 60-row bands. */
static void serve_whole_snapshot(int peer)
{
	static uint32_t buf[PROTO_MAX_MESSAGE / 4];
	struct proto_request r;

	if (peer_read(peer, buf, sizeof(buf), &r) != PROTO_ERR_NONE || r.opcode != PROTO_SNAPSHOT)
		_exit(1);
	for (uint32_t y = 0; y < 240; y += 60)
		send_band(peer, 0, y, 320, 60, 320, 240, y == 180, y * 320);
	_exit(0);
}

static void test_snapshot_of_the_whole_display(void)
{
	uint32_t *px = malloc(320 * 240 * sizeof(*px));
	int peer, status = -1;
	struct rd_conn *c = peer_start(&peer);
	bool ok = true;
	pid_t pid;

	if (!c || !px)
		return;
	pid = fork();
	if (pid == 0)
		serve_whole_snapshot(peer);
	CHECK(rd_snapshot(c, 0, 0, 0, 0, px) == 0, "76800 pixels in 77 KiB bands");
	waitpid(pid, &status, 0);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0, "peer: %d", status);
	for (uint32_t i = 0; i < 320 * 240; i++)
		ok = ok && px[i] == (0xff000000u | i);
	CHECK(ok, "every pixel where it belongs");
	free(px);
	rd_disconnect(c);
	close(peer);
}

/* A rectangle over the display's top-left corner comes back clipped. */
static void test_snapshot_clipped_by_the_display(void)
{
	uint32_t px[12];
	int peer;
	struct rd_conn *c = peer_start(&peer);
	bool ok = true;

	if (!c)
		return;
	for (int i = 0; i < 12; i++)
		px[i] = 0x12345678;
	/* 4 x 3 at (-1, -1): the display holds 3 x 2 of it at (0, 0) */
	send_band(peer, 0, 0, 3, 2, 3, 2, true, 1);
	CHECK(rd_snapshot(c, -1, -1, 4, 3, px) == 0, "clipped snapshot");
	for (int y = 0; y < 3; y++)
		for (int x = 0; x < 4; x++)
			ok = ok && px[y * 4 + x] == (x && y ? 0xff000000u | (uint32_t)((y - 1) * 3 + x) :
						       0xff000000u);
	CHECK(ok, "inside where it belongs, black outside");
	rd_disconnect(c);
	close(peer);
}

static void test_snapshot_refused(void)
{
	uint32_t px[4];
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	send_error(peer, 2, PROTO_ERR_BAD_VALUE, "outside the display");
	CHECK(rd_snapshot(c, 1000, 0, 2, 2, px) == -EINVAL, "refusal returned directly");
	send_sync_done(peer, 3);
	CHECK(rd_sync(c, NULL) == 0, "and not again by sync");
	rd_disconnect(c);
	close(peer);
}

static void test_bad_snapshot_bands_are_fatal(void)
{
	uint32_t px[16];
	int peer;
	struct rd_conn *c = peer_start(&peer);

	if (!c)
		return;
	send_band(peer, 0, 0, 2, 2, 2, 2, false, 0);
	send_band(peer, 0, 2, 2, 1, 2, 2, true, 0);	/* a third row of two */
	CHECK(rd_snapshot(c, 0, 0, 2, 2, px) == -EPROTO, "too many rows");
	rd_disconnect(c);
	close(peer);

	c = peer_start(&peer);
	if (!c)
		return;
	send_band(peer, 0, 0, 2, 1, 2, 2, true, 0);
	CHECK(rd_snapshot(c, 0, 0, 2, 2, px) == -EPROTO, "last band too early");
	rd_disconnect(c);
	close(peer);

	c = peer_start(&peer);
	if (!c)
		return;
	send_band(peer, 1, 0, 2, 2, 2, 2, true, 0);
	CHECK(rd_snapshot(c, 0, 0, 2, 2, px) == -EPROTO, "band beyond the right edge");
	rd_disconnect(c);
	close(peer);

	c = peer_start(&peer);
	if (!c)
		return;
	send_band(peer, 0, 0, 2, 2, 2, 2, true, 0);
	CHECK(rd_dispatch(c) == -EPROTO, "a band nobody asked for");
	rd_disconnect(c);
	close(peer);
}

int main(void)
{
	RUN(test_sync_without_refusals);
	RUN(test_sync_reports_the_first_refusal);
	RUN(test_refusal_codes_map_to_errno);
	RUN(test_error_for_an_unsent_request_is_fatal);
	RUN(test_answer_before_hangup);
	RUN(test_presented_and_waiting);
	RUN(test_present_takes_waiting_events);
	RUN(test_refused_connection);
	RUN(test_user_not_admitted);
	RUN(test_event_split_across_reads);
	RUN(test_snapshot_gathers_bands);
	RUN(test_snapshot_of_the_whole_display);
	RUN(test_snapshot_clipped_by_the_display);
	RUN(test_snapshot_refused);
	RUN(test_bad_snapshot_bands_are_fatal);
	return check_done();
}
