// SPDX-License-Identifier: MIT
/*
 * The scene format's word lists (client/rasterctl/words.c) as the parser
 * uses them: for every list, at every place a command takes one of its
 * words, each word is accepted and a word of none of them is refused
 * with an error that names it and every word of the list, whole (" add)"
 * is not found inside "src-over"); the places cover every list. COLOR
 * words parse to color.c's values at every place a command takes one
 * (color, clear, triangle, a mesh vertex, flood's boundary=), in a scene
 * line too, where a hex colour word is no comment but "# text" still is;
 * a bad one is refused naming the word and what is accepted.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../check.h"
#include "rasterctl/color.h"
#include "rasterctl/words.h"
#include "scene_line.h"

/* A command with "%s" where a word of the list goes. */
struct place {
	enum words_kind kind;
	const char *cmd;
};

static const struct place places[] = {
	{WORDS_AA, "aa %s"},
	{WORDS_CAP, "stroke 2 %s"},
	{WORDS_JOIN, "stroke 2 round %s"},
	{WORDS_FILL_RULE, "fill-rule %s"},
	{WORDS_TOPOLOGY, "mesh %s 0,0 1,0 0,1"},
	{WORDS_FUNC, "stencil %s 1"},
	{WORDS_FUNC, "depth on %s"},
	{WORDS_ON_OFF, "colorwrite %s"},
	{WORDS_ON_OFF, "depth %s"},
	{WORDS_DEPTH_WRITE, "depth on less %s"},
	{WORDS_VISIBILITY, "layer 0 0 10 10 1 %s"},
	{WORDS_BUFFER, "freebuffers %s"},
	{WORDS_BUFFER, "freebuffers depth %s"},
	{WORDS_STENCIL_OP, "stencil always 1 pass=%s"},
	{WORDS_STENCIL_OP, "stencil always 1 0xff fail=%s"},
	{WORDS_MASK_OP, "mask write %s"},
	{WORDS_MASK_OP, "mask use write %s"},
	{WORDS_ACCUM, "accum %s 1"},
	{WORDS_TIME, "motion 4 %s 0 0 1 0 0 1"},
	{WORDS_METHOD, "method %s"},
	{WORDS_BLEND, "blend %s"},
	{WORDS_FILTER, "texture-use 1 %s"},
	{WORDS_FILTER, "image a.png 1 2 %s"},
	{WORDS_FILTER, "image a.png 1 2 3 4 --filter %s"},
	{WORDS_WRAP, "texture-use 1 nearest %s"},
	{WORDS_WRAP, "texture-use 1 nearest clamp %s"},
	{WORDS_ALIGN, "text 0 0 x align=%s"},
	{WORDS_BASELINE, "measure 0 0 x baseline=%s"},
	{WORDS_DIRECTION, "text 0 0 x direction=%s"},
	{WORDS_HINTING, "text 0 0 x hinting=%s"},
};

#define NPLACES (sizeof(places) / sizeof(places[0]))

/* Whether the error in why lists word whole, after "(valid:". */
static bool lists(const char *word)
{
	const char *v = strstr(why, "(valid:");
	char whole[64];

	snprintf(whole, sizeof(whole), " %s", word);
	for (const char *p = v; p && (p = strstr(p, whole)); p++)
		if (p[strlen(whole)] == ' ' || p[strlen(whole)] == ')')
			return true;
	return false;
}

static int parse_at(const struct place *p, const char *word)
{
	char line[512];

	snprintf(line, sizeof(line), p->cmd, word);
	return parse(line);
}

static void every_list_is_accepted_and_named_whole(void)
{
	bool covered[WORDS_COUNT] = {false};

	for (size_t i = 0; i < NPLACES; i++) {
		const struct words *l = words_get(places[i].kind);

		covered[places[i].kind] = true;
		for (unsigned w = 0; w < l->n; w++)
			CHECK(parse_at(&places[i], l->names[w]) == 1, "'%s' with %s: %s",
			      places[i].cmd, l->names[w], why);
		CHECK(parse_at(&places[i], "zzqx") == -EINVAL && strstr(why, "'zzqx'"),
		      "'%s' with zzqx: %s", places[i].cmd, why);
		for (unsigned w = 0; w < l->n; w++)
			CHECK(lists(l->names[w]), "'%s' with zzqx: %s does not list %s",
			      places[i].cmd, why, l->names[w]);
	}
	for (unsigned k = 0; k < WORDS_COUNT; k++)
		CHECK(covered[k], "list %s is tried nowhere", words_get((enum words_kind)k)->kind);
}

