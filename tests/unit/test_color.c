// SPDX-License-Identifier: MIT
/*
 * rasterctl's COLOR words (client/rasterctl/color.c). The named colours
 * are checked against two independent lists on the machine: vim's colour
 * list (vim-runtime's colors/lists/default.vim, which holds the X11 names
 * and X11's "web" variants of the four CSS differs on, and rebeccapurple),
 * for every name, the four taken from its "web" variant; and X11's own
 * rgb.txt (x11-common), for every name it has, where it must agree except
 * on gray/grey, green, maroon and purple, where CSS wins and it must not.
 * The table has 148 names and transparent, in strcmp order, lower case,
 * found whatever their case. Hex words round-trip against channels put
 * together here for random colours in every form; hostile words (empty,
 * '#' alone, every wrong digit count, a non-hex digit, signs, blanks,
 * trailing junk, names a letter off, names past the longest, a name of
 * 100,000 bytes) are refused with a reason and leave the output alone.
 */
#include <ctype.h>
#include <glob.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RNG_SEED 0x5eedc0105ull
#include "../check.h"
#include "../rng.h"
#include "rasterctl/color.h"

/* The four names CSS gives other values than X11 (and grey, gray's other spelling). */
static bool css_differs(const char *name)
{
	static const char *const differ[] = {"gray", "grey", "green", "maroon", "purple"};

	for (size_t i = 0; i < sizeof(differ) / sizeof(differ[0]); i++)
		if (!strcmp(name, differ[i]))
			return true;
	return false;
}

/* The first file matching pattern, or NULL. */
static FILE *open_glob(const char *pattern)
{
	glob_t g;
	FILE *f = NULL;

	if (glob(pattern, 0, NULL, &g) == 0 && g.gl_pathc)
		f = fopen(g.gl_pathv[0], "r");
	globfree(&g);
	return f;
}

/* name lower-cased with its blanks taken out, into out (cap bytes). */
static void squeeze(const char *name, char *out, size_t cap)
{
	size_t n = 0;

	for (; *name && n + 1 < cap; name++)
		if (!isspace((unsigned char)*name))
			out[n++] = (char)tolower((unsigned char)*name);
	out[n] = '\0';
}

/* The value the list in f (vim's: \ 'name': '#rrggbb',) gives name, squeezed; false if none. */
static bool vim_value(FILE *f, const char *name, uint32_t *rgb)
{
	char line[256], key[128], sq[128];
	unsigned v;

	rewind(f);
	while (fgets(line, sizeof(line), f)) {
		if (sscanf(line, " \\ '%127[^']': '#%6x'", key, &v) != 2)
			continue;
		squeeze(key, sq, sizeof(sq));
		if (!strcmp(sq, name)) {
			*rgb = v;
			return true;
		}
	}
	return false;
}

/* The value X11's rgb.txt in f gives name (blanks and case ignored); false if none. */
static bool rgb_txt_value(FILE *f, const char *name, uint32_t *rgb)
{
	char line[256], key[128], sq[128];
	unsigned r, g, b;

	rewind(f);
	while (fgets(line, sizeof(line), f)) {
		if (sscanf(line, " %u %u %u %127[^\n]", &r, &g, &b, key) != 4)
			continue;
		squeeze(key, sq, sizeof(sq));
		if (!strcmp(sq, name)) {
			*rgb = r << 16 | g << 8 | b;
			return true;
		}
	}
	return false;
}

