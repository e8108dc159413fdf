// SPDX-License-Identifier: MIT
/*
 * rd_snapshot: ask for a rectangle of the composed display and gather the
 * bands it arrives in, top to bottom, into the caller's buffer.
 */
#include <errno.h>
#include <string.h>

#include "client.h"

int snapshot_take_band(struct rd_conn *c, const struct proto_event *ev)
{
	struct snapshot_target *t = c->snapshot;
	const struct proto_snapshot_data *d = &ev->u.snapshot.d;
	uint32_t *row;
	size_t n;

	if (!t || t->result != 1)
		return -EPROTO;
	if (d->total_w != t->w || d->total_h != t->h || d->h > t->h - t->rows)
		return -EPROTO;
	row = t->pixels + (size_t)t->rows * t->w;
	n = (size_t)d->w * d->h;
	memcpy(row, ev->u.snapshot.pixels, n * sizeof(*row));
	for (size_t i = 0; i < n; i++)
		row[i] |= 0xff000000u;
	t->rows += d->h;
	if (ev->flags & PROTO_SNAPSHOT_LAST)
		t->result = t->rows == t->h ? 0 : -EPROTO;
	return t->result < 0 ? t->result : 0;
}

static bool snapshot_over(const struct rd_conn *c)
{
	return c->snapshot->result != 1;
}

int rd_snapshot(struct rd_conn *c, int32_t x, int32_t y, uint32_t w, uint32_t h,
		uint32_t *pixels)
{
	struct proto_snapshot m = { x, y, w, h };
	struct snapshot_target t = { .w = w, .h = h, .pixels = pixels, .result = 1 };
	int ret;

	if (c->fatal)
		return c->fatal;
	if (!w != !h || !pixels)
		return -EINVAL;
	if (!w) {
		t.w = c->info.width;
		t.h = c->info.height;
	}
	ret = conn_queue(c, PROTO_SNAPSHOT, 0, &m, sizeof(m), NULL, 0);
	if (ret < 0)
		return ret;
	t.request = c->requests;
	c->snapshot = &t;
	ret = events_wait(c, snapshot_over, -1);
	c->snapshot = NULL;
	return ret < 0 ? ret : t.result;
}
