/* SPDX-License-Identifier: MIT */
/*
 * Drawing a layout: each glyph's origin rounded to a quarter pixel, its
 * mask found in the cache (or made there) and blitted, a run of them at
 * a time, by raster_draw_coverages; a glyph too large for the cache
 * filled straight onto the surface by raster_fill_path at the same
 * position. What it costs, in the daemon's units (about a ns on the
 * machine the constants were measured on, an upper estimate), is
 * text_draw_cost's.
 */
#include <errno.h>
#include <math.h>

#include "engine.h"
#include "rect.h"

/*
 * Cost units, measured (text/README.md, "Cost"): a glyph's time alone over
 * its estimate stays below 1 for the glyphs, sizes and angles measured.
 */
#define COST_CALL 1000		/* a call's checks and set-up */
#define COST_SKIP 4		/* a glyph outside the box or without ink */
#define COST_HIT 60		/* a cached glyph's lookup and blit set-up */
#define COST_BLIT_PIXEL 1	/* each pixel of a cached mask within the box */
#define COST_MAKE 1000		/* a mask made or a glyph filled: set-up */
#define COST_SEGMENT 450	/* each segment of its flattened outline, into a mask */
#define COST_CELL 130		/* each px of its outline's length, into a mask */
#define COST_FILL_SEGMENT 130	/* the same for a large glyph filled onto the surface */
#define COST_FILL_CELL 45
#define COST_FILL_PIXEL 2	/* each pixel of the box filled (mask or surface) */
#define COST_HINT 6000		/* a hinted outline loaded at size */
/*
 * A glyph drawn through a target is a target call of its own
 * (raster_draw_coverage): its set-up (2,000 combining marks through a
 * target that clears nothing: 0.35 ms, 0.15 by the glyphs' costs) and,
 * where the target's mask is replaced or intersected, the mask zeroed over
 * the whole box outside the glyph (raster/target.c), each row of the box
 * COST_MASK_ROW and each of its pixels COST_MASK_PIXEL more, the rates of
 * daemon/band.h's BAND_MASK_ROW and BAND_MASK_PIXEL_FAR (the same marks
 * through a mask replaced: 7.7 ms on 800 x 480, 45 ms on 1920 x 1080).
 */
#define COST_TARGET_GLYPH 300
#define COST_MASK_ROW 4
#define COST_MASK_PIXEL 0.02

/* Where glyph g lands and what drawing it takes. */
struct plan {
	const struct layout_glyph *g;
	int32_t ix, iy;			/* the origin's whole pixel */
	bool visible;			/* the mask meets the drawing box */
	bool cacheable;
	struct glyph_entry *entry;	/* the cache's mask, if it holds it */
	uint64_t cost;
};

/* v / 4 rounded down, for any int64. */
static int64_t quarters_floor(int64_t v)
{
	return (v - (v & 3)) / 4;
}

/* What drawing a glyph through target t adds, the drawing box box. */
static uint64_t target_cost(const struct raster_target *t, struct raster_rect box)
{
	bool clears = t->mask_out &&
		      (t->mask_op == RASTER_MASK_REPLACE || t->mask_op == RASTER_MASK_INTERSECT);
	double rows = (double)box.y1 - box.y0, cols = (double)box.x1 - box.x0;

	return COST_TARGET_GLYPH +
	       (clears ? (uint64_t)(rows * (COST_MASK_ROW + COST_MASK_PIXEL * cols)) : 0);
}

/* Glyph i of l planned for the drawing box box, through target (or none). */
static void plan_glyph(struct text_engine *e, const struct text_layout *l, uint32_t i,
		       struct raster_rect box, const struct raster_target *target, struct plan *p)
{
	const struct layout_glyph *g = &l->glyphs[i];
	int64_t ix = quarters_floor(g->qx), iy = quarters_floor(g->qy);
	struct raster_rect on;
	struct glyph_key key;
	uint64_t pixels, seen, through;

