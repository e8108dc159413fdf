// SPDX-License-Identifier: MIT
/*
 * librasterd's panel calls against a fake daemon: rd_subscribe, rd_blank
 * and rd_set_brightness each write one request whose bytes are the ones
 * proto.h lays out (compared byte by byte), and what the wire must not
 * carry (unknown event bits, brightness 101 and up) is -EINVAL with
 * nothing queued; a refusal of a blank comes back from rd_sync as
 * -EBADFD, RD_REFUSED_STATE. INPUT and POWER events are queued by kind
 * and taken in the order they came, with their fields; an event of a
 * kind never subscribed to breaks the connection (-EPROTO), one of a kind
 * no longer subscribed to is discarded; events are read by flushes too,
 * and stay takeable after the connection is lost. The queue's bound:
 * RD_EVENT_QUEUE + 1 events drop exactly the oldest of their kind, and a
 * flood of 100,000 of each kind leaves the newest RD_EVENT_QUEUE of each,
 * in order, the rest counted as dropped, with the heap and the input
 * buffer no larger than before the flood.
 */
#include <malloc.h>
#include <stdlib.h>
#include <sys/wait.h>

#include "../check.h"
#include "client.h"
#include "client_peer.h"

#define FLOOD 100000u

static void send_input(int peer, uint32_t button, uint32_t pressed, uint64_t t, const char *name)
{
	struct proto_input in = {button, pressed, t, {0}};

	strncpy(in.name, name, PROTO_INPUT_NAME - 1);
	peer_send(peer, PROTO_INPUT, 0, &in, sizeof(in), NULL, 0);
}

/*
 * Inputs first .. first + n - 1 (button i, time i, pressed i & 1) in one
 * write: a socket's buffer counts each write's overhead, so a write per
 * event would fill it after a few hundred.
 */
static void send_inputs(int peer, uint32_t first, uint32_t n, const char *name)
{
	size_t len = 0, cap = (size_t)n * 40;
	uint8_t *buf = malloc(cap);

	for (uint32_t i = first; buf && i < first + n; i++) {
		struct proto_input in = {i, i & 1, i, {0}};

		strncpy(in.name, name, PROTO_INPUT_NAME - 1);
		len += proto_encode(buf + len, cap - len, PROTO_INPUT, 0, &in, sizeof(in), NULL, 0);
	}
	CHECK(buf && write(peer, buf, len) == (ssize_t)len, "inputs not written");
	free(buf);
}

static void send_power(int peer, uint32_t blanked, uint32_t brightness, uint32_t reason)
{
	struct proto_power p = {blanked, brightness, reason, 0};

	peer_send(peer, PROTO_POWER, 0, &p, sizeof(p), NULL, 0);
}

static void send_sync_done(int peer, uint32_t token)
{
	struct proto_sync_done s = {token};

	peer_send(peer, PROTO_SYNC_DONE, 0, &s, sizeof(s), NULL, 0);
}

/* The next request's bytes, as proto.h lays them out: op, flags 0, size 12, value. */
static bool next_bytes_are(struct peer_fixture *f, uint16_t op, uint32_t value)
{
	uint8_t got[12], want[12] = {(uint8_t)op, (uint8_t)(op >> 8), 0, 0, 12, 0, 0, 0};

	for (int i = 0; i < 4; i++)
		want[8 + i] = (uint8_t)(value >> (8 * i));
	if (rd_flush(f->c) < 0 || peer_pending(f->peer) != 12 || !read_all(f->peer, got, 12))
		return false;
	return !memcmp(got, want, 12);
}

