/* SPDX-License-Identifier: MIT */
/*
 * Long draws carried out band by band (daemon/band.h) show what the
 * rasterizer draws in one go: each geometry here is one the daemon splits
 * (checked with its own cost model), drawn through the real daemon and, as
 * the reference, by the rasterizer in this process, unsplit. The clip of a
 * band cuts edges at its rows, and each cut point is snapped to the
 * rasterizer's grid, so the two may differ where that rounding decides:
 * by two 8-bit steps of coverage at most (one of rounding, one from the
 * cut points, each moved by under 1/2048 px, in pixels crossed by dozens
 * of edges), and in aliased fills at pixels whose centre is within 1/256 px
 * of an edge (the oracle's ambiguous pixels). Nowhere else.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "band.h"
#include "check.h"
#include "harness.h"
#include "oracle.h"

#define W 160
#define H 120

static struct daemon d;

/* The request as the daemon decodes it, for the cost model. */
struct geometry {
	uint16_t opcode, flags;
	uint32_t n;		       /* points (segments: lines) */
	struct proto_point pts[16384]; /* segments: pairs */
	uint32_t counts[64];
	uint32_t ncounts;
};

static void random_points(struct geometry *g, uint32_t n, unsigned seed)
{
	srand(seed);
	g->n = n;
	for (uint32_t i = 0; i < n; i++)
		g->pts[i] = (struct proto_point){(float)(rand() % (W * 16 + 320)) / 16 - 10,
						 (float)(rand() % (H * 16 + 320)) / 16 - 10};
}

static struct proto_request as_request(const struct geometry *g)
{
	struct proto_request r = {.opcode = g->opcode, .flags = g->flags};

	if (g->opcode == PROTO_POLYLINE)
		r.u.polyline.count = g->n, r.u.polyline.pts = (const struct proto_points *)g->pts;
	else if (g->opcode == PROTO_SEGMENTS)
		r.u.segments.count = g->n / 2,
		r.u.segments.pts = (const struct proto_points *)g->pts;
	else
		r.u.polygon.ncontours = g->ncounts, r.u.polygon.npoints = g->n,
		r.u.polygon.counts = g->counts, r.u.polygon.pts = (const struct proto_points *)g->pts;
	return r;
}

/* The same drawing, unsplit, by the rasterizer here. */
static int reference(const struct geometry *g, const struct raster_style *st,
		     struct raster_rect clip, uint32_t *px)
{
	struct raster_surface s = {px, W, H, W, {0, 0, W, H}, NULL};
	struct raster_ctx *ctx = raster_ctx_create();
	struct raster_point *p = malloc(sizeof(*p) * g->n);
	int err = ctx && p ? 0 : -1;

	for (uint32_t i = 0; p && i < g->n; i++)
		p[i] = (struct raster_point){g->pts[i].x, g->pts[i].y};
	if (!err)
		err = raster_clear(&s, NULL, 0xff203040);
	s.clip = clip;
	if (err) {
	} else if (g->opcode == PROTO_POLYLINE) {
		err = raster_stroke_polyline(ctx, &s, p, g->n, g->flags & PROTO_POLYLINE_CLOSED,
					     st);
	} else if (g->opcode == PROTO_SEGMENTS) {
		for (uint32_t i = 0; i + 1 < g->n && !err; i += 2)
			err = raster_draw_line(ctx, &s, p[i], p[i + 1], st);
	} else if (g->opcode == PROTO_POLYGON) {
		err = raster_fill_polygon(ctx, &s, p, g->counts, g->ncounts, st);
	} else {
		const struct raster_point *q = p;

		for (uint32_t i = 0; i < g->ncounts && !err; q += g->counts[i++])
			err = raster_fill_polygon(ctx, &s, q, &g->counts[i], 1, st);
	}
	free(p);
	raster_ctx_destroy(ctx);
	return err;
}

