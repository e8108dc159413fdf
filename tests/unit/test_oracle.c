// SPDX-License-Identifier: MIT
/*
 * The oracle checked against closed-form answers: areas of rectangles,
 * triangles and regular polygons, symmetric cases, pentagram areas under
 * both fill rules, hand-derived Bresenham pixels, and the exact paths for
 * coordinates far beyond double's comfortable range.
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../oracle/bigint.h"
#include "../oracle/oracle.h"

#define PI 3.14159265358979323846

static double at(const struct oracle_image *img, int x, int y)
{
	return img->cov[(size_t)y * (size_t)img->w + (size_t)x];
}

static uint8_t cls(const struct oracle_mask *m, int x, int y)
{
	return m->v[(size_t)y * (size_t)m->w + (size_t)x];
}

/* A small deterministic generator (xorshift64*), so runs are repeatable. */
static double rnd(uint64_t *s)
{
	*s ^= *s >> 12;
	*s ^= *s << 25;
	*s ^= *s >> 27;
	return (double)((*s * 2685821657736338717ull) >> 11) / 9007199254740992.0;
}

static double overlap(double a0, double a1, double b0, double b1)
{
	return fmax(0, fmin(a1, b1) - fmax(a0, b0));
}

static void test_area_of_rectangle_is_product_of_overlaps(void)
{
	struct oracle_pt r[4] = {{0.25, 1.75}, {3.5, 1.75}, {3.5, 2.5}, {0.25, 2.5}};
	uint32_t n = 4;
	struct oracle_image *img = oracle_image_create(5, 4);
	double worst = 0;

	CHECK(oracle_area(img, r, &n, 1) == 0, "area failed");
	for (int y = 0; y < 4; y++) {
		for (int x = 0; x < 5; x++) {
			double want = overlap(x, x + 1, 0.25, 3.5) * overlap(y, y + 1, 1.75, 2.5);
			worst = fmax(worst, fabs(at(img, x, y) - want));
		}
	}
	CHECK(worst < 1e-12, "worst error %g", worst);
	oracle_image_destroy(img);
}

static void test_area_of_diagonal_triangle_halves_the_diagonal(void)
{
	struct oracle_pt t[3] = {{0, 0}, {6, 0}, {6, 6}};
	uint32_t n = 3;
	struct oracle_image *img = oracle_image_create(6, 6);
	double worst = 0;

	CHECK(oracle_area(img, t, &n, 1) == 0, "area failed");
	for (int y = 0; y < 6; y++) {
		for (int x = 0; x < 6; x++) {
			double want = x > y ? 1 : x == y ? 0.5 : 0;
			worst = fmax(worst, fabs(at(img, x, y) - want));
		}
	}
	CHECK(worst < 1e-12, "worst error %g", worst);
	oracle_image_destroy(img);
}

static void test_area_of_random_triangles_sums_to_half_cross_product(void)
{
	uint64_t seed = 0x9e3779b97f4a7c15ull;
	struct oracle_image *img = oracle_image_create(24, 24);
	double worst = 0, range = 0;

	for (int k = 0; k < 200; k++) {
		struct oracle_pt t[3];
		uint32_t n = 3;
		for (int i = 0; i < 3; i++)
			t[i] = (struct oracle_pt){rnd(&seed) * 24, rnd(&seed) * 24};
		double want = fabs((t[1].x - t[0].x) * (t[2].y - t[0].y) -
				   (t[2].x - t[0].x) * (t[1].y - t[0].y)) /
			      2;
		CHECK(oracle_area(img, t, &n, 1) == 0, "area failed");
		worst = fmax(worst, fabs(oracle_image_sum(img) - want));
		for (int i = 0; i < 24 * 24; i++)
			range = fmax(range, fmax(-img->cov[i], img->cov[i] - 1));
	}
	CHECK(worst < 1e-9, "sum of coverage off by %g", worst);
	CHECK(range <= 0, "coverage outside [0, 1] by %g", range);
	oracle_image_destroy(img);
}

/* Regular n-gon of radius r around (c, c), counter-clockwise on screen when ccw. */
static struct oracle_pt *ngon(int n, double c, double r, bool ccw)
{
	struct oracle_pt *p = malloc(sizeof(*p) * (size_t)n);

