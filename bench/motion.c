/* SPDX-License-Identifier: MIT */
/*
 * Motion blur: error against time of raster_fill_polygon_motion for 1 to
 * 64 instants under each placement, and the wagon wheel.
 *
 * Two moving shapes: an octagon of radius 20 translated by (60, 22) px
 * over the shutter, and an 80 x 10 bar turned by 70 degrees about its
 * centre. ms is the median CPU time of a 1920x1080 frame of 100 copies of
 * the shape (20 quick) at whole-pixel offsets, exact AA; fill_ms is the
 * same frame of still shapes (raster_fill_polygon at the middle pose), and
 * cost = ms / fill_ms. The error, in 1/255 (mean, rms and max over the
 * pixels of a window holding the sweep), is against oracle_motion: the mean
 * of the exact coverage at 1024 regular instants. The wheel: 8 spokes
 * turned 7/8 of a period and a whole period a frame, drawn at one instant
 * a frame and with 16 over each frame's interval; the apparent turn
 * between frames and the contrast of the correlation's peak (wheel.h).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "canvas.h"
#include "timing.h"
#include "tests/oracle/oracle.h"
#include "tests/oracle/wheel.h"

#define WIDTH 1920
#define HEIGHT 1080
#define MAX_REPS 64
#define WHITE 0xffffffffu
#define DEG (M_PI / 180)

struct shape {
	const char *scene;
	struct raster_point pts[8];
	uint32_t n;
	struct raster_motion mo;
	int32_t win_w, win_h; /* the error window, holding the whole sweep */
};

static const char *const time_names[] = {"regular", "jitter", "stochastic"};

static void make_shapes(struct shape *tr, struct shape *rot)
{
	*tr = (struct shape){.scene = "motion_translate", .n = 8, .win_w = 112, .win_h = 72};
	for (int i = 0; i < 8; i++)
		tr->pts[i] = (struct raster_point){22.3 + 20 * cos(i * M_PI / 4 + 0.3),
						   24.6 + 20 * sin(i * M_PI / 4 + 0.3)};
	tr->mo = (struct raster_motion){{0, 0}, {0, 0, 0, 1}, {60, 22, 0, 1}, 1, 0, 5};
	*rot = (struct shape){.scene = "motion_rotate", .n = 4, .win_w = 96, .win_h = 96};
	rot->pts[0] = (struct raster_point){8.1, 43.1};
	rot->pts[1] = (struct raster_point){88.1, 43.1};
	rot->pts[2] = (struct raster_point){88.1, 53.1};
	rot->pts[3] = (struct raster_point){8.1, 53.1};
	rot->mo = (struct raster_motion){{48.1, 48.1}, {0, 0, 0, 1}, {0, 0, 70 * DEG, 1}, 1, 0, 5};
}

/* Shape i of a frame: the shape moved by whole pixels onto a grid over the frame. */
static void place(const struct shape *sh, uint32_t i, uint32_t count, struct raster_point *p,
		  struct raster_motion *mo)
{
	uint32_t cols = (uint32_t)ceil(sqrt(count * (double)WIDTH / HEIGHT));
	double dx = (double)(i % cols) * (WIDTH - sh->win_w) / cols;
	double dy = (double)(i / cols) * (HEIGHT - sh->win_h) / ((count + cols - 1) / cols);

	dx = floor(dx);
	dy = floor(dy);
	for (uint32_t j = 0; j < sh->n; j++)
		p[j] = (struct raster_point){sh->pts[j].x + dx, sh->pts[j].y + dy};
	mo->pivot = (struct raster_point){mo->pivot.x + dx, mo->pivot.y + dy};
}

/* p at the pose halfway through the shutter, where one regular instant takes it. */
static struct raster_point middle(const struct raster_motion *mo, struct raster_point p)
{
	double a = (mo->from.angle + mo->to.angle) / 2, k = (mo->from.scale + mo->to.scale) / 2;
	double x = p.x - mo->pivot.x, y = p.y - mo->pivot.y;

	return (struct raster_point){
		mo->pivot.x + k * (cos(a) * x - sin(a) * y) + (mo->from.tx + mo->to.tx) / 2,
		mo->pivot.y + k * (sin(a) * x + cos(a) * y) + (mo->from.ty + mo->to.ty) / 2};
}

