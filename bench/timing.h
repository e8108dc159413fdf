/* SPDX-License-Identifier: MIT */
/*
 * Timing for the benchmarks. Times are the calling thread's CPU time in
 * milliseconds: on a shared machine another process's load shows up in wall
 * time but much less in our own CPU time. Every figure the bench prints is a
 * median over repetitions, never a mean, so one preempted run does not count.
 */
#ifndef BENCH_TIMING_H
#define BENCH_TIMING_H

#include <stddef.h>

/* The calling thread's CPU time in milliseconds since an arbitrary origin. */
double timing_now_ms(void);

/* Median of v[0..n-1] (n >= 1); sorts v in place. */
double timing_median(double *v, size_t n);

#endif