static void lists_are_found_by_kind(void)
{
	for (unsigned k = 0; k < WORDS_COUNT; k++) {
		const struct words *l = words_get((enum words_kind)k);

		CHECK(words_by_kind(l->kind) == l && l->n > 0, "kind %s", l->kind);
		for (unsigned w = 0; w < l->n; w++)
			CHECK(words_find((enum words_kind)k, l->names[w]) == (int)w, "%s: %s", l->kind,
			      l->names[w]);
	}
	CHECK(!words_by_kind("colors") && !words_by_kind(""), "unknown kinds found");
}

/* The unknown word's error, with a word of 40 bytes and a list of many, is not cut. */
static void long_errors_are_whole(void)
{
	char word[200];

	memset(word, 'q', sizeof(word) - 1);
	word[sizeof(word) - 1] = '\0';
	CHECK(parse_at(&places[5], word) == -EINVAL && lists("always") && lists("off") &&
		      strchr(why, ')'),
	      "a long word cuts the list: %s", why);
}

static void colours_everywhere(void)
{
	const char *name;
	uint32_t argb;
	char line[160];

	for (size_t i = 0; (name = color_name(i, &argb)); i++) {
		snprintf(line, sizeof(line), "color %s", name);
		CHECK(parse(line) == 1 && cmd.u.argb == argb, "%s", line);
	}
	CHECK(parse("clear #ff8000") == 1 && cmd.u.argb == 0xffff8000u, "clear #ff8000");
	CHECK(parse("color #f80c # orange, mostly opaque") == 1 && cmd.u.argb == 0xccff8800u,
	      "#rgba then a comment: %s", why);
	CHECK(parse("color SteelBlue #notacolour") == 1 && cmd.u.argb == 0xff4682b4u,
	      "a comment that is no colour word: %s", why);
	CHECK(parse("#f00") == 0 && parse("  #ff0000 color red") == 0,
	      "a colour word first on the line is a comment");
	CHECK(parse("color \"#00ff00\"") == 1 && cmd.u.argb == 0xff00ff00u, "quoted");
	CHECK(parse("rect 1 2 3 4#comment") == 1 && parse("rect 1 2 3 4#abc") == 1 &&
		      cmd.u.v[3] == 4,
	      "a '#' inside a word still starts a comment, a colour word's too: %s", why);
	CHECK(parse("color \"red\"#f00") == 1 && cmd.u.argb == 0xffff0000u,
	      "a '#' right after a quote starts a comment: %s", why);
	CHECK(parse("color blue|#f00") == -EINVAL, "'|' then a colour word: two words");
	CHECK(parse("triangle 0 0 red 9 0 #0f0 0 9 0xff0000ff") == 1 &&
		      cmd.vertices[0].color == 0xffff0000u && cmd.vertices[1].color == 0xff00ff00u &&
		      cmd.vertices[2].color == 0xff0000ffu,
	      "triangle: %s", why);
	CHECK(parse("mesh list 0,0,navy 9,0,#80808080 0,9,0x11223344") == 1 &&
		      cmd.vertices[0].color == 0xff000080u && cmd.vertices[1].color == 0x80808080u &&
		      cmd.vertices[2].color == 0x11223344u,
	      "mesh: %s", why);
	CHECK(parse("mesh list 0,0,5,tan 9,0,1,#fff 0,9,-2,transparent") == 1 &&
		      cmd.vertices[0].z == 5 && cmd.vertices[0].color == 0xffd2b48cu &&
		      cmd.vertices[2].color == 0,
	      "mesh with z: %s", why);
	CHECK(parse("flood 1,1 boundary=#000") == 1 && cmd.u.flood.boundary == 0xff000000u,
	      "boundary=#000: %s", why);
	CHECK(refused_because("color reed", "'reed': no such colour name") &&
		      strstr(why, "#rrggbbaa") && strstr(why, "0xAARRGGBB") && strstr(why, "CSS"),
	      "color reed: %s", why);
	CHECK(refused_because("triangle 0 0 red 9 0 #0f 0 9 blue", "'#0f'"), "%s", why);
	CHECK(refused_because("mesh list 0,0,#12345 1,0,red 0,1,red", "#12345") &&
		      strstr(why, "COLOR #rgb"),
	      "%s", why);
	CHECK(refused_because("flood 1,1 boundary=", "''"), "%s", why);
	CHECK(refused_because("color", "expected 1"), "%s", why);
	CHECK(refused_because("clip rest", "reset, got 'rest'"), "%s", why);
}

int main(void)
{
	RUN(every_list_is_accepted_and_named_whole);
	RUN(lists_are_found_by_kind);
	RUN(long_errors_are_whole);
	RUN(colours_everywhere);
	scene_cmd_finish(&cmd);
	return check_done();
}
