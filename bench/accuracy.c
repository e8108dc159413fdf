/* SPDX-License-Identifier: MIT */
/*
 * Error against run time for every AA mode on every scene.
 *
 * ms is the median CPU time of drawing the whole scene at 1920x1080. The
 * error is measured shape by shape on the first few shapes of a scene: each
 * is drawn alone, opaque white over transparent black, into a canvas the
 * size of its bounding box (plus PAD px each side; the shape is moved by a
 * whole number of pixels, which is exact), and compared with the oracle's
 * exact area coverage of the ideal shape: the polygon, or for a line the
 * 1-px-wide rectangle from end to end. rms is over all pixels of those
 * boxes and all channels, max the largest channel error, both in 1/255.
 * The oracle needs about 0.4 s per polygon spanning the whole 1920x1080
 * canvas, so the quick run measures those polygons' error on a smaller
 * canvas, named by err_canvas and said in a comment line. The aliased modes also count mismatch:
 * pixels whose set/unset state differs from the oracle's pixel-centre test (polygons) or its exact
 * Bresenham (lines), centres within 1/256 px of an edge excluded.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "canvas.h"
#include "draw.h"
#include "scene.h"
#include "timing.h"
#include "tests/oracle/oracle.h"

#define WIDTH 1920
#define HEIGHT 1080
#define SEED 1
#define PAD 2
#define WHITE 0xffffffffu
#define MAX_REPS 64
#define MAX_SHAPE_POINTS 100 /* the most points a scene's shape has */

struct mode {
	const char *name;
	enum raster_aa aa;
	bool dda;			/* the floating-point DDA instead of raster_draw_line */
	enum raster_fill_method method; /* of the polygon scenes */
};

static const struct mode modes[] = {
	{"none", RASTER_AA_NONE, false, RASTER_METHOD_SCANLINE},
	{"exact", RASTER_AA_EXACT, false, RASTER_METHOD_SCANLINE},
	{"grid2", RASTER_AA_GRID2, false, RASTER_METHOD_SCANLINE},
	{"grid4", RASTER_AA_GRID4, false, RASTER_METHOD_SCANLINE},
	{"grid8", RASTER_AA_GRID8, false, RASTER_METHOD_SCANLINE},
	{"grid16", RASTER_AA_GRID16, false, RASTER_METHOD_SCANLINE},
	{"jitter", RASTER_AA_JITTER, false, RASTER_METHOD_SCANLINE},
	{"stochastic", RASTER_AA_STOCHASTIC, false, RASTER_METHOD_SCANLINE},
	{"adaptive", RASTER_AA_ADAPTIVE, false, RASTER_METHOD_SCANLINE},
	{"dda", RASTER_AA_NONE, true, RASTER_METHOD_SCANLINE},
	{"tess-none", RASTER_AA_NONE, false, RASTER_METHOD_TESSELLATE},
	{"tess-exact", RASTER_AA_EXACT, false, RASTER_METHOD_TESSELLATE},
};

#define NMODES (sizeof(modes) / sizeof(modes[0]))

struct workload {
	enum scene_id id;
	uint32_t count, quick_count; /* shapes per timed frame */
	uint32_t sampled;	     /* shapes whose error is measured */
	int32_t quick_shrink;	     /* the quick run's error canvas is this much smaller */
};

static const struct workload workloads[] = {
	{SCENE_TRIANGLES, 10000, 2000, 300, 1}, {SCENE_STARS, 1000, 200, 40, 1},
	{SCENE_SLIVERS, 2000, 500, 200, 1},	{SCENE_POLYGONS, 100, 10, 4, 4},
	{SCENE_LINES, 10000, 2000, 300, 1},
};

/* Error of one mode summed over the sampled shapes. */
struct errors {
	double sumsq, max;
	uint64_t pixels, mismatch;
};

