/* SPDX-License-Identifier: MIT */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "objects.h"

#define AREA 600
#define PI 3.14159265358979323846

enum kind { SEG, TRIANGLE, AATRAP };

/* count and batch as x11perf's: POLY = 1000 per request, triangles one each. */
static const struct test {
	const char *name;
	enum kind kind;
	int size;
	uint32_t count, batch;
	double target; /* objects.h */
} tests[] = {
	{"seg10", SEG, 10, 1000, 1000, 1},
	{"seg100", SEG, 100, 1000, 1000, 1},
	{"seg500", SEG, 500, 1000, 1000, 1},
	{"triangle10", TRIANGLE, 10, 1000, 1, 2},
	{"triangle100", TRIANGLE, 100, 100, 1, 0},
	{"aatrap10", AATRAP, 10, 1000, 1000, 2.5},
	{"aatrap100", AATRAP, 100, 1000, 1000, 2.5},
};

/* Cells of side cell px, column after column, wrapping inside AREA. */
static void cell_origin(uint32_t i, int cell, float *x, float *y)
{
	int per_col = AREA / cell, cols = AREA / cell;

	*y = (float)(i % per_col * cell);
	*x = (float)(i / per_col % cols * cell);
}

static void gen_seg(const struct test *t, uint32_t i, struct rd_point *p)
{
	double a = 2 * PI * i / t->count, r = t->size / 2.0;
	float x, y;

	cell_origin(i, t->size + 2, &x, &y);
	x += r + 1;
	y += r + 1;
	p[0] = (struct rd_point){(float)(x - r * cos(a)), (float)(y - r * sin(a))};
	p[1] = (struct rd_point){(float)(x + r * cos(a)), (float)(y + r * sin(a))};
}

static void gen_triangle(const struct test *t, uint32_t i, struct rd_point *p)
{
	double r = t->size * sqrt(3.0) / 2, phi = i * 2 * PI / 30;
	int cell = 2 * ((int)r + 1);
	float x, y;

	cell_origin(i, cell, &x, &y);
	for (int j = 0; j < 3; j++) {
		double a = phi + j * 2 * PI / 3;

		p[j] = (struct rd_point){(float)(x + cell / 2 + r * cos(a)),
					 (float)(y + cell / 2 + r * sin(a))};
	}
}

static void gen_trap(const struct test *t, uint32_t i, struct rd_point *p)
{
	float s = (float)t->size, skew = (float)(t->size - (int)(i % (t->size + 1)));
	float x, y;

	cell_origin(i, 2 * t->size, &x, &y);
	x += s;
	p[0] = (struct rd_point){x - skew, y};
	p[1] = (struct rd_point){x - skew + s, y};
	p[2] = (struct rd_point){x + skew, y + s};
	p[3] = (struct rd_point){x + skew - s, y + s};
}

/* Every object, its points rounded to whole pixels as x11perf's (XPoint, XSegment) are. */
static void generate(const struct test *t, struct objects *o)
{
	for (uint32_t i = 0; i < o->count; i++) {
		struct rd_point *p = o->pts + i * o->npoints;
		struct rd_point16 *q = o->pts16 + i * o->npoints;

		if (t->kind == SEG)
			gen_seg(t, i, p);
		else if (t->kind == TRIANGLE)
			gen_triangle(t, i, p);
		else
			gen_trap(t, i, p);
		for (uint32_t j = 0; j < o->npoints; j++) {
			q[j] = (struct rd_point16){(int16_t)lrintf(p[j].x), (int16_t)lrintf(p[j].y)};
			p[j] = (struct rd_point){q[j].x, q[j].y};
		}
	}
}

struct objects *objects_create(const char *name)
{
	static const uint32_t npoints[] = {[SEG] = 2, [TRIANGLE] = 3, [AATRAP] = 4};
	const struct test *t = NULL;
	struct objects *o;

	for (size_t i = 0; i < sizeof(tests) / sizeof(tests[0]); i++)
		if (!strcmp(tests[i].name, name))
			t = &tests[i];
	if (!t || !(o = calloc(1, sizeof(*o))))
		return NULL;
	*o = (struct objects){t->name, t->kind == SEG, t->kind == AATRAP, t->count, t->batch,
			      npoints[t->kind], NULL, NULL, NULL, t->target, true};
	o->pts = malloc(o->count * o->npoints * sizeof(*o->pts));
	o->pts16 = malloc(o->count * o->npoints * sizeof(*o->pts16));
	o->counts = malloc(o->batch * sizeof(*o->counts));
	if (!o->pts || !o->pts16 || !o->counts) {
		objects_destroy(o);
		return NULL;
	}
	for (uint32_t i = 0; i < o->batch; i++)
		o->counts[i] = o->npoints;
	generate(t, o);
	return o;
}

void objects_destroy(struct objects *o)
{
	if (!o)
		return;
	free(o->pts);
	free(o->pts16);
	free(o->counts);
	free(o);
}

int objects_draw(struct rd_conn *conn, const struct objects *o, uint32_t argb)
{
	int err = rd_set_color(conn, argb);

	for (uint32_t i = 0; i < o->count && !err; i += o->batch) {
		const struct rd_point *p = o->pts + i * o->npoints;
		const struct rd_point16 *q = o->pts16 + i * o->npoints;
		uint32_t n = o->count - i < o->batch ? o->count - i : o->batch;

		if (o->int16 && o->lines)
			err = rd_segments16(conn, q, n);
		else if (o->int16 && o->batch > 1)
			err = rd_polygons16(conn, q, o->counts, n);
		else if (o->int16)
			err = rd_polygon16(conn, q, &o->npoints, 1);
		else if (o->lines)
			err = rd_segments(conn, p, n);
		else if (o->batch > 1)
			err = rd_polygons(conn, p, o->counts, n);
		else
			err = rd_polygon(conn, p, &o->npoints, 1);
	}
	return err;
}
