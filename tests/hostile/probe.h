/* SPDX-License-Identifier: MIT */
/*
 * What the hostile-client, fault and soak tests watch while they misbehave:
 * a well-behaved client on top of the stack that draws a frame, presents it
 * and times the round trip to PRESENTED, then checks the front page shows
 * it; and the daemon's resident memory and open fds from /proc.
 */
#ifndef PROBE_H
#define PROBE_H

#include <stdbool.h>
#include <stdint.h>
#include <sys/types.h>

#include "harness.h"

struct probe {
	struct client *c;
	const struct daemon *d;
	uint32_t frames;
	double max_ms; /* slowest round trip so far */
};

/*
 * The bound on a frame's PRESENT -> PRESENTED round trip that the probe
 * holds the daemon to, in ms; larger under ASan and $RASTERD_WRAPPER (valgrind).
 */
double probe_bound_ms(void);

/* Connect, put a full-output layer on top of everything: 0 or -1. */
int probe_open(struct probe *p, const struct daemon *d);
void probe_close(struct probe *p);

/*
 * One frame in a new colour: 0 when PRESENTED came within the bound and the
 * front page shows the colour, PROBE_LATE when it came later but shows it,
 * else -1 (with a # line saying why). Callers CHECK r >= 0 and CHECK_TIME
 * r == 0.
 */
#define PROBE_LATE 1
int probe_frame(struct probe *p);
/* The same, allowing extra_ms on top of the bound (a request known to cost that). */
int probe_frame_within(struct probe *p, double extra_ms);

/* The daemon's resident set in KiB and its open fds, -1 when unknown. */
long proc_rss_kb(pid_t pid);
/* Whether the RSS is the daemon's own: not under valgrind nor ASan (shadow memory). */
bool proc_rss_exact(void);
int proc_fd_count(pid_t pid);

#endif
