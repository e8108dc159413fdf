/* SPDX-License-Identifier: MIT */
/*
 * What the daemon shows is what the rasterizer draws: a scene sent through
 * the socket must appear on the front page exactly as the same commands
 * rendered by the rasterizer directly into a surface; and a simple polygon
 * must match the oracle's exact area coverage.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "harness.h"
#include "oracle.h"
#include "raster.h"

#define W 160
#define H 120

static struct daemon d;

/* One command of the scene, sent to the daemon and drawn locally alike. */
struct step {
	enum { COLOR, AA, STROKE, RULE, CLIP, CLEAR, POLYGON, POLYLINE, LINE, RECT } kind;
	uint32_t u;
	float f[4];
	int n;
	struct proto_point pts[8];
};

static const struct step scene[] = {
	{CLEAR, 0xff101820, {0}, 0, {{0, 0}}},
	{COLOR, 0xffe0a040, {0}, 0, {{0, 0}}},
	{POLYGON, 0, {0}, 3, {{10.3f, 8.7f}, {150.2f, 30.1f}, {40.5f, 112.4f}}},
	{RULE, PROTO_FILL_EVEN_ODD, {0}, 0, {{0, 0}}},
	{COLOR, 0xc04080ff, {0}, 0, {{0, 0}}},
	{POLYGON, 0, {0}, 5, {{120, 10}, {140, 70}, {90, 32}, {150, 32}, {100, 70}}},
	{STROKE, PROTO_JOIN_ROUND, {7.5f, PROTO_CAP_ROUND, 4, 0}, 0, {{0, 0}}},
	{COLOR, 0xff60e080, {0}, 0, {{0, 0}}},
	{POLYLINE, 0, {0}, 4, {{15, 100}, {50, 60.5f}, {85.25f, 100}, {120, 65}}},
	{STROKE, PROTO_JOIN_MITER, {1, PROTO_CAP_BUTT, 4, 0}, 0, {{0, 0}}},
	{COLOR, 0xffffffff, {0}, 0, {{0, 0}}},
	{LINE, 0, {3.5f, 115.2f, 157.1f, 2.25f}, 0, {{0, 0}}},
	{AA, PROTO_AA_NONE, {0}, 0, {{0, 0}}},
	{LINE, 0, {2, 3, 150, 60}, 0, {{0, 0}}},
	{CLIP, 0, {60, 40, 50, 30}, 0, {{0, 0}}},
	{COLOR, 0x80ff2020, {0}, 0, {{0, 0}}},
	{RECT, 0, {40.6f, 20.2f, 90.5f, 70.3f}, 0, {{0, 0}}},
	{AA, PROTO_AA_GRID4, {0}, 0, {{0, 0}}},
	{COLOR, 0xff20ffff, {0}, 0, {{0, 0}}},
	{POLYGON, 0, {0}, 4, {{70, 30}, {120, 55}, {70, 80}, {95, 55}}},
};

static void send_step(struct client *c, const struct step *s)
{
	uint32_t n = (uint32_t)s->n;

	switch (s->kind) {
	case COLOR:
		client_color(c, s->u);
		break;
	case AA: {
		struct proto_set_aa p = {s->u, 7};
		client_send(c, PROTO_SET_AA, 0, &p, sizeof(p), NULL, 0);
		break;
	}
	case STROKE: {
		struct proto_set_stroke p = {s->f[0], (uint32_t)s->f[1], s->u, s->f[2]};
		client_send(c, PROTO_SET_STROKE, 0, &p, sizeof(p), NULL, 0);
		break;
	}
	case RULE: {
		struct proto_set_fill_rule p = {s->u};
		client_send(c, PROTO_SET_FILL_RULE, 0, &p, sizeof(p), NULL, 0);
		break;
	}
	case CLIP: {
		struct proto_set_clip p = {(int32_t)s->f[0], (int32_t)s->f[1], (uint32_t)s->f[2],
					   (uint32_t)s->f[3]};
		client_send(c, PROTO_SET_CLIP, 0, &p, sizeof(p), NULL, 0);
		break;
	}
	case CLEAR:
		client_clear(c, s->u);
		break;
	case POLYGON: {
		uint8_t tail[4 + sizeof(s->pts)];
		struct proto_polygon p = {1};

		memcpy(tail, &n, 4);
		memcpy(tail + 4, s->pts, n * sizeof(s->pts[0]));
		client_send(c, PROTO_POLYGON, 0, &p, sizeof(p), tail, 4 + n * sizeof(s->pts[0]));
		break;
	}
	case POLYLINE: {
		struct proto_polyline p = {n};
		client_send(c, PROTO_POLYLINE, 0, &p, sizeof(p), s->pts, n * sizeof(s->pts[0]));
		break;
	}
	case LINE: {
		struct proto_line p = {{s->f[0], s->f[1]}, {s->f[2], s->f[3]}};
		client_send(c, PROTO_LINE, 0, &p, sizeof(p), NULL, 0);
		break;
	}
	case RECT:
		client_rect(c, s->f[0], s->f[1], s->f[2], s->f[3]);
		break;
	}
}

