/* SPDX-License-Identifier: MIT */
/* rasterctl's PNG writer: the only code that uses libpng. */
#ifndef PNGOUT_H
#define PNGOUT_H

#include <stdint.h>

/* Write w x h pixels (0xXXRRGGBB, row after row) to path as RGB: 0 or a negative errno. */
int pngout_write(const char *path, const uint32_t *px, uint32_t w, uint32_t h);

#endif
