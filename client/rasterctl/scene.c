// SPDX-License-Identifier: MIT
/*
 * The scene text format's parser (see scene.h and client/rasterctl/SCENE.md): words
 * of a command to a struct scene_cmd, and a line to words.
 */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "color.h"
#include "proto.h"
#include "scene.h"
#include "words.h"

typedef int (*parse_fn)(const char *const *args, size_t n, struct scene_cmd *cmd,
			char *why);

static bool parse_float(const char *s, float *out)
{
	char *end;

	*out = strtof(s, &end);
	return *s && !*end && isfinite(*out);
}

/* A coordinate: the double nearest to what is written, not the float. */
static bool parse_coord(const char *s, double *out)
{
	char *end;

	*out = strtod(s, &end);
	return *s && !*end && isfinite(*out);
}

/* Decimal, or hexadecimal after 0x: a leading zero does not mean octal. */
static bool parse_long(const char *s, long long lo, long long hi, long long *out)
{
	bool hex = s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
	char *end;

	errno = 0;
	*out = strtoll(s, &end, hex ? 16 : 10);
	return *s && !*end && !errno && *out >= lo && *out <= hi;
}

static bool parse_i32(const char *s, int32_t *out)
{
	long long v;

	if (!parse_long(s, INT32_MIN, INT32_MAX, &v))
		return false;
	*out = (int32_t)v;
	return true;
}

static bool parse_u32(const char *s, uint32_t *out)
{
	long long v;

	if (!parse_long(s, 0, UINT32_MAX, &v))
		return false;
	*out = (uint32_t)v;
	return true;
}

/* Word s of list k as its index: true, or false when it is none of them. */
static bool parse_name(const char *s, enum words_kind k, unsigned *out)
{
	int i = words_find(k, s);

	if (i < 0)
		return false;
	*out = (unsigned)i;
	return true;
}

__attribute__((format(printf, 2, 3)))
static int problem(char *why, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(why, SCENE_WHY_MAX, fmt, ap);
	va_end(ap);
	return -EINVAL;
}

/* s is no word of list k (nor of also, more valid words): the problem, naming them all. */
static int unknown(char *why, enum words_kind k, const char *s, const char *also)
{
	return words_unknown(why, SCENE_WHY_MAX, k, s, also);
}

/* A COLOR word (color.h) as 0xAARRGGBB: 0, or the problem, naming the word (what: its role). */
static int parse_color(const char *s, uint32_t *out, const char *what, char *why)
{
	const char *wrong;

	if (color_parse(s, out, &wrong) == 0)
		return 0;
	return problem(why, "%s '%.40s': %s (accepted: " COLOR_ACCEPTED ")", what, s, wrong);
}

static int expect_args(size_t n, size_t lo, size_t hi, char *why)
{
	if (n >= lo && n <= hi)
		return 0;
	if (lo == hi)
		return problem(why, "expected %zu arguments, got %zu", lo, n);
	return problem(why, "expected %zu to %zu arguments, got %zu", lo, hi, n);
}

static int parse_coords(const char *const *args, size_t n, double *v, char *why)
{
	for (size_t i = 0; i < n; i++)
		if (!parse_coord(args[i], &v[i]))
			return problem(why, "not a finite number: '%.40s'", args[i]);
	return 0;
}

static int parse_color_cmd(const char *const *args, size_t n, struct scene_cmd *cmd,
			   char *why)
{
	if (expect_args(n, 1, 1, why))
		return -EINVAL;
	return parse_color(args[0], &cmd->u.argb, "colour", why);
}

static int parse_aa(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	unsigned mode;

	if (expect_args(n, 1, 2, why))
		return -EINVAL;
	if (!parse_name(args[0], WORDS_AA, &mode))
		return unknown(why, WORDS_AA, args[0], NULL);
	cmd->u.aa.mode = (enum rd_aa)mode;
	cmd->u.aa.seed = 0;
	if (n == 2 && !parse_u32(args[1], &cmd->u.aa.seed))
		return problem(why, "seed is not a 32-bit unsigned number: '%.40s'", args[1]);
	return 0;
}

static int parse_stroke(const char *const *args, size_t n, struct scene_cmd *cmd,
			char *why)
{
	unsigned cap = RD_CAP_BUTT, join = RD_JOIN_MITER;

	if (expect_args(n, 1, 4, why))
		return -EINVAL;
	if (!parse_float(args[0], &cmd->u.stroke.width))
		return problem(why, "width is not a finite number: '%.40s'", args[0]);
	if (n > 1 && !parse_name(args[1], WORDS_CAP, &cap))
		return unknown(why, WORDS_CAP, args[1], NULL);
	if (n > 2 && !parse_name(args[2], WORDS_JOIN, &join))
		return unknown(why, WORDS_JOIN, args[2], NULL);
	cmd->u.stroke.cap = (enum rd_cap)cap;
	cmd->u.stroke.join = (enum rd_join)join;
	cmd->u.stroke.miter_limit = 4;
	if (n > 3 && !parse_float(args[3], &cmd->u.stroke.miter_limit))
		return problem(why, "miter limit is not a finite number: '%.40s'", args[3]);
	return 0;
}

static int parse_fill_rule(const char *const *args, size_t n, struct scene_cmd *cmd,
			   char *why)
{
	unsigned rule;

	if (expect_args(n, 1, 1, why))
		return -EINVAL;
	if (!parse_name(args[0], WORDS_FILL_RULE, &rule))
		return unknown(why, WORDS_FILL_RULE, args[0], NULL);
	cmd->u.rule = (enum rd_fill_rule)rule;
	return 0;
}

static int parse_clip(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	if (n == 1 && !strcmp(args[0], "reset")) {
		cmd->op = SCENE_CLIP_RESET;
		return 0;
	}
	if (n == 1)
		return problem(why, "expected X Y W H or reset, got '%.40s'", args[0]);
	if (expect_args(n, 4, 4, why))
		return -EINVAL;
	if (!parse_i32(args[0], &cmd->u.clip.x) || !parse_i32(args[1], &cmd->u.clip.y))
		return problem(why, "clip position is not two 32-bit integers");
	if (!parse_u32(args[2], &cmd->u.clip.w) || !parse_u32(args[3], &cmd->u.clip.h))
		return problem(why, "clip size is not two 32-bit unsigned integers");
	return 0;
}

