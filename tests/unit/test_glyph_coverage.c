/* SPDX-License-Identifier: MIT */
/*
 * Each glyph's coverage against an exact reference of its outline: the
 * test reads the glyph from FreeType itself (FT_LOAD_NO_SCALE, its own
 * decomposition), maps it in double, and the oracle flattens its curves to
 * 1/1000 px (by halving, not the rasterizer's equal steps) and fills that
 * with its exact area (tests/oracle/). The engine's
 * path of the glyph (text_glyph_path), filled by raster_path_coverage, and
 * the pixels text_draw puts on a surface must lie within 1.5/255 of it,
 * for Latin, Arabic and Devanagari glyphs at sizes 4 to 2000 px upright,
 * rotated and sheared.
 *
 * Beside it, a report (not asserted): the difference to FreeType's own
 * smooth rasterizer on the same outline (its points in 26.6, so rounded to
 * 1/64 px, filled by FT_Outline_Get_Bitmap): its largest and mean
 * difference, and how many of the pixels differing by more than 2/255 lie
 * next to a curve rather than a straight edge.
 */
#include <ft2build.h>
#include FT_FREETYPE_H
#include FT_OUTLINE_H
#include FT_BITMAP_H
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "../oracle/oracle.h"
#include "text_fixture.h"

#define PI 3.14159265358979323846
#define MAX_ERR 1.5
#define TOL (1.0 / 1000)

static struct text_engine *engine;
static struct raster_ctx *ctx;
static FT_Library ft;

/*
 * The reference outline: the glyph's path mapped (ops and points as the
 * oracle takes them), flattened by the oracle (poly), and points along
 * each segment tagged whether a curve made them (where differences lie).
 */
struct ref {
	uint8_t *ops;
	struct oracle_pt *pts, *samples;
	uint8_t *curve;
	uint32_t nops, npts, nsamples, cap_ops, cap_pts, cap_samples, cap_curve;
	struct oracle_poly poly;
	double m[6];	/* font units to pixels: x' = m0 x + m1 y + m4, y' = m2 x + m3 y + m5 */
	struct oracle_pt last;
};

static void *grow_array(void *p, uint32_t *cap, uint32_t n, size_t size)
{
	if (n < *cap)
		return p;
	*cap = *cap ? 2 * *cap : 1024;
	return realloc(p, *cap * size);
}

static struct oracle_pt ref_map(const struct ref *r, const FT_Vector *v)
{
	return (struct oracle_pt){r->m[0] * v->x + r->m[1] * v->y + r->m[4],
				  r->m[2] * v->x + r->m[3] * v->y + r->m[5]};
}

static void ref_sample(struct ref *r, struct oracle_pt p, int curve)
{
	r->samples = grow_array(r->samples, &r->cap_samples, r->nsamples, sizeof(*r->samples));
	r->curve = grow_array(r->curve, &r->cap_curve, r->nsamples, 1);
	r->samples[r->nsamples] = p;
	r->curve[r->nsamples++] = (uint8_t)curve;
}

/* An op and its points (n of them); samples along it every half pixel or so. */
static void ref_op(struct ref *r, uint8_t op, const FT_Vector *const *v, int n)
{
	struct oracle_pt q[3], a = r->last;
	double len = 0;
	int steps;

	for (int i = 0; i < n; i++) {
		q[i] = ref_map(r, v[i]);
		len += hypot(q[i].x - (i ? q[i - 1].x : a.x), q[i].y - (i ? q[i - 1].y : a.y));
		r->pts = grow_array(r->pts, &r->cap_pts, r->npts, sizeof(*r->pts));
		r->pts[r->npts++] = q[i];
	}
	r->ops = grow_array(r->ops, &r->cap_ops, r->nops, 1);
	r->ops[r->nops++] = op;
	r->last = q[n - 1];
	if (op == ORACLE_MOVE)
		return;
	steps = (int)(2 * len) + 1;
	for (int k = 1; k <= steps; k++) {
		double t = (double)k / steps, u = 1 - t;
		struct oracle_pt p;

		if (n == 1)
			p = (struct oracle_pt){u * a.x + t * q[0].x, u * a.y + t * q[0].y};
		else if (n == 2)
			p = (struct oracle_pt){u * u * a.x + 2 * u * t * q[0].x + t * t * q[1].x,
					       u * u * a.y + 2 * u * t * q[0].y + t * t * q[1].y};
		else
			p = (struct oracle_pt){
				u * u * u * a.x + 3 * u * u * t * q[0].x + 3 * u * t * t * q[1].x + t * t * t * q[2].x,
				u * u * u * a.y + 3 * u * u * t * q[0].y + 3 * u * t * t * q[1].y + t * t * t * q[2].y};
		ref_sample(r, p, n > 1);
	}
}