static void test_request_bytes(void)
{
	struct peer_fixture f;
	uint32_t n;
	int good = 0;

	if (!fixture_start(&f))
		return;
	for (uint32_t ev = 0; ev <= RD_EVENT_ALL; ev++) {
		n = rd_last_request(f.c);
		good += rd_subscribe(f.c, ev) == 0 && rd_last_request(f.c) == n + 1 &&
			next_bytes_are(&f, PROTO_SUBSCRIBE, ev);
	}
	CHECK(good == 4, "%d of 4 subscriptions written as laid out", good);
	CHECK(rd_blank(f.c, true) == 0 && next_bytes_are(&f, PROTO_BLANK, 1), "blank");
	CHECK(rd_blank(f.c, false) == 0 && next_bytes_are(&f, PROTO_BLANK, 0), "unblank");
	good = 0;
	for (uint32_t p = 0; p <= 100; p++)
		good += rd_set_brightness(f.c, p) == 0 &&
			next_bytes_are(&f, PROTO_SET_BRIGHTNESS, p);
	CHECK(good == 101, "%d of 0 .. 100 written as laid out", good);
	fixture_stop(&f);
}

static void test_refused_before_sending(void)
{
	static const uint32_t bad_percent[] = {101, 102, 255, 1000, 0x80000000u, 0xffffffffu};
	struct peer_fixture f;
	uint32_t n;

	if (!fixture_start(&f))
		return;
	n = rd_last_request(f.c);
	for (int b = 2; b < 32; b++)
		CHECK(rd_subscribe(f.c, 1u << b) == -EINVAL, "event bit %d taken", b);
	CHECK(rd_subscribe(f.c, 0xffffffffu) == -EINVAL, "every bit taken");
	for (size_t i = 0; i < sizeof(bad_percent) / sizeof(bad_percent[0]); i++)
		CHECK(rd_set_brightness(f.c, bad_percent[i]) == -EINVAL, "brightness %u taken",
		      bad_percent[i]);
	CHECK(rd_next_input(f.c, NULL) == -EINVAL && rd_next_power(f.c, NULL) == -EINVAL,
	      "NULL out");
	CHECK(rd_flush(f.c) == 0 && peer_pending(f.peer) == 0 && rd_last_request(f.c) == n,
	      "something was queued: %d bytes, %u requests", peer_pending(f.peer),
	      rd_last_request(f.c) - n);
	fixture_stop(&f);
}

static void test_refusal_is_a_state_one(void)
{
	struct peer_fixture f;
	struct rd_error e;
	struct proto_error_event err = {0, PROTO_ERR_STATE, 9};

	if (!fixture_start(&f))
		return;
	CHECK(rd_blank(f.c, true) == 0, "blank");
	err.request = rd_last_request(f.c);
	peer_send(f.peer, PROTO_ERROR, 0, &err, sizeof(err), "no blank", 9);
	send_sync_done(f.peer, rd_last_request(f.c) + 1);
	CHECK(rd_sync(f.c, &e) == -EBADFD && e.request == err.request &&
		      e.code == RD_REFUSED_STATE && !strcmp(e.message, "no blank"),
	      "refusal: request %u code %u '%s'", e.request, e.code, e.message);
	fixture_stop(&f);
}