static int parse_four(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	if (expect_args(n, 4, 4, why))
		return -EINVAL;
	return parse_coords(args, 4, cmd->u.v, why);
}

/* Points from n words, appended to cmd->pts; n must be even and non-zero. */
static int parse_points(const char *const *args, size_t n, struct scene_cmd *cmd,
			char *why)
{
	struct rd_dpoint *p;

	if (n == 0 || n % 2)
		return problem(why, "points need an even, non-zero count of numbers");
	if (n / 2 > PROTO_MAX_POINTS - cmd->npts)
		return problem(why, "more than 65536 points");
	p = realloc(cmd->pts, (cmd->npts + n / 2) * sizeof(*p));
	if (!p)
		return -ENOMEM;
	cmd->pts = p;
	for (size_t i = 0; i < n; i += 2) {
		if (!parse_coord(args[i], &p[cmd->npts].x) ||
		    !parse_coord(args[i + 1], &p[cmd->npts].y))
			return problem(why, "not a finite number in '%.40s ...'", args[i]);
		cmd->npts++;
	}
	return 0;
}

static int parse_polyline(const char *const *args, size_t n, struct scene_cmd *cmd,
			  char *why)
{
	cmd->u.closed = n > 0 && !strcmp(args[0], "closed");
	if (cmd->u.closed)
		return parse_points(args + 1, n - 1, cmd, why);
	return parse_points(args, n, cmd, why);
}

static int add_contour(struct scene_cmd *cmd, uint32_t count)
{
	uint32_t *c = realloc(cmd->counts, (cmd->ncontours + 1) * sizeof(*c));

	if (!c)
		return -ENOMEM;
	cmd->counts = c;
	c[cmd->ncontours++] = count;
	return 0;
}

/* Contours separated by "|" words. */
static int parse_polygon(const char *const *args, size_t n, struct scene_cmd *cmd,
			 char *why)
{
	size_t start = 0;
	uint32_t before;
	int ret;

	for (size_t i = 0; i <= n; i++) {
		if (i < n && strcmp(args[i], "|"))
			continue;
		if (cmd->ncontours == PROTO_MAX_CONTOURS)
			return problem(why, "more than 4096 contours");
		before = cmd->npts;
		ret = parse_points(args + start, i - start, cmd, why);
		if (ret < 0)
			return ret;
		ret = add_contour(cmd, cmd->npts - before);
		if (ret < 0)
			return ret;
		start = i + 1;
	}
	return 0;
}

/* Segments: four numbers each, x0 y0 x1 y1; their ends become cmd->pts. */
static int parse_segments(const char *const *args, size_t n, struct scene_cmd *cmd,
			  char *why)
{
	if (n % 4)
		return problem(why, "segments need four numbers each (X0 Y0 X1 Y1)");
	return parse_points(args, n, cmd, why);
}

static int parse_layer(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	unsigned k = 0;

	if (expect_args(n, 5, 6, why))
		return -EINVAL;
	if (!parse_i32(args[0], &cmd->u.layer.x) || !parse_i32(args[1], &cmd->u.layer.y))
		return problem(why, "layer position is not two 32-bit integers");
	if (!parse_u32(args[2], &cmd->u.layer.w) || !parse_u32(args[3], &cmd->u.layer.h))
		return problem(why, "layer size is not two 32-bit unsigned integers");
	if (!parse_i32(args[4], &cmd->u.layer.z))
		return problem(why, "layer z is not a 32-bit integer: '%.40s'", args[4]);
	cmd->u.layer.visible = true;
	if (n == 6 && !parse_name(args[5], WORDS_VISIBILITY, &k))
		return unknown(why, WORDS_VISIBILITY, args[5], NULL);
	cmd->u.layer.visible = n < 6 || k == 0;
	return 0;
}

/* on|off [FUNC] [write|nowrite]: on alone is less, write. */
static int parse_depth(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	size_t i = 1;
	unsigned func = RD_DEPTH_LESS, on, write = 0;
	bool named = false;

	if (expect_args(n, 1, 3, why))
		return -EINVAL;
	if (!parse_name(args[0], WORDS_ON_OFF, &on))
		return unknown(why, WORDS_ON_OFF, args[0], NULL);
	cmd->u.depth.enable = on == 0;
	if (i < n && parse_name(args[i], WORDS_FUNC, &func)) {
		named = true;
		i++;
	}
	cmd->u.depth.func = (enum rd_depth_func)func;
	if (i < n && parse_name(args[i], WORDS_DEPTH_WRITE, &write))
		i++;
	cmd->u.depth.write = write == 0;
	if (i < n && (named || i > 1))
		return unknown(why, WORDS_DEPTH_WRITE, args[i], NULL);
	if (i < n)
		return unknown(why, WORDS_FUNC, args[i], "write nowrite");
	return 0;
}

static int parse_clear_depth(const char *const *args, size_t n, struct scene_cmd *cmd,
			     char *why)
{
	if (expect_args(n, 1, 1, why))
		return -EINVAL;
	if (!parse_float(args[0], &cmd->u.z))
		return problem(why, "depth is not a finite number: '%.40s'", args[0]);
	return 0;
}

/* One or more buffer names, each a RD_BUFFER_* bit. */
static int parse_free_buffers(const char *const *args, size_t n, struct scene_cmd *cmd,
			      char *why)
{
	unsigned b;

	if (n == 0)
		return unknown(why, WORDS_BUFFER, "", NULL);
	/* in RD_BUFFER_* bit order; "all" is every one */
	for (size_t i = 0; i < n; i++) {
		if (!parse_name(args[i], WORDS_BUFFER, &b))
			return unknown(why, WORDS_BUFFER, args[i], NULL);
		cmd->u.buffers |= b == 4 ? RD_BUFFER_ALL : 1u << b;
	}
	return 0;
}

static bool parse_u8(const char *s, uint8_t *out)
{
	long long v;

	if (!parse_long(s, 0, 255, &v))
		return false;
	*out = (uint8_t)v;
	return true;
}

/* The value after "key=" in word, or NULL when word does not start so. */
static const char *key_value(const char *word, const char *key)
{
	size_t len = strlen(key);

	return !strncmp(word, key, len) && word[len] == '=' ? word + len + 1 : NULL;
}

