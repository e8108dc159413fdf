/* SPDX-License-Identifier: MIT */
/*
 * rasterload: the rasterd side of the end-to-end bench, a client that loads
 * a running daemon through librasterd.
 *
 *   rasterload [--socket PATH] throughput TEST X11PERF_RATE [SECONDS] [float]
 *	Draw TEST's objects (see objects.h) for about SECONDS (default 2),
 *	as int16 points (as floats with "float" or a daemon without RD_CAPS_I16),
 *	best of 3 runs after calibration, each run ended by a round trip so
 *	all of it was drawn; print objects per second beside x11perf's rate.
 *   rasterload [--socket PATH] latency [FRAMES]
 *	FRAMES (default 200) times: damage the whole display (a clear), wait
 *	until drawn, time a SYNC round trip, then time rd_present() until
 *	the PRESENTED event arrives; the same with 1% of it damaged (a
 *	rectangle), in blocks of frames of each in turn. Print the medians
 *	beside a memcpy of a frame, and how
 *	much cheaper the 1% present's work is: its round trip less the
 *	SYNC's, the floor any answered request pays, against the full one's.
 *
 * Times are wall-clock (CLOCK_MONOTONIC): the work happens in the daemon.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "objects.h"
#include "rasterd.h"

#define RUNS 3
#define MAX_FRAMES 1000
#define BLOCK 10 /* frames of one damage in a row (cmd_latency) */
#define WARM 2	 /* of which not counted */
#define BLACK 0xff000000u
#define WHITE 0xffffffffu

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

