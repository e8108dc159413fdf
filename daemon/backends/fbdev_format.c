/* SPDX-License-Identifier: MIT */
/* fbdev modes to scanout formats: packed true colour only, matched by bitfields. */
#include <stdbool.h>
#include <stddef.h>

#include "fbdev_format.h"
#include "proto.h"

struct layout {
	uint32_t bpp;
	uint32_t r_off, r_len, g_off, g_len, b_off, b_len;
	uint32_t format;
};

/* Little-endian pixel words; RGB888 is B, G, R in memory, i.e. 0xRRGGBB. */
static const struct layout layouts[] = {
	{32, 16, 8, 8, 8, 0, 8, PROTO_FORMAT_XRGB8888},
	{32, 0, 8, 8, 8, 16, 8, PROTO_FORMAT_XBGR8888},
	{24, 16, 8, 8, 8, 0, 8, PROTO_FORMAT_RGB888},
	{16, 11, 5, 5, 6, 0, 5, PROTO_FORMAT_RGB565},
	{16, 0, 5, 5, 6, 11, 5, PROTO_FORMAT_BGR565},
};

static bool layout_fits(const struct layout *l, const struct fb_var_screeninfo *v)
{
	return v->bits_per_pixel == l->bpp && v->red.offset == l->r_off &&
	       v->red.length == l->r_len && v->green.offset == l->g_off &&
	       v->green.length == l->g_len && v->blue.offset == l->b_off &&
	       v->blue.length == l->b_len;
}

/* An alpha channel in the top byte of a 32-bit pixel: write it opaque. */
static uint32_t with_alpha(uint32_t format, const struct fb_var_screeninfo *v)
{
	if (format == PROTO_FORMAT_XRGB8888 && v->transp.length == 8 && v->transp.offset == 24)
		return PROTO_FORMAT_ARGB8888;
	return format;
}

static const char *refusal(const struct fb_var_screeninfo *var, const struct fb_fix_screeninfo *fix)
{
	if (fix->type != FB_TYPE_PACKED_PIXELS)
		return "not a packed-pixel framebuffer";
	if (var->bits_per_pixel < 16)
		return "fewer than 16 bits per pixel";
	if (fix->visual == FB_VISUAL_PSEUDOCOLOR || fix->visual == FB_VISUAL_STATIC_PSEUDOCOLOR)
		return "a palette (pseudocolour) mode";
	if (fix->visual != FB_VISUAL_TRUECOLOR)
		return "not a true-colour mode";
	if (var->grayscale)
		return "a greyscale mode";
	if (var->red.msb_right || var->green.msb_right || var->blue.msb_right)
		return "bitfields with the most significant bit on the right";
	if (fix->line_length < (uint64_t)var->xres * var->bits_per_pixel / 8)
		return "a line length shorter than a row of pixels";
	return NULL;
}

uint32_t fbdev_format(const struct fb_var_screeninfo *var, const struct fb_fix_screeninfo *fix,
		      const char **why)
{
	*why = refusal(var, fix);
	if (*why)
		return 0;
	for (size_t i = 0; i < sizeof(layouts) / sizeof(layouts[0]); i++) {
		if (layout_fits(&layouts[i], var))
			return with_alpha(layouts[i].format, var);
	}
	*why = "a bitfield layout rasterd does not convert to";
	return 0;
}