static void table_is_sorted_lower_case_and_whole(void)
{
	const char *prev = NULL, *name;
	uint32_t argb;
	size_t n = 0;
	bool rebecca = false, transparent = false;

	for (; (name = color_name(n, &argb)); n++) {
		CHECK(!prev || strcmp(prev, name) < 0, "'%s' after '%s'", name, prev);
		CHECK(strlen(name) <= COLOR_NAME_MAX, "'%s' longer than COLOR_NAME_MAX", name);
		for (const char *c = name; *c; c++)
			CHECK(islower((unsigned char)*c), "'%s' is not lower case", name);
		rebecca |= !strcmp(name, "rebeccapurple") && argb == 0xff663399u;
		transparent |= !strcmp(name, "transparent") && argb == 0;
		CHECK(!strcmp(name, "transparent") || argb >> 24 == 0xff, "'%s' is not opaque", name);
		prev = name;
	}
	CHECK(n == 149, "%zu names, not CSS's 148 and transparent", n);
	CHECK(rebecca && transparent, "rebeccapurple or transparent missing or wrong");
}

static void names_agree_with_vims_list(void)
{
	FILE *f = open_glob("/usr/share/vim/vim*/colors/lists/default.vim");
	char key[64];
	const char *name;
	uint32_t argb, rgb;
	size_t checked = 0;

	CHECK(f, "no vim colour list: install vim-runtime (.ci/deps)");
	if (!f)
		return;
	for (size_t i = 0; (name = color_name(i, &argb)); i++) {
		if (!strcmp(name, "transparent"))
			continue;
		snprintf(key, sizeof(key), "%s%s", css_differs(name) ? "web" : "", name);
		if (!vim_value(f, key, &rgb)) {
			CHECK(0, "'%s' is not in vim's list", key);
			continue;
		}
		CHECK(argb == (0xff000000u | rgb), "%s: 0x%08x here, #%06x in vim's list as %s",
		      name, argb, rgb, key);
		checked++;
	}
	fclose(f);
	CHECK(checked == 148, "%zu names checked", checked);
}

static void names_agree_with_x11_but_where_css_wins(void)
{
	FILE *f = fopen("/usr/share/X11/rgb.txt", "r");
	const char *name;
	uint32_t argb, rgb;
	size_t same = 0, differ = 0;

	if (!f)
		f = fopen("/etc/X11/rgb.txt", "r");
	CHECK(f, "no rgb.txt: install x11-common (.ci/deps)");
	if (!f)
		return;
	for (size_t i = 0; (name = color_name(i, &argb)); i++) {
		if (!rgb_txt_value(f, name, &rgb))
			continue;
		if (css_differs(name)) {
			CHECK(argb != (0xff000000u | rgb), "%s is X11's #%06x, not CSS's", name, rgb);
			differ++;
		} else {
			CHECK(argb == (0xff000000u | rgb), "%s: 0x%08x here, #%06x in rgb.txt", name,
			      argb, rgb);
			same++;
		}
	}
	fclose(f);
	/* rgb.txt lacks only CSS's later names (aqua, crimson, rebeccapurple, ...) */
	CHECK(same >= 130 && differ == 5, "%zu names agree, %zu differ", same, differ);
}

static void names_are_found_in_any_case(void)
{
	char up[COLOR_NAME_MAX + 1], mixed[COLOR_NAME_MAX + 1];
	const char *name, *why;
	uint32_t argb, a, b, c;

	for (size_t i = 0; (name = color_name(i, &argb)); i++) {
		size_t len = strlen(name);

		for (size_t k = 0; k <= len; k++) {
			up[k] = (char)toupper((unsigned char)name[k]);
			mixed[k] = k % 2 ? up[k] : name[k];
		}
		CHECK(color_parse(name, &a, &why) == 0 && color_parse(up, &b, &why) == 0 &&
			      color_parse(mixed, &c, &why) == 0 && a == argb && b == argb &&
			      c == argb,
		      "%s in another case", name);
	}
}

/* rgb's channel k (0 red .. 2 blue) and alpha (3) of an ARGB value. */
static unsigned channel(uint32_t argb, int k)
{
	return k == 3 ? argb >> 24 : (argb >> (16 - 8 * k)) & 0xff;
}

