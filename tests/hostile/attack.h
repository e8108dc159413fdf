/* SPDX-License-Identifier: MIT */
/*
 * How the hostile tests measure an attack on the daemon: a well-behaved
 * client in a child process presenting frames beside it (the watch), a new
 * client's HELLO -> WELCOME during it, the attacker's answer to a SYNC
 * after it, and the daemon's RSS once the attacker has left. The bounds
 * are the callers'; attack_scaled() widens them like probe_bound_ms()
 * under ASan and valgrind.
 */
#ifndef ATTACK_H
#define ATTACK_H

#include <stdint.h>
#include <sys/types.h>

#include "harness.h"

/* The well-behaved client: a child process presenting frames in a loop. */
struct watch {
	pid_t pid;
	int stop_fd, result_fd;
};

/* Its figures over its whole run: frames, those never PRESENTED, p99 and max round trip. */
struct watch_result {
	uint32_t frames, failed;
	double p99_ms, max_ms;
};

/* CLOCK_MONOTONIC in ms. */
double attack_now_ms(void);
/* A bound of ms as measured without ASan or valgrind, scaled like probe_bound_ms(). */
double attack_scaled(double ms);

/* Fork the watch on d and let it present a few frames: 0 or -1. */
int watch_start(struct watch *w, const struct daemon *d);
/*
 * The slowest frame since the start or the last call, in *max_ms (0 when
 * none ended since): 0, or -1 when the frames have stopped.
 */
int watch_window(struct watch *w, double *max_ms);
/* Stop the watch and reap it: 0 and *r when it presented throughout, else -1. */
int watch_finish(struct watch *w, struct watch_result *r);

/* A new client's HELLO -> WELCOME now, in ms; -1 when it was not welcomed. */
double attack_welcome_ms(const struct daemon *d);

/* What an attacker got before the SYNC_DONE of a SYNC sent after its requests. */
struct attack_answer {
	double ms;	     /* SYNC -> SYNC_DONE */
	uint32_t errors;     /* ERROR events before it */
	uint32_t other_code; /* the first one's code that was not LIMIT, 0 if none */
	uint32_t first_code; /* the first one's code and text, 0 if none */
	char first_text[PROTO_MAX_ERROR_TEXT + 1];
};

/*
 * SYNC, then read events until SYNC_DONE within timeout_ms: 0 and *a
 * when it came (whatever the errors), -1 when it did not.
 */
int attack_answered(struct client *c, int timeout_ms, struct attack_answer *a);

/*
 * The daemon's RSS in KiB a little after an attacker left, or -1 where
 * it is not the daemon's own (proc_rss_exact()).
 */
long attack_rss_after_kb(const struct daemon *d);

/*
 * PROTO_MAX_POINTS random points over a w x h output in 1/64 px (the same
 * ones for every call), the costliest geometry a request may carry;
 * malloc'd, NULL on failure.
 */
struct proto_point *attack_costly_points(uint32_t w, uint32_t h);

#endif