static int parse_stencil_op(const char *s, enum rd_stencil_op *op, char *why)
{
	unsigned k;

	if (!parse_name(s, WORDS_STENCIL_OP, &k))
		return unknown(why, WORDS_STENCIL_OP, s, NULL);
	*op = (enum rd_stencil_op)k;
	return 0;
}

/* fail=OP, pass=OP, wmask=N after a stencil's FUNC REF [MASK]. */
static int parse_stencil_option(const char *word, struct scene_cmd *cmd, char *why)
{
	const char *v;

	if ((v = key_value(word, "fail")))
		return parse_stencil_op(v, &cmd->u.stencil.op_fail, why);
	if ((v = key_value(word, "pass")))
		return parse_stencil_op(v, &cmd->u.stencil.op_pass, why);
	if ((v = key_value(word, "wmask"))) {
		if (!parse_u8(v, &cmd->u.stencil.write_mask))
			return problem(why, "wmask is not 0 .. 255: '%.40s'", v);
		return 0;
	}
	return problem(why, "expected fail=OP, pass=OP or wmask=N, got '%.40s'", word);
}

/* off | FUNC REF [MASK] [fail=OP] [pass=OP] [wmask=N]: mask and wmask 0xff, ops keep. */
static int parse_stencil(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	unsigned func;
	size_t i = 2;

	cmd->u.stencil.mask = 0xff;
	cmd->u.stencil.write_mask = 0xff;
	if (n && !strcmp(args[0], "off"))
		return expect_args(n, 1, 1, why);
	if (n == 0 || !parse_name(args[0], WORDS_FUNC, &func))
		return unknown(why, WORDS_FUNC, n ? args[0] : "", "off");
	cmd->u.stencil.enable = true;
	cmd->u.stencil.func = (enum rd_stencil_func)func;
	if (n < 2 || !parse_u8(args[1], &cmd->u.stencil.ref))
		return problem(why, "stencil reference is not 0 .. 255: '%.40s'",
			       n > 1 ? args[1] : "");
	if (n > 2 && !strchr(args[2], '=')) {
		if (!parse_u8(args[2], &cmd->u.stencil.mask))
			return problem(why, "stencil mask is not 0 .. 255: '%.40s'", args[2]);
		i = 3;
	}
	for (; i < n; i++)
		if (parse_stencil_option(args[i], cmd, why) < 0)
			return -EINVAL;
	return 0;
}

/* clearstencil V, clearmask V: 0 .. 255. */
static int parse_clear_value(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	if (expect_args(n, 1, 1, why))
		return -EINVAL;
	if (!parse_u8(args[0], &cmd->u.clear))
		return problem(why, "value is not 0 .. 255: '%.40s'", args[0]);
	return 0;
}

/* off | use | write OP | use write OP */
static int parse_mask(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	size_t i = 0;
	unsigned op;

	if (n == 1 && !strcmp(args[0], "off"))
		return 0;
	if (i < n && !strcmp(args[i], "use")) {
		cmd->u.mask.use = true;
		i++;
	}
	if (i == n && i)
		return 0;
	if (i == n || strcmp(args[i], "write"))
		return problem(why, "expected off, use, write OP or use write OP, got '%.40s'",
			       i < n ? args[i] : "");
	if (++i == n || !parse_name(args[i], WORDS_MASK_OP, &op))
		return unknown(why, WORDS_MASK_OP, i < n ? args[i] : "", NULL);
	if (i + 1 < n)
		return problem(why, "unexpected '%.40s' after the mask op", args[i + 1]);
	cmd->u.mask.write = true;
	cmd->u.mask.op = (enum rd_mask_op)op;
	return 0;
}

static int parse_color_write(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	unsigned on;

	if (expect_args(n, 1, 1, why))
		return -EINVAL;
	if (!parse_name(args[0], WORDS_ON_OFF, &on))
		return unknown(why, WORDS_ON_OFF, args[0], NULL);
	cmd->u.color_write = on == 0;
	return 0;
}

static int parse_accum(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	unsigned op;

	if (expect_args(n, 2, 2, why))
		return -EINVAL;
	if (!parse_name(args[0], WORDS_ACCUM, &op))
		return unknown(why, WORDS_ACCUM, args[0], NULL);
	cmd->u.accum.op = (enum rd_accum_op)op;
	if (!parse_float(args[1], &cmd->u.accum.value))
		return problem(why, "value is not a finite number: '%.40s'", args[1]);
	return 0;
}

/* n comma-separated numbers, exactly: 0, or -1. */
static int parse_tuple(const char *s, double *v, size_t n)
{
	char buf[160], *save, *t;
	size_t k = 0;

	if (strlen(s) >= sizeof(buf) || !*s || s[strlen(s) - 1] == ',' || strstr(s, ",,"))
		return -1;
	strcpy(buf, s);
	for (t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save))
		if (k == n || !parse_coord(t, &v[k++]))
			return -1;
	return k == n ? 0 : -1;
}

#define PI 3.14159265358979323846

/* TX,TY,ANGLE_DEG,SCALE */
static int parse_pose(const char *s, struct rd_pose *p, const char *key, char *why)
{
	double v[4];

	if (parse_tuple(s, v, 4) < 0)
		return problem(why, "%s= takes TX,TY,ANGLE_DEG,SCALE: '%.40s'", key, s);
	if (v[3] <= 0)
		return problem(why, "%s= scale must be > 0: '%.40s'", key, s);
	*p = (struct rd_pose){v[0], v[1], v[2] * (PI / 180), v[3]};
	return 0;
}

static int parse_motion_option(const char *word, struct rd_motion *m, char *why)
{
	double v[2];
	const char *s;

	if ((s = key_value(word, "seed"))) {
		if (!parse_u32(s, &m->seed))
			return problem(why, "seed is not a 32-bit unsigned number: '%.40s'", s);
		return 0;
	}
	if ((s = key_value(word, "pivot"))) {
		if (parse_tuple(s, v, 2) < 0)
			return problem(why, "pivot= takes X,Y: '%.40s'", s);
		m->pivot = (struct rd_dpoint){v[0], v[1]};
		return 0;
	}
	if ((s = key_value(word, "from")))
		return parse_pose(s, &m->from, "from", why);
	if ((s = key_value(word, "to")))
		return parse_pose(s, &m->to, "to", why);
	return problem(why, "expected seed=, pivot=, from= or to=, got '%.40s'", word);
}

