/* SPDX-License-Identifier: MIT */
/*
 * Circular arcs as polylines for the stroker's round joins, caps and dots
 * (arc.c): flattened finely where they can be seen, clamped into a view box
 * elsewhere.
 */
#ifndef RASTER_ARC_H
#define RASTER_ARC_H

#include "raster.h"

/* The box outside which nothing of an outline can be seen: x0 < x1, y0 < y1. */
struct arc_view {
	double x0, y0, x1, y1;
};

/*
 * The arc of radius r > 0 around c from c + r from (from a unit vector),
 * turning by phi radians (|phi| <= 2 pi; negative turns from x towards -y).
 */
struct arc {
	struct raster_point c, from;
	double r, phi;
};

/* Where arc_flatten sends its points, in order. */
struct arc_sink {
	void (*put)(void *data, struct raster_point p);
	void *data;
};

/*
 * Sides of a whole circle of radius r whose inscribed polygon's sagitta
 * r (1 - cos(pi / n)) stays within 1/512 px: at least 8, and an integer in
 * a double (it passes 2^32 for radii near 2^60).
 */
double arc_sides(double r);

/*
 * The inner points of the arc a (its two ends are the caller's) flattened
 * with at most 2 pi / sides radians a chord, where the arc lies inside
 * view; elsewhere replaced by its clamp into view. sides is arc_sides(a->r).
 */
void arc_flatten(const struct arc *a, double sides, const struct arc_view *view,
		 const struct arc_sink *sink);

/*
 * About how many points arc_flatten sends for an arc of radius r turning
 * by turn radians (0 … 2 pi), wherever it lies relative to view: its
 * chords inside the view, and a point for each place it may break.
 */
double arc_points_bound(double r, double sides, double turn, const struct arc_view *view);

#endif
