// SPDX-License-Identifier: MIT
/*
 * Hostile clients against the real daemon, each with its documented
 * outcome (tests/hostile/README.md): an ERROR naming the request, code and
 * a message with the connection still usable, or a disconnect. After each,
 * the probe (a well-behaved client) must still get its frames on screen
 * within probe_bound_ms(), and the daemon must not grow past the memory a
 * client may hold.
 */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "attack.h"
#include "probe_check.h"
#include "raster.h"

#define W 64
#define H 48
#define MAX_CLIENTS 8

static struct daemon d;
static struct probe probe;

/* After each case: the probe's frames still reach the screen in time. */
static void others_unharmed(const char *after)
{
	for (int i = 0; i < 3; i++)
		probe_checked(&probe, 0, after);
}

/* A new client; closed ones leave their slot once the daemon has reaped them. */
static struct client *open_when_room(void)
{
	struct client *c = client_open(&d);

	for (int i = 0; i < 100 && !c; i++) {
		usleep(20000);
		c = client_open(&d);
	}
	return c;
}

static void expect_error(struct client *c, uint32_t request, uint32_t code, const char *what)
{
	struct proto_event ev;
	int ret = client_wait(c, PROTO_ERROR, &ev, 5000);

	CHECK(ret == 1, "%s: no ERROR (ret %d)", what, ret);
	if (ret != 1)
		return;
	CHECK(ev.u.error.e.request == request, "%s: ERROR names request %u, not %u", what,
	      ev.u.error.e.request, request);
	CHECK(ev.u.error.e.code == code, "%s: code %s, expected %s", what,
	      proto_error_name(ev.u.error.e.code), proto_error_name(code));
	CHECK(ev.u.error.e.len > 0, "%s: no message", what);
}

/* The daemon closes the connection: EOF (after any events) within 5 s. */
static bool closed_by_daemon(struct client *c)
{
	struct proto_event ev;
	int ret;

	while ((ret = client_next_event(c, &ev, 5000)) == 1)
		;
	return ret == 0;
}

static void raw_header(uint16_t opcode, uint32_t size, const char *what)
{
	struct client *c = client_open(&d);
	struct proto_header h = {opcode, 0, size};

	CHECK(c, "%s: setup", what);
	if (!c)
		return;
	client_send_raw(c, &h, sizeof(h));
	CHECK(closed_by_daemon(c), "%s: not disconnected", what);
	client_close(c);
	others_unharmed(what);
}

static void broken_headers_disconnect(void)
{
	raw_header(PROTO_SYNC, 0, "header size 0");
	raw_header(PROTO_SYNC, 4, "header size 4");
	raw_header(PROTO_SYNC, 13, "header size not a multiple of 4");
	raw_header(PROTO_SYNC, 0xffffffffu, "header size 4 GiB");
	raw_header(PROTO_POLYGON, PROTO_MAX_MESSAGE + 4, "header size over the limit");
}

/* Send a message as given (header included) and expect ERROR code for it. */
static void crafted(struct client *c, const void *msg, size_t len, uint32_t code, const char *what)
{
	client_send_raw(c, msg, len);
	expect_error(c, ++c->requests, code, what);
	CHECK(client_sync(c) == 0, "%s: connection unusable afterwards", what);
}

static void malformed_requests_get_errors(void)
{
	struct client *c = client_open(&d);
	uint32_t unknown[2] = {0x000003e7, 8}, short_color[2] = {PROTO_SET_COLOR, 8};
	uint32_t long_color[4] = {PROTO_SET_COLOR, 16, 0xffffffff, 0};
	uint32_t polyline[5] = {PROTO_POLYLINE, 20, 5, 0, 0};
	uint32_t polygon[8] = {PROTO_POLYGON, 32, 1, 4, 0, 0, 0, 0};
	uint32_t flags[3] = {PROTO_SET_COLOR | 0x00ff0000u, 12, 0};

	CHECK(c, "setup");
	if (!c)
		return;
	crafted(c, unknown, sizeof(unknown), PROTO_ERR_BAD_OPCODE, "unknown opcode 999");
	unknown[0] = PROTO_EVENT_END + 1;
	crafted(c, unknown, sizeof(unknown), PROTO_ERR_BAD_OPCODE, "event opcode as request");
	crafted(c, short_color, sizeof(short_color), PROTO_ERR_BAD_SIZE, "truncated payload");
	crafted(c, long_color, sizeof(long_color), PROTO_ERR_BAD_SIZE, "payload too long");
	crafted(c, polyline, sizeof(polyline), PROTO_ERR_BAD_SIZE, "polyline count 5, 1 point");
	crafted(c, polygon, sizeof(polygon), PROTO_ERR_BAD_SIZE, "contour of 4, 2 points");
	crafted(c, flags, sizeof(flags), PROTO_ERR_BAD_VALUE, "undefined flags");
	client_close(c);
	others_unharmed("malformed requests");
}

