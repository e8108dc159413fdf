// SPDX-License-Identifier: MIT
/*
 * rasterctl's scene parser for fonts and text (client/rasterctl/SCENE.md):
 * `font` by path, pattern or file with its face index, `font-close`,
 * `text` and `measure` with every option, each value parsed to what the
 * format defines (rotations against the trigonometry of the test's own
 * radians, quarter turns exact), each mistake refused with a reason that
 * names the values known; quoted words keep blanks, '#' and '|' and
 * unescape \" and \\; the words that are arguments on rasterctl's command
 * line whatever they say.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "proto.h"
#include "scene_line.h"

/* Refused with a reason that mentions word, and nothing left owned. */
static bool refused(const char *text, const char *word)
{
	return refused_because(text, word) && !cmd.text && !cmd.file;
}

static bool text_is(const char *want)
{
	return cmd.text && cmd.text_len == strlen(want) && !memcmp(cmd.text, want, cmd.text_len);
}

static void test_font(void)
{
	CHECK(parse("font 1 /usr/share/fonts/a.ttf") == 1 && cmd.op == SCENE_FONT &&
		      cmd.u.font.id == 1 && cmd.u.font.kind == SCENE_FONT_PATH &&
		      cmd.u.font.index == 0 && text_is("/usr/share/fonts/a.ttf"),
	      "a path: %s", why);
	CHECK(parse("font 4294967294 fonts/b.ttc --index 3") == 1 &&
		      cmd.u.font.id == 4294967294u && cmd.u.font.index == 3 &&
		      text_is("fonts/b.ttc"),
	      "the largest id, a relative path (rasterctl makes it absolute), a face: %s", why);
	CHECK(parse("font 0x10 --match \"DejaVu Sans:bold\"") == 1 && cmd.u.font.id == 16 &&
		      cmd.u.font.kind == SCENE_FONT_MATCH && text_is("DejaVu Sans:bold"),
	      "a quoted pattern: %s", why);
	CHECK(parse("font 2 --match monospace") == 1 && text_is("monospace"), "a word: %s", why);
	CHECK(parse("font 3 --data my.ttf --index 0xffffffff") == 1 &&
		      cmd.u.font.kind == SCENE_FONT_DATA && cmd.u.font.index == 0xffffffffu &&
		      text_is("my.ttf"),
	      "a file rasterctl reads, the largest face index: %s", why);
	CHECK(parse("font-close 7") == 1 && cmd.op == SCENE_FONT_CLOSE && cmd.u.font.id == 7,
	      "font-close: %s", why);
	CHECK(refused("font", "ID PATH"), "nothing: %s", why);
	CHECK(refused("font 1", "ID PATH, ID --match PATTERN or ID --data FILE"), "no path: %s",
	      why);
	CHECK(refused("font 0 /a.ttf", "1 .. 4294967294"), "id 0: %s", why);
	CHECK(refused("font 4294967295 /a.ttf", "1 .. 4294967294"), "rasterctl's own id: %s", why);
	CHECK(refused("font -1 /a.ttf", "1 .. 4294967294"), "id -1: %s", why);
	CHECK(refused("font 4294967296 /a.ttf", "1 .. 4294967294"), "id 2^32: %s", why);
	CHECK(refused("font one /a.ttf", "1 .. 4294967294"), "a word: %s", why);
	CHECK(refused("font 1 --file /a.ttf", "--match, --data"), "an unknown option: %s", why);
	CHECK(refused("font 1 --match", "needs a pattern"), "--match alone: %s", why);
	CHECK(refused("font 1 --data", "needs a file"), "--data alone: %s", why);
	CHECK(refused("font 1 \"\"", "path is empty"), "an empty path: %s", why);
	CHECK(refused("font 1 --match \"\"", "pattern is empty"), "an empty pattern: %s", why);
	CHECK(refused("font 1 /a.ttf --index", "face number"), "--index alone: %s", why);
	CHECK(refused("font 1 /a.ttf --index -1", "face number"), "--index -1: %s", why);
	CHECK(refused("font 1 /a.ttf --index 4294967296", "face number"), "--index 2^32: %s", why);
	CHECK(refused("font 1 --match Sans --index 1", "not --match"), "index of a pattern: %s",
	      why);
	CHECK(refused("font 1 /a.ttf /b.ttf", "unexpected '/b.ttf'"), "two paths: %s", why);
	CHECK(refused("font 1 /a.ttf --index 1 2", "unexpected '2'"), "after the index: %s", why);
	CHECK(refused("font-close 0", "1 .. 4294967294"), "font-close 0: %s", why);
	CHECK(refused("font-close", "arguments"), "font-close nothing: %s", why);
	CHECK(refused("font-close 1 2", "arguments"), "font-close two: %s", why);
}