	for (int i = 0; i < n; i++) {
		double a = 2 * PI * i / n * (ccw ? -1 : 1);
		p[i] = (struct oracle_pt){c + r * cos(a), c + r * sin(a)};
	}
	return p;
}

static void test_area_of_regular_polygon_is_closed_form_and_symmetric(void)
{
	const int n = 1024;
	struct oracle_pt *p = ngon(n, 16, 10, false);
	uint32_t count = n;
	struct oracle_image *img = oracle_image_create(32, 32);
	double asym = 0;

	CHECK(oracle_area(img, p, &count, 1) == 0, "area failed");
	double want = n / 2.0 * 100 * sin(2 * PI / n);
	CHECK(fabs(oracle_image_sum(img) - want) < 1e-9, "sum %.12f, want %.12f",
	      oracle_image_sum(img), want);
	for (int y = 0; y < 32; y++) {
		for (int x = 0; x < 32; x++) {
			asym = fmax(asym, fabs(at(img, x, y) - at(img, y, x)));
			asym = fmax(asym, fabs(at(img, x, y) - at(img, x, 31 - y)));
		}
	}
	CHECK(asym < 1e-9, "asymmetry %g", asym);
	CHECK(fabs(at(img, 16, 16) - 1) < 1e-12 && at(img, 0, 0) == 0, "centre or corner wrong");
	oracle_image_destroy(img);
	free(p);
}

static void test_area_ignores_orientation_and_subtracts_holes(void)
{
	struct oracle_pt *outer = ngon(64, 8, 7, false), *inner = ngon(64, 8, 3, true);
	struct oracle_pt both[128];
	uint32_t counts[2] = {64, 64};
	struct oracle_image *a = oracle_image_create(16, 16), *b = oracle_image_create(16, 16);

	memcpy(both, outer, sizeof(*outer) * 64);
	memcpy(both + 64, inner, sizeof(*inner) * 64);
	CHECK(oracle_area(a, both, counts, 2) == 0, "area failed");
	double want = 32 * (49 - 9) * sin(2 * PI / 64);
	CHECK(fabs(oracle_image_sum(a) - want) < 1e-9, "ring area %g, want %g", oracle_image_sum(a),
	      want);
	CHECK(at(a, 8, 8) < 1e-12, "hole is covered: %g", at(a, 8, 8));
	CHECK(oracle_area(b, inner, counts, 1) == 0, "area failed");
	CHECK(fabs(oracle_image_sum(b) - 32 * 9 * sin(2 * PI / 64)) < 1e-9,
	      "clockwise contour area %g", oracle_image_sum(b));
	oracle_image_destroy(a);
	oracle_image_destroy(b);
	free(outer);
	free(inner);
}

/* The half plane below y = x, given by a triangle whose vertices are at +-far. */
static void test_area_with_far_vertices_is_exact(void)
{
	const double fars[] = {1e9, 1e18, FLT_MAX, 1e300, DBL_MAX};
	struct oracle_image *img = oracle_image_create(8, 8);

	for (size_t k = 0; k < sizeof(fars) / sizeof(fars[0]); k++) {
		double L = fars[k], worst = 0;
		struct oracle_pt t[3] = {{-L, -L}, {L, -L}, {L, L}};
		uint32_t n = 3;
		CHECK(oracle_area(img, t, &n, 1) == 0, "area failed");
		for (int y = 0; y < 8; y++) {
			for (int x = 0; x < 8; x++) {
				double want = x > y ? 1 : x == y ? 0.5 : 0;
				worst = fmax(worst, fabs(at(img, x, y) - want));
			}
		}
		CHECK(worst < 1e-9, "far %g: worst error %g", L, worst);
	}
	oracle_image_destroy(img);
}

