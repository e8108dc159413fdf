/* SPDX-License-Identifier: MIT */
/*
 * Requests: drawing state, drawing into the layer (each command adds its
 * clipped bounding box to the layer's damage, unless colour writes are
 * off), textured meshes and IMAGE, MOTION and FLOOD, the layer's depth
 * buffer, layer geometry, PRESENT, SYNC, SNAPSHOT and TESSELLATE; the
 * texture requests are request_texture.c's, the font and text ones
 * request_text.c's, the stencil, mask,
 * accumulation and STATS ones request_buffers.c's, the panel's
 * (SUBSCRIBE, BLANK, SET_BRIGHTNESS) request_panel.c's. Validation of
 * values is proto's; what depends on the daemon's state (HELLO first,
 * memory cap, layer limits, textures that exist) is here.
 */
#include <errno.h>
#include <malloc.h>
#include <math.h>
#include <stdio.h>

#include "band.h"
#include "clock.h"
#include "conn.h"
#include "frame.h"
#include "minmax.h"
#include "request.h"
#include "session.h"
#include "snapshot.h"
#include "stripes.h"

/* A refusal of the request at hand, naming it: "mesh: text". */
static void fail(struct client *c, uint16_t opcode, uint32_t code, const char *text)
{
	band_end(&c->band);
	request_refuse(c, opcode, code, text);
}

void request_refuse(struct client *c, uint16_t opcode, uint32_t code, const char *text)
{
	char buf[PROTO_MAX_ERROR_TEXT + 1];

	snprintf(buf, sizeof(buf), "%s: %s", proto_opcode_name(opcode), text);
	conn_send_error(c->conn, c->requests, code, buf);
}

/* The rasterizer's err answered for the request of opcode. */
static void fail_raster(struct client *c, uint16_t opcode, int err)
{
	if (err == -E2BIG)
		fail(c, opcode, PROTO_ERR_LIMIT,
		     "over the scratch it may use (the per-client memory limit; a "
		     "tessellation's 8 MiB, which bounds its work)");
	else if (err == -ENOMEM)
		fail(c, opcode, PROTO_ERR_NO_MEMORY, "out of memory while drawing");
	else if (err < 0)
		fail(c, opcode, PROTO_ERR_BAD_VALUE, "the rasterizer rejected the geometry");
}

/* Damage r, unless the draw at hand writes no pixels (SET_COLOR_WRITE 0). */
static void damage_rect(struct client *c, struct raster_rect r)
{
	const struct raster_target *t = c->layer.draw.target;

	if (!t || !t->no_color)
		layer_damage(&c->layer, r);
}

void request_damage_box(struct client *c, double x0, double y0, double x1, double y1, double pad)
{
	damage_rect(c, raster_rect_cover(x0 - pad, y0 - pad, x1 + pad, y1 + pad,
					 raster_surface_box(&c->layer.draw)));
}

#define NO_BOX                                                                                     \
	{                                                                                          \
		INFINITY, INFINITY, -INFINITY, -INFINITY                                           \
	}

/* A box [x0, y0, x1, y1] grown to hold (x, y). */
static void box_grow(double box[4], double x, double y)
{
	box[0] = min_d(box[0], x);
	box[1] = min_d(box[1], y);
	box[2] = max_d(box[2], x);
	box[3] = max_d(box[3], y);
}

/* The box of n points, false when n is 0. */
static bool points_box(const struct raster_point *p, size_t n, double box[4])
{
	box[0] = box[1] = INFINITY;
	box[2] = box[3] = -INFINITY;
	for (size_t i = 0; i < n; i++)
		box_grow(box, p[i].x, p[i].y);
	return n > 0;
}

static void damage_points(struct client *c, const struct raster_point *p, size_t n, double pad)
{
	double box[4];

	if (points_box(p, n, box))
		request_damage_box(c, box[0], box[1], box[2], box[3], pad);
}

/*
 * damage_points of n > 0 int16 points read in place, pad whole: their box
 * is whole pixels, so that growing it and limiting it to the surface box
 * need no rounding (the same rectangle, or an empty one where that is).
 */
static void damage_points16(struct client *c, const struct proto_points *pts, size_t n,
			    int32_t pad)
{
	int32_t b[4];

	proto_points16_box((const struct proto_point16 *)pts, n, b);
	damage_rect(c, raster_rect_intersect(
			       (struct raster_rect){b[0] - pad, b[1] - pad, b[2] + pad, b[3] + pad},
			       raster_surface_box(&c->layer.draw)));
}

/* Scratch the rasterizer holds beyond this after a request is given back to the system. */
#define SCRATCH_KEEP (4u << 20)
/* What trimming keeps: buffers up to this size each. */
#define SCRATCH_TRIM_TO (256u << 10)

/*
 * Bytes the client may still have the rasterizer's scratch hold: the
 * per-client memory limit less what it holds (conn.h).
 */
size_t request_memory_left(const struct client *c)
{
	uint64_t used = session_memory(c);

	return used < CONN_MAX_MEMORY ? (size_t)(CONN_MAX_MEMORY - used) : 0;
}

/* Whether req makes a tessellation (TESSELLATE, or a fill by the tessellate method). */
static bool tessellates(const struct client *c, const struct proto_request *req)
{
	return req->opcode == PROTO_TESSELLATE ||
	       ((req->opcode == PROTO_POLYGON || req->opcode == PROTO_POLYGONS) &&
		c->style.method == RASTER_METHOD_TESSELLATE);
}

/*
 * Limit the scratch to what the client may still use (all of it is the
 * client's while it draws); a tessellation's to BAND_TESS_SCRATCH in all,
 * whatever earlier draws left, which bounds its work (band.h).
 */
static void scratch_limit(const struct request_env *env, const struct client *c,
			  const struct proto_request *req, size_t left)
{
	bool tess = tessellates(c, req);

	if (tess && left > BAND_TESS_SCRATCH)
		left = BAND_TESS_SCRATCH;
	if (tess || raster_ctx_bytes(env->raster) > left)
		raster_ctx_trim(env->raster, 0);
	raster_ctx_set_limit(env->raster, left);
}

size_t request_scratch_bytes(const struct request_env *env)
{
	return raster_ctx_bytes(env->raster) + (env->stripes ? stripes_bytes(env->stripes) : 0);
}

void request_scratch_release(const struct request_env *env)
{
	if (request_scratch_bytes(env) <= SCRATCH_KEEP)
		return;
	raster_ctx_trim(env->raster, SCRATCH_TRIM_TO);
	if (env->stripes)
		stripes_trim(env->stripes, SCRATCH_TRIM_TO);
	malloc_trim(0);
}

