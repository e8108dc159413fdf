// SPDX-License-Identifier: MIT
/*
 * fbdev_format: the format chosen for a mode's bitfields must lay pixels
 * out exactly as the bitfields say. The oracle packs each colour straight
 * from the bitfields (channel rounded to nearest, shifted to its offset,
 * little-endian bytes) and compares with convert_rect in the chosen format.
 */
#include <math.h>
#include <string.h>

#include "../check.h"
#include "convert.h"
#include "backends/fbdev_format.h"

struct mode {
	const char *name;
	uint32_t bpp;
	uint32_t r_off, r_len, g_off, g_len, b_off, b_len, a_off, a_len;
};

static const struct mode supported[] = {
	{"xrgb8888", 32, 16, 8, 8, 8, 0, 8, 0, 0}, {"argb8888", 32, 16, 8, 8, 8, 0, 8, 24, 8},
	{"xbgr8888", 32, 0, 8, 8, 8, 16, 8, 0, 0}, {"rgb888", 24, 16, 8, 8, 8, 0, 8, 0, 0},
	{"rgb565", 16, 11, 5, 5, 6, 0, 5, 0, 0},   {"bgr565", 16, 0, 5, 5, 6, 11, 5, 0, 0},
};

static const uint32_t colours[] = {
	0x000000, 0xffffff, 0xff0000, 0x00ff00, 0x0000ff, 0x123456,
	0x808080, 0x7f7f7f, 0x04080c, 0xfbf7f3, 0x010203, 0xc0ffee,
};
#define NCOLOURS (sizeof(colours) / sizeof(colours[0]))

static void screeninfo(const struct mode *m, uint32_t xres, struct fb_var_screeninfo *v,
		       struct fb_fix_screeninfo *f)
{
	memset(v, 0, sizeof(*v));
	memset(f, 0, sizeof(*f));
	v->xres = xres;
	v->yres = 1;
	v->bits_per_pixel = m->bpp;
	v->red = (struct fb_bitfield){m->r_off, m->r_len, 0};
	v->green = (struct fb_bitfield){m->g_off, m->g_len, 0};
	v->blue = (struct fb_bitfield){m->b_off, m->b_len, 0};
	v->transp = (struct fb_bitfield){m->a_off, m->a_len, 0};
	f->type = FB_TYPE_PACKED_PIXELS;
	f->visual = FB_VISUAL_TRUECOLOR;
	f->line_length = xres * m->bpp / 8;
}

static uint32_t channel(uint32_t v, uint32_t len, uint32_t off)
{
	uint32_t max = (1u << len) - 1;

	return (uint32_t)floor(v * max / 255.0 + 0.5) << off;
}

static uint32_t oracle_pixel(const struct mode *m, uint32_t rgb)
{
	uint32_t p = channel(rgb >> 16 & 255, m->r_len, m->r_off) |
		     channel(rgb >> 8 & 255, m->g_len, m->g_off) |
		     channel(rgb & 255, m->b_len, m->b_off);

	return m->a_len ? p | ((1u << m->a_len) - 1) << m->a_off : p;
}

static void test_bitfields_give_the_layout_they_describe(void)
{
	for (size_t i = 0; i < sizeof(supported) / sizeof(supported[0]); i++) {
		const struct mode *m = &supported[i];
		struct fb_var_screeninfo v;
		struct fb_fix_screeninfo f;
		uint8_t got[NCOLOURS * 4], want[NCOLOURS * 4];
		const char *why = NULL;

		screeninfo(m, NCOLOURS, &v, &f);
		uint32_t format = fbdev_format(&v, &f, &why);

		CHECK(format != 0, "%s refused: %s", m->name, why ? why : "?");
		if (!format)
			continue;
		memset(got, 0xa5, sizeof(got));
		convert_rect(format, got, f.line_length, colours, NCOLOURS,
			     (struct raster_rect){0, 0, NCOLOURS, 1}, false);
		for (size_t c = 0; c < NCOLOURS; c++) {
			uint32_t p = oracle_pixel(m, colours[c]);

			for (uint32_t k = 0; k < m->bpp / 8; k++)
				want[c * m->bpp / 8 + k] = (uint8_t)(p >> (8 * k));
		}
		for (size_t c = 0; c < NCOLOURS; c++) {
			size_t n = m->bpp / 8;

			CHECK(memcmp(got + c * n, want + c * n, n) == 0,
			      "%s: colour %06x packed wrongly", m->name, colours[c]);
		}
	}
}

static void test_refuses(const char *what, const struct mode *m,
			 void (*spoil)(struct fb_var_screeninfo *, struct fb_fix_screeninfo *))
{
	struct fb_var_screeninfo v;
	struct fb_fix_screeninfo f;
	const char *why = NULL;

	screeninfo(m, 16, &v, &f);
	if (spoil)
		spoil(&v, &f);
	CHECK(fbdev_format(&v, &f, &why) == 0, "%s accepted", what);
	CHECK(why && *why, "%s refused without a reason", what);
}

static void palette(struct fb_var_screeninfo *v, struct fb_fix_screeninfo *f)
{
	(void)v;
	f->visual = FB_VISUAL_PSEUDOCOLOR;
}

static void short_lines(struct fb_var_screeninfo *v, struct fb_fix_screeninfo *f)
{
	f->line_length = v->xres * v->bits_per_pixel / 8 - 1;
}

static void greyscale(struct fb_var_screeninfo *v, struct fb_fix_screeninfo *f)
{
	(void)f;
	v->grayscale = 1;
}

static void test_refuses_what_it_cannot_show(void)
{
	static const struct mode rgb555 = {"rgb555", 16, 10, 5, 5, 5, 0, 5, 0, 0};
	static const struct mode rgb332 = {"rgb332", 8, 5, 3, 2, 3, 0, 2, 0, 0};
	static const struct mode rgb444 = {"xrgb4444 in 32 bpp", 32, 8, 4, 4, 4, 0, 4, 0, 0};

	/* Same bpp as RGB565, other bitfields: bpp alone must not decide. */
	test_refuses("RGB555", &rgb555, NULL);
	test_refuses("8 bpp", &rgb332, NULL);
	test_refuses("odd 32-bit bitfields", &rgb444, NULL);
	test_refuses("a palette mode", &supported[4], palette);
	test_refuses("short lines", &supported[0], short_lines);
	test_refuses("greyscale", &supported[0], greyscale);
}

int main(void)
{
	RUN(test_bitfields_give_the_layout_they_describe);
	RUN(test_refuses_what_it_cannot_show);
	return check_done();
}
