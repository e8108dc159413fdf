// SPDX-License-Identifier: MIT
/*
 * rasterctl: draw on a rasterd display from the command line or from a
 * scene file, draw PNG files and texture meshes with them, show the
 * display's properties, save a snapshot as PNG, blank the display and set
 * its brightness, print the panel's events, open fonts, draw and measure
 * text.
 */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "color.h"
#include "pngin.h"
#include "pngout.h"
#include "rasterd.h"
#include "scene.h"
#include "upload.h"
#include "watch.h"
#include "words.h"

/* How long a snapshot waits for the frames presented before it. */
#define PRESENT_WAIT_MS 2000

/* Where requests came from, to name them when the daemon refuses one. */
struct origin {
	uint32_t first, last;	/* the command's requests */
	const char *file;	/* NULL: the command line */
	unsigned line;		/* or the argument's position */
};

struct ctl {
	const char *socket;	/* NULL: the library's default */
	struct rd_conn *conn;
	struct origin *origins;
	size_t norigins, cap;
	bool drawn;		/* drawing not yet presented */
	uint32_t font;		/* the font text uses without font=, 0 before the first */
	int64_t frame;		/* last frame presented, 0 if none */
	int status;		/* exit status */
};

static void usage(FILE *f)
{
	fputs("usage: rasterctl [--socket PATH] COMMAND [ARGS] [COMMAND [ARGS]] ...\n"
	      "       rasterctl --help | --version | --list-words [KIND]\n"
	      "\n"
	      "Commands (several may follow each other; drawing left unpresented at\n"
	      "the end is presented):\n"
	      "  info                      show the display, the daemon's limits and the\n"
	      "                            memory the layer's buffers hold\n"
	      "  clear COLOR               fill the layer (or the clip) with COLOR\n"
	      "  line X0 Y0 X1 Y1          draw a line\n"
	      "  poly X Y X Y ...          fill a polygon\n"
	      "  rect X Y W H              fill a rectangle\n"
	      "  present                   show what has been drawn\n"
	      "  run FILE                  run a scene file ('-': standard input)\n"
	      "  snapshot OUT.png [X Y W H]\n"
	      "                            save the composed display (or a part) as PNG\n"
	      "  mesh list|strip|fan X,Y[,Z][,COLOR][@U,V] ... [| INDEX ...]\n"
	      "                            draw a triangle mesh\n"
	      "  triangle X0 Y0 C0 X1 Y1 C1 X2 Y2 C2\n"
	      "                            draw a triangle shaded between corner colours\n"
	      "  tessellate X Y X Y ... [| X Y ...]\n"
	      "                            print a polygon's triangles, one per line\n"
	      "  image FILE.png X Y [W H] [--filter nearest|bilinear|trilinear]\n"
	      "                            draw a PNG file into the rectangle (default: its\n"
	      "                            own size at X Y; filter bilinear)\n"
	      "  blend src-over|src|add|multiply|screen|dst-out\n"
	      "                            how later drawing combines with the layer\n"
	      "  texture ID FILE.png       make texture ID (1 .. 4294967294) of a PNG file\n"
	      "  texture-use ID|none [FILTER [WRAP_U [WRAP_V]]]\n"
	      "                            texture meshes whose vertices have @U,V\n"
	      "                            (wraps clamp|repeat|mirror; bilinear clamp)\n"
	      "  texture-free ID           free texture ID\n"
	      "  stencil off | stencil FUNC REF [MASK] [fail=OP] [pass=OP] [wmask=N]\n"
	      "                            the stencil test of later drawing (FUNC never|\n"
	      "                            less|lequal|equal|greater|gequal|notequal|always;\n"
	      "                            OP keep|zero|replace|incr|decr|incr-wrap|\n"
	      "                            decr-wrap|invert; MASK, wmask 0xff, ops keep)\n"
	      "  clearstencil V            set the stencil inside the clip to V (0 .. 255)\n"
	      "  mask off|use|write OP|use write OP\n"
	      "                            clip later drawing by the mask, and/or write\n"
	      "                            its coverage into it (OP replace|intersect|\n"
	      "                            union|subtract)\n"
	      "  clearmask V               set the mask inside the clip to V (0 .. 255)\n"
	      "  colorwrite on|off         whether later drawing writes pixels\n"
	      "  accum load|accum|mult|add|return VALUE\n"
	      "                            glAccum on the accumulation buffer\n"
	      "  motion SAMPLES regular|jitter|stochastic [seed=N] [pivot=X,Y]\n"
	      "         [from=TX,TY,DEG,SCALE] [to=TX,TY,DEG,SCALE] X Y X Y ... [| X Y ...]\n"
	      "                            fill a polygon blurred by its motion\n"
	      "  flood X,Y [boundary=COLOR] [4|8] [tol=N]\n"
	      "                            flood fill from pixel X,Y with the colour\n"
	      "  freebuffers depth|stencil|mask|accum|all ...\n"
	      "                            free the layer's extra buffers\n"
	      "  blank, unblank            turn the display off, on again\n"
	      "  brightness PERCENT        the backlight's brightness, 0 .. 100\n"
	      "  events [COUNT]            print the panel's button and power events, a\n"
	      "                            line each, until COUNT of them (default: until\n"
	      "                            SIGINT or SIGTERM)\n",
	      f);
	fputs("  font ID PATH|--match PATTERN|--data FILE [--index N]\n"
	      "                            open font ID (1 .. 4294967294): a file the daemon\n"
	      "                            reads, what its fontconfig matches (\"DejaVu\n"
	      "                            Sans:bold\"), or a file rasterctl sends; N the\n"
	      "                            face of a collection. Later text uses it\n"
	      "  font-close ID             close font ID\n"
	      "  text X Y STRING [size=PX] [align=start|center|end|left|right]\n"
	      "       [baseline=alphabetic|top|middle|bottom] [direction=auto|ltr|rtl]\n"
	      "       [rotate=DEGREES] [font=ID] [fallback=ID] [hinting=none|light]\n"
	      "       [language=TAG]\n"
	      "                            draw a line of UTF-8 text in the colour, its\n"
	      "                            origin at X Y (size 16, start, alphabetic, auto,\n"
	      "                            upright, unhinted; rotate clockwise; the font\n"
	      "                            last opened, else the daemon's sans-serif)\n"
	      "  measure X Y STRING [OPTIONS as text]\n"
	      "                            print what text would cover, drawing nothing:\n"
	      "                            advance AX AY ink X0 Y0 X1 Y1 ascent A descent D\n"
	      "                            gap G glyphs N\n"
	      "  and every scene command: color, aa, stroke, fill-rule, clip, polyline,\n"
	      "  polygon, segments, polygons, layer, depth, cleardepth, method, sync\n"
	      "  (see SCENE.md).\n"
	      "\n"
	      "COLOR is #rgb, #rgba, #rrggbb, #rrggbbaa (alpha last), 0xRRGGBB,\n"
	      "0xAARRGGBB (alpha first) or a CSS colour name (steelblue, transparent;\n"
	      "gray, green, maroon, purple as CSS has them, not X11). The socket is\n"
	      "PATH, else $RASTERD_SOCKET, else " RD_DEFAULT_SOCKET ".\n"
	      "--list-words prints the words of KIND a line each (commands, colors,\n"
	      "aa, blend, ...; without KIND, the kinds), for the shell's completion.\n",
	      f);
}

