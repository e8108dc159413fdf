/* SPDX-License-Identifier: MIT */
/* Which scanout format an fbdev mode is, from its bitfields and line length. */
#ifndef FBDEV_FORMAT_H
#define FBDEV_FORMAT_H

#include <stdint.h>
#include <linux/fb.h>

/*
 * The enum proto_format whose memory layout the mode has, or 0 with *why
 * saying what is unsupported (palette, below 16 bpp, odd bitfields ...).
 * Decided from the bitfields, never from bits_per_pixel alone.
 */
uint32_t fbdev_format(const struct fb_var_screeninfo *var, const struct fb_fix_screeninfo *fix,
		      const char **why);

#endif
