/* SPDX-License-Identifier: MIT */
/*
 * The tessellation's sweep in y. Events are the edges' ends and the points
 * where two edges cross; between two events no edges cross, so the active
 * edges, in x order, bound the regions of the slab, and each region's
 * winding number is its left edge's: the sum of the dirs up to it.
 *
 * The active edges are a skip list (expected O(log n) search), ordered by x
 * at the sweep line. Crossings are found the way Bentley and Ottmann do,
 * between neighbours only, and kept in a heap: a pair is said to cross when
 * its x order is inverted where the first of the two ends, so the decision
 * rests on two evaluated xs, never on a computed intersection, and a pair
 * swaps at most once while both are active. Each node remembers where the
 * region to its right began; the region is closed (and kept when inside)
 * only when its left or right edge or its winding number changes, so a
 * region that goes on between the same two edges is one trapezoid, and a
 * simple polygon gives O(n) of them. All in O((n + k) log n) for k crossings.
 *
 * Ends at the same y are handled line by line: the edges that end there
 * leave, those that start there join, and each node that joined or whose
 * left neighbour left is marked. The x order of the active edges at the
 * sweep line may disagree with the list's by rounding, so the winding
 * numbers are then brought up to date by list order alone: the marked
 * nodes are sorted by their rank in the list (each link knows how many
 * nodes it spans), and from each one the numbers are set rightwards as far
 * as nodes are marked or change (they change past the last mark only under
 * a horizontal edge, whose crossings with other edges they are), so many
 * points on one line do not cost a walk over the whole line each.
 */
#include <math.h>
#include <stdlib.h>

#include "tessellate.h"

#define MAX_LEVEL 20
#define NIL UINT32_MAX
#define HEAD 0u
#define LINK_SIZE 3	/* next, prev and span of each level */

/* A skip list node: an active edge and the region right of it. */
struct node {
	double top;		/* where that region began */
	int64_t w;		/* its winding number */
	uint32_t edge, link;	/* link: its LINK_SIZE * height entries in links */
	uint32_t height;
	bool marked;		/* its winding number is to be set on this line */
};

/* A marked node and its position in the list. */
struct site {
	uint32_t rank, node;
};

/* Edges a (left) and b (right) cross at y. */
struct crossing {
	double y;
	uint32_t a, b;
};

/* One end of an edge; ends before starts at the same point. */
struct end {
	double y, x;
	uint32_t edge, last;
};

struct sweep {
	struct tess_edge *e;
	struct node *nd;
	uint32_t *ln;
	uint32_t free;		/* unused nodes, chained through edge */
	struct raster_ctx *ctx;
	struct site *sites;
	size_t nheap, ntraps, nsites;
	double y;
	bool evenodd;
	int err;
};

bool tess_edge_set(struct tess_edge *e, double ax, double ay, double bx, double by)
{
	if (ay == by)
		return false;
	e->dir = ay < by ? 1 : -1;
	e->x0 = ay < by ? ax : bx;
	e->y0 = ay < by ? ay : by;
	e->x1 = ay < by ? bx : ax;
	e->y1 = ay < by ? by : ay;
	e->node = NIL;
	return true;
}

double tess_edge_x(const struct tess_edge *e, double y)
{
	if (y <= e->y0)
		return e->x0;
	if (y >= e->y1)
		return e->x1;

	double x = e->x0 + (y - e->y0) / (e->y1 - e->y0) * (e->x1 - e->x0);

	return fmin(fmax(x, fmin(e->x0, e->x1)), fmax(e->x0, e->x1));
}

static uint32_t *next_at(const struct sweep *s, uint32_t u, uint32_t l)
{
	return &s->ln[s->nd[u].link + LINK_SIZE * l];
}

static uint32_t *prev_at(const struct sweep *s, uint32_t u, uint32_t l)
{
	return &s->ln[s->nd[u].link + LINK_SIZE * l + 1];
}

/* How many level 0 steps the level l link of u takes (to NIL: the nodes after u, plus one). */
static uint32_t *span_at(const struct sweep *s, uint32_t u, uint32_t l)
{
	return &s->ln[s->nd[u].link + LINK_SIZE * l + 2];
}

static uint32_t next0(const struct sweep *s, uint32_t u)
{
	return *next_at(s, u, 0);
}

static const struct tess_edge *edge_of(const struct sweep *s, uint32_t u)
{
	return &s->e[s->nd[u].edge];
}

static bool inside(const struct sweep *s, int64_t w)
{
	return s->evenodd ? (w & 1) : w != 0;
}

