/* SPDX-License-Identifier: MIT */
/*
 * The detail pattern (pattern.h; 4096 x 4096, 2048 quick) drawn
 * axis-aligned and scaled, by each of our filters and by cairo's, every
 * picture's error measured against the exact area-filtered reference
 * (boxfilter.h). Each repetition draws every way once, ours and cairo's
 * in turn, so all see the same load; errors are over the colour channels
 * of every pixel, in 1/255 (the 8-bit result's rounding alone is up to
 * 0.5, 0.25 on average).
 *
 *  - minify: the whole texture to 1/8 of its side from the origin (4096
 *    -> 512): trilinear, its mip levels built first (mip_build_ms, timed
 *    apart), bilinear and nearest, against cairo's GOOD filter (a box
 *    filter of the footprint when minifying) and its BILINEAR, each
 *    pattern with CAIRO_EXTEND_PAD. ratio = cairo_good_ms / ms.
 *  - scales: nearest, bilinear, trilinear and cairo's GOOD at 1/16, 1/8,
 *    ... 8 px a texel on a canvas of 240 x 240 (120 quick) that the texture
 *    covers with a margin, its origin at a fractional position (0.3, 0.7
 *    px past whole pixels) so that footprints split texels, the window
 *    placed where the zone plate's frequency is high when magnified. Time
 *    per draw, ns per output pixel and frame_ms, the time of a 1920x1080
 *    frame's worth of pixels, which is the accuracy CSV's ms column, so
 *    that these rows share the AA modes' axis in the plot.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "boxfilter.h"
#include "canvas.h"
#include "pattern.h"
#include "peer.h"
#include "texture.h"
#include "timing.h"

#define MINIFY 8
#define FRAME_PIXELS (1920.0 * 1080.0)

struct way {
	const char *name;
	bool peer;
	enum raster_filter filter; /* ours */
	cairo_filter_t cairo;	   /* the peer's */
	bool scales;		   /* measured at every scale too */
};

#define CAIRO_GOOD 3 /* cairo_good's index in ways[] */

static const struct way ways[] = {
	{.name = "trilinear", .filter = RASTER_FILTER_TRILINEAR, .scales = true},
	{.name = "bilinear", .filter = RASTER_FILTER_BILINEAR, .scales = true},
	{.name = "nearest", .filter = RASTER_FILTER_NEAREST, .scales = true},
	[CAIRO_GOOD] = {.name = "cairo_good", .peer = true, .cairo = CAIRO_FILTER_GOOD, .scales = true},
	{.name = "cairo_bilinear", .peer = true, .cairo = CAIRO_FILTER_BILINEAR},
};

#define NWAYS (sizeof(ways) / sizeof(ways[0]))

/* The texture drawn with texel (0, 0) at (x0, y0), s px a texel, onto a w x h canvas. */
struct place {
	double x0, y0, s;
	int32_t w, h;
};

struct job {
	const struct raster_texture *tex;
	cairo_pattern_t *pat;
	struct place at;
	struct texture_pair pair;
	struct boxfilter ref;
};

struct result {
	double ms;
	struct boxfilter_error e;
};

static void place_quad(const struct job *j, struct raster_point q[4])
{
	double x1 = j->at.x0 + j->tex->width * j->at.s, y1 = j->at.y0 + j->tex->height * j->at.s;

	q[0] = (struct raster_point){j->at.x0, j->at.y0};
	q[1] = (struct raster_point){x1, j->at.y0};
	q[2] = (struct raster_point){x1, y1};
	q[3] = (struct raster_point){j->at.x0, y1};
}

