// SPDX-License-Identifier: MIT
/*
 * daemon/textures.c: every texel of every format converted as a double
 * reference says (straight ARGB premultiplied and rounded, premultiplied
 * ARGB clamped to its alpha, RGB565's bits replicated, within a step of
 * v * 255 / 31, A8 as white at its alpha); the count of translucent texels
 * and so opacity kept exact through writes; a memfd texture's bytes its
 * mapping from the page its rows start in (and its copy when converted);
 * mip levels rebuilt where texels changed, to the box mean in double; the
 * work split into parts (a memfd's texels read a row at a time, mip levels
 * built a row of level 0 at a time, even and odd sizes, whole and over a
 * dirty rectangle) giving what the rasterizer builds at once, each part
 * within its budget by the model unless it is one row; and the table
 * keeping textures by id, replacing and freeing them.
 */
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "band.h"
#include "textures.h"
#include "../check.h"

/* Rows of t's work left: the client's texels to read, then its levels to build. */
static int32_t rows_left(const struct texture *t)
{
	const struct raster_rect *r = raster_rect_empty(t->unread) ? &t->mip_dirty : &t->unread;

	return raster_rect_empty(*r) ? 0 : r->y1 - r->y0;
}

/*
 * Carry out t's work in parts of budget: how many parts, 0 when a part of
 * more than one row passed its budget or one did not take rows_each rows
 * (0: any).
 */
static int work_all(struct texture *t, bool levels, uint64_t budget, int32_t rows_each)
{
	int parts = 0, bad = 0;

	while (texture_busy(t, levels) && parts < 1000000) {
		int32_t before = rows_left(t);
		uint64_t cost = texture_work(t, levels, budget);
		int32_t done = before - (texture_busy(t, false) || levels ? rows_left(t) : 0);

		parts++;
		bad += (cost > budget && done > 1) || (rows_each && done != rows_each);
	}
	return bad ? 0 : parts;
}

static uint32_t ch(uint32_t p, int s)
{
	return p >> s & 255;
}

static void straight_argb_is_premultiplied_and_rounded(void)
{
	static uint8_t src[256 * 4];
	uint32_t out[256];
	int bad = 0;

	for (uint32_t a = 0; a < 256; a++) {
		uint32_t translucent;

		for (uint32_t c = 0; c < 256; c++) {
			uint32_t p = a << 24 | c << 16 | (255 - c) << 8 | (c * 7 & 255);

			memcpy(src + 4 * c, &p, 4);
		}
		translucent = texture_convert(out, src, 256, PROTO_TEXEL_ARGB8888);
		CHECK(translucent == (a == 255 ? 0 : 256), "alpha %u: %u translucent", a,
		      translucent);
		for (uint32_t c = 0; c < 256; c++) {
			uint32_t in[3] = {c, 255 - c, c * 7 & 255};

			bad += ch(out[c], 24) != a;
			for (int k = 0; k < 3; k++)
				bad += ch(out[c], 16 - 8 * k) !=
				       (uint32_t)floor(in[k] * (a / 255.0) + 0.5);
		}
	}
	CHECK(bad == 0, "%d channels are not c a / 255 rounded", bad);
}

static void premultiplied_argb_is_clamped_to_its_alpha(void)
{
	uint8_t src[4];
	uint32_t out;
	int bad = 0;

	for (uint32_t a = 0; a < 256; a++) {
		for (uint32_t c = 0; c < 256; c++) {
			uint32_t p = a << 24 | c << 16 | (c / 2) << 8 | (255 - c);

			memcpy(src, &p, 4);
			texture_convert(&out, src, 1, PROTO_TEXEL_ARGB8888_PREMUL);
			bad += out != (a << 24 | (uint32_t)(fmin(c, a) * 65536 +
							    fmin(c / 2, a) * 256 + fmin(255 - c, a)));
		}
	}
	CHECK(bad == 0, "%d texels not kept where valid and clamped where not", bad);
}

static void rgb565_replicates_its_bits(void)
{
	static uint8_t src[65536 * 2];
	static uint32_t out[65536];
	int bad = 0, far = 0;

	for (uint32_t v = 0; v < 65536; v++)
		memcpy(src + 2 * v, &(uint16_t){(uint16_t)v}, 2);
	CHECK(texture_convert(out, src, 65536, PROTO_TEXEL_RGB565) == 0, "RGB565 translucent");
	for (uint32_t v = 0; v < 65536; v++) {
		uint32_t f[3] = {v >> 11, v >> 5 & 63, v & 31}, max[3] = {31, 63, 31};

		bad += ch(out[v], 24) != 255;
		for (int k = 0; k < 3; k++) {
			/* the field as a binary fraction, repeated, cut to 8 bits */
			double want = fmin(255, floor(f[k] * 256.0 / max[k]));
			uint32_t got = ch(out[v], 16 - 8 * k);

			bad += got != want;
			far += fabs(got - f[k] * 255.0 / max[k]) >= 1;
		}
	}
	CHECK(bad == 0, "%d channels are not the field's bits replicated", bad);
	CHECK(far == 0, "%d channels a step or more from v * 255 / max", far);
}

