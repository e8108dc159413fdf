/* SPDX-License-Identifier: MIT */
/* A client's textures: texel conversion, inline and memfd textures, mip levels, the table. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "band.h"
#include "memfd.h"
#include "textures.h"

/* round(x / 255) for x in 0 .. 255 * 255, exactly. */
static inline uint32_t div255(uint32_t x)
{
	x += 128;
	return (x + (x >> 8)) >> 8;
}

static uint32_t premultiply(uint32_t argb)
{
	uint32_t a = argb >> 24;

	if (a == 255)
		return argb;
	return a << 24 | div255((argb >> 16 & 255) * a) << 16 | div255((argb >> 8 & 255) * a) << 8 |
	       div255((argb & 255) * a);
}

/* A premultiplied texel with every channel at most its alpha. */
static uint32_t clamp_premultiplied(uint32_t p)
{
	uint32_t a = p >> 24, out = a << 24;

	for (int s = 0; s < 24; s += 8) {
		uint32_t c = p >> s & 255;

		out |= (c < a ? c : a) << s;
	}
	return out;
}

/* RGB565 to opaque ARGB32, each field's top bits repeated below it. */
static uint32_t from_rgb565(uint16_t v)
{
	uint32_t r = v >> 11, g = v >> 5 & 63, b = v & 31;

	return 0xff000000u | (r << 3 | r >> 2) << 16 | (g << 2 | g >> 4) << 8 | (b << 3 | b >> 2);
}

uint32_t texture_convert(uint32_t *dst, const uint8_t *src, uint32_t n, uint32_t format)
{
	uint32_t translucent = 0;

	for (uint32_t i = 0; i < n; i++) {
		uint32_t p;
		uint16_t v;

		switch (format) {
		case PROTO_TEXEL_ARGB8888:
			memcpy(&p, src + 4 * (size_t)i, 4);
			p = premultiply(p);
			break;
		case PROTO_TEXEL_ARGB8888_PREMUL:
			memcpy(&p, src + 4 * (size_t)i, 4);
			p = clamp_premultiplied(p);
			break;
		case PROTO_TEXEL_RGB565:
			memcpy(&v, src + 2 * (size_t)i, 2);
			p = from_rgb565(v);
			break;
		default:
			p = src[i] * 0x01010101u;
			break;
		}
		dst[i] = p;
		translucent += p >> 24 != 255;
	}
	return translucent;
}

uint64_t texture_convert_cost(uint32_t format, uint64_t n)
{
	double per = format == PROTO_TEXEL_ARGB8888	     ? BAND_COST_TEXEL_ARGB8888
		     : format == PROTO_TEXEL_ARGB8888_PREMUL ? BAND_COST_TEXEL_PREMUL
		     : format == PROTO_TEXEL_RGB565	     ? BAND_COST_TEXEL_RGB565
							     : BAND_COST_TEXEL_A8;

	return (uint64_t)ceil(per * (double)n);
}

static uint32_t count_translucent(const uint32_t *p, uint32_t n)
{
	uint32_t k = 0;

	for (uint32_t i = 0; i < n; i++)
		k += p[i] >> 24 != 255;
	return k;
}

uint64_t texture_texel_bytes(uint32_t w, uint32_t h)
{
	return 4 * (uint64_t)w * h;
}

/* A texture of w x h texels without any yet. */
static struct texture *texture_alloc(uint32_t id, uint32_t w, uint32_t h, uint32_t format)
{
	struct texture *t = calloc(1, sizeof(*t));

	if (!t)
		return NULL;
	t->id = id;
	t->format = format;
	t->tex.width = (int32_t)w;
	t->tex.height = (int32_t)h;
	return t;
}

/* Own w x h texels, counted as translucent as calloc leaves them. */
static int own_texels(struct texture *t)
{
	uint32_t w = (uint32_t)t->tex.width, h = (uint32_t)t->tex.height;

	t->texels = calloc((size_t)w * h, 4);
	if (!t->texels)
		return -ENOMEM;
	t->translucent = (uint64_t)w * h;
	t->tex.pixels = t->texels;
	t->tex.stride = (int32_t)w;
	return 0;
}

struct texture *texture_create(uint32_t id, uint32_t w, uint32_t h, uint32_t format)
{
	struct texture *t = texture_alloc(id, w, h, format);

	if (t && own_texels(t) < 0) {
		free(t);
		return NULL;
	}
	return t;
}

/* The byte after a memfd texture's last texel. */
static uint64_t memfd_end(const struct proto_texture_memfd *m)
{
	return m->offset + (uint64_t)(m->height - 1) * m->stride +
	       (uint64_t)m->width * proto_texel_bpp(m->format);
}

