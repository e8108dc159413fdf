/* SPDX-License-Identifier: MIT */
/*
 * The delivery of INPUT and POWER events (daemon/request_panel.c) to one
 * client over a socketpair: only the kinds it subscribed to, only after
 * HELLO, in order; a client that reads nothing holds at most the ring
 * and PANEL_EVENTS_ROOM of them, the oldest dropped and counted, and
 * reads the newest when it reads again; without a panel BLANK and
 * SET_BRIGHTNESS are ERROR STATE.
 */
#include <errno.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "request.h"
#include "session.h"
#include "../check.h"

static struct client *c;
static int peer;
static uint8_t buf[1 << 20] __attribute__((aligned(4)));

static int open_client(void)
{
	int sv[2];

	if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, sv) < 0)
		return -1;
	c = session_create(sv[0]);
	peer = sv[1];
	if (!c)
		return -1;
	c->hello_done = true;
	return 0;
}

static void close_client(void)
{
	session_destroy(c);
	close(peer);
}

/* Flush the client and read every event it sent into evs (at most cap): their number. */
static int drain(struct proto_event *evs, int cap, uint8_t *store)
{
	size_t len = 0, at = 0;
	ssize_t n;
	int count = 0;

	for (int round = 0; round < 10000; round++) {
		request_panel_flush(c);
		conn_flush(c->conn);
		n = read(peer, store + len, sizeof(buf) - len);
		if (n <= 0 && c->panel.count == 0 && c->conn->out_len == 0)
			break;
		if (n > 0)
			len += (size_t)n;
	}
	while (at + sizeof(struct proto_header) <= len && count < cap) {
		struct proto_header h;

		memcpy(&h, store + at, sizeof(h));
		if (h.size < sizeof(h) || at + h.size > len ||
		    proto_decode_event(store + at, h.size, &evs[count]) < 0)
			break;
		count++;
		at += h.size;
	}
	return count;
}

static struct proto_input input(uint32_t i)
{
	struct proto_input in = {i % 8, i % 2, 1000u + i, "b"};

	return in;
}

static void only_subscribed_kinds_after_hello(void)
{
	static struct proto_event evs[64];
	struct proto_power pw = {1, 40, PROTO_POWER_REQUEST, 0};
	int n;

	CHECK(open_client() == 0, "client");
	request_panel_input(c, &(struct proto_input){0, 1, 5, "a"});
	request_panel_power(c, &pw);
	CHECK(drain(evs, 64, buf) == 0, "events without SUBSCRIBE");
	c->panel.subscribed = PROTO_SUBSCRIBE_INPUT;
	request_panel_input(c, &(struct proto_input){3, 1, 77, "ok"});
	request_panel_power(c, &pw);
	n = drain(evs, 64, buf);
	CHECK(n == 1 && evs[0].opcode == PROTO_INPUT && evs[0].u.input.button == 3 &&
		      evs[0].u.input.time_ns == 77 && strcmp(evs[0].u.input.name, "ok") == 0,
	      "INPUT-only: %d events", n);
	c->panel.subscribed = PROTO_SUBSCRIBE_ALL;
	request_panel_power(c, &pw);
	request_panel_input(c, &(struct proto_input){1, 0, 78, "x"});
	n = drain(evs, 64, buf);
	CHECK(n == 2 && evs[0].opcode == PROTO_POWER && evs[0].u.power.brightness == 40 &&
		      evs[1].opcode == PROTO_INPUT && evs[1].u.input.time_ns == 78,
	      "both, in order: %d events", n);
	c->hello_done = false;
	request_panel_power(c, &pw);
	CHECK(drain(evs, 64, buf) == 0, "an event before HELLO");
	close_client();
}

static void a_reader_that_stops_loses_the_oldest_only(void)
{
	enum { SENT = 200000 };
	static struct proto_event evs[1 << 16];
	uint64_t most = 0;
	int n;

	CHECK(open_client() == 0, "client");
	c->panel.subscribed = PROTO_SUBSCRIBE_INPUT;
	for (uint32_t i = 0; i < SENT; i++) {
		struct proto_input in = input(i);

		request_panel_input(c, &in);
		request_panel_flush(c);
		conn_flush(c->conn);
		if (c->conn->out_len > most)
			most = c->conn->out_len;
	}
	CHECK(!c->conn->dead, "the connection was closed");
	CHECK(most < PANEL_EVENTS_ROOM + 64, "the event queue held %llu bytes",
	      (unsigned long long)most);
	CHECK(c->panel.count == SESSION_PANEL_EVENTS && c->panel.dropped > 0,
	      "ring %u, dropped %llu", c->panel.count, (unsigned long long)c->panel.dropped);
	n = drain(evs, 1 << 16, buf);
	CHECK(n > 0 && (uint64_t)n + c->panel.dropped == SENT, "read %d + dropped %llu of %d", n,
	      (unsigned long long)c->panel.dropped, SENT);
	/* in order, the newest last: what was dropped lies between the socket's and the ring's */
	for (int i = 1; i < n; i++) {
		if (evs[i].u.input.time_ns <= evs[i - 1].u.input.time_ns) {
			CHECK(0, "event %d out of order", i);
			break;
		}
	}
	CHECK(n >= SESSION_PANEL_EVENTS && evs[n - 1].u.input.time_ns == 1000u + SENT - 1,
	      "the newest read last: %llu", (unsigned long long)evs[n - 1].u.input.time_ns);
	for (int i = n - SESSION_PANEL_EVENTS; i < n; i++)
		CHECK(evs[i].u.input.time_ns == 1000u + SENT - (uint64_t)(n - i),
		      "the last %d are the newest: %d is %llu", SESSION_PANEL_EVENTS, i,
		      (unsigned long long)evs[i].u.input.time_ns);
	close_client();
}

static void without_a_panel_blank_and_brightness_are_state(void)
{
	struct request_env env = {0};
	struct proto_request req = {.opcode = PROTO_BLANK, .u.blank = {1}};
	struct proto_event evs[4];
	int n;

	CHECK(open_client() == 0, "client");
	c->requests = 5;
	CHECK(request_panel(&env, c, &req), "BLANK not taken");
	req = (struct proto_request){.opcode = PROTO_SET_BRIGHTNESS, .u.set_brightness = {10}};
	CHECK(request_panel(&env, c, &req), "SET_BRIGHTNESS not taken");
	req = (struct proto_request){.opcode = PROTO_SYNC};
	CHECK(!request_panel(&env, c, &req), "SYNC taken");
	n = drain(evs, 4, buf);
	CHECK(n == 2 && evs[0].opcode == PROTO_ERROR && evs[0].u.error.e.code == PROTO_ERR_STATE &&
		      evs[0].u.error.e.request == 5 && evs[1].u.error.e.code == PROTO_ERR_STATE,
	      "%d events", n);
	close_client();
}

int main(void)
{
	RUN(only_subscribed_kinds_after_hello);
	RUN(a_reader_that_stops_loses_the_oldest_only);
	RUN(without_a_panel_blank_and_brightness_are_state);
	return check_done();
}