/* A path or pattern of n bytes, as `font 1 ...`: the parser's verdict. */
static int font_of_length(const char *option, size_t n)
{
	char *line = malloc(n + 32);
	int ret;
	int k;

	if (!line)
		return -ENOMEM;
	k = sprintf(line, "font 1 %s/", option);
	memset(line + k, 'a', n - 1);
	line[k + n - 1] = '\0';
	ret = parse(line);
	free(line);
	return ret;
}

static void test_font_name_limit(void)
{
	CHECK(font_of_length("", RD_MAX_FONT_NAME) == 1 && cmd.text_len == RD_MAX_FONT_NAME,
	      "a path of RD_MAX_FONT_NAME bytes: %s", why);
	CHECK(font_of_length("", RD_MAX_FONT_NAME + 1) == -EINVAL && strstr(why, "at most 1024"),
	      "one more: %s", why);
	CHECK(font_of_length("--match ", RD_MAX_FONT_NAME + 1) == -EINVAL &&
		      strstr(why, "pattern is at most 1024"),
	      "a pattern too: %s", why);
	CHECK(font_of_length("--data ", RD_MAX_FONT_NAME + 1) == 1,
	      "a file rasterctl reads itself has no such limit: %s", why);
}

static bool same_matrix(const double m[4], double xx, double xy, double yx, double yy)
{
	return m[0] == xx && m[1] == xy && m[2] == yx && m[3] == yy;
}

