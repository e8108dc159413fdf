/* SPDX-License-Identifier: MIT */
/*
 * The reference oracle: slow, obviously-correct answers to "what should the
 * rasterizer have drawn", shared by the unit tests and the benchmarks.
 *
 * It shares no code and no types with the rasterizer: plain doubles, its own
 * point type, its own arbitrary-precision integers. Every result is computed
 * over a window [0, w) x [0, h) of whole pixels with the same conventions as
 * raster.h: pixel (x, y) is the square [x, x+1) x [y, y+1), origin top-left,
 * y down, centre (x + 0.5, y + 0.5). Coordinates may be any finite double,
 * including +-FLT_MAX: geometry is first clipped to a box around the window
 * with exact rational intersections whenever a coordinate exceeds 2^26 in
 * magnitude, so far-away vertices cost no precision.
 *
 * Polygons are given like raster_fill_polygon's: ncontours closed contours,
 * contour i has counts[i] points stored one after another in pts. Contours
 * with fewer than 3 points contribute nothing.
 *
 * Every int function returns 0, -EINVAL for a non-finite coordinate or a bad
 * argument (nothing is written then), or -ENOMEM.
 *
 * Measuring an AA mode, for example: clear a w x h surface to 0, fill the
 * polygon with opaque white, then
 *
 *	struct oracle_image *img = oracle_image_create(w, h);
 *	struct oracle_error e;
 *	oracle_sample(img, pts, counts, n, ORACLE_NONZERO, ORACLE_SAMPLES);
 *	oracle_compare(surface->pixels, surface->stride, img, 0xffffffff, 0, &e);
 *	(e.rms and e.max are in 1/255 units)
 *	oracle_image_destroy(img);
 *
 * oracle_area() gives the same image exactly, and faster, for simple polygons.
 */
#ifndef ORACLE_H
#define ORACLE_H

#include <stddef.h>
#include <stdint.h>

struct oracle_pt {
	double x, y;
};

enum oracle_rule {
	ORACLE_NONZERO,
	ORACLE_EVEN_ODD,
};

/* A coverage image: cov[y * w + x] in [0, 1]. Owned by its creator. */
struct oracle_image {
	int w, h;
	double *cov;
};

/* Values of a pixel in a struct oracle_mask. */
enum oracle_class {
	ORACLE_OUT,	  /* not set / centre outside */
	ORACLE_IN,	  /* set / centre inside */
	ORACLE_AMBIGUOUS, /* centre within 1/256 px of an edge */
};

/* A per-pixel classification: v[y * w + x] is an enum oracle_class. */
struct oracle_mask {
	int w, h;
	uint8_t *v;
};

/* Zero-filled image or mask of w x h (1 .. 65536 each); NULL on failure. */
struct oracle_image *oracle_image_create(int w, int h);
void oracle_image_destroy(struct oracle_image *img);
struct oracle_mask *oracle_mask_create(int w, int h);
void oracle_mask_destroy(struct oracle_mask *m);

/* Sum of all coverages: the covered area in px^2. */
double oracle_image_sum(const struct oracle_image *img);

/*
 * Exact area coverage: each pixel gets the area of the polygon inside its
 * square (Sutherland-Hodgman clip to the square, shoelace area). Contours
 * add their signed areas and the pixel gets the absolute value of the sum,
 * which is the true coverage under either fill rule whenever the winding
 * number is 0 or one fixed sign s everywhere (a simple polygon, or simple
 * contours with holes wound the other way). For anything else (self-
 * intersections, overlaps) use oracle_sample(). Overwrites img.
 * Cost: O(points * rows touched + strip points * pixels touched).
 */
int oracle_area(struct oracle_image *img, const struct oracle_pt *pts, const uint32_t *counts,
		uint32_t ncontours);

/*
 * The rectangle of half width hw > 0 about the segment p -> q (p != q), the
 * part of a 2 hw wide line or stroke between its ends, in out[0 .. 4),
 * wound to a positive area.
 */
void oracle_segment_rect(struct oracle_pt out[4], struct oracle_pt p, struct oracle_pt q,
			 double hw);

/*
 * Stratified coverage for any polygon and fill rule: n x n samples per
 * pixel at the sample-cell centres (x + (i + 1/2)/n, y + (j + 1/2)/n), each
 * inside when the winding number there passes rule; crossings of each
 * sample row are computed once, sorted and swept. Only rows the polygon's
 * bounding box touches are sampled. The error against exact coverage is at
 * most (edges crossing the pixel) / n per pixel; n = 256 (ORACLE_SAMPLES)
 * keeps it below the 8-bit quantum. n is 1 .. 4096. Overwrites img.
 */