/* 0, or 1 when connecting failed (reported). */
static int ctl_connect(struct ctl *ctl)
{
	int ret;

	if (ctl->conn)
		return 0;
	ret = rd_connect(ctl->socket, &ctl->conn);
	if (ret == 0)
		return 0;
	fprintf(stderr, "rasterctl: cannot connect to %s: %s\n",
		ctl->socket ? ctl->socket : "the daemon",
		ret == -EACCES	 ? "the daemon does not admit this user (see its --allow-uid, "
				   "--allow-gid)"
		: ret == -EUSERS ? "the daemon serves as many clients as it takes (--max-clients)"
				 : strerror(-ret));
	return 1;
}

/* Note that the requests from first to the last queued came from file:line. */
static int remember(struct ctl *ctl, uint32_t first, const char *file, unsigned line)
{
	struct origin *o;

	if (ctl->norigins == ctl->cap) {
		ctl->cap = ctl->cap ? ctl->cap * 2 : 64;
		o = realloc(ctl->origins, ctl->cap * sizeof(*o));
		if (!o)
			return -ENOMEM;
		ctl->origins = o;
	}
	ctl->origins[ctl->norigins++] = (struct origin){
		first, rd_last_request(ctl->conn), file, line
	};
	return 0;
}

static void report_refusal(struct ctl *ctl, const struct rd_error *e, int err)
{
	const struct origin *o = NULL;

	for (size_t i = 0; i < ctl->norigins; i++)
		if (ctl->origins[i].first <= e->request && e->request <= ctl->origins[i].last)
			o = &ctl->origins[i];
	if (o && o->file)
		fprintf(stderr, "%s:%u: ", o->file, o->line);
	else if (o)
		fprintf(stderr, "rasterctl: argument %u: ", o->line);
	else
		fprintf(stderr, "rasterctl: request %u: ", e->request);
	fprintf(stderr, "refused (%s): %s\n", strerror(-err), e->message);
	ctl->status = 1;
}

/*
 * A round trip's own refusal (tessellate, measure): reported at the scene
 * line (or argument) that asked for it, naming what, and carried on.
 */
static void report_answer_refusal(struct ctl *ctl, const char *file, unsigned line,
				  const char *what, int err, const struct rd_error *e)
{
	if (file)
		fprintf(stderr, "%s:%u: ", file, line);
	else
		fprintf(stderr, "rasterctl: argument %u: ", line);
	fprintf(stderr, "%s refused (%s): %s\n", what, strerror(-err), e->message);
	ctl->status = 1;
}

