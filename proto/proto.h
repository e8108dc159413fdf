/* SPDX-License-Identifier: MIT */
/*
 * The rasterd wire protocol: the one source of truth for the daemon and
 * librasterd. Pure: libc only, no I/O.
 *
 * A stream of messages over a Unix stream socket. Every message is an 8-byte
 * header then a payload; all fields little-endian, fixed width, 4-byte
 * aligned; header.size counts the header too and is a multiple of 4.
 *
 * Requests (client to daemon) are numbered implicitly 1, 2, 3 ... per
 * connection, HELLO being request 1. A request that fails validation or
 * cannot be carried out is answered by an ERROR event naming its number and
 * the connection stays usable. Only a broken frame (size < 8, size not a
 * multiple of 4, size > PROTO_MAX_MESSAGE) closes the connection.
 *
 * Coordinates are pixels, origin top-left, pixel centres at +0.5, as float32
 * or, in a request with PROTO_F64 set, as float64 (IEEE double), so that a
 * client can send a value float32 cannot hold and have that drawn. NaN and
 * Inf are rejected in both; any finite value is accepted. Colours are
 * 0xAARRGGBB, not premultiplied.
 */
#ifndef PROTO_H
#define PROTO_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

_Static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
	       "the wire format is little-endian and so must the host be");

#define PROTO_VERSION 1

/* Hard limits, also reported in WELCOME. */
#define PROTO_MAX_MESSAGE	(1u << 20)	/* bytes, header included */
#define PROTO_MAX_POINTS	65536u		/* per polygon or polyline */
#define PROTO_MAX_CONTOURS	4096u		/* per polygon; polygons per POLYGONS */
#define PROTO_MAX_SEGMENTS	(PROTO_MAX_POINTS / 2)	/* per SEGMENTS: a polyline's ends */
#define PROTO_MAX_ERROR_TEXT	200u		/* bytes of ERROR message text */
/*
 * The point limits count points whatever their encoding; a float64 point
 * takes 16 bytes, so a float64 request reaches PROTO_MAX_MESSAGE first:
 * at most 65535 points in a POLYLINE, fewer in a POLYGON(S) with counts.
 */

struct proto_header {
	uint16_t opcode;
	uint16_t flags;		/* 0 unless an opcode defines a flag */
	uint32_t size;		/* whole message, header included */
};
_Static_assert(sizeof(struct proto_header) == 8, "header layout");

enum proto_opcode {
	/* requests */
	PROTO_HELLO = 1,
	PROTO_SET_COLOR,
	PROTO_SET_AA,
	PROTO_SET_STROKE,
	PROTO_SET_FILL_RULE,
	PROTO_SET_CLIP,
	PROTO_CLEAR,
	PROTO_LINE,
	PROTO_POLYLINE,
	PROTO_POLYGON,
	PROTO_RECT,
	PROTO_SET_LAYER,
	PROTO_PRESENT,
	PROTO_SYNC,
	PROTO_SNAPSHOT,
	PROTO_SEGMENTS,
	PROTO_POLYGONS,
	PROTO_MESH,
	PROTO_SET_DEPTH,
	PROTO_CLEAR_DEPTH,
	PROTO_FREE_BUFFERS,
	PROTO_SET_FILL_METHOD,
	PROTO_TESSELLATE,
	PROTO_TEXTURE,
	PROTO_TEXTURE_DATA,
	PROTO_TEXTURE_MEMFD,
	PROTO_TEXTURE_DAMAGE,
	PROTO_FREE_TEXTURE,
	PROTO_SET_TEXTURE,
	PROTO_IMAGE,
	PROTO_SET_BLEND,
	PROTO_SET_STENCIL,
	PROTO_CLEAR_STENCIL,
	PROTO_SET_MASK,
	PROTO_CLEAR_MASK,
	PROTO_SET_COLOR_WRITE,
	PROTO_ACCUM,
	PROTO_MOTION,
	PROTO_FLOOD,
	PROTO_STATS,
	PROTO_SUBSCRIBE,
	PROTO_BLANK,
	PROTO_SET_BRIGHTNESS,
	PROTO_FONT_OPEN,
	PROTO_FONT_MEMFD,
	PROTO_FONT_CLOSE,
	PROTO_TEXT,
	PROTO_TEXT_MEASURE,
	PROTO_SERVER_INFO,
	PROTO_REQUEST_END,

	/* events */
	PROTO_WELCOME = 0x8001,
	PROTO_ERROR,
	PROTO_PRESENTED,
	PROTO_SYNC_DONE,
	PROTO_SNAPSHOT_DATA,
	PROTO_TRIANGLES,
	PROTO_STATS_DATA,
	PROTO_INPUT,
	PROTO_POWER,
	PROTO_TEXT_EXTENTS,
	PROTO_SERVER_INFO_DATA,
	PROTO_EVENT_END,
};

/* Error codes carried by ERROR. */
enum proto_error {
	PROTO_ERR_NONE = 0,
	PROTO_ERR_BAD_OPCODE,	/* unknown opcode */
	PROTO_ERR_BAD_SIZE,	/* size does not match the opcode's payload */
	PROTO_ERR_BAD_VALUE,	/* NaN/Inf, enum out of range, bad rectangle */
	PROTO_ERR_LIMIT,	/* over a PROTO_MAX_* or per-client limit */
	PROTO_ERR_VERSION,	/* HELLO with an unsupported version */
	PROTO_ERR_STATE,	/* request not allowed now (e.g. before HELLO) */
	PROTO_ERR_NO_MEMORY,
	PROTO_ERR_COUNT
};

/* Pixel formats (WELCOME.format, mem backend pages). */
enum proto_format {
	PROTO_FORMAT_XRGB8888 = 1,
	PROTO_FORMAT_ARGB8888,
	PROTO_FORMAT_RGB565,
	PROTO_FORMAT_RGB888,	/* 3 bytes per pixel: B, G, R in memory order */
	PROTO_FORMAT_XBGR8888,
	PROTO_FORMAT_BGR565,
	PROTO_FORMAT_END
};

