// SPDX-License-Identifier: MIT
/*
 * The layer's buffers beside depth: the stencil and mask states and
 * their clears, colour writes, accumulation, and the two drawing calls
 * that came with them (a polygon in motion, a flood fill); and rd_stats,
 * a round trip that reports the memory all of them hold.
 */
#include <errno.h>
#include <string.h>

#include "client.h"

_Static_assert((int)RD_STENCIL_ALWAYS == (int)PROTO_DEPTH_ALWAYS, "stencil functions");
_Static_assert((int)RD_STENCIL_INVERT == (int)PROTO_STENCIL_INVERT, "stencil operations");
_Static_assert((int)RD_MASK_SUBTRACT == (int)PROTO_MASK_SUBTRACT, "mask operations");
_Static_assert((int)RD_ACCUM_RETURN == (int)PROTO_ACCUM_RETURN, "accumulation operations");
_Static_assert((int)RD_TIME_STOCHASTIC == (int)PROTO_TIME_STOCHASTIC, "time samples");
_Static_assert((int)RD_FLOOD_BOUNDARY == (int)PROTO_FLOOD_BOUNDARY, "flood modes");
_Static_assert(RD_BUFFER_DEPTH == PROTO_BUFFER_DEPTH && RD_BUFFER_STENCIL == PROTO_BUFFER_STENCIL &&
		       RD_BUFFER_MASK == PROTO_BUFFER_MASK &&
		       RD_BUFFER_ACCUM == PROTO_BUFFER_ACCUM && RD_BUFFER_ALL == PROTO_BUFFER_ALL,
	       "buffers");
_Static_assert(RD_CAPS_BUFFERS == PROTO_CAPS_BUFFERS, "caps");
_Static_assert(sizeof(struct rd_pose) == sizeof(struct proto_pose), "poses");

int rd_set_stencil(struct rd_conn *c, bool enable, enum rd_stencil_func func, uint8_t ref,
		   uint8_t mask, enum rd_stencil_op op_fail, enum rd_stencil_op op_pass,
		   uint8_t write_mask)
{
	struct proto_set_stencil m = {
		.enable = enable,
		.func = (uint32_t)func,
		.ref = ref,
		.mask = mask,
		.write_mask = write_mask,
		.op_fail = (uint8_t)op_fail,
		.op_pass = (uint8_t)op_pass,
	};

	/* a byte on the wire: a larger op would wrap into a valid one */
	if ((unsigned)op_fail > RD_STENCIL_INVERT || (unsigned)op_pass > RD_STENCIL_INVERT)
		return -EINVAL;
	return conn_queue(c, PROTO_SET_STENCIL, 0, &m, sizeof(m), NULL, 0);
}

int rd_clear_stencil(struct rd_conn *c, uint8_t v)
{
	struct proto_clear_stencil m = {v};

	return conn_queue(c, PROTO_CLEAR_STENCIL, 0, &m, sizeof(m), NULL, 0);
}

int rd_set_mask(struct rd_conn *c, bool use, bool write, enum rd_mask_op op)
{
	struct proto_set_mask m = {use, write, (uint32_t)op};

	return conn_queue(c, PROTO_SET_MASK, 0, &m, sizeof(m), NULL, 0);
}

int rd_clear_mask(struct rd_conn *c, uint8_t v)
{
	struct proto_clear_mask m = {v};

	return conn_queue(c, PROTO_CLEAR_MASK, 0, &m, sizeof(m), NULL, 0);
}

int rd_set_color_write(struct rd_conn *c, bool enable)
{
	struct proto_set_color_write m = {enable};

	return conn_queue(c, PROTO_SET_COLOR_WRITE, 0, &m, sizeof(m), NULL, 0);
}

int rd_accum(struct rd_conn *c, enum rd_accum_op op, float value)
{
	struct proto_accum m = {(uint32_t)op, value};

	return conn_queue(c, PROTO_ACCUM, 0, &m, sizeof(m), NULL, 0);
}

static struct proto_pose pose(const struct rd_pose *p)
{
	return (struct proto_pose){p->tx, p->ty, p->angle, p->scale};
}

int rd_motion(struct rd_conn *c, const struct rd_dpoint *pts, const uint32_t *counts,
	      uint32_t ncontours, const struct rd_motion *m)
{
	struct proto_motion h;

	if (!m)
		return -EINVAL;
	h = (struct proto_motion){
		.samples = m->samples,
		.time = (uint32_t)m->time,
		.seed = m->seed,
		.ncontours = ncontours,
		.pivot_x = m->pivot.x,
		.pivot_y = m->pivot.y,
		.from = pose(&m->from),
		.to = pose(&m->to),
	};
	return draw_queue_runs(c, PROTO_MOTION, &h, sizeof(h), pts, counts, ncontours, true);
}

int rd_flood(struct rd_conn *c, int32_t x, int32_t y, enum rd_flood_mode mode,
	     uint32_t connectivity, uint32_t boundary, uint32_t tolerance)
{
	struct proto_flood m = {x, y, (uint32_t)mode, connectivity, boundary, tolerance};

	return conn_queue(c, PROTO_FLOOD, 0, &m, sizeof(m), NULL, 0);
}

/* The answer awaited by rd_stats. */
struct stats_reply {
	struct conn_reply reply; /* first: take_stats() gets the target from it */
	struct rd_stats *out;
};

/* One STATS_DATA answers, and it carries the request's number as its token. */
static int take_stats(struct conn_reply *r, const struct proto_event *ev)
{
	const struct proto_stats_data *d = &ev->u.stats;
	struct stats_reply *s = (struct stats_reply *)r;

	if (d->token != r->request)
		return -EPROTO;
	*s->out = (struct rd_stats){
		.width = d->width,
		.height = d->height,
		.textures = d->textures,
		.pixels = d->pixels,
		.depth = d->depth,
		.stencil = d->stencil,
		.mask = d->mask,
		.accum = d->accum,
		.texture_bytes = d->texture_bytes,
		.total = d->total,
		.limit = d->limit,
	};
	r->result = 0;
	return 0;
}

int rd_stats(struct rd_conn *c, struct rd_stats *out)
{
	struct stats_reply s = {.out = out};
	struct proto_stats m = {c->requests + 1};
	int ret;

	if (!out)
		return -EINVAL;
	*out = (struct rd_stats){0};
	if (c->fatal)
		return c->fatal;
	ret = conn_queue(c, PROTO_STATS, 0, &m, sizeof(m), NULL, 0);
	if (ret < 0)
		return ret;
	s.reply = (struct conn_reply){.opcode = PROTO_STATS_DATA, .take = take_stats};
	ret = events_await(c, &s.reply);
	if (ret < 0)
		*out = (struct rd_stats){0};
	return ret;
}
