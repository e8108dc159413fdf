/* SPDX-License-Identifier: MIT */
/*
 * The daemon's protocol behaviour through its real socket: the handshake,
 * errors naming the right request with the connection still usable,
 * frames published only by PRESENT, PRESENTED in order, snapshots equal to
 * the front page, and broken frames closing only their own connection.
 */
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "harness.h"

static struct daemon d;

static void welcome_reports_output_and_limits(void)
{
	struct client *c = client_open(&d);

	CHECK(c, "handshake failed");
	if (!c)
		return;
	CHECK(c->welcome.version == PROTO_VERSION, "version %u", c->welcome.version);
	CHECK(c->welcome.width == 160 && c->welcome.height == 120, "size %ux%u", c->welcome.width,
	      c->welcome.height);
	CHECK(c->welcome.format == PROTO_FORMAT_XRGB8888, "format %u", c->welcome.format);
	CHECK(c->welcome.max_message == PROTO_MAX_MESSAGE, "max_message %u",
	      c->welcome.max_message);
	CHECK(c->welcome.max_points == PROTO_MAX_POINTS, "max_points %u", c->welcome.max_points);
	CHECK(c->welcome.max_clients == 8, "max_clients %u", c->welcome.max_clients);
	CHECK(c->welcome.max_client_memory >= 2 * 4 * 160 * 120,
	      "memory cap %u below one full-screen layer", c->welcome.max_client_memory);
	CHECK(c->welcome.caps & PROTO_CAPS_SNAPSHOT, "caps %#x", c->welcome.caps);
	client_close(c);
}

static void expect_error(struct client *c, uint32_t request, uint32_t code)
{
	struct proto_event ev;
	int ret = client_next_event(c, &ev, HARNESS_TIMEOUT_MS);

	CHECK(ret == 1 && ev.opcode == PROTO_ERROR, "no ERROR for request %u (ret %d, opcode %#x)",
	      request, ret, ret == 1 ? ev.opcode : 0);
	if (ret != 1 || ev.opcode != PROTO_ERROR)
		return;
	CHECK(ev.u.error.e.request == request, "ERROR names request %u, expected %u",
	      ev.u.error.e.request, request);
	CHECK(ev.u.error.e.code == code, "request %u: code %u, expected %u", request,
	      ev.u.error.e.code, code);
	CHECK(ev.u.error.e.len > 0, "request %u: empty error text", request);
}

static void request_before_hello_is_refused(void)
{
	struct client *c = client_connect(&d);
	struct proto_hello h = {PROTO_VERSION + 7};
	uint32_t n;

	CHECK(c, "connect failed");
	if (!c)
		return;
	n = client_color(c, 0xffffffff);
	expect_error(c, n, PROTO_ERR_STATE);
	n = client_send(c, PROTO_HELLO, 0, &h, sizeof(h), NULL, 0);
	expect_error(c, n, PROTO_ERR_VERSION);
	h.version = PROTO_VERSION;
	client_send(c, PROTO_HELLO, 0, &h, sizeof(h), NULL, 0);
	struct proto_event ev;
	CHECK(client_next_event(c, &ev, HARNESS_TIMEOUT_MS) == 1 && ev.opcode == PROTO_WELCOME,
	      "no WELCOME after a refused HELLO");
	client_close(c);
}

static void bad_requests_get_errors_and_connection_works(void)
{
	struct client *c = client_open(&d);
	struct proto_set_aa aa = {99, 0};
	struct proto_rect nan_rect = {0, 0, 0, 0};
	uint32_t bad_aa, bad_op, bad_val, bad_size;
	uint8_t odd[8] = {0};

	CHECK(c, "handshake failed");
	if (!c)
		return;
	nan_rect.w = strtof("nan", NULL);
	client_color(c, 0xff00ff00);
	bad_aa = client_send(c, PROTO_SET_AA, 0, &aa, sizeof(aa), NULL, 0);
	bad_op = client_send(c, 0x7777, 0, NULL, 0, NULL, 0);
	bad_val = client_send(c, PROTO_RECT, 0, &nan_rect, sizeof(nan_rect), NULL, 0);
	bad_size = client_send(c, PROTO_SET_COLOR, 0, odd, sizeof(odd), NULL, 0);
	client_clear(c, 0xff112233);
	expect_error(c, bad_aa, PROTO_ERR_BAD_VALUE);
	expect_error(c, bad_op, PROTO_ERR_BAD_OPCODE);
	expect_error(c, bad_val, PROTO_ERR_BAD_VALUE);
	expect_error(c, bad_size, PROTO_ERR_BAD_SIZE);
	CHECK(client_sync(c) == 0, "SYNC after errors failed");
	CHECK(client_present_wait(c) == 1, "PRESENT after errors failed");
	struct front f;
	CHECK(front_read(&d, &f) == 0, "cannot read the front page");
	if (f.xrgb)
		CHECK(f.xrgb[0] == 0x112233, "pixel %#x after the errors", f.xrgb[0]);
	front_free(&f);
	client_close(c);
}

