/* SPDX-License-Identifier: MIT */
/*
 * Triangle meshes: Gouraud shading against cairo's mesh pattern, the cost
 * of the depth test, and the shading error of every AA mode against the
 * exact colour at pixel centres ("mesh" lines; "accuracy" CSV rows).
 *
 *  - gouraud: a connected mesh of 10,000 triangles with sides of 16-23 px
 *    (a grid whose inner vertices are moved at random), each vertex its own
 *    random opaque colour, one raster_draw_mesh call against one cairo
 *    mesh pattern of one patch per triangle painted once. Target: ratio
 *    >= 5. gouraud_scattered: the same for the compare part's 10,000
 *    separate, overlapping triangles of ~20 px (a mesh is one shape: its
 *    overlaps are resolved exactly, where cairo paints patch over patch).
 *  - depth: a 100,000-triangle grid mesh over the frame, its z a slanted
 *    wave, drawn with a LESS depth test and writes (the buffer cleared
 *    first, which is counted) against the same mesh without depth. Target:
 *    depth_ms <= 1.5 x ms.
 *  - shading error: a grid mesh of 20 px cells, random vertex colours, with
 *    and without perspective w; the error is the largest channel difference,
 *    in 1/255, between the pixel and the exact barycentric colour at its
 *    centre, over the pixels wholly inside the mesh (target max <= 1.5);
 *    adaptive sampling, which box-filters colour where it varies, against
 *    the exact colour's mean over the pixel, without a target (it refines
 *    only where its samples differ by more than its threshold).
 */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "canvas.h"
#include "peer.h"
#include "rng.h"
#include "scene.h"
#include "timing.h"

#define WIDTH 1920
#define HEIGHT 1080
#define MAX_REPS 64
#define SEED 5

/* A grid mesh of cols x rows cells of cw x ch px from (x0, y0), two triangles a cell. */
struct grid {
	int32_t cols, rows;
	double x0, y0, cw, ch;
	struct raster_vertex *v; /* (cols + 1) * (rows + 1), row by row */
	uint32_t *idx;		 /* 6 per cell */
	struct raster_mesh mesh;
};

static uint32_t grid_vertex(const struct grid *g, int32_t i, int32_t j)
{
	return (uint32_t)j * (uint32_t)(g->cols + 1) + (uint32_t)i;
}

/* Each cell split along the diagonal from its top-left to its bottom-right corner. */
static int grid_init(struct grid *g, int32_t cols, int32_t rows, double x0, double y0, double cw,
		     double ch, uint32_t attrs, uint64_t seed)
{
	struct rng r = {seed};
	size_t nv = (size_t)(cols + 1) * (size_t)(rows + 1);
	uint32_t *p;

	*g = (struct grid){cols, rows, x0, y0, cw, ch, NULL, NULL, {0}};
	g->v = malloc(nv * sizeof(*g->v));
	g->idx = malloc((size_t)cols * (size_t)rows * 6 * sizeof(*g->idx));
	if (!g->v || !g->idx)
		return -ENOMEM;
	for (int32_t j = 0; j <= rows; j++)
		for (int32_t i = 0; i <= cols; i++) {
			double x = x0 + i * cw, y = y0 + j * ch;

			g->v[grid_vertex(g, i, j)] = (struct raster_vertex){
				.x = x,
				.y = y,
				.z = 0.5 + 0.25 * sin(x / 97.0) * cos(y / 61.0) + y / (4.0 * HEIGHT),
				.w = 0.5 + 1.5 * rng_range(&r, 0, 1),
				.color = 0xff000000u | (uint32_t)(rng_next(&r) & 0xffffffu),
			};
		}
	p = g->idx;
	for (int32_t j = 0; j < rows; j++)
		for (int32_t i = 0; i < cols; i++) {
			uint32_t a = grid_vertex(g, i, j), b = grid_vertex(g, i + 1, j);
			uint32_t c = grid_vertex(g, i + 1, j + 1), d = grid_vertex(g, i, j + 1);

			*p++ = a, *p++ = b, *p++ = c;
			*p++ = a, *p++ = c, *p++ = d;
		}
	g->mesh = (struct raster_mesh){g->v, (uint32_t)nv, attrs, g->idx,
				       (uint32_t)(p - g->idx), RASTER_TRIANGLES, NULL};
	return 0;
}

static void grid_finish(struct grid *g)
{
	free(g->v);
	free(g->idx);
}

static double channel(uint32_t argb, int shift)
{
	return (double)(argb >> shift & 255);
}

/*
 * The exact colour at (x, y) inside the grid, straight ARGB in 0..255 per
 * channel: the cell and its triangle found by arithmetic, the barycentric
 * weights in double, divided by w when the mesh is perspective.
 */