static int r_move(const FT_Vector *to, void *u)
{
	ref_op(u, ORACLE_MOVE, &to, 1);
	return 0;
}

static int r_line(const FT_Vector *to, void *u)
{
	ref_op(u, ORACLE_LINE, &to, 1);
	return 0;
}

static int r_conic(const FT_Vector *c, const FT_Vector *to, void *u)
{
	const FT_Vector *v[2] = {c, to};

	ref_op(u, ORACLE_QUAD, v, 2);
	return 0;
}

static int r_cubic(const FT_Vector *c1, const FT_Vector *c2, const FT_Vector *to, void *u)
{
	const FT_Vector *v[3] = {c1, c2, to};

	ref_op(u, ORACLE_CUBIC, v, 3);
	return 0;
}

static const FT_Outline_Funcs ref_funcs = {
	.move_to = r_move, .line_to = r_line, .conic_to = r_conic, .cubic_to = r_cubic,
};

/* The glyph's reference, mapped by m (xx xy yx yy) at size with its origin at (ox, oy). */
static void ref_make(struct ref *r, FT_Face face, uint32_t id, double size, const double m[4],
		     double ox, double oy)
{
	double s = size / face->units_per_EM;

	r->nops = r->npts = r->nsamples = 0;
	oracle_poly_free(&r->poly);
	r->poly = (struct oracle_poly){0};
	r->m[0] = m[0] * s;
	r->m[1] = -m[1] * s;
	r->m[2] = m[2] * s;
	r->m[3] = -m[3] * s;
	r->m[4] = ox;
	r->m[5] = oy;
	if (FT_Load_Glyph(face, id, FT_LOAD_NO_SCALE | FT_LOAD_NO_BITMAP) == 0)
		FT_Outline_Decompose(&face->glyph->outline, &ref_funcs, r);
	if (r->nops)
		CHECK(oracle_flatten(r->ops, r->nops, r->pts, r->npts, TOL, &r->poly) == 0, "flattened");
}

static void ref_free(struct ref *r)
{
	oracle_poly_free(&r->poly);
	free(r->ops);
	free(r->pts);
	free(r->samples);
	free(r->curve);
}

static void ref_box(const struct ref *r, double b[4])
{
	b[0] = b[1] = INFINITY;
	b[2] = b[3] = -INFINITY;
	for (size_t i = 0; i < r->poly.npts; i++) {
		b[0] = fmin(b[0], r->poly.pts[i].x);
		b[1] = fmin(b[1], r->poly.pts[i].y);
		b[2] = fmax(b[2], r->poly.pts[i].x);
		b[3] = fmax(b[3], r->poly.pts[i].y);
	}
}

/* FreeType's smooth rendering of the glyph's outline mapped as r maps it, into a w x h bitmap. */
static uint8_t *ft_render(FT_Face face, uint32_t id, const struct ref *r, int w, int h)
{
	FT_Outline *o;
	FT_Bitmap bm;
	uint8_t *buf = calloc((size_t)w * h, 1);

	if (FT_Load_Glyph(face, id, FT_LOAD_NO_SCALE | FT_LOAD_NO_BITMAP))
		return buf;
	o = &face->glyph->outline;
	for (int i = 0; i < o->n_points; i++) {
		FT_Vector v = o->points[i];
		struct oracle_pt p = ref_map(r, &v);

		/* y up from the bitmap's bottom, in 26.6 */
		o->points[i].x = (FT_Pos)lround(p.x * 64);
		o->points[i].y = (FT_Pos)lround((h - p.y) * 64);
	}
	FT_Bitmap_Init(&bm);
	bm.width = (unsigned)w;
	bm.rows = (unsigned)h;
	bm.pitch = w;
	bm.pixel_mode = FT_PIXEL_MODE_GRAY;
	bm.num_grays = 256;
	bm.buffer = buf;
	FT_Outline_Get_Bitmap(ft, o, &bm);
	return buf;
}