/*
 * SAMPLES regular|jitter|stochastic [seed=N] [pivot=X,Y] [from=POSE] [to=POSE]
 * X Y X Y ... [| X Y ...]: pivot 0,0, poses 0,0,0,1 unless given.
 */
static int parse_motion(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	struct rd_motion *m = &cmd->u.motion;
	unsigned time;
	size_t i = 2;

	*m = (struct rd_motion){.from = {0, 0, 0, 1}, .to = {0, 0, 0, 1}};
	if (n < 2)
		return problem(why, "expected SAMPLES regular|jitter|stochastic [KEY=VALUE ...] POINTS");
	if (!parse_u32(args[0], &m->samples) || m->samples < 1 ||
	    m->samples > PROTO_MAX_TIME_SAMPLES)
		return problem(why, "samples must be 1 .. %u: '%.40s'", PROTO_MAX_TIME_SAMPLES,
			       args[0]);
	if (!parse_name(args[1], WORDS_TIME, &time))
		return unknown(why, WORDS_TIME, args[1], NULL);
	m->time = (enum rd_time)time;
	for (; i < n && strchr(args[i], '='); i++)
		if (parse_motion_option(args[i], m, why) < 0)
			return -EINVAL;
	return parse_polygon(args + i, n - i, cmd, why);
}

/* X,Y [boundary=COLOR] [4|8] [tol=N]: seed mode, 4-connected, tolerance 0 unless given. */
static int parse_flood(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	const char *comma = n ? strchr(args[0], ',') : NULL;
	char x[24];
	const char *v;

	cmd->u.flood.connectivity = 4;
	if (!comma || comma - args[0] >= (ptrdiff_t)sizeof(x))
		return problem(why, "expected X,Y (integers), got '%.40s'", n ? args[0] : "");
	memcpy(x, args[0], (size_t)(comma - args[0]));
	x[comma - args[0]] = '\0';
	if (!parse_i32(x, &cmd->u.flood.x) || !parse_i32(comma + 1, &cmd->u.flood.y))
		return problem(why, "expected X,Y (integers), got '%.40s'", args[0]);
	for (size_t i = 1; i < n; i++) {
		if (!strcmp(args[i], "4") || !strcmp(args[i], "8")) {
			cmd->u.flood.connectivity = (uint32_t)(args[i][0] - '0');
		} else if ((v = key_value(args[i], "boundary"))) {
			if (parse_color(v, &cmd->u.flood.boundary, "boundary", why))
				return -EINVAL;
			cmd->u.flood.mode = RD_FLOOD_BOUNDARY;
		} else if ((v = key_value(args[i], "tol"))) {
			if (!parse_u32(v, &cmd->u.flood.tolerance) || cmd->u.flood.tolerance > 255)
				return problem(why, "tol is not 0 .. 255: '%.40s'", v);
		} else {
			return problem(why, "expected boundary=COLOR, 4, 8 or tol=N, got '%.40s'",
				       args[i]);
		}
	}
	return 0;
}

/* A font id of the scene: 1 .. SCENE_DEFAULT_FONT - 1. */
static int parse_font_id(const char *s, uint32_t *id, char *why)
{
	if (!parse_u32(s, id) || *id == 0 || *id == SCENE_DEFAULT_FONT)
		return problem(why, "font id must be 1 .. 4294967294: '%.24s'", s);
	return 0;
}

/* A string owned by cmd: a line of text, or a font's path, pattern or file. */
static int take_text(const char *s, struct scene_cmd *cmd)
{
	cmd->text = strdup(s);
	cmd->text_len = strlen(s);
	return cmd->text ? 0 : -ENOMEM;
}

static const char *const font_kind_what[] = {"path", "pattern", "file"};

/* ID PATH [--index N] | ID --match PATTERN | ID --data FILE [--index N] */
static int parse_font(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	enum scene_font_kind kind = SCENE_FONT_PATH;
	size_t i = 1;

	if (n < 2)
		return problem(why, "expected ID PATH, ID --match PATTERN or ID --data FILE");
	if (parse_font_id(args[0], &cmd->u.font.id, why))
		return -EINVAL;
	if (!strcmp(args[1], "--match") || !strcmp(args[1], "--data")) {
		kind = args[1][2] == 'm' ? SCENE_FONT_MATCH : SCENE_FONT_DATA;
		if (n < 3)
			return problem(why, "%s needs a %s", args[1], font_kind_what[kind]);
		i = 2;
	} else if (args[1][0] == '-') {
		return problem(why, "unknown option '%.24s' (--match, --data)", args[1]);
	}
	cmd->u.font.kind = kind;
	if (!*args[i])
		return problem(why, "the font's %s is empty", font_kind_what[kind]);
	if (kind != SCENE_FONT_DATA && strlen(args[i]) > RD_MAX_FONT_NAME)
		return problem(why, "a font's %s is at most %u bytes", font_kind_what[kind],
			       RD_MAX_FONT_NAME);
	if (i + 1 < n && !strcmp(args[i + 1], "--index")) {
		if (kind == SCENE_FONT_MATCH)
			return problem(why, "--index goes with a path or --data, not --match");
		if (i + 2 >= n || !parse_u32(args[i + 2], &cmd->u.font.index))
			return problem(why, "--index needs a face number (0 .. 4294967295)");
		i += 2;
	}
	if (i + 1 < n)
		return problem(why, "unexpected '%.40s' after the font's %s", args[i + 1],
			       font_kind_what[kind]);
	return take_text(args[kind == SCENE_FONT_PATH ? 1 : 2], cmd);
}

static int parse_font_close(const char *const *args, size_t n, struct scene_cmd *cmd,
			    char *why)
{
	if (expect_args(n, 1, 1, why))
		return -EINVAL;
	return parse_font_id(args[0], &cmd->u.font.id, why);
}

#define TEXT_OPTIONS "size=, align=, baseline=, direction=, rotate=, font=, fallback=, " \
		     "hinting= or language="

