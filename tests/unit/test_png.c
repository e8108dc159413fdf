// SPDX-License-Identifier: MIT
/*
 * rasterctl's PNG reader (client/rasterctl/pngin.c) against libpng as the
 * writer: PNGs of every colour type, bit depth, tRNS and interlace are
 * written by libpng from samples this test makes, read back, and each
 * pixel compared with the 8-bit straight ARGB this test computes from the
 * samples itself (16-bit ones rounded to nearest, all 65,536 of them
 * once); sides over 16384 are refused before anything is decoded; a file
 * cut short at every length is an error, and one with any byte changed
 * (its CRCs left wrong, or set right so that libpng decodes the damage)
 * an error or an image whose every byte was written, never a crash or a
 * leak (run it under valgrind and ASan); missing, unreadable and non-PNG files are errors
 * with the reason.
 *
 * `test_png --write-seeds DIR` writes the PNG fuzz target's seeds.
 */
#include <errno.h>
#include <fcntl.h>
#include <png.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../check.h"
#include "../png_crc.h"
#include "rasterctl/pngin.h"

/* Samples of a picture, in the PNG's own terms, and what it carries besides. */
struct picture {
	uint32_t w, h;
	int type, depth, interlace;
	int nchan;			/* samples per pixel */
	uint16_t *s;			/* w * h * nchan samples, each < 2^depth */
	png_color pal[256];
	int npal;
	png_byte alpha[256];		/* tRNS of a palette: its first nalpha entries */
	int nalpha;
	png_color_16 key;		/* tRNS of grey or RGB: the transparent sample(s) */
	bool has_key;
};

struct membuf {
	uint8_t *p;
	size_t len, cap;
};

static int channels(int type)
{
	switch (type) {
	case PNG_COLOR_TYPE_GRAY_ALPHA:
		return 2;
	case PNG_COLOR_TYPE_RGB:
		return 3;
	case PNG_COLOR_TYPE_RGB_ALPHA:
		return 4;
	default:
		return 1;
	}
}

static uint64_t rng_state;

static uint32_t rnd(void)
{
	uint64_t z = (rng_state += 0x9e3779b97f4a7c15u);

	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
	return (uint32_t)(z ^ (z >> 31));
}

/*
 * A picture of random samples. With trns: a palette's tRNS covers about
 * half its entries; a grey or RGB key is pixel 0's samples, and pixel 1
 * differs from it in the lowest bit of its first sample only.
 */
static bool picture_make(struct picture *p, uint32_t w, uint32_t h, int type, int depth,
			 bool trns, int interlace)
{
	uint32_t max = (1u << depth) - 1;
	size_t n;

	*p = (struct picture){.w = w, .h = h, .type = type, .depth = depth,
			      .interlace = interlace, .nchan = channels(type)};
	n = (size_t)w * h * p->nchan;
	p->s = malloc(n * sizeof(*p->s));
	if (!p->s)
		return false;
	if (type == PNG_COLOR_TYPE_PALETTE) {
		p->npal = depth == 8 ? 200 : 1 << depth;
		for (int i = 0; i < p->npal; i++)
			p->pal[i] = (png_color){(png_byte)rnd(), (png_byte)rnd(), (png_byte)rnd()};
		p->nalpha = trns ? p->npal / 2 + 1 : 0;
		for (int i = 0; i < p->nalpha; i++)
			p->alpha[i] = (png_byte)rnd();
		max = (uint32_t)p->npal - 1;
	}
	for (size_t i = 0; i < n; i++)
		p->s[i] = (uint16_t)(rnd() % (max + 1));
	if (trns && type != PNG_COLOR_TYPE_PALETTE) {
		p->has_key = true;
		p->key = (png_color_16){.gray = p->s[0], .red = p->s[0]};
		if (type == PNG_COLOR_TYPE_RGB)
			p->key = (png_color_16){.red = p->s[0], .green = p->s[1], .blue = p->s[2]};
		if (w * h > 1)
			p->s[p->nchan] = p->s[0] ^ 1;
	}
	return true;
}

