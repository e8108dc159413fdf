/* SPDX-License-Identifier: MIT */
/*
 * The checks of an attack against the bounds tests/hostile/README.md
 * states (without ASan or valgrind; attack_scaled() widens them): the
 * other client's frames, a new client's welcome, the attacker's answer,
 * the daemon's memory once it has left. Static, for the CHECKs of the
 * test program that includes it (after check.h and attack.h).
 */
#ifndef ATTACK_CHECK_H
#define ATTACK_CHECK_H

#include <stdio.h>

#include "attack.h"
#include "probe.h"

/* The bounds on the well-behaved client's frames, in ms. */
#define FRAME_P99_MS 100.0
#define FRAME_MAX_MS 250.0
#define WELCOME_MS 100.0
/* Memory the daemon may keep after an attacker leaves, over its idle RSS. */
#define RSS_SLACK_KB (8 << 10)
/* How long an attacker may wait for its answer. */
#define ANSWER_MS 60000

/*
 * Stop the watch and check its figures against the bounds, allowed
 * extra_ms more (one call the daemon cannot split: when frames are few, as
 * under ASan or valgrind, the p99 is one of the frames that waited for it).
 */
static inline void watch_check(struct watch *w, const char *what, double extra_ms)
{
	struct watch_result r;
	int ret = watch_finish(w, &r);

	CHECK(ret == 0, "%s: the other client's frames stopped (%u frames, %u failed)", what,
	      r.frames, r.failed);
	printf("# %s: other client %u frames, p99 %.1f ms, max %.1f ms\n", what, r.frames, r.p99_ms,
	       r.max_ms);
	CHECK_TIME(r.p99_ms <= attack_scaled(FRAME_P99_MS + extra_ms),
		   "%s: other client's p99 %.1f ms > %.0f ms", what, r.p99_ms,
		   attack_scaled(FRAME_P99_MS + extra_ms));
	CHECK_TIME(r.max_ms <= attack_scaled(FRAME_MAX_MS + extra_ms),
		   "%s: other client's max %.1f ms > %.0f ms", what, r.max_ms,
		   attack_scaled(FRAME_MAX_MS + extra_ms));
}

/* A new client's HELLO -> WELCOME now, allowed extra_ms more. */
static inline void welcome_prompt(const struct daemon *d, const char *what, double extra_ms)
{
	double ms = attack_welcome_ms(d);

	CHECK(ms >= 0, "%s: a new client was not welcomed", what);
	CHECK_TIME(ms <= attack_scaled(WELCOME_MS + extra_ms),
		   "%s: HELLO -> WELCOME took %.1f ms > %.0f ms", what, ms,
		   attack_scaled(WELCOME_MS + extra_ms));
}

/*
 * SYNC after the attack: SYNC_DONE within ANSWER_MS, each ERROR before it
 * being a LIMIT (the request refused at once) and nothing else.
 */
static inline void answered(struct client *c, const char *what)
{
	struct attack_answer a;
	int ret = attack_answered(c, ANSWER_MS, &a);

	if (a.errors)
		printf("# %s: ERROR %s: %s\n", what, proto_error_name(a.first_code), a.first_text);
	CHECK(!a.other_code, "%s: refused with %s, not LIMIT", what,
	      proto_error_name(a.other_code));
	CHECK(ret == 0, "%s: no SYNC_DONE within %d ms", what, ANSWER_MS);
	printf("# %s: answered in %.0f ms\n", what, a.ms);
}

/* The daemon's RSS once the attacker has left, against its idle RSS. */
static inline void memory_returned(const struct daemon *d, long idle_rss_kb, const char *what)
{
	long kb = attack_rss_after_kb(d);

	if (kb < 0)
		return;
	printf("# %s: RSS %ld kB after, idle %ld kB\n", what, kb, idle_rss_kb);
	CHECK(kb <= idle_rss_kb + RSS_SLACK_KB, "%s: RSS %ld kB, idle %ld kB", what, kb,
	      idle_rss_kb);
}

#endif