static void over_limits_get_errors(void)
{
	struct client *c = client_open(&d);
	uint32_t n = PROTO_MAX_POINTS + 1;
	struct proto_point *pts = calloc(n, sizeof(*pts));
	uint32_t *counts = calloc(PROTO_MAX_CONTOURS + 1, 4);
	uint8_t *msg = malloc(PROTO_MAX_MESSAGE);
	struct proto_polygon pg = {PROTO_MAX_CONTOURS + 1};
	struct proto_polyline pl = {n};
	uint32_t r;

	CHECK(c && pts && counts && msg, "setup");
	if (!c || !pts || !counts || !msg)
		goto out;
	r = client_send(c, PROTO_POLYLINE, 0, &pl, sizeof(pl), pts, (size_t)n * sizeof(*pts));
	expect_error(c, r, PROTO_ERR_LIMIT, "65537 points");
	for (uint32_t i = 0; i < PROTO_MAX_CONTOURS + 1; i++)
		counts[i] = 3;
	memcpy(msg, &pg, sizeof(pg));
	memcpy(msg + 4, counts, (PROTO_MAX_CONTOURS + 1) * 4);
	memcpy(msg + 4 + (PROTO_MAX_CONTOURS + 1) * 4, pts, (PROTO_MAX_CONTOURS + 1) * 3 * 8);
	r = client_send(c, PROTO_POLYGON, 0, msg, 4 + (PROTO_MAX_CONTOURS + 1) * 28, NULL, 0);
	expect_error(c, r, PROTO_ERR_LIMIT, "4097 contours");
	pl.count = PROTO_MAX_POINTS;
	r = client_send(c, PROTO_POLYLINE, 0, &pl, sizeof(pl), pts, (size_t)pl.count * 8);
	CHECK(r && client_sync(c) == 0, "65536 points, the limit itself, refused");
out:
	free(pts);
	free(counts);
	free(msg);
	client_close(c);
	others_unharmed("over-limit requests");
}

static void bad_values_get_errors(void)
{
	struct client *c = client_open(&d);
	struct proto_line nan_line = {{NAN, 1}, {2, 3}};
	struct proto_rect inf_rect = {0, 0, INFINITY, 1};
	struct proto_set_aa aa = {PROTO_AA_COUNT, 0};
	struct proto_set_stroke st = {2, PROTO_CAP_COUNT, 0, 4};
	struct proto_set_fill_rule fr = {0xffffffffu};
	struct proto_point pts[3] = {{0, 0}, {-INFINITY, 5}, {5, 5}};
	struct proto_point64 pts64[3] = {{0, 0}, {1e300, 5}, {5, NAN}};
	struct proto_polyline pl = {3};
	uint32_t r;

	CHECK(c, "setup");
	if (!c)
		return;
	r = client_send(c, PROTO_LINE, 0, &nan_line, sizeof(nan_line), NULL, 0);
	expect_error(c, r, PROTO_ERR_BAD_VALUE, "NaN coordinate");
	r = client_send(c, PROTO_RECT, 0, &inf_rect, sizeof(inf_rect), NULL, 0);
	expect_error(c, r, PROTO_ERR_BAD_VALUE, "Inf width");
	r = client_send(c, PROTO_POLYLINE, 0, &pl, sizeof(pl), pts, sizeof(pts));
	expect_error(c, r, PROTO_ERR_BAD_VALUE, "-Inf point");
	r = client_send(c, PROTO_POLYLINE, PROTO_F64, &pl, sizeof(pl), pts64, sizeof(pts64));
	expect_error(c, r, PROTO_ERR_BAD_VALUE, "NaN float64 point");
	r = client_send(c, PROTO_SET_AA, 0, &aa, sizeof(aa), NULL, 0);
	expect_error(c, r, PROTO_ERR_BAD_VALUE, "AA mode out of range");
	r = client_send(c, PROTO_SET_STROKE, 0, &st, sizeof(st), NULL, 0);
	expect_error(c, r, PROTO_ERR_BAD_VALUE, "cap out of range");
	r = client_send(c, PROTO_SET_FILL_RULE, 0, &fr, sizeof(fr), NULL, 0);
	expect_error(c, r, PROTO_ERR_BAD_VALUE, "fill rule 2^32-1");
	CHECK(client_sync(c) == 0, "connection unusable after bad values");
	client_close(c);
	others_unharmed("bad values");
}

