/* SPDX-License-Identifier: MIT */
/*
 * Polygon clipping for the oracles (internal to tests/oracle/).
 *
 * Sutherland-Hodgman against an axis-aligned box. Inside the box, the
 * winding number of every point is unchanged (a part of a contour that
 * leaves the box is replaced by a path along the box's side, and the loop
 * they form together lies outside the box), so the clipped polygon can
 * stand for the original under either fill rule and for exact areas.
 */
#ifndef ORACLE_CLIP_H
#define ORACLE_CLIP_H

#include <stddef.h>
#include <stdint.h>

#include "oracle.h"

/* A growable polygon of contours; owned by whoever initialised it. */
struct clip_poly {
	struct oracle_pt *pts;
	uint32_t *counts;
	size_t npts, ncontours;
	size_t cap_pts, cap_counts;
};

struct clip_box {
	double x0, y0, x1, y1;
};

/* The box the sampling oracles clip to: one pixel beyond the w x h window. */
struct clip_box oracle_guard_box(int w, int h);

void oracle_poly_init(struct clip_poly *p);
void oracle_poly_finish(struct clip_poly *p);

/* Check the input polygon: 0, or -EINVAL for a non-finite coordinate. */
int oracle_poly_check(const struct oracle_pt *pts, const uint32_t *counts, uint32_t ncontours);

/*
 * Replace out's contents with the polygon clipped to box. Contours with
 * fewer than 3 points, and those wholly outside the box, are dropped.
 * 0 or -ENOMEM.
 */
int oracle_clip_to_box(struct clip_poly *out, const struct oracle_pt *pts, const uint32_t *counts,
		       uint32_t ncontours, struct clip_box box);

/*
 * The coordinate v at u = c on the segment (u0, v0)-(u1, v1), u0 != u1.
 * Exact (correctly rounded within 2 ulp) for coordinates of any size;
 * independent of the segment's direction.
 */
double oracle_clip_cross(double u0, double v0, double u1, double v1, double c);

#endif
