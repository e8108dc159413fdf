// SPDX-License-Identifier: MIT
/*
 * A connection's life against the real daemon, each case with its
 * documented outcome (tests/hostile/README.md): a layer offset past ±2^24
 * is refused, INT32_MIN included; connections that never complete HELLO
 * lose their slot after the handshake timeout, and one user can be held to
 * a share of the slots; after a half-close the daemon carries out what it
 * received and delivers what it owes, then closes, without spinning
 * meanwhile; and SIGTERM ends it promptly in the middle of a long draw.
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "attack.h"
#include "probe.h"

#define W 800
#define H 480
#define MAX_CLIENTS 8
#define HELLO_TIMEOUT_MS 500
#define OFFSET_MAX (1 << 24)
#define FRAMES 20
/* What probe_bound_ms() allows without ASan or a wrapper; the ratio scales the bounds here. */
#define PROBE_PLAIN_BOUND_MS 250.0
#define SIGTERM_BOUND_MS 100.0

static double now_ms(void)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec * 1e3 + (double)t.tv_nsec / 1e6;
}

/* 1, or 4 under ASan and 20 under $RASTERD_WRAPPER, like probe_bound_ms(). */
static double time_scale(void)
{
	return probe_bound_ms() / PROBE_PLAIN_BOUND_MS;
}

/*
 * The daemon's CPU time in ns and the times it was scheduled in, from
 * /proc/PID/schedstat: a busy loop shows in the first, needless wake-ups
 * in the second. 0 or -1.
 */
static int sched_stat(pid_t pid, unsigned long long *cpu_ns, unsigned long long *runs)
{
	char path[64];
	unsigned long long wait_ns;
	FILE *f;
	int n;

	snprintf(path, sizeof(path), "/proc/%d/schedstat", (int)pid);
	f = fopen(path, "r");
	if (!f)
		return -1;
	n = fscanf(f, "%llu %llu %llu", cpu_ns, &wait_ns, runs);
	fclose(f);
	return n == 3 ? 0 : -1;
}

/* The daemon stays idle for ms: little CPU and at most max_runs wake-ups. */
static void stays_idle(pid_t pid, int ms, unsigned long long max_runs, const char *what)
{
	unsigned long long cpu0, runs0, cpu1, runs1;

	if (sched_stat(pid, &cpu0, &runs0) < 0) {
		printf("# no /proc/%d/schedstat: %s not measured\n", (int)pid, what);
		return;
	}
	usleep((useconds_t)ms * 1000);
	CHECK(sched_stat(pid, &cpu1, &runs1) == 0, "schedstat");
	printf("# %s: %.2f ms of CPU and %llu wake-ups in %d ms\n", what,
	       (double)(cpu1 - cpu0) / 1e6, runs1 - runs0, ms);
	CHECK_TIME(cpu1 - cpu0 < 20000000ull, "%s: %.1f ms of CPU in %d ms", what,
		   (double)(cpu1 - cpu0) / 1e6, ms);
	CHECK(runs1 - runs0 <= max_runs, "%s: %llu wake-ups in %d ms", what, runs1 - runs0, ms);
}

static int start(struct daemon *d, const char *const *extra)
{
	int ret = daemon_start(d, "800x480", extra);

	CHECK(ret == 0, "daemon start");
	return ret;
}

static void stop(struct daemon *d)
{
	CHECK(daemon_stop(d) == 0, "daemon did not exit with status 0");
}

/* The next event is ERROR {0, LIMIT, text}, then the daemon closes the connection. */
static void refused(struct client *c, const char *text)
{
	struct proto_event ev;
	int ret;

	CHECK(c, "connect");
	if (!c)
		return;
	ret = client_next_event(c, &ev, 5000);
	CHECK(ret == 1 && ev.opcode == PROTO_ERROR, "no ERROR when refused (%d)", ret);
	if (ret == 1 && ev.opcode == PROTO_ERROR) {
		CHECK(ev.u.error.e.request == 0 && ev.u.error.e.code == PROTO_ERR_LIMIT,
		      "refusal is ERROR {%u, %s}", ev.u.error.e.request,
		      proto_error_name(ev.u.error.e.code));
		CHECK(ev.u.error.e.len == strlen(text) &&
			      memcmp(ev.u.error.text, text, strlen(text)) == 0,
		      "refusal says '%.*s', not '%s'", (int)ev.u.error.e.len, ev.u.error.text,
		      text);
	}
	CHECK(client_next_event(c, &ev, 5000) == 0, "refused connection not closed");
	client_close(c);
}

