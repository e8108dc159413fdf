/* SPDX-License-Identifier: MIT */
/*
 * Requests: drawing state, drawing into the layer (each command adds its
 * clipped bounding box to the layer's damage), layer geometry, PRESENT,
 * SYNC and SNAPSHOT. Validation of values is proto's; what depends on
 * the daemon's state (HELLO first, memory cap, layer limits) is here.
 */
#include <errno.h>
#include <malloc.h>
#include <math.h>

#include "band.h"
#include "clock.h"
#include "conn.h"
#include "frame.h"
#include "minmax.h"
#include "request.h"
#include "session.h"
#include "snapshot.h"

static void fail(struct client *c, uint32_t code, const char *text)
{
	band_end(&c->band);
	conn_send_error(c->conn, c->requests, code, text);
}

static void fail_raster(struct client *c, int err)
{
	if (err == -E2BIG)
		fail(c, PROTO_ERR_LIMIT, "draw over the per-client memory limit");
	else if (err == -ENOMEM)
		fail(c, PROTO_ERR_NO_MEMORY, "out of memory while drawing");
	else if (err < 0)
		fail(c, PROTO_ERR_BAD_VALUE, "the rasterizer rejected the geometry");
}

/* What the rasterizer draws into on s: its clip inside the surface. */
static struct raster_rect surface_clip(const struct raster_surface *s)
{
	return raster_rect_intersect(s->clip, raster_rect_of_size(s->width, s->height));
}

/* Damage the bounding box [x0, x1] x [y0, y1] grown by pad, inside the clip. */
static void damage_box(struct client *c, double x0, double y0, double x1, double y1, double pad)
{
	layer_damage(&c->layer, raster_rect_cover(x0 - pad, y0 - pad, x1 + pad, y1 + pad,
						  surface_clip(&c->layer.draw)));
}

/* The box of n points, false when n is 0. */
static bool points_box(const struct raster_point *p, size_t n, double box[4])
{
	box[0] = box[1] = INFINITY;
	box[2] = box[3] = -INFINITY;
	for (size_t i = 0; i < n; i++) {
		box[0] = min_d(box[0], p[i].x);
		box[1] = min_d(box[1], p[i].y);
		box[2] = max_d(box[2], p[i].x);
		box[3] = max_d(box[3], p[i].y);
	}
	return n > 0;
}

static void damage_points(struct client *c, const struct raster_point *p, size_t n, double pad)
{
	double box[4];

	if (points_box(p, n, box))
		damage_box(c, box[0], box[1], box[2], box[3], pad);
}

/* Scratch the rasterizer holds beyond this after a request is given back to the system. */
#define SCRATCH_KEEP (4u << 20)
/* What trimming keeps: buffers up to this size each. */
#define SCRATCH_TRIM_TO (256u << 10)

/*
 * Bytes the client may still have the rasterizer's scratch hold: the
 * per-client memory limit less what it holds (conn.h).
 */
static size_t memory_left(const struct client *c)
{
	uint64_t held = layer_bytes((uint32_t)c->layer.draw.width, (uint32_t)c->layer.draw.height);
	uint64_t used;

	if (snapshot_active(&c->snapshot))
		held += snapshot_bytes(c->snapshot.rect);
	used = conn_memory(held);
	return used < CONN_MAX_MEMORY ? (size_t)(CONN_MAX_MEMORY - used) : 0;
}

/* Limit the scratch to what the client may still use (all of it is the client's while it draws). */
static void scratch_limit(const struct request_env *env, const struct client *c)
{
	size_t left = memory_left(c);

	if (raster_ctx_bytes(env->raster) > left)
		raster_ctx_trim(env->raster, 0);
	raster_ctx_set_limit(env->raster, left);
}

/* After a draw: scratch over SCRATCH_KEEP goes back to the system. */
static void scratch_release(const struct request_env *env)
{
	if (raster_ctx_bytes(env->raster) <= SCRATCH_KEEP)
		return;
	raster_ctx_trim(env->raster, SCRATCH_TRIM_TO);
	malloc_trim(0);
}

/* The points could not be converted: over the client's memory limit, or out of memory. */
static void fail_points(const struct request_env *env, struct client *c, size_t n)
{
	bool over =
		raster_ctx_bytes(env->raster) + n * sizeof(struct raster_point) > memory_left(c);

	fail_raster(c, over ? -E2BIG : -ENOMEM);
}

