/* SPDX-License-Identifier: MIT */
/*
 * The daemon's one clock: CLOCK_MONOTONIC in nanoseconds, the clock of the
 * times in PRESENTED events and of DRM's page-flip events.
 */
#ifndef CLOCK_H
#define CLOCK_H

#include <stdint.h>
#include <time.h>

static inline uint64_t clock_now_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

#endif
