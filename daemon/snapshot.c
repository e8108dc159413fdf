/* SPDX-License-Identifier: MIT */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "snapshot.h"

/* Bytes of pixels per snapshot band, so a band fits the event queue easily. */
#define SNAPSHOT_BAND_BYTES (64u << 10)

struct raster_rect snapshot_area(const struct compositor *comp, const struct proto_snapshot *q)
{
	struct raster_rect frame = raster_rect_of_size((int32_t)comp->width, (int32_t)comp->height);

	if (!q->w)
		return frame;
	return raster_rect_cover(q->x, q->y, (double)q->x + q->w, (double)q->y + q->h, frame);
}

uint64_t snapshot_bytes(struct raster_rect r)
{
	return 4 * (uint64_t)raster_rect_area(r);
}

int snapshot_take(struct snapshot *s, const struct compositor *comp, struct raster_rect r)
{
	size_t w = (size_t)(r.x1 - r.x0);

	s->pixels = malloc(snapshot_bytes(r));
	if (!s->pixels)
		return -ENOMEM;
	for (int32_t y = r.y0; y < r.y1; y++)
		memcpy(s->pixels + (size_t)(y - r.y0) * w,
		       comp->shadow + (size_t)y * comp->width + r.x0, w * 4);
	s->rect = r;
	s->row = r.y0;
	return 0;
}

/* Queue the next band; false when the event queue is too full for one. */
static bool send_band(struct snapshot *s, struct conn *conn)
{
	struct raster_rect r = s->rect;
	uint32_t w = (uint32_t)(r.x1 - r.x0);
	uint32_t rows = SNAPSHOT_BAND_BYTES / (4 * w);
	struct proto_snapshot_data d;

	if (conn->out_len >= CONN_OUT_MAX / 2)
		return false;
	if (rows == 0)
		rows = 1;
	if (rows > (uint32_t)(r.y1 - s->row))
		rows = (uint32_t)(r.y1 - s->row);
	d = (struct proto_snapshot_data){(uint32_t)r.x0,	 (uint32_t)s->row, w, rows, w,
					 (uint32_t)(r.y1 - r.y0)};
	s->row += (int32_t)rows;
	conn_send(conn, PROTO_SNAPSHOT_DATA, s->row == r.y1 ? PROTO_SNAPSHOT_LAST : 0, &d,
		  sizeof(d), s->pixels + (size_t)(d.y - (uint32_t)r.y0) * w, (size_t)rows * w * 4);
	if (s->row == r.y1)
		snapshot_finish(s);
	return true;
}

void snapshot_send(struct snapshot *s, struct conn *conn)
{
	while (snapshot_active(s) && !conn->dead && send_band(s, conn))
		;
}

void snapshot_finish(struct snapshot *s)
{
	free(s->pixels);
	s->pixels = NULL;
}
