// SPDX-License-Identifier: MIT
/*
 * rasterctl events (watch.h): the panel's events printed as they come, the
 * two queues of librasterd merged back into their order of arrival.
 */
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include "watch.h"

/* Events taken from the library and not yet printed: one of each kind at most. */
struct pending {
	struct rd_input in;
	struct rd_power pw;
	bool have_in, have_pw;
};

static const char *reason_name(enum rd_power_reason r)
{
	switch (r) {
	case RD_POWER_REQUEST:
		return "request";
	case RD_POWER_IDLE:
		return "idle";
	default:
		return "wake";
	}
}

static void print_input(const struct rd_input *in)
{
	printf("input %u %s %s %llu\n", in->button, in->name[0] ? in->name : "-",
	       in->pressed ? "pressed" : "released", (unsigned long long)in->time_ns);
}

static void print_power(const struct rd_power *pw)
{
	char bright[12] = "none";

	if (pw->brightness != RD_BRIGHTNESS_NONE)
		snprintf(bright, sizeof(bright), "%d", (int)pw->brightness);
	printf("power blanked=%d brightness=%s reason=%s\n", pw->blanked, bright,
	       reason_name(pw->reason));
}

/*
 * Print the queued events, the one that came first (lower seq) first,
 * until *left reaches 0 (when limited): 0, or -errno when standard output
 * failed.
 */
static int print_queued(struct rd_conn *c, struct pending *p, bool limited, uint64_t *left)
{
	while (!limited || *left) {
		if (!p->have_in)
			p->have_in = rd_next_input(c, &p->in) == 1;
		if (!p->have_pw)
			p->have_pw = rd_next_power(c, &p->pw) == 1;
		if (!p->have_in && !p->have_pw)
			return 0;
		if (p->have_in && (!p->have_pw || p->in.seq < p->pw.seq)) {
			print_input(&p->in);
			p->have_in = false;
		} else {
			print_power(&p->pw);
			p->have_pw = false;
		}
		if (fflush(stdout) == EOF)
			return -errno;
		if (limited)
			(*left)--;
	}
	return 0;
}

/* Subscribe and wait for the answer: 0, 1 when refused (reported), or a fatal error. */
static int subscribe(struct rd_conn *c)
{
	struct rd_error e = {0};
	int ret = rd_subscribe(c, RD_EVENT_ALL);

	if (ret == 0)
		ret = rd_sync(c, &e);
	if (ret < 0 && e.request) {
		fprintf(stderr, "rasterctl: events: refused (%s): %s\n", strerror(-ret), e.message);
		return 1;
	}
	return ret;
}

/* A signal came: taken off the signalfd, so that unblocking does not deliver it. 0. */
static int take_signal(int sfd)
{
	struct signalfd_siginfo si;

	while (read(sfd, &si, sizeof(si)) < 0 && errno == EINTR)
		;
	return 0;
}

/* Print events until left reaches 0 (when limited) or a signal of sfd comes. */
static int loop(struct rd_conn *c, int sfd, bool limited, uint64_t left)
{
	struct pollfd fds[2] = {{.fd = rd_fd(c), .events = POLLIN}, {.fd = sfd, .events = POLLIN}};
	struct pending p = {0};
	int ret;

	for (;;) {
		ret = print_queued(c, &p, limited, &left);
		if (ret < 0) {
			fprintf(stderr, "rasterctl: events: standard output: %s\n", strerror(-ret));
			return 1;
		}
		if (limited && !left)
			return 0;
		if (poll(fds, 2, -1) < 0 && errno != EINTR)
			return -errno;
		if (fds[1].revents)
			return take_signal(sfd);
		if (fds[0].revents && (ret = rd_dispatch(c)) < 0)
			return ret;
	}
}

int watch_events(struct rd_conn *c, uint64_t count)
{
	sigset_t stop, old;
	int sfd, ret;

	sigemptyset(&stop);
	sigaddset(&stop, SIGINT);
	sigaddset(&stop, SIGTERM);
	sigprocmask(SIG_BLOCK, &stop, &old);
	ret = subscribe(c);
	sfd = ret == 0 ? signalfd(-1, &stop, SFD_CLOEXEC) : -1;
	if (ret == 0 && sfd < 0)
		ret = -errno;
	if (ret == 0)
		ret = loop(c, sfd, count != 0, count);
	if (sfd >= 0)
		close(sfd);
	sigprocmask(SIG_SETMASK, &old, NULL);
	return ret;
}