/* Half of a 1 MiB message, then nothing: the daemon waits for that client only. */
static void half_message_then_stall(void)
{
	struct client *c = client_open(&d);
	uint8_t *half = calloc(1, PROTO_MAX_MESSAGE / 2);
	struct proto_header h = {PROTO_POLYLINE, 0, PROTO_MAX_MESSAGE};

	CHECK(c && half, "setup");
	if (c && half) {
		memcpy(half, &h, sizeof(h));
		client_send_raw(c, half, PROTO_MAX_MESSAGE / 2);
		others_unharmed("a stalled half message");
	}
	free(half);
	client_close(c);
	others_unharmed("closing a stalled client");
}

/* A child that writes requests as fast as it can while the probe draws. */
static void flood_child(void)
{
	struct client *c = client_open(&d);
	struct proto_rect r = {1, 1, 2, 2};

	if (!c)
		_exit(1);
	for (int i = 0; i < 200000; i++) {
		if (!client_color(c, 0xff000000u | (uint32_t)i) ||
		    !client_send(c, PROTO_RECT, 0, &r, sizeof(r), NULL, 0))
			_exit(2);
	}
	_exit(client_sync(c) == 0 ? 0 : 3);
}

static void request_flood_is_fair(void)
{
	pid_t pid = fork();
	int status = -1;

	if (pid == 0)
		flood_child();
	CHECK(pid > 0, "fork");
	if (pid < 0)
		return;
	others_unharmed("during a flood of 400,000 requests");
	waitpid(pid, &status, 0);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0,
	      "flooding client not served in full (status %#x)", status);
	others_unharmed("a flood");
}

/* Ask for events and never read them: the queue is bounded, then the daemon lets go. */
static void never_reading_client_is_disconnected(void)
{
	struct client *c = client_open(&d);
	struct proto_sync s = {7};
	struct timeval tv = {10, 0};
	long rss0 = proc_rss_kb(d.pid), rss1;
	bool refused = false;

	CHECK(c, "setup");
	if (!c)
		return;
	setsockopt(c->fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof(tv));
	for (int i = 0; i < 400000 && !refused; i++)
		refused = client_send(c, PROTO_SYNC, 0, &s, sizeof(s), NULL, 0) == 0;
	rss1 = proc_rss_kb(d.pid);
	CHECK(refused, "400,000 unread SYNCs and still connected");
	CHECK(closed_by_daemon(c), "not disconnected");
	CHECK(rss1 - rss0 < 8192, "daemon grew by %ld KiB for an unread queue", rss1 - rss0);
	client_close(c);
	others_unharmed("a client that never reads");
}

static void killed_mid_message(void)
{
	int ready[2];
	pid_t pid;
	char b;

	CHECK(pipe(ready) == 0, "pipe");
	pid = fork();
	if (pid == 0) {
		struct client *c = client_open(&d);
		uint32_t half[5] = {PROTO_POLYGON, 4096, 1, 500, 0};

		if (!c || client_send_raw(c, half, sizeof(half)) < 0 ||
		    write(ready[1], "r", 1) != 1)
			_exit(1);
		pause();
		_exit(0);
	}
	CHECK(read(ready[0], &b, 1) == 1, "child never got ready");
	kill(pid, SIGKILL);
	waitpid(pid, NULL, 0);
	close(ready[0]);
	close(ready[1]);
	others_unharmed("SIGKILL mid-message");
}

static void rapid_connects(void)
{
	int fds0 = proc_fd_count(d.pid), fds1;
	struct proto_hello hello = {PROTO_VERSION};
	uint32_t half[3] = {PROTO_RECT, 24, 0};

	for (int i = 0; i < 1000; i++) {
		struct client *c = client_connect(&d);

		CHECK(c, "connect %d refused", i);
		if (!c)
			break;
		if (i % 3 >= 1)
			client_send(c, PROTO_HELLO, 0, &hello, sizeof(hello), NULL, 0);
		if (i % 3 == 2)
			client_send_raw(c, half, sizeof(half));
		client_close(c);
	}
	others_unharmed("1,000 rapid connects");
	for (int i = 0; i < 100 && (fds1 = proc_fd_count(d.pid)) != fds0; i++)
		usleep(10000);
	CHECK(fds1 == fds0, "daemon fds %d before, %d after", fds0, fds1);
}

