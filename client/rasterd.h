/* SPDX-License-Identifier: MIT */
/*
 * librasterd: draw on a display owned by the rasterd daemon.
 *
 * A connection batches drawing commands in a send buffer and writes them
 * when the buffer is full and on rd_present(), rd_sync(), rd_snapshot(),
 * rd_tessellate(), rd_stats(), rd_text_measure(), the calls that pass a
 * memfd and rd_flush(); drawing calls make no system call of their own. Commands draw
 * into the connection's layer, which keeps its pixels between frames; a
 * frame reaches the screen only when rd_present() publishes it.
 *
 * Errors are negative errno values. The daemon checks every request; a
 * request it refuses does not break the connection: the refusal arrives
 * later and rd_sync() reports the first one since the previous rd_sync().
 * A fatal error (-ECONNRESET: the connection was lost; -EPROTO: the daemon
 * broke the protocol) is sticky: the call that meets it and every later
 * call return it.
 *
 * Requests are numbered 1, 2, 3 ... per connection, the handshake being
 * request 1; every drawing, state, layer, present, sync, snapshot,
 * tessellate, stats, subscribe, blank, brightness, font and text call that returns 0
 * (or a frame number) is exactly one request, so a program
 * can match a reported request number to its own call (rd_last_request()).
 * rd_texture() and rd_texture_update() are the exceptions: one request per
 * band of texels, rd_last_request() naming the last.
 *
 * A connection is not thread-safe; use it from one thread at a time.
 * The library never prints and never raises SIGPIPE.
 */
#ifndef RASTERD_H
#define RASTERD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define RD_EXPORT __attribute__((visibility("default")))

/* Longest text of a refusal reported in struct rd_error, in bytes. */
#define RD_MAX_ERROR_TEXT 200

/* The socket used when rd_connect() is given NULL and $RASTERD_SOCKET is unset. */
#define RD_DEFAULT_SOCKET "/run/rasterd/rasterd.sock"

/* How long rd_connect() and rd_connect_fd() wait for the daemon's answer. */
#define RD_CONNECT_TIMEOUT_MS 5000

struct rd_conn;

struct rd_point {
	float x, y;
};

/* A point for the double drawing calls (rd_line_d() ...). */
struct rd_dpoint {
	double x, y;
};

/*
 * A point of whole pixels for the int16 drawing calls (rd_segments16() ...,
 * RD_CAPS_I16): 4 bytes on the wire, drawn exactly as the same values sent
 * as floats.
 */
struct rd_point16 {
	int16_t x, y;
};

/* Pixel formats of the display. */
enum rd_format {
	RD_FORMAT_XRGB8888 = 1,
	RD_FORMAT_ARGB8888,
	RD_FORMAT_RGB565,
	RD_FORMAT_RGB888,
	RD_FORMAT_XBGR8888,
	RD_FORMAT_BGR565,
};

/* Antialiasing modes; RD_AA_EXACT (exact area coverage) is the default. */
enum rd_aa {
	RD_AA_NONE,		/* pixel centres only, aliased */
	RD_AA_EXACT,		/* exact area coverage */
	RD_AA_GRID2,		/* regular k x k supersampling */
	RD_AA_GRID4,
	RD_AA_GRID8,
	RD_AA_GRID16,
	RD_AA_JITTER,		/* jittered (stratified) samples, seeded */
	RD_AA_STOCHASTIC,	/* random samples, seeded */
	RD_AA_ADAPTIVE,		/* more samples only where coverage is partial */
};

enum rd_fill_rule { RD_FILL_NONZERO, RD_FILL_EVEN_ODD };
enum rd_cap { RD_CAP_BUTT, RD_CAP_ROUND, RD_CAP_SQUARE };
enum rd_join { RD_JOIN_MITER, RD_JOIN_ROUND, RD_JOIN_BEVEL };

/* The reasons the daemon gives for refusing a request (rd_error.code). */
enum rd_refusal {
	RD_REFUSED_OPCODE = 1,	/* request unknown to the daemon */
	RD_REFUSED_SIZE,	/* malformed request */
	RD_REFUSED_VALUE,	/* NaN/Inf, value out of range, bad rectangle */
	RD_REFUSED_LIMIT,	/* over a limit of struct rd_info */
	RD_REFUSED_VERSION,	/* protocol version not supported */
	RD_REFUSED_STATE,	/* not allowed now */
	RD_REFUSED_NO_MEMORY,	/* the daemon ran out of memory */
};

/* Bits of rd_info.caps. */
#define RD_CAPS_LAYERS		(1u << 0)
#define RD_CAPS_SNAPSHOT	(1u << 1)
#define RD_CAPS_MESH		(1u << 2)	/* rd_mesh, rd_set_depth, rd_clear_depth, rd_free_buffers */
#define RD_CAPS_TESSELLATE	(1u << 3)	/* rd_tessellate, rd_set_fill_method */

#define RD_CAPS_TEXTURE		(1u << 4)	/* textures, rd_set_texture, rd_image */
#define RD_CAPS_BLEND		(1u << 5)	/* rd_set_blend */
#define RD_CAPS_BUFFERS		(1u << 6)	/* stencil, mask, colour write, accum, motion, flood, stats */
#define RD_CAPS_PANEL		(1u << 7)	/* rd_subscribe, rd_blank, rd_set_brightness, their events */
#define RD_CAPS_TEXT		(1u << 8)	/* fonts, rd_text, rd_text_measure */
#define RD_CAPS_SERVER_INFO	(1u << 9)	/* rd_server_info */
#define RD_CAPS_I16		(1u << 10)	/* rd_polyline16, rd_polygon16, rd_segments16, rd_polygons16 */

/* What the vertices of a mesh carry beyond x and y (rd_mesh's attrs). */
#define RD_VERTEX_COLOR	(1u << 0)	/* colour; without it the current colour */
#define RD_VERTEX_Z	(1u << 1)	/* depth; without it 0 */
#define RD_VERTEX_W	(1u << 2)	/* perspective w > 0; without it 1 */
#define RD_VERTEX_UV	(1u << 3)	/* texture coordinates */
#define RD_VERTEX_ALL	0xfu

/*
 * A mesh vertex: position in layer pixels and the attributes the mesh's
 * attrs name (the others are not sent). Colour is 0xAARRGGBB, not
 * premultiplied, interpolated across each triangle; with RD_VERTEX_W every
 * attribute is interpolated perspective-correctly.
 */
struct rd_vertex {
	double x, y;
	double z, w;
	double u, v;
	uint32_t color;
};

/* How a mesh's vertices (or its indices) make triangles. */
enum rd_topology {
	RD_TRIANGLES,		/* 3i, 3i+1, 3i+2: a count that is a multiple of 3 */
	RD_TRIANGLE_STRIP,	/* i, i+1, i+2 */
	RD_TRIANGLE_FAN,	/* 0, i+1, i+2 */
};