/* Where its mapping starts: the offset rounded down to a page. */
static uint64_t memfd_map_start(const struct proto_texture_memfd *m)
{
	return m->offset & ~((uint64_t)sysconf(_SC_PAGESIZE) - 1);
}

/* Whether its texels are sampled where they are. */
static bool in_place(const struct proto_texture_memfd *m)
{
	return m->format == PROTO_TEXEL_ARGB8888_PREMUL && m->offset % 4 == 0 && m->stride % 4 == 0;
}

int texture_memfd_check(int fd, const struct proto_texture_memfd *m, bool *sealed,
			const char **why)
{
	int seals, err = memfd_check(fd, memfd_end(m), &seals, why);

	if (err == -ERANGE) {
		*why = "the memfd is smaller than its rows";
		err = -EINVAL;
	}
	*sealed = !err && (seals & F_SEAL_WRITE);
	return err;
}

uint64_t texture_memfd_bytes(const struct proto_texture_memfd *m)
{
	return memfd_end(m) - memfd_map_start(m) +
	       (in_place(m) ? 0 : texture_texel_bytes(m->width, m->height));
}

/* Convert the client's rows of r into the owned texels, keeping the count of translucent ones. */
static void convert_rect(struct texture *t, const uint8_t *src, size_t src_stride, uint32_t x,
			 uint32_t y, uint32_t w, uint32_t h)
{
	for (uint32_t j = 0; j < h; j++) {
		uint32_t *dst = t->texels + (size_t)(y + j) * (uint32_t)t->tex.width + x;

		t->translucent -= count_translucent(dst, w);
		t->translucent += texture_convert(dst, src + j * src_stride, w, t->format);
	}
	t->tex.opaque = t->translucent == 0;
}

/* The client's texels of the rectangle from (x, y) in the memfd, converted. */
static void convert_memfd(struct texture *t, uint32_t x, uint32_t y, uint32_t w, uint32_t h)
{
	size_t bpp = proto_texel_bpp(t->format);

	convert_rect(t, t->rows + (size_t)y * t->stride + x * bpp, t->stride, x, y, w, h);
}

/* A texture sampled in place, its rows to be scanned (opaque only when sealed). */
static void sample_in_place(struct texture *t)
{
	t->tex.pixels = (const uint32_t *)(const void *)t->rows;
	t->tex.stride = (int32_t)(t->stride / 4);
	t->tex.opaque = false;
}

struct texture *texture_create_memfd(int fd, const struct proto_texture_memfd *m, bool sealed)
{
	struct texture *t = texture_alloc(m->id, m->width, m->height, m->format);
	uint64_t start = memfd_map_start(m);
	void *map;

	if (!t)
		return NULL;
	t->memfd = true;
	t->sealed = sealed;
	t->stride = m->stride;
	t->map_len = (size_t)(memfd_end(m) - start);
	map = mmap(NULL, t->map_len, PROT_READ, MAP_SHARED, fd, (off_t)start);
	if (map == MAP_FAILED) {
		free(t);
		return NULL;
	}
	t->map = map;
	t->rows = t->map + (m->offset - start);
	t->unread = raster_rect_of_size(t->tex.width, t->tex.height);
	if (in_place(m)) {
		sample_in_place(t);
		return t;
	}
	if (own_texels(t) < 0) {
		texture_destroy(t);
		errno = ENOMEM;
		return NULL;
	}
	return t;
}

/* Texels of r changed: the mip levels over them are stale. */
static void mark_dirty(struct texture *t, const struct proto_texture_rect *r)
{
	struct raster_rect d = {(int32_t)r->x, (int32_t)r->y, (int32_t)(r->x + r->w),
				(int32_t)(r->y + r->h)};

	if (!t->mipmaps)
		return;
	t->mip_dirty = raster_rect_empty(t->mip_dirty) ? d : raster_rect_union(t->mip_dirty, d);
}

void texture_write(struct texture *t, const struct proto_texture_rect *r, const uint8_t *texels)
{
	convert_rect(t, texels, (size_t)r->w * proto_texel_bpp(t->format), r->x, r->y, r->w, r->h);
	mark_dirty(t, r);
}

void texture_damage(struct texture *t, const struct proto_texture_rect *r)
{
	struct raster_rect d = {(int32_t)r->x, (int32_t)r->y, (int32_t)(r->x + r->w),
				(int32_t)(r->y + r->h)};

	if (t->sealed)
		return;
	if (!t->texels)
		mark_dirty(t, r);
	else if (!raster_rect_empty(d))
		t->unread = raster_rect_empty(t->unread) ? d : raster_rect_union(t->unread, d);
}