static void test_text_defaults_and_options(void)
{
	const struct rd_text_style *s = &cmd.u.text.style;
	const double a = 30 * (M_PI / 180);

	CHECK(parse("text 10.5 -20 Hello") == 1 && cmd.op == SCENE_TEXT && cmd.u.text.x == 10.5 &&
		      cmd.u.text.y == -20 && text_is("Hello"),
	      "text: %s", why);
	CHECK(s->font == 0 && s->fallback == 0 && s->size == 16 && same_matrix(s->m, 1, 0, 0, 1) &&
		      s->align == RD_ALIGN_START && s->baseline == RD_BASELINE_ALPHABETIC &&
		      s->direction == RD_DIR_AUTO && s->hinting == RD_HINT_NONE && !s->language &&
		      cmd.u.text.language[0] == '\0',
	      "the defaults: rd_text_style_default()'s, the font last opened");
	CHECK(parse("text 1 2 \"Hello, world\" size=24.5 align=center baseline=top "
		    "direction=rtl rotate=30 font=3 fallback=4 hinting=light language=zh-Hant") ==
			      1 &&
		      text_is("Hello, world") && s->size == 24.5 && s->align == RD_ALIGN_CENTER &&
		      s->baseline == RD_BASELINE_TOP && s->direction == RD_DIR_RTL &&
		      s->hinting == RD_HINT_LIGHT && s->font == 3 && s->fallback == 4 &&
		      !strcmp(cmd.u.text.language, "zh-Hant"),
	      "every option: %s", why);
	CHECK(fabs(s->m[0] - cos(a)) < 1e-15 && fabs(s->m[1] + sin(a)) < 1e-15 &&
		      fabs(s->m[2] - sin(a)) < 1e-15 && s->m[3] == s->m[0],
	      "rotate=30: {cos, -sin, sin, cos} of 30 degrees, clockwise on screen");
	for (int i = 0; i < 5; i++) {
		const char *names[] = {"start", "center", "end", "left", "right"};
		char line[64];

		snprintf(line, sizeof(line), "text 0 0 x align=%s", names[i]);
		CHECK(parse(line) == 1 && s->align == (enum rd_text_align)i, "%s", line);
	}
	for (int i = 0; i < 4; i++) {
		const char *names[] = {"alphabetic", "top", "middle", "bottom"};
		char line[64];

		snprintf(line, sizeof(line), "text 0 0 x baseline=%s", names[i]);
		CHECK(parse(line) == 1 && s->baseline == (enum rd_text_baseline)i, "%s", line);
	}
	CHECK(parse("text 0 0 x direction=ltr hinting=none direction=auto") == 1 &&
		      s->direction == RD_DIR_AUTO && s->hinting == RD_HINT_NONE,
	      "the last of an option counts: %s", why);
	CHECK(parse("text 0 0 x size=4096") == 1 && s->size == 4096, "size 4096: %s", why);
	CHECK(parse("text 0 0 x size=1e-3") == 1 && s->size == 1e-3, "a tiny size: %s", why);
	CHECK(parse("measure 5 6 \"a b\" size=8 rotate=-45") == 1 && cmd.op == SCENE_MEASURE &&
		      cmd.u.text.x == 5 && text_is("a b") && s->size == 8 &&
		      s->m[1] == -s->m[2] && s->m[2] < 0,
	      "measure takes text's words: %s", why);
}

/* Quarter turns are exact; whole turns more or less are the same turn. */
static void test_rotations(void)
{
	const double *m = cmd.u.text.style.m;
	double keep[4];

	CHECK(parse("text 0 0 x rotate=90") == 1 && same_matrix(m, 0, -1, 1, 0),
	      "90: the baseline down the screen");
	CHECK(parse("text 0 0 x rotate=-90") == 1 && same_matrix(m, 0, 1, -1, 0), "-90");
	CHECK(parse("text 0 0 x rotate=180") == 1 && same_matrix(m, -1, 0, 0, -1), "180");
	CHECK(parse("text 0 0 x rotate=270") == 1 && same_matrix(m, 0, 1, -1, 0), "270 is -90");
	CHECK(parse("text 0 0 x rotate=-720") == 1 && same_matrix(m, 1, 0, 0, 1), "-720");
	CHECK(parse("text 0 0 x rotate=0") == 1 && same_matrix(m, 1, 0, 0, 1), "0");
	CHECK(parse("text 0 0 x rotate=37.5") == 1, "37.5");
	memcpy(keep, m, sizeof(keep));
	CHECK(parse("text 0 0 x rotate=397.5") == 1 && fabs(m[0] - keep[0]) < 1e-14 &&
		      fabs(m[1] - keep[1]) < 1e-14 && fabs(m[2] - keep[2]) < 1e-14,
	      "397.5 turns as 37.5");
	CHECK(fabs(keep[0] * keep[0] + keep[2] * keep[2] - 1) < 1e-15 &&
		      keep[0] * keep[3] - keep[1] * keep[2] > 0.999999999999999,
	      "a rotation: unit columns, determinant 1");
	CHECK(parse("text 0 0 x rotate=1e300") == 1 && fabs(m[0]) <= 1 && fabs(m[2]) <= 1 &&
		      fabs(m[0] * m[0] + m[2] * m[2] - 1) < 1e-12,
	      "a huge angle is still a rotation: %s", why);
}