static void test_sample_agrees_with_area_on_convex_polygons(void)
{
	uint64_t seed = 12345;
	struct oracle_image *a = oracle_image_create(16, 16), *s = oracle_image_create(16, 16);
	double worst = 0;

	for (int k = 0; k < 10; k++) {
		struct oracle_pt *p = ngon(7, 8, 3 + 4 * rnd(&seed), rnd(&seed) < 0.5);
		uint32_t n = 7;
		for (int i = 0; i < 7; i++)
			p[i].x += rnd(&seed) - 0.5;
		CHECK(oracle_area(a, p, &n, 1) == 0, "area failed");
		CHECK(oracle_sample(s, p, &n, 1, ORACLE_NONZERO, ORACLE_SAMPLES) == 0,
		      "sample failed");
		for (int i = 0; i < 256; i++)
			worst = fmax(worst, fabs(a->cov[i] - s->cov[i]));
		free(p);
	}
	CHECK(worst <= 2.0 / ORACLE_SAMPLES, "worst sample error %g", worst);
	oracle_image_destroy(a);
	oracle_image_destroy(s);
}

/*
 * Pentagram of circumradius R: star area 5 R r sin 36, inner pentagon
 * 5/2 r^2 sin 72. Sample rows put its two horizontal edges (17 px in all)
 * up to 1/512 px off, hence the tolerance.
 */
static void test_sample_pentagram_areas_under_both_rules(void)
{
	const double R = 12, c = 16, deg = PI / 180;
	const double r = R * cos(72 * deg) / cos(36 * deg), TOL = 18.0 / 512;
	struct oracle_pt star[5];
	uint32_t n = 5;
	struct oracle_image *img = oracle_image_create(32, 32);

	for (int i = 0; i < 5; i++) {
		double a = (-90 + 144 * i) * deg;
		star[i] = (struct oracle_pt){c + R * cos(a), c + R * sin(a)};
	}
	double whole = 5 * R * r * sin(36 * deg), inner = 2.5 * r * r * sin(72 * deg);
	CHECK(oracle_sample(img, star, &n, 1, ORACLE_NONZERO, ORACLE_SAMPLES) == 0, "failed");
	CHECK(fabs(oracle_image_sum(img) - whole) < TOL, "nonzero area %g, want %g",
	      oracle_image_sum(img), whole);
	CHECK(at(img, 16, 16) == 1, "nonzero centre %g", at(img, 16, 16));
	CHECK(oracle_sample(img, star, &n, 1, ORACLE_EVEN_ODD, ORACLE_SAMPLES) == 0, "failed");
	CHECK(fabs(oracle_image_sum(img) - (whole - inner)) < TOL, "even-odd area %g, want %g",
	      oracle_image_sum(img), whole - inner);
	CHECK(at(img, 16, 16) == 0, "even-odd centre %g", at(img, 16, 16));
	oracle_image_destroy(img);
}

static void test_sample_winding_numbers_of_stacked_squares(void)
{
	struct oracle_pt cw[4] = {{1, 1}, {5, 1}, {5, 5}, {1, 5}};
	struct oracle_pt ccw[4] = {{1, 1}, {1, 5}, {5, 5}, {5, 1}};
	struct oracle_pt p[12];
	uint32_t counts[3] = {4, 4, 4};
	struct oracle_image *img = oracle_image_create(6, 6);
	/* {contours, second and third orientation, nonzero, even-odd} */
	const struct {
		uint32_t n;
		bool flip;
		double nonzero, evenodd;
	} cases[] = {{3, false, 16, 16}, {2, false, 16, 0}, {2, true, 0, 0}, {3, true, 16, 16}};

	for (size_t k = 0; k < sizeof(cases) / sizeof(cases[0]); k++) {
		memcpy(p, cw, sizeof(cw));
		memcpy(p + 4, cases[k].flip ? ccw : cw, sizeof(cw));
		memcpy(p + 8, cw, sizeof(cw));
		CHECK(oracle_sample(img, p, counts, cases[k].n, ORACLE_NONZERO, 16) == 0, "failed");
		CHECK(oracle_image_sum(img) == cases[k].nonzero, "case %zu nonzero %g", k,
		      oracle_image_sum(img));
		CHECK(oracle_sample(img, p, counts, cases[k].n, ORACLE_EVEN_ODD, 16) == 0,
		      "failed");
		CHECK(oracle_image_sum(img) == cases[k].evenodd, "case %zu even-odd %g", k,
		      oracle_image_sum(img));
	}
	oracle_image_destroy(img);
}

