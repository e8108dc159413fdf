/* SPDX-License-Identifier: MIT */
/*
 * The demo scene of `make demo`: two clients, each with a layer. The lower
 * one shows a gradient sky, an antialiased rosette of polygons, even-odd
 * and nonzero stars, wide polylines with miter, round and bevel joins, a
 * fan of hairlines and a Gouraud-shaded cube in perspective, cut by a
 * translucent plane through the depth buffer, the cube's faces tinting a
 * brick texture, a depth of field panel averaged in the accumulation
 * buffer, a motion-blurred wheel, stripes seen through a star in the
 * antialiased mask, and a PNG logo with an alpha channel, and below them a
 * strip of text: a title, a paragraph laid out with rd_text_measure, a
 * right-to-left Arabic line, a Devanagari line from a fallback font and a
 * rotated label; the upper one is a
 * translucent panel with rings, placed over part of it. Once both frames are on screen it runs the
 * command given after "--" (e.g. rasterctl snapshot demo.png) while the
 * layers are still shown, and exits with that command's status.
 *
 * Usage: demo [--logo FILE.png] [SOCKET] [-- COMMAND [ARG]...]
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "rasterctl/pngin.h"
#include "rasterd.h"

#define PI 3.14159265358979323846
#define MAX_PTS 256

static void sky(struct rd_conn *c, float w, float h)
{
	for (int y = 0; y < (int)h; y += 2) {
		double t = y / h;
		uint32_t r = (uint32_t)(18 + 40 * t), g = (uint32_t)(24 + 20 * t);
		uint32_t b = (uint32_t)(60 + 50 * (1 - t));

		rd_set_color(c, 0xff000000u | r << 16 | g << 8 | b);
		rd_rect(c, 0, (float)y, w, 2);
	}
}

/* Twelve overlapping translucent petals around (cx, cy). */
static void rosette(struct rd_conn *c, float cx, float cy, float r)
{
	static const uint32_t colours[3] = {0xb0ff5a5a, 0xb0ffc14d, 0xb05ad1ff};

	for (int i = 0; i < 12; i++) {
		double a = i * PI / 6;
		struct rd_point p[4] = {
			{cx, cy},
			{(float)(cx + r * 0.55 * cos(a - 0.32)),
			 (float)(cy + r * 0.55 * sin(a - 0.32))},
			{(float)(cx + r * cos(a)), (float)(cy + r * sin(a))},
			{(float)(cx + r * 0.55 * cos(a + 0.32)),
			 (float)(cy + r * 0.55 * sin(a + 0.32))},
		};
		uint32_t n = 4;

		rd_set_color(c, colours[i % 3]);
		rd_polygon(c, p, &n, 1);
	}
}

/* A star polygon {n/k}: one self-intersecting contour. */
static void star(struct rd_conn *c, float cx, float cy, float r, int n, int k,
		 enum rd_fill_rule rule, uint32_t argb)
{
	struct rd_point p[MAX_PTS];
	uint32_t count = (uint32_t)n;

	for (int i = 0; i < n; i++) {
		double a = -PI / 2 + 2 * PI * i * k / n;

		p[i] = (struct rd_point){(float)(cx + r * cos(a)), (float)(cy + r * sin(a))};
	}
	rd_set_fill_rule(c, rule);
	rd_set_color(c, argb);
	rd_polygon(c, p, &count, 1);
}

/* A ring: an outer and an inner circle, filled even-odd. */
static void ring(struct rd_conn *c, float cx, float cy, float r0, float r1, uint32_t argb)
{
	struct rd_point p[128];
	uint32_t counts[2] = {64, 64};

	for (int i = 0; i < 64; i++) {
		double a = 2 * PI * i / 64;

		p[i] = (struct rd_point){(float)(cx + r0 * cos(a)), (float)(cy + r0 * sin(a))};
		p[64 + i] = (struct rd_point){(float)(cx + r1 * cos(a)), (float)(cy + r1 * sin(a))};
	}
	rd_set_fill_rule(c, RD_FILL_EVEN_ODD);
	rd_set_color(c, argb);
	rd_polygon(c, p, counts, 2);
}