/* The matrix that turns text by deg degrees clockwise on screen: exact at quarter turns. */
static void rotation(double deg, double m[4])
{
	static const double quarter[4][2] = {{0, 1}, {1, 0}, {0, -1}, {-1, 0}};
	double r = fmod(deg, 360), sn, cs;

	if (r < 0)
		r += 360;
	if (fmod(r, 90) == 0) {
		sn = quarter[(int)(r / 90)][0];
		cs = quarter[(int)(r / 90)][1];
	} else {
		sn = sin(r * (PI / 180));
		cs = cos(r * (PI / 180));
	}
	m[0] = cs;
	m[1] = -sn;
	m[2] = sn;
	m[3] = cs;
}

/* A BCP 47 tag as the wire holds it: 1 .. 7 letters, digits and '-'. */
static int parse_language(const char *v, char out[8], char *why)
{
	size_t len = strlen(v);

	for (size_t i = 0; i < len && len < 8; i++)
		if (!isalnum((unsigned char)v[i]) && v[i] != '-')
			len = 8;
	if (len == 0 || len >= 8)
		return problem(why, "language is a tag of 1 .. 7 letters, digits and '-' "
			       "(ar, hi, zh-Hant): '%.24s'", v);
	memcpy(out, v, len + 1);
	return 0;
}

/* One word of list k as the enum *out. */
static int parse_text_name(enum words_kind k, const char *v, unsigned *out, char *why)
{
	if (!parse_name(v, k, out))
		return unknown(why, k, v, NULL);
	return 0;
}

static int parse_text_option(const char *word, struct scene_cmd *cmd, char *why)
{
	struct rd_text_style *s = &cmd->u.text.style;
	const char *v;
	unsigned k = 0;
	double deg;
	int ret = 0;

	if ((v = key_value(word, "size"))) {
		if (!parse_coord(v, &s->size) || !(s->size > 0) || s->size > RD_MAX_TEXT_SIZE)
			return problem(why, "size must be > 0 and at most 4096 px: '%.40s'", v);
	} else if ((v = key_value(word, "rotate"))) {
		if (!parse_coord(v, &deg))
			return problem(why, "rotate takes degrees, a finite number: '%.40s'", v);
		rotation(deg, s->m);
	} else if ((v = key_value(word, "font"))) {
		ret = parse_font_id(v, &s->font, why);
	} else if ((v = key_value(word, "fallback"))) {
		ret = parse_font_id(v, &s->fallback, why);
	} else if ((v = key_value(word, "language"))) {
		ret = parse_language(v, cmd->u.text.language, why);
	} else if ((v = key_value(word, "align"))) {
		ret = parse_text_name(WORDS_ALIGN, v, &k, why);
		s->align = (enum rd_text_align)k;
	} else if ((v = key_value(word, "baseline"))) {
		ret = parse_text_name(WORDS_BASELINE, v, &k, why);
		s->baseline = (enum rd_text_baseline)k;
	} else if ((v = key_value(word, "direction"))) {
		ret = parse_text_name(WORDS_DIRECTION, v, &k, why);
		s->direction = (enum rd_text_direction)k;
	} else if ((v = key_value(word, "hinting"))) {
		ret = parse_text_name(WORDS_HINTING, v, &k, why);
		s->hinting = (enum rd_text_hinting)k;
	} else {
		return problem(why, "expected " TEXT_OPTIONS ", got '%.40s'", word);
	}
	return ret;
}

/*
 * X Y STRING [KEY=VALUE ...], text and measure: the format's defaults are
 * rd_text_style_default()'s (size 16, upright, start, alphabetic, auto,
 * unhinted), the font the one last opened (0 here).
 */
static int parse_text(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	double v[2];

	if (n < 3)
		return problem(why, "expected X Y STRING [" TEXT_OPTIONS "]");
	if (parse_coords(args, 2, v, why))
		return -EINVAL;
	cmd->u.text.x = v[0];
	cmd->u.text.y = v[1];
	cmd->u.text.style = (struct rd_text_style){.size = 16, .m = {1, 0, 0, 1}};
	if (strlen(args[2]) > RD_MAX_TEXT)
		return problem(why, "text is longer than %u bytes", RD_MAX_TEXT);
	for (size_t i = 3; i < n; i++)
		if (parse_text_option(args[i], cmd, why) < 0)
			return -EINVAL;
	return take_text(args[2], cmd);
}

static int parse_method(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	unsigned m;

	if (expect_args(n, 1, 1, why))
		return -EINVAL;
	if (!parse_name(args[0], WORDS_METHOD, &m))
		return unknown(why, WORDS_METHOD, args[0], NULL);
	cmd->u.method = (enum rd_fill_method)m;
	return 0;
}

/* Vertices and indices a mesh may have: more cannot fit in one request. */
#define MESH_MAX_VERTICES (PROTO_MAX_MESSAGE / 8)
#define MESH_MAX_INDICES (PROTO_MAX_MESSAGE / 2)

/* The texture coordinates U,V after a vertex word's '@': 0, or -1. */
static int parse_uv(char *s, struct rd_vertex *v)
{
	char *comma = strchr(s, ',');

	if (!comma)
		return -1;
	*comma = '\0';
	return parse_coord(s, &v->u) && parse_coord(comma + 1, &v->v) ? 0 : -1;
}

/* The fields of a vertex word X,Y[,Z][,COLOR][@U,V]: the attributes it has, or -1. */
static int parse_vertex(const char *word, struct rd_vertex *v)
{
	char buf[128], *f[5], *save, *at;
	size_t n = 0, len;
	uint32_t attrs = 0;

	if (strlen(word) >= sizeof(buf))
		return -1;
	strcpy(buf, word);
	*v = (struct rd_vertex){.w = 1};
	at = strchr(buf, '@');
	if (at) {
		*at = '\0';
		if (parse_uv(at + 1, v) < 0)
			return -1;
		attrs |= RD_VERTEX_UV;
	}
	len = strlen(buf);
	if (!len || buf[0] == ',' || buf[len - 1] == ',' || strstr(buf, ",,"))
		return -1;
	for (char *t = strtok_r(buf, ",", &save); t && n < 5; t = strtok_r(NULL, ",", &save))
		f[n++] = t;
	if (n < 2 || n > 4)
		return -1;
	if (!parse_coord(f[0], &v->x) || !parse_coord(f[1], &v->y))
		return -1;
	for (size_t i = 2; i < n; i++) {
		/* a number starts with a digit, a sign or '.'; 0x is hex, a colour */
		bool colour = f[i][0] == '#' || isalpha((unsigned char)f[i][0]) ||
			      (f[i][0] == '0' && (f[i][1] == 'x' || f[i][1] == 'X'));
		const char *wrong;

		if (colour && i == n - 1 && color_parse(f[i], &v->color, &wrong) == 0)
			attrs |= RD_VERTEX_COLOR;
		else if (!colour && i == 2 && parse_coord(f[i], &v->z))
			attrs |= RD_VERTEX_Z;
		else
			return -1;
	}
	return (int)attrs;
}