/* Antialiasing modes; the numbers equal enum raster_aa. */
enum proto_aa {
	PROTO_AA_NONE, PROTO_AA_EXACT, PROTO_AA_GRID2, PROTO_AA_GRID4,
	PROTO_AA_GRID8, PROTO_AA_GRID16, PROTO_AA_JITTER, PROTO_AA_STOCHASTIC,
	PROTO_AA_ADAPTIVE, PROTO_AA_COUNT
};
enum proto_fill_rule { PROTO_FILL_NONZERO, PROTO_FILL_EVEN_ODD, PROTO_FILL_COUNT };
enum proto_cap { PROTO_CAP_BUTT, PROTO_CAP_ROUND, PROTO_CAP_SQUARE, PROTO_CAP_COUNT };
enum proto_join { PROTO_JOIN_MITER, PROTO_JOIN_ROUND, PROTO_JOIN_BEVEL, PROTO_JOIN_COUNT };
/* The numbers equal enum raster_fill_method, raster_topology and raster_depth_func. */
enum proto_fill_method { PROTO_METHOD_SCANLINE, PROTO_METHOD_TESSELLATE, PROTO_METHOD_COUNT };
enum proto_topology { PROTO_TOPO_LIST, PROTO_TOPO_STRIP, PROTO_TOPO_FAN, PROTO_TOPO_COUNT };
enum proto_depth_func {
	PROTO_DEPTH_NEVER, PROTO_DEPTH_LESS, PROTO_DEPTH_LEQUAL, PROTO_DEPTH_EQUAL,
	PROTO_DEPTH_GREATER, PROTO_DEPTH_GEQUAL, PROTO_DEPTH_NOTEQUAL, PROTO_DEPTH_ALWAYS,
	PROTO_DEPTH_FUNC_COUNT
};

/* The numbers equal enum raster_filter, raster_wrap and raster_blend. */
enum proto_filter { PROTO_FILTER_NEAREST, PROTO_FILTER_BILINEAR, PROTO_FILTER_TRILINEAR,
		    PROTO_FILTER_COUNT };
enum proto_wrap { PROTO_WRAP_CLAMP, PROTO_WRAP_REPEAT, PROTO_WRAP_MIRROR, PROTO_WRAP_COUNT };
enum proto_blend {
	PROTO_BLEND_SRC_OVER, PROTO_BLEND_SRC, PROTO_BLEND_ADD, PROTO_BLEND_MULTIPLY,
	PROTO_BLEND_SCREEN, PROTO_BLEND_DST_OUT, PROTO_BLEND_COUNT
};

/*
 * Texel formats of a texture's pixels as a client sends them. ARGB8888
 * ones are 0xAARRGGBB u32s (straight or premultiplied alpha); RGB565 is a
 * u16, opaque; A8 is one byte of alpha, the texel white at that alpha (so
 * that a colour modulating it tints it).
 */
enum proto_texel_format {
	PROTO_TEXEL_ARGB8888 = 1,
	PROTO_TEXEL_ARGB8888_PREMUL,
	PROTO_TEXEL_RGB565,
	PROTO_TEXEL_A8,
	PROTO_TEXEL_END
};

/* Largest texture side. */
#define PROTO_MAX_TEXTURE_DIM 16384u

/*
 * Header flag of the requests that carry coordinates (LINE, POLYLINE,
 * POLYGON, RECT, SEGMENTS, POLYGONS; any later one may take it too): every
 * coordinate of the payload is a float64, struct proto_point64 in place of
 * struct proto_point (and four doubles for RECT's x, y, w, h); counts stay
 * u32. Messages stay 4-byte aligned, so a double may sit at an offset that
 * is not a multiple of 8. A request that does not take the flag refuses it
 * as any undefined flag (PROTO_ERR_BAD_VALUE).
 */
#define PROTO_F64 (1u << 15)

/*
 * Header flag of POLYLINE, POLYGON, SEGMENTS and POLYGONS (a daemon whose
 * WELCOME has PROTO_CAPS_I16): every point is struct proto_point16, two
 * signed 16-bit integers, whole pixels drawn exactly as the same values
 * sent as floats would be (x11perf's points, no conversion, nothing to
 * check: every value is finite). Counts stay u32; 4 bytes a point keep the
 * message 4-byte aligned. With PROTO_F64 too: PROTO_ERR_BAD_VALUE.
 */
#define PROTO_I16 (1u << 14)

struct proto_point {
	float x, y;
};
_Static_assert(sizeof(struct proto_point) == 8, "point layout");

/* A point with PROTO_I16. */
struct proto_point16 {
	int16_t x, y;
};
_Static_assert(sizeof(struct proto_point16) == 4, "point16 layout");

/* A point with PROTO_F64; also how a decoded request hands out every point. */
struct proto_point64 {
	double x, y;
};
_Static_assert(sizeof(struct proto_point64) == 16, "point64 layout");

/* ---- request payloads (after the header) ---- */

struct proto_hello {
	uint32_t version;
};

struct proto_set_color {
	uint32_t argb;
};

struct proto_set_aa {
	uint32_t mode;		/* enum proto_aa */
	uint32_t seed;		/* for jittered and stochastic sampling */
};

struct proto_set_stroke {
	float width;		/* <= 1: hairline */
	uint32_t cap;		/* enum proto_cap */
	uint32_t join;		/* enum proto_join */
	float miter_limit;	/* >= 1 */
};

struct proto_set_fill_rule {
	uint32_t rule;		/* enum proto_fill_rule */
};

/* Clip rectangle in layer pixels; w == 0 or h == 0 with flags bit 0 resets to the whole layer. */
#define PROTO_CLIP_RESET 1u
struct proto_set_clip {
	int32_t x, y;
	uint32_t w, h;
};

struct proto_clear {
	uint32_t argb;		/* SRC into the clip rectangle */
};

/* With PROTO_F64: struct proto_line64. */
struct proto_line {
	struct proto_point a, b;
};

struct proto_line64 {
	struct proto_point64 a, b;
};

/* Followed by count points (float64 ones with PROTO_F64). flags bit 0: closed. */
#define PROTO_POLYLINE_CLOSED 1u
struct proto_polyline {
	uint32_t count;
};

/*
 * Followed by ncontours u32 point counts, then the points of all contours
 * (float64 ones with PROTO_F64).
 */
struct proto_polygon {
	uint32_t ncontours;
};

/* With PROTO_F64: struct proto_rect64. */
struct proto_rect {
	float x, y, w, h;
};

struct proto_rect64 {
	double x, y, w, h;
};

/*
 * Batches, so that many small objects cost one request: each object is
 * drawn with the current state exactly as its own LINE or POLYGON request
 * would draw it, one after the other. A batch is refused whole (nothing is
 * drawn) when any of it fails validation.
 */

/*
 * Followed by count struct proto_line (struct proto_line64 with PROTO_F64):
 * independent segments (as LINE).
 */
