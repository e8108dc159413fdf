/* SPDX-License-Identifier: MIT */
/*
 * rasterctl's PNG reader: a PNG of any kind as 8-bit straight ARGB, the
 * texels rasterctl's `image` and `texture` upload.
 */
#ifndef PNGIN_H
#define PNGIN_H

#include <stddef.h>
#include <stdint.h>

/* The largest side read, the protocol's largest texture side. */
#define PNGIN_MAX_SIDE 16384u

/* Longest description of why a read failed, NUL included. */
#define PNGIN_WHY_MAX 160

/* An image: w x h pixels 0xAARRGGBB, straight alpha, row after row; px is malloc'd. */
struct pngin_image {
	uint32_t *px;
	uint32_t w, h;
};

/*
 * Read the PNG file at path into img: every colour type (grey, grey and
 * alpha, RGB, RGBA, palette) at every bit depth, interlaced or not; 16-bit
 * samples rounded to the nearest 8-bit value, fewer bits scaled up, a
 * palette's or tRNS's transparency made alpha, pixels without alpha
 * opaque; samples as stored, no gamma or colour management. A file that
 * ends before its IEND is truncated.
 *
 * 0 and img->px for the caller to free (why empty); else img->px NULL, a
 * description in why and: the errno of opening or reading the file,
 * -EINVAL for what is not a PNG, corrupt or truncated (libpng's words in
 * why), -E2BIG for a side over PNGIN_MAX_SIDE (nothing decoded), -ENOMEM.
 * The pixels are allocated once the header is read, before the rows are:
 * a short file claiming 16384 x 16384 takes 1 GiB until its end is met.
 */
int pngin_read_file(const char *path, struct pngin_image *img, char why[PNGIN_WHY_MAX]);

/* The same from the len bytes at data. */
int pngin_read_mem(const void *data, size_t len, struct pngin_image *img,
		   char why[PNGIN_WHY_MAX]);

#endif
