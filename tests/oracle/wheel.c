// SPDX-License-Identifier: MIT
/* The wagon wheel's spokes, and its apparent rotation by polar correlation. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>

#include "wheel.h"

#define STEPS 450 /* correlation steps per period */
#define COARSE 5  /* a's angles are every COARSE-th of b's */

void wheel_spokes(const struct wheel *wh, double angle, struct oracle_pt *pts, uint32_t *counts)
{
	for (int i = 0; i < wh->k; i++) {
		double a = angle + 2 * M_PI * i / wh->k, c = cos(a), s = sin(a);
		double nx = -s * wh->w / 2, ny = c * wh->w / 2;
		struct oracle_pt p0 = {wh->c.x + c * wh->r0, wh->c.y + s * wh->r0};
		struct oracle_pt p1 = {wh->c.x + c * wh->r1, wh->c.y + s * wh->r1};

		pts[4 * i + 0] = (struct oracle_pt){p0.x - nx, p0.y - ny};
		pts[4 * i + 1] = (struct oracle_pt){p1.x - nx, p1.y - ny};
		pts[4 * i + 2] = (struct oracle_pt){p1.x + nx, p1.y + ny};
		pts[4 * i + 3] = (struct oracle_pt){p0.x + nx, p0.y + ny};
		counts[i] = 4;
	}
}

/* The alpha at (x, y), bilinear between pixel centres, 0 outside. */
static double alpha_at(const uint32_t *px, int stride, int w, int h, double x, double y)
{
	double fx = x - 0.5, fy = y - 0.5, v = 0;
	int x0 = (int)floor(fx), y0 = (int)floor(fy);

	fx -= x0;
	fy -= y0;
	for (int j = 0; j < 2; j++) {
		for (int i = 0; i < 2; i++) {
			int xi = x0 + i, yj = y0 + j;
			double wt = (i ? fx : 1 - fx) * (j ? fy : 1 - fy);

			if (xi >= 0 && yj >= 0 && xi < w && yj < h)
				v += wt * (px[(size_t)yj * stride + xi] >> 24);
		}
	}
	return v;
}

/* Picture px on the polar grid: nr radii by n angles, 2 pi / n apart. */
static void polar(const struct wheel *wh, const uint32_t *px, int stride, int w, int h, int nr,
		  int n, double *out)
{
	for (int r = 0; r < nr; r++) {
		double rad = wh->r0 + 0.5 * r;

		for (int j = 0; j < n; j++) {
			double a = 2 * M_PI * j / n;

			out[(size_t)r * n + j] = alpha_at(px, stride, w, h, wh->c.x + rad * cos(a),
							  wh->c.y + rad * sin(a));
		}
	}
}

int wheel_measure(const struct wheel *wh, const uint32_t *a, const uint32_t *b, int stride, int w,
		  int h, struct wheel_turn *out)
{
	int nr = (int)((wh->r1 - wh->r0) / 0.5) + 1, fine = STEPS * wh->k, n = fine / COARSE;
	double *pa = malloc(sizeof(double) * (size_t)nr * n);
	double *pb = malloc(sizeof(double) * (size_t)nr * fine);
	double c[STEPS], best = -INFINITY, worst = INFINITY;
	int at = 0;

	if (!pa || !pb) {
		free(pa);
		free(pb);
		return -ENOMEM;
	}
	polar(wh, a, stride, w, h, nr, n, pa);
	polar(wh, b, stride, w, h, nr, fine, pb);
	/* step s is the shift d = (s + 1 - STEPS / 2) periods / STEPS */
	for (int s = 0; s < STEPS; s++) {
		int d = s + 1 - STEPS / 2;

		c[s] = 0;
		for (int r = 0; r < nr; r++)
			for (int j = 0; j < n; j++)
				c[s] += pa[(size_t)r * n + j] *
					pb[(size_t)r * fine +
					   ((j * COARSE + d) % fine + fine) % fine];
		if (c[s] > best) {
			best = c[s];
			at = s;
		}
		worst = fmin(worst, c[s]);
	}
	double off = 0, lo = c[(at + STEPS - 1) % STEPS], hi = c[(at + 1) % STEPS];

	if (lo - 2 * best + hi < 0)
		off = (lo - hi) / (2 * (lo - 2 * best + hi));
	out->angle = (at + 1 - STEPS / 2 + off) * 2 * M_PI / fine;
	out->contrast = best > 0 ? (best - worst) / best : 0;
	free(pa);
	free(pb);
	return 0;
}