struct proto_segments {
	uint32_t count;		/* <= PROTO_MAX_SEGMENTS */
};

/*
 * POLYGON's layout, followed by count u32 point counts, then the points of
 * all polygons (float64 ones with PROTO_F64); but each count is a polygon
 * of its own, one contour, filled alone (as POLYGON with ncontours 1). At
 * most PROTO_MAX_CONTOURS polygons and PROTO_MAX_POINTS points in all.
 */
struct proto_polygons {
	uint32_t count;
};

/*
 * A triangle mesh, drawn as one shape with the current colour (for
 * vertices without one), AA mode and depth state (raster.h,
 * raster_draw_mesh). Followed by nvertices vertices, then nindices
 * indices of index_size bytes each (u16 or u32), zero-padded to 4.
 * nindices 0: no index array, the vertices are taken in order. Each vertex
 * is x, y, then z when attrs has PROTO_VERTEX_Z, w with PROTO_VERTEX_W,
 * u, v with PROTO_VERTEX_UV, each a float32 (float64 with PROTO_F64), and
 * last a u32 0xAARRGGBB colour with PROTO_VERTEX_COLOR. Refused whole
 * (PROTO_ERR_BAD_VALUE, nothing drawn): an index >= nvertices, NaN or Inf,
 * w <= 0, an unknown attribute bit, topology or index size, a list whose
 * count (nindices, or nvertices without indices) is not a multiple of 3;
 * PROTO_ERR_BAD_SIZE when the counts do not match the payload.
 */
#define PROTO_VERTEX_COLOR (1u << 0)
#define PROTO_VERTEX_Z (1u << 1)
#define PROTO_VERTEX_W (1u << 2)
#define PROTO_VERTEX_UV (1u << 3)
#define PROTO_VERTEX_ALL 0xfu
struct proto_mesh {
	uint32_t nvertices;
	uint32_t nindices;
	uint16_t attrs;		/* PROTO_VERTEX_* */
	uint8_t topology;	/* enum proto_topology */
	uint8_t index_size;	/* 2 or 4; 0 when nindices is 0 */
};

/*
 * The depth state of later MESH requests. enable 0: no depth test and no
 * depth buffer is needed. Otherwise the layer's depth buffer, allocated
 * (every value FLT_MAX, the farthest) at the first draw or CLEAR_DEPTH
 * that uses it, is tested with func and written when write is 1.
 */
struct proto_set_depth {
	uint32_t enable;	/* 0 or 1 */
	uint32_t func;		/* enum proto_depth_func */
	uint32_t write;		/* 0 or 1 */
};

/* Set the layer's depth values inside the clip rectangle to z (finite). */
struct proto_clear_depth {
	float z;
};

/* Free the layer's extra buffers named by the bits (allocated again at their next use). */
#define PROTO_BUFFER_DEPTH (1u << 0)
#define PROTO_BUFFER_STENCIL (1u << 1)
#define PROTO_BUFFER_MASK (1u << 2)
#define PROTO_BUFFER_ACCUM (1u << 3)
#define PROTO_BUFFER_ALL 0xfu
struct proto_free_buffers {
	uint32_t buffers;
};

struct proto_set_fill_method {
	uint32_t method;	/* enum proto_fill_method */
};

/*
 * TESSELLATE has POLYGON's layout (struct proto_polygon, counts, points;
 * PROTO_F64 allowed) and draws nothing: the polygon under the current fill
 * rule is decomposed into triangles (raster_tessellate), answered by
 * TRIANGLES events.
 */

/*
 * Textures: per connection, named by the client's ids (any u32 but 0),
 * their memory counted against the client's memory limit. Another TEXTURE
 * or TEXTURE_MEMFD with an id in use replaces that texture.
 *
 * TEXTURE makes a width x height texture of format, every texel
 * transparent black, in the daemon's memory; TEXTURE_DATA then writes a
 * rectangle of it (a large image takes several, a video-like client
 * updates a part): struct proto_texture_rect, followed by h rows of w
 * texels each in the texture's format (4, 2 or 1 bytes a texel), rows
 * packed with no padding, zero-padded to 4 at the end. The rectangle must
 * lie inside the texture and format must be the texture's.
 */
struct proto_texture {
	uint32_t id;
	uint32_t width, height;	/* 1 .. PROTO_MAX_TEXTURE_DIM */
	uint32_t format;	/* enum proto_texel_format */
};

struct proto_texture_rect {
	uint32_t id;
	uint32_t format;	/* the texture's; TEXTURE_DAMAGE: 0 */
	uint32_t x, y, w, h;	/* w, h >= 1 */
};

/*
 * TEXTURE_MEMFD: a texture whose texels are in a memfd the client passes
 * with this message (one descriptor, SCM_RIGHTS), mapped by the daemon
 * read-only, not copied through the socket: row j starts at byte
 * offset + j * stride. The memfd must carry F_SEAL_SHRINK and be large
 * enough for every row, so that no later shrink can take the pages from
 * under the daemon; without F_SEAL_WRITE the client may keep writing it,
 * and names what it changed with TEXTURE_DAMAGE (the daemon then refreshes
 * what it derives from those texels). A message that needs a descriptor
 * and has none, a descriptor that is not such a memfd, and a descriptor
 * sent with any other message are refused (the descriptor closed).
 */
struct proto_texture_memfd {
	uint32_t id;
	uint32_t width, height;	/* 1 .. PROTO_MAX_TEXTURE_DIM */
	uint32_t format;	/* enum proto_texel_format */
	uint32_t stride;	/* bytes, >= width * bytes per texel */
	uint32_t reserved;	/* 0 */
	uint64_t offset;	/* bytes */
};

struct proto_free_texture {
	uint32_t id;
};

/*
 * The texture of later MESH requests whose vertices carry PROTO_VERTEX_UV
 * (id 0: none), and how it is sampled (raster.h, struct raster_sampler).
 * A mesh drawn while the id names no texture is refused.
 */
struct proto_set_texture {
	uint32_t id;
	uint32_t filter;	/* enum proto_filter */
	uint32_t wrap_u, wrap_v;	/* enum proto_wrap */
};

/*
 * Draw texture id into a quad (raster.h, raster_draw_image): followed by
 * its four corners, which the texture's (0,0) (1,0) (1,1) (0,1) corners
 * map to, as four points (float64 ones with PROTO_F64). The current AA
 * mode, clip and blend apply; the current colour does not.
 */
