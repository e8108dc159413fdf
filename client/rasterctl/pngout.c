// SPDX-License-Identifier: MIT
/* Writing a snapshot (0xffRRGGBB pixels) as an 8-bit RGB PNG file. */
#include <errno.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>

#include "pngout.h"

/* Convert and write each row; 0 or -EIO (libpng reports through longjmp). */
static int write_rows(png_structp png, png_infop info, const uint32_t *px,
		      uint32_t w, uint32_t h, uint8_t *row)
{
	if (setjmp(png_jmpbuf(png)))
		return -EIO;
	png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
		     PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
	png_write_info(png, info);
	for (uint32_t y = 0; y < h; y++) {
		for (uint32_t x = 0; x < w; x++) {
			uint32_t p = px[(size_t)y * w + x];

			row[3 * x] = (uint8_t)(p >> 16);
			row[3 * x + 1] = (uint8_t)(p >> 8);
			row[3 * x + 2] = (uint8_t)p;
		}
		png_write_row(png, row);
	}
	png_write_end(png, NULL);
	return 0;
}

int pngout_write(const char *path, const uint32_t *px, uint32_t w, uint32_t h)
{
	png_structp png = NULL;
	png_infop info = NULL;
	uint8_t *row = NULL;
	FILE *f;
	int ret = -ENOMEM;

	f = fopen(path, "wb");
	if (!f)
		return -errno;
	png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
	info = png ? png_create_info_struct(png) : NULL;
	row = malloc((size_t)w * 3 + 1);
	if (!png || !info || !row)
		goto out;
	png_init_io(png, f);
	ret = write_rows(png, info, px, w, h, row);
out:
	png_destroy_write_struct(&png, &info);
	free(row);
	if (fclose(f) && !ret)
		ret = -EIO;
	return ret;
}