/*
 * A draw's rasterizer call, made for each stripe of the rows being drawn
 * (band.h, stripes.h) or once: what the call takes beside the context and
 * the surface.
 */
struct draw_call {
	const struct proto_request *req;
	const struct raster_point *p; /* its points, converted */
	const struct raster_point16 *p16; /* SEGMENTS', POLYGON(S)' int16 points, in place of p */
	const struct raster_style *style;
	const struct raster_sampler *sampler;	    /* IMAGE */
	const struct raster_mesh *mesh;		    /* MESH */
	struct raster_depth *depth;		    /* MESH, NULL: no depth test */
	const struct raster_depth_test *test;	    /* MESH */
	const struct raster_motion *motion;	    /* MOTION */
	uint32_t drawn[BAND_STRIPES]; /* POLYGONS: polygons each stripe drew before failing */
};

/* POLYGONS' polygons one by one, into the stripe i's rows. */
static int fill_each(struct draw_call *d, unsigned i, struct raster_ctx *ctx,
		     struct raster_surface *s)
{
	const struct proto_runs *r = &d->req->u.polygon;
	int err = d->p16 ? raster_fill_polygons16(ctx, s, d->p16, r->counts, r->ncontours, d->style,
						  &d->drawn[i])
			 : raster_fill_polygons(ctx, s, d->p, r->counts, r->ncontours, d->style,
						&d->drawn[i]);

	return err < 0 ? err : 0;
}

static int call_stripe(void *arg, unsigned i, struct raster_ctx *ctx, struct raster_surface *s)
{
	struct draw_call *d = arg;
	const struct proto_request *req = d->req;

	switch (req->opcode) {
	case PROTO_POLYLINE:
		return raster_stroke_polyline(ctx, s, d->p, req->u.polyline.count,
					      req->flags & PROTO_POLYLINE_CLOSED, d->style);
	case PROTO_POLYGON:
		if (d->p16)
			return raster_fill_polygon16(ctx, s, d->p16, req->u.polygon.counts,
						     req->u.polygon.ncontours, d->style);
		return raster_fill_polygon(ctx, s, d->p, req->u.polygon.counts,
					   req->u.polygon.ncontours, d->style);
	case PROTO_POLYGONS:
		return fill_each(d, i, ctx, s);
	case PROTO_SEGMENTS:
		if (d->p16)
			return raster_draw_lines16(ctx, s, d->p16, req->u.segments.count, d->style);
		return raster_draw_lines(ctx, s, d->p, req->u.segments.count, d->style);
	case PROTO_MESH:
		return raster_draw_mesh(ctx, s, d->mesh, d->style, d->depth, d->test);
	case PROTO_IMAGE:
		return raster_draw_image(ctx, s, d->sampler, d->p, d->style);
	default:
		return raster_fill_polygon_motion(ctx, s, d->p, req->u.motion.poly.counts,
						  req->u.motion.poly.ncontours, d->motion, d->style);
	}
}

/* The call into the layer: in the stripes of the rows at hand when they are cut. */
static int draw_call(const struct request_env *env, struct client *c, struct draw_call *d)
{
	bool whole = d->req->opcode != PROTO_POLYGONS && d->req->opcode != PROTO_SEGMENTS;

	if (!env->stripes)
		return call_stripe(d, 0, env->raster, &c->layer.draw);
	return stripes_draw(env->stripes, &c->layer.draw, c->band.stripe, c->draw_left, whole,
			    call_stripe, d);
}

/*
 * The request's geometry (bytes of it) could not be converted: over the
 * client's memory limit, or out of memory.
 */
static void fail_convert(const struct request_env *env, struct client *c, uint16_t opcode,
			 size_t bytes)
{
	bool over = raster_ctx_bytes(env->raster) + bytes > request_memory_left(c);

	fail_raster(c, opcode, over ? -E2BIG : -ENOMEM);
}

static void fail_points(const struct request_env *env, struct client *c, uint16_t opcode, size_t n)
{
	fail_convert(env, c, opcode, n * sizeof(struct raster_point));
}

/*
 * n points of the request as doubles in the rasterizer's point buffer, or
 * NULL: a loop for each encoding, so that no point chooses its reading.
 */