static void front_page_changes_only_on_present(void)
{
	struct client *c = client_open(&d);
	struct front before, during, after;

	CHECK(c, "handshake failed");
	if (!c)
		return;
	client_clear(c, 0xff000080);
	CHECK(client_present_wait(c) == 1, "first present");
	CHECK(front_read(&d, &before) == 0, "read before");
	client_clear(c, 0xffff8000);
	client_color(c, 0xff00ff00);
	client_rect(c, 10, 10, 50, 40);
	CHECK(client_sync(c) == 0, "sync");
	CHECK(front_read(&d, &during) == 0, "read during");
	CHECK(during.frame == before.frame, "frame counter moved without PRESENT: %llu -> %llu",
	      (unsigned long long)before.frame, (unsigned long long)during.frame);
	CHECK(before.xrgb && during.xrgb && memcmp(before.xrgb, during.xrgb, 160 * 120 * 4) == 0,
	      "front page changed before PRESENT");
	CHECK(client_present_wait(c) == 2, "second present");
	CHECK(front_read(&d, &after) == 0, "read after");
	CHECK(after.frame > during.frame, "frame counter did not move on PRESENT");
	if (after.xrgb) {
		CHECK(after.xrgb[0] == 0xff8000, "background %#x", after.xrgb[0]);
		CHECK(after.xrgb[20 * 160 + 20] == 0x00ff00, "rect %#x", after.xrgb[20 * 160 + 20]);
	}
	front_free(&before);
	front_free(&during);
	front_free(&after);
	client_close(c);
}

static void presented_events_arrive_in_order(void)
{
	struct client *c = client_open(&d);
	uint64_t last_output = 0;
	uint32_t expect = 1;
	struct proto_event ev;

	CHECK(c, "handshake failed");
	if (!c)
		return;
	for (int i = 0; i < 40; i++) {
		client_clear(c, 0xff000000u | (uint32_t)i * 5);
		client_send(c, PROTO_PRESENT, 0, NULL, 0, NULL, 0);
	}
	while (expect <= 40 && client_wait(c, PROTO_PRESENTED, &ev, HARNESS_TIMEOUT_MS) == 1) {
		CHECK(ev.u.presented.frame == expect, "PRESENTED frame %u, expected %u",
		      ev.u.presented.frame, expect);
		CHECK(ev.u.presented.output_frame > last_output, "output frame %llu after %llu",
		      (unsigned long long)ev.u.presented.output_frame,
		      (unsigned long long)last_output);
		CHECK(ev.u.presented.time_ns > 0, "no time");
		last_output = ev.u.presented.output_frame;
		expect = ev.u.presented.frame + 1;
	}
	CHECK(expect == 41, "got PRESENTED up to frame %u of 40", expect - 1);
	client_close(c);
}

/*
 * Every band of a snapshot, reassembled, equals the front page; a SNAPSHOT
 * sent right behind a PRESENT already shows that frame.
 */