static void test_text_refusals(void)
{
	CHECK(refused("text", "X Y STRING"), "nothing: %s", why);
	CHECK(refused("text 1 2", "X Y STRING"), "no string: %s", why);
	CHECK(refused("text a 2 x", "finite"), "x a word: %s", why);
	CHECK(refused("text 1 nan x", "finite"), "y NaN: %s", why);
	CHECK(refused("text 1 inf x", "finite"), "y inf: %s", why);
	CHECK(refused("text 0 0 x size=0", "> 0 and at most 4096"), "size 0: %s", why);
	CHECK(refused("text 0 0 x size=-1", "> 0"), "size -1: %s", why);
	CHECK(refused("text 0 0 x size=nan", "> 0"), "size NaN: %s", why);
	CHECK(refused("text 0 0 x size=4096.001", "at most 4096"), "size past 4096: %s", why);
	CHECK(refused("text 0 0 x size=1e6", "at most 4096"), "size 1e6: %s", why);
	CHECK(refused("text 0 0 x size=", "> 0"), "size empty: %s", why);
	CHECK(refused("text 0 0 x align=middle", "start center end left right"),
	      "align, the names known: %s", why);
	CHECK(refused("text 0 0 x baseline=center", "alphabetic top middle bottom"),
	      "baseline: %s", why);
	CHECK(refused("text 0 0 x direction=up", "auto ltr rtl"), "direction: %s", why);
	CHECK(refused("text 0 0 x hinting=full", "none light"), "hinting: %s", why);
	CHECK(refused("text 0 0 x rotate=nan", "degrees"), "rotate NaN: %s", why);
	CHECK(refused("text 0 0 x rotate=1e999", "degrees"), "rotate past double: %s", why);
	CHECK(refused("text 0 0 x rotate=90deg", "degrees"), "rotate with a unit: %s", why);
	CHECK(refused("text 0 0 x font=0", "1 .. 4294967294"), "font 0: %s", why);
	CHECK(refused("text 0 0 x fallback=4294967295", "1 .. 4294967294"), "fallback: %s", why);
	CHECK(refused("text 0 0 x language=zh-Hants", "1 .. 7"), "language of 8: %s", why);
	CHECK(refused("text 0 0 x language=", "1 .. 7"), "language empty: %s", why);
	CHECK(refused("text 0 0 x language=a_b", "letters, digits and '-'"), "language '_': %s",
	      why);
	CHECK(refused("text 0 0 x colour=red",
		      "size=, align=, baseline=, direction=, rotate=, font=, fallback=, hinting= "
		      "or language="),
	      "an unknown option, the options known: %s", why);
	CHECK(refused("text 0 0 x 24", "size="), "a bare word after the string: %s", why);
	CHECK(refused("measure 0 0", "X Y STRING"), "measure too: %s", why);
}

/* A text of n bytes 'x': the parser's verdict. */
static int text_of_length(size_t n)
{
	char *line = malloc(n + 16);
	int ret;

	if (!line)
		return -ENOMEM;
	memcpy(line, "text 0 0 ", 9);
	memset(line + 9, 'x', n);
	line[9 + n] = '\0';
	ret = parse(line);
	free(line);
	return ret;
}

static void test_text_limit(void)
{
	CHECK(text_of_length(RD_MAX_TEXT) == 1 && cmd.text_len == RD_MAX_TEXT,
	      "RD_MAX_TEXT bytes: %s", why);
	CHECK(text_of_length(RD_MAX_TEXT + 1) == -EINVAL && strstr(why, "longer than 65536") &&
		      !cmd.text,
	      "one more: %s", why);
	CHECK(text_of_length(1u << 20) == -EINVAL, "a MiB: %s", why);
}

