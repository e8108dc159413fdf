/* SPDX-License-Identifier: MIT */
/*
 * The glyph cache: coverage masks by (font, glyph, size, matrix, hinting,
 * quarter position) in chained buckets, on a list from most to least
 * recently used. Its bytes (entries with their pixels, the bucket array)
 * never pass its bound: the least recently used masks go first to make
 * room, and a mask that would not fit alone is not held. An entry's memory
 * is of a size class (four a doubling, so at most a quarter more than it
 * needs), and what entries let go keep, within the bound, is kept for the
 * next entries of their class: a cache refilled after it is emptied, or
 * replacing old masks by new ones, writes memory it wrote before instead
 * of the fresh pages that the C library hands back to the kernel and gets
 * again (a page fault for every 4 KiB written).
 */
#include <stdlib.h>
#include <string.h>

#include "engine.h"

#define MIN_BUCKETS 256u

void cache_init(struct glyph_cache *c, size_t max)
{
	*c = (struct glyph_cache){.max = max};
}

/* The size class of an entry of need bytes (need > 0) and, in *k, its index. */
static size_t class_of(size_t need, unsigned *k)
{
	unsigned e = 63u - (unsigned)__builtin_clzll(need < 64 ? 64 : need);	/* >= 6 */
	size_t unit = (size_t)1 << (e - 2), size = (need + unit - 1) & ~(unit - 1);

	e = 63u - (unsigned)__builtin_clzll(size);	/* size is 4 .. 7 of its own units */
	*k = (e - 6) * 4 + (unsigned)(size >> (e - 2)) - 4;
	return size;
}

/* Spares let go, the largest first, till size more bytes fit the bound; whether they do. */
static bool spares_fit(struct glyph_cache *c, size_t size)
{
	for (unsigned k = CACHE_CLASSES; k-- > 0 && c->bytes + c->spare_bytes + size > c->max;)
		while (c->spare[k] && c->bytes + c->spare_bytes + size > c->max) {
			struct glyph_entry *g = c->spare[k];

			c->spare[k] = g->next;
			c->spare_bytes -= cache_entry_bytes(g->w, g->h);
			free(g);
		}
	return c->bytes + c->spare_bytes + size <= c->max;
}

/* Memory of class k, size bytes, for an entry: a spare, or new; NULL when it does not fit. */
static struct glyph_entry *class_take(struct glyph_cache *c, unsigned k, size_t size)
{
	struct glyph_entry *g = c->spare[k];

	if (g) {
		c->spare[k] = g->next;
		c->spare_bytes -= size;
		return g;
	}
	return spares_fit(c, size) ? malloc(size) : NULL;
}

/* Entry g's memory kept as a spare of its class. */
static void class_keep(struct glyph_cache *c, struct glyph_entry *g)
{
	unsigned k;
	size_t size = cache_entry_bytes(g->w, g->h);

	class_of(size, &k);
	g->next = c->spare[k];
	c->spare[k] = g;
	c->spare_bytes += size;
}

void cache_clear(struct glyph_cache *c)
{
	struct glyph_entry *g = c->newest, *older;

	for (; g; g = older) {
		older = g->older;
		class_keep(c, g);
	}
	c->newest = c->oldest = NULL;
	c->count = 0;
	if (c->buckets)
		memset(c->buckets, 0, (size_t)c->nbuckets * sizeof(*c->buckets));
	c->bytes = (size_t)c->nbuckets * sizeof(*c->buckets);
}

void cache_fini(struct glyph_cache *c)
{
	cache_clear(c);
	for (unsigned k = 0; k < CACHE_CLASSES; k++)
		while (c->spare[k]) {
			struct glyph_entry *g = c->spare[k];

			c->spare[k] = g->next;
			free(g);
		}
	c->spare_bytes = 0;
	free(c->buckets);
	c->buckets = NULL;
	c->nbuckets = 0;
	c->bytes = 0;
}

static uint64_t mix(uint64_t h, uint64_t v)
{
	h ^= v;
	h *= 0x9e3779b97f4a7c15ull;
	return h ^ (h >> 29);
}

static uint64_t bits(double d)
{
	uint64_t u;

	memcpy(&u, &d, sizeof(u));
	return u;
}

uint64_t cache_hash(const struct glyph_key *k)
{
	uint64_t h = mix(0x243f6a8885a308d3ull, k->font | (uint64_t)k->glyph << 32);

	h = mix(h, bits(k->size));
	for (int i = 0; i < 4; i++)
		h = mix(h, bits(k->m[i]));
	return mix(h, k->hinting | (uint64_t)k->qx << 8 | (uint64_t)k->qy << 16);
}