static void a8_is_white_at_its_alpha(void)
{
	uint8_t src[256];
	uint32_t out[256];
	int bad = 0;

	for (int i = 0; i < 256; i++)
		src[i] = (uint8_t)i;
	CHECK(texture_convert(out, src, 256, PROTO_TEXEL_A8) == 255, "A8 translucent count");
	for (uint32_t a = 0; a < 256; a++)
		for (int s = 0; s < 32; s += 8)
			bad += ch(out[a], s) != (uint32_t)floor(255 * (a / 255.0) + 0.5);
	CHECK(bad == 0, "%d channels are not white premultiplied by alpha", bad);
}

static void opacity_follows_every_write(void)
{
	struct texture *t = texture_create(1, 8, 4, PROTO_TEXEL_A8);
	uint8_t opaque[32], one[1] = {254};

	memset(opaque, 255, sizeof(opaque));
	CHECK(t && !t->tex.opaque && t->translucent == 32, "a new texture is transparent");
	if (!t)
		return;
	texture_write(t, &(struct proto_texture_rect){1, PROTO_TEXEL_A8, 0, 0, 8, 3}, opaque);
	CHECK(!t->tex.opaque && t->translucent == 8, "a row left: %lu", (unsigned long)t->translucent);
	texture_write(t, &(struct proto_texture_rect){1, PROTO_TEXEL_A8, 0, 3, 8, 1}, opaque);
	CHECK(t->tex.opaque, "every texel written opaque");
	texture_write(t, &(struct proto_texture_rect){1, PROTO_TEXEL_A8, 5, 2, 1, 1}, one);
	CHECK(!t->tex.opaque && t->translucent == 1, "one at 254");
	CHECK(t->tex.pixels[2 * 8 + 5] == 0xfefefefeu, "texel %#x", t->tex.pixels[2 * 8 + 5]);
	texture_write(t, &(struct proto_texture_rect){1, PROTO_TEXEL_A8, 4, 2, 2, 1}, opaque);
	CHECK(t->tex.opaque && t->translucent == 0, "overwritten opaque");
	CHECK(texture_bytes(t) == 8 * 4 * 4, "%lu bytes", (unsigned long)texture_bytes(t));
	texture_destroy(t);
}

/* A memfd of size bytes holding src at off, sealed with seals. */
static int memfd_of(size_t size, const void *src, size_t len, size_t off, unsigned seals)
{
	int fd = memfd_create("test-texture", MFD_CLOEXEC | MFD_ALLOW_SEALING);

	if (fd < 0 || ftruncate(fd, (off_t)size) < 0 ||
	    pwrite(fd, src, len, (off_t)off) != (ssize_t)len || fcntl(fd, F_ADD_SEALS, seals) < 0) {
		if (fd >= 0)
			close(fd);
		return -1;
	}
	return fd;
}