/* Whether the glyph's contours overlap (winding past 1 somewhere): the area oracle is not exact there. */
static bool overlapping(FT_Face face, uint32_t id, struct ref *r)
{
	const double m[4] = {1, 0, 0, 1};
	struct oracle_image *a, *s;
	double b[4], worst = 0;
	int w, h;

	ref_make(r, face, id, 48, m, 0, 0);
	ref_box(r, b);
	if (!r->npts)
		return false;
	ref_make(r, face, id, 48, m, 2 - floor(b[0]), 2 - floor(b[1]));
	w = (int)(b[2] - b[0]) + 5;
	h = (int)(b[3] - b[1]) + 5;
	a = oracle_image_create(w, h);
	s = oracle_image_create(w, h);
	oracle_area(a, r->poly.pts, r->poly.counts, r->poly.ncontours);
	oracle_sample(s, r->poly.pts, r->poly.counts, r->poly.ncontours, ORACLE_NONZERO, 16);
	for (int i = 0; i < w * h; i++)
		worst = fmax(worst, fabs(a->cov[i] - s->cov[i]));
	oracle_image_destroy(a);
	oracle_image_destroy(s);
	return worst > 0.25;
}

struct stats {
	double max_ref, max_ft, sum_ft, ft_vs_ref;
	double max_ft_band[3];	/* by size: up to 64 px, up to 200, larger */
	uint64_t pixels, big, big_curve;
	int glyphs, skipped;
};

/* The nearest reference point to the centre of pixel (x, y) was made by a curve. */
static bool near_curve(const struct ref *r, int x, int y)
{
	double best = INFINITY;
	bool curve = false;

	for (uint32_t i = 0; i < r->nsamples; i++) {
		double d = hypot(r->samples[i].x - x - 0.5, r->samples[i].y - y - 0.5);

		if (d < best) {
			best = d;
			curve = r->curve[i];
		}
	}
	return curve;
}

static void one(FT_Face face, struct text_font *f, uint32_t id, double size, const double m[4],
		struct ref *r, struct stats *st, const char *name)
{
	struct raster_path path;
	struct oracle_image *img;
	struct raster_mask mask;
	double b[4], ox, oy, worst = 0;
	uint8_t *ftb;
	int w, h, wx = 0, wy = 0, err;

	ref_make(r, face, id, size, m, 0, 0);
	if (!r->npts)
		return;
	ref_box(r, b);
	ox = 1.37 - floor(b[0]);
	oy = 1.81 - floor(b[1]);
	w = (int)ceil(b[2] - b[0]) + 4;
	h = (int)ceil(b[3] - b[1]) + 4;
	ref_make(r, face, id, size, m, ox, oy);
	img = oracle_image_create(w, h);
	mask = (struct raster_mask){malloc((size_t)w * h), w, h, w};
	CHECK(img && mask.a, "memory for %d x %d", w, h);
	if (!img || !mask.a)
		goto out;
	oracle_area(img, r->poly.pts, r->poly.counts, r->poly.ncontours);
	err = text_glyph_path(engine, f, id, size, m, TEXT_HINT_NONE, ox, oy, &path);
	CHECK(err == 0, "%s glyph %u path %d", name, id, err);
	if (!err)
		err = raster_path_coverage(ctx, &mask, &path, NULL, RASTER_FILL_NONZERO);
	CHECK(err == 0, "%s glyph %u coverage %d", name, id, err);
	if (err)
		goto out;
	ftb = ft_render(face, id, r, w, h);
	for (int y = 0; y < h; y++)
		for (int x = 0; x < w; x++) {
			double ref = img->cov[y * w + x] * 255, us = mask.a[y * w + x];
			double dft = fabs(us - ftb[y * w + x]);

			if (fabs(us - ref) > worst) {
				worst = fabs(us - ref);
				wx = x;
				wy = y;
			}
			st->ft_vs_ref = fmax(st->ft_vs_ref, fabs(ftb[y * w + x] - ref));
			if (us == 0 && ftb[y * w + x] == 0)
				continue;
			st->pixels++;
			st->sum_ft += dft;
			st->max_ft = fmax(st->max_ft, dft);
			st->max_ft_band[size <= 64 ? 0 : size <= 200 ? 1 : 2] =
				fmax(st->max_ft_band[size <= 64 ? 0 : size <= 200 ? 1 : 2], dft);
			if (dft > 2) {
				st->big++;
				st->big_curve += near_curve(r, x, y);
			}
		}
	free(ftb);
	CHECK(worst <= MAX_ERR, "%s glyph %u size %g m %g %g %g %g: %.2f/255 at %d,%d", name, id,
	      size, m[0], m[1], m[2], m[3], worst, wx, wy);
	st->max_ref = fmax(st->max_ref, worst);
	st->glyphs++;
out:
	oracle_image_destroy(img);
	free(mask.a);
}

