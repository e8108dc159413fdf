/* SPDX-License-Identifier: MIT */
/*
 * The scene text format of rasterctl (client/rasterctl/SCENE.md): one command per
 * line in the protocol's vocabulary, '#' starts a comment. Coordinates are
 * parsed as doubles, so that they are drawn as written (librasterd's _d
 * calls). Parsing only; rasterctl carries the commands out (and reads the
 * files that `image` and `texture` name). Pure: no I/O.
 */
#ifndef SCENE_H
#define SCENE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "rasterd.h"

enum scene_op {
	SCENE_COLOR,
	SCENE_AA,
	SCENE_STROKE,
	SCENE_FILL_RULE,
	SCENE_CLIP,
	SCENE_CLIP_RESET,
	SCENE_CLEAR,
	SCENE_LINE,
	SCENE_POLYLINE,
	SCENE_POLYGON,
	SCENE_SEGMENTS,
	SCENE_POLYGONS,
	SCENE_RECT,
	SCENE_LAYER,
	SCENE_PRESENT,
	SCENE_SYNC,
	SCENE_DEPTH,
	SCENE_CLEAR_DEPTH,
	SCENE_FREE_BUFFERS,
	SCENE_METHOD,
	SCENE_MESH,		/* also "triangle": a list of three coloured vertices */
	SCENE_TESSELLATE,
	SCENE_BLEND,
	SCENE_IMAGE,		/* a PNG file drawn through texture SCENE_IMAGE_TEXTURE */
	SCENE_TEXTURE,		/* a texture made from a PNG file */
	SCENE_TEXTURE_USE,	/* the texture of meshes with uv */
	SCENE_TEXTURE_FREE,
	SCENE_STENCIL,
	SCENE_CLEAR_STENCIL,
	SCENE_MASK,
	SCENE_CLEAR_MASK,
	SCENE_COLOR_WRITE,
	SCENE_ACCUM,
	SCENE_MOTION,		/* a polygon (pts, counts) in motion */
	SCENE_FLOOD,
	SCENE_BLANK,		/* blank and unblank */
	SCENE_BRIGHTNESS,
	SCENE_FONT,		/* a font opened by path, pattern or the bytes of a file (text) */
	SCENE_FONT_CLOSE,
	SCENE_TEXT,		/* a line of text (text, text_len) */
	SCENE_MEASURE,		/* its extents printed, nothing drawn */
};

/* Where a font comes from: the daemon's file, its fontconfig, or a file rasterctl reads. */
enum scene_font_kind { SCENE_FONT_PATH, SCENE_FONT_MATCH, SCENE_FONT_DATA };

/*
 * The font id text uses before any `font` command (and without font=):
 * rasterctl opens SCENE_DEFAULT_PATTERN as it; the ids of `font` are
 * 1 .. SCENE_DEFAULT_FONT - 1.
 */
#define SCENE_DEFAULT_FONT 0xffffffffu
#define SCENE_DEFAULT_PATTERN "sans-serif"

/*
 * The texture id `image` draws a file through (made, drawn, freed); the
 * ids of `texture` are 1 .. SCENE_IMAGE_TEXTURE - 1.
 */
#define SCENE_IMAGE_TEXTURE 0xffffffffu