static void send_draw(struct client *c, const struct geometry *g)
{
	size_t pts = (size_t)g->n * sizeof(g->pts[0]);

	if (g->opcode == PROTO_POLYLINE)
		client_send(c, g->opcode, g->flags, &(struct proto_polyline){g->n},
			    sizeof(struct proto_polyline), g->pts, pts);
	else if (g->opcode == PROTO_SEGMENTS)
		client_send(c, g->opcode, 0, &(struct proto_segments){g->n / 2},
			    sizeof(struct proto_segments), g->pts, pts);
	else {
		uint32_t head[65] = {g->ncounts};

		memcpy(head + 1, g->counts, g->ncounts * sizeof(uint32_t));
		client_send(c, g->opcode, 0, head, (1 + g->ncounts) * sizeof(uint32_t), g->pts,
			    pts);
	}
}

static int channel_diff(uint32_t a, uint32_t b)
{
	int most = 0;

	for (int sh = 0; sh < 24; sh += 8) {
		int diff = abs((int)(a >> sh & 255) - (int)(b >> sh & 255));

		most = diff > most ? diff : most;
	}
	return most;
}

/*
 * Pixels of the daemon's picture that differ from the reference more than
 * rounding allows: AA by more than two steps; aliased fills anywhere but at
 * the oracle's ambiguous pixels (ambiguous for every polygon of g).
 */
static int differences(const struct geometry *g, const struct raster_style *st, const uint32_t *ref,
		       const uint32_t *got)
{
	struct oracle_mask *m = NULL;
	struct oracle_pt *p = NULL;
	int bad = 0;

	if (st->aa == RASTER_AA_NONE) {
		m = oracle_mask_create(W, H);
		p = malloc(sizeof(*p) * g->n);
		for (uint32_t i = 0; p && i < g->n; i++)
			p[i] = (struct oracle_pt){g->pts[i].x, g->pts[i].y};
		if (!m || !p ||
		    oracle_centres(m, p, g->counts, g->ncounts,
				   st->rule == RASTER_FILL_EVEN_ODD ? ORACLE_EVEN_ODD
								    : ORACLE_NONZERO) < 0)
			bad = -1;
	}
	for (int i = 0; bad >= 0 && i < W * H; i++) {
		int diff = channel_diff(ref[i], got[i]);

		if (m ? diff && m->v[i] != ORACLE_AMBIGUOUS : diff > 2)
			bad++;
	}
	oracle_mask_destroy(m);
	free(p);
	return bad;
}

/*
 * Draw g with the style through the daemon (clip given, or the whole
 * layer) and compare every pixel with the reference.
 */
static void check_banded(const char *what, const struct geometry *g, uint32_t aa, uint32_t rule,
			 const struct proto_set_stroke *stroke, const struct proto_set_clip *clip)
{
	struct raster_style st = raster_style_default();
	struct raster_rect r = {0, 0, W, H};
	struct proto_request req = as_request(g);
	static uint32_t px[W * H];
	struct client *c = client_open(&d);
	struct front f = {0};
	static struct band b;
	struct raster_surface surf = {px, W, H, W, {0, 0, W, H}, NULL};
	const char *why = "";
	int bands = 0, bad = 0;

	st.color = 0xc0ffa020;
	st.aa = (enum raster_aa)aa;
	st.rule = (enum raster_fill_rule)rule;
	if (stroke) {
		st.line_width = stroke->width;
		st.cap = (enum raster_cap)stroke->cap;
		st.join = (enum raster_join)stroke->join;
		st.miter_limit = stroke->miter_limit;
	}
	if (clip)
		r = (struct raster_rect){clip->x, clip->y, clip->x + (int32_t)clip->w,
					 clip->y + (int32_t)clip->h};
	surf.clip = r;
	CHECK(band_plan(&b, &req, &st, NULL, &surf, SIZE_MAX, &why) == 0, "%s: refused: %s", what, why);
	while (band_active(&b) && ++bands)
		band_next(&b);
	CHECK(bands >= 2, "%s: the daemon splits it into %d bands, expected 2 or more", what,
	      bands);
	CHECK(reference(g, &st, r, px) == 0, "%s: reference drawing", what);
	CHECK(c != NULL, "%s: connect", what);
	if (!c)
		return;
	client_clear(c, 0xff203040);
	client_color(c, st.color);
	client_send(c, PROTO_SET_AA, 0, &(struct proto_set_aa){aa, 0}, sizeof(struct proto_set_aa),
		    NULL, 0);
	client_send(c, PROTO_SET_FILL_RULE, 0, &(struct proto_set_fill_rule){rule},
		    sizeof(struct proto_set_fill_rule), NULL, 0);
	if (stroke)
		client_send(c, PROTO_SET_STROKE, 0, stroke, sizeof(*stroke), NULL, 0);
	if (clip)
		client_send(c, PROTO_SET_CLIP, 0, clip, sizeof(*clip), NULL, 0);
	send_draw(c, g);
	CHECK(client_sync(c) == 0, "%s: no error", what);
	CHECK(client_present_wait(c) != 0, "%s: presented", what);
	CHECK(front_read(&d, &f) == 0, "%s: front page", what);
	bad = f.xrgb ? differences(g, &st, px, f.xrgb) : -1;
	CHECK(bad == 0, "%s: %d pixels differ from the unsplit drawing beyond rounding", what, bad);
	front_free(&f);
	client_close(c);
}