/* Ends the region right of u at the sweep line, keeping it when inside. */
static void close_region(struct sweep *s, uint32_t u)
{
	uint32_t v = next0(s, u);
	struct node *n = &s->nd[u];

	if (u != HEAD && v != NIL && n->top < s->y && inside(s, n->w) && !s->err) {
		struct raster_buf *b = &s->ctx->tess_traps;

		if (raster_buf_reserve(b, (s->ntraps + 1) * sizeof(struct tess_trap))) {
			s->err = raster_mem_error(&s->ctx->mem);
		} else {
			((struct tess_trap *)b->data)[s->ntraps++] =
				(struct tess_trap){ n->edge, s->nd[v].edge, n->top, s->y };
		}
	}
	n->top = s->y;
}

static bool heap_less(const struct crossing *h, size_t i, size_t j)
{
	return h[i].y < h[j].y;
}

static void heap_swap(struct crossing *h, size_t i, size_t j)
{
	struct crossing t = h[i];

	h[i] = h[j];
	h[j] = t;
}

static void heap_push(struct sweep *s, struct crossing c)
{
	struct raster_buf *b = &s->ctx->tess_heap;

	if (raster_buf_reserve(b, (s->nheap + 1) * sizeof(c))) {
		s->err = raster_mem_error(&s->ctx->mem);
		return;
	}

	struct crossing *h = b->data;
	size_t i = s->nheap++;

	h[i] = c;
	for (; i > 0 && heap_less(h, i, (i - 1) / 2); i = (i - 1) / 2)
		heap_swap(h, i, (i - 1) / 2);
}

static struct crossing heap_pop(struct sweep *s)
{
	struct crossing *h = s->ctx->tess_heap.data, top = h[0];
	size_t n = --s->nheap, i = 0;

	h[0] = h[n];
	for (;;) {
		size_t m = i, l = 2 * i + 1, r = l + 1;

		if (l < n && heap_less(h, l, m))
			m = l;
		if (r < n && heap_less(h, r, m))
			m = r;
		if (m == i)
			return top;
		heap_swap(h, i, m);
		i = m;
	}
}

/* b - a in x where the first of edges a and b ends, and that y. */
static double gap_at_end(const struct tess_edge *a, const struct tess_edge *b, double *y)
{
	*y = fmin(a->y1, b->y1);
	return tess_edge_x(b, *y) - tess_edge_x(a, *y);
}

/* Schedules the crossing of neighbours u (left) and v when their order inverts. */
static void check_pair(struct sweep *s, uint32_t u, uint32_t v)
{
	if (u == HEAD || v == NIL)
		return;

	const struct tess_edge *a = edge_of(s, u), *b = edge_of(s, v);
	double y1, d1 = gap_at_end(a, b, &y1);

	if (!(d1 < 0))
		return;

	double d0 = tess_edge_x(b, s->y) - tess_edge_x(a, s->y);
	double t = d0 > 0 ? d0 / (d0 - d1) : 0;
	double y = fmin(fmax(s->y + t * (y1 - s->y), s->y), y1);

	heap_push(s, (struct crossing){ y, s->nd[u].edge, s->nd[v].edge });
}

/* Swaps the edges of neighbours that cross, unless the crossing is stale. */
static void cross(struct sweep *s, struct crossing c)
{
	uint32_t u = s->e[c.a].node, v = s->e[c.b].node;
	double y1;

	if (u == NIL || v == NIL || next0(s, u) != v ||
	    !(gap_at_end(&s->e[c.a], &s->e[c.b], &y1) < 0))
		return;
	s->y = fmax(s->y, c.y);

	uint32_t p = *prev_at(s, u, 0);

	close_region(s, p);
	close_region(s, u);
	close_region(s, v);
	s->nd[u].edge = c.b;
	s->nd[v].edge = c.a;
	s->e[c.b].node = u;
	s->e[c.a].node = v;
	s->nd[u].w = s->nd[p].w + s->e[c.b].dir;
	s->nd[v].w = s->nd[u].w + s->e[c.a].dir;
	check_pair(s, p, u);
	check_pair(s, v, next0(s, v));
}

/* Whether node u lies before edge e at y: left of its top, or through it and left of e below. */
static bool before(const struct sweep *s, uint32_t u, const struct tess_edge *e, double y)
{
	const struct tess_edge *f = edge_of(s, u);
	double x = tess_edge_x(f, y);

	if (x != e->x0)
		return x < e->x0;
	return (f->x1 - f->x0) * (e->y1 - e->y0) <= (e->x1 - e->x0) * (f->y1 - f->y0);
}

/* The last node before e at every level (update) and their ranks. */
static void find(const struct sweep *s, const struct tess_edge *e, double y, uint32_t *update,
		 uint32_t *rank)
{
	uint32_t u = HEAD, r = 0;

	for (uint32_t l = MAX_LEVEL; l-- > 0;) {
		uint32_t v;

		while ((v = *next_at(s, u, l)) != NIL && before(s, v, e, y)) {
			r += *span_at(s, u, l);
			u = v;
		}
		update[l] = u;
		rank[l] = r;
	}
}

