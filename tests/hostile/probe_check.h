/* SPDX-License-Identifier: MIT */
/*
 * The checks of a probe frame: static, for the CHECKs of the test program
 * that includes it (after check.h). That the frame came and shows its
 * colour is a CHECK; that it came within its bound a CHECK_TIME.
 */
#ifndef PROBE_CHECK_H
#define PROBE_CHECK_H

#include "probe.h"

/* A probe frame within probe_bound_ms() + extra_ms, checked; what says after what. */
static inline void probe_checked(struct probe *p, double extra_ms, const char *what)
{
	int ret = probe_frame_within(p, extra_ms);

	CHECK(ret >= 0, "probe frame %s: not shown", what);
	CHECK_TIME(ret == 0, "probe frame %s: late", what);
}

#endif