static void test_quotes(void)
{
	static const char arabic[] = "\xd9\x85\xd8\xb1\xd8\xad\xd8\xa8\xd8\xa7";

	CHECK(parse("text 1 2 \"a # b | c\" size=9 # a comment") == 1 && text_is("a # b | c") &&
		      cmd.u.text.style.size == 9,
	      "'#' and '|' inside quotes are text; the comment after goes: %s", why);
	CHECK(parse("text 1 2 \"say \\\"hi\\\" \\\\ \\n\"") == 1 && text_is("say \"hi\" \\ \\n"),
	      "\\\" and \\\\ unescaped, other backslashes kept: %s", why);
	CHECK(parse("text 1 2 \"\"") == 1 && cmd.text_len == 0 && cmd.text && !cmd.text[0],
	      "an empty text: %s", why);
	CHECK(parse("text 1 2 \"x\"|") == -EINVAL, "a '|' after: a word that is no option");
	CHECK(parse("text 1 2 \"x\"#c") == 1 && text_is("x"), "'#' right after the quote");
	CHECK(parse("text 1 2 \"mar\xd8\xad\xd8\xa8\xd8\xa7\"") == 1 &&
		      text_is("mar\xd8\xad\xd8\xa8\xd8\xa7"),
	      "UTF-8 as written");
	CHECK(parse("text 1 2 " "\xd9\x85\xd8\xb1\xd8\xad\xd8\xa8\xd8\xa7" " direction=rtl") ==
			      1 &&
		      text_is(arabic) && cmd.u.text.style.direction == RD_DIR_RTL,
	      "unquoted: %s", why);
	CHECK(parse("text 1 2 \"\xff\xfe\"") == 1 && text_is("\xff\xfe"),
	      "bytes that are not UTF-8 are the daemon's to refuse (naming the offset)");
	CHECK(refused("text 1 2 \"open", "not closed"), "a quote left open: %s", why);
	CHECK(refused("text 1 2 \"ends\\\"", "not closed"), "an escaped last quote: %s", why);
	CHECK(refused("text 1 2 \"a\"b", "runs on"), "a word after the closing quote: %s", why);
	CHECK(refused("text 1 2 a\"b\"", "quote inside a word"), "a quote inside: %s", why);
	CHECK(parse("font 1 --match \"Noto Sans Arabic\"  # spaces") == 1 &&
		      text_is("Noto Sans Arabic"),
	      "a pattern with blanks: %s", why);
	CHECK(parse("polygon 0 0 1 0 1 1 | 2 2 3 2 3 3 # two") == 1 && cmd.ncontours == 2,
	      "lines without quotes read as before: %s", why);
	CHECK(parse("  # only a comment \"x") == 0, "a quote in a comment is comment");
}

/* Whether words[pos] is an argument on the command line, the words as given. */
static bool argument(size_t pos, const char *w0, const char *w1, const char *w2,
		     const char *w3, const char *w4)
{
	const char *const words[] = {w0, w1, w2, w3, w4};

	return scene_is_argument(words, pos);
}

static void test_command_line_arguments(void)
{
	CHECK(scene_is_command("font") && scene_is_command("font-close") &&
		      scene_is_command("text") && scene_is_command("measure"),
	      "the new commands are commands");
	CHECK(argument(3, "text", "1", "2", "clear", NULL) &&
		      argument(3, "measure", "1", "2", "present", NULL),
	      "text's string is its argument whatever it says");
	CHECK(!argument(4, "text", "1", "2", "x", "clear"), "but not what follows it");
	CHECK(argument(2, "font", "1", "present", NULL, NULL),
	      "font's path is its argument whatever it says");
	CHECK(argument(3, "font", "1", "--match", "sync", NULL) &&
		      argument(3, "font", "1", "--data", "info", NULL),
	      "so are a pattern and a file");
	CHECK(!argument(3, "font", "1", "/a.ttf", "present", NULL),
	      "after a path, a command starts");
	CHECK(!argument(2, "text", "1", "clear", NULL, NULL), "text's y is no argument");
}

int main(void)
{
	RUN(test_font);
	RUN(test_font_name_limit);
	RUN(test_text_defaults_and_options);
	RUN(test_rotations);
	RUN(test_text_refusals);
	RUN(test_text_limit);
	RUN(test_quotes);
	RUN(test_command_line_arguments);
	scene_cmd_finish(&cmd);
	return check_done();
}