/* The position of u in the list (HEAD's is 0), climbing back to HEAD. */
static uint32_t rank_of(const struct sweep *s, uint32_t u)
{
	uint32_t r = 0;

	while (u != HEAD) {
		uint32_t l = s->nd[u].height - 1;

		u = *prev_at(s, u, l);
		r += *span_at(s, u, l);
	}
	return r;
}

/* Marks u, to have its winding number set once the line is done. */
static void mark(struct sweep *s, uint32_t u)
{
	if (u == NIL || s->nd[u].marked)
		return;
	s->nd[u].marked = true;
	s->sites[s->nsites++] = (struct site){ 0, u };
}

static void insert_edge(struct sweep *s, uint32_t edge, double y)
{
	uint32_t update[MAX_LEVEL], rank[MAX_LEVEL], u = s->free;
	struct node *n = &s->nd[u];

	s->free = n->edge;
	find(s, &s->e[edge], y, update, rank);
	close_region(s, update[0]);
	n->edge = edge;
	n->top = y;
	n->marked = false;
	s->e[edge].node = u;
	for (uint32_t l = 0; l < MAX_LEVEL; l++) {
		uint32_t *span = span_at(s, update[l], l), v = *next_at(s, update[l], l);
		uint32_t d = rank[0] + 1 - rank[l];

		if (l >= n->height) {
			++*span;
			continue;
		}
		*span_at(s, u, l) = *span + 1 - d;
		*span = d;
		*next_at(s, u, l) = v;
		*prev_at(s, u, l) = update[l];
		*next_at(s, update[l], l) = u;
		if (v != NIL)
			*prev_at(s, v, l) = u;
	}
	mark(s, u);
}

static void remove_edge(struct sweep *s, uint32_t edge)
{
	uint32_t u = s->e[edge].node, p = u;

	close_region(s, *prev_at(s, u, 0));
	close_region(s, u);
	for (uint32_t l = 0; l < MAX_LEVEL; l++) {
		if (l >= s->nd[u].height) {
			while (s->nd[p].height <= l)
				p = *prev_at(s, p, s->nd[p].height - 1);
			--*span_at(s, p, l);
			continue;
		}
		uint32_t v = *next_at(s, u, l);

		p = *prev_at(s, u, l);
		*next_at(s, p, l) = v;
		*span_at(s, p, l) += *span_at(s, u, l) - 1;
		if (v != NIL)
			*prev_at(s, v, l) = p;
	}
	s->nd[u].marked = false;
	mark(s, next0(s, u));
	s->e[edge].node = NIL;
	s->nd[u].edge = s->free;
	s->free = u;
}

static int site_cmp(const void *pa, const void *pb)
{
	const struct site *a = pa, *b = pb;

	return (a->rank > b->rank) - (a->rank < b->rank);
}

/*
 * Sets the winding numbers from the marked node u rightwards, as far as
 * nodes are marked or change, and schedules the crossings of the marked
 * nodes with their neighbours.
 */
static void settle(struct sweep *s, uint32_t u)
{
	int64_t w = s->nd[*prev_at(s, u, 0)].w;

	for (; u != NIL; u = next0(s, u)) {
		struct node *n = &s->nd[u];
		int64_t uw = w + edge_of(s, u)->dir;
		uint32_t v = next0(s, u);

		if (!n->marked && uw == n->w)
			return;
		if (n->marked) {
			check_pair(s, *prev_at(s, u, 0), u);
			if (v == NIL || !s->nd[v].marked)
				check_pair(s, u, v);
		}
		if (uw != n->w)
			close_region(s, u);
		n->w = uw;
		n->marked = false;
		w = uw;
	}
}

/* The ends ends[i, j), all on one line. */
static void line(struct sweep *s, const struct end *ends, size_t i, size_t j)
{
	size_t live = 0;

	s->nsites = 0;
	for (size_t m = i; m < j; m++) {
		if (ends[m].last)
			remove_edge(s, ends[m].edge);
		else
			insert_edge(s, ends[m].edge, ends[m].y);
	}
	for (size_t m = 0; m < s->nsites; m++) {
		uint32_t u = s->sites[m].node;

		if (s->nd[u].marked)
			s->sites[live++] = (struct site){ rank_of(s, u), u };
	}
	if (live > 1)
		qsort(s->sites, live, sizeof(struct site), site_cmp);
	for (size_t m = 0; m < live; m++) {
		if (s->nd[s->sites[m].node].marked)
			settle(s, s->sites[m].node);
	}
}

static int end_cmp(const void *pa, const void *pb)
{
	const struct end *a = pa, *b = pb;

	if (a->y != b->y)
		return a->y < b->y ? -1 : 1;
	if (a->x != b->x)
		return a->x < b->x ? -1 : 1;
	return (int)b->last - (int)a->last;
}

