/* SPDX-License-Identifier: MIT */
/*
 * Triangle meshes (raster_draw_mesh). Aliased: every pixel centre inside
 * the union is drawn exactly once, checked against an independent
 * per-triangle counting oracle (exact edge functions with the top-left
 * rule on the 24.8 corners) on random planar triangulations, fans,
 * slivers and vertices on pixel centres and edges. Antialiased: a mesh
 * equals its outline filled by raster_fill_polygon in every aa mode.
 * Gouraud colour against a double-precision barycentric reference, also
 * perspective-correct; adaptive colour samples at hard edges; strips and
 * fans against lists; clipping; huge and tiny coordinates; bad input.
 * Prints rough timings.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../check.h"
#include "../image.h"
#include "raster.h"

#define PI 3.14159265358979323846
#define BLACK 0xff000000u
#define WHITE 0xffffffffu

static struct raster_ctx *ctx;

/* ---- images ---- */

static int chan_diff(uint32_t a, uint32_t b)
{
	int worst = 0;

	for (int sh = 0; sh < 32; sh += 8) {
		int d = abs((int)(a >> sh & 0xff) - (int)(b >> sh & 0xff));

		worst = d > worst ? d : worst;
	}
	return worst;
}

/* The largest channel difference over the window [x0, x1) x [y0, y1). */
static int max_diff_in(const struct img *a, const struct img *b, int x0, int y0, int x1, int y1)
{
	int worst = 0;

	for (int y = y0; y < y1; y++)
		for (int x = x0; x < x1; x++) {
			int d = chan_diff(px(a, x, y), px(b, x, y));

			worst = d > worst ? d : worst;
		}
	return worst;
}

static int max_diff(const struct img *a, const struct img *b)
{
	return max_diff_in(a, b, 0, 0, a->s.width, a->s.height);
}

/* ---- random numbers ---- */

#define RNG_SEED 0x9e3779b97f4a7c15ull
#include "../rng.h"

static uint32_t rnd_color(void)
{
	return (uint32_t)(rnd() * 4294967296.0);
}

/* ---- meshes ---- */

struct tmesh {
	struct raster_vertex *v;
	uint32_t *idx;
	uint32_t nv, ni;
};

static void tmesh_free(struct tmesh *t)
{
	free(t->v);
	free(t->idx);
}

static struct raster_mesh as_mesh(const struct tmesh *t, uint32_t attrs)
{
	return (struct raster_mesh){ t->v, t->nv, attrs, t->idx, t->ni, RASTER_TRIANGLES, NULL };
}

static int draw(struct img *im, const struct raster_mesh *m, enum raster_aa aa, uint32_t color)
{
	struct raster_style st = raster_style_default();

	st.aa = aa;
	st.color = color;
	st.seed = 7;
	return raster_draw_mesh(ctx, &im->s, m, &st, NULL, NULL);
}

static int fill(struct img *im, const struct raster_point *p, uint32_t n, enum raster_aa aa,
		uint32_t color)
{
	struct raster_style st = raster_style_default();

	st.aa = aa;
	st.color = color;
	st.seed = 7;
	return raster_fill_polygon(ctx, &im->s, p, &n, 1, &st);
}

/* Twice the signed area of a b c, positive when counter-clockwise on screen. */
static double orient(const struct raster_vertex *a, const struct raster_vertex *b,
		     const struct raster_vertex *c)
{
	return (b->x - a->x) * (c->y - a->y) - (b->y - a->y) * (c->x - a->x);
}

/*
 * An nx x ny grid of cells over [x0, x0 + w] x [y0, y0 + h], each split
 * into two triangles along a random diagonal; inner vertices are moved
 * by up to jitter of a cell. The outline through every boundary vertex
 * goes to *outline (2 (nx + ny) points, counter-clockwise on screen).
 */
static struct tmesh grid_mesh(int nx, int ny, double x0, double y0, double w, double h,
			      double jitter, struct raster_point *outline)
{
	struct tmesh t = { malloc(sizeof(struct raster_vertex) * (size_t)((nx + 1) * (ny + 1))),
			   malloc(sizeof(uint32_t) * (size_t)(6 * nx * ny)),
			   (uint32_t)((nx + 1) * (ny + 1)), (uint32_t)(6 * nx * ny) };
	uint32_t k = 0, o = 0;

	for (int j = 0; j <= ny; j++) {
		for (int i = 0; i <= nx; i++) {
			double dx = 0, dy = 0;

			if (i > 0 && i < nx && j > 0 && j < ny) {
				dx = rnd_in(-jitter, jitter) * w / nx;
				dy = rnd_in(-jitter, jitter) * h / ny;
			}
			t.v[j * (nx + 1) + i] = (struct raster_vertex){
				.x = x0 + w * i / nx + dx, .y = y0 + h * j / ny + dy, .w = 1,
				.color = rnd_color() | 0xff000000u, .z = rnd(),
			};
		}
	}
	for (int j = 0; j < ny; j++) {
		for (int i = 0; i < nx; i++) {
			uint32_t a = (uint32_t)(j * (nx + 1) + i), b = a + 1;
			uint32_t c = a + (uint32_t)(nx + 1), d = c + 1;

			/* a random diagonal, unless it folds the cell (jittered cells may be concave) */
			bool ad = rnd() < 0.5;
			double ar1 = orient(&t.v[a], &t.v[b], &t.v[d]), ar2 = orient(&t.v[a], &t.v[d], &t.v[c]);
			double ar3 = orient(&t.v[a], &t.v[b], &t.v[c]), ar4 = orient(&t.v[b], &t.v[d], &t.v[c]);

			if (ad ? ar1 <= 0 || ar2 <= 0 : ar3 <= 0 || ar4 <= 0)
				ad = !ad;
			if (ad) {
				uint32_t q[6] = { a, b, d, a, d, c };

				memcpy(t.idx + k, q, sizeof(q));
			} else {
				uint32_t q[6] = { a, b, c, b, d, c };

				memcpy(t.idx + k, q, sizeof(q));
			}
			k += 6;
		}
	}
	if (outline) {
		for (int i = 0; i < nx; i++)
			outline[o++] = (struct raster_point){ t.v[i].x, t.v[i].y };
		for (int j = 0; j < ny; j++)
			outline[o++] = (struct raster_point){ t.v[j * (nx + 1) + nx].x,
							      t.v[j * (nx + 1) + nx].y };
		for (int i = nx; i > 0; i--)
			outline[o++] = (struct raster_point){ t.v[ny * (nx + 1) + i].x,
							      t.v[ny * (nx + 1) + i].y };
		for (int j = ny; j > 0; j--)
			outline[o++] = (struct raster_point){ t.v[j * (nx + 1)].x,
							      t.v[j * (nx + 1)].y };
	}
	return t;
}

/* A fan of n triangles around (cx, cy), rim of radius r: a disc; the rim to *outline. */
static struct tmesh fan_mesh(uint32_t n, double cx, double cy, double r,
			     struct raster_point *outline)
{
	struct tmesh t = { malloc(sizeof(struct raster_vertex) * (n + 1)),
			   malloc(sizeof(uint32_t) * 3 * n), n + 1, 3 * n };

