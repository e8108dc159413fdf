/* SPDX-License-Identifier: MIT */
/*
 * Depth buffers with raster_draw_mesh: raster_depth_clear; every depth
 * function against a reference, with and without writes; interpenetrating
 * triangles meeting on their analytic intersection line (also in
 * perspective); opaque meshes drawn in either order giving the same
 * picture; the stored z against a perspective-correct reference; depth
 * with antialiasing (silhouettes tested, not written); and the smallest z
 * separation resolved at far/near ratios 1e2 .. 1e6, printed.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../image.h"
#include "raster.h"

#define BLACK 0xff000000u
#define RED 0xffff0000u
#define BLUE 0xff0000ffu

static struct raster_ctx *ctx;

struct zbuf {
	float *z;
	struct raster_depth d;
};

static struct zbuf zbuf_new(int w, int h, float v)
{
	int stride = w + 2;
	struct zbuf b = { .z = malloc(sizeof(float) * (size_t)stride * (size_t)h) };

	for (size_t i = 0; i < (size_t)stride * (size_t)h; i++)
		b.z[i] = v;
	b.d = (struct raster_depth){ b.z, w, h, stride };
	return b;
}

static float zat(const struct zbuf *b, int x, int y)
{
	return b->z[(size_t)y * (size_t)b->d.stride + (size_t)x];
}

static uint64_t rng = 0x853c49e6748fea9bull;

static double rnd(void)
{
	rng ^= rng << 13;
	rng ^= rng >> 7;
	rng ^= rng << 17;
	return (double)(rng >> 11) / 9007199254740992.0;
}

static int draw(struct img *im, const struct raster_mesh *m, enum raster_aa aa, uint32_t color,
		struct zbuf *zb, enum raster_depth_func f, bool write)
{
	struct raster_style st = raster_style_default();
	struct raster_depth_test t = { f, write };

	st.aa = aa;
	st.color = color;
	return raster_draw_mesh(ctx, &im->s, m, &st, zb ? &zb->d : NULL, &t);
}

static void test_depth_clear(void)
{
	struct zbuf b = zbuf_new(10, 7, 5);
	struct raster_rect r = { 3, -2, 40, 4 }, none = { 4, 4, 4, 9 };
	int wrong = 0;

	CHECK(raster_depth_clear(&b.d, NULL, 1.5f) == 0, "clear all");
	CHECK(raster_depth_clear(&b.d, &r, -2.0f) == 0, "clear a rect");
	CHECK(raster_depth_clear(&b.d, &none, 9.0f) == 0, "clear nothing");
	for (int y = 0; y < 7; y++) {
		for (int x = 0; x < 12; x++) {
			float want = x >= 10 ? 5.0f : x >= 3 && y < 4 ? -2.0f : 1.5f;

			wrong += b.z[y * 12 + x] != want;
		}
	}
	CHECK(!wrong, "%d values wrong after clears (padding untouched)", wrong);
	CHECK(raster_depth_clear(&b.d, NULL, NAN) == -EINVAL, "NaN");
	CHECK(raster_depth_clear(&b.d, NULL, INFINITY) == -EINVAL, "infinity");
	CHECK(raster_depth_clear(NULL, NULL, 0) == -EINVAL, "no buffer");

	struct raster_depth bad = b.d;

	bad.z = NULL;
	CHECK(raster_depth_clear(&bad, NULL, 0) == -EINVAL, "no values");
	bad = b.d, bad.stride = 9;
	CHECK(raster_depth_clear(&bad, NULL, 0) == -EINVAL, "stride below width");
	bad = b.d, bad.height = 0;
	CHECK(raster_depth_clear(&bad, NULL, 0) == -EINVAL, "no rows");
	CHECK(b.z[0] == 1.5f, "a refused clear wrote");
	free(b.z);
}

/*
 * The reference comparison: a fragment at z passes against stored d when
 * the function admits how z compares with d (bits: less 1, equal 2,
 * greater 4), in the order of enum raster_depth_func.
 */
static bool ref_pass(enum raster_depth_func f, float z, float d)
{
	static const unsigned admits[RASTER_DEPTH_FUNC_COUNT] = {0, 1, 3, 2, 4, 6, 5, 7};
	unsigned how = z < d ? 1 : z == d ? 2 : 4;

	return admits[f] & how;
}

