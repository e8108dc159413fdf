// SPDX-License-Identifier: MIT
/* The time integral of exact coverage of a moving polygon, by many instants. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "oracle.h"

/* pivot + scale R(angle) (p - pivot) + (tx, ty), the pose's parameters at t. */
static struct oracle_pt pose_apply(struct oracle_pose a, struct oracle_pose b, double t,
				   struct oracle_pt pivot, struct oracle_pt p)
{
	double tx = a.tx + (b.tx - a.tx) * t, ty = a.ty + (b.ty - a.ty) * t;
	double ang = a.angle + (b.angle - a.angle) * t, k = a.scale + (b.scale - a.scale) * t;
	double x = p.x - pivot.x, y = p.y - pivot.y;

	return (struct oracle_pt){pivot.x + k * (cos(ang) * x - sin(ang) * y) + tx,
				  pivot.y + k * (sin(ang) * x + cos(ang) * y) + ty};
}

int oracle_motion(struct oracle_image *img, const struct oracle_pt *pts, const uint32_t *counts,
		  uint32_t ncontours, struct oracle_pt pivot, struct oracle_pose from,
		  struct oracle_pose to, int instants)
{
	size_t n = 0, npix = (size_t)img->w * (size_t)img->h;
	struct oracle_image *one;
	struct oracle_pt *q;
	int err = 0;

	if (instants < 1)
		return -EINVAL;
	for (uint32_t i = 0; i < ncontours; i++)
		n += counts[i];
	one = oracle_image_create(img->w, img->h);
	q = malloc((n ? n : 1) * sizeof(*q));
	if (!one || !q)
		err = -ENOMEM;
	for (size_t i = 0; i < npix; i++)
		img->cov[i] = 0;
	for (int k = 0; k < instants && !err; k++) {
		double t = (k + 0.5) / instants;

		for (size_t i = 0; i < n; i++)
			q[i] = pose_apply(from, to, t, pivot, pts[i]);
		err = oracle_area(one, q, counts, ncontours);
		for (size_t i = 0; i < npix && !err; i++)
			img->cov[i] += one->cov[i] / instants;
	}
	free(q);
	oracle_image_destroy(one);
	return err;
}
