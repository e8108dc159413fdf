/* SPDX-License-Identifier: MIT */
/*
 * raster_accum: glAccum's five operations between a surface and a float
 * accumulation buffer, one plain loop per operation and row, each pixel's
 * four floats one vector.
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <string.h>

#include "fill.h"

static int accum_check(const struct raster_accum *acc, const struct raster_surface *s,
		       enum raster_accum_op op, float value)
{
	int err = raster_surface_check(s);

	if (err)
		return err;
	if (!acc || !acc->rgba || acc->width != s->width || acc->height != s->height ||
	    acc->stride / 4 < acc->width)
		return -EINVAL;
	if ((unsigned)op >= RASTER_ACCUM_OP_COUNT || !isfinite(value))
		return -EINVAL;
	return 0;
}

/*
 * A pixel's four buffer values as one vector (GCC and clang extensions,
 * SSE2 or NEON code): every loop below is one vector operation a pixel.
 */
typedef float accum_v4 __attribute__((vector_size(16)));
typedef int32_t accum_i4 __attribute__((vector_size(16)));
typedef uint32_t accum_u4 __attribute__((vector_size(16)));

/* Pixel v's channels r, g, b, a in 1/255 units. */
static inline accum_v4 unpack(uint32_t v)
{
	accum_u4 c = ((accum_u4){0} + v) >> (accum_u4){16, 8, 0, 24} & 0xff;

	return __builtin_convertvector(c, accum_v4);
}

static inline accum_v4 load4(const float *a)
{
	accum_v4 v;

	memcpy(&v, a, sizeof(v));
	return v;
}

static inline void store4(float *a, accum_v4 v)
{
	memcpy(a, &v, sizeof(v));
}

/* a = k * p (keep false) or a + k * p, k folding the 1/255 in. */
static void row_load(float *restrict a, const uint32_t *restrict p, int32_t n, float k, bool keep)
{
	for (int32_t i = 0; i < n; i++) {
		accum_v4 v = k * unpack(p[i]);

		store4(a + 4 * i, keep ? load4(a + 4 * i) + v : v);
	}
}

/* a = a * mul + add. */
static void row_affine(float *a, int32_t n, float mul, float add)
{
	for (int32_t i = 0; i < n; i++)
		store4(a + 4 * i, load4(a + 4 * i) * mul + add);
}

/* x where x > lo, else lo; NaN gives lo. */
static inline accum_v4 vmax(accum_v4 x, accum_v4 lo)
{
	accum_i4 m = x > lo;

	return (accum_v4)(((accum_i4)x & m) | ((accum_i4)lo & ~m));
}

/* x where x < hi, else hi. */
static inline accum_v4 vmin(accum_v4 x, accum_v4 hi)
{
	accum_i4 m = x < hi;

	return (accum_v4)(((accum_i4)x & m) | ((accum_i4)hi & ~m));
}

/*
 * p = k a in 1/255 units (k = 255 value): alpha clamped to 0 .. 255, each
 * colour channel to 0 .. alpha, then every channel rounded to nearest once.
 */
static void row_return(uint32_t *restrict p, const float *restrict a, int32_t n, float k)
{
	for (int32_t i = 0; i < n; i++) {
		accum_v4 x = vmax(k * load4(a + 4 * i), (accum_v4){0});
		float al = x[3] < 255 ? x[3] : 255;

		x = vmin(x, (accum_v4){al, al, al, 255});
		accum_u4 c = __builtin_convertvector(x + 0.5f, accum_u4);

		p[i] = c[0] << 16 | c[1] << 8 | c[2] | c[3] << 24;
	}
}

int raster_accum(struct raster_accum *acc, struct raster_surface *s, enum raster_accum_op op,
		 float value, const struct raster_rect *rect)
{
	int err = accum_check(acc, s, op, value);

	if (err)
		return err;

	struct raster_rect r = raster_surface_box(s);

	if (rect)
		r = raster_rect_intersect(r, *rect);
	if (raster_rect_empty(r))
		return 0;

	int32_t n = r.x1 - r.x0;

	for (int32_t y = r.y0; y < r.y1; y++) {
		uint32_t *p = s->pixels + (size_t)y * (size_t)s->stride + (size_t)r.x0;
		float *a = acc->rgba + (size_t)y * (size_t)acc->stride + 4 * (size_t)r.x0;

		switch (op) {
		case RASTER_ACCUM_LOAD:
		case RASTER_ACCUM_ACCUM:
			row_load(a, p, n, value / 255.0f, op == RASTER_ACCUM_ACCUM);
			break;
		case RASTER_ACCUM_MULT:
			row_affine(a, n, value, 0);
			break;
		case RASTER_ACCUM_ADD:
			row_affine(a, n, 1, value);
			break;
		default:
			row_return(p, a, n, 255.0f * value);
			break;
		}
	}
	return 0;
}
