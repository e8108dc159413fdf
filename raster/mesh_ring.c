/* SPDX-License-Identifier: MIT */
/*
 * The outline of a strip's triangles, for the coverage mask.
 *
 * The union of the triangles is what the mask must cover. Filled as one
 * polygon with a contour per triangle, each turned counter-clockwise, the
 * nonzero rule gives the union already, but every edge two triangles share
 * is then two edges of different contours meeting in every pixel along it,
 * which the exact fill resolves pixel by pixel (fill_overlap.c) at a cost
 * per pixel of the row's edges. So the edges are counted first: an edge
 * a -> b and an edge b -> a between the same two points add nothing to the
 * winding number anywhere and are both dropped. What is left (the mesh's
 * boundary, and edges where triangles overlap) has the same winding number
 * as all the triangles together, and every point has as many edges leaving
 * it as arriving, so the edges chain into closed rings: from a point, take
 * any unused edge leaving it, until the walk comes back to where it began
 * (the only point where it can get stuck).
 *
 * Points are the same when their double coordinates are, found by hashing;
 * triangles sharing a vertex index or only its position are treated alike.
 */
#include <string.h>

#include "mesh.h"

struct vslot {
	uint32_t id;		/* vertex id + 1; 0 empty */
};

struct eslot {
	uint32_t a, b;		/* a < b; a == UINT32_MAX empty */
	int32_t count;		/* edges a -> b less edges b -> a */
};

/* The tables' sizes for c corners: powers of two at least twice c. */
static uint32_t table_size(uint32_t c)
{
	uint32_t t = 16;

	while (t < 2 * c)
		t *= 2;
	return t;
}

/* The layout of the working space for n triangles. */
struct layout {
	size_t vid, slot, vtab, vxy, etab, head, next, to, pts, counts, total;
	uint32_t tv, te;
};

static size_t align8(size_t v)
{
	return (v + 7) & ~(size_t)7;
}

static struct layout layout_of(uint32_t n)
{
	struct layout l;
	size_t c = 3 * (size_t)n, at = 0;

	if (c > (1u << 30)) {	/* past 32-bit tables: more than any buffer gets */
		l.total = SIZE_MAX;
		return l;
	}
	l.tv = table_size((uint32_t)c);
	l.te = l.tv;
	l.vid = at, at = align8(at + c * sizeof(uint32_t));
	l.slot = at, at = align8(at + c * sizeof(uint32_t));
	l.vtab = at, at = align8(at + l.tv * sizeof(struct vslot));
	l.vxy = at, at = align8(at + c * sizeof(struct raster_point));
	l.etab = at, at = align8(at + l.te * sizeof(struct eslot));
	l.head = at, at = align8(at + c * sizeof(uint32_t));
	l.next = at, at = align8(at + c * sizeof(uint32_t));
	l.to = at, at = align8(at + c * sizeof(uint32_t));
	l.pts = at, at = align8(at + c * sizeof(struct raster_point));
	l.counts = at, at = align8(at + c * sizeof(uint32_t));
	l.total = at;
	return l;
}

size_t mesh_ring_bytes(uint32_t n)
{
	return layout_of(n).total;
}

/* Multiplicative hashes: the high half of a product by an odd constant. */
static uint32_t hash2(uint64_t a, uint64_t b)
{
	return (uint32_t)(((a * 0x9e3779b97f4a7c15ull) ^ b) * 0xc2b2ae3d27d4eb4full >> 32);
}

static uint64_t bits_of(double v)
{
	uint64_t b;

	v += 0.0;	/* -0 and +0 are the same point */
	memcpy(&b, &v, sizeof(b));
	return b;
}

/* The id of point (x, y), added when new. */
static uint32_t vertex_id(struct vslot *tab, uint32_t mask, struct raster_point *xy, uint32_t *nv,
			  double x, double y)
{
	uint64_t bx = bits_of(x), by = bits_of(y);
	uint32_t h = hash2(bx, by) & mask;

	for (;; h = (h + 1) & mask) {
		uint32_t id = tab[h].id;

		if (!id) {
			xy[*nv] = (struct raster_point){ x + 0.0, y + 0.0 };
			tab[h].id = ++*nv;
			return *nv - 1;
		}
		if (bits_of(xy[id - 1].x) == bx && bits_of(xy[id - 1].y) == by)
			return id - 1;
	}
}