/* Code points of each font's test glyphs. */
static const uint32_t latin[] = {
	'a', 'b', 'c', 'e', 'g', 'k', 'm', 'o', 's', 'w', 'x', 'y', 'A', 'B', 'G', 'M', 'O', 'Q', 'R',
	'S', 'W', '0', '2', '3', '5', '8', '&', '@', '%', '?', 0xe9, 0xe5, 0xdf, 0x3a9, 0x436, 0x623,
	0x639, 0x643, 0x647, 0x6cc, 0x626,
};
static const uint32_t deva[] = {0x915, 0x916, 0x91c, 0x91e, 0x926, 0x937, 0x939, 0x950, 0x96f};

static void run_font(const char *pattern, const uint32_t *cps, size_t n, struct stats *st)
{
	static const double sizes[] = {4, 5.5, 7, 9.25, 12, 16, 23, 37, 64, 100, 180};
	static const double big[] = {400, 1000, 2000};
	const double c = cos(30 * PI / 180), s = sin(30 * PI / 180);
	const double ms[3][4] = {{1, 0, 0, 1}, {c, -s, s, c}, {1.25, 0.4, -0.1, 0.8}};
	struct ref r = {0};
	char *path = NULL;
	struct text_font *f = fixture_font(engine, pattern, &path);
	FT_Face face = NULL;

	CHECK(f && path && FT_New_Face(ft, path, 0, &face) == 0, "font %s", pattern);
	if (!face)
		goto out;
	for (size_t i = 0; i < n; i++) {
		uint32_t id = FT_Get_Char_Index(face, cps[i]);

		if (!id)
			continue;
		if (overlapping(face, id, &r)) {
			st->skipped++;
			continue;
		}
		for (size_t k = 0; k < sizeof(sizes) / sizeof(sizes[0]); k++)
			for (int j = 0; j < 3; j++)
				one(face, f, id, sizes[k] / (j == 2 ? 1.3 : 1), ms[j], &r, st, pattern);
		if (i % 8 == 0)
			for (size_t k = 0; k < sizeof(big) / sizeof(big[0]); k++)
				one(face, f, id, big[k], ms[k % 2], &r, st, pattern);
	}
out:
	if (face)
		FT_Done_Face(face);
	text_font_destroy(f);
	free(path);
	ref_free(&r);
}

static void test_coverage_against_exact_area(void)
{
	struct stats st = {0};

	run_font("DejaVu Sans", latin, sizeof(latin) / sizeof(latin[0]), &st);
	run_font("Lohit Devanagari", deva, sizeof(deva) / sizeof(deva[0]), &st);
	CHECK(st.glyphs > 1000, "%d glyph images compared", st.glyphs);
	printf("# %d glyph images (%d glyphs with overlapping contours left out): "
	       "max %.2f/255 from the exact area of the outline\n",
	       st.glyphs, st.skipped, st.max_ref);
	printf("# FT_Render_Glyph's smooth rasterizer on the same outline (26.6): max %.1f/255, "
	       "mean %.3f/255 over %llu inked pixels; max %.1f/255 from the exact area; of the %llu "
	       "pixels differing by more than 2/255, %.0f%% lie next to a curve\n",
	       st.max_ft, st.pixels ? st.sum_ft / (double)st.pixels : 0,
	       (unsigned long long)st.pixels, st.ft_vs_ref, (unsigned long long)st.big,
	       st.big ? 100.0 * (double)st.big_curve / (double)st.big : 0);
	printf("# FT_Render_Glyph's largest difference by size: %.0f/255 up to 64 px, %.0f/255 up to "
	       "200 px, %.0f/255 at 400 to 2000 px\n",
	       st.max_ft_band[0], st.max_ft_band[1], st.max_ft_band[2]);
}