	t.v[0] = (struct raster_vertex){ .x = cx, .y = cy, .w = 1, .color = WHITE };
	for (uint32_t i = 0; i < n; i++) {
		double a = 2 * PI * i / n;

		t.v[i + 1] = (struct raster_vertex){ .x = cx + r * cos(a), .y = cy + r * sin(a),
						     .w = 1, .color = rnd_color() };
		if (outline)
			outline[i] = (struct raster_point){ t.v[i + 1].x, t.v[i + 1].y };
		t.idx[3 * i] = 0;
		t.idx[3 * i + 1] = i + 1;
		t.idx[3 * i + 2] = i + 1 < n ? i + 2 : 1;
	}
	return t;
}

/* ---- aliased: the top-left rule, counted triangle by triangle ---- */

static int64_t snap256(double v)
{
	return (int64_t)llrint(v * 256);
}

/*
 * The oracle: how many of the mesh's triangles claim each pixel centre,
 * by exact edge functions on the corners snapped to 1/256 px: a centre on
 * an edge belongs to the triangle when the edge is a left edge (the
 * inside to its right) or a top edge (horizontal, the inside below it).
 * Only for corners within 2^20 px. counts has w * h entries.
 */
static void oracle_counts(const struct tmesh *t, int w, int h, int *counts, int *owner)
{
	memset(counts, 0, sizeof(int) * (size_t)w * (size_t)h);
	for (int i = 0; owner && i < w * h; i++)
		owner[i] = -1;
	for (uint32_t k = 0; k + 2 < t->ni; k += 3) {
		int64_t x[3], y[3];

		for (int i = 0; i < 3; i++) {
			x[i] = snap256(t->v[t->idx[k + (uint32_t)i]].x);
			y[i] = snap256(t->v[t->idx[k + (uint32_t)i]].y);
		}

		int64_t area = (x[1] - x[0]) * (y[2] - y[0]) - (y[1] - y[0]) * (x[2] - x[0]);

		if (!area)
			continue;
		if (area < 0) {
			int64_t tx = x[1], ty = y[1];

			x[1] = x[2], y[1] = y[2], x[2] = tx, y[2] = ty;
		}

		int64_t lo_x = x[0], hi_x = x[0], lo_y = y[0], hi_y = y[0];

		for (int i = 1; i < 3; i++) {
			lo_x = x[i] < lo_x ? x[i] : lo_x, hi_x = x[i] > hi_x ? x[i] : hi_x;
			lo_y = y[i] < lo_y ? y[i] : lo_y, hi_y = y[i] > hi_y ? y[i] : hi_y;
		}

		int xa = (int)fmax(0, floor(lo_x / 256.0) - 1), xb = (int)fmin(w, ceil(hi_x / 256.0) + 1);
		int ya = (int)fmax(0, floor(lo_y / 256.0) - 1), yb = (int)fmin(h, ceil(hi_y / 256.0) + 1);

		for (int py = ya; py < yb; py++) {
			for (int pxl = xa; pxl < xb; pxl++) {
				int64_t cx = 256 * (int64_t)pxl + 128, cy = 256 * (int64_t)py + 128;
				bool in = true;

				for (int i = 0; i < 3 && in; i++) {
					int j = (i + 1) % 3;
					int64_t dx = x[j] - x[i], dy = y[j] - y[i];
					int64_t e = dx * (cy - y[i]) - dy * (cx - x[i]);
					bool tie = dy < 0 || (dy == 0 && dx > 0);

					in = e > 0 || (e == 0 && tie);
				}
				counts[py * w + pxl] += in;
				if (in && owner)
					owner[py * w + pxl] = (int)(k / 3);
			}
		}
	}
}

/* Each triangle drawn alone, aliased, as its own mesh: how many set each pixel. */
static void drawn_counts(const struct tmesh *t, int w, int h, int *counts)
{
	struct img im = img_new(w, h, 0);

	memset(counts, 0, sizeof(int) * (size_t)w * (size_t)h);
	for (uint32_t k = 0; k + 2 < t->ni; k += 3) {
		struct raster_mesh m = { t->v, t->nv, 0, t->idx + k, 3, RASTER_TRIANGLES, NULL };
		double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;

		CHECK(draw(&im, &m, RASTER_AA_NONE, WHITE) == 0, "triangle %u", k / 3);
		for (int i = 0; i < 3; i++) {
			const struct raster_vertex *v = &t->v[t->idx[k + (uint32_t)i]];

			x0 = fmin(x0, v->x), x1 = fmax(x1, v->x);
			y0 = fmin(y0, v->y), y1 = fmax(y1, v->y);
		}

		int ya = (int)fmax(0, floor(y0) - 1), yb = (int)fmin(h, ceil(y1) + 1);
		int xa = (int)fmax(0, floor(x0) - 1), xb = (int)fmin(w, ceil(x1) + 1);

		for (int y = ya; y < yb; y++) {
			for (int x = xa; x < xb; x++) {
				uint32_t *p = &im.px[(size_t)y * (size_t)im.s.stride + (size_t)x];

				counts[y * w + x] += *p != 0;
				*p = 0;
			}
		}
	}
	img_free(&im);
}

/* Whether (x, y) is inside the closed polygon o by more than margin px (even-odd, doubles). */
static bool well_inside(const struct raster_point *o, uint32_t n, double x, double y,
			double margin)
{
	bool in = false;

	for (uint32_t i = 0, j = n - 1; i < n; j = i++) {
		double ax = o[j].x, ay = o[j].y, bx = o[i].x, by = o[i].y;
		double ex = bx - ax, ey = by - ay, len = hypot(ex, ey);
		double t = len > 0 ? ((x - ax) * ex + (y - ay) * ey) / (len * len) : 0;

		t = t < 0 ? 0 : t > 1 ? 1 : t;
		if (hypot(x - ax - t * ex, y - ay - t * ey) <= margin)
			return false;
		if ((ay > y) != (by > y) && x < ax + (y - ay) * ex / ey)
			in = !in;
	}
	return in;
}

/*
 * Aliased watertightness of mesh t on a w x h surface: each triangle drawn
 * alone sets exactly the centres the oracle gives it; the mesh drawn in
 * one call sets exactly the centres some triangle claims, each blended
 * once (a translucent colour, the same everywhere); with an outline (a
 * planar mesh), no centre is claimed twice and every centre well inside
 * the outline is claimed.
 */