/* A quad over the whole w x h surface at depth z (two triangles sharing a diagonal). */
static void quad(struct raster_vertex v[4], int w, int h, double z)
{
	v[0] = (struct raster_vertex){ .x = -1, .y = -1, .z = z, .w = 1 };
	v[1] = (struct raster_vertex){ .x = w + 1, .y = -1, .z = z, .w = 1 };
	v[2] = (struct raster_vertex){ .x = w + 1, .y = h + 1, .z = z, .w = 1 };
	v[3] = (struct raster_vertex){ .x = -1, .y = h + 1, .z = z, .w = 1 };
}

static const uint32_t quad_idx[6] = { 0, 1, 2, 0, 2, 3 };

/*
 * Every function, writes on and off, against a buffer holding values
 * below, at and above the fragments' z (and -inf, +inf, the float
 * extremes): pixels drawn exactly where the reference passes, values
 * written exactly there with writes, nothing changed without.
 */
static void test_depth_functions(void)
{
	/* below, at and above 0.5 (by a float's spacing too), infinities and the float extremes */
	const float stored[] = { 0.25f, 0.5f, 0.75f, -INFINITY, INFINITY, FLT_MAX, -FLT_MAX,
				 0.5f, 0x1.000002p-1f, 0x1.fffffep-2f };
	struct raster_vertex v[4];
	struct raster_mesh m = { v, 4, RASTER_VERTEX_Z, quad_idx, 6, RASTER_TRIANGLES, NULL };

	quad(v, 40, 30, 0.5);
	for (int f = 0; f < RASTER_DEPTH_FUNC_COUNT; f++) {
		for (int write = 0; write < 2; write++) {
			for (int aa = 0; aa < 2; aa++) {
				struct img im = img_new(40, 30, BLACK);
				struct zbuf b = zbuf_new(40, 30, 0);
				int wrong_px = 0, wrong_z = 0;

				for (int y = 0; y < 30; y++)
					for (int x = 0; x < 40; x++)
						b.z[y * b.d.stride + x] = stored[(x + 3 * y) % 10];
				CHECK(draw(&im, &m, aa ? RASTER_AA_EXACT : RASTER_AA_NONE, RED, &b,
					   (enum raster_depth_func)f, write) == 0, "draw");
				for (int y = 0; y < 30; y++) {
					for (int x = 0; x < 40; x++) {
						float d = stored[(x + 3 * y) % 10];
						bool pass = ref_pass((enum raster_depth_func)f, 0.5f, d);

						wrong_px += px(&im, x, y) != (pass ? RED : BLACK);
						wrong_z += zat(&b, x, y) != (pass && write ? 0.5f : d);
					}
				}
				CHECK(!wrong_px, "func %d write %d aa %d: %d pixels wrong", f, write, aa, wrong_px);
				CHECK(!wrong_z, "func %d write %d aa %d: %d depth values wrong", f, write, aa,
				      wrong_z);
				free(b.z);
				img_free(&im);
			}
		}
	}

	/* without Z the fragments are at depth 0 */
	struct img im = img_new(40, 30, BLACK);
	struct zbuf b = zbuf_new(40, 30, 0.0f);

	m.attrs = 0;
	v[0].z = NAN;	/* not carried: not looked at */
	CHECK(draw(&im, &m, RASTER_AA_NONE, RED, &b, RASTER_DEPTH_LESS, true) == 0, "no Z");
	CHECK(px(&im, 20, 15) == BLACK, "depth 0 passed LESS against 0");
	CHECK(draw(&im, &m, RASTER_AA_NONE, RED, &b, RASTER_DEPTH_LEQUAL, true) == 0, "no Z");
	CHECK(px(&im, 20, 15) == RED, "depth 0 failed LEQUAL against 0");
	free(b.z);
	free(im.px);
}

/* ---- interpenetrating surfaces ---- */

/* A mesh of two triangles in one index list; vertices of a and b. */
struct pair {
	struct raster_vertex v[6];
	uint32_t ia[3], ib[3];
};

/* Whether (x, y) is inside triangle t by more than margin px. */
static bool inside_by(const double tx[3], const double ty[3], double x, double y, double margin)
{
	double area = (tx[1] - tx[0]) * (ty[2] - ty[0]) - (ty[1] - ty[0]) * (tx[2] - tx[0]);

	for (int i = 0; i < 3; i++) {
		int j = (i + 1) % 3;
		double ex = tx[j] - tx[i], ey = ty[j] - ty[i];
		double e = (ex * (y - ty[i]) - ey * (x - tx[i])) * (area > 0 ? 1 : -1);

		if (e / hypot(ex, ey) <= margin)
			return false;
	}
	return true;
}