/* One parsed command. Its arrays are owned; free with scene_cmd_finish(). */
struct scene_cmd {
	enum scene_op op;
	union {
		uint32_t argb;				/* color, clear */
		struct {
			enum rd_aa mode;
			uint32_t seed;
		} aa;
		struct {
			float width;
			enum rd_cap cap;
			enum rd_join join;
			float miter_limit;
		} stroke;
		enum rd_fill_rule rule;
		struct {
			int32_t x, y;
			uint32_t w, h;
		} clip;
		double v[4]; /* line x0 y0 x1 y1, rect x y w h */
		struct {
			int32_t x, y;
			uint32_t w, h;
			int32_t z;
			bool visible;
		} layer;
		bool closed;				/* polyline */
		struct {
			bool enable, write;
			enum rd_depth_func func;
		} depth;
		float z;				/* cleardepth */
		uint32_t buffers;			/* freebuffers: RD_BUFFER_* */
		enum rd_fill_method method;
		struct {
			enum rd_topology topology;
			uint32_t attrs;			/* RD_VERTEX_COLOR, _Z, _UV */
		} mesh;
		enum rd_blend blend;
		struct {
			double x, y, w, h;
			bool sized;			/* w, h given; else the image's own */
			enum rd_filter filter;
		} image;
		struct {
			uint32_t id;			/* texture-use: 0 for none */
			enum rd_filter filter;		/* texture-use */
			enum rd_wrap wrap_u, wrap_v;	/* texture-use */
		} texture;				/* texture, texture-use, texture-free */
		struct {
			bool enable;
			enum rd_stencil_func func;
			uint8_t ref, mask, write_mask;
			enum rd_stencil_op op_fail, op_pass;
		} stencil;
		uint8_t clear;				/* clearstencil, clearmask */
		struct {
			bool use, write;
			enum rd_mask_op op;
		} mask;
		bool color_write;
		struct {
			enum rd_accum_op op;
			float value;
		} accum;
		struct rd_motion motion;		/* angles in radians */
		struct {
			int32_t x, y;
			enum rd_flood_mode mode;
			uint32_t connectivity, boundary, tolerance;
		} flood;
		bool blank;				/* blank: true, unblank: false */
		uint32_t percent;			/* brightness, 0 .. 100 */
		struct {
			uint32_t id, index;		/* font-close: id only */
			enum scene_font_kind kind;	/* text: the path, pattern or file */
		} font;
		/*
		 * text, measure: style.font 0 for the font last opened;
		 * style.language is NULL, language holds the tag ("" none).
		 */
		struct {
			double x, y;
			struct rd_text_style style;
			char language[8];
		} text;
	} u;
	char *file;			/* image, texture: the PNG file's path */
	char *text;			/* text, measure: UTF-8; font: path, pattern or file */
	size_t text_len;		/* bytes of text, NUL not counted */
	struct rd_dpoint *pts; /* polyline, polygon(s), motion, segments' ends */
	uint32_t npts;
	uint32_t *counts;		/* polygon, tessellate, motion: points per contour; polygons: per polygon */
	uint32_t ncontours;
	struct rd_vertex *vertices;	/* mesh */
	uint32_t nvertices;
	uint32_t *indices;		/* mesh; NULL: the vertices in order */
	uint32_t nindices;
};

/* Longest problem description written by the parser, NUL included. */
#define SCENE_WHY_MAX 320

/*
 * Parse one command given as words (words[0] is its name, "poly" being
 * accepted for "polygon"). Returns 0 and fills cmd, -EINVAL with the problem
 * in why, or -ENOMEM.
 */
int scene_parse_words(const char *const *words, size_t n, struct scene_cmd *cmd,
		      char why[SCENE_WHY_MAX]);

/*
 * Parse one line of a scene file; line is modified. Words are separated by
 * blanks; a word may be quoted ("DejaVu Sans:bold", "Hello, world"), \"
 * and \\ standing for " and \ inside it; '#' outside quotes starts a
 * comment. Returns 1 for a command, 0 for a blank or comment line, or a
 * negative errno as scene_parse_words() (-EINVAL for a quote left open).
 */
int scene_parse_line(char *line, struct scene_cmd *cmd, char why[SCENE_WHY_MAX]);

/* Whether word names a scene command. */
bool scene_is_command(const char *word);

/* The name of scene command i, in the parser's table; NULL past the last. */
const char *scene_command_name(size_t i);

/*
 * Whether words[pos] (pos >= 1), following words[0 .. pos - 1] of the
 * command named words[0], is its argument whatever it says: one of its
 * names that also name a command as its first ("method tessellate",
 * "freebuffers stencil", "accum accum"), a file ("image FILE", "font ID
 * FILE", "font ID --match PATTERN"), or text ("text X Y STRING"). Where
 * commands follow each other unseparated, as on rasterctl's command
 * line, such a word starts no command.
 */
bool scene_is_argument(const char *const *words, size_t pos);

/* Free what a successful parse allocated. */
void scene_cmd_finish(struct scene_cmd *cmd);

#endif
