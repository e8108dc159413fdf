// SPDX-License-Identifier: MIT
/*
 * Reading a PNG of any kind as 8-bit straight ARGB (pngin.h) with libpng's
 * transformations: from a file or from memory through one read callback.
 * libpng reports errors by longjmp to the setjmp in decode(), which frees
 * what was allocated since; the words of the error are kept for the caller.
 */
#include <errno.h>
#include <png.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pngin.h"

/* Where the bytes come from, and where a failure is described. */
struct source {
	FILE *f;		/* NULL: from data */
	const uint8_t *data;	/* len bytes */
	size_t len, pos;	/* pos: bytes read so far, from either */
	int err;		/* errno of a failed read, else 0 */
	char *why;		/* PNGIN_WHY_MAX bytes */
};

static void on_error(png_structp png, png_const_charp msg)
{
	struct source *s = png_get_error_ptr(png);

	snprintf(s->why, PNGIN_WHY_MAX, "%s", msg);
	png_longjmp(png, 1);
}

/* Warnings (an ancillary chunk's bad CRC, an odd profile) leave the image as good as read. */
static void on_warning(png_structp png, png_const_charp msg)
{
	(void)png;
	(void)msg;
}

static void read_bytes(png_structp png, png_bytep out, size_t n)
{
	struct source *s = png_get_io_ptr(png);
	size_t got = n;

	if (s->f) {
		got = fread(out, 1, n, s->f);
		if (got < n && ferror(s->f)) {
			s->err = errno ? errno : EIO;
			png_error(png, strerror(s->err));
		}
	} else if (s->len - s->pos < n) {
		got = s->len - s->pos;
	} else {
		memcpy(out, s->data + s->pos, n);
	}
	s->pos += got;
	if (got == n)
		return;
	if (s->pos < 8)
		png_error(png, "too short to be a PNG file");
	png_error(png, "truncated: the file ends before the image does");
}

/* Ask libpng for 8-bit RGBA rows, whatever the image's kind, all passes of Adam7 merged. */
static void transform_to_rgba8(png_structp png, png_infop info)
{
	int type = png_get_color_type(png, info);
	bool trns = png_get_valid(png, info, PNG_INFO_tRNS);

	if (png_get_bit_depth(png, info) == 16)
		png_set_scale_16(png);
	if (type == PNG_COLOR_TYPE_PALETTE)
		png_set_palette_to_rgb(png);
	if (type == PNG_COLOR_TYPE_GRAY)
		png_set_expand_gray_1_2_4_to_8(png);
	if (trns)
		png_set_tRNS_to_alpha(png);
	if (!(type & PNG_COLOR_MASK_COLOR))
		png_set_gray_to_rgb(png);
	if (!(type & PNG_COLOR_MASK_ALPHA) && !trns)
		png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
	png_set_interlace_handling(png);
}

/* R, G, B, A bytes in place to 0xAARRGGBB. */
static void rgba_to_argb(uint32_t *px, size_t n)
{
	for (size_t i = 0; i < n; i++) {
		const uint8_t *b = (const uint8_t *)&px[i];

		px[i] = (uint32_t)b[3] << 24 | (uint32_t)b[0] << 16 | (uint32_t)b[1] << 8 | b[2];
	}
}

static int decode(png_structp png, png_infop info, struct pngin_image *img, char *why)
{
	uint32_t *volatile px = NULL;
	png_bytep *volatile rows = NULL;
	png_uint_32 w, h;

	if (setjmp(png_jmpbuf(png))) {
		free(px);
		free(rows);
		return -EINVAL;
	}
	/* the side is ours to limit, once the header is read, before any row */
	png_set_user_limits(png, PNG_UINT_31_MAX, PNG_UINT_31_MAX);
	png_read_info(png, info);
	w = png_get_image_width(png, info);
	h = png_get_image_height(png, info);
	if (w > PNGIN_MAX_SIDE || h > PNGIN_MAX_SIDE) {
		snprintf(why, PNGIN_WHY_MAX, "%lu x %lu pixels: over %u a side", (unsigned long)w,
			 (unsigned long)h, PNGIN_MAX_SIDE);
		return -E2BIG;
	}
	transform_to_rgba8(png, info);
	png_read_update_info(png, info);
	if (png_get_rowbytes(png, info) != (size_t)w * 4)
		png_error(png, "rows of an unexpected layout after the transformations");
	px = malloc((size_t)w * h * 4);
	rows = malloc(h * sizeof(*rows));
	if (!px || !rows) {
		free(px);
		free(rows);
		snprintf(why, PNGIN_WHY_MAX, "out of memory for %lu x %lu pixels",
			 (unsigned long)w, (unsigned long)h);
		return -ENOMEM;
	}
	for (png_uint_32 y = 0; y < h; y++)
		rows[y] = (png_bytep)(px + (size_t)y * w);
	png_read_image(png, rows);
	png_read_end(png, NULL);
	free(rows);
	rgba_to_argb(px, (size_t)w * h);
	*img = (struct pngin_image){px, w, h};
	return 0;
}

static int read_png(struct source *s, struct pngin_image *img)
{
	png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, s, on_error, on_warning);
	png_infop info = png ? png_create_info_struct(png) : NULL;
	int ret = -ENOMEM;

	s->why[0] = '\0';
	if (info) {
		png_set_read_fn(png, s, read_bytes);
		ret = decode(png, info, img, s->why);
	} else {
		snprintf(s->why, PNGIN_WHY_MAX, "out of memory");
	}
	png_destroy_read_struct(&png, &info, NULL);
	return ret == -EINVAL && s->err ? -s->err : ret;
}

int pngin_read_mem(const void *data, size_t len, struct pngin_image *img,
		   char why[PNGIN_WHY_MAX])
{
	struct source s = {.data = data, .len = len, .why = why};

	*img = (struct pngin_image){0};
	return read_png(&s, img);
}

int pngin_read_file(const char *path, struct pngin_image *img, char why[PNGIN_WHY_MAX])
{
	struct source s = {.why = why};
	int ret;

	*img = (struct pngin_image){0};
	s.f = fopen(path, "rb");
	if (!s.f) {
		ret = -errno;
		snprintf(why, PNGIN_WHY_MAX, "%s", strerror(-ret));
		return ret;
	}
	ret = read_png(&s, img);
	fclose(s.f);
	return ret;
}