/*
 * Two large triangles crossing in depth: a's z = 1 + 0.01 (x - 50) +
 * 0.007 (y - 40), b's z = 1. Drawn with LESS and writes (apart in either
 * order, and as one mesh), each pixel whose centre is more than 1 px from
 * the line where the planes meet shows the nearer one.
 */
static void test_interpenetrating(void)
{
	struct raster_vertex v[6];
	double ax[3] = { -5, 105, 40 }, ay[3] = { -5, 10, 95 }, bx[3] = { 110, -10, 60 },
	       by[3] = { -3, 20, 99 };

	for (int i = 0; i < 3; i++) {
		v[i] = (struct raster_vertex){ .x = ax[i], .y = ay[i], .w = 1,
					       .z = 1 + 0.01 * (ax[i] - 50) + 0.007 * (ay[i] - 40) };
		v[3 + i] = (struct raster_vertex){ .x = bx[i], .y = by[i], .w = 1, .z = 1 };
	}
	for (int mode = 0; mode < 3; mode++) {
		for (int aa = 0; aa < 2; aa++) {
			struct img im = img_new(100, 90, BLACK);
			struct zbuf b = zbuf_new(100, 90, FLT_MAX);
			uint32_t ia[3] = { 0, 1, 2 }, ib[3] = { 3, 4, 5 }, iab[6] = { 0, 1, 2, 3, 4, 5 };
			struct raster_mesh ma = { v, 6, RASTER_VERTEX_Z | RASTER_VERTEX_COLOR, ia, 3, RASTER_TRIANGLES, NULL };
			struct raster_mesh mb = ma, mab = ma;
			enum raster_aa mode_aa = aa ? RASTER_AA_EXACT : RASTER_AA_NONE;
			int wrong = 0, checked = 0;

			mb.indices = ib;
			mab.indices = iab, mab.nindices = 6;
			for (int i = 0; i < 3; i++)
				v[i].color = RED, v[3 + i].color = BLUE;
			if (mode == 0) {
				draw(&im, &ma, mode_aa, 0, &b, RASTER_DEPTH_LESS, true);
				draw(&im, &mb, mode_aa, 0, &b, RASTER_DEPTH_LESS, true);
			} else if (mode == 1) {
				draw(&im, &mb, mode_aa, 0, &b, RASTER_DEPTH_LESS, true);
				draw(&im, &ma, mode_aa, 0, &b, RASTER_DEPTH_LESS, true);
			} else {
				draw(&im, &mab, mode_aa, 0, &b, RASTER_DEPTH_LESS, true);
			}
			for (int y = 2; y < 88; y++) {
				for (int x = 2; x < 98; x++) {
					double cx = x + 0.5, cy = y + 0.5;
					double s = 0.01 * (cx - 50) + 0.007 * (cy - 40);
					double dist = fabs(s) / hypot(0.01, 0.007);

					if (dist <= 1 || !inside_by(ax, ay, cx, cy, 1) || !inside_by(bx, by, cx, cy, 1))
						continue;
					checked++;
					wrong += px(&im, x, y) != (s < 0 ? RED : BLUE);
				}
			}
			CHECK(checked > 3000, "only %d pixels checked", checked);
			CHECK(!wrong, "order %d aa %d: %d pixels away from the intersection wrong", mode, aa,
			      wrong);
			free(b.z);
			free(im.px);
		}
	}
}

/*
 * The same in perspective: two planes in eye space, projected with focal
 * length f onto a 120 x 100 surface, each vertex carrying w = its eye
 * depth and z = that depth. The stored z is the eye depth, interpolated
 * perspective-correctly, so the visible boundary is the projection of the
 * planes' intersection: checked against each pixel's ray meeting both.
 */