static int parse_vertices(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	int attrs;

	if (n == 0)
		return problem(why, "expected vertices X,Y[,Z][,COLOR][@U,V]");
	if (n > MESH_MAX_VERTICES)
		return problem(why, "more than %u vertices", MESH_MAX_VERTICES);
	cmd->vertices = malloc(n * sizeof(*cmd->vertices));
	if (!cmd->vertices)
		return -ENOMEM;
	for (size_t i = 0; i < n; i++) {
		attrs = parse_vertex(args[i], &cmd->vertices[i]);
		if (attrs < 0)
			return problem(why, "not a vertex X,Y[,Z][,COLOR][@U,V] (COLOR " COLOR_ACCEPTED
				       "): '%.40s'", args[i]);
		if (i && (uint32_t)attrs != cmd->u.mesh.attrs)
			return problem(why, "vertex '%.40s' has other fields than the first", args[i]);
		cmd->u.mesh.attrs = (uint32_t)attrs;
	}
	cmd->nvertices = (uint32_t)n;
	return 0;
}

static int parse_indices(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	if (n == 0)
		return problem(why, "expected indices after '|'");
	if (n > MESH_MAX_INDICES)
		return problem(why, "more than %u indices", MESH_MAX_INDICES);
	cmd->indices = malloc(n * sizeof(*cmd->indices));
	if (!cmd->indices)
		return -ENOMEM;
	for (size_t i = 0; i < n; i++) {
		if (!parse_u32(args[i], &cmd->indices[i]))
			return problem(why, "not an index: '%.40s'", args[i]);
		if (cmd->indices[i] >= cmd->nvertices)
			return problem(why, "index %u is past the last of %u vertices",
				       cmd->indices[i], cmd->nvertices);
	}
	cmd->nindices = (uint32_t)n;
	return 0;
}

/* list|strip|fan VERTEX ... [| INDEX ...] */
static int parse_mesh(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	size_t bar = 1;
	unsigned topo;
	int ret;

	if (n == 0 || !parse_name(args[0], WORDS_TOPOLOGY, &topo))
		return unknown(why, WORDS_TOPOLOGY, n ? args[0] : "", NULL);
	cmd->u.mesh.topology = (enum rd_topology)topo;
	while (bar < n && strcmp(args[bar], "|"))
		bar++;
	ret = parse_vertices(args + 1, bar - 1, cmd, why);
	if (ret == 0 && bar < n)
		ret = parse_indices(args + bar + 1, n - bar - 1, cmd, why);
	if (ret == 0 && topo == RD_TRIANGLES && (cmd->nindices ? cmd->nindices : cmd->nvertices) % 3)
		return problem(why, "a list takes 3 %s per triangle",
			       cmd->nindices ? "indices" : "vertices");
	return ret;
}

/* X0 Y0 C0 X1 Y1 C1 X2 Y2 C2: one Gouraud-shaded triangle, a list of three. */
static int parse_triangle(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	if (expect_args(n, 9, 9, why))
		return -EINVAL;
	cmd->vertices = calloc(3, sizeof(*cmd->vertices));
	if (!cmd->vertices)
		return -ENOMEM;
	for (size_t i = 0; i < 3; i++) {
		struct rd_vertex *v = &cmd->vertices[i];

		v->w = 1;
		if (!parse_coord(args[3 * i], &v->x) || !parse_coord(args[3 * i + 1], &v->y))
			return problem(why, "corner %zu is not two finite numbers", i);
		if (parse_color(args[3 * i + 2], &v->color, "corner colour", why))
			return -EINVAL;
	}
	cmd->nvertices = 3;
	cmd->u.mesh.topology = RD_TRIANGLES;
	cmd->u.mesh.attrs = RD_VERTEX_COLOR;
	return 0;
}

static int parse_blend(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	unsigned op;

	if (expect_args(n, 1, 1, why))
		return -EINVAL;
	if (!parse_name(args[0], WORDS_BLEND, &op))
		return unknown(why, WORDS_BLEND, args[0], NULL);
	cmd->u.blend = (enum rd_blend)op;
	return 0;
}

static int parse_filter(const char *s, enum rd_filter *out, char *why)
{
	unsigned f;

	if (!parse_name(s, WORDS_FILTER, &f))
		return unknown(why, WORDS_FILTER, s, NULL);
	*out = (enum rd_filter)f;
	return 0;
}

/* A file's path, owned by cmd. */
static int take_file(const char *path, struct scene_cmd *cmd, char *why)
{
	if (!*path)
		return problem(why, "the file name is empty");
	cmd->file = strdup(path);
	return cmd->file ? 0 : -ENOMEM;
}

/* Whether s is all a number, finite or not (strtod's "inf" and "nan" too). */
static bool is_number(const char *s)
{
	char *end;

	strtod(s, &end);
	return *s && !*end;
}

/*
 * Strip a trailing FILTER or --filter FILTER off args: the words left, or
 * -EINVAL. A last word that is no number and no filter is an unknown one.
 */
static int strip_filter(const char *const *args, size_t n, size_t min, enum rd_filter *f,
			char *why)
{
	*f = RD_FILTER_BILINEAR;
	if (n > min && !strcmp(args[n - 1], "--filter"))
		return unknown(why, WORDS_FILTER, "", NULL);
	if (n <= min || is_number(args[n - 1]))
		return (int)n;
	if (parse_filter(args[n - 1], f, why) < 0)
		return -EINVAL;
	return n > min + 1 && !strcmp(args[n - 2], "--filter") ? (int)n - 2 : (int)n - 1;
}

