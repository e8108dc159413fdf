/* SPDX-License-Identifier: MIT */
/*
 * The panel's GPIO words (daemon/gpio_spec.h): CHIP:LINE[:active-low],
 * the reset's [:MS] after it, NAME=CHIP:LINE[:active-low]; every field at
 * its limit and one past it, words out of order or twice, empty words,
 * and a refusal that says why.
 */
#include <errno.h>
#include <string.h>

#include "../check.h"
#include "gpio_spec.h"

struct good {
	const char *arg;
	const char *chip, *line;
	bool active_low;
	uint32_t ms; /* 0: no MS field parsed (backlight words) */
};

static void lines_are_parsed(void)
{
	static const struct good cases[] = {
		{"gpiochip0:17", "gpiochip0", "17", false, 0},
		{"/dev/gpiochip2:0", "/dev/gpiochip2", "0", false, 0},
		{"pinctrl-bcm2711:GPIO18:active-low", "pinctrl-bcm2711", "GPIO18", true, 0},
		{"gpio-sim.0-node0:65535", "gpio-sim.0-node0", "65535", false, 0},
		{"c:00007", "c", "00007", false, 0},
	};

	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		struct gpio_spec s;
		const char *why = "";
		int ret = gpio_spec_parse(cases[i].arg, &s, NULL, &why);

		CHECK(ret == 0, "%s refused: %s", cases[i].arg, why);
		CHECK(strcmp(s.chip, cases[i].chip) == 0 && strcmp(s.line, cases[i].line) == 0 &&
			      s.active_low == cases[i].active_low,
		      "%s: chip '%s' line '%s' active-low %d", cases[i].arg, s.chip, s.line,
		      s.active_low);
	}
}

static void reset_words_carry_the_pulse(void)
{
	static const struct good cases[] = {
		{"gpiochip0:4", "gpiochip0", "4", false, 10},
		{"gpiochip0:4:25", "gpiochip0", "4", false, 25},
		{"gpiochip0:4:active-low", "gpiochip0", "4", true, 10},
		{"gpiochip0:LCD_RST:active-low:1000", "gpiochip0", "LCD_RST", true, 1000},
		{"gpiochip0:4:1", "gpiochip0", "4", false, 1},
	};

	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		struct gpio_spec s;
		uint32_t ms = 12345;
		const char *why = "";
		int ret = gpio_spec_parse(cases[i].arg, &s, &ms, &why);

		CHECK(ret == 0, "%s refused: %s", cases[i].arg, why);
		CHECK(strcmp(s.line, cases[i].line) == 0 && s.active_low == cases[i].active_low &&
			      ms == cases[i].ms,
		      "%s: line '%s' active-low %d ms %u", cases[i].arg, s.line, s.active_low, ms);
	}
}

/* A chip of n bytes (all 'c') and line 1. */
static int chip_of(size_t n)
{
	char arg[200];
	struct gpio_spec s;
	const char *why;

	memset(arg, 'c', n);
	strcpy(arg + n, ":1");
	return gpio_spec_parse(arg, &s, NULL, &why);
}

static void limits_hold_one_past_them(void)
{
	CHECK(chip_of(GPIO_SPEC_TEXT - 1) == 0, "a chip of 63 bytes refused");
	CHECK(chip_of(GPIO_SPEC_TEXT) == -EINVAL, "a chip of 64 bytes taken");
	CHECK(chip_of(150) == -EINVAL, "a chip of 150 bytes taken");
}