/*
 * A glyph's mask (raster_path_coverage of text_glyph_path's moves and
 * lines) holds raster_fill_path's pixels bit for bit (opaque white onto
 * black: each colour channel the coverage), and raster_polygon_coverage
 * of the same points (a cached glyph's mask) its bytes, under both rules:
 * the glyphs above, overlapping contours included, at sizes 3 to 250 px,
 * upright, rotated and sheared, at sub-pixel origins.
 */
static void test_mask_is_fill_path(void)
{
	static const double sizes[] = {3, 7.5, 12, 17.25, 31, 64.6, 118, 200.4, 250};
	const double c = cos(23 * PI / 180), s = sin(23 * PI / 180);
	const double ms[3][4] = {{1, 0, 0, 1}, {c, -s, s, c}, {1.25, 0.4, -0.1, 0.8}};
	struct raster_style style = raster_style_default();
	char *path = NULL;
	struct text_font *f = fixture_font(engine, "DejaVu Sans", &path);
	uint8_t *a = malloc(512 * 512), *b = malloc(512 * 512);
	uint32_t *px = malloc(512 * 512 * sizeof(*px)), counts[4096];
	FT_Face face = NULL;
	int images = 0, bad = 0;

	CHECK(f && a && b && px && FT_New_Face(ft, path, 0, &face) == 0, "set up");
	for (size_t i = 0; face && i < sizeof(latin) / sizeof(latin[0]); i++) {
		uint32_t id = FT_Get_Char_Index(face, latin[i]);

		for (size_t k = 0; id && k < sizeof(sizes) / sizeof(sizes[0]); k++) {
			double x = 2 + 0.13 * (double)k, y = 0.4 * sizes[k] * 1.6 + 2.7 + 0.29 * (double)i;
			const double *m = ms[(i + k) % 3];
			struct raster_mask mask = {a, 2 * (int)sizes[k] + 6, 2 * (int)sizes[k] + 6,
						   2 * (int)sizes[k] + 6};
			struct raster_mask poly = {b, mask.width, mask.height, mask.width};
			struct raster_surface sf = {px, mask.width, mask.height, mask.width,
						    {0, 0, mask.width, mask.height}, NULL};
			struct raster_path gp;
			uint32_t nc;

			style.rule = (enum raster_fill_rule)((i + k / 2) & 1);
			for (int j = 0; j < mask.width * mask.height; j++)
				px[j] = 0xff000000u;
			CHECK(text_glyph_path(engine, f, id, sizes[k], m, TEXT_HINT_NONE, x,
					      y * 1.2, &gp) == 0 &&
				      raster_path_coverage(ctx, &mask, &gp, NULL, style.rule) == 0 &&
				      raster_fill_path(ctx, &sf, &gp, NULL, &style) == 0,
			      "glyph %u size %g", id, sizes[k]);
			for (int j = 0; j < mask.width * mask.height; j++)
				bad += a[j] != (px[j] & 0xff);
			/* the same path's points as polygons: the same bytes */
			nc = 0;
			for (uint32_t j = 0; j < gp.npts && j < 4096; j++) {
				if (gp.ops[j] == RASTER_PATH_MOVE)
					counts[nc++] = 0;
				counts[nc - 1]++;
			}
			CHECK(gp.npts < 4096 && raster_polygon_coverage(ctx, &poly, gp.pts, counts, nc,
								       style.rule) == 0,
			      "glyph %u size %g as polygons", id, sizes[k]);
			for (int j = 0; j < mask.width * mask.height; j++)
				bad += a[j] != poly.a[j];
			images++;
		}
	}
	CHECK(!bad && images > 300, "%d pixels differ in %d glyph images", bad, images);
	if (face)
		FT_Done_Face(face);
	text_font_destroy(f);
	free(path);
	free(a);
	free(b);
	free(px);
}