/* n points of the request as doubles in the rasterizer's point buffer, or NULL. */
static struct raster_point *convert_points(const struct request_env *env,
					   const struct proto_request *req,
					   const struct proto_points *p, size_t n)
{
	struct raster_point *out = raster_ctx_points(env->raster, n);
	bool f64 = proto_request_f64(req);

	for (size_t i = 0; out && i < n; i++) {
		struct proto_point64 q = proto_points_get(p, f64, i);

		out[i] = (struct raster_point){q.x, q.y};
	}
	return out;
}

static void do_hello(const struct request_env *env, struct client *c, const struct proto_hello *h)
{
	const struct backend_desc *d = env->desc;
	struct layer_geom g = {0, 0, d->width, d->height, 0, true};
	struct proto_welcome w = {
		.version = PROTO_VERSION,
		.width = d->width,
		.height = d->height,
		.format = d->format,
		.caps = PROTO_CAPS_LAYERS | PROTO_CAPS_SNAPSHOT,
		.max_message = PROTO_MAX_MESSAGE,
		.max_points = PROTO_MAX_POINTS,
		.max_contours = PROTO_MAX_CONTOURS,
		.max_clients = env->max_clients,
		.max_client_memory = CONN_MAX_MEMORY,
	};

	if (c->hello_done) {
		fail(c, PROTO_ERR_STATE, "HELLO was already sent");
		return;
	}
	if (h->version != PROTO_VERSION) {
		fail(c, PROTO_ERR_VERSION, "unsupported protocol version (this daemon speaks 1)");
		return;
	}
	if (layer_init(&c->layer, &g, (*env->next_seq)++) < 0) {
		fail(c, PROTO_ERR_NO_MEMORY, "no memory for the layer");
		return;
	}
	c->hello_done = true;
	conn_send(c->conn, PROTO_WELCOME, 0, &w, sizeof(w), NULL, 0);
}

static void do_set_clip(struct client *c, const struct proto_request *req)
{
	const struct proto_set_clip *k = &req->u.set_clip;
	struct raster_surface *s = &c->layer.draw;

	struct raster_rect all = raster_rect_of_size(s->width, s->height);

	if (req->flags & PROTO_CLIP_RESET) {
		s->clip = all;
		return;
	}
	s->clip = raster_rect_cover(k->x, k->y, (double)k->x + k->w, (double)k->y + k->h, all);
}

static void do_clear(struct client *c, uint32_t argb)
{
	struct raster_surface *s = &c->layer.draw;
	struct raster_rect r = surface_clip(s);
	int err = raster_clear(s, NULL, argb);

	if (err < 0) {
		fail_raster(c, err);
		return;
	}
	layer_note_clear(&c->layer, r, argb);
	layer_damage(&c->layer, r);
}

static void do_line(const struct request_env *env, struct client *c, const struct proto_line64 *l)
{
	struct raster_point a = {l->a.x, l->a.y}, b = {l->b.x, l->b.y};
	int err = raster_draw_line(env->raster, &c->layer.draw, a, b, &c->style);

	if (err < 0) {
		fail_raster(c, err);
		return;
	}
	damage_box(c, min_d(a.x, b.x), min_d(a.y, b.y), max_d(a.x, b.x), max_d(a.y, b.y),
		   raster_style_reach(&c->style));
}

static void do_polyline(const struct request_env *env, struct client *c,
			const struct proto_request *req)
{
	uint32_t n = req->u.polyline.count;
	struct raster_point *p = convert_points(env, req, req->u.polyline.pts, n);
	int err;

	if (!p) {
		fail_points(env, c, n);
		return;
	}
	err = raster_stroke_polyline(env->raster, &c->layer.draw, p, n,
				     req->flags & PROTO_POLYLINE_CLOSED, &c->style);
	if (err < 0) {
		fail_raster(c, err);
		return;
	}
	damage_points(c, p, n, raster_style_reach(&c->style));
}