static void zigzags(struct rd_conn *c, float x, float y)
{
	static const enum rd_join joins[3] = {RD_JOIN_MITER, RD_JOIN_ROUND, RD_JOIN_BEVEL};
	static const enum rd_cap caps[3] = {RD_CAP_BUTT, RD_CAP_ROUND, RD_CAP_SQUARE};
	static const uint32_t colours[3] = {0xffffd166, 0xff06d6a0, 0xffef476f};

	for (int j = 0; j < 3; j++) {
		struct rd_point p[5];

		for (int i = 0; i < 5; i++)
			p[i] = (struct rd_point){x + 26.0f + i * 42.0f,
						 y + j * 62.0f + (i % 2 ? 8.0f : 44.0f)};
		rd_set_stroke(c, 14, caps[j], joins[j], 4);
		rd_set_color(c, colours[j]);
		rd_polyline(c, p, 5, false);
	}
	rd_set_stroke(c, 1, RD_CAP_BUTT, RD_JOIN_MITER, 4);
}

static void fan(struct rd_conn *c, float x, float y, float r)
{
	rd_set_stroke(c, 1, RD_CAP_BUTT, RD_JOIN_MITER, 4);
	rd_set_color(c, 0xe0e8f0ff);
	for (int i = 0; i <= 24; i++) {
		double a = PI / 2 + PI * i / 48;

		rd_line(c, x, y, (float)(x + r * cos(a)), (float)(y - r * sin(a)));
	}
}

/* The cube's texture id, and its side in texels. */
#define TILE_TEXTURE 1
#define TILE 64

/*
 * A grey tile of four bricks with dark mortar and a lit bevel, for the
 * faces' colours to tint: texels 0xAARRGGBB, straight alpha.
 */
static void tile(struct rd_conn *c)
{
	static uint32_t t[TILE * TILE];

	for (int y = 0; y < TILE; y++) {
		for (int x = 0; x < TILE; x++) {
			int row = y / (TILE / 4), bx = (x + (row % 2) * TILE / 4) % (TILE / 2);
			int by = y % (TILE / 4);
			bool mortar = bx < 2 || by < 2;
			uint32_t v = mortar ? 70 : (uint32_t)(200 + 40 * (by < 5) - 30 * (by > 13));

			v = v > 255 ? 255 : v;
			t[y * TILE + x] = 0xff000000u | v << 16 | v << 8 | v;
		}
	}
	rd_texture(c, TILE_TEXTURE, TILE, TILE, RD_TEXEL_ARGB8888, t, TILE * 4);
}

/* A point of the cube's world, turned and projected: pixels, and the eye depth as z and w. */
static struct rd_vertex project(const double p[3], float cx, float cy, float size, uint32_t argb)
{
	const double ay = 0.65, ax = -0.45, eye = 4.2, focal = 3.0;
	double x = p[0] * cos(ay) + p[2] * sin(ay), z = -p[0] * sin(ay) + p[2] * cos(ay);
	double y = p[1] * cos(ax) - z * sin(ax);
	double depth = eye + p[1] * sin(ax) + z * cos(ax);

	return (struct rd_vertex){.x = cx + size * focal * x / depth,
				  .y = cy - size * focal * y / depth,
				  .z = depth,
				  .w = depth,
				  .color = argb};
}

/*
 * A unit cube, each face with its own four corner colours, and a tilted
 * square through it, drawn as meshes with depth: the faces hide one
 * another and the plane shows only where it is nearer than the cube.
 */