static void one_client_too_many(void)
{
	struct client *c[MAX_CLIENTS] = {0}, *extra;
	struct proto_event ev;
	int n = 0;

	/* The probe is one of them. */
	for (int i = 0; i < MAX_CLIENTS - 1; i++)
		n += (c[i] = client_open(&d)) != NULL;
	CHECK(n == MAX_CLIENTS - 1, "only %d of %d clients accepted", n + 1, MAX_CLIENTS);
	extra = client_connect(&d);
	CHECK(extra, "connect");
	if (extra) {
		CHECK(client_next_event(extra, &ev, 5000) == 1 && ev.opcode == PROTO_ERROR &&
			      ev.u.error.e.code == PROTO_ERR_LIMIT && ev.u.error.e.request == 0,
		      "client %d not told it is one too many", MAX_CLIENTS + 1);
		CHECK(client_next_event(extra, &ev, 5000) == 0, "client %d not closed",
		      MAX_CLIENTS + 1);
		client_close(extra);
	}
	others_unharmed("max clients + 1");
	client_close(c[0]);
	c[0] = open_when_room();
	CHECK(c[0], "no room after one client left");
	for (int i = 0; i < MAX_CLIENTS - 1; i++)
		client_close(c[i]);
}

/* A child sends the costliest geometry allowed: the largest random polygon and polyline. */
static void costly_child(int ready_fd)
{
	struct client *c = client_open(&d);
	uint32_t n = PROTO_MAX_POINTS, poly[2] = {1, PROTO_MAX_POINTS};
	struct proto_point *pts = attack_costly_points(W, H);
	struct proto_set_stroke st = {3, PROTO_CAP_ROUND, PROTO_JOIN_ROUND, 4};
	struct proto_polyline pl = {n};

	if (!c || !pts)
		_exit(1);
	client_color(c, 0x40ffffff);
	client_send(c, PROTO_POLYGON, 0, poly, sizeof(poly), pts, (size_t)n * sizeof(*pts));
	client_send(c, PROTO_SET_STROKE, 0, &st, sizeof(st), NULL, 0);
	client_send(c, PROTO_POLYLINE, PROTO_POLYLINE_CLOSED, &pl, sizeof(pl), pts,
		    (size_t)n * sizeof(*pts));
	client_send(c, PROTO_SYNC, 0, &(struct proto_sync){1}, sizeof(struct proto_sync), NULL, 0);
	if (write(ready_fd, "s", 1) != 1)
		_exit(1);
	_exit(client_wait(c, PROTO_SYNC_DONE, &(struct proto_event){0}, 600000) == 1 ? 0 : 2);
}

static double ms_since(const struct timespec *t0)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)(t.tv_sec - t0->tv_sec) * 1e3 + (double)(t.tv_nsec - t0->tv_nsec) / 1e6;
}

/*
 * What the costly client's two requests cost the rasterizer itself, in ms:
 * the same fill and stroke drawn here on a surface of the output's size.
 * The daemon is one thread, so this is the stall no one can avoid.
 */
static double costly_raster_ms(void)
{
	static uint32_t px[W * H];
	struct raster_surface s = {px, W, H, W, {0, 0, W, H}, NULL};
	struct raster_style st = raster_style_default();
	struct raster_ctx *ctx = raster_ctx_create();
	struct proto_point *pts = attack_costly_points(W, H);
	struct raster_point *rp = malloc((size_t)PROTO_MAX_POINTS * sizeof(*rp));
	uint32_t n = PROTO_MAX_POINTS;
	struct timespec t0;
	double ms = -1;

	if (ctx && pts && rp) {
		for (uint32_t i = 0; i < n; i++)
			rp[i] = (struct raster_point){pts[i].x, pts[i].y};
		st.color = 0x40ffffff;
		clock_gettime(CLOCK_MONOTONIC, &t0);
		raster_fill_polygon(ctx, &s, rp, &n, 1, &st);
		st.line_width = 3;
		st.cap = RASTER_CAP_ROUND;
		st.join = RASTER_JOIN_ROUND;
		raster_stroke_polyline(ctx, &s, rp, n, true, &st);
		ms = ms_since(&t0);
	}
	free(rp);
	free(pts);
	raster_ctx_destroy(ctx);
	return ms;
}

