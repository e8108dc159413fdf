/* SPDX-License-Identifier: MIT */
/*
 * The mem backend's shared-memory framebuffer file, for readers in other
 * processes (tests, rasterctl, viewers).
 *
 * Layout: a struct mem_header at offset 0, then two pages of pixels at
 * header_size and header_size + page_size. Every field is little-endian.
 * Rows are stride bytes apart, pixels in the page's format (enum
 * proto_format, see proto.h; RGB888 is B, G, R in memory order).
 *
 * The writer only ever writes the page that is not front. To show it, it
 * release-stores front (0 or 1), then release-stores frame (frames shown so
 * far, starting at 0 before the first present), then issues a full fence
 * before it writes pixels again. A reader takes a consistent copy with:
 *
 *	do {
 *		f = __atomic_load_n(&h->frame, __ATOMIC_ACQUIRE);
 *		i = __atomic_load_n(&h->front, __ATOMIC_ACQUIRE);
 *		copy page i;
 *		__atomic_thread_fence(__ATOMIC_ACQUIRE);
 *	} while (__atomic_load_n(&h->frame, __ATOMIC_RELAXED) != f);
 *
 * (the copied page is only rewritten after another flip, which changes
 * frame first). The file stays behind when the daemon exits, showing its
 * last frame like a screen that is left on.
 */
#ifndef MEM_FORMAT_H
#define MEM_FORMAT_H

#include <stdint.h>

#define MEM_MAGIC 0x4d445352u /* "RSDM" in memory order */
#define MEM_VERSION 1u
#define MEM_PAGES 2u

struct mem_header {
	uint32_t magic;
	uint32_t version;
	uint32_t header_size; /* offset of page 0; a multiple of the page size */
	uint32_t page_size;   /* bytes from one page to the next */
	uint32_t width, height;
	uint32_t stride; /* bytes per row, a multiple of 4 */
	uint32_t format; /* enum proto_format */
	uint32_t front;	 /* index of the page on screen */
	uint32_t blanked; /* 1 while the display is blanked (BLANK), else 0 */
	uint64_t frame; /* frames shown so far */
};
_Static_assert(sizeof(struct mem_header) == 48, "mem header layout");

#endif
