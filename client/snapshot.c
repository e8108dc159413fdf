// SPDX-License-Identifier: MIT
/*
 * rd_snapshot: ask for a rectangle of the composed display and gather the
 * bands it arrives in, top to bottom, into the caller's buffer.
 */
#include <errno.h>
#include <string.h>

#include "client.h"

/* Where the bands of the snapshot being received go. */
struct snapshot_target {
	struct conn_reply reply; /* first: take_band() gets the target from it */
	int32_t x, y;		 /* the rectangle asked for, in output pixels */
	uint32_t w, h;
	uint32_t rows;	  /* rows received so far */
	uint32_t *pixels; /* w * h, the caller's */
};

/*
 * Bands are rows of the asked-for rectangle clipped to the display, placed
 * by their output coordinates; what lies outside the display stays black.
 */
static int take_band(struct conn_reply *r, const struct proto_event *ev)
{
	struct snapshot_target *t = (struct snapshot_target *)r;
	const struct proto_snapshot_data *d = &ev->u.snapshot.d;
	int64_t col, row;
	uint32_t *dst;

	col = (int64_t)d->x - t->x;
	row = (int64_t)d->y - t->y;
	if (d->total_w > t->w || d->total_h > t->h || d->h > d->total_h - t->rows)
		return -EPROTO;
	if (col < 0 || col + d->w > t->w || row < 0 || row + d->h > t->h)
		return -EPROTO;
	for (uint32_t y = 0; y < d->h; y++) {
		dst = t->pixels + (size_t)(row + y) * t->w + (size_t)col;
		memcpy(dst, ev->u.snapshot.pixels + (size_t)y * d->w, (size_t)d->w * 4);
		for (uint32_t x = 0; x < d->w; x++)
			dst[x] |= 0xff000000u;
	}
	t->rows += d->h;
	if (ev->flags & PROTO_SNAPSHOT_LAST)
		r->result = t->rows == d->total_h ? 0 : -EPROTO;
	return r->result < 0 ? r->result : 0;
}

int rd_snapshot(struct rd_conn *c, int32_t x, int32_t y, uint32_t w, uint32_t h,
		uint32_t *pixels)
{
	struct proto_snapshot m = { x, y, w, h };
	struct snapshot_target t = {.x = x, .y = y, .w = w, .h = h, .pixels = pixels};
	int ret;

	if (c->fatal)
		return c->fatal;
	if (!w != !h || !pixels)
		return -EINVAL;
	if (!w) {
		t = (struct snapshot_target){
			.w = c->info.width, .h = c->info.height, .pixels = pixels};
	}
	for (size_t i = 0; i < (size_t)t.w * t.h; i++)
		pixels[i] = 0xff000000u;
	ret = conn_queue(c, PROTO_SNAPSHOT, 0, &m, sizeof(m), NULL, 0);
	if (ret < 0)
		return ret;
	t.reply = (struct conn_reply){.opcode = PROTO_SNAPSHOT_DATA, .take = take_band};
	return events_await(c, &t.reply);
}