/* Inputs and powers interleaved on the wire come out of their queues in order. */
static void test_events_queued_in_order(void)
{
	static const char *names[] = {"up", "down", "ok", "fifteen-chars-x"};
	struct peer_fixture f;
	struct rd_input in;
	struct rd_power pw;
	int good_in = 0, good_pw = 0;

	if (!fixture_start(&f))
		return;
	CHECK(rd_subscribe(f.c, RD_EVENT_ALL) == 0 && rd_flush(f.c) == 0, "subscribe");
	for (uint32_t i = 0; i < 20; i++) {
		send_input(f.peer, i % 4, i & 1, 1000000000ull * i + 7, names[i % 4]);
		if (i % 2 == 0)
			send_power(f.peer, i % 4 == 0, i == 10 ? PROTO_BRIGHTNESS_NONE : i * 5,
				   (i / 2) % PROTO_POWER_REASON_COUNT);
	}
	CHECK(rd_dispatch(f.c) == 30, "30 events handled");
	/* input i is event i + (i + 1) / 2 + 1 (a power after every even input) */
	for (uint32_t i = 0; i < 20; i++)
		good_in += rd_next_input(f.c, &in) == 1 && in.seq == i + (i + 1) / 2 + 1 &&
			   in.button == i % 4 && in.pressed == (bool)(i & 1) &&
			   in.time_ns == 1000000000ull * i + 7 && !strcmp(in.name, names[i % 4]);
	for (uint32_t i = 0; i < 20; i += 2)
		good_pw += rd_next_power(f.c, &pw) == 1 && pw.seq == i + i / 2 + 2 &&
			   pw.blanked == (i % 4 == 0) &&
			   pw.brightness == (i == 10 ? RD_BRIGHTNESS_NONE : (int32_t)i * 5) &&
			   pw.reason == (enum rd_power_reason)((i / 2) % 3);
	CHECK(good_in == 20 && good_pw == 10, "%d of 20 inputs, %d of 10 powers as sent", good_in,
	      good_pw);
	CHECK(rd_next_input(f.c, &in) == 0 && rd_next_power(f.c, &pw) == 0, "more than was sent");
	CHECK(rd_events_dropped(f.c, RD_EVENT_ALL) == 0, "dropped some");
	fixture_stop(&f);
}

static void test_unasked_event_breaks_the_connection(void)
{
	struct peer_fixture f;

	if (fixture_start(&f)) {
		send_input(f.peer, 0, 1, 1, "x");
		CHECK(rd_dispatch(f.c) == -EPROTO, "an input never subscribed to taken");
		CHECK(rd_blank(f.c, true) == -EPROTO, "not sticky");
		fixture_stop(&f);
	}
	if (fixture_start(&f)) {
		CHECK(rd_subscribe(f.c, RD_EVENT_INPUT) == 0 && rd_flush(f.c) == 0, "subscribe");
		send_power(f.peer, 1, 50, PROTO_POWER_REQUEST);
		CHECK(rd_dispatch(f.c) == -EPROTO, "a power event taken with only inputs asked");
		fixture_stop(&f);
	}
	if (fixture_start(&f)) {
		struct proto_power p = {0, 101, 0, 0};

		CHECK(rd_subscribe(f.c, RD_EVENT_ALL) == 0 && rd_flush(f.c) == 0, "subscribe");
		peer_send(f.peer, PROTO_POWER, 0, &p, sizeof(p), NULL, 0);
		CHECK(rd_dispatch(f.c) == -EPROTO, "brightness 101 taken");
		fixture_stop(&f);
	}
}

/* After a subscription drops a kind, late events of it are discarded; queued ones stay. */
static void test_unsubscribed_kind_discarded(void)
{
	struct peer_fixture f;
	struct rd_input in;
	struct rd_power pw;

	if (!fixture_start(&f))
		return;
	CHECK(rd_subscribe(f.c, RD_EVENT_ALL) == 0 && rd_flush(f.c) == 0, "subscribe");
	send_input(f.peer, 1, 1, 10, "early");
	CHECK(rd_dispatch(f.c) == 1, "first input");
	CHECK(rd_subscribe(f.c, RD_EVENT_POWER) == 0 && rd_flush(f.c) == 0, "subscribe power");
	send_input(f.peer, 2, 0, 20, "late");
	send_power(f.peer, 0, 30, PROTO_POWER_WAKE);
	CHECK(rd_dispatch(f.c) == 2, "late input and power handled");
	CHECK(rd_next_input(f.c, &in) == 1 && in.button == 1 && !strcmp(in.name, "early"),
	      "the input queued before was lost");
	CHECK(rd_next_input(f.c, &in) == 0, "the late input was queued");
	CHECK(rd_next_power(f.c, &pw) == 1 && pw.brightness == 30 && pw.reason == RD_POWER_WAKE,
	      "power");
	CHECK(rd_events_dropped(f.c, RD_EVENT_ALL) == 0, "a discarded event counted as dropped");
	CHECK(rd_subscribe(f.c, 0) == 0 && rd_flush(f.c) == 0, "unsubscribe");
	send_power(f.peer, 1, 30, PROTO_POWER_IDLE);
	CHECK(rd_dispatch(f.c) == 1 && rd_next_power(f.c, &pw) == 0, "power after unsubscribing");
	fixture_stop(&f);
}