/* The quadratic a, c, b at t. */
static struct oracle_pt quad_at(struct oracle_pt a, struct oracle_pt c, struct oracle_pt b,
				double t)
{
	double u = 1 - t;

	return (struct oracle_pt){u * u * a.x + 2 * u * t * c.x + t * t * b.x,
				  u * u * a.y + 2 * u * t * c.y + t * t * b.y};
}

/* The distance from x to the quadratic a, c, b: the nearest of 64 steps, then Newton's. */
static double quad_distance(struct oracle_pt a, struct oracle_pt c, struct oracle_pt b,
			    struct oracle_pt x)
{
	double best = INFINITY, t = 0;

	for (int i = 0; i <= 64; i++) {
		struct oracle_pt p = quad_at(a, c, b, i / 64.0);
		double d = hypot(p.x - x.x, p.y - x.y);

		if (d < best)
			best = d, t = i / 64.0;
	}
	for (int k = 0; k < 8; k++) {
		struct oracle_pt p = quad_at(a, c, b, t);
		/* B' and B'' of the curve at t */
		double dx = 2 * ((1 - t) * (c.x - a.x) + t * (b.x - c.x));
		double dy = 2 * ((1 - t) * (c.y - a.y) + t * (b.y - c.y));
		double ex = 2 * (a.x - 2 * c.x + b.x), ey = 2 * (a.y - 2 * c.y + b.y);
		double f = (p.x - x.x) * dx + (p.y - x.y) * dy;
		double g = dx * dx + dy * dy + (p.x - x.x) * ex + (p.y - x.y) * ey;

		if (g <= 0)
			break;
		t = fmin(1, fmax(0, t - f / g));
		p = quad_at(a, c, b, t);
		best = fmin(best, hypot(p.x - x.x, p.y - x.y));
	}
	return best;
}

/* The distance from x to the segment p q. */
static double segment_distance(struct oracle_pt p, struct oracle_pt q, struct oracle_pt x)
{
	double vx = q.x - p.x, vy = q.y - p.y, l = vx * vx + vy * vy;
	double t = l > 0 ? fmin(1, fmax(0, ((x.x - p.x) * vx + (x.y - p.y) * vy) / l)) : 0;

	return hypot(p.x + t * vx - x.x, p.y + t * vy - x.y);
}

/*
 * The chords pts[0 .. n - 1] of the quadratic a, c, b (pts[0] == a, pts[n - 1]
 * on b): the most a point on them strays from the curve, or the curve from them.
 */
static double chords_stray(const struct raster_point *pts, uint32_t n, struct oracle_pt a,
			   struct oracle_pt c, struct oracle_pt b)
{
	static const double at[] = {0.25, 0.41, 0.5, 0.59, 0.75, 1};
	double worst = 0;

	for (uint32_t i = 0; i + 1 < n; i++)
		for (size_t k = 0; k < sizeof(at) / sizeof(at[0]); k++) {
			struct oracle_pt x = {pts[i].x + at[k] * (pts[i + 1].x - pts[i].x),
					      pts[i].y + at[k] * (pts[i + 1].y - pts[i].y)};

			worst = fmax(worst, quad_distance(a, c, b, x));
		}
	for (int k = 0; k <= 64; k++) {
		struct oracle_pt x = quad_at(a, c, b, k / 64.0);
		double d = INFINITY;

		for (uint32_t i = 0; i + 1 < n; i++)
			d = fmin(d, segment_distance((struct oracle_pt){pts[i].x, pts[i].y},
						     (struct oracle_pt){pts[i + 1].x, pts[i + 1].y}, x));
		worst = fmax(worst, d);
	}
	return worst;
}

/* Whether point i of p is x (within 1e-9 px). */
static bool path_at(const struct raster_path *p, uint32_t i, struct oracle_pt x)
{
	return hypot(p->pts[i].x - x.x, p->pts[i].y - x.y) <= 1e-9;
}

/*
 * Walks the reference r (the outline FreeType decomposes) along the
 * glyph's path p (moves and lines): how far p strays from r's quadratics
 * at most; -1 when p does not follow r (its moves, lines and curves' ends).
 */