/* A bow tie's two lobes wind +1 and -1: both rules cover them, area W H / 2. */
static void test_sample_bow_tie_lobes_count_under_both_rules(void)
{
	struct oracle_pt tie[4] = {{0, 0}, {16, 16}, {16, 0}, {0, 16}};
	uint32_t n = 4;
	struct oracle_image *img = oracle_image_create(16, 16);

	for (int rule = 0; rule < 2; rule++) {
		CHECK(oracle_sample(img, tie, &n, 1, rule, 64) == 0, "failed");
		CHECK(fabs(oracle_image_sum(img) - 128) < 1e-9, "rule %d: area %g, want 128", rule,
		      oracle_image_sum(img));
		CHECK(at(img, 2, 7) == 1 && at(img, 13, 8) == 1 && at(img, 7, 1) == 0,
		      "rule %d: lobes or gaps wrong", rule);
	}
	oracle_image_destroy(img);
}

/* The far half plane of test_area_with_far_vertices_is_exact, sampled and at centres. */
static void test_sample_and_centres_with_far_vertices_are_exact(void)
{
	const double L = FLT_MAX;
	struct oracle_pt t[3] = {{-L, -L}, {L, -L}, {L, L}};
	uint32_t n = 3;
	struct oracle_image *img = oracle_image_create(8, 8);
	struct oracle_mask *m = oracle_mask_create(8, 8);
	double worst = 0;
	int bad = 0;

	CHECK(oracle_sample(img, t, &n, 1, ORACLE_EVEN_ODD, ORACLE_SAMPLES) == 0, "failed");
	CHECK(oracle_centres(m, t, &n, 1, ORACLE_NONZERO) == 0, "failed");
	for (int y = 0; y < 8; y++) {
		for (int x = 0; x < 8; x++) {
			double want = x > y ? 1 : x == y ? 0.5 : 0;
			worst = fmax(worst, fabs(at(img, x, y) - want));
			bad += cls(m, x, y) != (x > y	 ? ORACLE_IN
						: x == y ? ORACLE_AMBIGUOUS
							 : ORACLE_OUT);
		}
	}
	CHECK(worst <= 1.0 / ORACLE_SAMPLES, "sampled: worst error %g", worst);
	CHECK(bad == 0, "centres: %d pixels misclassified", bad);
	oracle_image_destroy(img);
	oracle_mask_destroy(m);
}

static void test_compare_reports_channel_errors(void)
{
	struct oracle_image *img = oracle_image_create(4, 2);
	uint32_t px[2 * 6] = {0};
	const uint32_t fg = 0xff4080c0u, bg = 0xff000000u;
	struct oracle_error e;

	for (int i = 0; i < 8; i++) {
		double c = i / 7.0;
		img->cov[i] = c;
		uint32_t p = 0xffu << 24;
		for (int sh = 0; sh < 24; sh += 8)
			p |= (uint32_t)lrint(c * ((fg >> sh) & 0xff)) << sh;
		px[(i / 4) * 6 + i % 4] = p;
	}
	CHECK(oracle_compare(px, 6, img, fg, bg, &e) == 0, "failed");
	CHECK(e.max <= 0.5 && e.rms <= 0.5, "exact rendering: max %g rms %g", e.max, e.rms);
	px[6 + 2] += 3 << 8; /* green of pixel (2, 1) three units too bright */
	CHECK(oracle_compare(px, 6, img, fg, bg, &e) == 0, "failed");
	CHECK(e.max >= 2.5 && e.max <= 3.5 && e.max_x == 2 && e.max_y == 1, "max %g at (%d, %d)",
	      e.max, e.max_x, e.max_y);
	CHECK(oracle_compare(px, 3, img, fg, bg, &e) == -EINVAL, "a short stride was accepted");
	oracle_image_destroy(img);
}