/* One picture drawn one way onto its cleared canvas: its ms, *err set on failure. */
static double frame(struct texture_rig *r, struct job *j, const struct way *w, int *err)
{
	struct raster_sampler sm = {j->tex, w->filter, RASTER_WRAP_CLAMP, RASTER_WRAP_CLAMP};
	struct raster_style st = raster_style_default();
	struct raster_point q[4];
	cairo_matrix_t m;
	double t0;

	if (w->peer) {
		texture_pair_zero_theirs(&j->pair);
		cairo_matrix_init_scale(&m, 1 / j->at.s, 1 / j->at.s);
		cairo_matrix_translate(&m, -j->at.x0, -j->at.y0);
		t0 = timing_now_ms();
		cairo_pattern_set_matrix(j->pat, &m);
		cairo_pattern_set_filter(j->pat, w->cairo);
		cairo_set_source(j->pair.cr, j->pat);
		cairo_paint(j->pair.cr);
		cairo_surface_flush(cairo_get_target(j->pair.cr));
		return timing_now_ms() - t0;
	}
	place_quad(j, q);
	canvas_zero(&j->pair.ours);
	t0 = timing_now_ms();
	*err = raster_draw_image(r->ctx, &j->pair.ours, &sm, q, &st);
	return timing_now_ms() - t0;
}

static bool wanted(const struct way *w, bool scales)
{
	return !scales || w->scales;
}

/*
 * Every wanted way in turn, repeated (the first round untimed), then each
 * drawn once more for its error against the reference.
 */
static int measure(struct texture_rig *r, struct job *j, bool scales, struct result *res)
{
	double t[NWAYS][TEXTURE_MAX_REPS];
	int err = texture_pair_init(&j->pair, j->at.w, j->at.h);

	if (!err)
		err = boxfilter_render(&j->ref, j->tex, j->at.x0, j->at.y0, j->at.s, j->at.s,
				       j->at.w, j->at.h);
	for (unsigned i = 0; !err && i <= r->reps; i++)
		for (size_t w = 0; !err && w < NWAYS; w++)
			if (wanted(&ways[w], scales))
				t[w][i ? i - 1 : 0] = frame(r, j, &ways[w], &err);
	for (size_t w = 0; !err && w < NWAYS; w++) {
		if (!wanted(&ways[w], scales))
			continue;
		res[w].ms = timing_median(t[w], r->reps);
		frame(r, j, &ways[w], &err);
		boxfilter_error(&j->ref, ways[w].peer ? &j->pair.theirs : &j->pair.ours, &res[w].e);
	}
	boxfilter_finish(&j->ref);
	texture_pair_finish(&j->pair);
	return err;
}

static double median_build_ms(struct texture_rig *r, const struct raster_texture *t, uint32_t *mips,
			      int *err)
{
	double ms[TEXTURE_MAX_REPS], t0;

	for (unsigned i = 0; !*err && i < r->reps; i++) {
		t0 = timing_now_ms();
		*err = raster_mipmap_build(t, mips, NULL);
		ms[i] = timing_now_ms() - t0;
	}
	return *err ? 0 : timing_median(ms, r->reps);
}

static int minify(struct texture_rig *r, struct job *j, double build_ms)
{
	int32_t n = j->tex->width, out = n / MINIFY;
	struct result res[NWAYS];
	int err;

	j->at = (struct place){0, 0, 1.0 / MINIFY, out, out};
	err = measure(r, j, false, res);
	for (size_t w = 0; !err && w < NWAYS; w++) {
		printf("texture scene=minify filter=%s size=%d->%d ms=%.3f", ways[w].name, n, out,
		       res[w].ms);
		if (!ways[w].peer)
			printf(" cairo_good_ms=%.3f ratio=%.2f", res[CAIRO_GOOD].ms,
			       res[CAIRO_GOOD].ms / res[w].ms);
		if (ways[w].filter == RASTER_FILTER_TRILINEAR && !ways[w].peer)
			printf(" mip_build_ms=%.3f", build_ms);
		printf(" mean=%.3f rms=%.3f max=%.2f reference=area\n", res[w].e.mean, res[w].e.rms,
		       res[w].e.max);
	}
	return err;
}