/* One shape moved into its own window, with the oracle's answers for it. */
struct probe {
	struct scene one; /* a scene of just this shape */
	uint32_t first[2];
	struct raster_surface win;
	struct oracle_image *cov;
	struct oracle_mask *mask;
};

/* The DDA draws lines only, tessellation fills polygons only. */
static bool applies(const struct mode *m, const struct scene *sc)
{
	if (m->method == RASTER_METHOD_TESSELLATE)
		return sc->id != SCENE_LINES;
	return !m->dda || sc->id == SCENE_LINES;
}

static const char *mode_label(const struct mode *m, const struct scene *sc)
{
	return sc->id == SCENE_LINES && m->aa == RASTER_AA_NONE && !m->dda ? "bresenham" : m->name;
}

static struct raster_style mode_style(const struct mode *m)
{
	struct raster_style st = raster_style_default();

	st.color = WHITE;
	st.aa = m->aa;
	st.seed = SEED;
	st.method = m->method;
	return st;
}

static int draw_mode(struct raster_ctx *ctx, struct raster_surface *s, const struct scene *sc,
		     const struct mode *m)
{
	struct raster_style st = mode_style(m);

	if (!m->dda)
		return draw_scene(ctx, s, sc, &st);
	draw_scene_dda(s, sc, st.color);
	return 0;
}

/*
 * Median ms per frame of up to reps frames into *ms; after 3 frames it stops
 * once budget_ms is spent, and a mode slower than that per frame is timed once.
 */
static int time_mode(struct raster_ctx *ctx, struct raster_surface *s, const struct scene *sc,
		     const struct mode *m, unsigned reps, double budget_ms, double *ms,
		     unsigned *done)
{
	double t[MAX_REPS], spent = 0, t0;
	unsigned n = 0;
	int err = 0;

	reps = reps > MAX_REPS ? MAX_REPS : reps < 1 ? 1 : reps;
	while (!err && n < reps && (n < 3 || spent < budget_ms)) {
		canvas_zero(s);
		t0 = timing_now_ms();
		err = draw_mode(ctx, s, sc, m);
		t[n] = timing_now_ms() - t0;
		spent += t[n++];
		if (n == 1 && t[0] > budget_ms)
			break;
	}
	*done = n;
	*ms = timing_median(t, n);
	return err;
}

/* The ideal shape as an oracle polygon: a polygon, or a line's 1-px rectangle. */
static uint32_t ideal_shape(const struct scene *sc, struct oracle_pt *o)
{
	const struct raster_point *p = sc->pts;
	double dx, dy, len;

	if (sc->id != SCENE_LINES) {
		for (uint32_t j = 0; j < scene_npoints(sc, 0); j++)
			o[j] = (struct oracle_pt){p[j].x, p[j].y};
		return scene_npoints(sc, 0);
	}
	dx = p[1].x - p[0].x;
	dy = p[1].y - p[0].y;
	len = hypot(dx, dy);
	dx *= 0.5 / len;
	dy *= 0.5 / len;
	o[0] = (struct oracle_pt){p[0].x - dy, p[0].y + dx};
	o[1] = (struct oracle_pt){p[1].x - dy, p[1].y + dx};
	o[2] = (struct oracle_pt){p[1].x + dy, p[1].y - dx};
	o[3] = (struct oracle_pt){p[0].x + dy, p[0].y - dx};
	return 4;
}

/* The oracle's coverage and aliased pixel classes of the probe's shape. */
static int probe_reference(struct probe *pr)
{
	const struct scene *sc = &pr->one;
	struct oracle_pt o[MAX_SHAPE_POINTS];
	uint32_t n = ideal_shape(sc, o);
	enum oracle_rule rule = sc->rule == RASTER_FILL_EVEN_ODD ? ORACLE_EVEN_ODD : ORACLE_NONZERO;
	int err = oracle_area(pr->cov, o, &n, 1);

	if (err)
		return err;
	if (sc->id != SCENE_LINES) {
		n = scene_npoints(sc, 0);
		return oracle_centres(pr->mask, o, &n, 1, rule);
	}
	return oracle_line(pr->mask, (struct oracle_pt){sc->pts[0].x, sc->pts[0].y},
			   (struct oracle_pt){sc->pts[1].x, sc->pts[1].y});
}