/* The depth test: a mesh's pixel passes when its z FUNC the stored z. */
enum rd_depth_func {
	RD_DEPTH_NEVER, RD_DEPTH_LESS, RD_DEPTH_LEQUAL, RD_DEPTH_EQUAL,
	RD_DEPTH_GREATER, RD_DEPTH_GEQUAL, RD_DEPTH_NOTEQUAL, RD_DEPTH_ALWAYS,
};

/* How polygons are filled: the same coverage, reached two ways. */
enum rd_fill_method {
	RD_METHOD_SCANLINE,	/* edge lists and spans (the default) */
	RD_METHOD_TESSELLATE,	/* triangles of rd_tessellate(), filled as one mesh */
};

/*
 * Texel formats of the pixels a client gives a texture. ARGB8888 ones are
 * 0xAARRGGBB uint32_t (straight or premultiplied alpha); RGB565 a uint16_t,
 * opaque; A8 one byte of alpha, the texel white at that alpha (a mesh's
 * colour tints it).
 */
enum rd_texel_format {
	RD_TEXEL_ARGB8888 = 1,
	RD_TEXEL_ARGB8888_PREMUL,
	RD_TEXEL_RGB565,
	RD_TEXEL_A8,
};

/* How a texture is sampled between and across its texels. */
enum rd_filter {
	RD_FILTER_NEAREST,	/* the texel under the sample point */
	RD_FILTER_BILINEAR,	/* the four nearest texels, weighted */
	RD_FILTER_TRILINEAR,	/* bilinear in the two mip levels the pixel's footprint lies between */
};

/* What a texture coordinate outside 0 .. 1 samples. */
enum rd_wrap { RD_WRAP_CLAMP, RD_WRAP_REPEAT, RD_WRAP_MIRROR };

/*
 * How drawing combines with the layer (premultiplied; s the drawn colour
 * times its coverage, d the layer's pixel): SRC_OVER s + d(1 - a_s), SRC
 * replaces (blended by coverage at the edge), ADD min(1, s + d), MULTIPLY
 * s d + s(1 - a_d) + d(1 - a_s), SCREEN s + d - s d, DST_OUT d(1 - a_s)
 * (erases where the drawing covers).
 */
enum rd_blend {
	RD_BLEND_SRC_OVER, RD_BLEND_SRC, RD_BLEND_ADD, RD_BLEND_MULTIPLY, RD_BLEND_SCREEN,
	RD_BLEND_DST_OUT,
};

/* The layer's extra buffers (rd_free_buffers()). */
#define RD_BUFFER_DEPTH		(1u << 0)
#define RD_BUFFER_STENCIL	(1u << 1)
#define RD_BUFFER_MASK		(1u << 2)
#define RD_BUFFER_ACCUM		(1u << 3)
#define RD_BUFFER_ALL		0xfu

/* The stencil test's comparisons, numbered as enum rd_depth_func. */
enum rd_stencil_func {
	RD_STENCIL_NEVER, RD_STENCIL_LESS, RD_STENCIL_LEQUAL, RD_STENCIL_EQUAL,
	RD_STENCIL_GREATER, RD_STENCIL_GEQUAL, RD_STENCIL_NOTEQUAL, RD_STENCIL_ALWAYS,
};

/* What a pixel does to the stencil value v it was tested against. */
enum rd_stencil_op {
	RD_STENCIL_KEEP,	/* v */
	RD_STENCIL_ZERO,	/* 0 */
	RD_STENCIL_REPLACE,	/* ref */
	RD_STENCIL_INCR,	/* min(v + 1, 255) */
	RD_STENCIL_DECR,	/* max(v - 1, 0) */
	RD_STENCIL_INCR_WRAP,	/* (v + 1) mod 256 */
	RD_STENCIL_DECR_WRAP,	/* (v - 1) mod 256 */
	RD_STENCIL_INVERT,	/* ~v */
};

/* How a draw's coverage c writes the mask m (values of 0 .. 1). */
enum rd_mask_op {
	RD_MASK_REPLACE,	/* m = c, over the whole clip */
	RD_MASK_INTERSECT,	/* m = m c, over the whole clip */
	RD_MASK_UNION,		/* m = c + m (1 - c), where the draw touches */
	RD_MASK_SUBTRACT,	/* m = m (1 - c), where the draw touches */
};

/* glAccum's operations on the accumulation buffer acc (premultiplied, floats). */
enum rd_accum_op {
	RD_ACCUM_LOAD,		/* acc = value * layer */
	RD_ACCUM_ACCUM,		/* acc += value * layer */
	RD_ACCUM_MULT,		/* acc *= value */
	RD_ACCUM_ADD,		/* acc += value */
	RD_ACCUM_RETURN,	/* layer = value * acc, clamped, rounded once */
};

/* Where a motion's time samples lie in the shutter interval [0, 1). */
enum rd_time {
	RD_TIME_REGULAR,	/* (i + 1/2) / n */
	RD_TIME_JITTER,		/* (i + u_i) / n, u_i seeded uniform in [0, 1) */
	RD_TIME_STOCHASTIC,	/* n seeded uniform times */
};

/*
 * Where a moving shape is at one instant: a point p goes to
 * pivot + scale * R(angle) (p - pivot) + (tx, ty), R the rotation by angle
 * radians (clockwise on the y-down screen for angle > 0).
 */
struct rd_pose {
	double tx, ty;
	double angle;
	double scale;		/* > 0 */
};

/*
 * A motion over the shutter interval: at time t the pose's tx, ty, angle
 * and scale are from's and to's interpolated linearly (t = 0: from, 1: to),
 * sampled at samples (1 .. 256) times placed by time and seed.
 */
struct rd_motion {
	struct rd_dpoint pivot;
	struct rd_pose from, to;
	uint32_t samples;
	enum rd_time time;
	uint32_t seed;
};

/* Which pixels a flood fill takes. */
enum rd_flood_mode {
	RD_FLOOD_SEED,		/* connected pixels of the seed's colour */
	RD_FLOOD_BOUNDARY,	/* connected pixels not of the boundary colour */
};

/* The memory the connection's layer holds (rd_stats()), in bytes unless said. */
struct rd_stats {
	uint32_t width, height;		/* the layer's size, pixels */
	uint32_t textures;		/* textures the connection holds */
	uint64_t pixels;		/* both surfaces of the layer */
	uint64_t depth, stencil, mask, accum;	/* 0 for a buffer not allocated */
	uint64_t texture_bytes;		/* texels, mip levels and memfd mappings */
	uint64_t total;			/* all that counts against the limit */
	uint64_t limit;			/* rd_info() max_client_memory */
};

/* Bytes of each text of struct rd_server_info, NUL not counted. */
#define RD_MAX_INFO_TEXT 256

/* What the daemon says of itself (rd_server_info()): NUL-terminated texts. */
struct rd_server_info {
	char version[RD_MAX_INFO_TEXT + 1];	/* the daemon's version, "0.1.0" */
	char backend[RD_MAX_INFO_TEXT + 1];	/* the backend it drives, its --backend spec */
	char backends[RD_MAX_INFO_TEXT + 1];	/* the backends built in, one blank apart */
};