static void snapshot_equals_front_page(void)
{
	struct client *c = client_open(&d);
	struct proto_snapshot q = {0, 0, 0, 0};
	uint32_t *img = calloc(160 * 120, 4);
	struct proto_event ev;
	struct front f;
	uint32_t rows = 0;
	bool last = false;

	CHECK(c && img, "setup");
	if (!c || !img)
		goto out;
	client_clear(c, 0xff204060);
	client_color(c, 0xffc0ffee);
	client_rect(c, 30, 20, 70, 60);
	client_send(c, PROTO_PRESENT, 0, NULL, 0, NULL, 0);
	client_send(c, PROTO_SNAPSHOT, 0, &q, sizeof(q), NULL, 0);
	while (!last && client_wait(c, PROTO_SNAPSHOT_DATA, &ev, HARNESS_TIMEOUT_MS) == 1) {
		const struct proto_snapshot_data *b = &ev.u.snapshot.d;

		CHECK(b->total_w == 160 && b->total_h == 120 && b->y == rows,
		      "band at y %u of %ux%u", b->y, b->total_w, b->total_h);
		if (b->y + b->h <= 120 && b->w == 160)
			memcpy(img + b->y * 160, ev.u.snapshot.pixels, (size_t)b->w * b->h * 4);
		rows += b->h;
		last = ev.flags & PROTO_SNAPSHOT_LAST;
	}
	CHECK(last && rows == 120, "snapshot ended after %u rows", rows);
	CHECK(front_read(&d, &f) == 0, "read front");
	for (int i = 0; f.xrgb && i < 160 * 120; i++) {
		if ((img[i] & 0xffffff) != f.xrgb[i]) {
			CHECK(0, "pixel %d: snapshot %#x, front %#x", i, img[i], f.xrgb[i]);
			break;
		}
	}
	front_free(&f);
out:
	free(img);
	client_close(c);
}

/* Alternate full-screen black and white frames on c as fast as they are shown, until killed. */
static void flicker(struct client *c)
{
	for (int i = 0;; i++) {
		client_clear(c, i % 2 ? 0xffffffff : 0xff000000);
		if (!client_present_wait(c))
			_exit(1);
	}
}

/* Whether the front page is one colour; false also when it cannot be read. */
static bool front_uniform(const struct daemon *dd, uint32_t n, uint64_t *frame)
{
	struct front f;
	bool same = front_read(dd, &f) == 0;

	for (uint32_t i = 1; same && i < n; i++)
		same = f.xrgb[i] == f.xrgb[0];
	*frame = f.frame;
	front_free(&f);
	return same;
}

/*
 * A reader in another process, following the mem file's protocol, never
 * sees a torn frame while a client flips between black and white.
 */
static void front_page_is_never_torn(void)
{
	struct daemon big;
	struct client *c;
	uint64_t first = 0, last = 0;
	int torn = 0;
	pid_t pid;

	CHECK(daemon_start(&big, "800x480", NULL) == 0, "daemon");
	c = client_open(&big);
	CHECK(c, "setup");
	if (!c)
		goto out;
	pid = fork();
	if (pid == 0)
		flicker(c);
	for (int i = 0; i < 150; i++)
		torn += !front_uniform(&big, 800 * 480, i ? &last : &first);
	kill(pid, SIGKILL);
	waitpid(pid, NULL, 0);
	CHECK(torn == 0, "%d of 150 copies of the front page were torn", torn);
	CHECK(last > first, "no frame was shown while reading (frames %llu..%llu)",
	      (unsigned long long)first, (unsigned long long)last);
	client_close(c);
out:
	CHECK(daemon_stop(&big) == 0, "daemon exit");
}

static void broken_frame_closes_only_that_connection(void)
{
	struct client *bad = client_open(&d), *good = client_open(&d);
	struct proto_header h = {PROTO_SET_COLOR, 0, 6};
	struct proto_event ev;

	CHECK(bad && good, "handshake failed");
	if (bad && good) {
		client_send_raw(bad, &h, sizeof(h));
		CHECK(client_next_event(bad, &ev, HARNESS_TIMEOUT_MS) == 0,
		      "broken frame did not close");
		CHECK(client_sync(good) == 0, "other client broken too");
	}
	client_close(bad);
	client_close(good);
}

int main(void)
{
	const char *extra[] = {"--max-clients", "8", NULL};

	if (daemon_start(&d, "160x120", extra) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(welcome_reports_output_and_limits);
	RUN(request_before_hello_is_refused);
	RUN(bad_requests_get_errors_and_connection_works);
	RUN(front_page_changes_only_on_present);
	RUN(presented_events_arrive_in_order);
	RUN(snapshot_equals_front_page);
	RUN(front_page_is_never_torn);
	RUN(broken_frame_closes_only_that_connection);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