/* Row y packed as the PNG stores it: samples MSB first below 8 bits, big-endian at 16. */
static void pack_row(const struct picture *p, uint32_t y, uint8_t *row)
{
	size_t n = (size_t)p->w * p->nchan;
	const uint16_t *s = p->s + (size_t)y * n;

	memset(row, 0, (n * p->depth + 7) / 8);
	for (size_t i = 0; i < n; i++) {
		if (p->depth == 16) {
			row[2 * i] = (uint8_t)(s[i] >> 8);
			row[2 * i + 1] = (uint8_t)s[i];
		} else {
			size_t bit = i * p->depth;

			row[bit / 8] |= (uint8_t)(s[i] << (8 - p->depth - bit % 8));
		}
	}
}

static void write_bytes(png_structp png, png_bytep data, size_t n)
{
	struct membuf *m = png_get_io_ptr(png);

	if (m->len + n > m->cap) {
		size_t cap = (m->len + n) * 2;
		uint8_t *q = realloc(m->p, cap);

		if (!q)
			png_error(png, "test: out of memory");
		m->p = q;
		m->cap = cap;
	}
	memcpy(m->p + m->len, data, n);
	m->len += n;
}

static void flush_bytes(png_structp png)
{
	(void)png;
}

/* The rows of p, packed, in one allocation: NULL on failure. */
static png_bytep *packed_rows(const struct picture *p)
{
	size_t line = ((size_t)p->w * p->nchan * p->depth + 7) / 8;
	png_bytep *rows = malloc(p->h * (sizeof(*rows) + line));

	if (!rows)
		return NULL;
	for (uint32_t y = 0; y < p->h; y++) {
		rows[y] = (png_bytep)(rows + p->h) + y * line;
		pack_row(p, y, rows[y]);
	}
	return rows;
}