static void hex_words_round_trip(void)
{
	char s[16];
	const char *why;
	uint32_t got;

	for (int i = 0; i < 10000; i++) {
		uint32_t argb = (uint32_t)rnd_int(0, 0xffff) << 16 | (uint32_t)rnd_int(0, 0xffff);
		unsigned r = channel(argb, 0), g = channel(argb, 1), b = channel(argb, 2),
			 a = channel(argb, 3);
		unsigned nib[4] = {r >> 4, g >> 4, b >> 4, a >> 4};

		snprintf(s, sizeof(s), "#%02x%02X%02x%02X", r, g, b, a);
		CHECK(color_parse(s, &got, &why) == 0 && got == argb, "%s: 0x%08x", s, got);
		snprintf(s, sizeof(s), "#%02x%02x%02x", r, g, b);
		CHECK(color_parse(s, &got, &why) == 0 && got == (0xff000000u | (argb & 0xffffff)),
		      "%s: 0x%08x", s, got);
		snprintf(s, sizeof(s), "0x%08X", argb);
		CHECK(color_parse(s, &got, &why) == 0 && got == argb, "%s: 0x%08x", s, got);
		snprintf(s, sizeof(s), "0X%06x", argb & 0xffffff);
		CHECK(color_parse(s, &got, &why) == 0 && got == (0xff000000u | (argb & 0xffffff)),
		      "%s: 0x%08x", s, got);
		/* one digit a channel stands for it twice: f is ff, 8 is 88 */
		snprintf(s, sizeof(s), "#%x%x%x%x", nib[0], nib[1], nib[2], nib[3]);
		CHECK(color_parse(s, &got, &why) == 0 &&
			      got == (nib[3] * 17u << 24 | nib[0] * 17u << 16 | nib[1] * 17u << 8 |
				      nib[2] * 17u),
		      "%s: 0x%08x", s, got);
		snprintf(s, sizeof(s), "#%x%x%x", nib[0], nib[1], nib[2]);
		CHECK(color_parse(s, &got, &why) == 0 &&
			      got == (0xffu << 24 | nib[0] * 17u << 16 | nib[1] * 17u << 8 |
				      nib[2] * 17u),
		      "%s: 0x%08x", s, got);
	}
}

static void hostile_words_are_refused(void)
{
	static const char *const bad[] = {
		"", "#", "#1", "#12", "#12345", "#1234567", "#123456789", "#ggg", "#12g",
		"#12 ", " #123", "#-12", "#+123", "##123", "0x", "0x1", "0x12345", "0x1234567",
		"0x123456789", "0x+12345", "0x-12345", "0x 12345", "0x12345g", "0xff00ff ",
		"00xff00ff", "x00ff00", "0xff00ff00ff", "red ", " red", "red1", "redd", "re",
		"rebeccapurplex", "lightgoldenrodyellowx", "steel blue", "r\u00e9d", "red\n",
		"rgb(1,2,3)", "-", "#\xff\xff\xff",
	};
	static char huge[100001];
	const char *why;
	uint32_t out;

	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		out = 0x12345678u;
		why = NULL;
		CHECK(color_parse(bad[i], &out, &why) < 0 && why && *why && out == 0x12345678u,
		      "'%s' accepted, or refused without a reason, or the output written",
		      bad[i]);
	}
	memset(huge, 'a', sizeof(huge) - 1);
	CHECK(color_parse(huge, &out, &why) < 0 && why, "a name of 100,000 bytes accepted");
	memcpy(huge, "red", 4);
	CHECK(color_parse(huge, &out, &why) == 0 && out == 0xffff0000u, "red after all that");
}

int main(void)
{
	RUN(table_is_sorted_lower_case_and_whole);
	RUN(names_agree_with_vims_list);
	RUN(names_agree_with_x11_but_where_css_wins);
	RUN(names_are_found_in_any_case);
	RUN(hex_words_round_trip);
	RUN(hostile_words_are_refused);
	return check_done();
}
