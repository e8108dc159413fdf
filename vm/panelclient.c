// SPDX-License-Identifier: MIT
/*
 * The VM suite's panel client over librasterd (the daemon's socket from
 * $RASTERD_SOCKET).
 *
 *	panelclient blank|unblank   BLANK or UNBLANK, exit 0 once the daemon
 *	                            has carried it out
 *	panelclient events          subscribe to INPUT and POWER, print
 *	                            "subscribed" once the daemon has the
 *	                            subscription, then one line per event until
 *	                            SIGINT or SIGTERM:
 *	                            "input BUTTON NAME pressed|released TIME_NS",
 *	                            "power blanked=B brightness=N reason=R"
 */
#include <errno.h>
#include <inttypes.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "rasterd.h"

static volatile sig_atomic_t stop;

static void on_signal(int sig)
{
	(void)sig;
	stop = 1;
}

static void print_events(struct rd_conn *c)
{
	static const char *const reasons[] = {"request", "idle", "wake"};
	struct rd_input in;
	struct rd_power pw;

	while (rd_next_input(c, &in) == 1)
		printf("input %" PRIu32 " %s %s %" PRIu64 "\n", in.button, in.name,
		       in.pressed ? "pressed" : "released", in.time_ns);
	while (rd_next_power(c, &pw) == 1)
		printf("power blanked=%d brightness=%" PRId32 " reason=%s\n", pw.blanked,
		       pw.brightness, (unsigned)pw.reason < 3 ? reasons[pw.reason] : "?");
	fflush(stdout);
}

static int events(struct rd_conn *c)
{
	struct pollfd p = {.fd = rd_fd(c), .events = POLLIN};
	struct sigaction sa = {.sa_handler = on_signal};
	int rc = rd_subscribe(c, RD_EVENT_INPUT | RD_EVENT_POWER);

	if (rc == 0)
		rc = rd_sync(c, NULL);
	if (rc < 0)
		return rc;
	printf("subscribed\n");
	fflush(stdout);
	/* No SA_RESTART: the signal ends poll(). */
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	while (!stop) {
		print_events(c);
		if (poll(&p, 1, -1) < 0 && errno != EINTR)
			return -errno;
		if (!stop && (rc = rd_dispatch(c)) < 0)
			return rc;
	}
	print_events(c);
	return 0;
}

int main(int argc, char **argv)
{
	struct rd_conn *c;
	int rc;

	if (argc != 2 || (strcmp(argv[1], "blank") && strcmp(argv[1], "unblank") &&
			  strcmp(argv[1], "events"))) {
		fprintf(stderr, "usage: panelclient blank|unblank|events\n");
		return 2;
	}
	rc = rd_connect(NULL, &c);
	if (rc < 0) {
		fprintf(stderr, "panelclient: connect: %s\n", strerror(-rc));
		return 1;
	}
	if (strcmp(argv[1], "events") == 0) {
		rc = events(c);
	} else {
		rc = rd_blank(c, strcmp(argv[1], "blank") == 0);
		if (rc == 0)
			rc = rd_sync(c, NULL);
	}
	if (rc < 0)
		fprintf(stderr, "panelclient: %s: %s\n", argv[1], strerror(-rc));
	rd_disconnect(c);
	return rc < 0 ? 1 : 0;
}