static int draw_step(struct raster_ctx *ctx, struct raster_surface *surf, struct raster_style *st,
		     const struct step *s)
{
	struct raster_point p[8];
	uint32_t n = (uint32_t)s->n;

	for (int i = 0; i < s->n; i++)
		p[i] = (struct raster_point){s->pts[i].x, s->pts[i].y};
	switch (s->kind) {
	case COLOR:
		st->color = s->u;
		return 0;
	case AA:
		st->aa = (enum raster_aa)s->u;
		st->seed = 7;
		return 0;
	case STROKE:
		st->line_width = s->f[0];
		st->cap = (enum raster_cap)s->f[1];
		st->join = (enum raster_join)s->u;
		st->miter_limit = s->f[2];
		return 0;
	case RULE:
		st->rule = (enum raster_fill_rule)s->u;
		return 0;
	case CLIP:
		surf->clip = (struct raster_rect){(int32_t)s->f[0], (int32_t)s->f[1],
						  (int32_t)(s->f[0] + s->f[2]),
						  (int32_t)(s->f[1] + s->f[3])};
		return 0;
	case CLEAR:
		return raster_clear(surf, NULL, s->u);
	case POLYGON:
		return raster_fill_polygon(ctx, surf, p, &n, 1, st);
	case POLYLINE:
		return raster_stroke_polyline(ctx, surf, p, n, false, st);
	case LINE:
		return raster_draw_line(ctx, surf, (struct raster_point){s->f[0], s->f[1]},
					(struct raster_point){s->f[2], s->f[3]}, st);
	case RECT:
		return raster_fill_rect(ctx, surf, s->f[0], s->f[1], s->f[2], s->f[3], st);
	}
	return -1;
}

static void scene_matches_the_rasterizer(void)
{
	struct client *c = client_open(&d);
	uint32_t *px = calloc(W * H, 4);
	struct raster_surface surf = {px, W, H, W, {0, 0, W, H}, NULL};
	struct raster_style st = raster_style_default();
	struct raster_ctx *ctx = raster_ctx_create();
	size_t nsteps = sizeof(scene) / sizeof(scene[0]);
	struct front f = {0};
	int bad = 0;

	CHECK(c && px && ctx, "setup");
	if (!c || !px || !ctx)
		goto out;
	for (size_t i = 0; i < nsteps; i++) {
		send_step(c, &scene[i]);
		CHECK(draw_step(ctx, &surf, &st, &scene[i]) == 0, "local step %zu failed", i);
	}
	CHECK(client_sync(c) == 0, "the daemon refused a step");
	CHECK(client_present_wait(c) == 1, "present");
	CHECK(front_read(&d, &f) == 0, "front page");
	for (int i = 0; f.xrgb && i < W * H; i++) {
		if (f.xrgb[i] != (px[i] & 0xffffff) && bad++ == 0)
			CHECK(0, "pixel (%d, %d): shown %#08x, rasterizer %#010x", i % W, i / W,
			      f.xrgb[i], px[i]);
	}
	CHECK(bad == 0, "%d of %d pixels differ from the rasterizer's", bad, W * H);
out:
	front_free(&f);
	raster_ctx_destroy(ctx);
	free(px);
	client_close(c);
}

static void polygon_matches_oracle_coverage(void)
{
	static const struct proto_point tri[3] = {
		{12.25f, 6.5f}, {151.75f, 44.125f}, {47.5f, 113.875f}};
	struct oracle_pt opts[3];
	uint32_t count = 3;
	struct oracle_image *img = oracle_image_create(W, H);
	struct client *c = client_open(&d);
	struct proto_polygon p = {1};
	uint8_t tail[4 + sizeof(tri)];
	struct front f = {0};
	double worst = 0;

	CHECK(img && c, "setup");
	if (!img || !c)
		goto out;
	for (int i = 0; i < 3; i++)
		opts[i] = (struct oracle_pt){tri[i].x, tri[i].y};
	CHECK(oracle_area(img, opts, &count, 1) == 0, "oracle");
	client_clear(c, 0xff000000);
	client_color(c, 0xffffffff);
	memcpy(tail, &count, 4);
	memcpy(tail + 4, tri, sizeof(tri));
	client_send(c, PROTO_POLYGON, 0, &p, sizeof(p), tail, sizeof(tail));
	CHECK(client_present_wait(c) > 0, "present");
	CHECK(front_read(&d, &f) == 0, "front page");
	for (int i = 0; f.xrgb && i < W * H; i++) {
		for (int s = 0; s < 24; s += 8) {
			double e = fabs((f.xrgb[i] >> s & 0xff) - img->cov[i] * 255);

			worst = e > worst ? e : worst;
		}
	}
	CHECK(f.xrgb && worst <= 1.0, "largest difference from exact coverage %.3f of 255", worst);
out:
	front_free(&f);
	oracle_image_destroy(img);
	client_close(c);
}

int main(void)
{
	if (daemon_start(&d, "160x120", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(scene_matches_the_rasterizer);
	RUN(polygon_matches_oracle_coverage);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
