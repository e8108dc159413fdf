// SPDX-License-Identifier: MIT
/* Error of a rendered ARGB32 surface against an oracle coverage image. */
#include <errno.h>
#include <math.h>

#include "oracle.h"

static double channel(uint32_t argb, int shift)
{
	return (double)((argb >> shift) & 0xff);
}

/* Add one pixel's squared channel errors to *sum and track the maximum. */
static void compare_pixel(uint32_t px, double c, uint32_t fg, uint32_t bg, double *sum, double *max)
{
	for (int shift = 0; shift < 32; shift += 8) {
		double want = c * channel(fg, shift) + (1 - c) * channel(bg, shift);
		double e = fabs(channel(px, shift) - want);
		*sum += e * e;
		*max = fmax(*max, e);
	}
}

int oracle_compare(const uint32_t *pixels, int stride, const struct oracle_image *cov, uint32_t fg,
		   uint32_t bg, struct oracle_error *err)
{
	double sum = 0;

	if (!pixels || !cov || !err || stride < cov->w || (fg >> 24) != 0xff)
		return -EINVAL;
	err->max = 0;
	err->max_x = err->max_y = 0;
	for (int y = 0; y < cov->h; y++) {
		for (int x = 0; x < cov->w; x++) {
			size_t i = (size_t)y * (size_t)cov->w + (size_t)x;
			double max = err->max;
			compare_pixel(pixels[(size_t)y * (size_t)stride + (size_t)x], cov->cov[i],
				      fg, bg, &sum, &max);
			if (max > err->max) {
				err->max = max;
				err->max_x = x;
				err->max_y = y;
			}
		}
	}
	err->rms = sqrt(sum / (4.0 * cov->w * cov->h));
	return 0;
}