/* Round trip; report a refusal and carry on, return only fatal errors. */
static int ctl_sync(struct ctl *ctl)
{
	struct rd_error e;
	int ret = rd_sync(ctl->conn, &e);

	if (ret < 0 && e.request)
		report_refusal(ctl, &e, ret);
	/* every request so far is settled: their origins are not needed again */
	ctl->norigins = 0;
	return ret < 0 && e.request ? 0 : ret;
}

static int ctl_present(struct ctl *ctl)
{
	int64_t frame = rd_present(ctl->conn);

	if (frame < 0)
		return (int)frame;
	ctl->frame = frame;
	ctl->drawn = false;
	return 0;
}

static int exec_draw(struct ctl *ctl, const struct scene_cmd *c)
{
	struct rd_conn *conn = ctl->conn;
	const double *v = c->u.v;

	ctl->drawn = true;
	switch (c->op) {
	case SCENE_CLEAR:
		return rd_clear(conn, c->u.argb);
	case SCENE_LINE:
		return rd_line_d(conn, v[0], v[1], v[2], v[3]);
	case SCENE_POLYLINE:
		return rd_polyline_d(conn, c->pts, c->npts, c->u.closed);
	case SCENE_POLYGON:
		return rd_polygon_d(conn, c->pts, c->counts, c->ncontours);
	case SCENE_SEGMENTS:
		return rd_segments_d(conn, c->pts, c->npts / 2);
	case SCENE_POLYGONS:
		return rd_polygons_d(conn, c->pts, c->counts, c->ncontours);
	case SCENE_RECT:
		return rd_rect_d(conn, v[0], v[1], v[2], v[3]);
	case SCENE_MESH:
		return rd_mesh(conn, c->vertices, c->nvertices, c->indices, c->nindices,
			       c->u.mesh.topology, c->u.mesh.attrs);
	case SCENE_MOTION:
		return rd_motion(conn, c->pts, c->counts, c->ncontours, &c->u.motion);
	case SCENE_FLOOD:
		return rd_flood(conn, c->u.flood.x, c->u.flood.y, c->u.flood.mode,
				c->u.flood.connectivity, c->u.flood.boundary, c->u.flood.tolerance);
	case SCENE_ACCUM:
		return rd_accum(conn, c->u.accum.op, c->u.accum.value);
	default:
		return rd_layer(conn, c->u.layer.x, c->u.layer.y, c->u.layer.w,
				c->u.layer.h, c->u.layer.z, c->u.layer.visible);
	}
}

/* The stencil, mask and colour-write state and their clears; else a draw. */
static int exec_buffers(struct ctl *ctl, const struct scene_cmd *c)
{
	struct rd_conn *conn = ctl->conn;

	switch (c->op) {
	case SCENE_STENCIL:
		return rd_set_stencil(conn, c->u.stencil.enable, c->u.stencil.func,
				      c->u.stencil.ref, c->u.stencil.mask, c->u.stencil.op_fail,
				      c->u.stencil.op_pass, c->u.stencil.write_mask);
	case SCENE_CLEAR_STENCIL:
		return rd_clear_stencil(conn, c->u.clear);
	case SCENE_MASK:
		return rd_set_mask(conn, c->u.mask.use, c->u.mask.write, c->u.mask.op);
	case SCENE_CLEAR_MASK:
		return rd_clear_mask(conn, c->u.clear);
	case SCENE_COLOR_WRITE:
		return rd_set_color_write(conn, c->u.color_write);
	default:
		return exec_draw(ctl, c);
	}
}

static int exec_state(struct ctl *ctl, const struct scene_cmd *c)
{
	struct rd_conn *conn = ctl->conn;

	switch (c->op) {
	case SCENE_COLOR:
		return rd_set_color(conn, c->u.argb);
	case SCENE_AA:
		return rd_set_aa(conn, c->u.aa.mode, c->u.aa.seed);
	case SCENE_STROKE:
		return rd_set_stroke(conn, c->u.stroke.width, c->u.stroke.cap,
				     c->u.stroke.join, c->u.stroke.miter_limit);
	case SCENE_FILL_RULE:
		return rd_set_fill_rule(conn, c->u.rule);
	case SCENE_CLIP:
		return rd_set_clip(conn, c->u.clip.x, c->u.clip.y, c->u.clip.w, c->u.clip.h);
	case SCENE_CLIP_RESET:
		return rd_reset_clip(conn);
	case SCENE_DEPTH:
		return rd_set_depth(conn, c->u.depth.enable, c->u.depth.func, c->u.depth.write);
	case SCENE_CLEAR_DEPTH:
		return rd_clear_depth(conn, c->u.z);
	case SCENE_FREE_BUFFERS:
		return rd_free_buffers(conn, c->u.buffers);
	case SCENE_METHOD:
		return rd_set_fill_method(conn, c->u.method);
	case SCENE_BLEND:
		return rd_set_blend(conn, c->u.blend);
	case SCENE_TEXTURE_USE:
		return rd_set_texture(conn, c->u.texture.id, c->u.texture.filter,
				      c->u.texture.wrap_u, c->u.texture.wrap_v);
	case SCENE_TEXTURE_FREE:
		return rd_free_texture(conn, c->u.texture.id);
	case SCENE_PRESENT:
		return ctl_present(ctl);
	case SCENE_BLANK:
		return rd_blank(conn, c->u.blank);
	case SCENE_BRIGHTNESS:
		return rd_set_brightness(conn, c->u.percent);
	case SCENE_FONT_CLOSE:
		return rd_font_close(conn, c->u.font.id);
	default:
		return exec_buffers(ctl, c);
	}
}