/* Wait until what the daemon sends to fd stops growing: its socket is full. */
static void wait_until_full(int fd)
{
	int prev = -1, n = 0;

	for (int i = 0; i < 100; i++) {
		if (ioctl(fd, FIONREAD, &n) < 0 || (n > 0 && n == prev))
			return;
		prev = n;
		usleep((useconds_t)(20000 * time_scale()));
	}
}

/* Requests put together to go out in one write. */
struct batch {
	uint8_t buf[4096];
	size_t len;
	uint32_t requests;
};

static uint32_t batch_add(struct batch *b, uint16_t opcode, const void *payload, size_t len)
{
	size_t n = proto_encode(b->buf + b->len, sizeof(b->buf) - b->len, opcode, 0, payload, len,
				NULL, 0);

	CHECK(n > 0, "batch full");
	b->len += n;
	return ++b->requests;
}

static void batch_hello(struct batch *b)
{
	struct proto_hello h = {PROTO_VERSION};

	batch_add(b, PROTO_HELLO, &h, sizeof(h));
}

/* Connect, send b in one write, shut the write side: the connection or NULL. */
static struct client *send_then_half_close(const struct daemon *d, const struct batch *b)
{
	struct client *c = client_connect(d);

	CHECK(c, "connect");
	if (c && (client_send_raw(c, b->buf, b->len) < 0 || shutdown(c->fd, SHUT_WR) < 0)) {
		CHECK(0, "send and shutdown");
		client_close(c);
		return NULL;
	}
	return c;
}

/*
 * SET_LAYER offsets: ±2^24 work, one more is refused with BAD_VALUE, and so
 * is INT32_MIN, whose absolute value does not exist in 32 bits.
 */
static void layer_offsets_are_bounded(void)
{
	static const int32_t bad[] = {OFFSET_MAX + 1, -OFFSET_MAX - 1, INT32_MAX, INT32_MIN};
	struct daemon d;
	struct client *c;
	struct proto_event ev;

	if (start(&d, NULL) < 0 || !(c = client_open(&d)))
		return;
	for (size_t i = 0; i < 2 * sizeof(bad) / sizeof(bad[0]); i++) {
		int32_t v = bad[i / 2], x = i % 2 ? 0 : v, y = i % 2 ? v : 0;
		uint32_t r = client_layer(c, x, y, 16, 16, 0, true);
		int ret;

		client_send(c, PROTO_SYNC, 0, &(struct proto_sync){r}, sizeof(struct proto_sync),
			    NULL, 0);
		ret = client_next_event(c, &ev, 5000);
		CHECK(ret == 1 && ev.opcode == PROTO_ERROR && ev.u.error.e.request == r &&
			      ev.u.error.e.code == PROTO_ERR_BAD_VALUE,
		      "SET_LAYER at (%d, %d) not refused with BAD_VALUE (got %s)", x, y,
		      ret == 1 ? proto_opcode_name(ev.opcode) : "nothing");
		if (ret == 1 && ev.opcode == PROTO_ERROR)
			client_wait(c, PROTO_SYNC_DONE, &ev, 5000);
	}
	client_layer(c, -OFFSET_MAX, OFFSET_MAX, 16, 16, 0, true);
	client_layer(c, OFFSET_MAX, -OFFSET_MAX, 16, 16, 0, true);
	CHECK(client_next_event(c, &ev, 200) < 0, "offsets of ±2^24 refused");
	CHECK(client_present_wait(c), "no frame after the offsets");
	client_close(c);
	stop(&d);
}

/*
 * Connections that never send HELLO fill every slot: a new client is
 * refused, but after the handshake timeout they are closed (ERROR STATE,
 * then EOF) and a new client is welcomed. Waiting for a deadline costs no
 * wake-ups but the deadline's; a welcomed client keeps its slot.
 */
