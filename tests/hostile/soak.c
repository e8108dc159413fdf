// SPDX-License-Identifier: MIT
/*
 * Soak: 32 clients each draw and present 10,000 tiny frames (make check,
 * about 15 s) or $RASTERD_SOAK_FRAMES (make soak: 100,000), all in flight
 * together.
 * Every frame must be PRESENTED in order with no ERROR, and the daemon's
 * resident memory and open fds must be the same at the end as after the
 * warm-up.
 */
#include <signal.h>
#include <stdlib.h>
#include <time.h>

#include "check.h"
#include "probe.h"

#define CLIENTS 32
#define WARMUP 100
/* RSS may move by allocator noise, not by a leak per frame. */
#define RSS_SLACK_KB 1024

static struct daemon d;
static struct client *c[CLIENTS];
static long frames = 10000;

static int send_frame(struct client *cl, int i, long n)
{
	struct proto_rect r = {(float)(i % 8 * 8 + n % 6), (float)(i / 8 * 8 + n / 6 % 6), 2, 2};

	if (!client_color(cl, 0xff000000u | (uint32_t)(n * 40503u + (uint32_t)i)) ||
	    !client_send(cl, PROTO_RECT, 0, &r, sizeof(r), NULL, 0) ||
	    !client_send(cl, PROTO_PRESENT, 0, NULL, 0, NULL, 0))
		return -1;
	return 0;
}

/* The next event must be PRESENTED for frame n. */
static int wait_presented(struct client *cl, long n)
{
	struct proto_event ev;

	if (client_next_event(cl, &ev, 10000) != 1)
		return -1;
	if (ev.opcode == PROTO_ERROR)
		printf("#   ERROR %s for request %u\n", proto_error_name(ev.u.error.e.code),
		       ev.u.error.e.request);
	return ev.opcode == PROTO_PRESENTED && ev.u.presented.frame == n ? 0 : -1;
}

/* Rounds [from, to): every client sends a frame, then every client waits for it. */
static int run_rounds(long from, long to)
{
	for (long n = from; n < to; n++) {
		for (int i = 0; i < CLIENTS; i++) {
			if (send_frame(c[i], i, n) < 0)
				return -1;
		}
		for (int i = 0; i < CLIENTS; i++) {
			if (wait_presented(c[i], n + 1) < 0) {
				printf("#   client %d frame %ld not presented in order\n", i,
				       n + 1);
				return -1;
			}
		}
	}
	return 0;
}

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec / 1e9;
}

static void soak_is_stable(void)
{
	long rss0, rss1;
	int fds0, fds1;
	double t0;

	for (int i = 0; i < CLIENTS; i++) {
		c[i] = client_open(&d);
		CHECK(c[i], "client %d", i);
		if (!c[i])
			return;
		client_layer(c[i], i % 8 * 8, i / 8 * 8, 8, 8, i, true);
	}
	CHECK(run_rounds(0, WARMUP) == 0, "warm-up");
	rss0 = proc_rss_kb(d.pid);
	fds0 = proc_fd_count(d.pid);
	t0 = now_s();
	CHECK(run_rounds(WARMUP, frames) == 0, "soak");
	rss1 = proc_rss_kb(d.pid);
	fds1 = proc_fd_count(d.pid);
	printf("# %d clients x %ld frames in %.1f s; daemon RSS %ld -> %ld KiB, fds %d -> %d\n",
	       CLIENTS, frames, now_s() - t0, rss0, rss1, fds0, fds1);
	CHECK(rss1 - rss0 <= RSS_SLACK_KB, "RSS grew by %ld KiB", rss1 - rss0);
	CHECK(fds1 == fds0, "fds %d -> %d", fds0, fds1);
	for (int i = 0; i < CLIENTS; i++)
		client_close(c[i]);
}

static void daemon_exits_cleanly(void)
{
	CHECK(daemon_stop(&d) == 0, "daemon did not exit with status 0");
}

int main(void)
{
	const char *extra[] = {"--max-clients", "32", NULL};
	const char *env = getenv("RASTERD_SOAK_FRAMES");

	if (env && atol(env) > WARMUP)
		frames = atol(env);
	signal(SIGPIPE, SIG_IGN);
	if (daemon_start(&d, "64x32", extra) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(soak_is_stable);
	RUN(daemon_exits_cleanly);
	return check_done();
}