/* A double as the shortest of %.15g, %.16g, %.17g that reads back as it. */
static void print_double(double d, char sep)
{
	char s[32];

	for (int prec = 15; prec <= 17; prec++) {
		snprintf(s, sizeof(s), "%.*g", prec, d);
		if (strtod(s, NULL) == d)
			break;
	}
	printf("%s%c", s, sep);
}

/*
 * Print the triangles of a polygon, one per line: ax ay bx by cx cy. A
 * refusal is reported like any other, at once: 0, or a fatal error.
 */
static int ctl_tessellate(struct ctl *ctl, const struct scene_cmd *c, const char *file,
			  unsigned line)
{
	struct rd_triangle *t;
	struct rd_error e;
	uint32_t n;
	int ret = rd_tessellate(ctl->conn, c->pts, c->counts, c->ncontours, &t, &n, &e);

	if (ret < 0 && e.request) {
		report_answer_refusal(ctl, file, line, "tessellate", ret, &e);
		return 0;
	}
	for (uint32_t i = 0; ret == 0 && i < n; i++) {
		const double v[6] = {t[i].a.x, t[i].a.y, t[i].b.x, t[i].b.y, t[i].c.x, t[i].c.y};

		for (int k = 0; k < 6; k++)
			print_double(v[k], k < 5 ? ' ' : '\n');
	}
	free(t);
	return ret;
}

/*
 * Read the PNG file a command names into img (nothing when it names none):
 * 0, or 1 when it cannot be read (reported, naming the file).
 */
static int read_png(const struct scene_cmd *c, const char *file, unsigned line,
		    struct pngin_image *img)
{
	char why[PNGIN_WHY_MAX];
	int ret;

	*img = (struct pngin_image){0};
	if (!c->file)
		return 0;
	ret = pngin_read_file(c->file, img, why);
	if (ret == 0)
		return 0;
	if (file)
		fprintf(stderr, "%s:%u: ", file, line);
	else
		fputs("rasterctl: ", stderr);
	fprintf(stderr, "%s: %s%s\n", c->file, ret == -EINVAL ? "not a valid PNG: " : "", why);
	return 1;
}

/* Make a texture of img; for `image`, draw it and free it. 0 or a negative errno. */
static int exec_texture(struct ctl *ctl, const struct scene_cmd *c,
			const struct pngin_image *img)
{
	uint32_t id = c->op == SCENE_IMAGE ? SCENE_IMAGE_TEXTURE : c->u.texture.id;
	int ret = upload_texture(ctl->conn, id, img);

	if (ret < 0 || c->op == SCENE_TEXTURE)
		return ret;
	ctl->drawn = true;
	ret = rd_image(ctl->conn, id, c->u.image.x, c->u.image.y,
		       c->u.image.sized ? c->u.image.w : img->w,
		       c->u.image.sized ? c->u.image.h : img->h, c->u.image.filter);
	return ret < 0 ? ret : rd_free_texture(ctl->conn, id);
}

/* Where a complaint about a command comes from: FILE:LINE, else rasterctl. */
static void complain_at(const char *file, unsigned line)
{
	if (file)
		fprintf(stderr, "%s:%u: ", file, line);
	else
		fputs("rasterctl: ", stderr);
}

/*
 * The bytes of a font file for --data, in *bytes (malloc'd) and *len: 0,
 * or 1 when it cannot be read or is no regular file of 1 ..
 * RD_MAX_FONT_BYTES bytes (reported).
 */
static int read_font(const char *path, const char *file, unsigned line, void **bytes,
		     size_t *len)
{
	int fd = open(path, O_RDONLY | O_CLOEXEC);
	struct stat st;
	const char *why = NULL;
	ssize_t n = 0;
	size_t done = 0;

	*bytes = NULL;
	if (fd < 0 || fstat(fd, &st) < 0)
		why = strerror(errno);
	else if (!S_ISREG(st.st_mode))
		why = "not a regular file";
	else if (st.st_size == 0 || (uint64_t)st.st_size > RD_MAX_FONT_BYTES)
		why = "a font file is 1 byte .. 64 MiB";
	else if (!(*bytes = malloc((size_t)st.st_size)))
		why = strerror(ENOMEM);
	while (!why && done < (size_t)st.st_size &&
	       (n = read(fd, (uint8_t *)*bytes + done, (size_t)st.st_size - done)) > 0)
		done += (size_t)n;
	if (!why && done < (size_t)st.st_size)
		why = n < 0 ? strerror(errno) : "the file shrank while read";
	if (fd >= 0)
		close(fd);
	*len = done;
	if (!why)
		return 0;
	complain_at(file, line);
	fprintf(stderr, "%s: %s\n", path, why);
	free(*bytes);
	*bytes = NULL;
	return 1;
}

