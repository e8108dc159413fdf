/* SPDX-License-Identifier: MIT */
/*
 * The COLOR words of rasterctl and its scene files: CSS hex (#rgb, #rgba,
 * #rrggbb, #rrggbbaa: alpha last), the protocol's hex (0xRRGGBB opaque,
 * 0xAARRGGBB: alpha first) and the CSS Color 4 named colours with
 * transparent, case-insensitive. Where CSS and X11 name a colour alike but
 * differently (gray, green, maroon, purple), the CSS value is the one.
 * Pure: no I/O.
 */
#ifndef COLOR_H
#define COLOR_H

#include <stddef.h>
#include <stdint.h>

/* What a COLOR may be, for messages. */
#define COLOR_ACCEPTED "#rgb, #rgba, #rrggbb, #rrggbbaa, 0xRRGGBB, 0xAARRGGBB or a CSS name"

/* The longest colour name, NUL not counted. */
#define COLOR_NAME_MAX 20

/*
 * s as 0xAARRGGBB, not premultiplied: 0, or -EINVAL with *why a static
 * text saying what is wrong with it (nothing is written to *argb then).
 */
int color_parse(const char *s, uint32_t *argb, const char **why);

/* The name of colour i in strcmp order, lower case, and its value; NULL past the last. */
const char *color_name(size_t i, uint32_t *argb);

#endif