/* A triangle of rd_tessellate(): (b - a) x (c - a) > 0, clockwise as seen on screen (y down). */
struct rd_triangle {
	struct rd_dpoint a, b, c;
};

/* What the daemon reported about the display and its limits. */
struct rd_info {
	uint32_t version;		/* protocol version */
	uint32_t width, height;		/* pixels */
	uint32_t format;		/* enum rd_format of the display */
	uint32_t caps;			/* RD_CAPS_* */
	uint32_t max_message;		/* bytes per request */
	uint32_t max_points;		/* per polyline or polygon */
	uint32_t max_contours;		/* per polygon */
	uint32_t max_clients;
	uint32_t max_client_memory;	/* bytes */
};

/* A refused request, or (request 0) the fatal error that ended the connection. */
struct rd_error {
	uint32_t request;			/* number of the refused request */
	uint32_t code;				/* enum rd_refusal */
	char message[RD_MAX_ERROR_TEXT + 1];	/* the daemon's words, NUL-terminated */
};

/*
 * Connect to the daemon's socket at path; NULL means $RASTERD_SOCKET, or
 * RD_DEFAULT_SOCKET when that is unset or empty. Performs the handshake and
 * stores the new connection in *conn. Returns 0, -ENAMETOOLONG, the errno
 * of socket()/connect(), -EPROTONOSUPPORT when the daemon speaks another
 * protocol version, -EUSERS when it serves as many clients as it takes,
 * -EACCES when it does not admit this user (its allow-list), -ETIMEDOUT,
 * -EPROTO or -ENOMEM.
 */
RD_EXPORT int rd_connect(const char *path, struct rd_conn **conn);

/*
 * Like rd_connect() over an already connected stream socket (one end of a
 * socketpair, an inherited descriptor). Takes ownership of fd, also on
 * failure, and makes it non-blocking.
 */
RD_EXPORT int rd_connect_fd(int fd, struct rd_conn **conn);

/*
 * Send what is still buffered (blocking, errors ignored), close the socket
 * and free the connection. The daemon drops the connection's layer.
 * NULL is allowed.
 */
RD_EXPORT void rd_disconnect(struct rd_conn *conn);

/* The display and limits reported in the handshake; valid until rd_disconnect(). */
RD_EXPORT const struct rd_info *rd_info(const struct rd_conn *conn);

/*
 * The socket, for poll() in the caller's event loop: when it is readable,
 * call rd_dispatch(). Do not read or write it directly. Every call that
 * writes (rd_present() and other flushes) also handles the events already
 * waiting, so check rd_presented() before poll(): the PRESENTED awaited may
 * have been handled then, leaving the socket with nothing to read.
 */
RD_EXPORT int rd_fd(const struct rd_conn *conn);

/*
 * Read and handle the events that have arrived, without blocking. Returns
 * the number of events handled (0 when none were waiting) or a fatal error.
 * The INPUT and POWER events subscribed to (rd_subscribe()) are queued,
 * to be taken with rd_next_input() and rd_next_power().
 */
RD_EXPORT int rd_dispatch(struct rd_conn *conn);

/* Write the send buffer out now (blocking until written). 0 or a fatal error. */
RD_EXPORT int rd_flush(struct rd_conn *conn);

/* The number of the last request queued on this connection (1 after connecting). */
RD_EXPORT uint32_t rd_last_request(const struct rd_conn *conn);

/*
 * Drawing state, kept by the daemon per connection until changed. Each call
 * queues one request and returns 0 or a fatal error; a value the daemon
 * refuses (enum out of range, NaN, negative width, miter limit < 1) is
 * reported by rd_sync() and leaves the state unchanged.
 */

/* Colour of the following lines, polygons and rectangles, 0xAARRGGBB, not premultiplied. */
RD_EXPORT int rd_set_color(struct rd_conn *conn, uint32_t argb);

/* Antialiasing mode; seed makes RD_AA_JITTER and RD_AA_STOCHASTIC repeatable. */
RD_EXPORT int rd_set_aa(struct rd_conn *conn, enum rd_aa mode, uint32_t seed);

/*
 * Lines and polylines: width in pixels (<= 1: a hairline), caps, joins, and
 * the miter limit (>= 1, the longest miter as a multiple of the width).
 */
RD_EXPORT int rd_set_stroke(struct rd_conn *conn, float width, enum rd_cap cap,
			    enum rd_join join, float miter_limit);

/* Which regions of a self-intersecting or multi-contour polygon are inside. */
RD_EXPORT int rd_set_fill_rule(struct rd_conn *conn, enum rd_fill_rule rule);

/* Limit drawing to a rectangle of the layer (w or h of 0: nothing is drawn). */
RD_EXPORT int rd_set_clip(struct rd_conn *conn, int32_t x, int32_t y,
			  uint32_t w, uint32_t h);

/* Let drawing reach the whole layer again. */
RD_EXPORT int rd_reset_clip(struct rd_conn *conn);

/*
 * Drawing commands, in layer pixels: origin top-left, pixel centres at +0.5.
 * Each queues one request and returns 0, -EINVAL for a NULL array with a
 * non-zero count, -E2BIG when the request would exceed the message limit
 * (nothing is queued then), or a fatal error.
 *
 * Every call that takes coordinates has a double twin, named with _d and
 * taking doubles (struct rd_dpoint), that draws exactly the numbers it is
 * given: it sends them as float32 when every one of the request's values is
 * a float exactly (so the bytes are the float call's), else as float64,
 * which takes twice the bytes, so such a request reaches the message limit
 * at half the points (65535 in a polyline, fewer with polygon counts). The
 * float calls send float32 always. NaN and Inf go as float32 and are the
 * daemon's to refuse (RD_REFUSED_VALUE).
 *
 * The polyline and polygon calls also have an int16 twin, named with 16
 * and taking struct rd_point16: whole pixels at 4 bytes a point, which the
 * daemon draws without conversion and exactly as the float call would draw
 * the same values (x11perf's points). They need RD_CAPS_I16: -EOPNOTSUPP
 * from a daemon without it, nothing queued.
 */

/* Replace every pixel inside the clip by argb (no blending). */
RD_EXPORT int rd_clear(struct rd_conn *conn, uint32_t argb);

/* A line from (x0, y0) to (x1, y1) in the stroke state. */
RD_EXPORT int rd_line(struct rd_conn *conn, float x0, float y0, float x1, float y1);
RD_EXPORT int rd_line_d(struct rd_conn *conn, double x0, double y0, double x1, double y1);

/* Connected lines through count points; closed joins the last to the first. */
RD_EXPORT int rd_polyline(struct rd_conn *conn, const struct rd_point *pts,
			  uint32_t count, bool closed);
RD_EXPORT int rd_polyline_d(struct rd_conn *conn, const struct rd_dpoint *pts, uint32_t count,
			    bool closed);