struct proto_image {
	uint32_t id;
	uint32_t filter;	/* enum proto_filter */
};

/* How later drawing combines with the layer (enum proto_blend); CLEAR is always SRC. */
struct proto_set_blend {
	uint32_t op;
};

/*
 * The per-layer buffers beside depth (raster.h, "Stencil, masks and
 * colour writes", "Accumulation"): each is allocated at the first request
 * that needs it, counted against the client's memory limit (a request
 * that would pass it is refused, PROTO_ERR_LIMIT), and freed with the
 * layer, on a resize, or by FREE_BUFFERS. Every drawing request (LINE,
 * POLYLINE, POLYGON, RECT, SEGMENTS, POLYGONS, MESH, IMAGE, MOTION, FLOOD)
 * is tested against and writes them as the current state says; CLEAR and
 * the CLEAR_* requests do not test them.
 */

/* The numbers equal enum raster_stencil_op and raster_mask_op; stencil funcs are enum proto_depth_func. */
enum proto_stencil_op {
	PROTO_STENCIL_KEEP, PROTO_STENCIL_ZERO, PROTO_STENCIL_REPLACE, PROTO_STENCIL_INCR,
	PROTO_STENCIL_DECR, PROTO_STENCIL_INCR_WRAP, PROTO_STENCIL_DECR_WRAP,
	PROTO_STENCIL_INVERT, PROTO_STENCIL_OP_COUNT
};
enum proto_mask_op {
	PROTO_MASK_REPLACE, PROTO_MASK_INTERSECT, PROTO_MASK_UNION, PROTO_MASK_SUBTRACT,
	PROTO_MASK_OP_COUNT
};

/*
 * The stencil state of later draws. enable 0: no test, no stencil buffer
 * needed. Otherwise the layer's stencil buffer (8 bits a pixel, every
 * value 0 when allocated) is tested with func, ref and mask, and written
 * with op_fail / op_pass through write_mask (struct raster_stencil_test).
 */
struct proto_set_stencil {
	uint32_t enable;	/* 0 or 1 */
	uint32_t func;		/* enum proto_depth_func */
	uint8_t ref, mask, write_mask, reserved;	/* reserved 0 */
	uint8_t op_fail, op_pass;	/* enum proto_stencil_op */
	uint16_t reserved2;	/* 0 */
};

/* Set the layer's stencil values inside the clip rectangle to value (0 .. 255). */
struct proto_clear_stencil {
	uint32_t value;
};

/*
 * The antialiased clip mask of later draws: the layer's mask (8 bits of
 * coverage a pixel, every value 255 when allocated) multiplies their
 * coverage when use is 1, and takes their coverage by op when write is 1
 * (raster.h, enum raster_mask_op). Both 0: no mask needed.
 */
struct proto_set_mask {
	uint32_t use;		/* 0 or 1 */
	uint32_t write;		/* 0 or 1 */
	uint32_t op;		/* enum proto_mask_op */
};

/* Set the layer's mask values inside the clip rectangle to value (0 .. 255). */
struct proto_clear_mask {
	uint32_t value;
};

/* Whether later draws write the layer's pixels (1, the default) or only its stencil and mask (0). */
struct proto_set_color_write {
	uint32_t enable;	/* 0 or 1 */
};

/* The numbers equal enum raster_accum_op. */
enum proto_accum_op {
	PROTO_ACCUM_LOAD, PROTO_ACCUM_ACCUM, PROTO_ACCUM_MULT, PROTO_ACCUM_ADD,
	PROTO_ACCUM_RETURN, PROTO_ACCUM_OP_COUNT
};

/*
 * glAccum on the layer's accumulation buffer (four floats a pixel, zero
 * when allocated) inside the clip rectangle: raster.h, raster_accum.
 * value finite.
 */
struct proto_accum {
	uint32_t op;		/* enum proto_accum_op */
	float value;
};

/* The numbers equal enum raster_time. */
enum proto_time { PROTO_TIME_REGULAR, PROTO_TIME_JITTER, PROTO_TIME_STOCHASTIC, PROTO_TIME_COUNT };
#define PROTO_MAX_TIME_SAMPLES 256u

/* A pose of a moving shape (struct raster_pose); scale > 0, all finite. */
struct proto_pose {
	double tx, ty;
	double angle;		/* radians */
	double scale;
};

/*
 * A polygon moving over the shutter interval, drawn with the current
 * colour, AA mode, fill rule and blend (raster.h,
 * raster_fill_polygon_motion): the time average of its coverage from pose
 * from to pose to, over samples time samples placed by time (seeded by
 * seed). Followed by POLYGON's counts and points (float64 ones with
 * PROTO_F64), ncontours of them, as POLYGON.
 */
struct proto_motion {
	uint32_t samples;	/* 1 .. PROTO_MAX_TIME_SAMPLES */
	uint32_t time;		/* enum proto_time */
	uint32_t seed;
	uint32_t ncontours;
	double pivot_x, pivot_y;
	struct proto_pose from, to;
};

/* The numbers equal enum raster_flood_mode. */
enum proto_flood_mode { PROTO_FLOOD_SEED, PROTO_FLOOD_BOUNDARY, PROTO_FLOOD_MODE_COUNT };

/*
 * A flood fill with the current colour and blend from the seed pixel
 * (layer coordinates) inside the clip rectangle (raster.h,
 * raster_flood_fill). A seed outside the clip rectangle or the layer
 * fills nothing and is no error; a region whose runs of pixels need more
 * memory than the client has left is refused (PROTO_ERR_LIMIT), nothing
 * drawn.
 */
struct proto_flood {
	int32_t x, y;
	uint32_t mode;		/* enum proto_flood_mode */
	uint32_t connectivity;	/* 4 or 8 */
	uint32_t boundary;	/* 0xAARRGGBB, for PROTO_FLOOD_BOUNDARY */
	uint32_t tolerance;	/* 0 .. 255 per channel */
};

/* Ask for a STATS_DATA event about the client's layer, carrying token. */
struct proto_stats {
	uint32_t token;
};

/*
 * Ask for a SERVER_INFO_DATA event about the daemon itself, carrying
 * token (a daemon whose WELCOME has PROTO_CAPS_SERVER_INFO; an older one
 * answers PROTO_ERR_BAD_OPCODE).
 */
struct proto_server_info {
	uint32_t token;
};