static bool same(const struct glyph_key *a, const struct glyph_key *b)
{
	return a->glyph == b->glyph && a->qx == b->qx && a->qy == b->qy && a->font == b->font &&
	       a->size == b->size && a->m[0] == b->m[0] && a->m[1] == b->m[1] &&
	       a->m[2] == b->m[2] && a->m[3] == b->m[3] && a->hinting == b->hinting;
}

const struct glyph_entry *cache_peek(const struct glyph_cache *c, const struct glyph_key *k,
				     uint64_t hash)
{
	if (!c->nbuckets)
		return NULL;
	for (struct glyph_entry *g = c->buckets[hash & (c->nbuckets - 1)]; g; g = g->next)
		if (g->hash == hash && same(&g->key, k))
			return g;
	return NULL;
}

static void unlink_lru(struct glyph_cache *c, struct glyph_entry *g)
{
	if (g->newer)
		g->newer->older = g->older;
	else
		c->newest = g->older;
	if (g->older)
		g->older->newer = g->newer;
	else
		c->oldest = g->newer;
}

static void push_newest(struct glyph_cache *c, struct glyph_entry *g)
{
	g->newer = NULL;
	g->older = c->newest;
	if (c->newest)
		c->newest->newer = g;
	else
		c->oldest = g;
	c->newest = g;
}

void cache_touch(struct glyph_cache *c, struct glyph_entry *g)
{
	c->hits++;
	if (c->newest != g) {
		unlink_lru(c, g);
		push_newest(c, g);
	}
}

size_t cache_entry_bytes(int32_t w, int32_t h)
{
	unsigned k;

	return class_of(sizeof(struct glyph_entry) + (size_t)w * (size_t)h, &k);
}

void cache_remove(struct glyph_cache *c, struct glyph_entry *g)
{
	struct glyph_entry **p = &c->buckets[g->hash & (c->nbuckets - 1)];

	while (*p != g)
		p = &(*p)->next;
	*p = g->next;
	unlink_lru(c, g);
	c->bytes -= cache_entry_bytes(g->w, g->h);
	c->count--;
	class_keep(c, g);
}

/* Let the least recent entries go until need more bytes fit; false if they cannot. */
static bool make_room(struct glyph_cache *c, size_t need)
{
	if (need > c->max)
		return false;
	while (c->bytes > c->max - need && c->oldest)
		cache_remove(c, c->oldest);
	return c->bytes <= c->max - need;
}

/* Twice the buckets (or the first ones), rehashed; false when they do not fit. */
static bool grow_buckets(struct glyph_cache *c)
{
	uint32_t n = c->nbuckets ? 2 * c->nbuckets : MIN_BUCKETS;
	size_t add = (size_t)(n - c->nbuckets) * sizeof(*c->buckets);
	struct glyph_entry **b;

	if (n == 0 || !make_room(c, add) || !spares_fit(c, add))
		return false;
	b = calloc(n, sizeof(*b));
	if (!b)
		return false;
	for (struct glyph_entry *g = c->newest; g; g = g->older) {
		g->next = b[g->hash & (n - 1)];
		b[g->hash & (n - 1)] = g;
	}
	free(c->buckets);
	c->buckets = b;
	c->nbuckets = n;
	c->bytes += add;
	return true;
}

struct glyph_entry *cache_insert(struct glyph_cache *c, const struct glyph_key *k, uint64_t hash,
				 int32_t x0, int32_t y0, int32_t w, int32_t h)
{
	size_t need = cache_entry_bytes(w, h);
	struct glyph_entry *g;
	unsigned cls;

	if (c->count >= c->nbuckets && !grow_buckets(c) && !c->nbuckets)
		return NULL;
	if (!make_room(c, need))
		return NULL;
	class_of(need, &cls);
	g = class_take(c, cls, need);
	if (!g)
		return NULL;
	*g = (struct glyph_entry){.key = *k, .hash = hash, .x0 = x0, .y0 = y0, .w = w, .h = h};
	g->next = c->buckets[hash & (c->nbuckets - 1)];
	c->buckets[hash & (c->nbuckets - 1)] = g;
	push_newest(c, g);
	c->bytes += need;
	c->count++;
	return g;
}

void cache_drop_font(struct glyph_cache *c, uint32_t font)
{
	struct glyph_entry *g = c->newest, *older;

	for (; g; g = older) {
		older = g->older;
		if (g->key.font == font)
			cache_remove(c, g);
	}
}