static void do_polygon(const struct request_env *env, struct client *c,
		       const struct proto_request *req)
{
	uint32_t n = req->u.polygon.npoints;
	struct raster_point *p = convert_points(env, req, req->u.polygon.pts, n);
	int err;

	if (!p) {
		fail_points(env, c, n);
		return;
	}
	err = raster_fill_polygon(env->raster, &c->layer.draw, p, req->u.polygon.counts,
				  req->u.polygon.ncontours, &c->style);
	if (err < 0) {
		fail_raster(c, err);
		return;
	}
	damage_points(c, p, n, 1);
}

/*
 * The damage of a batch: the union of consecutive objects' boxes, handed to
 * the layer when the next box would make it cover much more than the boxes
 * themselves (so objects far apart do not damage all between them).
 */
struct batch_damage {
	double x0, y0, x1, y1;
	double area; /* sum of the boxes' areas */
};

#define BATCH_DAMAGE_SLACK 4096.0 /* px² a union may waste for free */

static const struct batch_damage batch_damage_none = {INFINITY, INFINITY, -INFINITY, -INFINITY, 0};

static void batch_damage_flush(struct client *c, struct batch_damage *d)
{
	if (d->x0 <= d->x1)
		damage_box(c, d->x0, d->y0, d->x1, d->y1, 0);
	*d = batch_damage_none;
}

static void batch_damage_add(struct client *c, struct batch_damage *d, double x0, double y0,
			     double x1, double y1)
{
	double ux0 = min_d(d->x0, x0), uy0 = min_d(d->y0, y0);
	double ux1 = max_d(d->x1, x1), uy1 = max_d(d->y1, y1);
	double area = (x1 - x0) * (y1 - y0);

	if ((ux1 - ux0) * (uy1 - uy0) > 2 * (d->area + area) + BATCH_DAMAGE_SLACK) {
		batch_damage_flush(c, d);
		ux0 = x0, uy0 = y0, ux1 = x1, uy1 = y1;
	}
	*d = (struct batch_damage){ux0, uy0, ux1, uy1, d->area + area};
}

static void do_segments(const struct request_env *env, struct client *c,
			const struct proto_request *req)
{
	uint32_t n = req->u.segments.count;
	struct raster_point *p = convert_points(env, req, req->u.segments.pts, 2 * (size_t)n);
	double pad = raster_style_reach(&c->style);
	struct batch_damage d = batch_damage_none;
	int err;

	if (!p) {
		fail_points(env, c, 2 * (size_t)n);
		return;
	}
	err = raster_draw_lines(env->raster, &c->layer.draw, p, n, &c->style);
	if (err < 0)
		fail_raster(c, err); /* what was drawn before the failure is damaged below */
	for (uint32_t i = 0; i < n; i++, p += 2)
		batch_damage_add(c, &d, min_d(p[0].x, p[1].x) - pad, min_d(p[0].y, p[1].y) - pad,
				 max_d(p[0].x, p[1].x) + pad, max_d(p[0].y, p[1].y) + pad);
	batch_damage_flush(c, &d);
}

static void do_polygons(const struct request_env *env, struct client *c,
			const struct proto_request *req)
{
	const uint32_t *counts = req->u.polygon.counts;
	struct raster_point *p =
		convert_points(env, req, req->u.polygon.pts, req->u.polygon.npoints);
	struct batch_damage d = batch_damage_none;
	double box[4];

	if (!p) {
		fail_points(env, c, req->u.polygon.npoints);
		return;
	}
	for (uint32_t i = 0; i < req->u.polygon.ncontours; p += counts[i++]) {
		int err = raster_fill_polygon(env->raster, &c->layer.draw, p, &counts[i], 1,
					      &c->style);

		if (err < 0) {
			fail_raster(c, err);
			break;
		}
		if (points_box(p, counts[i], box))
			batch_damage_add(c, &d, box[0] - 1, box[1] - 1, box[2] + 1, box[3] + 1);
	}
	batch_damage_flush(c, &d);
}

static void do_rect(const struct request_env *env, struct client *c, const struct proto_rect64 *q)
{
	int err = raster_fill_rect(env->raster, &c->layer.draw, q->x, q->y, q->w, q->h, &c->style);

	if (err < 0) {
		fail_raster(c, err);
		return;
	}
	damage_box(c, q->x, q->y, q->x + q->w, q->y + q->h, 1);
}