/*
 * The largest geometry the limits allow is drawn in bands of rows over
 * several loop turns (daemon/band.h): while it is drawn, another client's
 * frame waits for no more than half of what drawing it in one go costs
 * (measured here) on top of the usual bound, and the costly client still
 * gets all of it drawn. tests/hostile/README.md gives the figures.
 */
static void costly_geometry_does_not_stall_others(void)
{
	int ready[2], status = -1;
	double cost = costly_raster_ms();
	pid_t pid;
	char b;

	printf("# the costly requests take the rasterizer %.1f ms\n", cost);
	CHECK(cost >= 0, "rasterizer setup");
	CHECK(pipe(ready) == 0, "pipe");
	pid = fork();
	if (pid == 0)
		costly_child(ready[1]);
	CHECK(pid > 0 && read(ready[0], &b, 1) == 1, "costly client never sent");
	for (int i = 0; i < 3; i++)
		probe_checked(&probe, cost / 2, "during the costly requests");
	waitpid(pid, &status, 0);
	close(ready[0]);
	close(ready[1]);
	CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0, "costly client status %#x", status);
	others_unharmed("a 65,536-point random polygon and polyline");
}

/*
 * The largest layer the cap allows works, one row more is refused, and the
 * daemon's RSS grows by no more than the cap (conn.h: a client holds the
 * input buffer, the event queue and two 4-byte-per-pixel surfaces).
 */
static void memory_cap_holds(void)
{
	struct client *c = open_when_room();
	long rss0 = proc_rss_kb(d.pid), rss1;
	const uint32_t w = 2048;
	uint32_t cap, h, r;

	CHECK(c, "setup");
	if (!c)
		return;
	cap = c->welcome.max_client_memory;
	h = (cap - PROTO_MAX_MESSAGE - (256u << 10)) / (8 * w);
	r = client_layer(c, 0, 0, w, h + 1, 0, true);
	expect_error(c, r, PROTO_ERR_LIMIT, "layer one row over the cap");
	r = client_layer(c, 0, 0, 16384, 16384, 0, true);
	expect_error(c, r, PROTO_ERR_LIMIT, "16384 x 16384 layer");
	client_layer(c, 0, 0, w, h, 0, true);
	client_clear(c, 0x80ffffff);
	CHECK(client_present_wait(c), "%u x %u layer not presented", w, h);
	rss1 = proc_rss_kb(d.pid);
	printf("# a %u x %u layer: daemon RSS %ld -> %ld KiB, cap %u KiB\n", w, h, rss0, rss1,
	       cap >> 10);
	if (proc_rss_exact())
		CHECK(rss1 - rss0 <= (long)(cap >> 10) + 4096, "RSS grew %ld KiB, cap %u KiB",
		      rss1 - rss0, cap >> 10);
	client_close(c);
	others_unharmed("a client at its memory cap");
}

static void daemon_exits_cleanly(void)
{
	CHECK(daemon_stop(&d) == 0, "daemon did not exit with status 0");
}

int main(void)
{
	const char *extra[] = {"--max-clients", "8", NULL};

	signal(SIGPIPE, SIG_IGN);
	if (daemon_start(&d, "64x48", extra) < 0 || probe_open(&probe, &d) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(broken_headers_disconnect);
	RUN(malformed_requests_get_errors);
	RUN(over_limits_get_errors);
	RUN(bad_values_get_errors);
	RUN(half_message_then_stall);
	RUN(request_flood_is_fair);
	RUN(never_reading_client_is_disconnected);
	RUN(killed_mid_message);
	RUN(rapid_connects);
	RUN(one_client_too_many);
	RUN(memory_cap_holds);
	/* Under valgrind this one request alone would take many minutes. */
	if (getenv("RASTERD_WRAPPER"))
		printf("ok - costly_geometry_does_not_stall_others # SKIP under a wrapper\n");
	else
		RUN(costly_geometry_does_not_stall_others);
	printf("# probe: %u frames, slowest %.1f ms (bound %.0f ms)\n", probe.frames, probe.max_ms,
	       probe_bound_ms());
	probe_close(&probe);
	RUN(daemon_exits_cleanly);
	return check_done();
}