static double path_stray(const struct ref *r, const struct raster_path *p)
{
	struct oracle_pt cur = {0, 0};
	double worst = 0;
	uint32_t k = 0, at = 0;

	for (uint32_t i = 0; i < r->nops; i++) {
		uint32_t n = r->ops[i] == ORACLE_QUAD ? 2 : 1, next = i ? at + 1 : 0;
		struct oracle_pt end = r->pts[k + n - 1];

		if (r->ops[i] == ORACLE_CUBIC)
			return -1;
		/* a quadratic's chords up to the first point of p on its end */
		while (r->ops[i] == ORACLE_QUAD && next < p->npts &&
		       p->ops[next] == RASTER_PATH_LINE && !path_at(p, next, end))
			next++;
		if (next >= p->npts || !path_at(p, next, end) ||
		    (p->ops[next] == RASTER_PATH_MOVE) != (r->ops[i] == ORACLE_MOVE))
			return -1;
		if (r->ops[i] == ORACLE_QUAD)
			worst = fmax(worst, chords_stray(p->pts + at, next - at + 1, cur, r->pts[k], end));
		cur = end;
		k += n;
		at = next;
	}
	return r->nops && at + 1 == p->npts ? worst : -1;
}

/*
 * The path text_draw fills (text_glyph_path) stays within
 * RASTER_PATH_TOLERANCE of the curves of the outline FreeType decomposes,
 * its chords straddling them, with fewer points than raster_path_flatten
 * keeping them on one side makes (at least a fifth fewer from 100 px up):
 * DejaVu's glyphs at sizes 4 to 2000 px, upright, rotated and sheared, at
 * sub-pixel origins.
 */
static void test_path_within_tolerance(void)
{
	static const double sizes[] = {4, 12, 37, 100, 200.4, 700, 2000};
	const double c = cos(23 * PI / 180), s = sin(23 * PI / 180);
	const double ms[3][4] = {{1, 0, 0, 1}, {c, -s, s, c}, {1.25, 0.4, -0.1, 0.8}};
	char *path = NULL;
	struct text_font *f = fixture_font(engine, "DejaVu Sans", &path);
	struct ref r = {0};
	FT_Face face = NULL;
	double worst = 0, ours = 0, uniform = 0;
	int images = 0;

	CHECK(f && FT_New_Face(ft, path, 0, &face) == 0, "set up");
	for (size_t i = 0; face && i < sizeof(latin) / sizeof(latin[0]); i += 2) {
		uint32_t id = FT_Get_Char_Index(face, latin[i]);

		for (size_t k = 0; id && k < sizeof(sizes) / sizeof(sizes[0]); k++) {
			const double *m = ms[(i / 2 + k) % 3];
			double x = 3.3 + 0.17 * (double)k, y = 5.6 + 0.31 * (double)i, stray;
			const struct raster_point *pts;
			struct raster_point *curves;
			const uint32_t *counts;
			struct raster_path gp, rp;
			uint32_t nc = 0, n = 0;

			ref_make(&r, face, id, sizes[k], m, x, y);
			CHECK(text_glyph_path(engine, f, id, sizes[k], m, TEXT_HINT_NONE, x, y, &gp) == 0,
			      "glyph %u size %g", id, sizes[k]);
			stray = path_stray(&r, &gp);
			CHECK(stray >= 0 && stray <= RASTER_PATH_TOLERANCE * (1 + 1e-6),
			      "glyph %u size %g m %g %g %g %g: %.3g px from its curves", id, sizes[k], m[0],
			      m[1], m[2], m[3], stray);
			worst = fmax(worst, stray);
			/* the outline's curves as raster_path_flatten cuts them */
			curves = malloc(r.npts * sizeof(*curves));
			for (uint32_t j = 0; curves && j < r.npts; j++)
				curves[j] = (struct raster_point){r.pts[j].x, r.pts[j].y};
			rp = (struct raster_path){r.ops, r.nops, curves, r.npts};
			CHECK(curves && raster_path_flatten(ctx, &rp, NULL, RASTER_PATH_TOLERANCE, &pts,
							    &counts, &nc) == 0, "flattened");
			free(curves);
			for (uint32_t j = 0; j < nc; j++)
				n += counts[j];
			CHECK(gp.npts <= n, "glyph %u size %g: %u points, %u on one side", id, sizes[k],
			      gp.npts, n);
			if (sizes[k] >= 100) {
				ours += gp.npts;
				uniform += n;
			}
			images++;
		}
	}
	CHECK(images > 100 && ours <= 0.8 * uniform, "%d images: %.0f points, %.0f on one side", images,
	      ours, uniform);
	printf("# %d glyph images: at most %.3g px from the curves (tolerance %.3g); from 100 px up "
	       "%.0f points where raster_path_flatten makes %.0f (%.2f)\n",
	       images, worst, RASTER_PATH_TOLERANCE, ours, uniform, ours / uniform);
	if (face)
		FT_Done_Face(face);
	text_font_destroy(f);
	free(path);
	ref_free(&r);
}