static void memfd_textures_count_their_mapping(void)
{
	uint32_t rows[6 * 3];
	long page = sysconf(_SC_PAGESIZE);
	struct proto_texture_memfd m = {2, 5, 3, PROTO_TEXEL_ARGB8888_PREMUL, 24, 0, 0};
	struct texture *t;
	const char *why = "";
	bool sealed = false;
	int fd;

	for (int i = 0; i < 18; i++)
		rows[i] = 0xff000000u | (uint32_t)i * 0x010203;
	m.offset = (uint64_t)page + 8;
	fd = memfd_of((size_t)page + 8 + sizeof(rows), rows, sizeof(rows), (size_t)page + 8,
		      F_SEAL_SHRINK | F_SEAL_WRITE);
	CHECK(fd >= 0 && texture_memfd_check(fd, &m, &sealed, &why) == 0 && sealed,
	      "a sealed memfd refused: %s", why);
	/* rows 24 bytes apart from a page in: 8 + 2 * 24 + 20 bytes of its page */
	CHECK(texture_memfd_bytes(&m) == 8 + 2 * 24 + 20, "in place: %lu bytes",
	      (unsigned long)texture_memfd_bytes(&m));
	t = texture_create_memfd(fd, &m, sealed);
	CHECK(t && texture_busy(t, false) && !t->tex.opaque, "its rows are to be scanned");
	CHECK(t && work_all(t, false, BAND_BUDGET, 0) == 1, "scanned in one part");
	CHECK(t && !t->texels && t->tex.pixels[t->tex.stride + 1] == rows[7] && t->tex.opaque,
	      "sampled in place, opaque");
	CHECK(t && texture_bytes(t) == texture_memfd_bytes(&m), "in place: holds its mapping");
	texture_destroy(t);
	m.format = PROTO_TEXEL_ARGB8888;
	m.offset = (uint64_t)page + 9; /* a byte off: converted */
	CHECK(texture_memfd_bytes(&m) == 9 + 2 * 24 + 20 + 5 * 3 * 4, "converted: %lu bytes",
	      (unsigned long)texture_memfd_bytes(&m));
	m.offset = (uint64_t)page + 8;
	t = texture_create_memfd(fd, &m, sealed);
	CHECK(t && t->map && texture_busy(t, false), "its rows are to be converted");
	CHECK(t && work_all(t, false, 0, 1) == 3, "converted a row at a time");
	CHECK(t && t->texels && !t->map && t->tex.pixels[6] == rows[7] && t->tex.opaque,
	      "converted and unmapped, sealed");
	CHECK(t && texture_bytes(t) == 5 * 3 * 4, "converted: holds its texels alone");
	texture_destroy(t);
	close(fd);
}

/* The box mean of level 0's 2 x 2 texels at (2i, 2j), channel by channel, in double. */
static double box_mean(const struct raster_texture *t, int i, int j, int s)
{
	double sum = 0;

	for (int y = 0; y < 2; y++)
		for (int x = 0; x < 2; x++)
			sum += ch(t->pixels[(2 * j + y) * t->stride + 2 * i + x], s);
	return sum / 4;
}

static void mip_levels_are_rebuilt_where_texels_changed(void)
{
	struct texture *t = texture_create(3, 8, 8, PROTO_TEXEL_ARGB8888);
	uint32_t texels[64], patch[4] = {0xff00ff00, 0x80402010, 0xffffffff, 0x10101010};
	int bad = 0;

	if (!t)
		return;
	for (int i = 0; i < 64; i++)
		texels[i] = 0xff000000u | (uint32_t)i * 0x030507;
	texture_write(t, &(struct proto_texture_rect){3, PROTO_TEXEL_ARGB8888, 0, 0, 8, 8},
		      (const uint8_t *)texels);
	CHECK(texture_mipmap_need(t) == raster_mipmap_bytes(8, 8), "levels needed");
	CHECK(texture_mipmaps(t) == 0 && t->tex.mipmaps && texture_mipmap_need(t) == 0 &&
		      texture_busy(t, true) && !texture_busy(t, false),
	      "levels allocated, to be built");
	CHECK(work_all(t, true, BAND_BUDGET, 0) == 1, "levels built in one part");
	CHECK(texture_bytes(t) == 256 + raster_mipmap_bytes(8, 8), "the levels counted");
	texture_write(t, &(struct proto_texture_rect){3, PROTO_TEXEL_ARGB8888, 4, 2, 2, 2},
		      (const uint8_t *)patch);
	CHECK(!raster_rect_empty(t->mip_dirty), "a write marks the levels dirty");
	CHECK(texture_mipmaps(t) == 0 && work_all(t, true, BAND_BUDGET, 0) == 1 &&
		      raster_rect_empty(t->mip_dirty),
	      "rebuilt");
	for (int j = 0; j < 4; j++)
		for (int i = 0; i < 4; i++)
			for (int s = 0; s < 32; s += 8)
				bad += fabs(ch(t->mipmaps[j * 4 + i], s) - box_mean(&t->tex, i, j, s)) >
				       1;
	CHECK(bad == 0, "%d channels of level 1 are not their texels' mean after the write", bad);
	texture_free_mipmaps(t);
	CHECK(!t->tex.mipmaps && texture_bytes(t) == 256, "levels freed");
	texture_destroy(t);
}

/* Random premultiplied texels, w x h, as ARGB8888_PREMUL bytes. */
static void random_premultiplied(uint32_t *p, size_t n, uint32_t seed)
{
	for (size_t i = 0; i < n; i++) {
		uint32_t a, v;

		seed = seed * 1103515245u + 12345u;
		v = seed >> 1;
		a = v >> 23;
		p[i] = a << 24 | (v % (a + 1)) << 16 | (v / 7 % (a + 1)) << 8 | (v / 13 % (a + 1));
	}
}