RD_EXPORT int rd_polyline16(struct rd_conn *conn, const struct rd_point16 *pts, uint32_t count,
			    bool closed);

/*
 * A filled polygon of ncontours contours: counts[i] points each, taken one
 * after the other from pts. Contours close themselves; holes and
 * self-intersections follow the fill rule.
 */
RD_EXPORT int rd_polygon(struct rd_conn *conn, const struct rd_point *pts,
			 const uint32_t *counts, uint32_t ncontours);
RD_EXPORT int rd_polygon_d(struct rd_conn *conn, const struct rd_dpoint *pts,
			   const uint32_t *counts, uint32_t ncontours);
RD_EXPORT int rd_polygon16(struct rd_conn *conn, const struct rd_point16 *pts,
			   const uint32_t *counts, uint32_t ncontours);

/*
 * Batches: one request for many objects, each drawn exactly as its own
 * call would draw it, in order (the daemon refuses a batch whole when any
 * of it is invalid). Limits: rd_info() max_points / 2 segments, max_contours
 * polygons and max_points points in all.
 */

/* count independent lines in the stroke state, ends[2i] to ends[2i + 1]. */
RD_EXPORT int rd_segments(struct rd_conn *conn, const struct rd_point *ends,
			  uint32_t count);
RD_EXPORT int rd_segments_d(struct rd_conn *conn, const struct rd_dpoint *ends, uint32_t count);
RD_EXPORT int rd_segments16(struct rd_conn *conn, const struct rd_point16 *ends, uint32_t count);

/*
 * npolygons polygons of one contour each, counts[i] points each, taken one
 * after the other from pts; each is filled on its own, as rd_polygon() with
 * one contour would fill it.
 */
RD_EXPORT int rd_polygons(struct rd_conn *conn, const struct rd_point *pts,
			  const uint32_t *counts, uint32_t npolygons);
RD_EXPORT int rd_polygons_d(struct rd_conn *conn, const struct rd_dpoint *pts,
			    const uint32_t *counts, uint32_t npolygons);
RD_EXPORT int rd_polygons16(struct rd_conn *conn, const struct rd_point16 *pts,
			    const uint32_t *counts, uint32_t npolygons);

/*
 * A triangle mesh of nvertices vertices, drawn as one shape in the current
 * colour (for vertices without RD_VERTEX_COLOR), aa mode and depth state:
 * triangles that share an edge leave no seam and blend no pixel twice.
 * indices: nindices indices into vertices, taken by topology; NULL with
 * nindices 0: the vertices in order. attrs (RD_VERTEX_* bits) says which
 * of each vertex's attributes are sent. The indices travel as u16 when
 * every one is below 65536, else as u32; the coordinates as float32 when
 * each of x, y and the attributes sent is a float exactly, else as float64.
 *
 * A mesh travels in one request of at most rd_info() max_message bytes: 20
 * bytes, then per vertex 4 (8 in float64) bytes per coordinate (x, y; z; w;
 * u, v) plus 4 for a colour, then 2 or 4 per index, padded to 4. A mesh
 * over that is refused with -E2BIG and not split: a split mesh would be
 * several shapes, whose shared edges are blended twice in the antialiased
 * modes; to draw one that large, send it in parts (rd_mesh() per part) and
 * accept those seams, or draw with RD_AA_NONE, where parts meet exactly.
 *
 * 0, -EINVAL (a NULL array with a non-zero count, attrs beyond
 * RD_VERTEX_ALL, topology out of range), -E2BIG, -ENOMEM or a fatal error.
 * The daemon refuses (RD_REFUSED_VALUE, via rd_sync(), nothing drawn) an
 * index >= nvertices, NaN or Inf in a coordinate sent, w <= 0, and an
 * RD_TRIANGLES count (nindices, or nvertices without indices) that is not
 * a multiple of 3.
 */
RD_EXPORT int rd_mesh(struct rd_conn *conn, const struct rd_vertex *vertices, uint32_t nvertices,
		      const uint32_t *indices, uint32_t nindices, enum rd_topology topology,
		      uint32_t attrs);

/*
 * The depth state of later meshes. enable false: no depth test, and no
 * depth buffer is needed. Otherwise the layer's depth buffer (allocated at
 * its first use, every value FLT_MAX, the farthest) is tested with func
 * and, when write, written by the pixels that pass. Polygons, lines and
 * rectangles neither test nor write it. 0 or a fatal error; the daemon
 * refuses a func out of range.
 */
RD_EXPORT int rd_set_depth(struct rd_conn *conn, bool enable, enum rd_depth_func func,
			   bool write);

/* Set the layer's depth values inside the clip to z; NaN and Inf are refused by the daemon. */
RD_EXPORT int rd_clear_depth(struct rd_conn *conn, float z);

/*
 * Free the layer's extra buffers named by buffers (RD_BUFFER_* bits; the
 * daemon refuses others), e.g. the depth buffer once no mesh needs it, or
 * the accumulation buffer once its frame is returned; a later use
 * allocates it again, cleared (see "Stencil, mask ..." below for their
 * initial values). 0 or a fatal error.
 */
RD_EXPORT int rd_free_buffers(struct rd_conn *conn, uint32_t buffers);

/* How later polygons are filled (enum rd_fill_method); the daemon refuses others. */
RD_EXPORT int rd_set_fill_method(struct rd_conn *conn, enum rd_fill_method method);

/*
 * Decompose a polygon (as rd_polygon_d() takes it) under the current fill
 * rule into triangles that do not overlap and whose union is the polygon's
 * region, drawing nothing. Blocks until the daemon's answer has arrived.
 * On success *tris is a malloc'd array of *count triangles (NULL when
 * *count is 0) that the caller frees. Coordinates travel as rd_polygon_d()
 * sends them, within the same limits.
 *
 * 0; -EINVAL for a NULL array with a non-zero count or a NULL tris or
 * count; -E2BIG when the request would exceed the message limit; the
 * refusal's errno as rd_sync() gives it (-EINVAL for NaN or Inf, -E2BIG
 * over the daemon's limits, -EOPNOTSUPP from a daemon without
 * RD_CAPS_TESSELLATE), with the request number, code and the daemon's
 * words in *err when err is not NULL; -ENOMEM; or a fatal error. *tris is
 * NULL and *count 0 on every error.
 */
RD_EXPORT int rd_tessellate(struct rd_conn *conn, const struct rd_dpoint *pts,
			    const uint32_t *counts, uint32_t ncontours, struct rd_triangle **tris,
			    uint32_t *count, struct rd_error *err);

/* How later drawing of every kind combines with the layer (enum rd_blend); rd_clear() replaces. */
RD_EXPORT int rd_set_blend(struct rd_conn *conn, enum rd_blend op);

