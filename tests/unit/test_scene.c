// SPDX-License-Identifier: MIT
/*
 * rasterctl's scene parser: every command of the format (client/rasterctl/SCENE.md)
 * parsed to the values the format defines, and each kind of mistake
 * rejected with a reason.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "rasterctl/scene.h"

/* Parse a copy of text as one line. */
static int parse(const char *text, struct scene_cmd *cmd, char *why)
{
	char *line = strdup(text);
	int ret = scene_parse_line(line, cmd, why);

	free(line);
	return ret;
}

static void test_blank_and_comment_lines(void)
{
	const char *lines[] = { "", "   \t \n", "# a comment", "   # indented", "\n" };
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;

	for (size_t i = 0; i < sizeof(lines) / sizeof(lines[0]); i++)
		CHECK(parse(lines[i], &cmd, why) == 0, "line %zu", i);
}

static void test_colors(void)
{
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;

	CHECK(parse("color 0x80ff0010\n", &cmd, why) == 1, "%s", why);
	CHECK(cmd.op == SCENE_COLOR && cmd.u.argb == 0x80ff0010u, "argb %08x", cmd.u.argb);
	CHECK(parse("clear 0x00FF7f # opaque", &cmd, why) == 1, "%s", why);
	CHECK(cmd.op == SCENE_CLEAR && cmd.u.argb == 0xff00ff7fu, "argb %08x", cmd.u.argb);
	CHECK(parse("color ff0000", &cmd, why) == -EINVAL, "no 0x");
	CHECK(parse("color 0xff00000", &cmd, why) == -EINVAL, "7 digits");
	CHECK(parse("color 0xgg000000", &cmd, why) == -EINVAL, "not hex");
	CHECK(parse("color", &cmd, why) == -EINVAL, "missing");
	CHECK(parse("clear 0xff000000 0xff000000", &cmd, why) == -EINVAL, "two colours");
}

static void test_aa(void)
{
	static const char *const names[] = {
		"none", "exact", "grid2", "grid4", "grid8", "grid16", "jitter",
		"stochastic", "adaptive",
	};
	static const enum rd_aa modes[] = {
		RD_AA_NONE, RD_AA_EXACT, RD_AA_GRID2, RD_AA_GRID4, RD_AA_GRID8,
		RD_AA_GRID16, RD_AA_JITTER, RD_AA_STOCHASTIC, RD_AA_ADAPTIVE,
	};
	char why[SCENE_WHY_MAX], line[64];
	struct scene_cmd cmd;

	for (size_t i = 0; i < 9; i++) {
		snprintf(line, sizeof(line), "aa %s", names[i]);
		CHECK(parse(line, &cmd, why) == 1 && cmd.op == SCENE_AA, "%s", line);
		CHECK(cmd.u.aa.mode == modes[i] && cmd.u.aa.seed == 0, "%s", line);
	}
	CHECK(parse("aa jitter 4294967295", &cmd, why) == 1 && cmd.u.aa.seed == UINT32_MAX, "max seed");
	CHECK(parse("aa stochastic 0x10", &cmd, why) == 1 && cmd.u.aa.seed == 16, "hex seed");
	CHECK(parse("aa jitter 4294967296", &cmd, why) == -EINVAL, "seed too big");
	CHECK(parse("aa jitter -1", &cmd, why) == -EINVAL, "negative seed");
	CHECK(parse("aa grid3", &cmd, why) == -EINVAL, "unknown mode");
}

static void test_stroke(void)
{
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;

	CHECK(parse("stroke 2.5", &cmd, why) == 1, "%s", why);
	CHECK(cmd.u.stroke.width == 2.5f && cmd.u.stroke.cap == RD_CAP_BUTT &&
	      cmd.u.stroke.join == RD_JOIN_MITER && cmd.u.stroke.miter_limit == 4.0f,
	      "defaults butt miter 4");
	CHECK(parse("stroke 8 square bevel 10", &cmd, why) == 1, "%s", why);
	CHECK(cmd.u.stroke.width == 8 && cmd.u.stroke.cap == RD_CAP_SQUARE &&
	      cmd.u.stroke.join == RD_JOIN_BEVEL && cmd.u.stroke.miter_limit == 10, "all given");
	CHECK(parse("stroke 1 round round", &cmd, why) == 1 &&
	      cmd.u.stroke.cap == RD_CAP_ROUND && cmd.u.stroke.join == RD_JOIN_ROUND, "round round");
	CHECK(parse("stroke 1 flat", &cmd, why) == -EINVAL, "unknown cap");
	CHECK(parse("stroke 1 butt sharp", &cmd, why) == -EINVAL, "unknown join");
	CHECK(parse("stroke nan", &cmd, why) == -EINVAL, "NaN width");
	CHECK(parse("stroke 1 butt miter inf", &cmd, why) == -EINVAL, "infinite limit");
	CHECK(parse("stroke 1 butt miter 4 5", &cmd, why) == -EINVAL, "too many");
}