static void probe_finish(struct probe *pr)
{
	free(pr->one.pts);
	canvas_finish(&pr->win);
	oracle_image_destroy(pr->cov);
	oracle_mask_destroy(pr->mask);
}

/* Move shape i of sc into a window of its own and ask the oracle about it. */
static int probe_init(struct probe *pr, const struct scene *sc, uint32_t i)
{
	struct raster_rect r = scene_bounds(sc, i, PAD);
	uint32_t n = scene_npoints(sc, i);
	int32_t w = r.x1 - r.x0, h = r.y1 - r.y0;

	memset(pr, 0, sizeof(*pr));
	if (n > MAX_SHAPE_POINTS)
		return -E2BIG;
	pr->first[1] = n;
	pr->one = (struct scene){sc->id, sc->rule, w, h, 1, pr->first, NULL};
	pr->one.pts = malloc(n * sizeof(*pr->one.pts));
	pr->cov = oracle_image_create(w, h);
	pr->mask = oracle_mask_create(w, h);
	if (!pr->one.pts || !pr->cov || !pr->mask || canvas_init(&pr->win, w, h))
		return -ENOMEM;
	for (uint32_t j = 0; j < n; j++) {
		pr->one.pts[j].x = scene_points(sc, i)[j].x - r.x0;
		pr->one.pts[j].y = scene_points(sc, i)[j].y - r.y0;
	}
	return probe_reference(pr);
}

static uint64_t count_mismatch(const struct raster_surface *s, const struct oracle_mask *m)
{
	uint64_t bad = 0;

	for (int y = 0; y < m->h; y++) {
		for (int x = 0; x < m->w; x++) {
			uint8_t want = m->v[y * m->w + x];
			bool set = s->pixels[(size_t)y * s->stride + x] >> 24;

			if (want != ORACLE_AMBIGUOUS)
				bad += set != (want == ORACLE_IN);
		}
	}
	return bad;
}

static int probe_mode(struct raster_ctx *ctx, struct probe *pr, const struct mode *m,
		      struct errors *e)
{
	struct oracle_error oe;
	int err;

	canvas_zero(&pr->win);
	err = draw_mode(ctx, &pr->win, &pr->one, m);
	if (!err)
		err = oracle_compare(pr->win.pixels, pr->win.stride, pr->cov, WHITE, 0, &oe);
	if (err)
		return err;
	e->sumsq += oe.rms * oe.rms * pr->win.width * pr->win.height;
	e->pixels += (uint64_t)pr->win.width * pr->win.height;
	e->max = fmax(e->max, oe.max);
	if (m->aa == RASTER_AA_NONE)
		e->mismatch += count_mismatch(&pr->win, pr->mask);
	return 0;
}

/* Errors of every mode on the first sampled shapes of sc. */
static int measure_errors(struct raster_ctx *ctx, const struct scene *sc, uint32_t sampled,
			  struct errors *e)
{
	struct probe pr;
	int err = 0;

	for (uint32_t i = 0; i < sampled && i < sc->nshapes && !err; i++) {
		err = probe_init(&pr, sc, i);
		for (size_t m = 0; m < NMODES && !err; m++)
			if (applies(&modes[m], sc))
				err = probe_mode(ctx, &pr, &modes[m], &e[m]);
		probe_finish(&pr);
	}
	return err;
}