/* One frame of count moving shapes (n instants placed by time), or still ones when n is 0. */
static int draw_frame(struct raster_ctx *ctx, struct raster_surface *s, const struct shape *sh,
		      uint32_t count, uint32_t n, enum raster_time time)
{
	struct raster_style st = raster_style_default();
	int err = 0;

	st.color = WHITE;
	for (uint32_t i = 0; i < count && !err; i++) {
		struct raster_motion mo = sh->mo;
		struct raster_point p[8];

		mo.samples = n;
		mo.time = time;
		place(sh, i, count, p, &mo);
		if (n) {
			err = raster_fill_polygon_motion(ctx, s, p, &sh->n, 1, &mo, &st);
			continue;
		}
		for (uint32_t j = 0; j < sh->n; j++)
			p[j] = middle(&mo, p[j]);
		err = raster_fill_polygon(ctx, s, p, &sh->n, 1, &st);
	}
	return err;
}

static int time_frame(struct raster_ctx *ctx, struct raster_surface *s, const struct shape *sh,
		      uint32_t count, uint32_t n, enum raster_time time, unsigned reps, double *ms)
{
	double t[MAX_REPS], t0;
	int err = 0;

	for (unsigned r = 0; r < reps && !err; r++) {
		canvas_zero(s);
		t0 = timing_now_ms();
		err = draw_frame(ctx, s, sh, count, n, time);
		t[r] = timing_now_ms() - t0;
	}
	*ms = timing_median(t, reps);
	return err;
}

/* The shape's reference over its window. */
static struct oracle_image *reference(const struct shape *sh)
{
	struct oracle_image *ref = oracle_image_create(sh->win_w, sh->win_h);
	struct oracle_pt o[8];
	const struct raster_motion *m = &sh->mo;

	for (uint32_t j = 0; j < sh->n; j++)
		o[j] = (struct oracle_pt){sh->pts[j].x, sh->pts[j].y};
	if (ref &&
	    oracle_motion(
		    ref, o, &sh->n, 1, (struct oracle_pt){m->pivot.x, m->pivot.y},
		    (struct oracle_pose){m->from.tx, m->from.ty, m->from.angle, m->from.scale},
		    (struct oracle_pose){m->to.tx, m->to.ty, m->to.angle, m->to.scale}, 1024)) {
		oracle_image_destroy(ref);
		return NULL;
	}
	return ref;
}

/* Mean, rms and max error (1/255) of n instants placed by time against ref. */
static int shape_error(struct raster_ctx *ctx, const struct shape *sh,
		       const struct oracle_image *ref, uint32_t n, enum raster_time time,
		       double e[3])
{
	struct raster_surface win;
	struct raster_style st = raster_style_default();
	struct raster_motion mo = sh->mo;
	double sum = 0, sq = 0, max = 0;
	int err = canvas_init(&win, sh->win_w, sh->win_h);

	mo.samples = n;
	mo.time = time;
	if (!err)
		err = raster_fill_polygon_motion(ctx, &win, sh->pts, &sh->n, 1, &mo, &st);
	for (int32_t i = 0; !err && i < sh->win_w * sh->win_h; i++) {
		double d = fabs((win.pixels[i] >> 24) - 255 * ref->cov[i]);

		sum += d;
		sq += d * d;
		max = fmax(max, d);
	}
	e[0] = sum / (sh->win_w * sh->win_h);
	e[1] = sqrt(sq / (sh->win_w * sh->win_h));
	e[2] = max;
	canvas_finish(&win);
	return err;
}

