/* SPDX-License-Identifier: MIT */
/*
 * The wagon wheel: a wheel of spokes, and the apparent rotation between
 * two pictures of it, for the motion-blur tests and benchmark.
 */
#ifndef ORACLE_WHEEL_H
#define ORACLE_WHEEL_H

#include <stdint.h>

#include "oracle.h"

/* A wheel's spokes: k rectangles about c from radius r0 to r1, width w. */
struct wheel {
	struct oracle_pt c;
	int k;
	double r0, r1, w;
};

/* The spokes at rotation angle: pts gets 4 k points, counts k contours of 4. */
void wheel_spokes(const struct wheel *wh, double angle, struct oracle_pt *pts, uint32_t *counts);

/* How a picture of the wheel seems to have turned since the one before. */
struct wheel_turn {
	double angle;	 /* radians, in (-period/2, period/2], clockwise on screen > 0 */
	double contrast; /* (max - min) / max of the correlation over the angles searched */
};

/*
 * The apparent rotation from picture a to picture b (the alpha of w x h
 * ARGB32 pixels, stride in pixels) about the wheel's centre, period
 * 2 pi / k: both are resampled bilinearly on a polar grid over the
 * spokes' radii (every 1/2 px), b every 1/450 of a period and a every
 * fifth of those; the correlation C(d) = sum a(r, phi) b(r, phi + d) is
 * taken at every step d of (-period/2, period/2], its peak refined by the
 * parabola through its neighbours. 0 or -ENOMEM.
 */
int wheel_measure(const struct wheel *wh, const uint32_t *a, const uint32_t *b, int stride, int w,
		  int h, struct wheel_turn *out);

#endif