/*
 * The events the connection wants besides the answers to its own requests
 * (PROTO_SUBSCRIBE_* bits; replaces the previous set, none at first):
 * INPUT for the panel's buttons, POWER when the display is blanked or
 * shown again or its brightness changes, whoever caused it.
 */
#define PROTO_SUBSCRIBE_INPUT	(1u << 0)
#define PROTO_SUBSCRIBE_POWER	(1u << 1)
#define PROTO_SUBSCRIBE_ALL	0x3u
struct proto_subscribe {
	uint32_t events;
};

/*
 * Display power for every client: blank 1 turns the display off (DPMS off
 * on DRM, FBIOBLANK on fbdev, the backlight line and the sysfs backlight
 * off), 0 turns it on again; the backlight comes back once the next frame
 * is on screen. Frames go on being composed while blanked. A display with
 * nothing that can blank it refuses (PROTO_ERR_STATE).
 */
struct proto_blank {
	uint32_t blank;		/* 0 or 1 */
};

/*
 * The backlight's brightness, 0 .. 100 (percent of the sysfs backlight's
 * max_brightness, or the display's own backlight property); refused
 * (PROTO_ERR_STATE) when the display has no dimmable backlight. 0 is the
 * dimmest the backlight goes, not off: BLANK turns it off.
 */
struct proto_set_brightness {
	uint32_t percent;
};

/*
 * Fonts: per connection, named by the client's ids (any u32 but 0), at
 * most PROTO_MAX_FONTS, their bytes counted against the client's memory
 * limit. Another FONT_OPEN or FONT_MEMFD with an id in use replaces that
 * font. A font that cannot be opened is refused with an ERROR naming why
 * (no such file, not a font, no outlines, no match); opening one answers
 * nothing (a SYNC after it tells that it is done).
 *
 * FONT_OPEN: struct proto_font_open, then len bytes (1 .. PROTO_MAX_FONT_NAME,
 * no NUL) of an absolute path of a regular file the daemon may read
 * (PROTO_FONT_FILE), or of a fontconfig pattern ("DejaVu Sans:bold",
 * "monospace"; PROTO_FONT_PATTERN) the daemon's fontconfig matches. index
 * is the face in a collection (0 for a plain font file; with a pattern,
 * added to the face fontconfig names).
 *
 * FONT_MEMFD: a font whose bytes [offset, offset + length) are in a memfd
 * the client passes with this message (one descriptor, SCM_RIGHTS, as
 * TEXTURE_MEMFD), for a daemon that cannot read the client's files. The
 * memfd must carry F_SEAL_SHRINK and F_SEAL_WRITE: the daemon maps it
 * read-only and reads it for as long as the font is open, and a font's
 * tables are checked once and then trusted.
 */
#define PROTO_MAX_FONTS		64u
#define PROTO_MAX_FONT_NAME	1024u		/* bytes of a path or pattern */
#define PROTO_MAX_FONT_BYTES	(64u << 20)	/* bytes of one font */
enum proto_font_kind { PROTO_FONT_FILE, PROTO_FONT_PATTERN, PROTO_FONT_KIND_COUNT };
struct proto_font_open {
	uint32_t id;
	uint32_t kind;		/* enum proto_font_kind */
	uint32_t index;
	uint32_t len;		/* bytes of the path or pattern that follow */
};

struct proto_font_memfd {
	uint32_t id;
	uint32_t index;
	uint64_t offset;	/* bytes */
	uint64_t length;	/* bytes, 1 .. PROTO_MAX_FONT_BYTES */
};

struct proto_font_close {
	uint32_t id;
};

/*
 * TEXT draws a line of UTF-8 text with a font, TEXT_MEASURE answers what
 * it would cover with a TEXT_EXTENTS event carrying token, drawing
 * nothing: struct proto_text, then len bytes (0 .. PROTO_MAX_TEXT) of
 * UTF-8, padded to 4. Invalid UTF-8 is refused (PROTO_ERR_BAD_VALUE,
 * naming the byte offset). The text is shaped (HarfBuzz: kerning,
 * ligatures, marks, right-to-left runs), laid out on a baseline from the
 * origin (x, y) as align and baseline say, then mapped by m about the
 * origin; glyphs the font lacks come from fallback (0: none). size is the
 * em size in pixels, > 0 and at most PROTO_MAX_TEXT_SIZE once m scales
 * it (its larger singular value). TEXT takes the current colour, blend,
 * clip, stencil, mask and colour write; glyphs are filled with exact
 * antialiasing whatever SET_AA says, nonzero. language is a BCP 47 tag
 * ("ar", "hi") NUL-padded, or all zero.
 */
#define PROTO_MAX_TEXT		(64u << 10)	/* bytes of UTF-8 */
#define PROTO_MAX_TEXT_SIZE	4096.0		/* px per em */
enum proto_text_align {
	PROTO_ALIGN_START,	/* the origin at the line's start: left of LTR, right of RTL */
	PROTO_ALIGN_CENTER,
	PROTO_ALIGN_END,
	PROTO_ALIGN_LEFT,
	PROTO_ALIGN_RIGHT,
	PROTO_ALIGN_COUNT
};
enum proto_text_baseline {
	PROTO_BASELINE_ALPHABETIC,
	PROTO_BASELINE_TOP,	/* the origin at the font's ascent */
	PROTO_BASELINE_MIDDLE,	/* halfway between ascent and descent */
	PROTO_BASELINE_BOTTOM,	/* at the font's descent */
	PROTO_BASELINE_COUNT
};
enum proto_text_direction { PROTO_DIR_AUTO, PROTO_DIR_LTR, PROTO_DIR_RTL, PROTO_DIR_COUNT };
enum proto_text_hinting { PROTO_HINT_NONE, PROTO_HINT_LIGHT, PROTO_HINT_COUNT };
#define PROTO_TEXT_LANGUAGE	8u
struct proto_text {
	uint32_t font;
	uint32_t fallback;	/* 0: none */
	double size;
	double x, y;
	double m[4];		/* xx xy yx yy; {1, 0, 0, 1} upright */
	uint32_t align;		/* enum proto_text_align */
	uint32_t baseline;	/* enum proto_text_baseline */
	uint32_t direction;	/* enum proto_text_direction */
	uint32_t hinting;	/* enum proto_text_hinting */
	char language[PROTO_TEXT_LANGUAGE];
	uint32_t token;		/* TEXT_MEASURE: carried by TEXT_EXTENTS; TEXT: 0 */
	uint32_t len;		/* bytes of UTF-8 that follow */
};
_Static_assert(sizeof(struct proto_text) == 96, "text layout");