static void test_fill_rule_and_clip(void)
{
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;

	CHECK(parse("fill-rule even-odd", &cmd, why) == 1 && cmd.u.rule == RD_FILL_EVEN_ODD, "eo");
	CHECK(parse("fill-rule nonzero", &cmd, why) == 1 && cmd.u.rule == RD_FILL_NONZERO, "nz");
	CHECK(parse("fill-rule winding", &cmd, why) == -EINVAL, "unknown rule");
	CHECK(parse("clip -5 010 100 0x20", &cmd, why) == 1 && cmd.op == SCENE_CLIP, "%s", why);
	CHECK(cmd.u.clip.x == -5 && cmd.u.clip.y == 10 && cmd.u.clip.w == 100 &&
	      cmd.u.clip.h == 32, "clip %d %d %u %u", cmd.u.clip.x, cmd.u.clip.y,
	      cmd.u.clip.w, cmd.u.clip.h);
	CHECK(parse("clip reset", &cmd, why) == 1 && cmd.op == SCENE_CLIP_RESET, "reset");
	CHECK(parse("clip 0 0 -1 5", &cmd, why) == -EINVAL, "negative size");
	CHECK(parse("clip 0 0 1.5 5", &cmd, why) == -EINVAL, "fractional size");
	CHECK(parse("clip 2147483648 0 1 1", &cmd, why) == -EINVAL, "x over int32");
	CHECK(parse("clip 0 0 1", &cmd, why) == -EINVAL, "three numbers");
}

static void test_line_and_rect(void)
{
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;

	CHECK(parse("line 0.5 -1e3 1e30 7", &cmd, why) == 1 && cmd.op == SCENE_LINE, "%s", why);
	CHECK(cmd.u.v[0] == 0.5 && cmd.u.v[1] == -1000.0 && cmd.u.v[2] == 1e30 && cmd.u.v[3] == 7.0,
	      "line values");
	CHECK(parse("rect 1 2 3 4", &cmd, why) == 1 && cmd.op == SCENE_RECT, "%s", why);
	CHECK(cmd.u.v[0] == 1 && cmd.u.v[1] == 2 && cmd.u.v[2] == 3 && cmd.u.v[3] == 4, "rect");
	CHECK(parse("line 0 0 1", &cmd, why) == -EINVAL, "three numbers");
	CHECK(parse("line 0 0 1 1e309", &cmd, why) == -EINVAL, "overflows double");
	CHECK(parse("line 10000030.5 -1e39 1e15 0.1", &cmd, why) == 1 && cmd.u.v[0] == 10000030.5 &&
		      cmd.u.v[1] == -1e39 && cmd.u.v[2] == 1e15 && cmd.u.v[3] == 0.1,
	      "coordinates float32 cannot hold are kept as doubles");
	CHECK(parse("rect 0 0 1 2x", &cmd, why) == -EINVAL, "trailing garbage");
	CHECK(strstr(why, "2x") != NULL, "reason names the word: %s", why);
}

static void test_polyline(void)
{
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;

	CHECK(parse("polyline 0 0 10 0 10 10", &cmd, why) == 1, "%s", why);
	CHECK(cmd.op == SCENE_POLYLINE && !cmd.u.closed && cmd.npts == 3, "3 open points");
	CHECK(cmd.pts[1].x == 10 && cmd.pts[1].y == 0 && cmd.pts[2].y == 10, "points");
	scene_cmd_finish(&cmd);
	CHECK(parse("polyline closed 1 2 3 4", &cmd, why) == 1, "%s", why);
	CHECK(cmd.u.closed && cmd.npts == 2 && cmd.pts[0].x == 1 && cmd.pts[1].y == 4, "closed");
	scene_cmd_finish(&cmd);
	CHECK(parse("polyline 1 2 3", &cmd, why) == -EINVAL, "odd count");
	CHECK(parse("polyline", &cmd, why) == -EINVAL, "no points");
	CHECK(parse("polyline closed", &cmd, why) == -EINVAL, "closed, no points");
}

