/* SPDX-License-Identifier: MIT */
/*
 * SNAPSHOT: a copy of a rectangle of the composed frame, taken when the
 * request is carried out, then sent band by band (SNAPSHOT_DATA, the last
 * one flagged) as the connection's event queue drains, so that a large
 * snapshot never fills it. The client gathers the bands in
 * client/snapshot.c. Owned by its client.
 */
#ifndef SNAPSHOT_H
#define SNAPSHOT_H

#include <stdbool.h>
#include <stdint.h>

#include "compositor.h"
#include "conn.h"
#include "proto.h"
#include "raster.h"

struct snapshot {
	uint32_t *pixels; /* the copy being sent, or NULL */
	struct raster_rect rect;
	int32_t row; /* next row of rect to send */
};

/* The asked-for rectangle clipped to the output; w == 0 asks for all of it. */
struct raster_rect snapshot_area(const struct compositor *comp, const struct proto_snapshot *q);

/* Bytes a copy of r takes. */
uint64_t snapshot_bytes(struct raster_rect r);

/* Copy r (non-empty, inside the output) of the composed frame: 0 or -ENOMEM. */
int snapshot_take(struct snapshot *s, const struct compositor *comp, struct raster_rect r);

static inline bool snapshot_active(const struct snapshot *s)
{
	return s->pixels != NULL;
}

/* Queue bands on conn while its event queue has room; the last one frees the copy. */
void snapshot_send(struct snapshot *s, struct conn *conn);

/* Drop a copy not sent yet. */
void snapshot_finish(struct snapshot *s);

#endif