/* Where the client's layer sits on the output, and its stacking. */
struct proto_set_layer {
	int32_t x, y;
	uint32_t w, h;		/* 0, 0: full output size */
	int32_t z;		/* higher is nearer the viewer */
	uint32_t visible;	/* 0 or 1 */
};

/* PRESENT has no payload; the n-th PRESENT of a connection is frame n. */

struct proto_sync {
	uint32_t token;
};

/*
 * A rectangle of the composed output frame; w == 0 means the whole output.
 * It is clipped to the output: the bands' total_w, total_h are the clipped
 * size, and a rectangle wholly outside is refused (PROTO_ERR_BAD_VALUE).
 */
struct proto_snapshot {
	int32_t x, y;
	uint32_t w, h;
};

/* ---- event payloads ---- */

struct proto_welcome {
	uint32_t version;
	uint32_t width, height;
	uint32_t format;	/* enum proto_format of the output */
	uint32_t caps;		/* PROTO_CAP_* bits */
	uint32_t max_message;
	uint32_t max_points;
	uint32_t max_contours;
	uint32_t max_clients;
	uint32_t max_client_memory;	/* bytes */
};
#define PROTO_CAPS_LAYERS	(1u << 0)
#define PROTO_CAPS_SNAPSHOT	(1u << 1)
#define PROTO_CAPS_MESH		(1u << 2)	/* MESH, SET_DEPTH, CLEAR_DEPTH, FREE_BUFFERS */
#define PROTO_CAPS_TESSELLATE	(1u << 3)	/* TESSELLATE, SET_FILL_METHOD */
#define PROTO_CAPS_TEXTURE	(1u << 4)	/* the texture requests and IMAGE */
#define PROTO_CAPS_BLEND	(1u << 5)	/* SET_BLEND */
#define PROTO_CAPS_BUFFERS	(1u << 6)	/* stencil, mask, colour write, ACCUM, MOTION, FLOOD, STATS */
#define PROTO_CAPS_PANEL	(1u << 7)	/* SUBSCRIBE, BLANK, SET_BRIGHTNESS, INPUT, POWER */
#define PROTO_CAPS_TEXT		(1u << 8)	/* the font and text requests, TEXT_EXTENTS */
#define PROTO_CAPS_SERVER_INFO	(1u << 9)	/* SERVER_INFO, SERVER_INFO_DATA */
#define PROTO_CAPS_I16		(1u << 10)	/* PROTO_I16 points */

/* Followed by len bytes of UTF-8 text (no NUL), padded to 4. */
struct proto_error_event {
	uint32_t request;	/* number of the failed request; 0: the connection
				 * itself is refused (e.g. too many clients) and closed */
	uint32_t code;		/* enum proto_error */
	uint32_t len;
};

struct proto_presented {
	uint32_t frame;		/* the connection's present number */
	uint32_t reserved;
	uint64_t output_frame;	/* the output's frame counter */
	uint64_t time_ns;	/* CLOCK_MONOTONIC when it reached the screen */
};

struct proto_sync_done {
	uint32_t token;
};

/*
 * One band of rows of a snapshot, as opaque 0xXXRRGGBB pixels, row after
 * row with no padding. A snapshot is sent as bands top to bottom; the
 * last band has flags bit 0 set. Bands are whole rows of the rectangle
 * (w == total_w); x, y place the band in output coordinates.
 */
#define PROTO_SNAPSHOT_LAST 1u
struct proto_snapshot_data {
	uint32_t x, y, w, h;	/* the band */
	uint32_t total_w, total_h;	/* the whole snapshot rectangle */
};

/*
 * Triangles of a TESSELLATE, followed by count triangles of six float64
 * (a.x, a.y, b.x, b.y, c.x, c.y; (b - a) x (c - a) > 0, clockwise on a y-down screen). A
 * tessellation is sent in as many events as it needs, in order; the last
 * has flags bit 0 set (one event with count 0 when there are none).
 */
#define PROTO_TRIANGLES_LAST 1u
struct proto_triangles {
	uint32_t request;	/* the TESSELLATE's request number */
	uint32_t count;
	uint32_t total;		/* triangles of the whole tessellation */
	uint32_t reserved;
};

/*
 * The answer to STATS: the bytes the client's layer holds, per kind, as
 * counted against its memory limit (0 for a buffer not allocated).
 */
struct proto_stats_data {
	uint32_t token;
	uint32_t width, height;		/* the layer's size */
	uint32_t textures;		/* textures the client holds */
	uint64_t pixels;		/* both surfaces of the layer */
	uint64_t depth, stencil, mask, accum;
	uint64_t texture_bytes;		/* texels, mip levels and memfd mappings */
	uint64_t total;			/* all the client's memory counted */
	uint64_t limit;			/* the per-client memory limit */
};

/*
 * A panel button's debounced change, to the connections subscribed to
 * PROTO_SUBSCRIBE_INPUT. button numbers the daemon's buttons from 0 in
 * the order it was given them; name is theirs, NUL-padded.
 */
#define PROTO_INPUT_NAME	16u	/* bytes of name, the last always NUL */
struct proto_input {
	uint32_t button;
	uint32_t pressed;	/* 1 pressed, 0 released */
	uint64_t time_ns;	/* CLOCK_MONOTONIC of the edge that began the new state */
	char name[PROTO_INPUT_NAME];
};

/* Why the display's power or brightness changed. */
enum proto_power_reason {
	PROTO_POWER_REQUEST,	/* a client's BLANK or SET_BRIGHTNESS */
	PROTO_POWER_IDLE,	/* the idle timeout blanked it */
	PROTO_POWER_WAKE,	/* a frame or a button press after the idle timeout */
	PROTO_POWER_REASON_COUNT
};

/* The display's state after a change, to the connections subscribed to PROTO_SUBSCRIBE_POWER. */
#define PROTO_BRIGHTNESS_NONE	0xffffffffu	/* no dimmable backlight */
struct proto_power {
	uint32_t blanked;	/* 0 or 1 */
	uint32_t brightness;	/* 0 .. 100, or PROTO_BRIGHTNESS_NONE */
	uint32_t reason;	/* enum proto_power_reason */
	uint32_t reserved;
};