	p->g = g;
	p->visible = false;
	p->entry = NULL;
	p->cost = COST_SKIP;
	if (raster_rect_empty(g->mask) || ix + g->mask.x1 <= box.x0 || iy + g->mask.y1 <= box.y0 ||
	    ix + g->mask.x0 >= box.x1 || iy + g->mask.y0 >= box.y1)
		return;
	/* it meets the box, which is within int32: so are its origin and its box */
	p->visible = true;
	p->ix = (int32_t)ix;
	p->iy = (int32_t)iy;
	pixels = (uint64_t)raster_rect_area(g->mask);
	on = raster_rect_intersect(box, (struct raster_rect){p->ix + g->mask.x0, p->iy + g->mask.y0,
							     p->ix + g->mask.x1, p->iy + g->mask.y1});
	seen = (uint64_t)raster_rect_area(on);
	/* through a target each visible glyph is a target call of its own */
	through = target ? target_cost(target, box) : 0;
	p->cacheable = pixels <= TEXT_CACHE_MAX_GLYPH_PIXELS &&
		       cache_entry_bytes((g->mask.x1 - g->mask.x0 + 3) & ~3, g->mask.y1 - g->mask.y0) <=
			       e->cache.max;
	if (p->cacheable) {
		layout_key(l, g, &key);
		p->entry = (struct glyph_entry *)cache_peek(&e->cache, &key, g->hash);
		if (p->entry) {
			p->cost = COST_HIT + seen * COST_BLIT_PIXEL + through;
			return;
		}
	}
	p->cost = COST_MAKE + (l->hinting == TEXT_HINT_LIGHT ? COST_HINT : 0) + through;
	if (p->cacheable)
		p->cost += (uint64_t)g->segments * COST_SEGMENT + (uint64_t)g->length * COST_CELL +
			   pixels * COST_FILL_PIXEL + seen * COST_BLIT_PIXEL;
	else
		p->cost += (uint64_t)g->segments * COST_FILL_SEGMENT +
			   (uint64_t)g->length * COST_FILL_CELL + seen * COST_FILL_PIXEL;
}

uint64_t text_draw_cost(struct text_engine *e, const struct text_layout *l, uint32_t from,
			uint32_t to, struct raster_rect box, const struct raster_target *target)
{
	uint64_t cost = 0;
	struct plan p;

	if (!e || !l || l->e != e)
		return 0;
	to = to < l->count ? to : l->count;
	if (from < to)
		cost = COST_CALL;
	for (uint32_t i = from; i < to; i++) {
		plan_glyph(e, l, i, box, target, &p);
		cost += p.cost;
	}
	return cost;
}

/* The glyph's outline and the map of its units for p, whose origin lands at (x, y). */
static int glyph_outline(struct text_font *f, const struct text_layout *l, uint32_t id, double x,
			 double y, struct outline *hinted, const struct outline **o,
			 struct raster_affine *a)
{
	int err = 0;

	if (l->hinting == TEXT_HINT_LIGHT) {
		err = font_outline_hinted(f, id, l->size, hinted);
		*o = hinted;
		*a = outline_map(1.0, l->m, x, y);
	} else {
		*o = font_outline(f, id, &err);
		*a = outline_map(l->size / f->upem, l->m, x, y);
	}
	return err;
}

/* The coverage of o mapped by a into mask, its curves flattened as outline_flatten says. */
static int coverage_of(struct text_engine *e, struct raster_ctx *ctx, struct raster_mask *mask,
		       const struct outline *o, const struct raster_affine *a)
{
	struct glyph_poly g;
	int err = outline_flatten(e, o, a, &g);

	if (err == 1)
		return raster_path_coverage(ctx, mask, &o->path, a, RASTER_FILL_NONZERO);
	return err ? err : raster_polygon_coverage(ctx, mask, g.pts, g.counts, g.ncontours,
						   RASTER_FILL_NONZERO);
}

/* The mask of p made into a new cache entry; NULL when the cache cannot hold it. */
static struct glyph_entry *make_mask(struct text_engine *e, struct raster_ctx *ctx,
				     const struct text_layout *l, const struct plan *p, int *err)
{
	const struct layout_glyph *lg = p->g;
	/* rows of whole words of four: the blit's four-pixel steps need no scalar tail */
	int32_t w = (lg->mask.x1 - lg->mask.x0 + 3) & ~3, h = lg->mask.y1 - lg->mask.y0;
	struct text_font *f = (struct text_font *)(lg->fallback ? l->fallback : l->font);
	const struct outline *o;
	struct raster_affine a;
	struct outline hinted;
	struct raster_mask mask;
	struct glyph_key key;
	struct glyph_entry *g;

	*err = 0;
	layout_key(l, lg, &key);
	g = cache_insert(&e->cache, &key, lg->hash, lg->mask.x0, lg->mask.y0, w, h);
	if (!g)
		return NULL;
	*err = glyph_outline(f, l, lg->id, (double)(lg->qx & 3) / 4 - lg->mask.x0,
			     (double)(lg->qy & 3) / 4 - lg->mask.y0, &hinted, &o, &a);
	mask = (struct raster_mask){g->a, w, h, w};
	if (!*err)
		*err = coverage_of(e, ctx, &mask, o, &a);
	if (*err) {
		cache_remove(&e->cache, g);
		return NULL;
	}
	return g;
}