static void idle_connections_lose_their_slots(void)
{
	const char *extra[] = {"--max-clients", "8", "--hello-timeout", "500", NULL};
	struct client *idle[MAX_CLIENTS], *c;
	struct proto_event ev;
	double t0, gone, first = 1e9, last = 0;
	int n = 0;
	struct daemon d;

	if (start(&d, extra) < 0)
		return;
	t0 = now_ms();
	for (int i = 0; i < MAX_CLIENTS; i++)
		n += (idle[i] = client_connect(&d)) != NULL;
	CHECK(n == MAX_CLIENTS, "only %d of %d connections", n, MAX_CLIENTS);
	refused(client_connect(&d), "too many clients");
	stays_idle(d.pid, HELLO_TIMEOUT_MS / 2, 3, "waiting for the handshakes");
	for (int i = 0; i < MAX_CLIENTS; i++) {
		int ret;

		if (!idle[i])
			continue;
		while ((ret = client_next_event(idle[i], &ev, 2000 * (int)time_scale())) == 1)
			CHECK(ev.opcode == PROTO_ERROR && ev.u.error.e.request == 0 &&
				      ev.u.error.e.code == PROTO_ERR_STATE,
			      "idle connection got %s", proto_opcode_name(ev.opcode));
		gone = now_ms() - t0;
		CHECK(ret == 0, "idle connection %d not closed after %.0f ms", i, gone);
		first = gone < first ? gone : first;
		last = gone > last ? gone : last;
		client_close(idle[i]);
	}
	printf("# idle connections closed %.0f to %.0f ms after connecting (timeout %d ms)\n",
	       first, last, HELLO_TIMEOUT_MS);
	CHECK(first >= HELLO_TIMEOUT_MS - 2, "closed after %.0f ms, before the timeout", first);
	CHECK_TIME(last <= HELLO_TIMEOUT_MS + probe_bound_ms(), "closed only after %.0f ms", last);
	c = client_open(&d);
	CHECK(c, "no client welcomed after the idle ones were closed");
	stays_idle(d.pid, HELLO_TIMEOUT_MS + 100, 2, "no handshake pending");
	CHECK(c && client_sync(c) == 0, "a welcomed client lost its connection");
	client_close(c);
	stop(&d);
}

/* With --max-clients-per-uid 2, a third client of the same user is refused. */
static void one_user_gets_its_share(void)
{
	const char *extra[] = {"--max-clients", "8", "--max-clients-per-uid", "2", NULL};
	struct client *c[2], *again = NULL;
	struct daemon d;

	if (start(&d, extra) < 0)
		return;
	c[0] = client_open(&d);
	c[1] = client_open(&d);
	CHECK(c[0] && c[1], "two clients of one user not welcomed");
	refused(client_connect(&d), "too many clients for this user");
	client_close(c[0]);
	for (int i = 0; i < 100 && !again; i++) {
		usleep(20000);
		again = client_open(&d);
	}
	CHECK(again, "no room for the user after one of its clients left");
	CHECK(c[1] && client_sync(c[1]) == 0, "the other client lost its connection");
	client_close(again);
	client_close(c[1]);
	stop(&d);
}

/* Events of c until EOF: frames are counted in *presented (checked in order), tokens in *synced. */
static int events_until_eof(struct client *c, uint32_t *presented, uint32_t *synced,
			    uint32_t *errors)
{
	struct proto_event ev;
	int ret;

	while ((ret = client_next_event(c, &ev, 5000 * (int)time_scale())) == 1) {
		if (ev.opcode == PROTO_PRESENTED) {
			CHECK(ev.u.presented.frame == *presented + 1, "PRESENTED %u after %u",
			      ev.u.presented.frame, *presented);
			*presented = ev.u.presented.frame;
		} else if (ev.opcode == PROTO_SYNC_DONE) {
			*synced = ev.u.sync_done.token;
		} else if (ev.opcode == PROTO_ERROR) {
			CHECK(errors, "ERROR %s: %.*s", proto_error_name(ev.u.error.e.code),
			      (int)ev.u.error.e.len, ev.u.error.text);
			if (errors)
				*errors = ev.u.error.e.request << 8 | ev.u.error.e.code;
		} else {
			CHECK(ev.opcode == PROTO_WELCOME, "unexpected %s",
			      proto_opcode_name(ev.opcode));
		}
	}
	return ret;
}