static void grid_colour(const struct grid *g, double x, double y, double out[4])
{
	double fx = (x - g->x0) / g->cw, fy = (y - g->y0) / g->ch;
	int32_t i = (int32_t)floor(fx), j = (int32_t)floor(fy);
	double s = fx - i, t = fy - j;
	uint32_t id[3];
	double l[3], sum = 0;
	bool persp = g->mesh.attrs & RASTER_VERTEX_W;

	if (s >= t) { /* upper triangle a, b, c */
		id[0] = grid_vertex(g, i, j), id[1] = grid_vertex(g, i + 1, j);
		id[2] = grid_vertex(g, i + 1, j + 1);
		l[0] = 1 - s, l[1] = s - t, l[2] = t;
	} else { /* lower triangle a, c, d */
		id[0] = grid_vertex(g, i, j), id[1] = grid_vertex(g, i + 1, j + 1);
		id[2] = grid_vertex(g, i, j + 1);
		l[0] = 1 - t, l[1] = s, l[2] = t - s;
	}
	for (int k = 0; k < 3; k++) {
		l[k] /= persp ? g->v[id[k]].w : 1;
		sum += l[k];
	}
	for (int c = 0; c < 4; c++) {
		out[c] = 0;
		for (int k = 0; k < 3; k++)
			out[c] += l[k] / sum * channel(g->v[id[k]].color, 24 - 8 * c);
	}
}

/*
 * The reference colour of pixel (x, y): the exact colour at its centre, or
 * with average the mean of the exact colour over the pixel (16 x 16
 * samples), which is what adaptive sampling's box filter of colour aims
 * at: the two differ where the pixel straddles triangles of different
 * gradients.
 */
static void reference(const struct grid *g, int32_t x, int32_t y, bool average, double out[4])
{
	const int k = 16;

	if (!average) {
		grid_colour(g, x + 0.5, y + 0.5, out);
		return;
	}
	for (int c = 0; c < 4; c++)
		out[c] = 0;
	for (int j = 0; j < k; j++)
		for (int i = 0; i < k; i++) {
			double v[4];

			grid_colour(g, x + (i + 0.5) / k, y + (j + 0.5) / k, v);
			for (int c = 0; c < 4; c++)
				out[c] += v[c] / (k * k);
		}
}

/* Largest channel error of the opaque pixels wholly inside the grid, rms and max, in 1/255. */
static void grid_error(const struct grid *g, const struct raster_surface *s, bool average,
		       double *rms, double *max)
{
	int32_t x0 = (int32_t)ceil(g->x0), y0 = (int32_t)ceil(g->y0);
	int32_t x1 = (int32_t)floor(g->x0 + g->cols * g->cw);
	int32_t y1 = (int32_t)floor(g->y0 + g->rows * g->ch);
	double sum = 0, worst = 0;
	size_t n = 0;

	for (int32_t y = y0; y < y1; y++)
		for (int32_t x = x0; x < x1; x++) {
			uint32_t px = s->pixels[(size_t)y * s->stride + x];
			double want[4], e = 0;

			reference(g, x, y, average, want);
			for (int c = 1; c < 4; c++)
				e = fmax(e, fabs(channel(px, 24 - 8 * c) - want[c]));
			sum += e * e;
			worst = fmax(worst, e);
			n++;
		}
	*rms = n ? sqrt(sum / (double)n) : 0;
	*max = worst;
}

struct rig {
	struct raster_surface ours, theirs;
	struct raster_ctx *ctx;
	cairo_t *cr;
	struct raster_depth depth;
	unsigned reps;
	bool quick;
};

static const char *const aa_names[RASTER_AA_COUNT] = {
	"none", "exact", "grid2", "grid4", "grid8", "grid16", "jitter", "stochastic", "adaptive",
};

/* Median ms of drawing m into a zeroed frame, with the depth test when depth is set. */
static double time_mesh(struct rig *r, const struct raster_mesh *m, const struct raster_style *st,
			const struct raster_depth_test *depth, int *err)
{
	double t[MAX_REPS];

	for (unsigned i = 0; i <= r->reps; i++) {
		double t0;

		canvas_zero(&r->ours);
		t0 = timing_now_ms();
		if (depth)
			raster_depth_clear(&r->depth, NULL, FLT_MAX);
		*err = raster_draw_mesh(r->ctx, &r->ours, m, st, depth ? &r->depth : NULL, depth);
		if (*err)
			return 0;
		if (i)
			t[i - 1] = timing_now_ms() - t0;
	}
	return timing_median(t, r->reps);
}