#define ORACLE_SAMPLES 256
int oracle_sample(struct oracle_image *img, const struct oracle_pt *pts, const uint32_t *counts,
		  uint32_t ncontours, enum oracle_rule rule, int n);

/*
 * Aliased polygon reference: each pixel is ORACLE_IN when its centre's
 * winding number passes rule, ORACLE_OUT otherwise, and ORACLE_AMBIGUOUS
 * when the centre lies within 1/256 px of an edge (the rasterizer snaps
 * vertices to 1/256 px and applies its top-left rule there, so either
 * answer is right). Overwrites m.
 */
int oracle_centres(struct oracle_mask *m, const struct oracle_pt *pts, const uint32_t *counts,
		   uint32_t ncontours, enum oracle_rule rule);

/*
 * Aliased hairline reference: sets to ORACLE_IN every pixel of the window
 * that raster_draw_line's definition (the comment above it in raster.h)
 * says the line from a to b sets; other pixels are left as they are, so
 * several lines can be ORed into one mask. Exact: the snapped endpoints and
 * every per-column division are arbitrary-precision integers. Cost is
 * O(w or h) big-integer operations, whatever the line's length.
 */
int oracle_line(struct oracle_mask *m, struct oracle_pt a, struct oracle_pt b);

/*
 * A moving polygon's pose at one instant, as raster.h's struct
 * raster_pose: p maps to pivot + scale R(angle) (p - pivot) + (tx, ty),
 * R(angle) = [cos -sin; sin cos] (clockwise on screen for angle > 0).
 */
struct oracle_pose {
	double tx, ty, angle, scale;
};

/*
 * Motion blur's reference: the time integral over the shutter [0, 1) of
 * the exact coverage (oracle_area) of the polygon whose pose goes from
 * from (t = 0) to to (t = 1), every parameter linear in t, taken as the
 * mean of instants regular instants (k + 1/2) / instants. For coverage
 * piecewise linear in t (a translation), each of a pixel's kinks costs at
 * most |slope jump| / (8 instants^2). Overwrites img.
 */
int oracle_motion(struct oracle_image *img, const struct oracle_pt *pts, const uint32_t *counts,
		  uint32_t ncontours, struct oracle_pt pivot, struct oracle_pose from,
		  struct oracle_pose to, int instants);

/* What each op of a path takes: MOVE and LINE one point, QUAD two, CUBIC three (raster.h's order). */
enum oracle_op {
	ORACLE_MOVE,
	ORACLE_LINE,
	ORACLE_QUAD,
	ORACLE_CUBIC,
};

/* Closed polygons as the oracles take them (pts, counts, ncontours), owned by the caller. */
struct oracle_poly {
	struct oracle_pt *pts;
	uint32_t *counts;
	uint32_t ncontours;
	size_t npts;
};

/*
 * A path of nops ops (enum oracle_op, the first a MOVE; each MOVE starts a
 * contour, closed back to it) taking exactly npts points, flattened into
 * poly: every curve halved by de Casteljau until its control points lie
 * within tol of their chord, so that every point of the curve lies within
 * tol of the polyline (the curve is in its control points' convex hull).
 * Nothing of the rasterizer's equal steps. Free with oracle_poly_free.
 * 0, -EINVAL (nothing allocated) or -ENOMEM.
 */
int oracle_flatten(const uint8_t *ops, uint32_t nops, const struct oracle_pt *pts, uint32_t npts,
		   double tol, struct oracle_poly *poly);
void oracle_poly_free(struct oracle_poly *poly);

/* Error of a rendered surface against a coverage image, in 1/255 units. */
struct oracle_error {
	double rms;	  /* over all pixels and the 4 channels */
	double max;	  /* largest channel error */
	int max_x, max_y; /* where max was found */
};

/*
 * Compare a premultiplied ARGB32 surface (stride in pixels) with what
 * drawing the opaque colour fg (0xFFRRGGBB) with coverage cov over the
 * premultiplied background bg would give: per channel c * fg + (1 - c) * bg.
 * The surface must be at least cov->w x cov->h.
 */
int oracle_compare(const uint32_t *pixels, int stride, const struct oracle_image *cov, uint32_t fg,
		   uint32_t bg, struct oracle_error *err);

#endif