static void check_watertight(const char *what, const struct tmesh *t, int w, int h,
			     const struct raster_point *outline, uint32_t no)
{
	int *want = malloc(sizeof(int) * (size_t)w * (size_t)h);
	int *got = malloc(sizeof(int) * (size_t)w * (size_t)h);
	struct img im = img_new(w, h, BLACK);
	struct raster_mesh m = as_mesh(t, 0);
	uint32_t once = 0xff808080u;	/* 0x80ffffff over black */
	int wrong = 0, twice = 0, holes = 0, drawn = 0, count_diff = 0;

	oracle_counts(t, w, h, want, NULL);
	drawn_counts(t, w, h, got);
	CHECK(draw(&im, &m, RASTER_AA_NONE, 0x80ffffffu) == 0, "%s: draw", what);
	for (int y = 0; y < h; y++) {
		for (int x = 0; x < w; x++) {
			int c = want[y * w + x];
			uint32_t p = px(&im, x, y);

			count_diff += got[y * w + x] != c;
			wrong += p != (c ? once : BLACK);
			drawn += c > 0;
			if (!outline)
				continue;
			twice += c > 1;
			holes += !c && well_inside(outline, no, x + 0.5, y + 0.5, 1.0 / 128);
		}
	}
	CHECK(!count_diff, "%s: %d pixels where triangles drawn alone differ from the oracle", what,
	      count_diff);
	CHECK(!wrong, "%s: %d pixels not drawn exactly when claimed, exactly once", what, wrong);
	CHECK(!twice, "%s: %d centres claimed twice", what, twice);
	CHECK(!holes, "%s: %d centres inside claimed by none", what, holes);
	CHECK(drawn > 0, "%s: nothing drawn", what);
	img_free(&im);
	free(want);
	free(got);
}

static void test_aliased_random_triangulations(void)
{
	struct raster_point o[4096];

	for (int k = 0; k < 12; k++) {
		int nx = 2 + (int)(rnd() * 20), ny = 2 + (int)(rnd() * 20);
		struct tmesh t = grid_mesh(nx, ny, rnd_in(-5, 10), rnd_in(-5, 10), rnd_in(20, 90),
					   rnd_in(20, 90), 0.45, o);
		char what[32];

		snprintf(what, sizeof(what), "random %d", k);
		check_watertight(what, &t, 96, 96, o, 2 * (uint32_t)(nx + ny));
		tmesh_free(&t);
	}
}

/* A surface wide enough for strips of a few rows: the owners across strip boundaries. */
static void test_aliased_across_strips(void)
{
	struct raster_point o[4096];
	struct tmesh t = grid_mesh(40, 30, 2.7, 1.2, 3990.4, 93.3, 0.45, o);

	check_watertight("across strips", &t, 4000, 96, o, 2 * (40 + 30));
	tmesh_free(&t);
}

static void test_aliased_fan_of_1000(void)
{
	struct raster_point o[1000];
	struct tmesh t = fan_mesh(1000, 40.5, 40.5, 37.3, o);

	check_watertight("fan on a centre", &t, 80, 80, o, 1000);
	tmesh_free(&t);
	t = fan_mesh(1000, 40.25, 39.0, 37.3, o);
	check_watertight("fan on an edge", &t, 80, 80, o, 1000);
	tmesh_free(&t);
}

/* Slivers: cells far narrower than a pixel, and a fan whose triangles are needles. */
static void test_aliased_slivers(void)
{
	struct raster_point o[4096];
	struct tmesh t = grid_mesh(300, 3, 2.3, 4.1, 60.2, 50.7, 0.3, o);

	check_watertight("narrow cells", &t, 64, 64, o, 2 * (300 + 3));
	tmesh_free(&t);
	t = grid_mesh(2, 400, 2.3, 4.1, 60.2, 50.7, 0.3, o);
	check_watertight("flat cells", &t, 64, 64, o, 2 * (2 + 400));
	tmesh_free(&t);

	/* needles: a fan around a point, its rim points along a short arc far away */
	struct tmesh f = { malloc(sizeof(struct raster_vertex) * 502), malloc(sizeof(uint32_t) * 1500),
			   502, 1500 };

	f.v[0] = (struct raster_vertex){ .x = 1.7, .y = 2.2, .w = 1 };
	for (uint32_t i = 0; i <= 500; i++) {
		double a = 0.3 + 0.6 * i / 500;

		f.v[i + 1] = (struct raster_vertex){ .x = 1.7 + 90 * cos(a), .y = 2.2 + 90 * sin(a), .w = 1 };
	}
	for (uint32_t i = 0; i < 500; i++) {
		f.idx[3 * i] = 0;
		f.idx[3 * i + 1] = i + 1;
		f.idx[3 * i + 2] = i + 2;
	}
	check_watertight("needles", &f, 96, 96, NULL, 0);
	tmesh_free(&f);
}

/* Grids whose vertices lie exactly on pixel centres, on pixel edges and corners. */
static void test_aliased_special_positions(void)
{
	static const double origin[][2] = { { 0.5, 0.5 }, { 0, 0 }, { 0.5, 0 }, { 3, 3.5 } };
	struct raster_point o[256];

	for (int k = 0; k < 4; k++) {
		for (int cell = 1; cell <= 4; cell++) {
			int n = 40 / cell;
			struct tmesh t = grid_mesh(n, n, origin[k][0], origin[k][1], n * cell,
						   n * cell, 0, o);
			char what[48];

			/* inner vertices moved by half pixels, keeping the cells convex */
			for (int j = 1; cell > 1 && j < n; j++) {
				for (int i = 1; i < n; i++) {
					t.v[j * (n + 1) + i].x += 0.5 * floor(rnd() * 3 - 1);
					t.v[j * (n + 1) + i].y += 0.5 * floor(rnd() * 3 - 1);
				}
			}
			snprintf(what, sizeof(what), "grid at %g,%g cell %d", origin[k][0],
				 origin[k][1], cell);
			check_watertight(what, &t, 48, 48, o, 4 * (uint32_t)n);
			tmesh_free(&t);
		}
	}
}

/* ---- antialiased: a mesh equals its outline ---- */

static const char *aa_name[RASTER_AA_COUNT] = { "none",	  "exact",  "grid2",	  "grid4",   "grid8",
						"grid16", "jitter", "stochastic", "adaptive" };

/* The mesh (one colour) against the outline in every aa mode, translucent over a pattern. */
static void check_outline(const char *what, const struct tmesh *t, const struct raster_point *o,
			  uint32_t no, int w, int h)
{
	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		struct img a = img_new(w, h, 0), b = img_new(w, h, 0);
		struct raster_mesh m = as_mesh(t, 0);
		uint32_t color = 0x80c04020u;

		for (int y = 0; y < h; y++)
			for (int x = 0; x < w; x++)
				a.px[(size_t)y * (size_t)a.s.stride + (size_t)x] =
					b.px[(size_t)y * (size_t)b.s.stride + (size_t)x] =
						(x ^ y) & 8 ? 0xff303030u : 0xffa0a0a0u;
		CHECK(draw(&a, &m, aa, color) == 0, "%s %s: draw", what, aa_name[aa]);
		CHECK(fill(&b, o, no, aa, color) == 0, "%s %s: fill", what, aa_name[aa]);

		int d = max_diff(&a, &b);

		CHECK(d <= 1, "%s %s: mesh and outline differ by %d/255", what, aa_name[aa], d);
		img_free(&a);
		img_free(&b);
	}
}