static void test_centres_classify_and_flag_edges_through_centres(void)
{
	struct oracle_pt sq[4] = {{1, 1}, {3, 1}, {3, 3}, {1, 3}};
	struct oracle_pt half[4] = {{1.5, 1}, {3.5, 1}, {3.5, 3}, {1.5, 3}};
	uint32_t n = 4;
	struct oracle_mask *m = oracle_mask_create(5, 5);
	int bad = 0;

	CHECK(oracle_centres(m, sq, &n, 1, ORACLE_NONZERO) == 0, "failed");
	for (int y = 0; y < 5; y++) {
		for (int x = 0; x < 5; x++)
			bad += cls(m, x, y) !=
			       ((x == 1 || x == 2) && (y == 1 || y == 2) ? ORACLE_IN : ORACLE_OUT);
	}
	CHECK(bad == 0, "%d pixels misclassified", bad);
	CHECK(oracle_centres(m, half, &n, 1, ORACLE_EVEN_ODD) == 0, "failed");
	CHECK(cls(m, 1, 1) == ORACLE_AMBIGUOUS && cls(m, 3, 2) == ORACLE_AMBIGUOUS,
	      "centres on edges not ambiguous");
	CHECK(cls(m, 2, 1) == ORACLE_IN && cls(m, 0, 1) == ORACLE_OUT && cls(m, 2, 3) == ORACLE_OUT,
	      "centres off edges misclassified");
	oracle_mask_destroy(m);
}

/* Count pixels of the mask that differ from "set exactly when want(x, y)". */
static int line_mismatches(const struct oracle_mask *m, int (*row_of)(int x))
{
	int bad = 0;

	for (int y = 0; y < m->h; y++) {
		for (int x = 0; x < m->w; x++)
			bad += (cls(m, x, y) == ORACLE_IN) != (row_of(x) == y);
	}
	return bad;
}

static int row_diagonal(int x)
{
	return x;
}

static int row_half_slope(int x)
{
	return x <= 8 ? (x + 1) / 2 : -1;
}

static int row_three(int x)
{
	return x < 10 ? 3 : -1;
}

static void test_line_pixels_of_hand_derived_lines(void)
{
	struct oracle_mask *m = oracle_mask_create(12, 12);

	/* y = 0.5 + (x - 0.5) / 2 at centres: row floor((i + 1) / 2) */
	CHECK(oracle_line(m, (struct oracle_pt){0.5, 0.5}, (struct oracle_pt){8.5, 4.5}) == 0,
	      "failed");
	CHECK(line_mismatches(m, row_half_slope) == 0, "slope 1/2 wrong");
	memset(m->v, 0, 144);
	CHECK(oracle_line(m, (struct oracle_pt){9.7, 3.25}, (struct oracle_pt){0.3, 3.25}) == 0,
	      "failed");
	CHECK(line_mismatches(m, row_three) == 0, "horizontal wrong");
	memset(m->v, 0, 144);
	CHECK(oracle_line(m, (struct oracle_pt){0.5, 0.5}, (struct oracle_pt){0.5, 0.5}) == 0,
	      "failed");
	CHECK(memchr(m->v, ORACLE_IN, 144) == NULL, "a zero-length line set pixels");
	oracle_mask_destroy(m);
}

static void test_line_with_far_endpoints_is_exact(void)
{
	const double fars[] = {1e9, 1e18, FLT_MAX, 1e300, DBL_MAX};
	struct oracle_mask *m = oracle_mask_create(12, 12);

	for (size_t k = 0; k < sizeof(fars) / sizeof(fars[0]); k++) {
		double L = fars[k];
		memset(m->v, 0, 144);
		CHECK(oracle_line(m, (struct oracle_pt){-L, -L}, (struct oracle_pt){L, L}) == 0,
		      "failed");
		CHECK(line_mismatches(m, row_diagonal) == 0, "far %g: diagonal wrong", L);
		memset(m->v, 0, 144);
		CHECK(oracle_line(m, (struct oracle_pt){L, 3.25}, (struct oracle_pt){-L, 3.25}) ==
			      0,
		      "failed");
		for (int x = 0; x < 12; x++)
			CHECK(cls(m, x, 3) == ORACLE_IN, "far %g: column %d of row 3 unset", L, x);
	}
	oracle_mask_destroy(m);
}

/*
 * floor(256 x + 1/2) decides whether an endpoint reaches the first centre:
 * x = 0.5 + 1/512 snaps to 129/256, past the centre 128/256; one ulp less
 * snaps to 128/256, onto it.
 */