/* FILE X Y [W H] [[--filter] nearest|bilinear|trilinear] */
static int parse_image(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	double v[4];
	int left = strip_filter(args, n, 1, &cmd->u.image.filter, why);

	if (left < 0)
		return -EINVAL;
	if (left != 3 && left != 5)
		return problem(why, "expected FILE X Y [W H] [FILTER]");
	if (parse_coords(args + 1, (size_t)left - 1, v, why))
		return -EINVAL;
	cmd->u.image.x = v[0];
	cmd->u.image.y = v[1];
	cmd->u.image.sized = left == 5;
	/* an empty rectangle is a degenerate quad, which the daemon refuses */
	if (cmd->u.image.sized && (v[2] <= 0 || v[3] <= 0))
		return problem(why, "image size must be > 0");
	cmd->u.image.w = cmd->u.image.sized ? v[2] : 0;
	cmd->u.image.h = cmd->u.image.sized ? v[3] : 0;
	return take_file(args[0], cmd, why);
}

/* A texture id of the scene: 1 .. SCENE_IMAGE_TEXTURE - 1, or 0 / none when none is allowed. */
static int parse_texture_id(const char *s, bool none, uint32_t *id, char *why)
{
	if (none && !strcmp(s, "none")) {
		*id = 0;
		return 0;
	}
	if (!parse_u32(s, id) || (*id == 0 && !none) || *id == SCENE_IMAGE_TEXTURE)
		return problem(why, "texture id must be 1 .. 4294967294%s: '%.24s'",
			       none ? " or none" : "", s);
	return 0;
}

/* texture ID FILE */
static int parse_texture(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	if (expect_args(n, 2, 2, why) || parse_texture_id(args[0], false, &cmd->u.texture.id, why))
		return -EINVAL;
	return take_file(args[1], cmd, why);
}

/* texture-use ID|none [FILTER [WRAP_U [WRAP_V]]]: bilinear, clamp; WRAP_V as WRAP_U */
static int parse_texture_use(const char *const *args, size_t n, struct scene_cmd *cmd,
			     char *why)
{
	unsigned wu = RD_WRAP_CLAMP, wv;

	if (expect_args(n, 1, 4, why) || parse_texture_id(args[0], true, &cmd->u.texture.id, why))
		return -EINVAL;
	cmd->u.texture.filter = RD_FILTER_BILINEAR;
	if (n > 1 && parse_filter(args[1], &cmd->u.texture.filter, why))
		return -EINVAL;
	if (n > 2 && !parse_name(args[2], WORDS_WRAP, &wu))
		return unknown(why, WORDS_WRAP, args[2], NULL);
	wv = wu;
	if (n > 3 && !parse_name(args[3], WORDS_WRAP, &wv))
		return unknown(why, WORDS_WRAP, args[3], NULL);
	cmd->u.texture.wrap_u = (enum rd_wrap)wu;
	cmd->u.texture.wrap_v = (enum rd_wrap)wv;
	return 0;
}

static int parse_texture_free(const char *const *args, size_t n, struct scene_cmd *cmd,
			      char *why)
{
	if (expect_args(n, 1, 1, why))
		return -EINVAL;
	return parse_texture_id(args[0], false, &cmd->u.texture.id, why);
}

static int parse_nothing(const char *const *args, size_t n, struct scene_cmd *cmd,
			 char *why)
{
	(void)args;
	(void)cmd;
	return expect_args(n, 0, 0, why);
}

static int parse_blank(const char *const *args, size_t n, struct scene_cmd *cmd, char *why)
{
	cmd->u.blank = true;
	return parse_nothing(args, n, cmd, why);
}

static int parse_brightness(const char *const *args, size_t n, struct scene_cmd *cmd,
			    char *why)
{
	long long v;

	if (expect_args(n, 1, 1, why))
		return -EINVAL;
	if (!parse_long(args[0], 0, 100, &v))
		return problem(why, "brightness is not a percent 0 .. 100: '%.40s'", args[0]);
	cmd->u.percent = (uint32_t)v;
	return 0;
}

static const struct {
	const char *name;
	enum scene_op op;
	parse_fn parse;
} commands[] = {
	{"color", SCENE_COLOR, parse_color_cmd},
	{"aa", SCENE_AA, parse_aa},
	{"stroke", SCENE_STROKE, parse_stroke},
	{"fill-rule", SCENE_FILL_RULE, parse_fill_rule},
	{"clip", SCENE_CLIP, parse_clip},
	{"clear", SCENE_CLEAR, parse_color_cmd},
	{"line", SCENE_LINE, parse_four},
	{"polyline", SCENE_POLYLINE, parse_polyline},
	{"polygon", SCENE_POLYGON, parse_polygon},
	{"poly", SCENE_POLYGON, parse_polygon},
	{"segments", SCENE_SEGMENTS, parse_segments},
	{"polygons", SCENE_POLYGONS, parse_polygon},
	{"rect", SCENE_RECT, parse_four},
	{"layer", SCENE_LAYER, parse_layer},
	{"present", SCENE_PRESENT, parse_nothing},
	{"sync", SCENE_SYNC, parse_nothing},
	{"depth", SCENE_DEPTH, parse_depth},
	{"cleardepth", SCENE_CLEAR_DEPTH, parse_clear_depth},
	{"freebuffers", SCENE_FREE_BUFFERS, parse_free_buffers},
	{"method", SCENE_METHOD, parse_method},
	{"mesh", SCENE_MESH, parse_mesh},
	{"triangle", SCENE_MESH, parse_triangle},
	{"tessellate", SCENE_TESSELLATE, parse_polygon},
	{"blend", SCENE_BLEND, parse_blend},
	{"image", SCENE_IMAGE, parse_image},
	{"texture", SCENE_TEXTURE, parse_texture},
	{"texture-use", SCENE_TEXTURE_USE, parse_texture_use},
	{"texture-free", SCENE_TEXTURE_FREE, parse_texture_free},
	{"stencil", SCENE_STENCIL, parse_stencil},
	{"clearstencil", SCENE_CLEAR_STENCIL, parse_clear_value},
	{"mask", SCENE_MASK, parse_mask},
	{"clearmask", SCENE_CLEAR_MASK, parse_clear_value},
	{"colorwrite", SCENE_COLOR_WRITE, parse_color_write},
	{"accum", SCENE_ACCUM, parse_accum},
	{"motion", SCENE_MOTION, parse_motion},
	{"flood", SCENE_FLOOD, parse_flood},
	{"blank", SCENE_BLANK, parse_blank},
	{"unblank", SCENE_BLANK, parse_nothing},
	{"brightness", SCENE_BRIGHTNESS, parse_brightness},
	{"font", SCENE_FONT, parse_font},
	{"font-close", SCENE_FONT_CLOSE, parse_font_close},
	{"text", SCENE_TEXT, parse_text},
	{"measure", SCENE_MEASURE, parse_text},
};