/*
 * The answer to TEXT_MEASURE: what TEXT with the same payload and text
 * would draw, in layer pixels after the matrix. advance is the pen's
 * travel from the line's start to its end; the ink box bounds every
 * glyph's outline (ink_x0 > ink_x1 when no glyph has ink: spaces, an
 * empty text); ascent, descent and line_gap are the font's at size before
 * the matrix (positive), for the next line's baseline.
 */
struct proto_text_extents {
	uint32_t token;
	uint32_t glyphs;
	double advance_x, advance_y;
	double ink_x0, ink_y0, ink_x1, ink_y1;
	double ascent, descent, line_gap;
};
_Static_assert(sizeof(struct proto_text_extents) == 80, "text extents layout");

/*
 * The answer to SERVER_INFO, followed by three texts one after the other
 * (UTF-8, no NUL, each at most PROTO_MAX_INFO_TEXT bytes), then padding
 * to 4: version_len bytes of the daemon's version ("0.1.0"), backend_len
 * of the backend it drives as its --backend spec said it
 * ("mem:640x480:rgb565", "drm:/dev/dri/card0"), backends_len of the names
 * of the backends built into it, separated by one blank ("mem drm fbdev
 * gud"). The daemon cuts a longer text to PROTO_MAX_INFO_TEXT bytes.
 */
#define PROTO_MAX_INFO_TEXT	256u
struct proto_server_info_data {
	uint32_t token;
	uint32_t version_len;
	uint32_t backend_len;
	uint32_t backends_len;
};
_Static_assert(sizeof(struct proto_server_info_data) == 16, "server info layout");

/*
 * Points left in a message, float32, float64 or int16: an incomplete type, so that
 * they are read only through proto_points_get() and never as an array of
 * one encoding; int16 points, 2-byte aligned in the 4-byte aligned message,
 * are also read as an array of struct proto_point16 once the request's
 * proto_request_coords() is PROTO_COORDS_I16 (proto_points16_box()).
 */
struct proto_points;

/* A decoded polygon's contours: counts, then the points of all of them. */
struct proto_runs {
	uint32_t ncontours;
	uint32_t npoints;	/* sum of counts */
	const uint32_t *counts;
	const struct proto_points *pts; /* npoints points */
};

/*
 * What the boxes of n int16 segments q[2i] -> q[2i + 1] add up to, in one
 * pass (in lanes where the CPU has them): box, their ends' box as
 * proto_points16_box gives it; spans, the sum of |dx| |dy|; sides, the sum
 * of |dx| + |dy|; dx, the sum of |dx|; level, the sum of |dx| of those
 * with dy 0. q needs 2-byte alignment.
 */
struct proto_segments16_extent {
	int32_t box[4];
	int64_t spans, sides, dx, level;
};

/*
 * A decoded request, pointing into the message buffer it came from. LINE
 * and RECT are copied out as doubles whatever their encoding; the points of
 * POLYLINE, POLYGON(S) and SEGMENTS stay in the message, in the encoding
 * flags & PROTO_F64 says, and are read with proto_points_get().
 */
struct proto_request {
	uint16_t opcode;
	uint16_t flags;
	union {
		struct proto_hello hello;
		struct proto_set_color set_color;
		struct proto_set_aa set_aa;
		struct proto_set_stroke set_stroke;
		struct proto_set_fill_rule set_fill_rule;
		struct proto_set_clip set_clip;
		struct proto_clear clear;
		struct proto_line64 line;
		struct proto_rect64 rect;
		struct proto_set_layer set_layer;
		struct proto_sync sync;
		struct proto_snapshot snapshot;
		struct proto_set_depth set_depth;
		struct proto_clear_depth clear_depth;
		struct proto_free_buffers free_buffers;
		struct proto_set_fill_method set_fill_method;
		struct proto_texture texture;
		struct proto_texture_memfd texture_memfd;
		struct proto_free_texture free_texture;
		struct proto_set_texture set_texture;
		struct proto_set_blend set_blend;
		struct proto_set_stencil set_stencil;
		struct proto_clear_stencil clear_stencil;
		struct proto_set_mask set_mask;
		struct proto_clear_mask clear_mask;
		struct proto_set_color_write set_color_write;
		struct proto_accum accum;
		struct proto_flood flood;
		struct proto_stats stats;
		struct proto_server_info server_info;
		struct proto_subscribe subscribe;
		struct proto_blank blank;
		struct proto_set_brightness set_brightness;
		struct proto_font_memfd font_memfd;
		struct proto_font_close font_close;
		/* FONT_OPEN: the path or pattern, f.len bytes, not NUL-terminated */
		struct {
			struct proto_font_open f;
			const char *name;
		} font_open;
		/* TEXT and TEXT_MEASURE: the UTF-8, t.len bytes, not NUL-terminated */
		struct {
			struct proto_text t;
			const char *utf8;
		} text;
		/* MOTION: the polygon as POLYGON's, beside the motion */
		struct {
			struct proto_motion m;
			struct proto_runs poly;
		} motion;
		/* TEXTURE_DATA (texels: h rows of w texels) and TEXTURE_DAMAGE (texels NULL) */
		struct {
			struct proto_texture_rect r;
			const uint8_t *texels;
		} texture_data;
		struct {
			struct proto_image i;
			struct proto_point64 q[4];
		} image;
		/* MESH: read with proto_vertex_get() and proto_index_get() */
		struct {
			struct proto_mesh m;
			uint32_t vertex_size;	/* bytes per vertex on the wire */
			const uint8_t *vertices;
			const uint8_t *indices;	/* NULL when m.nindices is 0 */
		} mesh;
		struct {
			uint32_t count;
			const struct proto_points *pts; /* count points */
		} polyline;
		struct {
			uint32_t count;
			const struct proto_points *pts; /* 2 * count: each segment's a, b */
			/* PROTO_I16: proto_segments16_extent() of them, found in decoding */
			struct proto_segments16_extent extent;
		} segments;
		/* POLYGON and TESSELLATE; also POLYGONS, with ncontours the number of polygons */
		struct proto_runs polygon;
	} u;
};

/* Whether a decoded request's points are float64 ones. */
static inline bool proto_request_f64(const struct proto_request *req)
{
	return req->flags & PROTO_F64;
}

/*
 * How a decoded request's points are encoded. proto_points_get() takes it
 * or, for requests that cannot carry PROTO_I16, proto_request_f64()'s bool.
 */
enum proto_coords { PROTO_COORDS_F32, PROTO_COORDS_F64, PROTO_COORDS_I16 };

