// SPDX-License-Identifier: MIT
/*
 * rd_tessellate: send a polygon to be decomposed into triangles and gather
 * the TRIANGLES events of the answer, in order, into a malloc'd array.
 */
#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "client.h"

_Static_assert(sizeof(struct rd_triangle) == 6 * sizeof(double), "triangle layout");

#define TRIANGLES_MIN 64u

/* The triangles of the tessellation being received. */
struct tessellation {
	struct conn_reply reply; /* first: take_triangles() gets the target from it */
	struct rd_triangle *tris;
	uint32_t count; /* triangles received so far */
	uint32_t total; /* of the whole tessellation, as its first event says */
	size_t cap;
	int failed; /* -ENOMEM: the rest is read and dropped */
};

/* Room for n triangles: 0 or -ENOMEM. */
static int reserve(struct tessellation *t, uint64_t n)
{
	struct rd_triangle *p;
	size_t cap;

	if (n <= t->cap)
		return 0;
	if (n > SIZE_MAX / sizeof(*p))
		return -ENOMEM;
	cap = proto_buffer_grow(t->cap, (size_t)n, TRIANGLES_MIN);
	if (cap > SIZE_MAX / sizeof(*p))
		cap = (size_t)n;
	p = realloc(t->tris, cap * sizeof(*p));
	if (!p)
		return -ENOMEM;
	t->tris = p;
	t->cap = cap;
	return 0;
}

/*
 * Every event names the request and the same total; together they carry
 * exactly total triangles, the last event flagged.
 */
static int take_triangles(struct conn_reply *r, const struct proto_event *ev)
{
	struct tessellation *t = (struct tessellation *)r;
	const struct proto_triangles *h = &ev->u.triangles.t;

	if (h->request != r->request || (t->count && h->total != t->total) ||
	    h->count > h->total - t->count)
		return -EPROTO;
	t->total = h->total;
	if (!t->failed)
		t->failed = reserve(t, (uint64_t)t->count + h->count);
	if (!t->failed && h->count)
		memcpy(t->tris + t->count, ev->u.triangles.coords,
		       (size_t)h->count * sizeof(*t->tris));
	t->count += h->count;
	if (ev->flags & PROTO_TRIANGLES_LAST) {
		if (t->count != t->total)
			return -EPROTO;
		r->result = t->failed;
	}
	return 0;
}

int rd_tessellate(struct rd_conn *c, const struct rd_dpoint *pts, const uint32_t *counts,
		  uint32_t ncontours, struct rd_triangle **tris, uint32_t *count,
		  struct rd_error *err)
{
	struct tessellation t = {0};
	int ret;

	if (err)
		*err = (struct rd_error){0};
	if (!tris || !count)
		return -EINVAL;
	*tris = NULL;
	*count = 0;
	if (c->fatal)
		return c->fatal;
	ret = draw_queue_runs(c, PROTO_TESSELLATE, NULL, 0, pts, counts, ncontours, true);
	if (ret < 0)
		return ret;
	t.reply = (struct conn_reply){
		.opcode = PROTO_TRIANGLES, .error = err, .take = take_triangles};
	ret = events_await(c, &t.reply);
	if (ret < 0) {
		free(t.tris);
		return ret;
	}
	*tris = t.tris;
	*count = t.count;
	return 0;
}
