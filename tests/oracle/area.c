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

static void x_range(const struct clip_poly *p, int w, int *i0, int *i1)
{
	double lo = w, hi = 0;

	for (size_t i = 0; i < p->npts; i++) {
		lo = fmin(lo, p->pts[i].x);
		hi = fmax(hi, p->pts[i].x);
	}
	*i0 = (int)fmax(0, floor(lo));
	*i1 = (int)fmin(w, ceil(hi));
}

/* Add the signed areas of row j's pixels to cov. */
static int area_row(double *cov, int w, int j, const struct clip_poly *poly,
		    struct clip_poly *strip, struct clip_poly *pix)
{
	struct clip_box row = { 0, j, w, j + 1 };
	int i0, i1, err;

	err = clip_to_box(strip, poly->pts, poly->counts, (uint32_t)poly->ncontours, row);
	if (err || strip->ncontours == 0)
		return err;
	x_range(strip, w, &i0, &i1);
	for (int i = i0; i < i1; i++) {
		struct clip_box sq = { i, j, i + 1, j + 1 };
		err = clip_to_box(pix, strip->pts, strip->counts, (uint32_t)strip->ncontours, sq);
		if (err)
			return err;
		cov[i] += signed_area(pix, i, j);
	}
	return 0;
}

static void y_range(const struct clip_poly *p, int h, int *j0, int *j1)
{
	double lo = h, hi = 0;	/* an empty range when there are no points */

	for (size_t i = 0; i < p->npts; i++) {
		lo = fmin(lo, p->pts[i].y);
		hi = fmax(hi, p->pts[i].y);
	}
	*j0 = (int)fmax(0, floor(lo));
	*j1 = (int)fmin(h, ceil(hi));
}

int oracle_area(struct oracle_image *img, const struct oracle_pt *pts,
		const uint32_t *counts, uint32_t ncontours)
{
	struct clip_poly poly, strip, pix;
	struct clip_box win;
	int j0, j1, err;

	if (!img || clip_check(pts, counts, ncontours))
		return -EINVAL;
	win = (struct clip_box){ 0, 0, img->w, img->h };
	clip_poly_init(&poly);
	clip_poly_init(&strip);
	clip_poly_init(&pix);
	for (size_t i = 0; i < (size_t)img->w * (size_t)img->h; i++)
		img->cov[i] = 0;
	err = clip_to_box(&poly, pts, counts, ncontours, win);
	y_range(&poly, img->h, &j0, &j1);
	for (int j = j0; j < j1 && !err; j++)
		err = area_row(img->cov + (size_t)j * (size_t)img->w, img->w, j, &poly, &strip, &pix);
	for (size_t i = 0; i < (size_t)img->w * (size_t)img->h; i++)
		img->cov[i] = fmin(1, fabs(img->cov[i]));
	clip_poly_finish(&poly);
	clip_poly_finish(&strip);
	clip_poly_finish(&pix);
	return err;
}