/*
 * Scale s on a c x c canvas: the texture's window of c / s texels centred
 * half-way from the texture's centre towards its right edge and 0.3 of the
 * way down, the origin whole pixels plus (0.3, 0.7), kept at least 1 px
 * past the canvas on every side.
 */
static struct place scale_place(int32_t n, int32_t c, double s)
{
	double win = c / s, d = (n - win) / 2;
	double u0 = n / 2.0 + 0.5 * d - win / 2, v0 = n / 2.0 + 0.3 * d - win / 2;
	double lo = ceil(c + 1 - n * s), hi = -1;

	return (struct place){fmax(lo, fmin(hi, floor(-u0 * s))) + 0.3,
			      fmax(lo, fmin(hi, floor(-v0 * s))) + 0.7, s, c, c};
}

static void report_scale(FILE *csv, const struct place *at, const char *label,
			 const struct result *res)
{
	for (size_t w = 0; w < NWAYS; w++) {
		double px = (double)at->w * at->h, frame_ms = res[w].ms * FRAME_PIXELS / px;
		char scene[32];

		if (!ways[w].scales)
			continue;
		snprintf(scene, sizeof(scene), "%s%s", ways[w].peer ? "" : "tex_", ways[w].name);
		printf("accuracy scene=%s mode=%s scale=%g canvas=%dx%d ms=%.4f ns_per_px=%.2f "
		       "frame_ms=%.3f mean=%.4f rms=%.4f max=%.3f reference=area\n",
		       scene, label, at->s, at->w, at->h, res[w].ms, res[w].ms * 1e6 / px, frame_ms,
		       res[w].e.mean, res[w].e.rms, res[w].e.max);
		if (csv)
			fprintf(csv, "%s,%s,%.6f,%.6f,%.6f,0\n", scene, label, frame_ms,
				res[w].e.rms, res[w].e.max);
	}
}

static int scales(struct texture_rig *r, struct job *j, FILE *csv)
{
	static const char *const labels[] = {"x1/16", "x1/8", "x1/4", "x1/2",
					     "x1",    "x2",   "x4",   "x8"};
	int32_t n = j->tex->width, c = n / 16 * 15 / 16;
	struct result res[NWAYS];
	int err = 0;

	printf("# texture filters: error in 1/255 against the exact area-filtered texture, "
	       "frame_ms = ms per 1920x1080 pixels\n");
	for (int k = 0; !err && k < 8; k++) {
		j->at = scale_place(n, c, ldexp(1, k - 4));
		err = measure(r, j, true, res);
		if (!err)
			report_scale(csv, &j->at, labels[k], res);
	}
	return err;
}

int texture_filters(struct texture_rig *r, FILE *csv)
{
	int32_t n = r->quick ? 2048 : 4096;
	struct pattern detail;
	struct job j = {.tex = &detail.tex};
	cairo_surface_t *cs = NULL;
	uint32_t *mips = NULL;
	double build_ms = 0;
	int err = pattern_init(&detail, n, n);

	if (!err) {
		pattern_detail(&detail);
		mips = malloc(raster_mipmap_bytes(n, n));
		cs = peer_texture(&detail.tex);
		j.pat = cs ? cairo_pattern_create_for_surface(cs) : NULL;
	}
	if (!err && (!mips || !j.pat))
		err = -ENOMEM;
	if (!err) {
		cairo_pattern_set_extend(j.pat, CAIRO_EXTEND_PAD);
		build_ms = median_build_ms(r, &detail.tex, mips, &err);
		detail.tex.mipmaps = mips;
	}
	if (!err)
		err = minify(r, &j, build_ms);
	if (!err)
		err = scales(r, &j, csv);
	if (j.pat)
		cairo_pattern_destroy(j.pat);
	if (cs)
		cairo_surface_destroy(cs);
	free(mips);
	pattern_finish(&detail);
	return err;
}