static int fill_direct(struct text_engine *e, struct raster_ctx *ctx, struct raster_surface *s,
		       const struct text_layout *l, const struct plan *p,
		       const struct raster_style *style)
{
	const struct layout_glyph *lg = p->g;
	struct text_font *f = (struct text_font *)(lg->fallback ? l->fallback : l->font);
	struct raster_style exact = *style;
	const struct outline *o;
	struct glyph_poly g;
	struct raster_affine a;
	struct outline hinted;
	int err = glyph_outline(f, l, lg->id, p->ix + (double)(lg->qx & 3) / 4,
				p->iy + (double)(lg->qy & 3) / 4, &hinted, &o, &a);

	if (err)
		return err;
	exact.aa = RASTER_AA_EXACT;
	exact.rule = RASTER_FILL_NONZERO;
	exact.method = RASTER_METHOD_SCANLINE;
	err = outline_flatten(e, o, &a, &g);
	if (err == 1)
		return raster_fill_path(ctx, s, &o->path, &a, &exact);
	return err ? err : raster_fill_polygon(ctx, s, g.pts, g.counts, g.ncontours, &exact);
}

/*
 * Cached masks waiting to be blitted by one raster_draw_coverages (its
 * checks made once for them all), glyphs first .. first + n - 1 of the
 * layout. Every mask is an entry of the cache: the queue is drawn before
 * the cache changes (a mask made, which may let others go).
 */
#define QUEUE 64

struct queue {
	struct raster_placed_mask m[QUEUE];
	uint32_t n, first;
};

/* The queue drawn and emptied; on an error *next names its first glyph (none of it drawn). */
static int flush(struct raster_ctx *ctx, struct raster_surface *s, struct queue *q,
		 const struct raster_style *style, uint32_t *next)
{
	int err = q->n ? raster_draw_coverages(ctx, s, q->m, q->n, style) : 0;

	if (err)
		*next = q->first;
	q->n = 0;
	return err;
}

/*
 * Glyph i of p drawn, or queued when its mask is cached (through a target
 * each is drawn at once: a target's error then names its glyph).
 */
static int draw_glyph(struct text_engine *e, struct raster_ctx *ctx, struct raster_surface *s,
		      const struct text_layout *l, const struct plan *p, uint32_t i,
		      const struct raster_style *style, struct queue *q, uint32_t *next)
{
	struct glyph_entry *g = p->entry;
	int err = 0;

	if (!p->visible)
		return 0;
	if (g) {
		cache_touch(&e->cache, g);
	} else {
		err = flush(ctx, s, q, style, next);
		if (!err && p->cacheable) {
			e->cache.misses++;
			g = make_mask(e, ctx, l, p, &err);
		}
		if (err)
			return err;
	}
	if (!g)
		return fill_direct(e, ctx, s, l, p, style);
	if (!q->n)
		q->first = i;
	q->m[q->n++] = (struct raster_placed_mask){{g->a, g->w, g->h, g->w},
						   p->ix + g->x0, p->iy + g->y0};
	return q->n == QUEUE || s->target ? flush(ctx, s, q, style, next) : 0;
}

int text_draw(struct text_engine *e, struct raster_ctx *ctx, struct raster_surface *s,
	      const struct text_layout *l, const struct raster_style *style, uint32_t *next,
	      uint64_t budget)
{
	struct raster_rect box;
	struct queue q = {.n = 0};
	uint64_t spent = 0;
	uint32_t first;
	struct plan p;

	if (!e || !ctx || !s || !l || !style || !next || l->e != e || *next > l->count ||
	    raster_surface_check(s) || raster_style_check(style) ||
	    (s->target && raster_target_check(s->target, s->width, s->height)))
		return -EINVAL;
	box = raster_surface_box(s);
	first = *next;
	for (uint32_t i = first; i < l->count; i++) {
		int err;

		plan_glyph(e, l, i, box, s->target, &p);
		if (i > first && p.cost > budget - spent)
			break;
		spent += p.cost < budget - spent ? p.cost : budget - spent;
		err = draw_glyph(e, ctx, s, l, &p, i, style, &q, next);
		if (err)
			return err;
		*next = i + 1;
	}
	return flush(ctx, s, &q, style, next);
}
