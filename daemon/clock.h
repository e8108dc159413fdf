/* SPDX-License-Identifier: MIT */
/*
 * The daemon's clocks: CLOCK_MONOTONIC in nanoseconds, the clock of the
 * times in PRESENTED events and of DRM's page-flip events; and the thread's
 * CPU time, which bounds what one draw may cost.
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

/*
 * CLOCK_MONOTONIC as of the kernel's last tick (1-10 ms: a tick is
 * 1 / CONFIG_HZ, 4 ms on Debian's kernels): never ahead of clock_now_ns(),
 * less than a tick behind, and read without the clock source, which under
 * kvm-clock costs about 48 ns a read against 4.
 */
static inline uint64_t clock_coarse_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC_COARSE, &ts);
	return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

/* CPU time of the calling thread in nanoseconds: what a draw has cost, whatever the load. */
static inline uint64_t clock_cpu_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

#endif