static bool encode_rows(png_structp png, png_infop info, const struct picture *p, png_bytep *rows)
{
	if (setjmp(png_jmpbuf(png)))
		return false;
	png_set_IHDR(png, info, p->w, p->h, p->depth, p->type, p->interlace,
		     PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
	if (p->type == PNG_COLOR_TYPE_PALETTE)
		png_set_PLTE(png, info, p->pal, p->npal);
	if (p->nalpha)
		png_set_tRNS(png, info, p->alpha, p->nalpha, NULL);
	if (p->has_key)
		png_set_tRNS(png, info, NULL, 0, &p->key);
	png_write_info(png, info);
	png_write_image(png, rows);
	png_write_end(png, info);
	return true;
}

/* p as a PNG written by libpng into m (m->p malloc'd): false on failure. */
static bool encode(const struct picture *p, struct membuf *m)
{
	png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
	png_infop info = png ? png_create_info_struct(png) : NULL;
	png_bytep *rows = packed_rows(p);
	bool ok = false;

	*m = (struct membuf){0};
	if (png && info && rows) {
		png_set_write_fn(png, m, write_bytes, flush_bytes);
		ok = encode_rows(png, info, p, rows);
	}
	png_destroy_write_struct(&png, &info);
	free(rows);
	if (!ok) {
		free(m->p);
		m->p = NULL;
	}
	return ok;
}

/* A sample of depth bits as 8 bits, rounded to nearest: v * 255 / (2^depth - 1). */
static uint32_t to8(uint32_t v, int depth)
{
	uint32_t max = (1u << depth) - 1;

	return (2 * v * 255 + max) / (2 * max);
}

/* Pixel i of p as 0xAARRGGBB, straight alpha. */
static uint32_t expected(const struct picture *p, size_t i)
{
	const uint16_t *s = p->s + i * p->nchan;
	uint32_t r, g, b, a = 255;

	switch (p->type) {
	case PNG_COLOR_TYPE_PALETTE:
		r = p->pal[s[0]].red;
		g = p->pal[s[0]].green;
		b = p->pal[s[0]].blue;
		a = s[0] < p->nalpha ? p->alpha[s[0]] : 255;
		break;
	case PNG_COLOR_TYPE_GRAY:
	case PNG_COLOR_TYPE_GRAY_ALPHA:
		r = g = b = to8(s[0], p->depth);
		if (p->type == PNG_COLOR_TYPE_GRAY_ALPHA)
			a = to8(s[1], p->depth);
		else if (p->has_key && s[0] == p->key.gray)
			a = 0;
		break;
	default:
		r = to8(s[0], p->depth);
		g = to8(s[1], p->depth);
		b = to8(s[2], p->depth);
		if (p->type == PNG_COLOR_TYPE_RGB_ALPHA)
			a = to8(s[3], p->depth);
		else if (p->has_key && s[0] == p->key.red && s[1] == p->key.green &&
			 s[2] == p->key.blue)
			a = 0;
	}
	return a << 24 | r << 16 | g << 8 | b;
}

/* Encode p, read it back and compare every pixel: the number that differ (-1: no image). */
static long read_back_mismatches(const struct picture *p, char *why)
{
	struct membuf m;
	struct pngin_image img;
	long bad = 0;

	if (!encode(p, &m))
		return -1;
	if (pngin_read_mem(m.p, m.len, &img, why) != 0 || img.w != p->w || img.h != p->h) {
		free(m.p);
		free(img.px);
		return -1;
	}
	for (size_t i = 0; i < (size_t)p->w * p->h; i++)
		bad += img.px[i] != expected(p, i);
	free(m.p);
	free(img.px);
	return bad;
}

static const char *type_name(int type)
{
	switch (type) {
	case PNG_COLOR_TYPE_GRAY:
		return "grey";
	case PNG_COLOR_TYPE_GRAY_ALPHA:
		return "grey+alpha";
	case PNG_COLOR_TYPE_RGB:
		return "RGB";
	case PNG_COLOR_TYPE_RGB_ALPHA:
		return "RGBA";
	default:
		return "palette";
	}
}

/* Every kind the PNG format has: colour type, the depths it allows, whether tRNS may be. */
static const struct {
	int type;
	int depths[5];
	bool trns;
} kinds[] = {
	{PNG_COLOR_TYPE_GRAY, {1, 2, 4, 8, 16}, true},
	{PNG_COLOR_TYPE_GRAY_ALPHA, {8, 16}, false},
	{PNG_COLOR_TYPE_RGB, {8, 16}, true},
	{PNG_COLOR_TYPE_RGB_ALPHA, {8, 16}, false},
	{PNG_COLOR_TYPE_PALETTE, {1, 2, 4, 8}, true},
};

/* Sizes that leave Adam7's passes partly empty, one pixel, and long thin ones. */
static const uint32_t sizes[][2] = {{1, 1}, {13, 7}, {37, 29}, {3, 70}, {65, 2}};

static void test_every_kind_reads_as_computed(void)
{
	int cases = 0;
	char why[PNGIN_WHY_MAX];

	rng_state = 1;
	for (size_t k = 0; k < sizeof(kinds) / sizeof(kinds[0]); k++)
		for (int d = 0; d < 5 && kinds[k].depths[d]; d++)
			for (int trns = 0; trns <= (int)kinds[k].trns; trns++)
				for (int il = 0; il <= 1; il++)
					for (size_t z = 0; z < sizeof(sizes) / sizeof(sizes[0]); z++) {
						struct picture p;
						long bad = -1;

						if (picture_make(&p, sizes[z][0], sizes[z][1],
								 kinds[k].type, kinds[k].depths[d],
								 trns, il ? PNG_INTERLACE_ADAM7
									  : PNG_INTERLACE_NONE))
							bad = read_back_mismatches(&p, why);
						CHECK(bad == 0,
						      "%s %d-bit%s%s %ux%u: %ld pixels differ (%s)",
						      type_name(kinds[k].type), kinds[k].depths[d],
						      trns ? " tRNS" : "", il ? " Adam7" : "",
						      sizes[z][0], sizes[z][1], bad, bad < 0 ? why : "");
						free(p.s);
						cases++;
					}
	CHECK(cases == (5 * 2 + 2 + 2 * 2 + 2 + 4 * 2) * 2 * 5, "%d cases", cases);
}

/* Every 16-bit value once, in grey and in each RGB channel: rounded to the nearest 8-bit one. */
static void test_16_bit_rounds_to_nearest(void)
{
	struct picture grey = {0}, rgb = {0};
	char why[PNGIN_WHY_MAX];
	bool made = picture_make(&grey, 256, 256, PNG_COLOR_TYPE_GRAY, 16, false, 0) &&
		    picture_make(&rgb, 256, 256, PNG_COLOR_TYPE_RGB, 16, false, 0);

	CHECK(made, "setup");
	for (uint32_t v = 0; made && v < 65536; v++) {
		grey.s[v] = (uint16_t)v;
		rgb.s[3 * v] = (uint16_t)v;
		rgb.s[3 * v + 1] = (uint16_t)(65535 - v);
		rgb.s[3 * v + 2] = (uint16_t)(v * 251);
	}
	/* the values either side of each rounding boundary: 257k + 128 and + 129 */
	CHECK(to8(128, 16) == 0 && to8(129, 16) == 1 && to8(65406, 16) == 254 &&
		      to8(65407, 16) == 255,
	      "the test's own rounding");
	CHECK(made && read_back_mismatches(&grey, why) == 0, "grey: %s", why);
	CHECK(made && read_back_mismatches(&rgb, why) == 0, "RGB: %s", why);
	free(grey.s);
	free(rgb.s);
}

/* A 1-bit grey picture w x h written by libpng, read: its result. */
static int read_size(uint32_t w, uint32_t h, struct pngin_image *img, char *why)
{
	struct picture p;
	struct membuf m = {0};
	int ret = -100;

	if (picture_make(&p, w, h, PNG_COLOR_TYPE_GRAY, 1, false, 0) && encode(&p, &m))
		ret = pngin_read_mem(m.p, m.len, img, why);
	free(p.s);
	free(m.p);
	return ret;
}

/*
 * A signature, an IHDR of w x h 8-bit RGBA, and the start of an IDAT
 * (no data): all libpng reads before the reader sees the size.
 */
static size_t header_only(uint8_t *out, uint32_t w, uint32_t h)
{
	static const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
	uint8_t *c = out + 8;

	memcpy(out, sig, 8);
	chunk_put_be32(c, 13);
	memcpy(c + 4, "IHDR", 4);
	chunk_put_be32(c + 8, w);
	chunk_put_be32(c + 12, h);
	memcpy(c + 16, (const uint8_t[5]){8, 6, 0, 0, 0}, 5);
	chunk_put_be32(c + 21, chunk_crc(c, 13));
	memcpy(c + 25, (const uint8_t[8]){0, 0, 0, 0, 'I', 'D', 'A', 'T'}, 8);
	return 8 + 25 + 8;
}

static void test_sides_over_16384_are_refused(void)
{
	struct pngin_image img;
	char why[PNGIN_WHY_MAX] = "";
	uint8_t hdr[64];
	size_t n;

	CHECK(read_size(16385, 1, &img, why) == -E2BIG && !img.px && strstr(why, "16385 x 1"),
	      "16385 wide: %s", why);
	CHECK(read_size(1, 16385, &img, why) == -E2BIG && !img.px && strstr(why, "over 16384"),
	      "16385 high: %s", why);
	CHECK(read_size(16384, 1, &img, why) == 0 && img.w == 16384 && img.h == 1 && img.px,
	      "16384 wide is read: %s", why);
	free(img.px);
	n = header_only(hdr, 0x7fffffffu, 0x7fffffffu);
	CHECK(pngin_read_mem(hdr, n, &img, why) == -E2BIG && !img.px,
	      "2^31 - 1 a side, no rows: refused before any is read: %s", why);
	n = header_only(hdr, 4096, 4096);
	CHECK(pngin_read_mem(hdr, n, &img, why) == -EINVAL && !img.px && strstr(why, "truncated"),
	      "4096 a side with no data: truncated, its 64 MiB freed: %s", why);
	n = header_only(hdr, 0x80000000u, 1);
	CHECK(pngin_read_mem(hdr, n, &img, why) == -EINVAL && !img.px && why[0],
	      "2^31 wide is no PNG: %s", why);
	n = header_only(hdr, 0, 5);
	CHECK(pngin_read_mem(hdr, n, &img, why) == -EINVAL && !img.px && why[0],
	      "0 wide: %s", why);
}

/* Pictures to damage: small, of the kinds with the most transformations. */
static bool damage_subject(int which, struct membuf *m)
{
	static const struct {
		int type, depth;
		bool trns;
		int interlace;
	} subj[] = {
		{PNG_COLOR_TYPE_RGB_ALPHA, 16, false, PNG_INTERLACE_ADAM7},
		{PNG_COLOR_TYPE_PALETTE, 4, true, PNG_INTERLACE_NONE},
		{PNG_COLOR_TYPE_GRAY, 2, true, PNG_INTERLACE_ADAM7},
		{PNG_COLOR_TYPE_RGB, 8, true, PNG_INTERLACE_NONE},
	};
	struct picture p;
	bool ok;

	rng_state = 100 + (uint64_t)which;
	ok = picture_make(&p, 11, 9, subj[which].type, subj[which].depth, subj[which].trns,
			  subj[which].interlace) &&
	     encode(&p, m);
	free(p.s);
	return ok;
}

static int devnull = -1;

/* A read's result is an error with a reason and no image, or an image of a size allowed. */
static bool well_behaved(int ret, const struct pngin_image *img, const char *why, int *images)
{
	size_t n;

	if (ret != 0)
		return !img->px && why[0] && (ret == -EINVAL || ret == -E2BIG || ret == -ENOMEM);
	if (!img->px || !img->w || !img->h || img->w > 16384 || img->h > 16384)
		return false;
	/* every pixel goes to a system call, where valgrind checks that each byte was written */
	n = (size_t)img->w * img->h * 4;
	(*images)++;
	return write(devnull, img->px, n) == (ssize_t)n;
}

static void test_truncated_files_are_errors(void)
{
	char why[PNGIN_WHY_MAX];

	for (int s = 0; s < 4; s++) {
		struct membuf m;
		int bad = 0;

		CHECK(damage_subject(s, &m), "subject %d", s);
		for (size_t len = 0; m.p && len < m.len; len++) {
			struct pngin_image img;
			int ret;

			why[0] = '\0';
			ret = pngin_read_mem(m.p, len, &img, why);
			if (ret != -EINVAL || img.px || !why[0]) {
				if (bad++ == 0)
					CHECK(0, "subject %d cut to %zu of %zu bytes: %d (%s)", s, len,
					      m.len, ret, why);
				free(img.px);
			}
		}
		CHECK(bad == 0, "subject %d: %d lengths not refused", s, bad);
		free(m.p);
	}
}

/*
 * Each byte of each subject changed by each mask: with the CRCs as they
 * are (libpng refuses a critical chunk's bad CRC) and set right (libpng
 * decodes the damage). Both errors and images come out of the second.
 */
static void test_changed_bytes_never_crash(void)
{
	static const uint8_t masks[] = {0x01, 0x10, 0x80, 0xff};
	char why[PNGIN_WHY_MAX];
	int images = 0, errors = 0, bad = 0, fixed_images = 0, fixed_errors = 0;

	for (int s = 0; s < 4; s++) {
		struct membuf m;
		uint8_t *copy;

		CHECK(damage_subject(s, &m), "subject %d", s);
		copy = m.p ? malloc(m.len) : NULL;
		for (size_t i = 0; copy && i < m.len; i++)
			for (size_t k = 0; k < sizeof(masks); k++)
				for (int fix = 0; fix <= 1; fix++) {
					struct pngin_image img;
					int before = images, ret;

					/* a copy: a length changed puts a CRC at the wrong place */
					memcpy(copy, m.p, m.len);
					copy[i] ^= masks[k];
					if (fix)
						chunks_fix_crc(copy, m.len);
					why[0] = '\0';
					ret = pngin_read_mem(copy, m.len, &img, why);
					if (!well_behaved(ret, &img, why, &images) && bad++ == 0)
						CHECK(0, "subject %d byte %zu ^ %#x%s: %d (%s)", s, i,
						      masks[k], fix ? ", CRCs set" : "", ret, why);
					errors += ret != 0;
					fixed_images += fix && images > before;
					fixed_errors += fix && ret != 0;
					free(img.px);
				}
		free(copy);
		free(m.p);
	}
	CHECK(bad == 0, "%d reads not well behaved", bad);
	CHECK(fixed_images > 0 && fixed_errors > 0 && errors > images / 4,
	      "the damage reached both outcomes: %d images, %d errors with CRCs set", fixed_images,
	      fixed_errors);
}

static char dir[] = "/tmp/test_png.XXXXXX";

static const char *path_in_dir(const char *name)
{
	static char path[sizeof(dir) + 64];

	snprintf(path, sizeof(path), "%s/%s", dir, name);
	return path;
}

static bool write_file(const char *path, const void *data, size_t n)
{
	FILE *f = fopen(path, "wb");
	bool ok = f && fwrite(data, 1, n, f) == n;

	return f && !fclose(f) && ok;
}

static void test_files(void)
{
	static const char text[] = "this is a text file, not a PNG at all\n";
	struct pngin_image img, mem;
	char why[PNGIN_WHY_MAX];
	struct membuf m;
	const char *p;

	CHECK(damage_subject(0, &m) && pngin_read_mem(m.p, m.len, &mem, why) == 0, "subject");
	if (!m.p)
		return;
	p = path_in_dir("good.png");
	CHECK(write_file(p, m.p, m.len) && pngin_read_file(p, &img, why) == 0 &&
		      img.w == mem.w && img.h == mem.h &&
		      !memcmp(img.px, mem.px, (size_t)img.w * img.h * 4),
	      "a file reads as its bytes in memory do: %s", why);
	free(img.px);
	p = path_in_dir("cut.png");
	for (size_t len = 0; len < m.len; len += 1 + len / 3)
		CHECK(write_file(p, m.p, len) && pngin_read_file(p, &img, why) == -EINVAL &&
			      !img.px && strstr(why, len < 8 ? "too short" : "truncated"),
		      "cut to %zu: %s", len, why);
	CHECK(pngin_read_file(path_in_dir("missing.png"), &img, why) == -ENOENT && !img.px &&
		      !strcmp(why, strerror(ENOENT)),
	      "missing: %s", why);
	CHECK(pngin_read_file(dir, &img, why) == -EISDIR && !img.px && !strcmp(why, strerror(EISDIR)),
	      "a directory: %s", why);
	p = path_in_dir("text.png");
	CHECK(write_file(p, text, sizeof(text) - 1) && pngin_read_file(p, &img, why) == -EINVAL &&
		      !img.px && strstr(why, "Not a PNG file"),
	      "text: %s", why);
	p = path_in_dir("empty.png");
	CHECK(write_file(p, "", 0) && pngin_read_file(p, &img, why) == -EINVAL && !img.px &&
		      strstr(why, "too short to be a PNG file"),
	      "empty: %s", why);
	free(m.p);
	free(mem.px);
}

/* The fuzz target's seeds: one small PNG of each colour type, and tRNS and Adam7. */
static int write_seeds(const char *to)
{
	static const struct {
		const char *name;
		int type, depth;
		bool trns;
		int interlace;
		uint32_t w, h;
	} seeds[] = {
		{"grey1.png", PNG_COLOR_TYPE_GRAY, 1, false, 0, 9, 5},
		{"grey2-trns-adam7.png", PNG_COLOR_TYPE_GRAY, 2, true, 1, 7, 7},
		{"grey16-trns.png", PNG_COLOR_TYPE_GRAY, 16, true, 0, 4, 3},
		{"grey-alpha8-adam7.png", PNG_COLOR_TYPE_GRAY_ALPHA, 8, false, 1, 5, 6},
		{"rgb8-trns.png", PNG_COLOR_TYPE_RGB, 8, true, 0, 6, 4},
		{"rgb16-adam7.png", PNG_COLOR_TYPE_RGB, 16, false, 1, 9, 9},
		{"rgba16-adam7.png", PNG_COLOR_TYPE_RGB_ALPHA, 16, false, 1, 3, 10},
		{"palette4-trns.png", PNG_COLOR_TYPE_PALETTE, 4, true, 0, 8, 8},
		{"palette8-adam7.png", PNG_COLOR_TYPE_PALETTE, 8, false, 1, 10, 3},
	};
	char path[512];

	rng_state = 7;
	for (size_t i = 0; i < sizeof(seeds) / sizeof(seeds[0]); i++) {
		struct picture p;
		struct membuf m = {0};
		bool ok = picture_make(&p, seeds[i].w, seeds[i].h, seeds[i].type, seeds[i].depth,
				       seeds[i].trns, seeds[i].interlace) &&
			  encode(&p, &m);

		snprintf(path, sizeof(path), "%s/%s", to, seeds[i].name);
		ok = ok && write_file(path, m.p, m.len);
		free(p.s);
		free(m.p);
		if (!ok) {
			fprintf(stderr, "test_png: cannot write %s\n", path);
			return 1;
		}
	}
	return 0;
}

int main(int argc, char **argv)
{
	if (argc == 3 && !strcmp(argv[1], "--write-seeds"))
		return write_seeds(argv[2]);
	devnull = open("/dev/null", O_WRONLY | O_CLOEXEC);
	if (!mkdtemp(dir) || devnull < 0)
		return 1;
	RUN(test_every_kind_reads_as_computed);
	RUN(test_16_bit_rounds_to_nearest);
	RUN(test_sides_over_16384_are_refused);
	RUN(test_truncated_files_are_errors);
	RUN(test_changed_bytes_never_crash);
	RUN(test_files);
	unlink(path_in_dir("good.png"));
	unlink(path_in_dir("cut.png"));
	unlink(path_in_dir("text.png"));
	unlink(path_in_dir("empty.png"));
	rmdir(dir);
	close(devnull);
	return check_done();
}
