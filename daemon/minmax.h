/* SPDX-License-Identifier: MIT */
/*
 * Minimum and maximum of finite doubles, for the per-point paths of the
 * requests (fmin and fmax are library calls that care for NaN; the
 * protocol has already refused NaN and Inf).
 */
#ifndef MINMAX_H
#define MINMAX_H

static inline double min_d(double a, double b)
{
	return a < b ? a : b;
}

static inline double max_d(double a, double b)
{
	return a > b ? a : b;
}

#endif