static void cube(struct rd_conn *c, float cx, float cy, float size)
{
	static const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
					{2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
	static const uint32_t corners[8] = {0xffff5a5a, 0xffffc14d, 0xff5ad1ff, 0xff83d483,
					    0xffb07cff, 0xffffffff, 0xff3050ff, 0xffff7ad9};
	static const uint32_t plane_colours[4] = {0xa0ffe066, 0xa0ffffff, 0xa006d6a0, 0xa05ad1ff};
	struct rd_vertex v[24], q[4];
	uint32_t idx[36];

	for (int f = 0; f < 6; f++) {
		for (int k = 0; k < 4; k++) {
			int i = faces[f][k];
			double p[3] = {i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1};

			v[4 * f + k] = project(p, cx, cy, size, corners[(i + f) % 8]);
			v[4 * f + k].u = k == 1 || k == 2 ? 2 : 0;
			v[4 * f + k].v = k >= 2 ? 2 : 0;
		}
		uint32_t b = 4 * (uint32_t)f, tri[6] = {b, b + 1, b + 2, b, b + 2, b + 3};

		memcpy(idx + 6 * f, tri, sizeof(tri));
	}
	for (int k = 0; k < 4; k++) {
		double a = PI / 4 + k * PI / 2;
		double p[3] = {1.9 * cos(a), 0.35 * cos(a) - 0.25, 1.9 * sin(a)};

		q[k] = project(p, cx, cy, size, plane_colours[k]);
	}
	tile(c);
	rd_set_texture(c, TILE_TEXTURE, RD_FILTER_TRILINEAR, RD_WRAP_REPEAT, RD_WRAP_REPEAT);
	rd_set_depth(c, true, RD_DEPTH_LESS, true);
	rd_mesh(c, v, 24, idx, 36, RD_TRIANGLES,
		RD_VERTEX_COLOR | RD_VERTEX_Z | RD_VERTEX_W | RD_VERTEX_UV);
	rd_set_texture(c, 0, RD_FILTER_NEAREST, RD_WRAP_CLAMP, RD_WRAP_CLAMP);
	rd_free_texture(c, TILE_TEXTURE);
	rd_mesh(c, q, 4, (const uint32_t[]){0, 1, 2, 0, 2, 3}, 6, RD_TRIANGLES,
		RD_VERTEX_COLOR | RD_VERTEX_Z | RD_VERTEX_W);
	rd_set_depth(c, false, RD_DEPTH_LESS, true);
	rd_free_buffers(c, RD_BUFFER_DEPTH);
}

/* n points on a circle around (cx, cy), from angle a0, counter-clockwise on screen. */
static void disc(struct rd_dpoint *p, int n, double cx, double cy, double r, double a0)
{
	for (int i = 0; i < n; i++) {
		double a = a0 - 2 * PI * i / n;

		p[i] = (struct rd_dpoint){cx + r * cos(a), cy + r * sin(a)};
	}
}

/* A five-pointed star around (cx, cy): ten points, the inner ones at 0.45 r. */
static void star_points(struct rd_dpoint *p, double cx, double cy, double r)
{
	for (int i = 0; i < 10; i++) {
		double a = -PI / 2 + PI * i / 5, q = i % 2 ? 0.45 * r : r;

		p[i] = (struct rd_dpoint){cx + q * cos(a), cy + q * sin(a)};
	}
}

/* The depth of field panel's views: DOF_VIEWS points of a sunflower spiral over the lens. */
#define DOF_VIEWS 16

/*
 * One view of the depth of field scene through the lens point (lx, ly): a
 * shape at depth z moves by the lens offset times (z - focus) / z, so the
 * star at the focal depth stays put and the others smear when the views
 * are averaged.
 */
static void dof_view(struct rd_conn *c, float x, float y, float w, float h, double lx, double ly)
{
	static const struct {
		double u, v, r, z;
		uint32_t argb;
	} shapes[] = {
		{0.14, 0.28, 0.09, 5.0, 0xff5ad1ff}, {0.38, 0.24, 0.09, 5.0, 0xff83d483},
		{0.62, 0.28, 0.09, 5.0, 0xffb07cff}, {0.86, 0.24, 0.09, 5.0, 0xff5ad1ff},
		{0.50, 0.56, 0.30, 2.0, 0xffffe066}, {0.14, 0.82, 0.26, 1.1, 0xffef476f},
		{0.88, 0.84, 0.22, 1.1, 0xff06d6a0},
	};
	const double focus = 2.0;
	struct rd_dpoint p[48];

	rd_clear(c, 0xff1d2b44);
	rd_set_color(c, 0xff2c4064);
	rd_rect(c, x, y + h * 0.62f, w, h * 0.38f);
	for (size_t i = 0; i < sizeof(shapes) / sizeof(shapes[0]); i++) {
		double k = (shapes[i].z - focus) / shapes[i].z;
		double cx = x + w * shapes[i].u + lx * k, cy = y + h * shapes[i].v + ly * k;
		uint32_t n = shapes[i].z == focus ? 10 : 48;

		if (n == 10)
			star_points(p, cx, cy, h * shapes[i].r);
		else
			disc(p, 48, cx, cy, h * shapes[i].r, 0);
		rd_set_color(c, shapes[i].argb);
		rd_polygon_d(c, p, &n, 1);
	}
}

/*
 * Depth of field with the accumulation buffer: the panel's scene drawn
 * DOF_VIEWS times through points spread over a lens of radius aperture,
 * each view added with weight 1/DOF_VIEWS, the sum returned: the far row
 * of dots and the near discs blurred, the star at the focal depth sharp.
 */
static void depth_of_field(struct rd_conn *c, float x, float y, float w, float h, double aperture)
{
	const double golden = PI * (3 - sqrt(5));

	rd_set_fill_rule(c, RD_FILL_NONZERO);
	rd_set_clip(c, (int32_t)x, (int32_t)y, (uint32_t)w, (uint32_t)h);
	for (int i = 0; i < DOF_VIEWS; i++) {
		double r = aperture * sqrt((i + 0.5) / DOF_VIEWS), a = i * golden;

		dof_view(c, x, y, w, h, r * cos(a), r * sin(a));
		rd_accum(c, i ? RD_ACCUM_ACCUM : RD_ACCUM_LOAD, 1.0f / DOF_VIEWS);
	}
	rd_accum(c, RD_ACCUM_RETURN, 1);
	rd_reset_clip(c);
	rd_free_buffers(c, RD_BUFFER_ACCUM);
	rd_set_stroke(c, 2, RD_CAP_BUTT, RD_JOIN_MITER, 4);
	rd_set_color(c, 0xc0ffffff);
	rd_polyline(c, (struct rd_point[]){{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}}, 4,
		    true);
	rd_set_stroke(c, 1, RD_CAP_BUTT, RD_JOIN_MITER, 4);
}

#define SPOKES 10

/*
 * A wheel turning half its spokes' spacing while the shutter is open: the
 * spokes, hub and valve by MOTION, a rotation about the hub averaged over
 * 48 instants; the tyre, which turning leaves as it is, drawn still.
 */
static void wheel(struct rd_conn *c, double cx, double cy, double r)
{
	const struct rd_motion turn = {
		.pivot = {cx, cy},
		.from = {0, 0, 0, 1},
		.to = {0, 0, 0.3, 1},
		.samples = 48,
		.time = RD_TIME_REGULAR,
	};
	struct rd_dpoint p[128];
	uint32_t counts[SPOKES + 2];
	double t = r * 0.045, len = r * 0.86;

	/* every contour counter-clockwise on screen, so that nonzero fills their union */
	for (int i = 0; i < SPOKES; i++) {
		double a = 2 * PI * i / SPOKES, ca = cos(a), sa = sin(a);

		p[4 * i] = (struct rd_dpoint){cx - sa * t, cy + ca * t};
		p[4 * i + 1] = (struct rd_dpoint){cx + ca * len - sa * t, cy + sa * len + ca * t};
		p[4 * i + 2] = (struct rd_dpoint){cx + ca * len + sa * t, cy + sa * len - ca * t};
		p[4 * i + 3] = (struct rd_dpoint){cx + sa * t, cy - ca * t};
		counts[i] = 4;
	}
	disc(p + 4 * SPOKES, 24, cx, cy, r * 0.16, 0);
	counts[SPOKES] = 24;
	disc(p + 4 * SPOKES + 24, 16, cx + r * 0.7, cy, r * 0.07, 0);
	counts[SPOKES + 1] = 16;
	rd_set_fill_rule(c, RD_FILL_NONZERO);
	rd_set_color(c, 0xffe8eef8);
	rd_motion(c, p, counts, SPOKES + 2, &turn);
	disc(p, 64, cx, cy, r, 0);
	disc(p + 64, 64, cx, cy, r * 0.84, 0);
	rd_set_fill_rule(c, RD_FILL_EVEN_ODD);
	rd_set_color(c, 0xff3a3f4a);
	rd_polygon_d(c, p, (const uint32_t[]){64, 64}, 2);
}

/*
 * Stripes seen through a star cut in the antialiased mask: the star is
 * drawn into the mask only (colour writes off), then the stripes use the
 * mask, so their edges along the star are as smooth as the star's own.
 * The clip keeps the mask's work to the star's box.
 */
static void masked_star(struct rd_conn *c, double cx, double cy, double r)
{
	static const uint32_t colours[4] = {0xffef476f, 0xffffd166, 0xff06d6a0, 0xff118ab2};
	int32_t x0 = (int32_t)floor(cx - r), y0 = (int32_t)floor(cy - r);
	uint32_t side = (uint32_t)ceil(2 * r) + 2, ten = 10, four = 4;
	double bw = side / 6.0;
	struct rd_dpoint p[10];

	star_points(p, cx, cy, r);
	rd_set_clip(c, x0, y0, side, side);
	rd_set_mask(c, false, true, RD_MASK_REPLACE);
	rd_set_color_write(c, false);
	rd_set_fill_rule(c, RD_FILL_NONZERO);
	rd_polygon_d(c, p, &ten, 1);
	rd_set_color_write(c, true);
	rd_set_mask(c, true, false, RD_MASK_REPLACE);
	for (int i = 0; i < 12; i++) {
		double u = x0 - (double)side + i * bw, yb = y0 + (double)side;
		struct rd_dpoint band[4] = {
			{u, yb}, {u + bw, yb}, {u + bw + side, y0}, {u + side, y0}};

		rd_set_color(c, colours[i % 4]);
		rd_polygon_d(c, band, &four, 1);
	}
	rd_set_mask(c, false, false, RD_MASK_REPLACE);
	rd_reset_clip(c);
	rd_free_buffers(c, RD_BUFFER_MASK);
}

#define LOGO_TEXTURE 2

/* The PNG at path drawn at its own size at (x, y), its alpha blended: 0, or 1 with a message. */
static int logo(struct rd_conn *c, const char *path, float x, float y)
{
	struct pngin_image img;
	char why[PNGIN_WHY_MAX];

	if (pngin_read_file(path, &img, why) < 0) {
		fprintf(stderr, "demo: %s: %s\n", path, why);
		return 1;
	}
	rd_texture(c, LOGO_TEXTURE, img.w, img.h, RD_TEXEL_ARGB8888, img.px, img.w * 4);
	rd_image(c, LOGO_TEXTURE, x, y, img.w, img.h, RD_FILTER_BILINEAR);
	rd_free_texture(c, LOGO_TEXTURE);
	free(img.px);
	return 0;
}

/* The fonts of the text strip: found by fontconfig in the daemon. */
#define FONT_SANS 1
#define FONT_BOLD 2
#define FONT_DEVANAGARI 3

/* Whether utf8 set at (x, y) in s reaches past right: 0 or 1, or a negative errno. */
static int passes(struct rd_conn *c, double x, double y, const char *utf8,
		  const struct rd_text_style *s, double right)
{
	struct rd_text_extents e;
	int ret = rd_text_measure(c, x, y, utf8, strlen(utf8), s, &e, NULL);

	return ret < 0 ? ret : e.ink_x1 > right;
}

/*
 * Words laid out in lines from (x, y) to right, each line as long as fits
 * (measured before it is drawn), drawn as one run so that kerning holds
 * across its words; lines a line height apart (ascent + descent + gap).
 * 0 or a negative errno.
 */
static int paragraph(struct rd_conn *c, double x, double y, double right, const char *words,
		     const struct rd_text_style *s)
{
	char line[512], next[512];
	struct rd_text_extents e;
	size_t len = 0;
	int ret = rd_text_measure(c, x, y, "Hg", 2, s, &e, NULL);
	double step = e.ascent + e.descent + e.line_gap;

	for (const char *w = words; ret >= 0 && *w;) {
		size_t n = strcspn(w, " ");

		snprintf(next, sizeof(next), "%.*s%s%.*s", (int)len, line, len ? " " : "", (int)n, w);
		ret = len ? passes(c, x, y, next, s, right) : 0;
		if (ret == 1) {
			rd_text(c, x, y, line, len, s);
			y += step;
			snprintf(next, sizeof(next), "%.*s", (int)n, w);
		}
		if (ret >= 0)
			len = (size_t)snprintf(line, sizeof(line), "%s", next);
		w += n + (w[n] == ' ');
	}
	return ret < 0 ? ret : rd_text(c, x, y, line, len, s);
}

/*
 * The text strip at y0 of h pixels: a title in bold, a paragraph, an
 * Arabic line set right to left from the right edge, a Devanagari line
 * whose glyphs come from the fallback font, a label turned 15 degrees
 * clockwise.
 */
static int text_strip(struct rd_conn *c, float w, float y0, float h)
{
	static const char about[] =
		"Glyph outlines from FreeType, shaped by HarfBuzz with kerning (AVAWAY, To, "
		"Ty), ligatures (office, fluffy) and combining marks (e\xcc\x81 n\xcc\x83 "
		"u\xcc\x88\xcc\x81), flattened within 1/255 of a pixel and filled with the "
		"exact-area antialiasing of every polygon, cached as coverage masks. The "
		"client laid out this paragraph with rd_text_measure before drawing it.";
	static const char arabic[] = "\xd9\x86\xd8\xb5 \xd8\xb9\xd8\xb1\xd8\xa8\xd9\x8a "
				     "\xd9\x85\xd8\xaa\xd8\xb5\xd9\x84 \xd9\x85\xd9\x86 "
				     "\xd8\xa7\xd9\x84\xd9\x8a\xd9\x85\xd9\x8a\xd9\x86 "
				     "\xd8\xa5\xd9\x84\xd9\x89 \xd8\xa7\xd9\x84\xd9\x8a"
				     "\xd8\xb3\xd8\xa7\xd8\xb1";
	static const char hindi[] = "fallback: \xe0\xa4\xb9\xe0\xa4\xbf\xe0\xa4\xa8\xe0\xa5"
				    "\x8d\xe0\xa4\xa6\xe0\xa5\x80 \xe0\xa4\xaa\xe0\xa4\xbe"
				    "\xe0\xa4\xa0";
	static const char title[] = "Text in rasterd", label[] = "a label turned 15\xc2\xb0";
	struct rd_text_style s = rd_text_style_default(FONT_BOLD);
	const double a = 15 * PI / 180;

	rd_set_color(c, 0xe0101828);
	rd_rect(c, 0, y0, w, h);
	rd_set_color(c, 0x80ffffff);
	rd_rect(c, 0, y0, w, 1);
	rd_font_match(c, FONT_SANS, "DejaVu Sans");
	rd_font_match(c, FONT_BOLD, "DejaVu Sans:bold");
	rd_font_match(c, FONT_DEVANAGARI, "Lohit Devanagari");
	s.size = 28;
	rd_set_color(c, 0xffffd166);
	rd_text(c, 24, y0 + 40, title, strlen(title), &s);
	s = rd_text_style_default(FONT_SANS);
	s.size = 13.5;
	rd_set_color(c, 0xffe8eef8);
	if (paragraph(c, 24, y0 + 66, w * 0.6, about, &s) < 0)
		return -1;
	s.size = 21;
	s.align = RD_ALIGN_RIGHT;
	rd_set_color(c, 0xff83d483);
	rd_text(c, w - 20, y0 + 40, arabic, strlen(arabic), &s);
	s = rd_text_style_default(FONT_SANS);
	s.fallback = FONT_DEVANAGARI;
	s.size = 18;
	s.align = RD_ALIGN_RIGHT;
	rd_set_color(c, 0xffffa0c8);
	rd_text(c, w - 20, y0 + 80, hindi, strlen(hindi), &s);
	s = rd_text_style_default(FONT_BOLD);
	s.size = 20;
	s.m[0] = s.m[3] = cos(a);
	s.m[1] = -sin(a);
	s.m[2] = sin(a);
	rd_set_color(c, 0xff5ad1ff);
	rd_text(c, w * 0.64, y0 + 100, label, strlen(label), &s);
	return 0;
}

/* The scene's height above the text strip: 480 on the demo's 800 px wide display. */
static float scene_height(const struct rd_info *i)
{
	return floorf(i->width * 0.6f) < i->height ? floorf(i->width * 0.6f) : (float)i->height;
}

static int draw_background(struct rd_conn *c, const char *logo_path)
{
	const struct rd_info *i = rd_info(c);
	float w = (float)i->width, h = scene_height(i);
	float s = h / 480;

	rd_layer(c, 0, 0, 0, 0, 0, true);
	sky(c, w, (float)i->height);
	rosette(c, w * 0.14f, h * 0.27f, 100 * s);
	star(c, w * 0.38f, h * 0.26f, 88 * s, 5, 2, RD_FILL_EVEN_ODD, 0xffffe066);
	star(c, w * 0.235f, h * 0.70f, 60 * s, 7, 3, RD_FILL_EVEN_ODD, 0xfff78c6b);
	star(c, w * 0.085f, h * 0.70f, 60 * s, 7, 3, RD_FILL_NONZERO, 0xff83d483);
	zigzags(c, w * 0.5f, h * 0.08f);
	fan(c, w - 12, h - 12, 250 * s);
	cube(c, w * 0.9f, h * 0.235f, 46 * s);
	depth_of_field(c, floorf(w * 0.33f), floorf(h * 0.54f), floorf(w * 0.24f),
		       floorf(h * 0.26f), 9 * s);
	wheel(c, w * 0.385, h * 0.9, 42 * s);
	masked_star(c, w * 0.51, h * 0.9, 44 * s);
	if (logo_path && logo(c, logo_path, floorf(w * 0.04f), floorf(h * 0.84f)))
		return 1;
	if ((i->caps & RD_CAPS_TEXT) && h + 100 <= i->height &&
	    text_strip(c, w, h, i->height - h) < 0) {
		fprintf(stderr, "demo: the text could not be measured\n");
		return 1;
	}
	return 0;
}

static void draw_panel(struct rd_conn *c)
{
	const struct rd_info *i = rd_info(c);
	uint32_t sh = (uint32_t)scene_height(i);
	uint32_t w = i->width * 3 / 10, h = sh * 4 / 10;
	int32_t x = (int32_t)(i->width * 62 / 100), y = (int32_t)(sh * 52 / 100);

	rd_layer(c, x, y, w, h, 1, true);
	rd_clear(c, 0x00000000);
	rd_set_color(c, 0x90203a5c);
	rd_rect(c, 0, 0, (float)w, (float)h);
	rd_set_stroke(c, 4, RD_CAP_BUTT, RD_JOIN_ROUND, 4);
	rd_set_color(c, 0xc0ffffff);
	rd_polyline(c,
		    (struct rd_point[]){{2, 2}, {w - 2.0f, 2}, {w - 2.0f, h - 2.0f}, {2, h - 2.0f}},
		    4, true);
	for (int k = 0; k < 4; k++)
		ring(c, w / 2.0f, h / 2.0f, (float)h * (0.42f - 0.09f * k),
		     (float)h * (0.36f - 0.09f * k),
		     0xa0000000u | (0x40c0ffu + 0x301000u * (uint32_t)k));
}

/* Present a frame and wait until it is on screen: 0 or -errno. */
static int show(struct rd_conn *c)
{
	int64_t frame = rd_present(c);
	struct rd_error err;
	int ret;

	if (frame < 0)
		return (int)frame;
	ret = rd_wait_presented(c, (uint32_t)frame, 5000);
	if (ret == 0 && rd_sync(c, &err) < 0)
		fprintf(stderr, "demo: request %u refused: %s\n", err.request, err.message);
	return ret;
}

static int run_command(char **argv)
{
	int status;
	pid_t pid = fork();

	if (pid < 0)
		return 1;
	if (pid == 0) {
		execvp(argv[0], argv);
		fprintf(stderr, "demo: %s: %s\n", argv[0], strerror(errno));
		_exit(127);
	}
	if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status))
		return 1;
	return WEXITSTATUS(status);
}