/* Counts edge u -> v; returns its slot. */
static uint32_t add_edge(struct eslot *tab, uint32_t mask, uint32_t u, uint32_t v)
{
	uint32_t a = u < v ? u : v, b = u < v ? v : u;
	uint32_t h = hash2(a, b) & mask;

	for (;; h = (h + 1) & mask) {
		if (tab[h].a == UINT32_MAX) {
			tab[h] = (struct eslot){ a, b, 0 };
			break;
		}
		if (tab[h].a == a && tab[h].b == b)
			break;
	}
	tab[h].count += u < v ? 1 : -1;
	return h;
}

void mesh_ring_build(void *work, const struct mesh *m, const uint32_t *act, uint32_t n,
		     const struct raster_point **pts, const uint32_t **counts, uint32_t *nrings,
		     uint8_t *border)
{
	struct layout l = layout_of(n);
	char *w = work;
	uint32_t *vid = (uint32_t *)(w + l.vid), *head = (uint32_t *)(w + l.head);
	uint32_t *slot = (uint32_t *)(w + l.slot);
	uint32_t *next = (uint32_t *)(w + l.next), *to = (uint32_t *)(w + l.to);
	uint32_t *cnt = (uint32_t *)(w + l.counts);
	struct vslot *vtab = (struct vslot *)(w + l.vtab);
	struct eslot *etab = (struct eslot *)(w + l.etab);
	struct raster_point *xy = (struct raster_point *)(w + l.vxy);
	struct raster_point *out = (struct raster_point *)(w + l.pts);
	uint32_t nv = 0, ne = 0, np = 0, nr = 0;

	memset(vtab, 0, l.tv * sizeof(*vtab));
	memset(etab, 0xff, l.te * sizeof(*etab));
	for (uint32_t i = 0; i < n; i++) {
		const struct mesh_tri *t = &m->tri[act[i]];

		for (int k = 0; k < 3; k++) {
			const struct raster_vertex *v = &m->vx[t->v[k]];

			vid[3 * i + (uint32_t)k] = vertex_id(vtab, l.tv - 1, xy, &nv, v->x, v->y);
		}
		if (t->flip) {
			uint32_t s = vid[3 * i + 1];

			vid[3 * i + 1] = vid[3 * i + 2];
			vid[3 * i + 2] = s;
		}
		for (uint32_t k = 0; k < 3; k++) {
			uint32_t u = vid[3 * i + k], v = vid[3 * i + (k + 1) % 3];

			slot[3 * i + k] = u != v ? add_edge(etab, l.te - 1, u, v) : UINT32_MAX;
		}
	}
	for (uint32_t i = 0; i < n; i++) {
		border[i] = 0;
		for (uint32_t k = 0; k < 3; k++)
			border[i] |= slot[3 * i + k] != UINT32_MAX && etab[slot[3 * i + k]].count != 0;
	}
	/* the edges left, each slot once (its count is spent), in the triangles' order */
	memset(head, 0xff, nv * sizeof(*head));
	for (uint32_t i = 0; i < 3 * n; i++) {
		if (slot[i] == UINT32_MAX)
			continue;

		struct eslot *e = &etab[slot[i]];

		for (int32_t c = e->count; c != 0; c += c > 0 ? -1 : 1) {
			uint32_t from = c > 0 ? e->a : e->b;

			to[ne] = c > 0 ? e->b : e->a;
			next[ne] = head[from];
			head[from] = ne++;
		}
		e->count = 0;
	}
	for (uint32_t s = 0; s < nv; s++) {
		while (head[s] != UINT32_MAX) {
			uint32_t cur = s, start = np;

			while (head[cur] != UINT32_MAX) {
				uint32_t e = head[cur];

				head[cur] = next[e];
				out[np++] = xy[cur];
				cur = to[e];
			}
			cnt[nr++] = np - start;
		}
	}
	*pts = out;
	*counts = cnt;
	*nrings = nr;
}
