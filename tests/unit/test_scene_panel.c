// SPDX-License-Identifier: MIT
/*
 * rasterctl's scene parser for blank, unblank and brightness
 * (client/rasterctl/SCENE.md): blank and unblank take nothing, brightness
 * every percent 0 .. 100 (decimal or 0x hex) and nothing past it, each
 * refusal naming the range.
 */
#include <stdio.h>

#include "../check.h"
#include "scene_line.h"

static void test_blank_unblank(void)
{
	CHECK(parse("blank") == 1 && cmd.op == SCENE_BLANK && cmd.u.blank, "blank");
	CHECK(parse("  unblank  # on again") == 1 && cmd.op == SCENE_BLANK && !cmd.u.blank,
	      "unblank");
	CHECK(refused_because("blank 1", "expected 0 arguments"), "blank 1: %s", why);
	CHECK(refused_because("unblank now", "expected 0 arguments"), "unblank now: %s", why);
	CHECK(scene_is_command("blank") && scene_is_command("unblank") &&
		      scene_is_command("brightness"),
	      "not commands");
}

static void test_brightness(void)
{
	static const char *const bad[] = {"101",	"-1",  "1.5", "1e2",  "0x65",
					  "4294967296", "40%", "x",   "100 1"};
	char line[64];
	int good = 0;

	for (unsigned p = 0; p <= 100; p++) {
		snprintf(line, sizeof(line), p % 2 ? "brightness %u" : "brightness 0x%x", p);
		good += parse(line) == 1 && cmd.op == SCENE_BRIGHTNESS && cmd.u.percent == p;
	}
	CHECK(good == 101, "%d of 0 .. 100 parsed", good);
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		snprintf(line, sizeof(line), "brightness %s", bad[i]);
		CHECK(parse(line) == -EINVAL &&
			      (strstr(why, "0 .. 100") || strstr(why, "expected 1 argument")),
		      "'%s': %s", line, why);
	}
	CHECK(refused_because("brightness 101", "0 .. 100"), "the range not named: %s", why);
	CHECK(refused_because("brightness", "expected 1 arguments"), "no value: %s", why);
}

int main(void)
{
	RUN(test_blank_unblank);
	RUN(test_brightness);
	scene_cmd_finish(&cmd);
	return check_done();
}