static void bad_words_are_refused_with_a_reason(void)
{
	static const char *const lines[] = {
		"",
		"gpiochip0",
		"gpiochip0:",
		":4",
		"gpiochip0:4:",
		"gpiochip0::4",
		"gpiochip0:4:active-high",
		"gpiochip0:4:active-low:active-low",
		"gpiochip0:65536",
		"gpiochip0:000001",
		"gpiochip0:99999999999",
		"gpiochip0:4:10",
		"gpiochip0:4:active-low:",
	};
	static const char *const resets[] = {
		"gpiochip0:4:0",    "gpiochip0:4:1001",		 "gpiochip0:4:10000",
		"gpiochip0:4:-1",   "gpiochip0:4:10:active-low", "gpiochip0:4:10:20",
		"gpiochip0:4:10ms", "gpiochip0:4:active-low:0",	 "gpiochip0:4:4294967306",
	};
	struct gpio_spec s;
	uint32_t ms;

	for (size_t i = 0; i < sizeof(lines) / sizeof(lines[0]); i++) {
		const char *why = NULL;

		CHECK(gpio_spec_parse(lines[i], &s, NULL, &why) == -EINVAL, "'%s' taken", lines[i]);
		CHECK(why && *why, "'%s': no reason", lines[i]);
	}
	for (size_t i = 0; i < sizeof(resets) / sizeof(resets[0]); i++) {
		const char *why = NULL;

		CHECK(gpio_spec_parse(resets[i], &s, &ms, &why) == -EINVAL, "reset '%s' taken",
		      resets[i]);
		CHECK(why && *why, "reset '%s': no reason", resets[i]);
	}
}

static void buttons_are_named(void)
{
	static const char *const bad[] = {
		"gpiochip0:4",
		"=gpiochip0:4",
		"a b=gpiochip0:4",
		"ok=gpiochip0",
		"ok=",
		"abcdefghijklmnop=gpiochip0:4",
		"é=gpiochip0:4",
		"ok=gpiochip0:4:25",
		"ok:=gpiochip0:4",
		"ok=gpiochip0:4:active-low:active-low",
	};
	struct gpio_button_spec b;
	const char *why = "";

	CHECK(gpio_spec_parse_button("ok=gpiochip0:23:active-low", &b, &why) == 0, "ok: %s", why);
	CHECK(strcmp(b.name, "ok") == 0 && strcmp(b.line.chip, "gpiochip0") == 0 &&
		      strcmp(b.line.line, "23") == 0 && b.line.active_low,
	      "ok: '%s' '%s' '%s' %d", b.name, b.line.chip, b.line.line, b.line.active_low);
	CHECK(gpio_spec_parse_button("Az09_-abcdefghi=c:BTN_A", &b, &why) == 0,
	      "15 characters refused: %s", why);
	CHECK(strcmp(b.name, "Az09_-abcdefghi") == 0 && strcmp(b.line.line, "BTN_A") == 0,
	      "name '%s' line '%s'", b.name, b.line.line);
	/* the name takes the first '=': a line name may not hold another */
	CHECK(gpio_spec_parse_button("a=c:x=y", &b, &why) == 0 && strcmp(b.line.line, "x=y") == 0,
	      "a line named x=y: %s", why);
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		why = NULL;
		CHECK(gpio_spec_parse_button(bad[i], &b, &why) == -EINVAL, "'%s' taken", bad[i]);
		CHECK(why && *why, "'%s': no reason", bad[i]);
	}
}

static void offsets_are_numbers_and_names_are_not(void)
{
	struct gpio_spec s;
	const char *why;
	unsigned off = 99;

	CHECK(gpio_spec_parse("c:42", &s, NULL, &why) == 0 && gpio_spec_offset(&s, &off) &&
		      off == 42,
	      "42: %u", off);
	CHECK(gpio_spec_parse("c:4a", &s, NULL, &why) == 0 && !gpio_spec_offset(&s, &off),
	      "4a is a name");
	CHECK(gpio_spec_parse("c:-1", &s, NULL, &why) == 0 && !gpio_spec_offset(&s, &off),
	      "-1 is a name, not an offset");
}

int main(void)
{
	RUN(lines_are_parsed);
	RUN(reset_words_carry_the_pulse);
	RUN(limits_hold_one_past_them);
	RUN(bad_words_are_refused_with_a_reason);
	RUN(buttons_are_named);
	RUN(offsets_are_numbers_and_names_are_not);
	return check_done();
}