/*
 * font: a path made absolute (the daemon's working directory is not
 * ours), a pattern, or a file's bytes. 0, 1 (reported) or a fatal error.
 */
static int exec_font(struct ctl *ctl, const struct scene_cmd *c, const char *file,
		     unsigned line)
{
	char abs[PATH_MAX];
	const char *path = c->text;
	void *bytes;
	size_t len;
	int ret;

	if (c->u.font.kind == SCENE_FONT_MATCH) {
		ret = rd_font_match(ctl->conn, c->u.font.id, c->text);
	} else if (c->u.font.kind == SCENE_FONT_DATA) {
		if (read_font(c->text, file, line, &bytes, &len))
			return 1;
		ret = rd_font_data(ctl->conn, c->u.font.id, bytes, len, c->u.font.index);
		free(bytes);
	} else {
		if (path[0] != '/' && !(path = realpath(c->text, abs))) {
			complain_at(file, line);
			fprintf(stderr, "%s: %s\n", c->text, strerror(errno));
			return 1;
		}
		ret = rd_font_open(ctl->conn, c->u.font.id, path, c->u.font.index);
	}
	if (ret == -EINVAL) {
		complain_at(file, line);
		fprintf(stderr, "%s: a font's path is at most %u bytes\n", path, RD_MAX_FONT_NAME);
		return 1;
	}
	if (ret == 0)
		ctl->font = c->u.font.id;
	return ret;
}

/* The extents as `measure` prints them, a line. */
static void print_extents(const struct rd_text_extents *e)
{
	fputs("advance ", stdout);
	print_double(e->advance_x, ' ');
	print_double(e->advance_y, ' ');
	fputs("ink ", stdout);
	print_double(e->ink_x0, ' ');
	print_double(e->ink_y0, ' ');
	print_double(e->ink_x1, ' ');
	print_double(e->ink_y1, ' ');
	fputs("ascent ", stdout);
	print_double(e->ascent, ' ');
	fputs("descent ", stdout);
	print_double(e->descent, ' ');
	fputs("gap ", stdout);
	print_double(e->line_gap, ' ');
	printf("glyphs %u\n", e->glyphs);
	fflush(stdout);
}

/*
 * text and measure, in the font last opened unless font= says; before any
 * font, the daemon's match for SCENE_DEFAULT_PATTERN, opened once. A
 * refused measure is reported at once, as tessellate is.
 */
static int exec_text(struct ctl *ctl, const struct scene_cmd *c, const char *file,
		     unsigned line)
{
	struct rd_text_style s = c->u.text.style;
	struct rd_text_extents e;
	struct rd_error err;
	int ret = 0;

	s.language = c->u.text.language[0] ? c->u.text.language : NULL;
	if (!s.font && !ctl->font) {
		ret = rd_font_match(ctl->conn, SCENE_DEFAULT_FONT, SCENE_DEFAULT_PATTERN);
		ctl->font = SCENE_DEFAULT_FONT;
	}
	if (!s.font)
		s.font = ctl->font;
	if (ret < 0)
		return ret;
	if (c->op == SCENE_TEXT) {
		ctl->drawn = true;
		return rd_text(ctl->conn, c->u.text.x, c->u.text.y, c->text, c->text_len, &s);
	}
	ret = rd_text_measure(ctl->conn, c->u.text.x, c->u.text.y, c->text, c->text_len, &s, &e,
			      &err);
	if (ret < 0 && err.request) {
		report_answer_refusal(ctl, file, line, "measure", ret, &err);
		return 0;
	}
	if (ret == 0)
		print_extents(&e);
	return ret;
}

/*
 * Carry out one command: 0, 1 (reported: the run stops) or a fatal error.
 * A PNG it names is read before anything is sent.
 */
static int exec_cmd(struct ctl *ctl, const struct scene_cmd *c, const char *file,
		    unsigned line)
{
	struct pngin_image img;
	uint32_t first;
	int ret = read_png(c, file, line, &img);

	if (ret == 0)
		ret = ctl_connect(ctl);
	if (ret) {
		free(img.px);
		return ret;
	}
	first = rd_last_request(ctl->conn) + 1;
	if (c->op == SCENE_SYNC)
		ret = ctl_sync(ctl);
	else if (c->op == SCENE_TESSELLATE)
		ret = ctl_tessellate(ctl, c, file, line);
	else if (c->op == SCENE_FONT)
		ret = exec_font(ctl, c, file, line);
	else if (c->op == SCENE_TEXT || c->op == SCENE_MEASURE)
		ret = exec_text(ctl, c, file, line);
	else if (c->file)
		ret = exec_texture(ctl, c, &img);
	else
		ret = exec_state(ctl, c);
	free(img.px);
	if (ret == -E2BIG) {
		fprintf(stderr, "%s:%u: too big for one request\n", file ? file : "argument", line);
		ctl->status = 1;
		return 0;
	}
	if (ret)
		return ret;
	return remember(ctl, first, file, line);
}