static void test_aa_equals_outline(void)
{
	struct raster_point o[4096];
	struct tmesh t;

	/* 3000 px wide: strips of some 30 rows, so that the outline crosses several */
	t = grid_mesh(1, 1, 10.3, 12.7, 180.4, 170.1, 0, o);
	check_outline("square/2", &t, o, 4, 3000, 200);
	tmesh_free(&t);
	t = grid_mesh(10, 5, 10.3, 12.7, 180.4, 170.1, 0.3, o);
	check_outline("square/100", &t, o, 30, 3000, 200);
	tmesh_free(&t);
	t = grid_mesh(100, 50, 10.3, 12.7, 180.4, 170.1, 0.3, o);
	check_outline("square/10000", &t, o, 300, 3000, 200);
	tmesh_free(&t);
	t = fan_mesh(1000, 100.2, 99.7, 88.3, o);
	check_outline("disc/1000", &t, o, 1000, 3000, 200);
	tmesh_free(&t);
	t = grid_mesh(17, 13, 3.1, 5.9, 190.2, 187.7, 0.45, o);
	check_outline("random", &t, o, 60, 3000, 200);
	tmesh_free(&t);
}

/* ---- colour ---- */

/* A colour's channel k (0 alpha, 1 red, 2 green, 3 blue). */
static double chan(uint32_t c, int k)
{
	return (double)(c >> (24 - 8 * k) & 0xff);
}

/*
 * The reference colour of triangle a b c at (x, y), premultiplied, in
 * long double: barycentric weights by Cramer's rule, perspective-correct
 * with w (weights divided by w and renormalised).
 */
static void ref_color(const struct raster_vertex *v[3], bool persp, double x, double y,
		      long double out[4])
{
	long double ax = v[0]->x, ay = v[0]->y, bx = v[1]->x, by = v[1]->y;
	long double cx = v[2]->x, cy = v[2]->y;
	long double d = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
	long double l1 = ((x - ax) * (cy - ay) - (y - ay) * (cx - ax)) / d;
	long double l2 = ((bx - ax) * (y - ay) - (by - ay) * (x - ax)) / d;
	long double l[3] = { 1 - l1 - l2, l1, l2 }, s = 0, c[4] = { 0, 0, 0, 0 };

	if (persp) {
		for (int i = 0; i < 3; i++)
			s += l[i] /= v[i]->w;
		for (int i = 0; i < 3; i++)
			l[i] /= s;
	}
	for (int k = 0; k < 4; k++)
		for (int i = 0; i < 3; i++)
			c[k] += l[i] * chan(v[i]->color, k);
	out[0] = c[0];
	for (int k = 1; k < 4; k++)
		out[k] = c[k] * c[0] / 255;
}

/*
 * Gouraud colour, aliased, onto a transparent surface (which then holds
 * the premultiplied colour): at every centre a triangle owns, within
 * 1/255 (the 8-bit rounding is 1/2 of it) of the exact colour of the
 * owner at the centre. Centres within 1/64 px of an edge are left out
 * (which triangle owns them depends on the snapping).
 */
static void check_gouraud(const char *what, const struct tmesh *t, uint32_t attrs, int w, int h)
{
	int *cnt = malloc(sizeof(int) * (size_t)w * (size_t)h);
	int *own = malloc(sizeof(int) * (size_t)w * (size_t)h);
	struct img im = img_new(w, h, 0);
	struct raster_mesh m = as_mesh(t, attrs);
	long double worst = 0;
	int checked = 0;

	oracle_counts(t, w, h, cnt, own);
	CHECK(draw(&im, &m, RASTER_AA_NONE, WHITE) == 0, "%s: draw", what);
	for (int y = 0; y < h; y++) {
		for (int x = 0; x < w; x++) {
			int o = own[y * w + x];

			if (o < 0)
				continue;

			const struct raster_vertex *v[3];
			long double ref[4];
			uint32_t p = px(&im, x, y);
			bool near_edge = false;

			for (int i = 0; i < 3; i++)
				v[i] = &t->v[t->idx[3 * o + i]];
			for (int i = 0; i < 3; i++) {
				const struct raster_vertex *a = v[i], *b = v[(i + 1) % 3];
				double ex = b->x - a->x, ey = b->y - a->y;
				double dist = fabs(ex * (y + 0.5 - a->y) - ey * (x + 0.5 - a->x)) / hypot(ex, ey);

				near_edge = near_edge || dist < 1.0 / 64;
			}
			if (near_edge)
				continue;
			ref_color(v, attrs & RASTER_VERTEX_W, x + 0.5, y + 0.5, ref);
			for (int k = 0; k < 4; k++) {
				long double e = fabsl(ref[k] - chan(p, k));

				worst = e > worst ? e : worst;
			}
			checked++;
		}
	}
	CHECK(checked > w * h / 4, "%s: only %d pixels checked", what, checked);
	CHECK(worst <= 1.0L, "%s: colour off by %.3Lf/255", what, worst);
	img_free(&im);
	free(cnt);
	free(own);
}

static void test_gouraud_colour(void)
{
	for (int k = 0; k < 6; k++) {
		struct tmesh t = grid_mesh(3 + k, 4, 1.3, 2.1, 90.2, 85.7, 0.4, NULL);

		for (uint32_t i = 0; i < t.nv; i++) {
			t.v[i].color = rnd_color();
			if (k & 1)
				t.v[i].color |= 0xff000000u;
			t.v[i].w = rnd_in(0.25, 4);
		}
		check_gouraud(k & 1 ? "opaque" : "translucent", &t, RASTER_VERTEX_COLOR, 96, 96);
		check_gouraud(k & 1 ? "opaque perspective" : "translucent perspective", &t,
			      RASTER_VERTEX_COLOR | RASTER_VERTEX_W, 96, 96);
		tmesh_free(&t);
	}

	/* slivers and far vertices stay within the vertices' colours */
	struct raster_vertex v[3] = { { .x = -3e8, .y = 20.2, .w = 1, .color = 0xff102030u },
				      { .x = 3e8, .y = 20.7, .w = 1, .color = 0xff405060u },
				      { .x = 50.1, .y = 20.3, .w = 1, .color = 0xff708090u } };
	struct raster_mesh m = { v, 3, RASTER_VERTEX_COLOR, NULL, 3, RASTER_TRIANGLES, NULL };
	struct img im = img_new(100, 40, 0);
	int out_of_range = 0;

	CHECK(draw(&im, &m, RASTER_AA_EXACT, WHITE) == 0, "sliver");
	for (int y = 0; y < 40; y++) {
		for (int x = 0; x < 100; x++) {
			uint32_t p = px(&im, x, y);

			if (!p)
				continue;
			for (int k = 1; k < 4; k++)
				out_of_range += chan(p, k) > chan(0xff708090u, k);
		}
	}
	CHECK(!out_of_range, "a sliver went %d times past its vertices' colours", out_of_range);
	img_free(&im);
}

/* The exact area of triangle v inside pixel (x, y): Sutherland-Hodgman, then the shoelace. */
static double area_in_pixel(const struct raster_vertex *const v[3], int x, int y)
{
	double p[16][2], q[16][2];
	int n = 3;

	for (int i = 0; i < 3; i++)
		p[i][0] = v[i]->x, p[i][1] = v[i]->y;
	for (int side = 0; side < 4; side++) {
		int axis = side & 1, m = 0;
		double c = side < 2 ? (axis ? y : x) : (axis ? y + 1 : x + 1);

		for (int i = 0; i < n; i++) {
			double *a = p[i], *b = p[(i + 1) % n];
			bool ain = side < 2 ? a[axis] >= c : a[axis] <= c;
			bool bin = side < 2 ? b[axis] >= c : b[axis] <= c;

			if (ain)
				q[m][0] = a[0], q[m][1] = a[1], m++;
			if (ain != bin) {
				double tt = (c - a[axis]) / (b[axis] - a[axis]);

				q[m][0] = a[0] + tt * (b[0] - a[0]);
				q[m][1] = a[1] + tt * (b[1] - a[1]);
				q[m][axis] = c;
				m++;
			}
		}
		n = m;
		memcpy(p, q, sizeof(p));
	}

	double s = 0;

	for (int i = 0; i < n; i++)
		s += p[i][0] * p[(i + 1) % n][1] - p[(i + 1) % n][0] * p[i][1];
	return fabs(s) / 2;
}

