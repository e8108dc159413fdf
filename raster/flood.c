/* SPDX-License-Identifier: MIT */
/*
 * raster_flood_fill: the region found as maximal runs of pixels on the
 * surface as it is, then painted run by run, so that nothing painted is
 * ever scanned (a fill colour that matches the seed cannot loop).
 *
 * The runs live in ctx's flood buffer in the order they are found, which
 * is also the order they are scanned in: the buffer is the work queue
 * (runs before the cursor scanned, the rest waiting) and the record of
 * what was found. Each run is also a node of a treap keyed by (y, x0), so
 * that the run holding a pixel is found again in O(log runs) without a
 * per-pixel visited bitmap: memory is one node per run. A run scans the
 * rows above and below it over its own columns (one more each side for
 * 8-connectivity); a pixel there that matches and lies in no known run
 * starts a new run, extended both ways once. Time: every pixel of the
 * region's rows is read a bounded number of times, plus a tree lookup per
 * run met.
 */
#include <errno.h>

#include "blend.h"
#include "ctx.h"
#include "fill.h"

/* Pixels [x0, x1) of row y; links are node indices + 1, 0 for none. */
struct run {
	int32_t y, x0, x1;
	uint32_t left, right, up;
	uint32_t prio;
};
_Static_assert(sizeof(struct run) <= 32, "raster.h promises at most 32 bytes a run");

struct region {
	struct raster_buf *buf;
	uint32_t n, root;
	const struct raster_surface *s;
	struct raster_rect box;
	uint32_t key, tol;
	bool want; /* whether a pixel of the region matches key: SEED true, BOUNDARY false */
};

static inline struct run *run_at(const struct region *g, uint32_t link)
{
	return (struct run *)g->buf->data + (link - 1);
}

static inline int64_t key_of(int32_t y, int32_t x)
{
	return (int64_t)y << 32 | (uint32_t)x;
}

/* Whether every channel of p is within tol of k's. */
static inline bool near(uint32_t p, uint32_t k, uint32_t tol)
{
	if (p == k)
		return true;
	for (int i = 0; i < 32; i += 8) {
		int32_t d = (int32_t)(p >> i & 0xff) - (int32_t)(k >> i & 0xff);

		if (d > (int32_t)tol || -d > (int32_t)tol)
			return false;
	}
	return true;
}

static inline bool inside(const struct region *g, uint32_t p)
{
	return near(p, g->key, g->tol) == g->want;
}

static inline const uint32_t *row_of(const struct region *g, int32_t y)
{
	return g->s->pixels + (size_t)y * (size_t)g->s->stride;
}

/* The run with the greatest (y, x0) <= (y, x), or 0. */
static uint32_t find_le(const struct region *g, int32_t y, int32_t x)
{
	int64_t k = key_of(y, x);
	uint32_t best = 0;

	for (uint32_t at = g->root; at;) {
		const struct run *r = run_at(g, at);

		if (key_of(r->y, r->x0) <= k) {
			best = at;
			at = r->right;
		} else {
			at = r->left;
		}
	}
	return best;
}

/* Lift node at above its parent, keeping the order of keys. */
static void rotate_up(struct region *g, uint32_t at)
{
	struct run *x = run_at(g, at);
	uint32_t pl = x->up;
	struct run *p = run_at(g, pl);
	uint32_t gl = p->up;

	if (p->left == at) {
		p->left = x->right;
		if (x->right)
			run_at(g, x->right)->up = pl;
		x->right = pl;
	} else {
		p->right = x->left;
		if (x->left)
			run_at(g, x->left)->up = pl;
		x->left = pl;
	}
	p->up = at;
	x->up = gl;
	if (!gl)
		g->root = at;
	else if (run_at(g, gl)->left == pl)
		run_at(g, gl)->left = at;
	else
		run_at(g, gl)->right = at;
}

/* A fixed scramble of the node's index: the treap's priorities. */
static uint32_t prio_of(uint32_t i)
{
	i ^= i >> 16;
	i *= 0x7feb352du;
	i ^= i >> 15;
	i *= 0x846ca68bu;
	return i ^ i >> 16;
}