/* A client that never dispatches still takes its events while writing. */
static void test_flush_reads_events_and_loss_keeps_them(void)
{
	struct peer_fixture f;
	struct rd_input in;
	int good = 0;

	if (!fixture_start(&f))
		return;
	CHECK(rd_subscribe(f.c, RD_EVENT_INPUT) == 0 && rd_flush(f.c) == 0, "subscribe");
	send_input(f.peer, 4, 1, 99, "back");
	CHECK(rd_flush(f.c) == 0 && rd_next_input(f.c, &in) == 1 && in.button == 4,
	      "the flush did not read the input");
	for (uint32_t i = 0; i < 3; i++)
		send_input(f.peer, i, 1, i, "x");
	close(f.peer);
	f.peer = -1;
	CHECK(rd_dispatch(f.c) == -ECONNRESET, "hang-up not reported");
	for (uint32_t i = 0; i < 3; i++)
		good += rd_next_input(f.c, &in) == 1 && in.button == i;
	CHECK(good == 3, "%d of 3 inputs taken after the loss", good);
	rd_disconnect(f.c);
}

/* One more than the queue holds drops the oldest of that kind only. */
static void test_queue_drops_the_oldest(void)
{
	struct peer_fixture f;
	struct rd_input in;
	struct rd_power pw;
	int good = 0;

	if (!fixture_start(&f))
		return;
	CHECK(rd_subscribe(f.c, RD_EVENT_ALL) == 0 && rd_flush(f.c) == 0, "subscribe");
	send_inputs(f.peer, 0, RD_EVENT_QUEUE + 1, "b");
	send_power(f.peer, 1, 0, PROTO_POWER_IDLE);
	while (rd_dispatch(f.c) > 0)
		;
	CHECK(rd_events_dropped(f.c, RD_EVENT_INPUT) == 1 &&
		      rd_events_dropped(f.c, RD_EVENT_POWER) == 0 &&
		      rd_events_dropped(f.c, RD_EVENT_ALL) == 1 && rd_events_dropped(f.c, 0) == 0,
	      "dropped: input %llu power %llu",
	      (unsigned long long)rd_events_dropped(f.c, RD_EVENT_INPUT),
	      (unsigned long long)rd_events_dropped(f.c, RD_EVENT_POWER));
	for (uint32_t i = 1; i <= RD_EVENT_QUEUE; i++)
		good += rd_next_input(f.c, &in) == 1 && in.button == i && in.time_ns == i;
	CHECK(good == RD_EVENT_QUEUE, "%d of %d newest inputs in order", good, RD_EVENT_QUEUE);
	CHECK(rd_next_input(f.c, &in) == 0, "the oldest input kept");
	CHECK(rd_next_power(f.c, &pw) == 1 && pw.blanked && pw.reason == RD_POWER_IDLE &&
		      rd_next_power(f.c, &pw) == 0,
	      "the one power event");
	/* taken and refilled: the ring wraps as it goes */
	send_inputs(f.peer, 5000, 3 * RD_EVENT_QUEUE / 2, "c");
	while (rd_dispatch(f.c) > 0)
		;
	CHECK(rd_next_input(f.c, &in) == 1 && in.button == 5000 + RD_EVENT_QUEUE / 2,
	      "after wrapping the oldest kept is %u", in.button);
	fixture_stop(&f);
}