/*
 * Adaptive colour samples: two triangles sharing an edge but not its
 * vertices, one red and one blue. Along the edge, adaptive mode gives each
 * pixel the area-weighted mean of the two; a grid mode keeps the owner's.
 * A smooth Gouraud mesh is the same in adaptive mode as in a grid mode
 * wherever both cover a pixel whole.
 */
static void test_adaptive_colour(void)
{
	struct raster_vertex v[6] = {
		{ .x = 4.2, .y = 3.1, .w = 1, .color = 0xffff0000u },
		{ .x = 90.3, .y = 7.7, .w = 1, .color = 0xffff0000u },
		{ .x = 11.6, .y = 91.4, .w = 1, .color = 0xffff0000u },
		{ .x = 90.3, .y = 7.7, .w = 1, .color = 0xff0000ffu },
		{ .x = 93.9, .y = 88.2, .w = 1, .color = 0xff0000ffu },
		{ .x = 11.6, .y = 91.4, .w = 1, .color = 0xff0000ffu },
	};
	struct raster_mesh m = { v, 6, RASTER_VERTEX_COLOR, NULL, 6, RASTER_TRIANGLES, NULL };
	struct img ad = img_new(100, 100, 0), gr = img_new(100, 100, 0);
	double worst = 0, worst_grid = 0, sum = 0;
	int n = 0;

	CHECK(draw(&ad, &m, RASTER_AA_ADAPTIVE, WHITE) == 0, "adaptive");
	CHECK(draw(&gr, &m, RASTER_AA_GRID8, WHITE) == 0, "grid");
	for (int y = 0; y < 100; y++) {
		for (int x = 0; x < 100; x++) {
			const struct raster_vertex *r[3] = { &v[0], &v[1], &v[2] }, *b[3] = { &v[3], &v[4], &v[5] };
			double ar = area_in_pixel(r, x, y), ab = area_in_pixel(b, x, y);

			if (ar + ab < 1 - 1e-9 || ar < 0.02 || ab < 0.02)
				continue;	/* only pixels covered whole, on the shared edge */

			double want_r = 255 * ar, want_b = 255 * ab;
			double e = fmax(fabs(chan(px(&ad, x, y), 1) - want_r), fabs(chan(px(&ad, x, y), 3) - want_b));
			double g = fmax(fabs(chan(px(&gr, x, y), 1) - want_r), fabs(chan(px(&gr, x, y), 3) - want_b));

			worst = e > worst ? e : worst;
			worst_grid = g > worst_grid ? g : worst_grid;
			sum += e;
			n++;
		}
	}
	CHECK(n > 80, "only %d edge pixels", n);
	printf("# adaptive colour at a hard edge: off by %.2f/255 at most, %.2f on average "
	       "(grid8: %.1f)\n", worst, sum / n, worst_grid);
	CHECK(worst <= 1.5 && sum / n <= 0.75, "adaptive edge colour off by %.1f/255 (mean %.2f)",
	      worst, sum / n);
	CHECK(worst_grid > 60, "the grid mode's edge colour is already the mean (off by %.1f)",
	      worst_grid);
	img_free(&ad);
	img_free(&gr);

	/*
	 * Overlapping: a blue triangle drawn over a red one (later in the mesh).
	 * Along the blue one's edges inside the red, the 8 x 8 samples give the
	 * area-weighted mean of what shows, within the grid's error.
	 */
	struct raster_vertex o[6] = {
		{ .x = 2.2, .y = 1.9, .w = 1, .color = 0xffff0000u },
		{ .x = 97.5, .y = 4.3, .w = 1, .color = 0xffff0000u },
		{ .x = 40.3, .y = 97.1, .w = 1, .color = 0xffff0000u },
		{ .x = 25.7, .y = 14.2, .w = 1, .color = 0xff0000ffu },
		{ .x = 71.1, .y = 19.6, .w = 1, .color = 0xff0000ffu },
		{ .x = 44.9, .y = 61.3, .w = 1, .color = 0xff0000ffu },
	};

	m.vertices = o;
	ad = img_new(100, 100, 0);
	CHECK(draw(&ad, &m, RASTER_AA_ADAPTIVE, WHITE) == 0, "adaptive overlap");
	worst = sum = 0, n = 0;
	for (int y = 0; y < 100; y++) {
		for (int x = 0; x < 100; x++) {
			const struct raster_vertex *r[3] = { &o[0], &o[1], &o[2] }, *b[3] = { &o[3], &o[4], &o[5] };
			double ab = area_in_pixel(b, x, y);

			if (area_in_pixel(r, x, y) < 1 - 1e-9 || ab < 0.02 || ab > 0.98)
				continue;	/* the blue one's edge pixels, inside the red one */

			double e = fmax(fabs(chan(px(&ad, x, y), 1) - 255 * (1 - ab)),
					fabs(chan(px(&ad, x, y), 3) - 255 * ab));

			worst = e > worst ? e : worst;
			sum += e;
			n++;
		}
	}
	CHECK(n > 40, "only %d edge pixels", n);
	printf("# adaptive colour where triangles overlap: off by %.2f/255 at most, %.2f on average\n",
	       worst, sum / n);
	CHECK(worst <= 10 && sum / n <= 3, "overlapping edge colour off by %.1f/255 (mean %.2f)",
	      worst, sum / n);
	img_free(&ad);

	struct tmesh t = grid_mesh(8, 8, 3.3, 2.7, 92.2, 93.4, 0.3, NULL);
	int differ = 0;

	for (uint32_t i = 0; i < t.nv; i++) {
		double x = t.v[i].x, y = t.v[i].y;
		uint32_t r = (uint32_t)lrint(128 + 100 * sin(x / 40));
		uint32_t g = (uint32_t)lrint(128 + 90 * cos(y / 35));

		t.v[i].color = 0xff000000u | r << 16 | g << 8 | (uint32_t)lrint(x + y);
	}
	m = as_mesh(&t, RASTER_VERTEX_COLOR);
	ad = img_new(100, 100, 0), gr = img_new(100, 100, 0);
	CHECK(draw(&ad, &m, RASTER_AA_ADAPTIVE, WHITE) == 0, "adaptive smooth");
	CHECK(draw(&gr, &m, RASTER_AA_GRID2, WHITE) == 0, "grid smooth");
	for (int y = 0; y < 100; y++)
		for (int x = 0; x < 100; x++)
			if (px(&ad, x, y) >> 24 == 255 && px(&gr, x, y) >> 24 == 255)
				differ += px(&ad, x, y) != px(&gr, x, y);
	CHECK(!differ, "a smooth mesh changed at %d pixels in adaptive mode", differ);
	img_free(&ad);
	img_free(&gr);
	tmesh_free(&t);
}