static void test_interpenetrating_perspective(void)
{
	const double f = 80, cx0 = 60, cy0 = 50;
	/* plane a: Z = 10 + 0.5 X, plane b: Z = 12 - 0.3 Y (eye space) */
	double pa[4][2] = { { -30, -30 }, { 30, -30 }, { 30, 30 }, { -30, 30 } };
	struct raster_vertex v[8];
	uint32_t idx[12] = { 0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7 };

	for (int i = 0; i < 4; i++) {
		double X = pa[i][0], Y = pa[i][1];
		double za = 10 + 0.5 * X, zb = 12 - 0.3 * Y;

		if (za < 1)
			za = 1;
		v[i] = (struct raster_vertex){ .x = cx0 + f * X / za, .y = cy0 + f * Y / za, .z = za,
					       .w = za, .color = RED };
		v[4 + i] = (struct raster_vertex){ .x = cx0 + f * X / zb, .y = cy0 + f * Y / zb, .z = zb,
						   .w = zb, .color = BLUE };
	}
	/* keep plane a's corners in front of the eye: X >= -18 makes Z >= 1 */
	for (int i = 0; i < 4; i++) {
		double X = pa[i][0] < -18 ? -18 : pa[i][0], Y = pa[i][1], za = 10 + 0.5 * X;

		v[i] = (struct raster_vertex){ .x = cx0 + f * X / za, .y = cy0 + f * Y / za, .z = za,
					       .w = za, .color = RED };
	}

	struct img im = img_new(120, 100, BLACK);
	struct zbuf b = zbuf_new(120, 100, FLT_MAX);
	struct raster_mesh m = { v, 8, RASTER_VERTEX_Z | RASTER_VERTEX_W | RASTER_VERTEX_COLOR, idx, 12,
				 RASTER_TRIANGLES, NULL };
	int wrong = 0, checked = 0;
	double worst_z = 0;

	CHECK(draw(&im, &m, RASTER_AA_NONE, 0, &b, RASTER_DEPTH_LESS, true) == 0, "draw");
	for (int y = 0; y < 100; y++) {
		for (int x = 0; x < 120; x++) {
			/* the ray through the centre: X = Z dx, Y = Z dy */
			double dx = (x + 0.5 - cx0) / f, dy = (y + 0.5 - cy0) / f;
			double za = 10 / (1 - 0.5 * dx), zb = 12 / (1 + 0.3 * dy);
			double Xa = za * dx, Ya = za * dy, Xb = zb * dx, Yb = zb * dy;
			bool in_a = za > 0 && Xa >= -18 && Xa <= 30 && Ya >= -30 && Ya <= 30;
			bool in_b = zb > 0 && Xb >= -30 && Xb <= 30 && Yb >= -30 && Yb <= 30;

			if (!in_a || !in_b)
				continue;

			/* within 1 px of the boundary or of a quad's edge: rays 1 px away see otherwise */
			bool near = false;

			for (int k = 0; k < 16 && !near; k++) {
				double ang = 2 * 3.14159265358979 * k / 16;
				double ex = (x + 0.5 + cos(ang) - cx0) / f, ey = (y + 0.5 + sin(ang) - cy0) / f;
				double za2 = 10 / (1 - 0.5 * ex), zb2 = 12 / (1 + 0.3 * ey);
				bool a2 = za2 > 0 && za2 * ex >= -18 && za2 * ex <= 30 && fabs(za2 * ey) <= 30;
				bool b2 = zb2 > 0 && fabs(zb2 * ex) <= 30 && fabs(zb2 * ey) <= 30;

				near = (za2 < zb2) != (za < zb) || !a2 || !b2;
			}
			if (near)
				continue;
			checked++;
			wrong += px(&im, x, y) != (za < zb ? RED : BLUE);

			double zt = za < zb ? za : zb, zs = zat(&b, x, y);

			worst_z = fabs(zs - zt) / zt > worst_z ? fabs(zs - zt) / zt : worst_z;
		}
	}
	CHECK(checked > 2000, "only %d pixels checked", checked);
	CHECK(!wrong, "%d pixels away from the intersection wrong", wrong);
	CHECK(worst_z < 1e-6, "stored eye depth off by %g (relative)", worst_z);
	free(b.z);
	free(im.px);
}

/* ---- painter's order ---- */

/* n separate triangles at random places and tilts: no two at one depth anywhere, almost surely. */
static struct raster_vertex *random_tris(uint32_t n, int w, int h)
{
	struct raster_vertex *v = malloc(sizeof(*v) * 3 * n);

	for (uint32_t i = 0; i < 3 * n; i++)
		v[i] = (struct raster_vertex){ .x = rnd() * (w + 20) - 10, .y = rnd() * (h + 20) - 10,
					       .z = rnd(), .w = 0.5 + rnd(),
					       .color = 0xff000000u | (uint32_t)(rnd() * 16777216.0) };
	return v;
}