/*
 * Mip levels built in parts (one row of level 0 each, then a budget of a
 * few rows) equal those the rasterizer builds at once, for even, odd and
 * mixed sizes, whole and over a dirty rectangle after a write.
 */
static void mip_levels_built_in_parts_are_built_at_once(void)
{
	static const int32_t sizes[][2] = {{64, 32}, {63, 37}, {1, 45}, {50, 1}, {96, 33}};

	for (size_t k = 0; k < sizeof(sizes) / sizeof(*sizes); k++) {
		int32_t w = sizes[k][0], h = sizes[k][1];
		struct texture *t =
			texture_create(1, (uint32_t)w, (uint32_t)h, PROTO_TEXEL_ARGB8888_PREMUL);
		size_t n = raster_mipmap_bytes(w, h) / 4;
		uint32_t *src = malloc((size_t)w * h * 4), *ref = malloc(n * 4 + 4);
		int parts;

		if (!t || !src || !ref)
			return;
		random_premultiplied(src, (size_t)w * h, (uint32_t)k);
		texture_write(t,
			      &(struct proto_texture_rect){1, PROTO_TEXEL_ARGB8888_PREMUL, 0, 0,
							   (uint32_t)w, (uint32_t)h},
			      (const uint8_t *)src);
		CHECK(texture_mipmaps(t) == 0, "levels of %dx%d", w, h);
		parts = work_all(t, true, 0, 1);
		CHECK(parts == h, "%dx%d: %d parts of one row, %d rows", w, h, parts, h);
		raster_mipmap_build(&t->tex, ref, NULL);
		CHECK(memcmp(ref, t->mipmaps, n * 4) == 0, "%dx%d: levels in rows differ", w, h);
		/* a rectangle written again, rebuilt in parts of the model's few rows */
		random_premultiplied(src, (size_t)w * h, (uint32_t)k + 100);
		texture_write(t,
			      &(struct proto_texture_rect){1, PROTO_TEXEL_ARGB8888_PREMUL,
							   (uint32_t)w / 3, (uint32_t)h / 4,
							   (uint32_t)(w - w / 3),
							   (uint32_t)(h + 1) / 2},
			      (const uint8_t *)src);
		parts = work_all(t, true, (uint64_t)(4 * w * BAND_COST_MIP_ODD), 0);
		CHECK(parts >= 1, "%dx%d: a part over its budget", w, h);
		raster_mipmap_build(&t->tex, ref, NULL);
		CHECK(memcmp(ref, t->mipmaps, n * 4) == 0, "%dx%d: levels rebuilt in parts differ",
		      w, h);
		free(ref);
		free(src);
		texture_destroy(t);
	}
}

/*
 * A memfd texture of random texels, converted (ARGB8888) or scanned in
 * place (premultiplied), read in parts of one row each and in parts of a
 * budget of some rows: the texels of every row as converting them at once
 * gives, and translucent.
 */
static void memfd_texels_read_in_parts_are_read_at_once(void)
{
	enum { W = 37, H = 29, STRIDE = 41 * 4 };
	static uint32_t rows[H * STRIDE / 4];
	static const uint32_t formats[] = {PROTO_TEXEL_ARGB8888, PROTO_TEXEL_ARGB8888_PREMUL};

	random_premultiplied(rows, sizeof(rows) / 4, 9);
	for (size_t f = 0; f < 2; f++) {
		struct proto_texture_memfd m = {1, W, H, formats[f], STRIDE, 0, 8};
		int fd = memfd_of(8 + sizeof(rows), rows, sizeof(rows), 8, F_SEAL_SHRINK);
		const char *why = "";
		bool sealed = true;

		if (fd < 0 || texture_memfd_check(fd, &m, &sealed, &why) < 0) {
			CHECK(0, "memfd: %s", why);
			if (fd >= 0)
				close(fd);
			continue;
		}
		for (int pass = 0; pass < 2; pass++) {
			struct texture *t = texture_create_memfd(fd, &m, sealed);
			int parts = t ? work_all(t, false, pass ? 40000 : 0, pass ? 0 : 1) : 0;
			uint32_t ref[W];
			int bad = 0;

			CHECK(pass ? parts > 1 && parts < H : parts == H,
			      "format %u: %d parts of %s", formats[f], parts,
			      pass ? "a budget" : "a row");
			for (int y = 0; t && y < H; y++) {
				texture_convert(ref, (const uint8_t *)rows + y * STRIDE, W,
						formats[f]);
				bad += memcmp(ref, t->tex.pixels + y * t->tex.stride,
					      sizeof(ref)) != 0;
			}
			CHECK(t && bad == 0 && !t->tex.opaque && (t->texels != NULL) == !f,
			      "format %u: %d rows differ from their conversion", formats[f], bad);
			texture_destroy(t);
		}
		close(fd);
	}
}