/* ---- topologies, clipping, extremes ---- */

/* A strip and a fan each equal the same triangles as a list, in every mode. */
static void test_strip_and_fan_equal_list(void)
{
	struct raster_vertex v[40];
	uint32_t list[3 * 38];

	for (uint32_t i = 0; i < 40; i++)
		v[i] = (struct raster_vertex){ .x = 3 + 2.2 * i + rnd_in(-1, 1),
					       .y = (i & 1 ? 60 : 10) + rnd_in(-8, 8), .w = 1,
					       .color = rnd_color() };
	for (int topo = RASTER_TRIANGLE_STRIP; topo <= RASTER_TRIANGLE_FAN; topo++) {
		if (topo == RASTER_TRIANGLE_FAN) {
			for (uint32_t i = 1; i < 40; i++) {
				double a = 2 * PI * (i - 1) / 39 * 0.9;

				v[i].x = 45 + 40 * cos(a);
				v[i].y = 35 + 32 * sin(a);
			}
			v[0].x = 46.1, v[0].y = 34.2;
		}
		for (uint32_t j = 0; j < 38; j++) {
			list[3 * j] = topo == RASTER_TRIANGLE_STRIP ? j : 0;
			list[3 * j + 1] = j + 1;
			list[3 * j + 2] = j + 2;
		}
		for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
			struct img a = img_new(100, 72, BLACK), b = img_new(100, 72, BLACK);
			struct raster_mesh ms = { v, 40, RASTER_VERTEX_COLOR, NULL, 40, (enum raster_topology)topo, NULL };
			struct raster_mesh ml = { v, 40, RASTER_VERTEX_COLOR, list, 3 * 38, RASTER_TRIANGLES, NULL };

			CHECK(draw(&a, &ms, aa, WHITE) == 0, "topology %d", topo);
			CHECK(draw(&b, &ml, aa, WHITE) == 0, "list");
			CHECK(img_same(&a, &b), "%s %s differs from its list",
			      topo == RASTER_TRIANGLE_STRIP ? "strip" : "fan", aa_name[aa]);
			img_free(&a);
			img_free(&b);
		}
	}
}

/*
 * A mesh drawn with a clip leaves everything outside alone and draws the
 * same inside as without: exactly, when the clip is a band of rows (the
 * daemon's) or without antialiasing; within the rounding of the cut
 * edges otherwise (exact) or a sample flipped where the clip's sides cut
 * an edge (supersampling), as for polygons.
 */
static void test_clipped_equals_unclipped(void)
{
	static const int tol[RASTER_AA_COUNT] = { 0, 1, 128, 64, 32, 16, 64, 255, 255 };
	struct tmesh t = grid_mesh(9, 7, -20.3, -10.2, 2140.7, 120.1, 0.4, NULL);
	struct raster_mesh m = as_mesh(&t, RASTER_VERTEX_COLOR);
	struct raster_rect clips[] = { { 0, 17, 2100, 40 },  { 0, 40, 2100, 41 }, { 0, 0, 2100, 3 },
				       { 0, 63, 2100, 100 }, { 5, 7, 1021, 93 },  { 600, 0, 601, 100 },
				       { 1500, 30, 2100, 100 } };

	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		struct img full = img_new(2100, 100, BLACK);

		CHECK(draw(&full, &m, aa, WHITE) == 0, "full");
		for (size_t c = 0; c < sizeof(clips) / sizeof(clips[0]); c++) {
			struct raster_rect r = clips[c];
			struct img cl = img_new(2100, 100, BLACK);
			bool band = r.x0 == 0 && r.x1 == 2100;
			int outside = 0;

			cl.s.clip = r;
			CHECK(draw(&cl, &m, aa, WHITE) == 0, "clipped");
			for (int y = 0; y < 100; y++)
				for (int x = 0; x < 2100; x++)
					if (x < r.x0 || x >= r.x1 || y < r.y0 || y >= r.y1)
						outside += px(&cl, x, y) != BLACK;

			int d = max_diff_in(&cl, &full, r.x0, r.y0, r.x1, r.y1);
			int allowed = band && aa != RASTER_AA_EXACT ? 0 : tol[aa];

			CHECK(!outside, "%s clip %zu: %d pixels outside drawn", aa_name[aa], c, outside);
			CHECK(d <= allowed, "%s clip %zu: off by %d/255 inside", aa_name[aa], c, d);
			img_free(&cl);
		}
		img_free(&full);
	}
	tmesh_free(&t);
}

/* The whole surface inside a fan whose rim lies r away: every pixel drawn once. */
static void check_far_fan(double r, enum raster_aa aa)
{
	struct tmesh t = fan_mesh(24, 50.3, 40.7, r, NULL);
	struct raster_mesh m = as_mesh(&t, 0);
	struct img im = img_new(100, 80, BLACK);
	int wrong = 0;

	CHECK(draw(&im, &m, aa, 0x80ffffffu) == 0, "fan of radius %g", r);
	for (int y = 0; y < 80; y++)
		for (int x = 0; x < 100; x++)
			wrong += px(&im, x, y) != 0xff808080u;
	CHECK(!wrong, "fan of radius %g, %s: %d pixels not drawn exactly once", r, aa_name[aa], wrong);
	if (aa == RASTER_AA_NONE) {
		int *cnt = malloc(sizeof(int) * 100 * 80), bad = 0;

		drawn_counts(&t, 100, 80, cnt);
		for (int i = 0; i < 100 * 80; i++)
			bad += cnt[i] != 1;
		CHECK(!bad, "fan of radius %g: %d pixels claimed other than once", r, bad);
		free(cnt);
	}
	img_free(&im);
	tmesh_free(&t);
}

static void test_huge_and_tiny(void)
{
	static const double radii[] = { 1e5, 1e9, 1e15, 1e300, DBL_MAX / 4 };

	for (size_t i = 0; i < sizeof(radii) / sizeof(radii[0]); i++)
		for (int aa = 0; aa < RASTER_AA_COUNT; aa++)
			check_far_fan(radii[i], aa);

	/* a mesh 1e-9 px across: snapped, it is a point, and draws nothing */
	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		struct tmesh t = grid_mesh(10, 10, 20.5, 20.5, 1e-9, 1e-9, 0.3, NULL);
		struct raster_mesh m = as_mesh(&t, RASTER_VERTEX_COLOR);
		struct img im = img_new(40, 40, BLACK), z = img_new(40, 40, BLACK);

		CHECK(draw(&im, &m, aa, WHITE) == 0, "tiny");
		CHECK(img_same(&im, &z), "a mesh 1e-9 px across drew in %s", aa_name[aa]);
		img_free(&im);
		img_free(&z);
		tmesh_free(&t);
	}

	/* a fan whose rim points come in clusters 1e-9 px apart, and needles 1e9 px long */
	struct tmesh f = { malloc(sizeof(struct raster_vertex) * 301), malloc(sizeof(uint32_t) * 900),
			   301, 900 };
	struct raster_point o[300];

	f.v[0] = (struct raster_vertex){ .x = 30.2, .y = 29.9, .w = 1 };
	for (uint32_t i = 0; i < 300; i++) {
		double a = 2 * PI * (i / 3) / 100 + (i % 3) * 1e-11;

		f.v[i + 1] = (struct raster_vertex){ .x = 30.2 + 25 * cos(a), .y = 29.9 + 25 * sin(a), .w = 1 };
		o[i] = (struct raster_point){ f.v[i + 1].x, f.v[i + 1].y };
		f.idx[3 * i] = 0;
		f.idx[3 * i + 1] = i + 1;
		f.idx[3 * i + 2] = i + 1 < 300 ? i + 2 : 1;
	}
	check_watertight("clusters 1e-9 apart", &f, 64, 64, o, 300);
	tmesh_free(&f);
}