/* Append the run [x0, x1) of row y and insert it in the tree. */
static int add_run(struct region *g, int32_t y, int32_t x0, int32_t x1)
{
	int err = raster_buf_reserve(g->buf, ((size_t)g->n + 1) * sizeof(struct run));

	if (err)
		return err;

	uint32_t at = ++g->n;
	struct run *r = run_at(g, at);
	int64_t k = key_of(y, x0);

	*r = (struct run){y, x0, x1, 0, 0, 0, prio_of(at)};
	if (!g->root) {
		g->root = at;
		return 0;
	}
	for (uint32_t p = g->root;;) {
		struct run *q = run_at(g, p);
		uint32_t *next = k < key_of(q->y, q->x0) ? &q->left : &q->right;

		if (!*next) {
			*next = at;
			r->up = p;
			break;
		}
		p = *next;
	}
	while (r->up && run_at(g, r->up)->prio < r->prio)
		rotate_up(g, at);
	return 0;
}

/* The maximal run of row y through pixel x (which is inside), added. */
static int grow_run(struct region *g, const uint32_t *row, int32_t y, int32_t x)
{
	int32_t x0 = x, x1 = x + 1;

	while (x0 > g->box.x0 && inside(g, row[x0 - 1]))
		x0--;
	while (x1 < g->box.x1 && inside(g, row[x1]))
		x1++;
	return add_run(g, y, x0, x1);
}

/* Every run of row y meeting columns [a, b) that is not known yet, added. */
static int scan_row(struct region *g, int32_t y, int32_t a, int32_t b)
{
	const uint32_t *row = row_of(g, y);

	for (int32_t x = a; x < b;) {
		if (!inside(g, row[x])) {
			x++;
			continue;
		}

		uint32_t k = find_le(g, y, x);

		if (k && run_at(g, k)->y == y && run_at(g, k)->x1 > x) {
			x = run_at(g, k)->x1;
			continue;
		}
		int err = grow_run(g, row, y, x);

		if (err)
			return err;
		x = run_at(g, g->n)->x1;
	}
	return 0;
}

/* All the region's runs, from the seed's, into g's buffer. */
static int find_region(struct region *g, int32_t sx, int32_t sy, int32_t reach)
{
	int err = grow_run(g, row_of(g, sy), sy, sx);

	for (uint32_t i = 1; !err && i <= g->n; i++) {
		struct run r = *run_at(g, i);
		int32_t a = rect_max(g->box.x0, r.x0 - reach), b = rect_min(g->box.x1, r.x1 + reach);

		if (r.y > g->box.y0)
			err = scan_row(g, r.y - 1, a, b);
		if (!err && r.y + 1 < g->box.y1)
			err = scan_row(g, r.y + 1, a, b);
	}
	return err;
}

static int flood_check(const struct raster_ctx *ctx, const struct raster_surface *s,
		       const struct raster_flood *flood, const struct raster_style *style)
{
	int err = raster_style_check(style);

	if (err)
		return err;
	if (!ctx || !flood)
		return -EINVAL;
	if ((unsigned)flood->mode >= RASTER_FLOOD_MODE_COUNT ||
	    (flood->connectivity != 4 && flood->connectivity != 8) || flood->tolerance > 255)
		return -EINVAL;
	return raster_surface_check(s);
}

int raster_flood_fill(struct raster_ctx *ctx, struct raster_surface *s,
		      const struct raster_flood *flood, const struct raster_style *style,
		      uint64_t *filled)
{
	int err = flood_check(ctx, s, flood, style);

	if (err)
		return err;
	if (filled)
		*filled = 0;

	struct region g = {&ctx->flood, 0, 0, s, surface_box(s), 0, flood->tolerance, true};
	int32_t x = flood->x, y = flood->y;

	if (x < g.box.x0 || x >= g.box.x1 || y < g.box.y0 || y >= g.box.y1)
		return 0;
	if (flood->mode == RASTER_FLOOD_SEED) {
		g.key = row_of(&g, y)[x];
	} else {
		g.key = blend_premultiply(flood->boundary);
		g.want = false;
		if (!inside(&g, row_of(&g, y)[x]))
			return 0;
	}
	err = find_region(&g, x, y, flood->connectivity == 8);
	if (err)
		return err;

	uint32_t src = blend_premultiply(style->color);
	bool visible = blend_visible(style->color, style->blend);
	uint64_t count = 0;

	for (uint32_t i = 1; i <= g.n; i++) {
		const struct run *r = run_at(&g, i);

		count += (uint64_t)(r->x1 - r->x0);
		if (visible)
			blend_op_span(s->pixels + (size_t)r->y * (size_t)s->stride + (size_t)r->x0,
				      r->x1 - r->x0, src, 255, style->blend);
	}
	if (filled)
		*filled = count;
	return 0;
}
