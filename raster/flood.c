/* SPDX-License-Identifier: MIT */
/*
 * raster_flood_fill, two ways. When the region becomes one colour that
 * cannot match (SEED mode, no target, see solid_result), it is painted as
 * it is found by a scanline fill with a stack of spans (fill_painting,
 * below). Otherwise it is found first as maximal runs of pixels on the
 * surface as it is, then painted run by run, so that nothing painted is
 * ever scanned (a fill colour that matches the seed cannot loop):
 *
 * The runs live in ctx's flood buffer in the order they are found, which
 * is also the order they are scanned in: the buffer is the work queue and
 * the record of what was found. A hash table (ctx's flood_hash) finds a
 * run again from its first pixel, so there is no per-pixel visited
 * bitmap: memory is at most 64 bytes a run.
 *
 * A run scans the rows above and below it over its own columns (one more
 * each side for 8-connectivity). Each stretch of matching pixels met there
 * is a run already known or a new one: one that starts inside the columns
 * is known by its first pixel, and a new one is extended both ways once.
 * A stretch that starts at the columns' left end is walked to its start:
 * when it ends inside them, only two runs of the row can meet it so (the
 * runs there are disjoint). The one stretch that can pass the columns on
 * both sides (a run M under a narrower run P) is walked to its ends; M's
 * own scan of P's row is then made at once, and it marks every run there
 * whose columns M covers as needing no scan towards M's row. So M is
 * walked that way once: time is linear in the pixels scanned.
 */
#include <errno.h>
#include <string.h>

#include "blend.h"
#include "ctx.h"
#include "fill.h"
#include "target.h"

/* The scans a run no longer needs: towards the row above, below. */
#define DONE_UP 1u
#define DONE_DOWN 2u

/* Pixels [x0, x1) of row y. */
struct run {
	int32_t y, x0, x1;
	uint32_t done;
};

/* At least this many slots; the table is at most half full. */
#define MIN_SLOTS 512u

struct region {
	struct raster_buf *runs, *hash;
	uint32_t n, slots; /* runs found; slots of the table (a power of 2) */
	const struct raster_surface *s;
	struct raster_rect box;
	int32_t reach; /* 1 for 8-connectivity, else 0 */
	uint32_t key, tol;
	bool want; /* whether a pixel of the region matches key: SEED true, BOUNDARY false */
};

static inline struct run *run_at(const struct region *g, uint32_t i)
{
	return (struct run *)g->runs->data + i;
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
	if (!g->tol)
		return (p == g->key) == g->want;
	return near(p, g->key, g->tol) == g->want;
}

/* The first x >= from (< to) of row whose pixel is not inside, else to. */
static int32_t run_end(const struct region *g, const uint32_t *row, int32_t from, int32_t to)
{
	int32_t x = from;

	if (!g->tol && g->want) {
		while (x + 4 <= to && (row[x] == g->key) & (row[x + 1] == g->key) &
					      (row[x + 2] == g->key) & (row[x + 3] == g->key))
			x += 4;
	}
	while (x < to && inside(g, row[x]))
		x++;
	return x;
}

/* The first x <= from (>= to) such that every pixel of row from x to from is inside. */
static int32_t run_start(const struct region *g, const uint32_t *row, int32_t from, int32_t to)
{
	int32_t x = from;

	while (x > to && inside(g, row[x - 1]))
		x--;
	return x;
}

static inline const uint32_t *row_of(const struct region *g, int32_t y)
{
	return g->s->pixels + (size_t)y * (size_t)g->s->stride;
}

/*
 * The table holds runs by their first pixel. A slot is 0 or the run's row
 * and first column (14 bits each, as RASTER_MAX_DIM allows) above its
 * index + 1, so that a probe reads the slot alone.
 */
static inline uint64_t tag_of(int32_t y, int32_t x)
{
	return (uint64_t)y << 14 | (uint64_t)x;
}

