/* SPDX-License-Identifier: MIT */
/*
 * The layer's extra buffers as requests see them: which of them a request
 * uses, their allocation at first use against the client's memory limit,
 * the target a draw is given while the stencil test, the mask or colour
 * writes off are in force; the requests that set that state (SET_STENCIL,
 * SET_MASK, SET_COLOR_WRITE), those that write the buffers alone
 * (CLEAR_STENCIL, CLEAR_MASK, ACCUM), and STATS. What proto checked (enums,
 * booleans, values) is not checked again.
 */
#include <stdio.h>

#include "request.h"

_Static_assert((int)PROTO_STENCIL_KEEP == (int)RASTER_STENCIL_KEEP &&
		       (int)PROTO_STENCIL_INVERT == (int)RASTER_STENCIL_INVERT &&
		       (int)PROTO_STENCIL_OP_COUNT == (int)RASTER_STENCIL_OP_COUNT,
	       "stencil operations");
_Static_assert((int)PROTO_DEPTH_FUNC_COUNT == (int)RASTER_STENCIL_FUNC_COUNT &&
		       (int)PROTO_DEPTH_LESS == (int)RASTER_STENCIL_LESS &&
		       (int)PROTO_DEPTH_ALWAYS == (int)RASTER_STENCIL_ALWAYS,
	       "stencil functions are the depth functions' numbers");
_Static_assert((int)PROTO_MASK_REPLACE == (int)RASTER_MASK_REPLACE &&
		       (int)PROTO_MASK_SUBTRACT == (int)RASTER_MASK_SUBTRACT &&
		       (int)PROTO_MASK_OP_COUNT == (int)RASTER_MASK_OP_COUNT,
	       "mask operations");
_Static_assert((int)PROTO_ACCUM_LOAD == (int)RASTER_ACCUM_LOAD &&
		       (int)PROTO_ACCUM_RETURN == (int)RASTER_ACCUM_RETURN &&
		       (int)PROTO_ACCUM_OP_COUNT == (int)RASTER_ACCUM_OP_COUNT,
	       "accumulation operations");

/* The opcodes that draw, one bit each: asked several times a request. */
#define DRAWS                                                                                      \
	(1ull << PROTO_LINE | 1ull << PROTO_POLYLINE | 1ull << PROTO_POLYGON |                     \
	 1ull << PROTO_RECT | 1ull << PROTO_SEGMENTS | 1ull << PROTO_POLYGONS |                    \
	 1ull << PROTO_MESH | 1ull << PROTO_IMAGE | 1ull << PROTO_MOTION | 1ull << PROTO_FLOOD |   \
	 1ull << PROTO_TEXT)
_Static_assert(PROTO_TEXT < 64, "the drawing opcodes are bits of a uint64_t");

bool request_draws(uint16_t opcode)
{
	return opcode < 64 && (DRAWS >> opcode & 1);
}

/* The buffers a draw's target uses (none when no target). */
static uint32_t target_buffers(const struct target_state *t)
{
	return (t->stencil ? PROTO_BUFFER_STENCIL : 0) |
	       (t->mask_use || t->mask_write ? PROTO_BUFFER_MASK : 0);
}

uint32_t request_buffers_used(const struct client *c, const struct proto_request *req)
{
	switch (req->opcode) {
	case PROTO_CLEAR_DEPTH:
		return PROTO_BUFFER_DEPTH;
	case PROTO_CLEAR_STENCIL:
		return PROTO_BUFFER_STENCIL;
	case PROTO_CLEAR_MASK:
		return PROTO_BUFFER_MASK;
	case PROTO_ACCUM:
		return PROTO_BUFFER_ACCUM;
	case PROTO_MESH:
		return target_buffers(&c->target) | (c->depth.enabled ? PROTO_BUFFER_DEPTH : 0);
	default:
		return request_draws(req->opcode) ? target_buffers(&c->target) : 0;
	}
}

bool request_buffers_ready(struct client *c, const struct proto_request *req, uint64_t left)
{
	struct layer_buffers *b = &c->layer.buffers;
	uint32_t w = (uint32_t)c->layer.draw.width, h = (uint32_t)c->layer.draw.height;
	uint32_t used = request_buffers_used(c, req), need;
	uint64_t bytes = 0;
	char text[80];

	if (!used) /* the common draw, with no buffers, looks at none */
		return true;
	need = buffers_missing(b, used, w, h);
	if (!need)
		return true;
	for (uint32_t k = 1; k <= PROTO_BUFFER_ALL; k <<= 1) {
		if (!(need & k))
			continue;
		bytes += buffers_kind_bytes(k, w, h);
		if (bytes > left) {
			snprintf(text, sizeof(text), "%s buffer over the per-client memory limit",
				 buffers_kind_name(k));
			request_refuse(c, req->opcode, PROTO_ERR_LIMIT, text);
			return false;
		}
	}
	if (buffers_alloc(b, need, w, h) < 0) {
		request_refuse(c, req->opcode, PROTO_ERR_NO_MEMORY,
			       "no memory for the layer's buffers");
		return false;
	}
	return true;
}