int main(int argc, char **argv)
{
	const char *path = NULL, *logo_path = NULL;
	struct rd_conn *bg = NULL, *panel = NULL;
	int cmd = 1, ret;

	if (cmd + 1 < argc && strcmp(argv[cmd], "--logo") == 0) {
		logo_path = argv[cmd + 1];
		cmd += 2;
	}
	if (cmd < argc && strcmp(argv[cmd], "--"))
		path = argv[cmd++];
	if (cmd < argc && strcmp(argv[cmd], "--")) {
		fprintf(stderr, "usage: demo [--logo FILE.png] [SOCKET] [-- COMMAND [ARG]...]\n");
		return 2;
	}
	ret = rd_connect(path, &bg);
	if (ret == 0)
		ret = rd_connect(path, &panel);
	if (ret < 0) {
		fprintf(stderr, "demo: cannot connect to rasterd: %s\n", strerror(-ret));
		return 1;
	}
	if (draw_background(bg, logo_path)) {
		rd_disconnect(panel);
		rd_disconnect(bg);
		return 1;
	}
	draw_panel(panel);
	ret = show(bg);
	if (ret == 0)
		ret = show(panel);
	if (ret < 0)
		fprintf(stderr, "demo: presenting failed: %s\n", strerror(-ret));
	else if (cmd + 1 < argc)
		ret = run_command(argv + cmd + 1);
	rd_disconnect(panel);
	rd_disconnect(bg);
	return ret ? 1 : 0;
}