static int bench_shape(struct raster_ctx *ctx, struct raster_surface *s, const struct shape *sh,
		       const struct bench_opts *o, unsigned reps, FILE *csv)
{
	uint32_t count = o->quick ? 20 : 100;
	struct oracle_image *ref = reference(sh);
	double fill_ms, ms, e[3];
	int err = ref ? time_frame(ctx, s, sh, count, 0, 0, reps, &fill_ms) : -ENOMEM;

	for (int t = 0; t < RASTER_TIME_COUNT && !err; t++) {
		for (uint32_t n = 1; n <= 64 && !err; n *= 2) {
			char mode[32];

			err = time_frame(ctx, s, sh, count, n, (enum raster_time)t, reps, &ms);
			if (!err)
				err = shape_error(ctx, sh, ref, n, (enum raster_time)t, e);
			if (err)
				break;
			snprintf(mode, sizeof(mode), "%s%u", time_names[t], n);
			printf("accuracy scene=%s mode=%s shapes=%u ms=%.3f fill_ms=%.3f cost=%.2f "
			       "mean=%.4f rms=%.4f max=%.3f\n",
			       sh->scene, mode, count, ms, fill_ms, ms / fill_ms, e[0], e[1], e[2]);
			if (csv)
				fprintf(csv, "%s,%s,%.6f,%.6f,%.6f,0\n", sh->scene, mode, ms, e[1],
					e[2]);
		}
	}
	oracle_image_destroy(ref);
	return err;
}

/* The wheel's turn and contrast from frame 0 to frame 1 at step a frame, n instants each. */
static int wheel_once(struct raster_ctx *ctx, const struct wheel *wh, double step, uint32_t n,
		      struct wheel_turn *turn)
{
	struct raster_surface f[2] = {{0}, {0}};
	struct raster_style st = raster_style_default();
	struct oracle_pt o[32];
	struct raster_point p[32];
	uint32_t counts[8];
	int err = canvas_init(&f[0], 64, 64);

	if (!err)
		err = canvas_init(&f[1], 64, 64);
	wheel_spokes(wh, 0, o, counts);
	for (int i = 0; i < 4 * wh->k; i++)
		p[i] = (struct raster_point){o[i].x, o[i].y};
	for (int k = 0; k < 2 && !err; k++) {
		struct raster_motion mo = {{wh->c.x, wh->c.y},	      {0, 0, k * step, 1},
					   {0, 0, (k + 1) * step, 1}, n,
					   RASTER_TIME_REGULAR,	      0};

		err = raster_fill_polygon_motion(ctx, &f[k], p, counts, (uint32_t)wh->k, &mo, &st);
	}
	if (!err)
		err = wheel_measure(wh, f[0].pixels, f[1].pixels, 64, 64, 64, turn);
	canvas_finish(&f[0]);
	canvas_finish(&f[1]);
	return err;
}

static int bench_wheel(struct raster_ctx *ctx)
{
	const struct wheel wh = {{32, 32}, 8, 6, 28, 3};
	const double period = 2 * M_PI / wh.k;
	const double steps[2] = {period * 7 / 8, period};
	int err = 0;

	for (int c = 0; c < 2 && !err; c++) {
		struct wheel_turn one, blur;

		err = wheel_once(ctx, &wh, steps[c], 1, &one);
		if (!err)
			err = wheel_once(ctx, &wh, steps[c], 16, &blur);
		if (!err)
			printf("motion scene=wagon_wheel spokes=%d turn_deg=%.3f n1_seen_deg=%.3f "
			       "n1_contrast=%.4f n16_seen_deg=%.3f n16_contrast=%.4f "
			       "contrast_ratio=%.1f\n",
			       wh.k, steps[c] / DEG, one.angle / DEG, one.contrast,
			       blur.angle / DEG, blur.contrast, one.contrast / blur.contrast);
	}
	return err;
}

int bench_motion(const struct bench_opts *o)
{
	unsigned reps = o->reps < 3 ? 3 : o->reps > MAX_REPS ? MAX_REPS : o->reps;
	struct raster_ctx *ctx = raster_ctx_create();
	FILE *csv = accuracy_csv_open(o->csv, false);
	struct raster_surface s;
	struct shape sh[2];
	int err = canvas_init(&s, WIDTH, HEIGHT);

	if (!ctx)
		err = -ENOMEM;
	if (o->csv && !csv)
		err = -errno;
	make_shapes(&sh[0], &sh[1]);
	printf("# motion: ms = median CPU ms per %dx%d frame of moving shapes, fill_ms the same "
	       "shapes still; mean, rms, max in 1/255 against 1024 instants of exact coverage\n",
	       WIDTH, HEIGHT);
	for (int i = 0; i < 2 && !err; i++)
		err = bench_shape(ctx, &s, &sh[i], o, reps, csv);
	if (!err)
		err = bench_wheel(ctx);
	if (csv)
		fclose(csv);
	canvas_finish(&s);
	raster_ctx_destroy(ctx);
	return err;
}