static int run_stream(struct ctl *ctl, FILE *f, const char *name)
{
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;
	char *line = NULL;
	size_t cap = 0;
	unsigned lineno = 0;
	int ret = 0;

	while (ret == 0 && getline(&line, &cap, f) >= 0) {
		lineno++;
		ret = scene_parse_line(line, &cmd, why);
		if (ret == -EINVAL)
			fprintf(stderr, "%s:%u: %s\n", name, lineno, why);
		if (ret <= 0)
			continue;
		ret = exec_cmd(ctl, &cmd, name, lineno);
		scene_cmd_finish(&cmd);
	}
	free(line);
	return ret == -EINVAL ? 1 : ret;
}

/* 0, 1 for a command that failed (reported), or a negative errno. */
static int run_file(struct ctl *ctl, const char *path)
{
	FILE *f = strcmp(path, "-") ? fopen(path, "r") : stdin;
	int ret;

	if (!f) {
		fprintf(stderr, "rasterctl: %s: %s\n", path, strerror(errno));
		return 1;
	}
	ret = run_stream(ctl, f, f == stdin ? "<stdin>" : path);
	if (f != stdin)
		fclose(f);
	return ret;
}

static const char *format_name(uint32_t format)
{
	static const char *const names[] = {
		[RD_FORMAT_XRGB8888] = "XRGB8888", [RD_FORMAT_ARGB8888] = "ARGB8888",
		[RD_FORMAT_RGB565] = "RGB565", [RD_FORMAT_RGB888] = "RGB888",
		[RD_FORMAT_XBGR8888] = "XBGR8888", [RD_FORMAT_BGR565] = "BGR565",
	};

	if (format < sizeof(names) / sizeof(names[0]) && names[format])
		return names[format];
	return "unknown";
}

static void print_caps(uint32_t caps)
{
	static const char *const names[] = {"layers",  "snapshot", "mesh",  "tessellate",
					    "texture", "blend",	   "buffers", "panel",
					    "text",    "server-info"};
	uint32_t known = (1u << (sizeof(names) / sizeof(names[0]))) - 1;

	fputs("caps     ", stdout);
	for (unsigned b = 0; b < sizeof(names) / sizeof(names[0]); b++)
		if (caps & 1u << b)
			printf(" %s", names[b]);
	if (caps & ~known)
		printf(" 0x%x", caps & ~known);
	putchar('\n');
}

/* The layer's memory by kind, as the daemon counts it: 0, or a fatal error. */
static int show_stats(struct ctl *ctl)
{
	struct rd_stats s;
	int ret = rd_stats(ctl->conn, &s);

	if (ret < 0 && ret != -ECONNRESET && ret != -EPROTO) {
		fprintf(stderr, "rasterctl: info: stats refused: %s\n", strerror(-ret));
		ctl->status = 1;
		return 0;
	}
	if (ret < 0)
		return ret;
	printf("layer     %ux%u, %u textures\n", s.width, s.height, s.textures);
	printf("memory    pixels %llu bytes\n", (unsigned long long)s.pixels);
	printf("memory    depth %llu bytes\n", (unsigned long long)s.depth);
	printf("memory    stencil %llu bytes\n", (unsigned long long)s.stencil);
	printf("memory    mask %llu bytes\n", (unsigned long long)s.mask);
	printf("memory    accum %llu bytes\n", (unsigned long long)s.accum);
	printf("memory    textures %llu bytes\n", (unsigned long long)s.texture_bytes);
	printf("memory    total %llu of %llu bytes\n", (unsigned long long)s.total,
	       (unsigned long long)s.limit);
	return 0;
}

/*
 * The daemon's version and backends, from a daemon with server-info (else
 * a line that says it cannot tell): 0, or a fatal error.
 */
static int show_server(struct ctl *ctl)
{
	struct rd_server_info s;
	int ret = rd_server_info(ctl->conn, &s);

	if (ret == -EOPNOTSUPP) {
		puts("daemon    version unknown (an older daemon, without server-info)");
		return 0;
	}
	if (ret < 0 && ret != -ECONNRESET && ret != -EPROTO) {
		fprintf(stderr, "rasterctl: info: server info refused: %s\n", strerror(-ret));
		ctl->status = 1;
		return 0;
	}
	if (ret < 0)
		return ret;
	printf("daemon    rasterd %s\n", s.version);
	printf("backend   %s\n", s.backend);
	printf("backends  %s\n", s.backends);
	return 0;
}