static void report(FILE *csv, const struct scene *sc, const struct scene *esc, const struct mode *m,
		   double ms, unsigned reps, const struct errors *e)
{
	double rms = sqrt(e->sumsq / (double)e->pixels);
	bool target = m->aa == RASTER_AA_EXACT && sc->id != SCENE_LINES;

	printf("accuracy scene=%s mode=%s shapes=%u ms=%.3f reps=%u rms=%.4f max=%.3f "
	       "err_shapes=%u err_canvas=%dx%d",
	       scene_name(sc->id), mode_label(m, sc), sc->nshapes, ms, reps, rms, e->max,
	       esc->nshapes, esc->width, esc->height);
	if (m->aa == RASTER_AA_NONE)
		printf(" mismatch=%llu", (unsigned long long)e->mismatch);
	if (target)
		printf(" target=max<=1.5 pass=%s", e->max <= 1.5 ? "yes" : "no");
	printf("\n");
	if (csv)
		fprintf(csv, "%s,%s,%.6f,%.6f,%.6f,%llu\n", scene_name(sc->id), mode_label(m, sc),
			ms, rms, e->max, (unsigned long long)e->mismatch);
}

/* Time every mode on the full scene, then measure the errors. */
static int accuracy_scene(struct raster_ctx *ctx, struct raster_surface *s,
			  const struct workload *w, const struct bench_opts *o, FILE *csv)
{
	uint32_t count = o->quick ? w->quick_count : w->count;
	struct scene *sc = scene_create(w->id, count, WIDTH, HEIGHT, SEED);
	int32_t shrink = o->quick ? w->quick_shrink : 1;
	struct scene *esc = scene_create(w->id, w->sampled, WIDTH / shrink, HEIGHT / shrink, SEED);
	struct errors e[NMODES] = {0};
	double ms[NMODES];
	unsigned reps[NMODES];
	int err = sc && esc ? 0 : -ENOMEM;

	for (size_t m = 0; m < NMODES && !err; m++)
		if (applies(&modes[m], sc))
			err = time_mode(ctx, s, sc, &modes[m], o->reps, o->quick ? 300 : 3000,
					&ms[m], &reps[m]);
	if (!err)
		err = measure_errors(ctx, esc, w->sampled, e);
	if (!err && shrink > 1)
		printf("# accuracy: %s: error measured on %dx%d, the oracle being slow at %dx%d\n",
		       scene_name(w->id), esc->width, esc->height, WIDTH, HEIGHT);
	for (size_t m = 0; m < NMODES && !err; m++)
		if (applies(&modes[m], sc))
			report(csv, sc, esc, &modes[m], ms[m], reps[m], &e[m]);
	if (err)
		fprintf(stderr, "accuracy: scene %s: %s\n", scene_name(w->id), strerror(-err));
	scene_destroy(esc);
	scene_destroy(sc);
	return err;
}

FILE *accuracy_csv_open(const char *path, bool fresh)
{
	FILE *csv = path ? fopen(path, fresh ? "w" : "a") : NULL;

	if (csv && ftell(csv) == 0)
		fprintf(csv, "scene,mode,ms,rms,max,mismatch\n");
	return csv;
}

int bench_accuracy(const struct bench_opts *o)
{
	struct raster_ctx *ctx = raster_ctx_create();
	FILE *csv = accuracy_csv_open(o->csv, true);
	struct raster_surface s;
	int err = canvas_init(&s, WIDTH, HEIGHT);

	if (!ctx)
		err = -ENOMEM;
	if (o->csv && !csv)
		err = -errno;
	printf("# accuracy: ms = median CPU ms per %dx%d frame; rms, max in 1/255 against "
	       "the oracle's exact coverage, per shape, on err_canvas\n",
	       WIDTH, HEIGHT);
	for (size_t w = 0; w < sizeof(workloads) / sizeof(workloads[0]) && !err; w++)
		err = accuracy_scene(ctx, &s, &workloads[w], o, csv);
	if (csv)
		fclose(csv);
	canvas_finish(&s);
	raster_ctx_destroy(ctx);
	return err;
}