/*
 * Stencil, mask, colour writes, accumulation, motion blur and flood fill
 * (RD_CAPS_BUFFERS; a daemon without it refuses them, RD_REFUSED_OPCODE).
 * The layer's stencil (8 bits a pixel, 0 when allocated), mask (coverage
 * 0 .. 255 a pixel, 255 when allocated) and accumulation buffer (four
 * floats a pixel, 0 when allocated) are allocated at their first use,
 * count against the connection's memory limit (a request that would pass
 * it is refused, RD_REFUSED_LIMIT), and are freed by rd_free_buffers(), a
 * resize of the layer and with it. Every drawing call (lines, polygons,
 * rectangles, batches, meshes, images, rd_motion(), rd_flood()) is tested
 * against and writes them as the state says, at each pixel in this order:
 * its coverage times the mask (when used); the stencil test (a failing
 * pixel counts as coverage 0 from here on); the stencil written; the mask
 * written; the pixel blended, unless colour writes are off. rd_clear() and
 * the rd_clear_* calls test nothing. Each call queues one request and
 * returns 0, -EINVAL as said (nothing queued) or a fatal error; what the
 * daemon refuses comes back from rd_sync().
 */

/*
 * The stencil state of later draws. enable false: no test, and no stencil
 * buffer is needed. Otherwise a pixel passes when
 * (ref & mask) func (stored & mask), e.g. RD_STENCIL_LESS:
 * (ref & mask) < (stored & mask); then op_pass (else op_fail) makes a new
 * value n and the buffer keeps (stored & ~write_mask) | (n & write_mask).
 * A draw's pixels are those its coverage is not 0 at: pixel centres in
 * RD_AA_NONE (the stencil is aliased there), every pixel touched in the
 * antialiased modes (smooth clip edges come from the mask). A mesh's are
 * those that pass its depth test. -EINVAL for an op past RD_STENCIL_INVERT
 * (the wire carries them in a byte); the daemon refuses a func past
 * RD_STENCIL_ALWAYS.
 */
RD_EXPORT int rd_set_stencil(struct rd_conn *conn, bool enable, enum rd_stencil_func func,
			     uint8_t ref, uint8_t mask, enum rd_stencil_op op_fail,
			     enum rd_stencil_op op_pass, uint8_t write_mask);

/* Set the layer's stencil values inside the clip to v. */
RD_EXPORT int rd_clear_stencil(struct rd_conn *conn, uint8_t v);

/*
 * The antialiased clip mask of later draws: use multiplies their coverage
 * by the layer's mask; write stores their coverage (after the mask and
 * the stencil test) into it by op (enum rd_mask_op; each pixel reads its
 * value before writing it, so a draw may use and write the mask at once).
 * Both false: no mask is needed. The daemon refuses an op out of range.
 */
RD_EXPORT int rd_set_mask(struct rd_conn *conn, bool use, bool write, enum rd_mask_op op);

/* Set the layer's mask values inside the clip to v (255: no clipping, 0: everything clipped). */
RD_EXPORT int rd_clear_mask(struct rd_conn *conn, uint8_t v);

/*
 * Whether later draws write the layer's pixels (true, the default) or only
 * its stencil and mask (false: a shape drawn to make a clip shows nothing).
 */
RD_EXPORT int rd_set_color_write(struct rd_conn *conn, bool enable);

/*
 * glAccum on the layer's accumulation buffer inside the clip, with value
 * as enum rd_accum_op says: e.g. 16 frames each added with RD_ACCUM_ACCUM
 * 1/16, then RD_ACCUM_RETURN 1, make their average. The daemon refuses an
 * op out of range and a value that is NaN or Inf.
 */
RD_EXPORT int rd_accum(struct rd_conn *conn, enum rd_accum_op op, float value);

/*
 * A polygon (as rd_polygon_d() takes it) moving by *m over the shutter
 * interval, drawn in the current colour, aa mode, fill rule and blend:
 * each pixel gets the mean of the polygon's coverage over m->samples time
 * samples, blended once (motion blur). The points travel as rd_polygon_d()
 * sends them (float32 when each is a float exactly, else float64), within
 * the same limits; the motion as doubles. -EINVAL for a NULL m or a NULL
 * array with a non-zero count, -E2BIG over the message limit. The daemon
 * refuses samples outside 1 .. 256, an unknown time, a NaN or Inf in the
 * motion and a scale <= 0.
 */
RD_EXPORT int rd_motion(struct rd_conn *conn, const struct rd_dpoint *pts,
			const uint32_t *counts, uint32_t ncontours, const struct rd_motion *m);

/*
 * Flood fill from pixel (x, y) of the layer, inside the clip, with the
 * current colour and blend at full coverage. A pixel p matches colour k
 * when each premultiplied channel of the two differs by at most tolerance
 * (0 .. 255). RD_FLOOD_SEED fills the pixels connected to the seed
 * (connectivity 4: through edges; 8: and corners) that match the seed's
 * colour; RD_FLOOD_BOUNDARY those that do not match boundary (0xAARRGGBB),
 * all judged on the layer as it was before the fill. A seed outside the
 * clip or the layer fills nothing and is no error. The daemon refuses an
 * unknown mode, a connectivity other than 4 or 8, a tolerance over 255,
 * and (RD_REFUSED_LIMIT, nothing drawn) a region whose runs of pixels need
 * more memory than the connection has left.
 */
RD_EXPORT int rd_flood(struct rd_conn *conn, int32_t x, int32_t y, enum rd_flood_mode mode,
		       uint32_t connectivity, uint32_t boundary, uint32_t tolerance);

/*
 * The memory the connection's layer and textures hold, as the daemon
 * counts it against rd_info() max_client_memory, into *out. Blocks until
 * the answer has arrived (a round trip, like rd_snapshot()). 0, -EINVAL
 * for a NULL out (nothing queued), the refusal's errno as rd_sync() gives
 * it (-EOPNOTSUPP from a daemon without RD_CAPS_BUFFERS), or a fatal error
 * (-EPROTO for an answer that names no such request). *out is all 0 on
 * every error.
 */
RD_EXPORT int rd_stats(struct rd_conn *conn, struct rd_stats *out);

/*
 * What the daemon says of itself, into *out: its version, the backend it
 * drives as its --backend spec said it ("mem:640x480", "drm:/dev/dri/card1";
 * cut to RD_MAX_INFO_TEXT bytes) and the names of the backends built into
 * it ("mem drm fbdev gud"). Blocks until the answer has arrived (a round
 * trip, like rd_stats()). 0; -EINVAL for a NULL out, -EOPNOTSUPP from a
 * daemon without RD_CAPS_SERVER_INFO (asked nothing: an older daemon),
 * nothing queued; the refusal's errno as rd_sync() gives it; or a fatal
 * error (-EPROTO for an answer that names no such request or holds a NUL).
 * *out is all empty on every error.
 */
RD_EXPORT int rd_server_info(struct rd_conn *conn, struct rd_server_info *out);