/* ---- bad input ---- */

static void test_bad_input(void)
{
	struct raster_vertex v[4] = { { .x = 1, .y = 1, .w = 1 }, { .x = 30, .y = 2, .w = 1 },
				      { .x = 3, .y = 30, .w = 1 }, { .x = 30, .y = 30, .w = 1 } };
	uint32_t idx[6] = { 0, 1, 2, 1, 3, 2 };
	struct img im = img_new(32, 32, BLACK), z = img_new(32, 32, BLACK), other = img_new(32, 32, BLACK);
	float dz[32 * 32];
	struct raster_depth depth = { dz, 32, 32, 32 };
	struct raster_depth_test test = { RASTER_DEPTH_LESS, true };
	struct raster_style st = raster_style_default();
	struct raster_mesh good = { v, 4, 0, idx, 6, RASTER_TRIANGLES, NULL };
	struct raster_mesh m;
	int n = 0;

	for (int i = 0; i < 32 * 32; i++)
		dz[i] = 1;

#define BAD(expr, why) do { \
		int e_ = (expr); \
		CHECK(e_ == -EINVAL, "%s: %d, not -EINVAL", why, e_); \
		n++; \
	} while (0)
	BAD(raster_draw_mesh(NULL, &im.s, &good, &st, NULL, NULL), "no context");
	BAD(raster_draw_mesh(ctx, NULL, &good, &st, NULL, NULL), "no surface");
	BAD(raster_draw_mesh(ctx, &im.s, NULL, &st, NULL, NULL), "no mesh");
	BAD(raster_draw_mesh(ctx, &im.s, &good, NULL, NULL, NULL), "no style");
	m = good, m.vertices = NULL;
	BAD(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL), "no vertices");
	m = good, m.nindices = 5;
	BAD(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL), "a list of 5");
	m = good, m.indices = NULL, m.nindices = 6;
	BAD(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL), "implicit indices past the vertices");
	m = good, m.attrs = 0x10;
	BAD(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL), "an unknown attribute");
	m = good, m.topology = RASTER_TOPOLOGY_COUNT;
	BAD(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL), "an unknown topology");
	idx[4] = 4;
	BAD(raster_draw_mesh(ctx, &im.s, &good, &st, NULL, NULL), "an index out of range");
	m = good, m.topology = RASTER_TRIANGLE_STRIP;
	BAD(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL), "a strip's index out of range");
	idx[4] = 3;

	static const double bad_values[] = { NAN, INFINITY, -INFINITY };

	for (int k = 0; k < 3; k++) {
		double b = bad_values[k];
		struct raster_vertex keep = v[3];

		v[3].x = b;
		BAD(raster_draw_mesh(ctx, &im.s, &good, &st, NULL, NULL), "x");
		v[3] = keep, v[3].y = b;
		BAD(raster_draw_mesh(ctx, &im.s, &good, &st, NULL, NULL), "y");
		v[3] = keep, v[3].z = b;
		m = good, m.attrs = RASTER_VERTEX_Z;
		BAD(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL), "z");
		m.attrs = 0;	/* not carried: ignored */
		CHECK(raster_draw_mesh(ctx, &other.s, &m, &st, NULL, NULL) == 0, "z not carried");
		v[3] = keep, v[3].w = b;
		m.attrs = RASTER_VERTEX_W;
		BAD(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL), "w");
		v[3] = keep, v[3].u = b;
		m.attrs = RASTER_VERTEX_UV;
		BAD(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL), "u");
		v[3] = keep, v[3].v = b;
		BAD(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL), "v");
		v[3] = keep;
	}
	for (int k = 0; k < 2; k++) {
		v[1].w = k ? -1 : 0;
		m = good, m.attrs = RASTER_VERTEX_W;
		BAD(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL), "w <= 0");
		v[1].w = 1;
	}
	BAD(raster_draw_mesh(ctx, &im.s, &good, &st, &depth, NULL), "depth without a test");
	test.func = RASTER_DEPTH_FUNC_COUNT;
	BAD(raster_draw_mesh(ctx, &im.s, &good, &st, &depth, &test), "an unknown depth function");
	test.func = RASTER_DEPTH_LESS;
	depth.width = 31;
	BAD(raster_draw_mesh(ctx, &im.s, &good, &st, &depth, &test), "a depth buffer of another size");
	depth.width = 32, depth.z = NULL;
	BAD(raster_draw_mesh(ctx, &im.s, &good, &st, &depth, &test), "a depth buffer without values");
	depth.z = dz, depth.stride = 31;
	BAD(raster_draw_mesh(ctx, &im.s, &good, &st, &depth, &test), "a depth stride below its width");
	depth.stride = 32;
	st.aa = RASTER_AA_COUNT;
	BAD(raster_draw_mesh(ctx, &im.s, &good, &st, NULL, NULL), "an unknown aa mode");
#undef BAD
	int touched = 0;

	for (int i = 0; i < 32 * 32; i++)
		touched += dz[i] != 1;
	CHECK(img_same(&im, &z), "bad input drew");
	CHECK(!touched, "bad input wrote %d depth values", touched);
	CHECK(n > 30, "only %d cases", n);

	/* nothing to draw is no error */
	m = good, m.nindices = 0;
	CHECK(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL) == -EINVAL, "aa still checked");
	st.aa = RASTER_AA_EXACT;
	CHECK(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL) == 0, "no indices");
	m = good, m.topology = RASTER_TRIANGLE_FAN, m.nindices = 2;
	CHECK(raster_draw_mesh(ctx, &im.s, &m, &st, NULL, NULL) == 0, "a fan of two points");
	CHECK(img_same(&im, &z), "an empty mesh drew");
	CHECK(!img_same(&other, &z), "the good mesh drew nothing");
	img_free(&im);
	img_free(&z);
	img_free(&other);
}

/*
 * Over the context's limit: -E2BIG, and nothing drawn or written, whatever
 * the limit (all scratch is reserved before the first pixel).
 */