static int show_info(struct ctl *ctl)
{
	const struct rd_info *i;
	int ret = ctl_connect(ctl);

	if (ret)
		return ret;
	i = rd_info(ctl->conn);
	printf("display   %ux%u %s\n", i->width, i->height, format_name(i->format));
	printf("protocol  %u\n", i->version);
	print_caps(i->caps);
	printf("limits    %u bytes per message, %u points, %u contours,\n"
	       "          %u clients, %u bytes per client\n", i->max_message,
	       i->max_points, i->max_contours, i->max_clients, i->max_client_memory);
	ret = show_server(ctl);
	if (ret == 0 && i->caps & RD_CAPS_BUFFERS)
		ret = show_stats(ctl);
	return ret;
}

/* The rectangle of a snapshot; w == 0: the whole display. */
struct area {
	int32_t x, y;
	uint32_t w, h;
};

/* Present pending drawing and wait for it, so the snapshot shows it. */
static int settle(struct ctl *ctl)
{
	int ret = 0;

	if (ctl->drawn)
		ret = ctl_present(ctl);
	/* a display that stalls must not stall rasterctl */
	if (ret == 0 && ctl->frame)
		ret = rd_wait_presented(ctl->conn, (uint32_t)ctl->frame, PRESENT_WAIT_MS);
	return ret == -ETIMEDOUT ? 0 : ret;
}

static int save_snapshot(struct ctl *ctl, const char *path, struct area a)
{
	const struct rd_info *i;
	uint32_t *px;
	int ret = ctl_connect(ctl);

	if (ret)
		return ret;
	ret = settle(ctl);
	if (ret < 0)
		return ret;
	i = rd_info(ctl->conn);
	if (!a.w)
		a = (struct area){ 0, 0, i->width, i->height };
	/* The daemon copies a snapshot within the client's memory: ask no more. */
	if ((uint64_t)a.w * a.h * sizeof(*px) > i->max_client_memory) {
		fprintf(stderr, "rasterctl: snapshot %s: %ux%u px is more than the daemon's %u MiB "
			"per client\n", path, a.w, a.h, i->max_client_memory >> 20);
		return 1;
	}
	px = malloc((size_t)a.w * a.h * sizeof(*px));
	if (!px)
		return -ENOMEM;
	ret = rd_snapshot(ctl->conn, a.x, a.y, a.w, a.h, px);
	if (ret == 0)
		ret = pngout_write(path, px, a.w, a.h);
	free(px);
	if (ret < 0)
		fprintf(stderr, "rasterctl: snapshot %s: %s\n", path, strerror(-ret));
	return ret < 0 ? 1 : 0;
}

/* snapshot OUT.png [X Y W H]; the rectangle is read as a clip's would be. */
static int run_snapshot(struct ctl *ctl, char **argv, int n)
{
	const char *words[5] = { "clip" };
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;

	if (n == 2)
		return save_snapshot(ctl, argv[1], (struct area){ 0 });
	if (n != 6) {
		fputs("rasterctl: snapshot takes OUT.png [X Y W H]\n", stderr);
		return 1;
	}
	memcpy(words + 1, argv + 2, 4 * sizeof(*words));
	if (scene_parse_words(words, 5, &cmd, why) < 0 || !cmd.u.clip.w || !cmd.u.clip.h) {
		fputs("rasterctl: snapshot: X Y W H must be integers, W and H > 0\n", stderr);
		return 1;
	}
	return save_snapshot(ctl, argv[1], (struct area){ cmd.u.clip.x, cmd.u.clip.y,
							 cmd.u.clip.w, cmd.u.clip.h });
}

/* The commands of the command line that are no scene commands. */
static const char *const own_commands[] = {"info", "run", "snapshot", "events"};
#define NOWN (sizeof(own_commands) / sizeof(own_commands[0]))

static bool is_command(const char *w)
{
	for (size_t i = 0; i < NOWN; i++)
		if (!strcmp(w, own_commands[i]))
			return true;
	return scene_is_command(w);
}

/*
 * --list-words [KIND]: the words of a kind, a line each, from the tables
 * the parsers match against (commands, colors, a scene word list); the
 * kinds without KIND. The exit status.
 */
static int list_words(const char *kind)
{
	const struct words *l = kind ? words_by_kind(kind) : NULL;
	const char *name;
	uint32_t argb;

	if (!kind) {
		puts("commands\ncolors");
		for (unsigned k = 0; k < WORDS_COUNT; k++)
			puts(words_get((enum words_kind)k)->kind);
	} else if (!strcmp(kind, "commands")) {
		for (size_t i = 0; i < NOWN; i++)
			puts(own_commands[i]);
		for (size_t i = 0; (name = scene_command_name(i)); i++)
			puts(name);
	} else if (!strcmp(kind, "colors")) {
		for (size_t i = 0; (name = color_name(i, &argb)); i++)
			puts(name);
	} else if (l) {
		for (unsigned i = 0; i < l->n; i++)
			puts(l->names[i]);
	} else {
		fprintf(stderr, "rasterctl: --list-words: unknown kind '%s' (valid: commands colors",
			kind);
		for (unsigned k = 0; k < WORDS_COUNT; k++)
			fprintf(stderr, " %s", words_get((enum words_kind)k)->kind);
		fputs(")\n", stderr);
		return 2;
	}
	return 0;
}