static inline uint32_t slot_of(const struct region *g, uint64_t tag)
{
	return (uint32_t)((tag * 0x9e3779b97f4a7c15u) >> 32) & (g->slots - 1);
}

static void table_put(struct region *g, uint32_t i)
{
	const struct run *r = run_at(g, i);
	uint64_t *t = g->hash->data, tag = tag_of(r->y, r->x0);
	uint32_t at = slot_of(g, tag);

	while (t[at])
		at = (at + 1) & (g->slots - 1);
	t[at] = tag << 32 | (i + 1);
}

/* The run of row y whose first pixel is x, as index + 1, or 0. */
static uint32_t table_find(const struct region *g, int32_t y, int32_t x)
{
	const uint64_t *t = g->hash->data;
	uint64_t tag = tag_of(y, x);

	for (uint32_t at = slot_of(g, tag); t[at]; at = (at + 1) & (g->slots - 1))
		if (t[at] >> 32 == tag)
			return (uint32_t)t[at];
	return 0;
}

/* Room for one more run: its node, and the table kept at most half full (rebuilt when grown). */
static int make_room(struct region *g)
{
	int err = raster_buf_reserve(g->runs, ((size_t)g->n + 1) * sizeof(struct run));

	if (err || 2 * ((size_t)g->n + 1) <= g->slots)
		return err;

	uint32_t slots = g->slots ? 2 * g->slots : MIN_SLOTS;

	err = raster_buf_reserve(g->hash, (size_t)slots * sizeof(uint64_t));
	if (err)
		return err;
	g->slots = slots;
	memset(g->hash->data, 0, (size_t)slots * sizeof(uint64_t));
	for (uint32_t i = 0; i < g->n; i++)
		table_put(g, i);
	return 0;
}

/* Add the run [x0, x1) of row y; its index into *at. */
static int add_run(struct region *g, int32_t y, int32_t x0, int32_t x1, uint32_t *at)
{
	int err = make_room(g);

	if (err)
		return err;
	*at = g->n++;
	*run_at(g, *at) = (struct run){y, x0, x1, 0};
	table_put(g, *at);
	return 0;
}

/* Whether run i's scan towards the row of from lies over from's columns alone. */
static bool covered(const struct region *g, uint32_t i, const struct run *from)
{
	const struct run *r = run_at(g, i);

	return rect_max(g->box.x0, r->x0 - g->reach) >= from->x0 &&
	       rect_min(g->box.x1, r->x1 + g->reach) <= from->x1;
}

/*
 * The run of row y holding the stretch [x, e) of inside pixels, a part of
 * columns [a, b): found again by its first pixel, or added. A stretch
 * that starts at a may start further left: it is walked to its start,
 * which happens at most twice a run and side unless it also passes b
 * (*wide, see find_region).
 */
static int stretch_run(struct region *g, const uint32_t *row, int32_t y, int32_t x, int32_t e,
		       int32_t a, int32_t b, uint32_t *at, bool *wide)
{
	bool open_left = x == a && x > g->box.x0 && inside(g, row[x - 1]);
	bool open_right = e == b && e < g->box.x1 && inside(g, row[e]);
	int32_t x0 = open_left ? run_start(g, row, x, g->box.x0) : x;
	uint32_t k = table_find(g, y, x0);

	*wide = open_left && open_right;
	if (k) {
		*at = k - 1;
		return 0;
	}
	return add_run(g, y, x0, open_right ? run_end(g, row, e, g->box.x1) : e, at);
}

/*
 * Run i's scan of the row dy (-1 or 1) from it: every run there meeting
 * its columns found or added, those whose own columns it covers marked
 * done towards it. *wide gets the run there that passes i's columns on
 * both sides, if any (index + 1), else 0.
 */
