/* SPDX-License-Identifier: MIT */
/* Pixel format conversion from the XRGB8888 shadow to scanout formats. */
#ifndef CONVERT_H
#define CONVERT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "rect.h"

/*
 * Convert rectangle r of src (XRGB8888, stride in pixels) into dst, a buffer
 * of format (enum proto_format) whose rows are dst_stride bytes apart, at the
 * same coordinates. Only writes dst, never reads it (scanout memory is slow
 * to read). dither: ordered 4x4 dithering for 16-bit formats. The X byte of
 * src is ignored (it may hold an opaque layer's alpha).
 */
void convert_rect(uint32_t format, void *dst, size_t dst_stride,
		  const uint32_t *src, int32_t src_stride,
		  struct raster_rect r, bool dither);

/* Copy n XRGB8888 pixels with the X byte cleared, at memory speed. */
void convert_row_xrgb(uint32_t *restrict dst, const uint32_t *restrict src, size_t n);

#endif