/* Median ms of cairo painting pat onto a cleared frame. */
static double time_cairo(struct rig *r, cairo_pattern_t *pat)
{
	double t[MAX_REPS];

	for (unsigned i = 0; i <= r->reps; i++) {
		double t0;

		canvas_zero(&r->theirs);
		cairo_surface_mark_dirty(cairo_get_target(r->cr));
		t0 = timing_now_ms();
		cairo_set_source(r->cr, pat);
		cairo_paint(r->cr);
		cairo_surface_flush(cairo_get_target(r->cr));
		if (i)
			t[i - 1] = timing_now_ms() - t0;
	}
	return timing_median(t, r->reps);
}

/* m (a list of opaque Gouraud triangles) against one cairo mesh pattern of one patch per triangle. */
static int compare_gouraud(struct rig *r, const char *scene, const struct raster_mesh *m,
			   bool target)
{
	struct raster_style st = raster_style_default();
	cairo_pattern_t *pat = cairo_pattern_create_mesh();
	uint32_t ntri = m->nindices / 3;
	double ours, theirs, diff = 0;
	int err;

	for (uint32_t i = 0; i < ntri; i++) {
		cairo_mesh_pattern_begin_patch(pat);
		for (unsigned k = 0; k < 3; k++) {
			const struct raster_vertex *v = &m->vertices[m->indices[3 * i + k]];

			if (k == 0)
				cairo_mesh_pattern_move_to(pat, v->x, v->y);
			else
				cairo_mesh_pattern_line_to(pat, v->x, v->y);
			cairo_mesh_pattern_set_corner_color_rgb(pat, k, channel(v->color, 16) / 255,
								channel(v->color, 8) / 255,
								channel(v->color, 0) / 255);
		}
		cairo_mesh_pattern_end_patch(pat);
	}
	ours = time_mesh(r, m, &st, NULL, &err);
	if (!err) {
		theirs = time_cairo(r, pat);
		for (size_t i = 0; i < (size_t)WIDTH * HEIGHT; i++)
			diff += fabs(channel(r->ours.pixels[i], 24) - channel(r->theirs.pixels[i], 24));
		printf("mesh scene=%s mode=exact triangles=%u ms=%.3f cairo_ms=%.3f ratio=%.2f "
		       "mean_alpha_diff=%.3f",
		       scene, ntri, ours, theirs, theirs / ours, diff / ((double)WIDTH * HEIGHT));
		if (target)
			printf(" target=ratio>=5 pass=%s", theirs / ours >= 5 ? "yes" : "no");
		printf("\n");
	}
	cairo_pattern_destroy(pat);
	return err;
}

/*
 * A connected mesh of 10,000 triangles (a grid of 16 px cells, its inner
 * vertices moved by up to 4 px) and the triangles scene's 10,000 separate,
 * overlapping ones, every vertex a random opaque colour.
 */
static int bench_gouraud(struct rig *r)
{
	uint32_t count = r->quick ? 2000 : 10000;
	int32_t cols = r->quick ? 50 : 100, rows = (int32_t)count / (2 * cols);
	struct scene *sc = scene_create(SCENE_TRIANGLES, count, WIDTH, HEIGHT, SEED);
	struct raster_vertex *v = sc ? malloc((size_t)count * 3 * sizeof(*v)) : NULL;
	uint32_t *idx = v ? malloc((size_t)count * 3 * sizeof(*idx)) : NULL;
	struct rng rg = {SEED};
	struct grid g;
	int err = grid_init(&g, cols, rows, 160.25, 140.25, 16, 16, RASTER_VERTEX_COLOR, SEED);

	for (int32_t j = 1; !err && j < rows; j++)
		for (int32_t i = 1; i < cols; i++) {
			struct raster_vertex *p = &g.v[grid_vertex(&g, i, j)];

			p->x += 8 * rng_range(&rg, 0, 1) - 4;
			p->y += 8 * rng_range(&rg, 0, 1) - 4;
		}
	if (!err)
		err = compare_gouraud(r, "gouraud", &g.mesh, true);
	if (!err && !idx)
		err = -ENOMEM;
	for (uint32_t i = 0; !err && i < count; i++) {
		const struct raster_point *p = scene_points(sc, i);

		for (int k = 0; k < 3; k++) {
			uint32_t c = 0xff000000u | (uint32_t)(rng_next(&rg) & 0xffffffu);

			v[3 * i + k] = (struct raster_vertex){.x = p[k].x, .y = p[k].y, .color = c};
			idx[3 * i + k] = 3 * i + (uint32_t)k;
		}
	}
	if (!err)
		err = compare_gouraud(r, "gouraud_scattered",
				      &(struct raster_mesh){v, count * 3, RASTER_VERTEX_COLOR, idx,
							    count * 3, RASTER_TRIANGLES, NULL},
				      false);
	grid_finish(&g);
	free(idx);
	free(v);
	scene_destroy(sc);
	return err;
}

