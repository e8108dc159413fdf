/* SPDX-License-Identifier: MIT */
/*
 * The end-to-end bench's objects, shaped like x11perf's tests of the same
 * name so the rates compare: inside a 600x600 area at the display's origin,
 *
 *  segN       aliased hairline segments N px long, turning a little from
 *             one to the next (x11perf -segN: 0-width core lines)
 *  triangleN  aliased equilateral triangles of circumradius N*sqrt(3)/2
 *             (x11perf -triangleN: "NxN equivalent triangle")
 *  aatrapN    antialiased trapezoids N px high and N px wide with a
 *             varying skew (x11perf -aatrapN: Render trapezoids)
 *
 * sent as x11perf sends them: whole pixels as int16 (rd_segments16,
 * rd_polygons16, rd_polygon16; x11perf's XSegment and XPoint are shorts;
 * as floats of the same values with int16 false), segments and trapezoids
 * 1000 to a request (x11perf's PolySegment and Render trapezoid requests
 * carry its POLY = 1000 objects), triangles one request each (x11perf's
 * XFillPolygon).
 *
 * Targets (rasterd's rate over x11perf's): every segN 1, triangle10 2,
 * aatrapN 2.5; triangle100 none.
 */
#ifndef E2E_OBJECTS_H
#define E2E_OBJECTS_H

#include <stdbool.h>
#include <stdint.h>

#include "rasterd.h"

struct objects {
	const char *name;
	bool lines; /* two points each, else a polygon */
	bool antialiased;
	uint32_t count;	      /* objects per repetition */
	uint32_t batch;	      /* objects per request */
	uint32_t npoints;     /* points per object */
	struct rd_point *pts; /* count * npoints, whole pixels */
	struct rd_point16 *pts16; /* the same points */
	uint32_t *counts;     /* batch copies of npoints, for rd_polygons */
	double target;	      /* the least rate over x11perf's to pass; 0: none */
	bool int16;	      /* sent as int16 points (the default), else as floats */
};

/* The objects of x11perf test name (without the dash); NULL if unknown or out of memory. */
struct objects *objects_create(const char *name);
void objects_destroy(struct objects *o); /* NULL-safe */

/* Queue one repetition: every object once, in colour argb. 0 or a fatal error. */
int objects_draw(struct rd_conn *conn, const struct objects *o, uint32_t argb);

#endif