uint64_t texture_bytes(const struct texture *t)
{
	uint32_t w = (uint32_t)t->tex.width, h = (uint32_t)t->tex.height;

	return (t->texels ? texture_texel_bytes(w, h) : 0) +
	       (t->mipmaps ? raster_mipmap_bytes(t->tex.width, t->tex.height) : 0) +
	       (t->map ? t->map_len : 0);
}

uint64_t texture_mipmap_need(const struct texture *t)
{
	return t->mipmaps ? 0 : raster_mipmap_bytes(t->tex.width, t->tex.height);
}

int texture_mipmaps(struct texture *t)
{
	size_t bytes = raster_mipmap_bytes(t->tex.width, t->tex.height);

	if (!bytes || t->mipmaps)
		return 0; /* 1 x 1: level 0 is all there is */
	t->mipmaps = malloc(bytes);
	if (!t->mipmaps)
		return -ENOMEM;
	t->tex.mipmaps = t->mipmaps;
	t->mip_dirty = raster_rect_of_size(t->tex.width, t->tex.height);
	return 0;
}

bool texture_busy(const struct texture *t, bool levels)
{
	return !raster_rect_empty(t->unread) ||
	       (levels && t->mipmaps && !raster_rect_empty(t->mip_dirty));
}

/*
 * Pages of the client's memory that k rows of w bytes, stride apart,
 * touch at most: each row's own (one more where it starts inside a page),
 * or those of their whole span when rows share pages.
 */
static double row_pages(uint32_t k, uint64_t w, uint64_t stride)
{
	double own = (double)k * (double)(w / 4096 + 2);
	double span = ((double)(k - 1) * (double)stride + (double)w) / 4096 + 2;

	return own < span ? own : span;
}

/* What reading k rows of the unread rectangle costs: each texel, each page faulted in. */
static double read_cost(const struct texture *t, uint32_t k)
{
	uint32_t w = (uint32_t)(t->unread.x1 - t->unread.x0);
	uint64_t bpp = t->texels ? proto_texel_bpp(t->format) : 4;
	double texels = (double)k * w;

	return (t->texels ? (double)texture_convert_cost(t->format, (uint64_t)texels)
			  : texels * BAND_COST_TEXEL_SCAN) +
	       row_pages(k, w * bpp, t->stride) * BAND_COST_PAGE;
}

/*
 * What building the mip levels over k rows of the dirty rectangle costs,
 * at most: each level's part is half the one below it and two texels (the
 * box filter's reach), within the level; an even level's texels are the
 * mean of four, an odd one's box filtered (raster/texture.c).
 */
static double mip_cost(const struct texture *t, uint32_t k)
{
	double w = t->mip_dirty.x1 - t->mip_dirty.x0, h = k, sum = 0;
	int32_t lw = t->tex.width, lh = t->tex.height;

	while (lw > 1 || lh > 1) {
		int32_t nw = lw > 1 ? lw / 2 : 1, nh = lh > 1 ? lh / 2 : 1;
		bool even = lw == 2 * nw && lh == 2 * nh;

		w = fmin(nw, w / 2 + 2);
		h = fmin(nh, h / 2 + 2);
		sum += w * h * (even ? BAND_COST_MIP_EVEN : BAND_COST_MIP_ODD);
		lw = nw, lh = nh;
	}
	return sum;
}

/* The most rows of left whose cost(t, rows) is within budget, one at least. */
static uint32_t rows_within(const struct texture *t, uint32_t left, uint64_t budget,
			    double (*cost)(const struct texture *, uint32_t))
{
	uint32_t k = left;
	double c;

	while (k > 1 && (c = cost(t, k)) > (double)budget) {
		double fit = (double)k * (double)budget / c;

		k = fit < k - 1 ? (uint32_t)fit : k - 1;
		k = k ? k : 1;
	}
	return k;
}