/* The daemon's side of the flood: 100,000 of each kind interleaved, then SYNC_DONE. */
static void flood(int peer, uint32_t token)
{
	static uint8_t buf[1000 * 64];
	size_t len = 0;

	for (uint32_t i = 0; i < FLOOD; i++) {
		struct proto_input in = {i, i & 1, (uint64_t)i * 3, "flood"};
		struct proto_power p = {i & 1, i % 101, i % 3, 0};

		len += proto_encode(buf + len, sizeof(buf) - len, PROTO_INPUT, 0, &in, sizeof(in),
				    NULL, 0);
		len += proto_encode(buf + len, sizeof(buf) - len, PROTO_POWER, 0, &p, sizeof(p),
				    NULL, 0);
		if (len + 64 > sizeof(buf) || i + 1 == FLOOD) {
			if (write(peer, buf, len) != (ssize_t)len)
				_exit(1);
			len = 0;
		}
	}
	send_sync_done(peer, token);
	_exit(0);
}

static void test_flood_is_bounded(void)
{
	struct peer_fixture f;
	struct rd_input in;
	struct rd_power pw;
	size_t heap, in_cap;
	int status, good_in = 0, good_pw = 0;
	pid_t pid;

	if (!fixture_start(&f))
		return;
	CHECK(rd_subscribe(f.c, RD_EVENT_ALL) == 0 && rd_flush(f.c) == 0, "subscribe");
	heap = mallinfo2().uordblks;
	in_cap = f.c->in_cap;
	pid = fork();
	if (pid == 0)
		flood(f.peer, rd_last_request(f.c) + 1);
	CHECK(rd_sync(f.c, NULL) == 0, "sync after the flood");
	waitpid(pid, &status, 0);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0, "the flood was not all written");
	CHECK(rd_events_dropped(f.c, RD_EVENT_INPUT) == FLOOD - RD_EVENT_QUEUE &&
		      rd_events_dropped(f.c, RD_EVENT_POWER) == FLOOD - RD_EVENT_QUEUE,
	      "dropped %llu inputs, %llu powers",
	      (unsigned long long)rd_events_dropped(f.c, RD_EVENT_INPUT),
	      (unsigned long long)rd_events_dropped(f.c, RD_EVENT_POWER));
	/* the input buffer only grows, so its size now is the largest it was */
	CHECK(f.c->in_cap == in_cap && mallinfo2().uordblks <= heap,
	      "memory grew: input buffer %zu -> %zu bytes, heap %zu -> %zu bytes", in_cap,
	      f.c->in_cap, heap, (size_t)mallinfo2().uordblks);
	printf("# %u inputs and %u powers (%u bytes): heap %zu -> %zu bytes, input buffer %zu\n",
	       FLOOD, FLOOD, FLOOD * 64, heap, (size_t)mallinfo2().uordblks, f.c->in_cap);
	for (uint32_t i = FLOOD - RD_EVENT_QUEUE; i < FLOOD; i++) {
		good_in += rd_next_input(f.c, &in) == 1 && in.seq == 2ull * i + 1 &&
			   in.button == i && in.pressed == (bool)(i & 1) &&
			   in.time_ns == (uint64_t)i * 3;
		good_pw += rd_next_power(f.c, &pw) == 1 && pw.seq == 2ull * i + 2 &&
			   pw.blanked == (bool)(i & 1) && pw.brightness == (int32_t)(i % 101) &&
			   pw.reason == (enum rd_power_reason)(i % 3);
	}
	CHECK(good_in == RD_EVENT_QUEUE && good_pw == RD_EVENT_QUEUE,
	      "%d inputs, %d powers of the newest %d in order", good_in, good_pw, RD_EVENT_QUEUE);
	CHECK(rd_next_input(f.c, &in) == 0 && rd_next_power(f.c, &pw) == 0, "more were kept");
	fixture_stop(&f);
}

int main(void)
{
	RUN(test_request_bytes);
	RUN(test_refused_before_sending);
	RUN(test_refusal_is_a_state_one);
	RUN(test_events_queued_in_order);
	RUN(test_unasked_event_breaks_the_connection);
	RUN(test_unsubscribed_kind_discarded);
	RUN(test_flush_reads_events_and_loss_keeps_them);
	RUN(test_queue_drops_the_oldest);
	RUN(test_flood_is_bounded);
	return check_done();
}