/* HELLO, 20 frames and SYNC in one write, then a half-close: all answered, then EOF. */
static void half_close_keeps_frames_and_sync(const struct daemon *d)
{
	static struct batch b;
	struct client *c;
	uint32_t presented = 0, synced = 0;

	b = (struct batch){0};
	batch_hello(&b);
	for (uint32_t i = 0; i < FRAMES; i++) {
		batch_add(&b, PROTO_CLEAR, &(struct proto_clear){0xff000000 | i * 0x0b0b0b},
			  sizeof(struct proto_clear));
		batch_add(&b, PROTO_PRESENT, NULL, 0);
	}
	batch_add(&b, PROTO_SYNC, &(struct proto_sync){77}, sizeof(struct proto_sync));
	c = send_then_half_close(d, &b);
	if (!c)
		return;
	CHECK(events_until_eof(c, &presented, &synced, NULL) == 0, "no EOF");
	CHECK(presented == FRAMES, "%u of %d frames PRESENTED", presented, FRAMES);
	CHECK(synced == 77, "no SYNC_DONE");
	client_close(c);
}

/* SNAPSHOT of the whole output, then a half-close: every band arrives, then EOF. */
static void half_close_keeps_snapshot(const struct daemon *d, bool stall)
{
	static struct batch b;
	struct proto_event ev;
	struct client *c;
	uint64_t pixels = 0;
	uint32_t last = 0, bands = 0;
	int ret;

	b = (struct batch){0};
	batch_hello(&b);
	batch_add(&b, PROTO_SNAPSHOT, &(struct proto_snapshot){0, 0, 0, 0},
		  sizeof(struct proto_snapshot));
	c = send_then_half_close(d, &b);
	if (!c)
		return;
	/* With the socket full the daemon waits for it to drain: no read interest, no busy loop. */
	if (stall) {
		wait_until_full(c->fd);
		stays_idle(d->pid, 300, 3, "a half-closed client that does not read");
	}
	while ((ret = client_next_event(c, &ev, 5000 * (int)time_scale())) == 1) {
		if (ev.opcode != PROTO_SNAPSHOT_DATA)
			continue;
		CHECK(!last, "band after the last");
		CHECK(ev.u.snapshot.d.w == W && ev.u.snapshot.d.total_h == H, "band %u x %u of %u",
		      ev.u.snapshot.d.w, ev.u.snapshot.d.h, ev.u.snapshot.d.total_h);
		pixels += (uint64_t)ev.u.snapshot.d.w * ev.u.snapshot.d.h;
		last = ev.flags & PROTO_SNAPSHOT_LAST;
		bands++;
	}
	CHECK(ret == 0, "no EOF after the snapshot");
	CHECK(pixels == (uint64_t)W * H && last, "%u bands, %llu of %d pixels, last %s", bands,
	      (unsigned long long)pixels, W * H, last ? "flagged" : "missing");
	client_close(c);
}

/*
 * A bad request before the half-close gets its ERROR, the SYNC after it
 * its SYNC_DONE; the incomplete message at the end is dropped.
 */
static void half_close_keeps_errors(const struct daemon *d)
{
	static struct batch b;
	struct client *c;
	uint32_t presented = 0, synced = 0, error = 0, bad;

	b = (struct batch){0};
	batch_hello(&b);
	bad = batch_add(&b, PROTO_SET_AA, &(struct proto_set_aa){PROTO_AA_COUNT, 0},
			sizeof(struct proto_set_aa));
	batch_add(&b, PROTO_SYNC, &(struct proto_sync){5}, sizeof(struct proto_sync));
	batch_add(&b, PROTO_CLEAR, &(struct proto_clear){0xffffffff}, sizeof(struct proto_clear));
	b.len -= 4; /* the CLEAR's header arrives, not its payload */
	c = send_then_half_close(d, &b);
	if (!c)
		return;
	CHECK(events_until_eof(c, &presented, &synced, &error) == 0, "no EOF");
	CHECK(error == (bad << 8 | PROTO_ERR_BAD_VALUE), "no ERROR {%u, BAD_VALUE} (%#x)", bad,
	      error);
	CHECK(synced == 5, "no SYNC_DONE after the ERROR");
	client_close(c);
}

static void half_close_delivers_what_is_owed(void)
{
	struct daemon d;

	if (start(&d, NULL) < 0)
		return;
	half_close_keeps_frames_and_sync(&d);
	half_close_keeps_snapshot(&d, false);
	half_close_keeps_snapshot(&d, true);
	half_close_keeps_errors(&d);
	stop(&d);
}

/*
 * A child sends the costliest geometry the limits allow, drawn band by
 * band: a polygon of them, or (stroke) a closed width-3 round polyline;
 * then it waits for the daemon to end.
 */