static void test_scratch_limit(void)
{
	struct tmesh t = grid_mesh(60, 40, 3.3, 2.1, 3000.5, 250.2, 0.3, NULL);
	struct raster_mesh m = as_mesh(&t, RASTER_VERTEX_COLOR | RASTER_VERTEX_Z);
	float *dz = malloc(sizeof(float) * 3010 * 260);
	struct raster_depth depth = { dz, 3010, 260, 3010 };
	struct raster_depth_test test = { RASTER_DEPTH_LESS, true };
	int refused = 0;

	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		for (size_t limit = 4096; limit < (64u << 20); limit *= 2) {
			struct raster_ctx *c = raster_ctx_create();
			struct img im = img_new(3010, 260, BLACK), z = img_new(3010, 260, BLACK);
			struct raster_style st = raster_style_default();
			int touched = 0, err;

			for (size_t i = 0; i < 3010 * 260; i++)
				dz[i] = 1;
			st.aa = (enum raster_aa)aa;
			raster_ctx_set_limit(c, limit);
			err = raster_draw_mesh(c, &im.s, &m, &st, &depth, &test);
			for (size_t i = 0; i < 3010 * 260; i++)
				touched += dz[i] != 1;
			if (err) {
				refused++;
				CHECK(err == -E2BIG, "%s limit %zu: %d", aa_name[aa], limit, err);
				CHECK(img_same(&im, &z) && !touched, "%s limit %zu: refused but drew",
				      aa_name[aa], limit);
			} else {
				CHECK(!img_same(&im, &z) && touched, "%s limit %zu: drew nothing", aa_name[aa],
				      limit);
				CHECK(raster_ctx_bytes(c) <= limit, "%s: %zu bytes past the limit %zu",
				      aa_name[aa], raster_ctx_bytes(c), limit);
			}
			img_free(&im);
			img_free(&z);
			raster_ctx_destroy(c);
			if (!err)
				break;
		}
	}
	CHECK(refused > 0, "no limit refused");
	free(dz);
	tmesh_free(&t);
}

/* A small mesh on a large surface takes scratch of its own size, not the surface's. */
static void test_small_mesh_small_scratch(void)
{
	struct tmesh t = grid_mesh(2, 2, 2000.4, 1500.2, 12.2, 11.3, 0.3, NULL);
	struct raster_mesh m = as_mesh(&t, RASTER_VERTEX_COLOR);

	for (int aa = 0; aa < RASTER_AA_COUNT; aa++) {
		struct raster_ctx *c = raster_ctx_create();
		struct img im = img_new(4096, 2048, BLACK);
		struct raster_style st = raster_style_default();

		st.aa = (enum raster_aa)aa;
		CHECK(raster_draw_mesh(c, &im.s, &m, &st, NULL, NULL) == 0, "%s: draw", aa_name[aa]);
		printf("# %s: a 12 x 11 px mesh on 4096 x 2048: %zu bytes of scratch\n", aa_name[aa],
		       raster_ctx_bytes(c));
		CHECK(raster_ctx_bytes(c) < (256u << 10), "%s: %zu bytes of scratch", aa_name[aa],
		      raster_ctx_bytes(c));
		img_free(&im);
		raster_ctx_destroy(c);
	}
	tmesh_free(&t);
}

/* ---- speed ---- */

static double now_ms(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* n separate triangles of about area px^2 each, scattered over w x h, random colours and z. */
static struct tmesh soup(uint32_t n, int w, int h, double area)
{
	struct tmesh t = { malloc(sizeof(struct raster_vertex) * 3 * n), malloc(sizeof(uint32_t) * 3 * n),
			   3 * n, 3 * n };
	double r = sqrt(area * 4 / (3 * sqrt(3)));

	for (uint32_t i = 0; i < n; i++) {
		double cx = rnd_in(0, w), cy = rnd_in(0, h), a0 = rnd_in(0, 2 * PI), z = rnd();

		for (uint32_t k = 0; k < 3; k++) {
			double a = a0 + 2 * PI * k / 3;

			t.v[3 * i + k] = (struct raster_vertex){ .x = cx + r * cos(a), .y = cy + r * sin(a),
							       .z = z, .w = 1, .color = rnd_color() | 0xff000000u };
			t.idx[3 * i + k] = 3 * i + k;
		}
	}
	return t;
}

static double time_draw(struct img *im, const struct raster_mesh *m, enum raster_aa aa,
			struct raster_depth *depth, const struct raster_depth_test *test)
{
	struct raster_style st = raster_style_default();
	double best = INFINITY;

	st.aa = aa;
	for (int k = 0; k < 3; k++) {
		if (depth)
			raster_depth_clear(depth, NULL, FLT_MAX);

		double t0 = now_ms();

		CHECK(raster_draw_mesh(ctx, &im->s, m, &st, depth, test) == 0, "timed draw");
		best = fmin(best, now_ms() - t0);
	}
	return best;
}

static void test_speed(void)
{
	struct img im = img_new(1920, 1080, BLACK);
	struct tmesh g = grid_mesh(100, 50, 300.3, 200.7, 100 * 6.32, 50 * 6.32, 0.3, NULL);
	struct tmesh sp = soup(10000, 1920, 1080, 20);
	struct raster_mesh m = as_mesh(&g, RASTER_VERTEX_COLOR);
	float *z = malloc(sizeof(float) * 1920 * 1080);
	struct raster_depth depth = { z, 1920, 1080, 1920 };
	struct raster_depth_test test = { RASTER_DEPTH_LESS, true };

	printf("# mesh speed: 10000 Gouraud triangles of 20 px, 1920x1080: connected %.2f ms exact, ",
	       time_draw(&im, &m, RASTER_AA_EXACT, NULL, NULL));
	printf("%.2f ms aliased; ", time_draw(&im, &m, RASTER_AA_NONE, NULL, NULL));
	m = as_mesh(&sp, RASTER_VERTEX_COLOR);
	printf("scattered %.2f ms exact\n", time_draw(&im, &m, RASTER_AA_EXACT, NULL, NULL));
	tmesh_free(&sp);
	sp = soup(100000, 1920, 1080, 20);
	m = as_mesh(&sp, RASTER_VERTEX_COLOR | RASTER_VERTEX_Z);

	double plain = time_draw(&im, &m, RASTER_AA_EXACT, NULL, NULL);
	double with = time_draw(&im, &m, RASTER_AA_EXACT, &depth, &test);
	double plain_a = time_draw(&im, &m, RASTER_AA_NONE, NULL, NULL);
	double with_a = time_draw(&im, &m, RASTER_AA_NONE, &depth, &test);

	printf("# mesh speed: 100000 triangles of 20 px: exact %.2f ms, with depth %.2f ms (x%.2f); "
	       "aliased %.2f ms, with depth %.2f ms (x%.2f)\n",
	       plain, with, with / plain, plain_a, with_a, with_a / plain_a);
	free(z);
	tmesh_free(&sp);
	tmesh_free(&g);
	img_free(&im);
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_aliased_random_triangulations);
	RUN(test_aliased_across_strips);
	RUN(test_aliased_fan_of_1000);
	RUN(test_aliased_slivers);
	RUN(test_aliased_special_positions);
	RUN(test_aa_equals_outline);
	RUN(test_gouraud_colour);
	RUN(test_adaptive_colour);
	RUN(test_strip_and_fan_equal_list);
	RUN(test_clipped_equals_unclipped);
	RUN(test_huge_and_tiny);
	RUN(test_bad_input);
	RUN(test_scratch_limit);
	RUN(test_small_mesh_small_scratch);
	RUN(test_speed);
	raster_ctx_destroy(ctx);
	return check_done();
}