/* Read rows of the unread rectangle: converted into the owned texels, or scanned in place. */
static uint64_t read_rows(struct texture *t, uint64_t budget)
{
	struct raster_rect *u = &t->unread;
	uint32_t w = (uint32_t)(u->x1 - u->x0);
	uint32_t k = rows_within(t, (uint32_t)(u->y1 - u->y0), budget, read_cost);
	uint64_t cost = (uint64_t)read_cost(t, k);

	if (t->texels) {
		convert_memfd(t, (uint32_t)u->x0, (uint32_t)u->y0, w, k);
		mark_dirty(t, &(struct proto_texture_rect){t->id, t->format, (uint32_t)u->x0,
							   (uint32_t)u->y0, w, k});
	}
	for (uint32_t j = 0; !t->texels && j < k; j++)
		t->translucent += count_translucent(
			t->tex.pixels + (size_t)(u->y0 + (int32_t)j) * (uint32_t)t->tex.stride +
				u->x0,
			w);
	u->y0 += (int32_t)k;
	if (!raster_rect_empty(*u))
		return cost;
	*u = (struct raster_rect){0, 0, 0, 0};
	if (!t->texels) {
		t->tex.opaque = t->sealed && t->translucent == 0;
	} else if (t->sealed) {
		/* nothing can change: the copy is all that is needed */
		munmap(t->map, t->map_len);
		t->map = NULL;
		t->rows = NULL;
		t->map_len = 0;
	}
	return cost;
}

/*
 * Build the mip levels over rows of the dirty rectangle. Parts built in
 * order from its top give the levels of it built at once: a texel of a
 * level is built again with every part that changes one it depends on,
 * the last time after all of them.
 */
static uint64_t build_rows(struct texture *t, uint64_t budget)
{
	struct raster_rect *d = &t->mip_dirty, part = *d;
	uint32_t k = rows_within(t, (uint32_t)(d->y1 - d->y0), budget, mip_cost);
	uint64_t cost = (uint64_t)mip_cost(t, k);

	part.y1 = part.y0 + (int32_t)k;
	raster_mipmap_build(&t->tex, t->mipmaps, &part);
	d->y0 = part.y1;
	if (raster_rect_empty(*d))
		*d = (struct raster_rect){0, 0, 0, 0};
	return cost;
}

uint64_t texture_work(struct texture *t, bool levels, uint64_t budget)
{
	if (!raster_rect_empty(t->unread))
		return read_rows(t, budget);
	if (levels && t->mipmaps && !raster_rect_empty(t->mip_dirty))
		return build_rows(t, budget);
	return 0;
}

void texture_free_mipmaps(struct texture *t)
{
	free(t->mipmaps);
	t->mipmaps = NULL;
	t->tex.mipmaps = NULL;
	t->mip_dirty = (struct raster_rect){0, 0, 0, 0};
}

void texture_destroy(struct texture *t)
{
	if (!t)
		return;
	if (t->map)
		munmap(t->map, t->map_len);
	free(t->texels);
	free(t->mipmaps);
	free(t);
}

/* Where id is in the table, or would be inserted. */
static uint32_t find_slot(const struct textures *ts, uint32_t id)
{
	uint32_t lo = 0, hi = ts->count;

	while (lo < hi) {
		uint32_t mid = lo + (hi - lo) / 2;

		if (ts->v[mid]->id < id)
			lo = mid + 1;
		else
			hi = mid;
	}
	return lo;
}

struct texture *textures_find(const struct textures *ts, uint32_t id)
{
	uint32_t i = find_slot(ts, id);

	return i < ts->count && ts->v[i]->id == id ? ts->v[i] : NULL;
}

int textures_put(struct textures *ts, struct texture *t)
{
	uint32_t i = find_slot(ts, t->id);

	if (i < ts->count && ts->v[i]->id == t->id) {
		texture_destroy(ts->v[i]);
		ts->v[i] = t;
		return 0;
	}
	if (ts->count == ts->cap) {
		uint32_t cap = ts->cap ? 2 * ts->cap : 16;
		struct texture **v = realloc(ts->v, cap * sizeof(*v));

		if (!v)
			return -ENOMEM;
		ts->v = v;
		ts->cap = cap;
	}
	memmove(ts->v + i + 1, ts->v + i, (ts->count - i) * sizeof(*ts->v));
	ts->v[i] = t;
	ts->count++;
	return 0;
}

bool textures_free(struct textures *ts, uint32_t id)
{
	uint32_t i = find_slot(ts, id);

	if (i == ts->count || ts->v[i]->id != id)
		return false;
	texture_destroy(ts->v[i]);
	memmove(ts->v + i, ts->v + i + 1, (ts->count - i - 1) * sizeof(*ts->v));
	ts->count--;
	return true;
}

uint64_t textures_bytes(const struct textures *ts)
{
	uint64_t sum = 0;

	for (uint32_t i = 0; i < ts->count; i++)
		sum += texture_bytes(ts->v[i]);
	return sum;
}

void textures_finish(struct textures *ts)
{
	for (uint32_t i = 0; i < ts->count; i++)
		texture_destroy(ts->v[i]);
	free(ts->v);
	*ts = (struct textures){0};
}