#define NCOMMANDS (sizeof(commands) / sizeof(commands[0]))

static int find_command(const char *word)
{
	for (size_t i = 0; i < NCOMMANDS; i++)
		if (!strcmp(word, commands[i].name))
			return (int)i;
	return -1;
}

bool scene_is_command(const char *word)
{
	return find_command(word) >= 0;
}

const char *scene_command_name(size_t i)
{
	return i < NCOMMANDS ? commands[i].name : NULL;
}

bool scene_is_argument(const char *const *words, size_t pos)
{
	const char *cmd = words[0], *word = words[pos];
	unsigned k;

	if (!strcmp(cmd, "text") || !strcmp(cmd, "measure"))
		return pos == 3;
	if (!strcmp(cmd, "font"))
		return pos == 2 || (pos == 3 && (!strcmp(words[2], "--match") ||
						 !strcmp(words[2], "--data")));
	if (pos != 1)
		return false;
	if (!strcmp(cmd, "method"))
		return parse_name(word, WORDS_METHOD, &k);
	if (!strcmp(cmd, "freebuffers"))
		return parse_name(word, WORDS_BUFFER, &k);
	if (!strcmp(cmd, "accum"))
		return parse_name(word, WORDS_ACCUM, &k);
	return !strcmp(cmd, "image");
}

void scene_cmd_finish(struct scene_cmd *cmd)
{
	free(cmd->pts);
	free(cmd->counts);
	free(cmd->vertices);
	free(cmd->indices);
	free(cmd->file);
	free(cmd->text);
	cmd->file = NULL;
	cmd->text = NULL;
	cmd->text_len = 0;
	cmd->pts = NULL;
	cmd->counts = NULL;
	cmd->vertices = NULL;
	cmd->indices = NULL;
	cmd->npts = 0;
	cmd->ncontours = 0;
	cmd->nvertices = 0;
	cmd->nindices = 0;
}

int scene_parse_words(const char *const *words, size_t n, struct scene_cmd *cmd,
		      char why[SCENE_WHY_MAX])
{
	int k = n ? find_command(words[0]) : -1;
	int ret;

	memset(cmd, 0, sizeof(*cmd));
	if (k < 0)
		return problem(why, "unknown command '%.40s'", n ? words[0] : "");
	cmd->op = commands[k].op;
	ret = commands[k].parse(words + 1, n - 1, cmd, why);
	if (ret < 0)
		scene_cmd_finish(cmd);
	return ret;
}

struct word_vec {
	const char **v;
	size_t n, cap;
};

static int push_word(struct word_vec *w, const char *word)
{
	const char **v;

	if (w->n == w->cap) {
		w->cap = w->cap ? w->cap * 2 : 16;
		v = realloc(w->v, w->cap * sizeof(*v));
		if (!v)
			return -ENOMEM;
		w->v = v;
	}
	w->v[w->n++] = word;
	return 0;
}

/*
 * A quoted word from s (after its opening quote) unescaped in place: where
 * the rest of the line starts, or NULL when the quote is not closed or
 * something other than a blank, '|' or '#' follows it.
 */
static char *unquote(char *s)
{
	char *d = s;

	while (*s && *s != '"') {
		if (*s == '\\' && (s[1] == '"' || s[1] == '\\'))
			s++;
		*d++ = *s++;
	}
	if (*s != '"' || (s[1] && !isspace((unsigned char)s[1]) && s[1] != '|' && s[1] != '#'))
		return NULL;
	*d = '\0';
	return s + 1;
}

/*
 * Whether the '#' at s starts a hex colour word (hex digits, then a blank,
 * '|' or the end: #rgb, #rrggbb, ..., or one of a wrong length, which the
 * colour's parser refuses) rather than a comment.
 */
static bool colour_word(const char *s)
{
	size_t n = 1;

	while (isxdigit((unsigned char)s[n]))
		n++;
	return n > 1 && (!s[n] || isspace((unsigned char)s[n]) || s[n] == '|');
}

/* Whether the '#' at s, inside a word that starts at word, continues it: after ',' or '='. */
static bool hash_in_word(const char *word, const char *s)
{
	return s > word && (s[-1] == ',' || s[-1] == '=');
}

/*
 * Split line into words in place, up to a '#' outside quotes that starts
 * a comment (not a colour word after the first, nor a colour after ','
 * or '=' inside a word); '|' is a word of its own. 0, -EINVAL (why says
 * it) or -ENOMEM.
 */
static int split_words(char *line, struct word_vec *w, char *why)
{
	static const char *const bar = "|";
	char *s = line, *word;
	bool gap = true; /* s follows a blank or '|': a word may start here */

	while (*s && (*s != '#' || (w->n && gap && colour_word(s)))) {
		if (isspace((unsigned char)*s) || *s == '|') {
			if (*s == '|' && push_word(w, bar) < 0)
				return -ENOMEM;
			*s++ = '\0';
			gap = true;
			continue;
		}
		gap = false;
		if (push_word(w, *s == '"' ? s + 1 : s) < 0)
			return -ENOMEM;
		if (*s == '"') {
			s = unquote(s + 1);
			if (!s)
				return problem(why, "a quote is not closed, or a word runs on "
					       "after it");
			continue;
		}
		for (word = s++; *s && !isspace((unsigned char)*s) && *s != '|' && *s != '"' &&
				 (*s != '#' || hash_in_word(word, s));
		     s++)
			;
		if (*s == '"')
			return problem(why, "a quote inside a word: quote the whole word");
	}
	*s = '\0';
	return 0;
}

int scene_parse_line(char *line, struct scene_cmd *cmd, char why[SCENE_WHY_MAX])
{
	struct word_vec w = { 0 };
	int ret;

	ret = split_words(line, &w, why);
	if (ret == 0 && w.n)
		ret = scene_parse_words(w.v, w.n, cmd, why);
	free(w.v);
	if (ret < 0)
		return ret;
	return w.n ? 1 : 0;
}