static double median(double *v, size_t n)
{
	qsort(v, n, sizeof(*v), cmp_double);
	return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

/* Seconds to draw reps repetitions, alternating black and white, synced. */
static int time_reps(struct rd_conn *c, const struct objects *o, uint64_t reps, double *s)
{
	double t0 = now_s();
	int err = 0;

	for (uint64_t i = 0; i < reps && !err; i++)
		err = objects_draw(c, o, i % 2 ? WHITE : BLACK);
	if (!err)
		err = rd_sync(c, NULL);
	*s = now_s() - t0;
	return err;
}

/* Objects per second: the best of RUNS runs of about seconds each. */
static int throughput(struct rd_conn *c, const struct objects *o, double seconds, double *rate)
{
	uint64_t reps = 1;
	double s, best = 0;
	int err = rd_set_aa(c, o->antialiased ? RD_AA_EXACT : RD_AA_NONE, 0);

	if (!err)
		err = rd_set_stroke(c, 0, RD_CAP_BUTT, RD_JOIN_MITER, 4);
	while (!err && !(err = time_reps(c, o, reps, &s)) && s < 0.1)
		reps *= 4;
	if (err)
		return err;
	reps = (uint64_t)(reps * seconds / s) + 1;
	for (int run = 0; run < RUNS && !err; run++) {
		err = time_reps(c, o, reps, &s);
		if (!err && reps * o->count / s > best)
			best = reps * o->count / s;
	}
	*rate = best;
	if (!err) { /* show the last run to whoever looks at the display */
		int64_t frame = rd_present(c);

		err = frame < 0 ? (int)frame : 0;
	}
	return err;
}

static int cmd_throughput(struct rd_conn *c, int argc, char **argv)
{
	struct objects *o = argc >= 2 ? objects_create(argv[0]) : NULL;
	double x11 = argc >= 2 ? strtod(argv[1], NULL) : 0;
	double seconds = argc >= 3 ? strtod(argv[2], NULL) : 2;
	double rate;
	int err;

	if (!o)
		return -EINVAL;
	o->int16 = (argc < 4 || strcmp(argv[3], "float")) && (rd_info(c)->caps & RD_CAPS_I16);
	err = throughput(c, o, seconds, &rate);
	if (!err && o->target > 0)
		printf("e2e test=%s points=%s x11perf_per_s=%.0f rasterd_per_s=%.0f ratio=%.2f "
		       "target=%g pass=%s\n",
		       o->name, o->int16 ? "int16" : "float", x11, rate, x11 > 0 ? rate / x11 : 0, o->target,
		       x11 > 0 && rate >= o->target * x11 ? "yes" : "no");
	else if (!err)
		printf("e2e test=%s points=%s x11perf_per_s=%.0f rasterd_per_s=%.0f ratio=%.2f\n",
		       o->name, o->int16 ? "int16" : "float", x11, rate, x11 > 0 ? rate / x11 : 0);
	objects_destroy(o);
	return err;
}

/* Median ms of a memcpy of one frame of the display's size in XRGB8888. */
static double memcpy_ms(size_t bytes)
{
	char *a = malloc(bytes), *b = malloc(bytes);
	double t[21];

	if (!a || !b) {
		free(a);
		free(b);
		return 0;
	}
	memset(a, 1, bytes);
	memset(b, 2, bytes);
	for (int i = 0; i < 21; i++) {
		double t0 = now_s();

		memcpy(i % 2 ? a : b, i % 2 ? b : a, bytes);
		t[i] = (now_s() - t0) * 1e3;
	}
	free(a);
	free(b);
	return median(t, 21);
}

/* Milliseconds of a SYNC round trip: what every request answered costs beside its work. */
static int sync_ms(struct rd_conn *c, double *ms)
{
	double t0 = now_s();
	int err = rd_sync(c, NULL);

	*ms = (now_s() - t0) * 1e3;
	return err;
}

/* One frame's times: present -> presented, a SYNC's round trip just before, to the screen. */
struct present_times {
	double ms, rtt_ms, screen_ms;
};

/*
 * Damage (the whole display or 1% of it), sync, time a SYNC round trip,
 * then time present -> presented.
 */
static int present_once(struct rd_conn *c, bool full, int i, struct present_times *t)
{
	const struct rd_info *info = rd_info(c);
	uint64_t on_screen;
	double t0;
	int64_t frame;
	int err;

	err = rd_set_color(c, i % 2 ? WHITE : BLACK);
	if (!err)
		err = full ? rd_clear(c, i % 2 ? WHITE : BLACK)
			   : rd_rect(c, 0, 0, info->width / 10.0f, info->height / 10.0f);
	if (!err)
		err = rd_sync(c, NULL);
	if (!err)
		err = sync_ms(c, &t->rtt_ms);
	t0 = now_s();
	frame = err ? err : rd_present(c);
	if (frame < 0)
		return (int)frame;
	err = rd_wait_presented(c, (uint32_t)frame, 2000);
	t->ms = (now_s() - t0) * 1e3;
	rd_presented(c, &on_screen);
	t->screen_ms = on_screen * 1e-6 - t0 * 1e3;
	return err;
}

/* Medians of a damage's frames: the round trip, the SYNC's, to the screen; work_ms is set later. */
struct present_medians {
	double ms, rtt_ms, work_ms, screen_ms;
};

static struct present_medians present_medians(const struct present_times *t, int n)
{
	double v[3][MAX_FRAMES];

	for (int i = 0; i < n; i++) {
		v[0][i] = t[i].ms;
		v[1][i] = t[i].rtt_ms;
		v[2][i] = t[i].screen_ms;
	}
	return (struct present_medians){median(v[0], n), median(v[1], n), 0, median(v[2], n)};
}

static void print_latency(const char *damage, const struct rd_info *info, int frames,
			  const struct present_medians *m, double copy)
{
	printf("e2e test=latency damage=%s size=%ux%u frames=%d ms=%.3f rtt_ms=%.3f work_ms=%.3f "
	       "screen_ms=%.3f memcpy_ms=%.3f ratio=%.2f\n",
	       damage, info->width, info->height, frames, m->ms, m->rtt_ms, m->work_ms,
	       m->screen_ms, copy, m->ms / copy);
}

/*
 * Frames of full and of 1% damage in blocks of BLOCK, in turn, so that both
 * see the same load; the first WARM of a block are not counted, since a
 * frame repairs what the frames before it damaged too (the first 1% frame
 * after full ones is a full one). Then how much cheaper the daemon's work
 * for a 1% present is: the present round trip less a SYNC's (the lesser
 * median of the SYNCs taken just before each present).
 */
static int cmd_latency(struct rd_conn *c, int argc, char **argv)
{
	int frames = argc >= 1 ? atoi(argv[0]) : 200;
	const struct rd_info *info = rd_info(c);
	static struct present_times full[MAX_FRAMES], small[MAX_FRAMES];
	struct present_medians mf, ms;
	double copy, cheaper, floor_ms;
	int err = 0;

	if (frames < 1 || frames > MAX_FRAMES)
		return -EINVAL;
	for (int i = 0; i < frames && !err; i += BLOCK - WARM) {
		for (int k = 0; k < 2 * BLOCK && !err; k++) {
			struct present_times *t = k < BLOCK ? full : small, dummy;
			int j = i + k % BLOCK - WARM;

			err = present_once(c, k < BLOCK, k, j >= i && j < frames ? &t[j] : &dummy);
		}
	}
	if (err)
		return err;
	copy = memcpy_ms((size_t)info->width * info->height * 4);
	mf = present_medians(full, frames);
	ms = present_medians(small, frames);
	/*
	 * The floor is the lesser of the two SYNC medians: under load a SYNC
	 * after a full frame can wait for the daemon's leftover work of that
	 * frame, which is no part of the socket's round trip.
	 */
	floor_ms = mf.rtt_ms < ms.rtt_ms ? mf.rtt_ms : ms.rtt_ms;
	mf.work_ms = mf.ms - floor_ms;
	ms.work_ms = ms.ms - floor_ms;
	print_latency("full", info, frames, &mf, copy);
	print_latency("1%", info, frames, &ms, copy);
	cheaper = ms.work_ms > 0 ? mf.work_ms / ms.work_ms : 0;
	printf("e2e test=present_damage full_work_ms=%.4f small_work_ms=%.4f "
	       "round_trip_ratio=%.2f cheaper=%.1f target=20 pass=%s\n",
	       mf.work_ms, ms.work_ms, mf.ms / ms.ms, cheaper, cheaper >= 20 ? "yes" : "no");
	return 0;
}

int main(int argc, char **argv)
{
	const char *socket = NULL;
	struct rd_conn *c;
	int err;

	if (argc >= 3 && !strcmp(argv[1], "--socket")) {
		socket = argv[2];
		argc -= 2;
		argv += 2;
	}
	if (argc < 2) {
		fprintf(stderr, "usage: rasterload [--socket PATH] throughput TEST X11PERF_RATE "
				"[SECONDS] [float] | latency [FRAMES]\n");
		return 2;
	}
	err = rd_connect(socket, &c);
	if (err) {
		fprintf(stderr, "rasterload: connect: %s\n", strerror(-err));
		return 1;
	}
	if (!strcmp(argv[1], "throughput"))
		err = cmd_throughput(c, argc - 2, argv + 2);
	else if (!strcmp(argv[1], "latency"))
		err = cmd_latency(c, argc - 2, argv + 2);
	else
		err = -EINVAL;
	if (err)
		fprintf(stderr, "rasterload: %s: %s\n", argv[1], strerror(-err));
	rd_disconnect(c);
	return err ? 1 : 0;
}