/* text_draw's pixels of a rotated word: each glyph at its quarter-rounded origin, against the oracle. */
static void test_drawn_word(void)
{
	const double c = cos(-20 * PI / 180), s = sin(-20 * PI / 180);
	struct raster_style style = raster_style_default();
	char *path = NULL;
	struct text_font *f = fixture_font(engine, "DejaVu Sans", &path);
	struct text_layout *l = NULL;
	struct text_params p;
	struct oracle_image *img = oracle_image_create(200, 120), *one_img = oracle_image_create(200, 120);
	uint32_t *pixels = calloc(200 * 120, 4);
	struct raster_surface surf = {pixels, 200, 120, 200, {0, 0, 200, 120}, NULL};
	struct ref r = {0};
	struct oracle_error e;
	FT_Face face = NULL;
	uint32_t next = 0;
	const char *why;

	CHECK(f && img && one_img && pixels && FT_New_Face(ft, path, 0, &face) == 0, "set up");
	if (!face)
		goto out;
	p = text_params_default(f);
	p.size = 31;
	p.x = 20.3;
	p.y = 90.6;
	p.m[0] = c;
	p.m[1] = -s;
	p.m[2] = s;
	p.m[3] = c;
	CHECK(text_layout_make(engine, &p, "Hello", 5, &l, &why) == 0, "layout");
	if (!l)
		goto out;
	CHECK(text_draw(engine, ctx, &surf, l, &style, &next, UINT64_MAX) == 0 && next == 5, "drawn");
	/* the glyphs do not overlap: their coverages add */
	for (uint32_t i = 0; i < text_layout_glyphs(l); i++) {
		struct text_glyph tg = text_layout_glyph(l, i);

		ref_make(&r, face, tg.id, p.size, p.m, floor(tg.x * 4 + 0.5) / 4,
			 floor(tg.y * 4 + 0.5) / 4);
		oracle_area(one_img, r.poly.pts, r.poly.counts, r.poly.ncontours);
		for (int k = 0; k < 200 * 120; k++)
			img->cov[k] += one_img->cov[k];
	}
	oracle_compare(pixels, 200, img, 0xffffffffu, 0, &e);
	CHECK(e.max <= MAX_ERR, "text_draw %.2f/255 from the exact area at %d,%d", e.max, e.max_x,
	      e.max_y);
	CHECK(oracle_image_sum(img) > 500, "ink drawn: %g px", oracle_image_sum(img));
out:
	if (face)
		FT_Done_Face(face);
	text_layout_destroy(l);
	text_font_destroy(f);
	free(path);
	free(pixels);
	oracle_image_destroy(img);
	oracle_image_destroy(one_img);
	ref_free(&r);
}

int main(void)
{
	engine = text_engine_create(TEXT_CACHE_DEFAULT);
	ctx = raster_ctx_create();
	CHECK(engine && ctx && FT_Init_FreeType(&ft) == 0, "engine");
	if (!engine || !ctx)
		return check_done();
	RUN(test_coverage_against_exact_area);
	RUN(test_path_within_tolerance);
	RUN(test_drawn_word);
	RUN(test_mask_is_fill_path);
	FT_Done_FreeType(ft);
	raster_ctx_destroy(ctx);
	text_engine_destroy(engine);
	return check_done();
}