/* A damaged rectangle of a converted memfd texture is read again, in parts of a row, and only it.
 */
static void memfd_damage_is_read_in_parts(void)
{
	enum { W = 16, H = 12 };
	uint32_t before[W * H], after[W * H], ref[W];
	struct proto_texture_memfd m = {1, W, H, PROTO_TEXEL_ARGB8888, W * 4, 0, 4};
	const char *why = "";
	struct texture *t = NULL;
	bool sealed = true;
	int bad = 0, fd;

	random_premultiplied(before, W * H, 3);
	random_premultiplied(after, W * H, 4);
	fd = memfd_of(4 + sizeof(before), before, sizeof(before), 4, F_SEAL_SHRINK);
	if (fd >= 0 && texture_memfd_check(fd, &m, &sealed, &why) == 0)
		t = texture_create_memfd(fd, &m, sealed);
	CHECK(t && work_all(t, false, BAND_BUDGET, 0) == 1, "read at once: %s", why);
	if (t && pwrite(fd, after, sizeof(after), 4) == (ssize_t)sizeof(after)) {
		texture_damage(t, &(struct proto_texture_rect){1, 0, 3, 2, 9, 7});
		CHECK(texture_busy(t, false) && work_all(t, false, 0, 1) == 7,
		      "7 damaged rows read a row at a time");
		for (int y = 0; y < H; y++) {
			for (int x = 0; x < W; x++) {
				bool inside = x >= 3 && x < 12 && y >= 2 && y < 9;

				texture_convert(
					ref,
					(const uint8_t *)((inside ? after : before) + y * W + x), 1,
					PROTO_TEXEL_ARGB8888);
				bad += t->tex.pixels[y * W + x] != ref[0];
			}
		}
		CHECK(bad == 0, "%d texels not what the damage makes them", bad);
	}
	texture_destroy(t);
	if (fd >= 0)
		close(fd);
}

static void the_table_keeps_replaces_and_frees_by_id(void)
{
	struct textures ts = {0};
	uint32_t ids[] = {50, 3, 900, 7, 3, 1, 4000000000u};

	for (size_t i = 0; i < sizeof(ids) / sizeof(ids[0]); i++) {
		struct texture *t = texture_create(ids[i], 1 + (uint32_t)i, 1, PROTO_TEXEL_A8);

		CHECK(t && textures_put(&ts, t) == 0, "put %u", ids[i]);
	}
	CHECK(ts.count == 6, "%u textures, 6 ids", ts.count);
	CHECK(textures_find(&ts, 3) && textures_find(&ts, 3)->tex.width == 5,
	      "id 3 is the one put last");
	CHECK(textures_bytes(&ts) == 4 * (1 + 2 + 3 + 4 + 5 + 6 + 7 - 2), "%lu bytes",
	      (unsigned long)textures_bytes(&ts));
	CHECK(!textures_find(&ts, 2) && !textures_find(&ts, 0) && !textures_find(&ts, UINT32_MAX),
	      "ids never put found");
	CHECK(textures_free(&ts, 900) && !textures_free(&ts, 900) && !textures_find(&ts, 900),
	      "freed once");
	for (uint32_t i = 1; i < ts.count; i++)
		CHECK(ts.v[i - 1]->id < ts.v[i]->id, "not sorted at %u", i);
	textures_finish(&ts);
	CHECK(ts.count == 0 && !ts.v, "finished");
}

int main(void)
{
	RUN(straight_argb_is_premultiplied_and_rounded);
	RUN(premultiplied_argb_is_clamped_to_its_alpha);
	RUN(rgb565_replicates_its_bits);
	RUN(a8_is_white_at_its_alpha);
	RUN(opacity_follows_every_write);
	RUN(memfd_textures_count_their_mapping);
	RUN(mip_levels_are_rebuilt_where_texels_changed);
	RUN(mip_levels_built_in_parts_are_built_at_once);
	RUN(memfd_texels_read_in_parts_are_read_at_once);
	RUN(memfd_damage_is_read_in_parts);
	RUN(the_table_keeps_replaces_and_frees_by_id);
	return check_done();
}