static int scan(struct region *g, uint32_t i, int32_t dy, uint32_t *wide)
{
	struct run from = *run_at(g, i);
	int32_t y = from.y + dy, a = rect_max(g->box.x0, from.x0 - g->reach);
	int32_t b = rect_min(g->box.x1, from.x1 + g->reach);
	uint32_t mark = dy < 0 ? DONE_DOWN : DONE_UP;
	const uint32_t *row = row_of(g, y);

	*wide = 0;
	run_at(g, i)->done |= dy < 0 ? DONE_UP : DONE_DOWN;
	for (int32_t x = a; x < b;) {
		if (!inside(g, row[x])) {
			x++;
			continue;
		}

		int32_t e = run_end(g, row, x + 1, b);
		uint32_t at;
		bool passes;
		int err = stretch_run(g, row, y, x, e, a, b, &at, &passes);

		if (err)
			return err;
		if (covered(g, at, &from))
			run_at(g, at)->done |= mark;
		if (passes)
			*wide = at + 1;
		x = e;
	}
	return 0;
}

/* Whether run i still needs its scan of the row dy from it. */
static bool needs(const struct region *g, uint32_t i, int32_t dy)
{
	const struct run *r = run_at(g, i);
	int32_t y = r->y + dy;

	if (y < g->box.y0 || y >= g->box.y1)
		return false;
	return !(r->done & (dy < 0 ? DONE_UP : DONE_DOWN));
}