/* Node heights, geometric with ratio 1/4 (xorshift64: the same list every run). */
static uint32_t set_heights(struct node *nd, uint32_t n)
{
	uint64_t r = 0x9e3779b97f4a7c15u;
	uint32_t links = 0;

	for (uint32_t i = 0; i <= n; i++) {
		uint32_t h = 1;

		r ^= r << 13, r ^= r >> 7, r ^= r << 17;
		for (uint64_t bits = r; h < MAX_LEVEL && !(bits & 3); bits >>= 2)
			h++;
		nd[i] = (struct node){ .height = i == HEAD ? MAX_LEVEL : h, .link = links,
				       .edge = i + 1 <= n ? i + 1 : NIL };
		links += LINK_SIZE * nd[i].height;
	}
	return links;
}

static int setup(struct sweep *s, uint32_t n, struct end **ends)
{
	struct raster_ctx *ctx = s->ctx;

	if (n > (UINT32_MAX - LINK_SIZE * MAX_LEVEL) / (LINK_SIZE * MAX_LEVEL) ||
	    raster_buf_reserve(&ctx->tess_nodes, ((size_t)n + 1) * sizeof(struct node)) ||
	    raster_buf_reserve(&ctx->tess_ends, 2 * (size_t)n * sizeof(struct end)) ||
	    raster_buf_reserve(&ctx->tess_sites, 2 * (size_t)n * sizeof(struct site)))
		return raster_mem_error(&ctx->mem);
	s->nd = ctx->tess_nodes.data;
	s->sites = ctx->tess_sites.data;

	uint32_t links = set_heights(s->nd, n);

	if (raster_buf_reserve(&ctx->tess_links, (size_t)links * sizeof(uint32_t)))
		return raster_mem_error(&ctx->mem);
	s->ln = ctx->tess_links.data;
	for (uint32_t l = 0; l < MAX_LEVEL; l++) {
		*next_at(s, HEAD, l) = NIL;
		*span_at(s, HEAD, l) = 1;
	}
	s->nd[HEAD].w = 0;
	s->free = n ? 1 : NIL;
	*ends = ctx->tess_ends.data;
	for (uint32_t i = 0; i < n; i++) {
		(*ends)[2 * i] = (struct end){ s->e[i].y0, s->e[i].x0, i, 0 };
		(*ends)[2 * i + 1] = (struct end){ s->e[i].y1, s->e[i].x1, i, 1 };
	}
	if (n)
		qsort(*ends, 2 * (size_t)n, sizeof(struct end), end_cmp);
	return 0;
}

int tess_sweep(struct raster_ctx *ctx, uint32_t n, bool evenodd,
	       const struct tess_trap **traps, size_t *count)
{
	struct sweep s = { .e = ctx->tess_edges.data, .ctx = ctx, .evenodd = evenodd };
	struct end *ends;
	size_t i = 0, nends = 2 * (size_t)n;
	int err = setup(&s, n, &ends);

	if (err)
		return err;
	while (!s.err) {
		double yv = i < nends ? ends[i].y : INFINITY;

		if (s.nheap && ((struct crossing *)ctx->tess_heap.data)[0].y <= yv) {
			cross(&s, heap_pop(&s));
			continue;
		}
		if (i == nends)
			break;
		s.y = yv;

		size_t j = i;

		while (i < nends && ends[i].y == yv)
			i++;
		line(&s, ends, j, i);
	}
	*traps = ctx->tess_traps.data;
	*count = s.ntraps;
	return s.err;
}

unsigned tess_trap_triangles(const struct tess_edge *e, const struct tess_trap *t, int exp,
			     struct raster_triangle *out)
{
	const struct tess_edge *l = &e[t->left], *r = &e[t->right];
	struct raster_point p[4] = {
		{ tess_edge_x(l, t->y0), t->y0 }, { tess_edge_x(r, t->y0), t->y0 },
		{ tess_edge_x(r, t->y1), t->y1 }, { tess_edge_x(l, t->y1), t->y1 },
	};
	/*
	 * y0 < y1, so (0, 1, 2) and (0, 2, 3) have positive area where the
	 * width at y0 and at y1 is positive: compared, not multiplied by the
	 * height, a product that underflows to 0 for coordinates 2^-870.
	 */
	bool top = p[1].x > p[0].x, bottom = p[2].x > p[3].x;
	unsigned n = 0;

	for (int i = 0; i < 4; i++)
		p[i] = (struct raster_point){ ldexp(p[i].x, exp), ldexp(p[i].y, exp) };
	if (top)
		out[n++] = (struct raster_triangle){ p[0], p[1], p[2] };
	if (bottom)
		out[n++] = (struct raster_triangle){ p[0], p[2], p[3] };
	return n;
}