/*
 * Textures belong to the connection, named by ids the client picks (any
 * but 0), and count against its memory limit (rd_info() max_client_memory:
 * 4 bytes a texel, plus a third more once a trilinear draw needed mip
 * levels). Making a texture with an id in use replaces that texture.
 * Sides are 1 .. 16384 texels.
 */

/*
 * Make texture id, width x height texels, in the daemon's memory, and
 * upload pixels to it (rows stride bytes apart, in format); NULL pixels:
 * every texel transparent black (stride unused). The texels travel through
 * the socket in as many requests as the message limit (rd_info()
 * max_message) needs: one TEXTURE, then TEXTURE_DATA bands of as many
 * whole rows as fit one message (rows packed, the stride's padding not
 * sent); a row longer than a message goes in pieces of one row. So
 * rd_last_request() names the last of them. 0, -EINVAL (id 0, a size out
 * of range, an unknown format, a stride shorter than a row), -E2BIG (a
 * daemon's message limit too small for one texel), -ENOMEM (nothing is
 * queued on any of these), or a fatal error.
 */
RD_EXPORT int rd_texture(struct rd_conn *conn, uint32_t id, uint32_t width, uint32_t height,
			 enum rd_texel_format format, const void *pixels, uint32_t stride);

/*
 * Write a rectangle of texture id made by rd_texture(): w x h texels at
 * (x, y), from pixels (rows stride bytes apart) in the texture's format;
 * also sent in bands as rd_texture() sends them. The daemon refuses a
 * rectangle outside the texture, another format, and a texture of
 * rd_texture_memfd(). 0, -EINVAL (id 0, NULL pixels, w or h 0, a
 * rectangle reaching past 16384, an unknown format, a stride shorter than
 * a row), -E2BIG and -ENOMEM as rd_texture(), or a fatal error.
 */
RD_EXPORT int rd_texture_update(struct rd_conn *conn, uint32_t id, uint32_t x, uint32_t y,
				uint32_t w, uint32_t h, enum rd_texel_format format,
				const void *pixels, uint32_t stride);

/*
 * Make texture id from texels the client keeps in a memfd: row j at byte
 * offset + j * stride of fd. The descriptor is passed to the daemon (the
 * caller keeps its own and may close it after this call), which maps it
 * read-only and copies nothing through the socket. The memfd must be
 * sealed against shrinking (F_SEAL_SHRINK) and hold every row; add
 * F_SEAL_WRITE for pixels that never change, or keep writing them and
 * call rd_texture_damage() for what changed. Flushes what was queued
 * before, then writes this request with the descriptor attached to its
 * first byte. 0, -EINVAL (as rd_texture(), or fd < 0), -EBADF (fd not
 * open), -ENOMEM or a fatal error; the daemon refuses (via rd_sync()) a
 * descriptor that is not such a memfd.
 */
RD_EXPORT int rd_texture_memfd(struct rd_conn *conn, uint32_t id, uint32_t width,
			       uint32_t height, enum rd_texel_format format, int fd,
			       uint64_t offset, uint32_t stride);

/*
 * Tell the daemon that the texels of rectangle (x, y, w, h) of memfd
 * texture id changed (later draws see them). 0, -EINVAL (id 0, w or h 0,
 * a rectangle reaching past 16384) or a fatal error.
 */
RD_EXPORT int rd_texture_damage(struct rd_conn *conn, uint32_t id, uint32_t x, uint32_t y,
				uint32_t w, uint32_t h);

/* Free texture id (a memfd texture is unmapped). 0, -EINVAL for id 0, or a fatal error. */
RD_EXPORT int rd_free_texture(struct rd_conn *conn, uint32_t id);

/*
 * The texture of later meshes whose vertices carry RD_VERTEX_UV (id 0:
 * none), its filter and its wraps: each pixel is the texture at the
 * pixel's (u, v) times the mesh's colour there (white leaves the texels
 * as they are). The daemon refuses a textured mesh while id names no
 * texture. 0 or a fatal error.
 */
RD_EXPORT int rd_set_texture(struct rd_conn *conn, uint32_t id, enum rd_filter filter,
			     enum rd_wrap wrap_u, enum rd_wrap wrap_v);

/*
 * Draw texture id into the rectangle x, y, w, h of the layer, filtered by
 * filter, in the current AA mode, clip and blend; the colour does not tint
 * it. A texture drawn at its own size at whole pixels is copied texel for
 * texel. Sent as rd_image_quad() of the corners (x, y), (x + w, y),
 * (x + w, y + h), (x, y + h), computed in double. -EINVAL for w < 0 or
 * h < 0 (the quad would be the image mirrored or turned, not refused);
 * a w or h of 0 draws nothing, as rd_rect() does; NaN and Inf go to the
 * daemon, which refuses them (RD_REFUSED_VALUE).
 */
RD_EXPORT int rd_image(struct rd_conn *conn, uint32_t id, double x, double y, double w,
		       double h, enum rd_filter filter);

/*
 * Draw texture id into any convex quad: the texture's top-left, top-right,
 * bottom-right and bottom-left corners go to q[0] .. q[3], mapped
 * projectively (a quad in perspective is drawn exactly). The corners
 * travel as float32 when each is a float exactly, else as float64, like
 * the _d calls' coordinates. -EINVAL for a NULL q; the daemon refuses a
 * quad that is not convex or not in order, id 0 and an unknown filter.
 */
RD_EXPORT int rd_image_quad(struct rd_conn *conn, uint32_t id, const struct rd_dpoint q[4],
			    enum rd_filter filter);

/* A filled rectangle; w and h must be >= 0. */
RD_EXPORT int rd_rect(struct rd_conn *conn, float x, float y, float w, float h);
RD_EXPORT int rd_rect_d(struct rd_conn *conn, double x, double y, double w, double h);

/*
 * Place the connection's layer on the display at (x, y), w x h pixels
 * (0 x 0: the display's size), stacked by z (higher is nearer the viewer),
 * shown or hidden. Takes effect with the next rd_present().
 */
RD_EXPORT int rd_layer(struct rd_conn *conn, int32_t x, int32_t y, uint32_t w,
		       uint32_t h, int32_t z, bool visible);

/*
 * Publish what has been drawn as the next frame: it reaches the screen
 * whole or not at all. Flushes. Returns the frame number (the connection's
 * n-th present is frame n) or a fatal error.
 */
RD_EXPORT int64_t rd_present(struct rd_conn *conn);

/*
 * Wait until frame (or a later one) is on the screen, handling other events
 * meanwhile. timeout_ms < 0 waits without limit. Returns 0, -ETIMEDOUT,
 * -EINVAL for a frame not yet presented, or a fatal error.
 */
RD_EXPORT int rd_wait_presented(struct rd_conn *conn, uint32_t frame, int timeout_ms);

/*
 * The newest frame known to be on the screen (0 before the first) and, if
 * time_ns is not NULL, when it got there (CLOCK_MONOTONIC nanoseconds).
 * Only changes while events are handled (rd_dispatch() and blocking calls).
 */