static inline enum proto_coords proto_request_coords(const struct proto_request *req)
{
	return req->flags & PROTO_I16 ? PROTO_COORDS_I16
	       : req->flags & PROTO_F64 ? PROTO_COORDS_F64
					: PROTO_COORDS_F32;
}

/*
 * Point i of pts in encoding enc (proto_request_coords()), as doubles.
 * Read bytewise: pts needs no alignment beyond the message's 4 bytes.
 */
static inline struct proto_point64 proto_points_get(const struct proto_points *pts,
						    enum proto_coords enc, size_t i)
{
	const uint8_t *b = (const uint8_t *)pts;
	struct proto_point64 d;
	struct proto_point f;
	struct proto_point16 k;

	if (enc == PROTO_COORDS_F64) {
		memcpy(&d, b + i * sizeof(d), sizeof(d));
		return d;
	}
	if (enc == PROTO_COORDS_I16) {
		memcpy(&k, b + i * sizeof(k), sizeof(k));
		return (struct proto_point64){k.x, k.y};
	}
	memcpy(&f, b + i * sizeof(f), sizeof(f));
	return (struct proto_point64){f.x, f.y};
}

/*
 * The box of n int16 points q: box[0], box[1] their least x and y,
 * box[2], box[3] their greatest; INT32_MAX, INT32_MAX, INT32_MIN,
 * INT32_MIN when n is 0. q needs 2-byte alignment.
 */
void proto_points16_box(const struct proto_point16 *q, size_t n, int32_t box[4]);

/* The extent (struct proto_segments16_extent) of the n int16 segments q[2i] -> q[2i + 1]. */
void proto_segments16_extent(const struct proto_point16 *q, size_t n,
			     struct proto_segments16_extent *e);

/* A MESH vertex as doubles: the attributes it does not carry are z 0, w 1, u v 0, colour 0. */
struct proto_vertex64 {
	double x, y, z, w, u, v;
	uint32_t color;
};

/* Vertex i of a decoded MESH request. */
struct proto_vertex64 proto_vertex_get(const struct proto_request *req, uint32_t i);

/* Bytes of one MESH vertex carrying attrs (PROTO_VERTEX_* bits), in float64 when f64. */
uint32_t proto_vertex_size(uint16_t attrs, bool f64);

/*
 * Write v as a MESH vertex carrying attrs (float32 coordinates narrowed
 * from the doubles unless f64) to dst: proto_vertex_size() bytes, any
 * alignment. Returns the byte after it.
 */
uint8_t *proto_vertex_put(uint8_t *dst, const struct proto_vertex64 *v, uint16_t attrs, bool f64);

/* Index i of a decoded MESH request (i itself when it has no index array). */
static inline uint32_t proto_index_get(const struct proto_request *req, uint32_t i)
{
	const uint8_t *b = req->u.mesh.indices;
	uint16_t s;
	uint32_t l;

	if (!b)
		return i;
	if (req->u.mesh.m.index_size == 2) {
		memcpy(&s, b + 2 * (size_t)i, 2);
		return s;
	}
	memcpy(&l, b + 4 * (size_t)i, 4);
	return l;
}

/*
 * Frame check on a header read from the wire: 0 when a message of that size
 * may follow, -EPROTO when the connection must be closed.
 */
int proto_check_header(const struct proto_header *h);

/*
 * Decode and validate one whole request (header included, len == h->size,
 * 4-byte aligned buffer). Returns PROTO_ERR_NONE and fills req, or an error
 * code and, in *why, a static text for the ERROR message.
 */
enum proto_error proto_decode_request(const void *msg, size_t len,
				      struct proto_request *req, const char **why);

/* Bytes of a message with payload_len bytes of payload and tail_len of tail: header, both, padding to 4. */
static inline size_t proto_message_size(size_t payload_len, size_t tail_len)
{
	return (sizeof(struct proto_header) + payload_len + tail_len + 3) & ~(size_t)3;
}

/*
 * The capacity a buffer of cap bytes (0: none yet) grows to so that it
 * holds need bytes: doubling, from at least min, so that filling a buffer
 * costs O(1) per byte.
 */
static inline size_t proto_buffer_grow(size_t cap, size_t need, size_t min)
{
	if (cap < min)
		cap = min;
	while (cap < need)
		cap *= 2;
	return cap;
}

/*
 * Encode one message into buf: header, the fixed payload, then tail bytes
 * (points, counts, text), zero-padded to 4. Returns the message size, or 0
 * when it does not fit in cap or would exceed PROTO_MAX_MESSAGE.
 */
size_t proto_encode(void *buf, size_t cap, uint16_t opcode, uint16_t flags,
		    const void *payload, size_t payload_len,
		    const void *tail, size_t tail_len);

/*
 * A decoded event, pointing into the message buffer it came from.
 */
struct proto_event {
	uint16_t opcode;
	uint16_t flags;
	union {
		struct proto_welcome welcome;
		struct {
			struct proto_error_event e;
			const char *text;	/* e.len bytes, not NUL-terminated */
		} error;
		struct proto_presented presented;
		struct proto_sync_done sync_done;
		struct {
			struct proto_snapshot_data d;
			const uint32_t *pixels;	/* d.w * d.h */
		} snapshot;
		struct proto_stats_data stats;
		struct proto_input input;
		struct proto_power power;
		struct proto_text_extents text_extents;
		/* the three texts of SERVER_INFO_DATA, not NUL-terminated */
		struct {
			struct proto_server_info_data d;
			const char *version, *backend, *backends;
		} server_info;
		struct {
			struct proto_triangles t;
			const uint8_t *coords;	/* 6 * t.count float64, 4-byte aligned: read with memcpy */
		} triangles;
	} u;
};

/* Decode and validate one whole event; 0 or -EPROTO. */
int proto_decode_event(const void *msg, size_t len, struct proto_event *ev);

/* Human name of an opcode or error code, for logs and messages. */
const char *proto_opcode_name(uint16_t opcode);
const char *proto_error_name(uint32_t code);

/* Bytes per texel of a texel format, 0 for an unknown one. */
unsigned proto_texel_bpp(uint32_t format);

/* Bytes per pixel of a format, 0 for an unknown one. */
unsigned proto_format_bpp(uint32_t format);
/* A format's name as options spell it ("xrgb8888"), and back (0: none). */
const char *proto_format_name(uint32_t format);
uint32_t proto_format_parse(const char *name);
/* The names, for messages. */
#define PROTO_FORMAT_LIST "xrgb8888, argb8888, rgb565, rgb888, xbgr8888, bgr565"


#endif