static void test_polygon_contours(void)
{
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;

	CHECK(parse("polygon 0 0 10 0 10 10 0 10 | 2 2 4 2 4 4", &cmd, why) == 1, "%s", why);
	CHECK(cmd.op == SCENE_POLYGON && cmd.ncontours == 2 && cmd.npts == 7, "2 contours, 7 points");
	CHECK(cmd.counts[0] == 4 && cmd.counts[1] == 3, "counts %u %u", cmd.counts[0], cmd.counts[1]);
	CHECK(cmd.pts[4].x == 2 && cmd.pts[6].y == 4, "second contour's points");
	scene_cmd_finish(&cmd);
	CHECK(parse("polygon 0 0 1 0 1 1|5 5 6 5 6 6", &cmd, why) == 1, "| without spaces: %s", why);
	CHECK(cmd.ncontours == 2 && cmd.counts[0] == 3 && cmd.counts[1] == 3, "split at |");
	scene_cmd_finish(&cmd);
	CHECK(parse("poly 0 0 1 0 1 1", &cmd, why) == 1 && cmd.op == SCENE_POLYGON &&
	      cmd.ncontours == 1 && cmd.npts == 3, "poly is polygon");
	scene_cmd_finish(&cmd);
	CHECK(parse("polygon 0 0 1 1 | | 2 2", &cmd, why) == -EINVAL, "empty contour");
	CHECK(parse("polygon 0 0 1 1 |", &cmd, why) == -EINVAL, "trailing |");
	CHECK(parse("polygon 0 0 1", &cmd, why) == -EINVAL, "odd count");
}

static void test_layer_present_sync(void)
{
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;

	CHECK(parse("layer 10 -20 300 200 -3", &cmd, why) == 1 && cmd.op == SCENE_LAYER, "%s", why);
	CHECK(cmd.u.layer.x == 10 && cmd.u.layer.y == -20 && cmd.u.layer.w == 300 &&
	      cmd.u.layer.h == 200 && cmd.u.layer.z == -3 && cmd.u.layer.visible, "layer");
	CHECK(parse("layer 0 0 0 0 1 hidden", &cmd, why) == 1 && !cmd.u.layer.visible, "hidden");
	CHECK(parse("layer 0 0 0 0 1 visible", &cmd, why) == 1 && cmd.u.layer.visible, "visible");
	CHECK(parse("layer 0 0 0 0 1 shown", &cmd, why) == -EINVAL, "bad visibility");
	CHECK(parse("layer 0 0 0 0", &cmd, why) == -EINVAL, "no z");
	CHECK(parse("present", &cmd, why) == 1 && cmd.op == SCENE_PRESENT, "present");
	CHECK(parse("sync   # wait", &cmd, why) == 1 && cmd.op == SCENE_SYNC, "sync");
	CHECK(parse("present now", &cmd, why) == -EINVAL, "present takes nothing");
}

static void test_unknown_commands(void)
{
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;

	CHECK(parse("circle 1 2 3", &cmd, why) == -EINVAL, "circle");
	CHECK(strstr(why, "circle") != NULL, "reason names it: %s", why);
	CHECK(parse("Line 0 0 1 1", &cmd, why) == -EINVAL, "names are case-sensitive");
	CHECK(parse("| 1 2", &cmd, why) == -EINVAL, "bar first");
	CHECK(scene_is_command("polyline") && scene_is_command("fill-rule") &&
	      !scene_is_command("info") && !scene_is_command("closed"), "command names");
}

/* A polygon of many points, one word per number, as a long line. */
static void test_long_line(void)
{
	size_t n = 20000;
	char *line = malloc(n * 8 + 16), *p = line;
	char why[SCENE_WHY_MAX];
	struct scene_cmd cmd;
	int ret;

	p += sprintf(p, "polygon");
	for (size_t i = 0; i < n; i++)
		p += sprintf(p, " %zu %zu", i % 1000, i / 1000);
	ret = scene_parse_line(line, &cmd, why);
	CHECK(ret == 1 && cmd.npts == n && cmd.ncontours == 1, "ret %d npts %u", ret, cmd.npts);
	CHECK(ret == 1 && cmd.pts[n - 1].x == (float)((n - 1) % 1000) &&
	      cmd.pts[n - 1].y == (float)((n - 1) / 1000), "last point");
	if (ret == 1)
		scene_cmd_finish(&cmd);
	free(line);
}

int main(void)
{
	RUN(test_blank_and_comment_lines);
	RUN(test_colors);
	RUN(test_aa);
	RUN(test_stroke);
	RUN(test_fill_rule_and_clip);
	RUN(test_line_and_rect);
	RUN(test_polyline);
	RUN(test_polygon_contours);
	RUN(test_layer_present_sync);
	RUN(test_unknown_commands);
	RUN(test_long_line);
	return check_done();
}