RD_EXPORT uint32_t rd_presented(const struct rd_conn *conn, uint64_t *time_ns);

/*
 * Round trip: wait until the daemon has handled every request queued so
 * far. Returns 0 when none was refused since the previous rd_sync(); else
 * the first refusal, as a negative errno (-EOPNOTSUPP, -EMSGSIZE, -EINVAL,
 * -E2BIG, -EPROTONOSUPPORT, -EBADFD, -ENOMEM, by enum rd_refusal) with its
 * request number, code and message in *err if err is not NULL. Any other
 * error (a fatal one, -ENOMEM) leaves err->request 0.
 */
RD_EXPORT int rd_sync(struct rd_conn *conn, struct rd_error *err);

/*
 * Copy a rectangle of the composed display (what is on the screen) into
 * pixels, w * h values of 0xffRRGGBB row after row; w == 0 and h == 0 mean
 * the whole display (rd_info() width * height values). Pixels outside the
 * display are 0xff000000. Blocks until the copy has arrived. Returns 0,
 * -EINVAL for w xor h being 0, the refusal's errno as in rd_sync() (e.g.
 * -EINVAL for a rectangle wholly outside the display), or a fatal error.
 */
RD_EXPORT int rd_snapshot(struct rd_conn *conn, int32_t x, int32_t y,
			  uint32_t w, uint32_t h, uint32_t *pixels);

/*
 * Panels: display power, brightness and buttons (RD_CAPS_PANEL; a daemon
 * without it refuses the requests, RD_REFUSED_OPCODE, -EOPNOTSUPP from
 * rd_sync()). Each request call queues one request and returns 0, -EINVAL
 * as said (nothing queued), -ENOMEM or a fatal error; what the daemon
 * refuses comes back from rd_sync().
 */

/* Bits of rd_subscribe()'s events. */
#define RD_EVENT_INPUT	(1u << 0)	/* a panel button pressed or released */
#define RD_EVENT_POWER	(1u << 1)	/* blanked, shown again, brightness changed */
#define RD_EVENT_ALL	0x3u

/*
 * Events of each kind the connection keeps until they are taken. When one
 * more arrives the oldest of its kind is dropped (a button's newest state
 * and the display's newest power state are what matter) and counted
 * (rd_events_dropped()); so a program that never takes them holds at most
 * this many of each, however many the daemon sends.
 */
#define RD_EVENT_QUEUE	256

/* Bytes of rd_input.name, its NUL included. */
#define RD_INPUT_NAME	16

/*
 * A panel button's debounced change. seq (in struct rd_power too) numbers
 * the INPUT and POWER events of the connection from 1 in the order they
 * arrived, so that a program taking both kinds can put them back in that
 * order.
 */
struct rd_input {
	uint64_t seq;
	uint32_t button;		/* the daemon's buttons numbered from 0, in its option order */
	bool pressed;			/* true pressed, false released */
	uint64_t time_ns;		/* CLOCK_MONOTONIC of the edge that began the new state */
	char name[RD_INPUT_NAME];	/* the button's name (--gpio-button NAME=...), NUL-terminated */
};

/* Why the display's power or brightness changed. */
enum rd_power_reason {
	RD_POWER_REQUEST,	/* a client's rd_blank() or rd_set_brightness() */
	RD_POWER_IDLE,		/* the daemon's idle timeout blanked it */
	RD_POWER_WAKE,		/* a frame or a button press after the idle timeout */
};

/* rd_power.brightness of a display without a dimmable backlight. */
#define RD_BRIGHTNESS_NONE (-1)

/* The display's state after a change, whoever made it. */
struct rd_power {
	uint64_t seq;
	bool blanked;
	int32_t brightness;		/* 0 .. 100 percent, or RD_BRIGHTNESS_NONE */
	enum rd_power_reason reason;
};

/*
 * The events the connection wants besides the answers to its requests:
 * RD_EVENT_* bits, replacing the previous set (none at first; 0: none
 * again). Events of a kind no longer subscribed to that arrive afterwards
 * (the daemon may have sent them before it handled this request) are
 * discarded; those already queued stay. -EINVAL for bits past
 * RD_EVENT_ALL. The first subscription to a kind allocates its queue
 * (-ENOMEM, nothing queued, when it cannot).
 */
RD_EXPORT int rd_subscribe(struct rd_conn *conn, uint32_t events);

/*
 * Turn the display off (blank true: DPMS off on DRM, FBIOBLANK on fbdev,
 * the backlight off) or on again (false; the backlight comes back once the
 * next frame is on the screen), for every client. Frames go on being
 * composed while it is blanked. A display that nothing can blank refuses
 * it (RD_REFUSED_STATE: -EBADFD from rd_sync()).
 */
RD_EXPORT int rd_blank(struct rd_conn *conn, bool blank);

/*
 * The backlight's brightness, percent 0 .. 100 of its range (0 is its
 * dimmest, not off: rd_blank() turns it off). -EINVAL over 100, nothing
 * queued. A display without a dimmable backlight refuses it
 * (RD_REFUSED_STATE: -EBADFD from rd_sync()).
 */
RD_EXPORT int rd_set_brightness(struct rd_conn *conn, uint32_t percent);

/*
 * Take the oldest queued INPUT (POWER) event into *out: 1 when one was
 * taken, 0 when none waits (*out untouched), -EINVAL for a NULL out. They
 * make no system call: events are read by rd_dispatch() (poll rd_fd()) and
 * by every call that writes or waits. Events queued before a fatal error
 * can still be taken.
 */
RD_EXPORT int rd_next_input(struct rd_conn *conn, struct rd_input *out);
RD_EXPORT int rd_next_power(struct rd_conn *conn, struct rd_power *out);

/*
 * Events of the kinds in events (RD_EVENT_* bits) dropped so far because
 * their queue held RD_EVENT_QUEUE already (the oldest goes).
 */
RD_EXPORT uint64_t rd_events_dropped(const struct rd_conn *conn, uint32_t events);

/*
 * Text (RD_CAPS_TEXT; a daemon without it refuses the requests,
 * RD_REFUSED_OPCODE, -EOPNOTSUPP from rd_sync()). Fonts belong to the
 * connection, named by ids the client picks (any but 0, at most 64 open),
 * and count against its memory limit; opening one with an id in use
 * replaces that font. The daemon opens and reads them with FreeType,
 * shapes text with HarfBuzz and fills the glyphs with its exact
 * antialiasing. Each call queues its requests and returns 0, -EINVAL as
 * said (nothing queued), -ENOMEM or a fatal error; what the daemon refuses
 * (a file it cannot read, no font in it, invalid UTF-8) comes back from
 * rd_sync().
 */

/* Bytes of a path or pattern, of one font, and of the UTF-8 of one line. */
#define RD_MAX_FONT_NAME	1024
#define RD_MAX_FONT_BYTES	(64u << 20)
#define RD_MAX_TEXT		(64u << 10)
/* The largest em size, in px, after the text's matrix. */
#define RD_MAX_TEXT_SIZE	4096.0