static void costly_child(const struct daemon *d, int ready_fd, bool stroke)
{
	struct client *c = client_open(d);
	struct proto_point *pts = attack_costly_points(W, H);
	uint32_t n = PROTO_MAX_POINTS, poly[2] = {1, PROTO_MAX_POINTS};
	struct proto_set_stroke st = {3, PROTO_CAP_ROUND, PROTO_JOIN_ROUND, 4};
	struct proto_set_aa aa = {PROTO_AA_EXACT, 0};
	struct proto_polyline pl = {n};
	struct proto_event ev;
	int ret;

	if (!c || !pts)
		_exit(1);
	client_send(c, PROTO_SET_AA, 0, &aa, sizeof(aa), NULL, 0);
	client_color(c, 0x40ffffff);
	client_send(c, PROTO_SET_STROKE, 0, &st, sizeof(st), NULL, 0);
	if (stroke)
		client_send(c, PROTO_POLYLINE, PROTO_POLYLINE_CLOSED, &pl, sizeof(pl), pts,
			    (size_t)n * sizeof(*pts));
	else
		client_send(c, PROTO_POLYGON, 0, poly, sizeof(poly), pts, (size_t)n * sizeof(*pts));
	client_send(c, PROTO_SYNC, 0, &(struct proto_sync){1}, sizeof(struct proto_sync), NULL, 0);
	if (write(ready_fd, "s", 1) != 1)
		_exit(1);
	ret = client_wait(c, PROTO_SYNC_DONE, &ev, 600000);
	/* 3: the daemon ended before the draw did, as it should here. */
	_exit(ret == 0 ? 3 : ret == 1 ? 0 : 2);
}

/* The exit status of d's daemon within 20 s after SIGTERM, and in *ms how long it took. */
static int sigterm_exit(struct daemon *d, double *ms)
{
	double t0 = now_ms();
	int status = -1;

	kill(d->pid, SIGTERM);
	for (int i = 0; i < 20000; i++) {
		if (waitpid(d->pid, &status, WNOHANG) == d->pid)
			break;
		usleep(1000);
	}
	*ms = now_ms() - t0;
	if (status == -1) {
		kill(d->pid, SIGKILL);
		waitpid(d->pid, NULL, 0);
	}
	daemon_cleanup(d);
	return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/*
 * SIGTERM at delay_ms[0..n) into a long draw: the daemon reads its
 * signalfd between bands, draws no band more and exits with 0 within
 * SIGTERM_BOUND_MS (scaled like probe_bound_ms()).
 */
static void sigterm_during(bool stroke, const int *delay_ms, size_t n)
{
	double bound = SIGTERM_BOUND_MS * time_scale(), worst = 0;

	for (size_t i = 0; i < n; i++) {
		int ready[2], status = -1, code;
		struct daemon d;
		double ms;
		pid_t pid;
		char b;

		if (start(&d, NULL) < 0 || pipe(ready) < 0)
			return;
		pid = fork();
		if (pid == 0)
			costly_child(&d, ready[1], stroke);
		CHECK(pid > 0 && read(ready[0], &b, 1) == 1, "costly client never sent");
		usleep((useconds_t)delay_ms[i] * 1000);
		code = sigterm_exit(&d, &ms);
		waitpid(pid, &status, 0);
		close(ready[0]);
		close(ready[1]);
		printf("# SIGTERM %d ms into the %s: exit after %.1f ms\n", delay_ms[i],
		       stroke ? "stroke" : "fill", ms);
		CHECK(code == 0, "exit status %d", code);
		CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 3,
		      "the draw was not in progress at SIGTERM (client status %#x)", status);
		worst = ms > worst ? ms : worst;
	}
	CHECK_TIME(worst <= bound, "exit took %.1f ms after SIGTERM, bound %.0f ms", worst, bound);
}

/* A 65,536-point polygon with exact AA is drawn in bands of a few tens of ms. */
static void sigterm_during_a_long_fill_is_prompt(void)
{
	static const int delay_ms[] = {80, 200, 350};

	sigterm_during(false, delay_ms, sizeof(delay_ms) / sizeof(delay_ms[0]));
}

int main(void)
{
	signal(SIGPIPE, SIG_IGN);
	RUN(layer_offsets_are_bounded);
	RUN(idle_connections_lose_their_slots);
	RUN(one_user_gets_its_share);
	RUN(half_close_delivers_what_is_owed);
	RUN(sigterm_during_a_long_fill_is_prompt);
	return check_done();
}