static void do_set_layer(const struct request_env *env, struct client *c,
			 const struct proto_set_layer *l)
{
	const struct backend_desc *d = env->desc;
	struct layer_geom g = {l->x, l->y,	l->w ? l->w : d->width, l->h ? l->h : d->height,
			       l->z, l->visible};

	if (g.w > RASTER_MAX_DIM || g.h > RASTER_MAX_DIM) {
		fail(c, PROTO_ERR_LIMIT, "layer side over the rasterizer's maximum");
		return;
	}
	if (conn_memory(layer_bytes(g.w, g.h)) > CONN_MAX_MEMORY) {
		fail(c, PROTO_ERR_LIMIT, "layer over the per-client memory limit");
		return;
	}
	if (l->x < -LAYER_MAX_OFFSET || l->x > LAYER_MAX_OFFSET || l->y < -LAYER_MAX_OFFSET ||
	    l->y > LAYER_MAX_OFFSET) {
		fail(c, PROTO_ERR_BAD_VALUE, "layer offset too far off the output");
		return;
	}
	if (layer_set_geometry(&c->layer, &g) < 0) {
		fail(c, PROTO_ERR_NO_MEMORY, "no memory for the layer");
		return;
	}
}

static void do_present(const struct request_env *env, struct client *c)
{
	struct damage out = {0};

	if (layer_present(&c->layer, &out) < 0) {
		fail(c, PROTO_ERR_NO_MEMORY, "no memory to publish the layer");
		return;
	}
	compositor_damage(env->comp, &out);
	frame_publish(&c->frames);
}

/* Copy the rectangle of the composed frame now; bands follow as the event queue drains. */
static void do_snapshot(const struct request_env *env, struct client *c,
			const struct proto_snapshot *q)
{
	struct raster_rect r = snapshot_area(env->comp, q);
	uint64_t layer = layer_bytes((uint32_t)c->layer.draw.width, (uint32_t)c->layer.draw.height);

	if (raster_rect_empty(r)) {
		fail(c, PROTO_ERR_BAD_VALUE, "snapshot rectangle outside the output");
		return;
	}
	if (conn_memory(layer + snapshot_bytes(r)) > CONN_MAX_MEMORY) {
		fail(c, PROTO_ERR_LIMIT, "snapshot over the per-client memory limit");
		return;
	}
	if (snapshot_take(&c->snapshot, env->comp, r) < 0)
		fail(c, PROTO_ERR_NO_MEMORY, "no memory for the snapshot");
}

/* The drawing state takes the protocol's enums as they are. */
#define SAME_ENUM(name) _Static_assert((int)PROTO_##name == (int)RASTER_##name, #name)
SAME_ENUM(AA_NONE);
SAME_ENUM(AA_EXACT);
SAME_ENUM(AA_GRID2);
SAME_ENUM(AA_GRID4);
SAME_ENUM(AA_GRID8);
SAME_ENUM(AA_GRID16);
SAME_ENUM(AA_JITTER);
SAME_ENUM(AA_STOCHASTIC);
SAME_ENUM(AA_ADAPTIVE);
SAME_ENUM(AA_COUNT);
SAME_ENUM(FILL_NONZERO);
SAME_ENUM(FILL_EVEN_ODD);
SAME_ENUM(FILL_COUNT);
SAME_ENUM(CAP_BUTT);
SAME_ENUM(CAP_ROUND);
SAME_ENUM(CAP_SQUARE);
SAME_ENUM(CAP_COUNT);
SAME_ENUM(JOIN_MITER);
SAME_ENUM(JOIN_ROUND);
SAME_ENUM(JOIN_BEVEL);
SAME_ENUM(JOIN_COUNT);

/* Requests that change only the drawing state. */
static bool set_state(struct client *c, const struct proto_request *req)
{
	struct raster_style *st = &c->style;

	switch (req->opcode) {
	case PROTO_SET_COLOR:
		st->color = req->u.set_color.argb;
		return true;
	case PROTO_SET_AA:
		st->aa = (enum raster_aa)req->u.set_aa.mode;
		st->seed = req->u.set_aa.seed;
		return true;
	case PROTO_SET_STROKE:
		st->line_width = req->u.set_stroke.width;
		st->cap = (enum raster_cap)req->u.set_stroke.cap;
		st->join = (enum raster_join)req->u.set_stroke.join;
		st->miter_limit = req->u.set_stroke.miter_limit;
		return true;
	case PROTO_SET_FILL_RULE:
		st->rule = (enum raster_fill_rule)req->u.set_fill_rule.rule;
		return true;
	default:
		return false;
	}
}