/*
 * Open font id from a file the daemon reads (an absolute path), face index
 * of a collection (0 for a plain font file). -EINVAL: id 0, a path that is
 * not absolute, empty or longer than RD_MAX_FONT_NAME.
 */
RD_EXPORT int rd_font_open(struct rd_conn *conn, uint32_t id, const char *path, uint32_t index);

/*
 * Open font id as the daemon's fontconfig matches pattern ("DejaVu
 * Sans:bold", "monospace", "Noto Sans Arabic"). -EINVAL: id 0, an empty
 * pattern or one longer than RD_MAX_FONT_NAME.
 */
RD_EXPORT int rd_font_match(struct rd_conn *conn, uint32_t id, const char *pattern);

/*
 * Open font id from len bytes of font data in the client's memory, for a
 * daemon that cannot read the client's files: they are copied into a
 * memfd sealed against shrinking, growing and writing, passed with the
 * request (rd_font_memfd), and closed on the client's side, so that the
 * daemon maps them and nothing else can change them. -EINVAL: id 0, NULL
 * bytes, len 0 or over RD_MAX_FONT_BYTES (nothing is copied then); -errno
 * when the memfd cannot be made or written (-ENOMEM, -EMFILE, ...).
 */
RD_EXPORT int rd_font_data(struct rd_conn *conn, uint32_t id, const void *bytes, size_t len,
			   uint32_t index);

/*
 * Open font id from bytes [offset, offset + length) of fd, a memfd that
 * carries F_SEAL_SHRINK and F_SEAL_WRITE (the daemon refuses any other,
 * and a range past its end); the descriptor is passed with the request as
 * rd_texture_memfd() passes its own (what was queued is flushed first),
 * the caller keeps its own and may close it after this call. -EINVAL: id
 * 0, fd < 0, length 0 or over RD_MAX_FONT_BYTES; -EBADF: fd not open.
 */
RD_EXPORT int rd_font_memfd(struct rd_conn *conn, uint32_t id, int fd, uint64_t offset,
			    uint64_t length, uint32_t index);

/* Close font id (0, -EINVAL for id 0, or a fatal error). */
RD_EXPORT int rd_font_close(struct rd_conn *conn, uint32_t id);

enum rd_text_align {
	RD_ALIGN_START,		/* the origin at the line's start: left of LTR text, right of RTL */
	RD_ALIGN_CENTER,
	RD_ALIGN_END,
	RD_ALIGN_LEFT,
	RD_ALIGN_RIGHT,
};

enum rd_text_baseline {
	RD_BASELINE_ALPHABETIC,	/* the origin on the baseline */
	RD_BASELINE_TOP,	/* at the font's ascent */
	RD_BASELINE_MIDDLE,	/* halfway between ascent and descent */
	RD_BASELINE_BOTTOM,	/* at the font's descent */
};

enum rd_text_direction { RD_DIR_AUTO, RD_DIR_LTR, RD_DIR_RTL };
enum rd_text_hinting { RD_HINT_NONE, RD_HINT_LIGHT };

/*
 * How a line of text is set. rd_text_style_default(): font 0 (set it),
 * no fallback, size 16, upright (m = {1, 0, 0, 1}), start, alphabetic,
 * auto direction, unhinted, no language. m maps the laid-out line about
 * its origin (m = {cos a, -sin a, sin a, cos a} turns it by a clockwise
 * on the y-down screen); size times m's larger singular value must stay
 * within RD_MAX_TEXT_SIZE (the daemon refuses more, RD_REFUSED_LIMIT:
 * -E2BIG from rd_sync(), and a matrix that scales the size to 0,
 * RD_REFUSED_VALUE). language is a BCP 47 tag of at most 7 letters,
 * digits and '-' ("ar", "hi", "zh-Hant"; it guides the shaping of scripts
 * whose glyphs differ by language) or NULL for none.
 */
struct rd_text_style {
	uint32_t font;
	uint32_t fallback;	/* 0: none; glyphs font lacks come from it */
	double size;		/* em size in px, > 0 */
	double m[4];		/* xx xy yx yy */
	enum rd_text_align align;
	enum rd_text_baseline baseline;
	enum rd_text_direction direction;
	enum rd_text_hinting hinting;
	const char *language;
};

RD_EXPORT struct rd_text_style rd_text_style_default(uint32_t font);

/*
 * Draw len bytes of UTF-8 at origin (x, y) of the layer as style sets it,
 * with the current colour, blend, clip, stencil, mask and colour write
 * (exact antialiasing whatever rd_set_aa() says). The daemon shapes it
 * (kerning, ligatures, combining marks, right-to-left runs), and refuses
 * invalid UTF-8 (RD_REFUSED_VALUE, the error naming the byte offset), a
 * font id not open (RD_REFUSED_STATE). -EINVAL (nothing queued): a NULL
 * style, a NULL utf8 with len > 0, len over RD_MAX_TEXT, font 0, a size
 * not > 0, x, y, size or an m[i] not finite, an enum out of range, a
 * language of more than 7 bytes. The bytes go as they are; what else the
 * daemon refuses is said at struct rd_text_style.
 */
RD_EXPORT int rd_text(struct rd_conn *conn, double x, double y, const char *utf8, size_t len,
		      const struct rd_text_style *style);

/*
 * What rd_text() with the same arguments would draw, in layer pixels
 * after the matrix: the pen's advance from the line's start to its end,
 * the box of its ink (ink_x0 > ink_x1 when there is none), the font's
 * ascent, descent and line gap at size (before the matrix; the next
 * line's baseline is ascent + descent + line_gap below), the glyph count.
 */
struct rd_text_extents {
	double advance_x, advance_y;
	double ink_x0, ink_y0, ink_x1, ink_y1;
	double ascent, descent, line_gap;
	uint32_t glyphs;
};

/*
 * Measure text as rd_text() would draw it, into *out, drawing nothing.
 * Blocks until the answer has arrived (a round trip, like rd_stats()), so
 * a client can lay out before drawing. 0; -EINVAL as rd_text() (and a
 * NULL out), nothing queued; the refusal's errno as rd_sync() gives it
 * (-EINVAL for invalid UTF-8, -EBADFD for a font not open, -E2BIG past
 * RD_MAX_TEXT_SIZE, -EOPNOTSUPP from a daemon without RD_CAPS_TEXT), with
 * the request number, code and the daemon's words (the offset of bad
 * UTF-8) in *err when err is not NULL, and not again by rd_sync(); or a
 * fatal error (-EPROTO for an answer that names another request). *out is
 * all 0 on every error, and err->request 0 on every error but a refusal.
 */
RD_EXPORT int rd_text_measure(struct rd_conn *conn, double x, double y, const char *utf8,
			      size_t len, const struct rd_text_style *style,
			      struct rd_text_extents *out, struct rd_error *err);

#ifdef __cplusplus
}
#endif

#endif
