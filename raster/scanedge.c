/* SPDX-License-Identifier: MIT */
/*
 * Edges sampled at pixel centres, shared by the aliased paths so that the
 * edge table and the convex walk find exactly the same crossings.
 */
#include <string.h>

#include "fill.h"

/*
 * ceil(n / d) and floor(n / d) for d > 0 from C's quotient, which rounds
 * towards zero, and its remainder: one division gives both.
 */
static int64_t ceil_div(int64_t n, int64_t d)
{
	return n / d + (n % d > 0);
}

static int64_t floor_div(int64_t n, int64_t d)
{
	return n / d - (n % d < 0);
}

/* ceil_div and floor_div in 32 bits, a shorter division where the terms fit. */
static int32_t ceil_div32(int32_t n, int32_t d)
{
	return n / d + (n % d > 0);
}

static int32_t floor_div32(int32_t n, int32_t d)
{
	return n / d - (n % d < 0);
}

/* Edges whose dx and dy in 24.8 lie below this set up in 32 bits (scan_edge_init). */
#define SMALL (1 << 21)

/* ceil(n / FIX_ONE): GCC's >> of a negative integer is arithmetic, a floor. */
static int32_t ceil_fix(int64_t n)
{
	return (int32_t)((n + FIX_ONE - 1) >> FIX_SHIFT);
}

/*
 * On sample row r (y = 256 r + 128 in 24.8) the crossing is at x = N / dy
 * with N = x0 dy + dx (y - y0). Pixel i is at or right of it when
 * 256 i + 128 >= N / dy, so the first such pixel is ceil(M / D) with
 * M = N - 128 dy and D = 256 dy; err = x D - M keeps the remainder for the
 * step of 256 dx in M per row, floor(256 dx / D) = floor(dx / dy) whole
 * pixels and the rest. M is taken relative to pixel px = floor(x0 / 256),
 * m = M - px D, which leaves x - px = ceil(m / D) and err as they were:
 * with x0 - 256 px and y - y0 in 0 .. 255, |m| < 384 dy + 256 |dx|, below
 * 2^31 when dy and |dx| are below 2^21 (8192 px), so that 32-bit division
 * does for all but the longest edges. All terms stay below 2^46.
 */
bool scan_edge_down(struct scan_edge *e, struct fix_point a, struct fix_point b)
{
	e->dir = 1;
	e->row = ceil_fix(a.y - FIX_ONE / 2);
	e->row_end = ceil_fix(b.y - FIX_ONE / 2);
	if (e->row >= e->row_end)
		return false;

	int32_t px = a.x >> FIX_SHIFT;
	int64_t dx = b.x - a.x, dy = b.y - a.y;
	int64_t y = (int64_t)e->row * FIX_ONE + FIX_ONE / 2;
	int64_t m = (a.x - (int64_t)px * FIX_ONE) * dy + dx * (y - a.y) - FIX_ONE / 2 * dy;
	int64_t x;

	e->den = FIX_ONE * dy;
	if (dy < SMALL && dx > -SMALL && dx < SMALL) {
		x = ceil_div32((int32_t)m, (int32_t)e->den);
		e->step = floor_div32((int32_t)dx, (int32_t)dy);
	} else {
		x = ceil_div(m, e->den);
		e->step = floor_div(dx, dy);
	}
	e->x = px + (int32_t)x;
	e->err = x * e->den - m;
	e->step_err = FIX_ONE * (dx - e->step * dy);
	return true;
}

bool scan_edge_init(struct scan_edge *e, struct fix_point a, struct fix_point b)
{
	bool any;

	if (a.y <= b.y)
		return scan_edge_down(e, a, b);
	any = scan_edge_down(e, b, a);
	e->dir = -1;
	return any;
}

void scan_edge_skip(struct scan_edge *e, int32_t rows)
{
	int64_t k = rows;
	int64_t q = ceil_div(e->step_err * k - e->err, e->den);

	e->x += (int32_t)(e->step * k + q);
	e->err = q * e->den + e->err - e->step_err * k;
}

void scan_order(uint32_t *order, uint32_t *starts, const void *recs, size_t size,
		uint32_t n, int32_t row0, int32_t nrows)
{
	const char *base = recs;
	int32_t row;

	memset(starts, 0, ((size_t)nrows + 1) * sizeof(*starts));
	for (uint32_t i = 0; i < n; i++) {
		memcpy(&row, base + i * size, sizeof(row));
		starts[row - row0 + 1]++;
	}
	for (int32_t r = 0; r < nrows; r++)
		starts[r + 1] += starts[r];
	for (uint32_t i = 0; i < n; i++) {
		memcpy(&row, base + i * size, sizeof(row));
		order[starts[row - row0]++] = i;
	}
	for (int32_t r = nrows; r > 0; r--)
		starts[r] = starts[r - 1];
	starts[0] = 0;
}
