/* SPDX-License-Identifier: MIT */
/* A client's textures: texel conversion, inline and memfd textures, mip levels, the table. */
#include <errno.h>
#include <fcntl.h>
#include <linux/magic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/vfs.h>
#include <unistd.h>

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
	int seals = fcntl(fd, F_GET_SEALS);
	struct statfs fs;
	struct stat st;

	if (seals < 0 || fstat(fd, &st) < 0 || !S_ISREG(st.st_mode) || fstatfs(fd, &fs) < 0 ||
	    fs.f_type != TMPFS_MAGIC) {
		*why = "the descriptor is not a memfd";
		return -EINVAL;
	}
	if (!(seals & F_SEAL_SHRINK)) {
		*why = "the memfd is not sealed against shrinking (F_SEAL_SHRINK)";
		return -EINVAL;
	}
	/* read after the seal: the size can only grow from here */
	if (fstat(fd, &st) < 0 || (uint64_t)st.st_size < memfd_end(m)) {
		*why = "the memfd is smaller than its rows";
		return -EINVAL;
	}
	*sealed = seals & F_SEAL_WRITE;
	return 0;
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

/* A texture sampled in place: opaque only when sealed and so scanned once. */
static void sample_in_place(struct texture *t)
{
	uint64_t translucent = 0;

	t->tex.pixels = (const uint32_t *)(const void *)t->rows;
	t->tex.stride = (int32_t)(t->stride / 4);
	for (int32_t j = 0; t->sealed && j < t->tex.height; j++)
		translucent += count_translucent(t->tex.pixels + (size_t)j * (uint32_t)t->tex.stride,
						 (uint32_t)t->tex.width);
	t->tex.opaque = t->sealed && translucent == 0;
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
	if (in_place(m)) {
		sample_in_place(t);
		return t;
	}
	if (own_texels(t) < 0) {
		texture_destroy(t);
		errno = ENOMEM;
		return NULL;
	}
	convert_memfd(t, 0, 0, m->width, m->height);
	if (sealed) {
		/* nothing can change: the copy is all that is needed */
		munmap(t->map, t->map_len);
		t->map = NULL;
		t->rows = NULL;
		t->map_len = 0;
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
	if (t->sealed)
		return;
	if (t->texels)
		convert_memfd(t, r->x, r->y, r->w, r->h);
	mark_dirty(t, r);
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
	int err;

	if (!bytes)
		return 0; /* 1 x 1: level 0 is all there is */
	if (!t->mipmaps) {
		t->mipmaps = malloc(bytes);
		if (!t->mipmaps)
			return -ENOMEM;
		err = raster_mipmap_build(&t->tex, t->mipmaps, NULL);
		if (err < 0) {
			texture_free_mipmaps(t);
			return err;
		}
		t->tex.mipmaps = t->mipmaps;
		t->mip_dirty = (struct raster_rect){0, 0, 0, 0};
		return 0;
	}
	if (raster_rect_empty(t->mip_dirty))
		return 0;
	err = raster_mipmap_build(&t->tex, t->mipmaps, &t->mip_dirty);
	t->mip_dirty = (struct raster_rect){0, 0, 0, 0};
	return err;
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