/*
 * Opaque meshes A and B drawn with LESS and writes: A then B equals B then
 * A, pixel for pixel and value for value; and one mesh holding A's
 * triangles then B's equals one holding B's then A's. With and without W.
 */
static void test_order_independence(void)
{
	for (int k = 0; k < 8; k++) {
		uint32_t n = 30;
		struct raster_vertex *va = random_tris(n, 80, 60), *vb = random_tris(n, 80, 60);
		struct raster_vertex *vab = malloc(sizeof(*vab) * 6 * n), *vba = malloc(sizeof(*vba) * 6 * n);
		uint32_t attrs = RASTER_VERTEX_Z | RASTER_VERTEX_COLOR | (k & 1 ? RASTER_VERTEX_W : 0);
		struct raster_mesh ma = { va, 3 * n, attrs, NULL, 3 * n, RASTER_TRIANGLES, NULL };
		struct raster_mesh mb = { vb, 3 * n, attrs, NULL, 3 * n, RASTER_TRIANGLES, NULL };
		struct raster_mesh mab = { vab, 6 * n, attrs, NULL, 6 * n, RASTER_TRIANGLES, NULL };
		struct raster_mesh mba = { vba, 6 * n, attrs, NULL, 6 * n, RASTER_TRIANGLES, NULL };
		struct img i1 = img_new(80, 60, BLACK), i2 = img_new(80, 60, BLACK);
		struct img i3 = img_new(80, 60, BLACK), i4 = img_new(80, 60, BLACK);
		struct zbuf z1 = zbuf_new(80, 60, FLT_MAX), z2 = zbuf_new(80, 60, FLT_MAX);
		struct zbuf z3 = zbuf_new(80, 60, FLT_MAX), z4 = zbuf_new(80, 60, FLT_MAX);
		size_t pb = sizeof(uint32_t) * (size_t)i1.s.stride * 60;
		size_t zb = sizeof(float) * (size_t)z1.d.stride * 60;

		memcpy(vab, va, sizeof(*va) * 3 * n);
		memcpy(vab + 3 * n, vb, sizeof(*vb) * 3 * n);
		memcpy(vba, vb, sizeof(*vb) * 3 * n);
		memcpy(vba + 3 * n, va, sizeof(*va) * 3 * n);
		draw(&i1, &ma, RASTER_AA_NONE, 0, &z1, RASTER_DEPTH_LESS, true);
		draw(&i1, &mb, RASTER_AA_NONE, 0, &z1, RASTER_DEPTH_LESS, true);
		draw(&i2, &mb, RASTER_AA_NONE, 0, &z2, RASTER_DEPTH_LESS, true);
		draw(&i2, &ma, RASTER_AA_NONE, 0, &z2, RASTER_DEPTH_LESS, true);
		draw(&i3, &mab, RASTER_AA_NONE, 0, &z3, RASTER_DEPTH_LESS, true);
		draw(&i4, &mba, RASTER_AA_NONE, 0, &z4, RASTER_DEPTH_LESS, true);
		CHECK(!memcmp(i1.px, i2.px, pb), "case %d: A then B differs from B then A", k);
		CHECK(!memcmp(z1.z, z2.z, zb), "case %d: their depth buffers differ", k);
		CHECK(!memcmp(i3.px, i4.px, pb), "case %d: one mesh depends on its order", k);
		CHECK(!memcmp(i1.px, i3.px, pb), "case %d: one mesh differs from two draws", k);
		CHECK(!memcmp(z3.z, z4.z, zb), "case %d: one mesh's depth depends on its order", k);
		free(va), free(vb), free(vab), free(vba);
		free(i1.px), free(i2.px), free(i3.px), free(i4.px);
		free(z1.z), free(z2.z), free(z3.z), free(z4.z);
	}
}

/* ---- stored values, antialiasing ---- */

/*
 * With W the stored z is the perspective-correct interpolation of z at the
 * centre (z/w and 1/w linear on screen), within float rounding of a long
 * double reference; without W the screen-linear one.
 */