/* About 100,000 triangles over the frame, with and without the depth test. */
static int bench_depth(struct rig *r, enum raster_aa aa)
{
	struct raster_depth_test less = {RASTER_DEPTH_LESS, true};
	struct raster_style st = raster_style_default();
	int32_t cols = r->quick ? 120 : 250, rows = r->quick ? 84 : 200;
	struct grid g;
	double plain, tested;
	int err = grid_init(&g, cols, rows, 0.25, 0.25, (WIDTH - 0.5) / cols,
			    (HEIGHT - 0.5) / rows, RASTER_VERTEX_COLOR | RASTER_VERTEX_Z, SEED);

	st.aa = aa;
	if (!err)
		plain = time_mesh(r, &g.mesh, &st, NULL, &err);
	if (!err)
		tested = time_mesh(r, &g.mesh, &st, &less, &err);
	if (!err)
		printf("mesh scene=depth mode=%s triangles=%u ms=%.3f depth_ms=%.3f cost=%.2f "
		       "target=cost<=1.5 pass=%s\n",
		       aa_names[aa], g.mesh.nindices / 3, plain, tested, tested / plain,
		       tested / plain <= 1.5 ? "yes" : "no");
	grid_finish(&g);
	return err;
}

/* Every AA mode's time and shading error on a grid mesh, flat w or perspective. */
static int bench_shading(struct rig *r, FILE *csv, bool persp)
{
	struct raster_style st = raster_style_default();
	const char *scene = persp ? "gouraud_persp" : "gouraud";
	int32_t cols = r->quick ? 24 : 95, rows = r->quick ? 13 : 53;
	struct grid g;
	int err = grid_init(&g, cols, rows, 10.3, 10.7, 20, 20,
			    RASTER_VERTEX_COLOR | (persp ? RASTER_VERTEX_W : 0), SEED + persp);

	for (int aa = 0; !err && aa < RASTER_AA_COUNT; aa++) {
		double ms, rms, max;

		st.aa = (enum raster_aa)aa;
		ms = time_mesh(r, &g.mesh, &st, NULL, &err);
		if (err)
			break;
		grid_error(&g, &r->ours, aa == RASTER_AA_ADAPTIVE, &rms, &max);
		printf("accuracy scene=%s mode=%s triangles=%u ms=%.3f rms=%.4f max=%.3f reference=%s",
		       scene, aa_names[aa], g.mesh.nindices / 3, ms, rms, max,
		       aa == RASTER_AA_ADAPTIVE ? "average" : "centre");
		if (aa != RASTER_AA_ADAPTIVE)
			printf(" target=max<=1.5 pass=%s", max <= 1.5 ? "yes" : "no");
		printf("\n");
		if (csv)
			fprintf(csv, "%s,%s,%.6f,%.6f,%.6f,0\n", scene, aa_names[aa], ms, rms, max);
	}
	grid_finish(&g);
	return err;
}

static int rig_init(struct rig *r, const struct bench_opts *o)
{
	*r = (struct rig){.reps = o->reps < 3 ? 3 : o->reps > MAX_REPS ? MAX_REPS : o->reps,
			  .quick = o->quick};
	if (canvas_init(&r->ours, WIDTH, HEIGHT) || canvas_init(&r->theirs, WIDTH, HEIGHT))
		return -ENOMEM;
	r->depth = (struct raster_depth){malloc((size_t)WIDTH * HEIGHT * sizeof(float)), WIDTH,
					 HEIGHT, WIDTH};
	r->ctx = raster_ctx_create();
	r->cr = peer_create(&r->theirs);
	return r->ctx && r->cr && r->depth.z ? 0 : -ENOMEM;
}

static void rig_finish(struct rig *r)
{
	peer_destroy(r->cr);
	raster_ctx_destroy(r->ctx);
	free(r->depth.z);
	canvas_finish(&r->ours);
	canvas_finish(&r->theirs);
}

int bench_mesh(const struct bench_opts *o)
{
	FILE *csv = accuracy_csv_open(o->csv, false);
	struct rig r;
	int err = rig_init(&r, o);

	if (o->csv && !csv)
		err = -errno;
	if (!err)
		err = bench_gouraud(&r);
	if (!err)
		err = bench_depth(&r, RASTER_AA_NONE);
	if (!err)
		err = bench_depth(&r, RASTER_AA_EXACT);
	if (!err)
		err = bench_shading(&r, csv, false);
	if (!err)
		err = bench_shading(&r, csv, true);
	if (csv)
		fclose(csv);
	rig_finish(&r);
	return err;
}