/* All the region's runs, from the seed's, into g's buffers. */
static int find_region(struct region *g, int32_t sx, int32_t sy)
{
	const uint32_t *row = row_of(g, sy);
	uint32_t at;
	int err = add_run(g, sy, run_start(g, row, sx, g->box.x0), run_end(g, row, sx, g->box.x1),
			  &at);

	for (uint32_t i = 0; !err && i < g->n; i++) {
		for (int32_t dy = -1; dy <= 1 && !err; dy += 2) {
			uint32_t wide = 0;

			if (needs(g, i, dy))
				err = scan(g, i, dy, &wide);
			/* the wide run's scan back over i's row, so that it is walked once */
			if (!err && wide && needs(g, wide - 1, -dy))
				err = scan(g, wide - 1, -dy, &wide);
		}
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
	err = raster_surface_check(s);
	if (!err && s->target)
		err = raster_target_check(s->target, s->width, s->height);
	return err;
}

/* The region blended with style straight onto s, run by run. */
static void paint(struct raster_surface *s, const struct region *g,
		  const struct raster_style *style)
{
	uint32_t src = blend_premultiply(style->color);

	if (!blend_visible(style->color, style->blend))
		return;
	for (uint32_t i = 0; i < g->n; i++) {
		const struct run *r = run_at(g, i);

		blend_op_span(s->pixels + (size_t)r->y * (size_t)s->stride + (size_t)r->x0,
			      r->x1 - r->x0, src, 255, style->blend);
	}
}

/* The region through s's target: its runs at full coverage on a scratch surface, then applied. */
static int paint_target(struct raster_ctx *ctx, struct raster_surface *s, const struct region *g,
			const struct raster_style *style)
{
	struct raster_rect box = {g->box.x1, g->box.y1, g->box.x0, g->box.y0};
	struct raster_surface cov;

	for (uint32_t i = 0; i < g->n; i++) {
		const struct run *r = run_at(g, i);

		box = raster_rect_union(box, (struct raster_rect){r->x0, r->y, r->x1, r->y + 1});
	}

	int err = target_scratch(ctx, s, box, 0, &cov);

	if (err)
		return err;
	for (uint32_t i = 0; i < g->n; i++) {
		const struct run *r = run_at(g, i);

		blend_fill(cov.pixels + (size_t)r->y * (size_t)cov.stride + (size_t)r->x0,
			   (size_t)(r->x1 - r->x0), 0xffffffffu);
	}
	target_apply(s, box, &cov, NULL, blend_premultiply(style->color), style->blend);
	return 0;
}

/*
 * The painting fill. When every pixel of the region becomes one colour
 * that is not inside (solid_result), a painted pixel never matches again,
 * so the classic scanline fill that paints as it goes finds the region
 * exactly with no record of what it found: a run met on a row is extended
 * to its ends and painted, the stretch of the next row onwards over its
 * columns (one more each side for 8-connectivity) is pushed on a stack of
 * spans (ctx's flood buffer), and so are the parts of the stretch back
 * towards the row it came from that pass the run that pushed it (the rest
 * lies over that run, painted). A span's columns less the reach are a
 * part of the run that pushed it (all of it but at the box's sides).
 *
 * Every run it paints is a maximal run of the region: its ends are
 * pixels not inside, and a painted neighbour would have been extended
 * over it. So it paints each of the region's R runs once, pushes at most
 * 3 R spans, and its stack never holds more. A row of the box holds at
 * most ceil(width / 2) runs, which bounds R before anything is painted:
 * the fill is taken only when the stack grown to that bound (doubling,
 * from 4 KiB) fits ctx's limit (stack_fits), so -E2BIG cannot happen once
 * painting has begun; otherwise the region is found whole first. Memory
 * is at most 24 bytes a run (48 with the doubling).
 */

/* Pixels [x0, x1) of row y to scan, inside the box, pushed by a run of row y - dy. */
struct span {
	uint16_t y, x0, x1;
	int16_t dy;
};

_Static_assert(RASTER_MAX_DIM <= UINT16_MAX, "a span's columns fit 16 bits");

/* Spans pushed per run, at most. */
#define SPANS_PER_RUN 3

struct painter {
	struct region g;
	uint32_t *pixels;
	size_t stride;
	uint32_t color;
	struct raster_buf *stack;
	size_t n, cap; /* spans on the stack; room for */
	uint64_t count;
};

/*
 * Whether drawing argb with op at full coverage sets every pixel to *px
 * whatever it was: SRC (s exactly, blend.c rounds s 255 / 255 to s),
 * SRC_OVER of an opaque colour (s + d 0), DST_OUT of an opaque one (d 0).
 */
static bool solid_result(uint32_t argb, enum raster_blend op, uint32_t *px)
{
	bool opaque = argb >> 24 == 255;

	*px = op == RASTER_BLEND_DST_OUT ? 0 : blend_premultiply(argb);
	return op == RASTER_BLEND_SRC ||
	       (opaque && (op == RASTER_BLEND_SRC_OVER || op == RASTER_BLEND_DST_OUT));
}

/* Whether the stack, grown to the box's bound of 3 ceil(w / 2) h spans, fits ctx's limit. */
static bool stack_fits(const struct raster_ctx *ctx, const struct raster_rect *box)
{
	uint64_t w = (uint64_t)(box->x1 - box->x0), h = (uint64_t)(box->y1 - box->y0);
	uint64_t bytes = SPANS_PER_RUN * h * ((w + 1) / 2) * sizeof(struct span);
	uint64_t worst = bytes > 2048 ? 2 * bytes : 4096;
	uint64_t held = ctx->mem.used - ctx->flood.size;

	return held <= ctx->mem.limit && worst <= ctx->mem.limit - held;
}

/* Room for one more span on the full stack. */
static int grow(struct painter *p)
{
	int err = raster_buf_reserve(p->stack, (p->n + 1) * sizeof(struct span));

	p->cap = p->stack->size / sizeof(struct span);
	return err;
}

/* The stretch [a, b) of row y on the stack, pushed from row y - dy (nothing outside the box). */
static inline int push(struct painter *p, int32_t y, int32_t dy, int32_t a, int32_t b)
{
	if (y < p->g.box.y0 || y >= p->g.box.y1 || a >= b)
		return 0;

	int err = p->n == p->cap ? grow(p) : 0;

	if (!err)
		((struct span *)p->stack->data)[p->n++] =
			(struct span){(uint16_t)y, (uint16_t)a, (uint16_t)b, (int16_t)dy};
	return err;
}

/*
 * Paint the run [x0, x1) of row y and push its stretch of row y + dy, and
 * of row y - dy the parts outside [p0, p1), a part of the run there.
 */
static inline int paint_run(struct painter *p, int32_t y, int32_t dy, int32_t x0, int32_t x1,
			    int32_t p0, int32_t p1)
{
	int32_t a = rect_max(p->g.box.x0, x0 - p->g.reach);
	int32_t b = rect_min(p->g.box.x1, x1 + p->g.reach);
	int err;

	blend_fill(p->pixels + (size_t)y * p->stride + (size_t)x0, (size_t)(x1 - x0), p->color);
	p->count += (uint64_t)(x1 - x0);
	err = push(p, y - dy, -dy, a, rect_min(p0, b));
	if (!err)
		err = push(p, y - dy, -dy, rect_max(p1, a), b);
	return err ? err : push(p, y + dy, dy, a, b);
}

/* The first x of [x, b) of row that is inside, else b. */
static inline int32_t skip(const struct region *g, const uint32_t *row, int32_t x, int32_t b)
{
	if (!g->tol) {
		while (x < b && row[x] != g->key)
			x++;
		return x;
	}
	while (x < b && !inside(g, row[x]))
		x++;
	return x;
}

/* Every run meeting the span sp painted; the first may start left of it. */
static int scan_span(struct painter *p, struct span sp)
{
	const uint32_t *row = row_of(&p->g, sp.y);
	int32_t p0 = sp.x0 + p->g.reach, p1 = rect_max(p0, sp.x1 - p->g.reach);

	for (int32_t x = skip(&p->g, row, sp.x0, sp.x1); x < sp.x1;
	     x = skip(&p->g, row, x, sp.x1)) {
		int32_t x0 = x == sp.x0 ? run_start(&p->g, row, x, p->g.box.x0) : x;
		int32_t x1 = run_end(&p->g, row, x + 1, p->g.box.x1);
		int err = paint_run(p, sp.y, sp.dy, x0, x1, p0, p1);

		if (err)
			return err;
		x = x1;
	}
	return 0;
}

/* The region from seed (x, y) painted with color as it is found; the count into *count. */
static int fill_painting(struct raster_ctx *ctx, struct raster_surface *s, const struct region *g,
			 int32_t x, int32_t y, uint32_t color, uint64_t *count)
{
	struct painter p = {.g = *g,
			    .pixels = s->pixels,
			    .stride = (size_t)s->stride,
			    .color = color,
			    .stack = &ctx->flood,
			    .cap = ctx->flood.size / sizeof(struct span)};
	const uint32_t *row = row_of(g, y);
	int32_t x0 = run_start(g, row, x, g->box.x0), x1 = run_end(g, row, x, g->box.x1);
	int err = paint_run(&p, y, 1, x0, x1, x0, x0);

	while (!err && p.n)
		err = scan_span(&p, ((struct span *)p.stack->data)[--p.n]);
	*count = p.count;
	return err;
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

	struct region g = {
		&ctx->flood, &ctx->flood_hash, 0,   0, s, raster_surface_box(s), flood->connectivity == 8,
		0,	     flood->tolerance, true};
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

	uint32_t color;

	if (flood->mode == RASTER_FLOOD_SEED && !s->target &&
	    solid_result(style->color, style->blend, &color) && !inside(&g, color) &&
	    stack_fits(ctx, &g.box)) {
		uint64_t count = 0;

		err = fill_painting(ctx, s, &g, x, y, color, &count);
		if (!err && filled)
			*filled = count;
		return err;
	}
	err = find_region(&g, x, y);
	if (err)
		return err;

	if (s->target)
		err = paint_target(ctx, s, &g, style);
	else
		paint(s, &g, style);
	if (err)
		return err;

	uint64_t count = 0;

	for (uint32_t i = 0; i < g.n; i++)
		count += (uint64_t)(run_at(&g, i)->x1 - run_at(&g, i)->x0);
	if (filled)
		*filled = count;
	return 0;
}