struct raster_target *request_target(struct client *c, uint16_t opcode)
{
	struct target_state *t = &c->target;
	struct layer_buffers *b = &c->layer.buffers;

	/* the state first: with none on, as is common, the opcode is not looked at */
	if ((!target_buffers(t) && !t->no_color) || !request_draws(opcode))
		return NULL;
	t->target = (struct raster_target){
		.stencil = t->stencil ? &b->stencil : NULL,
		.stencil_test = &t->test,
		.clip_mask = t->mask_use ? &b->mask : NULL,
		.mask_out = t->mask_write ? &b->mask : NULL,
		.mask_op = t->mask_op,
		.no_color = t->no_color,
	};
	return &t->target;
}

/* STATS: the bytes the client's layer and textures hold, per kind. */
static void send_stats(struct client *c, uint32_t token)
{
	const struct layer *l = &c->layer;
	const struct layer_buffers *b = &l->buffers;
	uint32_t w = (uint32_t)l->draw.width, h = (uint32_t)l->draw.height;
	struct proto_stats_data d = {
		.token = token,
		.width = w,
		.height = h,
		.textures = c->textures.count,
		.pixels = layer_bytes(w, h),
		.depth = buffers_held(b, PROTO_BUFFER_DEPTH),
		.stencil = buffers_held(b, PROTO_BUFFER_STENCIL),
		.mask = buffers_held(b, PROTO_BUFFER_MASK),
		.accum = buffers_held(b, PROTO_BUFFER_ACCUM),
		.texture_bytes = textures_bytes(&c->textures),
		.total = session_memory(c),
		.limit = CONN_MAX_MEMORY,
	};

	conn_send(c->conn, PROTO_STATS_DATA, 0, &d, sizeof(d), NULL, 0);
}

bool request_buffers_state(struct client *c, const struct proto_request *req)
{
	const struct proto_set_stencil *st = &req->u.set_stencil;
	struct target_state *t = &c->target;

	switch (req->opcode) {
	case PROTO_SET_STENCIL:
		t->stencil = st->enable != 0;
		t->test = (struct raster_stencil_test){(enum raster_stencil_func)st->func,
						       st->ref,
						       st->mask,
						       (enum raster_stencil_op)st->op_fail,
						       (enum raster_stencil_op)st->op_pass,
						       st->write_mask};
		return true;
	case PROTO_SET_MASK:
		t->mask_use = req->u.set_mask.use != 0;
		t->mask_write = req->u.set_mask.write != 0;
		t->mask_op = (enum raster_mask_op)req->u.set_mask.op;
		return true;
	case PROTO_SET_COLOR_WRITE:
		t->no_color = req->u.set_color_write.enable == 0;
		return true;
	case PROTO_STATS:
		send_stats(c, req->u.stats.token);
		return true;
	default:
		return false;
	}
}

void request_clear_buffer(struct client *c, const struct proto_request *req)
{
	struct layer_buffers *b = &c->layer.buffers;
	struct raster_rect r = raster_surface_box(&c->layer.draw);
	int err =
		req->opcode == PROTO_CLEAR_STENCIL
			? raster_stencil_clear(&b->stencil, &r, (uint8_t)req->u.clear_stencil.value)
			: raster_mask_clear(&b->mask, &r, (uint8_t)req->u.clear_mask.value);

	if (err < 0)
		request_refuse(c, req->opcode, PROTO_ERR_BAD_VALUE,
			       "the rasterizer rejected the buffer");
}

void request_accum(struct client *c, const struct proto_accum *a)
{
	struct layer *l = &c->layer;
	struct raster_rect r = raster_surface_box(&l->draw);
	int err = raster_accum(&l->buffers.accum, &l->draw, (enum raster_accum_op)a->op, a->value,
			       &r);

	if (err < 0) {
		request_refuse(c, PROTO_ACCUM, PROTO_ERR_BAD_VALUE,
			       "the rasterizer rejected the accumulation");
		return;
	}
	if (a->op != PROTO_ACCUM_RETURN || raster_rect_empty(r))
		return;
	/* RETURN writes every pixel of the clip, translucent ones too */
	layer_note_translucent(l);
	layer_damage(l, r);
}