static struct raster_point *convert_points(const struct request_env *env,
					   const struct proto_request *req,
					   const struct proto_points *p, size_t n)
{
	struct raster_point *out = raster_ctx_points(env->raster, n);
	enum proto_coords enc = proto_request_coords(req);

	if (!out)
		return NULL;
	if (enc == PROTO_COORDS_I16) {
		for (size_t i = 0; i < n; i++) {
			struct proto_point64 q = proto_points_get(p, PROTO_COORDS_I16, i);

			out[i] = (struct raster_point){q.x, q.y};
		}
	} else if (enc == PROTO_COORDS_F32) {
		for (size_t i = 0; i < n; i++) {
			struct proto_point64 q = proto_points_get(p, PROTO_COORDS_F32, i);

			out[i] = (struct raster_point){q.x, q.y};
		}
	} else {
		for (size_t i = 0; i < n; i++) {
			struct proto_point64 q = proto_points_get(p, PROTO_COORDS_F64, i);

			out[i] = (struct raster_point){q.x, q.y};
		}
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
		.caps = PROTO_CAPS_LAYERS | PROTO_CAPS_SNAPSHOT | PROTO_CAPS_MESH |
			PROTO_CAPS_TESSELLATE | PROTO_CAPS_TEXTURE | PROTO_CAPS_BLEND |
			PROTO_CAPS_BUFFERS | PROTO_CAPS_PANEL | (env->text ? PROTO_CAPS_TEXT : 0) |
			PROTO_CAPS_SERVER_INFO | PROTO_CAPS_I16,
		.max_message = PROTO_MAX_MESSAGE,
		.max_points = PROTO_MAX_POINTS,
		.max_contours = PROTO_MAX_CONTOURS,
		.max_clients = env->max_clients,
		.max_client_memory = CONN_MAX_MEMORY,
	};

	if (c->hello_done) {
		fail(c, PROTO_HELLO, PROTO_ERR_STATE, "HELLO was already sent");
		return;
	}
	if (h->version != PROTO_VERSION) {
		fail(c, PROTO_HELLO, PROTO_ERR_VERSION,
		     "unsupported protocol version (this daemon speaks 1)");
		return;
	}
	if (layer_init(&c->layer, &g, (*env->next_seq)++) < 0) {
		fail(c, PROTO_HELLO, PROTO_ERR_NO_MEMORY, "no memory for the layer");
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

static int clear_stripe(void *arg, unsigned i, struct raster_ctx *ctx, struct raster_surface *s)
{
	(void)i;
	(void)ctx;
	return raster_clear(s, NULL, *(const uint32_t *)arg);
}

/* CLEAR: a clip of BAND_STRIPE_AREA pixels or more in two stripes of rows, on the worker pool. */
static void do_clear(const struct request_env *env, struct client *c, uint32_t argb)
{
	struct raster_surface *s = &c->layer.draw;
	struct raster_rect r = raster_surface_box(s);
	bool cut = env->stripes &&
		   (uint64_t)(r.x1 - r.x0) * (uint64_t)(r.y1 - r.y0) >= BAND_STRIPE_AREA;
	int err = cut ? stripes_draw(env->stripes, s, r.y0 + (r.y1 - r.y0) / 2, c->draw_left,
				     true, clear_stripe, &argb)
		      : raster_clear(s, NULL, argb);

	if (err < 0) {
		fail_raster(c, PROTO_CLEAR, err);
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
		fail_raster(c, PROTO_LINE, err);
		return;
	}
	request_damage_box(c, min_d(a.x, b.x), min_d(a.y, b.y), max_d(a.x, b.x), max_d(a.y, b.y),
		   raster_style_reach(&c->style));
}

static void do_polyline(const struct request_env *env, struct client *c,
			const struct proto_request *req)
{
	uint32_t n = req->u.polyline.count;
	struct raster_point *p = convert_points(env, req, req->u.polyline.pts, n);
	int err;

	if (!p) {
		fail_points(env, c, PROTO_POLYLINE, n);
		return;
	}
	err = draw_call(env, c, &(struct draw_call){.req = req, .p = p, .style = &c->style});
	if (err < 0) {
		fail_raster(c, PROTO_POLYLINE, err);
		return;
	}
	damage_points(c, p, n, raster_style_reach(&c->style));
}

/*
 * An int16 POLYGON of at most this many points is drawn from the message:
 * a contour this small is converted as it is filled, with no scratch. A
 * larger one is converted once, before its stripes, as a float one is:
 * drawn from the message, each of the two stripes would widen it into
 * scratch of its own, twice the conversion's memory and work (called
 * directly, two stripes of a 65,536-point polygon needed 12.5 MiB against
 * 8.5; band_plan, asking 256 bytes a point twice before it cuts a draw in
 * two, keeps the daemon from reaching that).
 */
#define POLYGON16_IN_PLACE 8

/*
 * A small POLYGON of int16 points, drawn from the message
 * (raster_fill_polygon16) and damaged in integers.
 */
static void do_polygon16(const struct request_env *env, struct client *c,
			 const struct proto_request *req)
{
	uint32_t n = req->u.polygon.npoints;
	const struct raster_point16 *p = (const struct raster_point16 *)req->u.polygon.pts;
	int err = draw_call(env, c, &(struct draw_call){.req = req, .p16 = p, .style = &c->style});

	if (err < 0)
		fail_raster(c, PROTO_POLYGON, err);
	else if (n)
		damage_points16(c, req->u.polygon.pts, n, 1);
}

static void do_polygon(const struct request_env *env, struct client *c,
		       const struct proto_request *req)
{
	uint32_t n = req->u.polygon.npoints;
	struct raster_point *p;
	int err;

	if (proto_request_coords(req) == PROTO_COORDS_I16 && n <= POLYGON16_IN_PLACE) {
		do_polygon16(env, c, req);
		return;
	}
	p = convert_points(env, req, req->u.polygon.pts, n);
	if (!p) {
		fail_points(env, c, PROTO_POLYGON, n);
		return;
	}
	err = draw_call(env, c, &(struct draw_call){.req = req, .p = p, .style = &c->style});
	if (err < 0)
		fail_raster(c, PROTO_POLYGON, err);
	else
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
		request_damage_box(c, d->x0, d->y0, d->x1, d->y1, 0);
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

/*
 * The ends' box of int16 SEGMENTS as one damage, when it wastes no more
 * than batch_damage_add lets a union waste over the segments' own boxes
 * (each grown by pad): the box and the boxes' areas from the extent found
 * in decoding (proto_segments16_extent), no end ordered, no union kept per
 * segment. false when it would waste more.
 */
static bool segments16_damage_whole(struct client *c, const struct proto_request *req, double pad)
{
	const struct proto_segments16_extent *e = &req->u.segments.extent;
	const int32_t *box = e->box;
	uint32_t n = req->u.segments.count;
	double area = (double)e->spans + 2 * pad * (double)e->sides + 4 * pad * pad * n;
	double all = ((double)box[2] - box[0] + 2 * pad) * ((double)box[3] - box[1] + 2 * pad);

	if (n == 0 || all > 2 * area + BATCH_DAMAGE_SLACK)
		return n == 0;
	request_damage_box(c, box[0], box[1], box[2], box[3], pad);
	return true;
}

/*
 * SEGMENTS of int16 ends, drawn from the message (raster_draw_lines16: no
 * conversion); damaged as one box when that wastes little, else by
 * batch_damage_add as the float path's.
 */
static void do_segments16(const struct request_env *env, struct client *c,
			  const struct proto_request *req)
{
	uint32_t n = req->u.segments.count;
	const struct raster_point16 *p = (const struct raster_point16 *)req->u.segments.pts;
	double pad = raster_style_reach(&c->style);
	struct batch_damage d = batch_damage_none;
	int err;

	_Static_assert(sizeof(struct raster_point16) == sizeof(struct proto_point16), "int16");
	err = draw_call(env, c, &(struct draw_call){.req = req, .p16 = p, .style = &c->style});
	if (err < 0)
		/* what was drawn before the failure is damaged below */
		fail_raster(c, PROTO_SEGMENTS, err);
	if (segments16_damage_whole(c, req, pad))
		return;
	for (uint32_t i = 0; i < n; i++, p += 2) {
		bool sx = p[0].x < p[1].x, sy = p[0].y < p[1].y;
		int x0 = sx ? p[0].x : p[1].x, x1 = sx ? p[1].x : p[0].x;
		int y0 = sy ? p[0].y : p[1].y, y1 = sy ? p[1].y : p[0].y;

		batch_damage_add(c, &d, x0 - pad, y0 - pad, x1 + pad, y1 + pad);
	}
	batch_damage_flush(c, &d);
}

static void do_segments(const struct request_env *env, struct client *c,
			const struct proto_request *req)
{
	uint32_t n = req->u.segments.count;
	struct raster_point *p;
	double pad = raster_style_reach(&c->style);
	struct batch_damage d = batch_damage_none;
	int err;

	if (proto_request_coords(req) == PROTO_COORDS_I16) {
		do_segments16(env, c, req);
		return;
	}
	p = convert_points(env, req, req->u.segments.pts, 2 * (size_t)n);
	if (!p) {
		fail_points(env, c, PROTO_SEGMENTS, 2 * (size_t)n);
		return;
	}
	err = draw_call(env, c, &(struct draw_call){.req = req, .p = p, .style = &c->style});
	if (err < 0)
		/* what was drawn before the failure is damaged below */
		fail_raster(c, PROTO_SEGMENTS, err);
	for (uint32_t i = 0; i < n; i++, p += 2)
		batch_damage_add(c, &d, min_d(p[0].x, p[1].x) - pad, min_d(p[0].y, p[1].y) - pad,
				 max_d(p[0].x, p[1].x) + pad, max_d(p[0].y, p[1].y) + pad);
	batch_damage_flush(c, &d);
}

/*
 * The damage of POLYGONS' first drawn polygons of int16 points, each
 * boxed in integers from the message (the boxes of the points converted,
 * the same numbers), joined as batch_damage_add joins them.
 */
static void polygons16_damage(struct client *c, const struct proto_request *req, uint32_t drawn)
{
	const struct proto_point16 *q = (const struct proto_point16 *)req->u.polygon.pts;
	const uint32_t *counts = req->u.polygon.counts;
	struct batch_damage d = batch_damage_none;
	int32_t b[4];

	for (uint32_t i = 0; i < drawn; q += counts[i++]) {
		if (!counts[i])
			continue;
		proto_points16_box(q, counts[i], b);
		batch_damage_add(c, &d, b[0] - 1, b[1] - 1, b[2] + 1, b[3] + 1);
	}
	batch_damage_flush(c, &d);
}

/* The most polygons of call some stripe drew before a failure (all when none failed). */
static uint32_t polygons_drawn(const struct draw_call *call)
{
	uint32_t drawn = 0;

	for (unsigned i = 0; i < BAND_STRIPES; i++)
		drawn = call->drawn[i] > drawn ? call->drawn[i] : drawn;
	return drawn;
}

/* POLYGONS of int16 points, drawn from the message (raster_fill_polygons16). */
static void do_polygons16(const struct request_env *env, struct client *c,
			  const struct proto_request *req)
{
	struct draw_call call = {.req = req,
				 .p16 = (const struct raster_point16 *)req->u.polygon.pts,
				 .style = &c->style};
	int err = draw_call(env, c, &call);

	if (err < 0)
		fail_raster(c, PROTO_POLYGONS, err);
	/* the polygons some stripe drew before a failure are damaged */
	polygons16_damage(c, req, polygons_drawn(&call));
}

static void do_polygons(const struct request_env *env, struct client *c,
			const struct proto_request *req)
{
	const uint32_t *counts = req->u.polygon.counts;
	struct raster_point *p;
	struct draw_call call;
	struct batch_damage d = batch_damage_none;
	uint32_t drawn;
	double box[4];
	int err;

	if (proto_request_coords(req) == PROTO_COORDS_I16) {
		do_polygons16(env, c, req);
		return;
	}
	p = convert_points(env, req, req->u.polygon.pts, req->u.polygon.npoints);
	if (!p) {
		fail_points(env, c, PROTO_POLYGONS, req->u.polygon.npoints);
		return;
	}
	call = (struct draw_call){.req = req, .p = p, .style = &c->style};
	err = draw_call(env, c, &call);
	if (err < 0)
		fail_raster(c, PROTO_POLYGONS, err);
	/* the polygons some stripe drew before a failure are damaged */
	drawn = polygons_drawn(&call);
	for (uint32_t i = 0; i < drawn; p += counts[i++]) {
		if (points_box(p, counts[i], box))
			batch_damage_add(c, &d, box[0] - 1, box[1] - 1, box[2] + 1, box[3] + 1);
	}
	batch_damage_flush(c, &d);
}

static void do_rect(const struct request_env *env, struct client *c, const struct proto_rect64 *q)
{
	int err = raster_fill_rect(env->raster, &c->layer.draw, q->x, q->y, q->w, q->h, &c->style);

	if (err < 0) {
		fail_raster(c, PROTO_RECT, err);
		return;
	}
	request_damage_box(c, q->x, q->y, q->x + q->w, q->y + q->h, 1);
}

_Static_assert(PROTO_VERTEX_COLOR == RASTER_VERTEX_COLOR && PROTO_VERTEX_Z == RASTER_VERTEX_Z &&
		       PROTO_VERTEX_W == RASTER_VERTEX_W && PROTO_VERTEX_UV == RASTER_VERTEX_UV,
	       "vertex attributes");
_Static_assert((int)PROTO_TOPO_LIST == (int)RASTER_TRIANGLES &&
		       (int)PROTO_TOPO_STRIP == (int)RASTER_TRIANGLE_STRIP &&
		       (int)PROTO_TOPO_FAN == (int)RASTER_TRIANGLE_FAN,
	       "topologies");

/* Scratch bytes of a converted mesh: its vertices, then its indices. */
static size_t mesh_bytes(uint32_t nvertices, uint32_t nindices)
{
	return (size_t)nvertices * sizeof(struct raster_vertex) + (size_t)nindices * 4;
}

/*
 * The request's mesh as the rasterizer takes it, its vertices and indices
 * converted into the room the rasterizer's context keeps for its caller
 * (raster_ctx_room, untouched by drawing calls): false when it could not grow.
 */
static bool convert_mesh(const struct request_env *env, const struct proto_request *req,
			 const struct raster_sampler *sampler, struct raster_mesh *m)
{
	const struct proto_mesh *pm = &req->u.mesh.m;
	size_t bytes = mesh_bytes(pm->nvertices, pm->nindices);
	struct raster_vertex *v = raster_ctx_room(env->raster, bytes);
	uint32_t *idx = v ? (uint32_t *)(v + pm->nvertices) : NULL;

	if (!v)
		return false;
	for (uint32_t i = 0; i < pm->nvertices; i++) {
		struct proto_vertex64 q = proto_vertex_get(req, i);

		v[i] = (struct raster_vertex){q.x, q.y, q.z, q.w, q.u, q.v, q.color};
	}
	for (uint32_t i = 0; i < pm->nindices; i++)
		idx[i] = proto_index_get(req, i);
	*m = (struct raster_mesh){v,
				  pm->nvertices,
				  pm->attrs,
				  pm->nindices ? idx : NULL,
				  pm->nindices ? pm->nindices : pm->nvertices,
				  (enum raster_topology)pm->topology,
				  sampler};
	return true;
}

static void do_mesh(const struct request_env *env, struct client *c,
		    const struct proto_request *req, const struct raster_sampler *sampler)
{
	struct depth_state *ds = &c->depth;
	struct raster_mesh m;
	double box[4] = NO_BOX;
	int err;

	if (!convert_mesh(env, req, sampler, &m)) {
		fail_convert(env, c, PROTO_MESH,
			     mesh_bytes(req->u.mesh.m.nvertices, req->u.mesh.m.nindices));
		return;
	}
	err = draw_call(env, c,
			&(struct draw_call){.req = req,
					    .style = &c->style,
					    .mesh = &m,
					    .depth = ds->enabled ? &c->layer.buffers.depth : NULL,
					    .test = &ds->test});
	if (err < 0) {
		fail_raster(c, PROTO_MESH, err);
		return;
	}
	for (uint32_t i = 0; i < m.nvertices; i++)
		box_grow(box, m.vertices[i].x, m.vertices[i].y);
	if (m.nvertices)
		request_damage_box(c, box[0], box[1], box[2], box[3], 1);
}

/* IMAGE: the texture into the quad; its damage the quad's box. */
static void do_image(const struct request_env *env, struct client *c,
		     const struct proto_request *req, const struct raster_sampler *sampler)
{
	struct raster_point q[4];
	double box[4];
	int err;

	for (int i = 0; i < 4; i++)
		q[i] = (struct raster_point){req->u.image.q[i].x, req->u.image.q[i].y};
	err = draw_call(env, c,
			&(struct draw_call){.req = req, .p = q, .style = &c->style, .sampler = sampler});
	if (err == -EINVAL) {
		/* proto checked every number: what is left to refuse is the quad's shape */
		fail(c, PROTO_IMAGE, PROTO_ERR_BAD_VALUE, "quad not convex");
		return;
	}
	if (err < 0) {
		fail_raster(c, PROTO_IMAGE, err);
		return;
	}
	points_box(q, 4, box);
	request_damage_box(c, box[0], box[1], box[2], box[3], 0);
}

/*
 * MOTION's damage: at any time of the shutter each point lies within the
 * larger scale times its distance from the pivot of the pivot moved by
 * the pose's translation, which goes straight from one pose's to the
 * other's.
 */
static void damage_motion(struct client *c, const struct raster_point *p, size_t n,
			  const struct raster_motion *m)
{
	double r = 0, reach;

	for (size_t i = 0; i < n; i++)
		r = max_d(r, hypot(p[i].x - m->pivot.x, p[i].y - m->pivot.y));
	reach = r * max_d(m->from.scale, m->to.scale) + 1;
	if (n)
		request_damage_box(c, m->pivot.x + min_d(m->from.tx, m->to.tx),
			   m->pivot.y + min_d(m->from.ty, m->to.ty),
			   m->pivot.x + max_d(m->from.tx, m->to.tx),
			   m->pivot.y + max_d(m->from.ty, m->to.ty), reach);
}

_Static_assert((int)PROTO_TIME_REGULAR == (int)RASTER_TIME_REGULAR &&
		       (int)PROTO_TIME_STOCHASTIC == (int)RASTER_TIME_STOCHASTIC &&
		       (int)PROTO_TIME_COUNT == (int)RASTER_TIME_COUNT &&
		       PROTO_MAX_TIME_SAMPLES == RASTER_MAX_TIME_SAMPLES,
	       "time samples");

static struct raster_pose pose_of(const struct proto_pose *p)
{
	return (struct raster_pose){p->tx, p->ty, p->angle, p->scale};
}

/* MOTION: the polygon's coverage averaged over the shutter, in the current style. */
static void do_motion(const struct request_env *env, struct client *c,
		      const struct proto_request *req)
{
	const struct proto_motion *pm = &req->u.motion.m;
	const struct proto_runs *poly = &req->u.motion.poly;
	struct raster_point *p = convert_points(env, req, poly->pts, poly->npoints);
	struct raster_motion m = {{pm->pivot_x, pm->pivot_y},
				  pose_of(&pm->from),
				  pose_of(&pm->to),
				  pm->samples,
				  (enum raster_time)pm->time,
				  pm->seed};
	int err;

	if (!p) {
		fail_points(env, c, PROTO_MOTION, poly->npoints);
		return;
	}
	err = draw_call(env, c,
			&(struct draw_call){.req = req, .p = p, .style = &c->style, .motion = &m});
	if (err < 0) {
		fail_raster(c, PROTO_MOTION, err);
		return;
	}
	damage_motion(c, p, poly->npoints, &m);
}

_Static_assert((int)PROTO_FLOOD_SEED == (int)RASTER_FLOOD_SEED &&
		       (int)PROTO_FLOOD_BOUNDARY == (int)RASTER_FLOOD_BOUNDARY &&
		       (int)PROTO_FLOOD_MODE_COUNT == (int)RASTER_FLOOD_MODE_COUNT,
	       "flood modes");

/*
 * FLOOD: the region from the seed, in the current colour and blend; its
 * damage the clip when it filled any pixel (its runs are the
 * rasterizer's).
 */
static void do_flood(const struct request_env *env, struct client *c, const struct proto_flood *f)
{
	struct raster_flood fl = {f->x,		  f->y,		  (enum raster_flood_mode)f->mode,
				  f->connectivity, f->boundary, f->tolerance};
	uint64_t filled = 0;
	int err = raster_flood_fill(env->raster, &c->layer.draw, &fl, &c->style, &filled);

	if (err == -E2BIG) {
		fail(c, PROTO_FLOOD, PROTO_ERR_LIMIT, "flood fill over the per-client memory limit");
		return;
	}
	if (err < 0) {
		fail_raster(c, PROTO_FLOOD, err);
		return;
	}
	if (filled)
		damage_rect(c, raster_surface_box(&c->layer.draw));
}

static void do_clear_depth(struct client *c, float z)
{
	struct raster_rect r = raster_surface_box(&c->layer.draw);
	int err = raster_depth_clear(&c->layer.buffers.depth, &r, z);

	if (err < 0)
		fail(c, PROTO_CLEAR_DEPTH, PROTO_ERR_BAD_VALUE,
		     "the rasterizer rejected the value");
}

/* The tessellation's triangles, in events of at most PROTO_MAX_MESSAGE. */
#define TRIANGLES_PER_EVENT                                                                        \
	((PROTO_MAX_MESSAGE - sizeof(struct proto_header) - sizeof(struct proto_triangles)) /      \
	 sizeof(struct raster_triangle))

_Static_assert(sizeof(struct raster_triangle) == 6 * sizeof(double),
	       "a triangle is sent as its six coordinates");

/* Bytes the TRIANGLES events of n triangles take in the event queue. */
static size_t triangles_bytes(size_t n)
{
	size_t events = n ? (n + TRIANGLES_PER_EVENT - 1) / TRIANGLES_PER_EVENT : 1;

	return events * (sizeof(struct proto_header) + sizeof(struct proto_triangles)) +
	       n * sizeof(struct raster_triangle);
}

/*
 * TESSELLATE: the polygon's triangles under the current fill rule, all
 * queued at once. A tessellation whose events (with room for an ERROR
 * after them) do not fit in the event queue now is refused.
 */
static void do_tessellate(const struct request_env *env, struct client *c,
			  const struct proto_request *req)
{
	uint32_t n = req->u.polygon.npoints;
	struct raster_point *p = convert_points(env, req, req->u.polygon.pts, n);
	const struct raster_triangle *t;
	size_t count, sent = 0;
	int err;

	if (!p) {
		fail_points(env, c, PROTO_TESSELLATE, n);
		return;
	}
	err = raster_tessellate(env->raster, p, req->u.polygon.counts, req->u.polygon.ncontours,
				c->style.rule, &t, &count);
	if (err < 0) {
		fail_raster(c, PROTO_TESSELLATE, err);
		return;
	}
	if (c->conn->out_len + triangles_bytes(count) + CONN_ERROR_MAX > CONN_OUT_MAX) {
		fail(c, PROTO_TESSELLATE, PROTO_ERR_LIMIT,
		     "too many triangles for the event queue (256 KiB)");
		return;
	}
	do {
		size_t k = count - sent < TRIANGLES_PER_EVENT ? count - sent : TRIANGLES_PER_EVENT;
		struct proto_triangles e = {c->requests, (uint32_t)k, (uint32_t)count, 0};

		conn_send(c->conn, PROTO_TRIANGLES, sent + k == count ? PROTO_TRIANGLES_LAST : 0,
			  &e, sizeof(e), t + sent, k * sizeof(*t));
		sent += k;
	} while (sent < count);
}

static void do_set_layer(const struct request_env *env, struct client *c,
			 const struct proto_set_layer *l)
{
	const struct backend_desc *d = env->desc;
	struct layer_geom g = {l->x, l->y,	l->w ? l->w : d->width, l->h ? l->h : d->height,
			       l->z, l->visible};

	if (g.w > RASTER_MAX_DIM || g.h > RASTER_MAX_DIM) {
		fail(c, PROTO_SET_LAYER, PROTO_ERR_LIMIT,
		     "layer side over the rasterizer's maximum");
		return;
	}
	if (conn_memory(layer_memory(&c->layer, g.w, g.h) + textures_bytes(&c->textures)) >
	    CONN_MAX_MEMORY) {
		fail(c, PROTO_SET_LAYER, PROTO_ERR_LIMIT, "layer over the per-client memory limit");
		return;
	}
	if (l->x < -LAYER_MAX_OFFSET || l->x > LAYER_MAX_OFFSET || l->y < -LAYER_MAX_OFFSET ||
	    l->y > LAYER_MAX_OFFSET) {
		fail(c, PROTO_SET_LAYER, PROTO_ERR_BAD_VALUE,
		     "layer offset too far off the output");
		return;
	}
	if (layer_set_geometry(&c->layer, &g) < 0) {
		fail(c, PROTO_SET_LAYER, PROTO_ERR_NO_MEMORY, "no memory for the layer");
		return;
	}
}

static void do_present(const struct request_env *env, struct client *c)
{
	struct damage out = {0};

	if (layer_present(&c->layer, &out) < 0) {
		fail(c, PROTO_PRESENT, PROTO_ERR_NO_MEMORY, "no memory to publish the layer");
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
	uint64_t held = session_memory(c);

	if (raster_rect_empty(r)) {
		fail(c, PROTO_SNAPSHOT, PROTO_ERR_BAD_VALUE,
		     "snapshot rectangle outside the output");
		return;
	}
	if (held + snapshot_bytes(r) > CONN_MAX_MEMORY) {
		fail(c, PROTO_SNAPSHOT, PROTO_ERR_LIMIT,
		     "snapshot over the per-client memory limit");
		return;
	}
	if (snapshot_take(&c->snapshot, env->comp, r) < 0)
		fail(c, PROTO_SNAPSHOT, PROTO_ERR_NO_MEMORY, "no memory for the snapshot");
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
SAME_ENUM(METHOD_SCANLINE);
SAME_ENUM(METHOD_TESSELLATE);
SAME_ENUM(METHOD_COUNT);
SAME_ENUM(DEPTH_NEVER);
SAME_ENUM(DEPTH_LESS);
SAME_ENUM(DEPTH_LEQUAL);
SAME_ENUM(DEPTH_EQUAL);
SAME_ENUM(DEPTH_GREATER);
SAME_ENUM(DEPTH_GEQUAL);
SAME_ENUM(DEPTH_NOTEQUAL);
SAME_ENUM(DEPTH_ALWAYS);
SAME_ENUM(DEPTH_FUNC_COUNT);
SAME_ENUM(FILTER_NEAREST);
SAME_ENUM(FILTER_BILINEAR);
SAME_ENUM(FILTER_TRILINEAR);
SAME_ENUM(FILTER_COUNT);
SAME_ENUM(WRAP_CLAMP);
SAME_ENUM(WRAP_REPEAT);
SAME_ENUM(WRAP_MIRROR);
SAME_ENUM(WRAP_COUNT);
SAME_ENUM(BLEND_SRC_OVER);
SAME_ENUM(BLEND_SRC);
SAME_ENUM(BLEND_ADD);
SAME_ENUM(BLEND_MULTIPLY);
SAME_ENUM(BLEND_SCREEN);
SAME_ENUM(BLEND_DST_OUT);
SAME_ENUM(BLEND_COUNT);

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
	case PROTO_SET_FILL_METHOD:
		st->method = (enum raster_fill_method)req->u.set_fill_method.method;
		return true;
	case PROTO_SET_DEPTH:
		c->depth = (struct depth_state){req->u.set_depth.enable != 0,
						{(enum raster_depth_func)req->u.set_depth.func,
						 req->u.set_depth.write != 0}};
		return true;
	case PROTO_SET_TEXTURE:
		c->binding = (struct texture_binding){
			req->u.set_texture.id,
			{NULL, (enum raster_filter)req->u.set_texture.filter,
			 (enum raster_wrap)req->u.set_texture.wrap_u,
			 (enum raster_wrap)req->u.set_texture.wrap_v}};
		return true;
	case PROTO_SET_BLEND:
		st->blend = (enum raster_blend)req->u.set_blend.op;
		return true;
	default:
		return false;
	}
}

/* Requests that read or write the drawing surface's pixels; draws: request_draws(opcode). */
static bool writes_pixels(uint16_t opcode, bool draws)
{
	return opcode == PROTO_CLEAR || opcode == PROTO_ACCUM || draws;
}

/* Requests that use the rasterizer's scratch. */
static bool uses_scratch(uint16_t opcode, bool draws)
{
	return draws || opcode == PROTO_CLEAR || opcode == PROTO_TESSELLATE;
}

/*
 * Whether a draw in the client's style may leave translucent pixels on an
 * opaque layer: SRC lerps towards a translucent colour or texel, DST_OUT
 * erases; the other operators keep an opaque pixel opaque.
 */
static bool lowers_alpha(const struct client *c, bool draws)
{
	const struct raster_target *t = c->layer.draw.target;

	return draws && !(t && t->no_color) &&
	       (c->style.blend == RASTER_BLEND_SRC || c->style.blend == RASTER_BLEND_DST_OUT);
}

void request_draw_begin(const struct request_env *env, struct client *c,
			const struct proto_request *req, size_t left)
{
	bool draws = request_draws(req->opcode);

	c->draw_left = left;
	if (writes_pixels(req->opcode, draws))
		layer_begin_draw(&c->layer, req->opcode == PROTO_CLEAR);
	if (uses_scratch(req->opcode, draws))
		scratch_limit(env, c, req, left);
	c->layer.draw.target = request_target(c, req->opcode);
	if (lowers_alpha(c, draws))
		layer_note_translucent(&c->layer);
}

void request_draw_end(const struct request_env *env, struct client *c, bool done, size_t held)
{
	size_t now = request_scratch_bytes(env);

	c->layer.draw.target = NULL;
	if (done && now > held && now - held > SCRATCH_KEEP)
		request_scratch_release(env);
}

static void draw(const struct request_env *env, struct client *c, const struct proto_request *req,
		 const struct raster_sampler *sampler)
{
	request_draw_begin(env, c, req, c->draw_left);
	switch (req->opcode) {
	case PROTO_SET_CLIP:
		do_set_clip(c, req);
		break;
	case PROTO_CLEAR:
		do_clear(env, c, req->u.clear.argb);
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
	case PROTO_MESH:
		do_mesh(env, c, req, sampler);
		break;
	case PROTO_IMAGE:
		do_image(env, c, req, sampler);
		break;
	case PROTO_MOTION:
		do_motion(env, c, req);
		break;
	case PROTO_FLOOD:
		do_flood(env, c, &req->u.flood);
		break;
	case PROTO_CLEAR_STENCIL:
	case PROTO_CLEAR_MASK:
		request_clear_buffer(c, req);
		break;
	case PROTO_ACCUM:
		request_accum(c, &req->u.accum);
		break;
	case PROTO_CLEAR_DEPTH:
		do_clear_depth(c, req->u.clear_depth.z);
		break;
	case PROTO_FREE_BUFFERS:
		buffers_free(&c->layer.buffers, req->u.free_buffers.buffers);
		break;
	case PROTO_TESSELLATE:
		do_tessellate(env, c, req);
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
		fail(c, req->opcode, PROTO_ERR_BAD_OPCODE, "request not handled by this daemon");
		break;
	}
	c->layer.draw.target = NULL;
}

/*
 * The texture req samples (IMAGE's, or for a MESH whose vertices carry UV
 * the one SET_TEXTURE bound), in *smp with how: NULL when there is no
 * texture of that id; *id is 0 when it samples none.
 */
static struct texture *draw_texture(const struct client *c, const struct proto_request *req,
				    struct raster_sampler *smp, uint32_t *id)
{
	struct texture *t;

	*id = 0;
	*smp = c->binding.sampler;
	if (req->opcode == PROTO_IMAGE) {
		*id = req->u.image.i.id;
		*smp = (struct raster_sampler){NULL, (enum raster_filter)req->u.image.i.filter,
					       RASTER_WRAP_CLAMP, RASTER_WRAP_CLAMP};
	} else if (req->opcode == PROTO_MESH && (req->u.mesh.m.attrs & PROTO_VERTEX_UV)) {
		*id = c->binding.id;
	}
	t = *id ? textures_find(&c->textures, *id) : NULL;
	smp->texture = t ? &t->tex : NULL;
	return t;
}

/*
 * Texture id, t, that a draw samples with smp exists, and the mip levels a
 * trilinear filter needs are allocated (c->brought: t, when that was now)
 * and built, or are being built: *wait, the draw waits for them (c->busy).
 * False when refused (answered).
 */
static bool texture_ready(struct client *c, uint16_t opcode, uint32_t id, struct texture *t,
			  const struct raster_sampler *smp, bool *wait)
{
	char text[64];
	uint64_t need;

	*wait = false;
	if (id && !t) {
		snprintf(text, sizeof(text), "texture %u does not exist", id);
		fail(c, opcode, PROTO_ERR_STATE, text);
		return false;
	}
	if (!t || smp->filter != RASTER_FILTER_TRILINEAR)
		return true;
	need = texture_mipmap_need(t);
	if (need > request_memory_left(c)) {
		fail(c, opcode, PROTO_ERR_LIMIT, "mip levels over the per-client memory limit");
		return false;
	}
	if (texture_mipmaps(t) < 0) {
		fail(c, opcode, PROTO_ERR_NO_MEMORY, "no memory for the mip levels");
		return false;
	}
	if (need)
		c->brought = t;
	if (texture_busy(t, true)) {
		c->busy = t;
		c->busy_levels = true;
		*wait = true;
	}
	return true;
}

/*
 * Before a draw's first band: what it needs exists (texture id, t, and its
 * mip levels; the depth buffer) and its bands are planned, or it waits for
 * its texture's levels (*wait). False when it is refused (answered); a
 * refused draw leaves nothing it brought.
 */
static bool draw_prepare(struct client *c, const struct proto_request *req, uint32_t id,
			 struct texture *t, const struct raster_sampler *smp, bool *wait)
{
	struct layer_buffers *b = &c->layer.buffers;
	uint32_t had = buffers_kinds(b);
	uint64_t had_bytes = buffers_bytes(b);
	bool ready = texture_ready(c, req->opcode, id, t, smp, wait);
	const char *why = "";
	int err = -EINVAL;
	size_t left;

	if (ready && *wait)
		return true;
	left = ready ? request_memory_left(c) : 0;
	if (ready && request_buffers_ready(c, req, left)) {
		/* buffers it uses may have been made (or made again at a new size) just now */
		if (buffers_bytes(b) != had_bytes)
			left = request_memory_left(c);
		/* the cost model prices the target's two steps */
		c->layer.draw.target = request_target(c, req->opcode);
		err = band_plan(&c->band, req, &c->style, t ? smp : NULL, &c->layer.draw, left,
				&why);
		c->layer.draw.target = NULL;
		c->draw_left = left;
		if (err == -E2BIG)
			fail(c, req->opcode, PROTO_ERR_LIMIT, why);
		else if (err < 0)
			fail(c, req->opcode, PROTO_ERR_NO_MEMORY, "no memory to plan the draw");
	}
	if (err < 0)
		buffers_free(b, buffers_kinds(b) & ~had);
	if (err < 0 && c->brought)
		texture_free_mipmaps(c->brought);
	c->brought = NULL;
	return err == 0;
}

/* One band of a long draw (band.h), or all of a short one: true when it is done. */
static bool draw_band(const struct request_env *env, struct client *c,
		      const struct proto_request *req)
{
	struct raster_surface *s = &c->layer.draw;
	struct raster_sampler smp;
	uint32_t id;
	struct texture *t = draw_texture(c, req, &smp, &id);
	const struct raster_sampler *sampler = t ? &smp : NULL;
	struct raster_rect clip;
	uint64_t t0, took;
	bool wait;

	if (!band_active(&c->band)) {
		if (!draw_prepare(c, req, id, t, &smp, &wait))
			return true;
		if (wait)
			return false;
		if (!band_active(&c->band)) {
			/*
			 * Its time counts against the turn: the batch ends past the
			 * budget. The turn's work is at least the wall time since its
			 * first draw began, with the work charged before (what came
			 * between, decoding, state and the work charged on its own, is
			 * this client's too, and counted once): by the coarse clock, a
			 * tick at most short, one cheap read a draw.
			 */
			size_t held = request_scratch_bytes(env);

			if (!c->turn_start)
				c->turn_start = clock_coarse_ns() - c->turn_work;
			draw(env, c, req, sampler);
			took = clock_coarse_ns() - c->turn_start;
			c->turn_work = took > c->turn_work ? took : c->turn_work;
			request_draw_end(env, c, true, held);
			return true;
		}
		c->band.spent_ns = 0;
	}
	clip = s->clip;
	s->clip = band_next(&c->band);
	/* the other threads' time since (draws at once, CLEAR) is not this band's */
	if (env->stripes)
		stripes_take_others_ns(env->stripes);
	t0 = clock_cpu_ns();
	draw(env, c, req, sampler);
	/* every thread's CPU time: the same whatever the threads, as the bands must be */
	took = clock_cpu_ns() - t0 + (env->stripes ? stripes_take_others_ns(env->stripes) : 0);
	c->band.spent_ns += took;
	c->turn_start = 0; /* a band is no draw at once's time */
	band_took(&c->band, took);
	s->clip = clip;
	/* what the cost model missed is stopped here: the rows drawn stay, the rest is not */
	if (band_active(&c->band) && c->band.spent_ns > env->max_draw_ns)
		fail(c, req->opcode, PROTO_ERR_LIMIT,
		     "draw stopped part way: over its CPU time (--max-draw-ms)");
	if (band_active(&c->band))
		return false;
	request_scratch_release(env);
	return true;
}

/* text (NULL: "") cut to PROTO_MAX_INFO_TEXT bytes at dst: its length there. */
static uint32_t info_text(char *dst, const char *text)
{
	size_t len = text ? strlen(text) : 0;

	len = len < PROTO_MAX_INFO_TEXT ? len : PROTO_MAX_INFO_TEXT;
	memcpy(dst, text ? text : "", len);
	return (uint32_t)len;
}

/* SERVER_INFO: the daemon's version, its backend's spec and the backends built in. */
static void send_server_info(const struct request_env *env, struct client *c, uint32_t token)
{
	char texts[3 * PROTO_MAX_INFO_TEXT];
	struct proto_server_info_data d = {.token = token};

	d.version_len = info_text(texts, env->version);
	d.backend_len = info_text(texts + d.version_len, env->backend);
	d.backends_len = info_text(texts + d.version_len + d.backend_len, env->backends);
	conn_send(c->conn, PROTO_SERVER_INFO_DATA, 0, &d, sizeof(d), texts,
		  (size_t)d.version_len + d.backend_len + d.backends_len);
}

bool request_dispatch(const struct request_env *env, struct client *c,
		      const struct proto_request *req)
{
	if (req->opcode == PROTO_HELLO) {
		do_hello(env, c, &req->u.hello);
		return true;
	}
	if (!c->hello_done) {
		fail(c, req->opcode, PROTO_ERR_STATE, "the first request must be HELLO");
		return true;
	}
	if (req->opcode == PROTO_SYNC) {
		conn_send(c->conn, PROTO_SYNC_DONE, 0, &req->u.sync, sizeof(req->u.sync), NULL, 0);
		return true;
	}
	if (req->opcode == PROTO_SERVER_INFO) {
		send_server_info(env, c, req->u.server_info.token);
		return true;
	}
	if (req->opcode == PROTO_TEXT)
		return request_text_draw(env, c, req);
	/* no handler of state, buffers, textures, the panel or fonts takes a draw */
	if (request_draws(req->opcode))
		return draw_band(env, c, req);
	return set_state(c, req) || request_buffers_state(c, req) || request_texture(c, req) ||
	       request_panel(env, c, req) || request_text(env, c, req) || draw_band(env, c, req);
}