static void test_stored_z(void)
{
	for (int k = 0; k < 40; k++) {
		struct raster_vertex v[3];
		bool persp = k & 1;

		for (int i = 0; i < 3; i++)
			v[i] = (struct raster_vertex){ .x = rnd() * 60 - 5, .y = rnd() * 50 - 5,
						       .z = rnd() * 100 - 20, .w = 0.1 + 10 * rnd() };

		struct raster_mesh m = { v, 3, RASTER_VERTEX_Z | (persp ? RASTER_VERTEX_W : 0), NULL, 3,
					 RASTER_TRIANGLES, NULL };
		struct img im = img_new(50, 40, BLACK);
		struct zbuf b = zbuf_new(50, 40, NAN);
		long double ax = v[0].x, ay = v[0].y, bx = v[1].x, by = v[1].y, cx = v[2].x, cy = v[2].y;
		long double d = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
		double worst = 0;

		if (fabsl(d) < 20)
			continue;	/* slivers: the snapped triangle owns centres the exact one does not */
		CHECK(draw(&im, &m, RASTER_AA_NONE, RED, &b, RASTER_DEPTH_ALWAYS, true) == 0, "draw");
		for (int y = 0; y < 40; y++) {
			for (int x = 0; x < 50; x++) {
				float s = zat(&b, x, y);

				if (s != s)
					continue;

				long double px_ = x + 0.5L, py_ = y + 0.5L;
				long double l1 = ((px_ - ax) * (cy - ay) - (py_ - ay) * (cx - ax)) / d;
				long double l2 = ((bx - ax) * (py_ - ay) - (by - ay) * (px_ - ax)) / d;
				long double l[3] = { 1 - l1 - l2, l1, l2 }, num = 0, den = 0;

				if (l[0] < -0.01L || l[1] < -0.01L || l[2] < -0.01L)
					continue;	/* snapped past the exact edge */
				for (int i = 0; i < 3; i++) {
					long double q = persp ? 1 / (long double)v[i].w : 1;

					num += l[i] * q * v[i].z;
					den += l[i] * q;
				}

				long double want = num / den;
				double zlo = fmin(v[0].z, fmin(v[1].z, v[2].z)), zhi = fmax(v[0].z, fmax(v[1].z, v[2].z));

				want = want < zlo ? zlo : want > zhi ? zhi : want;

				double e = (double)fabsl(s - want) / (fmax(fabs((double)want), 1e-3) * FLT_EPSILON);

				worst = e > worst ? e : worst;
			}
		}
		CHECK(worst <= 1.01, "case %d (%s): stored z off by %.2f float ulps", k,
		      persp ? "perspective" : "linear", worst);
		free(b.z);
		free(im.px);
	}
}

/*
 * With antialiasing, depth is still tested once per pixel at its centre:
 * pixels whose centre lies inside write, the silhouette's do not (they
 * are only tested, at the triangle's point nearest the centre).
 */
static void test_depth_with_aa(void)
{
	struct raster_vertex v[3] = { { .x = 5.3, .y = 4.1, .z = 0.5, .w = 1 },
				      { .x = 55.8, .y = 12.6, .z = 0.5, .w = 1 },
				      { .x = 20.2, .y = 47.9, .z = 0.5, .w = 1 } };
	struct raster_mesh m = { v, 3, RASTER_VERTEX_Z, NULL, 3, RASTER_TRIANGLES, NULL };

	for (int aa = 1; aa < RASTER_AA_COUNT; aa++) {
		struct img im = img_new(64, 56, BLACK), al = img_new(64, 56, BLACK), ref = img_new(64, 56, BLACK);
		struct zbuf b = zbuf_new(64, 56, 1.0f), c = zbuf_new(64, 56, 0.25f);
		struct raster_style st = raster_style_default();
		int wrong_write = 0, wrong_hidden = 0, drawn_edge = 0;

		draw(&al, &m, RASTER_AA_NONE, RED, NULL, RASTER_DEPTH_LESS, true);
		CHECK(draw(&im, &m, (enum raster_aa)aa, RED, &b, RASTER_DEPTH_LESS, true) == 0, "draw");
		st.aa = (enum raster_aa)aa;
		st.color = RED;
		raster_draw_mesh(ctx, &ref.s, &m, &st, NULL, NULL);
		for (int y = 0; y < 56; y++) {
			for (int x = 0; x < 64; x++) {
				bool centre = px(&al, x, y) == RED;

				wrong_write += zat(&b, x, y) != (centre ? 0.5f : 1.0f);
				drawn_edge += !centre && px(&im, x, y) != BLACK;
				wrong_hidden += px(&im, x, y) != px(&ref, x, y);
			}
		}
		CHECK(!wrong_write, "aa %d: %d pixels wrote other than those whose centre is inside", aa,
		      wrong_write);
		CHECK(drawn_edge > 20, "aa %d: the silhouette was not drawn (%d)", aa, drawn_edge);
		CHECK(!wrong_hidden, "aa %d: %d pixels differ from the mesh drawn without depth", aa,
		      wrong_hidden);

		/* behind what is there: nothing drawn, silhouette included, nothing written */
		struct img hid = img_new(64, 56, BLACK);
		int drawn = 0, written = 0;

		CHECK(draw(&hid, &m, (enum raster_aa)aa, RED, &c, RASTER_DEPTH_LESS, true) == 0, "draw");
		for (int y = 0; y < 56; y++)
			for (int x = 0; x < 64; x++)
				drawn += px(&hid, x, y) != BLACK, written += zat(&c, x, y) != 0.25f;
		CHECK(!drawn && !written, "aa %d: a hidden triangle drew %d pixels, wrote %d", aa, drawn,
		      written);
		free(im.px), free(al.px), free(ref.px), free(hid.px);
		free(b.z), free(c.z);
	}
}