static struct geometry g;

static void polygon_nonzero_exact(void)
{
	g = (struct geometry){.opcode = PROTO_POLYGON, .ncounts = 1};
	random_points(&g, 12000, 1);
	g.counts[0] = g.n;
	check_banded("polygon, exact, nonzero", &g, PROTO_AA_EXACT, PROTO_FILL_NONZERO, NULL, NULL);
}

static void polygon_evenodd_aliased_clipped(void)
{
	g = (struct geometry){.opcode = PROTO_POLYGON, .ncounts = 3};
	random_points(&g, 15000, 2);
	g.counts[0] = 5000, g.counts[1] = 7000, g.counts[2] = 3000;
	check_banded("polygon, aliased, even-odd, clipped", &g, PROTO_AA_NONE, PROTO_FILL_EVEN_ODD,
		     NULL, &(struct proto_set_clip){13, 7, 131, 97});
}

static void polygons_exact(void)
{
	g = (struct geometry){.opcode = PROTO_POLYGONS, .ncounts = 40};
	random_points(&g, 12000, 3);
	for (uint32_t i = 0; i < g.ncounts; i++)
		g.counts[i] = g.n / g.ncounts;
	check_banded("polygons, exact", &g, PROTO_AA_EXACT, PROTO_FILL_NONZERO, NULL, NULL);
}

static void wide_round_polyline(void)
{
	g = (struct geometry){.opcode = PROTO_POLYLINE, .flags = PROTO_POLYLINE_CLOSED};
	random_points(&g, 6000, 4);
	check_banded("closed polyline, width 3, round", &g, PROTO_AA_EXACT, PROTO_FILL_NONZERO,
		     &(struct proto_set_stroke){3, PROTO_CAP_ROUND, PROTO_JOIN_ROUND, 4}, NULL);
}

static void wide_segments_clipped(void)
{
	g = (struct geometry){.opcode = PROTO_SEGMENTS};
	random_points(&g, 16000, 5);
	check_banded("segments, width 2.5, square caps, clipped", &g, PROTO_AA_EXACT,
		     PROTO_FILL_NONZERO,
		     &(struct proto_set_stroke){2.5f, PROTO_CAP_SQUARE, PROTO_JOIN_MITER, 4},
		     &(struct proto_set_clip){0, 21, W, 80});
}

int main(void)
{
	if (daemon_start(&d, "160x120", NULL) < 0) {
		printf("not ok - daemon_start\n");
		return 1;
	}
	RUN(polygon_nonzero_exact);
	RUN(polygon_evenodd_aliased_clipped);
	RUN(polygons_exact);
	RUN(wide_round_polyline);
	RUN(wide_segments_clipped);
	CHECK(daemon_stop(&d) == 0, "daemon did not exit cleanly");
	return check_done();
}