static void test_line_snapping_is_exact_at_the_half(void)
{
	struct oracle_mask *m = oracle_mask_create(6, 2);
	double x = 0.5 + 1.0 / 512;

	CHECK(oracle_line(m, (struct oracle_pt){nextafter(x, 0), 0.5},
			  (struct oracle_pt){4.5, 0.5}) == 0,
	      "failed");
	CHECK(cls(m, 0, 0) == ORACLE_IN, "endpoint snapped onto the centre is excluded");
	memset(m->v, 0, 12);
	CHECK(oracle_line(m, (struct oracle_pt){x, 0.5}, (struct oracle_pt){4.5, 0.5}) == 0,
	      "failed");
	CHECK(cls(m, 0, 0) == ORACLE_OUT && cls(m, 1, 0) == ORACLE_IN,
	      "endpoint snapped past the centre reaches it");
	oracle_mask_destroy(m);
}

static void test_line_is_the_same_in_both_directions(void)
{
	uint64_t seed = 777;
	struct oracle_mask *ab = oracle_mask_create(32, 32), *ba = oracle_mask_create(32, 32);
	int bad = 0;

	for (int k = 0; k < 500; k++) {
		struct oracle_pt a = {rnd(&seed) * 48 - 8, rnd(&seed) * 48 - 8};
		struct oracle_pt b = {rnd(&seed) * 48 - 8, rnd(&seed) * 48 - 8};
		memset(ab->v, 0, 1024);
		memset(ba->v, 0, 1024);
		oracle_line(ab, a, b);
		oracle_line(ba, b, a);
		bad += memcmp(ab->v, ba->v, 1024) != 0;
	}
	CHECK(bad == 0, "%d of 500 lines differ by direction", bad);
	oracle_mask_destroy(ab);
	oracle_mask_destroy(ba);
}

static void test_bigint_floor_division_and_products(void)
{
	struct big a, b, q, r, p, one;
	int64_t v;

	big_from_i64(&one, 1);
	big_pow2(&a, 200);
	big_sub(&a, &a, &one); /* 2^200 - 1 = (2^100 - 1)(2^100 + 1) */
	big_pow2(&b, 100);
	big_add(&p, &b, &one);
	big_sub(&b, &b, &one);
	big_mul(&p, &p, &b);
	CHECK(big_cmp(&p, &a) == 0, "(2^100-1)(2^100+1) != 2^200-1");
	const int64_t cases[][2] = {{7, 2}, {-7, 2}, {7, -2}, {-7, -2}, {-8, 2}, {0, -3}};
	for (size_t k = 0; k < sizeof(cases) / sizeof(cases[0]); k++) {
		big_from_i64(&a, cases[k][0]);
		big_from_i64(&b, cases[k][1]);
		big_divmod(&q, &r, &a, &b);
		int64_t want = (int64_t)floor((double)cases[k][0] / (double)cases[k][1]);
		CHECK(big_to_i64(&q, &v) && v == want, "%lld / %lld", (long long)cases[k][0],
		      (long long)cases[k][1]);
		CHECK(big_to_i64(&r, &v) && v == cases[k][0] - want * cases[k][1], "remainder");
	}
}

int main(void)
{
	RUN(test_area_of_rectangle_is_product_of_overlaps);
	RUN(test_area_of_diagonal_triangle_halves_the_diagonal);
	RUN(test_area_of_random_triangles_sums_to_half_cross_product);
	RUN(test_area_of_regular_polygon_is_closed_form_and_symmetric);
	RUN(test_area_ignores_orientation_and_subtracts_holes);
	RUN(test_area_with_far_vertices_is_exact);
	RUN(test_sample_agrees_with_area_on_convex_polygons);
	RUN(test_sample_pentagram_areas_under_both_rules);
	RUN(test_sample_winding_numbers_of_stacked_squares);
	RUN(test_sample_bow_tie_lobes_count_under_both_rules);
	RUN(test_sample_and_centres_with_far_vertices_are_exact);
	RUN(test_compare_reports_channel_errors);
	RUN(test_centres_classify_and_flag_edges_through_centres);
	RUN(test_line_pixels_of_hand_derived_lines);
	RUN(test_line_with_far_endpoints_is_exact);
	RUN(test_line_snapping_is_exact_at_the_half);
	RUN(test_line_is_the_same_in_both_directions);
	RUN(test_bigint_floor_division_and_products);
	return check_done();
}