/* ---- precision ---- */

/*
 * Whether a quad at eye depth d drawn after one at d + sep (perspective:
 * w and z both the depth), with LESS and writes, shows in front.
 */
static bool resolved(struct img *im, struct zbuf *b, double d, double sep)
{
	struct raster_vertex v[4];
	struct raster_mesh m = { v, 4, RASTER_VERTEX_Z | RASTER_VERTEX_W, quad_idx, 6, RASTER_TRIANGLES, NULL };

	raster_depth_clear(&b->d, NULL, FLT_MAX);
	quad(v, 8, 8, d + sep);
	for (int i = 0; i < 4; i++)
		v[i].w = d + sep;
	draw(im, &m, RASTER_AA_NONE, BLUE, b, RASTER_DEPTH_LESS, true);
	quad(v, 8, 8, d);
	for (int i = 0; i < 4; i++)
		v[i].w = d;
	draw(im, &m, RASTER_AA_NONE, RED, b, RASTER_DEPTH_LESS, true);
	return px(im, 4, 4) == RED;
}

/*
 * The smallest separation resolved at the far plane, for far / near from
 * 1e2 to 1e6 (near = 1): the buffer holds eye depth as a float, so it is
 * float's spacing there whatever the ratio. For comparison, the
 * separation a float buffer of z/w in [0, 1] (d' = (1 - n/d) f / (f - n))
 * would need there: its spacing near 1 times (f - n) d^2 / (f n).
 */
static void test_depth_precision(void)
{
	struct img im = img_new(8, 8, BLACK);
	struct zbuf b = zbuf_new(8, 8, FLT_MAX);

	for (int e = 2; e <= 6; e++) {
		double near = 1, far = pow(10, e), lo = 0, hi = far * 1e-3;
		double spacing = nextafterf((float)far, INFINITY) - (float)far;
		double zw = (double)FLT_EPSILON / 2 * (far - near) * far * far / (far * near);

		CHECK(resolved(&im, &b, far, hi), "ratio 1e%d: far %g apart unresolved", e, hi);
		CHECK(!resolved(&im, &b, far, 0), "ratio 1e%d: equal depths resolved", e);
		for (int k = 0; k < 80; k++) {
			double mid = (lo + hi) / 2;

			if (resolved(&im, &b, far, mid))
				hi = mid;
			else
				lo = mid;
		}
		printf("# depth precision ratio=1e%d far=%g min_sep=%.6g float_spacing=%.6g "
		       "(a float z/w buffer: %.6g)\n",
		       e, far, hi, spacing, zw);
		CHECK(hi <= 2 * spacing, "ratio 1e%d: %g resolved, float spacing %g", e, hi, spacing);
	}
	free(b.z);
	free(im.px);
}

int main(void)
{
	ctx = raster_ctx_create();
	RUN(test_depth_clear);
	RUN(test_depth_functions);
	RUN(test_interpenetrating);
	RUN(test_interpenetrating_perspective);
	RUN(test_order_independence);
	RUN(test_stored_z);
	RUN(test_depth_with_aa);
	RUN(test_depth_precision);
	raster_ctx_destroy(ctx);
	return check_done();
}