/* Requests that write the drawing surface's pixels. */
static bool writes_pixels(uint32_t opcode)
{
	return opcode == PROTO_CLEAR || opcode == PROTO_LINE || opcode == PROTO_POLYLINE ||
	       opcode == PROTO_POLYGON || opcode == PROTO_RECT || opcode == PROTO_SEGMENTS ||
	       opcode == PROTO_POLYGONS;
}

static void draw(const struct request_env *env, struct client *c, const struct proto_request *req)
{
	if (writes_pixels(req->opcode)) {
		layer_begin_draw(&c->layer, req->opcode == PROTO_CLEAR);
		scratch_limit(env, c);
	}
	switch (req->opcode) {
	case PROTO_SET_CLIP:
		do_set_clip(c, req);
		break;
	case PROTO_CLEAR:
		do_clear(c, req->u.clear.argb);
		break;
	case PROTO_LINE:
		do_line(env, c, &req->u.line);
		break;
	case PROTO_POLYLINE:
		do_polyline(env, c, req);
		break;
	case PROTO_POLYGON:
		do_polygon(env, c, req);
		break;
	case PROTO_RECT:
		do_rect(env, c, &req->u.rect);
		break;
	case PROTO_SEGMENTS:
		do_segments(env, c, req);
		break;
	case PROTO_POLYGONS:
		do_polygons(env, c, req);
		break;
	case PROTO_SET_LAYER:
		do_set_layer(env, c, &req->u.set_layer);
		break;
	case PROTO_PRESENT:
		do_present(env, c);
		break;
	case PROTO_SNAPSHOT:
		do_snapshot(env, c, &req->u.snapshot);
		break;
	default:
		fail(c, PROTO_ERR_BAD_OPCODE, "request not handled by this daemon");
		break;
	}
}

/* One band of a long draw (band.h), or all of a short one: true when it is done. */
static bool draw_band(const struct request_env *env, struct client *c,
		      const struct proto_request *req)
{
	struct raster_surface *s = &c->layer.draw;
	struct raster_rect clip;
	const char *why = "";
	uint64_t t0;
	int err;

	if (!band_active(&c->band)) {
		err = band_plan(&c->band, req, &c->style, s, memory_left(c), &why);
		if (err == -E2BIG)
			fail(c, PROTO_ERR_LIMIT, why);
		else if (err < 0)
			fail(c, PROTO_ERR_NO_MEMORY, "no memory to plan the draw");
		else if (!band_active(&c->band))
			draw(env, c, req);
		if (!band_active(&c->band)) {
			scratch_release(env);
			return true;
		}
		c->band.spent_ns = 0;
	}
	clip = s->clip;
	s->clip = band_next(&c->band);
	t0 = clock_cpu_ns();
	draw(env, c, req);
	c->band.spent_ns += clock_cpu_ns() - t0;
	s->clip = clip;
	/* what the cost model missed is stopped here: the rows drawn stay, the rest is not */
	if (band_active(&c->band) && c->band.spent_ns > env->max_draw_ns)
		fail(c, PROTO_ERR_LIMIT,
		     "draw stopped part way: over its CPU time (--max-draw-ms)");
	if (band_active(&c->band))
		return false;
	scratch_release(env);
	return true;
}

bool request_dispatch(const struct request_env *env, struct client *c,
		      const struct proto_request *req)
{
	if (req->opcode == PROTO_HELLO) {
		do_hello(env, c, &req->u.hello);
		return true;
	}
	if (!c->hello_done) {
		fail(c, PROTO_ERR_STATE, "the first request must be HELLO");
		return true;
	}
	if (req->opcode == PROTO_SYNC) {
		conn_send(c->conn, PROTO_SYNC_DONE, 0, &req->u.sync, sizeof(req->u.sync), NULL, 0);
		return true;
	}
	return set_state(c, req) || draw_band(env, c, req);
}