/*
 * The options before the first command: where the commands start, or -1
 * when the run ends here with the exit status in *status.
 */
static int parse_options(struct ctl *ctl, int argc, char **argv, int *status)
{
	int i = 1;

	*status = 0;
	for (; i < argc && argv[i][0] == '-'; i++) {
		const char *a = argv[i];

		if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
			usage(stdout);
			return -1;
		}
		if (!strcmp(a, "--version") || !strcmp(a, "-V")) {
			puts("rasterctl " RASTERCTL_VERSION);
			return -1;
		}
		if (!strcmp(a, "--list-words")) {
			*status = list_words(i + 1 < argc ? argv[i + 1] : NULL);
			return -1;
		}
		if (!strcmp(a, "--socket") && i + 1 < argc) {
			ctl->socket = argv[++i];
		} else if (!strncmp(a, "--socket=", 9)) {
			ctl->socket = a + 9;
		} else if (!strcmp(a, "--")) {
			return i + 1;
		} else {
			fprintf(stderr, "rasterctl: %s '%s'\n",
				strcmp(a, "--socket") ? "unknown option" : "a path must follow", a);
			usage(stderr);
			*status = 2;
			return -1;
		}
	}
	return i;
}

/* A positive decimal integer, all of s. */
static bool parse_count(const char *s, uint64_t *out)
{
	unsigned long long v;
	char *end;

	if (*s < '1' || *s > '9')
		return false;
	errno = 0;
	v = strtoull(s, &end, 10);
	*out = v;
	return !*end && !errno;
}

/* events [COUNT]: what is drawn is presented first, so that its frame is not held back. */
static int run_events(struct ctl *ctl, char **argv, int n)
{
	uint64_t count = 0;
	int ret;

	if (n > 2 || (n == 2 && !parse_count(argv[1], &count))) {
		fprintf(stderr, "rasterctl: events takes [COUNT], a positive integer: '%s'\n",
			n > 2 ? argv[2] : n > 1 ? argv[1] : "");
		return 1;
	}
	ret = ctl_connect(ctl);
	if (ret == 0 && ctl->drawn)
		ret = ctl_present(ctl);
	return ret ? ret : watch_events(ctl->conn, count);
}

static int run_run(struct ctl *ctl, char **argv, int n)
{
	if (n != 2) {
		fputs("rasterctl: run takes one FILE\n", stderr);
		return 1;
	}
	return run_file(ctl, argv[1]);
}

/* Run the command in argv[0 .. n-1] found at argument position pos. */
static int run_command(struct ctl *ctl, char **argv, int n, unsigned pos)
{
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;
	int ret;

	if (!strcmp(argv[0], "info") && n > 1) {
		fputs("rasterctl: info takes no argument\n", stderr);
		return 1;
	}
	if (!strcmp(argv[0], "info"))
		return show_info(ctl);
	if (!strcmp(argv[0], "run"))
		return run_run(ctl, argv, n);
	if (!strcmp(argv[0], "snapshot"))
		return run_snapshot(ctl, argv, n);
	if (!strcmp(argv[0], "events"))
		return run_events(ctl, argv, n);
	ret = scene_parse_words((const char *const *)argv, (size_t)n, &cmd, why);
	if (ret == -EINVAL) {
		fprintf(stderr, "rasterctl: %s: %s\n", argv[0], why);
		return 1;
	}
	if (ret < 0)
		return ret;
	ret = exec_cmd(ctl, &cmd, NULL, pos);
	scene_cmd_finish(&cmd);
	return ret;
}

/*
 * Present what is left (unless a command failed), collect refusals of what
 * was sent, disconnect: the exit status.
 */
static int finish(struct ctl *ctl, int ret)
{
	if (ctl->conn && ret == 0 && ctl->drawn)
		ret = ctl_present(ctl);
	if (ctl->conn && ret >= 0) {
		ctl->status |= ret;
		ret = ctl_sync(ctl);
	}
	if (ret < 0)
		fprintf(stderr, "rasterctl: %s\n", strerror(-ret));
	rd_disconnect(ctl->conn);
	free(ctl->origins);
	return ret ? 1 : ctl->status;
}

int main(int argc, char **argv)
{
	struct ctl ctl = { 0 };
	int ret, i = parse_options(&ctl, argc, argv, &ret), j;

	if (i < 0)
		return ret;
	if (i >= argc || !is_command(argv[i])) {
		if (i < argc)
			fprintf(stderr, "rasterctl: unknown command '%s'\n", argv[i]);
		usage(stderr);
		return 2;
	}
	for (; ret == 0 && i < argc; i = j) {
		for (j = i + 1; j < argc && (!is_command(argv[j]) ||
					    scene_is_argument((const char *const *)argv + i,
							      (size_t)(j - i)));
		     j++)
			;
		ret = run_command(&ctl, argv + i, j - i, (unsigned)i);
	}
	return finish(&ctl, ret);
}
