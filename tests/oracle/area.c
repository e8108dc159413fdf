// SPDX-License-Identifier: MIT
/* Exact area coverage: clip to every pixel square and take the shoelace area. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "clip.h"
#include "oracle.h"

/* Signed area of all contours of p, measured from the corner (ox, oy). */
static double signed_area(const struct clip_poly *p, double ox, double oy)
{
	const struct oracle_pt *c = p->pts;
	double twice = 0;

	for (size_t k = 0; k < p->ncontours; c += p->counts[k], k++) {
		for (uint32_t i = 0; i < p->counts[k]; i++) {
			struct oracle_pt a = c[i], b = c[(i + 1) % p->counts[k]];
			twice += (a.x - ox) * (b.y - oy) - (b.x - ox) * (a.y - oy);
		}
	}
	return twice / 2;
}

/* The pixels [*lo, *hi) of 0 .. limit that p's coordinate axis (0: x, 1: y) spans. */
static void pixel_span(const struct clip_poly *p, int axis, int limit, int *lo, int *hi)
{
	double v0 = limit, v1 = 0; /* an empty span when there are no points */

	for (size_t i = 0; i < p->npts; i++) {
		double v = axis ? p->pts[i].y : p->pts[i].x;
		v0 = fmin(v0, v);
		v1 = fmax(v1, v);
	}
	*lo = (int)fmax(0, floor(v0));
	*hi = (int)fmin(limit, ceil(v1));
}

/* Add the signed areas of row j's pixels to cov. */
static int area_row(double *cov, int w, int j, const struct clip_poly *poly,
		    struct clip_poly *strip, struct clip_poly *pix)
{
	struct clip_box row = {0, j, w, j + 1};
	int i0, i1, err;

	err = oracle_clip_to_box(strip, poly->pts, poly->counts, (uint32_t)poly->ncontours, row);
	if (err || strip->ncontours == 0)
		return err;
	pixel_span(strip, 0, w, &i0, &i1);
	for (int i = i0; i < i1; i++) {
		struct clip_box sq = {i, j, i + 1, j + 1};
		err = oracle_clip_to_box(pix, strip->pts, strip->counts, (uint32_t)strip->ncontours,
					 sq);
		if (err)
			return err;
		cov[i] += signed_area(pix, i, j);
	}
	return 0;
}

int oracle_area(struct oracle_image *img, const struct oracle_pt *pts, const uint32_t *counts,
		uint32_t ncontours)
{
	struct clip_poly poly, strip, pix;
	struct clip_box win;
	int j0, j1, err;

	if (!img || oracle_poly_check(pts, counts, ncontours))
		return -EINVAL;
	win = (struct clip_box){0, 0, img->w, img->h};
	oracle_poly_init(&poly);
	oracle_poly_init(&strip);
	oracle_poly_init(&pix);
	for (size_t i = 0; i < (size_t)img->w * (size_t)img->h; i++)
		img->cov[i] = 0;
	err = oracle_clip_to_box(&poly, pts, counts, ncontours, win);
	pixel_span(&poly, 1, img->h, &j0, &j1);
	for (int j = j0; j < j1 && !err; j++)
		err = area_row(img->cov + (size_t)j * (size_t)img->w, img->w, j, &poly, &strip,
			       &pix);
	for (size_t i = 0; i < (size_t)img->w * (size_t)img->h; i++)
		img->cov[i] = fmin(1, fabs(img->cov[i]));
	oracle_poly_finish(&poly);
	oracle_poly_finish(&strip);
	oracle_poly_finish(&pix);
	return err;
}
