/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdbool.h>

#include "dda.h"

/*
 * The baseline blends by itself, one channel at a time, as a plain DDA
 * would: it is the rasterizer's peer and sees only raster.h. Inline, its
 * cost per pixel is the Bresenham walk's for the opaque colours the bench
 * draws (one store); a public blend function called per pixel would make
 * the baseline pay a call the walk it is compared with does not.
 */

/* c a / 255, correctly rounded, for c and a in 0 .. 255. */
static uint32_t channel_mul(uint32_t c, uint32_t a)
{
	uint32_t t = c * a + 128;

	return (t + (t >> 8)) >> 8;
}

/* Every channel of p times a / 255. */
static uint32_t pixel_mul(uint32_t p, uint32_t a)
{
	uint32_t r = 0;

	for (int shift = 0; shift < 32; shift += 8)
		r |= channel_mul(p >> shift & 0xff, a) << shift;
	return r;
}

/* SRC_OVER of the premultiplied src onto *d. */
static void src_over(uint32_t *d, uint32_t src)
{
	uint32_t ia = 255 - (src >> 24);

	*d = ia ? src + pixel_mul(*d, ia) : src;
}

/* The pixels the walk may write: clip ∩ surface, along the major axis u and minor v. */
struct walk {
	uint32_t *pix;
	long step_u, step_v;
	double u_lo, u_hi, v_lo, v_hi;
	uint32_t color;
};

/*
 * From the first column centre at or after u0 to the last at or before u1,
 * clamped to the clip, adding the slope to v once per column.
 */
static void dda_walk(const struct walk *w, double u0, double v0, double u1, double v1)
{
	double slope = (v1 - v0) / (u1 - u0);
	double first = fmax(ceil(u0 - 0.5), w->u_lo), last = fmin(floor(u1 - 0.5), w->u_hi - 1);

	if (!(first <= last))
		return;
	double v = v0 + (first + 0.5 - u0) * slope;

	for (double u = first; u <= last; u++, v += slope) {
		double row = floor(v);

		if (row >= w->v_lo && row < w->v_hi)
			src_over(&w->pix[(long)u * w->step_u + (long)row * w->step_v], w->color);
	}
}

void dda_line(struct raster_surface *s, double x0, double y0, double x1, double y1, uint32_t argb)
{
	double cx0 = fmax(s->clip.x0, 0), cy0 = fmax(s->clip.y0, 0);
	double cx1 = fmin(s->clip.x1, s->width), cy1 = fmin(s->clip.y1, s->height);
	bool xmajor = fabs(x1 - x0) >= fabs(y1 - y0);
	struct walk w = {
		.pix = s->pixels,
		.step_u = xmajor ? 1 : s->stride,
		.step_v = xmajor ? s->stride : 1,
		.u_lo = xmajor ? cx0 : cy0,
		.u_hi = xmajor ? cx1 : cy1,
		.v_lo = xmajor ? cy0 : cx0,
		.v_hi = xmajor ? cy1 : cx1,
		.color = pixel_mul(argb | 0xff000000u, argb >> 24),
	};

	if (!isfinite(x0) || !isfinite(y0) || !isfinite(x1) || !isfinite(y1))
		return;
	if (x0 == x1 && y0 == y1)
		return;
	double u0 = xmajor ? x0 : y0, v0 = xmajor ? y0 : x0;
	double u1 = xmajor ? x1 : y1, v1 = xmajor ? y1 : x1;

	if (u1 < u0)
		dda_walk(&w, u1, v1, u0, v0);
	else
		dda_walk(&w, u0, v0, u1, v1);
}
