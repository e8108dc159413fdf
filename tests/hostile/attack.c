// SPDX-License-Identifier: MIT
/* The watch child, a new client's welcome, the attacker's answer, the RSS after. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "attack.h"
#include "probe.h"

/* What the parent writes to the watch: stop, or report the window. */
#define WATCH_STOP 'x'
#define WATCH_WINDOW 'w'

double attack_now_ms(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

double attack_scaled(double ms)
{
	return ms * probe_bound_ms() / 250.0;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* The round trips of the watch's frames, kept to sort at the end. */
struct samples {
	double *ms;
	size_t n, cap;
};

static int samples_add(struct samples *s, double ms)
{
	if (s->n == s->cap) {
		size_t cap = s->cap ? 2 * s->cap : 65536;
		double *p = realloc(s->ms, cap * sizeof(*p));

		if (!p)
			return -1;
		s->ms = p;
		s->cap = cap;
	}
	s->ms[s->n++] = ms;
	return 0;
}

/* One frame on c: its round trip in ms, or -1 when PRESENTED did not come. */
static double watch_frame(struct client *c, uint32_t n)
{
	double t0;

	client_clear(c, 0xff000000u | (n * 2654435761u & 0xffffff));
	t0 = attack_now_ms();
	if (client_present_wait(c) == 0)
		return -1;
	return attack_now_ms() - t0;
}

/*
 * Frames until WATCH_STOP (or EOF) comes on stop_fd, answering each
 * WATCH_WINDOW with the window's slowest frame (-1 once frames failed);
 * then the figures go to out_fd. Once a frame has failed it only waits.
 */
static void watch_loop(const struct daemon *d, int stop_fd, int out_fd)
{
	struct samples s = {0};
	struct watch_result r = {0};
	struct client *c = client_open(d);
	double window = 0;
	char cmd;

	if (c)
		client_layer(c, 0, 0, 0, 0, 1 << 30, true);
	r.failed = !c;
	for (;;) {
		ssize_t n = recv(stop_fd, &cmd, 1, r.failed ? 0 : MSG_DONTWAIT);
		double ms;

		if (n == 0 || (n == 1 && cmd == WATCH_STOP) || (n < 0 && errno != EAGAIN))
			break;
		if (n == 1) {
			double reply = r.failed ? -1 : window;

			if (write(out_fd, &reply, sizeof(reply)) != (ssize_t)sizeof(reply))
				_exit(1);
			window = 0;
			continue;
		}
		ms = watch_frame(c, r.frames);
		if (ms < 0 || samples_add(&s, ms) < 0) {
			r.failed++;
			continue;
		}
		r.frames++;
		window = ms > window ? ms : window;
	}
	qsort(s.ms, s.n, sizeof(s.ms[0]), cmp_double);
	if (s.n) {
		r.p99_ms = s.ms[(size_t)((double)s.n * 0.99)];
		r.max_ms = s.ms[s.n - 1];
	}
	if (write(out_fd, &r, sizeof(r)) != (ssize_t)sizeof(r))
		_exit(1);
	client_close(c);
	free(s.ms);
	_exit(0);
}

int watch_start(struct watch *w, const struct daemon *d)
{
	int stop[2], result[2];

	if (socketpair(AF_UNIX, SOCK_STREAM, 0, stop) < 0)
		return -1;
	if (pipe(result) < 0) {
		close(stop[0]);
		close(stop[1]);
		return -1;
	}
	w->pid = fork();
	if (w->pid == 0) {
		close(stop[0]);
		close(result[0]);
		watch_loop(d, stop[1], result[1]);
	}
	close(stop[1]);
	close(result[1]);
	w->stop_fd = stop[0];
	w->result_fd = result[0];
	if (w->pid < 0) {
		close(w->stop_fd);
		close(w->result_fd);
		return -1;
	}
	usleep(200000); /* a few frames before the attack */
	return 0;
}

int watch_window(struct watch *w, double *max_ms)
{
	char cmd = WATCH_WINDOW;

	*max_ms = -1;
	if (write(w->stop_fd, &cmd, 1) != 1 ||
	    read(w->result_fd, max_ms, sizeof(*max_ms)) != (ssize_t)sizeof(*max_ms))
		return -1;
	return *max_ms < 0 ? -1 : 0;
}

int watch_finish(struct watch *w, struct watch_result *r)
{
	char cmd = WATCH_STOP;
	ssize_t n = -1;

	memset(r, 0, sizeof(*r));
	if (write(w->stop_fd, &cmd, 1) == 1)
		n = read(w->result_fd, r, sizeof(*r));
	waitpid(w->pid, NULL, 0);
	close(w->stop_fd);
	close(w->result_fd);
	return n == (ssize_t)sizeof(*r) && r->frames > 0 && !r->failed ? 0 : -1;
}

double attack_welcome_ms(const struct daemon *d)
{
	double t0 = attack_now_ms(), ms;
	struct client *c = client_open(d);

	ms = attack_now_ms() - t0;
	client_close(c);
	return c ? ms : -1;
}

/* Count one ERROR event in *a. */
static void note_error(struct attack_answer *a, const struct proto_event *ev)
{
	uint32_t code = ev->u.error.e.code;

	if (a->errors++ == 0) {
		size_t len = ev->u.error.e.len;

		if (len > PROTO_MAX_ERROR_TEXT)
			len = PROTO_MAX_ERROR_TEXT;
		a->first_code = code;
		memcpy(a->first_text, ev->u.error.text, len);
		a->first_text[len] = '\0';
	}
	if (code != PROTO_ERR_LIMIT && !a->other_code)
		a->other_code = code;
}

int attack_answered(struct client *c, int timeout_ms, struct attack_answer *a)
{
	struct proto_sync sync = {77};
	struct proto_event ev;
	double t0 = attack_now_ms(), left;
	int ret = -1;

	memset(a, 0, sizeof(*a));
	client_send(c, PROTO_SYNC, 0, &sync, sizeof(sync), NULL, 0);
	while ((left = t0 + timeout_ms - attack_now_ms()) > 0 &&
	       (ret = client_next_event(c, &ev, (int)left + 1)) == 1 &&
	       ev.opcode != PROTO_SYNC_DONE) {
		if (ev.opcode == PROTO_ERROR)
			note_error(a, &ev);
	}
	a->ms = attack_now_ms() - t0;
	return ret == 1 && ev.opcode == PROTO_SYNC_DONE ? 0 : -1;
}

long attack_rss_after_kb(const struct daemon *d)
{
	if (!proc_rss_exact())
		return -1;
	usleep(100000);
	return proc_rss_kb(d->pid);
}

struct proto_point *attack_costly_points(uint32_t w, uint32_t h)
{
	struct proto_point *pts = malloc((size_t)PROTO_MAX_POINTS * sizeof(*pts));

	srand(1);
	for (uint32_t i = 0; pts && i < PROTO_MAX_POINTS; i++)
		pts[i] = (struct proto_point){(float)((uint32_t)rand() % (w * 64)) / 64,
					      (float)((uint32_t)rand() % (h * 64)) / 64};
	return pts;
}
